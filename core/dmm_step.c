/*
 * dmm_step.c - instance set-up, the Newton iteration of one time step
 * (SPEC.md section 7), the integrators' update (section 6) and the outputs
 * at the committed state (section 8).
 */
#include "dmm.h"

#include "dmm_assemble.h"
#include "dmm_bar.h"
#include "dmm_lu.h"
#include "dmm_math.h"
#include "dmm_panel.h"
#include "dmm_step.h"

#define DMM_DEFAULT_MAX_ITER 100u
#define DMM_DEFAULT_STEP 0.1f /* times the mean bar length */
#define DMM_DEFAULT_TOL_R 1.0e-5f /* times the model's force scale */
#define DMM_DEFAULT_TOL_G 2.0e-6f

dmm_config dmm_config_default(float dt)
{
    dmm_config c;
    c.dt = dt;
    c.theta = 1.4f;
    c.beta = 0.25f;
    c.gamma = 0.5f;
    c.integrator = (uint8_t)DMM_WILSON;
    c.velocity_dependence = 1u;
    c.iterations = 0u;
    c.max_iterations = 0u;
    c.tol_residual = 0.0f;
    c.tol_constraint = 0.0f;
    c.accept_unconverged = 0u;
    c.max_step = 0.0f;
    return c;
}

static int dmm_config_valid(const dmm_config *c)
{
    return c->dt > 0.0f && dmm_isfinite(c->dt) && c->theta >= 1.0f &&
           dmm_isfinite(c->theta) && c->beta > 0.0f && dmm_isfinite(c->beta) &&
           c->gamma >= 0.0f && dmm_isfinite(c->gamma) &&
           c->integrator <= (uint8_t)DMM_STATIC && c->tol_residual >= 0.0f &&
           dmm_isfinite(c->tol_residual) && c->tol_constraint >= 0.0f &&
           dmm_isfinite(c->tol_constraint) && c->max_step >= 0.0f &&
           dmm_isfinite(c->max_step);
}

static float dmm_mean_bar_length(const dmm_model *m)
{
    float sum = 0.0f;
    uint32_t k;
    for (k = 0; k < m->n_bars; k++) {
        sum += m->bar[k].len0;
    }
    return sum / (float)m->n_bars;
}

/* v_s = c_v (u_s - u) + kv_v v + kv_a a and a_s likewise (SPEC.md s. 6). */
static void dmm_step_constants(dmm_instance *s)
{
    const dmm_config *c = &s->cfg;
    float dt = c->dt;
    s->h = dt;
    s->c_v = s->kv_v = s->kv_a = 0.0f;
    s->c_a = s->ka_v = s->ka_a = 0.0f;
    if (c->integrator == (uint8_t)DMM_WILSON) {
        float h = c->theta * dt;
        s->h = h;
        s->c_a = 6.0f / (h * h);
        s->ka_v = -6.0f / h;
        s->ka_a = -2.0f;
        s->c_v = 3.0f / h;
        s->kv_v = -2.0f;
        s->kv_a = -0.5f * h;
    } else if (c->integrator == (uint8_t)DMM_NEWMARK) {
        float b = c->beta;
        float g = c->gamma;
        s->c_a = 1.0f / (b * dt * dt);
        s->ka_v = -1.0f / (b * dt);
        s->ka_a = -(0.5f / b - 1.0f);
        s->c_v = g / (b * dt);
        s->kv_v = 1.0f - g / b;
        s->kv_a = dt * (1.0f - 0.5f * g / b);
    } else if (c->integrator == (uint8_t)DMM_VELOCITY) {
        s->c_v = 1.0f / dt;
    }
    s->use_fv = (uint8_t)(c->velocity_dependence != 0u &&
                          c->integrator != (uint8_t)DMM_STATIC);
    s->tol_r = c->tol_residual > 0.0f ? c->tol_residual
                                      : DMM_DEFAULT_TOL_R * s->model->force_scale;
    s->tol_g = c->tol_constraint > 0.0f ? c->tol_constraint : DMM_DEFAULT_TOL_G;
    s->max_step = c->max_step > 0.0f ? c->max_step
                                     : DMM_DEFAULT_STEP * dmm_mean_bar_length(s->model);
    {
        /* the LU's layout, cached for the assembly's row addresses */
        dmm_lu_shape sh = dmm_asm_model_shape(s->model, 0);
        s->jac_row = sh.stride;
        s->jac_off = sh.offset;
    }
}

