/*
 * Private to the runtime's sources (not installed): the inference kernels of fis.c as static
 * inline functions, shared by fis.c (the generic fsmc_fis_* entry points) and smc.c (which knows
 * at compile time that the slope and intercept tuners have 2 inputs and the gain tuner 1, so its
 * copies are specialised and inlined into fsmc_smc_step: no calls, no dispatch on n_inputs).
 * The floating-point operations are exactly those of docs/architecture.md "Fuzzy inference", in
 * the same order, whichever copy runs: inlining changes no result bit.
 */
#ifndef FSMC_FIS_KERNELS_H
#define FSMC_FIS_KERNELS_H

#include "fsmc/fis.h"

static inline int fsmc_isnan_(fsmc_real_t x) { return x != x; }

/* Canonical trapezoid, fsmc/fis.h. */
static inline fsmc_real_t fsmc_mf_eval_(const fsmc_mf_t *mf, fsmc_real_t x)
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

/* Steps 1-2 for the first n_inputs inputs; 0 if one is NaN (mu is then undefined), else 1. */
static inline int fsmc_fuzzify_(const fsmc_fis_t *fis, int32_t n_inputs, const fsmc_real_t *x,
                                fsmc_fis_mu_t *mu)
{
    int32_t i, t;
    for (i = 0; i < n_inputs; ++i) {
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
            row[t + 1] = fsmc_mf_eval_(&mf[t], xi); /* 2. */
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

/*
 * Steps 3-5 for one (n_inputs, conjunction) pair.
 * A rule whose strength is exactly +0 (some antecedent has membership 0) is skipped in the
 * weighted average, which changes no bit: num starts at +0 and a round-to-nearest sum is -0 only
 * when both terms are -0, so num is never -0 and num + (+0 * phi) == num, den + 0 == den. A NaN
 * strength is not skipped (w != 0 is true for NaN).
 */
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
            if (w != FSMC_R(0.0)) { /* a rule that does not fire adds exactly nothing */
                num = num + w * fis->singletons[fis->rule_out[r]];
                den = den + w;
            }
        }
    }
    if (den == FSMC_R(0.0)) {
        return fis->default_value; /* 5. no rule fired */
    }
    return num / den;
}

#endif /* FSMC_FIS_KERNELS_H */
