/*
 * Depth autopilot on a vehicle with a depth sensor: the fuzzy-tuned SMC of fsmc called at a fixed
 * rate (10 Hz - 1 kHz). Links only the controller library (fsmc).
 *
 * The three hardware hooks (read_depth_sensor, write_thrust, wait_for_tick) are stand-ins that
 * drive a crude simulated vehicle, so that the example runs on a host and as a CTest:
 *   fsmc_example_depth_autopilot [rate_hz]      (default 50)
 * It exits 0 when the vehicle holds 10 m within 10 cm after 60 s. (The boundary-layer SMC has no
 * integral action: an unmodelled bias d leaves e ~ d phi / (K lam), 7 cm at 10 Hz here.)
 */
#include <stdio.h> /* host demo output only; the control code itself uses no stdio */
#include <stdlib.h>

#include "fsmc/fsmc.h"

/* ---- generated-style FIS data (what the code export emits: const data, <name>_ prefix) ------ */

/* Slope tuner, Table 1: e in [-10, 10] m, e_dot in [-2, 2] m/s -> lam in {0.1 .. 0.3} 1/s. */
static const fsmc_fis_t ap_slope = {
    .n_inputs = 2,
    .n_rules = 9,
    .n_out = 5,
    .conjunction = FSMC_CONJ_MIN,
    .defuzzifier = FSMC_DEFUZZ_WEIGHTED_AVERAGE,
    .n_terms = {3, 3},
    .lo = {FSMC_R(-10.0), FSMC_R(-2.0)},
    .hi = {FSMC_R(10.0), FSMC_R(2.0)},
    .mf = {{{FSMC_R(-10.0), FSMC_R(-10.0), FSMC_R(-10.0), FSMC_R(0.0), 1, 0}, /* e: N */
            {FSMC_R(-10.0), FSMC_R(0.0), FSMC_R(0.0), FSMC_R(10.0), 0, 0},   /*    Z */
            {FSMC_R(0.0), FSMC_R(10.0), FSMC_R(10.0), FSMC_R(10.0), 0, 1}},  /*    P */
           {{FSMC_R(-2.0), FSMC_R(-2.0), FSMC_R(-2.0), FSMC_R(0.0), 1, 0},   /* e_dot: N */
            {FSMC_R(-2.0), FSMC_R(0.0), FSMC_R(0.0), FSMC_R(2.0), 0, 0},     /*        Z */
            {FSMC_R(0.0), FSMC_R(2.0), FSMC_R(2.0), FSMC_R(2.0), 0, 1}}},    /*        P */
    .singletons = {FSMC_R(0.1), FSMC_R(0.15), FSMC_R(0.2), FSMC_R(0.25), FSMC_R(0.3)},
    .default_value = FSMC_R(0.2),
    .rules = {{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}, {0, 2}, {1, 2}, {2, 2}},
    .rule_out = {0, 1, 2, 1, 2, 3, 2, 3, 4}, /* VS S M / S M L / M L VL */
};

/* Gain tuner, Section 4: s in [-2, 2] m/s; N -> S, Z -> M, P -> L (10, 20, 30 N). */
static const fsmc_fis_t ap_gain = {
    .n_inputs = 1,
    .n_rules = 3,
    .n_out = 3,
    .conjunction = FSMC_CONJ_MIN,
    .defuzzifier = FSMC_DEFUZZ_WEIGHTED_AVERAGE,
    .n_terms = {3},
    .lo = {FSMC_R(-2.0)},
    .hi = {FSMC_R(2.0)},
    .mf = {{{FSMC_R(-2.0), FSMC_R(-2.0), FSMC_R(-2.0), FSMC_R(0.0), 1, 0},
            {FSMC_R(-2.0), FSMC_R(0.0), FSMC_R(0.0), FSMC_R(2.0), 0, 0},
            {FSMC_R(0.0), FSMC_R(2.0), FSMC_R(2.0), FSMC_R(2.0), 0, 1}}},
    .singletons = {FSMC_R(10.0), FSMC_R(20.0), FSMC_R(30.0)},
    .default_value = FSMC_R(20.0),
    .rules = {{0}, {1}, {2}},
    .rule_out = {0, 1, 2},
};

/* ---- stand-in hardware: a simulated vehicle (replace by the real drivers) ------------------- */

static double sim_z = 0.0, sim_w = 0.0, sim_u = 0.0; /* m, m/s, N */
static unsigned long long sim_rng = 42ULL;

