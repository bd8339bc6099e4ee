/*
 * test_schedule.c - the fixed count's schedules (SPEC.md s. 7, dmm.h
 * DMM_ITER_*): which are refused, that every kind of iteration has the
 * converged solution as its fixed point, and that the pivot scale the
 * assembly keeps (dmm_asm_jac_scale) is the Jacobian's largest magnitude
 * within a factor of two along runs of the test models.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "dmm.h"
#include "dmm_assemble.h"
#include "dmm_law.h"
#include "dmm_lu.h"
#include "dmm_reader.h"
#include "dmm_test.h"

static dmm_input sc_in;
static dmm_test_storage sc_mem;

#define SC(a, b, c, d) ((a) | ((b) << 2) | ((c) << 4) | ((d) << 6))
#define N DMM_ITER_NEWTON
#define C DMM_ITER_CHORD
#define B DMM_ITER_BROYDEN

static void sc_load(const char *dir)
{
    dmm_err e;
    const char *sets[2] = {"integrator=bdf2", "dt=0.001"};
    assert_int_equal(dmm_read_model(dir, sets, 2, &sc_in, &e), 0);
}

static void test_invalid_schedules(void **state)
{
    static const uint32_t bad[] = {
        SC(C, N, N, N),          /* no factorisation to reuse */
        SC(B, N, N, N),
        SC(N, C, B, N),          /* chord and Broyden after one N */
        SC(N, B, B, B) | (B << 8), /* four Broyden updates */
        SC(N, 3u, N, N),         /* no such kind */
    };
    static const uint32_t good[] = {SC(N, C, C, C) | (C << 8), SC(N, B, B, B),
                                    SC(N, B, N, C), 0u};
    dmm_instance s;
    dmm_settings c;
    size_t k;
    dmm_storage mem = dmm_test_mem(&sc_mem);
    (void)state;
    sc_load("examples/appendix-b");
    c = sc_in.p.cfg;
    c.iterations = 5;
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        c.schedule = bad[k];
        assert_int_equal(dmm_init(&s, &sc_in.model, &c, &mem), DMM_ERR_ARGUMENT);
    }
    for (k = 0; k < sizeof good / sizeof good[0]; k++) {
        c.schedule = good[k];
        assert_int_equal(dmm_init(&s, &sc_in.model, &c, &mem), DMM_OK);
    }
}

/* 20 converged steps of a ramp to 0.6, then the 21st converged and with
 * 12 iterations of schedule sc from the same state: the same state within
 * 1e-5 of its largest displacement, the fixed count within tolerance (a
 * chord or Broyden iteration converges from near the solution, as a fixed
 * count goes on along a trajectory; from rest at a jump of activation a
 * chord need not). */
static void sc_run(dmm_instance *s, uint32_t sc, float *u)
{
    dmm_settings c = sc_in.p.cfg;
    dmm_storage mem = dmm_test_mem(&sc_mem);
    uint32_t k;
    c.iterations = 0;
    c.schedule = 0;
    assert_int_equal(dmm_init(s, &sc_in.model, &c, &mem), DMM_OK);
    for (k = 1; k <= 20u; k++) {
        assert_int_equal(dmm_step(s, 0.03f * (float)k), DMM_OK);
    }
    s->cfg.iterations = (uint16_t)(sc != 0xFFFFFFFFu ? 12u : 0u);
    s->cfg.schedule = sc != 0xFFFFFFFFu ? sc : 0u;
    assert_int_equal(dmm_step(s, 0.65f), DMM_OK);
    for (k = 0; k < 2u * sc_in.model.n_nodes; k++) {
        u[k] = s->u[k];
    }
}

static void sc_fixed_point(const char *dir, uint32_t sc)
{
    float ref[DMM_MAX_DOFS], u[DMM_MAX_DOFS];
    double big = 0.0;
    dmm_instance s;
    uint32_t k, nd;
    sc_load(dir);
    nd = 2u * sc_in.model.n_nodes;
    sc_run(&s, 0xFFFFFFFFu, ref); /* converged */
    for (k = 0; k < nd; k++) {
        big = fmax(big, fabs((double)ref[k]));
    }
    sc_run(&s, sc, u);
    if (!(s.info.outcome == DMM_CONVERGED || s.info.outcome == DMM_INACCURATE)) {
        print_message("%s schedule %08x: outcome %u residual %g\n", dir, (unsigned)sc,
                      (unsigned)s.info.outcome, (double)s.info.residual);
    }
    assert_true(s.info.outcome == DMM_CONVERGED || s.info.outcome == DMM_INACCURATE);
    for (k = 0; k < nd; k++) {
        assert_true(fabs((double)u[k] - (double)ref[k]) <= 1e-5 * big + 1e-9);
    }
}

