/*
 * sim_abi.c - the library's own description of its boundary layout (fsmc/sim.h,
 * fsmc_sim_abi_fields): every field of every struct that crosses fsmc_sim_batch,
 * fsmc_fis_eval_many, fsmc_sim_ctrl_replay and fsmc_sim_abi, with the offset and size this
 * compiler gave it. A foreign-function binding compares it with the layout it derives from the
 * headers (fuzzysmc.native refuses the library on any difference, or on a field missing here).
 *
 * Each row's declared type is checked against the field at compile time: exactly with GCC and
 * Clang (__builtin_types_compatible_p), by size with other compilers.
 */
#include <stddef.h>

#include "fsmc/sim.h"

/* struct, field, declared type (array bounds through the capacity macros of the headers) */
#define FSMC_ABI_FIELDS(X) \
    X(fsmc_model_t, m_hat, fsmc_real_t) \
    X(fsmc_model_t, c_hat, fsmc_real_t) \
    X(fsmc_model_t, d_hat, fsmc_real_t) \
    X(fsmc_model_t, d_l_hat, fsmc_real_t) \
    X(fsmc_model_t, net_weight_hat, fsmc_real_t) \
    X(fsmc_mf_t, a, fsmc_real_t) \
    X(fsmc_mf_t, b, fsmc_real_t) \
    X(fsmc_mf_t, c, fsmc_real_t) \
    X(fsmc_mf_t, d, fsmc_real_t) \
    X(fsmc_mf_t, open_left, int32_t) \
    X(fsmc_mf_t, open_right, int32_t) \
    X(fsmc_fis_t, n_inputs, int32_t) \
    X(fsmc_fis_t, n_rules, int32_t) \
    X(fsmc_fis_t, n_out, int32_t) \
    X(fsmc_fis_t, conjunction, int32_t) \
    X(fsmc_fis_t, defuzzifier, int32_t) \
    X(fsmc_fis_t, n_terms, int32_t[FSMC_FIS_MAX_INPUTS]) \
    X(fsmc_fis_t, lo, fsmc_real_t[FSMC_FIS_MAX_INPUTS]) \
    X(fsmc_fis_t, hi, fsmc_real_t[FSMC_FIS_MAX_INPUTS]) \
    X(fsmc_fis_t, mf, fsmc_mf_t[FSMC_FIS_MAX_INPUTS][FSMC_FIS_MAX_TERMS]) \
    X(fsmc_fis_t, singletons, fsmc_real_t[FSMC_FIS_MAX_TERMS]) \
    X(fsmc_fis_t, default_value, fsmc_real_t) \
    X(fsmc_fis_t, rules, int8_t[FSMC_FIS_MAX_RULES][FSMC_FIS_MAX_INPUTS]) \
    X(fsmc_fis_t, rule_out, int8_t[FSMC_FIS_MAX_RULES]) \
    X(fsmc_smc_cfg_t, sigma, fsmc_real_t) \
    X(fsmc_smc_cfg_t, lam, fsmc_real_t) \
    X(fsmc_smc_cfg_t, phi, fsmc_real_t) \
    X(fsmc_smc_cfg_t, k, fsmc_real_t) \
    X(fsmc_smc_cfg_t, model, fsmc_model_t) \
    X(fsmc_smc_cfg_t, switching, int32_t) \
    X(fsmc_smc_cfg_t, gating, int32_t) \
    X(fsmc_smc_cfg_t, slope, const fsmc_fis_t *) \
    X(fsmc_smc_cfg_t, intercept, const fsmc_fis_t *) \
    X(fsmc_smc_cfg_t, gain, const fsmc_fis_t *) \
    X(fsmc_smc_cfg_t, bias_rate, fsmc_real_t) \
    X(fsmc_smc_cfg_t, bias_min, fsmc_real_t) \
    X(fsmc_smc_cfg_t, bias_max, fsmc_real_t) \
    X(fsmc_smc_cfg_t, bias_init, fsmc_real_t) \
    X(fsmc_smc_cfg_t, dt, fsmc_real_t) \
    X(fsmc_pid_cfg_t, kp, fsmc_real_t) \
    X(fsmc_pid_cfg_t, ki, fsmc_real_t) \
    X(fsmc_pid_cfg_t, kd, fsmc_real_t) \
    X(fsmc_pid_cfg_t, u_limit, fsmc_real_t) \
    X(fsmc_pid_cfg_t, dt, fsmc_real_t) \
    X(fsmc_stsmc_cfg_t, sigma, fsmc_real_t) \
    X(fsmc_stsmc_cfg_t, lam, fsmc_real_t) \
    X(fsmc_stsmc_cfg_t, k1, fsmc_real_t) \
    X(fsmc_stsmc_cfg_t, k2, fsmc_real_t) \
    X(fsmc_stsmc_cfg_t, model, fsmc_model_t) \
    X(fsmc_stsmc_cfg_t, dt, fsmc_real_t) \
    X(fsmc_ismc_cfg_t, sigma, fsmc_real_t) \
    X(fsmc_ismc_cfg_t, lam, fsmc_real_t) \
    X(fsmc_ismc_cfg_t, k, fsmc_real_t) \
    X(fsmc_ismc_cfg_t, phi, fsmc_real_t) \
    X(fsmc_ismc_cfg_t, model, fsmc_model_t) \
    X(fsmc_ismc_cfg_t, dt, fsmc_real_t) \
    X(fsmc_ismc_cfg_t, switching, int32_t) \
    X(fsmc_ismc_cfg_t, initial, int32_t) \
    X(fsmc_cascade_cfg_t, kp_depth, fsmc_real_t) \
    X(fsmc_cascade_cfg_t, kp_rate, fsmc_real_t) \
    X(fsmc_cascade_cfg_t, ki_rate, fsmc_real_t) \
    X(fsmc_cascade_cfg_t, rate_max, fsmc_real_t) \
    X(fsmc_cascade_cfg_t, u_limit, fsmc_real_t) \
    X(fsmc_cascade_cfg_t, lam, fsmc_real_t) \
    X(fsmc_cascade_cfg_t, model, fsmc_model_t) \
    X(fsmc_cascade_cfg_t, dt, fsmc_real_t) \
    X(fsmc_cascade_cfg_t, feedforward, int32_t) \
    X(fsmc_est_cfg_t, kind, int32_t) \
    X(fsmc_est_cfg_t, dt, fsmc_real_t) \
    X(fsmc_est_cfg_t, lipschitz, fsmc_real_t) \
    X(fsmc_est_cfg_t, lambda0, fsmc_real_t) \
    X(fsmc_est_cfg_t, lambda1, fsmc_real_t) \
    X(fsmc_est_cfg_t, jerk_psd, fsmc_real_t) \
    X(fsmc_est_cfg_t, accel_psd, fsmc_real_t) \
    X(fsmc_est_cfg_t, bias_psd, fsmc_real_t) \
    X(fsmc_est_cfg_t, noise_std, fsmc_real_t) \
    X(fsmc_est_cfg_t, init_std_w, fsmc_real_t) \
    X(fsmc_est_cfg_t, init_std_x2, fsmc_real_t) \
    X(fsmc_est_cfg_t, model, fsmc_model_t) \
    X(fsmc_sim_ctrl_cfg_t, kind, int32_t) \
    X(fsmc_sim_ctrl_cfg_t, smc, fsmc_smc_cfg_t) \
    X(fsmc_sim_ctrl_cfg_t, pid, fsmc_pid_cfg_t) \
    X(fsmc_sim_ctrl_cfg_t, stsmc, fsmc_stsmc_cfg_t) \
    X(fsmc_sim_ctrl_cfg_t, ismc, fsmc_ismc_cfg_t) \
    X(fsmc_sim_ctrl_cfg_t, cascade, fsmc_cascade_cfg_t) \
    X(fsmc_sim_ctrl_cfg_t, dt, fsmc_real_t) \
    X(fsmc_sim_ctrl_cfg_t, phi, fsmc_real_t) \
    X(fsmc_sim_ctrl_cfg_t, est, fsmc_est_cfg_t) \
    X(fsmc_sim_cfg_t, n_steps, int64_t) \
    X(fsmc_sim_cfg_t, dt, fsmc_real_t) \
    X(fsmc_sim_cfg_t, substeps, int32_t) \
    X(fsmc_sim_cfg_t, decimate, int32_t) \
    X(fsmc_plant_t, mass, fsmc_real_t) \
    X(fsmc_plant_t, damping, fsmc_real_t) \
    X(fsmc_plant_t, mass_amp, fsmc_real_t) \
    X(fsmc_plant_t, mass_period, fsmc_real_t) \
    X(fsmc_plant_t, damping_amp, fsmc_real_t) \
    X(fsmc_plant_t, damping_period, fsmc_real_t) \
    X(fsmc_plant_t, linear_damping, fsmc_real_t) \
    X(fsmc_plant_t, net_weight, fsmc_real_t) \
    X(fsmc_plant_t, surface, int32_t) \
    X(fsmc_actuator_cfg_t, rate_max, fsmc_real_t) \
    X(fsmc_actuator_cfg_t, thrust_max, fsmc_real_t) \
    X(fsmc_actuator_cfg_t, tau, fsmc_real_t) \
    X(fsmc_dist_t, bias, fsmc_real_t) \
    X(fsmc_dist_t, amplitude, fsmc_real_t) \
    X(fsmc_dist_t, period, fsmc_real_t) \
    X(fsmc_dist_t, phase, fsmc_real_t) \
    X(fsmc_ref_t, kind, int32_t) \
    X(fsmc_ref_t, z_start, fsmc_real_t) \
    X(fsmc_ref_t, z_final, fsmc_real_t) \
    X(fsmc_ref_t, t_step, fsmc_real_t) \
    X(fsmc_ref_t, tau, fsmc_real_t) \
    X(fsmc_ref_t, offset, fsmc_real_t) \
    X(fsmc_ref_t, amplitude, fsmc_real_t) \
    X(fsmc_ref_t, period, fsmc_real_t) \
    X(fsmc_ref_t, phase, fsmc_real_t) \
    X(fsmc_ref_t, rate_limit, fsmc_real_t) \
    X(fsmc_ref_t, accel_limit, fsmc_real_t) \
    X(fsmc_sim_run_t, plant, fsmc_plant_t) \
    X(fsmc_sim_run_t, actuator, fsmc_actuator_cfg_t) \
    X(fsmc_sim_run_t, dist, fsmc_dist_t) \
    X(fsmc_sim_run_t, ref, fsmc_ref_t) \
    X(fsmc_sim_run_t, z0, fsmc_real_t) \
    X(fsmc_sim_run_t, w0, fsmc_real_t) \
    X(fsmc_sim_run_t, depth_limit, fsmc_real_t) \
    X(fsmc_sim_run_t, hold_steps, int64_t) \
    X(fsmc_sim_run_t, n_noise, int64_t) \
    X(fsmc_sim_run_t, noise, const fsmc_real_t *) \
    X(fsmc_sim_run_t, sensor_decimation, int64_t) \
    X(fsmc_sim_run_t, sensor_bias, fsmc_real_t) \
    X(fsmc_sim_run_t, sensor_q, fsmc_real_t) \
    X(fsmc_sim_run_t, n_sensor_noise, int64_t) \
    X(fsmc_sim_run_t, sensor_noise, const fsmc_real_t *) \
    X(fsmc_sim_run_t, sensor_delay_steps, int64_t) \
    X(fsmc_sim_run_t, deadband, fsmc_real_t) \
    X(fsmc_sim_run_t, n_map, int64_t) \
    X(fsmc_sim_run_t, map_x, const fsmc_real_t *) \
    X(fsmc_sim_run_t, map_y, const fsmc_real_t *) \
    X(fsmc_sim_run_t, n_waves, int64_t) \
    X(fsmc_sim_run_t, wave_amp, const fsmc_real_t *) \
    X(fsmc_sim_run_t, wave_omega, const fsmc_real_t *) \
    X(fsmc_sim_run_t, wave_k, const fsmc_real_t *) \
    X(fsmc_sim_run_t, wave_phase, const fsmc_real_t *) \
    X(fsmc_sim_run_t, current_hold, int64_t) \
    X(fsmc_sim_run_t, n_current, int64_t) \
    X(fsmc_sim_run_t, current, const fsmc_real_t *) \
    X(fsmc_sim_run_t, drop_substep, int64_t) \
    X(fsmc_sim_run_t, drop_mass, fsmc_real_t) \
    X(fsmc_sim_run_t, drop_force, fsmc_real_t) \
    X(fsmc_sim_run_t, curve, fsmc_curve_t) \
    X(fsmc_sim_run_t, curve_count, fsmc_real_t) \
    X(fsmc_sim_run_t, curve_v0, fsmc_real_t) \
    X(fsmc_sim_run_t, curve_v1, fsmc_real_t) \
    X(fsmc_sim_run_t, curve_v_alloc, fsmc_real_t) \
    X(fsmc_sim_run_t, curve_blend, fsmc_real_t) \
    X(fsmc_curve_t, n_cmd, int64_t) \
    X(fsmc_curve_t, n_volt, int64_t) \
    X(fsmc_curve_t, cmd, const fsmc_real_t *) \
    X(fsmc_curve_t, volt, const fsmc_real_t *) \
    X(fsmc_curve_t, thrust, const fsmc_real_t *) \
    X(fsmc_sim_metrics_t, t_reach, fsmc_real_t) \
    X(fsmc_sim_metrics_t, t_reach_nominal, fsmc_real_t) \
    X(fsmc_sim_metrics_t, t_band, fsmc_real_t) \
    X(fsmc_sim_metrics_t, t_settle, fsmc_real_t) \
    X(fsmc_sim_metrics_t, overshoot_pct, fsmc_real_t) \
    X(fsmc_sim_metrics_t, iae, fsmc_real_t) \
    X(fsmc_sim_metrics_t, ise, fsmc_real_t) \
    X(fsmc_sim_metrics_t, itae, fsmc_real_t) \
    X(fsmc_sim_metrics_t, rms_after_reach, fsmc_real_t) \
    X(fsmc_sim_metrics_t, max_error_after_reach, fsmc_real_t) \
    X(fsmc_sim_metrics_t, effort, fsmc_real_t) \
    X(fsmc_sim_metrics_t, chattering, fsmc_real_t) \
    X(fsmc_sim_metrics_t, reversals, fsmc_real_t) \
    X(fsmc_sim_metrics_t, u_peak, fsmc_real_t) \
    X(fsmc_sim_metrics_t, w_peak, fsmc_real_t) \
    X(fsmc_sim_metrics_t, status, int32_t) \
    X(fsmc_sim_out_t, trace, fsmc_real_t *[FSMC_SIM_N_SIGNALS]) \
    X(fsmc_sim_out_t, metrics, fsmc_sim_metrics_t *) \
    X(fsmc_sim_out_t, status, int32_t *) \
    X(fsmc_sim_out_t, n_valid, int64_t *) \
    X(fsmc_sim_abi_t, abi_version, int32_t) \
    X(fsmc_sim_abi_t, real_size, int32_t) \
    X(fsmc_sim_abi_t, max_inputs, int32_t) \
    X(fsmc_sim_abi_t, max_terms, int32_t) \
    X(fsmc_sim_abi_t, max_rules, int32_t) \
    X(fsmc_sim_abi_t, n_signals, int32_t) \
    X(fsmc_sim_abi_t, sizeof_fis, int32_t) \
    X(fsmc_sim_abi_t, sizeof_smc_cfg, int32_t) \
    X(fsmc_sim_abi_t, sizeof_pid_cfg, int32_t) \
    X(fsmc_sim_abi_t, sizeof_ctrl_cfg, int32_t) \
    X(fsmc_sim_abi_t, sizeof_sim_cfg, int32_t) \
    X(fsmc_sim_abi_t, sizeof_run, int32_t) \
    X(fsmc_sim_abi_t, sizeof_out, int32_t) \
    X(fsmc_sim_abi_t, sizeof_metrics, int32_t) \
    X(fsmc_sim_abi_t, sizeof_est_cfg, int32_t) \
    X(fsmc_sim_abi_t, sizeof_stsmc_cfg, int32_t) \
    X(fsmc_sim_abi_t, sizeof_ismc_cfg, int32_t) \
    X(fsmc_sim_abi_t, sizeof_cascade_cfg, int32_t) \
    X(fsmc_abi_field_t, struct_name, const char *) \
    X(fsmc_abi_field_t, field_name, const char *) \
    X(fsmc_abi_field_t, field_type, const char *) \
    X(fsmc_abi_field_t, offset, int64_t) \
    X(fsmc_abi_field_t, size, int64_t)


