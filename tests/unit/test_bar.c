/*
 * test_bar.c - one bar: kinematics (SPEC.md 2), axial force (3) and the
 * 2x2 tangent block of dmm_bar_tangent.
 *
 * The reference is a double-precision re-implementation of SPEC.md 2-3
 * written here; the tangent is checked against central differences of
 * that reference (double, step 1e-5 mm: truncation ~1e-10, rounding
 * ~1e-11 relative, i.e. exact for float purposes) and, separately,
 * against central differences of the core's own float force, with the
 * truncation/rounding budget of those differences worked out per case.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "dmm_bar.h"
#include "dmm_test.h"

#define EPS ((double)FLT_EPSILON)
#define PI 3.14159265358979323846

/* Wilson theta = 1.4, dt = 0.025: dv/du of the trial velocity. */
static const double c_v_wilson = 3.0 / (1.4 * 0.025);

static const float xi0[2] = {2.0f, 1.0f};
static const float xj0[2] = {12.686f, 4.288f};

/* ------------------------------------------------------ test fixtures */

/* A bar from xi0 to xj0 (nodes 0 -> 1) built by hand: a sheath (E = 600,
 * D = 0.1, h = 14.2) or a fibre (D = 14.2, sigma_max = 0.4) whose
 * optimum length is len0 / lam0, vmax = 8 / s. */
static dmm_bar make_bar(uint8_t type, double lam0)
{
    dmm_bar b;
    double dx = (double)xj0[0] - (double)xi0[0];
    double dy = (double)xj0[1] - (double)xi0[1];
    double len0 = sqrt(dx * dx + dy * dy);
    memset(&b, 0, sizeof b);
    b.node[0] = 0;
    b.node[1] = 1;
    b.unk[0] = b.unk[1] = b.unk[2] = b.unk[3] = DMM_FIXED;
    b.type = type;
    b.d0[0] = xj0[0] - xi0[0];
    b.d0[1] = xj0[1] - xi0[1];
    b.len0 = (float)len0;
    if (type == DMM_BAR_FIBRE) {
        double lopt = len0 / lam0;
        b.stiff = (float)(0.4 * 0.25 * PI * 14.2 * 14.2);
        b.inv_lopt = (float)(1.0 / lopt);
        b.inv_vmax = (float)(1.0 / (8.0 * lopt));
    } else {
        b.stiff = (float)(600.0 * 0.1 * 14.2 / len0);
    }
    return b;
}

typedef struct {
    double n[2], len, rate, force, f[2]; /* f = N n */
} ref_state;

/* SPEC.md 2-3 for bar b with node DOFs u = (uix, uiy, ujx, ujy), v alike. */
static void ref_bar(const dmm_bar *b, dmm_force_length fl, const double u[4],
                    const double v[4], double act, int use_fv, ref_state *s)
{
    double dx = (double)b->d0[0] + u[2] - u[0];
    double dy = (double)b->d0[1] + u[3] - u[1];
    s->len = sqrt(dx * dx + dy * dy);
    if (b->type == DMM_BAR_TENDON && (double)b->d0[0] * dx + (double)b->d0[1] * dy <= 0.0) {
        s->len = -s->len; /* ends passed each other: a signed length (docs/model.md) */
    }
    s->n[0] = dx / s->len;
    s->n[1] = dy / s->len;
    s->rate = s->n[0] * (v[2] - v[0]) + s->n[1] * (v[3] - v[1]);
    if (b->type == DMM_BAR_FIBRE) {
        double l = s->len * (double)b->inv_lopt;
        double fv = use_fv ? dmm_test_ref_fv(s->rate * (double)b->inv_vmax) : 1.0;
        s->force = (double)b->stiff *
                   (act * dmm_test_ref_fl(fl, l) * fv + dmm_test_ref_fp(l));
    } else {
        s->force = (double)b->stiff * (s->len - (double)b->len0);
    }
    s->f[0] = s->force * s->n[0];
    s->f[1] = s->force * s->n[1];
}

/* ------------------------------------------------------------ helpers */

typedef struct {
    float u[4], v[4];
} bar_dofs;

static void to_double(const float *x, double *y, int n)
{
    int k;
    for (k = 0; k < n; k++) y[k] = (double)x[k];
}

