"""The scenario: its dataclass, its plain-data form (both ways) and dotted-key overrides."""

from __future__ import annotations

import copy
import hashlib
import json
import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

from fuzzysmc import limits, paths
from fuzzysmc.plants.actuator import Actuator
from fuzzysmc.plants.current import Current
from fuzzysmc.plants.depth import DepthPlant, PayloadDrop
from fuzzysmc.plants.disturbance import Disturbance
from fuzzysmc.plants.sensors import DepthSensor
from fuzzysmc.plants.waves import Waves
from fuzzysmc.reference import Reference
from fuzzysmc.scenario.kinds import ControllerSpec
from fuzzysmc.scenario.montecarlo import MonteCarloSpec, read_montecarlo
from fuzzysmc.scenario.reading import check_realism, read_controller, read_estimator
from fuzzysmc.scenario.schema import (
    ACTUATOR_FIELDS,
    DISTURBANCE_FIELDS,
    PLANT_FIELDS,
    REFERENCE_FIELDS,
    SENSOR_FIELDS,
    SIMULATION_FIELDS,
    TOP_FIELDS,
    Reader,
    read_optional,
    read_section,
)
from fuzzysmc.scenario.specs import (
    ESTIMATOR_KEYS,
    EstimatorSpec,
    ScenarioError,
    SimulationSpec,
)
from fuzzysmc.scenario.tune import TuneSpec, read_tune
from fuzzysmc.scenario.vehicle import with_vehicle
from fuzzysmc.scenario.writing import controller_to_dict, without_off

__all__ = [
    "TOP_KEYS",
    "Scenario",
    "apply_overrides",
    "scenario_fields",
    "scenario_from_dict",
    "scenario_to_dict",
]


