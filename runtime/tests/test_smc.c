/* Sliding mode controllers: control law, conventions, gating, non-finite handling, reaching
 * time and decay on the surface in closed loop, PID anti-windup. */
#include "test_util.h"

static fsmc_fis_t g_slope, g_intercept, g_gain;

/* The paper's SMC alone: the batch configuration's member, with its one boundary layer. */
static fsmc_smc_cfg_t paper_cfg(void)
{
    const fsmc_sim_ctrl_cfg_t c = tu_paper_smc();
    fsmc_smc_cfg_t g = c.smc;
    g.phi = c.phi;
    return g;
}

static void test_control_law(void)
{
    fsmc_smc_t c;
    fsmc_ctrl_out_t o;
    fsmc_smc_cfg_t cfg = paper_cfg();
    const fsmc_real_t z = FSMC_R(1.5), w = FSMC_R(0.3), zd = FSMC_R(4.0), zdd = FSMC_R(0.1),
                      zddd = FSMC_R(-0.02);
    double e, ed, s, ueq, usw;
    cfg.model.d_hat = FSMC_R(3.0);
    TU_CHECK(fsmc_smc_init(&c, &cfg) == FSMC_OK, "init");
    TU_CHECK(fsmc_smc_step(&c, TU_IN(0, z, w, zd, zdd, zddd), &o) == FSMC_OK, "step");
    e = (double)z - (double)zd;
    ed = (double)w - (double)zdd;
    s = ed + 0.2 * e;
    ueq = 250.0 * (double)w * fabs((double)w) + 3.0 + 50.0 * ((double)zddd - 0.2 * ed);
    usw = -20.0 * (s / 0.01 < -1.0 ? -1.0 : (s / 0.01 > 1.0 ? 1.0 : s / 0.01));
    TU_CLOSE(o.s, s, 32.0 * TU_EPS, 32.0 * TU_EPS);
    TU_SAME(o.s, o.s_nom);
    TU_CLOSE(o.u_eq, ueq, 32.0 * TU_EPS, 32.0 * TU_EPS);
    TU_CLOSE(o.u_sw, usw, 32.0 * TU_EPS, 0.0);
    TU_SAME(o.u, o.u_eq + o.u_sw);
    TU_SAME(o.lam, FSMC_R(0.2));
    TU_SAME(o.gamma, FSMC_R(0.0));
    TU_SAME(o.k, FSMC_R(20.0));

    /* switching functions */
    TU_SAME(fsmc_surface_switch(FSMC_SW_SAT, FSMC_R(0.5)), FSMC_R(0.5));
    TU_SAME(fsmc_surface_switch(FSMC_SW_SAT, FSMC_R(-3.0)), FSMC_R(-1.0));
    TU_SAME(fsmc_surface_switch(FSMC_SW_SIGN, FSMC_R(0.0)), FSMC_R(0.0));
    TU_SAME(fsmc_surface_switch(FSMC_SW_SIGN, FSMC_R(-1e-9)), FSMC_R(-1.0));
    TU_SAME(fsmc_surface_switch(FSMC_SW_TANH, FSMC_R(0.5)), FSMC_TANH(FSMC_R(0.5)));
}

/* For the conventional SMC the command does not depend on the error convention (e, e_dot and s
 * flip sign, sigma cancels, sw is odd): bitwise equal for sat, sign and tanh. */
