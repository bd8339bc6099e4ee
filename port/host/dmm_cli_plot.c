/*
 * dmm_cli_plot.c - `dmm plot`: SVG figures with no dependencies.
 *
 *   dmm plot series RESULT.csv[=LABEL]... (--node K [--dir x|y] | --column NAME)
 *                   [-o FILE.svg] [--title T] [--xlabel T] [--ylabel T]
 *                   [--xmin V] [--xmax V] [--ymin V] [--ymax V] [--max-points N]
 *   dmm plot config MODEL_DIR RESULT.csv [-o FILE.svg] [--time T]
 *                   [--magnify K] [--title T]
 *
 * `series` draws one column (a node's displacement, or any named column)
 * against time for one or several result files on one set of axes, as the
 * thesis's figures 8.4-8.8; `config` draws the truss at the reference and
 * at the final row (or the row nearest --time) of a result, as figures
 * 8.1-8.3: bars by type, panels shaded, supports marked, equal scales.
 *
 * The figure is written as dmm_out.h says (a temporary file beside FILE,
 * renamed when it is complete; FILE a regular file and not one of the
 * result files or model files read); every error names the file and the
 * problem.
 */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dmm_cli.h"
#include "dmm_out.h"
#include "dmm_result.h"

#define PLOT_MAX_SERIES 12
#define PLOT_W 720.0
#define PLOT_H 480.0
#define PLOT_LEFT 78.0
#define PLOT_RIGHT 24.0
#define PLOT_TOP 44.0
#define PLOT_BOTTOM 58.0
/* The largest coordinate a figure holds, in pixels or (plot config) in mm:
 * single precision's, the precision SVG viewers compute in. */
#define PLOT_COORD_MAX ((double)FLT_MAX)
#define PLOT_NONE ((size_t)-1)

typedef struct {
    const char *file;
    char label[128];
    double *t, *v;
    long *line; /* the CSV line of each sample */
    size_t n;
} plot_series;

/* Options of both kinds of figure. */
typedef struct {
    const char *out, *title, *xlabel, *ylabel, *column_opt;
    char column[64];
    int node;
    char dir;
    double xmin, xmax, ymin, ymax, time, magnify;
    long max_points;
    const char *pos[PLOT_MAX_SERIES + 1]; /* positional arguments */
    int n_pos;
} plot_opts;

typedef struct {
    double x0, x1, y0, y1;    /* data range */
    double px0, px1, py0, py1; /* pixel box (py0 is the top) */
} plot_axes;

static dmm_input plot_in;

/* Set when plot_px or plot_py met a coordinate it cannot write (not
 * finite, or beyond PLOT_COORD_MAX): the figure is then discarded, never
 * committed with a stand-in.  The checks before a figure is opened keep it
 * 0; it is the last guard, not the rule. */
static int plot_bad_coord;

/* --------------------------------------------------------------- options */

static int plot_num(const char *opt, const char *s, double *out)
{
    char *end = NULL;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(v)) {
        fprintf(stderr, "dmm plot: %s '%s' is not a number\n", opt, s);
        return -1;
    }
    *out = v;
    return 0;
}

static int plot_option(plot_opts *o, const char *opt, const char *val)
{
    static const struct {
        const char *name;
        size_t off;
    } num[] = {{"--xmin", offsetof(plot_opts, xmin)}, {"--xmax", offsetof(plot_opts, xmax)},
               {"--ymin", offsetof(plot_opts, ymin)}, {"--ymax", offsetof(plot_opts, ymax)},
               {"--time", offsetof(plot_opts, time)}, {"--magnify", offsetof(plot_opts, magnify)}};
    size_t k;
    double v;
    for (k = 0; k < sizeof num / sizeof num[0]; k++) {
        if (strcmp(opt, num[k].name) == 0) {
            return plot_num(opt, val, (double *)(void *)((char *)o + num[k].off));
        }
    }
    if (strcmp(opt, "-o") == 0) {
        o->out = val;
    } else if (strcmp(opt, "--title") == 0) {
        o->title = val;
    } else if (strcmp(opt, "--xlabel") == 0) {
        o->xlabel = val;
    } else if (strcmp(opt, "--ylabel") == 0) {
        o->ylabel = val;
    } else if (strcmp(opt, "--column") == 0) {
        o->column_opt = val;
    } else if (strcmp(opt, "--dir") == 0 && (strcmp(val, "x") == 0 || strcmp(val, "y") == 0)) {
        o->dir = val[0];
    } else if (strcmp(opt, "--node") == 0 && plot_num(opt, val, &v) == 0 && v == floor(v) &&
               v >= 1 && v <= DMM_MAX_NODES) {
        o->node = (int)v;
    } else if (strcmp(opt, "--max-points") == 0 && plot_num(opt, val, &v) == 0 &&
               v == floor(v) && v >= 2 && v <= 1e7) {
        o->max_points = (long)v;
    } else {
        fprintf(stderr, "dmm plot: bad option or value: %s '%s'\n", opt, val);
        return -1;
    }
    return 0;
}

/* Whether opt is one of the n names. */
static int plot_is_one_of(const char *opt, const char *const *names, size_t n)
{
    size_t k;
    for (k = 0; k < n; k++) {
        if (strcmp(opt, names[k]) == 0) {
            return 1;
        }
    }
    return 0;
}

/* An option of the other kind of figure, which would be ignored: -1. */
static int plot_option_fits(const char *opt, int series)
{
    static const char *const series_only[] = {"--xmin",   "--xmax", "--ymin", "--ymax",
                                              "--column", "--dir",  "--node", "--max-points"};
    static const char *const config_only[] = {"--time", "--magnify"};
    if (series ? plot_is_one_of(opt, config_only, sizeof config_only / sizeof config_only[0])
               : plot_is_one_of(opt, series_only, sizeof series_only / sizeof series_only[0])) {
        fprintf(stderr, "dmm plot %s: %s is an option of dmm plot %s\n",
                series ? "series" : "config", opt, series ? "config" : "series");
        return -1;
    }
    return 0;
}

