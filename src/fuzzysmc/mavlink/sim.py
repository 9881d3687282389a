"""A MAVLink vehicle simulator: a vehicle file's heave model behind ArduSub's interface.

It listens on a pymavlink URL (``udpin:`` learns its peer from the first packet, which is why the
controller sends its heartbeat from the start), integrates :class:`~.physics.HeavePhysics` in real
time (or ``speed`` times faster), and behaves as ArduSub SITL does (:mod:`.sim_autopilot`: boot
and EKF delay, arming, modes, the pilot gain and its parameters, the stream rates, the 3 s input
hold then disarm). It sends ``HEARTBEAT`` (``MAV_TYPE_SUBMARINE``, armed flag, mode) at 1 Hz and
each stream at its rate, with Gaussian depth noise: ``GLOBAL_POSITION_INT`` (``alt`` above sea
level, ``home_alt - z``; ``relative_alt`` above the ``origin_alt`` datum; ``vz`` lagged and noisy,
as an EKF's), ``VFR_HUD`` (``alt`` above sea level; both altitudes 0 before the EKF is ready),
``SCALED_PRESSURE2`` (absolute pressure ``101325 Pa + ρ g z``), ``PilotGain`` and, when
requested, an IMU (``SCALED_IMU2``, ``SCALED_IMU``, ``RAW_IMU``, ``HIGHRES_IMU``: the specific
force ``a - g`` on the down axis, ``a`` the heave acceleration over the last IMU period, plus a
constant bias and Gaussian noise) and a level ``ATTITUDE``. It takes
``MANUAL_CONTROL`` addressed to its system id (or to 0) and maps ``z`` to thrust with
:func:`~.mapping.z_to_thrust` through the gain (the vehicle file's thrust map), while armed in
MANUAL or STABILIZE.

Fault injection (``--fault KIND@START[+DURATION]``, times in s from the first ``MANUAL_CONTROL``
received, i.e. from when the controller starts commanding; duration ``inf`` by default):
``depth`` stops the depth messages, ``heartbeat`` the heartbeats, ``nan`` sends ``VFR_HUD.alt = nan``
instead of the depth messages, ``foreign`` adds, every telemetry period, garbage bytes, a submarine
heartbeat and a 100 m depth from system 42, a rover heartbeat from system 43 and a 100 m depth from
another component of the vehicle's own system; and physically impossible samples of the vehicle's
own: ``jump`` reports a depth of :data:`JUMP_DEPTH` (a million metres above the surface), ``deep``
the true depth plus :data:`DEEP_OFFSET` (a jump below the surface), ``vz`` a ``vz`` alternating
between ``+`` and ``-`` :data:`VZ_SPIKE` with the true depth; and the pilot's actions: ``disarm``
disarms the vehicle (re-armed at the end), ``althold`` switches it to ALT_HOLD (back to MANUAL at
the end).

The loop reads time only from a clock and yields its waits (:mod:`~fuzzysmc.mavlink.clock`):
:func:`run_sim` runs it on the wall clock at ``speed``, :func:`sim_loop` hands it to a
:class:`~fuzzysmc.mavlink.clock.LockStep` (the loopback tests), over a link given open
(:mod:`fuzzysmc.mavlink.pipe`) or opened from the URL: the loop is the same.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from fuzzysmc.mavlink.ardusub import MODES
from fuzzysmc.mavlink.clock import Loop, TimeSource, Wait, WallClock, drive
from fuzzysmc.mavlink.link import (
    MAV_TYPE_SUBMARINE,
    SignalFlag,
    StopFlag,
    open_link,
    send_heartbeat,
)
from fuzzysmc.mavlink.mapping import Z_NEUTRAL, z_to_thrust
from fuzzysmc.mavlink.physics import DEFAULT_STEP, HeavePhysics
from fuzzysmc.mavlink.records import write_text_atomic
from fuzzysmc.mavlink.sim_autopilot import COMMAND_HOLD, AutopilotOptions, SimAutopilot
from fuzzysmc.vehicles import Vehicle
from fuzzysmc.vehicles.water import STANDARD_GRAVITY, WATER_DENSITIES

FRESH = WATER_DENSITIES["fresh"]

__all__ = [
    "COMMAND_HOLD",
    "DEEP_OFFSET",
    "FAULT_KINDS",
    "JUMP_DEPTH",
    "VZ_SPIKE",
    "Fault",
    "SimOptions",
    "SimOutcome",
    "parse_fault",
    "run_sim",
    "sim_loop",
]

P_SURFACE = 101325.0
"""Pa: the absolute pressure ``SCALED_PRESSURE2`` reads at the surface."""
DEPTH_STREAMS = ("GLOBAL_POSITION_INT", "VFR_HUD", "SCALED_PRESSURE2")
CATCH_UP = 1.0
"""s: a stream this late restarts its schedule instead of catching up."""
FAULT_KINDS: tuple[str, ...] = (
    "depth", "heartbeat", "nan", "foreign", "jump", "deep", "vz", "disarm", "althold",
)  # fmt: skip
JUMP_DEPTH = -1.0e6
"""m: the depth the ``jump`` fault reports (above the surface)."""
DEEP_OFFSET = 50.0
"""m: what the ``deep`` fault adds to the reported depth."""
VZ_SPIKE = 327.0
"""m/s: the ``vz`` fault's alternating rate (near ``GLOBAL_POSITION_INT.vz``'s int16 limit)."""
ARDUPILOT = 3  # MAV_AUTOPILOT_ARDUPILOTMEGA, as ArduSub reports itself
MAV_TYPE_GROUND_ROVER = 10


@dataclass(frozen=True)
class Fault:
    """An injected fault: ``kind`` active for ``start <= t < start + duration`` (s).

    ``t`` counts from the first ``MANUAL_CONTROL`` the simulator receives.
    """

    kind: str
    start: float
    duration: float = math.inf

    def active(self, t: float) -> bool:
        """Whether the fault is in force at the simulator time ``t`` (s)."""
        return self.start <= t < self.start + self.duration


def parse_fault(text: str) -> Fault:
    """``KIND@START[+DURATION]`` as a :class:`Fault` (a precise ``ValueError`` otherwise).

    Examples
    --------
    >>> parse_fault("depth@3+1.5")
    Fault(kind='depth', start=3.0, duration=1.5)
    """
    kind, sep, when = text.partition("@")
    if not sep or kind not in FAULT_KINDS:
        raise ValueError(
            f"--fault {text!r}: expected KIND@START[+DURATION] with KIND one of {', '.join(FAULT_KINDS)}"
        )
    start_s, plus, dur_s = when.partition("+")
    try:
        start = float(start_s)
        duration = float(dur_s) if plus else math.inf
    except ValueError:
        raise ValueError(f"--fault {text!r}: START and DURATION must be numbers (s)") from None
    if not (math.isfinite(start) and start >= 0.0 and duration > 0.0):
        raise ValueError(f"--fault {text!r}: START must be >= 0 and DURATION > 0 s")
    return Fault(kind, start, duration)


_IMUS = ("SCALED_IMU2", "SCALED_IMU", "RAW_IMU", "HIGHRES_IMU")


@dataclass(frozen=True)
class SimOptions:
    """The ``fuzzysmc mavlink-sim`` flags (SI units).

    Attributes
    ----------
    listen
        pymavlink URL to listen on (``udpin:HOST:PORT``, ``tcpin:``...).
    speed
        Time runs this many times faster than the wall clock.
    noise
        Standard deviation of the depth noise (m), of every depth-carrying message.
    rate
        When given, the default rate (Hz) of the three depth streams (else the autopilot's).
    home_alt
        Altitude (m above sea level) of the surface (ArduSub SITL's default home: 584 m).
    origin_alt
        Altitude (m above sea level) ``relative_alt`` is measured from (0: as ArduSub SITL
        reports it, equal to ``alt``).
    vz_lag, vz_noise
        ``vz``: first-order lag (s) and noise standard deviation (m/s) on the true heave rate.
    imu_noise, imu_bias
        The IMU's vertical acceleration: noise standard deviation and constant bias (m/s²).
    autopilot
        The autopilot's settings (:class:`~.sim_autopilot.AutopilotOptions`).
    duration
        Simulated time (s) before the simulator stops by itself; ``inf``: until a signal.
    z0
        Initial depth (m).
    seed
        Seed of the noise.
    system, component
        The simulated vehicle's ids.
    faults
        Injected faults.
    voltage
        Battery voltage (V), sent in ``SYS_STATUS`` at 1 Hz; with a vehicle file whose thrusters
        have a measured curve the thrust is that curve's at this voltage. ``None``: no
        ``SYS_STATUS``, the vehicle file's linear map.
    h
        Integration step (s).
    log
        CSV log of every command received and telemetry sent, or ``None``.
    """

    listen: str
    speed: float = 1.0
    noise: float = 0.01
    rate: float | None = None
    home_alt: float = 584.0
    origin_alt: float = 0.0
    vz_lag: float = 0.3
    vz_noise: float = 0.02
    imu_noise: float = 0.02
    imu_bias: float = 0.05
    autopilot: AutopilotOptions = field(default_factory=AutopilotOptions)
    duration: float = math.inf
    z0: float = 0.0
    seed: int = 1
    system: int = 1
    component: int = 1
    faults: tuple[Fault, ...] = ()
    voltage: float | None = None
    h: float = DEFAULT_STEP
    log: Path | None = None


@dataclass
class SimOutcome:
    """What the simulator did: exit code, counts and its event log."""

    code: int = 0
    commands: int = 0
    timeouts: int = 0
    disarms: int = 0  # by the input hold
    rows: list[tuple[float, str, int, float, float, float]] = field(default_factory=list)
    messages: list[tuple[float, str]] = field(default_factory=list)  # the autopilot's

    def to_csv(self) -> str:
        """Rows ``time,event,z_command,thrust,depth,w`` (event ``cmd``, ``tel`` (a depth message),
        ``hb``, ``timeout`` (the input hold ended: disarmed) or ``thrust_z``, ``thrust_alt_hold``,
        ``thrust_off`` (what drives the thrusters changed: ``z``, ALT_HOLD, nothing))."""
        lines = ["time,event,z_command,thrust,depth,w"]
        for t, ev, z, u, d, w in self.rows:
            lines.append(f"{t:.4f},{ev},{z},{u:.6g},{d:.6g},{w:.6g}")
        return "\n".join(lines) + "\n"


class _Sim:
    def __init__(
        self,
        vehicle: Vehicle,
        o: SimOptions,
        err: TextIO,
        clock: TimeSource,
        link: Any = None,
    ) -> None:
        self.v, self.o, self.err = vehicle, o, err
        self.clock = clock
        self.link = link
        self.spikes = 0  # vz fault samples sent (their sign alternates)
        self.phys = HeavePhysics(vehicle, z0=o.z0, h=o.h)
        self.rng = np.random.default_rng(o.seed)
        self.z_cmd = Z_NEUTRAL
        self.u_cmd = 0.0  # N, z_to_thrust of z_cmd
        self.last_cmd = -math.inf
        self.holding = False
        self.first_cmd = math.inf  # s, when the first MANUAL_CONTROL arrived
        self.out = SimOutcome()
        self.conn: Any = None
        self.ap = SimAutopilot(o.autopilot)
        if o.rate is not None:
            for name in DEPTH_STREAMS:
                self.ap.rates[name] = o.rate
        if o.voltage is not None:
            self.ap.rates["SYS_STATUS"] = 1.0
        # Pa/m; a vehicle file without a water: fresh water, standard gravity
        rho = vehicle.water_density if math.isfinite(vehicle.water_density) else FRESH
        g = vehicle.gravity if math.isfinite(vehicle.gravity) else STANDARD_GRAVITY
        self.rho_g = rho * g
        self.g = g
        self.vz_state = 0.0  # m/s, the lagged rate
        self.imu_tw = (0.0, 0.0)  # (s, m/s): the physics time and heave rate of the last IMU
        self.vz_time = 0.0  # s, when it was last updated
        self.regime = "off"  # what drives the thrusters: z, alt_hold or off (disarmed)
        self.pilot_on: dict[str, bool] = {}  # the pilot's faults in force

    def fault(self, kind: str, t: float) -> bool:
        """Whether a fault of ``kind`` is in force at ``t`` (faults count from the first command)."""
        t_rel = t - self.first_cmd
        return any(f.kind == kind and f.active(t_rel) for f in self.o.faults)

    def thrust_now(self) -> float:
        """The thrust of the command in force at the physics time (neutral after the hold)."""
        t = self.phys.t
        if self.holding and t - self.last_cmd > COMMAND_HOLD:
            self.holding = False
            self.out.timeouts += 1
            self.ap.hold_expired(t, self.last_cmd)
            self.out.rows.append((t, "timeout", Z_NEUTRAL, 0.0, self.phys.z, self.phys.w))
        hold = self.ap.alt_hold_thrust(self.phys.z, self.phys.w, self.v.net_weight)
        if hold is not None:
            lo, hi = self.v.thrust_limits
            u = min(max(hold, lo), hi)
        else:
            u = self.u_cmd if self.holding and self.ap.passes_z() else 0.0
        regime = "alt_hold" if hold is not None else ("z" if self.ap.passes_z() else "off")
        if regime != self.regime:
            self.regime = regime
            self.out.rows.append((t, f"thrust_{regime}", self.z_cmd, u, self.phys.z, self.phys.w))
        return u

    def catch_up(self, now: float) -> None:
        h = self.phys.h
        while self.phys.t + h <= now + 1e-12:
            self.phys.step(self.thrust_now())

    def handle(self, msg: Any, now: float) -> None:
        kind = msg.get_type()
        if kind in ("COMMAND_LONG", "SET_MODE", "PARAM_REQUEST_READ"):
            if msg.target_system in (0, self.o.system):
                self.catch_up(now)
                self.ap.command(self.conn.mav, msg, now, self.phys.z)
            return
        if kind != "MANUAL_CONTROL" or msg.target not in (0, self.o.system):
            return
        self.catch_up(now)
        self.z_cmd = int(msg.z)
        self.u_cmd = z_to_thrust(self.v, self.z_cmd, self.ap.gain, self.o.voltage)
        self.last_cmd = self.phys.t
        self.first_cmd = min(self.first_cmd, now)
        self.holding = True
        self.out.commands += 1
        self.out.rows.append((now, "cmd", self.z_cmd, self.u_cmd, self.phys.z, self.phys.w))

    def send_as(self, system: int, component: int, send: Any) -> None:
        mav = self.conn.mav
        old = (mav.srcSystem, mav.srcComponent)
        mav.srcSystem, mav.srcComponent = system, component
        try:
            send(mav)
        finally:
            mav.srcSystem, mav.srcComponent = old

    def measured(self, now: float) -> tuple[float, float]:
        """The depth (m) and ``vz`` (m/s) a message sent at ``now`` carries: noise, the lag, the
        faults."""
        z, w = self.phys.z, self.phys.w
        zm = z + (self.o.noise * float(self.rng.standard_normal()) if self.o.noise > 0 else 0.0)
        lag = self.o.vz_lag
        if lag > 0.0:
            self.vz_state += (w - self.vz_state) * (1.0 - math.exp(-(now - self.vz_time) / lag))
        else:
            self.vz_state = w
        self.vz_time = now
        vz = self.vz_state
        if self.o.vz_noise > 0.0:
            vz += self.o.vz_noise * float(self.rng.standard_normal())
        if self.fault("jump", now):
            zm = JUMP_DEPTH
        elif self.fault("deep", now):
            zm += DEEP_OFFSET
        if self.fault("vz", now):
            vz = VZ_SPIKE if self.spikes % 2 == 0 else -VZ_SPIKE
            self.spikes += 1
        return zm, vz

    def telemetry(self, name: str, now: float) -> None:
        """Send one message of the stream ``name``."""
        w = self.phys.w
        boot_ms = int(now * 1000.0) & 0xFFFFFFFF
        mav = self.conn.mav
        if name == "NAMED_VALUE_FLOAT":
            mav.named_value_float_send(boot_ms, b"PilotGain", self.ap.pilot_gain)
            return
        if name == "SYS_STATUS":  # the battery (mV); nothing else of it is simulated
            v = self.o.voltage
            mv = 65535 if v is None else int(round(1000.0 * v))  # UINT16_MAX: not measured
            mav.sys_status_send(0, 0, 0, 0, mv, -1, -1, 0, 0, 0, 0, 0, 0)
            return
        if name == "ATTITUDE":  # level: the heave simulation has no roll or pitch
            mav.attitude_send(boot_ms, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
            return
        if name in _IMUS:
            self.imu(name, boot_ms)
            return
        if name == "VFR_HUD" and self.fault("foreign", now):
            self.foreign(boot_ms)
        if self.fault("nan", now):
            if name == "VFR_HUD":
                mav.vfr_hud_send(0.0, 0.0, 0, 0, math.nan, 0.0)
                self.out.rows.append((now, "tel", -1, math.nan, math.nan, w))
            return
        if self.fault("depth", now):
            return
        zm, vz = self.measured(now)
        ready = self.ap.ekf_ready(now)
        alt = self.o.home_alt - zm if ready else 0.0  # m above sea level (0: no origin yet)
        if name == "GLOBAL_POSITION_INT":
            alt_mm = int(round(alt * 1000.0))
            rel_mm = int(round((alt - self.o.origin_alt) * 1000.0)) if ready else 0
            vz_cms = int(round(vz * 100.0))
            mav.global_position_int_send(boot_ms, 0, 0, alt_mm, rel_mm, 0, 0, vz_cms, 65535)
        elif name == "VFR_HUD":
            mav.vfr_hud_send(0.0, 0.0, 0, 0, alt, -vz)
        else:  # SCALED_PRESSURE2, hPa
            mav.scaled_pressure2_send(boot_ms, (P_SURFACE + self.rho_g * zm) / 100.0, 0.0, 1500)
        self.out.rows.append((now, "tel", -1, math.nan, zm, w))

    def imu(self, name: str, boot_ms: int) -> None:
        """Send one IMU message: the specific force of the heave acceleration since the last."""
        t, w = self.phys.t, self.phys.w
        t0, w0 = self.imu_tw
        self.imu_tw = (t, w)
        a = (w - w0) / (t - t0) if t > t0 else 0.0
        if self.o.imu_noise > 0.0:
            a += self.o.imu_noise * float(self.rng.standard_normal())
        fz = a - self.g + self.o.imu_bias  # m/s², body down axis (level)
        mav, mg = self.conn.mav, 1000.0 / STANDARD_GRAVITY
        if name == "HIGHRES_IMU":
            mav.highres_imu_send(int(t * 1e6), 0.0, 0.0, fz, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                                 1013.25, 0.0, 0.0, 20.0, 7)  # fmt: skip
        elif name == "RAW_IMU":
            mav.raw_imu_send(int(t * 1e6), 0, 0, int(round(fz * mg)), 0, 0, 0, 0, 0, 0)
        else:
            send = mav.scaled_imu2_send if name == "SCALED_IMU2" else mav.scaled_imu_send
            send(boot_ms, 0, 0, int(round(fz * mg)), 0, 0, 0, 0, 0, 0)

    def foreign(self, boot_ms: int) -> None:
        """The ``foreign`` fault's garbage and other systems' messages (the module docstring)."""
        noise = self.rng.integers(0, 256, 36, dtype=np.uint8).tobytes()
        self.conn.write(noise[:24] + b"\xfd\x09\x00\x00\x00" + noise[24:])
        deep = -100000  # mm: 100 m down, far beyond any test's --max-depth

        def sub_hb(m: Any) -> None:
            m.heartbeat_send(MAV_TYPE_SUBMARINE, 3, 0, 0, 4)

        def deep_gpi(m: Any) -> None:
            m.global_position_int_send(boot_ms, 0, 0, deep, deep, 0, 0, 0, 65535)

        self.send_as(42, 1, sub_hb)
        self.send_as(42, 1, deep_gpi)
        self.send_as(43, 1, lambda m: m.heartbeat_send(MAV_TYPE_GROUND_ROVER, 3, 0, 0, 4))
        self.send_as(self.o.system, 99, deep_gpi)

    def pilot(self, now: float) -> None:
        """The pilot's faults: disarmed / ALT_HOLD while in force, re-armed / MANUAL after."""
        for kind in ("disarm", "althold"):
            on = self.fault(kind, now)
            if on == self.pilot_on.get(kind, False):
                continue
            self.catch_up(now)
            self.pilot_on[kind] = on
            if kind == "disarm":
                self.ap.set_armed(not on, now)
            else:
                self.ap.set_mode(MODES["ALT_HOLD" if on else "MANUAL"], now, self.phys.z)

    def drain(self) -> None:
        """Handle every message waiting on the link."""
        while True:
            try:
                msg = self.conn.recv_msg()
            except Exception:  # noqa: BLE001  garbage from a peer never stops the vehicle
                return  # the rest is read on the next pass
            if msg is None:
                return
            self.handle(msg, self.clock.now())

    def run(self, sig: StopFlag) -> Loop[SimOutcome]:
        o = self.o
        self.conn = (
            self.link if self.link is not None else open_link(o.listen, o.system, o.component)
        )
        self.err.write(f"mavlink-sim: {self.v.name} on {o.listen} (speed x{o.speed:g})\n")
        self.err.flush()
        next_at = {name: 0.0 for name in self.ap.rates}
        next_hb = 0.0
        try:
            while sig.received is None:
                now = self.clock.now()
                if now >= o.duration:
                    break
                self.drain()
                now = self.clock.now()
                self.pilot(now)
                self.catch_up(now)
                if now >= next_hb:
                    if not self.fault("heartbeat", now):
                        send_heartbeat(
                            self.conn, MAV_TYPE_SUBMARINE, ARDUPILOT, self.ap.base_mode(),
                            self.ap.mode,
                        )  # fmt: skip
                        self.out.rows.append((now, "hb", -1, math.nan, self.phys.z, self.phys.w))
                    next_hb = max(next_hb + 1.0, now)
                for name, hz in self.ap.rates.items():
                    if hz <= 0.0:
                        next_at[name] = math.inf
                        continue
                    period = 1.0 / hz
                    nxt = next_at.get(name, now)
                    if nxt > now + period:  # the rate went up: from now on
                        nxt = now
                    if now >= nxt:
                        self.telemetry(name, now)
                        # on schedule (a late loop catches up, so the rate holds under load),
                        # unless more than CATCH_UP s late
                        nxt = nxt + period if nxt + period > now - CATCH_UP else now + period
                    next_at[name] = nxt
                yield Wait(self.conn, min(min(next_at.values()), next_hb, o.duration))
        finally:
            self.drain()  # what arrived before the stop (the controller's last neutrals)
            self.out.disarms, self.out.messages = self.ap.disarms, self.ap.messages
            if o.log is not None:
                write_text_atomic(o.log, self.out.to_csv())
            self.conn.close()
        self.out.code = 0 if sig.received is None else 128 + int(sig.received)
        return self.out


def _check(opts: SimOptions) -> None:
    values = [("speed", opts.speed)] + ([("rate", opts.rate)] if opts.rate is not None else [])
    values += [("voltage", opts.voltage)] if opts.voltage is not None else []
    for name, value in values:
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"--{name}: must be finite and > 0, got {value!r}")
    for name, value in (
        ("imu-noise", opts.imu_noise),
        ("noise", opts.noise),
        ("vz-lag", opts.vz_lag),
        ("vz-noise", opts.vz_noise),
    ):
        if not (math.isfinite(value) and value >= 0.0):
            raise ValueError(f"--{name}: must be finite and >= 0, got {value!r}")
    for name, value in (("home-alt", opts.home_alt), ("origin-alt", opts.origin_alt),
                        ("imu-bias", opts.imu_bias)):  # fmt: skip
        if not math.isfinite(value):
            raise ValueError(f"--{name}: must be finite, got {value!r}")


def sim_loop(
    vehicle: Vehicle,
    opts: SimOptions,
    err: TextIO,
    clock: TimeSource,
    stop: StopFlag,
    link: Any = None,
) -> Loop[SimOutcome]:
    """The simulator's loop as a generator of its waits, for a :class:`~.clock.LockStep` run.

    As :func:`run_sim`, with ``clock`` the time source (time zero: its zero), ``stop`` the flag
    that stops it as a signal would, ``link`` an open connection (``None``: ``opts.listen``).
    ``opts.speed`` is not used.
    """
    _check(opts)
    return _Sim(vehicle, opts, err, clock, link).run(stop)


def run_sim(vehicle: Vehicle, opts: SimOptions, err: TextIO) -> SimOutcome:
    """Simulate ``vehicle`` behind a MAVLink endpoint until ``opts.duration`` or a signal.

    Returns
    -------
    SimOutcome
        Exit code (0 at the duration, 130 SIGINT, 143 SIGTERM), counts, and the event rows (also
        written to ``opts.log``).
    """
    _check(opts)
    conn = open_link(opts.listen, opts.system, opts.component)
    clock = WallClock(opts.speed)  # time zero: the link is open
    with SignalFlag() as sig:
        return drive(_Sim(vehicle, opts, err, clock, conn).run(sig), clock)
