/*
 * fsmc/sim_model.h - the host models of the closed loop: references, plant (Eq. 11), actuator,
 * disturbance, integration (RK4 with the command held) and the realism models (sensor, thruster,
 * waves).
 * Part of fsmc/sim.h (host-only simulation, library fsmc_sim); include fsmc/sim.h.
 */
#ifndef FSMC_SIM_MODEL_H
#define FSMC_SIM_MODEL_H

#include "fsmc/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- references */

typedef enum { FSMC_REF_STEP = 0, FSMC_REF_SMOOTH_STEP = 1, FSMC_REF_SINE = 2 } fsmc_ref_kind_t;

/*
 * step(z_start, z_final, t_step): z_d = z_start for t < t_step, else z_final; derivatives 0.
 * smooth_step(z_start, z_final, t_step, tau), critically damped 2nd-order prefilter; for
 *   t >= t_step with tp = (t - t_step)/tau, D = z_final - z_start, E = exp(-tp):
 *   z_d = z_start + D (1 - (1 + tp) E),  zd_dot = D tp E / tau,  zd_ddot = D (1 - tp) E / tau^2
 *   (products left to right); before t_step z_start with zero derivatives.
 * sine(offset, amplitude, period, phase): om = 2 pi / period, a = om t + phase,
 *   z_d = offset + A sin(a), zd_dot = A om cos(a), zd_ddot = (-A) om om sin(a).
 * Shaping of step (rate_limit [m/s], accel_limit [m/s^2]; 0 or inf: none; a step is shaped when
 *   either is finite and > 0): D = |z_final - z_start|, sg = +1 if z_final >= z_start else -1,
 *   vp = min(rate_limit, sqrt(D accel_limit)), ta = vp / accel_limit, tc = (D - vp vp / accel_limit)
 *   / vp (all 0 when vp = 0); with tp = t - t_step: tp < 0: z_start; tp < ta: accelerate
 *   (z_start + sg (0.5 a tp tp), sg a tp, sg a); tp < ta + tc: cruise (z_start + sg (0.5 vp ta +
 *   vp (tp - ta)), sg vp, 0); r = ta + tc + ta - tp > 0: decelerate (z_start + sg (D - 0.5 a r r),
 *   sg a r, -sg a); then z_start + sg D, 0, 0 (fuzzysmc.reference, the same operations).
 * Units: m, s, rad.
 */
typedef struct {
    int32_t kind;          /* fsmc_ref_kind_t */
    fsmc_real_t z_start;   /* m   (steps) */
    fsmc_real_t z_final;   /* m   (steps) */
    fsmc_real_t t_step;    /* s   (steps) */
    fsmc_real_t tau;       /* s   (smooth_step, > 0) */
    fsmc_real_t offset;    /* m   (sine) */
    fsmc_real_t amplitude; /* m   (sine) */
    fsmc_real_t period;    /* s   (sine, > 0) */
    fsmc_real_t phase;     /* rad (sine) */
    fsmc_real_t rate_limit;  /* m/s   (step shaping; 0 or inf: none) */
    fsmc_real_t accel_limit; /* m/s^2 (step shaping; 0 or inf: none) */
} fsmc_ref_t;

fsmc_status_t fsmc_ref_check(const fsmc_ref_t *ref);
void fsmc_ref_eval(const fsmc_ref_t *ref, fsmc_real_t t, fsmc_real_t *z_d, fsmc_real_t *zd_dot,
                   fsmc_real_t *zd_ddot);
/* |z_final - z_start| for steps, |amplitude| for the sine (the 2 % band is 0.02 * scale). */
fsmc_real_t fsmc_ref_scale(const fsmc_ref_t *ref);

/* ---------------------------------------------------------------- plant, Eq. (11) */

/*
 * m(t) w' = u_a - c(t) w|w| - d_l w + (W - B) - d(t),  z' = w,  with
 * m(t) = m0 (1 + a_m sin(2 pi t / T_m)),  c(t) = c0 (1 + a_c sin(2 pi t / T_c)).
 * The general heave model (Fossen): c = d_q, m0 = m + m_a; d_l = 0 and W - B = 0 (a zero-
 * initialised tail) is the paper's Eq. (11), bit for bit (the zero terms are skipped).
 * surface != 0: after each RK4 sub-step, z < 0 becomes z = 0 with w = max(w, 0).
 */
typedef struct {
    fsmc_real_t mass;           /* kg, m0 incl. added mass (> 0) */
    fsmc_real_t damping;        /* kg/m, c0 quadratic heave damping (>= 0) */
    fsmc_real_t mass_amp;       /* a_m, relative (|a_m| < 1) */
    fsmc_real_t mass_period;    /* s, T_m (> 0 when a_m != 0) */
    fsmc_real_t damping_amp;    /* a_c, relative */
    fsmc_real_t damping_period; /* s, T_c (> 0 when a_c != 0) */
    fsmc_real_t linear_damping; /* N s/m, d_l (>= 0) */
    fsmc_real_t net_weight;     /* N, W - B, positive sinks */
    int32_t surface;            /* 1: the vehicle cannot rise above z = 0 */
} fsmc_plant_t;

/* ---------------------------------------------------------------- actuator */

/* u_r = clamp(u_c, u_prev - rate_max dt, u_prev + rate_max dt); u_s = clamp(u_r, +-thrust_max);
 * u_prev = u_s; lag u_a' = (u_s - u_a) * (1/tau) integrated with the plant when tau > 0. */
typedef struct {
    fsmc_real_t rate_max;   /* N/s (>= 0, +Inf = no rate limit) */
    fsmc_real_t thrust_max; /* N   (>= 0, +Inf = no saturation) */
    fsmc_real_t tau;        /* s   (>= 0, 0 = no lag: u_a = u_s) */
} fsmc_actuator_cfg_t;

