"""The companion-computer depth controller: a scenario's controller flying a MAVLink vehicle.

The contract is ``docs/mavlink.md`` ("The contract"); in short: our ``HEARTBEAT`` at 1 Hz from the
start, wait for the vehicle's (``MAV_TYPE_SUBMARINE``), then the preflight
(:mod:`~fuzzysmc.mavlink.preflight`: streams requested and measured, mode and arming confirmed, the
pilot gain read, the depth source chosen and zeroed), depth from :mod:`~fuzzysmc.mavlink.depth`,
heave rate from ``vz``, the scenario's estimator or the IMU filter (:mod:`~fuzzysmc.mavlink.imu`),
physically impossible samples rejected (:mod:`~fuzzysmc.mavlink.plausible`), ``MANUAL_CONTROL`` at
the command rate with ``z`` from :func:`~fuzzysmc.mavlink.mapping.thrust_to_z` through the
vehicle's gain, only while it is armed in a supported mode (neutral otherwise, the controller
reset), and the failsafes below, each logged with its time (one clock, from the bridge's start).
Exit codes: :data:`EXIT_DONE`, :data:`EXIT_REFUSED`, :data:`EXIT_FAILSAFE`, 130 (SIGINT), 143
(SIGTERM).

The loop reads time only from a clock and yields its waits (:mod:`~fuzzysmc.mavlink.clock`):
:func:`run_bridge` runs it on the wall clock, :func:`bridge_loop` hands it to a
:class:`~fuzzysmc.mavlink.clock.LockStep` (the loopback tests), over a link given open (an
in-memory one, :mod:`fuzzysmc.mavlink.pipe`) or opened from the URL: the loop is the same.
"""

from __future__ import annotations

import math
import signal
import sys
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal, TextIO

from fuzzysmc.mavlink.ardusub import SUPPORTED_MODES, VehicleState, mode_name
from fuzzysmc.mavlink.clock import AutopilotClock, Clock, Loop, TimeSource, Wait, WallClock, drive
from fuzzysmc.mavlink.depth import DepthReader, DepthSource
from fuzzysmc.mavlink.imu import ImuEstimator
from fuzzysmc.mavlink.link import (
    MAV_TYPE_ONBOARD_CONTROLLER,
    MAV_TYPE_SUBMARINE,
    SignalFlag,
    StopFlag,
    open_link,
    send_heartbeat,
)
from fuzzysmc.mavlink.mapping import Z_NEUTRAL
from fuzzysmc.mavlink.plausible import DEPTH_MARGIN, Plausibility
from fuzzysmc.mavlink.preflight import preflight
from fuzzysmc.mavlink.records import ControlLog, write_text_atomic
from fuzzysmc.mavlink.stepper import ControllerStepper, RateEstimator, decide
from fuzzysmc.plants.actuator import CURVE_BLEND
from fuzzysmc.reference import Reference
from fuzzysmc.vehicles import Vehicle

__all__ = ["DEPTH_TIMEOUT", "EXIT_DONE", "EXIT_FAILSAFE", "EXIT_REFUSED", "HEARTBEAT_TIMEOUT",
           "NEUTRAL_REPEATS", "BridgeOptions", "BridgeOutcome", "bridge_loop", "run_bridge"]  # fmt: skip

DEPTH_TIMEOUT = 0.5
"""No depth sample for longer than this (s) → neutral until depth returns; a tick later than this
(the process starved) → on to the present period, the estimator predicting through the skipped
ones (never replayed: their commands would be stale)."""
HEARTBEAT_TIMEOUT = 2.0
"""No vehicle heartbeat for longer than this (s) → neutral until it returns (before ArduSub's own
3 s pilot-input hold ends and it disarms)."""
NEUTRAL_REPEATS = 3
"""Neutral commands sent when the run ends (stop, failsafe stop, SIGINT, SIGTERM)."""
EXIT_DONE = 0
"""The run reached ``--duration``."""
EXIT_REFUSED = 2
"""The preflight refused the flight (a mode, arming, rate, depth or gain check did not pass)."""
EXIT_FAILSAFE = 3
"""Stopped by a failsafe: max depth, non-finite depth, or no vehicle heartbeat at the start."""

RateSource = Literal["auto", "vz", "estimator"]


