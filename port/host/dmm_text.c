/*
 * dmm_text.c - host text input: files, lines, fields, strict numbers.
 */
#include "dmm_text.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dmm_in.h"

#define DMM_TEXT_MAX_SIZE (64u * 1024u * 1024u)

void dmm_err_set(dmm_err *e, const char *path, uint32_t line, const char *fmt,
                 ...)
{
    char what[1024];
    va_list ap;
    va_start(ap, fmt);
    /* clang-analyzer 14 misreads va_start here (valist.Uninitialized) */
    vsnprintf(what, sizeof what, fmt, ap); /* NOLINT(clang-analyzer-valist.Uninitialized) */
    va_end(ap);
    if (path == NULL || path[0] == '\0') {
        snprintf(e->msg, sizeof e->msg, "%s", what);
    } else if (line == 0u) {
        snprintf(e->msg, sizeof e->msg, "%s: %s", path, what);
    } else {
        snprintf(e->msg, sizeof e->msg, "%s:%u: %s", path, (unsigned)line, what);
    }
    {
        /* a message quotes the input: its control bytes (an escape
           sequence, a CR that would return over "file:line:") go to the
           terminal as '?' */
        char *p;
        for (p = e->msg; *p != '\0'; p++) {
            if ((unsigned char)*p < 0x20u || (unsigned char)*p == 0x7Fu) {
                *p = '?';
            }
        }
    }
}

int dmm_text_ieq(const char *a, const char *b)
{
    while (*a != '\0' && *b != '\0') {
        if (tolower((unsigned char)*a) != tolower((unsigned char)*b)) {
            return 0;
        }
        a++;
        b++;
    }
    return *a == *b;
}

static void dmm_text_join(const char *dir, const char *name, char *out,
                          size_t cap)
{
    size_t n = strlen(dir);
    if (n > 0 && dir[n - 1] == '/') {
        snprintf(out, cap, "%s%s", dir, name);
    } else {
        snprintf(out, cap, "%s/%s", dir, name);
    }
}

int dmm_text_find(const char *dir, const char *name, char *out, size_t cap,
                  dmm_err *e)
{
    DIR *d = opendir(dir);
    struct dirent *ent;
    char found[256] = "";
    int count = 0;
    if (d == NULL) {
        dmm_err_set(e, dir, 0, "cannot open the model directory: %s",
                    strerror(errno));
        return -1;
    }
    while ((errno = 0, ent = readdir(d)) != NULL) {
        if (dmm_text_ieq(ent->d_name, name)) {
            if (count > 0) {
                dmm_err_set(e, dir, 0, "both '%s' and '%s' exist; keep one",
                            found, ent->d_name);
                closedir(d);
                return -1;
            }
            snprintf(found, sizeof found, "%s", ent->d_name);
            count++;
        }
    }
    if (errno != 0) { /* not "missing": a 32-bit build without large files gets EOVERFLOW */
        dmm_err_set(e, dir, 0, "cannot read the model directory: %s", strerror(errno));
        closedir(d);
        return -1;
    }
    closedir(d);
    if (count == 0) {
        return 0;
    }
    dmm_text_join(dir, found, out, cap);
    return 1;
}

/* SPEC.md section 8 allows a trailing DOS end-of-file byte: after the
 * first 0x1A only more of them, blanks and line ends may follow (CP/M pads
 * the last record with them).  Data after it would be silently lost: an
 * error on the line of the byte. */
static int dmm_text_dos_eof(char *buf, size_t *n, const char *path, dmm_err *e)
{
    char *eof = memchr(buf, 0x1A, *n);
    const char *p;
    uint32_t line = 1;
    if (eof == NULL) {
        return 0;
    }
    for (p = eof; p < buf + *n; p++) {
        if (*p != 0x1A && *p != ' ' && *p != '\t' && *p != '\r' && *p != '\n') {
            for (p = buf; p < eof; p++) {
                line += *p == '\n';
            }
            dmm_err_set(e, path, line,
                        "a DOS end-of-file byte (0x1A) with data after it (only blanks and "
                        "line ends may follow it)");
            return -1;
        }
    }
    *eof = '\0';
    *n = (size_t)(eof - buf);
    return 0;
}

