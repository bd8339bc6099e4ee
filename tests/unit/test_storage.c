/*
 * test_storage.c - the caller's storage: the host capacity bounds of
 * dmm_capacity.h (DMM_MAX_STATE_LEN, _WORK_LEN, _INDEX_LEN) hold the
 * core's dmm_state_len / dmm_work_len / dmm_index_len of the largest
 * model the capacity allows, and an instance refuses storage one float
 * short of any of them; two instances stepped in turn may share one
 * scratch array and give the results of separate ones, bit for bit.
 */
#include <string.h>

#include "dmm_test.h"

/* A model of the largest counts (the core's sizes depend on counts and
 * the Jacobian's length only): dense Jacobian, every DOF driven, every
 * DOF loaded. */
static void test_capacity_bounds(void **state)
{
    dmm_model m;
    (void)state;
    memset(&m, 0, sizeof m);
    m.n_nodes = DMM_MAX_NODES;
    m.n_bars = DMM_MAX_BARS;
    m.n_panels = DMM_MAX_PANELS;
    m.n_unknowns = DMM_MAX_UNKNOWNS;
    m.n_driven = DMM_MAX_DOFS;
    m.n_loads = DMM_MAX_DOFS;
    m.jac_len = (uint32_t)DMM_MAX_UNKNOWNS * DMM_MAX_UNKNOWNS;
    assert_true(dmm_state_len(&m) <= DMM_MAX_STATE_LEN);
    assert_true(dmm_work_len(&m) <= DMM_MAX_WORK_LEN);
    assert_true(dmm_index_len(&m) <= DMM_MAX_INDEX_LEN);
    /* and not loose by more than one model's worth */
    assert_true(dmm_state_len(&m) == DMM_MAX_STATE_LEN);
    assert_true(dmm_work_len(&m) == DMM_MAX_WORK_LEN);
    assert_true(dmm_index_len(&m) == DMM_MAX_INDEX_LEN);
    assert_int_equal(dmm_state_len(NULL), 0);
}

static dmm_test_fixture fx;

/* One float short of any array: DMM_ERR_MEMORY, nothing carved. */
static void test_short_storage(void **state)
{
    static float st[DMM_MAX_STATE_LEN], wk[DMM_MAX_WORK_LEN];
    static uint16_t ix[DMM_MAX_INDEX_LEN];
    dmm_settings cfg = dmm_settings_default(0.001f);
    dmm_storage mem = DMM_STORAGE(st, wk, ix), s;
    (void)state;
    dmm_test_appendix_b(&fx.store, &fx.model);
    mem.state_len = dmm_state_len(&fx.model);
    mem.work_len = dmm_work_len(&fx.model);
    mem.index_len = dmm_index_len(&fx.model);
    assert_int_equal(dmm_init(&fx.inst, &fx.model, &cfg, &mem), DMM_OK);
    s = mem;
    s.state_len--;
    assert_int_equal(dmm_init(&fx.inst, &fx.model, &cfg, &s), DMM_ERR_MEMORY);
    s = mem;
    s.work_len--;
    assert_int_equal(dmm_init(&fx.inst, &fx.model, &cfg, &s), DMM_ERR_MEMORY);
    s = mem;
    s.index_len--;
    assert_int_equal(dmm_init(&fx.inst, &fx.model, &cfg, &s), DMM_ERR_MEMORY);
    s = mem;
    s.work = NULL;
    assert_int_equal(dmm_init(&fx.inst, &fx.model, &cfg, &s), DMM_ERR_MEMORY);
}

/* Two appendix-B instances of different settings, stepped in turn with
 * one shared scratch array, against the same two with their own. */
static void test_shared_scratch(void **state)
{
    static float st[4][256], wk_shared[256], wk[2][256];
    static uint16_t ix[4][64];
    static dmm_instance a[4];
    dmm_settings c[2];
    uint32_t i, k;
    (void)state;
    dmm_test_appendix_b(&fx.store, &fx.model);
    assert_true(dmm_state_len(&fx.model) <= 256u && dmm_work_len(&fx.model) <= 256u &&
                dmm_index_len(&fx.model) <= 64u);
    c[0] = dmm_settings_default(0.001f);
    c[0].integrator = DMM_BDF2;
    c[0].iterations = 3;
    c[1] = dmm_settings_default(0.002f);
    c[1].iterations = 2;
    for (i = 0; i < 4; i++) {
        dmm_storage m = {st[i], 256u, i < 2 ? wk_shared : wk[i - 2], 256u, ix[i], 64u};
        assert_int_equal(dmm_init(&a[i], &fx.model, &c[i % 2], &m), DMM_OK);
    }
    for (k = 1; k <= 100; k++) {
        float act = k < 50 ? (float)k / 50.0f : 0.3f;
        for (i = 0; i < 4; i++) {
            assert_int_equal(dmm_step(&a[i], act), DMM_OK);
        }
        for (i = 0; i < 2; i++) {
            assert_memory_equal(a[i].u, a[i + 2].u, 8u * sizeof(float));
            assert_true(a[i].out.muscle_force == a[i + 2].out.muscle_force);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_capacity_bounds),
        cmocka_unit_test(test_short_storage),
        cmocka_unit_test(test_shared_scratch),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
