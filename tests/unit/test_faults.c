/*
 * test_faults.c - the fault contract of the tick API (dmm_tick.h): every
 * status and fault bit produced on purpose, contained (no NaN out, the
 * committed state intact, outputs held), reported with its own status;
 * recovery; the latch and its reset.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "appendix_b_model.h"
#include "dmm_test.h"
#include "dmm_tick.h"

static dmm_test_storage ft_store;
static dmm_tick ft;

/* What must not change across a failed tick. */
typedef struct {
    float u[2 * DMM_MAX_NODES], v[2 * DMM_MAX_NODES], lambda[DMM_MAX_PANELS];
    float force, bar0, alpha0, t, act;
} ft_snapshot;

static void ft_snap(ft_snapshot *p)
{
    const dmm_model *m = ft.core.model;
    memcpy(p->u, ft.core.u, 2u * m->n_nodes * sizeof(float));
    memcpy(p->v, ft.core.v, 2u * m->n_nodes * sizeof(float));
    memcpy(p->lambda, ft.core.lambda, m->n_panels * sizeof(float));
    p->force = dmm_tick_output(&ft)->muscle_force;
    p->bar0 = dmm_tick_output(&ft)->bar_force[0];
    p->alpha0 = m->n_panels ? dmm_tick_output(&ft)->panel_alpha[0] : 0.0f;
    p->t = ft.core.t;
    p->act = ft.core.activation;
}

static void ft_assert_intact(const ft_snapshot *p)
{
    const dmm_model *m = ft.core.model;
    const dmm_tick_outputs *o = dmm_tick_output(&ft);
    assert_memory_equal(p->u, ft.core.u, 2u * m->n_nodes * sizeof(float));
    assert_memory_equal(p->v, ft.core.v, 2u * m->n_nodes * sizeof(float));
    assert_memory_equal(p->lambda, ft.core.lambda, m->n_panels * sizeof(float));
    assert_true(o->muscle_force == p->force && o->bar_force[0] == p->bar0);
    assert_true(!m->n_panels || o->panel_alpha[0] == p->alpha0);
    assert_true(ft.core.t == p->t && ft.core.activation == p->act);
}

/* Every output the controller can read is finite. */
static void ft_assert_finite(void)
{
    const dmm_model *m = ft.core.model;
    const dmm_tick_outputs *o = dmm_tick_output(&ft);
    uint32_t k;
    assert_true(isfinite(o->muscle_force) && isfinite(o->muscle_length));
    for (k = 0; k < m->n_bars; k++) {
        assert_true(isfinite(o->bar_force[k]) && isfinite(o->bar_length[k]) &&
                    isfinite(o->bar_rate[k]));
    }
    for (k = 0; k < m->n_panels; k++) {
        assert_true(isfinite(o->panel_alpha[k]) && isfinite(o->panel_volume[k]) &&
                    isfinite(o->lambda[k]));
    }
}

static void ft_init(const dmm_model *m, const dmm_tick_config *c)
{
    dmm_storage mem = dmm_test_mem(&ft_store);
    assert_int_equal(dmm_tick_init(&ft, m, c, &mem), DMM_OK);
}

/* Appendix B at 1 kHz, 3 iterations, a few good ticks done. */
static void ft_warm(void)
{
    dmm_tick_config c = dmm_tick_config_default(0.001f, 3);
    int k;
    ft_init(&appendix_b_model, &c);
    for (k = 1; k <= 20; k++) {
        assert_int_equal(dmm_tick_step(&ft, 0.02f * (float)k), DMM_OK);
    }
    assert_int_equal(dmm_tick_output(&ft)->faults, 0u);
}

