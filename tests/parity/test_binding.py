"""The cffi binding (fuzzysmc.native): declarations read from the headers, layout checked field by
field against the library's own description, enum tables stated once, numbers converted exactly."""

from __future__ import annotations

import dataclasses
import re
import shutil
import typing
from pathlib import Path

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc import cbackend, native
from fuzzysmc.control.smc import NominalModel
from fuzzysmc.native.cdef import CDEF_NAME, strip_function_bodies
from fuzzysmc.native.layout import BOUNDARY_STRUCTS, check_layout
from fuzzysmc.plan import resolve_backend, run_spec
from fuzzysmc.reference import ReferenceKind
from fuzzysmc.scenario import ControllerSpec, EstimatorSpec
from fuzzysmc.scenario.kinds import c_model
from tests.c_runtime import in_ci, requires_c_runtime

pytestmark = requires_c_runtime()

HEADERS = Path(__file__).resolve().parents[2] / "runtime" / "include" / "fsmc"


@pytest.fixture(scope="module")
def clib() -> native.CLib:
    return native.load_library()


def _copy_library(clib: native.CLib, tmp: Path, cdef: str | None = None) -> Path:
    lib = tmp / clib.path.name
    shutil.copy(clib.path, lib)
    text = (clib.path.parent / CDEF_NAME).read_text() if cdef is None else cdef
    (tmp / CDEF_NAME).write_text(text)
    return lib


def test_layout_matches_the_library_field_by_field(clib: native.CLib) -> None:
    assert check_layout(clib.ffi, clib.lib) == []
    rows = clib.ffi.new("fsmc_abi_field_t **")
    n = clib.lib.fsmc_sim_abi_fields(rows)
    described = {clib.ffi.string(rows[0][i].struct_name).decode() for i in range(n)}
    assert set(BOUNDARY_STRUCTS) <= described
    # the numpy dtype of a run has the C offsets of every field
    run = clib.ffi.typeof("fsmc_sim_run_t")
    for name, field in run.fields:
        assert clib.run_dtype.fields is not None
        assert clib.run_dtype.fields[name][1] == field.offset


def test_swapped_fields_of_one_type_are_refused(clib: native.CLib, tmp_path: Path) -> None:
    """Declarations that swap two same-type fields have the same sizes: the field table catches it."""
    text = (clib.path.parent / CDEF_NAME).read_text()
    swapped = re.sub(
        r"fsmc_real_t z_start;(\s*)fsmc_real_t z_final;",
        r"fsmc_real_t z_final;\1fsmc_real_t z_start;",
        text,
        count=1,
    )
    assert swapped != text
    lib = _copy_library(clib, tmp_path, swapped)
    with pytest.raises(native.CBackendUnavailable, match=r"fsmc_ref_t: fields"):
        native.CLib(lib)


def test_stale_declarations_are_refused(clib: native.CLib, tmp_path: Path) -> None:
    text = (clib.path.parent / CDEF_NAME).read_text()
    older = re.sub(r"#define FSMC_SIM_ABI_VERSION \d+", "#define FSMC_SIM_ABI_VERSION 1", text)
    with pytest.raises(native.CBackendUnavailable, match="ABI version"):
        native.CLib(_copy_library(clib, tmp_path, older))
    (tmp_path / CDEF_NAME).unlink()
    with pytest.raises(native.CBackendUnavailable, match=CDEF_NAME):
        native.CLib(tmp_path / clib.path.name)


def test_a_copy_with_its_declarations_loads(clib: native.CLib, tmp_path: Path) -> None:
    copy = native.CLib(_copy_library(clib, tmp_path))
    assert copy.signals == clib.signals and copy.enums == clib.enums


