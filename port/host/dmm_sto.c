/*
 * dmm_sto.c - the OpenSim storage headers of `dmm run` (dmm_sto.h).
 *
 * What OpenSim's readers make of a header line (osimCommon, read for the
 * grammar; docs/file-formats.md has the summary):
 * - Storage::parseHeaders (the reader of version 1 files): the line's
 *   first token, up to a space, tab or '=', is a key when it is one of
 *   name, nr, nRows, datarows, nc, nColumns, datacolumns, units, version,
 *   inDegrees, Angles, endheader or a SIMM word (#, range, wrap, event,
 *   ...); otherwise the first line is the table's name.
 * - DelimFileAdapter::extendRead (STOFileAdapter): a line matching
 *   "[ \t]*endheader[ \t]*" ends the header; a line matching
 *   "[0-9][0-9.\t -]+" before it is an error ("Missing end of header
 *   block"); any line matching "(.*)=(.*)" with a key and a value is a
 *   metadata key, whatever it says; the others make up the "header" text.
 * - createSTOFileAdapterForReading: the first line containing "endheader"
 *   anywhere ends its search for a DataType key.
 */
#include "dmm_sto.h"

#include <ctype.h>
#include <math.h>
#include <string.h>

#include "dmm_csv.h"

/* Words that Storage::parseHeaders takes as keys (and endheader). */
static const char *const dmm_sto_keywords[] = {
    "name", "nr", "nrows", "datarows", "nc", "ncolumns", "datacolumns", "units",
    "version", "indegrees", "angles", "endheader", "#", "range", "wrap", "event",
    "enforce_loops", "enforce_constraints", "calc_derivatives", "datatype",
    "opensimversion"};

/* Whether the n bytes at a are the word b, ignoring case. */
static int dmm_sto_ieq_n(const char *a, const char *b, size_t n)
{
    size_t k;
    if (strlen(b) != n) {
        return 0;
    }
    for (k = 0; k < n; k++) {
        if (tolower((unsigned char)a[k]) != tolower((unsigned char)b[k])) {
            return 0;
        }
    }
    return 1;
}

/* Would DelimFileAdapter take the line for a data row? */
static int dmm_sto_is_data_line(const char *s)
{
    if (!isdigit((unsigned char)s[0])) {
        return 0;
    }
    for (; *s != '\0'; s++) {
        if (!isdigit((unsigned char)*s) && strchr(".\t -", *s) == NULL) {
            return 0;
        }
    }
    return 1;
}

/* A name line that a reader would take for something else. */
static int dmm_sto_unsafe(const char *s)
{
    size_t k, tok;
    while (*s == ' ' || *s == '\t') {
        s++;
    }
    if (*s == '\0' || dmm_sto_is_data_line(s)) {
        return 1;
    }
    for (tok = 0; s[tok] != '\0' && s[tok] != ' ' && s[tok] != '\t'; tok++) {
    }
    for (k = 0; k < sizeof dmm_sto_keywords / sizeof dmm_sto_keywords[0]; k++) {
        if (dmm_sto_ieq_n(s, dmm_sto_keywords[k], tok)) {
            return 1;
        }
    }
    return 0;
}

void dmm_sto_name_line(const char *name, char *buf, size_t cap)
{
    char clean[512];
    size_t n = 0;
    if (cap == 0) {
        return;
    }
    for (; *name != '\0' && n + 2 < sizeof clean; name++) {
        unsigned char c = (unsigned char)*name;
        char out = '_';
        if (c >= 0x20 && c < 0x7F && c != '=') {
            out = (char)c;
        }
        clean[n++] = out;
        if (n >= 3 && dmm_sto_ieq_n(clean + n - 3, "end", 3) &&
            strlen(name) >= 7 && dmm_sto_ieq_n(name + 1, "header", 6)) {
            clean[n++] = '_'; /* "end_header": no reader stops at it */
        }
    }
    clean[n] = '\0';
    snprintf(buf, cap, "%s%s", dmm_sto_unsafe(clean) ? "dmm " : "", clean);
}

