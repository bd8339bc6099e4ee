/*
 * dmm_test.c - shared helpers of the CMocka suites.
 */
#include "dmm_test.h"

#include "dmm_assemble.h"
#include "dmm_step.h"

#include <math.h>
#include <string.h>

int dmm_test_close(double actual, double expected, double abs_tol,
                   double rel_tol)
{
    if (!isfinite(actual) || !isfinite(expected)) {
        return 0;
    }
    return fabs(actual - expected) <= abs_tol + rel_tol * fabs(expected);
}

void dmm_test_assert_close(double actual, double expected, double abs_tol,
                           double rel_tol, const char *expr, const char *file,
                           int line)
{
    if (!dmm_test_close(actual, expected, abs_tol, rel_tol)) {
        print_error("%s = %.9g, expected %.9g (abs tol %.3g, rel tol %.3g, "
                    "|diff| %.3g)\n",
                    expr, actual, expected, abs_tol, rel_tol,
                    fabs(actual - expected));
        _fail(file, line);
    }
}

void dmm_test_appendix_b_desc(dmm_desc *d)
{
    static const float xy[8] = {0.0f, 0.0f, 10.686f, 3.288f,
                                19.728f, -3.288f, 30.414f, 0.0f};
    static const uint8_t fixed[8] = {1, 1, 0, 0, 0, 0, 1, 1};
    static const dmm_desc_bar bars[4] = {{{0, 1}, 1, 14.2f, 14.2f},
                                         {{0, 2}, 2, 0.1f, 14.2f},
                                         {{1, 3}, 2, 0.1f, 14.2f},
                                         {{2, 3}, 1, 14.2f, 14.2f}};
    static const dmm_desc_panel panel[1] = {{{0, 1, 2, 3}}};
    memset(d, 0, sizeof *d);
    d->n_nodes = 4;
    d->n_bars = 4;
    d->n_panels = 1;
    d->xy = xy;
    d->fixed = fixed;
    d->force = NULL;
    d->bar = bars;
    d->panel = panel;
    d->mat = dmm_material_default();
    d->jacobian = 0;
}

void dmm_test_appendix_b(dmm_model_store *store, dmm_model *model)
{
    dmm_desc d = dmm_desc_default();
    dmm_build_report r;
    dmm_test_appendix_b_desc(&d);
    assert_int_equal(dmm_build(&d, store, model, &r), DMM_BUILD_OK);
}

void dmm_test_init(dmm_instance *inst, const dmm_model *model,
                   const dmm_settings *cfg, dmm_test_storage *s)
{
    dmm_storage mem = dmm_test_mem(s);
    assert_int_equal(dmm_init(inst, model, cfg, &mem), DMM_OK);
}

dmm_storage dmm_test_mem(dmm_test_storage *s)
{
    dmm_storage m = DMM_STORAGE(s->state, s->work, s->index);
    return m;
}

float dmm_test_step_start(dmm_instance *s, float a)
{
    dmm_inputs in = {a, NULL, NULL};
    return dmm_step_start(s, &in, a);
}

uint32_t dmm_test_jac_index(const dmm_model *m, uint32_t r, uint32_t c)
{
    dmm_lu_shape sh = dmm_asm_model_shape(m, 0);
    return r * sh.stride + sh.offset + c;
}

double dmm_test_uniform(uint32_t *state, double lo, double hi)
{
    uint32_t x = *state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    *state = x;
    return lo + (hi - lo) * ((double)x / 4294967296.0);
}

/* SPEC.md section 3, in double, from the text (not from the core). */
double dmm_test_ref_fl(int fl, double l)
{
    double f;
    if (fl == DMM_FL_PIECEWISE) {
        if (l <= 0.6 || l >= 1.72) return 0.0;
        if (l < 0.8) return 4.421 * l - 2.653;
        if (l < 0.94) return 1.067 * l - 0.03;
        if (l < 1.06) return 1.0;
        return -1.515 * l + 2.606;
    }
    f = -6.25 * l * l + 12.5 * l - 5.25;
    return f > 0.0 ? f : 0.0;
}

double dmm_test_ref_fp(double l)
{
    double e = 3.289e-6 * exp(9.037 * (l <= 1.72 ? l : 1.72));
    return l <= 1.72 ? e - 0.02766 : e - 0.02766 + 9.037 * e * (l - 1.72);
}

double dmm_test_ref_fv(double r)
{
    if (r <= -1.0) return 0.0;
    if (r <= 0.0) return (1.0 + r) / (1.0 - 4.0 * r);
    if (r <= 1.0) return 2.0 - (1.0 - r) / (1.0 + 4.0 * r);
    return 2.0;
}

/* The panel with its Hessian as a dense 8x8 matrix (hess, row-major,
 * cleared first), through the sink the assembly uses. */
int dmm_panel_eval(const float p[8], dmm_panel_geom *g, float *hess,
                   float hscale)
{
    dmm_panel_sink k;
    int r;
    if (hess == 0) {
        return dmm_panel_eval_into(p, g, hscale, 0);
    }
    k.all_free = 1u;
    for (r = 0; r < 8; r++) {
        int c;
        k.row[r] = hess + 8 * r;
        k.col[r] = (int16_t)r;
        for (c = 0; c < 8; c++) {
            hess[8 * r + c] = 0.0f;
        }
    }
    return dmm_panel_eval_into(p, g, hscale, &k);
}
