/*
 * Tests of the realism extensions (docs/architecture.md, "Realism extensions"): sensor sampling,
 * dead-band and thrust map, wave force, estimators, baseline controllers and their use in the
 * batch simulator. Closed-form checks; the bit-level parity with Python is in
 * tests/parity/test_realism_parity.py.
 */
#include "test_util.h"

#define TOL (64.0 * TU_EPS)

static void test_sensor(void)
{
    TU_CLOSE(fsmc_sensor_sample(FSMC_R(1.0004), FSMC_R(0.001), FSMC_R(0.002), FSMC_R(0.0)),
             1.002, TOL, 0.0);
    TU_CLOSE(fsmc_sensor_sample(FSMC_R(1.0), FSMC_R(0.0), FSMC_R(0.002), FSMC_R(-0.0013)),
             0.998, TOL, 0.0);
    TU_CHECK(fsmc_sensor_sample(FSMC_R(2.5), FSMC_R(0.25), FSMC_R(0.0), FSMC_R(0.125)) ==
                 FSMC_R(2.875),
             "q = 0: (z + bias) + noise, unquantised");
}

/* A measured curve (fsmc/thruster.h) on a 4 x 2 table with a dead-band, closed forms. */
static void test_thruster_curve(void)
{
    static const fsmc_real_t cmd[4] = {FSMC_R(-1.0), FSMC_R(-0.1), FSMC_R(0.1), FSMC_R(1.0)};
    static const fsmc_real_t volt[2] = {FSMC_R(10.0), FSMC_R(20.0)};
    static const fsmc_real_t thrust[8] = {FSMC_R(-20.0), FSMC_R(0.0), FSMC_R(0.0), FSMC_R(30.0),
                                          FSMC_R(-40.0), FSMC_R(0.0), FSMC_R(0.0), FSMC_R(60.0)};
    const fsmc_curve_t cv = {4, 2, cmd, volt, thrust};
    const fsmc_real_t nan = (fsmc_real_t)NAN;
    TU_CLOSE(fsmc_curve_thrust(&cv, FSMC_R(0.55), FSMC_R(15.0)), 22.5, TOL, 0.0);
    TU_CLOSE(fsmc_curve_thrust(&cv, FSMC_R(-0.55), FSMC_R(12.5)), -12.5, TOL, 0.0);
    TU_CHECK(fsmc_curve_thrust(&cv, FSMC_R(0.05), FSMC_R(15.0)) == FSMC_R(0.0), "in the band");
    TU_CLOSE(fsmc_curve_thrust(&cv, FSMC_R(2.0), FSMC_R(30.0)), 60.0, TOL, 0.0);
    TU_CLOSE(fsmc_curve_command(&cv, FSMC_R(22.5), FSMC_R(15.0), FSMC_R(0.0)), 0.55, TOL, 0.0);
    TU_CLOSE(fsmc_curve_command(&cv, FSMC_R(1.0), FSMC_R(15.0), FSMC_R(0.0)), 0.12, TOL, 0.0);
    TU_CLOSE(fsmc_curve_command(&cv, FSMC_R(1.0), FSMC_R(15.0), FSMC_R(2.0)), 0.06, TOL, 0.0);
    TU_CLOSE(fsmc_curve_command(&cv, FSMC_R(-100.0), FSMC_R(15.0), FSMC_R(0.5)), -1.0, TOL, 0.0);
    TU_CHECK(fsmc_curve_command(&cv, FSMC_R(0.0), FSMC_R(15.0), FSMC_R(0.5)) == FSMC_R(0.0),
             "zero thrust: neutral");
    TU_CHECK(fsmc_curve_thrust(&cv, nan, FSMC_R(15.0)) != fsmc_curve_thrust(&cv, nan, FSMC_R(15.0)),
             "NaN gives NaN");
    TU_CHECK(fsmc_curve_thrust(0, FSMC_R(0.3), FSMC_R(15.0)) == FSMC_R(0.3), "no curve: identity");
}