static void test_bad_activations_are_refused_and_held(void **state)
{
    const float bad[4] = {NAN, INFINITY, -INFINITY, -NAN};
    ft_snapshot snap;
    int i;
    (void)state;
    ft_warm();
    for (i = 0; i < 4; i++) {
        ft_snap(&snap);
        assert_int_equal(dmm_tick_step(&ft, bad[i]), DMM_ERR_ARGUMENT);
        assert_int_equal(dmm_tick_output(&ft)->faults, DMM_FAULT_INPUT | DMM_FAULT_HELD);
        ft_assert_intact(&snap);
        ft_assert_finite();
    }
    assert_int_equal(dmm_tick_output(&ft)->consecutive, 4u);
    /* the fault clears: the next good tick recovers from the held state */
    assert_int_equal(dmm_tick_step(&ft, 0.4f), DMM_OK);
    assert_int_equal(dmm_tick_output(&ft)->faults, 0u);
    assert_int_equal(dmm_tick_output(&ft)->consecutive, 0u);
    assert_true(dmm_tick_output(&ft)->fault_history & DMM_FAULT_INPUT);
    /* the core refuses the same activations before any arithmetic */
    assert_int_equal(dmm_step(&ft.core, NAN), DMM_ERR_ARGUMENT);
    assert_int_equal(dmm_step(&ft.core, 2.0f), DMM_ERR_ARGUMENT);
}

/* A finite activation outside [0, 1] (a controller's sum of reflex terms
 * a little over 1, or under 0) is a tick at the nearer end, committed and
 * flagged DMM_FAULT_CLAMPED, the same bits as the tick at 0 or 1 itself;
 * before, it was refused and counted towards the latch (ten in a row
 * switched the muscle off). */
static void test_activations_outside_0_1_are_clamped(void **state)
{
    static dmm_tick twin;
    static dmm_test_storage twin_store;
    const float over[6] = {1.0001f, 3.0f, FLT_MAX, -0.1f, -1.0e-30f, -FLT_MAX};
    dmm_tick_config c = dmm_tick_config_default(0.001f, 3);
    dmm_storage mem = dmm_test_mem(&twin_store);
    int i;
    (void)state;
    ft_warm();
    assert_int_equal(dmm_tick_init(&twin, &appendix_b_model, &c, &mem), DMM_OK);
    for (i = 1; i <= 20; i++) {
        assert_int_equal(dmm_tick_step(&twin, 0.02f * (float)i), DMM_OK);
    }
    for (i = 0; i < 12; i++) {
        float x = over[i % 6], end = x > 1.0f ? 1.0f : 0.0f;
        const dmm_tick_outputs *o = dmm_tick_output(&ft);
        assert_int_equal(dmm_tick_step(&ft, x), DMM_OK);
        assert_int_equal(dmm_tick_step(&twin, end), DMM_OK);
        assert_true((o->faults & DMM_FAULT_CLAMPED) != 0u);
        assert_true((dmm_tick_output(&twin)->faults & DMM_FAULT_CLAMPED) == 0u);
        assert_int_equal(o->faults & ~DMM_FAULT_CLAMPED, dmm_tick_output(&twin)->faults);
        assert_true(o->activation == end && o->excitation == end);
        assert_memory_equal(ft.core.u, twin.core.u,
                            2u * appendix_b_model.n_nodes * sizeof(float));
        assert_true(o->muscle_force == dmm_tick_output(&twin)->muscle_force);
        ft_assert_finite();
    }
    assert_int_equal(ft.latched, 0);
    assert_int_equal(dmm_tick_output(&ft)->failed, 0u);
    assert_true(dmm_tick_output(&ft)->fault_history & DMM_FAULT_CLAMPED);
    /* in range again: no bit */
    assert_int_equal(dmm_tick_step(&ft, 0.5f), DMM_OK);
    assert_true((dmm_tick_output(&ft)->faults & DMM_FAULT_CLAMPED) == 0u);
    /* the core itself still refuses them, and so do the resets */
    assert_int_equal(dmm_step(&ft.core, 1.0001f), DMM_ERR_ARGUMENT);
    assert_int_equal(dmm_tick_reset(&ft, 1.5f), DMM_ERR_ARGUMENT);
}

