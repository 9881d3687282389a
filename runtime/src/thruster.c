/* Thruster curve and its inverse (fsmc/thruster.h; the Python statement:
 * fuzzysmc.vehicles.curve.ThrusterCurve, operation for operation). */
#include "fsmc/thruster.h"

static fsmc_real_t fsmc_clamp_(fsmc_real_t x, fsmc_real_t lo, fsmc_real_t hi)
{
    x = (x < lo) ? lo : x; /* min(max(x, lo), hi), NaN kept */
    return (x > hi) ? hi : x;
}

/* i: last index with grid[i] <= x, clamped to [0, n - 2] (n >= 2); x already clamped. */
static int64_t fsmc_interval_(const fsmc_real_t *grid, int64_t n, fsmc_real_t x)
{
    int64_t lo = 0, hi = n; /* count of grid[k] <= x by bisection (grid strictly increasing) */
    while (lo < hi) {
        const int64_t mid = lo + (hi - lo) / 2;
        if (grid[mid] <= x) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    lo = lo - 1;
    if (lo < 0) {
        lo = 0;
    }
    if (lo > n - 2) {
        lo = n - 2;
    }
    return lo;
}

/* Voltage interval i, the next row hi and the weight a of supply voltage v. */
static void fsmc_curve_volt_(const fsmc_curve_t *cv, fsmc_real_t v, int64_t *i, int64_t *hi,
                             fsmc_real_t *a)
{
    const fsmc_real_t *g = cv->volt;
    fsmc_real_t vv;
    if (cv->n_volt < 2) {
        *i = *hi = 0;
        *a = FSMC_R(0.0);
        return;
    }
    vv = fsmc_clamp_(v, g[0], g[cv->n_volt - 1]);
    *i = fsmc_interval_(g, cv->n_volt, vv);
    *hi = *i + 1;
    *a = (vv - g[*i]) / (g[*i + 1] - g[*i]);
}

fsmc_real_t fsmc_curve_thrust(const fsmc_curve_t *curve, fsmc_real_t c, fsmc_real_t v)
{
    const fsmc_real_t *g, *t;
    fsmc_real_t cc, b, a, t_lo, t_hi;
    int64_t i, hi, j, n;
    if (curve == 0 || curve->n_cmd < 2 || curve->cmd == 0 || curve->thrust == 0) {
        return c;
    }
    if (c != c || v != v) {
        return (fsmc_real_t)NAN;
    }
    n = curve->n_cmd;
    g = curve->cmd;
    t = curve->thrust;
    cc = fsmc_clamp_(c, g[0], g[n - 1]);
    j = fsmc_interval_(g, n, cc);
    b = (cc - g[j]) / (g[j + 1] - g[j]);
    fsmc_curve_volt_(curve, v, &i, &hi, &a);
    t_lo = t[i * n + j] + b * (t[i * n + j + 1] - t[i * n + j]);
    t_hi = t[hi * n + j] + b * (t[hi * n + j + 1] - t[hi * n + j]);
    return t_lo + a * (t_hi - t_lo);
}

fsmc_real_t fsmc_curve_command(const fsmc_curve_t *curve, fsmc_real_t f, fsmc_real_t v,
                               fsmc_real_t blend)
{
    const fsmc_real_t *g, *t;
    fsmc_real_t a, r_first, r_last, r0, r1, den, frac, c_star, mag;
    int64_t i, hi, j, n, below = 0, at_or_below = 0, lo;
    if (curve == 0 || curve->n_cmd < 2 || curve->cmd == 0 || curve->thrust == 0) {
        return f;
    }
    if (f != f || v != v) {
        return (fsmc_real_t)NAN;
    }
    n = curve->n_cmd;
    g = curve->cmd;
    t = curve->thrust;
    fsmc_curve_volt_(curve, v, &i, &hi, &a);
#define FSMC_ROW_(k) (t[i * n + (k)] + a * (t[hi * n + (k)] - t[i * n + (k)]))
    r_first = FSMC_ROW_(0);
    r_last = FSMC_ROW_(n - 1);
    f = (f < r_first) ? r_first : f; /* min(max(f, r_0), r_last) */
    f = (f > r_last) ? r_last : f;
    if (f == FSMC_R(0.0)) {
        return FSMC_R(0.0);
    }
    for (j = 0; j < n; ++j) { /* counts over the whole row, as the Python statement */
        const fsmc_real_t r = FSMC_ROW_(j);
        below += (r < f) ? 1 : 0;
        at_or_below += (r <= f) ? 1 : 0;
    }
    if (f > FSMC_R(0.0)) {
        lo = below; /* first j with r_j >= f, clamped to [1, n - 1], minus one */
        lo = (lo < 1) ? 1 : ((lo > n - 1) ? n - 1 : lo);
        lo = lo - 1;
    } else {
        lo = at_or_below - 1; /* last j with r_j <= f, clamped to [0, n - 2] */
        lo = (lo < 0) ? 0 : ((lo > n - 2) ? n - 2 : lo);
    }
    r0 = FSMC_ROW_(lo);
    r1 = FSMC_ROW_(lo + 1);
#undef FSMC_ROW_
    den = r1 - r0;
    frac = (den > FSMC_R(0.0)) ? (f - r0) / den : FSMC_R(0.0);
    c_star = g[lo] + frac * (g[lo + 1] - g[lo]);
    mag = FSMC_FABS(f);
    if (blend > FSMC_R(0.0) && mag < blend) {
        c_star = c_star * (mag / blend);
    }
    return c_star;
}
