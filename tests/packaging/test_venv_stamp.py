"""``scripts/_venv.sh`` reinstalls the editable install when what it depends on changed: a Python
file added, moved or removed (the editable install maps the files it saw), a C source or a build
file edited; not when a Python file's contents changed (read live)."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def _fingerprint(root: Path) -> str:
    proc = subprocess.run(
        ["bash", "-c", f"source {REPO / 'scripts' / '_venv.sh'} && install_fingerprint"],
        cwd=root,
        capture_output=True,
        text=True,
        check=True,
        timeout=60,
    )
    return proc.stdout.strip()


@pytest.mark.skipif(shutil.which("sha256sum") is None, reason="needs sha256sum")
def test_install_fingerprint_covers_what_an_editable_install_depends_on(tmp_path: Path) -> None:
    (tmp_path / "requirements").mkdir()
    (tmp_path / "requirements" / "ci.txt").write_text("numpy==2.0\n")
    (tmp_path / "pyproject.toml").write_text("[project]\nname = 'x'\n")
    pkg = tmp_path / "src" / "pkg"
    pkg.mkdir(parents=True)
    (pkg / "a.py").write_text("A = 1\n")
    (tmp_path / "runtime" / "src").mkdir(parents=True)
    (tmp_path / "runtime" / "src" / "step.c").write_text("int f(void) { return 1; }\n")
    seen = {_fingerprint(tmp_path)}

    def changed() -> bool:
        fp = _fingerprint(tmp_path)
        new = fp not in seen
        seen.add(fp)
        return new

    (pkg / "a.py").write_text("A = 2\n")  # contents of a Python file: read live
    assert not changed()
    (pkg / "__pycache__").mkdir()
    (pkg / "__pycache__" / "a.cpython-311.pyc").write_bytes(b"x")
    assert not changed()
    (pkg / "b.py").write_text("B = 1\n")  # added
    assert changed()
    (pkg / "b.py").rename(pkg / "c.py")  # moved
    assert changed()
    (tmp_path / "runtime" / "src" / "step.c").write_text("int f(void) { return 2; }\n")
    assert changed()
    (tmp_path / "runtime" / "build-x").mkdir()  # a build directory of the runtime: not a source
    (tmp_path / "runtime" / "build-x" / "gen.c").write_text("int g;\n")
    assert not changed()
    (tmp_path / "requirements" / "ci.txt").write_text("numpy==2.1\n")
    assert changed()
