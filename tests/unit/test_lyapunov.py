"""The sliding condition s s' <= -η|s| outside the boundary layer (Theorem 1), with K from the check."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzysmc
from fuzzysmc.plants.depth import heave_acceleration
from fuzzysmc.reference import RefSample


@settings(max_examples=300, deadline=None)
@given(
    error=st.sampled_from(["z_minus_zd", "zd_minus_z"]),
    m_true=st.floats(45.0, 55.0),
    c_true=st.floats(225.0, 275.0),
    frac_z=st.floats(-1.0, 1.0),
    frac_w=st.floats(-1.0, 1.0),
    frac_d=st.floats(-1.0, 1.0),
    fuzzy_slope=st.booleans(),
)
def test_sliding_condition_outside_boundary_layer(
    error: str,
    m_true: float,
    c_true: float,
    frac_z: float,
    frac_w: float,
    frac_d: float,
    fuzzy_slope: bool,
) -> None:
    base = "paper_case1_fsmc_slope" if fuzzy_slope else "paper_case1_smc"
    sc = fuzzysmc.load_scenario(
        base,
        overrides={
            "controller.error": error,
            "plant.mass": 50.0,
            "plant.mass_amplitude": 0.1,
            "plant.damping": 250.0,
            "plant.damping_amplitude": 0.1,
            "disturbance.bound": 15.0,
        },
    )
    chk = fuzzysmc.check_gain(sc)
    sc = sc.with_overrides({"controller.k": chk.k_required * 1.0001})
    ctrl = fuzzysmc.build_controller(sc.controller, sc.simulation.dt)
    ctrl.reset(1)
    z = np.array([10.0 + frac_z * 10.0])
    w = np.array([frac_w * chk.w_max])
    ref = RefSample(np.array([10.0]), np.zeros(1), np.zeros(1))
    u, sig = ctrl.step(0.0, z, w, ref)
    d = np.array([frac_d * 15.0])
    acc = heave_acceleration(w, u, d, np.array([m_true]), np.array([c_true]))
    sgn = 1.0 if error == "z_minus_zd" else -1.0
    # s' = e'' + lam e' with lam held over the step (the paper's proofs treat it as constant)
    s_dot = sgn * acc + sig["lam"] * sgn * w
    s = sig["s"]
    eta = sc.controller.eta
    if abs(s[0]) > sc.controller.phi:
        assert s[0] * s_dot[0] <= -eta * abs(s[0]) + 1e-9
