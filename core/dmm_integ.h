/*
 * dmm_integ.h - core-internal: the time integrators of SPEC.md section 6
 * behind one interface.  Only this module knows Wilson-theta, Newmark,
 * BDF2, velocity and static; the assembly and the Newton iteration read what it
 * prepared (dmm_integ_coef, the history terms hv and ha, the driven DOFs'
 * solve-point values).
 *
 * A step is  dmm_integ_prepare -> Newton on dus, lams -> dmm_integ_finish.
 */
#ifndef DMM_INTEG_H
#define DMM_INTEG_H

#include "dmm.h"

/* The coefficients of inst->cfg (integrator, dt, theta, beta, gamma). */
dmm_integ_coef dmm_integ_coefs(const dmm_settings *cfg);

/* Start of a step: the history terms hv, ha of every free DOF from the
 * committed state, the driven DOFs' solve-point displacement and velocity
 * (from their values at t and drive_next at t + dt; NULL: held), and the
 * Newton start (dmm_integ_predict).  Returns the activation at the solve
 * point for the activation act_next at t + dt. */
float dmm_integ_prepare(dmm_instance *inst, float act_next,
                        const float *drive_next);

/* The drive the step applies to driven DOF k (mm) for the input
 * drive_next[k]: the input itself while drive_frac is 1, else that part
 * of the way to it from the committed drive (core/dmm_step.c). */
float dmm_integ_drive(const dmm_instance *inst, const float *drive_next, uint32_t k);

/* The candidate state un, vn, an at t + dt from the solve point (every
 * free and driven DOF; a fixed DOF stays 0). */
void dmm_integ_finish(dmm_instance *inst, const float *drive_next);

/* Whether the state at t + dt is the solve point itself, u and v to the
 * bit: BDF2 (the device's) and static.  Newmark's and the velocity
 * method's committed velocities are the solve point's by their formulas
 * but not to the bit (their own expressions are kept: an undamped Newmark
 * run's velocities amplify any rounding change, tests/golden); Wilson's
 * solve point is at t + theta dt. */
int dmm_integ_commits_solve(const dmm_instance *inst);

/* The solve point's velocity of a free DOF from its increment: inline,
 * the assembly's innermost use of the integrator. */
static inline float dmm_integ_velocity(const dmm_integ_coef *c, float du, float hv)
{
    return c->c_v * du + hv;
}

static inline float dmm_integ_accel(const dmm_integ_coef *c, float du, float ha)
{
    return c->c_a * du + ha;
}

#endif /* DMM_INTEG_H */
