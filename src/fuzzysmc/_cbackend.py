"""Low-level ctypes wrapper of the C runtime (``runtime/``, library ``fsmc_sim_shared``).

This module is self-contained: at run time it imports only :mod:`ctypes`, :mod:`os`,
:mod:`pathlib` and numpy (``subprocess`` is imported inside :func:`build_library`, ``threading``
inside :func:`run_batch` when ``n_threads > 1``). It mirrors the plain C structs of
``fsmc/fis.h``, ``fsmc/smc.h``, ``fsmc/pid.h`` and ``fsmc/sim.h`` with ctypes Structures and numpy
structured dtypes, checks them against the library's own ``fsmc_sim_abi`` description, and runs
whole batches of closed loops in one foreign call (the GIL is released during the call, and the C
entry point is re-entrant, so several threads may run disjoint batches concurrently).

The library is found, in this order, at ``$FUZZYSMC_CLIB``, next to this module, or in
``fuzzysmc/_lib/``; :func:`build_library` builds it with CMake.

Layouts
-------
``runs``: a numpy structured array of :func:`run_dtype` (``RUN_DTYPE`` for a double build), one
element per run, nested like ``fsmc_sim_run_t``::

    plant    (mass, damping, mass_amp, mass_period, damping_amp, damping_period)
    actuator (rate_max, thrust_max, tau)
    dist     (bias, amplitude, period, phase)
    ref      (kind, z_start, z_final, t_step, tau, offset, amplitude, period, phase)
    z0, w0, depth_limit, hold_steps, n_noise, noise,
    sensor_decimation, sensor_bias, sensor_q, n_sensor_noise, sensor_noise,
    deadband, n_map, map_x, map_y, n_waves, wave_amp, wave_omega, wave_k, wave_phase,
    current_hold, n_current, current, drop_substep, drop_mass, drop_force

(the counts and pointers are filled by :func:`run_batch` from its ``noise`` and ``realism``
arguments; the estimator is a batch-level argument of :func:`run_batch`).
Results are returned as ``(n_runs, n_out)`` float arrays per signal (:data:`SIGNALS`), a
``metrics`` structured array of :func:`metrics_dtype`, ``status`` (0 ok, 1 diverged) and
``n_valid``.
"""

from __future__ import annotations

import ctypes
import os
from pathlib import Path

import numpy as np

TYPE_CHECKING = False
if TYPE_CHECKING:  # typing-only imports: nothing here is imported at run time
    from collections.abc import Mapping, Sequence
    from typing import Any, Literal, Protocol

    import numpy.typing as npt

    FloatArray = npt.NDArray[np.floating[Any]]
    Mode = Literal["full", "decimated", "metrics"]

    class FisLike(Protocol):
        """Attributes read from a FIS description (any object providing them works)."""

        @property
        def lo(self) -> npt.ArrayLike: ...  # (n_inputs,) universe lower bounds
        @property
        def hi(self) -> npt.ArrayLike: ...  # (n_inputs,) universe upper bounds
        @property
        def mf(self) -> npt.ArrayLike: ...  # (n_inputs, max_terms, 4): a, b, c, d
        @property
        def mf_open(self) -> npt.ArrayLike: ...  # (n_inputs, max_terms, 2): open_left/right
        @property
        def n_terms(self) -> npt.ArrayLike: ...  # (n_inputs,)
        @property
        def rules(self) -> npt.ArrayLike: ...  # (n_rules, n_inputs) term indices, -1 = any
        @property
        def rule_out(self) -> npt.ArrayLike: ...  # (n_rules,) output singleton index
        @property
        def singletons(self) -> npt.ArrayLike: ...  # (n_out,)
        @property
        def default(self) -> float: ...  # output when no rule fires
        @property
        def conjunction(self) -> int | str: ...  # 0 "min", 1 "product"
        @property
        def defuzzifier(self) -> int | str: ...  # 0 "weighted_average", 1 "max_aggregation"


__all__ = [
    "ABI_VERSION",
    "CBackendUnavailable",
    "CLib",
    "METRIC_STATUS",
    "RUN_DTYPE",
    "SIGNALS",
    "build_library",
    "controller_replay",
    "fis_eval",
    "find_library",
    "load_library",
    "make_runs",
    "metrics_dtype",
    "run_batch",
    "run_dtype",
]

ABI_VERSION = 2
"""``FSMC_SIM_ABI_VERSION`` of the C headers this wrapper mirrors."""

MAX_INPUTS = 4  # FSMC_FIS_MAX_INPUTS
MAX_TERMS = 8  # FSMC_FIS_MAX_TERMS
MAX_RULES = 64  # FSMC_FIS_MAX_RULES

SIGNALS: tuple[str, ...] = (
    "z",
    "w",
    "z_d",
    "zd_dot",
    "u_c",
    "u_s",
    "u_a",
    "d",
    "s",
    "s_nom",
    "lam",
    "gamma",
    "k",
    "u_eq",
    "u_sw",
    "z_meas",
    "z_hat",
    "w_hat",
    "est_innovation",
    "est_nis",
    "est_x2",
    "est_w_std",
    "current",
    "v",
    "integral",
    "w_d",
    "u_ff",
    "nonfinite",
)
"""Logged signals in the order of ``fsmc_signal_t`` (units: m, m/s, N, 1/s). The estimator
signals (``z_meas`` .. ``est_w_std``) are NaN unless the batch has an estimator, ``current`` is NaN
for runs without one, and the controller signals are NaN where the kind has no such signal."""

METRIC_NAMES: tuple[str, ...] = (
    "t_reach",
    "t_reach_nominal",
    "t_band",
    "t_settle",
    "overshoot_pct",
    "iae",
    "ise",
    "itae",
    "rms_after_reach",
    "max_error_after_reach",
    "effort",
    "chattering",
    "u_peak",
    "w_peak",
)
METRIC_STATUS: tuple[str, ...] = ("ok", "never_reached", "diverged")
"""Names of the values of the ``status`` field of the metrics."""