typedef struct {
    fsmc_actuator_cfg_t cfg;
    fsmc_real_t u_prev; /* N, previous saturated command */
} fsmc_actuator_t;

fsmc_status_t fsmc_actuator_init(fsmc_actuator_t *obj, const fsmc_actuator_cfg_t *cfg);
void fsmc_actuator_reset(fsmc_actuator_t *obj);
/* Steps 1-2 for a control period dt [s]; returns u_s [N]. */
fsmc_real_t fsmc_actuator_step(fsmc_actuator_t *obj, fsmc_real_t u_c, fsmc_real_t dt);

/* ---------------------------------------------------------------- disturbance */

/* d(t) = (bias + amplitude sin(2 pi t / period + phase)) + noise   [N]; the noise sample
 * noise[j / hold_steps] of integration sub-step j is passed in by the caller. */
typedef struct {
    fsmc_real_t bias;      /* N */
    fsmc_real_t amplitude; /* N */
    fsmc_real_t period;    /* s (> 0 when amplitude != 0) */
    fsmc_real_t phase;     /* rad */
} fsmc_dist_t;

fsmc_real_t fsmc_dist_eval(const fsmc_dist_t *dist, fsmc_real_t t, fsmc_real_t noise);

/* ---------------------------------------------------------------- integration */

/* x = (z, w, u_a); dx = x'. With tau == 0 the lag state is ignored (dx[2] = 0) and the force
 * is u_s; with tau > 0 the force is x[2]:
 *   dx = (w, (force - c(t) w |w| - d(t)) / m(t), (u_s - u_a) * (1 / tau)). */
void fsmc_plant_deriv(const fsmc_plant_t *plant, const fsmc_dist_t *dist, fsmc_real_t tau,
                      fsmc_real_t t, const fsmc_real_t x[3], fsmc_real_t u_s, fsmc_real_t noise,
                      fsmc_real_t dx[3]);

/* Values held over one integration sub-step j (docs/architecture.md, "Plant with current, waves
 * and payload drop"): d_held = (noise + F_wave(t_s, z_j)) + dB [j >= j_drop] replaces the noise
 * sample, m_off = dm [j >= j_drop] is added to m(t), v_c is the current (the drag acts on
 * w - v_c). All 0 reproduce fsmc_plant_deriv bit for bit. */
typedef struct {
    fsmc_real_t d_held; /* N */
    fsmc_real_t m_off;  /* kg */
    fsmc_real_t v_c;    /* m/s, positive down */
} fsmc_plant_held_t;

/* dx = (w, (force - c(t) w_r |w_r| - d) / (m(t) + m_off), lag) with w_r = w - v_c and
 * d = fsmc_dist_eval(dist, t, d_held); force = x[2] when tau > 0, else u. */
void fsmc_plant_deriv_ex(const fsmc_plant_t *plant, const fsmc_dist_t *dist, fsmc_real_t tau,
                         fsmc_real_t t, const fsmc_real_t x[3], fsmc_real_t u,
                         const fsmc_plant_held_t *held, fsmc_real_t dx[3]);

/* fsmc_plant_rk4 with held values (u is the produced thrust u_t the lag follows). */
void fsmc_plant_rk4_ex(const fsmc_plant_t *plant, const fsmc_dist_t *dist, fsmc_real_t tau,
                       fsmc_real_t t, fsmc_real_t h, fsmc_real_t u,
                       const fsmc_plant_held_t *held, fsmc_real_t x[3]);

/* ---------------------------------------------------------------- realism host models */

/* Sensor reading Q((z + bias) + noise), Q(x) = q floor(x/q + 1/2) for q > 0, x for q = 0. */
fsmc_real_t fsmc_sensor_sample(fsmc_real_t z, fsmc_real_t bias, fsmc_real_t q,
                               fsmc_real_t noise);

/* Dead-band delta >= 0: sign(u) max(|u| - delta, 0) (u itself for delta = 0). */
fsmc_real_t fsmc_thrust_deadband(fsmc_real_t u, fsmc_real_t delta);

/* Piecewise-linear map with numpy.interp semantics over n >= 1 breakpoints (x strictly
 * increasing): y[0] below x[0], y[n-1] at and above x[n-1], y[i] at x[i], else
 * s_i (u - x_i) + y_i with s_i = (y[i+1] - y[i]) / (x[i+1] - x[i]). NaN gives NaN. */
fsmc_real_t fsmc_thrust_map(fsmc_real_t u, int64_t n, const fsmc_real_t *x,
                            const fsmc_real_t *y);

/* F_wave(t, z) = sum_{i = 0..n-1} (amp_i exp(-k_i max(z, 0))) cos(omega_i t + phase_i), summed
 * sequentially in index order (the Python reference uses the same order). */
fsmc_real_t fsmc_wave_force(fsmc_real_t t, fsmc_real_t z, int64_t n, const fsmc_real_t *amp,
                            const fsmc_real_t *omega, const fsmc_real_t *k,
                            const fsmc_real_t *phase);

/* One classical RK4 step of size h [s] from time t, stage times t, t+h/2, t+h/2, t+h:
 *   x_new = x + (h/6) (k1 + 2 k2 + 2 k3 + k4),  stage states x + (h/2) k1, x + (h/2) k2,
 *   x + h k3. u_s and the noise sample are held over the step. */
void fsmc_plant_rk4(const fsmc_plant_t *plant, const fsmc_dist_t *dist, fsmc_real_t tau,
                    fsmc_real_t t, fsmc_real_t h, fsmc_real_t u_s, fsmc_real_t noise,
                    fsmc_real_t x[3]);

#ifdef __cplusplus
}
#endif

#endif /* FSMC_SIM_MODEL_H */
