"""Depth and heave-velocity estimators: the controller acts on ``(z_hat, w_hat)``, never on ``w`` itself.

Every estimator is vectorised over runs (arrays of shape ``(n_runs,)``) and is called once per control
period ``dt``, in order, after ``reset(n_runs)``:

    z_hat, w_hat, signals = est.update(y, fresh, u)

with ``y`` the sensor's latest (held) reading (m), ``fresh`` true where ``y`` is a new sample, and ``u``
the saturated thrust command of the previous period (N; 0 at the first call), i.e. the command the
vehicle computer sent. The first call initialises from ``y`` (every sensor samples at ``k = 0``). The
operations, in their floating-point order, are the contract of ``docs/architecture.md`` ("Realism
extensions"), so that the C runtime can implement the same filters.

Non-finite values (``docs/architecture.md``, "Non-finite values"), per run: a run initialises at its
first call whose reading ``y`` is finite (until then ``z_hat = w_hat = NaN`` and every signal NaN, so
the controller rejects the step); a fresh but non-finite reading is dropped (the period is a
prediction only); a non-finite ``u`` counts as 0; and when an update leaves ``z_hat`` or ``w_hat``
non-finite (overflow), the run re-initialises at its next call with a finite reading.

* :class:`DifferenceEstimator` — backward difference of successive samples (the naive baseline).
* :class:`LevantDifferentiator` — robust exact differentiator (first order; Levant, "Robust exact
  differentiation via sliding mode technique", *Automatica* 34(3), 1998; gains ``λ0 = 1.1``,
  ``λ1 = 1.5`` of Levant, *Int. J. Control* 76(9/10), 2003).
* :class:`KalmanCA` — Kalman filter on the constant-acceleration (white-jerk) model (Bar-Shalom, Li and
  Kirubarajan, *Estimation with Applications to Tracking and Navigation*, 2001, Section 6.2.3).
* :class:`ModelKalman` — extended Kalman filter on the nominal heave model driven by the commanded
  thrust, with a random-walk acceleration bias absorbing disturbances and model error (the
  "disturbance state" of an extended-state observer, in Kalman form).
"""

from __future__ import annotations

import math
from typing import Any, Literal, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.control.smc import NominalModel
from fuzzysmc.xp import ARRAYS, FLOATS, namespace

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

__all__ = [
    "DifferenceEstimator",
    "Estimator",
    "EstimatorKind",
    "KalmanCA",
    "LevantDifferentiator",
    "ModelKalman",
    "ca_process_noise",
]

EstimatorKind = Literal["none", "difference", "levant", "kalman", "model"]


@runtime_checkable
class Estimator(Protocol):
    """What the simulator needs of a state estimator."""

    def reset(self, n_runs: int) -> None:
        """Forget all state; the next :meth:`update` initialises ``n_runs`` parallel runs."""

    def update(
        self, y: FloatArray, fresh: BoolArray, u: FloatArray
    ) -> tuple[FloatArray, FloatArray, dict[str, FloatArray]]:
        """Estimates ``z_hat`` (m), ``w_hat`` (m/s) and named signals for one control period."""
        ...


def _check_dt(dt: float) -> float:
    if not (math.isfinite(dt) and dt > 0.0):
        raise ValueError(f"dt must be finite and > 0, got {dt!r}")
    return float(dt)


def _zeros(n_runs: int, floats: bool) -> FloatArray:
    """The zero state of ``n_runs`` runs: ``0.0`` for one run on floats."""
    return 0.0 if floats else np.zeros(n_runs)  # type: ignore[return-value]


def _falses(n_runs: int, floats: bool) -> BoolArray:
    """The all-false flags of ``n_runs`` runs: ``False`` for one run on floats."""
    return False if floats else np.zeros(n_runs, dtype=bool)  # type: ignore[return-value]


def _waiting(
    ready: BoolArray, ok: BoolArray, z_hat: FloatArray, w_hat: FloatArray
) -> tuple[FloatArray, FloatArray, BoolArray, BoolArray]:
    """Outputs of the runs that are neither initialised nor given a finite reading: NaN.

    Returns ``(z_hat, w_hat, waiting, ready_next)``; ``ready_next`` drops the runs whose estimate is
    not finite (they re-initialise at their next finite reading).
    """
    xp = namespace(z_hat)
    waiting = xp.not_(ready | ok)
    if xp.any(waiting):
        z_hat = xp.where(waiting, np.nan, z_hat)
        w_hat = xp.where(waiting, np.nan, w_hat)
    ready_next = xp.not_(waiting) & xp.isfinite(z_hat) & xp.isfinite(w_hat)
    return z_hat, w_hat, waiting, ready_next


