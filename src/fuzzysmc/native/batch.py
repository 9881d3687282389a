"""Running the C runtime: whole batches of closed loops, FIS evaluation, controller replay.

:func:`run_batch` simulates ``len(runs)`` independent closed loops with one controller in one
foreign call per thread (cffi releases the GIL during the call, and ``fsmc_sim_batch`` is
re-entrant, so several threads run disjoint chunks of the runs concurrently).

Layouts
-------
``runs``: a numpy structured array of :attr:`CLib.run_dtype <fuzzysmc.native.CLib>`, one element
per run, nested like ``fsmc_sim_run_t`` (``plant``, ``actuator``, ``dist``, ``ref``, ``z0``, ``w0``,
``depth_limit``, ``hold_steps``, the sensor fields, ``deadband``, ``drop_substep``, ...); the noise
and realism counts and pointers are filled by :func:`run_batch` from its ``noise`` and
``realism`` arguments. Results are ``(n_runs, n_out)`` arrays per signal (:attr:`CLib.signals`),
a ``metrics`` structured array (:attr:`CLib.metrics_dtype`), ``status`` and ``n_valid``.
"""

from __future__ import annotations

import threading
from collections.abc import Mapping, Sequence
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from .loader import CLib, load_library
from .structs import ControllerConfig, fis_struct

__all__ = [
    "Batch",
    "Mode",
    "REALISM_KEYS",
    "controller_replay",
    "fis_eval",
    "make_runs",
    "run_batch",
]

Mode = Literal["full", "decimated", "metrics"]
FloatArray = npt.NDArray[np.floating[Any]]

_CURVE_KEYS = ("curve_cmd", "curve_volt", "curve_thrust")  # run.curve.cmd, .volt, .thrust
REALISM_KEYS = frozenset(
    {
        "sensor_noise",
        "map_x",
        "map_y",
        "wave_amp",
        "wave_omega",
        "wave_k",
        "wave_phase",
        "current",
        *_CURVE_KEYS,
    }
)
"""Per-run arrays of the realism extensions (pointer fields of ``fsmc_sim_run_t``)."""

_COUNTS = (  # count field of fsmc_sim_run_t -> the pointer fields it counts
    ("n_sensor_noise", ("sensor_noise",)),
    ("n_map", ("map_x", "map_y")),
    ("n_waves", ("wave_amp", "wave_omega", "wave_k", "wave_phase")),
    ("n_current", ("current",)),
)
_FILLED_HERE = frozenset({"noise", "n_noise", "curve", *(c for c, _ in _COUNTS)}) | (
    REALISM_KEYS - set(_CURVE_KEYS)
)


def make_runs(n_runs: int, lib: CLib | None = None) -> np.ndarray[Any, np.dtype[np.void]]:
    """``n_runs`` runs with neutral defaults; the caller sets at least ``plant.mass``,
    ``plant.damping`` and the reference.

    Defaults: no actuator limits (``+inf``) and no lag, no disturbance, a step reference at
    ``t = 0`` from 0 m (``ref.z_final`` NaN: must be set), initial state at rest at 0 m,
    ``depth_limit = +inf``, ``hold_steps = 1``; every realism extension off (an exact sensor at
    the control rate, no dead-band, map, waves, current or payload drop: ``drop_substep = -1``).
    ``plant.mass`` and ``plant.damping`` are NaN.
    """
    clib = lib if lib is not None else load_library()
    runs = np.zeros(n_runs, dtype=clib.run_dtype)
    nan = np.nan
    runs["plant"]["mass"] = nan
    runs["plant"]["damping"] = nan
    runs["plant"]["mass_period"] = 1.0
    runs["plant"]["damping_period"] = 1.0
    runs["actuator"]["rate_max"] = np.inf
    runs["actuator"]["thrust_max"] = np.inf
    runs["dist"]["period"] = 1.0
    runs["ref"]["kind"] = clib.enums["fsmc_ref_kind_t"]["step"]
    runs["ref"]["z_final"] = nan
    runs["ref"]["tau"] = 1.0
    runs["ref"]["period"] = 1.0
    runs["depth_limit"] = np.inf
    runs["hold_steps"] = 1
    runs["sensor_decimation"] = 1
    runs["current_hold"] = 1
    runs["drop_substep"] = -1
    runs["curve_count"] = 1.0
    runs["curve_v_alloc"] = nan
    return runs


