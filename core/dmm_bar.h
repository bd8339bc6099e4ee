/*
 * dmm_bar.h - one bar of the truss: exact large-displacement kinematics
 * (SPEC.md section 2), its axial force (section 3) and its tangent.
 */
#ifndef DMM_BAR_H
#define DMM_BAR_H

#include "dmm.h"

typedef struct {
    float n[2];   /* unit vector from node i to node j */
    float len;    /* current length l (mm) */
    float rate;   /* elongation rate n . (v_j - v_i) (mm/s) */
    float dv[2];  /* v_j - v_i (mm/s) */
    float force;  /* axial force N, tension positive (N) */
    float k_len;  /* dN/dl (N/mm) */
    float k_rate; /* dN/d(rate) (N s/mm) */
} dmm_bar_state;

/* Evaluates bar b for full-length DOF arrays u, v (2 per node) at
 * activation act; use_fv = 0 takes f_V = 1.  Returns 0, 1 if the bar has
 * collapsed (length <= 1e-6 of its reference), 2 if it is not finite. */
int dmm_bar_eval(const dmm_bar *b, dmm_force_length fl, const float *u,
                 const float *v, float act, int use_fv, dmm_bar_state *s);

/* The 2x2 block kb (row-major) = d(N n)/du_j, where the velocities move
 * with the displacements as dv/du = c_v.  The bar's 4x4 tangent is
 * [[kb, -kb], [-kb, kb]] in (u_i, u_j):
 *   kb = k_len n n' + (N / l) (I - n n') + k_rate n w',
 *   w  = (I - n n') (v_j - v_i) / l + c_v n. */
void dmm_bar_tangent(const dmm_bar_state *s, float c_v, float kb[4]);

#endif /* DMM_BAR_H */
