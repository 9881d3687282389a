"""Run a study's chunks on Dask distributed (a local cluster or an existing one), or in-process.

The client process owns the study directory: workers only evaluate chunks
(:func:`~fuzzysmc.montecarlo.evaluate.evaluate_chunk`) and send their rows back, so a cluster needs no
shared filesystem. Each finished chunk is written atomically as it arrives. A worker that dies
mid-chunk is replaced by its nanny and its chunk is recomputed by the scheduler
(``distributed.scheduler.allowed-failures``); since a chunk is a pure function of the study, the
table does not depend on which worker ran what, in which order, or how often.
"""

from __future__ import annotations

import contextlib
import importlib
import logging
import os
import signal
import threading
import time
import uuid
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from fuzzysmc.extras import install_hint
from fuzzysmc.montecarlo.evaluate import evaluate_chunk
from fuzzysmc.montecarlo.sampling import Study
from fuzzysmc.montecarlo.store import StudyStore
from fuzzysmc.progress import Progress
from fuzzysmc.rundir import output_lock

__all__ = ["StudyInterrupted", "StudyOutcome", "default_workers", "run_study"]

ChunkCallback = Callable[[int, int, int], None]  # (chunk, chunks done, chunks total)


class StudyInterrupted(KeyboardInterrupt):
    """Ctrl-C during a study: the finished chunks are on disk; resume to complete it."""

    def __init__(self, out_dir: Path, done: int, total: int) -> None:
        super().__init__(f"interrupted with {done} of {total} chunks saved in {out_dir}")
        self.out_dir = out_dir
        self.done = done
        self.total = total


@dataclass(frozen=True, slots=True)
class StudyOutcome:
    """What :func:`run_study` did."""

    out_dir: Path
    table: Path
    n_chunks: int
    computed: int  # chunks evaluated by this call
    reused: int  # chunks found on disk (``resume``)
    runs_computed: int
    seconds: float  # wall time of the evaluation (excludes cluster start-up)
    startup_seconds: float
    engine: str  # "serial", "local:<n> workers" or the scheduler address


