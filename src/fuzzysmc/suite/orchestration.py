"""Running the suite: its directory, one Dask cluster for every study, the studies in turn."""

from __future__ import annotations

import importlib
import json
import os
import sys
import time
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any, TextIO

import fuzzysmc
from fuzzysmc.montecarlo import engine
from fuzzysmc.montecarlo.store import StudyDirError, diff_values, write_atomic
from fuzzysmc.montecarlo.summary import write_report
from fuzzysmc.suite.definition import (
    DEFAULT_RUNS,
    DEFAULT_SEED,
    SUITE_FORMAT,
    SUITE_VERSION,
    SuiteError,
    SuiteInterrupted,
    SuiteOutcome,
    make_studies,
    suite_definition,
)
from fuzzysmc.suite.leaderboard import build_leaderboard
from fuzzysmc.suite.outputs import write_outputs

__all__ = [
    "local_cluster",
    "open_suite_dir",
    "run_suite",
]


def open_suite_dir(out: Path, definition: Mapping[str, Any], resume: bool) -> None:
    manifest = out / "suite.json"
    if out.exists() and not out.is_dir():
        raise SuiteError(f"{out}: exists and is not a directory")
    if manifest.is_file():
        try:
            data = json.loads(manifest.read_text("utf-8"))
            old = data["definition"]
            if data.get("format") != SUITE_FORMAT:
                raise ValueError("not a suite manifest")
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise SuiteError(
                f"{manifest}: corrupted suite manifest ({exc}); choose another --out"
            ) from None
        if old != definition:
            diffs = diff_values(old, json.loads(json.dumps(definition)))
            detail = "; ".join(diffs[:6]) + ("; ..." if len(diffs) > 6 else "")
            raise SuiteError(
                f"{out}: holds a different suite: {detail or 'definitions differ'}",
                "choose another --out, or rerun with the directory's exact settings and --resume",
            )
        if not resume:
            raise SuiteError(
                f"{out}: already holds this suite; pass --resume to complete it (finished chunks "
                "are kept), or choose another --out"
            )
        return
    if out.exists() and any(out.iterdir()):
        raise SuiteError(
            f"{out}: not empty and not a fuzzysmc suite directory (no suite.json); refusing to "
            "write there: choose a new or empty --out"
        )
    if resume:
        raise SuiteError(f"{out}: nothing to resume (no suite.json); run without --resume")
    (out / "studies").mkdir(parents=True, exist_ok=True)
    text = json.dumps(
        {
            "format": SUITE_FORMAT,
            "version": SUITE_VERSION,
            "fuzzysmc_version": fuzzysmc.__version__,
            "definition": definition,
        },
        indent=2,
    )
    write_atomic(manifest, lambda tmp: Path(tmp).write_text(text + "\n", "utf-8"))


@contextmanager
def local_cluster(
    workers: int | None, scheduler: str | None
) -> Iterator[tuple[int | None, str | None]]:
    """One local Dask cluster for every study of the suite (its start-up is paid once)."""
    if scheduler is not None or workers == 0:
        yield workers, scheduler
        return
    try:
        distributed: Any = importlib.import_module("distributed")
    except ImportError:  # pragma: no cover - depends on the installation
        yield workers, None  # run_study explains what to install
        return
    cluster = distributed.LocalCluster(
        n_workers=workers or engine.default_workers(),
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=":0",
    )
    try:
        yield None, str(cluster.scheduler_address)
    finally:
        cluster.close()


