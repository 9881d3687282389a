"""Evaluation of one chunk of a study: one table row per run × controller.

:func:`evaluate_chunk` is the only function that simulates. It is a pure function of the study and
the chunk index (no clock, no worker identity, no global state), so a chunk computed on any worker, in
any order, or again after a retry, gives the same bytes. Today it batches the chunk's runs per
controller through :func:`fuzzysmc.simulate_many` (the NumPy-vectorised python simulator, or the C
runtime's trace-keeping batch) and reduces each trace with :func:`fuzzysmc.compute_metrics`, except
that runs the C runtime's metrics-only batch can evaluate go there: :func:`simulate_metrics` is the one
place that chooses.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from fuzzysmc import cbackend
from fuzzysmc.api import (
    simulate_many,
)
from fuzzysmc.metrics import METRIC_NAMES, Metrics, compute_metrics
from fuzzysmc.montecarlo.sampling import PARAM_COLUMNS, Study
from fuzzysmc.plan import batch_key, c_supports, scenario_run
from fuzzysmc.result import Result
from fuzzysmc.scenario import Scenario
from fuzzysmc.scenario.montecarlo import FailureSpec

__all__ = [
    "FAILURES",
    "FLOAT_METRICS",
    "RunMetrics",
    "classify_failure",
    "evaluate_chunk",
    "needs_traces",
    "saturated_fraction",
    "simulate_metrics",
    "table_schema",
]

#: The float metrics of a row: every :class:`~fuzzysmc.Metrics` field but ``status``, then the
#: fraction of the run spent at the thrust limit.
FLOAT_METRICS: tuple[str, ...] = (
    *(m for m in METRIC_NAMES if m != "status"),
    "saturated_fraction",
)

#: Values of the ``failure`` column.
FAILURES: tuple[str, ...] = ("none", "diverged", "never_reached", "saturated")


@dataclass(frozen=True, slots=True)
class RunMetrics:
    """What one simulated run contributes to the table."""

    metrics: Metrics
    saturated_fraction: float  # fraction of the valid control steps with |u_sat| >= thrust_max


def saturated_fraction(result: Result, thrust_max: float) -> float:
    """Fraction of the valid control steps at which the saturated command sits at ``±thrust_max``."""
    if result.n == 0 or math.isinf(thrust_max):
        return 0.0
    at_limit = np.abs(result.traces["u_sat"]) >= thrust_max
    return float(np.count_nonzero(at_limit)) / result.n


def classify_failure(m: Metrics, sat_fraction: float, failure: FailureSpec) -> str:
    """``"diverged"``; ``"never_reached"``: the run's status is not ``ok`` (a controller with a
    sliding surface never reached it, one without never entered the 2 % band:
    :func:`fuzzysmc.metrics.run_status`) or the depth never entered the 2 % band of the set point;
    ``"saturated"`` (longer than ``failure.saturated_fraction`` at the thrust limit); or ``"none"``.
    """
    if m.status == "diverged":
        return "diverged"
    if m.status != "ok" or math.isnan(m.t_band):
        return "never_reached"
    if sat_fraction > failure.saturated_fraction:
        return "saturated"
    return "none"


def _traced(scenarios: Sequence[Scenario], backend: str) -> list[RunMetrics]:
    """Full traces (python, or the C runtime's trace-keeping batch), reduced here."""
    out = []
    results = simulate_many(scenarios, backend=backend)  # type: ignore[arg-type]
    for sc, res in zip(scenarios, results, strict=True):
        out.append(
            RunMetrics(compute_metrics(res), saturated_fraction(res, sc.actuator.thrust_max))
        )
    return out


def _metrics_only_c(scenarios: Sequence[Scenario], threads: int) -> list[RunMetrics]:
    """The C runtime's metrics-only batch (online sums, no traces): runs without a thrust limit."""
    first = scenarios[0]
    runs = [scenario_run(sc) for sc in scenarios]
    metrics = cbackend.simulate_metrics(
        first.controller,
        runs,
        first.simulation.timing,
        n_threads=threads,
        estimator=first.estimator,
    )
    return [RunMetrics(m, 0.0) for m in metrics]


def needs_traces(sc: Scenario) -> bool:
    """Whether a run's metrics need its traces: a finite thrust limit, whose time at the limit
    the C runtime's metrics-only batch does not measure yet."""
    return not math.isinf(sc.actuator.thrust_max)


def _c_metrics_capable(sc: Scenario) -> bool:
    return not needs_traces(sc) and c_supports(sc)


def simulate_metrics(
    scenarios: Sequence[Scenario], backend: str, *, threads: int = 1
) -> list[RunMetrics]:
    """Metrics of runs that share one controller and time grid, in order.

    With ``backend == "c"``, every run the C runtime's metrics-only batch can evaluate goes there
    (``threads`` threads; runs are independent, so the count never changes a result); the others
    (a finite thrust limit, whose saturated time that mode does not measure yet, or features only the
    python simulator has) keep their traces and are reduced by :func:`fuzzysmc.compute_metrics`. The
    choice is made run by run from its own parameters, so a row never depends on its chunk.
    """
    if not scenarios:
        return []
    use_c = backend == "c" and cbackend.available()  # once per batch: finding the library costs
    fast = [i for i, sc in enumerate(scenarios) if _c_metrics_capable(sc)] if use_c else []
    out: list[RunMetrics | None] = [None] * len(scenarios)
    if fast:
        groups: dict[tuple[object, ...], list[int]] = {}
        for i in fast:  # runs sharing an estimator (its noise may follow each run's sensor)
            groups.setdefault(batch_key(scenarios[i]), []).append(i)
        for idx in groups.values():
            rows = _metrics_only_c([scenarios[i] for i in idx], threads)
            for i, rm in zip(idx, rows, strict=True):
                out[i] = rm
    rest = [i for i in range(len(scenarios)) if out[i] is None]
    if rest:
        with cbackend.thread_limit(threads):
            traced = _traced([scenarios[i] for i in rest], backend)
        for i, rm in zip(rest, traced, strict=True):
            out[i] = rm
    return [rm for rm in out if rm is not None]


def table_schema() -> Any:
    """The pyarrow schema of a chunk and of the final table (``pyarrow.Schema``)."""
    import pyarrow as pa

    cols = [pa.field("run", pa.int64(), nullable=False), pa.field("controller", pa.string())]
    cols.append(pa.field("seed", pa.int64(), nullable=False))
    cols += [pa.field(p, pa.float64()) for p in PARAM_COLUMNS[1:]]
    cols += [pa.field(m, pa.float64()) for m in FLOAT_METRICS]
    cols += [pa.field("status", pa.string()), pa.field("failure", pa.string())]
    return pa.schema(cols)


def evaluate_chunk(study: Study, chunk: int, *, threads: int = 1) -> Any:
    """The rows of chunk ``chunk``: runs in order, and for each run the controllers in study order.

    ``threads`` is how many threads the C runtime may use (results never depend on it).

    Returns
    -------
    pyarrow.Table
        With :func:`table_schema`; NaN marks times that never happen (as in ``metrics.json``).
    """
    import pyarrow as pa

    run_ids = study.chunk_runs(chunk)
    sampled = [study.sample(i) for i in run_ids]
    per_ctrl: list[list[RunMetrics]] = []
    for name, ctrl in study.controllers:
        scenarios = [s.apply(study.base, ctrl, name) for s in sampled]
        per_ctrl.append(simulate_metrics(scenarios, study.backend, threads=threads))
    n_c = len(study.controllers)
    cols: dict[str, list[Any]] = {f.name: [] for f in table_schema()}
    for j, s in enumerate(sampled):
        for c, (name, _) in enumerate(study.controllers):
            rm = per_ctrl[c][j]
            cols["run"].append(s.run)
            cols["controller"].append(name)
            cols["seed"].append(s.seed)
            for p in PARAM_COLUMNS[1:]:
                cols[p].append(float(s.values[p]))
            for m in FLOAT_METRICS[:-1]:
                cols[m].append(float(getattr(rm.metrics, m)))
            cols["saturated_fraction"].append(rm.saturated_fraction)
            cols["status"].append(rm.metrics.status)
            cols["failure"].append(
                classify_failure(rm.metrics, rm.saturated_fraction, study.failure)
            )
    assert len(cols["run"]) == len(run_ids) * n_c
    return pa.table(cols, schema=table_schema())
