/*
 * test_tick_hostile.c - a controller's worst inputs through the tick API:
 * muscle-tendon lengths that step, jump, stretch and shorten faster than
 * a limb moves, with excitations that switch or change at random every
 * tick, on the two shipped muscle-tendon-driven examples at 1 kHz, bdf2,
 * a fixed schedule (NC: one factorisation and one chord iteration, the
 * cheapest there is).  Every tick must be committed (no refused tick, no
 * latch) and finite; the length jumping at random by up to 5 % every tick
 * may be refused a few times but never latches.  On the code before the
 * saturations' kink slope, the divergence bound relative to the step's
 * start, the retry's shorter step limit and the toe laws' slope where
 * slack (docs/model.md), appendix B's
 * steps of 2 % latched from tick 239 and the 2-panel muscle's from tick
 * 249, and its random jumps from tick 24.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "dmm_reader.h"
#include "dmm_tick.h"
#include "hostile_classes.h"

#define HO_TICKS 2000

static dmm_input ho_in;
static float ho_state[DMM_MAX_STATE_LEN], ho_work[DMM_MAX_WORK_LEN];
static uint16_t ho_index[DMM_MAX_INDEX_LEN];
static dmm_tick ho_tick;

/* Runs class cls (hostile_classes.h) on the model in ho_in at control
 * period dt (s); the refused ticks. */
/* The loaded model's own settings at period dt with bdf2 and the given
 * fixed schedule. */
static dmm_tick_config ho_config(float dt, uint16_t iterations, uint32_t schedule)
{
    dmm_tick_config c = dmm_tick_config_default(dt, iterations);
    c.core = ho_in.p.cfg;
    c.core.dt = dt;
    c.core.integrator = (uint8_t)DMM_BDF2;
    c.core.iterations = iterations;
    c.core.schedule = schedule;
    return c;
}

static uint32_t ho_run_dt(int cls, uint16_t iterations, uint32_t schedule, float dt)
{
    dmm_tick_config c = ho_config(dt, iterations, schedule);
    dmm_storage mem = DMM_STORAGE(ho_state, ho_work, ho_index);
    float l0 = fabsf(ho_in.model.muscle_len0);
    uint32_t refused = 0u;
    hostile_gen g;
    int k;
    hostile_start(&g, cls);
    assert_int_equal(dmm_tick_init(&ho_tick, &ho_in.model, &c, &mem), DMM_OK);
    for (k = 1; k <= HO_TICKS; k++) {
        float len, x;
        hostile_input(&g, k, l0, &len, &x);
        if (dmm_tick_step_mtu(&ho_tick, x, len) != DMM_OK) {
            refused++;
        }
        assert_true(isfinite(ho_tick.out.muscle_force));
        assert_true(isfinite(ho_tick.out.tendon_force));
    }
    assert_int_equal(ho_tick.latched, 0);
    return refused;
}

static uint32_t ho_run_at(int cls, uint16_t iterations, uint32_t schedule)
{
    return ho_run_dt(cls, iterations, schedule, 0.001f);
}

/* The same at NC: one factorisation and one chord iteration. */
static uint32_t ho_run(int cls)
{
    return ho_run_at(cls, 2u, (uint32_t)DMM_ITER_CHORD << 2);
}

static void ho_model(const char *dir)
{
    dmm_err e;
    assert_int_equal(dmm_read_model(dir, NULL, 0, &ho_in, &e), 0);
    assert_true(dmm_tick_mtu_model(&ho_in.model));
}

static void ho_classes(const char *dir)
{
    int cls;
    ho_model(dir);
    for (cls = 0; cls < HOSTILE_CLASSES; cls++) {
        uint32_t refused = ho_run(cls);
        if (refused != 0u) {
            print_message("%s class %d: %u of %d ticks refused\n", dir, cls,
                          (unsigned)refused, HO_TICKS);
        }
        /* a length jumping at random, or stepped by a fifth in a tick,
           may be refused a few times (each step's first attempt) */
        assert_true(cls == HOSTILE_JUMPS || cls == HOSTILE_STEP20 ? refused <= 5u
                                                                   : refused == 0u);
    }
}

static void test_appendix_b_driven(void **state)
{
    (void)state;
    ho_classes("examples/appendix-b-driven");
}

