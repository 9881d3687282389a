"""Modern baselines for depth control: super-twisting SMC, integral SMC and the cascaded depth hold.

All three follow the :class:`~fuzzysmc.control.base.Controller` protocol, share the error convention
``e = σ (z - z_d)``, ``e_dot = σ (w - zd_dot)`` of :mod:`fuzzysmc.control.smc`, and log ``s`` (their own
sliding variable) and ``s_nom = e_dot + lam e`` (the paper's fixed nominal surface), so that the reaching
and settling metrics compare like with like. Every discrete operation is in ``docs/architecture.md``
("Realism extensions"); the default gains and their derivations are in ``docs/assumptions.md``.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.control.base import (
    BoolArray,
    ErrorConvention,
    error_sign,
    finite_inputs,
    reject,
)
from fuzzysmc.control.smc import NominalModel
from fuzzysmc.control.surface import Switching, switch
from fuzzysmc.reference import RefSample
from fuzzysmc.xp import namespace

FloatArray = NDArray[np.float64]

__all__ = ["CascadedDepthHold", "IntegralInit", "IntegralSMC", "SuperTwistingSMC"]

IntegralInit = Literal["zero_surface", "zero"]


def _positive(**values: float) -> None:
    for name, value in values.items():
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name} must be finite and > 0, got {value!r}")


class SuperTwistingSMC:
    """Super-twisting sliding mode control (Levant 1993) on the paper's surface ``s = e_dot + lam e``.

    ``u = u_eq - σ (k1 |s|^½ sign(s) + v)``, ``v' = k2 sign(s)``, with the equivalent control of Eq. (12),
    ``u_eq = ĉ w|w| + d̂ + m̂ (zd_ddot - σ lam e_dot)``. For the exact model the sliding variable obeys
    ``s' = -(k1/m)|s|^½ sign(s) - v/m + ρ(t)``, the super-twisting algorithm, which reaches ``s = 0`` in
    finite time and keeps it there with a *continuous* command for Lipschitz perturbations
    ``|ρ'| <= C`` (Levant, *Int. J. Control* 58(6), 1993; Lyapunov proof: Moreno and Osorio, *IEEE
    TAC* 57(4), 2012). The defaults use the gains of Levant's differentiator, which is this algorithm
    with perturbation bound ``C`` (Levant 2003): ``k1 = 1.5 sqrt(C) m̂``, ``k2 = 1.1 C m̂`` with
    ``C = 0.4 m/s³`` and ``m̂ = 50 kg`` (``docs/assumptions.md``). The paper's held noise is not
    Lipschitz, so it is rejected only approximately, as by any continuous law.

    Discrete form at the control period ``dt``: ``u_k`` uses ``v_k``; then ``v_{k+1} = v_k + dt k2
    sign(s_k)`` (forward Euler), ``v_0 = 0``. A step with a non-finite input or command is rejected
    (``u = 0``, ``v`` kept; ``docs/architecture.md``, "Non-finite values").

    Parameters
    ----------
    nominal
        The controller's model.
    lam
        Slope of the surface (1/s).
    k1
        Proportional super-twisting gain (N (m/s)^-½).
    k2
        Integral super-twisting gain (N/s).
    dt
        Control period (s).
    error
        Error convention.
    """

    def __init__(
        self,
        nominal: NominalModel,
        lam: float = 0.2,
        k1: float = 47.4,
        k2: float = 22.0,
        dt: float = 0.01,
        error: ErrorConvention = "z_minus_zd",
    ) -> None:
        _positive(lam=lam, k1=k1, k2=k2, dt=dt)
        self.nominal = nominal
        self.lam0, self.k1, self.k2, self.dt = float(lam), float(k1), float(k2), float(dt)
        self.error: ErrorConvention = error
        self.sigma = error_sign(error)
        self._v: FloatArray = np.zeros(0)

    #: ``step`` also takes floats for one run (:mod:`fuzzysmc.control.base`).
    accepts_floats = True

    def reset(self, n_runs: int, *, floats: bool = False) -> None:
        """Zero the integral term ``v`` of ``n_runs`` runs (one run on floats with ``floats``)."""
        self._v = 0.0 if floats else np.zeros(n_runs)  # type: ignore[assignment]

    def step(
        self, t: float, z: FloatArray, w: FloatArray, ref: RefSample
    ) -> tuple[FloatArray, dict[str, FloatArray]]:
        """Thrust command (N) and signals ``s``, ``s_nom``, ``lam``, ``k``, ``u_eq``, ``u_sw``, ``v``."""
        z, w, ref, bad = finite_inputs(t, z, w, ref)
        xp = namespace(z)  # arrays, or floats for one run (fuzzysmc.xp)
        sg = self.sigma
        e = sg * (z - ref.z_d)
        e_dot = sg * (w - ref.zd_dot)
        lam = self.lam0
        s = e_dot + lam * e
        nm = self.nominal
        u_eq = nm.force(w) + nm.disturbance + nm.mass * (ref.zd_ddot - sg * lam * e_dot)
        sgn = xp.sign(s)
        v = self._v
        u_sw = -sg * ((self.k1 * xp.sqrt(abs(s))) * sgn + v)
        u = u_eq + u_sw
        rejected = bad | xp.not_(xp.isfinite(u))
        self._v = xp.where(rejected, v, v + self.dt * self.k2 * sgn)
        signals = {
            "s": s,
            "s_nom": xp.copy(s),
            "lam": xp.full_like(s, lam),
            "gamma": xp.full_like(s, 0.0),
            "k": xp.full_like(s, self.k1),
            "u_eq": u_eq,
            "u_sw": u_sw,
            "v": xp.copy(v),
        }
        return reject(u, signals, rejected)


class IntegralSMC:
    """Integral sliding mode control: ``s = e_dot + 2 lam e + lam² I``, ``I' = e``.

    With ``I(0) = -(e_dot(0) + 2 lam e(0)) / lam²`` (``initial = "zero_surface"``) the run starts on the
    surface, so there is no reaching phase: this is Utkin and Shi's integral sliding mode (*Proc. 35th
    IEEE CDC*, 1996) around the nominal motion ``ë = -2 lam ė - lam² e`` (critically damped at ``lam``),
    which is also Slotine and Li's integral surface ``(d/dt + lam)² ∫e`` (*Applied Nonlinear Control*,
    1991, Section 7.1.3). The integral removes the steady-state error of a constant disturbance (a
    residual buoyancy, a dropped payload) that the paper's SMC only bounds. ``initial = "zero"`` starts
    the integral at 0 and keeps a reaching phase.

    ``u_eq = ĉ w|w| + d̂ + m̂ (zd_ddot - σ (2 lam e_dot + lam² e))``, ``u_sw = -σ k sw(s/φ)``,
    ``u = u_eq + u_sw``; for the exact model ``m s' = -k sw(s/φ) + σ (d̂ - d)``. Discrete form: ``u_k``
    uses ``I_k``; then ``I_{k+1} = I_k + dt e_k`` (forward Euler). The logged ``gamma = lam² I`` is the
    intercept the integral adds to the surface ``e_dot + 2 lam e``.

    Parameters
    ----------
    nominal
        The controller's model.
    lam
        Double pole of the sliding motion (1/s).
    k
        Hitting gain (N).
    phi
        Boundary layer (m/s).
    dt
        Control period (s).
    switching, error
        As for :class:`~fuzzysmc.control.smc.SMC`.
    initial
        ``"zero_surface"`` (default) or ``"zero"``.
    """

    def __init__(
        self,
        nominal: NominalModel,
        lam: float = 0.2,
        k: float = 20.0,
        phi: float = 0.01,
        dt: float = 0.01,
        switching: Switching = "sat",
        error: ErrorConvention = "z_minus_zd",
        initial: IntegralInit = "zero_surface",
    ) -> None:
        _positive(lam=lam, k=k, phi=phi, dt=dt)
        if initial not in ("zero_surface", "zero"):
            raise ValueError(f"initial must be 'zero_surface' or 'zero', not {initial!r}")
        switch(np.zeros(1), switching)  # validates the switching kind
        self.nominal = nominal
        self.lam0, self.k0, self.phi, self.dt = float(lam), float(k), float(phi), float(dt)
        self.switching: Switching = switching
        self.error: ErrorConvention = error
        self.sigma = error_sign(error)
        self.initial: IntegralInit = initial
        self._integral: FloatArray = np.zeros(0)
        self._started: BoolArray = np.zeros(0, dtype=bool)

    #: ``step`` also takes floats for one run (:mod:`fuzzysmc.control.base`).
    accepts_floats = True

    def reset(self, n_runs: int, *, floats: bool = False) -> None:
        """Forget the integral; it is initialised at the next accepted step (one run on floats
        with ``floats``)."""
        if floats:
            self._integral, self._started = 0.0, False  # type: ignore[assignment]
            return
        self._integral = np.zeros(n_runs)
        self._started = np.zeros(n_runs, dtype=bool)

    def step(
        self, t: float, z: FloatArray, w: FloatArray, ref: RefSample
    ) -> tuple[FloatArray, dict[str, FloatArray]]:
        """Thrust command (N) and signals ``s``, ``s_nom``, ``gamma``, ``u_eq``, ``u_sw``, ``integral``."""
        z, w, ref, bad = finite_inputs(t, z, w, ref)
        xp = namespace(z)  # arrays, or floats for one run (fuzzysmc.xp)
        sg = self.sigma
        lam = self.lam0
        lam2 = lam * lam
        e = sg * (z - ref.z_d)
        e_dot = sg * (w - ref.zd_dot)
        i_k = self._integral
        if not xp.all(self._started):  # initialised at the first accepted step
            start = -(e_dot + 2.0 * lam * e) / lam2 if self.initial == "zero_surface" else 0.0
            i_k = xp.where(self._started, i_k, start)
        gamma = lam2 * i_k
        s = e_dot + 2.0 * lam * e + gamma
        nm = self.nominal
        u_eq = (
            nm.force(w)
            + nm.disturbance
            + nm.mass * (ref.zd_ddot - sg * (2.0 * lam * e_dot + lam2 * e))
        )
        u_sw = -sg * self.k0 * switch(s / self.phi, self.switching)
        u = u_eq + u_sw
        rejected = bad | xp.not_(xp.isfinite(u))
        self._integral = xp.where(rejected, self._integral, i_k + self.dt * e)
        self._started = self._started | xp.not_(rejected)
        signals = {
            "s": s,
            "s_nom": e_dot + lam * e,
            "lam": xp.full_like(s, lam),
            "gamma": gamma,
            "k": xp.full_like(s, self.k0),
            "u_eq": u_eq,
            "u_sw": u_sw,
            "integral": xp.copy(i_k),
        }
        return reject(u, signals, rejected)


class CascadedDepthHold:
    """The depth hold of small ROVs/AUVs: P on depth → PI on heave rate, with feed-forward.

    The structure of ArduSub's position controller (ArduPilot ``AC_PosControl``: a P loop on the
    position gives a velocity target, a PI(D) loop on the velocity gives the thrust, plus feed-forward):

        w_d  = clamp(kp_depth (z_d - z) + zd_dot, -rate_max, rate_max)     (m/s)
        e_w  = w_d - w
        u_ff = ĉ w_d|w_d| + d̂ + m̂ zd_ddot         (0 when feedforward is off)
        u_raw = kp_rate e_w + ki_rate I + u_ff,     u = clamp(u_raw, -u_limit, u_limit)

    ``I`` integrates ``e_w dt`` (forward Euler, after ``u`` is computed) except while ``u_raw`` exceeds
    ``+u_limit`` with ``e_w > 0`` or ``-u_limit`` with ``e_w < 0`` (conditional-integration
    anti-windup, as :class:`~fuzzysmc.control.pid.PID`). With a fast inner loop ``w = w_d`` and the depth
    error obeys ``ė = -kp_depth e``: the line ``s = (w - zd_dot) + kp_depth (z - z_d) = 0``, which is
    logged as ``s`` (``s = -e_w`` while ``w_d`` is not clamped). ``s_nom`` uses ``lam_nominal``.

    Parameters
    ----------
    nominal
        The controller's model, for the feed-forward.
    kp_depth
        Outer-loop gain (1/s).
    kp_rate
        Inner-loop proportional gain (N s/m).
    ki_rate
        Inner-loop integral gain (N/m).
    rate_max
        Heave-rate limit of the outer loop (m/s).
    u_limit
        Output clamp (N); ``inf`` for none.
    dt
        Control period (s).
    feedforward
        Add ``u_ff``.
    lam_nominal
        Slope of the logged nominal surface ``s_nom`` (1/s).
    """

    def __init__(
        self,
        nominal: NominalModel,
        kp_depth: float = 0.5,
        kp_rate: float = 200.0,
        ki_rate: float = 200.0,
        rate_max: float = 0.5,
        u_limit: float = math.inf,
        dt: float = 0.01,
        feedforward: bool = True,
        lam_nominal: float = 0.2,
    ) -> None:
        _positive(kp_depth=kp_depth, kp_rate=kp_rate, rate_max=rate_max, dt=dt, lam=lam_nominal)
        if not (math.isfinite(ki_rate) and ki_rate >= 0.0):
            raise ValueError(f"ki_rate must be finite and >= 0, got {ki_rate!r}")
        if not u_limit > 0.0:
            raise ValueError(f"u_limit must be > 0, got {u_limit!r}")
        self.nominal = nominal
        self.kp_depth, self.kp_rate, self.ki_rate = float(kp_depth), float(kp_rate), float(ki_rate)
        self.rate_max, self.u_limit, self.dt = float(rate_max), float(u_limit), float(dt)
        self.feedforward = bool(feedforward)
        self.lam0 = float(lam_nominal)
        self._integral: FloatArray = np.zeros(0)

    #: ``step`` also takes floats for one run (:mod:`fuzzysmc.control.base`).
    accepts_floats = True

    def reset(self, n_runs: int, *, floats: bool = False) -> None:
        """Zero the rate-loop integrators (one run on floats with ``floats``)."""
        self._integral = 0.0 if floats else np.zeros(n_runs)  # type: ignore[assignment]

    def step(
        self, t: float, z: FloatArray, w: FloatArray, ref: RefSample
    ) -> tuple[FloatArray, dict[str, FloatArray]]:
        """Thrust command (N) and signals ``s``, ``s_nom``, ``w_d``, ``integral``, ``u_ff``."""
        z, w, ref, bad = finite_inputs(t, z, w, ref)
        xp = namespace(z)  # arrays, or floats for one run (fuzzysmc.xp)
        e_p = ref.z_d - z
        w_d = xp.minimum(
            xp.maximum(self.kp_depth * e_p + ref.zd_dot, -self.rate_max), self.rate_max
        )
        e_w = w_d - w
        nm = self.nominal
        if self.feedforward:
            u_ff = nm.force(w_d) + nm.disturbance + nm.mass * ref.zd_ddot
        else:
            u_ff = xp.full_like(w, 0.0)
        i_k = self._integral
        u_raw = self.kp_rate * e_w + self.ki_rate * i_k + u_ff
        rejected = bad | xp.not_(xp.isfinite(u_raw))
        wind_up = (u_raw > self.u_limit) & (e_w > 0.0)
        wind_dn = (u_raw < -self.u_limit) & (e_w < 0.0)
        integrate = xp.not_(wind_up | wind_dn | rejected)
        self._integral = xp.where(integrate, i_k + e_w * self.dt, i_k)
        u = xp.minimum(xp.maximum(u_raw, -self.u_limit), self.u_limit)
        e_dot = w - ref.zd_dot
        signals = {
            "s": e_dot - self.kp_depth * e_p,
            "s_nom": e_dot - self.lam0 * e_p,
            "integral": xp.copy(i_k),  # in the order of the C signals (fsmc_signal_t)
            "w_d": w_d,
            "u_ff": u_ff,
        }
        return reject(u, signals, rejected, zero=())
