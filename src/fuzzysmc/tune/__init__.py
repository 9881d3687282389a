"""Fair tuning: a controller kind's parameters optimised over Monte Carlo-sampled runs.

:func:`tune` runs CMA-ES (one objective) or NSGA-II (several) over the kind's declared space
(:mod:`fuzzysmc.scenario.tunespace`), with the scenario's ``[tune]`` choices, on common random
numbers; stores every evaluation; re-evaluates the tuned and the hand-picked controllers on held-out
runs; and writes the outputs (:mod:`fuzzysmc.tune.report`). ``fuzzysmc tune`` and ``tune-suite``
(:mod:`fuzzysmc.cli.tune`) are its command line. See ``docs/tuning.md``.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, TextIO

from fuzzysmc.jsonio import json_text
from fuzzysmc.montecarlo.engine import default_workers
from fuzzysmc.montecarlo.store import write_atomic
from fuzzysmc.outlock import output_lock
from fuzzysmc.tune.definition import make_problem, start_controller
from fuzzysmc.tune.engine import TuneDirError, TuneHistory, run_tune
from fuzzysmc.tune.problem import TuneProblem, evaluate_candidates, score
from fuzzysmc.tune.replicates import (
    anytime,
    plot_anytime,
    replicate_dir,
    replicate_row,
    replicate_table,
    replicates_markdown,
)
from fuzzysmc.tune.report import write_outputs
from fuzzysmc.tune.selection import choose, validate

__all__ = [
    "TuneDirError",
    "TuneHistory",
    "TuneProblem",
    "evaluate_candidates",
    "make_problem",
    "run_tune",
    "score",
    "start_controller",
    "tune",
    "tune_replicated",
]


def tune(
    problem: TuneProblem,
    out_dir: str | os.PathLike[str],
    *,
    budget: int,
    method: str = "cmaes",
    seed: int = 0,
    workers: int | None = 0,
    scheduler: str | None = None,
    resume: bool = False,
    popsize: int | None = None,
    progress: bool = False,
    progress_stream: TextIO | None = None,
    figures: bool = True,
    client: Any = None,
    restarts: int = 0,
) -> tuple[TuneHistory, dict[str, Any]]:
    """Tune, validate and write every output into ``out_dir``; returns the history and summary.

    ``restarts``: IPOP restarts of CMA-ES (0: none). The lock of ``out_dir``
    (:func:`fuzzysmc.outlock.output_lock`) is held throughout."""
    with output_lock(out_dir):
        return _tune(
            problem, out_dir, budget=budget, method=method, seed=seed, workers=workers,
            scheduler=scheduler, resume=resume, popsize=popsize, progress=progress,
            progress_stream=progress_stream, figures=figures, client=client, restarts=restarts,
        )  # fmt: skip


def _tune(
    problem: TuneProblem,
    out_dir: str | os.PathLike[str],
    *,
    budget: int,
    method: str,
    seed: int,
    workers: int | None,
    scheduler: str | None,
    resume: bool,
    popsize: int | None,
    progress: bool,
    progress_stream: TextIO | None,
    figures: bool,
    client: Any,
    restarts: int,
) -> tuple[TuneHistory, dict[str, Any]]:
    h = run_tune(
        problem,
        out_dir,
        budget=budget,
        method=method,
        seed=seed,
        workers=workers,
        scheduler=scheduler,
        resume=resume,
        popsize=popsize,
        progress=progress,
        progress_stream=progress_stream,
        client=client,
        restarts=restarts,
    )
    chosen = choose(h)
    units = [list(h.units[chosen]), list(h.units[0])]
    vals = validate(problem, units, threads=default_workers())
    engine = "serial" if workers == 0 and scheduler is None else (scheduler or f"local:{workers}")
    engine = "shared Dask client" if client is not None else engine
    summary = write_outputs(
        Path(out_dir),
        problem,
        h,
        chosen,
        vals,
        method=method,
        seed=seed,
        budget=budget,
        engine=engine,
        figures=figures,
    )
    return h, summary


def tune_replicated(
    problem: TuneProblem,
    out_dir: str | os.PathLike[str],
    *,
    replicates: int,
    seed: int = 0,
    figures: bool = True,
    **kw: Any,
) -> dict[str, Any]:
    """:func:`tune` ``replicates`` times into ``out_dir/rep-NN`` (optimiser seed ``seed + r``,
    the same runs), then ``replicates.json``, ``replicates.md`` and ``plots/anytime.png`` in
    ``out_dir``: the median and IQR over replicates (:mod:`fuzzysmc.tune.replicates`). Returns
    the data of ``replicates.json``."""
    root = Path(out_dir)
    metric = problem.objectives[0].terms[0][1]
    rows, curves = [], []
    with output_lock(root):
        for r in range(replicates):
            h, s = tune(problem, replicate_dir(root, r), seed=seed + r, figures=figures, **kw)
            rows.append({"replicate": r, **replicate_row(s, metric)})
            curves.append(anytime(h))
        key = problem.study.base.name
        data: dict[str, Any] = {
            "format": "fuzzysmc-tune-replicates",
            "seed": seed,
            "kind": problem.kind,
            "objective": problem.objectives[0].text,
            "settings": {
                "replicates": replicates,
                "mismatch": None
                if problem.study.vary.mismatch is None
                else problem.study.vary.mismatch.to_toml(),
                "warm_start": False,
                "restarts": kw.get("restarts", 0),
            },
            "replicates": replicate_table({key: {problem.kind: rows}}, replicates),
        }
        text = json_text(data)
        write_atomic(root / "replicates.json", lambda tmp: Path(tmp).write_text(text, "utf-8"))
        md = f"# {problem.kind} on {key}, {replicates} replicates\n" + replicates_markdown(data)
        write_atomic(root / "replicates.md", lambda tmp: Path(tmp).write_text(md, "utf-8"))
        if figures:
            plot_anytime(
                root / "plots" / "anytime.png",
                {problem.kind: curves},
                f"{problem.kind} on {key}: best feasible objective, median and IQR",
                problem.objectives[0].text,
            )
    return data
