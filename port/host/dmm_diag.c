/*
 * dmm_diag.c - naming the item behind a model the core refuses although
 * every input was in range: the conditions of dmm_model_check, item by
 * item, and the pinnation angle of each panel.
 */
#include "dmm_diag.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int dmm_diag_pos(float x)
{
    return x > 0.0f && isfinite(x);
}

/* "e_sheath = 1e38 (PARAMS.DAT:3)", or "e_sheath = 600 (default)". */
static void dmm_diag_key(const dmm_input *in, dmm_key k, double value, char *buf,
                         size_t cap)
{
    const dmm_param_src *src = &in->p.src[k];
    if (!in->p.given[k]) {
        snprintf(buf, cap, "%s = %g (default)", dmm_key_name[k], value);
    } else if (src->line == 0u) {
        snprintf(buf, cap, "%s = %g (%s)", dmm_key_name[k], value, src->path);
    } else {
        snprintf(buf, cap, "%s = %g (%s:%u)", dmm_key_name[k], value, src->path,
                 (unsigned)src->line);
    }
}

/* A bar whose length, stiffness or fibre constants are not finite. */
static int dmm_diag_bar(const dmm_input *in, uint32_t k, dmm_err *e)
{
    const dmm_bar *b = &in->model.bar[k];
    const dmm_desc_bar *d = &in->bar[k];
    const dmm_material *m = &in->p.mat;
    const char *path = in->connect_path;
    uint32_t line = in->bar_line[k];
    char key[DMM_TEXT_PATH + 64];
    if (!dmm_diag_pos(b->len0)) {
        dmm_err_set(e, path, line,
                    "bar %u: its length is not finite in single precision (the coordinates "
                    "of nodes %u and %u in %s are too large)",
                    (unsigned)k + 1u, b->node[0] + 1u, b->node[1] + 1u, in->nodes_path);
    } else if (!(b->stiff >= 0.0f && isfinite(b->stiff)) && b->type == (uint8_t)DMM_BAR_FIBRE) {
        dmm_diag_key(in, DMM_KEY_SIGMA_MAX, (double)m->sigma_max, key, sizeof key);
        dmm_err_set(e, path, line,
                    "bar %u: its largest fibre force sigma_max pi D^2 / 4 is not finite in "
                    "single precision (%s, diameter %g mm): too large",
                    (unsigned)k + 1u, key, (double)d->diameter);
    } else if (!(b->stiff >= 0.0f && isfinite(b->stiff))) {
        int sheath = b->type == (uint8_t)DMM_BAR_SHEATH;
        dmm_diag_key(in, sheath ? DMM_KEY_E_SHEATH : DMM_KEY_E_TENDON,
                     (double)(sheath ? m->e_sheath : m->e_tendon), key, sizeof key);
        dmm_err_set(e, path, line,
                    "bar %u: its axial stiffness E D h / L is not finite in single precision "
                    "(%s, diameter %g mm, depth %g mm, length %g mm): too large",
                    (unsigned)k + 1u, key, (double)d->diameter, (double)d->depth,
                    (double)b->len0);
    } else if (b->type == (uint8_t)DMM_BAR_FIBRE &&
               (!dmm_diag_pos(b->inv_lopt) || !dmm_diag_pos(b->inv_vmax))) {
        dmm_diag_key(in, DMM_KEY_VMAX, (double)m->vmax, key, sizeof key);
        dmm_err_set(e, path, line,
                    "bar %u: 1 / l_opt and 1 / (vmax l_opt) are not finite in single "
                    "precision (length %g mm, lambda0 %g, %s)",
                    (unsigned)k + 1u, (double)b->len0, (double)in->model.lambda0, key);
    } else {
        return 0;
    }
    return -1;
}

/* A node whose mass (density times half the volume of each bar at it) or
 * a panel whose volume is not finite. */
