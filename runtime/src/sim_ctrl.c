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

/* Every kind is stepped by the same call (fsmc/ctrl.h), which writes every field of *out. */
fsmc_status_t fsmc_sim_ctrl_step_(fsmc_sim_ctrl_ *c, const fsmc_ctrl_in_t *in,
                                  fsmc_ctrl_out_t *out)
{
    switch (c->kind) {
    case FSMC_CTRL_SMC:
        return fsmc_smc_step(&c->smc, in, out);
    case FSMC_CTRL_PID:
        return fsmc_pid_step(&c->pid, in, out);
    case FSMC_CTRL_STSMC:
        return fsmc_stsmc_step(&c->stsmc, in, out);
    case FSMC_CTRL_ISMC:
        return fsmc_ismc_step(&c->ismc, in, out);
    default:
        return fsmc_cascade_step(&c->cascade, in, out);
    }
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

fsmc_status_t fsmc_sim_ctrl_step(fsmc_sim_ctrl_state_t *state, const fsmc_ctrl_in_t *in,
                                 fsmc_ctrl_out_t *out)
{
    if (state == 0 || in == 0 || out == 0) {
        return FSMC_ERR_NULL;
    }
    return fsmc_sim_ctrl_step_(state, in, out);
}
