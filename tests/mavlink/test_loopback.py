"""The bridge against the simulator over real MAVLink bytes, in lock-step (docs/mavlink.md).

Every run but the last test's is lock-step (``loopback.lockstep``): the two loops share one
simulated clock in one process, over an in-memory link, so every time below is exact and every
bound is derived from the schedule, not from the machine's load. The last test is the one
real-time run: both commands as processes over UDP.
"""

from __future__ import annotations

import io
import math
import os
import signal
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("pymavlink")

import fuzzysmc  # noqa: E402
from fuzzysmc.mavlink import (  # noqa: E402
    COMMAND_HOLD,
    DEPTH_TIMEOUT,
    HEARTBEAT_TIMEOUT,
    NEUTRAL_REPEATS,
    BridgeOptions,
    CStepper,
    RateEstimator,
    SimOptions,
    offline_run,
    parse_fault,
    z_to_thrust,
)
from fuzzysmc.mavlink.bridge import bridge_loop  # noqa: E402
from fuzzysmc.mavlink.clock import LockStep, Loop, Wait  # noqa: E402
from fuzzysmc.mavlink.link import (  # noqa: E402
    MAV_TYPE_ONBOARD_CONTROLLER,
    SignalFlag,
    StopFlag,
    send_heartbeat,
)
from fuzzysmc.mavlink.physics import DEFAULT_STEP  # noqa: E402
from fuzzysmc.mavlink.pipe import memory_link_pair  # noqa: E402

from .agreement import lockstep_timing, offline_scenario, realtime_timing, tolerance  # noqa: E402
from .designed import STEP, designed_file, designed_scenario  # noqa: E402
from .loopback import (  # noqa: E402
    IDEAL_SIM,
    VEHICLE,
    Run,
    Stop,
    ideal_bridge,
    ideal_sim,
    link_lateness,
    lockstep,
    realtime,
)

SCENARIO = designed_scenario()  # fuzzysmc design bluerov2_heavy --step 5, made at test time
RATE, TELEMETRY = 20.0, 10.0  # Hz: the bridge's and the simulator's defaults
DT = 1.0 / RATE
LEAD = DT / 2.0  # s: the bridge's time zero is half a period after a sample (docs/mavlink.md)
T_FINAL = SCENARIO.simulation.t_final  # s, the design's duration (6/lam + 10 s)


def _bridge(**kw: Any) -> BridgeOptions:
    return ideal_bridge(**kw)


def _sim(*faults: str, **kw: Any) -> SimOptions:
    return ideal_sim(faults=tuple(parse_fault(f) for f in faults), **kw)


def _commands(run: Run, after: float = -math.inf) -> list[tuple[float, int]]:
    return [
        (float(r["time"]), int(r["z_command"]))
        for r in run.sim_rows("cmd")
        if float(r["time"]) > after
    ]


def _first_cmd(run: Run) -> float:
    """The simulator time (s) of the first command: its faults count from there."""
    return float(run.sim_rows("cmd")[0]["time"])


def _columns(rows: list[tuple[Any, ...]]) -> np.ndarray:
    return np.array([r[:8] for r in rows], dtype=np.float64)


