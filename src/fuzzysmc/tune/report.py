"""The outputs of a tuning run: history table, tuned scenario, summary and figures.

Every file is written atomically (:func:`fuzzysmc.montecarlo.store.write_atomic`)::

    tune.json                 what was tuned (fingerprint, method, seed; --resume checks it)
    history/gen-NNNNN.parquet per-run metrics of each generation, as evaluated
    history.parquet           one row per candidate: parameters, objectives, violations, best so far
    tuned.toml                the scenario with the tuned controller (``fuzzysmc run`` runs it)
    summary.md summary.json   training vs validation, hand-picked vs tuned, the front
    plots/convergence.png plots/pareto.png
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from fuzzysmc.jsonio import json_text
from fuzzysmc.metrics import METRIC_UNITS
from fuzzysmc.montecarlo.plots import pyplot, save_figure
from fuzzysmc.montecarlo.store import write_atomic
from fuzzysmc.numtext import number_text
from fuzzysmc.rundir import scenario_toml
from fuzzysmc.tune.engine import TuneHistory
from fuzzysmc.tune.problem import COLUMNS, TuneProblem
from fuzzysmc.tune.selection import Validation, hypervolume, pareto_front

__all__ = ["front_metrics", "objective_label", "summary_data", "write_outputs"]


def _text(path: Path, text: str) -> None:
    write_atomic(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))


def front_metrics(history: TuneHistory) -> tuple[Any, Any]:
    """Mean IAE, effort and chattering of each candidate over its training runs, ``(n, 3)``, and
    the feasible candidates' non-dominated set in (IAE, effort)."""
    cols = [COLUMNS.index(c) for c in ("iae", "effort", "chattering")]
    means = np.nanmean(history.metrics[:, :, cols], axis=1)
    front = pareto_front(means[:, :2], history.feasible)
    return means, front


#: The metrics every summary shows beside the objectives, as means over the runs: the error and
#: what the thrusters pay for it (a bang-bang controller can win on IAE alone).
SHOWN = ("iae", "chattering", "reversals")
_SHOWN_LABELS = {
    "iae": "IAE (m s)",
    "chattering": "chattering (N/s)",
    "reversals": "reversals (1/min)",
}


def _means(metrics: Any) -> dict[str, float]:
    """Means over the runs (rows) of ``metrics`` (columns :data:`COLUMNS`) of :data:`SHOWN`."""
    with np.errstate(all="ignore"):
        return {m: float(np.nanmean(metrics[:, COLUMNS.index(m)])) for m in SHOWN}


def objective_label(objective: Any) -> str:
    """An objective's axis label with its unit: the metric's (``mean(iae) (m s)``) when it is
    one metric's statistic, else a note that the weighted terms mix units.

    Examples
    --------
    >>> from fuzzysmc.scenario.tune import parse_objective
    >>> objective_label(parse_objective("mean(iae)"))
    'mean(iae) (m s)'
    """
    metrics = {m for _, m in objective.terms}
    if len(metrics) == 1:
        (m,) = metrics
        return f"{objective.text} ({METRIC_UNITS.get(m, '')})".replace(" ()", "")
    return f"{objective.text} (terms in their own SI units)"


def _history_table(problem: TuneProblem, h: TuneHistory) -> Any:
    import pyarrow as pa

    best = np.minimum.accumulate(h.penalised)
    cols: dict[str, Any] = {"eval": np.arange(len(h.penalised)), "generation": h.generation}
    values = [problem.values(u) for u in h.units]
    for p in problem.space:
        cols[p.name] = [v[p.name] for v in values]
    for k in range(len(problem.objectives)):
        cols[f"objective_{k}"] = h.objectives[:, k]
    for k in range(len(problem.constraints)):
        cols[f"violation_{k}"] = h.violations[:, k]
    cols["feasible"] = h.feasible
    cols["penalised"] = h.penalised
    cols["best_so_far"] = best
    return pa.table(cols)


