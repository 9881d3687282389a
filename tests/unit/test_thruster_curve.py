"""The T200 curve (fuzzysmc.vehicles.curve): the table's own points, voltage interpolation,
monotonicity, and the inverse the allocation uses (exact outside the dead-band, a continuous
under-compensating ramp inside the blend)."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc.plants.actuator import Actuator, allocate_through_curve
from fuzzysmc.vehicles import load_vehicle
from fuzzysmc.vehicles.curve import KGF, ThrusterCurve, pwm_to_command, t200

DATA = Path(fuzzysmc.__file__).parent / "vehicles" / "data" / "t200.csv"
VOLTS = (10.0, 12.0, 14.0, 16.0, 18.0, 20.0)


def _published() -> dict[float, list[tuple[float, float]]]:
    """The file read independently: voltage -> [(pwm, thrust N)] as published."""
    lines = [ln for ln in DATA.read_text(encoding="utf-8").splitlines() if not ln.startswith("#")]
    out: dict[float, list[tuple[float, float]]] = {}
    for r in csv.DictReader(lines):
        out.setdefault(float(r["voltage_V"]), []).append(
            (float(r["pwm_us"]), float(r["force_kgf"]) * 9.80665)
        )
    return out


def test_table_shape_and_published_end_points() -> None:
    pub = _published()
    assert sorted(pub) == list(VOLTS)
    assert all(len(v) == 201 for v in pub.values())  # 1100..1900 us in steps of 4 us
    # the sheet's full-throttle means (kgf), as Blue Robotics' spreadsheet displays them
    assert pub[16.0][-1][1] / KGF == pytest.approx(5.245, abs=5e-4)
    assert pub[16.0][0][1] / KGF == pytest.approx(-4.069, abs=5e-4)
    assert pub[20.0][-1][1] / KGF == pytest.approx(6.722, abs=5e-4)


def test_the_curve_passes_through_the_tables_own_points() -> None:
    curve = t200()
    hits = total = 0
    for v, pts in _published().items():
        # the published points, except where the row was made monotone (a few 0.1 % dips):
        # the strongest thrust so far, going outward from neutral
        fixed: dict[float, float] = {}
        best = 0.0
        for pwm, thrust in sorted(p for p in pts if p[0] >= 1500.0):
            best = max(best, thrust)
            fixed[pwm] = best
        best = 0.0
        for pwm, thrust in sorted((p for p in pts if p[0] < 1500.0), reverse=True):
            best = min(best, thrust)
            fixed[pwm] = best
        for pwm, thrust in pts:
            got = float(curve.thrust_pwm(pwm, v))
            assert got == pytest.approx(fixed[pwm], abs=1e-12), (v, pwm)
            hits += got == pytest.approx(thrust, abs=1e-12)
            total += 1
    assert total == 1206 and hits >= 1200  # all but the handful of repaired dips


def test_dead_band_and_asymmetry_come_from_the_data() -> None:
    curve = t200()
    for v, lo, hi in ((10.0, 1460.0, 1540.0), (16.0, 1472.0, 1528.0), (20.0, 1476.0, 1528.0)):
        assert float(curve.thrust_pwm(lo, v)) == 0.0 and float(curve.thrust_pwm(hi, v)) == 0.0
        assert float(curve.thrust_pwm(lo - 4.0, v)) < 0.0 < float(curve.thrust_pwm(hi + 4.0, v))
        back, fwd = curve.limits(v)
        assert 1.2 < float(fwd) / -float(back) < 1.4  # forward is about 30 % stronger


def test_voltage_interpolation_is_linear_between_the_sheets() -> None:
    curve = t200()
    pwm = np.arange(1100.0, 1901.0, 7.0)
    mid = curve.thrust_pwm(pwm, 15.0)
    both = 0.5 * (curve.thrust_pwm(pwm, 14.0) + curve.thrust_pwm(pwm, 16.0))
    np.testing.assert_allclose(mid, both, rtol=0, atol=1e-12)
    # clamped outside the measured voltages
    np.testing.assert_array_equal(curve.thrust_pwm(pwm, 25.0), curve.thrust_pwm(pwm, 20.0))


@pytest.mark.parametrize("v", [10.0, 11.3, 14.8, 16.0, 19.9, 20.0])
def test_monotone_in_command_and_in_thrust(v: float) -> None:
    curve = t200()
    c = np.linspace(-1.0, 1.0, 4001)
    t = curve.thrust_at(c, v)
    assert np.all(np.diff(t) >= 0.0)
    back, fwd = curve.limits(v)
    f = np.linspace(float(back) * 1.1, float(fwd) * 1.1, 4001)
    for blend in (0.0, 0.5, 2.0):
        cmd = curve.command(f, v, blend)
        assert np.all(np.diff(cmd) >= 0.0)
        assert np.all(np.abs(cmd) <= 1.0)


@pytest.mark.parametrize("v", [10.0, 13.7, 14.8, 16.0, 20.0])
def test_inverse_of_curve_is_the_command_outside_the_band(v: float) -> None:
    curve = t200()
    c = np.linspace(-1.0, 1.0, 8001)
    t = curve.thrust_at(c, v)
    row = curve.row(v)
    g = curve.commands
    # strictly monotone segments (not the dead-band, not a repaired plateau)
    j = np.clip(np.searchsorted(g, c, side="right") - 1, 0, g.size - 2)
    strict = (row[j + 1] > row[j]) & (t != 0.0) & (np.abs(c) < 1.0)
    strict &= ~((c == g[j]) & (row[j] == row[np.maximum(j - 1, 0)]))  # a plateau's far end
    assert strict.sum() > 7000
    np.testing.assert_allclose(curve.command(t[strict], v), c[strict], rtol=0, atol=1e-12)
    # and the other way round: curve(inverse(f)) == f within the limits
    back, fwd = curve.limits(v)
    f = np.linspace(float(back), float(fwd), 701)
    np.testing.assert_allclose(curve.thrust_at(curve.command(f, v), v), f, rtol=0, atol=1e-9)
    beyond = curve.thrust_at(curve.command(np.array([-1e3, 1e3]), v), v)
    np.testing.assert_allclose(beyond, [back, fwd], rtol=0, atol=1e-12)  # clamped


def test_blend_is_continuous_and_never_over_compensates() -> None:
    curve = t200()
    v, blend = 14.8, 0.5
    f = np.linspace(-2.0, 2.0, 40001)
    c = curve.command(f, v, blend)
    assert float(np.max(np.abs(np.diff(c)))) < 1e-3  # no jump over the dead-band
    produced = curve.thrust_at(c, v)
    assert np.all(np.abs(produced) <= np.abs(f) + 1e-12)
    outside = np.abs(f) >= blend
    np.testing.assert_allclose(produced[outside], f[outside], rtol=0, atol=1e-9)
    assert float(curve.command(0.0, v, blend)) == 0.0


def test_allocation_through_the_curve_is_the_identity_at_the_same_voltage() -> None:
    curve = t200()
    u = np.linspace(-100.0, 150.0, 501)
    out = allocate_through_curve(curve, u, 4, 14.8, 14.8, 0.5)
    big = np.abs(u) >= 4 * 0.5
    back, fwd = curve.limits(14.8)
    np.testing.assert_allclose(out[big], np.clip(u[big], 4 * back, 4 * fwd), atol=1e-9)
    # a sagging battery with an allocation that assumes the start voltage: less thrust
    sag = allocate_through_curve(curve, u, 4, 13.0, 14.8, 0.5)
    assert np.all(np.abs(sag) <= np.abs(out) + 1e-12)


def test_small_tables_and_bad_tables() -> None:
    c = np.array([-1.0, 0.0, 1.0])
    one = ThrusterCurve("x", c, np.array([12.0]), np.array([[-2.0, 0.0, 3.0]]))
    assert float(one.thrust_at(0.5, 99.0)) == 1.5
    assert float(one.command(1.5, 12.0)) == 0.5
    with pytest.raises(ValueError, match="must not decrease"):
        ThrusterCurve("x", c, np.array([12.0]), np.array([[-2.0, 1.0, 0.5]]))
    with pytest.raises(ValueError, match="blend"):
        one.command(1.0, 12.0, -1.0)
    assert float(pwm_to_command(1900.0)) == 1.0


def test_vehicle_names_battery_and_curve() -> None:
    for name in ("bluerov2", "bluerov2_heavy"):
        v = load_vehicle(name)
        assert v.curve == "t200" and v.battery_cells == 4 and v.battery_voltage == 14.8
    assert load_vehicle("paper").curve == "linear"


def test_actuator_refuses_a_voltage_outside_the_data() -> None:
    with pytest.raises(ValueError, match="supply_voltage"):
        Actuator(curve="t200", supply_voltage=24.0)
    with pytest.raises(ValueError, match="supply_voltage"):
        Actuator(curve="t200")
    with pytest.raises(ValueError, match="curve"):
        Actuator(curve="t200", supply_voltage=14.8, deadband=1.0)
    a = Actuator(curve="t200", supply_voltage=14.8, thrusters=4)
    assert math.isclose(float(a.thrust(np.array([1e9]))[0]), 4 * float(t200().limits(14.8)[1]))


def test_mavlink_mapping_allocates_through_the_curve_with_a_voltage() -> None:
    from fuzzysmc.mavlink.mapping import thrust_to_z, z_to_thrust

    v = load_vehicle("bluerov2_heavy")
    step = 4 * float(t200().limits(14.8)[1]) / 500 * 1.5  # N of one z step, with margin
    for u in (-120.0, -20.0, -3.0, 3.0, 20.0, 150.0):
        cmd = thrust_to_z(v, u, voltage=14.8)
        assert abs(cmd.thrust - u) <= step and not cmd.saturated
        assert cmd.thrust == z_to_thrust(v, cmd.z, voltage=14.8)
    assert thrust_to_z(v, 1e4, voltage=14.8).saturated
    assert thrust_to_z(v, 20.0) == thrust_to_z(v, 20.0, voltage=None)  # the linear map as before
    assert thrust_to_z(v, 20.0).thrust < thrust_to_z(v, 20.0, voltage=14.8).thrust


def test_scenario_opts_in_and_bad_keys_are_named() -> None:
    from fuzzysmc.scenario import ScenarioError, scenario_from_dict

    base = {"name": "rov", "reference": {"kind": "step", "z_start": 0.0, "z_final": 2.0}}
    off = scenario_from_dict({**base, "vehicle": "bluerov2_heavy"})
    assert off.actuator.curve == "none" and off.actuator.thrust_map is not None  # the default
    on = scenario_from_dict({**base, "vehicle": "bluerov2_heavy", "actuator": {"curve": "vehicle"}})
    assert (on.actuator.curve, on.actuator.thrusters, on.actuator.supply_voltage) == (
        "t200",
        4,
        14.8,
    )
    assert on.actuator.thrust_map is None
    assert scenario_from_dict(on.to_dict()).digest() == on.digest()
    for bad, key in (
        ({"actuator": {"curve": "vehicle"}}, "actuator.curve"),
        ({"actuator": {"curve": "t200"}}, "actuator.supply_voltage"),
        ({"actuator": {"curve": "t200", "supply_voltage": 9.0}}, "actuator.supply_voltage"),
        (
            {"actuator": {"curve": "t200", "supply_voltage": 14.8, "supply_voltage_end": 30.0}},
            "actuator.supply_voltage_end",
        ),
    ):
        with pytest.raises(ScenarioError, match=key):
            scenario_from_dict({**base, **bad})
