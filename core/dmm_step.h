/*
 * dmm_step.h - core-internal: where a step's Newton iteration starts, the
 * commit rule, and a step with another Newton iteration in place of the
 * built-in one.  For the probe, the tests, and the benchmarks' baseline
 * solver.
 */
#ifndef DMM_STEP_H
#define DMM_STEP_H

#include "dmm.h"
#include "dmm_assemble.h"

/* Prepares the next step with inputs in and activation act_next at
 * t + dt (dmm_integ_prepare: history terms, driven DOFs, the Newton start;
 * the loads at the solve point) and returns the activation at the solve
 * point. */
float dmm_step_start(dmm_instance *s, const dmm_inputs *in, float act_next);

/* The constants an instance derives from its settings and model
 * (dmm_instance.c): after a change of inst->cfg. */
void dmm_instance_constants(dmm_instance *s);

/* Whether a step whose Newton iteration ended with outcome o is committed
 * (SPEC.md s. 7; dmm_step.c says the rule). */
int dmm_step_commit_allowed(const dmm_instance *s, dmm_outcome o);

/* A Newton iteration at the solve point: moves s->dus and s->lams from
 * where dmm_step_start put them, leaves in *n the norms at the final
 * iterate and returns its outcome (as dmm_newton). */
typedef dmm_outcome (*dmm_newton_fn)(dmm_instance *s, float act_s, dmm_asm_norms *n,
                                     void *ctx);

/* dmm_step_inputs with fn as its Newton iteration. */
dmm_status dmm_step_with(dmm_instance *s, const dmm_inputs *in, dmm_newton_fn fn,
                         void *ctx);

#endif /* DMM_STEP_H */
