"""(b) One closed-loop run of 10^5 control steps (1000 s at 100 Hz, RK4 at 1 kHz: 10 sub-steps per
period) of the paper's case 1, conventional SMC and the combined FSMC (slope + intercept + gain):

* ``fuzzysmc c``: ``fuzzysmc.simulate(scenario, backend="c")``, everything included (scenario to
  structs, the noise draw, 15 full traces back into a Result);
* ``fuzzysmc python``: the python backend; one run goes on plain floats (``fuzzysmc.xp``), and
  ``fuzzysmc python, arrays of one run`` is the same run on the array path (what a batch uses);
* ``plain-float limit``: the same law, the same held noise and the same RK4 sub-steps coded for this
  case as one Python function over floats (the tuners: the generated straight-line evaluators of the
  scenario's systems); its final depth must equal fuzzysmc python's to the last bit (checked);
* ``user controller``: a PD law of the ``examples/custom_controller.py`` shape (arrays of one run in,
  no float flag) in ``fuzzysmc.simulate``; the simulator's cost per step beyond the controller's own
  ``step`` is compared with that of the built-in SMC on floats;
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
from _common import C_DIR, Table, best_time, best_times, compile_c, optional_import

import fuzzysmc
from fuzzysmc.build import build_controller, build_fis
from fuzzysmc.plan import run_spec
from fuzzysmc.plants.depth import HeaveBatch, Held
from fuzzysmc.reference import RefSample
from fuzzysmc.simulate import hold_steps, noise_length, simulate_runs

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


def _plain_float(sc: fuzzysmc.Scenario, law: bool = True) -> Any:
    """The limit: the scenario's law, noise and RK4 sub-steps in one plain-float function.

    The same floating-point operations as the python backend (Eq. 12 with ``σ = +1``, saturation,
    an ideal thruster, Eq. 11 with a held noise force), so the final depth is the same bits.
    ``law=False``: the bare loop, ``u = 0`` (what a null controller leaves of a run).
    """
    c, p, timing = sc.controller, sc.plant, sc.simulation.timing
    n, sub, h = timing.n_steps, timing.substeps, timing.h
    lam0, k0, phi = c.lam, c.k, c.phi
    m_hat, c_hat, d_hat = c.nominal.mass, c.nominal.damping, c.nominal.disturbance
    m, cd, bias = p.mass, p.damping, sc.disturbance.bias
    fs = build_fis(c.slope, "slope")._scalar if c.slope else None
    fi = build_fis(c.intercept, "intercept")._scalar if c.intercept else None
    fg = build_fis(c.gain, "gain")._scalar if c.gain else None
    hs = hold_steps(sc.disturbance, timing)
    noise = sc.disturbance.draw_noise(sc.seed, noise_length(hs, timing)).tolist()
    smp = sc.reference.sample(np.arange(n) * timing.dt)
    rz, rv, ra = smp.z_d.tolist(), smp.zd_dot.tolist(), smp.zd_ddot.tolist()

    def run() -> float:
        z, w = p.z0, p.w0
        zs, ws, us = [0.0] * n, [0.0] * n, [0.0] * n
        h2, h6 = 0.5 * h, h / 6.0
        for k in range(n):
            if law:
                e = 1.0 * (z - rz[k])
                e_dot = 1.0 * (w - rv[k])
                lam = fs(e, e_dot) if fs else lam0
                gamma = (1.0 if e * e_dot > 0.0 else 0.0) * fi(e, e_dot) if fi else 0.0
                s = e_dot + lam * e + gamma
                kk = fg(s) if fg else k0
                x = s / phi
                sw = -1.0 if x < -1.0 else (1.0 if x > 1.0 else x)
                u = (
                    c_hat * w * abs(w)
                    + d_hat
                    + m_hat * (ra[k] - 1.0 * lam * e_dot)
                    + -1.0 * kk * sw
                )
            else:
                u = 0.0
            zs[k], ws[k], us[k] = z, w, u
            for i in range(sub):
                d = bias + noise[(k * sub + i) // hs]
                k1 = (u - cd * w * abs(w) - d) / m
                w2 = w + h2 * k1
                k2 = (u - cd * w2 * abs(w2) - d) / m
                w3 = w + h2 * k2
                k3 = (u - cd * w3 * abs(w3) - d) / m
                w4 = w + h * k3
                k4 = (u - cd * w4 * abs(w4) - d) / m
                z = z + h6 * (w + 2.0 * w2 + 2.0 * w3 + w4)
                w = w + h6 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        return zs[-1]

    return run


class _Null:
    """A null controller of the ``examples/custom_controller.py`` shape: arrays of one run in, no
    float flag; its own code is one NumPy product."""

    def reset(self, n_runs: int) -> None:
        """Stateless."""

    def step(self, t: float, z: Any, w: Any, ref: RefSample) -> tuple[Any, dict[str, Any]]:
        return 0.0 * z, {}


class _NullFloats:
    """The same null law, declared to take floats (the built-in controllers' path)."""

    accepts_floats = True

    def reset(self, n_runs: int, *, floats: bool = False) -> None:
        """Stateless."""

    def step(self, t: float, z: Any, w: Any, ref: RefSample) -> tuple[Any, dict[str, Any]]:
        return 0.0 * z, {}


def _own_step_time(ctrl: Any, n: int, floats: bool) -> float:
    """Seconds of ``n`` calls of ``ctrl.step`` alone, on floats or on arrays of one run."""
    if floats:
        ctrl.reset(1, floats=True)
        z, w, ref = 1.0, 0.1, RefSample(10.0, 0.0, 0.0)
    else:
        ctrl.reset(1)
        one = np.ones(1)
        z, w, ref = one, 0.1 * one, RefSample(10.0 * one, 0.0 * one, 0.0 * one)

    def loop() -> None:
        for k in range(n):
            ctrl.step(k * 0.01, z, w, ref)

    return best_time(loop, repeat=3)


def _user_controller(table: Table, n_py: int, rounds: int) -> None:
    """A null controller in ``fuzzysmc.simulate`` against the bare loop (the same plant, noise and
    RK4 sub-steps with ``u = 0`` in one plain-float function): what the simulator costs per
    control step beyond the controller's own code."""
    sc = _scenario("smc", n_py)
    per = N_STEPS / n_py
    cases = {"arrays": _Null(), "floats": _NullFloats()}
    timed: dict[str, Any] = {
        name: (lambda c=ctrl: fuzzysmc.simulate(sc, controller=c)) for name, ctrl in cases.items()
    }
    timed["bare"] = _plain_float(sc, law=False)
    t = best_times(timed, rounds=rounds)
    table.add(
        "bare loop (u = 0), plain floats",
        t["bare"] * per,
        "s",
        f"{t['bare'] / n_py * 1e6:.2f} µs per step: 10 RK4 sub-steps and 3 logged values",
    )
    for name, ctrl in cases.items():
        own = _own_step_time(ctrl, n_py, floats=name == "floats")
        extra = (t[name] - own - t["bare"]) / n_py
        table.add(
            f"null controller on {name} in simulate",
            t[name] * per,
            "s",
            f"its own step {own / n_py * 1e6:.2f} µs; simulator overhead beyond it and the bare "
            f"loop {extra * 1e6:.2f} µs per step",
        )
        table.add(f"simulator overhead per step, user controller on {name}", extra, "s", "")
    table.notes.append(
        "User controllers: a null controller of the examples/custom_controller.py shape (arrays of "
        "one run, no float flag) pays "
        f"{table.value('simulator overhead per step, user controller on arrays') * 1e6:.2f} µs "
        "per control step beyond its own code and the bare loop (the plant's 10 RK4 sub-steps in "
        "plain floats); declared to take floats, "
        f"{table.value('simulator overhead per step, user controller on floats') * 1e6:.2f} µs."
    )


def _replays(sc: fuzzysmc.Scenario, res: Any) -> tuple[Any, Any]:
    """The run's controller steps alone (on the run's own states) and its plant alone (the run's
    applied thrust and noise through ``HeaveBatch.advance``)."""
    timing = sc.simulation.timing
    ts, zs, ws = res.time.tolist(), res.z.tolist(), res.w.tolist()
    smp = sc.reference.sample(res.time)
    refs = [
        RefSample(a, b, c)
        for a, b, c in zip(smp.z_d.tolist(), smp.zd_dot.tolist(), smp.zd_ddot.tolist(), strict=True)
    ]
    ctrl = build_controller(sc.controller, timing.dt)

    def controller() -> None:
        ctrl.reset(1, floats=True)  # type: ignore[call-arg]
        step = ctrl.step
        for t, z, w, ref in zip(ts, zs, ws, refs, strict=True):
            step(t, z, w, ref)  # type: ignore[arg-type]

    hs = hold_steps(sc.disturbance, timing)
    helds = [Held(x) for x in sc.disturbance.draw_noise(sc.seed, noise_length(hs, timing)).tolist()]
    us = res.traces["u_applied"].tolist()
    sub, h = timing.substeps, timing.h
    tau = np.array([sc.actuator.tau])

    def plant() -> float:
        hb = HeaveBatch([sc.plant], [sc.disturbance], tau, scalar=True)
        advance = hb.advance
        z, w, ua = sc.plant.z0, sc.plant.w0, 0.0
        for k, (t, u) in enumerate(zip(ts, us, strict=True)):
            z, w, ua = advance(t, h, sub, z, w, ua, u, helds[k * sub // hs])
        return z

    return controller, plant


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


def _python_rows(table: Table, kind: str, label: str, n_py: int, rounds: int) -> None:
    """fuzzysmc python beside the plain-float limit, opensmc and python-control, timed interleaved
    on the same run, and the python run's time by part."""
    per = N_STEPS / n_py
    sc_py = _scenario(kind, n_py)
    res = fuzzysmc.simulate(sc_py, backend="python")
    limit = _plain_float(sc_py)
    same = "bit-identical final z" if limit() == float(res.z[-1]) else "final z DIFFERS"
    ctrl_part, plant_part = _replays(sc_py, res)
    tiny = _scenario(kind, 10)
    cases: dict[str, Any] = {
        "python": lambda: fuzzysmc.simulate(sc_py, backend="python"),
        "limit": limit,
        "controller": ctrl_part,
        "plant": plant_part,
        "fixed": lambda: fuzzysmc.simulate(tiny, backend="python"),
    }
    peers = {}
    for name, factory in (("opensmc", _opensmc), ("python-control", _python_control)):
        fn = factory(sc_py, n_py)
        if fn is None:
            if kind == "fsmc":
                table.notes.append(f"{name}: not installed (pip install '.[bench]').")
            continue
        try:
            fn()
        except Exception as exc:  # optional library API drift
            table.notes.append(f"{name}: failed ({type(exc).__name__}: {exc}).")
            continue
        cases[name] = peers[name] = fn
    t = best_times(cases, rounds=rounds)
    table.add(
        f"fuzzysmc python, {label}",
        t["python"] * per,
        "s",
        f"timed on {n_py:,} steps, best of {rounds} interleaved rounds; one run on floats",
    )
    table.add(f"plain-float limit, {label}", t["limit"] * per, "s", f"same rounds; {same}")
    for name in peers:
        note = "1 RK4 step per period" if name == "opensmc" else "10 RK4 sub-steps per period"
        table.add(f"{name}, {label}", t[name] * per, "s", f"same rounds; {note}")
    fixed = t["fixed"]  # setup and result of a 10-step run: paid once per run
    loop = t["python"] - t["controller"] - t["plant"] - fixed
    parts = (
        ("controller step (its own code)", t["controller"]),
        ("plant, 10 RK4 sub-steps (HeaveBatch.advance)", t["plant"]),
        ("simulator loop and log", loop),
        ("fixed cost per run (setup, result)", fixed),
    )
    for name, v in parts:
        table.add(
            f"  part of fuzzysmc python, {label}: {name}",
            v * per,
            "s",
            f"{v / n_py * 1e6:.2f} µs per step ({v / t['python']:.0%})",
        )
    ctrl = build_controller(sc_py.controller, sc_py.simulation.dt)
    spec, timing = run_spec(sc_py), sc_py.simulation.timing
    n_arr = min(n_py, 2_000)
    spec_arr = run_spec(_scenario(kind, n_arr))
    timing = _scenario(kind, n_arr).simulation.timing
    t_arr = best_time(lambda: simulate_runs(ctrl, [spec_arr], timing, floats=False), repeat=1)
    table.add(
        f"fuzzysmc python, arrays of one run, {label}",
        t_arr * N_STEPS / n_arr,
        "s",
        f"timed once on {n_arr:,} steps; the batch path",
    )
    del spec


def run(quick: bool) -> Table:
    n_py = 10_000 if quick else N_STEPS
    rounds = 7 if quick else 3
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
            _python_rows(table, kind, label, n_py, rounds)
    _user_controller(table, n_py, rounds)
    py = table.value("fuzzysmc python, FSMC")
    for peer in ("python-control", "opensmc", "plain-float limit"):
        r = py / table.value(f"{peer}, FSMC")
        if math.isfinite(r):
            table.notes.append(f"fuzzysmc python / {peer} (FSMC, same rounds): {r:.2f}x.")
    table.notes.append(
        "Targets: one FSMC run <= 2 s per 1e5 steps, at least as fast as python-control "
        "and opensmc in the same rounds; the parts show where the rest of the time goes."
    )
    ratio = table.value("fuzzysmc c (Python API), FSMC") / table.value("hand-written C, FSMC")
    table.notes.append(
        f"Target: a single run within 1.5x of the hand-written C loop: {ratio:.2f}x (FSMC)."
    )
    if not math.isfinite(ratio):
        table.notes.append("(ratio not measured)")
    return table