def summary_data(
    problem: TuneProblem,
    h: TuneHistory,
    chosen: int,
    validations: list[Validation],
    *,
    method: str,
    seed: int,
    budget: int,
    engine: str = "",
) -> dict[str, Any]:
    """The numbers of ``summary.json`` (validations: the tuned one, then the hand-picked one)."""
    objs = [o.text for o in problem.objectives]
    cons = [c.text for c in problem.constraints]
    out: dict[str, Any] = {
        "format": "fuzzysmc-tune-summary",
        "scenario": problem.study.base.name,
        "kind": problem.kind,
        "method": method,
        "seed": seed,
        "budget": budget,
        "evaluations": int(len(h.penalised)),
        "samples": problem.samples,
        "validation_runs": problem.validation,
        "objectives": objs,
        "constraints": cons,
        "space": [
            {"name": p.name, "low": p.low, "high": p.high, "scale": p.scale, "unit": p.unit}
            for p in problem.space
        ],
        "hand_picked": {
            "values": problem.values(h.units[0]),
            "training": {
                "objectives": list(h.objectives[0]),
                "violations": list(h.violations[0]),
                "feasible": bool(h.feasible[0]),
                "means": _means(h.metrics[0]),
            },
        },
        "tuned": {
            "eval": chosen,
            "values": problem.values(h.units[chosen]),
            "training": {
                "objectives": list(h.objectives[chosen]),
                "violations": list(h.violations[chosen]),
                "feasible": bool(h.feasible[chosen]),
                "means": _means(h.metrics[chosen]),
            },
        },
        "seconds": h.seconds,
        "engine": engine,
    }
    mismatch = problem.study.vary.mismatch
    if mismatch is not None:  # the draws of every run, recorded (root seed: the study's)
        study = problem.study
        out["mismatch"] = {
            "declared": mismatch.to_toml(),
            "root_seed": study.seed,
            "training": [dict(study.sample(r).mismatch) for r in problem.train_runs()],
            "validation": [dict(study.sample(r).mismatch) for r in problem.validation_runs()],
        }
    for key, v in zip(("tuned", "hand_picked"), validations, strict=False):
        out[key]["validation"] = {
            "objectives": v.objectives,
            "violations": v.violations,
            "feasible": v.feasible,
            "means": _means(v.metrics),
            "per_run": {c: [float(x) for x in v.metrics[:, i]] for i, c in enumerate(COLUMNS)},
        }
    if len(objs) >= 2 and h.feasible.any():
        front = pareto_front(h.objectives, h.feasible)
        f = h.objectives[front]
        ref = np.nanmax(np.where(np.isfinite(f), f, np.nan), axis=0) * 1.1
        out["pareto"] = {
            "evals": [int(i) for i in front],
            "hypervolume": hypervolume(f, ref),
            "reference_point": [float(x) for x in ref],
        }
    return out


def _fmt(x: float) -> str:
    return number_text(x, 5)


def _summary_md(s: dict[str, Any]) -> str:
    lines = [
        f"# Tuning {s['kind']} on {s['scenario']}",
        "",
        f"Method {s['method']}, seed {s['seed']}, {s['evaluations']} evaluations "
        f"(budget {s['budget']}), {s['samples']} training runs, "
        f"{s['validation_runs']} validation runs (other seeds).",
        "",
        f"Objectives: {', '.join(s['objectives'])}. Constraints: "
        f"{', '.join(s['constraints']) or 'none'}.",
        "",
        "| | set | "
        + " | ".join([*s["objectives"], *(f"mean {_SHOWN_LABELS[m]}" for m in SHOWN)])
        + " | constraints hold |",
        "|---|---|" + "---|" * (len(s["objectives"]) + len(SHOWN)) + "---|",
    ]
    for key in ("hand_picked", "tuned"):
        for part in ("training", "validation"):
            if part not in s[key]:
                continue
            d = s[key][part]
            vals = " | ".join(
                [*(_fmt(v) for v in d["objectives"]), *(_fmt(d["means"][m]) for m in SHOWN)]
            )
            lines.append(
                f"| {key.replace('_', '-')} | {part} | {vals} | "
                f"{'yes' if d['feasible'] else 'NO'} |"
            )
    lines += [
        "",
        "Tuned parameters:",
        "",
        "| parameter | hand-picked | tuned | bounds |",
        "|---|---|---|---|",
    ]
    for p in s["space"]:
        lines.append(
            f"| {p['name']} ({p['unit']}) | {_fmt(s['hand_picked']['values'][p['name']])} | "
            f"{_fmt(s['tuned']['values'][p['name']])} | [{p['low']:g}, {p['high']:g}] {p['scale']} |"
        )
    if "pareto" in s:
        ref = ", ".join(f"{x:.4g}" for x in s["pareto"]["reference_point"])
        lines += [
            "",
            f"Pareto front: {len(s['pareto']['evals'])} points, hypervolume "
            f"{_fmt(s['pareto']['hypervolume'])} (reference point {ref}).",
        ]
    plots = ", `plots/convergence.png`, `plots/pareto.png`" if s.get("figures", True) else ""
    lines += ["", f"Files: `tuned.toml` (runs as is), `history.parquet`{plots}.", ""]
    return "\n".join(lines)


