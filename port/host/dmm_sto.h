/*
 * dmm_sto.h - OpenSim storage (.sto) output of `dmm run` (docs/file-formats.md).
 *
 * Two forms:
 * - `--format sto`: the CSV table, tab-separated, `time` first, in DMM's
 *   units (mm, N, degrees) and with its own labels;
 * - `--format sto --units si`: the muscle's outputs under OpenSim's muscle
 *   output names (NAME|tendon_force, NAME|fiber_length, ...), in metres,
 *   newtons, seconds and radians.
 *
 * Both headers keep to what OpenSim's two storage readers take (Storage's
 * parseHeaders and DelimFileAdapter / STOFileAdapter): a name line, then
 * only the key=value lines meant as keys (version, nRows, nColumns,
 * inDegrees), comment lines without '=' (a line with '=' is read as a
 * key), `endheader` alone on its line, then the labels.  The name line is
 * made safe: printable ASCII, no '=', and prefixed with "dmm " when it
 * would read as a key, a data line or the end of the header.
 */
#ifndef DMM_STO_H
#define DMM_STO_H

#include <stddef.h>
#include <stdio.h>

#include "dmm.h"

/* Longest muscle name of the SI labels. */
#define DMM_STO_NAME 64

/* The header's first line for a name (any bytes): safe as said above. */
void dmm_sto_name_line(const char *name, char *buf, size_t cap);

/* A muscle name from a model directory: its last path component, every
 * byte outside [A-Za-z0-9_.-] replaced by '_'; "muscle" when empty. */
void dmm_sto_name_from_dir(const char *dir, char *buf, size_t cap);

/* Whether a name given by the user (--name) is usable as is: 1 to 63
 * bytes of [A-Za-z0-9_.-]. */
int dmm_sto_name_valid(const char *name);

/* The header of the default .sto: name line (the model directory), keys,
 * comments, endheader.  columns counts every column, time included. */
void dmm_sto_header(FILE *f, const char *dir, unsigned rows, unsigned columns);

/* The SI form.  f0 is the maximum isometric force (N) when known (the
 * PARAMS key max_isometric_force), else 0: it adds
 * NAME|normalized_tendon_force. */
typedef struct {
    const dmm_model *model;
    char name[DMM_STO_NAME];
    float f0;
} dmm_sto_si;

/* Number of columns of the SI table, time included. */
unsigned dmm_sto_si_columns(const dmm_sto_si *w);

/* The SI header (name line, keys, comment, endheader) and label row. */
void dmm_sto_si_header(FILE *f, const dmm_sto_si *w, unsigned rows);

/* The SI row of the instance's committed state at time t. */
void dmm_sto_si_row(FILE *f, const dmm_sto_si *w, const dmm_instance *s, float t);

#endif /* DMM_STO_H */