static int plot_options(int argc, char **argv, plot_opts *o, int series)
{
    int i;
    memset(o, 0, sizeof *o);
    o->xmin = o->xmax = o->ymin = o->ymax = o->time = NAN;
    o->magnify = 1.0;
    o->dir = 'x';
    o->max_points = 2000;
    for (i = 0; i < argc; i++) {
        if (argv[i][0] == '-' && argv[i][1] != '\0') {
            if (i + 1 >= argc) {
                fprintf(stderr, "dmm plot: %s needs a value\n", argv[i]);
                return -1;
            }
            if (plot_option_fits(argv[i], series) != 0 ||
                plot_option(o, argv[i], argv[i + 1]) != 0) {
                return -1;
            }
            i++;
        } else if (o->n_pos == PLOT_MAX_SERIES + 1) {
            fprintf(stderr, "dmm plot: at most %d result files\n", PLOT_MAX_SERIES);
            return -1;
        } else {
            o->pos[o->n_pos++] = argv[i];
        }
    }
    if (o->out == NULL) {
        fprintf(stderr, "dmm plot: no output file (-o FILE.svg)\n");
        return -1;
    }
    if (o->magnify <= 0) {
        fprintf(stderr, "dmm plot: --magnify must be > 0\n");
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------ CSV input */

static int plot_push(plot_series *s, size_t *cap, double t, double v, long line)
{
    if (s->n == *cap) {
        size_t nc = *cap ? 2 * *cap : 1024;
        double *nt = realloc(s->t, nc * sizeof *nt), *nv;
        long *nl;
        if (nt == NULL) {
            return -1;
        }
        s->t = nt;
        nv = realloc(s->v, nc * sizeof *nv);
        if (nv == NULL) {
            return -1;
        }
        s->v = nv;
        nl = realloc(s->line, nc * sizeof *nl);
        if (nl == NULL) {
            return -1;
        }
        s->line = nl;
        *cap = nc;
    }
    s->t[s->n] = t;
    s->v[s->n] = v;
    s->line[s->n] = line;
    s->n++;
    return 0;
}

/* Reads columns t and `name` of a result CSV into s. */
static int plot_read_series(plot_series *s, const char *name)
{
    dmm_result r;
    size_t cap = 0;
    int ct, cv, got = 0;
    if (dmm_result_open(&r, s->file, "plot") != 0) {
        return -1;
    }
    ct = dmm_result_column(&r, "t");
    cv = dmm_result_column(&r, name);
    if (ct < 0 || cv < 0) {
        fprintf(stderr, "dmm plot: %s: no column '%s' in the header\n", s->file,
                ct < 0 ? "t" : name);
        got = -1;
    }
    while (got == 0 && (got = dmm_result_next(&r)) == 1) {
        got = plot_push(s, &cap, r.val[ct], r.val[cv], r.lineno);
        if (got != 0) {
            fprintf(stderr, "dmm plot: %s: out of memory\n", s->file);
        }
    }
    if (got == 0 && s->n == 0) {
        fprintf(stderr, "dmm plot: %s: no data rows\n", s->file);
        got = -1;
    }
    dmm_result_close(&r);
    return got;
}

/* ----------------------------------------------------------- SVG output */

/* The length of the well-formed UTF-8 sequence at s (1 to 4), or 0: a
 * stray continuation byte, a truncated or overlong sequence, a surrogate
 * or a code point beyond U+10FFFF (what XML refuses as "not well-formed"). */
static int plot_utf8_len(const unsigned char *s)
{
    int n = s[0] >= 0xF0u ? 4 : s[0] >= 0xE0u ? 3 : s[0] >= 0xC2u ? 2 : 0;
    int k;
    if (n == 0 || s[0] > 0xF4u) {
        return 0;
    }
    for (k = 1; k < n; k++) {
        if ((s[k] & 0xC0u) != 0x80u) {
            return 0;
        }
    }
    if ((s[0] == 0xE0u && s[1] < 0xA0u) || (s[0] == 0xEDu && s[1] >= 0xA0u) ||
        (s[0] == 0xF0u && s[1] < 0x90u) || (s[0] == 0xF4u && s[1] >= 0x90u)) {
        return 0;
    }
    return n;
}

/* Text with XML's five special characters escaped, and what XML 1.0 does
 * not allow in a document (control bytes, bytes that are not UTF-8: a
 * model directory named in Latin-1, a title with an escape) as '?'. */
static void plot_text(FILE *f, const char *s)
{
    while (*s != '\0') {
        unsigned char c = (unsigned char)*s;
        int len = 1;
        switch (c) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        case '\'': fputs("&apos;", f); break;
        default:
            if (c < 0x20u || c == 0x7Fu) {
                fputc('?', f);
            } else if (c < 0x80u) {
                fputc(c, f);
            } else if ((len = plot_utf8_len((const unsigned char *)s)) > 0) {
                fwrite(s, 1, (size_t)len, f);
            } else {
                len = 1;
                fputc('?', f);
            }
        }
        s += len;
    }
}

static void plot_label(FILE *f, double x, double y, const char *anchor, const char *cls,
                       const char *s, int rotate)
{
    fprintf(f, "<text class=\"%s\" x=\"%.2f\" y=\"%.2f\" text-anchor=\"%s\"", cls, x, y, anchor);
    if (rotate) {
        fprintf(f, " transform=\"rotate(-90 %.2f %.2f)\"", x, y);
    }
    fputc('>', f);
    plot_text(f, s);
    fputs("</text>\n", f);
}

static void plot_begin(FILE *f, double w, double h, const char *title)
{
    fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
               "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
               "viewBox=\"0 0 %.0f %.0f\" font-family=\"Helvetica, Arial, sans-serif\" "
               "font-size=\"13\">\n<title>", w, h, w, h);
    plot_text(f, title);
    fprintf(f, "</title>\n<rect width=\"%.0f\" height=\"%.0f\" fill=\"white\"/>\n", w, h);
    plot_label(f, w / 2, 26, "middle", "title", title, 0);
}

/* ----------------------------------------------------------------- axes */