/* Line ends are LF or CRLF (SPEC.md section 8; CRs before an LF, or at
 * the end of the file, are trimmed with the line's blanks).  A CR with
 * more of the line after it is refused on its line: read as a blank it
 * let a file of classic Mac line ends, or one stray CR after a comment,
 * lose the data lines that followed (the comment ran to the next LF). */
static int dmm_text_bare_cr(const char *buf, size_t n, const char *path, dmm_err *e)
{
    size_t k;
    uint32_t line = 1;
    for (k = 0; k < n; k++) {
        line += buf[k] == '\n';
        if (buf[k] == '\r') {
            size_t j = k;
            while (j < n && buf[j] == '\r') {
                j++;
            }
            if (j < n && buf[j] != '\n') {
                dmm_err_set(e, path, line,
                            "a carriage return (CR) inside a line: line ends must be LF or "
                            "CRLF (a file saved with old Mac line ends?)");
                return -1;
            }
            k = j - 1u;
        }
    }
    return 0;
}

/* The whole of f into a NUL-terminated buffer (at most 64 MiB). */
static char *dmm_text_slurp(FILE *f, size_t *size, const char *path, dmm_err *e)
{
    size_t cap = 65536, n = 0;
    char *buf = malloc(cap + 1);
    while (buf != NULL) {
        n += fread(buf + n, 1, cap - n, f);
        if (n < cap) {
            break;
        }
        if (cap >= DMM_TEXT_MAX_SIZE) {
            free(buf);
            dmm_err_set(e, path, 0, "file is larger than 64 MiB");
            return NULL;
        }
        cap *= 2;
        {
            char *nb = realloc(buf, cap + 1);
            if (nb == NULL) {
                free(buf);
            }
            buf = nb;
        }
    }
    if (buf == NULL || ferror(f)) {
        free(buf);
        dmm_err_set(e, path, 0, "cannot read: %s", strerror(errno));
        return NULL;
    }
    buf[n] = '\0';
    *size = n;
    return buf;
}

/* Whether the n bytes look like UTF-16: its byte order mark (FF FE or
 * FE FF), or, without one, a NUL in every other byte of the first line
 * of ASCII text (at least 4 bytes). */
static int dmm_text_utf16(const char *buf, size_t n)
{
    const unsigned char *u = (const unsigned char *)buf;
    size_t k;
    int odd = 1, even = 1;
    if (n < 2u) {
        return 0;
    }
    if ((u[0] == 0xFFu && u[1] == 0xFEu) || (u[0] == 0xFEu && u[1] == 0xFFu)) {
        return 1;
    }
    if (n < 4u) {
        return 0;
    }
    for (k = 0; k + 1u < n && k < 64u; k += 2u) {
        even &= u[k] == 0u && u[k + 1u] != 0u;
        odd &= u[k + 1u] == 0u && u[k] != 0u;
    }
    return odd || even;
}

int dmm_text_open(dmm_text *t, const char *path, dmm_err *e)
{
    char why[256];
    FILE *f;
    size_t n = 0;
    char *buf;
    memset(t, 0, sizeof *t);
    snprintf(t->path, sizeof t->path, "%s", path);
    f = dmm_in_open(path, why, sizeof why);
    if (f == NULL) {
        dmm_err_set(e, path, 0, "%s", why);
        return -1;
    }
    buf = dmm_text_slurp(f, &n, path, e);
    fclose(f);
    if (buf == NULL || dmm_text_dos_eof(buf, &n, path, e) != 0) {
        free(buf);
        return -1;
    }
    if (dmm_text_utf16(buf, n)) {
        free(buf);
        dmm_err_set(e, path, 0, "not a text file: UTF-16 (as Windows PowerShell's > and "
                                "Notepad's 'Unicode' write); save it as UTF-8 or ASCII");
        return -1;
    }
    if (memchr(buf, '\0', n) != NULL) {
        const char *nul = memchr(buf, '\0', n), *c;
        uint32_t line = 1u;
        for (c = buf; c < nul; c++) {
            line += *c == '\n' ? 1u : 0u;
        }
        free(buf);
        dmm_err_set(e, path, line, "not a text file (contains a NUL byte)");
        return -1;
    }
    if (dmm_text_bare_cr(buf, n, path, e) != 0) {
        free(buf);
        return -1;
    }
    t->data = buf;
    t->size = n;
    t->cursor = buf;
    if (n >= 3u && memcmp(buf, "\xEF\xBB\xBF", 3) == 0) {
        t->cursor = buf + 3; /* a UTF-8 byte order mark, as Windows editors write */
    }
    return 0;
}

