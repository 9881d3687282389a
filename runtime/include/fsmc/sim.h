/*
 * fsmc/sim.h - host-only closed-loop simulation (library fsmc_sim; not for the vehicle): the
 * umbrella of fsmc/sim_model.h, fsmc/sim_metrics.h and fsmc/sim_batch.h.
 *
 * Implements the closed-loop contract of docs/architecture.md: plant (Eq. 11 with quadratic
 * damping and time-varying m, c), actuator (rate limit, saturation, first-order lag),
 * disturbance (bias + sinusoid + held pre-drawn noise), references, RK4 with the command held
 * over each control period (zero-order hold), divergence detection, online metrics, and the batch
 * entry point fsmc_sim_batch that runs N independent runs with one controller configuration.
 * The realism extensions (docs/architecture.md, "Realism extensions") are here too: the depth
 * sensor (sampling, hold, bias, quantisation; noise pre-drawn by the caller), an estimator between
 * sensor and controller (fsmc/estimators.h), the thruster dead-band and command-to-thrust map,
 * the wave force (components pre-computed by the caller), the vertical current (the held velocity
 * sequence pre-computed by the caller) and the payload drop.
 * The floating-point order follows docs/architecture.md and the Python reference
 * (fuzzysmc.simulate) operation by operation, so that both agree to the last bit where libm does.
 *
 * Every struct here is plain data (fsmc_real_t, int32_t, int64_t, pointers) so that it can be
 * mirrored by a numpy structured dtype and filled without per-step Python calls. Nothing here
 * allocates or keeps global state: all functions are re-entrant, and fsmc_sim_batch may be called
 * concurrently from several threads on disjoint runs / output rows.
 */
#ifndef FSMC_SIM_H
#define FSMC_SIM_H

/* The ABI version the Python binding checks (fsmc_sim_abi). */
#define FSMC_SIM_ABI_VERSION 8

/* By concern: */
#include "fsmc/sim_model.h"   /* references, plant, actuator, disturbance, integration */
#include "fsmc/sim_metrics.h" /* metrics and their accumulator */
#include "fsmc/sim_batch.h"   /* controller kinds, runs, the batch, ABI, incremental API */

#endif /* FSMC_SIM_H */