static void eval_ok(const dmm_bar *b, dmm_force_length fl, const bar_dofs *q,
                    float act, int use_fv, dmm_bar_state *s)
{
    assert_int_equal(dmm_bar_eval(b, fl, q->u, q->v, act, use_fv, s), 0);
}

/* Float rounding bound of the core's force: N is a few operations on
 * values of size |N|, plus the length (rounded at eps (|d0| + |du|)) and
 * the rate (rounded at 2 eps |dv|) fed through dN/dl and dN/drate. */
static double force_tol(const dmm_bar_state *s, const bar_dofs *q,
                        const dmm_bar *b)
{
    double du = fabs((double)q->u[2] - (double)q->u[0]) +
                fabs((double)q->u[3] - (double)q->u[1]);
    double dv = fabs((double)q->v[2] - (double)q->v[0]) +
                fabs((double)q->v[3] - (double)q->v[1]);
    double stiff = (double)b->stiff;
    double len = (double)b->len0 + du;
    return 8.0 * EPS * (fabs((double)s->force) + stiff) +
           4.0 * EPS * (fabs((double)s->k_len) * len +
                        fabs((double)s->k_rate) * dv);
}

/* ------------------------------------------------------- kinematics */

static void test_length_direction_rate(void **state)
{
    dmm_bar b = make_bar(DMM_BAR_SHEATH, 1.0);
    bar_dofs q = {{0.1f, -0.2f, 0.35f, 0.15f}, {5.0f, -12.0f, -8.0f, 15.0f}};
    double u[4], v[4];
    dmm_bar_state s = DMM_BAR_STATE_ZERO;
    ref_state r;
    (void)state;
    to_double(q.u, u, 4);
    to_double(q.v, v, 4);
    eval_ok(&b, DMM_FL_PARABOLA, &q, 0.0f, 0, &s);
    ref_bar(&b, DMM_FL_PARABOLA, u, v, 0.0, 0, &r);
    /* by hand: d = (10.936, 3.638), l = 11.525239 */
    assert_close(s.len, 11.525239, 1e-6, 0.0);
    /* length: rounding of d0 + (uj - ui) (1 ulp of 11) and of the sqrt */
    assert_close(s.len, r.len, 0.0, 4.0 * EPS);
    assert_close(s.n[0], r.n[0], 0.0, 4.0 * EPS);
    assert_close(s.n[1], r.n[1], 0.0, 8.0 * EPS);
    /* rate = n . (vj - vi), two products and a sum on values <= 27 */
    assert_close(s.rate, r.rate, 8.0 * EPS * 40.0, 0.0);
    assert_close(s.dv[0], -13.0, 0.0, 0.0);
    assert_close(s.dv[1], 27.0, 0.0, 0.0);
    /* sheath: N = E A / l0 (l - l0) */
    assert_close(s.force, r.force, force_tol(&s, &q, &b), 0.0);
    assert_close(s.k_len, b.stiff, 0.0, 0.0);
    assert_close(s.k_rate, 0.0, 0.0, 0.0);
}

/* Rigid motion (u = R X + t - X): zero elongation, so a sheath carries no
 * force and a fibre its at-rest force.  The elongation comes out at the
 * rounding of the displaced vector d0 + (uj - ui): a few eps times
 * |d0| + |u| (u is up to ~10 mm here). */
static void rigid_displacement(double ang, const double t[2], bar_dofs *q)
{
    int k;
    double c = cos(ang), sn = sin(ang);
    for (k = 0; k < 2; k++) {
        const float *x = k == 0 ? xi0 : xj0;
        double X = (double)x[0], Y = (double)x[1];
        q->u[2 * k] = (float)(c * X - sn * Y + t[0] - X);
        q->u[2 * k + 1] = (float)(sn * X + c * Y + t[1] - Y);
    }
}

