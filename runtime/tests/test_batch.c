/* Batch entry point: batch == sequential single runs == a replay of the closed-loop contract;
 * decimated traces == full traces[::M]; online metrics == metrics from the full trace; invalid
 * runs are rejected before anything is simulated. */
#include "test_util.h"

enum { NR = 7, NS = 1500, SUB = 4, DEC = 7 };
#define NOUT_DEC ((NS + DEC - 1) / DEC)

static fsmc_fis_t g_slope, g_intercept, g_gain;
static fsmc_real_t g_noise[NR][NS * SUB];
static fsmc_real_t g_full[FSMC_SIM_N_SIGNALS][NR * NS];
static fsmc_real_t g_single[FSMC_SIM_N_SIGNALS][NS];
static fsmc_real_t g_replay[FSMC_SIM_N_SIGNALS][NS];
static fsmc_real_t g_dec[FSMC_SIM_N_SIGNALS][NR * NOUT_DEC];

static void make_runs(fsmc_sim_run_t *runs)
{
    unsigned long long seed = 2024ULL;
    int r, k;
    for (r = 0; r < NR; ++r) {
        for (k = 0; k < NS * SUB; ++k) {
            g_noise[r][k] = (fsmc_real_t)(5.0 * tu_randn(&seed)); /* N */
        }
        runs[r] = tu_paper_run(FSMC_R(10.0));
    }
    runs[1].plant.mass_amp = FSMC_R(0.2);
    runs[1].plant.mass_period = FSMC_R(5.0);
    runs[1].plant.damping_amp = FSMC_R(0.3);
    runs[1].plant.damping_period = FSMC_R(3.0);
    runs[1].ref.kind = FSMC_REF_SMOOTH_STEP;
    runs[1].ref.z_start = FSMC_R(2.0);
    runs[1].ref.z_final = FSMC_R(8.0);
    runs[1].ref.t_step = FSMC_R(1.0);
    runs[1].ref.tau = FSMC_R(2.0);
    runs[1].z0 = FSMC_R(2.0);
    runs[2].actuator.rate_max = FSMC_R(50.0);
    runs[2].actuator.thrust_max = FSMC_R(40.0);
    runs[2].actuator.tau = FSMC_R(0.2);
    runs[2].ref.kind = FSMC_REF_SINE;
    runs[2].ref.offset = FSMC_R(5.0);
    runs[2].ref.amplitude = FSMC_R(2.0);
    runs[2].ref.period = FSMC_R(20.0);
    runs[2].ref.phase = FSMC_R(0.0);
    runs[3].dist.bias = FSMC_R(5.0);
    runs[3].dist.amplitude = FSMC_R(10.0);
    runs[3].dist.period = FSMC_R(4.0);
    runs[3].dist.phase = FSMC_R(0.3);
    runs[3].hold_steps = 2;
    runs[3].noise = g_noise[3];
    runs[3].n_noise = NS * SUB / 2;
    runs[3].plant.mass = FSMC_R(55.0); /* model error of case 2 */
    runs[3].plant.damping = FSMC_R(275.0);
    runs[4].z0 = FSMC_R(3.0);
    runs[4].w0 = FSMC_R(-0.5);
    runs[4].ref.z_start = FSMC_R(3.0);
    runs[4].ref.z_final = FSMC_R(0.0);
    runs[4].hold_steps = 1;
    runs[4].noise = g_noise[4];
    runs[4].n_noise = NS * SUB;
    runs[5].depth_limit = FSMC_R(4.0); /* diverges */
    runs[6].hold_steps = 3;            /* no noise */
    runs[6].actuator.tau = FSMC_R(0.05);
    runs[6].ref.t_step = FSMC_R(2.0);
}

static fsmc_sim_cfg_t make_cfg(int32_t decimate)
{
    fsmc_sim_cfg_t c;
    c.n_steps = NS;
    c.dt = FSMC_R(0.01);
    c.substeps = SUB;
    c.decimate = decimate;
    return c;
}

