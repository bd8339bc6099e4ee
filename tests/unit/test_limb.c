/*
 * test_limb.c - the inputs of a muscle in a limb (SPEC.md sections 3, 6,
 * 6a) against independent double-precision solutions written here:
 *   (a) the toe law and the tension-only passive law against their
 *       formulas, with central differences of their slopes;
 *   (b) a tendon spring with its free end driven: the reaction is k u_d,
 *       and the driven DOF moves linearly within a step;
 *   (c) the same spring with mass under BDF2: the exact BDF2 recurrence
 *       (backward Euler first) of m u'' + k u = F, and its L-stability;
 *   (d) a load in time on the massless spring: u = F(t) / k, with the
 *       input at the solve point x(t) + tau s;
 *   (e) a toe-law tendon under a load: the scalar equation by bisection;
 *   (f) first-order activation dynamics: the closed form of SPEC.md 6a.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "dmm_inputs.h"
#include "dmm_reader.h"
#include "dmm_law.h"
#include "dmm_step.h"
#include "dmm_test.h"

#define EPS ((double)FLT_EPSILON)
#define PI 3.14159265358979323846

static dmm_test_fixture fx;

/* -------------------------------------------------------- (a) the laws */

/* SPEC.md 3, in double, in units of E A: the toe law at strain eps. */
static double ref_toe(double eps, double et)
{
    const double e3 = exp(3.0);
    if (eps <= 0.0) return 0.0;
    if (eps <= et) return et * (exp(3.0 * eps / et) - 1.0) / (3.0 * e3);
    return et * (e3 - 1.0) / (3.0 * e3) + (eps - et);
}

static void test_toe_law(void **state)
{
    const float l0 = 20.0f, et = 0.02f, toe = et * l0;
    static const float es[] = {-0.5f, -1e-3f, 0.0f, 1e-4f, 0.05f, 0.2f, 0.39f,
                               0.4f, 0.41f, 0.8f, 3.0f};
    size_t k;
    (void)state;
    for (k = 0; k < sizeof es / sizeof es[0]; k++) {
        float d;
        float f = dmm_law_toe(es[k], toe, &d);
        double ref = (double)l0 * ref_toe((double)es[k] / (double)l0, (double)et);
        /* f is N / stiff = N l0 / (E A): the formula times l0 */
        assert_close(f, ref, 1e-6, 8.0 * EPS);
        if (fabs((double)es[k] - (double)toe) > 1e-3 && fabs((double)es[k]) > 1e-3) {
            double h = 1e-4;
            double fd = (double)l0 *
                        (ref_toe(((double)es[k] + h) / (double)l0, (double)et) -
                         ref_toe(((double)es[k] - h) / (double)l0, (double)et)) /
                        (2.0 * h);
            assert_close(d, fd, 1e-5, 1e-4);
        }
    }
    /* continuous value and slope at the toe, and tension only */
    {
        float dl, dr;
        float fl = dmm_law_toe(toe * (1.0f - 1e-6f), toe, &dl);
        float fr = dmm_law_toe(toe * (1.0f + 1e-6f), toe, &dr);
        assert_close(fl, fr, 1e-6, 0.0);
        assert_close(dl, 1.0, 1e-5, 0.0);
        assert_close(dr, 1.0, 0.0, 0.0);
        assert_true(dmm_law_toe(-1.0f, toe, &dl) == 0.0f && dl == 0.0f);
        /* at the slack length: no force, the toe's slope 1 / e^3 */
        assert_true(dmm_law_toe(0.0f, toe, &dl) == 0.0f);
        assert_close(dl, exp(-3.0), 0.0, 2.0 * EPS);
    }
}

static void test_passive_tension_only(void **state)
{
    static const float ls[] = {0.5f, 0.9f, 0.99f, 1.0f, 1.01f, 1.2f, 1.72f, 2.0f};
    size_t k;
    (void)state;
    for (k = 0; k < sizeof ls / sizeof ls[0]; k++) {
        float d0, d1;
        float f0 = dmm_law_passive_of((uint8_t)DMM_PASSIVE_THESIS, ls[k], &d0);
        float f1 = dmm_law_passive_of((uint8_t)DMM_PASSIVE_TENSION_ONLY, ls[k], &d1);
        double ref = dmm_test_ref_fp((double)ls[k]);
        assert_close(f0, ref, 1e-6, 1e-5);
        if (ref > 0.0) {
            assert_true(f1 == f0 && d1 == d0);
        } else {
            assert_true(f1 == 0.0f && d1 == 0.0f); /* clipped, slope 0 */
        }
    }
}

