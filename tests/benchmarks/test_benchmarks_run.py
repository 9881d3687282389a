"""The benchmark command keeps working (no timing is asserted: speed lives in benchmarks/)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_quick_benchmarks_run_every_part(tmp_path: Path) -> None:
    out = tmp_path / "results.md"
    proc = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "run.py"), "--quick", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    report = out.read_text(encoding="utf-8")
    for part in ("(a)", "(b)", "(c)", "(d)", "(e)", "(f)"):
        assert f"### {part}" in report, part
        # a part that raised is reported as "### (x) failed"; optional peers may be absent
        assert f"### {part} failed" not in report, report[report.find(f"### {part}") :][:600]
    # (c) before and after: the baseline runtime (built from git) gives the same metrics
    if "Not measured:" not in report[report.find("before and after") :][:2000]:
        assert "metrics bit-identical: yes" in report
        assert "metrics bit-identical: NO" not in report
