/*
 * Replays the golden vectors that scripts/gen_vectors.py generated from the Python reference
 * (runtime/tests/vectors/golden_vectors.h): fuzzy-system outputs; controller step sequences
 * (command and signals) of conventional and fuzzy-tuned SMC in both error conventions, every gating
 * mode, sat and tanh switching; the edge rows of the non-finite rule (docs/architecture.md,
 * "Non-finite values": NaN/Inf first samples with each gating mode, NaN references, huge values,
 * saturation) for those, PID, super-twisting, integral SMC and the cascaded hold, with each step's
 * status; each estimator (decimated samples, dropouts, a NaN first reading, overflow); single RK4
 * steps of the plant; and the metrics. The rows with values a float cannot hold run in double
 * builds only.
 *
 * Tolerances: double builds must match to 1e-12 relative (the operations are those of the Python
 * reference; only libm's tanh may differ from NumPy's in the last bit). Float builds: the inputs
 * are rounded to 24-bit mantissas, and a rounding of ~6e-8 relative in e or e_dot moves a
 * membership by up to ~6e-8 * |x| / width and the control law by the same relative amount times its
 * condition (m_hat * lam * e_dot against c_hat * w|w|, at most ~1e2 here); 2e-4 relative plus 2e-4
 * of the signal's scale covers that with margin while still catching any wrong rule, term or sign
 * (those change outputs by >= 1e-2).
 */
#include <math.h>
#include <stdio.h>

#include "fsmc/fsmc.h"
#include "test_util.h"
#include "vectors/golden_vectors.h"

#ifdef FSMC_USE_FLOAT
#define GV_RTOL 2e-4
#define GV_ATOL_SCALE 2e-4
#else
#define GV_RTOL 1e-12
#define GV_ATOL_SCALE 1e-12
#endif

static void replay_fis(void)
{
    int f, p;
    for (f = 0; f < GV_N_FIS; ++f) {
        const fsmc_fis_t *fis = gv_fis[f];
        double scale = 0.0;
        for (p = 0; p < GV_N_FIS_POINTS; ++p) {
            double y = fabs((double)gv_fis_y[f][p]);
            scale = y > scale ? y : scale;
        }
        TU_CHECK(fsmc_fis_check(fis) == FSMC_OK, "%s rejected by fsmc_fis_check", gv_fis_name[f]);
        for (p = 0; p < GV_N_FIS_POINTS; ++p) {
            const fsmc_real_t *x = gv_fis_x[f] + (size_t)p * (size_t)fis->n_inputs;
            fsmc_real_t y = fsmc_fis_eval(fis, x);
            TU_CLOSE(y, gv_fis_y[f][p], GV_RTOL, GV_ATOL_SCALE * scale);
        }
    }
}

static void replay_controllers(void)
{
    int c, k, j;
    for (c = 0; c < GV_N_CTRL; ++c) {
        fsmc_smc_t ctrl;
        double scale[6] = {0, 0, 0, 0, 0, 0};
        TU_CHECK(fsmc_smc_init(&ctrl, gv_ctrl[c]) == FSMC_OK, "controller %d rejected", c);
        for (k = 0; k < GV_N_STEPS; ++k) {
            for (j = 0; j < 6; ++j) {
                double v = fabs((double)gv_ctrl_out[c][6 * k + j]);
                scale[j] = v > scale[j] ? v : scale[j];
            }
        }
        for (k = 0; k < GV_N_STEPS; ++k) {
            const fsmc_real_t *in = gv_step_in + 6 * k;
            const fsmc_real_t *ex = gv_ctrl_out[c] + 6 * k;
            fsmc_ctrl_out_t out;
            fsmc_status_t st =
                fsmc_smc_step(&ctrl, TU_IN(in[0], in[1], in[2], in[3], in[4], in[5]), &out);
            TU_CHECK(st == FSMC_OK, "controller %d step %d status %d", c, k, (int)st);
            TU_CLOSE(out.u, ex[0], GV_RTOL, GV_ATOL_SCALE * scale[0] + 1e-300);
            TU_CLOSE(out.s, ex[1], GV_RTOL, GV_ATOL_SCALE * scale[1] + 1e-300);
            TU_CLOSE(out.s_nom, ex[2], GV_RTOL, GV_ATOL_SCALE * scale[2] + 1e-300);
            TU_CLOSE(out.lam, ex[3], GV_RTOL, GV_ATOL_SCALE * scale[3] + 1e-300);
            TU_CLOSE(out.gamma, ex[4], GV_RTOL, GV_ATOL_SCALE * scale[4] + 1e-300);
            TU_CLOSE(out.k, ex[5], GV_RTOL, GV_ATOL_SCALE * scale[5] + 1e-300);
        }
    }
}

