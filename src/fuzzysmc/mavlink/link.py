"""The MAVLink side shared by the bridge and the simulator: pymavlink, message fields, signals.

``pymavlink`` is the optional dependency of the ``mavlink`` extra; :func:`mavutil` imports it on
first use (``fuzzysmc.extras`` names the extra when it is missing), after selecting MAVLink 2
(``MAVLINK20=1``, unless the environment says otherwise) and the ``ardupilotmega`` dialect, which
ArduSub speaks.

Which message the depth comes from, in which units, and how: :mod:`fuzzysmc.mavlink.depth`.
"""

from __future__ import annotations

import os
import signal
from types import FrameType
from typing import Any

__all__ = [
    "MAV_TYPE_ONBOARD_CONTROLLER",
    "MAV_TYPE_SUBMARINE",
    "SignalFlag",
    "StopFlag",
    "mavutil",
    "open_link",
    "send_heartbeat",
]

MAV_TYPE_SUBMARINE = 12
"""``MAV_TYPE_SUBMARINE`` of the MAVLink common set (ArduSub's heartbeat type)."""
MAV_TYPE_ONBOARD_CONTROLLER = 18
"""``MAV_TYPE_ONBOARD_CONTROLLER``: the companion computer's heartbeat type."""


def mavutil() -> Any:
    """The ``pymavlink.mavutil`` module (MAVLink 2, ``ardupilotmega`` dialect).

    Raises
    ------
    ModuleNotFoundError
        Without ``pymavlink`` (``pip install 'fuzzysmc[mavlink]'``).
    """
    os.environ.setdefault("MAVLINK20", "1")
    from pymavlink import mavutil as mu

    mu.set_dialect("ardupilotmega")
    return mu


def open_link(url: str, source_system: int, source_component: int) -> Any:
    """A pymavlink connection for ``url`` (``udpin:``, ``udpout:``, ``tcp:``, a serial device).

    Raises
    ------
    ValueError
        When pymavlink cannot open ``url`` (the message names it).
    """
    mu = mavutil()
    try:
        return mu.mavlink_connection(
            url,
            source_system=source_system,
            source_component=source_component,
            robust_parsing=True,
        )
    except (OSError, ValueError) as exc:
        raise ValueError(f"cannot open MAVLink connection {url!r}: {exc}") from exc


def send_heartbeat(
    conn: Any, mav_type: int, autopilot: int = 8, base_mode: int = 0, custom_mode: int = 0
) -> None:
    """One ``HEARTBEAT`` of type ``mav_type``, state active.

    The defaults (autopilot 8, ``MAV_AUTOPILOT_INVALID``; no mode) are a companion computer's.
    """
    conn.mav.heartbeat_send(mav_type, autopilot, base_mode, custom_mode, 4)  # 4: ACTIVE


class StopFlag:
    """What the loops check to stop: :attr:`received`, the number of the signal that asks them
    to (``None`` until then); the exit code is ``128 + signal``.

    A lock-step run (one process, the loops in threads, where no signal handler can be installed)
    gives the loops one of these and sets it at a simulated time.
    """

    def __init__(self) -> None:
        self.received: int | None = None


class SignalFlag(StopFlag):
    """A :class:`StopFlag` set by SIGINT and SIGTERM while the context is entered (main thread).

    The loops check the flag, send neutral and return; the exit code is ``128 + signal``.
    """

    def __init__(self) -> None:
        super().__init__()
        self._old: dict[int, Any] = {}

    def __enter__(self) -> SignalFlag:
        for sig in (signal.SIGINT, signal.SIGTERM):
            self._old[sig] = signal.signal(sig, self._handle)
        return self

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        self.received = signum

    def __exit__(self, *exc: object) -> None:
        for sig, old in self._old.items():
            signal.signal(sig, old)
