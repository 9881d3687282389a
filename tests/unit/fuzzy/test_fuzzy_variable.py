"""Input and output variables."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from fuzzysmc.fuzzy import (
    FuzzyConfigError,
    InputVariable,
    LeftShoulder,
    OutputVariable,
    RightShoulder,
    Triangle,
)


@settings(deadline=None)
@given(r=st.floats(1e-3, 1e3), u=st.floats(-1.0, 1.0))
def test_npz_is_a_partition_of_unity(r: float, u: float) -> None:
    var = InputVariable.npz("e", r)
    x = u * r
    mu = var.memberships(x)
    assert mu.shape == (3,)
    assert np.all(mu >= 0.0)
    assert_allclose(mu.sum(), 1.0, rtol=0, atol=1e-12)
    assert np.count_nonzero(mu) <= 2


def test_npz_terms_and_universe() -> None:
    var = InputVariable.npz("e_dot", 2.0)
    assert var.universe == (-2.0, 2.0)
    assert var.term_names == ("N", "Z", "P")
    assert var.term("N") == LeftShoulder(-2.0, 0.0)
    assert var.term("Z") == Triangle(-2.0, 0.0, 2.0)
    assert var.term("P") == RightShoulder(0.0, 2.0)
    assert var.memberships(1.0).tolist() == [0.0, 0.5, 0.5]
    assert var.memberships(-2.0).tolist() == [1.0, 0.0, 0.0]


def test_memberships_shapes_and_values() -> None:
    var = InputVariable.npz("e", 10.0)
    x = np.array([-10.0, -2.5, 0.0, 7.5])
    mu = var.memberships(x)
    assert mu.shape == (3, 4)
    assert_allclose(mu[:, 1], [0.25, 0.75, 0.0], atol=0)
    assert var.memberships(np.zeros((2, 5))).shape == (3, 2, 5)
    for k, xk in enumerate(x):  # array path == scalar path
        assert mu[:, k].tolist() == var.memberships(float(xk)).tolist()


def test_clamp() -> None:
    var = InputVariable.npz("e", 10.0)
    assert var.clamp(-20.0) == -10.0 and var.clamp(3.0) == 3.0 and var.clamp(math.inf) == 10.0
    assert var.clamp(np.array([-11.0, 0.5, 11.0])).tolist() == [-10.0, 0.5, 10.0]
    assert math.isnan(var.clamp(math.nan))


def test_terms_keep_order_and_accept_pairs() -> None:
    terms = [("B", Triangle(0, 1, 2)), ("A", Triangle(1, 2, 3))]
    var = InputVariable("x", (0.0, 3.0), terms)
    assert var.term_names == ("B", "A")
    assert var.term_index("A") == 1
    assert var == InputVariable("x", (0, 3), dict(terms))
    assert hash(var) == hash(InputVariable("x", (0, 3), dict(terms)))
    with pytest.raises(AttributeError):
        var.name = "y"  # type: ignore[misc]


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: InputVariable("e", (1.0, 1.0), {"Z": Triangle(0, 1, 2)}), "needs lo < hi"),
        (lambda: InputVariable("e", (2.0, 1.0), {"Z": Triangle(0, 1, 2)}), "needs lo < hi"),
        (lambda: InputVariable("e", (0.0, math.inf), {"Z": Triangle(0, 1, 2)}), "universe hi"),
        (lambda: InputVariable("e", (0.0,), {"Z": Triangle(0, 1, 2)}), "must be a pair (lo, hi)"),
        (lambda: InputVariable("e", (0.0, 1.0), {}), "at least one term is required"),
        (lambda: InputVariable("e dot", (0, 1), {"Z": Triangle(0, 1, 2)}), "'e dot' is not an id"),
        (lambda: InputVariable("2e", (0, 1), {"Z": Triangle(0, 1, 2)}), "is not an identifier"),
        (lambda: InputVariable("then", (0, 1), {"Z": Triangle(0, 1, 2)}), "is a rule keyword"),
        (lambda: InputVariable("e", (0, 1), {"IS": Triangle(0, 1, 2)}), "term name 'IS' is a rule"),
        (lambda: InputVariable("e", (0, 1), {"Z": (0, 1, 2)}), "term 'Z' must be a Trapezoid"),
        (
            lambda: InputVariable(
                "e", (0, 1), [("Z", Triangle(0, 1, 2)), ("Z", Triangle(0, 1, 3))]
            ),
            "duplicate term 'Z'",
        ),
        (lambda: InputVariable.npz("e", 0.0), "half_range must be > 0"),
        (lambda: InputVariable.npz("e", math.nan), "half_range: expected a finite number"),
    ],
)
def test_input_variable_validation(build, message: str) -> None:
    with pytest.raises(FuzzyConfigError) as info:
        build()
    assert message in str(info.value)


def test_unknown_term_message_lists_known_terms() -> None:
    with pytest.raises(
        FuzzyConfigError, match=r"unknown term 'XL' of variable 'e' \(known: N, Z, P\)"
    ):
        InputVariable.npz("e", 1.0).term_index("XL")


def test_output_variable() -> None:
    out = OutputVariable("k", {"S": 10, "M": 20.0, "L": 30.0}, default=20)
    assert out.term_names == ("S", "M", "L")
    assert out.values == (10.0, 20.0, 30.0) and type(out.values[0]) is float
    assert out.hull == (10.0, 30.0)
    assert out.singleton("L") == 30.0
    assert out.term_index("M") == 1
    assert out.default == 20.0
    assert OutputVariable("k", {"S": 1.0}).default == 0.0
    changed = out.with_singletons({"L": 40.0}, default=25.0)
    assert changed.values == (10.0, 20.0, 40.0) and changed.default == 25.0
    assert out.values == (10.0, 20.0, 30.0)  # the original is unchanged


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: OutputVariable("k", {}), "at least one term is required"),
        (lambda: OutputVariable("k", {"S": math.nan}), "singleton 'S': expected a finite number"),
        (lambda: OutputVariable("k", {"S": "x"}), "singleton 'S': expected a number"),
        (lambda: OutputVariable("k", {"S": 1.0}, default=math.inf), "default: expected a finite"),
        (lambda: OutputVariable("k", {"1S": 1.0}), "term name '1S' is not an identifier"),
        (
            lambda: OutputVariable("k", {"S": 1.0}).with_singletons({"XL": 2.0}),
            "unknown term 'XL' of output variable 'k' (known: S)",
        ),
    ],
)
def test_output_variable_validation(build, message: str) -> None:
    with pytest.raises(FuzzyConfigError) as info:
        build()
    assert message in str(info.value)