static void test_thruster(void)
{
    const fsmc_real_t x[3] = {FSMC_R(-50.0), FSMC_R(0.0), FSMC_R(50.0)};
    const fsmc_real_t y[3] = {FSMC_R(-40.0), FSMC_R(0.0), FSMC_R(50.0)};
    const fsmc_real_t nan = (fsmc_real_t)NAN;
    TU_CHECK(fsmc_thrust_deadband(FSMC_R(-12.0), FSMC_R(2.0)) == FSMC_R(-10.0), "dead-band -");
    TU_CHECK(fsmc_thrust_deadband(FSMC_R(1.0), FSMC_R(2.0)) == FSMC_R(0.0), "inside the band");
    TU_CHECK(fsmc_thrust_deadband(FSMC_R(12.0), FSMC_R(2.0)) == FSMC_R(10.0), "dead-band +");
    TU_CHECK(fsmc_thrust_deadband(FSMC_R(3.5), FSMC_R(0.0)) == FSMC_R(3.5), "no dead-band");
    TU_CHECK(fsmc_thrust_map(FSMC_R(-10.0), 3, x, y) == FSMC_R(-8.0), "map, reverse branch");
    TU_CHECK(fsmc_thrust_map(FSMC_R(10.0), 3, x, y) == FSMC_R(10.0), "map, forward branch");
    TU_CHECK(fsmc_thrust_map(FSMC_R(-80.0), 3, x, y) == FSMC_R(-40.0), "clamped below");
    TU_CHECK(fsmc_thrust_map(FSMC_R(50.0), 3, x, y) == FSMC_R(50.0), "at the last breakpoint");
    TU_CHECK(fsmc_thrust_map(FSMC_R(90.0), 3, x, y) == FSMC_R(50.0), "clamped above");
    TU_CHECK(fsmc_thrust_map(FSMC_R(0.0), 3, x, y) == FSMC_R(0.0), "at an inner breakpoint");
    TU_CHECK(fsmc_thrust_map(nan, 3, x, y) != fsmc_thrust_map(nan, 3, x, y), "NaN gives NaN");
    TU_CHECK(fsmc_thrust_map(FSMC_R(7.0), 1, x, y) == FSMC_R(-40.0), "one breakpoint: constant");
}

static void test_waves(void)
{
    const fsmc_real_t amp[2] = {FSMC_R(3.0), FSMC_R(-2.0)};
    const fsmc_real_t om[2] = {FSMC_R(0.5), FSMC_R(1.5)};
    const fsmc_real_t k[2] = {FSMC_R(0.1), FSMC_R(0.2)};
    const fsmc_real_t ph[2] = {FSMC_R(0.3), FSMC_R(-1.0)};
    const double t = 2.0;
    const double want = 3.0 * exp(-0.4) * cos(0.5 * t + 0.3) - 2.0 * exp(-0.8) * cos(1.5 * t - 1.0);
    TU_CLOSE(fsmc_wave_force(FSMC_R(2.0), FSMC_R(4.0), 2, amp, om, k, ph), want, 1e3 * TU_EPS,
             1e3 * TU_EPS);
    TU_CHECK(fsmc_wave_force(FSMC_R(2.0), FSMC_R(-3.0), 2, amp, om, k, ph) ==
                 fsmc_wave_force(FSMC_R(2.0), FSMC_R(0.0), 2, amp, om, k, ph),
             "above the surface: the surface value");
    TU_CHECK(fsmc_wave_force(FSMC_R(2.0), FSMC_R(1.0), 0, amp, om, k, ph) == FSMC_R(0.0),
             "no components: 0");
}