static double sim_noise(void) /* uniform in [-1, 1) */
{
    sim_rng = sim_rng * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(sim_rng >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

static fsmc_real_t read_depth_sensor(void) /* m, pressure sensor with +-1 cm noise */
{
    return (fsmc_real_t)(sim_z + 0.01 * sim_noise());
}

static void write_thrust(fsmc_real_t u) { sim_u = (double)u; } /* N */

static void wait_for_tick(double dt) /* advances the simulated vehicle by one period */
{
    const double m = 55.0, c = 275.0, d = 3.0; /* kg, kg/m, N: 10 % off the controller model */
    int i;
    for (i = 0; i < 20; ++i) {
        const double h = dt / 20.0;
        sim_w += h * (sim_u - c * sim_w * (sim_w < 0 ? -sim_w : sim_w) - d) / m;
        sim_z += h * sim_w;
    }
}

/* ---- the autopilot -------------------------------------------------------------------------- */

/* Heave velocity from depth alone: an alpha-beta filter (gains for ~2 Hz bandwidth at 50 Hz;
 * any velocity source works, e.g. a DVL or an INS). */
typedef struct {
    fsmc_real_t z, w, alpha, beta;
} ap_ab_filter_t;

static void ap_ab_update(ap_ab_filter_t *f, fsmc_real_t z_meas, fsmc_real_t dt)
{
    const fsmc_real_t z_pred = f->z + f->w * dt;
    const fsmc_real_t r = z_meas - z_pred;
    f->z = z_pred + f->alpha * r;
    f->w = f->w + (f->beta / dt) * r;
}

int main(int argc, char **argv)
{
    const double rate_hz = (argc > 1) ? atof(argv[1]) : 50.0;
    const fsmc_real_t dt = (fsmc_real_t)(1.0 / rate_hz);     /* s */
    const fsmc_real_t thrust_max = FSMC_R(100.0);            /* N */
    const fsmc_real_t z_target = FSMC_R(10.0);               /* m */
    fsmc_smc_cfg_t cfg = {0};
    fsmc_smc_t ctrl;
    fsmc_ctrl_out_t out;
    ap_ab_filter_t vel = {FSMC_R(0.0), FSMC_R(0.0), FSMC_R(0.0), FSMC_R(0.0)};
    long k, n = (long)(60.0 * rate_hz + 0.5), faults = 0;
    double err;

    /* Inside the boundary layer the sampled loop is s+ = (1 - k dt / (m phi)) s: keep
     * k_max dt / (m_hat phi) < 1, i.e. phi > k_max dt / m_hat (0.06 m/s at 10 Hz). */
    cfg.sigma = FSMC_R(1.0);
    cfg.lam = FSMC_R(0.2);
    cfg.k = FSMC_R(20.0);
    cfg.model.m_hat = FSMC_R(50.0);
    cfg.model.c_hat = FSMC_R(250.0);
    cfg.model.d_hat = FSMC_R(0.0);
    cfg.phi = FSMC_R(1.5) * FSMC_R(30.0) * dt / cfg.model.m_hat;
    if (cfg.phi < FSMC_R(0.01)) {
        cfg.phi = FSMC_R(0.01);
    }
    cfg.switching = FSMC_SW_SAT;
    cfg.gating = FSMC_GATE_CURRENT;
    cfg.slope = &ap_slope;
    cfg.gain = &ap_gain;
    if (fsmc_smc_init(&ctrl, &cfg) != FSMC_OK) {
        return 2;
    }
    /* alpha-beta gains from a critically damped design at bandwidth ~ min(2 Hz, rate/10) */
    {
        double wn = 2.0 * 3.141592653589793 * (rate_hz / 10.0 < 2.0 ? rate_hz / 10.0 : 2.0);
        double x = wn / rate_hz;
        vel.alpha = (fsmc_real_t)(2.0 * x - x * x / 2.0 > 1.0 ? 1.0 : 2.0 * x - x * x / 2.0);
        vel.beta = (fsmc_real_t)(x * x);
    }

    for (k = 0; k < n; ++k) {
        fsmc_ctrl_in_t in;
        fsmc_real_t u;
        ap_ab_update(&vel, read_depth_sensor(), dt);
        in.t = (fsmc_real_t)k * dt; /* s */
        in.z = vel.z;               /* m, filtered depth */
        in.w = vel.w;               /* m/s, filtered heave rate */
        /* set point: z_d = 10 m, zd_dot = zd_ddot = 0 (a trajectory generator would feed them) */
        in.z_d = z_target;
        in.zd_dot = FSMC_R(0.0);
        in.zd_ddot = FSMC_R(0.0);
        if (fsmc_smc_step(&ctrl, &in, &out) != FSMC_OK) {
            ++faults; /* out.u is 0: a safe command; count and report the sensor fault */
        }
        u = out.u;
        u = (u > thrust_max) ? thrust_max : ((u < -thrust_max) ? -thrust_max : u);
        write_thrust(u);
        wait_for_tick((double)dt);
    }
    err = sim_z - 10.0;
    printf("depth_autopilot @ %.0f Hz (phi = %.3f m/s): z(60 s) = %.4f m, w = %.4f m/s, "
           "%ld faults\n",
           rate_hz, (double)cfg.phi, sim_z, sim_w, faults);
    printf("example: %d passed, %d failed\n", (err < 0.1 && err > -0.1) ? 1 : 0,
           (err < 0.1 && err > -0.1) ? 0 : 1);
    return (err < 0.1 && err > -0.1) ? 0 : 1;
}
