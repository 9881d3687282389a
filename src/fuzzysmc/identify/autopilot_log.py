"""Reading ArduSub logs (DataFlash ``.bin``, telemetry ``.tlog``) into heave segments.

pymavlink reads both (the ``mavlink`` extra, imported when a log is read). From the messages:

======================  ==============================================  ===========================
quantity                telemetry ``.tlog``                             DataFlash ``.bin``
======================  ==============================================  ===========================
depth, pressure         ``SCALED_PRESSURE2.press_abs`` (hPa)            ``BARO.Press`` (Pa), ``I``
depth, EKF              ``GLOBAL_POSITION_INT.relative_alt`` (mm, up)   ``XKF1.PD`` / ``NKF1.PD`` (m)
thrust, motor outputs   ``SERVO_OUTPUT_RAW.servoN_raw`` (µs)            ``RCOU.CN`` (µs)
thrust, pilot input     ``MANUAL_CONTROL.z`` (0..1000, 500 neutral)      —
battery voltage         ``SYS_STATUS.voltage_battery`` (mV)             ``BAT.Volt`` (V)
ESC rpm (when logged)   ``ESC_TELEMETRY_1_TO_4/5_TO_8.rpm``             ``ESC.RPM``, ``Instance``
mode, arming            ``HEARTBEAT`` (``custom_mode``, armed flag)      ``MODE.ModeNum``, ``ARM``
======================  ==============================================  ===========================

Time is the autopilot's clock (s since boot: ``time_boot_ms``, ``time_usec``, ``TimeUS``); a tlog
message without one is placed by the median offset between the tlog's arrival stamps and the boot
times of the others, so the link latency does not enter the delay.

Pressure depth ``z = (p - p_0)/(ρ g)`` with ``p_0`` the median of the first five samples: the depth
is relative to where the log starts, which changes only the fitted initial depth. Motor output
``µs`` → normalised command ``c_i = s_i (µs - 1500)/400`` (``s_i = +1`` when a higher output pushes
the vehicle down), clamped to ``[-1, 1]``; total thrust ``Σ_i T(c_i) (V/V_map)^k`` with the vehicle's
thrust map ``T`` measured at ``V_map`` and the logged battery voltage ``V`` (the exponent ``k``, 1.2
by default, is an assumption, not a measurement); a vehicle with a measured thruster curve
(``thruster.curve = "t200"``) uses ``Σ_i T(c_i, V)`` of that curve instead, at the logged voltage or
else the battery's nominal (:mod:`fuzzysmc.vehicles.curve`). The pilot input gives
``c = -gain (z - 500)/500`` on every vertical thruster (ArduSub: ``z`` above 500 ascends; ``gain``
is the pilot gain, ``JS_GAIN``). The thrust, held between its messages, is averaged over every
depth sample interval (the segment's zero-order hold).
"""

from __future__ import annotations

import math
import os
import stat
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.identify.errors import IdentifyError
from fuzzysmc.identify.esc import esc_thrust, rpm_check
from fuzzysmc.identify.log import HeaveLog, Segment
from fuzzysmc.infile import describe_mode
from fuzzysmc.limits import AUTOPILOT_LOG_BYTES_MAX
from fuzzysmc.vehicles.curve import curve_by_name
from fuzzysmc.vehicles.rpm import t200_rpm
from fuzzysmc.vehicles.vehicle import Vehicle
from fuzzysmc.vehicles.water import (
    STANDARD_GRAVITY,
    WATER_DENSITIES,
    depth_from_pressure,
    water_text,
)

FloatArray = NDArray[np.float64]

__all__ = [
    "ARDUSUB_MODES",
    "AutopilotSeries",
    "default_servos",
    "read_autopilot_log",
    "read_autopilot_series",
]