static fsmc_est_cfg_t est_cfg(int32_t kind)
{
    fsmc_est_cfg_t c;
    memset(&c, 0, sizeof c);
    c.kind = kind;
    c.dt = FSMC_R(0.01);
    c.lipschitz = FSMC_R(1.0);
    c.lambda0 = FSMC_R(1.1);
    c.lambda1 = FSMC_R(1.5);
    c.jerk_psd = FSMC_R(0.2);
    c.accel_psd = FSMC_R(1e-3);
    c.bias_psd = FSMC_R(1e-3);
    c.noise_std = FSMC_R(0.01);
    c.init_std_w = FSMC_R(0.5);
    c.init_std_x2 = FSMC_R(0.5);
    c.model.m_hat = FSMC_R(50.0);
    c.model.c_hat = FSMC_R(250.0);
    c.model.d_hat = FSMC_R(0.0);
    return c;
}

/* Each estimator on the ramp z = 0.5 t (sampled every `dec` periods): w_hat -> 0.5 m/s. */
static void test_estimators_ramp(void)
{
    const int32_t kinds[4] = {FSMC_EST_DIFFERENCE, FSMC_EST_LEVANT, FSMC_EST_KALMAN,
                              FSMC_EST_MODEL};
    int i, k, dec;
    for (dec = 1; dec <= 4; dec *= 4) {
        for (i = 0; i < 4; ++i) {
            fsmc_est_t est;
            fsmc_est_cfg_t cfg = est_cfg(kinds[i]);
            fsmc_est_out_t o;
            fsmc_real_t y = FSMC_R(0.0);
            int first_nan = 1;
            TU_CHECK(fsmc_est_init(&est, &cfg) == FSMC_OK, "init kind %d", (int)kinds[i]);
            for (k = 0; k < 3000; ++k) {
                const int32_t fresh = (k % dec == 0) ? 1 : 0;
                /* model filter: the thrust that holds w = 0.5 against the damping */
                const fsmc_real_t u = FSMC_R(250.0) * FSMC_R(0.25);
                if (fresh) {
                    y = FSMC_R(0.5) * FSMC_R(0.01) * (fsmc_real_t)k;
                }
                fsmc_est_step(&est, y, fresh, u, &o);
                if (k == 0) {
                    first_nan = (o.innovation != o.innovation) && (o.nis != o.nis);
                    TU_CHECK(o.z_hat == y && o.w_hat == FSMC_R(0.0), "first call: (y, 0)");
                }
            }
            TU_CHECK(first_nan, "kind %d: no innovation at the first call", (int)kinds[i]);
            TU_CLOSE(o.w_hat, 0.5, 0.0, (kinds[i] == FSMC_EST_LEVANT) ? 2e-2 : 1e-3);
            TU_CLOSE(o.z_hat, 0.5 * 0.01 * 2999.0, 0.0, 2e-2);
            if (kinds[i] == FSMC_EST_KALMAN || kinds[i] == FSMC_EST_MODEL) {
                TU_CHECK(o.w_std > FSMC_R(0.0) && o.w_std < FSMC_R(0.5), "w_std shrinks");
                TU_CLOSE(o.x2, 0.0, 0.0, 2e-2);
            }
        }
    }
}

