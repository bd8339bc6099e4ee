/*
 * test_law.c - the fibre constitutive laws of SPEC.md section 3 and the
 * core's own exp/asin (core/dmm_math.h).
 *
 * Expected values are the SPEC.md formulas evaluated in double at the
 * same float argument the core receives, so the only differences left are
 * the core's float roundings.  Every tolerance below is an error bound of
 * that float evaluation (a count of half-ulp roundings times the largest
 * magnitude they act on), not a fitted number.
 */
#include <float.h>
#include <math.h>

#include "dmm_law.h"
#include "dmm_math.h"
#include "dmm_test.h"

#define EPS ((double)FLT_EPSILON) /* 1.19e-7: one float ulp at 1 */
#define DMM_TEST_PI 3.14159265358979323846

/* ---------------------------------------------------------------- refs */

/* SPEC.md 3, parabola, in double. */
static double ref_parabola(double l)
{
    double f = -6.25 * l * l + 12.5 * l - 5.25;
    return f > 0.0 ? f : 0.0;
}

/* SPEC.md 3, piecewise; the interval edges are the float constants the
 * core compares with (a float lambda cannot sit between 0.6 and 0.6f). */
static double ref_piecewise(float l)
{
    double x = (double)l;
    if (l <= 0.6f || l >= 1.72f) return 0.0;
    if (l < 0.8f) return 4.421 * x - 2.653;
    if (l < 0.94f) return 1.067 * x - 0.03;
    if (l < 1.06f) return 1.0;
    return -1.515 * x + 2.606;
}

/* Magnitude the piecewise evaluation rounds on: |slope l| + |offset|. */
static double mag_piecewise(float l)
{
    double x = (double)l;
    if (l <= 0.6f || l >= 1.72f) return 0.0;
    if (l < 0.8f) return 4.421 * x + 2.653;
    if (l < 0.94f) return 1.067 * x + 0.03;
    if (l < 1.06f) return 1.0;
    return 1.515 * x + 2.606;
}

static const double passive_c = 3.289e-6, passive_k = 9.037,
                    passive_off = 0.02766;

/* SPEC.md 3, passive: the exponential up to the knee (the float 1.72f the
 * core uses), its tangent line beyond. */
static double ref_passive(double l, double *deriv)
{
    double knee = (double)DMM_LAW_PASSIVE_KNEE;
    double e = passive_c * exp(passive_k * (l <= knee ? l : knee));
    *deriv = passive_k * e;
    if (l <= knee) return e - passive_off;
    return e - passive_off + passive_k * e * (l - knee);
}

/* Error bound of the core's float passive law: the exponent k l carries
 * eps k l (constant and product roundings), which is a relative error of
 * e; expf, c and the product add about 3 ulp; the offset subtraction and
 * the linear continuation add roundings on their own operands.  Factor 2
 * margin. */
static double tol_passive(double l)
{
    double knee = (double)DMM_LAW_PASSIVE_KNEE;
    double arg = passive_k * (l <= knee ? l : knee);
    double e = passive_c * exp(arg);
    double lin = l <= knee ? 0.0 : passive_k * (l - knee);
    double d;
    return 2.0 * EPS * ((arg + 4.0) * e * (1.0 + lin) + passive_off +
                        fabs(ref_passive(l, &d)));
}

/* SPEC.md 3, force-velocity. */
static double ref_velocity(double r)
{
    if (r <= -1.0) return 0.0;
    if (r <= 0.0) return (1.0 + r) / (1.0 - 4.0 * r);
    if (r <= 1.0) return 2.0 - (1.0 - r) / (1.0 + 4.0 * r);
    return 2.0;
}

/* |f_V'''| = 480 / (1 + 4|r|)^4 on either branch (0 when saturated). */
static double m3_velocity(double r)
{
    double d = 1.0 + 4.0 * fabs(r) - 4.0 * 0.01; /* bound over r +- 0.01 */
    return fabs(r) >= 1.0 ? 0.0 : 480.0 / (d * d * d * d);
}

/* ------------------------------------------------------- FD machinery */

typedef float (*law_fn)(float x, float *deriv);

