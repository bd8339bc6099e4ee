/*
 * dmm_cli_table.c - `dmm table`: a short, readable table of a result CSV:
 * time, activation, muscle force, one node's x displacement, one panel's
 * pinnation angle and volume ratio (when the model has panels), at evenly
 * spaced rows.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dmm_cli.h"
#include "dmm_result.h"

#define DMM_TABLE_COLS 6

typedef struct {
    const char *file;
    int node, panel, rows; /* node, panel: -1 when not given */
    int n_cols;            /* 4, or 6 with a panel */
    char name[DMM_TABLE_COLS][24];
    int col[DMM_TABLE_COLS];
} dmm_table;

/* A whole number option value, or -1. */
static int dmm_table_int(const char *s)
{
    char *end = NULL;
    long v = strtol(s, &end, 10);
    return end != s && *end == '\0' && v >= 0 && v <= 1000000 ? (int)v : -1;
}

static int dmm_table_options(int argc, char **argv, dmm_table *t)
{
    int i, bad = 0;
    memset(t, 0, sizeof *t);
    t->node = -1;
    t->panel = -1;
    t->rows = 11;
    for (i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--node") == 0 && i + 1 < argc) {
            t->node = dmm_table_int(argv[++i]);
            bad |= t->node < 1;
        } else if (strcmp(argv[i], "--panel") == 0 && i + 1 < argc) {
            t->panel = dmm_table_int(argv[++i]);
            bad |= t->panel < 1;
        } else if (strcmp(argv[i], "--rows") == 0 && i + 1 < argc) {
            t->rows = dmm_table_int(argv[++i]);
        } else if (argv[i][0] != '-' && t->file == NULL) {
            t->file = argv[i];
        } else {
            fprintf(stderr, "dmm table: unknown or incomplete option '%s'\n", argv[i]);
            return DMM_EXIT_INPUT;
        }
    }
    if (t->file == NULL || t->rows < 2 || bad) {
        fprintf(stderr, "usage: dmm table RESULT.csv [--node K>=1] [--panel P>=1] "
                        "[--rows N>=2]\n");
        return DMM_EXIT_INPUT;
    }
    return DMM_EXIT_OK;
}

/* Whether the result has column u<k>x (node) or alpha<k> (panel). */
static int dmm_table_has(const dmm_result *r, const char *fmt, int k)
{
    char name[24];
    snprintf(name, sizeof name, fmt, k);
    return dmm_result_column(r, name) >= 0;
}

/* The defaults: node 3 (appendix B's free corner) if the result has it,
 * else its last; panel 1, or none for a truss without panels. */
static void dmm_table_defaults(dmm_table *t, const dmm_result *r)
{
    if (t->node < 0) {
        int last = 1; /* a result's nodes are 1..M */
        while (dmm_table_has(r, "u%dx", last + 1)) {
            last++;
        }
        t->node = last < 3 ? last : 3;
    }
    if (t->panel < 0) {
        t->panel = dmm_table_has(r, "alpha%d", 1) ? 1 : 0;
    }
}

/* Finds the wanted columns in the header. */
static int dmm_table_columns(dmm_table *t, const dmm_result *r)
{
    int c;
    dmm_table_defaults(t, r);
    snprintf(t->name[0], sizeof t->name[0], "t");
    snprintf(t->name[1], sizeof t->name[1], "activation");
    snprintf(t->name[2], sizeof t->name[2], "muscle_force");
    snprintf(t->name[3], sizeof t->name[3], "u%dx", t->node);
    snprintf(t->name[4], sizeof t->name[4], "alpha%d", t->panel);
    snprintf(t->name[5], sizeof t->name[5], "volume%d", t->panel);
    t->n_cols = t->panel > 0 ? 6 : 4;
    for (c = 0; c < t->n_cols; c++) {
        t->col[c] = dmm_result_column(r, t->name[c]);
        if (t->col[c] < 0) {
            fprintf(stderr, "dmm table: %s: no column '%s'\n", t->file, t->name[c]);
            return DMM_EXIT_INPUT;
        }
    }
    return DMM_EXIT_OK;
}

static void dmm_table_print_row(const dmm_table *t, const dmm_result *r)
{
    const double *v = r->val;
    const int *c = t->col;
    printf("%8.3f %10.3f %14.3f %12.4f", v[c[0]], v[c[1]], v[c[2]], v[c[3]]);
    if (t->n_cols == 6) {
        printf(" %11.3f %12.6f", v[c[4]], v[c[5]]);
    }
    printf("\n");
}

static void dmm_table_print_header(const dmm_table *t)
{
    printf("%8s %10s %14s %12s", "t (s)", "activation", "force (N)", t->name[3]);
    if (t->n_cols == 6) {
        printf(" %11s %12s", t->name[4], t->name[5]);
    }
    printf("\n%8s %10s %14s %12s", "", "", "muscle", "(mm)");
    if (t->n_cols == 6) {
        printf(" %11s %12s", "(deg)", "V/V0");
    }
    printf("\n");
}

/* Data rows, every one checked: nothing is printed from a bad file. */
static long dmm_table_count(dmm_result *r)
{
    long n = 0;
    int got;
    while ((got = dmm_result_next(r)) == 1) {
        n++;
    }
    if (got < 0) {
        return -1;
    }
    if (n == 0) {
        fprintf(stderr, "dmm table: %s: no data rows\n", r->path);
        return -1;
    }
    return dmm_result_rewind(r) == 0 ? n : -1;
}

int dmm_cli_table(int argc, char **argv)
{
    dmm_table t;
    dmm_result r;
    long rows, k = 0, next = 0, shown = 0;
    if (dmm_table_options(argc, argv, &t) != DMM_EXIT_OK) {
        return DMM_EXIT_INPUT;
    }
    if (dmm_result_open(&r, t.file, "table") != 0) {
        return DMM_EXIT_INPUT;
    }
    if (dmm_table_columns(&t, &r) != DMM_EXIT_OK || (rows = dmm_table_count(&r)) < 0) {
        dmm_result_close(&r);
        return DMM_EXIT_INPUT;
    }
    dmm_table_print_header(&t);
    while (dmm_result_next(&r) == 1) {
        if (rows <= t.rows || k == next || k == rows - 1) { /* few rows: all */
            dmm_table_print_row(&t, &r);
            shown++;
            next = (shown * (rows - 1)) / (t.rows - 1);
        }
        k++;
    }
    dmm_result_close(&r);
    return DMM_EXIT_OK;
}
