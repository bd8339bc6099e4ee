/*
 * dmm_text.h - reading thesis-style text files on the host: finding a file
 * by case-insensitive name, splitting it into lines and fields, and parsing
 * numbers strictly, with errors that name the file and the line.
 */
#ifndef DMM_TEXT_H
#define DMM_TEXT_H

#include <stddef.h>
#include <stdint.h>

#define DMM_TEXT_MAX_FIELDS 8
#define DMM_TEXT_PATH 1024

/* An error message "path:line: problem" (line 0: "path: problem"). */
typedef struct {
    char msg[1536];
} dmm_err;

void dmm_err_set(dmm_err *e, const char *path, uint32_t line, const char *fmt,
                 ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* A whole file in memory; lines are split in place. */
typedef struct {
    char path[DMM_TEXT_PATH]; /* as opened, for messages */
    char *data;               /* NUL-terminated copy of the file */
    size_t size;
    char *cursor;             /* next unread byte */
    uint32_t line;            /* number of the line last returned */
} dmm_text;

/* Looks in dir for a file named `name` ignoring case.  Returns 1 and the
 * path in out, 0 if there is none, -1 (with *e set) on an error: the
 * directory cannot be read, or two names match. */
int dmm_text_find(const char *dir, const char *name, char *out, size_t cap,
                  dmm_err *e);

/* Reads a file (at most 64 MiB): a regular file only (dmm_in.h), which
 * may end in a DOS end-of-file byte 0x1A (then only more of them, blanks
 * and line ends may follow).  Returns 0 or -1 with *e set. */
int dmm_text_open(dmm_text *t, const char *path, dmm_err *e);
void dmm_text_close(dmm_text *t);

/* The next line that is not blank once its `#` comment is removed, with
 * CR/LF stripped and the comment cut off; NULL at the end of the file. */
char *dmm_text_next(dmm_text *t);

/* Splits a line at blanks (and at commas when commas != 0).  Returns the
 * number of fields, or DMM_TEXT_MAX_FIELDS + 1 when there are more. */
int dmm_text_fields(char *line, int commas, char *field[DMM_TEXT_MAX_FIELDS]);

/* Strict number parsing: the whole field, finite.  Return 0 or -1 with *e
 * set to "<path>:<line>: <what> '<field>' is not a number" and the like. */
int dmm_text_float(const char *field, const char *what, const char *path,
                   uint32_t line, float *out, dmm_err *e);
/* A whole number in [lo, hi], written as one: digits with an optional
 * sign, and optionally a point followed by zeros only ("3", "3.0").  Not
 * "2.00000001" (it would be rounded), "1e-50" or "1e1" (exponents). */
int dmm_text_int(const char *field, const char *what, const char *path,
                 uint32_t line, long lo, long hi, long *out, dmm_err *e);

/* Case-insensitive string equality. */
int dmm_text_ieq(const char *a, const char *b);

#endif /* DMM_TEXT_H */