static int dmm_diag_node_panel(const dmm_input *in, dmm_err *e)
{
    const dmm_model *m = &in->model;
    char key[DMM_TEXT_PATH + 64];
    uint32_t k;
    for (k = 0; k < m->n_nodes; k++) {
        if (!(m->mass[k] >= 0.0f && isfinite(m->mass[k]))) {
            dmm_diag_key(in, DMM_KEY_DENSITY, (double)in->p.mat.density, key, sizeof key);
            dmm_err_set(e, in->nodes_path, in->node_line[k],
                        "node %u: its mass (density times half the volume of each bar at "
                        "it) is not finite in single precision (%s): too large",
                        (unsigned)k + 1u, key);
            return -1;
        }
    }
    for (k = 0; k < m->n_panels; k++) {
        if (!dmm_diag_pos(m->panel[k].vol0)) {
            dmm_err_set(e, in->panel_path, in->panel_line[k],
                        "panel %u: its volume is not finite in single precision (its "
                        "coordinates or depths are too large)",
                        (unsigned)k + 1u);
            return -1;
        }
    }
    return 0;
}

int dmm_diag_model(const dmm_input *in, dmm_err *e)
{
    uint32_t k;
    if (dmm_model_check(&in->model) == DMM_OK) {
        return 0;
    }
    for (k = 0; k < in->model.n_bars; k++) {
        if (dmm_diag_bar(in, k, e) != 0) {
            return -1;
        }
    }
    if (dmm_diag_node_panel(in, e) == 0) {
        dmm_err_set(e, in->dir, 0,
                    "the built model fails the core's check (dmm_model_check): a derived "
                    "constant is not finite in single precision");
    }
    return -1;
}

/* The mean sine of panel k's pinnation at the reference configuration,
 * as core/dmm_panel.h defines it: (s1^ + s2^) x (f1^ + f2^) / 4. */
static double dmm_diag_sine(const dmm_input *in, uint32_t k)
{
    static const int from[4] = {0, 1, 0, 2}, to[4] = {2, 3, 1, 3}; /* s1 s2 f1 f2 */
    double u[4][2];
    int c;
    for (c = 0; c < 4; c++) {
        uint32_t a = in->panel[k].node[from[c]], b = in->panel[k].node[to[c]];
        double dx = (double)in->xy[2 * b] - (double)in->xy[2 * a];
        double dy = (double)in->xy[2 * b + 1] - (double)in->xy[2 * a + 1];
        double len = sqrt(dx * dx + dy * dy);
        u[c][0] = len > 0.0 ? dx / len : 0.0;
        u[c][1] = len > 0.0 ? dy / len : 0.0;
    }
    return ((u[0][0] + u[1][0]) * (u[2][1] + u[3][1]) -
            (u[0][1] + u[1][1]) * (u[2][0] + u[3][0])) / 4.0;
}

void dmm_diag_initial(const dmm_input *in, const char *outcome, dmm_err *e)
{
    double worst = -1.0;
    uint32_t k, at = 0;
    for (k = 0; k < in->n_panels; k++) {
        double s = fabs(dmm_diag_sine(in, k));
        if (s > worst) {
            worst = s;
            at = k;
        }
    }
    if (in->n_panels == 0u) {
        dmm_err_set(e, in->connect_path, 0,
                    "the reference configuration cannot be evaluated (%s): a bar collapses "
                    "there",
                    outcome);
        return;
    }
    /* the core refuses a mean sine of 0.99999 and more (core/dmm_assemble.h) */
    dmm_err_set(e, in->panel_path, in->panel_line[at],
                "panel %u: the reference configuration cannot be evaluated (%s): its "
                "pinnation angle is %.3f degrees%s",
                (unsigned)at + 1u, outcome, asin(worst > 1.0 ? 1.0 : worst) * 180.0 / 3.14159265358979,
                worst >= 0.99999 ? "; the core needs it below 89.74 (a mean sine below 0.99999)"
                                 : ", the nearest to 90 of the panels (check their nodes)");
}

