"""Every quick-start command of the README runs (the set-up scripts aside).

The commands are read from the README's first ``bash`` block under "## Quick start", so a command
added there is exercised with no edit here. They run in order in a temporary directory (they write
``runs/``, ``results/`` and ``build/``, which git ignores, and nothing else), through the
installed console entry point. The README writes them as the activated environment runs them
(``fuzzysmc ...`` after ``source .venv/bin/activate``).
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PREFIX = "fuzzysmc "
SET_UP = ("bash scripts/", "source .venv/bin/activate")
OUTPUTS = {"runs", "results", "build"}  # ignored by git (.gitignore)


def quickstart_commands() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("## Quick start", 1)[1]
    block = re.search(r"```bash\n(.*?)```", section, re.DOTALL)
    assert block is not None, "README: no bash block under '## Quick start'"
    out = []
    for line in block.group(1).splitlines():
        cmd = line.split("  #", 1)[0].strip()
        if not cmd or cmd.startswith(SET_UP):
            continue
        assert cmd.startswith(PREFIX), f"README quick start: unexpected command {cmd!r}"
        out.append(cmd[len(PREFIX) :])
    return out


def test_the_quickstart_block_is_found() -> None:
    cmds = quickstart_commands()
    assert len(cmds) >= 5
    assert any(c.startswith("run ") for c in cmds)


@pytest.mark.slow
def test_every_quickstart_command_runs(tmp_path: Path) -> None:
    for cmd in quickstart_commands():
        proc = subprocess.run(
            [sys.executable, "-m", "fuzzysmc", *shlex.split(cmd)],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            timeout=900,
        )
        assert proc.returncode == 0, f"fuzzysmc {cmd}\n{proc.stdout[-1500:]}\n{proc.stderr[-1500:]}"
        assert "warning: controller.k" not in proc.stderr, cmd  # no ineffective knob in the README
        assert "do not increase in the order" not in proc.stderr, cmd  # no inverted rules
    left = {p.name for p in tmp_path.iterdir()}
    assert left <= OUTPUTS, (
        f"the quick start leaves {sorted(left - OUTPUTS)} in the repository root"
    )
    ignored = (ROOT / ".gitignore").read_text(encoding="utf-8").split()
    assert all(f"{d}/" in ignored for d in OUTPUTS)


@pytest.mark.slow
def test_the_python_quickstart_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The README's "From Python" block runs as shown and writes the run figures."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("### From Python", 1)[1]
    block = re.search(r"```python\n(.*?)```", section, re.DOTALL)
    assert block is not None, "README: no python block under '### From Python'"
    monkeypatch.chdir(tmp_path)
    exec(compile(block.group(1), "README.md", "exec"), {"__name__": "readme"})
    assert (tmp_path / "figures" / "overview.png").is_file()
