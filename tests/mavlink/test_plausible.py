"""Physically impossible depth samples are bad data: rejected, counted, and a failsafe when they
persist (docs/mavlink.md, "Implausible samples"). The flights are lock-step (tests/mavlink/loopback.py)."""

from __future__ import annotations

import io
import math
from typing import Any

import pytest

pytest.importorskip("pymavlink")

from fuzzysmc.cli import main  # noqa: E402
from fuzzysmc.mavlink import (  # noqa: E402
    DEPTH_TIMEOUT,
    BridgeOptions,
    CStepper,
    LockStep,
    Plausibility,
    RateEstimator,
    StopFlag,
    Wait,
    bridge_loop,
    memory_link_pair,
    parse_fault,
)
from fuzzysmc.mavlink.clock import Loop  # noqa: E402
from fuzzysmc.mavlink.link import MAV_TYPE_SUBMARINE, send_heartbeat  # noqa: E402
from fuzzysmc.mavlink.plausible import SPEED_FACTOR, full_thrust_speed  # noqa: E402
from fuzzysmc.mavlink.sim import DEEP_OFFSET, VZ_SPIKE  # noqa: E402
from fuzzysmc.vehicles import Vehicle, load_vehicle  # noqa: E402
from fuzzysmc.vehicles.vehicle import terminal_speed  # noqa: E402

from .designed import designed_scenario  # noqa: E402
from .loopback import Run, ideal_bridge, ideal_sim, lockstep  # noqa: E402

VEHICLE = load_vehicle("bluerov2_heavy")
DT = 0.05


def test_full_thrust_speed_is_the_terminal_speed_at_the_thrust_limits() -> None:
    lo, hi = VEHICLE.thrust_limits
    v = full_thrust_speed(VEHICLE)
    # the closed form, independently: d_l v + d_q v^2 = F at full thrust down (with W - B)
    f = hi + VEHICLE.net_weight
    down = (-VEHICLE.d_l + math.sqrt(VEHICLE.d_l**2 + 4 * VEHICLE.d_q * f)) / (2 * VEHICLE.d_q)
    assert v == pytest.approx(down, rel=1e-12)
    assert v >= abs(float(terminal_speed(VEHICLE, lo)))  # down is the faster way here
    ideal = Vehicle(name="ideal", m=10.0, d_q=1.0)  # unlimited thrusters: no bound
    assert math.isinf(full_thrust_speed(ideal))


def test_the_check_rejects_what_the_vehicle_cannot_do_and_nothing_else() -> None:
    p = Plausibility(max_speed=2.0, margin=0.5)
    assert p.check(0.0, -0.4, 0.0, True) is None  # a wave at the surface
    assert p.check(0.1, -0.6, 0.0, True) == "above_surface"
    assert p.check(0.2, 0.4, 1.9, True) is None  # 0.8 m in 0.2 s: 2 m/s·0.2 s + 0.5 m = 0.9
    assert p.check(0.3, 0.4, 2.1, True) == "rate"
    assert p.check(0.3, 0.4, 2.1, False) is None  # a rate not flown is not judged
    assert p.check(0.4, 1.21, math.nan, True) == "depth_jump"  # 0.81 > 2·0.1 + 0.5 (from 0.4)
    assert p.check(1.0, 1.21, math.nan, True) is None  # the same depth later: 0.81 < 2·0.7 + 0.5
    assert p.check(1.1, math.nan, 0.0, True) is None  # non-finite: the bridge's stop decides
    assert p.last == (1.0, 1.21)  # ... and it is not remembered
    with pytest.raises(ValueError, match="--max-speed"):
        Plausibility(0.0)
    with pytest.raises(ValueError, match="--depth-margin"):
        Plausibility(1.0, margin=-1.0)
    default = Plausibility.for_vehicle(VEHICLE)
    assert default.max_speed == SPEED_FACTOR * full_thrust_speed(VEHICLE)


def _fly(*faults: str, **bridge: Any) -> Run:
    bo = ideal_bridge(duration=bridge.pop("duration", 12.0), **bridge)
    so = ideal_sim(faults=tuple(parse_fault(f) for f in faults))
    return lockstep(designed_scenario(), bo, so)


