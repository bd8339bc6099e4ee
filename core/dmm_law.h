/*
 * dmm_law.h - fibre constitutive laws of SPEC.md section 3, each with its
 * exact derivative (needed by the analytic Jacobian).
 *
 * All are dimensionless functions of a dimensionless argument:
 *   lambda = l / l_opt (fibre length over its optimum length)
 *   r      = rate / (vmax l_opt) (elongation rate, lengthening positive)
 */
#ifndef DMM_LAW_H
#define DMM_LAW_H

#include "dmm.h"

/* Active force-length f_L(lambda); *deriv = df_L/dlambda. */
float dmm_law_active(dmm_force_length variant, float lambda, float *deriv);

/* Passive force-length f_P(lambda); *deriv = df_P/dlambda. */
float dmm_law_passive(float lambda, float *deriv);

/* Force-velocity f_V(r) (Hill, a/F0 = b/v0 = 0.25); *deriv = df_V/dr. */
float dmm_law_velocity(float r, float *deriv);

/* Where the passive law turns from exponential to linear. */
#define DMM_LAW_PASSIVE_KNEE 1.72f

#endif /* DMM_LAW_H */
