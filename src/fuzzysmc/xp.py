"""The two "array namespaces" the model, the controllers and the loop are written over.

Every equation of the python backend is stated once, over a namespace ``xp``: :data:`ARRAYS` (NumPy,
arrays of shape ``(n_runs,)``: a batch) or :data:`FLOATS` (plain Python floats: one run, where NumPy's
per-call cost would dominate the arithmetic). Both perform the same IEEE operations, so a run gives
the same bits on either path (``tests/parity/test_scalar_path.py`` checks it against each other and
against the C backend):

* ``+ - * /`` and the builtin ``abs`` are the same operations on floats and on arrays;
* ``sin``/``cos`` of :mod:`math` and of NumPy agreed to the last bit where this was measured
  (x86-64, glibc; the parity tests check it on the machine they run on), but ``tanh`` does not, so
  :data:`FLOATS` takes it from NumPy;
* ``maximum``/``minimum`` follow NumPy's choice between equal operands of opposite sign (the second
  operand) and propagate NaN, ``sign(±0) = 0``, ``sqrt`` of a negative number is NaN and ``floor``
  returns a float (as NumPy's).

:func:`namespace` picks the namespace of a value: :data:`FLOATS` for a Python ``float``, else
:data:`ARRAYS`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["ARRAYS", "FLOATS", "Arrays", "Floats", "namespace"]


class Arrays:
    """NumPy over arrays of shape ``(n_runs,)`` (a batch)."""

    scalar = False
    sin = staticmethod(np.sin)
    cos = staticmethod(np.cos)
    tanh = staticmethod(np.tanh)
    maximum = staticmethod(np.maximum)
    minimum = staticmethod(np.minimum)
    sign = staticmethod(np.sign)
    where = staticmethod(np.where)
    isfinite = staticmethod(np.isfinite)
    sqrt = staticmethod(np.sqrt)
    floor = staticmethod(np.floor)

    @staticmethod
    def copy(x: Any) -> Any:
        """A copy of ``x`` (the caller may keep it while ``x`` changes)."""
        return np.array(x, dtype=np.float64, copy=True)

    @staticmethod
    def column(x: Any) -> Any:
        """``x[:, None]``: one row per run, to broadcast against ``(n_runs, m)`` tables."""
        return x[:, None]

    @staticmethod
    def all_finite(x: Any) -> bool:
        """Whether every element is finite."""
        return bool(np.isfinite(x).all())

    @staticmethod
    def nonfinite(*xs: Any) -> Any:
        """Elementwise: some of ``xs`` is NaN or infinite."""
        ok = np.isfinite(xs[0])
        for x in xs[1:]:
            ok = ok & np.isfinite(x)
        return ~ok

    @staticmethod
    def diverged(z: Any, w: Any, limit: Any, active: Any) -> Any:
        """``active & ~(isfinite(z) & isfinite(w) & (|z| <= limit))``, the runs that diverge now;
        ``False`` when none does."""
        bad = active & ~(np.isfinite(z) & np.isfinite(w) & (abs(z) <= limit))
        return bad if bad.any() else False

    @staticmethod
    def clip(x: Any, lo: float, hi: float) -> Any:
        """``min(max(x, lo), hi)`` elementwise."""
        return np.clip(x, lo, hi)

    @staticmethod
    def full_like(x: Any, value: float) -> Any:
        """An array of ``x``'s shape filled with ``value``."""
        return np.full(np.shape(x), value)

    @staticmethod
    def any(x: Any) -> bool:
        """Whether any element is true."""
        return bool(np.any(x))

    @staticmethod
    def all(x: Any) -> bool:
        """Whether every element is true."""
        return bool(np.all(x))

    @staticmethod
    def as_float(x: Any) -> Any:
        """``x`` as a float64 array."""
        return np.asarray(x, dtype=np.float64)

    @staticmethod
    def flag(x: Any) -> Any:
        """A boolean array as 1.0/0.0."""
        return np.asarray(x).astype(np.float64)

    @staticmethod
    def not_(x: Any) -> Any:
        """Elementwise logical not."""
        return ~x


