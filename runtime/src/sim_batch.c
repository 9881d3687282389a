/*
 * Closed-loop simulator and batch entry point (docs/architecture.md "Simulator").
 *
 * For each control step k (t_k = k dt): reference at t_k; controller on the true state at t_k;
 * actuator rate limit + saturation; log sample k; `substeps` RK4 steps of h = dt/substeps with the
 * command held (ZOH) and the noise sample noise[j / hold_steps] held over sub-step j; then the
 * divergence check (non-finite state or |z| > depth_limit stops the run, later samples are NaN).
 * All state lives on the stack of the calling thread: the functions are re-entrant.
 */
#include "fsmc/sim.h"

static int fsmc_isnan_(fsmc_real_t x) { return x != x; }

/* Controller of one run (either kind), built from the batch configuration. */
typedef struct {
    int32_t kind;
    fsmc_smc_t smc;
    fsmc_pid_t pid;
} fsmc_sim_ctrl_;

static fsmc_status_t fsmc_sim_ctrl_init_(fsmc_sim_ctrl_ *c, const fsmc_sim_ctrl_cfg_t *cfg,
                                         fsmc_real_t dt, fsmc_real_t *phi)
{
    c->kind = cfg->kind;
    if (cfg->kind == FSMC_CTRL_SMC) {
        *phi = cfg->smc.phi;
        return fsmc_smc_init(&c->smc, &cfg->smc);
    }
    if (cfg->kind == FSMC_CTRL_PID) {
        fsmc_pid_cfg_t pid = cfg->pid;
        pid.dt = dt;
        *phi = (fsmc_real_t)NAN; /* no boundary layer: t_reach never happens */
        return fsmc_pid_init(&c->pid, &pid);
    }
    return FSMC_ERR_CONFIG;
}

static fsmc_status_t fsmc_sim_ctrl_step_(fsmc_sim_ctrl_ *c, fsmc_real_t t, fsmc_real_t z,
                                         fsmc_real_t w, fsmc_real_t z_d, fsmc_real_t zd_dot,
                                         fsmc_real_t zd_ddot, fsmc_smc_out_t *sig)
{
    fsmc_status_t st;
    if (c->kind == FSMC_CTRL_SMC) {
        return fsmc_smc_step(&c->smc, t, z, w, z_d, zd_dot, zd_ddot, sig);
    }
    st = fsmc_pid_step(&c->pid, t, z, w, z_d, zd_dot, zd_ddot, &sig->u);
    sig->s = sig->s_nom = sig->lam = sig->gamma = sig->k = sig->u_eq = sig->u_sw =
        (fsmc_real_t)NAN;
    return st;
}

static void fsmc_sim_ctrl_reset_(fsmc_sim_ctrl_ *c)
{
    if (c->kind == FSMC_CTRL_SMC) {
        fsmc_smc_reset(&c->smc);
    } else {
        fsmc_pid_reset(&c->pid);
    }
}

int64_t fsmc_sim_n_out(const fsmc_sim_cfg_t *cfg)
{
    if (cfg == 0 || cfg->n_steps < 1 || cfg->decimate < 1) {
        return 0;
    }
    return (cfg->n_steps + cfg->decimate - 1) / cfg->decimate;
}

int64_t fsmc_sim_noise_needed(const fsmc_sim_cfg_t *cfg, int64_t hold_steps)
{
    if (cfg == 0 || cfg->n_steps < 1 || cfg->substeps < 1 || hold_steps < 1) {
        return 0;
    }
    return (cfg->n_steps * (int64_t)cfg->substeps - 1) / hold_steps + 1;
}

static fsmc_status_t fsmc_sim_cfg_check_(const fsmc_sim_cfg_t *cfg)
{
    if (cfg->n_steps < 1 || !isfinite(cfg->dt) || !(cfg->dt > FSMC_R(0.0)) ||
        cfg->substeps < 1 || cfg->decimate < 1) {
        return FSMC_ERR_CONFIG;
    }
    return FSMC_OK;
}

