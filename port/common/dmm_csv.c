/*
 * dmm_csv.c - result rows, shared by the host CLI and the firmware.
 */
#include "dmm_csv.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Read back through strtod and a cast, not strtof: glibc and newlib both
 * round strtod correctly, so host and firmware take the same decision. */
static int dmm_csv_reads_back(const char *buf, float x)
{
    return (float)strtod(buf, NULL) == x;
}

size_t dmm_csv_float(char *buf, size_t cap, float x)
{
    int p = 6;
    int n;
    x += 0.0f; /* -0 + 0 is +0: prints -0 as 0 */
    n = snprintf(buf, cap, "%.*g", p, (double)x);
    if (dmm_csv_reads_back(buf, x)) {
        while (p > 1) {
            char tmp[32];
            int m = snprintf(tmp, sizeof tmp, "%.*g", p - 1, (double)x);
            if (!dmm_csv_reads_back(tmp, x)) {
                break;
            }
            memcpy(buf, tmp, (size_t)m + 1u);
            n = m;
            p--;
        }
    } else {
        while (p < 9) {
            p++;
            n = snprintf(buf, cap, "%.*g", p, (double)x);
            if (dmm_csv_reads_back(buf, x)) {
                break;
            }
        }
    }
    return n > 0 ? (size_t)n : 0u;
}

/* Does the model have fibres (the fibre columns)? */
static int dmm_csv_has_fibres(const dmm_model *m)
{
    unsigned k;
    for (k = 0; k < m->n_bars; k++) {
        if (m->bar[k].type == (uint8_t)DMM_BAR_FIBRE) {
            return 1;
        }
    }
    return 0;
}

static int dmm_csv_has_excitation(const dmm_model *m)
{
    return m->act_dynamics == (uint8_t)DMM_ACT_FIRST_ORDER;
}

unsigned dmm_csv_columns(const dmm_model *m)
{
    return 4u + 2u * m->n_nodes + 3u * m->n_panels + m->n_bars + 2u +
           (unsigned)dmm_csv_has_excitation(m) + m->n_driven +
           4u * (unsigned)dmm_csv_has_fibres(m) + 3u * (unsigned)(m->tendon >= 0) +
           2u * m->n_bars;
}

static void dmm_csv_put(const dmm_csv *w, const char *s)
{
    w->put(w->ctx, s, strlen(s));
}

static void dmm_csv_name(const dmm_csv *w, const char *prefix, unsigned k,
                         const char *suffix)
{
    char buf[48];
    int n = snprintf(buf, sizeof buf, "%c%s%u%s", w->sep, prefix, k, suffix);
    w->put(w->ctx, buf, (size_t)n);
}

/* A column name with the separator before it. */
static void dmm_csv_label(const dmm_csv *w, const char *name)
{
    char buf[48];
    int n = snprintf(buf, sizeof buf, "%c%s", w->sep, name);
    w->put(w->ctx, buf, (size_t)n);
}

/* The columns after `constraint` (docs/file-formats.md). */
static void dmm_csv_header_more(const dmm_csv *w, const dmm_model *m)
{
    unsigned k;
    if (dmm_csv_has_excitation(m)) {
        dmm_csv_label(w, "excitation");
    }
    for (k = 0; k < m->n_driven; k++) {
        dmm_csv_name(w, "reaction", m->driven[k] / 2u + 1u,
                     (m->driven[k] & 1u) ? "y" : "x");
    }
    if (dmm_csv_has_fibres(m)) {
        dmm_csv_label(w, "fibre_length");
        dmm_csv_label(w, "fibre_velocity");
        dmm_csv_label(w, "fibre_length_norm");
        dmm_csv_label(w, "fibre_velocity_norm");
    }
    if (m->tendon >= 0) {
        dmm_csv_label(w, "tendon_force");
        dmm_csv_label(w, "tendon_length");
        dmm_csv_label(w, "tendon_strain");
    }
    for (k = 1; k <= m->n_bars; k++) {
        dmm_csv_name(w, "length", k, "");
        dmm_csv_name(w, "velocity", k, "");
    }
    dmm_csv_put(w, "\n");
}

