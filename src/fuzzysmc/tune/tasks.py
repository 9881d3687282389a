"""Tuning tasks: what a tuned controller is asked to do on a suite scenario's vehicle.

The suite scenarios are 10 m steps from the surface, which on a real vehicle mostly measure its
thrusters' saturation (every tuned kind ends within about 1 % of the others). ``tune-suite
--tasks`` asks more of the same vehicle, each task a variant of the scenario (its plant, actuator,
disturbance, controller and nominal model unchanged):

``step10``
    the scenario as it is (the default; the earlier leaderboards).
``small_steps``
    set-point changes of 0.5 to 2 m (uniform per run, up or down at random) from 5 m depth,
    through the shaped reference (speed at most :data:`SMALL_RATE`, acceleration at most
    :data:`SMALL_ACCEL`), for :data:`SMALL_T_FINAL`: the regime where the controller, not the
    thruster limit, sets the error.
``tug``
    holding 5 m depth while the net weight steps by :data:`TUG_FRACTION` of the full thrust at
    :data:`TUG_TIME` (a tether tug or a payload taken on: a step in ``W - B``, as
    ``plant.payload_drop`` with ``delta_mass = 0``): regulation under a disturbance.

Examples
--------
>>> from fuzzysmc.scenario import load_scenario
>>> sc = task_scenario(load_scenario("suite_paper_case1"), "tug", thrust=400.0)
>>> sc.plant.payload_drop.delta_buoyancy, sc.reference.z_final
(-40.0, 5.0)
"""

from __future__ import annotations

from dataclasses import replace

from fuzzysmc.plants.depth import PayloadDrop
from fuzzysmc.scenario import Scenario, ScenarioError
from fuzzysmc.scenario.montecarlo import MonteCarloSpec, Range

__all__ = [
    "DEFAULT_TASK",
    "SMALL_ACCEL",
    "SMALL_RATE",
    "SMALL_T_FINAL",
    "TASKS",
    "TUG_FRACTION",
    "TUG_TIME",
    "task_key",
    "task_scenario",
]

TASKS: tuple[str, ...] = ("step10", "small_steps", "tug")
DEFAULT_TASK = "step10"
HOLD_DEPTH = 5.0  # m: the depth the small steps start from and the tug task holds
SMALL_STEP = (0.5, 2.0)  # m: the size of a small set-point change
SMALL_RATE = 0.25  # m/s: the shaped reference's speed limit
SMALL_ACCEL = 0.1  # m/s^2: its acceleration limit
SMALL_T_FINAL = 40.0  # s
TUG_FRACTION = 0.1  # of the full thrust: the step in W - B
TUG_TIME = 5.0  # s
TUG_T_FINAL = 40.0  # s


def task_key(key: str, task: str) -> str:
    """The leaderboard key (and directory) of a scenario's task: the key itself for ``step10``."""
    return key if task == DEFAULT_TASK else f"{key}-{task}"


def task_scenario(sc: Scenario, task: str, *, thrust: float) -> Scenario:
    """``sc`` made into ``task`` (see the module docstring); ``thrust`` is its full thrust (N).

    Raises
    ------
    ScenarioError
        An unknown task, naming ``--tasks``.
    """
    if task not in TASKS:
        raise ScenarioError([f"--tasks: unknown task {task!r} (known: {', '.join(TASKS)})"])
    if task == DEFAULT_TASK:
        return sc
    sim = replace(sc.simulation, t_final=SMALL_T_FINAL if task == "small_steps" else TUG_T_FINAL)
    plant = replace(sc.plant, z0=HOLD_DEPTH, w0=0.0)
    mc = sc.montecarlo or MonteCarloSpec()
    if task == "small_steps":
        ref = replace(
            sc.reference,
            kind="step",
            z_start=HOLD_DEPTH,
            z_final=HOLD_DEPTH + SMALL_STEP[1],
            t_step=0.0,
            rate_limit=SMALL_RATE,
            accel_limit=SMALL_ACCEL,
        )
        vary = replace(
            mc.vary, depth_change=Range.uniform(*SMALL_STEP), direction="random", initial_depth=None
        )
        return replace(
            sc,
            name=f"{sc.name}-small_steps",
            plant=plant,
            reference=ref,
            simulation=sim,
            montecarlo=replace(mc, vary=vary),
        )
    drop = PayloadDrop(time=TUG_TIME, delta_mass=0.0, delta_buoyancy=-TUG_FRACTION * thrust)
    ref = replace(sc.reference, kind="step", z_start=HOLD_DEPTH, z_final=HOLD_DEPTH, t_step=0.0)
    vary = replace(mc.vary, depth_change=None, direction="as_is", initial_depth=None)
    return replace(
        sc,
        name=f"{sc.name}-tug",
        plant=replace(plant, payload_drop=drop),
        reference=ref,
        simulation=sim,
        montecarlo=replace(mc, vary=vary),
    )
