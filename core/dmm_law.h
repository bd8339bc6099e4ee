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
#include "dmm_math.h"

/* Where the passive law turns from exponential to linear. */
#define DMM_LAW_PASSIVE_KNEE 1.72f

/* The laws are small and sit in the innermost loop of every evaluation,
 * so they are defined here, inline, rather than in a .c file. */

/* Thesis ch. 7.3 (Woittiez): f_L = max(0, -6.25 l^2 + 12.5 l - 5.25),
 * zero outside (0.6, 1.4). */
static inline float dmm_law_parabola(float lambda, float *deriv)
{
    float f = (-6.25f * lambda + 12.5f) * lambda - 5.25f;
    float d = -12.5f * lambda + 12.5f; /* on both sides: the same cost */
    if (f > 0.0f) {
        *deriv = d;
        return f;
    }
    *deriv = 0.0f;
    return 0.0f;
}

/* Thesis appendix A, with the intervals the listing meant (SPEC.md s. 9). */
static inline float dmm_law_piecewise(float lambda, float *deriv)
{
    float slope, offset;
    if (lambda <= 0.6f || lambda >= 1.72f) {
        slope = 0.0f;
        offset = 0.0f;
    } else if (lambda < 0.8f) {
        slope = 4.421f;
        offset = -2.653f;
    } else if (lambda < 0.94f) {
        slope = 1.067f;
        offset = -0.03f;
    } else if (lambda < 1.06f) {
        slope = 0.0f;
        offset = 1.0f;
    } else {
        slope = -1.515f;
        offset = 2.606f;
    }
    *deriv = slope;
    return slope * lambda + offset;
}

static inline float dmm_law_active(dmm_force_length variant, float lambda, float *deriv)
{
    if (variant == DMM_FL_PIECEWISE) {
        return dmm_law_piecewise(lambda, deriv);
    }
    return dmm_law_parabola(lambda, deriv);
}

/* f_P = 3.289e-6 exp(9.037 lambda) - 0.02766 up to the knee, then the
 * tangent line at the knee (same value and slope). */
static inline float dmm_law_passive(float lambda, float *deriv)
{
    const float c = 3.289e-6f;
    const float k = 9.037f;
    const float offset = 0.02766f;
    float e;

    if (lambda <= DMM_LAW_PASSIVE_KNEE) {
        e = c * dmm_expf(k * lambda);
        *deriv = k * e;
        return e - offset;
    }
    e = c * dmm_expf(k * DMM_LAW_PASSIVE_KNEE);
    *deriv = k * e;
    return (e - offset) + k * e * (lambda - DMM_LAW_PASSIVE_KNEE);
}

/* The slope a clipped tension-only passive fibre takes in the static
 * solve of dmm_reset_equilibrium (DMM_LAWS_SLACK) instead of 0: the
 * formula's own slope where it crosses 0, 9.037 * 0.02766 (the limit of
 * the clipped law's slope from the taut side).  The residual keeps the
 * law's value, so the equilibrium found is the same; only the Jacobian
 * differs.  Why: a relaxed Hill-built muscle at its reference has every
 * fibre exactly at that point, with no activation, no force and no
 * stiffness, and stretched by its muscle-tendon length the static
 * solve's first Jacobian was singular at every stretch (docs/model.md,
 * "the static solve's Jacobian where laws are clipped"). */
#define DMM_PASSIVE_SLACK_SLOPE 0.25f

/* The passive law of a fibre (SPEC.md s. 3): the formula, or with
 * DMM_PASSIVE_TENSION_ONLY max(0, the formula), a relaxed fibre below its
 * slack length carrying nothing; where it is clipped the slope is 0, or
 * with DMM_LAWS_SLACK in laws (dmm_laws_flag) DMM_PASSIVE_SLACK_SLOPE.
 * The flag is read in the clipped branch only, so a law never clipped
 * (the thesis's) pays nothing for it (397 instructions of the 8-panel
 * tick when it was read for every fibre). */
static inline float dmm_law_passive_laws(uint8_t variant, float lambda, int laws,
                                         float *deriv)
{
    float f = dmm_law_passive(lambda, deriv);
    if (variant == (uint8_t)DMM_PASSIVE_TENSION_ONLY && !(f > 0.0f)) {
        *deriv = (laws & (int)DMM_LAWS_SLACK) ? DMM_PASSIVE_SLACK_SLOPE : 0.0f;
        return 0.0f;
    }
    return f;
}

