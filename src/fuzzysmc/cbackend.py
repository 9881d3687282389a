"""``backend="c"``: run scenarios on the compiled C99 runtime (``runtime/``) through cffi.

The C runtime implements the closed-loop contract of ``docs/architecture.md`` for the built-in
controllers (SMC, fuzzy-tuned SMC, PID, the super-twisting, integral-SMC and cascaded baselines),
the estimators, and the plant with every realism extension (sensor, thruster dead-band and map,
waves, current, payload drop). Everything random, and the wave components, are computed here in
Python exactly as the python backend computes them (:mod:`fuzzysmc.realism`) and handed to C as
arrays. This module has validated specs mapped to the runtime's
flat structs (:mod:`fuzzysmc.cstructs`, :mod:`fuzzysmc.native`), calls its batch entry point once per
group of runs (no Python call per step; the GIL is released while C runs) and turns the outputs back
into :class:`Result` or :class:`Metrics` objects. Features the runtime does not implement are
reported by :func:`unsupported`; ``backend="auto"`` then falls back to the python reference.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import os
from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np

from fuzzysmc.cstructs import (
    controller_config,
    estimator_config,
    non_default,
    runs_array,
    unsupported,
)
from fuzzysmc.metrics import REACH_METRICS, Metrics, run_status
from fuzzysmc.native import Batch, CBackendUnavailable, CLib, ControllerConfig, Mode, load_library
from fuzzysmc.result import Result
from fuzzysmc.scenario import ControllerSpec, EstimatorSpec
from fuzzysmc.simulate import ESTIMATION_TRACE_NAMES, RunSpec, Timing

__all__ = [
    "CBackendUnavailable",
    "PreparedController",
    "PreparedRuns",
    "RunArrays",
    "available",
    "controller_config",
    "estimator_config",
    "non_default",
    "prepare",
    "prepare_controller",
    "require",
    "run_arrays",
    "runs_array",
    "simulate_metrics",
    "simulate_runs",
    "thread_limit",
    "threads_for",
    "to_results",
    "unsupported",
]

_TRACE_MAP = {  # Result trace name -> C signal name
    "z": "z",
    "w": "w",
    "z_d": "z_d",
    "zd_dot": "zd_dot",
    "u_cmd": "u_c",
    "u_sat": "u_s",
    "u_applied": "u_a",
    "d": "d",
}


def available() -> bool:
    """True when the compiled runtime can be loaded."""
    try:
        load_library()
    except CBackendUnavailable:
        return False
    return True


def require() -> CLib:
    """The loaded runtime; raises :class:`CBackendUnavailable` with instructions when it is
    missing."""
    try:
        return load_library()
    except CBackendUnavailable as exc:
        raise CBackendUnavailable(
            f"{exc}. The package normally compiles it when installed (pip install . needs a C "
            "compiler and CMake); use backend='python' to run the reference implementation"
        ) from None


_THREAD_LIMIT: list[int] = []  # innermost thread_limit() value, if any


@contextlib.contextmanager
def thread_limit(n: int) -> Iterator[None]:
    """Cap the C threads of batches started inside the block at ``n`` (e.g. one per Dask worker,
    whose process already shares the machine with the other workers)."""
    _THREAD_LIMIT.append(max(1, int(n)))
    try:
        yield
    finally:
        _THREAD_LIMIT.pop()


_CPUS = os.cpu_count() or 1


def threads_for(n_runs: int) -> int:
    """Threads a batch of ``n_runs`` runs uses: at most one per run, per CPU, and the innermost
    :func:`thread_limit` (8 without one)."""
    if n_runs <= 1:
        return 1
    cap = _THREAD_LIMIT[-1] if _THREAD_LIMIT else 8
    return max(1, min(n_runs, _CPUS, cap))


def _check(
    controller: ControllerSpec, runs: Sequence[RunSpec], estimator: EstimatorSpec | None
) -> CLib:
    clib = require()
    reasons = unsupported(controller, runs, estimator)
    if estimator is None or estimator.kind == "none":
        reasons.extend(
            f"run {i}: a sensor without an estimator" for i, r in enumerate(runs) if r.sensor
        )
    if reasons:
        raise CBackendUnavailable(
            "the C runtime does not implement " + ", ".join(reasons) + "; use backend='python'"
        )
    return clib


@dataclasses.dataclass(frozen=True)
class _RunOutput:
    """What :func:`to_results` takes from the C outputs for one run, and what it does not need
    them for (computed once by :func:`prepare`)."""

    traces: tuple[tuple[str, str], ...]  # Result trace name -> C signal
    signals: tuple[tuple[str, str], ...]  # Result signal name -> C signal
    meta: dict[str, Any]
    fixed: dict[str, Any]  # the Result fields that do not depend on the run's outputs


@dataclasses.dataclass(frozen=True)
class PreparedRuns:
    """A batch of runs sharing a controller, an estimator and a time grid, converted once to the
    runtime's structs (:class:`fuzzysmc.native.Batch`) and run any number of times."""

    spec: ControllerSpec
    runs: tuple[RunSpec, ...]
    timing: Timing
    estimator: EstimatorSpec | None
    batch: Batch
    signals: tuple[str, ...]
    """The C signals :func:`to_results` reads."""
    outputs: tuple[_RunOutput, ...]
    time: np.ndarray
    """Sample times of the full traces [s]."""

    def run(self, mode: Mode = "full", threads: int | None = None) -> dict[str, Any]:
        """The runtime's outputs (:meth:`fuzzysmc.native.Batch.run`)."""
        n = threads if threads is not None else threads_for(len(self.runs))
        return self.batch.run(mode, signals=self.signals, n_threads=n)

    def results(self, threads: int | None = None) -> list[Result]:
        """Full traces of every run, as the python backend returns them."""
        return to_results(self, self.run("full", threads))

    def metrics(self, threads: int | None = None) -> list[Metrics]:
        """Metrics of every run (accumulated online in C, no traces stored)."""
        out = self.run("metrics", threads)
        met = out["metrics"]
        clib = self.batch.clib
        rows = []
        for i, o in enumerate(self.outputs):
            values = {name: float(met[name][i]) for name in clib.metric_names}
            # the runtime's status is the surface's (never_reached without one): the one rule
            # (fuzzysmc.metrics.run_status) decides, as compute_metrics does for full traces
            has_surface = any(name == "s" for name, _ in o.signals)
            if not has_surface:
                values.update(dict.fromkeys(REACH_METRICS, math.nan))
            status = run_status(
                diverged=clib.metric_status[int(met["status"][i])] == "diverged",
                has_surface=has_surface,
                t_reach=values["t_reach"],
                t_band=values["t_band"],
            )
            rows.append(Metrics(**values, status=status))
        return rows


