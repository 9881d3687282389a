/*
 * Minimal test harness for the fsmc C tests (no external framework) and shared fixtures.
 * Each program ends with a summary line "<name>: <p> passed, <f> failed" and exits non-zero on
 * any failure.
 */
#ifndef FSMC_TEST_UTIL_H
#define FSMC_TEST_UTIL_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fsmc/fsmc.h"
#include "fsmc/sim.h"

/* A pointer to the inputs of one controller step (fsmc/ctrl.h): time [s], depth [m], heave rate
 * [m/s], reference depth [m], rate [m/s] and acceleration [m/s^2] (a C99 compound literal). */
#define TU_IN(t, z, w, z_d, zd_dot, zd_ddot) \
    (&(const fsmc_ctrl_in_t){(t), (z), (w), (z_d), (zd_dot), (zd_ddot)})

static int tu_passed = 0;
static int tu_failed = 0;

/*
 * Tolerances. TU_EPS is the unit roundoff of fsmc_real_t. Closed-form checks of a single FIS
 * evaluation involve < 20 roundings on O(1) values, so 64 eps (1.4e-14 in double, 7.6e-6 in
 * float) bounds them with margin. In float the 24-bit mantissa gives eps = 1.19e-7; the
 * closed-loop checks (RK4, reaching time) accumulate ~1e3-1e4 roundings of O(1) states, i.e.
 * ~1e-4 relative in float, which is why those tests use physics-derived tolerances that are
 * loose compared to both precisions, or scale with TU_EPS explicitly.
 */
#ifdef FSMC_USE_FLOAT
#define TU_EPS 1.1920929e-7
#else
#define TU_EPS 2.220446049250313e-16
#endif

#define TU_CHECK(cond, ...)                                                                   \
    do {                                                                                      \
        if (cond) {                                                                           \
            ++tu_passed;                                                                      \
        } else {                                                                              \
            ++tu_failed;                                                                      \
            printf("FAIL %s:%d: ", __FILE__, __LINE__);                                       \
            printf(__VA_ARGS__);                                                              \
            printf("\n");                                                                     \
        }                                                                                     \
    } while (0)

/* |a - b| <= atol + rtol |b| (NaN == NaN counts as equal). */
static inline int tu_close(double a, double b, double rtol, double atol)
{
    if (a != a || b != b) {
        return (a != a) && (b != b);
    }
    if (a == b) {
        return 1;
    }
    return fabs(a - b) <= atol + rtol * fabs(b);
}

