"""Chunk evaluation: deterministic, one row per run x controller, replayable run by run."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pyarrow as pa
import pytest

import fuzzysmc
from fuzzysmc.metrics import METRIC_TABLE
from fuzzysmc.montecarlo import evaluate_chunk, make_study, replay_toml
from fuzzysmc.montecarlo.evaluate import FLOAT_METRICS, classify_failure, table_schema
from fuzzysmc.montecarlo.spec import FailureSpec, Range, VarySpec

from .conftest import assert_tables_identical


def _row(table: pa.Table, run: int, controller: str) -> dict[str, object]:
    rows = [r for r in table.to_pylist() if r["run"] == run and r["controller"] == controller]
    assert len(rows) == 1
    return rows[0]


def test_rows_and_schema(small_scenario: fuzzysmc.Scenario) -> None:
    study = make_study(small_scenario)
    table = evaluate_chunk(study, 1)
    assert table.schema.equals(table_schema())
    assert table.column("run").to_pylist() == [r for r in range(4, 8) for _ in range(3)]
    assert table.column("controller").to_pylist() == ["smc", "fsmc", "pid"] * 4
    # paired: every controller of a run sees the same sampled parameters
    for r in range(4, 8):
        rows = [x for x in table.to_pylist() if x["run"] == r]
        params = [
            {k: v for k, v in x.items() if k.startswith(("plant.", "reference.", "seed"))}
            for x in rows
        ]
        assert params[0] == params[1] == params[2]
    ctrl, status = (table.column(k).to_pylist() for k in ("controller", "status"))
    assert set(status) <= set(fuzzysmc.metrics.STATUSES)
    # a PID has no sliding surface to reach
    assert all(s != "never_reached" for c, s in zip(ctrl, status, strict=True) if c == "pid")


def test_deterministic_and_independent_of_the_chunk_layout(
    small_scenario: fuzzysmc.Scenario,
) -> None:
    a = make_study(small_scenario, runs=12, chunk_size=4)
    b = make_study(small_scenario, runs=12, chunk_size=6)
    ta = pa.concat_tables([evaluate_chunk(a, c) for c in range(a.n_chunks)])
    assert_tables_identical(ta, pa.concat_tables([evaluate_chunk(a, c) for c in range(a.n_chunks)]))
    tb = pa.concat_tables([evaluate_chunk(b, c) for c in range(b.n_chunks)])
    assert_tables_identical(ta, tb)


@pytest.mark.parametrize("controller", ["smc", "fsmc", "pid"])
def test_a_row_replays_exactly(small_scenario: fuzzysmc.Scenario, controller: str) -> None:
    study = make_study(small_scenario)
    table = evaluate_chunk(study, 2)
    run = 9
    sc = fuzzysmc.parse_scenario(replay_toml(study, run, controller))
    assert sc.digest() == study.run_scenario(run, controller).digest()
    m = fuzzysmc.compute_metrics(fuzzysmc.simulate(sc, backend="python"))
    row = _row(table, run, controller)
    for name in FLOAT_METRICS[:-1]:
        got, want = getattr(m, name), row[name]
        assert (math.isnan(got) and math.isnan(want)) or got == want, name
    assert m.status == row["status"]


def test_failure_classes(small_scenario: fuzzysmc.Scenario) -> None:
    mc = small_scenario.montecarlo
    assert mc is not None
    weak = replace(
        small_scenario,
        montecarlo=replace(
            mc, vary=VarySpec(thrust_max=Range.fixed(3.0)), failure=FailureSpec(0.3)
        ),
    )
    study = make_study(weak, runs=4, chunk_size=4)
    table = evaluate_chunk(study, 0)
    sat = np.asarray(table.column("saturated_fraction").to_numpy())
    assert np.all(sat > 0.3)
    assert set(table.column("failure").to_pylist()) <= {"saturated", "never_reached"}
    assert (
        "saturated" in table.column("failure").to_pylist()
        or "never_reached" in table.column("failure").to_pylist()
    )


def test_classify_failure_order() -> None:
    base = fuzzysmc.Metrics(*([1.0] * len(METRIC_TABLE)), status="ok")  # type: ignore[arg-type]
    f = FailureSpec(0.5)
    assert classify_failure(base, 0.9, f) == "saturated"
    assert classify_failure(base, 0.1, f) == "none"
    assert classify_failure(replace(base, status="diverged"), 0.9, f) == "diverged"
    assert classify_failure(replace(base, status="never_reached"), 0.0, f) == "never_reached"
    # a PID has no sliding surface: its status says whether it entered the band
    assert classify_failure(replace(base, status="never_in_band"), 0.0, f) == "never_reached"
    assert classify_failure(replace(base, t_reach=math.nan), 0.0, f) == "none"
    # the band counts for every controller
    assert classify_failure(replace(base, t_band=math.nan), 0.0, f) == "never_reached"


def test_status_of_a_pid_in_both_backends() -> None:
    """One status rule (fuzzysmc.metrics.run_status) for full traces and the C metrics-only batch:
    a PID that settles is ``ok`` and has no reaching time; one held away from the set point is
    ``never_in_band``."""
    from fuzzysmc.montecarlo.evaluate import simulate_metrics

    settles = fuzzysmc.load_scenario(
        "paper_case1_smc", overrides={"controller.kind": "pid", "disturbance.sigma": 0.0}
    )
    held = fuzzysmc.load_scenario(
        "paper_case1_smc",
        overrides={"controller.kind": "pid", "disturbance.sigma": 0.0, "simulation.t_final": 5.0},
    )
    backends = ["python", "c"] if fuzzysmc.cbackend.available() else ["python"]
    for backend in backends:
        ok, never = (simulate_metrics([sc], backend)[0].metrics for sc in (settles, held))
        assert (ok.status, never.status) == ("ok", "never_in_band"), backend
        assert math.isfinite(ok.t_band) and math.isnan(never.t_band)
        assert math.isnan(ok.t_reach) and math.isnan(ok.rms_after_reach)


def test_c_backend_agrees_with_python(small_scenario: fuzzysmc.Scenario) -> None:
    from fuzzysmc import cbackend

    if not cbackend.available():
        pytest.skip("the C backend is not built here")
    py = make_study(small_scenario, runs=8, chunk_size=8, backend="python")
    c = make_study(small_scenario, runs=8, chunk_size=8, backend="c")
    assert py.fingerprint() != c.fingerprint()  # a study is never half python, half C
    tp, tc = evaluate_chunk(py, 0), evaluate_chunk(c, 0)
    assert_tables_identical(tc, evaluate_chunk(c, 0, threads=2))  # threads never change a row
    assert tp.column("status").to_pylist() == tc.column("status").to_pylist()
    assert tp.column("failure").to_pylist() == tc.column("failure").to_pylist()
    for name in FLOAT_METRICS:
        np.testing.assert_allclose(
            tc.column(name).to_numpy(), tp.column(name).to_numpy(), rtol=1e-9, atol=1e-12
        )