REPLAY_COLUMNS: tuple[str, ...] = ("u", "s", "s_nom", "lam", "gamma", "k", "u_eq", "u_sw")

_SWITCHING = {"sat": 0, "sign": 1, "tanh": 2}
_GATING = {"current": 0, "initial": 1, "always": 2}
_CONJUNCTION = {"min": 0, "product": 1}
_DEFUZZIFIER = {"weighted_average": 0, "max_aggregation": 1}
_REF_KIND = {"step": 0, "smooth_step": 1, "sine": 2}
_CTRL_KIND = {"smc": 0, "pid": 1, "super_twisting": 2, "integral_smc": 3, "cascaded": 4}
_EST_KIND = {"none": 0, "difference": 1, "levant": 2, "kalman": 3, "model": 4}
_ISMC_INIT = {"zero_surface": 0, "zero": 1}
# Real-valued fields of fsmc_est_cfg_t after ``dt``, in struct order (the estimator's parameters).
_EST_PARAMS: tuple[str, ...] = (
    "lipschitz",
    "lambda0",
    "lambda1",
    "jerk_psd",
    "accel_psd",
    "bias_psd",
    "noise_std",
    "init_std_w",
    "init_std_x2",
    "m_hat",
    "c_hat",
    "d_hat",
)
_EST_KEYS = frozenset({"kind", *_EST_PARAMS})
_REALISM_KEYS = frozenset(
    {"sensor_noise", "map_x", "map_y", "wave_amp", "wave_omega", "wave_k", "wave_phase", "current"}
)
_CTRL_KEYS = frozenset(
    {
        "kind",
        "sigma",
        "lam0",
        "phi",
        "k0",
        "m_hat",
        "c_hat",
        "d_hat",
        "switching",
        "gating",
        "slope",
        "intercept",
        "gain",
        "kp",
        "ki",
        "kd",
        "u_limit",
        "lam",
        "k1",
        "k2",
        "initial",
        "kp_depth",
        "kp_rate",
        "ki_rate",
        "rate_max",
        "feedforward",
    }
)

_LIB_NAMES = ("libfsmc_sim_shared.so", "libfsmc_sim_shared.dylib", "fsmc_sim_shared.dll")

_FSMC_OK = 0
_FSMC_ERR_CONFIG = 2
_STATUS_TEXT = {1: "NULL pointer", 2: "invalid configuration", 3: "non-finite input", 4: "size"}


class CBackendUnavailable(RuntimeError):
    """The C runtime's shared library cannot be found, loaded, or does not match this wrapper."""


# --------------------------------------------------------------------------- struct mirrors


def _struct(name: str, fields: list[tuple[str, object]]) -> type[ctypes.Structure]:
    return type(name, (ctypes.Structure,), {"_fields_": fields})


