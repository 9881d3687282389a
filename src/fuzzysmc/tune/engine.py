"""The tuning loop: generations of candidates evaluated in batches, stored as they finish.

Evaluation 0 is the hand-picked controller; then the optimiser's generations follow until the
budget is spent (the last generation may be cut short). Each generation's per-run metrics are
written atomically to ``history/gen-NNNNN.parquet`` before the optimiser is told them, so an
interrupted run loses at most the generation in flight; ``resume`` replays the optimiser from its
seed and reads the stored generations instead of evaluating them (it checks that the candidates are
bit-identical), which continues exactly where the run stopped. Candidates are chunked on a Dask
cluster (or evaluated in this process, ``workers = 0``); a chunk is a pure function of the problem
and its candidates, so the history never depends on the worker count.
"""

from __future__ import annotations

import contextlib
import importlib
import json
import math
import os
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.extras import install_hint
from fuzzysmc.limits import BUDGET_MAX
from fuzzysmc.montecarlo.engine import default_workers
from fuzzysmc.montecarlo.store import write_atomic
from fuzzysmc.outlock import output_lock
from fuzzysmc.progress import Progress
from fuzzysmc.tune.optimizers import make_optimizer
from fuzzysmc.tune.problem import COLUMNS, TuneProblem, evaluate_candidates, score

__all__ = [
    "TuneDirError",
    "TuneHistory",
    "TuneInputError",
    "check_budget",
    "open_cluster",
    "read_generation",
    "run_tune",
]


class TuneDirError(ValueError):
    """The output directory cannot be used (foreign, or another tuning without ``resume``)."""


class TuneInputError(ValueError):
    """A choice that cannot be tuned (a budget below 2, a space with every parameter fixed)."""


@dataclass(frozen=True, slots=True)
class TuneHistory:
    """Every evaluation of a tuning run, in order."""

    units: NDArray[np.float64]  # (n, dim) unit-cube coordinates of the free parameters
    generation: NDArray[np.int64]  # (n,)
    metrics: NDArray[np.float64]  # (n, samples, len(COLUMNS))
    objectives: NDArray[np.float64]  # (n, n_obj)
    violations: NDArray[np.float64]  # (n, n_constr)
    penalised: NDArray[np.float64]  # (n,)
    seconds: float  # evaluation wall time of this call
    computed: int  # evaluations computed by this call (the others were on disk)

    @property
    def feasible(self) -> NDArray[np.bool_]:
        """Candidates meeting every constraint with a finite objective."""
        fin: NDArray[np.bool_] = np.asarray(np.isfinite(self.objectives).all(axis=1))
        if self.violations.size == 0:
            return fin
        met: NDArray[np.bool_] = np.all(self.violations <= 0.0, axis=1)
        return met & fin


def open_cluster(workers: int | None, scheduler: str | None) -> tuple[Any, Any, str]:
    """``(client, cluster or None, engine label)``: a local Dask cluster of ``workers``
    single-threaded processes (default: one per CPU), or a client of ``scheduler``."""
    try:
        distributed: Any = importlib.import_module("distributed")
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise ModuleNotFoundError(
            f"tuning on Dask needs 'distributed': {install_hint('mc')}, or --workers 0",
            name="distributed",
        ) from exc
    if scheduler is not None:
        return distributed.Client(scheduler, timeout="30s"), None, scheduler
    n = workers or default_workers()
    cluster = distributed.LocalCluster(
        n_workers=n,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=":0",
    )
    return distributed.Client(cluster), cluster, f"local:{n} workers"


class _Evaluator:
    """Candidates → per-run metrics, in this process or chunked on Dask (a given ``client`` is
    used and left open; otherwise a cluster is started and closed by :meth:`close`)."""

    def __init__(
        self,
        problem: TuneProblem,
        workers: int | None,
        scheduler: str | None,
        client: Any = None,
    ) -> None:
        self.problem = problem
        self.client: Any = client
        self.cluster: Any = None
        self.own = False
        self.engine = "serial" if client is None else "shared client"
        if client is None and not (workers == 0 and scheduler is None):
            self.client, self.cluster, self.engine = open_cluster(workers, scheduler)
            self.own = True
        self.n_workers = 0
        self.shared: Any = None  # the problem, sent once to every worker
        if self.client is not None:
            self.n_workers = max(1, len(self.client.scheduler_info().get("workers", {})))
            self.shared = self.client.scatter(problem, broadcast=True, hash=False)

    def __call__(self, units: Sequence[Sequence[float]]) -> NDArray[np.float64]:
        runs = list(self.problem.train_runs())
        if self.client is None:
            return evaluate_candidates(self.problem, units, runs, threads=default_workers())
        size = max(1, math.ceil(len(units) / (2 * self.n_workers)))
        futs = [
            self.client.submit(
                evaluate_candidates, self.shared, list(units[i : i + size]), runs, 1, pure=False
            )
            for i in range(0, len(units), size)
        ]
        parts = self.client.gather(futs)
        return np.concatenate(parts, axis=0)

    def close(self) -> None:
        self.shared = None
        if not self.own:
            return
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def _gen_path(root: Path, gen: int) -> Path:
    return root / "history" / f"gen-{gen:05d}.parquet"


