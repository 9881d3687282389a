"""Bridge from scenarios to the compiled C99 runtime (``backend="c"``)."""

from __future__ import annotations

from collections.abc import Sequence

from fuzzysmc.result import Result
from fuzzysmc.scenario import ControllerSpec
from fuzzysmc.simulate import RunSpec, Timing

__all__ = ["CBackendUnavailable", "available", "require", "simulate_runs"]


class CBackendUnavailable(RuntimeError):
    """The compiled runtime is not installed."""


def available() -> bool:
    """True when the compiled runtime can be loaded."""
    return False


def require() -> None:
    """Raise :class:`CBackendUnavailable` with instructions when the runtime is missing."""
    raise CBackendUnavailable(
        "the C backend is not built into this installation; reinstall the package with a C compiler "
        "and CMake available, or use backend='python'"
    )


def simulate_runs(spec: ControllerSpec, runs: Sequence[RunSpec], timing: Timing) -> list[Result]:
    """Run a batch on the C runtime."""
    require()
    raise AssertionError("unreachable")
