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

/* The controller of one run (any kind) and its estimator: the dispatcher of sim_ctrl.c. */
typedef fsmc_sim_ctrl_state_t fsmc_sim_ctrl_;

/* Every signal a controller step may produce (NaN where it does not apply). */
typedef fsmc_ctrl_out_t fsmc_sim_sig_;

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
          run->n_sensor_noise < (cfg->n_steps - 1) / fsmc_sim_dec_(run) + 1)) ||
        run->sensor_delay_steps < 0 || run->sensor_delay_steps > FSMC_SIM_MAX_SENSOR_DELAY) {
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
    if (run->curve.n_cmd < 0 ||
        (run->curve.n_cmd > 0 &&
         (run->curve.n_cmd < 2 || run->curve.n_volt < 1 || run->curve.cmd == 0 ||
          run->curve.volt == 0 || run->curve.thrust == 0 || !(run->curve_count >= FSMC_R(1.0)) ||
          !isfinite(run->curve_v0) || !isfinite(run->curve_v1) ||
          !(run->curve_blend >= FSMC_R(0.0)) || isinf(run->curve_v_alloc)))) {
        return FSMC_ERR_CONFIG;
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

/* The state of one run while it is simulated (fsmc_sim_one_ and its steps). */
typedef struct {
    fsmc_sim_ctrl_ ctrl;                  /* a fresh copy of the batch's controller */
    fsmc_actuator_t act;                  /* rate limit and saturation */
    fsmc_metrics_acc_t acc;               /* online metrics (when out->metrics) */
    fsmc_real_t *row[FSMC_SIM_N_SIGNALS]; /* this run's row of each requested trace, or 0 */
    fsmc_real_t x[3];                     /* m, m/s, N: z, w, u_a */
    fsmc_real_t y_meas;                   /* m, held sensor reading */
    fsmc_real_t y_seen;                   /* m, the reading the estimator got (after the delay) */
    fsmc_real_t y_line[FSMC_SIM_MAX_SENSOR_DELAY + 1]; /* m, y_meas of step i at [i % (d + 1)] */
    fsmc_real_t surfaced;                 /* 1 when the surface clamped z in the last period */
    int64_t o;                            /* trace samples written */
    int32_t keep;                         /* steps until the next kept trace sample */
} fsmc_sim_state_;

/* What control period k computes before the integration (steps 1-3 of the loop). */
typedef struct {
    fsmc_real_t z_d, zd_dot, zd_ddot; /* reference at t_k */
    fsmc_real_t u_s, u_t, u_a, d_k;   /* N: saturated command, thrust, lagged thrust, d(t_k) */
    fsmc_sim_sig_ c;                  /* the controller's signals */
    fsmc_est_out_t eo;                /* the estimator's outputs (NaN without one) */
    fsmc_plant_held_t held0;          /* the values held over sub-step j0 = k substeps */
} fsmc_sim_period_;

/* Reset the run's controller and actuator, start its metrics and point at its trace rows. */
static void fsmc_sim_start_(fsmc_sim_state_ *st, const fsmc_sim_ctrl_ *tmpl, fsmc_real_t phi,
                            const fsmc_sim_cfg_t *cfg, const fsmc_sim_run_t *run, int64_t r,
                            int64_t n_out, const fsmc_sim_out_t *out)
{
    int sig;
    st->ctrl = *tmpl;
    fsmc_sim_ctrl_reset_(&st->ctrl);
    (void)fsmc_actuator_init(&st->act, &run->actuator); /* validated by fsmc_sim_run_check */
    if (out->metrics != 0) {
        fsmc_metrics_init(&st->acc, cfg->dt, phi, &run->ref);
    }
    for (sig = 0; sig < FSMC_SIM_N_SIGNALS; ++sig) {
        st->row[sig] = (out->trace[sig] != 0) ? out->trace[sig] + r * n_out : 0;
    }
    st->x[0] = run->z0;
    st->x[1] = run->w0;
    st->x[2] = FSMC_R(0.0); /* N, u_a(0) = 0 */
    st->y_meas = FSMC_R(0.0);
    st->y_seen = FSMC_R(0.0);
    st->surfaced = FSMC_R(0.0);
    st->o = 0;
    st->keep = 0;
}

/* Steps 1-3 of control period k: reference, sensor and estimator, controller, actuator and
 * thruster, and the disturbance at t_k. */
static void fsmc_sim_control_(fsmc_sim_state_ *st, const fsmc_sim_cfg_t *cfg,
                              const fsmc_sim_run_t *run, int64_t k, fsmc_sim_period_ *p)
{
    const fsmc_real_t dt = cfg->dt;
    const fsmc_real_t t_k = (fsmc_real_t)k * dt; /* s */
    const int64_t j0 = k * cfg->substeps;         /* first sub-step of period k */
    const fsmc_real_t *noise = (run->n_noise > 0) ? run->noise : 0;
    fsmc_real_t z_in = st->x[0], w_in = st->x[1];

    fsmc_ref_eval(&run->ref, t_k, &p->z_d, &p->zd_dot, &p->zd_ddot); /* 1. */
    if (st->ctrl.has_est) { /* 2. sensor, 3. estimator (on u_s of period k-1) */
        const int64_t dec = fsmc_sim_dec_(run);
        const int64_t d = run->sensor_delay_steps;
        int32_t fresh = (k % dec == 0) ? 1 : 0;
        if (fresh) {
            const fsmc_real_t *sn = (run->n_sensor_noise > 0) ? run->sensor_noise : 0;
            st->y_meas = fsmc_sensor_sample(st->x[0], run->sensor_bias, run->sensor_q,
                                            sn ? sn[k / dec] : FSMC_R(0.0));
        }
        st->y_seen = st->y_meas;
        if (d > 0) { /* the transport delay: the reading of step k - d (of step 0 until then) */
            st->y_line[k % (d + 1)] = st->y_meas;
            st->y_seen = st->y_line[(k < d) ? 0 : (k - d) % (d + 1)];
            fresh = (k >= d && (k - d) % dec == 0) ? 1 : 0;
        }
        (void)fsmc_est_step(&st->ctrl.est, st->y_seen, fresh, st->act.u_prev, &p->eo);
        z_in = p->eo.z_hat;
        w_in = p->eo.w_hat;
    } else {
        p->eo.z_hat = p->eo.w_hat = p->eo.innovation = p->eo.nis = p->eo.x2 = p->eo.w_std =
            (fsmc_real_t)NAN;
    }
    const fsmc_ctrl_in_t in = {t_k, z_in, w_in, p->z_d, p->zd_dot, p->zd_ddot};
    (void)fsmc_sim_ctrl_step_(&st->ctrl, &in, &p->c); /* 3. */
    /* the controllers never return a non-finite command; 0 reaches the actuator if one did */
    p->u_s = fsmc_actuator_step(&st->act, isfinite(p->c.u) ? p->c.u : FSMC_R(0.0), dt);
    p->u_t = p->u_s; /* produced thrust: dead-band, then the map */
    if (run->deadband > FSMC_R(0.0)) {
        p->u_t = fsmc_thrust_deadband(p->u_t, run->deadband);
    }
    if (run->n_map > 0) {
        p->u_t = fsmc_thrust_map(p->u_t, run->n_map, run->map_x, run->map_y);
    }
    if (run->curve.n_cmd > 0) { /* the allocation through the curve, at the supply voltage */
        const fsmc_real_t v = run->curve_v0 + (run->curve_v1 - run->curve_v0) *
                                                  ((fsmc_real_t)k / (fsmc_real_t)cfg->n_steps);
        const fsmc_real_t v_alloc = isnan(run->curve_v_alloc) ? v : run->curve_v_alloc;
        const fsmc_real_t c = fsmc_curve_command(&run->curve, p->u_t / run->curve_count, v_alloc,
                                                 run->curve_blend);
        p->u_t = run->curve_count * fsmc_curve_thrust(&run->curve, c, v);
    }
    p->u_a = (run->actuator.tau > FSMC_R(0.0)) ? st->x[2] : p->u_t;
    fsmc_sim_held_(run, j0, t_k, st->x[0], noise ? noise[j0 / run->hold_steps] : FSMC_R(0.0),
                   &p->held0);
    p->d_k = fsmc_dist_eval(&run->dist, t_k, p->held0.d_held);
}

/* Step 5: write sample k of every requested trace. */
static void fsmc_sim_log_(fsmc_sim_state_ *st, const fsmc_sim_run_t *run,
                          const fsmc_sim_period_ *p)
{
    fsmc_real_t v[FSMC_SIM_N_SIGNALS];
    const int32_t has_est = st->ctrl.has_est;
    int sig;
    v[FSMC_SIG_Z] = st->x[0];
    v[FSMC_SIG_W] = st->x[1];
    v[FSMC_SIG_Z_D] = p->z_d;
    v[FSMC_SIG_ZD_DOT] = p->zd_dot;
    v[FSMC_SIG_U_C] = p->c.u;
    v[FSMC_SIG_U_S] = p->u_s;
    v[FSMC_SIG_U_A] = p->u_a;
    v[FSMC_SIG_D] = p->d_k;
    v[FSMC_SIG_S] = p->c.s;
    v[FSMC_SIG_S_NOM] = p->c.s_nom;
    v[FSMC_SIG_LAM] = p->c.lam;
    v[FSMC_SIG_GAMMA] = p->c.gamma;
    v[FSMC_SIG_K] = p->c.k;
    v[FSMC_SIG_U_EQ] = p->c.u_eq;
    v[FSMC_SIG_U_SW] = p->c.u_sw;
    v[FSMC_SIG_Z_MEAS] = has_est ? st->y_seen : (fsmc_real_t)NAN;
    v[FSMC_SIG_Z_HAT] = p->eo.z_hat;
    v[FSMC_SIG_W_HAT] = p->eo.w_hat;
    v[FSMC_SIG_EST_INNOVATION] = p->eo.innovation;
    v[FSMC_SIG_EST_NIS] = p->eo.nis;
    v[FSMC_SIG_EST_X2] = p->eo.x2;
    v[FSMC_SIG_EST_W_STD] = p->eo.w_std;
    v[FSMC_SIG_CURRENT] = (run->n_current > 0) ? p->held0.v_c : (fsmc_real_t)NAN;
    v[FSMC_SIG_V] = p->c.v;
    v[FSMC_SIG_INTEGRAL] = p->c.integral;
    v[FSMC_SIG_W_D] = p->c.w_d;
    v[FSMC_SIG_U_FF] = p->c.u_ff;
    v[FSMC_SIG_NONFINITE] = p->c.nonfinite;
    v[FSMC_SIG_SURFACED] = st->surfaced;
    for (sig = 0; sig < FSMC_SIM_N_SIGNALS; ++sig) {
        if (st->row[sig] != 0) {
            st->row[sig][st->o] = v[sig];
        }
    }
    ++st->o;
}

/* Step 4: the substeps RK4 sub-steps of period k with the thrust held (ZOH), then the surface. */
static void fsmc_sim_integrate_(fsmc_sim_state_ *st, const fsmc_sim_cfg_t *cfg,
                                const fsmc_sim_run_t *run, int64_t k, const fsmc_sim_period_ *p)
{
    const fsmc_real_t dt = cfg->dt;
    const fsmc_real_t h = dt / (fsmc_real_t)cfg->substeps; /* s, integration step */
    const fsmc_real_t t_k = (fsmc_real_t)k * dt;           /* s */
    const int64_t sub = cfg->substeps;
    const int64_t j0 = k * sub;
    const fsmc_real_t *noise = (run->n_noise > 0) ? run->noise : 0;
    const int64_t hold = run->hold_steps;
    int64_t q = j0 / hold, rem = j0 % hold; /* (j0 + i) = q hold + rem: no division per sub-step */
    int64_t i;
    st->surfaced = FSMC_R(0.0);
    for (i = 0; i < sub; ++i) {
        const fsmc_real_t t = t_k + (fsmc_real_t)i * h;
        fsmc_plant_held_t hi;
        if (i == 0) {
            hi = p->held0;
        } else {
            if (++rem == hold) {
                rem = 0;
                ++q;
            }
            fsmc_sim_held_(run, j0 + i, t, st->x[0], noise ? noise[q] : FSMC_R(0.0), &hi);
        }
        fsmc_plant_rk4_ex(&run->plant, &run->dist, run->actuator.tau, t, h, p->u_t, &hi, st->x);
        if (run->plant.surface && st->x[0] < FSMC_R(0.0)) { /* the surface: z >= 0 */
            st->x[0] = FSMC_R(0.0);
            st->x[1] = (st->x[1] < FSMC_R(0.0)) ? FSMC_R(0.0) : st->x[1];
            st->surfaced = FSMC_R(1.0);
        }
    }
}

/* NaN for the trace samples after the last valid one; the run's metrics, status and length. */
static void fsmc_sim_finish_(fsmc_sim_state_ *st, int64_t r, int64_t n_out, int64_t n_valid,
                             int32_t diverged, const fsmc_sim_out_t *out)
{
    int sig;
    for (sig = 0; sig < FSMC_SIM_N_SIGNALS; ++sig) {
        if (st->row[sig] != 0) {
            int64_t q;
            for (q = st->o; q < n_out; ++q) {
                st->row[sig][q] = (fsmc_real_t)NAN;
            }
        }
    }
    if (out->metrics != 0) {
        fsmc_metrics_finish(&st->acc, diverged, &out->metrics[r]);
    }
    if (out->status != 0) {
        out->status[r] = diverged ? FSMC_RUN_DIVERGED : FSMC_RUN_OK;
    }
    if (out->n_valid != 0) {
        out->n_valid[r] = n_valid;
    }
}

/* Simulate run index r with a fresh copy of the initialised controller template: per control
 * period, control (1-3), log (5), integrate (4), then the divergence check (6). */
static void fsmc_sim_one_(const fsmc_sim_ctrl_ *tmpl, fsmc_real_t phi,
                          const fsmc_sim_cfg_t *cfg, const fsmc_sim_run_t *run, int64_t r,
                          int64_t n_out, const fsmc_sim_out_t *out)
{
    fsmc_sim_state_ st;
    int64_t n_valid = cfg->n_steps;
    int64_t k;
    int32_t diverged = 0;
    int logs = 0; /* any trace requested */
    int sig;

    fsmc_sim_start_(&st, tmpl, phi, cfg, run, r, n_out, out);
    for (sig = 0; sig < FSMC_SIM_N_SIGNALS; ++sig) {
        logs = logs || (st.row[sig] != 0);
    }
    for (k = 0; k < cfg->n_steps; ++k) {
        fsmc_sim_period_ p;
        fsmc_sim_control_(&st, cfg, run, k, &p);
        if (logs) { /* 5. log sample k (nothing to write without a requested trace) */
            if (st.keep == 0) {
                fsmc_sim_log_(&st, run, &p);
                st.keep = cfg->decimate;
            }
            --st.keep;
        }
        if (out->metrics != 0) {
            fsmc_metrics_push(&st.acc, st.x[0], p.z_d, st.x[1], p.u_s, p.u_a, p.c.s,
                              p.c.s_nom);
        }
        fsmc_sim_integrate_(&st, cfg, run, k, &p); /* 4. */
        /* 6. divergence check after the integration of period k (z and w, as the reference) */
        if (!isfinite(st.x[0]) || !isfinite(st.x[1]) ||
            !(FSMC_FABS(st.x[0]) <= run->depth_limit)) {
            diverged = 1;
            n_valid = k + 1;
            break;
        }
    }
    fsmc_sim_finish_(&st, r, n_out, n_valid, diverged, out);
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
    if (fsmc_sim_cfg_check_(cfg) != FSMC_OK || !(ctrl->dt == cfg->dt) ||
        fsmc_sim_ctrl_init_(&tmpl, ctrl, &phi) != FSMC_OK) {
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
    fsmc_sim_ctrl_ c;
    fsmc_real_t phi;
    int64_t i;
    if (ctrl == 0 || ((in == 0 || out == 0) && n > 0)) {
        return FSMC_ERR_NULL;
    }
    if (n < 0) {
        return FSMC_ERR_SIZE;
    }
    /* PID and the baselines integrate with ctrl->dt, as in fsmc_sim_batch; the estimator is not
     * used */
    fsmc_sim_ctrl_cfg_t cc = *ctrl;
    cc.est.kind = FSMC_EST_NONE;
    if (fsmc_sim_ctrl_init_(&c, &cc, &phi) != FSMC_OK) {
        return FSMC_ERR_CONFIG;
    }
    for (i = 0; i < n; ++i) {
        const fsmc_real_t *a = in + i * 6;
        fsmc_real_t *b = out + i * FSMC_REPLAY_N_COLS;
        fsmc_sim_sig_ s;
        const fsmc_ctrl_in_t x = {a[0], a[1], a[2], a[3], a[4], a[5]};
        const fsmc_status_t st = fsmc_sim_ctrl_step_(&c, &x, &s);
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