static float *dmm_take(float **cursor, uint32_t n)
{
    float *p = *cursor;
    *cursor += n;
    return p;
}

static void dmm_carve_outputs(dmm_outputs *o, float **cur, const dmm_model *m)
{
    o->muscle_force = 0.0f;
    o->muscle_length = 1.0f;
    o->bar_force = dmm_take(cur, m->n_bars);
    o->bar_length = dmm_take(cur, m->n_bars);
    o->bar_rate = dmm_take(cur, m->n_bars);
    o->panel_alpha = dmm_take(cur, m->n_panels);
    o->panel_volume = dmm_take(cur, m->n_panels);
}

/* The free DOFs in unknown order (so the loops over them walk the rows). */
static void dmm_carve_free(dmm_instance *s, uint16_t *list)
{
    const dmm_model *m = s->model;
    uint32_t nd = 2u * m->n_nodes, d;
    s->free_dof = list;
    s->n_free = 0u;
    for (d = 0; d < nd; d++) {
        if (m->unk[d] >= 0) {
            s->n_free++;
        }
    }
    for (d = 0; d < nd; d++) {
        int16_t q = m->unk[d];
        if (q >= 0) {
            /* the rank of q among the DOF unknowns */
            uint32_t rank = 0u, e;
            for (e = 0; e < nd; e++) {
                rank += m->unk[e] >= 0 && m->unk[e] < q;
            }
            list[rank] = (uint16_t)d;
        }
    }
}

static void dmm_carve(dmm_instance *s, float *mem, uint16_t *piv)
{
    const dmm_model *m = s->model;
    uint32_t nd = 2u * m->n_nodes;
    float *cur = mem;
    s->u = dmm_take(&cur, nd);
    s->v = dmm_take(&cur, nd);
    s->a = dmm_take(&cur, nd);
    s->un = dmm_take(&cur, nd);
    s->vn = dmm_take(&cur, nd);
    s->an = dmm_take(&cur, nd);
    s->dus = dmm_take(&cur, nd);
    s->us = dmm_take(&cur, nd);
    s->vs = dmm_take(&cur, nd);
    s->lambda = dmm_take(&cur, m->n_panels);
    s->lams = dmm_take(&cur, m->n_panels);
    s->rhs = dmm_take(&cur, m->n_unknowns);
    s->dz = dmm_take(&cur, m->n_unknowns);
    s->jac = dmm_take(&cur, m->jac_len);
    dmm_carve_outputs(&s->out, &cur, m);
    dmm_carve_outputs(&s->next, &cur, m);
    s->piv = piv;
    dmm_carve_free(s, piv + m->n_unknowns);
    s->reach = piv + 2u * m->n_unknowns;
    dmm_asm_profile(m, s->reach);
    dmm_lu_reach(s->reach, m->n_unknowns,
                 m->jac_kind == (uint8_t)DMM_JAC_BAND ? m->band_lower
                                                      : m->n_unknowns - 1u);
}

/* Bar outputs at the candidate state; the bars' x force on the insertion. */
static dmm_outcome dmm_outputs_bars(dmm_instance *s, float act, float *fx)
{
    const dmm_model *m = s->model;
    dmm_outputs *o = &s->next;
    uint32_t k;
    *fx = 0.0f;
    for (k = 0; k < m->n_bars; k++) {
        const dmm_bar *b = &m->bar[k];
        dmm_bar_state st;
        int bad = dmm_bar_eval(b, (dmm_force_length)m->force_length, s->un, s->vn,
                               act, s->use_fv, &st);
        if (bad != 0) {
            return dmm_asm_fault(bad);
        }
        o->bar_force[k] = st.force;
        o->bar_length[k] = st.len;
        o->bar_rate[k] = st.rate;
        if (b->node[1] == m->insertion) {
            *fx += st.force * st.n[0];
        } else if (b->node[0] == m->insertion) {
            *fx -= st.force * st.n[0];
        }
    }
    return DMM_CONVERGED;
}

