/*
 * fsmc/smc.h - sliding mode depth controller, conventional or fuzzy-tuned (paper Eqs. 2, 6, 9,
 * 12; Tables 1-2; Section 4), as ONE controller: each of the three tuners is switched on by a
 * non-NULL FIS pointer in the configuration.
 *
 * Error convention sigma = +1: e = z - z_d (Slotine and Li); sigma = -1: e = z_d - z.
 *   e     = sigma (z - z_d),          e_dot = sigma (w - zd_dot)              [m, m/s]
 *   lam   = cfg.lam or slope FIS(e, e_dot)                        [1/s]  Table 1
 *   gamma = 0       or gate * intercept FIS(e, e_dot)             [m/s]  Table 2
 *   s     = e_dot + lam e + gamma                                 [m/s]  Eqs. 2, 9
 *   s_nom = e_dot + cfg.lam e                                     [m/s]  fixed nominal surface
 *   k     = cfg.k   or gain FIS(s)                                [N]    Section 4
 *   u_eq  = F(w) + d_hat + m_hat (zd_ddot - sigma lam e_dot)   [N], F = fsmc_model_force,
 *           with m_hat, d_hat of cfg.model (fsmc/nominal.h)
 *   u_sw  = -sigma k sw(s / phi)                                  [N]
 *   u     = u_eq + u_sw                                           [N]    Eq. 12
 * Offset removal (bias_rate > 0; off, the paper's law, when 0): u_eq gets + b (N) after the model
 * terms; after an accepted step with |s| < phi, b = clamp(b - sigma (bias_rate dt) s, bias_min,
 * bias_max) (a conditional integrator inside the boundary layer; b starts at bias_init).
 * Gate of the intercept tuner: CURRENT -> 1 if e*e_dot > 0 else 0 (every step); INITIAL -> the
 * CURRENT value of the first accepted step after init/reset (see fsmc_smc_step), held; ALWAYS -> 1.
 */
#ifndef FSMC_SMC_H
#define FSMC_SMC_H

#include "fsmc/ctrl.h"
#include "fsmc/fis.h"
#include "fsmc/nominal.h"
#include "fsmc/surface.h"
#include "fsmc/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { FSMC_GATE_CURRENT = 0, FSMC_GATE_INITIAL = 1, FSMC_GATE_ALWAYS = 2 } fsmc_gate_t;

typedef struct {
    fsmc_real_t sigma;   /* error convention, +1 or -1 */
    fsmc_real_t lam;     /* 1/s, nominal slope (> 0) */
    fsmc_real_t phi;     /* m/s, boundary-layer thickness (> 0) */
    fsmc_real_t k;       /* N, switching gain when the gain tuner is off (>= 0) */
    fsmc_model_t model;  /* the nominal model of Eq. 12 (fsmc/nominal.h) */
    int32_t switching;   /* fsmc_switch_t */
    int32_t gating;      /* fsmc_gate_t, intercept tuner only */
    const fsmc_fis_t *slope;     /* 2 inputs (e, e_dot) -> lam [1/s], or NULL (lam = cfg.lam) */
    const fsmc_fis_t *intercept; /* 2 inputs (e, e_dot) -> gamma [m/s], or NULL (gamma = 0) */
    const fsmc_fis_t *gain;      /* 1 input (s) -> k [N], or NULL (k = cfg.k) */
    fsmc_real_t bias_rate;      /* N/m, offset removal's integration gain (> 0), 0 = off */
    fsmc_real_t bias_min;       /* N, lower limit of the bias estimate (offset removal on) */
    fsmc_real_t bias_max;       /* N, upper limit of the bias estimate */
    fsmc_real_t bias_init;      /* N, bias estimate at init/reset, in [bias_min, bias_max] */
    fsmc_real_t dt;             /* s, control period (> 0 when bias_rate > 0) */
} fsmc_smc_cfg_t;

/* Controller object (caller-owned; the FIS data it points to must outlive it). */
typedef struct {
    fsmc_smc_cfg_t cfg;
    fsmc_real_t neg_sigma; /* -sigma, precomputed */
    int32_t share_inputs;  /* slope and intercept FIS have identical inputs: fuzzify once */
    int32_t started;       /* a finite step has been taken since init/reset */
    int32_t gate_latched;  /* INITIAL gate value (0/1) once started */
    int32_t share_rules;   /* ... and identical antecedents: one rule pass for both tuners */
    fsmc_real_t bias;      /* N, offset removal's bias estimate b */
    fsmc_real_t bias_gain; /* N s/m, bias_rate dt, precomputed */
} fsmc_smc_t;

/* Validate cfg (including each FIS with fsmc_fis_check and its input count) and reset.
 * Returns FSMC_OK, FSMC_ERR_NULL or FSMC_ERR_CONFIG (obj untouched on error). */
fsmc_status_t fsmc_smc_init(fsmc_smc_t *obj, const fsmc_smc_cfg_t *cfg);

/* Forget the run history (INITIAL gate; the bias estimate back to bias_init). */
void fsmc_smc_reset(fsmc_smc_t *obj);

/*
 * One control step (fsmc/ctrl.h): in->z [m], in->w [m/s] measured, in->z_d [m], in->zd_dot [m/s],
 * in->zd_ddot [m/s^2] the reference. Writes every field of *out (v, integral, w_d, u_ff NaN:
 * this law has none) and returns FSMC_OK. If any input is NaN/Inf, or the computed command is
 * not finite, the step is rejected (docs/architecture.md, "Non-finite values"):
 * out->u = u_eq = u_sw = 0, the other signals NaN, out->nonfinite = 1, the state (the INITIAL
 * gate, the bias estimate) is left unchanged and FSMC_ERR_NONFINITE is returned.
 */
fsmc_status_t fsmc_smc_step(fsmc_smc_t *obj, const fsmc_ctrl_in_t *in, fsmc_ctrl_out_t *out);

#ifdef __cplusplus
}
#endif

#endif /* FSMC_SMC_H */
