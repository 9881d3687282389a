"""Figures (PNG and SVG) of runs, comparisons and the reproduction study.

This is the only module that imports matplotlib, lazily and with the non-interactive ``Agg`` backend,
so that ``import fuzzysmc`` stays light and works without a display.

Conventions of every figure: SI units in the axis labels; depth ``z`` positive down and drawn
downwards; the tracking error ``e = z - z_d`` (m) whatever the controller's internal convention (so
that curves of both conventions can be compared), except in phase planes, which show the controller's
own ``(e, ė)``; one colour per controller throughout.

The approach angle (Fig. 9 of the paper) is

    α = atan2(−sgn(s) ṡ, |ė − λ ë|)   (degrees),

the angle between the phase-plane velocity ``(ė, ë)`` and the sliding line ``ė = −λ e − γ``: 90° heads
straight at the line, 0° runs parallel to it, negative values move away. ``ṡ`` and ``ë`` are central
finite differences of the logged ``s`` and ``ė``.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from fuzzysmc.result import Result

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from fuzzysmc.metrics import Metrics
    from fuzzysmc.reproduce import Cell
    from fuzzysmc.scenario import Scenario

FloatArray = NDArray[np.float64]

__all__ = [
    "FigureInfo",
    "approach_angle",
    "compare_figures",
    "run_figures",
    "study_figures",
]

COLORS: dict[str, str] = {
    "smc": "#000000",
    "smc_kmax": "#9467bd",
    "fsmc_slope": "#1f77b4",
    "fsmc_intercept": "#2ca02c",
    "fsmc_gain": "#ff7f0e",
    "fsmc_all": "#d62728",
}
STYLES: dict[str, str] = {"smc_kmax": "--", "fsmc_intercept": "-."}
_CYCLE = ("#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf")

_RC: dict[str, Any] = {
    "font.size": 9.0,
    "axes.titlesize": 9.5,
    "axes.labelsize": 9.0,
    "legend.fontsize": 7.5,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.6,
    "lines.linewidth": 1.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.framealpha": 0.85,
    "figure.dpi": 100.0,
    "savefig.dpi": 200.0,
    "svg.fonttype": "none",
    "svg.hashsalt": "fuzzysmc",
    "figure.constrained_layout.use": True,
}


@dataclass(frozen=True, slots=True)
class FigureInfo:
    """A figure written to disk: its file stem, title, caption and files (PNG, SVG)."""

    stem: str
    title: str
    caption: str
    paths: tuple[Path, ...]


@contextmanager
def _pyplot() -> Iterator[Any]:
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    rc: Any = _RC
    with plt.rc_context(rc):
        yield plt


def _save(plt: Any, fig: Figure, directory: Path, stem: str) -> tuple[Path, ...]:
    directory.mkdir(parents=True, exist_ok=True)
    png, svg = directory / f"{stem}.png", directory / f"{stem}.svg"
    fig.savefig(png, metadata={"Software": "fuzzysmc"})
    fig.savefig(svg, metadata={"Date": None, "Creator": "fuzzysmc"})
    plt.close(fig)
    return (png, svg)


# --------------------------------------------------------------------------------------------------
# Signal helpers
# --------------------------------------------------------------------------------------------------


def _phase(result: Result, sigma: float) -> tuple[FloatArray, FloatArray]:
    """The controller's own ``(e, ė)`` for error sign ``sigma`` (m, m/s)."""
    e = sigma * (result.traces["z"] - result.traces["z_d"])
    e_dot = sigma * (result.traces["w"] - result.traces["zd_dot"])
    return e, e_dot


def approach_angle(result: Result, sigma: float = 1.0) -> FloatArray:
    """Approach angle α (degrees) of the phase trajectory to the sliding line (module docstring).

    Parameters
    ----------
    result
        A run of a sliding mode controller (logs ``s`` and ``lam``).
    sigma
        Its error sign: ``+1`` for ``e = z - z_d``, ``-1`` for ``e = z_d - z``.
    """
    if "s" not in result.signals or result.n < 3:
        return np.full(result.n, np.nan)
    dt = result.dt
    _, e_dot = _phase(result, sigma)
    s = result.signals["s"]
    lam = result.signals.get("lam", np.full(result.n, 0.2))
    s_dot = np.gradient(s, dt)
    e_ddot = np.gradient(e_dot, dt)
    out: FloatArray = np.degrees(np.arctan2(-np.sign(s) * s_dot, np.abs(e_dot - lam * e_ddot)))
    return out


def _sigma_of(scenario: Scenario | None) -> float:
    if scenario is None:
        return 1.0
    return -1.0 if scenario.controller.error == "zd_minus_z" else 1.0


def _depth_axis(ax: Axes) -> None:
    lo, hi = ax.get_ylim()
    if lo < hi:
        ax.set_ylim(hi, lo)


# --------------------------------------------------------------------------------------------------
# One run
# --------------------------------------------------------------------------------------------------


