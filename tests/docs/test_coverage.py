"""The documentation documents everything that exists: every subcommand of the argument parser has a
section in ``docs/cli.md``, and every public subpackage (one with ``__all__``) is in the API
reference (a ``::: fuzzysmc.NAME`` directive of ``docs/reference/``, rendered by mkdocstrings; the
strict site build, ``test_site.py``, then fails on a broken one)."""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import re
from pathlib import Path

import fuzzysmc
from fuzzysmc import cli

ROOT = Path(__file__).resolve().parents[2]


def subcommands() -> list[str]:
    for action in cli.build_parser()._actions:
        if isinstance(action, argparse._SubParsersAction):
            return list(action.choices)
    raise AssertionError("no subcommands")


def test_every_subcommand_has_a_section_in_the_cli_page() -> None:
    headings = [h for h in (ROOT / "docs/cli.md").read_text().splitlines() if h.startswith("## ")]
    names = {m for h in headings for m in re.findall(r"`fuzzysmc ([a-z][a-z-]*)", h)}
    missing = [c for c in subcommands() if c not in names]
    assert len(subcommands()) > 10
    assert not missing, f"docs/cli.md has no '## `fuzzysmc NAME ...`' section for {missing}"


def test_every_public_subpackage_is_in_the_api_reference() -> None:
    text = "\n".join(p.read_text() for p in (ROOT / "docs/reference").glob("*.md"))
    documented = set(re.findall(r"^::: (fuzzysmc(?:\.\w+)*)", text, re.MULTILINE))
    assert "fuzzysmc" in documented
    missing = []
    for mod in pkgutil.iter_modules(fuzzysmc.__path__):
        if not mod.ispkg or mod.name.startswith("_"):
            continue
        if getattr(importlib.import_module(f"fuzzysmc.{mod.name}"), "__all__", None) is None:
            continue  # a data folder (shipped scenarios), not an API
        name = f"fuzzysmc.{mod.name}"
        if not any(d == name or d.startswith(name + ".") for d in documented):
            missing.append(name)
    assert not missing, f"not in docs/reference/*.md: {missing}"
