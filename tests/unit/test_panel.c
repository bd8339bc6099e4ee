/*
 * test_panel.c - the constant-volume panel (SPEC.md 4): volume, mean and
 * corner sines, gradient and Hessian of dmm_panel_eval.
 *
 * Reference: SPEC.md 4 written out literally in double below (edge
 * lengths, the four cross-product sines, V = (f1+f2)(f3+f4)^2 s^2 / 8).
 * Derivatives are checked twice:
 *   - against central differences of that double reference (step 1e-4 mm
 *     for the gradient, 1e-3 mm for the mixed second differences of the
 *     Hessian: truncation and double rounding both below 1e-8 relative),
 *     so the tolerance is the core's own float rounding;
 *   - against central differences of the core's float function itself
 *     (step 1e-2 mm), with the rounding/truncation budget spelled out.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "dmm_panel.h"
#include "dmm_test.h"

#define EPS ((double)FLT_EPSILON)

/* Thesis appendix B: n1 (0,0), n2 (10.686,3.288), n3 (19.728,-3.288),
 * n4 (30.414,0); a parallelogram, fibres 11.1804, sheaths 20.0000. */
static const float appendix_b[8] = {0.0f, 0.0f, 10.686f, 3.288f,
                                    19.728f, -3.288f, 30.414f, 0.0f};
/* A trapezoid-like quadrilateral: fibres (9,4) and (6,6), sheaths
 * (20,-1) and (17,1): all four corner sines positive but different. */
static const float trapezoid[8] = {0.0f, 0.0f, 9.0f, 4.0f,
                                   20.0f, -1.0f, 26.0f, 5.0f};

/* -------------------------------------------------- double reference */

static double cross(double ax, double ay, double bx, double by)
{
    return ax * by - ay * bx;
}

typedef struct {
    double vol, sine, s[4];
} ref_panel;

static void ref_eval(const double p[8], ref_panel *r)
{
    const double *x1 = p, *x2 = p + 2, *x3 = p + 4, *x4 = p + 6;
    double f1 = hypot(x2[0] - x1[0], x2[1] - x1[1]);
    double f2 = hypot(x4[0] - x3[0], x4[1] - x3[1]);
    double f3 = hypot(x3[0] - x1[0], x3[1] - x1[1]);
    double f4 = hypot(x4[0] - x2[0], x4[1] - x2[1]);
    double sum;
    r->s[0] = cross(x3[0] - x1[0], x3[1] - x1[1], x2[0] - x1[0], x2[1] - x1[1]) /
              (f3 * f1);
    r->s[1] = -cross(x4[0] - x2[0], x4[1] - x2[1], x1[0] - x2[0], x1[1] - x2[1]) /
              (f4 * f1);
    r->s[2] = -cross(x1[0] - x3[0], x1[1] - x3[1], x4[0] - x3[0], x4[1] - x3[1]) /
              (f3 * f2);
    r->s[3] = cross(x2[0] - x4[0], x2[1] - x4[1], x3[0] - x4[0], x3[1] - x4[1]) /
              (f4 * f2);
    r->sine = 0.25 * (r->s[0] + r->s[1] + r->s[2] + r->s[3]);
    sum = f3 + f4;
    r->vol = 0.125 * (f1 + f2) * sum * sum * r->sine * r->sine;
}

static double ref_vol(const double p[8])
{
    ref_panel r;
    ref_eval(p, &r);
    return r.vol;
}

static void to_double(const float p[8], double q[8])
{
    int k;
    for (k = 0; k < 8; k++) q[k] = (double)p[k];
}

/* V with coordinate i moved by a and j by b. */
static double ref_vol_moved(const double p[8], int i, double a, int j, double b)
{
    double q[8];
    memcpy(q, p, sizeof q);
    q[i] += a;
    q[j] += b;
    return ref_vol(q);
}

/* ------------------------------------------------------------ helpers */

static void core_eval(const float p[8], dmm_panel_geom *g, float *hess,
                      float hscale)
{
    assert_int_equal(dmm_panel_eval(p, g, hess, hscale), 0);
}