def run_figures(result: Result, directory: Path, scenario: Scenario | None = None) -> list[Path]:
    """Figures of one run: overview, phase plane and (for sliding mode controllers) the tuned
    parameters; returns the files written (PNG and SVG)."""
    files: list[Path] = []
    sigma = _sigma_of(scenario)
    t = result.time
    label = str(result.meta.get("controller", "controller"))
    name = str(result.meta.get("scenario", ""))
    with _pyplot() as plt:
        fig, axs = plt.subplots(2, 2, figsize=(9.0, 5.6), sharex=True)
        ax = axs[0, 0]
        ax.plot(t, result.traces["z_d"], color="0.4", ls="--", lw=1.0, label="reference z_d")
        ax.plot(t, result.traces["z"], color=_CYCLE[0], label=f"depth z ({label})")
        ax.set_ylabel("depth z (m, positive down)")
        _depth_axis(ax)
        ax.legend(loc="best")
        ax = axs[0, 1]
        ax.plot(t, result.error, color=_CYCLE[1])
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_ylabel("error z − z_d (m)")
        ax = axs[1, 0]
        ax.plot(t, result.traces["u_cmd"], color="0.6", lw=0.8, label="commanded u_cmd")
        ax.plot(t, result.traces["u_sat"], color=_CYCLE[0], lw=1.0, label="after limits u_sat")
        ax.set_ylabel("thrust (N, positive down)")
        ax.set_xlabel("time t (s)")
        ax.legend(loc="best")
        ax = axs[1, 1]
        ax.step(t, result.traces["d"], where="post", color=_CYCLE[3], lw=0.8)
        ax.set_ylabel("disturbance d (N)")
        ax.set_xlabel("time t (s)")
        fig.suptitle(f"{name}: {label}, status {result.status}")
        files += _save(plt, fig, directory, "overview")

        if "s" in result.signals:
            e, e_dot = _phase(result, sigma)
            fig, ax = plt.subplots(figsize=(5.6, 4.2))
            lam0 = float(result.signals["lam"][0]) if "lam" in result.signals else 0.2
            _phase_axes(ax, [(e, e_dot, label, _CYCLE[0], "-")], lam0, result.phi)
            ax.set_title(f"phase plane, {name}")
            files += _save(plt, fig, directory, "phase_plane")

            fig, axs = plt.subplots(4, 1, figsize=(6.4, 6.6), sharex=True)
            axs[0].semilogy(t, np.maximum(np.abs(result.signals["s"]), 1e-6), color=_CYCLE[0])
            axs[0].axhline(result.phi, color="0.4", ls=":", lw=1.0, label="φ")
            axs[0].set_ylabel("|s| (m/s)")
            axs[0].legend(loc="upper right")
            for ax, key, ylab in zip(
                axs[1:],
                ("lam", "gamma", "k"),
                ("slope λ (1/s)", "intercept γ (m/s)", "hitting gain K (N)"),
                strict=True,
            ):
                ax.plot(t, result.signals.get(key, np.full(result.n, np.nan)), color=_CYCLE[0])
                ax.set_ylabel(ylab)
            axs[-1].set_xlabel("time t (s)")
            fig.suptitle(f"sliding variable and tuned parameters, {name}")
            files += _save(plt, fig, directory, "surface_parameters")
    return files


def _phase_axes(
    ax: Axes,
    curves: Sequence[tuple[FloatArray, FloatArray, str, str, str]],
    lam0: float,
    phi: float,
    gamma: float = 0.0,
) -> None:
    lo = min(float(np.nanmin(c[0])) for c in curves)
    hi = max(float(np.nanmax(c[0])) for c in curves)
    pad = 0.05 * max(hi - lo, 1e-3)
    ee = np.linspace(lo - pad, hi + pad, 50)
    for e, e_dot, label, color, ls in curves:
        ax.plot(e, e_dot, color=color, ls=ls, label=label)
        ax.plot(e[0], e_dot[0], "o", color=color, ms=4)
    ax.plot(
        ee, -lam0 * ee - gamma, color="0.3", lw=1.0, ls=":", label=f"sliding line ė = −{lam0:g} e"
    )
    ax.fill_between(
        ee, -lam0 * ee - gamma - phi, -lam0 * ee - gamma + phi, color="0.6", alpha=0.3, lw=0
    )
    ax.set_xlim(lo - pad, hi + pad)
    ax.set_xlabel("tracking error e (m)")
    ax.set_ylabel("error rate ė (m/s)")
    ax.legend(loc="best")


def compare_figures(runs: Sequence[tuple[str, Result]], directory: Path) -> list[Path]:
    """Overlay figures of several runs (depth, error, thrust, |s|); returns the files written."""
    files: list[Path] = []
    with _pyplot() as plt:
        fig, axs = plt.subplots(2, 2, figsize=(9.0, 5.8), sharex=True)
        for i, (label, r) in enumerate(runs):
            c = _CYCLE[i % len(_CYCLE)]
            axs[0, 0].plot(r.time, r.traces["z"], color=c, label=label)
            axs[0, 1].plot(r.time, r.error, color=c, label=label)
            axs[1, 0].plot(r.time, r.traces["u_sat"], color=c, lw=0.9, label=label)
            if "s" in r.signals:
                axs[1, 1].semilogy(
                    r.time, np.maximum(np.abs(r.signals["s"]), 1e-6), color=c, label=label
                )
        if runs:
            r0 = runs[0][1]
            axs[0, 0].plot(
                r0.time, r0.traces["z_d"], color="0.4", ls="--", lw=1.0, label="z_d (first run)"
            )
            axs[1, 1].axhline(r0.phi, color="0.4", ls=":", lw=1.0, label="φ")
        axs[0, 0].set_ylabel("depth z (m, positive down)")
        _depth_axis(axs[0, 0])
        axs[0, 1].set_ylabel("error z − z_d (m)")
        axs[1, 0].set_ylabel("thrust u_sat (N)")
        axs[1, 1].set_ylabel("|s| (m/s)")
        for ax in axs[1]:
            ax.set_xlabel("time t (s)")
        axs[0, 0].legend(loc="best")
        axs[1, 1].legend(loc="best")
        fig.suptitle("comparison")
        files += _save(plt, fig, directory, "comparison")
    return files


# --------------------------------------------------------------------------------------------------
# The study
# --------------------------------------------------------------------------------------------------


class _Picker:
    def __init__(self, cells: Sequence[Cell], results: Sequence[Result]) -> None:
        self.map: dict[tuple[str, str, int], tuple[Cell, Result]] = {}
        for c, r in zip(cells, results, strict=True):
            self.map[(c.condition.key, c.method.key, c.seed_index)] = (c, r)
        self.methods: list[Any] = []
        for c in cells:
            if c.method not in self.methods:
                self.methods.append(c.method)

    def get(self, cond: str, method: str, seed: int = 0) -> tuple[Cell, Result] | None:
        return self.map.get((cond, method, seed))

    def all(self, cond: str, seed: int = 0) -> list[tuple[Cell, Result]]:
        out = []
        for m in self.methods:
            got = self.get(cond, m.key, seed)
            if got is not None:
                out.append(got)
        return out


def _line(ax: Axes, cell: Cell, x: FloatArray, y: FloatArray, **kw: Any) -> None:
    key = cell.method.key
    ax.plot(
        x,
        y,
        color=COLORS.get(key, "C0"),
        ls=STYLES.get(key, "-"),
        label=cell.method.label,
        **kw,
    )