static float law_parabola(float x, float *d)
{
    return dmm_law_active(DMM_FL_PARABOLA, x, d);
}

static float law_piecewise(float x, float *d)
{
    return dmm_law_active(DMM_FL_PIECEWISE, x, d);
}

/* Central difference of the float law f at x with step h.  The step is
 * the one actually taken between the two float arguments.  If each value
 * carries a rounding error <= vb and |f'''| <= m3 around x, the difference
 * misses f'(x) by at most vb / h + h^2 m3 / 6; the analytic derivative
 * carries db.  The check allows that sum. */
static void check_fd(law_fn f, float x, double h, double vb, double m3,
                     double db)
{
    float xp = (float)((double)x + h);
    float xm = (float)((double)x - h);
    float d0, dp, dm;
    double step = (double)xp - (double)xm;
    double fd = ((double)f(xp, &dp) - (double)f(xm, &dm)) / step;
    double tol = 2.0 * vb / step + step * step / 24.0 * m3 + db;
    (void)f(x, &d0);
    assert_close(d0, fd, tol, 0.0);
}

/* ------------------------------------------------------------ parabola */

/* Rounding bound of (-6.25 l + 12.5) l - 5.25 in float: four roundings,
 * each at most half an ulp of an intermediate <= 6.25 l^2 + 12.5 l + 5.25
 * (margin 2: 4 eps times that magnitude). */
static double tol_parabola(double l)
{
    return 4.0 * EPS * (6.25 * l * l + 12.5 * l + 5.25);
}

static void test_parabola_known_points(void **state)
{
    static const float pts[] = {0.0f, 0.5f, 0.6f, 0.7f, 0.8f, 1.0f,
                                1.2f, 1.3f, 1.4f, 1.5f, 2.0f};
    size_t k;
    float d;
    (void)state;
    /* closed forms: peak 1 at 1, 0.75 at 0.8 and 1.2, zeros at 0.6, 1.4 */
    assert_close(dmm_law_active(DMM_FL_PARABOLA, 1.0f, &d), 1.0, 0.0, 2.0 * EPS);
    assert_close(d, 0.0, 4.0 * EPS * 25.0, 0.0);
    assert_close(dmm_law_active(DMM_FL_PARABOLA, 0.8f, &d), 0.75, tol_parabola(0.8), 0.0);
    assert_close(d, 2.5, 4.0 * EPS * 25.0, 0.0);
    assert_close(dmm_law_active(DMM_FL_PARABOLA, 1.2f, &d), 0.75, tol_parabola(1.2), 0.0);
    assert_close(d, -2.5, 4.0 * EPS * 25.0, 0.0);
    for (k = 0; k < sizeof pts / sizeof pts[0]; k++) {
        double l = (double)pts[k];
        assert_close(dmm_law_active(DMM_FL_PARABOLA, pts[k], &d), ref_parabola(l),
                     tol_parabola(l), 0.0);
    }
    /* outside the support the law and its slope are exactly zero */
    assert_true(dmm_law_active(DMM_FL_PARABOLA, 0.3f, &d) == 0.0f && d == 0.0f);
    assert_true(dmm_law_active(DMM_FL_PARABOLA, 1.7f, &d) == 0.0f && d == 0.0f);
    assert_true(dmm_law_active(DMM_FL_PARABOLA, -1.0f, &d) == 0.0f && d == 0.0f);
}

static void test_parabola_derivative_fd(void **state)
{
    static const float pts[] = {0.65f, 0.8f, 0.95f, 1.0f, 1.1f, 1.35f};
    size_t k;
    (void)state;
    /* a quadratic: central differences have no truncation error (m3 = 0) */
    for (k = 0; k < sizeof pts / sizeof pts[0]; k++) {
        double l = (double)pts[k];
        check_fd(law_parabola, pts[k], 1e-3, tol_parabola(l + 1e-3), 0.0,
                 4.0 * EPS * 12.5 * (l + 1.0));
    }
}

/* ----------------------------------------------------------- piecewise */