static double max_abs(const float *a, int n)
{
    double m = 0.0;
    int k;
    for (k = 0; k < n; k++) m = fabs((double)a[k]) > m ? fabs((double)a[k]) : m;
    return m;
}

/* Rounding bound of the core's V relative to V: two edge differences and
 * a sqrt per length (1.5 eps), sums of two lengths (2 eps, squared 4.5),
 * the unit vectors (2.5 eps per component) and cross products in each
 * sine (~5 eps, no cancellation for a convex panel), their mean (6 eps,
 * squared 12.5) and four products: about 22 eps in the worst case. */
#define VOL_REL_TOL (24.0 * EPS)

/* Mean sine: 5 eps per corner sine plus the mean: 8 eps (abs, |s| < 1). */
#define SINE_TOL (8.0 * EPS)

/* Gradient: V's factors (22 eps) times unit-vector components, summed
 * over the two edges at a node: 32 eps of the largest component.  The
 * Hessian's entries are sums of up to 16 rotated edge-pair blocks of
 * similar size: 64 eps of the largest entry. */
#define GRAD_REL_TOL (32.0 * EPS)
#define HESS_REL_TOL (64.0 * EPS)

/* ------------------------------------------------- value and sines */

static void check_values(const float p[8])
{
    double q[8];
    dmm_panel_geom g;
    ref_panel r;
    int k;
    to_double(p, q);
    ref_eval(q, &r);
    core_eval(p, &g, NULL, 0.0f);
    assert_close(g.vol, r.vol, 0.0, VOL_REL_TOL);
    assert_close(g.sine, r.sine, SINE_TOL, 0.0);
    for (k = 0; k < 4; k++) {
        assert_close(g.s[k], r.s[k], SINE_TOL, 0.0);
    }
}

static void test_appendix_b_closed_form(void **state)
{
    double q[8];
    ref_panel r;
    dmm_panel_geom g;
    (void)state;
    to_double(appendix_b, q);
    ref_eval(q, &r);
    check_values(appendix_b);
    core_eval(appendix_b, &g, NULL, 0.0f);
    /* The data are rounded to 3 decimals: fibres at atan(3.288/10.686) =
     * 17.103 deg, sheaths at -9.462 deg, so 26.5651 deg between them,
     * sine 1/sqrt 5 to 1e-5; all corners alike (parallelogram);
     * V = f1 f3^2 s^2 = 11.18041 * 20^2 / 5 = 894.43 to 1e-4. */
    assert_close(g.sine, 1.0 / sqrt(5.0), 1e-5, 0.0);
    assert_close(g.s[0], g.s[3], SINE_TOL, 0.0);
    assert_close(g.s[1], g.s[2], SINE_TOL, 0.0);
    assert_close(g.vol, 11.180409 * 400.0 / 5.0, 0.0, 1e-4);
    assert_close(r.vol, 11.180409 * 400.0 / 5.0, 0.0, 1e-4);
}

static void test_trapezoid_values(void **state)
{
    dmm_panel_geom g;
    (void)state;
    check_values(trapezoid);
    core_eval(trapezoid, &g, NULL, 0.0f);
    /* by hand: s1 = 89/(sqrt 401 sqrt 97) = 0.45121; V from SPEC: 1/8
     * (sqrt 97 + sqrt 72)(sqrt 401 + sqrt 290)^2 s^2 */
    assert_close(g.s[0], 89.0 / (sqrt(401.0) * sqrt(97.0)), SINE_TOL, 0.0);
    assert_true(g.s[0] != g.s[1] && g.s[1] != g.s[2] && g.s[2] != g.s[3]);
}

/* u = R X + t: V and the sines are unchanged up to the rounding of the
 * moved coordinates (half an ulp of |x| <= 60), through |dV/dx| and
 * |ds/dx| <= 2 / f_min (f_min > 8 mm here) for each coordinate involved:
 * all 8 for V and the mean sine, 6 for a corner sine. */
static void move_rigid(const float p[8], double ang, double tx, double ty,
                       float out[8])
{
    double c = cos(ang), s = sin(ang);
    int k;
    for (k = 0; k < 4; k++) {
        double x = (double)p[2 * k], y = (double)p[2 * k + 1];
        out[2 * k] = (float)(c * x - s * y + tx);
        out[2 * k + 1] = (float)(s * x + c * y + ty);
    }
}

