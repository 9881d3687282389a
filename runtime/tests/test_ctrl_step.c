/* The incremental controller fsmc_sim_ctrl_init/reset/step (fsmc/sim.h): for every kind, n steps
 * equal the n rows of fsmc_sim_ctrl_replay bit for bit and the kind's own step function (an
 * independent path), and write every field of fsmc_ctrl_out_t with its documented value
 * (fsmc/ctrl.h, checked against fsmc_sim_ctrl_signals); rejected steps (NaN depth, NaN z_d,
 * Inf t) command 0, flag nonfinite and leave the state alone; reset equals a fresh init; two
 * states do not share anything; bad arguments are refused without touching the state. */
#include <stddef.h>

#include "test_util.h"

enum { N = 64 };

static fsmc_fis_t g_slope, g_intercept, g_gain;
static fsmc_real_t g_in[N][6];

/* Inputs of a dive towards 5 m with three rejected rows (NaN z, NaN z_d, Inf t). */
static void make_inputs(void)
{
    int i;
    for (i = 0; i < N; ++i) {
        const double t = 0.05 * i;
        g_in[i][0] = (fsmc_real_t)t;
        g_in[i][1] = (fsmc_real_t)(5.0 * (1.0 - exp(-0.4 * t)) + 0.02 * sin(7.0 * t));
        g_in[i][2] = (fsmc_real_t)(2.0 * exp(-0.4 * t) + 0.1 * cos(5.0 * t));
        g_in[i][3] = (fsmc_real_t)(i < 10 ? 0.5 * i : 5.0);
        g_in[i][4] = (fsmc_real_t)(i < 10 ? 0.1 : 0.0);
        g_in[i][5] = (fsmc_real_t)(i == 9 ? -0.2 : 0.0);
    }
    g_in[7][1] = (fsmc_real_t)NAN;       /* no depth */
    g_in[20][3] = (fsmc_real_t)NAN;      /* no set point */
    g_in[33][0] = (fsmc_real_t)INFINITY; /* a broken clock */
}

static fsmc_sim_ctrl_cfg_t make_cfg(int kind, int fuzzy)
{
    fsmc_sim_ctrl_cfg_t c = tu_paper_smc();
    c.kind = kind;
    if (fuzzy) {
        c.smc.slope = &g_slope;
        c.smc.intercept = &g_intercept;
        c.smc.gain = &g_gain;
        c.smc.gating = FSMC_GATE_INITIAL;
    }
    c.stsmc.sigma = FSMC_R(1.0);
    c.stsmc.lam = FSMC_R(0.3);
    c.stsmc.k1 = FSMC_R(15.0);
    c.stsmc.k2 = FSMC_R(4.0);
    c.stsmc.model.m_hat = FSMC_R(50.0);
    c.stsmc.model.c_hat = FSMC_R(250.0);
    c.stsmc.model.d_hat = FSMC_R(1.5);
    c.ismc.sigma = FSMC_R(-1.0);
    c.ismc.lam = FSMC_R(0.25);
    c.ismc.k = FSMC_R(20.0);
    c.ismc.model.m_hat = FSMC_R(50.0);
    c.ismc.model.c_hat = FSMC_R(250.0);
    c.ismc.model.d_hat = FSMC_R(0.0);
    c.ismc.switching = FSMC_SW_SAT;
    c.ismc.initial = FSMC_ISMC_ZERO_SURFACE;
    c.cascade.kp_depth = FSMC_R(0.8);
    c.cascade.kp_rate = FSMC_R(120.0);
    c.cascade.ki_rate = FSMC_R(30.0);
    c.cascade.rate_max = FSMC_R(0.5);
    c.cascade.u_limit = FSMC_R(80.0);
    c.cascade.lam = FSMC_R(0.2);
    c.cascade.model.m_hat = FSMC_R(50.0);
    c.cascade.model.c_hat = FSMC_R(250.0);
    c.cascade.model.d_hat = FSMC_R(1.0);
    c.cascade.feedforward = 1;
    c.dt = FSMC_R(0.05);                                      /* s, every kind's period */
    c.phi = (kind == FSMC_CTRL_ISMC) ? FSMC_R(0.05) : FSMC_R(0.01); /* m/s */
    c.est.kind = FSMC_EST_KALMAN; /* ignored by the incremental controller and the replay */
    return c;
}

static int same_real(fsmc_real_t a, fsmc_real_t b) { return a == b || (a != a && b != b); }