/* Exact or within tolerance, NaN matching NaN (status mismatches are reported by the callers). */
static void check_row(const char *what, int c, int k, const fsmc_real_t *got, const fsmc_real_t *ex,
                      int n)
{
    int j;
    for (j = 0; j < n; ++j) {
        const double g = (double)got[j], e = (double)ex[j];
        TU_CHECK(tu_close(g, e, GV_RTOL, GV_ATOL_SCALE),
                 "%s %d row %d col %d: %.17g expected %.17g", what, c, k, j, g, e);
    }
}

static void replay_smc_group(const char *what, const fsmc_real_t *in, const int *len, int nseq,
                             const fsmc_real_t *const *outs, const int *const *sts)
{
    int c, q, i, k;
    for (c = 0; c < GV_N_CTRL; ++c) {
        fsmc_smc_t ctrl;
        k = 0;
        for (q = 0; q < nseq; ++q) {
            TU_CHECK(fsmc_smc_init(&ctrl, gv_ctrl[c]) == FSMC_OK, "controller %d", c);
            for (i = 0; i < len[q]; ++i, ++k) {
                const fsmc_real_t *a = in + 6 * k;
                fsmc_ctrl_out_t o;
                fsmc_real_t got[8];
                const fsmc_status_t st =
                    fsmc_smc_step(&ctrl, TU_IN(a[0], a[1], a[2], a[3], a[4], a[5]), &o);
                got[0] = o.u;
                got[1] = o.s;
                got[2] = o.s_nom;
                got[3] = o.lam;
                got[4] = o.gamma;
                got[5] = o.k;
                got[6] = o.u_eq;
                got[7] = o.u_sw;
                TU_CHECK((int)st == sts[c][k], "%s controller %d row %d: status %d, expected %d",
                         what, c, k, (int)st, sts[c][k]);
                check_row(what, c, k, got, outs[c] + 8 * k, 8);
            }
        }
    }
}

/* One baseline (or PID) of gv_bl_cfg: init (its own dt and phi from the configuration's one),
 * step. */
typedef struct {
    fsmc_pid_t pid;
    fsmc_stsmc_t st;
    fsmc_ismc_t ismc;
    fsmc_cascade_t cas;
} bl_obj;

static fsmc_status_t bl_init(bl_obj *o, const fsmc_sim_ctrl_cfg_t *cfg)
{
    fsmc_pid_cfg_t pid = cfg->pid;
    fsmc_stsmc_cfg_t st = cfg->stsmc;
    fsmc_ismc_cfg_t ismc = cfg->ismc;
    fsmc_cascade_cfg_t cas = cfg->cascade;
    pid.dt = st.dt = ismc.dt = cas.dt = cfg->dt;
    ismc.phi = cfg->phi;
    switch (cfg->kind) {
    case FSMC_CTRL_PID:
        return fsmc_pid_init(&o->pid, &pid);
    case FSMC_CTRL_STSMC:
        return fsmc_stsmc_init(&o->st, &st);
    case FSMC_CTRL_ISMC:
        return fsmc_ismc_init(&o->ismc, &ismc);
    default:
        return fsmc_cascade_init(&o->cas, &cas);
    }
}

static fsmc_status_t bl_step(bl_obj *o, int32_t kind, const fsmc_real_t *a, fsmc_real_t got[12])
{
    const fsmc_ctrl_in_t *in = TU_IN(a[0], a[1], a[2], a[3], a[4], a[5]);
    fsmc_ctrl_out_t b;
    fsmc_status_t st;
    int j;
    if (kind == FSMC_CTRL_PID) { /* the vectors hold the PID's command only */
        st = fsmc_pid_step(&o->pid, in, &b);
        got[0] = b.u;
        for (j = 1; j < 12; ++j) {
            got[j] = (fsmc_real_t)NAN;
        }
        return st;
    }
    if (kind == FSMC_CTRL_STSMC) {
        st = fsmc_stsmc_step(&o->st, in, &b);
    } else if (kind == FSMC_CTRL_ISMC) {
        st = fsmc_ismc_step(&o->ismc, in, &b);
    } else {
        st = fsmc_cascade_step(&o->cas, in, &b);
    }
    got[0] = b.u;
    got[1] = b.s;
    got[2] = b.s_nom;
    got[3] = b.lam;
    got[4] = b.gamma;
    got[5] = b.k;
    got[6] = b.u_eq;
    got[7] = b.u_sw;
    got[8] = b.v;
    got[9] = b.integral;
    got[10] = b.w_d;
    got[11] = b.u_ff;
    TU_CHECK(b.nonfinite == ((st == FSMC_ERR_NONFINITE) ? FSMC_R(1.0) : FSMC_R(0.0)),
             "nonfinite flag and status agree");
    return st;
}

