/*
 * fsmc/nominal.h - the nominal heave model a controller (and the model EKF) believes in: the one
 * declaration of m_hat, c_hat, d_hat, d_l_hat and net_weight_hat, nested as `model` in every
 * configuration that uses them (fsmc_smc_cfg_t, fsmc_stsmc_cfg_t, fsmc_ismc_cfg_t,
 * fsmc_cascade_cfg_t, fsmc_est_cfg_t), with its one check and its one force.
 *
 * The model says the hull needs F(w) = c_hat w|w| + d_l_hat w - net_weight_hat [N] at heave
 * speed w [m/s] (positive down), and the command of the controllers' equivalent control is
 * F(w) + d_hat + m_hat a_d [N] for a wanted acceleration a_d [m/s^2].
 */
#ifndef FSMC_NOMINAL_H
#define FSMC_NOMINAL_H

#include "fsmc/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    fsmc_real_t m_hat;          /* kg, model mass incl. added mass (> 0) */
    fsmc_real_t c_hat;          /* kg/m, model quadratic damping (>= 0) */
    fsmc_real_t d_hat;          /* N, model constant disturbance (finite) */
    fsmc_real_t d_l_hat;        /* N s/m, model linear damping (>= 0; 0 = none) */
    fsmc_real_t net_weight_hat; /* N, model net weight W - B (finite, positive sinks; 0 = none) */
} fsmc_model_t;

/* FSMC_OK when every value is finite, m_hat > 0, c_hat >= 0 and d_l_hat >= 0 (the scenario's
 * own bounds of [controller.nominal]); FSMC_ERR_NULL for NULL; else FSMC_ERR_CONFIG. */
fsmc_status_t fsmc_model_check(const fsmc_model_t *model);

/* The force the nominal model says the hull needs at heave speed w [N]: c_hat w|w|, then
 * + d_l_hat w and - net_weight_hat when those are non-zero (skipped when 0, so the paper's
 * c_hat w|w| is unchanged bit for bit). Every controller's u_eq and the model EKF use it. */
fsmc_real_t fsmc_model_force(const fsmc_model_t *model, fsmc_real_t w);

#ifdef __cplusplus
}
#endif

#endif /* FSMC_NOMINAL_H */
