"""Writing the suite's outputs: leaderboard files, figures and the index page (atomically)."""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from fuzzysmc.montecarlo.store import write_atomic
from fuzzysmc.montecarlo.summary import strict_json
from fuzzysmc.suite.plots import plot_heatmap, plot_tradeoff
from fuzzysmc.suite.rendering import (
    durations,
    leaderboard_csv,
    leaderboard_markdown,
    overview_markdown,
)

__all__ = ["write_outputs"]


def write_text(target: Path, text: str) -> None:
    write_atomic(target, lambda tmp: Path(tmp).write_text(text, "utf-8"))


def _index_markdown(board: Mapping[str, Any], plots: bool) -> str:
    sc0 = next(iter(board["scenarios"].values()))
    lines = [
        "# Scenario suite",
        "",
        f"{len(board['scenarios'])} scenarios × {len(board['controllers'])} controllers, "
        f"{sc0['runs']} runs each ({durations(board)}). Written by `fuzzysmc suite` "
        "(docs/suite.md).",
        "",
        "* `leaderboard.md`, `leaderboard.csv`, `leaderboard.json`: the leaderboard",
        "* `suite.json`: the suite definition (what `--resume` checks)",
        "* `studies/<scenario>/`: one Monte Carlo study each (`summary.md`, `results.parquet`, "
        "plots, worst runs; docs/montecarlo.md)",
        "",
        "## Leaderboard",
        "",
        overview_markdown(board),
        "Every metric with its interval: [leaderboard.md](leaderboard.md).",
        "",
    ]
    if plots:
        lines += [
            "## Figures",
            "",
            "![IAE relative to SMC](plots/iae_vs_baseline.png)",
            "",
            "![chattering against IAE](plots/chattering_vs_iae.png)",
            "",
            "![effort against IAE](plots/effort_vs_iae.png)",
            "",
        ]
    lines += ["## Studies", ""]
    for key, info in board["scenarios"].items():
        lines.append(
            f"* [{key}]({info['study_dir']}/summary.md) — vehicle {info['vehicle']}, "
            f"`{info['scenario']}`, {info['t_final']:g} s, backend "
            f"{info['backend']}: {info['description']}"
        )
    return "\n".join(lines) + "\n"


def write_outputs(out: Path, board: Mapping[str, Any], *, plots: bool) -> list[Path]:
    files = []
    text = json.dumps(strict_json(board), indent=2, allow_nan=False) + "\n"
    for name, content in (
        ("leaderboard.json", text),
        ("leaderboard.csv", leaderboard_csv(board)),
        ("leaderboard.md", leaderboard_markdown(board)),
    ):
        write_text(out / name, content)
        files.append(out / name)
    if plots:
        (out / "plots").mkdir(exist_ok=True)
        plot_heatmap(board, out / "plots" / "iae_vs_baseline.png")
        files.append(out / "plots" / "iae_vs_baseline.png")
        for metric in ("chattering", "effort"):
            plot_tradeoff(board, metric, out / "plots" / f"{metric}_vs_iae.png")
            files.append(out / "plots" / f"{metric}_vs_iae.png")
    write_text(out / "index.md", _index_markdown(board, plots))
    files.append(out / "index.md")
    return files