static void test_mtu_driven(void **state)
{
    (void)state;
    ho_classes("examples/mtu-driven");
}

/* A Hill-built muscle (dmm-mkmuscle from F0 4533 N, l_opt 58 mm, tendon
 * slack 154 mm, 10 degrees, 3 panels: tests/unit/models/hill-3panels),
 * whose toe-law tendon and sheaths go slack and taut as the length
 * jitters: a length within +-0.25 % of its sine at random every tick, and
 * steps of 2 %, and the shortening, all committed (with the toe laws'
 * slope 0 where slack, 57 and 70 of 2,000 ticks were refused at NC). */
static void test_hill_muscle(void **state)
{
    static const int classes[] = {HOSTILE_GAIT_NOISE, HOSTILE_STEPS, HOSTILE_SHORTEN};
    size_t i;
    (void)state;
    ho_model("tests/unit/models/hill-3panels");
    for (i = 0; i < sizeof classes / sizeof classes[0]; i++) {
        uint32_t refused = ho_run(classes[i]);
        if (refused != 0u) {
            print_message("hill-3panels class %d: %u of %d ticks refused\n", classes[i],
                          (unsigned)refused, HO_TICKS);
        }
        assert_int_equal(refused, 0);
    }
}

/* A Hill-built muscle run at NBB, the schedule dmmgen chose for it at
 * 1 kHz with bdf2 until its proof took in a harsh gait (now NN)
 * (tests/unit/models/hill-nbb: dmm-mkmuscle
 * from F0 669 N, l_opt 80 mm, tendon slack 63 mm, 10 degrees, 3 panels),
 * under a length within +-1.5 % and +-5 % at random every tick: ticks are
 * refused (the Broyden updates do not keep up with such jumps), but the
 * muscle never latches.  Before the retry started
 * from the committed state and a fixed count went back to the last
 * iterate that evaluated (core/dmm_integ.c, core/dmm_newton.c), 1,976 and
 * 1,932 of the 2,000 ticks were refused and both runs latched; now 172
 * and 267 (tools/bench/hostile.sh, docs/robustness.md). */
static void test_hill_muscle_nbb(void **state)
{
    static const int classes[] = {HOSTILE_RANDOM, HOSTILE_JUMPS};
    const uint32_t nbb = (uint32_t)DMM_ITER_BROYDEN << 2 | (uint32_t)DMM_ITER_BROYDEN << 4;
    size_t i;
    (void)state;
    ho_model("tests/unit/models/hill-nbb");
    for (i = 0; i < sizeof classes / sizeof classes[0]; i++) {
        uint32_t refused = ho_run_at(classes[i], 3u, nbb); /* asserts no latch */
        print_message("hill-nbb class %d: %u of %d ticks refused\n", classes[i],
                      (unsigned)refused, HO_TICKS);
        assert_true(refused < HO_TICKS / 5u);
    }
}

/* The ankle's soleus and gastrocnemius (examples/ankle, at NC, the
 * schedule dmmgen chooses for them) shortened by a fifth in 20 ms at full
 * excitation and held there: the tendon and sheaths go slack and the
 * structure is nearly a mechanism, where steps are refused (docs/robustness.md).
 * The retry's step limit halves the refused step's own first move
 * (core/dmm_step.c, dmm_step_limit): before, it halved max_step only,
 * which did not shorten a move well within it, the retries repeated the
 * refused step and both muscles latched (24 and 250 ticks refused); now
 * neither latches (asserted by ho_run_at) and few ticks are refused. */
static void test_ankle_muscles_shortened(void **state)
{
    static const char *const dirs[] = {"examples/ankle/soleus", "examples/ankle/gastrocnemius"};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof dirs / sizeof dirs[0]; i++) {
        uint32_t refused;
        ho_model(dirs[i]);
        refused = ho_run(HOSTILE_SHORTEN); /* asserts no latch */
        print_message("%s shortened by a fifth in 20 ms: %u of %d ticks refused\n", dirs[i],
                      (unsigned)refused, HO_TICKS);
        assert_true(refused <= 10u);
    }
}

