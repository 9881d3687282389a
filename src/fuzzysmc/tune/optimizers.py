"""Ask-and-tell wrappers of CMA-ES (``cma``) and NSGA-II (``pymoo``) on the unit cube.

Both are deterministic for a seed: a run is a sequence of generations, each ``ask()`` gives the
unit-cube coordinates of a population and ``tell()`` returns their values, so a history on disk can be
replayed generation by generation (``--resume`` continues exactly). ``cma`` and ``pymoo`` are the
``tune`` extra, imported here only, when an optimiser is made.
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

from fuzzysmc.extras import install_hint

__all__ = ["CMAES", "NSGA2", "Optimizer", "make_optimizer"]


class Optimizer(Protocol):
    """What the engine drives."""

    def ask(self) -> list[list[float]]:
        """The next population (unit-cube coordinates of the free parameters)."""
        ...

    def tell(
        self,
        objectives: Sequence[Sequence[float]],
        violations: Sequence[Sequence[float]],
        penalised: Sequence[float],
    ) -> None:
        """The values of the population last asked for."""
        ...


def _module(name: str) -> Any:
    try:
        return importlib.import_module(name)
    except ImportError as exc:
        raise ModuleNotFoundError(
            f"tuning needs the optional dependency {name!r}: {install_hint('tune')}",
            name=name,
        ) from exc


class CMAES:
    """CMA-ES on ``[0, 1]^dim`` minimising the penalised objective (a 1-D problem gets a phantom
    second coordinate, which ``cma`` needs and the problem ignores).

    ``restarts > 0``: IPOP-CMA-ES (Auger and Hansen, 2005): when a run meets one of its stopping
    criteria (here also a step size below ``1e-4`` of the cube, or a population of equal values)
    it starts again from ``x0`` with twice the population, at most ``restarts`` times; the
    restarts depend on the told values only, so a replay (``--resume``) is exact."""

    def __init__(
        self, x0: Sequence[float], seed: int, popsize: int | None = None, restarts: int = 0
    ) -> None:
        self._cma = _module("cma")
        self.dim = len(x0)
        self._x0 = list(x0) + ([0.5] if self.dim == 1 else [])
        self._seed = int(seed)
        self.restarts_left = int(restarts)
        self.restarts_done = 0
        self._ipop = restarts > 0
        self._new_es(popsize)
        self._asked: list[Any] = []

    def _new_es(self, popsize: int | None) -> None:
        opts: dict[str, Any] = {
            "bounds": [0.0, 1.0],
            "seed": (self._seed + 7919 * self.restarts_done) % (2**31 - 2) + 1,  # 0: random
            "verbose": -9,
            "verb_log": 0,
            "verb_disp": 0,
            "tolx": 1e-9,
            "tolfun": 0.0,
            "tolflatfitness": 10**6,
        }
        if self._ipop:  # stop early enough for a restart to pay off within a budget
            opts.update({"tolx": 1e-4, "tolfun": 1e-9, "tolflatfitness": 3})
        if popsize is not None:
            opts["popsize"] = popsize
        self.es = self._cma.CMAEvolutionStrategy(self._x0, 0.25, opts)

    @property
    def popsize(self) -> int:
        return int(self.es.popsize)

    def ask(self) -> list[list[float]]:
        self._asked = self.es.ask()
        return [[float(v) for v in x[: self.dim]] for x in self._asked]

    def tell(
        self,
        objectives: Sequence[Sequence[float]],
        violations: Sequence[Sequence[float]],
        penalised: Sequence[float],
    ) -> None:
        self.es.tell(self._asked, [float(p) for p in penalised])
        if self.restarts_left > 0 and self.es.stop():
            self.restarts_left -= 1
            self.restarts_done += 1
            self._new_es(2 * self.popsize)


class NSGA2:
    """NSGA-II (pymoo) on ``[0, 1]^dim`` with its constraint-domination on the violations."""

    def __init__(self, dim: int, n_obj: int, n_constr: int, seed: int, popsize: int) -> None:
        _module("pymoo")
        nsga2 = importlib.import_module("pymoo.algorithms.moo.nsga2")
        core = importlib.import_module("pymoo.core.problem")
        self._evaluator = importlib.import_module("pymoo.core.evaluator").Evaluator
        self._static = importlib.import_module("pymoo.problems.static").StaticProblem
        self.problem = core.Problem(n_var=dim, n_obj=n_obj, n_ieq_constr=n_constr, xl=0.0, xu=1.0)
        self.alg = nsga2.NSGA2(pop_size=popsize)
        self.alg.setup(self.problem, termination=("n_gen", 10**9), seed=int(seed), verbose=False)
        self.n_constr = n_constr
        self._pop: Any = None

    def ask(self) -> list[list[float]]:
        self._pop = self.alg.ask()
        return [[float(v) for v in x] for x in self._pop.get("X")]

    def tell(
        self,
        objectives: Sequence[Sequence[float]],
        violations: Sequence[Sequence[float]],
        penalised: Sequence[float],
    ) -> None:
        f = np.array([[min(v, 1e12) if math.isfinite(v) else 1e12 for v in o] for o in objectives])
        kw: dict[str, Any] = {"F": f}
        if self.n_constr:
            kw["G"] = np.array([[min(v, 1e12) for v in g] for g in violations])
        self._evaluator().eval(self._static(self.problem, **kw), self._pop)
        self.alg.tell(infills=self._pop)


def make_optimizer(
    method: str,
    x0: Sequence[float],
    n_obj: int,
    n_constr: int,
    seed: int,
    popsize: int | None,
    restarts: int = 0,
) -> CMAES | NSGA2:
    """The optimiser ``method`` (``"cmaes"`` or ``"nsga2"``) started at ``x0``; ``restarts``:
    IPOP restarts of CMA-ES (NSGA-II has none)."""
    if method == "cmaes":
        return CMAES(x0, seed, popsize, restarts)
    if method == "nsga2":
        return NSGA2(len(x0), n_obj, n_constr, seed, popsize or max(8, 4 * len(x0)))
    raise ValueError(f"unknown method {method!r} (known: cmaes, nsga2)")
