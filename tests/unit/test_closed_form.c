/*
 * test_closed_form.c - whole steps of the core against problems solved
 * independently in double here:
 *   (a) a fibre in series with a tendon, static equilibrium: the scalar
 *       equation N_fibre(l) = N_tendon(L - l) of SPEC.md 3, bisection;
 *   (b) a linear mass-spring (one tendon, lumped mass at its free end,
 *       constant load) under Wilson-theta and Newmark: the exact
 *       recurrence of each scheme (SPEC.md 6) for m u'' + k u = F;
 *   (c) the same spring without mass in static and velocity mode, and
 *       the fibre-tendon series in velocity mode (one scalar equation per
 *       step, with f_V of the rate (u - u_n) / dt).
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "dmm_test.h"

#define EPS ((double)FLT_EPSILON)
#define PI 3.14159265358979323846

static dmm_test_fixture fx;


/* ------------------------------------------- (a) fibre and tendon */

/* Nodes 0 (0,0) and 2 (40,0) fixed, node 1 (20,0) free in x only; fibre
 * 0-1 (D = 5: sigma_max A = 0.4 pi 6.25 = 7.854 N), tendon 1-2 (D 0.1,
 * h 1: E A / l0 = 1200 * 0.1 / 20 = 6 N/mm).  L_m0 = 40 = L_opt, so the
 * fibre's optimum length is its own 20 mm. */
#define LF 20.0
#define LT 20.0
#define SIGMA_A (0.4 * 0.25 * PI * 25.0)
#define K_T (1200.0 * 0.1 / LT)

static void build_series(int fl, float density)
{
    static const float xy[6] = {0.0f, 0.0f, 20.0f, 0.0f, 40.0f, 0.0f};
    static const uint8_t fixed[6] = {1, 1, 0, 1, 1, 1};
    static const dmm_desc_bar bars[2] = {{{0, 1}, 1, 5.0f, 5.0f},
                                         {{1, 2}, 3, 0.1f, 1.0f}};
    dmm_desc d = dmm_desc_default();
    memset(&d, 0, sizeof d);
    d.n_nodes = 3;
    d.n_bars = 2;
    d.xy = xy;
    d.fixed = fixed;
    d.bar = bars;
    d.mat = dmm_material_default();
    d.mat.force_length = (uint8_t)fl;
    d.mat.density = density;
    assert_int_equal(dmm_build(&d, &fx.store, &fx.model, NULL), DMM_BUILD_OK);
}

/* Fibre force at displacement u of node 1 and fibre rate (mm/s). */
static double series_fibre(int fl, double act, double u, double rate, int use_fv)
{
    double lam = (LF + u) / LF;
    double fv = use_fv ? dmm_test_ref_fv(rate / (8.0 * LF)) : 1.0;
    return SIGMA_A * (act * dmm_test_ref_fl(fl, lam) * fv + dmm_test_ref_fp(lam));
}

/* g(u) = fibre force - tendon force: increasing in u on the ascending
 * limb (and with f_V), one root in (-0.4 LF, 0]; bisection to 1e-13. */
static double series_root(int fl, double act, double u_prev, double dt, int use_fv)
{
    double lo = -0.4 * LF, hi = 0.0;
    int k;
    for (k = 0; k < 200; k++) {
        double mid = 0.5 * (lo + hi);
        double rate = use_fv ? (mid - u_prev) / dt : 0.0;
        double g = series_fibre(fl, act, mid, rate, use_fv) - K_T * (-mid);
        if (g > 0.0) hi = mid;
        else lo = mid;
    }
    return 0.5 * (lo + hi);
}

/* d(fibre - tendon)/du at u by a double central difference. */
static double series_slope(int fl, double act, double u, double u_prev, double dt,
                           int use_fv)
{
    const double h = 1e-6;
    double gp = series_fibre(fl, act, u + h, use_fv ? (u + h - u_prev) / dt : 0.0, use_fv) + K_T * (u + h);
    double gm = series_fibre(fl, act, u - h, use_fv ? (u - h - u_prev) / dt : 0.0, use_fv) + K_T * (u - h);
    return (gp - gm) / (2.0 * h);
}

