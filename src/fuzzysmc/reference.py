"""Depth references: each gives the desired depth and its first two derivatives.

Depth ``z_d`` is in metres, positive down; ``zd_dot`` in m/s; ``zd_ddot`` in m/s². Every reference is
vectorised over runs: its parameters may be scalars or arrays of shape ``(n_runs,)``. The formulas are
the contract in ``docs/architecture.md`` ("References"), which the C runtime implements too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, NamedTuple

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

__all__ = ["RefSample", "Reference", "ReferenceKind"]

ReferenceKind = Literal["step", "smooth_step", "sine"]


class RefSample(NamedTuple):
    """Reference at one instant: ``z_d`` (m), ``zd_dot`` (m/s), ``zd_ddot`` (m/s²)."""

    z_d: FloatArray
    zd_dot: FloatArray
    zd_ddot: FloatArray


@dataclass(frozen=True, slots=True)
class Reference:
    """A depth reference.

    Parameters
    ----------
    kind
        ``"step"`` (ideal set-point change, as in the paper's Fig. 11), ``"smooth_step"`` (the same step
        through a critically damped second-order prefilter of time constant ``tau``) or ``"sine"``.
    z_start, z_final
        Depth before and after the step (m, positive down). Unused by ``"sine"``.
    t_step
        Time of the step (s).
    tau
        Prefilter time constant of ``"smooth_step"`` (s).
    offset, amplitude, period, phase
        ``z_d = offset + amplitude * sin(2π t / period + phase)`` for ``"sine"`` (m, m, s, rad).
    rate_limit, accel_limit
        Reference shaping of ``"step"`` (m/s, m/s²; ``inf``: none, the default): the step becomes
        the fastest move from ``z_start`` to ``z_final`` whose speed stays within ``rate_limit`` and
        whose acceleration stays within ``accel_limit`` (a trapezoidal speed profile, triangular
        when the step is too short to reach ``rate_limit``), as ArduSub's pilot speed and
        acceleration limits shape a depth command. Closed form, see :meth:`shaped`.
    """

    kind: ReferenceKind = "step"
    z_start: float = 0.0
    z_final: float = 10.0
    t_step: float = 0.0
    tau: float = 2.0
    offset: float = 10.0
    amplitude: float = 2.0
    period: float = 30.0
    phase: float = 0.0
    rate_limit: float = float("inf")
    accel_limit: float = float("inf")

    @property
    def shaped(self) -> bool:
        """True for a step with a finite ``rate_limit`` or ``accel_limit``."""
        return self.kind == "step" and (
            np.isfinite(self.rate_limit) or np.isfinite(self.accel_limit)
        )

    def profile(self) -> tuple[float, float, float, float]:
        """The shaped step's peak speed ``v_p`` (m/s), acceleration time ``t_a``, cruise time
        ``t_c`` (s) and distance ``|Δ|`` (m): ``v_p = min(rate_limit, sqrt(|Δ| accel_limit))``,
        ``t_a = v_p / accel_limit``, ``t_c = (|Δ| - v_p² / accel_limit) / v_p`` (C
        ``fsmc_ref_eval``, the same operations)."""
        dist = abs(self.z_final - self.z_start)
        a = self.accel_limit
        vp = min(self.rate_limit, math.sqrt(dist * a))
        if vp == 0.0:
            return 0.0, 0.0, 0.0, dist
        ta = vp / a
        tc = (dist - vp * vp / a) / vp
        return vp, ta, tc, dist

    @property
    def scale(self) -> float:
        """Size of the manoeuvre (m): ``|z_final - z_start|`` for steps, ``amplitude`` for the sine."""
        if self.kind == "sine":
            return abs(self.amplitude)
        return abs(self.z_final - self.z_start)

    @property
    def is_step(self) -> bool:
        """True for the step kinds (overshoot and a final depth are defined)."""
        return self.kind != "sine"

    @property
    def peak_speed(self) -> float:
        """Largest ``|zd_dot|`` (m/s) over all time, for the Theorem 1 gain check."""
        if self.kind == "step":
            return self.profile()[0] if self.shaped else 0.0
        if self.kind == "smooth_step":
            return abs(self.z_final - self.z_start) / (np.e * self.tau)
        return abs(self.amplitude) * 2.0 * np.pi / self.period

    @property
    def peak_acceleration(self) -> float:
        """Largest ``|zd_ddot|`` (m/s²) over all time, for the Theorem 1 gain check."""
        if self.kind == "step":
            return self.accel_limit if self.shaped and np.isfinite(self.accel_limit) else 0.0
        if self.kind == "smooth_step":
            return abs(self.z_final - self.z_start) / self.tau**2
        return abs(self.amplitude) * (2.0 * np.pi / self.period) ** 2

    def initial_depth(self) -> float:
        """The reference depth at ``t = 0`` (m)."""
        return float(self.sample(0.0).z_d[0])

    def sample(self, t: float | FloatArray) -> RefSample:
        """Evaluate the reference at time(s) ``t`` (s)."""
        tt = np.atleast_1d(np.asarray(t, dtype=np.float64))
        if self.kind == "sine":
            omega = 2.0 * np.pi / self.period
            arg = omega * tt + self.phase
            sn = np.sin(arg)
            z_d = self.offset + self.amplitude * sn
            zd_dot = self.amplitude * omega * np.cos(arg)
            zd_ddot = -self.amplitude * omega * omega * sn
            return RefSample(z_d, zd_dot, zd_ddot)
        delta = self.z_final - self.z_start
        after = tt >= self.t_step
        if self.shaped:
            return self._shaped_sample(tt)
        if self.kind == "step":
            z_d = np.where(after, self.z_final, self.z_start)
            zero = np.zeros_like(tt)
            return RefSample(z_d.astype(np.float64), zero, zero.copy())
        tn = np.where(after, (tt - self.t_step) / self.tau, 0.0)
        ex = np.exp(-tn)
        z_d = np.where(after, self.z_start + delta * (1.0 - (1.0 + tn) * ex), self.z_start)
        zd_dot = np.where(after, delta * tn * ex / self.tau, 0.0)
        zd_ddot = np.where(after, delta * (1.0 - tn) * ex / (self.tau * self.tau), 0.0)
        return RefSample(z_d, zd_dot, zd_ddot)

    def _shaped_sample(self, tt: FloatArray) -> RefSample:
        """The shaped step (trapezoidal speed) at times ``tt``: per time, the operations of C's
        ``fsmc_ref_eval`` in its order."""
        vp, ta, tc, dist = self.profile()
        a = self.accel_limit
        sg = 1.0 if self.z_final >= self.z_start else -1.0
        z_d = np.empty_like(tt)
        zd_dot = np.empty_like(tt)
        zd_ddot = np.empty_like(tt)
        for i, t in enumerate(tt.tolist()):
            z_d[i], zd_dot[i], zd_ddot[i] = _shaped_point(
                t - self.t_step, self.z_start, sg, vp, ta, tc, dist, a
            )
        return RefSample(z_d, zd_dot, zd_ddot)


def _shaped_point(
    tau: float, z0: float, sg: float, vp: float, ta: float, tc: float, dist: float, a: float
) -> tuple[float, float, float]:
    """One sample of the shaped step, ``tau`` (s) after its start: accelerate at ``a`` for
    ``t_a``, cruise at ``v_p`` for ``t_c``, decelerate at ``a`` for ``t_a``; then hold."""
    if tau < 0.0:
        return z0, 0.0, 0.0
    if tau < ta:
        return z0 + sg * (0.5 * a * tau * tau), sg * (a * tau), sg * a
    if tau < ta + tc:
        return z0 + sg * (0.5 * vp * ta + vp * (tau - ta)), sg * vp, 0.0
    r = ta + tc + ta - tau
    if r > 0.0:
        return z0 + sg * (dist - 0.5 * a * r * r), sg * (a * r), -sg * a
    return z0 + sg * dist, 0.0, 0.0
