/*
 * Host-side models of the closed loop (docs/architecture.md "Plant", "Actuator", "Disturbance",
 * "References"): every expression is evaluated left to right as written there, so that the
 * Python reference and this file round identically.
 */
#include "fsmc/sim.h"

static int fsmc_isnan_(fsmc_real_t x) { return x != x; }

/* ---------------------------------------------------------------- references */

fsmc_status_t fsmc_ref_check(const fsmc_ref_t *ref)
{
    if (ref == 0) {
        return FSMC_ERR_NULL;
    }
    switch (ref->kind) {
    case FSMC_REF_STEP:
        return (isfinite(ref->z_start) && isfinite(ref->z_final) && isfinite(ref->t_step) &&
                ref->rate_limit >= FSMC_R(0.0) && ref->accel_limit >= FSMC_R(0.0))
                   ? FSMC_OK
                   : FSMC_ERR_CONFIG;
    case FSMC_REF_SMOOTH_STEP:
        return (isfinite(ref->z_start) && isfinite(ref->z_final) && isfinite(ref->t_step) &&
                isfinite(ref->tau) && ref->tau > FSMC_R(0.0))
                   ? FSMC_OK
                   : FSMC_ERR_CONFIG;
    case FSMC_REF_SINE:
        return (isfinite(ref->offset) && isfinite(ref->amplitude) && isfinite(ref->period) &&
                ref->period > FSMC_R(0.0) && isfinite(ref->phase))
                   ? FSMC_OK
                   : FSMC_ERR_CONFIG;
    default:
        return FSMC_ERR_CONFIG;
    }
}

/* A shaping limit: 0 (zero-initialised) and inf mean none. */
static fsmc_real_t fsmc_ref_limit_(fsmc_real_t x)
{
    return (x > FSMC_R(0.0)) ? x : (fsmc_real_t)INFINITY;
}

/* The shaped step (sim_model.h), tp = t - t_step [s]. */
static void fsmc_ref_shaped_(const fsmc_ref_t *ref, fsmc_real_t tp, fsmc_real_t *z_d,
                             fsmc_real_t *zd_dot, fsmc_real_t *zd_ddot)
{
    const fsmc_real_t z0 = ref->z_start;
    const fsmc_real_t dist = FSMC_FABS(ref->z_final - ref->z_start); /* m */
    const fsmc_real_t a = fsmc_ref_limit_(ref->accel_limit);         /* m/s^2 */
    const fsmc_real_t v = fsmc_ref_limit_(ref->rate_limit);          /* m/s */
    const fsmc_real_t sg = (ref->z_final >= ref->z_start) ? FSMC_R(1.0) : FSMC_R(-1.0);
    const fsmc_real_t root = FSMC_SQRT(dist * a);
    const fsmc_real_t vp = (v <= root) ? v : root; /* m/s, min(rate_limit, sqrt(D a)) */
    fsmc_real_t ta = FSMC_R(0.0);
    fsmc_real_t tc = FSMC_R(0.0);
    fsmc_real_t r;
    if (vp != FSMC_R(0.0)) {
        ta = vp / a;
        tc = (dist - vp * vp / a) / vp;
    }
    if (tp < FSMC_R(0.0)) {
        *z_d = z0;
        *zd_dot = FSMC_R(0.0);
        *zd_ddot = FSMC_R(0.0);
    } else if (tp < ta) {
        *z_d = z0 + sg * (FSMC_R(0.5) * a * tp * tp);
        *zd_dot = sg * (a * tp);
        *zd_ddot = sg * a;
    } else if (tp < ta + tc) {
        *z_d = z0 + sg * (FSMC_R(0.5) * vp * ta + vp * (tp - ta));
        *zd_dot = sg * vp;
        *zd_ddot = FSMC_R(0.0);
    } else if ((r = ta + tc + ta - tp) > FSMC_R(0.0)) {
        *z_d = z0 + sg * (dist - FSMC_R(0.5) * a * r * r);
        *zd_dot = sg * (a * r);
        *zd_ddot = -sg * a;
    } else {
        *z_d = z0 + sg * dist;
        *zd_dot = FSMC_R(0.0);
        *zd_ddot = FSMC_R(0.0);
    }
}

