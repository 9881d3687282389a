"""ArduSub's side of the link: its numbers, and what the bridge knows of the vehicle's state.

The constants are MAVLink's and ArduSub's (``common`` and ``ardupilotmega`` message sets,
ArduSub's mode numbers); :class:`VehicleState` follows, from the vehicle's own messages, whether
it is armed and in which mode (``HEARTBEAT``), the answers to our commands (``COMMAND_ACK``), its
pilot gain (``NAMED_VALUE_FLOAT`` ``PilotGain``), the parameters it sent (``PARAM_VALUE``) and
when each message kind arrived (for the measured rates). Both the bridge and ``mavlink-sim`` use
these numbers, so the two cannot disagree on them.
"""

from __future__ import annotations

import math
from collections import defaultdict
from typing import Any

from fuzzysmc.vehicles import Vehicle

__all__ = [
    "ARMED_FLAG",
    "CUSTOM_MODE_ENABLED",
    "GAIN_PARAMS",
    "MAV_CMD_ARM",
    "MAV_CMD_SET_MESSAGE_INTERVAL",
    "MAV_CMD_SET_MODE",
    "MESSAGE_IDS",
    "MODES",
    "RESULTS",
    "SUPPORTED_MODES",
    "VehicleState",
    "mode_name",
]

MAV_CMD_ARM = 400
"""``MAV_CMD_COMPONENT_ARM_DISARM`` (param1 1 arms, 0 disarms)."""
MAV_CMD_SET_MODE = 176
"""``MAV_CMD_DO_SET_MODE`` (param1 ``CUSTOM_MODE_ENABLED``, param2 the mode number)."""
MAV_CMD_SET_MESSAGE_INTERVAL = 511
"""``MAV_CMD_SET_MESSAGE_INTERVAL`` (param1 the message id, param2 the interval in µs)."""
ARMED_FLAG = 128
"""``MAV_MODE_FLAG_SAFETY_ARMED`` of ``HEARTBEAT.base_mode``."""
CUSTOM_MODE_ENABLED = 1
"""``MAV_MODE_FLAG_CUSTOM_MODE_ENABLED``."""
RESULTS = {0: "accepted", 1: "temporarily rejected", 2: "denied", 3: "unsupported", 4: "failed",
           5: "in progress", 6: "cancelled"}  # fmt: skip
"""``MAV_RESULT`` names."""
MODES = {"STABILIZE": 0, "ACRO": 1, "ALT_HOLD": 2, "AUTO": 3, "GUIDED": 4, "CIRCLE": 7,
         "SURFACE": 9, "POSHOLD": 16, "MANUAL": 19, "MOTOR_DETECT": 20, "SURFTRAK": 21}  # fmt: skip
"""ArduSub's flight modes (``HEARTBEAT.custom_mode``)."""
SUPPORTED_MODES = frozenset({"MANUAL", "STABILIZE"})
"""The modes the bridge commands in: ``MANUAL_CONTROL.z`` goes to the vertical thrusters as
throttle (``docs/mavlink.md``, "Modes"); in any other mode the bridge sends neutral."""
MESSAGE_IDS = {"GLOBAL_POSITION_INT": 33, "VFR_HUD": 74, "SCALED_PRESSURE2": 137,
               "NAMED_VALUE_FLOAT": 251, "SYS_STATUS": 1, "ATTITUDE": 30, "SCALED_IMU": 26,
               "RAW_IMU": 27, "HIGHRES_IMU": 105, "SCALED_IMU2": 116}  # fmt: skip
"""MAVLink message ids of the streams the bridge asks for."""
GAIN_PARAMS = ("JS_GAIN_DEFAULT", "JS_THR_GAIN")
"""The parameters of the throttle's gain: the pilot gain at boot and the throttle's own factor."""


def mode_name(number: int | None) -> str:
    """ArduSub's name of a mode number (``MODE_<n>`` when unknown, ``unknown`` for ``None``)."""
    if number is None:
        return "unknown"
    for name, n in MODES.items():
        if n == number:
            return name
    return f"MODE_{number}"


