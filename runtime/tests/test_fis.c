/* Fuzzy inference: closed forms, hull invariant, defaults, validation, non-finite input. */
#include "test_util.h"

static double clamp1(double x) { return x < -1.0 ? -1.0 : (x > 1.0 ? 1.0 : x); }

static void test_membership(void)
{
    fsmc_mf_t tri = {0}, trap = {0}, left = {0}, right = {0}, step = {0};
    tri.a = FSMC_R(-1.0);
    tri.b = tri.c = FSMC_R(0.0);
    tri.d = FSMC_R(2.0);
    TU_SAME(fsmc_mf_eval(&tri, FSMC_R(-1.0)), FSMC_R(0.0));
    TU_SAME(fsmc_mf_eval(&tri, FSMC_R(-2.0)), FSMC_R(0.0));
    TU_SAME(fsmc_mf_eval(&tri, FSMC_R(0.0)), FSMC_R(1.0));
    TU_SAME(fsmc_mf_eval(&tri, FSMC_R(-0.25)), (FSMC_R(-0.25) + FSMC_R(1.0)) / FSMC_R(1.0));
    TU_SAME(fsmc_mf_eval(&tri, FSMC_R(0.5)), (FSMC_R(2.0) - FSMC_R(0.5)) / FSMC_R(2.0));
    TU_SAME(fsmc_mf_eval(&tri, FSMC_R(2.0)), FSMC_R(0.0));
    TU_SAME(fsmc_mf_eval(&tri, FSMC_R(3.0)), FSMC_R(0.0));

    trap.a = FSMC_R(0.0);
    trap.b = FSMC_R(1.0);
    trap.c = FSMC_R(2.0);
    trap.d = FSMC_R(4.0);
    TU_SAME(fsmc_mf_eval(&trap, FSMC_R(1.5)), FSMC_R(1.0));
    TU_SAME(fsmc_mf_eval(&trap, FSMC_R(1.0)), FSMC_R(1.0));
    TU_SAME(fsmc_mf_eval(&trap, FSMC_R(2.0)), FSMC_R(1.0));
    TU_SAME(fsmc_mf_eval(&trap, FSMC_R(3.0)), FSMC_R(0.5));

    left = trap;
    left.open_left = 1;
    TU_SAME(fsmc_mf_eval(&left, FSMC_R(-100.0)), FSMC_R(1.0));
    TU_SAME(fsmc_mf_eval(&left, FSMC_R(3.0)), FSMC_R(0.5));
    right = trap;
    right.open_right = 1;
    TU_SAME(fsmc_mf_eval(&right, FSMC_R(100.0)), FSMC_R(1.0));
    TU_SAME(fsmc_mf_eval(&right, FSMC_R(0.5)), FSMC_R(0.5));

    /* degenerate vertical edges (a == b, c == d): no division by zero */
    step.a = step.b = FSMC_R(0.0);
    step.c = step.d = FSMC_R(1.0);
    TU_SAME(fsmc_mf_eval(&step, FSMC_R(-1e-3)), FSMC_R(0.0));
    TU_SAME(fsmc_mf_eval(&step, FSMC_R(0.0)), FSMC_R(1.0));
    TU_SAME(fsmc_mf_eval(&step, FSMC_R(1.0)), FSMC_R(1.0));
    TU_SAME(fsmc_mf_eval(&step, FSMC_R(1.001)), FSMC_R(0.0));
}

/* Product t-norm + weighted average on the Table 1 rule base with evenly spaced singletons:
 * the memberships of each input sum to 1, so lam = a + h (2 + clamp(e/re) + clamp(e_dot/rd)). */
static void test_table1_closed_form(void)
{
    const fsmc_real_t re = FSMC_R(2.0), rd = FSMC_R(0.5), a = FSMC_R(0.1), h = FSMC_R(0.05);
    fsmc_fis_t f;
    int i, j;
    tu_table1(&f, re, rd, a, h, FSMC_CONJ_PRODUCT, FSMC_DEFUZZ_WEIGHTED_AVERAGE);
    TU_CHECK(fsmc_fis_check(&f) == FSMC_OK, "table 1 FIS valid");
    for (i = -30; i <= 30; ++i) {
        for (j = -30; j <= 30; ++j) {
            const double e = 0.1 * i, ed = 0.025 * j; /* covers 1.5x the universes */
            fsmc_real_t x[2];
            double expect = (double)a + (double)h * (2.0 + clamp1(e / (double)re) +
                                                    clamp1(ed / (double)rd));
            x[0] = (fsmc_real_t)e;
            x[1] = (fsmc_real_t)ed;
            /* ~15 roundings on values <= 0.3: 64 eps relative */
            TU_CLOSE(fsmc_fis_eval(&f, x), expect, 64.0 * TU_EPS, 64.0 * TU_EPS);
        }
    }
}

