"""Command-line commands of tuning: ``tune`` and ``tune-suite`` (:mod:`fuzzysmc.tune`).

Registered by :mod:`fuzzysmc.cli` (:func:`register`). User errors print ``error: ...`` lines on
stderr and return exit code 2 (no traceback); a missing ``tune`` extra names it.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from fuzzysmc.cli.options import (
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_USAGE,
    add_backend,
    add_no_figures,
    add_resume,
    add_workers,
    formatter,
)
from fuzzysmc.errors import CommandError

__all__ = ["cmd_tune", "cmd_tune_suite", "register"]


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--budget",
        type=int,
        default=None,
        metavar="N",
        help="candidate evaluations, the hand-picked one included (default: 200)",
    )
    p.add_argument(
        "--samples",
        type=int,
        default=None,
        metavar="M",
        help="training runs sampled from [montecarlo.vary] (default: 16)",
    )
    p.add_argument(
        "--validation",
        type=int,
        default=None,
        metavar="V",
        help="held-out validation runs, other seeds (default: 64)",
    )
    p.add_argument(
        "--objective",
        action="append",
        default=[],
        metavar="EXPR",
        help="e.g. 'mean(iae)', 'cvar90(iae + 0.01*effort)'; repeat for NSGA-II",
    )
    p.add_argument(
        "--constraint",
        action="append",
        default=[],
        metavar="EXPR",
        help="e.g. 'u_peak <= 400', 'chattering <= 500', 'diverged == 0', "
        "'thrust_max = 100' (N, applied); repeatable",
    )
    p.add_argument(
        "--method",
        choices=("cmaes", "nsga2"),
        default=None,
        help="optimiser (default: cmaes, nsga2 with several objectives)",
    )
    p.add_argument("--popsize", type=int, default=None, metavar="P", help="population size")
    p.add_argument(
        "--restarts",
        type=int,
        default=0,
        metavar="N",
        help="IPOP restarts of CMA-ES: a stopped run starts again with twice the population, at "
        "most N times (default: 0)",
    )
    p.add_argument(
        "--replicates",
        type=int,
        default=1,
        metavar="R",
        help="tune R times with optimiser seeds S..S+R-1 on the same runs (DIR/rep-NN); results as "
        "median and IQR over replicates (default: 1, no rep-NN directories)",
    )
    p.add_argument(
        "--mismatch",
        default=None,
        metavar="NAME",
        help="model uncertainty of the sampled runs: 'standard' (mass, d_q, d_l +-30 %%, W - B "
        "+-5 N, thrust +-15 %%, lag, sensor rate and noise) or 'none' (default: the scenario's "
        "[montecarlo.vary.mismatch])",
    )
    add_workers(
        p,
        type=int,
        workers_help="local Dask worker processes (0: in this process; default: 0)",
        scheduler_help="address of a running Dask scheduler",
        scheduler_metavar="ADDR",
    )
    add_resume(p, "continue an interrupted run exactly")
    p.add_argument(
        "--seed",
        type=int,
        default=None,
        metavar="S",
        help="seed of the optimiser and root seed of the sampled runs (default: [tune] seed; "
        "without either, the runs use the [montecarlo] seed and the optimiser 0)",
    )
    add_backend(p, default=None, help=None)
    add_no_figures(p)


def register(sub: Any, parents: Sequence[argparse.ArgumentParser] = ()) -> None:
    """Add ``tune`` and ``tune-suite`` to the ``fuzzysmc`` subparsers."""
    p = sub.add_parser(
        "tune",
        help="tune one controller kind on a scenario's sampled runs (CMA-ES or NSGA-II)",
        description="Optimise a controller kind's declared parameters ([tune.space] restricts "
        "them) over M Monte Carlo-sampled runs (the same runs for every candidate), under hard "
        "constraints; re-evaluate on held-out runs; write the tuned scenario, the history, "
        "figures and summary.md.",
        epilog="examples:\n"
        "  fuzzysmc tune montecarlo_paper --controller smc --budget 200 --samples 16 "
        "--constraint 'u_peak <= 400' --out runs/tune_smc\n"
        "  fuzzysmc tune suite_paper_case2 --controller fsmc --objective iae --objective effort "
        "--method nsga2 --budget 400 --out runs/front\n",
        formatter_class=formatter,
        parents=list(parents),
    )
    p.add_argument("scenario", metavar="SCENARIO", help="shipped scenario name or .toml file")
    p.add_argument(
        "--controller",
        required=True,
        metavar="KIND",
        help="the controller kind to tune (smc, fsmc, pid, ...: an unknown kind lists them all)",
    )
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output directory")
    p.add_argument(
        "--warm-start",
        default=None,
        metavar="TOML",
        help="with --controller fsmc: start at the fuzzy controller equal to the smc of this "
        "scenario file (a tuned.toml of 'tune --controller smc'); the result is never worse on "
        "training than that smc",
    )
    _common(p)
    p.set_defaults(func=cmd_tune)

    q = sub.add_parser(
        "tune-suite",
        help="tune every controller kind on every suite scenario: a tuned leaderboard",
        description="Every controller kind tuned with the same budget, samples and constraints on "
        "each suite scenario and each vehicle; a tuned leaderboard beside the hand-picked one with "
        "bootstrap intervals on the validation runs, and Pareto figures with every controller's "
        "front. A constraint limit may be a multiple of the scenario's full thrust "
        "('u_peak <= thrust', 'chattering <= 0.5*thrust'): its thrust limit, or 400 N for an ideal "
        "thruster.",
        epilog="example:\n"
        "  fuzzysmc tune-suite --vehicles remus100,bluerov2_heavy --budget 200 "
        "--constraint 'chattering <= 0.5*thrust' --constraint 'diverged == 0' --out runs/ts\n",
        formatter_class=formatter,
        parents=list(parents),
    )
    q.add_argument("--out", type=Path, required=True, metavar="DIR", help="output directory")
    q.add_argument("--scenarios", default=None, metavar="A,B", help="suite scenario keys")
    q.add_argument("--controllers", default=None, metavar="A,B", help="controller kinds")
    q.add_argument(
        "--tasks",
        default="step10",
        metavar="A,B",
        help="what each scenario's vehicle is asked to do: step10 (the scenario), small_steps "
        "(0.5-2 m through the shaped reference), tug (hold 5 m through a step in W - B); "
        "default: step10",
    )
    q.add_argument(
        "--warm-start",
        action="store_true",
        help="start each fsmc at the fuzzy controller equal to the same replicate's tuned smc",
    )
    q.add_argument(
        "--vehicles",
        default=None,
        metavar="A,B",
        help="vehicles (paper, remus100, bluerov2_heavy, bluerov2): only their suite scenarios",
    )
    _common(q)
    q.set_defaults(func=cmd_tune_suite)


def _report(err: TextIO, exc: BaseException) -> int:
    problems = getattr(exc, "problems", None) or getattr(exc, "lines", None) or [str(exc)]
    source = getattr(exc, "source", "")
    head = f"{source}: " if source else ""
    for line in problems:
        err.write(f"error: {head}{line}\n")
    return EXIT_USAGE


def _checks(args: argparse.Namespace) -> None:
    from fuzzysmc.montecarlo.mismatch import PRESETS

    bad = []
    if args.budget is not None and args.budget < 2:
        bad.append(f"--budget: must be >= 2, got {args.budget}")
    if args.samples is not None and args.samples < 1:
        bad.append(f"--samples: must be >= 1, got {args.samples}")
    if args.validation is not None and args.validation < 0:
        bad.append(f"--validation: must be >= 0, got {args.validation}")
    if args.workers is not None and args.workers < 0:
        bad.append(f"--workers: must be >= 0, got {args.workers}")
    if args.popsize is not None and args.popsize < 2:
        bad.append(f"--popsize: must be >= 2, got {args.popsize}")
    if args.restarts < 0:
        bad.append(f"--restarts: must be >= 0, got {args.restarts}")
    if args.replicates < 1:
        bad.append(f"--replicates: must be >= 1, got {args.replicates}")
    if args.mismatch is not None and args.mismatch not in PRESETS:
        bad.append(f"--mismatch: unknown {args.mismatch!r} (known: {', '.join(PRESETS)})")
    if bad:
        raise CommandError(*bad)


def _interrupted(args: argparse.Namespace, err: TextIO) -> int:
    """Ctrl-C: say what is kept and the command that continues it exactly (exit 130)."""
    kept = sorted(Path(args.out).glob("**/history/gen-*.parquet"))
    if not kept:
        err.write("\ninterrupted: nothing was written\n")
        return EXIT_INTERRUPTED
    argv = ["fuzzysmc", *getattr(args, "argv", [])]
    again = shlex.join(argv + ([] if args.resume else ["--resume"]))
    err.write(
        f"\ninterrupted: {len(kept)} finished generations are kept in {args.out}; continue "
        f"exactly where it stopped with:\n  {again}\n"
    )
    return EXIT_INTERRUPTED


def cmd_tune(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc tune``."""
    from fuzzysmc.montecarlo.mismatch import PRESETS
    from fuzzysmc.scenario import ScenarioError, load_scenario
    from fuzzysmc.tune import TuneDirError, make_problem, tune, tune_replicated
    from fuzzysmc.tune.engine import TuneInputError

    try:
        _checks(args)
        sc = load_scenario(args.scenario)
        warm = None if args.warm_start is None else load_scenario(args.warm_start).controller
        problem = make_problem(
            sc,
            args.controller,
            objectives=args.objective,
            constraints=args.constraint,
            samples=args.samples,
            validation=args.validation,
            seed=args.seed,
            backend=args.backend,
            source=args.scenario,
            mismatch="scenario" if args.mismatch is None else PRESETS[args.mismatch],
            warm_start=warm,
        )
        spec = sc.tune
        method = args.method or (spec.method if spec and spec.method else None)
        method = method or ("nsga2" if len(problem.objectives) > 1 else "cmaes")
        budget = args.budget or (spec.budget if spec and spec.budget else 200)
        seed = args.seed if args.seed is not None else (spec.seed if spec and spec.seed else 0)
        opts: dict[str, Any] = {
            "budget": budget,
            "method": method,
            "workers": 0 if args.workers is None and args.scheduler is None else args.workers,
            "scheduler": args.scheduler,
            "resume": args.resume,
            "popsize": args.popsize,
            "progress": True,
            "progress_stream": err if err is not None else sys.stderr,
            "restarts": args.restarts,
        }
        if args.replicates > 1:
            data = tune_replicated(
                problem,
                args.out,
                replicates=args.replicates,
                seed=seed,
                figures=not args.no_figures,
                **opts,
            )
            d = data["replicates"][sc.name]["kinds"][problem.kind]
            med = d["val_objective"]["median"]
            out.write(
                f"tuned {problem.kind} on {sc.name}, {args.replicates} replicates: "
                f"{problem.objectives[0].text} median {d['train_objective']['median']:.6g} "
                f"(training), {'n/a' if med is None else f'{med:.6g}'} (validation); "
                f"{args.out}/replicates.md\n"
            )
            return EXIT_OK
        _, summary = tune(problem, args.out, seed=seed, figures=not args.no_figures, **opts)
    except (ScenarioError, TuneDirError, TuneInputError, CommandError) as exc:
        return _report(err, exc)
    except KeyboardInterrupt:
        return _interrupted(args, err)
    t = summary["tuned"]
    obj = t["training"]["objectives"][0]
    val = t.get("validation", {}).get("objectives", [None])[0]
    means = t.get("validation", t["training"])["means"]
    out.write(
        f"tuned {problem.kind} on {sc.name}: {problem.objectives[0].text} = {obj:.6g} (training), "
        f"{'n/a' if val is None else f'{val:.6g}'} (validation); {args.out}/summary.md\n"
        f"  mean IAE {means['iae']:.4g} m s, chattering {means['chattering']:.4g} N/s, "
        f"reversals {means['reversals']:.4g}/min ("
        + ("validation" if "validation" in t else "training")
        + " runs)\n"
    )
    return EXIT_OK


