/*
 * Cost of the combined fuzzy-tuned SMC step (slope + intercept + gain tuners, paper Tables 1-2
 * and Section 4, intercept gate always open: the worst case). Usage:
 *   fsmc_bench_step [n_steps [conventional]]
 * ("conventional": no tuners). Prints ns/step; for an instruction count run
 *   valgrind --tool=callgrind --toggle-collect=fsmc_smc_step ./fsmc_bench_step 10000
 * and divide the Ir total by n_steps.
 */
#include <stdlib.h>
#include <time.h>

#include "test_util.h"

int main(int argc, char **argv)
{
    fsmc_fis_t slope, intercept, gain;
    fsmc_smc_cfg_t cfg = tu_paper_smc().smc;
    fsmc_smc_t c;
    fsmc_ctrl_out_t o;
    long n = (argc > 1) ? atol(argv[1]) : 2000000L;
    long i;
    double acc = 0.0, secs;
    clock_t t0;
    tu_table1(&slope, FSMC_R(2.0), FSMC_R(0.5), FSMC_R(0.1), FSMC_R(0.05), FSMC_CONJ_PRODUCT,
              FSMC_DEFUZZ_WEIGHTED_AVERAGE);
    tu_table2(&intercept, FSMC_R(2.0), FSMC_R(0.5), FSMC_R(0.02));
    tu_gain(&gain, FSMC_R(0.5), FSMC_R(10.0), FSMC_R(20.0), FSMC_R(30.0));
    if (argc <= 2) {
        cfg.slope = &slope;
        cfg.intercept = &intercept;
        cfg.gain = &gain;
        cfg.gating = FSMC_GATE_ALWAYS;
    }
    if (fsmc_smc_init(&c, &cfg) != FSMC_OK) {
        return 1;
    }
    t0 = clock();
    for (i = 0; i < n; ++i) {
        /* sweep the phase plane so every branch of the memberships is exercised */
        const fsmc_real_t z = (fsmc_real_t)(i % 1000) * FSMC_R(0.004);
        const fsmc_real_t w = (fsmc_real_t)((i * 7) % 1000) * FSMC_R(0.001) - FSMC_R(0.5);
        fsmc_smc_step(&c, TU_IN(FSMC_R(0.0), z, w, FSMC_R(2.0), FSMC_R(0.0), FSMC_R(0.0)), &o);
        acc += (double)o.u;
    }
    secs = (double)(clock() - t0) / CLOCKS_PER_SEC;
    printf("fsmc_smc_step (%s, %s): %.1f ns/step over %ld steps (checksum %.6g)\n",
           argc <= 2 ? "3 tuners" : "conventional", sizeof(fsmc_real_t) == 8 ? "double" : "float",
           1e9 * secs / (double)n, n, acc);
    return 0;
}
