"""Heave (depth) dynamics of an AUV, Eq. (11) of the paper with quadratic damping.

``m(t) w' = u - c(t) w|w| - d(t)``, ``z' = w``; depth ``z`` (m, positive down), heave velocity ``w``
(m/s), thrust ``u`` (N, positive down), disturbance ``d`` (N). The paper's Eq. (11) writes linear damping
``c z'`` but calls ``c = 0.5 C_D ρ A`` the quadratic damping coefficient and cancels ``c z'|z'|`` in
Eq. (12); we follow the text and Eq. (12) (see ``docs/assumptions.md``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.plants.checks import finite, require
from fuzzysmc.plants.disturbance import Disturbance
from fuzzysmc.plants.heave import (
    acceleration_source,
    compile_function,
    heave_acceleration,
    rk4_source,
)
from fuzzysmc.xp import ARRAYS, FLOATS

FloatArray = NDArray[np.float64]

__all__ = ["DepthPlant", "HeaveBatch", "Held", "PayloadDrop", "heave_acceleration"]


@dataclass(frozen=True, slots=True)
class PayloadDrop:
    """A payload released at ``time``: a step of the mass and of a net vertical force.

    From the first integration sub-step ``j`` with ``j h >= time`` on (``j_drop = ceil(time/h - 1e-9)``),
    the plant's mass is ``m(t) + delta_mass`` and ``delta_buoyancy`` is added to the disturbance force
    ``d`` (held over the sub-step like the noise). Positive ``delta_buoyancy`` pushes the vehicle up, as
    ``d`` does in Eq. (11).

    Parameters
    ----------
    time
        Release time (s).
    delta_mass
        Change of the mass incl. added mass (kg); negative for a drop.
    delta_buoyancy
        Change of the net upward force (N): the payload's weight in water, ``m_p g (1 - ρ/ρ_p)``.

    Notes
    -----
    The defaults describe a 2 kg steel drop weight (``ρ_p`` = 7850 kg/m³) in sea water (1025 kg/m³):
    ``2 · 9.81 · (1 - 1025/7850) = 17.1 N``, below the paper's hitting gain ``K = 20 N``.
    """

    time: float = 30.0  # s
    delta_mass: float = -2.0  # kg
    delta_buoyancy: float = 17.0  # N

    def __post_init__(self) -> None:
        for name in ("time", "delta_mass", "delta_buoyancy"):
            value = getattr(self, name)
            require("PayloadDrop", name, value, finite(value), "finite")

    def first_substep(self, h: float) -> int:
        """``j_drop = ceil(time/h - 1e-9)``: the first integration sub-step after the release."""
        return max(0, math.ceil(self.time / h - 1e-9))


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
    payload_drop
        Optional :class:`PayloadDrop` (``None``: the mass and buoyancy never step).
    linear_damping
        Linear heave damping ``d_l`` (N s/m) of the general model
        ``(m + m_a) w' = u - (d_l + d_q|w|) w + (W - B) - d`` (``damping`` is ``d_q``); ``0``: the
        paper's model.
    net_weight
        Net weight ``W - B`` (N), positive sinks; ``0``: the paper's neutrally buoyant vehicle.
    surface
        The vehicle cannot rise above ``z = 0``: after each integration sub-step, a run with
        ``z < 0`` is put back at ``z = 0`` with ``w = max(w, 0)`` (logged in the ``surfaced``
        trace). ``False`` (the paper's study): no surface.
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
    payload_drop: PayloadDrop | None = None
    linear_damping: float = 0.0  # N s/m
    net_weight: float = 0.0  # N, W - B
    surface: bool = False

    def __post_init__(self) -> None:
        own = "DepthPlant"
        d_l, nw = self.linear_damping, self.net_weight
        require(own, "linear_damping", d_l, finite(d_l) and d_l >= 0.0, "finite and >= 0")
        require(own, "net_weight", nw, finite(nw), "finite")
        m, c = self.mass, self.damping
        require(own, "mass", m, finite(m) and m > 0.0, "finite and > 0")
        require(own, "damping", c, finite(c) and c >= 0.0, "finite and >= 0")
        a_m, a_c = self.mass_amplitude, self.damping_amplitude
        require(own, "mass_amplitude", a_m, finite(a_m) and abs(a_m) < 1.0, "finite, |a| < 1")
        require(own, "damping_amplitude", a_c, finite(a_c) and abs(a_c) <= 1.0, "finite, |a| <= 1")
        t_m, t_c = self.mass_period, self.damping_period
        require(own, "mass_period", t_m, a_m == 0.0 or t_m > 0.0, "> 0 when mass_amplitude != 0")
        require(
            own, "damping_period", t_c, a_c == 0.0 or t_c > 0.0, "> 0 when damping_amplitude != 0"
        )
        require(own, "z0", self.z0, finite(self.z0), "finite")
        require(own, "w0", self.w0, finite(self.w0), "finite")
        lim = self.depth_limit
        require(own, "depth_limit", lim, lim > 0.0, "> 0 (inf for none)")

    @property
    def mass_bounds(self) -> tuple[float, float]:
        """``(m_min, m_max)`` reached by the profile (kg), Assumption 1, before and after a drop."""
        a = abs(self.mass_amplitude)
        lo, hi = self.mass * (1.0 - a), self.mass * (1.0 + a)
        if self.payload_drop is not None:
            dm = self.payload_drop.delta_mass
            lo, hi = min(lo, lo + dm), max(hi, hi + dm)
        return lo, hi

    @property
    def damping_bounds(self) -> tuple[float, float]:
        """``(c_min, c_max)`` reached by the profile (kg/m), Assumption 2."""
        a = abs(self.damping_amplitude)
        return self.damping * (1.0 - a), self.damping * (1.0 + a)


class Held(NamedTuple):
    """What is held over one integration sub-step ``j`` (its four RK4 stages).

    ``d`` is the held part of the disturbance force (N: the noise sample, plus the wave force and a
    payload's buoyancy step when configured), ``m_off`` the payload's mass step (kg) and ``v_c`` the
    vertical current (m/s); ``None`` where that part is off, so that its operation is skipped (the
    sums of ``docs/architecture.md`` are then those without it, bit for bit).
    """

    d: FloatArray
    m_off: FloatArray | None = None
    v_c: FloatArray | None = None


class HeaveBatch:
    """The plants of a batch of runs as arrays: what the python backend integrates.

    ``m(t) w' = u_a - c(t) w_r|w_r| - d_l w_r + (W - B) - d(t)``, ``z' = w`` with ``w_r = w - v_c``
    (:func:`~fuzzysmc.plants.heave.heave_acceleration`, stepped by
    :func:`~fuzzysmc.plants.heave.rk4`; the linear damping and the net weight are skipped when no
    run of the batch has them), the deterministic
    disturbance ``bias + amplitude sin(2π t/period + phase)`` plus the held part, and the actuator lag
    ``u_a' = (u - u_a)/tau`` where ``tau > 0`` (``docs/architecture.md``, "Plant", "Actuator",
    "Disturbance" and "Plant with current, waves and payload drop"). A part that no run of the batch
    has is not computed.

    The same code integrates one run on plain floats (``scalar=True``, one plant: every attribute
    and every state is then a Python float; :mod:`fuzzysmc.xp`) or a batch on arrays.

    Parameters
    ----------
    plants, disturbances
        One per run.
    tau
        Actuator lag time constants (s), one per run (``0``: none).
    scalar
        Hold one run as floats (``len(plants) == 1``).
    """

    def __init__(
        self,
        plants: Sequence[DepthPlant],
        disturbances: Sequence[Disturbance],
        tau: FloatArray,
        *,
        scalar: bool = False,
    ) -> None:
        if scalar and len(plants) != 1:
            raise ValueError(f"scalar=True holds one run, not {len(plants)}")
        self.xp = FLOATS if scalar else ARRAYS

        def col(values: Sequence[float]) -> FloatArray:
            arr = np.asarray(values, dtype=np.float64)
            return float(arr[0]) if scalar else arr  # type: ignore[return-value]

        self.m0 = col([p.mass for p in plants])
        self.c0 = col([p.damping for p in plants])
        self.am = col([p.mass_amplitude for p in plants])
        self.tm = col([p.mass_period for p in plants])
        self.ac = col([p.damping_amplitude for p in plants])
        self.tc = col([p.damping_period for p in plants])
        self.bias = col([d.bias for d in disturbances])
        self.d_amp = col([d.amplitude for d in disturbances])
        self.d_per = col([d.period for d in disturbances])
        self.d_ph = col([d.phase for d in disturbances])
        d_l = col([p.linear_damping for p in plants])
        n_w = col([p.net_weight for p in plants])
        self.d_l: FloatArray | None = d_l if bool(np.any(d_l != 0.0)) else None
        self.net_weight: FloatArray | None = n_w if bool(np.any(n_w != 0.0)) else None
        self.surface = np.array([p.surface for p in plants], dtype=bool)
        self.any_surface = bool(self.surface.any())
        if scalar:
            self.surface = bool(self.surface[0])  # type: ignore[assignment]
        self.vary_m = bool(np.any(self.am != 0.0))
        self.vary_c = bool(np.any(self.ac != 0.0))
        self.any_sine = bool(np.any(self.d_amp != 0.0))
        has_lag = np.asarray(tau) > 0.0
        self.any_lag = bool(has_lag.any())
        inv_tau = np.where(has_lag, 1.0 / np.where(has_lag, tau, 1.0), 0.0)
        self.has_lag = bool(has_lag[0]) if scalar else has_lag
        self.inv_tau = float(inv_tau[0]) if scalar else inv_tau
        self.time_varying = self.vary_m or self.vary_c or self.any_sine
        self.fused = True  # advance() may run the compiled loop (a user plant: no)
        self._held: Held | None = None  # the held parts of the last rk4 call and their stage values
        self._stage: tuple[FloatArray, FloatArray, FloatArray] = (self.m0, self.m0, self.m0)
        self._fns: dict[tuple[bool, bool], Any] = {}
        self._loop: Any = None  # the compiled loop without a current (advance)

    def mass(self, t: float) -> FloatArray:
        """``m(t) = m0 (1 + a_m sin(2π t/T_m))`` (kg)."""
        if not self.vary_m:
            return self.m0
        out: FloatArray = self.m0 * (1.0 + self.am * self.xp.sin(2.0 * math.pi * t / self.tm))
        return out

    def damping(self, t: float) -> FloatArray:
        """``c(t) = c0 (1 + a_c sin(2π t/T_c))`` (kg/m)."""
        if not self.vary_c:
            return self.c0
        out: FloatArray = self.c0 * (1.0 + self.ac * self.xp.sin(2.0 * math.pi * t / self.tc))
        return out

    def force(self, t: float, held_d: FloatArray) -> FloatArray:
        """``d(t) = (bias + amplitude sin(2π t/period + phase)) + held_d`` (N)."""
        base = self.bias
        if self.any_sine:
            base = self.bias + self.d_amp * self.xp.sin(2.0 * math.pi * t / self.d_per + self.d_ph)
        out: FloatArray = base + held_d
        return out

    def thrust(self, u_a: FloatArray, u: FloatArray) -> FloatArray:
        """The force on the hull (N): the lag state ``u_a`` where ``tau > 0``, else ``u``."""
        if not self.any_lag:
            return u
        out: FloatArray = self.xp.where(self.has_lag, u_a, u)
        return out

    def stage(self, t: float, held: Held) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(d(t), m(t), c(t))`` at stage time ``t`` (N, kg, kg/m): the force, the mass (with a
        payload's step) and the damping Eq. (11) uses at that stage."""
        m = self.mass(t) if held.m_off is None else self.mass(t) + held.m_off
        return self.force(t, held.d), m, self.damping(t)

    def clamp_surface(
        self, z: FloatArray, w: FloatArray
    ) -> tuple[FloatArray, FloatArray, NDArray[np.bool_] | None]:
        """The surface (``docs/architecture.md``, "Surface"): where a run has ``surface`` and
        ``z < 0``, ``z = 0`` and ``w = max(w, 0)``; returns ``(z, w, hit)`` (``hit`` ``None`` when no
        run of the batch has a surface)."""
        if not self.any_surface:
            return z, w, None
        xp = self.xp
        hit = self.surface & (z < 0.0)
        if xp.any(hit):
            z = xp.where(hit, 0.0, z)
            w = xp.where(hit & (w < 0.0), 0.0, w)
        return z, w, hit

    def _compiled(self, current: bool, repeat: bool) -> Any:
        """The integrator of this batch, compiled from :func:`~fuzzysmc.plants.heave.rk4_source`
        with the model's slopes (:func:`~fuzzysmc.plants.heave.acceleration_source`) inlined.

        ``step(h, z, w, ua, u, d1, m1, c1, d2, m2, c2, d4, m4, c4, v_c)``: one step, the stage
        values given (``*1`` at ``t``, ``*2`` at ``t + h/2``, ``*4`` at ``t + h``); with ``repeat``,
        ``step(n, h, z, w, ua, u, d1, m1, c1, v_c)``: ``n`` steps with the same stage values. Both
        return ``(z, w, ua)``.
        """
        key = (current, repeat)
        fn = self._fns.get(key)
        if fn is not None:
            return fn
        lag, scalar = self.any_lag, self.xp.scalar
        all_lag = lag and (scalar or bool(np.all(self.has_lag)))
        dl = "dl" if self.d_l is not None else None
        nw = "nw" if self.net_weight is not None else None

        def slopes(stage: int, time: str, x: tuple[str, ...]) -> tuple[list[str], tuple[str, ...]]:
            at = "1" if repeat else {1: "1", 2: "2", 3: "2", 4: "4"}[stage]
            lines, w_r, thrust = [], x[1], "u"
            if current:
                w_r = f"r{stage}"
                lines.append(f"{w_r} = {x[1]} - v_c")
            if lag:
                thrust = x[2] if all_lag else f"f{stage}"
                if not all_lag:
                    lines.append(f"{thrust} = where(has_lag, {x[2]}, u)")
            acc = acceleration_source(w_r, thrust, f"d{at}", f"m{at}", f"c{at}", dl, nw, scalar)
            lines.append(f"k{stage}w = {acc}")
            if not lag:
                return lines, (x[1], f"k{stage}w")
            lines.append(f"k{stage}u = (u - {x[2]}) * inv_tau")
            return lines, (x[1], f"k{stage}w", f"k{stage}u")

        names = ("z", "w", "ua") if lag else ("z", "w")
        if repeat:
            lines = ["def step(n, h, z, w, ua, u, d1, m1, c1, v_c):", "    for _ in range(n):"]
            lines += rk4_source(names, 1, slopes, indent="        ")
        else:
            lines = ["def step(h, z, w, ua, u, d1, m1, c1, d2, m2, c2, d4, m4, c4, v_c):"]
            lines += rk4_source(names, 1, slopes)
        lines.append("    return z, w, ua")
        env = {
            "dl": self.d_l,
            "nw": self.net_weight,
            "inv_tau": self.inv_tau,
            "has_lag": self.has_lag,
            "where": self.xp.where,
        }
        fn = self._fns[key] = compile_function(lines, "step", env)
        if key == (False, True):
            self._loop = fn
        return fn

    def _stages(
        self, t: float, h: float, held: Held
    ) -> tuple[tuple[FloatArray, FloatArray, FloatArray], ...]:
        """The stage values ``(d, m, c)`` at ``t``, ``t + h/2`` and ``t + h``: once per distinct
        stage time, once for the three when none depends on time (kept while the same held parts
        come back)."""
        if self.time_varying:
            h2 = 0.5 * h
            return self.stage(t, held), self.stage(t + h2, held), self.stage(t + h, held)
        if held is not self._held:
            self._held, self._stage = held, self.stage(t, held)
        return self._stage, self._stage, self._stage

    def rk4(
        self,
        t: float,
        h: float,
        z: FloatArray,
        w: FloatArray,
        u_a: FloatArray,
        u: FloatArray,
        held: Held,
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """One classical RK4 step of ``h`` (s) from ``t`` with the thrust ``u`` (N) and ``held`` fixed.

        Stage times ``t, t + h/2, t + h/2, t + h``; returns the new ``(z, w, u_a)``, in the
        floating-point order of ``docs/architecture.md`` ("Floating-point order"): the one RK4 of
        :func:`~fuzzysmc.plants.heave.rk4_source` over the model's slopes (:meth:`_compiled`). The
        mass, the damping and the disturbance are evaluated once per distinct stage time (once for
        the four stages when none depends on time: the same values).
        """
        (d1, m1, c1), (d2, m2, c2), (d4, m4, c4) = self._stages(t, h, held)
        step = self._compiled(held.v_c is not None, False)
        out: tuple[FloatArray, FloatArray, FloatArray] = step(
            h, z, w, u_a, u, d1, m1, c1, d2, m2, c2, d4, m4, c4, held.v_c
        )
        return out

    def advance(
        self,
        t: float,
        h: float,
        n: int,
        z: FloatArray,
        w: FloatArray,
        u_a: FloatArray,
        u: FloatArray,
        held: Held,
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``n`` :meth:`rk4` steps from ``t`` (sub-step ``i`` from ``t + i*h``) with ``u`` and
        ``held`` fixed: the same bits, without a call per step when nothing depends on time."""
        if self.time_varying or not self.fused:
            for i in range(n):
                z, w, u_a = self.rk4(t + i * h, h, z, w, u_a, u, held)
            return z, w, u_a
        if held is not self._held:
            self._held, self._stage = held, self.stage(t, held)
        d1, m1, c1 = self._stage
        v_c = held.v_c
        step = self._loop if v_c is None and self._loop else self._compiled(v_c is not None, True)
        out: tuple[FloatArray, FloatArray, FloatArray] = step(n, h, z, w, u_a, u, d1, m1, c1, v_c)
        return out
