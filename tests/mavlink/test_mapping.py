"""The z <-> newton mapping, the controller stepper and the offline loop (no network)."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc import cli
from fuzzysmc.mavlink import (
    PythonStepper,
    RateEstimator,
    offline_run,
    parse_fault,
    thrust_to_z,
    z_to_thrust,
)
from fuzzysmc.mavlink.mapping import Z_SPAN
from fuzzysmc.plants.actuator import apply_thrust_map
from fuzzysmc.vehicles import load_vehicle
from tests.mavlink.designed import designed_file, designed_scenario

VEHICLE = load_vehicle("bluerov2_heavy")
SCENARIO = designed_scenario()


def test_neutral_and_ends_follow_ardusub_and_the_vehicle_file() -> None:
    lo, hi = VEHICLE.thrust_limits
    assert z_to_thrust(VEHICLE, 500) == 0.0
    assert z_to_thrust(VEHICLE, 0) == pytest.approx(hi)  # z below 500 dives
    assert z_to_thrust(VEHICLE, 1000) == pytest.approx(lo)  # z above 500 pushes up
    assert hi == pytest.approx(4 * 5.25 * 9.80665) and lo == pytest.approx(-4 * 4.07 * 9.80665)
    # the ESC dead-band: 31 steps of z each side of neutral give no thrust (0.0625 * 500 = 31.25)
    assert z_to_thrust(VEHICLE, 469) == 0.0 and z_to_thrust(VEHICLE, 531) == 0.0
    assert z_to_thrust(VEHICLE, 468) > 0.0 and z_to_thrust(VEHICLE, 532) < 0.0


def test_thrust_to_z_produces_what_the_scenario_simulates_within_half_a_step() -> None:
    """The oracle: the ``[actuator]`` a scenario with ``vehicle = "bluerov2_heavy"`` simulates
    (saturation, then its thrust map, dead-band not compensated), applied to the same request."""
    act = SCENARIO.actuator
    assert act.thrust_map is not None
    lo, hi = VEHICLE.thrust_limits
    delta = VEHICLE.thruster.deadband
    step = hi / ((1.0 - delta) * Z_SPAN)  # N per z step beyond the dead-band (the larger, down)
    inside = 0
    for u in np.linspace(1.2 * lo, 1.2 * hi, 2001):
        cmd = thrust_to_z(VEHICLE, float(u))
        assert cmd.saturated == (u < lo or u > hi)
        assert cmd.thrust == z_to_thrust(VEHICLE, cmd.z)
        u_s = float(np.clip(u, -act.thrust_max, act.thrust_max))
        simulated = float(apply_thrust_map(np.array([u_s]), act.thrust_map)[0])
        assert abs(cmd.thrust - simulated) <= 0.5 * step + 1e-9, (u, cmd, simulated)
        inside += simulated == 0.0 and u != 0.0
    assert inside > 0  # requests inside the dead-band: no thrust, as simulated
    zs = [thrust_to_z(VEHICLE, float(u)).z for u in np.linspace(lo, hi, 500)]
    assert all(a >= b for a, b in zip(zs, zs[1:], strict=False))  # more thrust down: lower z


def test_thrust_to_z_saturates_and_flags_and_neutral_for_nonfinite() -> None:
    top = thrust_to_z(VEHICLE, 1e4)
    assert (top.z, top.saturated) == (0, True) and top.thrust == pytest.approx(
        VEHICLE.thrust_limits[1]
    )
    assert thrust_to_z(VEHICLE, -1e4).z == 1000 and thrust_to_z(VEHICLE, -1e4).saturated
    for bad in (math.nan, math.inf, -math.inf):
        assert thrust_to_z(VEHICLE, bad) == (500, 0.0, False)


def test_stepper_reports_the_controllers_nonfinite_status() -> None:
    sc = designed_scenario(controller="smc")
    st = PythonStepper.from_scenario(sc, 0.05)
    u, sig, status = st.step(0.0, math.nan, 0.0, 5.0, 0.0, 0.0)
    assert (u, status) == (0.0, "nonfinite") and sig["nonfinite"] == 1.0
    u, _, status = st.step(0.05, 0.0, 0.0, 5.0, 0.0, 0.0)
    nom = sc.controller.nominal  # at rest, s/phi beyond the layer: u = -(W - B) + d_hat + k
    expected = -nom.net_weight + nom.disturbance + sc.controller.k
    assert status == "ok" and u == pytest.approx(expected)


def test_stepper_matches_the_batch_controller() -> None:
    sc = SCENARIO
    st = PythonStepper.from_scenario(sc, 0.05)
    ctrl = fuzzysmc.build_controller(sc.controller, 0.05)
    ctrl.reset(1)
    for i, (z, w) in enumerate([(0.0, 0.0), (1.0, 0.4), (4.9, 0.02), (5.1, -0.01)]):
        ref = sc.reference.sample(i * 0.05)
        u_b, _ = ctrl.step(i * 0.05, np.array([z]), np.array([w]), ref)
        u_s, _, _ = st.step(i * 0.05, z, w, float(ref.z_d[0]), 0.0, 0.0)
        assert u_s == float(u_b[0])


def test_offline_loop_reaches_the_step_without_saturating() -> None:
    sc = SCENARIO
    stepper = PythonStepper.from_scenario(sc, 0.05)
    est = RateEstimator(sc, 0.05, backend="python")
    log = offline_run(stepper, est, VEHICLE, sc.reference, duration=sc.simulation.t_final)
    m = log.metrics(sc.reference, 0.05, sc.controller.phi)
    assert m is not None and m.status == "ok"
    assert m.t_settle < sc.simulation.t_final and m.overshoot_pct < 2.0
    assert sum(r[7] for r in log.rows) == 0  # never saturated
    assert abs(log.rows[-1][1] - 5.0) < 0.1


def test_parse_fault() -> None:
    f = parse_fault("heartbeat@2.5")
    assert (f.kind, f.start, f.duration) == ("heartbeat", 2.5, math.inf)
    assert f.active(3.0) and not f.active(2.0)
    for bad in ("depth", "wind@1", "depth@x", "depth@-1", "depth@1+0"):
        with pytest.raises(ValueError, match="--fault"):
            parse_fault(bad)


def test_cli_usage_errors_exit_2(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    scenario = str(designed_file(tmp_path))
    code = cli.main(["mavlink", scenario, "--connect", "udpout:127.0.0.1:9", "--rate", "0"])
    assert code == 2 and "--rate" in capsys.readouterr().err
    code = cli.main(["mavlink", scenario, "--connect", "udpout:127.0.0.1:9", "--vehicle", "nope"])
    assert code == 2 and "nope" in capsys.readouterr().err
    code = cli.main(["mavlink-sim", "bluerov2_heavy", "--listen", "udpin:x", "--fault", "x@1"])
    assert code == 2 and "--fault" in capsys.readouterr().err


def test_missing_pymavlink_names_the_extra(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, "pymavlink", None)
    code = cli.main(["mavlink-sim", "bluerov2_heavy", "--listen", "udpin:127.0.0.1:9"])
    err = capsys.readouterr().err
    assert code == 2 and "fuzzysmc[mavlink]" in err and "Traceback" not in err


def test_the_mavlink_extra_is_declared_and_imported_lazily() -> None:
    import subprocess
    import tomllib
    from pathlib import Path

    from fuzzysmc.extras import EXTRAS

    root = Path(__file__).resolve().parents[2]
    with open(root / "pyproject.toml", "rb") as f:
        extras = tomllib.load(f)["project"]["optional-dependencies"]
    assert [d.split(">")[0] for d in extras["mavlink"]] == ["pymavlink", "pyserial"]
    assert "fuzzysmc[mavlink]" in extras["test"]  # CI runs the loopback tests
    assert EXTRAS["mavlink"][0] == ("pymavlink", "serial")  # serial: pyserial's module
    code = "import sys, fuzzysmc.mavlink, fuzzysmc.cli; print('pymavlink' in sys.modules)"
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True
    )
    assert proc.stdout.strip() == "False"


def test_a_heavy_vehicle_sinks_and_a_buoyant_one_rises_at_zero_thrust() -> None:
    from fuzzysmc.mavlink import HeavePhysics
    from fuzzysmc.vehicles import Vehicle

    heavy = Vehicle(name="heavy", m=10.0, d_q=50.0, net_weight=5.0)  # W - B = +5 N: sinks
    phys = HeavePhysics(heavy, z0=1.0)
    phys.advance(0.0, 2.0)
    assert phys.z > 1.0
    buoyant = Vehicle(name="buoyant", m=10.0, d_q=50.0, net_weight=-5.0)  # W - B = -5 N: rises
    phys = HeavePhysics(buoyant, z0=1.0)
    phys.advance(0.0, 2.0)
    assert phys.z < 1.0


def test_a_scenario_of_another_thruster_is_flown_with_a_warning(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    pytest.importorskip("pymavlink")
    from tests.mavlink.loopback import free_udp_port

    port = free_udp_port()
    base = ["--connect", f"udpout:127.0.0.1:{port}", "--wait", "0.5", "--speed", "10"]
    for scenario, warned in ((str(designed_file(tmp_path)), False), ("paper_case1_smc", True)):
        code = cli.main(["mavlink", scenario, *base, "--stepper", "python"])
        err = capsys.readouterr().err
        assert code == 3  # no vehicle on that port
        assert ("simulates another thruster (actuator.thrust_map)" in err) == warned, err
