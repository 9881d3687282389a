"""The ``fuzzysmc`` command line: a thin layer over the public API.

Every subcommand is a thin handler over the public API; ``fuzzysmc --help`` lists them and
``fuzzysmc CMD --help`` explains one (the extension commands register themselves from their own
modules: ``cli_fis``, ``cli_vehicles``, ``suite``, ``montecarlo``).

Exit codes: ``0`` success, ``2`` bad input (malformed scenario, bad ``--set``, missing or foreign
directory, an output directory in use or that must not be replaced, a work limit, a filesystem
error, unavailable backend), ``1`` internal error, ``130`` interrupted. User errors print
``error: ...`` lines on stderr without a traceback; ``--debug`` shows the traceback of internal errors.
Outputs are written atomically under the output directory's lock: an error or Ctrl-C leaves no
half-written directory. See ``docs/cli.md`` ("Output rules").
"""

from __future__ import annotations

import argparse
import math
import sys
import traceback
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from fuzzysmc.errors import CommandError

__all__ = ["CLIError", "main"]

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_USAGE = 2
EXIT_INTERRUPTED = 130


CLIError = CommandError  # the commands' user error (fuzzysmc.errors), under its old name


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


def _formatter(prog: str) -> argparse.HelpFormatter:
    return argparse.RawDescriptionHelpFormatter(prog, max_help_position=30, width=100)


