"""Building a :class:`~fuzzysmc.tune.problem.TuneProblem` from a scenario and the user's choices."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from fuzzysmc.montecarlo.sampling import make_study
from fuzzysmc.scenario import KINDS, ControllerSpec, Scenario, ScenarioError
from fuzzysmc.scenario.kinds import SPACES, TUNE_KINDS, apply_values, current_values
from fuzzysmc.scenario.montecarlo import MismatchSpec, MonteCarloSpec
from fuzzysmc.scenario.tune import Constraint, Objective, parse_constraint, parse_objective
from fuzzysmc.scenario.tunespace import restrict
from fuzzysmc.suite.definition import suite_controllers
from fuzzysmc.tune.problem import TuneProblem

__all__ = [
    "DEFAULT_CONSTRAINTS",
    "DEFAULT_OBJECTIVE",
    "DEFAULT_SAMPLES",
    "DEFAULT_VALIDATION",
    "make_problem",
    "start_controller",
    "warm_fsmc",
]

DEFAULT_OBJECTIVE = "mean(iae)"
DEFAULT_CONSTRAINTS = ("diverged == 0", "reversals <= 30")
DEFAULT_SAMPLES = 16
DEFAULT_VALIDATION = 64


def start_controller(scenario: Scenario, kind: str) -> ControllerSpec:
    """The hand-picked controller of ``kind`` for ``scenario``: its own ``[controller]`` when it is
    of that kind (with all three tuners for ``fsmc``), else the suite's controller of that kind
    built from the scenario's surface, error convention and nominal model."""
    own, info = scenario.controller, KINDS[kind]
    full = own.slope is not None and own.intercept is not None and own.gain is not None
    if own.kind == kind and (not info.takes_tuners or full):
        return own
    ((_, spec),) = suite_controllers(scenario, [info.suite_start or kind])
    return spec


def warm_fsmc(start: ControllerSpec, smc: ControllerSpec) -> ControllerSpec:
    """The fuzzy controller ``start`` (kind ``fsmc``, all three tuners) made the plain SMC
    ``smc``: every slope singleton ``smc.lam``, every gain singleton ``smc.k``, every intercept
    singleton 0, ``phi`` the SMC's; its inputs, nominal model and conventions are ``start``'s.

    The tuners then output constants, so the controller is the SMC (to rounding): a point of the
    fuzzy controller's space (its increments at 0, below the searched bounds, which the start
    keeps exactly: :meth:`~fuzzysmc.tune.problem.TuneProblem.values`).

    Raises
    ------
    ScenarioError
        ``smc`` is not of kind ``smc``, or ``start`` not an ``fsmc`` with all three tuners.
    """
    if smc.kind != "smc":
        raise ScenarioError([f"--warm-start: needs a tuned smc controller, got kind {smc.kind!r}"])
    if start.kind != "fsmc" or start.slope is None or start.intercept is None or start.gain is None:
        raise ScenarioError(["--warm-start: only the fsmc controller with all three tuners"])
    values = current_values(start, "fsmc")
    for name in values:
        if name.endswith((".d1", ".d2", ".d3", ".d4")) or name == "intercept.ps":
            values[name] = 0.0
    values.update({"phi": smc.phi, "slope.vs": smc.lam, "gain.s": smc.k})
    return apply_values(start, "fsmc", values)


def make_problem(
    scenario: Scenario,
    kind: str,
    *,
    objectives: Sequence[str] = (),
    constraints: Sequence[str] = (),
    samples: int | None = None,
    validation: int | None = None,
    seed: int | None = None,
    backend: str | None = None,
    source: str = "",
    mismatch: MismatchSpec | None | str = "scenario",
    warm_start: ControllerSpec | None = None,
) -> TuneProblem:
    """Resolve the scenario's ``[tune]`` section and the command line's choices (which win).

    ``mismatch`` declares the model uncertainty of the sampled runs
    (``[montecarlo.vary.mismatch]``, :mod:`fuzzysmc.montecarlo.mismatch`): ``"scenario"`` keeps the
    scenario's, ``None`` removes it, a spec replaces it. ``warm_start`` (a tuned ``smc``, for
    ``kind = "fsmc"``) makes the start the fuzzy controller equal to that SMC (:func:`warm_fsmc`).

    Raises
    ------
    ScenarioError
        Naming the flag (``--objective``, ``--constraint``...) or the key of the bad value.
    """
    spec = scenario.tune
    problems: list[str] = []
    if kind not in TUNE_KINDS:
        problems.append(f"--controller: unknown kind {kind!r} (known: {', '.join(TUNE_KINDS)})")
    objs: list[Objective] = []
    for text in objectives:
        try:
            objs.append(parse_objective(text))
        except ValueError as exc:
            problems.append(f"--objective: {exc}")
    if not objectives:
        objs = (
            list(spec.objectives)
            if spec and spec.objectives
            else [parse_objective(DEFAULT_OBJECTIVE)]
        )
    cons: list[Constraint] = []
    for text in constraints:
        try:
            cons.append(parse_constraint(text))
        except ValueError as exc:
            problems.append(f"--constraint: {exc}")
    if not constraints:
        given = spec.constraints if spec and spec.constraints else ()
        cons = list(given) or [parse_constraint(t) for t in DEFAULT_CONSTRAINTS]
    n_train = samples if samples is not None else (spec.samples if spec and spec.samples else None)
    n_train = DEFAULT_SAMPLES if n_train is None else n_train
    n_val = validation if validation is not None else (spec.validation if spec else None)
    n_val = DEFAULT_VALIDATION if n_val is None else n_val
    if n_train < 1:
        problems.append(f"--samples: must be >= 1, got {n_train}")
    if n_val < 0:
        problems.append(f"--validation: must be >= 0, got {n_val}")
    applied = [c for c in cons if c.stat == "apply"]
    base = scenario
    if applied:
        vary = scenario.montecarlo.vary if scenario.montecarlo else None
        if vary is not None and vary.thrust_max is not None:
            problems.append(
                "--constraint: thrust_max is also sampled by montecarlo.vary.thrust_max"
            )
        limit = min(c.limit for c in applied)
        base = replace(scenario, actuator=replace(scenario.actuator, thrust_max=limit))
    if not isinstance(mismatch, str):
        mc = base.montecarlo or MonteCarloSpec()
        base = replace(base, montecarlo=replace(mc, vary=replace(mc.vary, mismatch=mismatch)))
    if warm_start is not None and kind != "fsmc":
        problems.append(f"--warm-start: only for --controller fsmc, not {kind!r}")
    if problems:
        raise ScenarioError(problems, source or scenario.name)
    root = seed if seed is not None else (spec.seed if spec and spec.seed is not None else None)
    study = make_study(
        replace(base, tune=None), runs=n_train + n_val, seed=root, backend=backend, source=source
    )
    overrides = dict(spec.space.get(kind, {})) if spec else {}
    start = start_controller(replace(base, tune=None), kind)
    if warm_start is not None:
        start = warm_fsmc(start, warm_start)
    if KINDS[kind].takes_tuners and any(
        i.terms is not None
        for t in (start.slope, start.intercept, start.gain)
        if t is not None
        for i in t.inputs
    ):
        raise ScenarioError([f"controller: the {kind} space scales N/Z/P inputs, not custom terms"])
    return TuneProblem(
        study=study,
        kind=kind,
        start=start,
        space=restrict(SPACES[kind], overrides),
        objectives=tuple(objs),
        constraints=tuple(c for c in cons if c.stat != "apply"),
        samples=n_train,
        validation=n_val,
    )
