/* PID depth baseline with conditional-integration anti-windup (docs/architecture.md). */
#include "fsmc/pid.h"

fsmc_status_t fsmc_pid_init(fsmc_pid_t *obj, const fsmc_pid_cfg_t *cfg)
{
    if (obj == 0 || cfg == 0) {
        return FSMC_ERR_NULL;
    }
    if (!isfinite(cfg->kp) || !isfinite(cfg->ki) || !isfinite(cfg->kd) || cfg->kp < FSMC_R(0.0) ||
        cfg->ki < FSMC_R(0.0) || cfg->kd < FSMC_R(0.0) ||
        !(cfg->u_limit > FSMC_R(0.0)) || !isfinite(cfg->dt) || !(cfg->dt > FSMC_R(0.0))) {
        return FSMC_ERR_CONFIG;
    }
    obj->cfg = *cfg;
    fsmc_pid_reset(obj);
    return FSMC_OK;
}

void fsmc_pid_reset(fsmc_pid_t *obj)
{
    if (obj != 0) {
        obj->integral = FSMC_R(0.0);
    }
}

fsmc_status_t fsmc_pid_step(fsmc_pid_t *obj, fsmc_real_t t, fsmc_real_t z, fsmc_real_t w,
                            fsmc_real_t z_d, fsmc_real_t zd_dot, fsmc_real_t zd_ddot,
                            fsmc_real_t *u)
{
    const fsmc_pid_cfg_t *cfg;
    fsmc_real_t e, e_dot, u_raw, lim;
    if (obj == 0 || u == 0) {
        return FSMC_ERR_NULL;
    }
    if (!(isfinite(t) && isfinite(z) && isfinite(w) && isfinite(z_d) && isfinite(zd_dot) &&
          isfinite(zd_ddot))) {
        *u = FSMC_R(0.0);
        return FSMC_ERR_NONFINITE;
    }
    cfg = &obj->cfg;
    lim = cfg->u_limit;
    e = z_d - z;          /* m */
    e_dot = zd_dot - w;   /* m/s */
    u_raw = cfg->kp * e + cfg->ki * obj->integral + cfg->kd * e_dot; /* N */
    if (!isfinite(u_raw)) {
        *u = FSMC_R(0.0);
        return FSMC_ERR_NONFINITE;
    }
    /* conditional integration: frozen while saturated and the error drives further out */
    if (!((u_raw > lim && e > FSMC_R(0.0)) || (u_raw < -lim && e < FSMC_R(0.0)))) {
        obj->integral = obj->integral + e * cfg->dt;
    }
    *u = (u_raw < -lim) ? -lim : ((u_raw > lim) ? lim : u_raw); /* clip(u_raw, -lim, lim) */
    return FSMC_OK;
}
