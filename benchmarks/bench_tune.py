"""Tuning throughput: candidate evaluations per second in process, on 1 and 2 Dask workers, against
the evaluator it replaced; where the time goes; the ``tune-suite`` target at 6 kinds x 3 vehicles x
1000 candidates x 16 samples (< 15 min on this 2-core machine), projected or (``--full``) measured.

    python benchmarks/bench_tune.py                  # projection, about 3 min
    python benchmarks/bench_tune.py --quick          # one vehicle, tiny budget (CI smoke)
    python benchmarks/bench_tune.py --full           # the real 18 000 candidates (15-25 min)
    python benchmarks/run.py --only f                # the same table in the benchmark report

Each cell (controller kind x vehicle, on ``suite_paper_case1`` with the vehicle's model, thrusters
and controller model) is tuned by CMA-ES (``run_tune``: optimiser, scoring, Parquet storage) with
``--budget`` candidates of ``--samples`` runs: in process (the default of ``fuzzysmc tune`` and
``tune-suite``: candidates on one thread per CPU, each in a single-threaded C batch), and on a local
Dask cluster of 1 and of 2 single-threaded workers (started once, start-up excluded). On the same
candidates, in the same run, the baseline is the evaluator used before: the Monte Carlo
evaluator (``reference_metrics``: a scenario per run, checked and converted to C structs for every
candidate, the C runtime's own threads), whose numbers the new one reproduces bit for bit (checked
here too). "Where the time goes" profiles the serial evaluation of those candidates.
"""

from __future__ import annotations

import argparse
import cProfile
import math
import os
import pstats
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from _common import Table

import fuzzysmc
from fuzzysmc.scenario import Scenario, scenario_from_dict
from fuzzysmc.scenario.kinds import TUNE_KINDS
from fuzzysmc.scenario.vehicle import vehicle_tables
from fuzzysmc.tune import make_problem, run_tune, tune
from fuzzysmc.tune.engine import open_cluster
from fuzzysmc.tune.problem import evaluate_candidates, reference_metrics
from fuzzysmc.vehicles import load_vehicle

BASE = "suite_paper_case1"
VEHICLES = ("paper", "remus100", "bluerov2_heavy")
TARGET = dict(kinds=6, vehicles=3, budget=1000, samples=16, minutes=15.0)
REPLICATES = 10  # tune-suite --replicates 10: the verdict run, REPLICATES times one replicate
VALIDATION = 64  # tune-suite's default held-out runs, for the tuned and the hand-picked candidate


def vehicle_scenario(base: Scenario, name: str) -> Scenario:
    """``base`` with vehicle ``name``'s plant, thrusters and controller model over its own."""
    data = base.to_dict()
    for section, values in vehicle_tables(load_vehicle(name)).items():
        if section == "controller":
            data["controller"]["nominal"].update(values["nominal"])
        else:
            data.setdefault(section, {}).update(values)
    data["name"] = f"{base.name}_{name}"
    return scenario_from_dict(data)


@dataclass
class Cell:
    kind: str
    vehicle: str
    rates: dict[str, float]  # cand/s by path (wall clock)
    cpu: dict[str, float]  # CPU seconds of this process per candidate, by path (in process only)
    split: dict[str, float]  # CPU seconds per candidate (serial, profiled) by part
    identical: bool


def _profile(problem: Any, units: list[list[float]], runs: list[int]) -> dict[str, float]:
    """Serial evaluation of ``units`` under cProfile (CPU time): seconds per candidate by part."""
    prof = cProfile.Profile(time.process_time)
    prof.enable()
    evaluate_candidates(problem, units, runs, threads=1)
    prof.disable()
    st: dict[Any, Any] = pstats.Stats(prof).stats  # type: ignore[attr-defined]

    def cum(fn: str, file: str = "") -> float:
        return sum(v[3] for k, v in st.items() if k[2] == fn and k[0].endswith(file))

    total = cum("evaluate_candidates")
    c = cum("run", os.path.join("native", "batch.py"))
    structs = cum("prepare_controller")
    n = len(units)
    return {
        "C runtime (fsmc_sim_batch)": c / n,
        "controller structs (FIS built)": structs / n,
        "batch set-up and metrics (Python)": (total - c - structs) / n,
    }