def test_enums_and_names_come_from_the_headers(clib: native.CLib) -> None:
    sim_h = (HEADERS / "sim_batch.h").read_text()  # the signals: a part of fsmc/sim.h
    sig = re.search(r"typedef enum \{(.*?)\} fsmc_signal_t;", sim_h, re.S)
    assert sig is not None
    in_header = re.findall(r"FSMC_SIG_([A-Z0-9_]+)", sig.group(1))
    assert clib.signals == tuple(s.lower() for s in in_header)
    assert len(clib.signals) == clib.lib.FSMC_SIM_N_SIGNALS
    assert set(clib.enums["fsmc_ref_kind_t"]) == set(typing.get_args(ReferenceKind))
    est_kinds = typing.get_args(EstimatorSpec.__annotations__["kind"])
    if est_kinds:  # a Literal alias
        assert set(clib.enums["fsmc_est_kind_t"]) == set(est_kinds)
    assert clib.est_params[0] == "lipschitz" and "dt" not in clib.est_params
    assert clib.metric_names == fuzzysmc.METRIC_NAMES[: len(clib.metric_names)]
    assert clib.replay_columns[0] == "u" and "n_cols" not in clib.replay_columns
    for enum, table in clib.enums.items():
        for name, value in table.items():
            assert getattr(clib.lib, native.c_constant(enum, name)) == value


def test_function_bodies_are_stripped_but_not_struct_bodies() -> None:
    src = (
        "typedef struct { int a; } s_t;\n"
        "static inline int f(int x)\n{\n if (x) { return 1; }\n return 0;\n}\nint g(void);"
    )
    out = strip_function_bodies(src)
    assert "typedef struct { int a; } s_t;" in out
    assert "int f(int x);" in out and "return" not in out and "static inline" not in out


def test_estimator_numbers_keep_their_value(clib: native.CLib) -> None:
    """numpy float32 (and other real scalars) are converted, not silently replaced by 0."""
    ctrl = native.ControllerConfig(clib, {"kind": "pid", "kp": np.float32(2.5)}, 0.01)
    est = {"kind": "kalman", "noise_std": np.float32(0.25), "jerk_psd": np.int64(3)}
    ctrl.set_estimator(est)
    e = ctrl.cfg.est
    assert e.noise_std == 0.25 and e.jerk_psd == 3.0 and ctrl.cfg.pid.kp == 2.5
    # the one control period: the configuration's, not the estimator's (nor the PID's) own
    assert e.kind == clib.enums["fsmc_est_kind_t"]["kalman"] and ctrl.cfg.dt == 0.01
    assert e.dt == 0.0 and ctrl.cfg.pid.dt == 0.0
    with pytest.raises(TypeError, match=r"estimator\.noise_std"):
        ctrl.set_estimator({"kind": "kalman", "noise_std": "0.25"})
    with pytest.raises(ValueError, match="unknown keys"):
        ctrl.set_estimator({"kind": "kalman", "noise": 1.0})


def test_the_nominal_model_is_declared_once_in_c(clib: native.CLib) -> None:
    """One ``fsmc_model_t`` (fsmc/nominal.h), nested as ``model`` in every configuration that
    uses a nominal model; its fields are the ones the kinds' configurations name."""
    texts = "".join(h.read_text() for h in sorted(HEADERS.glob("*.h")))
    assert len(re.findall(r"fsmc_real_t\s+m_hat;", texts)) == 1
    assert len(re.findall(r"fsmc_real_t\s+net_weight_hat;", texts)) == 1
    ffi = clib.ffi
    model = tuple(name for name, _ in ffi.typeof("fsmc_model_t").fields)
    assert model == tuple(c_model(NominalModel()))
    for struct in ("smc", "stsmc", "ismc", "cascade", "est"):
        fields = dict(ffi.typeof(f"fsmc_{struct}_cfg_t").fields)
        assert fields["model"].type is ffi.typeof("fsmc_model_t"), struct
        assert not set(model) & set(fields), struct


def test_one_control_period_and_boundary_layer(clib: native.CLib) -> None:
    """``dt`` and ``phi`` are written once, in ``fsmc_sim_ctrl_cfg_t``; the kinds' own fields stay
    0; a prebuilt configuration of another period is refused by a batch."""
    cfg = {"kind": "integral_smc", "lam": 0.2, "k": 20.0, "phi": 0.05, "m_hat": 50.0}
    cfg["c_hat"] = 250.0
    ctrl = native.ControllerConfig(clib, cfg, 0.01)
    c = ctrl.cfg
    assert (c.dt, c.phi, c.ismc.dt, c.ismc.phi) == (0.01, 0.05, 0.0, 0.0)
    assert (c.ismc.model.m_hat, c.ismc.model.c_hat) == (50.0, 250.0)
    with pytest.raises(ValueError, match="unknown keys"):
        native.ControllerConfig(clib, {**cfg, "dt": 0.01}, 0.01)
    with pytest.raises(ValueError, match=r"controller\.phi is required"):
        native.ControllerConfig(clib, {k: v for k, v in cfg.items() if k != "phi"}, 0.01)
    runs = native.make_runs(1, clib)
    with pytest.raises(ValueError, match="control period is 0.01 s, the batch's dt 0.02 s"):
        native.Batch(ctrl, runs, None, 10, 0.02, 1)