static void test_estimator_exact_numbers(void)
{
    /* difference: samples every 2 periods, w_hat = dy / (2 T) */
    fsmc_est_t est;
    fsmc_est_cfg_t cfg = est_cfg(FSMC_EST_DIFFERENCE);
    fsmc_est_out_t o;
    fsmc_real_t q[6];
    fsmc_est_init(&est, &cfg);
    fsmc_est_step(&est, FSMC_R(1.0), 1, FSMC_R(0.0), &o);
    fsmc_est_step(&est, FSMC_R(1.0), 0, FSMC_R(0.0), &o);
    TU_CHECK(o.z_hat == FSMC_R(1.0) && o.w_hat == FSMC_R(0.0), "held between samples");
    fsmc_est_step(&est, FSMC_R(1.02), 1, FSMC_R(0.0), &o);
    TU_CLOSE(o.w_hat, 1.0, 1e3 * TU_EPS, 0.0);
    TU_CHECK(o.z_hat == FSMC_R(1.02), "difference: z_hat is the sample");
    /* Q_CA */
    fsmc_est_ca_noise(FSMC_R(0.1), FSMC_R(2.0), q);
    TU_CLOSE(q[0], 2.0 * 1e-5 / 20.0, 1e2 * TU_EPS, 0.0);
    TU_CLOSE(q[1], 2.0 * 1e-4 / 8.0, 1e2 * TU_EPS, 0.0);
    TU_CLOSE(q[2], 2.0 * 1e-3 / 6.0, 1e2 * TU_EPS, 0.0);
    TU_CLOSE(q[3], 2.0 * 1e-3 / 3.0, 1e2 * TU_EPS, 0.0);
    TU_CLOSE(q[4], 2.0 * 1e-2 / 2.0, 1e2 * TU_EPS, 0.0);
    TU_CLOSE(q[5], 0.2, 1e2 * TU_EPS, 0.0);
    /* Kalman: one update from the prior, by hand (T = 0.01, state at rest, y = 0.01) */
    cfg = est_cfg(FSMC_EST_KALMAN);
    fsmc_est_init(&est, &cfg);
    fsmc_est_step(&est, FSMC_R(0.0), 1, FSMC_R(0.0), &o);
    TU_CHECK(o.nis != o.nis && o.w_std == FSMC_R(0.5), "first call: P = diag(R, .25, .25)");
    fsmc_est_step(&est, FSMC_R(0.01), 1, FSMC_R(0.0), &o);
    {
        const double t = 0.01, r = 1e-4, pw = 0.25, pa = 0.25, qj = 0.2;
        const double p00 = r + t * t * pw + 0.25 * t * t * t * t * pa + qj * pow(t, 5) / 20.0;
        const double s = p00 + r;
        TU_CLOSE(o.innovation, 0.01, 1e2 * TU_EPS, 0.0);
        TU_CLOSE(o.nis, 1e-4 / s, 1e3 * TU_EPS, 0.0);
        TU_CLOSE(o.z_hat, 0.01 * p00 / s, 1e3 * TU_EPS, 0.0);
    }
    /* configuration errors */
    cfg = est_cfg(FSMC_EST_MODEL);
    cfg.accel_psd = cfg.bias_psd = FSMC_R(0.0);
    TU_CHECK(fsmc_est_init(&est, &cfg) == FSMC_ERR_CONFIG, "model: both PSDs 0 rejected");
    cfg = est_cfg(FSMC_EST_KALMAN);
    cfg.noise_std = FSMC_R(0.0);
    TU_CHECK(fsmc_est_init(&est, &cfg) == FSMC_ERR_CONFIG, "kalman: R = 0 rejected");
    cfg = est_cfg(FSMC_EST_LEVANT);
    cfg.lipschitz = (fsmc_real_t)NAN;
    TU_CHECK(fsmc_est_init(&est, &cfg) == FSMC_ERR_CONFIG, "levant: NaN L rejected");
    cfg = est_cfg(FSMC_EST_NONE);
    TU_CHECK(fsmc_est_init(&est, &cfg) == FSMC_ERR_CONFIG, "kind none rejected");
    TU_CHECK(fsmc_est_init(0, &cfg) == FSMC_ERR_NULL, "NULL");
    TU_CHECK(fsmc_est_step(0, FSMC_R(0.0), 1, FSMC_R(0.0), &o) == FSMC_ERR_NULL, "NULL step");
}

