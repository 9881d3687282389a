"""The bridge against the ArduSub-faithful simulator, in lock-step (docs/mavlink.md, "ArduSub").

The simulator's defaults are ArduSub SITL's (home 584 m above sea level, ``relative_alt`` equal to
the altitude, pilot gain 0.5, the EKF ready after 18 s, ``GLOBAL_POSITION_INT`` at 3 Hz, the 3 s
input hold then disarm): the bridge must read the depth from the pressure, arm only when the
vehicle takes it, fly through the gain, ask for its rates, and hand the vehicle back neutral.
"""

from __future__ import annotations

import io
import math
from dataclasses import replace
from typing import Any

import pytest

pytest.importorskip("pymavlink")

from fuzzysmc.mavlink import (  # noqa: E402
    AutopilotOptions,
    BridgeOptions,
    CStepper,
    RateEstimator,
    SimOptions,
    parse_fault,
    z_to_thrust,
)
from fuzzysmc.mavlink.ardusub import MAV_CMD_SET_MESSAGE_INTERVAL, MESSAGE_IDS  # noqa: E402
from fuzzysmc.mavlink.bridge import bridge_loop  # noqa: E402
from fuzzysmc.mavlink.clock import LockStep, Loop, Wait  # noqa: E402
from fuzzysmc.mavlink.link import MAV_TYPE_ONBOARD_CONTROLLER, StopFlag, send_heartbeat  # noqa: E402
from fuzzysmc.mavlink.pipe import memory_link_pair  # noqa: E402
from fuzzysmc.mavlink.sim import sim_loop  # noqa: E402
from fuzzysmc.mavlink.sim_autopilot import COMMAND_HOLD, DEFAULT_STREAMS  # noqa: E402

from .designed import designed_scenario  # noqa: E402
from .loopback import VEHICLE, Run, lockstep  # noqa: E402

SCENARIO = designed_scenario()
DT = 1.0 / 20.0  # s, the bridge's default control period
QUICK = AutopilotOptions(ekf_delay=2.0)  # ArduSub's defaults, a short boot (the tests' time)


def _fly(duration: float, *faults: str, autopilot: AutopilotOptions = QUICK, **bridge: Any) -> Run:
    bo = BridgeOptions(connect="memory", arm=True, duration=duration, **bridge)
    so = SimOptions(listen="memory", noise=0.0, autopilot=autopilot,
                    faults=tuple(parse_fault(f) for f in faults))  # fmt: skip
    return lockstep(SCENARIO, bo, so)


def _events(run: Run) -> list[str]:
    return [text for _, text in run.summary["events"]]


def test_the_default_vehicle_is_flown_from_the_pressure_through_its_gain() -> None:
    """SITL's defaults: arming is refused until the EKF is ready (18 s) and retried until it
    takes; the depth is the pressure's, zeroed at the start (the altitudes read 584 m); the
    thrust the vehicle applies for each z is the one the bridge computed through gain 0.5."""
    run = _fly(30.0, autopilot=AutopilotOptions())
    assert run.bridge_code == 0, run.bridge_err
    assert run.sim is not None and run.bridge is not None
    refused = [t for t, text in run.sim.messages if text == "arming refused: EKF not ready"]
    armed = [t for t, text in run.sim.messages if text == "armed"]
    assert len(refused) >= 10 and len(armed) == 1 and armed[0] >= 18.0 > refused[-1]
    events = _events(run)
    assert any(
        e.startswith("armed: confirmed by the heartbeat (COMMAND_ACK accepted)") for e in events
    )
    assert any(e.startswith("depth from SCALED_PRESSURE2") for e in events)
    assert run.bridge.gain == 0.5
    # the depth flown is the true depth (noise 0): the simulator logs each sample it sends
    tel = {round(float(r["time"]), 6): float(r["depth"]) for r in run.sim_rows("tel")}
    assert max(tel.values()) > 2.0  # it dived
    flown = [float(r["depth"]) for r in run.log]
    assert min(flown) > -1e-3 and max(flown) <= max(tel.values()) + 1e-3
    # each command's thrust on the vehicle is the bridge's, through the same gain
    for r in run.sim_rows("cmd")[:200]:
        expected = z_to_thrust(VEHICLE, int(r["z_command"]), 0.5)
        assert float(r["thrust"]) == pytest.approx(expected, rel=1e-5, abs=1e-9)  # 6 digits
    assert {row[5] for row in run.bridge.log.rows} <= {
        z_to_thrust(VEHICLE, z, 0.5) for z in range(1001)
    }
    # the requested rates came: GLOBAL_POSITION_INT at 10 Hz, not its default 3 Hz
    assert run.bridge.rates["GLOBAL_POSITION_INT"] == pytest.approx(10.0, abs=1.5)
    assert run.bridge.rates["SCALED_PRESSURE2"] == pytest.approx(10.0, abs=1.5)


