/*
 * dmm_baseline.h - the thesis program's way of solving a step, for the
 * benchmarks only (docs/benchmarks.md): every Newton iteration builds the
 * Jacobian by central differences of the residual, leaves out the
 * constraint Hessian (sum of lambda grad^2 g), keeps every DOF as an
 * unknown with each support a unit row, and factors it dense.  It runs
 * inside dmm_step_with, so the integrator, outputs and commit are the
 * core's own: only the Newton iteration differs.
 */
#ifndef DMM_BASELINE_H
#define DMM_BASELINE_H

#include "dmm_step.h"

/* Unknowns of the baseline: every DOF and every multiplier. */
#define DMM_BASELINE_N(n_nodes, n_panels) (2u * (uint32_t)(n_nodes) + (uint32_t)(n_panels))
/* Floats of its storage: the dense Jacobian, two residuals, the correction. */
#define DMM_BASELINE_MEM_LEN(n_nodes, n_panels)                                 \
    (DMM_BASELINE_N(n_nodes, n_panels) * DMM_BASELINE_N(n_nodes, n_panels) +   \
     3u * DMM_BASELINE_N(n_nodes, n_panels))

typedef struct {
    uint32_t iterations; /* Newton iterations per step, fixed */
    uint32_t n;          /* DMM_BASELINE_N of the model */
    float *jac;          /* [n n] */
    float *r0;           /* [n] -[R; g] at the iterate */
    float *rp;           /* [n] a perturbed residual */
    float *dz;           /* [n] */
    uint16_t *piv;       /* [n] */
    uint16_t *row;       /* [model n_unknowns] baseline row of each core unknown */
} dmm_baseline;

/* Wires the baseline to an initialised instance's model.  mem: at least
 * DMM_BASELINE_MEM_LEN floats; piv and row: DMM_BASELINE_N and
 * n_unknowns entries.  Returns 0, or -1 if mem_len is too small. */
int dmm_baseline_init(dmm_baseline *b, const dmm_instance *s, uint32_t iterations,
                      float *mem, uint32_t mem_len, uint16_t *piv, uint16_t *row);

/* The Newton iteration, for dmm_step_with(s, a, dmm_baseline_newton, b). */
dmm_outcome dmm_baseline_newton(dmm_instance *s, float act_s, dmm_asm_norms *n,
                                void *baseline);

#endif /* DMM_BASELINE_H */