static void check_piecewise_at(float l, double slope)
{
    float d;
    float f = dmm_law_active(DMM_FL_PIECEWISE, l, &d);
    /* constants 4.421f etc. and two operations: four half-ulp roundings
     * on magnitudes <= |slope l| + |offset| (margin 2) */
    assert_close(f, ref_piecewise(l), 4.0 * EPS * mag_piecewise(l), 0.0);
    assert_close(d, slope, 0.0, EPS);
}

static void test_piecewise_interiors(void **state)
{
    (void)state;
    check_piecewise_at(0.3f, 0.0);
    check_piecewise_at(0.7f, 4.421);   /* 0.4417 */
    check_piecewise_at(0.87f, 1.067);  /* 0.89829 */
    check_piecewise_at(1.0f, 0.0);     /* 1 */
    check_piecewise_at(1.3f, -1.515);  /* 0.6365 */
    check_piecewise_at(1.9f, 0.0);
    /* hand values (the float arguments differ from 0.7, 1.3 by < 3e-8) */
    assert_close(dmm_law_active(DMM_FL_PIECEWISE, 0.7f, &(float){0}), 0.4417,
                 4.0 * EPS * mag_piecewise(0.7f) + 4.421 * 3e-8, 0.0);
    assert_close(dmm_law_active(DMM_FL_PIECEWISE, 1.3f, &(float){0}), 0.6365,
                 4.0 * EPS * mag_piecewise(1.3f) + 1.515 * 3e-8, 0.0);
}

/* Each edge and the float just below it land in the intervals SPEC.md
 * gives: (0.6, 0.8), [0.8, 0.94), [0.94, 1.06), [1.06, 1.72). */
static void test_piecewise_edges(void **state)
{
    static const float edge[] = {0.6f, 0.8f, 0.94f, 1.06f, 1.72f};
    static const double below[] = {0.0, 4.421, 1.067, 0.0, -1.515};
    static const double at[] = {0.0, 1.067, 0.0, -1.515, 0.0};
    size_t k;
    (void)state;
    for (k = 0; k < 5; k++) {
        check_piecewise_at(nextafterf(edge[k], 0.0f), below[k]);
        check_piecewise_at(edge[k], at[k]);
    }
    check_piecewise_at(nextafterf(0.6f, 1.0f), 4.421);
    /* the listing's jumps: 0.8838 -> 0.8236 at 0.8 and 0.97298 -> 1 at 0.94 */
    assert_close(dmm_law_active(DMM_FL_PIECEWISE, nextafterf(0.8f, 0.0f), &(float){0}),
                 0.8838, 4.0 * EPS * 6.2 + 4.421 * 6e-8, 0.0);
    assert_close(dmm_law_active(DMM_FL_PIECEWISE, 0.8f, &(float){0}), 0.8236,
                 4.0 * EPS * 0.9 + 1.067 * 3e-8, 0.0);
    assert_close(dmm_law_active(DMM_FL_PIECEWISE, 0.94f, &(float){0}), 1.0, 0.0, 0.0);
}

static void test_piecewise_derivative_fd(void **state)
{
    static const float pts[] = {0.7f, 0.87f, 1.0f, 1.3f, 1.6f};
    size_t k;
    (void)state;
    /* linear pieces: no truncation; values carry 4 eps (|slope l|+|off|) */
    for (k = 0; k < sizeof pts / sizeof pts[0]; k++) {
        check_fd(law_piecewise, pts[k], 1e-3, 4.0 * EPS * 6.0, 0.0, EPS * 4.421);
    }
}

/* ------------------------------------------------------------- passive */

static void test_passive_values(void **state)
{
    static const float pts[] = {0.5f, 0.9f, 1.0f, 1.3f, 1.6f, 1.72f,
                                1.8f, 2.0f, 2.5f};
    size_t k;
    float d;
    double dref;
    (void)state;
    for (k = 0; k < sizeof pts / sizeof pts[0]; k++) {
        double l = (double)pts[k];
        float f = dmm_law_passive(pts[k], &d);
        assert_close(f, ref_passive(l, &dref), tol_passive(l), 0.0);
        assert_close(d, dref, 0.0, 2.0 * EPS * (passive_k * 1.72 + 5.0));
    }
    /* hand values: f_P(1) = 3.289e-6 e^9.037 - 0.02766 = -4.39864e-6
     * (the law is built to vanish near the optimum length), and at the
     * knee 1.72f: 18.489785 with slope 167.34215 */
    assert_close(dmm_law_passive(1.0f, &d), -4.39864e-6, tol_passive(1.0), 0.0);
    assert_close(dmm_law_passive(1.72f, &d), 18.489785, tol_passive(1.72), 0.0);
    assert_close(d, 167.34215, 0.0, 2.0 * EPS * (passive_k * 1.72 + 5.0));
}

