"""The [montecarlo] section: parsing, defaults, errors that name their keys, round trip."""

from __future__ import annotations

import math

import pytest

import fuzzysmc
from fuzzysmc.montecarlo.spec import MonteCarloSpec, PlantVariation, Range
from fuzzysmc.scenario import ScenarioError, scenario_from_dict

from .conftest import SMALL_TOML


def _problems(text: str) -> list[str]:
    with pytest.raises(ScenarioError) as info:
        fuzzysmc.parse_scenario(text)
    return info.value.problems


def test_shipped_paper_study() -> None:
    sc = fuzzysmc.load_scenario("montecarlo_paper")
    mc = sc.montecarlo
    assert mc is not None
    assert mc.runs == 10_000 and mc.seed == 2024 and mc.baseline == "smc"
    assert [n for n, _ in mc.controllers] == ["smc", "fsmc_all"]
    assert (
        dict(mc.controllers)["fsmc_all"]
        == fuzzysmc.load_scenario("paper_case2_fsmc_all").controller
    )
    assert mc.vary.mass == PlantVariation(45.0, 55.0)
    assert mc.vary.damping == PlantVariation(225.0, 275.0)
    assert (
        sc.simulation.t_final == 60.0 and sc.simulation.dt == 0.01 and sc.simulation.substeps == 10
    )


def test_small_study_values(small_scenario: fuzzysmc.Scenario) -> None:
    mc = small_scenario.montecarlo
    assert mc is not None
    assert mc.vary.mass == PlantVariation(45.0, 55.0, "sine", Range.uniform(5.0, 20.0))
    assert mc.vary.thrust_max == Range.choice((60.0, math.inf))
    assert mc.vary.direction == "random"
    assert set(mc.vary.varied()) >= {"mass", "damping", "sigma", "bias", "seed", "thrust_max"}


def test_scenarios_without_the_section_are_unchanged() -> None:
    sc = fuzzysmc.load_scenario("paper_case2_smc")
    assert sc.montecarlo is None
    assert "montecarlo" not in sc.to_dict()


def test_round_trip(small_scenario: fuzzysmc.Scenario) -> None:
    again = scenario_from_dict(small_scenario.to_dict())
    assert again == small_scenario
    assert again.digest() == small_scenario.digest()


def _with_vary(body: str) -> str:
    head, rest = SMALL_TOML.split("[montecarlo.vary]\n", 1)
    tail = rest[rest.index("[montecarlo.controllers.smc]") :]
    return f"{head}[montecarlo.vary]\n{body}\n\n{tail}"


@pytest.mark.parametrize(
    ("edit", "key"),
    [
        ("mass = { low = -1.0, high = 55.0 }", "montecarlo.vary.mass.low: must be > 0 kg"),
        ("mass = { low = 50.0 }", "montecarlo.vary.mass.high: missing"),
        ("mass = { low = 56.0, high = 55.0 }", "montecarlo.vary.mass.high: must be >= low"),
        ("mass = { low = 45.0, high = 55.0, profile = 'ramp' }", "montecarlo.vary.mass.profile"),
        ("damping = { low = 1.0, high = 2.0, period = 3.0 }", "montecarlo.vary.damping.period"),
        ("sigma = { low = -1.0, high = 2.0 }", "montecarlo.vary.sigma.low: must be >= 0 N"),
        ("sigma = 'loud'", "montecarlo.vary.sigma: expected a table"),
        ("bias = { values = [1.0, 'x'] }", "montecarlo.vary.bias.values[1]"),
        ("bias = { values = [1.0, inf] }", "montecarlo.vary.bias.values[1]: must be finite"),
        ("thrust_max = { values = [0.0] }", "montecarlo.vary.thrust_max.values[0]: must be > 0"),
        ("direction = 'sideways'", "montecarlo.vary.direction: must be one of"),
        ("seed = 3", "montecarlo.vary.seed: must be one of"),
        ("speed = 1.0", "montecarlo.vary.speed: unknown key"),
    ],
)
def test_vary_errors_name_their_key(edit: str, key: str) -> None:
    problems = _problems(_with_vary(edit))
    assert any(p.startswith(key) for p in problems), problems


@pytest.mark.parametrize(
    ("old", "new", "key"),
    [
        ("runs = 24", "runs = 0", "montecarlo.runs: must be >= 1"),
        ("chunk_size = 4", "chunk_size = -4", "montecarlo.chunk_size"),
        ('baseline = "smc"', 'baseline = "lqr"', "montecarlo.baseline: 'lqr' is not one of"),
        ('kind = "pid"', 'kind = "lqr"', "montecarlo.controllers.pid.kind: must be one of"),
        ("seed = 11", "seeds = 11", "montecarlo.seeds: unknown key"),
    ],
)
def test_section_errors_name_their_key(old: str, new: str, key: str) -> None:
    problems = _problems(SMALL_TOML.replace(old, new, 1))
    assert any(p.startswith(key) for p in problems), problems


def test_bad_controller_name() -> None:
    problems = _problems(
        SMALL_TOML.replace("[montecarlo.controllers.pid]", '[montecarlo.controllers."p,d"]')
    )
    assert any(p.startswith("montecarlo.controllers.p,d:") for p in problems), problems


def test_every_problem_is_reported_at_once() -> None:
    text = SMALL_TOML.replace("runs = 24", "runs = -1").replace("low = 45.0", "low = -45.0")
    problems = _problems(text)
    assert len(problems) >= 2


def test_range_rules() -> None:
    assert Range.uniform(1.0, 3.0).sample(0.25) == 1.5
    assert Range.fixed(math.inf).sample(0.3) == math.inf
    assert Range.choice((1.0, 2.0, 3.0)).sample(0.999999) == 3.0
    with pytest.raises(ValueError):
        Range.uniform(2.0, 1.0)
    with pytest.raises(ValueError):
        Range.uniform(0.0, math.inf)
    with pytest.raises(ValueError):
        PlantVariation(10.0, 5.0)
    assert MonteCarloSpec().vary.varied() == ("seed",)