#: ArduSub flight modes: name → custom_mode number.
ARDUSUB_MODES: dict[str, int] = {
    "STABILIZE": 0,
    "ACRO": 1,
    "ALT_HOLD": 2,
    "AUTO": 3,
    "GUIDED": 4,
    "CIRCLE": 7,
    "SURFACE": 9,
    "POSHOLD": 16,
    "MANUAL": 19,
    "MOTOR_DETECT": 20,
}
_GCS_TYPE, _INVALID_AUTOPILOT, _ARMED_FLAG = 6, 8, 128
#: The telemetry's ESC messages → the motor number (1-based) of their first entry.
_ESC_TELEMETRY = {"ESC_TELEMETRY_1_TO_4": 1, "ESC_TELEMETRY_5_TO_8": 5, "ESC_TELEMETRY_9_TO_12": 9}


def default_servos(n_thrusters: int) -> tuple[tuple[int, ...], tuple[float, ...]]:
    """Vertical motor outputs and their signs in ArduSub's vectored frames.

    ``vectored`` (BlueROV2, 2 vertical thrusters): outputs 5, 6, heave factors -1, -1;
    ``vectored_6dof`` (BlueROV2 Heavy, 4): outputs 5-8, heave factors -1, +1, +1, -1. ArduSub's
    heave factor multiplies an *ascend* command, so the sign of "output up pushes down" is minus
    the factor. Other counts have no default.
    """
    if n_thrusters == 2:
        return (5, 6), (1.0, 1.0)
    if n_thrusters == 4:
        return (5, 6, 7, 8), (1.0, -1.0, -1.0, 1.0)
    raise IdentifyError(
        [f"{n_thrusters} vertical thrusters: no default motor outputs; give the servos and signs"]
    )


@dataclass
class AutopilotSeries:
    """The time series read from an autopilot log (times in s since boot, SI values)."""

    source: str
    pressure: tuple[FloatArray, FloatArray] | None = None  # Pa
    ekf_depth: tuple[FloatArray, FloatArray] | None = None  # m, down
    servos: tuple[FloatArray, FloatArray] | None = None  # µs, (n, 16), NaN where absent
    manual_z: tuple[FloatArray, FloatArray] | None = None  # 0..1000
    voltage: tuple[FloatArray, FloatArray] | None = None  # V
    mode: tuple[FloatArray, FloatArray] | None = None  # custom mode number
    armed: tuple[FloatArray, FloatArray] | None = None  # 1.0 armed, 0.0 disarmed
    esc_rpm: dict[int, tuple[FloatArray, FloatArray]] = field(default_factory=dict)  # motor: rpm
    notes: list[str] = field(default_factory=list)


def _mavutil() -> Any:
    os.environ.setdefault("MAVLINK20", "1")
    from pymavlink import mavutil  # the mavlink extra; a missing one is reported by the CLI

    return mavutil


def _pairs(rows: list[tuple[float, float]]) -> tuple[FloatArray, FloatArray] | None:
    if not rows:
        return None
    a = np.array(sorted(rows, key=lambda r: r[0]), dtype=np.float64)
    return a[:, 0], a[:, 1]


