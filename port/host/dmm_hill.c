/*
 * dmm_hill.c - Hill-type parameters on the DMM side: the toe law's
 * tendon, OpenSim's default Millard2012 curves, and the isometric
 * equilibrium of a model (dmm_hill.h).
 */
#include "dmm_hill.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dmm_capacity.h"
#include "dmm_cli.h"

/* ------------------------------------------------------------ toe law */

#define HILL_K 3.0 /* SPEC.md section 3 */

/* (e^k - 1) / (k e^k): N / (E A et) at the toe's end. */
static double hill_toe_end(void)
{
    return expm1(HILL_K) / (HILL_K * exp(HILL_K));
}

double dmm_hill_toe(double eps, double et)
{
    if (eps <= 0.0) {
        return 0.0;
    }
    if (eps <= et) {
        return et * expm1(HILL_K * eps / et) / (HILL_K * exp(HILL_K));
    }
    return et * hill_toe_end() + (eps - et);
}

double dmm_hill_toe_strain_at(double n, double et)
{
    double nt = et * hill_toe_end();
    if (n <= 0.0) {
        return 0.0;
    }
    if (n <= nt) {
        return et / HILL_K * log1p(n * HILL_K * exp(HILL_K) / et);
    }
    return et + (n - nt);
}

double dmm_hill_toe_strain(double e0)
{
    return e0 / (1.0 + 2.0 * hill_toe_end());
}

double dmm_hill_tendon_ea(double f0, double e0)
{
    return f0 / dmm_hill_toe(e0, dmm_hill_toe_strain(e0));
}

/* ----------------------------------------------------- quintic Bezier */

/* A curve of quintic Bezier corners (OpenSim's SmoothSegmentedFunction):
 * segment k has control points x[k][0..5], y[k][0..5]; outside the first
 * and last points, the line of the end slope. */
#define HILL_MAX_SEG 5
typedef struct {
    int n;
    double x[HILL_MAX_SEG][6], y[HILL_MAX_SEG][6];
    double slope0, slope1;
} hill_curve;

/* SegmentedQuinticBezierToolkit::calcQuinticBezierCornerControlPoints:
 * from (x0, y0) with slope dydx0 to (x1, y1) with slope dydx1, the two
 * middle points pulled towards the tangents' intersection by curviness c. */
static void hill_corner(hill_curve *cv, double x0, double y0, double dydx0, double x1,
                        double y1, double dydx1, double c)
{
    double xc, yc, x0m, y0m, x1m, y1m;
    int k = cv->n++;
    if (fabs(dydx0 - dydx1) > sqrt(2.220446049250313e-16)) {
        xc = (y1 - y0 - x1 * dydx1 + x0 * dydx0) / (dydx0 - dydx1);
    } else {
        xc = 0.5 * (x1 + x0);
    }
    yc = (xc - x1) * dydx1 + y1;
    x0m = x0 + c * (xc - x0);
    y0m = y0 + c * (yc - y0);
    x1m = x1 + c * (xc - x1);
    y1m = y1 + c * (yc - y1);
    cv->x[k][0] = x0;
    cv->x[k][1] = cv->x[k][2] = x0m;
    cv->x[k][3] = cv->x[k][4] = x1m;
    cv->x[k][5] = x1;
    cv->y[k][0] = y0;
    cv->y[k][1] = cv->y[k][2] = y0m;
    cv->y[k][3] = cv->y[k][4] = y1m;
    cv->y[k][5] = y1;
}

static double hill_bezier(const double *p, double u)
{
    static const double binom[6] = {1, 5, 10, 10, 5, 1};
    double v = 0.0, w = 1.0 - u;
    int i;
    for (i = 0; i < 6; i++) {
        v += binom[i] * pow(w, 5 - i) * pow(u, i) * p[i];
    }
    return v;
}

