"""``fuzzysmc montecarlo`` and ``fuzzysmc report``: Monte Carlo studies (:mod:`fuzzysmc.montecarlo`).

Registered by :mod:`fuzzysmc.cli` (:func:`register`). Each handler returns the exit code: 0 ok, 2
bad input (scenario, arguments, output directory), 1 internal error, 130 interrupted (the finished
chunks are kept and the message says how to resume).
"""

from __future__ import annotations

import argparse
import shlex
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from fuzzysmc.cli import options
from fuzzysmc.cli.options import (
    EXIT_INTERRUPTED,
    EXIT_OK,
    add_backend,
    add_force,
    add_resume,
    add_set,
    add_workers,
    int_at_least,
    name_list,
)
from fuzzysmc.cli.options import EXIT_USAGE as EXIT_INPUT
from fuzzysmc.extras import missing_extra
from fuzzysmc.limits import WorkLimitError, check_memory, run_bytes
from fuzzysmc.montecarlo.engine import StudyInterrupted, run_study
from fuzzysmc.montecarlo.evaluate import FLOAT_METRICS, table_schema
from fuzzysmc.montecarlo.replay import replay_toml
from fuzzysmc.montecarlo.sampling import make_study
from fuzzysmc.montecarlo.store import StudyDirError, read_results
from fuzzysmc.montecarlo.summary import write_report
from fuzzysmc.numtext import number_text
from fuzzysmc.rundir import RunDirError, output_lock
from fuzzysmc.scenario import ScenarioError, load_scenario

__all__ = ["cmd_montecarlo", "cmd_report", "register", "resume_command"]

_nonneg_int = int_at_least(0)


def _pos_int(text: str) -> int:
    v = _nonneg_int(text)
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {v}")
    return v


def register(sub: Any, parents: Sequence[argparse.ArgumentParser] = ()) -> None:
    """Add ``montecarlo`` and ``report`` to the ``fuzzysmc`` subparsers."""
    p = sub.add_parser(
        "montecarlo",
        help="Monte Carlo robustness study (locally or on a Dask cluster)",
        description=(
            "Run N sampled runs of SCENARIO (its [montecarlo] section says what varies) for every "
            "controller, on a local Dask cluster (default: one worker per CPU), on an existing one "
            "(--scheduler), or in this process (--workers 0). Finished chunks are saved as they "
            "come; Ctrl-C keeps them and --resume completes the study."
        ),
        epilog=(
            "examples:\n"
            "  fuzzysmc montecarlo montecarlo_paper --runs 1000              "
            "# -> results/montecarlo/montecarlo_paper\n"
            "  fuzzysmc montecarlo montecarlo_paper --runs 1000 --resume     # after a Ctrl-C\n"
            "  fuzzysmc montecarlo montecarlo_paper --runs 200 --controllers smc,fsmc_all "
            "--workers 0 --out results/mc200\n"
            "  fuzzysmc montecarlo montecarlo_paper --scheduler tcp://127.0.0.1:8786 --runs 10000\n"
            "  fuzzysmc montecarlo montecarlo_paper --replay 17 > run17.toml  # one run, as a scenario\n"
            "\nexit codes: 0 ok, 2 bad input, 1 internal error, 130 interrupted (resume hint printed)."
        ),
        formatter_class=argparse.RawDescriptionHelpFormatter,
        parents=list(parents),
    )
    p.add_argument("scenario", help="shipped scenario name or path to a .toml file")
    p.add_argument("--runs", type=_pos_int, help="number of runs (default: montecarlo.runs)")
    p.add_argument(
        "--controllers",
        type=name_list,
        metavar="A,B,...",
        help="declared controllers to run, in this order (default: all)",
    )
    add_workers(
        p,
        type=_nonneg_int,
        workers_help="worker processes of the local cluster (default: one per CPU; 0 = no Dask)",
        scheduler_help="run on an existing cluster (tcp://host:8786)",
    )
    p.add_argument(
        "--out", type=Path, metavar="DIR", help="study directory (default: results/montecarlo/NAME)"
    )
    add_resume(p, "complete the study held in --out")
    add_force(
        p,
        "replace the study held in --out (another study, or this one from scratch); only the "
        "files a study writes are deleted",
    )
    p.add_argument("--seed", type=_nonneg_int, metavar="S", help="root seed (montecarlo.seed)")
    p.add_argument("--chunk-size", type=_nonneg_int, metavar="K", help="runs per chunk")
    add_backend(p, default=None, help="simulation backend")
    add_set(p, "override a scenario key (TOML value), e.g. simulation.t_final=20")
    p.add_argument(
        "--replay",
        type=_nonneg_int,
        metavar="RUN",
        help="print the scenario TOML of run RUN (first --controllers) and exit",
    )
    p.add_argument("--no-report", action="store_true", help="skip summary and plots")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_montecarlo)

    r = sub.add_parser(
        "report",
        help="rebuild a Monte Carlo study's summary and plots from its table",
        description="Rebuild summary.json, summary.md, plots/ and worst/ from DIR/results.parquet.",
        epilog=(
            "examples:\n"
            "  fuzzysmc report results/montecarlo/montecarlo_paper\n"
            "  fuzzysmc report results/montecarlo/montecarlo_paper --resamples 20000 "
            "--bootstrap-seed 7\n"
            "  fuzzysmc report results/montecarlo/montecarlo_paper/results.parquet --no-plots"
        ),
        formatter_class=argparse.RawDescriptionHelpFormatter,
        parents=list(parents),
    )
    r.add_argument("dir", type=Path, metavar="DIR", help="study directory (or its results.parquet)")
    r.add_argument("--resamples", type=_pos_int, help="bootstrap resamples")
    r.add_argument("--bootstrap-seed", type=_nonneg_int, help="bootstrap seed")
    r.add_argument("--no-plots", action="store_true", help="skip the figures")
    r.set_defaults(func=cmd_report)


