"""Per-run sampling: reproducible run by run, inside the declared bounds, paired across controllers."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzysmc
from fuzzysmc.montecarlo import make_study
from fuzzysmc.montecarlo.sampling import PARAM_COLUMNS, auto_chunk_size, run_seed_sequence
from fuzzysmc.montecarlo.spec import PlantVariation, Range, VarySpec
from fuzzysmc.scenario import ScenarioError


@given(root=st.integers(0, 2**63 - 1), run=st.integers(0, 500), extra=st.integers(1, 50))
@settings(max_examples=30, deadline=None)
def test_run_seed_is_the_spawned_child(root: int, run: int, extra: int) -> None:
    child = np.random.SeedSequence(root).spawn(run + extra)[run]
    mine = run_seed_sequence(root, run)
    assert np.array_equal(child.generate_state(4), mine.generate_state(4))


def test_run_does_not_depend_on_the_number_of_runs(small_scenario: fuzzysmc.Scenario) -> None:
    a = make_study(small_scenario, runs=10)
    b = make_study(small_scenario, runs=5000)
    for i in (0, 3, 9):
        assert a.sample(i) == b.sample(i)
    assert a.sample(1) != a.sample(2)


def test_values_stay_inside_the_declared_bounds(small_scenario: fuzzysmc.Scenario) -> None:
    study = make_study(small_scenario, runs=400)
    t = np.linspace(0.0, 40.0, 801)
    signs = set()
    for i in range(study.runs):
        v = study.sample(i).values
        m = v["plant.mass"] * (
            1 + v["plant.mass_amplitude"] * np.sin(2 * np.pi * t / v["plant.mass_period"])
        )
        assert np.all(m >= 45.0 - 1e-9) and np.all(m <= 55.0 + 1e-9)
        assert 5.0 <= v["plant.mass_period"] <= 20.0
        assert 225.0 <= v["plant.damping"] <= 275.0 and v["plant.damping_amplitude"] == 0.0
        assert 0.0 <= v["disturbance.sigma"] <= 8.0 and -3.0 <= v["disturbance.bias"] <= 3.0
        assert 5.0 <= v["plant.z0"] <= 8.0 and v["reference.z_start"] == v["plant.z0"]
        change = v["reference.z_final"] - v["reference.z_start"]
        assert 0.5 <= abs(change) <= 1.5
        signs.add(math.copysign(1.0, change))
        assert v["actuator.thrust_max"] in (60.0, math.inf)
        assert set(v) == set(PARAM_COLUMNS[1:])
    assert signs == {1.0, -1.0}


@given(
    low=st.floats(1.0, 1000.0),
    width=st.floats(0.0, 1000.0),
    u=st.lists(st.floats(0.0, 1.0, exclude_max=True), min_size=3, max_size=3),
)
@settings(max_examples=100, deadline=None)
def test_sine_profiles_never_leave_their_bounds(low: float, width: float, u: list[float]) -> None:
    from fuzzysmc.montecarlo.sampling import _plant_draw

    var = PlantVariation(low, low + width, "sine", Range.uniform(1.0, 2.0))
    p0, a, period = _plant_draw(var, 0.0, 0.0, 0.0, u)
    assert 0.0 <= a < 1.0 and 1.0 <= period <= 2.0
    assert p0 * (1 - a) >= low * (1 - 1e-12) and p0 * (1 + a) <= (low + width) * (1 + 1e-12)


def test_one_more_varied_quantity_leaves_the_others_alone(
    small_scenario: fuzzysmc.Scenario,
) -> None:
    mc = small_scenario.montecarlo
    assert mc is not None
    fewer = replace(small_scenario, montecarlo=replace(mc, vary=replace(mc.vary, sigma=None)))
    a, b = make_study(small_scenario), make_study(fewer)
    for i in range(5):
        va, vb = a.sample(i).values, b.sample(i).values
        assert vb["disturbance.sigma"] == small_scenario.disturbance.sigma
        assert {k: v for k, v in va.items() if k != "disturbance.sigma"} == {
            k: v for k, v in vb.items() if k != "disturbance.sigma"
        }


def test_fixed_seed_mode_uses_the_scenario_seed(small_scenario: fuzzysmc.Scenario) -> None:
    mc = small_scenario.montecarlo
    assert mc is not None
    sc = replace(small_scenario, montecarlo=replace(mc, vary=VarySpec(seed="fixed")))
    study = make_study(sc)
    assert {study.sample(i).seed for i in range(5)} == {small_scenario.seed}
    assert study.sample(0).values["plant.mass"] == small_scenario.plant.mass


def test_directions(small_scenario: fuzzysmc.Scenario) -> None:
    mc = small_scenario.montecarlo
    assert mc is not None
    for direction, sign in (("down", 1.0), ("up", -1.0)):
        sc = replace(
            small_scenario, montecarlo=replace(mc, vary=replace(mc.vary, direction=direction))
        )
        study = make_study(sc)
        for i in range(10):
            v = study.sample(i).values
            assert math.copysign(1.0, v["reference.z_final"] - v["reference.z_start"]) == sign


def test_controllers_selection_and_baseline(small_scenario: fuzzysmc.Scenario) -> None:
    study = make_study(small_scenario)
    assert study.controller_names == ("smc", "fsmc", "pid") and study.baseline == "smc"
    sub = make_study(small_scenario, controllers=["pid", "fsmc"])
    assert sub.controller_names == ("pid", "fsmc") and sub.baseline == "pid"
    with pytest.raises(ScenarioError, match="--controllers: unknown controller 'lqr'"):
        make_study(small_scenario, controllers=["lqr"])
    plain = make_study(fuzzysmc.load_scenario("paper_case2_smc"), runs=3)
    assert plain.controller_names == ("paper_case2_smc",)


def test_step_only_variations_are_refused_for_a_sine() -> None:
    sc = fuzzysmc.load_scenario("paper_case1_smc", overrides={"reference.kind": "sine"})
    mc = fuzzysmc.load_scenario("montecarlo_paper").montecarlo
    assert mc is not None
    sc = replace(
        sc, montecarlo=replace(mc, vary=VarySpec(depth_change=Range.fixed(2.0), direction="up"))
    )
    with pytest.raises(ScenarioError) as info:
        make_study(sc)
    assert any(p.startswith("montecarlo.vary.depth_change") for p in info.value.problems)
    assert any(p.startswith("montecarlo.vary.direction") for p in info.value.problems)


def test_fingerprint(small_scenario: fuzzysmc.Scenario) -> None:
    a = make_study(small_scenario)
    assert a.fingerprint() == make_study(small_scenario).fingerprint()
    for other in (
        make_study(small_scenario, runs=25),
        make_study(small_scenario, seed=12),
        make_study(small_scenario, chunk_size=5),
        make_study(small_scenario, controllers=["smc", "fsmc"]),
        make_study(small_scenario.with_overrides({"simulation.t_final": 3.0})),
    ):
        assert other.fingerprint() != a.fingerprint()


def test_auto_chunk_size_depends_on_the_study_only() -> None:
    assert auto_chunk_size(6000, 10_000) == 666
    assert auto_chunk_size(200, 24) == 3
    assert auto_chunk_size(200, 100_000) == 1000
    assert auto_chunk_size(10**7, 10) == 2


def test_run_scenario_is_a_plain_scenario(small_scenario: fuzzysmc.Scenario) -> None:
    study = make_study(small_scenario)
    sc = study.run_scenario(5, "fsmc")
    assert sc.montecarlo is None and sc.controller == study.controller("fsmc")
    assert sc.seed == study.sample(5).seed and sc.plant.mass == study.sample(5).values["plant.mass"]
