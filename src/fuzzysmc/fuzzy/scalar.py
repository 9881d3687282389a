"""A zero-order Sugeno system's scalar evaluation, generated as straight-line Python.

:func:`compile_scalar` writes, from the system's canonical trapezoids, rule table and singletons, one
Python function ``f(x_0, ..., x_{n-1}) -> float`` (inputs in input order, finite floats) that performs
exactly the floating-point operations of the procedure of ``docs/architecture.md`` ("Fuzzy
inference") and of :func:`~fuzzysmc.fuzzy.membership.mu_scalar`: clamp, memberships, ``min`` (or the
product in input order) of each rule's antecedents, sums in rule order (or per output term for
``max_aggregation``), ``num / den`` or the default. It is not a second hand-written copy of the
inference: it is generated from the same description the other paths read, the branches of each
trapezoid resolved at generation time; the parity tests compare it with :meth:`evaluate_array` and
with the C runtime bit for bit. Finite constants are written as ``repr`` literals (exact: ``repr``
round-trips a float), infinities are bound by name.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping, Sequence
from types import CodeType

from fuzzysmc.fuzzy.kernels import Canonical

__all__ = ["KeywordFIS", "ScalarFIS", "compile_scalar"]

ScalarFIS = Callable[..., float]
"""``f(x_0, ..., x_{n-1}) -> float`` for float inputs in input order; NaN if an input is NaN (as
:meth:`~fuzzysmc.fuzzy.FuzzySystem.evaluate_array`)."""

KeywordFIS = Callable[[Mapping[str, object]], "float | None"]
"""``g(inputs)``: ``f`` of the inputs by name, or ``None`` unless they are exactly the inputs, each
a non-NaN Python float (the caller then takes the checked path, which raises the precise error)."""


class _Consts:
    """Constants of the generated code: exact literals, names for the non-finite ones."""

    def __init__(self) -> None:
        self.values: dict[str, float] = {}

    def __call__(self, value: float) -> str:
        value = float(value)
        if math.isfinite(value):
            return f"({value!r})"  # a literal: repr round-trips a float exactly
        name = f"c{len(self.values)}"
        self.values[name] = value
        return name


@functools.lru_cache(maxsize=256)
def _code(source: str) -> CodeType:
    """The compiled generated source (the same system is compiled once per process)."""
    return compile(source, "<fuzzysmc.fuzzy.scalar>", "exec")


def _mu_expr(x: str, mf: Canonical, k: _Consts) -> str:
    """``mu_scalar(x, *mf)`` for a non-NaN ``x``, its branches resolved for this trapezoid."""
    a, b, c, d, open_left, open_right = mf
    if open_left:
        left = "1.0"
    else:
        ka = k(a)
        left = f"(0.0 if {x} <= {ka} else ({x} - {ka}) / {k(b - a)})"
    if open_right:
        right = "1.0"
    else:
        kd = k(d)
        right = f"(0.0 if {x} >= {kd} else ({kd} - {x}) / {k(d - c)})"
    return f"({left} if {x} < {k(b)} else (1.0 if {x} <= {k(c)} else {right}))"


def compile_scalar(
    names: Sequence[str],
    universes: Sequence[tuple[float, float]],
    mfs: Sequence[Sequence[Canonical]],
    active: Sequence[Sequence[tuple[int, int]]],
    rule_out: Sequence[int],
    phi: Sequence[float],
    out_values: Sequence[float],
    default: float,
    product: bool,
    defuzzifier: str,
) -> tuple[ScalarFIS, KeywordFIS]:
    """Generate the scalar evaluator (see the module docstring).

    Returns ``(f, g)``: :data:`ScalarFIS` and :data:`KeywordFIS`.

    Parameters
    ----------
    names
        The input names, in input order.
    universes
        ``(lo, hi)`` of each input, in input order.
    mfs
        Canonical trapezoids of each input's terms.
    active
        Per rule, its antecedents ``(input, term)`` in input order.
    rule_out
        Per rule, its output term.
    phi
        Per rule, its singleton (the value of its output term).
    out_values
        The output terms' singletons.
    default
        The output when no rule fires.
    product, defuzzifier
        The conjunction (``product`` or ``min``) and the defuzzifier (``"weighted_average"`` or
        ``"max_aggregation"``).
    """
    k = _Consts()
    n = len(universes)
    lines = [f"def f({', '.join(f'x{i}' for i in range(n))}):"]
    nan_check = " or ".join(f"x{i} != x{i}" for i in range(n))
    lines.append(f"    if {nan_check}:")
    lines.append(f"        return {k(math.nan)}")
    for i, (lo, hi) in enumerate(universes):
        klo, khi = k(lo), k(hi)
        lines.append(f"    x{i} = {klo} if x{i} < {klo} else ({khi} if x{i} > {khi} else x{i})")
    used = sorted({it for rule in active for it in rule})
    for i, t in used:
        lines.append(f"    m{i}_{t} = {_mu_expr(f'x{i}', mfs[i][t], k)}")
    for r, rule in enumerate(active):
        (i0, t0), *rest = rule
        lines.append(f"    w{r} = m{i0}_{t0}")
        for i, t in rest:
            m = f"m{i}_{t}"
            if product:
                lines.append(f"    w{r} = w{r} * {m}")
            else:
                lines.append(f"    w{r} = {m} if {m} < w{r} else w{r}")
    if defuzzifier == "max_aggregation":
        weights = []
        for t in range(len(out_values)):
            lines.append(f"    a{t} = 0.0")
            for r, rt in enumerate(rule_out):
                if rt == t:
                    lines.append(f"    a{t} = w{r} if w{r} > a{t} else a{t}")
            weights.append((f"a{t}", k(out_values[t])))
    else:
        weights = [(f"w{r}", k(p)) for r, p in enumerate(phi)]
    lines.append("    num = 0.0" + "".join(f" + {w} * {p}" for w, p in weights))
    lines.append("    den = 0.0" + "".join(f" + {w}" for w, _ in weights))
    lines.append(f"    return num / den if den > 0.0 else {k(default)}")
    xs = [f"x{i}" for i in range(n)]
    lines.append("def g(d):")
    lines.append(f"    if len(d) != {n}:")
    lines.append("        return None")
    for i, name in enumerate(names):
        lines.append(f"    x{i} = d.get({name!r})")
    checks = " or ".join([f"type({x}) is not float" for x in xs] + [f"{x} != {x}" for x in xs])
    lines.append(f"    if {checks}:")
    lines.append("        return None")
    lines.append(f"    return f({', '.join(xs)})")
    namespace: dict[str, object] = dict(k.values)
    exec(_code("\n".join(lines)), namespace)  # noqa: S102  # our own generated source
    return namespace["f"], namespace["g"]  # type: ignore[return-value]
