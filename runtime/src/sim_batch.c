/*
 * Closed-loop simulator and batch entry point (docs/architecture.md "Simulator").
 *
 * For each control step k (t_k = k dt): reference at t_k; sensor + estimator when configured;
 * controller on the true state (or the estimate) at t_k; actuator rate limit + saturation; then
 * the thruster's dead-band and thrust map; log sample k; `substeps` RK4 steps of h = dt/substeps with the
 * command held (ZOH) and the noise sample noise[j / hold_steps] held over sub-step j; then the
 * divergence check (non-finite state or |z| > depth_limit stops the run, later samples are NaN).
 * Non-finite values follow docs/architecture.md, "Non-finite values": a rejected controller step
 * commands 0 and logs nonfinite = 1; the estimator's own rule is in fsmc/estimators.h.
 * All state lives on the stack of the calling thread: the functions are re-entrant.
 */
#include "fsmc/sim.h"
#include "sim_ctrl_internal.h"

static int fsmc_isnan_(fsmc_real_t x) { return x != x; }

/* Controller of one run (any kind) and its estimator, built from the batch configuration; the
 * public state of fsmc_sim_ctrl_init/step (sim_ctrl.c) is the same struct. */
typedef fsmc_sim_ctrl_state_t fsmc_sim_ctrl_;

/* Every signal a controller step may produce (NaN where it does not apply). */
typedef fsmc_sim_ctrl_sig_t fsmc_sim_sig_;

fsmc_status_t fsmc_sim_ctrl_init_(fsmc_sim_ctrl_ *c, const fsmc_sim_ctrl_cfg_t *cfg,
                                  fsmc_real_t dt, fsmc_real_t *phi)
{
    fsmc_status_t st;
    c->kind = cfg->kind;
    c->has_est = 0;
    switch (cfg->kind) {
    case FSMC_CTRL_SMC:
        *phi = cfg->smc.phi;
        st = fsmc_smc_init(&c->smc, &cfg->smc);
        break;
    case FSMC_CTRL_PID: {
        fsmc_pid_cfg_t pid = cfg->pid;
        pid.dt = dt;
        *phi = (fsmc_real_t)NAN; /* no boundary layer: t_reach never happens */
        st = fsmc_pid_init(&c->pid, &pid);
        break;
    }
    case FSMC_CTRL_STSMC: {
        fsmc_stsmc_cfg_t g = cfg->stsmc;
        g.dt = dt;
        *phi = cfg->phi;
        st = fsmc_stsmc_init(&c->stsmc, &g);
        break;
    }
    case FSMC_CTRL_ISMC: {
        fsmc_ismc_cfg_t g = cfg->ismc;
        g.dt = dt;
        *phi = cfg->phi;
        st = fsmc_ismc_init(&c->ismc, &g);
        break;
    }
    case FSMC_CTRL_CASCADE: {
        fsmc_cascade_cfg_t g = cfg->cascade;
        g.dt = dt;
        *phi = cfg->phi;
        st = fsmc_cascade_init(&c->cascade, &g);
        break;
    }
    default:
        return FSMC_ERR_CONFIG;
    }
    if (st != FSMC_OK) {
        return st;
    }
    if (cfg->est.kind != FSMC_EST_NONE) {
        c->has_est = 1;
        return fsmc_sim_est_init(&c->est, cfg, dt); /* the one construction (sim_est.c) */
    }
    return FSMC_OK;
}

static void fsmc_sim_sig_from_bl_(fsmc_sim_sig_ *sig, const fsmc_baseline_out_t *o)
{
    sig->u = o->u;
    sig->s = o->s;
    sig->s_nom = o->s_nom;
    sig->lam = o->lam;
    sig->gamma = o->gamma;
    sig->k = o->k;
    sig->u_eq = o->u_eq;
    sig->u_sw = o->u_sw;
    sig->v = o->v;
    sig->integral = o->integral;
    sig->w_d = o->w_d;
    sig->u_ff = o->u_ff;
    sig->nonfinite = o->nonfinite;
}

