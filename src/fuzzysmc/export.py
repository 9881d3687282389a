"""C code export: a scenario's controller as C99 data for the fsmc runtime, plus a closed-loop demo.

``export_c(scenario, out_dir, name)`` writes, atomically (temporary directory + rename)::

    <name>_config.h    declarations of the exported data (include it where the controller is set up)
    <name>_config.c    the data: FIS tables, controller configuration, control period. No code.
    main_<name>.c      demo: the controller (fsmc_smc_init / fsmc_smc_step on <name>_smc_cfg) in a
                       closed loop with the runtime's host plant model (fsmc/sim.h), printing CSV
                       t,z,w,u,s,lam,gamma,k on stdout
    CMakeLists.txt     builds <name>_config (static library) and main_<name> against the runtime
    scenario.toml      the resolved scenario the export was made from
    manifest.json      kind "fuzzysmc.export", versions, names of the files and of the C symbols

Every external symbol of ``<name>_config.c`` starts with ``<name>_`` (``<name>_slope``,
``<name>_intercept``, ``<name>_gain``, ``<name>_smc_cfg`` or ``<name>_pid_cfg``, ``<name>_dt``), so
several exported controllers link into one binary. The data compiles for ``double`` and for ``float``
(``FSMC_USE_FLOAT``): every literal is written with ``FSMC_R()`` and in double it is the shortest
decimal that reads back to the same binary64 value, so the C controller is bit-for-bit the one the
Python reference simulates.

The demo reproduces ``fuzzysmc.simulate(scenario, backend="python")``: same contract (RK4 with
``substeps`` per control period, command held, rate limit and saturation, the thruster's dead-band
and command-to-thrust map (a ``vehicle = NAME`` scenario's: asymmetric limits and dead-band, from
the vehicle file through the scenario), the general heave model with its surface, bias + sinusoid
disturbance), and by default the disturbance noise drawn by Python (``noise="data"``: the held
samples are written into ``main_<name>.c``). With ``noise="off"`` the demo runs without noise and
matches a Python run of the scenario with ``disturbance.sigma = 0``.

Examples
--------
>>> import tempfile, pathlib, fuzzysmc
>>> from fuzzysmc.export import export_c
>>> sc = fuzzysmc.load_scenario("paper_case1_fsmc_all")
>>> files = export_c(sc, pathlib.Path(tempfile.mkdtemp()) / "ap", name="ap")
>>> sorted(p.name for p in files)[:4]
['CMakeLists.txt', 'ap_config.c', 'ap_config.h', 'main_ap.c']
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from fuzzysmc import cbackend
from fuzzysmc._version import __version__
from fuzzysmc.cstructs import C_SUPPORTED
from fuzzysmc.export_demo import MAX_NOISE_SAMPLES, NoiseMode, main_c
from fuzzysmc.export_text import (
    TUNERS,
    ExportError,
    config_c,
    config_h,
    provenance,
)
from fuzzysmc.plan import run_spec
from fuzzysmc.plants.actuator import Actuator
from fuzzysmc.plants.depth import DepthPlant
from fuzzysmc.plants.disturbance import Disturbance
from fuzzysmc.rundir import atomic_dir, base_manifest, scenario_toml, write_json
from fuzzysmc.runtime import RuntimeNotFound, find_source_dir, is_runtime, source_dir
from fuzzysmc.scenario import KINDS, Scenario

__all__ = [
    "EXPORT_KIND",
    "MAX_NOISE_SAMPLES",
    "ExportError",
    "NoiseMode",
    "c_identifier_problem",
    "default_name",
    "export_c",
    "find_runtime",
]

EXPORT_KIND = "fuzzysmc.export"
"""``kind`` of the export directory's ``manifest.json``."""