static void test_passive_linear_beyond_knee(void **state)
{
    float d1, d2, d3;
    float f1 = dmm_law_passive(1.8f, &d1);
    float f2 = dmm_law_passive(2.2f, &d2);
    float f3 = dmm_law_passive(3.0f, &d3);
    (void)state;
    /* constant slope, and the three values on one line: all three use
     * the same float e(knee), so only the line's own four roundings
     * (<= 2 eps |f|, |f| < 240: 6e-5) remain; over spans of 0.4 and 0.8
     * the two secant slopes (167) differ by at most 4 * 6e-5 / 0.4 */
    assert_true(d1 == d2 && d2 == d3);
    assert_close(((double)f3 - (double)f2) / ((double)3.0f - (double)2.2f),
                 ((double)f2 - (double)f1) / ((double)2.2f - (double)1.8f),
                 4.0 * 2.0 * EPS * 240.0 / 0.4, 0.0);
    assert_close(d1, 167.34215, 0.0, 2.0 * EPS * (passive_k * 1.72 + 5.0));
}

static void test_passive_continuous_at_knee(void **state)
{
    float knee = DMM_LAW_PASSIVE_KNEE;
    float lo = nextafterf(knee, 0.0f), hi = nextafterf(knee, 2.0f);
    float dlo, dhi, dk;
    float flo = dmm_law_passive(lo, &dlo);
    float fk = dmm_law_passive(knee, &dk);
    float fhi = dmm_law_passive(hi, &dhi);
    double tol = tol_passive(1.72);
    (void)state;
    /* two ulps apart: the value moves by f' 2 ulp = 167 * 2.4e-7 = 4e-5 */
    assert_close(flo, fhi, tol + 167.0 * 2.5e-7, 0.0);
    assert_close(fk, fhi, tol + 167.0 * 1.3e-7, 0.0);
    /* slope: exp of arguments one float ulp apart (rel 9 * 1.3e-7) */
    assert_close(dlo, dhi, 0.0, 2.0 * EPS * (passive_k * 1.72 + 5.0) + 1.2e-6);
    assert_close(dk, dhi, 0.0, 2.0 * EPS * (passive_k * 1.72 + 5.0));
}

static float law_passive(float x, float *d)
{
    return dmm_law_passive(x, d);
}

static void test_passive_derivative_fd(void **state)
{
    static const float pts[] = {0.8f, 1.0f, 1.4f, 1.7f, 1.9f, 2.6f};
    size_t k;
    double dref;
    (void)state;
    /* f''' = k^3 e (0 on the line); h = 2e-3 balances (3 vb / m3)^(1/3) */
    for (k = 0; k < sizeof pts / sizeof pts[0]; k++) {
        double l = (double)pts[k];
        double m3 = l < 1.72 ? pow(passive_k, 3.0) * passive_c *
                                   exp(passive_k * (l + 2e-3))
                             : 0.0;
        double vb = tol_passive(l + 2e-3);
        (void)ref_passive(l, &dref);
        check_fd(law_passive, pts[k], 2e-3, vb, m3,
                 2.0 * EPS * (passive_k * 1.72 + 5.0) * dref);
    }
}

/* ------------------------------------------------------------ velocity */

