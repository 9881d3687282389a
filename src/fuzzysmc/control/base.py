"""The controller protocol shared by every controller of the package (and by user code).

Controllers are vectorised over runs: ``step`` takes arrays of shape ``(n_runs,)`` and returns the thrust
command (N) and a mapping of named internal signals of the same shape, which the simulator logs. A
controller whose class sets ``accepts_floats = True`` (``SMC``, ``FuzzyTunedSMC``) takes plain
Python floats for a single run and then returns floats: the same code over :mod:`fuzzysmc.xp`; the
simulator then resets it with ``reset(1, floats=True)``. The flag is read from the controller's own
class only (:func:`accepts_floats`), so a subclass that overrides ``step`` on arrays is stepped on
arrays unless it sets the flag itself.
"""

from __future__ import annotations

import math
from typing import Literal, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.reference import RefSample
from fuzzysmc.xp import namespace

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

__all__ = [
    "SIGNAL_NAMES",
    "Controller",
    "accepts_floats",
    "ErrorConvention",
    "error_sign",
    "finite_inputs",
    "reject",
]

ErrorConvention = Literal["z_minus_zd", "zd_minus_z"]

#: Signals every built-in controller logs: ``s`` on its own surface and ``s_nom`` on the fixed nominal
#: surface (m/s), ``lam`` (1/s), ``gamma`` (m/s), ``k`` (N), ``u_eq`` and ``u_sw`` (N), and ``nonfinite``
#: (1 where the step was rejected: a non-finite input or command, the command forced to 0; see
#: ``docs/architecture.md``, "Non-finite values").
SIGNAL_NAMES: tuple[str, ...] = ("s", "s_nom", "lam", "gamma", "k", "u_eq", "u_sw", "nonfinite")


def accepts_floats(controller: object) -> bool:
    """Whether ``controller``'s own class declares ``accepts_floats = True`` (not inherited)."""
    return bool(type(controller).__dict__.get("accepts_floats", False))


def error_sign(convention: ErrorConvention) -> float:
    """``σ`` of ``e = σ (z - z_d)``: ``+1`` for ``"z_minus_zd"``, ``-1`` for ``"zd_minus_z"``."""
    if convention == "z_minus_zd":
        return 1.0
    if convention == "zd_minus_z":
        return -1.0
    raise ValueError(f"error convention must be 'z_minus_zd' or 'zd_minus_z', not {convention!r}")


def finite_inputs(
    t: float, z: FloatArray, w: FloatArray, ref: RefSample
) -> tuple[FloatArray, FloatArray, RefSample, BoolArray]:
    """Check a controller step's inputs (``docs/architecture.md``, "Non-finite values").

    Returns ``(z, w, ref, bad)``: ``bad`` is true for the runs where ``t``, ``z``, ``w`` or a
    reference value is NaN or infinite; there, every input is replaced by ``0`` so that the
    arithmetic of the rejected runs stays quiet (their outputs are discarded by :func:`reject`).
    The finite runs' values are returned unchanged (bit for bit).
    """
    xp = namespace(z)
    bad = xp.nonfinite(z, w, ref.z_d, ref.zd_dot, ref.zd_ddot)
    if not math.isfinite(t):
        bad = True if xp.scalar else np.ones(bad.shape, dtype=bool)
    if xp.any(bad):
        z = xp.where(bad, 0.0, z)
        w = xp.where(bad, 0.0, w)
        ref = RefSample(
            xp.where(bad, 0.0, ref.z_d),
            xp.where(bad, 0.0, ref.zd_dot),
            xp.where(bad, 0.0, ref.zd_ddot),
        )
    return z, w, ref, bad


def reject(
    u: FloatArray,
    signals: dict[str, FloatArray],
    rejected: BoolArray,
    zero: tuple[str, ...] = ("u_eq", "u_sw"),
) -> tuple[FloatArray, dict[str, FloatArray]]:
    """Apply the rejection of ``docs/architecture.md`` ("Non-finite values") to a step's outputs.

    Where ``rejected``: the command is ``0``, the signals named in ``zero`` are ``0``, every other
    signal is NaN. Adds ``nonfinite`` (1.0 where rejected, else 0.0). Unchanged elsewhere.
    """
    xp = namespace(u)
    if xp.any(rejected):
        u = xp.where(rejected, 0.0, u)
        for name, value in signals.items():
            signals[name] = xp.where(rejected, 0.0 if name in zero else math.nan, value)
    signals["nonfinite"] = xp.flag(rejected)
    return u, signals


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