static void test_super_twisting(void)
{
    fsmc_stsmc_t c;
    fsmc_stsmc_cfg_t g;
    fsmc_ctrl_out_t o;
    memset(&g, 0, sizeof g);
    g.sigma = FSMC_R(1.0);
    g.lam = FSMC_R(0.2);
    g.k1 = FSMC_R(47.4);
    g.k2 = FSMC_R(22.0);
    g.model.m_hat = FSMC_R(50.0);
    g.model.c_hat = FSMC_R(250.0);
    g.dt = FSMC_R(0.01);
    TU_CHECK(fsmc_stsmc_init(&c, &g) == FSMC_OK, "stsmc init");
    TU_CHECK(fsmc_stsmc_step(&c, TU_IN(0, 0, 0, FSMC_R(1.0), 0, 0), &o) == FSMC_OK,
             "stsmc step");
    /* e = -1, s = -0.2: u = 0 + 47.4 sqrt(0.2) (v = 0), then v = -0.22 */
    TU_CLOSE(o.s, -0.2, TOL, 0.0);
    TU_CLOSE(o.u, 47.4 * sqrt(0.2), 1e2 * TU_EPS, 0.0);
    TU_CHECK(o.v == FSMC_R(0.0) && o.nonfinite == FSMC_R(0.0), "v before the update");
    TU_CLOSE(c.v, -0.22, TOL, 0.0);
    TU_CHECK(fsmc_stsmc_step(&c, TU_IN(0, (fsmc_real_t)NAN, 0, FSMC_R(1.0), 0, 0), &o) ==
                     FSMC_ERR_NONFINITE &&
                 o.u == FSMC_R(0.0) && o.nonfinite == FSMC_R(1.0),
             "non-finite: u = 0");
    TU_CLOSE(c.v, -0.22, TOL, 0.0);
    g.k2 = FSMC_R(0.0);
    TU_CHECK(fsmc_stsmc_init(&c, &g) == FSMC_ERR_CONFIG, "k2 = 0 rejected");
}

static void test_integral_smc(void)
{
    fsmc_ismc_t c;
    fsmc_ismc_cfg_t g;
    fsmc_ctrl_out_t o;
    memset(&g, 0, sizeof g);
    g.sigma = FSMC_R(1.0);
    g.lam = FSMC_R(0.2);
    g.k = FSMC_R(20.0);
    g.phi = FSMC_R(0.01);
    g.model.m_hat = FSMC_R(50.0);
    g.model.c_hat = FSMC_R(250.0);
    g.dt = FSMC_R(0.01);
    g.switching = FSMC_SW_SAT;
    g.initial = FSMC_ISMC_ZERO_SURFACE;
    TU_CHECK(fsmc_ismc_init(&c, &g) == FSMC_OK, "ismc init");
    fsmc_ismc_step(&c, TU_IN(0, 0, FSMC_R(0.3), FSMC_R(10.0), 0, 0), &o);
    TU_CLOSE(o.s, 0.0, 0.0, 1e2 * TU_EPS);
    TU_CLOSE(o.s_nom, 0.3 - 2.0, TOL, 0.0);
    TU_CLOSE(o.integral, -(0.3 - 4.0) / 0.04, TOL, 0.0);
    TU_CLOSE(c.integral, o.integral + 0.01 * -10.0, TOL, 0.0);
    g.initial = FSMC_ISMC_ZERO;
    fsmc_ismc_init(&c, &g);
    fsmc_ismc_step(&c, TU_IN(0, 0, 0, FSMC_R(10.0), 0, 0), &o);
    /* s = -4 -> sat(-400) = -1: u_sw = +k; u_eq = m_hat (0 - (2 lam e_dot + lam^2 e)) = 20 */
    TU_CLOSE(o.u_sw, 20.0, TOL, 0.0);
    TU_CLOSE(o.u_eq, 20.0, TOL, 0.0);
    TU_CHECK(o.gamma == FSMC_R(0.0) && o.integral == FSMC_R(0.0), "zero start");
    g.phi = FSMC_R(0.0);
    TU_CHECK(fsmc_ismc_init(&c, &g) == FSMC_ERR_CONFIG, "phi = 0 rejected");
}

