"""Depth that is depth: which message the bridge reads it from, and how.

ArduSub reports three depth-like values (``docs/mavlink.md``, "Depth"):

* ``SCALED_PRESSURE2.press_abs`` (hPa): the external (water) pressure sensor. Depth is
  ``start_depth + (p - p0) / (ρ g)``, ``p0`` the mean pressure measured before control starts
  (the vehicle at ``start_depth``, at the surface by default), ``ρ`` and ``g`` the vehicle file's
  water density and gravity. The zero makes it independent of the air pressure and of the
  autopilot's altitude datum; the preferred source.
* ``GLOBAL_POSITION_INT.relative_alt`` (mm, above the EKF origin): depth ``-relative_alt``, used
  only when, before control, it reads ``start_depth`` within the depth margin (it is an altitude:
  the origin may be anywhere, e.g. 584 m above sea level in ArduSub SITL).
* ``VFR_HUD.alt`` (m above sea level): only when forced, and then zeroed at the start as the
  pressure is (``start_depth - (alt - alt0)``).

:class:`DepthReader` turns a message into ``(source, depth m, rate m/s)``; the zero is set by
:meth:`DepthReader.zero` from the samples of the measurement window.
"""

from __future__ import annotations

import math
from typing import Any, Literal

from fuzzysmc.vehicles.water import STANDARD_GRAVITY, depth_from_pressure

__all__ = ["DEPTH_SOURCES", "DepthReader", "DepthSource", "STREAM_OF"]

DepthSource = Literal["auto", "scaled_pressure2", "global_position_int", "vfr_hud"]
DEPTH_SOURCES: tuple[str, ...] = ("auto", "scaled_pressure2", "global_position_int", "vfr_hud")
STREAM_OF = {
    "scaled_pressure2": "SCALED_PRESSURE2",
    "global_position_int": "GLOBAL_POSITION_INT",
    "vfr_hud": "VFR_HUD",
}
"""The message of each depth source."""
_ZEROED = ("scaled_pressure2", "vfr_hud")


class DepthReader:
    """Depth samples from the vehicle's messages (the module docstring).

    Parameters
    ----------
    density, gravity
        Water density (kg/m³; ``nan``: unknown, the pressure is then refused) and gravity
        (m/s²; standard gravity when not finite) of the pressure depth
        (:func:`fuzzysmc.vehicles.water.depth_from_pressure`).
    start_depth
        The vehicle's depth (m) when the bridge starts (the zero of the pressure).
    """

    def __init__(self, density: float, gravity: float, start_depth: float = 0.0) -> None:
        if not math.isfinite(start_depth):
            raise ValueError(f"--start-depth: must be finite, got {start_depth!r}")
        self.rho = float(density)  # nan: unknown (the pressure cannot be used)
        self.g = float(gravity) if math.isfinite(gravity) and gravity > 0.0 else STANDARD_GRAVITY
        self.rho_g = self.rho * self.g  # Pa/m
        self.start_depth = float(start_depth)
        self.zeros: dict[str, float] = {}  # source -> raw value at start_depth (Pa, or m of alt)

    @staticmethod
    def raw(msg: Any) -> tuple[str, float, float] | None:
        """``(source, raw value, rate)``: pressure (Pa), ``-relative_alt`` (m) with ``vz``
        (m/s, positive down), or ``VFR_HUD.alt`` (m); ``None`` for other messages."""
        kind = msg.get_type()
        if kind == "SCALED_PRESSURE2":
            return ("scaled_pressure2", float(msg.press_abs) * 100.0, math.nan)
        if kind == "GLOBAL_POSITION_INT":
            return ("global_position_int", -float(msg.relative_alt) / 1000.0, float(msg.vz) / 100.0)
        if kind == "VFR_HUD":
            return ("vfr_hud", float(msg.alt), math.nan)
        return None

    def zero(self, source: str, raws: list[float]) -> None:
        """Set the zero of a zeroed source from raw values measured at the start depth."""
        if source in _ZEROED:
            self.zeros[source] = float(sum(raws) / len(raws))

    def depth(self, source: str, raw: float) -> float:
        """The depth (m) of a raw value (``nan`` while a zeroed source has no zero yet)."""
        if source == "global_position_int":
            return raw
        z0 = self.zeros.get(source)
        if z0 is None:
            return math.nan
        if source == "scaled_pressure2":
            return self.start_depth + float(depth_from_pressure(raw, z0, self.rho, self.g))
        return self.start_depth - (raw - z0)  # vfr_hud: altitude, up positive