def study_figures(
    directory: Path,
    cells: Sequence[Cell],
    results: Sequence[Result],
    metrics: Sequence[Metrics],
    progress: bool = True,
) -> list[FigureInfo]:
    """Every figure of the reproduction study; returns them with titles and captions.

    The single-run figures show realisation 0 (seed ``root_seed``) of the paper's condition (case 1,
    10 m descent, ``e = z - z_d``) unless said otherwise.
    """
    from fuzzysmc.progress import Progress

    pk = _Picker(cells, results)
    makers = [
        _fig_memberships,
        _fig_tuner_surfaces,
        _fig_disturbance,
        _fig_tracking,
        _fig_phase_plane,
        _fig_rotation,
        _fig_shift,
        _fig_gain_angle,
        _fig_convergence,
        _fig_error,
        _fig_case2,
        _fig_sine,
        _fig_thrust,
        _fig_verdict,
    ]
    workers = _figure_workers(len(makers))
    out: list[list[FigureInfo]] = [[] for _ in makers]
    with Progress(len(makers), "figures", unit="fig", enabled=progress) as bar:
        if workers <= 1:
            with _pyplot() as plt:
                for i, make in enumerate(makers):
                    out[i] = make(plt, directory, pk, cells, metrics)
                    bar.advance()
        else:
            # matplotlib is single-threaded: draw in forked worker processes, which inherit the
            # study's arrays instead of receiving them pickled.
            import concurrent.futures as cf
            import multiprocessing as mp

            global _FIG_JOB
            _FIG_JOB = (makers, directory, pk, cells, metrics)
            try:
                with cf.ProcessPoolExecutor(workers, mp_context=mp.get_context("fork")) as pool:
                    futures = {pool.submit(_draw_one, i): i for i in range(len(makers))}
                    for fut in cf.as_completed(futures):
                        out[futures[fut]] = fut.result()
                        bar.advance()
            finally:
                _FIG_JOB = None
    return [f for group in out for f in group]


_FIG_JOB: tuple[Any, ...] | None = None


def _figure_workers(n_figures: int) -> int:
    """Processes for drawing: the cores available, when ``fork`` exists (POSIX)."""
    import multiprocessing as mp
    import os

    if "fork" not in mp.get_all_start_methods():
        return 1
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return max(1, min(n_figures, cores or 1))


def _draw_one(index: int) -> list[FigureInfo]:
    assert _FIG_JOB is not None
    makers, directory, pk, cells, metrics = _FIG_JOB
    with _pyplot() as plt:
        result: list[FigureInfo] = makers[index](plt, directory, pk, cells, metrics)
    return result


P = "case1-descend-z_minus_zd"
P_OTHER = "case1-descend-zd_minus_z"


def _fis_of(pk: _Picker, which: str) -> Any:
    from fuzzysmc.build import build_fis

    for (cond, _m, _s), (cell, _r) in pk.map.items():
        spec = getattr(cell.scenario.controller, which)
        if spec is not None and cond.startswith("case1"):
            return build_fis(spec, which)
    for cell, _r in pk.map.values():
        spec = getattr(cell.scenario.controller, which)
        if spec is not None:
            return build_fis(spec, which)
    return None


def _mf_panel(ax: Axes, variable: Any, unit: str) -> None:
    lo, hi = variable.universe
    pad = 0.15 * (hi - lo)
    x = np.linspace(lo - pad, hi + pad, 801)
    mu = variable.memberships(variable.clamp(x))
    for i, term in enumerate(variable.term_names):
        ax.plot(x, mu[i], label=term, color=_CYCLE[i % len(_CYCLE)])
    ax.axvspan(lo - pad, lo, color="0.85", lw=0)
    ax.axvspan(hi, hi + pad, color="0.85", lw=0)
    ax.set_xlim(lo - pad, hi + pad)
    ax.set_ylim(-0.03, 1.12)
    names = {"e": "tracking error e", "e_dot": "error rate ė", "s": "sliding variable s"}
    ax.set_xlabel(f"{names.get(variable.name, variable.name)} ({unit})")
    ax.set_ylabel("membership μ")
    ax.legend(loc="center right", ncols=1)


def _singleton_panel(ax: Axes, output: Any, unit: str, sym: str) -> None:
    vals = output.values
    ax.vlines(vals, 0.0, 1.0, color=_CYCLE[0], lw=1.6)
    ax.plot(vals, np.ones(len(vals)), "o", color=_CYCLE[0], ms=4)
    for name, v in output.terms:
        ax.annotate(
            name, (v, 1.0), xytext=(0, 4), textcoords="offset points", ha="center", fontsize=8
        )
    span = max(vals) - min(vals) or 1.0
    ax.set_xlim(min(vals) - 0.12 * span, max(vals) + 0.12 * span)
    ax.set_ylim(0.0, 1.25)
    ax.set_xlabel(f"{sym} ({unit})")
    ax.set_ylabel("singleton weight")