void dmm_sto_header(FILE *f, const char *dir, unsigned rows, unsigned columns)
{
    char line[512];
    dmm_sto_name_line(dir, line, sizeof line);
    fprintf(f, "%s\nversion=1\nnRows=%u\nnColumns=%u\ninDegrees=yes\n", line, rows,
            columns);
    /* no '=' in a comment: OpenSim would read it as a key */
    fprintf(f, "# DMM dynamic muscle model: units mm, N, s; alpha in degrees,\n"
               "# lambda in N/mm^2, volume is V/V0.\nendheader\n");
}

/* ------------------------------------------------------------ names */

static int dmm_sto_name_char(int c)
{
    return isalnum(c) || c == '_' || c == '.' || c == '-';
}

void dmm_sto_name_from_dir(const char *dir, char *buf, size_t cap)
{
    size_t end = strlen(dir), start, n = 0;
    if (cap == 0) {
        return;
    }
    while (end > 1 && dir[end - 1] == '/') {
        end--;
    }
    start = end;
    while (start > 0 && dir[start - 1] != '/') {
        start--;
    }
    for (; start < end && n + 1 < cap; start++) {
        unsigned char c = (unsigned char)dir[start];
        char out = '_';
        if (c < 0x80 && dmm_sto_name_char(c)) {
            out = (char)c;
        }
        buf[n++] = out;
    }
    buf[n] = '\0';
    if (n == 0 || strcmp(buf, ".") == 0 || strcmp(buf, "..") == 0) {
        snprintf(buf, cap, "muscle");
    }
}

int dmm_sto_name_valid(const char *name)
{
    size_t n;
    for (n = 0; name[n] != '\0'; n++) {
        if ((unsigned char)name[n] >= 0x80 || !dmm_sto_name_char((unsigned char)name[n])) {
            return 0;
        }
    }
    return n >= 1 && n < DMM_STO_NAME;
}

/* ------------------------------------------------------------ SI form */

/* Which groups of columns the model has (dmm_csv.c's rules). */
static int dmm_sto_has_fibres(const dmm_model *m)
{
    unsigned k;
    for (k = 0; k < m->n_bars; k++) {
        if (m->bar[k].type == (uint8_t)DMM_BAR_FIBRE) {
            return 1;
        }
    }
    return 0;
}

/* The columns after time: OpenSim's output name, and whether it applies
 * (docs/file-formats.md has the mapping from DMM's outputs). */
enum {
    DMM_STO_EXC, DMM_STO_ACT, DMM_STO_LEN, DMM_STO_FORCE, DMM_STO_FORCE_NORM,
    DMM_STO_FL, DMM_STO_FL_NORM, DMM_STO_FV, DMM_STO_FV_NORM, DMM_STO_PEN,
    DMM_STO_COS_PEN, DMM_STO_TL, DMM_STO_TS, DMM_STO_N
};
static const char *const dmm_sto_si_label[DMM_STO_N] = {
    "excitation", "activation", "length", "tendon_force", "normalized_tendon_force",
    "fiber_length", "normalized_fiber_length", "fiber_velocity",
    "normalized_fiber_velocity", "pennation_angle", "cos_pennation_angle",
    "tendon_length", "tendon_strain"};

static int dmm_sto_si_has(const dmm_sto_si *w, int col)
{
    const dmm_model *m = w->model;
    switch (col) {
    case DMM_STO_FORCE_NORM:
        return w->f0 > 0.0f;
    case DMM_STO_FL:
    case DMM_STO_FL_NORM:
    case DMM_STO_FV:
    case DMM_STO_FV_NORM:
        return dmm_sto_has_fibres(m);
    case DMM_STO_PEN:
    case DMM_STO_COS_PEN:
        return m->n_panels > 0u;
    case DMM_STO_TL:
    case DMM_STO_TS:
        return m->tendon >= 0;
    default:
        return 1;
    }
}

unsigned dmm_sto_si_columns(const dmm_sto_si *w)
{
    unsigned n = 1u;
    int col;
    for (col = 0; col < DMM_STO_N; col++) {
        n += (unsigned)dmm_sto_si_has(w, col);
    }
    return n;
}

