/*
 * dmm_panel.h - the constant-volume panel of SPEC.md section 4: its volume,
 * mean sine, and the exact gradient and Hessian of the volume with respect
 * to the eight coordinates of its four nodes.
 *
 * With unit edge vectors f1^, f2^ (fibres n1->n2, n3->n4) and s1^, s2^
 * (sheaths n1->n3, n2->n4), the four corner sines of SPEC.md are the cross
 * products s^ x f^, so that
 *   mean sine  S_ = (s1^ + s2^) x (f1^ + f2^) / 4,
 *   volume     V  = (f1 + f2) (f3 + f4)^2 S_^2 / 8.
 * V is a function of the four edge lengths and the four edge angles; the
 * derivatives are taken in those polar variables and turned to Cartesian
 * ones edge by edge (see docs/model.md).
 */
#ifndef DMM_PANEL_H
#define DMM_PANEL_H

#include <stdint.h>

typedef struct {
    float vol;      /* V (mm^3) */
    float sine;     /* mean sine of the pinnation angle */
    float s[4];     /* corner sines s1..s4 of SPEC.md */
    float grad[8];  /* dV/d(x1, y1, x2, y2, x3, y3, x4, y4) (mm^2) */
} dmm_panel_geom;

/* The coordinates (x1, y1, ..., x4, y4) of the nodes node[0..3] from the
 * node coordinates xy (2 per node) plus, unless u is NULL, the
 * displacements u (2 per node). */
static inline void dmm_panel_gather(const uint16_t node[4], const float *xy,
                                    const float *u, float x[8])
{
    int c;
    for (c = 0; c < 4; c++) {
        uint32_t q = 2u * node[c];
        x[2 * c] = u != 0 ? xy[q] + u[q] : xy[q];
        x[2 * c + 1] = u != 0 ? xy[q + 1] + u[q + 1] : xy[q + 1];
    }
}

/* Where the Hessian goes when it is added straight into a larger matrix:
 * entry (r, c) of hscale * d2V/dp2 (r, c = 0..7 for x1, y1, ..., y4) is
 * added to row[r][col[c]], for every r whose row is not NULL and every c
 * whose col is not negative (a fixed coordinate has neither).  all_free
 * is nonzero when every one of the eight is free: then nothing is tested. */
typedef struct {
    float *row[8];
    int16_t col[8];
    uint8_t all_free;
} dmm_panel_sink;

/* Evaluates the panel at node coordinates p = (x1, y1, ..., x4, y4), and
 * adds hscale * d2V/dp2 into sink (none if sink is NULL).  Returns 0, 1 if
 * an edge has zero length, 2 if a value is not finite. */
int dmm_panel_eval_into(const float p[8], dmm_panel_geom *g, float hscale,
                        const dmm_panel_sink *sink);

#endif /* DMM_PANEL_H */
