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

/* The header's first line for a name (any bytes): safe as said above. */
void dmm_sto_name_line(const char *name, char *buf, size_t cap);

/* The header of the default .sto: name line (the model directory), keys,
 * comments, endheader.  columns counts every column, time included. */
void dmm_sto_header(FILE *f, const char *dir, unsigned rows, unsigned columns);

#endif /* DMM_STO_H */
