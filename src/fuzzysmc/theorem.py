"""Theorem 1 gain check: the hitting gain the sliding condition needs, against the design's K.

For ``e = z - z_d`` (the other convention only flips signs) the true plant gives, with the law of Eq. (12),

    m s' = (c_hat - c) w|w| + (d_hat - d) + (m_hat - m)(zd_ddot - lam e_dot) - K sat(s/φ),

so outside the boundary layer ``s s' <= -η |s|`` holds whenever

    K >= Δc w_max² + δ + Δm a_max + m_max η,

with ``Δc = max|c - c_hat|``, ``Δm = max|m - m_hat|`` over the parameter bounds (Assumptions 1–2),
``δ`` the disturbance bound (Assumption 3), ``w_max`` a bound on the heave speed and ``a_max`` on
``|zd_ddot - lam e_dot|``. We estimate ``w_max = |w0| + v_ref + lam_max · scale`` (the speed of sliding
from the initial error) and ``a_max = a_ref + lam_max (w_max + v_ref)``; these are estimates, not proofs.

Realism extensions: a payload drop adds ``|delta_buoyancy|`` to ``δ`` and widens the mass
bounds; a vertical current ``|v_c| <= v_max = |mean| + 3 sigma`` adds ``c_max (2 w_max v_max + v_max²)``
(the drag on the relative velocity); the wave force is inside ``δ`` (``Disturbance.effective_bound``).
Controllers without a switching gain (PID, super-twisting, cascaded) report ``k_available = inf``.

The general heave model (``plant.linear_damping``, ``plant.net_weight`` and their nominal values)
adds ``Δd_l w_max`` (``Δd_l = |d_l - d_l_hat|``) and puts ``|(W - B) - net_weight_hat|`` into ``δ``
(a constant force the model does not cancel). With a thrust limit the check also compares the
sliding speed ``λ_max |Δz|`` (how fast the sliding line asks the vehicle to move at the start of a
step) with the terminal speed ``w∞`` the saturated thrust can hold in that direction
(``d_l w + d_q w|w| = T(u_max) + (W - B)``, the thrust after the dead-band and map): faster than
``w∞`` the thrusters saturate and the sliding condition cannot hold. A shaped step
(``reference.rate_limit``, ``accel_limit``) starts on the line: its sliding speed is the
reference's peak speed plus ``λ_max |z_start - z0|``, and ``w_max`` likewise.

An over-estimated damping (``c_hat > c``) turns the cancellation term into positive feedback ∝ w²: with a
short K the speed can grow without bound in finite time (``c_hat w² / m`` blows up like ``1/(t* - t)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fuzzysmc.plants.heave import terminal_speed_n
from fuzzysmc.scenario import KINDS, Scenario

__all__ = ["GainCheck", "check_gain"]


@dataclass(frozen=True, slots=True)
class GainCheck:
    """Outcome of the Theorem 1 check (all forces in N)."""

    k_required: float
    k_available: float
    damping_term: float
    disturbance_term: float
    mass_term: float
    margin_term: float
    w_max: float  # m/s
    damping_overestimated: bool
    k_source: str = "controller.k"  # the key that sets k_available (the knob that acts)
    linear_term: float = 0.0  # N, linear damping mismatch Δd_l w_max
    w_sliding: float = 0.0  # m/s, λ_max |Δz| of a step (0 for other references)
    w_terminal: float = math.inf  # m/s, terminal speed at the thrust limit in that direction

    @property
    def speed_ok(self) -> bool:
        """True when the thrusters can hold the sliding speed (``w_sliding <= w_terminal``)."""
        return self.w_sliding <= self.w_terminal

    @property
    def ok(self) -> bool:
        """True when the smallest hitting gain the controller can use meets the requirement."""
        return self.k_available >= self.k_required

    def messages(self) -> list[str]:
        """Warnings for the user (empty when the check passes)."""
        out = []
        if not self.ok:
            if self.k_source == "controller.k":
                knob = f"controller.k: the hitting gain controller.k = {self.k_available:.3g} N"
            else:
                knob = (
                    f"{self.k_source}: the smallest hitting gain the gain tuner outputs, "
                    f"{self.k_source} = {self.k_available:.3g} N (controller.k is not used while "
                    "[controller.gain] is on),"
                )
            linear = (
                f" + linear damping mismatch {self.linear_term:.3g} N" if self.linear_term else ""
            )
            out.append(
                f"{knob} is below the "
                f"{self.k_required:.3g} N the sliding condition (Theorem 1) needs: damping mismatch "
                f"{self.damping_term:.3g} N{linear} + disturbance bound "
                f"{self.disturbance_term:.3g} N + mass "
                f"mismatch {self.mass_term:.3g} N + margin m·eta {self.margin_term:.3g} N "
                f"(heave speed estimate {self.w_max:.3g} m/s); sliding is not guaranteed"
            )
        if not self.speed_ok:
            out.append(
                f"controller.lam: the sliding speed lam·|Δz| = {self.w_sliding:.3g} m/s exceeds "
                f"the terminal speed {self.w_terminal:.3g} m/s the thrusters can hold at "
                "actuator.thrust_max in that direction; the thrust saturates and the sliding "
                "condition (Theorem 1) cannot hold: lower lam (or the slope singletons)"
            )
        if self.damping_overestimated:
            out.append(
                "controller.nominal.damping: exceeds the plant's damping somewhere in its bounds; the "
                "cancellation term then acts as positive feedback proportional to w^2 and can diverge "
                "in finite time if K is short"
            )
        return out


def check_gain(sc: Scenario) -> GainCheck:
    """Evaluate the Theorem 1 requirement for scenario ``sc`` (see the module docstring)."""
    c = sc.controller
    nm = c.nominal
    m_lo, m_hi = sc.plant.mass_bounds
    c_lo, c_hi = sc.plant.damping_bounds
    d_mass = max(abs(m_hi - nm.mass), abs(m_lo - nm.mass))
    d_damp = max(abs(c_hi - nm.damping), abs(c_lo - nm.damping))
    lam_max = max(c.slope.singleton_values) if c.slope is not None else c.lam
    ref = sc.reference
    w_max = abs(sc.plant.w0) + ref.peak_speed + lam_max * ref.scale
    if ref.kind == "step" and not ref.shaped:
        w_max = abs(sc.plant.w0) + lam_max * (abs(ref.z_final - sc.plant.z0))
    elif ref.shaped:  # the reference's own speed, and sliding from the initial error
        w_max = abs(sc.plant.w0) + ref.peak_speed + lam_max * abs(ref.z_start - sc.plant.z0)
    a_max = ref.peak_acceleration + lam_max * (w_max + ref.peak_speed)
    dist = sc.disturbance.effective_bound()
    if nm.disturbance != 0.0:
        dist = dist + abs(nm.disturbance)
    if sc.plant.payload_drop is not None:
        dist = dist + abs(sc.plant.payload_drop.delta_buoyancy)
    cur = sc.disturbance.current
    if cur is not None:
        v_max = abs(cur.mean) + 3.0 * cur.sigma
        dist = dist + c_hi * (2.0 * w_max * v_max + v_max * v_max)
    p = sc.plant
    if p.net_weight != nm.net_weight:
        dist = dist + abs(p.net_weight - nm.net_weight)
    linear_term = abs(p.linear_damping - nm.linear_damping) * w_max
    damping_term = d_damp * w_max * w_max
    mass_term = d_mass * a_max
    margin = m_hi * c.eta
    k_req = damping_term + linear_term + dist + mass_term + margin
    k_source = "controller.k"
    kind = KINDS[c.kind]
    if not kind.has_switching_gain:
        k_avail = float("inf")
    elif c.gain is not None:
        k_avail = min(c.gain.singleton_values)
        term = min(c.gain.singletons, key=lambda tv: tv[1])[0]
        k_source = f"controller.gain.singletons.{term}"
    else:
        k_avail = c.k
    return GainCheck(
        k_required=k_req,
        k_available=k_avail,
        damping_term=damping_term,
        disturbance_term=dist,
        mass_term=mass_term,
        margin_term=margin,
        w_max=w_max,
        damping_overestimated=nm.damping > c_lo and kind.checks_damping,
        k_source=k_source,
        linear_term=linear_term,
        **_speed_check(sc, lam_max),
    )


def _speed_check(sc: Scenario, lam_max: float) -> dict[str, float]:
    """``w_sliding = λ_max |Δz|`` of a step and the terminal speed at the thrust limit (m/s)."""
    ref, act, p = sc.reference, sc.actuator, sc.plant
    if not ref.is_step or not math.isfinite(act.thrust_max):
        return {}
    dz = ref.z_final - p.z0
    if dz == 0.0:
        return {}
    sign = 1.0 if dz > 0.0 else -1.0
    thrust = float(act.thrust(np.array([sign * act.thrust_max]))[0])  # dead-band and map
    c_lo = p.damping_bounds[0]
    w_inf = sign * terminal_speed_n(thrust, p.linear_damping, c_lo, p.net_weight)
    w_sliding = lam_max * abs(dz)
    if ref.shaped:  # a shaped step moves at its own peak speed, from the initial error
        w_sliding = ref.peak_speed + lam_max * abs(ref.z_start - p.z0)
    return {"w_sliding": w_sliding, "w_terminal": max(w_inf, 0.0)}
