"""What a new user's mistakes get: a bad ``--set`` is blamed on the option, not on the scenario
file; a typo gets a "did you mean"; an unknown controller kind no advice about another kind; and
a valid scenario that cannot do what it seems to (inverted singletons, a target above the surface
of a vehicle that cannot leave the water) a warning."""

from __future__ import annotations

from pathlib import Path

import pytest

from fuzzysmc import cli, load_scenario
from fuzzysmc.errors import did_you_mean
from fuzzysmc.scenario import ScenarioError
from fuzzysmc.scenario.sanity import scenario_warnings


def _error(args: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    assert cli.main(args) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return err


def test_a_bad_set_key_is_blamed_on_the_option(capsys: pytest.CaptureFixture[str]) -> None:
    err = _error(["validate", "paper_case1_smc", "--set", "controller.kk=3"], capsys)
    assert err.startswith("error: --set on paper_case1_smc: controller.kk: unknown key"), err
    assert "paper_case1_smc.toml" not in err  # the shipped file is not at fault
    assert "did you mean 'k'?" in err
    assert "known here" not in err  # a typo gets the close name, not the whole list


def test_a_bad_set_value_is_blamed_on_the_option(capsys: pytest.CaptureFixture[str]) -> None:
    err = _error(["validate", "paper_case1_smc", "--set", "controller.k=-3"], capsys)
    assert err.startswith("error: --set on paper_case1_smc: controller.k: must be > 0 N"), err


def test_a_problem_of_the_file_keeps_the_file(tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text("[plant]\nmass = -1.0\n")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path, {"controller.kk": 3.0})
    assert exc.value.source == str(path)
    assert "controller.kk: unknown key; did you mean 'k'? (from --set)" in exc.value.problems
    assert any(p.startswith("plant.mass") and "--set" not in p for p in exc.value.problems)


def test_without_a_close_name_the_known_names_are_listed() -> None:
    with pytest.raises(ScenarioError) as exc:
        load_scenario("paper_case1_smc", {"controller.zzzzzz": 1.0})
    (problem,) = exc.value.problems
    assert "known here:" in problem and "lam" in problem and "did you mean" not in problem


def test_an_unknown_kind_gets_did_you_mean_and_no_other_advice(
    capsys: pytest.CaptureFixture[str],
) -> None:
    err = _error(["validate", "paper_case1_fsmc_all", "--set", "controller.kind=fsmcc"], capsys)
    lines = [line for line in err.splitlines() if line.startswith("error:")]
    assert len(lines) == 1, err  # without the fix: also "'smc' takes no tuners ..."
    assert "did you mean 'fsmc'?" in lines[0] and "takes no tuners" not in err


def test_did_you_mean() -> None:
    assert did_you_mean("singeltons", ["singletons", "inputs", "rules"]) == (
        "; did you mean 'singletons'?"
    )
    assert did_you_mean("q", ["singletons", "inputs"]) == ""


def test_non_monotone_singletons_warn(capsys: pytest.CaptureFixture[str]) -> None:
    sc = load_scenario("paper_case1_fsmc_all", {"controller.gain.singletons.S": 30.0})
    (w,) = scenario_warnings(sc)
    assert w.startswith("controller.gain.singletons: S = 30, M = 20, L = 30 N do not increase")
    ok = load_scenario("paper_case1_fsmc_all", {"controller.gain.singletons.S": 15.0})
    assert scenario_warnings(ok) == []
    flat = load_scenario("paper_case1_fsmc_all", {"controller.slope.singletons.M": 0.15})
    assert [x.split(":")[0] for x in scenario_warnings(flat)] == ["controller.slope.singletons"]
    args = ["validate", "paper_case1_fsmc_all", "--set", "controller.gain.singletons.S=30"]
    assert cli.main(args) == 0
    assert "warning: controller.gain.singletons:" in capsys.readouterr().err
    assert cli.main([*args, "--strict"]) == 2


def test_a_target_above_the_surface_warns() -> None:
    up = {"plant.surface": True, "reference.z_final": -2.0}
    (w,) = scenario_warnings(load_scenario("paper_case1_smc", up))
    assert w.startswith("reference.z_final: -2 m is above the surface")
    no_surface = load_scenario("paper_case1_smc", {"reference.z_final": -2.0})
    assert scenario_warnings(no_surface) == []  # the paper's plant has no surface
    sine = {"plant.surface": True, "reference.kind": "sine", "reference.offset": 1.0}
    (w,) = scenario_warnings(load_scenario("paper_case1_smc", sine))  # 1 m +- 2 m
    assert w.startswith("reference.offset - |reference.amplitude|: -1 m")
    assert scenario_warnings(load_scenario("paper_case1_smc", {"plant.surface": True})) == []
