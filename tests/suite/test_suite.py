"""The scenario suite: files, pairing, leaderboard consistency, resume, Ctrl-C and bad input.

Small on purpose: 3 runs of 4 s, two scenarios, three controllers, evaluated in this process.
"""

from __future__ import annotations

import csv
import json
import math
import shlex
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc import suite
from fuzzysmc.cli import main
from fuzzysmc.montecarlo import read_results
from fuzzysmc.montecarlo.sampling import PARAM_COLUMNS
from tests.montecarlo.conftest import assert_tables_identical

SCENARIOS = ["paper_case2", "sensor_10hz"]
CONTROLLERS = ["smc", "fsmc_gain", "pid"]
ARGS = [
    "--runs",
    "3",
    "--t-final",
    "4",
    "--scenarios",
    ",".join(SCENARIOS),
    "--controllers",
    ",".join(CONTROLLERS),
    "--workers",
    "0",
    "--quiet",
]


def _suite(out: Path, *extra: str) -> int:
    return main(["suite", *ARGS, "--out", str(out), *extra])


@pytest.fixture(scope="module")
def done(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("suite") / "s"
    assert _suite(out) == 0
    return out


def test_files(done: Path) -> None:
    for name in ("index.md", "leaderboard.md", "leaderboard.csv", "leaderboard.json", "suite.json"):
        assert (done / name).is_file(), name
    for name in ("iae_vs_baseline.png", "chattering_vs_iae.png", "effort_vs_iae.png"):
        assert (done / "plots" / name).stat().st_size > 5000
    for key in SCENARIOS:
        for name in ("results.parquet", "summary.json", "summary.md", "manifest.json"):
            assert (done / "studies" / key / name).is_file()
    assert not list(done.rglob("*.tmp"))
    index = (done / "index.md").read_text()
    assert "leaderboard.md" in index and "plots/effort_vs_iae.png" in index


def test_every_controller_sees_the_same_runs(done: Path) -> None:
    seeds = []
    for key in SCENARIOS:
        table, info = read_results(done / "studies" / key)
        assert info["study"]["controller_order"] == CONTROLLERS
        assert info["study"]["scenario"]["simulation"]["t_final"] == 4.0
        ctrl = np.asarray(table.column("controller").to_pylist())
        run = table.column("run").to_numpy()
        for col in PARAM_COLUMNS:
            v = np.asarray(table.column(col).to_numpy())
            ref = v[ctrl == CONTROLLERS[0]]
            for c in CONTROLLERS[1:]:
                assert np.array_equal(v[ctrl == c], ref), (key, c, col)
                assert np.array_equal(run[ctrl == c], run[ctrl == CONTROLLERS[0]])
        seeds.append(np.asarray(table.column("seed").to_numpy())[ctrl == "smc"])
        assert len(set(seeds[-1].tolist())) == 3  # a new noise seed per run
    assert np.array_equal(seeds[0], seeds[1])  # one root seed: the same runs in every scenario


def test_controllers_follow_the_scenario_table() -> None:
    sc = fuzzysmc.load_scenario(
        "suite_sensor_10hz", overrides={"controller.lam": 0.3, "controller.nominal.mass": 52.0}
    )
    ctrls = dict(suite.suite_controllers(sc))
    assert list(ctrls) == [n for n, _ in suite.SUITE_CONTROLLERS]
    for spec in ctrls.values():
        assert spec.lam == 0.3 and spec.nominal.mass == 52.0
    assert ctrls["smc"].k == 20.0 and ctrls["smc_k30"].k == 30.0
    assert ctrls["fsmc_all"].slope and ctrls["fsmc_all"].intercept and ctrls["fsmc_all"].gain
    assert ctrls["fsmc_gain"].slope is None and ctrls["fsmc_gain"].gain is not None
    assert {ctrls[n].kind for n in ("pid", "super_twisting", "integral_smc", "cascaded")} == {
        "pid",
        "super_twisting",
        "integral_smc",
        "cascaded",
    }


def _close(a: str, b: Any) -> bool:
    if b is None:
        return a == ""
    return float(a) == float(b)


def test_leaderboard_matches_the_study_summaries(done: Path) -> None:
    rows = list(csv.DictReader((done / "leaderboard.csv").open()))
    board = json.loads((done / "leaderboard.json").read_text())
    md = (done / "leaderboard.md").read_text()
    assert [(r["scenario"], r["controller"]) for r in rows] == [
        (k, c) for k in SCENARIOS for c in CONTROLLERS
    ]
    for r in rows:
        s = json.loads((done / "studies" / r["scenario"] / "summary.json").read_text())
        d = s["controllers"][r["controller"]]
        assert int(r["runs"]) == d["runs"] == 3
        assert _close(r["failure_rate"], d["failure_rate"])
        assert _close(r["failure_rate_lo"], d["failure_rate_ci95"][0])
        assert int(r["failures"]) == sum(d["failures"].values())
        for m, _ in suite.LEADERBOARD_METRICS:
            assert _close(r[f"{m}_mean"], d["metrics"][m]["mean"]), (r["controller"], m)
            assert int(r[f"{m}_n"]) == d["metrics"][m]["n"]
            if r[f"{m}_mean"]:
                lo, mean, hi = (float(r[f"{m}_{x}"]) for x in ("lo", "mean", "hi"))
                assert lo <= mean * (1 + 1e-12) + 1e-12 and mean <= hi * (1 + 1e-12) + 1e-12
        if r["controller"] != "smc":
            paired = s["paired"][r["controller"]]["metrics"]["iae"]["mean"]
            base = s["controllers"]["smc"]["metrics"]["iae"]["mean"]
            assert math.isclose(float(r["iae_vs_baseline_pct"]), 100 * paired / base)
        iae = d["metrics"]["iae"]["mean"]
        assert suite.rendering.fmt(iae) in md
    for key in SCENARIOS:
        ranked = [r for r in board["rows"] if r["scenario"] == key and r["rank"] is not None]
        assert all(r["failures"] == 0 for r in ranked)
        ranked.sort(key=lambda r: r["rank"])
        iaes = [r["metrics"]["iae"]["mean"] for r in ranked]
        assert iaes == sorted(iaes)
        assert f"## {key}" in md


def test_refuses_to_overwrite_and_resumes(done: Path, tmp_path: Path, capsys: Any) -> None:
    assert _suite(done) == 2
    assert "pass --resume" in capsys.readouterr().err
    assert _suite(done, "--runs", "4", "--resume") == 2  # argparse: the last --runs wins
    assert "holds a different suite" in capsys.readouterr().err
    # a partial suite: drop one chunk and the final table of one study, then resume
    copy = tmp_path / "copy"
    shutil.copytree(done, copy)
    study = copy / "studies" / "sensor_10hz"
    before, _ = read_results(study)
    (study / "results.parquet").unlink()
    (study / "chunks" / "chunk-000001.parquet").unlink()
    assert _suite(copy, "--resume", "--no-plots") == 0
    after, _ = read_results(study)
    assert_tables_identical(after, before)
    assert (copy / "leaderboard.csv").read_text() == (done / "leaderboard.csv").read_text()


def test_ctrl_c_keeps_the_work_and_says_how_to_resume(
    tmp_path: Path, capsys: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    from fuzzysmc.montecarlo import engine

    real = engine.run_study
    calls = []

    def interrupted(study: Any, out_dir: Any, **kw: Any) -> Any:
        calls.append(study.base.name)
        if len(calls) == 2:
            raise engine.StudyInterrupted(Path(out_dir), 0, study.n_chunks)
        return real(study, out_dir, **kw)

    monkeypatch.setattr(engine, "run_study", interrupted)
    out = tmp_path / "s"
    assert _suite(out, "--no-plots") == 130
    err = capsys.readouterr().err
    assert "interrupted in scenario sensor_10hz" in err and "--resume" in err
    hint = shlex.split(err.strip().splitlines()[-1])
    assert hint[:2] == ["fuzzysmc", "suite"] and hint[-1] == "--resume"
    assert (out / "studies" / "paper_case2" / "results.parquet").is_file()
    monkeypatch.setattr(engine, "run_study", real)
    assert main(hint[1:]) == 0
    assert (out / "leaderboard.md").is_file()


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--scenarios", "paper_case9"], "unknown scenario 'paper_case9'"),
        (["--controllers", "smc,lqr"], "unknown controller 'lqr'"),
        (["--set", "controller.k=-1"], "controller.k"),
        (["--backend", "python", "--set", "plant.mass=0"], "plant.mass"),
    ],
)
def test_bad_input_exits_2(extra: list[str], message: str, tmp_path: Path, capsys: Any) -> None:
    assert _suite(tmp_path / "s", *extra) == 2
    err = capsys.readouterr().err
    assert err.startswith("error:") and message in err
    assert not (tmp_path / "s").exists()


def test_bad_arguments_and_foreign_directory(tmp_path: Path, capsys: Any) -> None:
    assert main(["suite", "--runs", "0", "--out", str(tmp_path / "a")]) == 2
    assert main(["suite", "--t-final", "-1", "--out", str(tmp_path / "a")]) == 2
    foreign = tmp_path / "f"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine")
    assert _suite(foreign) == 2
    assert "not a fuzzysmc suite directory" in capsys.readouterr().err
    assert _suite(tmp_path / "new", "--resume") == 2
    assert "nothing to resume" in capsys.readouterr().err
