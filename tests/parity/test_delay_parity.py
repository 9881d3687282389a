"""Python reference vs C runtime with the sensor's transport delay (``[sensor] delay``): every trace
and signal of a closed loop agrees to 1e-9 relative (the helpers of the realism parity)."""

from __future__ import annotations

import pytest

import fuzzysmc
from fuzzysmc.design import design
from fuzzysmc.design_rate import Loop
from fuzzysmc.scenario import EstimatorSpec
from tests.c_runtime import requires_c_runtime
from tests.parity.test_realism_parity import RTOL, _both, _compare

pytestmark = requires_c_runtime()


@pytest.mark.parametrize("estimator", ["difference", "kalman", "model"])
@pytest.mark.parametrize("delay", [0.2, 0.75])
def test_a_delayed_sensor_agrees(estimator: str, delay: float) -> None:
    py, c = _both(
        "suite_sensor_10hz",
        {"sensor.delay": delay, "simulation.dt": 0.05, "simulation.substeps": 50},
        EstimatorSpec(kind=estimator),  # type: ignore[arg-type]
    )
    assert _compare(py, c, f"delay {delay} s, {estimator}") <= RTOL


def test_the_designed_20_hz_loop_with_its_delay_agrees() -> None:
    """The design of docs/vehicles.md at 20 Hz, its 10 Hz sensor 0.15 s late, on the T200 curve."""
    d = design(
        "bluerov2_heavy", loop=Loop(rate=20.0, sensor_rate=10.0, delay=0.15, estimator="kalman")
    )
    assert d.scenario.sensor is not None and d.scenario.sensor.delay == 0.15
    sc = d.scenario.with_overrides({"simulation.t_final": 40.0})
    py = fuzzysmc.simulate(sc, backend="python")
    c = fuzzysmc.simulate(sc, backend="c")
    assert _compare(py, c, "designed 20 Hz") <= RTOL
