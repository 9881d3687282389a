"""The outer-loop mode: the project's depth trajectory as ArduSub ALT_HOLD's depth target.

For users who keep ArduSub's own depth controller: each period the reference's depth ``z_d(t)``
(the project's shaped trajectory, or a plain step) is sent as ``SET_POSITION_TARGET_GLOBAL_INT``
in frame ``MAV_FRAME_GLOBAL_RELATIVE_ALT_INT`` with only ``z`` used (the type mask ignores
position x, y, velocities, accelerations and yaw), and a neutral ``MANUAL_CONTROL`` (``z = 500``:
no climb request in ALT_HOLD; it also keeps ArduSub's pilot-input failsafe quiet).

**The frame.** ``GLOBAL_RELATIVE_ALT_INT`` is an altitude above home, not a depth: ArduSub SITL with
its default home (584 m above sea level) reports ``relative_alt`` of about +583.8 m at the surface,
and a target of ``-5`` m is then 589 m above the vehicle. The target sent is therefore
``a_s - z_d(t)`` with ``a_s`` the EKF's ``relative_alt`` (m, up) read at the surface when the flight
starts (``surface_up``): a depth below the surface in the frame ArduSub uses. The flight itself is
judged on pressure depth (:mod:`~fuzzysmc.mavlink.session`), which does not depend on the frame.
"""

from __future__ import annotations

import math
from pathlib import Path

from fuzzysmc.mavlink.manual import FlightLog, FlightOutcome, flight_row, stop_reason
from fuzzysmc.mavlink.mapping import Z_NEUTRAL
from fuzzysmc.mavlink.records import write_text_atomic
from fuzzysmc.mavlink.session import ArduSubSession
from fuzzysmc.reference import Reference

__all__ = ["FRAME_GLOBAL_RELATIVE_ALT_INT", "TYPE_MASK_Z_ONLY", "fly_outer", "send_depth_target"]

FRAME_GLOBAL_RELATIVE_ALT_INT = 6
"""``MAV_FRAME_GLOBAL_RELATIVE_ALT_INT``."""
TYPE_MASK_Z_ONLY = 1 | 2 | 8 | 16 | 32 | 64 | 128 | 256 | 1024 | 2048
"""``POSITION_TARGET_TYPEMASK``: every field ignored but the position's ``z`` (alt)."""


def send_depth_target(session: ArduSubSession, surface_up: float, depth: float) -> None:
    """Send the depth target ``depth`` (m below the surface whose ``relative_alt`` is
    ``surface_up``, m up) to ALT_HOLD."""
    ms = int(session.boot_time * 1000.0) if math.isfinite(session.boot_time) else 0
    session.conn.mav.set_position_target_global_int_send(
        ms, session.system, session.component, FRAME_GLOBAL_RELATIVE_ALT_INT, TYPE_MASK_Z_ONLY,
        0, 0, surface_up - depth, 0, 0, 0, 0, 0, 0, 0, 0,
    )  # fmt: skip


def fly_outer(
    session: ArduSubSession,
    reference: Reference,
    duration: float,
    rate: float = 10.0,
    surface_up: float | None = None,
    max_depth: float = math.inf,
    log: Path | None = None,
) -> FlightOutcome:
    """Send ``reference``'s depth as ALT_HOLD's target for ``duration`` s of autopilot time.

    The vehicle must be armed in ALT_HOLD (:meth:`ArduSubSession.set_mode`). ``surface_up``: the
    EKF's ``relative_alt`` (m) at the surface, default the session's current one (see the module
    docstring). The flight stops at ``duration``, on disarm, on a mode change, or beyond
    ``max_depth`` (then MANUAL is requested with neutral, handing the vehicle back in a mode
    where it does nothing by itself).
    """
    if not (math.isfinite(rate) and rate > 0.0):
        raise ValueError(f"rate: must be finite and > 0 Hz, got {rate!r}")
    session.pump()
    a_s = session.ekf_up if surface_up is None else surface_up
    if not math.isfinite(a_s):
        raise ValueError("surface_up: no GLOBAL_POSITION_INT received (relative_alt unknown)")
    dt = 1.0 / rate
    out = FlightOutcome("duration", FlightLog(), t_first_thrust=0.0)
    t0 = session.boot_time
    k = 0
    try:
        while k * dt <= duration + 1e-9:
            session.wait_boot(t0 + k * dt)
            t = k * dt
            why = stop_reason(session, "ALT_HOLD", max_depth)
            if why is not None:
                out.reason = why
                if why == "max_depth":
                    session.set_mode("MANUAL")
                break
            z_d = float(reference.sample(t).z_d[0])
            send_depth_target(session, a_s, z_d)
            session.manual_control(Z_NEUTRAL)
            out.log.rows.append(flight_row(session, t, z_d, math.nan, math.nan, Z_NEUTRAL))
            k += 1
    finally:
        session.manual_control(Z_NEUTRAL)
        if log is not None:
            write_text_atomic(log, out.log.to_csv())
    return out