def _read_bin(conn: Any, src: str, baro_instance: int) -> AutopilotSeries:
    out = AutopilotSeries(src)
    pres, ekf, volt, mode, armed = [], [], [], [], []
    servo_t, servo_v = [], []
    esc: dict[int, list[tuple[float, float]]] = {}
    types = ["BARO", "XKF1", "NKF1", "RCOU", "BAT", "MODE", "ARM", "EV", "ESC"]
    while (m := conn.recv_match(type=types)) is not None:
        d = m.to_dict()
        kind = m.get_type()
        t = float(d.get("TimeUS", 0)) * 1e-6
        if kind == "BARO" and int(d.get("I", 0)) == baro_instance:
            pres.append((t, float(d["Press"])))
        elif kind in ("XKF1", "NKF1") and int(d.get("C", 0)) == 0:
            ekf.append((t, float(d["PD"])))
        elif kind == "RCOU":
            servo_t.append(t)
            servo_v.append([float(d.get(f"C{i}", math.nan)) for i in range(1, 17)])
        elif kind == "BAT" and int(d.get("Inst", d.get("Instance", 0))) == 0:
            volt.append((t, float(d["Volt"])))
        elif kind == "MODE":
            mode.append((t, float(d["ModeNum"])))
        elif kind == "ARM":
            armed.append((t, 1.0 if int(d["ArmState"]) else 0.0))
        elif kind == "EV" and int(d.get("Id", 0)) in (10, 11):
            armed.append((t, 1.0 if int(d["Id"]) == 10 else 0.0))
        elif kind == "ESC" and "RPM" in d:  # Instance 0 is motor 1
            esc.setdefault(int(d.get("Instance", 0)) + 1, []).append((t, abs(float(d["RPM"]))))
    out.pressure, out.ekf_depth, out.voltage = _pairs(pres), _pairs(ekf), _pairs(volt)
    out.mode, out.armed = _pairs(mode), _pairs(armed)
    out.esc_rpm = {k: p for k, rows in sorted(esc.items()) if (p := _pairs(rows)) is not None}
    if servo_t:
        order = np.argsort(servo_t, kind="stable")
        out.servos = np.asarray(servo_t)[order], np.asarray(servo_v)[order]
    return out


def _read_tlog(conn: Any, src: str) -> AutopilotSeries:
    out = AutopilotSeries(src)
    rows: dict[str, list[tuple[float, float]]] = {k: [] for k in ("p", "e", "v", "m", "a", "z")}
    untimed: list[tuple[str, float, float]] = []  # (key, arrival stamp, value)
    offsets: list[float] = []
    servo_t, servo_v = [], []
    types = [
        "SCALED_PRESSURE2",
        "GLOBAL_POSITION_INT",
        "SERVO_OUTPUT_RAW",
        "MANUAL_CONTROL",
        "SYS_STATUS",
        "HEARTBEAT",
        *_ESC_TELEMETRY,
    ]
    while (m := conn.recv_match(type=types)) is not None:
        kind = m.get_type()
        stamp = float(getattr(m, "_timestamp", 0.0))
        if kind == "SCALED_PRESSURE2":
            t = m.time_boot_ms * 1e-3
            rows["p"].append((t, float(m.press_abs) * 100.0))
        elif kind == "GLOBAL_POSITION_INT":
            t = m.time_boot_ms * 1e-3
            rows["e"].append((t, -float(m.relative_alt) * 1e-3))
        elif kind == "SERVO_OUTPUT_RAW":
            if int(getattr(m, "port", 0)) != 0:
                continue
            t = m.time_usec * 1e-6
            servo_t.append(t)
            servo_v.append(
                [float(getattr(m, f"servo{i}_raw", 0) or math.nan) for i in range(1, 17)]
            )
        else:
            if kind == "MANUAL_CONTROL":
                untimed.append(("z", stamp, float(m.z)))
            elif kind in _ESC_TELEMETRY:  # four motors from _ESC_TELEMETRY[kind]
                for i, rpm in enumerate(m.rpm):
                    untimed.append((f"esc{_ESC_TELEMETRY[kind] + i}", stamp, float(rpm)))
            elif kind == "SYS_STATUS" and m.voltage_battery != 65535:
                untimed.append(("v", stamp, float(m.voltage_battery) * 1e-3))
            elif kind == "HEARTBEAT" and m.type != _GCS_TYPE and m.autopilot != _INVALID_AUTOPILOT:
                untimed.append(("m", stamp, float(m.custom_mode)))
                untimed.append(("a", stamp, 1.0 if m.base_mode & _ARMED_FLAG else 0.0))
            continue
        offsets.append(stamp - t)
    if untimed:
        if not offsets:
            raise IdentifyError(["no message with the autopilot's boot time"], src)
        off = float(np.median(offsets))
        for key, stamp, val in untimed:
            rows.setdefault(key, []).append((stamp - off, val))
    out.pressure, out.ekf_depth, out.voltage = (
        _pairs(rows["p"]),
        _pairs(rows["e"]),
        _pairs(rows["v"]),
    )
    out.mode, out.armed, out.manual_z = _pairs(rows["m"]), _pairs(rows["a"]), _pairs(rows["z"])
    esc = sorted((int(k[3:]), v) for k, v in rows.items() if k.startswith("esc"))
    out.esc_rpm = {k: p for k, v in esc if (p := _pairs(v)) is not None}
    if servo_t:
        order = np.argsort(servo_t, kind="stable")
        out.servos = np.asarray(servo_t)[order], np.asarray(servo_v)[order]
    return out