static void test_rigid_motion_sheath(void **state)
{
    static const double ang[] = {0.0, 0.7, -2.1, 3.0};
    static const double t[2] = {3.7, -1.9};
    dmm_bar b = make_bar(DMM_BAR_SHEATH, 1.0);
    bar_dofs q = {{0}, {1.0f, 2.0f, 1.0f, 2.0f}};
    dmm_bar_state s = DMM_BAR_STATE_ZERO;
    size_t k;
    (void)state;
    for (k = 0; k < 4; k++) {
        double mag = (double)b.len0 + 2.0 * 25.0; /* |d0| + |ui| + |uj| */
        rigid_displacement(ang[k], t, &q);
        eval_ok(&b, DMM_FL_PARABOLA, &q, 0.0f, 0, &s);
        assert_close(s.len - b.len0, 0.0, 4.0 * EPS * mag, 0.0);
        assert_close(s.force, 0.0, 4.0 * EPS * mag * (double)b.stiff, 0.0);
        assert_close(s.rate, 0.0, 0.0, 0.0); /* translating velocity */
    }
}

static void test_rigid_motion_fibre(void **state)
{
    static const double ang[] = {0.0, 0.7, -2.1};
    static const double t[2] = {-4.2, 0.6};
    const double w = 3.0; /* rad/s: v = w x (x - 0), purely rotational */
    dmm_bar b = make_bar(DMM_BAR_FIBRE, 1.07);
    bar_dofs q;
    dmm_bar_state s = DMM_BAR_STATE_ZERO, s0 = DMM_BAR_STATE_ZERO;
    bar_dofs rest = {{0}, {0}};
    size_t k;
    int c;
    (void)state;
    eval_ok(&b, DMM_FL_PARABOLA, &rest, 0.7f, 1, &s0);
    for (k = 0; k < 3; k++) {
        double mag = (double)b.len0 + 2.0 * 25.0;
        rigid_displacement(ang[k], t, &q);
        for (c = 0; c < 2; c++) { /* current x = X + u */
            double x = (double)(c ? xj0 : xi0)[0] + (double)q.u[2 * c];
            double y = (double)(c ? xj0 : xi0)[1] + (double)q.u[2 * c + 1];
            q.v[2 * c] = (float)(-w * y);
            q.v[2 * c + 1] = (float)(w * x);
        }
        eval_ok(&b, DMM_FL_PARABOLA, &q, 0.7f, 1, &s);
        /* rotation rate is perpendicular to the bar: rate ~ eps |dv| */
        assert_close(s.rate, 0.0, 8.0 * EPS * w * mag, 0.0);
        assert_close(s.force, s0.force,
                     4.0 * EPS * mag * fabs((double)s.k_len) +
                         fabs((double)s.k_rate) * 8.0 * EPS * w * mag +
                         force_tol(&s0, &rest, &b),
                     0.0);
    }
}

/* Fibre force against SPEC.md 3 in double, both f_L variants, f_V on and
 * off, shortening and lengthening. */
static void check_fibre_force(dmm_force_length fl, double lam0, int use_fv,
                              const bar_dofs *q)
{
    dmm_bar b = make_bar(DMM_BAR_FIBRE, lam0);
    double u[4], v[4];
    dmm_bar_state s = DMM_BAR_STATE_ZERO;
    ref_state r;
    to_double(q->u, u, 4);
    to_double(q->v, v, 4);
    eval_ok(&b, fl, q, 0.7f, use_fv, &s);
    ref_bar(&b, fl, u, v, (double)0.7f, use_fv, &r);
    assert_close(s.force, r.force, force_tol(&s, q, &b), 0.0);
}

static void test_fibre_force_spec(void **state)
{
    bar_dofs lengthen = {{0.1f, -0.2f, 0.35f, 0.15f}, {5.0f, -12.0f, -8.0f, 15.0f}};
    bar_dofs shorten = {{0.1f, -0.2f, -0.3f, 0.05f}, {5.0f, -12.0f, -21.0f, 3.0f}};
    int fv;
    (void)state;
    for (fv = 0; fv < 2; fv++) {
        check_fibre_force(DMM_FL_PARABOLA, 1.0, fv, &lengthen);
        check_fibre_force(DMM_FL_PARABOLA, 1.1, fv, &shorten);
        check_fibre_force(DMM_FL_PIECEWISE, 0.9, fv, &lengthen); /* [0.8,0.94) */
        check_fibre_force(DMM_FL_PIECEWISE, 1.2, fv, &shorten);  /* [1.06,1.72) */
        check_fibre_force(DMM_FL_PARABOLA, 1.8, fv, &lengthen);  /* passive only */
    }
}