static fsmc_sim_ctrl_cfg_t make_ctrl(int variant)
{
    fsmc_sim_ctrl_cfg_t c = tu_paper_smc();
    c.smc.slope = &g_slope;
    c.smc.intercept = &g_intercept;
    c.smc.gain = &g_gain;
    if (variant == 1) {
        c.smc.sigma = FSMC_R(-1.0);
        c.smc.gating = FSMC_GATE_INITIAL;
        c.smc.switching = FSMC_SW_TANH;
        c.smc.intercept = 0;
    } else if (variant == 2) {
        c.kind = FSMC_CTRL_PID;
    } else if (variant == 3) {
        c.smc.slope = c.smc.intercept = c.smc.gain = 0;
        c.smc.model.m_hat = FSMC_R(45.0);
        c.smc.model.c_hat = FSMC_R(200.0);
        c.smc.switching = FSMC_SW_SIGN;
    }
    return c;
}

/* The contract of docs/architecture.md "Simulator", written out independently of sim_batch.c. */
static int64_t replay(const fsmc_sim_ctrl_cfg_t *ctrl, const fsmc_sim_cfg_t *cfg,
                      const fsmc_sim_run_t *run, fsmc_real_t tr[][NS], int32_t *diverged)
{
    fsmc_smc_t smc;
    fsmc_pid_t pid;
    fsmc_pid_cfg_t pcfg = ctrl->pid;
    fsmc_smc_cfg_t scfg = ctrl->smc;
    fsmc_actuator_t act;
    fsmc_real_t x[3];
    const fsmc_real_t h = cfg->dt / (fsmc_real_t)cfg->substeps;
    int64_t k, i, sig;
    pcfg.dt = ctrl->dt; /* the one control period and boundary layer of the batch */
    scfg.phi = ctrl->phi;
    fsmc_smc_init(&smc, &scfg);
    fsmc_pid_init(&pid, &pcfg);
    fsmc_actuator_init(&act, &run->actuator);
    x[0] = run->z0;
    x[1] = run->w0;
    x[2] = FSMC_R(0.0);
    *diverged = 0;
    for (sig = 0; sig < FSMC_SIM_N_SIGNALS; ++sig) {
        for (k = 0; k < NS; ++k) {
            tr[sig][k] = (fsmc_real_t)NAN;
        }
    }
    for (k = 0; k < cfg->n_steps; ++k) {
        const fsmc_real_t t_k = (fsmc_real_t)k * cfg->dt;
        fsmc_real_t zd, zdd, zddd, u_s;
        fsmc_ctrl_out_t o;
        fsmc_ref_eval(&run->ref, t_k, &zd, &zdd, &zddd);
        if (ctrl->kind == FSMC_CTRL_PID) {
            const fsmc_status_t st =
                fsmc_pid_step(&pid, TU_IN(t_k, x[0], x[1], zd, zdd, zddd), &o);
            tr[FSMC_SIG_NONFINITE][k] = (st == FSMC_ERR_NONFINITE) ? FSMC_R(1.0) : FSMC_R(0.0);
            tr[FSMC_SIG_INTEGRAL][k] = (st == FSMC_OK) ? pid.integral : (fsmc_real_t)NAN;
        } else {
            const fsmc_status_t st =
                fsmc_smc_step(&smc, TU_IN(t_k, x[0], x[1], zd, zdd, zddd), &o);
            tr[FSMC_SIG_NONFINITE][k] = (st == FSMC_ERR_NONFINITE) ? FSMC_R(1.0) : FSMC_R(0.0);
        }
        u_s = fsmc_actuator_step(&act, o.u, cfg->dt);
        tr[FSMC_SIG_SURFACED][k] = FSMC_R(0.0); /* no run of this test has a surface */
        tr[FSMC_SIG_Z][k] = x[0];
        tr[FSMC_SIG_W][k] = x[1];
        tr[FSMC_SIG_Z_D][k] = zd;
        tr[FSMC_SIG_ZD_DOT][k] = zdd;
        tr[FSMC_SIG_U_C][k] = o.u;
        tr[FSMC_SIG_U_S][k] = u_s;
        tr[FSMC_SIG_U_A][k] = (run->actuator.tau > FSMC_R(0.0)) ? x[2] : u_s;
        tr[FSMC_SIG_D][k] = fsmc_dist_eval(
            &run->dist, t_k,
            run->n_noise ? run->noise[k * cfg->substeps / run->hold_steps] : FSMC_R(0.0));
        tr[FSMC_SIG_S][k] = o.s;
        tr[FSMC_SIG_S_NOM][k] = o.s_nom;
        tr[FSMC_SIG_LAM][k] = o.lam;
        tr[FSMC_SIG_GAMMA][k] = o.gamma;
        tr[FSMC_SIG_K][k] = o.k;
        tr[FSMC_SIG_U_EQ][k] = o.u_eq;
        tr[FSMC_SIG_U_SW][k] = o.u_sw;
        for (i = 0; i < cfg->substeps; ++i) {
            const int64_t j = k * cfg->substeps + i;
            fsmc_plant_rk4(&run->plant, &run->dist, run->actuator.tau,
                           t_k + (fsmc_real_t)i * h, h, u_s,
                           run->n_noise ? run->noise[j / run->hold_steps] : FSMC_R(0.0), x);
        }
        if (!isfinite(x[0]) || !isfinite(x[1]) || fabs((double)x[0]) > (double)run->depth_limit) {
            *diverged = 1;
            return k + 1;
        }
    }
    return cfg->n_steps;
}

