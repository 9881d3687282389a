/*
 * fsmc/estimators.h - depth / heave-velocity estimators (docs/architecture.md, "Realism
 * extensions", "Estimators"). Vehicle library fsmc: no allocation, no stdio, no globals; the
 * caller owns every struct. Same operations, in the same floating-point order, as
 * fuzzysmc.estimators (DifferenceEstimator, LevantDifferentiator, KalmanCA, ModelKalman).
 *
 * Call fsmc_est_step once per control period T = dt with the sensor's latest (held) reading y [m],
 * fresh = 1 when y is a new sample, and u the saturated thrust command of the previous period [N]
 * (0 at the first call). The first call after init/reset initialises from y.
 *
 *   FSMC_EST_DIFFERENCE : z_hat = last sample, w_hat = (y - y_prev) / (n T) on each sample.
 *   FSMC_EST_LEVANT     : first-order robust exact differentiator, c1 = lambda1 sqrt(L),
 *                         c0 = lambda0 L, Euler at T, injection held between samples.
 *   FSMC_EST_KALMAN     : constant-acceleration Kalman filter, state (z, w, a), jerk PSD q.
 *   FSMC_EST_MODEL      : EKF on the nominal heave model (cfg.model) driven by u,
 *                         state (z, w, b) with b a random-walk acceleration bias.
 */
#ifndef FSMC_ESTIMATORS_H
#define FSMC_ESTIMATORS_H

#include "fsmc/nominal.h"
#include "fsmc/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    FSMC_EST_NONE = 0,
    FSMC_EST_DIFFERENCE = 1,
    FSMC_EST_LEVANT = 2,
    FSMC_EST_KALMAN = 3,
    FSMC_EST_MODEL = 4
} fsmc_est_kind_t;

typedef struct {
    int32_t kind;            /* fsmc_est_kind_t (NONE is rejected by fsmc_est_init) */
    fsmc_real_t dt;          /* s, control period T (> 0) */
    fsmc_real_t lipschitz;   /* m/s^2, Levant L (> 0) */
    fsmc_real_t lambda0;     /* Levant gain (> 0), 1.1 */
    fsmc_real_t lambda1;     /* Levant gain (> 0), 1.5 */
    fsmc_real_t jerk_psd;    /* m^2/s^5, kalman q (> 0) */
    fsmc_real_t accel_psd;   /* m^2/s^3, model q_a (>= 0) */
    fsmc_real_t bias_psd;    /* m^2/s^5, model q_b (>= 0, not both 0) */
    fsmc_real_t noise_std;   /* m, sqrt(R) (> 0), kalman / model */
    fsmc_real_t init_std_w;  /* m/s (> 0), kalman / model */
    fsmc_real_t init_std_x2; /* m/s^2 (> 0): init_std_a (kalman) or init_std_b (model) */
    fsmc_model_t model;      /* the nominal model (fsmc/nominal.h), model kind only */
} fsmc_est_cfg_t;

typedef struct {
    fsmc_est_cfg_t cfg;
    int32_t first;                 /* 1 until the first step */
    fsmc_real_t c1, c0;            /* Levant gains */
    fsmc_real_t r, p11_0, p22_0;   /* R, initial variances */
    fsmc_real_t q[6];              /* q00 q01 q02 q11 q12 q22 */
    fsmc_real_t x0, x1, x2;        /* state: (z, w, a|b) or Levant (z0, z1) */
    fsmc_real_t v, a;              /* Levant held injections */
    fsmc_real_t y_prev, age;       /* difference: last sample, periods since it */
    fsmc_real_t p00, p01, p02, p11, p12, p22;
} fsmc_est_t;

/* One step's estimates and signals (NaN where a signal does not apply to the kind). */
typedef struct {
    fsmc_real_t z_hat;      /* m */
    fsmc_real_t w_hat;      /* m/s */
    fsmc_real_t innovation; /* m, y - z_prior on fresh samples (levant: -(z0 - y)), else NaN */
    fsmc_real_t nis;        /* normalised innovation squared on fresh samples, else NaN */
    fsmc_real_t x2;         /* m/s^2, acceleration (kalman) or bias (model) */
    fsmc_real_t w_std;      /* m/s, sqrt(p11) */
} fsmc_est_out_t;

/* Q_CA(T, q) = (q T^5/20, q T^4/8, q T^3/6, q T^3/3, q T^2/2, q T). */
void fsmc_est_ca_noise(fsmc_real_t dt, fsmc_real_t q, fsmc_real_t out[6]);

fsmc_status_t fsmc_est_init(fsmc_est_t *obj, const fsmc_est_cfg_t *cfg);
void fsmc_est_reset(fsmc_est_t *obj);
/* fresh: 0 or 1; u [N]; out receives the estimates. Returns FSMC_OK (FSMC_ERR_NULL on NULL).
 * Non-finite values (docs/architecture.md, "Non-finite values"), each returning
 * FSMC_ERR_NONFINITE with the safe output described:
 *   - not initialised (first call after init/reset, or after an overflow) and y non-finite:
 *     z_hat = w_hat = NaN and every signal NaN, nothing changes (it initialises at the first
 *     call with a finite y, fresh or not);
 *   - fresh but y non-finite: the sample is dropped (the period is a prediction only);
 *   - FSMC_EST_MODEL with u non-finite: u is taken as 0;
 *   - the update leaves z_hat or w_hat non-finite (overflow): they are returned and the
 *     estimator re-initialises at its next call with a finite y. */
fsmc_status_t fsmc_est_step(fsmc_est_t *obj, fsmc_real_t y, int32_t fresh, fsmc_real_t u,
                            fsmc_est_out_t *out);

#ifdef __cplusplus
}
#endif

#endif /* FSMC_ESTIMATORS_H */
