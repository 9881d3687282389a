/*
 * sim_ctrl.c - the controller dispatcher (sim_ctrl_internal.h: one init/step/reset over every
 * controller kind, used by the batch of sim_batch.c, fsmc_sim_ctrl_replay and the incremental
 * API) and one controller stepped by its caller (fsmc/sim.h, "incremental controller"),
 * configured as fsmc_sim_ctrl_replay configures it, so that n steps equal the n rows of a replay
 * bit for bit (the incremental estimator is sim_est.c). No allocation, no global state.
 */
#include <string.h>

#include "fsmc/sim.h"
#include "sim_ctrl_internal.h"

/* Controller of one run (any kind) and its estimator, built from the batch configuration; the
 * public state of fsmc_sim_ctrl_init/step (below) is the same struct. */
typedef fsmc_sim_ctrl_state_t fsmc_sim_ctrl_;

/* Every signal a controller step may produce (NaN where it does not apply). */
typedef fsmc_sim_ctrl_sig_t fsmc_sim_sig_;

fsmc_status_t fsmc_sim_ctrl_init_(fsmc_sim_ctrl_ *c, const fsmc_sim_ctrl_cfg_t *cfg,
                                  fsmc_real_t *phi)
{
    const fsmc_real_t dt = cfg->dt; /* s, the configuration's one control period */
    fsmc_status_t st;
    c->kind = cfg->kind;
    c->has_est = 0;
    switch (cfg->kind) {
    case FSMC_CTRL_SMC: {
        fsmc_smc_cfg_t g = cfg->smc;
        g.phi = cfg->phi;
        g.dt = dt;
        *phi = cfg->phi;
        st = fsmc_smc_init(&c->smc, &g);
        break;
    }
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
        g.phi = cfg->phi;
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
        return fsmc_sim_est_init(&c->est, cfg); /* the one construction (sim_est.c) */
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


fsmc_status_t fsmc_sim_ctrl_init(fsmc_sim_ctrl_state_t *state, const fsmc_sim_ctrl_cfg_t *cfg)
{
    fsmc_sim_ctrl_cfg_t cc;
    fsmc_sim_ctrl_state_t fresh;
    fsmc_real_t phi;
    fsmc_status_t st;
    if (state == 0 || cfg == 0) {
        return FSMC_ERR_NULL;
    }
    memset(&fresh, 0, sizeof fresh); /* the members of the other kinds stay zero */
    cc = *cfg;
    cc.est.kind = FSMC_EST_NONE; /* the controller only, as in fsmc_sim_ctrl_replay */
    st = fsmc_sim_ctrl_init_(&fresh, &cc, &phi);
    if (st != FSMC_OK) {
        return st == FSMC_ERR_NULL ? FSMC_ERR_NULL : FSMC_ERR_CONFIG; /* *state untouched */
    }
    *state = fresh;
    return FSMC_OK;
}

void fsmc_sim_ctrl_reset(fsmc_sim_ctrl_state_t *state)
{
    if (state != 0) {
        fsmc_sim_ctrl_reset_(state);
    }
}

fsmc_status_t fsmc_sim_ctrl_step(fsmc_sim_ctrl_state_t *state, fsmc_real_t t, fsmc_real_t z,
                                 fsmc_real_t w, fsmc_real_t z_d, fsmc_real_t zd_dot,
                                 fsmc_real_t zd_ddot, fsmc_sim_ctrl_sig_t *out)
{
    if (state == 0 || out == 0) {
        return FSMC_ERR_NULL;
    }
    return fsmc_sim_ctrl_step_(state, t, z, w, z_d, zd_dot, zd_ddot, out);
}
