"""(b) One closed-loop run of 10^5 control steps (1000 s at 100 Hz, RK4 at 1 kHz: 10 sub-steps per
period) of the paper's case 1, conventional SMC and the combined FSMC (slope + intercept + gain):

* ``fuzzysmc c``: ``fuzzysmc.simulate(scenario, backend="c")``, everything included (scenario to
  structs, the noise draw, 15 full traces back into a Result);
* ``fuzzysmc python``: the NumPy reference;
* ``hand-written C``: ``c/handwritten_loop.c``, compiled here with the runtime's flags: the same law
  and integrator coded for exactly this case, 8 traces recorded; its final depth must equal the C
  backend's to the last bit (checked);
* ``opensmc`` (its fixed-step ``Simulator``: one RK4 step per 10 ms period, i.e. 10x fewer plant
  evaluations) and ``python-control`` (a discrete-time ``nlsys`` whose update runs the same 10 RK4
  sub-steps), when installed; the FSMC rows call fuzzysmc's scalar FIS for the tuners.

Python-level loops are timed on fewer steps and reported per 10^5 steps.
"""

from __future__ import annotations

import math
import subprocess
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
from _common import C_DIR, Table, best_time, compile_c, optional_import

import fuzzysmc
from fuzzysmc.build import build_fis
from fuzzysmc.simulate import hold_steps, noise_length

N_STEPS = 100_000


def _scenario(kind: str, n_steps: int) -> fuzzysmc.Scenario:
    name = "paper_case1_smc" if kind == "smc" else "paper_case1_fsmc_all"
    return fuzzysmc.load_scenario(name, overrides={"simulation.t_final": n_steps * 0.01})


def _law(sc: fuzzysmc.Scenario) -> Any:
    """u(z, w) of the scenario's controller for a constant set point, scalar Python (for the
    opensmc and python-control drivers)."""
    c = sc.controller
    m, cd, zf, phi, lam0, k0 = (
        c.nominal.mass,
        c.nominal.damping,
        sc.reference.z_final,
        c.phi,
        c.lam,
        c.k,
    )
    slope = build_fis(c.slope, "slope") if c.slope else None
    inter = build_fis(c.intercept, "intercept") if c.intercept else None
    gain = build_fis(c.gain, "gain") if c.gain else None

    def law(z: float, w: float) -> float:
        e, e_dot = z - zf, w
        lam = slope.evaluate(e=e, e_dot=e_dot) if slope else lam0
        gamma = inter.evaluate(e=e, e_dot=e_dot) if inter and e * e_dot > 0 else 0.0
        s = e_dot + lam * e + gamma
        k = gain.evaluate(s=s) if gain else k0
        return cd * w * abs(w) + m * (-lam * e_dot) - k * min(max(s / phi, -1.0), 1.0)

    return law


def _opensmc(sc: fuzzysmc.Scenario, n_steps: int) -> Any:
    if optional_import("opensmc") is None:
        return None
    from opensmc.core import Controller, Plant
    from opensmc.simulator import Simulator

    law = _law(sc)
    m, c = sc.plant.mass, sc.plant.damping

    class Depth(Plant):  # Eq. (11), x = (z, w)
        def __init__(self) -> None:
            super().__init__(2, 1, 1, name="depth")

        def dynamics(self, t: float, x: np.ndarray, u: Any, d: Any = None) -> np.ndarray:
            w = x[1]
            return np.array([w, (float(np.atleast_1d(u)[0]) - c * w * abs(w)) / m])

    class Law(Controller):
        def compute(
            self, t: float, x: np.ndarray, xref: np.ndarray, plant: Any = None, **kw: Any
        ) -> Any:
            return law(float(x[0]), float(x[1])), {"s": 0.0}

    sim = Simulator(dt=sc.simulation.dt, T=n_steps * sc.simulation.dt, method="rk4")
    return lambda: sim.run(Law(), Depth())


