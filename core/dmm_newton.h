/*
 * dmm_newton.h - core-internal: the Newton iteration of a step at its
 * solve point (SPEC.md section 7), on the iterate inst->dus, inst->lams
 * that dmm_integ_prepare started.
 */
#ifndef DMM_NEWTON_H
#define DMM_NEWTON_H

#include "dmm.h"
#include "dmm_assemble.h"

/* The built-in iteration: exactly cfg.iterations limited updates when that
 * is nonzero (the device's schedule: the same work every step), else
 * safeguarded updates to convergence.  act: the activation at the solve
 * point.  Leaves the norms of the final iterate in *n and returns
 * DMM_CONVERGED, DMM_INACCURATE, DMM_NOT_CONVERGED, DMM_DIVERGED (a fixed
 * count beyond the divergence bound) or why the iterate could not be
 * evaluated (DMM_SINGULAR, DMM_NONFINITE, DMM_COLLAPSED). */
dmm_outcome dmm_newton(dmm_instance *inst, float act, dmm_asm_norms *n);

/* What dmm_newton returns for a fixed count whose step commits its solve
 * point (dmm_integ_commits_solve): the iterate is final, and its residual
 * is evaluated with the outputs of the committed state
 * (dmm_outputs_eval_residual), then judged by dmm_newton_judge.  Not a
 * dmm_outcome: never reported. */
#define DMM_NEWTON_PENDING ((dmm_outcome)0x7F)

/* A fixed count's outcome from the residual at its final iterate: the
 * divergence bound (DMM_DIVERGED), else converged, inaccurate or not
 * converged. */
dmm_outcome dmm_newton_judge(const dmm_instance *inst, const dmm_asm_norms *n);

/* Factors the assembled Jacobian in place; DMM_SINGULAR sets
 * info.failed_unknown. */
dmm_outcome dmm_newton_factor(dmm_instance *inst, const dmm_lu_shape *sh);

#endif /* DMM_NEWTON_H */
