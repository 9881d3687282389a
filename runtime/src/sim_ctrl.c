/*
 * sim_ctrl.c - one controller stepped by its caller (fsmc/sim.h, "incremental controller"):
 * thin entry points over the dispatcher of sim_batch.c (sim_ctrl_internal.h), configured as
 * fsmc_sim_ctrl_replay configures it, so that n steps equal the n rows of a replay bit for bit
 * (the incremental estimator is sim_est.c). No allocation, no global state.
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