static double hill_curve_at(const hill_curve *cv, double x)
{
    const double *px, *py;
    double lo = 0.0, hi = 1.0;
    int k, it;
    if (x <= cv->x[0][0]) {
        return cv->y[0][0] + cv->slope0 * (x - cv->x[0][0]);
    }
    if (x >= cv->x[cv->n - 1][5]) {
        return cv->y[cv->n - 1][5] + cv->slope1 * (x - cv->x[cv->n - 1][5]);
    }
    for (k = 0; k + 1 < cv->n && x > cv->x[k][5]; k++) {
    }
    px = cv->x[k];
    py = cv->y[k];
    for (it = 0; it < 100; it++) { /* x(u) increases on a corner */
        double mid = 0.5 * (lo + hi);
        if (hill_bezier(px, mid) < x) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return hill_bezier(py, 0.5 * (lo + hi));
}

/* SmoothSegmentedFunctionFactory::scaleCurviness */
static double hill_curviness(double c)
{
    return 0.1 + 0.8 * c;
}

/* createFiberActiveForceLengthCurve(x0, x1, 1, x3, ylow, dydx, 1). */
static const hill_curve *hill_fl_curve(void)
{
    static hill_curve cv;
    static int made;
    if (!made) {
        const double x0 = 0.47 - 0.0259, x1 = 0.73, x2 = 1.0, x3 = 1.8123;
        const double ylow = 0.1, dydx = 0.8616, c = hill_curviness(1.0);
        double xd = 0.05 * x2, xs = x2 - xd;
        double y1 = 1.0 - dydx * (xs - x1), dydx01 = 1.25 * y1 / (x1 - x0);
        double x01 = x0 + 0.5 * (x1 - x0), y01 = 0.5 * y1;
        double x1s = x1 + 0.5 * (xs - x1), y1s = y1 + 0.5 * (1.0 - y1);
        double x23 = (x2 + xd) + 0.5 * (x3 - (x2 + xd)), y23 = 0.5;
        double dydx23 = -1.0 / ((x3 - xd) - (x2 + xd));
        memset(&cv, 0, sizeof cv);
        hill_corner(&cv, x0, ylow, 0.0, x01, y01, dydx01, c);
        hill_corner(&cv, x01, y01, dydx01, x1s, y1s, dydx, c);
        hill_corner(&cv, x1s, y1s, dydx, x2, 1.0, 0.0, c);
        hill_corner(&cv, x2, 1.0, 0.0, x23, y23, dydx23, c);
        hill_corner(&cv, x23, y23, dydx23, x3, ylow, 0.0, c);
        made = 1;
    }
    return &cv;
}

/* createFiberForceVelocityCurve(1.4, 0, 0.25, 5, 0, 0.15, 0.6, 0.9). */
static const hill_curve *hill_fv_curve(void)
{
    static hill_curve cv;
    static int made;
    if (!made) {
        const double fmax = 1.4, dc = 0.0, dnc = 0.25, diso = 5.0, de = 0.0, dne = 0.15;
        double cc = hill_curviness(0.6), ce = hill_curviness(0.9);
        double ync = 0.5 * dnc * 0.1 + 0.5 * dc * 0.1;     /* at -0.9 */
        double yne = fmax - 0.5 * dne * 0.1 - 0.5 * de * 0.1; /* at +0.9 */
        memset(&cv, 0, sizeof cv);
        hill_corner(&cv, -1.0, 0.0, dc, -0.9, ync, dnc, cc);
        hill_corner(&cv, -0.9, ync, dnc, 0.0, 1.0, diso, cc);
        hill_corner(&cv, 0.0, 1.0, diso, 0.9, yne, dne, ce);
        hill_corner(&cv, 0.9, yne, dne, 1.0, fmax, de, ce);
        cv.slope0 = dc;
        cv.slope1 = de;
        made = 1;
    }
    return &cv;
}

double dmm_hill_millard_fl(double norm_length)
{
    return hill_curve_at(hill_fl_curve(), norm_length);
}

double dmm_hill_millard_fv(double norm_velocity)
{
    return hill_curve_at(hill_fv_curve(), norm_velocity);
}

double dmm_hill_dmm_fl(double lambda)
{
    double f = -6.25 * lambda * lambda + 12.5 * lambda - 5.25;
    return f > 0.0 ? f : 0.0;
}

double dmm_hill_dmm_fp(double lambda)
{
    double f;
    if (lambda > 1.72) { /* the tangent at 1.72 */
        double f1 = 3.289e-6 * exp(9.037 * 1.72);
        f = f1 - 0.02766 + 9.037 * f1 * (lambda - 1.72);
    } else {
        f = 3.289e-6 * exp(9.037 * lambda) - 0.02766;
    }
    return f > 0.0 ? f : 0.0;
}

double dmm_hill_dmm_fv(double r)
{
    if (r <= -1.0) {
        return 0.0;
    }
    if (r <= 0.0) {
        return (1.0 + r) / (1.0 - 4.0 * r);
    }
    if (r <= 1.0) {
        return 2.0 - (1.0 - r) / (1.0 + 4.0 * r);
    }
    return 2.0;
}

/* ----------------------------------------------- the isometric check */

static float hill_state[DMM_MAX_STATE_LEN];
static float hill_work[DMM_MAX_WORK_LEN];
static uint16_t hill_index[DMM_MAX_INDEX_LEN];

static void hill_read_state(const dmm_model *m, const dmm_instance *s, dmm_hill_state *o)
{
    const dmm_outputs *out = &s->out;
    uint32_t b, p, nf = 0;
    memset(o, 0, sizeof *o);
    o->force = (double)out->muscle_force;
    o->lambda = (double)out->fibre_length_norm;
    o->tendon_strain = (double)out->tendon_strain;
    o->constraint = (double)out->constraint;
    o->lambda_min = HUGE_VAL;
    o->lambda_max = -HUGE_VAL;
    for (b = 0; b < m->n_bars; b++) {
        double l = (double)out->bar_length[b], l0 = (double)m->bar[b].len0;
        if (m->bar[b].type == (uint8_t)DMM_BAR_FIBRE) {
            double lam = (double)out->bar_length_norm[b];
            o->lambda_min = fmin(o->lambda_min, lam);
            o->lambda_max = fmax(o->lambda_max, lam);
            nf++;
        } else if (m->bar[b].type == (uint8_t)DMM_BAR_SHEATH) {
            o->sheath_strain = fmax(o->sheath_strain, (l - l0) / l0);
        }
    }
    if (nf == 0) {
        o->lambda_min = o->lambda_max = 0.0;
    }
    for (p = 0; p < m->n_panels; p++) {
        o->alpha += (double)out->panel_alpha[p] / (double)m->n_panels;
    }
}

int dmm_hill_equilibrium(const dmm_input *in, double act, const double *drive, int parts,
                         dmm_hill_state *out, char *why, size_t cap)
{
    static dmm_instance inst;
    static float d[DMM_MAX_DOFS];
    dmm_storage mem = DMM_STORAGE(hill_state, hill_work, hill_index);
    dmm_settings cfg = in->p.cfg;
    dmm_inputs x;
    uint32_t k, n = in->model.n_driven;
    int j;
    cfg.integrator = (uint8_t)DMM_STATIC;
    cfg.iterations = 0u; /* to convergence */
    cfg.dt = 1.0e6f;     /* activation dynamics land on the excitation */
    if (dmm_init(&inst, &in->model, &cfg, &mem) != DMM_OK) {
        snprintf(why, cap, "the core refuses the model");
        return -1;
    }
    memset(&x, 0, sizeof x);
    x.drive = n > 0 ? d : NULL;
    for (j = 1; j <= parts; j++) {
        double w = (double)j / (double)parts;
        x.excitation = (float)(act * w);
        for (k = 0; k < n; k++) {
            d[k] = (float)(drive[k] * w);
        }
        if (dmm_step_inputs(&inst, &x) != DMM_OK) {
            snprintf(why, cap, "static step %d of %d (activation %.3g): %s", j, parts,
                     act * w, dmm_cli_outcome_name(inst.info.outcome));
            return -1;
        }
    }
    hill_read_state(&in->model, &inst, out);
    return 0;
}
