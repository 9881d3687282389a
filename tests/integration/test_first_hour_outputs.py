"""What a user reads after a run: each output shows what the thrusters pay beside the error,
names how each run was made, and lists only the files it wrote; the Monte Carlo ranges of a design
come from the user's vehicle, and ``mavlink`` flies the scenario's vehicle."""

from __future__ import annotations

import io
import math
from pathlib import Path

import pytest

from fuzzysmc import cli
from fuzzysmc.cli.core import _compare_title, _legend
from fuzzysmc.cli.mavlink import _scenario_vehicle
from fuzzysmc.design import DesignError, design
from fuzzysmc.tune.report import SHOWN, _summary_md
from fuzzysmc.vehicles import load_vehicle


def test_design_vary_draws_around_the_vehicles_own_values() -> None:
    v = load_vehicle("bluerov2_heavy")
    for vary in (0.1, 0.25):
        mc = design("bluerov2_heavy", step=5.0, vary=vary).scenario.montecarlo
        assert mc is not None
        assert math.isclose(mc.vary.mass.low, (1 - vary) * v.mass, rel_tol=1e-5)
        assert math.isclose(mc.vary.mass.high, (1 + vary) * v.mass, rel_tol=1e-5)
        assert math.isclose(mc.vary.damping.low, (1 - vary) * v.d_q, rel_tol=1e-5)
        assert math.isclose(mc.vary.damping.high, (1 + vary) * v.d_q, rel_tol=1e-5)
    assert design("bluerov2_heavy", step=5.0).scenario.montecarlo is None
    with pytest.raises(DesignError, match="--vary"):
        design("bluerov2_heavy", vary=1.5)


def test_design_vary_on_the_command_line(tmp_path: Path) -> None:
    out = tmp_path / "rov.toml"
    assert cli.main(["design", "bluerov2_heavy", "--vary", "10", "--out", str(out)]) == 0
    assert "[montecarlo.vary]" in out.read_text()
    assert cli.main(["design", "bluerov2_heavy", "--vary", "0", "--out", str(out), "--force"]) == 2


def test_the_design_comment_states_five_percent_of_the_sliding_speed() -> None:
    d = design("bluerov2_heavy", step=5.0)
    line = next(x for x in d.text.splitlines() if x.startswith("phi = "))
    w_s = d.lam * 5.0
    assert f"= {0.05 * w_s:.4g} m/s" in line, line


def test_compare_names_each_runs_overrides() -> None:
    a = {"scenario": "s", "controller": "SMC", "overrides": {"disturbance.sigma": 0.0, "k": 30}}
    b = {"scenario": "s", "controller": "FSMC", "overrides": {"disturbance.sigma": 0.0}}
    assert _legend("a", a) == "a: SMC, disturbance.sigma=0.0, k=30"
    assert _legend("c", {"controller": "PID"}) == "c: PID, no --set"

    class Run:
        def __init__(self, manifest: dict[str, object]) -> None:
            self.manifest = manifest

    title = _compare_title([Run(a), Run(b)])
    assert title.startswith("2 runs of s; every run with --set disturbance.sigma=0.0")
    assert "other --set overrides in the legend" in title
    assert _compare_title([Run(b), Run(b)]).endswith("every run with --set disturbance.sigma=0.0")


def _summary(figures: bool) -> dict[str, object]:
    means = {m: 1.0 for m in SHOWN}
    part = {"objectives": [2.0], "violations": [0.0], "feasible": True, "means": means}
    return {
        "kind": "smc",
        "scenario": "s",
        "method": "cmaes",
        "seed": 0,
        "evaluations": 1,
        "budget": 1,
        "samples": 1,
        "validation_runs": 0,
        "objectives": ["mean(iae)"],
        "constraints": [],
        "space": [],
        "hand_picked": {"values": {}, "training": part},
        "tuned": {"values": {}, "training": part},
        "figures": figures,
    }


def test_tune_summary_shows_the_cost_and_only_the_files_written() -> None:
    with_plots = _summary_md(_summary(True))
    assert "mean chattering (N/s) | mean reversals (1/min)" in with_plots
    assert "plots/pareto.png" in with_plots
    assert "plots/" not in _summary_md(_summary(False))


def test_mavlink_flies_the_scenarios_vehicle(tmp_path: Path) -> None:
    (tmp_path / "fits").mkdir()
    named = tmp_path / "designs" / "rov.toml"
    named.parent.mkdir()
    named.write_text('vehicle = "../fits/fitted.toml"\n')
    err = io.StringIO()
    assert Path(_scenario_vehicle(str(named), err)) == tmp_path / "designs" / "../fits/fitted.toml"
    assert err.getvalue() == ""
    assert _scenario_vehicle("paper_case1_smc", err) == "bluerov2_heavy"
    assert "names no vehicle" in err.getvalue()