def _fig_memberships(
    plt: Any, d: Path, pk: _Picker, cells: Sequence[Cell], metrics: Sequence[Metrics]
) -> list[FigureInfo]:
    out = []
    slope, inter, gain = _fis_of(pk, "slope"), _fis_of(pk, "intercept"), _fis_of(pk, "gain")
    if slope is not None:
        fig, axs = plt.subplots(1, 3, figsize=(9.6, 2.9))
        _mf_panel(axs[0], slope.inputs[0], "m")
        _mf_panel(axs[1], slope.inputs[1], "m/s")
        _singleton_panel(axs[2], slope.output, "1/s", "slope λ")
        fig.suptitle("Slope tuner (Table 1): inputs e, ė and output singletons λ")
        out.append(
            FigureInfo(
                "fig02_slope_memberships",
                "Membership functions of the slope tuner (paper Fig. 2)",
                "Inputs e (m) and ė (m/s) with terms N, Z, P (shaded: outside the universe, where "
                "inputs are clamped) and the five output singletons VS…VL of λ (1/s). The paper gives "
                "no numbers; these are the documented defaults of docs/assumptions.md.",
                _save(plt, fig, d, "fig02_slope_memberships"),
            )
        )
    if inter is not None:
        fig, axs = plt.subplots(1, 3, figsize=(9.6, 2.9))
        _mf_panel(axs[0], inter.inputs[0], "m")
        _mf_panel(axs[1], inter.inputs[1], "m/s")
        _singleton_panel(axs[2], inter.output, "m/s", "intercept γ")
        fig.suptitle("Intercept tuner (Table 2): inputs e, ė and output singletons γ")
        out.append(
            FigureInfo(
                "fig04_intercept_memberships",
                "Membership functions of the intercept tuner (paper Fig. 4)",
                "The inputs are those of the slope tuner; the seven output singletons NL…PL of γ "
                "(m/s) are evenly spaced on [−0.5, 0.5] m/s.",
                _save(plt, fig, d, "fig04_intercept_memberships"),
            )
        )
    if gain is not None:
        fig, axs = plt.subplots(1, 2, figsize=(6.8, 2.9))
        _mf_panel(axs[0], gain.inputs[0], "m/s")
        _singleton_panel(axs[1], gain.output, "N", "hitting gain K")
        fig.suptitle("Gain tuner (Section 4): input s and output singletons K")
        out.append(
            FigureInfo(
                "fig05_gain_memberships",
                "Membership functions of the hitting-gain tuner (paper Fig. 5)",
                "Input s (m/s) with terms N, Z, P; output singletons S, M, L of K (N). The rules "
                "'s is N → K is S', 'Z → M', 'P → L' make K depend on the sign of s, hence on the "
                "error convention and the direction of the manoeuvre.",
                _save(plt, fig, d, "fig05_gain_memberships"),
            )
        )
    return out


def _fig_tuner_surfaces(
    plt: Any, d: Path, pk: _Picker, cells: Sequence[Cell], metrics: Sequence[Metrics]
) -> list[FigureInfo]:
    slope, inter, gain = _fis_of(pk, "slope"), _fis_of(pk, "intercept"), _fis_of(pk, "gain")
    if slope is None or inter is None or gain is None:
        return []
    fig, axs = plt.subplots(1, 3, figsize=(10.5, 3.3))
    e_lo, e_hi = slope.inputs[0].universe
    d_lo, d_hi = slope.inputs[1].universe
    ee, dd = np.meshgrid(np.linspace(e_lo, e_hi, 161), np.linspace(d_lo, d_hi, 161))
    got = pk.get(P, "fsmc_all")
    for ax, fis, sym, unit, cmap in (
        (axs[0], slope, "λ", "1/s", "viridis"),
        (axs[1], inter, "γ", "m/s", "RdBu_r"),
    ):
        zz = fis.evaluate_array(e=ee.ravel(), e_dot=dd.ravel()).reshape(ee.shape)
        if cmap == "RdBu_r":
            lim = math.ceil(10.0 * float(np.max(np.abs(zz)))) / 10.0 or 1.0
            cs = ax.contourf(ee, dd, zz, levels=np.linspace(-lim, lim, 21), cmap=cmap)
        else:
            cs = ax.contourf(ee, dd, zz, levels=15, cmap=cmap)
        fig.colorbar(cs, ax=ax, label=f"{sym} ({unit})")
        if got is not None:
            e, e_dot = _phase(got[1], _sigma_of(got[0].scenario))
            ax.plot(e, e_dot, color="w", lw=1.4)
            ax.plot(e, e_dot, color="k", lw=0.6, label="FSMC all, case 1 descent")
            ax.legend(loc="lower left")
        ax.set_xlabel("tracking error e (m)")
        ax.set_ylabel("error rate ė (m/s)")
    axs[0].set_title("slope tuner λ(e, ė), Table 1")
    axs[1].set_title("intercept tuner γ(e, ė), Table 2 (before the gate)")
    s_lo, s_hi = gain.inputs[0].universe
    ss = np.linspace(1.3 * s_lo, 1.3 * s_hi, 401)
    axs[2].plot(ss, gain.evaluate_array(s=ss), color=_CYCLE[0])
    axs[2].set_xlabel("sliding variable s (m/s)")
    axs[2].set_ylabel("hitting gain K (N)")
    axs[2].set_title("gain tuner K(s), Section 4")
    return [
        FigureInfo(
            "fig_tuner_surfaces",
            "Output surfaces of the three tuners",
            "λ and γ over (e, ė) and K over s, with the phase trajectory of FSMC (all) in the "
            "paper's condition (case 1, 10 m descent, e = z − z_d; white/black line). γ is shown "
            "before the quadrant gate, which zeroes it unless e·ė > 0: the reaching phase of a set-"
            "point step lies in the 2nd/4th quadrants, so the intercept tuner barely acts there.",
            _save(plt, fig, d, "fig_tuner_surfaces"),
        )
    ]


def _fig_disturbance(
    plt: Any, d: Path, pk: _Picker, cells: Sequence[Cell], metrics: Sequence[Metrics]
) -> list[FigureInfo]:
    got = pk.get(P, "smc") or next(iter(pk.map.values()))
    cell, r = got
    fig, axs = plt.subplots(1, 2, figsize=(9.0, 2.9), gridspec_kw={"width_ratios": [2.2, 1]})
    axs[0].step(r.time, r.traces["d"], where="post", color=_CYCLE[0], lw=0.6)
    axs[0].set_xlabel("time t (s)")
    axs[0].set_ylabel("disturbance force d (N)")
    axs[0].set_title(f"sampled Gaussian noise, seed {cell.scenario.seed}")
    m = r.time <= 3.0
    axs[1].step(r.time[m], r.traces["d"][m], where="post", color=_CYCLE[0], lw=0.9)
    axs[1].set_xlabel("time t (s)")
    axs[1].set_ylabel("d (N)")
    axs[1].set_title(f"first 3 s: held for {cell.scenario.disturbance.hold:g} s")
    return [
        FigureInfo(
            "fig10_disturbance",
            "The disturbance force (paper Fig. 10)",
            f"Zero-mean Gaussian samples, σ = {cell.scenario.disturbance.sigma:g} N, each held for "
            f"{cell.scenario.disturbance.hold:g} s, drawn from seed {cell.scenario.seed}; every "
            "controller of a comparison sees this same realisation.",
            _save(plt, fig, d, "fig10_disturbance"),
        )
    ]


