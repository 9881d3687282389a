"""The vehicle library: shipped files, their derivations, validation errors, terminal speed."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from fuzzysmc.plants.heave import HeaveParams, simulate_zoh
from fuzzysmc.vehicles import (
    ALIASES,
    UNITS,
    ThrustMap,
    Vehicle,
    VehicleError,
    list_vehicles,
    load_vehicle,
    terminal_speed,
    vehicle_from_dict,
    vehicle_to_dict,
    write_vehicle,
)
from fuzzysmc.vehicles.loader import _shipped_dir

SHIPPED = ("paper", "remus100_fossen", "remus100_prestero", "bluerov2_heavy", "bluerov2")


def test_shipped_vehicles_load_with_a_source_for_every_value() -> None:
    assert set(SHIPPED) <= set(list_vehicles())
    for name in SHIPPED:
        v = load_vehicle(name)
        assert v.name == name
        src = dict(v.sources)
        for key in UNITS:
            if key.startswith("buoyancy.") and math.isnan(v.displaced_volume):
                continue
            if key == "net_weight" and not math.isnan(v.displaced_volume):
                assert src[key].startswith("derived")
                continue
            if key == "thruster.voltage" and v.thruster.is_ideal:
                continue
            if key == "thruster.curve" and v.curve == "linear":  # optional: the default
                continue
            if key.startswith("battery.") and math.isnan(v.battery_voltage):  # optional
                continue
            assert src.get(key, "").strip(), f"{name}: {key} has no source"


def test_paper_vehicle_is_case_1() -> None:
    v = load_vehicle("paper")
    assert (v.mass, v.d_l, v.d_q, v.net_weight) == (50.0, 0.0, 250.0, 0.0)
    assert v.thruster.is_ideal and v.thrust_limits == (-math.inf, math.inf)


def test_remus100_heave_from_fossens_formulas() -> None:
    """Independent recomputation (Fossen 2021 Section 8.4.2 / remus100.py), and the issue's numbers."""
    rho, length, diam = 1026.0, 1.6, 0.19
    a, b = length / 2, diam / 2
    m = 4.0 / 3.0 * math.pi * rho * a * b * b
    e = math.sqrt(1.0 - (b / a) ** 2)
    beta0 = 1.0 / e**2 - (1.0 - e**2) / (2.0 * e**3) * math.log((1.0 + e) / (1.0 - e))
    k2 = beta0 / (2.0 - beta0)
    area = 0.7 * length * diam
    ar = diam**2 / area
    cl = math.pi * ar / (1.0 + math.sqrt(1.0 + (ar / 2.0) ** 2)) * (math.pi / 2.0)
    cd = 0.42 * math.pi * b * b / area + cl * cl / (math.pi * 0.7 * ar)
    v = load_vehicle("remus100_fossen")
    assert v.m == pytest.approx(m, rel=1e-12)
    assert v.m_a == pytest.approx(m * k2, rel=1e-12)
    assert v.d_l == pytest.approx(m * (1 + k2) / 20.0, rel=1e-12)
    assert v.d_q == pytest.approx(0.5 * rho * area * cd, rel=1e-12)
    assert round(v.mass, 1) == 60.5 and round(v.d_l, 1) == 3.0 and round(v.d_q, 1) == 57.2
    assert v.net_weight == 0.0 and v.n_thrusters == 1


def test_remus100_is_an_alias_of_the_fossen_file() -> None:
    assert ALIASES == {"remus100": "remus100_fossen"}
    assert load_vehicle("remus100") == load_vehicle("remus100_fossen")
    assert "remus100" not in list_vehicles()  # listed once, as the alias of its file
    for name in ("remus100_fossen", "remus100_prestero"):
        desc = list_vehicles()[name]
        assert "REMUS 100" in desc and "hypothetical" in desc
        assert "hypothetical" in load_vehicle(name).source("thruster.count")