/* A round tick step (1, 2 or 5 x 10^k) giving about `want` intervals. */
static double plot_step(double span, int want)
{
    double raw = span / want, p = pow(10.0, floor(log10(raw))), m = raw / p;
    return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

/* Why an axis cannot be drawn (plot_round_range). */
enum { PLOT_AXIS_OK, PLOT_AXIS_WIDE, PLOT_AXIS_NARROW };

/* Widens [lo, hi] to whole tick steps (a flat range gets a width) and
 * returns the step.  Or returns 0 and leaves lo and hi as they were, *why
 * saying what is wrong: PLOT_AXIS_WIDE when the width, or an end rounded
 * out to a tick, is beyond double precision (-1e308..1e308 is 2e308 wide);
 * PLOT_AXIS_NARROW when the step would be below the smallest normal double
 * or the rounded ends meet (0..1e-310, 1..1 + 2^-52): the coordinates
 * would be divisions by zero or by nothing. */
static double plot_round_range(double *lo, double *hi, int want, int *why)
{
    double l = *lo, h = *hi, step;
    *why = PLOT_AXIS_OK;
    if (!(h > l)) {
        double w = 0.05 * fabs(l);
        w = w >= 1e3 * DBL_MIN ? w : 1.0;
        l -= w;
        h += w;
    }
    if (!isfinite(l) || !isfinite(h) || !isfinite(h - l)) {
        *why = PLOT_AXIS_WIDE;
        return 0;
    }
    step = plot_step(h - l, want);
    if (!(step >= DBL_MIN)) {
        *why = PLOT_AXIS_NARROW;
        return 0;
    }
    l = floor(l / step + 1e-9) * step;
    h = ceil(h / step - 1e-9) * step;
    if (!isfinite(l) || !isfinite(h) || !isfinite(h - l)) {
        *why = PLOT_AXIS_WIDE;
        return 0;
    }
    if (!(h - l >= DBL_MIN)) {
        *why = PLOT_AXIS_NARROW;
        return 0;
    }
    *lo = l;
    *hi = h;
    return step;
}

/* Whether c can be written as a coordinate of the figure. */
static int plot_coord_ok(double c)
{
    return fabs(c) <= PLOT_COORD_MAX;
}

/* Pixel coordinates of a data point, which may fall outside the box (a
 * series beyond a fixed range, drawn clipped) or beyond what a figure can
 * hold. */
static double plot_map_x(const plot_axes *a, double x)
{
    return a->px0 + (x - a->x0) / (a->x1 - a->x0) * (a->px1 - a->px0);
}

static double plot_map_y(const plot_axes *a, double y)
{
    return a->py1 - (y - a->y0) / (a->y1 - a->y0) * (a->py1 - a->py0);
}

/* The last guard: a coordinate that cannot be written marks the figure
 * bad (it is then discarded) and is written as 0, never as nan or inf. */
static double plot_coord(double c)
{
    if (!plot_coord_ok(c)) {
        plot_bad_coord = 1;
        return 0.0;
    }
    return c;
}

static double plot_px(const plot_axes *a, double x)
{
    return plot_coord(plot_map_x(a, x));
}

static double plot_py(const plot_axes *a, double y)
{
    return plot_coord(plot_map_y(a, y));
}

/* Tick labels print the step's decimals: 0.25 -> "0.25", 50 -> "50". */
static void plot_tick_text(char *buf, size_t cap, double v, double step)
{
    int dec = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
    if (fabs(step - 2.5 * pow(10.0, floor(log10(step)))) < 1e-12 * step) {
        dec++;
    }
    snprintf(buf, cap, "%.*f", dec > 12 ? 12 : dec, fabs(v) < step * 1e-9 ? 0.0 : v);
}

static void plot_ticks(FILE *f, const plot_axes *a, double xstep, double ystep)
{
    char buf[48];
    double v;
    long k, k0, n;
    k0 = lround(ceil(a->x0 / xstep - 1e-9));
    n = lround(floor(a->x1 / xstep + 1e-9));
    for (k = k0; k <= n; k++) {
        v = (double)k * xstep;
        fprintf(f, "<line class=\"grid\" x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" "
                   "stroke=\"#e4e4e4\"/>\n", plot_px(a, v), a->py0, plot_px(a, v), a->py1);
        fprintf(f, "<line class=\"tick\" x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" "
                   "stroke=\"black\"/>\n", plot_px(a, v), a->py1, plot_px(a, v), a->py1 + 5);
        plot_tick_text(buf, sizeof buf, v, xstep);
        plot_label(f, plot_px(a, v), a->py1 + 19, "middle", "tick", buf, 0);
    }
    k0 = lround(ceil(a->y0 / ystep - 1e-9));
    n = lround(floor(a->y1 / ystep + 1e-9));
    for (k = k0; k <= n; k++) {
        v = (double)k * ystep;
        fprintf(f, "<line class=\"grid\" x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" "
                   "stroke=\"#e4e4e4\"/>\n", a->px0, plot_py(a, v), a->px1, plot_py(a, v));
        fprintf(f, "<line class=\"tick\" x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" "
                   "stroke=\"black\"/>\n", a->px0 - 5, plot_py(a, v), a->px0, plot_py(a, v));
        plot_tick_text(buf, sizeof buf, v, ystep);
        plot_label(f, a->px0 - 8, plot_py(a, v) + 4, "end", "tick", buf, 0);
    }
}

static void plot_frame(FILE *f, const plot_axes *a, double xstep, double ystep,
                       const char *xlabel, const char *ylabel)
{
    plot_ticks(f, a, xstep, ystep);
    fprintf(f, "<rect class=\"frame\" x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" "
               "fill=\"none\" stroke=\"black\"/>\n",
            a->px0, a->py0, a->px1 - a->px0, a->py1 - a->py0);
    plot_label(f, (a->px0 + a->px1) / 2, a->py1 + 42, "middle", "xlabel", xlabel, 0);
    plot_label(f, a->px0 - 58, (a->py0 + a->py1) / 2, "middle", "ylabel", ylabel, 1);
}

/* ---------------------------------------------------------- time series */

static const char *const plot_colour[] = {"#0b4f9c", "#c2261a", "#1d8a3a", "#7a3fa0",
                                          "#d07a00", "#222222"};
static const char *const plot_dash[] = {"", "7 4", "2 3", "10 3 2 3"};

/* The y label a column gets unless --ylabel says otherwise. */
static void plot_default_ylabel(const char *col, char *buf, size_t cap)
{
    static const struct {
        const char *prefix, *unit;
    } u[] = {{"muscle_force", "N"}, {"muscle_length", "L/L0"}, {"activation", "-"},
             {"alpha", "deg"},      {"lambda", "N/mm\xc2\xb2"}, {"volume", "V/V0"},
             {"force", "N"},        {"residual", "N"},          {"constraint", "-"}};
    char *end = NULL;
    long node = col[0] == 'u' ? strtol(col + 1, &end, 10) : 0;
    size_t k;
    if (end != NULL && end != col + 1 && (end[0] == 'x' || end[0] == 'y') &&
        end[1] == '\0') {
        snprintf(buf, cap, "displacement of node %ld in %c (mm)", node, end[0]);
        return;
    }
    for (k = 0; k < sizeof u / sizeof u[0]; k++) {
        if (strncmp(col, u[k].prefix, strlen(u[k].prefix)) == 0) {
            snprintf(buf, cap, "%s (%s)", col, u[k].unit);
            return;
        }
    }
    snprintf(buf, cap, "%s", col);
}

/* One vertex of a polyline, written to f after sep (with f NULL only
 * checked).  Returns bad, or i when bad is PLOT_NONE and the vertex's
 * coordinates cannot be written (it is then left out and the figure
 * marked bad). */
static size_t plot_vertex(FILE *f, const plot_axes *a, const plot_series *s, size_t i,
                          const char *sep, size_t bad)
{
    double x = plot_map_x(a, s->t[i]), y = plot_map_y(a, s->v[i]);
    if (!plot_coord_ok(x) || !plot_coord_ok(y)) {
        if (f != NULL) {
            plot_bad_coord = 1;
        }
        return bad == PLOT_NONE ? i : bad;
    }
    if (f != NULL) {
        fprintf(f, "%s%.2f,%.2f", sep, x, y);
    }
    return bad;
}

/* Points of one series inside the x range (and one beyond each end);
 * beyond max_points of them, each of max_points/2 buckets keeps its
 * lowest and highest value in time order, so that an oscillation too fast
 * to draw still shows as its envelope.  With f NULL nothing is written:
 * the vertices are only checked.  Returns the first sample whose vertex
 * cannot be written (far outside a fixed range), or PLOT_NONE. */
static size_t plot_polyline(FILE *f, const plot_axes *a, const plot_series *s, int k,
                            long max_points)
{
    size_t i, lo = 0, hi = s->n, n, b, buckets = (size_t)(max_points / 2), bad = PLOT_NONE;
    while (lo + 1 < s->n && s->t[lo + 1] <= a->x0) {
        lo++;
    }
    while (hi > lo + 1 && s->t[hi - 2] >= a->x1) {
        hi--;
    }
    n = hi - lo;
    if (f != NULL) {
        fprintf(f, "<polyline class=\"series\" data-label=\"");
        plot_text(f, s->label);
        fprintf(f, "\" fill=\"none\" stroke=\"%s\" stroke-width=\"1.8\" "
                   "stroke-dasharray=\"%s\" clip-path=\"url(#plotarea)\" points=\"",
                plot_colour[k % 6], plot_dash[k % 4]);
    }
    if (n <= (size_t)max_points) {
        for (i = lo; i < hi; i++) {
            bad = plot_vertex(f, a, s, i, i > lo ? " " : "", bad);
        }
    }
    for (b = 0; n > (size_t)max_points && b < buckets; b++) {
        size_t b0 = lo + b * n / buckets, b1 = lo + (b + 1) * n / buckets, imin = b0, imax = b0;
        for (i = b0; i < b1; i++) {
            imin = s->v[i] < s->v[imin] ? i : imin;
            imax = s->v[i] > s->v[imax] ? i : imax;
        }
        i = imin < imax ? imin : imax;
        bad = plot_vertex(f, a, s, i, b ? " " : "", bad);
        i = imin < imax ? imax : imin;
        bad = plot_vertex(f, a, s, i, " ", bad);
    }
    if (f != NULL) {
        fputs("\"/>\n", f);
    }
    return bad;
}

static void plot_legend(FILE *f, const plot_axes *a, const plot_series *s, int n)
{
    int k;
    double w = 0, x, y = a->py0 + 12;
    for (k = 0; k < n; k++) {
        double lw = 7.2 * (double)strlen(s[k].label);
        w = lw > w ? lw : w;
    }
    x = a->px1 - w - 52;
    fprintf(f, "<rect class=\"legend-box\" x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" "
               "fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999\"/>\n",
            x - 8, y - 4, w + 56, 20.0 * n + 4);
    for (k = 0; k < n; k++) {
        fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\" "
                   "stroke-width=\"1.8\" stroke-dasharray=\"%s\"/>\n",
                x, y + 8 + 20.0 * k, x + 32, y + 8 + 20.0 * k, plot_colour[k % 6], plot_dash[k % 4]);
        plot_label(f, x + 40, y + 12 + 20.0 * k, "start", "legend", s[k].label, 0);
    }
}