fsmc_status_t fsmc_sim_ctrl_step_(fsmc_sim_ctrl_ *c, fsmc_real_t t, fsmc_real_t z,
                                  fsmc_real_t w, fsmc_real_t z_d, fsmc_real_t zd_dot,
                                  fsmc_real_t zd_ddot, fsmc_sim_sig_ *sig)
{
    fsmc_status_t st;
    fsmc_baseline_out_t bl;
    sig->v = sig->integral = sig->w_d = sig->u_ff = (fsmc_real_t)NAN;
    switch (c->kind) {
    case FSMC_CTRL_SMC: {
        fsmc_smc_out_t o;
        st = fsmc_smc_step(&c->smc, t, z, w, z_d, zd_dot, zd_ddot, &o);
        sig->u = o.u;
        sig->s = o.s;
        sig->s_nom = o.s_nom;
        sig->lam = o.lam;
        sig->gamma = o.gamma;
        sig->k = o.k;
        sig->u_eq = o.u_eq;
        sig->u_sw = o.u_sw;
        sig->nonfinite = (st == FSMC_ERR_NONFINITE) ? FSMC_R(1.0) : FSMC_R(0.0);
        return st;
    }
    case FSMC_CTRL_PID:
        st = fsmc_pid_step(&c->pid, t, z, w, z_d, zd_dot, zd_ddot, &sig->u);
        sig->s = sig->s_nom = sig->lam = sig->gamma = sig->k = sig->u_eq = sig->u_sw =
            (fsmc_real_t)NAN;
        sig->nonfinite = (st == FSMC_ERR_NONFINITE) ? FSMC_R(1.0) : FSMC_R(0.0);
        sig->integral = (st == FSMC_OK) ? c->pid.integral : (fsmc_real_t)NAN; /* m s */
        return st;
    default:
        break;
    }
    if (!isfinite(t)) {
        z = (fsmc_real_t)NAN; /* the baselines take no t: a non-finite t rejects their step too */
    }
    switch (c->kind) {
    case FSMC_CTRL_STSMC:
        st = fsmc_stsmc_step(&c->stsmc, z, w, z_d, zd_dot, zd_ddot, &bl);
        break;
    case FSMC_CTRL_ISMC:
        st = fsmc_ismc_step(&c->ismc, z, w, z_d, zd_dot, zd_ddot, &bl);
        break;
    default:
        st = fsmc_cascade_step(&c->cascade, z, w, z_d, zd_dot, zd_ddot, &bl);
        break;
    }
    fsmc_sim_sig_from_bl_(sig, &bl);
    return st;
}

