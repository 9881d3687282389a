"""MAVLink: fly a scenario's controller on an ArduSub vehicle, and a vehicle simulator to test it.

* :func:`run_bridge` (``fuzzysmc mavlink``): the companion-computer depth controller;
* :func:`run_sim` (``fuzzysmc mavlink-sim``): a MAVLink vehicle over the vehicle file's heave model;
* :func:`thrust_to_z`, :func:`z_to_thrust`: the one mapping between ``MANUAL_CONTROL.z`` and newtons;
* :class:`ControllerStepper`, :class:`CStepper` (the C runtime, the default), :class:`PythonStepper`:
  the controller behind the bridge;
* :func:`offline_run`: the same loop without the link (the loopback tests' reference);
* :class:`LockStep`, :class:`WallClock`, :func:`memory_link_pair`: the clocks and the in-memory
  link the loops run on (:func:`bridge_loop` and :func:`sim_loop` in lock-step);
* :class:`Plausibility`: which depth samples are physically impossible (bad data);
* :class:`DepthReader`, :class:`VehicleState`, :class:`AutopilotOptions`: depth that is depth,
  what the bridge knows of the vehicle, and the simulated ArduSub's settings.

The contract, the operator checks and the limits: ``docs/mavlink.md``. ``pymavlink`` (the
``mavlink`` extra) is imported only when a connection is opened; importing this package needs it not.
"""

from fuzzysmc.mavlink.ardusub import VehicleState
from fuzzysmc.mavlink.bridge import (
    DEPTH_TIMEOUT,
    EXIT_DONE,
    EXIT_FAILSAFE,
    EXIT_REFUSED,
    HEARTBEAT_TIMEOUT,
    NEUTRAL_REPEATS,
    BridgeOptions,
    BridgeOutcome,
    bridge_loop,
    run_bridge,
)
from fuzzysmc.mavlink.clock import (
    AutopilotClock,
    Clock,
    LockStep,
    LockStepError,
    TimeSource,
    Wait,
    WallClock,
)
from fuzzysmc.mavlink.depth import DepthReader
from fuzzysmc.mavlink.link import SignalFlag, StopFlag
from fuzzysmc.mavlink.mapping import Z_NEUTRAL, ZCommand, thrust_to_z, z_to_thrust
from fuzzysmc.mavlink.offline import offline_run
from fuzzysmc.mavlink.physics import HeavePhysics
from fuzzysmc.mavlink.pipe import memory_link_pair
from fuzzysmc.mavlink.plausible import Plausibility, full_thrust_speed
from fuzzysmc.mavlink.records import LOG_COLUMNS, ControlLog
from fuzzysmc.mavlink.sim import (
    COMMAND_HOLD,
    Fault,
    SimOptions,
    SimOutcome,
    parse_fault,
    run_sim,
    sim_loop,
)
from fuzzysmc.mavlink.sim_autopilot import AutopilotOptions
from fuzzysmc.mavlink.stepper import (
    ControllerStepper,
    CStepper,
    PythonStepper,
    RateEstimator,
    decide,
)

__all__ = [
    "COMMAND_HOLD",
    "DEPTH_TIMEOUT",
    "EXIT_DONE",
    "EXIT_FAILSAFE",
    "EXIT_REFUSED",
    "HEARTBEAT_TIMEOUT",
    "LOG_COLUMNS",
    "NEUTRAL_REPEATS",
    "Z_NEUTRAL",
    "AutopilotOptions",
    "BridgeOptions",
    "BridgeOutcome",
    "Clock",
    "ControlLog",
    "CStepper",
    "ControllerStepper",
    "Fault",
    "HeavePhysics",
    "LockStep",
    "LockStepError",
    "DepthReader",
    "Plausibility",
    "PythonStepper",
    "RateEstimator",
    "SignalFlag",
    "SimOptions",
    "SimOutcome",
    "StopFlag",
    "TimeSource",
    "VehicleState",
    "Wait",
    "WallClock",
    "AutopilotClock",
    "ZCommand",
    "bridge_loop",
    "decide",
    "full_thrust_speed",
    "memory_link_pair",
    "offline_run",
    "parse_fault",
    "run_bridge",
    "run_sim",
    "sim_loop",
    "thrust_to_z",
    "z_to_thrust",
]
