/*
 * sim_est.c - the batch's estimator stepped by its caller (fsmc/sim.h, "incremental estimator"),
 * whose construction fsmc_sim_batch itself uses, so that there is one. No allocation, no global
 * state.
 */
#include "fsmc/sim.h"

fsmc_status_t fsmc_sim_est_init(fsmc_est_t *state, const fsmc_sim_ctrl_cfg_t *cfg)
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
    e.dt = cfg->dt; /* the batch's one control period */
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
