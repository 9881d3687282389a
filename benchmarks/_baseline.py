"""The C runtime to compare against ("before"): built once from a git revision of this repository,
or a library file given by path, so that a benchmark measures before and after in the same run.

``FUZZYSMC_BENCH_BASELINE`` (``benchmarks/run.py --baseline``) names it: a git revision (default
:data:`BASELINE_REV`, the runtime before the batch-throughput work), the path of a
``libfsmc_sim_shared`` (with its ``fsmc_sim.cdef`` beside it), or ``none``. A revision is built
with its own CMake files under ``results/.baseline/<rev>/`` (reused by later runs).
"""

from __future__ import annotations

import io
import os
import subprocess
import tarfile
from pathlib import Path

from _common import ROOT

from fuzzysmc.native import CLib, build_library, load_library
from fuzzysmc.native.loader import LIB_NAMES, CBackendUnavailable

BASELINE_REV = "78aca4a"
"""main before the batch-throughput change (same ABI, same results, slower loop)."""

_CACHE: dict[str, tuple[CLib | None, str]] = {}


def _git(*args: str) -> subprocess.CompletedProcess[bytes]:
    return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, check=False)


def _build(rev: str) -> Path:
    dest = ROOT / "results" / ".baseline" / rev
    for name in LIB_NAMES:
        hits = sorted((dest / "build").rglob(name)) if (dest / "build").is_dir() else []
        if hits:
            return hits[0]
    src = dest / "src"
    arch = _git("archive", "--format=tar", rev, "runtime")
    if arch.returncode != 0:
        raise RuntimeError(f"git archive {rev} runtime failed: {arch.stderr.decode().strip()}")
    src.mkdir(parents=True, exist_ok=True)
    with tarfile.open(fileobj=io.BytesIO(arch.stdout)) as tar:  # our own git archive
        try:
            tar.extractall(src, filter="data")
        except TypeError:  # Python < 3.11.4: no extraction filters
            tar.extractall(src)  # noqa: S202
    return build_library(dest / "build", source_dir=src / "runtime")


def baseline_library() -> tuple[CLib | None, str]:
    """(the baseline library or None, what it is / why there is none)."""
    spec = os.environ.get("FUZZYSMC_BENCH_BASELINE", BASELINE_REV).strip()
    if spec in _CACHE:
        return _CACHE[spec]
    result: tuple[CLib | None, str]
    if spec in ("", "none"):
        result = (None, "no baseline (--baseline none)")
    elif Path(spec).is_file():
        result = (load_library(spec), f"the library {spec}")
    else:
        parsed = _git("rev-parse", "--short", f"{spec}^{{commit}}")
        if parsed.returncode != 0:
            result = (None, f"baseline {spec!r}: not a git revision of {ROOT} nor a file")
        else:
            rev = parsed.stdout.decode().strip()
            try:
                result = (load_library(_build(rev)), f"the runtime of git {rev}, built here")
            except (RuntimeError, CBackendUnavailable, OSError) as exc:
                result = (None, f"baseline {rev} could not be built: {exc}")
    _CACHE[spec] = result
    return result
