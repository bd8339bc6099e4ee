/*
 * dmm_result.c - reading a result CSV back: the header's columns, and
 * every data row checked against it.
 */
#include "dmm_result.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#include "dmm_in.h"

/* The next line of r->f, without its line end (LF or CRLF): its length,
 * 0 at the end of the file, -1 after a message when it holds a NUL byte
 * (the rest of the line would be silently dropped). */
static long dmm_result_getline(dmm_result *r)
{
    ssize_t n = getline(&r->line, &r->cap, r->f);
    if (n <= 0) {
        return 0;
    }
    if (strlen(r->line) != (size_t)n) {
        fprintf(stderr, "dmm %s: %s:%ld: not a text file (contains a NUL byte)\n", r->cmd,
                r->path, r->lineno + 1);
        return -1;
    }
    r->line[strcspn(r->line, "\r\n")] = '\0';
    return (long)n;
}

/* Fields of a comma-separated line. */
static int dmm_result_count(const char *s)
{
    int n = 1;
    for (; *s != '\0'; s++) {
        n += *s == ',';
    }
    return n;
}

/* The name of column c, for messages: into buf. */
static void dmm_result_name(const dmm_result *r, int c, char *buf, size_t cap)
{
    const char *p = r->header;
    size_t len;
    int k;
    for (k = 0; k < c && p != NULL; k++) {
        p = strchr(p, ',');
        p = p != NULL ? p + 1 : NULL;
    }
    if (p == NULL) {
        snprintf(buf, cap, "%d", c + 1);
        return;
    }
    len = strcspn(p, ",");
    snprintf(buf, cap, "%.*s", (int)(len < cap ? len : cap - 1u), p);
}

void dmm_result_close(dmm_result *r)
{
    if (r->f != NULL) {
        fclose(r->f);
    }
    free(r->line);
    free(r->header);
    free(r->val);
    r->f = NULL;
    r->line = r->header = NULL;
    r->val = NULL;
}

int dmm_result_open(dmm_result *r, const char *path, const char *cmd)
{
    char why[256];
    long got;
    memset(r, 0, sizeof *r);
    r->path = path;
    r->cmd = cmd;
    r->f = dmm_in_open(path, why, sizeof why);
    if (r->f == NULL) {
        fprintf(stderr, "dmm %s: %s: %s\n", cmd, path, why);
        return -1;
    }
    got = dmm_result_getline(r);
    if (got <= 0) {
        if (got == 0) {
            fprintf(stderr, "dmm %s: %s: empty (no header row)\n", cmd, path);
        }
        dmm_result_close(r);
        return -1;
    }
    r->lineno = 1;
    /* a UTF-8 byte order mark, as a spreadsheet saving "CSV UTF-8" writes */
    r->header = strdup(strncmp(r->line, "\xEF\xBB\xBF", 3) == 0 ? r->line + 3 : r->line);
    if (r->header != NULL) {
        r->n_cols = dmm_result_count(r->header); /* at least 1 */
        r->val = malloc(sizeof *r->val * (size_t)r->n_cols);
    }
    if (r->header == NULL || r->val == NULL) {
        fprintf(stderr, "dmm %s: %s: out of memory\n", cmd, path);
        dmm_result_close(r);
        return -1;
    }
    return 0;
}

int dmm_result_column(const dmm_result *r, const char *name)
{
    const char *p = r->header;
    size_t len = strlen(name);
    int c = 0;
    for (;;) {
        size_t flen = strcspn(p, ",");
        if (flen == len && strncmp(p, name, len) == 0) {
            return c;
        }
        if (p[flen] == '\0') {
            return -1;
        }
        p += flen + 1u;
        c++;
    }
}

/* The fields of the current line into r->val. */
static int dmm_result_parse(dmm_result *r)
{
    char *p = r->line, name[64];
    int c, n = dmm_result_count(r->line);
    if (n != r->n_cols) {
        fprintf(stderr, "dmm %s: %s:%ld: %d fields, but the header has %d\n", r->cmd,
                r->path, r->lineno, n, r->n_cols);
        return -1;
    }
    for (c = 0; c < n; c++) {
        char *end;
        size_t flen = strcspn(p, ",");
        r->val[c] = strtod(p, &end);
        if (end == p || end != p + flen || !isfinite(r->val[c])) {
            dmm_result_name(r, c, name, sizeof name);
            fprintf(stderr, "dmm %s: %s:%ld: column '%s': '%.*s' is not a finite number\n",
                    r->cmd, r->path, r->lineno, name, (int)(flen < 40u ? flen : 40u), p);
            return -1;
        }
        p += flen + 1u;
    }
    return 0;
}

int dmm_result_next(dmm_result *r)
{
    long blank = 0; /* the first blank line seen, if any */
    for (;;) {
        long got = dmm_result_getline(r);
        if (got <= 0) {
            return (int)got; /* blank lines at the end are allowed */
        }
        r->lineno++;
        if (r->line[0] != '\0') {
            break;
        }
        blank = blank != 0 ? blank : r->lineno;
    }
    if (blank != 0) {
        fprintf(stderr, "dmm %s: %s:%ld: blank line among the rows\n", r->cmd, r->path,
                blank);
        return -1;
    }
    return dmm_result_parse(r) == 0 ? 1 : -1;
}

int dmm_result_rewind(dmm_result *r)
{
    rewind(r->f);
    r->lineno = 0;
    if (getline(&r->line, &r->cap, r->f) <= 0) {
        fprintf(stderr, "dmm %s: %s: changed while being read\n", r->cmd, r->path);
        return -1;
    }
    r->lineno = 1;
    return 0;
}