class DifferenceEstimator:
    """``z_hat = y_j`` and ``w_hat = (y_j - y_{j-1}) / (n dt)`` on each new sample (held in between).

    ``n`` is the number of control periods since the previous sample; ``w_hat = 0`` until the second
    sample. The noise of ``w_hat`` is ``sqrt(2) σ_y / T_s``: 1.4 m/s for a 1 cm sensor at 100 Hz, which is
    why nobody flies this, and why the paper's ``φ = 0.01 m/s`` boundary layer cannot survive it.

    Parameters
    ----------
    dt
        Control period (s).
    """

    def __init__(self, dt: float) -> None:
        self.dt = _check_dt(dt)
        self._xp: Any = ARRAYS
        self._ready = np.zeros(0, dtype=bool)
        self._y = np.zeros(0)
        self._w = np.zeros(0)
        self._age = np.zeros(0)

    #: ``update`` also takes floats for one run (``reset(1, floats=True)``).
    accepts_floats = True

    def reset(self, n_runs: int, *, floats: bool = False) -> None:
        """Forget the previous samples (one run on floats with ``floats``)."""
        self._xp = FLOATS if floats else ARRAYS
        zero = _zeros(n_runs, floats)
        self._ready = _falses(n_runs, floats)
        self._y = self._w = self._age = zero

    def update(
        self, y: FloatArray, fresh: BoolArray, u: FloatArray
    ) -> tuple[FloatArray, FloatArray, dict[str, FloatArray]]:
        """One control period (``u`` is unused)."""
        xp = self._xp
        ok = xp.isfinite(y)
        ready = self._ready
        use = ready & fresh & ok
        age = self._age + 1.0
        w_new = (y - self._y) / (age * self.dt)
        self._w = xp.where(use, w_new, self._w)
        self._y = xp.where(use, y, self._y)
        self._age = xp.where(use, 0.0, age)
        if not xp.all(ready):
            init = xp.not_(ready) & ok
            self._y = xp.where(init, y, self._y)
            self._w = xp.where(init, 0.0, self._w)
            self._age = xp.where(init, 0.0, self._age)
        z_hat, w_hat, _, self._ready = _waiting(ready, ok, xp.copy(self._y), xp.copy(self._w))
        return z_hat, w_hat, {}