static void test_collapsed_bar(void **state)
{
    dmm_bar b = make_bar(DMM_BAR_SHEATH, 1.0);
    bar_dofs q = {{0.0f, 0.0f, 0.0f, 0.0f}, {0}};
    dmm_bar_state s = DMM_BAR_STATE_ZERO;
    (void)state;
    q.u[2] = -b.d0[0];
    q.u[3] = -b.d0[1];
    assert_int_equal(dmm_bar_eval(&b, DMM_FL_PARABOLA, q.u, q.v, 0.0f, 0, &s), 1);
    /* a NaN or Inf is told apart from a collapse */
    q.u[2] = NAN;
    assert_int_equal(dmm_bar_eval(&b, DMM_FL_PARABOLA, q.u, q.v, 0.0f, 0, &s), 2);
    q.u[2] = INFINITY;
    assert_int_equal(dmm_bar_eval(&b, DMM_FL_PARABOLA, q.u, q.v, 0.0f, 0, &s), 2);
}

/* A tendon whose ends have passed each other (the insertion jumped past
 * the junction) has gone through zero length: its length is signed and
 * its direction stays the reference's.  Read unsigned, the bar was half
 * its length in compression the other way round, and a tension-only
 * tendon pulled the insertion with its whole stiffness.  A sheath, turned
 * as far, is a sheath turned round (its panel tells a collapse). */
static void test_flipped_tendon(void **state)
{
    dmm_bar b = make_bar(DMM_BAR_TENDON, 1.0);
    bar_dofs q = {{0.0f, 0.0f, 0.0f, 0.0f}, {0}};
    double u[4], v[4];
    dmm_bar_state s = DMM_BAR_STATE_ZERO;
    ref_state r;
    double l0 = (double)b.len0, n0x = (double)b.d0[0] / l0, n0y = (double)b.d0[1] / l0;
    (void)state;
    q.u[2] = -1.5f * b.d0[0]; /* the end node now half a length behind the start */
    q.u[3] = -1.5f * b.d0[1];
    q.v[2] = -3.0f;
    to_double(q.u, u, 4);
    to_double(q.v, v, 4);
    ref_bar(&b, DMM_FL_PARABOLA, u, v, 0.0, 0, &r);
    eval_ok(&b, DMM_FL_PARABOLA, &q, 0.0f, 0, &s);
    assert_close(s.len, -0.5 * l0, 4.0 * EPS * l0, 0.0);
    assert_close(s.n[0], n0x, 4.0 * EPS, 0.0);
    assert_close(s.n[1], n0y, 4.0 * EPS, 0.0);
    assert_close(s.rate, r.rate, 8.0 * EPS * 3.0, 0.0);
    /* linear: the compression that continues through zero length, e = -1.5 l0 */
    assert_close(s.force, -1.5 * (double)b.stiff * l0, force_tol(&s, &q, &b), 0.0);
    assert_close(s.force, r.force, force_tol(&s, &q, &b), 0.0);
    /* tension only: slack, no force and no stiffness */
    b.law = (uint8_t)DMM_LAW_TOE;
    b.toe = 0.02f * b.len0;
    eval_ok(&b, DMM_FL_PARABOLA, &q, 0.0f, 0, &s);
    assert_true(s.force == 0.0f && s.k_len == 0.0f);
    b.type = DMM_BAR_SHEATH;
    eval_ok(&b, DMM_FL_PARABOLA, &q, 0.0f, 0, &s);
    assert_close(s.len, 0.5 * l0, 4.0 * EPS * l0, 0.0);
}

/* ------------------------------------------------------------ tangent */

typedef struct {
    dmm_bar b;
    dmm_force_length fl;
    bar_dofs q;
    float act;
    int use_fv;
    double c_v;
} tangent_case;

/* N n of the double reference with u_j[c] moved by h, v_j[c] by c_v h. */
static void ref_f_moved(const tangent_case *t, int c, double h, double f[2])
{
    double u[4], v[4];
    ref_state r;
    to_double(t->q.u, u, 4);
    to_double(t->q.v, v, 4);
    u[2 + c] += h;
    v[2 + c] += t->c_v * h;
    ref_bar(&t->b, t->fl, u, v, (double)t->act, t->use_fv, &r);
    f[0] = r.f[0];
    f[1] = r.f[1];
}

