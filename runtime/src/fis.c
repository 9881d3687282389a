/*
 * Zero-order Sugeno inference (docs/architecture.md "Fuzzy inference"; paper Eq. 8).
 * The operation order is part of the contract with the Python reference: keep the divisions
 * (x - a) / (b - a) and num / den exactly as written.
 */
#include "fsmc/fis.h"

static int fsmc_isnan_(fsmc_real_t x) { return x != x; }

fsmc_real_t fsmc_mf_eval(const fsmc_mf_t *mf, fsmc_real_t x)
{
    if (x < mf->b) {
        if (mf->open_left) {
            return FSMC_R(1.0);
        }
        if (x <= mf->a) {
            return FSMC_R(0.0);
        }
        return (x - mf->a) / (mf->b - mf->a);
    }
    if (x <= mf->c) {
        return FSMC_R(1.0);
    }
    if (mf->open_right) {
        return FSMC_R(1.0);
    }
    if (x >= mf->d) {
        return FSMC_R(0.0);
    }
    return (mf->d - x) / (mf->d - mf->c);
}

static fsmc_status_t fsmc_mf_check_(const fsmc_mf_t *mf)
{
    if ((mf->open_left != 0 && mf->open_left != 1) ||
        (mf->open_right != 0 && mf->open_right != 1)) {
        return FSMC_ERR_CONFIG;
    }
    if (!isfinite(mf->b) || !isfinite(mf->c) || fsmc_isnan_(mf->a) || fsmc_isnan_(mf->d)) {
        return FSMC_ERR_CONFIG;
    }
    if (!mf->open_left && !isfinite(mf->a)) {
        return FSMC_ERR_CONFIG;
    }
    if (!mf->open_right && !isfinite(mf->d)) {
        return FSMC_ERR_CONFIG;
    }
    if (!(mf->a <= mf->b && mf->b <= mf->c && mf->c <= mf->d)) {
        return FSMC_ERR_CONFIG;
    }
    return FSMC_OK;
}

fsmc_status_t fsmc_fis_check(const fsmc_fis_t *fis)
{
    int32_t i, t, r;
    if (fis == 0) {
        return FSMC_ERR_NULL;
    }
    if (fis->n_inputs < 1 || fis->n_inputs > FSMC_FIS_MAX_INPUTS || fis->n_rules < 1 ||
        fis->n_rules > FSMC_FIS_MAX_RULES || fis->n_out < 1 || fis->n_out > FSMC_FIS_MAX_TERMS) {
        return FSMC_ERR_CONFIG;
    }
    if (fis->conjunction != FSMC_CONJ_MIN && fis->conjunction != FSMC_CONJ_PRODUCT) {
        return FSMC_ERR_CONFIG;
    }
    if (fis->defuzzifier != FSMC_DEFUZZ_WEIGHTED_AVERAGE &&
        fis->defuzzifier != FSMC_DEFUZZ_MAX_AGGREGATION) {
        return FSMC_ERR_CONFIG;
    }
    for (i = 0; i < fis->n_inputs; ++i) {
        if (fis->n_terms[i] < 1 || fis->n_terms[i] > FSMC_FIS_MAX_TERMS) {
            return FSMC_ERR_CONFIG;
        }
        if (!isfinite(fis->lo[i]) || !isfinite(fis->hi[i]) || !(fis->lo[i] < fis->hi[i])) {
            return FSMC_ERR_CONFIG;
        }
        for (t = 0; t < fis->n_terms[i]; ++t) {
            if (fsmc_mf_check_(&fis->mf[i][t]) != FSMC_OK) {
                return FSMC_ERR_CONFIG;
            }
        }
    }
    for (t = 0; t < fis->n_out; ++t) {
        if (!isfinite(fis->singletons[t])) {
            return FSMC_ERR_CONFIG;
        }
    }
    if (!isfinite(fis->default_value)) {
        return FSMC_ERR_CONFIG;
    }
    for (r = 0; r < fis->n_rules; ++r) {
        for (i = 0; i < fis->n_inputs; ++i) {
            const int32_t ti = fis->rules[r][i];
            if (ti < FSMC_FIS_DONT_CARE || ti >= fis->n_terms[i]) {
                return FSMC_ERR_CONFIG;
            }
        }
        if (fis->rule_out[r] < 0 || fis->rule_out[r] >= fis->n_out) {
            return FSMC_ERR_CONFIG;
        }
    }
    return FSMC_OK;
}

int fsmc_fis_fuzzify(const fsmc_fis_t *fis, const fsmc_real_t *x, fsmc_fis_mu_t *mu)
{
    int32_t i, t;
    for (i = 0; i < fis->n_inputs; ++i) {
        const fsmc_mf_t *mf = fis->mf[i];
        fsmc_real_t *row = mu->v[i];
        fsmc_real_t xi = x[i];
        const int32_t n_terms = fis->n_terms[i];
        if (fsmc_isnan_(xi)) {
            return 0;
        }
        xi = (xi < fis->lo[i]) ? fis->lo[i] : xi; /* 1. clamp = min(max(x, lo), hi) */
        xi = (xi > fis->hi[i]) ? fis->hi[i] : xi;
        row[0] = FSMC_R(1.0); /* "don't care" slot */
        for (t = 0; t < n_terms; ++t) {
            row[t + 1] = fsmc_mf_eval(&mf[t], xi); /* 2. */
        }
    }
    return 1;
}