@dataclass(frozen=True)
class BridgeOptions:
    """How a bridge run talks to the vehicle (the ``fuzzysmc mavlink`` flags, SI units).

    Attributes
    ----------
    connect
        pymavlink connection URL.
    rate
        ``MANUAL_CONTROL`` rate (Hz), also the control rate.
    duration
        Control time (s) before a normal stop; ``inf`` runs until a signal.
    max_depth
        Depth (m) beyond which the run sends neutral and stops.
    target
        Constant set point (m) replacing the scenario's reference, or ``None``.
    depth_source
        ``auto`` (``SCALED_PRESSURE2`` when it comes at the rate, else ``GLOBAL_POSITION_INT``)
        or one forced (:mod:`~fuzzysmc.mavlink.depth`).
    start_depth
        The vehicle's depth (m) at the start: the zero of the pressure, what ``relative_alt``
        must read.
    density
        Water density (kg/m³) of the pressure depth; ``None``: the vehicle file's.
    telemetry
        The rate (Hz) requested for the depth streams (``MAV_CMD_SET_MESSAGE_INTERVAL``).
    min_rate
        The depth stream's required rate (Hz); the measured one must reach 90 % of it.
    measure
        The measurement window (s) before control (rates, the pressure's zero).
    rate_source
        ``auto`` (``vz`` of ``GLOBAL_POSITION_INT`` when it is the depth source, else the
        estimator), ``vz`` or ``estimator``.
    arm, set_mode
        Arm the vehicle / set this mode (``MANUAL`` or ``STABILIZE``), confirmed by its heartbeat,
        retried until ``wait``; never otherwise.
    system
        The vehicle's system id; ``None``: the first submarine heartbeat's.
    source_system, source_component
        Our ids (ArduSub takes ``MANUAL_CONTROL`` only from its ``SYSID_MYGCS``, 255 by default).
    wait
        Time (s) each preflight step may take (heartbeat, mode, arming, first depth sample).
    speed
        Clock speed factor; only against ``fuzzysmc mavlink-sim --speed`` or a SITL's
        ``--speedup`` with the same value (ignored when :func:`run_bridge` is given a clock).
    clock
        ``wall`` (monotonic, at ``speed``) or ``autopilot`` (``time_boot_ms``,
        :class:`~fuzzysmc.mavlink.clock.AutopilotClock`: a SITL faster than real time).
    thrust_map, blend, rest
        ``linear`` (the vehicle file's limits and dead-band) or ``curve``: its measured curve at
        the ``SYS_STATUS`` battery voltage (:func:`~fuzzysmc.mavlink.mapping.allocate`; ``blend``
        N per thruster through the dead-band, ``rest`` the dead zone's side small requests take).
    max_speed
        The heave speed bound (m/s) of the plausibility check; ``None``: twice the vehicle
        file's terminal speed (:mod:`~fuzzysmc.mavlink.plausible`).
    depth_margin
        How far above the surface a depth may read (m), also the slack of the jump bound.
    log
        CSV log file, or ``None``.
    """

    connect: str
    rate: float = 20.0
    duration: float = math.inf
    max_depth: float = math.inf
    target: float | None = None
    depth_source: DepthSource = "auto"
    start_depth: float = 0.0
    density: float | None = None
    telemetry: float = 10.0
    min_rate: float = 10.0
    measure: float = 5.0
    rate_source: RateSource = "auto"
    arm: bool = False
    set_mode: str | None = None
    system: int | None = None
    source_system: int = 255
    source_component: int = 191
    wait: float = 30.0
    speed: float = 1.0
    clock: Literal["wall", "autopilot"] = "wall"
    thrust_map: Literal["linear", "curve"] = "linear"
    blend: float = CURVE_BLEND
    rest: int = 0
    max_speed: float | None = None
    depth_margin: float = DEPTH_MARGIN
    log: Path | None = None


@dataclass
class BridgeOutcome:
    """What a bridge run did: exit code, reason, events, counters and the log."""

    code: int = EXIT_DONE
    reason: str = "duration reached"
    events: list[tuple[float, str]] = field(default_factory=list)
    counters: dict[str, int] = field(
        default_factory=lambda: {
            "foreign": 0,
            "bad_data": 0,
            "heartbeats": 0,
            "depth_samples": 0,
            "before_heartbeat": 0,
            "implausible_above_surface": 0,
            "implausible_depth_jump": 0,
            "implausible_rate": 0,
        }
    )
    log: ControlLog = field(default_factory=ControlLog)
    vehicle_system: int | None = None
    max_lateness: float = 0.0  # s, worst delay of a control tick after its scheduled time
    rates: dict[str, float] = field(default_factory=dict)  # Hz, measured before control
    gain: float | None = None  # the throttle gain flown (pilot gain x JS_THR_GAIN)
    clock_start: float = math.nan  # s, the clock's reading at control's time zero