static void check_rigid_invariance(const float p[8])
{
    static const double ang[] = {0.3, -1.2, 2.9};
    dmm_panel_geom g0, g;
    float q[8];
    size_t k;
    int c;
    core_eval(p, &g0, NULL, 0.0f);
    for (k = 0; k < 3; k++) {
        double coord = 0.5 * EPS * 60.0;       /* coordinate rounding */
        double gsum = 8.0 * max_abs(g0.grad, 8); /* sum |dV/dx| */
        move_rigid(p, ang[k], 17.0, -23.0, q);
        core_eval(q, &g, NULL, 0.0f);
        assert_close(g.vol, g0.vol, gsum * coord, 2.0 * VOL_REL_TOL);
        assert_close(g.sine, g0.sine, 2.0 * SINE_TOL + 8.0 * 2.0 / 8.0 * coord, 0.0);
        for (c = 0; c < 4; c++) {
            assert_close(g.s[c], g0.s[c], 2.0 * SINE_TOL + 6.0 * 2.0 / 8.0 * coord, 0.0);
        }
    }
}

static void test_rigid_invariance(void **state)
{
    (void)state;
    check_rigid_invariance(appendix_b);
    check_rigid_invariance(trapezoid);
}

/* A mirror image keeps V and flips every sine. */
static void test_reflection_flips_sine(void **state)
{
    dmm_panel_geom g0, g;
    float q[8];
    int k;
    (void)state;
    for (k = 0; k < 8; k++) q[k] = (k & 1) ? -trapezoid[k] : trapezoid[k];
    core_eval(trapezoid, &g0, NULL, 0.0f);
    core_eval(q, &g, NULL, 0.0f);
    assert_close(g.vol, g0.vol, 0.0, 2.0 * VOL_REL_TOL);
    assert_close(g.sine, -g0.sine, 2.0 * SINE_TOL, 0.0);
}

static void test_degenerate_edge(void **state)
{
    float q[8];
    dmm_panel_geom g;
    (void)state;
    memcpy(q, appendix_b, sizeof q);
    q[2] = q[0];
    q[3] = q[1]; /* n2 on n1: fibre 1 has zero length */
    assert_int_equal(dmm_panel_eval(q, &g, NULL, 0.0f), 1);
    memcpy(q, appendix_b, sizeof q);
    q[5] = NAN; /* not finite: told apart from a collapse */
    assert_int_equal(dmm_panel_eval(q, &g, NULL, 0.0f), 2);
}

/* --------------------------------------------------------- gradient */

static void check_grad_exact(const float p[8])
{
    const double h = 1e-4;
    double q[8];
    dmm_panel_geom g;
    double gmax;
    int i;
    to_double(p, q);
    core_eval(p, &g, NULL, 0.0f);
    gmax = max_abs(g.grad, 8);
    for (i = 0; i < 8; i++) {
        double fd = (ref_vol_moved(q, i, h, 0, 0.0) - ref_vol_moved(q, i, -h, 0, 0.0)) /
                    (2.0 * h);
        assert_close(g.grad[i], fd, GRAD_REL_TOL * gmax, 0.0);
    }
}

/* Central differences of the float V, h = 1e-2 mm.  Rounding: V carries
 * <= VOL_REL_TOL V, so the difference carries that / h (900 mm^3 * 2.9e-6
 * / 1e-2 = 0.26 mm^2 against gradients of ~50).  Truncation h^2/6 |V'''|
 * with V''' ~ V / f_min^3 ~ 0.7 mm^0: 1.2e-5, negligible; the five-point
 * third difference of the reference bounds it per coordinate. */
