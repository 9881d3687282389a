"""The shaped reference, offset removal and thrust reversals: python and C backends bit for bit,
and the C metrics struct's reversals against the python metric (every fuzzy variant and SMC)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc import cbackend
from fuzzysmc.design import CONTROLLERS, design
from fuzzysmc.design_rate import Loop
from fuzzysmc.plan import run_spec
from tests.c_runtime import requires_c_runtime

pytestmark = requires_c_runtime()


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_python_and_c_agree_on_the_rate_aware_design(controller: str) -> None:
    sc = design(
        "bluerov2_heavy", step=2.0, controller=controller, loop=Loop(20.0, 10.0, 0.15)
    ).scenario
    plant = dataclasses.replace(sc.plant, net_weight=sc.plant.net_weight + 3.0)
    results = {}
    for backend in ("python", "c"):
        sim = dataclasses.replace(sc.simulation, t_final=30.0, backend=backend)
        results[backend] = fuzzysmc.simulate(dataclasses.replace(sc, plant=plant, simulation=sim))
    py, c = results["python"], results["c"]
    for name in ("z", "w", "z_d", "zd_dot", "u_cmd", "u_applied"):
        np.testing.assert_allclose(c.traces[name], py.traces[name], rtol=1e-9, atol=1e-12)
    assert np.max(py.traces["zd_dot"]) > 0.0  # shaped
    assert fuzzysmc.compute_metrics(c).reversals == fuzzysmc.compute_metrics(py).reversals


def test_c_metrics_struct_reversals_match_python() -> None:
    """The online accumulator (fsmc_sim_metrics_t.reversals) counts the produced thrust's sign
    changes as the python metric does, here through the vehicle's dead-band while chattering."""
    sc = design("bluerov2_heavy", step=1.0, controller="smc", loop=Loop(20.0)).scenario
    sc = dataclasses.replace(
        sc,
        controller=dataclasses.replace(sc.controller, phi=0.001, offset=None),
        simulation=dataclasses.replace(sc.simulation, t_final=20.0),
    )
    scs = [sc.with_overrides({"seed": s}) for s in range(3)]
    online = cbackend.simulate_metrics(
        sc.controller, [run_spec(s) for s in scs], sc.simulation.timing, estimator=sc.estimator
    )
    for s, m in zip(scs, online, strict=True):
        ref = fuzzysmc.compute_metrics(fuzzysmc.simulate(s, backend="python"))
        assert m.reversals == pytest.approx(ref.reversals, rel=1e-12)
        assert m.reversals > 30.0
