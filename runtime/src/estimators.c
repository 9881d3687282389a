/* Depth / heave-velocity estimators (docs/architecture.md "Realism extensions", "Estimators").
 * Every expression is evaluated left to right as in fuzzysmc.estimators. */
#include "fsmc/estimators.h"
#include "fsmc/smc.h"

#ifdef FSMC_USE_FLOAT
#define FSMC_EST_POW_ powf
#else
#define FSMC_EST_POW_ pow
#endif

/* numpy.sign: -1, 0, +1, NaN for NaN */
static fsmc_real_t fsmc_est_sign_(fsmc_real_t x)
{
    if (x > FSMC_R(0.0)) {
        return FSMC_R(1.0);
    }
    if (x < FSMC_R(0.0)) {
        return FSMC_R(-1.0);
    }
    return (x == FSMC_R(0.0)) ? FSMC_R(0.0) : x;
}

static int fsmc_est_pos_(fsmc_real_t x) { return isfinite(x) && x > FSMC_R(0.0); }

void fsmc_est_ca_noise(fsmc_real_t dt, fsmc_real_t q, fsmc_real_t out[6])
{
    /* Python: q * t**5 / 20.0 etc.; t**n is pow(t, n) (t**2 = t*t, correctly rounded) */
    out[0] = q * FSMC_EST_POW_(dt, FSMC_R(5.0)) / FSMC_R(20.0);
    out[1] = q * FSMC_EST_POW_(dt, FSMC_R(4.0)) / FSMC_R(8.0);
    out[2] = q * FSMC_EST_POW_(dt, FSMC_R(3.0)) / FSMC_R(6.0);
    out[3] = q * FSMC_EST_POW_(dt, FSMC_R(3.0)) / FSMC_R(3.0);
    out[4] = q * (dt * dt) / FSMC_R(2.0);
    out[5] = q * dt;
}

fsmc_status_t fsmc_est_init(fsmc_est_t *obj, const fsmc_est_cfg_t *cfg)
{
    if (obj == 0 || cfg == 0) {
        return FSMC_ERR_NULL;
    }
    if (!fsmc_est_pos_(cfg->dt)) {
        return FSMC_ERR_CONFIG;
    }
    obj->cfg = *cfg;
    obj->c1 = obj->c0 = obj->r = obj->p11_0 = obj->p22_0 = FSMC_R(0.0);
    obj->q[0] = obj->q[1] = obj->q[2] = obj->q[3] = obj->q[4] = obj->q[5] = FSMC_R(0.0);
    switch (cfg->kind) {
    case FSMC_EST_DIFFERENCE:
        break;
    case FSMC_EST_LEVANT:
        if (!fsmc_est_pos_(cfg->lipschitz) || !fsmc_est_pos_(cfg->lambda0) ||
            !fsmc_est_pos_(cfg->lambda1)) {
            return FSMC_ERR_CONFIG;
        }
        obj->c1 = cfg->lambda1 * FSMC_SQRT(cfg->lipschitz);
        obj->c0 = cfg->lambda0 * cfg->lipschitz;
        break;
    case FSMC_EST_KALMAN:
    case FSMC_EST_MODEL:
        if (!fsmc_est_pos_(cfg->noise_std) || !fsmc_est_pos_(cfg->init_std_w) ||
            !fsmc_est_pos_(cfg->init_std_x2)) {
            return FSMC_ERR_CONFIG;
        }
        obj->r = cfg->noise_std * cfg->noise_std;
        obj->p11_0 = cfg->init_std_w * cfg->init_std_w;
        obj->p22_0 = cfg->init_std_x2 * cfg->init_std_x2;
        if (cfg->kind == FSMC_EST_KALMAN) {
            if (!fsmc_est_pos_(cfg->jerk_psd)) {
                return FSMC_ERR_CONFIG;
            }
            fsmc_est_ca_noise(cfg->dt, cfg->jerk_psd, obj->q);
        } else {
            const fsmc_real_t t = cfg->dt;
            const fsmc_real_t qa = cfg->accel_psd;
            if (!isfinite(qa) || qa < FSMC_R(0.0) || !isfinite(cfg->bias_psd) ||
                cfg->bias_psd < FSMC_R(0.0) ||
                (qa == FSMC_R(0.0) && cfg->bias_psd == FSMC_R(0.0)) ||
                fsmc_model_check(&cfg->model) != FSMC_OK) {
                return FSMC_ERR_CONFIG;
            }
            fsmc_est_ca_noise(t, cfg->bias_psd, obj->q);
            obj->q[0] = obj->q[0] + qa * FSMC_EST_POW_(t, FSMC_R(3.0)) / FSMC_R(3.0);
            obj->q[1] = obj->q[1] + qa * (t * t) / FSMC_R(2.0);
            obj->q[3] = obj->q[3] + qa * t;
        }
        break;
    default:
        return FSMC_ERR_CONFIG;
    }
    fsmc_est_reset(obj);
    return FSMC_OK;
}