class _Bridge:
    def __init__(
        self,
        opts: BridgeOptions,
        stepper: ControllerStepper,
        estimator: RateEstimator | ImuEstimator,
        vehicle: Vehicle,
        reference: Reference,
        err: TextIO,
        clock: TimeSource,
        link: Any = None,
    ) -> None:
        self.o = opts
        self.stepper = stepper
        self.estimator = estimator
        self.vehicle = vehicle
        self.reference = reference
        self.err = err
        self.clock = clock
        self.dt = 1.0 / opts.rate
        self.out = BridgeOutcome()
        self.link = link
        self.conn: Any = None
        self.plausible = Plausibility.for_vehicle(vehicle, opts.max_speed, opts.depth_margin)
        self.rejecting = 0  # implausible samples since the last accepted one
        self.sys: int | None = opts.system
        self.comp: int | None = None
        self.last_hb = -math.inf
        self.state = VehicleState()
        rho = vehicle.water_density if opts.density is None else opts.density
        self.reader = DepthReader(rho, vehicle.gravity, opts.start_depth)
        self.raws: dict[str, list[tuple[float, float]]] = {}  # (s, raw) of the measurement window
        self.measuring = False
        self.gain = 1.0
        self.source: str | None = None  # chosen by the preflight
        self.depth = math.nan
        self.vz = math.nan
        self.depth_time = -math.inf
        self.fresh = False
        self.t0 = self.t_start = clock.now()  # s: control's time zero; the bridge's start
        self.next_hb = 0.0
        self.stop: tuple[int, str] | None = None

    # -- messages ------------------------------------------------------------------------------
    def event(self, text: str, t: float | None = None) -> None:
        t = self.clock.now() - self.t_start if t is None else t
        self.out.events.append((t, text))
        self.err.write(f"[{t:8.2f} s] {text}\n")
        self.err.flush()

    def refuse(self, why: str) -> None:
        """The preflight refuses the flight: exit :data:`EXIT_REFUSED` with ``why``."""
        self.stop = (EXIT_REFUSED, f"refused: {why}")

    def heartbeat_due(self) -> None:
        now = self.clock.now()
        if now >= self.next_hb:
            send_heartbeat(self.conn, MAV_TYPE_ONBOARD_CONTROLLER)
            self.next_hb = now + 1.0

    def handle(self, msg: Any) -> None:
        kind = msg.get_type()
        c = self.out.counters
        if kind == "BAD_DATA":
            c["bad_data"] += 1
            return
        src, comp = msg.get_srcSystem(), msg.get_srcComponent()
        if isinstance(self.clock, AutopilotClock) and src == self.sys:
            self.clock.observe(msg)
        if kind == "HEARTBEAT":
            if msg.type != MAV_TYPE_SUBMARINE:
                c["foreign"] += 1
                return
            if self.sys is None:
                self.sys = src
            if src != self.sys or (self.comp is not None and comp != self.comp):
                c["foreign"] += 1
                return
            self.comp = comp
            c["heartbeats"] += 1
            self.last_hb = self.clock.now()
            self.state.update(msg, self.last_hb)
            return
        if self.sys is None:  # not yet known: nothing else to judge it by
            c["before_heartbeat"] += 1
            return
        if src != self.sys or (self.comp is not None and comp != self.comp):
            c["foreign"] += 1
            return
        now = self.clock.now()
        self.state.update(msg, now)
        if isinstance(self.estimator, ImuEstimator):
            self.estimator.observe(msg)
        sample = DepthReader.raw(msg)
        if sample is None:
            return
        source, raw, rate = sample
        if self.measuring:
            self.raws.setdefault(source, []).append((now, raw))
        if source != self.source:
            return
        depth = self.reader.depth(source, raw)
        why = self.plausible.check(now, depth, rate, self.use_vz())
        if why is not None:
            c[f"implausible_{why}"] += 1
            if not self.rejecting:
                text = why.replace("_", " ")
                self.event(f"implausible sample rejected ({text}): depth {depth:.6g} m, "
                           f"rate {rate:.6g} m/s")  # fmt: skip
            self.rejecting += 1
            return
        if self.rejecting:
            self.event(f"plausible depth again after {self.rejecting} rejected")
            self.rejecting = 0
        c["depth_samples"] += 1
        self.depth, self.vz = depth, rate
        self.depth_time = now
        self.fresh = True

    def use_vz(self) -> bool:
        """Whether the heave rate flown is the sample's ``vz`` (else the estimator's)."""
        o = self.o
        return o.rate_source == "vz" or (
            o.rate_source == "auto" and self.source == "global_position_int"
        )

    def pump(self, until: float) -> Loop[None]:
        """Read and handle messages until the scaled time ``until`` (heartbeats go out meanwhile)."""
        while True:
            self.heartbeat_due()
            while True:
                try:
                    msg = self.conn.recv_msg()
                except Exception:  # noqa: BLE001  a malformed frame must never stop the loop
                    self.out.counters["bad_data"] += 1
                    break  # the rest is read on the next pass
                if msg is None:
                    break
                self.handle(msg)
            now = self.clock.now()
            if now >= until or self.signals.received is not None:
                return
            yield Wait(self.conn, min(until, self.next_hb))

    # -- commands ------------------------------------------------------------------------------
    def send_z(self, z: int) -> None:
        target = self.sys if self.sys is not None else 1
        self.conn.mav.manual_control_send(target, 0, 0, int(z), 0, 0)

    def send_neutral(self, times: int = NEUTRAL_REPEATS) -> Loop[None]:
        for i in range(times):
            self.send_z(Z_NEUTRAL)
            if i + 1 < times:
                yield Wait(None, self.clock.now() + self.dt / 4.0)

    # -- the run -------------------------------------------------------------------------------
    def run(self, signals: StopFlag) -> Loop[BridgeOutcome]:
        self.signals = signals
        self.conn = self.link
        if self.conn is None:
            self.conn = open_link(self.o.connect, self.o.source_system, self.o.source_component)
        try:
            yield from self._run()
        finally:
            if self.o.log is not None:
                write_text_atomic(self.o.log, self.out.log.to_csv())
            self.conn.close()
        self.out.vehicle_system = self.sys
        return self.out

    def _wait_for(self, what: str, ready: Callable[[], bool]) -> Loop[bool]:
        deadline = self.clock.now() + self.o.wait
        while not ready():
            if self.signals.received is not None:
                return False
            if self.clock.now() >= deadline:
                why = f"no {what} within {self.o.wait:g} s"
                if self.rejecting:
                    why += f" ({self.rejecting} implausible samples rejected)"
                self.stop = (EXIT_FAILSAFE, why)
                return False
            yield from self.pump(min(self.clock.now() + 0.1, deadline))
        return True

    def _run(self) -> Loop[None]:
        self.event(f"connecting {self.o.connect}: waiting for the vehicle's heartbeat", 0.0)
        if not (
            yield from self._wait_for(
                "vehicle heartbeat", lambda: self.sys is not None and self.last_hb > -1
            )
        ):
            yield from self._finish()
            return
        self.event(f"vehicle system {self.sys} (component {self.comp})")
        if not (yield from preflight(self)):
            yield from self._finish()
            return
        self.out.gain = self.gain
        self.fresh = False  # time zero from a sample that arrives now, not one of the preflight
        if not (
            yield from self._wait_for(
                "depth sample", lambda: self.fresh and math.isfinite(self.depth)
            )
        ):
            yield from self._finish()
            return
        # time zero half a period after the first sample: a sensor whose period is a multiple
        # of ours then delivers each later sample mid-period, not on a tick where the arrival
        # jitter would decide between two ticks (the estimators count periods between samples)
        self.t0 = self.out.clock_start = self.clock.now() + 0.5 * self.dt
        if self.o.target is not None:  # a live set point: a step from where the vehicle is
            self.reference = Reference("step", z_start=self.depth, z_final=self.o.target)
        self.event(f"control starts at depth {self.depth:.3f} m")
        yield from self._control()
        yield from self._finish()

    def _finish(self) -> Loop[None]:
        if self.signals.received is not None:
            name = "SIGINT" if self.signals.received == signal.SIGINT else "SIGTERM"
            self.stop = (128 + int(self.signals.received), f"{name} received")
        code, reason = self.stop if self.stop is not None else (EXIT_DONE, "duration reached")
        yield from self.send_neutral()
        self.event(f"stop: {reason}; neutral sent {NEUTRAL_REPEATS} times")
        self.out.code, self.out.reason = code, reason

    def _control(self) -> Loop[None]:
        o, dt = self.o, self.dt
        self.stepper.reset()
        self.estimator.reset()
        u_prev = 0.0
        failsafe = ""
        reference, t_ref = self.reference, 0.0  # what is flown, and since when (s)
        handed_back = False  # the vehicle left our hands (disarmed, another mode) since control
        k = 0
        while True:
            t = k * dt
            if t > o.duration + 1e-9:
                return
            yield from self.pump(self.t0 + t)
            if self.signals.received is not None:
                return
            now = self.clock.now()
            self.out.max_lateness = max(self.out.max_lateness, now - self.t0 - t)
            if now - self.t0 - t > DEPTH_TIMEOUT:  # starved: on to the present, not replayed
                late, skip = now - self.t0 - t, int((now - self.t0) / dt) - k
                for _ in range(skip):  # the filter predicts through the skipped periods
                    self.estimator.update(self.depth, False, u_prev)
                k, t = k + skip, (k + skip) * dt
                self.event(f"late by {late:.2f} s: {skip} periods skipped")
            ref = reference.sample(t - t_ref)
            z_d = float(ref.z_d[0])
            depth = self.depth
            if self.fresh and not math.isfinite(depth):
                self.stop = (EXIT_FAILSAFE, f"non-finite depth {depth!r}")
                self.event("failsafe: non-finite depth -> neutral and stop")
                return
            if math.isfinite(depth) and depth > o.max_depth:
                self.stop = (EXIT_FAILSAFE, f"max depth {o.max_depth:g} m exceeded ({depth:.3f} m)")
                self.event(f"failsafe: depth {depth:.3f} m beyond --max-depth -> neutral and stop")
                return
            status = "ok"
            if now - self.last_hb > HEARTBEAT_TIMEOUT:
                status = "no_heartbeat"
            elif not self.state.armed:
                status = "disarmed"
            elif not self.state.in_control:
                status = "mode"
            elif now - self.depth_time > DEPTH_TIMEOUT:
                status = "implausible_depth" if self.rejecting else "no_depth"
            if status != failsafe:
                if status in ("disarmed", "mode"):
                    what = (
                        "disarmed" if status == "disarmed" else f"in {mode_name(self.state.mode)}"
                    )
                    self.event(f"vehicle {what}: neutral, controller reset")
                    self.stepper.reset()
                    self.estimator.reset()
                    handed_back = True
                elif status != "ok":
                    self.event(f"failsafe: {status.replace('_', ' ')} -> neutral")
                elif handed_back:  # back in our hands (perhaps through a failsafe meanwhile)
                    handed_back = False
                    if self.reference.is_step and math.isfinite(depth):
                        reference, t_ref = self._rebase(depth), t
                    self.stepper.reset()
                    self.estimator.reset()
                    self.event(f"vehicle armed in {mode_name(self.state.mode)}: control resumes "
                               f"from {depth:.3f} m")  # fmt: skip
                elif failsafe:
                    self.event(f"{failsafe.replace('_', ' ')} cleared: control resumes")
                failsafe = status
            gain, _ = self.state.gain()
            if status == "ok" and gain is not None and gain != self.gain:
                self.event(f"throttle gain now {gain:g} (was {self.gain:g})")
                self.gain = gain
            if status != "ok":
                self.send_z(Z_NEUTRAL)
                self.out.log.add(t, depth, math.nan, z_d, math.nan, 0.0, Z_NEUTRAL, False, status)
                u_prev = 0.0
                k += 1
                continue
            use_vz = self.use_vz()
            r = (z_d, float(ref.zd_dot[0]), float(ref.zd_ddot[0]))
            d = decide(
                self.stepper, self.estimator, self.vehicle, t, r, depth, self.vz, self.fresh,
                u_prev, use_vz, self.gain, self.state.map_voltage(self.vehicle, o.thrust_map),
                o.blend, o.rest,
            )  # fmt: skip
            self.fresh = False
            if d.status != "ok" and failsafe != d.status:
                self.event("failsafe: controller non-finite status -> neutral")
            failsafe = d.status
            self.send_z(d.z)
            self.out.log.add(
                t, d.z_m, d.w_m, z_d, d.request, d.thrust, d.z, d.saturated, d.status, d.signals
            )
            u_prev = d.commanded
            k += 1

    def _rebase(self, depth: float) -> Reference:
        """The reference flown after control resumes at ``depth`` (m): the scenario's step (or
        ``--target``) again, from there, so the set point does not jump (a sine flies on)."""
        return replace(self.reference, z_start=depth, t_step=0.0)


