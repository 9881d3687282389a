"""PID depth controller with conditional-integration anti-windup (a baseline, not in the paper)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.control.base import finite_inputs, reject
from fuzzysmc.reference import RefSample
from fuzzysmc.xp import namespace

FloatArray = NDArray[np.float64]

__all__ = ["PID"]


class PID:
    """``u = kp e + ki ∫e dt + kd ė`` with ``e = z_d - z`` (m), clamped to ``±u_limit`` (N).

    The integrator (forward Euler over the control period ``dt``) is frozen while the output is saturated
    and the error would drive it further into saturation.

    Parameters
    ----------
    kp, ki, kd
        Gains in N/m, N/(m s) and N s/m.
    dt
        Control period (s), for the integrator.
    u_limit
        Output clamp (N); ``inf`` for none.
    """

    def __init__(
        self, kp: float, ki: float, kd: float, dt: float, u_limit: float = math.inf
    ) -> None:
        for name, value in (("kp", kp), ("ki", ki), ("kd", kd)):
            if not math.isfinite(value) or value < 0.0:
                raise ValueError(f"{name} must be finite and >= 0, got {value!r}")
        if not dt > 0.0:
            raise ValueError(f"dt must be > 0, got {dt!r}")
        if not u_limit > 0.0:
            raise ValueError(f"u_limit must be > 0, got {u_limit!r}")
        self.kp, self.ki, self.kd, self.dt, self.u_limit = kp, ki, kd, dt, u_limit
        self._integral: FloatArray = np.zeros(1)

    #: ``step`` also takes floats for one run (:mod:`fuzzysmc.control.base`).
    accepts_floats = True

    def reset(self, n_runs: int, *, floats: bool = False) -> None:
        """Zero the integrators of ``n_runs`` parallel runs (one run on floats with ``floats``)."""
        self._integral = 0.0 if floats else np.zeros(n_runs)  # type: ignore[assignment]

    def step(
        self, t: float, z: FloatArray, w: FloatArray, ref: RefSample
    ) -> tuple[FloatArray, dict[str, FloatArray]]:
        """Thrust command (N) and signals ``integral`` (m s, after this step's update) and
        ``nonfinite`` (the C runtime's ``fsmc_sim_ctrl_signals`` of ``pid``).

        A step with a non-finite input or raw command ``u_raw`` is rejected (``docs/architecture.md``,
        "Non-finite values"): ``u = 0``, signals NaN, ``nonfinite = 1``, the integrator kept.
        """
        z, w, ref, bad = finite_inputs(t, z, w, ref)
        xp = namespace(z)  # arrays, or floats for one run (fuzzysmc.xp)
        e = ref.z_d - z
        e_dot = ref.zd_dot - w
        u_raw = self.kp * e + self.ki * self._integral + self.kd * e_dot
        rejected = bad | xp.not_(xp.isfinite(u_raw))
        saturated_up = (u_raw > self.u_limit) & (e > 0.0)
        saturated_dn = (u_raw < -self.u_limit) & (e < 0.0)
        integrate = xp.not_(saturated_up | saturated_dn | rejected)
        self._integral = xp.where(integrate, self._integral + e * self.dt, self._integral)
        u = xp.clip(u_raw, -self.u_limit, self.u_limit)
        return reject(u, {"integral": xp.copy(self._integral)}, rejected, zero=())
