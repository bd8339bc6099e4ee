/*
 * test_run.c - the time grid and activation history of a run
 * (core/dmm_run.c, SPEC.md section 6): the step count, the times, the
 * ramp, the activation table, and which grids single precision can step
 * through.  dmm_run_grid_valid is checked against the grid itself: every
 * time of every grid it accepts is compared with the one before.
 */
#include <math.h>
#include <string.h>

#include "dmm_run.h"
#include "dmm_test.h"

static dmm_schedule grid(float start, float duration, float dt)
{
    dmm_schedule s;
    memset(&s, 0, sizeof s);
    s.start_time = start;
    s.duration = duration;
    s.dt = dt;
    s.activation = 1.0f;
    s.ramp_time = 40.0f * dt;
    return s;
}

static void test_steps_round_to_nearest(void **state)
{
    dmm_schedule s = grid(0.0f, 1.0f, 0.025f);
    (void)state;
    assert_int_equal(dmm_run_steps(&s), 40);
    s.duration = 1.01f; /* 40.4 steps */
    assert_int_equal(dmm_run_steps(&s), 40);
    s.duration = 1.02f; /* 40.8 */
    assert_int_equal(dmm_run_steps(&s), 41);
    s.duration = 0.01f; /* 0.4: none */
    assert_int_equal(dmm_run_steps(&s), 0);
}

static void test_times_and_ramp(void **state)
{
    dmm_schedule s = grid(0.5f, 1.5f, 0.025f);
    (void)state;
    assert_true(dmm_run_time(&s, 0) == 0.5f);
    assert_close(dmm_run_time(&s, 40), 1.5, 0.0, 1e-7);
    assert_true(dmm_run_activation(&s, 0) == 0.0f);
    assert_close(dmm_run_activation(&s, 10), 0.25, 0.0, 1e-7);
    assert_true(dmm_run_activation(&s, 40) == 1.0f);
    assert_true(dmm_run_activation(&s, 41) == 1.0f);
}

static void test_table_interpolated_and_held(void **state)
{
    static const float t[3] = {0.1f, 0.2f, 0.4f};
    static const float a[3] = {0.2f, 0.6f, 1.0f};
    dmm_schedule s = grid(0.0f, 1.0f, 0.05f);
    (void)state;
    s.table_t = t;
    s.table_a = a;
    s.table_len = 3;
    assert_true(dmm_run_activation(&s, 0) == 0.2f);  /* before: held */
    assert_close(dmm_run_activation(&s, 3), 0.4, 1e-6, 0.0); /* t = 0.15 */
    assert_close(dmm_run_activation(&s, 6), 0.8, 1e-6, 0.0); /* t = 0.3 */
    assert_true(dmm_run_activation(&s, 20) == 1.0f); /* after: held */
}

/* Every time of the grid larger than the one before. */
static int strictly_increasing(const dmm_schedule *s, uint32_t steps)
{
    uint32_t k;
    float prev = dmm_run_time(s, 0);
    for (k = 1; k <= steps; k++) {
        float t = dmm_run_time(s, k);
        if (!(t > prev)) {
            return 0;
        }
        prev = t;
    }
    return 1;
}

/* Grids that are accepted step through, all the way. */
/* Samples more than FLT_MAX apart: the span overflowed to inf and every
 * value between them was the first sample's; now the line between. */
static void test_series_wider_than_the_float_range(void **state)
{
    static const float t[2] = {-2.0e38f, 2.0e38f}, v[2] = {0.0f, 1.0f};
    dmm_series s = {t, v, 2u, 1u};
    (void)state;
    assert_close(dmm_run_series_at(&s, 0u, 0.0f), 0.5, 1e-6, 0.0);
    assert_close(dmm_run_series_at(&s, 0u, 1.0e38f), 0.75, 1e-6, 0.0);
}

static void test_accepted_grids_increase(void **state)
{
    static const float cases[][3] = {
        {0.0f, 16383.0f, 1e-3f},   /* 1 kHz, just under the limit */
        {0.0f, 0.9f, 1e-7f},       /* 9e6 tiny steps */
        {1000.0f, 1100.0f, 3e-4f}, /* a late start: two roundings */
        {-3.0f, 3.0f, 1e-6f},      /* through zero */
        {0.0f, 1.0f, 0.025f},      /* appendix B */
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        dmm_schedule s = grid(cases[i][0], cases[i][1], cases[i][2]);
        uint32_t n = dmm_run_steps(&s);
        assert_true(dmm_run_grid_valid(&s, n));
        assert_true(strictly_increasing(&s, n));
    }
}

/* Grids whose times would coincide are refused: the limit at 1 kHz from
 * 0 is 2^14 s, where the float spacing doubles past 1 ms; more than 2^24
 * steps are refused whatever dt; so is an empty grid. */
static void test_refused_grids(void **state)
{
    dmm_schedule s = grid(0.0f, 16385.0f, 1e-3f);
    dmm_schedule late = grid(100000.0f, 100001.0f, 1e-3f);
    dmm_schedule fine = grid(0.0f, 1.0f, 5e-8f);
    dmm_schedule across = grid(-3.0f, 3.0f, 4e-7f); /* k dt reaches 6 */
    (void)state;
    assert_false(dmm_run_grid_valid(&across, dmm_run_steps(&across)));
    assert_false(strictly_increasing(&across, dmm_run_steps(&across)));
    assert_false(dmm_run_grid_valid(&s, dmm_run_steps(&s)));
    assert_false(strictly_increasing(&s, dmm_run_steps(&s))); /* truly so */
    assert_false(dmm_run_grid_valid(&late, dmm_run_steps(&late)));
    assert_false(strictly_increasing(&late, dmm_run_steps(&late)));
    assert_false(dmm_run_grid_valid(&fine, dmm_run_steps(&fine))); /* 2e7 steps */
    assert_false(dmm_run_grid_valid(&s, 0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_steps_round_to_nearest),
        cmocka_unit_test(test_times_and_ramp),
        cmocka_unit_test(test_table_interpolated_and_held),
        cmocka_unit_test(test_series_wider_than_the_float_range),
        cmocka_unit_test(test_accepted_grids_increase),
        cmocka_unit_test(test_refused_grids),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
