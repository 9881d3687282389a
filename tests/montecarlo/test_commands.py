"""The montecarlo and report handlers, called directly and (for Ctrl-C) in a subprocess."""

from __future__ import annotations

import json
import os
import shlex
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

import fuzzysmc
from fuzzysmc.cli import main
from fuzzysmc.cli.montecarlo import register
from fuzzysmc.montecarlo import make_study, read_results
from fuzzysmc.montecarlo.evaluate import FLOAT_METRICS


def test_parsers_plug_into_a_cli() -> None:
    import argparse

    parser = argparse.ArgumentParser(prog="fuzzysmc")
    register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["montecarlo", "x", "--runs", "5", "--controllers", "a,b", "--resume"])
    assert args.runs == 5 and args.controllers == ["a", "b"] and args.resume
    assert callable(args.func)
    with pytest.raises(SystemExit):
        parser.parse_args(["montecarlo", "x", "--workers", "2", "--scheduler", "tcp://h:1"])
    args = parser.parse_args(["report", "d", "--resamples", "500"])
    assert args.resamples == 500 and callable(args.func)


def test_study_report_and_rebuild(small_toml: Path, tmp_path: Path, capsys: Any) -> None:
    out = tmp_path / "study"
    code = main(
        [
            "montecarlo",
            str(small_toml),
            "--runs",
            "8",
            "--workers",
            "0",
            "--out",
            str(out),
            "--quiet",
        ]
    )
    assert code == 0, capsys.readouterr().err
    for name in ("results.parquet", "summary.json", "summary.md", "manifest.json"):
        assert (out / name).is_file()
    for name in ("distributions.png", "paired_differences.png", "worst_cases.png"):
        assert (out / "plots" / name).stat().st_size > 1000
    summary = json.loads((out / "summary.json").read_text())
    assert summary["bootstrap"]["seed"] == 11 and summary["bootstrap"]["resamples"] == 2000
    assert set(summary["controllers"]) == {"smc", "fsmc", "pid"}
    assert set(summary["paired"]) == {"fsmc", "pid"}
    c = summary["controllers"]["smc"]
    assert c["runs"] == 8 and 0.0 <= c["failure_rate"] <= 1.0
    assert set(c["metrics"]) == set(FLOAT_METRICS)
    iae = c["metrics"]["iae"]
    assert iae["min"] <= iae["p5"] <= iae["p50"] <= iae["p95"] <= iae["max"]
    lo, hi = summary["paired"]["fsmc"]["metrics"]["iae"]["ci"]
    assert lo <= summary["paired"]["fsmc"]["metrics"]["iae"]["mean"] <= hi
    worst = sorted((out / "worst").glob("*.toml"))
    assert len(worst) == 15  # 5 per controller

    # the report from the table alone, elsewhere, is the same
    alone = tmp_path / "alone"
    alone.mkdir()
    shutil.copy(out / "results.parquet", alone / "results.parquet")
    assert main(["report", str(alone), "--no-plots"]) == 0
    assert (alone / "summary.json").read_bytes() == (out / "summary.json").read_bytes()
    assert (alone / "summary.md").read_bytes() == (out / "summary.md").read_bytes()

    # a worst case replays through the ordinary scenario loader
    first = summary["worst"]["fsmc"][0]
    study = make_study(fuzzysmc.load_scenario(small_toml), runs=8)
    assert first["params"]["seed"] == study.sample(first["run"]).seed  # 63-bit ints survive
    path = out / "worst" / f"run-{first['run']:06d}-fsmc.toml"
    m = fuzzysmc.compute_metrics(fuzzysmc.simulate(fuzzysmc.load_scenario(path), backend="python"))
    assert m.iae == first["metrics"]["iae"]

    # another bootstrap seed changes the intervals, and is recorded
    assert main(["report", str(alone), "--no-plots", "--bootstrap-seed", "5"]) == 0
    other = json.loads((alone / "summary.json").read_text())
    assert other["bootstrap"]["seed"] == 5
    assert other["paired"]["fsmc"]["metrics"]["iae"]["ci"] != [lo, hi]


