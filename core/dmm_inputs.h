/*
 * dmm_inputs.h - core-internal: the inputs of a step (SPEC.md section 6a):
 * their check, the activation dynamics, and the loads at the solve point.
 */
#ifndef DMM_INPUTS_H
#define DMM_INPUTS_H

#include "dmm.h"

/* Largest driven displacement (mm) and load (N) a step takes: far beyond
 * any muscle, and small enough that no slope or sum of them overflows a
 * float. */
#define DMM_INPUTS_MAX_DRIVE 1.0e6f
#define DMM_INPUTS_MAX_LOAD 1.0e9f

/* An excitation in [0, 1], every driven displacement and load finite and
 * within the bounds above (a NULL array: held, valid). */
int dmm_inputs_valid(const dmm_model *m, const dmm_inputs *in);

/* a(t + dt) for the excitation e_next = e(t + dt): e_next itself without
 * activation dynamics; with first-order dynamics (Thelen 2003, SPEC.md
 * 6a), e + (a - e) exp(-dt / tau), tau = tau_act (0.5 + 1.5 a) when
 * e > a, tau_deact / (0.5 + 1.5 a) otherwise, at a = a(t).  In [0, 1] for
 * any dt. */
float dmm_inputs_activation(const dmm_instance *inst, float e_next);

/* The loads at the solve point, per DOF, into inst->fs: each load
 * x(t) + w (x(t + dt) - x(t)) (load_next NULL: held). */
void dmm_inputs_loads(dmm_instance *inst, const float *load_next);

#endif /* DMM_INPUTS_H */
