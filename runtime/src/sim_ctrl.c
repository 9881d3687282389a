/*
 * sim_ctrl.c - one controller stepped by its caller (fsmc/sim.h, "incremental controller"):
 * thin entry points over the dispatcher of sim_batch.c (sim_ctrl_internal.h), configured as
 * fsmc_sim_ctrl_replay configures it, so that n steps equal the n rows of a replay bit for bit;
 * and the batch's estimator stepped by its caller ("incremental estimator"), whose construction
 * fsmc_sim_batch itself uses. No allocation, no global state.
 */
#include <string.h>

#include "fsmc/sim.h"
#include "sim_ctrl_internal.h"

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
    st = fsmc_sim_ctrl_init_(&fresh, &cc, fsmc_sim_replay_dt_(cfg), &phi);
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

fsmc_status_t fsmc_sim_est_init(fsmc_est_t *state, const fsmc_sim_ctrl_cfg_t *cfg, fsmc_real_t dt)
{
    fsmc_est_cfg_t e;
    fsmc_est_t fresh;
    fsmc_status_t st;
    if (state == 0 || cfg == 0) {
        return FSMC_ERR_NULL;
    }
    if (cfg->est.kind == FSMC_EST_NONE) {
        return FSMC_ERR_CONFIG;
    }
    e = cfg->est;
    e.dt = dt; /* the simulation dt, as in fsmc_sim_batch */
    st = fsmc_est_init(&fresh, &e);
    if (st != FSMC_OK) {
        return FSMC_ERR_CONFIG; /* *state untouched */
    }
    *state = fresh;
    return FSMC_OK;
}

void fsmc_sim_est_reset(fsmc_est_t *state)
{
    fsmc_est_reset(state); /* NULL-safe */
}

fsmc_status_t fsmc_sim_est_step(fsmc_est_t *state, fsmc_real_t y, int32_t fresh, fsmc_real_t u,
                                fsmc_est_out_t *out)
{
    return fsmc_est_step(state, y, fresh, u, out);
}
