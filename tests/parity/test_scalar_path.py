"""The python backend's two paths, one run on plain floats and a batch on arrays, give the same bits;
and both agree with the C runtime (``test_parity.py`` compares ``simulate``, i.e. the float path of a
single run, with C on every shipped scenario; here the array path of the same run is compared with
the float path bit for bit, and the generated scalar FIS evaluator with the array evaluator and with
the C runtime's ``fsmc_fis_eval_many``)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc import native
from fuzzysmc.build import build_controller, build_estimator, build_fis
from fuzzysmc.fuzzy import FuzzySystem
from fuzzysmc.fuzzy.presets import gain_system, intercept_system, slope_system
from fuzzysmc.plan import run_spec
from fuzzysmc.reference import RefSample
from fuzzysmc.result import Result
from fuzzysmc.simulate import simulate_runs
from tests.c_runtime import requires_c_runtime

VARIANT = {
    "controller.slope.conjunction": "product",
    "controller.gain.defuzzifier": "max_aggregation",
    "actuator.tau": 0.1,
    "actuator.rate_max": 400.0,
    "actuator.thrust_max": 300.0,
    "plant.mass_amplitude": 0.1,
    "plant.damping_amplitude": 0.2,
    "plant.w0": 0.3,
    "disturbance.amplitude": 4.0,
    "reference.kind": "smooth_step",
    "reference.tau": 3.0,
}


def _both(sc: fuzzysmc.Scenario, controller: object = None) -> tuple[Result, Result]:
    """The scenario's run on floats and on arrays, each with a fresh controller and estimator."""
    timing = sc.simulation.timing
    spec = run_spec(sc)
    out = []
    for floats in (True, False):
        ctrl = controller if controller is not None else build_controller(sc.controller, timing.dt)
        est = build_estimator(sc.estimator, sc.sensor, sc.controller.nominal, timing.dt)
        out.append(
            simulate_runs(
                ctrl,  # type: ignore[arg-type]
                [spec],
                timing,
                phi=sc.controller.phi,
                floats=floats,
                estimator=est,
            )[0]
        )
    return out[0], out[1]


def _assert_same_bits(a: Result, b: Result) -> None:
    assert a.status == b.status and a.n == b.n
    assert a.traces.keys() == b.traces.keys() and a.signals.keys() == b.signals.keys()
    for name in a.traces:
        np.testing.assert_array_equal(a.traces[name], b.traces[name], err_msg=name)
    for name in a.signals:
        np.testing.assert_array_equal(a.signals[name], b.signals[name], err_msg=name)


@pytest.mark.parametrize("name", sorted(fuzzysmc.list_scenarios()))
def test_shipped_scenario_floats_equal_arrays(name: str) -> None:
    """Every shipped scenario (every controller, estimator, sensor, waves, current, payload drop,
    thruster curve and surface among them) gives the same bits on both paths."""
    sc = fuzzysmc.load_scenario(name, overrides={"simulation.t_final": 8.0})
    a, b = _both(sc)
    _assert_same_bits(a, b)


@pytest.mark.parametrize("error", ["z_minus_zd", "zd_minus_z"])
@pytest.mark.parametrize("gating", ["current", "initial", "always"])
@pytest.mark.parametrize("switching", ["sat", "tanh", "sign"])
def test_variant_floats_equal_arrays(error: str, gating: str, switching: str) -> None:
    """The integrator's general path (lag, time-varying mass and damping, sinusoidal disturbance),
    every controller variant."""
    over = dict(VARIANT)
    over.update(
        {
            "controller.error": error,
            "controller.gating": gating,
            "controller.switching": switching,
            "simulation.t_final": 6.0,
        }
    )
    _assert_same_bits(*_both(fuzzysmc.load_scenario("paper_case2_fsmc_all", overrides=over)))


