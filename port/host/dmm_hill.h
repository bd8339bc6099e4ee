/*
 * dmm_hill.h - a muscle from the parameters of Hill-type models (OpenSim's
 * Millard2012EquilibriumMuscle, Thelen2003Muscle, DeGrooteFregly2016Muscle):
 * the laws dmm-mkmuscle gives its tendon and sheaths, the isometric
 * equilibrium it checks and calibrates the muscle with, and the normalised
 * curves of OpenSim's Millard2012 defaults that docs/validation.md compares
 * it with.  Host code, in double precision; the core runs the model.
 */
#ifndef DMM_HILL_H
#define DMM_HILL_H

#include "dmm_reader.h"

/* ------------------------------------------------------------ toe law */

/* SPEC.md section 3's toe law (k = 3) per unit EA: N / (E A) at strain
 * eps, toe strain et (0 for eps <= 0). */
double dmm_hill_toe(double eps, double et);

/* Its inverse: the strain at which N / (E A) = n (n >= 0). */
double dmm_hill_toe_strain_at(double n, double et);

/* The toe strain of a tendon whose toe ends at a third of the force at
 * strain e0, as Thelen 2003's tendon (F_toe = 0.33 F0, toe strain
 * 0.609 e0, exponent 3): et = e0 / (1 + 2 c), c = (e^3 - 1) / (3 e^3). */
double dmm_hill_toe_strain(double e0);

/* E A of that tendon when it carries f0 at strain e0 (N). */
double dmm_hill_tendon_ea(double f0, double e0);

/* ----------------------------------------------------- reference curves */

/* OpenSim's ActiveForceLengthCurve with its default properties
 * (min_norm_active_fiber_length 0.47 - 0.0259, transition 0.73, max
 * 1.8123, shallow_ascending_slope 0.8616, minimum_value 0.1, curviness 1):
 * the quintic Bezier curve of SmoothSegmentedFunctionFactory::
 * createFiberActiveForceLengthCurve, evaluated exactly. */
double dmm_hill_millard_fl(double norm_length);

/* OpenSim's ForceVelocityCurve with its defaults (slopes 0 and 0.25 at and
 * near -vmax, 5 isometric, 0.15 and 0 near and at +vmax, 1.4 at +vmax,
 * curviness 0.6 concentric, 0.9 eccentric); velocity in vmax l_opt,
 * lengthening positive. */
double dmm_hill_millard_fv(double norm_velocity);

/* The core's own laws (SPEC.md section 3), for the same figures:
 * the parabola f_L, the passive f_P (tension only), Hill's f_V. */
double dmm_hill_dmm_fl(double lambda);
double dmm_hill_dmm_fp(double lambda);
double dmm_hill_dmm_fv(double r);

/* ----------------------------------------------- the isometric check */

typedef struct {
    double force;       /* muscle_force (N) */
    double lambda;      /* mean fibre length / l_opt */
    double lambda_min, lambda_max;
    double alpha;       /* mean panel pinnation angle (deg) */
    double tendon_strain;  /* of the model's tendon (0 if none) */
    double sheath_strain;  /* largest sheath strain */
    double constraint;  /* max |V/V0 - 1| */
} dmm_hill_state;

/* The static equilibrium of the model in `in` at activation (excitation)
 * `act` with its driven DOFs at drive[0 .. n_driven-1] (mm): `parts`
 * static steps from rest, ramping the activation and the drives together
 * (as `dmm run` with integrator = static does).  0, or -1 with a message
 * in why (cap bytes) when a step fails. */
int dmm_hill_equilibrium(const dmm_input *in, double act, const double *drive, int parts,
                         dmm_hill_state *out, char *why, size_t cap);

#endif /* DMM_HILL_H */
