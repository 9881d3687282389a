"""Run a user-defined controller (a PD law written here) on the python backend.

Any object with ``reset(n_runs)`` and ``step(t, z, w, ref) -> (u, signals)`` works; arrays have shape
``(n_runs,)``. Run: ``python examples/custom_controller.py``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

import fuzzysmc
from fuzzysmc.reference import RefSample


class PD:
    """``u = kp (z_d - z) + kd (zd_dot - w)`` in N, with gains in N/m and N s/m."""

    def __init__(self, kp: float = 80.0, kd: float = 150.0) -> None:
        self.kp, self.kd = kp, kd

    def reset(self, n_runs: int) -> None:
        """Stateless: nothing to reset."""

    def step(
        self, t: float, z: NDArray[np.float64], w: NDArray[np.float64], ref: RefSample
    ) -> tuple[NDArray[np.float64], dict[str, NDArray[np.float64]]]:
        """Thrust (N) and no extra signals."""
        return self.kp * (ref.z_d - z) + self.kd * (ref.zd_dot - w), {}


def main(t_final: float = 60.0) -> fuzzysmc.Metrics:
    """Simulate the PD controller on paper case 1 and return its metrics."""
    sc = fuzzysmc.load_scenario("paper_case1_smc", overrides={"simulation.t_final": t_final})
    res = fuzzysmc.simulate(sc, controller=PD())
    m = fuzzysmc.compute_metrics(res)
    print(f"PD: final depth {res.z[-1]:.3f} m, IAE {m.iae:.2f} m s")
    return m


if __name__ == "__main__":
    main()
