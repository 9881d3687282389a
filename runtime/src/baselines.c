/* Baseline depth controllers (docs/architecture.md "Realism extensions", "Baseline controllers").
 * Every expression is evaluated left to right as in fuzzysmc.control.baselines. */
#include "fsmc/baselines.h"
#include "fsmc/surface.h"

#include "ctrl_common.h"

/* numpy.sign: -1, 0, +1, NaN for NaN */
static fsmc_real_t fsmc_bl_sign_(fsmc_real_t x)
{
    if (x > FSMC_R(0.0)) {
        return FSMC_R(1.0);
    }
    if (x < FSMC_R(0.0)) {
        return FSMC_R(-1.0);
    }
    return (x == FSMC_R(0.0)) ? FSMC_R(0.0) : x;
}

static int fsmc_bl_pos_(fsmc_real_t x) { return isfinite(x) && x > FSMC_R(0.0); }

static int fsmc_bl_sigma_ok_(fsmc_real_t s) { return s == FSMC_R(1.0) || s == FSMC_R(-1.0); }

/* ---------------------------------------------------------------- super-twisting */

fsmc_status_t fsmc_stsmc_init(fsmc_stsmc_t *obj, const fsmc_stsmc_cfg_t *cfg)
{
    if (obj == 0 || cfg == 0) {
        return FSMC_ERR_NULL;
    }
    if (!fsmc_bl_sigma_ok_(cfg->sigma) || !fsmc_bl_pos_(cfg->lam) || !fsmc_bl_pos_(cfg->k1) ||
        !fsmc_bl_pos_(cfg->k2) || !fsmc_bl_pos_(cfg->dt) ||
        fsmc_model_check(&cfg->model) != FSMC_OK) {
        return FSMC_ERR_CONFIG;
    }
    obj->cfg = *cfg;
    fsmc_stsmc_reset(obj);
    return FSMC_OK;
}

void fsmc_stsmc_reset(fsmc_stsmc_t *obj)
{
    if (obj != 0) {
        obj->v = FSMC_R(0.0);
    }
}

fsmc_status_t fsmc_stsmc_step(fsmc_stsmc_t *obj, const fsmc_ctrl_in_t *in, fsmc_ctrl_out_t *out)
{
    const fsmc_stsmc_cfg_t *g;
    fsmc_real_t w, sg, e, e_dot, lam, s, u_eq, sgn, v, u_sw, u;
    if (obj == 0 || in == 0 || out == 0) {
        return FSMC_ERR_NULL;
    }
    if (fsmc_ctrl_in_bad_(in)) {
        return fsmc_ctrl_reject_(out, 1);
    }
    g = &obj->cfg;
    w = in->w;
    sg = g->sigma;
    e = sg * (in->z - in->z_d);
    e_dot = sg * (w - in->zd_dot);
    lam = g->lam;
    s = e_dot + lam * e;
    u_eq = fsmc_model_force(&g->model, w) + g->model.d_hat +
           g->model.m_hat * (in->zd_ddot - sg * lam * e_dot);
    sgn = fsmc_bl_sign_(s);
    v = obj->v;
    u_sw = -sg * ((g->k1 * FSMC_SQRT(FSMC_FABS(s))) * sgn + v);
    u = u_eq + u_sw;
    if (!isfinite(u)) {
        return fsmc_ctrl_reject_(out, 1);
    }
    obj->v = v + g->dt * g->k2 * sgn;
    fsmc_ctrl_clear_(out);
    out->u = u;
    out->s = s;
    out->s_nom = s;
    out->lam = lam;
    out->gamma = FSMC_R(0.0);
    out->k = g->k1;
    out->u_eq = u_eq;
    out->u_sw = u_sw;
    out->v = v;
    return FSMC_OK;
}

/* ---------------------------------------------------------------- integral SMC */

fsmc_status_t fsmc_ismc_init(fsmc_ismc_t *obj, const fsmc_ismc_cfg_t *cfg)
{
    if (obj == 0 || cfg == 0) {
        return FSMC_ERR_NULL;
    }
    if (!fsmc_bl_sigma_ok_(cfg->sigma) || !fsmc_bl_pos_(cfg->lam) || !fsmc_bl_pos_(cfg->k) ||
        !fsmc_bl_pos_(cfg->phi) || !fsmc_bl_pos_(cfg->dt) ||
        fsmc_model_check(&cfg->model) != FSMC_OK || cfg->switching < FSMC_SW_SAT ||
        cfg->switching > FSMC_SW_TANH ||
        (cfg->initial != FSMC_ISMC_ZERO_SURFACE && cfg->initial != FSMC_ISMC_ZERO)) {
        return FSMC_ERR_CONFIG;
    }
    obj->cfg = *cfg;
    fsmc_ismc_reset(obj);
    return FSMC_OK;
}

void fsmc_ismc_reset(fsmc_ismc_t *obj)
{
    if (obj != 0) {
        obj->started = 0;
        obj->integral = FSMC_R(0.0);
    }
}

