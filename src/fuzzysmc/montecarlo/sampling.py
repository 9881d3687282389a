"""A study plan and the sampling of its runs, reproducible run by run.

Run ``i`` of a study with root seed ``S`` owns ``numpy.random.SeedSequence(S).spawn(runs)[i]`` (built
directly as ``SeedSequence(S, spawn_key=(i,))``, which is the same object whatever ``runs`` is). Its
first child draws the parameters: a fixed vector of :data:`N_SLOTS` uniform variates, one slot per
quantity (:data:`SLOTS`), mapped by inverse transform, so that varying one more quantity never changes
the values drawn for the others. Its second child gives the run's disturbance noise seed (63 bits).
Every controller of the study is run on the same sampled runs (common random numbers), so their
differences are paired.

Examples
--------
>>> import fuzzysmc
>>> from fuzzysmc.montecarlo.sampling import make_study
>>> study = make_study(fuzzysmc.load_scenario("montecarlo_paper"), runs=1000)
>>> run = study.sample(7)
>>> 45.0 <= run.values["plant.mass"] <= 55.0
True
>>> study.sample(7) == make_study(fuzzysmc.load_scenario("montecarlo_paper"), runs=10).sample(7)
True
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from fuzzysmc.api import resolve_backend
from fuzzysmc.montecarlo.mismatch import apply as apply_mismatch
from fuzzysmc.montecarlo.mismatch import draw as draw_mismatch
from fuzzysmc.plants.sensors import decimation
from fuzzysmc.scenario import ControllerSpec, Scenario, ScenarioError, scenario_to_dict
from fuzzysmc.scenario.montecarlo import (
    NAME_PATTERN,
    BootstrapSpec,
    FailureSpec,
    MonteCarloSpec,
    PlantVariation,
    VarySpec,
)

__all__ = [
    "FORMAT_VERSION",
    "N_SLOTS",
    "PARAM_COLUMNS",
    "SLOTS",
    "SampledRun",
    "Study",
    "auto_chunk_size",
    "make_study",
    "run_seed_sequence",
]

#: Version of the study definition and table layout; part of every fingerprint.
FORMAT_VERSION = 1

#: Uniform-variate slot of each sampled quantity (stable: never renumber, only append).
SLOTS: dict[str, int] = {
    "mass": 0,
    "mass_amplitude": 1,
    "mass_period": 2,
    "damping": 3,
    "damping_amplitude": 4,
    "damping_period": 5,
    "sigma": 6,
    "bias": 7,
    "initial_depth": 8,
    "depth_change": 9,
    "direction": 10,
    "thrust_max": 11,
}
N_SLOTS = 16

#: The parameter columns of the results table, in order (scenario keys; ``seed`` is the noise seed).
PARAM_COLUMNS: tuple[str, ...] = (
    "seed",
    "plant.mass",
    "plant.mass_amplitude",
    "plant.mass_period",
    "plant.damping",
    "plant.damping_amplitude",
    "plant.damping_period",
    "plant.z0",
    "reference.z_start",
    "reference.z_final",
    "disturbance.sigma",
    "disturbance.bias",
    "actuator.thrust_max",
)

SEED_MASK = (1 << 63) - 1  # TOML integers are signed 64-bit


def run_seed_sequence(root: int, run: int) -> np.random.SeedSequence:
    """``SeedSequence(root).spawn(n)[run]`` for any ``n > run``."""
    return np.random.SeedSequence(root, spawn_key=(run,))


@dataclass(frozen=True, slots=True)
class SampledRun:
    """The sampled parameters of one run: ``values`` maps :data:`PARAM_COLUMNS` but ``seed`` to
    floats; ``seed`` is the run's disturbance noise seed."""

    run: int
    values: Mapping[str, float]
    seed: int
    mismatch: Mapping[str, float] = field(default_factory=dict)  # the true vehicle's draws

    def apply(self, base: Scenario, controller: ControllerSpec, name: str) -> Scenario:
        """The scenario of this run with ``controller`` (no ``[montecarlo]`` section); its
        :attr:`mismatch` moves the true vehicle, never the controller's nominal model."""
        v = self.values
        plant = replace(
            base.plant,
            mass=v["plant.mass"],
            mass_amplitude=v["plant.mass_amplitude"],
            mass_period=v["plant.mass_period"],
            damping=v["plant.damping"],
            damping_amplitude=v["plant.damping_amplitude"],
            damping_period=v["plant.damping_period"],
            z0=v["plant.z0"],
        )
        reference = replace(
            base.reference, z_start=v["reference.z_start"], z_final=v["reference.z_final"]
        )
        disturbance = replace(
            base.disturbance, sigma=v["disturbance.sigma"], bias=v["disturbance.bias"]
        )
        actuator = replace(base.actuator, thrust_max=v["actuator.thrust_max"])
        out = replace(
            base,
            name=f"{base.name}-run{self.run}-{name}",
            description=f"run {self.run} of Monte Carlo study {base.name!r}, controller {name!r}",
            seed=self.seed,
            plant=plant,
            reference=reference,
            disturbance=disturbance,
            actuator=actuator,
            controller=controller,
            montecarlo=None,
        )
        return apply_mismatch(out, self.mismatch)