class _Types:
    """ctypes mirrors of the C structs for one ``fsmc_real_t`` (double or float)."""

    def __init__(self, real: type[ctypes.c_double] | type[ctypes.c_float]) -> None:
        r = real
        i32 = ctypes.c_int32
        i64 = ctypes.c_int64
        i8 = ctypes.c_int8
        self.real = r
        self.np_real: type[np.floating[Any]] = np.float64 if ctypes.sizeof(r) == 8 else np.float32
        self.mf = _struct(
            "fsmc_mf_t",
            [("a", r), ("b", r), ("c", r), ("d", r), ("open_left", i32), ("open_right", i32)],
        )
        self.fis = _struct(
            "fsmc_fis_t",
            [
                ("n_inputs", i32),
                ("n_rules", i32),
                ("n_out", i32),
                ("conjunction", i32),
                ("defuzzifier", i32),
                ("n_terms", i32 * MAX_INPUTS),
                ("lo", r * MAX_INPUTS),
                ("hi", r * MAX_INPUTS),
                ("mf", (self.mf * MAX_TERMS) * MAX_INPUTS),
                ("singletons", r * MAX_TERMS),
                ("default_value", r),
                ("rules", (i8 * MAX_INPUTS) * MAX_RULES),
                ("rule_out", i8 * MAX_RULES),
            ],
        )
        fis_p = ctypes.POINTER(self.fis)
        self.fis_p = fis_p
        self.smc_cfg = _struct(
            "fsmc_smc_cfg_t",
            [
                ("sigma", r),
                ("lam0", r),
                ("phi", r),
                ("k0", r),
                ("m_hat", r),
                ("c_hat", r),
                ("d_hat", r),
                ("switching", i32),
                ("gating", i32),
                ("slope", fis_p),
                ("intercept", fis_p),
                ("gain", fis_p),
            ],
        )
        self.pid_cfg = _struct(
            "fsmc_pid_cfg_t", [("kp", r), ("ki", r), ("kd", r), ("u_limit", r), ("dt", r)]
        )
        self.stsmc_cfg = _struct(
            "fsmc_stsmc_cfg_t",
            [(n, r) for n in ("sigma", "lam", "k1", "k2", "m_hat", "c_hat", "d_hat", "dt")],
        )
        self.ismc_cfg = _struct(
            "fsmc_ismc_cfg_t",
            [(n, r) for n in ("sigma", "lam", "k", "phi", "m_hat", "c_hat", "d_hat", "dt")]
            + [("switching", i32), ("initial", i32)],
        )
        self.cascade_cfg = _struct(
            "fsmc_cascade_cfg_t",
            [
                (n, r)
                for n in (
                    "kp_depth",
                    "kp_rate",
                    "ki_rate",
                    "rate_max",
                    "u_limit",
                    "lam",
                    "m_hat",
                    "c_hat",
                    "d_hat",
                    "dt",
                )
            ]
            + [("feedforward", i32)],
        )
        self.est_cfg = _struct(
            "fsmc_est_cfg_t",
            [("kind", i32)] + [(n, r) for n in ("dt", *_EST_PARAMS)],
        )
        self.ctrl_cfg = _struct(
            "fsmc_sim_ctrl_cfg_t",
            [
                ("kind", i32),
                ("smc", self.smc_cfg),
                ("pid", self.pid_cfg),
                ("stsmc", self.stsmc_cfg),
                ("ismc", self.ismc_cfg),
                ("cascade", self.cascade_cfg),
                ("phi", r),
                ("est", self.est_cfg),
            ],
        )
        self.sim_cfg = _struct(
            "fsmc_sim_cfg_t",
            [("n_steps", i64), ("dt", r), ("substeps", i32), ("decimate", i32)],
        )
        self.plant = _struct(
            "fsmc_plant_t",
            [
                ("mass", r),
                ("damping", r),
                ("mass_amp", r),
                ("mass_period", r),
                ("damping_amp", r),
                ("damping_period", r),
            ],
        )
        self.actuator = _struct(
            "fsmc_actuator_cfg_t", [("rate_max", r), ("thrust_max", r), ("tau", r)]
        )
        self.dist = _struct(
            "fsmc_dist_t", [("bias", r), ("amplitude", r), ("period", r), ("phase", r)]
        )
        self.ref = _struct(
            "fsmc_ref_t",
            [
                ("kind", i32),
                ("z_start", r),
                ("z_final", r),
                ("t_step", r),
                ("tau", r),
                ("offset", r),
                ("amplitude", r),
                ("period", r),
                ("phase", r),
            ],
        )
        self.run = _struct(
            "fsmc_sim_run_t",
            [
                ("plant", self.plant),
                ("actuator", self.actuator),
                ("dist", self.dist),
                ("ref", self.ref),
                ("z0", r),
                ("w0", r),
                ("depth_limit", r),
                ("hold_steps", i64),
                ("n_noise", i64),
                ("noise", ctypes.c_void_p),
                ("sensor_decimation", i64),
                ("sensor_bias", r),
                ("sensor_q", r),
                ("n_sensor_noise", i64),
                ("sensor_noise", ctypes.c_void_p),
                ("deadband", r),
                ("n_map", i64),
                ("map_x", ctypes.c_void_p),
                ("map_y", ctypes.c_void_p),
                ("n_waves", i64),
                ("wave_amp", ctypes.c_void_p),
                ("wave_omega", ctypes.c_void_p),
                ("wave_k", ctypes.c_void_p),
                ("wave_phase", ctypes.c_void_p),
                ("current_hold", i64),
                ("n_current", i64),
                ("current", ctypes.c_void_p),
                ("drop_substep", i64),
                ("drop_mass", r),
                ("drop_force", r),
            ],
        )
        self.metrics = _struct(
            "fsmc_sim_metrics_t", [(n, r) for n in METRIC_NAMES] + [("status", i32)]
        )
        self.out = _struct(
            "fsmc_sim_out_t",
            [
                ("trace", ctypes.c_void_p * len(SIGNALS)),
                ("metrics", ctypes.c_void_p),
                ("status", ctypes.c_void_p),
                ("n_valid", ctypes.c_void_p),
            ],
        )
        self.abi = _struct(
            "fsmc_sim_abi_t",
            [
                (n, i32)
                for n in (
                    "abi_version",
                    "real_size",
                    "max_inputs",
                    "max_terms",
                    "max_rules",
                    "n_signals",
                    "sizeof_fis",
                    "sizeof_smc_cfg",
                    "sizeof_pid_cfg",
                    "sizeof_ctrl_cfg",
                    "sizeof_sim_cfg",
                    "sizeof_run",
                    "sizeof_out",
                    "sizeof_metrics",
                    "sizeof_est_cfg",
                    "sizeof_stsmc_cfg",
                    "sizeof_ismc_cfg",
                    "sizeof_cascade_cfg",
                )
            ],
        )
        self.run_dtype = _dtype_of(self.run)
        self.metrics_dtype = _dtype_of(self.metrics)


def _dtype_of(struct: type[ctypes.Structure]) -> np.dtype[np.void]:
    """numpy dtype with the exact field offsets and itemsize of a ctypes Structure."""
    names: list[str] = []
    formats: list[object] = []
    offsets: list[int] = []
    for field in struct._fields_:
        name, ctype = field[0], field[1]
        names.append(name)
        offsets.append(getattr(struct, name).offset)
        if isinstance(ctype, type) and issubclass(ctype, ctypes.Structure):
            formats.append(_dtype_of(ctype))
        elif ctype is ctypes.c_void_p:
            formats.append(np.uintp)
        else:
            formats.append(np.dtype(ctype))
    spec = {
        "names": names,
        "formats": formats,
        "offsets": offsets,
        "itemsize": ctypes.sizeof(struct),
    }
    dtype: np.dtype[np.void] = np.dtype(spec)  # type: ignore[call-overload]
    return dtype


_TYPES_DOUBLE = _Types(ctypes.c_double)
_TYPES_FLOAT = _Types(ctypes.c_float)

RUN_DTYPE: np.dtype[np.void] = _TYPES_DOUBLE.run_dtype
"""Structured dtype of one run for a double-precision library."""


def run_dtype(real_size: int = 8) -> np.dtype[np.void]:
    """Structured dtype of ``fsmc_sim_run_t`` for ``sizeof(fsmc_real_t)`` = 8 or 4."""
    return _types_for(real_size).run_dtype


def metrics_dtype(real_size: int = 8) -> np.dtype[np.void]:
    """Structured dtype of ``fsmc_sim_metrics_t`` (names :data:`METRIC_NAMES` + ``status``)."""
    return _types_for(real_size).metrics_dtype


def _types_for(real_size: int) -> _Types:
    if real_size == 8:
        return _TYPES_DOUBLE
    if real_size == 4:
        return _TYPES_FLOAT
    raise ValueError(f"real_size must be 8 or 4, not {real_size}")


