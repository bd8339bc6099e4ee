/*
 * dmm_assemble.c - residual and Jacobian assembly.
 */
#include "dmm_assemble.h"

#include "dmm_bar.h"
#include "dmm_integ.h"
#include "dmm_math.h"
#include "dmm_panel.h"

/* us = u + dus for the geometry, and v_s from the increment itself (the
 * integrator's coefficient and history term).  The arrays are read into
 * locals first: a store through one float pointer could otherwise alias
 * every other one, and the compiler would reload them all each time round
 * (this runs in every Newton iteration). */
void dmm_asm_trial_velocity(dmm_instance *inst)
{
    const uint16_t *free_dof = inst->free_dof;
    const float *u = inst->u, *dus = inst->dus, *hv = inst->hv;
    float *us = inst->us, *vs = inst->vs;
    const dmm_integ_coef c = inst->ic;
    uint32_t i, n = inst->n_free;
    for (i = 0; i < n; i++) { /* fixed DOFs: us = vs = 0 always; driven
                                 ones: set by the integrator for the step */
        uint32_t d = free_dof[i];
        float du = dus[d];
        us[d] = u[d] + du;
        vs[d] = dmm_integ_velocity(&c, du, hv[i]);
    }
}

/* Out of line: inlined, its locals and saved registers add 32 bytes to
 * dmm_asm_eval's frame, which is on the tick's deepest stack path
 * (docs/firmware-size.md), to save 8 instructions a call. */
DMM_NOINLINE void dmm_asm_clear(dmm_instance *inst, int want_jac)
{
    dmm_lu_clear(inst->rhs, inst->model->n_unknowns);
    if (want_jac) {
        dmm_lu_shape sh = dmm_asm_shape(inst);
        dmm_lu_zero(inst->jac, &sh); /* all the LU will read */
    }
}

void dmm_asm_clear_rhs(dmm_instance *inst)
{
    dmm_asm_clear(inst, 0);
}

/* Jacobian row r (an unknown index), addressed by column. */
static float *dmm_asm_row(dmm_instance *inst, int16_t r)
{
    return inst->jac + (uint32_t)r * inst->jac_row + inst->jac_off;
}

/* Row r of the bar's 4x4 tangent [[kb, -kb], [-kb, kb]]: kx, ky at the
 * DOFs of node i (ix, iy) and -kx, -ky at those of node j. */
static inline void dmm_asm_bar_row(dmm_instance *inst, int16_t r, const int16_t q[4],
                                   float kx, float ky)
{
    float *row = dmm_asm_row(inst, r);
    if (q[0] >= 0) row[q[0]] += kx;
    if (q[1] >= 0) row[q[1]] += ky;
    if (q[2] >= 0) row[q[2]] -= kx;
    if (q[3] >= 0) row[q[3]] -= ky;
}

/* The bar's tangent into the rows of its free DOFs, a test per entry. */
static inline void dmm_asm_bar_jac(dmm_instance *inst, const dmm_bar *b,
                                   const float kb[4])
{
    const int16_t *q = b->unk;
    if (q[0] >= 0) dmm_asm_bar_row(inst, q[0], q, kb[0], kb[1]);
    if (q[1] >= 0) dmm_asm_bar_row(inst, q[1], q, kb[2], kb[3]);
    if (q[2] >= 0) dmm_asm_bar_row(inst, q[2], q, -kb[0], -kb[1]);
    if (q[3] >= 0) dmm_asm_bar_row(inst, q[3], q, -kb[2], -kb[3]);
}

/* A node's two unknowns, x then y: 1 when both are free and next to each
 * other (as the ordering puts them), 0 when both are fixed, -1 else. */
static inline int dmm_asm_node_kind(const int16_t q[2])
{
    if (q[0] >= 0 && q[1] == q[0] + 1) {
        return 1;
    }
    return q[0] < 0 && q[1] < 0 ? 0 : -1;
}

/* sign kb added at rows r, r + 1 and columns c, c + 1. */
static inline void dmm_asm_block(float *row_r, uint32_t row_len, int16_t c,
                                 const float kb[4], float sign)
{
    float *p = row_r + c;
    p[0] += sign * kb[0];
    p[1] += sign * kb[1];
    p[row_len] += sign * kb[2];
    p[row_len + 1u] += sign * kb[3];
}

/* The bar's tangent, a 2 x 2 block at a time when each of its nodes is
 * either free in both directions or fixed in both (every bar of the
 * muscles dmm-mkmuscle draws but a roller's): no test per entry.  The
 * same sums as dmm_asm_bar_jac (sign * kb is exact for a sign of +-1). */
