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

from fuzzysmc.montecarlo.engine import default_workers
from fuzzysmc.outlock import output_lock
from fuzzysmc.tune.definition import make_problem, start_controller
from fuzzysmc.tune.engine import TuneDirError, TuneHistory, run_tune
from fuzzysmc.tune.problem import TuneProblem, evaluate_candidates, score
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
) -> tuple[TuneHistory, dict[str, Any]]:
    """Tune, validate and write every output into ``out_dir``; returns the history and summary.

    The lock of ``out_dir`` (:func:`fuzzysmc.outlock.output_lock`) is held throughout."""
    with output_lock(out_dir):
        return _tune(
            problem, out_dir, budget=budget, method=method, seed=seed, workers=workers,
            scheduler=scheduler, resume=resume, popsize=popsize, progress=progress,
            progress_stream=progress_stream, figures=figures, client=client,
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