/* A range fixed (in part) by the options must still be a range. */
static int plot_range_ok(const char *axis, double lo, double hi, int fixed)
{
    if (fixed && !(lo < hi)) {
        fprintf(stderr, "dmm plot: the %s range %g..%g is empty: check --%smin and --%smax "
                        "against the data\n", axis, lo, hi, axis, axis);
        return -1;
    }
    return 0;
}

/* Where an end of an axis comes from: an option, or sample i of a series. */
typedef struct {
    const char *opt; /* "--ymin", or NULL */
    const plot_series *s;
    size_t i;
} plot_end;

/* Takes sample i of s as the end e when v is beyond the end so far. */
static void plot_take_end(plot_end *e, double *end, double v, int lower, const plot_series *s,
                          size_t i)
{
    if (lower ? v < *end : v > *end) {
        *end = v;
        e->s = s;
        e->i = i;
    }
}

/* A window between two samples: the y range of the segments crossing it. */
static void plot_window_between(const plot_series *s, int n, double xlo, double xhi,
                                plot_axes *a, plot_end *ey0, plot_end *ey1)
{
    int k;
    size_t i, j;
    for (k = 0; k < n; k++) {
        for (i = 0; i + 1u < s[k].n; i++) {
            if (s[k].t[i] < xlo && s[k].t[i + 1u] > xhi) {
                for (j = i; j <= i + 1u; j++) {
                    plot_take_end(ey0, &a->y0, s[k].v[j], 1, &s[k], j);
                    plot_take_end(ey1, &a->y1, s[k].v[j], 0, &s[k], j);
                }
            }
        }
    }
}

