"""``fuzzysmc export-c``: the exported C controller, compiled with the system compiler, reproduces the
Python reference in closed loop; two exports link into one binary; bad input exits 2."""

from __future__ import annotations

import argparse
import io
import json
import re
import shutil
import subprocess
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import fuzzysmc
from fuzzysmc import cbackend
from fuzzysmc.cli.export_c import register
from fuzzysmc.design import design
from fuzzysmc.export import ExportError, c_identifier_problem, export_c, find_runtime
from fuzzysmc.export_text import MODEL_FIELDS, c_real
from fuzzysmc.result import Result
from fuzzysmc.scenario.vehicle import thruster_actuator
from fuzzysmc.vehicles import load_vehicle

CC = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
RUNTIME = find_runtime()
needs_cc = pytest.mark.skipif(
    CC is None or RUNTIME is None, reason="needs a C compiler and the runtime sources"
)
RTOL = 1e-9
COLUMNS = ("t", "z", "w", "u", "s", "lam", "gamma", "k")
CFLAGS = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-ffp-contract=off"]


def _compile(src_dir: Path, name: str, *, use_float: bool = False) -> Path:
    """Build main_<name> with one direct compiler call (runtime sources included)."""
    assert CC is not None and RUNTIME is not None
    exe = src_dir / f"demo_{name}{'_f' if use_float else ''}"
    cmd = [CC, *CFLAGS, f"-I{RUNTIME / 'include'}", f"-I{src_dir}"]
    if use_float:
        cmd.append("-DFSMC_USE_FLOAT=1")
    cmd += [str(src_dir / f"main_{name}.c"), str(src_dir / f"{name}_config.c")]
    cmd += sorted(str(p) for p in (RUNTIME / "src").glob("*.c"))
    cmd += ["-lm", "-o", str(exe)]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return exe


def _run_demo(exe: Path, *args: str) -> tuple[int, dict[str, np.ndarray]]:
    proc = subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=120)
    lines = proc.stdout.splitlines()
    assert lines[0] == ",".join(COLUMNS)
    data = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]], dtype=np.float64)
    data = data.reshape(-1, len(COLUMNS))
    return proc.returncode, {c: data[:, j] for j, c in enumerate(COLUMNS)}


def _reference(res: Result) -> dict[str, np.ndarray]:
    out = {"t": res.time, "z": res.traces["z"], "w": res.traces["w"], "u": res.traces["u_cmd"]}
    for k in ("s", "lam", "gamma", "k"):
        out[k] = res.signals[k] if k in res.signals else np.full(res.n, np.nan)
    return out


def _assert_matches(got: dict[str, np.ndarray], res: Result, rtol: float = RTOL) -> None:
    ref = _reference(res)
    for c in COLUMNS:
        a, b = got[c], ref[c]
        assert a.shape == b.shape, c
        finite = np.isfinite(b)
        scale = max(float(np.max(np.abs(b[finite]))) if finite.any() else 0.0, 1e-300)
        np.testing.assert_allclose(a, b, rtol=rtol, atol=rtol * scale, err_msg=c)


def _scenario(name: str, **overrides: object) -> fuzzysmc.Scenario:
    return fuzzysmc.load_scenario(name, overrides={"simulation.t_final": 15.0, **overrides})


# ------------------------------------------------------------------ closed loop vs python