def test_replay_prints_a_scenario(small_toml: Path, capsys: Any) -> None:
    assert main(["montecarlo", str(small_toml), "--replay", "3", "--controllers", "pid"]) == 0
    text = capsys.readouterr().out
    sc = fuzzysmc.parse_scenario(text)
    assert sc.controller.kind == "pid" and sc.montecarlo is None


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--controllers", "smc,lqr"], "unknown controller 'lqr'"),
        (["--set", "montecarlo.vary.mass.low=-3"], "montecarlo.vary.mass.low"),
        (["--seed", str(2**64)], "--seed: must be in"),
    ],
)
def test_bad_input_exits_2(
    small_toml: Path, tmp_path: Path, capsys: Any, extra: list[str], message: str
) -> None:
    code = main(
        ["montecarlo", str(small_toml), "--workers", "0", "--out", str(tmp_path / "o"), *extra]
    )
    err = capsys.readouterr().err
    assert code == 2 and message.lower() in err.lower(), err


def test_refusals_exit_2(small_toml: Path, tmp_path: Path, capsys: Any) -> None:
    d = tmp_path / "d"
    d.mkdir()
    (d / "x.txt").write_text("mine")
    assert main(["montecarlo", str(small_toml), "--workers", "0", "--out", str(d), "--quiet"]) == 2
    assert "refusing" in capsys.readouterr().err
    assert main(["report", str(tmp_path / "nothing")]) == 2


def test_ctrl_c_then_resume(small_toml: Path, tmp_path: Path) -> None:
    """SIGINT after the first chunk: the finished chunks stay, the message gives the resume command,
    and resuming gives the table of an uninterrupted study."""
    ref = tmp_path / "ref"
    common = ["--runs", "24", "--chunk-size", "2", "--controllers", "smc,fsmc", "--quiet"]
    assert (
        main(
            [
                "montecarlo",
                str(small_toml),
                *common,
                "--workers",
                "0",
                "--out",
                str(ref),
                "--no-report",
            ]
        )
        == 0
    )

    out = tmp_path / "run"
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    argv = [
        "montecarlo",
        str(small_toml),
        *common,
        "--workers",
        "1",
        "--out",
        str(out),
        "--no-report",
    ]
    # `python -m fuzzysmc.cli ARGV`, with Ctrl-C handling restored in case this test
    # runs in a background job (which starts its children with SIGINT ignored)
    boot = (
        "import runpy, signal, sys; signal.signal(signal.SIGINT, signal.default_int_handler); "
        f"sys.argv = ['fuzzysmc'] + {argv!r}; "
        "runpy.run_module('fuzzysmc.cli', run_name='__main__', alter_sys=True)"
    )
    cmd = [sys.executable, "-c", boot]
    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env)
    try:
        deadline = time.monotonic() + 120
        while not list((out / "chunks").glob("chunk-*.parquet")):
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "no chunk appeared"
            time.sleep(0.02)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    saved = sorted((out / "chunks").glob("chunk-*.parquet"))
    assert 1 <= len(saved) < 12, err
    assert not (out / "results.parquet").exists()
    assert "resume with:" in err
    resume = shlex.split(err.split("resume with:")[1].strip().splitlines()[0])
    assert resume[:2] == ["fuzzysmc", "montecarlo"] and resume[-1] == "--resume"
    assert main([*resume[1:], "--workers", "0", "--quiet", "--no-report"]) == 0
    assert (out / "results.parquet").read_bytes() == (ref / "results.parquet").read_bytes()
    table, _ = read_results(out)
    assert table.num_rows == 48


def test_summary_says_how_and_where_runs_fail() -> None:
    """The CLI line names the failure kinds and the sampled parameter they concentrate at."""
    from fuzzysmc.cli.montecarlo import failure_text

    d = {
        "failures": {"diverged": 9, "never_reached": 0, "saturated": 1},
        "failure_driver": {
            "parameter": "plant.damping",
            "direction": "low",
            "failed_range": [228.5, 233.3],
            "all_range": [228.5, 274.5],
        },
    }
    text = failure_text(d)
    assert text.startswith(" (diverged 9, saturated 1: most at low plant.damping, 228.5 to 233.3")
    assert failure_text({"failures": {"diverged": 0}, "failure_driver": None}) == ""
