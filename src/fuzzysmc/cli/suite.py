"""``fuzzysmc suite``: every controller on the realism scenario suite (:mod:`fuzzysmc.suite`).

Registered by :mod:`fuzzysmc.cli` (:func:`register`); exit codes: 0 done, 2 bad input (``error:``
lines), 130 interrupted (the command that resumes is printed).
"""

from __future__ import annotations

import argparse
import math
import shlex
import textwrap
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from fuzzysmc.cli.options import (
    add_backend,
    add_resume,
    add_set,
    add_workers,
    int_at_least,
    name_list,
)
from fuzzysmc.rundir import RunDirError, output_lock
from fuzzysmc.suite.definition import (
    DEFAULT_RUNS,
    DEFAULT_SEED,
    EXIT_INPUT,
    EXIT_INTERRUPTED,
    EXIT_OK,
    SUITE_CONTROLLERS,
    SUITE_SCENARIOS,
    SUITE_VEHICLES,
    SuiteError,
    SuiteInterrupted,
    scenario_vehicle,
)
from fuzzysmc.suite.orchestration import run_suite

__all__ = ["cmd_suite", "register", "resume_command"]


def _seconds(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected seconds, got {text!r}") from None
    if not (math.isfinite(v) and v > 0.0):
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds, got {text!r}")
    return v


def register(sub: Any, parents: Sequence[argparse.ArgumentParser] = ()) -> None:
    """Add ``suite`` to the ``fuzzysmc`` subparsers."""
    keys = ", ".join(k for k, _ in SUITE_SCENARIOS)
    names = ", ".join(n for n, _ in SUITE_CONTROLLERS)
    p: argparse.ArgumentParser = sub.add_parser(
        "suite",
        help="every controller on the realism scenario suite: Monte Carlo studies and a leaderboard",
        description=textwrap.fill(
            "Run every controller on every suite scenario through the Monte Carlo engine (one "
            "study per scenario, the same sampled runs for every controller) and write a "
            "leaderboard (Markdown, CSV, JSON: mean and 95 % bootstrap interval of IAE, settling "
            "time, overshoot, effort, chattering, peak thrust, failure rate, rank) with figures "
            "and an index.md into --out. See docs/suite.md.",
            96,
        )
        + "\n\n"
        + textwrap.fill(
            f"vehicles: {', '.join(SUITE_VEHICLES)} (the paper's has the first "
            f"{sum(scenario_vehicle(k) == SUITE_VEHICLES[0] for k, _ in SUITE_SCENARIOS)} "
            "scenarios; every other vehicle one, its fuzzysmc design output at the default step, the "
            "other controllers' gains scaled from the designed SMC, docs/suite.md)",
            96,
            subsequent_indent="  ",
        )
        + "\n"
        + textwrap.fill(f"scenarios: {keys}", 96, subsequent_indent="  ")
        + "\n"
        + textwrap.fill(f"controllers: {names}", 96, subsequent_indent="  "),
        epilog="examples:\n  fuzzysmc suite --out results/suite\n"
        "  fuzzysmc suite --runs 200 --out results/suite200\n"
        "  fuzzysmc suite --out results/suite --resume           # after a Ctrl-C\n"
        "  fuzzysmc suite --runs 3 --t-final 10 --scenarios paper_case1,waves "
        "--controllers smc,pid --out /tmp/s\n"
        "  fuzzysmc suite --vehicles remus100,bluerov2_heavy --out results/suite_vehicles\n\n"
        "exit codes: 0 ok, 2 bad input, 1 internal error, 130 interrupted.\n",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        parents=list(parents),
    )
    p.add_argument(
        "--runs",
        type=int_at_least(1),
        default=DEFAULT_RUNS,
        metavar="N",
        help=f"sampled runs per scenario (default: {DEFAULT_RUNS})",
    )
    p.add_argument(
        "--out",
        type=Path,
        default=Path("results/suite"),
        metavar="DIR",
        help="output directory (default: results/suite)",
    )
    add_resume(p, "complete the suite held in --out")
    p.add_argument("--scenarios", type=name_list, metavar="A,B,...", help="subset of the scenarios")
    p.add_argument(
        "--controllers", type=name_list, metavar="A,B,...", help="subset of the controllers"
    )
    p.add_argument(
        "--vehicles",
        type=name_list,
        metavar="A,B,...",
        help="only the scenarios of these vehicles (default: every vehicle)",
    )
    add_workers(
        p,
        type=int_at_least(0),
        workers_help="worker processes of a local Dask cluster (default: one per CPU; 0 = no Dask)",
        scheduler_help="run on an existing Dask cluster (tcp://host:8786)",
    )
    p.add_argument(
        "--seed",
        type=int_at_least(0),
        default=DEFAULT_SEED,
        metavar="S",
        help=f"root seed (default: {DEFAULT_SEED})",
    )
    p.add_argument(
        "--t-final",
        type=_seconds,
        metavar="SECONDS",
        help="shorten every run's horizon (smoke tests; changes the numbers)",
    )
    add_set(p, "override a key of every scenario (TOML value); repeatable")
    add_backend(
        p, help="simulation backend (default: auto = c when it runs every controller of a scenario)"
    )
    p.add_argument("--chunk-size", type=int_at_least(1), metavar="K", help="runs per chunk")
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=cmd_suite)


