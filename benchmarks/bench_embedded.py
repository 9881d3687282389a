"""(d) Embedded cost of the controller: instructions per step (valgrind callgrind, repeatable), heap
use, struct sizes, stack and object code size, for double and float.

The controller is the export-c configuration of ``paper_case1_fsmc_all`` (the paper's slope,
intercept and gain tuners: 3 + 3 terms, 9 + 9 rules; 3 terms, 3 rules) driven by
``c/step_cost.c`` through a sweep of the phase plane that crosses every membership branch. The
worst case forces the intercept gate open (``FSMC_GATE_ALWAYS``); the scenario's own gate
(``current``) skips the intercept tuner in half of the phase plane.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
from pathlib import Path

from _common import C_DIR, RUNTIME, Table, compile_c, runtime_sources

import fuzzysmc
from fuzzysmc.export import export_c

N_STEPS = 20_000


def _callgrind(exe: Path, mode: str, n: int, tmp: Path) -> float:
    out = tmp / f"cg.{exe.name}.{mode}"
    proc = subprocess.run(
        [
            "valgrind",
            "--tool=callgrind",
            f"--callgrind-out-file={out}",
            "--toggle-collect=fsmc_smc_step",
            str(exe),
            mode,
            str(n),
        ],
        capture_output=True,
        text=True,
    )
    m = re.search(r"Collected\s*:\s*(\d+)", proc.stderr)
    if m is None:
        raise RuntimeError(f"callgrind failed: {proc.stderr[-500:]}")
    return int(m.group(1)) / n


def _heap(exe: Path, tmp: Path) -> str:
    proc = subprocess.run(
        ["valgrind", "--tool=memcheck", str(exe), "fsmc", "1000"], capture_output=True, text=True
    )
    m = re.search(r"total heap usage: ([\d,]+) allocs", proc.stderr)
    return m.group(1).replace(",", "") if m else "?"


def _text_size(obj: Path) -> int:
    proc = subprocess.run(["size", str(obj)], capture_output=True, text=True, check=True)
    return int(proc.stdout.splitlines()[1].split()[0])


def run(quick: bool) -> Table:
    table = Table(
        "(d) Embedded cost of one controller step (x86-64, gcc, export of paper_case1_fsmc_all)"
    )
    n = 2_000 if quick else N_STEPS
    have_valgrind = shutil.which("valgrind") is not None
    with tempfile.TemporaryDirectory() as tmpdir:
        tmp = Path(tmpdir)
        export_c(
            fuzzysmc.load_scenario("paper_case1_fsmc_all"), tmp / "exp", name="bench", noise="off"
        )
        for real, defines in (("double", []), ("float", ["FSMC_USE_FLOAT=1"])):
            exe = compile_c(
                [
                    C_DIR / "step_cost.c",
                    tmp / "exp" / "bench_config.c",
                    *runtime_sources("fis", "nominal", "smc", "pid"),
                ],
                tmp / f"step_cost_{real}",
                defines=defines,
                includes=[tmp / "exp"],
            )
            if have_valgrind:
                for mode, label in (
                    ("fsmc", "combined FSMC step (3 tuners, gate open)"),
                    ("smc", "conventional SMC step"),
                ):
                    table.add(
                        f"{label}, {real}, -O2",
                        _callgrind(exe, mode, n, tmp),
                        "instructions",
                        "callgrind Ir / step",
                    )
                if real == "double":
                    table.add(
                        "heap allocations (init + 1000 steps)",
                        float(_heap(exe, tmp)),
                        "allocs",
                        "valgrind memcheck",
                    )
            sizes = dict(
                line.split()
                for line in subprocess.run(
                    [str(exe), "sizes"], capture_output=True, text=True, check=True
                ).stdout.splitlines()
            )
            for struct in ("fsmc_smc_t", "fsmc_smc_cfg_t", "fsmc_fis_t", "fsmc_fis_mu_t"):
                note = {
                    "fsmc_smc_t": "controller state (RAM)",
                    "fsmc_smc_cfg_t": "copied into fsmc_smc_t",
                    "fsmc_fis_t": "one tuner's const data (flash)",
                    "fsmc_fis_mu_t": "stack scratch",
                }[struct]
                table.add(f"sizeof({struct}), {real}", float(sizes[struct]), "bytes", note)
            for opt in ("-O2", "-Os"):
                flags = ["-std=c99", opt, "-ffp-contract=off", "-fstack-usage"]
                total = 0
                for src in runtime_sources("fis", "nominal", "smc"):
                    obj = compile_c(
                        [src],
                        tmp / f"{src.stem}_{real}{opt}.o",
                        defines=defines,
                        flags=flags,
                        link=False,
                    )
                    total += _text_size(obj)
                su = (
                    (tmp / f"smc_{real}{opt}.su").read_text()
                    if (tmp / f"smc_{real}{opt}.su").exists()
                    else ""
                )
                stack = re.search(r"fsmc_smc_step\s+(\d+)", su)
                table.add(
                    f"code size fis.o + smc.o, {real}, {opt}",
                    float(total),
                    "bytes",
                    f".text; fsmc_smc_step stack {stack.group(1) if stack else '?'} B (-fstack-usage)",
                )
            data = compile_c(
                [tmp / "exp" / "bench_config.c"],
                tmp / f"cfg_{real}.o",
                defines=defines,
                flags=["-std=c99", "-O2"],
                link=False,
                includes=[tmp / "exp"],
            )
            proc = subprocess.run(
                ["size", "-A", str(data)], capture_output=True, text=True, check=True
            )
            ro = sum(
                int(ln.split()[1])
                for ln in proc.stdout.splitlines()
                if ln.startswith((".rodata", ".data"))
            )
            table.add(
                f"exported configuration data, {real}",
                float(ro),
                "bytes",
                "3 FIS + smc_cfg + dt (.rodata/.data)",
            )
    if not have_valgrind:
        table.notes.append("valgrind not installed: instruction counts and heap use not measured.")
    fsmc = table.value("combined FSMC step (3 tuners, gate open), double, -O2")
    table.notes.append(
        f"Target: combined FSMC step <= 500 instructions with zero heap use: {fsmc:.0f} instructions, "
        f"{table.value('heap allocations (init + 1000 steps)'):.0f} heap allocations."
    )
    table.notes.append(f"Runtime sources: {RUNTIME / 'src'}.")
    return table
