"""The leaderboard's statistics: per scenario x controller means, intervals and ranks."""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.montecarlo.store import read_results
from fuzzysmc.stats import mean_ci
from fuzzysmc.suite.definition import (
    BOOT_KEY,
    LEADERBOARD_FORMAT,
    LEADERBOARD_METRICS,
    SUITE_CONTROLLERS,
    SUITE_VERSION,
    scenario_vehicle,
)

__all__ = [
    "build_leaderboard",
]


FloatArray = NDArray[np.float64]


def _rank(rows: list[dict[str, Any]]) -> None:
    """Rank 1 = lowest mean IAE among the controllers with no failed run; the others get ``None``."""
    eligible = [r for r in rows if r["failures"] == 0 and r["metrics"]["iae"]["mean"] is not None]
    eligible.sort(key=lambda r: r["metrics"]["iae"]["mean"])
    for r in rows:
        r["rank"] = None
    for i, r in enumerate(eligible):
        prev = eligible[i - 1] if i else None
        same = prev is not None and prev["metrics"]["iae"]["mean"] == r["metrics"]["iae"]["mean"]
        r["rank"] = prev["rank"] if same and prev is not None else i + 1
    _fronts(eligible)
    for r in rows:
        r.setdefault("front", None)


#: The two objectives of the front: the tracking error and what it costs the thrusters.
FRONT_METRICS = ("iae", "chattering")


def _fronts(eligible: list[dict[str, Any]]) -> None:
    """Pareto fronts on mean IAE and mean chattering (both lower is better): front 1 is every
    ranked controller that no other beats on both (no worse on each, better on one); front 2 is
    front 1's once it is removed, and so on. A controller with a failure has no front."""
    left = [r for r in eligible if all(r["metrics"][m]["mean"] is not None for m in FRONT_METRICS)]
    for r in eligible:
        r["front"] = None
    front = 0
    while left:
        front += 1
        vals = [tuple(float(r["metrics"][m]["mean"]) for m in FRONT_METRICS) for r in left]
        layer = [
            i
            for i, a in enumerate(vals)
            if not any(
                all(b[j] <= a[j] for j in range(2)) and any(b[j] < a[j] for j in range(2))
                for b in vals
            )
        ]
        for i in layer:
            left[i]["front"] = front
        left = [r for i, r in enumerate(left) if i not in layer]


def build_leaderboard(out_dir: str | os.PathLike[str], scenarios: Sequence[str]) -> dict[str, Any]:
    """The leaderboard (the content of ``leaderboard.json``) from the finished studies of a suite
    directory: ``studies/<key>/results.parquet`` and ``summary.json``."""
    out = Path(out_dir)
    descriptions = dict(SUITE_CONTROLLERS)
    entries: list[dict[str, Any]] = []
    scen_info: dict[str, Any] = {}
    boot: dict[str, Any] = {}
    for key in scenarios:
        study_dir = out / "studies" / key
        table, info = read_results(study_dir)
        summary = json.loads((study_dir / "summary.json").read_text("utf-8"))
        study = info["study"]
        boot = study["bootstrap"]
        b_seed = int(boot.get("seed", study["seed"]))
        resamples, conf = int(boot["resamples"]), float(boot["confidence"])
        baseline = study["baseline"]
        scen_info[key] = {
            "vehicle": scenario_vehicle(key),
            "scenario": study["scenario"]["name"],
            "description": study["scenario"]["description"],
            "runs": study["runs"],
            "t_final": study["scenario"]["simulation"]["t_final"],
            "dt": study["scenario"]["simulation"]["dt"],
            "backend": study["backend"],
            "fingerprint": info["fingerprint"],
            "baseline": baseline,
            "study_dir": f"studies/{key}",
        }
        ctrl = np.asarray(table.column("controller").to_pylist(), dtype=object)
        status = np.asarray(table.column("status").to_pylist(), dtype=object)
        rows: list[dict[str, Any]] = []
        base_iae = summary["controllers"][baseline]["metrics"]["iae"]["mean"]
        for k, c in enumerate(study["controller_order"]):
            sel = (ctrl == c) & (status != "diverged")
            s = summary["controllers"][c]
            metrics: dict[str, Any] = {}
            for j, (m, _) in enumerate(LEADERBOARD_METRICS):
                v = np.asarray(table.column(m).to_numpy(), dtype=np.float64)[sel]
                v = v[np.isfinite(v)]
                metrics[m] = {
                    "mean": float(np.mean(v)) if v.size else None,
                    "ci": mean_ci(
                        v, resamples=resamples, confidence=conf, seed=b_seed, key=(BOOT_KEY, k, j)
                    ),
                    "n": int(v.size),
                }
            vs: dict[str, Any] = {"pct": None, "ci": [None, None]}
            if c == baseline:
                vs = {"pct": 0.0, "ci": [0.0, 0.0]}
            elif base_iae:
                p = summary["paired"][c]["metrics"]["iae"]
                if p["mean"] is not None:
                    vs = {
                        "pct": 100.0 * p["mean"] / base_iae,
                        "ci": [None if x is None else 100.0 * x / base_iae for x in p["ci"]],
                    }
            rows.append(
                {
                    "scenario": key,
                    "vehicle": scen_info[key]["vehicle"],
                    "controller": c,
                    "description": descriptions.get(c, c),
                    "runs": s["runs"],
                    "failures": sum(int(n) for n in s["failures"].values()),
                    "failure_reasons": s["failures"],
                    "failure_rate": s["failure_rate"],
                    "failure_rate_ci": s["failure_rate_ci95"],
                    "metrics": metrics,
                    "iae_vs_baseline_pct": vs,
                }
            )
        _rank(rows)
        entries += rows
    controllers = list(dict.fromkeys(r["controller"] for r in entries))
    return {
        "format": LEADERBOARD_FORMAT,
        "version": SUITE_VERSION,
        "scenarios": scen_info,
        "controllers": {c: descriptions.get(c, c) for c in controllers},
        "metrics": {m: u for m, u in LEADERBOARD_METRICS},
        "confidence": float(boot.get("confidence", 0.95)),
        "method": (
            "mean over the runs that did not diverge (finite values), BCa bootstrap "
            "interval of the mean resampling runs; failure rate with its Wilson interval; "
            "iae_vs_baseline_pct: mean paired IAE difference against the baseline, in % of the "
            "baseline's mean IAE, with its paired bootstrap interval (the study's summary.json)"
        ),
        "rank": (
            "1 = lowest mean IAE among the controllers of the scenario with no failed run "
            "(diverged, never reached, or saturated); a controller with a failure is not ranked"
        ),
        "front": (
            "Pareto front on mean IAE and mean chattering among the ranked controllers: 1 = no "
            "other controller has both a lower-or-equal IAE and a lower-or-equal chattering (one "
            "of them lower); 2 = the same once front 1 is removed, and so on"
        ),
        "rows": entries,
    }
