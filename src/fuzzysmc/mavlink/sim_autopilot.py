"""The ArduSub behaviour of ``mavlink-sim``: arming, modes, parameters, streams, the input hold.

What it models, each as measured on ArduSub SITL (``docs/mavlink.md``, "mavlink-sim"):

* **boot**: the EKF is ready :attr:`AutopilotOptions.ekf_delay` s after the start; before, arming
  is refused (``COMMAND_ACK`` failed and a ``STATUSTEXT``) and the altitudes read 0 (no origin);
* **arming**: ``MAV_CMD_COMPONENT_ARM_DISARM`` acknowledged, the heartbeat's armed flag; the
  thrusters push only while armed;
* **modes**: boots in MANUAL; ``MAV_CMD_DO_SET_MODE`` (or ``SET_MODE``) to MANUAL, STABILIZE
  (``z`` to the thrusters) or ALT_HOLD (it holds the depth it had when the mode was entered, a
  PD on depth and rate with the net weight compensated; a ``z`` off neutral is ignored);
* **the pilot gain**: ``z - 500`` scaled by the pilot gain (``JS_GAIN_DEFAULT`` at boot, default
  0.5) times ``JS_THR_GAIN`` (default 1); ``PilotGain`` sent as ``NAMED_VALUE_FLOAT``; both
  parameters answer ``PARAM_REQUEST_READ``;
* **streams**: default rates (``GLOBAL_POSITION_INT`` 3 Hz, ``VFR_HUD`` 10 Hz,
  ``SCALED_PRESSURE2`` 2 Hz, ``PilotGain`` 2 Hz), changed by ``MAV_CMD_SET_MESSAGE_INTERVAL``;
* **the input hold**: without ``MANUAL_CONTROL`` the last command is held :data:`COMMAND_HOLD` s,
  then the vehicle disarms (ArduSub's pilot-input failsafe).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from fuzzysmc.mavlink.ardusub import (
    ARMED_FLAG,
    MAV_CMD_ARM,
    MAV_CMD_SET_MESSAGE_INTERVAL,
    MAV_CMD_SET_MODE,
    MESSAGE_IDS,
    MODES,
    SUPPORTED_MODES,
    mode_name,
)

__all__ = [
    "ALT_HOLD_GAINS",
    "COMMAND_HOLD",
    "DEFAULT_PARAMS",
    "DEFAULT_STREAMS",
    "AutopilotOptions",
    "SimAutopilot",
]

COMMAND_HOLD = 3.0
"""s ArduSub holds the last ``MANUAL_CONTROL`` before it disarms."""
DEFAULT_PARAMS = {"JS_GAIN_DEFAULT": 0.5, "JS_THR_GAIN": 1.0}
"""ArduSub's defaults of the throttle-gain parameters."""
DEFAULT_STREAMS = {"GLOBAL_POSITION_INT": 3.0, "VFR_HUD": 10.0, "SCALED_PRESSURE2": 2.0,
                   "NAMED_VALUE_FLOAT": 2.0}  # fmt: skip
"""Hz: the rates ArduSub SITL sends the depth streams and ``PilotGain`` at by default."""
ALT_HOLD_GAINS = (60.0, 60.0)
"""ALT_HOLD's PD gains in the simulator: N/m on the depth error, N s/m on the heave rate."""
_ACCEPTED, _DENIED, _UNSUPPORTED, _FAILED = 0, 2, 3, 4


@dataclass(frozen=True)
class AutopilotOptions:
    """The simulated autopilot's settings (``fuzzysmc mavlink-sim`` flags).

    Attributes
    ----------
    ekf_delay
        s from the start until the EKF is ready (arming refused before; ArduSub SITL 17-19 s).
    params
        Parameter values (:data:`DEFAULT_PARAMS` and any others given).
    streams
        Default stream rates (Hz) by message name (:data:`DEFAULT_STREAMS`).
    armed
        Start armed (a test's shortcut; ArduSub boots disarmed).
    """

    ekf_delay: float = 18.0
    params: dict[str, float] = field(default_factory=lambda: dict(DEFAULT_PARAMS))
    streams: dict[str, float] = field(default_factory=lambda: dict(DEFAULT_STREAMS))
    armed: bool = False


