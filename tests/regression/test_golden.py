"""Regression of the paper-case metrics against golden files that only ``scripts/regen_golden.py``
writes (python backend, seed 1, 30 s horizon; tolerances in ``paper_cases``)."""

from __future__ import annotations

import json
from typing import Any

import pytest

from fuzzysmc.metrics import METRIC_NAMES
from tests.regression import paper_cases


@pytest.fixture(scope="module")
def golden() -> dict[str, Any]:
    if not paper_cases.GOLDEN.is_file():
        pytest.fail(f"{paper_cases.GOLDEN} is missing: run scripts/regen_golden.py")
    data: dict[str, Any] = json.loads(paper_cases.GOLDEN.read_text(encoding="utf-8"))
    return data


@pytest.fixture(scope="module")
def computed() -> dict[str, dict[str, Any]]:
    return paper_cases.compute()


def test_golden_covers_the_ten_paper_scenarios(golden: dict[str, Any]) -> None:
    assert sorted(golden["cases"]) == sorted(paper_cases.SCENARIOS)
    assert golden["_about"]["overrides"] == paper_cases.OVERRIDES
    for case in golden["cases"].values():
        assert set(case["metrics"]) == set(METRIC_NAMES)


@pytest.mark.parametrize("name", paper_cases.SCENARIOS)
def test_paper_metrics_match_golden(
    name: str, golden: dict[str, Any], computed: dict[str, dict[str, Any]]
) -> None:
    want = golden["cases"][name]
    got = computed[name]
    problems = [
        p
        for key in METRIC_NAMES
        if (p := paper_cases.close(name, key, got["metrics"][key], want["metrics"][key]))
    ]
    if problems and got["scenario_sha256"] != want["scenario_sha256"]:
        problems.append(
            f"{name}: the resolved scenario changed since the goldens were written "
            "(a default or a shipped file moved?)"
        )
    assert not problems, "\n".join(
        [*problems, "if the change is deliberate, run scripts/regen_golden.py and explain it"]
    )
