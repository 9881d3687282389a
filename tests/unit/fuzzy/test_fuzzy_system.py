"""FuzzySystem: construction errors, inference invariants, both paths, check(), arrays."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from fuzzy_strategies import evaluate_from_arrays, system_and_points
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from fuzzysmc.fuzzy import (
    TABLE1_RULES,
    FuzzyConfigError,
    FuzzySystem,
    InputVariable,
    LeftShoulder,
    OutputVariable,
    RightShoulder,
    Rule,
    Triangle,
    gain_system,
    slope_system,
)

LAM = OutputVariable("lam", {"VS": 0.1, "S": 0.15, "M": 0.2, "L": 0.25, "VL": 0.3}, default=0.2)


def two_inputs() -> list[InputVariable]:
    return [InputVariable.npz("e", 10.0), InputVariable.npz("e_dot", 2.0)]


def table1(**options) -> FuzzySystem:
    return FuzzySystem(two_inputs(), LAM, TABLE1_RULES, **options)


# ----------------------------------------------------------------------------- construction


@pytest.mark.parametrize(
    ("rules", "message"),
    [
        ([], "rules: the rule base is empty"),
        (
            [*TABLE1_RULES[:3], "if e is XL then lam is S"],
            "rules[3]: unknown term 'XL' of variable 'e' (known: N, Z, P)",
        ),
        (["if x is N then lam is S"], "rules[0]: unknown input variable 'x' (known: e, e_dot)"),
        (["if e is N then k is S"], "rules[0]: consequent variable 'k' is not the output variable"),
        (
            ["if e is N then lam is XL"],
            "rules[0]: unknown term 'XL' of output variable 'lam' (known: VS, S, M, L, VL)",
        ),
        (
            ["if e is N then lam is S", "if e is N and e is Z then lam is S"],
            "rules[1]: variable 'e' appears more than once in the antecedent",
        ),
        (["if e is N then lam is"], "rules[0]: column 22: expected term name of 'lam'"),
        (["if lam is S then lam is S"], "rules[0]: the output variable 'lam' cannot appear"),
        ([42], "rules[0]: expected a Rule or a string, got 42"),
        ("if e is N then lam is S", "rules must be a sequence of rules"),
    ],
)
def test_construction_errors_name_the_rule(rules, message: str) -> None:
    with pytest.raises(FuzzyConfigError) as info:
        FuzzySystem(two_inputs(), LAM, rules)
    assert message in str(info.value)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"conjunction": "prod"}, "conjunction must be one of 'min', 'product', got 'prod'"),
        ({"defuzzifier": "centroid"}, "defuzzifier must be one of 'weighted_average', 'max_agg"),
        ({"name": "my fis"}, "fuzzy system name 'my fis' is not an identifier"),
        ({"inputs": []}, "inputs: a fuzzy system needs at least one input variable"),
        ({"inputs": [InputVariable.npz("e", 1.0)] * 2}, "inputs[1]: duplicate input variable 'e'"),
        ({"inputs": ["e"]}, "inputs[0]: expected an InputVariable"),
        ({"output": OutputVariable("e", {"S": 1.0})}, "output variable 'e' has the name of an in"),
        ({"output": {"S": 1.0}}, "output: expected an OutputVariable"),
    ],
)
def test_construction_errors_for_variables_and_options(kwargs, message: str) -> None:
    args = {"inputs": two_inputs(), "output": LAM, "rules": ["if e is N then lam is S"]}
    args.update(kwargs)
    with pytest.raises(FuzzyConfigError) as info:
        FuzzySystem(**args)
    assert message in str(info.value)


def test_rules_may_be_rule_objects_or_strings_and_system_is_frozen() -> None:
    text = table1()
    objects = FuzzySystem(two_inputs(), LAM, list(text.rules))
    assert objects == text and hash(objects) == hash(text)
    assert all(isinstance(r, Rule) for r in text.rules)
    with pytest.raises(dataclasses.FrozenInstanceError):
        text.name = "other"  # type: ignore[misc]


# ----------------------------------------------------------------------------- inputs


def test_missing_and_extra_inputs() -> None:
    fis = table1()
    with pytest.raises(FuzzyConfigError, match=r"missing input\(s\) 'e_dot' \(inputs: e, e_dot\)"):
        fis.evaluate(e=1.0)
    with pytest.raises(FuzzyConfigError, match=r"unexpected input\(s\) 'x'"):
        fis.evaluate(e=1.0, e_dot=0.0, x=3.0)
    with pytest.raises(FuzzyConfigError, match="missing input"):
        fis.evaluate_array(e=[1.0])
    with pytest.raises(FuzzyConfigError, match="unexpected input"):
        fis.firing_strengths(e=1.0, e_dot=0.0, s=1.0)


def test_nan_raises_in_evaluate_and_propagates_in_evaluate_array() -> None:
    fis = table1()
    with pytest.raises(ValueError, match="input 'e_dot' is NaN") as info:
        fis.evaluate(e=1.0, e_dot=math.nan)
    assert not isinstance(info.value, FuzzyConfigError)
    with pytest.raises(ValueError, match="input 'e' is NaN"):
        fis.firing_strengths(e=math.nan, e_dot=0.0)
    y = fis.evaluate_array(e=[math.nan, 1.0, 2.0], e_dot=[0.0, math.nan, 0.5])
    assert math.isnan(y[0]) and math.isnan(y[1])
    assert y[2] == fis.evaluate(e=2.0, e_dot=0.5)
    w = fis.firing_strengths(e=np.array([math.nan, 1.0]), e_dot=0.0)
    assert np.all(np.isnan(w[:, 0])) and not np.any(np.isnan(w[:, 1]))


def test_non_numeric_scalar_input() -> None:
    with pytest.raises(FuzzyConfigError, match="input 'e' must be a real number, got str"):
        table1().evaluate(e="1", e_dot=0.0)  # type: ignore[arg-type]


def test_infinite_inputs_are_clamped() -> None:
    fis = table1()
    assert fis.evaluate(e=math.inf, e_dot=-math.inf) == fis.evaluate(e=10.0, e_dot=-2.0)
    assert fis.evaluate_array(e=[math.inf], e_dot=[-math.inf])[0] == fis.evaluate(e=10, e_dot=-2)


def test_broadcasting_and_shapes() -> None:
    fis = table1()
    e = np.linspace(-12.0, 12.0, 5).reshape(5, 1)
    e_dot = np.linspace(-3.0, 3.0, 4)
    y = fis.evaluate_array(e=e, e_dot=e_dot)
    assert y.shape == (5, 4) and y.dtype == np.float64
    assert y[2, 1] == fis.evaluate(e=float(e[2, 0]), e_dot=float(e_dot[1]))
    assert fis.evaluate_array(e=1.0, e_dot=0.5).shape == ()
    assert fis.firing_strengths(e=1.0, e_dot=0.5).shape == (9,)
    assert fis.firing_strengths(e=e, e_dot=e_dot).shape == (9, 5, 4)
    with pytest.raises(
        FuzzyConfigError, match=r"inputs do not broadcast \(e: \(2,\), e_dot: \(3,\)\)"
    ):
        fis.evaluate_array(e=[1.0, 2.0], e_dot=[1.0, 2.0, 3.0])


# ----------------------------------------------------------------------------- invariants

options = st.tuples(
    st.sampled_from(["min", "product"]), st.sampled_from(["weighted_average", "max_aggregation"])
)
inputs_anywhere = st.floats(-1e3, 1e3, allow_nan=False)


@settings(deadline=None, max_examples=80)
@given(case=system_and_points())
def test_scalar_array_and_array_form_paths_agree_bitwise_on_random_systems(case) -> None:
    fis, points = case
    array = fis.evaluate_array(**{k: np.asarray(v) for k, v in points.items()})
    scalar = [fis.evaluate(**{k: v[i] for k, v in points.items()}) for i in range(6)]
    assert array.tolist() == scalar
    strengths = fis.firing_strengths(**{k: np.asarray(v) for k, v in points.items()})
    arrays = fis.to_arrays()
    for i in range(6):
        one = fis.firing_strengths(**{k: v[i] for k, v in points.items()})
        assert strengths[:, i].tolist() == one.tolist()
        # an independent implementation of architecture.md steps 1-5 over to_arrays() (the C
        # runtime's contract) gives the same bits
        xs = [points[name][i] for name in fis.input_names]
        assert evaluate_from_arrays(arrays, xs) == scalar[i]


@settings(deadline=None)
@given(
    phi=st.lists(st.floats(-100.0, 100.0), min_size=5, max_size=5),
    e=inputs_anywhere,
    e_dot=inputs_anywhere,
    opts=options,
)
def test_weighted_average_stays_in_the_singletons_hull(phi, e, e_dot, opts) -> None:
    fis = slope_system(
        singletons=dict(zip(("VS", "S", "M", "L", "VL"), phi, strict=True)),
        conjunction=opts[0],
        defuzzifier=opts[1],
    )
    low, high = fis.output.hull
    tol = 1e-12 * max(1.0, abs(low), abs(high))
    y = fis.evaluate(e=e, e_dot=e_dot)
    assert low - tol <= y <= high + tol
    ya = fis.evaluate_array(e=np.array([e, -e]), e_dot=np.array([e_dot, e_dot]))
    assert np.all((ya >= low - tol) & (ya <= high + tol))


@settings(deadline=None)
@given(
    permutation=st.permutations(list(range(9))),
    e=inputs_anywhere,
    e_dot=inputs_anywhere,
    opts=options,
)
def test_rule_order_does_not_matter(permutation, e, e_dot, opts) -> None:
    base = table1(conjunction=opts[0], defuzzifier=opts[1])
    shuffled = FuzzySystem(
        two_inputs(), LAM, [TABLE1_RULES[i] for i in permutation], opts[0], opts[1]
    )
    assert_allclose(
        shuffled.evaluate(e=e, e_dot=e_dot), base.evaluate(e=e, e_dot=e_dot), rtol=0, atol=1e-12
    )
    assert_allclose(
        shuffled.firing_strengths(e=e, e_dot=e_dot),
        base.firing_strengths(e=e, e_dot=e_dot)[list(permutation)],
        rtol=0,
        atol=0,
    )


@settings(deadline=None)
@given(e=st.floats(-1e6, 1e6), e_dot=st.floats(-1e6, 1e6), opts=options)
def test_inputs_outside_the_universe_equal_clamped_inputs(e, e_dot, opts) -> None:
    fis = table1(conjunction=opts[0], defuzzifier=opts[1])
    ec, edc = min(max(e, -10.0), 10.0), min(max(e_dot, -2.0), 2.0)
    assert fis.evaluate(e=e, e_dot=e_dot) == fis.evaluate(e=ec, e_dot=edc)
    assert fis.evaluate_array(e=[e], e_dot=[e_dot])[0] == fis.evaluate(e=ec, e_dot=edc)


# terms wider than the universe: clamping changes the memberships (not so for N/Z/P shoulders)
NARROW = FuzzySystem(
    [
        InputVariable("x", (-1.0, 1.0), {"A": Triangle(-3, -1, 3), "B": Triangle(-3, 1, 3)}),
        InputVariable("v", (0.0, 1.0), {"C": Triangle(-2, 0, 2), "D": RightShoulder(0, 4)}),
    ],
    OutputVariable("y", {"A": -1.0, "B": 2.0, "C": 5.0}),
    ["if x is A and v is C then y is A", "if x is B then y is B", "if v is D then y is C"],
)


@settings(deadline=None)
@given(x=st.floats(-5.0, 5.0), v=st.floats(-3.0, 4.0), opts=options)
def test_clamping_happens_before_the_memberships(x: float, v: float, opts) -> None:
    fis = NARROW.with_options(conjunction=opts[0], defuzzifier=opts[1])
    xc, vc = min(max(x, -1.0), 1.0), min(max(v, 0.0), 1.0)
    expected = fis.evaluate(x=xc, v=vc)
    assert fis.evaluate(x=x, v=v) == expected
    assert fis.evaluate_array(x=[x], v=[v])[0] == expected
    assert fis.firing_strengths(x=x, v=v).tolist() == fis.firing_strengths(x=xc, v=vc).tolist()


def test_clamping_is_observable_on_the_narrow_system() -> None:
    # at x = 2 the unclamped memberships would be A = 1/4, B = 1/2; clamped (x = 1): A = 1/2, B = 1
    assert NARROW.firing_strengths(x=2.0, v=0.0).tolist() == [0.5, 1.0, 0.0]
    assert NARROW.evaluate(x=2.0, v=0.0) == (0.5 * -1.0 + 1.0 * 2.0) / 1.5


# ----------------------------------------------------------------------------- closed forms


def table1_closed_form(e, e_dot, a, h, re=10.0, rd=2.0):
    """Product t-norm, N/Z/P partitions of unity, phi = a + h*idx with idx(rule) = i(e) + j(e_dot):
    lam = sum_ij mu_i nu_j (a + h (i + j)) = a + h (E[i] + E[j]) and E[i] = 1 + clamp(e/re, -1, 1)."""
    return a + h * (
        2.0 + np.clip(np.asarray(e) / re, -1, 1) + np.clip(np.asarray(e_dot) / rd, -1, 1)
    )


@pytest.mark.parametrize(("a", "h"), [(0.1, 0.05), (-3.0, 0.7), (5.0, -1.25)])
def test_table1_product_matches_closed_form_on_a_grid(a: float, h: float) -> None:
    names = ("VS", "S", "M", "L", "VL")
    out = OutputVariable("lam", {n: a + h * i for i, n in enumerate(names)}, default=a + 2 * h)
    fis = FuzzySystem(two_inputs(), out, TABLE1_RULES, conjunction="product")
    e, e_dot = np.meshgrid(np.linspace(-15.0, 15.0, 61), np.linspace(-3.0, 3.0, 41))
    assert_allclose(
        fis.evaluate_array(e=e, e_dot=e_dot),
        table1_closed_form(e, e_dot, a, h),
        rtol=1e-12,
        atol=1e-14,
    )


@settings(deadline=None)
@given(e=st.floats(-30.0, 30.0), e_dot=st.floats(-6.0, 6.0))
def test_table1_product_matches_closed_form_at_random_points(e: float, e_dot: float) -> None:
    fis = slope_system(conjunction="product")
    assert_allclose(
        fis.evaluate(e=e, e_dot=e_dot), table1_closed_form(e, e_dot, 0.1, 0.05), rtol=1e-12
    )


def test_table1_min_hand_computed() -> None:
    fis = table1()
    # e = 2.5: (N, Z, P) = (0, .75, .25); e_dot = 0.5: (0, .75, .25)
    # rules firing: (Z,Z)->M .75, (P,Z)->L .25, (Z,P)->L .25, (P,P)->VL .25
    expected = (0.75 * 0.2 + 0.25 * 0.25 + 0.25 * 0.25 + 0.25 * 0.3) / 1.5
    assert_allclose(fis.evaluate(e=2.5, e_dot=0.5), expected, rtol=1e-15)
    assert_allclose(expected, 0.35 / 1.5, rtol=1e-15)
    # e = -7.5: (.75, .25, 0); e_dot = 0: (0, 1, 0) -> (N,Z)->S .75, (Z,Z)->M .25
    assert_allclose(fis.evaluate(e=-7.5, e_dot=0.0), 0.75 * 0.15 + 0.25 * 0.2, rtol=1e-15)
    assert_allclose(
        fis.firing_strengths(e=2.5, e_dot=0.5),
        # rule order: e_dot rows N, Z, P; e columns N, Z, P
        [0, 0, 0, 0, 0.75, 0.25, 0, 0.25, 0.25],
        atol=0,
    )


def test_weighted_average_and_max_aggregation_differ_on_table1() -> None:
    wa = table1()
    mx = table1(defuzzifier="max_aggregation")
    # same strengths as above; max aggregation counts L once: (.75*.2 + .25*.25 + .25*.3) / 1.25
    assert_allclose(mx.evaluate(e=2.5, e_dot=0.5), 0.23, rtol=1e-15)
    assert wa.evaluate(e=2.5, e_dot=0.5) - mx.evaluate(e=2.5, e_dot=0.5) > 3e-3
    e, e_dot = np.meshgrid(np.linspace(-10, 10, 41), np.linspace(-2, 2, 41))
    assert (
        np.max(np.abs(wa.evaluate_array(e=e, e_dot=e_dot) - mx.evaluate_array(e=e, e_dot=e_dot)))
        > 3e-3
    )


@settings(deadline=None)
@given(s=st.floats(-10.0, 10.0), phi=st.lists(st.floats(-50, 50), min_size=3, max_size=3))
def test_defuzzifiers_coincide_when_each_term_has_one_rule(s: float, phi) -> None:
    values = dict(zip(("S", "M", "L"), phi, strict=True))
    wa = gain_system(singletons=values)
    mx = gain_system(singletons=values, defuzzifier="max_aggregation")
    assert_allclose(mx.evaluate(s=s), wa.evaluate(s=s), rtol=1e-14, atol=1e-14)


def test_no_rule_fires_gives_the_default() -> None:
    fis = FuzzySystem(
        two_inputs(), LAM.with_singletons({}, default=7.0), ["if e is P then lam is VL"]
    )
    assert fis.evaluate(e=-5.0, e_dot=0.0) == 7.0
    y = fis.evaluate_array(e=[-5.0, 5.0], e_dot=[0.0, 0.0])
    assert y[0] == 7.0 and y[1] == 0.3
    assert fis.firing_strengths(e=-5.0, e_dot=1.0).tolist() == [0.0]
    for defuzzifier in ("weighted_average", "max_aggregation"):
        other = fis.with_options(defuzzifier=defuzzifier, conjunction="product")
        assert other.evaluate(e=0.0, e_dot=0.0) == 7.0


def test_dont_care_input_does_not_affect_strength() -> None:
    fis = FuzzySystem(
        two_inputs(), LAM, ["if e_dot is P then lam is VL", "if e is N then lam is VS"]
    )
    for e_dot in (-2.0, 0.0, 1.0):
        assert fis.firing_strengths(e=-10.0, e_dot=e_dot)[1] == 1.0
    assert fis.firing_strengths(e=3.0, e_dot=1.0).tolist() == [0.5, 0.0]


def test_product_is_taken_in_input_order_not_written_order() -> None:
    inputs = [*two_inputs(), InputVariable.npz("z", 1.0)]
    rule = "if z is Z and e_dot is Z and e is Z then lam is M"
    fis = FuzzySystem(inputs, LAM, [rule], conjunction="product")
    mu_e, mu_d, mu_z = (10.0 - 0.3) / 10.0, (2.0 - 0.1) / 2.0, (1.0 - 0.1) / 1.0
    assert (mu_e * mu_d) * mu_z != (mu_z * mu_d) * mu_e  # the order is observable here
    assert fis.firing_strengths(e=0.3, e_dot=0.1, z=0.1)[0] == (mu_e * mu_d) * mu_z
    w = fis.firing_strengths(e=np.array([0.3]), e_dot=np.array([0.1]), z=np.array([0.1]))
    assert w[0, 0] == (mu_e * mu_d) * mu_z


# ----------------------------------------------------------------------------- check()


def messages(fis: FuzzySystem) -> str:
    return "\n".join(fis.check())


def test_check_reports_point_and_interval_coverage_gaps() -> None:
    holes = InputVariable("x", (-1.0, 3.0), {"A": Triangle(-1, 0, 1), "B": Triangle(1, 2, 3)})
    out = OutputVariable("y", {"A": 0.0, "B": 1.0})
    problems = FuzzySystem([holes], out, ["if x is A then y is A", "if x is B then y is B"]).check()
    assert problems == [
        "input 'x': no term is active for x = -1 (coverage gap)",
        "input 'x': no term is active for x = 1 (coverage gap)",
        "input 'x': no term is active for x = 3 (coverage gap)",
    ]
    wide = InputVariable("x", (-5.0, 5.0), {"N": LeftShoulder(0, 1), "P": RightShoulder(2, 3)})
    problems = FuzzySystem([wide], out, ["if x is N then y is A", "if x is P then y is B"]).check()
    assert problems == ["input 'x': no term is active for x in [1, 2] (coverage gap)"]


def test_check_reports_gaps_at_the_universe_edges_and_dead_terms() -> None:
    var = InputVariable("x", (-2.0, 2.0), {"Z": Triangle(-1, 0, 1), "F": Triangle(5, 6, 7)})
    out = OutputVariable("y", {"A": 0.0, "B": 1.0})
    text = messages(FuzzySystem([var], out, ["if x is Z then y is A", "if x is F then y is B"]))
    assert "no term is active for x in [-2, -1] (coverage gap)" in text
    assert "no term is active for x in [1, 2] (coverage gap)" in text
    assert "term 'F' is 0 on the whole universe [-2, 2]" in text


def test_check_reports_uncovered_combinations() -> None:
    fis = FuzzySystem(two_inputs(), LAM, TABLE1_RULES[:-1])
    assert fis.check() == [
        "no rule covers: e is P and e_dot is P",
        "output 'lam': term 'VL' is not used by any rule",
    ]


def test_check_caps_the_list_of_uncovered_combinations() -> None:
    fis = FuzzySystem(two_inputs(), LAM, ["if e is N and e_dot is N then lam is VS"])
    problems = fis.check()
    assert sum(p.startswith("no rule covers") for p in problems) == 8
    assert "... and 0 more" not in messages(fis)
    fis3 = FuzzySystem(
        [*two_inputs(), InputVariable.npz("z", 1.0)], LAM, ["if e is N then lam is VS"]
    )
    assert "... and 10 more input term combinations covered by no rule" in messages(fis3)


def test_check_reports_duplicate_and_contradictory_rules() -> None:
    rules = [
        *TABLE1_RULES,
        "IF e IS N AND e_dot IS N THEN lam IS VS",
        "if e_dot is Z and e is Z then lam is L",
    ]
    text = messages(FuzzySystem(two_inputs(), LAM, rules))
    assert "rules[9] duplicates rules[0]: 'IF e IS N AND e_dot IS N THEN lam IS VS'" in text
    assert "rules[10] contradicts rules[4]: same antecedent, consequent 'L' vs 'M'" in text


def test_check_reports_unused_terms_and_inputs() -> None:
    out = OutputVariable("lam", {"S": 1.0, "M": 2.0, "L": 3.0, "X": 9.0}, default=2.0)
    rules = ["if e is N then lam is S", "if e is Z then lam is M"]
    problems = FuzzySystem(two_inputs(), out, rules).check()
    assert "input 'e': term 'P' is not used by any rule" in problems
    assert "input 'e_dot' is not used by any rule" in problems
    assert "output 'lam': term 'L' is not used by any rule" in problems
    assert "output 'lam': term 'X' is not used by any rule" in problems
    assert "no rule covers: e is P and e_dot is N" in problems


def test_check_reports_a_default_outside_the_hull() -> None:
    fis = table1().with_singletons({}, default=5.0)
    assert fis.check() == [
        "output 'lam': default 5 is outside the singletons' hull [0.1, 0.3] "
        "(info: it is returned only when no rule fires)"
    ]


def test_check_is_empty_for_a_complete_system() -> None:
    assert table1().check() == []


# ----------------------------------------------------------------------------- arrays and copies


def test_to_arrays() -> None:
    fis = FuzzySystem(
        [InputVariable.npz("e", 10.0), InputVariable("x", (0.0, 1.0), {"A": Triangle(0, 0.5, 1)})],
        LAM,
        ["if e is N and x is A then lam is VS", "if e is P then lam is VL"],
        conjunction="product",
        defuzzifier="max_aggregation",
        name="demo",
    )
    arr = fis.to_arrays()
    assert arr.lo.tolist() == [-10.0, 0.0] and arr.hi.tolist() == [10.0, 1.0]
    assert arr.mf.shape == (2, 3, 4) and arr.mf_open.shape == (2, 3, 2)
    assert arr.mf[0].tolist() == [[-10, -10, -10, 0], [-10, 0, 0, 10], [0, 10, 10, 10]]
    assert arr.mf_open[0].tolist() == [[True, False], [False, False], [False, True]]
    assert arr.mf[1].tolist() == [[0, 0.5, 0.5, 1], [0, 0, 0, 0], [0, 0, 0, 0]]
    assert not arr.mf_open[1].any()
    assert arr.n_terms.tolist() == [3, 1]
    assert arr.rules.tolist() == [[0, 0], [2, -1]]
    assert arr.rule_out.tolist() == [0, 4]
    assert arr.singletons.tolist() == [0.1, 0.15, 0.2, 0.25, 0.3]
    assert arr.default == 0.2 and arr.conjunction == 1 and arr.defuzzifier == 1
    assert arr.name == "demo" and arr.input_names == ("e", "x") and arr.output_name == "lam"
    assert arr.term_names == (("N", "Z", "P"), ("A",))
    assert arr.output_term_names == ("VS", "S", "M", "L", "VL")
    assert arr.rules.dtype == np.int64 and arr.mf.dtype == np.float64
    with pytest.raises(ValueError, match="read-only"):
        arr.mf[0, 0, 0] = 1.0
    assert table1().to_arrays().conjunction == 0 and table1().to_arrays().defuzzifier == 0


def test_with_singletons_and_with_options_copy() -> None:
    fis = table1()
    other = fis.with_singletons({"VL": 0.5}, default=0.25)
    assert other.output.singleton("VL") == 0.5 and other.output.default == 0.25
    assert fis.output.singleton("VL") == 0.3
    assert other.evaluate(e=10.0, e_dot=2.0) == 0.5
    with pytest.raises(FuzzyConfigError, match="unknown term 'XL' of output variable 'lam'"):
        fis.with_singletons({"XL": 1.0})
    prod = fis.with_options(conjunction="product", name="p")
    assert (prod.conjunction, prod.defuzzifier, prod.name) == ("product", "weighted_average", "p")
    assert prod.rules == fis.rules


def test_pickle_and_replace_keep_a_working_system() -> None:
    import pickle

    fis = table1(conjunction="product")
    restored = pickle.loads(pickle.dumps(fis))
    assert restored == fis
    assert restored.evaluate(e=2.5, e_dot=0.5) == fis.evaluate(e=2.5, e_dot=0.5)
    renamed = dataclasses.replace(fis, name="other")
    assert (
        renamed.name == "other"
        and renamed.to_arrays().rules.tolist() == fis.to_arrays().rules.tolist()
    )