@dataclass(frozen=True, slots=True)
class Scenario:
    """A validated scenario. Build one with :func:`load_scenario` or directly in Python."""

    name: str = "custom"
    description: str = ""
    seed: int = 1
    plant: DepthPlant = field(default_factory=DepthPlant)
    actuator: Actuator = field(default_factory=Actuator)
    disturbance: Disturbance = field(default_factory=Disturbance)
    reference: Reference = field(default_factory=Reference)
    controller: ControllerSpec = field(default_factory=ControllerSpec)
    sensor: DepthSensor | None = None  # [sensor]
    estimator: EstimatorSpec = field(default_factory=EstimatorSpec)  # [estimator]
    simulation: SimulationSpec = field(default_factory=SimulationSpec)
    montecarlo: MonteCarloSpec | None = None  # the [montecarlo] study, docs/montecarlo.md
    tune: TuneSpec | None = None  # the [tune] section, docs/tuning.md

    def to_dict(self) -> dict[str, Any]:
        """Plain data in the TOML schema (``load`` of its TOML gives this scenario back)."""
        return scenario_to_dict(self)

    def digest(self) -> str:
        """SHA-256 of the canonical JSON form: the scenario hash recorded in run manifests."""
        text = json.dumps(self.to_dict(), sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()

    def with_overrides(self, overrides: Mapping[str, Any]) -> Scenario:
        """A copy with dotted-key overrides applied and validated again."""
        return scenario_from_dict(apply_overrides(self.to_dict(), overrides), source=self.name)


def scenario_to_dict(sc: Scenario) -> dict[str, Any]:
    """The scenario as plain data in the TOML schema (``inf`` and ``nan`` stay floats)."""
    out: dict[str, Any] = {
        "name": sc.name,
        "description": sc.description,
        "seed": sc.seed,
        "plant": without_off(asdict(sc.plant)),
        "actuator": without_off(asdict(sc.actuator)),
        "disturbance": without_off(asdict(sc.disturbance)),
        "reference": without_off(asdict(sc.reference)),
        "controller": controller_to_dict(sc.controller),
        "simulation": asdict(sc.simulation),
    }
    if sc.sensor is not None:
        out["sensor"] = asdict(sc.sensor)
    if sc.estimator.kind != "none":
        est, dflt = sc.estimator, EstimatorSpec()
        out["estimator"] = {"kind": est.kind} | {  # non-default parameters only: kind can change
            k: getattr(est, k)
            for k in ESTIMATOR_KEYS[est.kind]
            if repr(getattr(est, k)) != repr(getattr(dflt, k))
        }
    if sc.montecarlo is not None:
        out["montecarlo"] = sc.montecarlo.to_toml()
    if sc.tune is not None:
        out["tune"] = sc.tune.to_toml()
    return out


TOP_KEYS = (
    "name",
    "description",
    "seed",
    "plant",
    "actuator",
    "disturbance",
    "reference",
    "controller",
    "simulation",
    "montecarlo",
    "sensor",
    "estimator",
    "tune",
)


def scenario_from_dict(
    data: Mapping[str, Any], source: str = "", base_dir: Path | None = None
) -> Scenario:
    """Validate plain data (a parsed TOML document) into a :class:`Scenario`; a relative
    ``vehicle`` file path is read from ``base_dir`` (the scenario file's folder; ``None``: the
    current directory).

    Raises
    ------
    ScenarioError
        Listing every problem, each prefixed with its dotted key.
    """
    problems: list[str] = []
    data = with_vehicle(data, problems, base_dir)  # vehicle = "NAME": its values as the defaults
    r = Reader(data, "", problems)
    r.expect(*TOP_KEYS)
    name = TOP_FIELDS["name"](r, "name", "custom")
    if (name_problem := paths.name_problem(name)) is not None:  # the name becomes a path
        r.fail("name", name_problem)
    description = TOP_FIELDS["description"](r, "description", "")
    seed = TOP_FIELDS["seed"](r, "seed", 1)
    plant = read_section(r.table("plant"), DepthPlant, PLANT_FIELDS)
    actuator = read_section(r.table("actuator"), Actuator, ACTUATOR_FIELDS)
    disturbance = read_section(r.table("disturbance"), Disturbance, DISTURBANCE_FIELDS)
    reference = read_section(r.table("reference"), Reference, REFERENCE_FIELDS)
    if reference.kind != "step":
        for key in ("rate_limit", "accel_limit"):
            if math.isfinite(getattr(reference, key)):
                problems.append(
                    f"reference.{key}: shapes kind = 'step' only (kind is {reference.kind!r})"
                )
    controller = read_controller(r.table("controller"))
    simulation = read_section(r.table("simulation"), SimulationSpec, SIMULATION_FIELDS)
    sensor = read_optional(r, "sensor", DepthSensor, SENSOR_FIELDS)
    estimator = read_estimator(r.table("estimator"))
    mc_tab = r.table("montecarlo")
    montecarlo = None
    if mc_tab is not None:
        montecarlo = read_montecarlo(mc_tab)
    tune_tab = r.table("tune")
    tune = read_tune(tune_tab) if tune_tab is not None else None
    r.finish()
    if not problems:
        problems += limits.timing_problems(simulation.dt, simulation.t_final, simulation.substeps)
    if not problems:
        timing = simulation.timing
        if timing.n_steps < 1:
            problems.append(
                f"simulation.t_final: {simulation.t_final!r} s is shorter than one control period"
            )
        else:
            hold_steps = max(1, round(disturbance.hold / timing.h))
            problems += limits.run_memory_problems(timing.n_steps, timing.substeps, hold_steps)
        ratio = disturbance.hold / timing.h
        if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
            problems.append(
                f"disturbance.hold: {disturbance.hold!r} s must be a multiple of the integration "
                f"step simulation.dt / simulation.substeps = {timing.h!r} s"
            )
        check_realism(
            problems,
            plant=plant,
            actuator=actuator,
            disturbance=disturbance,
            sensor=sensor,
            estimator=estimator,
            simulation=simulation,
        )
    if problems:
        raise ScenarioError(problems, source)
    return Scenario(
        name=name,
        description=description,
        seed=seed,
        plant=plant,
        actuator=actuator,
        disturbance=disturbance,
        reference=reference,
        controller=controller,
        sensor=sensor,
        estimator=estimator,
        simulation=simulation,
        montecarlo=montecarlo,
        tune=tune,
    )


def apply_overrides(
    data: Mapping[str, Any], overrides: Mapping[str, Any], source: str = ""
) -> dict[str, Any]:
    out = copy.deepcopy(dict(data))
    problems = []
    for dotted, value in overrides.items():
        parts = dotted.split(".")
        if not all(parts):
            problems.append(f"--set {dotted!r}: malformed key (an empty part between dots)")
            continue
        node: Any = out
        ok = True
        for i, part in enumerate(parts[:-1]):
            nxt = node.get(part)
            if nxt is None:
                nxt = node[part] = {}
            if not isinstance(nxt, dict):
                problems.append(f"{dotted}: {'.'.join(parts[: i + 1])} is not a table")
                ok = False
                break
            node = nxt
        if ok:
            node[parts[-1]] = value
    if problems:
        raise ScenarioError(problems, source)
    return out


def scenario_fields() -> dict[str, tuple[str, ...]]:
    """The keys each section accepts (for docs and ``--set`` help)."""
    return {
        "plant": tuple(f.name for f in fields(DepthPlant)),
        "actuator": tuple(f.name for f in fields(Actuator)),
        "disturbance": tuple(f.name for f in fields(Disturbance)),
        "reference": tuple(f.name for f in fields(Reference)),
        "controller": tuple(f.name for f in fields(ControllerSpec)),
        "simulation": tuple(f.name for f in fields(SimulationSpec)),
        "sensor": tuple(f.name for f in fields(DepthSensor)),
        "estimator": tuple(f.name for f in fields(EstimatorSpec)),
        "plant.payload_drop": tuple(f.name for f in fields(PayloadDrop)),
        "disturbance.waves": tuple(f.name for f in fields(Waves)),
        "disturbance.current": tuple(f.name for f in fields(Current)),
    }
