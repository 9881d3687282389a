/*
 * fsmc/baselines.h - baseline depth controllers (docs/architecture.md, "Realism extensions",
 * "Baseline controllers"): super-twisting SMC, integral SMC and the cascaded depth hold.
 * Vehicle library fsmc: no allocation, no stdio, no globals; the caller owns every struct.
 * Same operations, in the same floating-point order, as fuzzysmc.control.baselines.
 *
 * Shared: e = sigma (z - z_d), e_dot = sigma (w - zd_dot). The step interface, the signals of
 * fsmc_ctrl_out_t and the rejection of a non-finite step are those of fsmc/ctrl.h (u = 0, and
 * u_eq = u_sw = 0 for the super-twisting and integral SMC; the integral SMC initialises its
 * integral at the first accepted step).
 */
#ifndef FSMC_BASELINES_H
#define FSMC_BASELINES_H

#include "fsmc/ctrl.h"
#include "fsmc/nominal.h"
#include "fsmc/smc.h"
#include "fsmc/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- super-twisting SMC */
/* s = e_dot + lam e; u_eq = c_hat w|w| + d_hat + m_hat (zd_ddot - (sigma lam) e_dot);
 * u_sw = -sigma ((k1 sqrt|s|) sign(s) + v); u = u_eq + u_sw; then v += (dt k2) sign(s). */
typedef struct {
    fsmc_real_t sigma; /* +1: e = z - z_d, -1: e = z_d - z */
    fsmc_real_t lam;   /* 1/s (> 0) */
    fsmc_real_t k1;    /* N (m/s)^-1/2 (> 0) */
    fsmc_real_t k2;    /* N/s (> 0) */
    fsmc_model_t model; /* the nominal model (fsmc/nominal.h) */
    fsmc_real_t dt;    /* s (> 0) */
} fsmc_stsmc_cfg_t;

typedef struct {
    fsmc_stsmc_cfg_t cfg;
    fsmc_real_t v; /* N */
} fsmc_stsmc_t;

fsmc_status_t fsmc_stsmc_init(fsmc_stsmc_t *obj, const fsmc_stsmc_cfg_t *cfg);
void fsmc_stsmc_reset(fsmc_stsmc_t *obj);
/* Signals: u, s = s_nom, lam, gamma = 0, k = k1, u_eq, u_sw, v (before its update). */
fsmc_status_t fsmc_stsmc_step(fsmc_stsmc_t *obj, const fsmc_ctrl_in_t *in, fsmc_ctrl_out_t *out);

/* ---------------------------------------------------------------- integral SMC */
/* L2 = lam lam; first step: I = -(e_dot + (2 lam) e) / L2 (initial = 0) or 0 (initial = 1);
 * gamma = L2 I; s = e_dot + (2 lam) e + gamma;
 * u_eq = c_hat w|w| + d_hat + m_hat (zd_ddot - sigma ((2 lam) e_dot + L2 e));
 * u_sw = (-sigma k) sw(s / phi); u = u_eq + u_sw; then I += dt e. */
typedef enum { FSMC_ISMC_ZERO_SURFACE = 0, FSMC_ISMC_ZERO = 1 } fsmc_ismc_init_t;

typedef struct {
    fsmc_real_t sigma;
    fsmc_real_t lam;     /* 1/s (> 0) */
    fsmc_real_t k;       /* N (> 0) */
    fsmc_real_t phi;     /* m/s (> 0) */
    fsmc_model_t model;  /* the nominal model (fsmc/nominal.h) */
    fsmc_real_t dt;      /* s (> 0) */
    int32_t switching;   /* fsmc_switch_t (fsmc/surface.h) */
    int32_t initial;     /* fsmc_ismc_init_t */
} fsmc_ismc_cfg_t;

typedef struct {
    fsmc_ismc_cfg_t cfg;
    int32_t started;      /* 0 until the first accepted step initialises the integral */
    fsmc_real_t integral; /* m s */
} fsmc_ismc_t;

fsmc_status_t fsmc_ismc_init(fsmc_ismc_t *obj, const fsmc_ismc_cfg_t *cfg);
void fsmc_ismc_reset(fsmc_ismc_t *obj);
/* Signals: u, s, s_nom = e_dot + lam e, lam, gamma, k, u_eq, u_sw, integral (I before its
 * update). */
fsmc_status_t fsmc_ismc_step(fsmc_ismc_t *obj, const fsmc_ctrl_in_t *in, fsmc_ctrl_out_t *out);

/* ---------------------------------------------------------------- cascaded depth hold */
/* e_p = z_d - z; w_d = min(max(kp_depth e_p + zd_dot, -rate_max), rate_max); e_w = w_d - w;
 * u_ff = c_hat w_d|w_d| + d_hat + m_hat zd_ddot (or 0); u_raw = kp_rate e_w + ki_rate I + u_ff;
 * I += e_w dt unless (u_raw > u_limit and e_w > 0) or (u_raw < -u_limit and e_w < 0);
 * u = min(max(u_raw, -u_limit), u_limit); s = (w - zd_dot) - kp_depth e_p,
 * s_nom = (w - zd_dot) - lam e_p. */
typedef struct {
    fsmc_real_t kp_depth; /* 1/s (> 0) */
    fsmc_real_t kp_rate;  /* N s/m (> 0) */
    fsmc_real_t ki_rate;  /* N/m (>= 0) */
    fsmc_real_t rate_max; /* m/s (> 0) */
    fsmc_real_t u_limit;  /* N (> 0, may be +Inf) */
    fsmc_real_t lam;      /* 1/s (> 0), slope of the logged s_nom */
    fsmc_model_t model;   /* the nominal model of u_ff (fsmc/nominal.h) */
    fsmc_real_t dt;       /* s (> 0) */
    int32_t feedforward;  /* 1: add u_ff */
} fsmc_cascade_cfg_t;

typedef struct {
    fsmc_cascade_cfg_t cfg;
    fsmc_real_t integral; /* m */
} fsmc_cascade_t;

fsmc_status_t fsmc_cascade_init(fsmc_cascade_t *obj, const fsmc_cascade_cfg_t *cfg);
void fsmc_cascade_reset(fsmc_cascade_t *obj);
/* Signals: u, s, s_nom, w_d, integral (I before its update), u_ff. */
fsmc_status_t fsmc_cascade_step(fsmc_cascade_t *obj, const fsmc_ctrl_in_t *in,
                                fsmc_ctrl_out_t *out);

#ifdef __cplusplus
}
#endif

#endif /* FSMC_BASELINES_H */