static void test_cascade(void)
{
    fsmc_cascade_t c;
    fsmc_cascade_cfg_t g;
    fsmc_ctrl_out_t o;
    memset(&g, 0, sizeof g);
    g.kp_depth = FSMC_R(0.5);
    g.kp_rate = FSMC_R(200.0);
    g.ki_rate = FSMC_R(200.0);
    g.rate_max = FSMC_R(0.5);
    g.u_limit = FSMC_R(50.0);
    g.lam = FSMC_R(0.2);
    g.model.m_hat = FSMC_R(50.0);
    g.model.c_hat = FSMC_R(250.0);
    g.dt = FSMC_R(0.01);
    g.feedforward = 1;
    TU_CHECK(fsmc_cascade_init(&c, &g) == FSMC_OK, "cascade init");
    fsmc_cascade_step(&c, TU_IN(0, 0, 0, FSMC_R(10.0), 0, 0), &o);
    /* w_d clamped to 0.5; u_ff = 250 * 0.25 = 62.5; u_raw = 100 + 62.5 > 50 with e_w > 0 */
    TU_CHECK(o.w_d == FSMC_R(0.5), "rate demand clamped");
    TU_CLOSE(o.u_ff, 62.5, TOL, 0.0);
    TU_CHECK(o.u == FSMC_R(50.0), "output clamped");
    TU_CHECK(c.integral == FSMC_R(0.0), "anti-windup: integrator frozen");
    TU_CLOSE(o.s, 0.0 - 0.5 * 10.0, TOL, 0.0);
    TU_CLOSE(o.s_nom, 0.0 - 0.2 * 10.0, TOL, 0.0);
    fsmc_cascade_step(&c, TU_IN(0, FSMC_R(9.9), 0, FSMC_R(10.0), 0, 0), &o);
    TU_CLOSE(c.integral, 0.05 * 0.01, 1e3 * TU_EPS, 0.0);
    g.ki_rate = FSMC_R(-1.0);
    TU_CHECK(fsmc_cascade_init(&c, &g) == FSMC_ERR_CONFIG, "ki < 0 rejected");
}

