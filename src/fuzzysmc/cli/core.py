"""The core commands: ``list``, ``validate``, ``run``, ``compare`` and ``reproduce``.

Registered by :mod:`fuzzysmc.cli` (:func:`register`); each handler is a thin layer over the public
API in ``fuzzysmc/__init__.py``.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from fuzzysmc.cli import options
from fuzzysmc.cli.options import (
    EXIT_OK,
    EXIT_USAGE,
    add_backend,
    add_no_figures,
    add_set,
    formatter,
)
from fuzzysmc.errors import CommandError

__all__ = ["cmd_compare", "cmd_list", "cmd_reproduce", "cmd_run", "cmd_validate", "register"]


def register(sub: Any, parents: Sequence[argparse.ArgumentParser] = ()) -> None:
    """Add ``list``, ``validate``, ``run``, ``compare`` and ``reproduce`` to the subparsers."""
    common = list(parents)
    p = sub.add_parser(
        "list",
        help="list the shipped scenarios and vehicles",
        description="List the shipped scenarios and vehicles with a one-line description each "
        "(--vehicles: the vehicles only).",
        epilog="examples:\n  fuzzysmc list\n  fuzzysmc list --vehicles\n",
        formatter_class=formatter,
        parents=common,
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
        formatter_class=formatter,
        parents=common,
    )
    p.add_argument("scenario", metavar="SCENARIO", help="shipped scenario name or .toml file")
    add_set(p)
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
        formatter_class=formatter,
        parents=common,
    )
    p.add_argument("scenario", metavar="SCENARIO", help="shipped scenario name or .toml file")
    add_set(p)
    p.add_argument("--out", type=Path, help="run directory (default: runs/<scenario name>)")
    add_backend(p)
    add_no_figures(p)
    p.set_defaults(func=cmd_run)

    p = sub.add_parser(
        "compare",
        help="compare run directories: metrics table and overlay figures",
        description="Compare the runs of several run directories (written by 'fuzzysmc run'): "
        "a metrics table (Markdown, CSV, JSON) and overlay figures.",
        epilog="example:\n  fuzzysmc run paper_case1_smc --out runs/smc\n"
        "  fuzzysmc run paper_case1_fsmc_all --out runs/fsmc\n"
        "  fuzzysmc compare runs/smc runs/fsmc --out runs/smc_vs_fsmc\n",
        formatter_class=formatter,
        parents=common,
    )
    p.add_argument("runs", nargs="+", type=Path, metavar="RUN_DIR", help="run directories")
    p.add_argument("--out", type=Path, required=True, help="output directory")
    add_no_figures(p)
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser(
        "reproduce",
        help="reproduce the paper: the comparison matrix, tables, figures and index.md",
        description="Run the whole study (6 controllers x 2 cases x descent/ascent/sinusoid/"
        "thrust-limited descent x 2 error conventions x N seeds) and write tables, figures and an "
        "index.md into --out.",
        epilog="examples:\n  fuzzysmc reproduce\n  fuzzysmc reproduce --out /tmp/paper --seeds 10\n"
        "  fuzzysmc reproduce --set disturbance.sigma=0 --seeds 1 --out /tmp/quiet\n",
        formatter_class=formatter,
        parents=common,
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
    add_set(p)
    p.add_argument(
        "--t-final",
        type=float,
        default=None,
        metavar="SECONDS",
        help="shorten every run's horizon (smoke tests; changes the numbers)",
    )
    add_backend(p)
    add_no_figures(p)
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.set_defaults(func=cmd_reproduce)


# --------------------------------------------------------------------------------------------------
# Commands
# --------------------------------------------------------------------------------------------------


def _load(args: argparse.Namespace) -> Any:
    import fuzzysmc

    return fuzzysmc.load_scenario(
        args.scenario, overrides=options.overrides(args.overrides) or None
    )


def cmd_list(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzysmc list``."""
    import fuzzysmc
    from fuzzysmc.cli.vehicles import write_vehicle_list

    if args.vehicles:
        write_vehicle_list(out, heading=False)
        return EXIT_OK
    names = fuzzysmc.list_scenarios()
    width = max((len(n) for n in names), default=0)
    for name, desc in names.items():
        out.write(f"{name:<{width}}  {desc}\n")
    write_vehicle_list(out)
    from fuzzysmc.cli.new import write_locations

    write_locations(out)
    return EXIT_OK


