"""Measure the numbers the README states and write them into its generated block.

    python scripts/readme_numbers.py            # measure, print the block
    python scripts/readme_numbers.py --write    # and replace the block in README.md
    python scripts/readme_numbers.py --suite    # also time the suite (minutes)

The block sits between ``<!-- readme-numbers:begin -->`` and ``<!-- readme-numbers:end -->`` in
``README.md``; every number in it was measured by this script, with the machine (cores, CPU, load
average before and after) and the date it ran on. A time depends on the machine and on what else
runs on it: the block says both. Run it from the repository root, with the environment's
``fuzzysmc`` first on ``PATH`` (``source .venv/bin/activate``). Everything is written to a
temporary directory.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
BEGIN = "<!-- readme-numbers:begin -->"
END = "<!-- readme-numbers:end -->"
MC_RUNS = 1000


def _fuzzysmc() -> list[str]:
    exe = shutil.which("fuzzysmc")
    return [exe] if exe else [sys.executable, "-m", "fuzzysmc"]


def _timed(args: list[str], cwd: Path) -> float:
    """Wall-clock seconds of one command (its output discarded; a failure stops the script)."""
    t0 = time.perf_counter()
    subprocess.run(
        [*_fuzzysmc(), *args],
        cwd=cwd,
        check=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    return time.perf_counter() - t0


def _cpu() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _load() -> float:
    return os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")


def measure(suite: bool) -> dict[str, object]:
    """Every number of the block (see the module docstring)."""
    from fuzzysmc.suite.definition import SUITE_SCENARIOS

    out: dict[str, object] = {
        "date": datetime.date.today().isoformat(),
        "cores": os.cpu_count(),
        "cpu": _cpu(),
        "load_before": _load(),
        "examples": sorted(p.name for p in (ROOT / "examples").glob("*.py")),
        "suite_scenarios": len(SUITE_SCENARIOS),
    }
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        out["reproduce_s"] = _timed(["reproduce", "--out", "paper"], work)
        out["mc_s"] = _timed(
            ["montecarlo", "montecarlo_paper", "--runs", str(MC_RUNS), "--out", "mc", "--quiet"],
            work,
        )
        summary = json.loads((work / "mc" / "summary.json").read_text(encoding="utf-8"))
        smc = summary["controllers"]["smc"]
        out["mc_smc_failure"] = smc["failure_rate"]
        out["mc_smc_ci"] = smc["failure_rate_ci95"]
        if suite:
            out["suite_s"] = _timed(["suite", "--out", "suite"], work)
    out["load_after"] = _load()
    return out


def block(n: dict[str, object]) -> str:
    """The README's generated block from the measured numbers ``n``."""
    lo, hi = n["mc_smc_ci"]  # type: ignore[misc]
    examples = n["examples"]
    assert isinstance(examples, list)
    lines = [
        BEGIN,
        f"Measured by `python scripts/readme_numbers.py --write` on {n['date']}: {n['cores']} "
        f"cores ({n['cpu']}), load average {n['load_before']:.1f} before and "
        f"{n['load_after']:.1f} after (other work on the machine slows every time below).",
        "",
        "| what | measured |",
        "|---|---|",
        f"| `fuzzysmc reproduce` (480 runs, 16 figures) | {n['reproduce_s']:.0f} s |",
        f"| `fuzzysmc montecarlo montecarlo_paper --runs {MC_RUNS}` | {n['mc_s']:.0f} s; SMC "
        f"failure rate {100 * float(n['mc_smc_failure']):.1f} % (Wilson 95 % "  # type: ignore[arg-type]
        f"[{100 * lo:.1f}, {100 * hi:.1f}] %) |",
        f"| `fuzzysmc suite` scenarios | {n['suite_scenarios']} |",
    ]
    if "suite_s" in n:
        lines.append(
            f"| `fuzzysmc suite` (100 runs per scenario) | {float(n['suite_s']) / 60:.1f} min |"
        )  # type: ignore[arg-type]
    lines += [
        f"| examples (`examples/`) | {len(examples)}: {', '.join(f'`{e}`' for e in examples)} |",
        END,
    ]
    return "\n".join(lines)


def write(text: str) -> None:
    """Replace the block of ``README.md`` with ``text`` (atomically)."""
    readme = README.read_text(encoding="utf-8")
    pattern = re.compile(re.escape(BEGIN) + r".*?" + re.escape(END), re.DOTALL)
    if not pattern.search(readme):
        raise SystemExit(f"{README}: no {BEGIN} ... {END} block")
    tmp = README.with_suffix(".md.tmp")
    tmp.write_text(pattern.sub(lambda _: text, readme), encoding="utf-8")
    tmp.replace(README)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--write", action="store_true", help="replace the block in README.md")
    p.add_argument("--suite", action="store_true", help="also time fuzzysmc suite (minutes)")
    args = p.parse_args(argv)
    text = block(measure(args.suite))
    print(text)
    if args.write:
        write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