/* Batch: zero-initialised realism fields change nothing; each extension runs and is checked. */
static void test_batch(void)
{
    enum { N = 2000 };
    static fsmc_real_t z0[N], z1[N], zh[N], zm[N], cur[N], ua[N];
    static fsmc_real_t noise[N + 1], cur_seq[N * 10 + 1];
    const fsmc_real_t mx[3] = {FSMC_R(-100.0), FSMC_R(0.0), FSMC_R(100.0)};
    const fsmc_real_t my[3] = {FSMC_R(-80.0), FSMC_R(0.0), FSMC_R(100.0)};
    fsmc_sim_ctrl_cfg_t ctrl = tu_paper_smc();
    fsmc_sim_cfg_t cfg;
    fsmc_sim_run_t run = tu_paper_run(FSMC_R(2.0)), r2;
    fsmc_sim_out_t out;
    int32_t st;
    int64_t nv, k;
    int same = 1, held = 1;
    memset(&cfg, 0, sizeof cfg);
    cfg.n_steps = N;
    cfg.dt = FSMC_R(0.01);
    cfg.substeps = 10;
    cfg.decimate = 1;
    memset(&out, 0, sizeof out);
    out.status = &st;
    out.n_valid = &nv;
    out.trace[FSMC_SIG_Z] = z0;
    TU_CHECK(fsmc_sim_run(&ctrl, &cfg, &run, &out) == FSMC_OK, "zero-initialised run");
    r2 = run;
    r2.drop_substep = -1;
    r2.sensor_decimation = 1;
    r2.current_hold = 1;
    out.trace[FSMC_SIG_Z] = z1;
    fsmc_sim_run(&ctrl, &cfg, &r2, &out);
    for (k = 0; k < N; ++k) {
        same = same && z0[k] == z1[k];
    }
    TU_CHECK(same, "zero-initialised realism fields == explicitly off (bitwise)");

    /* estimator behind a 5-period sensor with a bias and a quantum: z_meas is held */
    ctrl.est.kind = FSMC_EST_KALMAN;
    ctrl.est.jerk_psd = FSMC_R(0.2);
    ctrl.est.noise_std = FSMC_R(0.01);
    ctrl.est.init_std_w = FSMC_R(0.5);
    ctrl.est.init_std_x2 = FSMC_R(0.5);
    for (k = 0; k <= N; ++k) {
        noise[k] = (k % 2) ? FSMC_R(0.004) : FSMC_R(-0.004);
    }
    r2 = run;
    r2.sensor_decimation = 5;
    r2.sensor_bias = FSMC_R(0.01);
    r2.sensor_q = FSMC_R(0.002);
    r2.sensor_noise = noise;
    r2.n_sensor_noise = (N - 1) / 5 + 1;
    out.trace[FSMC_SIG_Z] = z1;
    out.trace[FSMC_SIG_Z_HAT] = zh;
    out.trace[FSMC_SIG_Z_MEAS] = zm;
    TU_CHECK(fsmc_sim_run(&ctrl, &cfg, &r2, &out) == FSMC_OK && st == FSMC_RUN_OK, "sensor run");
    for (k = 1; k < N; ++k) {
        if (k % 5 != 0) {
            held = held && zm[k] == zm[k - 1];
        }
    }
    TU_CHECK(held, "z_meas held between samples");
    TU_CLOSE(zm[0], 0.01 - 0.004, 0.0, 1e-6);
    TU_CLOSE(z1[N - 1], 2.0, 0.0, 0.05);
    TU_CLOSE(zh[N - 1], z1[N - 1] + 0.01, 0.0, 0.05);
    r2.n_sensor_noise = 3;
    TU_CHECK(fsmc_sim_run(&ctrl, &cfg, &r2, &out) == FSMC_ERR_CONFIG, "short sensor noise");
    ctrl.est.kind = FSMC_EST_NONE;
    out.trace[FSMC_SIG_Z_HAT] = out.trace[FSMC_SIG_Z_MEAS] = 0;

    /* current: constant downwelling 0.1 m/s, logged; thruster curve; payload drop */
    for (k = 0; k <= N * 10; ++k) {
        cur_seq[k] = FSMC_R(0.1);
    }
    r2 = run;
    r2.current = cur_seq;
    r2.current_hold = 100;
    r2.n_current = (N * 10 - 1) / 100 + 1;
    r2.deadband = FSMC_R(1.0);
    r2.map_x = mx;
    r2.map_y = my;
    r2.n_map = 3;
    r2.drop_substep = 10000;
    r2.drop_mass = FSMC_R(-2.0);
    r2.drop_force = FSMC_R(17.0);
    out.trace[FSMC_SIG_CURRENT] = cur;
    out.trace[FSMC_SIG_U_A] = ua;
    TU_CHECK(fsmc_sim_run(&ctrl, &cfg, &r2, &out) == FSMC_OK && st == FSMC_RUN_OK, "plant run");
    TU_CHECK(cur[0] == FSMC_R(0.1) && cur[N - 1] == FSMC_R(0.1), "current logged");
    /* the 17 N drop against K = 20 N leaves a bounded offset */
    TU_CLOSE(z1[N - 1], 2.0, 0.0, 0.15);
    TU_CHECK(fsmc_thrust_map(fsmc_thrust_deadband(FSMC_R(0.5), FSMC_R(1.0)), 3, mx, my) ==
                 FSMC_R(0.0),
             "dead-band before the map");
    r2.n_current = 2;
    TU_CHECK(fsmc_sim_run(&ctrl, &cfg, &r2, &out) == FSMC_ERR_CONFIG, "short current");
    r2.n_current = (N * 10 - 1) / 100 + 1;
    {
        const fsmc_real_t bad[3] = {FSMC_R(1.0), FSMC_R(1.0), FSMC_R(2.0)};
        r2.map_x = bad;
        TU_CHECK(fsmc_sim_run(&ctrl, &cfg, &r2, &out) == FSMC_ERR_CONFIG, "map x not increasing");
    }
}

int main(void)
{
    test_sensor();
    test_thruster();
    test_thruster_curve();
    test_waves();
    test_estimators_ramp();
    test_estimator_exact_numbers();
    test_super_twisting();
    test_integral_smc();
    test_cascade();
    test_batch();
    return tu_summary("realism");
}