/* The same with the law's own slope. */
static inline float dmm_law_passive_of(uint8_t variant, float lambda, float *deriv)
{
    return dmm_law_passive_laws(variant, lambda, 0, deriv);
}

/* e^3, the toe law's k = 3 (SPEC.md s. 3). */
#define DMM_LAW_TOE_E3 20.0855369f

/* The toe law of a sheath or tendon in units of its E A / l0: the force
 * over stiff for elongation e, with toe elongation toe = e_t l0:
 *   0                                   e < 0
 *   toe (exp(3 e / toe) - 1) / (3 e^3)  0 <= e <= toe
 *   (e - toe) + toe (e^3 - 1) / (3 e^3) e > toe
 * and its slope (1 at the toe, so value and slope are continuous), where
 * slack (e < 0) slack_slope: 0, the law's own, or the fixed schedules'
 * DMM_TOE_KINK_SLOPE (below).  At
 * e = 0 exactly (a tendon at its slack length: every model at rest) the
 * slope is the toe's, 1 / e^3, not the compression side's 0: the same
 * value, and a free node between a fibre and a slack tendon then has a
 * stiffness, so Newton's first Jacobian from rest is not singular. */
static inline float dmm_law_toe_sat(float e, float toe, float slack_slope, float *deriv)
{
    const float inv = 1.0f / (3.0f * DMM_LAW_TOE_E3);
    float x;
    if (!(e >= 0.0f)) {
        *deriv = slack_slope;
        return 0.0f;
    }
    if (e > toe) {
        *deriv = 1.0f;
        return (e - toe) + toe * (DMM_LAW_TOE_E3 - 1.0f) * inv;
    }
    x = dmm_expf(3.0f * e / toe);
    *deriv = x / DMM_LAW_TOE_E3;
    return toe * (x - 1.0f) * inv;
}

/* The toe law and its exact slope (0 where slack). */
static inline float dmm_law_toe(float e, float toe, float *deriv)
{
    return dmm_law_toe_sat(e, toe, 0.0f, deriv);
}

/* Hill's hyperbola for shortening (r < 0), its mirror for lengthening,
 * saturating at 0 and 2; continuous slope 5 at r = 0.  With den =
 * 1 + 4 |r| (1 - 4r for r <= 0, 1 + 4r above: the same float), the value
 * is (1 + r) / den or 2 - (1 - r) / den.  Both divisions are made on every
 * branch and the saturated ends selected after, so that a fibre costs the
 * same whichever part of the law it is on (a tick's spread, docs/
 * benchmarks.md); the results are those of the branch by branch form.
 * The slope in the saturated ranges is sat_slope: the law's own, 0, or
 * the fixed schedules' (DMM_FV_KINK_SLOPE, below), by the same path. */
static inline float dmm_law_velocity_sat(float r, float sat_slope, float *deriv)
{
    int neg = r <= 0.0f;
    float den = 1.0f + 4.0f * (neg ? -r : r);
    float d = 5.0f / (den * den);
    float q = (neg ? 1.0f + r : 1.0f - r) / den;
    float f = neg ? q : 2.0f - q;
    int lo = r <= -1.0f, hi = r > 1.0f;
    /* selected, not branched: the same instructions on every part */
    f = lo ? 0.0f : f;
    f = hi ? 2.0f : f;
    *deriv = (lo | hi) ? sat_slope : d;
    return f;
}

/* The inverse of the law on [0, 2]: the r with f_V(r) = q,
 * r = (q - 1) / (1 + 4 p), p = min(q, 2 - q) (both branches of the
 * hyperbola solved for r), and the law's slope there, *deriv =
 * (1 + 4 p)^2 / 5 (5 / den^2 with den = 1 + 4 |r| = 5 / (1 + 4 p)): one
 * division.  At q = 0 and 2 (r = -1 and 1) the slope is the kinks',
 * 1/5. */
static inline float dmm_law_velocity_inverse(float q, float *deriv)
{
    float p = q <= 1.0f ? q : 2.0f - q;
    float w = 1.0f + 4.0f * p;
    *deriv = 0.2f * w * w;
    return (q - 1.0f) / w;
}

/* The law and its exact slope. */
static inline float dmm_law_velocity(float r, float *deriv)
{
    return dmm_law_velocity_sat(r, 0.0f, deriv);
}

