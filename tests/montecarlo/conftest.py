"""Fixtures of the Monte Carlo tests: a small study (2 s runs) that exercises every variation."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

import fuzzysmc

SMALL_TOML = """
name = "mc_small"
description = "a small Monte Carlo study for the tests"
seed = 3

[plant]
mass = 50.0
damping = 250.0

[disturbance]
sigma = 5.0
hold = 0.1

[reference]
kind = "step"
z_start = 0.0
z_final = 1.0

[simulation]
dt = 0.01
t_final = 2.0
substeps = 10
backend = "python"

[montecarlo]
runs = 24
seed = 11
chunk_size = 4
baseline = "smc"

[montecarlo.vary]
mass = { low = 45.0, high = 55.0, profile = "sine", period = { low = 5.0, high = 20.0 } }
damping = { low = 225.0, high = 275.0 }
sigma = { low = 0.0, high = 8.0 }
bias = { low = -3.0, high = 3.0 }
initial_depth = { low = 5.0, high = 8.0 }
depth_change = { low = 0.5, high = 1.5 }
direction = "random"
thrust_max = { values = [60.0, inf] }

[montecarlo.controllers.smc]
kind = "smc"

[montecarlo.controllers.fsmc]
kind = "fsmc"
slope = {}
gain = {}

[montecarlo.controllers.pid]
kind = "pid"
pid = { kp = 200.0, ki = 10.0, kd = 300.0, u_limit = 100.0 }
"""


@pytest.fixture
def small_toml(tmp_path: Path) -> Path:
    """The small study as a scenario file."""
    p = tmp_path / "mc_small.toml"
    p.write_text(SMALL_TOML, encoding="utf-8")
    return p


@pytest.fixture
def small_scenario() -> fuzzysmc.Scenario:
    """The small study as a Scenario."""
    return fuzzysmc.parse_scenario(SMALL_TOML, "mc_small")


@pytest.fixture(scope="module")
def dask_cluster() -> Iterator[object]:
    """A LocalCluster of 2 single-threaded worker processes on loopback, closed at the end."""
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=":0",
    )
    try:
        yield cluster
    finally:
        cluster.close()


def assert_tables_identical(a: object, b: object) -> None:
    """Two pyarrow tables hold the same columns with bit-identical values (NaN included)."""
    import numpy as np
    import pyarrow as pa

    assert isinstance(a, pa.Table) and isinstance(b, pa.Table)
    assert a.schema.remove_metadata().equals(b.schema.remove_metadata())
    assert a.num_rows == b.num_rows
    for name in a.column_names:
        ca, cb = a.column(name).combine_chunks(), b.column(name).combine_chunks()
        if pa.types.is_floating(ca.type):
            va = np.asarray(ca.to_numpy(zero_copy_only=False), dtype=np.float64).view(np.uint64)
            vb = np.asarray(cb.to_numpy(zero_copy_only=False), dtype=np.float64).view(np.uint64)
            assert np.array_equal(va, vb), name
        else:
            assert ca.to_pylist() == cb.to_pylist(), name
