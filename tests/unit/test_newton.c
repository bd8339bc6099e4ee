/*
 * test_newton.c - the Newton iteration of a step (SPEC.md 7): quadratic
 * convergence near a solution, the fixed iteration count (no early
 * exit), the converge mode and what dmm_step_info reports.
 *
 * The iteration is driven through dmm_step with cfg.iterations = 1, 2, ...
 * from the same committed state (rebuilt by replaying the same history),
 * so the sequence is the one the device runs; and once more by calling
 * the assembly and LU directly, which must give the same numbers.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dmm_assemble.h"
#include "dmm_lu.h"
#include "dmm_step.h"
#include "dmm_test.h"

#define EPS ((double)FLT_EPSILON)
#define HISTORY 15 /* steps of the appendix-B activation ramp replayed */
#define KMAX 6
/* The step under test: from the ramp's 0.375 to 0.6 at once.  Newton
 * starts at the committed state extrapolated at its velocity; along the
 * smooth ramp that start is already within float rounding of the
 * solution, so a jump gives the iteration something to converge from. */
#define NEXT_ACT 0.6f

static dmm_test_fixture fx;

/* Activation of the thesis ramp at step k (40 steps from 0 to 1). */
static float ramp(int k)
{
    return k >= 40 ? 1.0f : (float)k / 40.0f;
}

/* Appendix B at dt = 0.025 after HISTORY converged steps of the ramp. */
static void replay(uint8_t integ)
{
    dmm_settings cfg = dmm_settings_default(0.025f);
    int k;
    cfg.integrator = integ;
    dmm_test_appendix_b(&fx.store, &fx.model);
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    for (k = 1; k <= HISTORY; k++) {
        assert_int_equal(dmm_step(&fx.inst, ramp(k)), DMM_OK);
        assert_int_equal(fx.inst.info.outcome, DMM_CONVERGED);
    }
}

/* max|R| at the start of the next step (the committed state). */
static double start_residual(uint8_t integ)
{
    dmm_instance *in = &fx.inst;
    dmm_asm_norms n;
    float act;
    replay(integ);
    act = dmm_test_step_start(in, NEXT_ACT); /* the iterate dmm_step starts from */
    assert_int_equal(dmm_asm_eval(in, act, 0, &n), DMM_CONVERGED);
    return (double)n.residual;
}

/* max|R| after exactly K updates of the next step, through dmm_step. */
static double residual_after(uint8_t integ, int K)
{
    replay(integ);
    fx.inst.cfg.iterations = (uint16_t)K; /* the instance's own copy */
    (void)dmm_step(&fx.inst, NEXT_ACT);
    assert_int_equal(fx.inst.info.iterations, K);
    assert_true(isfinite(fx.inst.info.residual));
    return (double)fx.inst.info.residual;
}

/* One plain Newton update by hand: assemble, factor, solve, z += dz.
 * Returns max|R| before the update. */
static double newton_update(dmm_instance *in, float act)
{
    const dmm_model *m = in->model;
    dmm_asm_norms n;
    int d;
    assert_int_equal(dmm_asm_eval(in, act, 1, &n), DMM_CONVERGED);
    {
        dmm_lu_shape sh = m->jac_kind == DMM_JAC_BAND
                              ? dmm_lu_band(m->n_unknowns, m->band,
                                            m->band, in->reach)
                              : dmm_lu_dense(m->n_unknowns, in->reach);
        assert_int_equal(dmm_lu_factor(in->jac, &sh, in->piv), 0);
        dmm_lu_solve(in->jac, &sh, in->piv, in->rhs);
    }
    for (d = 0; d < 2 * m->n_nodes; d++) {
        if (m->unk[d] >= 0) in->dus[d] += in->rhs[m->unk[d]];
    }
    in->lams[0] += in->rhs[m->panel[0].lam];
    return (double)n.residual;
}

/* The step's sequence by hand from the committed state: r[k] = max|R|
 * after k updates, k = 0..kmax (the iterate ends after kmax + 1). */
static void manual_sequence(uint8_t integ, double *r, int kmax)
{
    dmm_instance *in = &fx.inst;
    float act;
    int k;
    (void)start_residual(integ); /* leaves the iterate at the start */
    act = integ == DMM_WILSON
              ? in->activation + in->cfg.theta * (NEXT_ACT - in->activation)
              : NEXT_ACT;
    for (k = 0; k <= kmax; k++) r[k] = newton_update(in, act);
}

