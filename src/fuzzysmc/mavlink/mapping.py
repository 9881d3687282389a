"""The one mapping between ArduSub's ``MANUAL_CONTROL.z`` and the total vertical thrust (N).

ArduSub's convention: ``z`` in ``[0, 1000]``, ``500`` neutral, ``z > 500`` pushes the vehicle up.
The vertical thrusters receive the normalised command ``c = (500 - z) / 500`` (``+1`` = full thrust
down, the vehicle file's convention), and the vehicle file's thrust map turns ``c`` into newtons
(asymmetric limits, dead-band). Both sides use these two functions: the companion-computer
controller (:func:`thrust_to_z`, with the saturation it implies) and the vehicle simulator
(:func:`z_to_thrust`); nothing else converts between ``z`` and newtons.

A thrust request ``u`` (N) is allocated as a scenario with ``vehicle = NAME`` simulates it
(``fuzzysmc.scenario.vehicle``, the ``[actuator]`` thrust map): linearly through the vertical
thrust limits, ``c = u / D`` down and ``c = u / U`` up (``D = n max_down``, ``U = n max_up``),
clamped to ``[-1, 1]``. The dead-band is not compensated: a request inside it produces no thrust,
on the vehicle as in ``fuzzysmc run``, so that what flies is what was simulated (``fuzzysmc
design`` sizes the boundary layer for the dead-band).

With ``voltage`` (V) given and a vehicle whose ``thruster.curve`` is measured (``"t200"``), both
directions go through that curve instead, as a scenario with ``actuator.curve = "vehicle"``
simulates it: :func:`allocate` is the curve's inverse at ``voltage`` (the one statement,
:meth:`fuzzysmc.vehicles.curve.ThrusterCurve.command`, smooth through the dead-band) and
:func:`z_to_thrust` the curve at ``voltage``. Without ``voltage`` nothing changes.

The pilot gain: ArduSub scales ``z - 500`` by its pilot gain (``PilotGain``, starting at
``JS_GAIN_DEFAULT``) times ``JS_THR_GAIN`` before the throttle channel, so the thrusters receive
``c = g (500 - z) / 500`` with ``g`` their product: ``z`` reaches only ``g`` of the full thrust.
Both functions take ``gain`` (``g``, default 1): :func:`thrust_to_z` divides the command by it
(saturating at the reduced authority: the thrust of ``c = ±g``), :func:`z_to_thrust`
multiplies by it, so the map flown is the gain the vehicle reports (``docs/mavlink.md``).

Assumed on the vehicle: ArduSub in MANUAL or STABILIZE passes the scaled ``z`` linearly to the
vertical thrusters (no input shaping), and forward thrust of the vertical T200s pushes down (the
vehicle file's ``thruster.max_down`` note). ``docs/mavlink.md`` lists what to check.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from fuzzysmc.plants.actuator import CURVE_BLEND
from fuzzysmc.vehicles import Vehicle
from fuzzysmc.vehicles.curve import ThrusterCurve, curve_by_name

__all__ = [
    "allocate",
    "Z_MAX",
    "Z_MIN",
    "Z_NEUTRAL",
    "Z_SPAN",
    "ZCommand",
    "thrust_to_z",
    "z_to_thrust",
]

Z_NEUTRAL = 500
"""``MANUAL_CONTROL.z`` of zero vertical thrust."""
Z_MIN = 0
"""Full thrust down (the vehicle dives)."""
Z_MAX = 1000
"""Full thrust up."""
Z_SPAN = 500
"""Steps of ``z`` between neutral and full command (one step is ``1/500`` of full command)."""


class ZCommand(NamedTuple):
    """A thrust request turned into a ``MANUAL_CONTROL.z`` value.

    Attributes
    ----------
    z
        The integer command in ``[0, 1000]`` (500 neutral).
    thrust
        The total vertical thrust (N, positive down) the vehicle produces for ``z``: the request
        after saturation, dead-band compensation and quantisation.
    saturated
        True when the request was beyond the vehicle's vertical thrust limits.
    """

    z: int
    thrust: float
    saturated: bool


def _curve(vehicle: Vehicle, voltage: float | None) -> ThrusterCurve | None:
    """The vehicle's measured curve when a supply voltage is given, else ``None``."""
    if voltage is None or vehicle.curve == "linear":
        return None
    return curve_by_name(vehicle.curve)


def _check_gain(gain: float) -> float:
    if not (math.isfinite(gain) and 0.0 < gain <= 1.0):
        raise ValueError(f"pilot gain: must be in (0, 1], got {gain!r}")
    return float(gain)


def z_to_thrust(
    vehicle: Vehicle, z: float, gain: float = 1.0, voltage: float | None = None
) -> float:
    """Total vertical thrust (N, positive down) of ``vehicle`` for ``MANUAL_CONTROL.z``.

    ``z`` is clamped to ``[0, 1000]``; ``c = gain (500 - z) / 500`` goes through the vehicle's
    thrust map (``gain``: the pilot gain times ``JS_THR_GAIN``, in ``(0, 1]``), or through its
    measured curve at ``voltage`` (V) when given (the module docstring).

    Examples
    --------
    >>> from fuzzysmc.vehicles import load_vehicle
    >>> v = load_vehicle("bluerov2_heavy")
    >>> z_to_thrust(v, 500), round(z_to_thrust(v, 0), 3), round(z_to_thrust(v, 1000), 3)
    (0.0, 205.94, -159.652)
    """
    g = _check_gain(gain)
    zc = min(max(float(z), Z_MIN), Z_MAX)
    c = g * (Z_NEUTRAL - zc) / Z_SPAN
    curve = _curve(vehicle, voltage)
    if curve is not None and voltage is not None:
        return vehicle.n_thrusters * float(curve.thrust_at(c, voltage)) + 0.0
    return float(vehicle.thrust(c)) + 0.0  # + 0.0: no negative zero


