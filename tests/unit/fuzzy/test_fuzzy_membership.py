"""Membership functions: oracle values (scikit-fuzzy), invariants, validation, specs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from fuzzy_strategies import points_for, reference_membership, trapezoids
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from fuzzysmc.fuzzy import (
    FuzzyConfigError,
    LeftShoulder,
    RightShoulder,
    Trapezoid,
    TrapezoidMF,
    Triangle,
    membership_from_spec,
)

try:
    import skfuzzy
except ImportError as exc:  # scikit-fuzzy needs scipy
    skfuzzy = None
    SKFUZZY_ERROR: ImportError | None = exc
else:
    SKFUZZY_ERROR = None


@pytest.fixture(scope="module")
def skf():
    """scikit-fuzzy, the independent oracle; its absence is a failure, not a skip."""
    if skfuzzy is None:
        pytest.fail(f"scikit-fuzzy (test extra, needs scipy) is not importable: {SKFUZZY_ERROR}")
    return skfuzzy


def grid(*breakpoints: float, lo: float, hi: float) -> np.ndarray:
    return np.unique(np.concatenate([np.linspace(lo, hi, 2001), np.asarray(breakpoints)]))


# ----------------------------------------------------------------------------- oracle


@pytest.mark.parametrize("abc", [(-1.0, 0.0, 1.0), (0.0, 0.3, 2.0), (-10.0, -9.5, 7.25)])
def test_triangle_matches_skfuzzy_trimf(skf, abc: tuple[float, float, float]) -> None:
    x = grid(*abc, lo=abc[0] - 3.0, hi=abc[2] + 3.0)
    assert_allclose(Triangle(*abc)(x), skf.trimf(x, list(abc)), rtol=0.0, atol=1e-12)


@pytest.mark.parametrize(
    "abcd", [(0.0, 1.0, 2.0, 4.0), (-3.0, -1.0, -1.0, 0.5), (0.0, 0.0, 1.0, 2.0), (0, 1, 3, 3)]
)
def test_trapezoid_matches_skfuzzy_trapmf(skf, abcd: tuple[float, ...]) -> None:
    x = grid(*abcd, lo=abcd[0] - 3.0, hi=abcd[3] + 3.0)
    assert_allclose(TrapezoidMF(*abcd)(x), skf.trapmf(x, list(abcd)), rtol=0.0, atol=1e-12)


def test_left_shoulder_matches_trapmf_with_a_equal_b_equal_lo(skf) -> None:
    lo, b, c = -10.0, 0.0, 4.0
    x = grid(lo, b, c, lo=lo, hi=c + 5.0)
    assert_allclose(LeftShoulder(b, c)(x), skf.trapmf(x, [lo, lo, b, c]), rtol=0.0, atol=1e-12)


def test_right_shoulder_matches_trapmf_with_c_equal_d_equal_hi(skf) -> None:
    a, b, hi = -2.0, 1.0, 10.0
    x = grid(a, b, hi, lo=a - 5.0, hi=hi)
    assert_allclose(RightShoulder(a, b)(x), skf.trapmf(x, [a, b, hi, hi]), rtol=0.0, atol=1e-12)


@settings(deadline=None, max_examples=60)
@given(
    a=st.floats(-50.0, 50.0),
    w1=st.floats(1e-2, 20.0),
    w2=st.floats(0.0, 20.0),
    w3=st.floats(1e-2, 20.0),
)
def test_random_trapezoids_match_skfuzzy(skf, a: float, w1: float, w2: float, w3: float) -> None:
    b, c, d = a + w1, a + w1 + w2, a + w1 + w2 + w3
    x = grid(a, b, c, d, lo=a - 5.0, hi=d + 5.0)
    assert_allclose(TrapezoidMF(a, b, c, d)(x), skf.trapmf(x, [a, b, c, d]), atol=1e-12, rtol=0)


# ----------------------------------------------------------------------------- invariants


@settings(deadline=None)
@given(data=st.data(), mf=trapezoids())
def test_values_in_unit_interval_and_scalar_equals_array_bitwise(data: st.DataObject, mf) -> None:
    xs = [data.draw(points_for(mf)) for _ in range(5)]
    scalars = [mf(x) for x in xs]
    assert all(isinstance(v, float) and 0.0 <= v <= 1.0 for v in scalars)
    array = mf(np.asarray(xs))
    assert isinstance(array, np.ndarray) and array.dtype == np.float64
    assert array.tolist() == scalars  # bitwise (== on floats, no tolerance)
    reference = [reference_membership(x, mf.canonical()[:4], mf.canonical()[4:]) for x in xs]
    assert scalars == reference


@pytest.mark.parametrize(
    "mf",
    [
        Triangle(0.0, 0.3, 1.7),
        TrapezoidMF(-3.1, -0.7, 0.2, 2.9),
        LeftShoulder(0.1, 0.7),
        RightShoulder(-1.3, 0.9),
    ],
)
def test_scalar_equals_array_bitwise_on_a_dense_grid(mf: Trapezoid) -> None:
    x = np.linspace(-4.0, 4.0, 20001)
    assert mf(x).tolist() == [mf(float(v)) for v in x]


def test_exact_rule_on_a_vertical_edge_and_plateau() -> None:
    mf = Trapezoid(0.0, 0.0, 1.0, 1.0)  # crisp interval [0, 1]
    assert [mf(x) for x in (-1e-300, 0.0, 0.5, 1.0, 1.0 + 1e-15)] == [0.0, 1.0, 1.0, 1.0, 0.0]


def test_shoulders_are_one_beyond_their_open_side() -> None:
    assert LeftShoulder(0.0, 1.0)(-1e300) == 1.0
    assert LeftShoulder(0.0, 1.0)(0.25) == 0.75
    assert LeftShoulder(0.0, 1.0)(1.0) == 0.0
    assert RightShoulder(0.0, 1.0)(1e300) == 1.0
    assert RightShoulder(0.0, 1.0)(0.25) == 0.25
    assert RightShoulder(0.0, 1.0)(0.0) == 0.0


def test_return_types_follow_the_input() -> None:
    tri = Triangle(0.0, 1.0, 2.0)
    assert type(tri(0.5)) is float
    assert type(tri(1)) is float
    assert type(tri(np.float64(0.5))) is float
    out = tri([0.5, 1.5])
    assert isinstance(out, np.ndarray) and out.shape == (2,)
    assert tri(np.zeros((2, 3))).shape == (2, 3)


def test_nan_gives_nan_on_both_paths() -> None:
    for mf in (Triangle(0, 1, 2), LeftShoulder(0, 1), RightShoulder(0, 1)):
        assert math.isnan(mf(math.nan))
        out = mf(np.array([math.nan, 0.5]))
        assert math.isnan(out[0]) and out[1] == mf(0.5)


def test_infinities() -> None:
    assert Triangle(0, 1, 2)(-math.inf) == 0.0
    assert Triangle(0, 1, 2)(math.inf) == 0.0
    assert RightShoulder(0, 1)(np.array([math.inf]))[0] == 1.0


# ----------------------------------------------------------------------------- shapes


@pytest.mark.parametrize(
    ("mf", "kind", "params", "canonical"),
    [
        (Triangle(-1, 0, 2), "triangle", (-1.0, 0.0, 2.0), (-1.0, 0.0, 0.0, 2.0, False, False)),
        (
            TrapezoidMF(0, 1, 2, 3),
            "trapezoid",
            (0.0, 1.0, 2.0, 3.0),
            (0.0, 1.0, 2.0, 3.0, False, False),
        ),
        (LeftShoulder(-1, 0), "left_shoulder", (-1.0, 0.0), (-1.0, -1.0, -1.0, 0.0, True, False)),
        (RightShoulder(0, 1), "right_shoulder", (0.0, 1.0), (0.0, 1.0, 1.0, 1.0, False, True)),
    ],
)
def test_kind_params_canonical(mf: Trapezoid, kind: str, params: tuple, canonical: tuple) -> None:
    assert mf.kind == kind
    assert mf.params == params
    assert mf.canonical() == canonical
    assert all(type(v) is float for v in mf.canonical()[:4])
    assert membership_from_spec(mf.to_spec()) == mf


def test_frozen_and_hashable() -> None:
    mf = Triangle(0, 1, 2)
    with pytest.raises(AttributeError):
        mf.a = 5.0  # type: ignore[misc]
    assert hash(mf) == hash(Triangle(0.0, 1.0, 2.0))


# ----------------------------------------------------------------------------- validation


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: Triangle(1, 0, 2), "Triangle(a=1, b=0, c=2): parameters must be non-decreasing"),
        (lambda: Triangle(1, 1, 1), "Triangle(a=1, b=1, c=1): zero width, need a < c"),
        (lambda: TrapezoidMF(0, 2, 1, 3), "TrapezoidMF(a=0, b=2, c=1, d=3): parameters must be"),
        (lambda: TrapezoidMF(2, 2, 2, 2), "zero width, need a < d"),
        (lambda: LeftShoulder(1, 1), "LeftShoulder(b=1, c=1): zero width, need b < c"),
        (lambda: LeftShoulder(2, 1), "LeftShoulder(b=2, c=1): parameters must be non-decreasing"),
        (lambda: RightShoulder(3, 3), "RightShoulder(a=3, b=3): zero width, need a < b"),
        (lambda: Triangle(0, math.nan, 1), "Triangle: parameter 'b': expected a finite number"),
        (lambda: Triangle(0, 1, math.inf), "Triangle: parameter 'c': expected a finite number"),
        (lambda: Triangle(0, True, 1), "Triangle: parameter 'b': expected a number, got True"),
        (lambda: Triangle(0, "1", 2), "Triangle: parameter 'b': expected a number, got '1'"),
        (lambda: Trapezoid(0, 1, 2, 1), "Trapezoid(0, 1, 2, 1): breakpoints must satisfy"),
        (lambda: Trapezoid(0, 0, 0, 0), "zero width, need a < d"),
        (lambda: Trapezoid(0, 1, 2, 2, open_left=True), "left shoulder of zero width, need c < d"),
        (
            lambda: Trapezoid(1, 1, 2, 3, open_right=True),
            "right shoulder of zero width, need a < b",
        ),
        (lambda: Trapezoid(0, 1, 2, 3, True, True), "open_left and open_right together"),
        (lambda: Trapezoid(0, 1, 2, 3, open_left=1), "'open_left' must be a bool, got 1"),
    ],
)
def test_invalid_parameters_raise_precise_errors(build, message: str) -> None:
    with pytest.raises(FuzzyConfigError) as info:
        build()
    assert message in str(info.value)
    assert isinstance(info.value, ValueError)


def test_open_side_parameters_only_need_ordering() -> None:
    # a == b == c is fine for a left shoulder (only c < d matters) and c == d for a right one
    assert Trapezoid(0.0, 0.0, 0.0, 1.0, open_left=True)(0.5) == 0.5
    assert Trapezoid(0.0, 1.0, 1.0, 1.0, open_right=True)(0.5) == 0.5


# ----------------------------------------------------------------------------- specs


def test_membership_from_spec_forms() -> None:
    assert membership_from_spec([0, 1, 2]) == Triangle(0, 1, 2)
    assert membership_from_spec((0, 1, 2, 3)) == TrapezoidMF(0, 1, 2, 3)
    assert membership_from_spec({"shape": "left_shoulder", "params": [-1, 0]}) == LeftShoulder(
        -1, 0
    )
    assert membership_from_spec({"shape": "right_shoulder", "params": [0, 1]}) == RightShoulder(
        0, 1
    )
    assert membership_from_spec({"shape": "triangle", "params": [0, 1, 2]}).kind == "triangle"
    mf = Trapezoid(0, 1, 2, 3)
    assert membership_from_spec(mf) is mf


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ([0, 1], "terms.N: expected 3 numbers (triangle) or 4 numbers (trapezoid), got 2"),
        ([0, 1, 2, 3, 4], "got 5"),
        ("0 1 2", "terms.N: expected a list of 3 or 4 numbers"),
        (5, "terms.N: expected a list"),
        ({"shape": "bell", "params": [1, 2]}, "terms.N.shape: unknown shape 'bell' (known: tri"),
        ({"shape": "triangle"}, "terms.N: missing key 'params'"),
        ({"params": [0, 1, 2]}, "terms.N: missing key 'shape'"),
        ({"shape": "triangle", "params": [0, 1, 2], "x": 1}, "unknown key 'x' (known: shape, par"),
        ({"shape": "left_shoulder", "params": [0, 1, 2]}, "takes 2 numbers (b, c), got 3"),
        ({"shape": "triangle", "params": "abc"}, "terms.N.params: expected a list of numbers"),
        ([2, 1, 0], "terms.N: Triangle(a=2, b=1, c=0): parameters must be non-decreasing"),
        ({"shape": "right_shoulder", "params": [1, 1]}, "terms.N: RightShoulder(a=1, b=1): zero"),
    ],
)
def test_membership_from_spec_errors(spec, message: str) -> None:
    with pytest.raises(FuzzyConfigError) as info:
        membership_from_spec(spec, where="terms.N")
    assert message in str(info.value)


def test_support_and_breakpoints() -> None:
    assert Triangle(0, 1, 2).support() == (0.0, 2.0, False, False)
    assert TrapezoidMF(0, 0, 1, 1).support() == (0.0, 1.0, True, True)
    assert LeftShoulder(0, 1).support() == (-math.inf, 1.0, False, False)
    assert RightShoulder(0, 1).support() == (0.0, math.inf, False, False)
    assert Triangle(0, 1, 2).breakpoints() == (0.0, 1.0, 2.0)
    assert LeftShoulder(0, 1).breakpoints() == (0.0, 1.0)
