/*
 * fsmc/sim_batch.h - the batch: controller kinds and their configuration, the runs, signals
 * and outputs, fsmc_sim_batch, the open-loop helpers, the ABI description and the incremental
 * controller and estimator.
 * Part of fsmc/sim.h (host-only simulation, library fsmc_sim); include fsmc/sim.h.
 */
#ifndef FSMC_SIM_BATCH_H
#define FSMC_SIM_BATCH_H

#include "fsmc/baselines.h"
#include "fsmc/ctrl.h"
#include "fsmc/estimators.h"
#include "fsmc/pid.h"
#include "fsmc/sim_metrics.h"
#include "fsmc/sim_model.h"
#include "fsmc/smc.h"
#include "fsmc/thruster.h"
#include "fsmc/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- batch */

/* The enumerator names, without their prefix and in lower case, are the controller kinds of the
 * Python binding (fuzzysmc.native reads them from this header); likewise for every enum here. */
typedef enum {
    FSMC_CTRL_SMC = 0,
    FSMC_CTRL_PID = 1,
    FSMC_CTRL_SUPER_TWISTING = 2, /* super-twisting SMC */
    FSMC_CTRL_INTEGRAL_SMC = 3,   /* integral SMC */
    FSMC_CTRL_CASCADED = 4        /* cascaded depth hold */
} fsmc_ctrl_kind_t;
/* Short names kept for the C sources. */
#define FSMC_CTRL_STSMC FSMC_CTRL_SUPER_TWISTING
#define FSMC_CTRL_ISMC FSMC_CTRL_INTEGRAL_SMC
#define FSMC_CTRL_CASCADE FSMC_CTRL_CASCADED

/* Controller (and estimator) shared by all runs of a batch. est.kind = FSMC_EST_NONE: the
 * controller acts on the true state and the sensor fields of the runs are ignored; otherwise every
 * run's sensor feeds the estimator and the controller acts on (z_hat, w_hat). The members after
 * kind are one configuration per enumerator of fsmc_ctrl_kind_t, in the enumerators' order (the
 * Python binding finds a kind's member by this rule).
 * The control period and the boundary layer are stated once, here: dt replaces the dt of pid,
 * stsmc, ismc, cascade and est, and phi the phi of smc and ismc (those members' own dt and phi are
 * not read; leave them 0). fsmc_sim_batch, fsmc_sim_ctrl_replay and the incremental API all read
 * these two; fsmc_sim_batch also requires dt to equal its fsmc_sim_cfg_t.dt. */
typedef struct {
    int32_t kind; /* fsmc_ctrl_kind_t */
    fsmc_smc_cfg_t smc;
    fsmc_pid_cfg_t pid;
    fsmc_stsmc_cfg_t stsmc;
    fsmc_ismc_cfg_t ismc;
    fsmc_cascade_cfg_t cascade;
    fsmc_real_t dt;  /* s, control period (> 0 for PID, the baselines and an estimator) */
    fsmc_real_t phi; /* m/s, boundary layer: the SMC's and the integral SMC's (> 0), and that of
                      * the reaching metrics of every kind but PID (which has none: NaN) */
    fsmc_est_cfg_t est;
} fsmc_sim_ctrl_cfg_t;

typedef struct {
    int64_t n_steps;  /* control steps, n = round(t_final / dt) (>= 1) */
    fsmc_real_t dt;   /* s, control period (> 0) */
    int32_t substeps; /* RK4 steps per control period, h = dt / substeps (>= 1) */
    int32_t decimate; /* traces keep samples k = 0, M, 2M, ... (M >= 1; 1 = full traces) */
} fsmc_sim_cfg_t;

/* The largest sensor transport delay, in control periods (fsmc_sim_run_t.sensor_delay_steps): the
 * delay line is a fixed array in each run's state on the stack (no allocation). */
#define FSMC_SIM_MAX_SENSOR_DELAY 1000

