"""Does a design hold depth at the rate it flies? The acceptance measurement of the rate-aware design.

For a scenario (a design of ``bluerov2_heavy`` at 20 Hz with the 10 Hz sensor by default), each case
is a step of ``dz`` (10 m and 1 m) with the plant's net weight ``W - B`` off the design's value by
``dwb`` (0, +3, -3 N). A run lasts the reference's manoeuvre, ``WAIT`` s, then a ``WINDOW`` s hold
window; in the window the case must keep ``|z - z_final| <= 0.05 m`` (settled into ±5 cm), a mean
error within ±0.02 m, and at most 30 thrust reversals per minute
(:func:`fuzzysmc.metrics.thrust_reversals` over the window). The criteria are those of
docs/vehicles.md, "Designing for the rate it flies". The loop is simulated as designed for: 20 Hz
control, the 10 Hz sensor and its 0.15 s transport delay (``[sensor] delay``), the Kalman filter.

Usage::

    python scripts/hold_acceptance.py              # the table: before (100 Hz design) / after
    python scripts/hold_acceptance.py --controller smc
    python scripts/hold_acceptance.py --curve      # the thrusters on the vehicle's T200 curve
    python scripts/hold_acceptance.py --no-delay   # the sensor without its transport delay
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from collections.abc import Sequence

import numpy as np

import fuzzysmc
from fuzzysmc.design import design
from fuzzysmc.design_rate import Loop
from fuzzysmc.metrics import thrust_reversals
from fuzzysmc.scenario import Scenario, parse_scenario

BAND = 0.05  # m, settled
MEAN_MAX = 0.02  # m, mean steady error
REVERSALS_MAX = 30.0  # 1/min while holding
WAIT = 30.0  # s after the manoeuvre before the hold window
WINDOW = 60.0  # s, the hold window
STEPS = (10.0, 1.0)  # m
OFFSETS = (0.0, 3.0, -3.0)  # N, W - B off the design's value
GOAL = Loop(rate=20.0, sensor_rate=10.0, delay=0.15, estimator="kalman")


@dataclasses.dataclass(frozen=True)
class Case:
    """One case's numbers (SI units)."""

    dz: float  # m
    dwb: float  # N
    t_settle: float  # s, last exit from ±5 cm (NaN: never settled)
    max_error: float  # m, in the hold window
    mean_error: float  # m, in the hold window
    reversals: float  # 1/min, in the hold window

    @property
    def ok(self) -> bool:
        return (
            self.max_error <= BAND
            and abs(self.mean_error) <= MEAN_MAX
            and self.reversals <= REVERSALS_MAX
        )


def manoeuvre_time(sc: Scenario) -> float:
    """When the reference stops moving (s): the shaped step's end, else the step time."""
    ref = sc.reference
    if not ref.shaped:
        return ref.t_step
    _, ta, tc, _ = ref.profile()
    return ref.t_step + 2.0 * ta + tc


def measure(sc: Scenario, dz: float, dwb: float, backend: str = "c") -> Case:
    """Simulate one case of ``sc`` (module docstring)."""
    ref = dataclasses.replace(sc.reference, z_final=sc.reference.z_start + dz)
    probe = dataclasses.replace(sc, reference=ref)
    t_hold = manoeuvre_time(probe) + WAIT
    plant = dataclasses.replace(sc.plant, net_weight=sc.plant.net_weight + dwb)
    sim = dataclasses.replace(sc.simulation, t_final=math.ceil(t_hold + WINDOW), backend=backend)
    res = fuzzysmc.simulate(dataclasses.replace(probe, plant=plant, simulation=sim))
    t, e = res.time, res.traces["z"] - ref.z_final
    outside = np.flatnonzero(np.abs(e) > BAND)
    if outside.size == 0:
        t_settle = 0.0
    elif outside[-1] + 1 < t.size:
        t_settle = float(t[outside[-1] + 1])
    else:
        t_settle = math.nan
    win = t >= t_hold
    return Case(
        dz,
        dwb,
        t_settle,
        float(np.max(np.abs(e[win]))),
        float(np.mean(e[win])),
        thrust_reversals(res.traces["u_applied"][win], res.dt),
    )


def measure_all(sc: Scenario, backend: str = "c") -> list[Case]:
    """Every case of ``sc``: each step of :data:`STEPS` with each offset of :data:`OFFSETS`."""
    return [measure(sc, dz, dwb, backend) for dz in STEPS for dwb in OFFSETS]


def at_rate(text: str, loop: Loop = GOAL) -> Scenario:
    """A scenario flown at ``loop``'s rates with the shipped sensor, ``loop``'s delay and its
    estimator (what the 100 Hz design on the true state meets in the water)."""
    sc = parse_scenario(text, source="at_rate")
    dt = loop.period
    substeps = max(1, math.ceil(dt / 0.001 - 1e-9))
    sim = dataclasses.replace(sc.simulation, dt=dt, substeps=substeps)
    sensor = fuzzysmc.DepthSensor(rate=loop.sensor_hz, noise_std=loop.noise_std, delay=loop.delay)
    est = dataclasses.replace(sc.estimator, kind=loop.estimator)
    return dataclasses.replace(sc, simulation=sim, sensor=sensor, estimator=est)


def table(rows: Sequence[tuple[str, list[Case]]]) -> str:
    """The Markdown table of the cases of each labelled design."""
    out = [
        "| design | step | W - B off | settles (s) | max \\|e\\| held (cm) | mean e (cm) | "
        "reversals (1/min) | meets |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for label, cases in rows:
        for c in cases:
            settle = "never" if math.isnan(c.t_settle) else f"{c.t_settle:.1f}"
            out.append(
                f"| {label} | {c.dz:g} m | {c.dwb:+g} N | {settle} | {100 * c.max_error:.1f} | "
                f"{100 * c.mean_error:+.2f} | {c.reversals:.0f} | {'yes' if c.ok else 'no'} |"
            )
    return "\n".join(out)


def designs(controller: str, *, curve: bool, delay: bool = True) -> tuple[Scenario, Scenario]:
    """The 100 Hz design flown at :data:`GOAL`'s rates, and the design for :data:`GOAL`; on the
    vehicle's T200 curve (``curve``) or its linear map, with the sensor's 0.15 s delay simulated
    or not (``delay``)."""
    loop = GOAL if delay else dataclasses.replace(GOAL, delay=0.0)
    extra = '\n[actuator]\ncurve = "vehicle"\n' if curve else ""
    before = at_rate(design("bluerov2_heavy", controller=controller).text + extra, loop)
    after = design("bluerov2_heavy", controller=controller, loop=GOAL, linear_map=not curve)
    sc = after.scenario
    if not delay and sc.sensor is not None:
        sc = dataclasses.replace(sc, sensor=dataclasses.replace(sc.sensor, delay=0.0))
    return before, sc


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--controller", default="fsmc_all")
    p.add_argument(
        "--curve", action="store_true", help="fly the vehicle's thruster curve (actuator.curve)"
    )
    p.add_argument(
        "--no-delay", action="store_true", help="simulate the sensor without its 0.15 s delay"
    )
    args = p.parse_args(argv)
    before, after = designs(args.controller, curve=args.curve, delay=not args.no_delay)
    rows = [
        (f"100 Hz design ({args.controller})", measure_all(before)),
        (f"--rate 20 --sensor-rate 10 --delay 0.15 ({args.controller})", measure_all(after)),
    ]
    print(table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
