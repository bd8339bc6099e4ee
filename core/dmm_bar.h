/*
 * dmm_bar.h - one bar of the truss: exact large-displacement kinematics
 * (SPEC.md section 2), its axial force (section 3) and its tangent.
 */
#ifndef DMM_BAR_H
#define DMM_BAR_H

#include "dmm.h"
#include "dmm_law.h"
#include "dmm_math.h"

typedef struct {
    float n[2];   /* unit vector from node i to node j */
    float len;    /* current length l (mm) */
    float inv;    /* 1 / l, for the tangent (one division a bar) */
    float rate;   /* elongation rate n . (v_j - v_i) (mm/s) */
    float dv[2];  /* v_j - v_i (mm/s) */
    float force;  /* axial force N, tension positive (N) */
    float k_len;  /* dN/dl (N/mm) */
    float k_rate; /* dN/d(rate) (N s/mm) */
} dmm_bar_state;

/* Evaluates bar b for full-length DOF arrays u, v (2 per node) at
 * activation act; laws (dmm_laws_flag): without DMM_LAWS_FV f_V = 1, with
 * DMM_LAWS_KINKS the fixed schedules' slopes beyond the kinks.  Returns 0,
 * 1 if the bar has collapsed (length <= 1e-6 of its reference), 2 if it
 * is not finite. */
static inline int dmm_bar_eval(const dmm_bar *b, dmm_force_length fl,
                               const float *u, const float *v, float act,
                               int laws, dmm_bar_state *s);

/* The same in a fixed schedule's iteration: fv_mode (dmm_fvp_mode) says
 * how a fibre takes its force-velocity law, fvp its linearisation of the
 * last iteration (3 floats: r, f_V, slope), read and rewritten (unused by
 * other bars and with DMM_FVP_OFF); fv_ratio the step's a_t / act for
 * DMM_FVP_PREDICT. */
static inline int dmm_bar_eval_fvp(const dmm_bar *b, dmm_force_length fl,
                                   const float *u, const float *v, float act,
                                   int laws, int fv_mode, float fv_ratio,
                                   float *fvp, dmm_bar_state *s);

/* The 2x2 block kb (row-major) = d(N n)/du_j, where the velocities move
 * with the displacements as dv/du = c_v.  The bar's 4x4 tangent is
 * [[kb, -kb], [-kb, kb]] in (u_i, u_j):
 *   kb = k_len n n' + (N / l) (I - n n') + k_rate n w',
 *   w  = (I - n n') (v_j - v_i) / l + c_v n. */
static inline void dmm_bar_tangent(const dmm_bar_state *s, float c_v,
                                   float kb[4]);

/* Evaluated for every bar in every Newton iteration: defined here, inline,
 * so the assembly loop keeps the bar's numbers in registers. */

/* The force-velocity projection (docs/model.md): the last iteration
 * took f_V linear about (fvp[0], fvp[1]) with slope fvp[2]; that model's
 * value at this iterate's r is q.  Where q is on the law's range and
 * differs from f_V(r) by more than DMM_FV_PROJECT_MIN (weighted by
 * a f_L), the fibre's iterate is taken at the point of the law where
 * f_V = q, r_p = f_V^-1(q), and its f_V linear about it: value
 * f_V(r_p) + d (r - r_p), with d the chord's slope (fvp[2]) or the law's
 * at r_p (exact Newton).  This is Newton on the system with each fibre's
 * f_V as an unknown of its own and its law as r = f_V^-1(q), eliminated
 * fibre by fibre: along the hyperbola's steep inverse, not the flat law,
 * so that a fibre suddenly activated or released reaches its speed in two
 * or three iterations instead of five or more.  Where r_p = r the value
 * is the law's: the fixed point is the same.  Both paths are computed and
 * one selected, as in the law, so the cost does not depend on which.
 * The first iteration (DMM_FVP_PREDICT) does the same about the
 * prediction q = f_V(r) ratio, ratio = a_t / act (core/dmm_newton.c,
 * dmm_newton_fv_ratio), within [0, 2], with the threshold
 * DMM_FV_PREDICT_MIN. */