def _write_generation(root: Path, gen: int, units: Sequence[Sequence[float]], m: Any) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq

    n, runs, _ = m.shape
    dim = len(units[0]) if units else 0
    cols: dict[str, Any] = {
        "cand": np.repeat(np.arange(n), runs),
        "run": np.tile(np.arange(runs), n),
    }
    for d in range(dim):
        cols[f"u{d}"] = np.repeat([u[d] for u in units], runs)
    for k, name in enumerate(COLUMNS):
        cols[name] = m[:, :, k].reshape(-1)
    table = pa.table(cols)
    write_atomic(_gen_path(root, gen), lambda tmp: pq.write_table(table, tmp))


def read_generation(root: Path, gen: int, dim: int, runs: int) -> tuple[Any, Any] | None:
    """The stored ``(units, metrics)`` of generation ``gen``, or ``None``."""
    path = _gen_path(root, gen)
    if not path.exists():
        return None
    import pyarrow.parquet as pq

    t = pq.read_table(path).to_pydict()
    n = len(t["cand"]) // runs
    units = np.array([t[f"u{d}"][::runs] for d in range(dim)]).T.reshape(n, dim)
    m = np.stack([np.asarray(t[c], dtype=np.float64) for c in COLUMNS], axis=-1)
    return units, m.reshape(n, runs, len(COLUMNS))


def _open_dir(
    root: Path, problem: TuneProblem, method: str, seed: int, resume: bool, restarts: int = 0
) -> bool:
    """Check or start the tuning directory; ``True`` when this call started it (fresh)."""
    meta: dict[str, Any] = {
        "format": "fuzzysmc-tune",
        "fingerprint": problem.fingerprint(),
        "method": method,
        "seed": seed,
    }
    if restarts:  # absent when 0: the directories of earlier versions still resume
        meta["restarts"] = restarts
    path = root / "tune.json"
    if path.exists():
        old = json.loads(path.read_text())
        if not resume:
            raise TuneDirError(
                f"{root}: already holds a tuning run; add --resume to continue it, or remove "
                "the directory (or choose another --out) to start over"
            )
        keys = dict.fromkeys([*meta, "restarts"])
        diff = [k for k in keys if k != "budget" and old.get(k) != meta.get(k)]
        if diff:
            raise TuneDirError(
                f"{root}: holds a different tuning run (differs in {', '.join(diff)}); remove "
                "the directory or choose another --out"
            )
        return False
    if root.exists() and any(root.iterdir()):
        raise TuneDirError(f"{root}: exists and is not a tuning directory")
    (root / "history").mkdir(parents=True, exist_ok=True)
    text = json.dumps(meta, indent=2, sort_keys=True) + "\n"
    write_atomic(path, lambda tmp: Path(tmp).write_text(text))
    return True


def _undo_open(root: Path, existed: bool) -> None:
    """Remove what :func:`_open_dir` started when no generation was stored: a run that failed
    before its first result (a missing dependency) leaves nothing that refuses the next one."""
    with contextlib.suppress(OSError):
        (root / "tune.json").unlink()
        (root / "history").rmdir()  # only when empty
        if not existed:
            root.rmdir()  # only when empty


def run_tune(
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
    client: Any = None,
    restarts: int = 0,
) -> TuneHistory:
    """Tune ``problem`` with ``budget`` candidate evaluations (the hand-picked one included).

    ``restarts``: at most that many IPOP restarts of CMA-ES
    (:class:`~fuzzysmc.tune.optimizers.CMAES`).

    ``workers = 0`` evaluates in this process (the C runtime's threads), ``workers = W`` on a local
    Dask cluster of W processes, ``scheduler`` on a running one, ``client`` on an open Dask client
    (left open). The history is the same in every case.

    Raises
    ------
    TuneDirError
        ``out_dir`` holds something else, or this run without ``resume``.
    TuneInputError
        A budget below 2 or above :data:`fuzzysmc.limits.BUDGET_MAX`, or nothing to tune.
    fuzzysmc.outlock.OutputLocked
        Another command writes ``out_dir`` (the lock of ``docs/cli.md``, "Output rules").
    """
    check_budget(budget)
    if problem.dim == 0:
        raise TuneInputError("--controller: every parameter of the space is fixed; nothing to tune")
    root = Path(out_dir)
    with output_lock(root):  # one writer: a fresh run and a --resume never both run
        existed = root.exists()
        fresh = _open_dir(root, problem, method, seed, resume, restarts)
        try:
            return _run(
                problem, root, budget, method, seed, workers, scheduler, resume, popsize,
                progress, progress_stream, client, restarts,
            )  # fmt: skip
        except BaseException:
            if fresh and not any((root / "history").glob("gen-*.parquet")):
                _undo_open(root, existed)
            raise


