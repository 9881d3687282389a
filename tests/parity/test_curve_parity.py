"""Python vs C for the thruster curve: ``ThrusterCurve.thrust_at``/``command`` against the runtime's
``fsmc_curve_thrust``/``fsmc_curve_command`` point by point, and a closed loop through the
allocation (a BlueROV2 Heavy on the T200 curve with a sagging battery) in both backends."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc.native import load_library
from fuzzysmc.scenario import scenario_from_dict
from fuzzysmc.vehicles.curve import t200
from tests.c_runtime import requires_c_runtime

pytestmark = requires_c_runtime()


def _c_curve(lib: Any) -> tuple[Any, list[Any]]:
    curve = t200()
    ffi = lib.ffi
    keep = [
        ffi.new("fsmc_real_t[]", curve.commands.tolist()),
        ffi.new("fsmc_real_t[]", curve.voltages.tolist()),
        ffi.new("fsmc_real_t[]", curve.thrust.reshape(-1).tolist()),
    ]
    s = ffi.new("fsmc_curve_t *")
    s.n_cmd, s.n_volt = curve.commands.size, curve.voltages.size
    s.cmd, s.volt, s.thrust = keep
    return s, keep


def test_c_curve_and_inverse_equal_python() -> None:
    clib = load_library()
    if clib.real_dtype != np.float64:
        pytest.skip("a float build: parity is checked in double precision")
    s, _keep = _c_curve(clib)
    curve = t200()
    rng = np.random.default_rng(20190914)  # recorded seed
    c = np.concatenate([rng.uniform(-1.2, 1.2, 3000), curve.commands, [0.0, -1.0, 1.0]])
    v = np.concatenate([rng.uniform(9.0, 21.0, 3000), np.full(204, 14.8)])
    py = curve.thrust_at(c, v)
    cc = np.array([clib.lib.fsmc_curve_thrust(s, a, b) for a, b in zip(c, v, strict=True)])
    np.testing.assert_allclose(cc, py, rtol=1e-12, atol=1e-12)
    f = np.concatenate([rng.uniform(-60.0, 75.0, 3000), py[:204], [0.0, 0.3, -0.3]])
    vf = np.concatenate([v[:3000], v[:204], [14.8, 14.8, 14.8]])
    for blend in (0.0, 0.5):
        py_c = curve.command(f, vf, blend)
        c_c = np.array(
            [clib.lib.fsmc_curve_command(s, a, b, blend) for a, b in zip(f, vf, strict=True)]
        )
        np.testing.assert_allclose(c_c, py_c, rtol=1e-12, atol=1e-12)
    assert np.isnan(clib.lib.fsmc_curve_thrust(s, float("nan"), 14.8))


def _heavy(extra: dict[str, Any]) -> fuzzysmc.Scenario:
    data: dict[str, Any] = {
        "name": "heavy_t200",
        "vehicle": "bluerov2_heavy",
        "reference": {"kind": "step", "z_start": 0.0, "z_final": 2.0},
        "controller": {"kind": "smc", "lam": 0.3, "k": 20.0, "phi": 0.05},
        "disturbance": {"sigma": 2.0, "hold": 0.1},
        "simulation": {"dt": 0.02, "t_final": 12.0, "substeps": 4},
        "actuator": {"curve": "vehicle", **extra},
    }
    return scenario_from_dict(data)


@pytest.mark.parametrize(
    "extra",
    [
        {},
        {"supply_voltage": 16.4, "supply_voltage_end": 13.1},
        {"supply_voltage": 16.4, "supply_voltage_end": 13.1, "allocation_voltage": 14.8},
    ],
)
def test_closed_loop_through_the_curve_python_equals_c(extra: dict[str, Any]) -> None:
    sc = _heavy(extra)
    assert sc.actuator.curve == "t200" and sc.actuator.thrusters == 4
    py = fuzzysmc.simulate(sc, backend="python")
    c = fuzzysmc.simulate(sc, backend="c")
    assert c.meta["backend"] == "c"
    for k, v in py.traces.items():
        np.testing.assert_allclose(c.traces[k], v, rtol=1e-9, atol=1e-12, err_msg=k)
    # the thrust produced is the curve's: never beyond 4 T200 at the run's voltages
    back, fwd = t200().limits(max(sc.actuator.supply_voltage, sc.actuator.voltage_end()))
    u_a = py.traces["u_applied"]
    assert np.all(u_a <= 4 * fwd + 1e-9) and np.all(u_a >= 4 * back - 1e-9)
    assert np.any(np.abs(u_a - py.traces["u_sat"]) > 1e-3)  # the curve is in the loop
