/*
 * Online metrics (docs/architecture.md "Metrics"): one pass over the valid samples, sums in
 * sample order, so that a 1e5-run study needs no stored traces. e_k = z_k - z_d,k [m] and u_k is
 * the saturated command u_s [N]; t_k = k dt.
 */
#include "fsmc/sim.h"

void fsmc_metrics_init(fsmc_metrics_acc_t *acc, fsmc_real_t dt, fsmc_real_t phi,
                       const fsmc_ref_t *ref)
{
    const fsmc_real_t nan = (fsmc_real_t)NAN;
    const fsmc_real_t delta = ref->z_final - ref->z_start;
    acc->dt = dt;
    acc->phi = phi;
    acc->band = FSMC_R(0.02) * fsmc_ref_scale(ref); /* m, 2 % band */
    acc->is_step = (ref->kind != FSMC_REF_SINE) ? 1 : 0;
    acc->sgn_delta = (delta > FSMC_R(0.0)) ? FSMC_R(1.0)
                                           : ((delta < FSMC_R(0.0)) ? FSMC_R(-1.0) : FSMC_R(0.0));
    acc->z_final = ref->z_final;
    acc->abs_delta = FSMC_FABS(delta);
    acc->reached = 0;
    acc->reached_nominal = 0;
    acc->banded = 0;
    acc->n = 0;
    acc->last_out = -1;
    acc->n_after = 0;
    acc->t_reach = nan;
    acc->t_reach_nominal = nan;
    acc->t_band = nan;
    acc->sum_abs_e = FSMC_R(0.0);
    acc->sum_sq_e = FSMC_R(0.0);
    acc->sum_t_abs_e = FSMC_R(0.0);
    acc->sum_abs_u = FSMC_R(0.0);
    acc->sum_du = FSMC_R(0.0);
    acc->u_last = FSMC_R(0.0);
    acc->sum_sq_after = FSMC_R(0.0);
    acc->max_after = FSMC_R(0.0);
    acc->os_max = FSMC_R(0.0);
    acc->u_peak = FSMC_R(0.0);
    acc->w_peak = FSMC_R(0.0);
    acc->thrust_sign = 0;
    acc->n_reversals = 0;
}

void fsmc_metrics_push(fsmc_metrics_acc_t *acc, fsmc_real_t z, fsmc_real_t z_d, fsmc_real_t w,
                       fsmc_real_t u_s, fsmc_real_t u_a, fsmc_real_t s, fsmc_real_t s_nom)
{
    const int32_t sgn = (u_a > FSMC_R(0.0)) ? 1 : ((u_a < FSMC_R(0.0)) ? -1 : 0);
    const fsmc_real_t t = (fsmc_real_t)acc->n * acc->dt; /* s */
    const fsmc_real_t e = z - z_d;                        /* m */
    const fsmc_real_t ae = FSMC_FABS(e);
    const fsmc_real_t au = FSMC_FABS(u_s);
    const fsmc_real_t aw = FSMC_FABS(w);
    const fsmc_real_t esq = e * e;

    if (!acc->reached && FSMC_FABS(s) <= acc->phi) {
        acc->reached = 1;
        acc->t_reach = t;
    }
    if (!acc->reached_nominal && FSMC_FABS(s_nom) <= acc->phi) {
        acc->reached_nominal = 1;
        acc->t_reach_nominal = t;
    }
    if (ae <= acc->band) {
        if (!acc->banded) {
            acc->banded = 1;
            acc->t_band = t;
        }
    } else {
        acc->last_out = acc->n;
    }
    if (acc->is_step) {
        const fsmc_real_t os = acc->sgn_delta * (z - acc->z_final);
        acc->os_max = (os > acc->os_max) ? os : acc->os_max;
    }
    acc->sum_abs_e = acc->sum_abs_e + ae;
    acc->sum_sq_e = acc->sum_sq_e + esq;
    acc->sum_t_abs_e = acc->sum_t_abs_e + t * ae;
    acc->sum_abs_u = acc->sum_abs_u + au;
    if (acc->n > 0) {
        acc->sum_du = acc->sum_du + FSMC_FABS(u_s - acc->u_last);
    }
    acc->u_last = u_s;
    if (sgn != 0) {
        if (acc->thrust_sign != 0 && sgn != acc->thrust_sign) {
            acc->n_reversals = acc->n_reversals + 1;
        }
        acc->thrust_sign = sgn;
    }
    if (acc->reached) {
        acc->sum_sq_after = acc->sum_sq_after + esq;
        acc->max_after = (ae > acc->max_after) ? ae : acc->max_after;
        acc->n_after = acc->n_after + 1;
    }
    acc->u_peak = (au > acc->u_peak) ? au : acc->u_peak;
    acc->w_peak = (aw > acc->w_peak) ? aw : acc->w_peak;
    acc->n = acc->n + 1;
}

void fsmc_metrics_finish(const fsmc_metrics_acc_t *acc, int32_t diverged,
                         fsmc_sim_metrics_t *out)
{
    const fsmc_real_t nan = (fsmc_real_t)NAN;
    const fsmc_real_t dt = acc->dt;
    if (acc->n == 0) {
        out->t_reach = out->t_reach_nominal = out->t_band = out->t_settle = nan;
        out->overshoot_pct = out->iae = out->ise = out->itae = nan;
        out->rms_after_reach = out->max_error_after_reach = nan;
        out->effort = out->chattering = out->u_peak = out->w_peak = nan;
        out->reversals = nan;
        out->status = diverged ? FSMC_METRIC_DIVERGED : FSMC_METRIC_NEVER_REACHED;
        return;
    }
    out->t_reach = acc->t_reach;
    out->t_reach_nominal = acc->t_reach_nominal;
    out->t_band = acc->t_band;
    if (acc->last_out < 0) {
        out->t_settle = FSMC_R(0.0);
    } else if (acc->last_out == acc->n - 1) {
        out->t_settle = nan;
    } else {
        out->t_settle = (fsmc_real_t)(acc->last_out + 1) * dt;
    }
    /* 100 max(0, max_k sgn(D)(z_k - z_final)) / |D|; 0/0 = NaN for a zero step */
    out->overshoot_pct = acc->is_step ? FSMC_R(100.0) * acc->os_max / acc->abs_delta : nan;
    out->iae = acc->sum_abs_e * dt;
    out->ise = acc->sum_sq_e * dt;
    out->itae = acc->sum_t_abs_e * dt;
    if (acc->reached) {
        out->rms_after_reach = FSMC_SQRT(acc->sum_sq_after / (fsmc_real_t)acc->n_after);
        out->max_error_after_reach = acc->max_after;
    } else {
        out->rms_after_reach = nan;
        out->max_error_after_reach = nan;
    }
    out->effort = acc->sum_abs_u * dt;
    out->chattering = acc->sum_du / ((fsmc_real_t)acc->n * dt);
    out->reversals = FSMC_R(60.0) * (fsmc_real_t)acc->n_reversals / ((fsmc_real_t)acc->n * dt);
    out->u_peak = acc->u_peak;
    out->w_peak = acc->w_peak;
    if (diverged) {
        out->status = FSMC_METRIC_DIVERGED;
    } else if (!acc->reached) {
        out->status = FSMC_METRIC_NEVER_REACHED;
    } else {
        out->status = FSMC_METRIC_OK;
    }
}
