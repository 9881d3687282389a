"""The commands the documentation shows exist, and the runnable ones run.

* Every ``fuzzysmc SUBCOMMAND --flag`` in a shell code block of ``docs/`` or the README (fenced
  ``bash``/``sh``/``shell`` blocks, and indented lines starting with ``fuzzysmc``) names a subcommand
  and options of the argument parser (``fuzzysmc.cli.build_parser``).
* A fenced ``bash`` block right after a line ``<!-- runnable -->`` is runnable: the runnable blocks of
  a page run in order, as one ``bash -euo pipefail`` script, in an empty directory, with the
  environment's ``fuzzysmc`` and ``python`` first on ``PATH``. Every how-to page has at least one.
"""

from __future__ import annotations

import argparse
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from fuzzysmc import __main__ as main_module
from fuzzysmc import cli

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
MARK = "<!-- runnable -->"
FENCE = re.compile(r"^```(\w*)[^\n]*\n(.*?)^```", re.DOTALL | re.MULTILINE)
SHELL = {"bash", "sh", "shell", "console"}


def pages() -> list[Path]:
    return [ROOT / "README.md", *sorted(DOCS.rglob("*.md"))]


def runnable_blocks(text: str) -> list[str]:
    """The bodies of the fenced bash blocks that follow a ``<!-- runnable -->`` line."""
    out = []
    for m in FENCE.finditer(text):
        before = text[: m.start()].rstrip().rsplit("\n", 1)[-1].strip()
        if before == MARK:
            assert m.group(1) == "bash", f"a runnable block must be bash: {m.group(0)[:60]!r}"
            out.append(m.group(2))
    return out


def shell_lines(text: str) -> list[str]:
    """Command lines of the shell blocks of a page (heredoc bodies left out)."""
    lines: list[str] = []
    for m in FENCE.finditer(text):
        if m.group(1) in SHELL:
            heredoc = None
            for line in m.group(2).splitlines():
                if heredoc is not None:
                    if line.strip() == heredoc:
                        heredoc = None
                    continue
                h = re.search(r"<<-?\s*'?\"?(\w+)", line)
                if h:
                    heredoc = h.group(1)
                lines.append(line)
    in_fence = False
    for line in text.splitlines():  # indented code (outside fences) starting with fuzzysmc
        if line.startswith("```"):
            in_fence = not in_fence
        elif not in_fence and re.match(r"^ {4,}fuzzysmc ", line):
            lines.append(line.strip())
    return lines


def fuzzysmc_commands(line: str) -> list[list[str]]:
    """The argument lists of the ``fuzzysmc`` invocations on one shell line."""
    try:
        tokens = shlex.split(line, comments=True)
    except ValueError:  # an unbalanced quote in prose-like code: nothing to check
        return []
    out: list[list[str]] = []
    current: list[str] | None = None
    for tok in tokens:
        if tok in {"&&", "||", "|", ";", "&"} or tok.startswith((">", "<", "2>")):
            if current is not None:
                out.append(current)
            current = None
            continue
        if current is None and (tok == "fuzzysmc" or tok.endswith("/fuzzysmc")):
            current = []
        elif current is not None:
            current.append(tok)
    if current is not None:
        out.append(current)
    return out


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def _options(parser: argparse.ArgumentParser) -> set[str]:
    return {s for action in parser._actions for s in action.option_strings}


def check_command(args: list[str], parser: argparse.ArgumentParser) -> list[str]:
    """Problems of one invocation: an unknown subcommand or option (``python -m fuzzysmc``'s
    build-system queries, such as ``--cmake-dir``, are answered by ``fuzzysmc.__main__``)."""
    if len(args) == 1 and args[0] in ("--cmake-dir", "--include-dir", "--runtime-dir"):
        return [] if main_module.main(args) == 0 else [f"{args[0]} failed"]
    subs = _subparsers(parser)
    problems = []
    i = 0
    while i < len(args) and args[i].startswith("-"):  # options of this level (fuzzysmc --version)
        if args[i].split("=", 1)[0] not in _options(parser):
            problems.append(f"unknown option {args[i]}")
        i += 1
    if not subs or i >= len(args):
        for a in args[i:]:
            if a.startswith("--") and a.split("=", 1)[0] not in _options(parser):
                problems.append(f"unknown option {a}")
        return problems
    name = args[i]
    if name not in subs:
        return [*problems, f"unknown subcommand {name!r}"]
    return problems + [f"{name}: {p}" for p in check_command(args[i + 1 :], subs[name])]


def test_command_check_can_fail() -> None:
    parser = cli.build_parser()
    assert check_command(["run", "x", "--out", "d"], parser) == []
    assert check_command(["fis", "convert", "a", "b"], parser) == []
    assert check_command(["run", "x", "--nope"], parser) == ["run: unknown option --nope"]
    assert check_command(["frobnicate"], parser) == ["unknown subcommand 'frobnicate'"]
    assert fuzzysmc_commands("a && .venv/bin/fuzzysmc list > x  # --bad") == [["list"]]


def test_every_shown_command_exists(capsys: pytest.CaptureFixture[str]) -> None:
    parser = cli.build_parser()
    problems = []
    n = 0
    for page in pages():
        for line in shell_lines(page.read_text(encoding="utf-8")):
            for args in fuzzysmc_commands(line):
                n += 1
                problems += [
                    f"{page.relative_to(ROOT)}: {line.strip()}: {p}"
                    for p in check_command(args, parser)
                ]
    assert n > 50  # the pages were read
    assert not problems, "\n".join(problems)


def test_every_howto_page_has_runnable_commands() -> None:
    for page in sorted((DOCS / "howto").glob("*.md")):
        assert runnable_blocks(page.read_text(encoding="utf-8")), f"{page.name}: no runnable block"


RUNNABLE = [p for p in pages() if runnable_blocks(p.read_text(encoding="utf-8"))]


@pytest.mark.slow
@pytest.mark.parametrize("page", RUNNABLE, ids=[p.stem for p in RUNNABLE])
def test_runnable_blocks_run(page: Path, tmp_path: Path) -> None:
    text = page.read_text(encoding="utf-8")
    if "mavlink" in text and "fuzzysmc mavlink" in "".join(runnable_blocks(text)):
        pytest.importorskip("pymavlink")
    if "cmake " in "".join(runnable_blocks(text)) and shutil.which("cmake") is None:
        pytest.skip("cmake is not installed")
    script = "set -euo pipefail\n" + "\n".join(runnable_blocks(text))
    bindir = str(Path(sys.executable).parent)
    env = {**os.environ, "PATH": bindir + os.pathsep + os.environ.get("PATH", "")}
    env["PYTHONUNBUFFERED"] = "1"
    proc = subprocess.run(
        ["bash", "-c", script],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert proc.returncode == 0, (
        f"{page.relative_to(ROOT)}: exit {proc.returncode}\n"
        f"{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    )