def _cell(
    sc: Scenario,
    kind: str,
    vehicle: str,
    budget: int,
    samples: int,
    clients: Sequence[tuple[str, Any]],
) -> Cell:
    p = make_problem(sc, kind, samples=samples, validation=0)
    runs = list(p.train_runs())
    rates: dict[str, float] = {}
    cpu: dict[str, float] = {}

    def timed(path: str, n: int, fn: Any) -> Any:
        t, c = time.perf_counter(), time.process_time()
        out = fn()
        rates[path] = n / (time.perf_counter() - t)
        cpu[path] = (time.process_time() - c) / n
        return out

    with tempfile.TemporaryDirectory() as tmp:
        here = Path(tmp) / "here"
        h = timed("run_tune, in process", budget, lambda: run_tune(p, here, budget=budget))
        for label, client in clients:
            t = time.perf_counter()
            run_tune(p, Path(tmp) / label, budget=budget, client=client)
            rates[f"run_tune, {label}"] = budget / (time.perf_counter() - t)
    units = [list(u) for u in h.units]
    n = len(units)
    cpus = os.cpu_count() or 1
    ref = timed("baseline evaluator", n, lambda: reference_metrics(p, units, runs, threads=cpus))
    got = None
    for th in (1, 2):
        label = f"evaluator, {th} thread{'s' * (th > 1)}"
        got = timed(label, n, lambda th=th: evaluate_candidates(p, units, runs, threads=th))
    split = _profile(p, units, runs)
    split["engine (optimiser, scoring, storage)"] = max(
        0.0, cpu["run_tune, in process"] - cpu["evaluator, 2 threads"]
    )
    assert got is not None
    return Cell(kind, vehicle, rates, cpu, split, got.tobytes() == ref.tobytes())


def _full(scenarios: dict[str, Scenario], samples: int, budget: int) -> dict[str, float]:
    """Every cell tuned and validated as tune-suite does (in process, no figures): wall times."""
    out: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for vehicle, sc in scenarios.items():
            for kind in TUNE_KINDS:
                p = make_problem(sc, kind, samples=samples, validation=VALIDATION)
                t = time.perf_counter()
                tune(p, Path(tmp) / vehicle / kind, budget=budget, workers=0, figures=False)
                out[f"{kind} / {vehicle}"] = time.perf_counter() - t
                print(f"  full: {kind} / {vehicle}: {out[f'{kind} / {vehicle}']:.1f} s", flush=True)
    return out