/*
 * Rule strength (step 3). Antecedent index -1 reads the slot mu[i][0] = 1, and starting the
 * conjunction from 1 equals starting it from the first present antecedent: 1 * m == m and
 * min(1, m) == m exactly for m in [0, 1]. n_inputs and product are compile-time constants at
 * the call sites (specialised, branch-free loops).
 */
static inline fsmc_real_t fsmc_strength_(const int8_t *ante, int32_t n_inputs, int32_t product,
                                         const fsmc_fis_mu_t *mu)
{
    /* &mu->v[i][1] indexed by the term index: -1 lands on the "don't care" slot v[i][0] */
    fsmc_real_t w = (&mu->v[0][1])[ante[0]];
    int32_t i;
    for (i = 1; i < n_inputs; ++i) {
        const fsmc_real_t m = (&mu->v[i][1])[ante[i]];
        if (product) {
            w = w * m;
        } else {
            w = (m < w) ? m : w;
        }
    }
    return w;
}

/* Steps 3-5 for one (n_inputs, conjunction) pair. */
static inline fsmc_real_t fsmc_infer_(const fsmc_fis_t *fis, int32_t n_inputs, int32_t product,
                                      const fsmc_fis_mu_t *mu)
{
    fsmc_real_t num = FSMC_R(0.0);
    fsmc_real_t den = FSMC_R(0.0);
    const int32_t n_rules = fis->n_rules;
    int32_t r, t;
    if (fis->defuzzifier == FSMC_DEFUZZ_MAX_AGGREGATION) {
        fsmc_real_t wt[FSMC_FIS_MAX_TERMS];
        for (t = 0; t < fis->n_out; ++t) {
            wt[t] = FSMC_R(0.0);
        }
        for (r = 0; r < n_rules; ++r) {
            const fsmc_real_t w = fsmc_strength_(fis->rules[r], n_inputs, product, mu);
            const int32_t o = fis->rule_out[r];
            wt[o] = (w > wt[o]) ? w : wt[o]; /* W_t = max over the rules of term t */
        }
        for (t = 0; t < fis->n_out; ++t) { /* sums in term order */
            num = num + wt[t] * fis->singletons[t];
            den = den + wt[t];
        }
    } else {
        for (r = 0; r < n_rules; ++r) { /* sums in rule order (Eq. 8) */
            const fsmc_real_t w = fsmc_strength_(fis->rules[r], n_inputs, product, mu);
            num = num + w * fis->singletons[fis->rule_out[r]];
            den = den + w;
        }
    }
    if (den == FSMC_R(0.0)) {
        return fis->default_value; /* 5. no rule fired */
    }
    return num / den;
}

fsmc_real_t fsmc_fis_infer(const fsmc_fis_t *fis, const fsmc_fis_mu_t *mu)
{
    const int32_t product = (fis->conjunction == FSMC_CONJ_PRODUCT) ? 1 : 0;
    switch (fis->n_inputs) { /* specialised copies for the sizes of the paper */
    case 1:
        return fsmc_infer_(fis, 1, 0, mu); /* one antecedent: the conjunction is moot */
    case 2:
        return product ? fsmc_infer_(fis, 2, 1, mu) : fsmc_infer_(fis, 2, 0, mu);
    default:
        return product ? fsmc_infer_(fis, fis->n_inputs, 1, mu)
                       : fsmc_infer_(fis, fis->n_inputs, 0, mu);
    }
}

fsmc_real_t fsmc_fis_eval(const fsmc_fis_t *fis, const fsmc_real_t *x)
{
    fsmc_fis_mu_t mu;
    if (!fsmc_fis_fuzzify(fis, x, &mu)) {
        return (fsmc_real_t)NAN;
    }
    return fsmc_fis_infer(fis, &mu);
}

static int fsmc_bits_equal_(const void *a, const void *b, unsigned long n)
{
    const unsigned char *p = (const unsigned char *)a;
    const unsigned char *q = (const unsigned char *)b;
    unsigned long i;
    for (i = 0; i < n; ++i) {
        if (p[i] != q[i]) {
            return 0;
        }
    }
    return 1;
}

int fsmc_fis_same_inputs(const fsmc_fis_t *a, const fsmc_fis_t *b)
{
    int32_t i, t;
    if (a == 0 || b == 0 || a->n_inputs != b->n_inputs) {
        return 0;
    }
    for (i = 0; i < a->n_inputs; ++i) {
        if (a->n_terms[i] != b->n_terms[i] ||
            !fsmc_bits_equal_(&a->lo[i], &b->lo[i], sizeof a->lo[i]) ||
            !fsmc_bits_equal_(&a->hi[i], &b->hi[i], sizeof a->hi[i])) {
            return 0;
        }
        for (t = 0; t < a->n_terms[i]; ++t) {
            const fsmc_mf_t *p = &a->mf[i][t];
            const fsmc_mf_t *q = &b->mf[i][t];
            if (!fsmc_bits_equal_(&p->a, &q->a, sizeof p->a) ||
                !fsmc_bits_equal_(&p->b, &q->b, sizeof p->b) ||
                !fsmc_bits_equal_(&p->c, &q->c, sizeof p->c) ||
                !fsmc_bits_equal_(&p->d, &q->d, sizeof p->d) || p->open_left != q->open_left ||
                p->open_right != q->open_right) {
                return 0;
            }
        }
    }
    return 1;
}
