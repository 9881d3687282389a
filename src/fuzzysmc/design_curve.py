"""The thrusters a rate-aware design flies when the vehicle names a measured curve (``fuzzysmc design``).

Such a vehicle (``thruster.curve``, e.g. the BlueROV2 Heavy's four T200) is designed for its curve at
the battery's nominal voltage, allocated through the curve's inverse (:mod:`fuzzysmc.vehicles.curve`):

* **full thrust** each way: the curve's at that voltage, times the thruster count;
* **the dead-band edge** ``E(f_s)``: the smallest total thrust the allocation turns into any thrust
  at all. The inverse compensates the dead-band, except within its blend ``|f| < f_s`` (per
  thruster), where the command ramps to 0 and stays inside the band up to about ``f_s``
  (:func:`curve_thrusters`, by bisection on the curve's own numbers);
* **a quiet blend** ``f_s``: the heave-rate noise moves the command inside the boundary layer by
  ``N = K σ_w / φ`` (N, the layer's thrust noise at the hold); where the hold needs about zero thrust,
  every crossing of zero reverses the propellers. The design widens the blend until that noise stays
  inside the allocation's dead zone, ``E(f_s) >= QUIET_SIGMAS · N`` (at least the actuator's default
  blend), as the linear map's wide dead-band does by itself (:func:`quiet_blend`);
* **a throttle gain** below 1 (ArduSub's pilot gain, for a design flown over MAVLink): the thrust at
  command ``±gain`` and the dead-band over the gain (:func:`at_gain`); such a design keeps the linear
  map at that gain (the bridge allocates through the curve).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from fuzzysmc.plants.actuator import CURVE_BLEND
from fuzzysmc.vehicles import Vehicle
from fuzzysmc.vehicles.curve import curve_by_name

__all__ = ["QUIET_SIGMAS", "at_gain", "curve_thrusters", "quiet_blend"]

#: The allocation's dead zone spans this many standard deviations of the layer's thrust noise.
QUIET_SIGMAS = 2.0


def curve_thrusters(v: Vehicle, blend: float = CURVE_BLEND) -> tuple[float, float, float]:
    """``(T_down, T_up, E)`` (N, all the vertical thrusters) of vehicle ``v``'s measured curve at its
    battery's nominal voltage: the full thrust down and up, and the wider of the two smallest total
    thrusts the allocation with blend ``blend`` (N per thruster) turns into any thrust (to 1e-9 N).
    """
    curve, volts, n = curve_by_name(v.curve), v.battery_voltage, float(v.n_thrusters)
    rev, fwd = curve.limits(volts)

    def produces(f: float) -> bool:
        return float(curve.thrust_at(curve.command(f, volts, blend), volts)) != 0.0

    edges = []
    for sign in (1.0, -1.0):
        lo, hi = 0.0, max(blend, 1e-9)  # the thrust f_s itself is produced exactly
        while hi - lo > 1e-9:
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if produces(sign * mid) else (mid, hi)
        edges.append(hi)
    return n * float(fwd), -n * float(rev), n * max(edges)


def quiet_blend(
    v: Vehicle, layer_noise: Callable[[float], float]
) -> tuple[float, tuple[float, float, float]]:
    """The blend ``f_s`` (N per thruster) whose dead zone holds :data:`QUIET_SIGMAS` of the layer's
    thrust noise, and :func:`curve_thrusters` at it. ``layer_noise(E)`` is ``N`` (N) of the design
    whose gain includes the edge ``E`` (N); ``f_s`` is scaled by ``QUIET_SIGMAS N / E`` to the fixed
    point (``E`` is about ``n f_s`` and ``N`` grows at most as ``K/3`` with ``K``: a contraction)."""
    blend = CURVE_BLEND
    thr = curve_thrusters(v, blend)
    for _ in range(100):
        want = max(CURVE_BLEND, blend * QUIET_SIGMAS * layer_noise(thr[2]) / thr[2])
        if abs(want - blend) <= 1e-6:
            break
        blend = want
        thr = curve_thrusters(v, blend)
    return blend, thr


def at_gain(v: Vehicle, gain: float) -> Vehicle:
    """``v`` with the thrust it has at throttle ``gain``: its thrusters' at command ``±gain``
    (the measured curve's at the battery voltage when it has one), the dead-band over ``gain``."""
    if gain == 1.0:
        return v
    t = v.thruster
    if v.curve != "linear":
        curve = curve_by_name(v.curve)
        down = float(curve.thrust_at(gain, v.battery_voltage))
        up = -float(curve.thrust_at(-gain, v.battery_voltage))
    else:
        down, up = float(t.thrust(gain)), -float(t.thrust(-gain))
    thr = replace(t, max_down=down, max_up=up, deadband=min(t.deadband / gain, 0.95))
    return replace(v, thruster=thr)
