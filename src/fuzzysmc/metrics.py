"""Performance metrics: pure functions of a :class:`~fuzzysmc.result.Result`.

The names of :class:`Metrics` fields are the public JSON interface (``metrics.json``); their definitions
are in ``docs/architecture.md`` ("Metrics"). Times that never happen are NaN (``null`` in JSON).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.result import Result

FloatArray = NDArray[np.float64]

__all__ = ["METRIC_NAMES", "Metrics", "compute_metrics"]

BAND_FRACTION = 0.02  # the 2 % band of t_band and t_settle


@dataclass(frozen=True, slots=True)
class Metrics:
    """Metrics of one run (SI units; see the module docstring)."""

    t_reach: float  # s, first |s| <= phi on the controller's own surface
    t_reach_nominal: float  # s, first |s_nom| <= phi on the fixed nominal surface
    t_band: float  # s, first entry into the 2 % band
    t_settle: float  # s, entry into the 2 % band for good
    overshoot_pct: float  # %, steps only
    iae: float  # m s
    ise: float  # m² s
    itae: float  # m s²
    rms_after_reach: float  # m
    max_error_after_reach: float  # m
    effort: float  # N s, ∫|u| dt of the saturated command
    chattering: float  # N/s, total variation of u per second
    u_peak: float  # N
    w_peak: float  # m/s
    status: str  # ok | never_reached | diverged

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping (NaN → ``None``)."""
        out: dict[str, Any] = {}
        for k, v in asdict(self).items():
            out[k] = None if isinstance(v, float) and not math.isfinite(v) else v
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Metrics:
        """Inverse of :meth:`to_dict`."""
        kw: dict[str, Any] = {}
        for f in fields(cls):
            v = data[f.name]
            kw[f.name] = v if f.name == "status" else (math.nan if v is None else float(v))
        return cls(**kw)


METRIC_NAMES: tuple[str, ...] = tuple(f.name for f in fields(Metrics))


def _first_time(mask: NDArray[np.bool_], time: FloatArray) -> tuple[float, int]:
    idx = int(np.argmax(mask)) if mask.size else 0
    if mask.size == 0 or not mask[idx]:
        return math.nan, -1
    return float(time[idx]), idx


def compute_metrics(result: Result) -> Metrics:
    """Compute every metric of ``result`` over its valid samples.

    Examples
    --------
    >>> import fuzzysmc
    >>> sc = fuzzysmc.load_scenario("paper_case1_smc", overrides={"simulation.t_final": 20.0})
    >>> m = fuzzysmc.compute_metrics(fuzzysmc.simulate(sc))
    >>> m.status, round(m.t_reach, 1)
    ('ok', 5.0)
    """
    t = result.time
    dt = result.dt
    e = result.error
    z = result.traces["z"]
    u = result.traces["u_sat"]
    w = result.traces["w"]
    n = t.shape[0]
    phi = result.phi
    s = result.signals.get("s")
    s_nom = result.signals.get("s_nom")
    t_reach, k_reach = (math.nan, -1) if s is None else _first_time(np.abs(s) <= phi, t)
    t_reach_nom = math.nan if s_nom is None else _first_time(np.abs(s_nom) <= phi, t)[0]
    band = BAND_FRACTION * result.ref_scale
    inside = np.abs(e) <= band
    t_band = _first_time(inside, t)[0]
    outside = np.flatnonzero(~inside)
    if outside.size == 0:
        t_settle = 0.0 if n else math.nan
    elif outside[-1] == n - 1:
        t_settle = math.nan
    else:
        t_settle = float(t[outside[-1] + 1])
    if result.ref_is_step and result.ref_scale > 0.0 and n:
        direction = 1.0 if result.z_final >= result.z_start else -1.0
        over = float(np.max(direction * (z - result.z_final)))
        overshoot = 100.0 * max(0.0, over) / result.ref_scale
    else:
        overshoot = math.nan
    ae = np.abs(e)
    iae = float(np.sum(ae) * dt)
    ise = float(np.sum(e * e) * dt)
    itae = float(np.sum(t * ae) * dt)
    if k_reach >= 0:
        tail = e[k_reach:]
        rms = float(np.sqrt(np.mean(tail * tail)))
        max_err = float(np.max(np.abs(tail)))
    else:
        rms = max_err = math.nan
    effort = float(np.sum(np.abs(u)) * dt)
    chattering = float(np.sum(np.abs(np.diff(u))) / (n * dt)) if n > 1 else 0.0
    u_peak = float(np.max(np.abs(u))) if n else math.nan
    w_peak = float(np.max(np.abs(w))) if n else math.nan
    if result.status == "diverged":
        status = "diverged"
    elif k_reach < 0:
        status = "never_reached"
    else:
        status = "ok"
    return Metrics(
        t_reach=t_reach,
        t_reach_nominal=t_reach_nom,
        t_band=t_band,
        t_settle=t_settle,
        overshoot_pct=overshoot,
        iae=iae,
        ise=ise,
        itae=itae,
        rms_after_reach=rms,
        max_error_after_reach=max_err,
        effort=effort,
        chattering=chattering,
        u_peak=u_peak,
        w_peak=w_peak,
        status=status,
    )