/* Quadratic convergence of the step's own sequence.  With
 * e_k+1 = C e_k^2 the observed order p = log(e2/e1) / log(e1/e0) is
 * exactly 2 and C_k = e_k+1 / e_k^2 constant; converging linearly at rate
 * rho gives p = 1 and C_k growing by 1/rho per step.  From the natural
 * start only two updates are clear of float effects (e0 ~ 5-7 N; after
 * two updates 1e-3..1e-2 N, within two decades of the rounding level
 * 8 eps force_scale = 6e-5 N, where the float LU's relative error also
 * adds a small linear term).  So: p in [1.6, 2.4], C1 <= 4 C0 (a linear
 * rate of 0.25 or slower fails), and then the rounding level. */
static void check_quadratic(const double *e, double force_scale)
{
    double floor_r = 8.0 * EPS * force_scale;
    double p = log(e[2] / e[1]) / log(e[1] / e[0]);
    double c0 = e[1] / (e[0] * e[0]), c1 = e[2] / (e[1] * e[1]);
    int k;
    print_message("order p = %.3f, C0 = %.4g /N, C1 = %.4g /N\n", p, c0, c1);
    assert_true(e[2] > 10.0 * floor_r);
    assert_true(p >= 1.6 && p <= 2.4);
    assert_true(c1 <= 4.0 * c0);
    /* still quadratic, then at the rounding level */
    for (k = 3; k <= KMAX; k++) {
        assert_close(e[k], 0.0, fmax(floor_r, 4.0 * c1 * e[k - 1] * e[k - 1]), 0.0);
    }
}

static void print_sequence(const char *what, const double *e, int kmax)
{
    char line[256];
    size_t len = 0;
    int k;
    for (k = 0; k <= kmax && len + 12 < sizeof line; k++) {
        len += (size_t)snprintf(line + len, sizeof line - len, " %.3e", e[k]);
    }
    print_message("%s:%s\n", what, line);
}

static void check_integrator(uint8_t integ, const char *name)
{
    double e[KMAX + 1], m[KMAX + 1];
    int k;
    e[0] = start_residual(integ);
    for (k = 1; k <= KMAX; k++) e[k] = residual_after(integ, k);
    print_sequence(name, e, KMAX);
    check_quadratic(e, (double)fx.model.force_scale);
    /* near the solution dmm_step's update is the plain Newton update */
    manual_sequence(integ, m, KMAX);
    for (k = 0; k <= KMAX; k++) {
        assert_close(m[k], e[k], 8.0 * EPS * (double)fx.model.force_scale, 1e-3);
    }
}

static void test_sequence_wilson(void **state)
{
    (void)state;
    check_integrator(DMM_WILSON, "wilson max|R| (N) after 0..6 updates");
}

static void test_sequence_newmark(void **state)
{
    (void)state;
    check_integrator(DMM_NEWMARK, "newmark max|R| (N) after 0..6 updates");
}

/* One Newton update from points at distance t from the solution z* of
 * the next step (z* + t d, d a fixed random direction, multiplier moved
 * by 0.1 t N/mm^2): quadratic convergence means the error after the
 * update is C t^2 + O(t^3), so halving t quarters it (a linearly
 * convergent iteration would halve it).  t = 0.1 .. 0.00625 mm: the
 * errors after the update are then 5e-3 .. 9e-6 mm, above the error of
 * the converged float solution they are measured from (~1e-7 mm) by a
 * factor 70 or more (at t = 0.003 the static case's error, 1.6e-6 mm, is
 * already 10 % that reference error and its ratio drifts to 5.4).  Each ratio within
 * [3.2, 4.8]: 4 (1 + D t / 2C) with the cubic term's share below 20 %.
 * (At t = 0.2 the velocity mode is not yet there: its f_V curvature at
 * small rates makes the cubic term dominate, ratio 6.) */
#define TAYLOR_N 5