def make_runs(n_runs: int, real_size: int = 8) -> np.ndarray[Any, np.dtype[np.void]]:
    """``n_runs`` runs with neutral defaults; the caller sets at least ``plant.mass``,
    ``plant.damping`` and the reference.

    Defaults: no actuator limits (``+inf``) and no lag, no disturbance, a step reference at
    ``t = 0`` from 0 m (``ref.z_final`` NaN: must be set), initial state at rest at 0 m,
    ``depth_limit = +inf``, ``hold_steps = 1``; every realism extension off (an exact sensor at
    the control rate, no dead-band, map, waves, current or payload drop: ``drop_substep = -1``).
    ``plant.mass`` and ``plant.damping`` are NaN.
    """
    runs = np.zeros(n_runs, dtype=run_dtype(real_size))
    nan = np.nan
    runs["plant"]["mass"] = nan
    runs["plant"]["damping"] = nan
    runs["plant"]["mass_period"] = 1.0
    runs["plant"]["damping_period"] = 1.0
    runs["actuator"]["rate_max"] = np.inf
    runs["actuator"]["thrust_max"] = np.inf
    runs["dist"]["period"] = 1.0
    runs["ref"]["kind"] = _REF_KIND["step"]
    runs["ref"]["z_final"] = nan
    runs["ref"]["tau"] = 1.0
    runs["ref"]["period"] = 1.0
    runs["depth_limit"] = np.inf
    runs["hold_steps"] = 1
    runs["sensor_decimation"] = 1
    runs["current_hold"] = 1
    runs["drop_substep"] = -1
    return runs


# --------------------------------------------------------------------------- library


class CLib:
    """A loaded ``fsmc_sim_shared`` library with its struct mirrors."""

    def __init__(self, path: Path) -> None:
        self.path = path
        try:
            self.dll = ctypes.CDLL(str(path))
        except OSError as exc:
            raise CBackendUnavailable(f"cannot load the C runtime {path}: {exc}") from exc
        try:
            abi_fn = self.dll.fsmc_sim_abi
        except AttributeError as exc:
            raise CBackendUnavailable(f"{path} is not an fsmc_sim_shared library") from exc
        probe = _TYPES_DOUBLE.abi()
        abi_fn.argtypes = [ctypes.POINTER(_TYPES_DOUBLE.abi)]
        abi_fn.restype = None
        abi_fn(ctypes.byref(probe))
        if probe.abi_version != ABI_VERSION:
            raise CBackendUnavailable(
                f"{path}: ABI version {probe.abi_version}, this wrapper expects {ABI_VERSION}; "
                "rebuild the library (fuzzysmc._cbackend.build_library)"
            )
        if probe.real_size not in (4, 8):
            raise CBackendUnavailable(f"{path}: unexpected sizeof(fsmc_real_t) {probe.real_size}")
        self.real_size: int = int(probe.real_size)
        t = _types_for(self.real_size)
        self.types = t
        expected = {
            "max_inputs": MAX_INPUTS,
            "max_terms": MAX_TERMS,
            "max_rules": MAX_RULES,
            "n_signals": len(SIGNALS),
            "sizeof_fis": ctypes.sizeof(t.fis),
            "sizeof_smc_cfg": ctypes.sizeof(t.smc_cfg),
            "sizeof_pid_cfg": ctypes.sizeof(t.pid_cfg),
            "sizeof_ctrl_cfg": ctypes.sizeof(t.ctrl_cfg),
            "sizeof_sim_cfg": ctypes.sizeof(t.sim_cfg),
            "sizeof_run": ctypes.sizeof(t.run),
            "sizeof_out": ctypes.sizeof(t.out),
            "sizeof_metrics": ctypes.sizeof(t.metrics),
            "sizeof_est_cfg": ctypes.sizeof(t.est_cfg),
            "sizeof_stsmc_cfg": ctypes.sizeof(t.stsmc_cfg),
            "sizeof_ismc_cfg": ctypes.sizeof(t.ismc_cfg),
            "sizeof_cascade_cfg": ctypes.sizeof(t.cascade_cfg),
        }
        for key, value in expected.items():
            got = int(getattr(probe, key))
            if got != value:
                raise CBackendUnavailable(
                    f"{path}: {key} is {got} in the library but {value} in the wrapper; "
                    "the headers and _cbackend.py are out of sync"
                )
        d = self.dll
        p = ctypes.c_void_p
        d.fsmc_sim_batch.argtypes = [p, p, p, ctypes.c_int64, p]
        d.fsmc_sim_batch.restype = ctypes.c_int
        d.fsmc_fis_check.argtypes = [p]
        d.fsmc_fis_check.restype = ctypes.c_int
        d.fsmc_fis_eval_many.argtypes = [p, ctypes.c_int64, p, p]
        d.fsmc_fis_eval_many.restype = ctypes.c_int
        d.fsmc_sim_ctrl_replay.argtypes = [p, ctypes.c_int64, p, p, p]
        d.fsmc_sim_ctrl_replay.restype = ctypes.c_int
        d.fsmc_sim_run_check.argtypes = [p, p]
        d.fsmc_sim_run_check.restype = ctypes.c_int

    @property
    def real_dtype(self) -> np.dtype[np.floating[Any]]:
        """numpy dtype of ``fsmc_real_t`` in this build."""
        return np.dtype(self.types.np_real)


_LOADED: dict[str, CLib] = {}


def find_library() -> Path | None:
    """Path of the shared library (``$FUZZYSMC_CLIB``, next to this module, or ``_lib/``)."""
    env = os.environ.get("FUZZYSMC_CLIB")
    if env:
        return Path(env)
    here = Path(__file__).resolve().parent
    for folder in (here, here / "_lib"):
        for name in _LIB_NAMES:
            candidate = folder / name
            if candidate.is_file():
                return candidate
    # An editable install keeps the compiled library in site-packages, away from the sources.
    try:
        from importlib.metadata import PackageNotFoundError, distribution

        files = distribution("fuzzysmc").files or []
    except PackageNotFoundError:
        files = []
    for entry in files:
        if entry.name in _LIB_NAMES:
            located = Path(str(entry.locate()))
            if located.is_file():
                return located
    return None