static void test_velocity_known_points(void **state)
{
    static const float r[] = {-3.0f, -1.0f, -0.5f, -0.25f, 0.0f,
                              0.25f, 0.5f,  1.0f,  2.0f,   10.0f};
    /* hand values of SPEC.md 3 */
    static const double fv[] = {0.0, 0.0, 1.0 / 6.0, 0.375, 1.0,
                                1.625, 11.0 / 6.0, 2.0, 2.0, 2.0};
    static const double dfv[] = {0.0, 0.0, 5.0 / 9.0, 1.25, 5.0,
                                 1.25, 5.0 / 9.0, 0.2, 0.0, 0.0};
    size_t k;
    float d;
    (void)state;
    for (k = 0; k < sizeof r / sizeof r[0]; k++) {
        float f = dmm_law_velocity(r[k], &d);
        /* one division and two additions: 4 eps relative, 2 eps at 2 */
        assert_close(f, fv[k], 4.0 * EPS, 4.0 * EPS);
        assert_close(f, ref_velocity((double)r[k]), 4.0 * EPS, 4.0 * EPS);
        assert_close(d, dfv[k], 0.0, 4.0 * EPS);
    }
}

static void test_velocity_saturation(void **state)
{
    float d;
    (void)state;
    assert_true(dmm_law_velocity(-1.0f, &d) == 0.0f && d == 0.0f);
    assert_true(dmm_law_velocity(-1e6f, &d) == 0.0f && d == 0.0f);
    assert_true(dmm_law_velocity(1.5f, &d) == 2.0f && d == 0.0f);
    assert_true(dmm_law_velocity(1e6f, &d) == 2.0f && d == 0.0f);
    /* continuous into the saturations: f_V(-1+) ~ 0, f_V(1) = 2 */
    assert_close(dmm_law_velocity(nextafterf(-1.0f, 0.0f), &d), 0.0, 4.0 * EPS, 0.0);
    assert_close(dmm_law_velocity(nextafterf(1.0f, 0.0f), &d), 2.0, 4.0 * EPS, 0.0);
    assert_close(dmm_law_velocity(nextafterf(1.0f, 2.0f), &d), 2.0, 0.0, 0.0);
}

/* The fixed schedules' law (dmm_law_velocity_sat with the kink slope):
 * the law's value and slope inside (-1, 1], the same value and the
 * kink's slope in the saturated ranges, and that slope is the limit of
 * the law's own at both kinks from inside (5 / 25). */
static void test_velocity_iter_slope(void **state)
{
    static const float pts[] = {-1e6f, -1.5f, -1.0f, -0.999f, -0.5f, 0.0f,
                                0.5f,  1.0f,  1.0001f, 3.0f, 1e6f};
    size_t k;
    float d, ds;
    (void)state;
    for (k = 0; k < sizeof pts / sizeof pts[0]; k++) {
        float f = dmm_law_velocity(pts[k], &d);
        int sat = pts[k] <= -1.0f || pts[k] > 1.0f;
        assert_true(dmm_law_velocity_sat(pts[k], DMM_FV_KINK_SLOPE, &ds) == f);
        assert_true(sat ? d == 0.0f && ds == DMM_FV_KINK_SLOPE : ds == d);
    }
    (void)dmm_law_velocity(nextafterf(-1.0f, 0.0f), &d);
    assert_close(d, (double)DMM_FV_KINK_SLOPE, 0.0, 8.0 * EPS);
    (void)dmm_law_velocity(1.0f, &d);
    assert_close(d, (double)DMM_FV_KINK_SLOPE, 0.0, 8.0 * EPS);
}

/* The projection's inverse (dmm_law_velocity_inverse): over [0, 2] the
 * law at the inverse is q again and its slope there is the one returned
 * (both branches, the ends at the kinks, 0.2); the law is increasing, so
 * the inverse is too. */
static void test_velocity_inverse(void **state)
{
    float last = -2.0f;
    int k;
    (void)state;
    for (k = 0; k <= 200; k++) {
        float q = 0.01f * (float)k, d, dl;
        float r = dmm_law_velocity_inverse(q, &d);
        float f = dmm_law_velocity_sat(r, DMM_FV_KINK_SLOPE, &dl);
        assert_true(r >= -1.0f && r <= 1.0f && r > last);
        assert_close(f, q, 4.0 * EPS, 0.0);
        assert_close(d, dl, 0.0, 8.0 * EPS);
        last = r;
    }
    assert_true(dmm_law_velocity_inverse(0.0f, &last) == -1.0f && last == 0.2f);
    assert_true(dmm_law_velocity_inverse(1.0f, &last) == 0.0f && last == 5.0f);
    assert_true(dmm_law_velocity_inverse(2.0f, &last) == 1.0f);
}

