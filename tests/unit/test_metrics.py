"""Metrics on hand-built Results whose values are known in closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzysmc.metrics import METRIC_NAMES, Metrics, compute_metrics
from fuzzysmc.result import TRACE_NAMES, Result


def _result(
    z: np.ndarray,
    *,
    dt: float = 0.1,
    s: np.ndarray | None = None,
    u: np.ndarray | None = None,
    status: str = "ok",
) -> Result:
    n = z.shape[0]
    traces = {name: np.zeros(n) for name in TRACE_NAMES}
    traces["z"] = z
    traces["z_d"] = np.full(n, 10.0)
    if u is not None:
        traces["u_sat"] = u
    signals = {} if s is None else {"s": s, "s_nom": s}
    return Result(
        time=np.arange(n) * dt,
        traces=traces,
        signals=signals,
        status=status,  # type: ignore[arg-type]
        dt=dt,
        phi=0.01,
        ref_scale=10.0,
        ref_is_step=True,
        z_final=10.0,
        z_start=0.0,
    )


def test_linear_approach_metrics() -> None:
    # z rises 0 → 10 linearly over 10 samples then stays: e = z - 10
    z = np.concatenate([np.linspace(0.0, 10.0, 11), np.full(9, 10.0)])
    res = _result(z)
    m = compute_metrics(res)
    e = np.abs(z - 10.0)
    assert m.iae == pytest.approx(e.sum() * 0.1)
    assert m.ise == pytest.approx((e**2).sum() * 0.1)
    assert m.itae == pytest.approx((np.arange(20) * 0.1 * e).sum() * 0.1)
    # first sample within 0.2 m of 10: z = 10 at index 10 (z = 9 at index 9 is outside)
    assert m.t_band == pytest.approx(1.0)
    assert m.t_settle == pytest.approx(1.0)
    assert m.overshoot_pct == 0.0
    # no sliding surface (no ``s`` logged): the reaching metrics do not apply, the band decides
    assert math.isnan(m.t_reach) and m.status == "ok"


def test_overshoot_and_settle() -> None:
    z = np.array([0.0, 5.0, 11.0, 10.5, 9.9, 10.0, 10.0])
    m = compute_metrics(_result(z))
    assert m.overshoot_pct == pytest.approx(10.0)
    assert m.t_band == pytest.approx(0.4)  # 9.9 is inside the ±0.2 m band; 10.5 is not
    assert m.t_settle == pytest.approx(0.4)


def test_never_settles_and_reach_metrics() -> None:
    z = np.array([0.0, 5.0, 9.0, 9.5, 9.0])
    s = np.array([-2.0, -1.0, 0.005, 0.001, 0.02])
    u = np.array([0.0, 10.0, -10.0, -10.0, 0.0])
    m = compute_metrics(_result(z, s=s, u=u))
    assert math.isnan(m.t_settle)
    assert m.t_reach == pytest.approx(0.2)
    tail = z[2:] - 10.0
    assert m.rms_after_reach == pytest.approx(float(np.sqrt(np.mean(tail**2))))
    assert m.max_error_after_reach == pytest.approx(1.0)
    assert m.chattering == pytest.approx((10 + 20 + 0 + 10) / (5 * 0.1))
    assert m.effort == pytest.approx(30.0 * 0.1)
    assert m.u_peak == 10.0
    assert m.status == "ok"


def test_diverged_status_and_json_roundtrip() -> None:
    m = compute_metrics(_result(np.array([0.0, 1.0]), status="diverged"))
    assert m.status == "diverged"
    d = m.to_dict()
    assert set(d) == set(METRIC_NAMES)
    assert d["t_settle"] is None
    back = Metrics.from_dict(d)
    assert back.status == "diverged" and math.isnan(back.t_settle) and back.iae == m.iae