static inline void dmm_asm_bar_jac_fast(dmm_instance *inst, const dmm_bar *b,
                                        const float kb[4])
{
    const int16_t *q = b->unk;
    int fi = dmm_asm_node_kind(q), fj = dmm_asm_node_kind(q + 2);
    if (fi < 0 || fj < 0) {
        dmm_asm_bar_jac(inst, b, kb);
        return;
    }
    if (fi) {
        float *ri = dmm_asm_row(inst, q[0]);
        dmm_asm_block(ri, inst->jac_row, q[0], kb, 1.0f);
        if (fj) dmm_asm_block(ri, inst->jac_row, q[2], kb, -1.0f);
    }
    if (fj) {
        float *rj = dmm_asm_row(inst, q[2]);
        if (fi) dmm_asm_block(rj, inst->jac_row, q[0], kb, -1.0f);
        dmm_asm_block(rj, inst->jac_row, q[2], kb, 1.0f);
    }
}

void dmm_asm_bar_force(dmm_instance *inst, const dmm_bar *b, const dmm_bar_state *s)
{
    float fx = s->force * s->n[0];
    float fy = s->force * s->n[1];
    if (b->unk[0] >= 0) inst->rhs[b->unk[0]] += fx;
    if (b->unk[1] >= 0) inst->rhs[b->unk[1]] += fy;
    if (b->unk[2] >= 0) inst->rhs[b->unk[2]] -= fx;
    if (b->unk[3] >= 0) inst->rhs[b->unk[3]] -= fy;
}

static dmm_outcome dmm_asm_bars(dmm_instance *inst, float act, int want_jac)
{
    const dmm_model *m = inst->model;
    /* the loop's invariants in locals: the stores through rhs and jac
       below may alias the instance's floats for all the compiler knows
       (measured: 328 instructions a tick of the 8-panel muscle) */
    const int laws = inst->laws, mode = inst->fv_mode;
    const float ratio = inst->fv_ratio;
    float *fvp = inst->fv_point;
    uint32_t k;
    for (k = 0; k < m->n_bars; k++, fvp += 3) {
        const dmm_bar *b = &m->bar[k];
        dmm_bar_state s;
        int bad = dmm_bar_eval_fvp(b, (dmm_force_length)m->force_length, inst->us,
                                   inst->vs, act, laws, mode, ratio, fvp, &s);
        if (bad != 0) {
            return dmm_asm_fault(bad);
        }
        dmm_asm_bar_force(inst, b, &s);
        if (want_jac) {
            float kb[4];
            dmm_bar_tangent(&s, inst->ic.c_v, kb);
            dmm_asm_bar_jac_fast(inst, b, kb);
        }
    }
    return DMM_ASM_OK;
}

/* Inertia M a_s and the external load F (at the solve point, set by
 * dmm_inputs_loads) on every free DOF (locals as in
 * dmm_asm_trial_velocity). */
void dmm_asm_nodes(dmm_instance *inst, int want_jac)
{
    const uint16_t *free_dof = inst->free_dof, *free_unk = inst->free_unk;
    const float *mass = inst->fmass, *force = inst->fs;
    const float *dus = inst->dus, *ha = inst->ha;
    float *rhs = inst->rhs;
    const dmm_integ_coef c = inst->ic;
    uint32_t i, n = inst->n_free;
    for (i = 0; i < n; i++) {
        uint32_t d = free_dof[i];
        uint32_t q = free_unk[i];
        float acc = dmm_integ_accel(&c, dus[d], ha[i]);
        rhs[q] -= mass[i] * acc - force[d];
    }
    if (want_jac) { /* the mass terms on the diagonal, apart: no test a DOF */
        float *jac = inst->jac + inst->jac_off;
        const uint32_t step = inst->jac_row + 1u;
        for (i = 0; i < n; i++) {
            jac[free_unk[i] * step] += c.c_a * mass[i];
        }
    }
}

/* The panel's rows and columns in the Jacobian, for its volume Hessian. */
static void dmm_asm_panel_sink(dmm_instance *inst, const dmm_panel *p,
                               dmm_panel_sink *k)
{
    int r;
    k->all_free = 1u;
    for (r = 0; r < 8; r++) {
        k->col[r] = p->unk[r];
        k->row[r] = p->unk[r] >= 0 ? dmm_asm_row(inst, p->unk[r]) : 0;
        k->all_free = (uint8_t)(k->all_free & (p->unk[r] >= 0));
    }
}