/* One run: everything that may differ between the runs of a batch. */
typedef struct {
    fsmc_plant_t plant;
    fsmc_actuator_cfg_t actuator;
    fsmc_dist_t dist;
    fsmc_ref_t ref;
    fsmc_real_t z0;            /* m, initial depth */
    fsmc_real_t w0;            /* m/s, initial heave velocity */
    fsmc_real_t depth_limit;   /* m, |z| > depth_limit -> diverged (+Inf = off) */
    int64_t hold_steps;        /* sub-steps per noise sample, round(hold / h) (>= 1) */
    int64_t n_noise;           /* length of noise; 0 = no noise term */
    const fsmc_real_t *noise;  /* N, pre-drawn samples, >= fsmc_sim_noise_needed() if used */
    /* sensor (read only when the batch has an estimator) */
    int64_t sensor_decimation;        /* control periods per sample, round(1/(rate dt)); 0 = 1 */
    fsmc_real_t sensor_bias;          /* m */
    fsmc_real_t sensor_q;             /* m, quantum (>= 0, 0 = none) */
    int64_t n_sensor_noise;           /* 0 = noise-free; else >= (n_steps - 1)/decimation + 1 */
    const fsmc_real_t *sensor_noise;  /* m, pre-drawn noise_std * standard_normal */
    int64_t sensor_delay_steps;       /* transport delay, control periods (0 ..
                                       * FSMC_SIM_MAX_SENSOR_DELAY): the estimator at step k gets
                                       * the reading of step k - d (that of step 0 while k < d),
                                       * fresh when step k - d >= 0 took a sample */
    /* thruster: dead-band, then the command-to-thrust map (n_map = 0: none) */
    fsmc_real_t deadband;             /* N (>= 0) */
    int64_t n_map;                    /* breakpoints */
    const fsmc_real_t *map_x;         /* N, strictly increasing */
    const fsmc_real_t *map_y;         /* N */
    /* waves (n_waves = 0: none) */
    int64_t n_waves;
    const fsmc_real_t *wave_amp;      /* N, G omega^2 a */
    const fsmc_real_t *wave_omega;    /* rad/s */
    const fsmc_real_t *wave_k;        /* 1/m */
    const fsmc_real_t *wave_phase;    /* rad */
    /* vertical current: sample current[j / current_hold] over sub-step j (n_current = 0: none) */
    int64_t current_hold;             /* sub-steps per sample (>= 1) */
    int64_t n_current;                /* >= fsmc_sim_noise_needed(cfg, current_hold) if used */
    const fsmc_real_t *current;       /* m/s, positive down */
    /* payload drop from sub-step drop_substep on (< 0: none; a zero-initialised run adds 0 kg and
     * 0 N, which is exact: every zero-initialised realism field is off) */
    int64_t drop_substep;
    fsmc_real_t drop_mass;            /* kg, added to m(t) */
    fsmc_real_t drop_force;           /* N, added to d */
    /* thruster curve, after the dead-band and the map (curve.n_cmd = 0: none): the total thrust
     * u is allocated to curve_count thrusters, c = fsmc_curve_command(u / count, v_alloc, blend),
     * which produce count fsmc_curve_thrust(c, v(t_k)); v(t_k) = v0 + (v1 - v0) k / n_steps */
    fsmc_curve_t curve;
    fsmc_real_t curve_count;          /* thrusters sharing the vertical thrust (>= 1) */
    fsmc_real_t curve_v0;             /* V, supply voltage at t = 0 */
    fsmc_real_t curve_v1;             /* V, supply voltage at the end of the run */
    fsmc_real_t curve_v_alloc;        /* V the allocation assumes; NaN: the supply voltage */
    fsmc_real_t curve_blend;          /* N per thruster, the inverse's ramp through the band */
} fsmc_sim_run_t;