def test_a_depth_of_minus_a_million_metres_is_rejected_and_trips_the_failsafe() -> None:
    """The issue's case: the depth jumps to -1e6 m (above the surface) and stays there."""
    run = _fly("jump@4")
    assert run.bridge_code == 0, run.bridge_err  # neutral until a plausible depth returns
    c = run.summary["counters"]
    assert c["implausible_above_surface"] >= 70  # every sample from 4 s on
    assert min(float(r["depth"]) for r in run.log) > -1.0  # never flown
    t_fault = float(run.sim_rows("cmd")[0]["time"]) + 4.0
    statuses = [r["status"] for r in run.log if float(r["time"]) > 4.0 + DEPTH_TIMEOUT + DT]
    assert statuses and set(statuses) == {"implausible_depth"}
    assert {
        int(r["z_command"]) for r in run.sim_rows("cmd") if float(r["time"]) > t_fault + 0.7
    } == {500}
    events = [text for _, text in run.summary["events"]]
    assert any(e.startswith("implausible sample rejected (above surface)") for e in events)
    assert "failsafe: implausible depth -> neutral" in events


def test_a_short_burst_of_impossible_depths_is_rejected_without_a_failsafe() -> None:
    """Three samples at -1e6 m (0.3 s): rejected, counted, and the flight goes on unchanged."""
    run = _fly("jump@4+0.3")
    c = run.summary["counters"]
    assert c["implausible_above_surface"] == 3
    assert {r["status"] for r in run.log} == {"ok"}  # 0.4 s without a sample < 0.5 s
    events = [text for _, text in run.summary["events"]]
    assert "plausible depth again after 3 rejected" in events


def test_a_jump_deeper_than_the_vehicle_can_move_is_rejected() -> None:
    """50 m deeper from one sample to the next (below the surface: only the speed bound sees
    it), with ``--max-depth 20``: rejected as bad data, not a max-depth stop."""
    run = _fly("deep@4+1", max_depth=20.0)
    assert run.bridge_code == 0, run.bridge_err
    assert run.summary["counters"]["implausible_depth_jump"] == 10
    assert max(float(r["depth"]) for r in run.log) < DEEP_OFFSET / 10
    assert "implausible_depth" in {r["status"] for r in run.log}


def test_vz_alternating_at_327_m_s_is_rejected_instead_of_full_thrust_both_ways() -> None:
    run = _fly("vz@4")
    c = run.summary["counters"]
    assert c["implausible_rate"] >= 70
    t_fault = float(run.sim_rows("cmd")[0]["time"]) + 4.0
    late = [r for r in run.sim_rows("cmd") if float(r["time"]) > t_fault + 0.7]
    assert late and {int(r["z_command"]) for r in late} == {500}  # neutral, not 0 / 1000
    assert all(r["depth_rate"] in ("nan", "") or abs(float(r["depth_rate"])) < VZ_SPIKE / 100
               for r in run.log)  # fmt: skip
    # the same fault with the estimator flying the rate: vz is not used, so not judged
    est = _fly("vz@4", rate_source="estimator")
    assert est.summary["counters"]["implausible_rate"] == 0
    assert {r["status"] for r in est.log} == {"ok"}


def test_an_implausible_start_never_starts_control() -> None:
    """A vehicle whose ``relative_alt`` reads 583.8 m above the surface from the start (an
    altitude above sea level, as ArduSub SITL's): the preflight refuses it (exit 2), saying why."""
    clock = LockStep(limit=20.0)
    vehicle, bridge = memory_link_pair()
    sc = designed_scenario()

    def altitude_vehicle() -> Loop[None]:
        k = 0
        while clock.now() < 5.0:
            if k % 10 == 0:
                send_heartbeat(vehicle, MAV_TYPE_SUBMARINE, 3, 1, 19)
            vehicle.mav.global_position_int_send(k * 100, 0, 0, 583800, 583800, 0, 0, 0, 65535)
            k += 1
            yield Wait(None, k * 0.1)

    loop = bridge_loop(
        BridgeOptions(connect="memory", wait=3.0, duration=10.0), CStepper.from_scenario(sc, DT),
        RateEstimator(sc, DT), VEHICLE, sc.reference, io.StringIO(), clock, StopFlag(), bridge,
    )  # fmt: skip
    _, out = clock.run([altitude_vehicle(), loop])
    assert out.code == 2
    assert "relative_alt reads a depth of -583.800 m at the start" in out.reason
    assert out.counters["depth_samples"] == 0
    assert not out.log.rows  # control never started


@pytest.mark.parametrize(
    ("flag", "value", "message"),
    [
        ("--max-speed", "0", "--max-speed: must be > 0"),
        ("--max-speed", "nan", "--max-speed: must be > 0"),
        ("--depth-margin", "-1", "--depth-margin: must be finite and >= 0 m"),
        ("--depth-margin", "inf", "--depth-margin: must be finite and >= 0 m"),
    ],
)
def test_bad_plausibility_flags_exit_2_before_connecting(
    flag: str, value: str, message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(["mavlink", "paper_case1_smc", "--connect", "udpout:127.0.0.1:9", flag, value])
    assert code == 2
    assert message in capsys.readouterr().err