dmm_outcome dmm_asm_panel_force(dmm_instance *inst, const dmm_panel *p, float lam,
                                const dmm_panel_geom *g)
{
    float sine = g->sine * p->orient;
    int r;
    if (!(sine > 0.0f) || !(sine < DMM_ASM_SINE_MAX)) {
        return DMM_COLLAPSED;
    }
    for (r = 0; r < 8; r++) {
        if (p->unk[r] >= 0) {
            inst->rhs[p->unk[r]] -= lam * g->grad[r];
        }
    }
    inst->rhs[p->lam] = -(g->vol - p->vol0);
    return DMM_ASM_OK;
}

/* The Jacobian's grad V column and grad V' row (the lambda Hessian of V
 * is already in). */
static void dmm_asm_panel_add(dmm_instance *inst, const dmm_panel *p,
                              const dmm_panel_geom *g, const dmm_panel_sink *k)
{
    if (k == 0) {
        return;
    }
    {
        float *lrow = dmm_asm_row(inst, p->lam);
        float big = inst->jac_gscale;
        int r;
        for (r = 0; r < 8; r++) {
            if (k->row[r] != 0) {
                k->row[r][p->lam] += g->grad[r];
                lrow[p->unk[r]] += g->grad[r];
                big = dmm_maxf(big, dmm_absf(g->grad[r]));
            }
        }
        inst->jac_gscale = big;
    }
}

static dmm_outcome dmm_asm_panels(dmm_instance *inst, int want_jac,
                                  float *constraint)
{
    const dmm_model *m = inst->model;
    uint32_t k;
    *constraint = 0.0f;
    for (k = 0; k < m->n_panels; k++) {
        const dmm_panel *p = &m->panel[k];
        float lam = inst->lams[k];
        float x[8];
        dmm_panel_sink sink;
        dmm_panel_geom g;
        int bad;
        dmm_panel_gather(p->node, m->x0, inst->us, x);
        if (want_jac) {
            dmm_asm_panel_sink(inst, p, &sink);
        }
        bad = dmm_panel_eval_into(x, &g, lam, want_jac ? &sink : 0);
        if (bad != 0) {
            return dmm_asm_fault(bad);
        }
        if (dmm_asm_panel_force(inst, p, lam, &g) != DMM_ASM_OK) {
            return DMM_COLLAPSED;
        }
        dmm_asm_panel_add(inst, p, &g, want_jac ? &sink : 0);
        *constraint = dmm_maxf(*constraint, dmm_absf(g.vol / p->vol0 - 1.0f));
    }
    return DMM_ASM_OK;
}

float dmm_asm_residual_norm(const dmm_instance *inst)
{
    const uint16_t *free_unk = inst->free_unk;
    const float *rhs = inst->rhs;
    float big = 0.0f;
    uint32_t i, n = inst->n_free;
    for (i = 0; i < n; i++) {
        float x = dmm_absf(rhs[free_unk[i]]);
        if (!(x <= big)) {
            big = x; /* keeps a NaN */
        }
    }
    return big;
}

/* The pivot scale of the assembled Jacobian (dmm_lu_factor_at): the
 * largest of its diagonal (stiffness, damping and mass terms) and of the
 * constraint gradients (the multipliers' rows and columns, the largest
 * entries of a muscle's Jacobian: mm^2 against N/mm), which the panels'
 * assembly kept in jac_scale.  Instead of a scan of every stored entry
 * (a fifth of a factorisation's instructions at 8 panels); an
 * off-diagonal stiffness entry beyond both does not occur in a truss
 * whose diagonal sums its bars' blocks (tests/unit/test_schedule.c holds
 * the two within a factor of two along runs of the test models). */
static void dmm_asm_jac_scale(dmm_instance *inst)
{
    const float *a = inst->jac + inst->jac_off;
    const uint32_t step = inst->jac_row + 1u, n = inst->model->n_unknowns;
    float big = 0.0f, g = inst->jac_gscale;
    uint32_t i;
    for (i = 0; i < n; i++) {
        float x = dmm_absf(a[i * step]);
        if (!(x <= big)) {
            big = x; /* keeps a NaN */
        }
    }
    inst->jac_kscale = big; /* the multipliers' diagonal is 0 */
    inst->jac_scale = !(big <= g) ? big : g;
}

