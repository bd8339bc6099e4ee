/*
 * dmm_signal.c - time-series input files: plain text and OpenSim storage
 * (.sto / .mot), read into the caller's arrays with every value checked.
 */
#include "dmm_signal.h"

#include <ctype.h>
#include <dirent.h>
#include <sys/stat.h>
#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Fields a line of DMM_SIGNAL_MAX_LINE characters can hold. */
#define DMM_SIGNAL_MAX_FIELDS (DMM_SIGNAL_MAX_LINE / 2 + 1)

typedef struct {
    const dmm_signal_spec *spec;
    dmm_signal *out;
    dmm_text text;
    dmm_err *e;
    char **field;      /* [DMM_SIGNAL_MAX_FIELDS] fields of the current line */
    uint32_t *map;     /* [cols] field of value column c */
    const char **name; /* [cols] the column's label (file's, else spec's), or NULL */
    uint32_t width;    /* fields every row has */
    uint32_t labels;   /* storage: line of the labels; 0 for plain text */
} dmm_sig;

/* ----------------------------------------------------------------- text */

static int dmm_sig_sep(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f' ||
           c == ',';
}

/* Splits line in place at blanks and commas (as dmm_text_fields, without
 * its limit of 8: the caller has checked the line's length). */
static uint32_t dmm_sig_split(char *line, char **field)
{
    uint32_t n = 0;
    char *p = line;
    for (;;) {
        while (*p != '\0' && dmm_sig_sep(*p)) {
            p++;
        }
        if (*p == '\0') {
            return n;
        }
        field[n++] = p;
        while (*p != '\0' && !dmm_sig_sep(*p)) {
            p++;
        }
        if (*p != '\0') {
            *p++ = '\0';
        }
    }
}

/* Splits the label line of a storage file in place.  With a tab in it,
 * at tabs only, as OpenSim 4's STOFileAdapter reads it, so that a label
 * may hold spaces ("knee angle r"): a run of tabs is one separator and the
 * blanks around a label are dropped.  Without one, at blanks and commas,
 * as the rows (and OpenSim 3's Storage, which split on any white space). */
static uint32_t dmm_sig_split_labels(char *line, char **field)
{
    uint32_t n = 0;
    char *p = line;
    if (strchr(line, '\t') == NULL) {
        return dmm_sig_split(line, field);
    }
    while (*p != '\0') {
        char *start, *end;
        while (*p == '\t' || (*p != '\0' && dmm_sig_sep(*p) && *p != ',')) {
            p++; /* tabs, and the blanks that open a label */
        }
        start = p;
        while (*p != '\0' && *p != '\t') {
            p++;
        }
        end = p;
        while (end > start && dmm_sig_sep(end[-1]) && end[-1] != ',') {
            end--;
        }
        if (*p != '\0') {
            p++;
        }
        if (end > start) {
            *end = '\0';
            field[n++] = start;
        }
    }
    return n;
}

/* Whether a row has an empty field: a comma with only blanks between it
 * and the start of the row, the comma before it, or the end of the row
 * ("0.1,, 0.2", "0, 1,").  dmm_sig_split would close it up, and the
 * values after it would move into the wrong columns. */
static int dmm_sig_hole(const char *line)
{
    const char *p = line;
    int filled = 0; /* a field since the start or the last comma */
    for (; *p != '\0'; p++) {
        if (*p == ',') {
            if (!filled) {
                return 1;
            }
            filled = 0;
        } else if (!dmm_sig_sep(*p)) {
            filled = 1;
        }
    }
    return strchr(line, ',') != NULL && !filled;
}

static int dmm_sig_icmp(const char *a, const char *b)
{
    while (*a != '\0' && tolower((unsigned char)*a) == tolower((unsigned char)*b)) {
        a++;
        b++;
    }
    return tolower((unsigned char)*a) - tolower((unsigned char)*b);
}

