"""C99 text of an export's closed-loop demo ``main_<name>.c`` (the runtime's host plant model).

Part of :mod:`fuzzysmc.export` (which documents the exported files and the demo's contract).
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np

from fuzzysmc.export_text import ExportError, c_comment, c_real, provenance
from fuzzysmc.native.names import c_constant
from fuzzysmc.scenario import Scenario
from fuzzysmc.simulate import hold_steps, noise_length

__all__ = ["MAX_NOISE_SAMPLES", "NoiseMode"]

NoiseMode = Literal["data", "off"]

MAX_NOISE_SAMPLES = 1_000_000
"""Largest noise record written into a demo (about 25 MB of C source); beyond: use ``noise="off"``."""


def _noise_block(noise: np.ndarray[Any, np.dtype[np.float64]] | None) -> tuple[str, str, str]:
    """(definition, pointer expression, count expression) of the demo's noise record."""
    if noise is None:
        return "/* no disturbance noise */\n", "0", "0"
    rows = []
    per_line = 4
    for i in range(0, len(noise), per_line):
        rows.append("    " + ", ".join(c_real(v) for v in noise[i : i + per_line]) + ",")
    body = "\n".join(rows)
    definition = (
        "/* N, held disturbance noise drawn by fuzzysmc (numpy default_rng(seed)), sample j / "
        "hold_steps of sub-step j */\n"
        f"static const fsmc_real_t demo_noise[{len(noise)}] = {{\n{body}\n}};\n"
    )
    return definition, "demo_noise", f"{len(noise)}"


def _general_plant(p: Any) -> str:
    """The general heave model's fields of ``demo_plant`` (0, 0, 0 for the paper's plant)."""
    return (
        f"\n    {c_real(p.linear_damping)}, /* N s/m, linear heave damping */"
        f"\n    {c_real(p.net_weight)}, /* N, net weight W - B (positive sinks) */"
        f"\n    {int(p.surface)}, /* 1: the vehicle cannot rise above z = 0 */"
    )


def _thruster_block(a: Any) -> str:
    """The thruster of ``demo_actuator``'s command: dead-band, then the command-to-thrust map.

    From the scenario's ``[actuator]`` (a ``vehicle = NAME`` scenario: the vehicle file's thrust
    map, asymmetric limits and dead-band, ``fuzzysmc.scenario.vehicle``), applied as the runtime's
    batch applies them (``fsmc_thrust_deadband``, ``fsmc_thrust_map``).
    """
    head = f"static const fsmc_real_t demo_deadband = {c_real(a.deadband)}; /* N, dead-band */\n"
    table = a.thrust_map
    if not table:
        return (
            head + "static const long demo_n_map = 0L; /* no command-to-thrust map */\n"
            "static const fsmc_real_t *const demo_map_x = 0;\n"
            "static const fsmc_real_t *const demo_map_y = 0;\n"
        )
    xs = ", ".join(c_real(x) for x, _ in table)
    ys = ", ".join(c_real(y) for _, y in table)
    n = len(table)
    return (
        head + f"static const long demo_n_map = {n}L; /* breakpoints of the thrust map */\n"
        f"static const fsmc_real_t demo_map_x[{n}] = {{{xs}}}; /* N, command */\n"
        f"static const fsmc_real_t demo_map_y[{n}] = {{{ys}}}; /* N, produced thrust */\n"
    )