PARTS = {
    "pid": ("paper_case1_smc", {"controller.kind": "pid"}),
    "super_twisting": ("paper_case1_smc", {"controller.kind": "super_twisting"}),
    "integral_smc": ("paper_case1_smc", {"controller.kind": "integral_smc"}),
    "cascaded": ("paper_case1_smc", {"controller.kind": "cascaded", "actuator.thrust_max": 150.0}),
    "difference": ("paper_case1_smc", {"sensor.rate": 20.0, "estimator.kind": "difference"}),
    "levant": ("paper_case1_smc", {"sensor.rate": 20.0, "estimator.kind": "levant"}),
    "kalman": ("suite_sensor_10hz", {"estimator.kind": "kalman"}),
    "model": ("paper_case1_smc", {"sensor.rate": 20.0, "estimator.kind": "model"}),
    "fsmc_model": ("paper_case1_fsmc_all", {"sensor.rate": 50.0, "estimator.kind": "model"}),
    "payload_drop": ("suite_payload_drop", {"plant.payload_drop.time": 2.0}),
    "surface": ("paper_case1_smc", {"plant.surface": True, "plant.z0": 0.5, "plant.w0": -2.0}),
    "everything": (
        "suite_waves",
        dict(
            VARIANT,
            **{
                "controller.kind": "fsmc",
                "disturbance.current.sigma": 0.2,
                "plant.payload_drop.time": 3.0,
                "actuator.deadband": 3.0,
                "plant.linear_damping": 20.0,
                "plant.net_weight": 4.0,
            },
        ),
    ),
}


@pytest.mark.parametrize("part", sorted(PARTS))
def test_every_part_floats_equal_arrays(part: str) -> None:
    """Each controller, estimator and realism part on its own (and all at once) gives the same bits
    on floats as on arrays."""
    name, over = PARTS[part]
    sc = fuzzysmc.load_scenario(name, overrides={**over, "simulation.t_final": 6.0})
    a, b = _both(sc)
    _assert_same_bits(a, b)
    assert a.n >= 60


class _PD:
    """A user controller on arrays (the examples/custom_controller.py shape), no float flag."""

    def reset(self, n_runs: int) -> None:
        self.n = n_runs

    def step(self, t: float, z: np.ndarray, w: np.ndarray, ref: RefSample) -> tuple[object, dict]:
        assert isinstance(z, np.ndarray) and z.shape == (1,)  # the array contract holds
        u = 80.0 * (ref.z_d - z) + 150.0 * (ref.zd_dot - w)
        return u, {"e": ref.z_d - z}


def test_user_controller_on_the_float_loop_equals_arrays() -> None:
    sc = fuzzysmc.load_scenario("paper_case1_smc", overrides={"simulation.t_final": 8.0})
    a, b = _both(sc, _PD())
    _assert_same_bits(a, b)
    assert "e" in a.signals


def test_diverging_run_floats_equal_arrays() -> None:
    sc = fuzzysmc.load_scenario(
        "paper_case1_smc", overrides={"simulation.t_final": 8.0, "plant.depth_limit": 3.0}
    )
    a, b = _both(sc)
    assert a.status == "diverged"
    _assert_same_bits(a, b)


def test_floats_true_refuses_a_batch() -> None:
    sc = fuzzysmc.load_scenario("paper_case1_smc", overrides={"simulation.t_final": 1.0})
    ctrl = build_controller(sc.controller, sc.simulation.dt)
    with pytest.raises(ValueError, match="floats=True"):
        simulate_runs(ctrl, [run_spec(sc)] * 2, sc.simulation.timing, floats=True)


def _systems() -> list[FuzzySystem]:
    sc = fuzzysmc.load_scenario("paper_case1_fsmc_all")
    c = sc.controller
    shipped = [build_fis(c.slope, "slope"), build_fis(c.intercept, "intercept")]
    shipped.append(build_fis(c.gain, "gain"))
    presets = [slope_system(), intercept_system(), gain_system()]
    variants = [
        s.with_options(conjunction="product", defuzzifier="max_aggregation") for s in presets
    ]
    return shipped + presets + variants


