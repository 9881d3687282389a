/*
 * A minimal hand-written C closed loop of the paper's depth controller, without the fsmc runtime:
 * the baseline of benchmark (b). It is what one would write for exactly this case: the 3-term
 * partitions of Tables 1-2 and of the gain rules as two-line formulas, the 9 + 9 + 3 rules as
 * loops, the plant of Eq. (11) with RK4 and the command held over the period (10 sub-steps of
 * 1 ms per 10 ms control period), the held noise read from a file. It records z, w, z_d, u, s,
 * lam, gamma and k for every control step, like a simulation would.
 *
 * The arithmetic is that of docs/architecture.md in the same order, so its trajectory equals
 * fuzzysmc's to the last bit (the benchmark checks the final depth).
 *
 *   handwritten_loop smc|fsmc N_STEPS NOISE_FILE HOLD_STEPS [REPEAT]
 * prints: best_seconds z_last checksum (z_last: the depth logged at the last control step)
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define DT 0.01     /* s, control period */
#define SUB 10      /* RK4 sub-steps per period */
#define MASS 50.0   /* kg */
#define DAMP 250.0  /* kg/m */
#define LAM0 0.2    /* 1/s */
#define K0 20.0     /* N */
#define PHI 0.01    /* m/s */
#define Z_FINAL 10.0 /* m, step reference from 0 at t = 0 */

/* memberships of the N/Z/P partition of [-r, r] (shoulders outside, triangle inside) */
static void part3(double x, double r, double mu[3])
{
    x = (x < -r) ? -r : ((x > r) ? r : x);
    if (x < 0.0) {
        mu[0] = (0.0 - x) / (0.0 - -r);
        mu[1] = (x - -r) / (0.0 - -r);
        mu[2] = 0.0;
    } else {
        mu[0] = 0.0;
        mu[1] = (r - x) / (r - 0.0);
        mu[2] = (x - 0.0) / (r - 0.0);
    }
}

static const double LAM_OUT[9] = {0.1, 0.15, 0.2, 0.15, 0.2, 0.25, 0.2, 0.25, 0.3}; /* Table 1 */
static const double GAM_OUT[9] = {0.5, 0.3333333333333333, 0.16666666666666666,
                                  0.3333333333333333, 0.0, -0.3333333333333333,
                                  -0.16666666666666666, -0.3333333333333333, -0.5}; /* Table 2 */
static const double K_OUT[3] = {10.0, 20.0, 30.0};

/* weighted average of the 9 rules (e term i, e_dot term j) -> out[3 j + i], min conjunction */
static double table9(const double me[3], const double md[3], const double out[9], double dflt)
{
    double num = 0.0, den = 0.0;
    int i, j;
    for (j = 0; j < 3; ++j) {
        for (i = 0; i < 3; ++i) {
            const double w = (md[j] < me[i]) ? md[j] : me[i];
            num = num + w * out[3 * j + i];
            den = den + w;
        }
    }
    return (den == 0.0) ? dflt : num / den;
}

static double deriv_w(double w, double u, double d) { return (u - DAMP * w * fabs(w) - d) / MASS; }

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    int fuzzy, rep, repeat;
    long n, k, i, hold, n_noise = 0, cap = 1024;
    double *noise, *rec, best = 1e300, z = 0.0, sum = 0.0;
    FILE *f;
    if (argc < 5) {
        fprintf(stderr, "usage: %s smc|fsmc N_STEPS NOISE_FILE HOLD_STEPS [REPEAT]\n", argv[0]);
        return 2;
    }
    fuzzy = argv[1][0] == 'f';
    n = atol(argv[2]);
    hold = atol(argv[4]);
    repeat = (argc > 5) ? atoi(argv[5]) : 3;
    noise = malloc((size_t)cap * sizeof *noise);
    f = fopen(argv[3], "rb");
    if (f == NULL || noise == NULL) {
        return 2;
    }
    for (;;) {
        if (n_noise == cap) {
            cap *= 2;
            noise = realloc(noise, (size_t)cap * sizeof *noise);
        }
        if (fread(noise + n_noise, sizeof *noise, 1, f) != 1) {
            break;
        }
        ++n_noise;
    }
    fclose(f);
    rec = malloc((size_t)n * 8 * sizeof *rec);
    if (rec == NULL || n_noise < (n * SUB - 1) / hold + 1) {
        return 2;
    }
    for (rep = 0; rep < repeat; ++rep) {
        const double h = DT / (double)SUB, h2 = h / 2.0, h6 = h / 6.0;
        double w = 0.0, t0;
        z = 0.0;
        t0 = now();
        for (k = 0; k < n; ++k) {
            const double z_d = Z_FINAL, zd_dot = 0.0, zd_ddot = 0.0;
            const double e = 1.0 * (z - z_d), e_dot = 1.0 * (w - zd_dot);
            double lam = LAM0, gamma = 0.0, kk = K0, s, sat, u;
            if (fuzzy) {
                double me[3], md[3], ms[3], num, den;
                part3(e, 10.0, me);
                part3(e_dot, 2.0, md);
                lam = table9(me, md, LAM_OUT, 0.2);
                if (e * e_dot > 0.0) { /* intercept gate: 1st/3rd quadrant */
                    gamma = table9(me, md, GAM_OUT, 0.0);
                }
                s = e_dot + lam * e + gamma;
                part3(s, 2.0, ms);
                num = 0.0;
                den = 0.0;
                for (i = 0; i < 3; ++i) {
                    num = num + ms[i] * K_OUT[i];
                    den = den + ms[i];
                }
                kk = (den == 0.0) ? 20.0 : num / den;
            } else {
                s = e_dot + lam * e + gamma;
            }
            sat = s / PHI;
            sat = (sat < -1.0) ? -1.0 : ((sat > 1.0) ? 1.0 : sat);
            u = (DAMP * w * fabs(w) + 0.0 + MASS * (zd_ddot - 1.0 * lam * e_dot)) + (-1.0 * kk) * sat;
            rec[8 * k + 0] = z;
            rec[8 * k + 1] = w;
            rec[8 * k + 2] = z_d;
            rec[8 * k + 3] = u;
            rec[8 * k + 4] = s;
            rec[8 * k + 5] = lam;
            rec[8 * k + 6] = gamma;
            rec[8 * k + 7] = kk;
            for (i = 0; i < SUB; ++i) { /* RK4, command and noise held */
                const double d = 0.0 + noise[(k * SUB + i) / hold];
                const double k1 = deriv_w(w, u, d);
                const double w2 = w + h2 * k1;
                const double k2 = deriv_w(w2, u, d);
                const double w3 = w + h2 * k2;
                const double k3 = deriv_w(w3, u, d);
                const double w4 = w + h * k3;
                const double k4 = deriv_w(w4, u, d);
                z = z + h6 * (w + 2.0 * w2 + 2.0 * w3 + w4);
                w = w + h6 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            }
        }
        t0 = now() - t0;
        best = (t0 < best) ? t0 : best;
    }
    for (k = 0; k < n; ++k) {
        sum += rec[8 * k + 3];
    }
    z = rec[8 * (n - 1)];
    printf("%.9g %.17g %.17g\n", best, z, sum);
    free(rec);
    free(noise);
    return 0;
}