/* An end of an axis, of value v, in a message: "--ymin -1e+308",
 * "r.csv:5 (u3x 1.7e+308)". */
static void plot_end_text(char *buf, size_t cap, const plot_end *e, const char *col, double v)
{
    if (e->opt != NULL) {
        snprintf(buf, cap, "%s %g", e->opt, v);
    } else {
        snprintf(buf, cap, "%s:%ld (%s %g)", e->s->file, e->s->line[e->i], col,
                 col[0] == 't' && col[1] == '\0' ? e->s->t[e->i] : e->s->v[e->i]);
    }
}

/* Rounds an axis out to whole ticks (plot_round_range); one that cannot be
 * drawn is refused naming its ends.  Returns the step, or 0. */
static double plot_axis(char axis, double *lo, double *hi, int want, const plot_end *elo,
                        const plot_end *ehi, const char *col)
{
    char a[DMM_TEXT_PATH + 96], b[DMM_TEXT_PATH + 96];
    int why;
    double step = plot_round_range(lo, hi, want, &why);
    if (why == PLOT_AXIS_OK) {
        return step;
    }
    plot_end_text(a, sizeof a, elo, col, *lo);
    plot_end_text(b, sizeof b, ehi, col, *hi);
    fprintf(stderr, "dmm plot: the %c axis from %s to %s cannot be drawn: %s\n", axis, a, b,
            why == PLOT_AXIS_WIDE
                ? "too wide: its width, rounded out to whole ticks, is beyond double "
                  "precision (1.8e308)"
                : "too narrow: its tick step would be below double precision's smallest "
                  "normal number (2.2e-308)");
    return 0;
}

/* Data range of all series, unless the options fix it; with the x range
 * fixed, the y range is that of the points inside it (of the segment
 * across it when it falls between two), and there must be some.  An axis
 * that cannot be drawn is refused.  Returns 0, or -1 with a message. */
static int plot_series_axes(const plot_opts *o, const plot_series *s, int n, plot_axes *a,
                            double *xstep, double *ystep)
{
    double xlo = isnan(o->xmin) ? -HUGE_VAL : o->xmin, xhi = isnan(o->xmax) ? HUGE_VAL : o->xmax;
    plot_end ex0 = {NULL, NULL, 0}, ex1 = {NULL, NULL, 0}, ey0 = {NULL, NULL, 0},
             ey1 = {NULL, NULL, 0};
    int k;
    size_t i;
    a->x0 = a->y0 = INFINITY;
    a->x1 = a->y1 = -INFINITY;
    for (k = 0; k < n; k++) {
        for (i = 0; i < s[k].n; i++) {
            plot_take_end(&ex0, &a->x0, s[k].t[i], 1, &s[k], i);
            plot_take_end(&ex1, &a->x1, s[k].t[i], 0, &s[k], i);
            if (s[k].t[i] >= xlo && s[k].t[i] <= xhi) {
                plot_take_end(&ey0, &a->y0, s[k].v[i], 1, &s[k], i);
                plot_take_end(&ey1, &a->y1, s[k].v[i], 0, &s[k], i);
            }
        }
    }
    a->x0 = isnan(o->xmin) ? a->x0 : o->xmin;
    a->x1 = isnan(o->xmax) ? a->x1 : o->xmax;
    ex0.opt = isnan(o->xmin) ? NULL : "--xmin";
    ex1.opt = isnan(o->xmax) ? NULL : "--xmax";
    if (plot_range_ok("x", a->x0, a->x1, !isnan(o->xmin) || !isnan(o->xmax)) != 0) {
        return -1;
    }
    if (!(a->y1 >= a->y0)) {
        plot_window_between(s, n, xlo, xhi, a, &ey0, &ey1);
    }
    if (!(a->y1 >= a->y0)) {
        fprintf(stderr, "dmm plot: no data between --xmin and --xmax (%g..%g s)\n", a->x0,
                a->x1);
        return -1;
    }
    a->y0 = isnan(o->ymin) ? a->y0 : o->ymin;
    a->y1 = isnan(o->ymax) ? a->y1 : o->ymax;
    ey0.opt = isnan(o->ymin) ? NULL : "--ymin";
    ey1.opt = isnan(o->ymax) ? NULL : "--ymax";
    if (plot_range_ok("y", a->y0, a->y1, !isnan(o->ymin) || !isnan(o->ymax)) != 0) {
        return -1;
    }
    *xstep = plot_axis('x', &a->x0, &a->x1, 8, &ex0, &ex1, "t");
    *ystep = *xstep > 0 ? plot_axis('y', &a->y0, &a->y1, 6, &ey0, &ey1, o->column) : 0;
    if (*ystep == 0) {
        return -1;
    }
    a->px0 = PLOT_LEFT;
    a->px1 = PLOT_W - PLOT_RIGHT;
    a->py0 = PLOT_TOP;
    a->py1 = PLOT_H - PLOT_BOTTOM;
    return 0;
}

/* Every vertex of every series can be written (a sample far outside a
 * fixed range may not: at 1e300 with --ymax 1e-20 its pixel coordinate
 * is beyond single precision, or inf).  Returns 0, or -1 naming it. */
static int plot_series_fit(const plot_opts *o, const plot_axes *a, const plot_series *s, int n)
{
    int k;
    for (k = 0; k < n; k++) {
        size_t i = plot_polyline(NULL, a, &s[k], k, o->max_points);
        if (i != PLOT_NONE) {
            char what[160];
            int in_x = plot_coord_ok(plot_map_x(a, s[k].t[i]));
            if (in_x) {
                snprintf(what, sizeof what, "%s %g (t = %g s)", o->column, s[k].v[i], s[k].t[i]);
            } else {
                snprintf(what, sizeof what, "t %g", s[k].t[i]);
            }
            fprintf(stderr, "dmm plot: %s:%ld: %s lies too far outside the %c axis %g..%g to "
                            "draw: its coordinate in the figure would be beyond single precision "
                            "(%g), which SVG viewers compute in\n",
                    s[k].file, s[k].line[i], what, in_x ? 'y' : 'x', in_x ? a->y0 : a->x0,
                    in_x ? a->y1 : a->x1, PLOT_COORD_MAX);
            return -1;
        }
    }
    return 0;
}

