"""The command line's one convention: every command module registers itself the same way, every
subcommand has a ``func(args, out, err)`` handler, and the shared options are declared once."""

from __future__ import annotations

import argparse
import ast
import inspect
from collections.abc import Iterator
from pathlib import Path

import pytest

import fuzzysmc.cli
from fuzzysmc.cli import COMMANDS, build_parser, options

SRC = Path(fuzzysmc.cli.__file__).resolve().parents[1]
SHARED = ("--set", "--backend", "--workers", "--scheduler", "--resume", "--force", "--no-figures")


def leaves(
    parser: argparse.ArgumentParser, path: str = "fuzzysmc"
) -> Iterator[tuple[str, argparse.ArgumentParser]]:
    """Every subcommand that runs something (``fis convert``, not ``fis``), with its path."""
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subs:
        yield path, parser
    for action in subs:
        for name, sub in action.choices.items():
            yield from leaves(sub, f"{path} {name}")


def test_every_command_module_registers_and_is_in_the_package() -> None:
    cli_dir = Path(fuzzysmc.cli.__file__).parent
    for module in COMMANDS:
        assert Path(str(module.__file__)).parent == cli_dir, module.__name__
        params = list(inspect.signature(module.register).parameters)
        assert params == ["sub", "parents"], module.__name__
    assert len(set(COMMANDS)) == len(COMMANDS)


def test_every_subcommand_has_a_handler_of_args_out_err() -> None:
    found = list(leaves(build_parser()))
    assert len(found) > 15
    for path, parser in found:
        func = parser.get_default("func")
        assert callable(func), f"{path}: no func"
        assert list(inspect.signature(func).parameters) == ["args", "out", "err"], path
        assert parser.get_default("handler") is None, f"{path}: a second convention"


def test_every_subcommand_takes_debug() -> None:
    for path, parser in leaves(build_parser()):
        assert "--debug" in parser._option_string_actions, path


def _declarations(path: Path) -> Iterator[tuple[str, int]]:
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and node.func.attr == "add_argument"
            and node.args
            and isinstance(node.args[0], ast.Constant)
            and node.args[0].value in SHARED
        ):
            yield str(node.args[0].value), node.lineno


def test_the_shared_options_are_declared_once_in_options_py() -> None:
    home = SRC / "cli" / "options.py"
    elsewhere = [
        f"{p.relative_to(SRC)}:{line}: {name}"
        for p in sorted(SRC.rglob("*.py"))
        if p != home
        for name, line in _declarations(p)
    ]
    assert not elsewhere, "declare these with fuzzysmc.cli.options: " + ", ".join(elsewhere)
    assert {name for name, _ in _declarations(home)} == set(SHARED)


def test_a_shared_option_means_the_same_in_every_command() -> None:
    seen: dict[str, set[tuple[object, ...]]] = {}
    for _, parser in leaves(build_parser()):
        for flag in SHARED:
            a = parser._option_string_actions.get(flag)
            if a is not None:
                shape = (a.dest, type(a).__name__, a.nargs, str(a.choices))
                seen.setdefault(flag, set()).add(shape)
    assert set(seen) == set(SHARED)
    for flag, shapes in seen.items():
        if flag not in ("--backend",):
            assert len(shapes) == 1, (flag, shapes)
    assert seen["--set"] == {("overrides", "_AppendAction", None, "None")}
    assert {s[3] for s in seen["--backend"]} == {str(options.BACKENDS)}
    assert options.BACKENDS == ("auto", "python", "c")


@pytest.mark.parametrize(("text", "ok"), [("3", True), ("0", False), ("x", False), ("-2", False)])
def test_int_at_least_refuses_with_the_bound(text: str, ok: bool) -> None:
    parse = options.int_at_least(1)
    if ok:
        assert parse(text) == 3
    else:
        with pytest.raises(argparse.ArgumentTypeError, match="integer|>= 1"):
            parse(text)


def test_a_bad_value_of_a_shared_type_exits_2_naming_the_option(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert fuzzysmc.cli.main(["suite", "--runs", "0", "--out", "x"]) == 2
    assert "argument --runs: must be >= 1, got 0" in capsys.readouterr().err
    assert fuzzysmc.cli.main(["montecarlo", "x", "--controllers", "a,,b"]) == 2
    assert "argument --controllers: expected NAME[,NAME...]" in capsys.readouterr().err


def test_the_commands_come_in_the_order_of_the_table() -> None:
    (action,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    names = list(action.choices)
    first = ["list", "validate", "run", "compare", "reproduce", "export-c", "fis", "suite"]
    assert names[: len(first)] == first
    assert names[-3:] == ["design", "montecarlo", "report"]
