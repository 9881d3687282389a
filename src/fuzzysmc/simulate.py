"""Fixed-step RK4 closed-loop simulation with zero-order hold, vectorised over runs.

The algorithm is the contract of ``docs/architecture.md`` ("Simulator"): per control period ``dt`` the
controller's command is rate-limited, saturated and held while ``substeps`` RK4 steps integrate the plant
(and the actuator lag). Every array has shape ``(n_runs,)``, so a batch of runs sharing a controller costs
one NumPy pass per step. A diverging run (non-finite state or ``|z| > depth_limit``) is stopped and flagged;
it never raises inside the loop. Non-finite values follow ``docs/architecture.md``
("Non-finite values").

A single run (of the heave model: a user plant stays on arrays) runs the same loop on plain
Python floats (:mod:`fuzzysmc.xp`: NumPy's per-call cost would be most of the time of arrays of one
element): the plant, the realism parts (:meth:`~fuzzysmc.realism.RealismBatch.use_floats`) and the
built-in controllers and estimators are written once over ``xp``. A controller or estimator whose
class does not accept floats (``accepts_floats``) is stepped on arrays of one run (an estimator that
does not: the run goes on arrays). The results are the same bits.

The models that run are those of :mod:`fuzzysmc.plants` (:class:`~fuzzysmc.plants.depth.HeaveBatch`
integrates with the one RK4 of :mod:`fuzzysmc.plants.heave` and clamps at the surface) and
:class:`~fuzzysmc.realism.RealismBatch` (sensor, thruster curve, waves, current, payload drop); this
module holds the loop and the logging.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.control.base import Controller, accepts_floats
from fuzzysmc.estimators import Estimator
from fuzzysmc.plants.actuator import rate_limit_saturate
from fuzzysmc.plants.depth import HeaveBatch
from fuzzysmc.plants.user import PlantModel, UserHeaveBatch
from fuzzysmc.realism import RealismBatch
from fuzzysmc.reference import RefSample
from fuzzysmc.result import TRACE_NAMES, Result
from fuzzysmc.runspec import RunSpec, Timing, hold_steps, noise_length
from fuzzysmc.xp import ARRAYS, FLOATS

FloatArray = NDArray[np.float64]

__all__ = [
    "ESTIMATION_TRACE_NAMES",
    "RunSpec",
    "Timing",
    "hold_steps",
    "noise_length",
    "simulate_runs",
]

#: Traces added when an estimator runs: ``z_meas`` (the held reading the estimator got, m),
#: ``z_hat`` (m) and ``w_hat`` (m/s), the estimates the controller acted on. A batch with a current also logs
#: ``current`` (the vertical current at ``t_k``, m/s).
ESTIMATION_TRACE_NAMES: tuple[str, ...] = ("z_meas", "z_hat", "w_hat")


def _col(values: Sequence[float]) -> FloatArray:
    return np.asarray(values, dtype=np.float64)


class _Noise:
    """The held disturbance noise of a batch: ``sample(j)`` is each run's sample of sub-step ``j``."""

    def __init__(
        self, runs: Sequence[RunSpec], timing: Timing, noise: Sequence[FloatArray] | None
    ) -> None:
        self.holds = np.array([hold_steps(r.disturbance, timing) for r in runs], dtype=np.int64)
        if noise is None:
            noise = [
                r.disturbance.draw_noise(r.seed, noise_length(int(hs), timing))
                for r, hs in zip(runs, self.holds, strict=True)
            ]
        self.matrix = np.zeros((len(runs), max(len(a) for a in noise)))
        for i, a in enumerate(noise):
            self.matrix[i, : len(a)] = a
        self.rows = np.arange(len(runs))
        self.hold = int(self.holds[0]) if bool(np.all(self.holds == self.holds[0])) else 0
        self.floats: list[float] = self.matrix[0].tolist() if len(runs) == 1 else []

    def sample(self, j: int) -> FloatArray:
        if self.floats:  # one run, on floats
            return self.floats[j // self.hold]  # type: ignore[return-value]
        if self.hold:  # one hold period for the batch: a column (the same values)
            col: FloatArray = self.matrix[:, j // self.hold]
            return col
        out: FloatArray = self.matrix[self.rows, j // self.holds]
        return out


class _OnArrays:
    """A controller that takes arrays, stepped on arrays of one run by the float loop.

    ``refs`` are the run's reference samples as arrays of one run (views into one table, as on the
    batch path); ``z`` and ``w`` are fresh arrays every step (the controller may keep them).
    """

    def __init__(self, controller: Controller) -> None:
        self.controller = controller

    def step(self, t: float, z: float, w: float, ref: RefSample) -> tuple[float, dict[str, float]]:
        u, sig = self.controller.step(t, np.array((z,)), np.array((w,)), ref)
        as_float = FLOATS.as_float
        return as_float(u), {name: as_float(v) for name, v in sig.items()} if sig else {}


def _on_floats(runs: Sequence[RunSpec], estimator: Estimator | None) -> bool:
    """Whether the batch runs on floats: one run, and no estimator that takes arrays only."""
    return len(runs) == 1 and (estimator is None or accepts_floats(estimator))


class _Log:
    """The traces and signals of a batch, one column per control step (NaN where never written).

    One run on floats (``scalar``) appends a row of :data:`TRACE_NAMES` and its signals per step,
    turned into the arrays by :meth:`finish`.
    """

    def __init__(self, n_runs: int, n_steps: int, names: Sequence[str], scalar: bool) -> None:
        self.n_runs, self.n_steps, self.scalar = n_runs, n_steps, scalar
        self.traces = {name: np.full((n_runs, n_steps), np.nan) for name in names}
        self.signals: dict[str, FloatArray] = {}
        self.rows: list[tuple[Any, ...]] = []
        self.signal_rows: list[dict[str, Any]] = []
        #: ``put((k, *values))``: the traces of :data:`TRACE_NAMES` at step ``k``, in that order
        #: (one run on floats: a row appended).
        self.put = self.rows.append if scalar else self._put

    def trace(self, name: str, k: int, value: FloatArray) -> None:
        """Trace ``name`` at step ``k`` (the traces beyond :data:`TRACE_NAMES`)."""
        self.traces[name][:, k] = value

    def _put(self, row: tuple[Any, ...]) -> None:
        k = row[0]
        for name, value in zip(TRACE_NAMES, row[1:], strict=True):
            self.traces[name][:, k] = value

    def signal(self, k: int, values: dict[str, FloatArray]) -> None:
        """The signals of step ``k`` (arrays; one run on floats appends to ``signal_rows``)."""
        for name, val in values.items():
            if name not in self.signals:
                self.signals[name] = np.full((self.n_runs, self.n_steps), np.nan)
            self.signals[name][:, k] = val

    def finish(self) -> None:
        """The rows of a run on floats into the arrays."""
        if self.scalar and self.rows:
            table = np.array(self.rows, dtype=np.float64)
            for i, name in enumerate(TRACE_NAMES):
                self.traces[name][0, : len(self.rows)] = table[:, 1 + i]
        rows = self.signal_rows
        first = list(rows[0]) if rows else []
        if first and set(map(len, rows)) == {len(first)}:  # the same names every step?
            try:
                table = np.array(list(map(operator.itemgetter(*first), rows)), dtype=np.float64)
            except KeyError:  # other names in some step
                pass
            else:
                for i, name in enumerate(first):
                    self.signals[name] = np.full((1, self.n_steps), np.nan)
                    self.signals[name][0, : len(rows)] = table.reshape(len(rows), -1)[:, i]
                return
        names = dict.fromkeys(name for row in self.signal_rows for name in row)
        nan, pad = math.nan, [math.nan] * (self.n_steps - len(self.signal_rows))
        for name in names:  # in order of first appearance, NaN where a step did not log it
            values = [row.get(name, nan) for row in self.signal_rows] + pad
            self.signals[name] = np.array([values], dtype=np.float64)


def simulate_runs(
    controller: Controller,
    runs: Sequence[RunSpec],
    timing: Timing,
    *,
    phi: float = math.nan,
    noise: Sequence[FloatArray] | None = None,
    estimator: Estimator | None = None,
    floats: bool | None = None,
    plant_model: PlantModel | None = None,
) -> list[Result]:
    """Simulate ``len(runs)`` closed loops that share ``controller`` (reset here) and ``timing``.

    Parameters
    ----------
    controller
        Any object following :class:`~fuzzysmc.control.base.Controller`.
    runs
        Per-run plant, actuator, disturbance, reference and seed.
    timing
        The shared time grid.
    phi
        The controller's boundary layer (m/s), stored in each Result for the reaching metrics.
    noise
        Pre-drawn held noise samples per run (N); by default drawn from each run's seed.
    estimator
        State estimator (shared, reset here) fed by each run's sensor (an exact sensor at the
        control rate when a run has none); the controller then acts on its ``(z_hat, w_hat)``.
        ``None``: the controller acts on the true state (the paper's study), and no run may have a
        sensor.
    floats
        ``None`` (default): a single run on floats (unless it has a user plant or an estimator
        that takes arrays only), anything else on arrays; ``False``: always on arrays (the parity
        tests compare both paths); ``True``: floats, and a ``ValueError`` when the batch cannot.
    plant_model
        A user plant (:class:`~fuzzysmc.plants.user.PlantModel`) whose acceleration replaces the
        heave model; ``None``: the runs' own plants.

    Returns
    -------
    list of Result
        One per run, in order.
    """
    if not runs:
        return []
    scalar = _on_floats_path(runs, estimator, floats, plant_model)
    b = _Batch(runs, timing, noise, estimator, plant_model, scalar)
    ctrl, refs, array_refs = _reset(controller, estimator, b)
    n_valid, active = _run_periods(b, ctrl, estimator, refs, array_refs)
    b.log.finish()
    if b.scalar:
        n_valid, active = np.array([n_valid]), np.array([active])
    return [
        _result(r, i, int(n_valid[i]), bool(active[i]), b.t_grid, b.log, timing, phi, b.n_runs)
        for i, r in enumerate(runs)
    ]


def _on_floats_path(
    runs: Sequence[RunSpec],
    estimator: Estimator | None,
    floats: bool | None,
    plant_model: PlantModel | None,
) -> bool:
    """Whether the batch runs on floats (``floats`` of :func:`simulate_runs`, checked)."""
    scalar = plant_model is None and _on_floats(runs, estimator)
    if floats is None:
        return scalar
    if floats and not scalar:
        raise ValueError(
            "floats=True needs one run of the heave model (no user plant) and no estimator "
            "that takes arrays only"
        )
    return floats


class _Batch:
    """What stays fixed over a batch's periods: its plant, realism parts (``ext``), held noise,
    command limits, reference table (runs x steps), log and time grid (s)."""

    def __init__(
        self,
        runs: Sequence[RunSpec],
        timing: Timing,
        noise: Sequence[FloatArray] | None,
        estimator: Estimator | None,
        plant_model: PlantModel | None,
        scalar: bool,
    ) -> None:
        self.runs, self.n_runs, self.timing, self.scalar = runs, len(runs), timing, scalar
        self.ext = RealismBatch(runs, timing, with_estimator=estimator is not None)
        if scalar:
            self.ext.use_floats()
        self.xp = FLOATS if scalar else ARRAYS
        self.noise = _Noise(runs, timing, noise)
        if not scalar:
            self.noise.floats = []
        tau = _col([r.actuator.tau for r in runs])
        plants, dists = [r.plant for r in runs], [r.disturbance for r in runs]
        self.plant = (
            HeaveBatch(plants, dists, tau, scalar=scalar)
            if plant_model is None
            else UserHeaveBatch(plant_model, plants, dists, tau)
        )
        self.limit = self.col([r.plant.depth_limit for r in runs])  # m
        self.u_max = self.col([r.actuator.thrust_max for r in runs])  # N
        self.du_max = self.col([r.actuator.rate_max for r in runs]) * timing.dt  # N per period
        # no rate limit and no saturation: the finite command passes min/max unchanged (same bits)
        self.limited = not (
            self.xp.all(self.du_max == math.inf) and self.xp.all(self.u_max == math.inf)
        )
        self.t_grid = np.arange(timing.n_steps, dtype=np.float64) * timing.dt
        self.ref_z, self.ref_v, self.ref_a = (
            np.empty((self.n_runs, timing.n_steps)) for _ in "zva"
        )
        for i, r in enumerate(runs):
            smp = r.reference.sample(self.t_grid)
            self.ref_z[i], self.ref_v[i], self.ref_a[i] = smp.z_d, smp.zd_dot, smp.zd_ddot
        names = list(TRACE_NAMES)
        if estimator is not None:
            names += ESTIMATION_TRACE_NAMES
        if self.ext.any_current:
            names.append("current")
        if self.plant.any_surface:
            names.append("surfaced")
        self.log = _Log(self.n_runs, timing.n_steps, names, scalar)

    def col(self, values: Sequence[float]) -> Any:
        """One value per run: a float for one run on floats, else an array."""
        return float(values[0]) if self.scalar else _col(values)


def _reset(
    controller: Controller, estimator: Estimator | None, b: _Batch
) -> tuple[Any, tuple[Any, Any, Any], list[RefSample] | None]:
    """Reset the controller, then the estimator, for the batch's path: the controller to step, the
    references it takes per period (``z_d``, ``zd_dot``, ``zd_ddot``), and those of a controller on
    arrays in a float loop."""
    ctrl: Any = controller
    array_refs: list[RefSample] | None = None
    if not b.scalar:
        controller.reset(b.n_runs)
        refs = (list(b.ref_z.T), list(b.ref_v.T), list(b.ref_a.T))
    else:
        refs = (b.ref_z[0].tolist(), b.ref_v[0].tolist(), b.ref_a[0].tolist())
        if accepts_floats(controller):
            ctrl.reset(1, floats=True)
        else:
            controller.reset(1)
            ctrl = _OnArrays(controller)
            make = tuple.__new__  # RefSample without its Python __new__
            array_refs = [
                make(RefSample, r) for r in zip(b.ref_z.T, b.ref_v.T, b.ref_a.T, strict=True)
            ]
    if estimator is not None:
        if b.scalar:
            estimator.reset(1, floats=True)  # type: ignore[call-arg]
        else:
            estimator.reset(b.n_runs)
    return ctrl, refs, array_refs


def _run_periods(
    b: _Batch,
    ctrl: Any,
    estimator: Estimator | None,
    refs: tuple[Any, Any, Any],
    array_refs: list[RefSample] | None,
) -> tuple[Any, Any]:
    """The control periods (the steps of ``docs/architecture.md``, "Simulator"); returns each
    run's number of valid samples and whether it is still running (not diverged)."""
    col, xp, plant, log, runs = b.col, b.xp, b.plant, b.log, b.runs
    z = col([r.plant.z0 for r in runs])
    w = col([r.plant.w0 for r in runs])
    ua = col([0.0] * b.n_runs)
    u_prev = col([0.0] * b.n_runs)
    active: Any = True if b.scalar else np.ones(b.n_runs, dtype=bool)
    n_steps = b.timing.n_steps
    n_valid: Any = n_steps if b.scalar else np.full(b.n_runs, n_steps, dtype=np.int64)
    y_meas = col([0.0] * b.n_runs)
    surfaced = col([0.0] * b.n_runs) if plant.any_surface else None
    sample, ext_held, plant_parts = b.noise.sample, b.ext.held, b.ext.any_plant
    sub = b.timing.substeps
    put, thrust = log.put, b.ext.thrust if b.ext.any_thruster else None
    sine, lag, diverged, limit = plant.any_sine, plant.any_lag, xp.diverged, b.limit
    last_noise: Any = None
    with np.errstate(over="ignore", invalid="ignore"):
        make_ref = tuple.__new__  # RefSample(z_d, zd_dot, zd_ddot) without its Python __new__
        steps = zip(b.t_grid.tolist(), *refs, strict=True)
        for k, (t, r_z, r_v, r_a) in enumerate(steps):
            ref = array_refs[k] if array_refs else make_ref(RefSample, (r_z, r_v, r_a))
            u_c, u_s, sig, y_meas = _command(b, ctrl, estimator, k, t, z, w, y_meas, u_prev, ref)
            u_prev = u_s
            u_t = thrust(u_s, k) if thrust else u_s  # produced thrust (dead-band, map, curve)
            j0 = k * sub
            noise0 = sample(j0)
            if plant_parts or noise0 is not last_noise:  # else the last period's held parts
                held0, last_noise = ext_held(j0, t, z, noise0), noise0
                d_t = None if sine else plant.force(t, held0.d)
            if sine:
                d_t = plant.force(t, held0.d)
            u_a = plant.thrust(ua, u_t) if lag else u_t
            put((k, z, w, r_z, r_v, u_c, u_s, u_a, d_t))  # 5. t_k, in the order of TRACE_NAMES
            _log_period(b, k, held0, surfaced, sig)
            z, w, ua, surfaced = _integrate_period(
                b, t, j0, (z, w, ua), u_t, held0, noise0, surfaced
            )
            bad = diverged(z, w, limit, active)  # False when no run diverges
            if bad is not False:  # 6. divergence: the run stops, its later samples stay NaN
                n_valid = xp.where(bad, k + 1, n_valid)
                active = active & xp.not_(bad)
                z, w, ua, u_prev = (xp.where(bad, 0.0, v) for v in (z, w, ua, u_prev))
    return n_valid, active


def _command(
    b: _Batch,
    ctrl: Any,
    estimator: Estimator | None,
    k: int,
    t: float,
    z: Any,
    w: Any,
    y_meas: Any,
    u_prev: Any,
    ref: RefSample,
) -> tuple[Any, Any, dict[str, Any], Any]:
    """Period ``k``'s command (N) as computed and as rate-limited and saturated, the signals, and
    the held sensor reading (m): 2. sensor, 3. estimator, then the controller on its estimates."""
    xp = b.xp
    if estimator is not None:
        reading = b.ext.measure(k, z, y_meas)
        y_meas = reading.y
        if b.ext.any_delay:  # the transport delay (fuzzysmc.plants.sensors)
            reading = b.ext.delayed(k, reading)
        z_in, w_in, est_sig = estimator.update(reading.y, reading.fresh, u_prev)
        b.log.trace("z_meas", k, reading.y)
        b.log.trace("z_hat", k, z_in)
        b.log.trace("w_hat", k, w_in)
        sig = dict(est_sig)
        u_c, ctrl_sig = ctrl.step(t, z_in, w_in, ref)
        sig.update(ctrl_sig)
    else:
        u_c, sig = ctrl.step(t, z, w, ref)
    if type(u_c) is not float:
        u_c = xp.as_float(u_c)
    u_in = u_c  # a non-finite command (user controllers only) reaches the actuator as 0
    if not xp.all_finite(u_c):
        u_in = xp.where(xp.isfinite(u_c), u_c, 0.0)
    u_s = rate_limit_saturate(u_in, u_prev, b.du_max, b.u_max) if b.limited else u_in
    return u_c, u_s, sig, y_meas


def _log_period(b: _Batch, k: int, held: Any, surfaced: Any, sig: dict[str, Any]) -> None:
    """Period ``k``'s current (m/s), surface flag and signals (the traces: ``_Log.put``)."""
    if held.v_c is not None:
        b.log.trace("current", k, held.v_c)
    if surfaced is not None:  # 1 when the surface clamped z during period k - 1
        b.log.trace("surfaced", k, surfaced)
    if b.scalar:
        b.log.signal_rows.append(dict(sig))  # a controller may reuse its dict
    else:
        b.log.signal(k, sig)


def _integrate_period(
    b: _Batch,
    t: float,
    j0: int,
    state: tuple[Any, Any, Any],
    u_t: Any,
    held0: Any,
    noise0: Any,
    surfaced: Any,
) -> tuple[Any, Any, Any, Any]:
    """4. The RK4 sub-steps of the period starting at ``t`` (s), thrust ``u_t`` (N) held: the new
    ``(z, w, ua)`` and the surface flag of the period (``None`` without a surface)."""
    z, w, ua = state
    plant, sub, h, hold = b.plant, b.timing.substeps, b.timing.h, b.noise.hold
    plant_parts = b.ext.any_plant
    if surfaced is None and not plant_parts and hold and (j0 + sub - 1) // hold == j0 // hold:
        z, w, ua = plant.advance(t, h, sub, z, w, ua, u_t, held0)  # held parts: one call
        return z, w, ua, None
    held, noise_j = held0, noise0
    if surfaced is not None:
        surfaced = b.col([0.0] * b.n_runs)
    for i in range(sub):  # the command held
        ts = t + i * h
        if i:
            noise_i = b.noise.sample(j0 + i)
            if noise_i is not noise_j or plant_parts:  # else the same held parts
                held, noise_j = b.ext.held(j0 + i, ts, z, noise_i), noise_i
        z, w, ua = plant.rk4(ts, h, z, w, ua, u_t, held)
        if surfaced is not None:  # the surface: z >= 0 after each sub-step
            z, w, hit = plant.clamp_surface(z, w)
            if hit is not None:
                surfaced = b.xp.where(hit, 1.0, surfaced)
    return z, w, ua, surfaced


def _result(
    r: RunSpec,
    i: int,
    nv: int,
    ok: bool,
    t_grid: FloatArray,
    log: _Log,
    timing: Timing,
    phi: float,
    n_runs: int,
) -> Result:
    """Run ``i``'s Result: its first ``nv`` samples."""
    ref = r.reference
    meta: dict[str, Any] = {"seed": int(r.seed), "n_runs_in_batch": n_runs}
    if r.meta:
        meta.update(r.meta)
    return Result(
        time=t_grid[:nv].copy(),
        traces={
            name: arr[i, :nv].copy()
            for name, arr in log.traces.items()
            if (name != "current" or r.disturbance.current is not None)
            and (name != "surfaced" or r.plant.surface)
        },
        signals={name: arr[i, :nv].copy() for name, arr in log.signals.items()},
        status="ok" if ok else "diverged",
        dt=timing.dt,
        phi=phi,
        ref_scale=ref.scale,
        ref_is_step=ref.is_step,
        z_final=ref.z_final if ref.is_step else math.nan,
        z_start=ref.z_start if ref.is_step else math.nan,
        meta=meta,
    )