def _real(a: npt.ArrayLike, dtype: np.dtype[Any]) -> FloatArray:
    return np.ascontiguousarray(a, dtype=dtype).reshape(-1)


def _attach(
    clib: CLib,
    c_runs: np.ndarray[Any, np.dtype[np.void]],
    noise: Sequence[npt.ArrayLike | None] | None,
    realism: Sequence[Mapping[str, npt.ArrayLike] | None] | None,
    need: int,
) -> list[FloatArray]:
    """Point the runs at their noise and realism arrays; returns the arrays (keep them alive)."""
    n_runs = c_runs.shape[0]
    real = clib.real_dtype
    held: list[FloatArray] = []
    if realism is not None:
        if len(realism) != n_runs:
            raise ValueError(f"realism: {len(realism)} entries for {n_runs} runs")
        for r, parts in enumerate(realism):
            if not parts:
                continue
            unknown = set(parts) - REALISM_KEYS
            if unknown:
                raise ValueError(f"realism[{r}]: unknown keys {sorted(unknown)}")
            sizes: dict[str, int] = {}
            for key, values in parts.items():
                a = _real(values, real)
                held.append(a)
                where = c_runs["curve"][key[6:]] if key in _CURVE_KEYS else c_runs[key]
                where[r] = a.ctypes.data if a.shape[0] > 0 else 0
                sizes[key] = int(a.shape[0])
            if any(k in sizes for k in _CURVE_KEYS):
                n_c, n_v = sizes.get("curve_cmd", 0), sizes.get("curve_volt", 0)
                if n_c < 2 or n_v < 1 or sizes.get("curve_thrust", 0) != n_c * n_v:
                    raise ValueError(
                        f"realism[{r}]: curve_cmd (>= 2), curve_volt (>= 1) and curve_thrust "
                        "(their product) go together"
                    )
                c_runs["curve"]["n_cmd"][r] = n_c
                c_runs["curve"]["n_volt"][r] = n_v
            for count, keys in _COUNTS:
                given = [k for k in keys if k in sizes]
                if not given:
                    continue
                lens = {sizes[k] for k in given}
                if len(lens) != 1 or len(given) != len(keys):
                    raise ValueError(
                        f"realism[{r}]: {', '.join(keys)} must be given together with equal lengths"
                    )
                c_runs[count][r] = lens.pop()
    if noise is not None:
        if len(noise) != n_runs:
            raise ValueError(f"noise: {len(noise)} arrays for {n_runs} runs")
        for r, arr in enumerate(noise):
            if arr is None:
                continue
            a = _real(arr, real)
            hold = int(c_runs["hold_steps"][r])
            reads = (need - 1) // hold + 1 if hold >= 1 else 0
            if a.shape[0] < reads:
                raise ValueError(f"noise[{r}]: {a.shape[0]} samples, the run reads {reads}")
            held.append(a)
            c_runs["noise"][r] = a.ctypes.data
            c_runs["n_noise"][r] = a.shape[0]
    return held