def _points(fis: FuzzySystem, n: int = 4000) -> list[np.ndarray]:
    rng = np.random.default_rng(7)
    cols = []
    for variable in fis.inputs:
        lo, hi = variable.universe
        x = rng.uniform(1.5 * lo, 1.5 * hi, n)
        x[:40] = 0.0
        x[40:80] = lo
        x[80:120] = hi
        x[120:160] = math.inf
        x[160:200] = -math.inf
        # the trapezoids' break points and their neighbours
        pts = sorted({p for term in fis._mf[len(cols)] for p in term[:4] if math.isfinite(p)})
        k = 200
        for p in pts:
            for v in (p, math.nextafter(p, math.inf), math.nextafter(p, -math.inf)):
                if k < n:
                    x[k] = v
                    k += 1
        cols.append(rng.permutation(x) if len(cols) else x)
    return cols


@pytest.mark.parametrize("i", range(9))
def test_generated_scalar_fis_equals_array_path(i: int) -> None:
    fis = _systems()[i]
    cols = _points(fis)
    names = fis.input_names
    y_arr = fis.evaluate_array(**dict(zip(names, cols, strict=True)))
    y_sc = np.array(
        [
            fis.evaluate(**{n: float(c[j]) for n, c in zip(names, cols, strict=True)})
            for j in range(len(cols[0]))
        ]
    )
    np.testing.assert_array_equal(y_sc, y_arr)
    # the checked path (NumPy scalars are not floats: no generated code) gives the same bits too
    y_checked = np.array(
        [fis.evaluate(**{n: c[j] for n, c in zip(names, cols, strict=True)}) for j in range(300)]
    )
    np.testing.assert_array_equal(y_checked, y_arr[:300])


@requires_c_runtime()
@pytest.mark.parametrize("i", range(9))
def test_generated_scalar_fis_equals_c(i: int) -> None:
    fis = _systems()[i]
    cols = [np.clip(c, *v.universe) for c, v in zip(_points(fis), fis.inputs, strict=True)]
    names = fis.input_names
    y_c = native.fis_eval(fis.to_arrays(), np.column_stack(cols))
    y_sc = np.array(
        [
            fis.evaluate(**{n: float(c[j]) for n, c in zip(names, cols, strict=True)})
            for j in range(len(cols[0]))
        ]
    )
    np.testing.assert_array_equal(y_sc, y_c)


def test_scalar_fis_errors_unchanged() -> None:
    fis = slope_system()
    with pytest.raises(ValueError, match="'e' is NaN"):
        fis.evaluate(e=math.nan, e_dot=0.0)
    with pytest.raises(fuzzysmc.fuzzy.FuzzyConfigError, match="missing input"):
        fis.evaluate(e=0.0)
    with pytest.raises(fuzzysmc.fuzzy.FuzzyConfigError, match="unexpected input"):
        fis.evaluate(e=0.0, e_dot=0.0, x=1.0)
    assert fis.evaluate(e=np.float64(1.0), e_dot=0.5) == fis.evaluate(e=1.0, e_dot=0.5)


@pytest.mark.parametrize("z", [1e308, -1e308, 0.5])
def test_controller_step_floats_equal_arrays_at_overflow(z: float) -> None:
    """Finite inputs whose error overflows (``e = ±inf``, ``s`` NaN): the float step gives what the
    array step gives (NaN in a FIS input is NaN out, then the step is rejected)."""
    sc = fuzzysmc.load_scenario("paper_case1_fsmc_all", overrides={"controller.gating": "always"})
    ref_f = RefSample(-z, 1e308, 0.0)
    one = np.ones(1)
    ref_a = RefSample(-z * one, 1e308 * one, 0.0 * one)
    cf = build_controller(sc.controller, 0.01)
    cf.reset(1, floats=True)  # type: ignore[call-arg]
    ca = build_controller(sc.controller, 0.01)
    ca.reset(1)
    with np.errstate(over="ignore", invalid="ignore"):  # as inside the simulator
        uf, sf = cf.step(0.0, z, -1e308, ref_f)  # type: ignore[arg-type]
        ua, sa = ca.step(0.0, z * one, -1e308 * one, ref_a)
    assert type(uf) is float
    np.testing.assert_array_equal(np.array([uf]), ua)
    assert sf.keys() == sa.keys()
    for name in sf:
        np.testing.assert_array_equal(np.array([sf[name]]), sa[name], err_msg=name)