static int sig_same(const fsmc_ctrl_out_t *a, const fsmc_ctrl_out_t *b)
{
    return same_real(a->u, b->u) && same_real(a->s, b->s) && same_real(a->s_nom, b->s_nom) &&
           same_real(a->lam, b->lam) && same_real(a->gamma, b->gamma) &&
           same_real(a->k, b->k) && same_real(a->u_eq, b->u_eq) &&
           same_real(a->u_sw, b->u_sw) && same_real(a->v, b->v) &&
           same_real(a->integral, b->integral) && same_real(a->w_d, b->w_d) &&
           same_real(a->u_ff, b->u_ff) && same_real(a->nonfinite, b->nonfinite);
}

static fsmc_status_t step_row(fsmc_sim_ctrl_state_t *s, int i, fsmc_ctrl_out_t *o)
{
    const fsmc_real_t *a = g_in[i];
    const fsmc_ctrl_in_t in = {a[0], a[1], a[2], a[3], a[4], a[5]};
    return fsmc_sim_ctrl_step(s, &in, o);
}

static int is_rejected_row(int i) { return i == 7 || i == 20 || i == 33; }

/* The kind's own step function on its own state: the oracle independent of the dispatcher. */
static fsmc_status_t direct_step(int kind, void *obj, int i, fsmc_ctrl_out_t *o)
{
    const fsmc_real_t *a = g_in[i];
    const fsmc_ctrl_in_t in = {a[0], a[1], a[2], a[3], a[4], a[5]};
    switch (kind) {
    case FSMC_CTRL_SMC:
        return fsmc_smc_step((fsmc_smc_t *)obj, &in, o);
    case FSMC_CTRL_PID:
        return fsmc_pid_step((fsmc_pid_t *)obj, &in, o);
    case FSMC_CTRL_STSMC:
        return fsmc_stsmc_step((fsmc_stsmc_t *)obj, &in, o);
    case FSMC_CTRL_ISMC:
        return fsmc_ismc_step((fsmc_ismc_t *)obj, &in, o);
    default:
        return fsmc_cascade_step((fsmc_cascade_t *)obj, &in, o);
    }
}

/* Each field of fsmc_ctrl_out_t but u, and its signal in the table of fsmc_sim_ctrl_signals. */
static const struct {
    size_t offset;
    int sig;
} g_fields[] = {
    {offsetof(fsmc_ctrl_out_t, s), FSMC_SIG_S},
    {offsetof(fsmc_ctrl_out_t, s_nom), FSMC_SIG_S_NOM},
    {offsetof(fsmc_ctrl_out_t, lam), FSMC_SIG_LAM},
    {offsetof(fsmc_ctrl_out_t, gamma), FSMC_SIG_GAMMA},
    {offsetof(fsmc_ctrl_out_t, k), FSMC_SIG_K},
    {offsetof(fsmc_ctrl_out_t, u_eq), FSMC_SIG_U_EQ},
    {offsetof(fsmc_ctrl_out_t, u_sw), FSMC_SIG_U_SW},
    {offsetof(fsmc_ctrl_out_t, v), FSMC_SIG_V},
    {offsetof(fsmc_ctrl_out_t, integral), FSMC_SIG_INTEGRAL},
    {offsetof(fsmc_ctrl_out_t, w_d), FSMC_SIG_W_D},
    {offsetof(fsmc_ctrl_out_t, u_ff), FSMC_SIG_U_FF},
    {offsetof(fsmc_ctrl_out_t, nonfinite), FSMC_SIG_NONFINITE},
};

static fsmc_real_t field_of(const fsmc_ctrl_out_t *o, size_t offset)
{
    fsmc_real_t x;
    memcpy(&x, (const char *)o + offset, sizeof x);
    return x;
}

/* The documented values of fsmc/ctrl.h: a step writes every field; an accepted step's signals
 * are finite exactly where fsmc_sim_ctrl_signals says the kind has them and NaN elsewhere, with
 * nonfinite = 0; a rejected step has u = 0, nonfinite = 1, u_eq = u_sw = 0 (kinds with an
 * equivalent control) and every other field NaN. */