def _python_control(sc: fuzzysmc.Scenario, n_steps: int) -> Any:
    ct = optional_import("control")
    if ct is None:
        return None
    law = _law(sc)
    m, c, dt, sub = sc.plant.mass, sc.plant.damping, sc.simulation.dt, sc.simulation.substeps
    h = dt / sub

    def update(t: float, x: np.ndarray, u: np.ndarray, params: Any) -> np.ndarray:
        z, w = float(x[0]), float(x[1])
        uc = law(z, w)
        for _ in range(sub):  # the same RK4 sub-steps with the command held
            k1 = (uc - c * w * abs(w)) / m
            w2 = w + 0.5 * h * k1
            k2 = (uc - c * w2 * abs(w2)) / m
            w3 = w + 0.5 * h * k2
            k3 = (uc - c * w3 * abs(w3)) / m
            w4 = w + h * k3
            k4 = (uc - c * w4 * abs(w4)) / m
            z = z + h / 6 * (w + 2 * w2 + 2 * w3 + w4)
            w = w + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        return np.array([z, w])

    sys = ct.nlsys(update, None, inputs=1, outputs=2, states=2, dt=dt, name="loop")
    t = np.arange(n_steps) * dt
    return lambda: ct.input_output_response(sys, t, 0.0, [0.0, 0.0])


def _handwritten(tmp: Path, kind: str, sc: fuzzysmc.Scenario) -> tuple[float, float]:
    exe = compile_c([C_DIR / "handwritten_loop.c"], tmp / "handwritten_loop")
    timing = sc.simulation.timing
    hs = hold_steps(sc.disturbance, timing)
    noise = sc.disturbance.draw_noise(sc.seed, noise_length(hs, timing))
    nf = tmp / f"noise_{kind}.bin"
    noise.astype("<f8").tofile(nf)
    out = subprocess.run(
        [str(exe), kind, str(timing.n_steps), str(nf), str(hs), "5"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    return float(out[0]), float(out[1])


def run(quick: bool) -> Table:
    n_py = 500 if quick else 3_000
    n_c = 20_000 if quick else N_STEPS
    table = Table(
        f"(b) One closed-loop run, time per {N_STEPS:,} control steps (case 1, RK4 x 10 sub-steps)",
        baseline="hand-written C, FSMC",
        lower_is_better=True,
    )
    scale = N_STEPS / n_c
    with tempfile.TemporaryDirectory() as tmpdir:
        tmp = Path(tmpdir)
        for kind, label in (("fsmc", "FSMC"), ("smc", "SMC")):
            sc = _scenario(kind, n_c)
            secs, z_hand = _handwritten(tmp, kind, sc)
            res = fuzzysmc.simulate(sc, backend="c")
            same = (
                "bit-identical final z"
                if float(res.z[-1]) == z_hand
                else (f"final z differs by {abs(float(res.z[-1]) - z_hand):.1e}")
            )
            t_c = best_time(lambda sc=sc: fuzzysmc.simulate(sc, backend="c"), repeat=5)
            table.add(f"hand-written C, {label}", secs * scale, "s", f"{n_c:,} steps, {same}")
            table.add(f"fuzzysmc c (Python API), {label}", t_c * scale, "s", f"{n_c:,} steps")
            sc_py = _scenario(kind, n_py)
            t_py = best_time(
                lambda sc_py=sc_py: fuzzysmc.simulate(sc_py, backend="python"), repeat=1
            )
            table.add(
                f"fuzzysmc python, {label}", t_py * N_STEPS / n_py, "s", f"timed on {n_py:,} steps"
            )
            for name, factory in (("opensmc", _opensmc), ("python-control", _python_control)):
                fn = factory(sc_py, n_py)
                if fn is None:
                    if kind == "fsmc":
                        table.notes.append(f"{name}: not installed (pip install '.[bench]').")
                    continue
                try:
                    t_o = best_time(fn, repeat=1)
                except Exception as exc:  # optional library API drift
                    table.notes.append(f"{name}: failed ({type(exc).__name__}: {exc}).")
                    continue
                note = (
                    "1 RK4 step per period" if name == "opensmc" else "10 RK4 sub-steps per period"
                )
                table.add(
                    f"{name}, {label}",
                    t_o * N_STEPS / n_py,
                    "s",
                    f"timed on {n_py:,} steps; {note}",
                )
    ratio = table.value("fuzzysmc c (Python API), FSMC") / table.value("hand-written C, FSMC")
    table.notes.append(
        f"Target: a single run within 1.5x of the hand-written C loop: {ratio:.2f}x (FSMC)."
    )
    if not math.isfinite(ratio):
        table.notes.append("(ratio not measured)")
    return table