static void check_grad_float_fd(const float p[8])
{
    const double h = 1e-2, h3 = 5e-2;
    double q[8];
    dmm_panel_geom g, gp, gm;
    int i;
    to_double(p, q);
    core_eval(p, &g, NULL, 0.0f);
    for (i = 0; i < 8; i++) {
        float pp[8], pm[8];
        double step, m3, tol;
        memcpy(pp, p, sizeof pp);
        memcpy(pm, p, sizeof pm);
        pp[i] = (float)((double)p[i] + h);
        pm[i] = (float)((double)p[i] - h);
        step = (double)pp[i] - (double)pm[i];
        core_eval(pp, &gp, NULL, 0.0f);
        core_eval(pm, &gm, NULL, 0.0f);
        m3 = fabs(ref_vol_moved(q, i, 2.0 * h3, 0, 0.0) -
                  2.0 * ref_vol_moved(q, i, h3, 0, 0.0) +
                  2.0 * ref_vol_moved(q, i, -h3, 0, 0.0) -
                  ref_vol_moved(q, i, -2.0 * h3, 0, 0.0)) /
             (2.0 * h3 * h3 * h3);
        tol = 2.0 * VOL_REL_TOL * (double)g.vol / step + h * h * m3 / 6.0;
        assert_close(g.grad[i], ((double)gp.vol - (double)gm.vol) / step, tol, 0.0);
    }
}

/* Invariance of V under translation and rotation gives exact identities:
 * sum of x and of y components zero, sum of x g_y - y g_x zero. */
static void check_grad_identities(const float p[8])
{
    dmm_panel_geom g;
    double sx = 0.0, sy = 0.0, mo = 0.0, gmax;
    int k;
    core_eval(p, &g, NULL, 0.0f);
    gmax = max_abs(g.grad, 8);
    for (k = 0; k < 4; k++) {
        sx += (double)g.grad[2 * k];
        sy += (double)g.grad[2 * k + 1];
        mo += (double)p[2 * k] * (double)g.grad[2 * k + 1] -
              (double)p[2 * k + 1] * (double)g.grad[2 * k];
    }
    assert_close(sx, 0.0, 4.0 * GRAD_REL_TOL * gmax, 0.0);
    assert_close(sy, 0.0, 4.0 * GRAD_REL_TOL * gmax, 0.0);
    assert_close(mo, 0.0, 8.0 * GRAD_REL_TOL * gmax * 35.0, 0.0);
}

/* ---------------------------------------------------------- Hessian */

static void check_hess_exact(const float p[8])
{
    const double h = 1e-3;
    double q[8];
    float hess[64];
    dmm_panel_geom g;
    double hmax;
    int i, j;
    to_double(p, q);
    core_eval(p, &g, hess, 1.0f);
    hmax = max_abs(hess, 64);
    for (i = 0; i < 8; i++) {
        for (j = 0; j < 8; j++) {
            double fd = (ref_vol_moved(q, i, h, j, h) - ref_vol_moved(q, i, h, j, -h) -
                         ref_vol_moved(q, i, -h, j, h) + ref_vol_moved(q, i, -h, j, -h)) /
                        (4.0 * h * h);
            /* (for i == j the stencil is the second difference, step 2h) */
            assert_close(hess[8 * i + j], fd, HESS_REL_TOL * hmax, 0.0);
        }
    }
}

/* Central differences of the core's float gradient, h = 1e-2 mm.
 * Rounding: gradients carry GRAD_REL_TOL max|g| (~3.8e-6 * 60), so the
 * difference carries that / h ~ 0.02 against entries up to ~20.
 * Truncation h^2/6 |V''''| with V'''' ~ 24 V / f_min^4 ~ 1.4: 2.4e-5,
 * added with a factor 10. */
static void check_hess_float_fd(const float p[8])
{
    const double h = 1e-2;
    float hess[64];
    dmm_panel_geom g, gp, gm;
    double gmax;
    int i, j;
    core_eval(p, &g, hess, 1.0f);
    gmax = max_abs(g.grad, 8);
    for (j = 0; j < 8; j++) {
        float pp[8], pm[8];
        double step;
        memcpy(pp, p, sizeof pp);
        memcpy(pm, p, sizeof pm);
        pp[j] = (float)((double)p[j] + h);
        pm[j] = (float)((double)p[j] - h);
        step = (double)pp[j] - (double)pm[j];
        core_eval(pp, &gp, NULL, 0.0f);
        core_eval(pm, &gm, NULL, 0.0f);
        for (i = 0; i < 8; i++) {
            double fd = ((double)gp.grad[i] - (double)gm.grad[i]) / step;
            double tol = 2.0 * GRAD_REL_TOL * gmax / step + 10.0 * 2.4e-5;
            assert_close(hess[8 * i + j], fd, tol, 0.0);
        }
    }
}

