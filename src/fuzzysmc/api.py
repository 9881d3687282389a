"""The public entry points: simulate scenarios and compute their metrics."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Literal

from fuzzysmc.build import build_controller, build_estimator, resolved_noise_std
from fuzzysmc.control.base import Controller
from fuzzysmc.metrics import Metrics, compute_metrics
from fuzzysmc.result import Result
from fuzzysmc.scenario import Scenario
from fuzzysmc.simulate import RunSpec, simulate_runs

__all__ = ["compute_metrics", "resolve_backend", "simulate", "simulate_many"]

BackendChoice = Literal["auto", "python", "c"]


def resolve_backend(scenario: Scenario, backend: BackendChoice | None = None) -> str:
    """The backend a scenario will run on.

    ``"auto"`` picks ``"c"`` when the compiled runtime is installed and implements every feature of the
    scenario, else ``"python"``; ``"c"`` raises :class:`~fuzzysmc.cbackend.CBackendUnavailable` with the
    reason when it cannot.
    """
    choice = backend or scenario.simulation.backend
    if choice == "python":
        return "python"
    from fuzzysmc import cbackend

    if choice == "c":
        cbackend.require()
        reasons = cbackend.unsupported(
            scenario.controller, [_run_spec(scenario)], scenario.estimator
        )
        if reasons:
            raise cbackend.CBackendUnavailable(
                "the C runtime does not implement " + ", ".join(reasons) + "; use backend='python'"
            )
        return "c"
    if not cbackend.available():
        return "python"
    return "c" if _c_supports(scenario) else "python"


def _run_spec(sc: Scenario) -> RunSpec:
    return RunSpec(
        plant=sc.plant,
        actuator=sc.actuator,
        disturbance=sc.disturbance,
        reference=sc.reference,
        seed=sc.seed,
        sensor=sc.sensor,
        meta={
            "scenario": sc.name,
            "controller": sc.controller.label,
            "scenario_sha256": sc.digest(),
        },
    )


def _c_supports(sc: Scenario) -> bool:
    """Whether the C runtime implements every feature of ``sc``."""
    from fuzzysmc import cbackend

    return not cbackend.unsupported(sc.controller, [_run_spec(sc)], sc.estimator)


def _group_key(sc: Scenario) -> tuple[object, ...]:
    est = sc.estimator
    if est.kind in ("kalman", "model"):  # the filter's R may follow the run's own sensor
        est = replace(est, noise_std=resolved_noise_std(est, sc.sensor))
    return (repr(sc.controller), repr(est), sc.simulation.timing, _c_supports(sc))


def simulate_many(
    scenarios: Sequence[Scenario],
    *,
    backend: BackendChoice | None = None,
    controller: Controller | None = None,
) -> list[Result]:
    """Simulate several scenarios, batching those that share a controller and a time grid.

    Parameters
    ----------
    scenarios
        The runs; results come back in the same order.
    backend
        ``"python"``, ``"c"`` or ``"auto"``; default: each scenario's ``simulation.backend``.
    controller
        A user-defined controller (python backend only) used instead of the scenarios' own.
    """
    out: list[Result | None] = [None] * len(scenarios)
    groups: dict[tuple[object, ...], list[int]] = {}
    for i, sc in enumerate(scenarios):
        groups.setdefault(_group_key(sc), []).append(i)
    for idx in groups.values():
        first = scenarios[idx[0]]
        timing = first.simulation.timing
        chosen = "python" if controller is not None else resolve_backend(first, backend)
        specs = [_run_spec(scenarios[i]) for i in idx]
        if chosen == "c":
            from fuzzysmc import cbackend

            results = cbackend.simulate_runs(first.controller, specs, timing, first.estimator)
        else:
            ctrl = controller or build_controller(first.controller, timing.dt)
            est = build_estimator(
                first.estimator, first.sensor, first.controller.nominal, timing.dt
            )
            results = simulate_runs(ctrl, specs, timing, phi=first.controller.phi, estimator=est)
        for i, res in zip(idx, results, strict=True):
            res.meta["backend"] = chosen
            out[i] = res
    return [r for r in out if r is not None]


def simulate(
    scenario: Scenario,
    *,
    backend: BackendChoice | None = None,
    controller: Controller | None = None,
) -> Result:
    """Simulate one scenario.

    Examples
    --------
    >>> import fuzzysmc
    >>> res = fuzzysmc.simulate(fuzzysmc.load_scenario("paper_case1_smc"), backend="python")
    >>> res.status, round(float(res.z[-1]), 2)
    ('ok', 10.0)
    """
    return simulate_many([scenario], backend=backend, controller=controller)[0]


def metrics_of(scenario: Scenario, backend: BackendChoice | None = None) -> Metrics:
    """Shorthand: simulate and compute the metrics."""
    return compute_metrics(simulate(scenario, backend=backend))