def _curve_block(a: Any) -> str:
    """The measured thruster curve of ``demo_actuator`` (``fsmc/thruster.h``), as data: the
    allocation ``fsmc_curve_command`` and the thrusters ``fsmc_curve_thrust``, as the batch runs
    them (``actuator.curve``; ``demo_curve.n_cmd = 0``: none)."""
    curve = a.thruster_curve
    if curve is None:
        return (
            "static const fsmc_curve_t demo_curve = {0, 0, 0, 0, 0}; /* no thruster curve */\n"
            "static const fsmc_real_t demo_curve_count = FSMC_R(1.0), demo_curve_v0 = FSMC_R(0.0),"
            " demo_curve_v1 = FSMC_R(0.0), demo_curve_v_alloc = FSMC_R(0.0), "
            "demo_curve_blend = FSMC_R(0.0);\n"
        )
    nc, nv = curve.commands.size, curve.voltages.size
    cmd = ", ".join(c_real(x) for x in curve.commands)
    volt = ", ".join(c_real(x) for x in curve.voltages)
    rows = ",\n    ".join(", ".join(c_real(x) for x in row) for row in curve.thrust)
    va = "(fsmc_real_t)NAN" if math.isnan(a.allocation_voltage) else c_real(a.allocation_voltage)
    return (
        f"/* {c_comment(curve.source)}: one thruster's thrust (N) per command and voltage */\n"
        f"static const fsmc_real_t demo_curve_cmd[{nc}] = {{{cmd}}};\n"
        f"static const fsmc_real_t demo_curve_volt[{nv}] = {{{volt}}}; /* V */\n"
        f"static const fsmc_real_t demo_curve_thrust[{nv * nc}] = {{\n    {rows}}};\n"
        f"static const fsmc_curve_t demo_curve = {{{nc}, {nv}, demo_curve_cmd, demo_curve_volt, "
        "demo_curve_thrust};\n"
        f"static const fsmc_real_t demo_curve_count = {c_real(float(a.thrusters))}; /* thrusters */\n"
        f"static const fsmc_real_t demo_curve_v0 = {c_real(a.supply_voltage)}; /* V at t = 0 */\n"
        f"static const fsmc_real_t demo_curve_v1 = {c_real(a.voltage_end())}; /* V at the end */\n"
        f"static const fsmc_real_t demo_curve_v_alloc = {va}; /* V; NaN: the supply voltage */\n"
        f"static const fsmc_real_t demo_curve_blend = {c_real(a.curve_blend)}; /* N */\n"
    )


def _surface_c(p: Any) -> str:
    """The surface clamp after each sub-step (docs/architecture.md, "Surface"), when on."""
    if not p.surface:
        return ""
    return (
        "\n            if (x[0] < FSMC_R(0.0)) { /* the surface: z = 0, w = max(w, 0) */"
        "\n                x[0] = FSMC_R(0.0);"
        "\n                x[1] = (x[1] < FSMC_R(0.0)) ? FSMC_R(0.0) : x[1];"
        "\n            }"
    )


