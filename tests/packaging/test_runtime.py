"""The runtime shipped in the package: located, versioned, and usable with find_package(fsmc)."""

from __future__ import annotations

import argparse
import io
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import fuzzysmc
from fuzzysmc import runtime
from fuzzysmc.__main__ import main as module_main
from fuzzysmc.cli import export_c

CMAKE = shutil.which("cmake")
CC = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
needs_cmake = pytest.mark.skipif(CMAKE is None or CC is None, reason="needs cmake and a C compiler")


def test_source_dir_is_complete() -> None:
    root = runtime.source_dir()
    assert (root / "include" / "fsmc" / "fsmc.h").is_file()
    assert (root / "cmake" / "fsmc-config.cmake").is_file()
    assert (root / "cmake" / "fsmc-config-version.cmake").is_file()
    assert sorted((root / "src").glob("*.c"))
    assert runtime.cmake_dir() == root / "cmake"
    assert runtime.include_dir() == root / "include"


def test_python_m_queries(capsys: pytest.CaptureFixture[str]) -> None:
    for flag, want in (
        ("--cmake-dir", runtime.cmake_dir()),
        ("--include-dir", runtime.include_dir()),
        ("--runtime-dir", runtime.source_dir()),
    ):
        assert module_main([flag]) == 0
        assert capsys.readouterr().out.strip() == str(want)


def test_python_m_query_subprocess() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "fuzzysmc", "--cmake-dir"], capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stderr
    assert Path(proc.stdout.strip()) == runtime.cmake_dir()


def test_missing_runtime_is_reported(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(runtime, "find_source_dir", lambda: None)
    with pytest.raises(runtime.RuntimeNotFound, match="FUZZYSMC_RUNTIME_DIR"):
        runtime.cmake_dir()
    err = io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    assert module_main(["--cmake-dir"]) == 2
    assert "runtime sources are missing" in err.getvalue()


def _export_args(tmp_path: Path, **extra: object) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    export_c.register(parser.add_subparsers())
    argv = ["export-c", "paper_case1_fsmc_all", "--out", str(tmp_path / "ap"), "--name", "ap"]
    for key, value in extra.items():
        argv += [f"--{key}", str(value)]
    return parser.parse_args(argv)


def test_export_without_runtime_exits_2(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(runtime, "find_source_dir", lambda: None)
    out, err = io.StringIO(), io.StringIO()
    assert export_c.cmd_export_c(_export_args(tmp_path), out, err) == 2
    assert err.getvalue().startswith("error: the export could not be built: ")
    assert "runtime sources are missing" in err.getvalue()
    assert not (tmp_path / "ap").exists()
    assert out.getvalue() == ""


def test_export_with_a_wrong_runtime_exits_2(tmp_path: Path) -> None:
    out, err = io.StringIO(), io.StringIO()
    args = _export_args(tmp_path, runtime=tmp_path)
    assert export_c.cmd_export_c(args, out, err) == 2
    assert "is not an fsmc runtime source directory" in err.getvalue()


def test_export_points_at_the_found_runtime(tmp_path: Path) -> None:
    out, err = io.StringIO(), io.StringIO()
    assert export_c.cmd_export_c(_export_args(tmp_path), out, err) == 0, err.getvalue()
    text = (tmp_path / "ap" / "CMakeLists.txt").read_text()
    assert f'set(FSMC_RUNTIME_DIR "{runtime.source_dir().as_posix()}"' in text


def test_versions_agree() -> None:
    """One version: pyproject (via the package), __version__, CITATION.cff, the runtime's CMake."""
    from importlib.metadata import version

    repo = Path(__file__).resolve().parents[2]
    cff = (repo / "CITATION.cff").read_text(encoding="utf-8")
    cff_version = next(
        line.split(":", 1)[1].strip().strip("'\"")
        for line in cff.splitlines()
        if line.startswith("version:")
    )
    assert fuzzysmc.__version__ == version("fuzzysmc")
    assert runtime.version() == fuzzysmc.__version__
    assert runtime.version(repo / "runtime") == fuzzysmc.__version__
    assert cff_version == fuzzysmc.__version__


APP_C = """#include <stdio.h>
#include "fsmc/fsmc.h"
int main(void) { printf("%d\\n", (int)sizeof(fsmc_real_t)); return 0; }
"""


def _app(tmp_path: Path, requested: str) -> Path:
    app = tmp_path / "app"
    app.mkdir()
    (app / "app.c").write_text(APP_C)
    (app / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.15)\nproject(app C)\n"
        f"find_package(fsmc {requested} CONFIG REQUIRED)\n"
        "add_executable(app app.c)\ntarget_link_libraries(app PRIVATE fsmc::fsmc)\n"
    )
    return app


@needs_cmake
def test_find_package_with_cmake_dir(tmp_path: Path) -> None:
    assert CMAKE is not None
    major_minor = ".".join(runtime.version().split(".")[:2])
    app = _app(tmp_path, major_minor)
    build = tmp_path / "build"
    cfg = [CMAKE, "-S", str(app), "-B", str(build), f"-Dfsmc_DIR={runtime.cmake_dir()}"]
    subprocess.run(cfg, check=True, capture_output=True, text=True)
    subprocess.run([CMAKE, "--build", str(build)], check=True, capture_output=True, text=True)
    exe = next(p for p in build.rglob("app*") if p.is_file() and p.suffix in ("", ".exe"))
    assert subprocess.run([str(exe)], capture_output=True, text=True).stdout.strip() == "8"


@needs_cmake
def test_find_package_refuses_another_minor_version(tmp_path: Path) -> None:
    assert CMAKE is not None
    major, minor, _ = runtime.version().split(".")
    app = _app(tmp_path, f"{major}.{int(minor) + 1}")
    cfg = [CMAKE, "-S", str(app), "-B", str(tmp_path / "b"), f"-Dfsmc_DIR={runtime.cmake_dir()}"]
    proc = subprocess.run(cfg, capture_output=True, text=True)
    assert proc.returncode != 0
    assert "fsmc-config-version.cmake" in proc.stderr or "version" in proc.stderr.lower()