fsmc_status_t fsmc_sim_run_check(const fsmc_sim_cfg_t *cfg, const fsmc_sim_run_t *run)
{
    const fsmc_plant_t *p;
    const fsmc_dist_t *d;
    fsmc_actuator_t act;
    if (cfg == 0 || run == 0) {
        return FSMC_ERR_NULL;
    }
    p = &run->plant;
    d = &run->dist;
    if (!isfinite(p->mass) || !(p->mass > FSMC_R(0.0)) || !isfinite(p->damping) ||
        !(p->damping >= FSMC_R(0.0)) || !isfinite(p->mass_amp) ||
        !(FSMC_FABS(p->mass_amp) < FSMC_R(1.0)) || !isfinite(p->damping_amp) ||
        !(FSMC_FABS(p->damping_amp) <= FSMC_R(1.0))) {
        return FSMC_ERR_CONFIG;
    }
    if ((p->mass_amp != FSMC_R(0.0) && !(p->mass_period > FSMC_R(0.0))) ||
        (p->damping_amp != FSMC_R(0.0) && !(p->damping_period > FSMC_R(0.0)))) {
        return FSMC_ERR_CONFIG;
    }
    if (fsmc_actuator_init(&act, &run->actuator) != FSMC_OK) {
        return FSMC_ERR_CONFIG;
    }
    if (!isfinite(d->bias) || !isfinite(d->amplitude) ||
        (d->amplitude != FSMC_R(0.0) &&
         (!(d->period > FSMC_R(0.0)) || !isfinite(d->phase)))) {
        return FSMC_ERR_CONFIG;
    }
    if (fsmc_ref_check(&run->ref) != FSMC_OK) {
        return FSMC_ERR_CONFIG;
    }
    if (!isfinite(run->z0) || !isfinite(run->w0) || fsmc_isnan_(run->depth_limit) ||
        !(run->depth_limit > FSMC_R(0.0))) {
        return FSMC_ERR_CONFIG;
    }
    if (run->hold_steps < 1 || run->n_noise < 0) {
        return FSMC_ERR_CONFIG;
    }
    if (run->n_noise > 0 &&
        (run->noise == 0 || run->n_noise < fsmc_sim_noise_needed(cfg, run->hold_steps))) {
        return FSMC_ERR_CONFIG;
    }
    return FSMC_OK;
}