def _err(err: TextIO, msg: str) -> None:
    print(f"fuzzysmc: error: {msg}", file=err)


def resume_command(study: Any, out_dir: Path) -> str:
    """The command that completes ``study`` in ``out_dir``."""
    parts = [
        "fuzzysmc",
        "montecarlo",
        study.source or study.base.name,
        "--runs",
        str(study.runs),
        "--seed",
        str(study.seed),
        "--controllers",
        ",".join(study.controller_names),
        "--chunk-size",
        str(study.chunk_size),
        "--backend",
        study.backend,
    ]
    for o in study.overrides:
        parts += ["--set", o]
    parts += ["--out", str(out_dir), "--resume"]
    return shlex.join(parts)


def cmd_montecarlo(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc montecarlo``."""
    try:
        overrides = options.overrides(args.overrides)
        sc = load_scenario(args.scenario, overrides=overrides or None)
        study = make_study(
            sc,
            runs=args.runs,
            seed=args.seed,
            controllers=args.controllers,
            chunk_size=args.chunk_size,
            backend=args.backend,
            source=str(args.scenario),
            overrides=list(args.overrides),
        )
        runs_key = "--runs" if args.runs is not None else "montecarlo.runs"
        check_study_limits(study, runs_key, report=not args.no_report)
    except ScenarioError as exc:
        _err(err, str(exc))
        return EXIT_INPUT
    except Exception as exc:  # the C backend requested but missing, or the mc extra, for two
        hint = missing_extra(exc)
        _err(err, f"montecarlo: {hint}" if hint is not None else str(exc))
        return EXIT_INPUT
    if args.replay is not None:
        name = args.controllers[0] if args.controllers else None
        out.write(replay_toml(study, args.replay, name))
        return EXIT_OK
    out_dir: Path = args.out or Path("results") / "montecarlo" / study.base.name
    print(
        f"montecarlo: {study.runs} runs x {len(study.controllers)} controllers "
        f"({', '.join(study.controller_names)}; baseline {study.baseline}), {study.n_chunks} "
        f"chunks of {study.chunk_size}, backend {study.backend} -> {out_dir}",
        file=err,
    )
    command = ["fuzzysmc", *getattr(args, "argv", sys.argv[1:])]
    try:
        with output_lock(out_dir, command=command):  # held through the study and its report
            return _study_and_report(study, out_dir, args, err)
    except RunDirError as exc:  # the lock is held by another command, or cannot be created
        _err(err, str(exc))
        return EXIT_INPUT


def _study_and_report(study: Any, out_dir: Path, args: argparse.Namespace, err: TextIO) -> int:
    try:
        outcome = run_study(
            study,
            out_dir,
            workers=args.workers,
            scheduler=args.scheduler,
            resume=args.resume,
            progress=not args.quiet,
            force=getattr(args, "force", False),
        )
    except (StudyDirError, RunDirError) as exc:
        _err(err, str(exc))
        return EXIT_INPUT
    except OSError as exc:
        _err(err, f"{exc.filename or out_dir}: {exc.strerror or exc}")
        return EXIT_INPUT
    except StudyInterrupted as exc:
        print(
            f"\ninterrupted: {exc.done} of {exc.total} chunks are saved in {exc.out_dir}; "
            f"resume with:\n  {resume_command(study, out_dir)}",
            file=err,
        )
        return EXIT_INTERRUPTED
    except KeyboardInterrupt:  # before the study started
        print("\ninterrupted", file=err)
        return EXIT_INTERRUPTED
    done = outcome.runs_computed * len(study.controllers)
    rate = done / outcome.seconds if outcome.seconds > 0 and done else 0.0
    print(
        f"montecarlo: {outcome.computed} chunks computed, {outcome.reused} reused, "
        f"{done} simulations in {outcome.seconds:.1f} s ({rate:.1f} runs x controllers/s, "
        f"{outcome.engine}); table {outcome.table}",
        file=err,
    )
    if not args.no_report:
        code = _report(out_dir, err, plots=True)
        if code:
            return code
    return EXIT_OK


def _report(
    path: Path, err: TextIO, *, plots: bool, resamples: int | None = None, seed: int | None = None
) -> int:
    where = path if path.is_dir() else path.parent
    if not where.is_dir():  # a report never creates directories
        _err(err, f"{path}: no results table (no such directory)")
        return EXIT_INPUT
    try:
        _check_report_limits(path, resamples)
        with output_lock(where):
            summary = write_report(path, plots=plots, resamples=resamples, seed=seed)
    except (StudyDirError, ScenarioError, RunDirError, WorkLimitError) as exc:
        _err(err, str(exc))
        return EXIT_INPUT
    except OSError as exc:
        _err(err, f"{exc.filename or where}: {exc.strerror or exc}")
        return EXIT_INPUT
    for c, d in summary["controllers"].items():
        iae = d["metrics"]["iae"]["mean"]
        chat = d["metrics"].get("chattering", {}).get("mean")
        chattering = "" if chat is None else f", chattering {number_text(chat, 4)} N/s"
        print(
            f"  {c:>16}: failure rate {d['failure_rate']:.3f}{failure_text(d)}, mean IAE "
            f"{number_text(iae, 4)} m s{chattering}",
            file=err,
        )
    print(f"report: {where / 'summary.md'}", file=err)
    return EXIT_OK


def _check_report_limits(path: Path, resamples: int | None) -> None:
    """Refuse a bootstrap whose resample arrays would not fit in memory (before allocating)."""
    key = "--resamples"
    if resamples is None:
        _, info = read_results(path)
        resamples = int(info.get("study", {}).get("bootstrap", {}).get("resamples", 0))
        key = "montecarlo.bootstrap.resamples"
    _check_bootstrap(key, resamples)


def _check_bootstrap(key: str, resamples: int) -> None:
    n_arrays = len(FLOAT_METRICS) + 2
    check_memory(
        key, 8.0 * resamples * n_arrays + 64 * 2**20, f"{resamples} resamples x {n_arrays} x 8 B"
    )


def check_study_limits(study: Any, runs_key: str, *, report: bool = True) -> None:
    """Refuse a study whose table, chunks or report would not fit in memory (before writing)."""
    rows = study.runs * len(study.controllers)
    row_bytes = 8 * len(table_schema()) + 64  # float columns + the two strings, over-estimated
    check_memory(
        runs_key,
        float(rows) * row_bytes + 200.0 * study.n_chunks,
        f"{study.runs} runs x {len(study.controllers)} controllers x {row_bytes} B per row of the "
        "results table",
    )
    n_steps = study.base.simulation.timing.n_steps
    substeps = study.base.simulation.substeps
    check_memory(
        "--chunk-size",
        float(study.chunk_size) * run_bytes(n_steps, substeps),
        f"{study.chunk_size} runs per chunk x {n_steps} steps of traces",
    )
    if report:
        boot = study.to_dict().get("bootstrap", {})
        _check_bootstrap("montecarlo.bootstrap.resamples", int(boot.get("resamples", 0)))


def cmd_report(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc report``."""
    return _report(
        args.dir, err, plots=not args.no_plots, resamples=args.resamples, seed=args.bootstrap_seed
    )


def failure_text(d: dict[str, Any]) -> str:
    """``" (diverged 52: most at low plant.damping, 225.1 to 233.9 of 225 to 275)"``: how a
    controller's runs failed and the sampled parameter they concentrate at (empty without failures).
    """
    parts = [f"{k.replace('_', ' ')} {n}" for k, n in d["failures"].items() if n]
    if not parts:
        return ""
    why = d.get("failure_driver")
    if why:
        (f_lo, f_hi), (a_lo, a_hi) = why["failed_range"], why["all_range"]
        parts[-1] += (
            f": most at {why['direction']} {why['parameter']}, {f_lo:.4g} to {f_hi:.4g} "
            f"of {a_lo:.4g} to {a_hi:.4g} sampled"
        )
    return " (" + ", ".join(parts) + ")"