static int documented_values(int kind, const fsmc_ctrl_out_t *o, int rejected)
{
    const uint64_t bits = fsmc_sim_ctrl_signals(kind);
    const int has_eq = (bits >> FSMC_SIG_U_EQ) & 1u;
    size_t j;
    if (rejected) {
        if (!(o->u == FSMC_R(0.0) && o->nonfinite == FSMC_R(1.0))) {
            return 0;
        }
    } else if (!(isfinite(o->u) && o->nonfinite == FSMC_R(0.0))) {
        return 0;
    }
    for (j = 0; j < sizeof g_fields / sizeof g_fields[0]; ++j) {
        const fsmc_real_t x = field_of(o, g_fields[j].offset);
        const int has = (int)((bits >> g_fields[j].sig) & 1u);
        if (g_fields[j].sig == FSMC_SIG_NONFINITE) {
            if (!has) {
                return 0; /* every kind reports its rejections */
            }
            continue;
        }
        if (rejected) {
            const int eq = g_fields[j].sig == FSMC_SIG_U_EQ || g_fields[j].sig == FSMC_SIG_U_SW;
            if (!((eq && has_eq) ? x == FSMC_R(0.0) : x != x)) {
                return 0;
            }
        } else if (has ? !isfinite(x) : x == x) {
            return 0;
        }
    }
    return 1;
}

static void test_documented_values(int kind)
{
    const fsmc_sim_ctrl_cfg_t cfg = make_cfg(kind, kind == FSMC_CTRL_SMC);
    fsmc_sim_ctrl_state_t state;
    int i, ok = 1;
    TU_CHECK(fsmc_sim_ctrl_init(&state, &cfg) == FSMC_OK, "init kind %d", kind);
    for (i = 0; i < N; ++i) {
        fsmc_ctrl_out_t o;
        size_t j;
        o.u = FSMC_R(12345.0); /* a sentinel in every field: each must be overwritten */
        for (j = 0; j < sizeof g_fields / sizeof g_fields[0]; ++j) {
            const fsmc_real_t sentinel = FSMC_R(12345.0);
            memcpy((char *)&o + g_fields[j].offset, &sentinel, sizeof sentinel);
        }
        (void)step_row(&state, i, &o);
        ok = ok && documented_values(kind, &o, is_rejected_row(i));
    }
    TU_CHECK(ok, "kind %d: every field of fsmc_ctrl_out_t has its documented value", kind);
    TU_CHECK(sizeof(fsmc_ctrl_out_t) == (sizeof g_fields / sizeof g_fields[0] + 1) *
                                            sizeof(fsmc_real_t),
             "the table above lists every field of fsmc_ctrl_out_t");
}

