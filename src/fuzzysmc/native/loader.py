"""Finding, building and loading the C runtime's shared library (``fsmc_sim_shared``).

The library is declared to cffi (ABI mode: no compiler at run time) with the declarations its
own build preprocessed from the headers (:mod:`fuzzysmc.native.cdef`), then checked: ABI version,
``sizeof(fsmc_real_t)`` and every field of every boundary struct against the library's own
description (:func:`fuzzysmc.native.layout.check_layout`). Everything the binding needs to know
about the C side (struct layouts, enum values, signal and metric names, capacities) is read from
those declarations and kept on :class:`CLib`.
"""

from __future__ import annotations

import os
import subprocess
from importlib.metadata import PackageNotFoundError, distribution
from pathlib import Path
from typing import Any

import cffi
import numpy as np

from .cdef import CDEF_NAME, declarations
from .layout import check_layout, dtype_of, enum_tables, leaf_fields
from .signals import KindSignals, kind_signals

__all__ = [
    "CBackendUnavailable",
    "CLib",
    "LIB_NAMES",
    "build_library",
    "find_library",
    "load_library",
]

LIB_NAMES = ("libfsmc_sim_shared.so", "libfsmc_sim_shared.dylib", "fsmc_sim_shared.dll")
"""File names of the shared library on Linux, macOS and Windows."""


class CBackendUnavailable(RuntimeError):
    """The C runtime's shared library cannot be found, loaded, or does not match its headers."""


class CLib:
    """A loaded ``fsmc_sim_shared`` library, its cffi declarations and what they say.

    Attributes
    ----------
    path : Path
        The library file.
    ffi, lib
        The ``cffi.FFI`` holding the declarations and the ``dlopen``-ed library.
    real_size : int
        ``sizeof(fsmc_real_t)``: 8 (double) or 4 (float build).
    real_dtype : numpy.dtype
        numpy dtype of ``fsmc_real_t``.
    enums : dict
        C enum typedef -> {Python name: value} (:mod:`fuzzysmc.native.names`).
    signals : tuple of str
        Logged signals in ``fsmc_signal_t`` order (index into ``fsmc_sim_out_t.trace``).
    metric_names : tuple of str
        Real-valued fields of ``fsmc_sim_metrics_t`` in struct order.
    metric_status : tuple of str
        Names of ``fsmc_metric_status_t`` by value.
    replay_columns : tuple of str
        Columns of ``fsmc_sim_ctrl_replay`` (``fsmc_replay_col_t``).
    ctrl_signals, est_signals : dict
        Controller kind (``fsmc_ctrl_kind_t``), estimator kind (``fsmc_est_kind_t``) ->
        ((name in the results, signal), ...): the signals the batch fills for that kind
        (:mod:`fuzzysmc.native.signals`).
    est_params : tuple of str
        The estimator's real-valued parameters: the leaf fields of ``fsmc_est_cfg_t`` (its
        nominal model's ``m_hat``... included) but ``kind`` and ``dt``.
    max_inputs, max_terms, max_rules : int
        Capacities of ``fsmc_fis_t``.
    run_dtype, metrics_dtype, fis_dtype, out_dtype : numpy.dtype
        Structured dtypes of ``fsmc_sim_run_t``, ``fsmc_sim_metrics_t``, ``fsmc_fis_t`` and
        ``fsmc_sim_out_t``.
    """

    def __init__(self, path: Path) -> None:
        self.path = path
        try:
            text = declarations(path)
        except OSError as exc:
            raise CBackendUnavailable(
                f"{path}: its declarations {CDEF_NAME} are missing next to it ({exc}); rebuild "
                "the library with CMake (fuzzysmc.native.build_library)"
            ) from exc
        ffi = cffi.FFI()
        try:
            ffi.cdef(text)
        except Exception as exc:  # cffi raises CDefError, but also pycparser's errors
            raise CBackendUnavailable(f"{path.parent / CDEF_NAME}: cannot declare: {exc}") from exc
        try:
            lib = ffi.dlopen(str(path))
        except OSError as exc:
            raise CBackendUnavailable(f"cannot load the C runtime {path}: {exc}") from exc
        self.ffi: Any = ffi
        self.lib: Any = lib
        try:
            abi = ffi.new("fsmc_sim_abi_t *")
            lib.fsmc_sim_abi(abi)
            expected = int(lib.FSMC_SIM_ABI_VERSION)
            lib.fsmc_sim_abi_fields  # noqa: B018 - present in every library of this ABI
        except (AttributeError, ffi.error) as exc:
            raise CBackendUnavailable(f"{path} is not an fsmc_sim_shared library: {exc}") from exc
        if abi.abi_version != expected:
            raise CBackendUnavailable(
                f"{path}: ABI version {abi.abi_version}, its {CDEF_NAME} declares {expected}; "
                "rebuild the library"
            )
        if abi.real_size != ffi.sizeof("fsmc_real_t"):
            raise CBackendUnavailable(
                f"{path}: sizeof(fsmc_real_t) is {abi.real_size}, {CDEF_NAME} declares "
                f"{ffi.sizeof('fsmc_real_t')}; rebuild the library"
            )
        problems = check_layout(ffi, lib)
        if problems:
            raise CBackendUnavailable(
                f"{path}: the library's layout differs from its headers: " + "; ".join(problems)
            )
        self.real_size: int = int(abi.real_size)
        self.real_dtype: np.dtype[np.floating[Any]] = np.dtype(
            np.float64 if self.real_size == 8 else np.float32
        )
        self.enums = enum_tables(ffi)
        self.signals: tuple[str, ...] = tuple(self.enums["fsmc_signal_t"])
        if len(self.signals) != int(abi.n_signals):
            raise CBackendUnavailable(f"{path}: fsmc_signal_t and n_signals disagree")
        metric_fields = [n for n, f in ffi.typeof("fsmc_sim_metrics_t").fields]
        self.metric_names: tuple[str, ...] = tuple(n for n in metric_fields if n != "status")
        self.metric_status: tuple[str, ...] = tuple(self.enums["fsmc_metric_status_t"])
        self.replay_columns: tuple[str, ...] = tuple(self.enums["fsmc_replay_col_t"])
        try:
            ctrl_signals, est_signals = kind_signals(ffi, lib, self.enums, self.signals)
        except (AttributeError, ValueError) as exc:
            raise CBackendUnavailable(
                f"{path}: no valid signal table of each kind ({exc}); rebuild the library"
            ) from exc
        self.ctrl_signals: KindSignals = ctrl_signals
        self.est_signals: KindSignals = est_signals
        est_fields = leaf_fields(ffi, "fsmc_est_cfg_t")
        self.est_params: tuple[str, ...] = tuple(n for n in est_fields if n not in ("kind", "dt"))
        self.max_inputs = int(abi.max_inputs)
        self.max_terms = int(abi.max_terms)
        self.max_rules = int(abi.max_rules)
        self.run_dtype = dtype_of(ffi, "fsmc_sim_run_t")
        self.metrics_dtype = dtype_of(ffi, "fsmc_sim_metrics_t")
        self.fis_dtype = dtype_of(ffi, "fsmc_fis_t")
        self.out_dtype = dtype_of(ffi, "fsmc_sim_out_t")
        status = self.enums["fsmc_status_t"]
        self.status_names: dict[int, str] = {v: k for k, v in status.items()}

    def status_text(self, code: int) -> str:
        """The ``fsmc_status_t`` enumerator of ``code`` (e.g. ``FSMC_ERR_CONFIG``)."""
        name = self.status_names.get(int(code))
        return f"FSMC_{name.upper()}" if name is not None else f"status {code}"