/* Hand-computed values at e = 0.5 re, e_dot = 0.25 rd:
 * mu_e = (0, .5, .5), mu_ed = (0, .75, .25). */
static void test_hand_values(void)
{
    const fsmc_real_t re = FSMC_R(1.0), rd = FSMC_R(1.0), a = FSMC_R(0.0), h = FSMC_R(1.0);
    fsmc_real_t x[2];
    fsmc_fis_t f;
    const double tol = 16.0 * TU_EPS;
    x[0] = FSMC_R(0.5);
    x[1] = FSMC_R(0.25);
    tu_table1(&f, re, rd, a, h, FSMC_CONJ_PRODUCT, FSMC_DEFUZZ_WEIGHTED_AVERAGE);
    TU_CLOSE(fsmc_fis_eval(&f, x), 2.75, tol, 0.0);
    tu_table1(&f, re, rd, a, h, FSMC_CONJ_MIN, FSMC_DEFUZZ_WEIGHTED_AVERAGE);
    TU_CLOSE(fsmc_fis_eval(&f, x), 4.25 / 1.5, tol, 0.0);
    tu_table1(&f, re, rd, a, h, FSMC_CONJ_MIN, FSMC_DEFUZZ_MAX_AGGREGATION);
    TU_CLOSE(fsmc_fis_eval(&f, x), 3.5 / 1.25, tol, 0.0);
    tu_table1(&f, re, rd, a, h, FSMC_CONJ_PRODUCT, FSMC_DEFUZZ_MAX_AGGREGATION);
    TU_CLOSE(fsmc_fis_eval(&f, x), 2.375 / 0.875, tol, 0.0);
}

/* Weighted averages lie in the hull of the singletons of the firing rules, for random FIS. */
static void test_hull(void)
{
    unsigned long long seed = 12345ULL;
    int n_fis, n_pts;
    int checked = 0, ok = 1, defaults = 0;
    for (n_fis = 0; n_fis < 200; ++n_fis) {
        fsmc_fis_t f;
        int i, t, r;
        double smin = 1e300, smax = -1e300;
        memset(&f, 0, sizeof f);
        f.n_inputs = 1 + (int32_t)(tu_rand(&seed) * 3.0);
        f.conjunction = (int32_t)(tu_rand(&seed) * 2.0);
        f.defuzzifier = (int32_t)(tu_rand(&seed) * 2.0);
        for (i = 0; i < f.n_inputs; ++i) {
            f.lo[i] = FSMC_R(-1.0);
            f.hi[i] = FSMC_R(1.0);
            f.n_terms[i] = 1 + (int32_t)(tu_rand(&seed) * FSMC_FIS_MAX_TERMS);
            for (t = 0; t < f.n_terms[i]; ++t) {
                double p[4], tmp;
                int u, v;
                for (u = 0; u < 4; ++u) {
                    p[u] = -1.2 + 2.4 * tu_rand(&seed);
                }
                for (u = 0; u < 4; ++u) { /* sort */
                    for (v = u + 1; v < 4; ++v) {
                        if (p[v] < p[u]) {
                            tmp = p[u];
                            p[u] = p[v];
                            p[v] = tmp;
                        }
                    }
                }
                f.mf[i][t].a = (fsmc_real_t)p[0];
                f.mf[i][t].b = (fsmc_real_t)p[1];
                f.mf[i][t].c = (fsmc_real_t)p[2];
                f.mf[i][t].d = (fsmc_real_t)p[3];
                f.mf[i][t].open_left = tu_rand(&seed) < 0.2;
                f.mf[i][t].open_right = tu_rand(&seed) < 0.2;
            }
        }
        f.n_out = 1 + (int32_t)(tu_rand(&seed) * FSMC_FIS_MAX_TERMS);
        for (t = 0; t < f.n_out; ++t) {
            f.singletons[t] = (fsmc_real_t)(-5.0 + 10.0 * tu_rand(&seed));
        }
        f.default_value = FSMC_R(123.0);
        f.n_rules = 1 + (int32_t)(tu_rand(&seed) * FSMC_FIS_MAX_RULES);
        for (r = 0; r < f.n_rules; ++r) {
            for (i = 0; i < f.n_inputs; ++i) {
                f.rules[r][i] = (int8_t)((int)(tu_rand(&seed) * (f.n_terms[i] + 1)) - 1);
            }
            f.rule_out[r] = (int8_t)(tu_rand(&seed) * f.n_out);
            if ((double)f.singletons[f.rule_out[r]] < smin) {
                smin = (double)f.singletons[f.rule_out[r]];
            }
            if ((double)f.singletons[f.rule_out[r]] > smax) {
                smax = (double)f.singletons[f.rule_out[r]];
            }
        }
        TU_CHECK(fsmc_fis_check(&f) == FSMC_OK, "random FIS %d valid", n_fis);
        for (n_pts = 0; n_pts < 200; ++n_pts) {
            fsmc_real_t x[FSMC_FIS_MAX_INPUTS];
            double y;
            for (i = 0; i < f.n_inputs; ++i) {
                x[i] = (fsmc_real_t)(-1.5 + 3.0 * tu_rand(&seed));
            }
            y = (double)fsmc_fis_eval(&f, x);
            ++checked;
            if (y == 123.0) {
                ++defaults;
                continue;
            }
            /* a convex combination rounds to within a few eps of the hull */
            if (!(y >= smin - 8.0 * TU_EPS * 5.0 && y <= smax + 8.0 * TU_EPS * 5.0)) {
                ok = 0;
                printf("hull violated: fis %d y=%g [%g, %g]\n", n_fis, y, smin, smax);
            }
        }
    }
    TU_CHECK(ok, "hull invariant over %d evaluations (%d defaults)", checked, defaults);
    TU_CHECK(defaults < checked, "not everything defaulted");
}