/* The toe law for the fixed schedules (dmm_law_toe_sat with
 * DMM_TOE_KINK_SLOPE): the same force everywhere, the same slope where
 * taut, the kink's where slack, and that is the toe's own slope at 0+. */
static void test_toe_slack_slope(void **state)
{
    static const float pts[] = {-1.0f, -1e-6f, 0.0f, 1e-6f, 0.01f, 0.02f, 0.05f};
    const float toe = 0.02f;
    size_t k;
    float d, ds;
    (void)state;
    for (k = 0; k < sizeof pts / sizeof pts[0]; k++) {
        float f = dmm_law_toe(pts[k], toe, &d);
        assert_true(dmm_law_toe_sat(pts[k], toe, DMM_TOE_KINK_SLOPE, &ds) == f);
        assert_true(pts[k] < 0.0f ? d == 0.0f && ds == DMM_TOE_KINK_SLOPE && f == 0.0f
                                  : ds == d);
    }
    (void)dmm_law_toe(0.0f, toe, &d);
    assert_close(d, (double)DMM_TOE_KINK_SLOPE, 0.0, 4.0 * EPS);
}

/* Slope 5 from both sides of r = 0: the derivative output, and one-sided
 * differences, whose truncation is |f''| h / 2 = 40 h / 2. */
static void test_velocity_slope_at_zero(void **state)
{
    const double h = 1e-3;
    float d, dl, dr;
    double f0 = (double)dmm_law_velocity(0.0f, &d);
    double fl = (double)dmm_law_velocity((float)-h, &dl);
    double fr = (double)dmm_law_velocity((float)h, &dr);
    double round = 2.0 * 4.0 * EPS * 2.0 / h;
    (void)state;
    assert_close(d, 5.0, 0.0, 4.0 * EPS);
    /* f_V' = 5 / (1 -+ 4 r)^2 on the two sides: 5 / (1 + 4 h)^2 at +-h */
    assert_close(dl, 5.0 / ((1.0 + 4.0 * h) * (1.0 + 4.0 * h)), 0.0, 4.0 * EPS);
    assert_close(dr, 5.0 / ((1.0 + 4.0 * h) * (1.0 + 4.0 * h)), 0.0, 4.0 * EPS);
    assert_close((f0 - fl) / (double)(float)h, 5.0, 20.0 * h + round, 0.0);
    assert_close((fr - f0) / (double)(float)h, 5.0, 20.0 * h + round, 0.0);
}

static float law_velocity(float x, float *d)
{
    return dmm_law_velocity(x, d);
}

static void test_velocity_derivative_fd(void **state)
{
    static const float pts[] = {-0.9f, -0.6f, -0.3f, -0.05f,
                                0.05f, 0.3f,  0.6f,  0.9f};
    size_t k;
    (void)state;
    /* values carry 4 eps |f| <= 8 eps; f''' from m3_velocity */
    for (k = 0; k < sizeof pts / sizeof pts[0]; k++) {
        check_fd(law_velocity, pts[k], 1e-3, 8.0 * EPS,
                 m3_velocity((double)pts[k]), 4.0 * EPS * 5.0);
    }
}

/* ----------------------------------------------------------- dmm_math */

/* |y - ref| in units of the float ulp at ref (2^(e-24) for ref in
 * [2^(e-1), 2^e)): 0.5 is the best a float result can do. */
static double ulp_err(double y, double ref)
{
    int ex;
    (void)frexp(ref, &ex);
    return fabs(y - ref) / ldexp(1.0, ex - 24);
}

static void test_expf_against_libm(void **state)
{
    double worst = 0.0;
    uint32_t seed = 12345u;
    int k;
    (void)state;
    /* the normal range of the result: e^-86 > FLT_MIN, e^88 < FLT_MAX */
    for (k = 0; k <= 40000; k++) {
        float x = (float)(-86.0 + 174.0 * k / 40000.0);
        double e = ulp_err((double)dmm_expf(x), exp((double)x));
        worst = e > worst ? e : worst;
    }
    for (k = 0; k < 20000; k++) {
        float x = (float)dmm_test_uniform(&seed, -2.0, 2.0);
        double e = ulp_err((double)dmm_expf(x), exp((double)x));
        worst = e > worst ? e : worst;
    }
    print_message("dmm_expf: max error %.3f ulp\n", worst);
    /* documented ~1 ulp (Cephes expf: peak relative error 1e-7); 1.5 ulp
     * leaves room for the one rounding of the final scaling */
    assert_true(worst <= 1.5);
    assert_true(dmm_expf(0.0f) == 1.0f);
}