/* The slope the fixed-schedule iterations take in the saturated ranges
 * (r <= -1, r > 1) instead of 0: the kinks' slope from the Hill side,
 * 5 / (1 + 4)^2, the limit of the law's slope at both kinks from inside.
 * The residual keeps the law's own value, so the fixed point is the same;
 * only the Jacobian of a saturated fibre differs.  Why: with slope 0 a
 * saturated fibre's row keeps only its mass and stiffness, Newton's
 * correction overshoots to the opposite saturation (shortening at r = -2
 * to lengthening at r = 5.7 and back, appendix B, one activation a tick
 * apart) and cycles there for any count of iterations (docs/model.md,
 * "The saturations"). */
#define DMM_FV_KINK_SLOPE 0.2f

/* The slope the fixed-schedule iterations take for a fibre's force-length
 * law where it is 0 (outside the parabola's (0.6, 1.4), or the piecewise
 * line's (0.6, 1.72)) instead of 0: 1 per l_opt, rising towards the law's
 * range on either side (the law's own slope at the parabola's roots is
 * 5).  The residual keeps the law's value, so the fixed point is the
 * same; only the Jacobian of such a fibre differs.  Why: with its
 * tendon slack, a Hill-built muscle's fibres shorten past 0.6 l_opt, and
 * there an active fibre has no force, no stiffness and no damping; with
 * every element slack the rows keep only the masses, and a fixed count's
 * corrections ran away (a 4,000 N muscle with 12 mm fibres and a 350 mm
 * tendon in a gait at 20 ms, fully active: 14 refused ticks of 20,000
 * and a committed panel volume half off; none and 2.5 % with it).  The
 * value 1 was measured against 0.2, 2 and 5 on tools/bench/hostile.sh
 * (docs/model.md, "The force-length law's ends"). */
#define DMM_FL_KINK_SLOPE 1.0f

/* The same for a toe-law sheath or tendon gone slack (e <= 0, force and
 * slope 0): the toe's slope at e = 0+, e^0 / e^3 of E A / l0.  A slack
 * tendon's row otherwise keeps only the structure around it, and a
 * muscle-tendon length that jitters across slack sends Newton as far
 * (measured: Hill-built muscles at NC under a length within +-0.25 % at
 * random every tick, up to 57 of 2,000 ticks refused; none with it). */
#define DMM_TOE_KINK_SLOPE (1.0f / DMM_LAW_TOE_E3)

/* The fixed schedules' projection of a fibre's force-velocity iterate
 * (core/dmm_bar.h, docs/model.md "The force-velocity projection") is
 * taken where the last iteration's linear model of f_V and the law at the
 * new iterate differ by more than this, in units of the fibre's maximum
 * isometric force (a f_L |q - f_V(r)|): on a slow ramp it is never
 * taken, and the iteration is plain Newton there. */
#define DMM_FV_PROJECT_MIN 1.0e-3f

/* The same for the first iteration's prediction (core/dmm_bar.h,
 * DMM_FVP_PREDICT; core/dmm_newton.c, dmm_newton_fv_ratio): taken only
 * where it moves a fibre's active force
 * by more than this (in the same units), so that on a ramp the first
 * iteration is plain Newton (at 1e-3 it was taken in the 8-panel muscle's
 * first ramp ticks from rest, and the ramp went from 7e-5 to 2e-3 of the
 * converged run; 0.02 to 0.1 did the same on the steps). */
#define DMM_FV_PREDICT_MIN 0.05f

/* ... and only where a step is short against the fibres' pull on the
 * tissue in series, whose force the prediction keeps (s).  Measured (with
 * the prediction's first form, from the committed state's f_V) with
 * appendix B and the 8-panel muscle (bdf2, their schedules NC and NBB,
 * docs/benchmarks.md's classes at each dt): classes met with / without
 * the prediction 12 / 8 and 10 / 6 at 1 ms, 12 / 8 and 8 / 4 at 2 ms,
 * 10 / 8 and 8 / 4 at 5 ms, 5 / 6 and 6 / 5 at 10 ms; at 25 ms (the
 * thesis's step) the ramp went from 6e-5 to 1.2e-2 of the converged run
 * with it (wilson, NBB): in 25 ms the tendon takes up most of a change of
 * force. */
#define DMM_FV_PREDICT_MAX_DT 0.005f

#endif /* DMM_LAW_H */