/* The same rows through the simulator's dispatcher (fsmc_sim_ctrl_replay): command and status. */
static void replay_dispatch(const fsmc_sim_ctrl_cfg_t *cfg, const fsmc_real_t *in, int n,
                            const fsmc_real_t *ex, const int *ex_st, const char *name)
{
    fsmc_real_t out[16 * FSMC_REPLAY_N_COLS];
    int32_t st[16];
    int k;
    if (n > 16) {
        return; /* the edge sequences are short; the finite rows are checked above */
    }
    TU_CHECK(fsmc_sim_ctrl_replay(cfg, n, in, out, st) == FSMC_OK, "%s replay", name);
    for (k = 0; k < n; ++k) {
        TU_CHECK(st[k] == ex_st[k], "%s replay row %d: status %d, expected %d", name, k,
                 (int)st[k], ex_st[k]);
        TU_CLOSE(out[k * FSMC_REPLAY_N_COLS + FSMC_REPLAY_U], ex[12 * k], GV_RTOL, GV_ATOL_SCALE);
    }
}

static void replay_bl_group(const char *what, const fsmc_real_t *in, const int *len, int nseq,
                            const fsmc_real_t *const *outs, const int *const *sts)
{
    int c, q, i, k;
    for (c = 0; c < GV_N_BL; ++c) {
        const fsmc_sim_ctrl_cfg_t *cfg = &gv_bl_cfg[c];
        bl_obj obj;
        k = 0;
        for (q = 0; q < nseq; ++q) {
            TU_CHECK(bl_init(&obj, cfg) == FSMC_OK, "%s rejected", gv_bl_name[c]);
            for (i = 0; i < len[q]; ++i, ++k) {
                fsmc_real_t got[12];
                const fsmc_status_t st = bl_step(&obj, cfg->kind, in + 6 * k, got);
                TU_CHECK((int)st == sts[c][k], "%s %s row %d: status %d, expected %d", what,
                         gv_bl_name[c], k, (int)st, sts[c][k]);
                /* PID has no signals in C: its command only */
                check_row(gv_bl_name[c], c, k, got, outs[c] + 12 * k,
                          cfg->kind == FSMC_CTRL_PID ? 1 : 12);
            }
            replay_dispatch(cfg, in + 6 * (k - len[q]), len[q], outs[c] + 12 * (k - len[q]),
                            sts[c] + (k - len[q]), gv_bl_name[c]);
        }
    }
}

static void replay_est_group(const char *what, const fsmc_real_t *in, const int *len, int nseq,
                             const fsmc_real_t *const *outs, const int *const *sts)
{
    int c, q, i, k;
    for (c = 0; c < GV_N_EST; ++c) {
        fsmc_est_t est;
        k = 0;
        for (q = 0; q < nseq; ++q) {
            TU_CHECK(fsmc_est_init(&est, &gv_est_cfg[c]) == FSMC_OK, "estimator %d", c);
            for (i = 0; i < len[q]; ++i, ++k) {
                const fsmc_real_t *a = in + 3 * k;
                fsmc_est_out_t o;
                fsmc_real_t got[6];
                const fsmc_status_t st =
                    fsmc_est_step(&est, a[0], a[1] != FSMC_R(0.0) ? 1 : 0, a[2], &o);
                got[0] = o.z_hat;
                got[1] = o.w_hat;
                got[2] = o.innovation;
                got[3] = o.nis;
                got[4] = o.x2;
                got[5] = o.w_std;
                TU_CHECK((int)st == sts[c][k], "%s estimator %d row %d: status %d, expected %d",
                         what, c, k, (int)st, sts[c][k]);
                check_row(what, c, k, got, outs[c] + 6 * k, 6);
            }
        }
    }
}