#define TU_CLOSE(a, b, rtol, atol)                                                            \
    TU_CHECK(tu_close((double)(a), (double)(b), (rtol), (atol)), "%s = %.17g, %s = %.17g",   \
             #a, (double)(a), #b, (double)(b))

/* bitwise-identical (or both NaN) */
#define TU_SAME(a, b)                                                                         \
    TU_CHECK(((a) == (b)) || ((a) != (a) && (b) != (b)), "%s = %.17g != %s = %.17g", #a,     \
             (double)(a), #b, (double)(b))

static inline int tu_summary(const char *name)
{
    printf("%s: %d passed, %d failed\n", name, tu_passed, tu_failed);
    return tu_failed == 0 ? 0 : 1;
}

/* Deterministic pseudo-random numbers in [0, 1) (64-bit LCG, top 53 bits). */
static inline double tu_rand(unsigned long long *state)
{
    *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*state >> 11) * (1.0 / 9007199254740992.0);
}

/* Standard normal by Box-Muller (test noise only). */
static inline double tu_randn(unsigned long long *state)
{
    double u1 = tu_rand(state), u2 = tu_rand(state);
    if (u1 < 1e-300) {
        u1 = 1e-300;
    }
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

/* ------------------------------------------------------------------ FIS fixtures */

/* Three-term partition N, Z, P of [-r, r] (shoulders outside, triangle in the middle):
 * memberships sum to 1 everywhere. */
static inline void tu_partition3(fsmc_fis_t *f, int i, fsmc_real_t r)
{
    fsmc_mf_t n = {0}, z = {0}, p = {0};
    n.a = -r;
    n.b = -r;
    n.c = -r;
    n.d = FSMC_R(0.0);
    n.open_left = 1;
    z.a = -r;
    z.b = FSMC_R(0.0);
    z.c = FSMC_R(0.0);
    z.d = r;
    p.a = FSMC_R(0.0);
    p.b = r;
    p.c = r;
    p.d = r;
    p.open_right = 1;
    f->n_terms[i] = 3;
    f->lo[i] = -r;
    f->hi[i] = r;
    f->mf[i][0] = n;
    f->mf[i][1] = z;
    f->mf[i][2] = p;
}

/* Slope FIS of Table 1: inputs e in [-re, re] m, e_dot in [-rd, rd] m/s; output singletons
 * VS..VL = a + h * {0..4} 1/s; rule (e term i, e_dot term j) -> index i + j. */
static inline void tu_table1(fsmc_fis_t *f, fsmc_real_t re, fsmc_real_t rd, fsmc_real_t a,
                             fsmc_real_t h, int conj, int defuzz)
{
    int i, j, t;
    memset(f, 0, sizeof *f);
    f->n_inputs = 2;
    f->conjunction = conj;
    f->defuzzifier = defuzz;
    tu_partition3(f, 0, re);
    tu_partition3(f, 1, rd);
    f->n_out = 5;
    for (t = 0; t < 5; ++t) {
        f->singletons[t] = a + h * (fsmc_real_t)t;
    }
    f->default_value = a + FSMC_R(2.0) * h;
    f->n_rules = 9;
    for (j = 0; j < 3; ++j) {     /* e_dot: rows of Table 1 */
        for (i = 0; i < 3; ++i) { /* e: columns */
            f->rules[3 * j + i][0] = (int8_t)i;
            f->rules[3 * j + i][1] = (int8_t)j;
            f->rule_out[3 * j + i] = (int8_t)(i + j);
        }
    }
}

/* Intercept FIS of Table 2 (outputs NL..PL = g * {-3..3} m/s). */
static inline void tu_table2(fsmc_fis_t *f, fsmc_real_t re, fsmc_real_t rd, fsmc_real_t g)
{
    /* rows e_dot N, Z, P; columns e N, Z, P; values as indices into NL..PL (0..6) */
    static const int8_t table[3][3] = {{6, 5, 4}, {5, 3, 1}, {2, 1, 0}};
    int i, j, t;
    memset(f, 0, sizeof *f);
    f->n_inputs = 2;
    f->conjunction = FSMC_CONJ_PRODUCT;
    f->defuzzifier = FSMC_DEFUZZ_WEIGHTED_AVERAGE;
    tu_partition3(f, 0, re);
    tu_partition3(f, 1, rd);
    f->n_out = 7;
    for (t = 0; t < 7; ++t) {
        f->singletons[t] = g * (fsmc_real_t)(t - 3);
    }
    f->default_value = FSMC_R(0.0);
    f->n_rules = 9;
    for (j = 0; j < 3; ++j) {
        for (i = 0; i < 3; ++i) {
            f->rules[3 * j + i][0] = (int8_t)i;
            f->rules[3 * j + i][1] = (int8_t)j;
            f->rule_out[3 * j + i] = table[j][i];
        }
    }
}

/* Gain FIS of Section 4: s in [-rs, rs] m/s; N -> S, Z -> M, P -> L (N). */
static inline void tu_gain(fsmc_fis_t *f, fsmc_real_t rs, fsmc_real_t k_s, fsmc_real_t k_m,
                           fsmc_real_t k_l)
{
    int t;
    memset(f, 0, sizeof *f);
    f->n_inputs = 1;
    f->conjunction = FSMC_CONJ_MIN;
    f->defuzzifier = FSMC_DEFUZZ_WEIGHTED_AVERAGE;
    tu_partition3(f, 0, rs);
    f->n_out = 3;
    f->singletons[0] = k_s;
    f->singletons[1] = k_m;
    f->singletons[2] = k_l;
    f->default_value = k_m;
    f->n_rules = 3;
    for (t = 0; t < 3; ++t) {
        f->rules[t][0] = (int8_t)t;
        f->rule_out[t] = (int8_t)t;
    }
}

/* ------------------------------------------------------------------ sim fixtures */

/* Conventional SMC with the paper's case-1 values (m = 50 kg, c = 250 kg/m, K = 20 N,
 * lam = 0.2 1/s, phi = 0.01 m/s), perfect model. */
static inline fsmc_sim_ctrl_cfg_t tu_paper_smc(void)
{
    fsmc_sim_ctrl_cfg_t c;
    memset(&c, 0, sizeof c);
    c.kind = FSMC_CTRL_SMC;
    c.smc.sigma = FSMC_R(1.0);
    c.smc.lam = FSMC_R(0.2);
    c.smc.k = FSMC_R(20.0);
    c.smc.model.m_hat = FSMC_R(50.0);
    c.smc.model.c_hat = FSMC_R(250.0);
    c.smc.model.d_hat = FSMC_R(0.0);
    c.smc.switching = FSMC_SW_SAT;
    c.smc.gating = FSMC_GATE_CURRENT;
    c.pid.kp = FSMC_R(100.0);
    c.pid.ki = FSMC_R(5.0);
    c.pid.kd = FSMC_R(200.0);
    c.pid.u_limit = FSMC_R(200.0);
    c.dt = FSMC_R(0.01);  /* s, the batch's control period */
    c.phi = FSMC_R(0.01); /* m/s, the SMC's boundary layer */
    return c;
}

/* Paper plant (m = 50 kg, c = 250 kg/m), no actuator limits, no disturbance, step 0 -> z_final
 * at t = 0. */
static inline fsmc_sim_run_t tu_paper_run(fsmc_real_t z_final)
{
    fsmc_sim_run_t r;
    memset(&r, 0, sizeof r);
    r.plant.mass = FSMC_R(50.0);
    r.plant.damping = FSMC_R(250.0);
    r.plant.mass_period = FSMC_R(10.0);
    r.plant.damping_period = FSMC_R(10.0);
    r.actuator.rate_max = (fsmc_real_t)INFINITY;
    r.actuator.thrust_max = (fsmc_real_t)INFINITY;
    r.actuator.tau = FSMC_R(0.0);
    r.dist.period = FSMC_R(1.0);
    r.ref.kind = FSMC_REF_STEP;
    r.ref.z_start = FSMC_R(0.0);
    r.ref.z_final = z_final;
    r.ref.t_step = FSMC_R(0.0);
    r.ref.tau = FSMC_R(1.0);
    r.ref.period = FSMC_R(1.0);
    r.depth_limit = (fsmc_real_t)INFINITY;
    r.hold_steps = 1;
    return r;
}

#endif /* FSMC_TEST_UTIL_H */