#define FSMC_ABI_STRUCTS(X) \
    X(fsmc_model_t) X(fsmc_mf_t) X(fsmc_fis_t) X(fsmc_smc_cfg_t) X(fsmc_pid_cfg_t) \
    X(fsmc_stsmc_cfg_t) \
    X(fsmc_ismc_cfg_t) X(fsmc_cascade_cfg_t) X(fsmc_est_cfg_t) X(fsmc_sim_ctrl_cfg_t) \
    X(fsmc_sim_cfg_t) X(fsmc_plant_t) X(fsmc_actuator_cfg_t) X(fsmc_dist_t) X(fsmc_ref_t) \
    X(fsmc_sim_run_t) X(fsmc_curve_t) X(fsmc_sim_metrics_t) X(fsmc_sim_out_t) X(fsmc_sim_abi_t) \
    X(fsmc_abi_field_t)

/* The incremental controller (fsmc_sim_ctrl_init/step): the inputs and the signals of a step
 * (fsmc/ctrl.h), and its state, which the binding allocates (only the sizes of the kinds' members
 * matter to it). */
#define FSMC_ABI_CTRL_STEP_FIELDS(X) \
    X(fsmc_ctrl_in_t, t, fsmc_real_t) \
    X(fsmc_ctrl_in_t, z, fsmc_real_t) \
    X(fsmc_ctrl_in_t, w, fsmc_real_t) \
    X(fsmc_ctrl_in_t, z_d, fsmc_real_t) \
    X(fsmc_ctrl_in_t, zd_dot, fsmc_real_t) \
    X(fsmc_ctrl_in_t, zd_ddot, fsmc_real_t) \
    X(fsmc_ctrl_out_t, u, fsmc_real_t) \
    X(fsmc_ctrl_out_t, s, fsmc_real_t) \
    X(fsmc_ctrl_out_t, s_nom, fsmc_real_t) \
    X(fsmc_ctrl_out_t, lam, fsmc_real_t) \
    X(fsmc_ctrl_out_t, gamma, fsmc_real_t) \
    X(fsmc_ctrl_out_t, k, fsmc_real_t) \
    X(fsmc_ctrl_out_t, u_eq, fsmc_real_t) \
    X(fsmc_ctrl_out_t, u_sw, fsmc_real_t) \
    X(fsmc_ctrl_out_t, v, fsmc_real_t) \
    X(fsmc_ctrl_out_t, integral, fsmc_real_t) \
    X(fsmc_ctrl_out_t, w_d, fsmc_real_t) \
    X(fsmc_ctrl_out_t, u_ff, fsmc_real_t) \
    X(fsmc_ctrl_out_t, nonfinite, fsmc_real_t) \
    X(fsmc_sim_ctrl_state_t, kind, int32_t) \
    X(fsmc_sim_ctrl_state_t, smc, fsmc_smc_t) \
    X(fsmc_sim_ctrl_state_t, pid, fsmc_pid_t) \
    X(fsmc_sim_ctrl_state_t, stsmc, fsmc_stsmc_t) \
    X(fsmc_sim_ctrl_state_t, ismc, fsmc_ismc_t) \
    X(fsmc_sim_ctrl_state_t, cascade, fsmc_cascade_t) \
    X(fsmc_sim_ctrl_state_t, has_est, int32_t) \
    X(fsmc_sim_ctrl_state_t, est, fsmc_est_t)