def load_library(path: str | os.PathLike[str] | None = None) -> CLib:
    """Load (once per path) the C runtime; raises :class:`CBackendUnavailable`."""
    found = Path(path) if path is not None else find_library()
    if found is None:
        raise CBackendUnavailable(
            "the C backend library libfsmc_sim_shared was not found: set FUZZYSMC_CLIB to its "
            "path, place it next to fuzzysmc/_cbackend.py or in fuzzysmc/_lib/, or build it "
            "with fuzzysmc._cbackend.build_library(build_dir)"
        )
    if not found.is_file():
        raise CBackendUnavailable(f"the C backend library {found} does not exist")
    key = str(found.resolve())
    if key not in _LOADED:
        _LOADED[key] = CLib(found)
    return _LOADED[key]


def build_library(
    build_dir: str | os.PathLike[str],
    *,
    source_dir: str | os.PathLike[str] | None = None,
    use_float: bool = False,
    build_type: str = "Release",
) -> Path:
    """Configure and build ``fsmc_sim_shared`` with CMake; returns the library's path.

    ``source_dir`` defaults to ``$FUZZYSMC_RUNTIME_DIR`` or the repository's ``runtime/``.
    Raises :class:`CBackendUnavailable` if CMake or the sources are missing or the build fails.
    """
    import subprocess  # only needed for this development helper

    if source_dir is None:
        env = os.environ.get("FUZZYSMC_RUNTIME_DIR")
        source_dir = env if env else Path(__file__).resolve().parents[2] / "runtime"
    src = Path(source_dir)
    if not (src / "CMakeLists.txt").is_file():
        raise CBackendUnavailable(f"no C runtime sources at {src} (CMakeLists.txt missing)")
    build = Path(build_dir)
    build.mkdir(parents=True, exist_ok=True)
    configure = [
        "cmake",
        "-S",
        str(src),
        "-B",
        str(build),
        f"-DCMAKE_BUILD_TYPE={build_type}",
        "-DFSMC_BUILD_SHARED_SIM=ON",
        "-DFSMC_BUILD_TESTS=OFF",
        "-DFSMC_INSTALL=OFF",
        f"-DFSMC_USE_FLOAT={'ON' if use_float else 'OFF'}",
    ]
    compile_ = ["cmake", "--build", str(build), "--target", "fsmc_sim_shared"]
    compile_ += ["--config", build_type]
    for cmd in (configure, compile_):
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
        except OSError as exc:
            raise CBackendUnavailable(f"cannot run cmake: {exc}") from exc
        if proc.returncode != 0:
            raise CBackendUnavailable(
                f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}"
            )
    for name in _LIB_NAMES:
        hits = sorted(build.rglob(name))
        if hits:
            return hits[0]
    raise CBackendUnavailable(f"built, but no fsmc_sim_shared library found under {build}")


# --------------------------------------------------------------------------- conversions


def _code(value: object, table: dict[str, int], what: str) -> int:
    if isinstance(value, str):
        if value not in table:
            raise ValueError(f"{what}: unknown value {value!r} (expected one of {sorted(table)})")
        return table[value]
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        if int(value) not in table.values():
            raise ValueError(f"{what}: unknown code {value}")
        return int(value)
    raise TypeError(f"{what}: expected a string or an int, got {type(value).__name__}")


def _number(cfg: Mapping[str, object], key: str, default: float | None = None) -> float:
    value = cfg.get(key, default)
    if value is None:
        raise ValueError(f"controller.{key} is required")
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"controller.{key}: expected a number, got {type(value).__name__}")
    return float(value)


_FIS_FIELDS = (
    "lo",
    "hi",
    "mf",
    "mf_open",
    "n_terms",
    "rules",
    "rule_out",
    "singletons",
    "default",
    "conjunction",
    "defuzzifier",
)


def _fis_struct(lib: CLib, fis: object, what: str) -> ctypes.Structure:
    """Fill a ``fsmc_fis_t`` from any object with the :class:`FisLike` attributes."""
    missing = [name for name in _FIS_FIELDS if not hasattr(fis, name)]
    if missing:
        raise TypeError(f"{what}: not a FIS description (missing {', '.join(missing)})")
    f = {name: getattr(fis, name) for name in _FIS_FIELDS}
    lo = np.asarray(f["lo"], dtype=np.float64).reshape(-1)
    hi = np.asarray(f["hi"], dtype=np.float64).reshape(-1)
    mf = np.asarray(f["mf"], dtype=np.float64)
    mf_open = np.asarray(f["mf_open"])
    n_terms = np.asarray(f["n_terms"], dtype=np.int64).reshape(-1)
    rules = np.asarray(f["rules"], dtype=np.int64)
    rule_out = np.asarray(f["rule_out"], dtype=np.int64).reshape(-1)
    singletons = np.asarray(f["singletons"], dtype=np.float64).reshape(-1)
    default = float(f["default"])
    conjunction = _code(f["conjunction"], _CONJUNCTION, f"{what}.conjunction")
    defuzzifier = _code(f["defuzzifier"], _DEFUZZIFIER, f"{what}.defuzzifier")
    n_in = lo.shape[0]
    if rules.ndim == 1:
        rules = rules.reshape(-1, 1)
    n_rules = rules.shape[0]
    n_out = singletons.shape[0]
    if not 1 <= n_in <= MAX_INPUTS:
        raise ValueError(f"{what}: {n_in} inputs, the C runtime supports 1..{MAX_INPUTS}")
    if not 1 <= n_rules <= MAX_RULES:
        raise ValueError(f"{what}: {n_rules} rules, the C runtime supports 1..{MAX_RULES}")
    if not 1 <= n_out <= MAX_TERMS:
        raise ValueError(f"{what}: {n_out} output terms, the C runtime supports 1..{MAX_TERMS}")
    if hi.shape != (n_in,) or n_terms.shape != (n_in,) or rules.shape[1] != n_in:
        raise ValueError(f"{what}: lo, hi, n_terms and rules disagree on the number of inputs")
    if mf.ndim != 3 or mf.shape[0] != n_in or mf.shape[2] != 4:
        raise ValueError(f"{what}.mf: expected shape (n_inputs, max_terms, 4), got {mf.shape}")
    if mf_open.shape[:2] != mf.shape[:2] or mf_open.shape[2] != 2:
        raise ValueError(f"{what}.mf_open: expected shape {mf.shape[:2] + (2,)}")
    if rule_out.shape != (n_rules,):
        raise ValueError(f"{what}.rule_out: expected {n_rules} entries")
    s = lib.types.fis()
    s.n_inputs = n_in
    s.n_rules = n_rules
    s.n_out = n_out
    s.conjunction = conjunction
    s.defuzzifier = defuzzifier
    s.default_value = default
    for i in range(n_in):
        nt = int(n_terms[i])
        if not 1 <= nt <= min(MAX_TERMS, mf.shape[1]):
            raise ValueError(f"{what}.n_terms[{i}] = {nt} is out of range")
        s.n_terms[i] = nt
        s.lo[i] = lo[i]
        s.hi[i] = hi[i]
        for t in range(nt):
            m = s.mf[i][t]
            m.a, m.b, m.c, m.d = (float(v) for v in mf[i, t])
            m.open_left = int(bool(mf_open[i, t, 0]))
            m.open_right = int(bool(mf_open[i, t, 1]))
    for t in range(n_out):
        s.singletons[t] = singletons[t]
    for r in range(n_rules):
        for i in range(n_in):
            s.rules[r][i] = int(rules[r, i])
        s.rule_out[r] = int(rule_out[r])
    status = lib.dll.fsmc_fis_check(ctypes.byref(s))
    if status != _FSMC_OK:
        raise ValueError(
            f"{what}: rejected by fsmc_fis_check ({_STATUS_TEXT.get(status, status)}): check "
            "term order a <= b <= c <= d, lo < hi, finite values and term indices"
        )
    return s


