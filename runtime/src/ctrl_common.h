/*
 * ctrl_common.h - the rules of fsmc/ctrl.h that every controller step shares (not installed,
 * not part of the API): the finiteness check of the inputs, the all-NaN output and the rejected
 * step's output.
 */
#ifndef FSMC_CTRL_COMMON_H
#define FSMC_CTRL_COMMON_H

#include "fsmc/ctrl.h"

/* 1 when any input of a step is NaN/Inf (docs/architecture.md, "Non-finite values"). */
static inline int fsmc_ctrl_in_bad_(const fsmc_ctrl_in_t *in)
{
    return !(isfinite(in->t) && isfinite(in->z) && isfinite(in->w) && isfinite(in->z_d) &&
             isfinite(in->zd_dot) && isfinite(in->zd_ddot));
}

/* Every signal NaN (the kind then writes its own), nonfinite = 0. */
static inline void fsmc_ctrl_clear_(fsmc_ctrl_out_t *o)
{
    o->u = o->s = o->s_nom = o->lam = o->gamma = o->k = o->u_eq = o->u_sw = (fsmc_real_t)NAN;
    o->v = o->integral = o->w_d = o->u_ff = (fsmc_real_t)NAN;
    o->nonfinite = FSMC_R(0.0);
}

/* A rejected step: u = 0 (and u_eq = u_sw = 0 when has_eq), every other signal NaN,
 * nonfinite = 1; the caller leaves the state unchanged. */
static inline fsmc_status_t fsmc_ctrl_reject_(fsmc_ctrl_out_t *o, int has_eq)
{
    fsmc_ctrl_clear_(o);
    o->u = FSMC_R(0.0);
    if (has_eq) {
        o->u_eq = FSMC_R(0.0);
        o->u_sw = FSMC_R(0.0);
    }
    o->nonfinite = FSMC_R(1.0);
    return FSMC_ERR_NONFINITE;
}

#endif /* FSMC_CTRL_COMMON_H */