def _fig_tracking(
    plt: Any, d: Path, pk: _Picker, cells: Sequence[Cell], metrics: Sequence[Metrics]
) -> list[FigureInfo]:
    fig, axs = plt.subplots(1, 2, figsize=(9.6, 3.6), sharey=False)
    for ax, cond, title in (
        (axs[0], P, "descent 0 → 10 m"),
        (axs[1], "case1-ascend-z_minus_zd", "ascent 10 → 0 m"),
    ):
        runs = pk.all(cond)
        if not runs:
            continue
        r0 = runs[0][1]
        ax.plot(r0.time, r0.traces["z_d"], color="0.55", lw=2.4, alpha=0.5, label="reference z_d")
        for cell, r in runs:
            _line(ax, cell, r.time, r.traces["z"])
        ax.set_xlim(0.0, min(40.0, float(r0.time[-1])))
        _depth_axis(ax)
        ax.set_xlabel("time t (s)")
        ax.set_ylabel("depth z (m, positive down)")
        ax.set_title(f"case 1, {title}, e = z − z_d")
    axs[0].legend(loc="upper right")
    return [
        FigureInfo(
            "fig11a_tracking",
            "Set-point tracking (paper Fig. 11a), both directions",
            "Depth of every controller (case 1, e = z − z_d, first realisation). Left the "
            "paper's 10 m descent, right the mirror ascent. The curves are close: all controllers "
            "share the "
            "equivalent control and λ0 = 0.2 1/s, which sets the sliding phase (e ∝ exp(−0.2 t)).",
            _save(plt, fig, d, "fig11a_tracking"),
        )
    ]


def _fig_phase_plane(
    plt: Any, d: Path, pk: _Picker, cells: Sequence[Cell], metrics: Sequence[Metrics]
) -> list[FigureInfo]:
    runs = pk.all(P)
    if not runs:
        return []
    fig, axs = plt.subplots(1, 2, figsize=(9.6, 3.8))
    curves = []
    for cell, r in runs:
        if cell.method.key in ("smc", "smc_kmax", "fsmc_all", "fsmc_gain"):
            e, e_dot = _phase(r, _sigma_of(cell.scenario))
            curves.append(
                (
                    e,
                    e_dot,
                    cell.method.label,
                    COLORS[cell.method.key],
                    STYLES.get(cell.method.key, "-"),
                )
            )
    lam0 = runs[0][0].scenario.controller.lam
    phi = runs[0][0].scenario.controller.phi
    _phase_axes(axs[0], curves, lam0, phi)
    axs[0].set_title("case 1 descent, e = z − z_d")
    curves2 = []
    for cell, r in pk.all(P_OTHER):
        if cell.method.key in ("smc", "smc_kmax", "fsmc_all", "fsmc_gain"):
            e, e_dot = _phase(r, _sigma_of(cell.scenario))
            curves2.append(
                (
                    e,
                    e_dot,
                    cell.method.label,
                    COLORS[cell.method.key],
                    STYLES.get(cell.method.key, "-"),
                )
            )
    if curves2:
        _phase_axes(axs[1], curves2, lam0, phi)
        axs[1].set_title("same manoeuvre, e = z_d − z")
    return [
        FigureInfo(
            "fig11b_phase_plane",
            "Phase plane with the sliding line (paper Fig. 11b)",
            "Trajectories in the controller's own (e, ė) from the start (dot) to the origin, with "
            "the nominal sliding line ė = −λ0 e (dotted; its ±φ boundary layer, 0.01 m/s, is too "
            "thin to see). With e = z − z_d the descent starts at e = −10 m and s < 0, so the gain "
            "tuner picks K < 20 N and FSMC reaches the line later than SMC; with e = z_d − z the "
            "signs flip and it reaches sooner (right).",
            _save(plt, fig, d, "fig11b_phase_plane"),
        )
    ]


def _snapshot_times(t: FloatArray, n: int, t_max: float) -> list[int]:
    ts = np.linspace(0.0, min(t_max, float(t[-1])), n)
    return [int(np.searchsorted(t, x)) for x in ts]


def _fig_rotation(
    plt: Any, d: Path, pk: _Picker, cells: Sequence[Cell], metrics: Sequence[Metrics]
) -> list[FigureInfo]:
    got = pk.get(P, "fsmc_slope")
    if got is None:
        return []
    cell, r = got
    e, e_dot = _phase(r, _sigma_of(cell.scenario))
    lam = r.signals["lam"]
    fig, axs = plt.subplots(1, 2, figsize=(9.6, 3.6), gridspec_kw={"width_ratios": [1.4, 1]})
    ax = axs[0]
    ax.plot(e, e_dot, color="k", lw=1.2, label="FSMC slope trajectory")
    ee = np.linspace(float(np.min(e)) - 0.5, max(float(np.max(e)), 0.0) + 0.5, 20)
    cmap = plt.get_cmap("viridis")
    t_reach = float(r.time[np.argmax(np.abs(r.signals["s"]) <= r.phi)])
    idx = _snapshot_times(r.time, 7, max(t_reach, 1.0))
    for j, k in enumerate(idx):
        c = cmap(j / max(1, len(idx) - 1))
        ax.plot(
            ee,
            -lam[k] * ee - r.signals["gamma"][k],
            color=c,
            lw=1.0,
            label=f"t = {r.time[k]:.1f} s, λ = {lam[k]:.3f}",
        )
        ax.plot(e[k], e_dot[k], "o", color=c, ms=4)
    ax.set_xlabel("tracking error e (m)")
    ax.set_ylabel("error rate ė (m/s)")
    ax.set_xlim(ee[0], ee[-1])
    ax.set_title("sliding line ė = −λ(t) e at several instants")
    ax.legend(loc="upper right", fontsize=6.8)
    axs[1].plot(r.time, lam, color=COLORS["fsmc_slope"], label="e = z − z_d")
    other = pk.get(P_OTHER, "fsmc_slope")
    if other is not None:
        axs[1].plot(
            other[1].time,
            other[1].signals["lam"],
            color=COLORS["fsmc_slope"],
            ls="--",
            label="e = z_d − z",
        )
    axs[1].axhline(cell.scenario.controller.lam, color="0.4", ls=":", lw=1.0, label="λ0 (SMC)")
    axs[1].set_xlim(0.0, min(40.0, float(r.time[-1])))
    axs[1].set_xlabel("time t (s)")
    axs[1].set_ylabel("slope λ (1/s)")
    axs[1].legend(loc="lower right")
    axs[1].set_title("λ(t), case 1 descent")
    return [
        FigureInfo(
            "fig01_07_rotation",
            "Rotation of the sliding line by the slope tuner (paper Figs. 1 and 7)",
            "Left: the trajectory of FSMC (slope) and the sliding line at seven instants of the "
            "reaching phase, coloured by time (dots: the state then). Right: λ(t) for both error "
            "conventions. The line rotates only while reaching: on the nominal line ė = −λ0 e the "
            "tuner returns exactly λ0 (the input ranges are in the ratio 2 m/s : 10 m = λ0, so the "
            "S and L rules cancel), and the sliding phase is that of SMC.",
            _save(plt, fig, d, "fig01_07_rotation"),
        )
    ]