@pytest.mark.parametrize("rate_source", ["vz", "estimator"])
def test_closed_loop_equals_the_link_free_loop_and_agrees_with_the_offline_simulation(
    rate_source: str,
) -> None:
    """Lock-step: the link (bytes, parser, clocks, the bridge's loop) changes nothing against
    ``offline_run`` on the same schedule (bit for bit), and the flight lies within the derived
    tolerance of ``fuzzysmc.simulate`` of the same scenario (tests/mavlink/agreement.py)."""
    estimator = rate_source == "estimator"
    run = lockstep(SCENARIO, _bridge(duration=T_FINAL, rate_source=rate_source))
    assert run.bridge_code == 0, run.bridge_err
    assert run.bridge is not None
    assert run.summary["max_lateness"] < 1e-9  # no tick is late in lock-step
    assert abs(float(run.log[-1]["depth"]) - STEP) < 0.02 * STEP  # inside the 2 % band
    assert all(r["status"] == "ok" for r in run.log)
    assert not any(int(r["saturated"]) for r in run.log)
    # 1. the link-free loop, sampled as the lock-step schedule samples: equal, bit for bit
    sc = offline_scenario(designed_file_cached(), RATE, TELEMETRY, estimator)
    free = offline_run(
        CStepper.from_scenario(sc, DT), RateEstimator(sc, DT), VEHICLE, sc.reference,
        rate=RATE, telemetry_rate=TELEMETRY, duration=T_FINAL, use_vz=not estimator,
        quantise=True, lead=LEAD,
    )  # fmt: skip
    a, b = _columns(run.bridge.log.rows), _columns(free.rows)
    assert a.shape == b.shape
    assert np.array_equal(a, b, equal_nan=True)
    # 2. the offline simulation of the same scenario: within the derived tolerance
    ref = fuzzysmc.simulate(sc, backend="c")
    rm = fuzzysmc.compute_metrics(ref)
    tau = lockstep_timing(TELEMETRY, DT, LEAD)  # also the logged sample's worst age
    tol = tolerance(ref, sc, VEHICLE, TELEMETRY, tau, estimator, age=tau)
    m = run.bridge.log.metrics(sc.reference, DT, sc.controller.phi)
    assert m is not None and math.isfinite(m.t_settle)
    assert abs(m.iae - rm.iae) <= tol.iae, (m.iae, rm.iae, tol.iae)
    assert tol.settle[0] <= m.t_settle <= tol.settle[1], (m.t_settle, rm.t_settle, tol.settle)
    z = a[:, 1]
    n = min(z.size, ref.time.size)
    gap = np.abs(z[:n] - ref.traces["z"][:n]) - tol.envelope[:n]
    k = int(np.argmax(gap))
    assert float(gap[k]) <= 0.0, (ref.time[k], z[k], ref.traces["z"][k], tol.envelope[k])


_DESIGNED: list[Path] = []


def designed_file_cached() -> Path:
    """The designed scenario as a file (offline_scenario reads one), written once per session."""
    if not _DESIGNED:
        import tempfile

        _DESIGNED.append(designed_file(Path(tempfile.mkdtemp(prefix="fuzzysmc-loopback-"))))
    return _DESIGNED[0]


def test_a_lockstep_run_is_bit_reproducible() -> None:
    """The same run twice, with depth noise and foreign traffic: the same bytes, the same log."""
    args = (_bridge(duration=12.0, max_depth=20.0), _sim("foreign@2+3", noise=0.01, seed=7))
    one, two = lockstep(SCENARIO, *args), lockstep(SCENARIO, *args)
    assert one.bridge is not None and two.bridge is not None
    assert one.bridge.log.rows == two.bridge.log.rows
    assert one.bridge.log.signals == two.bridge.log.signals
    assert one.sim_log == two.sim_log and one.summary == two.summary
    assert one.summary["counters"]["foreign"] > 0  # the run did exercise the foreign traffic


def test_the_tolerance_covers_the_links_sampling_and_quantisation_without_the_link() -> None:
    """The link-free loop (offline_run: the bridge's own control period, 10 Hz samples encoded as
    on the wire, quantised z) lies within the tolerance, sampled at the ticks or half a period
    before them (the lock-step schedule)."""
    for estimator in (False, True):
        sc = offline_scenario(designed_file_cached(), RATE, TELEMETRY, estimator)
        ref = fuzzysmc.simulate(sc, backend="c")
        rm = fuzzysmc.compute_metrics(ref)
        for lead in (0.0, LEAD):
            tol = tolerance(
                ref, sc, VEHICLE, TELEMETRY, lockstep_timing(TELEMETRY, DT, lead), estimator
            )
            log = offline_run(
                CStepper.from_scenario(sc, DT), RateEstimator(sc, DT), VEHICLE, sc.reference,
                rate=RATE, telemetry_rate=TELEMETRY, duration=T_FINAL, use_vz=not estimator,
                quantise=True, lead=lead,
            )  # fmt: skip
            lm = log.metrics(sc.reference, DT, sc.controller.phi)
            assert lm is not None
            assert abs(lm.iae - rm.iae) <= tol.iae
            assert tol.settle[0] <= lm.t_settle <= tol.settle[1]


def test_no_depth_gives_neutral_after_half_a_second_and_control_resumes() -> None:
    run = lockstep(SCENARIO, _bridge(duration=14.0), _sim("depth@6+3"))
    assert run.bridge_code == 0, run.bridge_err
    t0 = _first_cmd(run)
    last_sample = max(float(r["time"]) for r in run.sim_rows("tel") if float(r["time"]) < t0 + 6)
    cmds = _commands(run, after=last_sample)
    first_neutral = next(t for t, z in cmds if z == 500)
    # lock-step: the sample arrives when sent, the first tick more than 0.5 s later goes neutral
    assert last_sample + DEPTH_TIMEOUT < first_neutral <= last_sample + DEPTH_TIMEOUT + DT + 1e-9
    assert all(z == 500 for t, z in cmds if first_neutral <= t < t0 + 9.0)
    back = min(float(r["time"]) for r in run.sim_rows("tel") if float(r["time"]) >= t0 + 9.0)
    assert next(t for t, z in cmds if t > back and z != 500) <= back + DT + 1e-9  # resumes
    assert any("failsafe: no depth" in text for _, text in run.summary["events"])
    assert "no_depth" in {r["status"] for r in run.log}


