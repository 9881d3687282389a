"""Figures of a Monte Carlo study (matplotlib, imported lazily, Agg backend).

* ``distributions.png``: histograms of the key metrics, one colour per controller;
* ``paired_differences.png``: mean paired difference against the baseline with its bootstrap
  interval, per metric and controller (a forest plot; 0 is "no difference");
* ``worst_cases.png``: IAE against each varied parameter, the worst runs circled and labelled.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from fuzzysmc.metrics import METRIC_UNITS
from fuzzysmc.montecarlo.columns import KEY_METRICS, Columns
from fuzzysmc.montecarlo.store import write_atomic
from fuzzysmc.plots.style import pyplot as style_pyplot

__all__ = ["plot_report"]


PARAM_LABELS = {
    "plant.mass": "mass (kg)",
    "plant.damping": "damping (kg/m)",
    "plant.mass_amplitude": "mass amplitude (-)",
    "plant.damping_amplitude": "damping amplitude (-)",
    "disturbance.sigma": "noise sigma (N)",
    "disturbance.bias": "bias (N)",
    "plant.z0": "initial depth (m)",
    "reference.z_final": "set point (m)",
    "actuator.thrust_max": "thrust limit (N)",
}


#: Why a metric can have no value in any run (shown in the empty panels of a short study)
EMPTY_REASONS = {
    "t_reach": "no run reached its sliding surface",
    "t_settle": "no run settled into the 2 % band",
    "rms_after_reach": "no run reached its sliding surface",
}


def _empty_panel(ax: Any, title: str, reason: str) -> None:
    """Say in the panel why it is empty, rather than leave blank axes."""
    ax.set_title(title)
    ax.text(0.5, 0.5, reason, ha="center", va="center", transform=ax.transAxes, color="0.35")
    ax.set_xticks([])
    ax.set_yticks([])


def _spread(x: Any) -> float:
    f = x[np.isfinite(x)]
    return float(np.max(f) - np.min(f)) if f.size else 0.0


def pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig: Any, path: Path) -> None:
    write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=110, format="png"))


def plot_report(table: Any, summary: Mapping[str, Any], out_dir: Path) -> list[Path]:
    """Write the three figures into ``out_dir``; returns their paths. They use the one figure
    style of the package (:func:`fuzzysmc.plots.style.pyplot`)."""
    with style_pyplot() as plt:
        return _plot_report(plt, table, summary, out_dir)


def _bins(values: Any) -> tuple[Any, bool]:
    """Histogram bin edges, and whether the values have a long tail (the largest over 10 times
    the 90th percentile, all >= 0: e.g. overshoot, 0 in most runs and 25 % in a few); a long tail
    gets a first bin [0, b1] and log-spaced bins above it, so the few are not one bar away."""
    lo, hi = float(np.min(values)), float(np.max(values))
    q90 = float(np.quantile(values, 0.9))
    if lo >= 0.0 and hi > 0.0 and hi > 10.0 * q90:
        pos = values[values > 0.0]
        first = max(float(np.quantile(pos, 0.5)) if pos.size else hi * 1e-3, hi * 1e-6)
        # the positive values may all be one number (a few runs at the same value): the log-spaced
        # bins then start at half of it, so the edges still increase
        first = min(first, 0.5 * hi)
        return np.concatenate([[0.0], np.geomspace(first, hi, 30)]), True
    return np.linspace(lo, hi if hi > lo else lo + 1.0, 31), False


def _label_worst(ax: Any, points: list[tuple[float, float, int]], top: float) -> None:
    """One label per run id, never two on one row where they could overlap: the labels of the
    runs on the diverged line each get their own row below it (in order of x, joined to their
    point by a thin line); the others are stacked where they are close in x and in y."""
    best: dict[int, tuple[float, float]] = {}
    for x, y, run in points:
        if run not in best or y > best[run][1]:
            best[run] = (x, y)
    lo, hi = ax.get_xlim()
    near = 0.12 * (hi - lo)
    placed: list[tuple[float, float, int]] = []
    on_line = 0
    for run, (x, y) in sorted(best.items(), key=lambda kv: (kv[1][0], kv[1][1])):
        down = y >= top  # on the diverged line: labels go below it, inside the axes
        if down:
            level = on_line
            on_line += 1
        else:
            level = sum(
                1
                for px, py, _ in placed
                if abs(px - x) < near and abs(py - y) < 1e-9 + 0.05 * abs(top)
            )
            placed.append((x, y, run))
        dy = -(9 + 8 * level) if down else 3 + 8 * level
        ax.annotate(
            str(run),
            (x, y),
            fontsize=6.5,
            xytext=(3, dy),
            textcoords="offset points",
            arrowprops={"arrowstyle": "-", "lw": 0.4, "color": "0.5"} if level else None,
        )


def _plot_report(plt: Any, table: Any, summary: Mapping[str, Any], out_dir: Path) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    st = summary["study"]
    controllers: list[str] = list(st["controllers"])
    cols = Columns(table, controllers)
    paths = []

    fig, axes = plt.subplots(2, 4, figsize=(15, 6.5))
    legend_ax = None
    for ax, m in zip(axes.flat, KEY_METRICS, strict=True):
        finite = [cols.kept[c][m][np.isfinite(cols.kept[c][m])] for c in controllers]
        allv = np.concatenate(finite) if finite else np.zeros(0)
        if allv.size == 0:
            _empty_panel(ax, f"{m}: no values", EMPTY_REASONS.get(m, "no finite values"))
            continue
        bins, tail = _bins(allv)
        for j, (c, v) in enumerate(zip(controllers, finite, strict=True)):
            ax.hist(
                v,
                bins=bins,
                histtype="step",
                linewidth=1.4,
                label=f"{c} (n={v.size})",
                color=f"C{j % 10}",
            )
        if tail:  # most runs in a narrow range, a few far out: a log axis shows both
            ax.set_xscale("symlog", linthresh=float(bins[1]), linscale=0.5)
        ax.set_xlabel(
            f"{m} ({METRIC_UNITS[m]})" + (", log scale above the first bin" if tail else "")
        )
        ax.set_ylabel("runs")
        legend_ax = legend_ax or ax
    if legend_ax is not None:
        legend_ax.legend(fontsize=8)
    fig.suptitle(
        f"{st['scenario']}: metric distributions over {st['runs']} runs (diverged excluded)"
    )
    paths.append(out_dir / "distributions.png")
    save_figure(fig, paths[-1])
    plt.close(fig)

    others = [c for c in controllers if c != st["baseline"]]
    fig, axes = plt.subplots(2, 4, figsize=(15, 6.5))
    for ax, m in zip(axes.flat, KEY_METRICS, strict=True):
        if others and all(summary["paired"][c]["metrics"][m]["mean"] is None for c in others):
            reason = EMPTY_REASONS.get(m, "no finite values") + " in both"
            _empty_panel(ax, f"Δ {m}: no paired values", reason)
            continue
        ax.axvline(0.0, color="0.5", linewidth=1)
        ax.locator_params(axis="x", nbins=5)  # long tick labels (-1750) must not overlap
        for y, c in enumerate(others):
            e = summary["paired"][c]["metrics"][m]
            if e["mean"] is None:
                continue
            lo, hi = e["ci"]
            xerr = None
            if lo is not None and hi is not None:
                xerr = [[e["mean"] - lo], [hi - e["mean"]]]
            # one colour per controller in every panel, even where a metric is undefined
            ax.errorbar([e["mean"]], [y], xerr=xerr, fmt="o", capsize=4, color=f"C{y % 10}")
        ax.set_yticks(range(len(others)), others)
        ax.set_ylim(-0.7, max(0.7, len(others) - 0.3))
        ax.set_xlabel(f"Δ {m} ({METRIC_UNITS[m]})")
    conf = summary["bootstrap"]["confidence"]
    fig.suptitle(
        f"paired differences against {st['baseline']} (mean, {conf:.0%} bootstrap interval)"
        if others
        else "a single controller: no paired differences"
    )
    paths.append(out_dir / "paired_differences.png")
    save_figure(fig, paths[-1])
    plt.close(fig)

    params = [p for p in PARAM_LABELS if _spread(cols.params[controllers[0]][p]) > 0.0][:6]
    params = params or ["plant.mass"]
    fig, axes = plt.subplots(1, len(params), figsize=(4.2 * len(params), 3.8), squeeze=False)
    kept_iae = np.concatenate([cols.kept[c]["iae"] for c in controllers])
    finite = kept_iae[np.isfinite(kept_iae)]
    top = float(np.max(finite)) * 1.08 if finite.size else 1.0  # where diverged runs are drawn
    for ax, p in zip(axes[0], params, strict=True):
        worst_points: list[tuple[float, float, int]] = []
        for k, c in enumerate(controllers):
            colour = f"C{k}"
            px = cols.params[c][p]
            diverged = cols.status[c] == "diverged"
            py = np.where(diverged, top, cols.kept[c]["iae"])
            ax.plot(px[~diverged], py[~diverged], ".", color=colour, ms=3, alpha=0.5, label=c)
            if diverged.any():
                ax.plot(px[diverged], py[diverged], "x", color=colour, ms=4, alpha=0.6)
            for w in summary["worst"][c]:
                i = int(np.searchsorted(cols.runs[c], w["run"]))
                ax.plot(px[i], py[i], "o", mfc="none", mec=colour, ms=9)
                worst_points.append((float(px[i]), float(py[i]), int(w["run"])))
        ax.axhline(top, color="0.7", lw=0.8, ls=":")
        _label_worst(ax, worst_points, top)
        ax.set_xlabel(PARAM_LABELS[p])
        ax.set_ylabel("iae (m s); x on the dotted line: diverged")
    axes[0][0].legend(fontsize=8)
    fig.suptitle(
        "worst runs (circled, labelled once with their run id) against the varied parameters"
    )
    paths.append(out_dir / "worst_cases.png")
    save_figure(fig, paths[-1])
    plt.close(fig)
    return paths
