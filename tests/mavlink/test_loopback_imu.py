"""The IMU filter flown in lock-step against the simulator's IMU (docs/mavlink.md, "The IMU filter"),
and the bridge's event log on one clock."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("pymavlink")

from fuzzysmc.mavlink.imu import ImuEstimator  # noqa: E402

from .designed import designed_scenario  # noqa: E402
from .loopback import ideal_bridge, ideal_sim, lockstep  # noqa: E402

SCENARIO = designed_scenario()
NOISE = 0.08  # m, the pressure depth's noise (ArduSub SITL's order)


def _fly(message: str) -> tuple[ImuEstimator, object]:
    est = ImuEstimator(depth_noise=NOISE, message=message)
    run = lockstep(
        SCENARIO,
        ideal_bridge(duration=30.0, depth_source="scaled_pressure2", rate_source="estimator"),
        ideal_sim(noise=NOISE, imu_noise=0.02, imu_bias=0.1, seed=5),
        estimator=est,
    )
    return est, run


@pytest.mark.parametrize("message", ["SCALED_IMU2", "HIGHRES_IMU"])
def test_the_imu_filter_flies_far_below_the_pressure_noise(message: str) -> None:
    est, run = _fly(message)
    assert run.bridge_code == 0, run.bridge_err
    b = run.bridge
    assert b is not None and b.rates[message] >= 45.0 and b.rates["ATTITUDE"] >= 45.0
    assert est.refused == 0
    # the bridge's depth estimate against the simulator's true depth at each command
    cmds = run.sim_rows("cmd")
    t_sim = np.array([float(r["time"]) for r in cmds])
    z_true = np.array([float(r["depth"]) for r in cmds])
    ok = [r for r in run.log if r["status"] == "ok"]
    z_hat = np.array([float(r["depth"]) for r in ok])
    n = min(len(z_hat), len(z_true))
    late = slice(n // 3, n)  # after the filter's start
    err = z_hat[late] - z_true[late]
    # the estimate at tick k is used for the command the simulator receives at the same instant
    # (the floor: the 0.02 m/s² of acceleration noise integrated between samples, ~2 cm here)
    assert float(np.sqrt(np.mean(err**2))) < NOISE / 3
    assert est.bias == pytest.approx(0.1, abs=0.03)
    assert t_sim[0] >= 0.0


def test_the_event_log_runs_on_one_clock_from_the_bridges_start() -> None:
    run = lockstep(SCENARIO, ideal_bridge(duration=3.0), ideal_sim())
    assert run.bridge_code == 0, run.bridge_err
    b = run.bridge
    assert b is not None
    times = [t for t, _ in b.events]
    assert times[0] == 0.0 and times == sorted(times)  # never restarts
    start = next(t for t, text in b.events if text.startswith("control starts"))
    # control starts after the preflight's measurement window (1 s) on the same clock
    assert start > 1.0
    assert math.isfinite(b.clock_start)
    stop = next(t for t, text in b.events if text.startswith("stop:"))
    assert stop >= start + 3.0 - 1e-9  # the 3 s of control come after control's start


@pytest.mark.parametrize(("key", "value"), [("imu_noise", -0.1), ("imu_noise", math.nan),
                                            ("imu_bias", math.inf)])  # fmt: skip
def test_the_simulators_imu_options_are_checked(key: str, value: float) -> None:
    import io

    from fuzzysmc.mavlink.clock import LockStep
    from fuzzysmc.mavlink.link import StopFlag
    from fuzzysmc.mavlink.sim import sim_loop

    from .loopback import VEHICLE

    with pytest.raises(ValueError, match=key.replace("_", "-")):
        sim_loop(VEHICLE, ideal_sim(**{key: value}), io.StringIO(), LockStep(limit=1.0), StopFlag())
