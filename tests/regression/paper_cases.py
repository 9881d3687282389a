"""The regression cases: the ten paper scenarios on the python backend, fixed seed, 30 s horizon.

Shared by ``tests/regression/test_golden.py`` (which compares) and ``scripts/regen_golden.py`` (the
only writer of ``tests/regression/golden/paper_metrics.json``).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import fuzzysmc

GOLDEN = Path(__file__).parent / "golden" / "paper_metrics.json"
SCENARIOS = tuple(
    f"paper_case{case}_{ctrl}"
    for case in (1, 2)
    for ctrl in ("smc", "fsmc_slope", "fsmc_intercept", "fsmc_gain", "fsmc_all")
)
OVERRIDES: dict[str, Any] = {"simulation.t_final": 30.0, "seed": 1}
BACKEND = "python"

#: Metrics that are instants of the control grid (s): equal to within a tenth of a period.
TIME_METRICS = ("t_reach", "t_reach_nominal", "t_band", "t_settle")
#: Relative and absolute tolerances of the other (continuous) metrics.
RTOL = 1e-7
ATOL = 1e-9
TIME_ATOL = 1e-3  # s (dt = 0.01 s)


def compute() -> dict[str, dict[str, Any]]:
    """Scenario name → ``{"scenario_sha256", "metrics"}`` for every regression case."""
    scenarios = [fuzzysmc.load_scenario(n, overrides=OVERRIDES) for n in SCENARIOS]
    results = fuzzysmc.simulate_many(scenarios, backend=BACKEND)
    out: dict[str, dict[str, Any]] = {}
    for sc, res in zip(scenarios, results, strict=True):
        out[sc.name] = {
            "scenario_sha256": sc.digest(),
            "metrics": fuzzysmc.compute_metrics(res).to_dict(),
        }
    return out


def close(name: str, key: str, got: Any, want: Any) -> str | None:
    """``None`` if ``got`` matches the golden ``want``, else a description of the mismatch."""
    if isinstance(want, str) or isinstance(got, str):
        return None if got == want else f"{name}.{key}: {got!r} != golden {want!r}"
    if want is None or got is None:
        return None if want is None and got is None else f"{name}.{key}: {got!r} != golden {want!r}"
    tol = TIME_ATOL if key in TIME_METRICS else ATOL + RTOL * abs(float(want))
    if math.isfinite(float(got)) and abs(float(got) - float(want)) <= tol:
        return None
    return f"{name}.{key}: {got!r} != golden {want!r} (tolerance {tol:.3g})"
