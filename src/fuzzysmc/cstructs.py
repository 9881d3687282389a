"""Scenario specs as the C runtime's structs: what the runtime implements (:func:`unsupported`),
the controller and estimator configurations, and the runs as ``fsmc_sim_run_t`` records with their
pre-drawn noise and realism arrays (computed here exactly as the python backend computes them,
:mod:`fuzzysmc.realism`). Running them is :mod:`fuzzysmc.cbackend`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np

from fuzzysmc.build import resolved_noise_std
from fuzzysmc.native import CBackendUnavailable, CLib, load_library, make_runs
from fuzzysmc.plants.actuator import Actuator
from fuzzysmc.plants.depth import DepthPlant
from fuzzysmc.plants.disturbance import Disturbance
from fuzzysmc.realism import IDEAL_SENSOR, substep_hold
from fuzzysmc.scenario import KINDS, ControllerSpec, EstimatorSpec
from fuzzysmc.scenario.kinds import c_model
from fuzzysmc.simulate import RunSpec, Timing, hold_steps, noise_length

__all__ = [
    "C_SUPPORTED",
    "controller_config",
    "estimator_config",
    "non_default",
    "runs_array",
    "unsupported",
]

# Fields of the run dataclasses that the C runtime implements; any other field must keep its default.
C_SUPPORTED: dict[type, frozenset[str]] = {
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
            "payload_drop",
            "linear_damping",
            "net_weight",
            "surface",
        }
    ),
    Actuator: frozenset(
        {
            "thrust_max",
            "rate_max",
            "tau",
            "deadband",
            "thrust_map",
            "curve",
            "thrusters",
            "supply_voltage",
            "supply_voltage_end",
            "allocation_voltage",
            "curve_blend",
        }
    ),
    Disturbance: frozenset(
        {"sigma", "hold", "bias", "amplitude", "period", "phase", "bound", "waves", "current"}
    ),
}


def non_default(obj: object, supported: dict[type, frozenset[str]] | None = None) -> list[str]:
    """``section.field`` names of ``obj`` outside ``supported`` that differ from their defaults."""
    cls = type(obj)
    allowed = (C_SUPPORTED if supported is None else supported).get(cls, frozenset())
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


def unsupported(
    controller: ControllerSpec,
    runs: Sequence[RunSpec],
    estimator: EstimatorSpec | None = None,
) -> list[str]:
    """Features of these runs that the C runtime does not implement (empty: it can run them).

    Every built-in controller kind, estimator kind and realism extension is implemented; what can
    remain is a field added to the run dataclasses later and not yet ported.

    The controller and estimator kinds the runtime implements are the enumerators of its headers
    (``fsmc_ctrl_kind_t``, each kind's :attr:`~fuzzysmc.scenario.Kind.c_kind`, and
    ``fsmc_est_kind_t``);
    without a loadable library they are not checked (:func:`require` reports that).
    """
    reasons: list[str] = []
    try:
        enums = load_library().enums
    except CBackendUnavailable:
        enums = None
    if enums is not None:
        kind = KINDS.get(controller.kind)
        if kind is None or kind.c_kind not in enums["fsmc_ctrl_kind_t"]:
            reasons.append(f"controller.kind = {controller.kind!r}")
        if estimator is not None and estimator.kind not in enums["fsmc_est_kind_t"]:
            reasons.append(f"estimator.kind = {estimator.kind!r}")
    for r in runs:
        extra = [x for part in (r.plant, r.actuator, r.disturbance) for x in non_default(part)]
        reasons.extend(x for x in extra if x not in reasons)
    return reasons


def controller_config(spec: ControllerSpec, dt: float) -> dict[str, object]:
    """The runtime's controller configuration for ``spec``: ``kind`` (its C enumerator) and its
    kind's :attr:`~fuzzysmc.scenario.Kind.c_config` (the C fields, the nominal model's and
    ``phi`` included). ``dt`` is not part of it: it is the control period a
    :class:`~fuzzysmc.native.ControllerConfig` is built with (one field of the C
    configuration)."""
    kind = KINDS[spec.kind]
    return {"kind": kind.c_kind, **kind.c_config(spec)}


def estimator_config(
    spec: EstimatorSpec | None, controller: ControllerSpec, runs: Sequence[RunSpec]
) -> dict[str, object] | None:
    """The runtime's estimator configuration (``None`` for ``kind = "none"``).

    ``noise_std = nan`` follows the first run's sensor, as the python backend's filter does (the
    api batches runs by their resolved ``noise_std``).
    """
    if spec is None or spec.kind == "none":
        return None
    sensor = runs[0].sensor if runs else None
    std = resolved_noise_std(spec, sensor) if spec.kind in ("kalman", "model") else 1.0
    return {
        "kind": spec.kind,
        "lipschitz": spec.lipschitz,
        "lambda0": spec.lambda0,
        "lambda1": spec.lambda1,
        "jerk_psd": spec.jerk_psd,
        "accel_psd": spec.accel_psd,
        "bias_psd": spec.bias_psd,
        "noise_std": std,
        "init_std_w": spec.init_std_w,
        "init_std_x2": spec.init_std_a if spec.kind == "kalman" else spec.init_std_b,
        **c_model(controller.nominal),
    }


def _realism(r: RunSpec, timing: Timing, with_estimator: bool, row: Any) -> dict[str, np.ndarray]:
    """Fill the realism fields of one run's struct; the arrays it points to (pre-computed here
    exactly as :class:`fuzzysmc.realism.RealismBatch` computes them) are returned."""
    n_steps, sub, h = timing.n_steps, timing.substeps, timing.h
    parts: dict[str, np.ndarray] = {}
    if with_estimator:
        sensor = r.sensor or IDEAL_SENSOR
        row["sensor_decimation"] = sensor.decimation(timing.dt)
        row["sensor_bias"] = sensor.bias
        row["sensor_q"] = sensor.quantisation
        row["sensor_delay_steps"] = sensor.delay_steps(timing.dt)
        parts["sensor_noise"] = sensor.draw_noise(r.seed, sensor.n_samples(n_steps, timing.dt))
    a = r.actuator
    row["deadband"] = a.deadband
    if a.thrust_map is not None:
        parts["map_x"] = np.array([p[0] for p in a.thrust_map], dtype=np.float64)
        parts["map_y"] = np.array([p[1] for p in a.thrust_map], dtype=np.float64)
    curve = a.thruster_curve
    if curve is not None:
        parts["curve_cmd"] = curve.commands
        parts["curve_volt"] = curve.voltages
        parts["curve_thrust"] = curve.thrust.reshape(-1)
        row["curve_count"] = float(a.thrusters)
        row["curve_v0"] = a.supply_voltage
        row["curve_v1"] = a.voltage_end()
        row["curve_v_alloc"] = a.allocation_voltage
        row["curve_blend"] = a.curve_blend
    d = r.disturbance
    if d.waves is not None:
        comp = d.waves.components(r.seed)
        parts.update(wave_amp=comp.amp, wave_omega=comp.omega, wave_k=comp.k, wave_phase=comp.phase)
    if d.current is not None:
        hc = substep_hold(d.current.hold, h, "disturbance.current.hold")
        row["current_hold"] = hc
        parts["current"] = d.current.draw(r.seed, (n_steps * sub) // hc + 1)
    drop = r.plant.payload_drop
    if drop is not None:
        row["drop_substep"] = drop.first_substep(h)
        row["drop_mass"] = drop.delta_mass
        row["drop_force"] = drop.delta_buoyancy
    return parts


def runs_array(
    clib: CLib, runs: Sequence[RunSpec], timing: Timing, with_estimator: bool = False
) -> tuple[Any, list[np.ndarray], list[dict[str, np.ndarray]]]:
    """The runs as ``fsmc_sim_run_t`` records, their held noise and their realism arrays."""
    arr = make_runs(len(runs), clib)
    ref_kinds = clib.enums["fsmc_ref_kind_t"]
    noise: list[np.ndarray] = []
    realism: list[dict[str, np.ndarray]] = []
    for i, r in enumerate(runs):
        p, a, d, ref = r.plant, r.actuator, r.disturbance, r.reference
        hs = hold_steps(d, timing)
        row = arr[i]
        row["plant"] = (
            p.mass,
            p.damping,
            p.mass_amplitude,
            p.mass_period,
            p.damping_amplitude,
            p.damping_period,
            p.linear_damping,
            p.net_weight,
            int(p.surface),
        )
        row["actuator"] = (a.rate_max, a.thrust_max, a.tau)
        row["dist"] = (d.bias, d.amplitude, d.period, d.phase)
        row["ref"] = (
            ref_kinds[ref.kind],
            ref.z_start,
            ref.z_final,
            ref.t_step,
            ref.tau,
            ref.offset,
            ref.amplitude,
            ref.period,
            ref.phase,
            ref.rate_limit,
            ref.accel_limit,
        )
        row["z0"], row["w0"], row["depth_limit"] = p.z0, p.w0, p.depth_limit
        row["hold_steps"] = hs
        noise.append(d.draw_noise(r.seed, noise_length(hs, timing)))
        realism.append(_realism(r, timing, with_estimator, row))
    return arr, noise, realism
