"""A vehicle's heave parameters and vertical thrusters, as a frozen, validated value.

Fossen notation, NED, depth positive down, SI units:

    (m + m_a) w' = u - (d_l + d_q |w|) w + (W - B) - d

``u`` is the total vertical thrust (N, positive down) of ``n_thrusters`` identical thrusters, each
following the :class:`ThrustMap` from the normalised command ``c ∈ [-1, 1]`` (``+1`` = full thrust
down) to newtons. Every value carries its published source (:attr:`Vehicle.sources`).

The net weight ``W - B`` is stored once, in newtons. A vehicle file may give it directly or through
the displaced volume ``V``, the water density ``ρ`` and gravity ``g``: ``W - B = m g - ρ g V`` (the
rigid mass ``m`` only: added mass has no weight); the three inputs are then kept for the record.
The densities of fresh and sea water are stated once, in :mod:`fuzzysmc.vehicles.water`.

**Sign of d.** The disturbance ``d`` (N) is the one quantity that is positive UP (towards the
surface), kept from the paper's Eq. (11) where it enters as ``- d``: a positive ``d`` pushes the
vehicle up, against the positive-down thrust ``u``, depth ``z`` and speed ``w``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzysmc.vehicles.errors import VehicleError
from fuzzysmc.vehicles.water import water_text

FloatArray = NDArray[np.float64]

__all__ = ["ThrustMap", "Vehicle", "net_weight_from_volume", "terminal_speed"]


def _finite_ge(name: str, value: float, lo: float, problems: list[str]) -> None:
    if not (isinstance(value, int | float) and math.isfinite(value) and value >= lo):
        problems.append(f"{name}: must be finite and >= {lo:g}, got {value!r}")


def _positive(name: str, value: float, problems: list[str], allow_inf: bool = False) -> None:
    ok = isinstance(value, int | float) and not math.isnan(value) and value > 0
    if ok and not allow_inf and math.isinf(value):
        ok = False
    if not ok:
        what = "> 0 (inf allowed)" if allow_inf else "finite and > 0"
        problems.append(f"{name}: must be {what}, got {value!r}")


def net_weight_from_volume(m: float, volume: float, density: float, gravity: float) -> float:
    """``W - B = m g - ρ g V`` (N), positive sinks.

    Parameters
    ----------
    m
        Rigid-body mass (kg), without added mass.
    volume
        Displaced volume ``V`` (m³).
    density
        Water density ``ρ`` (kg/m³).
    gravity
        Gravitational acceleration ``g`` (m/s²).

    Examples
    --------
    >>> round(net_weight_from_volume(13.5, 0.0134, 1000.0, 9.81), 4)
    0.981
    """
    return m * gravity - density * gravity * volume


@dataclass(frozen=True, slots=True)
class ThrustMap:
    """One thruster: normalised command ``c`` → thrust (N), asymmetric, with a dead-band.

    ``T(c) = max_down (c - δ)/(1 - δ)`` for ``c > δ``, ``-max_up (|c| - δ)/(1 - δ)`` for ``c < -δ``,
    ``0`` for ``|c| <= δ``; ``c`` is clamped to ``[-1, 1]``. Linear between the dead-band edge and
    full command: the published curves of small thrusters are convex there (thrust roughly grows
    with the square of the propeller speed), so mid-range thrust is over-estimated; the end points
    and the dead-band are the published ones (``docs/vehicles.md``).

    Parameters
    ----------
    max_down
        Thrust at ``c = +1`` (N, > 0), pushing the vehicle down; ``inf`` for an ideal thruster.
    max_up
        Magnitude of the thrust at ``c = -1`` (N, > 0), pushing the vehicle up; ``inf`` for ideal.
    deadband
        Dead-band half-width ``δ`` as a fraction of full command, ``0 <= δ < 1``.
    voltage
        Supply voltage (V) at which ``max_down``, ``max_up`` were measured; ``nan`` for an ideal
        thruster.

    Notes
    -----
    An ideal thruster (both limits infinite, the paper's assumption) has no normalised command:
    its "command" is the thrust in newtons, and :meth:`thrust` is the identity.
    """

    max_down: float = math.inf  # N
    max_up: float = math.inf  # N
    deadband: float = 0.0  # fraction of full command
    voltage: float = math.nan  # V

    def __post_init__(self) -> None:
        problems = self.problems()
        if problems:
            raise VehicleError(problems)

    def problems(self, prefix: str = "") -> list[str]:
        """Every problem of the parameters, as ``"key: message"`` (empty when valid)."""
        p: list[str] = []
        _positive(prefix + "max_down", self.max_down, p, allow_inf=True)
        _positive(prefix + "max_up", self.max_up, p, allow_inf=True)
        d = self.deadband
        if not (isinstance(d, int | float) and math.isfinite(d) and 0.0 <= d < 1.0):
            p.append(f"{prefix}deadband: must be in [0, 1), got {d!r}")
        if not p:
            if math.isinf(self.max_down) != math.isinf(self.max_up):
                p.append(
                    f"{prefix}max_down, max_up: both finite or both inf, got "
                    f"{self.max_down!r}, {self.max_up!r}"
                )
            elif self.is_ideal and d != 0.0:
                p.append(f"{prefix}deadband: an ideal (inf) thruster has none, got {d!r}")
            elif not self.is_ideal and not (math.isfinite(self.voltage) and self.voltage > 0):
                p.append(
                    f"{prefix}voltage: a finite thrust curve needs the supply voltage it was "
                    f"measured at (finite, > 0 V), got {self.voltage!r}"
                )
        return p

    @property
    def is_ideal(self) -> bool:
        """Unlimited thrust both ways (the command is the thrust in newtons)."""
        return math.isinf(self.max_down) and math.isinf(self.max_up)

    def thrust(self, command: ArrayLike) -> FloatArray:
        """Thrust (N) of one thruster for normalised commands (clamped to ``[-1, 1]``)."""
        c = np.asarray(command, dtype=np.float64)
        if self.is_ideal:
            return c.copy()
        c = np.clip(c, -1.0, 1.0)
        span = 1.0 - self.deadband
        mag = np.maximum(np.abs(c) - self.deadband, 0.0) / span
        out: FloatArray = np.where(c >= 0.0, self.max_down * mag, -self.max_up * mag)
        return out

    def command(self, thrust: ArrayLike) -> FloatArray:
        """Inverse of :meth:`thrust`: the command (``±δ`` edge excluded) giving ``thrust`` (N).

        Thrust beyond the limits is clamped to them; zero thrust maps to command ``0``.
        """
        f = np.asarray(thrust, dtype=np.float64)
        if self.is_ideal:
            return f.copy()
        span = 1.0 - self.deadband
        down = np.minimum(f, self.max_down) / self.max_down
        up = np.minimum(-f, self.max_up) / self.max_up
        mag = np.where(f >= 0.0, down, up)
        c = np.where(mag > 0.0, self.deadband + span * mag, 0.0)
        out: FloatArray = np.where(f >= 0.0, c, -c)
        return out


@dataclass(frozen=True, slots=True)
class Vehicle:
    """Heave model and vertical thrusters of one vehicle (validated at construction).

    Parameters
    ----------
    name
        Identifier (the file name of a shipped vehicle).
    m
        Rigid-body mass (kg), > 0.
    m_a
        Added heave mass ``-Z_ẇ`` (kg), >= 0.
    d_l
        Linear heave damping ``-Z_w`` (N s/m), >= 0.
    d_q
        Quadratic heave damping ``-Z_w|w|`` (N s²/m², the paper's ``c`` in kg/m), >= 0.
    net_weight
        ``W - B`` (N), positive sinks; finite, either sign.
    n_thrusters
        Number of identical vertical thrusters (>= 1).
    thruster
        The :class:`ThrustMap` of one thruster.
    lag
        First-order thrust lag time constant (s), >= 0 (``0``: none).
    rate_limit
        Slew-rate limit of the total vertical thrust (N/s), > 0; ``inf`` for none.
    curve
        The thrusters' model: ``"linear"`` (:attr:`thruster`, what the shipped scenarios fly) or a
        measured curve (``"t200"``, :mod:`fuzzysmc.vehicles.curve`), which a scenario opts into
        with ``actuator.curve = "vehicle"``.
    battery_cells, battery_voltage
        The battery: lithium cells in series (``0``: not given) and the nominal voltage (V,
        ``nan``: not given), the supply voltage of a measured curve by default.
    displaced_volume, water_density, gravity
        The inputs ``V`` (m³), ``ρ`` (kg/m³), ``g`` (m/s²) the net weight was derived from, or ``nan``
        when it was given directly.
    description
        One line for ``fuzzysmc list``.
    sources
        ``(key, source)`` pairs: where every value comes from (paper, report, datasheet, with
        table/page), keyed as in the vehicle file (``"m"``, ``"thruster.max_down"``, ...).
    """

    name: str
    m: float  # kg
    m_a: float = 0.0  # kg
    d_l: float = 0.0  # N s/m
    d_q: float = 0.0  # N s^2/m^2
    net_weight: float = 0.0  # N, positive sinks
    n_thrusters: int = 1
    thruster: ThrustMap = field(default_factory=ThrustMap)
    lag: float = 0.0  # s
    rate_limit: float = math.inf  # N/s
    curve: str = "linear"
    battery_cells: int = 0
    battery_voltage: float = math.nan  # V
    displaced_volume: float = math.nan  # m^3
    water_density: float = math.nan  # kg/m^3
    gravity: float = math.nan  # m/s^2
    description: str = ""
    sources: tuple[tuple[str, str], ...] = ()

    def __post_init__(self) -> None:
        problems = self.problems()
        if problems:
            raise VehicleError(problems, self.name)

    def problems(self) -> list[str]:
        """Every problem of the values, as ``"key: message"`` (empty when valid)."""
        p: list[str] = []
        if not isinstance(self.name, str) or not self.name:
            p.append(f"name: must be a non-empty string, got {self.name!r}")
        _positive("m", self.m, p)
        _finite_ge("m_a", self.m_a, 0.0, p)
        _finite_ge("d_l", self.d_l, 0.0, p)
        _finite_ge("d_q", self.d_q, 0.0, p)
        if not (isinstance(self.net_weight, int | float) and math.isfinite(self.net_weight)):
            p.append(f"net_weight: must be finite, got {self.net_weight!r}")
        n = self.n_thrusters
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            p.append(f"thruster.count: must be an integer >= 1, got {n!r}")
        if not isinstance(self.thruster, ThrustMap):
            p.append(f"thruster: must be a ThrustMap, got {type(self.thruster).__name__}")
        _finite_ge("thruster.lag", self.lag, 0.0, p)
        _positive("thruster.rate_limit", self.rate_limit, p, allow_inf=True)
        bv = self.battery_voltage
        if not (math.isnan(bv) or (math.isfinite(bv) and bv > 0.0)):
            p.append(f"battery.voltage: must be finite and > 0 V, got {bv!r}")
        if self.curve != "linear" and math.isnan(bv):
            p.append(
                f"battery.voltage: thruster.curve = {self.curve!r} needs the battery's nominal "
                "voltage (V)"
            )
        given = [
            not math.isnan(x) for x in (self.displaced_volume, self.water_density, self.gravity)
        ]
        if any(given) and not all(given):
            p.append(
                "buoyancy: displaced_volume, water_density and gravity go together, got "
                f"{self.displaced_volume!r}, {self.water_density!r}, {self.gravity!r}"
            )
        elif all(given):
            _positive("buoyancy.displaced_volume", self.displaced_volume, p)
            _positive("buoyancy.water_density", self.water_density, p)
            _positive("buoyancy.gravity", self.gravity, p)
        return p

    @property
    def mass(self) -> float:
        """``m + m_a`` (kg), the heave inertia."""
        return self.m + self.m_a

    @property
    def thrust_limits(self) -> tuple[float, float]:
        """``(-n max_up, n max_down)``: the total vertical thrust range (N)."""
        n = self.n_thrusters
        return (-n * self.thruster.max_up, n * self.thruster.max_down)

    def thrust(self, command: ArrayLike) -> FloatArray:
        """Total vertical thrust (N) for the normalised command of every thruster."""
        out: FloatArray = self.n_thrusters * self.thruster.thrust(command)
        return out

    def command(self, thrust: ArrayLike) -> FloatArray:
        """Normalised command giving the total vertical ``thrust`` (N), clamped to the limits."""
        f = np.asarray(thrust, dtype=np.float64) / self.n_thrusters
        return self.thruster.command(f)

    @property
    def water(self) -> str:
        """The water the net weight was derived for, for the outputs: ``"fresh water (1000
        kg/m^3)"``, ``"sea water (1025 kg/m^3)"``, ``"water of 1030 kg/m^3"``, or that none applies
        (the net weight given directly)."""
        return water_text(self.water_density)

    def source(self, key: str) -> str:
        """The recorded source of ``key`` (``""`` if none)."""
        return dict(self.sources).get(key, "")


def terminal_speed(vehicle: Vehicle, thrust_n: ArrayLike) -> FloatArray:
    """Steady heave speed ``w∞`` (m/s) under a constant total thrust (N).

    Solves ``d_l w + d_q w|w| = u + (W - B)`` in closed form: with ``F = u + (W - B)``,
    ``w∞ = sign(F) · 2|F| / (d_l + sqrt(d_l² + 4 d_q |F|))`` (the root of the quadratic written so
    that it also holds for ``d_q = 0``, where it is ``F/d_l``). Without any damping the speed is
    unbounded: ``±inf`` for ``F ≠ 0``.

    Parameters
    ----------
    vehicle
        The vehicle (its ``d_l``, ``d_q``, ``net_weight``).
    thrust_n
        Total vertical thrust (N, positive down), any shape.

    Examples
    --------
    The paper's vehicle (``d_q = 250`` kg/m, no linear damping, neutral) at 400 N:

    >>> v = Vehicle(name="paper", m=50.0, d_q=250.0)
    >>> round(float(terminal_speed(v, 400.0)), 12)  # sqrt(400/250)
    1.264911064067
    """
    f = np.asarray(thrust_n, dtype=np.float64) + vehicle.net_weight
    a = np.abs(f)
    dl, dq = vehicle.d_l, vehicle.d_q
    with np.errstate(divide="ignore", invalid="ignore"):
        den = dl + np.sqrt(dl * dl + 4.0 * dq * a)
        mag = np.where(a == 0.0, 0.0, np.where(den > 0.0, 2.0 * a / den, np.inf))
        mag = np.where(np.isinf(a), np.inf, mag)
    out: FloatArray = np.sign(f) * mag
    return out