def _fig_shift(
    plt: Any, d: Path, pk: _Picker, cells: Sequence[Cell], metrics: Sequence[Metrics]
) -> list[FigureInfo]:
    got = pk.get(P, "fsmc_intercept")
    if got is None:
        return []
    cell, r = got
    e, e_dot = _phase(r, _sigma_of(cell.scenario))
    gam = r.signals["gamma"]
    lam0 = cell.scenario.controller.lam
    fig, axs = plt.subplots(1, 2, figsize=(9.6, 3.6), gridspec_kw={"width_ratios": [1.2, 1]})
    ax = axs[0]
    mask = r.time >= 25.0
    ax.plot(e[mask] * 1e3, e_dot[mask] * 1e3, color="k", lw=0.8, label="trajectory, t ≥ 25 s")
    order = np.argsort(np.abs(gam))[::-1]
    picks = [int(order[0])] if gam[order[0]] != 0.0 else []
    neg = np.flatnonzero(gam < 0.0)
    if neg.size:
        picks.append(int(neg[np.argmin(gam[neg])]))
    xlim = np.array(ax.get_xlim())
    ee = np.linspace(xlim[0], xlim[1], 10) / 1e3
    ax.plot(ee * 1e3, (-lam0 * ee) * 1e3, color="0.3", ls=":", label="γ = 0")
    for k, c in zip(picks, (_CYCLE[1], _CYCLE[0]), strict=False):
        ax.plot(
            ee * 1e3,
            (-lam0 * ee - gam[k]) * 1e3,
            color=c,
            label=f"t = {r.time[k]:.2f} s, γ = {gam[k] * 1e3:+.2f} mm/s",
        )
    ax.set_xlabel("tracking error e (mm)")
    ax.set_ylabel("error rate ė (mm/s)")
    ax.set_title("shifted lines ė = −λ0 e − γ near the origin")
    ax.legend(loc="best", fontsize=6.8)
    axs[1].plot(r.time, gam * 1e3, color=COLORS["fsmc_intercept"], lw=0.8)
    axs[1].set_xlabel("time t (s)")
    axs[1].set_ylabel("intercept γ (mm/s)")
    frac = 100.0 * float(np.mean(gam != 0.0))
    axs[1].set_title(f"γ(t): gate open {frac:.0f} % of the time")
    return [
        FigureInfo(
            "fig03_08_shift",
            "Shifting of the sliding line by the intercept tuner (paper Figs. 3 and 8)",
            "FSMC (intercept), case 1 descent. The gate opens only where e·ė > 0 (1st/3rd "
            "quadrants), which the reaching phase of a step never visits; it opens near the origin, "
            "where Table 2 outputs almost 0. The shift stays below a few mm/s (note the units), "
            "so the intercept tuner changes the step response by less than 0.1 %.",
            _save(plt, fig, d, "fig03_08_shift"),
        )
    ]


def _fig_gain_angle(
    plt: Any, d: Path, pk: _Picker, cells: Sequence[Cell], metrics: Sequence[Metrics]
) -> list[FigureInfo]:
    fig, axs = plt.subplots(3, 1, figsize=(6.6, 6.4), sharex=True)
    for cond, ls, tag in ((P, "-", "e = z − z_d"), (P_OTHER, "--", "e = z_d − z")):
        for key in ("smc", "fsmc_gain"):
            got = pk.get(cond, key)
            if got is None:
                continue
            cell, r = got
            sg = _sigma_of(cell.scenario)
            col = COLORS[key]
            lab = f"{cell.method.label}, {tag}"
            axs[0].plot(r.time, r.signals["k"], color=col, ls=ls, label=lab)
            axs[1].plot(r.time, approach_angle(r, sg), color=col, ls=ls, lw=1.0, label=lab)
            axs[2].plot(r.time, np.abs(r.signals["s"]), color=col, ls=ls, label=lab)
    axs[0].set_ylabel("hitting gain K (N)")
    axs[0].legend(loc="lower right", fontsize=7, ncols=2)
    axs[1].set_ylabel("approach angle α (deg)")
    axs[1].set_ylim(-10.0, 95.0)
    axs[2].set_ylabel("|s| (m/s)")
    axs[2].set_xlabel("time t (s)")
    axs[2].set_xlim(0.0, 12.0)
    fig.suptitle("Hitting gain and approach angle, case 1 descent")
    return [
        FigureInfo(
            "fig09_gain_angle",
            "Hitting gain and approach angle over time (paper Fig. 9)",
            "K(t), the approach angle α = atan2(−sgn(s)·ṡ, |ė − λë|) between the phase velocity "
            "and the sliding line (90° = straight at the line; finite differences of the logged s "
            "and ė), and |s|, for SMC and FSMC (gain) under both error conventions. The fuzzy gain "
            "follows the sign of s: below 20 N with e = z − z_d, above with e = z_d − z.",
            _save(plt, fig, d, "fig09_gain_angle"),
        )
    ]


