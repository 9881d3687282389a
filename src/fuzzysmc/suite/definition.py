"""The suite's definition: its scenarios, controllers and metrics, and the studies it builds."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from fuzzysmc import tomlinput
from fuzzysmc.api import resolve_backend
from fuzzysmc.design import design
from fuzzysmc.metrics import METRIC_UNITS
from fuzzysmc.montecarlo.sampling import make_study
from fuzzysmc.reference import Reference
from fuzzysmc.scenario import (
    KINDS,
    ControllerSpec,
    Scenario,
    ScenarioError,
    load_scenario,
    parse_override,
    scenario_from_dict,
    scenario_to_dict,
)
from fuzzysmc.scenario.document import apply_overrides
from fuzzysmc.scenario.montecarlo import MonteCarloSpec

__all__ = [
    "BASELINE",
    "BOOT_KEY",
    "DEFAULT_RUNS",
    "DEFAULT_SEED",
    "EXIT_INPUT",
    "EXIT_INTERNAL",
    "EXIT_INTERRUPTED",
    "EXIT_OK",
    "LEADERBOARD_FORMAT",
    "LEADERBOARD_METRICS",
    "SUITE_CONTROLLERS",
    "SUITE_FORMAT",
    "SUITE_SCENARIOS",
    "SUITE_VEHICLES",
    "SUITE_VERSION",
    "SuiteError",
    "SuiteInterrupted",
    "SuiteOutcome",
    "baseline_gains",
    "load_suite_scenario",
    "make_studies",
    "scenario_vehicle",
    "select_by_vehicle",
    "select_names",
    "suite_controllers",
    "suite_definition",
]


DEFAULT_RUNS = 100
#: Default root seed (``--seed``), shared by every scenario.
DEFAULT_SEED = 2024
#: The suite's vehicles (``docs/vehicles.md``), in leaderboard order: the paper's, whose scenarios
#: are the shipped ``suite_*`` files below, then each shipped vehicle with one scenario built at
#: run time by ``fuzzysmc design VEHICLE`` (:func:`fuzzysmc.design.design`: its defaults, the
#: 10 m step and ``fsmc_all``); that scenario's key is the vehicle's name. ``remus100`` is the
#: older name of ``remus100_fossen`` (kept here so that earlier suite results keep their key).
SUITE_VEHICLES: tuple[str, ...] = ("paper", "remus100", "bluerov2_heavy", "bluerov2")
_DESIGNED = "fuzzysmc design "  # the source of a designed scenario: this and the vehicle
#: Suite scenarios: (short key, shipped scenario name or ``fuzzysmc design VEHICLE``), in
#: leaderboard order.
SUITE_SCENARIOS: tuple[tuple[str, str], ...] = (
    ("paper_case1", "suite_paper_case1"),
    ("paper_case2", "suite_paper_case2"),
    ("realistic_thrust", "suite_realistic_thrust"),
    ("sensor_10hz", "suite_sensor_10hz"),
    ("waves", "suite_waves"),
    ("current", "suite_current"),
    ("payload_drop", "suite_payload_drop"),
    *((v, f"{_DESIGNED}{v}") for v in SUITE_VEHICLES[1:]),
)
#: Suite controllers: (name, description); :func:`suite_controllers` derives each from the
#: scenario's ``[controller]`` table (its design point).
SUITE_CONTROLLERS: tuple[tuple[str, str], ...] = tuple(
    entry for kind in KINDS.values() for entry in kind.suite
)
#: The paper's design point, where the hand-picked PID, super-twisting and cascaded gains (the
#: defaults of their ``[controller.*]`` tables) were chosen: slope (1/s), hitting gain (N), nominal
#: mass (kg) and step (m); :func:`baseline_gains` scales them from it.
PAPER_POINT: tuple[float, float, float, float] = (
    ControllerSpec().lam,  # 0.2 1/s
    ControllerSpec().k,  # 20 N
    ControllerSpec().nominal.mass,  # 50 kg
    Reference().scale,  # 10 m
)
BASELINE = "smc"
#: Metrics of the leaderboard, with their units (:data:`~fuzzysmc.metrics.METRIC_TABLE`), in
#: this order: the bootstrap seeds of their intervals are keyed by the position, and ``iae`` ranks.
LEADERBOARD_METRICS: tuple[tuple[str, str], ...] = tuple(
    (m, METRIC_UNITS[m])
    for m in ("iae", "t_settle", "overshoot_pct", "effort", "chattering", "u_peak", "reversals")
)
SUITE_FORMAT = "fuzzysmc-suite"
LEADERBOARD_FORMAT = "fuzzysmc-suite-leaderboard"
SUITE_VERSION = 1
_COMMON_KEYS = ("lam", "k", "phi", "eta", "switching", "error", "gating", "nominal")
#: Spawn key prefix of the per-controller bootstrap of the means (the study summary uses (k,)).
BOOT_KEY = 0x5017E

EXIT_OK, EXIT_INTERNAL, EXIT_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130


class SuiteError(Exception):
    """Bad suite input or an unusable output directory; ``lines`` are the ``error:`` lines."""

    def __init__(self, *lines: str) -> None:
        super().__init__("\n".join(lines))
        self.lines = list(lines)


class SuiteInterrupted(KeyboardInterrupt):
    """Ctrl-C during the suite: every finished chunk is on disk; ``--resume`` completes it."""

    def __init__(self, out_dir: Path, scenario: str, detail: str) -> None:
        super().__init__(f"interrupted in scenario {scenario!r}: {detail}")
        self.out_dir = out_dir
        self.scenario = scenario
        self.detail = detail


@dataclass(frozen=True, slots=True)
class SuiteOutcome:
    """What :func:`run_suite` did."""

    out_dir: Path
    leaderboard: dict[str, Any]
    files: tuple[Path, ...]
    seconds: float  # wall time, cluster start-up and report included
    study_seconds: dict[str, float]  # per scenario key: evaluation wall time
    computed_chunks: int
    reused_chunks: int
    backends: dict[str, str]  # per scenario key


def select_names(
    what: str, given: Sequence[str] | None, known: Sequence[str], aliases: Mapping[str, str]
) -> tuple[list[str], list[str]]:
    if not given:
        return list(known), []
    out: list[str] = []
    problems = []
    for raw in given:
        name = aliases.get(raw, raw)
        if name not in known:
            problems.append(f"--{what}: unknown {what[:-1]} {raw!r} (known: {', '.join(known)})")
        elif name in out:
            problems.append(f"--{what}: {raw!r} given twice")
        else:
            out.append(name)
    return out, problems


def baseline_gains(controller: ControllerSpec, step: float) -> dict[str, dict[str, float]]:
    """The PID, super-twisting and cascaded gains at the design point of ``controller`` (its slope
    ``lam``, hitting gain ``k`` and nominal mass) and a manoeuvre of ``step`` metres.

    Each hand-picked gain (the paper vehicle's, chosen at :data:`PAPER_POINT`) keeps its design
    rule: with ``r_lam = lam / 0.2``, ``r_k = k / 20``, ``r_m = m_hat / 50`` and ``r_z = step / 10``
    (1 when ``step`` is 0),

    * PID: ``kp ~ m_hat lam^2``, ``ki ~ m_hat lam^3``, ``kd ~ m_hat lam`` (the closed-loop poles
      of ``m_hat z'' = u`` move with ``lam``);
    * super-twisting: Levant's ``k1 = 1.5 sqrt(C) m_hat``, ``k2 = 1.1 C m_hat`` with the
      perturbation rate ``C = 5 lam K / m_hat`` (the paper's 0.4 m/s^3): ``k1 ~ sqrt(lam K m_hat)``,
      ``k2 ~ lam K``;
    * cascaded: inner PI poles at ``omega = 10 lam`` (``kp_rate = 2 omega m_hat``, ``ki_rate =
      omega^2 m_hat``), the outer loop ``kp_depth = omega / 4``, ``rate_max`` a quarter of the
      sliding speed ``lam step``.

    At the paper's point every factor is exactly 1: the gains are the defaults.

    Examples
    --------
    >>> g = baseline_gains(ControllerSpec(), 10.0)
    >>> g["pid"]["kp"], g["super_twisting"]["k1"], g["cascaded"]["rate_max"]
    (100.0, 47.4, 0.5)
    """
    lam0, k0, m0, z0 = PAPER_POINT
    rl, rk, rm = controller.lam / lam0, controller.k / k0, controller.nominal.mass / m0
    rz = step / z0 if step > 0.0 else 1.0
    return {k.name: k.suite_gains(rl, rk, rm, rz) for k in KINDS.values() if k.suite_gains}


def _controller_keys(
    scenario: Scenario, data: Mapping[str, Any], common: Mapping[str, Any]
) -> dict[str, dict[str, Any]]:
    """The ``[controller]`` keys of each suite controller besides the ``common`` ones."""
    ctrl = data["controller"]
    tuners = {t: dict(ctrl.get(t) or {}) for t in ("slope", "intercept", "gain")}
    with_gain = {**common, "kind": "fsmc", "gain": tuners["gain"]}
    gain = scenario_from_dict({**data, "controller": with_gain}, scenario.name).controller.gain
    assert gain is not None
    k_largest = max(v for _, v in gain.singletons)
    g = baseline_gains(scenario.controller, scenario.reference.scale)
    smc: dict[str, Any] = {"kind": "smc"}
    return {
        "smc": smc,
        "smc_k30": {**smc, "k": k_largest},
        "fsmc_slope": {**smc, "kind": "fsmc", "slope": tuners["slope"]},
        "fsmc_intercept": {**smc, "kind": "fsmc", "intercept": tuners["intercept"]},
        "fsmc_gain": {**smc, "kind": "fsmc", "gain": tuners["gain"]},
        "fsmc_all": {"kind": "fsmc", **tuners},
        **{
            k.name: {**smc, "kind": k.name, **({k.section: g[k.name]} if k.name in g else {})}
            for k in KINDS.values()
            if k.section is not None
        },
    }


def suite_controllers(
    scenario: Scenario, names: Sequence[str] | None = None
) -> tuple[tuple[str, ControllerSpec], ...]:
    """The suite's controllers for ``scenario``, each derived from the scenario's own
    ``[controller]`` table — its design point — and validated like a scenario file.

    Every controller keeps the table's ``lam``, ``phi``, ``eta``, ``switching``, ``error``,
    ``gating`` and nominal model; ``smc`` and ``integral_smc`` its ``k``; ``smc_k30`` the largest
    singleton of its gain tuner; the fuzzy variants its tuner tables (the paper's Tables 1, 2 and
    Section 4 where it has none); PID, super-twisting and cascaded the :func:`baseline_gains` of
    its ``lam``, ``k``, nominal mass and the reference's step. On the paper's suite scenarios
    (``lam = 0.2``, ``k = 20``, 50 kg, 10 m, no tuner tables) these are the paper vehicle's
    hand-picked controllers; on a designed vehicle scenario, the design's."""
    data = scenario_to_dict(replace(scenario, montecarlo=None, tune=None))
    common = {k: data["controller"][k] for k in _COMMON_KEYS}
    keys = _controller_keys(scenario, data, common)
    out = []
    for name, _ in SUITE_CONTROLLERS:
        if names is not None and name not in names:
            continue
        ctrl = {**common, **keys[name]}
        sc = scenario_from_dict({**data, "controller": ctrl}, source=f"{scenario.name} ({name})")
        out.append((name, sc.controller))
    if names is not None:
        order = {n: i for i, n in enumerate(names)}
        out.sort(key=lambda item: order[item[0]])
    return tuple(out)


def scenario_vehicle(key: str) -> str:
    """The vehicle of suite scenario ``key``: a designed scenario's vehicle, else ``"paper"``."""
    source = dict(SUITE_SCENARIOS).get(key, "")
    return source[len(_DESIGNED) :] if source.startswith(_DESIGNED) else SUITE_VEHICLES[0]


def load_suite_scenario(key: str, overrides: Mapping[str, Any] | None = None) -> Scenario:
    """Suite scenario ``key`` (see :data:`SUITE_SCENARIOS`) with ``overrides`` (dotted keys) applied
    before validation: a shipped file, or for a vehicle the scenario ``fuzzysmc design VEHICLE``
    writes, built now (named ``suite_<vehicle>``).

    Raises
    ------
    ScenarioError
        A bad override (naming the key), or an unknown key.
    """
    source = dict(SUITE_SCENARIOS).get(key)
    if source is None:
        raise ScenarioError([f"unknown suite scenario {key!r}"])
    if not source.startswith(_DESIGNED):
        return load_scenario(source, overrides=overrides or None, allow_unused=True)
    vehicle = scenario_vehicle(key)
    data = tomlinput.loads(design(vehicle, name=f"suite_{vehicle}").text)
    if overrides:
        data = apply_overrides(data, overrides, source=source)
    return scenario_from_dict(data, source)


def _study_backend(
    base: Scenario, controllers: Sequence[tuple[str, ControllerSpec]], backend: str
) -> str:
    """``"c"`` when asked for, or with ``"auto"`` when the C runtime runs every controller of the
    scenario; else ``"python"`` (a study is never half python, half C)."""
    if backend == "python":
        return "python"
    chosen = {resolve_backend(replace(base, controller=c), backend) for _, c in controllers}  # type: ignore[arg-type]
    return "c" if chosen == {"c"} else "python"


def _chunk_size(n_steps: int, runs: int) -> int:
    """Two chunks per study (the python backend's cost is mostly per step, not per run, so more
    chunks mostly add work), at most about 4e6 control steps each (memory of the traces)."""
    return max(1, min(max(1, 4_000_000 // max(1, n_steps)), math.ceil(runs / 2)))


def select_by_vehicle(
    keys: Sequence[str], vehicles: Sequence[str] | None
) -> tuple[list[str], list[str]]:
    """The scenario ``keys`` whose vehicle is one of ``vehicles`` (all when ``None``), and the
    problem when none is left."""
    if vehicles is None:
        return list(keys), []
    out = [k for k in keys if scenario_vehicle(k) in vehicles]
    if out or not keys:
        return out, []
    return out, [
        f"--vehicles: none of the chosen scenarios ({', '.join(keys)}) is of vehicle "
        f"{', '.join(vehicles)}"
    ]


def make_studies(
    runs: int,
    seed: int,
    scenarios: Sequence[str] | None,
    controllers: Sequence[str] | None,
    t_final: float | None,
    overrides: Sequence[str],
    backend: str,
    chunk_size: int | None,
    vehicles: Sequence[str] | None = None,
) -> list[tuple[str, Any]]:
    keys = [k for k, _ in SUITE_SCENARIOS]
    files = dict(SUITE_SCENARIOS)
    aliases = {name: key for key, name in SUITE_SCENARIOS}
    chosen_s, problems = select_names("scenarios", scenarios, keys, aliases)
    chosen_v, p1 = select_names("vehicles", vehicles, SUITE_VEHICLES, {})
    problems += p1
    chosen_s, p1 = select_by_vehicle(chosen_s, chosen_v if vehicles else None)
    problems += p1
    chosen_c, p2 = select_names("controllers", controllers, [n for n, _ in SUITE_CONTROLLERS], {})
    problems += p2
    if runs < 1:
        problems.append(f"--runs: must be >= 1, got {runs}")
    if not 0 <= seed < 2**63:
        problems.append(f"--seed: must be in 0..2**63-1, got {seed}")
    if t_final is not None and not (math.isfinite(t_final) and t_final > 0.0):
        problems.append(f"--t-final: must be a positive number of seconds, got {t_final:g}")
    if chunk_size is not None and chunk_size < 1:
        problems.append(f"--chunk-size: must be >= 1, got {chunk_size}")
    if backend not in ("auto", "python", "c"):
        problems.append(f"--backend: expected auto, python or c, got {backend!r}")
    parsed: dict[str, Any] = {}
    for o in overrides:
        try:
            key, value = parse_override(o)
        except ScenarioError as exc:
            problems += exc.problems
        else:
            parsed[key] = value
    if t_final is not None:
        parsed["simulation.t_final"] = t_final
    if problems:
        raise SuiteError(*problems)
    out = []
    for key in chosen_s:
        try:
            sc = load_suite_scenario(key, parsed)
            ctrls = suite_controllers(sc, chosen_c)
            spec = sc.montecarlo or MonteCarloSpec()
            baseline = BASELINE if BASELINE in chosen_c else chosen_c[0]
            sc = replace(sc, montecarlo=replace(spec, controllers=ctrls, baseline=baseline))
            resolved = _study_backend(sc, ctrls, backend)
            study = make_study(
                sc,
                runs=runs,
                seed=seed,
                chunk_size=chunk_size or _chunk_size(sc.simulation.timing.n_steps, runs),
                backend=resolved,
                source=files[key],
                overrides=list(overrides),
            )
        except ScenarioError as exc:
            head = f"{exc.source}: " if exc.source else f"{key}: "
            raise SuiteError(*[f"{head}{p}" for p in exc.problems]) from None
        except Exception as exc:  # the C backend requested but missing, for one
            raise SuiteError(f"{key}: {exc}") from None
        out.append((key, study))
    return out


def suite_definition(
    studies: Sequence[tuple[str, Any]], t_final: float | None, overrides: Sequence[str]
) -> dict[str, Any]:
    first = studies[0][1]
    return {
        "runs": first.runs,
        "seed": first.seed,
        "t_final": t_final,
        "overrides": list(overrides),
        "controllers": list(first.controller_names),
        "baseline": first.baseline,
        "scenarios": {
            key: {
                "scenario": st.base.name,
                "fingerprint": st.fingerprint(),
                "backend": st.backend,
                "chunk_size": st.chunk_size,
            }
            for key, st in studies
        },
    }
