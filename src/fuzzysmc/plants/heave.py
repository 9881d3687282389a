"""The general heave model and its one RK4 step (Fossen notation, NED, depth positive down).

    (m + m_a) w' = u - (d_l + d_q |w|) w + (W - B) - d,    z' = w

with depth ``z`` (m, positive down), heave speed ``w = z'`` (m/s), thrust ``u`` (N, positive down),
disturbance force ``d`` (N, positive up, as in Eq. 11 of the paper), rigid plus added heave mass
``m + m_a`` (kg), linear damping ``d_l`` (N s/m), quadratic damping ``d_q`` (N s²/m², the paper's
``c`` in kg/m) and net weight ``W - B`` (N, positive sinks: in NED with depth positive down it
enters with a plus sign; Fossen's restoring force ``g_3 = -(W - B)`` moved to the right-hand side).
An optional first-order thruster lag
``tau`` (s) adds the state ``u_a`` with ``u_a' = (u - u_a)/tau``; the plant then feels ``u_a``.

This module states the model **once**: :func:`heave_acceleration` is the acceleration,
:func:`rk4` the one integration step (of any right-hand side), :func:`derivatives` and
:func:`rk4_step` the model's right-hand side and step. The simulator
(:class:`fuzzysmc.plants.depth.HeaveBatch`) and the identification (``fuzzysmc.identify``) both
integrate with them, in the floating-point order of ``docs/architecture.md``:

* ``w' = (u - d_q*w*|w| - d_l*w + net_weight - d) / mass``: a term whose coefficient is ``None``
  (the simulator's batches where no run has it) is skipped, so the paper's vehicle (``d_l = 0``,
  ``net_weight = 0``) is bit-for-bit the contract's ``(u - c*w*|w| - d) / m``;
* ``u_a' = (u - u_a) * inv_tau`` with ``inv_tau = 1/tau`` (the simulator multiplies by the inverse);
* RK4: ``h2 = 0.5*h``, ``h6 = h/6``, stages at ``t, t+h2, t+h2, t+h``,
  ``x ← x + h6*(k1 + 2*k2 + 2*k3 + k4)`` componentwise (for ``z`` the stage slopes are the stage
  speeds ``w, w2, w3, w4``, exactly the contract's ``z ← z + h6*(w + 2*w2 + 2*w3 + w4)``).

Not here (``HeaveBatch`` passes them to :func:`heave_acceleration` per stage): the time-varying
``m(t)``, ``c(t)`` of Assumptions 1–2, the vertical current (drag on ``w - v_c``), the payload
drop's mass offset, and batches mixing runs with and without a lag (the simulator selects
``u_a`` or ``u`` per run with ``numpy.where``; here a three-component state always uses ``u_a``).

Every function is pure and works on floats or on NumPy arrays of any common shape (a batch of runs
or of parameter sets). The thrust ``u`` and the disturbance are held over the step (zero-order hold)
unless ``d`` is a callable of time, which is then evaluated at the stage times.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from types import CodeType
from typing import Any, NamedTuple, TypeAlias

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
Value: TypeAlias = float | FloatArray
Force: TypeAlias = Value | Callable[[float], Value]

__all__ = [
    "HeaveParams",
    "Slopes",
    "acceleration_source",
    "compile_function",
    "derivatives",
    "heave_acceleration",
    "rk4",
    "rk4_source",
    "rk4_step",
    "simulate_zoh",
    "terminal_speed_n",
]

State: TypeAlias = tuple[Value, ...]
Rhs: TypeAlias = Callable[[float, State], State]


def acceleration_source(
    w: str,
    u: str,
    d: str,
    mass: str,
    d_q: str,
    d_l: str | None = None,
    net_weight: str | None = None,
    floats: bool = False,
) -> str:
    """The model's acceleration as a Python expression over the given names: the one writing of
    ``w' = (u - d_q*w*|w| - d_l*w + net_weight - d) / mass``, in this order (a ``None`` term is
    skipped). :func:`heave_acceleration` and the simulator's integrator
    (:class:`~fuzzysmc.plants.depth.HeaveBatch`) are compiled from it.

    ``|w|`` is the builtin ``abs`` (arrays and floats); with ``floats`` (plain floats only) the
    conditional ``w if w > 0.0 else 0.0 - w``, the same value for every ``w`` (``+0.0`` for
    ``±0``, NaN for NaN) without a call."""
    mag = f"({w} if {w} > 0.0 else 0.0 - {w})" if floats else f"abs({w})"
    acc = f"{u} - {d_q} * {w} * {mag}"
    if d_l is not None:
        acc += f" - {d_l} * {w}"
    if net_weight is not None:
        acc += f" + {net_weight}"
    return f"({acc} - {d}) / {mass}"


def compile_function(lines: list[str], name: str, env: dict[str, Any] | None = None) -> Any:
    """The function ``name`` defined by the generated source ``lines`` (globals: ``env``)."""
    namespace: dict[str, Any] = dict(env or {})
    exec(_code("\n".join(lines), name), namespace)  # noqa: S102  # our own generated source
    return namespace[name]


@functools.lru_cache(maxsize=256)
def _code(source: str, name: str) -> CodeType:
    """The compiled generated source (each source is compiled once per process)."""
    return compile(source, f"<fuzzysmc.plants.heave.{name}>", "exec")


def _accel_function(has_dl: bool, has_nw: bool) -> Any:
    expr = acceleration_source(
        "w", "u", "d", "mass", "d_q", "d_l" if has_dl else None, "net_weight" if has_nw else None
    )
    return compile_function(
        ["def acc(w, u, d, mass, d_q, d_l, net_weight):", f"    return {expr}"], "acc"
    )


_ACCEL = {(a, b): _accel_function(a, b) for a in (False, True) for b in (False, True)}


def heave_acceleration(
    w: Value,
    u: Value,
    d: Value,
    mass: Value,
    d_q: Value,
    d_l: Value | None = None,
    net_weight: Value | None = None,
) -> Value:
    """``w' = (u - d_q*w*|w| - d_l*w + net_weight - d) / mass`` (m/s²), in this order
    (:func:`acceleration_source`).

    Parameters
    ----------
    w
        The speed the drag acts on (m/s: heave speed relative to the water when a current flows).
    u
        Thrust on the hull (N, positive down).
    d
        Disturbance force (N, positive up).
    mass
        ``m + m_a`` (kg) at the stage time.
    d_q
        Quadratic damping (N s²/m², the paper's ``c`` in kg/m) at the stage time.
    d_l, net_weight
        Linear damping (N s/m) and net weight ``W - B`` (N, positive sinks); ``None`` skips the
        term (bit-for-bit the paper's Eq. 11 when both are ``None``).
    """
    acc = _ACCEL[d_l is not None, net_weight is not None]
    out: Value = acc(w, u, d, mass, d_q, d_l, net_weight)
    return out


#: ``slopes(stage, time, states) -> (lines, slopes)``: the lines computing the slopes of RK4 stage
#: ``stage`` (1..4) at the time expression ``time`` from the stage-state names ``states``, and the
#: slope expressions (names), one per state component.
Slopes: TypeAlias = Callable[[int, str, tuple[str, ...]], tuple[list[str], tuple[str, ...]]]


def rk4_source(
    names: tuple[str, ...], frozen: int, slopes: Slopes, indent: str = "    "
) -> list[str]:
    """The lines of one classical RK4 step of ``h`` from ``t`` of the state named ``names``: the one
    writing of the scheme.

    ``h2 = 0.5*h``, ``h6 = h/6``, stages at ``t, t+h2, t+h2, t+h``, stage states ``x + h2*k1``,
    ``x + h2*k2``, ``x + h*k3``, then ``x ← x + h6*(k1 + 2*k2 + 2*k3 + k4)`` componentwise (the
    names are rebound to the new state). The first ``frozen`` components enter every stage at their
    start value (components no slope depends on). :func:`rk4` (any right-hand side ``f``) and the
    simulator's :class:`~fuzzysmc.plants.depth.HeaveBatch` (the model's slopes inlined) are both
    compiled from these lines.
    """
    out = [f"{indent}h2 = 0.5 * h", f"{indent}h6 = h / 6.0"]
    times = ("t", "t + h2", "t + h2", "t + h")
    coef = ("h2", "h2", "h")
    states, ks = names, []
    for s in range(4):
        lines, k = slopes(s + 1, times[s], states)
        out += [indent + line for line in lines]
        ks.append(k)
        if s < 3:
            nxt = list(names[:frozen])
            for i in range(frozen, len(names)):
                name = f"{names[i]}_{s + 2}"
                out.append(f"{indent}{name} = {names[i]} + {coef[s]} * {k[i]}")
                nxt.append(name)
            states = tuple(nxt)
    for i, x in enumerate(names):
        k1, k2, k3, k4 = (k[i] for k in ks)
        out.append(f"{indent}{x} = {x} + h6 * ({k1} + 2.0 * {k2} + 2.0 * {k3} + {k4})")
    return out


def _generic_slopes(n: int) -> Slopes:
    def slopes(stage: int, time: str, states: tuple[str, ...]) -> tuple[list[str], tuple[str, ...]]:
        ks = tuple(f"k{stage}_{i}" for i in range(n))
        return [f"{', '.join(ks)}, = f({time}, ({', '.join(states)},))"], ks

    return slopes


_GENERIC: dict[tuple[int, int], Callable[[Rhs, float, State, float], State]] = {}


def rk4(f: Rhs, t: float, x: State, h: float, frozen: int = 0) -> State:
    """The classical RK4 step of ``h`` (s) of ``x' = f(t, x)`` from ``t``, compiled from
    :func:`rk4_source` (once per state length and ``frozen``).

    ``h2 = 0.5*h``, ``h6 = h/6``, stages at ``t, t+h2, t+h2, t+h``, stage states ``x + h2*k1``,
    ``x + h2*k2``, ``x + h*k3`` and ``x ← x + h6*(k1 + 2*k2 + 2*k3 + k4)`` componentwise.

    ``frozen``: the first ``frozen`` components are passed to ``f`` at their start value instead
    of their stage states, for components no slope depends on (the depth, when the acceleration
    does not depend on it): the result is the same, without computing stage states nobody reads.
    """
    key = (len(x), frozen)
    step = _GENERIC.get(key)
    if step is None:
        names = tuple(f"x{i}" for i in range(len(x)))
        lines = ["def step(f, t, x, h):", f"    {', '.join(names)}, = x"]
        lines += rk4_source(names, frozen, _generic_slopes(len(x)))
        lines.append(f"    return ({', '.join(names)},)")
        step = _GENERIC[key] = compile_function(lines, "step")
    return step(f, t, x, h)


def terminal_speed_n(u: float, d_l: float, d_q: float, net_weight: float = 0.0) -> float:
    """Steady heave speed ``w∞`` (m/s) under a constant thrust ``u`` (N): the root of
    ``d_l w + d_q w|w| = u + (W - B)`` (unique: the left side increases with ``w``).

    Examples
    --------
    >>> terminal_speed_n(250.0, 0.0, 250.0)
    1.0
    >>> terminal_speed_n(10.0, 5.0, 0.0, net_weight=5.0)
    3.0
    """
    f = u + net_weight
    a = abs(f)
    if d_q == 0.0:
        if d_l == 0.0:
            return math.copysign(math.inf, f) if f != 0.0 else 0.0
        return f / d_l
    mag = 2.0 * a / (d_l + math.sqrt(d_l * d_l + 4.0 * d_q * a))
    return math.copysign(mag, f)


class HeaveParams(NamedTuple):
    """Parameters of the general heave model (floats or arrays broadcastable to the state).

    Attributes
    ----------
    mass
        Rigid plus added heave mass ``m + m_a`` (kg), ``> 0``.
    d_l
        Linear damping (N s/m).
    d_q
        Quadratic damping (N s²/m²).
    net_weight
        Net weight ``W - B`` (N), positive sinks.
    inv_tau
        Inverse of the thruster lag time constant ``1/tau`` (1/s); used only when the state has the
        third component ``u_a``.
    """

    mass: Value
    d_l: Value = 0.0
    d_q: Value = 0.0
    net_weight: Value = 0.0
    inv_tau: Value = 0.0


def _force(d: Force, t: float) -> Value:
    return d(t) if callable(d) else d


def derivatives(
    t: float, x: tuple[Value, ...], u: Value, d: Force, p: HeaveParams
) -> tuple[Value, ...]:
    """Right-hand side of the general heave model.

    Parameters
    ----------
    t
        Time (s); used only when ``d`` is a callable.
    x
        State ``(z, w)`` (m, m/s) or ``(z, w, u_a)`` with the lagged thrust ``u_a`` (N).
    u
        Thrust (N, positive down): the applied thrust for ``(z, w)``, the lag's input for
        ``(z, w, u_a)``.
    d
        Disturbance force (N, positive up) or a callable ``d(t)``.
    p
        The model's parameters.

    Returns
    -------
    tuple
        ``(z', w')`` or ``(z', w', u_a')`` (m/s, m/s², N/s).
    """
    w = x[1]
    force = u if len(x) == 2 else x[2]
    dw = heave_acceleration(w, force, _force(d, t), p.mass, p.d_q, p.d_l, p.net_weight)
    if len(x) == 2:
        return (w, dw)
    return (w, dw, (u - x[2]) * p.inv_tau)


def rk4_step(
    t: float, x: tuple[Value, ...], h: float, u: Value, d: Force, p: HeaveParams
) -> tuple[Value, ...]:
    """One classical RK4 step of :func:`derivatives` with ``u`` held over the step.

    Parameters
    ----------
    t
        Start time of the step (s).
    x
        State ``(z, w)`` or ``(z, w, u_a)``.
    h
        Step (s).
    u, d, p
        As in :func:`derivatives`.

    Returns
    -------
    tuple
        The state at ``t + h``.

    Examples
    --------
    Free rise of a buoyant vehicle without damping: ``w' = (W - B)/m`` is integrated exactly.

    >>> p = HeaveParams(mass=10.0, net_weight=-5.0)
    >>> [float(x) for x in rk4_step(0.0, (0.0, 0.0), 1.0, 0.0, 0.0, p)]
    [-0.25, -0.5]
    """
    return rk4(lambda ts, xs: derivatives(ts, xs, u, d, p), t, x, h)


def simulate_zoh(
    t: FloatArray,
    u: FloatArray,
    x0: tuple[Value, ...],
    p: HeaveParams,
    substeps: int = 2,
    d: Force = 0.0,
) -> tuple[FloatArray, ...]:
    """Integrate over a sample grid with the thrust held between samples (zero-order hold).

    Parameters
    ----------
    t
        Sample times (s), shape ``(n,)``, strictly increasing (the intervals may differ).
    u
        Thrust (N) at the samples, shape ``(n,)`` or ``(n, *batch)``; ``u[k]`` acts on
        ``[t[k], t[k+1])``.
    x0
        Initial state at ``t[0]`` (floats or arrays of the batch shape).
    p
        Parameters (floats or arrays of the batch shape).
    substeps
        RK4 steps per sample interval.
    d
        Disturbance (as in :func:`derivatives`).

    Returns
    -------
    tuple of arrays
        Each state component at the samples, shape ``(n, *batch)``.
    """
    n = t.shape[0]
    x: tuple[Value, ...] = tuple(np.asarray(xi, dtype=np.float64) for xi in x0)
    batch = np.broadcast_shapes(*(np.shape(xi) for xi in x), np.shape(u)[1:], *map(np.shape, p))
    out = [np.empty((n, *batch)) for _ in x]
    for i, xi in enumerate(x):
        out[i][0] = xi
    for k in range(n - 1):
        h = float(t[k + 1] - t[k]) / substeps
        tk = float(t[k])
        uk = u[k]
        for s in range(substeps):
            x = rk4_step(tk + s * h, x, h, uk, d, p)
        for i, xi in enumerate(x):
            out[i][k + 1] = xi
    return tuple(out)
