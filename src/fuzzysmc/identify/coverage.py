"""Coverage check of the identification on synthetic logs of a vehicle flying its manoeuvre.

For ``n_logs`` seeds: the vehicle flies :func:`~fuzzysmc.identify.excite.excite`'s manoeuvre, its
depth is sampled every ``dt`` with noise of std ``noise_std`` (generated with 20 RK4 steps per
sample, fitted with 4: not the same discretisation), and :func:`~fuzzysmc.identify.fit.fit` runs.
Reported: for every parameter the fraction of logs whose 95 % interval holds the true value and the
largest relative error (used by ``scripts/validate_identify.py`` and its CI test).

:data:`CASES` are the logs' departures from the fitted model's assumptions:

- ``nominal``: white noise, the model itself;
- ``delay``: the thrust acts 0.2 s after it is logged (fitted with the delay);
- ``lag``: a first-order thrust lag of 0.3 s (fitted with the lag);
- ``coloured``: AR(1) depth noise, coefficient 0.8 per sample, the same std;
- ``convex``: the thrust follows a convex curve, ``((|c| - δ)/(1 - δ))^1.5`` of the end points,
  while the log states the linear map's thrust (a thrust-curve error; not fitted);
- ``t200``: the thrusters follow the vehicle's measured curve (the T200's published bollard
  thrust at the map's voltage, :mod:`fuzzysmc.vehicles.curve`) while the log states the linear
  map's thrust (the error of a vehicle file without ``thruster.curve``; not fitted);
- ``symmetric``: the log states a symmetric map, the reverse thrust as large as the forward one,
  while the thrusters give the vehicle's (the T200's reverse thrust is 22 % weaker: a
  direction-dependent thrust error, which ``--validate descents`` exposes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.identify.excite import Manoeuvre, excite
from fuzzysmc.identify.fit import fit
from fuzzysmc.identify.log import HeaveLog, Segment
from fuzzysmc.plants.heave import HeaveParams, simulate_zoh
from fuzzysmc.vehicles.curve import curve_by_name
from fuzzysmc.vehicles.vehicle import Vehicle

FloatArray = NDArray[np.float64]

__all__ = ["CASES", "Coverage", "coverage_check", "synthetic_log"]

#: Case name → what it changes (see the module docstring).
CASES: dict[str, str] = {
    "nominal": "white noise, the fitted model itself",
    "delay": "thrust acting 0.2 s after it is logged (delay fitted)",
    "lag": "first-order thrust lag 0.3 s (lag fitted)",
    "coloured": "AR(1) depth noise, 0.8 per sample",
    "convex": "convex thrust curve (exponent 1.5), the log states the linear map",
    "t200": "the T200's measured curve acts, the log states the linear map",
    "symmetric": "the log states reverse thrust = forward thrust, the thrusters give the vehicle's",
}
_DELAY, _LAG, _AR = 0.2, 0.3, 0.8


@dataclass(frozen=True, slots=True)
class Coverage:
    """Outcome of :func:`coverage_check` for one vehicle and case."""

    vehicle: str
    n_logs: int
    covered: dict[str, int]
    max_rel_error: dict[str, float]
    max_abs_error: dict[str, float]
    true: dict[str, float]
    case: str = "nominal"

    def fraction(self, name: str) -> float:
        """Fraction of logs whose interval holds the true value of ``name``."""
        return self.covered[name] / self.n_logs


def _convex_thrust(v: Vehicle, command: FloatArray) -> FloatArray:
    th = v.thruster
    if th.is_ideal:
        ideal: FloatArray = np.sign(command) * np.abs(command) ** 1.5 / (v.d_l + v.d_q) ** 0.5
        return ideal
    c = np.clip(command, -1.0, 1.0)
    mag = (np.maximum(np.abs(c) - th.deadband, 0.0) / (1.0 - th.deadband)) ** 1.5
    out: FloatArray = v.n_thrusters * np.where(c >= 0.0, th.max_down * mag, -th.max_up * mag)
    return out


def _t200_thrust(v: Vehicle, command: FloatArray) -> FloatArray:
    if v.curve == "linear":
        raise ValueError(f"case 't200': vehicle {v.name!r} has no measured thruster curve")
    out: FloatArray = v.n_thrusters * curve_by_name(v.curve).thrust_at(command, v.thruster.voltage)
    return out


def _symmetric_thrust(v: Vehicle, command: FloatArray) -> FloatArray:
    """The thrust a map with the reverse limit equal to the forward one states."""
    if v.thruster.is_ideal:
        raise ValueError(f"case 'symmetric': vehicle {v.name!r} has an ideal thruster")
    u = v.thrust(command)
    out: FloatArray = np.where(u < 0.0, u * v.thruster.max_down / v.thruster.max_up, u)
    return out


def synthetic_log(
    vehicle: Vehicle, man: Manoeuvre, case: str, noise_std: float, seed: int
) -> HeaveLog:
    """One synthetic log of ``case`` (``numpy.random.default_rng(seed)`` draws the noise)."""
    if case not in CASES:
        raise ValueError(f"case {case!r}: expected one of {', '.join(CASES)}")
    u_log = _symmetric_thrust(vehicle, man.command) if case == "symmetric" else man.thrust
    u_act = man.thrust
    if case == "convex":
        u_act = _convex_thrust(vehicle, man.command)
    elif case == "t200":
        u_act = _t200_thrust(vehicle, man.command)
    if case == "delay":
        k = int(round(_DELAY / float(man.t[1] - man.t[0])))
        u_act = np.concatenate([np.full(k, u_act[0]), u_act[: u_act.size - k]])
    lag = _LAG if case == "lag" else 0.0
    p = HeaveParams(
        vehicle.mass, vehicle.d_l, vehicle.d_q, vehicle.net_weight, 1.0 / lag if lag else 0.0
    )
    x0: tuple[float, ...] = (float(man.z[0]), 0.0) + ((float(u_act[0]),) if lag else ())
    z = simulate_zoh(man.t, u_act, x0, p, 20)[0]
    rng = np.random.default_rng(seed)
    e = rng.standard_normal(z.size)
    if case == "coloured":
        for k in range(1, e.size):
            e[k] = _AR * e[k - 1] + math.sqrt(1.0 - _AR * _AR) * e[k]
    seg = Segment(t=man.t, z=z + noise_std * e, u=u_log, w=None, label=f"{case} seed {seed}")
    return HeaveLog((seg,), f"synthetic {case} {seed}")


def coverage_check(
    vehicle: Vehicle,
    n_logs: int = 50,
    noise_std: float = 0.01,
    dt: float = 0.1,
    seed0: int = 1,
    case: str = "nominal",
) -> Coverage:
    """Fit ``n_logs`` synthetic logs (seeds ``seed0 ...``) of ``vehicle`` and count the coverage."""
    true = {
        "mass": vehicle.mass,
        "d_l": vehicle.d_l,
        "d_q": vehicle.d_q,
        "net_weight": vehicle.net_weight,
    }
    if case == "delay":
        true["delay"] = _DELAY
    if case == "lag":
        true["lag"] = _LAG
    covered = dict.fromkeys(true, 0)
    rel = dict.fromkeys(true, 0.0)
    ab = dict.fromkeys(true, 0.0)
    man = excite(vehicle, dt=dt)
    for i in range(n_logs):
        log = synthetic_log(vehicle, man, case, noise_std, seed0 + i)
        res = fit(log, fit_delay=case == "delay", fit_lag=case == "lag")
        for name, tv in true.items():
            p = res[name]
            covered[name] += int(p.covers(tv))
            err = abs(p.value - tv)
            ab[name] = max(ab[name], err)
            rel[name] = max(rel[name], err / abs(tv) if tv != 0 else math.inf)
    return Coverage(vehicle.name, n_logs, covered, rel, ab, true, case)