void fsmc_ref_eval(const fsmc_ref_t *ref, fsmc_real_t t, fsmc_real_t *z_d, fsmc_real_t *zd_dot,
                   fsmc_real_t *zd_ddot)
{
    if (ref->kind == FSMC_REF_STEP &&
        (isfinite(fsmc_ref_limit_(ref->rate_limit)) ||
         isfinite(fsmc_ref_limit_(ref->accel_limit)))) {
        fsmc_ref_shaped_(ref, t - ref->t_step, z_d, zd_dot, zd_ddot);
        return;
    }
    if (ref->kind == FSMC_REF_SINE) {
        const fsmc_real_t om = FSMC_TWO_PI / ref->period; /* rad/s */
        const fsmc_real_t arg = om * t + ref->phase;       /* rad */
        const fsmc_real_t sa = FSMC_SIN(arg);
        *z_d = ref->offset + ref->amplitude * sa;
        *zd_dot = ref->amplitude * om * FSMC_COS(arg);
        *zd_ddot = (-ref->amplitude) * om * om * sa;
        return;
    }
    if (t < ref->t_step) {
        *z_d = ref->z_start;
        *zd_dot = FSMC_R(0.0);
        *zd_ddot = FSMC_R(0.0);
        return;
    }
    if (ref->kind == FSMC_REF_SMOOTH_STEP) {
        const fsmc_real_t tp = (t - ref->t_step) / ref->tau; /* dimensionless */
        const fsmc_real_t delta = ref->z_final - ref->z_start;
        const fsmc_real_t ex = FSMC_EXP(-tp);
        *z_d = ref->z_start + delta * (FSMC_R(1.0) - (FSMC_R(1.0) + tp) * ex);
        *zd_dot = delta * tp * ex / ref->tau;
        *zd_ddot = delta * (FSMC_R(1.0) - tp) * ex / (ref->tau * ref->tau);
        return;
    }
    *z_d = ref->z_final;
    *zd_dot = FSMC_R(0.0);
    *zd_ddot = FSMC_R(0.0);
}

fsmc_real_t fsmc_ref_scale(const fsmc_ref_t *ref)
{
    if (ref->kind == FSMC_REF_SINE) {
        return FSMC_FABS(ref->amplitude);
    }
    return FSMC_FABS(ref->z_final - ref->z_start);
}

/* ---------------------------------------------------------------- actuator */

fsmc_status_t fsmc_actuator_init(fsmc_actuator_t *obj, const fsmc_actuator_cfg_t *cfg)
{
    if (obj == 0 || cfg == 0) {
        return FSMC_ERR_NULL;
    }
    if (fsmc_isnan_(cfg->rate_max) || cfg->rate_max < FSMC_R(0.0) ||
        fsmc_isnan_(cfg->thrust_max) || cfg->thrust_max < FSMC_R(0.0) || !isfinite(cfg->tau) ||
        cfg->tau < FSMC_R(0.0)) {
        return FSMC_ERR_CONFIG;
    }
    obj->cfg = *cfg;
    fsmc_actuator_reset(obj);
    return FSMC_OK;
}

void fsmc_actuator_reset(fsmc_actuator_t *obj)
{
    if (obj != 0) {
        obj->u_prev = FSMC_R(0.0);
    }
}

fsmc_real_t fsmc_actuator_step(fsmc_actuator_t *obj, fsmc_real_t u_c, fsmc_real_t dt)
{
    const fsmc_real_t du = obj->cfg.rate_max * dt; /* N, largest change per period */
    const fsmc_real_t lo = obj->u_prev - du;
    const fsmc_real_t hi = obj->u_prev + du;
    const fsmc_real_t tmax = obj->cfg.thrust_max;
    fsmc_real_t u = (u_c < lo) ? lo : u_c; /* 1. rate limit, clamp = min(max(x, lo), hi) */
    u = (u > hi) ? hi : u;
    u = (u < -tmax) ? -tmax : u; /* 2. saturation */
    u = (u > tmax) ? tmax : u;
    obj->u_prev = u;
    return u;
}

/* ---------------------------------------------------------------- disturbance */

fsmc_real_t fsmc_dist_eval(const fsmc_dist_t *dist, fsmc_real_t t, fsmc_real_t noise)
{
    fsmc_real_t d = dist->bias; /* N */
    if (dist->amplitude != FSMC_R(0.0)) {
        d = d + dist->amplitude * FSMC_SIN(FSMC_TWO_PI * t / dist->period + dist->phase);
    }
    return d + noise;
}

/* ---------------------------------------------------------------- plant and RK4 */

/* (u - c w|w| - d_l w + (W - B) - d) / m: the one statement of the acceleration (the Python
 * reference's fuzzysmc.plants.heave.heave_acceleration); zero terms are skipped. */
static fsmc_real_t fsmc_heave_accel_(const fsmc_plant_t *plant, fsmc_real_t u, fsmc_real_t w,
                                     fsmc_real_t c, fsmc_real_t d, fsmc_real_t m)
{
    fsmc_real_t acc = u - c * w * FSMC_FABS(w);
    if (plant->linear_damping != FSMC_R(0.0)) {
        acc = acc - plant->linear_damping * w;
    }
    if (plant->net_weight != FSMC_R(0.0)) {
        acc = acc + plant->net_weight;
    }
    return (acc - d) / m;
}

