"""(a) FIS evaluation throughput: the paper's slope tuner (Table 1: 2 inputs x 3 terms, 9 rules, min,
weighted average of singletons) in fuzzysmc's C batch, its Python scalar and NumPy paths, and in
scikit-fuzzy ``control``, simpful and pyfuzzylite when they are installed.

All implementations get the same points, uniform inside the universes (e in (-10, 10) m, e_dot in
(-2, 2) m/s), where the shoulders of fuzzysmc equal the triangles the other libraries are given.
simpful and pyfuzzylite compute the same zero-order Sugeno weighted average (their agreement with
fuzzysmc is reported); scikit-fuzzy's ``control`` API has no singleton consequents and defuzzifies
by centroid over a discretised output universe, so it computes a different (smoothed) value.
pyfuzzylite is GPL: it is only ever imported here, never by fuzzysmc.
"""

from __future__ import annotations

import threading
from typing import Any

import numpy as np
from _common import Table, best_time, best_times, optional_import

import fuzzysmc
from fuzzysmc import native as cb
from fuzzysmc.build import build_fis

TERMS = {"N": (-2.0, -1.0, 0.0), "Z": (-1.0, 0.0, 1.0), "P": (0.0, 1.0, 2.0)}  # x half-range


def _slope_fis() -> Any:
    sc = fuzzysmc.load_scenario("paper_case1_fsmc_all")
    assert sc.controller.slope is not None
    return build_fis(sc.controller.slope, "slope")


def _rules(fis: Any) -> list[tuple[str, str, str]]:
    """(e term, e_dot term, output term) of each rule, in rule order."""
    arr = fis.to_arrays()
    out = []
    for r in range(arr.rules.shape[0]):
        i, j = (int(v) for v in arr.rules[r])
        out.append(
            (
                arr.term_names[0][i],
                arr.term_names[1][j],
                arr.output_term_names[int(arr.rule_out[r])],
            )
        )
    return out


def _plain_float(fis: Any) -> Any:
    """The slope system written by hand over Python floats (triangles N/Z/P on the clamped inputs,
    ``min``, weighted average): the limit ``FuzzySystem.evaluate`` is measured against."""
    names = ("N", "Z", "P")
    phi = dict(zip(fis.output.term_names, fis.output.values, strict=True))
    rules = [((names.index(a), names.index(b)), phi[o]) for a, b, o in _rules(fis)]
    (lo_e, hi_e), (lo_d, hi_d) = (v.universe for v in fis.inputs)
    re, rd, default = hi_e, hi_d, fis.output.default

    def plain(e: float, e_dot: float) -> float:
        e = min(max(e, lo_e), hi_e)
        ed = min(max(e_dot, lo_d), hi_d)
        me = (max(0.0, -e / re), 1.0 - abs(e) / re, max(0.0, e / re))
        md = (max(0.0, -ed / rd), 1.0 - abs(ed) / rd, max(0.0, ed / rd))
        num = den = 0.0
        for (i, j), p in rules:
            w = min(me[i], md[j])
            num += w * p
            den += w
        return num / den if den > 0.0 else default

    return plain