def _plant_draw(
    var: PlantVariation | None, base: float, amp: float, period: float, u: Sequence[float]
) -> tuple[float, float, float]:
    if var is None:
        return base, amp, period
    p0 = var.low + (var.high - var.low) * u[0]
    if var.profile == "constant":
        return p0, 0.0, period
    a_max = min(p0 - var.low, var.high - p0) / p0 if p0 > 0.0 else 0.0
    return p0, a_max * u[1], var.period.sample(u[2])


def auto_chunk_size(n_steps: int, runs: int) -> int:
    """Runs per chunk when the scenario leaves it to us: about 4e6 control steps per chunk (large
    batches amortise the python backend's per-step overhead; its traces then take about 1 GB), 8 to
    1000 runs, and at least 8 chunks when there are enough runs. It depends on the study only,
    never on the workers, so the chunk layout (and the resume state) is the same on any cluster."""
    by_work = max(8, min(1000, 4_000_000 // max(1, n_steps)))
    by_count = max(1, math.ceil(runs / 8))
    return max(1, min(by_work, by_count))


@dataclass(frozen=True, slots=True)
class Study:
    """A fully resolved Monte Carlo study: what :func:`~fuzzysmc.montecarlo.engine.run_study` runs.

    Build it with :func:`make_study`. Two studies with equal :meth:`fingerprint` produce bit-identical
    tables.
    """

    base: Scenario
    runs: int
    seed: int
    chunk_size: int
    controllers: tuple[tuple[str, ControllerSpec], ...]
    baseline: str
    backend: str
    vary: VarySpec = field(default_factory=VarySpec)
    failure: FailureSpec = field(default_factory=FailureSpec)
    bootstrap: BootstrapSpec = field(default_factory=BootstrapSpec)
    source: str = ""  # how the user named the scenario (for the resume hint), not fingerprinted
    overrides: tuple[str, ...] = ()  # the --set overrides, for the resume hint, not fingerprinted

    @property
    def n_chunks(self) -> int:
        """Number of chunks of work."""
        return math.ceil(self.runs / self.chunk_size)

    @property
    def controller_names(self) -> tuple[str, ...]:
        """Controller names in study order."""
        return tuple(n for n, _ in self.controllers)

    @property
    def n_steps(self) -> int:
        """Control steps per run."""
        return self.base.simulation.timing.n_steps

    def chunk_runs(self, chunk: int) -> range:
        """The run ids of chunk ``chunk``."""
        if not 0 <= chunk < self.n_chunks:
            raise IndexError(f"chunk {chunk} out of range 0..{self.n_chunks - 1}")
        lo = chunk * self.chunk_size
        return range(lo, min(self.runs, lo + self.chunk_size))

    def to_dict(self) -> dict[str, Any]:
        """Everything that defines the table (what the fingerprint hashes)."""
        return {
            "format_version": FORMAT_VERSION,
            "scenario": scenario_to_dict(self.base),
            "runs": self.runs,
            "seed": self.seed,
            "chunk_size": self.chunk_size,
            "controllers": {
                name: scenario_to_dict(Scenario(controller=spec))["controller"]
                for name, spec in self.controllers
            },
            "controller_order": list(self.controller_names),
            "baseline": self.baseline,
            "backend": self.backend,
            "vary": self.vary.to_toml(),
            "failure": self.failure.to_toml(),
            "bootstrap": self.bootstrap.to_toml(),
        }

    def fingerprint(self) -> str:
        """SHA-256 of the canonical JSON of :meth:`to_dict`."""
        text = json.dumps(self.to_dict(), sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()

    @property
    def bootstrap_seed(self) -> int:
        """The bootstrap's seed (the root seed unless the scenario sets one)."""
        return self.seed if self.bootstrap.seed is None else self.bootstrap.seed

    def controller(self, name: str) -> ControllerSpec:
        """The controller called ``name``."""
        for n, spec in self.controllers:
            if n == name:
                return spec
        raise KeyError(f"unknown controller {name!r} (known: {', '.join(self.controller_names)})")

    def sample(self, run: int) -> SampledRun:
        """The parameters of run ``run`` (independent of ``runs`` and of every other run)."""
        if run < 0:
            raise IndexError(f"run ids are >= 0, got {run}")
        ss = run_seed_sequence(self.seed, run)
        param_ss, noise_ss, mismatch_ss = ss.spawn(3)  # the first two as with spawn(2)
        u = np.random.default_rng(param_ss).random(N_SLOTS).tolist()
        b = self.base
        vary = self.vary
        m, am, tm = _plant_draw(
            vary.mass,
            b.plant.mass,
            b.plant.mass_amplitude,
            b.plant.mass_period,
            u[SLOTS["mass"] : SLOTS["mass"] + 3],
        )
        c, ac, tc = _plant_draw(
            vary.damping,
            b.plant.damping,
            b.plant.damping_amplitude,
            b.plant.damping_period,
            u[SLOTS["damping"] : SLOTS["damping"] + 3],
        )
        sigma = b.disturbance.sigma if vary.sigma is None else vary.sigma.sample(u[SLOTS["sigma"]])
        bias = b.disturbance.bias if vary.bias is None else vary.bias.sample(u[SLOTS["bias"]])
        ref = b.reference
        z0, z_start, z_final = b.plant.z0, ref.z_start, ref.z_final
        if vary.initial_depth is not None:
            z0 = vary.initial_depth.sample(u[SLOTS["initial_depth"]])
            if ref.is_step:
                z_final = z0 + (z_final - z_start)
                z_start = z0
        if ref.is_step:
            size = abs(z_final - z_start)
            if vary.depth_change is not None:
                size = vary.depth_change.sample(u[SLOTS["depth_change"]])
            sign = 1.0 if z_final >= z_start else -1.0
            if vary.direction == "down":
                sign = 1.0
            elif vary.direction == "up":
                sign = -1.0
            elif vary.direction == "random":
                sign = 1.0 if u[SLOTS["direction"]] < 0.5 else -1.0
            z_final = z_start + sign * size
        thrust = (
            b.actuator.thrust_max
            if vary.thrust_max is None
            else vary.thrust_max.sample(u[SLOTS["thrust_max"]])
        )
        per_run = vary.seed == "per_run"
        seed = int(noise_ss.generate_state(1, np.uint64)[0]) & SEED_MASK if per_run else b.seed
        values = {
            "plant.mass": m,
            "plant.mass_amplitude": am,
            "plant.mass_period": tm,
            "plant.damping": c,
            "plant.damping_amplitude": ac,
            "plant.damping_period": tc,
            "plant.z0": z0,
            "reference.z_start": z_start,
            "reference.z_final": z_final,
            "disturbance.sigma": sigma,
            "disturbance.bias": bias,
            "actuator.thrust_max": thrust,
        }
        drawn = {} if vary.mismatch is None else draw_mismatch(vary.mismatch, mismatch_ss)
        return SampledRun(run=run, values=values, seed=seed, mismatch=drawn)

    def run_scenario(self, run: int, controller: str | None = None) -> Scenario:
        """The scenario of run ``run`` with one controller (default: the baseline); ``fuzzysmc run``
        of its TOML (:func:`fuzzysmc.montecarlo.replay_toml`) replays exactly that row."""
        name = controller or self.baseline
        return self.sample(run).apply(self.base, self.controller(name), name)


def _check_vary(vary: VarySpec, base: Scenario) -> list[str]:
    problems = []
    ref = base.reference
    if not ref.is_step:
        if vary.depth_change is not None:
            problems.append("montecarlo.vary.depth_change: only for step references")
        if vary.direction != "as_is":
            problems.append("montecarlo.vary.direction: only for step references")
    for name in ("mass", "damping"):
        var: PlantVariation | None = getattr(vary, name)
        if var is not None and var.profile == "sine" and var.low == var.high:
            problems.append(f"montecarlo.vary.{name}.profile: 'sine' needs low < high")
    rate = vary.mismatch.sensor_rate if vary.mismatch is not None else None
    if rate is not None:
        dt = base.simulation.dt
        rates = rate.values or (rate.low, rate.high)
        if rate.kind == "uniform" and rate.low < rate.high:
            problems.append(
                "montecarlo.vary.mismatch.sensor_rate: a sample period must be a multiple of "
                f"simulation.dt = {dt:g} s; give a value or {{ values = [...] }}, not a range"
            )
        for hz in rates:
            try:
                decimation(hz, dt)
            except ValueError as exc:
                problems.append(f"montecarlo.vary.mismatch.sensor_rate: {exc}")
                break
    return problems


def _sanitize(name: str) -> str:
    out = "".join(ch if ch.isalnum() or ch in "_-" else "_" for ch in name)
    return out if out[:1].isalpha() else f"c_{out}"


def make_study(
    scenario: Scenario,
    *,
    runs: int | None = None,
    seed: int | None = None,
    controllers: Sequence[str] | None = None,
    chunk_size: int | None = None,
    backend: str | None = None,
    source: str = "",
    overrides: Sequence[str] = (),
) -> Study:
    """Resolve a scenario's ``[montecarlo]`` section (or the defaults) and the CLI choices.

    Parameters
    ----------
    scenario
        A scenario, with or without a ``[montecarlo]`` table.
    runs, seed, chunk_size
        Override the table's values.
    controllers
        Names of the declared controllers to run (default: all), in this order.
    backend
        ``"auto"``, ``"python"`` or ``"c"`` (default: the scenario's ``simulation.backend``),
        resolved here and recorded in the fingerprint.

    Raises
    ------
    ScenarioError
        Unknown controller names, bad counts, variations that do not fit the scenario.
    """
    spec = scenario.montecarlo or MonteCarloSpec()
    base = replace(scenario, montecarlo=None)
    problems: list[str] = []
    n = spec.runs if runs is None else runs
    if n < 1:
        problems.append(f"--runs: must be >= 1, got {n}")
    root = spec.seed if seed is None else seed
    if not 0 <= root <= SEED_MASK:
        problems.append(f"--seed: must be in 0..2**63-1, got {root}")
    declared: tuple[tuple[str, ControllerSpec], ...] = spec.controllers or (
        (_sanitize(scenario.name), scenario.controller),
    )
    names = [nm for nm, _ in declared]
    if controllers:
        chosen: list[tuple[str, ControllerSpec]] = []
        for nm in controllers:
            if nm not in names:
                problems.append(
                    f"--controllers: unknown controller {nm!r} (declared: {', '.join(names)})"
                )
            elif nm in [c for c, _ in chosen]:
                problems.append(f"--controllers: {nm!r} given twice")
            else:
                chosen.append((nm, dict(declared)[nm]))
        selected = tuple(chosen)
    else:
        selected = declared
    baseline = spec.baseline if spec.baseline is not None else names[0]
    if selected and baseline not in [c for c, _ in selected]:
        baseline = selected[0][0]
    problems += _check_vary(spec.vary, base)
    k = spec.chunk_size if chunk_size is None else chunk_size
    if k < 0:
        problems.append(f"--chunk-size: must be >= 0, got {k}")
    for nm, _ in selected:
        if not NAME_PATTERN.match(nm):
            problems.append(f"montecarlo.controllers.{nm}: invalid name")
    if problems:
        raise ScenarioError(problems, source or scenario.name)
    if k == 0:
        k = auto_chunk_size(base.simulation.timing.n_steps, n)
    resolved = resolve_backend(base, backend)  # type: ignore[arg-type]
    return Study(
        base=base,
        runs=n,
        seed=root,
        chunk_size=k,
        controllers=selected,
        baseline=baseline,
        backend=resolved,
        vary=spec.vary,
        failure=spec.failure,
        bootstrap=spec.bootstrap,
        source=source,
        overrides=tuple(overrides),
    )