/* Logged signals (docs/architecture.md, simulator step 5), index into fsmc_sim_out_t.trace. */
typedef enum {
    FSMC_SIG_Z = 0,   /* m */
    FSMC_SIG_W,       /* m/s */
    FSMC_SIG_Z_D,     /* m */
    FSMC_SIG_ZD_DOT,  /* m/s */
    FSMC_SIG_U_C,     /* N, controller command */
    FSMC_SIG_U_S,     /* N, rate-limited and saturated command */
    FSMC_SIG_U_A,     /* N, actuator force at t_k */
    FSMC_SIG_D,       /* N, disturbance at t_k */
    FSMC_SIG_S,       /* m/s */
    FSMC_SIG_S_NOM,   /* m/s */
    FSMC_SIG_LAM,     /* 1/s */
    FSMC_SIG_GAMMA,   /* m/s */
    FSMC_SIG_K,       /* N */
    FSMC_SIG_U_EQ,    /* N */
    FSMC_SIG_U_SW,    /* N */
    FSMC_SIG_Z_MEAS,  /* m, held reading the estimator got, after any delay (else NaN) */
    FSMC_SIG_Z_HAT,   /* m, estimate the controller acted on */
    FSMC_SIG_W_HAT,   /* m/s */
    FSMC_SIG_EST_INNOVATION, /* m, NaN between samples */
    FSMC_SIG_EST_NIS,        /* NaN between samples */
    FSMC_SIG_EST_X2,         /* m/s^2, kalman acceleration / model bias */
    FSMC_SIG_EST_W_STD,      /* m/s */
    FSMC_SIG_CURRENT, /* m/s, current at t_k (NaN for runs without one) */
    FSMC_SIG_V,       /* N, super-twisting integral term */
    FSMC_SIG_INTEGRAL,/* integral SMC (m s) / cascaded (m) integrator */
    FSMC_SIG_W_D,     /* m/s, cascaded rate demand */
    FSMC_SIG_U_FF,    /* N, cascaded feed-forward */
    FSMC_SIG_NONFINITE, /* 1 when the controller got a non-finite measurement (SMC, baselines) */
    FSMC_SIG_SURFACED,  /* 1 when the surface clamped z during period k - 1 (else 0) */
    FSMC_SIM_N_SIGNALS
} fsmc_signal_t;

/* Signals of each kind (defined in src/sim_signals.c, the one statement of this fact): bit s of
 * fsmc_sim_ctrl_signals(kind) (fsmc_ctrl_kind_t) is set when fsmc_sim_batch writes signal s
 * (fsmc_signal_t) from that controller, of fsmc_sim_est_signals(kind) (fsmc_est_kind_t) when it
 * writes s from that estimator; the other controller and estimator signals stay NaN. The plant,
 * reference, command, estimate and current signals (z ... d, z_meas, z_hat, w_hat, current) are
 * in neither mask. Unknown kinds give 0. fsmc_sim_signal_name gives the name signal sig takes in
 * the results of estimator kind est_kind when it is not the enumerator's own (lower case, no
 * FSMC_SIG_): "est_accel" (kalman) and "est_bias" (model) for FSMC_SIG_EST_X2; else NULL. */
uint64_t fsmc_sim_ctrl_signals(int32_t kind);
uint64_t fsmc_sim_est_signals(int32_t kind);
const char *fsmc_sim_signal_name(int32_t est_kind, int32_t sig);

typedef enum { FSMC_RUN_OK = 0, FSMC_RUN_DIVERGED = 1, FSMC_RUN_INVALID = 2 } fsmc_run_status_t;

/*
 * Caller-preallocated outputs. Every pointer may be NULL (not recorded).
 * trace[sig] : n_runs x n_out, row-major (run r, sample o at [r * n_out + o]), where
 *              n_out = fsmc_sim_n_out(cfg) and sample o is control step k = o * decimate;
 *              samples at or after n_valid are NaN.
 * metrics    : n_runs, status : n_runs (fsmc_run_status_t), n_valid : n_runs.
 */
typedef struct {
    fsmc_real_t *trace[FSMC_SIM_N_SIGNALS];
    fsmc_sim_metrics_t *metrics;
    int32_t *status;
    int64_t *n_valid;
} fsmc_sim_out_t;

/* ceil(n_steps / decimate): samples per run in each trace. */
int64_t fsmc_sim_n_out(const fsmc_sim_cfg_t *cfg);
/* Noise samples a run reads: (n_steps * substeps - 1) / hold_steps + 1. */
int64_t fsmc_sim_noise_needed(const fsmc_sim_cfg_t *cfg, int64_t hold_steps);

/* Validate one run against cfg (FSMC_OK or FSMC_ERR_CONFIG). */
fsmc_status_t fsmc_sim_run_check(const fsmc_sim_cfg_t *cfg, const fsmc_sim_run_t *run);

/*
 * Run n_runs independent closed loops with the same controller configuration, whose dt must equal
 * cfg->dt (the one control period). All inputs are validated first: on FSMC_ERR_CONFIG nothing is
 * simulated and status[r] (if given) is
 * FSMC_RUN_INVALID for each bad run and FSMC_RUN_OK for the others. Otherwise every run is
 * simulated and FSMC_OK is returned; a diverged run is not an error (status FSMC_RUN_DIVERGED).
 */
