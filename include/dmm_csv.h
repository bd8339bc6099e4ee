/*
 * dmm_csv.h - the result table of a run (SPEC.md section 8), one row per
 * output time, written through a caller's sink so that the host CLI (to a
 * file) and the firmware (through semihosting) print identical text.
 *
 * Columns: t, activation, muscle_length, muscle_force, u<k>x, u<k>y for
 * every node, alpha<p>, lambda<p>, volume<p> for every panel, force<b> for
 * every bar, residual, constraint.  Numbers are printed with the fewest
 * significant digits (at most 9) that read back as the same float.
 */
#ifndef DMM_CSV_H
#define DMM_CSV_H

#include <stddef.h>

#include "dmm.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef void (*dmm_csv_sink)(void *ctx, const char *text, size_t len);

typedef struct {
    dmm_csv_sink put;
    void *ctx;
    char sep;          /* ',' for CSV, '\t' for OpenSim .sto */
    const char *time;  /* name of the first column: "t" (CSV) or "time" */
} dmm_csv;

/* Writes the header row. */
void dmm_csv_header(const dmm_csv *w, const dmm_model *m);

/* Writes the row of the instance's committed state at time t. */
void dmm_csv_row(const dmm_csv *w, const dmm_instance *inst, float t);

/* Number of columns of a model's rows. */
unsigned dmm_csv_columns(const dmm_model *m);

/* Formats x in the shortest way that reads back exactly; returns length. */
size_t dmm_csv_float(char *buf, size_t cap, float x);

#ifdef __cplusplus
}
#endif

#endif /* DMM_CSV_H */