def _fig_convergence(
    plt: Any, d: Path, pk: _Picker, cells: Sequence[Cell], metrics: Sequence[Metrics]
) -> list[FigureInfo]:
    runs = pk.all(P)
    if not runs:
        return []
    fig, axs = plt.subplots(1, 2, figsize=(9.6, 3.5), sharey=True)
    for cell, r in runs:
        _line(axs[0], cell, r.time, np.maximum(np.abs(r.signals["s"]), 1e-5))
        _line(axs[1], cell, r.time, np.maximum(np.abs(r.signals["s_nom"]), 1e-5))
    phi = runs[0][0].scenario.controller.phi
    for ax, title in (
        (axs[0], "own surface |s| = |ė + λ e + γ|"),
        (axs[1], "nominal surface |s_nom| = |ė + λ0 e|"),
    ):
        ax.set_yscale("log")
        ax.axhline(phi, color="0.3", ls=":", lw=1.0)
        ax.annotate("φ", (0.5, phi), xytext=(0, 2), textcoords="offset points", fontsize=8)
        ax.set_xlim(0.0, 15.0)
        ax.set_xlabel("time t (s)")
        ax.set_title(title)
    axs[0].set_ylabel("|s| (m/s)")
    axs[0].legend(loc="lower left", ncols=2)
    return [
        FigureInfo(
            "fig12_convergence",
            "Speed of convergence to the sliding surface (paper Fig. 12)",
            "|s| on a log scale, case 1 descent, e = z − z_d, first realisation. The reaching "
            "time is the first instant with |s| ≤ φ (dotted). Left: each controller's own "
            "(possibly rotated or "
            "shifted) surface; right: the fixed nominal surface, comparable across controllers.",
            _save(plt, fig, d, "fig12_convergence"),
        )
    ]


def _fig_error(
    plt: Any, d: Path, pk: _Picker, cells: Sequence[Cell], metrics: Sequence[Metrics]
) -> list[FigureInfo]:
    fig, axs = plt.subplots(1, 2, figsize=(9.6, 3.5))
    for ax, cond, tag in ((axs[0], P, "e = z − z_d"), (axs[1], P_OTHER, "e = z_d − z")):
        runs = pk.all(cond)
        for cell, r in runs:
            _line(ax, cell, r.time, r.error)
        if runs:
            band = 0.02 * runs[0][1].ref_scale
            ax.axhspan(-band, band, color="0.8", lw=0)
        ax.set_xlim(0.0, 30.0)
        ax.set_xlabel("time t (s)")
        ax.set_ylabel("depth error z − z_d (m)")
        ax.set_title(f"case 1 descent, controllers using {tag}")
        ins = ax.inset_axes((0.45, 0.12, 0.5, 0.45))
        for cell, r in runs:
            m = (r.time >= 2.0) & (r.time <= 10.0)
            _line(ins, cell, r.time[m], r.error[m], lw=1.0)
        ins.set_title("2–10 s", fontsize=7)
        ins.tick_params(labelsize=6.5)
    axs[0].legend(loc="upper left", fontsize=6.8, ncols=2)
    return [
        FigureInfo(
            "fig13_error",
            "Transient and tracking error (paper Fig. 13)",
            "Depth error z − z_d (m) of every controller, case 1 descent, for each internal error "
            "convention (the plotted error is always z − z_d). Grey band: the 2 % band (±0.2 m). "
            "Inset: the reaching phase, where the controllers differ.",
            _save(plt, fig, d, "fig13_error"),
        )
    ]


def _fig_case2(
    plt: Any, d: Path, pk: _Picker, cells: Sequence[Cell], metrics: Sequence[Metrics]
) -> list[FigureInfo]:
    cond = "case2-descend-z_minus_zd"
    runs = pk.all(cond)
    if not runs:
        return []
    fig, axs = plt.subplots(1, 2, figsize=(9.6, 3.5))
    r0 = runs[0][1]
    axs[0].plot(r0.time, r0.traces["z_d"], color="0.55", lw=2.4, alpha=0.5, label="reference z_d")
    for cell, r in runs:
        _line(axs[0], cell, r.time, r.traces["z"])
        _line(axs[1], cell, r.time, r.error)
    _depth_axis(axs[0])
    axs[0].set_ylabel("depth z (m, positive down)")
    axs[1].set_ylabel("depth error z − z_d (m)")
    for ax in axs:
        ax.set_xlim(0.0, 40.0)
        ax.set_xlabel("time t (s)")
    axs[0].legend(loc="upper right")
    axs[0].set_title("case 2: true plant 55 kg, 275 kg/m; model 50 kg, 250 kg/m")
    axs[1].set_title("error, e = z − z_d controllers")
    return [
        FigureInfo(
            "fig14_case2",
            "Transient response with parametric uncertainty (paper Fig. 14)",
            "Case 2 (true mass and damping +10 %, the controller keeps the nominal values), 10 m "
            "descent, e = z − z_d, first realisation. The drag the model does not cancel, "
            "(275 − 250) w|w|, grows with speed until it balances K, capping the heave speed "
            "near √(K / 25 kg/m) "
            "(0.75 m/s for SMC): every controller reaches about twice as late as in case 1, and the "
            "larger constant gain (SMC K=30) is the fastest.",
            _save(plt, fig, d, "fig14_case2"),
        )
    ]