/* Whether path ends in .sto or .mot, ignoring case. */
static int dmm_sig_storage_name(const char *path)
{
    size_t n = strlen(path);
    return n >= 4u && (dmm_text_ieq(path + n - 4u, ".sto") ||
                       dmm_text_ieq(path + n - 4u, ".mot"));
}

/* Whether the characters q..r are `word`, ignoring case. */
static int dmm_sig_span_is(const char *q, const char *r, const char *word)
{
    while (q < r && *word != '\0' &&
           tolower((unsigned char)*q) == tolower((unsigned char)*word)) {
        q++;
        word++;
    }
    return q == r && *word == '\0';
}

/* The number of the line that is `endheader` (its comment cut off and
 * blanks trimmed, as dmm_text_next sees it), or 0. */
static uint32_t dmm_sig_endheader(const char *p)
{
    uint32_t line = 1;
    for (;;) {
        const char *end = strchr(p, '\n');
        const char *hash, *q = p, *r;
        if (end == NULL) {
            end = p + strlen(p);
        }
        hash = memchr(p, '#', (size_t)(end - p));
        r = hash != NULL ? hash : end;
        while (q < r && isspace((unsigned char)*q)) {
            q++;
        }
        while (r > q && isspace((unsigned char)r[-1])) {
            r--;
        }
        if (dmm_sig_span_is(q, r, "endheader")) {
            return line;
        }
        if (*end == '\0') {
            return 0;
        }
        p = end + 1;
        line++;
    }
}

/* A label or data line: refused when longer than the reader takes. */
static int dmm_sig_length(dmm_sig *c, const char *line)
{
    if (strlen(line) > (size_t)DMM_SIGNAL_MAX_LINE) {
        dmm_err_set(c->e, c->text.path, c->text.line,
                    "line is longer than %d characters", DMM_SIGNAL_MAX_LINE);
        return -1;
    }
    return 0;
}

/* "motion u3x", "load 2", or `what` alone for a single column. */
static void dmm_sig_colname(const dmm_sig *c, uint32_t col, char *buf, size_t cap)
{
    const char *what = c->spec->what;
    if (c->spec->cols == 1u) {
        snprintf(buf, cap, "%s", what);
    } else if (c->name[col] != NULL) {
        snprintf(buf, cap, "%s %s", what, c->name[col]);
    } else {
        snprintf(buf, cap, "%s %u", what, (unsigned)(col + 1u));
    }
}

/* What a plain row holds: "time u3x u3y", "time activation", or
 * "time and 40 load values" when the labels are too long to list. */
static void dmm_sig_row_form(const dmm_signal_spec *s, char *buf, size_t cap)
{
    uint32_t k;
    size_t n;
    if (s->labels == NULL) {
        if (s->cols == 1u) {
            snprintf(buf, cap, "time %s", s->what);
        } else {
            snprintf(buf, cap, "time and %u %s values", (unsigned)s->cols, s->what);
        }
        return;
    }
    snprintf(buf, cap, "time");
    n = strlen(buf);
    for (k = 0; k < s->cols; k++) {
        size_t m = strlen(s->labels[k]);
        if (n + 1u + m + 1u > cap || n + 1u + m > 120u) {
            snprintf(buf, cap, "time and %u %s values", (unsigned)s->cols, s->what);
            return;
        }
        buf[n] = ' ';
        memcpy(buf + n + 1u, s->labels[k], m + 1u);
        n += 1u + m;
    }
}

/* -------------------------------------------------------------- storage */

typedef struct {
    const char *label;
    uint32_t col;
} dmm_sig_label;

static int dmm_sig_label_order(const void *pa, const void *pb)
{
    const dmm_sig_label *a = pa, *b = pb;
    int d = dmm_sig_icmp(a->label, b->label);
    if (d != 0) {
        return d;
    }
    return a->col < b->col ? -1 : (a->col > b->col ? 1 : 0);
}

/* No two columns with the same label (ignoring case): sorted, neighbours
 * compared. */