/* Panel outputs at the candidate state; adds the constraints' x force on
 * the insertion, lambda grad V. */
static dmm_outcome dmm_outputs_panels(dmm_instance *s, float *fx)
{
    const dmm_model *m = s->model;
    dmm_outputs *o = &s->next;
    uint32_t k;
    int c;
    for (k = 0; k < m->n_panels; k++) {
        const dmm_panel *p = &m->panel[k];
        dmm_panel_geom g;
        float x[8];
        int bad;
        dmm_asm_panel_coords(m, p, s->un, x);
        bad = dmm_panel_eval_into(x, &g, 0.0f, 0);
        if (bad != 0) {
            return dmm_asm_fault(bad);
        }
        o->panel_volume[k] = g.vol / p->vol0;
        o->panel_alpha[k] = DMM_DEG_PER_RAD * dmm_asinf(g.sine);
        for (c = 0; c < 4; c++) {
            if (p->node[c] == m->insertion) {
                *fx += s->lams[k] * g.grad[2 * c];
            }
        }
    }
    return DMM_CONVERGED;
}

/* Outputs at the candidate state (un, vn, lams) and activation act into
 * s->next.  Returns DMM_CONVERGED or the fault that prevents them. */
static dmm_outcome dmm_outputs_eval(dmm_instance *s, float act)
{
    const dmm_model *m = s->model;
    dmm_outputs *o = &s->next;
    uint32_t ins = 2u * m->insertion;
    uint32_t org = 2u * m->origin;
    float fx, fp = 0.0f;
    dmm_outcome r = dmm_outputs_bars(s, act, &fx);
    if (r == DMM_CONVERGED) {
        r = dmm_outputs_panels(s, &fp);
    }
    if (r != DMM_CONVERGED) {
        return r;
    }
    fx += fp;
    o->muscle_force = m->muscle_len0 > 0.0f ? fx : -fx;
    o->muscle_length = ((m->x0[ins] + s->un[ins]) - (m->x0[org] + s->un[org])) /
                       m->muscle_len0;
    return dmm_isfinite(o->muscle_force) && dmm_isfinite(o->muscle_length)
               ? DMM_CONVERGED
               : DMM_NONFINITE;
}

static void dmm_swap(float **a, float **b)
{
    float *t = *a;
    *a = *b;
    *b = t;
}

/* Publishes the candidate state and outputs. */
static void dmm_commit(dmm_instance *s, float act)
{
    dmm_outputs t = s->out;
    dmm_swap(&s->u, &s->un);
    dmm_swap(&s->v, &s->vn);
    dmm_swap(&s->a, &s->an);
    dmm_swap(&s->lambda, &s->lams);
    s->out = s->next;
    s->next = t;
    s->activation = act;
}

dmm_status dmm_reset(dmm_instance *s, float activation)
{
    const dmm_model *m;
    uint32_t k;
    if (s == 0 || s->model == 0 || !(activation >= 0.0f && activation <= 1.0f)) {
        return DMM_ERR_ARGUMENT;
    }
    m = s->model;
    for (k = 0; k < 2u * m->n_nodes; k++) {
        s->u[k] = s->v[k] = s->a[k] = 0.0f;
        s->un[k] = s->vn[k] = s->an[k] = 0.0f;
        s->dus[k] = s->us[k] = s->vs[k] = 0.0f;
    }
    for (k = 0; k < m->n_panels; k++) {
        s->lambda[k] = s->lams[k] = 0.0f;
    }
    s->t = 0.0f;
    s->info.outcome = (uint8_t)DMM_CONVERGED;
    s->info.iterations = 0u;
    s->info.failed_unknown = -1;
    s->info.residual = 0.0f;
    s->info.constraint = 0.0f;
    s->info.steps = 0u;
    s->info.failed_steps = 0u;
    if (dmm_outputs_eval(s, activation) != DMM_CONVERGED) {
        return DMM_ERR_MODEL;
    }
    dmm_commit(s, activation);
    return DMM_OK;
}

