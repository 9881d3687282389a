"""The leaderboard as Markdown, CSV, JSON and an index page."""

from __future__ import annotations

import csv
import io
from collections.abc import Callable, Mapping
from typing import Any

from fuzzysmc.numtext import NAN_MARK, number_text
from fuzzysmc.suite.definition import LEADERBOARD_METRICS

__all__ = [
    "CSV_FIELDS",
    "csv_num",
    "durations",
    "fmt",
    "leaderboard_csv",
    "leaderboard_markdown",
    "overview_markdown",
    "pct",
]


def fmt(x: Any, digits: int = 3) -> str:
    """:func:`fuzzysmc.numtext.number_text` with ``digits`` significant digits (``1778``, ``100``)."""
    return number_text(x, digits)


def pct(v: float) -> str:
    """A signed percentage with no decimals, without ``-0``."""
    r = round(v)
    return "±0" if r == 0 else f"{r:+d}"


def _cell(m: Mapping[str, Any]) -> str:
    lo, hi = m["ci"]
    if m["mean"] is None:
        return NAN_MARK
    return f"{fmt(m['mean'])} [{fmt(lo)}, {fmt(hi)}]"


def _failures(r: Mapping[str, Any]) -> str:
    if not r["failures"]:
        return "0"
    reasons = ", ".join(f"{n} {k.replace('_', ' ')}" for k, n in r["failure_reasons"].items() if n)
    return f"{r['failures']}/{r['runs']} ({reasons})"


def _rows_of(board: Mapping[str, Any], key: str) -> list[dict[str, Any]]:
    return [r for r in board["rows"] if r["scenario"] == key]


def _front_mark(front: int | None) -> str:
    """``◆`` on the first Pareto front of IAE and chattering, ``◇n`` on the n-th, else nothing."""
    return "" if front is None else " ◆" if front == 1 else f" ◇{front}"


def overview_markdown(board: Mapping[str, Any]) -> str:
    """Two compact tables, controllers × scenarios: mean IAE with its rank, and chattering /
    thrust reversals / effort (what the error costs the thrusters); the README's leaderboard."""
    keys = list(board["scenarios"])
    controllers = list(board["controllers"])
    cells: dict[tuple[str, str], dict[str, Any]] = {
        (r["scenario"], r["controller"]): r for r in board["rows"]
    }
    head = "| controller | " + " | ".join(keys) + " |"
    sep = "|---|" + "---|" * len(keys)
    lines = [
        "Mean IAE (m s) over the runs, **(rank)** on IAE among the controllers without a failed "
        "run, ◆ on the Pareto front of IAE and chattering (no other controller has both less "
        "error and less chattering; ◇n: the n-th front); ✗ n = n failed runs (unranked).",
        "",
        head,
        sep,
    ]

    def table(cell: Callable[[Mapping[str, Any]], str]) -> list[str]:
        out = []
        for c in controllers:
            row = [cell(cells[(k, c)]) if (k, c) in cells else "" for k in keys]
            out.append(f"| {c} | " + " | ".join(row) + " |")
        return out

    def iae_rank(r: Mapping[str, Any]) -> str:
        tag = f"**({r['rank']})**" if r["rank"] is not None else f"✗ {r['failures']}"
        return f"{fmt(r['metrics']['iae']['mean'])} {tag}{_front_mark(r.get('front'))}"

    def chatter_effort(r: Mapping[str, Any]) -> str:
        m = r["metrics"]
        rev = fmt(m["reversals"]["mean"]) if "reversals" in m else "—"
        return f"{fmt(m['chattering']['mean'])} / {rev} / {fmt(m['effort']['mean'])}"

    vehicles = "| *vehicle* | " + " | ".join(board["scenarios"][k]["vehicle"] for k in keys) + " |"
    lines += [vehicles, *table(iae_rank)]
    lines += [
        "",
        "Chattering (N/s, total variation of the command per second) / thrust reversals (1/min, "
        "sign changes of the thrust per minute) / effort (N s, ∫|u| dt), means:",
        "",
        head,
        sep,
        vehicles,
    ]
    lines += table(chatter_effort)
    return "\n".join(lines) + "\n"


def durations(board: Mapping[str, Any]) -> str:
    """The runs' horizon: ``60 s each``, or its range when the scenarios differ."""
    t = sorted({float(info["t_final"]) for info in board["scenarios"].values()})
    return f"{t[0]:g} s each" if len(t) == 1 else f"{t[0]:g}-{t[-1]:g} s, per scenario below"


