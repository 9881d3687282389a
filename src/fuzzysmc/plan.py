"""Compiled plans: a scenario converted once to everything a run needs.

:func:`compile` resolves the backend and, for the C backend, builds the tuners' fuzzy systems, the
runtime's structs, the held noise and the realism arrays once (:func:`fuzzysmc.cbackend.prepare`),
so that :meth:`Plan.run` costs one foreign call plus the :class:`~fuzzysmc.result.Result`.
:func:`cached_plan` keeps the last plans, keyed by the scenario digest; ``fuzzysmc.simulate``
uses it. A scenario is immutable, so its digest is computed once per scenario object
(:func:`scenario_digest`).
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from dataclasses import dataclass, replace
from typing import Literal

from fuzzysmc.build import build_controller, build_estimator, resolved_noise_std
from fuzzysmc.cbackend import (
    CBackendUnavailable,
    PreparedRuns,
    available,
    prepare,
    require,
    unsupported,
)
from fuzzysmc.result import Result
from fuzzysmc.scenario import Scenario
from fuzzysmc.simulate import RunSpec, simulate_runs

__all__ = [
    "BackendChoice",
    "Plan",
    "batch_key",
    "c_supports",
    "cached_plan",
    "compile",
    "resolve_backend",
    "run_spec",
    "scenario_digest",
    "scenario_run",
]

BackendChoice = Literal["auto", "python", "c"]

_DIGEST_SLOTS = 256
_PLAN_SLOTS = 16
_DIGESTS: OrderedDict[int, tuple[Scenario, str]] = OrderedDict()  # id -> (the object, digest)
_PLANS: OrderedDict[tuple[str, str], Plan] = OrderedDict()  # (digest, backend choice) -> plan
_LOCK = threading.Lock()  # both caches may be used from several threads (Dask workers)


def scenario_digest(scenario: Scenario) -> str:
    """:meth:`Scenario.digest`, computed once per scenario object (scenarios are frozen)."""
    key = id(scenario)
    hit = _DIGESTS.get(key)
    if hit is not None and hit[0] is scenario:
        return hit[1]
    digest = scenario.digest()
    with _LOCK:
        _DIGESTS[key] = (scenario, digest)  # holding the object keeps its id from being reused
        if len(_DIGESTS) > _DIGEST_SLOTS:
            _DIGESTS.popitem(last=False)
    return digest


def scenario_run(scenario: Scenario) -> RunSpec:
    """The scenario's run (plant, actuator, disturbance, reference, seed, sensor), no metadata."""
    sc = scenario
    return RunSpec(
        plant=sc.plant,
        actuator=sc.actuator,
        disturbance=sc.disturbance,
        reference=sc.reference,
        seed=sc.seed,
        sensor=sc.sensor,
    )


def run_spec(scenario: Scenario, digest: str | None = None) -> RunSpec:
    """The scenario's run (:func:`scenario_run`) with its metadata (``scenario``, ``controller``,
    ``scenario_sha256``)."""
    sc = scenario
    meta = {
        "scenario": sc.name,
        "controller": sc.controller.label,
        "scenario_sha256": digest if digest is not None else scenario_digest(sc),
    }
    return replace(scenario_run(sc), meta=meta)


def c_supports(scenario: Scenario) -> bool:
    """Whether the C runtime implements every feature of ``scenario``."""
    return not unsupported(scenario.controller, [run_spec(scenario)], scenario.estimator)


def batch_key(scenario: Scenario) -> tuple[object, ...]:
    """Scenarios with equal keys run in one batch: same controller, estimator (with its resolved
    ``noise_std``, which may follow each run's sensor), time grid and C support."""
    est = scenario.estimator
    if est.kind in ("kalman", "model"):  # the filter's R may follow the run's own sensor
        est = replace(est, noise_std=resolved_noise_std(est, scenario.sensor))
    return (repr(scenario.controller), repr(est), scenario.simulation.timing, c_supports(scenario))


def resolve_backend(scenario: Scenario, backend: BackendChoice | None = None) -> str:
    """The backend a scenario will run on.

    ``"auto"`` picks ``"c"`` when the compiled runtime is installed and implements every feature
    of the scenario, else ``"python"``; ``"c"`` raises
    :class:`~fuzzysmc.cbackend.CBackendUnavailable` with the reason when it cannot.
    """
    choice = backend or scenario.simulation.backend
    if choice == "python":
        return "python"
    if choice == "c":
        require()
        reasons = unsupported(scenario.controller, [run_spec(scenario)], scenario.estimator)
        if reasons:
            raise CBackendUnavailable(
                "the C runtime does not implement " + ", ".join(reasons) + "; use backend='python'"
            )
        return "c"
    if not available():
        return "python"
    return "c" if c_supports(scenario) else "python"


@dataclass(frozen=True)
class Plan:
    """A scenario compiled for one backend; :meth:`run` simulates it (the same result every
    time). Build one with :func:`compile`."""

    scenario: Scenario
    digest: str
    backend: str
    """``"c"`` or ``"python"``."""
    spec: RunSpec
    prepared: PreparedRuns | None
    """The C batch (``backend == "c"``), else None."""

    def run(self) -> Result:
        """Simulate the scenario; ``meta["backend"]`` names the backend."""
        if self.prepared is not None:
            res = self.prepared.results()[0]
        else:
            sc = self.scenario
            timing = sc.simulation.timing
            ctrl = build_controller(sc.controller, timing.dt)
            est = build_estimator(sc.estimator, sc.sensor, sc.controller.nominal, timing.dt)
            res = simulate_runs(ctrl, [self.spec], timing, phi=sc.controller.phi, estimator=est)[0]
        res.meta["backend"] = self.backend
        return res


def compile(scenario: Scenario, backend: BackendChoice | None = None) -> Plan:  # noqa: A001
    """Compile ``scenario`` for ``backend`` (default: its ``simulation.backend``).

    Examples
    --------
    >>> import fuzzysmc
    >>> plan = fuzzysmc.compile(fuzzysmc.load_scenario("paper_case1_smc"), backend="python")
    >>> plan.backend, plan.run().status
    ('python', 'ok')
    """
    digest = scenario_digest(scenario)
    chosen = resolve_backend(scenario, backend)
    spec = run_spec(scenario, digest)
    prepared = None
    if chosen == "c":
        timing = scenario.simulation.timing
        prepared = prepare(scenario.controller, [spec], timing, scenario.estimator)
    return Plan(scenario, digest, chosen, spec, prepared)


def cached_plan(scenario: Scenario, backend: BackendChoice | None = None) -> Plan:
    """:func:`compile` through a small cache keyed by the scenario digest."""
    key = (scenario_digest(scenario), backend or scenario.simulation.backend)
    with _LOCK:
        plan = _PLANS.get(key)
        if plan is not None:
            _PLANS.move_to_end(key)
            return plan
    plan = compile(scenario, backend)  # outside the lock: two threads may both compile, once
    with _LOCK:
        _PLANS[key] = plan
        if len(_PLANS) > _PLAN_SLOTS:
            _PLANS.popitem(last=False)
    return plan
