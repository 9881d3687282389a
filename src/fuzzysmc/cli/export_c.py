"""``fuzzysmc export-c``: a scenario's controller as C data for the fsmc runtime (:mod:`fuzzysmc.export`).

Registered by :mod:`fuzzysmc.cli` (:func:`register`); bad input prints one ``error:`` line on
stderr and returns exit code 2 (no traceback).
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from fuzzysmc.cli.options import EXIT_OK, EXIT_USAGE, add_set, overrides
from fuzzysmc.export import ExportError, default_name, export_c
from fuzzysmc.rundir import RunDirError
from fuzzysmc.scenario import ScenarioError, load_scenario

__all__ = ["cmd_export_c", "register"]


def register(sub: Any, parents: Sequence[argparse.ArgumentParser] = ()) -> None:
    """Add ``export-c`` to the ``fuzzysmc`` subparsers."""
    p: argparse.ArgumentParser = sub.add_parser(
        "export-c",
        help="export the controller as C data for the fsmc runtime, with a closed-loop demo",
        description="Write the scenario's controller as C99 data (<name>_config.h/.c, every symbol "
        "prefixed with <name>_), a closed-loop demo main_<name>.c printing CSV "
        "t,z,w,u,s,lam,gamma,k, and a CMakeLists.txt that builds both against the runtime. The "
        "demo's output matches `fuzzysmc run SCENARIO --backend python`.",
        epilog="examples:\n  fuzzysmc export-c paper_case1_fsmc_all --out build/ap --name ap\n"
        "  cmake -S build/ap -B build/ap/build && cmake --build build/ap/build\n"
        "  build/ap/build/main_ap > ap.csv\n",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        parents=list(parents),
    )
    p.add_argument("scenario", metavar="SCENARIO", help="shipped scenario name or .toml file")
    add_set(p, "override any scenario key (dotted path; the value is read as TOML); repeatable")
    p.add_argument(
        "--out", type=Path, default=None, help="output directory (default: export/<name>)"
    )
    p.add_argument(
        "--name", default=None, help="C symbol prefix (default: the scenario name as an identifier)"
    )
    p.add_argument(
        "--no-noise",
        action="store_true",
        help="demo without disturbance noise (compare with disturbance.sigma=0)",
    )
    p.add_argument(
        "--runtime",
        type=Path,
        default=None,
        metavar="DIR",
        help="runtime sources the CMakeLists uses by default (default: found automatically)",
    )
    p.set_defaults(func=cmd_export_c)


def cmd_export_c(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc export-c``: 0 on success, 2 on bad input (one ``error:`` line)."""
    try:
        sc = load_scenario(args.scenario, overrides=overrides(args.overrides) or None)
        name = args.name if args.name is not None else default_name(sc.name)
        dest = args.out if args.out is not None else Path("export") / name
        files = export_c(
            sc, dest, name, noise="off" if args.no_noise else "data", runtime_dir=args.runtime
        )
    except ScenarioError as exc:
        head = f"{exc.source}: " if exc.source else ""
        err.write(f"error: {head}{'; '.join(exc.problems)}\n")
        return EXIT_USAGE
    except (ExportError, RunDirError) as exc:
        err.write(f"error: {exc}\n")
        return EXIT_USAGE
    out.write(f"exported {sc.controller.label} of {sc.name} as '{name}' into {dest}:\n")
    for f in files:
        out.write(f"  {f}\n")
    out.write(
        f"build: cmake -S {dest} -B {dest}/build && cmake --build {dest}/build && "
        f"{dest}/build/main_{name} > {name}.csv\n"
    )
    return EXIT_OK