static void test_kind(int kind, int fuzzy)
{
    const fsmc_sim_ctrl_cfg_t cfg = make_cfg(kind, fuzzy);
    fsmc_sim_ctrl_state_t state, again;
    fsmc_smc_t smc;
    fsmc_pid_t pid;
    fsmc_stsmc_t stsmc;
    fsmc_ismc_t ismc;
    fsmc_cascade_t cascade;
    void *obj;
    static fsmc_real_t rep[N][FSMC_REPLAY_N_COLS];
    static fsmc_ctrl_out_t first[N];
    int32_t rep_st[N];
    int i, same_rep = 1, same_direct = 1, same_reset = 1, rejected_ok = 1, accepted_ok = 1;

    TU_CHECK(fsmc_sim_ctrl_init(&state, &cfg) == FSMC_OK, "init kind %d", kind);
    TU_CHECK(state.has_est == 0, "kind %d: the estimator stays off", kind);
    TU_CHECK(fsmc_sim_ctrl_replay(&cfg, N, &g_in[0][0], &rep[0][0], rep_st) == FSMC_OK,
             "replay kind %d", kind);
    /* the direct controllers get the configuration's one dt and phi in their own fields */
    switch (kind) {
    case FSMC_CTRL_SMC: {
        fsmc_smc_cfg_t g = cfg.smc;
        g.phi = cfg.phi;
        TU_CHECK(fsmc_smc_init(&smc, &g) == FSMC_OK, "direct SMC");
        obj = &smc;
        break;
    }
    case FSMC_CTRL_PID: {
        fsmc_pid_cfg_t g = cfg.pid;
        g.dt = cfg.dt;
        TU_CHECK(fsmc_pid_init(&pid, &g) == FSMC_OK, "direct PID");
        obj = &pid;
        break;
    }
    case FSMC_CTRL_STSMC: {
        fsmc_stsmc_cfg_t g = cfg.stsmc;
        g.dt = cfg.dt;
        TU_CHECK(fsmc_stsmc_init(&stsmc, &g) == FSMC_OK, "direct STSMC");
        obj = &stsmc;
        break;
    }
    case FSMC_CTRL_ISMC: {
        fsmc_ismc_cfg_t g = cfg.ismc;
        g.dt = cfg.dt;
        g.phi = cfg.phi;
        TU_CHECK(fsmc_ismc_init(&ismc, &g) == FSMC_OK, "direct ISMC");
        obj = &ismc;
        break;
    }
    default: {
        fsmc_cascade_cfg_t g = cfg.cascade;
        g.dt = cfg.dt;
        TU_CHECK(fsmc_cascade_init(&cascade, &g) == FSMC_OK, "direct cascade");
        obj = &cascade;
        break;
    }
    }
    for (i = 0; i < N; ++i) {
        fsmc_ctrl_out_t d;
        const fsmc_status_t st = step_row(&state, i, &first[i]);
        const fsmc_status_t sd = direct_step(kind, obj, i, &d);
        const fsmc_ctrl_out_t *o = &first[i];
        same_rep = same_rep && (int32_t)st == rep_st[i] && same_real(o->u, rep[i][FSMC_REPLAY_U]) &&
                   same_real(o->s, rep[i][FSMC_REPLAY_S]) &&
                   same_real(o->s_nom, rep[i][FSMC_REPLAY_S_NOM]) &&
                   same_real(o->lam, rep[i][FSMC_REPLAY_LAM]) &&
                   same_real(o->gamma, rep[i][FSMC_REPLAY_GAMMA]) &&
                   same_real(o->k, rep[i][FSMC_REPLAY_K]) &&
                   same_real(o->u_eq, rep[i][FSMC_REPLAY_U_EQ]) &&
                   same_real(o->u_sw, rep[i][FSMC_REPLAY_U_SW]);
        same_direct = same_direct && st == sd && sig_same(o, &d);
        if (is_rejected_row(i)) {
            rejected_ok = rejected_ok && st == FSMC_ERR_NONFINITE && o->u == FSMC_R(0.0) &&
                          o->nonfinite == FSMC_R(1.0);
        } else {
            accepted_ok = accepted_ok && st == FSMC_OK && isfinite(o->u) &&
                          o->nonfinite == FSMC_R(0.0);
        }
    }
    TU_CHECK(same_rep, "kind %d fuzzy %d: steps == replay rows bit for bit", kind, fuzzy);
    TU_CHECK(same_direct, "kind %d fuzzy %d: steps == the kind's own step", kind, fuzzy);
    TU_CHECK(rejected_ok, "kind %d: NaN z, NaN z_d, Inf t rejected with u = 0", kind);
    TU_CHECK(accepted_ok, "kind %d: finite rows accepted", kind);

    /* reset == a fresh init: the same sequence again */
    fsmc_sim_ctrl_reset(&state);
    for (i = 0; i < N; ++i) {
        fsmc_ctrl_out_t o;
        const fsmc_status_t st = step_row(&state, i, &o);
        same_reset = same_reset && (int32_t)st == rep_st[i] && sig_same(&o, &first[i]);
    }
    TU_CHECK(same_reset, "kind %d: reset then the same rows gives the same outputs", kind);

    /* a rejected step leaves the state alone: skipping row 7 changes nothing after it */
    {
        int same_skip = 1;
        TU_CHECK(fsmc_sim_ctrl_init(&again, &cfg) == FSMC_OK, "init again");
        for (i = 0; i < 20; ++i) {
            fsmc_ctrl_out_t o;
            if (i == 7) {
                continue;
            }
            (void)step_row(&again, i, &o);
            same_skip = same_skip && sig_same(&o, &first[i]);
        }
        TU_CHECK(same_skip, "kind %d: the state is unchanged by a rejected step", kind);
    }
}

/* Two states stepped alternately equal each stepped alone (nothing shared, nothing global). */
static void test_independent_states(void)
{
    const fsmc_sim_ctrl_cfg_t a_cfg = make_cfg(FSMC_CTRL_SMC, 1);
    const fsmc_sim_ctrl_cfg_t b_cfg = make_cfg(FSMC_CTRL_ISMC, 0);
    static fsmc_ctrl_out_t a_alone[N], b_alone[N];
    fsmc_sim_ctrl_state_t a, b;
    int i, same = 1;
    fsmc_sim_ctrl_init(&a, &a_cfg);
    for (i = 0; i < N; ++i) {
        (void)step_row(&a, i, &a_alone[i]);
    }
    fsmc_sim_ctrl_init(&b, &b_cfg);
    for (i = 0; i < N; ++i) {
        (void)step_row(&b, N - 1 - i, &b_alone[i]); /* other rows, in reverse */
    }
    fsmc_sim_ctrl_init(&a, &a_cfg);
    fsmc_sim_ctrl_init(&b, &b_cfg);
    for (i = 0; i < N; ++i) {
        fsmc_ctrl_out_t oa, ob;
        (void)step_row(&a, i, &oa);
        (void)step_row(&b, N - 1 - i, &ob);
        same = same && sig_same(&oa, &a_alone[i]) && sig_same(&ob, &b_alone[i]);
    }
    TU_CHECK(same, "interleaved states do not disturb each other");
}