static void test_changed_configuration_is_refused(void **state)
{
    ft_snapshot snap;
    (void)state;
    ft_warm();
    ft_snap(&snap);
    ft.core.cfg.dt = 0.002f; /* a stray write */
    assert_int_equal(dmm_tick_step(&ft, 0.4f), DMM_ERR_ARGUMENT);
    assert_true(dmm_tick_output(&ft)->faults & DMM_FAULT_INPUT);
    ft.core.cfg.dt = NAN;
    assert_int_equal(dmm_tick_step(&ft, 0.4f), DMM_ERR_ARGUMENT);
    ft_assert_intact(&snap);
    ft.core.cfg.dt = 0.001f;
    assert_int_equal(dmm_tick_step(&ft, 0.4f), DMM_OK);
}

/* An activation jump with one iteration cannot converge: committed all
 * the same (SPEC.md 7, real-time iteration), flagged, outputs finite and
 * changed; no failure counts towards the latch. */
static void test_unconverged_step_is_committed(void **state)
{
    dmm_tick_config c = dmm_tick_config_default(0.025f, 1);
    (void)state;
    ft_init(&appendix_b_model, &c);
    assert_int_equal(dmm_tick_step(&ft, 1.0f), DMM_OK);
    assert_int_equal(dmm_tick_output(&ft)->outcome, DMM_NOT_CONVERGED);
    assert_int_equal(dmm_tick_output(&ft)->faults, DMM_FAULT_NOT_CONVERGED);
    assert_int_equal(dmm_tick_output(&ft)->committed, 1);
    assert_int_equal(dmm_tick_output(&ft)->consecutive, 0);
    assert_true(dmm_tick_output(&ft)->muscle_force > 0.0f);
    ft_assert_finite();
    /* a gentle activation the one iteration can follow: no fault */
    assert_int_equal(dmm_tick_step(&ft, 0.0f), DMM_OK);
}

/* A free node joined to nothing: its row of the Jacobian is zero. */
static void test_mechanism_is_singular(void **state)
{
    static dmm_model_store store;
    static float xy[10];
    static uint8_t fixed[10];
    dmm_model model;
    dmm_desc d = dmm_desc_default();
    dmm_tick_config c = dmm_tick_config_default(0.001f, 3);
    ft_snapshot snap;
    (void)state;
    dmm_test_appendix_b_desc(&d); /* and a fifth node, joined to nothing */
    memcpy(xy, d.xy, 8 * sizeof(float));
    xy[8] = 40.0f;
    memset(fixed, 0, sizeof fixed);
    memcpy(fixed, d.fixed, 8);
    d.n_nodes = 5;
    d.xy = xy;
    d.fixed = fixed;
    d.mat.insertion = 3;
    assert_int_equal(dmm_build(&d, &store, &model, NULL), DMM_BUILD_OK);
    ft_init(&model, &c);
    assert_int_equal(dmm_probe_mechanism(&ft.core), DMM_ERR_STEP_FAILED);
    ft_snap(&snap);
    assert_int_equal(dmm_tick_step(&ft, 0.1f), DMM_ERR_STEP_FAILED);
    assert_int_equal(dmm_tick_output(&ft)->outcome, DMM_SINGULAR);
    assert_int_equal(dmm_tick_output(&ft)->faults, DMM_FAULT_SINGULAR | DMM_FAULT_HELD);
    ft_assert_intact(&snap);
    ft_assert_finite();
}

/* A committed state whose panel has turned inside out (node 2 below its
 * sheath, as a corrupted state or a wild load could leave it): the first
 * evaluation finds the mean sine negative - a fault, not a NaN. */
static void test_collapsed_panel_is_a_fault(void **state)
{
    ft_snapshot snap;
    (void)state;
    ft_warm();
    ft.core.u[3] = -7.0f; /* node 2, y: from 3.288 to -3.7 mm */
    ft.core.v[3] = 0.0f;
    ft_snap(&snap);
    assert_int_equal(dmm_tick_step(&ft, 0.4f), DMM_ERR_STEP_FAILED);
    assert_int_equal(dmm_tick_output(&ft)->outcome, DMM_COLLAPSED);
    assert_int_equal(dmm_tick_output(&ft)->faults, DMM_FAULT_COLLAPSED | DMM_FAULT_HELD);
    ft_assert_intact(&snap);
    ft_assert_finite();
}

