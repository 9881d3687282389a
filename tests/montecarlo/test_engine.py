"""Dask: the same study on an existing cluster, and with a worker killed mid-study, gives the table
of an uninterrupted single-process study, bit for bit."""

from __future__ import annotations

import os
import signal
from pathlib import Path
from typing import Any

import pytest

import fuzzysmc
from fuzzysmc.montecarlo import make_study, read_results, run_study

from .conftest import SMALL_TOML, assert_tables_identical

pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> tuple[Any, Path]:
    """The small study, 24 runs in 6 chunks, evaluated serially in this process."""
    sc = fuzzysmc.parse_scenario(SMALL_TOML)
    study = make_study(sc, controllers=["smc", "fsmc"])
    out = run_study(study, tmp_path_factory.mktemp("ref") / "s", workers=0)
    return study, out.table


def test_existing_cluster_gives_the_same_table(
    dask_cluster: Any, reference: tuple[Any, Path], tmp_path: Path
) -> None:
    study, ref_table = reference
    out = run_study(study, tmp_path / "s", scheduler=dask_cluster.scheduler_address)
    assert out.engine == dask_cluster.scheduler_address and out.computed == study.n_chunks
    assert out.table.read_bytes() == ref_table.read_bytes()


def test_a_worker_killed_mid_study_is_retried(
    dask_cluster: Any, reference: tuple[Any, Path], tmp_path: Path
) -> None:
    from distributed import Client

    study, ref_table = reference
    with Client(dask_cluster.scheduler_address) as client:
        pids = client.run(os.getpid)
        assert len(pids) == 2
        victim = sorted(pids.values())[0]
        killed: list[int] = []

        def kill_one(chunk: int, done: int, total: int) -> None:
            if not killed and done < total:
                os.kill(victim, signal.SIGKILL)
                killed.append(victim)

        out = run_study(
            study, tmp_path / "s", scheduler=dask_cluster.scheduler_address, on_chunk=kill_one
        )
        assert killed == [victim]
        client.wait_for_workers(2, timeout=60)  # the nanny restarted it
        assert victim not in client.run(os.getpid).values()
    assert out.computed == study.n_chunks
    assert out.table.read_bytes() == ref_table.read_bytes()
    assert_tables_identical(read_results(out.out_dir)[0], read_results(ref_table.parent)[0])


def test_local_cluster_of_two_workers(reference: tuple[Any, Path], tmp_path: Path) -> None:
    study, ref_table = reference
    out = run_study(study, tmp_path / "s", workers=2)
    assert out.engine == "local:2 workers"
    assert out.table.read_bytes() == ref_table.read_bytes()
