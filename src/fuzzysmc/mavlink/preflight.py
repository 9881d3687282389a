"""The bridge's preflight: what it asks of the vehicle and checks before it takes control.

In this order, after the vehicle's first heartbeat (``docs/mavlink.md``, "Preflight"):

1. **streams**: ``MAV_CMD_SET_MESSAGE_INTERVAL`` for the depth streams at the telemetry rate
   (``SCALED_PRESSURE2``, ``GLOBAL_POSITION_INT``; ``VFR_HUD`` only when it is the forced source)
   (``SYS_STATUS`` at 1 Hz when flying a measured thruster curve: its battery voltage; the IMU
   message and ``ATTITUDE`` at the IMU filter's rate when it estimates the depth)
   and ``PARAM_REQUEST_READ`` of ``JS_GAIN_DEFAULT`` and ``JS_THR_GAIN``, repeated every second of
   the measurement window (a request lost while the autopilot boots is asked again);
2. **mode** (``--set-mode``): ``MAV_CMD_DO_SET_MODE`` every :data:`RETRY` s until the heartbeat
   reports the mode; without the flag the vehicle's mode must be a supported one;
3. **measurement**: arrivals counted over the window's second half (after the requests took);
   the depth source chosen (``auto``: the
   pressure when its stream comes at the rate, else ``relative_alt``) and zeroed on the same
   samples (refused when they spread by more than :data:`SPREAD_MAX`), ``relative_alt`` checked
   against the stated start depth, the measured rate checked against the required one,
   the gain read;
4. **arming** (``--arm``): ``MAV_CMD_COMPONENT_ARM_DISARM`` every :data:`RETRY` s until the
   heartbeat's armed flag is set (ArduSub refuses while its EKF is not ready); without the flag
   the bridge waits for the pilot to arm.

Each step has until ``--wait`` s; one that does not take refuses the flight (exit 2) with the
reason named: nothing is flown on a guess.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, Protocol

from fuzzysmc.mavlink.ardusub import (
    CUSTOM_MODE_ENABLED,
    GAIN_PARAMS,
    MAV_CMD_ARM,
    MAV_CMD_SET_MESSAGE_INTERVAL,
    MAV_CMD_SET_MODE,
    MESSAGE_IDS,
    MODES,
    RESULTS,
    SUPPORTED_MODES,
    VehicleState,
    mode_name,
)
from fuzzysmc.mavlink.clock import Loop
from fuzzysmc.mavlink.depth import STREAM_OF, DepthReader
from fuzzysmc.mavlink.mapping import Z_MAX, Z_MIN, z_to_thrust
from fuzzysmc.vehicles import Vehicle

__all__ = ["RATE_TOLERANCE", "RETRY", "SPREAD_MAX", "Host", "preflight"]

RETRY = 1.0
"""s between repeated commands (mode, arming) and stream requests."""
RATE_TOLERANCE = 0.9
"""The measured rate of the depth stream may be this fraction of the required one (arrival
jitter over a short window)."""
SPREAD_MAX = 2.0
"""m: the largest spread of the depth samples the zero is taken from (ArduSub SITL's pressure
depth spreads by about 0.5 m at rest)."""


class Host(Protocol):
    """What the preflight uses of the bridge (``fuzzysmc.mavlink.bridge``)."""

    o: Any  # BridgeOptions
    out: Any  # BridgeOutcome
    conn: Any
    clock: Any
    signals: Any
    state: VehicleState
    reader: DepthReader
    vehicle: Vehicle
    estimator: Any  # RateEstimator or ImuEstimator
    raws: dict[str, list[tuple[float, float]]]
    measuring: bool
    source: str | None
    gain: float
    sys: int | None
    comp: int | None

    def event(self, text: str, t: float | None = None) -> None: ...
    def refuse(self, why: str) -> None: ...
    def pump(self, until: float) -> Loop[None]: ...


def _ack(b: Host, command: int) -> str:
    r = b.state.acks.get(command)
    return "no COMMAND_ACK" if r is None else f"COMMAND_ACK {RESULTS.get(r, r)}"


def _command(b: Host, command: int, *params: float) -> None:
    p = [*params, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0][:7]
    b.conn.mav.command_long_send(b.sys, b.comp or 1, command, 0, *p)


def _imu_streams(b: Host) -> tuple[str, ...]:
    """The IMU filter's streams (none for another estimator)."""
    return tuple(getattr(b.estimator, "streams", ()))


