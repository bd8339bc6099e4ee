/*
 * test_assert.c - the project float assertion itself: its predicate
 * rejects NaN, Inf and values outside either tolerance.  (xfail_assert.c
 * checks that the assertion really fails a test.)
 */
#include <math.h>

#include "dmm_test.h"

static void test_close_accepts_within_tolerance(void **state)
{
    (void)state;
    assert_true(dmm_test_close(1.0, 1.0, 0.0, 0.0));
    assert_true(dmm_test_close(1.0 + 1e-7, 1.0, 0.0, 1e-6));
    assert_true(dmm_test_close(1e-9, 0.0, 1e-8, 0.0));
    assert_close(2.0f, 2.0, 0.0, 0.0);
}

static void test_close_rejects_nan_and_inf(void **state)
{
    (void)state;
    assert_false(dmm_test_close(NAN, 1.0, 1e30, 1e30));
    assert_false(dmm_test_close(1.0, NAN, 1e30, 1e30));
    assert_false(dmm_test_close(INFINITY, 1.0, 1e30, 1e30));
    assert_false(dmm_test_close(-INFINITY, -INFINITY, 1e30, 1e30));
    assert_false(dmm_test_close(NAN, NAN, 1e30, 1e30));
}

static void test_close_rejects_outside_tolerance(void **state)
{
    (void)state;
    assert_false(dmm_test_close(1.001, 1.0, 1e-4, 0.0));
    assert_false(dmm_test_close(1.001, 1.0, 0.0, 1e-4));
    assert_false(dmm_test_close(-1.0, 1.0, 1.0, 0.5));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_close_accepts_within_tolerance),
        cmocka_unit_test(test_close_rejects_nan_and_inf),
        cmocka_unit_test(test_close_rejects_outside_tolerance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