void dmm_csv_header(const dmm_csv *w, const dmm_model *m)
{
    char buf[96];
    unsigned k;
    int n = snprintf(buf, sizeof buf, "%s%cactivation%cmuscle_length%cmuscle_force",
                     w->time, w->sep, w->sep, w->sep);
    w->put(w->ctx, buf, (size_t)n);
    for (k = 1; k <= m->n_nodes; k++) {
        dmm_csv_name(w, "u", k, "x");
        dmm_csv_name(w, "u", k, "y");
    }
    for (k = 1; k <= m->n_panels; k++) {
        dmm_csv_name(w, "alpha", k, "");
        dmm_csv_name(w, "lambda", k, "");
        dmm_csv_name(w, "volume", k, "");
    }
    for (k = 1; k <= m->n_bars; k++) {
        dmm_csv_name(w, "force", k, "");
    }
    n = snprintf(buf, sizeof buf, "%cresidual%cconstraint", w->sep, w->sep);
    w->put(w->ctx, buf, (size_t)n);
    dmm_csv_header_more(w, m);
}

static void dmm_csv_value(const dmm_csv *w, float x, int first)
{
    char buf[40];
    size_t n = 0;
    if (!first) {
        buf[n++] = w->sep;
    }
    n += dmm_csv_float(buf + n, sizeof buf - n, x);
    w->put(w->ctx, buf, n);
}

/* The values after `constraint`, as dmm_csv_header_more names them. */
static void dmm_csv_row_more(const dmm_csv *w, const dmm_instance *s)
{
    const dmm_model *m = s->model;
    const dmm_outputs *o = &s->out;
    unsigned k;
    if (dmm_csv_has_excitation(m)) {
        dmm_csv_value(w, s->excitation, 0);
    }
    for (k = 0; k < m->n_driven; k++) {
        dmm_csv_value(w, o->reaction[k], 0);
    }
    if (dmm_csv_has_fibres(m)) {
        dmm_csv_value(w, o->fibre_length, 0);
        dmm_csv_value(w, o->fibre_velocity, 0);
        dmm_csv_value(w, o->fibre_length_norm, 0);
        dmm_csv_value(w, o->fibre_velocity_norm, 0);
    }
    if (m->tendon >= 0) {
        dmm_csv_value(w, o->tendon_force, 0);
        dmm_csv_value(w, o->tendon_length, 0);
        dmm_csv_value(w, o->tendon_strain, 0);
    }
    for (k = 0; k < m->n_bars; k++) {
        dmm_csv_value(w, o->bar_length[k], 0);
        dmm_csv_value(w, o->bar_rate[k], 0);
    }
    dmm_csv_put(w, "\n");
}

void dmm_csv_row(const dmm_csv *w, const dmm_instance *s, float t)
{
    const dmm_model *m = s->model;
    const dmm_outputs *o = &s->out;
    unsigned k;
    dmm_csv_value(w, t, 1);
    dmm_csv_value(w, s->activation, 0);
    dmm_csv_value(w, o->muscle_length, 0);
    dmm_csv_value(w, o->muscle_force, 0);
    for (k = 0; k < 2u * m->n_nodes; k++) {
        dmm_csv_value(w, s->u[k], 0);
    }
    for (k = 0; k < m->n_panels; k++) {
        dmm_csv_value(w, o->panel_alpha[k], 0);
        dmm_csv_value(w, s->lambda[k], 0);
        dmm_csv_value(w, o->panel_volume[k], 0);
    }
    for (k = 0; k < m->n_bars; k++) {
        dmm_csv_value(w, o->bar_force[k], 0);
    }
    dmm_csv_value(w, s->info.residual, 0);
    dmm_csv_value(w, o->constraint, 0);
    dmm_csv_row_more(w, s);
}