def _chunks(n: int, k: int) -> list[tuple[int, int]]:
    k = min(k, n) if n > 0 else 1
    bounds = [n * i // k for i in range(k + 1)]
    return [(bounds[i], bounds[i + 1]) for i in range(k)]


class Batch:
    """A batch ready to run: the controller struct, the runs with their noise and realism
    arrays attached, and the time grid. Built once, :meth:`run` any number of times (each run
    starts from the initial state; the results are the same every time).

    The arguments are those of :func:`run_batch`.
    """

    def __init__(
        self,
        controller: Mapping[str, object] | ControllerConfig,
        runs: np.ndarray[Any, np.dtype[np.void]],
        noise: Sequence[npt.ArrayLike | None] | None,
        n_steps: int,
        dt: float,
        substeps: int = 1,
        *,
        lib: CLib | None = None,
        estimator: Mapping[str, object] | None = None,
        realism: Sequence[Mapping[str, npt.ArrayLike] | None] | None = None,
    ) -> None:
        if isinstance(controller, ControllerConfig):
            clib = controller.clib
        else:
            clib = lib if lib is not None else load_library()
        if runs.dtype != clib.run_dtype:
            raise TypeError("runs: expected a structured array of the library's run_dtype")
        if runs.ndim != 1:
            raise ValueError("runs must be one-dimensional")
        n_steps, substeps = int(n_steps), int(substeps)
        if n_steps < 1 or substeps < 1 or not dt > 0.0:
            raise ValueError("need n_steps >= 1, substeps >= 1 and dt > 0")
        if isinstance(controller, ControllerConfig):
            ctrl = controller
        else:
            ctrl = ControllerConfig(clib, controller, float(dt))
            ctrl.set_estimator(estimator, float(dt))
        self.clib = clib
        self.controller = ctrl
        self.n_runs = int(runs.shape[0])
        self.n_steps, self.dt, self.substeps = n_steps, float(dt), substeps
        self.runs = runs.copy()
        for name in _FILLED_HERE:
            self.runs[name] = 0
        self._held = _attach(clib, self.runs, noise, realism, n_steps * substeps)
        self._runs_p = clib.ffi.from_buffer("fsmc_sim_run_t[]", self.runs)
        # (decimate, kept signals) -> (fsmc_sim_cfg_t, trace slots, sample times): read-only
        self._grids: dict[tuple[int, tuple[str, ...]], tuple[Any, list[tuple[int, int]], Any]] = {}
        status = clib.enums["fsmc_status_t"]
        self._ok, self._err_config = status["ok"], status["err_config"]
        self._invalid = clib.enums["fsmc_run_status_t"]["invalid"]
        self._signal_index = {name: j for j, name in enumerate(clib.signals)}

    def _grid(
        self, decimate: int, keep: tuple[str, ...], n_out: int
    ) -> tuple[Any, list[tuple[int, int]], Any]:
        index = self._signal_index
        bad = [s for s in keep if s not in index]
        if bad:
            raise ValueError(
                f"signals: unknown names {bad} (expected a subset of {self.clib.signals})"
            )
        sim = self.clib.ffi.new(
            "fsmc_sim_cfg_t *",
            {
                "n_steps": self.n_steps,
                "dt": self.dt,
                "substeps": self.substeps,
                "decimate": decimate,
            },
        )
        slots = [(index[name], j * self.n_runs * n_out) for j, name in enumerate(keep)]
        real = self.clib.real_dtype
        steps = np.arange(0, self.n_steps, decimate, dtype=np.int64)
        return sim, slots, steps.astype(real) * real.type(self.dt)

    def run(
        self,
        mode: Mode = "full",
        decimate: int = 1,
        *,
        signals: Sequence[str] | None = None,
        n_threads: int = 1,
    ) -> dict[str, np.ndarray[Any, np.dtype[Any]]]:
        """Simulate the batch; ``mode``, ``decimate``, ``signals`` and ``n_threads`` as in
        :func:`run_batch`."""
        clib, ffi = self.clib, self.clib.ffi
        real = clib.real_dtype
        if mode not in ("full", "decimated", "metrics"):
            raise ValueError(f"mode must be 'full', 'decimated' or 'metrics', not {mode!r}")
        decimate = int(decimate) if mode == "decimated" else 1
        if decimate < 1:
            raise ValueError("need decimate >= 1")
        keep = () if mode == "metrics" else (clib.signals if signals is None else tuple(signals))
        n_runs, n_steps = self.n_runs, self.n_steps
        n_out = (n_steps + decimate - 1) // decimate
        grid = self._grids.get((decimate, keep))
        if grid is None:
            grid = self._grid(decimate, keep, n_out)
            self._grids[(decimate, keep)] = grid
        sim, slots, times = grid
        # one block for every kept trace: one buffer, the trace pointers by offset
        block = np.empty((len(keep), n_runs, n_out), dtype=real)
        result: dict[str, np.ndarray[Any, np.dtype[Any]]] = {
            name: block[j] for j, name in enumerate(keep)
        }
        metrics = np.empty(n_runs, dtype=clib.metrics_dtype)
        status = np.zeros(n_runs, dtype=np.int32)
        n_valid = np.zeros(n_runs, dtype=np.int64)
        trace0: Any = ffi.from_buffer("fsmc_real_t[]", block) if keep else ffi.NULL
        p_metrics = ffi.from_buffer("fsmc_sim_metrics_t[]", metrics)
        p_status = ffi.from_buffer("int32_t[]", status)
        p_valid = ffi.from_buffer("int64_t[]", n_valid)
        cfg, runs_p, batch_fn = self.controller.cfg, self._runs_p, clib.lib.fsmc_sim_batch

        def call(r0: int, r1: int) -> int:
            out = ffi.new("fsmc_sim_out_t *")
            trace = out.trace
            first = r0 * n_out
            for sig, offset in slots:
                trace[sig] = trace0 + (offset + first)
            out.metrics = p_metrics + r0
            out.status = p_status + r0
            out.n_valid = p_valid + r0
            return int(batch_fn(cfg, sim, runs_p + r0, r1 - r0, out))

        if n_threads <= 1 or n_runs <= 1:
            codes = [call(0, n_runs)]
        else:
            chunks = _chunks(n_runs, int(n_threads))
            codes = [0] * len(chunks)

            def work(i: int) -> None:
                codes[i] = call(*chunks[i])

            threads = [threading.Thread(target=work, args=(i,)) for i in range(len(chunks))]
            for th in threads:
                th.start()
            for th in threads:
                th.join()
        for c in codes:
            if c == self._err_config:
                invalid = np.flatnonzero(status == self._invalid).tolist()
                if invalid:
                    raise ValueError(
                        f"runs {invalid} rejected by fsmc_sim_run_check: check plant.mass > 0, "
                        "plant.damping >= 0, the reference fields, actuator limits >= 0, "
                        "hold_steps >= 1, the noise lengths and the realism arrays"
                    )
                raise ValueError("controller or estimator rejected by the C runtime (fsmc_*_init)")
            if c != self._ok:
                raise RuntimeError(f"fsmc_sim_batch failed: {clib.status_text(c)}")
        if mode != "metrics":
            result["t"] = times.copy()
        result["metrics"] = metrics
        result["status"] = status
        result["n_valid"] = n_valid
        return result


def run_batch(
    controller: Mapping[str, object] | ControllerConfig,
    runs: np.ndarray[Any, np.dtype[np.void]],
    noise: Sequence[npt.ArrayLike | None] | None,
    n_steps: int,
    dt: float,
    substeps: int = 1,
    mode: Mode = "full",
    decimate: int = 1,
    *,
    signals: Sequence[str] | None = None,
    n_threads: int = 1,
    lib: CLib | None = None,
    estimator: Mapping[str, object] | None = None,
    realism: Sequence[Mapping[str, npt.ArrayLike] | None] | None = None,
) -> dict[str, np.ndarray[Any, np.dtype[Any]]]:
    """Simulate ``len(runs)`` independent closed loops with one controller, in C.

    Parameters
    ----------
    controller
        A :class:`~fuzzysmc.native.ControllerConfig` built once (its estimator already set;
        ``estimator`` is then ignored), or a mapping of plain numbers and FIS descriptions:
        ``kind`` (an enumerator of ``fsmc_ctrl_kind_t``: ``"smc"`` default, ``"pid"``, ...), the
        fields of that kind's configuration struct by their C names (SMC: ``sigma``, ``lam``
        [1/s], ``phi`` [m/s], ``k`` [N], ``m_hat`` [kg], ``c_hat`` [kg/m], ``d_hat`` [N],
        ``switching``, ``gating``, ``slope``, ``intercept``, ``gain`` as FIS-like objects or
        None; PID: ``kp``, ``ki``, ``kd``, ``u_limit``; ...), the omitted ones taking
        :data:`~fuzzysmc.native.CONTROLLER_DEFAULTS`, and ``phi``; see
        :class:`~fuzzysmc.native.ControllerConfig`. Unknown keys raise ``ValueError``.
    runs
        Structured array of :attr:`CLib.run_dtype` (see :func:`make_runs`); not modified.
    noise
        One pre-drawn noise array [N] (or None) per run, each of at least
        ``(n_steps * substeps - 1) // hold_steps + 1`` samples; None = no noise at all.
    n_steps, dt, substeps
        Control steps, control period [s], RK4 steps per period.
    mode
        ``"full"``: every sample of every signal; ``"decimated"``: samples ``0, M, 2M, ...``
        with ``M = decimate``; ``"metrics"``: no traces. Metrics are always returned (they are
        accumulated online and equal the metrics of the full trace).
    signals
        Subset of :attr:`CLib.signals` to keep in the traces (default: all).
    n_threads
        Split the runs into this many contiguous chunks simulated concurrently.
    estimator
        The batch's estimator (``fsmc_est_cfg_t``): ``kind`` (``"none"`` default,
        ``"difference"``, ``"levant"``, ``"kalman"``, ``"model"``) and the parameters
        :attr:`CLib.est_params` (``noise_std`` is sqrt R in m). With an estimator every run's
        sensor (``sensor_decimation``, ``sensor_bias``, ``sensor_q``, ``sensor_noise``) feeds it.
    realism
        Per run (or None) a mapping of the pre-computed arrays of the realism extensions
        (:data:`REALISM_KEYS`): ``sensor_noise`` (m, one per sample), ``map_x``/``map_y``
        (thrust map breakpoints, N), ``wave_amp``/``wave_omega``/``wave_k``/``wave_phase``,
        ``current`` (m/s, one per ``current_hold`` sub-steps), ``curve_cmd``/``curve_volt``/
        ``curve_thrust`` (a thruster curve's grid, ``fsmc_curve_t``; the run's ``curve_count``,
        ``curve_v0``, ``curve_v1``, ``curve_v_alloc`` and ``curve_blend`` set by the caller).

    Returns
    -------
    dict
        ``<signal>``: ``(n_runs, n_out)`` arrays (NaN after divergence), ``t``: ``(n_out,)``
        sample times [s] (not in ``"metrics"`` mode), ``metrics``, ``status`` (int32,
        ``fsmc_run_status_t``), ``n_valid`` (int64).
    """
    if mode not in ("full", "decimated", "metrics"):
        raise ValueError(f"mode must be 'full', 'decimated' or 'metrics', not {mode!r}")
    batch = Batch(
        controller,
        runs,
        noise,
        n_steps,
        dt,
        substeps,
        lib=lib,
        estimator=estimator,
        realism=realism,
    )
    return batch.run(mode, decimate, signals=signals, n_threads=n_threads)


def fis_eval(fis: object, x: npt.ArrayLike, *, lib: CLib | None = None) -> FloatArray:
    """Evaluate a FIS in C at the rows of ``x`` (shape ``(n, n_inputs)``, or ``(n,)`` for one
    input); returns ``(n,)`` values."""
    clib = lib if lib is not None else load_library()
    s = fis_struct(clib, fis, "fis")
    xs = np.ascontiguousarray(x, dtype=clib.real_dtype)
    n_in = int(s.n_inputs)
    if xs.ndim == 1 and n_in == 1:
        xs = xs.reshape(-1, 1)
    if xs.ndim != 2 or xs.shape[1] != n_in:
        raise ValueError(f"x: expected shape (n, {n_in}), got {xs.shape}")
    y = np.empty(xs.shape[0], dtype=clib.real_dtype)
    ffi = clib.ffi
    code = clib.lib.fsmc_fis_eval_many(
        s,
        xs.shape[0],
        ffi.cast("fsmc_real_t *", xs.ctypes.data),
        ffi.cast("fsmc_real_t *", y.ctypes.data),
    )
    if code != clib.enums["fsmc_status_t"]["ok"]:
        raise RuntimeError(f"fsmc_fis_eval_many failed: {clib.status_text(code)}")
    return y


def controller_replay(
    controller: Mapping[str, object],
    inputs: npt.ArrayLike,
    *,
    dt: float = 1.0,
    lib: CLib | None = None,
) -> tuple[dict[str, FloatArray], np.ndarray[Any, np.dtype[np.int32]]]:
    """Step one fresh C controller through the rows ``(t, z, w, z_d, zd_dot, zd_ddot)`` of
    ``inputs`` (open loop; ``dt`` is the period of the discrete-time controllers). Returns the
    columns :attr:`CLib.replay_columns` and each step's ``fsmc_status_t``."""
    clib = lib if lib is not None else load_library()
    a = np.ascontiguousarray(inputs, dtype=clib.real_dtype)
    if a.ndim != 2 or a.shape[1] != 6:
        raise ValueError(f"inputs: expected shape (n, 6), got {a.shape}")
    ctrl = ControllerConfig(clib, controller, float(dt))
    cols = clib.replay_columns
    out = np.empty((a.shape[0], len(cols)), dtype=clib.real_dtype)
    st = np.empty(a.shape[0], dtype=np.int32)
    ffi = clib.ffi
    code = clib.lib.fsmc_sim_ctrl_replay(
        ctrl.cfg,
        a.shape[0],
        ffi.cast("fsmc_real_t *", a.ctypes.data),
        ffi.cast("fsmc_real_t *", out.ctypes.data),
        ffi.cast("int32_t *", st.ctypes.data),
    )
    status = clib.enums["fsmc_status_t"]
    if code == status["err_config"]:
        raise ValueError("controller rejected by the C runtime (fsmc_*_init)")
    if code != status["ok"]:
        raise RuntimeError(f"fsmc_sim_ctrl_replay failed: {clib.status_text(code)}")
    return {name: out[:, j].copy() for j, name in enumerate(cols)}, st
