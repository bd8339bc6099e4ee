/*
 * test_volume.c - volume conservation of the committed states (SPEC.md 4
 * and 6) over the appendix-B activation ramp (40 steps of dt = 0.025 s
 * from 0 to 1, as the thesis run) and a 40-step hold.
 *
 * Newmark, velocity and static mode commit the solve point itself, so
 * V/V0 - 1 there is what the Newton iteration left: float rounding.
 * Wilson commits a state extrapolated from t + theta dt, off the
 * constraint; its drift is measured and printed (and only loosely
 * bounded).
 *
 * Two measures per committed state:
 *   out  = the core's out.panel_volume (float V / float V0), minus 1;
 *   true = V / V0 - 1 in double (SPEC.md 4 written out below) at the
 *          committed coordinates X + u, against the reference X.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "dmm_test.h"

#define EPS ((double)FLT_EPSILON)
#define RAMP 40
#define HOLD 40

static dmm_test_fixture fx;

/* SPEC.md 4 in double. */
static double ref_volume(const double p[8])
{
    const double *x1 = p, *x2 = p + 2, *x3 = p + 4, *x4 = p + 6;
    double f1 = hypot(x2[0] - x1[0], x2[1] - x1[1]);
    double f2 = hypot(x4[0] - x3[0], x4[1] - x3[1]);
    double f3 = hypot(x3[0] - x1[0], x3[1] - x1[1]);
    double f4 = hypot(x4[0] - x2[0], x4[1] - x2[1]);
    double s1 = ((x3[0] - x1[0]) * (x2[1] - x1[1]) - (x3[1] - x1[1]) * (x2[0] - x1[0])) / (f3 * f1);
    double s2 = -((x4[0] - x2[0]) * (x1[1] - x2[1]) - (x4[1] - x2[1]) * (x1[0] - x2[0])) / (f4 * f1);
    double s3 = -((x1[0] - x3[0]) * (x4[1] - x3[1]) - (x1[1] - x3[1]) * (x4[0] - x3[0])) / (f3 * f2);
    double s4 = ((x2[0] - x4[0]) * (x3[1] - x4[1]) - (x2[1] - x4[1]) * (x3[0] - x4[0])) / (f4 * f2);
    double s = 0.25 * (s1 + s2 + s3 + s4);
    return 0.125 * (f1 + f2) * (f3 + f4) * (f3 + f4) * s * s;
}

/* True V / V0 - 1 of the committed state (panel 0 = nodes 0..3). */
static double true_volume_error(const dmm_instance *in)
{
    double p[8], p0[8];
    int k;
    for (k = 0; k < 8; k++) {
        p0[k] = (double)in->model->x0[k];
        p[k] = p0[k] + (double)in->u[k];
    }
    return ref_volume(p) / ref_volume(p0) - 1.0;
}

typedef struct {
    double out, truth, info; /* largest |.| over the committed steps */
    double gap;              /* largest |out - true| */
} drift;

static drift run_ramp_hold(uint8_t integ, uint16_t iterations)
{
    dmm_settings cfg = dmm_settings_default(0.025f);
    drift d = {0.0, 0.0, 0.0, 0.0};
    int k;
    cfg.integrator = integ;
    cfg.iterations = iterations;
    dmm_test_appendix_b(&fx.store, &fx.model);
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    for (k = 1; k <= RAMP + HOLD; k++) {
        float act = k >= RAMP ? 1.0f : (float)k / (float)RAMP;
        double o, t;
        assert_int_equal(dmm_step(&fx.inst, act), DMM_OK);
        assert_int_equal(fx.inst.info.outcome, DMM_CONVERGED);
        o = (double)fx.inst.out.panel_volume[0] - 1.0;
        t = true_volume_error(&fx.inst);
        d.out = fabs(o) > d.out ? fabs(o) : d.out;
        d.truth = fabs(t) > d.truth ? fabs(t) : d.truth;
        d.gap = fabs(o - t) > d.gap ? fabs(o - t) : d.gap;
        d.info = (double)fx.inst.info.constraint > d.info ? (double)fx.inst.info.constraint
                                                          : d.info;
    }
    return d;
}