static void test_default_and_dont_care(void)
{
    fsmc_fis_t f;
    fsmc_real_t x[2];
    memset(&f, 0, sizeof f);
    f.n_inputs = 2;
    f.conjunction = FSMC_CONJ_PRODUCT;
    f.defuzzifier = FSMC_DEFUZZ_WEIGHTED_AVERAGE;
    /* input 0: one triangle on [0, 1] inside universe [-1, 1]; input 1: one triangle */
    f.lo[0] = f.lo[1] = FSMC_R(-1.0);
    f.hi[0] = f.hi[1] = FSMC_R(1.0);
    f.n_terms[0] = f.n_terms[1] = 1;
    f.mf[0][0].a = FSMC_R(0.0);
    f.mf[0][0].b = f.mf[0][0].c = FSMC_R(0.5);
    f.mf[0][0].d = FSMC_R(1.0);
    f.mf[1][0] = f.mf[0][0];
    f.n_out = 2;
    f.singletons[0] = FSMC_R(3.0);
    f.singletons[1] = FSMC_R(-7.0);
    f.default_value = FSMC_R(42.0);
    f.n_rules = 1;
    f.rules[0][0] = 0;
    f.rules[0][1] = FSMC_FIS_DONT_CARE;
    f.rule_out[0] = 0;
    TU_CHECK(fsmc_fis_check(&f) == FSMC_OK, "valid");
    x[0] = FSMC_R(-0.5);
    x[1] = FSMC_R(0.5);
    TU_SAME(fsmc_fis_eval(&f, x), FSMC_R(42.0)); /* no rule fires -> default */
    x[0] = FSMC_R(0.25);
    x[1] = FSMC_R(-1.0); /* input 1 is "don't care" */
    TU_SAME(fsmc_fis_eval(&f, x), FSMC_R(3.0));
    x[0] = FSMC_R(5.0); /* clamped to hi = 1 -> mu = 0 -> default */
    TU_SAME(fsmc_fis_eval(&f, x), FSMC_R(42.0));
    /* a rule of only "don't care" always fires with strength 1 */
    f.n_rules = 2;
    f.rules[1][0] = FSMC_FIS_DONT_CARE;
    f.rules[1][1] = FSMC_FIS_DONT_CARE;
    f.rule_out[1] = 1;
    x[0] = FSMC_R(0.25); /* mu = 0.5: (0.5*3 + 1*(-7)) / 1.5 */
    TU_CLOSE(fsmc_fis_eval(&f, x), (0.5 * 3.0 - 7.0) / 1.5, 8.0 * TU_EPS, 0.0);
    x[0] = FSMC_R(-0.5);
    TU_SAME(fsmc_fis_eval(&f, x), FSMC_R(-7.0));
}