dmm_status dmm_init(dmm_instance *s, const dmm_model *model,
                    const dmm_config *cfg, float *mem, uint32_t mem_len,
                    uint16_t *piv, uint32_t piv_len)
{
    if (s == 0 || model == 0 || cfg == 0 || mem == 0 || piv == 0) {
        return DMM_ERR_ARGUMENT;
    }
    if (!dmm_config_valid(cfg)) {
        return DMM_ERR_ARGUMENT;
    }
    if (dmm_model_check(model) != DMM_OK) {
        return DMM_ERR_MODEL;
    }
    if (mem_len < DMM_MEM_LEN(model->n_nodes, model->n_bars, model->n_panels,
                              model->n_unknowns, model->jac_len) ||
        piv_len < DMM_PIV_LEN(model->n_unknowns)) {
        return DMM_ERR_MEMORY;
    }
    s->model = model;
    s->cfg = *cfg;
    dmm_step_constants(s);
    dmm_carve(s, mem, piv);
    return dmm_reset(s, 0.0f);
}

/* Factors the assembled Jacobian, dense or band as the model says. */
static dmm_outcome dmm_factor(dmm_instance *s, const dmm_lu_shape *sh)
{
    uint32_t bad = dmm_lu_factor(s->jac, sh, s->piv);
    if (bad != 0u) {
        s->info.failed_unknown = (int16_t)(bad - 1u);
        return DMM_SINGULAR;
    }
    return DMM_CONVERGED;
}

/* Solves J dz = -[R; c] with the Jacobian just assembled, into s->dz:
 * in place in rhs, whose buffer then becomes dz (and dz's the next rhs,
 * which every assembly clears first), so nothing is copied. */
static dmm_outcome dmm_newton_solve(dmm_instance *s)
{
    const dmm_model *m = s->model;
    dmm_lu_shape sh = dmm_asm_shape(s);
    float *x = s->rhs;
    uint32_t k;
    if (dmm_factor(s, &sh) != DMM_CONVERGED) {
        return DMM_SINGULAR;
    }
    dmm_lu_solve(s->jac, &sh, s->piv, x);
    s->rhs = s->dz;
    s->dz = x;
    for (k = 0; k < m->n_unknowns; k++) {
        if (!dmm_isfinite(x[k])) {
            return DMM_NONFINITE;
        }
    }
    return DMM_CONVERGED;
}

/* z += alpha dz */
static void dmm_newton_move(dmm_instance *s, float alpha)
{
    const dmm_model *m = s->model;
    uint32_t k;
    for (k = 0; k < s->n_free; k++) {
        uint32_t d = s->free_dof[k];
        s->dus[d] += alpha * s->dz[m->unk[d]];
    }
    for (k = 0; k < m->n_panels; k++) {
        s->lams[k] += alpha * s->dz[m->panel[k].lam];
    }
}

/* The fraction of dz to take: all of it, unless a displacement would move
 * by more than max_step.  Far from the solution (a soft structure at rest
 * under its first load) a full Newton correction can be many times the
 * bar lengths; near it the limit never binds, so convergence stays
 * quadratic.  The cost is the same every iteration. */
static float dmm_newton_fraction(const dmm_instance *s)
{
    const dmm_model *m = s->model;
    float big = 0.0f;
    uint32_t k;
    for (k = 0; k < s->n_free; k++) {
        big = dmm_maxf(big, dmm_absf(s->dz[m->unk[s->free_dof[k]]]));
    }
    return big > s->max_step ? s->max_step / big : 1.0f;
}

/* A Newton update with the step limit (the device's iteration). */
static dmm_outcome dmm_newton_update(dmm_instance *s)
{
    dmm_outcome o = dmm_newton_solve(s);
    if (o == DMM_CONVERGED) {
        dmm_newton_move(s, dmm_newton_fraction(s));
    }
    return o;
}

static dmm_outcome dmm_classify(const dmm_instance *s, const dmm_asm_norms *n)
{
    if (n->residual <= s->tol_r && n->constraint <= s->tol_g) {
        return DMM_CONVERGED;
    }
    if (n->residual <= 10.0f * s->tol_r && n->constraint <= 10.0f * s->tol_g) {
        return DMM_INACCURATE;
    }
    return DMM_NOT_CONVERGED;
}

