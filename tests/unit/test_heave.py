"""The general heave model: closed-form step responses and the simulator contract's arithmetic."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzysmc.plants.depth import heave_acceleration
from fuzzysmc.plants.heave import (
    HeaveParams,
    acceleration_source,
    compile_function,
    derivatives,
    rk4_step,
    simulate_zoh,
)


def test_linear_damping_step_response_closed_form() -> None:
    """M w' = F - d_l w + (W - B): w = w_inf (1 - exp(-t/T)), z = w_inf (t - T (1 - exp(-t/T)))."""
    mass, d_l, wb, u = 32.18, 33.0, -2.3, 40.0
    t = np.arange(0.0, 10.0, 0.1)
    _, w = simulate_zoh(t, np.full(t.size, u), (0.0, 0.0), HeaveParams(mass, d_l, 0.0, wb), 10)
    z = simulate_zoh(t, np.full(t.size, u), (0.0, 0.0), HeaveParams(mass, d_l, 0.0, wb), 10)[0]
    w_inf, tc = (u + wb) / d_l, mass / d_l
    assert w == pytest.approx(w_inf * (1 - np.exp(-t / tc)), abs=1e-9)
    assert z == pytest.approx(w_inf * (t - tc * (1 - np.exp(-t / tc))), abs=1e-9)


def test_quadratic_damping_step_response_closed_form() -> None:
    """M w' = F - d_q w²  from rest: w = w_inf tanh(t/T), z = w_inf T ln cosh(t/T), T = M/sqrt(F d_q)."""
    mass, d_q, u = 50.0, 250.0, 400.0
    t = np.arange(0.0, 5.0, 0.05)
    z, w = simulate_zoh(t, np.full(t.size, u), (0.0, 0.0), HeaveParams(mass, 0.0, d_q), 20)
    w_inf, tc = math.sqrt(u / d_q), mass / math.sqrt(u * d_q)
    assert w == pytest.approx(w_inf * np.tanh(t / tc), abs=1e-8)  # RK4, h = T/63
    assert z == pytest.approx(w_inf * tc * np.log(np.cosh(t / tc)), abs=1e-8)


def test_paper_model_is_bitwise_the_contract() -> None:
    """With d_l = 0 and W - B = 0 the acceleration is bit-for-bit (u - c w|w| - d)/m."""
    rng = np.random.default_rng(3)
    w, u, d = rng.normal(size=(3, 1000)) * np.array([[2.0], [300.0], [20.0]])
    m, c = np.full(1000, 50.0), np.full(1000, 250.0)
    got = derivatives(0.0, (np.zeros(1000), w), u, d, HeaveParams(m, 0.0, c, 0.0))[1]
    assert np.array_equal(got, heave_acceleration(w, u, d, m, c))


def test_lag_state_follows_its_input() -> None:
    """u_a' = (u - u_a)/tau: u_a(t) = u (1 - exp(-t/tau)) (the model sees u_a, not u)."""
    p = HeaveParams(10.0, 5.0, 0.0, 0.0, inv_tau=1.0 / 0.2)
    x: tuple[float, ...] = (0.0, 0.0, 0.0)
    for k in range(100):
        x = tuple(float(v) for v in rk4_step(k * 0.01, x, 0.01, 7.0, 0.0, p))
    assert x[2] == pytest.approx(7.0 * (1 - math.exp(-1.0 / 0.2)), rel=1e-8)
    assert len(derivatives(0.0, (0.0, 0.0), 1.0, 0.0, p)) == 2


def test_time_varying_disturbance_is_evaluated_at_stage_times() -> None:
    """A disturbance d(t) = -M a t (ramp): w = a t²/2 exactly (RK4 is exact for polynomials <= 3)."""
    p = HeaveParams(2.0)
    x: tuple[float, ...] = (0.0, 0.0)
    for k in range(10):
        x = tuple(float(v) for v in rk4_step(0.1 * k, x, 0.1, 0.0, lambda t: -2.0 * 3.0 * t, p))
    assert x[1] == pytest.approx(3.0 * 1.0**2 / 2, rel=1e-12)
    assert x[0] == pytest.approx(3.0 * 1.0**3 / 6, rel=1e-12)


def test_float_form_of_the_acceleration_is_the_same_bits() -> None:
    """The plain-float form of acceleration_source (|w| without a call) equals the abs form for
    signed zeros, infinities, NaN and ordinary values, in every combination with u and d."""

    def fn(floats: bool) -> object:
        expr = acceleration_source("w", "u", "d", "m", "c", "dl", "nw", floats)
        return compile_function(["def a(w, u, d, m, c, dl, nw):", f"    return {expr}"], "a")

    by_abs, by_cond = fn(False), fn(True)
    vals = [0.0, -0.0, 0.37, -0.37, 1e200, -1e200, math.inf, -math.inf, math.nan]
    for w in vals:
        for u in (0.0, -0.0, 12.5):
            for d in (0.0, -0.0, 3.0):
                a = by_abs(w, u, d, 50.0, 250.0, 3.0, 0.5)  # type: ignore[operator]
                b = by_cond(w, u, d, 50.0, 250.0, 3.0, 0.5)  # type: ignore[operator]
                assert math.copysign(1.0, a) == math.copysign(1.0, b) or math.isnan(a)
                assert a == b or (math.isnan(a) and math.isnan(b))