def _request_streams(b: Host) -> None:
    kinds = ["SCALED_PRESSURE2", "GLOBAL_POSITION_INT"]
    if b.o.depth_source == "vfr_hud":
        kinds.append("VFR_HUD")
    for kind in kinds:
        _command(b, MAV_CMD_SET_MESSAGE_INTERVAL, MESSAGE_IDS[kind], 1e6 / b.o.telemetry)
    if b.o.thrust_map == "curve" and b.vehicle.curve != "linear":  # its battery voltage, 1 Hz
        _command(b, MAV_CMD_SET_MESSAGE_INTERVAL, MESSAGE_IDS["SYS_STATUS"], 1e6)
    for kind in _imu_streams(b):
        _command(b, MAV_CMD_SET_MESSAGE_INTERVAL, MESSAGE_IDS[kind], 1e6 / b.estimator.rate)
    for name in GAIN_PARAMS:
        if name not in b.state.params:
            b.conn.mav.param_request_read_send(b.sys, b.comp or 1, name.encode(), -1)


def _until(
    b: Host,
    what: Callable[[], str],
    done: Callable[[], bool],
    act: Callable[[], None] | None = None,
) -> Loop[bool]:
    """Pump until ``done()`` holds, calling ``act()`` every :data:`RETRY` s; ``False`` (and the
    refusal, ``what()``, set) after ``--wait`` s."""
    deadline = b.clock.now() + b.o.wait
    next_act = b.clock.now()
    while not done():
        if b.signals.received is not None:
            return False
        now = b.clock.now()
        if now >= deadline:
            b.refuse(f"{what()} within {b.o.wait:g} s")
            return False
        if act is not None and now >= next_act:
            act()
            next_act = now + RETRY
        yield from b.pump(min(now + 0.1, deadline, next_act if act is not None else deadline))
    return True


def _mode(b: Host) -> Loop[bool]:
    o = b.o
    if o.set_mode is None:
        if not (
            yield from _until(b, lambda: "no heartbeat mode", lambda: b.state.mode is not None)
        ):
            return False
        name = mode_name(b.state.mode)
        if name not in SUPPORTED_MODES:
            b.refuse(f"the vehicle is in {name}: the bridge flies in {' or '.join(sorted(SUPPORTED_MODES))} "
                     "(--set-mode MANUAL sets it)")  # fmt: skip
            return False
        return True
    mode = o.set_mode.upper()
    number = MODES[mode]
    b.event(f"mode {mode} requested")

    def ask() -> None:
        _command(b, MAV_CMD_SET_MODE, CUSTOM_MODE_ENABLED, number)

    ok = yield from _until(
        b, lambda: f"mode {mode} not confirmed ({_ack(b, MAV_CMD_SET_MODE)})",
        lambda: b.state.mode == number, ask,
    )  # fmt: skip
    if ok:
        b.event(f"mode {mode} confirmed by the heartbeat ({_ack(b, MAV_CMD_SET_MODE)})")
    return ok


