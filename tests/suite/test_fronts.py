"""The leaderboard's Pareto fronts on IAE and chattering, checked against their definition."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from fuzzysmc.suite.leaderboard import _rank


def _row(name: str, iae: float, chat: float, failures: int = 0) -> dict[str, Any]:
    return {
        "controller": name,
        "failures": failures,
        "metrics": {"iae": {"mean": iae}, "chattering": {"mean": chat}},
    }


def _dominates(a: dict[str, Any], b: dict[str, Any]) -> bool:
    va = (a["metrics"]["iae"]["mean"], a["metrics"]["chattering"]["mean"])
    vb = (b["metrics"]["iae"]["mean"], b["metrics"]["chattering"]["mean"])
    return all(x <= y for x, y in zip(va, vb, strict=True)) and va != vb


def test_a_hand_made_board() -> None:
    rows = [
        _row("fast_noisy", 50.0, 200.0),
        _row("slow_quiet", 100.0, 20.0),
        _row("middle", 70.0, 60.0),
        _row("worse_than_middle", 80.0, 70.0),
        _row("failed", 10.0, 1.0, failures=1),
    ]
    _rank(rows)
    front = {r["controller"]: r["front"] for r in rows}
    assert front == {
        "fast_noisy": 1,
        "slow_quiet": 1,
        "middle": 1,
        "worse_than_middle": 2,
        "failed": None,  # unranked: a failed run, however good its means
    }
    assert rows[0]["rank"] == 1 and rows[4]["rank"] is None


@pytest.mark.parametrize("seed", range(5))
def test_fronts_follow_the_definition(seed: int) -> None:
    rng = np.random.default_rng(seed)
    vals = rng.integers(0, 6, size=(12, 2)).astype(float)  # ties on purpose
    rows = [_row(f"c{i}", float(a), float(b)) for i, (a, b) in enumerate(vals)]
    _rank(rows)
    fronts = sorted({r["front"] for r in rows})
    assert fronts == list(range(1, len(fronts) + 1))
    for r in rows:
        same = [q for q in rows if q["front"] == r["front"]]
        assert not any(_dominates(q, r) for q in same)  # a front holds no dominated member
        if r["front"] == 1:
            assert not any(_dominates(q, r) for q in rows)
        else:  # dominated by a member of the front before it
            assert any(_dominates(q, r) for q in rows if q["front"] == r["front"] - 1)