def test_remus100_prestero_heave_values() -> None:
    """Prestero 2001: W = 299 N, B = 306 N at rho = 1030, Z_wdot = -35.5 kg, Z_w|w| = -131 kg/m."""
    v = load_vehicle("remus100_prestero")
    assert v.m * 9.81 == pytest.approx(299.0, rel=1e-12)
    assert v.water_density * v.gravity * v.displaced_volume == pytest.approx(306.0, rel=1e-12)
    assert v.net_weight == pytest.approx(-7.0, abs=1e-9)  # a few newtons buoyant
    assert (v.m_a, v.d_l, v.d_q) == (35.5, 0.0, 131.0)
    assert round(v.mass, 2) == 65.98
    assert v.n_thrusters == 1 and v.thrust_limits == load_vehicle("remus100_fossen").thrust_limits
    # in fresh water the same hull is heavy
    fresh = load_vehicle("remus100_prestero", water="fresh")
    assert fresh.net_weight == pytest.approx(299.0 - 1000.0 * 9.81 * v.displaced_volume)
    assert fresh.net_weight > 0.0


def test_bluerov2_heavy_net_weight_and_thrusters() -> None:
    v = load_vehicle("bluerov2_heavy")
    assert v.m == 13.5 and v.m_a == 18.68 and v.d_l == 33.0 and v.d_q == 190.0
    # fresh water by default (docs/assumptions.md), the issue's +0.98 N
    assert v.water_density == 1000.0 and v.water == "fresh water (1000 kg/m^3)"
    assert v.net_weight == pytest.approx(13.5 * 9.81 - 1000.0 * 9.81 * 0.0134, rel=1e-12)
    assert round(v.net_weight, 2) == 0.98  # slightly heavy
    sea = load_vehicle("bluerov2_heavy", water="sea")
    assert round(sea.net_weight, 2) == -2.31 and sea.water == "sea water (1025 kg/m^3)"
    assert "chosen" in sea.source("buoyancy.water_density")
    assert v.n_thrusters == 4 and v.thruster.voltage == 16.0
    assert v.thrust_limits == pytest.approx((-4 * 4.07 * 9.80665, 4 * 5.25 * 9.80665))


def test_bluerov2_standard_heave_and_thrusters() -> None:
    """Wu 2018: m 11.5 kg, Z_wdot -14.57 kg, Z_w -5.18, Z_w|w| -36.99, W 112.8 N, B 114.8 N."""
    v = load_vehicle("bluerov2")
    assert (v.m, v.m_a, v.d_l, v.d_q) == (11.5, 14.57, 5.18, 36.99)
    assert v.net_weight == pytest.approx(112.8 - 114.8)
    assert math.isnan(v.water_density) and "given directly" in v.water
    assert v.n_thrusters == 2 and v.thruster == load_vehicle("bluerov2_heavy").thruster
    with pytest.raises(VehicleError, match="water_density: 'sea' does not apply"):
        load_vehicle("bluerov2", water="sea")


def test_thrust_map_deadband_asymmetry_and_inverse() -> None:
    t = ThrustMap(max_down=50.0, max_up=40.0, deadband=0.1, voltage=16.0)
    assert t.thrust([0.0, 0.1, -0.1, 0.05]).tolist() == [0.0, 0.0, 0.0, 0.0]
    assert t.thrust([1.0, -1.0, 2.0, -3.0]).tolist() == [50.0, -40.0, 50.0, -40.0]
    assert t.thrust([0.55]).item() == pytest.approx(25.0)
    f = np.array([-40.0, -12.0, 0.0, 7.5, 50.0])
    assert t.thrust(t.command(f)) == pytest.approx(f)
    v = Vehicle(name="x", m=1.0, d_q=1.0, n_thrusters=4, thruster=t)
    assert v.thrust(v.command([100.0, -100.0])) == pytest.approx([100.0, -100.0])