def test_relative_alt_above_another_datum_is_refused_with_exit_2() -> None:
    run = _fly(5.0, depth_source="global_position_int")
    assert run.bridge_code == 2
    assert "relative_alt reads a depth of -584.000 m at the start" in run.summary["reason"]
    assert not run.log  # control never started
    assert {int(r["z_command"]) for r in run.sim_rows("cmd")} == {500}  # the stop's neutrals


def test_vfr_hud_forced_is_zeroed_at_the_start() -> None:
    """``VFR_HUD.alt`` is 584 m above sea level: used relative to its start, it is the depth."""
    run = _fly(15.0, depth_source="vfr_hud", rate_source="estimator")
    assert run.bridge_code == 0, run.bridge_err
    assert abs(float(run.log[0]["depth"])) < 1e-3 and max(float(r["depth"]) for r in run.log) > 1.0


def test_arming_that_never_takes_is_refused_with_exit_2() -> None:
    run = _fly(5.0, autopilot=AutopilotOptions(ekf_delay=100.0), wait=4.0)
    assert run.bridge_code == 2
    assert run.summary["reason"] == (
        "refused: arming not confirmed (COMMAND_ACK failed) within 4 s"
    )
    assert run.sim is not None
    assert sum(t == "arming refused: EKF not ready" for _, t in run.sim.messages) >= 4  # retried
    assert not run.log


def test_a_depth_rate_below_the_required_one_is_refused() -> None:
    run = _fly(5.0, telemetry=10.0, min_rate=20.0)
    assert run.bridge_code == 2
    assert "SCALED_PRESSURE2 arrives at" in run.summary["reason"]
    assert "below the required 20 Hz" in run.summary["reason"]


def test_a_missing_gain_parameter_is_refused_naming_it() -> None:
    ap = AutopilotOptions(ekf_delay=2.0, params={"JS_GAIN_DEFAULT": 0.5})
    run = _fly(5.0, autopilot=ap)
    assert run.bridge_code == 2
    assert "JS_THR_GAIN" in run.summary["reason"]


def test_a_mode_the_bridge_does_not_fly_in_is_refused() -> None:
    with pytest.raises(ValueError, match="--set-mode: 'ALT_HOLD' is not a mode the bridge flies"):
        _fly(5.0, set_mode="ALT_HOLD")


def _resumed(run: Run, status: str) -> tuple[int, int]:
    """Indices of the first log row with ``status`` and of the first ``ok`` row after it."""
    rows = run.log
    off = next(i for i, r in enumerate(rows) if r["status"] == status)
    back = next(i for i in range(off, len(rows)) if rows[i]["status"] == "ok")
    return off, back


def _fresh_first_command(run: Run, k: int) -> float:
    """The thrust a freshly reset controller requests at row ``k``'s inputs (the oracle of
    "the integrators were reset": nothing of the flight before is left in it)."""
    stepper = CStepper.from_scenario(SCENARIO, DT)
    stepper.reset()
    r = run.log[k]
    u, _, status = stepper.step(
        float(r["time"]), float(r["depth"]), float(r["depth_rate"]), float(r["z_d"]), 0.0, 0.0
    )
    assert status == "ok"
    return u


