/*
 * dmm_result.h - reading a result CSV back (the table `dmm run` writes,
 * docs/file-formats.md), for `dmm table` and `dmm plot`.
 *
 * The header names the columns; every data row must then have exactly as
 * many fields, each a finite number.  A row that does not (a file cut
 * short, edited by hand, or not a result at all) is an error naming the
 * file, the line and the field, never a zero or a silently shorter series.
 */
#ifndef DMM_RESULT_H
#define DMM_RESULT_H

#include <stdio.h>

typedef struct {
    const char *path;
    const char *cmd;  /* "table" or "plot": the messages' prefix */
    FILE *f;
    char *line;       /* the current line (getline's buffer) */
    size_t cap;
    char *header;     /* the header row, without its line end */
    long lineno;      /* of the current line, from 1 */
    int n_cols;
    double *val;      /* [n_cols]: the current row's numbers */
} dmm_result;

/* Opens path and reads its header.  Returns 0, or -1 with a message on
 * stderr (then nothing is left open). */
int dmm_result_open(dmm_result *r, const char *path, const char *cmd);

/* The index of column name in the header, or -1. */
int dmm_result_column(const dmm_result *r, const char *name);

/* Reads the next data row into r->val.  Returns 1, 0 at the end of the
 * file, or -1 with a message on stderr. */
int dmm_result_next(dmm_result *r);

/* Back to the first data row (for a second pass). */
int dmm_result_rewind(dmm_result *r);

void dmm_result_close(dmm_result *r);

#endif /* DMM_RESULT_H */