@pytest.mark.parametrize(
    ("edit", "key", "value"),
    [
        (lambda d: d["d_q"].update(value=-190.0), "d_q.value", "-190.0"),
        (lambda d: d["m"].update(value=float("nan")), "m.value", "nan"),
        (lambda d: d["m"].update(value=float("inf")), "m.value", "inf"),
        (lambda d: d["d_l"].update(unit="N/m"), "d_l.unit", "'N/m'"),
        (lambda d: d.update(colour="yellow"), "colour", "unknown key"),
        (lambda d: d["m"].update(sauce=1), "m.sauce", "unknown key"),
        (lambda d: d["thruster"]["count"].update(value=2.5), "thruster.count.value", "2.5"),
        (lambda d: d["thruster"]["max_down"].update(value=-5.0), "thruster.max_down.value", "-5.0"),
        (lambda d: d["thruster"]["deadband"].update(value=1.0), "thruster.deadband.value", "1.0"),
        (lambda d: d["thruster"]["lag"].update(value=-0.1), "thruster.lag.value", "-0.1"),
        (lambda d: d["m"].pop("source"), "m.source", "missing"),
        (lambda d: d["buoyancy"].pop("gravity"), "buoyancy", "go together"),
    ],
)
def test_bad_values_are_errors_naming_key_and_value(edit, key: str, value: str) -> None:  # type: ignore[no-untyped-def]
    d = vehicle_to_dict(load_vehicle("bluerov2_heavy"))
    edit(d)
    with pytest.raises(VehicleError) as exc:
        vehicle_from_dict(d, source="x.toml")
    msg = str(exc.value)
    assert key in msg and value in msg, msg
    assert isinstance(exc.value, ValueError)


def test_unknown_vehicle_and_override(tmp_path: Path) -> None:
    with pytest.raises(VehicleError, match="unknown vehicle 'nautilus'"):
        load_vehicle("nautilus")
    v = load_vehicle("bluerov2_heavy", overrides={"d_q": 200.0, "net_weight": 1.5})
    assert v.d_q == 200.0 and v.net_weight == 1.5 and v.source("d_q") == "override"
    with pytest.raises(VehicleError, match="override 'd_x'"):
        load_vehicle("paper", overrides={"d_x": 1.0})


def test_write_and_read_round_trip(tmp_path: Path) -> None:
    for name in SHIPPED:
        v = load_vehicle(name)
        p = write_vehicle(tmp_path / f"{name}.toml", v)
        w = load_vehicle(p)
        assert w == v
    assert sorted(p.name for p in _shipped_dir().glob("*.toml")) == sorted(
        f"{n}.toml" for n in list_vehicles()
    )


def test_terminal_speed_closed_forms() -> None:
    quad = Vehicle(name="q", m=10.0, d_q=250.0)
    assert float(terminal_speed(quad, 400.0)) == pytest.approx(math.sqrt(400.0 / 250.0), rel=1e-15)
    assert float(terminal_speed(quad, -400.0)) == pytest.approx(-math.sqrt(1.6), rel=1e-15)
    lin = Vehicle(name="l", m=10.0, d_l=33.0)
    assert float(terminal_speed(lin, 66.0)) == pytest.approx(2.0, rel=1e-15)
    v = load_vehicle("bluerov2_heavy")
    u = np.linspace(-159.0, 205.0, 41)
    w = terminal_speed(v, u)
    assert v.d_l * w + v.d_q * w * np.abs(w) == pytest.approx(
        u + v.net_weight, rel=1e-12, abs=1e-12
    )
    assert float(terminal_speed(v, -v.net_weight)) == 0.0  # thrust holding the net weight
    assert float(terminal_speed(Vehicle(name="n", m=1.0), 1.0)) == math.inf
    assert float(terminal_speed(load_vehicle("paper"), math.inf)) == math.inf


def test_terminal_speed_matches_a_long_simulation() -> None:
    """Independent oracle: integrate the model from rest until it settles."""
    v = load_vehicle("remus100_prestero")
    u = 0.8 * v.thrust_limits[1]
    t = np.arange(0.0, 120.0, 0.05)
    p = HeaveParams(v.mass, v.d_l, v.d_q, v.net_weight)
    _, w = simulate_zoh(t, np.full(t.size, u), (0.0, 0.0), p, substeps=2)
    assert float(w[-1]) == pytest.approx(float(terminal_speed(v, u)), rel=1e-9)