def _measure(b: Host) -> Loop[bool]:
    o, st = b.o, b.state
    start = b.clock.now()
    b.measuring = True
    end = start + o.measure
    next_req = start
    while b.clock.now() < end:
        if b.signals.received is not None:
            return False
        if b.clock.now() >= next_req:
            _request_streams(b)
            next_req = b.clock.now() + RETRY
        yield from b.pump(min(end, next_req))
    b.measuring = False
    now = b.clock.now()
    # the rates of the window's second half: what the requests made of the streams
    half = start + 0.5 * o.measure
    rates = {k: st.rate(k, half, now) for k in (*STREAM_OF.values(), *_imu_streams(b))}
    b.out.rates = {k: round(v, 3) for k, v in rates.items()}
    b.event("measured rates: " + ", ".join(f"{k} {v:.1f} Hz" for k, v in rates.items()))
    need = RATE_TOLERANCE * o.min_rate
    source = o.depth_source
    if source == "auto":
        source = "scaled_pressure2"
        if rates["SCALED_PRESSURE2"] < need and rates["GLOBAL_POSITION_INT"] >= need:
            source = "global_position_int"
    if source == "scaled_pressure2" and not (b.reader.rho > 0.0):
        b.refuse(f"vehicle {b.vehicle.name!r} has no water density for the pressure depth: "
                 "give --density KG/M3 or another --depth-source")  # fmt: skip
        return False
    for kind in _imu_streams(b):  # the IMU filter's prediction needs its stream at its rate
        if not rates[kind] >= RATE_TOLERANCE * b.estimator.rate:
            b.refuse(f"{kind} arrives at {rates[kind]:.2f} Hz, below the IMU filter's "
                     f"{b.estimator.rate:g} Hz (--imu-rate)")  # fmt: skip
            return False
    rate = rates[STREAM_OF[source]]
    if not rate >= need:
        b.refuse(f"{STREAM_OF[source]} arrives at {rate:.2f} Hz, below the required "
                 f"{o.min_rate:g} Hz (--min-rate; requested {o.telemetry:g} Hz)")  # fmt: skip
        return False
    # the second half too: what a boot changed first (an altitude of 0 until the EKF has an
    # origin, then 584 m) is left out of the zero
    raws = [raw for t, raw in b.raws.get(source, []) if t >= half]
    if not raws:
        b.refuse(f"no {STREAM_OF[source]} sample in the measurement window")
        return False
    if source == "global_position_int":
        median = sorted(raws)[len(raws) // 2]
        if abs(median - o.start_depth) > o.depth_margin:
            b.refuse(f"GLOBAL_POSITION_INT.relative_alt reads a depth of {median:.3f} m at the start, "
                     f"not the start depth {o.start_depth:g} m (±{o.depth_margin:g} m): it is an "
                     "altitude above another datum; use --depth-source scaled_pressure2 or state "
                     "--start-depth")  # fmt: skip
            return False
    spread = (max(raws) - min(raws)) / (b.reader.rho_g if source == "scaled_pressure2" else 1.0)
    if spread > SPREAD_MAX:
        b.refuse(f"{STREAM_OF[source]} moved by {spread:.3f} m of depth within the last "
                 f"{0.5 * o.measure:g} s of the measurement window (more than {SPREAD_MAX:g} m): "
                 "the vehicle must be still at --start-depth")  # fmt: skip
        return False
    b.reader.zero(source, raws)
    b.source = source
    zeroed = ", zeroed at the start depth" if source in b.reader.zeros else ""
    b.event(f"depth from {STREAM_OF[source]} ({len(raws)} samples at the start, spread "
            f"{spread:.3f} m{zeroed})")  # fmt: skip
    gain, why = st.gain()
    if gain is None:
        b.refuse(f"pilot gain: {why}; the thrust map needs it")
        return False
    b.gain = gain
    down, up = z_to_thrust(b.vehicle, Z_MIN, gain), z_to_thrust(b.vehicle, Z_MAX, gain)
    b.event(f"throttle gain {gain:g} (pilot gain x JS_THR_GAIN): authority {-up:.1f} N up, "
            f"{down:.1f} N down")  # fmt: skip
    w = b.vehicle.net_weight
    if not (up < -w < down):  # the thrust that holds the vehicle still: -(W - B)
        b.refuse(f"pilot gain {gain:g}: the reduced authority cannot hold the vehicle's net "
                 f"weight {w:.2f} N (raise JS_GAIN_DEFAULT or the pilot gain)")  # fmt: skip
        return False
    return not math.isnan(gain)


def _arm(b: Host) -> Loop[bool]:
    st = b.state
    if st.armed:
        return True
    if not b.o.arm:
        b.event("waiting for the pilot to arm the vehicle")
        return (yield from _until(b, lambda: "the vehicle not armed", lambda: bool(st.armed)))
    b.event("arming requested")

    def ask() -> None:
        _command(b, MAV_CMD_ARM, 1.0)

    ok = yield from _until(
        b, lambda: f"arming not confirmed ({_ack(b, MAV_CMD_ARM)})", lambda: bool(st.armed), ask
    )
    if ok:
        b.event(f"armed: confirmed by the heartbeat ({_ack(b, MAV_CMD_ARM)})")
    return ok


def preflight(b: Host) -> Loop[bool]:
    """Run the preflight steps (the module docstring); ``False``: refused or stopped."""
    b.conn.target_system = b.sys
    b.conn.target_component = b.comp if b.comp is not None else 1
    for step in (_mode, _measure, _arm):
        if not (yield from step(b)):
            return False
    return True