/* Metrics of docs/architecture.md computed from a full trace (two passes, plain loops). */
static void metrics_from_trace(const fsmc_real_t *z, const fsmc_real_t *zd, const fsmc_real_t *w,
                               const fsmc_real_t *u, const fsmc_real_t *s,
                               const fsmc_real_t *s_nom, int64_t n, fsmc_real_t dt,
                               fsmc_real_t phi, const fsmc_ref_t *ref, int32_t diverged,
                               fsmc_sim_metrics_t *m)
{
    const fsmc_real_t nan = (fsmc_real_t)NAN;
    const fsmc_real_t delta = ref->z_final - ref->z_start;
    const fsmc_real_t scale =
        (ref->kind == FSMC_REF_SINE) ? FSMC_FABS(ref->amplitude) : FSMC_FABS(delta);
    const fsmc_real_t band = FSMC_R(0.02) * scale;
    fsmc_real_t sum, mx, sg;
    int64_t k, k_reach = -1, k_nom = -1, k_band = -1, last_out = -1;
    for (k = n - 1; k >= 0; --k) { /* first indices, scanning backwards */
        if (FSMC_FABS(s[k]) <= phi) {
            k_reach = k;
        }
        if (FSMC_FABS(s_nom[k]) <= phi) {
            k_nom = k;
        }
        if (FSMC_FABS(z[k] - zd[k]) <= band) {
            k_band = k;
        }
        if (last_out < 0 && FSMC_FABS(z[k] - zd[k]) > band) {
            last_out = k;
        }
    }
    m->t_reach = (k_reach >= 0) ? (fsmc_real_t)k_reach * dt : nan;
    m->t_reach_nominal = (k_nom >= 0) ? (fsmc_real_t)k_nom * dt : nan;
    m->t_band = (k_band >= 0) ? (fsmc_real_t)k_band * dt : nan;
    m->t_settle = (last_out < 0) ? FSMC_R(0.0)
                                 : ((last_out == n - 1) ? nan : (fsmc_real_t)(last_out + 1) * dt);
    if (ref->kind == FSMC_REF_SINE) {
        m->overshoot_pct = nan;
    } else {
        sg = (delta > 0) ? FSMC_R(1.0) : ((delta < 0) ? FSMC_R(-1.0) : FSMC_R(0.0));
        mx = FSMC_R(0.0);
        for (k = 0; k < n; ++k) {
            mx = (sg * (z[k] - ref->z_final) > mx) ? sg * (z[k] - ref->z_final) : mx;
        }
        m->overshoot_pct = FSMC_R(100.0) * mx / FSMC_FABS(delta);
    }
#define SUM(expr) \
    do { sum = FSMC_R(0.0); for (k = 0; k < n; ++k) { sum = sum + (expr); } } while (0)
    SUM(FSMC_FABS(z[k] - zd[k]));
    m->iae = sum * dt;
    SUM((z[k] - zd[k]) * (z[k] - zd[k]));
    m->ise = sum * dt;
    SUM(((fsmc_real_t)k * dt) * FSMC_FABS(z[k] - zd[k]));
    m->itae = sum * dt;
    SUM(FSMC_FABS(u[k]));
    m->effort = sum * dt;
#undef SUM
    sum = FSMC_R(0.0);
    for (k = 1; k < n; ++k) {
        sum = sum + FSMC_FABS(u[k] - u[k - 1]);
    }
    m->chattering = sum / ((fsmc_real_t)n * dt);
    if (k_reach >= 0) {
        sum = FSMC_R(0.0);
        mx = FSMC_R(0.0);
        for (k = k_reach; k < n; ++k) {
            sum = sum + (z[k] - zd[k]) * (z[k] - zd[k]);
            mx = (FSMC_FABS(z[k] - zd[k]) > mx) ? FSMC_FABS(z[k] - zd[k]) : mx;
        }
        m->rms_after_reach = FSMC_SQRT(sum / (fsmc_real_t)(n - k_reach));
        m->max_error_after_reach = mx;
    } else {
        m->rms_after_reach = m->max_error_after_reach = nan;
    }
    mx = FSMC_R(0.0);
    for (k = 0; k < n; ++k) {
        mx = (FSMC_FABS(u[k]) > mx) ? FSMC_FABS(u[k]) : mx;
    }
    m->u_peak = mx;
    mx = FSMC_R(0.0);
    for (k = 0; k < n; ++k) {
        mx = (FSMC_FABS(w[k]) > mx) ? FSMC_FABS(w[k]) : mx;
    }
    m->w_peak = mx;
    m->status = diverged ? FSMC_METRIC_DIVERGED
                         : ((k_reach >= 0) ? FSMC_METRIC_OK : FSMC_METRIC_NEVER_REACHED);
}