/* ------------------------------------------------ the spring models */

/* Node 0 (0,0) fixed; node 1 (1, 0), y fixed, x free (loaded with F or
 * driven); one tendon, A = 0.1 mm^2, k = E A / L0 = 120 N/mm. */
#define SPR_K 120.0

static void build_spring(int driven, float density, uint8_t law, const float *force)
{
    static const float xy[4] = {0.0f, 0.0f, 1.0f, 0.0f};
    static uint8_t fixed[4];
    static const uint16_t drv[1] = {2}, load_dof[1] = {2};
    static const dmm_desc_bar bars[1] = {{{0, 1}, 3, 0.1f, 1.0f}};
    dmm_desc d = dmm_desc_default();
    fixed[0] = fixed[1] = fixed[3] = 1u;
    fixed[2] = (uint8_t)(driven != 0);
    d.n_nodes = 2;
    d.n_bars = 1;
    d.xy = xy;
    d.fixed = fixed;
    d.force = force;
    d.load_dof = force != NULL ? load_dof : NULL; /* FORCE.DAT's one line */
    d.n_loads = force != NULL ? 1u : 0u;
    d.bar = bars;
    d.driven = driven ? drv : NULL;
    d.n_driven = driven ? 1u : 0u;
    d.mat.density = density;
    d.mat.tendon_law = law;
    assert_int_equal(dmm_build(&d, &fx.store, &fx.model, NULL), DMM_BUILD_OK);
}

/* --------------------------------------------------- (b) a driven DOF */

/* Two such tendons in series, nodes (0,0) fixed, (1,0) free in x, (2,0)
 * driven in x: the reaction is (k / 2) u_d, the tendon strain u_d / 2. */
static void build_driven_pair(void)
{
    static const float xy[6] = {0.0f, 0.0f, 1.0f, 0.0f, 2.0f, 0.0f};
    static const uint8_t fixed[6] = {1, 1, 0, 1, 1, 1};
    static const uint16_t drv[1] = {4};
    static const dmm_desc_bar bars[2] = {{{0, 1}, 3, 0.1f, 1.0f}, {{1, 2}, 3, 0.1f, 1.0f}};
    dmm_desc d = dmm_desc_default();
    d.n_nodes = 3;
    d.n_bars = 2;
    d.xy = xy;
    d.fixed = fixed;
    d.bar = bars;
    d.driven = drv;
    d.n_driven = 1u;
    assert_int_equal(dmm_build(&d, &fx.store, &fx.model, NULL), DMM_BUILD_OK);
}

static void test_driven_reaction(void **state)
{
    dmm_settings cfg = dmm_settings_default(0.01f);
    int k;
    (void)state;
    cfg.integrator = DMM_VELOCITY;
    build_driven_pair();
    assert_int_equal(fx.model.n_driven, 1);
    assert_int_equal(fx.model.unk[4], DMM_FIXED);
    assert_int_equal(fx.model.tendon, 1); /* the one tendon at the insertion */
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    for (k = 1; k <= 20; k++) {
        float ud = k <= 10 ? 0.001f * (float)k : 0.01f;
        dmm_inputs in = {0.0f, &ud, NULL};
        assert_int_equal(dmm_step_inputs(&fx.inst, &in), DMM_OK);
        /* committed u_d(t + dt), v = slope (SPEC.md 6a) */
        assert_true(fx.inst.u[4] == ud);
        assert_close(fx.inst.v[4], k <= 10 ? 0.1 : 0.0, 1e-5, 1e-5);
        assert_close(fx.inst.u[2], 0.5 * (double)ud, 1e-7, 1e-5);
        assert_close(fx.inst.out.reaction[0], 0.5 * SPR_K * (double)ud, 1e-5, 1e-5);
        assert_close(fx.inst.out.tendon_force, 0.5 * SPR_K * (double)ud, 1e-5, 1e-5);
        assert_close(fx.inst.out.tendon_strain, 0.5 * (double)ud, 1e-7, 1e-4);
        /* no mass, no unknowns moving: the reaction is the muscle force */
        assert_true(fx.inst.out.reaction[0] == fx.inst.out.muscle_force);
    }
    /* a non-finite or absurd drive is refused before any arithmetic */
    {
        float bad = NAN, big = 1e7f;
        dmm_inputs in = {0.0f, &bad, NULL};
        assert_int_equal(dmm_step_inputs(&fx.inst, &in), DMM_ERR_ARGUMENT);
        in.drive = &big;
        assert_int_equal(dmm_step_inputs(&fx.inst, &in), DMM_ERR_ARGUMENT);
        assert_int_equal(fx.inst.info.steps, 20);
    }
}