/* The same with the core's float force. */
static void core_f_moved(const tangent_case *t, int c, double h, double f[2],
                         double *step)
{
    bar_dofs q = t->q;
    dmm_bar_state s = DMM_BAR_STATE_ZERO;
    float up = (float)((double)q.u[2 + c] + h);
    q.v[2 + c] = (float)((double)q.v[2 + c] + t->c_v * ((double)up - (double)q.u[2 + c]));
    *step = (double)up - (double)q.u[2 + c];
    q.u[2 + c] = up;
    assert_int_equal(dmm_bar_eval(&t->b, t->fl, q.u, q.v, t->act, t->use_fv, &s), 0);
    f[0] = (double)s.force * (double)s.n[0];
    f[1] = (double)s.force * (double)s.n[1];
}

static void core_tangent(const tangent_case *t, float kb[4], dmm_bar_state *s)
{
    assert_int_equal(dmm_bar_eval(&t->b, t->fl, t->q.u, t->q.v, t->act,
                                  t->use_fv, s), 0);
    dmm_bar_tangent(s, (float)t->c_v, kb);
}

/* Rounding bound of kb: each entry is a sum of k_len n n', (N/l)(I - n n')
 * and k_rate n w' with w = (I - n n') dv / l + c_v n, each term a handful
 * of float operations (margin 2 on 8 eps). */
static double tangent_scale(const dmm_bar_state *s, double c_v)
{
    double dv = fabs((double)s->dv[0]) + fabs((double)s->dv[1]);
    double len = fabs((double)s->len); /* signed when the bar has flipped */
    return fabs((double)s->k_len) + 2.0 * fabs((double)s->force) / len +
           fabs((double)s->k_rate) * (dv / len + c_v);
}

static void check_tangent_exact(const tangent_case *t)
{
    const double h = 1e-5;
    float kb[4];
    dmm_bar_state s = DMM_BAR_STATE_ZERO;
    double fp[2], fm[2];
    int r, c;
    core_tangent(t, kb, &s);
    for (c = 0; c < 2; c++) {
        ref_f_moved(t, c, h, fp);
        ref_f_moved(t, c, -h, fm);
        for (r = 0; r < 2; r++) {
            double fd = (fp[r] - fm[r]) / (2.0 * h);
            /* kb's rounding, plus the core's inputs (k_len, k_rate, N)
             * which carry force_tol-sized errors of their own */
            double tol = 16.0 * EPS * tangent_scale(&s, t->c_v) +
                         force_tol(&s, &t->q, &t->b) / fabs((double)s.len);
            assert_close(kb[2 * r + c], fd, tol, 0.0);
        }
    }
}

/* Central differences of the core's float N n, step h = 1e-2 mm.
 * Rounding: each value is off by <= force_tol (+ |N| eps for the
 * product with n), so the difference by that / h.  Truncation: h^2/6
 * |f'''|, with f''' measured on the double reference by the five-point
 * third difference (step 2e-2).  The sum, doubled, is the tolerance. */
static void check_tangent_float_fd(const tangent_case *t)
{
    const double h = 1e-2, h3 = 2e-2;
    float kb[4];
    dmm_bar_state s = DMM_BAR_STATE_ZERO;
    double fp[2], fm[2], r1[2], r2[2], r3[2], r4[2], sp, sm;
    int r, c;
    core_tangent(t, kb, &s);
    for (c = 0; c < 2; c++) {
        core_f_moved(t, c, h, fp, &sp);
        core_f_moved(t, c, -h, fm, &sm);
        ref_f_moved(t, c, 2.0 * h3, r1);
        ref_f_moved(t, c, h3, r2);
        ref_f_moved(t, c, -h3, r3);
        ref_f_moved(t, c, -2.0 * h3, r4);
        for (r = 0; r < 2; r++) {
            double fd = (fp[r] - fm[r]) / (sp - sm);
            double m3 = fabs(r1[r] - 2.0 * r2[r] + 2.0 * r3[r] - r4[r]) /
                        (2.0 * h3 * h3 * h3);
            double vb = force_tol(&s, &t->q, &t->b) + EPS * fabs((double)s.force);
            double tol = 2.0 * (2.0 * vb / (sp - sm) + h * h * m3 / 6.0);
            assert_close(kb[2 * r + c], fd, tol, 0.0);
        }
    }
}