@pytest.mark.parametrize(
    ("fault", "status"), [("disarm@10+6", "disarmed"), ("althold@10+6", "mode")]
)
def test_the_pilot_taking_the_vehicle_gives_neutral_a_reset_and_a_clean_resume(
    fault: str, status: str
) -> None:
    """A disarm (or ALT_HOLD) mid-flight: the bridge sends neutral from the heartbeat that says
    so, never steps its controller meanwhile, and resumes with it reset when the vehicle is armed
    in MANUAL again (its first command is a fresh controller's: no wind-up, no jump)."""
    run = _fly(30.0, fault)
    assert run.bridge_code == 0, run.bridge_err
    off, back = _resumed(run, status)
    rows = run.log
    assert all(r["status"] == status for r in rows[off:back])
    assert all(int(r["z_command"]) == 500 for r in rows[off:back])
    t_fault = float(run.sim_rows("cmd")[0]["time"]) + 10.0
    first_neutral = next(float(r["time"]) for r in run.sim_rows("cmd")
                         if float(r["time"]) > t_fault and int(r["z_command"]) == 500)  # fmt: skip
    assert first_neutral <= t_fault + 1.0 + DT + 1e-9  # the next 1 Hz heartbeat says it
    assert float(rows[back]["thrust_request"]) == pytest.approx(_fresh_first_command(run, back))
    events = _events(run)
    assert any(e.startswith("vehicle armed in MANUAL: control resumes from") for e in events)
    if status == "mode":  # ALT_HOLD held the depth the vehicle had meanwhile
        depths = [float(r["depth"]) for r in rows[off + 20 : back]]
        assert max(depths) - min(depths) < 0.3
        assert any(e == "vehicle in ALT_HOLD: neutral, controller reset" for e in events)
    else:
        assert any(e == "vehicle disarmed: neutral, controller reset" for e in events)


def _killed(loop: Loop[Any], clock: LockStep, at: float) -> Loop[None]:
    """The bridge's loop until ``at`` (s), then gone without a word (SIGKILL)."""
    w = next(loop)
    while clock.now() < at:
        yield w
        w = loop.send(None)
    loop.close()


def test_a_killed_bridge_leaves_the_vehicle_to_ardusubs_hold_then_disarm() -> None:
    so = SimOptions(listen="memory", noise=0.0, autopilot=QUICK, duration=40.0)
    bo = BridgeOptions(connect="memory", arm=True)
    clock = LockStep(limit=41.0)
    sim_end, bridge_end = memory_link_pair()
    bridge = bridge_loop(
        bo, CStepper.from_scenario(SCENARIO, DT), RateEstimator(SCENARIO, DT), VEHICLE,
        SCENARIO.reference, io.StringIO(), clock, StopFlag(), bridge_end,
    )  # fmt: skip
    sim, _ = clock.run([sim_loop(VEHICLE, so, io.StringIO(), clock, StopFlag(), sim_end),
                        _killed(bridge, clock, 20.0)])  # fmt: skip
    rows = [r for r in sim.rows if r[1] == "cmd"]
    last = rows[-1][0]
    assert 19.9 <= last < 20.0 and rows[-1][2] != 500  # it was commanding when killed
    (timeout,) = [r for r in sim.rows if r[1] == "timeout"]
    assert abs(timeout[0] - last - COMMAND_HOLD) < 0.01  # held 3 s, then...
    assert (
        sim.disarms == 1
        and [r[1] for r in sim.rows if r[1].startswith("thrust_")][-1] == "thrust_off"
    )


