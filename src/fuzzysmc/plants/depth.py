"""Heave (depth) dynamics of an AUV, Eq. (11) of the paper with quadratic damping.

``m(t) w' = u - c(t) w|w| - d(t)``, ``z' = w``; depth ``z`` (m, positive down), heave velocity ``w``
(m/s), thrust ``u`` (N, positive down), disturbance ``d`` (N). The paper's Eq. (11) writes linear damping
``c z'`` but calls ``c = 0.5 C_D ρ A`` the quadratic damping coefficient and cancels ``c z'|z'|`` in
Eq. (12); we follow the text and Eq. (12) (see ``docs/assumptions.md``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

__all__ = ["DepthPlant"]


@dataclass(frozen=True, slots=True)
class DepthPlant:
    """True plant parameters (the controller keeps its own nominal model).

    Parameters
    ----------
    mass
        Rigid-body plus added mass ``m0`` (kg).
    damping
        Quadratic heave damping ``c0`` (kg/m).
    mass_amplitude, mass_period
        Optional time variation ``m(t) = m0 (1 + a sin(2π t / T))`` (Assumption 1); ``a`` is relative.
    damping_amplitude, damping_period
        Same for ``c(t)`` (Assumption 2).
    z0, w0
        Initial depth (m) and heave velocity (m/s).
    depth_limit
        A run whose ``|z|`` exceeds this (m) is stopped and flagged ``diverged``.
    """

    mass: float = 50.0  # kg, paper Section 5
    damping: float = 250.0  # kg/m, paper Section 5
    mass_amplitude: float = 0.0
    mass_period: float = 20.0  # s
    damping_amplitude: float = 0.0
    damping_period: float = 20.0  # s
    z0: float = 0.0  # m
    w0: float = 0.0  # m/s
    depth_limit: float = 1.0e4  # m

    @property
    def mass_bounds(self) -> tuple[float, float]:
        """``(m_min, m_max)`` reached by the profile (kg), Assumption 1."""
        a = abs(self.mass_amplitude)
        return self.mass * (1.0 - a), self.mass * (1.0 + a)

    @property
    def damping_bounds(self) -> tuple[float, float]:
        """``(c_min, c_max)`` reached by the profile (kg/m), Assumption 2."""
        a = abs(self.damping_amplitude)
        return self.damping * (1.0 - a), self.damping * (1.0 + a)


def mass_at(mass: FloatArray, amp: FloatArray, period: FloatArray, t: float) -> FloatArray:
    """``m(t)`` (kg) for arrays of per-run parameters."""
    if not np.any(amp):
        return mass
    out: FloatArray = mass * (1.0 + amp * np.sin(2.0 * np.pi * t / period))
    return out


def heave_acceleration(
    w: FloatArray, u: FloatArray, d: FloatArray, mass: FloatArray, damping: FloatArray
) -> FloatArray:
    """``w' = (u - c w|w| - d) / m`` (m/s²)."""
    out: FloatArray = (u - damping * w * np.abs(w) - d) / mass
    return out
