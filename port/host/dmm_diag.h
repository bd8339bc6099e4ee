/*
 * dmm_diag.h - why a model that every input check and the builder accepted
 * still cannot be used, told with the file, the line and the item: a
 * derived constant that overflowed single precision (a huge modulus,
 * sigma_max, diameter, depth, coordinate or density), or a reference
 * configuration the core cannot evaluate (a panel at 90 degrees).
 */
#ifndef DMM_DIAG_H
#define DMM_DIAG_H

#include "dmm_reader.h"

/* Whether the built in->model passes dmm_model_check; if not, -1 with *e
 * naming the first bar, node or panel whose constants are not finite (or
 * the model directory, when no item is to blame). */
int dmm_diag_model(const dmm_input *in, dmm_err *e);

/* The reference configuration cannot be evaluated (dmm_init or the
 * mechanism probe said so, with `outcome`): *e names the panel whose
 * pinnation is nearest 90 degrees, or the bars' file. */
void dmm_diag_initial(const dmm_input *in, const char *outcome, dmm_err *e);

#endif /* DMM_DIAG_H */