/* A NaN in the committed state (memory corruption): detected, never
 * published, and it latches. */
static void test_nonfinite_state_is_contained_and_latches(void **state)
{
    int k;
    (void)state;
    ft_warm();
    ft.core.v[2] = NAN;
    for (k = 0; k < (int)DMM_TICK_FAULT_AFTER - 1; k++) {
        assert_int_equal(dmm_tick_step(&ft, 0.5f), DMM_ERR_STEP_FAILED);
        assert_int_equal(dmm_tick_output(&ft)->outcome, DMM_NONFINITE);
        assert_int_equal(dmm_tick_output(&ft)->faults, DMM_FAULT_NONFINITE | DMM_FAULT_HELD);
        ft_assert_finite();
    }
    assert_int_equal(dmm_tick_step(&ft, 0.5f), DMM_ERR_STEP_FAILED);
    assert_true(dmm_tick_output(&ft)->faults & DMM_FAULT_LATCHED);
    ft_assert_finite();
}

static void test_latch_gives_safe_outputs_until_reset(void **state)
{
    const dmm_tick_outputs *o;
    uint32_t k;
    (void)state;
    ft_warm();
    for (k = 0; k < DMM_TICK_FAULT_AFTER; k++) {
        (void)dmm_tick_step(&ft, NAN);
    }
    o = dmm_tick_output(&ft);
    assert_true(o->faults & DMM_FAULT_LATCHED);
    /* the documented safe values: no force, the muscle at rest */
    assert_true(o->muscle_force == 0.0f && o->muscle_length == 1.0f);
    for (k = 0; k < appendix_b_model.n_bars; k++) {
        assert_true(o->bar_force[k] == 0.0f && o->bar_rate[k] == 0.0f);
        assert_true(o->bar_length[k] == appendix_b_model.bar[k].len0);
    }
    assert_close(o->panel_alpha[0], 26.565051, 1e-4, 0.0);
    assert_true(o->panel_volume[0] == 1.0f && o->lambda[0] == 0.0f);
    /* latched: even a good activation does nothing */
    assert_int_equal(dmm_tick_step(&ft, 0.3f), DMM_ERR_LATCHED);
    assert_int_equal(dmm_tick_output(&ft)->faults, DMM_FAULT_LATCHED);
    assert_true(dmm_tick_output(&ft)->muscle_force == 0.0f);
    /* an explicit reset clears it */
    assert_int_equal(dmm_tick_reset(&ft, 0.0f), DMM_OK);
    assert_int_equal(dmm_tick_output(&ft)->fault_history, 0u);
    for (k = 1; k <= 20; k++) {
        assert_int_equal(dmm_tick_step(&ft, 0.02f * (float)k), DMM_OK);
    }
    assert_true(dmm_tick_output(&ft)->muscle_force > 1.0f);
}

/* The latch counts failures in a row only: failures apart never latch. */
static void test_latch_needs_consecutive_failures(void **state)
{
    uint32_t k;
    (void)state;
    ft_warm();
    for (k = 0; k < 3u * DMM_TICK_FAULT_AFTER; k++) {
        assert_int_equal(dmm_tick_step(&ft, NAN), DMM_ERR_ARGUMENT);
        assert_int_equal(dmm_tick_step(&ft, 0.4f), DMM_OK);
    }
    assert_false(dmm_tick_output(&ft)->fault_history & DMM_FAULT_LATCHED);
    assert_int_equal(dmm_tick_output(&ft)->failed, 3u * DMM_TICK_FAULT_AFTER);
}

/* A step within 10x tolerance is committed and flagged: one iteration
 * per 5 ms tick behind a slow ramp leaves a few such steps. */