/* A Hill muscle with a long tendon (tests/unit/models/hill-long-tendon:
 * dmm-mkmuscle from F0 1730 N, l_opt 32.6 mm, tendon slack 302 mm, 5
 * degrees, 1 panel) at a 200 Hz control period, at NNN (dmmgen's choice
 * there), shortened by a fifth in 20 ticks at full excitation: a step whose
 * extrapolated start collapses is refused before it moves, and its
 * retries from the committed state were refused after the same first move
 * of 0.12 mm while their limit, the refused step's max_step halved, stayed
 * above it (1,278 of 2,000 ticks refused, latched).  The limit halves each
 * refused attempt's own move (core/dmm_step.c): no latch (asserted by
 * ho_run_dt), 9 ticks refused. */
static void test_long_tendon_at_200_hz(void **state)
{
    uint32_t refused;
    (void)state;
    ho_model("tests/unit/models/hill-long-tendon");
    refused = ho_run_dt(HOSTILE_SHORTEN, 3u, 0u, 0.005f);
    print_message("hill-long-tendon at 5 ms, shortened: %u of %d ticks refused\n",
                  (unsigned)refused, HO_TICKS);
    assert_true(refused <= 20u);
}

/* A Hill muscle whose free tendon is a twelfth of its fibres
 * (tests/unit/models/hill-short-tendon: dmm-mkmuscle from F0 300 N, l_opt
 * 120 mm, tendon slack 20 mm, 5 degrees, 4 panels; NNN, dmmgen's choice),
 * under a length within +-5 % at random every tick and stepped by a fifth
 * in one tick: the insertion jumps past the junction faster than the
 * fibres can follow.  Its tension-only tendon must then be slack; read
 * unsigned, the bar was stretched the other way round and the committed
 * tick 6 pulled the insertion away from the origin with 8,372 N (five
 * ticks of the jumps and two of the steps below zero).  Its length is
 * signed through zero (core/dmm_bar.h, docs/model.md "Bars").  This
 * muscle still latches under the jumps (docs/robustness.md): the
 * assertion is on the sign of what it reports, tick by tick. */
static void test_tendon_never_pushes(void **state)
{
    static const int classes[] = {HOSTILE_JUMPS, HOSTILE_STEP20};
    size_t i;
    (void)state;
    ho_model("tests/unit/models/hill-short-tendon");
    for (i = 0; i < sizeof classes / sizeof classes[0]; i++) {
        dmm_tick_config c = dmm_tick_config_default(0.001f, 3u);
        dmm_storage mem = DMM_STORAGE(ho_state, ho_work, ho_index);
        float l0 = fabsf(ho_in.model.muscle_len0);
        hostile_gen g;
        int k, pushed = 0, first = 0;
        c.core = ho_in.p.cfg;
        c.core.dt = 0.001f;
        c.core.integrator = (uint8_t)DMM_BDF2;
        c.core.iterations = 3u;
        c.core.schedule = 0u; /* NNN */
        hostile_start(&g, classes[i]);
        assert_int_equal(dmm_tick_init(&ho_tick, &ho_in.model, &c, &mem), DMM_OK);
        for (k = 1; k <= HO_TICKS; k++) {
            float len, x;
            hostile_input(&g, k, l0, &len, &x);
            (void)dmm_tick_step_mtu(&ho_tick, x, len);
            assert_true(isfinite(ho_tick.out.muscle_force));
            if (ho_tick.out.muscle_force < 0.0f || ho_tick.out.tendon_force < 0.0f) {
                pushed++;
                first = first != 0 ? first : k;
            }
        }
        if (pushed != 0) {
            print_message("hill-short-tendon class %d: %d ticks pushing, the first %d\n",
                          classes[i], pushed, first);
        }
        assert_int_equal(pushed, 0);
    }
}

/* A Hill muscle whose fibres are short beside its tendon
 * (tests/unit/models/hill-slack-gait: dmm-mkmuscle from F0 4000 N, l_opt
 * 12 mm, tendon slack 350 mm, 35 degrees, 3 panels) fully active in a
 * gait of +-4 % of its length at 1 Hz, at a 20 ms control period and NNNB
 * (dmmgen's choice there): at the short end of each cycle its tendon is
 * slack and its fibres shorten past 0.6 l_opt, where the force-length law
 * and its slope are 0.  With that slope 0 in the fixed count's Jacobian,
 * 14 of 20,000 ticks were refused and a commit had a panel volume 0.486
 * off (12 and 0.499 with the generated tables, where a helper found it);
 * with the law's kink slope (core/dmm_law.h, DMM_FL_KINK_SLOPE) none, and
 * 0.025 at most. */
