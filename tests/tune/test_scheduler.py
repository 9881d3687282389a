"""``--scheduler ADDR``: tuning and Monte Carlo on a Dask cluster this test starts itself.

A real scheduler and two single-threaded workers are started with the ``dask scheduler`` and
``dask worker`` command lines of ``distributed`` (subprocesses of this interpreter, loopback, a free
port; they exit on their own if the test process dies: ``--idle-timeout`` and ``--death-timeout``),
and the command line is run with ``--scheduler tcp://127.0.0.1:PORT``. The results must be the
same bytes as a run on a local cluster of one worker and in this process: worker-count
independence.
"""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from fuzzysmc.cli import main

distributed = pytest.importorskip("distributed")
pytest.importorskip("cma")
pq = pytest.importorskip("pyarrow.parquet")

START_TIMEOUT = 90.0  # s, for the scheduler and both workers on a busy 2-core machine


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _stop(procs: list[subprocess.Popen[bytes]]) -> None:
    for p in reversed(procs):  # workers first, then the scheduler
        if p.poll() is None:
            p.terminate()
    for p in reversed(procs):
        try:
            p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(timeout=10)


@pytest.fixture(scope="module")
def scheduler(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """Address of a running scheduler with two single-threaded worker processes."""
    tmp = tmp_path_factory.mktemp("dask")
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    info = tmp / "scheduler.json"
    logs = [open(tmp / name, "wb") for name in ("scheduler.log", "workers.log")]  # noqa: SIM115
    procs: list[subprocess.Popen[bytes]] = []
    try:
        procs.append(
            subprocess.Popen(
                [
                    *(sys.executable, "-m", "distributed.cli.dask_scheduler"),
                    *("--host", "127.0.0.1", "--port", str(port), "--no-dashboard"),
                    *("--scheduler-file", str(info), "--idle-timeout", "300"),
                ],
                stdout=logs[0],
                stderr=subprocess.STDOUT,
            )
        )
        deadline = time.monotonic() + START_TIMEOUT
        while not info.exists():
            if procs[0].poll() is not None or time.monotonic() > deadline:
                pytest.fail(f"the scheduler did not start: {(tmp / 'scheduler.log').read_text()}")
            time.sleep(0.2)
        assert json.loads(info.read_text())["address"] == address
        procs.append(
            subprocess.Popen(
                [
                    *(sys.executable, "-m", "distributed.cli.dask_worker", address),
                    *("--nworkers", "2", "--nthreads", "1", "--no-dashboard"),
                    *("--host", "127.0.0.1", "--death-timeout", "60"),
                    *("--local-directory", str(tmp / "workers")),
                ],
                stdout=logs[1],
                stderr=subprocess.STDOUT,
            )
        )
        with distributed.Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=START_TIMEOUT)
        yield address
    finally:
        _stop(procs)
        for f in logs:
            f.close()


def _tune(out: Path, *where: str) -> int:
    return main(
        [
            *("tune", "suite_paper_case1", "--controller", "smc"),
            *("--budget", "12", "--samples", "3", "--validation", "2", "--seed", "5"),
            *("--no-figures", "--out", str(out), *where),
        ]
    )


def _history(root: Path) -> list[dict[str, bytes]]:
    """Every generation's columns as raw bytes (bit-identical, NaN included)."""
    files = sorted((root / "history").glob("gen-*.parquet"))
    assert len(files) >= 2
    out = []
    for f in files:
        t = pq.read_table(f)
        out.append({c: np.asarray(t.column(c)).tobytes() for c in t.column_names})
    return out


def test_tune_on_a_scheduler_matches_one_local_worker(scheduler: str, tmp_path: Path) -> None:
    assert _tune(tmp_path / "sched", "--scheduler", scheduler) == 0
    assert _tune(tmp_path / "one", "--workers", "1") == 0
    assert _tune(tmp_path / "here", "--workers", "0") == 0
    ref = _history(tmp_path / "one")
    for other in ("sched", "here"):
        got = _history(tmp_path / other)
        assert len(got) == len(ref)
        assert got == ref, other
        for name in ("tune.json", "tuned.toml"):
            assert (tmp_path / other / name).read_bytes() == (tmp_path / "one" / name).read_bytes()
    summary = json.loads((tmp_path / "sched" / "summary.json").read_text())
    assert scheduler in json.dumps(summary)  # it did run there


def test_montecarlo_on_a_scheduler_matches_this_process(scheduler: str, tmp_path: Path) -> None:
    def study(out: Path, *where: str) -> int:
        return main(
            [
                *("montecarlo", "montecarlo_paper", "--runs", "6", "--controllers", "smc,fsmc_all"),
                *("--set", "simulation.t_final=5.0", "--chunk-size", "2", "--no-report"),
                *("--quiet", "--out", str(out), *where),
            ]
        )

    assert study(tmp_path / "sched", "--scheduler", scheduler) == 0
    assert study(tmp_path / "here", "--workers", "0") == 0
    a = (tmp_path / "sched" / "results.parquet").read_bytes()
    assert a == (tmp_path / "here" / "results.parquet").read_bytes()