def test_lost_heartbeat_gives_neutral_after_two_seconds() -> None:
    run = lockstep(SCENARIO, _bridge(duration=14.0), _sim("heartbeat@4.5+4"))
    assert run.bridge_code == 0, run.bridge_err
    t0 = _first_cmd(run)
    last_hb = max(float(r["time"]) for r in run.sim_rows("hb") if float(r["time"]) < t0 + 4.5)
    cmds = _commands(run, after=last_hb)
    first_neutral = next(t for t, z in cmds if z == 500)
    assert last_hb + HEARTBEAT_TIMEOUT < first_neutral <= last_hb + HEARTBEAT_TIMEOUT + DT + 1e-9
    back = min(float(r["time"]) for r in run.sim_rows("hb") if float(r["time"]) >= t0 + 8.5)
    assert next(t for t, z in cmds if t > back and z != 500) <= back + DT + 1e-9  # resumes
    assert any("failsafe: no heartbeat" in text for _, text in run.summary["events"])


def test_max_depth_gives_neutral_and_a_failsafe_exit() -> None:
    run = lockstep(SCENARIO, _bridge(duration=30.0, max_depth=2.0))
    assert run.bridge_code == 3, run.bridge_err
    assert "max depth 2 m exceeded" in run.summary["reason"]
    cmds = _commands(run)
    assert [z for _, z in cmds[-NEUTRAL_REPEATS:]] == [500] * NEUTRAL_REPEATS
    assert any(z != 500 for _, z in cmds[:-NEUTRAL_REPEATS])
    t_stop = cmds[-NEUTRAL_REPEATS][0]
    crossed = min(float(r["time"]) for r in run.sim_rows("tel") if float(r["depth"]) > 2.0)
    assert crossed < t_stop <= crossed + DT + 1e-9  # the first tick after the sample stops it


