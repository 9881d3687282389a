"""Closed-loop-safe excitation: a weak depth loop holding a depth, with a superposed PRBS thrust.

An open-loop manoeuvre (:func:`~fuzzysmc.identify.excite.excite`) flown on a vehicle whose prior is
wrong can drive it to the surface or the bottom. Here a deliberately weak PD loop on the prior
holds ``depth`` and a pseudo-random multi-level sequence (PRBS) of up to ``amplitude`` times the
thrust limit is added to its command:

    u = -(W - B) + k_p (z_d - z) - k_d w + a s(t),    clamped to the vehicle's thrust limits,

with ``k_p = m ω²`` and ``k_d = max(0, 2 m ω - d_l)`` (the prior's ``m = m + m_a``, ``d_l``, ``W - B``;
a critically damped loop of natural frequency ``ω`` if the prior were right), ``z_d`` a smooth
ramp from the start depth to ``depth`` over ``ramp`` seconds, and ``s(t)`` one of ``±1, ±1/2``
held for ``bit`` seconds, drawn uniformly from ``numpy.random.default_rng(seed)`` (zero during
the ramp): two levels in each direction give two speeds each way, which separate the linear from
the quadratic damping. The loop is weak so
that the PRBS, not the loop, dominates the thrust (the loop only keeps the vehicle in the water);
``fuzzysmc identify`` fits the logged thrust to the logged depth, as for any log.

:class:`ClosedLoopExcitation` is the policy (what the simulator and the MAVLink bridge both fly);
:func:`closed_loop_manoeuvre` flies it on the vehicle's model, which gives the predicted log that
``fuzzysmc excite --closed-loop`` writes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fuzzysmc import limits
from fuzzysmc.identify.errors import IdentifyError
from fuzzysmc.identify.excite import Manoeuvre
from fuzzysmc.plants.heave import HeaveParams, rk4_step
from fuzzysmc.vehicles.vehicle import Vehicle

__all__ = ["ClosedLoopExcitation", "closed_loop_manoeuvre"]


@dataclass(frozen=True)
class ClosedLoopExcitation:
    """The closed-loop excitation of ``vehicle`` (the prior; see the module docstring).

    Attributes
    ----------
    vehicle
        The prior model: its mass, linear damping and net weight give the loop's gains.
    depth
        Depth held (m).
    z_start
        Depth at the start (m); the reference ramps from it to ``depth``.
    omega
        The weak loop's natural frequency (rad/s).
    amplitude
        PRBS amplitude as a fraction of the smaller vertical thrust limit, in ``(0, 1]``.
    bit
        PRBS bit duration (s).
    duration
        Length of the manoeuvre (s), ramp included.
    ramp
        Ramp time (s) from ``z_start`` to ``depth``, without PRBS.
    seed
        Seed of the PRBS bits.
    """

    vehicle: Vehicle
    depth: float = 3.5
    z_start: float = 0.0
    omega: float = 0.8
    amplitude: float = 0.3
    bit: float = 2.0
    duration: float = 80.0
    ramp: float = 10.0
    seed: int = 0

    def __post_init__(self) -> None:
        problems = []
        for name in ("depth", "z_start"):
            bad = limits.number_problem(getattr(self, name))
            if bad is not None:
                problems.append(f"{name}: {bad}")
        if not (self.depth > 0.0):
            problems.append(f"depth: must be > 0 m (below the surface), got {self.depth!r}")
        for name in ("omega", "bit", "duration"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                problems.append(f"{name}: must be finite and > 0, got {value!r}")
        if not (0.0 < self.amplitude <= 1.0):
            problems.append(f"amplitude: must be in (0, 1], got {self.amplitude!r}")
        if not (math.isfinite(self.ramp) and 0.0 <= self.ramp < self.duration):
            problems.append(f"ramp: must be in [0, duration) s, got {self.ramp!r}")
        if self.seed < 0:
            problems.append(f"seed: must be >= 0, got {self.seed}")
        if self.duration / self.bit > limits.EXCITE_SAMPLES_MAX:
            problems.append(f"bit: {self.bit:g} s gives too many bits for {self.duration:g} s")
        if problems:
            raise IdentifyError(problems)
        n = int(math.ceil(self.duration / self.bit)) + 1
        levels = np.array([-1.0, -0.5, 0.5, 1.0])
        bits = levels[np.random.default_rng(self.seed).integers(0, levels.size, n)]
        object.__setattr__(self, "_bits", bits)

    @property
    def gains(self) -> tuple[float, float]:
        """``(k_p, k_d)`` (N/m, N s/m) of the weak loop."""
        m, w = self.vehicle.mass, self.omega
        return m * w * w, max(0.0, 2.0 * m * w - self.vehicle.d_l)

    @property
    def prbs_thrust(self) -> float:
        """The PRBS amplitude (N)."""
        lo, hi = self.vehicle.thrust_limits
        lim = min(-lo, hi)
        if not math.isfinite(lim):
            lim = self.vehicle.d_l + self.vehicle.d_q  # the thrust of 1 m/s (an ideal thruster)
        return self.amplitude * lim

    def reference(self, t: float) -> float:
        """``z_d(t)`` (m): a smooth (cosine) ramp from ``z_start`` to ``depth``, then constant."""
        if self.ramp <= 0.0 or t >= self.ramp:
            return self.depth
        s = 0.5 - 0.5 * math.cos(math.pi * max(t, 0.0) / self.ramp)
        return self.z_start + (self.depth - self.z_start) * s

    def prbs(self, t: float) -> float:
        """``s(t)``: one of ``±1, ±1/2`` after the ramp, 0 during it."""
        if t < self.ramp:
            return 0.0
        bits = self._bits  # type: ignore[attr-defined]
        return float(bits[min(int((t - self.ramp) / self.bit), bits.size - 1)])

    def thrust(self, t: float, z: float, w: float) -> float:
        """The thrust (N, positive down) at time ``t`` (s) for depth ``z`` (m), rate ``w`` (m/s)."""
        kp, kd = self.gains
        u = -self.vehicle.net_weight + kp * (self.reference(t) - z) - kd * w
        u += self.prbs_thrust * self.prbs(t)
        lo, hi = self.vehicle.thrust_limits
        return min(max(u, lo), hi)


def closed_loop_manoeuvre(
    plan: ClosedLoopExcitation, vehicle: Vehicle | None = None, dt: float = 0.05,
    substeps: int = 10,
) -> Manoeuvre:  # fmt: skip
    """Fly ``plan`` on ``vehicle``'s model (default: the prior) every ``dt`` s (thrust held).

    Returns the :class:`~fuzzysmc.identify.excite.Manoeuvre` (time, command, thrust, the model's
    depth and heave speed), what ``fuzzysmc excite --closed-loop`` writes.

    Raises
    ------
    IdentifyError
        A ``dt`` outside the limits, or a predicted depth above the surface.
    """
    if not (limits.DT_MIN <= dt <= limits.DT_MAX):
        raise IdentifyError(
            [f"dt: must be in [{limits.DT_MIN:g}, {limits.DT_MAX:g}] s, got {dt!r}"]
        )
    v = vehicle if vehicle is not None else plan.vehicle
    p = HeaveParams(v.mass, v.d_l, v.d_q, v.net_weight, 1.0 / v.lag if v.lag > 0 else 0.0)
    h = dt / substeps
    state: tuple[float, ...] = (plan.z_start, 0.0, 0.0) if v.lag > 0 else (plan.z_start, 0.0)
    n = int(round(plan.duration / dt))
    t_out, u_out, z_out, w_out = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    for k in range(n):
        t = k * dt
        z, w = float(state[0]), float(state[1])
        u = plan.thrust(t, z, w)
        t_out[k], u_out[k], z_out[k], w_out[k] = t, u, z, w
        for s in range(substeps):
            state = tuple(float(x) for x in rk4_step(t + s * h, state, h, u, 0.0, p))
    if z_out.min() < -0.5:
        raise IdentifyError(
            [f"depth: the predicted depth reaches {z_out.min():.3g} m (above the surface); "
             "hold deeper or lower the amplitude"]
        )  # fmt: skip
    return Manoeuvre(
        t=t_out,
        command=v.command(u_out),
        thrust=u_out,
        z=z_out,
        w=w_out,
        vehicle=v.name,
        command_unit="N" if v.thruster.is_ideal else "1",
    )