class _Controller:
    """A ``fsmc_sim_ctrl_cfg_t`` and the FIS structs it points to (kept alive together)."""

    def __init__(self, lib: CLib, cfg: Mapping[str, object], dt: float) -> None:
        unknown = set(cfg) - _CTRL_KEYS
        if unknown:
            raise ValueError(f"controller: unknown keys {sorted(unknown)}")
        t = lib.types
        c = t.ctrl_cfg()
        c.kind = _code(cfg.get("kind", "smc"), _CTRL_KIND, "controller.kind")
        self.fis: dict[str, ctypes.Structure] = {}
        if c.kind == _CTRL_KIND["smc"]:
            smc = c.smc
            smc.sigma = _number(cfg, "sigma", 1.0)
            smc.lam0 = _number(cfg, "lam0")
            smc.phi = _number(cfg, "phi")
            smc.k0 = _number(cfg, "k0", 0.0 if cfg.get("gain") is not None else None)
            smc.m_hat = _number(cfg, "m_hat")
            smc.c_hat = _number(cfg, "c_hat")
            smc.d_hat = _number(cfg, "d_hat", 0.0)
            smc.switching = _code(cfg.get("switching", "sat"), _SWITCHING, "controller.switching")
            smc.gating = _code(cfg.get("gating", "current"), _GATING, "controller.gating")
            for name in ("slope", "intercept", "gain"):
                value = cfg.get(name)
                if value is not None:
                    self.fis[name] = _fis_struct(lib, value, f"controller.{name}")
                    setattr(smc, name, ctypes.cast(ctypes.byref(self.fis[name]), t.fis_p))
        elif c.kind == _CTRL_KIND["pid"]:
            pid = c.pid
            pid.kp = _number(cfg, "kp")
            pid.ki = _number(cfg, "ki", 0.0)
            pid.kd = _number(cfg, "kd", 0.0)
            pid.u_limit = _number(cfg, "u_limit", float("inf"))
            pid.dt = dt
        elif c.kind == _CTRL_KIND["super_twisting"]:
            st = c.stsmc
            st.sigma = _number(cfg, "sigma", 1.0)
            st.lam = _number(cfg, "lam")
            st.k1 = _number(cfg, "k1")
            st.k2 = _number(cfg, "k2")
            st.m_hat = _number(cfg, "m_hat")
            st.c_hat = _number(cfg, "c_hat")
            st.d_hat = _number(cfg, "d_hat", 0.0)
            st.dt = dt
        elif c.kind == _CTRL_KIND["integral_smc"]:
            im = c.ismc
            im.sigma = _number(cfg, "sigma", 1.0)
            im.lam = _number(cfg, "lam")
            im.k = _number(cfg, "k0")
            im.phi = _number(cfg, "phi")
            im.m_hat = _number(cfg, "m_hat")
            im.c_hat = _number(cfg, "c_hat")
            im.d_hat = _number(cfg, "d_hat", 0.0)
            im.dt = dt
            im.switching = _code(cfg.get("switching", "sat"), _SWITCHING, "controller.switching")
            im.initial = _code(cfg.get("initial", "zero_surface"), _ISMC_INIT, "controller.initial")
        else:
            cs = c.cascade
            cs.kp_depth = _number(cfg, "kp_depth")
            cs.kp_rate = _number(cfg, "kp_rate")
            cs.ki_rate = _number(cfg, "ki_rate", 0.0)
            cs.rate_max = _number(cfg, "rate_max")
            cs.u_limit = _number(cfg, "u_limit", float("inf"))
            cs.lam = _number(cfg, "lam")
            cs.m_hat = _number(cfg, "m_hat", 0.0)
            cs.c_hat = _number(cfg, "c_hat", 0.0)
            cs.d_hat = _number(cfg, "d_hat", 0.0)
            cs.dt = dt
            cs.feedforward = int(bool(cfg.get("feedforward", True)))
        phi = cfg.get("phi")
        c.phi = float(phi) if isinstance(phi, (int, float)) else float("nan")
        self.cfg = c

    def set_estimator(self, est: Mapping[str, object] | None, dt: float) -> None:
        """Fill the batch's ``fsmc_est_cfg_t`` (``None`` or kind ``"none"``: no estimator)."""
        e = self.cfg.est
        if est is None:
            e.kind = 0
            return
        unknown = set(est) - _EST_KEYS
        if unknown:
            raise ValueError(f"estimator: unknown keys {sorted(unknown)}")
        e.kind = _code(est.get("kind", "none"), _EST_KIND, "estimator.kind")
        e.dt = dt
        for name in (
            "lipschitz",
            "lambda0",
            "lambda1",
            "jerk_psd",
            "accel_psd",
            "bias_psd",
            "noise_std",
            "init_std_w",
            "init_std_x2",
            "m_hat",
            "c_hat",
            "d_hat",
        ):
            value = est.get(name, 0.0)
            setattr(e, name, float(value) if isinstance(value, (int, float)) else 0.0)


