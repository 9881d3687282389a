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

The pilot gain: ArduSub scales ``z - 500`` by its pilot gain (``PilotGain``, starting at
``JS_GAIN_DEFAULT``) times ``JS_THR_GAIN`` before the throttle channel, so the thrusters receive
``c = g (500 - z) / 500`` with ``g`` their product: ``z`` reaches only ``g`` of the full thrust.
Both functions take ``gain`` (``g``, default 1): :func:`thrust_to_z` divides the command by it
(saturating at the reduced authority ``g`` times the vehicle's limits), :func:`z_to_thrust`
multiplies by it, so the map flown is the gain the vehicle reports (``docs/mavlink.md``).

Assumed on the vehicle: ArduSub in MANUAL or STABILIZE passes the scaled ``z`` linearly to the
vertical thrusters (no input shaping), and forward thrust of the vertical T200s pushes down (the
vehicle file's ``thruster.max_down`` note). ``docs/mavlink.md`` lists what to check.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from fuzzysmc.vehicles import Vehicle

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


def _check_gain(gain: float) -> float:
    if not (math.isfinite(gain) and 0.0 < gain <= 1.0):
        raise ValueError(f"pilot gain: must be in (0, 1], got {gain!r}")
    return float(gain)


def z_to_thrust(vehicle: Vehicle, z: float, gain: float = 1.0) -> float:
    """Total vertical thrust (N, positive down) of ``vehicle`` for ``MANUAL_CONTROL.z``.

    ``z`` is clamped to ``[0, 1000]``; ``c = gain (500 - z) / 500`` goes through the vehicle's
    thrust map (``gain``: the pilot gain times ``JS_THR_GAIN``, in ``(0, 1]``).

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
    return float(vehicle.thrust(c)) + 0.0  # + 0.0: no negative zero


def allocate(vehicle: Vehicle, thrust: float) -> float:
    """The normalised command ``c`` in ``[-1, 1]`` of a finite thrust request (N): ``u / D`` down,
    ``u / U`` up, after saturation to the vehicle's limits (the module docstring).

    Raises ``ValueError`` for a vehicle with ideal (unlimited) thrusters: they have no scale.
    """
    lo, hi = vehicle.thrust_limits
    if math.isinf(hi) or math.isinf(lo):
        raise ValueError(f"vehicle {vehicle.name!r}: ideal thrusters have no MANUAL_CONTROL scale")
    u = min(max(float(thrust), lo), hi)
    return u / hi if u >= 0.0 else u / -lo


def thrust_to_z(vehicle: Vehicle, thrust: float, gain: float = 1.0) -> ZCommand:
    """The ``MANUAL_CONTROL.z`` of a total vertical ``thrust`` request (N, positive down).

    ``gain`` (in ``(0, 1]``) is the vehicle's pilot gain times ``JS_THR_GAIN``: the request is
    then saturated to ``gain`` times the limits and ``z = 500 - 500 c / gain``.

    The request is saturated to the vehicle's limits (``Vehicle.thrust_limits``), allocated
    linearly, ``c = u / D`` down and ``u / U`` up (the module docstring), and rounded to the
    nearest integer ``z = 500 - 500 c``; a non-finite request gives neutral. The returned thrust
    is :func:`z_to_thrust` of that ``z`` (0 inside the dead-band).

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
    >>> thrust_to_z(v, 1000.0, gain=0.5).z, round(thrust_to_z(v, 1000.0, gain=0.5).thrust, 2)
    (0, 96.11)
    """
    g = _check_gain(gain)
    if not math.isfinite(thrust):
        return ZCommand(Z_NEUTRAL, 0.0, False)
    lo, hi = vehicle.thrust_limits
    saturated = thrust > g * hi or thrust < g * lo
    c = min(max(allocate(vehicle, thrust) / g, -1.0), 1.0)
    z = int(round(Z_NEUTRAL - Z_SPAN * c))
    z = min(max(z, Z_MIN), Z_MAX)
    return ZCommand(z, z_to_thrust(vehicle, z, g), saturated)
