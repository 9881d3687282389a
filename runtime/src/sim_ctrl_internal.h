/*
 * sim_ctrl_internal.h - the controller dispatcher, defined in sim_ctrl.c, used by sim_batch.c (not
 * installed, not part of the API): fsmc_sim_batch, fsmc_sim_ctrl_replay and the incremental
 * fsmc_sim_ctrl_init/reset/step of fsmc/sim.h all run these, so that there is one dispatcher.
 */
#ifndef FSMC_SIM_CTRL_INTERNAL_H
#define FSMC_SIM_CTRL_INTERNAL_H

#include "fsmc/sim.h"

/* Build the controller of cfg (and its estimator when cfg->est.kind != FSMC_EST_NONE); cfg->dt
 * replaces the dt of PID, the baselines and the estimator, cfg->phi the phi of the SMC and the
 * integral SMC; *phi receives the boundary layer of the reaching metrics. */
fsmc_status_t fsmc_sim_ctrl_init_(fsmc_sim_ctrl_state_t *c, const fsmc_sim_ctrl_cfg_t *cfg,
                                  fsmc_real_t *phi);
/* One step of the controller (not the estimator), fsmc_<kind>_step of fsmc/ctrl.h; every field
 * of *out is written. */
fsmc_status_t fsmc_sim_ctrl_step_(fsmc_sim_ctrl_state_t *c, const fsmc_ctrl_in_t *in,
                                  fsmc_ctrl_out_t *out);
/* Reset the controller and, when present, the estimator. */
void fsmc_sim_ctrl_reset_(fsmc_sim_ctrl_state_t *c);

#endif /* FSMC_SIM_CTRL_INTERNAL_H */