#define FSMC_ABI_CTRL_STEP_STRUCTS(X) X(fsmc_ctrl_in_t) X(fsmc_ctrl_out_t) X(fsmc_sim_ctrl_state_t)

/* The incremental estimator (fsmc_sim_est_init/step): its state, which the binding allocates, and
 * the estimates it returns. */
#define FSMC_ABI_EST_STEP_FIELDS(X) \
    X(fsmc_est_t, cfg, fsmc_est_cfg_t) \
    X(fsmc_est_t, first, int32_t) \
    X(fsmc_est_t, c1, fsmc_real_t) \
    X(fsmc_est_t, c0, fsmc_real_t) \
    X(fsmc_est_t, r, fsmc_real_t) \
    X(fsmc_est_t, p11_0, fsmc_real_t) \
    X(fsmc_est_t, p22_0, fsmc_real_t) \
    X(fsmc_est_t, q, fsmc_real_t[6]) \
    X(fsmc_est_t, x0, fsmc_real_t) \
    X(fsmc_est_t, x1, fsmc_real_t) \
    X(fsmc_est_t, x2, fsmc_real_t) \
    X(fsmc_est_t, v, fsmc_real_t) \
    X(fsmc_est_t, a, fsmc_real_t) \
    X(fsmc_est_t, y_prev, fsmc_real_t) \
    X(fsmc_est_t, age, fsmc_real_t) \
    X(fsmc_est_t, p00, fsmc_real_t) \
    X(fsmc_est_t, p01, fsmc_real_t) \
    X(fsmc_est_t, p02, fsmc_real_t) \
    X(fsmc_est_t, p11, fsmc_real_t) \
    X(fsmc_est_t, p12, fsmc_real_t) \
    X(fsmc_est_t, p22, fsmc_real_t) \
    X(fsmc_est_out_t, z_hat, fsmc_real_t) \
    X(fsmc_est_out_t, w_hat, fsmc_real_t) \
    X(fsmc_est_out_t, innovation, fsmc_real_t) \
    X(fsmc_est_out_t, nis, fsmc_real_t) \
    X(fsmc_est_out_t, x2, fsmc_real_t) \
    X(fsmc_est_out_t, w_std, fsmc_real_t)

