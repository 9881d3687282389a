"""Per-batch arrays of the realism extensions: sensor, thruster curve, waves, current, payload drop.

:func:`fuzzysmc.simulate.simulate_runs` builds one :class:`RealismBatch` for its runs. Everything random
is drawn here, in Python, once per run and from its own stream of the run's seed
(``default_rng([seed, s])``: ``s = 1`` sensor noise, ``2`` current, ``3`` wave phases; stream 0, i.e.
``default_rng(seed)``, stays the disturbance noise). The C backend receives these arrays, as it receives
the disturbance noise, so both backends see the same random numbers. With none of the extensions
configured every method returns its input unchanged and the simulation is bit-identical to the model
without them.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.plants.actuator import allocate_through_curve, apply_deadband, apply_thrust_map
from fuzzysmc.plants.depth import Held
from fuzzysmc.plants.sensors import DepthSensor, quantise
from fuzzysmc.runspec import RunSpec, Timing
from fuzzysmc.xp import ARRAYS, FLOATS

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

__all__ = ["IDEAL_SENSOR", "RealismBatch", "Reading", "substep_hold"]

#: The sensor of a run that has an estimator but no ``[sensor]``: every control period, exact.
IDEAL_SENSOR = DepthSensor(rate=float("nan"), noise_std=0.0, bias=0.0, quantisation=0.0)


def substep_hold(hold: float, h: float, what: str) -> int:
    """Integration sub-steps per sample of a held process; ``ValueError`` unless a multiple of ``h``."""
    ratio = hold / h
    n = int(round(ratio))
    if n < 1 or abs(ratio - n) > 1e-9 * max(1.0, ratio):
        raise ValueError(
            f"{what} = {hold!r} s must be a positive multiple of the integration step "
            f"dt/substeps = {h!r} s"
        )
    return n


class Reading(NamedTuple):
    """The sensor at one control step: the held reading ``y`` (m) and where it is a new sample."""

    y: FloatArray
    fresh: BoolArray


class RealismBatch:
    """The realism arrays of a batch of runs (see the module docstring).

    Parameters
    ----------
    runs
        The batch.
    timing
        Its time grid.
    with_estimator
        Whether an estimator runs (then every run has a sensor, ideal unless configured).

    Raises
    ------
    ValueError
        A run has a sensor but no estimator runs, or a rate or hold period does not fit the grid.
    """

    def __init__(self, runs: Sequence[RunSpec], timing: Timing, *, with_estimator: bool) -> None:
        n = len(runs)
        self.n_runs = n
        self.xp: Any = ARRAYS  # FLOATS after use_floats()
        self.rows = np.arange(n)
        n_steps, sub, h = timing.n_steps, timing.substeps, timing.h
        n_sub = n_steps * sub

        # Sensor -------------------------------------------------------------------------------------
        self.with_sensor = with_estimator
        self.any_delay = False
        if not with_estimator:
            for i, r in enumerate(runs):
                if r.sensor is not None:
                    raise ValueError(
                        f"run {i} has a sensor but no estimator was given: the controller would "
                        "never see the measurement (give an estimator, e.g. KalmanCA)"
                    )
        if with_estimator:
            sensors = [r.sensor or IDEAL_SENSOR for r in runs]
            self.decimation = np.array([s.decimation(timing.dt) for s in sensors], dtype=np.int64)
            noise = [
                s.draw_noise(r.seed, s.n_samples(n_steps, timing.dt))
                for s, r in zip(sensors, runs, strict=True)
            ]
            width = max(1, max(len(a) for a in noise))
            self.sensor_noise = np.zeros((n, width))
            for i, a in enumerate(noise):
                self.sensor_noise[i, : len(a)] = a
            self.sensor_bias = np.array([s.bias for s in sensors], dtype=np.float64)
            self.sensor_q = np.array([s.quantisation for s in sensors], dtype=np.float64)
            self.delay = np.array([s.delay_steps(timing.dt) for s in sensors], dtype=np.int64)
            self.any_delay = bool(np.any(self.delay > 0))
            if self.any_delay:  # the delay line: step m's held reading at [m % cap]
                self._cap = int(np.max(self.delay)) + 1
                self._line = np.zeros((self._cap, n))

        # Thruster curve ------------------------------------------------------------------------------
        self.deadband = np.array([r.actuator.deadband for r in runs], dtype=np.float64)
        maps = [r.actuator.thrust_map for r in runs]
        self.map_groups: list[tuple[tuple[tuple[float, float], ...], NDArray[np.int64]]] = []
        for table in dict.fromkeys(m for m in maps if m is not None):
            idx = np.array([i for i, m in enumerate(maps) if m == table], dtype=np.int64)
            self.map_groups.append((table, idx))
        acts = [r.actuator for r in runs]
        self.curve_runs = np.array([i for i, a in enumerate(acts) if a.curve != "none"], np.int64)
        self.n_steps = n_steps
        if self.curve_runs.size:
            names = {acts[i].curve for i in self.curve_runs}
            if len(names) > 1:
                raise ValueError(
                    f"the runs of one batch use one thruster curve, got {sorted(names)}"
                )
            on = [acts[i] for i in self.curve_runs]
            self.curve = on[0].thruster_curve
            self.curve_count = np.array([float(a.thrusters) for a in on])
            self.curve_v0 = np.array([a.supply_voltage for a in on])
            self.curve_v1 = np.array([a.voltage_end() for a in on])
            self.curve_va = np.array([a.allocation_voltage for a in on])
            self.curve_blend = np.array([a.curve_blend for a in on])
        self.any_thruster = (
            bool(np.any(self.deadband != 0.0))
            or bool(self.map_groups)
            or bool(self.curve_runs.size)
        )

        # Waves ---------------------------------------------------------------------------------------
        comps = [
            r.disturbance.waves.components(r.seed) if r.disturbance.waves is not None else None
            for r in runs
        ]
        self.any_waves = any(c is not None for c in comps)
        if self.any_waves:
            n_comp = max(c.omega.shape[0] for c in comps if c is not None)
            self.wave_amp = np.zeros((n, n_comp))
            self.wave_omega = np.zeros((n, n_comp))
            self.wave_k = np.zeros((n, n_comp))
            self.wave_phase = np.zeros((n, n_comp))
            for i, c in enumerate(comps):
                if c is None:
                    continue
                m = c.omega.shape[0]
                self.wave_amp[i, :m] = c.amp
                self.wave_omega[i, :m] = c.omega
                self.wave_k[i, :m] = c.k
                self.wave_phase[i, :m] = c.phase

        # Current -------------------------------------------------------------------------------------
        currents = [r.disturbance.current for r in runs]
        self.any_current = any(c is not None for c in currents)
        if self.any_current:
            self.current_hold = np.array(
                [
                    substep_hold(c.hold, h, "disturbance.current.hold")
                    if c is not None
                    else n_sub + 1
                    for c in currents
                ],
                dtype=np.int64,
            )
            draws = [
                c.draw(r.seed, n_sub // int(hs) + 1) if c is not None else np.zeros(1)
                for c, r, hs in zip(currents, runs, self.current_hold, strict=True)
            ]
            self.current = np.zeros((n, max(len(a) for a in draws)))
            for i, a in enumerate(draws):
                self.current[i, : len(a)] = a

        # Payload drop --------------------------------------------------------------------------------
        drops = [r.plant.payload_drop for r in runs]
        self.any_drop = any(d is not None for d in drops)
        if self.any_drop:
            never = n_sub + 1
            self.drop_substep = np.array(
                [d.first_substep(h) if d is not None else never for d in drops], dtype=np.int64
            )
            self.drop_mass = np.array(
                [d.delta_mass if d is not None else 0.0 for d in drops], dtype=np.float64
            )
            self.drop_force = np.array(
                [d.delta_buoyancy if d is not None else 0.0 for d in drops], dtype=np.float64
            )

    def use_floats(self) -> None:
        """Hold the one run of the batch as Python floats (and lists of its samples): the same
        methods then take and return floats (:mod:`fuzzysmc.xp`), with the same bits."""
        if self.n_runs != 1:
            raise ValueError(f"floats hold one run, not {self.n_runs}")
        self.xp = FLOATS
        if self.with_sensor:
            self.decimation = int(self.decimation[0])  # type: ignore[assignment]
            self.sensor_noise = self.sensor_noise[0].tolist()
            self.sensor_bias = float(self.sensor_bias[0])  # type: ignore[assignment]
            self.sensor_q = float(self.sensor_q[0])  # type: ignore[assignment]
            self.delay = int(self.delay[0])  # type: ignore[assignment]
            if self.any_delay:
                self._line = [0.0] * self._cap  # type: ignore[assignment]
        self.deadband = float(self.deadband[0])  # type: ignore[assignment]
        if self.any_waves:
            self.wave_amp, self.wave_omega = self.wave_amp[0], self.wave_omega[0]
            self.wave_k, self.wave_phase = self.wave_k[0], self.wave_phase[0]
        if self.any_current:
            self.current_hold = int(self.current_hold[0])  # type: ignore[assignment]
            self.current = self.current[0].tolist()
        if self.any_drop:
            self.drop_substep = int(self.drop_substep[0])  # type: ignore[assignment]
            self.drop_mass = float(self.drop_mass[0])  # type: ignore[assignment]
            self.drop_force = float(self.drop_force[0])  # type: ignore[assignment]

    @property
    def any_plant(self) -> bool:
        """True when the plant model itself changes (waves, current or payload drop)."""
        return self.any_waves or self.any_current or self.any_drop

    # ----------------------------------------------------------------------------------------------
    def measure(self, k: int, z: FloatArray, y_prev: FloatArray) -> Reading:
        """Sensor readings at control step ``k``; ``y`` is held where not fresh."""
        xp = self.xp
        fresh = (k % self.decimation) == 0
        j = k // self.decimation
        noise = self.sensor_noise[j] if xp.scalar else self.sensor_noise[self.rows, j]
        raw = z + self.sensor_bias + noise
        y = xp.where(fresh, quantise(raw, self.sensor_q), y_prev)
        return Reading(y, fresh)

    def delayed(self, k: int, now: Reading) -> Reading:
        """What the estimator gets at control step ``k`` (only when :attr:`any_delay`): the held
        reading of step ``k - d`` (of step 0 while ``k < d``), fresh where step ``k - d >= 0`` took a
        sample (:mod:`fuzzysmc.plants.sensors`); ``now`` is step ``k``'s :meth:`measure`."""
        d, cap = self.delay, self._cap
        if self.xp.scalar:
            self._line[k % cap] = now.y
            m = k - d if k >= d else 0
            fresh_now = k >= d and (k - d) % self.decimation == 0
            return Reading(self._line[m % cap], fresh_now)
        self._line[k % cap] = now.y
        m = np.where(k >= d, k - d, 0)
        fresh = (k >= d) & ((k - d) % self.decimation == 0)
        return Reading(self._line[m % cap, self.rows], fresh)

    def thrust(self, u_s: FloatArray, k: int = 0) -> FloatArray:
        """Produced thrust (N) at control step ``k``: dead-band, then command-to-thrust map, then
        the allocation through the measured curve; ``u_s`` itself when none."""
        if not self.any_thruster:
            return u_s
        out = apply_deadband(u_s, self.deadband)
        if self.xp.scalar:  # one run: its map, if any
            for table, _ in self.map_groups:
                out = apply_thrust_map(out, table)
            if self.curve_runs.size:
                out = float(self._curve(np.array([out], dtype=np.float64), k)[0])  # type: ignore[assignment]
            return out
        if self.map_groups or self.curve_runs.size:
            out = out.copy()
        for table, idx in self.map_groups:
            out[idx] = apply_thrust_map(out[idx], table)
        if self.curve_runs.size:
            idx = self.curve_runs
            out[idx] = self._curve(out[idx], k)
        return out

    def _curve(self, u: FloatArray, k: int) -> FloatArray:
        """The curve runs' produced thrust (N) for their thrust ``u`` at step ``k``: the supply
        voltage ``v0 + (v1 - v0) k / n_steps`` (the C runtime's expression)."""
        assert self.curve is not None
        v = self.curve_v0 + (self.curve_v1 - self.curve_v0) * (k / self.n_steps)
        va = np.where(np.isnan(self.curve_va), v, self.curve_va)
        return allocate_through_curve(self.curve, u, self.curve_count, v, va, self.curve_blend)

    def wave_force(self, t: float, z: FloatArray) -> FloatArray:
        """``Σ_i amp_i exp(-k_i max(z, 0)) cos(ω_i t + ε_i)`` per run (N).

        Summed sequentially in component order (``cumsum``, not numpy's pairwise ``sum``), the
        order the C runtime uses, so that both backends round the sum alike.
        """
        xp = self.xp
        zz = xp.column(xp.maximum(z, 0.0))
        terms = (
            self.wave_amp
            * np.exp(-self.wave_k * zz)
            * np.cos(self.wave_omega * t + self.wave_phase)
        )
        out: FloatArray = xp.as_float(np.cumsum(terms, axis=-1)[..., -1])
        return out

    def held(self, j: int, t: float, z: FloatArray, noise_now: FloatArray) -> Held:
        """Parts held over integration sub-step ``j`` (start time ``t``, start depth ``z``).

        ``d = noise + F_wave(t, z) + ΔB [j >= j_drop]`` (N, summed in this order), ``m_off = Δm
        [j >= j_drop]`` (kg) or ``None``, and ``v_c`` the current sample ``v_{j // hold}`` (m/s) or
        ``None``.
        """
        xp = self.xp
        d_held = noise_now
        m_off: FloatArray | None = None
        v_c: FloatArray | None = None
        if self.any_waves:
            d_held = d_held + self.wave_force(t, z)
        if self.any_drop:
            on = j >= self.drop_substep
            d_held = d_held + xp.where(on, self.drop_force, 0.0)
            m_off = xp.where(on, self.drop_mass, 0.0)
        if self.any_current:
            n = j // self.current_hold
            v_c = self.current[n] if xp.scalar else self.current[self.rows, n]
        return Held(d_held, m_off, v_c)