void fsmc_sim_ctrl_reset_(fsmc_sim_ctrl_ *c)
{
    switch (c->kind) {
    case FSMC_CTRL_SMC:
        fsmc_smc_reset(&c->smc);
        break;
    case FSMC_CTRL_PID:
        fsmc_pid_reset(&c->pid);
        break;
    case FSMC_CTRL_STSMC:
        fsmc_stsmc_reset(&c->stsmc);
        break;
    case FSMC_CTRL_ISMC:
        fsmc_ismc_reset(&c->ismc);
        break;
    default:
        fsmc_cascade_reset(&c->cascade);
        break;
    }
    if (c->has_est) {
        fsmc_est_reset(&c->est);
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

/* sensor decimation, 0 (a zero-initialised run) meaning 1 */
static int64_t fsmc_sim_dec_(const fsmc_sim_run_t *run)
{
    return (run->sensor_decimation > 1) ? run->sensor_decimation : 1;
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
    int64_t i;
    if (cfg == 0 || run == 0) {
        return FSMC_ERR_NULL;
    }
    p = &run->plant;
    d = &run->dist;
    if (!isfinite(p->mass) || !(p->mass > FSMC_R(0.0)) || !isfinite(p->damping) ||
        !(p->damping >= FSMC_R(0.0)) || !isfinite(p->mass_amp) ||
        !(FSMC_FABS(p->mass_amp) < FSMC_R(1.0)) || !isfinite(p->damping_amp) ||
        !(FSMC_FABS(p->damping_amp) <= FSMC_R(1.0)) || !isfinite(p->linear_damping) ||
        !(p->linear_damping >= FSMC_R(0.0)) || !isfinite(p->net_weight)) {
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
    /* realism extensions */
    if (run->sensor_decimation < 0 || !isfinite(run->sensor_bias) || !isfinite(run->sensor_q) ||
        run->sensor_q < FSMC_R(0.0) || run->n_sensor_noise < 0 ||
        (run->n_sensor_noise > 0 &&
         (run->sensor_noise == 0 ||
          run->n_sensor_noise < (cfg->n_steps - 1) / fsmc_sim_dec_(run) + 1))) {
        return FSMC_ERR_CONFIG;
    }
    if (!isfinite(run->deadband) || run->deadband < FSMC_R(0.0) || run->n_map < 0 ||
        (run->n_map > 0 && (run->map_x == 0 || run->map_y == 0))) {
        return FSMC_ERR_CONFIG;
    }
    for (i = 0; i < run->n_map; ++i) {
        if (!isfinite(run->map_x[i]) || !isfinite(run->map_y[i]) ||
            (i > 0 && !(run->map_x[i] > run->map_x[i - 1]))) {
            return FSMC_ERR_CONFIG;
        }
    }
    if (run->n_waves < 0 ||
        (run->n_waves > 0 && (run->wave_amp == 0 || run->wave_omega == 0 || run->wave_k == 0 ||
                              run->wave_phase == 0))) {
        return FSMC_ERR_CONFIG;
    }
    if (run->n_current < 0 ||
        (run->n_current > 0 &&
         (run->current == 0 || run->current_hold < 1 ||
          run->n_current < fsmc_sim_noise_needed(cfg, run->current_hold)))) {
        return FSMC_ERR_CONFIG;
    }
    if (run->drop_substep >= 0 && (!isfinite(run->drop_mass) || !isfinite(run->drop_force))) {
        return FSMC_ERR_CONFIG;
    }
    return FSMC_OK;
}

/* Values held over integration sub-step j starting at time t and depth z (noise = its sample):
 * d_held = (noise + F_wave(t, z)) + dB [j >= j_drop], m_off, v_c. */
static void fsmc_sim_held_(const fsmc_sim_run_t *run, int64_t j, fsmc_real_t t, fsmc_real_t z,
                           fsmc_real_t noise, fsmc_plant_held_t *held)
{
    fsmc_real_t d = noise;
    held->m_off = FSMC_R(0.0);
    held->v_c = FSMC_R(0.0);
    if (run->n_waves > 0) {
        d = d + fsmc_wave_force(t, z, run->n_waves, run->wave_amp, run->wave_omega, run->wave_k,
                                run->wave_phase);
    }
    if (run->drop_substep >= 0 && j >= run->drop_substep) {
        d = d + run->drop_force;
        held->m_off = run->drop_mass;
    }
    if (run->n_current > 0) {
        held->v_c = run->current[j / run->current_hold];
    }
    held->d_held = d;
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
    const fsmc_real_t *sensor_noise = (run->n_sensor_noise > 0) ? run->sensor_noise : 0;
    fsmc_real_t y_meas = FSMC_R(0.0); /* m, held sensor reading */
    fsmc_real_t surfaced = FSMC_R(0.0); /* 1 when the surface clamped z in the last period */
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
        fsmc_real_t z_d, zd_dot, zd_ddot, u_s, u_t, u_a, d_k;
        fsmc_real_t z_in = x[0], w_in = x[1];
        fsmc_sim_sig_ c;
        fsmc_est_out_t eo;
        fsmc_plant_held_t held0;
        int64_t i;

        fsmc_ref_eval(&run->ref, t_k, &z_d, &zd_dot, &zd_ddot); /* 1. */
        if (ctrl.has_est) { /* 2. sensor, 3. estimator (on u_s of period k-1) */
            const int64_t dec = fsmc_sim_dec_(run);
            const int32_t fresh = (k % dec == 0) ? 1 : 0;
            if (fresh) {
                y_meas = fsmc_sensor_sample(x[0], run->sensor_bias, run->sensor_q,
                                            sensor_noise ? sensor_noise[k / dec] : FSMC_R(0.0));
            }
            (void)fsmc_est_step(&ctrl.est, y_meas, fresh, act.u_prev, &eo);
            z_in = eo.z_hat;
            w_in = eo.w_hat;
        } else {
            eo.z_hat = eo.w_hat = eo.innovation = eo.nis = eo.x2 = eo.w_std = (fsmc_real_t)NAN;
        }
        (void)fsmc_sim_ctrl_step_(&ctrl, t_k, z_in, w_in, z_d, zd_dot, zd_ddot, &c); /* 3. */
        /* the controllers never return a non-finite command; 0 reaches the actuator if one did */
        u_s = fsmc_actuator_step(&act, isfinite(c.u) ? c.u : FSMC_R(0.0), dt);
        u_t = u_s; /* produced thrust: dead-band, then the map */
        if (run->deadband > FSMC_R(0.0)) {
            u_t = fsmc_thrust_deadband(u_t, run->deadband);
        }
        if (run->n_map > 0) {
            u_t = fsmc_thrust_map(u_t, run->n_map, run->map_x, run->map_y);
        }
        u_a = lag ? x[2] : u_t;
        fsmc_sim_held_(run, j0, t_k, x[0], noise ? noise[j0 / hold] : FSMC_R(0.0), &held0);
        d_k = fsmc_dist_eval(&run->dist, t_k, held0.d_held);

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
            v[FSMC_SIG_Z_MEAS] = ctrl.has_est ? y_meas : (fsmc_real_t)NAN;
            v[FSMC_SIG_Z_HAT] = eo.z_hat;
            v[FSMC_SIG_W_HAT] = eo.w_hat;
            v[FSMC_SIG_EST_INNOVATION] = eo.innovation;
            v[FSMC_SIG_EST_NIS] = eo.nis;
            v[FSMC_SIG_EST_X2] = eo.x2;
            v[FSMC_SIG_EST_W_STD] = eo.w_std;
            v[FSMC_SIG_CURRENT] = (run->n_current > 0) ? held0.v_c : (fsmc_real_t)NAN;
            v[FSMC_SIG_V] = c.v;
            v[FSMC_SIG_INTEGRAL] = c.integral;
            v[FSMC_SIG_W_D] = c.w_d;
            v[FSMC_SIG_U_FF] = c.u_ff;
            v[FSMC_SIG_NONFINITE] = c.nonfinite;
            v[FSMC_SIG_SURFACED] = surfaced;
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

        surfaced = FSMC_R(0.0);
        for (i = 0; i < sub; ++i) { /* 4. ZOH over the period, RK4 sub-steps */
            const fsmc_real_t t = t_k + (fsmc_real_t)i * h;
            fsmc_plant_held_t hi;
            if (i == 0) {
                hi = held0;
            } else {
                fsmc_sim_held_(run, j0 + i, t, x[0],
                               noise ? noise[(j0 + i) / hold] : FSMC_R(0.0), &hi);
            }
            fsmc_plant_rk4_ex(&run->plant, &run->dist, tau, t, h, u_t, &hi, x);
            if (run->plant.surface && x[0] < FSMC_R(0.0)) { /* the surface: z >= 0 */
                x[0] = FSMC_R(0.0);
                x[1] = (x[1] < FSMC_R(0.0)) ? FSMC_R(0.0) : x[1];
                surfaced = FSMC_R(1.0);
            }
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

fsmc_real_t fsmc_sim_replay_dt_(const fsmc_sim_ctrl_cfg_t *ctrl)
{
    switch (ctrl->kind) {
    case FSMC_CTRL_PID:
        return ctrl->pid.dt;
    case FSMC_CTRL_STSMC:
        return ctrl->stsmc.dt;
    case FSMC_CTRL_ISMC:
        return ctrl->ismc.dt;
    case FSMC_CTRL_CASCADE:
        return ctrl->cascade.dt;
    default:
        return FSMC_R(1.0);
    }
}

fsmc_status_t fsmc_sim_ctrl_replay(const fsmc_sim_ctrl_cfg_t *ctrl, int64_t n,
                                   const fsmc_real_t *in, fsmc_real_t *out,
                                   int32_t *step_status)
{
    fsmc_sim_ctrl_ c;
    fsmc_real_t phi;
    int64_t i;
    if (ctrl == 0 || ((in == 0 || out == 0) && n > 0)) {
        return FSMC_ERR_NULL;
    }
    if (n < 0) {
        return FSMC_ERR_SIZE;
    }
    /* PID and the baselines integrate with the dt of their own cfg, as given (fsmc_sim_batch
     * replaces it by the simulation dt); the estimator is not used */
    fsmc_sim_ctrl_cfg_t cc = *ctrl;
    cc.est.kind = FSMC_EST_NONE;
    if (fsmc_sim_ctrl_init_(&c, &cc, fsmc_sim_replay_dt_(ctrl), &phi) != FSMC_OK) {
        return FSMC_ERR_CONFIG;
    }
    for (i = 0; i < n; ++i) {
        const fsmc_real_t *a = in + i * 6;
        fsmc_real_t *b = out + i * FSMC_REPLAY_N_COLS;
        fsmc_sim_sig_ s;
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
    abi->sizeof_est_cfg = (int32_t)sizeof(fsmc_est_cfg_t);
    abi->sizeof_stsmc_cfg = (int32_t)sizeof(fsmc_stsmc_cfg_t);
    abi->sizeof_ismc_cfg = (int32_t)sizeof(fsmc_ismc_cfg_t);
    abi->sizeof_cascade_cfg = (int32_t)sizeof(fsmc_cascade_cfg_t);
}
