"""``tune-suite``: every controller kind tuned with the same budget, samples and constraints on
each suite scenario and each shipped vehicle, and the tuned leaderboard beside the hand-picked one.

Loops: vehicle (:data:`fuzzysmc.suite.definition.SUITE_VEHICLES`) × that vehicle's suite scenarios
× controller kind. Each cell is a :func:`fuzzysmc.tune.tune` directory ``DIR/<scenario>/<kind>/``
(resumable; a designed vehicle's scenario key is the vehicle's name: ``DIR/remus100/smc/``), with
the figure ``DIR/plots/pareto_<scenario>.png``. Constraints are the same on every cell, with one
per-vehicle unit: a limit written as a multiple of ``thrust`` (``u_peak <= thrust``,
``chattering <= 0.5*thrust``) is that multiple of the scenario's full thrust — its
``actuator.thrust_max`` (the vehicle file's larger thrust limit), or for an ideal thruster the
paper's 400 N step thrust (:data:`fuzzysmc.design.PAPER_STEP_THRUST`); the resolved constraints of
every cell are in the leaderboard. The leaderboard compares, on the validation runs (the same
held-out runs for every controller of a scenario), the mean of the first objective's metric of
the tuned and the hand-picked controller with 95 % BCa bootstrap intervals
(:func:`fuzzysmc.stats.mean_ci`), and the paired difference of tuned fsmc minus tuned smc
(:func:`fuzzysmc.stats.paired_mean_difference_ci`).
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from fuzzysmc.design import PAPER_STEP_THRUST
from fuzzysmc.jsonio import json_text
from fuzzysmc.montecarlo.plots import pyplot, save_figure
from fuzzysmc.montecarlo.store import write_atomic
from fuzzysmc.numtext import NAN_MARK, number_text
from fuzzysmc.outlock import output_lock
from fuzzysmc.scenario import ControllerSpec, Scenario, ScenarioError
from fuzzysmc.scenario.kinds import TUNE_KINDS
from fuzzysmc.scenario.montecarlo import MismatchSpec
from fuzzysmc.stats import mean_ci, paired_mean_difference_ci
from fuzzysmc.suite.definition import (
    SUITE_SCENARIOS,
    SUITE_VEHICLES,
    load_suite_scenario,
    scenario_vehicle,
    select_by_vehicle,
)
from fuzzysmc.tune import make_problem, tune
from fuzzysmc.tune.engine import check_budget, open_cluster
from fuzzysmc.tune.replicates import (
    anytime,
    plot_anytime,
    replicate_dir,
    replicate_row,
    replicate_table,
    replicates_markdown,
)
from fuzzysmc.tune.report import front_metrics
from fuzzysmc.tune.selection import pareto_front
from fuzzysmc.tune.tasks import DEFAULT_TASK, TASKS, task_key, task_scenario

__all__ = ["full_thrust", "resolve_constraints", "run_tune_suite"]

_RESAMPLES = 2000
_THRUST = re.compile(r"^(?P<lhs>.*?)(?P<factor>[-+0-9.eE]+)?\s*\*?\s*thrust\s*$")


def full_thrust(scenario: Scenario) -> float:
    """The scenario's full thrust (N): ``actuator.thrust_max``, or the paper's 400 N step thrust
    for an ideal thruster."""
    t = scenario.actuator.thrust_max
    return t if math.isfinite(t) else PAPER_STEP_THRUST


def resolve_constraints(texts: Sequence[str], scenario: Scenario) -> list[str]:
    """``texts`` with every limit written in units of ``thrust`` made a number of newtons.

    Examples
    --------
    >>> from fuzzysmc.scenario import load_scenario
    >>> sc = load_scenario("suite_realistic_thrust")
    >>> resolve_constraints(["u_peak <= thrust", "chattering <= 0.5*thrust", "diverged == 0"], sc)
    ['u_peak <= 100', 'chattering <= 50', 'diverged == 0']
    """
    out = []
    for text in texts:
        m = _THRUST.match(text)
        if m is None:
            out.append(text)
            continue
        try:
            factor = float(m.group("factor") or 1.0)
        except ValueError:
            raise ScenarioError([f"--constraint: bad multiple of thrust in {text!r}"]) from None
        out.append(f"{m.group('lhs').rstrip()} {factor * full_thrust(scenario):.6g}")
    return out


def _pairs(values: Sequence[float]) -> str:
    if values[0] is None:
        return NAN_MARK
    return f"[{number_text(values[0], 4)}, {number_text(values[1], 4)}]"


def run_tune_suite(
    out_dir: str | os.PathLike[str],
    *,
    scenarios: Sequence[str] | None = None,
    kinds: Sequence[str] | None = None,
    vehicles: Sequence[str] | None = None,
    budget: int = 100,
    samples: int | None = None,
    validation: int | None = None,
    objectives: Sequence[str] = (),
    constraints: Sequence[str] = (),
    method: str = "cmaes",
    seed: int = 0,
    workers: int | None = 0,
    scheduler: str | None = None,
    resume: bool = False,
    popsize: int | None = None,
    backend: str | None = None,
    progress_stream: TextIO | None = None,
    replicates: int = 1,
    mismatch: MismatchSpec | None | str = "scenario",
    warm_start: bool = False,
    restarts: int = 0,
    tasks: Sequence[str] = (DEFAULT_TASK,),
) -> Path:
    """Tune every kind on every scenario of every vehicle; returns the path of ``leaderboard.md``.

    ``tasks``: each scenario asked to do these (:mod:`fuzzysmc.tune.tasks`; keys
    ``<scenario>-<task>`` but for ``step10``).

    ``replicates``: each cell tuned that many times (optimiser seeds ``seed + r``, cells
    ``DIR/<scenario>/<kind>/rep-NN``), the leaderboard then giving medians, IQRs and rank tests
    (:mod:`fuzzysmc.tune.replicates`). ``mismatch``: the model uncertainty of every scenario's runs
    (see :func:`fuzzysmc.tune.make_problem`). ``warm_start``: each fsmc replicate starts at the
    same replicate's tuned smc (:func:`fuzzysmc.tune.definition.warm_fsmc`; smc is tuned first).
    ``restarts``: IPOP restarts of CMA-ES."""
    keys = dict(SUITE_SCENARIOS)
    chosen = list(scenarios) if scenarios else list(keys)
    kinds = list(kinds) if kinds else list(TUNE_KINDS)
    problems = [
        f"--scenarios: unknown {s!r} (known: {', '.join(keys)})" for s in chosen if s not in keys
    ]
    problems += [
        f"--vehicles: unknown vehicle {v!r} (known: {', '.join(SUITE_VEHICLES)})"
        for v in vehicles or ()
        if v not in SUITE_VEHICLES
    ]
    problems += [
        f"--controllers: unknown kind {k!r} (known: {', '.join(TUNE_KINDS)})"
        for k in kinds
        if k not in TUNE_KINDS
    ]
    if replicates < 1:
        problems.append(f"--replicates: must be >= 1, got {replicates}")
    problems += [
        f"--tasks: unknown task {t!r} (known: {', '.join(TASKS)})" for t in tasks if t not in TASKS
    ]
    if warm_start and not {"smc", "fsmc"} <= set(kinds):
        problems.append("--warm-start: needs both smc and fsmc among --controllers")
    if not problems:
        chosen, more = select_by_vehicle(chosen, vehicles)
        problems += more
    if problems:
        raise ScenarioError(problems)
    order = {v: i for i, v in enumerate(vehicles or SUITE_VEHICLES)}
    chosen.sort(key=lambda k: order[scenario_vehicle(k)])  # vehicle, then scenario order
    if warm_start:  # the smc a fuzzy controller starts from is tuned before it
        kinds.sort(key=lambda k: {"smc": 0, "fsmc": 1}.get(k, 2))
    check_budget(budget)
    root = Path(out_dir)
    with output_lock(root):  # the whole suite; each cell's tune re-enters it for its directory
        root.mkdir(parents=True, exist_ok=True)
        return _run_suite(
            root, chosen, kinds, workers, scheduler, budget=budget, samples=samples,
            validation=validation, objectives=objectives, constraints=constraints, method=method,
            seed=seed, resume=resume, popsize=popsize, backend=backend,
            progress_stream=progress_stream, replicates=replicates, mismatch=mismatch,
            warm_start=warm_start, restarts=restarts, tasks=list(tasks),
        )  # fmt: skip


def _run_suite(
    root: Path,
    chosen: list[str],
    kinds: list[str],
    workers: int | None,
    scheduler: str | None,
    **cells: Any,
) -> Path:
    client = cluster = None
    if not (workers == 0 and scheduler is None):  # one cluster for every cell
        client, cluster, _ = open_cluster(workers, scheduler)
    try:
        return _run_cells(root, chosen, kinds, client, **cells)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()


def _run_cells(
    root: Path,
    chosen: list[str],
    kinds: list[str],
    client: Any,
    *,
    budget: int,
    samples: int | None,
    validation: int | None,
    objectives: Sequence[str],
    constraints: Sequence[str],
    method: str,
    seed: int,
    resume: bool,
    popsize: int | None,
    backend: str | None,
    progress_stream: TextIO | None,
    replicates: int,
    mismatch: MismatchSpec | None | str,
    warm_start: bool,
    restarts: int,
    tasks: list[str],
) -> Path:
    rows: list[dict[str, Any]] = []
    reps: dict[str, dict[str, list[dict[str, Any]]]] = {}  # scenario -> kind -> replicate rows
    curves: dict[str, dict[str, list[Any]]] = {}  # scenario -> kind -> anytime curves
    fronts: dict[str, dict[str, Any]] = {}
    sources = dict(SUITE_SCENARIOS)
    scen_info: dict[str, Any] = {}
    cells = [(k, t) for k in chosen for t in tasks]  # vehicle, scenario, then task order
    for base_key, task in cells:
        vehicle = scenario_vehicle(base_key)
        sc = load_suite_scenario(base_key)
        sc = task_scenario(sc, task, thrust=full_thrust(sc))
        key = task_key(base_key, task)
        resolved = resolve_constraints(constraints, sc)
        scen_info[key] = {
            "vehicle": vehicle,
            "scenario": sc.name,
            "full_thrust": full_thrust(sc),
            "constraints": resolved,
            "task": task,
        }
        per_kind: dict[str, Any] = {}
        val_metric: dict[str, Any] = {}
        reps[key], curves[key] = {}, {}
        tuned_smc: ControllerSpec | None = None
        for rep, kind in ((r, k) for r in range(replicates) for k in kinds):
            if kind == kinds[0]:
                tuned_smc = None  # this replicate's tuned smc (the warm start of its fsmc)
            problem = make_problem(
                sc,
                kind,
                objectives=objectives,
                constraints=resolved,
                samples=samples,
                validation=validation,
                seed=seed,
                backend=backend,
                source=sources[base_key],
                mismatch=mismatch,
                warm_start=tuned_smc if warm_start and kind == "fsmc" else None,
            )
            cell = root / key / kind  # a vehicle's scenario key is the vehicle's name
            cell = cell if replicates == 1 else replicate_dir(cell, rep)
            h, s = tune(
                problem,
                cell,
                budget=budget,
                method=method,
                seed=seed + rep,
                workers=0,
                client=client,
                resume=resume and (cell / "tune.json").exists(),
                popsize=popsize,
                progress=progress_stream is not None,
                progress_stream=progress_stream,
                figures=False,
                restarts=restarts,
            )
            if kind == "smc":
                tuned_smc = problem.controller(h.units[s["tuned"]["eval"]])
            metric = problem.objectives[0].terms[0][1]
            reps[key].setdefault(kind, []).append(
                {"replicate": rep, **replicate_row(s, metric), "warm_start": kind == "fsmc"
                 and warm_start, "start_train_objective": s["hand_picked"]["training"]["objectives"][0]}
            )  # fmt: skip
            curves[key].setdefault(kind, []).append(anytime(h))
            if rep > 0:
                continue  # the bootstrap table and the fronts are replicate 0's
            row: dict[str, Any] = {
                "vehicle": vehicle,
                "scenario": key,
                "kind": kind,
                "metric": metric,
                "objective": problem.objectives[0].text,
                "evaluations": s["evaluations"],
            }
            for which in ("tuned", "hand_picked"):
                v = s[which].get("validation")
                if v is None:
                    continue
                x = np.asarray(v["per_run"][metric], dtype=np.float64)
                row[which] = {
                    "train_objective": s[which]["training"]["objectives"][0],
                    "train_feasible": s[which]["training"]["feasible"],
                    "val_objective": v["objectives"][0],
                    "val_feasible": v["feasible"],
                    "val_mean": float(np.nanmean(x)),
                    "val_ci": mean_ci(
                        x,
                        resamples=_RESAMPLES,
                        confidence=0.95,
                        seed=seed,
                        key=(len(rows), 0 if which == "tuned" else 1),
                    ),
                    "diverged": int(np.sum(v["per_run"]["diverged"])),
                }
                if which == "tuned":
                    val_metric[kind] = x
            row["values"] = s["tuned"]["values"]
            rows.append(row)
            per_kind[kind] = front_metrics(h)[0][h.feasible]
        if "smc" in val_metric and "fsmc" in val_metric:
            diff = paired_mean_difference_ci(
                val_metric["fsmc"],
                val_metric["smc"],
                resamples=_RESAMPLES,
                confidence=0.95,
                seed=seed,
                key=(0xF5, chosen.index(base_key))
                if task == DEFAULT_TASK
                else (0xF5, chosen.index(base_key), TASKS.index(task)),
            )
            mean_diff = float(np.nanmean(val_metric["fsmc"] - val_metric["smc"]))
            fronts.setdefault("_verdict", {})[key] = {
                "vehicle": vehicle,
                "fsmc_minus_smc": mean_diff,
                "ci": diff,
            }
        fronts[key] = per_kind
    verdict = fronts.pop("_verdict", {})
    data: dict[str, Any] = {
        "format": "fuzzysmc-tune-leaderboard",
        "budget": budget,
        "method": method,
        "seed": seed,
        "constraints": list(constraints),
        "scenarios": scen_info,
        "rows": rows,
        "fsmc_vs_smc": verdict,
    }
    if replicates > 1 or mismatch != "scenario" or warm_start or restarts or tasks != ["step10"]:
        data["replicates"] = replicate_table(reps, replicates)
        data["settings"] = {
            "replicates": replicates,
            "mismatch": mismatch if isinstance(mismatch, str) or mismatch is None
            else mismatch.to_toml(),
            "warm_start": warm_start,
            "restarts": restarts,
            "tasks": tasks,
        }  # fmt: skip
        for key, per in curves.items():
            plot_anytime(
                root / "plots" / f"anytime_{key}.png",
                per,
                f"{scen_info[key]['vehicle']}, {key}: best feasible objective, median and IQR "
                f"over {replicates} replicates",
                rows[0]["objective"] if rows else "objective",
            )
    write_atomic(
        root / "leaderboard.json",
        lambda tmp: Path(tmp).write_text(json_text(data), encoding="utf-8"),
    )
    md = _markdown(data) + (replicates_markdown(data) if "replicates" in data else "")
    write_atomic(root / "leaderboard.md", lambda tmp: Path(tmp).write_text(md, encoding="utf-8"))
    _plot_fronts(root, fronts, scen_info)
    return root / "leaderboard.md"


def _markdown(data: dict[str, Any]) -> str:
    lines = [
        "# Tuned leaderboard",
        "",
        f"Every controller kind tuned by {data['method']} with {data['budget']} evaluations "
        f"(seed {data['seed']}); values on the held-out validation runs, mean with a 95 % BCa "
        "bootstrap interval; 'ok' = every constraint holds on every validation run.",
        "",
        "Constraints per scenario (a limit in units of `thrust` is the scenario's full thrust):",
        "",
        "| vehicle | scenario | full thrust (N) | constraints |",
        "|---|---|---|---|",
        *[
            f"| {i['vehicle']} | {k} | {i['full_thrust']:.6g} | "
            f"{', '.join(f'`{c}`' for c in i['constraints']) or 'none'} |"
            for k, i in data["scenarios"].items()
        ],
        "",
        "| vehicle | scenario | kind | metric | hand-picked (validation) | ok | tuned (validation) | "
        "ok | tuned (training) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in data["rows"]:
        hp, tu = r.get("hand_picked", {}), r.get("tuned", {})

        def cell(d: dict[str, Any]) -> str:
            if not d:
                return NAN_MARK
            return f"{number_text(d['val_mean'], 4)} {_pairs(d['val_ci'])}"

        lines.append(
            f"| {r['vehicle']} | {r['scenario']} | {r['kind']} | {r['metric']} | {cell(hp)} | "
            f"{'ok' if hp.get('val_feasible') else 'no'} | {cell(tu)} | "
            f"{'ok' if tu.get('val_feasible') else 'no'} | {number_text(tu.get('train_objective'), 4)} |"
        )
    if data["fsmc_vs_smc"]:
        lines += [
            "",
            "Tuned fsmc minus tuned smc (paired, validation runs):",
            "",
            "| vehicle | scenario | mean difference | 95 % interval |",
            "|---|---|---|---|",
        ]
        for key, v in data["fsmc_vs_smc"].items():
            lines.append(
                f"| {v['vehicle']} | {key} | {number_text(v['fsmc_minus_smc'], 4)} | {_pairs(v['ci'])} |"
            )
    lines.append("")
    return "\n".join(lines)


def _plot_fronts(root: Path, fronts: dict[str, dict[str, Any]], scen_info: dict[str, Any]) -> None:
    plt = pyplot()
    (root / "plots").mkdir(exist_ok=True)
    for key, per_kind in fronts.items():
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
        for ax, j, name in (
            (axes[0], 1, "mean effort (N s)"),
            (axes[1], 2, "mean chattering (N/s)"),
        ):
            for kind, means in per_kind.items():
                if len(means) == 0:
                    continue
                f = pareto_front(means[:, [0, j]], np.ones(len(means), dtype=bool))
                ax.plot(means[f, j], means[f, 0], "o-", ms=3, label=kind)
            ax.set_xlabel(name)
            ax.set_ylabel("mean IAE (m s)")
            ax.set_xscale("log")
        axes[0].legend(fontsize=8)
        vehicle = scen_info[key]["vehicle"]
        fig.suptitle(
            f"vehicle {vehicle}, scenario {key}: Pareto fronts of the feasible candidates "
            "(training runs)"
        )
        fig.tight_layout()
        save_figure(fig, root / "plots" / f"pareto_{key}.png")
        plt.close(fig)