/* The builder refuses a driven DOF that is loaded, listed twice or free. */
static void test_driven_refused(void **state)
{
    static const float xy[6] = {0.0f, 0.0f, 1.0f, 0.0f, 2.0f, 0.0f};
    static const uint8_t fixed[6] = {1, 1, 0, 1, 1, 1};
    static const float force[6] = {0.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f};
    static const uint16_t twice[2] = {4, 4}, free_dof[1] = {2}, ok[1] = {4};
    static const dmm_desc_bar bars[2] = {{{0, 1}, 3, 0.1f, 1.0f}, {{1, 2}, 3, 0.1f, 1.0f}};
    dmm_desc d = dmm_desc_default();
    (void)state;
    d.n_nodes = 3;
    d.n_bars = 2;
    d.xy = xy;
    d.fixed = fixed;
    d.bar = bars;
    d.driven = twice;
    d.n_driven = 2u;
    assert_int_equal(dmm_build(&d, &fx.store, &fx.model, NULL), DMM_BUILD_DRIVEN);
    d.driven = free_dof;
    d.n_driven = 1u;
    assert_int_equal(dmm_build(&d, &fx.store, &fx.model, NULL), DMM_BUILD_DRIVEN);
    d.driven = ok;
    d.force = force;
    assert_int_equal(dmm_build(&d, &fx.store, &fx.model, NULL), DMM_BUILD_DRIVEN_LOAD);
}

/* ---------------------------------------------------------- (c) BDF2 */

/* The mass makes the period 20 dt; F = 6 N, static point 0.05 mm. */
#define SPR_DT 1e-3
#define SPR_F 6.0

static double spring_mass(void)
{
    double w = 2.0 * PI / (20.0 * SPR_DT);
    return SPR_K / (w * w);
}

typedef struct {
    double u, v, up, vp;
} bdf2_state;

/* One BDF2 step of m u'' + k u = F: v = (3u - 4u_n + u_p)/(2dt) = c u + p,
 * a = (3v - 4v_n + v_p)/(2dt) = (3/(2dt)) (c u + p) + q; backward Euler
 * on the first step. */
static bdf2_state bdf2_step(bdf2_state s, double m, int first)
{
    double dt = SPR_DT, c, p, q, cu, u;
    bdf2_state n;
    if (first) {
        c = 1.0 / dt;
        p = -s.u / dt;
        cu = 1.0 / dt;
        q = -s.v / dt;
    } else {
        c = 1.5 / dt;
        p = (-4.0 * s.u + s.up) / (2.0 * dt);
        cu = 1.5 / dt;
        q = (-4.0 * s.v + s.vp) / (2.0 * dt);
    }
    /* m (cu (c u + p) + q) + k u = F */
    u = (SPR_F - m * (cu * p + q)) / (m * cu * c + SPR_K);
    n.u = u;
    n.v = c * u + p;
    n.up = s.u;
    n.vp = s.v;
    return n;
}

static void test_bdf2_spring(void **state)
{
    static const float force[4] = {0.0f, 0.0f, (float)SPR_F, 0.0f};
    dmm_settings cfg = dmm_settings_default((float)SPR_DT);
    double m = spring_mass(), amp_first = 0.0, amp_last = 0.0;
    bdf2_state s = {0.0, 0.0, 0.0, 0.0};
    int k;
    (void)state;
    cfg.integrator = DMM_BDF2;
    cfg.iterations = 2; /* linear: one update is exact */
    build_spring(0, (float)(2.0 * m / 0.1), (uint8_t)DMM_LAW_LINEAR, force);
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    for (k = 1; k <= 200; k++) {
        double amp;
        s = bdf2_step(s, m, k == 1);
        assert_int_equal(dmm_step(&fx.inst, 0.0f), DMM_OK);
        assert_close(fx.inst.u[2], s.u, (double)(k + 1) * 16.0 * EPS, 0.0);
        assert_close(fx.inst.v[2], s.v, (double)(k + 1) * 16.0 * EPS / SPR_DT, 0.0);
        amp = fabs(s.u - SPR_F / SPR_K);
        if (k > 10 && k <= 30) amp_first = fmax(amp_first, amp);
        if (k > 180) amp_last = fmax(amp_last, amp);
    }
    print_message("bdf2 spring: amplitude %.4g mm in period 1, %.4g mm in period 10\n",
                  amp_first, amp_last);
    /* L-stable: the oscillation about F / k decays (numerical damping) */
    assert_true(amp_last < 0.8 * amp_first);
    assert_close(fx.inst.u[2], SPR_F / SPR_K, 0.2 * amp_first, 0.0);
}