class LevantDifferentiator:
    """First-order robust exact differentiator (Levant 1998), Euler-discretised at the control period.

    Continuous form, for a signal ``f`` with ``|f''| <= L``: ``z0' = -λ1 L^½ |z0 - f|^½ sign(z0 - f) +
    z1``, ``z1' = -λ0 L sign(z0 - f)``; after a finite time ``z0 = f`` and ``z1 = f'`` exactly. With
    noise bounded by ``ε`` and sampling step ``τ`` the accuracy is ``|z0 - f| = O(ε + L τ²)`` and
    ``|z1 - f'| = O(sqrt(L ε) + L τ)`` (Levant 1998, Theorem 2; Levant 2003, Theorem 7).

    Discrete algorithm, per control period ``dt`` (``c1 = λ1 sqrt(L)``, ``c0 = λ0 L``):

    * first call: ``z0 = y``, ``z1 = 0``, ``v = 0``, ``a = 0``;
    * later calls: ``z0 ← z0 + dt (z1 + v)``, then ``z1 ← z1 + dt a``;
    * on a fresh sample: ``e = z0 - y``, ``v = -(c1 sqrt|e|) sign(e)``, ``a = -c0 sign(e)``
      (the output injection is held until the next sample);
    * output ``(z0, z1)``.

    With a sample every control period this is the usual Euler differentiator at ``τ = dt``; with a
    slower sensor it is the Euler differentiator at ``τ = T_s`` whose prediction is refined at ``dt``.

    Parameters
    ----------
    dt
        Control period (s).
    lipschitz
        ``L`` (m/s²), a bound on ``|z''|`` of the true depth: the vehicle's largest acceleration.
    lambda0, lambda1
        Gains (Levant 2003: 1.1 and 1.5).

    Examples
    --------
    >>> import numpy as np
    >>> est = LevantDifferentiator(dt=0.01, lipschitz=1.0)
    >>> est.reset(1)
    >>> t = np.arange(0.0, 20.0, 0.01)
    >>> for tk in t:
    ...     z_hat, w_hat, _ = est.update(np.array([0.5 * tk]), np.array([True]), np.zeros(1))
    >>> abs(float(w_hat[0]) - 0.5) < 0.01  # the Euler form's accuracy is O(L dt)
    True
    """

    def __init__(
        self, dt: float, lipschitz: float = 1.0, lambda0: float = 1.1, lambda1: float = 1.5
    ) -> None:
        self.dt = _check_dt(dt)
        for name, value in (("lipschitz", lipschitz), ("lambda0", lambda0), ("lambda1", lambda1)):
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} must be finite and > 0, got {value!r}")
        self.lipschitz, self.lambda0, self.lambda1 = (
            float(lipschitz),
            float(lambda0),
            float(lambda1),
        )
        self.c1 = self.lambda1 * math.sqrt(self.lipschitz)
        self.c0 = self.lambda0 * self.lipschitz
        self._xp: Any = ARRAYS
        self._ready = np.zeros(0, dtype=bool)
        self._z0 = self._z1 = self._v = self._a = np.zeros(0)

    #: ``update`` also takes floats for one run (``reset(1, floats=True)``).
    accepts_floats = True

    def reset(self, n_runs: int, *, floats: bool = False) -> None:
        """Forget the state (one run on floats with ``floats``)."""
        self._xp = FLOATS if floats else ARRAYS
        self._ready = _falses(n_runs, floats)
        self._z0 = self._z1 = self._v = self._a = _zeros(n_runs, floats)

    def update(
        self, y: FloatArray, fresh: BoolArray, u: FloatArray
    ) -> tuple[FloatArray, FloatArray, dict[str, FloatArray]]:
        """One control period (``u`` is unused)."""
        xp = self._xp
        ok = xp.isfinite(y)
        ready = self._ready
        use = fresh & ok
        dt = self.dt
        self._z0 = self._z0 + dt * (self._z1 + self._v)
        self._z1 = self._z1 + dt * self._a
        e = self._z0 - y
        sg = xp.sign(e)
        self._v = xp.where(use, -(self.c1 * xp.sqrt(abs(e))) * sg, self._v)
        self._a = xp.where(use, -self.c0 * sg, self._a)
        innov = xp.where(use, -e, np.nan)
        if not xp.all(ready):
            init = xp.not_(ready) & ok
            self._z0 = xp.where(init, y, self._z0)
            self._z1 = xp.where(init, 0.0, self._z1)
            self._v = xp.where(init, 0.0, self._v)
            self._a = xp.where(init, 0.0, self._a)
            innov = xp.where(ready, innov, np.nan)
        z_hat, w_hat, _, self._ready = _waiting(ready, ok, xp.copy(self._z0), xp.copy(self._z1))
        return z_hat, w_hat, {"est_innovation": innov}


def ca_process_noise(dt: float, q: float) -> tuple[float, float, float, float, float, float]:
    """``Q`` of the white-jerk (constant-acceleration) model, entries ``(q00, q01, q02, q11, q12, q22)``.

    ``Q = q [[T⁵/20, T⁴/8, T³/6], [T⁴/8, T³/3, T²/2], [T³/6, T²/2, T]]`` with ``T = dt`` and ``q`` the
    jerk power spectral density (m²/s⁵) (Bar-Shalom et al. 2001, Section 6.2.3).
    """
    t = dt
    return (
        q * t**5 / 20.0,
        q * t**4 / 8.0,
        q * t**3 / 6.0,
        q * t**3 / 3.0,
        q * t**2 / 2.0,
        q * t,
    )


