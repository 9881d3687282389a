"""``backend="c"``: run scenarios on the compiled C99 runtime (``runtime/``) through ctypes.

The C runtime implements the closed-loop contract of ``docs/architecture.md`` for the built-in
controllers (SMC, fuzzy-tuned SMC, PID) and plant. This module maps validated specs to the runtime's
flat structs (:mod:`fuzzysmc._cbackend`), calls its batch entry point once per group of runs (no Python
call per step; the GIL is released while C runs) and turns the outputs back into :class:`Result` or
:class:`Metrics` objects. Features the runtime does not implement are reported by :func:`unsupported`;
``backend="auto"`` then falls back to the python reference.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from fuzzysmc import _cbackend as cb
from fuzzysmc.build import build_fis
from fuzzysmc.metrics import Metrics
from fuzzysmc.plants.actuator import Actuator
from fuzzysmc.plants.depth import DepthPlant
from fuzzysmc.plants.disturbance import Disturbance
from fuzzysmc.result import Result
from fuzzysmc.scenario import ControllerSpec
from fuzzysmc.simulate import RunSpec, Timing, hold_steps, noise_length

__all__ = [
    "CBackendUnavailable",
    "available",
    "require",
    "simulate_metrics",
    "simulate_runs",
    "unsupported",
]

CBackendUnavailable = cb.CBackendUnavailable

# Fields of the run dataclasses that the C runtime implements; any other field must keep its default.
_SUPPORTED: dict[type, frozenset[str]] = {
    DepthPlant: frozenset(
        {
            "mass",
            "damping",
            "mass_amplitude",
            "mass_period",
            "damping_amplitude",
            "damping_period",
            "z0",
            "w0",
            "depth_limit",
        }
    ),
    Actuator: frozenset({"thrust_max", "rate_max", "tau"}),
    Disturbance: frozenset({"sigma", "hold", "bias", "amplitude", "period", "phase", "bound"}),
}
_REF_KINDS = {"step": 0, "smooth_step": 1, "sine": 2}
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
_SIGNAL_NAMES = ("s", "s_nom", "lam", "gamma", "k", "u_eq", "u_sw")


def available() -> bool:
    """True when the compiled runtime can be loaded."""
    try:
        cb.load_library()
    except CBackendUnavailable:
        return False
    return True


def require() -> None:
    """Raise :class:`CBackendUnavailable` with instructions when the runtime is missing."""
    try:
        cb.load_library()
    except CBackendUnavailable as exc:
        raise CBackendUnavailable(
            f"{exc}. The package normally compiles it when installed (pip install . needs a C "
            "compiler and CMake); use backend='python' to run the reference implementation"
        ) from None


def _non_default(obj: object) -> list[str]:
    cls = type(obj)
    allowed = _SUPPORTED.get(cls, frozenset())
    out = []
    for f in dataclasses.fields(obj):  # type: ignore[arg-type]
        if f.name in allowed:
            continue
        default = (
            f.default
            if f.default is not dataclasses.MISSING
            else (f.default_factory() if f.default_factory is not dataclasses.MISSING else None)
        )
        if getattr(obj, f.name) != default:
            out.append(f"{cls.__name__.lower()}.{f.name}")
    return out


def unsupported(controller: ControllerSpec, runs: Sequence[RunSpec]) -> list[str]:
    """Features of these runs that the C runtime does not implement (empty: it can run them)."""
    reasons: list[str] = []
    if controller.kind not in ("smc", "fsmc", "pid"):
        reasons.append(f"controller.kind = {controller.kind!r}")
    for r in runs:
        extra = [x for part in (r.plant, r.actuator, r.disturbance) for x in _non_default(part)]
        if getattr(r, "sensor", None) is not None:
            extra.append("sensor")
        reasons.extend(x for x in extra if x not in reasons)
    return reasons


def controller_config(spec: ControllerSpec, dt: float) -> dict[str, object]:
    """The runtime's controller configuration for ``spec``."""
    if spec.kind == "pid":
        pid = spec.pid
        assert pid is not None
        return {"kind": "pid", "kp": pid.kp, "ki": pid.ki, "kd": pid.kd, "u_limit": pid.u_limit}
    nm = spec.nominal
    cfg: dict[str, object] = {
        "kind": "smc",
        "sigma": 1.0 if spec.error == "z_minus_zd" else -1.0,
        "lam0": spec.lam,
        "phi": spec.phi,
        "k0": spec.k,
        "m_hat": nm.mass,
        "c_hat": nm.damping,
        "d_hat": nm.disturbance,
        "switching": spec.switching,
        "gating": spec.gating,
    }
    for which in ("slope", "intercept", "gain"):
        tuner = getattr(spec, which)
        cfg[which] = build_fis(tuner, which).to_arrays() if tuner is not None else None
    return cfg