def _c_threads(arrays: Any, x: np.ndarray, n_threads: int) -> np.ndarray:
    y = np.empty(x.shape[0])
    bounds = np.linspace(0, x.shape[0], n_threads + 1).astype(int)

    def work(k: int) -> None:
        y[bounds[k] : bounds[k + 1]] = cb.fis_eval(arrays, x[bounds[k] : bounds[k + 1]])

    threads = [threading.Thread(target=work, args=(k,)) for k in range(n_threads)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return y


def _simpful(fis: Any) -> Any:
    sf = optional_import("simpful")
    if sf is None:
        return None
    fs = sf.FuzzySystem(show_banner=False, verbose=False)
    for name, r in (("e", 10.0), ("e_dot", 2.0)):
        sets = [
            sf.FuzzySet(function=sf.Triangular_MF(*(r * v for v in p)), term=t)
            for t, p in TERMS.items()
        ]
        fs.add_linguistic_variable(
            name, sf.LinguisticVariable(sets, concept=name, universe_of_discourse=[-r, r])
        )
    arr = fis.to_arrays()
    for t, v in zip(arr.output_term_names, arr.singletons, strict=True):
        fs.set_crisp_output_value(t, float(v))
    fs.add_rules([f"IF (e IS {a}) AND (e_dot IS {b}) THEN (lam IS {c})" for a, b, c in _rules(fis)])

    def evaluate(x: np.ndarray) -> np.ndarray:
        out = np.empty(x.shape[0])
        for k in range(x.shape[0]):
            fs.set_variable("e", float(x[k, 0]), verbose=False)
            fs.set_variable("e_dot", float(x[k, 1]), verbose=False)
            out[k] = fs.Sugeno_inference(["lam"], verbose=False)["lam"]
        return out

    return evaluate


def _fuzzylite(fis: Any) -> Any:
    fl = optional_import("fuzzylite")
    if fl is None:
        return None
    arr = fis.to_arrays()
    inputs = [
        fl.InputVariable(
            name=name,
            minimum=-r,
            maximum=r,
            lock_range=False,
            terms=[fl.Triangle(t, *(r * v for v in p)) for t, p in TERMS.items()],
        )
        for name, r in (("e", 10.0), ("e_dot", 2.0))
    ]
    output = fl.OutputVariable(
        name="lam",
        minimum=0.0,
        maximum=1.0,
        lock_range=False,
        lock_previous=False,
        default_value=float(arr.default),
        aggregation=None,
        defuzzifier=fl.WeightedAverage(),
        terms=[
            fl.Constant(t, float(v))
            for t, v in zip(arr.output_term_names, arr.singletons, strict=True)
        ],
    )
    engine = fl.Engine(name="slope", input_variables=inputs, output_variables=[output])
    engine.rule_blocks = [
        fl.RuleBlock(
            name="table1",
            conjunction=fl.Minimum(),
            disjunction=None,
            implication=None,
            activation=fl.General(),
            rules=[
                fl.Rule.create(f"if e is {a} and e_dot is {b} then lam is {c}", engine)
                for a, b, c in _rules(fis)
            ],
        )
    ]

    def evaluate(x: np.ndarray) -> np.ndarray:  # pyfuzzylite 8 evaluates numpy arrays at once
        engine.input_variable("e").value = x[:, 0]
        engine.input_variable("e_dot").value = x[:, 1]
        engine.process()
        return np.asarray(engine.output_variable("lam").value, dtype=np.float64).reshape(-1)

    return evaluate


def _skfuzzy(fis: Any) -> Any:
    if optional_import("skfuzzy") is None:
        return None
    import skfuzzy as fuzz
    from skfuzzy import control as ctrl

    arr = fis.to_arrays()
    ante = {}
    for name, r in (("e", 10.0), ("e_dot", 2.0)):
        a = ctrl.Antecedent(np.linspace(-r, r, 201), name)
        for t, p in TERMS.items():
            a[t] = fuzz.trimf(a.universe, [r * v for v in p])
        ante[name] = a
    lam = ctrl.Consequent(np.linspace(0.0, 0.4, 401), "lam")
    for t, v in zip(arr.output_term_names, arr.singletons, strict=True):
        lam[t] = fuzz.trimf(lam.universe, [float(v) - 0.01, float(v), float(v) + 0.01])
    rules = [ctrl.Rule(ante["e"][a] & ante["e_dot"][b], lam[c]) for a, b, c in _rules(fis)]
    sim = ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules))

    def evaluate(x: np.ndarray) -> np.ndarray:
        out = np.empty(x.shape[0])
        for k in range(x.shape[0]):
            sim.input["e"] = float(x[k, 0])
            sim.input["e_dot"] = float(x[k, 1])
            sim.compute()
            out[k] = sim.output["lam"]
        return out

    return evaluate


