/*
 * fsmc/pid.h - PID depth baseline with conditional-integration anti-windup
 * (docs/architecture.md, "Controllers").
 *
 *   e     = z_d - z,  e_dot = zd_dot - w                          [m, m/s]
 *   u_raw = kp e + ki I + kd e_dot                                 [N]
 *   I    += e dt (forward Euler, after u_raw is formed) unless u_raw > u_limit and e > 0, or
 *           u_raw < -u_limit and e < 0 (saturated and the error drives further out)
 *   u     = clamp(u_raw, -u_limit, u_limit)
 * (Same operations as fuzzysmc.control.PID.)
 */
#ifndef FSMC_PID_H
#define FSMC_PID_H

#include "fsmc/ctrl.h"
#include "fsmc/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    fsmc_real_t kp;      /* N/m (>= 0) */
    fsmc_real_t ki;      /* N/(m s) (>= 0) */
    fsmc_real_t kd;      /* N s/m (>= 0) */
    fsmc_real_t u_limit; /* N, output clamp (> 0, may be +Inf) */
    fsmc_real_t dt;      /* s, control period used by the integrator (> 0) */
} fsmc_pid_cfg_t;

typedef struct {
    fsmc_pid_cfg_t cfg;
    fsmc_real_t integral; /* m s, I */
} fsmc_pid_t;

fsmc_status_t fsmc_pid_init(fsmc_pid_t *obj, const fsmc_pid_cfg_t *cfg);
void fsmc_pid_reset(fsmc_pid_t *obj);

/* One step (fsmc/ctrl.h): out->u the command [N], out->integral the integrator I after its
 * update [m s], every other signal NaN (the PID has no surface), out->nonfinite = 0. A non-finite
 * input or u_raw rejects the step (docs/architecture.md, "Non-finite values"): out->u = 0, every
 * other signal NaN, out->nonfinite = 1, state unchanged, FSMC_ERR_NONFINITE. */
fsmc_status_t fsmc_pid_step(fsmc_pid_t *obj, const fsmc_ctrl_in_t *in, fsmc_ctrl_out_t *out);

#ifdef __cplusplus
}
#endif

#endif /* FSMC_PID_H */
