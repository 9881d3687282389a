"""The controller protocol shared by every controller of the package (and by user code).

Controllers are vectorised over runs: ``step`` takes arrays of shape ``(n_runs,)`` and returns the thrust
command (N) and a mapping of named internal signals of the same shape, which the simulator logs.
"""

from __future__ import annotations

from typing import Literal, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.reference import RefSample

FloatArray = NDArray[np.float64]

__all__ = ["SIGNAL_NAMES", "Controller", "ErrorConvention", "error_sign"]

ErrorConvention = Literal["z_minus_zd", "zd_minus_z"]

#: Signals every built-in controller logs: ``s`` on its own surface and ``s_nom`` on the fixed nominal
#: surface (m/s), ``lam`` (1/s), ``gamma`` (m/s), ``k`` (N), ``u_eq`` and ``u_sw`` (N), and ``nonfinite``
#: (1 where the measurement was not finite and the command was forced to 0).
SIGNAL_NAMES: tuple[str, ...] = ("s", "s_nom", "lam", "gamma", "k", "u_eq", "u_sw", "nonfinite")


def error_sign(convention: ErrorConvention) -> float:
    """``σ`` of ``e = σ (z - z_d)``: ``+1`` for ``"z_minus_zd"``, ``-1`` for ``"zd_minus_z"``."""
    if convention == "z_minus_zd":
        return 1.0
    if convention == "zd_minus_z":
        return -1.0
    raise ValueError(f"error convention must be 'z_minus_zd' or 'zd_minus_z', not {convention!r}")


@runtime_checkable
class Controller(Protocol):
    """What the simulator needs of a controller."""

    def reset(self, n_runs: int) -> None:
        """Forget all internal state and prepare for ``n_runs`` parallel runs."""

    def step(
        self, t: float, z: FloatArray, w: FloatArray, ref: RefSample
    ) -> tuple[FloatArray, dict[str, FloatArray]]:
        """Command (N) and internal signals at time ``t`` (s) for measured depth ``z`` (m) and heave
        velocity ``w`` (m/s)."""
        ...