void dmm_sto_si_header(FILE *f, const dmm_sto_si *w, unsigned rows)
{
    char line[DMM_STO_NAME + 8];
    int col;
    dmm_sto_name_line(w->name, line, sizeof line);
    fprintf(f, "%s\nversion=1\nnRows=%u\nnColumns=%u\ninDegrees=no\n", line, rows,
            dmm_sto_si_columns(w));
    /* no '=' in a comment: OpenSim would read it as a key */
    fprintf(f, "# DMM dynamic muscle model: the outputs of muscle %s under OpenSim's "
               "muscle output names,\n# in m, N, s, m/s and radians.\nendheader\ntime",
            w->name);
    for (col = 0; col < DMM_STO_N; col++) {
        if (dmm_sto_si_has(w, col)) {
            fprintf(f, "\t%s|%s", w->name, dmm_sto_si_label[col]);
        }
    }
    fputc('\n', f);
}

/* The mean pennation over the panels (radians), of each panel's angle
 * taken positive as OpenSim's is: alpha<p> is signed by the panel's
 * orientation, so a muscle drawn below its line of action has negative
 * angles and the two halves of a bipennate one cancel (a mean of 0, a
 * cosine of 1, where every panel is pennate). */
static double dmm_sto_pennation(const dmm_instance *s)
{
    double sum = 0.0;
    unsigned k, n = s->model->n_panels;
    for (k = 0; k < n; k++) {
        sum += fabs((double)s->out.panel_alpha[k]);
    }
    return n > 0u ? sum / (double)n * (3.14159265358979323846 / 180.0) : 0.0;
}

/* The origin-insertion distance along x (mm), positive as the model's. */
static double dmm_sto_length(const dmm_instance *s)
{
    const dmm_model *m = s->model;
    unsigned ins = 2u * m->insertion, org = 2u * m->origin;
    double d = ((double)m->x0[ins] + (double)s->u[ins]) -
               ((double)m->x0[org] + (double)s->u[org]);
    return m->muscle_len0 < 0.0f ? -d : d;
}

static double dmm_sto_si_value(const dmm_sto_si *w, const dmm_instance *s, int col)
{
    const dmm_outputs *o = &s->out;
    switch (col) {
    case DMM_STO_EXC:
        return (double)s->excitation;
    case DMM_STO_ACT:
        return (double)s->activation;
    case DMM_STO_LEN:
        return dmm_sto_length(s) / 1000.0;
    case DMM_STO_FORCE:
        return (double)o->muscle_force;
    case DMM_STO_FORCE_NORM:
        return (double)(o->muscle_force / w->f0);
    case DMM_STO_FL:
        return (double)o->fibre_length / 1000.0;
    case DMM_STO_FL_NORM:
        return (double)o->fibre_length_norm;
    case DMM_STO_FV:
        return (double)o->fibre_velocity / 1000.0;
    case DMM_STO_FV_NORM:
        return (double)o->fibre_velocity_norm;
    case DMM_STO_PEN:
        return dmm_sto_pennation(s);
    case DMM_STO_COS_PEN:
        return cos(dmm_sto_pennation(s));
    case DMM_STO_TL:
        return (double)o->tendon_length / 1000.0;
    default:
        return (double)o->tendon_strain;
    }
}

/* A value as the CSV prints one: the single-precision number, with the
 * fewest digits that read back as it (the model computes in float). */
static void dmm_sto_put(FILE *f, double x, int first)
{
    char buf[40];
    size_t n = 0;
    if (!first) {
        buf[n++] = '\t';
    }
    n += dmm_csv_float(buf + n, sizeof buf - n, (float)x);
    fwrite(buf, 1, n, f);
}

void dmm_sto_si_row(FILE *f, const dmm_sto_si *w, const dmm_instance *s, float t)
{
    int col;
    dmm_sto_put(f, (double)t, 1);
    for (col = 0; col < DMM_STO_N; col++) {
        if (dmm_sto_si_has(w, col)) {
            dmm_sto_put(f, dmm_sto_si_value(w, s, col), 0);
        }
    }
    fputc('\n', f);
}