static int dmm_sig_unique(dmm_sig *c, uint32_t n)
{
    dmm_sig_label *l = malloc((size_t)n * sizeof *l);
    uint32_t k;
    int rc = 0;
    if (l == NULL) {
        dmm_err_set(c->e, c->text.path, 0, "out of memory");
        return -1;
    }
    for (k = 0; k < n; k++) {
        l[k].label = c->field[k];
        l[k].col = k;
    }
    qsort(l, n, sizeof *l, dmm_sig_label_order);
    for (k = 1; k < n && rc == 0; k++) {
        if (dmm_sig_icmp(l[k - 1u].label, l[k].label) == 0) {
            dmm_err_set(c->e, c->text.path, c->text.line,
                        "columns %u and %u have the same label '%s'",
                        (unsigned)(l[k - 1u].col + 1u), (unsigned)(l[k].col + 1u),
                        l[k].label);
            rc = -1;
        }
    }
    free(l);
    return rc;
}

/* Field of label `want` among the data labels (1..n-1), or 0. */
static uint32_t dmm_sig_find(const dmm_sig *c, uint32_t n, const char *want)
{
    uint32_t j;
    for (j = 1; j < n; j++) {
        if (dmm_text_ieq(c->field[j], want)) {
            return j;
        }
    }
    return 0;
}

/* Skips the header up to `endheader` (line hdr), reads the label line and
 * maps the value columns to its fields: by label when every wanted label
 * is there, else in order when the count matches. */
static int dmm_sig_labels(dmm_sig *c, uint32_t hdr)
{
    const dmm_signal_spec *s = c->spec;
    char *line;
    uint32_t n, k, missing = 0;
    int by_label = s->labels != NULL;
    do {
        line = dmm_text_next(&c->text);
    } while (line != NULL && c->text.line < hdr);
    line = dmm_text_next(&c->text);
    if (line == NULL) {
        dmm_err_set(c->e, c->text.path, hdr,
                    "'endheader' is not followed by a line of column labels "
                    "(time, then one per column)");
        return -1;
    }
    if (dmm_sig_length(c, line) != 0) {
        return -1;
    }
    c->labels = c->text.line;
    n = dmm_sig_split_labels(line, c->field);
    if (n == 0u || !dmm_text_ieq(c->field[0], "time")) {
        dmm_err_set(c->e, c->text.path, c->labels,
                    "the first column label is '%s', not 'time' (the line after "
                    "'endheader' labels the columns, time first)",
                    n == 0u ? "" : c->field[0]);
        return -1;
    }
    if (dmm_sig_unique(c, n) != 0) {
        return -1;
    }
    for (k = 0; by_label && k < s->cols; k++) {
        c->map[k] = dmm_sig_find(c, n, s->labels[k]);
        if (c->map[k] == 0u) {
            by_label = 0;
            missing = k;
        }
    }
    if (!by_label) {
        if (n - 1u != s->cols) {
            if (s->labels != NULL) {
                dmm_err_set(c->e, c->text.path, c->labels,
                            "no column labelled '%s', and %u data columns for %u "
                            "%s inputs (columns are matched by label, or taken in "
                            "order when there are as many as inputs)",
                            s->labels[missing], (unsigned)(n - 1u), (unsigned)s->cols,
                            s->what);
            } else {
                dmm_err_set(c->e, c->text.path, c->labels,
                            "expected %u data columns after time (%s), found %u",
                            (unsigned)s->cols, s->what, (unsigned)(n - 1u));
            }
            return -1;
        }
        for (k = 0; k < s->cols; k++) {
            c->map[k] = k + 1u;
        }
    }
    for (k = 0; k < s->cols; k++) {
        c->name[k] = c->field[c->map[k]]; /* in the file's text, kept open */
    }
    c->width = n;
    return 0;
}

/* ------------------------------------------------------------------ rows */