/* The core stops at |R| <= tol_r, which leaves |u - u*| <= tol_r / g'
 * (g' >= K_T = 6 N/mm); its float residual is itself uncertain by the
 * rounding of the two forces (8 eps (sigma A + K_T LT)), and node 1's
 * coordinate by half an ulp of 20. */
static double series_tol(double slope)
{
    return (2.0 * (double)fx.inst.tol_r + 8.0 * EPS * (SIGMA_A + K_T * LT)) / slope +
           0.5 * EPS * LF;
}

static void check_static_series(int fl)
{
    static const double acts[] = {0.25, 0.5, 0.75, 1.0, 0.4};
    dmm_settings cfg = dmm_settings_default(0.01f);
    size_t k;
    cfg.integrator = DMM_STATIC;
    build_series(fl, 1.0e-9f);
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    for (k = 0; k < sizeof acts / sizeof acts[0]; k++) {
        double a = (double)(float)acts[k];
        double u = series_root(fl, a, 0.0, 1.0, 0);
        double slope = series_slope(fl, a, u, 0.0, 1.0, 0);
        double n = K_T * (-u);
        double ftol = series_tol(slope) * slope; /* the same in force */
        assert_int_equal(dmm_step(&fx.inst, (float)acts[k]), DMM_OK);
        print_message("a = %.2f: u = %.7f mm (core %.7f), N = %.6f N\n", a, u,
                      (double)fx.inst.u[2], n);
        assert_close(fx.inst.u[2], u, series_tol(slope), 0.0);
        assert_close(fx.inst.out.bar_force[0], n, ftol, 0.0);
        assert_close(fx.inst.out.bar_force[1], n, ftol, 0.0);
        assert_close(fx.inst.out.muscle_force, n, ftol, 0.0);
        assert_close(fx.inst.out.muscle_length, 1.0, 0.0, 0.0); /* ends fixed */
    }
}

static void test_series_static_parabola(void **state)
{
    (void)state;
    check_static_series(DMM_FL_PARABOLA);
}

static void test_series_static_piecewise(void **state)
{
    (void)state;
    check_static_series(DMM_FL_PIECEWISE);
}

/* Hand check of the reference: a = 1, parabola, u = -1.26076 mm: at
 * lambda = 0.936962, f_L = 0.975164 and f_P = -0.012015 (the passive law
 * is slightly negative below the optimum), 7.854 * 0.963149 = 7.56455 N
 * = 6 N/mm * 1.26076 mm. */
static void test_series_reference_by_hand(void **state)
{
    double u = series_root(DMM_FL_PARABOLA, 1.0, 0.0, 1.0, 0);
    double lam = 1.0 + u / LF;
    (void)state;
    assert_close(u, -1.26076, 1e-5, 0.0);
    assert_close(-K_T * u, 7.56455, 1e-5, 0.0);
    assert_close(SIGMA_A * (-6.25 * lam * lam + 12.5 * lam - 5.25 + dmm_test_ref_fp(lam)),
                 -K_T * u, 1e-9, 0.0);
}

/* Velocity mode: each step solves g(u) = 0 with the fibre's rate
 * (u - u_n) / dt in f_V; the activation ramps to 1 in 10 steps and is
 * held, so the fibre shortens at a finite speed instead of jumping.  An
 * error in u_n enters the next step through the rate only, damped by
 * c / (c + k) < 1, so the per-step bound series_tol accumulates at most
 * linearly. */
