"""Small ArduSub logs written by the tests: the project's own simulation turned into messages.

The BlueROV2 Heavy flies the ``fuzzysmc excite`` manoeuvre, armed in MANUAL after 5 s disarmed at
rest, its four vertical motors driven by the manoeuvre's command (µs through the vectored_6dof
signs) through the vehicle's thrusters (its measured curve when it has one, at the battery's
voltage); the battery sags linearly; the thrust acts ``delay`` s after it is logged; the external
barometer samples the depth at 10 Hz, 37 ms after the motor outputs, with white pressure noise.
:func:`esc_rpm` gives the ESCs' rpm of those motor outputs from the T200 table's rpm column (read
here, bilinear in the voltage and the command), which the writers log when given.
"""

from __future__ import annotations

import math
import os
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import fuzzysmc.vehicles
from fuzzysmc.identify import excite
from fuzzysmc.identify.autopilot_log import default_servos
from fuzzysmc.plants.heave import HeaveParams, simulate_zoh
from fuzzysmc.vehicles import Vehicle
from fuzzysmc.vehicles.curve import curve_by_name
from fuzzysmc.vehicles.water import STANDARD_GRAVITY, WATER_DENSITIES

P_ATM = 101325.0  # Pa
T_PRE, T_POST, MANUAL, PILOT_GAIN = 5.0, 3.0, 19, 0.5


@dataclass
class Flight:
    t_servo: np.ndarray
    pwm: np.ndarray  # (n, 4) µs of outputs 5-8
    t_baro: np.ndarray
    pressure: np.ndarray  # Pa
    depth: np.ndarray  # m, true
    t_volt: np.ndarray
    volt: np.ndarray
    armed_until: float


def fly(v: Vehicle, delay: float, noise_m: float = 0.01, seed: int = 0) -> Flight:
    man = excite(v)
    servos, signs = default_servos(v.n_thrusters)
    n_pre, n_post = int(T_PRE / 0.1), int(T_POST / 0.1)
    cmd = np.concatenate([np.zeros(n_pre), man.command, np.zeros(n_post)])
    t_servo = np.arange(cmd.size) * 0.1
    pwm = np.rint(1500.0 + 400.0 * cmd[:, None] / np.asarray(signs)[None, :])
    t_volt = np.arange(0.0, t_servo[-1] + 1.0, 1.0)
    volt = 15.6 - 0.6 * t_volt / t_volt[-1]
    held_v = volt[np.clip(np.searchsorted(t_volt, t_servo, side="right") - 1, 0, None)]
    c_q = (pwm - 1500.0) / 400.0 * np.asarray(signs)[None, :]
    if v.curve != "linear":  # the vehicle's measured curve at the battery's voltage
        thrust = curve_by_name(v.curve).thrust_at(c_q, held_v[:, None]).sum(axis=1)
    else:
        thrust = v.thruster.thrust(c_q).sum(axis=1) * (held_v / v.thruster.voltage) ** 1.2
    t_fine = np.arange(0.0, t_servo[-1] + 0.1, 0.005)
    j = np.searchsorted(t_servo + delay, t_fine, side="right") - 1
    u_fine = np.where(j >= 0, thrust[np.clip(j, 0, None)], 0.0)
    p = HeaveParams(v.mass, v.d_l, v.d_q, v.net_weight, 0.0)
    z_fine = simulate_zoh(t_fine, u_fine, (float(man.z[0]), 0.0), p, 1)[0]
    t_baro = np.arange(0.037, t_servo[-1], 0.1)
    depth = np.interp(t_baro, t_fine, z_fine)
    rng = np.random.default_rng(seed)
    # the water the vehicle flies in (the density the reader assumes for it; sea where it has none)
    rho = v.water_density if math.isfinite(v.water_density) else WATER_DENSITIES["sea"]
    pressure = P_ATM + rho * STANDARD_GRAVITY * (depth + noise_m * rng.standard_normal(depth.size))
    return Flight(t_servo, pwm, t_baro, pressure, depth, t_volt, volt, T_PRE + man.t[-1] + 0.1)


