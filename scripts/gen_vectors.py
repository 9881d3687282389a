"""Generate the C runtime's golden test vectors from the Python reference.

Writes ``runtime/tests/vectors/golden_vectors.h``: fuzzy systems (the paper's three tuners under
every conjunction and defuzzifier) with inputs and the Python outputs; controller step sequences
(conventional and fuzzy-tuned SMC in both error conventions and every gating mode) with the Python
command and signals; and the edge rows of the non-finite rule for those
controllers, PID, super-twisting, integral SMC and the cascaded hold, each estimator, single RK4
steps and the metrics. ``runtime/tests/test_vectors.c`` replays them with no Python involved. Only
this script writes the file, and only when asked:

    .venv/bin/python scripts/gen_vectors.py --update        # the tracked header
    .venv/bin/python scripts/gen_vectors.py --out PATH      # anywhere else (the parity test does)

Inputs built from transcendental functions (``np.sin``, ``np.exp``, ``np.cos``) are rounded onto a
dyadic grid (:func:`_exact`): NumPy computes float64 ``exp``/``sin``/``cos`` with its own SIMD kernels on
some CPUs (AVX-512) and with the C library on others, and the last digits differ. On the grid every
machine gets the same inputs, so the outputs (basic IEEE operations) are the same; the comparison rule
for what remains is in ``docs/architecture.md`` ("Golden vectors").
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

import fuzzysmc
from fuzzysmc import cbackend
from fuzzysmc.control import (
    PID,
    CascadedDepthHold,
    IntegralSMC,
    NominalModel,
    SuperTwistingSMC,
    error_sign,
)
from fuzzysmc.estimators import DifferenceEstimator, KalmanCA, LevantDifferentiator, ModelKalman
from fuzzysmc.export_text import _fis_initializer, c_real, cfg_initializer
from fuzzysmc.fuzzy import presets
from fuzzysmc.metrics import METRIC_NAMES, compute_metrics
from fuzzysmc.plants import DepthPlant, Disturbance
from fuzzysmc.plants.depth import HeaveBatch, Held
from fuzzysmc.reference import RefSample
from fuzzysmc.result import Result
from fuzzysmc.scenario.kinds import c_model

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "runtime" / "tests" / "vectors" / "golden_vectors.h"
N_FIS_POINTS = 64
N_STEPS = 40


def _exact(x: np.ndarray) -> np.ndarray:
    """``x`` rounded to a multiple of 2**-24: the same numbers on every CPU and C library."""
    return np.round(np.asarray(x, dtype=np.float64) * 2.0**24) / 2.0**24


def _array(name: str, values: np.ndarray) -> str:
    body = ", ".join(c_real(float(v)) for v in np.ravel(values))
    return f"static const fsmc_real_t {name}[{values.size}] = {{{body}}};"


# ---- edge rows and the other components ----------------------------------------------------------
NAN, INF = math.nan, math.inf
SIG12 = ("u", "s", "s_nom", "lam", "gamma", "k", "u_eq", "u_sw", "v", "integral", "w_d", "u_ff")
EST_COLS = ("z_hat", "w_hat", "innovation", "nis", "x2", "w_std")
METRIC_COLS = tuple(f for f in METRIC_NAMES if f != "status")

#: Controller input rows (t, z, w, z_d, zd_dot, zd_ddot), in sequences replayed from a reset:
#: every build ("edge") and double builds only ("huge": values a float cannot hold).
EDGE_SEQS: tuple[tuple[tuple[float, ...], ...], ...] = (
    (
        (0.0, NAN, 0.0, 10.0, 0.0, 0.0),  # NaN first depth: rejected, the gate does not latch
        (0.01, 0.0, -0.3, 10.0, 0.0, 0.0),  # the first accepted step (first/third quadrant)
        (0.02, 0.5, INF, 10.0, 0.0, 0.0),
        (0.03, 0.5, -0.2, NAN, 0.0, 0.0),  # NaN z_d
        (0.04, 0.6, -0.2, 10.0, -INF, 0.0),
        (0.05, 0.6, -0.2, 10.0, 0.0, NAN),
        (NAN, 0.6, -0.2, 10.0, 0.0, 0.0),  # NaN t
        (0.07, 12.0, 0.4, 10.0, 0.0, 0.0),
        (0.08, 11.0, 0.2, 10.0, 0.0, 0.0),
        (0.09, -3.0, 2.0, 10.0, 0.0, 0.0),  # large error: saturated switching and clamps
    ),
    (
        (0.0, 0.0, INF, 10.0, 0.0, 0.0),  # inf first velocity
        (0.01, 0.0, 0.3, 10.0, 0.0, 0.0),  # the first accepted step (second/fourth quadrant)
        (0.02, 0.2, -0.3, 10.0, 0.0, 0.0),
        (0.03, -INF, 0.0, 10.0, 0.0, 0.0),
        (0.04, 0.4, 0.3, 10.0, 0.5, 0.1),
    ),
)
HUGE_SEQS: tuple[tuple[tuple[float, ...], ...], ...] = (
    (
        (0.0, 0.0, 1e200, 10.0, 0.0, 0.0),  # the drag term overflows: rejected (SMC family)
        (0.01, 0.0, -0.3, 10.0, 0.0, 0.0),
        (0.02, 1e300, 0.0, -1e300, 0.0, 0.0),  # a huge finite error
        (0.03, 12.0, 0.4, 10.0, 0.0, 0.0),
        (0.04, 1e150, 1e150, 0.0, 0.0, 0.0),
    ),
)


def _seq_arrays(name: str, seqs: tuple[tuple[tuple[float, ...], ...], ...]) -> list[str]:
    rows = np.array([r for seq in seqs for r in seq], dtype=np.float64)
    lens = ", ".join(str(len(seq)) for seq in seqs)
    return [
        _array(f"{name}_in", rows),
        f"static const int {name}_len[{len(seqs)}] = {{{lens}}};",
        f"#define {name.upper()}_NSEQ {len(seqs)}",
        f"#define {name.upper()}_NROWS {rows.shape[0]}",
    ]


def _ctrl_rows(
    ctrl: Any, seqs: tuple[tuple[tuple[float, ...], ...], ...], cols: tuple[str, ...]
) -> tuple[np.ndarray, np.ndarray]:
    """Python command and signals (NaN where absent) and status (3 rejected, 0) of each row."""
    out, st = [], []
    with np.errstate(all="ignore"):
        for seq in seqs:
            ctrl.reset(1)
            for t, z, w, zd, zv, za in seq:
                ref = RefSample(np.array([zd]), np.array([zv]), np.array([za]))
                u, sig = ctrl.step(float(t), np.array([z]), np.array([w]), ref)
                sig = {"u": u, **sig}
                out.append([float(sig[c][0]) if c in sig else NAN for c in cols])
                st.append(3 if float(sig["nonfinite"][0]) == 1.0 else 0)
    return np.array(out), np.array(st)


def _ints(name: str, values: np.ndarray) -> str:
    return f"static const int {name}[{values.size}] = {{{', '.join(str(int(v)) for v in values)}}};"


def _nominal() -> NominalModel:
    return NominalModel(mass=50.0, damping=250.0, disturbance=1.5)


def _model_c(nm: NominalModel) -> str:
    """The C initializer of ``nm`` as a ``fsmc_model_t``."""
    return "{" + ", ".join(f".{k} = {c_real(v)}" for k, v in c_model(nm).items()) + "}"


def _baselines() -> list[tuple[str, Any, str]]:
    """(C initializer of a fsmc_sim_ctrl_cfg_t, python controller, label) of each baseline case."""
    nm = _nominal()
    dt = 0.01
    cases: list[tuple[str, Any, str]] = []
    for kp, ki, kd, lim in ((40.0, 4.0, 60.0, 30.0), (40.0, 4.0, 60.0, INF)):
        cases.append(
            (
                f".kind = FSMC_CTRL_PID, .dt = {c_real(dt)}, .pid = {{.kp = {c_real(kp)}, "
                f".ki = {c_real(ki)}, .kd = {c_real(kd)}, .u_limit = {c_real(lim)}}}",
                PID(kp, ki, kd, dt, lim),
                f"pid u_limit {lim}",
            )
        )
    for error in ("z_minus_zd", "zd_minus_z"):
        sg = error_sign(error)
        st = SuperTwistingSMC(nm, lam=0.2, k1=47.4, k2=22.0, dt=dt, error=error)
        cases.append(
            (
                f".kind = FSMC_CTRL_STSMC, .dt = {c_real(dt)}, .stsmc = {{.sigma = {c_real(sg)}, "
                f".lam = {c_real(0.2)}, .k1 = {c_real(47.4)}, .k2 = {c_real(22.0)}, "
                f".model = {_model_c(nm)}}}",
                st,
                f"super_twisting {error}",
            )
        )
        for initial, code in (("zero_surface", 0), ("zero", 1)):
            for switching, sw in (("sat", 0), ("tanh", 2)):
                ismc = IntegralSMC(
                    nm, 0.2, 20.0, 0.05, dt, switching=switching, error=error, initial=initial
                )
                cases.append(
                    (
                        f".kind = FSMC_CTRL_ISMC, .dt = {c_real(dt)}, .phi = {c_real(0.05)}, "
                        f".ismc = {{.sigma = {c_real(sg)}, .lam = {c_real(0.2)}, "
                        f".k = {c_real(20.0)}, .model = {_model_c(nm)}, "
                        f".switching = {sw}, .initial = {code}}}",
                        ismc,
                        f"integral_smc {error} {initial} {switching}",
                    )
                )
    for ff, lim in ((True, 30.0), (False, INF)):
        cas = CascadedDepthHold(nm, 0.5, 200.0, 200.0, 0.5, lim, dt, ff, 0.2)
        cases.append(
            (
                f".kind = FSMC_CTRL_CASCADE, .dt = {c_real(dt)}, .cascade = {{"
                f".kp_depth = {c_real(0.5)}, .kp_rate = {c_real(200.0)}, "
                f".ki_rate = {c_real(200.0)}, .rate_max = {c_real(0.5)}, "
                f".u_limit = {c_real(lim)}, .lam = {c_real(0.2)}, .model = {_model_c(nm)}, "
                f".feedforward = {int(ff)}}}",
                cas,
                f"cascaded feedforward={ff} u_limit {lim}",
            )
        )
    return cases


def _estimators() -> list[tuple[str, Callable[[], Any], str]]:
    nm = _nominal()
    dt = 0.01
    common = f".dt = {c_real(dt)}"
    return [
        (f".kind = FSMC_EST_DIFFERENCE, {common}", lambda: DifferenceEstimator(dt), "difference"),
        (
            f".kind = FSMC_EST_LEVANT, {common}, .lipschitz = {c_real(1.0)}, "
            f".lambda0 = {c_real(1.1)}, .lambda1 = {c_real(1.5)}",
            lambda: LevantDifferentiator(dt, 1.0, 1.1, 1.5),
            "levant",
        ),
        (
            f".kind = FSMC_EST_KALMAN, {common}, .jerk_psd = {c_real(0.2)}, "
            f".noise_std = {c_real(0.01)}, .init_std_w = {c_real(0.5)}, "
            f".init_std_x2 = {c_real(0.5)}",
            lambda: KalmanCA(dt, 0.2, 0.01, 0.5, 0.5),
            "kalman",
        ),
        (
            f".kind = FSMC_EST_MODEL, {common}, .accel_psd = {c_real(1e-3)}, "
            f".bias_psd = {c_real(1e-3)}, .noise_std = {c_real(0.01)}, "
            f".init_std_w = {c_real(0.5)}, .init_std_x2 = {c_real(0.5)}, "
            f".model = {_model_c(nm)}",
            lambda: ModelKalman(dt, nm, 1e-3, 1e-3, 0.01, 0.5, 0.5),
            "model",
        ),
    ]


def _est_seqs(rng: np.random.Generator) -> tuple[tuple[tuple[float, ...], ...], ...]:
    """Estimator rows (y, fresh, u): a decimated sensor with dropouts, and a NaN first reading."""
    k = np.arange(36)
    z = _exact(2.0 + 0.3 * k * 0.01 + 0.5 * np.sin(k * 0.05))
    y = z + 0.01 * rng.standard_normal(k.size)
    fresh = (k % 3 == 0).astype(np.float64)
    y = np.where(fresh == 1.0, y, np.nan)
    held = np.empty_like(y)  # the held reading between samples
    for i in range(k.size):
        held[i] = y[i] if fresh[i] else held[i - 1]
    u = rng.uniform(-30.0, 30.0, k.size)
    held[12] = NAN  # a fresh NaN sample, held over the next two periods
    held[13] = held[14] = NAN
    held[21] = INF
    u[25] = NAN
    u[26] = -INF
    first = [(NAN, 1.0, 0.0), (NAN, 0.0, 5.0), (2.0, 1.0, 5.0), (2.01, 0.0, 5.0)]
    first += [(2.0 + 0.01 * i, 1.0, 1.0) for i in range(1, 6)]
    return (
        tuple(zip(held.tolist(), fresh.tolist(), u.tolist(), strict=True)),
        tuple(first),
    )


EST_HUGE = (
    (
        (1.7e308, 1.0, 0.0),
        (-1.7e308, 1.0, 0.0),  # the differences overflow: re-initialised at the next reading
        (1.7e308, 1.0, 0.0),
        (-1.7e308, 1.0, 0.0),
        (3.0, 1.0, 0.0),
        (3.01, 1.0, 0.0),
        (3.02, 0.0, 1e300),
    ),
)


def _est_rows(make: Callable[[], Any], seqs: Any, kind: str) -> tuple[np.ndarray, np.ndarray]:
    # column -> the python signal: the C signal est_<column>, named as the runtime's table says
    result_name = {sig: name for name, sig in cbackend.require().est_signals[kind]}
    names = {c: result_name.get(f"est_{c}", f"est_{c}") for c in EST_COLS[2:]}
    out, st = [], []
    with np.errstate(all="ignore"):
        for seq in seqs:
            est = make()
            est.reset(1)
            for y, fresh, u in seq:
                z_hat, w_hat, sig = est.update(
                    np.array([y]), np.array([fresh == 1.0]), np.array([u])
                )
                row = [float(z_hat[0]), float(w_hat[0])]
                row += [float(sig[names[c]][0]) if names[c] in sig else NAN for c in EST_COLS[2:]]
                out.append(row)
                dropped = (fresh == 1.0 and not math.isfinite(y)) or (
                    kind == "model" and not math.isfinite(u)
                )
                bad = dropped or not (math.isfinite(row[0]) and math.isfinite(row[1]))
                st.append(3 if bad else 0)
    return np.array(out), np.array(st)


def _plant_c(p: DepthPlant, d: Disturbance) -> str:
    return (
        f"{{{{{c_real(p.mass)}, {c_real(p.damping)}, {c_real(p.mass_amplitude)}, "
        f"{c_real(p.mass_period)}, {c_real(p.damping_amplitude)}, {c_real(p.damping_period)}, "
        f"{c_real(p.linear_damping)}, {c_real(p.net_weight)}, {int(p.surface)}}}, "
        f"{{{c_real(d.bias)}, {c_real(d.amplitude)}, {c_real(d.period)}, {c_real(d.phase)}}}}}"
    )


def _rk4_cases() -> tuple[list[tuple[Any, ...]], list[tuple[Any, ...]]]:
    """(plant, disturbance, tau, t, h, u, (d, m_off, v_c), (z, w, u_a)): every build, double."""
    paper = (DepthPlant(), Disturbance())
    varying = (
        DepthPlant(mass_amplitude=0.2, mass_period=7.0, damping_amplitude=0.3, damping_period=5.0),
        Disturbance(bias=2.0, amplitude=4.0, period=3.0, phase=0.5),
    )
    general = (  # the general heave model: linear damping and net weight (BlueROV2-like)
        DepthPlant(mass=32.18, damping=190.0, linear_damping=33.0, net_weight=-2.3),
        Disturbance(bias=1.0),
    )
    general_varying = (
        DepthPlant(
            mass=32.18,
            damping=190.0,
            linear_damping=3.0,
            net_weight=4.0,
            mass_amplitude=0.1,
            mass_period=6.0,
        ),
        Disturbance(amplitude=2.0, period=4.0),
    )
    every = [
        (*paper, 0.0, 1.23, 0.001, 20.0, (3.1, None, None), (2.0, 0.3, 0.0)),
        (*paper, 0.0, 0.0, 0.01, -35.0, (-4.0, None, None), (-1.0, -0.8, 0.0)),
        (*varying, 0.0, 2.5, 0.001, -15.0, (0.7, None, None), (5.0, -0.2, 0.0)),
        (*paper, 0.2, 0.4, 0.001, 12.0, (0.0, None, None), (1.0, 0.1, 5.0)),
        (*varying, 0.1, 31.0, 0.001, 8.0, (17.0, -2.0, 0.05), (9.5, 0.02, 7.5)),
        (*paper, 0.0, 0.0, 0.001, 1.0e4, (0.0, None, 0.1), (0.0, 0.0, 0.0)),
        (*paper, 0.0, 0.0, 0.001, 5.0, (0.0, None, None), (NAN, 0.0, 0.0)),
        (*paper, 0.0, 0.0, 0.001, 5.0, (0.0, None, None), (0.0, INF, 0.0)),
        (*general, 0.0, 0.5, 0.01, 60.0, (0.4, None, None), (3.0, 0.2, 0.0)),
        (*general, 0.15, 1.0, 0.01, -80.0, (0.0, None, 0.05), (1.0, -0.4, 10.0)),
        (*general_varying, 0.0, 2.0, 0.005, 25.0, (0.0, -1.0, None), (4.0, 0.6, 0.0)),
    ]
    double = [(*paper, 0.0, 0.0, 0.001, 5.0, (0.0, None, None), (0.0, 1e200, 0.0))]
    return every, double


def _rk4_rows(cases: list[tuple[Any, ...]], name: str) -> list[str]:
    plants, xs, outs = [], [], []
    with np.errstate(all="ignore"):
        for plant, dist, tau, t, h, u, (d, m_off, v_c), (z, w, ua) in cases:
            batch = HeaveBatch([plant], [dist], np.array([tau]))
            held = Held(
                np.array([d]),
                None if m_off is None else np.array([m_off]),
                None if v_c is None else np.array([v_c]),
            )
            one = np.array([z]), np.array([w]), np.array([ua])
            res = batch.rk4(t, h, *one, np.array([u]), held)
            plants.append(_plant_c(plant, dist))
            xs.append([tau, t, h, u, d, m_off or 0.0, v_c or 0.0, z, w, ua])
            outs.append([float(v[0]) for v in res])
    return [
        "static const struct { fsmc_plant_t plant; fsmc_dist_t dist; } "
        f"{name}_model[{len(cases)}] = {{{', '.join(plants)}}};",
        _array(f"{name}_in", np.array(xs)),
        _array(f"{name}_out", np.array(outs)),
        f"#define {name.upper()}_N {len(cases)}",
    ]


def _metric_cases() -> list[tuple[Any, ...]]:
    """(reference C initializer, python step data or None, dt, phi, z, z_d, w, u, s, s_nom, diverged)."""
    n, dt = 60, 0.05
    t = np.arange(n) * dt
    z = _exact(10.0 * (1.0 - np.exp(-t / 0.4) * np.cos(2.0 * t)))
    w = np.gradient(z, dt)
    s = (w + 0.5 * (z - 10.0)) * _exact(np.exp(-t))
    u = np.clip(_exact(40.0 * np.cos(3.0 * t) * np.exp(-0.5 * t)), -30.0, 30.0)
    step = "{.kind = FSMC_REF_STEP, .z_start = FSMC_R(0.0), .z_final = FSMC_R(10.0)}"
    sine = (
        "{.kind = FSMC_REF_SINE, .offset = FSMC_R(5.0), .amplitude = FSMC_R(2.0), "
        ".period = FSMC_R(4.0)}"
    )
    zd_sine = _exact(5.0 + 2.0 * np.sin(2.0 * np.pi / 4.0 * t))
    s_nan = s.copy()
    s_nan[:3] = NAN  # rejected steps log NaN signals
    full = np.full(n, 10.0)
    return [
        (step, (0.0, 10.0), dt, 0.05, z, full, w, u, s, 0.9 * s, False),
        (step, (0.0, 10.0), dt, 0.05, z, full, w, u, s_nan, s_nan, False),
        (step, (0.0, 10.0), dt, 0.05, z, full, w, u, s + 1.0, s + 1.0, False),  # never reached
        (step, (0.0, 10.0), dt, NAN, z, full, w, u, s, s, False),  # PID: no boundary layer
        (step, (0.0, 10.0), dt, 0.05, z[:25], full[:25], w[:25], u[:25], s[:25], s[:25], True),
        (sine, None, dt, 0.05, zd_sine + 0.1 * _exact(np.exp(-t)), zd_sine, w, u, s, s, False),
    ]


def _metric_rows(cases: list[tuple[Any, ...]]) -> list[str]:
    refs, lens, extra, samples, outs, status = [], [], [], [], [], []
    for ref_c, step, dt, phi, z, zd, w, u, s, s_nom, diverged in cases:
        n = z.shape[0]
        res = Result(
            time=np.arange(n) * dt,
            traces={"z": z, "z_d": zd, "w": w, "u_sat": u},
            signals={"s": s, "s_nom": s_nom},
            status="diverged" if diverged else "ok",
            dt=dt,
            phi=phi,
            ref_scale=abs(step[1] - step[0]) if step else 2.0,
            ref_is_step=step is not None,
            z_final=step[1] if step else NAN,
            z_start=step[0] if step else NAN,
        )
        m = compute_metrics(res)
        refs.append(ref_c)
        lens.append(n)
        extra.append([dt, phi, float(diverged)])
        samples.append(np.column_stack([z, zd, w, u, s, s_nom]))
        outs.append([getattr(m, f) for f in METRIC_COLS])
        status.append({"ok": 0, "never_reached": 1, "diverged": 2}[m.status])
    return [
        f"static const fsmc_ref_t gv_met_ref[{len(cases)}] = {{{', '.join(refs)}}};",
        _ints("gv_met_len", np.array(lens)),
        _array("gv_met_cfg", np.array(extra)),
        _array("gv_met_in", np.vstack(samples)),
        _array("gv_met_out", np.array(outs)),
        _ints("gv_met_status", np.array(status)),
        f"#define GV_MET_N {len(cases)}",
    ]


def _tables(out_name: str, st_name: str, rows: list[tuple[Any, Any]], guard: bool) -> list[str]:
    """Expected outputs and statuses of each case, and the tables of pointers to them."""
    parts = ["#ifndef FSMC_USE_FLOAT"] if guard else []
    for i, (out, st) in enumerate(rows):
        parts += [_array(f"{out_name}{i}", out), _ints(f"{st_name}{i}", st)]
    outs = ", ".join(f"{out_name}{i}" for i in range(len(rows)))
    sts = ", ".join(f"{st_name}{i}" for i in range(len(rows)))
    parts.append(f"static const fsmc_real_t *const {out_name}[] = {{{outs}}};")
    parts.append(f"static const int *const {st_name}[] = {{{sts}}};")
    return parts + (["#endif"] if guard else [])


def _more_sections(smc_ctrls: list[Any], finite_rows: np.ndarray) -> list[str]:
    """The edge rows of the non-finite rule and every other component (see the module docstring)."""
    rng = np.random.default_rng(20261215)
    fin = (tuple(tuple(float(v) for v in r) for r in finite_rows),)
    bl = _baselines()
    est = _estimators()
    est_seqs = _est_seqs(rng)
    parts = ["/* ---- non-finite edge rows, baselines, estimators, RK4, metrics ---- */"]
    parts += _seq_arrays("gv_edge", EDGE_SEQS) + _seq_arrays("gv_fin", fin)
    parts += _seq_arrays("gv_est", est_seqs)
    parts.append("#ifndef FSMC_USE_FLOAT /* values a float cannot hold */")
    parts += _seq_arrays("gv_huge", HUGE_SEQS) + _seq_arrays("gv_esthuge", EST_HUGE)
    parts.append("#endif")
    for group, seqs, guard in (("edge", EDGE_SEQS, False), ("huge", HUGE_SEQS, True)):
        rows = [_ctrl_rows(c, seqs, SIG12[:8]) for c in smc_ctrls]
        parts += _tables(f"gv_{group}_ctrl_out", f"gv_{group}_ctrl_st", rows, guard)
    configs = ", ".join(f"{{{c}}}" for c, _, _ in bl)
    parts.append(f"static const fsmc_sim_ctrl_cfg_t gv_bl_cfg[] = {{{configs}}};")
    labels = ", ".join(f'"{label}"' for _, _, label in bl)
    parts.append(f"static const char *const gv_bl_name[] = {{{labels}}};")
    parts.append(f"#define GV_N_BL {len(bl)}")
    groups = (("fin", fin, False), ("edge", EDGE_SEQS, False), ("huge", HUGE_SEQS, True))
    for group, seqs, guard in groups:
        rows = [_ctrl_rows(ctrl, seqs, SIG12) for _, ctrl, _ in bl]
        parts += _tables(f"gv_bl_{group}_out", f"gv_bl_{group}_st", rows, guard)
    configs = ", ".join(f"{{{c}}}" for c, _, _ in est)
    parts.append(f"static const fsmc_est_cfg_t gv_est_cfg[] = {{{configs}}};")
    parts.append(f"#define GV_N_EST {len(est)}")
    for group, seqs, guard in (("est", est_seqs, False), ("esthuge", EST_HUGE, True)):
        rows = [_est_rows(make, seqs, kind) for _, make, kind in est]
        parts += _tables(f"gv_{group}_out", f"gv_{group}_st", rows, guard)
    every, double = _rk4_cases()
    parts += _rk4_rows(every, "gv_rk4")
    parts += ["#ifndef FSMC_USE_FLOAT", *_rk4_rows(double, "gv_rk4huge"), "#endif"]
    return parts + _metric_rows(_metric_cases())


def main(out: Path) -> int:
    rng = np.random.default_rng(20261213)
    parts = [
        "/* Golden vectors generated by scripts/gen_vectors.py from the Python reference. */",
        "/* Do not edit: regenerate with `.venv/bin/python scripts/gen_vectors.py --update`. */",
        "#ifndef FSMC_GOLDEN_VECTORS_H",
        "#define FSMC_GOLDEN_VECTORS_H",
        '#include "fsmc/fsmc.h"',
        f"#define GV_N_FIS_POINTS {N_FIS_POINTS}",
        f"#define GV_N_STEPS {N_STEPS}",
    ]
    # ---- fuzzy systems ------------------------------------------------------------------------
    fis_names = []
    for which, make in (
        ("slope", presets.slope_system),
        ("intercept", presets.intercept_system),
        ("gain", presets.gain_system),
    ):
        for conj in ("min", "product"):
            for defz in ("weighted_average", "max_aggregation"):
                fis = make(conjunction=conj, defuzzifier=defz)
                sym = f"gv_{which}_{conj}_{defz}"
                n_in = len(fis.inputs)
                lo = np.array([v.universe[0] for v in fis.inputs])
                hi = np.array([v.universe[1] for v in fis.inputs])
                x = rng.uniform(1.3 * lo, 1.3 * hi, size=(N_FIS_POINTS, n_in))
                x[0] = 0.0
                x[1] = lo
                names = [v.name for v in fis.inputs]
                y = np.array([fis.evaluate(**dict(zip(names, row, strict=True))) for row in x])
                parts.append(
                    _fis_initializer(sym, fis.to_arrays(), which).replace(
                        "const fsmc_fis_t", "static const fsmc_fis_t"
                    )
                )
                parts.append(_array(f"{sym}_x", x))
                parts.append(_array(f"{sym}_y", y))
                fis_names.append(sym)
    parts.append(
        "static const fsmc_fis_t *const gv_fis[] = {" + ", ".join(f"&{s}" for s in fis_names) + "};"
    )
    parts.append(
        "static const fsmc_real_t *const gv_fis_x[] = {"
        + ", ".join(f"{s}_x" for s in fis_names)
        + "};"
    )
    parts.append(
        "static const fsmc_real_t *const gv_fis_y[] = {"
        + ", ".join(f"{s}_y" for s in fis_names)
        + "};"
    )
    parts.append(
        f"static const char *const gv_fis_name[] = {{{', '.join(chr(34) + s + chr(34) for s in fis_names)}}};"
    )
    parts.append(f"#define GV_N_FIS {len(fis_names)}")
    # ---- controller step sequences -------------------------------------------------------------
    cases = []
    for base in ("paper_case1_smc", "paper_case1_fsmc_all"):
        for error in ("z_minus_zd", "zd_minus_z"):
            for gating in ("current", "initial", "always") if "fsmc" in base else ("current",):
                for switching in ("sat", "tanh"):
                    cases.append((base, error, gating, switching))
    inputs = np.empty((N_STEPS, 6))
    inputs[:, 0] = np.arange(N_STEPS) * 0.01
    inputs[:, 1] = rng.uniform(-5.0, 15.0, N_STEPS)
    inputs[:, 2] = rng.uniform(-2.5, 2.5, N_STEPS)
    inputs[:, 3] = rng.uniform(0.0, 12.0, N_STEPS)
    inputs[:, 4] = rng.uniform(-0.5, 0.5, N_STEPS)
    inputs[:, 5] = rng.uniform(-0.2, 0.2, N_STEPS)
    inputs[5, 1:3] = inputs[5, 3:5]  # on the reference: e = e_dot = 0
    parts.append(_array("gv_step_in", inputs))
    ctrl_syms = []
    ctrls = []  # fresh copies for the edge rows
    for i, (base, error, gating, switching) in enumerate(cases):
        sc = fuzzysmc.load_scenario(
            base,
            overrides={
                "controller.error": error,
                "controller.gating": gating,
                "controller.switching": switching,
            },
            allow_unused=True,  # the gate is set on every case, the intercept tuner is not
        )
        cfg = cbackend.controller_config(sc.controller, sc.simulation.dt)
        name = f"gv_c{i}"
        for which in ("slope", "intercept", "gain"):
            arrays = cfg.get(which)
            if arrays is not None:
                parts.append(
                    _fis_initializer(f"{name}_{which}", arrays, which).replace(
                        "const fsmc_fis_t", "static const fsmc_fis_t"
                    )
                )
        doc = f"{sc.controller.label}: sliding mode controller of Eq. (12)"
        parts.append(
            cfg_initializer("fsmc_smc_cfg_t", f"{name}_smc_cfg", cfg, name, doc, "static ")
        )
        ctrl = fuzzysmc.build_controller(sc.controller, sc.simulation.dt)
        ctrls.append(fuzzysmc.build_controller(sc.controller, sc.simulation.dt))
        ctrl.reset(1)
        expected = np.empty((N_STEPS, 6))
        for k in range(N_STEPS):
            t, z, w, zd, zv, za = inputs[k]
            u, sig = ctrl.step(
                float(t),
                np.array([z]),
                np.array([w]),
                RefSample(np.array([zd]), np.array([zv]), np.array([za])),
            )
            expected[k] = [
                u[0],
                sig["s"][0],
                sig["s_nom"][0],
                sig["lam"][0],
                sig["gamma"][0],
                sig["k"][0],
            ]
        parts.append(_array(f"{name}_out", expected))
        ctrl_syms.append(name)
    parts.append(
        "static const fsmc_smc_cfg_t *const gv_ctrl[] = {"
        + ", ".join(f"&{s}_smc_cfg" for s in ctrl_syms)
        + "};"
    )
    parts.append(
        "static const fsmc_real_t *const gv_ctrl_out[] = {"
        + ", ".join(f"{s}_out" for s in ctrl_syms)
        + "};"
    )
    parts.append(f"#define GV_N_CTRL {len(ctrl_syms)}")
    parts.extend(_more_sections(ctrls, inputs))
    parts.append("#endif")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(parts) + "\n", encoding="utf-8")
    print(f"wrote {out} ({len(fis_names)} fuzzy systems, {len(ctrl_syms)} controllers)")
    return 0


def cli(argv: list[str] | None = None) -> int:
    """Parse the command line: the header is written only where ``--out`` or ``--update`` says."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--out", type=Path, help="write the vectors to this file")
    where.add_argument(
        "--update", action="store_true", help=f"rewrite the tracked header {OUT.relative_to(ROOT)}"
    )
    args = parser.parse_args(argv)
    return main(OUT if args.update else args.out)


if __name__ == "__main__":
    sys.exit(cli())