def read_autopilot_series(path: str | Path, baro_instance: int = 1) -> AutopilotSeries:
    """The depth, thrust, voltage, mode and arming series of a ``.bin`` or ``.tlog`` file.

    ``baro_instance``: the DataFlash ``BARO`` instance of the external (water) pressure sensor
    (ArduSub: 1, the second barometer, which the telemetry sends as ``SCALED_PRESSURE2``).
    """
    p = Path(path)
    try:
        st = p.stat()
    except OSError:
        raise IdentifyError([f"no such log file: {str(p)!r}"]) from None
    if not stat.S_ISREG(st.st_mode):
        raise IdentifyError([f"{str(p)!r} is {describe_mode(st.st_mode)}, not a log file"])
    if st.st_size > AUTOPILOT_LOG_BYTES_MAX:
        raise IdentifyError(
            [
                f"{p.name}: {st.st_size / 2**20:.0f} MB, more than the "
                f"{AUTOPILOT_LOG_BYTES_MAX // 2**20} MB an autopilot log may have (cut it to the dive)"
            ]
        )
    suffix = p.suffix.lower()
    if suffix not in (".bin", ".tlog"):
        raise IdentifyError([f"{p.name}: an autopilot log ends in .bin or .tlog"])
    mu = _mavutil()
    try:
        conn = mu.mavlink_connection(str(p), robust_parsing=True) if suffix == ".tlog" else None
        if conn is None:
            conn = mu.mavlink_connection(str(p))
    except Exception as exc:  # pymavlink raises anything on a damaged file
        raise IdentifyError([f"pymavlink cannot read it: {exc}"], p.name) from None
    try:
        return (
            _read_bin(conn, p.name, baro_instance) if suffix == ".bin" else _read_tlog(conn, p.name)
        )
    finally:
        close = getattr(conn, "close", None)
        if close is not None:
            close()


def _hold(t: FloatArray, v: FloatArray, at: FloatArray) -> FloatArray:
    """The value last logged at or before ``at`` (the first value before it)."""
    i = np.clip(np.searchsorted(t, at, side="right") - 1, 0, t.size - 1)
    out: FloatArray = v[i]
    return out


def _hold_average(ts: FloatArray, us: FloatArray, t: FloatArray) -> FloatArray:
    """Mean over ``[t_k, t_{k+1})`` of the signal holding ``us[j]`` from ``ts[j]``; the last sample
    gets the value held at its time."""
    cum = np.concatenate([[0.0], np.cumsum(us[:-1] * np.diff(ts))])

    def integral(x: FloatArray) -> FloatArray:
        j = np.clip(np.searchsorted(ts, x, side="right") - 1, 0, ts.size - 1)
        out: FloatArray = np.where(x < ts[0], us[0] * (x - ts[0]), cum[j] + us[j] * (x - ts[j]))
        return out

    big = integral(t)
    avg = np.diff(big) / np.diff(t)
    return np.concatenate([avg, _hold(ts, us, t[-1:])])