def _runs_array(runs: Sequence[RunSpec], timing: Timing) -> tuple[Any, list[np.ndarray]]:
    arr = cb.make_runs(len(runs))
    noise: list[np.ndarray] = []
    for i, r in enumerate(runs):
        p, a, d, ref = r.plant, r.actuator, r.disturbance, r.reference
        hs = hold_steps(d, timing)
        arr[i]["plant"] = (
            p.mass,
            p.damping,
            p.mass_amplitude,
            p.mass_period,
            p.damping_amplitude,
            p.damping_period,
        )
        arr[i]["actuator"] = (a.rate_max, a.thrust_max, a.tau)
        arr[i]["dist"] = (d.bias, d.amplitude, d.period, d.phase)
        arr[i]["ref"] = (
            _REF_KINDS[ref.kind],
            ref.z_start,
            ref.z_final,
            ref.t_step,
            ref.tau,
            ref.offset,
            ref.amplitude,
            ref.period,
            ref.phase,
        )
        arr[i]["z0"], arr[i]["w0"], arr[i]["depth_limit"] = p.z0, p.w0, p.depth_limit
        arr[i]["hold_steps"] = hs
        noise.append(d.draw_noise(r.seed, noise_length(hs, timing)))
    return arr, noise


def _threads(n_runs: int) -> int:
    return max(1, min(n_runs, os.cpu_count() or 1, 8))


def _check(controller: ControllerSpec, runs: Sequence[RunSpec]) -> None:
    require()
    reasons = unsupported(controller, runs)
    if reasons:
        raise CBackendUnavailable(
            "the C runtime does not implement " + ", ".join(reasons) + "; use backend='python'"
        )


def _run(
    spec: ControllerSpec, runs: Sequence[RunSpec], timing: Timing, mode: cb.Mode, threads: int
) -> dict[str, Any]:
    _check(spec, runs)
    arr, noise = _runs_array(runs, timing)
    cfg = controller_config(spec, timing.dt)
    return cb.run_batch(
        cfg, arr, noise, timing.n_steps, timing.dt, timing.substeps, mode=mode, n_threads=threads
    )


def simulate_runs(spec: ControllerSpec, runs: Sequence[RunSpec], timing: Timing) -> list[Result]:
    """Simulate a batch of runs sharing ``spec`` and ``timing`` in C, with full traces."""
    out = _run(spec, runs, timing, "full", _threads(len(runs)))
    t_grid = np.arange(timing.n_steps, dtype=np.float64) * timing.dt
    results = []
    for i, r in enumerate(runs):
        nv = int(out["n_valid"][i])
        traces = {
            name: np.array(out[c][i, :nv], dtype=np.float64) for name, c in _TRACE_MAP.items()
        }
        signals = (
            {}
            if spec.kind == "pid"
            else {name: np.array(out[name][i, :nv], dtype=np.float64) for name in _SIGNAL_NAMES}
        )
        meta: dict[str, Any] = {"seed": int(r.seed), "n_runs_in_batch": len(runs)}
        if r.meta:
            meta.update(r.meta)
        ref = r.reference
        results.append(
            Result(
                time=t_grid[:nv].copy(),
                traces=traces,
                signals=signals,
                status="ok" if int(out["status"][i]) == 0 else "diverged",
                dt=timing.dt,
                phi=spec.phi,
                ref_scale=ref.scale,
                ref_is_step=ref.is_step,
                z_final=ref.z_final if ref.is_step else math.nan,
                z_start=ref.z_start if ref.is_step else math.nan,
                meta=meta,
            )
        )
    return results


def simulate_metrics(
    spec: ControllerSpec, runs: Sequence[RunSpec], timing: Timing, *, n_threads: int | None = None
) -> list[Metrics]:
    """Metrics only (accumulated online in C, no traces stored): for large studies."""
    threads = n_threads if n_threads is not None else _threads(len(runs))
    out = _run(spec, runs, timing, "metrics", threads)
    met = out["metrics"]
    rows = []
    for i in range(len(runs)):
        values = {name: float(met[name][i]) for name in cb.METRIC_NAMES}
        status = cb.METRIC_STATUS[int(met["status"][i])]
        if spec.kind == "pid":
            values["t_reach"] = values["t_reach_nominal"] = math.nan
            values["rms_after_reach"] = values["max_error_after_reach"] = math.nan
        rows.append(Metrics(**values, status=status))
    return rows
