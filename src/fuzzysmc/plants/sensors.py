"""Depth (pressure) sensor: its own sample rate, white noise, a constant bias and quantisation.

The sensor samples the *true* depth at the control instants ``t_k`` with ``k % decimation == 0``; between
samples the last measurement is held. One sample is

    y = Q(z(t_k) + bias + noise_std * ν_j),    Q(x) = q * floor(x / q + 1/2)   (q > 0; Q(x) = x for q = 0)

with ``j = k // decimation`` the sample index and ``ν_j`` standard normal numbers drawn once per run from
``numpy.random.default_rng([seed, 1])`` (stream 1 of the run's seed; stream 0, ``default_rng(seed)``, is
the disturbance noise and stays unchanged). The algorithm is the contract of ``docs/architecture.md``
("Realism extensions"); the defaults are discussed in ``docs/assumptions.md``.

A transport ``delay`` (s; sensor, filter and link latency) is a whole number of control periods
``d = round(delay / dt)`` (:meth:`DepthSensor.delay_steps`, at most :data:`MAX_DELAY_STEPS`): the
estimator at step ``k`` gets the held reading of step ``k - d`` (that of step 0 while ``k < d``), fresh
when step ``k - d >= 0`` took a sample. ``delay = 0`` is the sensor without it, bit for bit.

Defaults describe a small-AUV pressure sensor of the MS5837-30BA class: 0.2 mbar resolution (2 mm of sea
water, the quantum ``q``) and about 1 cm of effective noise once the sensor, its mounting and the flow
around the hull are counted (TE Connectivity MS5837-30BA data sheet; the noise is our estimate).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.plants.checks import finite, require
from fuzzysmc.xp import namespace

FloatArray = NDArray[np.float64]

__all__ = [
    "MAX_DELAY_STEPS",
    "SENSOR_STREAM",
    "DepthSensor",
    "decimation",
    "delay_steps",
    "quantise",
]

#: ``default_rng([seed, SENSOR_STREAM])`` draws the sensor noise of a run.
SENSOR_STREAM = 1

#: The largest transport delay in control periods, ``FSMC_SIM_MAX_SENSOR_DELAY`` of the C runtime
#: (``fsmc/sim_batch.h``: its delay line is a fixed array), enforced for both backends alike.
MAX_DELAY_STEPS = 1000


@dataclass(frozen=True, slots=True)
class DepthSensor:
    """A depth (pressure) sensor.

    Parameters
    ----------
    rate
        Sample rate (Hz); its period ``1/rate`` must be an integer multiple of the control period.
        ``nan`` samples at every control instant.
    noise_std
        Standard deviation of the white measurement noise (m).
    bias
        Constant offset added to every sample (m), e.g. an atmospheric-pressure or density error.
    quantisation
        Resolution ``q`` of the reading (m); ``0`` for none.
    delay
        Transport delay from the sample to the estimator (s, >= 0): a whole number of control
        periods (module docstring); ``0`` for none.

    Examples
    --------
    >>> import numpy as np
    >>> s = DepthSensor(rate=10.0, noise_std=0.0, bias=0.001, quantisation=0.002)
    >>> s.decimation(0.01)
    10
    >>> float(s.measure(np.array([1.0004]), np.zeros(1))[0])
    1.002
    """

    rate: float = math.nan  # Hz; nan = the control rate
    noise_std: float = 0.01  # m
    bias: float = 0.0  # m
    quantisation: float = 0.002  # m, 0.2 mbar of sea water
    delay: float = 0.0  # s, transport delay

    def __post_init__(self) -> None:
        own = "DepthSensor"
        rate, sd, q = self.rate, self.noise_std, self.quantisation
        require(own, "rate", rate, math.isnan(rate) or (finite(rate) and rate > 0.0), "> 0 or nan")
        require(own, "noise_std", sd, finite(sd) and sd >= 0.0, "finite and >= 0")
        require(own, "bias", self.bias, finite(self.bias), "finite")
        require(own, "quantisation", q, finite(q) and q >= 0.0, "finite and >= 0")
        require(
            own, "delay", self.delay, finite(self.delay) and self.delay >= 0.0, "finite and >= 0"
        )

    def decimation(self, dt: float) -> int:
        """Control periods per sample; raises ``ValueError`` unless ``1/rate`` is a multiple of ``dt``."""
        return decimation(self.rate, dt)

    def delay_steps(self, dt: float) -> int:
        """The delay in control periods, ``round(delay / dt)``; raises ``ValueError`` above
        :data:`MAX_DELAY_STEPS`."""
        return delay_steps(self.delay, dt)

    @property
    def measurement_std(self) -> float:
        """Standard deviation of one reading about the biased depth (m): ``sqrt(σ² + q²/12)``."""
        return math.sqrt(self.noise_std**2 + self.quantisation**2 / 12.0)

    def n_samples(self, n_steps: int, dt: float) -> int:
        """Number of samples taken in ``n_steps`` control periods."""
        return (n_steps - 1) // self.decimation(dt) + 1 if n_steps > 0 else 0

    def draw_noise(self, seed: int, n_samples: int) -> FloatArray:
        """The noise of every sample of one run (m), from ``default_rng([seed, 1])``."""
        if self.noise_std == 0.0:
            return np.zeros(n_samples)
        rng = np.random.default_rng([seed, SENSOR_STREAM])
        out: FloatArray = self.noise_std * rng.standard_normal(n_samples)
        return out

    def measure(self, z: FloatArray, noise: FloatArray) -> FloatArray:
        """Readings (m) of true depths ``z`` (m) with noise samples ``noise`` (m)."""
        return quantise(z + self.bias + noise, np.full(np.shape(z), self.quantisation))


def decimation(rate: float, dt: float) -> int:
    """``round(1 / (rate dt))`` for a sensor rate (Hz) and control period (s); ``nan`` gives 1.

    Raises
    ------
    ValueError
        When the sample period is not a positive integer multiple of ``dt`` (1e-9 relative).
    """
    if math.isnan(rate):
        return 1
    ratio = 1.0 / (rate * dt)
    n = int(round(ratio))
    if n < 1 or abs(ratio - n) > 1e-9 * max(1.0, ratio):
        raise ValueError(
            f"sensor.rate = {rate!r} Hz: the sample period {1.0 / rate!r} s must be a positive "
            f"integer multiple of the control period simulation.dt = {dt!r} s"
        )
    return n


def delay_steps(delay: float, dt: float) -> int:
    """``round(delay / dt)`` (half up) for a delay (s) and control period (s).

    Raises
    ------
    ValueError
        When that exceeds :data:`MAX_DELAY_STEPS`.

    Examples
    --------
    >>> delay_steps(0.15, 0.05), delay_steps(0.15, 0.01), delay_steps(0.0, 0.05)
    (3, 15, 0)
    """
    n = math.floor(delay / dt + 0.5)
    if n > MAX_DELAY_STEPS:
        raise ValueError(
            f"sensor.delay = {delay!r} s is {n} control periods of simulation.dt = {dt!r} s; "
            f"at most {MAX_DELAY_STEPS} are simulated (FSMC_SIM_MAX_SENSOR_DELAY)"
        )
    return int(n)


def quantise(x: FloatArray, q: FloatArray) -> FloatArray:
    """``q floor(x/q + 1/2)`` where ``q > 0``, ``x`` unchanged where ``q == 0`` (m)."""
    xp = namespace(x)  # arrays, or floats for one run (fuzzysmc.xp)
    has_q = q > 0.0
    if not xp.any(has_q):
        return x
    qq = xp.where(has_q, q, 1.0)
    out: FloatArray = xp.where(has_q, qq * xp.floor(x / qq + 0.5), x)
    return out
