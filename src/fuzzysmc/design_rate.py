"""The loop a design flies in: control rate, sensor rate, delay and velocity estimator.

``fuzzysmc design --rate HZ --sensor-rate HZ --delay S --estimator KIND`` sizes the boundary layer
from these (``fuzzysmc.design``; docs/vehicles.md, "Designing for the rate it flies"):

* **effective delay** ``τ = T_c/2 + T_s/2 + delay``: a zero-order hold delays a sampled signal by
  half its period on average, once for the command (``T_c = 1/rate``) and once for the reading
  (``T_s = 1/sensor_rate``), and the transport ``delay`` adds itself;
* **estimator noise** ``σ_w``: the steady-state standard deviation of the heave-rate estimate that
  the sensor's noise (and quantisation, ``q²/12``) leaves, per estimator: ``none`` 0 (the true
  state), ``difference`` ``√2 σ_y / T_s``, ``kalman`` the rate entry of the covariance that the
  measurement noise drives through the constant-acceleration filter's steady-state gain at the
  sensor period (its Riccati and then Lyapunov fixed points: what the law sees while it holds a
  constant depth; the filter's own ``P`` adds its process noise, which a still vehicle does not
  have), ``model`` the same for the model-driven filter at a constant depth (the commanded
  thrust is known to it: only its acceleration and bias noise remain, ``bias_psd Q_CA +
  accel_psd Q_w``) (:func:`estimator_noise`), and likewise the depth estimate's ``σ_z``
  (:func:`depth_noise`); ``imu`` the pressure + IMU filter ``fuzzysmc mavlink --estimator imu``
  flies (:mod:`fuzzysmc.mavlink.imu`): the same three-state filter, its acceleration the IMU's
  measured one, so its noise densities are the IMU's (``IMU_ACCEL_PSD``, ``IMU_BIAS_PSD``) and
  the rate is read at the IMU's rate (``τ``'s reading term ``T_imu/2``, ``IMU_RATE``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fuzzysmc.estimators import ca_process_noise
from fuzzysmc.plants.sensors import MAX_DELAY_STEPS

__all__ = ["DESIGN_ESTIMATORS", "IMU_ACCEL_PSD", "IMU_BIAS_PSD", "IMU_RATE", "Loop", "LoopError",
           "depth_noise", "estimator_noise"]  # fmt: skip

#: The estimators the design can size a layer for.
DESIGN_ESTIMATORS = ("none", "difference", "kalman", "model", "imu")
IMU_RATE = 50.0
"""Hz: the IMU stream ``fuzzysmc mavlink --estimator imu`` requests by default."""
IMU_ACCEL_PSD = 0.02**2 / IMU_RATE
"""m²/s³: 0.02 m/s² of noise per IMU sample at :data:`IMU_RATE` (``--imu-accel-noise``)."""
IMU_BIAS_PSD = 0.0002**2
"""m²/s⁵: the accelerometer bias's random walk, 2e-4 m/s² per √s (``--imu-bias-walk``)."""


class LoopError(ValueError):
    """A loop that cannot be designed for (the message names the flag)."""


@dataclass(frozen=True, slots=True)
class Loop:
    """Control rate (Hz), sensor rate (Hz), delay (s), estimator, and the sensor's noise (m)."""

    rate: float = 100.0  # Hz
    sensor_rate: float = math.nan  # Hz; nan: the control rate
    delay: float = 0.0  # s
    estimator: str = "kalman"
    noise_std: float = 0.01  # m, the shipped MS5837-class sensor
    quantisation: float = 0.002  # m
    jerk_psd: float = 0.2  # m^2/s^5, the kalman estimator's default
    accel_psd: float = 1.0e-3  # m^2/s^3, the model estimator's defaults
    bias_psd: float = 1.0e-3  # m^2/s^5

    def __post_init__(self) -> None:
        if not (math.isfinite(self.rate) and self.rate > 0.0):
            raise LoopError(f"--rate: must be finite and > 0 Hz, got {self.rate!r}")
        sr = self.sensor_rate
        if not (math.isnan(sr) or (math.isfinite(sr) and 0.0 < sr <= self.rate)):
            raise LoopError(
                f"--sensor-rate: must be > 0 Hz and at most --rate {self.rate:g} Hz, got {sr!r}"
            )
        ratio = self.rate / self.sensor_hz
        if abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise LoopError(
                f"--sensor-rate: {self.sensor_hz:g} Hz must divide --rate {self.rate:g} Hz "
                "(a whole number of control periods per sample)"
            )
        if not (math.isfinite(self.delay) and self.delay >= 0.0):
            raise LoopError(f"--delay: must be finite and >= 0 s, got {self.delay!r}")
        if math.floor(self.delay * self.rate + 0.5) > MAX_DELAY_STEPS:
            raise LoopError(
                f"--delay: {self.delay!r} s is more than the {MAX_DELAY_STEPS} control periods "
                f"at --rate {self.rate:g} Hz the simulator's delay line holds"
            )
        if self.estimator not in DESIGN_ESTIMATORS:
            raise LoopError(
                f"--estimator: expected one of {', '.join(DESIGN_ESTIMATORS)}, "
                f"got {self.estimator!r}"
            )

    @property
    def sensor_hz(self) -> float:
        """The sensor rate (Hz): ``sensor_rate``, or the control rate when NaN."""
        return self.rate if math.isnan(self.sensor_rate) else self.sensor_rate

    @property
    def period(self) -> float:
        """Control period ``T_c`` (s)."""
        return 1.0 / self.rate

    @property
    def sensor_period(self) -> float:
        """Sensor period ``T_s`` (s)."""
        return 1.0 / self.sensor_hz

    @property
    def effective_delay(self) -> float:
        """``τ = T_c/2 + T_s/2 + delay`` (s); with the true state (``none``) only ``T_c/2 + delay``."""
        read = 0.0 if self.estimator == "none" else 0.5 * self.sensor_period
        read = 0.5 / IMU_RATE if self.estimator == "imu" else read
        return 0.5 * self.period + read + self.delay