static void test_fixed_point(void **state)
{
    /* N x 12; N then chords; Broyden segments N B B B three times */
    static const uint32_t scheds[] = {
        0u, 0x55555554u, SC(N, B, B, B) | (SC(N, B, B, B) << 8) | (SC(N, B, B, B) << 16)};
    static const char *const dirs[] = {"examples/appendix-b", "tests/models/trap3-tendon-wilson"};
    size_t i, j;
    (void)state;
    for (i = 0; i < sizeof dirs / sizeof dirs[0]; i++) {
        for (j = 0; j < sizeof scheds / sizeof scheds[0]; j++) {
            sc_fixed_point(dirs[i], scheds[j]);
        }
    }
}

/* Along 60 ticks of a fast activation ramp at the fixed count NBB, the
 * assembly's pivot scale against a scan of every stored entry. */
static void test_pivot_scale(void **state)
{
    static const char *const dirs[] = {"examples/appendix-b", "tests/models/trap3-tendon-wilson",
                                       "tests/models/trap4-isotonic-newmark"};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof dirs / sizeof dirs[0]; i++) {
        dmm_instance s;
        dmm_settings c;
        dmm_storage mem = dmm_test_mem(&sc_mem);
        uint32_t k;
        sc_load(dirs[i]);
        c = sc_in.p.cfg;
        c.iterations = 3;
        c.schedule = SC(N, B, B, N);
        assert_int_equal(dmm_init(&s, &sc_in.model, &c, &mem), DMM_OK);
        for (k = 1; k <= 60u; k++) {
            dmm_asm_norms n;
            float full, act = k < 30u ? (float)k / 30.0f : 1.0f;
            assert_int_equal(dmm_step(&s, act), DMM_OK);
            assert_int_equal(dmm_asm_eval(&s, act, 1, &n), DMM_ASM_OK);
            full = dmm_lu_scale(s.jac, sc_in.model.jac_len);
            assert_true(s.jac_scale <= full && s.jac_scale >= 0.5f * full);
        }
    }
}

/* Of 200 ticks of a new pseudo-random activation every millisecond on
 * appendix B (bdf2), each taken with 12 exact Newton iterations, the number
 * left beyond 10x tolerance, with the laws applied as laws says
 * (dmm_laws_flag bits, set over the instance's own after init). */
static uint32_t sc_random_unconverged(uint8_t laws)
{
    dmm_instance s;
    dmm_settings c;
    dmm_storage mem = dmm_test_mem(&sc_mem);
    uint32_t k, seed = 12345u, missed = 0u;
    sc_load("examples/appendix-b");
    c = sc_in.p.cfg;
    c.iterations = 12;
    c.schedule = 0u;
    assert_int_equal(dmm_init(&s, &sc_in.model, &c, &mem), DMM_OK);
    assert_int_equal(s.laws, DMM_LAWS_FV | DMM_LAWS_KINKS | DMM_LAWS_PROJECT |
                                 (c.dt <= DMM_FV_PREDICT_MAX_DT ? DMM_LAWS_PREDICT : 0));
    s.laws = laws;
    for (k = 1; k <= 200u; k++) {
        seed = seed * 1664525u + 1013904223u;
        assert_int_equal(dmm_step(&s, (float)(seed >> 8) * (1.0f / 16777216.0f)), DMM_OK);
        missed += s.info.outcome == DMM_NOT_CONVERGED ? 1u : 0u;
        assert_true(isfinite(s.out.muscle_force));
    }
    return missed;
}

/* The fixed count's slope at the saturations (DMM_FV_KINK_SLOPE, dmm_law.h):
 * with the exact slope (0 there) Newton cycles between the two saturations
 * on some of these ticks however many iterations it is given; with the
 * kink's slope it converges on (nearly) all of them. */
static void test_saturated_fibres(void **state)
{
    uint32_t exact, iter;
    (void)state;
    exact = sc_random_unconverged((uint8_t)DMM_LAWS_FV);
    iter = sc_random_unconverged((uint8_t)(DMM_LAWS_FV | DMM_LAWS_KINKS));
    print_message("random activation, 12 exact iterations: %u of 200 ticks unconverged with "
                  "the exact slope, %u with the kink's\n", (unsigned)exact, (unsigned)iter);
    assert_true(exact >= 50u);
    assert_true(iter * 5u <= exact);
}

/* Appendix B at 1 kHz (bdf2), activated from 0 to 1 in one tick, with
 * three exact Newton iterations and the laws as given: the force after
 * the tick against the run to convergence, relative to the converged
 * force, and the step's outcome. */
static double sc_step_up_from(uint8_t laws, float a0, int relaxed, uint8_t *outcome);
static uint16_t sc_iters = 3u;  /* the fixed count of sc_step_up_from */
static uint32_t sc_sched = 0u;  /* and its schedule (0: exact Newton) */

