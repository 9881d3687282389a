"""A scenario reads a relative vehicle file from its own folder, and ``fuzzysmc design FILE
--out OUT`` writes the path relative to OUT's folder: the scenario validates from any directory."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from fuzzysmc import cli, load_scenario
from fuzzysmc.scenario import ScenarioError
from fuzzysmc.vehicles import load_vehicle, resolve_vehicle_path

VEHICLE = resolve_vehicle_path("bluerov2_heavy")


@pytest.fixture
def tree(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    (tmp_path / "vehicles").mkdir()
    shutil.copy(VEHICLE, tmp_path / "vehicles" / "mine.toml")
    (tmp_path / "work").mkdir()
    monkeypatch.chdir(tmp_path / "work")
    return tmp_path


def test_design_writes_the_path_from_the_scenario_folder(
    tree: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    assert cli.main(["design", "../vehicles/mine.toml", "--out", "designs/rov.toml"]) == 0
    text = (tree / "work" / "designs" / "rov.toml").read_text()
    assert 'vehicle = "../../vehicles/mine.toml"' in text
    for cwd in (tree, tree / "work", tree / "work" / "designs", tree / "vehicles"):
        monkeypatch.chdir(cwd)
        target = os.path.relpath(tree / "work" / "designs" / "rov.toml")
        assert cli.main(["validate", target]) == 0, capsys.readouterr().err
    sc = load_scenario(tree / "work" / "designs" / "rov.toml")
    assert sc.plant.mass == load_vehicle(VEHICLE).mass  # the vehicle's values, read


def test_design_to_stdout_and_shipped_names_are_kept(tree: Path) -> None:
    assert cli.main(["design", "bluerov2_heavy", "--out", "a/b.toml"]) == 0
    assert 'vehicle = "bluerov2_heavy"' in (tree / "work" / "a" / "b.toml").read_text()


def test_a_missing_vehicle_file_says_where_it_looked(tree: Path) -> None:
    (tree / "work" / "sub").mkdir()
    scenario = tree / "work" / "sub" / "s.toml"
    scenario.write_text('vehicle = "mine.toml"\n')
    (tree / "work" / "mine.toml").write_text(VEHICLE.read_text())  # beside the cwd: not used
    with pytest.raises(ScenarioError) as exc:
        load_scenario(scenario)
    (problem,) = exc.value.problems
    assert problem.startswith("vehicle: no such vehicle file")
    assert str(tree / "work" / "sub" / "mine.toml") in problem
    assert "folder of the scenario file" in problem
