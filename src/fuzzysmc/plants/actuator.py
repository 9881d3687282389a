"""Thruster model: rate limit, saturation, dead-band, command-to-thrust map and first-order lag.

The chain is the contract of ``docs/architecture.md`` ("Actuator" and "Realism extensions"): the
controller's command is rate-limited and saturated (what the vehicle computer sends, ``u_s``); the
thruster then produces ``T(u_s)`` through its dead-band and its command-to-thrust map, and the thrust
follows ``T`` with the first-order lag.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.plants.checks import finite, require
from fuzzysmc.vehicles.curve import CURVES, ThrusterCurve, curve_by_name
from fuzzysmc.xp import namespace

FloatArray = NDArray[np.float64]

__all__ = [
    "CURVE_BLEND",
    "Actuator",
    "allocate_through_curve",
    "apply_deadband",
    "apply_thrust_map",
    "rate_limit_saturate",
]

#: Default ramp of the curve's inverse through the dead-band (N per thruster, docs/assumptions.md).
CURVE_BLEND = 0.5


@dataclass(frozen=True, slots=True)
class Actuator:
    """Thrust limits and thruster non-idealities of the vehicle.

    Parameters
    ----------
    thrust_max
        Saturation ``|u| <= thrust_max`` (N); ``inf`` for an ideal actuator (the paper's study).
    rate_max
        Slew-rate limit (N/s); ``inf`` for none.
    tau
        First-order lag time constant (s); ``0`` for none.
    deadband
        Dead-zone half-width ``δ`` (N): ``T = sign(u) max(|u| - δ, 0)``, i.e. commands below ``δ``
        produce no thrust and larger ones lose ``δ`` (the classical dead-zone; Tao and Kokotović,
        *Adaptive Control of Systems with Actuator and Sensor Nonlinearities*, 1996). ``0`` for none.
    thrust_map
        Optional piecewise-linear map from the commanded thrust (N) to the produced thrust (N) as
        breakpoints ``((u_1, T_1), (u_2, T_2), ...)`` with strictly increasing ``u`` and
        non-decreasing ``T``; linear in between, constant beyond the ends (``numpy.interp``). Models a
        thruster whose real curve differs from the one the allocation assumes, e.g. weaker reverse
        thrust. ``None`` for the identity.
    curve
        ``"none"``, or a measured thruster curve (``"t200"``, :mod:`fuzzysmc.vehicles.curve`): the
        total thrust ``u`` is allocated to ``thrusters`` identical thrusters through the curve's
        inverse at ``allocation_voltage`` and they produce the curve's thrust at the supply voltage
        of the moment (after the dead-band and map, which it excludes).
    thrusters
        Number of thrusters sharing the thrust (>= 1; with a curve).
    supply_voltage
        Supply voltage at ``t = 0`` (V, within the curve's measured range).
    supply_voltage_end
        Supply voltage at the end of the run (V), linear in between (a battery's sag over a dive);
        ``nan``: constant.
    allocation_voltage
        The voltage the allocation's inverse assumes (V); ``nan``: the supply voltage of the moment
        (an allocation that reads the battery voltage).
    curve_blend
        ``f_s`` (N per thruster, >= 0): the inverse ramps linearly through the dead-band below it.

    Examples
    --------
    >>> import numpy as np
    >>> act = Actuator(deadband=2.0, thrust_map=((-50.0, -40.0), (0.0, 0.0), (50.0, 50.0)))
    >>> act.thrust(np.array([-12.0, 1.0, 12.0])).tolist()
    [-8.0, 0.0, 10.0]
    """

    thrust_max: float = math.inf
    rate_max: float = math.inf
    tau: float = 0.0
    deadband: float = 0.0  # N
    thrust_map: tuple[tuple[float, float], ...] | None = None
    curve: str = "none"
    thrusters: int = 1
    supply_voltage: float = math.nan  # V
    supply_voltage_end: float = math.nan  # V
    allocation_voltage: float = math.nan  # V
    curve_blend: float = CURVE_BLEND  # N per thruster

    def __post_init__(self) -> None:
        own = "Actuator"
        for name in ("thrust_max", "rate_max"):
            value = getattr(self, name)
            require(own, name, value, value >= 0.0, ">= 0 (inf for none)")
        require(own, "tau", self.tau, finite(self.tau) and self.tau >= 0.0, "finite and >= 0")
        db = self.deadband
        require(own, "deadband", db, finite(db) and db >= 0.0, "finite and >= 0")
        if self.thrust_map is not None:
            prev = -math.inf
            for i, (x, y) in enumerate(self.thrust_map):
                ok = finite(x) and finite(y) and x > prev
                require(own, f"thrust_map[{i}]", (x, y), ok, "finite, x increasing")
                prev = x
        self._check_curve()

    def _check_curve(self) -> None:
        own = "Actuator"
        names = ("none", *CURVES)
        require(own, "curve", self.curve, self.curve in names, f"one of {', '.join(names)}")
        n = self.thrusters
        ok = isinstance(n, int) and not isinstance(n, bool) and n >= 1
        require(own, "thrusters", n, ok, "an integer >= 1")
        b = self.curve_blend
        require(own, "curve_blend", b, finite(b) and b >= 0.0, "finite and >= 0 (N)")
        if self.curve == "none":
            return
        lo, hi = curve_by_name(self.curve).voltage_range
        within = f"within the curve's measured {lo:g}-{hi:g} V"
        v0 = self.supply_voltage
        require(own, "supply_voltage", v0, finite(v0) and lo <= v0 <= hi, within)
        for name in ("supply_voltage_end", "allocation_voltage"):
            v = getattr(self, name)
            ok = math.isnan(v) or (finite(v) and lo <= v <= hi)
            require(own, name, v, ok, within + " (nan: see the docs)")
        off = self.deadband == 0.0 and self.thrust_map is None
        require(own, "curve", self.curve, off, "no deadband and no thrust_map (it has its own)")

    @property
    def thruster_curve(self) -> ThrusterCurve | None:
        """The measured curve, or ``None``."""
        return None if self.curve == "none" else curve_by_name(self.curve)

    def voltage_end(self) -> float:
        """Supply voltage at the end of the run (V): ``supply_voltage_end``, or the start's."""
        v1 = self.supply_voltage_end
        return self.supply_voltage if math.isnan(v1) else v1

    @property
    def is_ideal(self) -> bool:
        """True when the actuator passes the command through unchanged."""
        return (
            math.isinf(self.thrust_max)
            and math.isinf(self.rate_max)
            and self.tau == 0.0
            and not self.has_thruster_curve
        )

    @property
    def has_thruster_curve(self) -> bool:
        """True when a dead-band, a command-to-thrust map or a measured curve is configured."""
        return self.deadband != 0.0 or self.thrust_map is not None or self.curve != "none"

    def thrust(self, u_s: FloatArray) -> FloatArray:
        """Produced thrust (N, before the lag) for saturated commands ``u_s`` (N): dead-band, then map."""
        out = apply_deadband(u_s, np.full(np.shape(u_s), self.deadband))
        if self.thrust_map is not None:
            out = apply_thrust_map(out, self.thrust_map)
        curve = self.thruster_curve
        if curve is not None:  # at the starting voltage
            v = self.supply_voltage
            va = v if math.isnan(self.allocation_voltage) else self.allocation_voltage
            out = allocate_through_curve(
                curve, np.asarray(out, dtype=np.float64), self.thrusters, v, va, self.curve_blend
            )
        return out


def allocate_through_curve(
    curve: ThrusterCurve,
    u: FloatArray,
    count: float | FloatArray,
    voltage: FloatArray | float,
    allocation_voltage: FloatArray | float,
    blend: float | FloatArray,
) -> FloatArray:
    """Total thrust (N) that ``count`` thrusters produce when ``u`` (N) is allocated to them.

    ``c = curve.command(u / count, allocation_voltage, blend)``, then
    ``count * curve.thrust_at(c, voltage)``: the identity (``voltage == allocation_voltage``)
    within the thrust limits except inside the blend, where it gives less (``docs/vehicles.md``).
    The C runtime's batch does the same with ``fsmc_curve_command`` and ``fsmc_curve_thrust``.
    """
    c = curve.command(u / count, allocation_voltage, blend)
    out: FloatArray = count * curve.thrust_at(c, voltage)
    return out


def rate_limit_saturate(
    u_c: FloatArray, u_prev: FloatArray, du_max: FloatArray, u_max: FloatArray
) -> FloatArray:
    """Steps 1-2 of "Actuator" (``docs/architecture.md``): the command the vehicle computer sends (N).

    ``u_r = min(max(u_c, u_prev - du_max), u_prev + du_max)`` (rate limit, ``du_max = rate_max dt``),
    then ``min(max(u_r, -u_max), u_max)`` (saturation), elementwise.
    """
    xp = namespace(u_c)  # arrays, or floats for one run (fuzzysmc.xp)
    u_r = xp.minimum(xp.maximum(u_c, u_prev - du_max), u_prev + du_max)
    out: FloatArray = xp.minimum(xp.maximum(u_r, -u_max), u_max)
    return out


def apply_deadband(u: FloatArray, deadband: FloatArray) -> FloatArray:
    """``sign(u) max(|u| - δ, 0)`` (N), elementwise; ``u`` unchanged where ``δ == 0``."""
    xp = namespace(u)  # arrays, or floats for one run (fuzzysmc.xp)
    has = deadband > 0.0
    if not xp.any(has):
        return u
    out: FloatArray = xp.where(has, xp.sign(u) * xp.maximum(abs(u) - deadband, 0.0), u)
    return out


def apply_thrust_map(u: FloatArray, table: tuple[tuple[float, float], ...]) -> FloatArray:
    """Piecewise-linear command-to-thrust map, clamped at the ends (``numpy.interp`` semantics).

    For ``u_i <= u < u_{i+1}``: ``T = s_i (u - u_i) + T_i`` with ``s_i = (T_{i+1} - T_i)/(u_{i+1} - u_i)``
    (``T_i`` exactly at ``u = u_i``); ``T_1`` below ``u_1`` and ``T_n`` at and above ``u_n``.
    """
    xs = np.array([p[0] for p in table], dtype=np.float64)
    fp = np.array([p[1] for p in table], dtype=np.float64)
    out: FloatArray = namespace(u).as_float(np.interp(u, xs, fp))  # a float for a float
    return out