static inline float dmm_bar_fv_project(float r, float weight, int mode, float ratio,
                                       const float *fvp, float *fv_val, float *dfv)
{
    int predict = mode == (int)DMM_FVP_PREDICT;
    /* the prediction's f_V (core/dmm_newton.c, dmm_newton_fv_ratio), or
       the last linear model's at r */
    float q = predict ? *fv_val * ratio : fvp[1] + fvp[2] * (r - fvp[0]);
    int in = (q > 0.0f) & (q < 2.0f);
    float dp, rp, d, vp, min;
    int take;
    q = predict && q > 2.0f ? 2.0f : q; /* the prediction is >= 0 */
    in = in | predict;
    rp = dmm_law_velocity_inverse(in ? q : 1.0f, &dp);
    d = mode == (int)DMM_FVP_CHORD ? fvp[2] : dp;
    vp = q + d * (r - rp); /* f_V(r_p) = q */
    min = predict ? DMM_FV_PREDICT_MIN : DMM_FV_PROJECT_MIN;
    take = in & (weight * dmm_absf(q - *fv_val) > min);
    *fv_val = take ? vp : *fv_val;
    *dfv = take || mode == (int)DMM_FVP_CHORD ? d : *dfv;
    return take ? rp : r;
}

/* N = sigma_max A (a f_L(lambda) f_V(r) + f_P(lambda)), lambda = l / l_opt,
 * r = rate / (vmax l_opt). */
static inline void dmm_bar_fibre(const dmm_bar *b, dmm_force_length fl, float act,
                          int laws, int fv_mode, float fv_ratio, float *fvp,
                          dmm_bar_state *s)
{
    float lam = s->len * b->inv_lopt;
    float dfl, dfp, dfv;
    float fl_val = dmm_law_active(fl, lam, &dfl);
    float fp_val = dmm_law_passive_laws(b->law, lam, laws, &dfp);
    float fv_val = 1.0f;
    dfv = 0.0f;
    if ((laws & (int)DMM_LAWS_KINKS) && !(fl_val > 0.0f)) {
        dfl = lam < 1.0f ? DMM_FL_KINK_SLOPE : -DMM_FL_KINK_SLOPE; /* dmm_law.h */
    }
    if (laws & (int)DMM_LAWS_FV) {
        float sat = (laws & (int)DMM_LAWS_KINKS) ? DMM_FV_KINK_SLOPE : 0.0f;
        float r = s->rate * b->inv_vmax, rp = r;
        fv_val = dmm_law_velocity_sat(r, sat, &dfv);
        if (fv_mode >= (int)DMM_FVP_CHORD) {
            rp = dmm_bar_fv_project(r, act * fl_val, fv_mode, fv_ratio, fvp, &fv_val, &dfv);
        }
        if (fv_mode != (int)DMM_FVP_OFF) {
            /* this iteration's linear model: about (rp, its f_V) */
            fvp[0] = rp;
            fvp[1] = fv_val - dfv * (r - rp);
            fvp[2] = dfv;
        }
    }
    s->force = b->stiff * (act * fl_val * fv_val + fp_val);
    s->k_len = b->stiff * (act * dfl * fv_val + dfp) * b->inv_lopt;
    s->k_rate = b->stiff * act * fl_val * dfv * b->inv_vmax;
}

