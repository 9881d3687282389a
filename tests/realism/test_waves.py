"""Wave force: the sea spectra, and the force's PSD against its target ``G² ω⁴ e^{-2kz} S(ω)``.

Tolerances. The force is a finite sum of harmonic lines at the bin midpoints ``ω_i`` (spacing ``Δω``).
A Welch estimate with a Hann window at resolution ``Δω/4`` (segments of 4 repeat periods) puts each
line's main lobe (±2 resolution bins = ±Δω/2) inside its own bin of the discretisation, so only the
window's side lobes (−31 dB, < 0.1 % of a line's power) cross the edges of bands built from whole bins.
What remains is the midpoint rule of the discretisation itself, ``O(Δω² S''/24)``: 1.3 % in the lowest
band, on the steep ``exp(-1.25 (ω_p/ω)⁴)`` flank, < 0.2 % elsewhere (measured). The band powers are
asserted within 5 % (bands holding >= 1 % of the variance), the variance within 1 % (it is exact for
the lines up to cross terms that vanish over whole repeat periods).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzysmc.plants.waves import Waves, force_spectrum, wave_spectrum


def welch(x: np.ndarray, fs: float, nseg: int) -> tuple[np.ndarray, np.ndarray]:
    """One-sided PSD (units² s/rad) at angular frequencies (rad/s): Hann window, 50 % overlap."""
    step = nseg // 2
    win = np.hanning(nseg)
    scale = float(np.sum(win * win))
    segs = [x[i : i + nseg] for i in range(0, x.size - nseg + 1, step)]
    power = np.mean([np.abs(np.fft.rfft((s - s.mean()) * win)) ** 2 for s in segs], axis=0)
    freq = np.fft.rfftfreq(nseg, 1.0 / fs)
    psd_hz = 2.0 * power / (fs * scale)
    return 2.0 * np.pi * freq, psd_hz / (2.0 * np.pi)


@pytest.mark.parametrize("kind", ["jonswap", "pierson_moskowitz"])
def test_spectrum_gives_its_significant_height_and_peak(kind: str) -> None:
    om = np.linspace(0.05, 20.0, 400001)
    s = wave_spectrum(om, 2.0, 8.0, kind)  # type: ignore[arg-type]
    m0 = float(np.sum(s) * (om[1] - om[0]))
    assert 4.0 * math.sqrt(m0) == pytest.approx(2.0, rel=2e-3)  # Hs = 4 sqrt(m0)
    assert om[int(np.argmax(s))] == pytest.approx(2.0 * math.pi / 8.0, rel=1e-3)


@pytest.mark.parametrize("kind", ["jonswap", "pierson_moskowitz"])
@pytest.mark.parametrize("depth", [0.0, 5.0])
def test_force_psd_matches_target(kind: str, depth: float) -> None:
    wv = Waves(hs=2.0, tp=8.0, spectrum=kind)  # type: ignore[arg-type]
    fs = 4.0  # Hz, 8x the highest line (3 ω_p = 2.36 rad/s = 0.375 Hz)
    t_rep = wv.repeat_period
    t = np.arange(0.0, 16.0 * t_rep, 1.0 / fs)
    omega_i, d_om = wv.frequencies()
    lo, hi = omega_i[0] - 0.5 * d_om, omega_i[-1] + 0.5 * d_om
    fine = np.linspace(lo, hi, 40001)
    target = force_spectrum(fine, wv, depth)
    d_fine = fine[1] - fine[0]
    total = float(np.sum(target) * d_fine)
    edges = np.linspace(lo, hi, 9)  # 8 bands of 8 lines each
    for seed in (1, 2):
        x = wv.components(seed).force(t, depth)
        assert float(np.var(x)) == pytest.approx(total, rel=0.01)
        om, psd = welch(x, fs, int(round(4.0 * t_rep * fs)))
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            want = float(np.sum(target[(fine >= a) & (fine < b)]) * d_fine)
            if want < 0.01 * total:
                continue
            got = float(np.sum(psd[(om >= a) & (om < b)]) * (om[1] - om[0]))
            assert got == pytest.approx(want, rel=0.05), (seed, a, b)


def test_force_decays_with_depth_like_each_component() -> None:
    wv = Waves()
    c = wv.components(5)
    t = np.arange(0.0, wv.repeat_period, 0.25)
    for z in (2.0, 10.0, 30.0):
        std = float(np.std(c.force(t, z)))
        expect = math.sqrt(0.5 * float(np.sum((c.amp * np.exp(-c.k * z)) ** 2)))
        assert std == pytest.approx(expect, rel=0.01)
    # the dominant decay rate is the peak wavenumber's: ratio between 10 and 20 m ≈ e^{-k_p 10}
    s10, s20 = (float(np.std(c.force(t, z))) for z in (10.0, 20.0))
    k_p = wv.omega_peak**2 / wv.gravity
    assert s20 / s10 == pytest.approx(math.exp(-k_p * 10.0), rel=0.25)
    # above the surface the force stays at its surface value
    np.testing.assert_array_equal(c.force(t, -1.0), c.force(t, 0.0))


def test_phases_come_from_stream_3_of_the_seed() -> None:
    wv = Waves(n_components=8)
    a, b = wv.components(1), wv.components(1)
    np.testing.assert_array_equal(a.phase, b.phase)
    expect = 2.0 * np.pi * np.random.default_rng([1, 3]).random(8)
    np.testing.assert_array_equal(a.phase, expect)
    assert not np.array_equal(a.phase, wv.components(2).phase)


def test_force_amplitude_is_inertia_mass_times_fluid_acceleration() -> None:
    wv = Waves(n_components=4, inertia_mass=80.0)
    c = wv.components(0)
    omega, d_om = wv.frequencies()
    a = np.sqrt(2.0 * wave_spectrum(omega, wv.hs, wv.tp, wv.spectrum, wv.gamma) * d_om)
    np.testing.assert_allclose(c.amp, 80.0 * omega**2 * a, rtol=1e-14)
    np.testing.assert_allclose(c.k, omega**2 / 9.81, rtol=1e-14)
