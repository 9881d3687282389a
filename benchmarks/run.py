"""fuzzysmc benchmarks: one command, one Markdown report of ratios measured in the same run.

    python benchmarks/run.py            # full run (a few minutes), writes results/benchmarks.md
    python benchmarks/run.py --quick    # small sizes, < 60 s: writes results/benchmarks-quick.md
    python benchmarks/run.py --update   # full run, and rewrite the tracked benchmarks/results.md
    python benchmarks/run.py --only a,d --out /tmp/bench.md
    python benchmarks/run.py --out benchmarks/results.md   # update the report kept in the sources
    python benchmarks/run.py --only c --baseline main      # (c) before (main's runtime) and after

Parts (docs/benchmarks.md): (a) FIS evaluation, (b) one 10^5-step closed loop, (c) batch
throughput, before and after against a baseline runtime built from git (``--baseline``), and the
tune-suite projected from it, (d) embedded cost of a controller step, (e) the compiled plan (fixed cost per
``simulate`` call, the paper's 60 s run against a hand-written C loop), (f) tuning throughput
and the projected ``tune-suite`` time (``bench_tune.py --full`` measures it), and the wall time
of ``fuzzysmc reproduce`` (full run only). Optional baselines (scikit-fuzzy, simpful, pyfuzzylite,
opensmc, python-control) are measured when installed and listed as missing otherwise. Every
ratio compares numbers taken in this run, on this machine; the header records the machine and
its load.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _baseline import BASELINE_REV
from _common import CC, ROOT, Table, fmt

import fuzzysmc
from fuzzysmc import cbackend, native


def _header(quick: bool) -> list[str]:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    cc = "none"
    if CC:
        cc = subprocess.run([CC, "--version"], capture_output=True, text=True).stdout.splitlines()[
            0
        ]
    commit = subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True, text=True
    ).stdout.strip()
    load = os.getloadavg() if hasattr(os, "getloadavg") else (math.nan,) * 3
    import numpy as np

    lib = native.load_library().path if cbackend.available() else "not built"
    return [
        "# fuzzysmc benchmarks",
        "",
        f"`python benchmarks/run.py{' --quick' if quick else ''}` — {time.strftime('%Y-%m-%d %H:%M')}, "
        f"fuzzysmc {fuzzysmc.__version__} (git {commit or '?'}).",
        "",
        f"Machine: {cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}; "
        f"Python {platform.python_version()}, NumPy {np.__version__}; {cc}; "
        f"load average at start {load[0]:.2f}.",
        f"C library: `{lib}`.",
        "",
    ]


def _reproduce(quick: bool) -> tuple[float, str]:
    if quick:
        return math.nan, "not run with --quick"
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        proc = subprocess.run(
            [
                sys.executable,
                "-c",
                "import sys; from fuzzysmc.cli import main; sys.exit(main(sys.argv[1:]))",
                "reproduce",
                "--out",
                str(Path(tmp) / "paper"),
                "--quiet",
            ],
            capture_output=True,
            text=True,
        )
        secs = time.perf_counter() - t0
    if proc.returncode != 0:
        return math.nan, f"failed ({proc.stderr.strip().splitlines()[-1:]})"
    m = re.search(r"\(simulate[^)]*\)", proc.stdout)
    return secs, m.group(0) if m else ""


def _targets(tables: dict[str, Table], repro: tuple[float, str]) -> Table:
    t = Table("Targets")
    rows: list[tuple[str, float, str, bool | None]] = []
    if "b" in tables:
        b = tables["b"]
        r = b.value("fuzzysmc c (Python API), FSMC") / b.value("hand-written C, FSMC")
        rows.append(("single run / hand-written C loop (FSMC) <= 1.5", r, "x", r <= 1.5))
    if "b" in tables:
        b = tables["b"]
        v = b.value("fuzzysmc python, FSMC")
        rows.append(("python backend, one FSMC run <= 2 s per 1e5 steps", v, "s", v <= 2.0))
        for peer in ("python-control", "opensmc"):
            r = v / b.value(f"{peer}, FSMC")
            ok = r <= 1.0 if math.isfinite(r) else None
            rows.append((f"python backend / {peer} (FSMC) <= 1", r, "x", ok))
        lim = b.value("plain-float limit, FSMC")
        rows.append(
            ("python backend / plain-float limit (FSMC), for reference", v / lim, "x", None)
        )
        extra = b.value("simulator overhead per step, user controller on arrays")
        rows.append(
            (
                "user controller (custom_controller shape): simulator overhead per step <= 5 µs",
                extra,
                "s",
                extra <= 5e-6 if math.isfinite(extra) else None,
            )
        )
    if "a" in tables:
        a = tables["a"]
        r = a.value("plain-float Python, hand-written") / a.value("fuzzysmc Python scalar")
        rows.append(("FuzzySystem.evaluate / plain float <= 2", r, "x", r <= 2.0))
    if "e" in tables:
        e = tables["e"]
        v = e.value("fixed cost of simulate (1 s: call - bare C)")
        rows.append(("fixed cost of one simulate call <= 50 µs", v, "s", v <= 50e-6))
        r = e.value("fuzzysmc.simulate(backend='c'), FSMC, 60 s") / e.value(
            "hand-written C loop, FSMC, 60 s"
        )
        rows.append(("60 s FSMC run / hand-written C loop <= 1.2", r, "x", r <= 1.2))
    if "c" in tables:
        v = tables["c"].value("FSMC, N = 10,000, 2 threads, substeps = 1")
        rows.append(("batch >= 3e7 plant+controller steps/s (2 threads)", v, "steps/s", v >= 3e7))
    if "a" in tables:
        a = tables["a"]
        v = max(a.value("fuzzysmc C batch, 1 thread"), a.value("fuzzysmc C batch, 2 threads"))
        rows.append(("FIS batch >= 1e8 evaluations/s", v, "eval/s", v >= 1e8))
    if "d" in tables:
        d = tables["d"]
        v = d.value("combined FSMC step (3 tuners, gate open), double, -O2")
        heap = d.value("heap allocations (init + 1000 steps)")
        rows.append(
            (
                "combined FSMC step <= 500 instructions",
                v,
                "instructions",
                v <= 500 if math.isfinite(v) else None,
            )
        )
        rows.append(("zero heap use", heap, "allocs", heap == 0 if math.isfinite(heap) else None))
    rows.append(
        (
            "fuzzysmc reproduce < 15 s",
            repro[0],
            "s",
            repro[0] < 15 if math.isfinite(repro[0]) else None,
        )
    )
    for name, value, unit, ok in rows:
        verdict = ("not measured" if not math.isfinite(value) else "–") if ok is None else ""
        verdict = verdict or ("met" if ok else "not met")
        t.add(name, value, unit, verdict)
    if repro[1]:
        t.notes.append(f"reproduce: {repro[1]}.")
    return t


def default_out(quick: bool) -> Path:
    """Where the report goes unless ``--out`` says otherwise: under ``results/``, never over the
    report kept in the sources (``benchmarks/results.md``)."""
    return ROOT / "results" / ("benchmarks-quick.md" if quick else "benchmarks.md")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes (< 60 s), for CI")
    ap.add_argument(
        "--only", default="a,b,c,d,e,f", help="comma-separated parts (default: a,b,c,d,e,f)"
    )
    ap.add_argument(
        "--out",
        type=Path,
        default=None,
        help="Markdown report (default: results/benchmarks.md, with --quick "
        "results/benchmarks-quick.md; never the tracked file unless --update)",
    )
    ap.add_argument(
        "--update", action="store_true", help="write the tracked benchmarks/results.md instead"
    )
    ap.add_argument(
        "--baseline",
        default=None,
        help="the runtime of the 'before' rows of (c): a git revision (default "
        f"{BASELINE_REV}, built once under results/.baseline/), a libfsmc_sim_shared path, "
        "or none",
    )
    args = ap.parse_args(argv)
    if args.baseline is not None:
        os.environ["FUZZYSMC_BENCH_BASELINE"] = args.baseline
    if args.out is None:
        args.out = ROOT / "benchmarks" / "results.md" if args.update else default_out(args.quick)
    if not cbackend.available():
        print("error: the C runtime is not built (pip install -e . compiles it)", file=sys.stderr)
        return 2
    import bench_batch
    import bench_embedded
    import bench_fis
    import bench_loop
    import bench_plan
    import bench_tune

    parts = {
        "a": bench_fis,
        "b": bench_loop,
        "c": bench_batch,
        "d": bench_embedded,
        "e": bench_plan,
        "f": bench_tune,
    }
    chosen = [p.strip() for p in args.only.split(",") if p.strip()]
    bad = [p for p in chosen if p not in parts]
    if bad:
        print(f"error: unknown parts {bad} (choose from a, b, c, d, e, f)", file=sys.stderr)
        return 2
    out = _header(args.quick)
    print("\n".join(out), flush=True)
    tables: dict[str, Table] = {}
    t_start = time.perf_counter()
    for p in chosen:
        t0 = time.perf_counter()
        try:
            table = parts[p].run(args.quick)
        except Exception as exc:  # report and go on with the other parts
            table = Table(f"({p}) failed")
            table.notes.append(f"{type(exc).__name__}: {exc}")
        table.notes.append(f"_Measured in {time.perf_counter() - t0:.1f} s._")
        tables[p] = table
        text = table.markdown()
        print(text + "\n", flush=True)
        out += [text, ""]
    repro = _reproduce(args.quick) if "b" in chosen else (math.nan, "part b not selected")
    summary = _targets(tables, repro)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else math.nan
    summary.notes.append(
        f"Total {time.perf_counter() - t_start:.1f} s; load average at the end {fmt(load)}."
    )
    text = summary.markdown()
    print(text)
    out += [text, ""]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_name(f".{args.out.name}.tmp")
    tmp.write_text("\n".join(out), encoding="utf-8")
    tmp.replace(args.out)
    print(f"\nreport written to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