class SimAutopilot:
    """The state of the simulated ArduSub (the module docstring)."""

    def __init__(self, o: AutopilotOptions) -> None:
        for name, value in o.params.items():
            if not math.isfinite(value):
                raise ValueError(f"--param {name}: must be finite, got {value!r}")
        for name, hz in o.streams.items():
            if not (hz >= 0.0 and math.isfinite(hz)):
                raise ValueError(f"stream {name}: rate must be finite and >= 0 Hz, got {hz!r}")
        if not (math.isfinite(o.ekf_delay) and o.ekf_delay >= 0.0):
            raise ValueError(f"--ekf-delay: must be finite and >= 0 s, got {o.ekf_delay!r}")
        self.o = o
        self.params = dict(o.params)
        self.pilot_gain = self.params.get("JS_GAIN_DEFAULT", 1.0)
        if not (0.0 < self.gain <= 1.0):
            raise ValueError(
                f"--param: JS_GAIN_DEFAULT x JS_THR_GAIN = {self.gain!r} is not in (0, 1]"
            )
        self.rates = dict(o.streams)
        self.armed = o.armed
        self.mode = MODES["MANUAL"]
        self.hold_depth = 0.0  # m, ALT_HOLD's target
        self.disarms = 0  # by the input hold
        self.messages: list[tuple[float, str]] = []  # (time s, text) of what it said

    def ekf_ready(self, t: float) -> bool:
        """Whether the EKF is ready (origin set, arming allowed) at ``t`` (s)."""
        return t >= self.o.ekf_delay

    @property
    def gain(self) -> float:
        """The throttle's gain: the pilot gain times ``JS_THR_GAIN``."""
        return float(self.pilot_gain * self.params.get("JS_THR_GAIN", 1.0))

    def base_mode(self) -> int:
        """``HEARTBEAT.base_mode``: custom mode enabled, and armed when it is."""
        return 1 | (ARMED_FLAG if self.armed else 0)

    def passes_z(self) -> bool:
        """Whether ``MANUAL_CONTROL.z`` reaches the thrusters (armed in MANUAL or STABILIZE)."""
        return self.armed and mode_name(self.mode) in SUPPORTED_MODES

    def alt_hold_thrust(self, z: float, w: float, net_weight: float) -> float | None:
        """ALT_HOLD's thrust (N, positive down) at depth ``z`` and rate ``w``, else ``None``."""
        if not self.armed or mode_name(self.mode) != "ALT_HOLD":
            return None
        kp, kd = ALT_HOLD_GAINS
        return -net_weight + kp * (self.hold_depth - z) - kd * w

    def hold_expired(self, t: float, last_cmd: float) -> bool:
        """Disarm when armed and no command for :data:`COMMAND_HOLD` s since ``last_cmd``."""
        if self.armed and math.isfinite(last_cmd) and t - last_cmd > COMMAND_HOLD:
            self.armed = False
            self.disarms += 1
            self.messages.append((t, "failsafe: pilot input lost, disarming"))
            return True
        return False

    def command(self, mav: Any, msg: Any, t: float, depth: float) -> None:
        """Answer a ``COMMAND_LONG``, ``SET_MODE`` or ``PARAM_REQUEST_READ`` received at ``t``."""
        kind = msg.get_type()
        if kind == "PARAM_REQUEST_READ":
            name = msg.param_id
            if name in self.params:
                names = sorted(self.params)
                mav.param_value_send(name.encode(), self.params[name], 9, len(names),
                                     names.index(name))  # fmt: skip
            return
        if kind == "SET_MODE":
            self.set_mode(int(msg.custom_mode), t, depth)
            return
        if kind != "COMMAND_LONG":
            return
        cmd, result = int(msg.command), _UNSUPPORTED
        if cmd == MAV_CMD_ARM:
            result = self.set_armed(msg.param1 > 0.5, t)
        elif cmd == MAV_CMD_SET_MODE:
            result = self.set_mode(int(msg.param2), t, depth)
        elif cmd == MAV_CMD_SET_MESSAGE_INTERVAL:
            result = self._interval(int(msg.param1), float(msg.param2))
        mav.command_ack_send(cmd, result)
        if result == _FAILED:
            mav.statustext_send(3, b"PreArm: EKF not ready")  # MAV_SEVERITY_ERROR

    def set_armed(self, arm: bool, t: float) -> int:
        """Arm or disarm at ``t`` (s); the ``MAV_RESULT`` (arming refused before the EKF)."""
        if arm and not self.ekf_ready(t):
            self.messages.append((t, "arming refused: EKF not ready"))
            return _FAILED
        if arm != self.armed:
            self.messages.append((t, "armed" if arm else "disarmed"))
        self.armed = arm
        return _ACCEPTED

    def set_mode(self, number: int, t: float, depth: float) -> int:
        """Enter the mode ``number`` at ``t`` (s) and ``depth`` (m, ALT_HOLD's target)."""
        if number not in MODES.values():
            return _DENIED
        if number != self.mode:
            self.messages.append((t, f"mode {mode_name(number)}"))
        self.mode = number
        self.hold_depth = depth
        return _ACCEPTED

    def _interval(self, msg_id: int, interval_us: float) -> int:
        names = {v: k for k, v in MESSAGE_IDS.items()}
        if msg_id not in names:
            return _DENIED
        name = names[msg_id]
        if interval_us == 0:
            self.rates[name] = DEFAULT_STREAMS.get(name, 0.0)
        elif interval_us < 0:
            self.rates[name] = 0.0
        else:
            self.rates[name] = 1e6 / interval_us
        return _ACCEPTED