_LOADED: dict[str, CLib] = {}


def find_library() -> Path | None:
    """Path of the shared library: ``$FUZZYSMC_CLIB``, ``fuzzysmc/``, ``fuzzysmc/_lib/``, or
    the installed distribution's files (an editable install keeps it in site-packages; that list
    is searched once per process)."""
    env = os.environ.get("FUZZYSMC_CLIB")
    if env:
        return Path(env)
    package = Path(__file__).resolve().parents[1]
    for folder in (package, package / "_lib"):
        for name in LIB_NAMES:
            candidate = folder / name
            if candidate.is_file():
                return candidate
    if not _IN_DISTRIBUTION:  # walking the distribution's file list costs milliseconds: once
        _IN_DISTRIBUTION.append(_distribution_library())
    return _IN_DISTRIBUTION[0]


_IN_DISTRIBUTION: list[Path | None] = []  # the installed distribution's library, looked up once


def _distribution_library() -> Path | None:
    try:
        files = distribution("fuzzysmc").files or []
    except PackageNotFoundError:
        files = []
    for entry in files:
        if entry.name in LIB_NAMES:
            located = Path(str(entry.locate()))
            if located.is_file():
                return located
    return None


def load_library(path: str | os.PathLike[str] | None = None) -> CLib:
    """Load (once per path) the C runtime; raises :class:`CBackendUnavailable`."""
    default = path is None and not os.environ.get("FUZZYSMC_CLIB")
    if default and "" in _LOADED:
        return _LOADED[""]
    found = Path(path) if path is not None else find_library()
    if found is None:
        raise CBackendUnavailable(
            "the C backend library libfsmc_sim_shared was not found: set FUZZYSMC_CLIB to its "
            "path, place it (with its fsmc_sim.cdef) in fuzzysmc/_lib/, or build it with "
            "fuzzysmc.native.build_library(build_dir)"
        )
    if not found.is_file():
        raise CBackendUnavailable(f"the C backend library {found} does not exist")
    key = str(found.resolve())
    if key not in _LOADED:
        _LOADED[key] = CLib(found)
    if default:
        _LOADED[""] = _LOADED[key]  # the default library: found once per process
    return _LOADED[key]


def build_library(
    build_dir: str | os.PathLike[str],
    *,
    source_dir: str | os.PathLike[str] | None = None,
    use_float: bool = False,
    build_type: str = "Release",
) -> Path:
    """Configure and build ``fsmc_sim_shared`` (and its ``fsmc_sim.cdef``) with CMake; returns
    the library's path.

    ``source_dir`` defaults to ``$FUZZYSMC_RUNTIME_DIR`` or the repository's ``runtime/``.
    Raises :class:`CBackendUnavailable` if CMake or the sources are missing or the build fails.
    """
    if source_dir is None:
        env = os.environ.get("FUZZYSMC_RUNTIME_DIR")
        source_dir = env if env else Path(__file__).resolve().parents[3] / "runtime"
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
    for name in LIB_NAMES:
        hits = sorted(build.rglob(name))
        if hits:
            return hits[0]
    raise CBackendUnavailable(f"built, but no fsmc_sim_shared library found under {build}")