/* Exactly cfg.iterations updates, then the residual at the last iterate. */
static dmm_outcome dmm_newton_fixed(dmm_instance *s, float act, dmm_asm_norms *n)
{
    uint32_t k;
    dmm_outcome o;
    for (k = 0; k < s->cfg.iterations; k++) {
        o = dmm_asm_eval(s, act, 1, n);
        if (o == DMM_CONVERGED) {
            o = dmm_newton_update(s);
        }
        if (o != DMM_CONVERGED) {
            return o;
        }
        s->info.iterations = (uint16_t)(k + 1u);
    }
    o = dmm_asm_eval(s, act, 0, n);
    return o == DMM_CONVERGED ? dmm_classify(s, n) : o;
}

/* The size of an iterate's error: the residual in units of the model's
 * force scale, or the relative volume error, whichever is worse. */
static float dmm_merit(const dmm_instance *s, const dmm_asm_norms *n)
{
    return dmm_maxf(n->residual / s->model->force_scale, n->constraint);
}

/* How an update is accepted: a polishing update always; a loose one when
 * its merit is at most twice the last (lets a Newton path whose residual
 * rises before it falls go on); a monotone one only when it decreases the
 * merit (Armijo, 1e-4), which breaks Newton's cycling across a kink. */
typedef enum { DMM_ACCEPT_ANY, DMM_ACCEPT_LOOSE, DMM_ACCEPT_MONOTONE } dmm_accept;

static int dmm_acceptable(dmm_accept rule, float merit, float merit0, float alpha)
{
    if (rule == DMM_ACCEPT_ANY) {
        return 1;
    }
    if (rule == DMM_ACCEPT_LOOSE) {
        return merit <= 2.0f * merit0;
    }
    return merit <= (1.0f - 1.0e-4f * alpha) * merit0;
}

/* Moves by alpha dz and assembles there, halving the move (up to 30 times)
 * while the rule refuses it; the last move is kept if it evaluates.  A move
 * to where a bar or panel collapses is always halved. */
static dmm_outcome dmm_newton_advance(dmm_instance *s, float act, float alpha,
                                      float merit0, dmm_accept rule,
                                      dmm_asm_norms *n)
{
    dmm_outcome o = DMM_COLLAPSED;
    int tries;
    dmm_newton_move(s, alpha);
    for (tries = 0; tries < 30; tries++) {
        o = dmm_asm_eval(s, act, 1, n);
        if (o == DMM_CONVERGED &&
            (tries == 29 || dmm_acceptable(rule, dmm_merit(s, n), merit0, alpha))) {
            return o;
        }
        alpha *= 0.5f;
        dmm_newton_move(s, -alpha);
    }
    return o;
}

/* Within tolerance, within 10x tolerance, or neither, in tolerance units. */
static float dmm_scaled(const dmm_instance *s, const dmm_asm_norms *n)
{
    return dmm_maxf(n->residual / s->tol_r, n->constraint / s->tol_g);
}

/* Host mode: limited, safeguarded Newton updates until within tolerance,
 * then one more (it takes the error to rounding level even along soft
 * directions, where a small residual can still mean a visible error), at
 * most max_iterations updates.  Stops early when float rounding stalls the
 * residual within 10x tolerance (outcome DMM_INACCURATE). */
static dmm_outcome dmm_newton_converge(dmm_instance *s, float act,
                                       dmm_asm_norms *n)
{
    uint32_t cap = s->cfg.max_iterations != 0u ? s->cfg.max_iterations
                                               : DMM_DEFAULT_MAX_ITER;
    float last = 3.0e38f;
    float best = 3.0e38f;
    uint32_t k, since_best = 0;
    int polished = 0;
    dmm_outcome o = dmm_asm_eval(s, act, 1, n);
    for (k = 0; o == DMM_CONVERGED; k++) {
        float scaled = dmm_scaled(s, n);
        float merit = dmm_merit(s, n);
        dmm_accept rule;
        if (scaled <= 1.0f) {
            if (polished) {
                return DMM_CONVERGED;
            }
            polished = 1;
        } else if (k == cap || (scaled <= 10.0f && scaled > 0.5f * last)) {
            return dmm_classify(s, n);
        }
        last = scaled;
        since_best = merit < best ? 0u : since_best + 1u;
        best = merit < best ? merit : best;
        /* six updates without a new best merit: Newton is cycling */
        rule = polished ? DMM_ACCEPT_ANY
                        : (since_best >= 6u ? DMM_ACCEPT_MONOTONE : DMM_ACCEPT_LOOSE);
        o = dmm_newton_solve(s);
        if (o == DMM_CONVERGED) {
            o = dmm_newton_advance(s, act, dmm_newton_fraction(s), merit, rule, n);
        }
        s->info.iterations = (uint16_t)(k + 1u);
    }
    return o;
}