static int metrics_same(const fsmc_sim_metrics_t *a, const fsmc_sim_metrics_t *b)
{
#define F(x) ((a->x == b->x) || (a->x != a->x && b->x != b->x))
    return F(t_reach) && F(t_reach_nominal) && F(t_band) && F(t_settle) && F(overshoot_pct) &&
           F(iae) && F(ise) && F(itae) && F(rms_after_reach) && F(max_error_after_reach) &&
           F(effort) && F(chattering) && F(u_peak) && F(w_peak) && a->status == b->status;
#undef F
}

static int same_real(fsmc_real_t a, fsmc_real_t b) { return a == b || (a != a && b != b); }

static void check_variant(int variant)
{
    fsmc_sim_run_t runs[NR];
    fsmc_sim_ctrl_cfg_t ctrl = make_ctrl(variant);
    fsmc_sim_cfg_t cfg = make_cfg(1), cfg_dec = make_cfg(DEC);
    fsmc_sim_out_t out, out1, out_dec, out_met;
    fsmc_sim_metrics_t met[NR], met1, met_dec[NR], met_only[NR], met_tr;
    int32_t status[NR], status1, status_dec[NR];
    int64_t n_valid[NR], n_valid1, n_valid_dec[NR];
    int r, sig, k;
    int same_single = 1, same_replay = 1, same_dec = 1, same_met = 1, same_tr = 1;
    int n_div = 0;

    make_runs(runs);
    memset(&out, 0, sizeof out);
    memset(&out_dec, 0, sizeof out_dec);
    memset(&out_met, 0, sizeof out_met);
    for (sig = 0; sig < FSMC_SIM_N_SIGNALS; ++sig) {
        out.trace[sig] = g_full[sig];
        out_dec.trace[sig] = g_dec[sig];
    }
    out.metrics = met;
    out.status = status;
    out.n_valid = n_valid;
    out_dec.metrics = met_dec;
    out_dec.status = status_dec;
    out_dec.n_valid = n_valid_dec;
    out_met.metrics = met_only;
    TU_CHECK(fsmc_sim_batch(&ctrl, &cfg, runs, NR, &out) == FSMC_OK, "batch v%d", variant);
    TU_CHECK(fsmc_sim_batch(&ctrl, &cfg_dec, runs, NR, &out_dec) == FSMC_OK, "decimated");
    TU_CHECK(fsmc_sim_batch(&ctrl, &cfg, runs, NR, &out_met) == FSMC_OK, "metrics only");

    for (r = 0; r < NR; ++r) {
        int32_t div;
        int64_t nv;
        memset(&out1, 0, sizeof out1);
        for (sig = 0; sig < FSMC_SIM_N_SIGNALS; ++sig) {
            out1.trace[sig] = g_single[sig];
        }
        out1.metrics = &met1;
        out1.status = &status1;
        out1.n_valid = &n_valid1;
        TU_CHECK(fsmc_sim_run(&ctrl, &cfg, &runs[r], &out1) == FSMC_OK, "single run %d", r);
        nv = replay(&ctrl, &cfg, &runs[r], g_replay, &div);
        n_div += div;
        same_single = same_single && status1 == status[r] && n_valid1 == n_valid[r] &&
                      metrics_same(&met1, &met[r]);
        same_replay = same_replay && nv == n_valid[r] &&
                      div == (status[r] == FSMC_RUN_DIVERGED);
        for (sig = 0; sig < FSMC_SIM_N_SIGNALS; ++sig) {
            for (k = 0; k < NS; ++k) {
                const fsmc_real_t v = g_full[sig][r * NS + k];
                same_single = same_single && same_real(v, g_single[sig][k]);
                same_replay = same_replay && same_real(v, g_replay[sig][k]);
            }
            for (k = 0; k < NOUT_DEC; ++k) {
                same_dec = same_dec &&
                           same_real(g_dec[sig][r * NOUT_DEC + k], g_full[sig][r * NS + k * DEC]);
            }
        }
        same_dec = same_dec && status_dec[r] == status[r] && n_valid_dec[r] == n_valid[r] &&
                   metrics_same(&met_dec[r], &met[r]);
        same_met = same_met && metrics_same(&met_only[r], &met[r]);
        metrics_from_trace(g_full[FSMC_SIG_Z] + r * NS, g_full[FSMC_SIG_Z_D] + r * NS,
                           g_full[FSMC_SIG_W] + r * NS, g_full[FSMC_SIG_U_S] + r * NS,
                           g_full[FSMC_SIG_S] + r * NS, g_full[FSMC_SIG_S_NOM] + r * NS,
                           n_valid[r], cfg.dt,
                           (ctrl.kind == FSMC_CTRL_SMC) ? ctrl.phi : (fsmc_real_t)NAN,
                           &runs[r].ref, status[r] == FSMC_RUN_DIVERGED, &met_tr);
        if (!metrics_same(&met_tr, &met[r])) {
            same_tr = 0;
            printf("run %d: iae %.17g vs %.17g, t_settle %.17g vs %.17g\n", r,
                   (double)met_tr.iae, (double)met[r].iae, (double)met_tr.t_settle,
                   (double)met[r].t_settle);
        }
    }
    TU_CHECK(same_single, "v%d: batch == sequential single runs (bitwise)", variant);
    TU_CHECK(same_replay, "v%d: batch == contract replay (bitwise)", variant);
    TU_CHECK(same_dec, "v%d: decimated traces == full[::%d]", variant, DEC);
    TU_CHECK(same_met, "v%d: metrics-only == metrics with traces", variant);
    TU_CHECK(same_tr, "v%d: online metrics == metrics from the full trace", variant);
    TU_CHECK(status[5] == FSMC_RUN_DIVERGED && n_div >= 1, "v%d: run 5 diverged", variant);
    if (variant == 0) {
        TU_CHECK(met[0].status == FSMC_METRIC_OK && met[0].t_reach > 0, "run 0 reached");
        TU_CHECK(met[2].overshoot_pct != met[2].overshoot_pct, "sine: overshoot NaN");
    }
    if (variant == 2) {
        TU_CHECK(met[0].status == FSMC_METRIC_NEVER_REACHED, "PID: no surface");
    }
}