static void test_inaccurate_is_committed_and_flagged(void **state)
{
    dmm_tick_config c = dmm_tick_config_default(0.005f, 1);
    int k, seen = 0;
    (void)state;
    ft_init(&appendix_b_model, &c);
    for (k = 1; k <= 200; k++) {
        dmm_status st = dmm_tick_step(&ft, 0.002f * (float)k);
        if (dmm_tick_output(&ft)->outcome == DMM_INACCURATE) {
            assert_int_equal(st, DMM_OK);
            assert_int_equal(dmm_tick_output(&ft)->faults, DMM_FAULT_INACCURATE);
            seen++;
        }
    }
    assert_true(seen >= 1);
    assert_int_equal(dmm_tick_output(&ft)->inaccurate, (uint32_t)seen);
}

static void test_invalid_calls(void **state)
{
    dmm_tick_config c = dmm_tick_config_default(0.001f, 0);
    dmm_storage mem = dmm_test_mem(&ft_store), small = mem;
    (void)state;
    small.state_len = small.work_len = small.index_len = 10u;
    assert_int_equal(dmm_tick_init(&ft, &appendix_b_model, &c, &small), DMM_ERR_ARGUMENT);
    c.core.iterations = 3;
    assert_int_equal(dmm_tick_init(&ft, &appendix_b_model, &c, &small), DMM_ERR_MEMORY);
    small = mem;
    small.work_len = APPENDIX_B_WORK_LEN - 1u; /* one float short */
    assert_int_equal(dmm_tick_init(&ft, &appendix_b_model, &c, &small), DMM_ERR_MEMORY);
    small.work_len = APPENDIX_B_WORK_LEN;
    assert_int_equal(dmm_tick_init(&ft, &appendix_b_model, &c, &small), DMM_OK);
    c.core.dt = -1.0f;
    assert_int_equal(dmm_tick_init(&ft, &appendix_b_model, &c, &mem), DMM_ERR_ARGUMENT);
    /* issue 14: every field against the documented bounds (dmm.h) */
    {
        dmm_tick_config ok = dmm_tick_config_default(0.001f, 3);
        dmm_tick_config bad[12];
        int i;
        for (i = 0; i < 12; i++) {
            bad[i] = ok;
        }
        bad[0].core.dt = 1.0e-19f; /* every residual was NaN */
        bad[1].core.dt = 0.5f * DMM_DT_MIN;
        bad[2].core.dt = 2.0f * DMM_DT_MAX;
        bad[3].core.theta = 11.0f;
        bad[4].core.beta = 11.0f;
        bad[5].core.gamma = -0.1f;
        bad[6].core.iterations = (uint16_t)(DMM_ITERATIONS_MAX + 1u);
        bad[7].core.tol_constraint = 0.6f;
        bad[8].core.max_step = 2.0e6f;
        bad[9].core.velocity_dependence = 2u;
        bad[10].core.integrator = 5u;
        bad[11].core.tol_residual = NAN;
        for (i = 0; i < 12; i++) {
            assert_int_equal(dmm_tick_init(&ft, &appendix_b_model, &bad[i], &mem),
                             DMM_ERR_ARGUMENT);
        }
        ok.core.dt = DMM_DT_MIN; /* the bounds themselves are taken */
        assert_int_equal(dmm_tick_init(&ft, &appendix_b_model, &ok, &mem), DMM_OK);
        ok.core.dt = DMM_DT_MAX;
        assert_int_equal(dmm_tick_init(&ft, &appendix_b_model, &ok, &mem), DMM_OK);
    }
    assert_int_equal(dmm_tick_step(NULL, 0.1f), DMM_ERR_ARGUMENT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_activations_are_refused_and_held),
        cmocka_unit_test(test_activations_outside_0_1_are_clamped),
        cmocka_unit_test(test_changed_configuration_is_refused),
        cmocka_unit_test(test_unconverged_step_is_committed),
        cmocka_unit_test(test_mechanism_is_singular),
        cmocka_unit_test(test_collapsed_panel_is_a_fault),
        cmocka_unit_test(test_nonfinite_state_is_contained_and_latches),
        cmocka_unit_test(test_latch_gives_safe_outputs_until_reset),
        cmocka_unit_test(test_latch_needs_consecutive_failures),
        cmocka_unit_test(test_inaccurate_is_committed_and_flagged),
        cmocka_unit_test(test_invalid_calls),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
