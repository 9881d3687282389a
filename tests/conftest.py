"""Shared fixtures and helpers for the test suite."""

from __future__ import annotations

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc.reference import RefSample


class ConstantThrust:
    """A user-defined controller: constant thrust (N), for plant and integrator tests."""

    def __init__(self, u: float) -> None:
        self.u = u
        self.n = 1

    def reset(self, n_runs: int) -> None:
        self.n = n_runs

    def step(
        self, t: float, z: np.ndarray, w: np.ndarray, ref: RefSample
    ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        return np.full(z.shape, self.u), {}


@pytest.fixture
def quiet_case1() -> fuzzysmc.Scenario:
    """Paper case 1 conventional SMC without disturbance, 30 s."""
    return fuzzysmc.load_scenario(
        "paper_case1_smc", overrides={"disturbance.sigma": 0.0, "simulation.t_final": 30.0}
    )
