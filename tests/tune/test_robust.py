"""Robust tuning: the mismatch axis, warm starts, replicates, IPOP restarts and the tasks."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc.cli import main
from fuzzysmc.montecarlo.mismatch import STANDARD
from fuzzysmc.montecarlo.mismatch import apply as apply_mismatch
from fuzzysmc.montecarlo.sampling import make_study
from fuzzysmc.scenario import ScenarioError, scenario_from_dict
from fuzzysmc.scenario.montecarlo import MismatchSpec, Range
from fuzzysmc.tune import make_problem, tune, tune_replicated
from fuzzysmc.tune.definition import warm_fsmc
from fuzzysmc.tune.optimizers import CMAES
from fuzzysmc.tune.problem import COLUMNS
from fuzzysmc.tune.replicates import rank_test, spread
from fuzzysmc.tune.tasks import task_scenario

pytest.importorskip("cma")
pytest.importorskip("pyarrow")


def _short(t_final: float = 10.0) -> fuzzysmc.Scenario:
    sc = fuzzysmc.load_scenario("suite_paper_case1")
    return sc.with_overrides({"simulation.t_final": t_final})


# -- the mismatch axis ---------------------------------------------------------------------------


def test_mismatch_moves_the_plant_not_the_nominal_model_and_keeps_the_other_draws() -> None:
    sc = _short()
    plain = make_study(sc, runs=8, seed=5)
    mc = fuzzysmc.scenario.montecarlo.MonteCarloSpec()
    with_mm = make_study(
        replace(sc, montecarlo=replace(mc, vary=replace(mc.vary, mismatch=STANDARD))),
        runs=8,
        seed=5,
    )
    masses = []
    for r in range(8):
        a, b = plain.sample(r), with_mm.sample(r)
        assert a.values == b.values and a.seed == b.seed  # declaring it changes no other draw
        assert a.mismatch == {} and set(b.mismatch) == set(STANDARD.to_toml())
        run = b.apply(with_mm.base, sc.controller, "x")
        x = b.mismatch
        assert run.plant.mass == pytest.approx(sc.plant.mass * (1.0 + x["mass"]), rel=1e-15)
        assert run.plant.damping == pytest.approx(sc.plant.damping * (1.0 + x["damping"]))
        assert run.plant.net_weight == pytest.approx(sc.plant.net_weight + x["net_weight"])
        assert run.actuator.tau == pytest.approx(x["tau"])
        assert run.sensor is not None and run.sensor.rate == x["sensor_rate"]
        assert run.estimator.kind == "kalman"  # the exact state is measured as on a vehicle
        assert run.controller.nominal == sc.controller.nominal  # the design values are kept
        assert abs(x["mass"]) <= 0.3 and abs(x["thrust_scale"]) <= 0.15
        masses.append(run.plant.mass)
    assert len(set(masses)) == 8
    again = make_study(replace(with_mm.base, montecarlo=None), runs=8, seed=5)
    assert again.sample(3).mismatch == {}


def test_training_and_validation_runs_have_other_mismatch_draws(tmp_path: Path) -> None:
    problem = make_problem(_short(), "smc", samples=3, validation=3, seed=2, mismatch=STANDARD)
    _, s = tune(problem, tmp_path / "t", budget=3, seed=0, figures=False)
    rec = s["mismatch"]
    assert rec["root_seed"] == 2 and len(rec["training"]) == 3 and len(rec["validation"]) == 3
    train = {d["mass"] for d in rec["training"]}
    assert not train & {d["mass"] for d in rec["validation"]}
    saved = json.loads((tmp_path / "t" / "summary.json").read_text())
    assert saved["mismatch"]["training"] == rec["training"]


def test_thrust_scale_scales_the_produced_thrust() -> None:
    sc = _short(5.0).with_overrides({"actuator.thrust_max": 100.0})
    run = apply_mismatch(sc, {"thrust_scale": 0.1})
    assert run.actuator.thrust_map == ((-100.0, -110.00000000000001), (100.0, 110.00000000000001))
    u = np.array([-150.0, -50.0, 0.0, 30.0, 100.0])
    assert np.allclose(run.actuator.thrust(np.clip(u, -100, 100)), 1.1 * np.clip(u, -100, 100))


def test_a_bad_mismatch_names_its_key() -> None:
    data = _short().to_dict()
    data["montecarlo"] = {"vary": {"mismatch": {"mass": {"low": -2.0, "high": 0.3}, "bogus": 1}}}
    with pytest.raises(ScenarioError) as err:
        scenario_from_dict(data)
    text = str(err.value)
    assert "montecarlo.vary.mismatch.mass.low" in text and "montecarlo.vary.mismatch.bogus" in text
    data["montecarlo"] = {"vary": {"mismatch": {"sensor_rate": {"values": [30.0]}}}}
    with pytest.raises(ScenarioError, match=r"mismatch\.sensor_rate.*multiple"):
        make_study(scenario_from_dict(data), runs=2)


def test_the_mismatch_section_round_trips_through_toml() -> None:
    mm = MismatchSpec(mass=Range.uniform(-0.2, 0.1), sensor_rate=Range.choice((50.0, 100.0)))
    sc = _short()
    mc = fuzzysmc.scenario.montecarlo.MonteCarloSpec()
    sc = replace(sc, montecarlo=replace(mc, vary=replace(mc.vary, mismatch=mm)))
    back = scenario_from_dict(sc.to_dict())
    assert back.montecarlo is not None and back.montecarlo.vary.mismatch == mm


# -- warm start ----------------------------------------------------------------------------------


def test_a_fuzzy_controller_warm_started_from_the_tuned_smc_is_never_worse(tmp_path: Path) -> None:
    # the tug: e e_dot > 0 happens, so the intercept tuner acts (a non-zero intercept shows)
    sc = task_scenario(fuzzysmc.load_scenario("suite_paper_case1"), "tug", thrust=400.0)
    sc = sc.with_overrides({"simulation.t_final": 10.0})
    mild = MismatchSpec(mass=Range.uniform(-0.3, 0.3), thrust_scale=Range.uniform(-0.05, 0.05))
    kw = {
        "samples": 3,
        "validation": 0,
        "seed": 4,
        "mismatch": mild,
        "constraints": ["diverged == 0"],
    }
    smc_p = make_problem(sc, "smc", **kw)  # type: ignore[arg-type]
    h_smc, s_smc = tune(smc_p, tmp_path / "smc", budget=16, seed=1, figures=False)
    best = s_smc["tuned"]["eval"]
    assert s_smc["tuned"]["training"]["feasible"]
    iae = COLUMNS.index("iae")
    assert np.isfinite(h_smc.metrics[best][:, iae]).all()  # numbers, not nans, are compared
    smc = smc_p.controller(h_smc.units[best])
    fz_p = make_problem(sc, "fsmc", warm_start=smc, **kw)  # type: ignore[arg-type]
    h, s = tune(fz_p, tmp_path / "fsmc", budget=8, seed=1, figures=False)
    # evaluation 0 is the SMC itself, run as a fuzzy controller (an independent implementation)
    np.testing.assert_allclose(h.metrics[0], h_smc.metrics[best], rtol=1e-9, atol=1e-12)
    assert h.penalised[s["tuned"]["eval"]] <= h_smc.penalised[best] * (1.0 + 1e-12)
    assert s["hand_picked"]["values"]["gain.s"] == smc.k


def test_warm_start_refuses_other_kinds() -> None:
    smc = fuzzysmc.load_scenario("suite_paper_case1").controller
    with pytest.raises(ScenarioError, match="--warm-start"):
        make_problem(_short(), "pid", warm_start=smc)
    with pytest.raises(ScenarioError, match="--warm-start"):
        warm_fsmc(smc, smc)


# -- replicates, rank test, IPOP -----------------------------------------------------------------


def test_rank_test_and_spread_match_scipy_and_numpy() -> None:
    from scipy.stats import mannwhitneyu

    a, b = [3.0, 1.0, 4.0, 1.5, 5.0], [9.0, 2.0, 6.0, 5.5, 3.5, 8.0]
    assert rank_test(a, b) == pytest.approx(mannwhitneyu(a, b).pvalue)
    assert rank_test([1.0], b) is None and rank_test([2.0, 2.0], [2.0, 2.0]) is None
    s = spread([1.0, 2.0, 3.0, math.inf])
    assert s["median"] == 2.5 and s["q3"] == math.inf and s["n"] == 4


def test_replicates_are_independent_runs_on_the_same_runs(tmp_path: Path) -> None:
    problem = make_problem(_short(), "smc", samples=2, validation=2, seed=3)
    data = tune_replicated(problem, tmp_path / "r", replicates=2, seed=5, budget=5, figures=True)
    d = data["replicates"][problem.study.base.name]["kinds"]["smc"]
    assert d["train_objective"]["n"] == 2 and len(d["replicates"]) == 2
    one, _ = tune(problem, tmp_path / "one", budget=5, seed=6, figures=False)
    import pyarrow.parquet as pq

    rep1 = pq.read_table(tmp_path / "r" / "rep-01" / "history.parquet").column("penalised")
    assert rep1.to_pylist() == one.penalised.tolist()  # replicate 1 is seed 5 + 1
    assert (tmp_path / "r" / "plots" / "anytime.png").stat().st_size > 0
    assert "| smc (best) |" in (tmp_path / "r" / "replicates.md").read_text()


def test_ipop_restarts_double_the_population_and_replay_exactly() -> None:
    def run(restarts: int) -> tuple[list[list[float]], int, int]:
        opt = CMAES([0.5, 0.5], seed=3, restarts=restarts)
        asked: list[list[float]] = []
        for _ in range(60):
            pop = opt.ask()
            asked += pop
            opt.tell([], [], [0.0 for _ in pop])  # a flat function: every run stops at once
        return asked, opt.restarts_done, opt.popsize

    asked, done, size = run(2)
    assert done == 2 and size == 4 * CMAES([0.5, 0.5], seed=3).popsize
    assert run(2)[0] == asked
    assert run(0)[1] == 0


# -- tasks and the suite -------------------------------------------------------------------------


def test_tasks_ask_for_small_steps_and_a_tug() -> None:
    sc = fuzzysmc.load_scenario("suite_paper_case1")
    small = task_scenario(sc, "small_steps", thrust=400.0)
    study = make_study(small, runs=20, seed=1)
    sizes = [abs(s.values["reference.z_final"] - 5.0) for s in map(study.sample, range(20))]
    assert min(sizes) >= 0.5 and max(sizes) <= 2.0
    assert small.reference.rate_limit == 0.25
    tug = task_scenario(sc, "tug", thrust=400.0)
    assert tug.plant.payload_drop is not None and tug.plant.payload_drop.delta_buoyancy == -40.0
    assert task_scenario(sc, "step10", thrust=400.0) is sc
    with pytest.raises(ScenarioError, match="--tasks"):
        task_scenario(sc, "loop", thrust=1.0)


def test_tune_suite_replicates_with_warm_start_and_tasks(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "ts"
    code = main(
        [
            "tune-suite", "--scenarios", "paper_case1", "--controllers", "fsmc,smc",
            "--replicates", "2", "--warm-start", "--tasks", "tug", "--budget", "4",
            "--samples", "2", "--validation", "2", "--mismatch", "standard", "--out", str(out),
        ]
    )  # fmt: skip
    assert code == 0, capsys.readouterr().err
    data = json.loads((out / "leaderboard.json").read_text())
    cell = data["replicates"]["paper_case1-tug"]["kinds"]
    assert set(cell) == {"smc", "fsmc"} and cell["fsmc"]["p_vs_smc"] is not None
    for s_rep, f_rep in zip(cell["smc"]["replicates"], cell["fsmc"]["replicates"], strict=True):
        assert f_rep["warm_start"]  # its start is that replicate's tuned smc, as good as it
        assert f_rep["start_train_objective"] == pytest.approx(s_rep["train_objective"], rel=1e-9)
    md = (out / "leaderboard.md").read_text()
    assert "## Replicates" in md and "p vs smc" in md
    assert (out / "plots" / "anytime_paper_case1-tug.png").exists()
    assert (out / "paper_case1-tug" / "fsmc" / "rep-01" / "tuned.toml").exists()


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--replicates", "0"], "--replicates: must be >= 1"),
        (["--mismatch", "huge"], "--mismatch: unknown 'huge'"),
        (["--restarts", "-1"], "--restarts: must be >= 0"),
    ],
)
def test_bad_robust_flags_exit_2(
    argv: list[str], needle: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(
        ["tune", "suite_paper_case1", "--controller", "smc", "--out", str(tmp_path / "o"), *argv]
    )
    assert code == 2
    assert needle in capsys.readouterr().err
    code = main(["tune-suite", "--tasks", "loop", "--out", str(tmp_path / "p")])
    assert code == 2 and "--tasks: unknown task 'loop'" in capsys.readouterr().err
