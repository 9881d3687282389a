/*
 * fsmc/sim_metrics.h - the metrics of a run (docs/architecture.md, "Metrics") and their online
 * accumulator.
 * Part of fsmc/sim.h (host-only simulation, library fsmc_sim); include fsmc/sim.h.
 */
#ifndef FSMC_SIM_METRICS_H
#define FSMC_SIM_METRICS_H

#include "fsmc/sim_model.h"
#include "fsmc/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- metrics */

typedef enum {
    FSMC_METRIC_OK = 0,
    FSMC_METRIC_NEVER_REACHED = 1,
    FSMC_METRIC_DIVERGED = 2
} fsmc_metric_status_t;

/* Metrics of docs/architecture.md over the valid samples; NaN for times that never happen. */
typedef struct {
    fsmc_real_t t_reach;               /* s, first t_k with |s_k| <= phi */
    fsmc_real_t t_reach_nominal;       /* s, same on s_nom */
    fsmc_real_t t_band;                /* s, first t_k with |e_k| <= 0.02 scale */
    fsmc_real_t t_settle;              /* s, t after the last sample outside the band */
    fsmc_real_t overshoot_pct;         /* %, steps only (NaN for the sine) */
    fsmc_real_t iae;                   /* m s */
    fsmc_real_t ise;                   /* m^2 s */
    fsmc_real_t itae;                  /* m s^2 */
    fsmc_real_t rms_after_reach;       /* m */
    fsmc_real_t max_error_after_reach; /* m */
    fsmc_real_t effort;                /* N s, sum |u_s| dt */
    fsmc_real_t chattering;            /* N/s, sum_{k>=1} |u_k - u_{k-1}| / (n dt) */
    fsmc_real_t reversals;             /* 1/min, sign changes of the produced thrust u_a (zeros
                                          skipped) x 60 / (n dt) */
    fsmc_real_t u_peak;                /* N */
    fsmc_real_t w_peak;                /* m/s */
    int32_t status;                    /* fsmc_metric_status_t */
} fsmc_sim_metrics_t;

/* Online accumulator: push the valid samples in order, then finish. The result equals the
 * metrics computed from the full trace with sequential sums in sample order. */
typedef struct {
    fsmc_real_t dt, phi, band, sgn_delta, z_final, abs_delta;
    int32_t is_step;
    int32_t reached, reached_nominal, banded;
    int64_t n;        /* samples pushed */
    int64_t last_out; /* index of the last sample outside the band, -1 if none */
    int64_t n_after;  /* samples with k >= k_reach */
    fsmc_real_t t_reach, t_reach_nominal, t_band;
    fsmc_real_t sum_abs_e, sum_sq_e, sum_t_abs_e, sum_abs_u, sum_du, u_last;
    fsmc_real_t sum_sq_after, max_after, os_max, u_peak, w_peak;
    int32_t thrust_sign; /* sign of the last non-zero produced thrust, 0 before one */
    int64_t n_reversals; /* its changes */
} fsmc_metrics_acc_t;

/* phi [m/s] is the controller's boundary layer (NaN for PID: t_reach never happens). */
void fsmc_metrics_init(fsmc_metrics_acc_t *acc, fsmc_real_t dt, fsmc_real_t phi,
                       const fsmc_ref_t *ref);
/* u_a [N] is the produced (logged, applied) thrust of the sample: its reversals. */
void fsmc_metrics_push(fsmc_metrics_acc_t *acc, fsmc_real_t z, fsmc_real_t z_d, fsmc_real_t w,
                       fsmc_real_t u_s, fsmc_real_t u_a, fsmc_real_t s, fsmc_real_t s_nom);
void fsmc_metrics_finish(const fsmc_metrics_acc_t *acc, int32_t diverged,
                         fsmc_sim_metrics_t *out);

#ifdef __cplusplus
}
#endif

#endif /* FSMC_SIM_METRICS_H */
