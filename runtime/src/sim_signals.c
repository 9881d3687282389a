/*
 * sim_signals.c - which logged signals (fsmc_signal_t) each controller kind and each estimator
 * kind fills, and the names the estimators give them (fsmc/sim.h, "Signals of each kind").
 * This table is the one statement of that fact: the Python binding reads it (fuzzysmc.native)
 * to name the signals of a C result, and tests/parity/test_signal_sets.py checks it against
 * the Python reference controllers and estimators and against what fsmc_sim_batch writes.
 */
#include "fsmc/sim.h"

/* every signal has its bit in a uint64_t */
typedef char fsmc_sim_signals_fit_[(FSMC_SIM_N_SIGNALS <= 64) ? 1 : -1];

#define FSMC_BIT_(sig) ((uint64_t)1 << (sig))
/* the signals of the sliding-mode law (fsmc_ctrl_out_t from s to u_sw) */
#define FSMC_SMC_BITS_                                                                       \
    (FSMC_BIT_(FSMC_SIG_S) | FSMC_BIT_(FSMC_SIG_S_NOM) | FSMC_BIT_(FSMC_SIG_LAM) |           \
     FSMC_BIT_(FSMC_SIG_GAMMA) | FSMC_BIT_(FSMC_SIG_K) | FSMC_BIT_(FSMC_SIG_U_EQ) |          \
     FSMC_BIT_(FSMC_SIG_U_SW))

uint64_t fsmc_sim_ctrl_signals(int32_t kind)
{
    switch (kind) {
    case FSMC_CTRL_SMC:
        return FSMC_SMC_BITS_ | FSMC_BIT_(FSMC_SIG_NONFINITE);
    case FSMC_CTRL_PID:
        return FSMC_BIT_(FSMC_SIG_INTEGRAL) | FSMC_BIT_(FSMC_SIG_NONFINITE);
    case FSMC_CTRL_SUPER_TWISTING:
        return FSMC_SMC_BITS_ | FSMC_BIT_(FSMC_SIG_V) | FSMC_BIT_(FSMC_SIG_NONFINITE);
    case FSMC_CTRL_INTEGRAL_SMC:
        return FSMC_SMC_BITS_ | FSMC_BIT_(FSMC_SIG_INTEGRAL) | FSMC_BIT_(FSMC_SIG_NONFINITE);
    case FSMC_CTRL_CASCADED:
        return FSMC_BIT_(FSMC_SIG_S) | FSMC_BIT_(FSMC_SIG_S_NOM) | FSMC_BIT_(FSMC_SIG_W_D) |
               FSMC_BIT_(FSMC_SIG_INTEGRAL) | FSMC_BIT_(FSMC_SIG_U_FF) |
               FSMC_BIT_(FSMC_SIG_NONFINITE);
    default:
        return 0;
    }
}

uint64_t fsmc_sim_est_signals(int32_t kind)
{
    switch (kind) {
    case FSMC_EST_NONE:
    case FSMC_EST_DIFFERENCE:
        return 0;
    case FSMC_EST_LEVANT:
        return FSMC_BIT_(FSMC_SIG_EST_INNOVATION);
    case FSMC_EST_KALMAN:
    case FSMC_EST_MODEL:
        return FSMC_BIT_(FSMC_SIG_EST_INNOVATION) | FSMC_BIT_(FSMC_SIG_EST_NIS) |
               FSMC_BIT_(FSMC_SIG_EST_X2) | FSMC_BIT_(FSMC_SIG_EST_W_STD);
    default:
        return 0;
    }
}

const char *fsmc_sim_signal_name(int32_t est_kind, int32_t sig)
{
    if (sig == FSMC_SIG_EST_X2) {
        if (est_kind == FSMC_EST_KALMAN) {
            return "est_accel"; /* m/s^2, the constant-acceleration filter's third state */
        }
        if (est_kind == FSMC_EST_MODEL) {
            return "est_bias"; /* m/s^2, the model filter's disturbance bias */
        }
    }
    return 0;
}