class VehicleState:
    """What the vehicle's messages say of it (the bridge feeds it every message of the vehicle).

    Attributes
    ----------
    armed, mode
        From the last ``HEARTBEAT`` (``None`` before the first).
    acks
        ``COMMAND_ACK.result`` by command number, the last one received.
    pilot_gain
        The last ``NAMED_VALUE_FLOAT`` ``PilotGain`` (``None`` before).
    params
        ``PARAM_VALUE`` values by name.
    voltage
        The battery voltage (V) of the last ``SYS_STATUS`` that gave one (``None`` before).
    arrivals
        Arrival times (s) by message kind (only the kinds in :data:`MESSAGE_IDS`).
    """

    def __init__(self) -> None:
        self.armed: bool | None = None
        self.mode: int | None = None
        self.acks: dict[int, int] = {}
        self.pilot_gain: float | None = None
        self.params: dict[str, float] = {}
        self.voltage: float | None = None
        self.arrivals: defaultdict[str, list[float]] = defaultdict(list)

    def update(self, msg: Any, now: float) -> None:
        """Take one message of the vehicle, arrived at ``now`` (s)."""
        kind = msg.get_type()
        if kind == "HEARTBEAT":
            self.armed = bool(msg.base_mode & ARMED_FLAG)
            self.mode = int(msg.custom_mode)
        elif kind == "COMMAND_ACK":
            self.acks[int(msg.command)] = int(msg.result)
        elif kind == "NAMED_VALUE_FLOAT" and msg.name == "PilotGain":
            self.pilot_gain = float(msg.value)
        elif kind == "SYS_STATUS" and 0 < int(msg.voltage_battery) < 65535:
            self.voltage = int(msg.voltage_battery) / 1000.0  # mV; UINT16_MAX: not sent
        elif kind == "PARAM_VALUE":
            self.params[str(msg.param_id)] = float(msg.param_value)
        if kind in MESSAGE_IDS:
            self.arrivals[kind].append(now)

    def map_voltage(self, vehicle: Vehicle, thrust_map: str = "curve") -> float | None:
        """The battery voltage (V) of ``vehicle``'s thrust map: ``None`` for a linear map (or a
        vehicle without a measured curve), else the last ``SYS_STATUS`` voltage (the vehicle
        file's before one arrives)."""
        if thrust_map == "linear" or vehicle.curve == "linear":
            return None
        return self.voltage if self.voltage is not None else vehicle.battery_voltage

    @property
    def in_control(self) -> bool:
        """Armed, in a mode the bridge commands in (:data:`SUPPORTED_MODES`)."""
        return bool(self.armed) and mode_name(self.mode) in SUPPORTED_MODES

    def rate(self, kind: str, since: float, until: float) -> float:
        """Measured arrival rate (Hz) of ``kind`` over ``[since, until]`` (s)."""
        n = sum(1 for t in self.arrivals.get(kind, ()) if since <= t <= until)
        return n / (until - since) if until > since else math.nan

    def gain(self) -> tuple[float | None, str]:
        """The throttle's gain (pilot gain times ``JS_THR_GAIN``), or ``None`` and what is missing.

        The pilot gain is ``PilotGain`` when the vehicle sent it, else ``JS_GAIN_DEFAULT`` (the
        gain ArduSub boots with).
        """
        pilot = self.pilot_gain
        if pilot is None:
            pilot = self.params.get("JS_GAIN_DEFAULT")
        if pilot is None:
            return None, "no PilotGain (NAMED_VALUE_FLOAT) nor JS_GAIN_DEFAULT received"
        thr = self.params.get("JS_THR_GAIN")
        if thr is None:
            return None, "no JS_THR_GAIN received"
        g = pilot * thr
        if not (math.isfinite(g) and 0.0 < g <= 1.0):
            return None, f"pilot gain {pilot:g} x JS_THR_GAIN {thr:g} = {g:g} is not in (0, 1]"
        return g, ""