static void test_slack_gait_at_20_ms(void **state)
{
    const uint32_t nnnb = (uint32_t)DMM_ITER_BROYDEN << 6;
    dmm_tick_config c = dmm_tick_config_default(0.02f, 4u);
    dmm_storage mem = DMM_STORAGE(ho_state, ho_work, ho_index);
    float l0, worst = 0.0f;
    uint32_t refused = 0u;
    int k;
    (void)state;
    ho_model("tests/unit/models/hill-slack-gait");
    l0 = fabsf(ho_in.model.muscle_len0);
    c.core = ho_in.p.cfg;
    c.core.dt = 0.02f;
    c.core.integrator = (uint8_t)DMM_BDF2;
    c.core.iterations = 4u;
    c.core.schedule = nnnb;
    assert_int_equal(dmm_tick_init(&ho_tick, &ho_in.model, &c, &mem), DMM_OK);
    for (k = 1; k <= 20000; k++) {
        float len = l0 * (1.0f + 0.04f * sinf(6.2831853f * 0.02f * (float)k));
        if (dmm_tick_step_mtu(&ho_tick, 1.0f, len) != DMM_OK) {
            refused++;
        } else if (ho_tick.out.committed_constraint > worst) {
            worst = ho_tick.out.committed_constraint;
        }
    }
    print_message("hill-slack-gait at 20 ms: %u of 20000 ticks refused, committed volume "
                  "off by %g at most\n", (unsigned)refused, (double)worst);
    assert_int_equal(refused, 0);
    assert_true(worst < 0.1f);
}

/* Appendix B driven from 0.8 to 1.2 of its muscle-tendon length in one
 * tick (HOSTILE_STEP20, tick 600): every retry of that step was refused,
 * its residual growing as the retries' moves were halved, and the muscle
 * latched within 10 ticks.  A refused step's retry takes the drive part of
 * the way (core/dmm_step.c, dmm_step_drive_frac): the first commit after
 * the step is short of the input and says so (DMM_FAULT_LAGGING,
 * drive_lag, less than the jump), and the drive is the input again, lag
 * 0, within 20 ticks. */
static void test_length_step_in_one_tick(void **state)
{
    dmm_tick_config c;
    dmm_storage mem = DMM_STORAGE(ho_state, ho_work, ho_index);
    float l0, jump, first_lag = -1.0f;
    hostile_gen g;
    int k, refused = 0, lagging = 0, back = -1;
    (void)state;
    ho_model("examples/appendix-b-driven");
    l0 = fabsf(ho_in.model.muscle_len0);
    jump = 0.4f * l0;
    c = dmm_tick_config_default(0.001f, 2u);
    c.core = ho_in.p.cfg;
    c.core.dt = 0.001f;
    c.core.integrator = (uint8_t)DMM_BDF2;
    c.core.iterations = 2u;
    c.core.schedule = (uint32_t)DMM_ITER_CHORD << 2;
    hostile_start(&g, HOSTILE_STEP20);
    assert_int_equal(dmm_tick_init(&ho_tick, &ho_in.model, &c, &mem), DMM_OK);
    for (k = 1; k <= 700; k++) {
        float len, x;
        dmm_status st;
        hostile_input(&g, k, l0, &len, &x);
        st = dmm_tick_step_mtu(&ho_tick, x, len);
        refused += st != DMM_OK;
        assert_true(isfinite(ho_tick.out.muscle_force));
        if (k < 600 || st != DMM_OK) {
            continue;
        }
        if (ho_tick.out.drive_lag > 0.0f) {
            assert_true((ho_tick.out.faults & DMM_FAULT_LAGGING) != 0u);
            first_lag = first_lag < 0.0f ? ho_tick.out.drive_lag : first_lag;
            lagging++;
        } else if (back < 0) {
            assert_true((ho_tick.out.faults & DMM_FAULT_LAGGING) == 0u);
            back = k;
        }
    }
    print_message("a step of 0.4 of the length in one tick: %d refused, %d ticks lagging "
                  "(the first %g of %g mm), the input again at tick %d\n",
                  refused, lagging, (double)first_lag, (double)jump, back);
    assert_int_equal(ho_tick.latched, 0);
    assert_true(refused >= 1 && refused <= 3);
    assert_true(first_lag > 0.0f && first_lag < jump);
    assert_true(back > 600 && back <= 620);
    assert_true(ho_tick.out.drive_lag == 0.0f);
}

