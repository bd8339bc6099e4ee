/*
 * dmm_step.h - core-internal: where a step's Newton iteration starts, and
 * a step with another Newton iteration in place of the built-in one.  For
 * the probe, the tests, and the benchmarks' baseline solver.
 */
#ifndef DMM_STEP_H
#define DMM_STEP_H

#include "dmm.h"
#include "dmm_assemble.h"

/* Puts the solve-point iterate at the start of the next step (dus, us,
 * lams; see dmm_step.c) and returns the activation at the solve point for
 * the activation act_next at t + dt. */
float dmm_step_start(dmm_instance *s, float act_next);

/* A Newton iteration at the solve point: moves s->dus and s->lams from
 * where dmm_step_start put them, leaves in *n the norms at the final
 * iterate and returns its outcome (DMM_CONVERGED, DMM_INACCURATE, or why
 * not; DMM_NOT_CONVERGED is committed when cfg.accept_unconverged). */
typedef dmm_outcome (*dmm_newton_fn)(dmm_instance *s, float act_s, dmm_asm_norms *n,
                                     void *ctx);

/* dmm_step with fn as its Newton iteration; dmm_step is
 * dmm_step_with(s, activation, built-in, NULL). */
dmm_status dmm_step_with(dmm_instance *s, float activation, dmm_newton_fn fn, void *ctx);

#endif /* DMM_STEP_H */