def check_budget(budget: int) -> None:
    """Refuse (``TuneInputError`` naming ``--budget``) a budget below 2 or above the limit."""
    if budget < 2:
        raise TuneInputError(f"--budget: must be >= 2 (the start and one candidate), got {budget}")
    if budget > BUDGET_MAX:
        raise TuneInputError(
            f"--budget: {budget} evaluations, more than the {BUDGET_MAX} a tuning run may have"
        )


def _run(
    problem: TuneProblem,
    root: Path,
    budget: int,
    method: str,
    seed: int,
    workers: int | None,
    scheduler: str | None,
    resume: bool,
    popsize: int | None,
    progress: bool,
    progress_stream: TextIO | None,
    client: Any,
    restarts: int,
) -> TuneHistory:
    runs = problem.samples
    opt = make_optimizer(
        method,
        problem.start_unit(),
        len(problem.objectives),
        len(problem.constraints),
        seed,
        popsize,
        restarts,
    )
    evaluator: _Evaluator | None = None
    units: list[list[float]] = []
    gens: list[int] = []
    metrics: list[Any] = []
    scores: list[tuple[list[float], list[float], float]] = []
    computed = 0
    bar = Progress(
        budget,
        f"tune {problem.kind}",
        stream=progress_stream,
        enabled=progress,
        unit="cand",
        log_interval=5.0,
    )
    t0 = time.perf_counter()
    gen = 0
    try:
        while len(units) < budget:
            asked = [problem.start_unit()] if gen == 0 else opt.ask()
            asked = asked[: budget - len(units)]
            stored = read_generation(root, gen, problem.dim, runs) if resume else None
            n_old = 0 if stored is None else len(stored[0])
            if stored is not None and (
                n_old > len(asked) or not np.array_equal(stored[0], np.asarray(asked[:n_old]))
            ):
                raise TuneDirError(f"{root}: stored generation {gen} does not match the replay")
            if stored is not None and n_old == len(asked):
                m = stored[1]
            else:  # a new generation, or one cut short by a smaller budget: evaluate the rest
                if evaluator is None:
                    evaluator = _Evaluator(problem, workers, scheduler, client)
                fresh = evaluator(asked[n_old:])
                m = fresh if stored is None else np.concatenate([stored[1], fresh], axis=0)
                _write_generation(root, gen, asked, m)
                computed += len(asked) - n_old
            gscores = [score(problem, m[i]) for i in range(len(asked))]
            units += asked
            gens += [gen] * len(asked)
            metrics.append(m)
            scores += gscores
            best = min(s[2] for s in scores)
            bar.label = f"tune {problem.kind} (best {best:.6g})"
            bar.advance(len(asked))
            if gen > 0 and len(asked) == opt_popsize(opt, len(asked)):
                opt.tell([s[0] for s in gscores], [s[1] for s in gscores], [s[2] for s in gscores])
            gen += 1
    except KeyboardInterrupt:
        bar.close(ok=False)
        raise
    finally:
        if evaluator is not None:
            evaluator.close()
    bar.close()
    return TuneHistory(
        units=np.asarray(units, dtype=np.float64).reshape(len(units), problem.dim),
        generation=np.asarray(gens, dtype=np.int64),
        metrics=np.concatenate(metrics, axis=0),
        objectives=np.asarray([s[0] for s in scores], dtype=np.float64),
        violations=np.asarray([s[1] for s in scores], dtype=np.float64).reshape(
            len(scores), len(problem.constraints)
        ),
        penalised=np.asarray([s[2] for s in scores], dtype=np.float64),
        seconds=time.perf_counter() - t0,
        computed=computed,
    )


def opt_popsize(opt: Any, asked: int) -> int:
    """The optimiser's population size (a cut-short last generation is not told)."""
    size = getattr(opt, "popsize", None)
    if size is None:
        size = int(opt.alg.pop_size)
    return int(size)
