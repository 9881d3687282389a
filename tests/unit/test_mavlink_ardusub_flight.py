"""The MANUAL flights' pilot-gain map, the outer-loop target frame and the step judge."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzysmc.identify.closed_loop import ClosedLoopExcitation
from fuzzysmc.mavlink.judge import judge_step
from fuzzysmc.mavlink.manual import ClosedLoopThrust, ScheduleThrust, z_for_gain
from fuzzysmc.mavlink.mapping import thrust_to_z, z_to_thrust
from fuzzysmc.mavlink.outer import (
    FRAME_GLOBAL_RELATIVE_ALT_INT,
    TYPE_MASK_Z_ONLY,
    send_depth_target,
)
from fuzzysmc.mavlink.session import ArduSubSession
from fuzzysmc.vehicles import load_vehicle

ROV = load_vehicle("bluerov2_heavy")


@pytest.mark.parametrize("thrust", [-200.0, -40.0, 0.0, 15.0, 60.0, 300.0])
def test_gain_one_is_the_plain_map(thrust: float) -> None:
    z, u = z_for_gain(ROV, thrust, 1.0)
    assert (z, u) == (thrust_to_z(ROV, thrust).z, thrust_to_z(ROV, thrust).thrust)


@pytest.mark.parametrize("gain", [0.25, 0.5, 0.8])
def test_a_reduced_gain_is_undone_within_the_reduced_authority(gain: float) -> None:
    for thrust in np.linspace(-150.0, 200.0, 36):
        z, u = z_for_gain(ROV, float(thrust), gain)
        assert 0 <= z <= 1000
        # what ArduSub applies: z - 500 scaled by the gain, through the thruster
        assert u == pytest.approx(z_to_thrust(ROV, 500 + gain * (z - 500)))
        z1 = thrust_to_z(ROV, float(thrust)).z
        if abs(z1 - 500) <= 500 * gain - 1:  # within the authority: the same thrust
            assert abs(u - thrust_to_z(ROV, float(thrust)).thrust) <= 1.5 * 200.0 / 500 / gain
        else:  # beyond it: full stick, the reduced maximum
            assert z in (0, 1000)


@pytest.mark.parametrize("gain", [0.0, -0.5, 1.5, math.nan])
def test_a_gain_outside_zero_one_is_refused(gain: float) -> None:
    with pytest.raises(ValueError, match="pilot gain"):
        z_for_gain(ROV, 10.0, gain)


def test_schedule_holds_each_sample_and_stops_after_the_end() -> None:
    s = ScheduleThrust([0.0, 1.0, 2.0], [5.0, -3.0, 7.0])
    assert [s.thrust(t, 0.0, True) for t in (0.0, 0.99, 1.0, 2.5, 2.0)] == [
        5.0,
        5.0,
        -3.0,
        0.0,
        7.0,
    ]
    assert math.isnan(s.target(0.0))


def test_closed_loop_policy_estimates_the_rate_from_the_depth() -> None:
    plan = ClosedLoopExcitation(ROV, ramp=0.0, duration=100.0)
    pol = ClosedLoopThrust(plan, tau=0.0)
    for k in range(10):  # depth rising at 0.2 m/s, sampled at 10 Hz
        pol.thrust(0.1 * k, 1.0 + 0.02 * k, True)
    assert pol._w == pytest.approx(0.2)
    kp, kd = plan.gains
    t = 1.0
    u = pol.thrust(t, 1.2, False)  # no new sample: the rate is kept
    assert u == pytest.approx(
        min(max(-ROV.net_weight + kp * (plan.depth - 1.2) - kd * 0.2
                + plan.prbs_thrust * plan.prbs(t), ROV.thrust_limits[0]), ROV.thrust_limits[1])
    )  # fmt: skip


class _Mav:
    def __init__(self) -> None:
        self.sent: list[tuple[object, ...]] = []

    def set_position_target_global_int_send(self, *args: object) -> None:
        self.sent.append(args)


class _Conn:
    def __init__(self) -> None:
        self.mav = _Mav()


def test_the_depth_target_is_below_the_surface_in_the_relative_frame() -> None:
    """With SITL's default home the surface reads relative_alt +583.8 m: 5 m deep is 578.8."""
    s = ArduSubSession("tcp:unused", ROV)
    s.conn, s.system, s.component, s.boot_time = _Conn(), 1, 1, 12.345
    send_depth_target(s, 583.8, 5.0)
    (args,) = s.conn.mav.sent
    assert args[0] == 12345 and args[3] == FRAME_GLOBAL_RELATIVE_ALT_INT
    assert args[5:8] == (0, 0, pytest.approx(578.8))
    assert TYPE_MASK_Z_ONLY & 4 == 0 and TYPE_MASK_Z_ONLY | 4 == 0b110111111111