def default_workers() -> int:
    """One single-threaded worker process per CPU this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def run_study(
    study: Study,
    out_dir: str | os.PathLike[str],
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    progress: bool = False,
    progress_stream: TextIO | None = None,
    on_chunk: ChunkCallback | None = None,
    force: bool = False,
) -> StudyOutcome:
    """Run (or complete) a study and write ``DIR/results.parquet``.

    Parameters
    ----------
    study
        From :func:`~fuzzysmc.montecarlo.sampling.make_study`.
    out_dir
        The study directory (created; see :mod:`fuzzysmc.montecarlo.store`).
    workers
        Worker processes of a local Dask cluster (default: one per CPU); ``0`` evaluates the chunks
        in this process, without Dask.
    scheduler
        Address of a running Dask scheduler (``tcp://host:8786``); its workers run the chunks.
    resume
        Complete a study that ``out_dir`` already holds, keeping its finished chunks.
    progress, progress_stream
        Draw a progress bar (runs, runs/s, ETA) on ``progress_stream`` (default: stderr).
    on_chunk
        Called in this process after each chunk is written, with (chunk, done, total).
    force
        Replace the study ``out_dir`` holds (see :meth:`StudyStore.open`).

    Raises
    ------
    StudyDirError
        ``out_dir`` cannot be used (foreign, corrupted, or already holds the study without resume).
    fuzzysmc.rundir.OutputLocked
        Another process is writing ``out_dir`` (its lock is held for the whole call).
    StudyInterrupted
        On Ctrl-C; every chunk finished so far is saved.
    """
    if workers is not None and scheduler is not None:
        raise ValueError("give workers or scheduler, not both")
    if workers is not None and workers < 0:
        raise ValueError(f"workers must be >= 0, got {workers}")
    with output_lock(out_dir):
        return _run_locked(
            study, out_dir, workers, scheduler, resume, force, progress, progress_stream, on_chunk
        )


def _run_locked(
    study: Study,
    out_dir: str | os.PathLike[str],
    workers: int | None,
    scheduler: str | None,
    resume: bool,
    force: bool,
    progress: bool,
    progress_stream: TextIO | None,
    on_chunk: ChunkCallback | None,
) -> StudyOutcome:
    store = StudyStore.open(out_dir, study, resume=resume, force=force)
    total = study.n_chunks
    todo = [c for c in range(total) if c not in store.done]
    reused = total - len(todo)
    runs_todo = sum(len(study.chunk_runs(c)) for c in todo)
    label = "montecarlo" + (f" ({study.runs - runs_todo} runs on disk)" if reused else "")
    bar = (
        Progress(runs_todo, label, stream=progress_stream, unit="run", log_interval=5.0)
        if progress and todo
        else None
    )

    def finished(chunk: int, table: Any) -> None:
        store.write_chunk(chunk, table)
        if bar is not None:
            bar.advance(len(study.chunk_runs(chunk)))
        if on_chunk is not None:
            on_chunk(chunk, len(store.done), total)

    t_start = time.perf_counter()
    startup = 0.0
    engine = "serial"
    try:
        if todo and (workers == 0):
            t_start = time.perf_counter()
            threads = default_workers()  # the C runtime's threads, in this process
            for c in todo:
                finished(c, evaluate_chunk(study, c, threads=threads))
        elif todo:
            engine, startup, t_start = _run_dask(study, todo, workers, scheduler, finished)
    except KeyboardInterrupt:
        if bar is not None:
            bar.close(ok=False)
        raise StudyInterrupted(store.root, len(store.done), total) from None
    seconds = time.perf_counter() - t_start
    if bar is not None:
        bar.close()
    table = store.finalize()
    return StudyOutcome(
        out_dir=store.root,
        table=table,
        n_chunks=total,
        computed=len(todo),
        reused=reused,
        runs_computed=runs_todo,
        seconds=seconds,
        startup_seconds=startup,
        engine=engine,
    )


def _run_dask(
    study: Study,
    todo: list[int],
    workers: int | None,
    scheduler: str | None,
    finished: Callable[[int, Any], None],
) -> tuple[str, float, float]:
    try:
        distributed: Any = importlib.import_module("distributed")
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise RuntimeError(
            "Monte Carlo studies on Dask need the 'distributed' package: "
            f"{install_hint('mc')}, or --workers 0 to run in this process"
        ) from exc
    t0 = time.perf_counter()
    cluster: Any = None
    if scheduler is not None:
        client = distributed.Client(scheduler, timeout="30s")
        engine = scheduler
    else:
        n = workers or default_workers()
        with _quiet_workers():
            cluster = distributed.LocalCluster(
                n_workers=n,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=":0",
                preload=["fuzzysmc.montecarlo._worker_setup"],  # also in respawned workers
            )
        client = distributed.Client(cluster)
        engine = f"local:{n} workers"
    futures: list[Any] = []
    interrupted = False
    quiet = _QuietLogs()
    # The I/O loop's callback errors (a connection closing while Ctrl-C reaches the process
    # group) can be logged from its thread before this thread's SIGINT handler runs: silenced for
    # the whole run. Task errors reach this process through the futures, not through this logger.
    loop_errors = _QuietLogs(("tornado.application",))
    loop_errors.on()
    main = threading.current_thread() is threading.main_thread()

    def on_sigint(signum: int, frame: Any) -> None:
        quiet.on()  # from the moment of Ctrl-C: the cluster's lost-connection lines are noise
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, on_sigint) if main else None
    try:
        startup = time.perf_counter() - t0
        t_start = time.perf_counter()
        token = uuid.uuid4().hex[:8]
        index: dict[str, int] = {}
        for c in todo:
            # The study (a few kB) travels inside each task, not scattered: a scattered value would
            # be lost with the workers holding it, while a task can always be recomputed.
            fut = client.submit(
                evaluate_chunk,
                study,
                c,
                key=f"fuzzysmc-chunk-{c:06d}-{token}",
                retries=2,
                pure=False,
                priority=-c,
            )
            index[fut.key] = c
            futures.append(fut)
        for fut, table in distributed.as_completed(futures, with_results=True):
            finished(index[fut.key], table)
            fut.release()
        return engine, startup, t_start
    except KeyboardInterrupt:
        interrupted = True
        raise
    finally:
        with _quiet_shutdown(interrupted, quiet):
            if futures:
                client.cancel(futures, force=True)
            client.close()
            if cluster is not None:
                cluster.close()
        if not interrupted:  # after Ctrl-C it stays silent, as the others (_quiet_shutdown)
            loop_errors.off()
        if main:
            signal.signal(signal.SIGINT, previous)


_WORKER_ENV = {"DASK_LOGGING__DISTRIBUTED": "critical"}


@contextlib.contextmanager
def _quiet_workers() -> Iterator[None]:
    """Start the worker processes with SIGINT ignored and their log lines silenced.

    Ctrl-C in a terminal reaches the whole process group; only this process should handle it (it
    saves the finished chunks and closes the workers), not every worker with its own traceback. An
    ignored SIGINT survives ``exec`` (Python keeps an inherited ``SIG_IGN``), so this process ignores
    it while the cluster starts (a Ctrl-C in those seconds is lost: press it again) and every later
    worker ignores it through the ``_worker_setup`` preload. The workers' log lines after Ctrl-C
    only say that this process closed them; their task errors still reach this process.
    """
    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
    saved = {k: os.environ.get(k) for k in _WORKER_ENV}
    os.environ.update({k: v for k, v in _WORKER_ENV.items() if saved[k] is None})
    try:
        yield
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)


class _QuietLogs:
    """The cluster's loggers (``distributed``, ``tornado``, ``asyncio``) silenced and restored."""

    names: tuple[str, ...] = ("distributed", "tornado", "asyncio")

    def __init__(self, names: tuple[str, ...] | None = None) -> None:
        if names is not None:
            self.names = names
        self.saved: list[tuple[logging.Logger, int]] | None = None

    def on(self) -> None:
        if self.saved is None:
            self.saved = [(lg, lg.level) for lg in map(logging.getLogger, self.names)]
            for lg, _ in self.saved:
                lg.setLevel(logging.CRITICAL + 1)

    def off(self) -> None:
        if self.saved is not None:
            for lg, level in self.saved:
                lg.setLevel(level)
            self.saved = None


@contextlib.contextmanager
def _quiet_shutdown(interrupted: bool, quiet: _QuietLogs) -> Iterator[None]:
    """After Ctrl-C, close the cluster without its log lines (workers being killed, lost
    connections) and without a second interrupt breaking the shutdown half-way.

    The loggers stay silenced after an interrupt: the client's background I/O loop can still
    report a connection it lost (``tornado.application ... Stream is closed``) after ``close()``
    returns, on a loaded machine seconds later, in the middle of the resume hint. An interrupted
    process is about to exit; a caller that goes on after :class:`StudyInterrupted` finds these
    three loggers at a level above CRITICAL (set them back to see their lines again)."""
    if not interrupted:
        quiet.off()
        yield
        return
    quiet.on()
    with contextlib.suppress(KeyboardInterrupt):  # a second Ctrl-C while closing: no matter
        yield