/* The end of a figure: committed, or discarded when a coordinate could
 * not be written (the checks before it was opened should make that
 * impossible). */
static int plot_finish(dmm_out *out)
{
    if (plot_bad_coord) {
        dmm_out_discard(out, 1);
        fprintf(stderr, "dmm plot: %s: a coordinate of the figure is not finite or beyond "
                        "single precision; nothing written (a bug in dmm plot)\n", out->dest[0] ? out->dest : "-");
        return DMM_EXIT_INPUT;
    }
    return dmm_out_commit(out, 1, "dmm plot") == 0 ? DMM_EXIT_OK : DMM_EXIT_INPUT;
}

static int plot_series_draw(const plot_opts *o, const plot_series *s, int n)
{
    plot_axes a;
    dmm_out out;
    double xstep, ystep;
    char ylabel[160], title[200];
    int k;
    plot_default_ylabel(o->column, ylabel, sizeof ylabel);
    snprintf(title, sizeof title, "%s against time", o->column);
    if (plot_series_axes(o, s, n, &a, &xstep, &ystep) != 0 ||
        plot_series_fit(o, &a, s, n) != 0 || dmm_out_open(&out, "dmm plot", o->out) != 0) {
        return DMM_EXIT_INPUT;
    }
    plot_bad_coord = 0;
    plot_begin(out.f, PLOT_W, PLOT_H, o->title ? o->title : title);
    fprintf(out.f, "<defs><clipPath id=\"plotarea\"><rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" "
                   "height=\"%.2f\"/></clipPath></defs>\n",
            a.px0, a.py0, a.px1 - a.px0, a.py1 - a.py0);
    plot_frame(out.f, &a, xstep, ystep, o->xlabel ? o->xlabel : "time (s)",
               o->ylabel ? o->ylabel : ylabel);
    for (k = 0; k < n; k++) {
        (void)plot_polyline(out.f, &a, &s[k], k, o->max_points);
    }
    plot_legend(out.f, &a, s, n);
    fputs("</svg>\n", out.f);
    return plot_finish(&out);
}

static int plot_series_cmd(plot_opts *o)
{
    static plot_series s[PLOT_MAX_SERIES];
    int k, rc = DMM_EXIT_OK;
    if (o->n_pos < 1 || o->n_pos > PLOT_MAX_SERIES || (o->node == 0) == (o->column_opt == NULL)) {
        fprintf(stderr, "usage: dmm plot series RESULT.csv[=LABEL]... (--node K [--dir x|y] | "
                        "--column NAME) -o FILE.svg (1..%d files)\n", PLOT_MAX_SERIES);
        return DMM_EXIT_INPUT;
    }
    if (o->column_opt != NULL) {
        snprintf(o->column, sizeof o->column, "%s", o->column_opt);
    } else {
        snprintf(o->column, sizeof o->column, "u%d%c", o->node, o->dir);
    }
    memset(s, 0, sizeof s);
    for (k = 0; k < o->n_pos && rc == DMM_EXIT_OK; k++) {
        static char files[PLOT_MAX_SERIES][DMM_TEXT_PATH];
        const char *eq = strrchr(o->pos[k], '=');
        const char *base;
        snprintf(files[k], sizeof files[k], "%.*s",
                 (int)(eq ? (size_t)(eq - o->pos[k]) : strlen(o->pos[k])), o->pos[k]);
        s[k].file = files[k];
        base = strrchr(files[k], '/');
        snprintf(s[k].label, sizeof s[k].label, "%s", eq ? eq + 1 : (base ? base + 1 : files[k]));
        rc = plot_read_series(&s[k], o->column) == 0 ? DMM_EXIT_OK : DMM_EXIT_INPUT;
    }
    if (rc == DMM_EXIT_OK) {
        rc = plot_series_draw(o, s, o->n_pos);
    }
    for (k = 0; k < o->n_pos; k++) {
        free(s[k].t);
        free(s[k].v);
        free(s[k].line);
    }
    return rc;
}

/* -------------------------------------------------------- configuration */

typedef struct {
    double t;
    long line; /* of the row in the result CSV */
    double u[DMM_MAX_DOFS];
} plot_state;

/* Column indices of u<k>x, u<k>y for every node of the model. */
static int plot_state_columns(const dmm_result *r, uint32_t n_nodes, int *col)
{
    uint32_t k;
    for (k = 0; k < 2u * n_nodes; k++) {
        char name[32];
        dmm_dof_label(k, name, sizeof name);
        col[k] = dmm_result_column(r, name);
        if (col[k] < 0) {
            fprintf(stderr, "dmm plot: %s: no column '%s': is it a result of this model?\n",
                    r->path, name);
            return -1;
        }
    }
    return 0;
}

/* The node displacements of the current row into st. */
static void plot_take_state(const dmm_result *r, uint32_t n_nodes, const int *col,
                            plot_state *st)
{
    uint32_t k;
    st->t = r->val[0];
    st->line = r->lineno;
    for (k = 0; k < 2u * n_nodes; k++) {
        st->u[k] = r->val[col[k]];
    }
}

/* The row nearest `time` (the last row when time is NaN; the last of
 * equally near ones); every row is checked. */
static int plot_read_state(const char *file, uint32_t n_nodes, double time, plot_state *st)
{
    static int col[DMM_MAX_DOFS];
    dmm_result r;
    double best_dt = INFINITY, t_first = NAN, t_last = NAN;
    int got, rows = 0;
    if (dmm_result_open(&r, file, "plot") != 0) {
        return -1;
    }
    got = plot_state_columns(&r, n_nodes, col);
    while (got == 0 && (got = dmm_result_next(&r)) == 1) {
        double t = r.val[0];
        t_first = rows++ == 0 ? t : t_first;
        t_last = t;
        if (isnan(time) || fabs(t - time) <= best_dt) {
            best_dt = isnan(time) ? (double)INFINITY : fabs(t - time);
            plot_take_state(&r, n_nodes, col, st);
        }
        got = 0;
    }
    if (got == 0 && rows == 0) {
        fprintf(stderr, "dmm plot: %s: no data rows\n", file);
        got = -1;
    } else if (got == 0 && !isnan(time) &&
               (time < t_first - 1e-9 || time > t_last + 1e-9)) {
        fprintf(stderr, "dmm plot: %s: --time %g is outside the result's %g..%g s\n", file,
                time, t_first, t_last);
        got = -1;
    }
    dmm_result_close(&r);
    return got;
}