class Floats:
    """The same operations on plain Python floats (one run)."""

    scalar = True
    sin = staticmethod(math.sin)
    cos = staticmethod(math.cos)
    isfinite = staticmethod(math.isfinite)

    @staticmethod
    def tanh(x: float) -> float:
        """NumPy's ``tanh`` (``math.tanh`` rounds differently)."""
        return float(np.tanh(x))

    @staticmethod
    def maximum(a: float, b: float) -> float:
        """``np.maximum``: ``b`` when equal, NaN when either is NaN."""
        return a if a > b or a != a else b

    @staticmethod
    def minimum(a: float, b: float) -> float:
        """``np.minimum``: ``b`` when equal, NaN when either is NaN."""
        return a if a < b or a != a else b

    @staticmethod
    def sqrt(x: float) -> float:
        """``np.sqrt``: NaN for a negative number (IEEE square root, correctly rounded)."""
        return math.sqrt(x) if x >= 0.0 else math.nan

    @staticmethod
    def floor(x: float) -> float:
        """``np.floor`` as a float (``±0``, ``±inf`` and NaN unchanged)."""
        return float(math.floor(x)) if math.isfinite(x) and x != 0.0 else x

    @staticmethod
    def copy(x: float) -> float:
        """``x`` (a float does not change)."""
        return x

    @staticmethod
    def column(x: float) -> float:
        """``x``: one run broadcasts as it is."""
        return x

    all_finite = staticmethod(math.isfinite)

    @staticmethod
    def nonfinite(*xs: float) -> bool:
        """Some of ``xs`` is NaN or infinite."""
        return not all(map(math.isfinite, xs))

    @staticmethod
    def diverged(z: float, w: float, limit: float, active: bool) -> bool:
        """``active and not (isfinite(z) and isfinite(w) and |z| <= limit)``."""
        return active and not (math.isfinite(z) and math.isfinite(w) and abs(z) <= limit)

    @staticmethod
    def sign(x: float) -> float:
        """``np.sign``: ``±1``, ``0.0`` for ``±0``, NaN for NaN."""
        if x > 0.0:
            return 1.0
        if x < 0.0:
            return -1.0
        return 0.0 if x == 0.0 else x

    @staticmethod
    def where(cond: bool, a: Any, b: Any) -> Any:
        """``a`` if ``cond`` else ``b``."""
        return a if cond else b

    @staticmethod
    def clip(x: float, lo: float, hi: float) -> float:
        """``np.clip`` of a float (NaN stays NaN)."""
        if x < lo:
            return lo
        if x > hi:
            return hi
        return x

    @staticmethod
    def full_like(x: float, value: float) -> float:
        """``value``."""
        return value

    @staticmethod
    def any(x: bool) -> bool:
        """``x``."""
        return bool(x)

    @staticmethod
    def all(x: bool) -> bool:
        """``x``."""
        return bool(x)

    @staticmethod
    def as_float(x: Any) -> float:
        """``x`` as a Python float (a 1-element array too)."""
        return float(x[0]) if isinstance(x, np.ndarray) and x.ndim else float(x)

    @staticmethod
    def flag(x: bool) -> float:
        """``1.0`` if ``x`` else ``0.0``."""
        return 1.0 if x else 0.0

    @staticmethod
    def not_(x: bool) -> bool:
        """``not x``."""
        return not x


#: The namespaces (typed ``Any``: the code written over them handles arrays or floats alike).
ARRAYS: Any = Arrays()
FLOATS: Any = Floats()


def namespace(x: object) -> Any:
    """:data:`FLOATS` for a Python ``float``, else :data:`ARRAYS`."""
    return FLOATS if type(x) is float else ARRAYS