def run_suite(
    out_dir: str | os.PathLike[str],
    *,
    runs: int = DEFAULT_RUNS,
    scenarios: Sequence[str] | None = None,
    controllers: Sequence[str] | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    seed: int = DEFAULT_SEED,
    progress: bool = True,
    resume: bool = False,
    t_final: float | None = None,
    overrides: Sequence[str] = (),
    backend: str = "auto",
    chunk_size: int | None = None,
    plots: bool = True,
    progress_stream: TextIO | None = None,
    vehicles: Sequence[str] | None = None,
) -> SuiteOutcome:
    """Run the scenario suite into ``out_dir`` and write the leaderboard.

    Parameters
    ----------
    out_dir
        The suite directory (created; see the module docstring).
    runs
        Sampled runs per scenario; every controller sees the same runs.
    scenarios, controllers
        Subsets, by short key (``paper_case1``, ..., or the scenario name ``suite_waves``) and
        controller name (:data:`SUITE_CONTROLLERS`), in this order; default: all.
    vehicles
        Only the scenarios of these vehicles (:data:`SUITE_VEHICLES`); default: every vehicle.
    workers, scheduler
        As :func:`fuzzysmc.montecarlo.run_study`: local Dask workers (default one per CPU; ``0`` =
        in this process) or an existing cluster's address. A local cluster is started once.
    seed
        Root seed of every study.
    resume
        Complete a suite ``out_dir`` already holds (same settings), keeping its finished chunks.
    t_final, overrides
        Shorten every run (``simulation.t_final``) and ``--set``-style overrides for every scenario.
    backend
        ``"auto"`` (C when it runs every controller of a scenario), ``"python"`` or ``"c"``.
    chunk_size
        Runs per chunk (default: two chunks per study).
    plots
        Draw the suite's and the studies' figures.

    Raises
    ------
    SuiteError
        Bad input or an unusable ``out_dir`` (``lines`` say why).
    SuiteInterrupted
        On Ctrl-C; every finished chunk is kept.
    """
    t0 = time.perf_counter()
    if workers is not None and scheduler is not None:
        raise SuiteError("give --workers or --scheduler, not both")
    if workers is not None and workers < 0:
        raise SuiteError(f"--workers: must be >= 0, got {workers}")
    out = Path(out_dir)
    studies = make_studies(
        runs, seed, scenarios, controllers, t_final, overrides, backend, chunk_size, vehicles
    )
    definition = suite_definition(studies, t_final, overrides)
    open_suite_dir(out, definition, resume)
    stream = progress_stream if progress_stream is not None else sys.stderr
    study_seconds: dict[str, float] = {}
    computed = reused = 0
    current = studies[0][0]
    try:
        with local_cluster(workers, scheduler) as (w, sched):
            for i, (key, study) in enumerate(studies):
                current = key
                if progress:
                    stream.write(
                        f"suite [{i + 1}/{len(studies)}] {key}: {study.runs} runs x "
                        f"{len(study.controllers)} controllers, {study.n_chunks} chunks, "
                        f"backend {study.backend}\n"
                    )
                    stream.flush()
                target = out / "studies" / key
                try:
                    outcome = engine.run_study(
                        study,
                        target,
                        workers=w,
                        scheduler=sched,
                        resume=resume or target.exists(),
                        progress=progress,
                        progress_stream=stream,
                    )
                except StudyDirError as exc:
                    raise SuiteError(str(exc)) from None
                except engine.StudyInterrupted as exc:
                    raise SuiteInterrupted(
                        out, key, f"{exc.done} of {exc.total} chunks of this scenario saved"
                    ) from None
                study_seconds[key] = outcome.seconds
                computed += outcome.computed
                reused += outcome.reused
                write_report(target, plots=plots)
        board = build_leaderboard(out, [k for k, _ in studies])
        files = write_outputs(out, board, plots=plots)
    except SuiteInterrupted:
        raise
    except KeyboardInterrupt:
        raise SuiteInterrupted(out, current, "finished chunks are saved") from None
    return SuiteOutcome(
        out_dir=out,
        leaderboard=board,
        files=tuple(files),
        seconds=time.perf_counter() - t0,
        study_seconds=study_seconds,
        computed_chunks=computed,
        reused_chunks=reused,
        backends={k: st.backend for k, st in studies},
    )