def test_the_simulators_default_streams_and_their_requested_rates() -> None:
    """Without requests: ArduSub SITL's rates; ``MAV_CMD_SET_MESSAGE_INTERVAL`` changes one, and
    is acknowledged."""
    counts: dict[str, list[float]] = {}

    def client(clock: LockStep, link: Any) -> Loop[None]:
        send_heartbeat(link, MAV_TYPE_ONBOARD_CONTROLLER)
        asked = False
        while clock.now() < 20.0:
            while (msg := link.recv_msg()) is not None:
                counts.setdefault(msg.get_type(), []).append(clock.now())
            if clock.now() >= 10.0 and not asked:
                gpi = MESSAGE_IDS["GLOBAL_POSITION_INT"]
                link.mav.command_long_send(
                    1, 1, MAV_CMD_SET_MESSAGE_INTERVAL, 0, gpi, 50000, 0, 0, 0, 0, 0
                )
                asked = True
            yield Wait(link, clock.now() + 0.5)

    so = SimOptions(listen="memory", duration=21.0)
    lockstep(SCENARIO, sim=so, clients=[client], silent=True)

    def rate(kind: str, a: float, b: float) -> float:
        return sum(a <= t < b for t in counts[kind]) / (b - a)

    for kind in ("GLOBAL_POSITION_INT", "VFR_HUD", "SCALED_PRESSURE2"):
        assert rate(kind, 1.0, 10.0) == pytest.approx(DEFAULT_STREAMS[kind], abs=0.3)
    assert rate("GLOBAL_POSITION_INT", 11.0, 20.0) == pytest.approx(20.0, abs=0.3)
    assert "COMMAND_ACK" in counts and "NAMED_VALUE_FLOAT" in counts


def test_the_simulators_altitudes_are_above_sea_level_and_zero_before_the_ekf() -> None:
    seen: list[tuple[float, float, float]] = []

    def client(clock: LockStep, link: Any) -> Loop[None]:
        send_heartbeat(link, MAV_TYPE_ONBOARD_CONTROLLER)
        while clock.now() < 25.0:
            while (msg := link.recv_msg()) is not None:
                if msg.get_type() == "VFR_HUD":
                    seen.append((clock.now(), msg.alt, math.nan))
            yield Wait(link, clock.now() + 0.5)

    lockstep(SCENARIO, sim=SimOptions(listen="memory", noise=0.0, duration=26.0),
             clients=[client], silent=True)  # fmt: skip
    assert {alt for t, alt, _ in seen if t < 18.0} == {0.0}
    assert {alt for t, alt, _ in seen if t >= 18.0} == {584.0}
    assert replace(SimOptions(listen="x")).home_alt == 584.0


def test_a_measured_curve_is_flown_at_the_battery_voltage_sys_status_reports() -> None:
    """``--thrust-map curve``: the bridge asks for SYS_STATUS and turns each thrust into z through
    the vehicle's measured curve at the voltage the simulator sends, and the simulator's thrust
    for that z (the same curve, the same voltage) is the bridge's."""
    volts = 15.2  # not the vehicle file's 16 V: the map must follow what is reported
    bo = BridgeOptions(connect="memory", arm=True, duration=20.0, thrust_map="curve")
    so = SimOptions(listen="memory", noise=0.0, autopilot=QUICK, voltage=volts)
    run = lockstep(SCENARIO, bo, so)
    assert run.bridge_code == 0, run.bridge_err
    assert run.bridge is not None
    cmds = run.sim_rows("cmd")
    assert len(cmds) > 100
    for r in cmds:
        expected = z_to_thrust(VEHICLE, int(r["z_command"]), 0.5, volts)
        assert float(r["thrust"]) == pytest.approx(expected, rel=1e-5, abs=1e-9)
    # the bridge's own thrust for its z is the same curve at that voltage, not the file's 16 V
    late = [row for row in run.bridge.log.rows if row[0] > 5.0 and row[6] != 500]
    assert late
    for row in late[:50]:
        assert row[5] == pytest.approx(z_to_thrust(VEHICLE, row[6], 0.5, volts), rel=1e-9)
    assert any(row[5] != pytest.approx(z_to_thrust(VEHICLE, row[6], 0.5, 16.0)) for row in late)