def _fig_sine(
    plt: Any, d: Path, pk: _Picker, cells: Sequence[Cell], metrics: Sequence[Metrics]
) -> list[FigureInfo]:
    cond = "case2-sine-z_minus_zd"
    runs = pk.all(cond)
    if not runs:
        return []
    fig, axs = plt.subplots(1, 2, figsize=(9.6, 3.4))
    r0 = runs[0][1]
    axs[0].plot(r0.time, r0.traces["z_d"], color="0.5", lw=2.5, alpha=0.6, label="reference z_d")
    for cell, r in runs:
        if cell.method.key in ("smc", "fsmc_all"):
            _line(axs[0], cell, r.time, r.traces["z"], lw=1.0)
        _line(axs[1], cell, r.time, r.error * 1e3, lw=0.9)
    _depth_axis(axs[0])
    axs[0].set_ylabel("depth z (m, positive down)")
    axs[0].legend(loc="upper right")
    axs[0].set_title("case 2, sinusoid 10 ± 2 m, period 30 s")
    axs[1].set_ylabel("depth error z − z_d (mm)")
    axs[1].set_title("tracking error (note: millimetres)")
    axs[1].legend(loc="upper right", ncols=2, fontsize=6.8)
    for ax in axs:
        ax.set_xlabel("time t (s)")
    return [
        FigureInfo(
            "fig_sine_tracking",
            "Tracking a smooth sinusoidal depth trajectory",
            "Case 2 (model error), e = z − z_d, first realisation; the vehicle starts on the "
            "trajectory. All controllers stay within millimetres; the errors come from the noise "
            "and the model "
            "mismatch, and the larger constant gain tracks best.",
            _save(plt, fig, d, "fig_sine_tracking"),
        )
    ]


def _fig_thrust(
    plt: Any, d: Path, pk: _Picker, cells: Sequence[Cell], metrics: Sequence[Metrics]
) -> list[FigureInfo]:
    ideal = pk.all(P)
    limited = pk.all("case1-descend_thrust-z_minus_zd")
    if not ideal or not limited:
        return []
    fig, axs = plt.subplots(1, 3, figsize=(10.5, 3.3))
    for cell, r in ideal:
        if cell.method.key in ("smc", "fsmc_all"):
            _line(axs[0], cell, r.time, r.traces["u_sat"], lw=1.0)
            _line(axs[1], cell, r.time, r.traces["w"])
            _line(axs[2], cell, r.time, r.traces["z"])
    limit = limited[0][0].scenario.actuator.thrust_max
    for cell, r in limited:
        if cell.method.key in ("smc", "fsmc_all"):
            col = COLORS[cell.method.key]
            lab = f"{cell.method.label}, |u| ≤ {limit:g} N"
            axs[0].plot(r.time, r.traces["u_sat"], color=col, ls=":", lw=1.2, label=lab)
            axs[1].plot(r.time, r.traces["w"], color=col, ls=":", lw=1.2, label=lab)
            axs[2].plot(r.time, r.traces["z"], color=col, ls=":", lw=1.2, label=lab)
    axs[0].axhspan(-limit, limit, color="0.85", lw=0)
    axs[0].set_ylabel("thrust u (N, positive down)")
    axs[1].set_ylabel("heave speed w (m/s)")
    axs[2].set_ylabel("depth z (m, positive down)")
    _depth_axis(axs[2])
    for ax in axs:
        ax.set_xlim(0.0, 40.0)
        ax.set_xlabel("time t (s)")
    axs[0].legend(loc="upper right", fontsize=6.8)
    fig.suptitle("What the 10 m step demands: ideal thruster (solid) vs a realistic limit (dotted)")
    return [
        FigureInfo(
            "fig_thrust_demand",
            "Thrust and heave speed demanded by the 10 m step",
            f"Case 1 descent, e = z − z_d. With an ideal thruster the controllers command about "
            f"400 N and reach 1.2 m/s; the grey band is ±{limit:g} N, what two small vertical "
            "thrusters give (docs/assumptions.md, Physical realism). With the limit, the descent is "
            "thrust-bound and all controllers behave almost alike.",
            _save(plt, fig, d, "fig_thrust_demand"),
        )
    ]


def _fig_verdict(
    plt: Any, d: Path, pk: _Picker, cells: Sequence[Cell], metrics: Sequence[Metrics]
) -> list[FigureInfo]:
    from fuzzysmc.tables import aggregate

    want = [("smc", "SMC"), ("smc_kmax", "SMC K=30"), ("fsmc_all", "FSMC all")]
    conds: list[Any] = []
    vals: dict[tuple[str, str], dict[str, list[float]]] = {}
    for c, m in zip(cells, metrics, strict=True):
        if c.condition.manoeuvre == "sine":
            continue
        if c.condition not in conds:
            conds.append(c.condition)
        slot = vals.setdefault((c.condition.key, c.method.key), {"t_reach_nominal": [], "iae": []})
        slot["t_reach_nominal"].append(m.t_reach_nominal)
        slot["iae"].append(m.iae)
    if not conds:
        return []
    fig, axs = plt.subplots(1, 2, figsize=(10.0, 0.42 * len(conds) + 1.4), sharey=True)
    y = np.arange(len(conds))
    h = 0.26
    for ax, metric, xlab in (
        (axs[0], "t_reach_nominal", "nominal reaching time (s)"),
        (axs[1], "iae", "IAE (m s)"),
    ):
        for j, (key, lab) in enumerate(want):
            means, stds = [], []
            for c in conds:
                a = aggregate(vals.get((c.key, key), {metric: [math.nan]})[metric], None)
                means.append(a.mean)
                stds.append(a.std if math.isfinite(a.std) else 0.0)
            ax.barh(
                y + (j - 1) * h,
                means,
                height=h,
                xerr=stds,
                color=COLORS[key],
                label=lab,
                alpha=0.9 if key != "smc_kmax" else 0.7,
                error_kw={"lw": 0.8},
            )
        ax.set_xlabel(xlab)
    axs[0].set_yticks(y, [c.short.replace("descend_thrust", "descend, 80 N") for c in conds])
    axs[0].invert_yaxis()
    fig.legend(*axs[0].get_legend_handles_labels(), loc="outside lower center", ncols=3)
    fig.suptitle("Every step condition: mean ± std over the seeds (shorter bars are better)")
    return [
        FigureInfo(
            "fig_verdict",
            "Where fuzzy tuning beats conventional SMC, and where it does not",
            "Nominal reaching time and IAE of SMC, SMC K=30 and FSMC (all) in every step condition "
            "(case · manoeuvre · error convention), mean ± sample std over the seeds. FSMC (all) is "
            "faster than SMC only in the combinations where s starts positive (descent with "
            "e = z_d − z, ascent with e = z − z_d), and never faster than SMC K=30.",
            _save(plt, fig, d, "fig_verdict"),
        )
    ]
