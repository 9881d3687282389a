"""One MAVLink session with an ArduSub autopilot, on the autopilot's clock.

What the outer-loop mode (:mod:`~fuzzysmc.mavlink.outer`), the excitation flights
(:mod:`~fuzzysmc.mavlink.excite`) and the SITL lane (``scripts/sitl_lane.py``) share:

* **Time** is the autopilot's: ``time_boot_ms`` of the last message (s since boot). A loop that
  waits on it runs at the autopilot's speed, so a SITL run at ``--speedup N`` is flown as at 1.
* **Depth** is pressure depth from ``SCALED_PRESSURE2`` (the external barometer):
  ``z = (p - p_0)/(ρ g)`` with ``p_0`` the mean of the first 20 samples, taken at the surface when
  the session starts (``ρ`` the vehicle's fluid density). Altitudes (``VFR_HUD.alt``,
  ``GLOBAL_POSITION_INT.alt``) are never taken as depth; the EKF's ``relative_alt`` is kept as
  :attr:`ArduSubSession.ekf_up` (m, up) for the outer loop's target frame and for comparison.
* **Vehicle state**: the heartbeat's armed flag and custom mode; the pilot gain from
  ``NAMED_VALUE_FLOAT "PilotGain"``; the vertical motor outputs from ``SERVO_OUTPUT_RAW`` (µs).
* **Streams** are requested at the rates a flight needs (``MAV_CMD_SET_MESSAGE_INTERVAL``).
* Every message received is written to a telemetry log (``.tlog``) when one is open
  (:meth:`ArduSubSession.record`): what ``fuzzysmc identify`` reads.

Arming and modes are confirmed by the heartbeat, retried while the autopilot boots (its EKF is
ready 17-19 s after boot; arming before that is refused), and a refusal raises
:class:`SessionError` naming what did not take.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from fuzzysmc.mavlink.ardusub import (
    ARMED_FLAG,
    MAV_CMD_ARM,
    MAV_CMD_SET_MESSAGE_INTERVAL,
    MESSAGE_IDS,
    MODES,
)
from fuzzysmc.mavlink.link import MAV_TYPE_ONBOARD_CONTROLLER, MAV_TYPE_SUBMARINE, open_link
from fuzzysmc.vehicles import Vehicle
from fuzzysmc.vehicles.water import STANDARD_GRAVITY, WATER_DENSITIES, depth_from_pressure

__all__ = [
    "ARDUSUB_MODE_NUMBERS",
    "SessionError",
    "ArduSubSession",
    "StreamRates",
]

ARDUSUB_MODE_NUMBERS = {name: MODES[name] for name in ("STABILIZE", "ALT_HOLD", "MANUAL")}
"""ArduSub's custom mode numbers of the modes the project flies."""
_ARMED = ARMED_FLAG
_SET_MESSAGE_INTERVAL = MAV_CMD_SET_MESSAGE_INTERVAL
_ARM_DISARM = MAV_CMD_ARM
_STREAMS = {**MESSAGE_IDS, "SERVO_OUTPUT_RAW": 36, "SIM_STATE": 108}
_P0_SAMPLES = 20


class SessionError(RuntimeError):
    """The autopilot did not do what was asked (arming, a mode, a stream, a depth)."""


@dataclass(frozen=True)
class StreamRates:
    """Requested message rates (Hz, on the autopilot's clock)."""

    pressure: float = 20.0
    servos: float = 20.0
    position: float = 20.0