/* Every magnified coordinate of the final configuration within single
 * precision, the model's own (--magnify 1e308 sent them to inf, and the
 * figure was nan): 0, or -1 naming the node and --magnify, or the row of
 * the result CSV when the displacement alone takes the node there. */
static int plot_config_fit(const dmm_input *in, const plot_state *st, double mag,
                           const char *file)
{
    uint32_t k;
    for (k = 0; k < 2u * in->n_nodes; k++) {
        double x = (double)in->xy[k];
        if (!plot_coord_ok(x + mag * st->u[k])) {
            char name[32];
            dmm_dof_label(k, name, sizeof name);
            if (!plot_coord_ok(x + st->u[k])) {
                fprintf(stderr, "dmm plot: %s:%ld: %s %g mm moves node %u beyond single "
                                "precision (%g mm); a figure cannot hold it\n",
                        file, st->line, name, st->u[k], (unsigned)(k / 2u + 1u),
                        PLOT_COORD_MAX);
            } else {
                fprintf(stderr, "dmm plot: --magnify %g is too large: node %u's %c, %g mm + %g "
                                "x %s (%g mm, %s:%ld), is beyond single precision (%g mm); a "
                                "figure cannot hold it\n",
                        mag, (unsigned)(k / 2u + 1u), k % 2u ? 'y' : 'x', x, mag, name,
                        st->u[k], file, st->line, PLOT_COORD_MAX);
            }
            return -1;
        }
    }
    return 0;
}

/* Equal scales: the pixel box and data range, from the bounding box. */
static double plot_config_axes(const dmm_input *in, const plot_state *st, double mag,
                               plot_axes *a, double *height)
{
    double w = PLOT_W - PLOT_LEFT - PLOT_RIGHT, h, scale, pad, cx, cy;
    uint32_t k;
    a->x0 = a->y0 = INFINITY;
    a->x1 = a->y1 = -INFINITY;
    for (k = 0; k < in->n_nodes; k++) {
        double x = (double)in->xy[2 * k], y = (double)in->xy[2 * k + 1];
        double xf = x + mag * st->u[2 * k], yf = y + mag * st->u[2 * k + 1];
        a->x0 = fmin(a->x0, fmin(x, xf));
        a->x1 = fmax(a->x1, fmax(x, xf));
        a->y0 = fmin(a->y0, fmin(y, yf));
        a->y1 = fmax(a->y1, fmax(y, yf));
    }
    pad = 0.06 * fmax(a->x1 - a->x0, a->y1 - a->y0) + 1e-6;
    cx = 0.5 * (a->x0 + a->x1);
    cy = 0.5 * (a->y0 + a->y1);
    scale = w / (a->x1 - a->x0 + 2 * pad);
    h = (a->y1 - a->y0 + 2 * pad) * scale;
    if (h > 520.0) {
        scale *= 520.0 / h;
    }
    h = fmax(fmin(h, 520.0), 160.0);
    a->x0 = cx - 0.5 * w / scale;
    a->x1 = cx + 0.5 * w / scale;
    a->y0 = cy - 0.5 * h / scale;
    a->y1 = cy + 0.5 * h / scale;
    a->px0 = PLOT_LEFT;
    a->px1 = PLOT_LEFT + w;
    a->py0 = PLOT_TOP;
    a->py1 = PLOT_TOP + h;
    *height = PLOT_TOP + h + PLOT_BOTTOM + 54.0;
    return plot_step(fmax(a->x1 - a->x0, a->y1 - a->y0), 8);
}

static const char *const plot_bar_class[] = {"", "fibre", "sheath", "tendon"};
static const char *const plot_bar_colour[] = {"", "#c2261a", "#0b4f9c", "#222222"};
static const double plot_bar_width[] = {0, 1.6, 2.6, 3.4};

static void plot_node_xy(const dmm_input *in, const plot_state *st, double mag, uint32_t k,
                         double *x, double *y)
{
    *x = (double)in->xy[2 * k] + (st != NULL ? mag * st->u[2 * k] : 0.0);
    *y = (double)in->xy[2 * k + 1] + (st != NULL ? mag * st->u[2 * k + 1] : 0.0);
}

/* The panels (n1, n2, n4, n3 round the quadrilateral) and the bars of
 * one configuration: st NULL for the reference one. */
static void plot_truss(FILE *f, const plot_axes *a, const dmm_input *in, const plot_state *st,
                       double mag)
{
    static const int corner[4] = {0, 1, 3, 2};
    const char *state = st != NULL ? "final" : "initial";
    uint32_t p, b;
    int c;
    for (p = 0; p < in->n_panels; p++) {
        fprintf(f, "<polygon class=\"panel %s\" fill=\"%s\" fill-opacity=\"%s\" points=\"", state,
                st != NULL ? "#f0b878" : "#9fb4cc", st != NULL ? "0.55" : "0.35");
        for (c = 0; c < 4; c++) {
            double x, y;
            plot_node_xy(in, st, mag, in->panel[p].node[corner[c]], &x, &y);
            fprintf(f, "%s%.2f,%.2f", c ? " " : "", plot_px(a, x), plot_py(a, y));
        }
        fputs("\"/>\n", f);
    }
    for (b = 0; b < in->n_bars; b++) {
        const dmm_desc_bar *bar = &in->bar[b];
        double x0, y0, x1, y1;
        plot_node_xy(in, st, mag, bar->node[0], &x0, &y0);
        plot_node_xy(in, st, mag, bar->node[1], &x1, &y1);
        fprintf(f, "<line class=\"bar %s %s\" x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" "
                   "stroke=\"%s\" stroke-width=\"%.1f\" stroke-linecap=\"round\"%s/>\n",
                plot_bar_class[bar->type], state, plot_px(a, x0), plot_py(a, y0), plot_px(a, x1),
                plot_py(a, y1), plot_bar_colour[bar->type], plot_bar_width[bar->type],
                st != NULL ? "" : " stroke-dasharray=\"5 3\" stroke-opacity=\"0.55\"");
    }
}