static void check_velocity_series(int fl)
{
    const double dt = 0.01;
    dmm_settings cfg = dmm_settings_default((float)dt);
    double u_ref = 0.0, u_core_prev = 0.0;
    int k;
    cfg.integrator = DMM_VELOCITY;
    build_series(fl, 1.0e-9f);
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    for (k = 1; k <= 30; k++) {
        float act = k >= 10 ? 1.0f : (float)k / 10.0f;
        double u_prev = u_ref, slope;
        u_ref = series_root(fl, (double)act, u_prev, dt, 1);
        slope = series_slope(fl, (double)act, u_ref, u_prev, dt, 1);
        assert_int_equal(dmm_step(&fx.inst, act), DMM_OK);
        assert_close(fx.inst.u[2], u_ref, (double)k * series_tol(slope), 0.0);
        /* SPEC.md 6: v = (u - u_t) / dt */
        assert_close(fx.inst.v[2], ((double)fx.inst.u[2] - u_core_prev) / dt,
                     4.0 * EPS * LF / dt, 1e-6);
        u_core_prev = (double)fx.inst.u[2];
    }
    /* slower than the static jump: after 10 steps of ramp not there yet */
    assert_true(u_ref > series_root(fl, 1.0, 0.0, 1.0, 0) - 1e-9);
}

static void test_series_velocity_parabola(void **state)
{
    (void)state;
    check_velocity_series(DMM_FL_PARABOLA);
}

static void test_series_velocity_piecewise(void **state)
{
    (void)state;
    check_velocity_series(DMM_FL_PIECEWISE);
}

/* ------------------------------------------- (b) mass and spring */

/* Node 0 (0,0) fixed, node 1 (L0, 0) free in x; one tendon, A = 0.1
 * mm^2, k = E A / L0 = 120 N/mm; load F = 6 N on node 1 x, so the
 * static displacement is 0.05 mm; the density puts the period at 20 dt:
 * m = k (T / 2 pi)^2 = rho A L0 / 2 (SPEC.md 5: half the bar's mass). */
#define L0 1.0
#define SPR_K (1200.0 * 0.1 / L0)
#define SPR_F 6.0
#define SPR_DT 1e-3
#define SPR_STEPS 100

static double spring_mass(void)
{
    double w = 2.0 * PI / (20.0 * SPR_DT);
    return SPR_K / (w * w);
}

static void build_spring(float density)
{
    static const float xy[4] = {0.0f, 0.0f, (float)L0, 0.0f};
    static const uint8_t fixed[4] = {1, 1, 0, 1};
    static const float force[4] = {0.0f, 0.0f, (float)SPR_F, 0.0f};
    static const dmm_desc_bar bars[1] = {{{0, 1}, 3, 0.1f, 1.0f}};
    dmm_desc d = dmm_desc_default();
    memset(&d, 0, sizeof d);
    d.n_nodes = 2;
    d.n_bars = 1;
    d.xy = xy;
    d.fixed = fixed;
    d.force = force;
    d.bar = bars;
    d.mat = dmm_material_default();
    d.mat.density = density;
    assert_int_equal(dmm_build(&d, &fx.store, &fx.model, NULL), DMM_BUILD_OK);
}

typedef struct {
    double u, v, a;
} sdof;

/* One Wilson-theta step of m u'' + k u = F (SPEC.md 6, F constant). */
static sdof wilson_step(sdof s, double m, double th)
{
    double h = th * SPR_DT;
    double ut = (SPR_F + m * (6.0 / (h * h) * s.u + 6.0 / h * s.v + 2.0 * s.a)) /
                (6.0 * m / (h * h) + SPR_K);
    double at = 6.0 / (h * h) * (ut - s.u) - 6.0 / h * s.v - 2.0 * s.a;
    sdof n;
    n.a = s.a + (at - s.a) / th;
    n.u = s.u + SPR_DT * s.v + SPR_DT * SPR_DT / 6.0 * (n.a + 2.0 * s.a);
    n.v = s.v + SPR_DT / 2.0 * (n.a + s.a);
    return n;
}

