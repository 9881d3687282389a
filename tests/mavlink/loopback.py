"""Helpers of the loopback tests: the simulator and the bridge in lock-step, and one real-time run.

:func:`lockstep` flies the bridge against ``mavlink-sim`` in one process on one simulated clock
(``fuzzysmc.mavlink.clock.LockStep``) over an in-memory MAVLink link (real bytes, pymavlink's
parser): no wall clock anywhere, so a run is the same bit for bit whatever the machine's load.
:func:`realtime` runs the two commands as processes over UDP on 127.0.0.1 (the smoke test).
"""

from __future__ import annotations

import csv
import io
import json
import math
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from fuzzysmc.mavlink import (
    AutopilotOptions,
    BridgeOptions,
    BridgeOutcome,
    CStepper,
    RateEstimator,
    SimOptions,
    SimOutcome,
)
from fuzzysmc.mavlink.bridge import bridge_loop
from fuzzysmc.mavlink.clock import LockStep, Loop, Wait
from fuzzysmc.mavlink.link import StopFlag
from fuzzysmc.mavlink.pipe import memory_link_pair
from fuzzysmc.mavlink.sim import sim_loop
from fuzzysmc.scenario import Scenario
from fuzzysmc.vehicles import Vehicle
from tests.mavlink.designed import SIM_VEHICLE, sim_vehicle_file

#: The vehicle the simulator flies (in sea water, where it floats until the bridge takes over:
#: tests/mavlink/designed.py).
VEHICLE: Vehicle = SIM_VEHICLE
WALL_MARGIN = 60.0  # s of wall time beyond the real-time run's own duration: nobody lives longer


#: The ideal vehicle of the agreement tests: the surface at altitude 0 (``relative_alt`` is minus
#: the depth), ``vz`` exact, the EKF ready at once, the throttle gain 1, every depth stream at
#: 10 Hz. The ArduSub-faithful defaults are flown by tests/mavlink/test_ardusub.py.
IDEAL_SIM: dict[str, Any] = {
    "noise": 0.0, "rate": 10.0, "home_alt": 0.0, "vz_lag": 0.0, "vz_noise": 0.0,
    "autopilot": AutopilotOptions(ekf_delay=0.0, params={"JS_GAIN_DEFAULT": 1.0, "JS_THR_GAIN": 1.0}),
}  # fmt: skip
#: The bridge as those tests fly it: it arms, depth from ``relative_alt`` (the offline loop's).
IDEAL_BRIDGE: dict[str, Any] = {"arm": True, "depth_source": "global_position_int", "measure": 1.0}


def ideal_bridge(**kw: Any) -> BridgeOptions:
    """The bridge's options for the ideal vehicle (:data:`IDEAL_BRIDGE`, ``kw`` over them)."""
    return BridgeOptions(connect="memory", **(IDEAL_BRIDGE | kw))


def ideal_sim(**kw: Any) -> SimOptions:
    """The ideal vehicle's options (:data:`IDEAL_SIM`, ``kw`` over them)."""
    return SimOptions(listen="memory", **(IDEAL_SIM | kw))


def _rows(text: str) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(text)))


@dataclass
class Run:
    """What a loopback run left: exit codes, the bridge's outcome as its summary, both logs."""

    bridge_code: int
    sim_code: int
    bridge_err: str
    summary: dict[str, Any]
    log: list[dict[str, str]]
    sim_log: list[dict[str, str]]
    bridge: BridgeOutcome | None = None  # the objects themselves (lock-step runs)
    sim: SimOutcome | None = None
    bridge_out: str = ""

    def sim_rows(self, event: str) -> list[dict[str, str]]:
        return [r for r in self.sim_log if r["event"] == event]


@dataclass
class Stop:
    """Set the bridge's stop flag to ``signal`` at the simulated time ``at`` (s)."""

    at: float
    signal: int
    flag: StopFlag = field(default_factory=StopFlag)

    def loop(self) -> Loop[None]:
        yield Wait(None, self.at)
        self.flag.received = self.signal