def _run_output(
    clib: CLib, spec: ControllerSpec, c_kind: str, r: RunSpec, est_kind: str, n_runs: int
) -> _RunOutput:
    traces = list(_TRACE_MAP.items())
    if est_kind != "none":
        traces += [(name, name) for name in ESTIMATION_TRACE_NAMES]
    if r.disturbance.current is not None:
        traces.append(("current", "current"))
    if r.plant.surface:
        traces.append(("surfaced", "surfaced"))
    # the signals each kind fills, and their names in the results, as the runtime states them
    signals = [*clib.est_signals[est_kind], *clib.ctrl_signals[c_kind]]
    meta: dict[str, Any] = {"seed": int(r.seed), "n_runs_in_batch": n_runs}
    if r.meta:
        meta.update(r.meta)
    ref = r.reference
    fixed = {
        "phi": spec.phi,
        "ref_scale": ref.scale,
        "ref_is_step": ref.is_step,
        "z_final": ref.z_final if ref.is_step else math.nan,
        "z_start": ref.z_start if ref.is_step else math.nan,
    }
    return _RunOutput(tuple(traces), tuple(signals), meta, fixed)


@dataclasses.dataclass(frozen=True)
class RunArrays:
    """Runs converted once to the runtime's records with their held noise and realism arrays: the
    part of a batch that does not depend on the controller (:func:`run_arrays`), reusable by any
    number of :func:`prepare` calls with other controllers of the same kind and estimator."""

    runs: tuple[RunSpec, ...]
    timing: Timing
    with_estimator: bool
    records: Any  # structured array of CLib.run_dtype
    noise: tuple[np.ndarray, ...]
    realism: tuple[dict[str, np.ndarray], ...]


def run_arrays(
    spec: ControllerSpec,
    runs: Sequence[RunSpec],
    timing: Timing,
    estimator: EstimatorSpec | None = None,
) -> RunArrays:
    """Check that the runtime implements these runs with a controller of ``spec``'s kind and
    ``estimator``, and convert them (the noise is drawn here, from each run's seed)."""
    clib = _check(spec, runs, estimator)
    with_est = estimator is not None and estimator.kind != "none"
    arr, noise, realism = runs_array(clib, runs, timing, with_est)
    return RunArrays(tuple(runs), timing, with_est, arr, tuple(noise), tuple(realism))


@dataclasses.dataclass(frozen=True)
class PreparedController:
    """A controller and its estimator converted once to the runtime's structs (the FIS of the
    tuners built), for batches of runs whose estimator resolves like ``runs[0]``'s
    (:func:`prepare_controller`)."""

    spec: ControllerSpec
    estimator: EstimatorSpec | None
    config: ControllerConfig
    c_kind: str  # the runtime's controller kind ("smc" for a fuzzy-tuned SMC)