static inline int dmm_bar_eval_fvp(const dmm_bar *b, dmm_force_length fl,
                                   const float *u, const float *v, float act,
                                   int laws, int fv_mode, float fv_ratio,
                                   float *fvp, dmm_bar_state *s)
{
    uint32_t i = 2u * b->node[0];
    uint32_t j = 2u * b->node[1];
    float ux = u[j] - u[i];
    float uy = u[j + 1] - u[i + 1];
    float dx = b->d0[0] + ux;
    float dy = b->d0[1] + uy;
    float len = sqrtf(dx * dx + dy * dy);
    float inv, elong;
    int is_fibre, flipped;

    if (!dmm_isfinite(len)) {
        return 2;
    }
    if (!(len > 1.0e-6f * b->len0)) {
        return 1;
    }
    /* e = l - l0 = (2 d0.du + du.du) / (l + l0) (thesis eq. 2.19 with
     * SPEC's factor 2): no cancellation between l and l0, so a stiff bar's
     * force is not swamped by the rounding of its length.  A sheath or
     * tendon needs 1 / l and 1 / (l + l0): both from one division,
     * 1 / (l (l + l0)) (a VDIV is 14 cycles on the M4F); a fibre only the
     * first (its force is of l itself). */
    is_fibre = b->type == (uint8_t)DMM_BAR_FIBRE;
    flipped = !is_fibre && b->type == (uint8_t)DMM_BAR_TENDON &&
              !(b->d0[0] * dx + b->d0[1] * dy > 0.0f);
    if (is_fibre) {
        inv = 1.0f / len;
        elong = 0.0f;
    } else if (!flipped) {
        float sum = len + b->len0;
        float t = 1.0f / (len * sum);
        inv = t * sum;
        elong = (2.0f * (b->d0[0] * ux + b->d0[1] * uy) + (ux * ux + uy * uy)) * (t * len);
    } else {
        /* A tendon whose ends have passed each other (an input that
         * outruns the fibres: the insertion jumps past the junction) has
         * gone through zero length: its length is signed, l < 0, and the
         * law, direction and tangent follow from it (n = d / l, e = l - l0,
         * no cancellation there).  A tension-only law is then slack, as
         * the cable it models; a linear one is in the compression that
         * continues the one before zero length.  Read unsigned, such a
         * tendon was stretched the other way round and pulled the
         * insertion away with thousands of newtons (docs/model.md,
         * "Bars"). */
        len = -len;
        inv = 1.0f / len;
        elong = len - b->len0;
    }
    s->len = len;
    s->inv = inv;
    s->n[0] = dx * inv;
    s->n[1] = dy * inv;
    s->dv[0] = v[j] - v[i];
    s->dv[1] = v[j + 1] - v[i + 1];
    s->rate = s->n[0] * s->dv[0] + s->n[1] * s->dv[1];
    if (is_fibre) {
        dmm_bar_fibre(b, fl, act, laws, fv_mode, fv_ratio, fvp, s);
    } else if (b->law == (uint8_t)DMM_LAW_TOE) {
        float slope;
        float slack = (laws & (int)DMM_LAWS_KINKS) ? DMM_TOE_KINK_SLOPE : 0.0f;
        s->force = b->stiff * dmm_law_toe_sat(elong, b->toe, slack, &slope);
        s->k_len = b->stiff * slope;
        s->k_rate = 0.0f;
    } else {
        s->force = b->stiff * elong;
        s->k_len = b->stiff;
        s->k_rate = 0.0f;
    }
    return 0;
}

static inline int dmm_bar_eval(const dmm_bar *b, dmm_force_length fl, const float *u,
                 const float *v, float act, int laws, dmm_bar_state *s)
{
    return dmm_bar_eval_fvp(b, fl, u, v, act, laws, (int)DMM_FVP_OFF, 1.0f, 0, s);
}

static inline void dmm_bar_tangent(const dmm_bar_state *s, float c_v, float kb[4])
{
    float nx = s->n[0];
    float ny = s->n[1];
    float inv = s->inv;
    float geo = s->force * inv;
    float wx = (s->dv[0] - nx * s->rate) * inv + c_v * nx;
    float wy = (s->dv[1] - ny * s->rate) * inv + c_v * ny;
    float kl = s->k_len - geo; /* k_len n n' + geo (I - n n') */

    kb[0] = kl * nx * nx + geo + s->k_rate * nx * wx;
    kb[1] = kl * nx * ny + s->k_rate * nx * wy;
    kb[2] = kl * ny * nx + s->k_rate * ny * wx;
    kb[3] = kl * ny * ny + geo + s->k_rate * ny * wy;
}

#endif /* DMM_BAR_H */
