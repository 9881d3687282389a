"""Sliding mode depth controller, Eq. (12) of the paper, on a nominal model kept apart from the plant.

``u = c_hat w|w| + d_hat + m_hat (zd_ddot - σ lam e_dot) - σ k sw(s/φ)`` with ``e = σ (z - z_d)``. For
``σ = +1`` this is Eq. (12) (the paper writes ``ż`` for ``ė``, identical for a set point). The fuzzy-tuned
variant (``fuzzysmc.control.fuzzy_smc``) overrides how ``lam``, ``gamma`` and ``k`` are chosen.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.control.base import BoolArray, ErrorConvention, error_sign, finite_inputs, reject
from fuzzysmc.control.surface import Switching, switch
from fuzzysmc.reference import RefSample
from fuzzysmc.xp import namespace

FloatArray = NDArray[np.float64]

__all__ = ["SMC", "NominalModel", "OffsetRemoval"]


@dataclass(frozen=True, slots=True)
class NominalModel:
    """What the controller believes of the vehicle.

    Parameters
    ----------
    mass
        Nominal mass plus added mass ``m_hat`` (kg).
    damping
        Nominal quadratic damping ``c_hat`` (kg/m).
    disturbance
        Constant disturbance estimate ``d_hat`` (N); the paper's Eq. (12) cancels ``d`` itself, which no
        real controller knows, so the default estimate is 0.
    linear_damping
        Nominal linear damping ``d_l_hat`` (N s/m) of the general heave model; 0: the paper's.
    net_weight
        Nominal net weight ``W - B`` (N, positive sinks), ``net_weight_hat``; 0: the paper's.
    """

    mass: float = 50.0  # kg
    damping: float = 250.0  # kg/m
    disturbance: float = 0.0  # N
    linear_damping: float = 0.0  # N s/m
    net_weight: float = 0.0  # N

    def force(self, w: FloatArray) -> FloatArray:
        """The hull force the model says holds heave speed ``w`` (N): ``c_hat w|w|``, then
        ``+ d_l_hat w`` and ``- net_weight_hat`` when those are non-zero (skipped when 0, so the
        paper's ``c_hat w|w|`` is unchanged bit for bit; C ``fsmc_model_force``)."""
        f: FloatArray = self.damping * w * abs(w)  # builtin abs: arrays and floats
        if self.linear_damping != 0.0:
            f = f + self.linear_damping * w
        if self.net_weight != 0.0:
            f = f - self.net_weight
        return f


@dataclass(frozen=True, slots=True)
class OffsetRemoval:
    """Offset removal of the sliding-mode laws: a conditional integrator of ``s`` inside the
    boundary layer, fed forward as a bias estimate ``b`` (N) added to the equivalent control.

    ``u = u_eq + b + u_sw``; after an accepted step with ``|s| < φ``,
    ``b <- clamp(b - σ rate dt s, bias_min, bias_max)`` (forward Euler), else ``b`` is kept. Inside
    the layer the saturated law is linear, so ``b`` converges to the force the nominal model
    misses (a net weight ``W - B`` off its estimate, a dead-band edge, a steady disturbance) and
    ``s -> 0``, i.e. ``e -> 0``; outside it (a transit, a saturated thruster) nothing is
    integrated, and the clamp to the thrusters' own, possibly asymmetric, range keeps ``b`` from
    winding up against them (``docs/assumptions.md``, "Offset removal").

    Parameters
    ----------
    rate
        Integration gain ``ρ`` (N/m: N/s of bias per m/s of ``s``), > 0.
    bias_min, bias_max
        Range of ``b`` (N), e.g. ``-T_up`` and ``T_down``; ``bias_min <= initial <= bias_max``.
    initial
        ``b`` at the start of a run (N).
    """

    rate: float = 1.0  # N/m
    bias_min: float = -float("inf")  # N
    bias_max: float = float("inf")  # N
    initial: float = 0.0  # N

    def __post_init__(self) -> None:
        if not (math.isfinite(self.rate) and self.rate > 0.0):
            raise ValueError(f"OffsetRemoval.rate must be finite and > 0, got {self.rate!r}")
        if not (math.isfinite(self.initial) and self.bias_min <= self.initial <= self.bias_max):
            raise ValueError(
                "OffsetRemoval: need bias_min <= initial <= bias_max (finite initial), got "
                f"{self.bias_min!r} <= {self.initial!r} <= {self.bias_max!r}"
            )


class SMC:
    """Conventional sliding mode controller (constant ``lam``, ``k``; ``gamma = 0``).

    Parameters
    ----------
    nominal
        The nominal model used by the equivalent control.
    lam
        Slope ``λ`` of the sliding line (1/s).
    k
        Hitting gain ``K`` (N).
    phi
        Boundary-layer thickness ``φ`` (m/s).
    switching
        ``"sat"`` (Eq. 6 corrected), ``"sign"`` (Eq. 5) or ``"tanh"``.
    error
        Error convention: ``"z_minus_zd"`` (``e = z - z_d``) or ``"zd_minus_z"``.
    offset, dt
        Offset removal (:class:`OffsetRemoval`; ``None``: off, the paper's law) and the control
        period it integrates over (s).

    Examples
    --------
    >>> import numpy as np
    >>> from fuzzysmc.reference import RefSample
    >>> ctrl = SMC(NominalModel(), lam=0.2, k=20.0, phi=0.01)
    >>> ctrl.reset(1)
    >>> z = np.zeros(1); w = np.zeros(1)
    >>> u, sig = ctrl.step(0.0, z, w, RefSample(np.full(1, 10.0), np.zeros(1), np.zeros(1)))
    >>> float(u[0]), float(sig["s"][0])
    (20.0, -2.0)
    """

    #: ``step`` also takes floats for one run (:mod:`fuzzysmc.control.base`).
    accepts_floats = True

    def __init__(
        self,
        nominal: NominalModel,
        lam: float = 0.2,
        k: float = 20.0,
        phi: float = 0.01,
        switching: Switching = "sat",
        error: ErrorConvention = "z_minus_zd",
        offset: OffsetRemoval | None = None,
        dt: float = 0.01,
    ) -> None:
        for name, value in (("lam", lam), ("k", k), ("phi", phi), ("dt", dt)):
            if not np.isfinite(value) or value <= 0.0:
                raise ValueError(f"{name} must be finite and > 0, got {value!r}")
        self.nominal = nominal
        self.lam0 = float(lam)
        self.k0 = float(k)
        self.phi = float(phi)
        self.switching: Switching = switching
        self.error: ErrorConvention = error
        self.sigma = error_sign(error)
        switch(np.zeros(1), switching)  # validates the switching kind
        self.offset = offset
        self.dt = float(dt)
        self._bias_gain = offset.rate * self.dt if offset is not None else 0.0  # N/(m/s)
        self._bias: FloatArray = np.zeros(0)
        self._n = 0

    def reset(self, n_runs: int, *, floats: bool = False) -> None:
        """Prepare for ``n_runs`` parallel runs (``floats=True``: one run, stepped on floats)."""
        self._n = n_runs
        if self.offset is not None:
            b0 = self.offset.initial
            self._bias = b0 if floats else np.full(n_runs, b0)  # type: ignore[assignment]

    # Hooks for the fuzzy-tuned variant -------------------------------------------------------------
    def _slope(self, e: FloatArray, e_dot: FloatArray) -> FloatArray:
        return namespace(e).full_like(e, self.lam0)  # type: ignore[no-any-return]

    def _intercept(self, e: FloatArray, e_dot: FloatArray) -> FloatArray:
        return namespace(e).full_like(e, 0.0)  # type: ignore[no-any-return]

    def _gain(self, s: FloatArray) -> FloatArray:
        return namespace(s).full_like(s, self.k0)  # type: ignore[no-any-return]

    def _commit(self, accepted: BoolArray) -> None:
        """Called once per step with the runs whose step was accepted (finite inputs and command)."""

    # -----------------------------------------------------------------------------------------------
    def step(
        self, t: float, z: FloatArray, w: FloatArray, ref: RefSample
    ) -> tuple[FloatArray, dict[str, FloatArray]]:
        """Thrust command (N) and signals, following the contract of ``docs/architecture.md``.

        A step with a non-finite input or command is rejected ("Non-finite values"): ``u = 0``,
        ``u_eq = u_sw = 0``, the other signals NaN, ``nonfinite = 1``, no state change.
        """
        z, w, ref, bad = finite_inputs(t, z, w, ref)
        sg = self.sigma
        e = sg * (z - ref.z_d)
        e_dot = sg * (w - ref.zd_dot)
        lam = self._slope(e, e_dot)
        gamma = self._intercept(e, e_dot)
        s = e_dot + lam * e + gamma
        s_nom = e_dot + self.lam0 * e
        k = self._gain(s)
        nm = self.nominal
        u_eq = nm.force(w) + nm.disturbance + nm.mass * (ref.zd_ddot - sg * lam * e_dot)
        off = self.offset
        if off is not None:
            u_eq = u_eq + self._bias
        u_sw = -sg * k * switch(s / self.phi, self.switching)
        u = u_eq + u_sw
        xp = namespace(u)
        rejected = bad | xp.not_(xp.isfinite(u))
        self._commit(xp.not_(rejected))
        if off is not None:  # the conditional integrator: accepted steps inside the layer
            b = self._bias
            moved = xp.minimum(xp.maximum(b - sg * self._bias_gain * s, off.bias_min), off.bias_max)
            inside = xp.not_(rejected) & (abs(s) < self.phi)
            self._bias = xp.where(inside, moved, b)
        signals = {
            "s": s,
            "s_nom": s_nom,
            "lam": lam,
            "gamma": gamma,
            "k": k,
            "u_eq": u_eq,
            "u_sw": u_sw,
        }
        return reject(u, signals, rejected)