static void test_sigma_invariance(void)
{
    unsigned long long seed = 99ULL;
    int sw, n, ok = 1;
    for (sw = 0; sw < 3; ++sw) {
        fsmc_smc_t a, b;
        fsmc_smc_cfg_t cfg = paper_cfg();
        cfg.switching = sw;
        fsmc_smc_init(&a, &cfg);
        cfg.sigma = FSMC_R(-1.0);
        fsmc_smc_init(&b, &cfg);
        for (n = 0; n < 1000; ++n) {
            fsmc_ctrl_out_t oa, ob;
            const fsmc_real_t z = (fsmc_real_t)(20.0 * tu_rand(&seed) - 10.0);
            const fsmc_real_t w = (fsmc_real_t)(2.0 * tu_rand(&seed) - 1.0);
            const fsmc_real_t zd = (fsmc_real_t)(20.0 * tu_rand(&seed) - 10.0);
            fsmc_smc_step(&a, TU_IN(0, z, w, zd, FSMC_R(0.1), 0), &oa);
            fsmc_smc_step(&b, TU_IN(0, z, w, zd, FSMC_R(0.1), 0), &ob);
            if (!(oa.u == ob.u && oa.s == -ob.s)) {
                ok = 0;
            }
        }
    }
    TU_CHECK(ok, "u(sigma=+1) == u(sigma=-1), s flips");
}

static void test_tuners_and_gating(void)
{
    fsmc_smc_t c;
    fsmc_ctrl_out_t o;
    fsmc_smc_cfg_t cfg = paper_cfg();
    fsmc_real_t x[2];
    cfg.slope = &g_slope;
    cfg.intercept = &g_intercept;
    cfg.gain = &g_gain;
    cfg.gating = FSMC_GATE_CURRENT;
    TU_CHECK(fsmc_smc_init(&c, &cfg) == FSMC_OK, "init with 3 tuners");

    /* e = 1 - 3 = -2 (clamped), e_dot = -0.1: third quadrant -> gate open */
    fsmc_smc_step(&c, TU_IN(0, FSMC_R(1.0), FSMC_R(-0.1), FSMC_R(3.0), 0, 0), &o);
    x[0] = FSMC_R(-2.0);
    x[1] = FSMC_R(-0.1);
    TU_SAME(o.lam, fsmc_fis_eval(&g_slope, x));
    TU_SAME(o.gamma, fsmc_fis_eval(&g_intercept, x));
    TU_SAME(o.s, x[1] + o.lam * x[0] + o.gamma);
    TU_SAME(o.s_nom, x[1] + FSMC_R(0.2) * x[0]);
    TU_SAME(o.k, fsmc_fis_eval(&g_gain, &o.s));
    TU_CHECK(o.gamma != FSMC_R(0.0), "gamma active in quadrant 3");
    /* second quadrant (e < 0, e_dot > 0): gate closed */
    fsmc_smc_step(&c, TU_IN(0, FSMC_R(1.0), FSMC_R(0.1), FSMC_R(3.0), 0, 0), &o);
    TU_SAME(o.gamma, FSMC_R(0.0));

    /* INITIAL: decided by the first step, then held; reset forgets */
    cfg.gating = FSMC_GATE_INITIAL;
    fsmc_smc_init(&c, &cfg);
    /* quadrant 2 first -> closed for the run */
    fsmc_smc_step(&c, TU_IN(0, FSMC_R(1.0), FSMC_R(0.1), FSMC_R(3.0), 0, 0), &o);
    TU_SAME(o.gamma, FSMC_R(0.0));
    fsmc_smc_step(&c, TU_IN(0, FSMC_R(1.0), FSMC_R(-0.1), FSMC_R(3.0), 0, 0), &o);
    TU_SAME(o.gamma, FSMC_R(0.0));
    fsmc_smc_reset(&c);
    /* quadrant 3 first -> open for the run */
    fsmc_smc_step(&c, TU_IN(0, FSMC_R(1.0), FSMC_R(-0.1), FSMC_R(3.0), 0, 0), &o);
    TU_CHECK(o.gamma != FSMC_R(0.0), "initial gate open");
    fsmc_smc_step(&c, TU_IN(0, FSMC_R(1.0), FSMC_R(0.1), FSMC_R(3.0), 0, 0), &o);
    x[1] = FSMC_R(0.1);
    TU_SAME(o.gamma, fsmc_fis_eval(&g_intercept, x));

    cfg.gating = FSMC_GATE_ALWAYS;
    fsmc_smc_init(&c, &cfg);
    fsmc_smc_step(&c, TU_IN(0, FSMC_R(1.0), FSMC_R(0.1), FSMC_R(3.0), 0, 0), &o);
    TU_SAME(o.gamma, fsmc_fis_eval(&g_intercept, x));

    /* sigma = -1 feeds the tuners e = z_d - z */
    cfg.sigma = FSMC_R(-1.0);
    fsmc_smc_init(&c, &cfg);
    fsmc_smc_step(&c, TU_IN(0, FSMC_R(1.0), FSMC_R(0.1), FSMC_R(3.0), 0, 0), &o);
    x[0] = FSMC_R(2.0);
    x[1] = FSMC_R(-0.1);
    TU_SAME(o.lam, fsmc_fis_eval(&g_slope, x));
    TU_SAME(o.gamma, fsmc_fis_eval(&g_intercept, x));
    TU_SAME(o.u_sw, o.k * fsmc_surface_switch(FSMC_SW_SAT, o.s / FSMC_R(0.01)));
}