static void test_check(void)
{
    fsmc_fis_t good, f;
    tu_table1(&good, FSMC_R(1.0), FSMC_R(1.0), FSMC_R(0.1), FSMC_R(0.1), FSMC_CONJ_PRODUCT,
              FSMC_DEFUZZ_WEIGHTED_AVERAGE);
    TU_CHECK(fsmc_fis_check(&good) == FSMC_OK, "good");
    TU_CHECK(fsmc_fis_check(0) == FSMC_ERR_NULL, "NULL");
#define BAD(stmt, what)                                                                       \
    do {                                                                                      \
        f = good;                                                                             \
        stmt;                                                                                 \
        TU_CHECK(fsmc_fis_check(&f) == FSMC_ERR_CONFIG, "rejects %s", what);                 \
    } while (0)
    BAD(f.n_inputs = 0, "0 inputs");
    BAD(f.n_inputs = FSMC_FIS_MAX_INPUTS + 1, "too many inputs");
    BAD(f.n_rules = 0, "0 rules");
    BAD(f.n_rules = FSMC_FIS_MAX_RULES + 1, "too many rules");
    BAD(f.n_out = 0, "0 outputs");
    BAD(f.n_terms[1] = 0, "0 terms");
    BAD(f.n_terms[0] = FSMC_FIS_MAX_TERMS + 1, "too many terms");
    BAD(f.conjunction = 2, "unknown conjunction");
    BAD(f.defuzzifier = -1, "unknown defuzzifier");
    BAD(f.lo[0] = f.hi[0], "empty universe");
    BAD(f.hi[1] = (fsmc_real_t)INFINITY, "infinite universe");
    BAD(f.mf[0][1].b = FSMC_R(-2.0), "a > b");
    BAD(f.mf[0][1].d = FSMC_R(-0.5), "c > d");
    BAD(f.mf[1][1].c = (fsmc_real_t)NAN, "NaN parameter");
    BAD(f.mf[0][1].a = -(fsmc_real_t)INFINITY, "infinite a without open_left");
    BAD(f.mf[0][0].open_left = 2, "bad flag");
    BAD(f.singletons[2] = (fsmc_real_t)NAN, "NaN singleton");
    BAD(f.default_value = (fsmc_real_t)INFINITY, "infinite default");
    BAD(f.rules[4][1] = 3, "term index out of range");
    BAD(f.rules[4][0] = -2, "negative term index");
    BAD(f.rule_out[8] = 5, "output index out of range");
#undef BAD
    f = good;
    f.mf[0][0].a = -(fsmc_real_t)INFINITY; /* allowed on an open side */
    f.mf[0][2].d = (fsmc_real_t)INFINITY;
    TU_CHECK(fsmc_fis_check(&f) == FSMC_OK, "infinite open sides allowed");
}

static void test_nonfinite(void)
{
    fsmc_fis_t f;
    fsmc_real_t x[2];
    tu_table1(&f, FSMC_R(1.0), FSMC_R(1.0), FSMC_R(0.1), FSMC_R(0.1), FSMC_CONJ_PRODUCT,
              FSMC_DEFUZZ_WEIGHTED_AVERAGE);
    x[0] = (fsmc_real_t)NAN;
    x[1] = FSMC_R(0.0);
    TU_CHECK(fsmc_fis_eval(&f, x) != fsmc_fis_eval(&f, x), "NaN input -> NaN");
    x[0] = (fsmc_real_t)INFINITY; /* +-Inf are clamped into the universe */
    x[1] = -(fsmc_real_t)INFINITY;
    TU_CLOSE(fsmc_fis_eval(&f, x), 0.1 + 0.1 * 2.0, 16.0 * TU_EPS, 0.0);
}

static void test_gain_fis(void)
{
    fsmc_fis_t f;
    fsmc_real_t s;
    tu_gain(&f, FSMC_R(0.5), FSMC_R(10.0), FSMC_R(20.0), FSMC_R(40.0));
    TU_CHECK(fsmc_fis_check(&f) == FSMC_OK, "gain FIS valid");
    s = FSMC_R(-1.0);
    TU_SAME(fsmc_fis_eval(&f, &s), FSMC_R(10.0));
    s = FSMC_R(0.0);
    TU_SAME(fsmc_fis_eval(&f, &s), FSMC_R(20.0));
    s = FSMC_R(0.25); /* (0.5*20 + 0.5*40) / 1 */
    TU_CLOSE(fsmc_fis_eval(&f, &s), 30.0, 8.0 * TU_EPS, 0.0);
    s = FSMC_R(9.0);
    TU_SAME(fsmc_fis_eval(&f, &s), FSMC_R(40.0));
}

int main(void)
{
    test_membership();
    test_table1_closed_form();
    test_hand_values();
    test_hull();
    test_default_and_dont_care();
    test_check();
    test_nonfinite();
    test_gain_fis();
    return tu_summary("fis");
}