@pytest.mark.parametrize(("sig", "code"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_stop_signal_sends_neutral_three_times_then_exits(sig: int, code: int) -> None:
    """The signal (set at 5 s of simulated time, as the handler sets it) ends control at the
    bridge's next wake-up: neutral three times a quarter period apart, exit 128 + signal."""
    run = lockstep(SCENARIO, _bridge(), _sim(duration=30.0), stop=Stop(5.0, sig))
    assert run.bridge_code == code, run.bridge_err
    cmds = _commands(run)
    last_active = max(i for i, (_, z) in enumerate(cmds) if z != 500)
    assert cmds[last_active][0] < 5.0 <= cmds[last_active + 1][0]
    tail = cmds[last_active + 1 :]
    assert [z for _, z in tail] == [500] * NEUTRAL_REPEATS
    gaps = np.diff([t for t, _ in tail])
    assert np.allclose(gaps, DT / 4.0, rtol=0, atol=1e-9)
    assert run.log and run.log[-1]["status"] == "ok"  # the log was still written
    assert f"{'SIGINT' if sig == signal.SIGINT else 'SIGTERM'} received" in run.summary["reason"]


def test_the_signal_flag_turns_a_signal_into_the_stop_flag() -> None:
    before = signal.getsignal(signal.SIGTERM)
    with SignalFlag() as flag:
        assert flag.received is None
        os.kill(os.getpid(), signal.SIGTERM)
        for _ in range(1000):  # the handler runs between bytecodes of the main thread
            if flag.received is not None:
                break
        assert flag.received == signal.SIGTERM
    assert signal.getsignal(signal.SIGTERM) is before  # restored


def test_foreign_and_garbage_messages_are_ignored_and_counted() -> None:
    run = lockstep(SCENARIO, _bridge(duration=10.0, max_depth=20.0), _sim("foreign@1"))
    assert run.bridge_code == 0, run.bridge_err  # the 100 m depths of others never tripped it
    c = run.summary["counters"]
    assert c["foreign"] > 20 and c["bad_data"] > 0
    assert run.summary["vehicle_system"] == 1
    # a garbage frame header may swallow the real message behind it (as on a real link): a lost
    # depth sample or a lost 1 Hz heartbeat is the contract at work; a foreign depth never is
    statuses = [r["status"] for r in run.log]
    assert set(statuses) <= {"ok", "no_depth", "no_heartbeat"}, sorted(set(statuses))
    assert statuses.count("ok") >= 0.75 * len(statuses), sorted(set(statuses))
    assert max(float(r["depth"]) for r in run.log) < 5.0


def test_nonfinite_depth_stops_with_neutral() -> None:
    run = lockstep(SCENARIO, _bridge(duration=10.0, depth_source="vfr_hud"), _sim("nan@3"))
    assert run.bridge_code == 3, run.bridge_err
    assert "non-finite depth" in run.summary["reason"]
    assert [z for _, z in _commands(run)][-NEUTRAL_REPEATS:] == [500] * NEUTRAL_REPEATS
    # VFR_HUD has no vz: the scenario's estimator gave the heave rate
    assert all(r["depth_rate"] not in ("", "nan") for r in run.log)


def test_no_vehicle_exits_with_a_failsafe_status() -> None:
    """Nobody at the other end of the link: exit 3 when --wait is over, neutral sent anyway."""
    clock = LockStep(limit=60.0)
    far, near = memory_link_pair()
    loop = bridge_loop(
        _bridge(wait=5.0), CStepper.from_scenario(SCENARIO, DT), RateEstimator(SCENARIO, DT),
        VEHICLE, SCENARIO.reference, io.StringIO(), clock, StopFlag(), near,
    )  # fmt: skip
    (out,) = clock.run([loop])
    assert out.code == 3 and out.reason == "no vehicle heartbeat within 5 s"
    assert 5.0 <= clock.now() <= 5.0 + 2 * DT / 4.0 + 1e-9  # the wait, then the neutrals
    kinds = []
    while (msg := far.recv_msg()) is not None:
        kinds.append(msg.get_type())
    assert kinds.count("HEARTBEAT") == 6 and kinds.count("MANUAL_CONTROL") == NEUTRAL_REPEATS


def test_controller_nonfinite_status_gives_neutral() -> None:
    """VFR_HUD carries no vz: forcing vz gives the controller a non-finite rate, hence neutral.

    Also asks for MANUAL mode and arming, both confirmed by the simulator's heartbeat.
    """
    bo = _bridge(
        duration=3.0, depth_source="vfr_hud", rate_source="vz", set_mode="MANUAL", arm=True
    )
    run = lockstep(SCENARIO, bo)
    assert run.bridge_code == 0, run.bridge_err
    events = [text for _, text in run.summary["events"]]
    assert "mode MANUAL requested" in events and "arming requested" in events
    assert any(e.startswith("mode MANUAL confirmed by the heartbeat") for e in events)
    assert any(e.startswith("armed: confirmed by the heartbeat") for e in events)
    assert "failsafe: controller non-finite status -> neutral" in events
    assert {r["status"] for r in run.log} == {"controller_nonfinite"}
    assert {z for _, z in _commands(run)} == {500}


def test_a_live_target_drives_an_ascent_through_the_upward_thrust_map() -> None:
    run = lockstep(SCENARIO, _bridge(duration=40.0, target=1.0, start_depth=4.0), _sim(z0=4.0))
    assert run.bridge_code == 0, run.bridge_err
    assert float(run.log[0]["z_d"]) == 1.0 and float(run.log[0]["depth"]) > 3.5
    # near the target: within the design's band (2 % of its 5 m step), which holds the steady
    # offset of the uncompensated dead-band and the boundary layer at 20 Hz (about 8 cm,
    # docs/mavlink.md), not the 2 % band of this 3 m ascent (6 cm), which 40 s only just reach
    assert abs(float(run.log[-1]["depth"]) - 1.0) < 0.02 * STEP
    ups = [int(r["z_command"]) for r in run.log if float(r["thrust"]) < 0.0]
    assert ups and all(z > 500 for z in ups)  # upward thrust is z above neutral


def test_the_simulator_holds_a_command_for_three_seconds_then_disarms() -> None:
    def client(clock: LockStep, link: Any) -> Loop[None]:
        send_heartbeat(link, MAV_TYPE_ONBOARD_CONTROLLER)
        while link.recv_match(type="HEARTBEAT") is None:
            yield Wait(link, clock.now() + 0.1)
        link.mav.manual_control_send(1, 0, 0, 300, 0, 0)  # one command, then silence
        yield Wait(None, clock.now() + 5.0)

    autopilot = replace(IDEAL_SIM["autopilot"], armed=True)
    run = lockstep(SCENARIO, sim=_sim(duration=7.0, autopilot=autopilot), clients=[client],
                   silent=True)  # fmt: skip
    cmd, out = run.sim_rows("cmd"), run.sim_rows("timeout")
    assert len(cmd) == 1 and int(cmd[0]["z_command"]) == 300 and len(out) == 1
    thrust = z_to_thrust(VEHICLE, 300)
    assert thrust > 0 and float(cmd[0]["thrust"]) == pytest.approx(thrust, rel=1e-5)  # 6 digits
    held = float(out[0]["time"]) - float(cmd[0]["time"])
    assert abs(held - COMMAND_HOLD) <= DEFAULT_STEP + 1e-4  # ends on an integration step
    assert float(out[0]["depth"]) > float(cmd[0]["depth"]) + 0.1  # it dived meanwhile
    assert run.sim is not None and run.sim.disarms == 1  # ArduSub's pilot-input failsafe
    off = run.sim_rows("thrust_off")
    assert off and float(off[-1]["time"]) == pytest.approx(float(out[0]["time"]))


def _largest_gap(times: list[float]) -> float:
    return max((b - a for a, b in zip(times, times[1:], strict=False)), default=0.0)


def test_the_real_time_smoke_run_agrees_within_a_tolerance_from_its_own_timing(
    tmp_path: Path,
) -> None:
    """The one real-time run: both commands as processes over UDP, --speed 2, 6 s of flight.

    Its tolerance is the derived one with the timing this run measured (``realtime_timing`` with
    the lateness from both logs; the logged sample's age ``1/telemetry + L``), so the machine's
    load can only widen it. Load cannot fail it either: a failsafe is allowed when the run was
    starved (docs/mavlink.md: the simulator's largest gap between messages plus twice the
    bridge's worst lateness and a control period reach the timeout), and the agreement is then
    checked up to it. The simulator runs a minute beyond the flight (it is stopped when the bridge
    is done): a process start delayed by the load must not end it first.
    """
    duration, speed = 6.0, 2.0
    designed = designed_file(tmp_path)
    run = realtime(tmp_path, designed, ["--duration", f"{duration:g}"], speed, duration + 60.0)
    assert run.bridge_code == 0, run.bridge_err
    assert run.summary["stepper"] == "c" and "on the C runtime" in run.bridge_out
    assert "metrics: IAE" in run.bridge_out and len(run.log) == round(duration / DT) + 1
    late = float(run.summary["max_lateness"])
    statuses = [r["status"] for r in run.log]
    n = statuses.index(next(s for s in statuses if s != "ok")) if set(statuses) != {"ok"} else None
    if n is not None:  # a failsafe: only a starved run may have one
        timeouts = {"no_depth": ("tel", DEPTH_TIMEOUT), "no_heartbeat": ("hb", HEARTBEAT_TIMEOUT)}
        for status in set(statuses) - {"ok"}:
            assert status in timeouts, status
            event, timeout = timeouts[status]
            gap = _largest_gap([float(r["time"]) for r in run.sim_rows(event)])
            # read `late` after arrival at worst, noticed at a tick `late` late and `dt` apart
            assert gap + 2.0 * late + DT >= timeout, (status, gap, late)
    sc = fuzzysmc.load_scenario(designed, overrides={
        "simulation.dt": DT, "disturbance.sigma": 0.0, "simulation.t_final": duration})  # fmt: skip
    ref = fuzzysmc.simulate(sc, backend="c")
    lateness = link_lateness(run)
    tau = realtime_timing(TELEMETRY, DT, DEFAULT_STEP, lateness)
    tol = tolerance(ref, sc, VEHICLE, TELEMETRY, tau, False, age=1.0 / TELEMETRY + lateness)
    z = np.array([float(r["depth"]) for r in run.log])[:n]
    m = min(z.size, ref.time.size)
    gap = np.abs(z[:m] - ref.traces["z"][:m]) - tol.envelope[:m]
    k = int(np.argmax(gap))
    assert float(gap[k]) <= 0.0, (ref.time[k], z[k], ref.traces["z"][k], tol.envelope[k], tau)
    iae = float(np.sum(np.abs(z[:m] - ref.traces["z_d"][:m])) * DT)
    ref_iae = float(np.sum(np.abs(ref.traces["z"][:m] - ref.traces["z_d"][:m])) * DT)
    assert abs(iae - ref_iae) <= float(np.sum(tol.envelope[:m]) * DT)