void dmm_text_close(dmm_text *t)
{
    free(t->data);
    t->data = NULL;
    t->cursor = NULL;
}

static int dmm_text_blank(const char *s)
{
    while (*s != '\0') {
        if (!isspace((unsigned char)*s)) {
            return 0;
        }
        s++;
    }
    return 1;
}

char *dmm_text_next(dmm_text *t)
{
    while (t->cursor != NULL && *t->cursor != '\0') {
        char *line = t->cursor;
        char *end = strchr(line, '\n');
        char *hash;
        if (end != NULL) {
            *end = '\0';
            t->cursor = end + 1;
        } else {
            t->cursor = line + strlen(line);
        }
        t->line++;
        hash = strchr(line, '#');
        if (hash != NULL) {
            *hash = '\0';
        }
        {
            size_t n = strlen(line);
            while (n > 0 && (line[n - 1] == '\r' || line[n - 1] == ' ' ||
                             line[n - 1] == '\t')) {
                line[--n] = '\0';
            }
        }
        if (!dmm_text_blank(line)) {
            return line;
        }
    }
    return NULL;
}

static int dmm_text_sep(char c, int commas)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f' ||
           (commas && c == ',');
}

int dmm_text_fields(char *line, int commas, char *field[DMM_TEXT_MAX_FIELDS])
{
    int n = 0;
    char *p = line;
    for (;;) {
        while (*p != '\0' && dmm_text_sep(*p, commas)) {
            p++;
        }
        if (*p == '\0') {
            return n;
        }
        if (n == DMM_TEXT_MAX_FIELDS) {
            return DMM_TEXT_MAX_FIELDS + 1;
        }
        field[n++] = p;
        while (*p != '\0' && !dmm_text_sep(*p, commas)) {
            p++;
        }
        if (*p != '\0') {
            *p++ = '\0';
        }
    }
}

int dmm_text_float(const char *field, const char *what, const char *path,
                   uint32_t line, float *out, dmm_err *e)
{
    char *end = NULL;
    float x;
    errno = 0;
    x = strtof(field, &end);
    if (end == field || *end != '\0') {
        dmm_err_set(e, path, line, "%s '%s' is not a number", what, field);
        return -1;
    }
    if (!isfinite(x)) {
        dmm_err_set(e, path, line, "%s '%s' is not a finite number", what,
                    field);
        return -1;
    }
    if (errno == ERANGE && fabsf(x) >= 1.0f) {
        dmm_err_set(e, path, line, "%s '%s' is out of range for a float", what,
                    field);
        return -1;
    }
    *out = x;
    return 0;
}

/* A whole number as written: [+-]digits, optionally a point and zeros
 * ("3", "-2", "3.0", "3.").  0, -1 when it is not written so, -2 when it
 * does not fit a long. */
static int dmm_text_whole(const char *s, long *out)
{
    const char *p = s + (*s == '+' || *s == '-');
    char *end = NULL;
    if (!isdigit((unsigned char)*p)) {
        return -1;
    }
    errno = 0;
    *out = strtol(s, &end, 10);
    if (*end == '.') {
        end++;
        while (*end == '0') {
            end++;
        }
    }
    if (*end != '\0') {
        return -1;
    }
    return errno == ERANGE ? -2 : 0;
}

int dmm_text_int(const char *field, const char *what, const char *path,
                 uint32_t line, long lo, long hi, long *out, dmm_err *e)
{
    long v = 0;
    float x;
    int rc = dmm_text_whole(field, &v);
    if (rc == -1) {
        /* "abc", "nan": as for any number; "2.5", "2.00000001", "1e-50",
         * "1e1": a number, but not a whole one written as one */
        if (dmm_text_float(field, what, path, line, &x, e) == 0) {
            dmm_err_set(e, path, line, "%s '%s' is not a whole number", what, field);
        }
        return -1;
    }
    if (rc == -2 || v < lo || v > hi) {
        dmm_err_set(e, path, line, "%s %s is outside %ld..%ld", what, field, lo,
                    hi);
        return -1;
    }
    *out = v;
    return 0;
}
