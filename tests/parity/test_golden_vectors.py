"""The C tests replay golden vectors generated from the Python reference (runtime/tests/test_vectors.c).

This test regenerates them in memory and compares with the committed file, so a change of the Python
reference that is not carried to the vectors (and so to the C side) fails here.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_committed_vectors_match_the_python_reference(tmp_path: Path) -> None:
    spec = importlib.util.spec_from_file_location(
        "gen_vectors", ROOT / "scripts" / "gen_vectors.py"
    )
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    out = tmp_path / "golden_vectors.h"
    assert mod.main(out) == 0
    committed = ROOT / "runtime" / "tests" / "vectors" / "golden_vectors.h"
    assert out.read_text(encoding="utf-8") == committed.read_text(encoding="utf-8"), (
        "golden vectors are stale: run `.venv/bin/python scripts/gen_vectors.py`"
    )
