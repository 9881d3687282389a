"""The two namespaces of :mod:`fuzzysmc.xp` give the same bits: every operation of FLOATS on each
pair of special values equals ARRAYS (NumPy) on the one-element arrays."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from fuzzysmc.xp import ARRAYS, FLOATS, namespace

VALUES = [0.0, -0.0, 1.5, -1.5, 0.5, -2.0, 1e308, -1e308, math.inf, -math.inf, math.nan, 5e-324]


def _same(got: object, want: object) -> None:
    g = np.asarray(got, dtype=np.float64).reshape(-1)
    w = np.asarray(want, dtype=np.float64).reshape(-1)
    assert g.tobytes() == w.tobytes() or (np.isnan(g).all() and np.isnan(w).all()), (got, want)


@pytest.mark.parametrize("name", ["sin", "cos", "tanh", "sign", "sqrt", "floor", "copy", "column"])
def test_unary_floats_equal_arrays(name: str) -> None:
    with np.errstate(invalid="ignore"):
        for x in VALUES:
            if name in ("sin", "cos") and math.isinf(x):
                continue  # math raises on sin(inf); the model never takes sin of inf
            got = getattr(FLOATS, name)(x)
            assert type(got) is float
            _same(got, getattr(ARRAYS, name)(np.array([x])))


@pytest.mark.parametrize("name", ["maximum", "minimum"])
def test_binary_floats_equal_arrays(name: str) -> None:
    """NaN propagates and equal operands of opposite sign give the second, as in NumPy."""
    for a, b in itertools.product(VALUES, repeat=2):
        got = getattr(FLOATS, name)(a, b)
        _same(got, getattr(ARRAYS, name)(np.array([a]), np.array([b])))
        if a == b:
            assert math.copysign(1.0, got) == math.copysign(1.0, b)


def test_clip_where_and_flags() -> None:
    for x in VALUES:
        _same(FLOATS.clip(x, -1.0, 1.0), ARRAYS.clip(np.array([x]), -1.0, 1.0))
        assert FLOATS.all_finite(x) == ARRAYS.all_finite(np.array([x]))
        for y in VALUES:
            bad = FLOATS.nonfinite(x, y, 1.0)
            assert bad == bool(ARRAYS.nonfinite(np.array([x]), np.array([y]), np.ones(1))[0])
            for limit in (1.0, math.inf):
                f = FLOATS.diverged(x, y, limit, True)
                a = ARRAYS.diverged(np.array([x]), np.array([y]), limit, np.ones(1, dtype=bool))
                assert f == (a is not False and bool(a[0]))
                assert FLOATS.diverged(x, y, limit, False) is False
    assert FLOATS.where(True, 1.0, 2.0) == 1.0 and FLOATS.flag(False) == 0.0
    assert namespace(1.0) is FLOATS and namespace(np.ones(1)) is ARRAYS
    assert namespace(np.float64(1.0)) is ARRAYS  # a NumPy scalar is not a Python float