/* The integrator's state at t + dt from the solve point (SPEC.md s. 6). */
static void dmm_advance(dmm_instance *s)
{
    const dmm_config *c = &s->cfg;
    float dt = c->dt;
    uint32_t i;
    for (i = 0; i < s->n_free; i++) {
        uint32_t d = s->free_dof[i];
        float du = s->dus[d];
        float acc = s->c_a * du + s->ka_v * s->v[d] + s->ka_a * s->a[d];
        if (c->integrator == (uint8_t)DMM_WILSON) {
            float an = s->a[d] + (acc - s->a[d]) / c->theta;
            s->an[d] = an;
            s->un[d] = s->u[d] + dt * s->v[d] +
                       (dt * dt / 6.0f) * (an + 2.0f * s->a[d]);
            s->vn[d] = s->v[d] + 0.5f * dt * (an + s->a[d]);
        } else if (c->integrator == (uint8_t)DMM_NEWMARK) {
            s->an[d] = acc;
            s->un[d] = s->us[d];
            s->vn[d] = s->v[d] + dt * ((1.0f - c->gamma) * s->a[d] + c->gamma * acc);
        } else {
            s->an[d] = 0.0f;
            s->un[d] = s->us[d];
            s->vn[d] = c->integrator == (uint8_t)DMM_VELOCITY ? du / dt : 0.0f;
        }
    }
}

static int dmm_activation_valid(float a)
{
    return a >= 0.0f && a <= 1.0f; /* false for NaN */
}

/* Where Newton starts: the multipliers of the last step, and the
 * displacement extrapolated from the committed state at its velocity,
 * du = h v (at most max_step), so that the solve point's velocity starts
 * near v (v - h a / 2 for Wilson, v for Newmark) and not at the reversed
 * -2 v that du = 0 gives the Wilson formula: at 1 kHz the force-velocity
 * law then sends Newton far off.  (Extrapolating with the acceleration as
 * well overshoots at coarse steps, where Wilson's accelerations ring.)
 * Static steps start from the last state.  Returns the activation at the
 * solve point. */
float dmm_step_start(dmm_instance *s, float act_next)
{
    const dmm_config *c = &s->cfg;
    float hv = c->integrator == (uint8_t)DMM_STATIC ? 0.0f : s->h;
    float big = 0.0f;
    uint32_t k;
    for (k = 0; k < s->n_free; k++) { /* fixed DOFs stay 0 throughout */
        big = dmm_maxf(big, dmm_absf(hv * s->v[s->free_dof[k]]));
    }
    if (big > s->max_step) {
        hv *= s->max_step / big; /* the step limit applies to it too */
    }
    for (k = 0; k < s->n_free; k++) {
        uint32_t d = s->free_dof[k];
        s->dus[d] = hv * s->v[d];
        s->us[d] = s->u[d] + s->dus[d];
    }
    for (k = 0; k < s->model->n_panels; k++) {
        s->lams[k] = s->lambda[k];
    }
    s->info.iterations = 0u;
    s->info.failed_unknown = -1;
    if (c->integrator == (uint8_t)DMM_WILSON) {
        return s->activation + c->theta * (act_next - s->activation);
    }
    return act_next;
}

/* A fixed-count step that ended beyond tolerance is committed when the
 * configuration asks for it. */
static int dmm_accepted(const dmm_instance *s, dmm_outcome o)
{
    return o == DMM_NOT_CONVERGED && s->cfg.iterations != 0u &&
           s->cfg.accept_unconverged != 0u;
}