/* ------------------------------------------------ the mechanism, in double */

/* a[i n + j] += v for unknowns i, j (DMM_FIXED: nothing). */
static void dmm_diag_add(double *a, uint32_t n, int16_t i, int16_t j, double v)
{
    if (i >= 0 && j >= 0) {
        a[(uint32_t)i * n + (uint32_t)j] += v;
    }
}

/* The rigidity matrix of core/dmm_assemble.c (dmm_asm_rigidity) at the
 * reference, in double: each bar a spring of c = E A / l0 (sigma_max A /
 * l_opt for a fibre) along its direction, each panel's constraint
 * gradient as a row and a column. */
static void dmm_diag_rigidity(const dmm_model *m, double *a, uint32_t n)
{
    uint32_t k;
    int r, c;
    for (k = 0; k < m->n_bars; k++) {
        const dmm_bar *b = &m->bar[k];
        double len = hypot((double)b->d0[0], (double)b->d0[1]);
        const double d[2] = {(double)b->d0[0] / len, (double)b->d0[1] / len};
        double st = b->type == (uint8_t)DMM_BAR_FIBRE ? (double)b->stiff * (double)b->inv_lopt
                                                      : (double)b->stiff;
        for (r = 0; r < 4; r++) {
            for (c = 0; c < 4; c++) {
                double v = st * d[r & 1] * d[c & 1];
                dmm_diag_add(a, n, b->unk[r], b->unk[c], (r < 2) == (c < 2) ? v : -v);
            }
        }
    }
    for (k = 0; k < m->n_panels; k++) {
        const dmm_panel *p = &m->panel[k];
        float grad[8];
        if (dmm_panel_reference_gradient(m, k, grad) != 0) {
            continue; /* told apart by the float probe (collapsed) */
        }
        /* the gradient rounded to float moves a mechanism's zero pivot by
           the square of its relative rounding, 1e-14: far below the
           tolerance */
        for (r = 0; r < 8; r++) {
            dmm_diag_add(a, n, p->lam, p->unk[r], (double)grad[r]);
            dmm_diag_add(a, n, p->unk[r], p->lam, (double)grad[r]);
        }
    }
}

int dmm_diag_mechanism(const dmm_model *m, int *failed_unknown)
{
    const uint32_t n = m->n_unknowns;
    double *a = calloc((size_t)n * n + n, sizeof *a), *s;
    uint32_t i, j, k;
    int bad = -1;
    if (a == NULL) {
        return -1;
    }
    s = a + (size_t)n * n;
    dmm_diag_rigidity(m, a, n);
    for (i = 0; i < n; i++) { /* symmetric scaling, as the float probe's */
        double big = 0.0;
        for (j = 0; j < n; j++) {
            big = fmax(big, fabs(a[i * n + j]));
        }
        s[i] = big > 0.0 ? 1.0 / sqrt(big) : 1.0;
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            a[i * n + j] *= s[i] * s[j];
        }
    }
    for (k = 0; k < n; k++) { /* LU with partial pivoting, to the first small pivot */
        uint32_t p = k;
        for (i = k + 1u; i < n; i++) {
            p = fabs(a[i * n + k]) > fabs(a[p * n + k]) ? i : p;
        }
        if (!(fabs(a[p * n + k]) > DMM_DIAG_PIVOT_TOL)) {
            bad = (int)k;
            break;
        }
        for (j = 0; j < n; j++) {
            double t = a[k * n + j];
            a[k * n + j] = a[p * n + j];
            a[p * n + j] = t;
        }
        for (i = k + 1u; i < n; i++) {
            double l = a[i * n + k] / a[k * n + k];
            for (j = k + 1u; j < n; j++) {
                a[i * n + j] -= l * a[k * n + j];
            }
        }
    }
    free(a);
    *failed_unknown = bad;
    return bad >= 0 ? 1 : 0;
}
