/*
 * Sliding mode controller with optional fuzzy tuners (paper Eqs. 2, 6, 9, 12; Tables 1-2;
 * Section 4). The expressions follow docs/architecture.md "Controllers" term by term and left to
 * right, which is the order the Python reference evaluates them in.
 */
#include "fsmc/smc.h"

#include "ctrl_common.h"
#include "fis_kernels.h" /* inlined, specialised inference: the tuners' input counts are fixed */

/* Steps 3-5 of a 2-input tuner (slope, intercept), one specialised copy per conjunction. */
static inline fsmc_real_t fsmc_smc_infer2_(const fsmc_fis_t *fis, const fsmc_fis_mu_t *mu)
{
    return (fis->conjunction == FSMC_CONJ_PRODUCT) ? fsmc_infer_(fis, 2, 1, mu)
                                                   : fsmc_infer_(fis, 2, 0, mu);
}

/*
 * Slope and intercept tuners with identical inputs and antecedents (the paper's Tables 1 and 2),
 * both weighted averages: one pass computes each rule strength once for both sums. The operations
 * are exactly those of two separate fsmc_infer_ calls (the two denominators are the same sum of
 * the same strengths, bit for bit); rules of strength 0 are skipped as in fsmc_infer_.
 */
static inline void fsmc_smc_pair_(const fsmc_fis_t *a, const fsmc_fis_t *b, int32_t product,
                                  const fsmc_fis_mu_t *mu, fsmc_real_t *ya, fsmc_real_t *yb)
{
    fsmc_real_t num_a = FSMC_R(0.0);
    fsmc_real_t num_b = FSMC_R(0.0);
    fsmc_real_t den = FSMC_R(0.0);
    const int32_t n_rules = a->n_rules;
    int32_t r;
    for (r = 0; r < n_rules; ++r) { /* sums in rule order (Eq. 8) */
        const fsmc_real_t w = fsmc_strength_(a->rules[r], 2, product, mu);
        if (w != FSMC_R(0.0)) {
            num_a = num_a + w * a->singletons[a->rule_out[r]];
            num_b = num_b + w * b->singletons[b->rule_out[r]];
            den = den + w;
        }
    }
    if (den == FSMC_R(0.0)) {
        *ya = a->default_value; /* no rule fired */
        *yb = b->default_value;
    } else {
        *ya = num_a / den;
        *yb = num_b / den;
    }
}

static inline void fsmc_smc_infer2_pair_(const fsmc_fis_t *a, const fsmc_fis_t *b,
                                         const fsmc_fis_mu_t *mu, fsmc_real_t *ya,
                                         fsmc_real_t *yb)
{
    if (a->conjunction == FSMC_CONJ_PRODUCT) {
        fsmc_smc_pair_(a, b, 1, mu, ya, yb);
    } else {
        fsmc_smc_pair_(a, b, 0, mu, ya, yb);
    }
}

/* 1 if fsmc_smc_pair_ may evaluate slope and intercept together (see there). */
static int32_t fsmc_smc_share_rules_(const fsmc_fis_t *a, const fsmc_fis_t *b)
{
    int32_t r;
    if (!fsmc_fis_same_inputs(a, b) || a->n_rules != b->n_rules ||
        a->conjunction != b->conjunction || a->defuzzifier != FSMC_DEFUZZ_WEIGHTED_AVERAGE ||
        b->defuzzifier != FSMC_DEFUZZ_WEIGHTED_AVERAGE) {
        return 0;
    }
    for (r = 0; r < a->n_rules; ++r) {
        if (a->rules[r][0] != b->rules[r][0] || a->rules[r][1] != b->rules[r][1]) {
            return 0;
        }
    }
    return 1;
}

/* The gain tuner (1 input): fsmc_fis_eval(fis, &s), NaN when s is NaN. */
static inline fsmc_real_t fsmc_smc_gain_(const fsmc_fis_t *fis, fsmc_real_t s)
{
    fsmc_fis_mu_t mu;
    if (!fsmc_fuzzify_(fis, 1, &s, &mu)) {
        return (fsmc_real_t)NAN;
    }
    return fsmc_infer_(fis, 1, 0, &mu); /* one antecedent: the conjunction is moot */
}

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
    if (!isfinite(cfg->lam) || !(cfg->lam > FSMC_R(0.0)) || !isfinite(cfg->phi) ||
        !(cfg->phi > FSMC_R(0.0)) || !isfinite(cfg->k) || !(cfg->k >= FSMC_R(0.0)) ||
        fsmc_model_check(&cfg->model) != FSMC_OK) {
        return FSMC_ERR_CONFIG;
    }
    if (isnan(cfg->bias_rate) || cfg->bias_rate < FSMC_R(0.0) || !isfinite(cfg->bias_rate)) {
        return FSMC_ERR_CONFIG;
    }
    if (cfg->bias_rate > FSMC_R(0.0) &&
        (!isfinite(cfg->dt) || !(cfg->dt > FSMC_R(0.0)) || !isfinite(cfg->bias_init) ||
         isnan(cfg->bias_min) || isnan(cfg->bias_max) || !(cfg->bias_min <= cfg->bias_init) ||
         !(cfg->bias_init <= cfg->bias_max))) {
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
    obj->share_rules = fsmc_smc_share_rules_(cfg->slope, cfg->intercept);
    obj->bias_gain = (cfg->bias_rate > FSMC_R(0.0)) ? cfg->bias_rate * cfg->dt : FSMC_R(0.0);
    fsmc_smc_reset(obj);
    return FSMC_OK;
}

