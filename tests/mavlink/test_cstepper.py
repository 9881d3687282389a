"""The bridge's C controller (:class:`CStepper`, the C runtime's ``fsmc_sim_ctrl_step``) against
the Python reference step by step and against ``fsmc_sim_ctrl_replay`` on the same rows.

Oracles: the Python controllers (an independent implementation; 1e-9 relative as in
``tests/parity``, NaN where Python has NaN) and the runtime's replay of the same rows (the batch
dispatcher driven from C: bit for bit). The rows follow each scenario's reference with a
perturbed depth and rate and carry the rejected inputs of docs/architecture.md ("Non-finite
values"): a NaN depth, a NaN rate, a NaN set point and an infinite time.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc import cli
from fuzzysmc.cstructs import controller_config
from fuzzysmc.mavlink import CStepper, PythonStepper, RateEstimator, offline_run
from fuzzysmc.native import controller_replay, load_library
from fuzzysmc.scenario import Scenario
from tests.c_runtime import requires_c_runtime
from tests.mavlink.designed import SIM_VEHICLE, designed_file, designed_scenario

pytestmark = requires_c_runtime()

RTOL = 1e-9
DT = 0.05
N = 400  # 20 s at 20 Hz
REF = ("z_d", "zd_dot", "zd_ddot")
NAN_ROWS = {37: 1, 80: 2, 123: 3, 201: 0}  # row -> column made non-finite (z, w, z_d, t)
PID = {
    "controller.kind": "pid",
    "controller.pid.kp": 100.0,
    "controller.pid.ki": 10.0,
    "controller.pid.kd": 200.0,
    "controller.pid.u_limit": 200.0,
}
DESIGNED = "designed"  # tests.mavlink.designed: fuzzysmc design bluerov2_heavy --step 5
CASES: dict[str, tuple[str, dict[str, Any]]] = {
    "smc": (DESIGNED, {}),
    "fsmc_designed": (DESIGNED, {}),
    "fsmc": ("paper_case1_fsmc_all", {}),
    "fsmc_initial_gate": (
        "paper_case1_fsmc_intercept",
        {"controller.gating": "initial", "controller.error": "zd_minus_z"},
    ),
    "pid": ("paper_case1_smc", PID),
    "super_twisting": (DESIGNED, {"controller.kind": "super_twisting"}),
    "integral_smc": (DESIGNED, {"controller.kind": "integral_smc"}),
    "cascaded": (DESIGNED, {"controller.kind": "cascaded"}),
}


def _scenario(case: str) -> Scenario:
    name, overrides = CASES[case]
    if name == DESIGNED:
        return designed_scenario(overrides, "fsmc_all" if case == "fsmc_designed" else "smc")
    return fuzzysmc.load_scenario(name, overrides=overrides or None)


def _rows(sc: Scenario) -> np.ndarray:
    """``(t, z, w, z_d, zd_dot, zd_ddot)``: a first-order approach to the reference with a
    ripple, and the non-finite rows of :data:`NAN_ROWS`."""
    t = np.arange(N) * DT
    samples = [sc.reference.sample(float(ti)) for ti in t]
    z_d, zd_dot, zd_ddot = (np.array([float(getattr(s, k)[0]) for s in samples]) for k in REF)
    z = z_d * (1.0 - np.exp(-0.3 * t)) + 0.05 * np.sin(3.1 * t)
    w = np.gradient(z, DT) + 0.01 * np.cos(7.3 * t)
    rows = np.column_stack([t, z, w, z_d, zd_dot, zd_ddot])
    for i, col in NAN_ROWS.items():
        rows[i, col] = math.inf if col == 0 else math.nan
    return rows


def _close(a: list[float], b: list[float]) -> float:
    """Largest |a - b| relative to max |b| over the finite samples; inf if the NaNs differ."""
    x, y = np.array(a), np.array(b)
    if not np.array_equal(np.isnan(x), np.isnan(y)):
        return math.inf
    ok = np.isfinite(y)
    if not ok.any():
        return 0.0
    scale = max(float(np.max(np.abs(y[ok]))), 1e-300)
    return float(np.max(np.abs(x[ok] - y[ok]))) / scale


@pytest.mark.parametrize("case", list(CASES))
def test_c_stepper_equals_the_python_stepper_step_by_step(case: str) -> None:
    sc = _scenario(case)
    rows = _rows(sc)
    c, py = CStepper.from_scenario(sc, DT), PythonStepper.from_scenario(sc, DT)
    out: dict[str, dict[str, list[float]]] = {"c": {}, "py": {}}
    status: dict[str, list[str]] = {"c": [], "py": []}
    for stepper, key in ((c, "c"), (py, "py")):
        for r in rows:
            u, sig, st = stepper.step(*(float(x) for x in r))
            for name, value in {"u": u, **sig}.items():
                out[key].setdefault(name, []).append(value)
            status[key].append(st)
    assert status["c"] == status["py"]
    assert [i for i, s in enumerate(status["c"]) if s != "ok"] == sorted(NAN_ROWS)
    assert all(out["c"]["u"][i] == 0.0 for i in NAN_ROWS)
    assert set(out["c"]) == set(out["py"]), set(out["c"]) ^ set(out["py"])
    for name, values in out["c"].items():
        err = _close(values, out["py"][name])
        assert err <= RTOL, f"{case}: {name}: relative difference {err:.3e}"


@pytest.mark.parametrize("case", list(CASES))
def test_c_stepper_equals_the_runtime_replay_bit_for_bit(case: str) -> None:
    sc = _scenario(case)
    rows = _rows(sc)
    cols, codes = controller_replay(controller_config(sc.controller, DT), rows, dt=DT)
    stepper = CStepper.from_scenario(sc, DT)
    for _ in range(2):  # a fresh stepper, then the same one after reset()
        for i, r in enumerate(rows):
            u, sig, st = stepper.step(*(float(x) for x in r))
            assert (st == "ok") == (codes[i] == 0), i
            assert u == cols["u"][i], (i, u, cols["u"][i])
            for name in set(sig) & set(cols):
                a, b = sig[name], float(cols[name][i])
                assert a == b or (math.isnan(a) and math.isnan(b)), (i, name, a, b)
        stepper.reset()
    # every signal of the state, not only the kind's: the replay columns, bit for bit
    state = stepper.state
    state.reset()
    for i, r in enumerate(rows):
        sig, code = state.step(*(float(x) for x in r))
        assert code == codes[i]
        for name in cols:
            a, b = sig[name], float(cols[name][i])
            assert a == b or (math.isnan(a) and math.isnan(b)), (i, name, a, b)


def test_c_stepper_steps_fly_the_offline_loop_as_the_python_ones() -> None:
    """The whole closed loop from depth samples alone (the estimator path), C against Python."""
    sc = designed_scenario()
    vehicle = SIM_VEHICLE
    logs = [
        offline_run(stepper, est, vehicle, sc.reference, duration=78.0, use_vz=False)
        for stepper, est in (
            (CStepper.from_scenario(sc, DT), RateEstimator(sc, DT, backend="c")),
            (PythonStepper.from_scenario(sc, DT), RateEstimator(sc, DT, backend="python")),
        )
    ]
    c_rows, py_rows = (log.rows for log in logs)
    assert len(c_rows) == len(py_rows)
    worst = max(
        abs(a[4] - b[4]) / max(abs(b[4]), 1.0) for a, b in zip(c_rows, py_rows, strict=True)
    )
    assert worst <= RTOL  # the thrust requests of the whole closed loop
    assert abs(c_rows[-1][1] - 5.0) < 0.1


def test_the_state_is_the_runtimes_and_refuses_a_bad_configuration() -> None:
    clib = load_library()
    sc = designed_scenario(controller="smc")
    stepper = CStepper.from_scenario(sc, DT)
    assert stepper.state.kind == "smc"
    assert stepper.state.signal_names[0] == "u" and "nonfinite" in stepper.state.signal_names
    assert clib.ffi.sizeof("fsmc_sim_ctrl_state_t") > clib.ffi.sizeof("fsmc_smc_t")
    bad = {**controller_config(sc.controller, DT), "lam": -1.0}
    from fuzzysmc.native import ControllerState

    with pytest.raises(ValueError, match="fsmc_sim_ctrl_init"):
        ControllerState(bad, DT)
    with pytest.raises(ValueError, match="controller.kind"):
        CStepper(stepper.state, "user_defined")


def test_the_bridge_uses_the_c_runtime_by_default(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """``--stepper c`` (the default) without a runtime: exit 2 before any connection, naming
    the way out; ``--help`` documents the choice."""
    monkeypatch.setenv("FUZZYSMC_CLIB", str(tmp_path / "missing" / "libfsmc_sim_shared.so"))
    args = ["mavlink", str(designed_file(tmp_path)), "--connect", "udpout:127.0.0.1:9"]
    for extra in ([], ["--stepper", "c"]):
        code = cli.main([*args, *extra])
        err = capsys.readouterr().err
        assert code == 2, err
        assert "--stepper c: the C runtime is not available" in err
        assert "--stepper python" in err and "Traceback" not in err
    code = cli.main([*args, "--stepper", "fortran"])
    assert code == 2 and "--stepper" in capsys.readouterr().err


def test_the_python_stepper_needs_no_runtime(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    pytest.importorskip("pymavlink")
    from tests.mavlink.loopback import free_udp_port

    monkeypatch.setenv("FUZZYSMC_CLIB", str(tmp_path / "missing" / "libfsmc_sim_shared.so"))
    port = free_udp_port()
    code = cli.main(
        ["mavlink", str(designed_file(tmp_path)), "--connect", f"udpout:127.0.0.1:{port}",
         "--stepper", "python", "--wait", "2", "--speed", "10"]
    )  # fmt: skip
    out = capsys.readouterr().out
    assert code == 3 and "no vehicle heartbeat" in out  # it got as far as the link
    assert "on the Python reference" in out
    assert "pymavlink" in sys.modules


def test_declarations_without_the_incremental_controller_are_refused(tmp_path: Path) -> None:
    """A library whose declarations lack a boundary struct (older headers) is refused cleanly."""
    import shutil

    from fuzzysmc.native import CBackendUnavailable, CLib
    from fuzzysmc.native.cdef import CDEF_NAME

    clib = load_library()
    text = (clib.path.parent / CDEF_NAME).read_text()
    lib = tmp_path / clib.path.name
    shutil.copy(clib.path, lib)
    (tmp_path / CDEF_NAME).write_text(text.replace("fsmc_ctrl_out_t", "fsmc_old_out_t"))
    with pytest.raises(CBackendUnavailable, match="fsmc_ctrl_out_t: not declared"):
        CLib(lib)
