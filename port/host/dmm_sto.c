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
#include <string.h>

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
