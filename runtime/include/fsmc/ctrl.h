/*
 * fsmc/ctrl.h - the one step interface of every depth controller (docs/architecture.md,
 * "Controllers", "One step interface"): each kind <kind> (smc, pid, stsmc, ismc, cascade) has
 *   fsmc_status_t fsmc_<kind>_init(fsmc_<kind>_t *obj, const fsmc_<kind>_cfg_t *cfg);
 *   void          fsmc_<kind>_reset(fsmc_<kind>_t *obj);
 *   fsmc_status_t fsmc_<kind>_step(fsmc_<kind>_t *obj, const fsmc_ctrl_in_t *in,
 *                                  fsmc_ctrl_out_t *out);
 * Vehicle library fsmc: plain data, no allocation; the caller owns both structs.
 *
 * A step writes EVERY field of *out:
 *  - a signal the kind does not compute is NaN (e.g. the PID's s, lam, ..., u_ff; the SMC's v);
 *  - nonfinite is 0 for an accepted step, 1 for a rejected one;
 *  - a step whose inputs (all six fields of *in) or computed command are not all finite is
 *    rejected (docs/architecture.md, "Non-finite values"): u = 0, u_eq = u_sw = 0 for the kinds
 *    with an equivalent control (smc, stsmc, ismc), every other signal NaN, nonfinite = 1, the
 *    state unchanged, and the step returns FSMC_ERR_NONFINITE;
 *  - FSMC_ERR_NULL (obj, in or out NULL) writes nothing.
 * The law is time invariant for every kind: in->t is only checked for finiteness.
 */
#ifndef FSMC_CTRL_H
#define FSMC_CTRL_H

#include "fsmc/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Inputs of one control step (depth positive down). */
typedef struct {
    fsmc_real_t t;       /* s, time of the step (checked, not used by the laws) */
    fsmc_real_t z;       /* m, measured (or estimated) depth */
    fsmc_real_t w;       /* m/s, measured (or estimated) heave rate */
    fsmc_real_t z_d;     /* m, reference depth */
    fsmc_real_t zd_dot;  /* m/s, reference rate */
    fsmc_real_t zd_ddot; /* m/s^2, reference acceleration */
} fsmc_ctrl_in_t;

/* Signals of one control step: every signal any kind writes (NaN where the kind has none). */
typedef struct {
    fsmc_real_t u;         /* N, command (0 on a rejected step) */
    fsmc_real_t s;         /* m/s, the controller's own sliding variable (cascaded: w - zd_dot
                              - kp_depth (z_d - z)) */
    fsmc_real_t s_nom;     /* m/s, nominal surface e_dot + lam e (cascaded: (w - zd_dot)
                              - lam (z_d - z)) */
    fsmc_real_t lam;       /* 1/s, surface slope used by the step */
    fsmc_real_t gamma;     /* m/s, surface intercept */
    fsmc_real_t k;         /* N, switching gain (super-twisting: k1) */
    fsmc_real_t u_eq;      /* N, equivalent control */
    fsmc_real_t u_sw;      /* N, switching control */
    fsmc_real_t v;         /* N, super-twisting integral term (before its update) */
    fsmc_real_t integral;  /* integrator: PID m s (after its update), integral SMC m s and
                              cascaded m (before their update) */
    fsmc_real_t w_d;       /* m/s, cascaded rate demand */
    fsmc_real_t u_ff;      /* N, cascaded feed-forward */
    fsmc_real_t nonfinite; /* 1 when the step was rejected, else 0 */
} fsmc_ctrl_out_t;

#ifdef __cplusplus
}
#endif

#endif /* FSMC_CTRL_H */
