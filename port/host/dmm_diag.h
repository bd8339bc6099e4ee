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

/* The mechanism probe again in double precision (a host's second opinion
 * on the core's float dmm_probe_mechanism): the same rigidity matrix at
 * the reference, scaled the same way, factored with partial pivoting;
 * singular where a pivot is at most DMM_DIAG_PIVOT_TOL of the scaled
 * matrix's unit entries.  Why: in single precision the rounding of a true
 * mechanism's pivot (a node hanging from one bar: ~1e-7 of the scaled
 * entries) and the real pivot of a long, nearly parallel muscle (the
 * gracilis, 352 mm fibres at 3 degrees: ~3e-7) cannot be told apart, and
 * such muscles were refused as mechanisms; in double the first is ~1e-16.
 * 1 and *failed_unknown (its column) if singular, 0 if regular, -1 if
 * out of memory. */
int dmm_diag_mechanism(const dmm_model *m, int *failed_unknown);

#define DMM_DIAG_PIVOT_TOL 1.0e-10

#endif /* DMM_DIAG_H */
