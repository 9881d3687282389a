/*
 * fsmc/fis.h - zero-order Sugeno fuzzy inference system as const data (docs/architecture.md,
 * "Fuzzy inference"; paper Eq. 8 for the weighted average of singletons).
 *
 * A fsmc_fis_t holds everything: universes, canonical trapezoid membership functions, the rule
 * table (term indices, -1 = "don't care") and the singleton consequents. Code export generates
 * `static const fsmc_fis_t <name>_slope = {...};`; the runtime evaluates it with fsmc_fis_eval.
 */
#ifndef FSMC_FIS_H
#define FSMC_FIS_H

#include "fsmc/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Capacity of a fsmc_fis_t (changing them changes the ABI of every struct containing a FIS). */
#ifndef FSMC_FIS_MAX_INPUTS
#define FSMC_FIS_MAX_INPUTS 4 /* the paper uses 1 (gain) or 2 (slope, intercept) */
#endif
#ifndef FSMC_FIS_MAX_TERMS
#define FSMC_FIS_MAX_TERMS 8 /* terms per input, and output singletons */
#endif
#ifndef FSMC_FIS_MAX_RULES
#define FSMC_FIS_MAX_RULES 64
#endif

#define FSMC_FIS_DONT_CARE (-1) /* rule antecedent that does not take part in the conjunction */

typedef enum { FSMC_CONJ_MIN = 0, FSMC_CONJ_PRODUCT = 1 } fsmc_conjunction_t;
typedef enum { FSMC_DEFUZZ_WEIGHTED_AVERAGE = 0, FSMC_DEFUZZ_MAX_AGGREGATION = 1 } fsmc_defuzz_t;

/*
 * Canonical trapezoid (a <= b <= c <= d), membership mu(x):
 *   x <  b : 1 if open_left  else (0 if x <= a else (x - a) / (b - a))
 *   b <= x <= c : 1
 *   x >  c : 1 if open_right else (0 if x >= d else (d - x) / (d - c))
 * A triangle has b == c, a left shoulder sets open_left, a right shoulder open_right.
 * Units are those of the input variable.
 */
typedef struct {
    fsmc_real_t a, b, c, d;
    int32_t open_left;  /* 0 or 1 */
    int32_t open_right; /* 0 or 1 */
} fsmc_mf_t;

typedef struct {
    int32_t n_inputs;    /* 1..FSMC_FIS_MAX_INPUTS */
    int32_t n_rules;     /* 1..FSMC_FIS_MAX_RULES */
    int32_t n_out;       /* number of output singletons, 1..FSMC_FIS_MAX_TERMS */
    int32_t conjunction; /* fsmc_conjunction_t */
    int32_t defuzzifier; /* fsmc_defuzz_t */
    int32_t n_terms[FSMC_FIS_MAX_INPUTS];          /* terms of each input, 1..FSMC_FIS_MAX_TERMS */
    fsmc_real_t lo[FSMC_FIS_MAX_INPUTS];           /* universe of each input: inputs are clamped */
    fsmc_real_t hi[FSMC_FIS_MAX_INPUTS];           /*   to [lo, hi] before fuzzification */
    fsmc_mf_t mf[FSMC_FIS_MAX_INPUTS][FSMC_FIS_MAX_TERMS];
    fsmc_real_t singletons[FSMC_FIS_MAX_TERMS];    /* output term values, units of the output */
    fsmc_real_t default_value;                     /* output when no rule fires (denominator 0) */
    int8_t rules[FSMC_FIS_MAX_RULES][FSMC_FIS_MAX_INPUTS]; /* term index per input, or -1 */
    int8_t rule_out[FSMC_FIS_MAX_RULES];           /* output singleton index of each rule */
} fsmc_fis_t;

/* Validate a FIS: counts in range, lo < hi, finite parameters, a <= b <= c <= d (a may be
 * non-finite only when open_left, d only when open_right), term indices in range, known
 * conjunction / defuzzifier. Returns FSMC_OK, FSMC_ERR_NULL or FSMC_ERR_CONFIG. */
fsmc_status_t fsmc_fis_check(const fsmc_fis_t *fis);

/* Membership of x in one trapezoid (formula above, no clamping). */
fsmc_real_t fsmc_mf_eval(const fsmc_mf_t *mf, fsmc_real_t x);

/*
 * Evaluate a checked FIS at x[0..n_inputs-1], in this operation order:
 *  1. x_i clamped to [lo_i, hi_i];
 *  2. memberships of every term;
 *  3. rule strength = conjunction (min or product) of the present antecedents in input order,
 *     starting from the first present one (a rule of only "don't care" has strength 1);
 *  4. weighted_average: y = (sum_r w_r phi_r) / (sum_r w_r), sums in rule order;
 *     max_aggregation:  W_t = max_{r: out(r)=t} w_r, y = (sum_t W_t phi_t) / (sum_t W_t),
 *     sums in term order;
 *  5. denominator == 0 -> default_value.
 * No validation is done here (call fsmc_fis_check once); NaN inputs give NaN.
 */
fsmc_real_t fsmc_fis_eval(const fsmc_fis_t *fis, const fsmc_real_t *x);

/*
 * Two-phase evaluation, for callers that evaluate several FIS on the same inputs (the slope and
 * intercept tuners of the paper share their input partitions). fsmc_fis_eval(f, x) is exactly
 * fsmc_fis_infer(f, mu) after fsmc_fis_fuzzify(f, x, mu).
 * mu.v[i][0] is 1 (the "don't care" slot), mu.v[i][t + 1] the membership of term t of input i.
 */
typedef struct {
    fsmc_real_t v[FSMC_FIS_MAX_INPUTS][FSMC_FIS_MAX_TERMS + 1];
} fsmc_fis_mu_t;

/* Steps 1-2; returns 0 (and leaves mu undefined) if an input is NaN, else 1. */
int fsmc_fis_fuzzify(const fsmc_fis_t *fis, const fsmc_real_t *x, fsmc_fis_mu_t *mu);
/* Steps 3-5 from a membership table computed for a FIS with the same inputs. */
fsmc_real_t fsmc_fis_infer(const fsmc_fis_t *fis, const fsmc_fis_mu_t *mu);
/* 1 if a and b have bitwise-identical inputs (count, universes, terms), so that one
 * fsmc_fis_fuzzify serves both. */
int fsmc_fis_same_inputs(const fsmc_fis_t *a, const fsmc_fis_t *b);

#ifdef __cplusplus
}
#endif

#endif /* FSMC_FIS_H */