def _as_real(a: npt.ArrayLike, dtype: np.dtype[Any]) -> FloatArray:
    return np.ascontiguousarray(a, dtype=dtype)


# --------------------------------------------------------------------------- entry points


def run_batch(
    controller: Mapping[str, object],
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
        Plain numbers and FIS descriptions: ``kind`` (``"smc"`` default, or ``"pid"``);
        SMC: ``sigma`` (+1 default / -1), ``lam0`` [1/s], ``phi`` [m/s], ``k0`` [N], ``m_hat``
        [kg], ``c_hat`` [kg/m], ``d_hat`` [N, default 0], ``switching`` (``"sat"``/``"sign"``/
        ``"tanh"``), ``gating`` (``"current"``/``"initial"``/``"always"``), ``slope``,
        ``intercept``, ``gain`` (FIS-like objects or None); PID: ``kp``, ``ki``, ``kd``,
        ``u_limit``. Unknown keys raise ``ValueError``.
    runs
        Structured array of :func:`run_dtype` (see :func:`make_runs`); not modified.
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
        Subset of :data:`SIGNALS` to keep in the traces (default: all).
    n_threads
        Split the runs into this many contiguous chunks simulated concurrently.
    estimator
        The batch's estimator (``fsmc_est_cfg_t``): ``kind`` (``"none"`` default, ``"difference"``,
        ``"levant"``, ``"kalman"``, ``"model"``), ``lipschitz``, ``lambda0``, ``lambda1``,
        ``jerk_psd``, ``accel_psd``, ``bias_psd``, ``noise_std`` (sqrt R, m), ``init_std_w``,
        ``init_std_x2``, ``m_hat``, ``c_hat``, ``d_hat``. With an estimator every run's sensor
        (``sensor_decimation``, ``sensor_bias``, ``sensor_q`` and ``sensor_noise``) feeds it.
    realism
        Per run (or None) a mapping of the pre-computed arrays of the realism extensions:
        ``sensor_noise`` (m, one per sample), ``map_x``/``map_y`` (thrust map breakpoints, N),
        ``wave_amp``/``wave_omega``/``wave_k``/``wave_phase`` (wave components), ``current``
        (m/s, one per ``current_hold`` sub-steps). The matching counts and pointers of ``runs``
        are set from them.

    Returns
    -------
    dict
        ``<signal>``: ``(n_runs, n_out)`` arrays (NaN after divergence), ``t``: ``(n_out,)``
        sample times [s], ``metrics``: :func:`metrics_dtype` array, ``status``: int32 (0 ok, 1
        diverged), ``n_valid``: int64.
    """
    lib = lib if lib is not None else load_library()
    t = lib.types
    real = lib.real_dtype
    if runs.dtype.names is None or set(runs.dtype.names) != set(t.run_dtype.names or ()):
        raise TypeError("runs: expected a structured array of run_dtype() (see make_runs)")
    n_runs = int(runs.shape[0]) if runs.ndim == 1 else -1
    if n_runs < 0:
        raise ValueError("runs must be one-dimensional")
    if mode not in ("full", "decimated", "metrics"):
        raise ValueError(f"mode must be 'full', 'decimated' or 'metrics', not {mode!r}")
    n_steps = int(n_steps)
    substeps = int(substeps)
    decimate = int(decimate) if mode == "decimated" else 1
    if n_steps < 1 or substeps < 1 or decimate < 1 or not dt > 0.0:
        raise ValueError("need n_steps >= 1, substeps >= 1, decimate >= 1 and dt > 0")
    keep = tuple(SIGNALS) if signals is None else tuple(signals)
    bad = [s for s in keep if s not in SIGNALS]
    if bad:
        raise ValueError(f"signals: unknown names {bad} (expected a subset of {SIGNALS})")
    if mode == "metrics":
        keep = ()

    ctrl = _Controller(lib, controller, float(dt))
    ctrl.set_estimator(estimator, float(dt))
    sim = t.sim_cfg(n_steps=n_steps, dt=float(dt), substeps=substeps, decimate=decimate)

    c_runs = np.zeros(n_runs, dtype=t.run_dtype)
    pointers = {"noise", "n_noise", "n_sensor_noise", "n_map", "n_waves", "n_current"}
    pointers |= _REALISM_KEYS
    for name in t.run_dtype.names or ():
        if name not in pointers:
            c_runs[name] = runs[name]
    held: list[FloatArray] = []
    if realism is not None:
        if len(realism) != n_runs:
            raise ValueError(f"realism: {len(realism)} entries for {n_runs} runs")
        for r, parts in enumerate(realism):
            if not parts:
                continue
            unknown_parts = set(parts) - _REALISM_KEYS
            if unknown_parts:
                raise ValueError(f"realism[{r}]: unknown keys {sorted(unknown_parts)}")
            sizes: dict[str, int] = {}
            for key, values in parts.items():
                a = _as_real(values, real).reshape(-1)
                held.append(a)
                c_runs[key][r] = a.ctypes.data if a.shape[0] > 0 else 0
                sizes[key] = int(a.shape[0])
            for count, keys in (
                ("n_sensor_noise", ("sensor_noise",)),
                ("n_map", ("map_x", "map_y")),
                ("n_waves", ("wave_amp", "wave_omega", "wave_k", "wave_phase")),
                ("n_current", ("current",)),
            ):
                lens = {sizes[k] for k in keys if k in sizes}
                if not lens:
                    continue
                if len(lens) != 1 or len([k for k in keys if k in sizes]) != len(keys):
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
            a = _as_real(arr, real).reshape(-1)
            hold = int(c_runs["hold_steps"][r])
            need = (n_steps * substeps - 1) // hold + 1 if hold >= 1 else 0
            if a.shape[0] < need:
                raise ValueError(f"noise[{r}]: {a.shape[0]} samples, the run reads {need}")
            held.append(a)
            c_runs["noise"][r] = a.ctypes.data
            c_runs["n_noise"][r] = a.shape[0]

    n_out = (n_steps + decimate - 1) // decimate
    result: dict[str, np.ndarray[Any, np.dtype[Any]]] = {}
    for name in keep:
        result[name] = np.empty((n_runs, n_out), dtype=real)
    metrics = np.empty(n_runs, dtype=t.metrics_dtype)
    status = np.zeros(n_runs, dtype=np.int32)
    n_valid = np.zeros(n_runs, dtype=np.int64)
    run_size = t.run_dtype.itemsize
    real_size = real.itemsize

    def call(r0: int, r1: int) -> int:
        out = t.out()
        for j, name in enumerate(SIGNALS):
            if name in result:
                out.trace[j] = result[name].ctypes.data + r0 * n_out * real_size
        out.metrics = metrics.ctypes.data + r0 * metrics.itemsize
        out.status = status.ctypes.data + r0 * 4
        out.n_valid = n_valid.ctypes.data + r0 * 8
        return int(
            lib.dll.fsmc_sim_batch(
                ctypes.byref(ctrl.cfg),
                ctypes.byref(sim),
                c_runs.ctypes.data + r0 * run_size,
                r1 - r0,
                ctypes.byref(out),
            )
        )

    chunks = _chunks(n_runs, max(1, int(n_threads)))
    codes: list[int] = [0] * len(chunks)
    if len(chunks) <= 1:
        codes = [call(a, b) for a, b in chunks]
    else:
        import threading  # only needed for concurrent chunks

        def work(i: int) -> None:
            codes[i] = call(*chunks[i])

        threads = [threading.Thread(target=work, args=(i,)) for i in range(len(chunks))]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
    del held  # the noise buffers had to outlive the foreign calls
    for code in codes:
        if code == _FSMC_ERR_CONFIG:
            invalid = np.flatnonzero(status == 2).tolist()
            if invalid:
                raise ValueError(
                    f"runs {invalid} rejected by fsmc_sim_run_check: check plant.mass > 0, "
                    "plant.damping >= 0, the reference fields, actuator limits >= 0, "
                    "hold_steps >= 1, the noise lengths and the realism arrays"
                )
            raise ValueError("controller or estimator rejected by the C runtime (fsmc_*_init)")
        if code != _FSMC_OK:
            raise RuntimeError(f"fsmc_sim_batch failed: {_STATUS_TEXT.get(code, code)}")
    result["t"] = np.arange(0, n_steps, decimate, dtype=np.int64).astype(real) * real.type(dt)
    if mode == "metrics":
        del result["t"]
    result["metrics"] = metrics
    result["status"] = status
    result["n_valid"] = n_valid
    return result


def _chunks(n: int, k: int) -> list[tuple[int, int]]:
    k = min(k, n) if n > 0 else 1
    bounds = [n * i // k for i in range(k + 1)]
    return [(bounds[i], bounds[i + 1]) for i in range(k)]


def fis_eval(fis: FisLike, x: npt.ArrayLike, *, lib: CLib | None = None) -> FloatArray:
    """Evaluate a FIS in C at the rows of ``x`` (shape ``(n, n_inputs)``, or ``(n,)`` for one
    input); returns ``(n,)`` values."""
    lib = lib if lib is not None else load_library()
    s = _fis_struct(lib, fis, "fis")
    xs = _as_real(x, lib.real_dtype)
    n_in = int(s.n_inputs)
    if xs.ndim == 1 and n_in == 1:
        xs = xs.reshape(-1, 1)
    if xs.ndim != 2 or xs.shape[1] != n_in:
        raise ValueError(f"x: expected shape (n, {n_in}), got {xs.shape}")
    y = np.empty(xs.shape[0], dtype=lib.real_dtype)
    code = lib.dll.fsmc_fis_eval_many(ctypes.byref(s), xs.shape[0], xs.ctypes.data, y.ctypes.data)
    if code != _FSMC_OK:
        raise RuntimeError(f"fsmc_fis_eval_many failed: {_STATUS_TEXT.get(code, code)}")
    return y


def controller_replay(
    controller: Mapping[str, object],
    inputs: npt.ArrayLike,
    *,
    dt: float = 1.0,
    lib: CLib | None = None,
) -> tuple[dict[str, FloatArray], np.ndarray[Any, np.dtype[np.int32]]]:
    """Step one fresh C controller through the rows ``(t, z, w, z_d, zd_dot, zd_ddot)`` of
    ``inputs`` (open loop; ``dt`` is the PID integration period). Returns the columns
    :data:`REPLAY_COLUMNS` and each step's status (0 ok, 3 non-finite input)."""
    lib = lib if lib is not None else load_library()
    a = _as_real(inputs, lib.real_dtype)
    if a.ndim != 2 or a.shape[1] != 6:
        raise ValueError(f"inputs: expected shape (n, 6), got {a.shape}")
    ctrl = _Controller(lib, controller, float(dt))
    out = np.empty((a.shape[0], len(REPLAY_COLUMNS)), dtype=lib.real_dtype)
    st = np.empty(a.shape[0], dtype=np.int32)
    code = lib.dll.fsmc_sim_ctrl_replay(
        ctypes.byref(ctrl.cfg), a.shape[0], a.ctypes.data, out.ctypes.data, st.ctypes.data
    )
    if code == _FSMC_ERR_CONFIG:
        raise ValueError("controller rejected by the C runtime (fsmc_smc_init/pid_init)")
    if code != _FSMC_OK:
        raise RuntimeError(f"fsmc_sim_ctrl_replay failed: {_STATUS_TEXT.get(code, code)}")
    return {name: out[:, j].copy() for j, name in enumerate(REPLAY_COLUMNS)}, st