static void test_errors(void)
{
    fsmc_sim_ctrl_cfg_t cfg = make_cfg(FSMC_CTRL_SMC, 0);
    fsmc_sim_ctrl_state_t state, before;
    fsmc_ctrl_out_t o;
    memset(&state, 0x5a, sizeof state);
    memcpy(&before, &state, sizeof state);
    TU_CHECK(fsmc_sim_ctrl_init(0, &cfg) == FSMC_ERR_NULL, "NULL state");
    TU_CHECK(fsmc_sim_ctrl_init(&state, 0) == FSMC_ERR_NULL, "NULL cfg");
    cfg.kind = 99;
    TU_CHECK(fsmc_sim_ctrl_init(&state, &cfg) == FSMC_ERR_CONFIG, "unknown kind");
    cfg = make_cfg(FSMC_CTRL_SMC, 0);
    cfg.smc.lam = FSMC_R(-1.0);
    TU_CHECK(fsmc_sim_ctrl_init(&state, &cfg) == FSMC_ERR_CONFIG, "lam < 0");
    cfg = make_cfg(FSMC_CTRL_PID, 0);
    cfg.dt = FSMC_R(0.0);
    TU_CHECK(fsmc_sim_ctrl_init(&state, &cfg) == FSMC_ERR_CONFIG, "PID dt = 0");
    cfg = make_cfg(FSMC_CTRL_PID, 0);
    cfg.pid.dt = FSMC_R(0.0); /* not read: cfg.dt is the period */
    TU_CHECK(fsmc_sim_ctrl_init(&state, &cfg) == FSMC_OK, "PID's own dt is not read");
    memcpy(&state, &before, sizeof state);
    cfg = make_cfg(FSMC_CTRL_CASCADE, 0);
    cfg.cascade.model.m_hat = FSMC_R(0.0); /* the one rule of fsmc_model_check */
    TU_CHECK(fsmc_sim_ctrl_init(&state, &cfg) == FSMC_ERR_CONFIG, "cascade m_hat = 0");
    TU_CHECK(memcmp(&state, &before, sizeof state) == 0, "a refused init leaves the state");
    cfg = make_cfg(FSMC_CTRL_SMC, 0);
    TU_CHECK(fsmc_sim_ctrl_init(&state, &cfg) == FSMC_OK, "init");
    {
        const fsmc_ctrl_in_t in = {0, 0, 0, 0, 0, 0};
        TU_CHECK(fsmc_sim_ctrl_step(0, &in, &o) == FSMC_ERR_NULL, "NULL state step");
        TU_CHECK(fsmc_sim_ctrl_step(&state, &in, 0) == FSMC_ERR_NULL, "NULL out");
        TU_CHECK(fsmc_sim_ctrl_step(&state, 0, &o) == FSMC_ERR_NULL, "NULL in");
    }
    fsmc_sim_ctrl_reset(0); /* no crash */
}

/* Closed form: the paper's SMC at rest 1 m above a 1 m step, beyond the boundary layer:
 * e = -1, e_dot = 0, s = lam e = -0.2 < -phi: u = m_hat (-lam e_dot) + c w|w| + d + K = K. */
static void test_closed_form(void)
{
    const fsmc_sim_ctrl_cfg_t cfg = make_cfg(FSMC_CTRL_SMC, 0);
    fsmc_sim_ctrl_state_t state;
    const fsmc_ctrl_in_t in = {0, 0, 0, FSMC_R(1.0), 0, 0};
    fsmc_ctrl_out_t o;
    fsmc_sim_ctrl_init(&state, &cfg);
    TU_CHECK(fsmc_sim_ctrl_step(&state, &in, &o) == FSMC_OK, "step");
    TU_CLOSE(o.u, 20.0, 4 * TU_EPS, 0.0);
    TU_CLOSE(o.s, -0.2, 4 * TU_EPS, 0.0);
    TU_CHECK(o.v != o.v && o.integral != o.integral, "no baseline signals for the SMC");
}