fsmc_status_t fsmc_sim_batch(const fsmc_sim_ctrl_cfg_t *ctrl, const fsmc_sim_cfg_t *cfg,
                             const fsmc_sim_run_t *runs, int64_t n_runs,
                             const fsmc_sim_out_t *out);

/* A single run: fsmc_sim_batch with n_runs = 1. */
fsmc_status_t fsmc_sim_run(const fsmc_sim_ctrl_cfg_t *ctrl, const fsmc_sim_cfg_t *cfg,
                           const fsmc_sim_run_t *run, const fsmc_sim_out_t *out);

/* ---------------------------------------------------------------- open-loop helpers (parity) */

/* y[i] = fsmc_fis_eval(fis, x + i * n_inputs) for i < n (x is n x n_inputs row-major). */
fsmc_status_t fsmc_fis_eval_many(const fsmc_fis_t *fis, int64_t n, const fsmc_real_t *x,
                                 fsmc_real_t *y);

/* Columns of fsmc_sim_ctrl_replay's output (u plus the controller signals). */
typedef enum {
    FSMC_REPLAY_U = 0,
    FSMC_REPLAY_S,
    FSMC_REPLAY_S_NOM,
    FSMC_REPLAY_LAM,
    FSMC_REPLAY_GAMMA,
    FSMC_REPLAY_K,
    FSMC_REPLAY_U_EQ,
    FSMC_REPLAY_U_SW,
    FSMC_REPLAY_N_COLS
} fsmc_replay_col_t;

/* Step one fresh controller through n given inputs (rows of in: t, z, w, z_d, zd_dot, zd_ddot);
 * out is n x FSMC_REPLAY_N_COLS, step_status (may be NULL) receives each step's status.
 * PID rows carry NaN signals; baseline rows NaN for the signals they do not have. */
fsmc_status_t fsmc_sim_ctrl_replay(const fsmc_sim_ctrl_cfg_t *ctrl, int64_t n,
                                   const fsmc_real_t *in, fsmc_real_t *out,
                                   int32_t *step_status);

/* ---------------------------------------------------------------- ABI description */

typedef struct {
    int32_t abi_version; /* FSMC_SIM_ABI_VERSION */
    int32_t real_size;   /* sizeof(fsmc_real_t): 8 double, 4 float */
    int32_t max_inputs, max_terms, max_rules, n_signals;
    int32_t sizeof_fis, sizeof_smc_cfg, sizeof_pid_cfg, sizeof_ctrl_cfg, sizeof_sim_cfg;
    int32_t sizeof_run, sizeof_out, sizeof_metrics;
    int32_t sizeof_est_cfg, sizeof_stsmc_cfg, sizeof_ismc_cfg, sizeof_cascade_cfg;
} fsmc_sim_abi_t;

/* Fill *abi (lets a foreign-function wrapper verify its struct mirrors). */
void fsmc_sim_abi(fsmc_sim_abi_t *abi);

/*
 * Layout of every field of every struct that crosses the library boundary, as the compiler that
 * built the library laid it out: one row per field (struct_name, field_name, its declared type
 * with the array bounds expanded, offsetof, sizeof), then one row per struct with field_name ""
 * and size = sizeof(struct). The Python binding (fuzzysmc.native) compares it field by field
 * with the layout it derives from these headers and refuses the library on any difference, or
 * on a struct field that has no row here (add the row in src/sim_abi.c when adding a field).
 * With GCC or Clang each row's type is checked at compile time (__builtin_types_compatible_p).
 */
typedef struct {
    const char *struct_name; /* typedef name, e.g. "fsmc_sim_run_t" */
    const char *field_name;  /* "" for the row giving sizeof(struct) */
    const char *field_type;  /* e.g. "fsmc_real_t", "int32_t[4]", "const fsmc_fis_t *" */
    int64_t offset;          /* bytes, offsetof(struct, field) */
    int64_t size;            /* bytes, sizeof(field) (or of the struct) */
} fsmc_abi_field_t;

/* Sets *rows to the library's static table and returns its number of rows. */
int64_t fsmc_sim_abi_fields(const fsmc_abi_field_t **rows);

/* ---------------------------------------------------------------- incremental controller */