static void taylor_errors(uint8_t integ, double *t, double *err, double *res)
{
    dmm_instance *in = &fx.inst;
    const dmm_model *m = &fx.model;
    float zs[8], ls, act;
    double dir[9], r[12];
    uint32_t seed = 11u;
    int j, d;
    manual_sequence(integ, r, 10); /* converged: us, lams = z* */
    act = integ == DMM_WILSON
              ? in->activation + in->cfg.theta * (NEXT_ACT - in->activation)
              : NEXT_ACT;
    memcpy(zs, in->us, sizeof zs);
    ls = in->lams[0];
    for (d = 0; d < 9; d++) dir[d] = dmm_test_uniform(&seed, -1.0, 1.0);
    for (j = 0; j < TAYLOR_N; j++) {
        dmm_asm_norms n;
        t[j] = 0.1 * pow(0.5, j);
        for (d = 0; d < 8; d++) {
            in->dus[d] = (m->unk[d] >= 0 ? (float)((double)zs[d] + t[j] * dir[d]) : zs[d]) -
                         in->u[d];
        }
        in->lams[0] = (float)((double)ls + 0.1 * t[j] * dir[8]);
        newton_update(in, act);
        for (d = 0; d < 8; d++) in->us[d] = in->u[d] + in->dus[d];
        err[j] = 0.0;
        for (d = 0; d < 8; d++) err[j] = fmax(err[j], fabs((double)in->us[d] - (double)zs[d]));
        assert_int_equal(dmm_asm_eval(in, act, 0, &n), DMM_CONVERGED);
        res[j] = (double)n.residual;
    }
}

static void check_taylor(uint8_t integ, const char *name)
{
    double t[TAYLOR_N], err[TAYLOR_N], res[TAYLOR_N];
    char what[96];
    int j;
    taylor_errors(integ, t, err, res);
    (void)snprintf(what, sizeof what, "%s: error (mm) after one update, t = 0.1/2^j", name);
    print_sequence(what, err, TAYLOR_N - 1);
    (void)snprintf(what, sizeof what, "%s: max|R| (N) after one update", name);
    print_sequence(what, res, TAYLOR_N - 1);
    for (j = 0; j + 1 < TAYLOR_N; j++) {
        double q = err[j] / err[j + 1];
        double qr = res[j] / res[j + 1];
        assert_true(q >= 3.2 && q <= 4.8);
        assert_true(qr >= 3.2 && qr <= 4.8);
    }
}

static void test_taylor_wilson(void **state)
{
    (void)state;
    check_taylor(DMM_WILSON, "wilson");
}

static void test_taylor_newmark(void **state)
{
    (void)state;
    check_taylor(DMM_NEWMARK, "newmark");
}

static void test_taylor_velocity(void **state)
{
    (void)state;
    check_taylor(DMM_VELOCITY, "velocity");
}

static void test_taylor_static(void **state)
{
    (void)state;
    check_taylor(DMM_STATIC, "static");
}

/* A fixed count is run in full even from a converged state: static mode,
 * activation held, so the step starts at its own solution. */
static void test_fixed_count_no_early_exit(void **state)
{
    dmm_instance *in = &fx.inst;
    float u2;
    (void)state;
    replay(DMM_STATIC);
    assert_int_equal(dmm_step(in, ramp(HISTORY)), DMM_OK); /* re-solve */
    u2 = in->u[2];
    in->cfg.iterations = 5;
    assert_int_equal(dmm_step(in, ramp(HISTORY)), DMM_OK);
    assert_int_equal(in->info.iterations, 5);
    assert_int_equal(in->info.outcome, DMM_CONVERGED);
    /* the updates were at rounding level: u moves by ~eps |x| at most */
    assert_close(in->u[2], u2, 8.0 * EPS * 30.0, 0.0);
    in->cfg.iterations = 1;
    assert_int_equal(dmm_step(in, ramp(HISTORY)), DMM_OK);
    assert_int_equal(in->info.iterations, 1);
    assert_int_equal(in->info.steps, HISTORY + 3);
}

/* Converge mode: within both tolerances, a sane count, and the defaults
 * of dmm.h (1e-5 force_scale, 2e-6). */
static void test_converge_mode(void **state)
{
    dmm_instance *in = &fx.inst;
    (void)state;
    replay(DMM_WILSON);
    assert_close(in->tol_r, 1e-5 * (double)fx.model.force_scale, 0.0, EPS);
    assert_close(in->tol_g, 2e-6, 0.0, EPS);
    assert_int_equal(dmm_step(in, NEXT_ACT), DMM_OK);
    assert_int_equal(in->info.outcome, DMM_CONVERGED);
    assert_true(in->info.iterations >= 1 && in->info.iterations <= 10);
    assert_true(in->info.residual <= in->tol_r);
    assert_true(in->info.constraint <= in->tol_g);
    assert_int_equal(in->info.failed_unknown, -1);
}

