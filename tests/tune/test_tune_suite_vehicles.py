"""tune-suite over the vehicle axis: per-vehicle cells, constraints in units of the full thrust,
the hand-picked start being the suite's (designed) controller, and bad vehicles refused."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fuzzysmc.cli import main
from fuzzysmc.scenario import ScenarioError, load_scenario
from fuzzysmc.suite import suite_controllers
from fuzzysmc.suite.definition import load_suite_scenario
from fuzzysmc.tune import make_problem, start_controller
from fuzzysmc.tune.suite import full_thrust, resolve_constraints, run_tune_suite

pytest.importorskip("cma")
pytest.importorskip("pyarrow")

CONSTRAINTS = ["u_peak <= thrust", "chattering <= 0.5*thrust", "diverged == 0"]


def test_thrust_units_follow_the_vehicle() -> None:
    rov = load_suite_scenario("bluerov2_heavy")
    assert full_thrust(rov) == rov.actuator.thrust_max == pytest.approx(4 * 51.4849125)
    assert full_thrust(load_suite_scenario("paper_case1")) == 400.0  # ideal: the paper's step
    assert resolve_constraints(CONSTRAINTS, load_suite_scenario("remus100")) == [
        "u_peak <= 51.4849",
        "chattering <= 25.7425",
        "diverged == 0",
    ]
    assert resolve_constraints(["u_peak <= 2 thrust"], load_scenario("suite_paper_case1")) == [
        "u_peak <= 800"
    ]
    assert resolve_constraints(["iae <= 300"], rov) == ["iae <= 300"]  # no unit: as given


def test_hand_picked_start_is_the_suite_controller_of_the_vehicle() -> None:
    sc = load_suite_scenario("remus100")
    suite = dict(suite_controllers(sc))
    assert start_controller(sc, "fsmc") == sc.controller  # the design's fsmc_all
    for kind in ("smc", "pid", "super_twisting", "integral_smc", "cascaded"):
        assert start_controller(sc, kind) == suite[kind], kind
    pid = start_controller(sc, "pid").pid
    assert pid is not None and pid.kp < 100.0  # not the paper vehicle's gains


def test_small_tune_suite_over_the_vehicles(tmp_path: Path) -> None:
    out = tmp_path / "ts"
    md = run_tune_suite(
        out,
        vehicles=["remus100", "bluerov2_heavy"],
        kinds=["smc", "fsmc"],
        budget=4,
        samples=1,
        validation=3,
        constraints=CONSTRAINTS,
        seed=1,
    )
    data = json.loads((out / "leaderboard.json").read_text())
    assert [(r["vehicle"], r["scenario"], r["kind"]) for r in data["rows"]] == [
        ("remus100", "remus100", "smc"),
        ("remus100", "remus100", "fsmc"),
        ("bluerov2_heavy", "bluerov2_heavy", "smc"),
        ("bluerov2_heavy", "bluerov2_heavy", "fsmc"),
    ]
    rov = data["scenarios"]["bluerov2_heavy"]
    assert rov["constraints"][1] == "chattering <= 102.97" and rov["vehicle"] == "bluerov2_heavy"
    for v in ("remus100", "bluerov2_heavy"):
        assert (out / "plots" / f"pareto_{v}.png").stat().st_size > 5000
        for kind in ("smc", "fsmc"):
            cell = out / v / kind
            assert (cell / "tuned.toml").is_file()
            summary = json.loads((cell / "summary.json").read_text())
            assert summary["evaluations"] == 4
            tuned = load_scenario(cell / "tuned.toml")
            assert tuned.actuator.thrust_max == load_suite_scenario(v).actuator.thrust_max
    text = md.read_text()
    assert "| bluerov2_heavy | bluerov2_heavy | fsmc | iae |" in text
    assert set(data["fsmc_vs_smc"]) == {"remus100", "bluerov2_heavy"}


def test_vehicle_problem_uses_the_resolved_limit() -> None:
    sc = load_suite_scenario("remus100")
    p = make_problem(sc, "smc", constraints=resolve_constraints(CONSTRAINTS, sc), samples=1)
    assert [c.limit for c in p.constraints] == pytest.approx([51.4849, 25.7425, 0.0])


def test_bad_vehicle_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(ScenarioError, match="unknown vehicle 'lorry'"):
        run_tune_suite(tmp_path / "a", vehicles=["lorry"], budget=2)
    code = main(
        [
            "tune-suite",
            "--vehicles",
            "remus100",
            "--scenarios",
            "paper_case1",
            "--budget",
            "2",
            "--out",
            str(tmp_path / "b"),
        ]
    )
    assert code == 2
    assert "none of the chosen scenarios" in capsys.readouterr().err
