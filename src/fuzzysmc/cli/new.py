"""``fuzzysmc new``: an editable copy of a shipped scenario, and where the shipped files are.

Registered by :mod:`fuzzysmc.cli` (:func:`register`); :func:`write_locations` adds the folders of the
shipped TOML files to ``fuzzysmc list``. The copy keeps the source's comments, takes the new name,
is validated before it is written, and is written atomically; an existing file is kept unless
``--force``.
"""

from __future__ import annotations

import argparse
import importlib.resources
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from fuzzysmc.cli.options import EXIT_OK, EXIT_USAGE, add_force, formatter
from fuzzysmc.outfile import write_text
from fuzzysmc.scenario import parse_scenario, resolve_scenario_path, shipped_dir

__all__ = ["cmd_new", "new_scenario_text", "register", "write_locations"]

_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*")
_NAME_LINE = re.compile(r'^name\s*=\s*"(?:[^"\\]|\\.)*"[ \t]*(#.*)?$', re.MULTILINE)


def register(sub: Any, parents: Sequence[argparse.ArgumentParser] = ()) -> None:
    """Add ``new`` to the ``fuzzysmc`` subparsers."""
    p = sub.add_parser(
        "new",
        help="write an editable copy of a shipped scenario",
        description="Write NAME.toml, a copy of a shipped scenario (or of any scenario file) with "
        "its comments and the new name, ready to edit and run. Every key is described in "
        "docs/reference/scenario.md.",
        epilog="examples:\n  fuzzysmc new my_case --from paper_case1_smc\n"
        "  fuzzysmc new deep --from paper_case2_fsmc_all --out scenarios/deep.toml\n"
        "  fuzzysmc run my_case.toml\n",
        formatter_class=formatter,
        parents=list(parents),
    )
    p.add_argument("name", metavar="NAME", help="name of the new scenario (letters, digits, _-.)")
    p.add_argument(
        "--from",
        dest="source",
        default="paper_case1_smc",
        metavar="SCENARIO",
        help="shipped scenario name or .toml file to copy (default: paper_case1_smc)",
    )
    p.add_argument("--out", type=Path, help="file to write (default: NAME.toml here)")
    add_force(p)
    p.set_defaults(func=cmd_new)


def new_scenario_text(source_text: str, name: str, source: str) -> str:
    """The copy: a header line, then ``source_text`` with its ``name`` set to ``name``."""
    quoted = '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'
    head = f"# A copy of {source} (fuzzysmc new); every key: docs/reference/scenario.md\n"
    m = _NAME_LINE.search(source_text)
    first_table = re.search(r"^\[", source_text, re.MULTILINE)
    if m is not None and (first_table is None or m.start() < first_table.start()):
        body = source_text[: m.start()] + f"name = {quoted}" + source_text[m.end() :]
    else:
        body = f"name = {quoted}\n" + source_text
    return head + body


def write_locations(out: TextIO) -> None:
    """The folders of the shipped scenario and vehicle files (for ``fuzzysmc list``)."""
    vehicles = Path(str(importlib.resources.files("fuzzysmc") / "vehicles"))
    out.write(f"\nshipped scenario files: {shipped_dir()}\n")
    out.write(f"shipped vehicle files:  {vehicles}\n")
    out.write("an editable copy: fuzzysmc new NAME --from SCENARIO\n")


def cmd_new(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc new``."""
    name: str = args.name
    if _NAME.fullmatch(name) is None or name.endswith(".toml"):
        err.write(
            f"error: NAME: {name!r} is not a scenario name (letters, digits, '_', '-', '.'; "
            "no .toml: the file is NAME.toml)\n"
        )
        return EXIT_USAGE
    src = resolve_scenario_path(args.source)  # ScenarioError (exit 2) when unknown
    text = new_scenario_text(src.read_text(encoding="utf-8"), name, str(args.source))
    parse_scenario(text, source=str(src))  # the copy must load (ScenarioError otherwise)
    target: Path = args.out if args.out is not None else Path(f"{name}.toml")
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        err.write(f"error: --out: no such directory {str(parent)!r}\n")
        return EXIT_USAGE
    write_text(target, text, force=args.force, inputs=[src])  # OutputFileError: exit 2
    out.write(f"wrote {target} (a copy of {args.source}); run it with: fuzzysmc run {target}\n")
    return EXIT_OK