def _esc(
    s: AutopilotSeries,
    vehicle: Vehicle,
    motors: list[int] | None,
    outputs: tuple[FloatArray, FloatArray, FloatArray],
    use: bool,
    notes: list[str],
) -> tuple[FloatArray, FloatArray]:
    """The ESC rpm's check of the output thrust (a note), or with ``use`` its thrust instead
    (:mod:`fuzzysmc.identify.esc`); ``outputs``: the times, commands and thrust of the outputs."""
    tu, cmds, per = outputs
    why = ""
    if not s.esc_rpm:
        why = "no ESC rpm in the log"
    elif vehicle.curve != "t200":
        why = (
            f"ESC rpm logged, not used: {vehicle.name!r} has no T200 thrusters "
            '(thruster.curve = "t200"), the only rpm table shipped'
        )
    elif motors is None:
        why = "ESC rpm logged, not used: the thrust comes from the pilot input"
    rt = None
    if not why and motors is not None:
        rt = esc_thrust(s.esc_rpm, motors, tu, cmds, s.voltage, vehicle.battery_voltage, t200_rpm())
        if rt is None:
            why = (
                f"ESC rpm logged for motors {sorted(s.esc_rpm)}, not for all of {motors}: not used"
            )
    if rt is None:
        if use:
            raise IdentifyError([f"--thrust-source rpm: {why}"], s.source)
        if s.esc_rpm:
            notes.append(why)
        return tu, per
    check = rpm_check((tu, per), rt)
    if check is not None:
        notes.append(check.note(motors or [], "T200"))
    if use:
        notes.append("thrust from the ESC rpm (T200 table) instead of the motor outputs")
        return rt
    return tu, per


def _mode_number(mode: str) -> int:
    key = mode.strip().upper().replace(" ", "_")
    if key in ARDUSUB_MODES:
        return ARDUSUB_MODES[key]
    try:
        return int(key)
    except ValueError:
        known = ", ".join(ARDUSUB_MODES)
        raise IdentifyError([f"mode {mode!r}: not an ArduSub mode (known: {known})"]) from None