def bridge_loop(
    opts: BridgeOptions,
    stepper: ControllerStepper,
    estimator: RateEstimator | ImuEstimator,
    vehicle: Vehicle,
    reference: Reference,
    err: TextIO,
    clock: TimeSource,
    stop: StopFlag,
    link: Any = None,
) -> Loop[BridgeOutcome]:
    """The bridge's loop as a generator of its waits, for a :class:`~.clock.LockStep` run.

    The arguments are those of :func:`run_bridge`; ``clock`` is the time source (the lock-step
    clock), ``stop`` the flag a test sets to stop it as a signal would, ``link`` an open
    connection (``None``: ``opts.connect`` is opened).
    """
    if not (math.isfinite(opts.rate) and opts.rate > 0.0):
        raise ValueError(f"--rate: must be finite and > 0 Hz, got {opts.rate!r}")
    for name, value in (("--telemetry", opts.telemetry), ("--measure", opts.measure)):
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name}: must be finite and > 0, got {value!r}")
    if not (math.isfinite(opts.blend) and opts.blend >= 0.0):
        raise ValueError(f"--curve-blend: must be finite and >= 0 N, got {opts.blend!r}")
    for flag, got, allowed in (("--rest", opts.rest, (-1, 0, 1)), ("--clock", opts.clock, ("wall",
            "autopilot")), ("--thrust-map", opts.thrust_map, ("linear", "curve"))):  # fmt: skip
        if got not in allowed:
            raise ValueError(f"{flag}: expected one of {allowed}, got {got!r}")
    if not (math.isfinite(opts.min_rate) and opts.min_rate >= 0.0):
        raise ValueError(f"--min-rate: must be finite and >= 0 Hz, got {opts.min_rate!r}")
    if opts.set_mode is not None and opts.set_mode.upper() not in SUPPORTED_MODES:
        raise ValueError(f"--set-mode: {opts.set_mode!r} is not a mode the bridge flies in "
                         f"(one of {', '.join(sorted(SUPPORTED_MODES))})")  # fmt: skip
    bridge = _Bridge(opts, stepper, estimator, vehicle, reference, err, clock, link)
    return bridge.run(stop)