def esc_rpm(f: Flight, v: Vehicle, scale: float = 1.0) -> np.ndarray:
    """(n, 4) rpm of motors 5-8 at ``f.t_servo``: the table's rpm at every thruster's signed
    command (``1500 + 400 c`` µs) and the held battery voltage, times ``scale``."""
    _, signs = default_servos(v.n_thrusters)
    table = Path(fuzzysmc.vehicles.__file__).with_name("data") / "t200.csv"
    rows = [ln for ln in table.read_text().splitlines() if not ln.startswith("#")]
    data = np.array([[float(x) for x in ln.split(",")[:3]] for ln in rows[1:]])
    volts = np.unique(data[:, 0])
    held_v = f.volt[np.clip(np.searchsorted(f.t_volt, f.t_servo, side="right") - 1, 0, None)]
    pwm_eq = 1500.0 + (f.pwm - 1500.0) * np.asarray(signs)[None, :]
    per_v = []
    for vv in volts:
        row = data[data[:, 0] == vv]
        per_v.append(np.interp(pwm_eq, row[:, 1], row[:, 2]))
    i = np.clip(np.searchsorted(volts, held_v, side="right") - 1, 0, volts.size - 2)
    a = ((held_v - volts[i]) / (volts[i + 1] - volts[i]))[:, None]
    grid = np.array(per_v)  # (n_v, n, 4)
    n = np.arange(held_v.size)
    rpm = grid[i, n] + a * (grid[i + 1, n] - grid[i, n])
    return scale * rpm


def write_tlog(path: Path, f: Flight, latency: float = 0.08, rpm: np.ndarray | None = None) -> Path:
    """A telemetry log: 8-byte big-endian µs arrival stamp, then the MAVLink 2 packet."""
    os.environ.setdefault("MAVLINK20", "1")
    from pymavlink import mavutil

    mavutil.set_dialect("ardupilotmega")
    mav = mavutil.mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
    gcs = mavutil.mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
    epoch = 1.8e9
    out: list[tuple[float, bytes]] = []

    def put(t: float, msg: object, link: object = mav) -> None:
        out.append((t, msg.pack(link)))  # type: ignore[attr-defined]
        link.seq = (link.seq + 1) % 256  # type: ignore[attr-defined]

    ml = mavutil.mavlink
    for t in f.t_volt:
        armed = T_PRE <= t < f.armed_until
        base = ml.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (
            ml.MAV_MODE_FLAG_SAFETY_ARMED if armed else 0
        )
        put(
            t,
            ml.MAVLink_heartbeat_message(
                ml.MAV_TYPE_SUBMARINE, ml.MAV_AUTOPILOT_ARDUPILOTMEGA, base, MANUAL, 4, 3
            ),
        )
        put(
            t + 0.01,
            ml.MAVLink_heartbeat_message(ml.MAV_TYPE_GCS, ml.MAV_AUTOPILOT_INVALID, 0, 0, 4, 3),
            gcs,
        )
        v = float(f.volt[int(round(t))])
        put(
            t,
            ml.MAVLink_sys_status_message(
                0, 0, 0, 500, int(round(v * 1000)), -1, -1, 0, 0, 0, 0, 0, 0
            ),
        )
    for t, pwm in zip(f.t_servo, f.pwm, strict=True):
        outs = [1500] * 16
        outs[4:8] = [int(x) for x in pwm]
        put(t, ml.MAVLink_servo_output_raw_message(int(round(t * 1e6)), 0, *outs))
        # the pilot input that commands the same: c = -gain (z - 500)/500 with gain PILOT_GAIN
        c = (pwm[0] - 1500.0) / 400.0
        z_in = int(round(500.0 - 500.0 * c / PILOT_GAIN))
        put(t, ml.MAVLink_manual_control_message(1, 0, 0, z_in, 0, 0), gcs)
    if rpm is not None:  # ESC telemetry of motors 5-8, 20 ms after the outputs (no time stamp)
        for t, r in zip(f.t_servo, rpm, strict=True):
            vals = [int(round(x)) for x in r]
            put(t + 0.02, ml.MAVLink_esc_telemetry_5_to_8_message(
                [30] * 4, [1500] * 4, [100] * 4, [0] * 4, vals, [1] * 4))  # fmt: skip
    for t, pa, z in zip(f.t_baro, f.pressure, f.depth, strict=True):
        ms = int(round(t * 1e3))
        put(t, ml.MAVLink_scaled_pressure2_message(ms, float(pa) / 100.0, 0.0, 1500))
        put(
            t,
            ml.MAVLink_global_position_int_message(
                ms, 0, 0, 0, int(round(-(z - f.depth[0]) * 1000)), 0, 0, 0, 0
            ),
        )
    out.sort(key=lambda r: r[0])
    with path.open("wb") as fh:
        for t, buf in out:
            fh.write(struct.pack(">Q", int((epoch + t + latency) * 1e6)) + buf)
    return path


