"""Tuning: the constrained optimum on an exact model, validation, determinism, resume, errors."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

import fuzzysmc
from fuzzysmc.cli import main
from fuzzysmc.scenario import ScenarioError, scenario_from_dict
from fuzzysmc.tune import make_problem, run_tune, tune

pytest.importorskip("cma")
pytest.importorskip("pymoo")
pytest.importorskip("pyarrow")

LIMIT = 300.0  # N, the peak-thrust constraint


def _exact() -> fuzzysmc.Scenario:
    """Paper case 1 without noise, a 20 s horizon: the controller's model is exact."""
    sc = fuzzysmc.load_scenario("suite_paper_case1")
    return sc.with_overrides({"disturbance.sigma": 0.0, "simulation.t_final": 20.0})


def _k_problem(sc: fuzzysmc.Scenario, **kw: object) -> object:
    data = sc.to_dict()
    data["tune"] = {"space": {"smc": {"lam": 0.2, "phi": 0.01, "k": {"low": 1.0, "high": 1000.0}}}}
    return make_problem(scenario_from_dict(data), "smc", **kw)  # type: ignore[arg-type]


def test_finds_the_peak_thrust_constrained_optimum_within_2_percent(tmp_path: Path) -> None:
    sc = _exact()
    problem = _k_problem(sc, constraints=[f"u_peak <= {LIMIT}"], samples=1, validation=1)

    def peak(k: float) -> float:  # independent oracle: the python backend, one run
        run = sc.with_overrides({"controller.k": k, "simulation.backend": "python"})
        return fuzzysmc.compute_metrics(fuzzysmc.simulate(run)).u_peak - LIMIT

    k_star = brentq(peak, 1.0, 1000.0, xtol=1e-6)
    iae = [
        fuzzysmc.compute_metrics(fuzzysmc.simulate(sc.with_overrides({"controller.k": k}))).iae
        for k in (0.5 * k_star, k_star)
    ]
    assert iae[1] < iae[0]  # IAE falls with K until the constraint binds
    h, s = tune(problem, tmp_path / "t", budget=60, seed=3, figures=False)  # type: ignore[arg-type]
    k_tuned = s["tuned"]["values"]["k"]
    assert s["tuned"]["training"]["feasible"]
    assert abs(k_tuned - k_star) / k_star < 0.02
    iae_tuned = s["tuned"]["training"]["objectives"][0]
    assert abs(iae_tuned - iae[1]) / iae[1] < 0.02


def test_constraints_hold_on_the_validation_set(tmp_path: Path) -> None:
    sc = fuzzysmc.load_scenario("montecarlo_paper").with_overrides({"simulation.t_final": 20.0})
    problem = make_problem(
        sc, "smc", constraints=["u_peak <= 350", "diverged == 0"], samples=4, validation=8, seed=1
    )
    _, s = tune(problem, tmp_path / "v", budget=24, seed=0, figures=False)
    assert s["tuned"]["training"]["feasible"]
    v = s["tuned"]["validation"]
    assert v["feasible"]
    assert max(v["per_run"]["u_peak"]) <= 350.0 and sum(v["per_run"]["diverged"]) == 0


def _small(tmp: Path, name: str, budget: int, **kw: object) -> object:
    sc = _exact().with_overrides({"disturbance.sigma": 5.0, "simulation.t_final": 10.0})
    problem = make_problem(sc, "smc", samples=2, validation=0, seed=4)
    return run_tune(problem, tmp / name, budget=budget, seed=9, **kw)  # type: ignore[arg-type]


def test_same_seed_same_history_and_worker_independence(tmp_path: Path) -> None:
    a = _small(tmp_path, "a", 16)
    b = _small(tmp_path, "b", 16)
    c = _small(tmp_path, "c", 16, workers=2)
    for other in (b, c):
        assert np.array_equal(a.units, other.units)  # type: ignore[attr-defined]
        assert np.array_equal(a.metrics, other.metrics, equal_nan=True)  # type: ignore[attr-defined]