/* Simulate run index r with a fresh copy of the initialised controller template. */
static void fsmc_sim_one_(const fsmc_sim_ctrl_ *tmpl, fsmc_real_t phi,
                          const fsmc_sim_cfg_t *cfg, const fsmc_sim_run_t *run, int64_t r,
                          int64_t n_out, const fsmc_sim_out_t *out)
{
    fsmc_sim_ctrl_ ctrl = *tmpl;
    fsmc_actuator_t act;
    fsmc_metrics_acc_t acc;
    fsmc_real_t *row[FSMC_SIM_N_SIGNALS];
    fsmc_real_t x[3];
    const fsmc_real_t dt = cfg->dt;
    const fsmc_real_t h = dt / (fsmc_real_t)cfg->substeps; /* s, integration step */
    const fsmc_real_t tau = run->actuator.tau;
    const int32_t lag = (tau > FSMC_R(0.0)) ? 1 : 0;
    const fsmc_real_t *noise = (run->n_noise > 0) ? run->noise : 0;
    const int64_t hold = run->hold_steps;
    const int64_t n_steps = cfg->n_steps;
    const int64_t sub = cfg->substeps;
    int64_t n_valid = n_steps;
    int64_t k, o = 0;
    int32_t keep = 0; /* steps until the next kept trace sample */
    int32_t diverged = 0;
    int sig;

    fsmc_sim_ctrl_reset_(&ctrl);
    (void)fsmc_actuator_init(&act, &run->actuator); /* validated by fsmc_sim_run_check */
    if (out->metrics != 0) {
        fsmc_metrics_init(&acc, dt, phi, &run->ref);
    }
    for (sig = 0; sig < FSMC_SIM_N_SIGNALS; ++sig) {
        row[sig] = (out->trace[sig] != 0) ? out->trace[sig] + r * n_out : 0;
    }
    x[0] = run->z0;
    x[1] = run->w0;
    x[2] = FSMC_R(0.0); /* N, u_a(0) = 0 */

    for (k = 0; k < n_steps; ++k) {
        const fsmc_real_t t_k = (fsmc_real_t)k * dt; /* s */
        const int64_t j0 = k * sub;                   /* first sub-step of period k */
        fsmc_real_t z_d, zd_dot, zd_ddot, u_s, u_a, d_k;
        fsmc_smc_out_t c;
        int64_t i;

        fsmc_ref_eval(&run->ref, t_k, &z_d, &zd_dot, &zd_ddot);          /* 1. */
        (void)fsmc_sim_ctrl_step_(&ctrl, t_k, x[0], x[1], z_d, zd_dot, zd_ddot, &c); /* 2-3. */
        u_s = fsmc_actuator_step(&act, c.u, dt);
        u_a = lag ? x[2] : u_s;
        d_k = fsmc_dist_eval(&run->dist, t_k, noise ? noise[j0 / hold] : FSMC_R(0.0));

        if (keep == 0) { /* 5. log sample k */
            fsmc_real_t v[FSMC_SIM_N_SIGNALS];
            v[FSMC_SIG_Z] = x[0];
            v[FSMC_SIG_W] = x[1];
            v[FSMC_SIG_Z_D] = z_d;
            v[FSMC_SIG_ZD_DOT] = zd_dot;
            v[FSMC_SIG_U_C] = c.u;
            v[FSMC_SIG_U_S] = u_s;
            v[FSMC_SIG_U_A] = u_a;
            v[FSMC_SIG_D] = d_k;
            v[FSMC_SIG_S] = c.s;
            v[FSMC_SIG_S_NOM] = c.s_nom;
            v[FSMC_SIG_LAM] = c.lam;
            v[FSMC_SIG_GAMMA] = c.gamma;
            v[FSMC_SIG_K] = c.k;
            v[FSMC_SIG_U_EQ] = c.u_eq;
            v[FSMC_SIG_U_SW] = c.u_sw;
            for (sig = 0; sig < FSMC_SIM_N_SIGNALS; ++sig) {
                if (row[sig] != 0) {
                    row[sig][o] = v[sig];
                }
            }
            ++o;
            keep = cfg->decimate;
        }
        --keep;
        if (out->metrics != 0) {
            fsmc_metrics_push(&acc, x[0], z_d, x[1], u_s, c.s, c.s_nom);
        }

        for (i = 0; i < sub; ++i) { /* 4. ZOH over the period, RK4 sub-steps */
            const fsmc_real_t t = t_k + (fsmc_real_t)i * h;
            const fsmc_real_t nz = noise ? noise[(j0 + i) / hold] : FSMC_R(0.0);
            fsmc_plant_rk4(&run->plant, &run->dist, tau, t, h, u_s, nz, x);
        }

        /* 6. divergence check after the integration of period k (z and w, as the reference) */
        if (!isfinite(x[0]) || !isfinite(x[1]) || !(FSMC_FABS(x[0]) <= run->depth_limit)) {
            diverged = 1;
            n_valid = k + 1;
            break;
        }
    }

    for (sig = 0; sig < FSMC_SIM_N_SIGNALS; ++sig) {
        if (row[sig] != 0) {
            int64_t q;
            for (q = o; q < n_out; ++q) {
                row[sig][q] = (fsmc_real_t)NAN;
            }
        }
    }
    if (out->metrics != 0) {
        fsmc_metrics_finish(&acc, diverged, &out->metrics[r]);
    }
    if (out->status != 0) {
        out->status[r] = diverged ? FSMC_RUN_DIVERGED : FSMC_RUN_OK;
    }
    if (out->n_valid != 0) {
        out->n_valid[r] = n_valid;
    }
}

fsmc_status_t fsmc_sim_batch(const fsmc_sim_ctrl_cfg_t *ctrl, const fsmc_sim_cfg_t *cfg,
                             const fsmc_sim_run_t *runs, int64_t n_runs,
                             const fsmc_sim_out_t *out)
{
    fsmc_sim_ctrl_ tmpl = {0};
    fsmc_real_t phi = FSMC_R(0.0);
    int64_t r, n_out;
    int32_t bad = 0;

    if (ctrl == 0 || cfg == 0 || out == 0 || (runs == 0 && n_runs > 0)) {
        return FSMC_ERR_NULL;
    }
    if (n_runs < 0) {
        return FSMC_ERR_SIZE;
    }
    if (fsmc_sim_cfg_check_(cfg) != FSMC_OK ||
        fsmc_sim_ctrl_init_(&tmpl, ctrl, cfg->dt, &phi) != FSMC_OK) {
        return FSMC_ERR_CONFIG;
    }
    for (r = 0; r < n_runs; ++r) {
        const int32_t ok = (fsmc_sim_run_check(cfg, &runs[r]) == FSMC_OK) ? 1 : 0;
        if (!ok) {
            bad = 1;
        }
        if (out->status != 0) {
            out->status[r] = ok ? FSMC_RUN_OK : FSMC_RUN_INVALID;
        }
    }
    if (bad) {
        return FSMC_ERR_CONFIG;
    }
    n_out = fsmc_sim_n_out(cfg);
    for (r = 0; r < n_runs; ++r) {
        fsmc_sim_one_(&tmpl, phi, cfg, &runs[r], r, n_out, out);
    }
    return FSMC_OK;
}