def allocate(
    vehicle: Vehicle,
    thrust: float,
    voltage: float | None = None,
    blend: float = CURVE_BLEND,
    rest: int = 0,
) -> float:
    """The normalised command ``c`` in ``[-1, 1]`` of a finite thrust request (N): ``u / D`` down,
    ``u / U`` up, after saturation to the vehicle's limits (the module docstring); with
    ``voltage`` (V), the inverse of the vehicle's measured curve (``blend``: N per thruster).

    ``rest`` (``+1`` down, ``-1`` up, ``0`` off; with a curve only) is the side of the curve's
    zero-thrust band where a request rests that the other side cannot produce: a request towards
    the other side smaller than that side's smallest thrust gives the rest side's edge (no thrust
    either way) instead of the other edge, so that noise around a small holding thrust does not
    swing the motor outputs across the band (``docs/assumptions.md``, "Resting at the dead zone's
    edge").

    Raises ``ValueError`` for a vehicle with ideal (unlimited) thrusters: they have no scale.
    """
    curve = _curve(vehicle, voltage)
    if curve is not None and voltage is not None:
        n = vehicle.n_thrusters
        f = float(thrust) / n
        if rest != 0 and f * rest < 0.0:
            c_lo, c_hi, t_lo, t_hi = curve.dead_zone(voltage)
            if (f > t_lo) if rest > 0 else (f < t_hi):
                return c_hi if rest > 0 else c_lo
        return float(curve.command(f, voltage, blend)) + 0.0
    lo, hi = vehicle.thrust_limits
    if math.isinf(hi) or math.isinf(lo):
        raise ValueError(f"vehicle {vehicle.name!r}: ideal thrusters have no MANUAL_CONTROL scale")
    u = min(max(float(thrust), lo), hi)
    return u / hi if u >= 0.0 else u / -lo


def thrust_to_z(
    vehicle: Vehicle,
    thrust: float,
    gain: float = 1.0,
    voltage: float | None = None,
    blend: float = CURVE_BLEND,
    rest: int = 0,
) -> ZCommand:
    """The ``MANUAL_CONTROL.z`` of a total vertical ``thrust`` request (N, positive down).

    ``gain`` (in ``(0, 1]``) is the vehicle's pilot gain times ``JS_THR_GAIN``: the request is
    then saturated to ``gain`` times the limits and ``z = 500 - 500 c / gain``.

    The request is saturated to the vehicle's limits (``Vehicle.thrust_limits``), allocated
    linearly, ``c = u / D`` down and ``u / U`` up (the module docstring), and rounded to the
    nearest integer ``z = 500 - 500 c``; a non-finite request gives neutral. The returned thrust
    is :func:`z_to_thrust` of that ``z`` (0 inside the dead-band). With ``voltage`` (V) the
    vehicle's measured curve is inverted instead (:func:`allocate`, ``blend``: N per thruster;
    ``rest``: the side of its dead zone a request rests on).

    Examples
    --------
    >>> from fuzzysmc.vehicles import load_vehicle
    >>> v = load_vehicle("bluerov2_heavy")
    >>> thrust_to_z(v, 0.0)
    ZCommand(z=500, thrust=0.0, saturated=False)
    >>> thrust_to_z(v, 1000.0).z, thrust_to_z(v, -1000.0).z, thrust_to_z(v, 1000.0).saturated
    (0, 1000, True)
    >>> thrust_to_z(v, 10.0)  # inside the dead-band (12.9 N down): no thrust
    ZCommand(z=476, thrust=0.0, saturated=False)
    >>> cmd = thrust_to_z(v, 10.0, voltage=14.8)  # the T200 curve's inverse, to the step of z
    >>> cmd.z, round(cmd.thrust, 2)
    (415, 9.89)
    >>> thrust_to_z(v, 1000.0, gain=0.5).z, round(thrust_to_z(v, 1000.0, gain=0.5).thrust, 2)
    (0, 96.11)
    """
    g = _check_gain(gain)
    if not math.isfinite(thrust):
        return ZCommand(Z_NEUTRAL, 0.0, False)
    if _curve(vehicle, voltage) is None:  # the reduced authority at this gain
        lo, hi = (g * limit for limit in vehicle.thrust_limits)
    else:
        lo, hi = z_to_thrust(vehicle, Z_MAX, g, voltage), z_to_thrust(vehicle, Z_MIN, g, voltage)
    saturated = thrust > hi or thrust < lo
    c = min(max(allocate(vehicle, thrust, voltage, blend, rest) / g, -1.0), 1.0)
    z = int(round(Z_NEUTRAL - Z_SPAN * c))
    z = min(max(z, Z_MIN), Z_MAX)
    return ZCommand(z, z_to_thrust(vehicle, z, g, voltage), saturated)