_C_KEYWORDS = frozenset(
    {
        *("auto", "break", "case", "char", "const", "continue", "default", "do", "double"),
        *("else", "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long"),
        *("register", "restrict", "return", "short", "signed", "sizeof", "static", "struct"),
        *("switch", "typedef", "union", "unsigned", "void", "volatile", "while", "bool"),
        *("true", "false", "_Alignas", "_Alignof", "_Atomic", "_Bool", "_Complex", "_Generic"),
        *("_Imaginary", "_Noreturn", "_Static_assert", "_Thread_local"),
    }
)
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
# --------------------------------------------------------------------------------------------------
# C text helpers
# --------------------------------------------------------------------------------------------------


def c_identifier_problem(name: str) -> str | None:
    """Why ``name`` cannot prefix the exported C symbols, or ``None`` when it can.

    The name must be a C identifier, not a keyword, not reserved (``_X...``, ``__...``) and not in the
    runtime's own namespace (``fsmc_...``).
    """
    if len(name) > 63:  # C99's significant characters of an identifier; also bounds file names
        return f"{name[:20]!r}... is {len(name)} characters long, more than 63"
    if not _IDENT.match(name):
        return (
            f"{name!r} is not a C identifier (letters, digits and '_', not starting with a digit)"
        )
    if name in _C_KEYWORDS:
        return f"{name!r} is a C keyword"
    if name.startswith("__") or (name.startswith("_") and name[1:2].isupper()):
        return f"{name!r} is reserved in C (leading '__' or '_' + capital letter)"
    if name.lower() == "fsmc" or name.lower().startswith("fsmc_"):
        return f"{name!r} is in the fsmc runtime's namespace (fsmc_*)"
    return None


def default_name(scenario_name: str) -> str:
    """The C symbol prefix of a scenario name: an identifier (``paper_case1`` stays itself)."""
    name = re.sub(r"[^A-Za-z0-9_]", "_", scenario_name).strip("_") or "controller"
    if name[0].isdigit():
        name = "c_" + name
    if c_identifier_problem(name) is not None:
        name = "ctrl_" + name
    return name


# --------------------------------------------------------------------------------------------------
# What is exported
# --------------------------------------------------------------------------------------------------


def _check_exportable(sc: Scenario) -> None:
    kind = sc.controller.kind
    if not KINDS[kind].exportable:
        known = ", ".join(repr(k.name) for k in KINDS.values() if k.exportable)
        raise ExportError(
            f"controller.kind = {kind!r}: export-c writes configurations for {known} only (the C "
            "runtime simulates the other kinds too, in fsmc_sim, but has no exported "
            "configuration for them yet)"
        )
    reasons = cbackend.unsupported(sc.controller, [run_spec(sc)])
    if reasons:
        raise ExportError(
            "the C runtime does not implement " + ", ".join(reasons) + " (export-c needs a "
            "scenario that backend='c' can run)"
        )
    demo_only = [
        x
        for part in (sc.plant, sc.actuator, sc.disturbance)
        for x in cbackend.non_default(part, _DEMO_SUPPORTED)
    ]
    if sc.sensor is not None:
        demo_only.append("sensor")
    if sc.estimator.kind != "none":
        demo_only.append(f"estimator.kind = {sc.estimator.kind!r}")
    if demo_only:
        raise ExportError(
            "export-c's demo closed loop models the heave plant, the actuator and thruster and the "
            "disturbance only; "
            f"{', '.join(demo_only)} run in simulation (backend='c') but not in the exported demo: "
            "set them to their defaults for the export"
        )


# What the exported demo loop (main_<name>.c) simulates: the general heave model, the actuator and
# the thruster (dead-band and command-to-thrust map: a vehicle's), i.e. what the C runtime
# implements less the realism extensions of the environment (the payload drop, waves and current).
_DEMO_SUPPORTED: dict[type, frozenset[str]] = {
    DepthPlant: C_SUPPORTED[DepthPlant] - {"payload_drop"},
    Actuator: C_SUPPORTED[Actuator],
    Disturbance: C_SUPPORTED[Disturbance] - {"waves", "current"},
}