def _warnings(sc: Any) -> list[str]:
    import fuzzysmc
    from fuzzysmc.scenario.sanity import scenario_warnings

    warns = list(fuzzysmc.check_gain(sc).messages()) + scenario_warnings(sc)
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

    for line in scenario_assumptions(args.scenario, options.overrides(args.overrides)):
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

    overrides = options.overrides(args.overrides)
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
    shown = ("t_reach", "t_band", "t_settle", "overshoot_pct", "iae", "chattering", "reversals")
    for k in (*shown, "effort", "u_peak"):
        out.write(f"  {METRIC_LABELS[k]:<24} {metric_text(k, m[k], sliding_surface=surface)}\n")
    out.write(f"wrote {target}\n")
    return EXIT_OK


def _check_out(target: Path, kind: str, inputs: Sequence[Path] = ()) -> None:
    """Fail early (before any work) if ``target`` cannot be written or must not be replaced."""
    from fuzzysmc.rundir import check_target

    check_target(Path(target), kind=kind, inputs=inputs)


def _legend(label: str, manifest: dict[str, Any]) -> str:
    """A run's legend entry in the comparison figure: its label, controller and ``--set``
    overrides (``no --set`` when none), so that runs made differently cannot be mistaken."""
    from fuzzysmc.numtext import NAN_MARK
    from fuzzysmc.tables import overrides_text

    ov = overrides_text(manifest.get("overrides"))
    return f"{label}: {manifest.get('controller')}, " + ("no --set" if ov == NAN_MARK else ov)


def _compare_title(runs: list[Any]) -> str:
    """The comparison figure's title: the runs' scenarios, the ``--set`` overrides every run has
    and whether the runs differ in others (each run's own are in the legend)."""
    from fuzzysmc.tables import overrides_text

    scenarios = list(dict.fromkeys(str(r.manifest.get("scenario")) for r in runs))
    sets = [
        set((dict(r.manifest.get("overrides") or {})).items())
        if isinstance(r.manifest.get("overrides"), dict)
        else set()
        for r in runs
    ]
    common = set.intersection(*sets) if sets else set()
    title = f"{len(runs)} runs of " + ", ".join(scenarios)
    if common:
        title += f"; every run with --set {overrides_text(dict(common))}"
    if any(s != common for s in sets):
        title += "; other --set overrides in the legend"
    return title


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

            legends = [_legend(lab, r.manifest) for lab, r in zip(labels, runs, strict=True)]
            files = plots.compare_figures(
                list(zip(legends, (r.result for r in runs), strict=True)),
                tmp / "figures",
                title=_compare_title(runs),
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
        raise CommandError(f"--seeds: must be >= 1, got {args.seeds}")
    if args.root_seed < 0:
        raise CommandError(f"--root-seed: must be >= 0, got {args.root_seed}")
    if args.t_final is not None and not (math.isfinite(args.t_final) and args.t_final > 0):
        raise CommandError(f"--t-final: must be a positive number of seconds, got {args.t_final}")
    overrides = options.overrides(args.overrides)
    if args.t_final is not None:  # the study's scenarios share the paper's time grid
        try:
            fuzzysmc.load_scenario(
                "paper_case1_smc", overrides={**overrides, "simulation.t_final": args.t_final}
            )
        except ScenarioError as exc:
            raise CommandError(
                *(f"--t-final {args.t_final:g}: {p}" for p in exc.problems)
            ) from None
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
