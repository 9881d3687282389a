/*
 * Zero-order Sugeno inference (docs/architecture.md "Fuzzy inference"; paper Eq. 8).
 * The operation order is part of the contract with the Python reference: keep the divisions
 * (x - a) / (b - a) and num / den exactly as written.
 */
#include "fsmc/fis.h"

#include "fis_kernels.h" /* fsmc_mf_eval_, fsmc_fuzzify_, fsmc_strength_, fsmc_infer_ */

fsmc_real_t fsmc_mf_eval(const fsmc_mf_t *mf, fsmc_real_t x) { return fsmc_mf_eval_(mf, x); }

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
    return fsmc_fuzzify_(fis, fis->n_inputs, x, mu);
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
