"""``fuzzysmc fis``: fuzzy systems in users' formats (fuzzylite FLL, MATLAB .fis, IEC 61131-7 FCL).

* ``fuzzysmc fis convert IN OUT``: the formats from the suffixes (``.fll``, ``.fis`` read and
  written; ``.fcl`` written);
* ``fuzzysmc fis show FILE``: variables, terms, rules and the rule-base checks;
* ``fuzzysmc fis plot FILE [--out FIG.png|.svg]``: memberships and the output surface.

A file the engine cannot represent exactly is refused with one ``error:`` line naming the file,
the line and the item (exit code 2). ``FILE`` may also name a shipped tuner: ``preset:slope``,
``preset:intercept``, ``preset:gain`` (the paper's systems).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, TextIO

from fuzzysmc.cli.options import EXIT_OK, EXIT_USAGE, add_force
from fuzzysmc.fuzzy import gain_system, intercept_system, slope_system
from fuzzysmc.fuzzy.figure import plot_system
from fuzzysmc.fuzzy.io import FisFormatError, read, write
from fuzzysmc.outfile import claim

__all__ = ["cmd_convert", "cmd_plot", "cmd_show", "load_system", "register"]

_SUFFIXES = ".fll, .fis (read and written), .fcl (written)"


def load_system(spec: str) -> Any:
    """The :class:`~fuzzysmc.fuzzy.FuzzySystem` of a file, or of ``preset:<slope|intercept|gain>``."""

    if spec.startswith("preset:"):
        presets: dict[str, Callable[[], Any]] = {
            "slope": slope_system,
            "intercept": intercept_system,
            "gain": gain_system,
        }
        which = spec.split(":", 1)[1]
        if which not in presets:
            raise FisFormatError(f"{spec}: unknown preset (known: slope, intercept, gain)")
        return presets[which]()
    return read(spec)  # no such file, a directory, a FIFO, a device: said by read()


def register(sub: Any, parents: Sequence[argparse.ArgumentParser] = ()) -> None:
    """Add ``fis`` (with ``convert``, ``show``, ``plot``) to the ``fuzzysmc`` subparsers."""
    parents = list(parents)
    p: argparse.ArgumentParser = sub.add_parser(
        "fis",
        help="fuzzy systems in fuzzylite FLL, MATLAB .fis and FCL: convert, show, plot",
        description="Read and write the tuners' fuzzy systems in the formats of other tools: "
        f"{_SUFFIXES}. Conversions are exact; what fuzzysmc cannot represent is refused "
        "(exit 2) with the file, line and item.",
        epilog="examples:\n  fuzzysmc fis convert preset:slope slope.fll\n"
        "  fuzzysmc fis convert slope.fll slope.fis\n  fuzzysmc fis show slope.fis\n"
        "  fuzzysmc fis plot slope.fll --out slope.png\n",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        parents=parents,
    )
    actions = p.add_subparsers(dest="fis_command", metavar="ACTION", required=True)
    c = actions.add_parser(
        "convert", help="convert between formats (from the suffixes)", parents=parents
    )
    c.add_argument(
        "input", metavar="IN", help="a .fll or .fis file, or preset:slope|intercept|gain"
    )
    c.add_argument("output", metavar="OUT", type=Path, help=f"the file to write ({_SUFFIXES})")
    add_force(c)
    c.set_defaults(func=cmd_convert)
    s = actions.add_parser("show", help="print variables, terms, rules and checks", parents=parents)
    s.add_argument("file", metavar="FILE", help="a .fll or .fis file, or preset:NAME")
    s.set_defaults(func=cmd_show)
    g = actions.add_parser(
        "plot", help="memberships and output surface (PNG or SVG)", parents=parents
    )
    g.add_argument("file", metavar="FILE", help="a .fll or .fis file, or preset:NAME")
    g.add_argument(
        "--out",
        type=Path,
        default=None,
        help="figure file, .png or .svg (default: FILE's stem.png)",
    )
    add_force(g)
    g.set_defaults(func=cmd_plot)


def _inputs(spec: str) -> list[str]:
    return [] if spec.startswith("preset:") else [spec]


def _fail(err: TextIO, exc: Exception) -> int:
    err.write(f"error: {exc}\n")
    return EXIT_USAGE


def cmd_convert(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc fis convert IN OUT``."""

    try:
        claim(args.output, force=args.force, inputs=_inputs(args.input), option="OUT")
        system = load_system(args.input)
        path = write(system, args.output, force=args.force, inputs=_inputs(args.input))
    except FisFormatError as exc:
        return _fail(err, exc)
    out.write(
        f"wrote {system.name} ({len(system.inputs)} inputs, {system.n_rules} rules) to {path}\n"
    )
    return EXIT_OK


def _describe(system: Any) -> list[str]:
    lines = [
        f"{system.name}: zero-order Sugeno, conjunction {system.conjunction}, defuzzifier "
        f"{system.defuzzifier}",
        "inputs (clamped to their range):",
    ]
    for v in system.inputs:
        lines.append(f"  {v.name} in [{v.lo:g}, {v.hi:g}]")
        for term, mf in v.terms:
            lines.append(f"    {term:<8} {mf.kind}({', '.join(f'{p:g}' for p in mf.params)})")
    o = system.output
    lines.append(f"output {o.name} (default {o.default:g} when no rule fires):")
    lines += [f"    {term:<8} {value:g}" for term, value in o.terms]
    lines.append(f"rules ({system.n_rules}):")
    lines += [f"  {k:>3}  {rule.text}" for k, rule in enumerate(system.rules, start=1)]
    problems = system.check()
    lines.append("checks: " + ("ready" if not problems else f"{len(problems)} remarks"))
    lines += [f"  - {p}" for p in problems]
    return lines


def cmd_show(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc fis show FILE``."""

    try:
        system = load_system(args.file)
    except FisFormatError as exc:
        return _fail(err, exc)
    out.write("\n".join(_describe(system)) + "\n")
    return EXIT_OK


def cmd_plot(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc fis plot FILE [--out FIG]``."""

    target = args.out
    if target is None:
        stem = (
            args.file.split(":", 1)[1] if args.file.startswith("preset:") else Path(args.file).stem
        )
        target = Path(f"{stem}.png")
    if target.suffix.lower() not in (".png", ".svg"):
        err.write(f"error: --out {target}: the figure must be a .png or .svg file\n")
        return EXIT_USAGE
    try:
        claim(target, force=args.force, inputs=_inputs(args.file))
        system = load_system(args.file)
        path = plot_system(system, target, force=args.force, inputs=_inputs(args.file))
    except FisFormatError as exc:
        return _fail(err, exc)
    except OSError as exc:
        err.write(f"error: {target}: cannot write: {exc}\n")
        return EXIT_USAGE
    out.write(f"wrote {path}\n")
    return EXIT_OK