def find_runtime() -> Path | None:
    """The fsmc runtime sources (the ``runtime/`` directory with its ``CMakeLists.txt``), if any.

    Looked up at ``$FUZZYSMC_RUNTIME_DIR``, in the package (``fuzzysmc/runtime/``, shipped by the
    wheel) and in the source checkout the package runs from (:func:`fuzzysmc.runtime.find_source_dir`).
    """
    return find_source_dir()


def _runtime_for_export(runtime_dir: str | os.PathLike[str] | None) -> Path:
    """The runtime the export builds against; :class:`ExportError` (why) if there is none."""
    if runtime_dir is None:
        try:
            return source_dir()
        except RuntimeNotFound as exc:
            raise ExportError(f"the export could not be built: {exc}") from exc
    folder = Path(runtime_dir).resolve()
    if not is_runtime(folder):
        raise ExportError(
            f"runtime {str(runtime_dir)!r} is not an fsmc runtime source directory (it needs "
            "CMakeLists.txt, include/fsmc/fsmc.h, src/ and cmake/fsmc-config.cmake)"
        )
    return folder


def _cmake_quoted(text: str) -> str:
    """``text`` escaped for a CMake quoted argument (``\\``, ``"``, ``$`` and newlines)."""
    for ch, esc in (("\\", "\\\\"), ('"', '\\"'), ("$", "\\$"), ("\n", "\\n")):
        text = text.replace(ch, esc)
    return text.replace("\r", "\\r")


def _cmake(sc: Scenario, name: str, runtime: Path) -> str:
    default = _cmake_quoted(runtime.as_posix())
    return f"""# Exported controller {name} and its closed-loop demo, built against the fsmc C runtime.
# {provenance(sc)}
#
#   cmake -S . -B build [-DFSMC_RUNTIME_DIR=/path/to/runtime] [-DFSMC_USE_FLOAT=ON]
#   cmake --build build && ./build/main_{name} > {name}.csv
#
# In a vehicle project: add_subdirectory(<this dir>) and link {name}_config (it brings fsmc::fsmc).
# The runtime comes from FSMC_RUNTIME_DIR (add_subdirectory; default: the sources of the fuzzysmc
# installation that made this export), or find_package(fsmc) when that is empty; a parent project
# that already defines fsmc::fsmc is used as it is (several exports).
cmake_minimum_required(VERSION 3.15)
project({name}_fsmc C)

set(FSMC_RUNTIME_DIR "{default}" CACHE PATH
    "fsmc runtime sources (fuzzysmc's runtime/ directory); empty: find_package(fsmc)")

if(NOT TARGET fsmc::fsmc)
  if(FSMC_RUNTIME_DIR AND EXISTS "${{FSMC_RUNTIME_DIR}}/CMakeLists.txt")
    if(NOT DEFINED FSMC_WERROR)
      set(FSMC_WERROR OFF) # a user's compiler may warn where the runtime's CI compilers do not
    endif()
    add_subdirectory("${{FSMC_RUNTIME_DIR}}" "${{CMAKE_BINARY_DIR}}/fsmc_runtime")
  else()
    find_package(fsmc 0.1 CONFIG REQUIRED) # fsmc_DIR: $(python -m fuzzysmc --cmake-dir)
  endif()
endif()

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

# The configuration: const data only, every symbol prefixed with {name}_.
add_library({name}_config STATIC {name}_config.c)
target_include_directories({name}_config PUBLIC ${{CMAKE_CURRENT_SOURCE_DIR}})
target_link_libraries({name}_config PUBLIC fsmc::fsmc)

# Host demo: the controller in closed loop with the runtime's plant model, CSV on stdout.
add_executable(main_{name} main_{name}.c)
target_link_libraries(main_{name} PRIVATE {name}_config fsmc::fsmc_sim)

foreach(tgt {name}_config main_{name})
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    # no FMA contraction: the same roundings as the Python reference
    target_compile_options(${{tgt}} PRIVATE -Wall -Wextra -Wpedantic -ffp-contract=off)
  elseif(MSVC)
    target_compile_options(${{tgt}} PRIVATE /W4 /fp:precise)
  endif()
endforeach()
"""


