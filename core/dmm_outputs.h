/*
 * dmm_outputs.h - core-internal: the outputs of SPEC.md section 8 at a
 * state (bar forces, lengths and rates, panel angles and volumes, the
 * muscle's force and length).
 */
#ifndef DMM_OUTPUTS_H
#define DMM_OUTPUTS_H

#include "dmm.h"

/* The next n floats of *cursor (carving caller storage). */
static inline float *dmm_take(float **cursor, uint32_t n)
{
    float *p = *cursor;
    *cursor += n;
    return p;
}

/* Points o's arrays at the next n_bars and n_panels floats of *cursor. */
void dmm_outputs_carve(dmm_outputs *o, float **cursor, const dmm_model *m);

/* Floats one dmm_outputs bank takes. */
uint32_t dmm_outputs_len(const dmm_model *m);

/* The outputs at the candidate state (un, vn, lams) with activation act,
 * into inst->next.  Returns DMM_CONVERGED or the fault that prevents
 * them. */
dmm_outcome dmm_outputs_eval(dmm_instance *inst, float act);

#endif /* DMM_OUTPUTS_H */