/* info.residual and info.constraint are max|R| and max|V/V0 - 1| at the
 * step's solve point: re-evaluate there (committed state of the start of
 * the step restored, multiplier of the solve) and compare bit for bit. */
static void check_info_at_solve_point(uint8_t integ, uint16_t iterations)
{
    dmm_instance *in = &fx.inst;
    float u[8], v[8], a[8], act0;
    dmm_asm_norms n;
    float act;
    replay(integ);
    in->cfg.iterations = iterations;
    memcpy(u, in->u, sizeof u);
    memcpy(v, in->v, sizeof v);
    memcpy(a, in->a, sizeof a);
    act0 = in->activation;
    assert_int_equal(dmm_step(in, NEXT_ACT), DMM_OK);
    memcpy(in->u, u, sizeof u);
    memcpy(in->v, v, sizeof v);
    memcpy(in->a, a, sizeof a);
    in->lams[0] = in->lambda[0];
    act = integ == DMM_WILSON ? act0 + in->cfg.theta * (NEXT_ACT - act0)
                              : NEXT_ACT;
    assert_int_equal(dmm_asm_eval(in, act, 0, &n), DMM_CONVERGED);
    assert_true(n.residual == in->info.residual);
    assert_true(n.constraint == in->info.constraint);
}

static void test_info_after_step(void **state)
{
    (void)state;
    check_info_at_solve_point(DMM_WILSON, 0);
    check_info_at_solve_point(DMM_WILSON, 3);
    check_info_at_solve_point(DMM_NEWMARK, 0);
    check_info_at_solve_point(DMM_STATIC, 4);
}

/* The instance's time is k dt after k committed steps, to the float
 * product: summed step by step in float it was 100.0 + 9.6e-4 s after
 * 10^5 steps of 1 ms (and, at 1 kHz, stops moving after 2^24 steps). */
static void test_time_is_steps_times_dt(void **state)
{
    dmm_settings cfg = dmm_settings_default(0.001f);
    uint32_t k;
    (void)state;
    cfg.integrator = DMM_STATIC;
    cfg.iterations = 1u; /* at rest it stays at rest: one update suffices */
    dmm_test_appendix_b(&fx.store, &fx.model);
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    for (k = 0; k < 100000u; k++) {
        assert_int_equal(dmm_step(&fx.inst, 0.0f), DMM_OK);
    }
    assert_int_equal(fx.inst.info.steps, 100000);
    assert_true(fx.inst.t == (float)100000 * 0.001f);
    assert_close(fx.inst.t, 100.0, 0.0, 2.0 * EPS);
    assert_int_equal(dmm_reset(&fx.inst, 0.0f), DMM_OK);
    assert_true(fx.inst.t == 0.0f);
}

/* Too few iterations far from the solution.  A fixed count commits the
 * iterate all the same (SPEC.md 7, real-time iteration) and says so;
 * converging Newton that hits its cap does not commit. */
static void test_not_converged_commit_rule(void **state)
{
    dmm_instance *in = &fx.inst;
    float u2;
    (void)state;
    replay(DMM_WILSON);
    u2 = in->u[2];
    in->cfg.iterations = 1; /* residual 0.7 N after one update, > 10 tol */
    assert_int_equal(dmm_step(in, NEXT_ACT), DMM_OK);
    assert_int_equal(in->info.outcome, DMM_NOT_CONVERGED);
    assert_true(in->u[2] != u2);
    assert_true(in->t == (float)(HISTORY + 1) * 0.025f);
    assert_int_equal(in->info.steps, HISTORY + 1);
    assert_int_equal(in->info.failed_steps, 0);

    replay(DMM_WILSON);
    u2 = in->u[2];
    in->cfg.iterations = 0;
    in->cfg.max_iterations = 1;
    assert_int_equal(dmm_step(in, NEXT_ACT), DMM_ERR_STEP_FAILED);
    assert_int_equal(in->info.outcome, DMM_NOT_CONVERGED);
    assert_true(in->u[2] == u2);
    assert_true(in->t == (float)HISTORY * 0.025f); /* time did not move */
    assert_int_equal(in->info.steps, HISTORY);
    assert_int_equal(in->info.failed_steps, 1);
}