_FORMATS = {
    "BARO": (129, "QBff", "TimeUS,I,Alt,Press"),
    "XKF1": (130, "QBf", "TimeUS,C,PD"),
    "RCOU": (131, "Q" + "H" * 14, "TimeUS," + ",".join(f"C{i}" for i in range(1, 15))),
    "BAT": (132, "QBf", "TimeUS,Inst,Volt"),
    "MODE": (133, "QMBB", "TimeUS,Mode,ModeNum,Rsn"),
    "ARM": (134, "QBIBB", "TimeUS,ArmState,ArmChecks,Forced,Method"),
    "ESC": (135, "QBff", "TimeUS,Instance,RPM,Volt"),
}
_STRUCT = {"Q": "Q", "B": "B", "f": "f", "H": "H", "M": "b", "I": "I"}


def write_bin(path: Path, f: Flight, rpm: np.ndarray | None = None) -> Path:
    """A DataFlash log: FMT rows for the messages written, then the messages in time order."""
    head = b"\xa3\x95"
    buf = bytearray()
    fmt_struct = "<BB4s16s64s"
    for name, (typ, fmt, cols) in _FORMATS.items():
        length = 3 + struct.calcsize("<" + "".join(_STRUCT[c] for c in fmt))
        buf += (
            head
            + bytes([128])
            + struct.pack(fmt_struct, typ, length, name.encode(), fmt.encode(), cols.encode())
        )
    rows: list[tuple[float, str, tuple[float | int, ...]]] = []
    us = lambda t: int(round(t * 1e6))  # noqa: E731
    rows.append((0.0, "MODE", (us(0.0), MANUAL, MANUAL, 0)))
    rows.append((0.0, "ARM", (us(0.0), 0, 0, 0, 0)))
    rows.append((T_PRE, "ARM", (us(T_PRE), 1, 0, 0, 0)))
    rows.append((f.armed_until, "ARM", (us(f.armed_until), 0, 0, 0, 0)))
    for t, v in zip(f.t_volt, f.volt, strict=True):
        rows.append((t, "BAT", (us(t), 0, float(v))))
    for t, pwm in zip(f.t_servo, f.pwm, strict=True):
        outs = [1500] * 14
        outs[4:8] = [int(x) for x in pwm]
        rows.append((t, "RCOU", (us(t), *outs)))
    if rpm is not None:  # one ESC row per motor (instances 4-7: motors 5-8), 20 ms later
        for t, r in zip(f.t_servo, rpm, strict=True):
            for j, x in enumerate(r):
                rows.append((t + 0.02, "ESC", (us(t + 0.02), 4 + j, float(x), 15.0)))
    for t, pa, z in zip(f.t_baro, f.pressure, f.depth, strict=True):
        rows.append((t, "BARO", (us(t), 0, 0.0, P_ATM + 2000.0)))  # the enclosure's barometer
        rows.append((t, "BARO", (us(t), 1, 0.0, float(pa))))
        rows.append((t, "XKF1", (us(t), 0, float(z))))
    rows.sort(key=lambda r: r[0])
    for _, name, vals in rows:
        typ, fmt, _ = _FORMATS[name]
        buf += head + bytes([typ]) + struct.pack("<" + "".join(_STRUCT[c] for c in fmt), *vals)
    path.write_bytes(bytes(buf))
    return path