static void replay_rk4(const char *what, int n, const fsmc_real_t *in, const fsmc_real_t *out,
                       const fsmc_plant_t *plant, const fsmc_dist_t *dist, size_t stride)
{
    int c;
    for (c = 0; c < n; ++c) {
        const fsmc_real_t *a = in + 10 * c; /* tau t h u d m_off v_c z w u_a */
        const fsmc_plant_t *p = (const fsmc_plant_t *)((const char *)plant + stride * (size_t)c);
        const fsmc_dist_t *d = (const fsmc_dist_t *)((const char *)dist + stride * (size_t)c);
        fsmc_plant_held_t held;
        fsmc_real_t x[3];
        held.d_held = a[4];
        held.m_off = a[5];
        held.v_c = a[6];
        x[0] = a[7];
        x[1] = a[8];
        x[2] = a[9];
        fsmc_plant_rk4_ex(p, d, a[0], a[1], a[2], a[3], &held, x);
        check_row(what, c, 0, x, out + 3 * c, 3);
    }
}

static void replay_metrics(void)
{
    int c, i, k = 0;
    for (c = 0; c < GV_MET_N; ++c) {
        const fsmc_real_t *cfg = gv_met_cfg + 3 * c; /* dt phi diverged */
        fsmc_metrics_acc_t acc;
        fsmc_sim_metrics_t m;
        fsmc_real_t got[15];
        fsmc_metrics_init(&acc, cfg[0], cfg[1], &gv_met_ref[c]);
        for (i = 0; i < gv_met_len[c]; ++i, ++k) {
            const fsmc_real_t *a = gv_met_in + 6 * k; /* z z_d w u s s_nom */
            fsmc_metrics_push(&acc, a[0], a[1], a[2], a[3], a[3], a[4], a[5]);
        }
        fsmc_metrics_finish(&acc, cfg[2] != FSMC_R(0.0) ? 1 : 0, &m);
        got[0] = m.t_reach;
        got[1] = m.t_reach_nominal;
        got[2] = m.t_band;
        got[3] = m.t_settle;
        got[4] = m.overshoot_pct;
        got[5] = m.iae;
        got[6] = m.ise;
        got[7] = m.itae;
        got[8] = m.rms_after_reach;
        got[9] = m.max_error_after_reach;
        got[10] = m.effort;
        got[11] = m.chattering;
        got[12] = m.reversals;
        got[13] = m.u_peak;
        got[14] = m.w_peak;
        TU_CHECK(m.status == gv_met_status[c], "metrics %d: status %d, expected %d", c,
                 (int)m.status, gv_met_status[c]);
        check_row("metrics", c, 0, got, gv_met_out + 15 * c, 15);
    }
}

int main(void)
{
    replay_fis();
    replay_controllers();
    replay_smc_group("edge", gv_edge_in, gv_edge_len, GV_EDGE_NSEQ, gv_edge_ctrl_out,
                     gv_edge_ctrl_st);
    replay_bl_group("finite", gv_fin_in, gv_fin_len, GV_FIN_NSEQ, gv_bl_fin_out, gv_bl_fin_st);
    replay_bl_group("edge", gv_edge_in, gv_edge_len, GV_EDGE_NSEQ, gv_bl_edge_out, gv_bl_edge_st);
    replay_est_group("est", gv_est_in, gv_est_len, GV_EST_NSEQ, gv_est_out, gv_est_st);
    replay_rk4("rk4", GV_RK4_N, gv_rk4_in, gv_rk4_out, &gv_rk4_model[0].plant,
               &gv_rk4_model[0].dist, sizeof gv_rk4_model[0]);
    replay_metrics();
#ifndef FSMC_USE_FLOAT
    replay_smc_group("huge", gv_huge_in, gv_huge_len, GV_HUGE_NSEQ, gv_huge_ctrl_out,
                     gv_huge_ctrl_st);
    replay_bl_group("huge", gv_huge_in, gv_huge_len, GV_HUGE_NSEQ, gv_bl_huge_out, gv_bl_huge_st);
    replay_est_group("est-huge", gv_esthuge_in, gv_esthuge_len, GV_ESTHUGE_NSEQ, gv_esthuge_out,
                     gv_esthuge_st);
    replay_rk4("rk4-huge", GV_RK4HUGE_N, gv_rk4huge_in, gv_rk4huge_out, &gv_rk4huge_model[0].plant,
               &gv_rk4huge_model[0].dist, sizeof gv_rk4huge_model[0]);
#endif
    return tu_summary("vectors");
}