#define FSMC_ABI_EST_STEP_STRUCTS(X) X(fsmc_est_t) X(fsmc_est_out_t)

#define FSMC_ABI_STR_(x) #x
#define FSMC_ABI_STR(x) FSMC_ABI_STR_(x) /* expands the capacity macros first */

#define FSMC_ABI_FIELD_SIZE(T, f) sizeof(((T *)0)->f)
#if defined(__GNUC__) || defined(__clang__)
#define FSMC_ABI_SAME_TYPE(T, f, ty) __builtin_types_compatible_p(__typeof__(((T *)0)->f), ty)
#else
#define FSMC_ABI_SAME_TYPE(T, f, ty) (FSMC_ABI_FIELD_SIZE(T, f) == sizeof(ty))
#endif

/* A negative array size (a compile error) for a row whose type is not the field's. */
#define FSMC_ABI_CHECK(T, f, ty) (char)sizeof(char[FSMC_ABI_SAME_TYPE(T, f, ty) ? 1 : -1]),
static const char fsmc_abi_checked[] = {FSMC_ABI_FIELDS(FSMC_ABI_CHECK)
                                              FSMC_ABI_CTRL_STEP_FIELDS(FSMC_ABI_CHECK)
                                                  FSMC_ABI_EST_STEP_FIELDS(FSMC_ABI_CHECK) 0};