/* A fixed count that ends beyond the divergence bound (here: the state
 * knocked off its volume by more than half, and updates limited to
 * nothing, as a run that runs away) is refused, and the state held. */
static void test_diverged_is_refused(void **state)
{
    dmm_instance *in = &fx.inst;
    float u3;
    (void)state;
    replay(DMM_VELOCITY);
    in->u[3] += 4.0f; /* node 2 up, node 3 down: the panel's height x 2.2 */
    in->u[5] -= 4.0f;
    u3 = in->u[3];
    in->cfg.iterations = 2;
    in->max_step = 1.0e-9f;
    assert_int_equal(dmm_step(in, NEXT_ACT), DMM_ERR_STEP_FAILED);
    assert_int_equal(in->info.outcome, DMM_DIVERGED);
    assert_true(in->info.constraint > DMM_DIVERGE_CONSTRAINT);
    assert_true(in->u[3] == u3);
    assert_int_equal(in->info.steps, HISTORY);
    assert_int_equal(in->info.failed_steps, 1);
}

/* A state knocked far from equilibrium without losing volume: node 1
 * pulled 10 mm in x, the residual far beyond the absolute bound.  Updates
 * that bring the residual down commit (real-time iteration goes on from
 * them: an input that jumps starts a step there: here 2,600 N down to
 * 670 N, the bound 633 N); updates that do not
 * (limited to nothing) are refused, the state held, and the retry's step
 * limit is the first refused step's move halved for each refusal in a
 * row, back to max_step on a commit. */
static void test_far_start_commits_when_reduced(void **state)
{
    dmm_instance *in = &fx.inst;
    float u2, keep;
    (void)state;
    replay(DMM_VELOCITY);
    in->u[2] += 10.0f;
    in->cfg.iterations = 2;
    assert_int_equal(dmm_step(in, NEXT_ACT), DMM_OK);
    assert_true(in->info.start_residual > DMM_DIVERGE_RESIDUAL * in->model->force_scale);
    assert_true(in->info.residual < in->info.start_residual);
    assert_true(in->info.constraint <= DMM_DIVERGE_CONSTRAINT);
    assert_int_equal(in->info.refused_run, 0);

    replay(DMM_VELOCITY);
    in->u[2] += 10.0f;
    u2 = in->u[2];
    in->cfg.iterations = 2;
    keep = in->max_step;
    in->max_step = 1.0e-9f;
    assert_int_equal(dmm_step(in, NEXT_ACT), DMM_ERR_STEP_FAILED);
    assert_int_equal(in->info.outcome, DMM_DIVERGED);
    assert_true(in->info.residual > DMM_DIVERGE_RESIDUAL * in->model->force_scale);
    assert_true(in->info.residual >= in->info.start_residual);
    assert_true(in->info.constraint <= DMM_DIVERGE_CONSTRAINT);
    assert_true(in->u[2] == u2);
    assert_int_equal(in->info.refused_run, 1);
    assert_int_equal(dmm_step(in, NEXT_ACT), DMM_ERR_STEP_FAILED);
    assert_true(in->step_limit == 1.0e-9f / 2.0f); /* its move: the limit */
    assert_int_equal(in->info.refused_run, 2);
    in->u[2] = u2 - 10.0f; /* back: a step that commits at any limit */
    assert_int_equal(dmm_step(in, NEXT_ACT), DMM_OK);
    assert_true(in->step_limit == 1.0e-9f / 4.0f); /* the move, halved twice */
    assert_int_equal(in->info.refused_run, 0);
    in->max_step = keep;
    assert_int_equal(dmm_step(in, NEXT_ACT), DMM_OK);
    assert_true(in->step_limit == keep);
}

/* The retry's limit halves the move the refused step made, not max_step:
 * a refused move well within max_step is shorter on the retry (a limit of
 * max_step / 2 would repeat it; the ankle's soleus and gastrocnemius
 * shortened by a fifth in 20 ms latched so, tests/unit/test_tick_hostile.c),
 * and a refused retry's own move is halved again, down to
 * max_step / 2^DMM_RETRY_HALVINGS. */