/*
 * One controller stepped once per control period by its caller (a vehicle loop, the MAVLink
 * bridge of the Python package), with the same dispatcher as fsmc_sim_batch and
 * fsmc_sim_ctrl_replay: n calls of fsmc_sim_ctrl_step after fsmc_sim_ctrl_init give, bit for bit,
 * the rows of fsmc_sim_ctrl_replay over the same inputs. The state is caller-owned plain data:
 * nothing allocates, nothing is global, and distinct states may be stepped from distinct threads.
 */

/* State of one controller of any kind (the member of its kind is used). It keeps the FIS
 * pointers of the configuration: the FIS must outlive the state. has_est/est belong to the
 * batch's dispatcher; fsmc_sim_ctrl_init leaves the estimator off (has_est = 0). */
typedef struct {
    int32_t kind; /* fsmc_ctrl_kind_t */
    fsmc_smc_t smc;
    fsmc_pid_t pid;
    fsmc_stsmc_t stsmc;
    fsmc_ismc_t ismc;
    fsmc_cascade_t cascade;
    int32_t has_est;
    fsmc_est_t est;
} fsmc_sim_ctrl_state_t;

/* Validate cfg and reset the state, as fsmc_sim_ctrl_replay does: PID and the baselines integrate
 * with cfg->dt, the estimator of cfg is not used. Returns FSMC_OK,
 * FSMC_ERR_NULL or FSMC_ERR_CONFIG (an unknown kind or a value the kind's init rejects). */
fsmc_status_t fsmc_sim_ctrl_init(fsmc_sim_ctrl_state_t *state, const fsmc_sim_ctrl_cfg_t *cfg);

/* Forget the integrators, gates and first-step flags (the configuration is kept). */
void fsmc_sim_ctrl_reset(fsmc_sim_ctrl_state_t *state);

/* One step (fsmc/ctrl.h): in->t [s], the measured depth in->z [m] and heave rate in->w [m/s]
 * (positive down) and the reference in->z_d [m], in->zd_dot [m/s], in->zd_ddot [m/s^2]; *out
 * receives every signal (NaN for the signals the kind does not have). Returns FSMC_OK,
 * FSMC_ERR_NONFINITE for a rejected step (a non-finite input or command: out->u = 0,
 * out->nonfinite = 1, the state unchanged), or FSMC_ERR_NULL (nothing written). */
fsmc_status_t fsmc_sim_ctrl_step(fsmc_sim_ctrl_state_t *state, const fsmc_ctrl_in_t *in,
                                 fsmc_ctrl_out_t *out);

/* ---------------------------------------------------------------- incremental estimator */

/*
 * The estimator of a batch stepped by its caller (the MAVLink bridge when the vehicle sends no
 * heave rate), built as fsmc_sim_batch builds it: fsmc_sim_est_init configures *state from
 * cfg->est with cfg->dt replacing cfg->est.dt (the batch's own estimator is built by this
 * function), and fsmc_sim_est_step is the batch's per-period call
 * (fsmc_est_step of fsmc/estimators.h, whose non-finite rules apply): y the latest (held) depth
 * reading [m], fresh = 1 when y is a new sample, u the saturated command of the previous period
 * [N] (0 at the first call). n steps after init or reset give, bit for bit, the z_hat, w_hat and
 * est_* signals a batch with this estimator computes from the same readings and commands. The
 * state is caller-owned plain data; nothing allocates, nothing is global.
 */

/* FSMC_OK, FSMC_ERR_NULL, or FSMC_ERR_CONFIG (kind FSMC_EST_NONE or a value fsmc_est_init
 * rejects; *state is then untouched). */
fsmc_status_t fsmc_sim_est_init(fsmc_est_t *state, const fsmc_sim_ctrl_cfg_t *cfg);
/* Forget the state (the next step initialises from its reading). */
void fsmc_sim_est_reset(fsmc_est_t *state);
/* One control period; returns what fsmc_est_step returns (FSMC_OK, FSMC_ERR_NONFINITE with the
 * safe output of fsmc/estimators.h, FSMC_ERR_NULL). */
fsmc_status_t fsmc_sim_est_step(fsmc_est_t *state, fsmc_real_t y, int32_t fresh, fsmc_real_t u,
                                fsmc_est_out_t *out);

#ifdef __cplusplus
}
#endif

#endif /* FSMC_SIM_BATCH_H */