#define FSMC_ABI_ROW(T, f, ty) \
    {#T, #f, FSMC_ABI_STR(ty), (int64_t)offsetof(T, f), (int64_t)FSMC_ABI_FIELD_SIZE(T, f)},
#define FSMC_ABI_SIZE_ROW(T) {#T, "", #T, 0, (int64_t)sizeof(T)},

static const fsmc_abi_field_t fsmc_abi_rows[] = {
    FSMC_ABI_FIELDS(FSMC_ABI_ROW) FSMC_ABI_STRUCTS(FSMC_ABI_SIZE_ROW)
    FSMC_ABI_CTRL_STEP_FIELDS(FSMC_ABI_ROW) FSMC_ABI_CTRL_STEP_STRUCTS(FSMC_ABI_SIZE_ROW)
    FSMC_ABI_EST_STEP_FIELDS(FSMC_ABI_ROW) FSMC_ABI_EST_STEP_STRUCTS(FSMC_ABI_SIZE_ROW)};

int64_t fsmc_sim_abi_fields(const fsmc_abi_field_t **rows)
{
    (void)fsmc_abi_checked;
    if (rows != NULL) {
        *rows = fsmc_abi_rows;
    }
    return (int64_t)(sizeof(fsmc_abi_rows) / sizeof(fsmc_abi_rows[0]));
}