def leaderboard_markdown(board: Mapping[str, Any]) -> str:
    """``leaderboard.md``: the overview, then one table per scenario with every key metric."""
    conf = f"{board['confidence']:.0%}"
    sc0 = next(iter(board["scenarios"].values()))
    lines = [
        "# Scenario suite leaderboard",
        "",
        f"{sc0['runs']} sampled runs per scenario ({durations(board)}), every controller on "
        f"the same runs. Cells: mean over the runs that did not diverge, [{conf} BCa bootstrap "
        "interval of the mean]. Rank: "
        + board["rank"]
        + ". Front: "
        + board.get("front", "not computed")
        + ". IAE vs SMC: mean paired IAE difference against the baseline, in % of its mean IAE, "
        f"with its {conf} paired bootstrap interval.",
        "",
        "## Overview",
        "",
        overview_markdown(board),
        "## Controllers",
        "",
        "| name | controller |",
        "|---|---|",
        *[f"| {c} | {d} |" for c, d in board["controllers"].items()],
        "",
    ]
    for key, info in board["scenarios"].items():
        lines += [
            f"## {key}",
            "",
            f"Vehicle `{info['vehicle']}`. `{info['scenario']}`: {info['description']}. "
            f"Runs of {info['t_final']:g} s, backend {info['backend']}; "
            f"details in [{info['study_dir']}/summary.md]({info['study_dir']}/summary.md).",
            "",
            "| rank | front | controller | failures | "
            + " | ".join(f"{m} ({u})" for m, u in board["metrics"].items())
            + " | IAE vs SMC (%) |",
            "|---|---|---|---|" + "---|" * len(board["metrics"]) + "---|",
        ]
        rows = sorted(
            _rows_of(board, key),
            key=lambda r: (r["rank"] is None, r["rank"] or 0, r["failure_rate"] or 0.0),
        )
        for r in rows:
            vs = r["iae_vs_baseline_pct"]
            vs_txt = (
                NAN_MARK
                if vs["pct"] is None
                else f"{vs['pct']:+.1f} [{fmt(vs['ci'][0], 2)}, {fmt(vs['ci'][1], 2)}]"
                if r["controller"] != info["baseline"]
                else "baseline"
            )
            lines.append(
                f"| {r['rank'] if r['rank'] is not None else '–'} | "
                f"{r.get('front') if r.get('front') is not None else '–'} | {r['controller']} | "
                f"{_failures(r)} | "
                + " | ".join(_cell(r["metrics"][m]) for m in board["metrics"])
                + f" | {vs_txt} |"
            )
        lines.append("")
    return "\n".join(lines)


CSV_FIELDS: tuple[str, ...] = (
    "scenario",
    "scenario_name",
    "vehicle",
    "controller",
    "rank",
    "front",
    "runs",
    "failures",
    "failure_rate",
    "failure_rate_lo",
    "failure_rate_hi",
    *[f"{m}_{s}" for m, _ in LEADERBOARD_METRICS for s in ("mean", "lo", "hi", "n")],
    "iae_vs_baseline_pct",
    "iae_vs_baseline_pct_lo",
    "iae_vs_baseline_pct_hi",
)


def csv_num(x: Any) -> str:
    return "" if x is None else repr(float(x)) if isinstance(x, float) else str(x)


def leaderboard_csv(board: Mapping[str, Any]) -> str:
    """``leaderboard.csv``: one row per scenario × controller (empty cell = no value; floats are
    written with every digit, so they equal ``summary.json``'s)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_FIELDS)
    for r in board["rows"]:
        vals: list[Any] = [
            r["scenario"],
            board["scenarios"][r["scenario"]]["scenario"],
            r["vehicle"],
            r["controller"],
            r["rank"],
            r.get("front"),
            r["runs"],
            r["failures"],
            r["failure_rate"],
            *r["failure_rate_ci"],
        ]
        for m, _ in LEADERBOARD_METRICS:
            e = r["metrics"][m]
            vals += [e["mean"], e["ci"][0], e["ci"][1], e["n"]]
        vs = r["iae_vs_baseline_pct"]
        vals += [vs["pct"], vs["ci"][0], vs["ci"][1]]
        w.writerow([csv_num(v) for v in vals])
    return buf.getvalue()