def test_controller_phi_accepts_numpy_scalars(clib: native.CLib) -> None:
    cfg = {"kind": "pid", "kp": 1.0, "phi": np.float32(0.5)}
    assert native.ControllerConfig(clib, cfg, 0.01).cfg.phi == 0.5


def test_unsupported_features_are_refused() -> None:
    """The refusal path: a field the runtime does not implement, a python-only kind."""

    @dataclasses.dataclass(frozen=True)
    class LayeredPlant(fuzzysmc.DepthPlant):
        thermocline: float = 0.0

    sc = fuzzysmc.load_scenario("paper_case1_smc", overrides={"simulation.t_final": 1.0})
    plain = run_spec(sc)
    layered = dataclasses.replace(plain, plant=LayeredPlant(thermocline=30.0))
    assert cbackend.unsupported(sc.controller, [plain]) == []
    assert cbackend.unsupported(sc.controller, [layered]) == ["layeredplant.thermocline"]
    with pytest.raises(cbackend.CBackendUnavailable, match="layeredplant.thermocline"):
        cbackend.simulate_runs(sc.controller, [layered], sc.simulation.timing)
    odd: ControllerSpec = dataclasses.replace(sc.controller, kind="python_only")  # type: ignore[arg-type]
    assert cbackend.unsupported(odd, [plain]) == ["controller.kind = 'python_only'"]
    est = dataclasses.replace(sc.estimator, kind="particle")  # type: ignore[arg-type]
    assert cbackend.unsupported(sc.controller, [plain], est) == ["estimator.kind = 'particle'"]
    with pytest.raises(cbackend.CBackendUnavailable, match="a sensor without an estimator"):
        with_sensor = dataclasses.replace(plain, sensor=fuzzysmc.DepthSensor())
        cbackend.simulate_runs(sc.controller, [with_sensor], sc.simulation.timing)
    bad_sc = dataclasses.replace(sc, controller=odd)
    with pytest.raises(cbackend.CBackendUnavailable, match="python_only"):
        resolve_backend(bad_sc, "c")


def test_missing_runtime_fails_under_ci_and_skips_elsewhere(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    from tests.c_runtime import requires_c_runtime as mark

    monkeypatch.setenv("FUZZYSMC_CLIB", str(tmp_path / "libmissing.so"))
    monkeypatch.setenv("CI", "true")
    assert in_ci()
    with pytest.raises(RuntimeError, match="CI=true"):
        mark()
    monkeypatch.setenv("CI", "false")
    skip = mark()
    assert skip.name == "skip" and "not built" in skip.kwargs["reason"]
    assert not cbackend.available()
    assert resolve_backend(fuzzysmc.load_scenario("paper_case1_smc"), "auto") == "python"


def test_compiled_plan_reproduces_simulate() -> None:
    sc = fuzzysmc.load_scenario("paper_case1_fsmc_all", overrides={"simulation.t_final": 3.0})
    plan = fuzzysmc.compile(sc, backend="c")
    a, b = plan.run(), plan.run()
    fresh = fuzzysmc.simulate_many([sc], backend="c")[0]
    assert plan.backend == "c" and plan.digest == sc.digest()
    for name in fresh.traces:
        np.testing.assert_array_equal(a.traces[name], fresh.traces[name])
        np.testing.assert_array_equal(b.traces[name], fresh.traces[name])
    for name in fresh.signals:
        np.testing.assert_array_equal(a.signals[name], fresh.signals[name])
    assert a.meta == fresh.meta and a.traces["z"] is not b.traces["z"]
    cached = fuzzysmc.simulate(sc, backend="c")
    np.testing.assert_array_equal(cached.z, fresh.z)
    py = fuzzysmc.compile(sc, backend="python")
    assert py.backend == "python" and py.prepared is None
    assert py.run().meta["backend"] == "python"