/* ------------------------------------------------- (d) a load in time */

static void test_load_in_time(void **state)
{
    static const float force[4] = {0.0f, 0.0f, 1.0f, 0.0f};
    dmm_settings cfg = dmm_settings_default(0.01f);
    int k;
    (void)state;
    cfg.integrator = DMM_STATIC;
    build_spring(0, 0.0f, (uint8_t)DMM_LAW_LINEAR, force);
    assert_int_equal(fx.model.n_loads, 1);
    assert_int_equal(fx.model.load[0].dof, 2);
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    for (k = 1; k <= 10; k++) {
        float f = 3.0f * (float)k; /* replaces the constant 1 N */
        dmm_inputs in = {0.0f, NULL, &f};
        assert_int_equal(dmm_step_inputs(&fx.inst, &in), DMM_OK);
        assert_close(fx.inst.u[2], (double)f / SPR_K, 1e-7, 1e-5);
        assert_true(fx.inst.load[0] == f);
    }
    /* NULL holds the last load */
    assert_int_equal(dmm_step(&fx.inst, 0.0f), DMM_OK);
    assert_close(fx.inst.u[2], 30.0 / SPR_K, 1e-7, 1e-5);
}

/* Wilson evaluates the load at t + theta dt: x(t) + theta (x(t+dt) - x(t)). */
static void test_load_at_solve_point(void **state)
{
    static const float force[4] = {0.0f, 0.0f, 2.0f, 0.0f};
    dmm_settings cfg = dmm_settings_default(0.01f);
    float f = 5.0f;
    dmm_inputs in = {0.0f, NULL, &f};
    (void)state;
    build_spring(0, 1.0e-9f, (uint8_t)DMM_LAW_LINEAR, force);
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    (void)dmm_step_start(&fx.inst, &in, 0.0f);
    assert_close(fx.inst.fs[2], 2.0 + 1.4 * 3.0, 0.0, 2.0 * EPS);
}

/* --------------------------------------------- (e) a toe-law tendon */

static double toe_root(double f)
{
    double lo = 0.0, hi = 1.0;
    int k;
    for (k = 0; k < 200; k++) {
        double mid = 0.5 * (lo + hi);
        if (SPR_K * ref_toe(mid, 0.02) > f) hi = mid;
        else lo = mid;
    }
    return 0.5 * (lo + hi);
}

