"""Replicated tuning: the same problem tuned R times with independent optimiser seeds.

Replicate ``r`` of a run with seed ``S`` is an ordinary tuning directory ``rep-NN`` whose optimiser
seed is ``S + r`` (replicate 0 is the unreplicated run); every replicate of a problem has the same
training and validation runs (their root seed is the problem's), so what differs between replicates
is the optimiser alone. A result is then the median and the interquartile range over replicates
(:func:`spread`); two controller kinds are compared by a two-sided Mann–Whitney U test on their
replicates' values (:func:`rank_test`, :func:`scipy.stats.mannwhitneyu`: the replicates of two kinds
are independent samples, not pairs); the *anytime curve* of a replicate is its best feasible
objective after each evaluation (:func:`anytime`), drawn as median and IQR band per kind
(:func:`plot_anytime`).

Examples
--------
>>> spread([1.0, 2.0, 3.0, 4.0, 100.0])["median"]
3.0
>>> round(rank_test([1.0, 2.0, 3.0, 4.0, 5.0], [6.0, 7.0, 8.0, 9.0, 10.0]), 4)
0.0079
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.montecarlo.mismatch import STANDARD
from fuzzysmc.montecarlo.plots import pyplot, save_figure
from fuzzysmc.tune.engine import TuneHistory

__all__ = [
    "anytime",
    "cvar",
    "plot_anytime",
    "rank_test",
    "replicate_dir",
    "replicate_row",
    "replicate_table",
    "replicates_markdown",
    "spread",
]

#: The robustness statistic reported next to the mean: CVaR at this level (the mean of the worst
#: ``1 - CVAR_LEVEL`` of the validation runs).
CVAR_LEVEL = 0.9


def replicate_dir(root: Path, r: int) -> Path:
    """The directory of replicate ``r`` under ``root``."""
    return root / f"rep-{r:02d}"


def anytime(h: TuneHistory) -> NDArray[np.float64]:
    """The best feasible first objective after each evaluation (``inf`` before the first)."""
    first = np.where(h.feasible, h.objectives[:, 0], math.inf)
    out: NDArray[np.float64] = np.minimum.accumulate(first)
    return out


def cvar(values: Sequence[float], level: float = CVAR_LEVEL) -> float:
    """The mean of the worst ``1 - level`` of ``values`` (at least one), ``inf`` with a nan."""
    x = np.asarray(values, dtype=np.float64)
    if x.size == 0:
        return math.nan
    x = np.where(np.isnan(x), math.inf, x)
    k = max(1, math.ceil((1.0 - level) * x.size))
    return float(np.mean(np.sort(x)[-k:]))


def spread(values: Sequence[float]) -> dict[str, Any]:
    """Median, quartiles and count of ``values`` (non-finite values count as the worst)."""
    x = np.asarray([v if v is not None else math.inf for v in values], dtype=np.float64)
    x = np.where(np.isnan(x), math.inf, x)
    if x.size == 0:
        return {"median": None, "q1": None, "q3": None, "n": 0}
    q1, med, q3 = (float(v) for v in np.quantile(x, [0.25, 0.5, 0.75], method="linear"))
    return {"median": med, "q1": q1, "q3": q3, "n": int(x.size)}


def rank_test(a: Sequence[float], b: Sequence[float]) -> float | None:
    """Two-sided Mann–Whitney U p-value of the replicates ``a`` against ``b`` (``None`` with
    fewer than two of either, or when every value is equal); non-finite values rank worst."""
    x = np.asarray(a, dtype=np.float64)
    y = np.asarray(b, dtype=np.float64)
    if x.size < 2 or y.size < 2:
        return None
    both = np.concatenate([x, y])
    both = np.where(np.isfinite(both), both, np.nanmax(np.where(np.isfinite(both), both, 0)) + 1)
    if np.all(both == both[0]):
        return None
    from scipy.stats import mannwhitneyu

    res = mannwhitneyu(both[: x.size], both[x.size :], alternative="two-sided")
    return float(res.pvalue)


def replicate_row(summary: Mapping[str, Any], metric: str) -> dict[str, Any]:
    """One replicate's numbers: training objective, validation objective, mean and CVaR of
    ``metric`` on the validation runs, feasibility (``None`` where there is no validation)."""
    t = summary["tuned"]
    v = t.get("validation")
    row: dict[str, Any] = {
        "train_objective": t["training"]["objectives"][0],
        "train_feasible": t["training"]["feasible"],
        "val_objective": None,
        "val_mean": None,
        "val_cvar": None,
        "val_feasible": None,
    }
    if v is not None:
        x = np.asarray(v["per_run"][metric], dtype=np.float64)
        div = np.asarray(v["per_run"]["diverged"], dtype=np.float64) > 0
        x = np.where(div, math.inf, x)
        row.update(
            val_objective=v["objectives"][0],
            val_mean=float(np.mean(x)) if x.size else None,
            val_cvar=cvar(x.tolist()),
            val_feasible=v["feasible"],
        )
    return row


def plot_anytime(
    path: Path, curves: Mapping[str, Sequence[NDArray[np.float64]]], title: str, ylabel: str
) -> None:
    """Median (line), IQR (band) and first quartile (dotted) over replicates of each kind's
    anytime curve (a replicate without a feasible candidate yet counts as the worst, so the median
    starts once half of them have one, the first quartile once a quarter has)."""
    plt = pyplot()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    positive, shown = True, False  # log scale only for positive data, and some data at all
    for kind, reps in curves.items():
        if not reps:
            continue
        n = min(len(c) for c in reps)
        m = np.stack([np.asarray(c[:n], dtype=np.float64) for c in reps])
        m = np.where(np.isnan(m), math.inf, m)  # no feasible candidate yet: the worst
        x = np.arange(1, n + 1)
        # order statistics (no interpolation), so each quantile is a running minimum too; a
        # quantile is drawn once that share of the replicates has a feasible candidate
        q = np.quantile(m, [0.25, 0.5, 0.75], axis=0, method="inverted_cdf")
        q1, med, q3 = (np.where(np.isfinite(v), v, np.nan) for v in q)
        (line,) = ax.step(x, med, where="post", lw=1.5, label=f"{kind} ({len(reps)} replicates)")
        ax.fill_between(x, q1, q3, step="post", color=line.get_color(), alpha=0.2, lw=0)
        ax.step(x, q1, where="post", color=line.get_color(), lw=0.8, ls=":")  # the best quarter
        finite = np.concatenate([q1[np.isfinite(q1)], med[np.isfinite(med)]])
        shown = shown or bool(finite.size)
        positive = positive and bool(finite.size == 0 or finite.min() > 0)
    ax.set_xlabel("evaluations")
    ax.set_ylabel(f"best feasible {ylabel} (training)")
    if positive and shown:
        ax.set_yscale("log")
    if not shown:
        ax.text(0.5, 0.5, "no feasible candidate", ha="center", transform=ax.transAxes)
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)


def replicate_table(
    reps: Mapping[str, Mapping[str, Sequence[Mapping[str, Any]]]], replicates: int
) -> dict[str, Any]:
    """Per scenario and kind: the replicates' rows, the spreads of their numbers, and the
    Mann–Whitney p-values of the validation objective against smc and against the kind with the
    best median; per scenario, fsmc against smc."""
    out: dict[str, Any] = {}
    for key, per in reps.items():
        val = {k: [r["val_objective"] for r in rows] for k, rows in per.items()}
        med = {k: spread(v)["median"] for k, v in val.items()}
        finite = {k: m for k, m in med.items() if m is not None and math.isfinite(m)}
        best = min(finite, key=lambda k: finite[k]) if finite else None
        kinds: dict[str, Any] = {}
        for kind, rows in per.items():
            kinds[kind] = {
                "replicates": list(rows),
                **{
                    name: spread([r[name] for r in rows])
                    for name in ("train_objective", "val_objective", "val_mean", "val_cvar")
                },
                "val_feasible": sum(bool(r["val_feasible"]) for r in rows),
                "p_vs_smc": rank_test(val[kind], val["smc"])
                if "smc" in val and kind != "smc"
                else None,
                "p_vs_best": rank_test(val[kind], val[best])
                if best is not None and kind != best
                else None,
            }
        out[key] = {"kinds": kinds, "best_median": best, "replicates": replicates}
    return out


def _iqr(d: Mapping[str, Any]) -> str:
    if d.get("median") is None:
        return "–"
    return f"{_num(d['median'])} [{_num(d['q1'])}, {_num(d['q3'])}]"


def _num(x: float | None) -> str:
    if x is None:
        return "–"
    return f"{x:.4g}" if math.isfinite(x) else ("inf" if x > 0 else "-inf")


def _p(p: float | None) -> str:
    return "–" if p is None else f"{p:.2g}"


def _mismatch_text(m: Any) -> str:
    if m == STANDARD.to_toml():
        return "`standard` (docs/tuning.md)"
    if m is None or m == "scenario":
        return "as the scenario declares" if m else "none"
    return f"`{json.dumps(m, sort_keys=True)}`"


def replicates_markdown(data: Mapping[str, Any]) -> str:
    """The replicate section of the tuned leaderboard."""
    st = data["settings"]
    lines = [
        "",
        "## Replicates",
        "",
        f"Each cell tuned {st['replicates']} times (optimiser seeds {data['seed']}.."
        f"{data['seed'] + st['replicates'] - 1}; the same training and validation runs), mismatch "
        f"{_mismatch_text(st['mismatch'])}, warm start of fsmc from the tuned smc: "
        f"{'yes' if st['warm_start'] else 'no'}, IPOP restarts: {st['restarts']}. Median "
        "[IQR] over replicates; CVaR = the mean of the worst 10 % of the validation runs; "
        "p = two-sided Mann–Whitney U on the replicates' validation objective; feasible = "
        "replicates whose tuned controller meets every constraint on every validation run.",
        "",
        "| scenario | kind | training objective | validation objective | validation mean | "
        "validation CVaR90 | feasible | p vs smc | p vs best |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for key, sc in data["replicates"].items():
        for kind, d in sc["kinds"].items():
            star = " (best)" if kind == sc["best_median"] else ""
            lines.append(
                f"| {key} | {kind}{star} | {_iqr(d['train_objective'])} | "
                f"{_iqr(d['val_objective'])} | {_iqr(d['val_mean'])} | {_iqr(d['val_cvar'])} | "
                f"{d['val_feasible']}/{len(d['replicates'])} | {_p(d['p_vs_smc'])} | "
                f"{_p(d['p_vs_best'])} |"
            )
    lines.append("")
    return "\n".join(lines)