def _log_if_wide(ax: Any, axis: str, values: Any) -> None:
    """A log scale on ``axis`` when the finite positive ``values`` span more than a decade (a
    narrower range on a log axis shows one tick label, or none); linear otherwise."""
    from matplotlib import ticker

    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if not (v.size and v.min() > 0.0 and v.max() > 10.0 * v.min()):
        return
    (ax.set_yscale if axis == "y" else ax.set_xscale)("log")
    which = ax.yaxis if axis == "y" else ax.xaxis
    which.set_major_locator(ticker.LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)))
    which.set_major_formatter(ticker.FuncFormatter(lambda x, _: f"{x:g}"))
    which.set_minor_formatter(ticker.NullFormatter())


def _plots(root: Path, problem: TuneProblem, h: TuneHistory, chosen: int) -> None:
    plt = pyplot()
    (root / "plots").mkdir(exist_ok=True)
    fig, ax = plt.subplots(figsize=(7, 4))
    feas = h.feasible
    x = np.arange(len(h.penalised))
    first = h.objectives[:, 0]
    bad = ~feas & np.isfinite(first)
    ax.plot(x[feas], first[feas], ".", color="0.6", label="feasible candidate")
    ax.plot(x[bad], first[bad], "x", color="tab:red", ms=4, label="infeasible (its objective)")
    best = np.minimum.accumulate(np.where(feas, first, np.inf))
    ax.step(
        x,
        np.where(np.isfinite(best), best, np.nan),
        where="post",
        color="tab:blue",
        label="best feasible so far",
    )
    hp = "hand-picked" + ("" if feas[0] else " (infeasible)")
    if math.isfinite(first[0]):
        ax.axhline(first[0], color="tab:orange", ls="--", lw=1, label=hp)
    ax.set_xlabel("evaluation (candidate number)")
    ax.set_ylabel(objective_label(problem.objectives[0]))
    _log_if_wide(ax, "y", first)
    n_bad = int((~feas).sum())
    ax.set_title(f"{problem.kind} on {problem.study.base.name}: {n_bad} of {len(feas)} infeasible")
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, root / "plots" / "convergence.png")
    plt.close(fig)

    means, front = front_metrics(h)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, j, name in ((axes[0], 1, "effort (N s)"), (axes[1], 2, "chattering (N/s)")):
        ax.scatter(means[feas, j], means[feas, 0], s=8, color="0.7", label="feasible")
        f2 = pareto_front(means[:, [0, j]], feas)
        ax.plot(means[f2, j], means[f2, 0], "o-", color="tab:blue", ms=4, label="front")
        ax.plot(
            means[0, j],
            means[0, 0],
            "s",
            color="tab:orange",
            label="hand-picked" + ("" if feas[0] else " (infeasible)"),
        )
        ax.plot(means[chosen, j], means[chosen, 0], "*", color="tab:red", ms=12, label="tuned")
        ax.set_xlabel(f"mean {name}")
        ax.set_ylabel("mean IAE (m s)")
        _log_if_wide(ax, "x", means[:, j])
        _log_if_wide(ax, "y", means[:, 0])
    axes[0].legend(fontsize=8)
    del front
    fig.suptitle(f"{problem.kind} on {problem.study.base.name} (training runs)")
    fig.tight_layout()
    save_figure(fig, root / "plots" / "pareto.png")
    plt.close(fig)


def write_outputs(
    root: Path,
    problem: TuneProblem,
    h: TuneHistory,
    chosen: int,
    validations: list[Validation],
    *,
    method: str,
    seed: int,
    budget: int,
    engine: str = "",
    figures: bool = True,
) -> dict[str, Any]:
    """Write every output of a tuning run into ``root``; returns the summary data."""
    import pyarrow.parquet as pq

    table = _history_table(problem, h)
    write_atomic(root / "history.parquet", lambda tmp: pq.write_table(table, tmp))
    tuned = problem.tuned_scenario(h.units[chosen])
    _text(root / "tuned.toml", scenario_toml(tuned))
    s = summary_data(
        problem, h, chosen, validations, method=method, seed=seed, budget=budget, engine=engine
    )
    s["figures"] = figures
    _text(root / "summary.json", json_text(s))
    _text(root / "summary.md", _summary_md(s))
    if figures:
        _plots(root, problem, h, chosen)
    return json.loads(json_text(s))  # type: ignore[no-any-return]