class _Kalman3:
    """Three-state Kalman filter with the scalar measurement ``y = x0 + v``, ``Var v = R``.

    The covariance is stored as its six upper-triangle entries. Prediction with
    ``F = [[1, f01, f02], [0, f11, f12], [0, 0, 1]]`` (the form both models share):

        r0 = (p00 + f01 p01 + f02 p02,  p01 + f01 p11 + f02 p12,  p02 + f01 p12 + f02 p22)
        r1 = (f11 p01 + f12 p02,  f11 p11 + f12 p12,  f11 p12 + f12 p22)
        p00 ← r0[0] + f01 r0[1] + f02 r0[2] + q00     p01 ← f11 r0[1] + f12 r0[2] + q01
        p02 ← r0[2] + q02                            p11 ← f11 r1[1] + f12 r1[2] + q11
        p12 ← r1[2] + q12                            p22 ← p22 + q22

    Update on a fresh sample: ``ν = y - x0``, ``S = p00 + R``, ``K = (p00, p01, p02)/S``,
    ``x_i ← x_i + K_i ν``, ``p_ij ← p_ij - K_i p_0j`` (``i <= j``, all from the prior), ``NIS = ν²/S``.
    """

    def __init__(self, dt: float, noise_std: float, init_std_w: float, init_std_x2: float) -> None:
        self.dt = _check_dt(dt)
        for name, value in (
            ("noise_std", noise_std),
            ("init_std_w", init_std_w),
            ("init_std_x2", init_std_x2),
        ):
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} must be finite and > 0, got {value!r}")
        self.r = float(noise_std) ** 2
        self.p11_0 = float(init_std_w) ** 2
        self.p22_0 = float(init_std_x2) ** 2
        self._xp: Any = ARRAYS
        self._ready = np.zeros(0, dtype=bool)
        z = np.zeros(0)
        self.x0 = self.x1 = self.x2 = z
        self.p00 = self.p01 = self.p02 = self.p11 = self.p12 = self.p22 = z

    #: ``update`` also takes floats for one run (``reset(1, floats=True)``).
    accepts_floats = True

    def reset(self, n_runs: int, *, floats: bool = False) -> None:
        """Forget the state (one run on floats with ``floats``)."""
        self._xp = FLOATS if floats else ARRAYS
        self._ready = _falses(n_runs, floats)
        z = _zeros(n_runs, floats)
        self.x0 = self.x1 = self.x2 = z
        self.p00 = self.p01 = self.p02 = self.p11 = self.p12 = self.p22 = z

    def _init(self, y: FloatArray, init: BoolArray) -> None:
        """First-call state of the runs in ``init``: ``x = (y, 0, 0)``, ``P = diag(R, P11, P22)``."""
        xp = self._xp
        self.x0 = xp.where(init, y, self.x0)
        self.x1 = xp.where(init, 0.0, self.x1)
        self.x2 = xp.where(init, 0.0, self.x2)
        self.p00 = xp.where(init, self.r, self.p00)
        self.p01 = xp.where(init, 0.0, self.p01)
        self.p02 = xp.where(init, 0.0, self.p02)
        self.p11 = xp.where(init, self.p11_0, self.p11)
        self.p12 = xp.where(init, 0.0, self.p12)
        self.p22 = xp.where(init, self.p22_0, self.p22)

    def _finish(
        self, y: FloatArray, ok: BoolArray, innov: FloatArray, nis: FloatArray, x2_name: str
    ) -> tuple[FloatArray, FloatArray, dict[str, FloatArray]]:
        """Initialise the runs that need it, then the outputs and signals of this call."""
        xp = self._xp
        ready = self._ready
        if not xp.all(ready):
            self._init(y, xp.not_(ready) & ok)
            innov = xp.where(ready, innov, np.nan)
            nis = xp.where(ready, nis, np.nan)
        z_hat, w_hat, waiting, self._ready = _waiting(ready, ok, xp.copy(self.x0), xp.copy(self.x1))
        signals = self._signals(innov, nis, x2_name)
        if xp.any(waiting):
            signals = {name: xp.where(waiting, np.nan, v) for name, v in signals.items()}
        return z_hat, w_hat, signals

    def _predict_cov(
        self,
        f01: FloatArray | float,
        f02: float,
        f11: FloatArray | float,
        f12: float,
        q: tuple[float, float, float, float, float, float],
    ) -> None:
        p00, p01, p02, p11, p12, p22 = self.p00, self.p01, self.p02, self.p11, self.p12, self.p22
        r00 = p00 + f01 * p01 + f02 * p02
        r01 = p01 + f01 * p11 + f02 * p12
        r02 = p02 + f01 * p12 + f02 * p22
        r11 = f11 * p11 + f12 * p12
        r12 = f11 * p12 + f12 * p22
        self.p00 = r00 + f01 * r01 + f02 * r02 + q[0]
        self.p01 = f11 * r01 + f12 * r02 + q[1]
        self.p02 = r02 + q[2]
        self.p11 = f11 * r11 + f12 * r12 + q[3]
        self.p12 = r12 + q[4]
        self.p22 = p22 + q[5]

    def _correct(self, y: FloatArray, fresh: BoolArray) -> tuple[FloatArray, FloatArray]:
        xp = self._xp
        p00, p01, p02, p11, p12, p22 = self.p00, self.p01, self.p02, self.p11, self.p12, self.p22
        nu = y - self.x0
        s = p00 + self.r
        k0, k1, k2 = p00 / s, p01 / s, p02 / s
        self.x0 = xp.where(fresh, self.x0 + k0 * nu, self.x0)
        self.x1 = xp.where(fresh, self.x1 + k1 * nu, self.x1)
        self.x2 = xp.where(fresh, self.x2 + k2 * nu, self.x2)
        self.p00 = xp.where(fresh, p00 - k0 * p00, p00)
        self.p01 = xp.where(fresh, p01 - k0 * p01, p01)
        self.p02 = xp.where(fresh, p02 - k0 * p02, p02)
        self.p11 = xp.where(fresh, p11 - k1 * p01, p11)
        self.p12 = xp.where(fresh, p12 - k1 * p02, p12)
        self.p22 = xp.where(fresh, p22 - k2 * p02, p22)
        nis = xp.where(fresh, nu * nu / s, np.nan)
        return xp.where(fresh, nu, np.nan), nis

    def _signals(self, innov: FloatArray, nis: FloatArray, x2_name: str) -> dict[str, FloatArray]:
        xp = self._xp
        return {
            "est_innovation": innov,
            "est_nis": nis,
            x2_name: xp.copy(self.x2),
            "est_w_std": xp.sqrt(self.p11),
        }


