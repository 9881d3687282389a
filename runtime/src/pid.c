/* PID depth baseline with conditional-integration anti-windup (docs/architecture.md). */
#include "fsmc/pid.h"

#include "ctrl_common.h"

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

fsmc_status_t fsmc_pid_step(fsmc_pid_t *obj, const fsmc_ctrl_in_t *in, fsmc_ctrl_out_t *out)
{
    const fsmc_pid_cfg_t *cfg;
    fsmc_real_t e, e_dot, u_raw, lim;
    if (obj == 0 || in == 0 || out == 0) {
        return FSMC_ERR_NULL;
    }
    if (fsmc_ctrl_in_bad_(in)) {
        return fsmc_ctrl_reject_(out, 0);
    }
    cfg = &obj->cfg;
    lim = cfg->u_limit;
    e = in->z_d - in->z;        /* m */
    e_dot = in->zd_dot - in->w; /* m/s */
    u_raw = cfg->kp * e + cfg->ki * obj->integral + cfg->kd * e_dot; /* N */
    if (!isfinite(u_raw)) {
        return fsmc_ctrl_reject_(out, 0);
    }
    /* conditional integration: frozen while saturated and the error drives further out */
    if (!((u_raw > lim && e > FSMC_R(0.0)) || (u_raw < -lim && e < FSMC_R(0.0)))) {
        obj->integral = obj->integral + e * cfg->dt;
    }
    fsmc_ctrl_clear_(out);
    out->u = (u_raw < -lim) ? -lim : ((u_raw > lim) ? lim : u_raw); /* clip(u_raw, -lim, lim) */
    out->integral = obj->integral; /* m s, after the update */
    return FSMC_OK;
}
