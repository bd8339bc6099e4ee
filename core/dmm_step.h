/*
 * dmm_step.h - core-internal: where a step's Newton iteration starts.
 * For the probe, the tests, and anything that evaluates the first iterate
 * of a step the way dmm_step does.
 */
#ifndef DMM_STEP_H
#define DMM_STEP_H

#include "dmm.h"

/* Puts the solve-point iterate at the start of the next step (dus, us,
 * lams; see dmm_step.c) and returns the activation at the solve point for
 * the activation act_next at t + dt. */
float dmm_step_start(dmm_instance *s, float act_next);

#endif /* DMM_STEP_H */