/* The incremental estimator: the batch's construction (cfg->dt replaces cfg->est.dt), then the same
 * steps as fsmc_est_step on a directly built estimator, bit for bit; the refusals. */
static void test_estimator(void)
{
    fsmc_sim_ctrl_cfg_t cfg = make_cfg(FSMC_CTRL_SMC, 0);
    fsmc_est_t inc, direct, before;
    fsmc_est_cfg_t e;
    fsmc_est_out_t a, b;
    int i, same = 1;
    const fsmc_real_t dt = FSMC_R(0.05);
    memset(&cfg.est, 0, sizeof cfg.est);
    cfg.est.kind = FSMC_EST_KALMAN;
    cfg.est.dt = FSMC_R(123.0); /* replaced by cfg.dt */
    cfg.dt = dt;
    cfg.est.jerk_psd = FSMC_R(0.2);
    cfg.est.noise_std = FSMC_R(0.01);
    cfg.est.init_std_w = FSMC_R(0.5);
    cfg.est.init_std_x2 = FSMC_R(0.5);
    TU_CHECK(fsmc_sim_est_init(&inc, &cfg) == FSMC_OK, "est init");
    e = cfg.est;
    e.dt = dt;
    TU_CHECK(fsmc_est_init(&direct, &e) == FSMC_OK, "direct est init");
    for (i = 0; i < N; ++i) {
        const fsmc_real_t y = g_in[i][1];
        const int32_t fresh = (i % 2 == 0) ? 1 : 0;
        const fsmc_real_t u = FSMC_R(3.0) * (fsmc_real_t)(i % 7);
        const fsmc_status_t s1 = fsmc_sim_est_step(&inc, y, fresh, u, &a);
        const fsmc_status_t s2 = fsmc_est_step(&direct, y, fresh, u, &b);
        same = same && s1 == s2 && same_real(a.z_hat, b.z_hat) && same_real(a.w_hat, b.w_hat) &&
               same_real(a.innovation, b.innovation) && same_real(a.x2, b.x2);
    }
    TU_CHECK(same, "fsmc_sim_est_step == fsmc_est_step bit for bit");
    fsmc_sim_est_reset(&inc);
    TU_CHECK(inc.first == 1, "reset: the next step initialises");
    before = inc;
    cfg.est.kind = FSMC_EST_NONE;
    TU_CHECK(fsmc_sim_est_init(&inc, &cfg) == FSMC_ERR_CONFIG, "kind none refused");
    cfg.est.kind = FSMC_EST_KALMAN;
    cfg.dt = FSMC_R(0.0);
    TU_CHECK(fsmc_sim_est_init(&inc, &cfg) == FSMC_ERR_CONFIG, "dt = 0 refused");
    cfg.dt = dt;
    TU_CHECK(memcmp(&inc, &before, sizeof inc) == 0, "a refused init leaves the state");
    TU_CHECK(fsmc_sim_est_init(0, &cfg) == FSMC_ERR_NULL, "NULL state");
    TU_CHECK(fsmc_sim_est_init(&inc, 0) == FSMC_ERR_NULL, "NULL cfg");
    TU_CHECK(fsmc_sim_est_step(&inc, 0, 1, 0, 0) == FSMC_ERR_NULL, "NULL out");
    fsmc_sim_est_reset(0); /* no crash */
}

int main(void)
{
    int kind;
    make_inputs();
    tu_table1(&g_slope, FSMC_R(5.0), FSMC_R(1.0), FSMC_R(0.1), FSMC_R(0.05),
              FSMC_CONJ_PRODUCT, FSMC_DEFUZZ_WEIGHTED_AVERAGE);
    tu_table2(&g_intercept, FSMC_R(5.0), FSMC_R(1.0), FSMC_R(0.01));
    tu_gain(&g_gain, FSMC_R(0.5), FSMC_R(10.0), FSMC_R(20.0), FSMC_R(30.0));
    for (kind = FSMC_CTRL_SMC; kind <= FSMC_CTRL_CASCADE; ++kind) {
        test_kind(kind, 0);
        test_documented_values(kind);
    }
    test_kind(FSMC_CTRL_SMC, 1);
    test_independent_states();
    test_errors();
    test_closed_form();
    test_estimator();
    return tu_summary("ctrl_step");
}