def resume_command(args: argparse.Namespace) -> str:
    """The command that completes the suite of ``args``."""
    parts = ["fuzzysmc", "suite", "--runs", str(args.runs), "--seed", str(args.seed)]
    if args.scenarios:
        parts += ["--scenarios", ",".join(args.scenarios)]
    if args.controllers:
        parts += ["--controllers", ",".join(args.controllers)]
    if args.vehicles:
        parts += ["--vehicles", ",".join(args.vehicles)]
    if args.t_final is not None:
        parts += ["--t-final", repr(args.t_final)]
    for o in args.overrides:
        parts += ["--set", o]
    if args.backend != "auto":
        parts += ["--backend", args.backend]
    if args.chunk_size is not None:
        parts += ["--chunk-size", str(args.chunk_size)]
    if args.workers is not None:
        parts += ["--workers", str(args.workers)]
    if args.scheduler is not None:
        parts += ["--scheduler", args.scheduler]
    parts += ["--out", str(args.out), "--resume"]
    return shlex.join(parts)


def cmd_suite(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc suite``: 0 done, 2 bad input (``error:`` lines), 130 interrupted."""
    try:
        with output_lock(args.out):  # held for the whole suite
            outcome = run_suite(
                args.out,
                runs=args.runs,
                scenarios=args.scenarios,
                controllers=args.controllers,
                vehicles=args.vehicles,
                workers=args.workers,
                scheduler=args.scheduler,
                seed=args.seed,
                progress=not args.quiet,
                resume=args.resume,
                t_final=args.t_final,
                overrides=list(args.overrides),
                backend=args.backend,
                chunk_size=args.chunk_size,
                plots=not args.no_plots,
                progress_stream=err,
            )
    except RunDirError as exc:
        err.write(f"error: {exc}\n")
        return EXIT_INPUT
    except SuiteError as exc:
        for line in exc.lines:
            err.write(f"error: {line}\n")
        return EXIT_INPUT
    except SuiteInterrupted as exc:
        err.write(
            f"\ninterrupted in scenario {exc.scenario} ({exc.detail}) in {exc.out_dir}; "
            f"resume with:\n  {resume_command(args)}\n"
        )
        return EXIT_INTERRUPTED
    computed = sum(outcome.study_seconds.values())
    out.write(
        f"suite: {len(outcome.backends)} scenarios, {outcome.computed_chunks} chunks computed, "
        f"{outcome.reused_chunks} reused, {computed:.1f} s simulating, {outcome.seconds:.1f} s in "
        f"all -> {outcome.out_dir / 'index.md'}\n"
    )
    return EXIT_OK