def prepare_controller(
    spec: ControllerSpec,
    timing: Timing,
    estimator: EstimatorSpec | None = None,
    runs: Sequence[RunSpec] = (),
) -> PreparedController:
    """Check that the runtime implements ``spec`` and ``estimator`` and build their structs; the
    estimator's ``noise_std = nan`` follows ``runs[0]``'s sensor (:func:`estimator_config`)."""
    clib = _check(spec, [], estimator)
    cfg = controller_config(spec, timing.dt)
    config = ControllerConfig(clib, cfg, timing.dt)
    config.set_estimator(estimator_config(estimator, spec, runs))
    return PreparedController(spec, estimator, config, str(cfg["kind"]))


def prepare(
    spec: ControllerSpec,
    runs: Sequence[RunSpec],
    timing: Timing,
    estimator: EstimatorSpec | None = None,
    *,
    arrays: RunArrays | None = None,
    controller: PreparedController | None = None,
) -> PreparedRuns:
    """Check that the runtime implements these runs and convert them to its structs (the FIS of
    the tuners are built here, once).

    ``arrays`` (of these ``runs`` and ``timing``, from :func:`run_arrays`) and ``controller`` (of
    ``spec`` and ``estimator``, from :func:`prepare_controller`) reuse conversions already made
    and checked; the batch is the same as without them.
    """
    if arrays is not None and (arrays.runs != tuple(runs) or arrays.timing != timing):
        raise ValueError("arrays: converted from other runs or another time grid")
    if controller is not None and (controller.spec != spec or controller.estimator != estimator):
        raise ValueError("controller: prepared for another controller or estimator")
    reuse = arrays is not None and controller is not None  # both already checked
    clib = controller.config.clib if reuse and controller else _check(spec, runs, estimator)
    if controller is None:
        controller = prepare_controller(spec, timing, estimator, runs)
    if arrays is None:
        est_on = estimator is not None and estimator.kind != "none"
        arr, noise, realism = runs_array(clib, runs, timing, est_on)
    else:
        arr, noise, realism = arrays.records, list(arrays.noise), list(arrays.realism)
    batch = Batch(
        controller.config,
        arr,
        noise,
        timing.n_steps,
        timing.dt,
        timing.substeps,
        lib=clib,
        realism=realism,
    )
    est_kind = estimator.kind if estimator is not None else "none"
    c_kind = controller.c_kind
    outputs = tuple(_run_output(clib, spec, c_kind, r, est_kind, len(runs)) for r in runs)
    wanted = [c for o in outputs for _, c in (*o.traces, *o.signals)]
    if not outputs:
        wanted = list(_TRACE_MAP.values())
    signals = tuple(dict.fromkeys(wanted))
    time = np.arange(timing.n_steps, dtype=np.float64) * timing.dt
    return PreparedRuns(spec, tuple(runs), timing, estimator, batch, signals, outputs, time)


def to_results(prepared: PreparedRuns, out: dict[str, Any]) -> list[Result]:
    """:class:`Result` objects (the python backend's trace and signal names) from the outputs of
    :meth:`PreparedRuns.run` in ``"full"`` mode."""
    f64 = np.dtype(np.float64)
    convert = out["z"].dtype != f64  # float builds: the Result holds float64

    def take(c: str, i: int, nv: int) -> np.ndarray:
        a: np.ndarray = out[c][i, :nv]
        return a.astype(f64) if convert else a

    dt = prepared.timing.dt
    results = []
    for i, o in enumerate(prepared.outputs):
        nv = int(out["n_valid"][i])
        results.append(
            Result(
                time=prepared.time[:nv].copy(),
                traces={name: take(c, i, nv) for name, c in o.traces},
                signals={name: take(c, i, nv) for name, c in o.signals},
                status="ok" if int(out["status"][i]) == 0 else "diverged",
                dt=dt,
                meta=dict(o.meta),
                **o.fixed,
            )
        )
    return results


def simulate_runs(
    spec: ControllerSpec,
    runs: Sequence[RunSpec],
    timing: Timing,
    estimator: EstimatorSpec | None = None,
) -> list[Result]:
    """Simulate a batch of runs sharing ``spec``, ``estimator`` and ``timing`` in C, with full
    traces (the same trace and signal names as the python backend)."""
    return prepare(spec, runs, timing, estimator).results()


def simulate_metrics(
    spec: ControllerSpec,
    runs: Sequence[RunSpec],
    timing: Timing,
    *,
    n_threads: int | None = None,
    estimator: EstimatorSpec | None = None,
) -> list[Metrics]:
    """Metrics only (accumulated online in C, no traces stored): for large studies."""
    return prepare(spec, runs, timing, estimator).metrics(n_threads)
