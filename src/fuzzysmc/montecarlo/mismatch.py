"""Model mismatch as a sampled axis: the true vehicle of a run differs from the design values.

A run's mismatch (``[montecarlo.vary.mismatch]``, :class:`~fuzzysmc.scenario.montecarlo.MismatchSpec`)
is drawn from the third child of the run's seed sequence (:func:`draw`: one uniform variate per
quantity, in the fixed slots of :data:`~fuzzysmc.scenario.montecarlo.MISMATCH_FIELDS`), so declaring
it never changes the other draws of a study, and :func:`apply` makes the run's scenario from it. The
controller's ``[controller.nominal]`` model is not touched: it keeps the design values, and the gap
between it and the plant is what the mismatch measures.

:data:`STANDARD` is the model uncertainty ``tune --mismatch standard`` declares: mass (added mass
included), ``d_q`` and ``d_l`` ±30 %, ``W - B`` ±5 N, thrust ±15 %, up to 0.1 s more thruster lag,
the depth sensor at 20, 50 or 100 Hz (each multiple of a 100 Hz control period) and its noise ×1,
×1.5 or ×2. A scenario whose controller acts on the exact state (no ``[sensor]``, estimator
``none``) gets, with a sensor mismatch, the default depth sensor (1 cm noise, 2 mm quantisation) and
the constant-acceleration Kalman filter (:data:`ESTIMATOR`): the real vehicle measures its depth and
estimates its heave rate.

Examples
--------
>>> import numpy as np
>>> from fuzzysmc.scenario import load_scenario
>>> sc = load_scenario("suite_paper_case1")
>>> d = draw(STANDARD, np.random.SeedSequence(0))
>>> sorted(d) == sorted(MISMATCH_FIELDS)
True
>>> true = apply(sc, d)
>>> true.controller.nominal == sc.controller.nominal  # the design model is kept
True
>>> abs(true.plant.mass / sc.plant.mass - 1.0) <= 0.3
True
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import replace

import numpy as np

from fuzzysmc.plants.actuator import Actuator
from fuzzysmc.plants.sensors import DepthSensor
from fuzzysmc.scenario import EstimatorSpec, Scenario
from fuzzysmc.scenario.montecarlo import MISMATCH_FIELDS, MismatchSpec, Range

__all__ = [
    "ESTIMATOR",
    "MISMATCH_FIELDS",
    "PRESETS",
    "STANDARD",
    "apply",
    "draw",
    "mismatch_columns",
]

#: The issue's model uncertainty (see the module docstring); relative deviations are fractions.
STANDARD = MismatchSpec(
    mass=Range.uniform(-0.3, 0.3),
    damping=Range.uniform(-0.3, 0.3),
    linear_damping=Range.uniform(-0.3, 0.3),
    net_weight=Range.uniform(-5.0, 5.0),
    thrust_scale=Range.uniform(-0.15, 0.15),
    tau=Range.uniform(0.0, 0.1),
    sensor_rate=Range.choice((20.0, 50.0, 100.0)),
    sensor_noise=Range.choice((0.0, 0.5, 1.0)),
)
#: The velocity estimator a run of a scenario with the exact state gets with a sensor mismatch:
#: the constant-acceleration Kalman filter tuned to the run's sensor (``docs/assumptions.md``).
ESTIMATOR = EstimatorSpec(kind="kalman")
#: Named mismatch sets (``--mismatch NAME``); ``none`` declares no mismatch.
PRESETS: dict[str, MismatchSpec | None] = {"none": None, "standard": STANDARD}
_N_SLOTS = 16  # uniform variates drawn per run (only the first len(MISMATCH_FIELDS) are used)
_BIG = 1.0e6  # N: the end of the scaling map of an ideal thruster (beyond every command)


def mismatch_columns() -> tuple[str, ...]:
    """Names under which a run's draws are recorded (``mismatch.mass``, ...)."""
    return tuple(f"mismatch.{n}" for n in MISMATCH_FIELDS)


def draw(spec: MismatchSpec, seq: np.random.SeedSequence) -> dict[str, float]:
    """One run's mismatch: each declared quantity's value (``nan``-free), keyed by field name."""
    u = np.random.default_rng(seq).random(_N_SLOTS).tolist()
    out = {}
    for i, name in enumerate(MISMATCH_FIELDS):
        r: Range | None = getattr(spec, name)
        if r is not None:
            out[name] = r.sample(u[i])
    return out


def apply(scenario: Scenario, values: Mapping[str, float]) -> Scenario:
    """``scenario`` with its true vehicle moved by the drawn ``values`` (its nominal model kept).

    Raises
    ------
    ValueError
        A sensor rate whose period is not a multiple of the control period (from the sensor).
    """
    if not values:
        return scenario
    v = dict(values)
    p, act = scenario.plant, scenario.actuator
    plant = replace(
        p,
        mass=p.mass * (1.0 + v.get("mass", 0.0)),
        damping=p.damping * (1.0 + v.get("damping", 0.0)),
        linear_damping=p.linear_damping * (1.0 + v.get("linear_damping", 0.0)),
        net_weight=p.net_weight + v.get("net_weight", 0.0),
    )
    act = replace(act, tau=act.tau + v.get("tau", 0.0))
    scale = 1.0 + v.get("thrust_scale", 0.0)
    if scale != 1.0:
        act = _scaled_thrust(act, scale)
    sensor, est = scenario.sensor, scenario.estimator
    if "sensor_rate" in v or "sensor_noise" in v:
        if sensor is None and est.kind == "none":  # exact state: measure it as a vehicle does
            sensor, est = DepthSensor(), ESTIMATOR
        s = sensor or DepthSensor()
        sensor = replace(
            s,
            rate=v.get("sensor_rate", s.rate),
            noise_std=s.noise_std * (1.0 + v.get("sensor_noise", 0.0)),
        )
        sensor.decimation(scenario.simulation.dt)  # refuse a rate off the control grid
    return replace(scenario, plant=plant, actuator=act, sensor=sensor, estimator=est)


def _scaled_thrust(act: Actuator, scale: float) -> Actuator:
    """The actuator producing ``scale`` times its thrust: a command-to-thrust map (scaled when it
    has one), or with a measured curve the supply voltage scaled, the allocation keeping the
    design voltage."""
    if act.curve != "none":
        va = act.allocation_voltage
        return replace(
            act,
            supply_voltage=act.supply_voltage * scale,
            supply_voltage_end=act.supply_voltage_end * scale,
            allocation_voltage=act.supply_voltage if math.isnan(va) else va,
        )
    table = act.thrust_map
    if table is None:
        end = act.thrust_max if math.isfinite(act.thrust_max) else _BIG
        table = ((-end, -end), (end, end))
    return replace(act, thrust_map=tuple((x, y * scale) for x, y in table))
