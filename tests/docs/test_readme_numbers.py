"""The README's measured numbers come from ``scripts/readme_numbers.py``: its block is there, the
counts in it are today's, and the script writes the block it prints (only the block)."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

from fuzzysmc.suite import SUITE_SCENARIOS

ROOT = Path(__file__).resolve().parents[2]


def _script():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location(
        "readme_numbers", ROOT / "scripts" / "readme_numbers.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_readme_block_counts_what_is_there_today() -> None:
    rn = _script()
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    m = re.search(re.escape(rn.BEGIN) + "(.*?)" + re.escape(rn.END), text, re.DOTALL)
    assert m, "README.md has no generated numbers block"
    body = m.group(1)
    assert f"| `fuzzysmc suite` scenarios | {len(SUITE_SCENARIOS)} |" in body
    examples = sorted(p.name for p in (ROOT / "examples").glob("*.py"))
    assert f"| examples (`examples/`) | {len(examples)}: " in body
    assert "load average" in body and "cores" in body  # the conditions of every time


def test_the_script_writes_only_its_block(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    rn = _script()
    n = {
        "date": "2026-01-01",
        "cores": 2,
        "cpu": "x",
        "load_before": 1.0,
        "load_after": 2.0,
        "examples": ["a.py"],
        "suite_scenarios": 3,
        "reproduce_s": 12.3,
        "mc_s": 45.6,
        "mc_smc_failure": 0.208,
        "mc_smc_ci": [0.184, 0.234],
    }
    block = rn.block(n)
    assert "20.8 % (Wilson 95 % [18.4, 23.4] %)" in block and "| 12 s |" in block
    readme = tmp_path / "README.md"
    readme.write_text(f"before\n{rn.BEGIN}\nold\n{rn.END}\nafter\n")
    monkeypatch.setattr(rn, "README", readme)
    rn.write(block)
    assert readme.read_text() == f"before\n{block}\nafter\n"
