/*
 * dmm_baseline.c - the thesis's Newton iteration (see dmm_baseline.h).
 *
 * Column j of the Jacobian is -(r(z + h e_j) - r(z - h e_j)) / 2h, r being
 * the core's -[R; g].  Displacement columns are differenced with every
 * multiplier at zero, which is what leaves the constraint Hessian out
 * (R depends on lambda only through lambda grad g); multiplier columns are
 * differenced too (R is linear in them, so that is grad g).  h is 1e-4 of
 * the core's step limit (1e-5 of the mean bar length): small enough for
 * the force-velocity law, whose argument moves by c_v h, large enough
 * for float rounding.
 */
#include "dmm_baseline.h"

#include "dmm_capacity.h"
#include "dmm_lu.h"

int dmm_baseline_init(dmm_baseline *b, const dmm_instance *s, uint32_t iterations,
                      float *mem, uint32_t mem_len, uint16_t *piv, uint16_t *row)
{
    const dmm_model *m = s->model;
    uint32_t n = DMM_BASELINE_N(m->n_nodes, m->n_panels), d, k;
    if (mem_len < DMM_BASELINE_MEM_LEN(m->n_nodes, m->n_panels)) {
        return -1;
    }
    b->iterations = iterations;
    b->n = n;
    b->jac = mem;
    b->r0 = mem + n * n;
    b->rp = b->r0 + n;
    b->dz = b->rp + n;
    b->piv = piv;
    b->row = row;
    for (d = 0; d < 2u * m->n_nodes; d++) {
        if (m->unk[d] >= 0) {
            row[m->unk[d]] = (uint16_t)d;
        }
    }
    for (k = 0; k < m->n_panels; k++) {
        row[m->panel[k].lam] = (uint16_t)(2u * m->n_nodes + k);
    }
    return 0;
}

/* The core's residual at the current iterate, in the baseline's order
 * (supports' rows zero). */
static dmm_outcome dmm_baseline_residual(dmm_instance *s, const dmm_baseline *b,
                                         float act, float *r, dmm_asm_norms *n)
{
    uint32_t i;
    dmm_outcome o = dmm_asm_eval(s, act, 0, n);
    for (i = 0; i < b->n; i++) {
        r[i] = 0.0f;
    }
    for (i = 0; i < s->model->n_unknowns; i++) {
        r[b->row[i]] = s->rhs[i];
    }
    return o;
}

/* Column j of the Jacobian from r(+h) in rp and r(-h) in dz. */
static void dmm_baseline_column(const dmm_baseline *b, uint32_t j, float h)
{
    uint32_t i;
    for (i = 0; i < b->n; i++) {
        b->jac[i * b->n + j] = -(b->rp[i] - b->dz[i]) / (2.0f * h);
    }
}

/* Differences one unknown *x by +-h: into column j. */
static dmm_outcome dmm_baseline_difference(dmm_instance *s, const dmm_baseline *b,
                                           float act, float *x, uint32_t j, float h)
{
    dmm_asm_norms nn;
    float keep = *x;
    dmm_outcome o;
    *x = keep + h;
    o = dmm_baseline_residual(s, b, act, b->rp, &nn);
    if (o == DMM_CONVERGED) {
        *x = keep - h;
        o = dmm_baseline_residual(s, b, act, b->dz, &nn);
    }
    *x = keep;
    dmm_baseline_column(b, j, h);
    return o;
}

/* The displacement columns, with every multiplier at zero (no Hessian),
 * and the supports' unit rows. */
static dmm_outcome dmm_baseline_dof_columns(dmm_instance *s, const dmm_baseline *b,
                                            float act)
{
    const dmm_model *m = s->model;
    float h = 1e-4f * s->max_step;
    float lam[DMM_MAX_PANELS] = {0.0f};
    uint32_t d, k;
    dmm_outcome o = DMM_CONVERGED;
    for (k = 0; k < m->n_panels; k++) {
        lam[k] = s->lams[k];
        s->lams[k] = 0.0f;
    }
    for (d = 0; d < 2u * m->n_nodes && o == DMM_CONVERGED; d++) {
        if (m->unk[d] < 0) {
            for (k = 0; k < b->n; k++) {
                b->jac[k * b->n + d] = k == d ? 1.0f : 0.0f;
            }
        } else {
            o = dmm_baseline_difference(s, b, act, &s->dus[d], d, h);
        }
    }
    for (k = 0; k < m->n_panels; k++) {
        s->lams[k] = lam[k];
    }
    return o;
}

/* The multipliers' columns (R is linear in them: any step will do). */
static dmm_outcome dmm_baseline_lambda_columns(dmm_instance *s, const dmm_baseline *b,
                                               float act)
{
    const dmm_model *m = s->model;
    uint32_t k;
    dmm_outcome o = DMM_CONVERGED;
    for (k = 0; k < m->n_panels && o == DMM_CONVERGED; k++) {
        o = dmm_baseline_difference(s, b, act, &s->lams[k], 2u * m->n_nodes + k, 1e-2f);
    }
    return o;
}

/* One iteration: r0, the Jacobian, the dense LU, z += dz. */
static dmm_outcome dmm_baseline_update(dmm_instance *s, const dmm_baseline *b,
                                       float act, dmm_asm_norms *n)
{
    const dmm_model *m = s->model;
    dmm_lu_shape sh = dmm_lu_dense(b->n, 0);
    uint32_t d, k;
    dmm_outcome o = dmm_baseline_residual(s, b, act, b->r0, n);
    if (o == DMM_CONVERGED) {
        o = dmm_baseline_dof_columns(s, b, act);
    }
    if (o == DMM_CONVERGED) {
        o = dmm_baseline_lambda_columns(s, b, act);
    }
    if (o != DMM_CONVERGED) {
        return o;
    }
    if (dmm_lu_factor(b->jac, &sh, b->piv) != 0u) {
        return DMM_SINGULAR;
    }
    dmm_lu_solve(b->jac, &sh, b->piv, b->r0);
    for (d = 0; d < 2u * m->n_nodes; d++) {
        if (m->unk[d] >= 0) {
            s->dus[d] += b->r0[d];
        }
    }
    for (k = 0; k < m->n_panels; k++) {
        s->lams[k] += b->r0[2u * m->n_nodes + k];
    }
    return DMM_CONVERGED;
}

dmm_outcome dmm_baseline_newton(dmm_instance *s, float act_s, dmm_asm_norms *n,
                                void *baseline)
{
    const dmm_baseline *b = (const dmm_baseline *)baseline;
    uint32_t k;
    dmm_outcome o;
    for (k = 0; k < b->iterations; k++) {
        o = dmm_baseline_update(s, b, act_s, n);
        if (o != DMM_CONVERGED) {
            return o;
        }
        s->info.iterations = (uint16_t)(k + 1u);
    }
    o = dmm_asm_eval(s, act_s, 0, n);
    if (o != DMM_CONVERGED) {
        return o;
    }
    if (n->residual <= s->tol_r && n->constraint <= s->tol_g) {
        return DMM_CONVERGED;
    }
    if (n->residual <= 10.0f * s->tol_r && n->constraint <= 10.0f * s->tol_g) {
        return DMM_INACCURATE;
    }
    return DMM_NOT_CONVERGED;
}
