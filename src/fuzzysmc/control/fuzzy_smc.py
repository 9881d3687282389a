"""Fuzzy-tuned sliding mode control: the paper's rotating (λ), shifting (γ) surface and adapted gain K.

Any subset of the three tuners may be given; with none, the controller is the conventional SMC.

* slope tuner (Table 1): ``lam = FIS(e, e_dot)``, Section 3;
* intercept tuner (Table 2): ``gamma = gate * FIS(e, e_dot)``; the paper updates the intercept "only when
  the initial condition of the system is located in the first and third quadrants". ``gating`` selects
  the reading: ``"current"`` (the present state ``e e_dot > 0``), ``"initial"`` (the state of the first
  accepted step, i.e. the first with finite inputs and command, fixed for the run) or ``"always"``;
* gain tuner (Section 4 rules): ``k = FIS(s)``.

Time derivatives of the tuned ``lam`` and ``gamma`` are not fed forward (the paper's proofs treat them as
constants; ``docs/assumptions.md``).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.control.base import BoolArray, ErrorConvention
from fuzzysmc.control.smc import SMC, NominalModel, OffsetRemoval
from fuzzysmc.control.surface import Switching
from fuzzysmc.fuzzy import FuzzySystem
from fuzzysmc.fuzzy.scalar import ScalarFIS
from fuzzysmc.xp import namespace

FloatArray = NDArray[np.float64]

__all__ = ["FuzzyTunedSMC", "Gating"]

Gating = Literal["current", "initial", "always"]


class FuzzyTunedSMC(SMC):
    """SMC whose slope, intercept and hitting gain are chosen by fuzzy inference systems.

    Parameters
    ----------
    nominal, lam, k, phi, switching, error
        As for :class:`~fuzzysmc.control.smc.SMC`; ``lam`` and ``k`` are the values used when the
        respective tuner is absent, and ``lam`` defines the fixed nominal surface ``s_nom``.
    slope
        FIS with inputs ``e`` (m), ``e_dot`` (m/s) and an output in 1/s, or ``None``.
    intercept
        FIS with inputs ``e``, ``e_dot`` and an output in m/s, or ``None``.
    gain
        FIS with input ``s`` (m/s) and an output in N, or ``None``.
    gating
        When the intercept tuner acts (see module docstring).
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
        *,
        slope: FuzzySystem | None = None,
        intercept: FuzzySystem | None = None,
        gain: FuzzySystem | None = None,
        gating: Gating = "current",
        offset: OffsetRemoval | None = None,
        dt: float = 0.01,
    ) -> None:
        super().__init__(
            nominal,
            lam=lam,
            k=k,
            phi=phi,
            switching=switching,
            error=error,
            offset=offset,
            dt=dt,
        )
        if gating not in ("current", "initial", "always"):
            raise ValueError(f"gating must be 'current', 'initial' or 'always', not {gating!r}")
        self.slope = slope
        self.intercept = intercept
        self.gain = gain
        self.gating: Gating = gating
        self._initial_gate = np.zeros(0)  # the latched gate (0.0/1.0) of each run
        self._latched = np.zeros(0, dtype=bool)  # the gate has latched (an accepted step)
        self._quadrant = np.zeros(0)  # this step's e*e_dot > 0, latched by _commit
        self._fs: ScalarFIS | None = None  # the tuners' float evaluators (reset)
        self._fi: ScalarFIS | None = None
        self._fg: ScalarFIS | None = None

    @property
    def tuners(self) -> tuple[str, ...]:
        """Names of the active tuners, in the order slope, intercept, gain."""
        names = ("slope", "intercept", "gain")
        systems = (self.slope, self.intercept, self.gain)
        return tuple(n for n, s in zip(names, systems, strict=True) if s is not None)

    def reset(self, n_runs: int, *, floats: bool = False) -> None:
        """Prepare for ``n_runs`` parallel runs (one run on floats with ``floats=True``) and forget
        the initial-quadrant gate."""
        super().reset(n_runs, floats=floats)
        self._fs = self.slope.scalar_function("e", "e_dot") if self.slope else None
        self._fi = self.intercept.scalar_function("e", "e_dot") if self.intercept else None
        self._fg = self.gain.scalar_function("s") if self.gain else None
        if floats:
            self._initial_gate, self._latched, self._quadrant = 0.0, False, 0.0  # type: ignore[assignment]
            return
        self._initial_gate = np.zeros(n_runs)
        self._latched = np.zeros(n_runs, dtype=bool)

    def _slope(self, e: FloatArray, e_dot: FloatArray) -> FloatArray:
        if self.slope is None:
            return super()._slope(e, e_dot)
        if isinstance(e, float) and self._fs is not None:  # one run on floats
            return self._fs(e, e_dot)
        return self.slope.evaluate_array(e=e, e_dot=e_dot)

    def _intercept(self, e: FloatArray, e_dot: FloatArray) -> FloatArray:
        if self.intercept is None:
            return super()._intercept(e, e_dot)
        xp = namespace(e)
        quadrant13 = xp.flag(e * e_dot > 0.0)
        if self.gating == "current":
            gate = quadrant13
        elif self.gating == "initial":
            # the first accepted step's quadrant, for the whole run ("Non-finite values")
            gate = xp.where(self._latched, self._initial_gate, quadrant13)
            self._quadrant = quadrant13
        else:
            gate = xp.full_like(e, 1.0)
        if isinstance(e, float) and self._fi is not None:  # one run on floats
            return gate * self._fi(e, e_dot)
        out: FloatArray = gate * self.intercept.evaluate_array(e=e, e_dot=e_dot)
        return out

    def _commit(self, accepted: BoolArray) -> None:
        if self.intercept is None or self.gating != "initial":
            return
        xp = namespace(self._quadrant)
        new = accepted & xp.not_(self._latched)
        if xp.any(new):
            self._initial_gate = xp.where(new, self._quadrant, self._initial_gate)
            self._latched = self._latched | new

    def _gain(self, s: FloatArray) -> FloatArray:
        if self.gain is None:
            return super()._gain(s)
        if isinstance(s, float) and self._fg is not None:  # one run on floats
            return self._fg(s)
        return self.gain.evaluate_array(s=s)