void fsmc_est_reset(fsmc_est_t *obj)
{
    if (obj == 0) {
        return;
    }
    obj->first = 1;
    obj->x0 = obj->x1 = obj->x2 = obj->v = obj->a = obj->y_prev = obj->age = FSMC_R(0.0);
    obj->p00 = obj->p01 = obj->p02 = obj->p11 = obj->p12 = obj->p22 = FSMC_R(0.0);
}

/* Shared 3-state filter: covariance prediction with F = [[1 f01 f02] [0 f11 f12] [0 0 1]]. */
static void fsmc_est_predict_cov_(fsmc_est_t *o, fsmc_real_t f01, fsmc_real_t f02,
                                  fsmc_real_t f11, fsmc_real_t f12)
{
    const fsmc_real_t p00 = o->p00, p01 = o->p01, p02 = o->p02;
    const fsmc_real_t p11 = o->p11, p12 = o->p12, p22 = o->p22;
    const fsmc_real_t r00 = p00 + f01 * p01 + f02 * p02;
    const fsmc_real_t r01 = p01 + f01 * p11 + f02 * p12;
    const fsmc_real_t r02 = p02 + f01 * p12 + f02 * p22;
    const fsmc_real_t r11 = f11 * p11 + f12 * p12;
    const fsmc_real_t r12 = f11 * p12 + f12 * p22;
    o->p00 = r00 + f01 * r01 + f02 * r02 + o->q[0];
    o->p01 = f11 * r01 + f12 * r02 + o->q[1];
    o->p02 = r02 + o->q[2];
    o->p11 = f11 * r11 + f12 * r12 + o->q[3];
    o->p12 = r12 + o->q[4];
    o->p22 = p22 + o->q[5];
}

static void fsmc_est_correct_(fsmc_est_t *o, fsmc_real_t y, int32_t fresh, fsmc_est_out_t *out)
{
    const fsmc_real_t p00 = o->p00, p01 = o->p01, p02 = o->p02;
    fsmc_real_t nu, s, k0, k1, k2;
    if (!fresh) {
        out->innovation = out->nis = (fsmc_real_t)NAN;
        return;
    }
    nu = y - o->x0;
    s = p00 + o->r;
    k0 = p00 / s;
    k1 = p01 / s;
    k2 = p02 / s;
    o->x0 = o->x0 + k0 * nu;
    o->x1 = o->x1 + k1 * nu;
    o->x2 = o->x2 + k2 * nu;
    o->p00 = p00 - k0 * p00;
    o->p01 = p01 - k0 * p01;
    o->p02 = p02 - k0 * p02;
    o->p11 = o->p11 - k1 * p01;
    o->p12 = o->p12 - k1 * p02;
    o->p22 = o->p22 - k2 * p02;
    out->innovation = nu;
    out->nis = nu * nu / s;
}

/* The first-call state (initialisation from the reading y, finite). */
static void fsmc_est_init_state_(fsmc_est_t *obj, fsmc_real_t y)
{
    obj->first = 0;
    switch (obj->cfg.kind) {
    case FSMC_EST_DIFFERENCE:
        obj->y_prev = y;
        obj->x1 = FSMC_R(0.0);
        obj->age = FSMC_R(0.0);
        break;
    case FSMC_EST_LEVANT:
        obj->x0 = y;
        obj->x1 = obj->v = obj->a = FSMC_R(0.0);
        break;
    default: /* kalman, model */
        obj->x0 = y;
        obj->x1 = obj->x2 = FSMC_R(0.0);
        obj->p00 = obj->r;
        obj->p01 = obj->p02 = obj->p12 = FSMC_R(0.0);
        obj->p11 = obj->p11_0;
        obj->p22 = obj->p22_0;
        break;
    }
}