static int dmm_sig_range(dmm_sig *c, uint32_t col, float x, const char *text)
{
    const dmm_signal_spec *s = c->spec;
    char name[160];
    if (x >= s->lo && x <= s->hi) {
        return 0;
    }
    dmm_sig_colname(c, col, name, sizeof name);
    if (s->lo == -FLT_MAX) {
        dmm_err_set(c->e, c->text.path, c->text.line, "%s %s is above %g", name,
                    text, (double)s->hi);
    } else if (s->hi == FLT_MAX) {
        dmm_err_set(c->e, c->text.path, c->text.line, "%s %s is below %g", name,
                    text, (double)s->lo);
    } else {
        dmm_err_set(c->e, c->text.path, c->text.line, "%s %s is outside [%g, %g]",
                    name, text, (double)s->lo, (double)s->hi);
    }
    return -1;
}

static int dmm_sig_row(dmm_sig *c, char *line)
{
    dmm_signal *o = c->out;
    const char *path = c->text.path;
    uint32_t ln = c->text.line, n, k = o->len, col;
    int hole;
    if (dmm_sig_length(c, line) != 0) {
        return -1;
    }
    hole = dmm_sig_hole(line);
    n = dmm_sig_split(line, c->field);
    if (n != c->width) {
        if (c->labels != 0u) {
            dmm_err_set(c->e, path, ln,
                        "expected %u fields, one per label on line %u, found %u",
                        (unsigned)c->width, (unsigned)c->labels, (unsigned)n);
        } else {
            char form[160];
            dmm_sig_row_form(c->spec, form, sizeof form);
            dmm_err_set(c->e, path, ln, "expected %u fields (%s), found %u",
                        (unsigned)c->width, form, (unsigned)n);
        }
        return -1;
    }
    if (hole) {
        dmm_err_set(c->e, path, ln,
                    "empty field: two commas with nothing between them, or a comma "
                    "at the start or end of the row (fields are separated by blanks "
                    "or one comma)");
        return -1;
    }
    if (k >= o->cap) {
        dmm_err_set(c->e, path, ln, "more than %u samples", (unsigned)o->cap);
        return -1;
    }
    if (dmm_text_float(c->field[0], "time", path, ln, &o->t[k], c->e) != 0) {
        return -1;
    }
    for (col = 0; col < c->spec->cols; col++) {
        char name[160];
        const char *text = c->field[c->map[col]];
        float *v = o->v + (size_t)col * o->cap + k;
        dmm_sig_colname(c, col, name, sizeof name);
        if (dmm_text_float(text, name, path, ln, v, c->e) != 0 ||
            dmm_sig_range(c, col, *v, text) != 0) {
            return -1;
        }
    }
    if (k > 0u && !(o->t[k] > o->t[k - 1u])) {
        dmm_err_set(c->e, path, ln,
                    "time %s does not increase (previous sample at %g); times "
                    "must be strictly increasing",
                    c->field[0], (double)o->t[k - 1u]);
        return -1;
    }
    if (o->line != NULL) {
        o->line[k] = ln;
    }
    o->len++;
    return 0;
}

/* ------------------------------------------------------------------ read */

static int dmm_sig_body(dmm_sig *c)
{
    const dmm_signal_spec *s = c->spec;
    uint32_t hdr = dmm_sig_endheader(c->text.cursor);
    char *line;
    if (hdr == 0u && dmm_sig_storage_name(c->text.path)) {
        dmm_err_set(c->e, c->text.path, 0,
                    "no 'endheader' line: an OpenSim storage file (.sto, .mot) has "
                    "header lines ending with one, then the column labels");
        return -1;
    }
    if (hdr != 0u) {
        if (dmm_sig_labels(c, hdr) != 0) {
            return -1;
        }
    } else {
        uint32_t k;
        for (k = 0; k < s->cols; k++) {
            c->map[k] = k + 1u;
            c->name[k] = s->labels != NULL ? s->labels[k] : NULL;
        }
        c->width = s->cols + 1u;
    }
    while ((line = dmm_text_next(&c->text)) != NULL) {
        if (dmm_sig_row(c, line) != 0) {
            return -1;
        }
    }
    if (c->out->len == 0u) {
        if (c->labels != 0u) {
            dmm_err_set(c->e, c->text.path, 0, "no samples (rows after the labels on line %u)",
                        (unsigned)c->labels);
        } else {
            char form[160];
            dmm_sig_row_form(s, form, sizeof form);
            dmm_err_set(c->e, c->text.path, 0, "no samples (lines '%s')", form);
        }
        return -1;
    }
    return 0;
}