/* A relaxed muscle with nothing happening: excitation 0 at its rest
 * length, from init, at a long period; and relaxing there after half a
 * second of full excitation.  A small Hill muscle
 * (tests/unit/models/hill-idle-long-tendon: dmm-mkmuscle from F0 10 N,
 * l_opt 5 mm, tendon slack 500 mm, 45 degrees, 8 panels, at the NBBB and
 * NNB dmmgen chose for 10 and 20 ms), every element slack, has only its
 * masses on some rows of the Jacobian, below the pivot test: every tick
 * was refused as singular although the start iterate is the solution
 * (residual 0), and the tick API latched at the tenth tick; relaxing, it
 * latched 0.5 s after the excitation went to 0, the start iterate within
 * twice the tolerance.  A fixed count now takes an iterate within 10x
 * tolerance where the Jacobian does not factor, as the host's polish does
 * (core/dmm_newton.c; found by a helper's hunt, which saw the same with
 * F0 10 N, tendon 7.8 mm at NN and 20 ms). */
static uint32_t ho_idle(float dt, uint16_t iterations, uint32_t schedule, float relax_after,
                        float amplitude)
{
    dmm_tick_config c = ho_config(dt, iterations, schedule);
    dmm_storage mem = DMM_STORAGE(ho_state, ho_work, ho_index);
    float l0 = fabsf(ho_in.model.muscle_len0);
    uint32_t refused = 0u;
    int k;
    assert_int_equal(dmm_tick_init(&ho_tick, &ho_in.model, &c, &mem), DMM_OK);
    for (k = 1; k <= 1000; k++) {
        float e = (float)k * dt <= relax_after ? 1.0f : 0.0f;
        float len = l0 * (1.0f + amplitude * sinf(6.2831853f * (float)k * dt));
        refused += dmm_tick_step_mtu(&ho_tick, e, len) != DMM_OK;
        assert_true(isfinite(ho_tick.out.muscle_force));
    }
    assert_int_equal(ho_tick.latched, 0);
    return refused;
}

static void test_relaxed_at_rest(void **state)
{
    const uint32_t nn = 0u, nnb = (uint32_t)DMM_ITER_BROYDEN << 4;
    const uint32_t nbbb = (uint32_t)DMM_ITER_BROYDEN << 2 | (uint32_t)DMM_ITER_BROYDEN << 4 |
                          (uint32_t)DMM_ITER_BROYDEN << 6;
    (void)state;
    ho_model("tests/unit/models/hill-idle-long-tendon");
    assert_int_equal(ho_idle(0.02f, 2u, nn, 0.0f, 0.0f), 0u);
    assert_int_equal(ho_idle(0.01f, 4u, nbbb, 0.0f, 0.0f), 0u); /* its NBBB at 10 ms */
    assert_int_equal(ho_idle(0.02f, 3u, nnb, 0.0f, 0.0f), 0u);  /* its NNB at 20 ms */
    /* relaxing, and stretched relaxed in a gait of +-5 % at 1 Hz: no
       latch (ho_idle asserts it); the gait latched at the tenth tick
       before the relaxed fibres took the passive law's slack slope in
       the Jacobian (core/dmm_newton.c, DMM_RELAXED_ACT), and relaxing
       refused a tick in ten */
    assert_true(ho_idle(0.02f, 3u, nnb, 0.5f, 0.0f) <= 20u);
    assert_true(ho_idle(0.01f, 4u, nbbb, 0.0f, 0.05f) <= 20u);
    assert_true(ho_idle(0.02f, 3u, nnb, 0.0f, 0.05f) <= 50u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_appendix_b_driven),
        cmocka_unit_test(test_mtu_driven),
        cmocka_unit_test(test_hill_muscle),
        cmocka_unit_test(test_hill_muscle_nbb),
        cmocka_unit_test(test_ankle_muscles_shortened),
        cmocka_unit_test(test_long_tendon_at_200_hz),
        cmocka_unit_test(test_tendon_never_pushes),
        cmocka_unit_test(test_slack_gait_at_20_ms),
        cmocka_unit_test(test_length_step_in_one_tick),
        cmocka_unit_test(test_relaxed_at_rest),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