# --------------------------------------------------------------------------------------------------
# Public entry points
# --------------------------------------------------------------------------------------------------


def export_c(
    scenario: Scenario,
    out_dir: str | os.PathLike[str],
    name: str | None = None,
    *,
    noise: NoiseMode = "data",
    runtime_dir: str | os.PathLike[str] | None = None,
) -> list[Path]:
    """Export the scenario's controller as C data for the fsmc runtime, with a closed-loop demo.

    Parameters
    ----------
    scenario
        A scenario the C backend can run (controller kind ``smc``, ``fsmc`` or ``pid``, no
        python-only plant or sensor features).
    out_dir
        The export directory, written atomically; an existing fuzzysmc output directory there is
        replaced, anything else is refused.
    name
        Prefix of every generated C symbol and file (a C identifier); default: the scenario name
        made into one.
    noise
        ``"data"``: the demo replays the disturbance noise Python draws from the scenario's seed
        (its output matches ``fuzzysmc.simulate(scenario, backend="python")``); ``"off"``: no noise
        (it matches a run with ``disturbance.sigma = 0``).
    runtime_dir
        The runtime sources the CMakeLists points to by default (see :func:`find_runtime`).

    Returns
    -------
    list of Path
        The files written, inside ``out_dir``.

    Raises
    ------
    ExportError
        Python-only controller or feature, invalid ``name``, too long a noise record.
    fuzzysmc.rundir.RunDirError
        ``out_dir`` exists and is not a fuzzysmc output directory.
    """
    if noise not in ("data", "off"):
        raise ExportError(f"noise must be 'data' or 'off', not {noise!r}")
    sym = default_name(scenario.name) if name is None else name
    problem = c_identifier_problem(sym)
    if problem is not None:
        raise ExportError(f"name: {problem}")
    _check_exportable(scenario)
    timing = scenario.simulation.timing
    cfg = cbackend.controller_config(scenario.controller, timing.dt)
    is_pid = cfg["kind"] == "pid"
    tuners = [] if is_pid else [w for w in TUNERS if cfg.get(w) is not None]
    runtime = _runtime_for_export(runtime_dir)

    texts = {
        f"{sym}_config.h": config_h(scenario, sym, tuners, is_pid),
        f"{sym}_config.c": config_c(scenario, sym, cfg, tuners),
        f"main_{sym}.c": main_c(scenario, sym, is_pid, noise),
        "CMakeLists.txt": _cmake(scenario, sym, runtime),
        "scenario.toml": scenario_toml(scenario),
    }
    symbols = [f"{sym}_{w}" for w in tuners]
    symbols += [f"{sym}_pid_cfg" if is_pid else f"{sym}_smc_cfg", f"{sym}_dt"]
    dest = Path(out_dir)
    with atomic_dir(dest) as tmp:
        for fname, text in texts.items():
            (tmp / fname).write_text(text, encoding="utf-8")
        manifest = base_manifest(
            EXPORT_KIND,
            backend="c",
            extra={
                "name": sym,
                "scenario": scenario.name,
                "scenario_sha256": scenario.digest(),
                "controller": scenario.controller.label,
                "noise": noise if scenario.disturbance.sigma != 0.0 else "none",
                "symbols": symbols,
                "runtime_dir": str(runtime),
                "files": sorted([*texts, "manifest.json"]),
                "generator": f"fuzzysmc {__version__}",
            },
        )
        write_json(tmp / "manifest.json", manifest)
    return [dest / f for f in sorted([*texts, "manifest.json"])]
