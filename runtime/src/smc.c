/*
 * Sliding mode controller with optional fuzzy tuners (paper Eqs. 2, 6, 9, 12; Tables 1-2;
 * Section 4). The expressions follow docs/architecture.md "Controllers" term by term and left to
 * right, which is the order the Python reference evaluates them in.
 */
#include "fsmc/smc.h"

static fsmc_status_t fsmc_smc_check_fis_(const fsmc_fis_t *fis, int32_t n_inputs)
{
    if (fis == 0) {
        return FSMC_OK;
    }
    if (fsmc_fis_check(fis) != FSMC_OK || fis->n_inputs != n_inputs) {
        return FSMC_ERR_CONFIG;
    }
    return FSMC_OK;
}

fsmc_status_t fsmc_smc_init(fsmc_smc_t *obj, const fsmc_smc_cfg_t *cfg)
{
    if (obj == 0 || cfg == 0) {
        return FSMC_ERR_NULL;
    }
    if (!(cfg->sigma == FSMC_R(1.0) || cfg->sigma == FSMC_R(-1.0))) {
        return FSMC_ERR_CONFIG;
    }
    if (!isfinite(cfg->lam0) || !(cfg->lam0 > FSMC_R(0.0)) || !isfinite(cfg->phi) ||
        !(cfg->phi > FSMC_R(0.0)) || !isfinite(cfg->k0) || !(cfg->k0 >= FSMC_R(0.0)) ||
        !isfinite(cfg->m_hat) || !(cfg->m_hat > FSMC_R(0.0)) || !isfinite(cfg->c_hat) ||
        !(cfg->c_hat >= FSMC_R(0.0)) || !isfinite(cfg->d_hat)) {
        return FSMC_ERR_CONFIG;
    }
    if (cfg->switching != FSMC_SW_SAT && cfg->switching != FSMC_SW_SIGN &&
        cfg->switching != FSMC_SW_TANH) {
        return FSMC_ERR_CONFIG;
    }
    if (cfg->gating != FSMC_GATE_CURRENT && cfg->gating != FSMC_GATE_INITIAL &&
        cfg->gating != FSMC_GATE_ALWAYS) {
        return FSMC_ERR_CONFIG;
    }
    if (fsmc_smc_check_fis_(cfg->slope, 2) != FSMC_OK ||
        fsmc_smc_check_fis_(cfg->intercept, 2) != FSMC_OK ||
        fsmc_smc_check_fis_(cfg->gain, 1) != FSMC_OK) {
        return FSMC_ERR_CONFIG;
    }
    obj->cfg = *cfg;
    obj->neg_sigma = -cfg->sigma;
    obj->share_inputs = fsmc_fis_same_inputs(cfg->slope, cfg->intercept);
    fsmc_smc_reset(obj);
    return FSMC_OK;
}

void fsmc_smc_reset(fsmc_smc_t *obj)
{
    if (obj != 0) {
        obj->started = 0;
        obj->gate_latched = 0;
    }
}

static fsmc_status_t fsmc_smc_nonfinite_(fsmc_smc_out_t *out)
{
    const fsmc_real_t nan = (fsmc_real_t)NAN;
    out->u = FSMC_R(0.0);
    out->u_eq = FSMC_R(0.0);
    out->u_sw = FSMC_R(0.0);
    out->s = nan;
    out->s_nom = nan;
    out->lam = nan;
    out->gamma = nan;
    out->k = nan;
    return FSMC_ERR_NONFINITE;
}

fsmc_status_t fsmc_smc_step(fsmc_smc_t *obj, fsmc_real_t t, fsmc_real_t z, fsmc_real_t w,
                            fsmc_real_t z_d, fsmc_real_t zd_dot, fsmc_real_t zd_ddot,
                            fsmc_smc_out_t *out)
{
    const fsmc_smc_cfg_t *cfg;
    fsmc_fis_mu_t mu; /* memberships of (e, e_dot) */
    fsmc_real_t x[2];
    fsmc_real_t e, e_dot, lam, gamma, s, s_nom, k, u_eq, u_sw, u;
    int32_t quadrant; /* e * e_dot > 0: first or third quadrant of the phase plane */

    if (obj == 0 || out == 0) {
        return FSMC_ERR_NULL;
    }
    if (!(isfinite(t) && isfinite(z) && isfinite(w) && isfinite(z_d) && isfinite(zd_dot) &&
          isfinite(zd_ddot))) {
        return fsmc_smc_nonfinite_(out);
    }
    cfg = &obj->cfg;

    e = cfg->sigma * (z - z_d);         /* m */
    e_dot = cfg->sigma * (w - zd_dot);  /* m/s */
    x[0] = e;
    x[1] = e_dot;
    quadrant = (e * e_dot > FSMC_R(0.0)) ? 1 : 0;

    lam = cfg->lam0; /* 1/s, Table 1 */
    if (cfg->slope != 0) {
        (void)fsmc_fis_fuzzify(cfg->slope, x, &mu); /* x is finite here */
        lam = fsmc_fis_infer(cfg->slope, &mu);
    }

    gamma = FSMC_R(0.0); /* m/s, Table 2, Eq. 9 */
    if (cfg->intercept != 0) {
        int32_t gate;
        if (cfg->gating == FSMC_GATE_ALWAYS) {
            gate = 1;
        } else if (cfg->gating == FSMC_GATE_INITIAL) {
            gate = obj->started ? obj->gate_latched : quadrant;
        } else {
            gate = quadrant;
        }
        if (gate) {
            if (!obj->share_inputs) {
                (void)fsmc_fis_fuzzify(cfg->intercept, x, &mu);
            }
            gamma = fsmc_fis_infer(cfg->intercept, &mu);
        }
    }

    s = fsmc_surface_eval(lam, gamma, e, e_dot);         /* m/s, Eqs. 2, 9 */
    s_nom = e_dot + cfg->lam0 * e;                       /* m/s */
    k = (cfg->gain != 0) ? fsmc_fis_eval(cfg->gain, &s) : cfg->k0; /* N, Section 4 */

    /* N, equivalent control of Eq. (12) with the model estimates */
    u_eq = cfg->c_hat * w * FSMC_FABS(w) + cfg->d_hat +
           cfg->m_hat * (zd_ddot - cfg->sigma * lam * e_dot);
    /* N, switching term, Eqs. (6), (10) */
    u_sw = obj->neg_sigma * k * fsmc_surface_switch(cfg->switching, s / cfg->phi);
    u = u_eq + u_sw;

    if (!isfinite(u)) {
        return fsmc_smc_nonfinite_(out);
    }
    if (!obj->started) {
        obj->started = 1;
        obj->gate_latched = quadrant;
    }
    out->u = u;
    out->s = s;
    out->s_nom = s_nom;
    out->lam = lam;
    out->gamma = gamma;
    out->k = k;
    out->u_eq = u_eq;
    out->u_sw = u_sw;
    return FSMC_OK;
}