static void test_expf_range_ends(void **state)
{
    (void)state;
    assert_true(dmm_expf(-100.0f) == 0.0f);
    assert_true(dmm_expf(100.0f) == FLT_MAX);
    assert_true(isnan(dmm_expf(NAN)));
    assert_close(dmm_expf(88.0f), exp(88.0), 0.0, 2.0 * EPS);
    assert_close(dmm_expf(-87.0f), exp(-87.0), 0.0, 4.0 * EPS);
}

static void test_asinf_against_libm(void **state)
{
    double worst = 0.0;
    int k;
    (void)state;
    for (k = -50000; k <= 50000; k++) {
        float x = (float)(k / 50000.0);
        double ref = asin((double)x);
        double e = x == 0.0f ? 0.0 : ulp_err((double)dmm_asinf(x), ref);
        worst = e > worst ? e : worst;
    }
    for (k = 1; k < 30; k++) { /* tiny arguments, the w < 1e-4 branch */
        float x = ldexpf(1.0f, -k);
        double e = ulp_err((double)dmm_asinf(x), asin((double)x));
        worst = e > worst ? e : worst;
    }
    print_message("dmm_asinf: max error %.3f ulp\n", worst);
    /* dmm_math.h says ~1 ulp, but this is Cephes asinf, whose documented
     * peak relative error is 2.5e-7 = 2.1 eps: just past |x| = 0.5 the
     * result (0.5236) sits at the bottom of a binade, where 2.1 eps is
     * 4.2 half-ulps (2.2 ulp); a dense scan of 1e6 arguments finds 2.40
     * ulp at x = -0.500246.  3 ulp: Cephes' figure with that margin. */
    assert_true(worst <= 3.0);
}

static void test_asinf_clamps(void **state)
{
    (void)state;
    assert_close(dmm_asinf(1.0f), DMM_TEST_PI / 2.0, 0.0, EPS);
    assert_close(dmm_asinf(-1.0f), -DMM_TEST_PI / 2.0, 0.0, EPS);
    assert_true(dmm_asinf(1.5f) == dmm_asinf(1.0f));
    assert_true(dmm_asinf(-7.0f) == dmm_asinf(-1.0f));
    assert_true(isnan(dmm_asinf(NAN)));
    /* sin 26.565 deg = 1/sqrt 5: the appendix-B panel's angle */
    assert_close((double)dmm_asinf((float)(1.0 / sqrt(5.0))) * 180.0 / DMM_TEST_PI,
                 26.56505118, 0.0, 4.0 * EPS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parabola_known_points),
        cmocka_unit_test(test_parabola_derivative_fd),
        cmocka_unit_test(test_piecewise_interiors),
        cmocka_unit_test(test_piecewise_edges),
        cmocka_unit_test(test_piecewise_derivative_fd),
        cmocka_unit_test(test_passive_values),
        cmocka_unit_test(test_passive_linear_beyond_knee),
        cmocka_unit_test(test_passive_continuous_at_knee),
        cmocka_unit_test(test_passive_derivative_fd),
        cmocka_unit_test(test_velocity_known_points),
        cmocka_unit_test(test_velocity_inverse),
        cmocka_unit_test(test_velocity_saturation),
        cmocka_unit_test(test_velocity_slope_at_zero),
        cmocka_unit_test(test_velocity_iter_slope),
        cmocka_unit_test(test_toe_slack_slope),
        cmocka_unit_test(test_velocity_derivative_fd),
        cmocka_unit_test(test_expf_against_libm),
        cmocka_unit_test(test_expf_range_ends),
        cmocka_unit_test(test_asinf_against_libm),
        cmocka_unit_test(test_asinf_clamps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
