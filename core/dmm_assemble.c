/*
 * dmm_assemble.c - residual and Jacobian assembly.
 */
#include "dmm_assemble.h"

#include "dmm_bar.h"
#include "dmm_math.h"
#include "dmm_panel.h"

/* us = u + dus for the geometry, and v_s from the increment itself. */
static void dmm_asm_trial_velocity(dmm_instance *inst)
{
    uint32_t i;
    for (i = 0; i < inst->n_free; i++) { /* fixed DOFs: us = vs = 0 always */
        uint32_t d = inst->free_dof[i];
        inst->us[d] = inst->u[d] + inst->dus[d];
        inst->vs[d] = inst->c_v * inst->dus[d] + inst->kv_v * inst->v[d] +
                      inst->kv_a * inst->a[d];
    }
}

static void dmm_asm_clear(dmm_instance *inst, int want_jac)
{
    const dmm_model *m = inst->model;
    uint32_t k;
    for (k = 0; k < m->n_unknowns; k++) {
        inst->rhs[k] = 0.0f;
    }
    for (k = 0; want_jac && k < m->jac_len; k++) {
        inst->jac[k] = 0.0f;
    }
}

/* Jacobian row r (an unknown index), addressed by column. */
static float *dmm_asm_row(dmm_instance *inst, int16_t r)
{
    return inst->jac + (uint32_t)r * inst->jac_row + inst->jac_off;
}

/* kb into the rows of node a, at the columns of node b, times sign. */
static void dmm_asm_bar_block(dmm_instance *inst, const int16_t *ra, const int16_t *cb,
                              const float kb[4], float sign)
{
    int r, c;
    for (r = 0; r < 2; r++) {
        if (ra[r] >= 0) {
            float *row = dmm_asm_row(inst, ra[r]);
            for (c = 0; c < 2; c++) {
                if (cb[c] >= 0) {
                    row[cb[c]] += sign * kb[2 * r + c];
                }
            }
        }
    }
}

/* The bar's 4x4 tangent [[kb, -kb], [-kb, kb]] into the Jacobian; the
 * blocks of a fixed node are skipped whole. */
static void dmm_asm_bar_jac(dmm_instance *inst, const dmm_bar *b,
                            const float kb[4])
{
    const int16_t *ui = b->unk;
    const int16_t *uj = b->unk + 2;
    int fi = ui[0] >= 0 || ui[1] >= 0;
    int fj = uj[0] >= 0 || uj[1] >= 0;
    if (fi) {
        dmm_asm_bar_block(inst, ui, ui, kb, 1.0f);
    }
    if (fj) {
        dmm_asm_bar_block(inst, uj, uj, kb, 1.0f);
    }
    if (fi && fj) {
        dmm_asm_bar_block(inst, ui, uj, kb, -1.0f);
        dmm_asm_bar_block(inst, uj, ui, kb, -1.0f);
    }
}

static dmm_outcome dmm_asm_bars(dmm_instance *inst, float act, int want_jac)
{
    const dmm_model *m = inst->model;
    uint32_t k;
    for (k = 0; k < m->n_bars; k++) {
        const dmm_bar *b = &m->bar[k];
        dmm_bar_state s;
        float fx, fy;
        int bad = dmm_bar_eval(b, (dmm_force_length)m->force_length, inst->us,
                               inst->vs, act, inst->use_fv, &s);
        if (bad != 0) {
            return dmm_asm_fault(bad);
        }
        fx = s.force * s.n[0];
        fy = s.force * s.n[1];
        if (b->unk[0] >= 0) inst->rhs[b->unk[0]] += fx;
        if (b->unk[1] >= 0) inst->rhs[b->unk[1]] += fy;
        if (b->unk[2] >= 0) inst->rhs[b->unk[2]] -= fx;
        if (b->unk[3] >= 0) inst->rhs[b->unk[3]] -= fy;
        if (want_jac) {
            float kb[4];
            dmm_bar_tangent(&s, inst->c_v, kb);
            dmm_asm_bar_jac(inst, b, kb);
        }
    }
    return DMM_CONVERGED;
}

/* Inertia M a_s and the external load F on every free DOF. */
static void dmm_asm_nodes(dmm_instance *inst, int want_jac)
{
    const dmm_model *m = inst->model;
    uint32_t i;
    for (i = 0; i < inst->n_free; i++) {
        uint32_t d = inst->free_dof[i];
        int16_t q = m->unk[d];
        float mass = m->mass[d >> 1];
        float acc = inst->c_a * inst->dus[d] + inst->ka_v * inst->v[d] +
                    inst->ka_a * inst->a[d];
        inst->rhs[q] -= mass * acc - m->force[d];
        if (want_jac) {
            dmm_asm_row(inst, q)[q] += inst->c_a * mass;
        }
    }
}

static void dmm_asm_panel_coords(const dmm_instance *inst, const dmm_panel *p,
                                 float x[8])
{
    const dmm_model *m = inst->model;
    int c;
    for (c = 0; c < 4; c++) {
        uint32_t q = 2u * p->node[c];
        x[2 * c] = m->x0[q] + inst->us[q];
        x[2 * c + 1] = m->x0[q + 1] + inst->us[q + 1];
    }
}