dmm_outcome dmm_asm_eval(dmm_instance *inst, float act, int want_jac,
                         dmm_asm_norms *norms)
{
    dmm_outcome o;
    inst->jac_scale = 0.0f;
    inst->jac_gscale = 0.0f;
    dmm_asm_trial_velocity(inst);
    dmm_asm_clear(inst, want_jac);
    o = dmm_asm_bars(inst, act, want_jac);
    if (o != DMM_ASM_OK) {
        return o;
    }
    dmm_asm_nodes(inst, want_jac);
    o = dmm_asm_panels(inst, want_jac, &norms->constraint);
    if (o != DMM_ASM_OK) {
        return o;
    }
    if (want_jac) {
        dmm_asm_jac_scale(inst);
    }
    norms->residual = dmm_asm_residual_norm(inst);
    if (!dmm_isfinite(norms->residual) || !dmm_isfinite(norms->constraint)) {
        return DMM_NONFINITE;
    }
    return DMM_ASM_OK;
}

/* The columns lo .. hi that row i of the Jacobian's storage holds. */
static void dmm_asm_row_span(const dmm_lu_shape *sh, uint32_t i, uint32_t *lo,
                             uint32_t *hi)
{
    *lo = i > sh->kl ? i - sh->kl : 0u;
    *hi = sh->n - 1u - i > sh->ku ? i + sh->ku : sh->n - 1u;
}

/* The assembled matrix scaled symmetrically, a_ij / sqrt(m_i m_j) with m_i
 * the largest |a_ij| of row i (1 for a row of zeros), so that the pivot
 * test judges the structure and not its units: a stiff tendon beside a
 * flat, nearly parallel truss (pivots of the soft sideways DOFs 10^-6 of
 * the tendon's EA/l) is not a mechanism.  The rigidity matrix is symmetric
 * (bars' n n' blocks, the constraints' gradient as a row and a column),
 * and so is this scaling; it cannot make a singular matrix regular.  m
 * goes in rhs, which nothing reads after the rigidity matrix. */
static void dmm_asm_equilibrate(dmm_instance *inst)
{
    dmm_lu_shape sh = dmm_asm_shape(inst);
    float *m = inst->rhs;
    uint32_t i, j, lo, hi;
    for (i = 0; i < sh.n; i++) {
        float big;
        dmm_asm_row_span(&sh, i, &lo, &hi);
        big = dmm_lu_scale(dmm_asm_row(inst, (int16_t)i) + lo, hi - lo + 1u);
        m[i] = big > 0.0f ? 1.0f / sqrtf(big) : 1.0f; /* NaN stays NaN */
    }
    for (i = 0; i < sh.n; i++) {
        float *row = dmm_asm_row(inst, (int16_t)i);
        dmm_asm_row_span(&sh, i, &lo, &hi);
        for (j = lo; j <= hi; j++) {
            row[j] *= m[i] * m[j];
        }
    }
}

dmm_outcome dmm_asm_rigidity(dmm_instance *inst)
{
    const dmm_model *m = inst->model;
    dmm_asm_norms n = {0.0f, 0.0f};
    dmm_outcome o;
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
    o = dmm_asm_panels(inst, 1, &n.constraint);
    if (o == DMM_ASM_OK) {
        dmm_asm_equilibrate(inst);
    }
    return o;
}

/* Widens the rows of the unknowns idx[0..count-1] (negative: fixed) to
 * cover every one of them. */
static void dmm_asm_couple(uint16_t *prof, const int16_t *idx, int count)
{
    int lo, hi, c;
    dmm_asm_span(idx, count, &lo, &hi);
    for (c = 0; c < count; c++) {
        if (idx[c] >= 0) {
            uint16_t *r = prof + DMM_LU_REACH_STRIDE * (uint32_t)idx[c];
            r[0] = r[0] < (uint16_t)lo ? r[0] : (uint16_t)lo;
            r[1] = r[1] > (uint16_t)hi ? r[1] : (uint16_t)hi;
        }
    }
}

void dmm_asm_profile(const dmm_model *m, uint16_t *prof)
{
    uint32_t k;
    for (k = 0; k < m->n_unknowns; k++) {
        prof[DMM_LU_REACH_STRIDE * k] = (uint16_t)k; /* the diagonal */
        prof[DMM_LU_REACH_STRIDE * k + 1u] = (uint16_t)k;
    }
    for (k = 0; k < m->n_bars; k++) {
        dmm_asm_couple(prof, m->bar[k].unk, 4);
    }
    for (k = 0; k < m->n_panels; k++) {
        int16_t idx[9];
        int c;
        for (c = 0; c < 8; c++) {
            idx[c] = m->panel[k].unk[c];
        }
        idx[8] = m->panel[k].lam;
        dmm_asm_couple(prof, idx, 9);
    }
}
