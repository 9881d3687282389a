"""The sensor's transport delay (``[sensor] delay``): a closed form on both backends, a mixed batch,
its validation, and the C header's capacity stated once with the Python constant."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc.plants.sensors import MAX_DELAY_STEPS, DepthSensor, delay_steps
from fuzzysmc.scenario import ScenarioError
from tests.c_runtime import requires_c_runtime

ROOT = Path(__file__).resolve().parents[2]
Z0, W0 = 1.0, 0.5  # m, m/s: with no force the depth is the ramp z(t) = Z0 + W0 t
DT, DEC = 0.1, 2  # s control period, control periods per sample (5 Hz sensor)

#: A vehicle coasting at W0 with no force on it (no damping, weight or noise, a PID of zero gains),
#: an exact sensor at 5 Hz and the Kalman filter: the reading is a closed form of the delay.
COAST: dict[str, Any] = {
    "plant.z0": Z0,
    "plant.w0": W0,
    "plant.damping": 0.0,
    "disturbance.sigma": 0.0,
    "controller.kind": "pid",
    "controller.pid.kp": 0.0,
    "controller.pid.ki": 0.0,
    "controller.pid.kd": 0.0,
    "sensor.rate": 1.0 / (DEC * DT),
    "sensor.noise_std": 0.0,
    "sensor.quantisation": 0.0,
    "simulation.t_final": 4.0,
}


def _coast(delay: float, backend: str) -> fuzzysmc.Result:
    sc = fuzzysmc.load_scenario("suite_sensor_10hz", overrides={**COAST, "sensor.delay": delay})
    return fuzzysmc.simulate(sc, backend=backend)


def _expected(d: int, n: int) -> tuple[np.ndarray, np.ndarray]:
    """The reading the estimator gets (m) and where it is fresh, for a delay of ``d`` periods:
    the sample of step ``m = DEC floor((k - d) / DEC)`` (step 0 while ``k < d``)."""
    k = np.arange(n)
    m = np.where(k >= d, DEC * ((k - d) // DEC), 0)
    fresh = (k >= d) & ((k - d) % DEC == 0)
    return Z0 + W0 * DT * m, fresh


@pytest.mark.parametrize("backend", ["python", pytest.param("c", marks=requires_c_runtime())])
@pytest.mark.parametrize(("delay", "d"), [(0.0, 0), (0.1, 1), (0.3, 3), (0.34, 3), (0.36, 4)])
def test_a_delayed_reading_arrives_exactly_d_periods_later(
    backend: str, delay: float, d: int
) -> None:
    res = _coast(delay, backend)
    n = res.time.size
    np.testing.assert_allclose(res.traces["z"], Z0 + W0 * res.time, rtol=0, atol=1e-12)
    y, fresh = _expected(d, n)
    np.testing.assert_allclose(res.traces["z_meas"], y, rtol=0, atol=1e-12)
    # the filter corrects on fresh readings only (its innovation is NaN between them), and its
    # first call initialises from the reading without a correction
    fresh[0] = False
    assert np.array_equal(np.isfinite(res.signals["est_innovation"]), fresh)


def test_the_delay_shifts_the_reading_of_a_closed_loop() -> None:
    """With the same plant motion (no force), the delayed reading is the undelayed one d late."""
    now, late = _coast(0.0, "python"), _coast(0.5, "python")
    np.testing.assert_array_equal(late.traces["z_meas"][5:], now.traces["z_meas"][:-5])
    np.testing.assert_array_equal(late.traces["z_meas"][:5], now.traces["z_meas"][0])


@pytest.mark.parametrize("backend", ["python", pytest.param("c", marks=requires_c_runtime())])
def test_a_batch_of_mixed_delays_is_each_run_alone(backend: str) -> None:
    base = fuzzysmc.load_scenario("suite_sensor_10hz", overrides={"simulation.t_final": 10.0})
    scs = [base.with_overrides({"sensor.delay": x, "seed": i}) for i, x in enumerate((0, 0.3, 0.7))]
    batch = fuzzysmc.simulate_many(scs, backend=backend)
    for sc, res in zip(scs, batch, strict=True):
        alone = fuzzysmc.simulate(sc, backend=backend)
        for name in ("z", "z_meas", "z_hat", "w_hat", "u_sat"):
            np.testing.assert_allclose(res.traces[name], alone.traces[name], rtol=1e-12, atol=0)
    assert not np.array_equal(batch[0].traces["z"], batch[2].traces["z"])


def test_no_delay_is_the_sensor_without_it() -> None:
    base = fuzzysmc.load_scenario("suite_sensor_10hz", overrides={"simulation.t_final": 10.0})
    a = fuzzysmc.simulate(base, backend="python")
    b = fuzzysmc.simulate(base.with_overrides({"sensor.delay": 0.04}), backend="python")  # 0 steps
    for name in a.traces:
        np.testing.assert_array_equal(a.traces[name], b.traces[name], err_msg=name)


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (-0.1, "sensor.delay"),
        (math.inf, "sensor.delay"),
        (math.nan, "sensor.delay"),
        ("soon", "sensor.delay"),
        (100.1, "sensor.delay = 100.1 s is 1001 control periods"),
    ],
)
def test_a_bad_delay_names_the_key_and_value(value: object, message: str) -> None:
    with pytest.raises(ScenarioError, match=re.escape(message)):
        fuzzysmc.load_scenario("suite_sensor_10hz", overrides={"sensor.delay": value})


def test_the_largest_delay_is_accepted_and_the_cap_is_the_c_headers() -> None:
    assert delay_steps(MAX_DELAY_STEPS * DT, DT) == MAX_DELAY_STEPS
    with pytest.raises(ValueError, match="at most 1000"):
        DepthSensor(delay=0.5).delay_steps(0.0001)
    with pytest.raises(ValueError, match="delay"):
        DepthSensor(delay=-1.0)
    header = (ROOT / "runtime" / "include" / "fsmc" / "sim_batch.h").read_text(encoding="utf-8")
    cap = re.search(r"#define FSMC_SIM_MAX_SENSOR_DELAY (\d+)", header)
    assert cap is not None and int(cap.group(1)) == MAX_DELAY_STEPS


@requires_c_runtime()
def test_the_c_runtime_rejects_a_delay_beyond_its_line() -> None:
    """The C check itself (a binding caller that bypasses the scenario's validation)."""
    from fuzzysmc import native

    clib = native.load_library()
    runs = native.make_runs(2, clib)
    runs["plant"]["mass"] = 50.0
    runs["plant"]["damping"] = 250.0
    runs["ref"]["z_final"] = 1.0
    runs["sensor_delay_steps"] = [MAX_DELAY_STEPS, MAX_DELAY_STEPS + 1]
    est = {"kind": "difference"}
    with pytest.raises(ValueError, match=r"runs \[1\] rejected by fsmc_sim_run_check"):
        native.run_batch(
            {"kind": "pid", "kp": 1.0}, runs, None, 10, 0.1, 1, "metrics", estimator=est
        )
    out = native.run_batch(
        {"kind": "pid", "kp": 1.0}, runs[:1], None, 10, 0.1, 1, "metrics", estimator=est
    )
    assert int(out["status"][0]) == 0