CASES = {
    "fsmc_all": ("paper_case1_fsmc_all", {}),
    "smc_case2": ("paper_case2_smc", {}),
    "pid": ("paper_case1_smc", {"controller.kind": "pid"}),
    # the integrator's general path and every controller option
    "general": (
        "paper_case2_fsmc_all",
        {
            "controller.error": "zd_minus_z",
            "controller.gating": "initial",
            "controller.switching": "tanh",
            "controller.slope.conjunction": "product",
            "controller.gain.defuzzifier": "max_aggregation",
            "actuator.tau": 0.1,
            "actuator.rate_max": 400.0,
            "actuator.thrust_max": 300.0,
            "plant.mass_amplitude": 0.1,
            "plant.damping_amplitude": 0.2,
            "plant.w0": 0.3,
            "disturbance.amplitude": 4.0,
            "disturbance.bias": 2.0,
            "reference.kind": "smooth_step",
            "reference.tau": 3.0,
            "simulation.t_final": 8.0,
        },
    ),
    "sine": ("paper_case1_sine_fsmc_all", {"simulation.t_final": 8.0}),
    # the general heave model: linear damping, net weight, the nominal terms and the surface
    "heave": (
        "paper_case1_fsmc_all",
        {
            "plant.mass": 32.18,
            "plant.damping": 190.0,
            "plant.linear_damping": 33.0,
            "plant.net_weight": -2.3,
            "plant.surface": True,
            "plant.z0": 2.0,
            "controller.nominal.mass": 32.18,
            "controller.nominal.damping": 190.0,
            "controller.nominal.linear_damping": 33.0,
            "controller.nominal.net_weight": -2.3,
            "reference.z_start": 2.0,
            "reference.z_final": -1.0,
            "simulation.t_final": 10.0,
        },
    ),
}


@needs_cc
@pytest.mark.parametrize("case", sorted(CASES))
def test_demo_matches_python_reference(case: str, tmp_path: Path) -> None:
    scenario, overrides = CASES[case]
    sc = _scenario(scenario, **overrides)
    export_c(sc, tmp_path / "exp", name="ctl")
    code, got = _run_demo(_compile(tmp_path / "exp", "ctl"))
    py = fuzzysmc.simulate(sc, backend="python")
    assert code == 0 and py.status == "ok"
    _assert_matches(got, py)


@needs_cc
def test_noise_off_matches_sigma_zero(tmp_path: Path) -> None:
    sc = _scenario("paper_case1_fsmc_slope")
    assert sc.disturbance.sigma > 0
    export_c(sc, tmp_path / "exp", name="quiet", noise="off")
    assert "Noise is OFF" in (tmp_path / "exp" / "main_quiet.c").read_text()
    _, got = _run_demo(_compile(tmp_path / "exp", "quiet"))
    quiet = fuzzysmc.simulate(sc.with_overrides({"disturbance.sigma": 0.0}), backend="python")
    _assert_matches(got, quiet)


@needs_cc
def test_divergence_stops_like_the_reference(tmp_path: Path) -> None:
    sc = _scenario("paper_case1_smc", **{"plant.depth_limit": 2.0})
    export_c(sc, tmp_path / "exp", name="deep")
    code, got = _run_demo(_compile(tmp_path / "exp", "deep"))
    py = fuzzysmc.simulate(sc, backend="python")
    assert py.status == "diverged" and code == 1
    _assert_matches(got, py)


@needs_cc
def test_step_limit_argument(tmp_path: Path) -> None:
    export_c(_scenario("paper_case1_smc"), tmp_path / "exp", name="a")
    _, got = _run_demo(_compile(tmp_path / "exp", "a"), "25")
    assert got["t"].shape == (25,)


@needs_cc
def test_float_build_runs_close_to_double(tmp_path: Path) -> None:
    sc = _scenario("paper_case1_fsmc_all")
    export_c(sc, tmp_path / "exp", name="f32")
    code, got = _run_demo(_compile(tmp_path / "exp", "f32", use_float=True))
    py = fuzzysmc.simulate(sc, backend="python")
    assert code == 0
    # float has 24-bit mantissas: the trajectory agrees to the mm (the controller keeps it on the
    # surface), not to the last bit
    np.testing.assert_allclose(got["z"], py.traces["z"], atol=1e-3)
    np.testing.assert_allclose(got["lam"], py.signals["lam"], atol=1e-4)


