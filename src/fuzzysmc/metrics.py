"""Performance metrics: pure functions of a :class:`~fuzzysmc.result.Result`.

The names of :class:`Metrics` fields are the public JSON interface (``metrics.json``); their definitions
are in ``docs/architecture.md`` ("Metrics"). Times that never happen are NaN (``null`` in JSON).

A controller has a sliding surface when its run logs the signal ``s`` (:func:`has_sliding_surface`:
every kind but the PID). The reaching metrics (``t_reach``, ``t_reach_nominal``, ``rms_after_reach``,
``max_error_after_reach``) are defined on that surface and are NaN without one, which then means
"not applicable", not "never reached"; :func:`run_status` is the one rule for ``status``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.result import Result

FloatArray = NDArray[np.float64]

__all__ = [
    "METRIC_INFO",
    "METRIC_LABELS",
    "METRIC_NAMES",
    "METRIC_TABLE",
    "METRIC_UNITS",
    "REACH_METRICS",
    "STATUSES",
    "MetricInfo",
    "Metrics",
    "compute_metrics",
    "has_sliding_surface",
    "key_metrics",
    "run_status",
    "thrust_reversals",
]

BAND_FRACTION = 0.02  # the 2 % band of t_band and t_settle

#: Values of :attr:`Metrics.status`: ``ok``; ``never_reached`` (a controller with a sliding surface
#: never reached it, ``|s| <= phi``); ``never_in_band`` (a controller without one never entered the
#: 2 % band of the set point); ``diverged``.
STATUSES: tuple[str, ...] = ("ok", "never_reached", "never_in_band", "diverged")

#: The metrics defined on the controller's sliding surface: NaN, meaning "not applicable", for a
#: controller without one.
REACH_METRICS: tuple[str, ...] = (
    "t_reach",
    "t_reach_nominal",
    "rms_after_reach",
    "max_error_after_reach",
)


@dataclass(frozen=True, slots=True)
class MetricInfo:
    """One metric: its name (a :class:`Metrics` field, a field of the C ``fsmc_sim_metrics_t``
    and a JSON key), SI unit, column header, which direction is better (``"lower"``, or
    ``"none"`` for a metric that only describes the run) and the printed tables that show it
    (``views``: ``"study"``, the reproduction study's summary tables; ``"montecarlo"``, the Monte
    Carlo tables and figures)."""

    name: str
    unit: str
    label: str
    better: Literal["lower", "none"]
    views: tuple[str, ...] = ()


_BOTH = ("study", "montecarlo")
#: Every metric, in the order of :class:`Metrics` (``status``, a string, is not in it).
METRIC_TABLE: tuple[MetricInfo, ...] = (
    MetricInfo("t_reach", "s", "t_reach (s)", "lower", _BOTH),
    MetricInfo("t_reach_nominal", "s", "t_reach,nom (s)", "lower", ("study",)),
    MetricInfo("t_band", "s", "t_band (s)", "lower", ("study",)),
    MetricInfo("t_settle", "s", "t_settle (s)", "lower", _BOTH),
    MetricInfo("overshoot_pct", "%", "overshoot (%)", "lower", _BOTH),
    MetricInfo("iae", "m s", "IAE (m s)", "lower", _BOTH),
    MetricInfo("ise", "m² s", "ISE (m² s)", "lower"),
    MetricInfo("itae", "m s²", "ITAE (m s²)", "lower"),
    MetricInfo("rms_after_reach", "m", "RMS e after reach (m)", "lower", _BOTH),
    MetricInfo("max_error_after_reach", "m", "max |e| after reach (m)", "lower"),
    MetricInfo("effort", "N s", "effort (N s)", "lower", _BOTH),
    MetricInfo("chattering", "N/s", "chattering (N/s)", "lower", _BOTH),
    MetricInfo("reversals", "1/min", "reversals (1/min)", "lower"),
    MetricInfo("u_peak", "N", "u_peak (N)", "lower", _BOTH),
    MetricInfo("w_peak", "m/s", "w_peak (m/s)", "none"),
)
#: Name -> :class:`MetricInfo`.
METRIC_INFO: dict[str, MetricInfo] = {m.name: m for m in METRIC_TABLE}
#: Column headers with units, by metric name.
METRIC_LABELS: dict[str, str] = {m.name: m.label for m in METRIC_TABLE}
#: SI units, by metric name.
METRIC_UNITS: dict[str, str] = {m.name: m.unit for m in METRIC_TABLE}


def key_metrics(view: str) -> tuple[str, ...]:
    """The metrics a printed table ``view`` shows, in table order (see :class:`MetricInfo`).

    Examples
    --------
    >>> key_metrics("montecarlo")[:3]
    ('t_reach', 't_settle', 'overshoot_pct')
    """
    return tuple(m.name for m in METRIC_TABLE if view in m.views)


@dataclass(frozen=True, slots=True)
class Metrics:
    """Metrics of one run: the fields of :data:`METRIC_TABLE` (units, meaning) and ``status``."""

    t_reach: float
    t_reach_nominal: float
    t_band: float
    t_settle: float
    overshoot_pct: float
    iae: float
    ise: float
    itae: float
    rms_after_reach: float
    max_error_after_reach: float
    effort: float
    chattering: float
    reversals: float
    u_peak: float
    w_peak: float
    status: str  # one of STATUSES (run_status)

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
            v = data[f.name] if f.name == "status" else data.get(f.name)  # older files: NaN
            kw[f.name] = v if f.name == "status" else (math.nan if v is None else float(v))
        return cls(**kw)


#: The metrics' names, :class:`Metrics` field order (``status`` last).
METRIC_NAMES: tuple[str, ...] = (*(m.name for m in METRIC_TABLE), "status")
if tuple(f.name for f in fields(Metrics)) != METRIC_NAMES:  # pragma: no cover - stated twice
    raise ImportError(f"Metrics fields differ from METRIC_TABLE: {METRIC_NAMES}")


def _first_time(mask: NDArray[np.bool_], time: FloatArray) -> tuple[float, int]:
    idx = int(np.argmax(mask)) if mask.size else 0
    if mask.size == 0 or not mask[idx]:
        return math.nan, -1
    return float(time[idx]), idx


def has_sliding_surface(result: Result) -> bool:
    """Whether the run's controller has a sliding surface: it logs ``s`` (every kind but the PID;
    the signals of each kind are stated by the runtime's ``sim_signals.c`` and the Python
    controllers, and tested against each other)."""
    return "s" in result.signals


def run_status(*, diverged: bool, has_surface: bool, t_reach: float, t_band: float) -> str:
    """The status of a run (the one rule, for both backends; values :data:`STATUSES`).

    ``"diverged"`` if the run diverged; otherwise a controller with a sliding surface is ``"ok"``
    once it reaches it (``t_reach`` finite) and ``"never_reached"`` if not, and a controller without
    one (a PID) is ``"ok"`` once the depth enters the 2 % band of the set point (``t_band`` finite)
    and ``"never_in_band"`` if not.

    Examples
    --------
    >>> run_status(diverged=False, has_surface=False, t_reach=float("nan"), t_band=7.5)
    'ok'
    >>> run_status(diverged=False, has_surface=True, t_reach=float("nan"), t_band=7.5)
    'never_reached'
    """
    if diverged:
        return "diverged"
    if has_surface:
        return "ok" if math.isfinite(t_reach) else "never_reached"
    return "ok" if math.isfinite(t_band) else "never_in_band"


def thrust_reversals(thrust: FloatArray, dt: float) -> float:
    """Reversals of the produced thrust per minute (1/min): the samples whose sign (zeros, the
    dead-band, skipped) differs from the last non-zero one, over the duration ``n dt`` of the
    samples (NaN without samples). Each is one reversal of the propeller through its dead-band,
    what wears an ESC; the count per minute does not depend on the control rate.

    Examples
    --------
    >>> import numpy as np
    >>> thrust_reversals(np.array([0.0, 2.0, 0.0, -1.0, -3.0, 0.0, 4.0, 1.0, 0.0, 0.0]), 6.0)
    2.0
    """
    n = thrust.shape[0]
    if n == 0:
        return math.nan
    sgn = np.sign(thrust[np.isfinite(thrust)])
    nz = sgn[sgn != 0.0]
    count = int(np.count_nonzero(nz[1:] != nz[:-1]))
    return float(60.0 * count / (n * dt))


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
    # the produced thrust; a result without that trace has no thruster model: u_sat
    reversals = thrust_reversals(result.traces.get("u_applied", u), dt)
    chattering = float(np.sum(np.abs(np.diff(u))) / (n * dt)) if n > 1 else 0.0
    u_peak = float(np.max(np.abs(u))) if n else math.nan
    w_peak = float(np.max(np.abs(w))) if n else math.nan
    status = run_status(
        diverged=result.status == "diverged",
        has_surface=has_sliding_surface(result),
        t_reach=t_reach,
        t_band=t_band,
    )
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
        reversals=reversals,
        u_peak=u_peak,
        w_peak=w_peak,
        status=status,
    )
