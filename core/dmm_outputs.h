/*
 * dmm_outputs.h - core-internal: the outputs of SPEC.md section 8 at a
 * state (bar forces, lengths and rates, panel angles and volumes, the
 * muscle's force and length).
 */
#ifndef DMM_OUTPUTS_H
#define DMM_OUTPUTS_H

#include "dmm.h"
#include "dmm_assemble.h"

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

/* The same, where the candidate state is the solve point of the step's
 * last iterate (every integrator but Wilson's, dmm_integ_commits_solve):
 * and the residual there, into inst->rhs and *n, as dmm_asm_eval would
 * have computed it (the same sums in the same order).  A fixed count's
 * final residual so costs the scatter of forces already evaluated, not
 * an assembly. */
dmm_outcome dmm_outputs_eval_residual(dmm_instance *inst, float act, dmm_asm_norms *n);

#endif /* DMM_OUTPUTS_H */