/* One Newmark step (SPEC.md 6). */
static sdof newmark_step(sdof s, double m, double b, double g)
{
    double dt = SPR_DT;
    double c = 1.0 / (b * dt * dt);
    sdof n;
    n.u = (SPR_F + m * (c * s.u + s.v / (b * dt) + (0.5 / b - 1.0) * s.a)) / (m * c + SPR_K);
    n.a = c * (n.u - s.u) - s.v / (b * dt) - (0.5 / b - 1.0) * s.a;
    n.v = s.v + dt * ((1.0 - g) * s.a + g * n.a);
    return n;
}

/* Energy of the free vibration about the static point F / k. */
static double spring_energy(double m, double u, double v)
{
    double x = u - SPR_F / SPR_K;
    return 0.5 * m * v * v + 0.5 * SPR_K * x * x;
}

/* Float error per step: the rounding of the solve point (node at L0 + u,
 * an ulp of L0 through k / (k + m c_a) <= 1) and of the updates of u, v dt
 * and a dt^2 (a few eps of each); an error is carried on undamped
 * (Newmark) or damped (Wilson), so after n steps at most n times it. */
static double spring_tol(int n, double umax, double vmax, double amax)
{
    return (double)(n + 1) * 4.0 * EPS *
           (L0 + umax + SPR_DT * vmax + SPR_DT * SPR_DT * amax);
}

typedef struct {
    double u[SPR_STEPS + 1], v[SPR_STEPS + 1];
} spring_run;

static void run_spring(uint8_t integ, spring_run *core, spring_run *ref)
{
    dmm_settings cfg = dmm_settings_default((float)SPR_DT);
    double m = spring_mass();
    sdof s = {0.0, 0.0, 0.0};
    double umax = 2.0 * SPR_F / SPR_K, vmax = umax * 2.0 * PI / (20.0 * SPR_DT);
    double amax = vmax * 2.0 * PI / (20.0 * SPR_DT);
    int k;
    cfg.integrator = integ;
    cfg.iterations = 2; /* linear: one update is exact, the second idles */
    build_spring((float)(2.0 * m / (0.1 * L0)));
    assert_close(fx.model.mass[1], m, 0.0, 4.0 * EPS);
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    core->u[0] = ref->u[0] = core->v[0] = ref->v[0] = 0.0;
    for (k = 1; k <= SPR_STEPS; k++) {
        s = integ == DMM_WILSON ? wilson_step(s, m, (double)cfg.theta)
                                : newmark_step(s, m, (double)cfg.beta, (double)cfg.gamma);
        assert_int_equal(dmm_step(&fx.inst, 0.0f), DMM_OK);
        ref->u[k] = s.u;
        ref->v[k] = s.v;
        core->u[k] = (double)fx.inst.u[2];
        core->v[k] = (double)fx.inst.v[2];
        assert_close(core->u[k], s.u, spring_tol(k, umax, vmax, amax), 0.0);
        assert_close(core->v[k], s.v, spring_tol(k, umax, vmax, amax) * 2.0 * PI / (20.0 * SPR_DT) * 2.0, 0.0);
        assert_close(fx.inst.a[2], s.a, spring_tol(k, umax, vmax, amax) * amax / umax * 2.0, 0.0);
    }
}

/* Amplitude of the free vibration about F / k from its energy,
 * sqrt(2 E / k), at the end of periods 1.. of 20 steps. */
static void period_amplitudes(const spring_run *r, double *amp, int periods)
{
    double m = spring_mass();
    int p;
    for (p = 0; p < periods; p++) {
        int k = 20 * (p + 1);
        amp[p] = sqrt(2.0 * spring_energy(m, r->u[k], r->v[k]) / SPR_K);
    }
}

static spring_run core_run, ref_run;