static void test_retry_halves_the_refused_move(void **state)
{
    dmm_instance *in = &fx.inst;
    float move;
    (void)state;
    replay(DMM_BDF2);
    in->cfg.iterations = 2;
    move = in->max_step / 16.0f;
    in->first_move = move; /* what a refused step's first iteration moved */
    in->info.refused_run = 1u;
    (void)dmm_test_step_start(in, NEXT_ACT);
    assert_true(in->step_limit == move / 2.0f);
    assert_true(in->step_limit < in->max_step / 2.0f);
    assert_true(in->first_move == in->step_limit); /* until it moves */
    in->first_move = move / 8.0f; /* the retry moved less than its limit */
    in->info.refused_run = 2u;
    (void)dmm_test_step_start(in, NEXT_ACT);
    assert_true(in->step_limit == move / 16.0f);
    in->first_move = 0.0f; /* a refused step that did not move */
    (void)dmm_test_step_start(in, NEXT_ACT);
    assert_true(in->step_limit == in->max_step / (float)(1ul << DMM_RETRY_HALVINGS));
    in->info.refused_run = 0u;
    (void)dmm_test_step_start(in, NEXT_ACT);
    assert_true(in->step_limit == in->max_step);
}

/* Where the retry of a refused step starts: at the committed state itself,
 * not extrapolated at its velocity (core/dmm_integ.c, dmm_integ_predict).
 * A state committed after a step that did not converge can carry a
 * velocity whose extrapolation collapses a panel before the first
 * iteration; every retry then started there, was refused the same way,
 * and the tick API latched (a Hill muscle at NBB under a length at random
 * every tick, tools/bench/hostile.sh). */
static void test_retry_starts_at_committed_state(void **state)
{
    dmm_instance *in = &fx.inst;
    uint32_t k;
    (void)state;
    replay(DMM_BDF2);
    in->cfg.iterations = 2;
    in->v[3] = -1.0f / in->cfg.dt;
    (void)dmm_test_step_start(in, NEXT_ACT);
    assert_true(in->us[3] < in->u[3]); /* extrapolated, limited */
    assert_true(in->us[3] >= in->u[3] - in->max_step);
    in->info.refused_run = 1u;
    (void)dmm_test_step_start(in, NEXT_ACT);
    for (k = 0; k < in->n_free; k++) {
        uint32_t d = in->free_dof[k];
        assert_true(in->us[d] == in->u[d] && in->dus[d] == 0.0f);
    }
}

/* At most DMM_RETRY_HALVINGS halvings however long the run of refusals;
 * converging steps never shorten theirs. */
static void test_retry_limit_bounded(void **state)
{
    dmm_instance *in = &fx.inst;
    uint32_t k;
    float keep;
    (void)state;
    replay(DMM_VELOCITY);
    in->u[2] += 10.0f;
    in->cfg.iterations = 2;
    keep = in->max_step;
    in->max_step = 1.0e-9f;
    for (k = 0; k < DMM_RETRY_HALVINGS + 4u; k++) {
        assert_int_equal(dmm_step(in, NEXT_ACT), DMM_ERR_STEP_FAILED);
    }
    assert_int_equal(in->info.refused_run, DMM_RETRY_HALVINGS + 4u);
    assert_true(in->step_limit == 1.0e-9f / (float)(1u << DMM_RETRY_HALVINGS));
    in->max_step = keep;
    in->cfg.iterations = 0;
    (void)dmm_step(in, NEXT_ACT);
    assert_true(in->step_limit == keep);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sequence_wilson),
        cmocka_unit_test(test_sequence_newmark),
        cmocka_unit_test(test_taylor_wilson),
        cmocka_unit_test(test_taylor_newmark),
        cmocka_unit_test(test_taylor_velocity),
        cmocka_unit_test(test_taylor_static),
        cmocka_unit_test(test_fixed_count_no_early_exit),
        cmocka_unit_test(test_converge_mode),
        cmocka_unit_test(test_info_after_step),
        cmocka_unit_test(test_not_converged_commit_rule),
        cmocka_unit_test(test_diverged_is_refused),
        cmocka_unit_test(test_far_start_commits_when_reduced),
        cmocka_unit_test(test_retry_limit_bounded),
        cmocka_unit_test(test_retry_starts_at_committed_state),
        cmocka_unit_test(test_retry_halves_the_refused_move),
        cmocka_unit_test(test_time_is_steps_times_dt),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