static void test_init_errors(void)
{
    fsmc_smc_t c;
    fsmc_smc_cfg_t cfg;
    fsmc_fis_t bad = g_slope;
    TU_CHECK(fsmc_smc_init(0, 0) == FSMC_ERR_NULL, "NULL");
#define BAD(stmt, what)                                                                       \
    do {                                                                                      \
        cfg = paper_cfg();                                                                    \
        stmt;                                                                                 \
        TU_CHECK(fsmc_smc_init(&c, &cfg) == FSMC_ERR_CONFIG, "rejects %s", what);            \
    } while (0)
    BAD(cfg.sigma = FSMC_R(0.5), "sigma 0.5");
    BAD(cfg.phi = FSMC_R(0.0), "phi 0");
    BAD(cfg.lam = -FSMC_R(1.0), "negative lam");
    BAD(cfg.model.m_hat = FSMC_R(0.0), "m_hat 0");
    BAD(cfg.model.c_hat = (fsmc_real_t)NAN, "NaN c_hat");
    BAD(cfg.model.d_l_hat = -FSMC_R(1.0), "negative d_l_hat");
    BAD(cfg.model.net_weight_hat = (fsmc_real_t)INFINITY, "infinite net_weight_hat");
    BAD(cfg.k = -FSMC_R(1.0), "negative k");
    BAD(cfg.switching = 7, "unknown switching");
    BAD(cfg.gating = 3, "unknown gating");
    BAD(cfg.gain = &g_slope, "2-input gain FIS");
    BAD(cfg.slope = &g_gain, "1-input slope FIS");
    bad.n_rules = 0;
    BAD(cfg.intercept = &bad, "invalid intercept FIS");
#undef BAD
}

/* NaN/Inf in any argument: u = 0, status NONFINITE, and the state (INITIAL gate latch) is not
 * touched: the following finite steps equal those of a fresh controller. */