def _add_set(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override any scenario key (dotted path; the value is read as TOML, e.g. 30, inf, "
        "'tanh'); repeatable",
    )


def _add_backend(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--backend",
        choices=("auto", "python", "c"),
        default="auto",
        help="simulation backend (default: auto, which picks c when it is built)",
    )


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``fuzzysmc`` (exposed for documentation and tests)."""
    from fuzzysmc import __version__

    parser = argparse.ArgumentParser(
        prog="fuzzysmc",
        description="Sliding mode control with fuzzy tuning for AUV depth control: run scenarios, "
        "compare runs and reproduce the paper.",
        epilog=_EPILOG,
        formatter_class=_formatter,
    )
    parser.add_argument("--version", action="version", version=f"fuzzysmc {__version__}")
    parser.add_argument(
        "--debug", action="store_true", help="show the traceback of internal errors"
    )
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument(
        "--debug",
        action="store_true",
        default=argparse.SUPPRESS,
        help="show the traceback of internal errors",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser(
        "list",
        help="list the shipped scenarios and vehicles",
        description="List the shipped scenarios and vehicles with a one-line description each "
        "(--vehicles: the vehicles only).",
        epilog="examples:\n  fuzzysmc list\n  fuzzysmc list --vehicles\n",
        formatter_class=_formatter,
        parents=[common],
    )
    p.add_argument(
        "--vehicles", action="store_true", help="only the vehicles, each with what it is"
    )
    p.set_defaults(func=cmd_list)

    p = sub.add_parser(
        "validate",
        help="check a scenario: every problem at once, Theorem 1 gain check, fuzzy rule bases",
        description="Validate a scenario (shipped name or .toml path): report every problem at "
        "once (exit 2), then the Theorem 1 gain check and the fuzzy systems' checks as warnings "
        "(exit 0 unless --strict).",
        epilog="examples:\n  fuzzysmc validate paper_case2_fsmc_all\n"
        "  fuzzysmc validate my.toml --set controller.k=40 --strict\n",
        formatter_class=_formatter,
        parents=[common],
    )
    p.add_argument("scenario", metavar="SCENARIO", help="shipped scenario name or .toml file")
    _add_set(p)
    p.add_argument("--strict", action="store_true", help="treat warnings as errors (exit 2)")
    p.set_defaults(func=cmd_validate)

    p = sub.add_parser(
        "run",
        help="simulate one scenario into a run directory",
        description="Simulate one scenario and write a run directory: scenario.toml (resolved), "
        "result.npz, metrics.json, manifest.json and figures/ (PNG and SVG).",
        epilog="examples:\n  fuzzysmc run paper_case1_smc\n"
        "  fuzzysmc run paper_case1_smc --set disturbance.sigma=0 --set controller.k=30 "
        "--out runs/quiet\n  fuzzysmc run my.toml --set simulation.t_final=20 --no-figures\n",
        formatter_class=_formatter,
        parents=[common],
    )
    p.add_argument("scenario", metavar="SCENARIO", help="shipped scenario name or .toml file")
    _add_set(p)
    p.add_argument("--out", type=Path, help="run directory (default: runs/<scenario name>)")
    _add_backend(p)
    p.add_argument("--no-figures", action="store_true", help="skip the figures")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser(
        "compare",
        help="compare run directories: metrics table and overlay figures",
        description="Compare the runs of several run directories (written by 'fuzzysmc run'): "
        "a metrics table (Markdown, CSV, JSON) and overlay figures.",
        epilog="example:\n  fuzzysmc run paper_case1_smc --out runs/smc\n"
        "  fuzzysmc run paper_case1_fsmc_all --out runs/fsmc\n"
        "  fuzzysmc compare runs/smc runs/fsmc --out runs/smc_vs_fsmc\n",
        formatter_class=_formatter,
        parents=[common],
    )
    p.add_argument("runs", nargs="+", type=Path, metavar="RUN_DIR", help="run directories")
    p.add_argument("--out", type=Path, required=True, help="output directory")
    p.add_argument("--no-figures", action="store_true", help="skip the figures")
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser(
        "reproduce",
        help="reproduce the paper: the comparison matrix, tables, figures and index.md",
        description="Run the whole study (6 controllers x 2 cases x descent/ascent/sinusoid/"
        "thrust-limited descent x 2 error conventions x N seeds) and write tables, figures and an "
        "index.md into --out.",
        epilog="examples:\n  fuzzysmc reproduce\n  fuzzysmc reproduce --out /tmp/paper --seeds 10\n"
        "  fuzzysmc reproduce --set disturbance.sigma=0 --seeds 1 --out /tmp/quiet\n",
        formatter_class=_formatter,
        parents=[common],
    )
    p.add_argument(
        "--out",
        type=Path,
        default=Path("results/paper"),
        help="output directory (default: results/paper)",
    )
    p.add_argument(
        "--seeds",
        type=int,
        default=5,
        metavar="N",
        help="disturbance realisations per cell (default: 5)",
    )
    p.add_argument(
        "--root-seed",
        type=int,
        default=1,
        metavar="S",
        help="seed of realisation 0; realisation i uses S + i (default: 1)",
    )
    _add_set(p)
    p.add_argument(
        "--t-final",
        type=float,
        default=None,
        metavar="SECONDS",
        help="shorten every run's horizon (smoke tests; changes the numbers)",
    )
    _add_backend(p)
    p.add_argument("--no-figures", action="store_true", help="skip the figures")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.set_defaults(func=cmd_reproduce)

    from fuzzysmc import export

    export.add_parser(sub, parents=[common])
    from fuzzysmc import cli_fis

    cli_fis.add_parser(sub, parents=[common])
    _add_extension_commands(sub, common)
    return parser


def _add_extension_commands(sub: Any, common: argparse.ArgumentParser) -> None:
    """Subcommands implemented beside the CLI (Monte Carlo studies, the scenario suite)."""
    from fuzzysmc import suite
    from fuzzysmc.montecarlo import commands

    suite.add_parser(sub, parents=[common])
    from fuzzysmc import cli_vehicles

    cli_vehicles.register(sub, parents=[common])
    from fuzzysmc import cli_new

    cli_new.register(sub, parents=[common])
    from fuzzysmc import cli_mavlink

    cli_mavlink.register(sub, parents=[common])
    from fuzzysmc import cli_ardusub

    cli_ardusub.register(sub, parents=[common])
    from fuzzysmc import cli_tune

    cli_tune.register(sub, parents=[common])
    from fuzzysmc import cli_design

    cli_design.register(sub, parents=[common])
    before = set(sub.choices)
    commands.add_parsers(sub)
    for name in sorted(set(sub.choices) - before):
        handler = sub.choices[name].get_default("handler")
        if handler is not None:
            sub.choices[name].set_defaults(func=_adapt(handler))


def _adapt(handler: Any) -> Any:
    """A ``handler(args) -> int`` as a ``func(args, out, err) -> int``."""

    def func(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
        code: int = handler(args)
        return code

    return func


# --------------------------------------------------------------------------------------------------
# Commands
# --------------------------------------------------------------------------------------------------


def _overrides(items: Sequence[str]) -> dict[str, Any]:
    from fuzzysmc.scenario import parse_override

    out: dict[str, Any] = {}
    for item in items:
        key, value = parse_override(item)
        out[key] = value
    return out


def _load(args: argparse.Namespace) -> Any:
    import fuzzysmc

    return fuzzysmc.load_scenario(args.scenario, overrides=_overrides(args.overrides) or None)


def cmd_list(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc list``."""
    import fuzzysmc
    from fuzzysmc.cli_vehicles import write_vehicle_list

    if args.vehicles:
        write_vehicle_list(out, heading=False)
        return EXIT_OK
    names = fuzzysmc.list_scenarios()
    width = max((len(n) for n in names), default=0)
    for name, desc in names.items():
        out.write(f"{name:<{width}}  {desc}\n")
    write_vehicle_list(out)
    from fuzzysmc.cli_new import write_locations

    write_locations(out)
    return EXIT_OK


def _warnings(sc: Any) -> list[str]:
    import fuzzysmc

    warns = list(fuzzysmc.check_gain(sc).messages())
    for which in ("slope", "intercept", "gain"):
        spec = getattr(sc.controller, which)
        if spec is not None:
            warns += [f"controller.{which}: {p}" for p in fuzzysmc.build_fis(spec, which).check()]
    return warns


def cmd_validate(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc validate``."""
    sc = _load(args)
    warns = _warnings(sc)
    for w in warns:
        err.write(f"warning: {w}\n")
    if warns and args.strict:
        err.write(f"error: {len(warns)} warning(s) and --strict\n")
        return EXIT_USAGE
    tail = f" ({len(warns)} warning(s))" if warns else ""
    out.write(
        f"{args.scenario}: valid scenario {sc.name!r}, controller {sc.controller.label}{tail}\n"
    )
    from fuzzysmc.scenario.files import scenario_assumptions

    for line in scenario_assumptions(args.scenario, _overrides(args.overrides)):
        out.write(f"  {line}\n")
    return EXIT_OK


def cmd_run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc run``."""
    import fuzzysmc
    from fuzzysmc.metrics import has_sliding_surface
    from fuzzysmc.rundir import (
        RUN_KIND,
        check_target,
        default_run_dir,
        output_lock,
        write_run_dir,
    )
    from fuzzysmc.scenario import resolve_scenario_path
    from fuzzysmc.tables import METRIC_LABELS, metric_text

    overrides = _overrides(args.overrides)
    sc = fuzzysmc.load_scenario(args.scenario, overrides=overrides or None)
    for w in _warnings(sc):
        err.write(f"warning: {w}\n")
    # sc.name is a safe name; the kind of a --set controller.kind joins it (docs/cli.md)
    target = args.out if args.out is not None else default_run_dir(sc.name, overrides)
    inputs = [resolve_scenario_path(args.scenario)]
    command = ["fuzzysmc", *args.argv]
    with output_lock(target, command=command):  # held until the run directory is in place
        check_target(target, kind=RUN_KIND, inputs=inputs)  # before any simulation
        res = fuzzysmc.simulate(sc, backend=args.backend)

        def figures(directory: Path) -> list[Path]:
            from fuzzysmc import plots

            return list(plots.run_figures(res, directory, sc))

        write_run_dir(
            target,
            sc,
            res,
            figures=None if args.no_figures else figures,
            command=command,
            overrides=overrides,
            inputs=inputs,
        )
    m = fuzzysmc.compute_metrics(res).to_dict()
    out.write(
        f"{sc.name}: {sc.controller.label}, backend {res.meta.get('backend')}, "
        f"status {m['status']}\n"
    )
    surface = has_sliding_surface(res)
    for k in ("t_reach", "t_band", "t_settle", "overshoot_pct", "iae", "effort", "u_peak"):
        out.write(f"  {METRIC_LABELS[k]:<24} {metric_text(k, m[k], sliding_surface=surface)}\n")
    out.write(f"wrote {target}\n")
    return EXIT_OK


def _check_out(target: Path, kind: str, inputs: Sequence[Path] = ()) -> None:
    """Fail early (before any work) if ``target`` cannot be written or must not be replaced."""
    from fuzzysmc.rundir import check_target

    check_target(Path(target), kind=kind, inputs=inputs)


def cmd_compare(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc compare``."""
    from fuzzysmc.metrics import METRIC_NAMES, has_sliding_surface
    from fuzzysmc.rundir import atomic_dir, base_manifest, read_run_dir, write_json
    from fuzzysmc.tables import METRIC_LABELS, csv_text, markdown_table, metric_text, overrides_text

    runs = [read_run_dir(p) for p in args.runs]
    _check_out(args.out, "fuzzysmc.compare", inputs=args.runs)
    labels = [r.path.name for r in runs]
    if len(set(labels)) < len(labels):
        labels = [str(r.path) for r in runs]
    with atomic_dir(args.out, inputs=args.runs, command=["fuzzysmc", *args.argv]) as tmp:
        header = ["metric", *labels]
        surfaces = [has_sliding_surface(r.result) for r in runs]
        rows = [
            [
                METRIC_LABELS.get(k, k),
                *(
                    metric_text(k, r.metrics.get(k), sliding_surface=surf)
                    for r, surf in zip(runs, surfaces, strict=True)
                ),
            ]
            for k in METRIC_NAMES
        ]
        info = [
            ["scenario", *(str(r.manifest.get("scenario")) for r in runs)],
            ["controller", *(str(r.manifest.get("controller")) for r in runs)],
            ["seed", *(str(r.manifest.get("seed")) for r in runs)],
            ["backend", *(str(r.manifest.get("backend")) for r in runs)],
            ["overrides (--set)", *(overrides_text(r.manifest.get("overrides")) for r in runs)],
        ]
        (tmp / "comparison.md").write_text(
            "# Comparison\n\n" + markdown_table(header, info + rows), encoding="utf-8"
        )
        (tmp / "comparison.csv").write_text(
            csv_text(
                ["metric", *labels], [[k, *(r.metrics.get(k) for r in runs)] for k in METRIC_NAMES]
            ),
            encoding="utf-8",
        )
        write_json(
            tmp / "comparison.json",
            [
                {"run": str(r.path), "label": lab, "manifest": r.manifest, "metrics": r.metrics}
                for r, lab in zip(runs, labels, strict=True)
            ],
        )
        figs: list[str] = []
        if not args.no_figures:
            from fuzzysmc import plots

            files = plots.compare_figures(
                [(lab, r.result) for lab, r in zip(labels, runs, strict=True)], tmp / "figures"
            )
            figs = [p.relative_to(tmp).as_posix() for p in files]
        write_json(
            tmp / "manifest.json",
            base_manifest(
                "fuzzysmc.compare",
                backend=",".join(sorted({str(r.manifest.get("backend")) for r in runs})),
                extra={
                    "runs": [str(r.path) for r in runs],
                    "labels": labels,
                    "figures": figs,
                    "command": ["fuzzysmc", *args.argv],
                },
            ),
        )
    out.write(markdown_table(header, info + rows))
    out.write(f"wrote {args.out}\n")
    return EXIT_OK


def cmd_reproduce(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc reproduce``."""
    import fuzzysmc
    from fuzzysmc.reproduce import STUDY_KIND, StudyConfig, reproduce
    from fuzzysmc.rundir import output_lock
    from fuzzysmc.scenario import ScenarioError
    from fuzzysmc.tables import verdict_lines

    if args.seeds < 1:
        raise CLIError(f"--seeds: must be >= 1, got {args.seeds}")
    if args.root_seed < 0:
        raise CLIError(f"--root-seed: must be >= 0, got {args.root_seed}")
    if args.t_final is not None and not (math.isfinite(args.t_final) and args.t_final > 0):
        raise CLIError(f"--t-final: must be a positive number of seconds, got {args.t_final}")
    overrides = _overrides(args.overrides)
    if args.t_final is not None:  # the study's scenarios share the paper's time grid
        try:
            fuzzysmc.load_scenario(
                "paper_case1_smc", overrides={**overrides, "simulation.t_final": args.t_final}
            )
        except ScenarioError as exc:
            raise CLIError(*(f"--t-final {args.t_final:g}: {p}" for p in exc.problems)) from None
    cfg = StudyConfig(
        n_seeds=args.seeds,
        root_seed=args.root_seed,
        t_final=args.t_final,
        overrides=overrides,
    )
    command = ["fuzzysmc", *args.argv]
    with output_lock(args.out, command=command):
        _check_out(args.out, STUDY_KIND)
        res = reproduce(
            args.out,
            cfg,
            backend=args.backend,
            figures=not args.no_figures,
            progress=not args.quiet,
            command=command,
        )
    s = res.seconds
    parts = ", ".join(f"{k} {v:.1f} s" for k, v in s.items() if k != "total")
    out.write(
        f"reproduced the paper: {res.n_runs} runs, backend {res.backend}, "
        f"{s.get('total', math.nan):.1f} s ({parts})\n"
    )
    out.write(f"  index:   {res.index}\n")
    md = [p for p in res.tables if p.suffix == ".md"]
    out.write(f"  tables:  {', '.join(str(p) for p in md)} (each also .csv and .json)\n")
    if res.figures:
        out.write(f"  figures: {res.out / 'figures'} ({len(res.figures)} figures, PNG and SVG)\n")
    out.write("verdict (FSMC all vs SMC, from the tables):\n")
    for line in verdict_lines(res.headline):
        out.write(f"  {line}\n")
    return EXIT_OK


# --------------------------------------------------------------------------------------------------
# Entry point
# --------------------------------------------------------------------------------------------------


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


if __name__ == "__main__":
    sys.exit(main())