def run_bridge(
    opts: BridgeOptions,
    stepper: ControllerStepper,
    estimator: RateEstimator | ImuEstimator,
    vehicle: Vehicle,
    reference: Reference,
    err: TextIO | None = None,
    *,
    clock: Clock | None = None,
) -> BridgeOutcome:
    """Fly ``reference`` with ``stepper`` over MAVLink until the duration, a failsafe or a signal.

    Parameters
    ----------
    opts
        Connection, rates, limits and flags.
    stepper
        The controller (:class:`~fuzzysmc.mavlink.stepper.ControllerStepper`).
    estimator
        The heave-rate estimator used when ``vz`` is not (see ``opts.rate_source``).
    vehicle
        The vehicle file whose vertical thrust limits and thrust map give ``z``.
    reference
        The set point, time zero half a control period after the first valid depth sample.
    err
        Where the events go as they happen (default ``sys.stderr``).
    clock
        The real-time clock (default: the wall clock at ``opts.speed``).

    Returns
    -------
    BridgeOutcome
        The exit code (:data:`EXIT_DONE`, :data:`EXIT_FAILSAFE`, 130, 143), the events with their
        times, the message counters and the log (also written to ``opts.log``).
    """
    clk = clock
    if clk is None:
        clk = AutopilotClock(opts.speed) if opts.clock == "autopilot" else WallClock(opts.speed)
    with SignalFlag() as sigs:
        loop = bridge_loop(
            opts, stepper, estimator, vehicle, reference, err or sys.stderr, clk, sigs
        )
        return drive(loop, clk)