/* Symmetric, and a rigid translation is in its null space. */
static void check_hess_identities(const float p[8])
{
    float hess[64];
    dmm_panel_geom g;
    double hmax;
    int i, j;
    core_eval(p, &g, hess, 1.0f);
    hmax = max_abs(hess, 64);
    for (i = 0; i < 8; i++) {
        double tx = 0.0, ty = 0.0;
        for (j = 0; j < 8; j++) {
            assert_close(hess[8 * i + j], hess[8 * j + i], 2.0 * HESS_REL_TOL * hmax, 0.0);
            if (j & 1) ty += (double)hess[8 * i + j];
            else tx += (double)hess[8 * i + j];
        }
        assert_close(tx, 0.0, 4.0 * HESS_REL_TOL * hmax, 0.0);
        assert_close(ty, 0.0, 4.0 * HESS_REL_TOL * hmax, 0.0);
    }
}

static void check_derivatives(const float p[8])
{
    check_grad_exact(p);
    check_grad_float_fd(p);
    check_grad_identities(p);
    check_hess_exact(p);
    check_hess_float_fd(p);
    check_hess_identities(p);
}

static void test_derivatives_appendix_b(void **state)
{
    (void)state;
    check_derivatives(appendix_b);
}

static void test_derivatives_trapezoid(void **state)
{
    (void)state;
    check_derivatives(trapezoid);
}

/* Appendix B with every coordinate moved by up to +-1.5 mm, five draws;
 * each must stay untwisted (all corner sines of one sign). */
static void test_derivatives_random(void **state)
{
    uint32_t seed = 2024u;
    int n, k;
    (void)state;
    for (n = 0; n < 5; n++) {
        float p[8];
        dmm_panel_geom g;
        for (k = 0; k < 8; k++) {
            p[k] = (float)((double)appendix_b[k] + dmm_test_uniform(&seed, -1.5, 1.5));
        }
        core_eval(p, &g, NULL, 0.0f);
        for (k = 0; k < 4; k++) assert_true(g.s[k] > 0.0f);
        check_values(p);
        check_derivatives(p);
    }
}

/* The Hessian comes out times hscale (the multiplier in the Jacobian);
 * the scale enters before the last rotations, so compare with 2 ulps of
 * the largest entry on top of the product's rounding. */
static void test_hscale(void **state)
{
    float h1[64], h2[64], h0[64];
    dmm_panel_geom g1, g2, g0;
    double hmax;
    int k;
    (void)state;
    core_eval(trapezoid, &g1, h1, 1.0f);
    core_eval(trapezoid, &g2, h2, -2.5f);
    core_eval(trapezoid, &g0, h0, 0.0f);
    hmax = max_abs(h1, 64);
    for (k = 0; k < 64; k++) {
        assert_close(h2[k], -2.5 * (double)h1[k], 2.5 * 16.0 * EPS * hmax, 0.0);
        assert_true(h0[k] == 0.0f);
    }
    /* value and gradient do not depend on the Hessian request */
    assert_true(g1.vol == g2.vol && g1.vol == g0.vol);
    core_eval(trapezoid, &g0, NULL, 7.0f);
    assert_true(memcmp(g0.grad, g1.grad, sizeof g0.grad) == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_appendix_b_closed_form),
        cmocka_unit_test(test_trapezoid_values),
        cmocka_unit_test(test_rigid_invariance),
        cmocka_unit_test(test_reflection_flips_sine),
        cmocka_unit_test(test_degenerate_edge),
        cmocka_unit_test(test_derivatives_appendix_b),
        cmocka_unit_test(test_derivatives_trapezoid),
        cmocka_unit_test(test_derivatives_random),
        cmocka_unit_test(test_hscale),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
