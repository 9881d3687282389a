"""(c) Batch throughput of the C backend: N = 1, 100, 10 000 runs of the paper's case 1 (combined
FSMC and conventional SMC, each run with its own noise seed) in one call of the batch entry point
(``fuzzysmc.native.Batch``, metrics accumulated online, no traces), on 1 and 2 threads; the same
batches on the baseline runtime (``_baseline.py``: the runtime before the throughput work, built
from git) in the same run, interleaved, with the speed-up and a bit-for-bit check of the metrics;
and the tune-suite's time projected from these rates.

The rate is plant + controller steps per second: one controller step and one plant step per
control period, the plant step being ``substeps`` RK4 steps. It is measured with ``substeps = 1``
(one RK4 step per period: the rate of the loop itself) and with the paper's ``substeps = 10``
(RK4 at 1 kHz, what the tune-suite runs). Building the runs and drawing the noise (Python) is not
timed.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import Any

from _baseline import baseline_library
from _common import Table, best_time, fmt

import fuzzysmc
from fuzzysmc import cbackend
from fuzzysmc import native as cb
from fuzzysmc.plan import run_spec

SUITE = dict(kinds=6, vehicles=3, budget=1000, samples=16, validation=64, steps=6000, substeps=10)
"""One replicate of the full tune-suite: kinds x vehicles cells of ``budget`` candidates of
``samples`` runs, plus the tuned and the hand-picked candidate on ``validation`` runs; a run is
60 s at 100 Hz with RK4 at 1 kHz."""
REPLICATES = 10  # the verdict run: tune-suite --replicates 10 with mismatch


def _batch(
    lib: cb.CLib, name: str, n_runs: int, t_final: float, substeps: int, lag: float = 0.0
) -> cb.Batch:
    over: dict[str, Any] = {
        "simulation.t_final": t_final,
        "simulation.substeps": substeps,
        "disturbance.hold": 0.1,
    }
    if lag > 0.0:
        over["actuator.tau"] = lag
    sc = fuzzysmc.load_scenario(name, overrides=over)
    timing = sc.simulation.timing
    base = run_spec(sc)
    runs = [replace(base, seed=1 + i) for i in range(n_runs)]
    arr, noise, _realism = cbackend.runs_array(lib, runs, timing)  # no extensions
    cfg = cbackend.controller_config(sc.controller, timing.dt)
    return cb.Batch(cfg, arr, noise, timing.n_steps, timing.dt, timing.substeps, lib=lib)


def _rates(quick: bool) -> Table:
    sizes = (1, 100, 10_000)
    steps_per_run = 200 if quick else 1_000  # 2 s or 10 s at 100 Hz
    table = Table(
        f"(c) Batch throughput (C backend, metrics only, {steps_per_run:,} steps per run)",
        baseline="FSMC, N = 10,000, 2 threads, substeps = 1",
    )
    lib = cb.load_library()
    for substeps in (1,) if quick else (1, 10):
        for name, label in (("paper_case1_fsmc_all", "FSMC"), ("paper_case1_smc", "SMC")):
            if substeps > 1 and label == "SMC":
                continue
            for n in sizes:
                b = _batch(lib, name, n, steps_per_run * 0.01, substeps)
                for threads in (1, 2):
                    if n == 1 and threads == 2:
                        continue
                    t = best_time(
                        lambda b=b, threads=threads: b.run("metrics", n_threads=threads),
                        repeat=3 if n < 10_000 else (1 if quick or substeps > 1 else 2),
                        min_time=0.05,
                    )
                    rate = n * b.n_steps / t
                    plural = "s" if threads > 1 else ""
                    table.add(
                        f"{label}, N = {n:,}, {threads} thread{plural}, substeps = {substeps}",
                        rate,
                        "steps/s",
                        f"{rate * substeps:.3e} RK4 steps/s; {t * 1e3:.3g} ms per call",
                    )
    best = table.value("FSMC, N = 10,000, 2 threads, substeps = 1")
    table.notes.append(
        f"Target: batch >= 3e7 plant+controller steps/s on 2 threads: {best:.3e} steps/s "
        "(FSMC, substeps = 1)."
    )
    return table


@dataclass
class Case:
    label: str
    name: str
    substeps: int
    threads: int
    lag: float = 0.0


def _cases(quick: bool) -> list[Case]:
    cases = []
    for substeps in (1,) if quick else (1, 10):
        for name, label in (("paper_case1_fsmc_all", "FSMC"), ("paper_case1_smc", "SMC")):
            for threads in (1, 2):
                cases.append(Case(label, name, substeps, threads))
    if not quick:
        for threads in (1, 2):
            cases.append(Case("FSMC, lag 0.1 s", "paper_case1_fsmc_all", 10, threads, 0.1))
    return cases


def _case_name(c: Case) -> str:
    return f"{c.label}, {c.threads} thread{'s' * (c.threads > 1)}, substeps = {c.substeps}"


def _before_after(quick: bool) -> tuple[Table, dict[str, tuple[float, float]], str]:
    """Speed-up per case (after / before), and {case: (rate after, rate before)}."""
    base, what = baseline_library()
    n_runs = 100 if quick else 2_000
    steps = 200 if quick else 1_000
    table = Table(
        f"(c) Batch throughput before and after: N = {n_runs:,} runs of {steps:,} steps, "
        "metrics only"
    )
    rates: dict[str, tuple[float, float]] = {}
    if base is None:
        table.notes.append(f"Not measured: {what}.")
        return table, rates, what
    new = cb.load_library()
    for c in _cases(quick):
        pair = {
            lab: _batch(lib, c.name, n_runs, steps * 0.01, c.substeps, c.lag)
            for lab, lib in (("after", new), ("before", base))
        }
        best = dict.fromkeys(pair, float("inf"))
        out: dict[str, Any] = {}
        for _ in range(2 if quick else 3):  # interleaved rounds: both see the same load
            for lab, b in pair.items():
                t0 = time.perf_counter()
                out[lab] = b.run("metrics", n_threads=c.threads)["metrics"]
                best[lab] = min(best[lab], time.perf_counter() - t0)
        a, b = out["after"], out["before"]  # every field bit for bit (not the padding)
        same = all(a[f].tobytes() == b[f].tobytes() for f in a.dtype.names or ())
        r_after = n_runs * steps / best["after"]
        r_before = n_runs * steps / best["before"]
        rates[_case_name(c)] = (r_after, r_before)
        table.add(
            _case_name(c),
            r_after / r_before,
            "× faster",
            f"after {r_after:.3e}, before {r_before:.3e} steps/s; metrics bit-identical: "
            f"{'yes' if same else 'NO'}",
        )
    table.notes.append(
        f"Before: {what}. After: this build ({new.path}). Each case is timed in interleaved "
        "rounds (best of the rounds), so that both see the same machine load; the speed-up is "
        "the ratio of the two rates. 'Lag 0.1 s': an actuator lag, as the mismatch axis draws "
        "one, takes the general RK4 path."
    )
    return table, rates, what


def _projection(rates: dict[str, tuple[float, float]], what: str) -> Table:
    """Minutes of the tune-suite's C runtime from the measured rates (substeps = 10)."""
    s = SUITE
    cands = s["budget"] + 2 * s["validation"] / s["samples"]  # candidates of `samples` runs
    steps = s["kinds"] * s["vehicles"] * cands * s["samples"] * s["steps"]
    table = Table(
        f"(c) Tune-suite projection from the batch rate: one replicate = {s['kinds']} kinds x "
        f"{s['vehicles']} vehicles x ({s['budget']} + validation) candidates x {s['samples']} "
        f"runs x {s['steps']:,} steps = {steps:.3e} steps; the verdict = {REPLICATES} replicates "
        "with mismatch"
    )
    table.lower_is_better = True
    if not rates:
        table.notes.append(f"Not measured: {what}.")
        return table
    for w in (1, 2):
        th = f"{w} thread{'s' * (w > 1)}"
        fsmc = rates.get(f"FSMC, {th}, substeps = 10")
        smc = rates.get(f"SMC, {th}, substeps = 10")
        lag = rates.get(f"FSMC, lag 0.1 s, {th}, substeps = 10")
        if fsmc is None or smc is None or lag is None:
            continue
        for i, when in ((0, "after"), (1, "before")):
            # one kind in six is fuzzy (FSMC rate), five run at about the SMC rate
            secs = steps * (1 / 6 / fsmc[i] + 5 / 6 / smc[i])
            mismatch = fsmc[i] / lag[i]  # the lag's cost on the loop
            verdict = REPLICATES * secs * mismatch
            label = f"{w} worker{'s' * (w > 1)}, {when}"
            table.add(
                f"one replicate, {label}",
                secs / 60,
                "min",
                f"{'met' if secs <= 900 else 'not met'} (<= 15 min); "
                f"verdict ({REPLICATES} replicates, mismatch x{mismatch:.2f}): "
                f"{fmt(verdict / 60)} min = {fmt(verdict / 3600)} h",
            )
    table.baseline = "one replicate, 1 worker, before"
    table.notes.append(
        "The C runtime alone (the floor: no optimiser, set-up or storage; part (f) measures "
        "those, in process and on 1 and 2 Dask workers). A worker is one single-threaded batch, "
        "so w workers run at the w-thread rate. Kinds: the FSMC rate for the fuzzy kind, the SMC "
        "rate for the five others. Mismatch: the verdict's runs draw an actuator lag, whose cost "
        "is the measured ratio FSMC / FSMC with lag; its other axes (masses, damping, weight, "
        "thrust scale) change numbers, not the work per step. The time scales as 1/workers on a "
        "Dask cluster (`--scheduler`)."
    )
    return table


def run(quick: bool) -> Table:
    """Part (c): the rate table; the before/after and projection tables go into its notes."""
    table = _rates(quick)
    ba, rates, what = _before_after(quick)
    proj = _projection(rates, what)
    table.notes += [ba.markdown(), proj.markdown()]
    return table
