"""Depth and heave rate from the pressure depth fused with the IMU's vertical acceleration.

A vehicle's pressure depth is slow and noisy (ArduSub SITL: 10 Hz, about 8 cm); its accelerometer
is fast and smooth but biased. :class:`ImuEstimator` is a three-state Kalman filter, state
``(depth m, heave rate m/s, accelerometer bias m/s²)``, positive down:

* **prediction**, at each IMU sample (``SCALED_IMU2``, ``SCALED_IMU``, ``RAW_IMU``: mG;
  ``HIGHRES_IMU``: m/s²), driven by the measured vertical acceleration: the body-frame specific
  force rotated to the vertical with the latest ``ATTITUDE`` roll and pitch, plus gravity
  (:func:`vertical_acceleration`); the step is the autopilot's time between the samples;
* **correction**, by each fresh pressure depth sample (:meth:`ImuEstimator.update`, called once
  per control period as the other estimators are).

The bias state takes up the accelerometer's offset and any error of the gravity used. Samples that
are not finite, or whose step is not in ``(0, MAX_STEP]`` s, are refused (counted in
:attr:`ImuEstimator.refused`; a gap restarts the step without predicting across it).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from fuzzysmc.vehicles.water import STANDARD_GRAVITY

__all__ = ["IMU_MESSAGES", "MAX_STEP", "ImuEstimator", "vertical_acceleration"]

IMU_MESSAGES = ("SCALED_IMU2", "SCALED_IMU", "RAW_IMU", "HIGHRES_IMU")
"""The IMU messages the filter reads (the first three in mG, ``HIGHRES_IMU`` in m/s²)."""
MAX_STEP = 0.25
"""s: the longest time between two IMU samples predicted across (a longer gap is skipped)."""
_MG = STANDARD_GRAVITY / 1000.0  # m/s² per mG


def vertical_acceleration(
    f: tuple[float, float, float], roll: float, pitch: float, gravity: float
) -> float:
    """The vertical acceleration (m/s², positive down) of a body-frame specific force.

    ``f`` is the accelerometer's reading (m/s², body axes forward-right-down; ``-g`` on the down
    axis at rest and level), ``roll`` and ``pitch`` the attitude (rad). The down row of the
    body-to-NED rotation gives the vertical specific force; gravity (m/s²) is added back.
    """
    fx, fy, fz = f
    cp = math.cos(pitch)
    down = -math.sin(pitch) * fx + math.sin(roll) * cp * fy + math.cos(roll) * cp * fz
    return down + gravity


class ImuEstimator:
    """The pressure + IMU Kalman filter (the module docstring).

    Parameters
    ----------
    depth_noise
        Standard deviation of the pressure depth (m): the correction's ``R``.
    accel_noise
        Standard deviation of one vertical acceleration sample (m/s²): the prediction's noise.
    bias_walk
        Random walk of the accelerometer bias (m/s² per √s).
    gravity
        Gravity (m/s²) removed from the specific force.
    message
        The IMU message read (one of :data:`IMU_MESSAGES`).
    rate
        The rate (Hz) the bridge requests it and ``ATTITUDE`` at; the preflight measures it and
        refuses the flight below 90 % of it.
    """

    kind = "imu"

    def __init__(
        self,
        depth_noise: float = 0.12,
        accel_noise: float = 0.02,
        bias_walk: float = 0.0002,
        gravity: float = STANDARD_GRAVITY,
        message: str = "SCALED_IMU2",
        rate: float = 50.0,
    ) -> None:
        for name, v in (("depth_noise", depth_noise), ("accel_noise", accel_noise),
                        ("bias_walk", bias_walk), ("gravity", gravity), ("rate", rate)):  # fmt: skip
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"imu estimator: {name} must be finite and > 0, got {v!r}")
        if message not in IMU_MESSAGES:
            raise ValueError(
                f"imu estimator: message must be one of {IMU_MESSAGES}, got {message!r}"
            )
        self.r = depth_noise**2
        self.qa = accel_noise**2
        self.qb = bias_walk**2
        self.g = gravity
        self.message = message
        self.rate = float(rate)
        self.streams = (message, "ATTITUDE")
        """The messages the bridge must request (and measure) for this filter."""
        self.refused = 0
        self.reset()

    def reset(self) -> None:
        """Forget the state (the next depth sample initialises it); the attitude is kept."""
        self.x = np.zeros(3)
        self.p = np.diag([1.0, 1.0, 1.0])
        self.ready = False
        self.t_imu: float | None = None
        self.attitude: tuple[float, float] = getattr(self, "attitude", (0.0, 0.0))

    # -- the IMU -------------------------------------------------------------------------------
    def observe(self, msg: Any) -> None:
        """Read an ``ATTITUDE`` or the filter's IMU message (others are ignored)."""
        kind = msg.get_type()
        if kind == "ATTITUDE":
            roll, pitch = float(msg.roll), float(msg.pitch)
            if math.isfinite(roll) and math.isfinite(pitch):
                self.attitude = (roll, pitch)
            else:
                self.refused += 1
            return
        if kind != self.message:
            return
        if kind == "HIGHRES_IMU":
            t, scale = float(msg.time_usec) * 1e-6, 1.0
        elif kind == "RAW_IMU":
            t, scale = float(msg.time_usec) * 1e-6, _MG
        else:
            t, scale = float(msg.time_boot_ms) * 1e-3, _MG
        f = (float(msg.xacc) * scale, float(msg.yacc) * scale, float(msg.zacc) * scale)
        roll, pitch = self.attitude
        self.accel(t, vertical_acceleration(f, roll, pitch, self.g))

    def accel(self, t: float, a: float) -> None:
        """Predict to the autopilot time ``t`` (s) with the vertical acceleration ``a`` (m/s²)."""
        if not (math.isfinite(t) and math.isfinite(a)):
            self.refused += 1
            return
        last, self.t_imu = self.t_imu, t
        if last is None:
            return
        h = t - last
        if not (0.0 < h <= MAX_STEP):
            if h <= 0.0:
                self.t_imu = last  # a repeated or reordered sample: keep the clock
            self.refused += 1
            return
        if self.ready:
            self._predict(h, a)

    def _predict(self, h: float, a: float) -> None:
        f = np.array([[1.0, h, -0.5 * h * h], [0.0, 1.0, -h], [0.0, 0.0, 1.0]])
        gvec = np.array([0.5 * h * h, h, 0.0])
        acc = a - self.x[2]
        z, w, b = self.x
        self.x = np.array([z + w * h + 0.5 * acc * h * h, w + acc * h, b])
        q = self.qa * np.outer(gvec, gvec)
        q[2, 2] += self.qb * h
        self.p = f @ self.p @ f.T + q

    # -- the pressure --------------------------------------------------------------------------
    def update(self, z: float, fresh: bool, u_prev: float = 0.0) -> tuple[float, float]:
        """``(z_hat, w_hat)`` (m, m/s), corrected by the depth ``z`` (m) when ``fresh``.

        ``u_prev`` is not used (the IMU measures what the thrust does); a non-finite ``z`` is
        refused (the prediction carries on).
        """
        if fresh:
            if not math.isfinite(z):
                self.refused += 1
            elif not self.ready:
                self.x = np.array([float(z), 0.0, 0.0])
                self.p = np.diag([self.r, 0.25, 0.25])
                self.ready = True
            else:
                ph = self.p[:, 0]
                k = ph / (self.p[0, 0] + self.r)
                self.x = self.x + k * (float(z) - self.x[0])
                self.p = self.p - np.outer(k, ph)
                self.p = 0.5 * (self.p + self.p.T)
        if not self.ready:
            return math.nan, math.nan
        return float(self.x[0]), float(self.x[1])

    @property
    def bias(self) -> float:
        """The estimated accelerometer bias (m/s², on the vertical)."""
        return float(self.x[2])