def lockstep(
    scenario: Scenario,
    bridge: BridgeOptions | None = None,
    sim: SimOptions | None = None,
    *,
    stop: Stop | None = None,
    clients: Sequence[Callable[[LockStep, Any], Loop[Any]]] = (),
    silent: bool = False,
    estimator: Any = None,
) -> Run:
    """Fly ``scenario`` (its control period the bridge's) against the simulator, in lock-step.

    The defaults: :func:`ideal_bridge` and :func:`ideal_sim` (20 Hz, 10 Hz telemetry, no depth
    noise), the simulator running 15 s beyond the bridge's duration, its preflight and its EKF
    delay. ``clients``: further participants,
    each given the clock and its own link end to the simulator (``silent``: no bridge at all).
    ``estimator``: the bridge's (default: the scenario's :class:`RateEstimator`).
    """
    bo = bridge or ideal_bridge()
    so = sim or ideal_sim()
    if math.isinf(so.duration):
        flight = bo.duration if math.isfinite(bo.duration) else 60.0
        so = replace(so, duration=flight + 15.0 + bo.measure + so.autopilot.ekf_delay)
    clock = LockStep(limit=so.duration + 1.0)  # nothing outlives the simulator
    sim_end, bridge_end = memory_link_pair((so.system, so.component), (bo.source_system, 191))
    dt = 1.0 / bo.rate
    err = io.StringIO()
    stop_flag = stop.flag if stop is not None else StopFlag()
    loops: list[Loop[Any]] = [sim_loop(VEHICLE, so, io.StringIO(), clock, StopFlag(), sim_end)]
    names = ["sim"]
    if not silent:
        stepper = CStepper.from_scenario(scenario, dt)
        estimator = estimator if estimator is not None else RateEstimator(scenario, dt)
        loops.append(
            bridge_loop(
                bo,
                stepper,
                estimator,
                VEHICLE,
                scenario.reference,
                err,
                clock,
                stop_flag,
                bridge_end,
            )  # fmt: skip
        )
        names.append("bridge")
    for i, client in enumerate(clients):
        loops.append(client(clock, bridge_end if silent and i == 0 else None))
        names.append(f"client {i}")
    if stop is not None:
        loops.append(stop.loop())
        names.append("stop")
    results = clock.run(loops, names)
    s_out: SimOutcome = results[0]
    if silent:
        return Run(-1, s_out.code, "", {}, [], _rows(s_out.to_csv()), None, s_out)
    b_out: BridgeOutcome = results[1]
    summary = {
        "exit_code": b_out.code,
        "reason": b_out.reason,
        "vehicle_system": b_out.vehicle_system,
        "max_lateness": b_out.max_lateness,
        "counters": b_out.counters,
        "events": [[t, text] for t, text in b_out.events],
    }
    return Run(
        b_out.code, s_out.code, err.getvalue(), summary, _rows(b_out.log.to_csv()),
        _rows(s_out.to_csv()), b_out, s_out,
    )  # fmt: skip


# -- the real-time smoke test: two processes over UDP -------------------------------------------


def free_udp_port() -> int:
    """A UDP port on 127.0.0.1 that was free a moment ago."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def fuzzysmc_command(*args: str) -> list[str]:
    return [sys.executable, "-m", "fuzzysmc", *args]


def read_csv(path: Path) -> list[dict[str, str]]:
    if not path.exists():
        return []
    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


def link_lateness(run: Run) -> float:
    """The worst delay (s) of a command's arrival at the simulator, beyond the first one's.

    The bridge sends one command per control period at ``k dt`` (its log's times); the simulator
    logs when each arrives and applies it from then on. The spread of ``(arrival_k - arrival_0) -
    (t_k - t_0)`` covers the tick's lateness, the transport and the simulator's reading delay; at
    least the bridge's own measured tick lateness.
    """
    arrivals = [float(r["time"]) for r in run.sim_rows("cmd")]
    ticks = [float(r["time"]) for r in run.log]
    n = min(len(arrivals), len(ticks))
    d = [(arrivals[k] - arrivals[0]) - (ticks[k] - ticks[0]) for k in range(n)]
    spread = max(d) - min(d) if d else math.inf
    return max(spread, float(run.summary.get("max_lateness", math.inf)))


def realtime(
    tmp: Path, scenario: Path, bridge_args: list[str], speed: float, sim_duration: float
) -> Run:
    """``fuzzysmc mavlink-sim`` and ``fuzzysmc mavlink`` as processes on 127.0.0.1, ``--speed``
    ``speed`` on both; both stop by themselves, any process alive ``WALL_MARGIN`` s after the
    simulator's duration (in wall time) is killed and the run fails."""
    port = free_udp_port()
    sim_log, log, summary = tmp / "sim.csv", tmp / "bridge.csv", tmp / "bridge.json"
    sim = subprocess.Popen(
        fuzzysmc_command(
            "mavlink-sim", str(sim_vehicle_file()), "--listen", f"udpin:127.0.0.1:{port}",
            "--speed", str(speed), "--noise", "0", "--duration", str(sim_duration),
            "--log", str(sim_log), "--rate", "10", "--home-alt", "0", "--vz-lag", "0",
            "--vz-noise", "0", "--ekf-delay", "0", "--param", "JS_GAIN_DEFAULT=1",
        ),
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    bridge = subprocess.Popen(
        fuzzysmc_command(
            "mavlink", str(scenario), "--connect", f"udpout:127.0.0.1:{port}",
            "--speed", str(speed), "--wait", "30", "--log", str(log), "--json", str(summary),
            "--arm", "--depth-source", "global_position_int", "--measure", "1", *bridge_args,
        ),
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    deadline = time.monotonic() + sim_duration / speed + WALL_MARGIN
    try:
        out, err = bridge.communicate(timeout=max(deadline - time.monotonic(), 1.0))
        sim.send_signal(signal.SIGTERM)  # the bridge is done: the simulator may stop too
        sim.communicate(timeout=max(deadline - time.monotonic(), 1.0))
    finally:
        for p in (bridge, sim):
            if p.poll() is None:
                p.kill()
                p.wait()
    doc = json.loads(summary.read_text()) if summary.exists() else {}
    return Run(
        bridge.returncode, sim.returncode, err, doc, read_csv(log), read_csv(sim_log),
        bridge_out=out,
    )  # fmt: skip