def measure(
    *, budget: int, samples: int, vehicles: Sequence[str], dask: bool, full: bool
) -> tuple[Table, Table, Table, str]:
    base = fuzzysmc.load_scenario(BASE)
    scenarios = {v: vehicle_scenario(base, v) for v in vehicles}
    clients: list[tuple[str, Any]] = []
    closers: list[Any] = []
    load0 = os.getloadavg()[0]
    t_start = time.perf_counter()
    try:
        if dask:
            for n in (1, 2):
                client, cluster, _ = open_cluster(n, None)
                clients.append((f"{n} Dask worker{'s' * (n > 1)}", client))
                closers += [client, cluster]
        warm = make_problem(scenarios[vehicles[0]], "smc", samples=2, validation=0)
        with tempfile.TemporaryDirectory() as tmp:  # imports, the library, the optimiser
            run_tune(warm, Path(tmp) / "w", budget=3, workers=0)
        cells = [
            _cell(sc, kind, v, budget, samples, clients)
            for v, sc in scenarios.items()
            for kind in TUNE_KINDS
        ]
    finally:
        for c in closers:
            c.close()
    paths = list(cells[0].rates)
    rates = Table(
        f"(f) Tuning: candidate evaluations per second ({budget} candidates x {samples} runs "
        f"per cell, {len(cells)} cells: {len(TUNE_KINDS)} kinds x {', '.join(vehicles)})",
        baseline="baseline evaluator",
    )
    for path in paths:  # harmonic mean over the cells: the rate of the whole suite
        r = len(cells) / sum(1.0 / c.rates[path] for c in cells)
        per_kind = ", ".join(
            f"{k} {len(vehicles) / sum(1.0 / c.rates[path] for c in cells if c.kind == k):.1f}"
            for k in TUNE_KINDS
        )
        rates.add(path, r, "cand/s", per_kind)
    ok = all(c.identical for c in cells)
    rates.notes.append(
        "Per kind in the notes (harmonic mean over the vehicles). Baseline: the Monte Carlo "
        "evaluator on the same candidates, in this run. Evaluator rows: evaluate_candidates alone "
        f"(no optimiser or storage). New vs baseline numbers bit-identical: {'yes' if ok else 'NO'}."
    )
    # the target: every cell's measured rate scaled to 1000 candidates, + validation runs
    n_target = TARGET["kinds"] * TARGET["vehicles"]
    scale = n_target / len(cells)
    val_cands = 2 * VALIDATION / samples  # the tuned and the hand-picked, re-run on 64 runs
    target = Table(
        "(f) Tuning: tune-suite target, 6 kinds x 3 vehicles x 1000 candidates x 16 runs"
    )
    target.lower_is_better = True
    per_cell = (TARGET["budget"] + val_cands) * TARGET["samples"] / samples  # candidates of 16 runs
    limit = 60 * TARGET["minutes"]

    def add(name: str, secs: float, note: str = "") -> None:
        met = "met" if secs <= limit else "not met"
        verdict = f"verdict ({REPLICATES} replicates): {REPLICATES * secs / 3600:.2g} h"
        target.add(name, secs / 60, "min", f"{met}; {verdict}{'; ' + note if note else ''}")

    for path in [p for p in paths if p.startswith("run_tune")] + ["baseline evaluator"]:
        secs = scale * sum(per_cell / c.rates[path] for c in cells)
        name = path.removeprefix("run_tune, ")
        note = "at this load"
        if path == "baseline evaluator":
            name, note = "baseline evaluator (evaluation only)", "before this change, at this load"
        add(f"projected, {name}", secs, note)
    cores = min(2, os.cpu_count() or 1)
    for path, name in (
        ("run_tune, in process", "in process"),
        ("baseline evaluator", "baseline evaluator"),
    ):
        secs = scale * sum(per_cell * c.cpu[path] for c in cells) / cores
        add(f"projected, {name}, {cores} free cores (CPU time / {cores})", secs, "no other load")
    c_core = sum(c.split["C runtime (fsmc_sim_batch)"] for c in cells) / len(cells)
    add(
        f"C runtime alone, {cores} free cores",
        n_target * per_cell * c_core / cores,
        "the floor of this runtime",
    )
    if full:
        walls = _full(scenarios, TARGET["samples"], TARGET["budget"])
        secs = sum(walls.values()) * n_target / len(walls)
        met = "met" if secs <= 60 * TARGET["minutes"] else "not met"
        target.add("measured (--full), in process", secs / 60, "min", met)
    target.baseline = "projected, in process"
    target.notes.append(
        f"Projected from each cell's rate at {budget} candidates ({samples} runs each, scaled to "
        f"16) plus {VALIDATION}-run validation of the tuned and the hand-picked candidate. 'At this "
        "load': wall-clock rates on this shared machine now; 'free cores': the CPU time this "
        "process spent, spread over the cores (what an idle machine would take, imbalance "
        "aside). Early CMA-ES generations hold more diverging (cheaper) candidates than late "
        "ones, so a real run may be slower. Target: < 15 min for one replicate. The verdict "
        f"({REPLICATES} replicates) is {REPLICATES} times one replicate; with mismatch its runs "
        "cost the lag factor of part (c) more. On a Dask cluster (--scheduler) it divides by the "
        "workers as the 1 -> 2 local workers rows do."
    )
    where = Table(
        "(f) Tuning: where the time goes (CPU ms per candidate, serial evaluation profiled, "
        "mean over the cells)"
    )
    where.lower_is_better = True
    parts = list(cells[0].split)
    for part in parts:
        ms = 1e3 * sum(c.split[part] for c in cells) / len(cells)
        by_kind = ", ".join(
            f"{k} {1e3 * sum(c.split[part] for c in cells if c.kind == k) / len(vehicles):.1f}"
            for k in TUNE_KINDS
        )
        where.add(part, ms, "ms", by_kind)
    total = sum(r.value for r in where.rows)
    for r in where.rows:
        r.note = f"{100 * r.value / total:.0f} %; {r.note}"
    where.notes.append(
        f"CPU milliseconds per candidate of {samples} runs: the serial evaluation under cProfile "
        "(C runtime, structs, set-up), and the in-process engine's CPU time beyond the "
        "evaluation. In process, the candidates run on one thread per CPU, so the Python parts "
        "of one overlap the C of the other."
    )
    note = (
        f"load average {load0:.2f} at the start, {os.getloadavg()[0]:.2f} at the end; "
        f"{time.perf_counter() - t_start:.0f} s"
    )
    return rates, target, where, note


def run(quick: bool) -> Table:
    """Part (f) of ``benchmarks/run.py``: one table (the other two go into its notes)."""
    if quick:
        rates, target, where, note = measure(
            budget=8, samples=4, vehicles=("paper",), dask=False, full=False
        )
    else:
        rates, target, where, note = measure(
            budget=24, samples=16, vehicles=VEHICLES, dask=True, full=False
        )
    rates.notes += [target.markdown(), where.markdown(), f"_{note}._"]
    return rates


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--budget", type=int, default=24, help="candidates per cell (projection)")
    ap.add_argument("--samples", type=int, default=16, help="runs per candidate")
    ap.add_argument("--vehicles", default=",".join(VEHICLES))
    ap.add_argument("--no-dask", action="store_true", help="in process only")
    ap.add_argument("--quick", action="store_true", help="paper vehicle, 8 candidates x 4 runs")
    ap.add_argument("--full", action="store_true", help="also run the 18 000 candidates")
    a = ap.parse_args(argv)
    if a.quick:
        a.budget, a.samples, a.vehicles, a.no_dask = 8, 4, "paper", True
    rates, target, where, note = measure(
        budget=a.budget,
        samples=a.samples,
        vehicles=tuple(a.vehicles.split(",")),
        dask=not a.no_dask,
        full=a.full,
    )
    print("\n\n".join([rates.markdown(), target.markdown(), where.markdown(), f"_{note}._"]))
    return 0 if math.isfinite(rates.rows[0].value) else 1


if __name__ == "__main__":
    sys.exit(main())