def read_autopilot_log(
    path: str | Path,
    vehicle: Vehicle,
    *,
    depth_source: str = "auto",
    thrust_source: str = "auto",
    servos: Sequence[int] | None = None,
    servo_signs: Sequence[float] | None = None,
    pilot_gain: float | None = None,
    water_density: float | None = None,
    gravity: float = STANDARD_GRAVITY,
    voltage_exponent: float = 1.2,
    t_from: float | None = None,
    t_to: float | None = None,
    modes: Sequence[str] = (),
    armed_only: bool = True,
    baro_instance: int = 1,
    min_samples: int = 20,
) -> HeaveLog:
    """Read an ArduSub ``.bin`` or ``.tlog`` log as heave segments (thrust in N).

    Parameters
    ----------
    path
        The log file.
    vehicle
        Its thrust map (at its ``thruster.voltage``) converts the motor outputs or the pilot input.
    depth_source
        ``"pressure"`` (the external barometer), ``"ekf"`` or ``"auto"`` (pressure when logged).
    thrust_source
        ``"servo"`` (motor outputs), ``"manual"`` (pilot input with ``pilot_gain``), ``"rpm"``
        (the ESCs' rpm through the T200's rpm table, the side from the motor outputs) or
        ``"auto"`` (motor outputs when logged). With the motor outputs, logged ESC rpm is
        compared with their thrust (a note; :mod:`fuzzysmc.identify.esc`).
    servos, servo_signs
        The vertical thrusters' outputs (1-based) and their signs (``+1``: a higher output pushes
        down); default :func:`default_servos` of the vehicle's thruster count.
    pilot_gain
        ArduSub's pilot gain (``JS_GAIN``, 0..1); needed for the pilot input.
    water_density, gravity
        ``ρ`` (kg/m³; default the vehicle's, else 1025 with a note) and ``g`` (m/s²) of the pressure
        depth.
    voltage_exponent
        ``k`` of the thrust's voltage scaling ``(V/V_map)^k`` (an assumption; not used for a
        vehicle with a measured thruster curve, whose data give the voltage dependence).
    t_from, t_to
        Keep samples with ``t_from <= t <= t_to`` (s since boot).
    modes
        Keep samples flown in one of these modes (names of :data:`ARDUSUB_MODES` or numbers);
        empty: every mode.
    armed_only
        Keep armed samples only (when the log records the arming state).
    baro_instance, min_samples
        DataFlash barometer instance; shorter segments are dropped.

    Raises
    ------
    IdentifyError
        A missing quantity, a bad option, or no segment left by the selection.
    """
    if depth_source not in ("auto", "pressure", "ekf"):
        raise IdentifyError([f"depth source {depth_source!r}: expected auto, pressure or ekf"])
    if thrust_source not in ("auto", "servo", "manual", "rpm"):
        raise IdentifyError(
            [f"thrust source {thrust_source!r}: expected auto, servo, manual or rpm"]
        )
    if vehicle.thruster.is_ideal:
        raise IdentifyError(
            [f"vehicle {vehicle.name!r} has an ideal thruster: no thrust map for motor outputs"]
        )
    s = read_autopilot_series(path, baro_instance)
    src, notes = s.source, list(s.notes)
    # depth
    if depth_source in ("auto", "pressure") and s.pressure is not None and s.pressure[0].size:
        rho = water_density if water_density is not None else vehicle.water_density
        if math.isnan(rho):
            rho = WATER_DENSITIES["sea"]
            notes.append(f"water density not given: {water_text(rho)} for the pressure depth")
        tz, pa = s.pressure
        p0 = float(np.median(pa[:5]))
        z = depth_from_pressure(pa, p0, rho, gravity)
        notes.append(
            f"depth from the pressure ({'SCALED_PRESSURE2' if src.lower().endswith('.tlog') else 'BARO'}),"
            f" rho = {rho:g} kg/m^3, relative to the first samples' {p0:.1f} Pa"
        )
    elif depth_source in ("auto", "ekf") and s.ekf_depth is not None:
        tz, z = s.ekf_depth
        notes.append("depth from the EKF (its filter adds to the fitted delay)")
    else:
        raise IdentifyError(
            [f"no {'depth' if depth_source == 'auto' else depth_source} in the log"], src
        )
    # thrust
    v_map = vehicle.thruster.voltage
    motors: list[int] | None = None  # the motor outputs the thrust comes from
    if thrust_source in ("auto", "servo", "rpm") and s.servos is not None:
        if servos is None:
            servos, default_signs = default_servos(vehicle.n_thrusters)
            servo_signs = default_signs if servo_signs is None else servo_signs
        signs = list(servo_signs) if servo_signs is not None else [1.0] * len(servos)
        if len(signs) != len(servos) or any(not 1 <= c <= 16 for c in servos):
            raise IdentifyError([f"servos {list(servos)}, signs {signs}: one sign per output 1-16"])
        if len(servos) != vehicle.n_thrusters:
            notes.append(
                f"warning: {len(servos)} motor outputs for {vehicle.n_thrusters} vertical thrusters"
            )
        tu, raw = s.servos
        pwm = raw[:, [c - 1 for c in servos]]
        if not np.all(np.isfinite(pwm)):
            raise IdentifyError([f"motor outputs {list(servos)} are not all logged"], src)
        cmd = np.clip((pwm - 1500.0) / 400.0 * np.asarray(signs), -1.0, 1.0)
        per = vehicle.thruster.thrust(cmd).sum(axis=1)
        cmds, motors = cmd, list(servos)
        notes.append(
            f"thrust from motor outputs {list(servos)} (signs {signs}) through the thrust map of "
            f"{vehicle.name!r}"
        )
    elif thrust_source in ("auto", "manual") and s.manual_z is not None:
        if pilot_gain is None or not (0.0 < pilot_gain <= 1.0):
            raise IdentifyError(
                [
                    f"the pilot input needs the pilot gain in (0, 1] (ArduSub's JS_GAIN), got {pilot_gain!r}"
                ],
                src,
            )
        tu, zin = s.manual_z
        cmd1 = np.clip(-pilot_gain * (zin - 500.0) / 500.0, -1.0, 1.0)
        per = vehicle.thrust(cmd1)
        cmds = np.repeat(cmd1[:, None], vehicle.n_thrusters, axis=1)
        notes.append(f"thrust from the pilot input (MANUAL_CONTROL z, gain {pilot_gain:g})")
    else:
        raise IdentifyError(
            [f"no {'thrust' if thrust_source == 'auto' else thrust_source} in the log"], src
        )
    if vehicle.curve != "linear":
        curve = curve_by_name(vehicle.curve)
        if s.voltage is not None:
            volts = _hold(s.voltage[0], s.voltage[1], tu)
            what = f"the logged battery voltage {float(volts.min()):.3g}-{float(volts.max()):.3g} V"
        else:
            volts = np.full(tu.shape, vehicle.battery_voltage)
            what = f"the battery's nominal {vehicle.battery_voltage:g} V (no voltage logged)"
        per = curve.thrust_at(cmds, volts[:, None]).sum(axis=1)
        notes.append(f"thrust through the measured {curve.name} curve at {what}")
    elif s.voltage is not None:
        volts = _hold(s.voltage[0], s.voltage[1], tu)
        per = per * (np.maximum(volts, 0.0) / v_map) ** voltage_exponent
        notes.append(
            f"thrust scaled to the logged battery voltage {float(volts.min()):.3g}-"
            f"{float(volts.max()):.3g} V from the map's {v_map:g} V (exponent {voltage_exponent:g})"
        )
    else:
        notes.append(f"no battery voltage logged: the thrust map's {v_map:g} V taken")
    tu, per = _esc(s, vehicle, motors, (tu, cmds, per), thrust_source == "rpm", notes)
    # selection
    keep = (tz >= tu[0]) & np.isfinite(z)
    if t_from is not None:
        keep &= tz >= t_from
    if t_to is not None:
        keep &= tz <= t_to
    if armed_only:
        if s.armed is not None:
            keep &= _hold(s.armed[0], s.armed[1], tz) > 0.5
        else:
            notes.append("no arming state logged: every sample kept")
    if modes:
        wanted = [_mode_number(m) for m in modes]
        if s.mode is None:
            raise IdentifyError(["no flight mode in the log: cannot select by mode"], src)
        keep &= np.isin(_hold(s.mode[0], s.mode[1], tz), wanted)
    # segments: runs of kept samples, split at gaps longer than 5 median steps
    idx = np.flatnonzero(keep)
    if idx.size < min_samples:
        raise IdentifyError([f"{idx.size} depth samples selected: fewer than {min_samples}"], src)
    dt = float(np.median(np.diff(tz[idx])))
    breaks = np.flatnonzero((np.diff(idx) > 1) | (np.diff(tz[idx]) > 5.0 * dt)) + 1
    segments = []
    for run in np.split(idx, breaks):
        label = f"{src} {tz[run[0]]:.1f}-{tz[run[-1]]:.1f} s"
        if run.size < min_samples:
            notes.append(f"segment {label}: {run.size} samples, too short: dropped")
            continue
        t = tz[run]
        u = _hold_average(tu, per, t)
        # the thrust as logged from the last message before the segment to its end
        a = max(int(np.searchsorted(tu, t[0], side="right")) - 1, 0)
        b = int(np.searchsorted(tu, t[-1], side="right"))
        sig = (tu[a:b].copy(), per[a:b].copy())
        segments.append(
            Segment(t=t.copy(), z=z[run].copy(), u=u, w=None, label=label, thrust_signal=sig)
        )
    if not segments:
        raise IdentifyError([f"no segment of at least {min_samples} samples"], src)
    return HeaveLog(tuple(segments), src, tuple(notes), thrust_is_command=True, autopilot=True)