def cmd_tune_suite(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc tune-suite``."""
    from fuzzysmc.montecarlo.mismatch import PRESETS
    from fuzzysmc.scenario import ScenarioError
    from fuzzysmc.tune import TuneDirError
    from fuzzysmc.tune.engine import TuneInputError
    from fuzzysmc.tune.suite import run_tune_suite

    try:
        _checks(args)
        res = run_tune_suite(
            args.out,
            scenarios=args.scenarios.split(",") if args.scenarios else None,
            kinds=args.controllers.split(",") if args.controllers else None,
            vehicles=args.vehicles.split(",") if args.vehicles else None,
            budget=args.budget or 100,
            samples=args.samples,
            validation=args.validation,
            objectives=args.objective,
            constraints=args.constraint,
            method=args.method or "cmaes",
            seed=args.seed or 0,
            workers=0 if args.workers is None and args.scheduler is None else args.workers,
            scheduler=args.scheduler,
            resume=args.resume,
            popsize=args.popsize,
            backend=args.backend,
            progress_stream=err,
            replicates=args.replicates,
            mismatch="scenario" if args.mismatch is None else PRESETS[args.mismatch],
            warm_start=args.warm_start,
            restarts=args.restarts,
            tasks=args.tasks.split(","),
        )
    except (ScenarioError, TuneDirError, TuneInputError, CommandError) as exc:
        return _report(err, exc)
    except KeyboardInterrupt:
        return _interrupted(args, err)
    out.write(f"tuned leaderboard: {res}\n")
    return EXIT_OK
