/*
 * fsmc/surface.h - sliding surface and switching functions (paper Eqs. 2, 6, 9).
 *
 *   s = e_dot + lam * e + gamma        (Eq. 2 with the intercept of Eq. 9)
 *   sw(x), x = s / phi:
 *     sat : clamp(x, -1, 1)            (Eq. 6 corrected: linear inside the boundary layer)
 *     sign: -1, 0, +1
 *     tanh: tanh(x)
 */
#ifndef FSMC_SURFACE_H
#define FSMC_SURFACE_H

#include "fsmc/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { FSMC_SW_SAT = 0, FSMC_SW_SIGN = 1, FSMC_SW_TANH = 2 } fsmc_switch_t;

/* s = (e_dot + lam*e) + gamma, in m/s when e is in m and lam in 1/s. */
static inline fsmc_real_t fsmc_surface_eval(fsmc_real_t lam, fsmc_real_t gamma, fsmc_real_t e,
                                            fsmc_real_t e_dot)
{
    return e_dot + lam * e + gamma;
}

/* Switching function of x = s/phi (dimensionless); unknown kinds behave as sat. */
static inline fsmc_real_t fsmc_surface_switch(int32_t kind, fsmc_real_t x)
{
    if (kind == FSMC_SW_SIGN) {
        return (x > FSMC_R(0.0)) ? FSMC_R(1.0) : ((x < FSMC_R(0.0)) ? FSMC_R(-1.0) : FSMC_R(0.0));
    }
    if (kind == FSMC_SW_TANH) {
        return FSMC_TANH(x);
    }
    return (x < FSMC_R(-1.0)) ? FSMC_R(-1.0) : ((x > FSMC_R(1.0)) ? FSMC_R(1.0) : x);
}

#ifdef __cplusplus
}
#endif

#endif /* FSMC_SURFACE_H */
