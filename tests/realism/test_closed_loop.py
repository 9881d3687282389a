"""The realism extensions inside the closed loop: sensor, estimator, thruster curve, payload drop,
current and waves, and bit-identity of everything that does not use them."""

from __future__ import annotations

import math

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc.build import build_controller
from fuzzysmc.estimators import KalmanCA
from fuzzysmc.plants import Actuator, Current, DepthPlant, DepthSensor, Disturbance, PayloadDrop
from fuzzysmc.plants.waves import Waves
from fuzzysmc.reference import Reference, RefSample
from fuzzysmc.simulate import RunSpec, Timing, simulate_runs
from tests.conftest import ConstantThrust
from tests.realism._reference_simulate import reference_simulate_runs

SHORT = {"simulation.t_final": 3.0}


def assert_same(a: fuzzysmc.Result, b: fuzzysmc.Result) -> None:
    assert a.status == b.status
    np.testing.assert_array_equal(a.time, b.time)
    assert set(a.traces) == set(b.traces) and set(a.signals) == set(b.signals)
    for name in a.traces:
        np.testing.assert_array_equal(a.traces[name], b.traces[name], err_msg=name)
    for name in a.signals:
        np.testing.assert_array_equal(a.signals[name], b.signals[name], err_msg=name)


def spec_of(sc: fuzzysmc.Scenario) -> RunSpec:
    return RunSpec(sc.plant, sc.actuator, sc.disturbance, sc.reference, sc.seed, sensor=sc.sensor)


@pytest.mark.parametrize(
    ("name", "overrides"),
    [
        ("paper_case1_smc", {}),
        ("paper_case2_fsmc_all", {}),
        ("paper_case1_fsmc_gain", {"actuator.thrust_max": 60.0, "actuator.rate_max": 400.0}),
        ("paper_case1_smc", {"actuator.tau": 0.2, "disturbance.amplitude": 3.0}),
        ("paper_case2_smc", {"plant.mass_amplitude": 0.1, "plant.damping_amplitude": 0.1}),
        ("paper_case1_smc", {"controller.kind": "pid"}),
    ],
)
def test_old_path_is_bit_identical(name: str, overrides: dict[str, object]) -> None:
    sc = fuzzysmc.load_scenario(name, overrides={**SHORT, **overrides})
    timing = sc.simulation.timing
    new = simulate_runs(build_controller(sc.controller, timing.dt), [spec_of(sc)], timing, phi=0.01)
    old = reference_simulate_runs(
        build_controller(sc.controller, timing.dt), [spec_of(sc)], timing, phi=0.01
    )
    assert_same(new[0], old[0])


def test_neutral_extensions_and_mixed_batches_are_bit_identical() -> None:
    base = fuzzysmc.load_scenario("paper_case1_smc", overrides=SHORT)
    neutral = base.with_overrides(
        {
            "plant.payload_drop.delta_mass": 0.0,
            "plant.payload_drop.delta_buoyancy": 0.0,
            "plant.payload_drop.time": 1.0,
            "disturbance.current.mean": 0.0,
            "disturbance.current.sigma": 0.0,
        }
    )
    wavy = base.with_overrides({"disturbance.waves.hs": 1.5, "seed": 4})
    curvy = base.with_overrides(
        {"actuator.deadband": 3.0, "actuator.thrust_map": [[-1, -1], [1, 2]]}
    )
    alone = fuzzysmc.simulate(base, backend="python")
    batch = fuzzysmc.simulate_many([base, neutral, wavy, curvy], backend="python")
    assert_same(batch[0], alone)
    np.testing.assert_array_equal(batch[1].z, alone.z)
    np.testing.assert_array_equal(batch[1].u_sat, alone.u_sat)
    np.testing.assert_array_equal(batch[1].d, alone.d)
    for sc, res in zip((wavy, curvy), batch[2:], strict=True):
        assert_same(res, fuzzysmc.simulate(sc, backend="python"))


# --------------------------------------------------------------------------------------------------
# Sensor and estimator
# --------------------------------------------------------------------------------------------------


def test_sensor_samples_quantises_biases_and_holds() -> None:
    sc = fuzzysmc.load_scenario(
        "paper_case1_smc",
        overrides={
            **SHORT,
            "sensor.rate": 10.0,
            "sensor.noise_std": 0.0,
            "sensor.bias": 0.013,
            "sensor.quantisation": 0.01,
            "estimator.kind": "kalman",
        },
    )
    res = fuzzysmc.simulate(sc, backend="python")
    k = np.arange(res.n)
    fresh = k % 10 == 0
    expect = 0.01 * np.floor((res.z[fresh] + 0.013) / 0.01 + 0.5)
    np.testing.assert_allclose(res.z_meas[fresh], expect, rtol=0, atol=1e-15)
    held = np.maximum.accumulate(np.where(fresh, k, 0))
    np.testing.assert_array_equal(res.z_meas, res.z_meas[held])
    assert {"z_meas", "z_hat", "w_hat"} <= set(res.traces)
    assert {"est_nis", "est_innovation", "est_accel", "est_w_std"} <= set(res.signals)