static tangent_case make_case(uint8_t type, dmm_force_length fl, double lam0,
                              int use_fv, double c_v)
{
    tangent_case t;
    bar_dofs q = {{0.1f, -0.2f, 0.35f, 0.15f}, {5.0f, -12.0f, -8.0f, 15.0f}};
    t.b = make_bar(type, lam0);
    t.fl = fl;
    t.q = q;
    t.act = 0.7f;
    t.use_fv = use_fv;
    t.c_v = c_v;
    return t;
}

static void check_tangent(const tangent_case *t)
{
    check_tangent_exact(t);
    check_tangent_float_fd(t);
}

static void test_tangent_sheath(void **state)
{
    tangent_case t = make_case(DMM_BAR_SHEATH, DMM_FL_PARABOLA, 1.0, 0, c_v_wilson);
    (void)state;
    check_tangent(&t);
    t.q.u[2] = -0.4f; /* in compression: N < 0, geometric term negative */
    check_tangent(&t);
    t.b.type = DMM_BAR_TENDON; /* through zero length: a signed length */
    t.q.u[2] = -1.4f * t.b.d0[0];
    t.q.u[3] = -1.4f * t.b.d0[1] + 0.3f;
    check_tangent(&t);
}

static void test_tangent_fibre_no_fv(void **state)
{
    tangent_case t = make_case(DMM_BAR_FIBRE, DMM_FL_PARABOLA, 1.05, 0, c_v_wilson);
    (void)state;
    check_tangent(&t);
    t.fl = DMM_FL_PIECEWISE;
    t.b = make_bar(DMM_BAR_FIBRE, 1.15);
    check_tangent(&t);
}

static void test_tangent_fibre_fv(void **state)
{
    tangent_case t = make_case(DMM_BAR_FIBRE, DMM_FL_PARABOLA, 1.05, 1, c_v_wilson);
    (void)state;
    check_tangent(&t); /* lengthening, r ~ +0.2 */
    t.q.v[2] = -30.0f;
    t.q.v[3] = -2.0f;
    check_tangent(&t); /* shortening, r ~ -0.3 */
    t.fl = DMM_FL_PIECEWISE;
    t.b = make_bar(DMM_BAR_FIBRE, 0.88);
    check_tangent(&t);
    t.c_v = 1.0 / 0.025; /* velocity mode */
    check_tangent(&t);
    t.c_v = 0.0; /* velocities held fixed: only the rotation of n acts */
    check_tangent(&t);
}

/* The rate term makes kb unsymmetric: k_rate n ((I - n n') dv / l)' is
 * not symmetric when the relative velocity has a transverse part. */
static void test_tangent_unsymmetric_with_fv(void **state)
{
    tangent_case t = make_case(DMM_BAR_FIBRE, DMM_FL_PARABOLA, 1.05, 1, c_v_wilson);
    float kb[4];
    dmm_bar_state s = DMM_BAR_STATE_ZERO;
    (void)state;
    core_tangent(&t, kb, &s);
    assert_true(fabs((double)kb[1] - (double)kb[2]) >
                0.01 * tangent_scale(&s, t.c_v));
    t.use_fv = 0;
    core_tangent(&t, kb, &s);
    assert_close(kb[1], kb[2], 8.0 * EPS * tangent_scale(&s, t.c_v), 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_length_direction_rate),
        cmocka_unit_test(test_rigid_motion_sheath),
        cmocka_unit_test(test_rigid_motion_fibre),
        cmocka_unit_test(test_fibre_force_spec),
        cmocka_unit_test(test_collapsed_bar),
        cmocka_unit_test(test_flipped_tendon),
        cmocka_unit_test(test_tangent_sheath),
        cmocka_unit_test(test_tangent_fibre_no_fv),
        cmocka_unit_test(test_tangent_fibre_fv),
        cmocka_unit_test(test_tangent_unsymmetric_with_fv),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
