"""The ``fuzzysmc`` command line: a thin layer over the public API.

Every subcommand is a thin handler over the public API; ``fuzzysmc --help`` lists them and
``fuzzysmc CMD --help`` explains one.

One convention: each module of :data:`COMMANDS` has ``register(sub, parents)``, which adds its
subcommands to the ``fuzzysmc`` subparsers, each with ``set_defaults(func=handler)`` where
``handler(args, out, err)`` returns the exit code; the options several commands take (``--set``,
``--backend``, ``--workers``/``--scheduler``, ``--resume``, ``--force``) are declared once, in
:mod:`fuzzysmc.cli.options`. A new command is a module with ``register`` and a row of the table.

Exit codes: ``0`` success, ``2`` bad input (malformed scenario, bad ``--set``, missing or foreign
directory, an output directory in use or that must not be replaced, a work limit, a filesystem
error, unavailable backend), ``1`` internal error, ``130`` interrupted. User errors print
``error: ...`` lines on stderr without a traceback; ``--debug`` shows the traceback of internal errors.
Outputs are written atomically under the output directory's lock: an error or Ctrl-C leaves no
half-written directory. See ``docs/cli.md`` ("Output rules").
"""

from __future__ import annotations

import argparse
import sys
import traceback
from types import ModuleType

from fuzzysmc.cli import (
    ardusub,
    core,
    design,
    export_c,
    fis,
    mavlink,
    mavlink_sim,
    montecarlo,
    new,
    suite,
    tune,
    vehicles,
)
from fuzzysmc.cli.options import (
    EXIT_INTERNAL,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_USAGE,
    debug_parent,
    formatter,
)
from fuzzysmc.errors import CommandError

__all__ = ["COMMANDS", "CLIError", "build_parser", "main"]

CLIError = CommandError  # the commands' user error (fuzzysmc.errors), under its old name

#: The command modules, in the order ``fuzzysmc --help`` lists their subcommands.
COMMANDS: tuple[ModuleType, ...] = (
    core,  # list, validate, run, compare, reproduce
    export_c,  # export-c
    fis,  # fis convert|show|plot
    suite,  # suite
    vehicles,  # identify, excite
    new,  # new
    mavlink,  # mavlink
    mavlink_sim,  # mavlink-sim
    ardusub,  # mavlink-outer, mavlink-excite
    tune,  # tune, tune-suite
    design,  # design
    montecarlo,  # montecarlo, report
)

_EPILOG = """\
examples:
  fuzzysmc list
  fuzzysmc validate paper_case2_fsmc_all
  fuzzysmc run paper_case1_smc --set disturbance.sigma=0 --set controller.k=30 --out runs/a
  fuzzysmc compare runs/a runs/b --out runs/a_vs_b
  fuzzysmc reproduce --out results/paper --seeds 5

exit codes: 0 ok, 2 bad input (including an output directory in use or that must not be
replaced, a work limit, a filesystem error), 1 internal error, 130 interrupted.
"""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``fuzzysmc`` (exposed for documentation and tests)."""
    from fuzzysmc import __version__

    parser = argparse.ArgumentParser(
        prog="fuzzysmc",
        description="Sliding mode control with fuzzy tuning for AUV depth control: run scenarios, "
        "compare runs and reproduce the paper.",
        epilog=_EPILOG,
        formatter_class=formatter,
    )
    parser.add_argument("--version", action="version", version=f"fuzzysmc {__version__}")
    parser.add_argument(
        "--debug", action="store_true", help="show the traceback of internal errors"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    parents = [debug_parent()]
    for module in COMMANDS:
        module.register(sub, parents=parents)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit code (the console script exits with it).

    Parameters
    ----------
    argv
        Arguments without the program name; default ``sys.argv[1:]``.
    """
    from fuzzysmc import outfile
    from fuzzysmc.cbackend import CBackendUnavailable
    from fuzzysmc.limits import WorkLimitError
    from fuzzysmc.rundir import RunDirError
    from fuzzysmc.scenario import ScenarioError

    args_list = list(sys.argv[1:] if argv is None else argv)
    out, err = sys.stdout, sys.stderr
    parser = build_parser()
    try:
        args = parser.parse_args(args_list)
    except SystemExit as exc:  # --help, --version, or a usage error (argparse printed it)
        status = exc.code
        return status if isinstance(status, int) else (EXIT_OK if status is None else EXIT_USAGE)
    if args.command is None:
        parser.print_help(err)
        return EXIT_USAGE
    args.argv = args_list
    try:
        with outfile.session():  # what an earlier command (in this process) wrote is not its own
            code: int = args.func(args, out, err)
        return code
    except ScenarioError as exc:
        head = f"{exc.source}: " if exc.source else ""
        if len(exc.problems) > 1:
            err.write(f"error: {head}{len(exc.problems)} problems\n")
            head = ""
        for problem in exc.problems:
            err.write(f"error: {head}{problem}\n")
        return EXIT_USAGE
    except (CLIError, RunDirError, CBackendUnavailable, WorkLimitError) as exc:
        lines = exc.lines if isinstance(exc, CLIError) else [str(exc)]
        for line in lines:
            err.write(f"error: {line}\n")
        return EXIT_USAGE
    except OSError as exc:  # permission, not a directory, no space...: the path and the reason
        where = exc.filename if exc.filename is not None else "output"
        err.write(f"error: {where}: {exc.strerror or exc}\n")
        return EXIT_USAGE
    except KeyboardInterrupt:
        err.write("\ninterrupted: nothing was written\n")
        return EXIT_INTERRUPTED
    except Exception as exc:  # an internal error: one line, traceback only with --debug
        from fuzzysmc.extras import missing_extra

        hint = missing_extra(exc)  # an optional dependency (an extra) is not installed
        if hint is not None:
            err.write(f"error: {args.command}: {hint}\n")
            return EXIT_USAGE
        if args.debug:
            traceback.print_exc(file=err)
        err.write(
            f"fuzzysmc: internal error: {type(exc).__name__}: {exc}"
            + ("" if args.debug else " (re-run with --debug for the traceback)")
            + "\n"
        )
        return EXIT_INTERNAL