def main_c(sc: Scenario, name: str, is_pid: bool, noise_mode: NoiseMode) -> str:
    timing = sc.simulation.timing
    p, a, d, ref = sc.plant, sc.actuator, sc.disturbance, sc.reference
    hs = hold_steps(d, timing)
    noise: np.ndarray[Any, np.dtype[np.float64]] | None = None
    if noise_mode == "data" and d.sigma != 0.0:
        n_noise = noise_length(hs, timing)
        if n_noise > MAX_NOISE_SAMPLES:
            raise ExportError(
                f"the disturbance noise has {n_noise} samples (more than {MAX_NOISE_SAMPLES}); "
                "export with noise='off' (--no-noise) or a longer disturbance.hold"
            )
        noise = d.draw_noise(sc.seed, n_noise)
    noise_def, noise_ptr, noise_n = _noise_block(noise)
    if noise_mode == "off" and d.sigma != 0.0:
        noise_note = (
            "Noise is OFF in this export: the output matches the Python reference run with "
            "disturbance.sigma = 0."
        )
    elif noise is not None:
        noise_note = (
            f"The disturbance noise is the record Python draws (seed {sc.seed}): the output "
            "matches fuzzysmc.simulate(scenario, backend='python')."
        )
    else:
        noise_note = "The scenario has no disturbance noise (sigma = 0)."
    kind = "pid" if is_pid else "smc"
    ctrl_decl = f"    fsmc_{kind}_t ctrl;\n    fsmc_ctrl_in_t in;\n    fsmc_ctrl_out_t out;\n"
    ctrl_init = (
        f"    if (fsmc_{kind}_init(&ctrl, &{name}_{kind}_cfg) != FSMC_OK) {{\n"
        f'        fprintf(stderr, "main_{name}: {name}_{kind}_cfg rejected by fsmc_{kind}_init\\n");\n'
        "        return 2;\n    }\n"
    )
    # the one step interface of every kind (fsmc/ctrl.h); a PID's s, lam, gamma, k are NaN
    ctrl_step = f"        (void)fsmc_{kind}_step(&ctrl, &in, &out);\n"
    return f"""/*
 * main_{name}.c - closed-loop demo of the exported controller {name} (host only).
 * {provenance(sc)}
 *
 * The controller ({name}_config.c, through the vehicle API fsmc/fsmc.h) drives the runtime's host
 * model of the vehicle (fsmc/sim.h: the heave model, actuator, thruster map, disturbance,
 * reference) with the contract of fuzzysmc's simulator: per control period dt, reference and
 * controller at t_k = k dt, rate limit and saturation, the thruster's dead-band and
 * command-to-thrust map, then `substeps` RK4 steps with the produced thrust held (ZOH).
 * {noise_note}
 *
 *   main_{name} [n_steps]     CSV on stdout: t [s], z [m], w [m/s], u [N, controller command],
 *                             s [m/s], lam [1/s], gamma [m/s], k [N]
 * Exit status: 0 ok, 1 diverged (|z| > depth_limit or non-finite state), 2 bad configuration.
 */
#include <stdio.h>
#include <stdlib.h>

#include "fsmc/fsmc.h"
#include "fsmc/sim.h"
#include "{name}_config.h"

#ifdef FSMC_USE_FLOAT
#define DEMO_FMT "%.9g"
#else
#define DEMO_FMT "%.17g"
#endif

/* ---- the simulated vehicle of scenario '{c_comment(sc.name)}' ---- */

static const fsmc_plant_t demo_plant = {{
    {c_real(p.mass)}, /* kg, mass incl. added mass */
    {c_real(p.damping)}, /* kg/m, quadratic heave damping, Eq. (11) */
    {c_real(p.mass_amplitude)}, /* relative amplitude of m(t) */
    {c_real(p.mass_period)}, /* s */
    {c_real(p.damping_amplitude)}, /* relative amplitude of c(t) */
    {c_real(p.damping_period)}, /* s */{_general_plant(p)}
}};
static const fsmc_actuator_cfg_t demo_actuator = {{
    {c_real(a.rate_max)}, /* N/s, rate limit */
    {c_real(a.thrust_max)}, /* N, saturation */
    {c_real(a.tau)}, /* s, first-order lag (0: none) */
}};
static const fsmc_dist_t demo_dist = {{
    {c_real(d.bias)}, /* N */
    {c_real(d.amplitude)}, /* N */
    {c_real(d.period)}, /* s */
    {c_real(d.phase)}, /* rad */
}};
static const fsmc_ref_t demo_ref = {{
    {c_constant("fsmc_ref_kind_t", ref.kind)},
    {c_real(ref.z_start)}, /* m */
    {c_real(ref.z_final)}, /* m */
    {c_real(ref.t_step)}, /* s */
    {c_real(ref.tau)}, /* s */
    {c_real(ref.offset)}, /* m */
    {c_real(ref.amplitude)}, /* m */
    {c_real(ref.period)}, /* s */
    {c_real(ref.phase)}, /* rad */
    {c_real(ref.rate_limit)}, /* m/s, step shaping (inf: none) */
    {c_real(ref.accel_limit)}, /* m/s^2 */
}};
static const fsmc_real_t demo_z0 = {c_real(p.z0)};                   /* m */
static const fsmc_real_t demo_w0 = {c_real(p.w0)};                   /* m/s */
static const fsmc_real_t demo_depth_limit = {c_real(p.depth_limit)}; /* m */
{_thruster_block(a)}static const long demo_n_steps = {timing.n_steps}L;  /* round(t_final / dt) */
{_curve_block(a)}static const long demo_substeps = {timing.substeps}L; /* RK4 steps per control period */
static const long demo_hold_steps = {hs}L; /* sub-steps per noise sample */
static const long demo_n_noise = {noise_n}L;
{noise_def}
int main(int argc, char **argv)
{{
    const fsmc_real_t dt = {name}_dt;                            /* s */
    const fsmc_real_t h = dt / (fsmc_real_t)demo_substeps;        /* s */
    const fsmc_real_t *noise = {noise_ptr};
    long n = demo_n_steps, k, i;
    fsmc_actuator_t act;
{ctrl_decl}    fsmc_real_t x[3];
    (void)demo_n_noise;
    if (argc > 1) {{
        const long m = atol(argv[1]);
        n = (m > 0 && m < n) ? m : n;
    }}
{ctrl_init}    if (fsmc_actuator_init(&act, &demo_actuator) != FSMC_OK) {{
        fprintf(stderr, "main_{name}: actuator rejected\\n");
        return 2;
    }}
    x[0] = demo_z0;
    x[1] = demo_w0;
    x[2] = FSMC_R(0.0); /* N, lag state u_a(0) */
    printf("t,z,w,u,s,lam,gamma,k\\n");
    for (k = 0; k < n; ++k) {{
        const fsmc_real_t t_k = (fsmc_real_t)k * dt;
        fsmc_real_t u_s, u_t;
        in.t = t_k;
        in.z = x[0];
        in.w = x[1];
        fsmc_ref_eval(&demo_ref, t_k, &in.z_d, &in.zd_dot, &in.zd_ddot);
{ctrl_step}        u_s = fsmc_actuator_step(&act, out.u, dt); /* rate limit, saturation */
        u_t = u_s; /* produced thrust: dead-band, then the map */
        if (demo_deadband > FSMC_R(0.0)) {{
            u_t = fsmc_thrust_deadband(u_t, demo_deadband);
        }}
        if (demo_n_map > 0) {{
            u_t = fsmc_thrust_map(u_t, (int64_t)demo_n_map, demo_map_x, demo_map_y);
        }}
        if (demo_curve.n_cmd > 0) {{ /* the allocation through the thruster curve */
            const fsmc_real_t v = demo_curve_v0 + (demo_curve_v1 - demo_curve_v0) *
                                  ((fsmc_real_t)k / (fsmc_real_t)demo_n_steps);
            const fsmc_real_t va = isnan(demo_curve_v_alloc) ? v : demo_curve_v_alloc;
            const fsmc_real_t c = fsmc_curve_command(&demo_curve, u_t / demo_curve_count, va,
                                                     demo_curve_blend);
            u_t = demo_curve_count * fsmc_curve_thrust(&demo_curve, c, v);
        }}
        printf(DEMO_FMT "," DEMO_FMT "," DEMO_FMT "," DEMO_FMT "," DEMO_FMT "," DEMO_FMT
               "," DEMO_FMT "," DEMO_FMT "\\n",
               (double)t_k, (double)x[0], (double)x[1], (double)out.u, (double)out.s,
               (double)out.lam, (double)out.gamma, (double)out.k);
        for (i = 0; i < demo_substeps; ++i) {{ /* command held over the period */
            const long j = k * demo_substeps + i; /* global sub-step index */
            const fsmc_real_t nz = noise ? noise[j / demo_hold_steps] : FSMC_R(0.0);
            fsmc_plant_rk4(&demo_plant, &demo_dist, demo_actuator.tau,
                           t_k + (fsmc_real_t)i * h, h, u_t, nz, x);{_surface_c(p)}
        }}
        if (!isfinite(x[0]) || !isfinite(x[1]) || !(FSMC_FABS(x[0]) <= demo_depth_limit)) {{
            fprintf(stderr, "main_{name}: diverged after step %ld\\n", k);
            return 1;
        }}
    }}
    return 0;
}}
"""
