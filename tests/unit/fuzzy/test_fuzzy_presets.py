"""The paper's tuners: rule tables as printed, defaults, closed forms, readiness."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from fuzzysmc.fuzzy import (
    GAIN_RULES,
    SLOPE_SINGLETONS,
    TABLE1_RULES,
    TABLE2_RULES,
    FuzzyConfigError,
    gain_system,
    intercept_system,
    parse_rule,
    slope_system,
)

# The tables exactly as printed in the paper: rows e_dot, columns e, both N, Z, P.
PAPER_TABLE1 = {"N": ("VS", "S", "M"), "Z": ("S", "M", "L"), "P": ("M", "L", "VL")}
PAPER_TABLE2 = {"N": ("PL", "PM", "PS"), "Z": ("PM", "Z", "NM"), "P": ("NS", "NM", "NL")}


def as_table(rules: tuple[str, ...], output: str) -> dict[tuple[str, str], str]:
    table = {}
    for text in rules:
        rule = parse_rule(text)
        assert rule.consequent[0] == output
        ante = dict(rule.antecedents)
        assert set(ante) == {"e", "e_dot"}
        table[(ante["e"], ante["e_dot"])] = rule.consequent[1]
    return table


@pytest.mark.parametrize(
    ("rules", "output", "paper"),
    [(TABLE1_RULES, "lam", PAPER_TABLE1), (TABLE2_RULES, "gamma", PAPER_TABLE2)],
)
def test_rule_tables_are_the_papers(rules, output, paper) -> None:
    assert len(rules) == 9
    expected = {
        (e, e_dot): row[k] for e_dot, row in paper.items() for k, e in enumerate(("N", "Z", "P"))
    }
    assert as_table(rules, output) == expected


def test_first_rules_read_as_in_the_brief() -> None:
    assert TABLE1_RULES[0] == "if e is N and e_dot is N then lam is VS"
    assert TABLE2_RULES[0] == "if e is N and e_dot is N then gamma is PL"
    assert GAIN_RULES == (
        "if s is N then k is S",
        "if s is Z then k is M",
        "if s is P then k is L",
    )


def test_presets_are_ready() -> None:
    for fis in (slope_system(), intercept_system(), gain_system()):
        assert fis.check() == []
    for conjunction in ("min", "product"):
        for defuzzifier in ("weighted_average", "max_aggregation"):
            assert slope_system(conjunction=conjunction, defuzzifier=defuzzifier).check() == []


def test_slope_defaults() -> None:
    fis = slope_system()
    assert fis.input_names == ("e", "e_dot")
    assert fis.inputs[0].universe == (-10.0, 10.0) and fis.inputs[1].universe == (-2.0, 2.0)
    assert fis.output.name == "lam"
    assert dict(fis.output.terms) == {"VS": 0.1, "S": 0.15, "M": 0.2, "L": 0.25, "VL": 0.3}
    assert fis.output.default == 0.2
    assert (fis.conjunction, fis.defuzzifier, fis.name) == ("min", "weighted_average", "slope")
    assert fis.evaluate(e=0.0, e_dot=0.0) == 0.2  # the paper's conventional lambda at rest
    assert fis.evaluate(e=-10.0, e_dot=-2.0) == 0.1 and fis.evaluate(e=10.0, e_dot=2.0) == 0.3


def test_slope_overrides() -> None:
    fis = slope_system(e_range=5.0, e_dot_range=0.5, singletons={"M": 0.4}, conjunction="product")
    assert fis.inputs[0].universe == (-5.0, 5.0) and fis.inputs[1].universe == (-0.5, 0.5)
    assert fis.output.singleton("M") == 0.4 and fis.output.default == 0.4
    assert fis.output.singleton("VS") == 0.1 and fis.conjunction == "product"
    with pytest.raises(FuzzyConfigError, match=r"unknown term 'XL' of output variable 'lam'"):
        slope_system(singletons={"XL": 1.0})
    with pytest.raises(FuzzyConfigError, match="half_range must be > 0"):
        slope_system(e_range=-1.0)


def test_slope_singletons_cannot_be_mutated() -> None:
    with pytest.raises(TypeError):
        SLOPE_SINGLETONS["M"] = 1.0  # type: ignore[index]


def test_intercept_defaults_and_shape() -> None:
    fis = intercept_system()
    assert fis.output.name == "gamma" and fis.output.default == 0.0
    assert fis.output.term_names == ("NL", "NM", "NS", "Z", "PS", "PM", "PL")
    assert_allclose(np.diff(fis.output.values), 1.0 / 6.0, rtol=1e-12)
    assert fis.output.hull == (-0.5, 0.5)
    assert fis.evaluate(e=0.0, e_dot=0.0) == 0.0
    assert fis.evaluate(e=-10.0, e_dot=-2.0) == 0.5  # both negative: shift up (PL)
    assert fis.evaluate(e=10.0, e_dot=2.0) == -0.5


@settings(deadline=None)
@given(
    e=st.floats(-20.0, 20.0),
    e_dot=st.floats(-4.0, 4.0),
    conjunction=st.sampled_from(["min", "product"]),
)
def test_intercept_is_antisymmetric(e: float, e_dot: float, conjunction) -> None:
    fis = intercept_system(conjunction=conjunction)
    assert_allclose(fis.evaluate(e=-e, e_dot=-e_dot), -fis.evaluate(e=e, e_dot=e_dot), atol=1e-15)


@settings(deadline=None)
@given(
    s=st.floats(-10.0, 10.0), defuzzifier=st.sampled_from(["weighted_average", "max_aggregation"])
)
def test_gain_closed_form(s: float, defuzzifier) -> None:
    fis = gain_system(defuzzifier=defuzzifier)
    assert_allclose(fis.evaluate(s=s), 20.0 + 10.0 * np.clip(s / 2.0, -1.0, 1.0), rtol=1e-14)


def test_gain_defaults() -> None:
    fis = gain_system(s_range=4.0, singletons={"L": 50.0})
    assert fis.input_names == ("s",) and fis.inputs[0].universe == (-4.0, 4.0)
    assert fis.output.name == "k" and fis.output.default == 20.0
    assert fis.output.values == (10.0, 20.0, 50.0)
    assert fis.evaluate(s=4.0) == 50.0