fsmc_status_t fsmc_sim_run(const fsmc_sim_ctrl_cfg_t *ctrl, const fsmc_sim_cfg_t *cfg,
                           const fsmc_sim_run_t *run, const fsmc_sim_out_t *out)
{
    if (run == 0) {
        return FSMC_ERR_NULL;
    }
    return fsmc_sim_batch(ctrl, cfg, run, 1, out);
}

fsmc_status_t fsmc_fis_eval_many(const fsmc_fis_t *fis, int64_t n, const fsmc_real_t *x,
                                 fsmc_real_t *y)
{
    int64_t i;
    if (fis == 0 || ((x == 0 || y == 0) && n > 0)) {
        return FSMC_ERR_NULL;
    }
    if (n < 0) {
        return FSMC_ERR_SIZE;
    }
    if (fsmc_fis_check(fis) != FSMC_OK) {
        return FSMC_ERR_CONFIG;
    }
    for (i = 0; i < n; ++i) {
        y[i] = fsmc_fis_eval(fis, x + i * fis->n_inputs);
    }
    return FSMC_OK;
}

fsmc_status_t fsmc_sim_ctrl_replay(const fsmc_sim_ctrl_cfg_t *ctrl, int64_t n,
                                   const fsmc_real_t *in, fsmc_real_t *out,
                                   int32_t *step_status)
{
    fsmc_sim_ctrl_ c = {0};
    fsmc_real_t phi;
    int64_t i;
    if (ctrl == 0 || ((in == 0 || out == 0) && n > 0)) {
        return FSMC_ERR_NULL;
    }
    if (n < 0) {
        return FSMC_ERR_SIZE;
    }
    /* PID integrates with ctrl->pid.dt as given (the batch replaces it by the sim dt) */
    if (fsmc_sim_ctrl_init_(&c, ctrl,
                            (ctrl->kind == FSMC_CTRL_PID) ? ctrl->pid.dt : FSMC_R(1.0),
                            &phi) != FSMC_OK) {
        return FSMC_ERR_CONFIG;
    }
    for (i = 0; i < n; ++i) {
        const fsmc_real_t *a = in + i * 6;
        fsmc_real_t *b = out + i * FSMC_REPLAY_N_COLS;
        fsmc_smc_out_t s;
        const fsmc_status_t st = fsmc_sim_ctrl_step_(&c, a[0], a[1], a[2], a[3], a[4], a[5], &s);
        b[FSMC_REPLAY_U] = s.u;
        b[FSMC_REPLAY_S] = s.s;
        b[FSMC_REPLAY_S_NOM] = s.s_nom;
        b[FSMC_REPLAY_LAM] = s.lam;
        b[FSMC_REPLAY_GAMMA] = s.gamma;
        b[FSMC_REPLAY_K] = s.k;
        b[FSMC_REPLAY_U_EQ] = s.u_eq;
        b[FSMC_REPLAY_U_SW] = s.u_sw;
        if (step_status != 0) {
            step_status[i] = (int32_t)st;
        }
    }
    return FSMC_OK;
}

void fsmc_sim_abi(fsmc_sim_abi_t *abi)
{
    if (abi == 0) {
        return;
    }
    abi->abi_version = FSMC_SIM_ABI_VERSION;
    abi->real_size = (int32_t)sizeof(fsmc_real_t);
    abi->max_inputs = FSMC_FIS_MAX_INPUTS;
    abi->max_terms = FSMC_FIS_MAX_TERMS;
    abi->max_rules = FSMC_FIS_MAX_RULES;
    abi->n_signals = FSMC_SIM_N_SIGNALS;
    abi->sizeof_fis = (int32_t)sizeof(fsmc_fis_t);
    abi->sizeof_smc_cfg = (int32_t)sizeof(fsmc_smc_cfg_t);
    abi->sizeof_pid_cfg = (int32_t)sizeof(fsmc_pid_cfg_t);
    abi->sizeof_ctrl_cfg = (int32_t)sizeof(fsmc_sim_ctrl_cfg_t);
    abi->sizeof_sim_cfg = (int32_t)sizeof(fsmc_sim_cfg_t);
    abi->sizeof_run = (int32_t)sizeof(fsmc_sim_run_t);
    abi->sizeof_out = (int32_t)sizeof(fsmc_sim_out_t);
    abi->sizeof_metrics = (int32_t)sizeof(fsmc_sim_metrics_t);
}