@dataclass
class ArduSubSession:
    """A connection to ArduSub and what it last reported (SI units; see the module docstring).

    Parameters
    ----------
    connect
        pymavlink URL (``tcp:127.0.0.1:5760`` for SITL).
    vehicle
        Its fluid density and gravity turn pressure into depth.
    density
        The water density (kg/m³) instead of the vehicle file's (ArduSub SITL's water is
        1024 kg/m³).
    source_system, source_component
        Our ids (ArduSub takes ``MANUAL_CONTROL`` from ``SYSID_MYGCS``, 255 by default).
    """

    connect: str
    vehicle: Vehicle
    source_system: int = 255
    source_component: int = 190
    density: float | None = None  # kg/m^3 of the pressure depth; None: the vehicle file's
    conn: Any = None
    system: int | None = None
    component: int = 1
    boot_time: float = math.nan  # s since the autopilot's boot (its clock)
    armed: bool = False
    mode: int | None = None
    pilot_gain: float = math.nan
    pressure: float = math.nan  # Pa, the last SCALED_PRESSURE2
    pressure_time: float = math.nan  # s, its boot time
    p0: float = math.nan  # Pa, the surface pressure (zero depth)
    ekf_up: float = math.nan  # m, GLOBAL_POSITION_INT.relative_alt (up)
    servos: tuple[int, ...] = ()  # µs, servo1..servo16 raw
    origin: bool = False  # the EKF origin is set (GPS_GLOBAL_ORIGIN received)
    sim_alt: float = math.nan  # m above sea level: a SITL's true altitude (SIM_STATE.alt)
    sim_vd: float = math.nan  # m/s, its true vertical speed (SIM_STATE.vd, positive down)
    sim_surface: float = math.nan  # m above sea level of the water's surface (SITL's home)
    texts: list[tuple[float, str]] = field(default_factory=list)
    _p0_samples: list[float] = field(default_factory=list)
    _tlog: Any = None
    _next_hb: float = 0.0

    # -- connection ---------------------------------------------------------------------------
    def open(self, wait: float = 30.0) -> None:
        """Connect and wait (wall clock, ``wait`` s) for the submarine's first heartbeat."""
        deadline = time.monotonic() + wait
        while self.conn is None:
            try:
                self.conn = open_link(self.connect, self.source_system, self.source_component)
            except ValueError as exc:
                if time.monotonic() > deadline:
                    raise SessionError(
                        f"cannot connect to {self.connect} within {wait:g} s"
                    ) from exc
                time.sleep(0.2)
        self.pump_until(lambda: self.system is not None, wait, "the vehicle's heartbeat")
        self.conn.target_system = self.system
        self.conn.target_component = self.component

    def close(self) -> None:
        """Close the telemetry log and the connection."""
        self.record(None)
        if self.conn is not None:
            self.conn.close()
            self.conn = None

    def record(self, path: Path | None) -> None:
        """Write every message received from now on to the ``.tlog`` ``path`` (``None``: stop)."""
        if self._tlog is not None:
            self._tlog.close()
            self._tlog = None
        if path is not None:
            self._tlog = open(path, "wb")  # noqa: SIM115  closed by the next record() or close()

    # -- messages -----------------------------------------------------------------------------
    def _heartbeat(self) -> None:
        # every 0.5 s of the autopilot's clock (a SITL at --speedup N runs N times faster than
        # the wall clock: a wall-clock heartbeat would trip its GCS failsafe); of the wall
        # clock until the autopilot's time is known
        now = self.boot_time if math.isfinite(self.boot_time) else time.monotonic()
        if not (self._next_hb - 1.0 <= now < self._next_hb):
            self.conn.mav.heartbeat_send(MAV_TYPE_ONBOARD_CONTROLLER, 8, 0, 0, 4)
            self._next_hb = now + 0.5

    def _handle(self, msg: Any) -> None:
        kind = msg.get_type()
        if kind == "BAD_DATA":
            return
        if kind == "HEARTBEAT":
            if msg.type != MAV_TYPE_SUBMARINE:
                return
            if self.system is None:
                self.system, self.component = msg.get_srcSystem(), msg.get_srcComponent()
        if self.system is None or msg.get_srcSystem() != self.system:
            return
        if self._tlog is not None:
            usec = int(time.time() * 1e6)
            self._tlog.write(usec.to_bytes(8, "big") + msg.get_msgbuf())
        boot = getattr(msg, "time_boot_ms", None)
        if boot is not None:
            self.boot_time = boot / 1000.0
        if kind == "HEARTBEAT":
            self.armed = bool(msg.base_mode & _ARMED)
            self.mode = int(msg.custom_mode)
        elif kind == "SCALED_PRESSURE2":
            self.pressure = float(msg.press_abs) * 100.0
            self.pressure_time = msg.time_boot_ms / 1000.0
            if len(self._p0_samples) < _P0_SAMPLES:
                self._p0_samples.append(self.pressure)
                self.p0 = sum(self._p0_samples) / len(self._p0_samples)
        elif kind == "GLOBAL_POSITION_INT":
            self.ekf_up = msg.relative_alt / 1000.0
        elif kind == "SERVO_OUTPUT_RAW":
            self.servos = tuple(int(getattr(msg, f"servo{i}_raw", 0)) for i in range(1, 17))
        elif kind == "NAMED_VALUE_FLOAT" and msg.name == "PilotGain":
            self.pilot_gain = float(msg.value)
        elif kind == "SIM_STATE":
            self.sim_alt, self.sim_vd = float(msg.alt), float(msg.vd)
        elif kind == "GPS_GLOBAL_ORIGIN":
            self.origin = True
        elif kind == "STATUSTEXT":
            self.texts.append((self.boot_time, str(msg.text)))

    def pump(self, timeout: float = 0.05) -> None:
        """Handle every waiting message (waiting at most ``timeout`` s of wall time for one)."""
        self._heartbeat()
        msg = self.conn.recv_match(blocking=True, timeout=timeout)
        while msg is not None:
            self._handle(msg)
            msg = self.conn.recv_match(blocking=False)

    def pump_until(self, ready: Callable[[], bool], wait: float, what: str) -> None:
        """Pump until ``ready()``, or raise :class:`SessionError` after ``wait`` s of wall time."""
        deadline = time.monotonic() + wait
        while not ready():
            if time.monotonic() > deadline:
                raise SessionError(f"no {what} within {wait:g} s (wall clock)")
            self.pump()

    def wait_origin(self, wait: float = 120.0) -> None:
        """Wait (wall clock) until the EKF has set its origin: ``relative_alt`` before it is not
        the altitude the EKF uses afterwards (with SITL's default home it jumps by 584 m)."""
        self.pump_until(lambda: self.origin, wait, "EKF origin (GPS_GLOBAL_ORIGIN)")
        self.wait_boot(self.boot_time + 2.0)

    def wait_boot(self, until: float, wall: float = 120.0) -> None:
        """Pump until the autopilot's clock reads ``until`` s since boot."""
        self.pump_until(lambda: self.boot_time >= until, wall, f"autopilot time {until:g} s")

    # -- depth --------------------------------------------------------------------------------
    def _to_depth(self, pressure: float) -> float:
        v = self.vehicle
        rho = v.water_density if math.isfinite(v.water_density) else WATER_DENSITIES["sea"]
        if self.density is not None:
            rho = self.density
        g = v.gravity if math.isfinite(v.gravity) else STANDARD_GRAVITY
        return float(depth_from_pressure(pressure, self.p0, rho, g))

    @property
    def depth(self) -> float:
        """Pressure depth (m, positive down) relative to the session's surface pressure."""
        return self._to_depth(self.pressure)

    @property
    def true_depth(self) -> float:
        """A SITL's true depth (m, positive down): ``sim_surface - SIM_STATE.alt`` (``nan``
        without either; a real vehicle sends no ``SIM_STATE``)."""
        return self.sim_surface - self.sim_alt

    @property
    def surface_noise(self) -> float:
        """Standard deviation (m) of the pressure depth over the samples that gave ``p_0``
        (the vehicle still at the surface): the depth sensor's noise."""
        z = [self._to_depth(p) for p in self._p0_samples]
        if len(z) < 2:
            return math.nan
        mean = sum(z) / len(z)
        return math.sqrt(sum((x - mean) ** 2 for x in z) / (len(z) - 1))

    def zero_depth(self, wall: float = 30.0) -> None:
        """Take the surface pressure anew: the mean of the next samples is depth 0."""
        self._p0_samples.clear()
        self.p0 = math.nan
        self.pump_until(lambda: len(self._p0_samples) >= _P0_SAMPLES, wall, "pressure samples")

    # -- commands -----------------------------------------------------------------------------
    def request_streams(self, rates: StreamRates) -> None:
        """Ask for the depth, motor output and EKF position streams at ``rates``."""
        for name, hz in (
            ("SCALED_PRESSURE2", rates.pressure),
            ("SERVO_OUTPUT_RAW", rates.servos),
            ("GLOBAL_POSITION_INT", rates.position),
        ):
            self.conn.mav.command_long_send(
                self.system, self.component, _SET_MESSAGE_INTERVAL, 0,
                _STREAMS[name], 1e6 / hz, 0, 0, 0, 0, 0,
            )  # fmt: skip

    def request_interval(self, name: str, hz: float) -> None:
        """Ask for one more stream (a name of ``_STREAMS``) at ``hz`` on this link."""
        self.conn.mav.command_long_send(
            self.system, self.component, _SET_MESSAGE_INTERVAL, 0,
            _STREAMS[name], 1e6 / hz, 0, 0, 0, 0, 0,
        )  # fmt: skip

    def manual_control(self, z: int) -> None:
        """``MANUAL_CONTROL`` with only ``z`` (0..1000, 500 neutral, above 500 ascends)."""
        self.conn.mav.manual_control_send(self.system, 0, 0, int(z), 0, 0)

    def set_mode(self, name: str, wait: float = 10.0) -> None:
        """Request mode ``name`` until the heartbeat reports it (``wait`` s of autopilot time)."""
        number = ARDUSUB_MODE_NUMBERS[name]
        self._retry(
            lambda: self.conn.mav.set_mode_send(self.system, 1, number),
            lambda: self.mode == number,
            wait,
            f"mode {name} (heartbeat custom_mode {self.mode})",
        )

    def arm(self, wait: float = 40.0) -> None:
        """Arm, retried while the autopilot boots, until the heartbeat's armed flag is set."""
        self._retry(
            lambda: self.conn.mav.command_long_send(
                self.system, self.component, _ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0
            ),
            lambda: self.armed,
            wait,
            "arming (the heartbeat's armed flag)",
        )

    def disarm(self, wait: float = 10.0) -> None:
        """Disarm (confirmed by the heartbeat)."""
        self._retry(
            lambda: self.conn.mav.command_long_send(
                self.system, self.component, _ARM_DISARM, 0, 0, 0, 0, 0, 0, 0, 0
            ),
            lambda: not self.armed,
            wait,
            "disarming",
        )

    def _retry(self, send: Callable[[], None], done: Callable[[], bool], wait: float,
               what: str) -> None:  # fmt: skip
        self.pump()
        start = self.boot_time
        nxt = -math.inf
        wall = time.monotonic() + 10.0 * wait + 30.0
        while not done():
            if self.boot_time - start > wait or time.monotonic() > wall:
                raise SessionError(f"{what} did not take within {wait:g} s")
            if self.boot_time >= nxt:
                send()
                self.manual_control(500)
                nxt = self.boot_time + 1.0
            self.pump()
