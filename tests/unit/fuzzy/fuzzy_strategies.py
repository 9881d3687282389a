"""Hypothesis strategies and reference helpers shared by the fuzzy tests."""

from __future__ import annotations

import itertools

import numpy as np
from hypothesis import strategies as st

from fuzzysmc.fuzzy import (
    FISArrays,
    FuzzySystem,
    InputVariable,
    OutputVariable,
    Rule,
    Trapezoid,
)

coordinate = st.floats(-100.0, 100.0, allow_nan=False, allow_infinity=False)
width = st.one_of(st.just(0.0), st.floats(1e-3, 50.0, allow_nan=False, allow_infinity=False))


@st.composite
def trapezoids(draw: st.DrawFn) -> Trapezoid:
    """Any valid canonical trapezoid, vertical edges and shoulders included."""
    a = draw(coordinate)
    w1, w2, w3 = draw(width), draw(width), draw(width)
    open_left, open_right = draw(st.sampled_from([(False, False), (True, False), (False, True)]))
    if open_left and w3 == 0.0:  # repair degenerate draws instead of filtering them out
        w3 = 1.0
    elif open_right and w1 == 0.0:
        w1 = 1.0
    elif w1 + w2 + w3 == 0.0:
        w2 = 1.0
    b = a + w1
    c = b + w2
    d = c + w3
    return Trapezoid(a, b, c, d, open_left, open_right)


@st.composite
def points_for(draw: st.DrawFn, mf: Trapezoid) -> float:
    """A point near ``mf``: anywhere, or exactly one of its breakpoints."""
    return draw(
        st.one_of(
            st.floats(-250.0, 250.0, allow_nan=False, allow_infinity=False),
            st.sampled_from(mf.canonical()[:4]),
        )
    )


@st.composite
def systems(draw: st.DrawFn, max_inputs: int = 3) -> FuzzySystem:
    """A random system: 1-3 inputs of 1-4 random terms, random rules with don't-cares."""
    n_inputs = draw(st.integers(1, max_inputs))
    inputs = []
    for i in range(n_inputs):
        lo = draw(st.floats(-50.0, 0.0))
        hi = lo + draw(st.floats(0.5, 100.0))
        terms = draw(st.lists(trapezoids(), min_size=1, max_size=4))
        inputs.append(InputVariable(f"x{i}", (lo, hi), {f"T{t}": mf for t, mf in enumerate(terms)}))
    singletons = draw(st.lists(coordinate, min_size=1, max_size=5))
    output = OutputVariable("y", {f"O{t}": v for t, v in enumerate(singletons)}, draw(coordinate))
    n_rules = draw(st.integers(1, 8))
    rules = []
    for _ in range(n_rules):
        mask = draw(st.lists(st.booleans(), min_size=n_inputs, max_size=n_inputs))
        if not any(mask):
            mask[draw(st.integers(0, n_inputs - 1))] = True
        antecedents = tuple(
            (v.name, v.term_names[draw(st.integers(0, v.n_terms - 1))])
            for v, used in zip(inputs, mask, strict=True)
            if used
        )
        consequent = ("y", output.term_names[draw(st.integers(0, output.n_terms - 1))])
        rules.append(Rule(antecedents, consequent))
    return FuzzySystem(
        inputs,
        output,
        rules,
        conjunction=draw(st.sampled_from(["min", "product"])),
        defuzzifier=draw(st.sampled_from(["weighted_average", "max_aggregation"])),
    )


@st.composite
def system_and_points(
    draw: st.DrawFn, n_points: int = 6
) -> tuple[FuzzySystem, dict[str, list[float]]]:
    """A random system and points for each input (in and beyond the universe, breakpoints)."""
    fis = draw(systems())
    points: dict[str, list[float]] = {}
    for v in fis.inputs:
        candidates = [
            v.lo,
            v.hi,
            *itertools.chain.from_iterable(mf.breakpoints() for _, mf in v.terms),
        ]
        points[v.name] = draw(
            st.lists(
                st.one_of(
                    st.floats(v.lo - 20.0, v.hi + 20.0, allow_nan=False),
                    st.sampled_from(candidates),
                ),
                min_size=n_points,
                max_size=n_points,
            )
        )
    return fis, points


def reference_membership(x: float, mf: tuple[float, ...], open_: tuple[bool, bool]) -> float:
    """architecture.md, "Fuzzy inference", step 2, written out from the text."""
    a, b, c, d = mf
    if x < b:
        return 1.0 if open_[0] else (0.0 if x <= a else (x - a) / (b - a))
    if x <= c:
        return 1.0
    return 1.0 if open_[1] else (0.0 if x >= d else (d - x) / (d - c))


def evaluate_from_arrays(arr: FISArrays, xs: list[float]) -> float:
    """Evaluate the array form as the C runtime does (architecture.md, steps 1-5)."""
    n_inputs = len(arr.lo)
    clamped = [min(max(xs[i], float(arr.lo[i])), float(arr.hi[i])) for i in range(n_inputs)]
    mu = [
        [
            reference_membership(
                clamped[i],
                tuple(float(v) for v in arr.mf[i, t]),
                (bool(arr.mf_open[i, t, 0]), bool(arr.mf_open[i, t, 1])),
            )
            for t in range(int(arr.n_terms[i]))
        ]
        for i in range(n_inputs)
    ]
    strengths = []
    for r in range(arr.rules.shape[0]):
        w = None
        for i in range(n_inputs):
            t = int(arr.rules[r, i])
            if t < 0:
                continue
            m = mu[i][t]
            if w is None:
                w = m
            elif arr.conjunction == 1:
                w = w * m
            else:
                w = min(w, m)
        assert w is not None
        strengths.append(w)
    if arr.defuzzifier == 0:
        weights = strengths
        values = [float(arr.singletons[int(t)]) for t in arr.rule_out]
    else:
        weights = [0.0] * len(arr.singletons)
        for w, t in zip(strengths, arr.rule_out, strict=True):
            weights[int(t)] = max(weights[int(t)], w)
        values = [float(v) for v in arr.singletons]
    num = 0.0
    den = 0.0
    for w, v in zip(weights, values, strict=True):
        num += w * v
        den += w
    return num / den if den > 0.0 else arr.default


def as_array(values: list[float]) -> np.ndarray:
    return np.asarray(values, dtype=np.float64)