static void test_spring_newmark(void **state)
{
    double m = spring_mass(), e1, e1r;
    int k;
    (void)state;
    run_spring(DMM_NEWMARK, &core_run, &ref_run);
    /* the trapezoidal rule keeps the quadratic energy of a linear system
     * from the first step on (the initial a = 0 is not in equilibrium) */
    {
        double amp[SPR_STEPS / 20];
        period_amplitudes(&core_run, amp, SPR_STEPS / 20);
        print_message("newmark, T = 20 dt: amplitude after each period (mm):"
                      " %.6f %.6f %.6f %.6f %.6f\n",
                      amp[0], amp[1], amp[2], amp[3], amp[4]);
    }
    e1 = spring_energy(m, core_run.u[1], core_run.v[1]);
    e1r = spring_energy(m, ref_run.u[1], ref_run.v[1]);
    for (k = 2; k <= SPR_STEPS; k++) {
        double tol = spring_tol(k, 0.1, 0.0, 0.0) / (SPR_F / SPR_K);
        assert_close(spring_energy(m, ref_run.u[k], ref_run.v[k]), e1r, 0.0, 1e-12);
        assert_close(spring_energy(m, core_run.u[k], core_run.v[k]), e1, 0.0, 4.0 * tol);
    }
}

/* Wilson theta = 1.4 dissipates: the amplitude falls every period (by
 * about 1.6 % at dt = T / 20), each fall far beyond the float error of
 * the amplitude (u and v / omega each within spring_tol: 2 spring_tol),
 * while Newmark's stays (test_spring_newmark).  Within a period the
 * discrete energy of Wilson's scheme is not monotone, so periods are
 * compared at the same phase. */
static void test_spring_wilson_damps(void **state)
{
    double amp[SPR_STEPS / 20], vmax = 2.0 * SPR_F / SPR_K * 2.0 * PI / (20.0 * SPR_DT);
    int p;
    (void)state;
    run_spring(DMM_WILSON, &core_run, &ref_run);
    period_amplitudes(&core_run, amp, SPR_STEPS / 20);
    print_message("wilson theta 1.4, T = 20 dt: amplitude after each period (mm):"
                  " %.6f %.6f %.6f %.6f %.6f\n",
                  amp[0], amp[1], amp[2], amp[3], amp[4]);
    for (p = 1; p < SPR_STEPS / 20; p++) {
        double err = 2.0 * spring_tol(20 * (p + 1), 0.1, vmax, vmax * vmax / 0.1);
        assert_true(amp[p] < amp[p - 1] - 2.0 * err);
    }
    assert_true(amp[4] < 0.97 * amp[0]);
}

/* ------------------------------------------ (c) spring without mass */

static void test_spring_static_and_velocity(void **state)
{
    dmm_settings cfg = dmm_settings_default((float)SPR_DT);
    const double us = SPR_F / SPR_K;
    const double tol = 4.0 * EPS * (L0 + us);
    int k;
    (void)state;
    build_spring(0.0f);
    cfg.integrator = DMM_STATIC;
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    assert_int_equal(dmm_step(&fx.inst, 0.0f), DMM_OK);
    assert_close(fx.inst.u[2], us, tol, 0.0); /* at once at F / k */
    assert_close(fx.inst.v[2], 0.0, 0.0, 0.0);
    cfg.integrator = DMM_VELOCITY;
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    for (k = 1; k <= 3; k++) {
        assert_int_equal(dmm_step(&fx.inst, 0.0f), DMM_OK);
        /* a tendon has no rate term: k u = F every step; v = du / dt */
        assert_close(fx.inst.u[2], us, tol, 0.0);
        assert_close(fx.inst.v[2], k == 1 ? us / SPR_DT : 0.0, 2.0 * tol / SPR_DT, 0.0);
        assert_close(fx.inst.a[2], 0.0, 0.0, 0.0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_series_reference_by_hand),
        cmocka_unit_test(test_series_static_parabola),
        cmocka_unit_test(test_series_static_piecewise),
        cmocka_unit_test(test_series_velocity_parabola),
        cmocka_unit_test(test_series_velocity_piecewise),
        cmocka_unit_test(test_spring_newmark),
        cmocka_unit_test(test_spring_wilson_damps),
        cmocka_unit_test(test_spring_static_and_velocity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