/* One update of an initialised estimator (fresh: the reading y is a new, finite sample). */
static void fsmc_est_update_(fsmc_est_t *obj, fsmc_real_t y, int32_t fresh, fsmc_real_t u,
                             fsmc_est_out_t *out)
{
    const fsmc_real_t t = obj->cfg.dt;
    switch (obj->cfg.kind) {
    case FSMC_EST_DIFFERENCE:
        obj->age = obj->age + FSMC_R(1.0);
        if (fresh) {
            obj->x1 = (y - obj->y_prev) / (obj->age * t);
            obj->y_prev = y;
            obj->age = FSMC_R(0.0);
        }
        break;
    case FSMC_EST_LEVANT: {
        fsmc_real_t e, sg;
        obj->x0 = obj->x0 + t * (obj->x1 + obj->v);
        obj->x1 = obj->x1 + t * obj->a;
        if (fresh) {
            e = obj->x0 - y;
            sg = fsmc_est_sign_(e);
            obj->v = -(obj->c1 * FSMC_SQRT(FSMC_FABS(e))) * sg;
            obj->a = -obj->c0 * sg;
            out->innovation = -e;
        }
        break;
    }
    default: { /* kalman, model */
        const fsmc_real_t c = FSMC_R(0.5) * t * t;
        if (obj->cfg.kind == FSMC_EST_KALMAN) {
            obj->x0 = obj->x0 + t * obj->x1 + c * obj->x2;
            obj->x1 = obj->x1 + t * obj->x2;
            fsmc_est_predict_cov_(obj, t, c, FSMC_R(1.0), t);
        } else {
            const fsmc_model_t *g = &obj->cfg.model;
            const fsmc_real_t w = obj->x1;
            const fsmc_real_t acc =
                (u - fsmc_model_force(g, w) - g->d_hat) / g->m_hat + obj->x2;
            fsmc_real_t jac = (FSMC_R(-2.0) * g->c_hat / g->m_hat) * FSMC_FABS(w);
            if (g->d_l_hat != FSMC_R(0.0)) {
                jac = jac - g->d_l_hat / g->m_hat;
            }
            obj->x0 = obj->x0 + t * w + c * acc;
            obj->x1 = w + t * acc;
            fsmc_est_predict_cov_(obj, t + c * jac, c, FSMC_R(1.0) + t * jac, t);
        }
        fsmc_est_correct_(obj, y, fresh, out);
        break;
    }
    }
}

fsmc_status_t fsmc_est_step(fsmc_est_t *obj, fsmc_real_t y, int32_t fresh, fsmc_real_t u,
                            fsmc_est_out_t *out)
{
    const fsmc_real_t nan = (fsmc_real_t)NAN;
    fsmc_status_t st = FSMC_OK;
    int32_t kind;
    if (obj == 0 || out == 0) {
        return FSMC_ERR_NULL;
    }
    kind = obj->cfg.kind;
    out->innovation = out->nis = out->x2 = out->w_std = nan;
    if (kind != FSMC_EST_DIFFERENCE && kind != FSMC_EST_LEVANT && kind != FSMC_EST_KALMAN &&
        kind != FSMC_EST_MODEL) {
        out->z_hat = out->w_hat = nan;
        return FSMC_ERR_CONFIG;
    }
    if (obj->first) {
        if (!isfinite(y)) { /* nothing to initialise from: NaN estimates, state untouched */
            out->z_hat = out->w_hat = nan;
            return FSMC_ERR_NONFINITE;
        }
        fsmc_est_init_state_(obj, y);
    } else {
        if (fresh && !isfinite(y)) { /* a dropped sample: prediction only */
            fresh = 0;
            st = FSMC_ERR_NONFINITE;
        }
        if (kind == FSMC_EST_MODEL && !isfinite(u)) {
            u = FSMC_R(0.0);
            st = FSMC_ERR_NONFINITE;
        }
        fsmc_est_update_(obj, y, fresh ? 1 : 0, u, out);
    }
    if (kind == FSMC_EST_DIFFERENCE) {
        out->z_hat = obj->y_prev;
        out->w_hat = obj->x1;
    } else {
        out->z_hat = obj->x0;
        out->w_hat = obj->x1;
    }
    if (kind == FSMC_EST_KALMAN || kind == FSMC_EST_MODEL) {
        out->x2 = obj->x2;
        out->w_std = FSMC_SQRT(obj->p11);
    }
    if (!isfinite(out->z_hat) || !isfinite(out->w_hat)) { /* overflow: re-initialise */
        obj->first = 1;
        st = FSMC_ERR_NONFINITE;
    }
    return st;
}
