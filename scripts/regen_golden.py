#!/usr/bin/env python3
"""Regenerate the golden metrics of the regression test (the only writer of the golden files).

Run it after a deliberate change of the numerics, check the diff of
``tests/regression/golden/paper_metrics.json`` and say in the commit why the numbers moved:

    .venv/bin/python scripts/regen_golden.py
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
from tests.regression import paper_cases  # noqa: E402

import fuzzysmc  # noqa: E402


def main() -> int:
    data = {
        "_about": {
            "written_by": "scripts/regen_golden.py (do not edit by hand)",
            "fuzzysmc_version": fuzzysmc.__version__,
            "numpy": np.__version__,
            "backend": paper_cases.BACKEND,
            "overrides": paper_cases.OVERRIDES,
        },
        "cases": paper_cases.compute(),
    }
    paper_cases.GOLDEN.parent.mkdir(parents=True, exist_ok=True)
    tmp = paper_cases.GOLDEN.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    tmp.replace(paper_cases.GOLDEN)
    print(f"wrote {paper_cases.GOLDEN.relative_to(ROOT)} ({len(data['cases'])} cases)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
