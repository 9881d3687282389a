"""Every shipped scenario loads, validates and runs a short horizon; the stacked batch of the
reproduction equals the per-controller batches of ``simulate_many``."""

from __future__ import annotations

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc.metrics import METRIC_NAMES
from fuzzysmc.reproduce import Condition, StudyConfig, build_study, run_cells

SHIPPED = sorted(fuzzysmc.list_scenarios())


def test_the_paper_scenarios_are_shipped() -> None:
    for case in (1, 2):
        for c in ("smc", "fsmc_slope", "fsmc_intercept", "fsmc_gain", "fsmc_all"):
            assert f"paper_case{case}_{c}" in SHIPPED
    assert "paper_case1_realistic_thrust" in SHIPPED
    for name, desc in fuzzysmc.list_scenarios().items():
        assert desc, f"{name} has no description"


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_scenario_runs_a_short_horizon(name: str) -> None:
    sc = fuzzysmc.load_scenario(name, overrides={"simulation.t_final": 1.0})
    res = fuzzysmc.simulate(sc, backend="python")
    assert res.status == "ok"
    assert res.n == sc.simulation.timing.n_steps
    assert np.all(np.isfinite(res.traces["z"]))
    m = fuzzysmc.compute_metrics(res).to_dict()
    assert tuple(m) == METRIC_NAMES


def test_realistic_thrust_scenario_respects_its_limit() -> None:
    sc = fuzzysmc.load_scenario(
        "paper_case1_realistic_thrust", overrides={"simulation.t_final": 5.0}
    )
    assert sc.actuator.thrust_max == 80.0
    res = fuzzysmc.simulate(sc, backend="python")
    assert float(np.max(np.abs(res.traces["u_sat"]))) <= 80.0 + 1e-12
    assert float(np.max(np.abs(res.traces["u_cmd"]))) > 80.0  # the controller asks for more


def test_stacked_batch_equals_simulate_many() -> None:
    cfg = StudyConfig(
        n_seeds=2,
        t_final=3.0,
        conditions=(Condition(1, "descend", "zd_minus_z"), Condition(2, "sine", "z_minus_zd")),
    )
    cells = build_study(cfg)
    scenarios = [c.scenario for c in cells]
    stacked, backend = run_cells(scenarios, backend="python", progress=False)
    separate = fuzzysmc.simulate_many(scenarios, backend="python")
    assert backend == "python"
    for a, b in zip(stacked, separate, strict=True):
        for key in ("z", "w", "u_sat", "d"):
            np.testing.assert_array_equal(a.traces[key], b.traces[key])
        np.testing.assert_array_equal(a.signals["s"], b.signals["s"])
        assert a.meta["scenario"] == b.meta["scenario"]


def test_study_shares_disturbance_realisations_across_controllers() -> None:
    cells = build_study(StudyConfig(n_seeds=3, root_seed=7))
    by_seed: dict[tuple[str, int], set[int]] = {}
    for c in cells:
        by_seed.setdefault((c.condition.key, c.seed_index), set()).add(c.scenario.seed)
    assert all(seeds == {7 + i} for (_, i), seeds in by_seed.items())
    kmax = [c for c in cells if c.method.key == "smc_kmax"]
    assert {c.scenario.controller.k for c in kmax} == {30.0}
    sine = [c for c in cells if c.condition.manoeuvre == "sine"]
    for c in sine:
        start = c.scenario.reference.sample(0.0)
        assert c.scenario.plant.z0 == pytest.approx(float(start.z_d[0]))
        assert c.scenario.plant.w0 == pytest.approx(float(start.zd_dot[0]))
    ascend = [c for c in cells if c.condition.manoeuvre == "ascend"]
    assert all(c.scenario.plant.z0 == 10.0 and c.scenario.reference.z_final == 0.0 for c in ascend)
