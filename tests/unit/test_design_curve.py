"""The rate-aware design of a vehicle with a measured thruster curve: the curve's own numbers at the
battery's nominal voltage (full thrust, the allocation's dead-band edge, the quiet blend)."""

from __future__ import annotations

import pytest

from fuzzysmc.design import design
from fuzzysmc.design_curve import QUIET_SIGMAS, curve_thrusters
from fuzzysmc.design_rate import Loop
from fuzzysmc.plants.actuator import CURVE_BLEND
from fuzzysmc.vehicles import load_vehicle
from fuzzysmc.vehicles.curve import t200

LOOP = Loop(rate=20.0, sensor_rate=10.0, delay=0.15, estimator="kalman")


def test_full_thrust_and_edge_are_the_curves_at_the_battery_voltage() -> None:
    v = load_vehicle("bluerov2_heavy")
    curve, volts, n = t200(), 14.8, 4
    down, up, edge = curve_thrusters(v)
    rev, fwd = curve.limits(volts)
    assert down == pytest.approx(n * float(fwd)) and up == pytest.approx(-n * float(rev))
    assert (round(down, 1), round(up, 1)) == (188.8, 146.6)  # docs/vehicles.md's table
    # the edge: just below it the allocation produces no thrust (either way), just above it does
    f = edge / n
    produced = [
        float(curve.thrust_at(curve.command(s * f * (1 + 1e-6), volts, CURVE_BLEND), volts))
        for s in (1.0, -1.0)
    ]
    silent = [
        float(curve.thrust_at(curve.command(s * f * (1 - 1e-6), volts, CURVE_BLEND), volts))
        for s in (1.0, -1.0)
    ]
    # the wider side (here: down, forward) starts producing exactly at the edge; the other earlier
    starts = [p != 0.0 and q == 0.0 for p, q in zip(produced, silent, strict=True)]
    assert starts == [True, False] and produced[1] != 0.0 and silent[1] != 0.0
    assert 0.0 < edge < n * CURVE_BLEND  # inside the blend, far below the linear map's 12.9 N
    assert edge < 0.2 * v.thruster.deadband * max(v.thrust_limits[1], -v.thrust_limits[0])


@pytest.mark.parametrize("controller", ["smc", "fsmc_all"])
def test_the_design_flies_the_curve_with_a_quiet_blend(controller: str) -> None:
    d = design("bluerov2_heavy", controller=controller, loop=LOOP)
    sc = d.scenario
    assert sc.actuator.curve == "t200" and sc.actuator.supply_voltage == 14.8
    blend = sc.actuator.curve_blend
    assert blend > CURVE_BLEND
    v = load_vehicle("bluerov2_heavy")
    _, _, edge = curve_thrusters(v, blend)
    # the dead zone holds QUIET_SIGMAS x the layer's thrust noise K sigma_w / phi (the kalman
    # filter's sigma_w, as written in the scenario's comment)
    sigma_w = float(d.text.split("sigma_w = ")[1].split(" m/s")[0])
    noise = d.k * sigma_w / d.phi
    assert edge == pytest.approx(QUIET_SIGMAS * noise, rel=1e-3)
    assert f"k = {d.k:.6g}" in d.text and "the edge the t200 allocation" in d.text


def test_linear_map_keeps_the_linear_design() -> None:
    d = design("bluerov2_heavy", controller="smc", loop=LOOP, linear_map=True)
    v = load_vehicle("bluerov2_heavy")
    assert d.scenario.actuator.curve == "none" and "[actuator]" not in d.text
    assert "the linear map's dead-band edge" in d.text
    edge = v.thruster.deadband * max(v.thrust_limits[1], -v.thrust_limits[0])
    assert f"edge {edge:.4g} N" in d.text


def test_the_design_writes_the_delay_it_simulates() -> None:
    sc = design("bluerov2_heavy", loop=LOOP).scenario
    assert sc.sensor is not None and sc.sensor.delay == 0.15
    assert sc.sensor.delay_steps(sc.simulation.dt) == 3
    none = design("bluerov2_heavy", loop=Loop(rate=20.0, delay=0.15, estimator="none"))
    assert none.scenario.sensor is None
    assert any("not simulated" in w for w in none.warnings)