def test_judge_closed_forms() -> None:
    """A first-order response 5 (1 - exp(-t/τ)): IAE 5 τ, settling τ ln 50, no overshoot."""
    t = np.linspace(0.0, 90.0, 90001)
    tau = 3.0
    z = 5.0 * (1.0 - np.exp(-t / tau))
    pwm = 1500.0 + 10.0 * np.sin(t)
    r = judge_step(t, z, pwm, 5.0, t_first_thrust=1.0)
    assert r["iae_target"] == pytest.approx(5.0 * tau, rel=1e-4)
    assert r["iae_first_thrust"] == pytest.approx(5.0 * tau * math.exp(-1.0 / tau), rel=1e-4)
    assert r["settling"] == pytest.approx(tau * math.log(50.0), abs=2e-3)
    assert r["overshoot_pct"] == 0.0
    assert r["final_error"] == pytest.approx(0.0, abs=1e-6)
    assert r["pwm_std"] == pytest.approx(10.0 / math.sqrt(2.0), rel=0.02)


def test_judge_overshoot_and_never_settling() -> None:
    t = np.linspace(0.0, 60.0, 6001)
    z = 5.0 + 0.5 * np.sin(t)  # 10 % above, never within 2 %
    r = judge_step(t, z, np.full(t.size, 1500.0), 5.0)
    assert r["overshoot_pct"] == pytest.approx(10.0, rel=1e-3)
    assert math.isnan(r["settling"])
    # entering the band only in the log's last seconds is not settling
    late = np.where(t < 57.0, 4.0, 5.0)
    assert math.isnan(judge_step(t, late, np.full(t.size, 1500.0), 5.0)["settling"])
    assert judge_step(t, late, np.full(t.size, 1500.0), 5.0, min_stay=2.0)["settling"] == 57.0
    with pytest.raises(ValueError, match="equal lengths"):
        judge_step(t, z[:-1], t, 5.0)


def test_cli_refusals_exit_2_naming_the_flag(capsys: pytest.CaptureFixture[str]) -> None:
    from fuzzysmc.cli import main

    assert main(["mavlink-outer", "paper_case1_smc", "--connect", "tcp:127.0.0.1:1",
                 "--rate", "0"]) == 2  # fmt: skip
    assert "--rate: must be finite and > 0 Hz" in capsys.readouterr().err
    assert main(["mavlink-excite", "bluerov2_heavy", "--connect", "tcp:127.0.0.1:1",
                 "--closed-loop", "--tlog", "x.tlog", "--amplitude", "3"]) == 2  # fmt: skip
    assert "amplitude: must be in (0, 1]" in capsys.readouterr().err


def test_cli_without_a_vehicle_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    from fuzzysmc.cli import main

    pytest.importorskip("pymavlink")
    code = main(["mavlink-outer", "paper_case1_smc", "--connect", "tcp:127.0.0.1:1",
                 "--wait", "0.5"])  # fmt: skip
    assert code == 2
    assert "cannot connect to tcp:127.0.0.1:1" in capsys.readouterr().err