@needs_cc
@pytest.mark.skipif(shutil.which("cmake") is None, reason="needs cmake")
def test_cmake_build(tmp_path: Path) -> None:
    sc = _scenario("paper_case1_fsmc_all", **{"simulation.t_final": 5.0})
    export_c(sc, tmp_path / "exp", name="ap")
    build = tmp_path / "build"
    subprocess.run(
        ["cmake", "-S", str(tmp_path / "exp"), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release"],
        check=True,
        capture_output=True,
    )
    subprocess.run(["cmake", "--build", str(build)], check=True, capture_output=True)
    code, got = _run_demo(build / "main_ap")
    assert code == 0
    _assert_matches(got, fuzzysmc.simulate(sc, backend="python"))


# ------------------------------------------------------------------ two controllers, one binary

TWO_MAIN = r"""
#include <stdio.h>
#include "left_config.h"
#include "right_config.h"

int main(void)
{
    fsmc_smc_t a, b;
    const fsmc_ctrl_in_t in = {0.0, 1.0, 0.1, 10.0, 0.0, 0.0};
    fsmc_ctrl_out_t oa, ob;
    if (fsmc_smc_init(&a, &left_smc_cfg) != FSMC_OK || fsmc_smc_init(&b, &right_smc_cfg) != FSMC_OK)
        return 2;
    if (fsmc_smc_step(&a, &in, &oa) != FSMC_OK || fsmc_smc_step(&b, &in, &ob) != FSMC_OK)
        return 3;
    printf("%.17g %.17g %.17g %.17g\n", oa.u, ob.u, (double)left_dt, (double)right_dt);
    return 0;
}
"""


@needs_cc
def test_two_exports_link_into_one_binary(tmp_path: Path) -> None:
    assert CC is not None and RUNTIME is not None
    left = _scenario("paper_case1_fsmc_all")
    right = _scenario("paper_case2_fsmc_slope", **{"simulation.dt": 0.02})
    export_c(left, tmp_path / "left", name="left")
    export_c(right, tmp_path / "right", name="right")
    main = tmp_path / "two.c"
    main.write_text(TWO_MAIN)
    objs = []
    for n in ("left", "right"):  # every defined external symbol carries the prefix
        obj = tmp_path / f"{n}_config.o"
        subprocess.run(
            [
                CC,
                *CFLAGS,
                "-c",
                f"-I{RUNTIME / 'include'}",
                str(tmp_path / n / f"{n}_config.c"),
                "-o",
                str(obj),
            ],
            check=True,
        )
        nm = subprocess.run(["nm", "--defined-only", str(obj)], capture_output=True, text=True)
        if nm.returncode == 0:
            rows = [ln.split() for ln in nm.stdout.splitlines() if len(ln.split()) == 3]
            assert all(kind not in "Tt" for _, kind, _ in rows), rows  # data only, no code
            names = [name for _, kind, name in rows if kind.isupper()]
            assert names and all(s.startswith(f"{n}_") for s in names), names
            manifest = json.loads((tmp_path / n / "manifest.json").read_text())
            assert sorted(names) == sorted(manifest["symbols"])
        objs.append(str(obj))
    exe = tmp_path / "two"
    subprocess.run(
        [
            CC,
            *CFLAGS,
            f"-I{RUNTIME / 'include'}",
            f"-I{tmp_path / 'left'}",
            f"-I{tmp_path / 'right'}",
            str(main),
            *objs,
            *sorted(str(p) for p in (RUNTIME / "src").glob("*.c")),
            "-lm",
            "-o",
            str(exe),
        ],
        check=True,
    )
    out = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout.split()
    u_left, u_right, dt_left, dt_right = (float(v) for v in out)
    assert (dt_left, dt_right) == (0.01, 0.02)
    # the same state through the two controllers, in C and in the Python reference
    from fuzzysmc.build import build_controller
    from fuzzysmc.reference import RefSample

    for sc, u in ((left, u_left), (right, u_right)):
        ctrl = build_controller(sc.controller, sc.simulation.dt)
        ctrl.reset(1)
        one = np.ones(1)
        ref = RefSample(10.0 * one, 0.0 * one, 0.0 * one)
        u_py, _ = ctrl.step(0.0, 1.0 * one, 0.1 * one, ref)
        assert u == float(np.asarray(u_py)[0])


@needs_cc
def test_capacity_guard(tmp_path: Path) -> None:
    """Data exported for the default capacities refuses to compile against smaller ones."""
    assert CC is not None and RUNTIME is not None
    export_c(_scenario("paper_case1_fsmc_all"), tmp_path / "exp", name="big")
    proc = subprocess.run(
        [
            CC,
            *CFLAGS,
            "-DFSMC_FIS_MAX_TERMS=3",
            "-c",
            f"-I{RUNTIME / 'include'}",
            str(tmp_path / "exp" / "big_config.c"),
            "-o",
            str(tmp_path / "big.o"),
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode != 0 and "FSMC_FIS_MAX_TERMS >= 7" in proc.stderr


@needs_cc
def test_every_exportable_shipped_scenario_compiles(tmp_path: Path) -> None:
    assert CC is not None and RUNTIME is not None
    n = 0
    for name in sorted(fuzzysmc.list_scenarios()):
        sc = fuzzysmc.load_scenario(name)
        try:
            export_c(sc, tmp_path / name, noise="off")
        except ExportError:
            continue
        stem = sc.name
        for src in (f"{stem}_config.c", f"main_{stem}.c"):
            subprocess.run(
                [
                    CC,
                    *CFLAGS,
                    "-fsyntax-only",
                    f"-I{RUNTIME / 'include'}",
                    f"-I{tmp_path / name}",
                    str(tmp_path / name / src),
                ],
                check=True,
            )
        n += 1
    assert n >= 10


# ------------------------------------------------------------------ files, names, errors


def test_files_and_manifest(tmp_path: Path) -> None:
    files = export_c(_scenario("paper_case1_fsmc_gain"), tmp_path / "exp")
    names = sorted(p.name for p in files)
    stem = "paper_case1_fsmc_gain"
    assert names == sorted(
        [
            "CMakeLists.txt",
            f"{stem}_config.c",
            f"{stem}_config.h",
            f"main_{stem}.c",
            "manifest.json",
            "scenario.toml",
        ]
    )
    manifest = json.loads((tmp_path / "exp" / "manifest.json").read_text())
    assert manifest["kind"] == "fuzzysmc.export"
    assert manifest["symbols"] == [f"{stem}_gain", f"{stem}_smc_cfg", f"{stem}_dt"]
    # the resolved scenario reads back to the same scenario
    again = fuzzysmc.load_scenario(tmp_path / "exp" / "scenario.toml")
    assert again.digest() == _scenario("paper_case1_fsmc_gain").digest()


@pytest.mark.parametrize("case", ["fsmc_all", "pid"])
def test_initializer_holds_every_field_of_the_kinds_configuration(
    case: str, tmp_path: Path
) -> None:
    """The exported initializer is written from the kind's C configuration (the field list the
    binding fills): every field appears once, the nominal model's inside ``.model``."""
    base, overrides = CASES[case]
    sc = _scenario(base, **overrides)
    cfg = cbackend.controller_config(sc.controller, sc.simulation.dt)
    export_c(sc, tmp_path / "exp", name="x")
    text = (tmp_path / "exp" / "x_config.c").read_text()
    body = text[text.index("_cfg = {") :]
    for key in set(cfg) - {"kind"}:
        assert len(re.findall(rf"\.{key} = ", body)) == 1, key
    if cfg["kind"] == "pid":
        assert f".dt = {c_real(sc.simulation.dt)}," in body and ".model" not in body
    else:
        model = body[body.index(".model = {") : body.index("    },")]
        assert all(f".{k} = " in model for k in MODEL_FIELDS)


def test_exact_literals(tmp_path: Path) -> None:
    """Every real is written as the shortest decimal that reads back to the same double."""
    sc = _scenario("paper_case1_fsmc_intercept")
    export_c(sc, tmp_path / "exp", name="x")
    text = (tmp_path / "exp" / "x_config.c").read_text()
    assert "FSMC_R(-0.3333333333333333)" in text and "FSMC_R(0.16666666666666666)" in text


@pytest.mark.parametrize(
    "name", ["1abc", "a-b", "int", "__x", "_Abc", "fsmc_x", "fsmc", "has space", ""]
)
def test_invalid_names(name: str, tmp_path: Path) -> None:
    assert c_identifier_problem(name) is not None
    with pytest.raises(ExportError, match="name"):
        export_c(_scenario("paper_case1_smc"), tmp_path / "exp", name=name)
    assert not (tmp_path / "exp").exists()


@pytest.mark.parametrize("name", ["ap", "left_ctrl", "_x", "AUV2", "Fsmc2"])
def test_valid_names(name: str) -> None:
    assert c_identifier_problem(name) is None


def test_baseline_controller_is_refused_by_export(tmp_path: Path) -> None:
    sc = _scenario("paper_case1_smc", **{"controller.kind": "super_twisting"})
    with pytest.raises(ExportError, match="export-c writes configurations for"):
        export_c(sc, tmp_path / "exp")
    assert not (tmp_path / "exp").exists()


def test_estimator_scenario_is_refused(tmp_path: Path) -> None:
    sc = fuzzysmc.load_scenario("suite_sensor_10hz")
    with pytest.raises(ExportError, match="estimator.kind = 'kalman'"):
        export_c(sc, tmp_path / "exp")


def test_existing_directories(tmp_path: Path) -> None:
    sc = _scenario("paper_case1_smc")
    export_c(sc, tmp_path / "exp", name="a")
    export_c(sc, tmp_path / "exp", name="b")  # a previous export is replaced
    assert sorted(p.name for p in (tmp_path / "exp").glob("*_config.c")) == ["b_config.c"]
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("keep me")
    from fuzzysmc.rundir import RunDirError

    with pytest.raises(RunDirError):
        export_c(sc, foreign, name="a")
    assert (foreign / "notes.txt").read_text() == "keep me"


# ------------------------------------------------------------------ command line


def _cli(argv: list[str]) -> tuple[int, str, str]:
    parser = argparse.ArgumentParser(prog="fuzzysmc")
    register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(argv)
    out, err = io.StringIO(), io.StringIO()
    code = args.func(args, out, err)
    return code, out.getvalue(), err.getvalue()


def test_cli_ok(tmp_path: Path) -> None:
    code, out, err = _cli(
        [
            "export-c",
            "paper_case1_fsmc_all",
            "--out",
            str(tmp_path / "ap"),
            "--name",
            "ap",
            "--set",
            "simulation.t_final=5",
        ]
    )
    assert code == 0 and err == ""
    assert "ap_config.c" in out and (tmp_path / "ap" / "main_ap.c").is_file()


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["paper_case1_smc", "--name", "9lives"], "not a C identifier"),
        (
            ["paper_case1_smc", "--set", "controller.kind=cascaded"],
            "export-c writes configurations for",
        ),
        (["no_such_scenario"], "unknown scenario"),
        (["paper_case1_smc", "--set", "controller.k=-1"], "controller.k"),
    ],
)
def test_cli_bad_input_exits_2(argv: list[str], needle: str, tmp_path: Path) -> None:
    code, out, err = _cli(["export-c", *argv, "--out", str(tmp_path / "x")])
    assert code == 2 and out == ""
    assert err.startswith("error: ") and err.count("\n") == 1 and needle in err
    assert not (tmp_path / "x").exists()


