"""ArduSub SITL's simulated thruster (``ardusub_sitl``) and the bridge's map through a curve."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzysmc.mavlink.mapping import allocate, thrust_to_z, z_to_thrust
from fuzzysmc.vehicles import load_vehicle
from fuzzysmc.vehicles.curve import ardusub_sitl, t200


def _sitl_thrust(pwm: float) -> float:
    """SIM_Submarine.cpp's thruster, written out again: 51.48 N c|c| outside 1475..1525 us."""
    if 1475 <= pwm <= 1525 or not 1000 < pwm < 2000:
        return 0.0
    c = (pwm - 1500) / 400
    return 51.48 * c * abs(c)


@pytest.mark.parametrize("pwm", [1100, 1300, 1474, 1475, 1500, 1525, 1526, 1600, 1750, 1900])
def test_curve_is_sitls_thruster_at_every_microsecond(pwm: int) -> None:
    assert float(ardusub_sitl().thrust_pwm(pwm, 16.0)) == pytest.approx(_sitl_thrust(pwm))


def test_curve_ignores_the_voltage() -> None:
    c = ardusub_sitl()
    assert float(c.thrust_pwm(1700, 10.0)) == float(c.thrust_pwm(1700, 20.0))


def test_dead_zone_of_the_sitl_curve_and_the_t200() -> None:
    c_lo, c_hi, t_lo, t_hi = ardusub_sitl().dead_zone(16.0)
    assert (c_lo, c_hi) == (-25 / 400, 25 / 400)
    assert t_hi == pytest.approx(_sitl_thrust(1526)) and t_lo == pytest.approx(-t_hi)
    lo, hi, tl, th = t200().dead_zone(16.0)
    assert lo < 0.0 < hi and tl < 0.0 < th
    assert float(t200().thrust_at(hi, 16.0)) == 0.0 and float(t200().thrust_at(lo, 16.0)) == 0.0


def test_vehicle_file_matches_the_simulator() -> None:
    v = load_vehicle("ardusub_sitl")
    assert v.curve == "ardusub_sitl" and v.n_thrusters == 4
    assert v.thrust_limits == pytest.approx((-4 * 51.48, 4 * 51.48))
    # the steady heave rate through quadratic thrust and drag: w = c sqrt(4 T / d_q), 1.728 c m/s
    assert np.sqrt(4 * 51.48 / v.d_q) == pytest.approx(1.728, abs=0.002)


def test_exact_inverse_through_the_curve_under_the_pilot_gain() -> None:
    v = load_vehicle("ardusub_sitl")
    for u in (2.0, 10.0, 30.0, -20.0):
        cmd = thrust_to_z(v, u, 0.5, 16.0, 0.0)
        assert cmd.thrust == pytest.approx(u, rel=0.05)
        assert not cmd.saturated
    full = thrust_to_z(v, 1000.0, 0.5, 16.0, 0.0)  # a quarter of full thrust at c = 0.5
    assert full.saturated and full.thrust == pytest.approx(4 * 51.48 / 4)
    assert z_to_thrust(v, 0, 0.5, 16.0) == pytest.approx(51.48)


def test_rest_keeps_small_opposite_requests_on_the_holding_side() -> None:
    v = load_vehicle("ardusub_sitl")
    edge = 25 / 400
    t_edge = 4 * _sitl_thrust(1526)  # the smallest thrust either way (N, all four)
    # without rest a small upward request jumps to the other edge of the dead zone (1475 us) ...
    assert allocate(v, -0.3, 16.0, 0.0) < -edge + 1e-9
    # ... with rest = +1 (down) it stays at the down edge: no thrust either way
    assert allocate(v, -0.3, 16.0, 0.0, rest=1) == pytest.approx(edge)
    # a request beyond the smallest upward thrust still gets it
    assert allocate(v, -1.5 * t_edge, 16.0, 0.0, rest=1) < -edge
    # requests on the rest side are the exact inverse either way
    assert allocate(v, 5.0, 16.0, 0.0, rest=1) == allocate(v, 5.0, 16.0, 0.0)
    assert allocate(v, 0.3, 16.0, 0.0, rest=-1) == pytest.approx(-edge)
