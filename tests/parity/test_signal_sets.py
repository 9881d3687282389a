"""The signals of each controller and estimator kind are stated once, by the C runtime
(``fsmc_sim_ctrl_signals``, ``fsmc_sim_est_signals``, ``fsmc_sim_signal_name`` in
``runtime/src/sim_signals.c``): the Python reference logs exactly those, ``fsmc_sim_batch`` fills
exactly those, the two backends' results carry the same signal names, and every kind's one
output struct ``fsmc_ctrl_out_t`` holds exactly them (NaN where the kind has none).
"""

from __future__ import annotations

import inspect
import typing

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc import cbackend
from fuzzysmc.build import build_controller, build_estimator
from fuzzysmc.estimators import EstimatorKind
from fuzzysmc.native import ControllerState
from fuzzysmc.native.layout import leaf_fields
from fuzzysmc.plan import run_spec
from fuzzysmc.reference import RefSample
from fuzzysmc.scenario import ControllerKind, Scenario
from tests.c_runtime import requires_c_runtime

pytestmark = requires_c_runtime()

CONTROLLER_KINDS = typing.get_args(ControllerKind)
ESTIMATOR_KINDS = typing.get_args(EstimatorKind)
# Signals of the plant, reference, actuator, sensor and current: logged for every kind, so in
# neither table (the independent statement this test holds the table against).
PLANT_SIGNALS = {"z", "w", "z_d", "zd_dot", "u_c", "u_s", "u_a", "d"}
PLANT_SIGNALS |= {"z_meas", "z_hat", "w_hat", "current", "surfaced"}  # traces, not signals


def _scenario(kind: str, est_kind: str = "none", t_final: float = 1.0) -> Scenario:
    base = "paper_case1_fsmc_all" if kind == "fsmc" else "paper_case1_smc"
    over: dict[str, typing.Any] = {"simulation.t_final": t_final}
    if kind != "fsmc":
        over["controller.kind"] = kind
    if est_kind != "none":
        over.update({"sensor.rate": 20.0, "sensor.noise_std": 0.005, "estimator.kind": est_kind})
        if est_kind == "levant":
            over["estimator.lipschitz"] = 2.0
    return fuzzysmc.load_scenario(base, overrides=over)


def _c_kind(kind: str) -> str:
    sc = _scenario(kind)
    return str(cbackend.controller_config(sc.controller, sc.simulation.timing.dt)["kind"])


def _names(rows: tuple[tuple[str, str], ...]) -> set[str]:
    return {name for name, _ in rows}


def test_every_kind_has_a_table_entry() -> None:
    clib = cbackend.require()
    assert set(clib.ctrl_signals) == set(clib.enums["fsmc_ctrl_kind_t"])
    assert {_c_kind(k) for k in CONTROLLER_KINDS} == set(clib.ctrl_signals)
    assert set(clib.est_signals) == set(ESTIMATOR_KINDS) == set(clib.enums["fsmc_est_kind_t"])
    for table in (clib.ctrl_signals, clib.est_signals):
        for rows in table.values():
            assert {c for _, c in rows}.isdisjoint(PLANT_SIGNALS)
            assert {c for _, c in rows} <= set(clib.signals)


def test_estimator_x2_is_named_by_the_runtime() -> None:
    """The third filter state is one C signal with a name per estimator kind."""
    clib = cbackend.require()
    assert ("est_accel", "est_x2") in clib.est_signals["kalman"]
    assert ("est_bias", "est_x2") in clib.est_signals["model"]
    lib, est = clib.lib, clib.enums["fsmc_est_kind_t"]
    x2 = clib.signals.index("est_x2")
    for kind in ("none", "difference", "levant"):
        assert lib.fsmc_sim_signal_name(est[kind], x2) == clib.ffi.NULL
    assert lib.fsmc_sim_signal_name(est["kalman"], clib.signals.index("z")) == clib.ffi.NULL
    assert lib.fsmc_sim_ctrl_signals(99) == 0 and lib.fsmc_sim_est_signals(-1) == 0


@pytest.mark.parametrize("kind", CONTROLLER_KINDS)
def test_python_controller_logs_the_declared_signals(kind: str) -> None:
    clib = cbackend.require()
    sc = _scenario(kind)
    ctrl = build_controller(sc.controller, sc.simulation.timing.dt)
    ctrl.reset(2)
    ref = RefSample(np.full(2, 10.0), np.zeros(2), np.zeros(2))
    declared = _names(clib.ctrl_signals[_c_kind(kind)])
    for t, z in ((0.0, np.array([0.0, np.nan])), (0.01, np.array([0.1, 0.2]))):
        _, signals = ctrl.step(t, z, np.zeros(2), ref)
        assert set(signals) == declared, f"{kind}: {set(signals) ^ declared}"
        assert list(signals) == [n for n, _ in clib.ctrl_signals[_c_kind(kind)]]