@pytest.mark.parametrize(
    ("name", "key"),
    [
        ("suite_waves", "disturbance.waves"),
        ("suite_sensor_10hz", "sensor"),
        ("suite_payload_drop", "depthplant.payload_drop"),
    ],
)
def test_export_refuses_simulation_only_extensions(
    name: str, key: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The demo loop models the paper's plant only: realism extensions are refused, by name."""
    from fuzzysmc import cli

    code = cli.main(["export-c", name, "--out", str(tmp_path / "x")])
    assert code == 2
    assert key in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


# ------------------------------------------------------------------ vehicle scenarios


def _designed(tmp_path: Path, controller: str, **overrides: object) -> fuzzysmc.Scenario:
    """``fuzzysmc design bluerov2_heavy --step 5 --controller C`` (``vehicle = "bluerov2_heavy"``)."""
    path = tmp_path / f"design_{controller}.toml"
    path.write_text(design("bluerov2_heavy", step=5.0, controller=controller).text)
    return fuzzysmc.load_scenario(path, overrides={"simulation.t_final": 30.0, **overrides})


VEHICLE_CASES: dict[str, tuple[str, dict[str, object]]] = {
    # the design's descent: its hold sits at the dead-band's edge
    "descent": ("fsmc_all", {}),
    # an ascent hard enough to reach the weaker upward limit through the map's end
    "ascent": (
        "smc",
        {
            "plant.z0": 4.0,
            "reference.z_start": 4.0,
            "reference.z_final": 0.5,
            "controller.k": 250.0,
        },
    ),
}


@needs_cc
@pytest.mark.parametrize("case", sorted(VEHICLE_CASES))
@pytest.mark.parametrize("noise", ["data", "off"])
def test_a_vehicle_scenario_exports_with_the_vehicles_thrust_map(
    case: str, noise: str, tmp_path: Path
) -> None:
    """The demo of a ``vehicle = "bluerov2_heavy"`` scenario models the vehicle file's thrusters
    (asymmetric limits, dead-band: the scenario's thrust map, made from the vehicle file) and its
    heave model, and matches the Python simulation of the same scenario to 1e-9."""
    controller, overrides = VEHICLE_CASES[case]
    sc = _designed(tmp_path, controller, **overrides)
    vehicle = load_vehicle("bluerov2_heavy")
    table = thruster_actuator(vehicle)["thrust_map"]
    assert sc.actuator.thrust_map == tuple(tuple(p) for p in table)  # the one source
    export_c(sc, tmp_path / "exp", name="rov", noise=noise)  # type: ignore[arg-type]
    main = (tmp_path / "exp" / "main_rov.c").read_text()
    lo, hi = vehicle.thrust_limits
    assert f"demo_map_y[4] = {{{c_real(lo)}, FSMC_R(0.0), FSMC_R(0.0), {c_real(hi)}}}" in main
    code, got = _run_demo(_compile(tmp_path / "exp", "rov"))
    ref = sc if noise == "data" else replace(sc, disturbance=replace(sc.disturbance, sigma=0.0))
    py = fuzzysmc.simulate(ref, backend="python")
    assert code == 0 and py.status == "ok"
    _assert_matches(got, py)
    # the thruster mattered: the dead-band took its share of the command, or the map clamped it
    # at the weaker upward limit
    u_s, u_a = py.traces["u_sat"], py.traces["u_applied"]
    if case == "descent":
        edge = vehicle.thruster.deadband * hi  # N, the dead-band's edge down
        assert np.all(u_a[u_s > edge] < u_s[u_s > edge]) and np.any(u_s > edge)
    else:
        assert np.any(u_s < lo) and float(np.min(u_a)) == pytest.approx(lo)
    # and an export that ignored it would not match
    ideal = fuzzysmc.simulate(
        replace(ref, actuator=replace(ref.actuator, thrust_map=None)), backend="python"
    )
    assert float(np.max(np.abs(ideal.traces["z"] - got["z"]))) > 1e-3


@needs_cc
def test_a_vehicle_on_its_t200_curve_exports_the_curve_and_matches_python(tmp_path: Path) -> None:
    """``actuator.curve = "vehicle"``: the demo carries the T200 table as data and allocates
    through ``fsmc_curve_command``/``fsmc_curve_thrust`` (with a sagging battery) exactly as the
    Python reference does."""
    sc = _designed(
        tmp_path,
        "smc",
        **{
            "actuator.curve": "vehicle",
            "actuator.supply_voltage": 16.2,
            "actuator.supply_voltage_end": 13.4,
        },
    )
    assert sc.actuator.curve == "t200" and sc.actuator.thrust_map is None
    export_c(sc, tmp_path / "exp", name="rov")
    main = (tmp_path / "exp" / "main_rov.c").read_text()
    assert "demo_curve_thrust[1206]" in main and "fsmc_curve_command" in main
    code, got = _run_demo(_compile(tmp_path / "exp", "rov"))
    py = fuzzysmc.simulate(sc, backend="python")
    assert code == 0 and py.status == "ok"
    _assert_matches(got, py)
    linear = fuzzysmc.simulate(replace(sc, actuator=replace(sc.actuator, curve="none")))
    assert not np.allclose(linear.traces["z"], py.traces["z"], rtol=1e-6)  # the curve mattered