fsmc_status_t fsmc_ismc_step(fsmc_ismc_t *obj, const fsmc_ctrl_in_t *in, fsmc_ctrl_out_t *out)
{
    const fsmc_ismc_cfg_t *g;
    fsmc_real_t w, sg, lam, lam2, e, e_dot, i_k, gamma, s, u_eq, u_sw, u;
    if (obj == 0 || in == 0 || out == 0) {
        return FSMC_ERR_NULL;
    }
    if (fsmc_ctrl_in_bad_(in)) {
        return fsmc_ctrl_reject_(out, 1);
    }
    g = &obj->cfg;
    w = in->w;
    sg = g->sigma;
    lam = g->lam;
    lam2 = lam * lam;
    e = sg * (in->z - in->z_d);
    e_dot = sg * (w - in->zd_dot);
    if (obj->started) {
        i_k = obj->integral;
    } else { /* initialised at the first accepted step */
        i_k = (g->initial == FSMC_ISMC_ZERO_SURFACE) ? -(e_dot + FSMC_R(2.0) * lam * e) / lam2
                                                     : FSMC_R(0.0);
    }
    gamma = lam2 * i_k;
    s = e_dot + FSMC_R(2.0) * lam * e + gamma;
    u_eq = fsmc_model_force(&g->model, w) + g->model.d_hat +
           g->model.m_hat * (in->zd_ddot - sg * (FSMC_R(2.0) * lam * e_dot + lam2 * e));
    u_sw = -sg * g->k * fsmc_surface_switch(g->switching, s / g->phi);
    u = u_eq + u_sw;
    if (!isfinite(u)) {
        return fsmc_ctrl_reject_(out, 1);
    }
    obj->started = 1;
    obj->integral = i_k + g->dt * e;
    fsmc_ctrl_clear_(out);
    out->u = u;
    out->s = s;
    out->s_nom = e_dot + lam * e;
    out->lam = lam;
    out->gamma = gamma;
    out->k = g->k;
    out->u_eq = u_eq;
    out->u_sw = u_sw;
    out->integral = i_k;
    return FSMC_OK;
}

/* ---------------------------------------------------------------- cascaded depth hold */

fsmc_status_t fsmc_cascade_init(fsmc_cascade_t *obj, const fsmc_cascade_cfg_t *cfg)
{
    if (obj == 0 || cfg == 0) {
        return FSMC_ERR_NULL;
    }
    if (!fsmc_bl_pos_(cfg->kp_depth) || !fsmc_bl_pos_(cfg->kp_rate) ||
        !isfinite(cfg->ki_rate) || cfg->ki_rate < FSMC_R(0.0) || !fsmc_bl_pos_(cfg->rate_max) ||
        !(cfg->u_limit > FSMC_R(0.0)) || !fsmc_bl_pos_(cfg->lam) || !fsmc_bl_pos_(cfg->dt) ||
        fsmc_model_check(&cfg->model) != FSMC_OK) {
        return FSMC_ERR_CONFIG;
    }
    obj->cfg = *cfg;
    fsmc_cascade_reset(obj);
    return FSMC_OK;
}

void fsmc_cascade_reset(fsmc_cascade_t *obj)
{
    if (obj != 0) {
        obj->integral = FSMC_R(0.0);
    }
}

fsmc_status_t fsmc_cascade_step(fsmc_cascade_t *obj, const fsmc_ctrl_in_t *in,
                                fsmc_ctrl_out_t *out)
{
    const fsmc_cascade_cfg_t *g;
    fsmc_real_t w, zd_dot, e_p, w_d, e_w, u_ff, i_k, u_raw, lim, e_dot;
    int wind;
    if (obj == 0 || in == 0 || out == 0) {
        return FSMC_ERR_NULL;
    }
    if (fsmc_ctrl_in_bad_(in)) {
        return fsmc_ctrl_reject_(out, 0);
    }
    g = &obj->cfg;
    w = in->w;
    zd_dot = in->zd_dot;
    lim = g->u_limit;
    e_p = in->z_d - in->z;
    w_d = g->kp_depth * e_p + zd_dot;
    w_d = (w_d < -g->rate_max) ? -g->rate_max : w_d; /* min(max(x, -r), r) */
    w_d = (w_d > g->rate_max) ? g->rate_max : w_d;
    e_w = w_d - w;
    u_ff = g->feedforward ? fsmc_model_force(&g->model, w_d) + g->model.d_hat +
                                g->model.m_hat * in->zd_ddot
                          : FSMC_R(0.0);
    i_k = obj->integral;
    u_raw = g->kp_rate * e_w + g->ki_rate * i_k + u_ff;
    if (!isfinite(u_raw)) {
        return fsmc_ctrl_reject_(out, 0);
    }
    wind = (u_raw > lim && e_w > FSMC_R(0.0)) || (u_raw < -lim && e_w < FSMC_R(0.0));
    if (!wind) {
        obj->integral = i_k + e_w * g->dt;
    }
    fsmc_ctrl_clear_(out);
    out->u = (u_raw < -lim) ? -lim : ((u_raw > lim) ? lim : u_raw);
    e_dot = w - zd_dot;
    out->s = e_dot - g->kp_depth * e_p;
    out->s_nom = e_dot - g->lam * e_p;
    out->w_d = w_d;
    out->integral = i_k;
    out->u_ff = u_ff;
    return FSMC_OK;
}