static void test_toe_tendon_static(void **state)
{
    static const float force[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    static const float loads[] = {0.01f, 0.1f, 0.5f, 1.0f, 3.0f, 10.0f};
    dmm_settings cfg = dmm_settings_default(0.01f);
    size_t k;
    (void)state;
    cfg.integrator = DMM_STATIC;
    build_spring(0, 0.0f, (uint8_t)DMM_LAW_TOE, force);
    assert_int_equal(fx.model.bar[0].law, DMM_LAW_TOE);
    assert_close(fx.model.bar[0].toe, 0.02, 0.0, 2.0 * EPS);
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    for (k = 0; k < sizeof loads / sizeof loads[0]; k++) {
        dmm_inputs in = {0.0f, NULL, &loads[k]};
        double u = toe_root((double)loads[k]);
        assert_int_equal(dmm_step_inputs(&fx.inst, &in), DMM_OK);
        /* |R| <= tol_r leaves u off by tol_r / slope (slope >= k x
           exp(3 u / toe) / e^3) */
        assert_close(fx.inst.u[2], u,
                     2.0 * (double)fx.inst.tol_r /
                             (SPR_K * exp(3.0 * fmin(u, 0.02) / 0.02) / exp(3.0)) +
                         1e-7,
                     0.0);
    }
}

/* ----------------------------------------- (f) activation dynamics */

static double ref_activation(double a, double e, double dt, double ta, double td)
{
    double f = 0.5 + 1.5 * a;
    double tau = e > a ? ta * f : td / f;
    return e + (a - e) * exp(-dt / tau);
}

static void test_activation_dynamics(void **state)
{
    dmm_settings cfg = dmm_settings_default(0.001f);
    dmm_desc d = dmm_desc_default();
    double a = 0.0;
    int k;
    (void)state;
    cfg.integrator = DMM_VELOCITY;
    dmm_test_appendix_b_desc(&d);
    d.mat.act_dynamics = (uint8_t)DMM_ACT_FIRST_ORDER;
    assert_int_equal(dmm_build(&d, &fx.store, &fx.model, NULL), DMM_BUILD_OK);
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    for (k = 1; k <= 200; k++) {
        float e = k <= 100 ? 1.0f : 0.0f;
        a = ref_activation(a, (double)e, 1e-3, 0.01, 0.04);
        assert_int_equal(dmm_step(&fx.inst, e), DMM_OK);
        assert_close(fx.inst.activation, a, 1e-6, 1e-5);
        assert_true(fx.inst.excitation == e);
        assert_true(fx.inst.activation >= 0.0f && fx.inst.activation <= 1.0f);
    }
    /* any dt keeps it in [0, 1]: one 10 s step lands on the excitation */
    fx.inst.cfg.dt = 10.0f;
    assert_close(dmm_inputs_activation(&fx.inst, 1.0f), 1.0, 1e-6, 0.0);
}

/* ------------------------------------ (g) starting in an equilibrium */

/* Appendix B started at a = 0.6 is in its static equilibrium: a static
 * run to 0.6 ends at the same state, and the first steps of every
 * integrator at a held 0.6 stay there (no transient from rest). */
static void test_reset_equilibrium(void **state)
{
    static const uint8_t integs[3] = {DMM_BDF2, DMM_WILSON, DMM_VELOCITY};
    dmm_settings cfg = dmm_settings_default(0.001f);
    dmm_inputs in = {0.6f, NULL, NULL};
    double f_static, u_static;
    int k, i;
    (void)state;
    dmm_test_appendix_b(&fx.store, &fx.model);
    cfg.integrator = DMM_STATIC;
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    for (k = 1; k <= 30; k++) {
        assert_int_equal(dmm_step(&fx.inst, 0.6f * (float)(k < 20 ? k : 20) / 20.0f), DMM_OK);
    }
    f_static = (double)fx.inst.out.muscle_force;
    u_static = (double)fx.inst.u[0];
    assert_true(f_static > 40.0);
    for (i = 0; i < 3; i++) {
        cfg.integrator = integs[i];
        cfg.iterations = 3;
        dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
        assert_int_equal(dmm_reset_equilibrium(&fx.inst, &in), DMM_OK);
        assert_true(fx.inst.t == 0.0f && fx.inst.info.steps == 0u);
        assert_true(fx.inst.activation == 0.6f && fx.inst.v[0] == 0.0f);
        assert_close(fx.inst.out.muscle_force, f_static, 0.0, 1e-5);
        assert_close(fx.inst.u[0], u_static, 1e-6, 1e-5);
        for (k = 1; k <= 50; k++) {
            assert_int_equal(dmm_step(&fx.inst, 0.6f), DMM_OK);
            assert_close(fx.inst.out.muscle_force, f_static, 0.0, 1e-4);
        }
    }
}

/* The driven pair started with its end driven to 0.02 mm. */
static void test_reset_equilibrium_driven(void **state)
{
    dmm_settings cfg = dmm_settings_default(0.001f);
    float ud = 0.02f;
    dmm_inputs in = {0.0f, &ud, NULL};
    (void)state;
    cfg.integrator = DMM_BDF2;
    cfg.iterations = 2;
    build_driven_pair();
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    assert_int_equal(dmm_reset_equilibrium(&fx.inst, &in), DMM_OK);
    assert_true(fx.inst.u[4] == ud && fx.inst.drive[0] == ud);
    assert_close(fx.inst.u[2], 0.01, 1e-7, 1e-5);
    assert_close(fx.inst.out.reaction[0], 0.5 * SPR_K * 0.02, 1e-5, 1e-5);
    assert_int_equal(dmm_step_inputs(&fx.inst, &in), DMM_OK);
    assert_close(fx.inst.v[2], 0.0, 1e-6, 0.0); /* held: no motion */
}

/* A Hill-built muscle whose toe-law tendon is at its slack length at rest
 * (examples/ankle/soleus): at a = 0 the rest state is the equilibrium,
 * every force 0, and the static Jacobian singular along the slack
 * tendon; the reset finds it (it did not: the converging solve's polish
 * failed as singular at a state already within tolerance), and an active
 * start too. */
static void test_reset_equilibrium_slack_tendon(void **state)
{
    static dmm_input hill;
    dmm_err e;
    dmm_inputs in = {0.0f, NULL, NULL};
    float drive = 0.0f;
    uint32_t k;
    (void)state;
    assert_int_equal(dmm_read_model("examples/ankle/soleus", NULL, 0, &hill, &e), 0);
    in.drive = hill.model.n_driven == 1u ? &drive : NULL;
    dmm_test_init(&fx.inst, &hill.model, &hill.p.cfg, &fx.mem);
    assert_int_equal(dmm_reset_equilibrium(&fx.inst, &in), DMM_OK);
    for (k = 0; k < 2u * hill.model.n_nodes; k++) {
        assert_true(fx.inst.u[k] == 0.0f);
    }
    assert_true(fx.inst.out.muscle_force == 0.0f);
    in.excitation = 0.5f;
    assert_int_equal(dmm_reset_equilibrium(&fx.inst, &in), DMM_OK);
    assert_true(isfinite(fx.inst.out.muscle_force));
}

/* Appendix B with its insertion free in x under a load of 0.9 of its
 * isometric force, started fully active (the benchmark's quick release
 * from a held activation): at a tenth of the activation the muscle
 * cannot hold that load, so the activation's path alone finds no
 * equilibrium; the reset then takes the load up with the activation
 * (core/dmm_step.c, dmm_equilibrium_from_rest).  The start is the
 * equilibrium: the muscle holds the load and stays where it is. */
static void test_reset_equilibrium_loaded(void **state)
{
    static uint8_t fixed[8];
    static float force[8];
    dmm_settings cfg = dmm_settings_default(0.001f);
    dmm_inputs in = {1.0f, NULL, NULL};
    dmm_desc d = dmm_desc_default();
    double f_iso, x0;
    int k;
    (void)state;
    dmm_test_appendix_b(&fx.store, &fx.model);
    cfg.integrator = DMM_BDF2;
    cfg.iterations = 2;
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    assert_int_equal(dmm_reset_equilibrium(&fx.inst, &in), DMM_OK);
    f_iso = (double)fx.inst.out.muscle_force;
    assert_true(f_iso > 40.0);
    dmm_test_appendix_b_desc(&d);
    memcpy(fixed, d.fixed, sizeof fixed);
    fixed[6] = 0; /* the insertion free in x */
    force[6] = (float)(0.9 * f_iso);
    d.fixed = fixed;
    d.force = force;
    assert_int_equal(dmm_build(&d, &fx.store, &fx.model, NULL), DMM_BUILD_OK);
    assert_int_equal(fx.model.n_loads, 1);
    dmm_test_init(&fx.inst, &fx.model, &cfg, &fx.mem);
    assert_int_equal(dmm_reset_equilibrium(&fx.inst, &in), DMM_OK);
    assert_true(fx.inst.activation == 1.0f && fx.inst.t == 0.0f);
    assert_close(fx.inst.out.muscle_force, 0.9 * f_iso, 0.0, 1e-4);
    x0 = (double)fx.inst.u[6];
    for (k = 1; k <= 50; k++) {
        assert_int_equal(dmm_step(&fx.inst, 1.0f), DMM_OK);
    }
    assert_close(fx.inst.u[6], x0, 1e-5, 1e-4);
    assert_close(fx.inst.out.muscle_force, 0.9 * f_iso, 0.0, 1e-4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_toe_law),
        cmocka_unit_test(test_passive_tension_only),
        cmocka_unit_test(test_driven_reaction),
        cmocka_unit_test(test_driven_refused),
        cmocka_unit_test(test_bdf2_spring),
        cmocka_unit_test(test_load_in_time),
        cmocka_unit_test(test_load_at_solve_point),
        cmocka_unit_test(test_toe_tendon_static),
        cmocka_unit_test(test_activation_dynamics),
        cmocka_unit_test(test_reset_equilibrium),
        cmocka_unit_test(test_reset_equilibrium_driven),
        cmocka_unit_test(test_reset_equilibrium_slack_tendon),
        cmocka_unit_test(test_reset_equilibrium_loaded),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
