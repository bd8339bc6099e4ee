/*
 * xfail_assert.c - tests that MUST fail.  The runner (tests/run-suites.sh)
 * counts this suite as passed only when every test in it fails: a project
 * assertion that let NaN, Inf or an out-of-tolerance value through would
 * make it "pass" and so fail the check.
 */
#include <math.h>

#include "dmm_test.h"

static void xfail_nan_equals_one(void **state)
{
    (void)state;
    assert_close(NAN, 1.0, 1e30, 1e30);
}

static void xfail_inf_equals_one(void **state)
{
    (void)state;
    assert_close(INFINITY, 1.0, 1e30, 1e30);
}

static void xfail_outside_relative(void **state)
{
    (void)state;
    assert_close(1.01, 1.0, 0.0, 1e-3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(xfail_nan_equals_one),
        cmocka_unit_test(xfail_inf_equals_one),
        cmocka_unit_test(xfail_outside_relative),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