static void test_nonfinite(void)
{
    const fsmc_real_t bad[2] = {(fsmc_real_t)NAN, (fsmc_real_t)INFINITY};
    fsmc_smc_cfg_t cfg = paper_cfg();
    int arg, b;
    cfg.slope = &g_slope;
    cfg.intercept = &g_intercept;
    cfg.gain = &g_gain;
    cfg.gating = FSMC_GATE_INITIAL;
    for (arg = 0; arg < 6; ++arg) {
        for (b = 0; b < 2; ++b) {
            fsmc_smc_t c, fresh;
            fsmc_ctrl_out_t o, of;
            fsmc_real_t v[6];
            fsmc_status_t st;
            v[0] = FSMC_R(0.0);
            v[1] = FSMC_R(1.0);
            v[2] = FSMC_R(-0.1);
            v[3] = FSMC_R(3.0);
            v[4] = FSMC_R(0.0);
            v[5] = FSMC_R(0.0);
            v[arg] = (b == 0 || arg == 0) ? bad[b] : -bad[b];
            fsmc_smc_init(&c, &cfg);
            fsmc_smc_init(&fresh, &cfg);
            st = fsmc_smc_step(&c, TU_IN(v[0], v[1], v[2], v[3], v[4], v[5]), &o);
            TU_CHECK(st == FSMC_ERR_NONFINITE, "status for arg %d", arg);
            TU_SAME(o.u, FSMC_R(0.0));
            TU_CHECK(isfinite(o.u_eq) && isfinite(o.u_sw), "finite command parts");
            /* then quadrant 2 (gate closed if latched now) vs fresh */
            fsmc_smc_step(&c, TU_IN(0, FSMC_R(1.0), FSMC_R(0.1), FSMC_R(3.0), 0, 0), &o);
            fsmc_smc_step(&fresh, TU_IN(0, FSMC_R(1.0), FSMC_R(0.1), FSMC_R(3.0), 0, 0), &of);
            TU_CHECK(c.started == fresh.started && c.gate_latched == fresh.gate_latched &&
                         o.u == of.u,
                     "state unchanged by arg %d", arg);
        }
    }
    {   /* a finite input whose command overflows is also caught */
        fsmc_smc_t c;
        fsmc_ctrl_out_t o;
#ifdef FSMC_USE_FLOAT
        const fsmc_real_t w_big = FSMC_R(1e30); /* m/s: c w|w| overflows */
#else
        const fsmc_real_t w_big = 1e200;
#endif
        fsmc_smc_init(&c, &cfg);
        TU_CHECK(fsmc_smc_step(&c, TU_IN(0, 0, w_big, 0, 0, 0), &o) == FSMC_ERR_NONFINITE,
                 "overflowing command rejected");
        TU_SAME(o.u, FSMC_R(0.0));
    }
    TU_CHECK(fsmc_smc_step(0, TU_IN(0, 0, 0, 0, 0, 0), 0) == FSMC_ERR_NULL, "NULL step");
}

/* Run one closed loop with traces of s and e; returns n_valid. */
static int64_t run_loop(const fsmc_sim_ctrl_cfg_t *ctrl, const fsmc_sim_run_t *run,
                        fsmc_real_t dt, int64_t n, fsmc_real_t *s, fsmc_real_t *z,
                        fsmc_sim_metrics_t *m)
{
    fsmc_sim_cfg_t cfg;
    fsmc_sim_out_t out;
    fsmc_sim_ctrl_cfg_t c = *ctrl;
    int64_t n_valid = 0;
    int32_t status = -1;
    c.dt = dt; /* the controller runs at the simulation's period */
    memset(&out, 0, sizeof out);
    cfg.n_steps = n;
    cfg.dt = dt;
    cfg.substeps = 4;
    cfg.decimate = 1;
    out.trace[FSMC_SIG_S] = s;
    out.trace[FSMC_SIG_Z] = z;
    out.metrics = m;
    out.status = &status;
    out.n_valid = &n_valid;
    TU_CHECK(fsmc_sim_run(&c, &cfg, run, &out) == FSMC_OK, "sim ok");
    TU_CHECK(status == FSMC_RUN_OK, "run ok");
    return n_valid;
}

#define N_MAX 40000
static fsmc_real_t g_s[N_MAX], g_z[N_MAX];

/*
 * Perfect model, d = 0, no actuator limits, step dz from rest: m s' = -K sat(s/phi) gives
 * t_r = (lam |dz| - phi) m / K. With the command held over dt the equivalent control lags the
 * state; the force error is |c (w_k|w_k| - w|w|) + m lam (w - w_k)| <= (2 c w_max + m lam) a_max
 * dt, hence |t_reach - t_r| <= dt + t_r (2 c w_max + m lam) a_max dt / K, with
 * w_max = lam |dz| and a_max = K/m + lam^2 |dz|. The error must also shrink ~linearly with dt.
 */
