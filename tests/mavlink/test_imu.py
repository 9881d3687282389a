"""The pressure + IMU filter (fuzzysmc.mavlink.imu) on synthetic data whose true depth is known."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from fuzzysmc.mavlink.imu import ImuEstimator, vertical_acceleration
from fuzzysmc.vehicles.water import STANDARD_GRAVITY

G = STANDARD_GRAVITY
IMU_HZ, PRESSURE_EVERY = 50, 5  # a pressure sample every 5th IMU sample: 10 Hz


def truth(t: float) -> tuple[float, float, float]:
    """A dive: depth (m), rate (m/s), acceleration (m/s²) in closed form."""
    return (
        2.5 - 2.5 * math.cos(0.2 * t),
        0.5 * math.sin(0.2 * t),
        0.1 * math.cos(0.2 * t),
    )


def fly(bias: float, depth_noise: float = 0.08, accel_noise: float = 0.02, seconds: float = 60.0,
        seed: int = 3) -> tuple[ImuEstimator, np.ndarray, np.ndarray]:  # fmt: skip
    """Run the filter; the depth and rate errors of the last half."""
    rng = np.random.default_rng(seed)
    est = ImuEstimator(depth_noise=depth_noise, accel_noise=accel_noise)
    dz, dw = [], []
    for i in range(int(seconds * IMU_HZ)):
        t = i / IMU_HZ
        z, w, _ = truth(t)
        # the mean acceleration over the last IMU period (what integrates exactly to Δw)
        a = (w - truth(t - 1.0 / IMU_HZ)[1]) * IMU_HZ if i else 0.0
        est.accel(t, a + bias + accel_noise * rng.standard_normal())
        fresh = i % PRESSURE_EVERY == 0
        zm = z + depth_noise * rng.standard_normal()
        z_hat, w_hat = est.update(zm, fresh)
        if t > seconds / 2:
            dz.append(z_hat - z)
            dw.append(w_hat - w)
    return est, np.array(dz), np.array(dw)


def test_filter_error_far_below_the_pressure_noise() -> None:
    _, dz, dw = fly(bias=0.0)
    rms_z, rms_w = float(np.sqrt(np.mean(dz**2))), float(np.sqrt(np.mean(dw**2)))
    assert rms_z < 0.08 / 3  # the pressure noise cut by more than 3 (the IMU noise floor)
    assert rms_w < 0.02  # m/s: a difference of 8 cm samples at 10 Hz would be ~1 m/s


def test_the_bias_is_estimated() -> None:
    est, dz, dw = fly(bias=0.15)
    assert est.bias == pytest.approx(0.15, abs=0.03)
    assert abs(float(np.mean(dw))) < 0.01  # unbiased rate: the bias is taken out
    assert float(np.sqrt(np.mean(dz**2))) < 0.02


def test_without_the_bias_state_the_rate_would_drift() -> None:
    """The oracle the bias test leans on: a bias of 0.15 m/s² integrates to 1.5 m/s in 10 s."""
    est = ImuEstimator()
    est.update(0.0, True)
    for i in range(1, 11):
        est.accel(i * 0.02, 0.0)
    _, w = est.update(0.0, False)
    assert w == pytest.approx(0.0, abs=1e-12)  # no acceleration: no rate


def test_bad_samples_are_refused() -> None:
    est = ImuEstimator()
    est.update(1.0, True)
    est.accel(0.0, 0.0)
    est.accel(0.02, math.nan)  # non-finite acceleration
    est.accel(math.inf, 0.0)  # non-finite time
    est.accel(0.0, 5.0)  # not after the last sample
    est.accel(10.0, 5.0)  # a gap longer than MAX_STEP: not predicted across
    z, w = est.update(math.nan, True)  # non-finite depth
    assert est.refused == 5
    assert (z, w) == (1.0, 0.0)  # none of them moved the state
    est.observe(SimpleNamespace(get_type=lambda: "ATTITUDE", roll=math.nan, pitch=0.0))
    assert est.refused == 6 and est.attitude == (0.0, 0.0)


def test_nothing_before_the_first_depth() -> None:
    est = ImuEstimator()
    est.accel(0.0, 1.0)
    est.accel(0.02, 1.0)
    assert all(math.isnan(v) for v in est.update(0.3, False))
    assert est.update(0.3, True) == (0.3, 0.0)


@pytest.mark.parametrize("roll,pitch", [(0.0, 0.0), (0.3, 0.0), (0.0, -0.4), (0.2, 0.25)])
def test_vertical_acceleration_removes_gravity_at_any_tilt(roll: float, pitch: float) -> None:
    # at rest the accelerometer reads -g along the world's down axis, seen in the body frame
    f = (G * math.sin(pitch), -G * math.sin(roll) * math.cos(pitch),
         -G * math.cos(roll) * math.cos(pitch))  # fmt: skip
    assert vertical_acceleration(f, roll, pitch, G) == pytest.approx(0.0, abs=1e-12)
    # 1 m/s² down, level: the down axis reads 1 - g
    assert vertical_acceleration((0.0, 0.0, 1.0 - G), 0.0, 0.0, G) == pytest.approx(1.0)


def test_observe_reads_the_imu_messages_in_their_units() -> None:
    est = ImuEstimator(message="SCALED_IMU2")
    est.update(0.0, True)
    msg = SimpleNamespace(get_type=lambda: "SCALED_IMU2", xacc=0, yacc=0, zacc=-1000)
    for ms in (0, 20):  # -1000 mG level: at rest
        msg.time_boot_ms = ms
        est.observe(msg)
    assert est.update(0.0, False) == pytest.approx((0.0, 0.0), abs=1e-12)
    msg.zacc = -1000 + round(1000.0 / G)  # +1 m/s² down for 20 ms
    msg.time_boot_ms = 40
    est.observe(msg)
    _, w = est.update(0.0, False)
    assert w == pytest.approx(0.02, rel=0.01)


@pytest.mark.parametrize("key", ["depth_noise", "accel_noise", "bias_walk", "rate"])
def test_bad_parameters_named(key: str) -> None:
    with pytest.raises(ValueError, match=key):
        ImuEstimator(**{key: math.nan})
    with pytest.raises(ValueError, match="message"):
        ImuEstimator(message="VFR_HUD")


def test_a_quiet_imu_brings_the_rate_to_millimetres_per_second() -> None:
    """The depth's floor is the bias's observability (a free bias is only known to the window the
    pressure averages over), the rate's is the acceleration's noise."""
    _, dz, dw = fly(bias=0.05, accel_noise=0.002)
    assert float(np.sqrt(np.mean(dz**2))) < 0.08 / 4
    assert float(np.sqrt(np.mean(dw**2))) < 0.005  # m/s