class KalmanCA(_Kalman3):
    """Kalman filter on the constant-acceleration model, state ``(z, w, a)``.

    Prediction over ``T = dt``: ``z ← z + T w + (T²/2) a``, ``w ← w + T a``, ``a ← a``;
    ``F = [[1, T, T²/2], [0, 1, T], [0, 0, 1]]``, ``Q`` from :func:`ca_process_noise`. First call:
    ``x = (y, 0, 0)``, ``P = diag(R, init_std_w², init_std_a²)``, no update. Later calls: predict, then
    update when ``fresh``. Output ``(z, w)`` of the posterior (the prior between samples).

    Parameters
    ----------
    dt
        Control period (s).
    jerk_psd
        Power spectral density ``q`` of the white jerk (m²/s⁵).
    noise_std
        Measurement noise standard deviation ``sqrt(R)`` (m).
    init_std_w, init_std_a
        Initial standard deviations of ``w`` (m/s) and ``a`` (m/s²).
    """

    #: ``update`` also takes floats for one run (``reset(1, floats=True)``).
    accepts_floats = True

    def __init__(
        self,
        dt: float,
        jerk_psd: float = 0.2,
        noise_std: float = 0.01,
        init_std_w: float = 0.5,
        init_std_a: float = 0.5,
    ) -> None:
        super().__init__(dt, noise_std, init_std_w, init_std_a)
        if not (math.isfinite(jerk_psd) and jerk_psd > 0.0):
            raise ValueError(f"jerk_psd must be finite and > 0, got {jerk_psd!r}")
        self.jerk_psd = float(jerk_psd)
        self.q = ca_process_noise(self.dt, self.jerk_psd)

    def update(
        self, y: FloatArray, fresh: BoolArray, u: FloatArray
    ) -> tuple[FloatArray, FloatArray, dict[str, FloatArray]]:
        """One control period (``u`` is unused)."""
        xp = self._xp
        ok = xp.isfinite(y)
        t = self.dt
        c = 0.5 * t * t
        self.x0 = self.x0 + t * self.x1 + c * self.x2
        self.x1 = self.x1 + t * self.x2
        self._predict_cov(t, c, 1.0, t, self.q)
        innov, nis = self._correct(y, fresh & ok)
        return self._finish(y, ok, innov, nis, "est_accel")