static void print_drift(const char *name, uint16_t iterations, const drift *d)
{
    print_message("%-8s iterations %u: max |V/V0-1| core %.3e, double %.3e; "
                  "max info.constraint %.3e\n",
                  name, (unsigned)iterations, d->out, d->truth, d->info);
}

/* Where the solve point is committed.  At a float fixed point of Newton
 * on the computed constraint c = V_float - V0_float, the last update
 * cancels c of the previous iterate exactly enough, so what is left is
 * delta(z_K) - delta(z_K-1), delta the float evaluation error of V.
 * delta is a sum of ~20 half-ulp roundings (test_panel.c: worst case
 * 24 eps V), typically ~1.5 eps V, so the difference of two is ~2 eps
 * and the largest over 80 steps about four times that: 8 eps = 9.5e-7
 * (a third of the worst case, 2 x 24 eps, and below tol_g = 2e-6).
 * The float ratio V/V0 itself is quantised at 6e-8 below 1 and 1.2e-7
 * above.  The double measure differs from the core's by the evaluation
 * errors of V and V0: at most 2 x 24 eps. */
static void check_conserved(uint8_t integ, const char *name, uint16_t iterations)
{
    drift d = run_ramp_hold(integ, iterations);
    print_drift(name, iterations, &d);
    assert_close(d.out, 0.0, 8.0 * EPS, 0.0);
    assert_close(d.info, 0.0, 8.0 * EPS, 0.0);
    assert_close(d.gap, 0.0, 48.0 * EPS, 0.0);
    assert_close(d.truth, 0.0, 8.0 * EPS + 48.0 * EPS, 0.0);
}

static void test_newmark_conserves(void **state)
{
    (void)state;
    check_conserved(DMM_NEWMARK, "newmark", 0);
    check_conserved(DMM_NEWMARK, "newmark", 3); /* the device's count */
}

static void test_velocity_conserves(void **state)
{
    (void)state;
    check_conserved(DMM_VELOCITY, "velocity", 0);
    check_conserved(DMM_VELOCITY, "velocity", 3);
}

static void test_static_conserves(void **state)
{
    (void)state;
    check_conserved(DMM_STATIC, "static", 0);
    check_conserved(DMM_STATIC, "static", 3);
}

/* Wilson: the committed u(t + dt) is the scheme's cubic update from the
 * solve at t + theta dt, not a point where g = 0.  Only bounded loosely:
 * a 1 % volume change would be a visibly compressible muscle.  The
 * measured drift is printed for the documentation; the double measure
 * agrees with the core's within the evaluation errors. */
static void test_wilson_drift(void **state)
{
    drift d0, d3;
    (void)state;
    d0 = run_ramp_hold(DMM_WILSON, 0);
    print_drift("wilson", 0, &d0);
    d3 = run_ramp_hold(DMM_WILSON, 3);
    print_drift("wilson", 3, &d3);
    assert_true(d0.out < 1e-2 && d3.out < 1e-2);
    assert_close(d0.gap, 0.0, 48.0 * EPS, 0.0);
    assert_close(d3.gap, 0.0, 48.0 * EPS, 0.0);
    /* the solve point itself is on the constraint, as for the others,
     * while the committed state is not: its drift exceeds the rounding
     * level, as it must if u(t + dt) is really the extrapolation */
    assert_close(d0.info, 0.0, 8.0 * EPS, 0.0);
    assert_true(d0.out > 8.0 * EPS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_newmark_conserves),
        cmocka_unit_test(test_velocity_conserves),
        cmocka_unit_test(test_static_conserves),
        cmocka_unit_test(test_wilson_drift),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