def estimator_noise(loop: Loop) -> float:
    """Steady-state standard deviation of the heave-rate estimate (m/s) (module docstring).

    Examples
    --------
    >>> round(estimator_noise(Loop(rate=20.0, sensor_rate=10.0, estimator="difference")), 4)
    0.1417
    >>> estimator_noise(Loop(estimator="none"))
    0.0
    """
    return _noise(loop)[1]


def depth_noise(loop: Loop) -> float:
    """Steady-state standard deviation of the depth estimate (m): 0 (``none``), the reading's
    ``σ_y`` (``difference``), ``√P_00`` (``kalman``).

    Examples
    --------
    >>> round(depth_noise(Loop(rate=20.0, sensor_rate=10.0, estimator="difference")), 5)
    0.01002
    """
    return _noise(loop)[0]


def _noise(loop: Loop) -> tuple[float, float]:
    """``(σ_z, σ_w)`` of the estimate (m, m/s)."""
    if loop.estimator == "none":
        return 0.0, 0.0
    r = loop.noise_std**2 + loop.quantisation**2 / 12.0  # m^2
    ts = loop.sensor_period
    if loop.estimator == "difference":
        return math.sqrt(r), math.sqrt(2.0 * r) / ts
    model = loop.estimator in ("model", "imu")
    imu = loop.estimator == "imu"
    accel_psd, bias_psd = (IMU_ACCEL_PSD, IMU_BIAS_PSD) if imu else (loop.accel_psd, loop.bias_psd)
    q00, q01, q02, q11, q12, q22 = ca_process_noise(ts, bias_psd if model else loop.jerk_psd)
    f = np.array([[1.0, ts, 0.5 * ts * ts], [0.0, 1.0, ts], [0.0, 0.0, 1.0]])
    q = np.array([[q00, q01, q02], [q01, q11, q12], [q02, q12, q22]])
    if model:  # (z, w, b): the bias b is the random walk, the acceleration noise drives w
        q += accel_psd * np.array([[ts**3 / 3, ts**2 / 2, 0.0], [ts**2 / 2, ts, 0.0],
                                        [0.0, 0.0, 0.0]])  # fmt: skip
    p = np.diag([r, 1.0, 1.0])
    post = p
    for _ in range(5000):  # the Riccati recursion to its fixed point
        prior = f @ post @ f.T + q
        gain = prior[:, 0] / (prior[0, 0] + r)
        new = prior - np.outer(gain, prior[0, :])
        if np.allclose(new, post, rtol=1e-12, atol=0.0):
            post = new
            break
        post = new
    # the part the measurement noise drives (what the law sees while holding a constant depth):
    # the steady-state filter x <- (I - k h) F x + k y, its covariance from the noise k R k^T
    prior = f @ post @ f.T + q
    gain = prior[:, 0] / (prior[0, 0] + r)
    a = (np.eye(3) - np.outer(gain, [1.0, 0.0, 0.0])) @ f
    drive = r * np.outer(gain, gain)
    cov = drive.copy()
    for _ in range(20000):  # the Lyapunov recursion to its fixed point
        new = a @ cov @ a.T + drive
        if np.allclose(new, cov, rtol=1e-12, atol=0.0):
            break
        cov = new
    return float(math.sqrt(cov[0, 0])), float(math.sqrt(cov[1, 1]))