void fsmc_smc_reset(fsmc_smc_t *obj)
{
    if (obj != 0) {
        obj->started = 0;
        obj->gate_latched = 0;
        obj->bias = (obj->cfg.bias_rate > FSMC_R(0.0)) ? obj->cfg.bias_init : FSMC_R(0.0);
    }
}

fsmc_status_t fsmc_smc_step(fsmc_smc_t *obj, const fsmc_ctrl_in_t *in, fsmc_ctrl_out_t *out)
{
    const fsmc_smc_cfg_t *cfg;
    fsmc_fis_mu_t mu; /* memberships of (e, e_dot) */
    fsmc_real_t x[2];
    fsmc_real_t w, zd_ddot, e, e_dot, lam, gamma, s, s_nom, k, u_eq, u_sw, u;
    int32_t quadrant; /* e * e_dot > 0: first or third quadrant of the phase plane */
    int32_t gate;

    if (obj == 0 || in == 0 || out == 0) {
        return FSMC_ERR_NULL;
    }
    if (fsmc_ctrl_in_bad_(in)) {
        return fsmc_ctrl_reject_(out, 1);
    }
    cfg = &obj->cfg;
    w = in->w;
    zd_ddot = in->zd_ddot;

    e = cfg->sigma * (in->z - in->z_d);  /* m */
    e_dot = cfg->sigma * (w - in->zd_dot); /* m/s */
    x[0] = e;
    x[1] = e_dot;
    quadrant = (e * e_dot > FSMC_R(0.0)) ? 1 : 0;

    gate = 0; /* intercept tuner on for this step */
    if (cfg->intercept != 0) {
        if (cfg->gating == FSMC_GATE_ALWAYS) {
            gate = 1;
        } else if (cfg->gating == FSMC_GATE_INITIAL) {
            gate = obj->started ? obj->gate_latched : quadrant;
        } else {
            gate = quadrant;
        }
    }

    lam = cfg->lam;     /* 1/s, Table 1 */
    gamma = FSMC_R(0.0); /* m/s, Table 2, Eq. 9 */
    if (cfg->slope != 0) {
        (void)fsmc_fuzzify_(cfg->slope, 2, x, &mu); /* x is finite here */
        if (gate && obj->share_rules) {
            fsmc_smc_infer2_pair_(cfg->slope, cfg->intercept, &mu, &lam, &gamma);
            gate = 0; /* gamma done */
        } else {
            lam = fsmc_smc_infer2_(cfg->slope, &mu);
        }
    }
    if (gate) {
        if (!obj->share_inputs) {
            (void)fsmc_fuzzify_(cfg->intercept, 2, x, &mu);
        }
        gamma = fsmc_smc_infer2_(cfg->intercept, &mu);
    }

    s = fsmc_surface_eval(lam, gamma, e, e_dot);         /* m/s, Eqs. 2, 9 */
    s_nom = e_dot + cfg->lam * e;                       /* m/s */
    k = (cfg->gain != 0) ? fsmc_smc_gain_(cfg->gain, s) : cfg->k; /* N, Section 4 */

    /* N, equivalent control of Eq. (12) with the model estimates */
    u_eq = fsmc_model_force(&cfg->model, w) + cfg->model.d_hat +
           cfg->model.m_hat * (zd_ddot - cfg->sigma * lam * e_dot);
    if (cfg->bias_rate > FSMC_R(0.0)) {
        u_eq = u_eq + obj->bias; /* N, offset removal's bias estimate, fed forward */
    }
    /* N, switching term, Eqs. (6), (10) */
    u_sw = obj->neg_sigma * k * fsmc_surface_switch(cfg->switching, s / cfg->phi);
    u = u_eq + u_sw;

    if (!isfinite(u)) {
        return fsmc_ctrl_reject_(out, 1);
    }
    if (!obj->started) {
        obj->started = 1;
        obj->gate_latched = quadrant;
    }
    if (cfg->bias_rate > FSMC_R(0.0) && FSMC_FABS(s) < cfg->phi) {
        /* conditional integrator inside the boundary layer, clamped (no wind-up) */
        fsmc_real_t b = obj->bias - cfg->sigma * obj->bias_gain * s;
        b = (b >= cfg->bias_min) ? b : cfg->bias_min;
        b = (b <= cfg->bias_max) ? b : cfg->bias_max;
        obj->bias = b;
    }
    out->u = u;
    out->s = s;
    out->s_nom = s_nom;
    out->lam = lam;
    out->gamma = gamma;
    out->k = k;
    out->u_eq = u_eq;
    out->u_sw = u_sw;
    out->v = out->integral = out->w_d = out->u_ff = (fsmc_real_t)NAN; /* not in this law */
    out->nonfinite = FSMC_R(0.0);
    return FSMC_OK;
}