static void test_reaching_time(void)
{
    const double dz = 10.0, lam = 0.2, phi = 0.01, m = 50.0, K = 20.0;
    const double t_r = (lam * dz - phi) * m / K; /* 4.975 s */
    const double dts[2] = {0.01, 0.001};
    double err[2];
    double cs[2] = {250.0, 0.0};
    int ic, id;
    for (ic = 0; ic < 2; ++ic) {
        for (id = 0; id < 2; ++id) {
            fsmc_sim_ctrl_cfg_t ctrl = tu_paper_smc();
            fsmc_sim_run_t run = tu_paper_run((fsmc_real_t)dz);
            fsmc_sim_metrics_t met;
            const double dt = dts[id];
            const int64_t n = (int64_t)(8.0 / dt + 0.5);
            const double w_max = lam * dz, a_max = K / m + lam * lam * dz;
            const double bound = dt + t_r * (2.0 * cs[ic] * w_max + m * lam) * a_max * dt / K;
            ctrl.smc.model.c_hat = (fsmc_real_t)cs[ic];
            run.plant.damping = (fsmc_real_t)cs[ic];
            run_loop(&ctrl, &run, (fsmc_real_t)dt, n, g_s, g_z, &met);
            err[id] = (double)met.t_reach - t_r;
            TU_CHECK(fabs(err[id]) <= bound, "c=%g dt=%g: t_reach=%.6f t_r=%.6f bound %.4f",
                     cs[ic], dt, (double)met.t_reach, t_r, bound);
            TU_CHECK(met.status == FSMC_METRIC_OK, "reached");
        }
        /* first-order convergence of the ZOH error (sample quantisation included) */
        TU_CHECK(fabs(err[1]) <= 0.2 * fabs(err[0]) + 2e-3,
                 "c=%g: ZOH error shrinks with dt: %.2e -> %.2e", cs[ic], err[0], err[1]);
    }
}

/* Inside the boundary layer m s' = -K s / phi: s decays with rate K/(m phi); once on the surface
 * e' = -lam e: the error decays with rate lam. */
static void test_decay_on_surface(void)
{
    fsmc_sim_ctrl_cfg_t ctrl = tu_paper_smc();
    fsmc_sim_run_t run = tu_paper_run(FSMC_R(10.0));
    fsmc_sim_metrics_t met;
    const double dt = 1e-3;
    const int64_t n = 30000; /* 30 s */
    double rate_s, rate_e, expect_s;
    int64_t k0, k1;
    ctrl.phi = FSMC_R(0.5); /* K/(m phi) = 0.8 1/s */
    ctrl.smc.model.c_hat = FSMC_R(0.0);
    run.plant.damping = FSMC_R(0.0);
    run_loop(&ctrl, &run, (fsmc_real_t)dt, n, g_s, g_z, &met);
    TU_CHECK(met.status == FSMC_METRIC_OK, "reached");
    /* s decay over [t_reach + 0.5, t_reach + 3.5] s; discrete ZOH rate -ln(1 - K dt/(m phi))/dt */
    k0 = (int64_t)(((double)met.t_reach + 0.5) / dt);
    k1 = k0 + 3000;
    rate_s = -log(fabs((double)g_s[k1]) / fabs((double)g_s[k0])) / ((double)(k1 - k0) * dt);
    expect_s = -log(1.0 - 20.0 * dt / (50.0 * 0.5)) / dt;
    TU_CLOSE(rate_s, expect_s, 1e-2, 0.0);
    /* error decay on the surface, well after s has vanished: e(t) ~ exp(-lam t) */
    k0 = 20000;
    k1 = 29000;
    rate_e = -log(fabs((double)g_z[k1] - 10.0) / fabs((double)g_z[k0] - 10.0)) /
             ((double)(k1 - k0) * dt);
    TU_CLOSE(rate_e, 0.2, 2e-2, 0.0);
}

