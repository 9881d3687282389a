"""Figures of one run and of a comparison of runs."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.plots.style import (
    CYCLE,
    depth_axis,
    phase_axes,
    phase_of,
    pyplot,
    save_figure,
    sigma_of,
)
from fuzzysmc.result import Result

if TYPE_CHECKING:
    from fuzzysmc.scenario import Scenario

FloatArray = NDArray[np.float64]
S_FLOOR = 1e-6  # m/s: |s| below this is drawn at it (a log axis has no 0)


def run_figures(result: Result, directory: Path, scenario: Scenario | None = None) -> list[Path]:
    """Figures of one run: overview, phase plane and (for sliding mode controllers) the tuned
    parameters; returns the files written (PNG and SVG)."""
    files: list[Path] = []
    sigma = sigma_of(scenario)
    t = result.time
    label = str(result.meta.get("controller", "controller"))
    name = str(result.meta.get("scenario", ""))
    with pyplot() as plt:
        fig, axs = plt.subplots(2, 2, figsize=(9.0, 5.6), sharex=True)
        ax = axs[0, 0]
        ax.plot(t, result.traces["z_d"], color="0.4", ls="--", lw=1.0, label="reference z_d")
        ax.plot(t, result.traces["z"], color=CYCLE[0], label=f"depth z ({label})")
        ax.set_ylabel("depth z (m, positive down)")
        depth_axis(ax)
        ax.legend(loc="best")
        ax = axs[0, 1]
        ax.plot(t, result.error, color=CYCLE[1])
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_ylabel("error z − z_d (m)")
        ax = axs[1, 0]
        ax.plot(t, result.traces["u_cmd"], color="0.6", lw=0.8, label="commanded u_cmd")
        ax.plot(t, result.traces["u_sat"], color=CYCLE[0], lw=1.0, label="after limits u_sat")
        ax.set_ylabel("thrust (N, positive down)")
        ax.set_xlabel("time t (s)")
        ax.legend(loc="best")
        ax = axs[1, 1]
        ax.step(t, result.traces["d"], where="post", color=CYCLE[3], lw=0.8)
        ax.set_ylabel("disturbance d (N)")
        ax.set_xlabel("time t (s)")
        fig.suptitle(f"{name}: {label}, status {result.status}")
        files += save_figure(plt, fig, directory, "overview")

        if "s" in result.signals:
            e, e_dot = phase_of(result, sigma)
            fig, ax = plt.subplots(figsize=(5.6, 4.2))
            lam0 = nominal_slope(result, e, e_dot, scenario)
            surface = None
            if "lam" in result.signals and "gamma" in result.signals:
                lam, gam = result.signals["lam"], result.signals["gamma"]
                if np.nanmax(np.abs(lam - lam0)) > 0.0 or np.nanmax(np.abs(gam)) > 0.0:
                    surface = (e, -lam * e - gam)
            phase_axes(ax, [(e, e_dot, label, CYCLE[0], "-")], lam0, result.phi, surface=surface)
            ax.set_title(f"phase plane, {name}")
            files += save_figure(plt, fig, directory, "phase_plane")

            fig, axs = plt.subplots(4, 1, figsize=(6.4, 6.6), sharex=True)
            axs[0].semilogy(t, np.maximum(np.abs(result.signals["s"]), S_FLOOR), color=CYCLE[0])
            axs[0].axhline(result.phi, color="0.4", ls=":", lw=1.0, label="φ")
            axs[0].set_ylabel(f"|s| (m/s; floored at {S_FLOOR:g})")
            axs[0].legend(loc="upper right")
            for ax, key, ylab in zip(
                axs[1:],
                ("lam", "gamma", "k"),
                ("slope λ (1/s)", "intercept γ (m/s)", "hitting gain K (N)"),
                strict=True,
            ):
                ax.plot(t, result.signals.get(key, np.full(result.n, np.nan)), color=CYCLE[0])
                ax.set_ylabel(ylab)
            axs[-1].set_xlabel("time t (s)")
            fig.suptitle(f"sliding variable and tuned parameters, {name}")
            files += save_figure(plt, fig, directory, "surface_parameters")
    return files


def nominal_slope(
    result: Result, e: FloatArray, e_dot: FloatArray, scenario: Scenario | None
) -> float:
    """The nominal slope λ0 (1/s): the scenario's ``controller.lam``, else recovered from the logged
    nominal surface ``s_nom = ė + λ0 e`` at the largest error, else the logged λ at t = 0."""
    if scenario is not None:
        return float(scenario.controller.lam)
    if "s_nom" in result.signals:
        i = int(np.nanargmax(np.abs(e)))
        if abs(e[i]) > 0.0:
            return float((result.signals["s_nom"][i] - e_dot[i]) / e[i])
    return float(result.signals["lam"][0]) if "lam" in result.signals else 0.2


def compare_figures(
    runs: Sequence[tuple[str, Result]], directory: Path, title: str | None = None
) -> list[Path]:
    """Overlay figures of several runs (depth, error, thrust, |s|); returns the files written.

    Each run's label is its legend entry (``fuzzysmc compare`` puts the run's controller and
    ``--set`` overrides in it); ``title`` (default: the labels joined by "vs") heads the figure."""
    files: list[Path] = []
    with pyplot() as plt:
        fig, axs = plt.subplots(2, 2, figsize=(9.0, 5.8), sharex=True)
        for i, (label, r) in enumerate(runs):
            c = CYCLE[i % len(CYCLE)]
            axs[0, 0].plot(r.time, r.traces["z"], color=c, label=label)
            axs[0, 1].plot(r.time, r.error, color=c, label=label)
            axs[1, 0].plot(r.time, r.traces["u_sat"], color=c, lw=0.9, label=label)
            if "s" in r.signals:
                axs[1, 1].semilogy(
                    r.time, np.maximum(np.abs(r.signals["s"]), S_FLOOR), color=c, label=label
                )
        if runs:
            r0 = runs[0][1]
            axs[0, 0].plot(
                r0.time, r0.traces["z_d"], color="0.4", ls="--", lw=1.0, label="z_d (first run)"
            )
            axs[1, 1].axhline(r0.phi, color="0.4", ls=":", lw=1.0, label="φ")
        axs[0, 0].set_ylabel("depth z (m, positive down)")
        depth_axis(axs[0, 0])
        axs[0, 1].set_ylabel("error z − z_d (m)")
        axs[1, 0].set_ylabel("thrust u_sat (N)")
        axs[1, 1].set_ylabel(f"|s| (m/s; floored at {S_FLOOR:g})")
        for ax in axs[1]:
            ax.set_xlabel("time t (s)")
        axs[0, 0].legend(loc="best")
        axs[1, 1].legend(loc="best")
        fig.suptitle(title if title is not None else " vs ".join(lab for lab, _ in runs))
        files += save_figure(plt, fig, directory, "comparison")
    return files