/* A support: a filled triangle for a pin (x and y fixed), a hollow one on
 * a line for a roller (one direction fixed, the line along the free one). */
static void plot_support(FILE *f, double x, double y, int fix_x, int fix_y)
{
    double s = 7.0;
    if (fix_x && fix_y) {
        fprintf(f, "<path class=\"support pin\" d=\"M%.2f,%.2f l%.1f,%.1f h%.1f z\" fill=\"#333\"/>\n",
                x, y, -s, 1.6 * s, 2 * s);
    } else if (fix_y) {
        fprintf(f, "<path class=\"support roller-x\" d=\"M%.2f,%.2f l%.1f,%.1f h%.1f z "
                   "M%.2f,%.2f h%.1f\" fill=\"white\" stroke=\"#333\"/>\n",
                x, y, -s, 1.6 * s, 2 * s, x - 1.4 * s, y + 2.1 * s, 2.8 * s);
    } else {
        fprintf(f, "<path class=\"support roller-y\" d=\"M%.2f,%.2f l%.1f,%.1f v%.1f z "
                   "M%.2f,%.2f v%.1f\" fill=\"white\" stroke=\"#333\"/>\n",
                x, y, -1.6 * s, -s, 2 * s, x - 2.1 * s, y - 1.4 * s, 2.8 * s);
    }
}

static void plot_config_legend(FILE *f, double y)
{
    static const char *const name[] = {"fibre bundle", "tendon sheath", "tendon",
                                       "initial (dashed)", "panel, initial", "panel, final",
                                       "support"};
    double x = PLOT_LEFT;
    int k;
    for (k = 0; k < 7; k++) {
        double wk = 27 + 7.0 * (double)strlen(name[k]) + 14;
        if (x + wk > PLOT_W - PLOT_RIGHT) {
            x = PLOT_LEFT;
            y += 20;
        }
        if (k < 3) {
            fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
                       "stroke-width=\"%.1f\"/>\n", x, y - 4, x + 22, y - 4, plot_bar_colour[k + 1],
                    plot_bar_width[k + 1]);
        } else if (k == 3) {
            fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#555\" "
                       "stroke-width=\"1.6\" stroke-dasharray=\"5 3\"/>\n", x, y - 4, x + 22, y - 4);
        } else if (k < 6) {
            fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"22\" height=\"10\" fill=\"%s\" "
                       "fill-opacity=\"%s\"/>\n", x, y - 9, k == 4 ? "#9fb4cc" : "#f0b878",
                    k == 4 ? "0.35" : "0.55");
        } else {
            plot_support(f, x + 11, y - 11, 1, 1);
        }
        plot_label(f, x + 27, y, "start", "legend", name[k], 0);
        x += wk;
    }
}

static int plot_config_draw(const plot_opts *o, const dmm_input *in, const plot_state *st)
{
    plot_axes a;
    dmm_out out;
    double height, step, mag = o->magnify;
    char title[DMM_TEXT_PATH + 128], mtext[64] = "";
    uint32_t k;
    if (plot_config_fit(in, st, mag, o->pos[1]) != 0) {
        return DMM_EXIT_INPUT;
    }
    step = plot_config_axes(in, st, mag, &a, &height);
    if (mag != 1.0) {
        snprintf(mtext, sizeof mtext, ", displacements x%g", mag);
    }
    snprintf(title, sizeof title, "Initial and final configuration: %s (t = %g s%s)", in->dir,
             st->t, mtext);
    if (dmm_out_open(&out, "dmm plot", o->out) != 0) {
        return DMM_EXIT_INPUT;
    }
    plot_bad_coord = 0;
    plot_begin(out.f, PLOT_W, height, o->title ? o->title : title);
    plot_frame(out.f, &a, step, step, o->xlabel ? o->xlabel : "x (mm)",
               o->ylabel ? o->ylabel : "y (mm)");
    plot_truss(out.f, &a, in, NULL, mag);
    plot_truss(out.f, &a, in, st, mag);
    for (k = 0; k < in->n_nodes; k++) {
        if (in->fixed[2 * k] || in->fixed[2 * k + 1]) {
            plot_support(out.f, plot_px(&a, (double)in->xy[2 * k]), plot_py(&a, (double)in->xy[2 * k + 1]),
                         in->fixed[2 * k], in->fixed[2 * k + 1]);
        }
    }
    plot_config_legend(out.f, height - 34);
    fputs("</svg>\n", out.f);
    return plot_finish(&out);
}

static int plot_config_cmd(const plot_opts *o)
{
    static plot_state st;
    dmm_err e;
    if (o->n_pos != 2) {
        fprintf(stderr, "usage: dmm plot config MODEL_DIR RESULT.csv -o FILE.svg [--time T] "
                        "[--magnify K]\n");
        return DMM_EXIT_INPUT;
    }
    if (dmm_read_model(o->pos[0], NULL, 0, &plot_in, &e) != 0) {
        fprintf(stderr, "dmm plot: %s\n", e.msg);
        return DMM_EXIT_INPUT;
    }
    if (plot_read_state(o->pos[1], plot_in.n_nodes, o->time, &st) != 0) {
        return DMM_EXIT_INPUT;
    }
    return plot_config_draw(o, &plot_in, &st);
}

int dmm_cli_plot(int argc, char **argv)
{
    plot_opts o;
    if (argc < 1 || (strcmp(argv[0], "series") != 0 && strcmp(argv[0], "config") != 0)) {
        fprintf(stderr, "usage: dmm plot series|config ... (see dmm --help)\n");
        return DMM_EXIT_INPUT;
    }
    if (plot_options(argc - 1, argv + 1, &o, argv[0][0] == 's') != 0) {
        return DMM_EXIT_INPUT;
    }
    return argv[0][0] == 's' ? plot_series_cmd(&o) : plot_config_cmd(&o);
}
