/*
 * Replays the golden vectors that scripts/gen_vectors.py generated from the Python reference
 * (runtime/tests/vectors/golden_vectors.h): fuzzy-system outputs, and controller step sequences
 * (command and signals) of conventional and fuzzy-tuned SMC in both error conventions, every gating
 * mode, sat and tanh switching.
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
            fsmc_smc_out_t out;
            fsmc_status_t st = fsmc_smc_step(&ctrl, in[0], in[1], in[2], in[3], in[4], in[5], &out);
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

int main(void)
{
    replay_fis();
    replay_controllers();
    return tu_summary("vectors");
}