@pytest.mark.parametrize(
    "name", ["suite_paper_case1", "suite_realistic_thrust", "suite_sensor_10hz", "montecarlo_paper"]
)
def test_batched_evaluation_is_bit_identical_to_the_monte_carlo_evaluator(
    name: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The tuner's own C batching (runs converted once, candidates on threads) against the Monte
    Carlo evaluator it replaces (metrics-only runs, traced thrust-limited runs, estimators)."""
    from fuzzysmc.tune import problem as tp
    from fuzzysmc.tune.problem import COLUMNS, evaluate_candidates, reference_metrics

    def no_fallback(*args: object, **kw: object) -> None:
        raise AssertionError("the fast path fell back to the Monte Carlo evaluator")

    monkeypatch.setattr(tp, "reference_metrics", no_fallback)
    sc = fuzzysmc.load_scenario(name).with_overrides({"simulation.t_final": 4.0})
    rng = np.random.default_rng(7)
    for kind in ("smc", "fsmc", "pid", "super_twisting", "integral_smc", "cascaded"):
        p = make_problem(sc, kind, samples=3, validation=2, seed=11)
        units = [p.start_unit(), *(list(rng.uniform(0.0, 1.0, p.dim)) for _ in range(2))]
        for runs in (list(p.train_runs()), list(p.validation_runs())):
            ref = reference_metrics(p, units, runs, threads=1)
            assert np.isfinite(ref[:, :, COLUMNS.index("iae")]).all(), (name, kind)
            for threads in (1, 2, 3):
                got = evaluate_candidates(p, units, runs, threads=threads)
                assert got.tobytes() == ref.tobytes(), (name, kind, threads)


def test_the_python_backend_falls_back_to_the_monte_carlo_evaluator() -> None:
    from fuzzysmc.tune.problem import evaluate_candidates, reference_metrics

    sc = _exact().with_overrides({"simulation.t_final": 1.0})
    p = make_problem(sc, "smc", samples=2, validation=0, backend="python")
    units = [p.start_unit(), [0.3] * p.dim]
    got = evaluate_candidates(p, units, [0, 1], threads=2)
    assert got.tobytes() == reference_metrics(p, units, [0, 1]).tobytes()
    c = make_problem(sc, "smc", samples=2, validation=0, backend="c")
    assert np.allclose(got, evaluate_candidates(c, units, [0, 1]), rtol=1e-9, equal_nan=True)


def test_resume_is_identical_to_an_uninterrupted_run(tmp_path: Path) -> None:
    full = _small(tmp_path, "full", 20)
    _small(tmp_path, "part", 9)  # stopped after 9 evaluations (mid-generation)
    resumed = _small(tmp_path, "part", 20, resume=True)
    assert resumed.computed < 20  # type: ignore[attr-defined]
    assert np.array_equal(full.units, resumed.units)  # type: ignore[attr-defined]
    assert np.array_equal(full.penalised, resumed.penalised)  # type: ignore[attr-defined]
    assert full.metrics.tobytes() == resumed.metrics.tobytes()  # type: ignore[attr-defined]


def test_nsga2_gives_a_front(tmp_path: Path) -> None:
    sc = _exact().with_overrides({"simulation.t_final": 10.0})
    problem = make_problem(sc, "smc", objectives=["iae", "effort"], samples=1, validation=1)
    _, s = tune(problem, tmp_path / "n", budget=24, method="nsga2", popsize=8, figures=True)
    assert len(s["pareto"]["evals"]) >= 1 and s["pareto"]["hypervolume"] > 0.0
    assert (tmp_path / "n" / "plots" / "pareto.png").exists()
    assert fuzzysmc.load_scenario(str(tmp_path / "n" / "tuned.toml")).controller.kind == "smc"


@pytest.mark.parametrize(
    ("tune_table", "key"),
    [
        ({"space": {"smc": {"kk": 1.0}}}, "tune.space.smc.kk"),
        ({"space": {"smc": {"k": {"low": 5.0, "high": 1.0}}}}, "tune.space.smc.k"),
        ({"space": {"smc": {"k": {"low": 0.0, "high": 1.0}}}}, "tune.space.smc.k.low"),
        ({"space": {"smc": {"k": {"low": 1.0, "high": "x"}}}}, "tune.space.smc.k.high"),
        ({"space": {"nope": {}}}, "tune.space.nope"),
        ({"constraints": ["u_peak >= 3"]}, "tune.constraints[0]"),
        ({"objective": "mean(iaee)"}, "tune.objective"),
        ({"budgett": 3}, "tune.budgett"),
    ],
)
def test_malformed_space_or_constraint_exits_2_naming_the_key(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], tune_table: dict[str, object], key: str
) -> None:
    import tomli_w

    data = _exact().to_dict()
    data["tune"] = tune_table
    with pytest.raises(ScenarioError, match=key.replace("[", r"\[").replace("]", r"\]")):
        scenario_from_dict(data)
    path = tmp_path / "bad.toml"
    path.write_text(tomli_w.dumps(data))
    code = main(["tune", str(path), "--controller", "smc", "--out", str(tmp_path / "o")])
    assert code == 2
    err = capsys.readouterr().err
    assert key in err and "Traceback" not in err


@pytest.mark.parametrize(
    ("flag", "value"),
    [("--constraint", "u_peak <="), ("--constraint", "chatter <= 3"), ("--objective", "foo")],
)
def test_bad_flags_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], flag: str, value: str
) -> None:
    code = main(
        [
            "tune",
            "suite_paper_case1",
            "--controller",
            "smc",
            flag,
            value,
            "--out",
            str(tmp_path / "o"),
        ]
    )
    assert code == 2
    assert flag in capsys.readouterr().err


def test_every_kind_round_trips_its_hand_picked_point() -> None:
    sc = _exact()
    for kind in ("smc", "fsmc", "pid", "super_twisting", "integral_smc", "cascaded"):
        p = make_problem(sc, kind, samples=1, validation=0)
        assert p.controller(p.start_unit()) == p.start, kind
        inner = p.controller([0.5] * p.dim)
        assert replace(inner, kind=p.start.kind).kind == kind or kind == "fsmc"
        if kind == "fsmc":  # monotone singletons at any point of the cube
            for t in (inner.slope, inner.intercept, inner.gain):
                assert t is not None
                vals = [v for _, v in t.singletons]
                assert vals == sorted(vals)


def test_tune_suite_writes_a_leaderboard_and_fronts(tmp_path: Path) -> None:
    from fuzzysmc.tune.suite import run_tune_suite

    md = run_tune_suite(
        tmp_path / "ts",
        scenarios=["paper_case1"],
        kinds=["smc", "fsmc"],
        budget=6,
        samples=1,
        validation=4,
        constraints=["u_peak <= 500"],
        seed=2,
    )
    text = md.read_text()
    assert "| paper_case1 | smc | iae |" in text and "| paper_case1 | fsmc | iae |" in text
    assert "Tuned fsmc minus tuned smc" in text
    assert (tmp_path / "ts" / "plots" / "pareto_paper_case1.png").exists()
    for kind in ("smc", "fsmc"):
        assert (tmp_path / "ts" / "paper_case1" / kind / "tuned.toml").exists()


def test_a_missing_extra_is_named(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "cma", None)  # import cma now fails
    code = main(
        [
            "tune",
            "suite_paper_case1",
            "--controller",
            "smc",
            "--budget",
            "3",
            "--samples",
            "1",
            "--validation",
            "0",
            "--out",
            str(tmp_path / "o"),
        ]
    )
    assert code == 2
    assert "fuzzysmc[tune]" in capsys.readouterr().err


def test_an_existing_run_needs_resume(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    args = [
        "tune",
        "suite_paper_case1",
        "--controller",
        "smc",
        "--budget",
        "3",
        "--samples",
        "1",
        "--validation",
        "0",
        "--no-figures",
        "--out",
        str(tmp_path / "o"),
    ]
    assert main(args) == 0
    assert main(args) == 2
    assert "--resume" in capsys.readouterr().err
    assert main([*args, "--resume"]) == 0


def test_the_tune_section_round_trips_through_toml(tmp_path: Path) -> None:
    import tomli_w

    data = _exact().to_dict()
    data["tune"] = {
        "objective": ["cvar90(iae + 0.01*effort)", "max(chattering)"],
        "constraints": ["u_peak <= 400", "diverged == 0", "thrust_max = 120"],
        "samples": 4,
        "validation": 8,
        "budget": 50,
        "method": "nsga2",
        "seed": 3,
        "space": {"fsmc": {"gain.s": {"low": 1.0, "high": 50.0, "scale": "linear"}, "phi": 0.02}},
    }
    sc = scenario_from_dict(data)
    path = tmp_path / "t.toml"
    path.write_text(tomli_w.dumps(sc.to_dict()))
    again = fuzzysmc.load_scenario(str(path))
    assert again.digest() == sc.digest() and again.tune == sc.tune and again.tune is not None
    assert again.tune.objectives[0].stat == "cvar" and again.tune.objectives[0].alpha == 0.9
    problem = make_problem(again, "fsmc")
    assert problem.study.base.actuator.thrust_max == 120.0  # applied, not checked
    assert [c.text for c in problem.constraints] == ["u_peak <= 400", "diverged == 0"]
    gain_s = next(p for p in problem.space if p.name == "gain.s")
    assert (gain_s.low, gain_s.high, gain_s.scale) == (1.0, 50.0, "linear")
    assert problem.dim == len(problem.space) - 1  # phi is fixed


def test_a_fully_fixed_space_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    import tomli_w

    data = _exact().to_dict()
    data["tune"] = {"space": {"smc": {"lam": 0.2, "k": 20.0, "phi": 0.01}}}
    path = tmp_path / "fixed.toml"
    path.write_text(tomli_w.dumps(data))
    code = main(
        [
            "tune",
            str(path),
            "--controller",
            "smc",
            "--budget",
            "4",
            "--samples",
            "1",
            "--out",
            str(tmp_path / "o"),
        ]
    )
    assert code == 2
    assert "nothing to tune" in capsys.readouterr().err
