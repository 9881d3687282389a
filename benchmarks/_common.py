"""Shared helpers of the benchmarks: timing, tables, compiling the benchmarks' own C programs."""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
RUNTIME = ROOT / "runtime"
C_DIR = HERE / "c"
CC = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
# The runtime's own flags (runtime/CMakeLists.txt, Release): no FMA contraction, C99.
CFLAGS = ["-std=c99", "-O2", "-ffp-contract=off", "-Wall", "-Wextra", "-Wpedantic"]


@dataclass
class Row:
    """One measured line of a table: ``value`` in ``unit`` (larger is better unless ``lower``)."""

    name: str
    value: float
    unit: str
    note: str = ""


@dataclass
class Table:
    """A benchmark table: rows, the baseline row's name, and how ratios read."""

    title: str
    rows: list[Row] = field(default_factory=list)
    baseline: str = ""
    lower_is_better: bool = False
    notes: list[str] = field(default_factory=list)

    def add(self, name: str, value: float, unit: str, note: str = "") -> Row:
        row = Row(name, value, unit, note)
        self.rows.append(row)
        return row

    def value(self, name: str) -> float:
        for r in self.rows:
            if r.name == name:
                return r.value
        return math.nan

    def markdown(self) -> str:
        base = self.value(self.baseline) if self.baseline else math.nan
        head = f"vs {self.baseline}" if self.baseline else "ratio"
        lines = [
            f"### {self.title}",
            "",
            f"| | value | unit | {head} | note |",
            "|---|---:|---|---:|---|",
        ]
        for r in self.rows:
            if math.isfinite(base) and math.isfinite(r.value) and r.value > 0 and base > 0:
                ratio = r.value / base if self.lower_is_better else base / r.value
                ratio_txt = f"{ratio:.3g}×"
            else:
                ratio_txt = "–"
            lines.append(f"| {r.name} | {fmt(r.value)} | {r.unit} | {ratio_txt} | {r.note} |")
        if self.baseline:
            meaning = "time / baseline time" if self.lower_is_better else "baseline rate / rate"
            lines.append("")
            lines.append(f"Ratio = {meaning} (> 1: slower than {self.baseline}).")
        for n in self.notes:
            lines.append("")
            lines.append(n)
        return "\n".join(lines)


def fmt(v: float) -> str:
    """A number with 3-4 significant digits, engineering style for large ones."""
    if not math.isfinite(v):
        return "n/a"
    a = abs(v)
    if a >= 1e5 or (a < 1e-3 and a > 0):
        return f"{v:.3e}"
    if a >= 100:
        return f"{v:,.0f}"
    return f"{v:.3g}"


def best_time(fn: Callable[[], object], *, repeat: int = 3, min_time: float = 0.0) -> float:
    """Best wall time (s) of ``repeat`` calls of ``fn`` (each repeated until ``min_time``)."""
    best = math.inf
    for _ in range(max(1, repeat)):
        n = 0
        t0 = time.perf_counter()
        while True:
            fn()
            n += 1
            dt = time.perf_counter() - t0
            if dt >= min_time:
                break
        best = min(best, dt / n)
    return best


def compile_c(
    sources: Sequence[Path | str],
    out: Path,
    *,
    defines: Sequence[str] = (),
    includes: Sequence[Path] = (),
    flags: Sequence[str] | None = None,
    link: bool = True,
) -> Path:
    """Compile with the system compiler (raises ``RuntimeError`` with its output on failure)."""
    if CC is None:
        raise RuntimeError("no C compiler (set CC)")
    cmd = [CC, *(CFLAGS if flags is None else flags)]
    cmd += [f"-D{d}" for d in defines]
    cmd += [f"-I{p}" for p in (RUNTIME / "include", *includes)]
    cmd += [str(s) for s in sources]
    cmd += ["-o", str(out)]
    if link:
        cmd.append("-lm")
    else:
        cmd.insert(1, "-c")
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"compilation failed: {' '.join(cmd)}\n{proc.stderr}")
    return out


def runtime_sources(*names: str) -> list[Path]:
    """Runtime sources by stem (``fis``, ``smc``, ...), or all of them."""
    src = RUNTIME / "src"
    if not names:
        return sorted(src.glob("*.c"))
    return [src / f"{n}.c" for n in names]


def optional_import(name: str) -> object | None:
    """The module, or ``None`` when it is not installed (or fails to import)."""
    import importlib

    try:
        return importlib.import_module(name)
    except Exception:  # a broken optional install must not stop the benchmark
        return None


def best_times(cases: dict[str, Callable[[], object]], *, rounds: int = 5) -> dict[str, float]:
    """Best wall time (s) of each case over ``rounds`` rounds that call every case once in turn:
    interleaved, so that the cases compared see the same machine load."""
    best = dict.fromkeys(cases, math.inf)
    for _ in range(max(1, rounds)):
        for name, fn in cases.items():
            t0 = time.perf_counter()
            fn()
            best[name] = min(best[name], time.perf_counter() - t0)
    return best
