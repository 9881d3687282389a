"""How a depth step flown on a vehicle is judged: the same numbers for every way of flying it.

:func:`judge_step` takes the logged time, depth (the vehicle's own depth measurement; the SITL lane
uses pressure depth) and motor output of one flight and the step's final depth ``z_f``:

* **IAE** ``∫ |z - z_f| dt`` (m s, trapezoidal) from a start time to the end: from the first
  thrust (the first period with a non-zero command; what a user sees) and from the target's time
  (when the step was asked for);
* **settling time** into ``band`` (2 %) of ``|z_f - z_0|`` around ``z_f``, from the target's time:
  the time after which the depth stays in the band to the end, and for at least ``min_stay``
  (5 s) before the log ends (``nan``: never; a band entered in the last seconds is not settling);
* **overshoot** ``max(z - z_f)/|z_f - z_0|`` (%, 0 when it never passes ``z_f``);
* **final error** the mean of ``z - z_f`` over the last ``hold`` seconds (m);
* **PWM standard deviation** of the mean vertical motor output over the same last ``hold``
  seconds (µs): how much the thrusters work while holding (chattering).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

__all__ = ["judge_step"]


def _iae(t: np.ndarray, e: np.ndarray, start: float) -> float:
    keep = t >= start
    if keep.sum() < 2:
        return math.nan
    a, b = np.abs(e[keep]), t[keep]
    return float(np.sum(0.5 * (a[1:] + a[:-1]) * np.diff(b)))


def judge_step(
    t: Sequence[float],
    z: Sequence[float],
    pwm: Sequence[float],
    z_final: float,
    *,
    z_start: float = 0.0,
    t_target: float = 0.0,
    t_first_thrust: float = 0.0,
    band: float = 0.02,
    hold: float = 20.0,
    min_stay: float = 5.0,
) -> dict[str, float]:
    """The step's numbers (module docstring); keys ``iae_first_thrust``, ``iae_target``,
    ``settling``, ``overshoot_pct``, ``final_error``, ``pwm_std``, ``max_depth``.

    >>> tt = np.linspace(0.0, 90.0, 90001)
    >>> r = judge_step(tt, 5.0 * (1.0 - np.exp(-tt / 2.0)), np.full(tt.size, 1500.0), 5.0)
    >>> round(r["iae_target"], 4), round(r["settling"], 1), r["overshoot_pct"], r["pwm_std"]
    (10.0, 7.8, 0.0, 0.0)
    """
    ta, za, pa = (np.asarray(x, dtype=np.float64) for x in (t, z, pwm))
    if not (ta.size == za.size == pa.size) or ta.size < 2:
        raise ValueError(f"t, z, pwm: need equal lengths >= 2, got {ta.size}, {za.size}, {pa.size}")
    span = abs(z_final - z_start)
    if span == 0.0:
        raise ValueError("z_final: equals z_start, no step to judge")
    e = za - z_final
    after = ta >= t_target
    outside = np.flatnonzero(after & (np.abs(e) > band * span))
    if outside.size == 0:
        settling = 0.0
    elif outside[-1] == ta.size - 1 or ta[-1] - ta[outside[-1] + 1] < min_stay:
        settling = math.nan  # not seen to stay: never within the log
    else:
        settling = float(ta[outside[-1] + 1] - t_target)
    sign = 1.0 if z_final >= z_start else -1.0
    overshoot = max(0.0, float(np.max(sign * e[after]))) / span * 100.0
    last = ta >= ta[-1] - hold
    pwm_last = pa[last & np.isfinite(pa)]
    return {
        "iae_first_thrust": _iae(ta, e, t_first_thrust),
        "iae_target": _iae(ta, e, t_target),
        "settling": settling,
        "overshoot_pct": overshoot,
        "final_error": float(np.mean(e[last])),
        "pwm_std": float(np.std(pwm_last)) if pwm_last.size else math.nan,
        "max_depth": float(np.max(za)),
    }