/* The built-in Newton: a fixed count, or to convergence on the host. */
static dmm_outcome dmm_newton(dmm_instance *s, float act, dmm_asm_norms *n)
{
    return s->cfg.iterations != 0u ? dmm_newton_fixed(s, act, n)
                                   : dmm_newton_converge(s, act, n);
}

/* After Newton ended with outcome o and norms n: the candidate state and
 * its outputs, then the commit, or the failure with the state untouched. */
static dmm_status dmm_step_end(dmm_instance *s, float activation, dmm_outcome o,
                               const dmm_asm_norms *n)
{
    s->info.residual = n->residual;
    s->info.constraint = n->constraint;
    if (o == DMM_CONVERGED || o == DMM_INACCURATE || dmm_accepted(s, o)) {
        dmm_outcome out;
        dmm_advance(s);
        out = dmm_outputs_eval(s, activation);
        if (out != DMM_CONVERGED) {
            o = out;
        }
    }
    s->info.outcome = (uint8_t)o;
    if (o != DMM_CONVERGED && o != DMM_INACCURATE && !dmm_accepted(s, o)) {
        s->info.failed_steps++;
        return DMM_ERR_STEP_FAILED;
    }
    dmm_commit(s, activation);
    s->info.steps++;
    /* from the count, not by adding dt each step: summed in float, t
       drifts (at 1 kHz by whole seconds over hours, and beyond 2^24 dt it
       stops moving at all); a product is within half an ulp of k dt */
    s->t = (float)s->info.steps * s->cfg.dt;
    return DMM_OK;
}

/* The arguments every step takes: an initialised instance, and an
 * activation in [0, 1]. */
static int dmm_step_args_valid(const dmm_instance *s, float activation)
{
    return s != 0 && s->model != 0 && dmm_activation_valid(activation);
}

dmm_status dmm_step(dmm_instance *s, float activation)
{
    dmm_asm_norms n = {0.0f, 0.0f};
    dmm_outcome o;
    if (!dmm_step_args_valid(s, activation)) {
        return DMM_ERR_ARGUMENT;
    }
    o = dmm_newton(s, dmm_step_start(s, activation), &n);
    return dmm_step_end(s, activation, o, &n);
}

/* The same with another Newton; a separate function (not dmm_step through
 * a pointer) so that the tick's call graph stays static for the stack
 * bound, and the firmware does not link it unless it is used. */
dmm_status dmm_step_with(dmm_instance *s, float activation, dmm_newton_fn fn, void *ctx)
{
    dmm_asm_norms n = {0.0f, 0.0f};
    dmm_outcome o;
    if (fn == 0 || !dmm_step_args_valid(s, activation)) {
        return DMM_ERR_ARGUMENT;
    }
    o = fn(s, dmm_step_start(s, activation), &n, ctx);
    return dmm_step_end(s, activation, o, &n);
}

dmm_status dmm_probe_mechanism(dmm_instance *s)
{
    dmm_outcome o;
    uint32_t k;
    if (s == 0 || s->model == 0) {
        return DMM_ERR_ARGUMENT;
    }
    (void)dmm_step_start(s, s->activation);
    for (k = 0; k < 2u * s->model->n_nodes; k++) {
        s->us[k] = s->u[k]; /* the committed geometry itself */
    }
    o = dmm_asm_rigidity(s);
    if (o == DMM_CONVERGED) {
        dmm_lu_shape sh = dmm_asm_shape(s);
        o = dmm_factor(s, &sh);
    }
    s->info.outcome = (uint8_t)o;
    return o == DMM_CONVERGED ? DMM_OK : DMM_ERR_STEP_FAILED;
}

int dmm_unknown_describe(const dmm_model *m, int unknown, int *node, int *dir)
{
    uint32_t k;
    for (k = 0; k < 2u * m->n_nodes; k++) {
        if (m->unk[k] == unknown) {
            *node = (int)(k >> 1);
            *dir = (int)(k & 1u);
            return 0;
        }
    }
    for (k = 0; k < m->n_panels; k++) {
        if (m->panel[k].lam == unknown) {
            *node = (int)k;
            *dir = 0;
            return 1;
        }
    }
    return -1;
}
