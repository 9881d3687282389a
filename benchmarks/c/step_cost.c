/*
 * Embedded cost driver of benchmark (d): the controller of an export-c configuration (the paper's
 * three tuners) stepped through a sweep of the phase plane.
 *
 *   step_cost fsmc N     combined FSMC, intercept gate forced open (worst case: 9 + 9 + 3 rules)
 *   step_cost smc N      conventional SMC (tuners off)
 *   step_cost sizes      print the struct sizes (bytes)
 * The stepping modes use no stdio and no heap (valgrind's memcheck then reports 0 allocations for
 * the whole program); count instructions with
 *   valgrind --tool=callgrind --toggle-collect=fsmc_smc_step step_cost fsmc N
 * The exit status carries a checksum bit so that the loop cannot be optimised away.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_config.h"

int main(int argc, char **argv)
{
    fsmc_smc_cfg_t cfg = bench_smc_cfg;
    fsmc_smc_t ctrl;
    fsmc_ctrl_in_t in = {FSMC_R(0.0), FSMC_R(0.0), FSMC_R(0.0), FSMC_R(10.0), FSMC_R(0.0),
                         FSMC_R(0.0)};
    fsmc_ctrl_out_t out;
    double acc = 0.0;
    long i, n;
    if (argc > 1 && strcmp(argv[1], "sizes") == 0) {
        printf("fsmc_fis_t %u\nfsmc_smc_cfg_t %u\nfsmc_smc_t %u\nfsmc_ctrl_out_t %u\n"
               "fsmc_fis_mu_t %u\nfsmc_pid_t %u\n",
               (unsigned)sizeof(fsmc_fis_t), (unsigned)sizeof(fsmc_smc_cfg_t),
               (unsigned)sizeof(fsmc_smc_t), (unsigned)sizeof(fsmc_ctrl_out_t),
               (unsigned)sizeof(fsmc_fis_mu_t), (unsigned)sizeof(fsmc_pid_t));
        return 0;
    }
    if (argc < 3) {
        return 2;
    }
    n = atol(argv[2]);
    if (strcmp(argv[1], "smc") == 0) {
        cfg.slope = 0;
        cfg.intercept = 0;
        cfg.gain = 0;
    } else {
        cfg.gating = FSMC_GATE_ALWAYS;
    }
    if (fsmc_smc_init(&ctrl, &cfg) != FSMC_OK) {
        return 2;
    }
    for (i = 0; i < n; ++i) { /* sweep e over [-12, 12] m and e_dot over [-2.5, 2.5] m/s */
        in.z = (fsmc_real_t)(i % 1000) * FSMC_R(0.024) - FSMC_R(2.0);
        in.w = (fsmc_real_t)((i * 7) % 1000) * FSMC_R(0.005) - FSMC_R(2.5);
        (void)fsmc_smc_step(&ctrl, &in, &out);
        acc += (double)out.u;
    }
    return (acc > 0.0) ? 0 : 1;
}