static void test_invalid(void)
{
    fsmc_sim_run_t runs[NR];
    fsmc_sim_ctrl_cfg_t ctrl = make_ctrl(0);
    fsmc_sim_cfg_t cfg = make_cfg(1);
    fsmc_sim_out_t out;
    int32_t status[NR];
    int r;
    make_runs(runs);
    runs[2].plant.mass = FSMC_R(0.0);
    runs[4].n_noise = 10; /* too short */
    memset(&out, 0, sizeof out);
    out.status = status;
    out.trace[FSMC_SIG_Z] = g_full[FSMC_SIG_Z];
    g_full[FSMC_SIG_Z][0] = FSMC_R(-123.0);
    TU_CHECK(fsmc_sim_batch(&ctrl, &cfg, runs, NR, &out) == FSMC_ERR_CONFIG, "invalid batch");
    for (r = 0; r < NR; ++r) {
        TU_CHECK(status[r] == ((r == 2 || r == 4) ? FSMC_RUN_INVALID : FSMC_RUN_OK),
                 "status of run %d", r);
    }
    TU_SAME(g_full[FSMC_SIG_Z][0], FSMC_R(-123.0)); /* nothing simulated */
    make_runs(runs);
    cfg.substeps = 0;
    TU_CHECK(fsmc_sim_batch(&ctrl, &cfg, runs, NR, &out) == FSMC_ERR_CONFIG, "substeps 0");
    cfg = make_cfg(0);
    TU_CHECK(fsmc_sim_batch(&ctrl, &cfg, runs, NR, &out) == FSMC_ERR_CONFIG, "decimate 0");
    cfg = make_cfg(1);
    ctrl.phi = FSMC_R(0.0);
    TU_CHECK(fsmc_sim_batch(&ctrl, &cfg, runs, NR, &out) == FSMC_ERR_CONFIG, "bad controller");
    ctrl = make_ctrl(0);
    ctrl.dt = FSMC_R(0.02);
    TU_CHECK(fsmc_sim_batch(&ctrl, &cfg, runs, NR, &out) == FSMC_ERR_CONFIG,
             "controller dt != simulation dt");
    TU_CHECK(fsmc_sim_batch(0, &cfg, runs, NR, &out) == FSMC_ERR_NULL, "NULL ctrl");
    ctrl = make_ctrl(0);
    TU_CHECK(fsmc_sim_batch(&ctrl, &cfg, runs, -1, &out) == FSMC_ERR_SIZE, "negative n_runs");
    TU_CHECK(fsmc_sim_batch(&ctrl, &cfg, runs, 0, &out) == FSMC_OK, "empty batch");
}