def run(quick: bool) -> Table:
    fis = _slope_fis()
    arrays = fis.to_arrays()
    rng = np.random.default_rng(0)
    n_big = 200_000 if quick else 2_000_000
    x = np.column_stack([rng.uniform(-10, 10, n_big), rng.uniform(-2, 2, n_big)])
    x[0] = (0.0, 0.0)
    ref = cb.fis_eval(arrays, x)
    table = Table(
        "(a) FIS evaluation: slope tuner of Table 1 (2 inputs x 3 terms, 9 rules)",
        baseline="fuzzysmc C batch, 1 thread",
    )

    def add(name: str, fn: Any, n: int, note: str, repeat: int = 3) -> None:
        xs = x[:n]
        y = fn(xs)
        dev = float(np.max(np.abs(np.asarray(y) - ref[:n])))
        t = best_time(lambda: fn(xs), repeat=repeat)
        table.add(name, n / t, "eval/s", f"{note}; max abs diff vs C {dev:.1e} (n = {n:,})")

    add(
        "fuzzysmc C batch, 1 thread",
        lambda xs: cb.fis_eval(arrays, xs),
        n_big,
        "fsmc_fis_eval_many",
    )
    add(
        "fuzzysmc C batch, 2 threads",
        lambda xs: _c_threads(arrays, xs, 2),
        n_big,
        "two ctypes calls, GIL released",
    )
    add(
        "fuzzysmc NumPy vectorised",
        lambda xs: fis.evaluate_array(e=xs[:, 0], e_dot=xs[:, 1]),
        n_big // 4,
        "FuzzySystem.evaluate_array",
    )
    n_scalar = 4_000 if quick else 40_000
    plain = _plain_float(fis)
    xs = x[:n_scalar]
    pts = [(float(a), float(b)) for a, b in xs]
    pair = {  # timed in interleaved rounds: both see the same machine load
        "fuzzysmc Python scalar": (
            lambda: [fis.evaluate(e=a, e_dot=b) for a, b in pts],
            "FuzzySystem.evaluate per point",
        ),
        "plain-float Python, hand-written": (
            lambda: [plain(a, b) for a, b in pts],
            "the same system coded by hand (triangles, min, weighted average)",
        ),
    }
    times = best_times({name: fn for name, (fn, _) in pair.items()}, rounds=5)
    for name, (fn, note) in pair.items():
        dev = float(np.max(np.abs(np.asarray(fn()) - ref[:n_scalar])))
        table.add(
            name,
            n_scalar / times[name],
            "eval/s",
            f"{note}; max abs diff vs C {dev:.1e} (n = {n_scalar:,}); interleaved rounds",
        )
    r = table.value("plain-float Python, hand-written") / table.value("fuzzysmc Python scalar")
    table.notes.append(
        f"FuzzySystem.evaluate / hand-written plain float: {r:.2f}x the time per evaluation "
        "(target <= 2)."
    )
    for label, factory, n, note in (
        (
            "pyfuzzylite (vectorised)",
            _fuzzylite,
            n_big // 20,
            "Engine.process on arrays; GPL, benchmark only",
        ),
        ("simpful (scalar)", _simpful, 1_000 if quick else 5_000, "Sugeno_inference per point"),
        (
            "scikit-fuzzy control (scalar)",
            _skfuzzy,
            100 if quick else 500,
            "centroid over 401 points: other values",
        ),
    ):
        try:
            fn = factory(fis)
        except ImportError as exc:  # installed but missing one of its own dependencies
            fn = None
            label = f"{label} ({exc})"
        if fn is None:
            table.notes.append(f"{label}: not installed (pip install '.[bench]').")
            continue
        try:
            add(label, fn, n, note, repeat=2)
        except Exception as exc:  # an optional library's API drift must not stop the run
            table.notes.append(f"{label}: failed ({type(exc).__name__}: {exc}).")
    return table
