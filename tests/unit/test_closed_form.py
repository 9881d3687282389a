"""Closed-form checks of the closed loop: reaching time, sliding decay, RK4 order."""

from __future__ import annotations

import math

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc.simulate import RunSpec, Timing, simulate_runs
from tests.conftest import ConstantThrust


def _step_scenario(
    error: str, z0: float, z_final: float, k: float, dt: float, t_final: float
) -> fuzzysmc.Scenario:
    return fuzzysmc.load_scenario(
        "paper_case1_smc",
        overrides={
            "disturbance.sigma": 0.0,
            "plant.z0": z0,
            "reference.z_start": z0,
            "reference.z_final": z_final,
            "controller.error": error,
            "controller.k": k,
            "simulation.dt": dt,
            "simulation.substeps": max(1, int(round(dt / 0.001))),
            "simulation.t_final": t_final,
        },
    )


LAM, PHI, MASS = 0.2, 0.01, 50.0


@pytest.mark.parametrize("error", ["z_minus_zd", "zd_minus_z"])
@pytest.mark.parametrize(("z0", "z_final"), [(0.0, 10.0), (10.0, 0.0), (5.0, 25.0)])
@pytest.mark.parametrize("k", [20.0, 40.0])
def test_reaching_time_closed_form(error: str, z0: float, z_final: float, k: float) -> None:
    """d = 0, exact model: m s' = -K sat(s/φ) ⇒ t_r = (λ|Δz| - φ) m / K, up to the ZOH error.

    Holding u_eq over a control period leaves an error in m s' of about (2 c |w| - m λ)|w'| τ at τ
    into the period (the cancellation uses the speed at its start). Integrated over the reaching phase
    that delays the reach by about dt c w_r² / (2K), w_r the speed at reaching, plus sampling (two
    samples): the error is first order in dt and bounded by that estimate.
    """
    dz = abs(z_final - z0)
    t_r = (LAM * dz - PHI) * MASS / k
    errs = []
    for dt in (0.01, 0.002):
        sc = _step_scenario(error, z0, z_final, k, dt, t_r + 0.5)
        res = fuzzysmc.simulate(sc, backend="python")
        met = fuzzysmc.compute_metrics(res)
        errs.append(met.t_reach - t_r)
        bound = dt * (2.0 + 250.0 * met.w_peak**2 / (2.0 * k))
        assert 0.0 <= errs[-1] <= bound, (dt, met.t_reach, t_r, bound)
    assert 0.1 < errs[1] / errs[0] < 0.3, errs  # first order: 0.2 expected


@pytest.mark.parametrize("error", ["z_minus_zd", "zd_minus_z"])
@pytest.mark.parametrize(("z0", "z_final"), [(0.0, 10.0), (10.0, 0.0)])
def test_sliding_decay_is_exponential(error: str, z0: float, z_final: float) -> None:
    """On the surface s ≈ 0 (|s| ≤ φ), so e' = -λ e up to φ: |e - e_r exp(-λ(t - t_r))| ≤ φ/λ."""
    sc = _step_scenario(error, z0, z_final, 20.0, 0.01, 30.0)
    res = fuzzysmc.simulate(sc, backend="python")
    met = fuzzysmc.compute_metrics(res)
    k_r = int(np.argmax(res.time >= met.t_reach))
    e = res.error[k_r:] * (1.0 if error == "z_minus_zd" else -1.0)
    t = res.time[k_r:] - res.time[k_r]
    predicted = e[0] * np.exp(-LAM * t)
    assert np.max(np.abs(e - predicted)) <= PHI / LAM + 1e-6
    assert abs(res.error[-1]) < 0.03 * abs(z_final - z0)  # the decay really happened


def _tanh_solution(u: float, c: float, m: float, t: float) -> tuple[float, float]:
    """m w' = u - c w|w|, w(0) = 0, u > 0: w = v tanh(t/τ), z = v τ ln cosh(t/τ)."""
    v = math.sqrt(u / c)
    tau = m / math.sqrt(u * c)
    return v * tau * math.log(math.cosh(t / tau)), v * math.tanh(t / tau)


def test_rk4_fourth_order() -> None:
    """Global error of RK4 falls by ≈ 16 when the step halves (quadratic-damping closed form)."""
    u, c, m, t_final = 200.0, 250.0, 50.0, 2.0
    plant = fuzzysmc.DepthPlant(mass=m, damping=c)
    run = RunSpec(
        plant=plant,
        actuator=fuzzysmc.Actuator(),
        disturbance=fuzzysmc.Disturbance(sigma=0.0, hold=0.1),
        reference=fuzzysmc.Reference(),
        seed=0,
    )
    z_true, w_true = _tanh_solution(u, c, m, t_final)
    errors = []
    for substeps in (1, 2, 4):
        timing = Timing(dt=0.1, t_final=t_final + 0.1, substeps=substeps)
        res = simulate_runs(ConstantThrust(u), [run], timing)[0]
        # the sample at t_final is the state after integrating up to t_final
        idx = int(round(t_final / 0.1))
        errors.append(abs(res.z[idx] - z_true) + abs(res.w[idx] - w_true))
    r1, r2 = errors[0] / errors[1], errors[1] / errors[2]
    assert 12.0 < r1 < 20.0, errors
    assert 12.0 < r2 < 20.0, errors


def test_zero_order_hold_lag_matches_exponential() -> None:
    """A first-order lag driven by a held step reaches 1 - exp(-t/τ) of it."""
    tau, u = 0.5, 100.0
    run = RunSpec(
        plant=fuzzysmc.DepthPlant(mass=1e9, damping=0.0),
        actuator=fuzzysmc.Actuator(tau=tau),
        disturbance=fuzzysmc.Disturbance(sigma=0.0),
        reference=fuzzysmc.Reference(),
        seed=0,
    )
    res = simulate_runs(ConstantThrust(u), [run], Timing(dt=0.01, t_final=3.0, substeps=10))[0]
    expected = u * (1.0 - np.exp(-res.time / tau))
    np.testing.assert_allclose(res.u_applied, expected, rtol=1e-9, atol=1e-9)