/* The panel's free coordinates (bit r for coordinate r of x1..y4). */
static unsigned dmm_asm_panel_mask(const dmm_panel *p)
{
    unsigned mask = 0u;
    int r;
    for (r = 0; r < 8; r++) {
        if (p->unk[r] >= 0) {
            mask |= 1u << r;
        }
    }
    return mask;
}

static void dmm_asm_panel_jac(dmm_instance *inst, const dmm_panel *p,
                              const float grad[8], const float hess[64])
{
    float *lrow = dmm_asm_row(inst, p->lam);
    int r, c;
    for (r = 0; r < 8; r++) {
        float *row;
        if (p->unk[r] < 0) {
            continue;
        }
        row = dmm_asm_row(inst, p->unk[r]);
        for (c = 0; c < 8; c++) {
            if (p->unk[c] >= 0) {
                row[p->unk[c]] += hess[8 * r + c];
            }
        }
        row[p->lam] += grad[r];
        lrow[p->unk[r]] += grad[r];
    }
}

static dmm_outcome dmm_asm_panels(dmm_instance *inst, int want_jac,
                                  float *constraint)
{
    const dmm_model *m = inst->model;
    float hess[64];
    uint32_t k;
    int c;
    *constraint = 0.0f;
    for (k = 0; k < m->n_panels; k++) {
        const dmm_panel *p = &m->panel[k];
        float lam = inst->lams[k];
        float x[8], sine;
        dmm_panel_geom g;
        int bad;
        dmm_asm_panel_coords(inst, p, x);
        bad = dmm_panel_eval_nodes(x, &g, want_jac ? hess : 0, lam, dmm_asm_panel_mask(p));
        if (bad != 0) {
            return dmm_asm_fault(bad);
        }
        sine = g.sine * p->orient;
        if (!(sine > 0.0f) || !(sine < DMM_ASM_SINE_MAX)) {
            return DMM_COLLAPSED;
        }
        for (c = 0; c < 8; c++) {
            if (p->unk[c] >= 0) {
                inst->rhs[p->unk[c]] -= lam * g.grad[c];
            }
        }
        inst->rhs[p->lam] = -(g.vol - p->vol0);
        *constraint = dmm_maxf(*constraint, dmm_absf(g.vol / p->vol0 - 1.0f));
        if (want_jac) {
            dmm_asm_panel_jac(inst, p, g.grad, hess);
        }
    }
    return DMM_CONVERGED;
}

static float dmm_asm_residual_norm(const dmm_instance *inst)
{
    const dmm_model *m = inst->model;
    float big = 0.0f;
    uint32_t i;
    for (i = 0; i < inst->n_free; i++) {
        float x = dmm_absf(inst->rhs[m->unk[inst->free_dof[i]]]);
        if (!(x <= big)) {
            big = x; /* keeps a NaN */
        }
    }
    return big;
}

dmm_outcome dmm_asm_eval(dmm_instance *inst, float act, int want_jac,
                         dmm_asm_norms *norms)
{
    dmm_outcome o;
    dmm_asm_trial_velocity(inst);
    dmm_asm_clear(inst, want_jac);
    o = dmm_asm_bars(inst, act, want_jac);
    if (o != DMM_CONVERGED) {
        return o;
    }
    dmm_asm_nodes(inst, want_jac);
    o = dmm_asm_panels(inst, want_jac, &norms->constraint);
    if (o != DMM_CONVERGED) {
        return o;
    }
    norms->residual = dmm_asm_residual_norm(inst);
    if (!dmm_isfinite(norms->residual) || !dmm_isfinite(norms->constraint)) {
        return DMM_NONFINITE;
    }
    return DMM_CONVERGED;
}

dmm_outcome dmm_asm_rigidity(dmm_instance *inst)
{
    const dmm_model *m = inst->model;
    dmm_asm_norms n = {0.0f, 0.0f};
    uint32_t k;
    dmm_asm_clear(inst, 1);
    for (k = 0; k < m->n_bars; k++) {
        const dmm_bar *b = &m->bar[k];
        dmm_bar_state s;
        float kb[4], c;
        if (dmm_bar_eval(b, (dmm_force_length)m->force_length, inst->us, inst->u, 0.0f,
                         0, &s) != 0) {
            return DMM_COLLAPSED;
        }
        c = b->type == (uint8_t)DMM_BAR_FIBRE ? b->stiff * b->inv_lopt : b->stiff;
        kb[0] = c * s.n[0] * s.n[0];
        kb[1] = kb[2] = c * s.n[0] * s.n[1];
        kb[3] = c * s.n[1] * s.n[1];
        dmm_asm_bar_jac(inst, b, kb);
    }
    for (k = 0; k < m->n_panels; k++) {
        inst->lams[k] = 0.0f; /* no lambda Hessian */
    }
    return dmm_asm_panels(inst, 1, &n.constraint);
}
