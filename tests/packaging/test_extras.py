"""The core install is light: simulating and exporting work without the ``mc`` extra, and what
needs it says so (exit 2, naming ``fuzzysmc[mc]``)."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path

from fuzzysmc.extras import EXTRAS, missing_extra

REPO = Path(__file__).resolve().parents[2]
HEAVY = ("dask", "distributed", "pyarrow")


def _project() -> dict[str, object]:
    with open(REPO / "pyproject.toml", "rb") as f:
        project: dict[str, object] = tomllib.load(f)["project"]
    return project


def test_core_dependencies_exclude_the_heavy_engines() -> None:
    project = _project()
    deps = [str(d) for d in project["dependencies"]]  # type: ignore[attr-defined]
    assert not [d for d in deps if d.split(">")[0].split("=")[0].strip() in HEAVY], deps
    extras: dict[str, list[str]] = project["optional-dependencies"]  # type: ignore[assignment]
    assert sorted(d.split(">")[0] for d in extras["mc"]) == sorted(HEAVY)
    assert "fuzzysmc[mc]" in extras["test"]  # CI tests the Monte Carlo engine and the suite
    assert set(EXTRAS["mc"][0]) == set(HEAVY)


def test_missing_extra_message() -> None:
    exc = ModuleNotFoundError("No module named 'pyarrow.parquet'", name="pyarrow.parquet")
    assert "pip install 'fuzzysmc[mc]'" in (missing_extra(exc) or "")
    wrapped = RuntimeError("no engine")
    wrapped.__cause__ = ModuleNotFoundError("x", name="distributed")
    assert "'distributed'" in (missing_extra(wrapped) or "")
    assert missing_extra(ModuleNotFoundError("x", name="numpy")) is None
    assert missing_extra(ValueError("x")) is None


BLOCKED = textwrap.dedent(
    f"""
    import importlib.abc, sys
    class Block(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path=None, target=None):
            if name.split(".")[0] in {HEAVY!r}:
                raise ModuleNotFoundError(f"No module named {{name!r}}", name=name)
            return None
    sys.meta_path.insert(0, Block())
    """
)


def _python(code: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", BLOCKED + textwrap.dedent(code)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=600,
    )


def test_simulate_and_export_without_the_extra(tmp_path: Path) -> None:
    proc = _python(
        """
        import fuzzysmc
        from fuzzysmc.cli import main
        from fuzzysmc.export import export_c
        sc = fuzzysmc.load_scenario("paper_case1_fsmc_all", overrides={"simulation.t_final": 2.0})
        assert fuzzysmc.simulate(sc, backend="python").status == "ok"
        export_c(sc, "ap", name="ap")
        assert main(["run", "paper_case1_smc", "--set", "simulation.t_final=1.0", "--out", "r"]) == 0
        heavy = [m for m in sys.modules if m.split(".")[0] in ("dask", "distributed", "pyarrow")]
        assert not heavy, heavy
        print("ok")
        """,
        tmp_path,
    )
    assert proc.returncode == 0 and proc.stdout.strip().endswith("ok"), proc.stderr


def test_monte_carlo_without_the_extra_exits_2(tmp_path: Path) -> None:
    proc = _python(
        """
        from fuzzysmc.cli import main
        code = main(["montecarlo", "montecarlo_paper", "--runs", "2", "--out", "mc"])
        print("exit", code)
        """,
        tmp_path,
    )
    assert proc.stdout.strip().splitlines()[-1] == "exit 2", proc.stdout + proc.stderr
    assert "pip install 'fuzzysmc[mc]'" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_every_install_hint_names_the_index_and_the_clone() -> None:
    for extra in EXTRAS:
        exc = ModuleNotFoundError("x", name=EXTRAS[extra][0][0])
        hint = missing_extra(exc) or ""
        assert f"pip install 'fuzzysmc[{extra}]'" in hint, hint
        assert f"pip install '.[{extra}]'" in hint, hint
    stated = [  # a message written out (a docstring's ``...`` is documentation, not a message)
        f"{p.relative_to(REPO).as_posix()}: {line.strip()}"
        for p in (REPO / "src" / "fuzzysmc").rglob("*.py")
        if p.name != "extras.py"
        for line in p.read_text(encoding="utf-8").splitlines()
        if "pip install 'fuzzysmc[" in line and "``" not in line
    ]
    assert not stated, f"install hints written out instead of extras.install_hint: {stated}"