int dmm_signal_read(const char *path, const dmm_signal_spec *spec,
                    dmm_signal *out, dmm_err *e)
{
    dmm_sig c;
    int rc = -1;
    uint32_t k;
    out->path = path;
    out->len = 0;
    out->cols = spec->cols;
    if (spec->cols == 0u) {
        dmm_err_set(e, path, 0, "no %s columns to read", spec->what);
        return -1;
    }
    memset(&c, 0, sizeof c);
    c.spec = spec;
    c.out = out;
    c.e = e;
    if (dmm_text_open(&c.text, path, e) != 0) {
        return -1;
    }
    c.field = malloc((size_t)DMM_SIGNAL_MAX_FIELDS * sizeof *c.field);
    c.map = malloc((size_t)spec->cols * sizeof *c.map);
    c.name = malloc((size_t)spec->cols * sizeof *c.name);
    if (c.field == NULL || c.map == NULL || c.name == NULL) {
        dmm_err_set(e, path, 0, "out of memory");
    } else {
        rc = dmm_sig_body(&c);
    }
    free((void *)c.field);
    free(c.map);
    free((void *)c.name);
    dmm_text_close(&c.text);
    if (rc != 0) {
        out->len = 0;
        return -1;
    }
    /* columns were filled cap apart; close them up to len apart */
    for (k = 1; k < spec->cols && out->len < out->cap; k++) {
        memmove(out->v + (size_t)k * out->len, out->v + (size_t)k * out->cap,
                (size_t)out->len * sizeof *out->v);
    }
    return 0;
}

/* ----------------------------------------------------------- locate, at */

int dmm_signal_locate(const char *dir, const char *name, const char *key,
                      const char *src_path, uint32_t src_line, char *path,
                      dmm_err *e)
{
    char sub[DMM_TEXT_PATH], base[DMM_TEXT_PATH];
    const char *slash;
    struct stat st;
    DIR *d;
    int found;
    if (name[0] == '/') {
        snprintf(path, DMM_TEXT_PATH, "%s", name);
    } else {
        snprintf(path, DMM_TEXT_PATH, "%s/%s", dir, name);
    }
    if (stat(path, &st) == 0) {
        return 0; /* there (not opened: a FIFO would block); the reader
                     refuses what is not a regular file */
    }
    slash = strrchr(path, '/');
    snprintf(sub, sizeof sub, "%.*s", (int)(slash - path), path);
    snprintf(base, sizeof base, "%s", slash + 1);
    found = dmm_text_find(sub, base, path, DMM_TEXT_PATH, e);
    if (found == 1) {
        return 0;
    }
    d = found < 0 ? opendir(sub) : NULL;
    if (d != NULL) {
        closedir(d); /* the directory is there: two names match, e says which */
        return -1;
    }
    dmm_err_set(e, src_path, src_line, "%s '%s' is missing (no %s/%s)", key, name,
                sub, base);
    return -1;
}

float dmm_signal_at(const dmm_signal *s, uint32_t col, float t)
{
    const float *v;
    uint32_t lo = 0, hi;
    float w;
    if (s->len == 0u || col >= s->cols) {
        return 0.0f;
    }
    v = s->v + (size_t)col * s->len;
    hi = s->len - 1u;
    if (t <= s->t[0]) {
        return v[0];
    }
    if (t >= s->t[hi]) {
        return v[hi];
    }
    while (hi - lo > 1u) { /* t[lo] < t < t[hi] */
        uint32_t mid = lo + (hi - lo) / 2u;
        if (s->t[mid] <= t) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    w = (t - s->t[lo]) / (s->t[hi] - s->t[lo]);
    return v[lo] + w * (v[hi] - v[lo]);
}
