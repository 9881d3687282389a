"""Flights in MANUAL mode on the autopilot's clock: a thrust policy sent as ``MANUAL_CONTROL.z``.

:func:`fly_manual` runs one policy (a thrust request in N from time, depth and whether the depth
sample is new) at ``rate`` Hz of the autopilot's clock
(:class:`~fuzzysmc.mavlink.session.ArduSubSession`), with pressure depth, while the vehicle is
armed in MANUAL; the policies:

* :class:`ScheduleThrust`: an open-loop schedule (``fuzzysmc excite``'s manoeuvre, zero-order hold);
* :class:`ClosedLoopThrust`: the closed-loop-safe excitation
  (:class:`~fuzzysmc.identify.closed_loop.ClosedLoopExcitation`), its heave rate from a filtered
  difference of the depth;
* :class:`ControllerThrust`: a scenario's controller (the stepper and heave-rate estimator of
  ``fuzzysmc mavlink``, :func:`~fuzzysmc.mavlink.stepper.decide`) on its reference.

**Pilot gain**: ArduSub scales ``z - 500`` by its pilot gain ``g`` (``NAMED_VALUE_FLOAT
"PilotGain"``, ``JS_GAIN_DEFAULT`` 0.5 by default) before the motors; a thrust is sent through
:func:`~fuzzysmc.mavlink.mapping.thrust_to_z` with that gain: the authority is reduced to the
fraction ``g`` of full thrust, and the thrust logged is what the sent ``z`` produces.

Each period's row (:data:`FLIGHT_COLUMNS`) holds the depth, the thrust, ``z`` and the mean PWM of
the vertical motor outputs (``SERVO_OUTPUT_RAW`` 5-8); a flight stops at ``duration``, beyond
``max_depth`` (neutral), or when the vehicle leaves MANUAL or disarms (:class:`FlightOutcome`
says which).
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

from fuzzysmc.identify.closed_loop import ClosedLoopExcitation
from fuzzysmc.mavlink.mapping import Z_NEUTRAL, thrust_to_z
from fuzzysmc.mavlink.records import write_text_atomic
from fuzzysmc.mavlink.session import ARDUSUB_MODE_NUMBERS, ArduSubSession
from fuzzysmc.mavlink.stepper import ControllerStepper, RateEstimator, decide
from fuzzysmc.plants.actuator import CURVE_BLEND
from fuzzysmc.reference import Reference
from fuzzysmc.vehicles import Vehicle

__all__ = [
    "FLIGHT_COLUMNS",
    "ClosedLoopThrust",
    "ControllerThrust",
    "FlightLog",
    "FlightOutcome",
    "ScheduleThrust",
    "ThrustPolicy",
    "fly_manual",
    "stop_reason",
    "z_for_gain",
]

FLIGHT_COLUMNS = (
    "time [s]", "depth [m]", "ekf_depth [m]", "z_d [m]", "request [N]", "thrust [N]", "z [1]",
    "pwm [us]", "armed [1]", "mode [1]", "true_depth [m]",
)  # fmt: skip
"""The columns of a flight log (``pwm``: the mean of the vertical motor outputs; ``true_depth``:
a SITL's own, from ``SIM_STATE``, ``nan`` on a real vehicle)."""
VERTICAL_SERVOS = (5, 6, 7, 8)
"""ArduSub's vertical motor outputs of the ``vectored_6dof`` frame (BlueROV2 Heavy)."""


class ThrustPolicy(Protocol):
    """What a MANUAL flight asks each period: the thrust request (N, positive down)."""

    def thrust(self, t: float, depth: float, fresh: bool) -> float: ...

    def target(self, t: float) -> float:
        """The depth aimed at (m; ``nan`` for an open-loop schedule)."""
        ...


def z_for_gain(
    vehicle: Vehicle,
    thrust: float,
    gain: float,
    voltage: float | None = None,
    blend: float = CURVE_BLEND,
    rest: int = 0,
) -> tuple[int, float]:
    """``(z, thrust)``: the ``MANUAL_CONTROL.z`` of a thrust request (N) under pilot gain ``gain``
    and the thrust (N) that ``z`` produces (see the module docstring); with ``voltage`` (V) through
    the inverse of the vehicle's measured curve (``blend``: N per thruster; ``rest``: the side of
    its dead zone a request rests on; :func:`~fuzzysmc.mavlink.mapping.allocate`).

    Raises ``ValueError`` for a gain outside ``(0, 1]``.

    >>> from fuzzysmc.vehicles import load_vehicle
    >>> v = load_vehicle("bluerov2_heavy")
    >>> z_for_gain(v, 50.0, 1.0)[0], z_for_gain(v, 50.0, 0.5)[0], z_for_gain(v, 500.0, 0.5)[0]
    (379, 257, 0)
    """
    cmd = thrust_to_z(vehicle, thrust, gain, voltage, blend, rest)
    return cmd.z, cmd.thrust


@dataclass
class ScheduleThrust:
    """An open-loop thrust schedule ``thrust[k]`` (N) from ``time[k]`` (s), held between samples."""

    time: list[float]
    values: list[float]

    def thrust(self, t: float, depth: float, fresh: bool) -> float:
        k = 0
        while k + 1 < len(self.time) and self.time[k + 1] <= t:
            k += 1
        return self.values[k] if t <= self.time[-1] else 0.0

    def target(self, t: float) -> float:
        return math.nan


@dataclass
class ClosedLoopThrust:
    """The closed-loop excitation; heave rate from the depth difference, low-pass ``tau`` (s)."""

    plan: ClosedLoopExcitation
    tau: float = 0.3
    _z: float = math.nan
    _t: float = math.nan
    _w: float = 0.0

    def thrust(self, t: float, depth: float, fresh: bool) -> float:
        if fresh and math.isfinite(self._z) and t > self._t:
            dt = t - self._t
            a = dt / (self.tau + dt)
            self._w += a * ((depth - self._z) / dt - self._w)
        if fresh:
            self._z, self._t = depth, t
        return self.plan.thrust(t, depth, self._w)

    def target(self, t: float) -> float:
        return self.plan.reference(t)


@dataclass
class ControllerThrust:
    """A scenario's controller on ``reference`` (what ``fuzzysmc mavlink`` runs each period)."""

    stepper: ControllerStepper
    estimator: RateEstimator
    vehicle: Vehicle
    reference: Reference
    gain: float = 1.0  # the pilot gain (fly_manual keeps it current)
    voltage: float | None = None  # V: allocate through the vehicle's measured curve
    blend: float = CURVE_BLEND  # N per thruster: the curve's inverse's ramp through its dead-band
    rest: int = 0  # the side of the curve's dead zone a request rests on (+1 down, -1 up, 0 off)
    _u_prev: float = 0.0

    def thrust(self, t: float, depth: float, fresh: bool) -> float:
        ref = self.reference.sample(t)
        r = (float(ref.z_d[0]), float(ref.zd_dot[0]), float(ref.zd_ddot[0]))
        d = decide(self.stepper, self.estimator, self.vehicle, t, r, depth, math.nan, fresh,
                   self._u_prev, False, self.gain, self.voltage, self.blend,
                   self.rest)  # fmt: skip
        self._u_prev = d.commanded
        return d.request if d.status == "ok" else 0.0

    def target(self, t: float) -> float:
        return float(self.reference.sample(t).z_d[0])


@dataclass
class FlightLog:
    """One row per control period (:data:`FLIGHT_COLUMNS`)."""

    rows: list[tuple[float, ...]] = field(default_factory=list)

    def to_csv(self) -> str:
        """The log as CSV text."""
        buf = io.StringIO()
        wr = csv.writer(buf, lineterminator="\n")
        wr.writerow(FLIGHT_COLUMNS)
        for r in self.rows:
            wr.writerow([f"{x:.6g}" for x in r])
        return buf.getvalue()

    def column(self, name: str) -> list[float]:
        """One column by its name (with or without the unit)."""
        names = [c.split(" [")[0] for c in FLIGHT_COLUMNS]
        i = names.index(name.split(" [")[0])
        return [r[i] for r in self.rows]


@dataclass
class FlightOutcome:
    """How a flight ended: ``reason`` (``duration``, ``max_depth``, ``disarmed``, ``mode``)."""

    reason: str
    log: FlightLog
    t_first_thrust: float = math.nan  # s, the first period with a non-zero thrust


def pwm_mean(session: ArduSubSession) -> float:
    """The mean vertical motor output (µs; ``nan`` before ``SERVO_OUTPUT_RAW``)."""
    if not session.servos:
        return math.nan
    return sum(session.servos[i - 1] for i in VERTICAL_SERVOS) / len(VERTICAL_SERVOS)


def stop_reason(session: ArduSubSession, mode: str, max_depth: float) -> str | None:
    """Why a flight in ``mode`` must stop now (``disarmed``, ``mode``, ``max_depth``), or ``None``:
    the one guard of :func:`fly_manual` and :func:`~fuzzysmc.mavlink.outer.fly_outer`."""
    if not session.armed:
        return "disarmed"
    if session.mode != ARDUSUB_MODE_NUMBERS[mode]:
        return "mode"
    if session.depth > max_depth:
        return "max_depth"
    return None


def flight_row(s: ArduSubSession, t: float, z_d: float, request: float, thrust: float,
               z: int) -> tuple[float, ...]:  # fmt: skip
    """One :data:`FLIGHT_COLUMNS` row of the session's current state."""
    return (t, s.depth, -s.ekf_up, z_d, request, thrust, float(z), pwm_mean(s), float(s.armed),
            float(s.mode if s.mode is not None else -1), s.true_depth)  # fmt: skip


def fly_manual(
    session: ArduSubSession,
    policy: ThrustPolicy,
    duration: float,
    rate: float = 20.0,
    max_depth: float = math.inf,
    log: Path | None = None,
    voltage: float | None = None,
    blend: float = CURVE_BLEND,
    rest: int = 0,
) -> FlightOutcome:
    """Fly ``policy`` for ``duration`` s of autopilot time at ``rate`` Hz (module docstring);
    ``voltage``, ``blend`` and ``rest``: the thrust map (:func:`z_for_gain`).

    The vehicle must be armed in MANUAL already (:meth:`ArduSubSession.arm`,
    :meth:`~ArduSubSession.set_mode`); neutral is sent when the flight ends for any reason.
    """
    if not (math.isfinite(rate) and rate > 0.0):
        raise ValueError(f"rate: must be finite and > 0 Hz, got {rate!r}")
    gain = session.pilot_gain if math.isfinite(session.pilot_gain) else 1.0
    v = session.vehicle
    dt = 1.0 / rate
    out = FlightOutcome("duration", FlightLog())
    session.pump()
    t0 = session.boot_time
    last_p = session.pressure_time
    k = 0
    try:
        while k * dt <= duration + 1e-9:
            session.wait_boot(t0 + k * dt)
            t = k * dt
            why = stop_reason(session, "MANUAL", max_depth)
            if why is not None:
                out.reason = why
                break
            fresh = session.pressure_time != last_p
            last_p = session.pressure_time
            if math.isfinite(session.pilot_gain):
                gain = session.pilot_gain
            if isinstance(policy, ControllerThrust):
                policy.gain = gain
            request = policy.thrust(t, session.depth, fresh)
            z, thrust = z_for_gain(v, request, gain, voltage, blend, rest)
            session.manual_control(z)
            if thrust != 0.0 and math.isnan(out.t_first_thrust):
                out.t_first_thrust = t
            out.log.rows.append(flight_row(session, t, policy.target(t), request, thrust, z))
            k += 1
    finally:
        for _ in range(3):
            session.manual_control(Z_NEUTRAL)
        if log is not None:
            write_text_atomic(log, out.log.to_csv())
    return out