static void test_pid(void)
{
    fsmc_pid_t p;
    fsmc_pid_cfg_t cfg;
    fsmc_ctrl_out_t o;
    cfg.kp = FSMC_R(10.0);
    cfg.ki = FSMC_R(2.0);
    cfg.kd = FSMC_R(5.0);
    cfg.u_limit = FSMC_R(50.0);
    cfg.dt = FSMC_R(0.1);
    TU_CHECK(fsmc_pid_init(&p, &cfg) == FSMC_OK, "pid init");
    /* e_p = 1: u = 10 - 5 (0.2 - 0) = 9, inside the limits -> integrate */
    fsmc_pid_step(&p, TU_IN(0, 0, FSMC_R(0.2), FSMC_R(1.0), 0, 0), &o);
    TU_CLOSE(o.u, 9.0, 8.0 * TU_EPS, 0.0);
    TU_CLOSE(p.integral, 0.1, 8.0 * TU_EPS, 0.0);
    TU_SAME(o.integral, p.integral); /* the integrator after its update */
    TU_CHECK(o.s != o.s && o.u_eq != o.u_eq && o.nonfinite == FSMC_R(0.0), "pid: no surface");
    fsmc_pid_step(&p, TU_IN(FSMC_R(0.1), 0, 0, FSMC_R(1.0), 0, 0), &o);
    TU_CLOSE(o.u, 10.0 + 2.0 * 0.1, 8.0 * TU_EPS, 0.0);
    /* saturated, error drives further out -> no integration, output clamped */
    fsmc_pid_step(&p, TU_IN(FSMC_R(0.2), 0, 0, FSMC_R(10.0), 0, 0), &o);
    TU_SAME(o.u, FSMC_R(50.0));
    TU_CLOSE(p.integral, 0.2, 8.0 * TU_EPS, 0.0);
    /* saturated above but the error is negative: drives back -> integrate */
    p.integral = FSMC_R(100.0);
    fsmc_pid_step(&p, TU_IN(FSMC_R(0.3), FSMC_R(1.0), 0, FSMC_R(0.5), 0, 0), &o);
    TU_SAME(o.u, FSMC_R(50.0));
    TU_CLOSE(p.integral, 100.0 - 0.05, 8.0 * TU_EPS, 0.0);
    TU_CHECK(fsmc_pid_step(&p, TU_IN(0, (fsmc_real_t)NAN, 0, 0, 0, 0), &o) == FSMC_ERR_NONFINITE,
             "pid nonfinite");
    TU_SAME(o.u, FSMC_R(0.0));
    TU_CHECK(o.integral != o.integral && o.nonfinite == FSMC_R(1.0), "pid: rejected step");
    TU_CLOSE(p.integral, 100.0 - 0.05, 8.0 * TU_EPS, 0.0);
    fsmc_pid_reset(&p);
    TU_SAME(p.integral, FSMC_R(0.0));
    cfg.u_limit = FSMC_R(0.0);
    TU_CHECK(fsmc_pid_init(&p, &cfg) == FSMC_ERR_CONFIG, "pid rejects u_limit 0");
}

/* The nominal model: its one check, used by every configuration that holds one (the SMC, the
 * baselines and the model EKF refuse the same models), and its force in closed form. */
