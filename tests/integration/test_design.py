"""``fuzzysmc design VEHICLE`` → ``fuzzysmc run``: a 10 m step without a Theorem 1 warning."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc import cli
from fuzzysmc.design import CONTROLLERS, design
from fuzzysmc.theorem import check_gain
from fuzzysmc.vehicles import load_vehicle


def test_design_bluerov2_then_run_reaches_the_step(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "rov.toml"
    assert cli.main(["design", "bluerov2_heavy", "--out", str(out)]) == 0
    capsys.readouterr()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        code = cli.main(["run", str(out), "--out", str(tmp_path / "run")])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    assert "Theorem 1" not in captured.err and "warning" not in captured.err.lower()
    sc = fuzzysmc.load_scenario(out)
    assert check_gain(sc).messages() == []
    res = fuzzysmc.simulate(sc)
    z = res.traces["z"]
    assert abs(z[-1] - 10.0) < 0.2  # inside the 2 % band at the end
    m = fuzzysmc.compute_metrics(res)
    assert np.isfinite(m.t_settle)
    lo, hi = load_vehicle("bluerov2_heavy").thrust_limits
    u = res.traces["u_cmd"]
    assert np.mean((u >= hi) | (u <= lo)) < 0.1  # saturated for less than 10 % of the run


@pytest.mark.parametrize(
    "vehicle", ["paper", "remus100_fossen", "remus100_prestero", "bluerov2_heavy", "bluerov2"]
)
@pytest.mark.parametrize("controller", CONTROLLERS)
def test_every_design_passes_its_checks(vehicle: str, controller: str) -> None:
    d = design(vehicle, controller=controller)
    assert check_gain(d.scenario).messages() == []
    assert d.lam * 10.0 <= d.w_terminal  # the slide starts below the terminal speed
    assert d.k >= d.k_required
    # the text is a valid scenario of its own, and re-reading it gives the same scenario
    assert fuzzysmc.parse_scenario(d.text).digest() == d.scenario.digest()


def test_design_lam_from_the_terminal_speed() -> None:
    v = load_vehicle("bluerov2_heavy")
    d = design(v, step=20.0)
    w = d.w_terminal
    assert v.d_l * w + v.d_q * w * w == pytest.approx(v.thrust_limits[1] + v.net_weight)
    assert d.lam_max == pytest.approx(0.7 * w / 20.0)


def test_design_bad_input_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["design", "no_such_vehicle"]) == 2
    assert "error: " in capsys.readouterr().err
    assert cli.main(["design", "paper", "--step", "0"]) == 2
    assert "--step" in capsys.readouterr().err


def test_design_says_which_water(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The text and the summary name the water; --water writes it into the scenario."""
    d = design("bluerov2_heavy")
    assert "# water: fresh water (1000 kg/m^3) -> net weight W - B = +0.981 N" in d.text
    assert d.water == "fresh water (1000 kg/m^3), net weight W - B = +0.981 N"
    sea = design("bluerov2_heavy", water="sea")
    assert 'water_density = "sea"' in sea.text
    assert sea.scenario.plant.net_weight == pytest.approx(
        load_vehicle("bluerov2_heavy", water="sea").net_weight
    )
    assert fuzzysmc.parse_scenario(sea.text).digest() == sea.scenario.digest()
    assert "water: none" in design("paper").text
    out = tmp_path / "rov.toml"
    assert cli.main(["design", "remus100_prestero", "--water", "1012", "--out", str(out)]) == 0
    assert "water: water of 1012 kg/m^3, net weight W - B = " in capsys.readouterr().out
    assert "water_density = 1012.0" in out.read_text()
    assert cli.main(["design", "bluerov2", "--water", "sea"]) == 2
    assert "error: water_density: 'sea' does not apply" in capsys.readouterr().err


def test_design_command_noise_gain_and_shape_speed() -> None:
    """--command-noise widens the layer to the budget exactly, keeping lam; --pilot-gain sizes for
    the thrust at command +-G (SITL's quadratic curve: G^2 of full); --shape-speed scales v_ref."""
    from fuzzysmc.design import SLOPE_RATIO
    from fuzzysmc.design_rate import Loop, depth_noise, estimator_noise

    loop = Loop(rate=20.0, sensor_rate=10.0, estimator="model", noise_std=0.084)
    base = design("ardusub_sitl", step=5.0, controller="smc", loop=loop, pilot_gain=0.5)
    assert "throttle gain 0.5: thrust 51.48 N down, 51.48 N up of the full 205.92" in base.text
    quiet = design("ardusub_sitl", step=5.0, controller="smc", loop=loop, pilot_gain=0.5,
                   command_noise=0.5)  # fmt: skip
    assert quiet.lam == pytest.approx(base.lam) and quiet.k == pytest.approx(base.k)
    noise = quiet.k / quiet.phi * (estimator_noise(loop) + quiet.lam * depth_noise(loop))
    assert noise == pytest.approx(0.5, rel=1e-9) and quiet.phi > base.phi
    assert base.lam == pytest.approx(base.k / (load_vehicle("ardusub_sitl").mass * base.phi)
                                     / SLOPE_RATIO)  # fmt: skip
    fast = design("ardusub_sitl", step=5.0, controller="smc", loop=loop, pilot_gain=0.5,
                  shape_speed=0.9)  # fmt: skip
    v_base, v_fast = (d.scenario.reference.rate_limit for d in (base, fast))
    assert v_fast == pytest.approx(1.8 * v_base, rel=1e-5)
    with pytest.raises(fuzzysmc.design.DesignError, match="--pilot-gain"):
        design("ardusub_sitl", step=5.0, pilot_gain=1.5, loop=loop)
    with pytest.raises(fuzzysmc.design.DesignError, match="need the rate-aware design"):
        design("ardusub_sitl", step=5.0, command_noise=1.0)