def test_scalar_function_orders_inputs_and_propagates_nan() -> None:
    fis = slope_system()
    cols = _points(fis, 500)
    y_arr = fis.evaluate_array(e=cols[0], e_dot=cols[1])
    f, g = fis.scalar_function("e", "e_dot"), fis.scalar_function("e_dot", "e")
    y_f = np.array([f(float(a), float(b)) for a, b in zip(cols[0], cols[1], strict=True)])
    y_g = np.array([g(float(b), float(a)) for a, b in zip(cols[0], cols[1], strict=True)])
    np.testing.assert_array_equal(y_f, y_arr)
    np.testing.assert_array_equal(y_g, y_arr)
    assert math.isnan(f(math.nan, 0.0)) and math.isnan(
        float(fis.evaluate_array(e=math.nan, e_dot=0.0))
    )
    with pytest.raises(fuzzysmc.fuzzy.FuzzyConfigError, match="are not"):
        fis.scalar_function("e")


def test_initial_gate_latches_alike_on_floats_after_a_rejected_step() -> None:
    """Gating "initial": a rejected first step does not latch; the first accepted one does."""
    over = {"controller.gating": "initial"}
    sc = fuzzysmc.load_scenario("paper_case1_fsmc_all", overrides=over)
    cf = build_controller(sc.controller, 0.01)
    cf.reset(1, floats=True)  # type: ignore[call-arg]
    ca = build_controller(sc.controller, 0.01)
    ca.reset(1)
    one = np.ones(1)
    states = [(math.nan, 0.0), (1.0, 0.5), (-3.0, 0.5), (2.0, -0.1)]
    for z, w in states:
        uf, sf = cf.step(0.0, z, w, RefSample(0.0, 0.0, 0.0))  # type: ignore[arg-type]
        ua, sa = ca.step(0.0, z * one, w * one, RefSample(0.0 * one, 0.0 * one, 0.0 * one))
        np.testing.assert_array_equal(np.array([uf]), ua)
        for name in sf:
            np.testing.assert_array_equal(np.array([sf[name]]), sa[name], err_msg=name)
    assert type(cf._latched) is bool and cf._latched  # type: ignore[attr-defined]


class _Sometimes:
    """A float-flag user controller that logs a signal on some steps only, and reuses its dict."""

    accepts_floats = True

    def reset(self, n_runs: int, *, floats: bool = False) -> None:
        self.sig: dict[str, object] = {}

    def step(self, t: float, z: object, w: object, ref: RefSample) -> tuple[object, dict]:
        self.sig.clear()
        self.sig["e"] = ref.z_d - z  # type: ignore[operator]
        if int(round(t * 100)) % 7 == 0:
            self.sig["seventh"] = 0.0 * z + t  # type: ignore[operator]
        return 60.0 * (ref.z_d - z) - 120.0 * w, self.sig  # type: ignore[operator]


def test_signals_on_some_steps_and_a_reused_dict_floats_equal_arrays() -> None:
    sc = fuzzysmc.load_scenario("paper_case1_smc", overrides={"simulation.t_final": 3.0})
    a, b = _both(sc, _Sometimes())
    _assert_same_bits(a, b)
    assert list(a.signals) == ["e", "seventh"]
    assert np.isnan(a.signals["seventh"][1]) and a.signals["seventh"][7] == 0.07
