"""The incremental C estimator (``fsmc_sim_est_step``, :class:`fuzzysmc.native.EstimatorState`,
what the MAVLink bridge steps when the vehicle sends no heave rate) against two oracles:

* the Python estimators (:mod:`fuzzysmc.estimators`, an independent implementation) on the same
  readings, fresh flags and commands, non-finite values included (docs/architecture.md,
  "Non-finite values": a NaN first reading, a fresh NaN sample, a NaN command for the model
  filter, an infinite reading): 1e-9 relative, NaN where Python has NaN;
* the C batch's own estimator (``fsmc_sim_batch`` with a sensor): replaying its held readings and
  saturated commands gives its ``z_hat`` and ``w_hat`` traces bit for bit.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc.build import build_estimator
from fuzzysmc.cstructs import estimator_config
from fuzzysmc.mavlink import RateEstimator
from fuzzysmc.native import EstimatorState, load_library
from fuzzysmc.plan import run_spec
from fuzzysmc.scenario import EstimatorSpec
from tests.c_runtime import requires_c_runtime

pytestmark = requires_c_runtime()

RTOL = 1e-9
DT = 0.05
N = 600
KINDS = ["difference", "levant", "kalman", "model"]
# signal of the Python estimator -> output of fsmc_est_out_t
NAMES = {"est_innovation": "innovation", "est_nis": "nis", "est_w_std": "w_std"}
X2 = {"kalman": "est_accel", "model": "est_bias"}


def _inputs() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Readings (m, 1 mm quantised, held between samples every 2 periods), fresh flags and the
    previous period's command (N), with the non-finite cases of the module docstring."""
    rng = np.random.default_rng(7)
    t = np.arange(N) * DT
    z = 5.0 * (1.0 - np.exp(-0.1 * t)) + 0.02 * np.sin(1.3 * t) + 0.003 * rng.standard_normal(N)
    fresh = np.arange(N) % 2 == 0
    y = np.round(z * 1000.0) / 1000.0
    for k in range(1, N):  # held between samples
        if not fresh[k]:
            y[k] = y[k - 1]
    u = 40.0 * np.cos(0.2 * t) + 5.0 * rng.standard_normal(N)
    u[0] = 0.0
    y[0:3] = math.nan  # not initialised yet: waits for a finite reading (fresh or not)
    y[100] = math.nan  # a fresh NaN sample: dropped
    y[101] = math.nan  # held NaN
    y[250] = math.inf  # fresh infinite sample
    u[300] = math.nan  # the model filter takes it as 0
    return y, fresh, u


def _spec(kind: str) -> EstimatorSpec:
    spec = EstimatorSpec(kind=kind)  # type: ignore[arg-type]
    if kind in ("kalman", "model"):
        spec = dataclasses.replace(spec, noise_std=0.003)
    if kind == "levant":
        spec = dataclasses.replace(spec, lipschitz=2.0)
    return spec


def _close(a: np.ndarray, b: np.ndarray) -> float:
    if not np.array_equal(np.isnan(a), np.isnan(b)):
        return math.inf
    ok = np.isfinite(b)
    if not ok.any():
        return 0.0
    scale = max(float(np.max(np.abs(b[ok]))), 1e-300)
    return float(np.max(np.abs(a[ok] - b[ok]))) / scale


@pytest.mark.parametrize("kind", KINDS)
def test_the_incremental_c_estimator_equals_the_python_one(kind: str) -> None:
    sc = fuzzysmc.load_scenario("paper_case1_smc")
    spec = _spec(kind)
    y, fresh, u = _inputs()
    py = build_estimator(spec, sc.sensor, sc.controller.nominal, DT)
    assert py is not None
    py.reset(1)
    cfg = estimator_config(spec, sc.controller, [run_spec(sc)])
    assert cfg is not None
    c = EstimatorState(cfg, DT)
    assert c.kind == kind
    out_py: dict[str, list[float]] = {}
    out_c: dict[str, list[float]] = {}
    codes = []
    for k in range(N):
        z_hat, w_hat, sig = py.update(y[k : k + 1], fresh[k : k + 1], u[k : k + 1])
        for name, v in {"z_hat": z_hat, "w_hat": w_hat, **sig}.items():
            out_py.setdefault(name, []).append(float(v[0]))
        o, code = c.step(float(y[k]), bool(fresh[k]), float(u[k]))
        codes.append(code)
        for name, v in o.items():
            out_c.setdefault(name, []).append(v)
    names = {"z_hat": "z_hat", "w_hat": "w_hat", **NAMES}
    if kind in X2:
        names[X2[kind]] = "x2"
    assert set(out_py) <= set(names), set(out_py) - set(names)
    for py_name in out_py:
        err = _close(np.array(out_c[names[py_name]]), np.array(out_py[py_name]))
        assert err <= RTOL, f"{kind}: {py_name}: relative difference {err:.3e}"
    assert np.isnan(out_c["z_hat"][:3]).all()  # waited for the first finite reading
    assert np.isfinite(out_c["w_hat"][3:]).all()  # the NaN and inf samples were dropped
    nonfinite = load_library().enums["fsmc_status_t"]["err_nonfinite"]
    assert {k for k, code in enumerate(codes) if code == nonfinite} >= {0, 1, 2, 100, 250}


@pytest.mark.parametrize("kind", KINDS)
def test_the_incremental_c_estimator_replays_the_batch_bit_for_bit(kind: str) -> None:
    sc = fuzzysmc.load_scenario("suite_sensor_10hz", overrides={"simulation.t_final": 10.0})
    sc = dataclasses.replace(sc, estimator=_spec(kind))
    res = fuzzysmc.simulate(sc, backend="c")
    assert res.meta["backend"] == "c"
    dt = sc.simulation.dt
    assert sc.sensor is not None
    dec = round(1.0 / (sc.sensor.rate * dt))
    y, u_s = res.traces["z_meas"], res.traces["u_sat"]
    est = RateEstimator(sc, dt)  # the bridge's: the C runtime's by default
    assert est.backend == "c" and est.kind == kind
    for k in range(res.n):
        z_hat, w_hat = est.update(float(y[k]), k % dec == 0, float(u_s[k - 1]) if k else 0.0)
        assert z_hat == res.traces["z_hat"][k] and w_hat == res.traces["w_hat"][k], (k, kind)


def test_a_rejected_configuration_and_no_estimator() -> None:
    sc = fuzzysmc.load_scenario("paper_case1_smc")
    cfg = estimator_config(_spec("kalman"), sc.controller, [run_spec(sc)])
    assert cfg is not None
    with pytest.raises(ValueError, match="fsmc_sim_est_init"):
        EstimatorState({**cfg, "jerk_psd": -1.0}, DT)
    with pytest.raises(ValueError, match="fsmc_sim_est_init"):
        EstimatorState({"kind": "none"}, DT)
    with pytest.raises(ValueError, match="fsmc_sim_est_init"):
        EstimatorState(cfg, 0.0)  # dt replaces the configuration's
    # without an [estimator] the bridge differentiates the samples (on both backends)
    for backend in ("c", "python"):
        est = RateEstimator(sc, DT, backend=backend)  # type: ignore[arg-type]
        assert est.kind == "difference"
        assert est.update(1.0, True, 0.0) == (1.0, 0.0)
        assert est.update(1.0, False, 0.0) == (1.0, 0.0)
        assert est.update(1.1, True, 0.0) == pytest.approx((1.1, 0.1 / (2 * DT)))