void fsmc_plant_deriv_ex(const fsmc_plant_t *plant, const fsmc_dist_t *dist, fsmc_real_t tau,
                         fsmc_real_t t, const fsmc_real_t x[3], fsmc_real_t u,
                         const fsmc_plant_held_t *held, fsmc_real_t dx[3])
{
    fsmc_real_t m = plant->mass;    /* kg */
    fsmc_real_t c = plant->damping; /* kg/m */
    const fsmc_real_t w = x[1];     /* m/s */
    const fsmc_real_t wr = w - held->v_c; /* m/s, relative to the water (exact when v_c = 0) */
    const fsmc_real_t d = fsmc_dist_eval(dist, t, held->d_held);
    const fsmc_real_t force = (tau > FSMC_R(0.0)) ? x[2] : u; /* N */
    if (plant->mass_amp != FSMC_R(0.0)) {
        m = m * (FSMC_R(1.0) +
                 plant->mass_amp * FSMC_SIN(FSMC_TWO_PI * t / plant->mass_period));
    }
    if (plant->damping_amp != FSMC_R(0.0)) {
        c = c * (FSMC_R(1.0) +
                 plant->damping_amp * FSMC_SIN(FSMC_TWO_PI * t / plant->damping_period));
    }
    m = m + held->m_off; /* exact when m_off = 0 */
    dx[0] = w;
    dx[1] = fsmc_heave_accel_(plant, force, wr, c, d, m); /* m/s^2 */
    /* N/s, actuator lag; multiplied by 1/tau like the Python reference (not divided by tau) */
    dx[2] = (tau > FSMC_R(0.0)) ? (u - x[2]) * (FSMC_R(1.0) / tau) : FSMC_R(0.0);
}

void fsmc_plant_deriv(const fsmc_plant_t *plant, const fsmc_dist_t *dist, fsmc_real_t tau,
                      fsmc_real_t t, const fsmc_real_t x[3], fsmc_real_t u_s, fsmc_real_t noise,
                      fsmc_real_t dx[3])
{
    fsmc_plant_held_t held;
    held.d_held = noise;
    held.m_off = FSMC_R(0.0);
    held.v_c = FSMC_R(0.0);
    fsmc_plant_deriv_ex(plant, dist, tau, t, x, u_s, &held, dx);
}

void fsmc_plant_rk4_ex(const fsmc_plant_t *plant, const fsmc_dist_t *dist, fsmc_real_t tau,
                       fsmc_real_t t, fsmc_real_t h, fsmc_real_t u,
                       const fsmc_plant_held_t *held, fsmc_real_t x[3])
{
    const fsmc_real_t h2 = h / FSMC_R(2.0);
    const fsmc_real_t h6 = h / FSMC_R(6.0);
    const fsmc_real_t t2 = t + h2;
    const fsmc_real_t t4 = t + h;
    const int n = (tau > FSMC_R(0.0)) ? 3 : 2; /* the lag state only exists when tau > 0 */
    fsmc_real_t k1[3], k2[3], k3[3], k4[3], xs[3];
    int i;

    if (n == 2 && plant->mass_amp == FSMC_R(0.0) && plant->damping_amp == FSMC_R(0.0) &&
        dist->amplitude == FSMC_R(0.0) && held->v_c == FSMC_R(0.0) &&
        held->m_off == FSMC_R(0.0)) {
        /* Time-invariant plant without lag (the paper's case): the operations of the general path
         * below (w - 0 = w, m + 0 = m exactly), without re-deciding them at every stage. */
        const fsmc_real_t m = plant->mass, c = plant->damping, z = x[0], w = x[1];
        const fsmc_real_t d = dist->bias + held->d_held;
        fsmc_real_t w2, w3, w4, a1, a2, a3, a4;
        a1 = fsmc_heave_accel_(plant, u, w, c, d, m);
        w2 = w + h2 * a1;
        a2 = fsmc_heave_accel_(plant, u, w2, c, d, m);
        w3 = w + h2 * a2;
        a3 = fsmc_heave_accel_(plant, u, w3, c, d, m);
        w4 = w + h * a3;
        a4 = fsmc_heave_accel_(plant, u, w4, c, d, m);
        x[0] = z + h6 * (w + FSMC_R(2.0) * w2 + FSMC_R(2.0) * w3 + w4);
        x[1] = w + h6 * (a1 + FSMC_R(2.0) * a2 + FSMC_R(2.0) * a3 + a4);
        return;
    }
    xs[2] = x[2];
    fsmc_plant_deriv_ex(plant, dist, tau, t, x, u, held, k1);
    for (i = 0; i < n; ++i) {
        xs[i] = x[i] + h2 * k1[i];
    }
    fsmc_plant_deriv_ex(plant, dist, tau, t2, xs, u, held, k2);
    for (i = 0; i < n; ++i) {
        xs[i] = x[i] + h2 * k2[i];
    }
    fsmc_plant_deriv_ex(plant, dist, tau, t2, xs, u, held, k3);
    for (i = 0; i < n; ++i) {
        xs[i] = x[i] + h * k3[i];
    }
    fsmc_plant_deriv_ex(plant, dist, tau, t4, xs, u, held, k4);
    for (i = 0; i < n; ++i) {
        x[i] = x[i] + h6 * (k1[i] + FSMC_R(2.0) * k2[i] + FSMC_R(2.0) * k3[i] + k4[i]);
    }
}