static void test_helpers(void)
{
    fsmc_sim_abi_t abi;
    fsmc_sim_ctrl_cfg_t ctrl = make_ctrl(0);
    fsmc_sim_cfg_t cfg = make_cfg(DEC);
    fsmc_real_t in[3 * 6], out[3 * FSMC_REPLAY_N_COLS], x[4], y[2];
    int32_t st[3];
    int i;
    fsmc_sim_abi(&abi);
    TU_CHECK(abi.abi_version == FSMC_SIM_ABI_VERSION && abi.real_size == (int)sizeof(fsmc_real_t),
             "abi");
    TU_CHECK(abi.sizeof_run == (int)sizeof(fsmc_sim_run_t) &&
                 abi.sizeof_fis == (int)sizeof(fsmc_fis_t) &&
                 abi.n_signals == FSMC_SIM_N_SIGNALS,
             "abi sizes");
    TU_CHECK(fsmc_sim_n_out(&cfg) == NOUT_DEC, "n_out");
    for (i = 0; i < 3; ++i) {
        in[6 * i + 0] = FSMC_R(0.01) * (fsmc_real_t)i;
        in[6 * i + 1] = FSMC_R(1.0);
        in[6 * i + 2] = FSMC_R(-0.1);
        in[6 * i + 3] = FSMC_R(3.0);
        in[6 * i + 4] = FSMC_R(0.0);
        in[6 * i + 5] = FSMC_R(0.0);
    }
    in[6 * 1 + 1] = (fsmc_real_t)NAN;
    TU_CHECK(fsmc_sim_ctrl_replay(&ctrl, 3, in, out, st) == FSMC_OK, "replay");
    TU_CHECK(st[0] == FSMC_OK && st[1] == FSMC_ERR_NONFINITE && st[2] == FSMC_OK, "statuses");
    TU_SAME(out[FSMC_REPLAY_N_COLS + FSMC_REPLAY_U], FSMC_R(0.0));
    TU_SAME(out[FSMC_REPLAY_U], out[2 * FSMC_REPLAY_N_COLS + FSMC_REPLAY_U]);
    x[0] = FSMC_R(-2.0);
    x[1] = FSMC_R(-0.1);
    x[2] = FSMC_R(0.5);
    x[3] = FSMC_R(0.2);
    TU_CHECK(fsmc_fis_eval_many(&g_slope, 2, x, y) == FSMC_OK, "eval_many");
    TU_SAME(y[1], fsmc_fis_eval(&g_slope, x + 2));
    TU_SAME(out[FSMC_REPLAY_LAM], fsmc_fis_eval(&g_slope, x));
}

int main(void)
{
    int v;
    tu_table1(&g_slope, FSMC_R(2.0), FSMC_R(0.5), FSMC_R(0.1), FSMC_R(0.05), FSMC_CONJ_PRODUCT,
              FSMC_DEFUZZ_WEIGHTED_AVERAGE);
    tu_table2(&g_intercept, FSMC_R(2.0), FSMC_R(0.5), FSMC_R(0.02));
    tu_gain(&g_gain, FSMC_R(0.5), FSMC_R(10.0), FSMC_R(20.0), FSMC_R(30.0));
    for (v = 0; v < 4; ++v) {
        check_variant(v);
    }
    test_invalid();
    test_helpers();
    return tu_summary("batch");
}