def test_sensor_noise_has_its_own_stream() -> None:
    over = {
        **SHORT,
        "sensor.noise_std": 0.02,
        "sensor.quantisation": 0.0,
        "estimator.kind": "levant",
    }
    sc = fuzzysmc.load_scenario("paper_case1_smc", overrides=over)
    res = fuzzysmc.simulate(sc, backend="python")
    nu = np.random.default_rng([sc.seed, 1]).standard_normal(res.n)
    np.testing.assert_allclose(res.z_meas - res.z, 0.02 * nu, rtol=0, atol=1e-12)
    # the disturbance noise (stream 0) is the one of the scenario without a sensor
    plain = fuzzysmc.simulate(
        sc.with_overrides({"sensor.enabled": False, "estimator.kind": "none"})
    )
    np.testing.assert_array_equal(res.d, plain.d)


class Recorder:
    """Records what the controller is given; PD-like law so that the loop stays bounded."""

    def __init__(self) -> None:
        self.z: list[np.ndarray] = []
        self.w: list[np.ndarray] = []

    def reset(self, n_runs: int) -> None:
        self.z, self.w = [], []

    def step(
        self, t: float, z: np.ndarray, w: np.ndarray, ref: RefSample
    ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        self.z.append(z.copy())
        self.w.append(w.copy())
        return 40.0 * (ref.z_d - z) - 200.0 * w, {}


def test_controller_acts_on_the_estimates() -> None:
    timing = Timing(dt=0.01, t_final=4.0, substeps=10)
    runs = [
        RunSpec(DepthPlant(), Actuator(), Disturbance(), Reference(), seed, sensor=DepthSensor())
        for seed in (1, 2)
    ]
    ctrl = Recorder()
    res = simulate_runs(ctrl, runs, timing, estimator=KalmanCA(timing.dt))
    for i, r in enumerate(res):
        np.testing.assert_array_equal(np.array(ctrl.z)[:, i], r.z_hat)
        np.testing.assert_array_equal(np.array(ctrl.w)[:, i], r.w_hat)
        assert not np.array_equal(r.w_hat, r.w)
        assert np.sqrt(np.mean((r.w_hat - r.w)[100:] ** 2)) < 0.1


def test_estimator_without_sensor_sees_the_exact_depth() -> None:
    sc = fuzzysmc.load_scenario("paper_case1_smc", overrides={**SHORT, "estimator.kind": "model"})
    res = fuzzysmc.simulate(sc, backend="python")
    np.testing.assert_array_equal(res.z_meas, res.z)


def test_sensor_needs_an_estimator() -> None:
    spec = RunSpec(DepthPlant(), Actuator(), Disturbance(), Reference(), 1, sensor=DepthSensor())
    with pytest.raises(ValueError, match="sensor but no estimator"):
        simulate_runs(ConstantThrust(0.0), [spec], Timing(t_final=0.1))


# --------------------------------------------------------------------------------------------------
# Thruster, payload, current, waves
# --------------------------------------------------------------------------------------------------


def test_actuator_thrust_curve_values() -> None:
    act = Actuator(deadband=2.0, thrust_map=((-100.0, -80.0), (0.0, 0.0), (100.0, 100.0)))
    u = np.array([-200.0, -102.0, -52.0, -2.0, -1.0, 0.0, 1.5, 2.0, 52.0, 102.0])
    np.testing.assert_allclose(
        act.thrust(u), [-80.0, -80.0, -40.0, 0.0, 0.0, 0.0, 0.0, 0.0, 50.0, 100.0], atol=1e-12
    )
    assert not act.is_ideal and Actuator().is_ideal and Actuator(deadband=1.0).has_thruster_curve


def _open_loop(u: float, **kw: object) -> fuzzysmc.Result:
    plant = kw.pop("plant", DepthPlant(damping=0.0))
    runs = [RunSpec(plant, kw.pop("actuator", Actuator()), Disturbance(sigma=0.0), Reference(), 1)]  # type: ignore[arg-type]
    timing = Timing(dt=0.01, t_final=float(kw.pop("t_final", 2.0)), substeps=10)  # type: ignore[arg-type]
    return simulate_runs(ConstantThrust(u), runs, timing)[0]


def test_deadband_and_map_in_the_loop() -> None:
    res = _open_loop(1.5, actuator=Actuator(deadband=2.0))
    assert np.all(res.u_applied == 0.0) and np.all(res.z == 0.0) and np.all(res.u_sat == 1.5)
    table = ((-100.0, -80.0), (0.0, 0.0), (100.0, 100.0))
    res = _open_loop(-50.0, actuator=Actuator(thrust_map=table))
    np.testing.assert_allclose(res.u_applied, -40.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(res.w[-1], -40.0 / 50.0 * res.time[-1], rtol=1e-12)
    res = _open_loop(-50.0, actuator=Actuator(thrust_map=table, tau=0.1), t_final=1.0)
    np.testing.assert_allclose(res.u_applied[-1], -40.0 * (1.0 - math.exp(-0.99 / 0.1)), rtol=1e-6)


@pytest.mark.parametrize("t_drop", [1.0, 1.0053])
def test_payload_drop_acts_from_the_right_substep(t_drop: float) -> None:
    u, m0, dm, db, h = 10.0, 50.0, -2.0, 17.0, 0.001
    plant = DepthPlant(damping=0.0, payload_drop=PayloadDrop(t_drop, dm, db))
    res = _open_loop(u, plant=plant)
    j_drop = math.ceil(t_drop / h - 1e-9)
    a0, a1 = u / m0, (u - db) / (m0 + dm)
    j = np.arange(res.n) * 10  # first sub-step of each control period
    expect_w = np.where(j <= j_drop, a0 * j * h, a0 * j_drop * h + a1 * (j - j_drop) * h)
    np.testing.assert_allclose(res.w, expect_w, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(res.d, np.where(j >= j_drop, db, 0.0))
    assert plant.mass_bounds == (48.0, 50.0)


def test_gauss_markov_statistics() -> None:
    cur = Current(mean=0.05, sigma=0.2, time_constant=5.0, hold=0.1)
    v = np.concatenate([cur.draw(seed, 20000) for seed in range(10)]).reshape(10, -1)
    assert float(v.mean()) == pytest.approx(0.05, abs=0.02)  # 10 runs × 40 correlation times
    assert float(v.std()) == pytest.approx(0.2, rel=0.05)
    dv = v - 0.05
    rho = float(np.mean(dv[:, 1:] * dv[:, :-1]) / np.mean(dv * dv))
    assert rho == pytest.approx(math.exp(-0.1 / 5.0), abs=0.005)
    np.testing.assert_array_equal(cur.draw(3, 50), cur.draw(3, 50))


def test_vertical_current_drags_the_vehicle_along() -> None:
    """u = 0, d = 0: w_rel' = -(c/m) w_rel |w_rel| from w_rel(0) = -v_c, so w = v_c - 1/(1/v_c + c t/m)."""
    cur = Current(mean=0.1, sigma=0.0)
    runs = [RunSpec(DepthPlant(), Actuator(), Disturbance(sigma=0.0, current=cur), Reference(), 1)]
    res = simulate_runs(ConstantThrust(0.0), runs, Timing(dt=0.01, t_final=30.0, substeps=10))[0]
    t = res.time
    np.testing.assert_allclose(res.w, 0.1 - 1.0 / (10.0 + 5.0 * t), rtol=0, atol=1e-9)
    np.testing.assert_array_equal(res.traces["current"], 0.1)


def test_wave_force_enters_d_at_the_vehicle_depth() -> None:
    waves = Waves(hs=2.0, tp=7.0, n_components=16)
    runs = [RunSpec(DepthPlant(), Actuator(), Disturbance(sigma=0.0, waves=waves), Reference(), 9)]
    ctrl = build_controller(fuzzysmc.load_scenario("paper_case1_smc").controller, 0.01)
    res = simulate_runs(ctrl, runs, Timing(dt=0.01, t_final=5.0, substeps=10))[0]
    comp = waves.components(9)
    np.testing.assert_allclose(res.d, comp.force(res.time, res.z), rtol=1e-12, atol=1e-12)
    assert float(np.std(res.d)) > 1.0


@pytest.mark.parametrize(
    "name",
    [
        "suite_realistic_thrust",
        "suite_sensor_10hz",
        "suite_waves",
        "suite_current",
        "suite_payload_drop",
    ],
)
def test_shipped_suite_scenarios_run(name: str) -> None:
    sc = fuzzysmc.load_scenario(name, overrides={"simulation.t_final": 3.0})
    res = fuzzysmc.simulate(sc, backend="python")
    assert res.status == "ok"
    assert np.all(np.isfinite(res.z)) and res.z[-1] > 0.0
    assert ("w_hat" in res.traces) == (sc.sensor is not None)
