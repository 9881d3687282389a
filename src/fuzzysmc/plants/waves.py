"""Wave-induced heave force on a submerged vehicle, from a JONSWAP or Pierson–Moskowitz sea spectrum.

Sea surface (long-crested, deep water): the elevation spectrum ``S(ω)`` (m² s/rad) of significant height
``Hs`` and peak period ``Tp`` (``ω_p = 2π/Tp``) is, after DNV-RP-C205 (2010), Sections 3.5.1–3.5.5,

    S_PM(ω) = (5/16) Hs² ω_p⁴ ω⁻⁵ exp(-(5/4)(ω_p/ω)⁴)                         (Pierson–Moskowitz)
    S_J(ω)  = (1 - 0.287 ln γ) S_PM(ω) γ^exp(-(ω - ω_p)² / (2 σ² ω_p²)),       (JONSWAP)
              σ = 0.07 for ω <= ω_p, 0.09 above.

It is represented by ``N`` harmonic components at the midpoints ``ω_i = ω_lo + (i + 1/2) Δω`` of ``N``
equal bins over ``[ω_lo, ω_hi] = [band_low ω_p, band_high ω_p]`` (``Δω = (ω_hi - ω_lo)/N``), with
amplitude ``a_i = sqrt(2 S(ω_i) Δω)`` and a phase ``ε_i = 2π U_i``, ``U_i`` uniform on ``[0, 1)`` from
``numpy.random.default_rng([seed, 3])``. The record repeats after ``2π/Δω`` seconds.

Force model (Froude–Krylov with diffraction, the inertia term of Morison's equation; Faltinsen, *Sea
Loads on Ships and Offshore Structures*, 1990, Ch. 2 and 7): for a body much smaller than the wavelength,
the vertical force is ``G`` times the undisturbed vertical fluid acceleration at the body, ``G = (1 + C_a)
ρ V`` the *wave inertia mass* (kg). Deep-water linear waves (``k_i = ω_i²/g``) at depth ``z`` give

    F_wave(t, z) = Σ_i  G ω_i² a_i exp(-k_i max(z, 0)) cos(ω_i t + ε_i)       (N)

which enters the plant as part of ``d``. The overall sign is immaterial (the phases are uniform). For a
neutrally buoyant vehicle ``m = ρV + m_a`` and ``G = m``: the free vehicle then follows the water's
vertical motion. The default ``G = 50 kg`` is the paper's vehicle mass.

The wave orbital *velocity* is not added to the drag term and the body is taken as a point at the depth
``z``: both are fine while the vehicle is small against the wavelength (``2π g/ω_hi²`` = 11 m at
``band_high ω_p`` for ``Tp = 8 s``) and deeper than about its own size.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

__all__ = [
    "WAVE_STREAM",
    "SpectrumKind",
    "WaveComponents",
    "Waves",
    "force_spectrum",
    "wave_spectrum",
]

SpectrumKind = Literal["jonswap", "pierson_moskowitz"]

#: ``default_rng([seed, WAVE_STREAM])`` draws the component phases of a run.
WAVE_STREAM = 3

GRAVITY = 9.81  # m/s²


def wave_spectrum(
    omega: FloatArray, hs: float, tp: float, kind: SpectrumKind = "jonswap", gamma: float = 3.3
) -> FloatArray:
    """Sea-surface elevation spectrum ``S(ω)`` (m² s/rad) at angular frequencies ``omega`` (rad/s).

    Parameters
    ----------
    omega
        Angular frequencies (rad/s), > 0.
    hs
        Significant wave height ``Hs = 4 sqrt(m0)`` (m).
    tp
        Peak period (s).
    kind
        ``"jonswap"`` or ``"pierson_moskowitz"`` (DNV-RP-C205, 3.5.1–3.5.5).
    gamma
        JONSWAP peak-enhancement factor (DNV-RP-C205: 1 <= γ <= 7; 3.3 is the mean North-Sea value).

    Examples
    --------
    >>> import numpy as np
    >>> w = np.linspace(0.2, 6.0, 20001)
    >>> m0 = float(np.sum(wave_spectrum(w, 2.0, 8.0)) * (w[1] - w[0]))
    >>> round(4.0 * m0 ** 0.5, 2)  # Hs = 4 sqrt(m0)
    2.0
    """
    om = np.asarray(omega, dtype=np.float64)
    wp = 2.0 * math.pi / tp
    s_pm: FloatArray = 0.3125 * hs * hs * wp**4 * om**-5.0 * np.exp(-1.25 * (wp / om) ** 4)
    if kind == "pierson_moskowitz":
        return s_pm
    if kind != "jonswap":
        raise ValueError(f"spectrum must be 'jonswap' or 'pierson_moskowitz', not {kind!r}")
    sigma = np.where(om <= wp, 0.07, 0.09)
    peak = gamma ** np.exp(-0.5 * ((om - wp) / (sigma * wp)) ** 2)
    out: FloatArray = (1.0 - 0.287 * math.log(gamma)) * s_pm * peak
    return out


def force_spectrum(omega: FloatArray, waves: Waves, depth: float) -> FloatArray:
    """One-sided spectrum of ``F_wave`` at a fixed depth (N² s/rad): ``G² ω⁴ e^{-2kz} S(ω)``."""
    om = np.asarray(omega, dtype=np.float64)
    k = om * om / waves.gravity
    s = wave_spectrum(om, waves.hs, waves.tp, waves.spectrum, waves.gamma)
    out: FloatArray = waves.inertia_mass**2 * om**4 * np.exp(-2.0 * k * max(depth, 0.0)) * s
    return out


@dataclass(frozen=True, slots=True)
class WaveComponents:
    """The harmonic components of one run: ``F = Σ amp_i e^{-k_i z⁺} cos(omega_i t + phase_i)``.

    All arrays have shape ``(N,)``: ``omega`` (rad/s), ``k`` (1/m), ``amp`` (N, ``G ω_i² a_i``),
    ``phase`` (rad).
    """

    omega: FloatArray
    k: FloatArray
    amp: FloatArray
    phase: FloatArray

    def force(self, t: float | FloatArray, z: float | FloatArray) -> FloatArray:
        """``F_wave`` (N) at time(s) ``t`` (s) and depth(s) ``z`` (m, broadcast together).

        The components are summed sequentially in index order (as the simulator and the C
        runtime do).
        """
        tt = np.asarray(t, dtype=np.float64)[..., None]
        zz = np.maximum(np.asarray(z, dtype=np.float64), 0.0)[..., None]
        terms = self.amp * np.exp(-self.k * zz) * np.cos(self.omega * tt + self.phase)
        out: FloatArray = np.cumsum(terms, axis=-1)[..., -1]
        return out

    @property
    def surface_std(self) -> float:
        """Standard deviation of ``F_wave`` at ``z = 0`` (N): ``sqrt(Σ amp_i² / 2)``."""
        return float(np.sqrt(0.5 * np.sum(self.amp * self.amp)))


@dataclass(frozen=True, slots=True)
class Waves:
    """A sea state and the vehicle's wave inertia mass.

    Parameters
    ----------
    hs
        Significant wave height (m); the default 1 m is the upper end of sea state 3.
    tp
        Peak period (s).
    spectrum
        ``"jonswap"`` (developing sea) or ``"pierson_moskowitz"`` (fully developed sea).
    gamma
        JONSWAP peak-enhancement factor (ignored by Pierson–Moskowitz).
    n_components
        Number of harmonic components ``N``.
    band_low, band_high
        The discretised band ``[band_low ω_p, band_high ω_p]``. Below ``0.5 ω_p`` the spectrum holds
        < 1e-8 of the elevation variance; above ``3 ω_p`` 1.0 % (JONSWAP, γ = 3.3) or 1.5 %
        (Pierson–Moskowitz), and, near the surface, a slowly decaying force tail (``∝ ω⁻¹``) that the
        point-body model would overstate anyway.
    inertia_mass
        ``G = (1 + C_a) ρ V`` (kg), the force per unit vertical fluid acceleration.
    gravity
        ``g`` (m/s²) of the dispersion relation ``k = ω²/g``.
    """

    hs: float = 1.0  # m
    tp: float = 8.0  # s
    spectrum: SpectrumKind = "jonswap"
    gamma: float = 3.3
    n_components: int = 64
    band_low: float = 0.5  # × ω_p
    band_high: float = 3.0  # × ω_p
    inertia_mass: float = 50.0  # kg
    gravity: float = GRAVITY  # m/s²

    @property
    def omega_peak(self) -> float:
        """``ω_p = 2π/Tp`` (rad/s)."""
        return 2.0 * math.pi / self.tp

    def frequencies(self) -> tuple[FloatArray, float]:
        """Bin midpoints ``ω_i`` (rad/s) and bin width ``Δω`` (rad/s)."""
        wp = self.omega_peak
        lo, hi = self.band_low * wp, self.band_high * wp
        d_omega = (hi - lo) / self.n_components
        omega = lo + (np.arange(self.n_components, dtype=np.float64) + 0.5) * d_omega
        return omega, d_omega

    @property
    def repeat_period(self) -> float:
        """The record repeats after ``2π/Δω`` (s)."""
        return 2.0 * math.pi / self.frequencies()[1]

    def components(self, seed: int) -> WaveComponents:
        """The components of the run with ``seed`` (phases from ``default_rng([seed, 3])``)."""
        omega, d_omega = self.frequencies()
        s = wave_spectrum(omega, self.hs, self.tp, self.spectrum, self.gamma)
        a = np.sqrt(2.0 * s * d_omega)  # m, component amplitude
        rng = np.random.default_rng([seed, WAVE_STREAM])
        phase = 2.0 * math.pi * rng.random(self.n_components)
        return WaveComponents(
            omega=omega,
            k=omega * omega / self.gravity,
            amp=self.inertia_mass * omega * omega * a,
            phase=phase,
        )