void fsmc_plant_rk4(const fsmc_plant_t *plant, const fsmc_dist_t *dist, fsmc_real_t tau,
                    fsmc_real_t t, fsmc_real_t h, fsmc_real_t u_s, fsmc_real_t noise,
                    fsmc_real_t x[3])
{
    fsmc_plant_held_t held;
    held.d_held = noise;
    held.m_off = FSMC_R(0.0);
    held.v_c = FSMC_R(0.0);
    fsmc_plant_rk4_ex(plant, dist, tau, t, h, u_s, &held, x);
}

/* ---------------------------------------------------------------- realism host models */

#ifdef FSMC_USE_FLOAT
#define FSMC_FLOOR_ floorf
#else
#define FSMC_FLOOR_ floor
#endif

fsmc_real_t fsmc_sensor_sample(fsmc_real_t z, fsmc_real_t bias, fsmc_real_t q,
                               fsmc_real_t noise)
{
    const fsmc_real_t x = z + bias + noise; /* (z + bias) + noise */
    if (q > FSMC_R(0.0)) {
        return q * FSMC_FLOOR_(x / q + FSMC_R(0.5));
    }
    return x;
}

fsmc_real_t fsmc_thrust_deadband(fsmc_real_t u, fsmc_real_t delta)
{
    fsmc_real_t mag, sg;
    if (!(delta > FSMC_R(0.0))) {
        return u;
    }
    mag = FSMC_FABS(u) - delta;
    mag = (mag < FSMC_R(0.0)) ? FSMC_R(0.0) : mag; /* max(|u| - delta, 0) */
    sg = (u > FSMC_R(0.0)) ? FSMC_R(1.0) : ((u < FSMC_R(0.0)) ? FSMC_R(-1.0) : FSMC_R(0.0));
    if (fsmc_isnan_(u)) {
        return u;
    }
    return sg * mag;
}

fsmc_real_t fsmc_thrust_map(fsmc_real_t u, int64_t n, const fsmc_real_t *x, const fsmc_real_t *y)
{
    int64_t lo, hi;
    fsmc_real_t slope, r;
    if (n < 1 || x == 0 || y == 0 || fsmc_isnan_(u)) {
        return u;
    }
    if (u < x[0]) {
        return y[0];
    }
    if (u >= x[n - 1]) {
        return y[n - 1];
    }
    lo = 0; /* x[lo] <= u < x[hi] */
    hi = n - 1;
    while (hi - lo > 1) {
        const int64_t mid = lo + (hi - lo) / 2;
        if (x[mid] <= u) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    if (u == x[lo]) {
        return y[lo];
    }
    slope = (y[lo + 1] - y[lo]) / (x[lo + 1] - x[lo]);
    r = slope * (u - x[lo]) + y[lo];
    if (fsmc_isnan_(r)) { /* numpy.interp's fallbacks for infinite slopes */
        r = slope * (u - x[lo + 1]) + y[lo + 1];
        if (fsmc_isnan_(r) && y[lo] == y[lo + 1]) {
            r = y[lo];
        }
    }
    return r;
}

fsmc_real_t fsmc_wave_force(fsmc_real_t t, fsmc_real_t z, int64_t n, const fsmc_real_t *amp,
                            const fsmc_real_t *omega, const fsmc_real_t *k,
                            const fsmc_real_t *phase)
{
    const fsmc_real_t zz = (z < FSMC_R(0.0)) ? FSMC_R(0.0) : z; /* max(z, 0) */
    fsmc_real_t f = FSMC_R(0.0);
    int64_t i;
    for (i = 0; i < n; ++i) {
        f = f + amp[i] * FSMC_EXP(-k[i] * zz) * FSMC_COS(omega[i] * t + phase[i]);
    }
    return f;
}
