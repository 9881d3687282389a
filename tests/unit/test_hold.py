"""Reference shaping, offset removal, the thrust-reversal metric and the rate-aware design's
numbers, each against an independent oracle (docs/vehicles.md, "Designing for the rate it flies")."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from fuzzysmc.control.smc import SMC, NominalModel, OffsetRemoval
from fuzzysmc.design_rate import Loop, LoopError, depth_noise, estimator_noise
from fuzzysmc.estimators import KalmanCA
from fuzzysmc.metrics import thrust_reversals
from fuzzysmc.reference import Reference, RefSample
from fuzzysmc.scenario import ScenarioError, parse_scenario


@pytest.mark.parametrize(
    ("dz", "v", "a"),
    [(10.0, 0.5, 0.2), (1.0, 0.5, 0.2), (-3.0, 0.3, math.inf), (2.0, math.inf, 0.5)],
)
def test_shaped_step_respects_its_limits_and_integrates(dz: float, v: float, a: float) -> None:
    ref = Reference(
        kind="step", z_start=1.0, z_final=1.0 + dz, t_step=2.0, rate_limit=v, accel_limit=a
    )
    t = np.linspace(0.0, 60.0, 60001)
    s = ref.sample(t)
    dt = t[1] - t[0]
    assert np.all(np.abs(s.zd_dot) <= v * (1 + 1e-12))
    assert np.all(np.abs(s.zd_ddot) <= a * (1 + 1e-12) if math.isfinite(a) else True)
    assert s.z_d[0] == 1.0 and s.z_d[-1] == pytest.approx(1.0 + dz, abs=1e-12)
    # the position is the integral of the speed (trapezoid rule), an independent check
    z_int = 1.0 + np.concatenate([[0.0], np.cumsum(0.5 * (s.zd_dot[1:] + s.zd_dot[:-1]) * dt)])
    assert np.max(np.abs(z_int - s.z_d)) < 2e-3 * max(1.0, abs(dz))
    # monotone towards the target, and never past it
    assert np.all(np.sign(dz) * np.diff(s.z_d) >= -1e-12)
    vp, ta, tc, dist = ref.profile()
    assert dist == abs(dz) and vp == min(v, math.sqrt(abs(dz) * a))
    t_end = 2.0 + 2.0 * ta + tc
    assert ref.sample(t_end + 1e-9).zd_dot[0] == 0.0


def test_an_unshaped_step_is_the_step() -> None:
    t = np.linspace(-1.0, 5.0, 13)
    a, b = Reference().sample(t), Reference(rate_limit=math.inf).sample(t)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


def test_shaping_only_shapes_steps() -> None:
    with pytest.raises(ScenarioError, match=r"reference.rate_limit: shapes kind = 'step' only"):
        parse_scenario('[reference]\nkind = "sine"\nrate_limit = 0.5\n', source="t")


def _ref(z_d: float) -> RefSample:
    return RefSample(np.array([z_d]), np.zeros(1), np.zeros(1))


def test_offset_removal_integrates_inside_the_layer_only_and_clamps() -> None:
    off = OffsetRemoval(rate=10.0, bias_min=-1.0, bias_max=0.5)
    ctrl = SMC(NominalModel(), lam=1.0, k=5.0, phi=0.1, offset=off, dt=0.1)
    ctrl.reset(1)
    z, w = np.array([0.0]), np.zeros(1)
    u0, _ = ctrl.step(0.0, z, w, _ref(0.05))  # s = -0.05: inside, b += 10*0.1*0.05
    assert ctrl._bias[0] == pytest.approx(0.05)
    u1, sig = ctrl.step(0.1, z, w, _ref(0.05))
    assert u1[0] - u0[0] == pytest.approx(0.05)  # b fed forward one step later
    assert sig["u_eq"][0] == pytest.approx(0.05)
    ctrl.step(0.2, z, w, _ref(5.0))  # s = -5: outside the layer, b kept
    assert ctrl._bias[0] == pytest.approx(0.1)
    for k in range(100):  # inside, pushing up: clamped at bias_max
        ctrl.step(0.3 + 0.1 * k, z, w, _ref(0.09))
    assert ctrl._bias[0] == 0.5
    floats = SMC(NominalModel(), lam=1.0, k=5.0, phi=0.1, offset=off, dt=0.1)
    floats.reset(1, floats=True)
    uf, _ = floats.step(0.0, 0.0, 0.0, RefSample(0.05, 0.0, 0.0))  # type: ignore[arg-type]
    assert uf == u0[0] and floats._bias == ctrl_bias_after_one(off)


def ctrl_bias_after_one(off: OffsetRemoval) -> float:
    return off.initial + 10.0 * 0.1 * 0.05


def test_offset_removal_reading_errors() -> None:
    with pytest.raises(ScenarioError, match=r"controller.offset: offset removal needs kind"):
        parse_scenario('[controller]\nkind = "pid"\n[controller.offset]\nrate = 1.0\n', source="t")
    with pytest.raises(ScenarioError, match=r"controller.offset.initial: must lie in"):
        parse_scenario("[controller.offset]\nbias_max = 1.0\ninitial = 2.0\n", source="t")
    with pytest.raises(ValueError, match="OffsetRemoval.rate"):
        OffsetRemoval(rate=0.0)


def test_offset_removal_removes_a_constant_force() -> None:
    """Against a 3 N force the nominal model misses, the bias converges to it and e to 0."""
    import fuzzysmc

    text = (
        "[plant]\nmass = 50.0\ndamping = 250.0\nnet_weight = 3.0\n"
        '[reference]\nkind = "step"\nz_final = 1.0\nrate_limit = 0.2\naccel_limit = 0.1\n'
        "[controller]\nlam = 0.5\nk = 20.0\nphi = 0.2\n"
        "[controller.nominal]\nmass = 50.0\ndamping = 250.0\n"
        "[controller.offset]\nrate = 50.0\n"
        '[simulation]\ndt = 0.05\nt_final = 80.0\nsubsteps = 5\nbackend = "python"\n'
        "[disturbance]\nsigma = 0.0\nhold = 0.05\n"
    )
    sc = parse_scenario(text, source="t")
    res = fuzzysmc.simulate(sc)
    assert abs(res.traces["z"][-1] - 1.0) < 1e-3
    off = dataclasses.replace(sc, controller=dataclasses.replace(sc.controller, offset=None))
    e_without = fuzzysmc.simulate(off).traces["z"][-1] - 1.0
    # without it, the saturated law holds the force with s = phi * 3 / K: e = s / lam
    assert e_without == pytest.approx(0.2 * 3.0 / 20.0 / 0.5, rel=0.05)


def test_thrust_reversals_count_sign_changes_through_zero() -> None:
    rng = np.random.default_rng(5)
    u = rng.normal(0.0, 1.0, 5000)
    u[rng.random(5000) < 0.3] = 0.0
    naive, last = 0, 0.0  # a plain loop as the oracle
    for x in u:
        if x != 0.0:
            naive += last != 0.0 and (x > 0.0) != (last > 0.0)
            last = x
    assert thrust_reversals(u, 0.01) == pytest.approx(60.0 * naive / 50.0)
    # the same motion sampled 5 times faster: the same count per minute
    slow = np.repeat([5.0, -5.0, 0.0, 5.0], 100)
    fast = np.repeat([5.0, -5.0, 0.0, 5.0], 500)
    assert thrust_reversals(slow, 0.05) == thrust_reversals(fast, 0.01) == 2.0 * 60.0 / 20.0


def test_estimator_noise_matches_the_kalman_filter_it_describes() -> None:
    """The Riccati fixed point against the filter itself on a stationary noisy depth."""
    loop = Loop(rate=20.0, sensor_rate=10.0, delay=0.15, estimator="kalman", quantisation=0.0)
    est = KalmanCA(loop.sensor_period, noise_std=loop.noise_std, jerk_psd=loop.jerk_psd)
    n_runs, n = 300, 200
    est.reset(n_runs)
    rng = np.random.default_rng(11)
    fresh = np.ones(n_runs, dtype=bool)
    w_hat = z_hat = np.zeros(n_runs)
    for _ in range(n):
        y = 5.0 + loop.noise_std * rng.standard_normal(n_runs)
        out = est.update(y, fresh, np.zeros(n_runs))
        z_hat, w_hat = out[0], out[1]
    assert np.std(w_hat) == pytest.approx(estimator_noise(loop), rel=0.15)
    assert np.std(z_hat - 5.0) == pytest.approx(depth_noise(loop), rel=0.15)


def test_loop_errors_name_the_flag() -> None:
    with pytest.raises(LoopError, match="--sensor-rate"):
        Loop(rate=20.0, sensor_rate=7.0)
    with pytest.raises(LoopError, match="--estimator"):
        Loop(estimator="levant")
    with pytest.raises(LoopError, match="--delay"):
        Loop(delay=-1.0)
    assert Loop(rate=20.0, sensor_rate=10.0, delay=0.15).effective_delay == pytest.approx(0.225)


def test_estimator_noise_matches_the_model_filter_it_describes() -> None:
    """The model-driven filter (no damping, no command: the design's linearisation at a hold)
    against its Riccati fixed point, as for kalman."""
    from fuzzysmc.estimators import ModelKalman

    loop = Loop(rate=10.0, sensor_rate=10.0, estimator="model", noise_std=0.08, quantisation=0.0)
    est = ModelKalman(loop.sensor_period, NominalModel(mass=11.0, damping=0.0),
                      accel_psd=loop.accel_psd, bias_psd=loop.bias_psd,
                      noise_std=loop.noise_std)  # fmt: skip
    n_runs, n = 300, 300
    est.reset(n_runs)
    rng = np.random.default_rng(12)
    fresh = np.ones(n_runs, dtype=bool)
    w_hat = z_hat = np.zeros(n_runs)
    for _ in range(n):
        y = 5.0 + loop.noise_std * rng.standard_normal(n_runs)
        z_hat, w_hat = est.update(y, fresh, np.zeros(n_runs))[:2]
    assert np.std(w_hat) == pytest.approx(estimator_noise(loop), rel=0.15)
    assert np.std(z_hat - 5.0) == pytest.approx(depth_noise(loop), rel=0.15)
    # it leans on the model: a third of the constant-acceleration filter's rate noise here
    assert estimator_noise(loop) < 0.5 * estimator_noise(
        dataclasses.replace(loop, estimator="kalman")
    )