class ModelKalman(_Kalman3):
    """Extended Kalman filter on the nominal heave model, state ``(z, w, b)``, input the thrust command.

    Model: ``z' = w``, ``w' = (u - ĉ w|w| - d̂)/m̂ + b + n_w``, ``b' = n_b`` with ``n_w``, ``n_b`` white
    (PSD ``accel_psd``, ``bias_psd``). ``b`` (m/s²) lumps everything the nominal model misses: the
    disturbance force, the mass, damping and thruster errors, the current.

    Prediction over ``T = dt`` with the previous command ``u`` (held over the period):
    ``a = (u - ĉ w|w| - d̂)/m̂ + b`` and ``J = -2 ĉ |w| / m̂`` at the prior ``w``; then
    ``z ← z + T w + (T²/2) a``, ``w ← w + T a``, ``b ← b``;
    ``F = [[1, T + (T²/2) J, T²/2], [0, 1 + T J, T], [0, 0, 1]]``;
    ``Q = bias_psd · Q_CA(T) + accel_psd · [[T³/3, T²/2, 0], [T²/2, T, 0], [0, 0, 0]]``.
    First call: ``x = (y, 0, 0)``, ``P = diag(R, init_std_w², init_std_b²)``, no update.

    Parameters
    ----------
    dt
        Control period (s).
    nominal
        The controller's nominal model ``(m̂, ĉ, d̂)``.
    accel_psd
        PSD of the white acceleration noise (m²/s³); the default is the paper's held noise force,
        ``(σ_d / m̂)² · hold = (5/50)² · 0.1``.
    bias_psd
        PSD of the random walk of ``b`` (m²/s⁵).
    noise_std
        Measurement noise standard deviation ``sqrt(R)`` (m).
    init_std_w, init_std_b
        Initial standard deviations of ``w`` (m/s) and ``b`` (m/s²).
    """

    #: ``update`` also takes floats for one run (``reset(1, floats=True)``).
    accepts_floats = True

    def __init__(
        self,
        dt: float,
        nominal: NominalModel,
        accel_psd: float = 1.0e-3,
        bias_psd: float = 1.0e-3,
        noise_std: float = 0.01,
        init_std_w: float = 0.5,
        init_std_b: float = 0.5,
    ) -> None:
        super().__init__(dt, noise_std, init_std_w, init_std_b)
        for name, value in (("accel_psd", accel_psd), ("bias_psd", bias_psd)):
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} must be finite and >= 0, got {value!r}")
        if accel_psd == 0.0 and bias_psd == 0.0:
            raise ValueError("accel_psd and bias_psd cannot both be 0")
        self.nominal = nominal
        self.accel_psd, self.bias_psd = float(accel_psd), float(bias_psd)
        t = self.dt
        qb = ca_process_noise(t, self.bias_psd)
        qa = self.accel_psd
        self.q = (
            qb[0] + qa * t**3 / 3.0,
            qb[1] + qa * t**2 / 2.0,
            qb[2],
            qb[3] + qa * t,
            qb[4],
            qb[5],
        )

    def update(
        self, y: FloatArray, fresh: BoolArray, u: FloatArray
    ) -> tuple[FloatArray, FloatArray, dict[str, FloatArray]]:
        """One control period with the previous period's command ``u`` (N; non-finite counts as 0)."""
        xp = self._xp
        ok = xp.isfinite(y)
        if not xp.all(xp.isfinite(u)):
            u = xp.where(xp.isfinite(u), u, 0.0)
        t = self.dt
        c = 0.5 * t * t
        nm = self.nominal
        w = self.x1
        a = (u - nm.force(w) - nm.disturbance) / nm.mass + self.x2
        jac = (-2.0 * nm.damping / nm.mass) * abs(w)
        if nm.linear_damping != 0.0:
            jac = jac - nm.linear_damping / nm.mass
        self.x0 = self.x0 + t * w + c * a
        self.x1 = w + t * a
        self._predict_cov(t + c * jac, c, 1.0 + t * jac, t, self.q)
        innov, nis = self._correct(y, fresh & ok)
        return self._finish(y, ok, innov, nis, "est_bias")
