"""Your own plant in the python backend: a small protocol, integrated by the project's one RK4.

A user plant gives the heave acceleration; the simulator keeps everything else of the closed
loop of ``docs/architecture.md`` (reference, controller, actuator with its rate limit,
saturation, thruster curve and lag, the disturbance ``d(t)``, the surface, the divergence
check) and integrates ``z' = w``, ``w' = plant.acceleration(...)`` with
:func:`fuzzysmc.plants.heave.rk4` at the stage times ``t, t+h/2, t+h/2, t+h``::

    class MyPlant:
        def acceleration(self, t, z, w, u, d):
            return (u - 40.0 * w * abs(w) - d) / 25.0

    fuzzysmc.simulate(scenario, plant=MyPlant())      # the python backend

The scenario's ``[plant]`` still gives ``z0``, ``w0``, ``depth_limit`` and ``surface``; its
``mass`` and damping terms are not used (the controller's nominal model stays the scenario's
``[controller.nominal]``). Runs with a vertical current or a payload drop are refused (their
effect on the model is the model's business: put them in ``acceleration``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol, cast, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.plants.depth import DepthPlant, HeaveBatch, Held
from fuzzysmc.plants.disturbance import Disturbance
from fuzzysmc.plants.heave import rk4

FloatArray = NDArray[np.float64]

__all__ = ["PlantModel", "UserHeaveBatch"]


@runtime_checkable
class PlantModel(Protocol):
    """The user plant protocol: the heave acceleration of a batch of runs.

    Every argument but ``t`` is an array of shape ``(n_runs,)``; return the same shape.
    """

    def acceleration(
        self, t: float, z: FloatArray, w: FloatArray, u: FloatArray, d: FloatArray
    ) -> FloatArray:
        """``w'`` (m/s²) at stage time ``t`` (s) for depth ``z`` (m, positive down), heave speed
        ``w`` (m/s), the thrust on the hull ``u`` (N, positive down, after the thruster curve and
        lag) and the disturbance force ``d`` (N, positive up, as in Eq. 11)."""
        ...


class UserHeaveBatch(HeaveBatch):
    """:class:`~fuzzysmc.plants.depth.HeaveBatch` with the acceleration of a :class:`PlantModel`."""

    def __init__(
        self,
        model: PlantModel,
        plants: Sequence[DepthPlant],
        disturbances: Sequence[Disturbance],
        tau: FloatArray,
    ) -> None:
        if not callable(getattr(model, "acceleration", None)):
            raise TypeError(
                f"plant: {type(model).__name__} has no acceleration(t, z, w, u, d) method "
                "(fuzzysmc.plants.user.PlantModel)"
            )
        for i, (p, d) in enumerate(zip(plants, disturbances, strict=True)):
            if p.payload_drop is not None or d.current is not None:
                raise ValueError(
                    f"plant: run {i} has a payload drop or a current, which a user plant "
                    "models itself (leave plant.payload_drop and disturbance.current off)"
                )
        super().__init__(plants, disturbances, tau)
        self.model = model
        self.fused = False  # advance() steps through this rk4

    def _acc(self, t: float, z: FloatArray, w: FloatArray, u: FloatArray, held: Held) -> FloatArray:
        a = np.asarray(self.model.acceleration(t, z, w, u, self.force(t, held.d)), dtype=np.float64)
        if a.shape != w.shape:
            raise ValueError(
                f"plant: acceleration() returned shape {a.shape}, expected {w.shape} (one per run)"
            )
        return a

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
        """One RK4 step of ``(z, w[, u_a])`` with the user's acceleration (the one :func:`rk4`)."""
        if not self.any_lag:

            def f2(ts: float, x: tuple[FloatArray, ...]) -> tuple[FloatArray, ...]:
                return (x[1], self._acc(ts, x[0], x[1], u, held))

            z2, w2 = rk4(f2, t, (z, w), h)  # type: ignore[arg-type]
            return cast(FloatArray, z2), cast(FloatArray, w2), u_a
        inv_tau = self.inv_tau

        def f3(ts: float, x: tuple[FloatArray, ...]) -> tuple[FloatArray, ...]:
            thrust = self.thrust(x[2], u)
            return (x[1], self._acc(ts, x[0], x[1], thrust, held), (u - x[2]) * inv_tau)

        z3, w3, u3 = rk4(f3, t, (z, w, u_a), h)  # type: ignore[arg-type]
        return cast(FloatArray, z3), cast(FloatArray, w3), cast(FloatArray, u3)