@pytest.mark.parametrize("kind", [k for k in ESTIMATOR_KINDS if k != "none"])
def test_python_estimator_logs_the_declared_signals(kind: str) -> None:
    clib = cbackend.require()
    sc = _scenario("smc", kind)
    assert sc.estimator is not None
    est = build_estimator(sc.estimator, None, sc.controller.nominal, sc.simulation.timing.dt)
    assert est is not None
    est.reset(2)
    declared = _names(clib.est_signals[kind])
    for y, fresh in (([0.0, np.nan], [True, True]), ([0.1, 0.2], [False, True])):
        _, _, signals = est.update(np.array(y), np.array(fresh), np.zeros(2))
        assert set(signals) == declared, f"{kind}: {set(signals) ^ declared}"
        assert list(signals) == [n for n, _ in clib.est_signals[kind]]


CASES = [(k, "none") for k in CONTROLLER_KINDS] + [
    (k, e) for e in ESTIMATOR_KINDS if e != "none" for k in ("fsmc", "pid")
]


@pytest.mark.parametrize(("kind", "est_kind"), CASES)
def test_batch_fills_exactly_the_declared_signals(kind: str, est_kind: str) -> None:
    """Every signal of the kind's masks has finite samples in a C run; every other controller or
    estimator signal is NaN throughout."""
    clib = cbackend.require()
    sc = _scenario(kind, est_kind)
    prepared = cbackend.prepare(sc.controller, [run_spec(sc)], sc.simulation.timing, sc.estimator)
    out = prepared.batch.run("full", signals=clib.signals)
    declared = {c for _, c in clib.ctrl_signals[_c_kind(kind)]}
    declared |= {c for _, c in clib.est_signals[est_kind]}
    for signal in set(clib.signals) - PLANT_SIGNALS:
        filled = bool(np.isfinite(out[signal][0]).any())
        assert filled == (signal in declared), f"{kind}/{est_kind}: {signal} filled={filled}"


@pytest.mark.parametrize(("kind", "est_kind"), CASES)
def test_both_backends_return_the_same_signal_names(kind: str, est_kind: str) -> None:
    clib = cbackend.require()
    sc = _scenario(kind, est_kind)
    py = fuzzysmc.simulate(sc, backend="python")
    c = fuzzysmc.simulate(sc, backend="c")
    assert c.meta["backend"] == "c"
    expected = _names(clib.ctrl_signals[_c_kind(kind)]) | _names(clib.est_signals[est_kind])
    assert set(py.signals) == set(c.signals) == expected, set(py.signals) ^ set(c.signals)
    assert list(py.signals) == list(c.signals)  # and in the same order (output columns)
    for name in py.signals:  # and the same values (the parity tests hold the tolerance)
        np.testing.assert_allclose(c.signals[name], py.signals[name], rtol=1e-9, atol=1e-12)


def test_controller_output_struct_is_what_python_reads() -> None:
    """``fsmc_ctrl_out_t`` (``fsmc/ctrl.h``), every kind's one output struct, holds the command
    ``u`` and exactly the union of the kinds' controller signals, which the binding names its
    step's signals from (``leaf_fields`` of the header, no list of its own); ``fsmc_ctrl_in_t``
    holds the parameters of :meth:`ControllerState.step`, in their order."""
    clib = cbackend.require()
    out_fields = tuple(leaf_fields(clib.ffi, "fsmc_ctrl_out_t"))
    read = {c for rows in clib.ctrl_signals.values() for _, c in rows}
    assert set(out_fields) == {"u"} | read, set(out_fields) ^ ({"u"} | read)
    assert out_fields[0] == "u" and len(out_fields) == len(set(out_fields))
    sc = _scenario("smc")
    state = ControllerState(
        cbackend.controller_config(sc.controller, sc.simulation.timing.dt),
        sc.simulation.timing.dt,
        clib,
    )
    assert state.signal_names == out_fields
    params = tuple(inspect.signature(state.step).parameters)
    assert state.input_names == params == tuple(leaf_fields(clib.ffi, "fsmc_ctrl_in_t"))


@pytest.mark.parametrize("kind", CONTROLLER_KINDS)
def test_incremental_step_writes_the_documented_values(kind: str) -> None:
    """One step of each kind through ``fsmc_sim_ctrl_step``: the kind's declared signals and
    ``u`` are finite, every other field of ``fsmc_ctrl_out_t`` is NaN, ``nonfinite`` 0; a
    rejected step (NaN depth) commands 0 with ``nonfinite`` 1 (``fsmc/ctrl.h``)."""
    clib = cbackend.require()
    sc = _scenario(kind)
    dt = sc.simulation.timing.dt
    state = ControllerState(cbackend.controller_config(sc.controller, dt), dt, clib)
    declared = {c for _, c in clib.ctrl_signals[_c_kind(kind)]} | {"u"}
    signals, code = state.step(0.0, 0.5, 0.1, 10.0, 0.0, 0.0)
    assert code == clib.enums["fsmc_status_t"]["ok"] and signals["nonfinite"] == 0.0
    for name, value in signals.items():
        assert np.isfinite(value) == (name in declared), f"{kind}: {name} = {value}"
    signals, code = state.step(dt, float("nan"), 0.1, 10.0, 0.0, 0.0)
    assert code == clib.enums["fsmc_status_t"]["err_nonfinite"]
    assert signals["u"] == 0.0 and signals["nonfinite"] == 1.0