static void test_model(void)
{
    const fsmc_sim_ctrl_cfg_t ctrl = tu_paper_smc();
    const fsmc_model_t good = ctrl.smc.model;
    fsmc_model_t bad[7];
    fsmc_model_t m = good;
    int i;
    for (i = 0; i < 7; ++i) {
        bad[i] = good;
    }
    bad[0].m_hat = FSMC_R(0.0);
    bad[1].m_hat = (fsmc_real_t)INFINITY;
    bad[2].c_hat = -FSMC_R(1.0);
    bad[3].d_hat = (fsmc_real_t)NAN;
    bad[4].d_l_hat = -FSMC_R(0.5);
    bad[5].net_weight_hat = (fsmc_real_t)NAN;
    bad[6].d_l_hat = (fsmc_real_t)INFINITY;
    TU_CHECK(fsmc_model_check(&good) == FSMC_OK, "the paper's model");
    TU_CHECK(fsmc_model_check(0) == FSMC_ERR_NULL, "NULL model");
    for (i = 0; i < 7; ++i) {
        fsmc_sim_ctrl_cfg_t c = tu_paper_smc();
        fsmc_sim_ctrl_state_t st;
        fsmc_est_t est;
        fsmc_est_cfg_t e;
        memset(&e, 0, sizeof e);
        e.kind = FSMC_EST_MODEL;
        e.dt = FSMC_R(0.01);
        e.accel_psd = e.bias_psd = FSMC_R(1e-3);
        e.noise_std = e.init_std_w = e.init_std_x2 = FSMC_R(0.5);
        e.model = good;
        TU_CHECK(fsmc_est_init(&est, &e) == FSMC_OK, "model EKF with the paper's model");
        e.model = bad[i];
        TU_CHECK(fsmc_model_check(&bad[i]) == FSMC_ERR_CONFIG, "bad model %d", i);
        TU_CHECK(fsmc_est_init(&est, &e) == FSMC_ERR_CONFIG, "model EKF: bad model %d", i);
        c.smc.model = bad[i];
        TU_CHECK(fsmc_sim_ctrl_init(&st, &c) == FSMC_ERR_CONFIG, "SMC: bad model %d", i);
        c.kind = FSMC_CTRL_STSMC;
        c.stsmc.sigma = c.stsmc.lam = c.stsmc.k1 = c.stsmc.k2 = FSMC_R(1.0);
        c.stsmc.model = good;
        TU_CHECK(fsmc_sim_ctrl_init(&st, &c) == FSMC_OK, "STSMC with the paper's model");
        c.stsmc.model = bad[i];
        TU_CHECK(fsmc_sim_ctrl_init(&st, &c) == FSMC_ERR_CONFIG, "STSMC: bad model %d", i);
        c.kind = FSMC_CTRL_ISMC;
        c.ismc.sigma = c.ismc.lam = c.ismc.k = FSMC_R(1.0);
        c.ismc.model = good;
        TU_CHECK(fsmc_sim_ctrl_init(&st, &c) == FSMC_OK, "ISMC with the paper's model");
        c.ismc.model = bad[i];
        TU_CHECK(fsmc_sim_ctrl_init(&st, &c) == FSMC_ERR_CONFIG, "ISMC: bad model %d", i);
        c.kind = FSMC_CTRL_CASCADE;
        c.cascade.kp_depth = c.cascade.kp_rate = c.cascade.rate_max = FSMC_R(1.0);
        c.cascade.u_limit = c.cascade.lam = FSMC_R(1.0);
        c.cascade.model = good;
        TU_CHECK(fsmc_sim_ctrl_init(&st, &c) == FSMC_OK, "cascade with the paper's model");
        c.cascade.model = bad[i];
        TU_CHECK(fsmc_sim_ctrl_init(&st, &c) == FSMC_ERR_CONFIG, "cascade: bad model %d", i);
    }
    /* F(w) = c w|w| + d_l w - (W - B): at w = -0.5, 250 (-0.25) + 10 (-0.5) - 4 = -71.5 N */
    m.d_l_hat = FSMC_R(10.0);
    m.net_weight_hat = FSMC_R(4.0);
    TU_CLOSE(fsmc_model_force(&m, -FSMC_R(0.5)), -71.5, 4 * TU_EPS, 0.0);
    TU_SAME(fsmc_model_force(&good, FSMC_R(0.3)), FSMC_R(250.0) * FSMC_R(0.3) * FSMC_R(0.3));
}

int main(void)
{
    tu_table1(&g_slope, FSMC_R(2.0), FSMC_R(0.5), FSMC_R(0.1), FSMC_R(0.05), FSMC_CONJ_PRODUCT,
              FSMC_DEFUZZ_WEIGHTED_AVERAGE);
    tu_table2(&g_intercept, FSMC_R(2.0), FSMC_R(0.5), FSMC_R(0.02));
    tu_gain(&g_gain, FSMC_R(0.5), FSMC_R(10.0), FSMC_R(20.0), FSMC_R(30.0));
    test_control_law();
    test_sigma_invariance();
    test_tuners_and_gating();
    test_init_errors();
    test_model();
    test_nonfinite();
    test_reaching_time();
    test_decay_on_surface();
    test_pid();
    return tu_summary("smc");
}