static double sc_step_up(uint8_t laws, uint8_t *outcome)
{
    return sc_step_up_from(laws, 0.0f, 1, outcome);
}

/* The same from a reset at rest with activation a0 (dmm_reset_inputs),
 * the instance's relaxed flag then set to relaxed. */
static double sc_step_up_from(uint8_t laws, float a0, int relaxed, uint8_t *outcome)
{
    dmm_instance s, conv;
    dmm_settings c;
    dmm_storage mem = dmm_test_mem(&sc_mem);
    static dmm_test_storage conv_mem;
    dmm_storage mc = dmm_test_mem(&conv_mem);
    sc_load("examples/appendix-b");
    c = sc_in.p.cfg;
    c.iterations = 0;
    c.schedule = 0u;
    assert_int_equal(dmm_init(&conv, &sc_in.model, &c, &mc), DMM_OK);
    assert_int_equal(dmm_reset(&conv, a0), DMM_OK);
    assert_int_equal(dmm_step(&conv, 1.0f), DMM_OK);
    assert_int_equal(conv.info.outcome, DMM_CONVERGED);
    c.iterations = sc_iters;
    c.schedule = sc_sched;
    assert_int_equal(dmm_init(&s, &sc_in.model, &c, &mem), DMM_OK);
    assert_int_equal(dmm_reset(&s, a0), DMM_OK);
    assert_int_equal(s.relaxed, 1);
    s.laws = laws;
    s.relaxed = (uint8_t)relaxed;
    assert_int_equal(dmm_step(&s, 1.0f), DMM_OK);
    *outcome = s.info.outcome;
    assert_true(isfinite(s.out.muscle_force) && conv.out.muscle_force > 0.0f);
    return fabs((double)s.out.muscle_force - (double)conv.out.muscle_force) /
           (double)conv.out.muscle_force;
}

/* The fixed count's force-velocity prediction and projection (core/dmm_bar.h,
 * docs/model.md): without them three exact iterations leave the tick of
 * the jump short of its solution (the fibres' speed along the law's convex
 * branch needs five); with them the tick converges. */
static void test_fv_projection(void **state)
{
    uint8_t with_o = 0u, plain_o = 0u;
    double with = sc_step_up((uint8_t)(DMM_LAWS_FV | DMM_LAWS_KINKS | DMM_LAWS_PROJECT |
                                       DMM_LAWS_PREDICT), &with_o);
    double plain = sc_step_up((uint8_t)(DMM_LAWS_FV | DMM_LAWS_KINKS), &plain_o);
    (void)state;
    print_message("step 0 -> 1, 3 exact iterations: force %.3g of the converged one off with "
                  "the projection (outcome %u), %.3g without (outcome %u)\n",
                  with, (unsigned)with_o, plain, (unsigned)plain_o);
    assert_true(with_o == DMM_CONVERGED);
    assert_true(plain_o == DMM_NOT_CONVERGED);
    assert_true(with <= 1e-4);
    assert_true(plain >= 100.0 * with);
}

/* A reset at rest with the activation already 1 (dmm_reset_inputs: the
 * geometry at rest, no force in the tissue) is a step from 0 for the
 * prediction (dmm_instance.relaxed): at appendix B's default schedule
 * (NC) the first tick is then within the benchmark's 1e-2 of the
 * converged force (measured 4.6e-3); taken as a state that carries the
 * activation's force, it is 0.29 off. */
static void test_reset_at_rest_predicts(void **state)
{
    const uint8_t all = (uint8_t)(DMM_LAWS_FV | DMM_LAWS_KINKS | DMM_LAWS_PROJECT |
                                  DMM_LAWS_PREDICT);
    uint8_t o_relaxed = 0u, o_held = 0u;
    double relaxed, held;
    (void)state;
    sc_iters = 2u;
    sc_sched = DMM_ITER_CHORD << 2u; /* NC */
    relaxed = sc_step_up_from(all, 1.0f, 1, &o_relaxed);
    held = sc_step_up_from(all, 1.0f, 0, &o_held);
    sc_iters = 3u;
    sc_sched = 0u;
    print_message("reset at rest with a = 1, NC: %.3g off (outcome %u) as a step from 0, "
                  "%.3g (outcome %u) without\n",
                  relaxed, (unsigned)o_relaxed, held, (unsigned)o_held);
    assert_true(relaxed <= 1e-2);
    assert_true(held >= 10.0 * relaxed);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_invalid_schedules),
        cmocka_unit_test(test_fixed_point),
        cmocka_unit_test(test_pivot_scale),
        cmocka_unit_test(test_saturated_fibres),
        cmocka_unit_test(test_fv_projection),
        cmocka_unit_test(test_reset_at_rest_predicts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
