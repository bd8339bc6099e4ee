/*
 * dmm_newton.c - the Newton iteration of one time step at its solve point
 * (SPEC.md section 7): a fixed count of limited updates (the device's
 * schedule), or safeguarded updates to convergence (the host's).
 */
#include "dmm_newton.h"

#include "dmm_integ.h"
#include "dmm_lu.h"
#include "dmm_math.h"

#define DMM_DEFAULT_MAX_ITER 100u

/* Below this activation a fixed count takes the passive law's slack
 * slope (dmm_newton_count). */
#define DMM_RELAXED_ACT 1.0e-3f

/* Factors the assembled Jacobian, dense or band as the model says. */
dmm_outcome dmm_newton_factor(dmm_instance *s, const dmm_lu_shape *sh)
{
    uint32_t bad = dmm_lu_factor(s->jac, sh, s->piv);
    if (bad != 0u) {
        s->info.failed_unknown = (int16_t)(bad - 1u);
        return DMM_SINGULAR;
    }
    return DMM_ASM_OK;
}

/* Solves with the factors in jac: J dz = -[R; c], in place in rhs, whose
 * buffer then becomes dz (and dz's the next rhs, which every assembly
 * clears first), so nothing is copied. */
static dmm_outcome dmm_newton_back(dmm_instance *s, const dmm_lu_shape *sh)
{
    const dmm_model *m = s->model;
    float *x = s->rhs;
    uint32_t k;
    dmm_lu_solve(s->jac, sh, s->piv, x);
    s->rhs = s->dz;
    s->dz = x;
    for (k = 0; k < m->n_unknowns; k++) {
        if (!dmm_isfinite(x[k])) {
            return DMM_NONFINITE;
        }
    }
    return DMM_ASM_OK;
}

/* Factors the Jacobian just assembled (the pivot test at the scale its
 * assembly found) and solves with it, into s->dz. */
static dmm_outcome dmm_newton_solve(dmm_instance *s)
{
    dmm_lu_shape sh = dmm_asm_shape(s);
    dmm_lu_units u;
    const dmm_lu_units *look = 0;
    uint32_t bad;
    /* the second look only without a mass term (static and quasi-static
       steps: dmm-mkmuscle's check, dmm_reset_equilibrium): in a dynamic
       step the mass dominates a soft direction's pivot, and one that fails
       the first test is a step to refuse and retry shorter (accepted, the
       converged run of a harsh gait refused 524 ticks instead of 98) */
    if (!(s->ic.c_a > 0.0f)) {
        u.panel = s->model->panel;
        u.n_panels = s->model->n_panels;
        u.k_scale = s->jac_kscale;
        u.g_scale = s->jac_gscale;
        look = &u;
    }
    bad = dmm_lu_factor_at(s->jac, &sh, s->piv, s->jac_scale, look);
    if (bad != 0u) {
        s->info.failed_unknown = (int16_t)(bad - 1u);
        return DMM_SINGULAR;
    }
    return dmm_newton_back(s, &sh);
}

/* z += alpha dz */
static void dmm_newton_move(dmm_instance *s, float alpha)
{
    const dmm_model *m = s->model;
    const uint16_t *free_dof = s->free_dof, *free_unk = s->free_unk;
    const float *dz = s->dz;
    float *dus = s->dus, *lams = s->lams;
    uint32_t k, n = s->n_free;
    for (k = 0; k < n; k++) {
        dus[free_dof[k]] += alpha * dz[free_unk[k]];
    }
    for (k = 0; k < m->n_panels; k++) {
        lams[k] += alpha * dz[m->panel[k].lam];
    }
}

/* The fraction of dz to take: all of it, unless a displacement would move
 * by more than the step's limit (max_step, or less after refused steps:
 * dmm_step_limit in dmm_step.c).  Far from the solution (a soft structure at rest
 * under its first load) a full Newton correction can be many times the
 * bar lengths; near it the limit never binds, so convergence stays
 * quadratic.  *moved: the largest displacement change the fraction makes.
 * The cost is the same every iteration. */
static float dmm_newton_fraction(const dmm_instance *s, float *moved)
{
    const uint16_t *free_unk = s->free_unk;
    const float *dz = s->dz;
    float big = 0.0f;
    uint32_t k, n = s->n_free;
    for (k = 0; k < n; k++) {
        big = dmm_maxf(big, dmm_absf(dz[free_unk[k]]));
    }
    *moved = dmm_minf(big, s->step_limit);
    return big > s->step_limit ? s->step_limit / big : 1.0f;
}

static float dmm_newton_dot(const float *x, const float *y, uint32_t n)
{
    float sum = 0.0f;
    uint32_t k;
    for (k = 0; k < n; k++) {
        sum = fmaf(x[k], y[k], sum);
    }
    return sum;
}

/* y += c x */
static void dmm_newton_axpy(float *y, float c, const float *x, uint32_t n)
{
    uint32_t k;
    for (k = 0; k < n; k++) {
        y[k] = fmaf(c, x[k], y[k]);
    }
}

/* The Broyden iterations of a fixed count (good Broyden, Sherman-Morrison
 * form on the factors of J0, after C. T. Kelley, Iterative Methods for
 * Linear and Nonlinear Equations, SIAM 1995, ch. 7).  With H_j the inverse
 * the j-th iteration since the factorisation used (H_0 = J0^-1), its
 * direction p_j and step s_j = alpha_j p_j (alpha_j the step limit's
 * fraction), the secant update of B_j = H_j^-1 that makes B_{j+1} s_j =
 * y_j = F_{j+1} - F_j is, in inverse form,
 *   H_{j+1} = (I + c_j s_j') H_j,
 *   c_j = -(w + (1 - alpha_j) p_j) / (s_j' (w + p_j)),  w = H_j F_{j+1},
 * so H_j is J0^-1 followed by the pairs (c, s) of the updates so far:
 * 2 n multiply-adds a pair and a solve with the factors.  bro holds the
 * directions p_0 .. p_3 of the iterations since the factorisation (their
 * alpha in s->bro_alpha), then c_0 .. c_2.  With -F in rhs (the
 * assembly's sign), z = H_j (-F_{j+1}) = -w.  An update whose denominator
 * is not safely away from 0 is made with c = 0 (the same work): H stays
 * as it was. */
static void dmm_newton_broyden(dmm_instance *s, uint32_t updates)
{
    const uint32_t n = s->model->n_unknowns;
    const float *p = s->bro + updates * n; /* the last direction */
    float *z = s->dz, *c = s->bro + (1u + DMM_BROYDEN_MAX + updates) * n;
    float alpha = s->bro_alpha[updates];
    float den = 0.0f, pp = 0.0f, pz = 0.0f, sz, inv;
    uint32_t j, k;
    for (j = 0; j + 1u < updates; j++) { /* z = H_j (-F) */
        const float *cj = s->bro + (1u + DMM_BROYDEN_MAX + j) * n;
        const float *pj = s->bro + j * n;
        dmm_newton_axpy(z, s->bro_alpha[j] * dmm_newton_dot(pj, z, n), cj, n);
    }
    /* den = s' (w + p) = alpha p' (p - z); c = (z - (1 - alpha) p) / den;
       the last update's axpy in the same pass (the same arithmetic) */
    if (updates > 0u) {
        const float *cj = s->bro + (DMM_BROYDEN_MAX + updates) * n;
        const float *pj = s->bro + (updates - 1u) * n;
        float d = s->bro_alpha[updates - 1u] * dmm_newton_dot(pj, z, n);
        for (k = 0; k < n; k++) {
            float zk = fmaf(d, cj[k], z[k]);
            z[k] = zk;
            den = fmaf(p[k], p[k] - zk, den);
            pp = fmaf(p[k], p[k], pp);
            pz = fmaf(p[k], zk, pz);
        }
    } else {
        for (k = 0; k < n; k++) {
            den = fmaf(p[k], p[k] - z[k], den);
            pp = fmaf(p[k], p[k], pp);
            pz = fmaf(p[k], z[k], pz);
        }
    }
    /* the direction: H_{j+1} (-F) = z + c (s' z), s = alpha p, with p' z
       summed in the same pass (the same sum as a dot of its own, in the
       same order), and c and the direction in one more pass.  (p' z as
       p' p - p' (p - z) saves the third sum but rounds otherwise: the
       32-panel muscle's relaxation at NNB then refused a tick.) */
    sz = alpha * pz;
    den *= alpha;
    inv = dmm_absf(den) > 1.0e-6f * alpha * pp && dmm_isfinite(den) ? 1.0f / den : 0.0f;
    for (k = 0; k < n; k++) {
        float ck = (z[k] - (1.0f - alpha) * p[k]) * inv;
        c[k] = ck;
        z[k] = fmaf(sz, ck, z[k]);
    }
}

/* One iteration of a fixed count after its assembly: kind (DMM_ITER_*),
 * next the kind of the one after it (it keeps its direction only for a
 * Broyden iteration next), with *updates Broyden updates of the current
 * factorisation made and *alpha the fraction the last update took; a
 * limited move by the direction, its largest displacement change in
 * *moved. */
static dmm_outcome dmm_newton_iterate(dmm_instance *s, uint32_t kind, uint32_t next,
                                      uint32_t *updates, float *alpha, float *moved)
{
    dmm_lu_shape sh = dmm_asm_shape(s);
    const uint32_t nu = s->model->n_unknowns;
    dmm_outcome o;
    if (kind == DMM_ITER_NEWTON) {
        o = dmm_newton_solve(s);
        *updates = 0u;
    } else {
        o = dmm_newton_back(s, &sh);
        if (o == DMM_ASM_OK && kind == DMM_ITER_BROYDEN) {
            dmm_newton_broyden(s, *updates);
            (*updates)++;
        }
    }
    if (o != DMM_ASM_OK) {
        return o;
    }
    *alpha = dmm_newton_fraction(s, moved);
    if (next == DMM_ITER_BROYDEN && *updates < DMM_BROYDEN_MAX) {
        /* the direction and its fraction, for the Broyden update next */
        float *p = s->bro + *updates * nu;
        uint32_t k;
        for (k = 0; k < nu; k++) {
            p[k] = s->dz[k];
        }
        s->bro_alpha[*updates] = *alpha;
    }
    dmm_newton_move(s, *alpha);
    return DMM_ASM_OK;
}

static dmm_outcome dmm_newton_classify(const dmm_instance *s, const dmm_asm_norms *n)
{
    if (n->residual <= s->tol_r && n->constraint <= s->tol_g) {
        return DMM_CONVERGED;
    }
    if (n->residual <= 10.0f * s->tol_r && n->constraint <= 10.0f * s->tol_g) {
        return DMM_INACCURATE;
    }
    return DMM_NOT_CONVERGED;
}

dmm_outcome dmm_newton_judge(const dmm_instance *s, const dmm_asm_norms *n)
{
    if ((n->residual > DMM_DIVERGE_RESIDUAL * s->model->force_scale &&
         n->residual >= s->info.start_residual) ||
        n->constraint > DMM_DIVERGE_CONSTRAINT) {
        return DMM_DIVERGED; /* running away: refused, the state held */
    }
    return dmm_newton_classify(s, n);
}

/* 1 when an iteration after k projects (is not a Broyden one). */
static int dmm_newton_projects_later(const dmm_instance *s, uint32_t k)
{
    uint32_t j;
    for (j = k + 1u; j < s->cfg.iterations; j++) {
        if (DMM_SCHEDULE_KIND(s->cfg.schedule, j) != DMM_ITER_BROYDEN) {
            return 1;
        }
    }
    return 0;
}

/* How iteration k of kind (DMM_ITER_*) takes the fibres' f_V: the first
 * (exact Newton: a schedule starts with one) about the prediction, a
 * Broyden one plainly (its secant update needs the residual to be one
 * function of the unknowns from iteration to iteration; measured, a
 * projection there makes the 8-panel muscle's steps worse, docs/model.md),
 * keeping its linearisation only for a later iteration that projects, a
 * chord or Newton one projected. */
static dmm_fvp_mode dmm_newton_fv_mode(const dmm_instance *s, uint32_t kind, uint32_t k)
{
    if (!(s->laws & (uint8_t)DMM_LAWS_PROJECT)) {
        return DMM_FVP_OFF;
    }
    if (k == 0u) {
        return (s->laws & (uint8_t)DMM_LAWS_PREDICT) ? DMM_FVP_PREDICT : DMM_FVP_START;
    }
    if (kind == DMM_ITER_BROYDEN) {
        return dmm_newton_projects_later(s, k) ? DMM_FVP_START : DMM_FVP_OFF;
    }
    return kind == DMM_ITER_NEWTON ? DMM_FVP_NEWTON : DMM_FVP_CHORD;
}

/* The first iteration's prediction of the fibres' f_V (DMM_FVP_PREDICT,
 * core/dmm_bar.h): f_V(r) at the start iterate times a_t / act, the value
 * that keeps a fibre's active force a f_L f_V through the step's change of
 * activation (within the law's range [0, 2]).  The fibre is in series with
 * elastic tissue, whose force cannot jump: activated from 0 to 1 the
 * fibres shorten at nearly v_max at first (f_V near 0).
 * Starting Newton there instead of at f_V(r) (appendix B's step 0 -> 1:
 * the fibres' r from 0 to -0.85 along the law's convex branch, five exact
 * iterations) brings the tick of a jump of activation within reach of the
 * schedule.  With the activation unchanged the ratio is 1 and nothing is
 * predicted: a jump of the muscle-tendon length does move the tissue's
 * force (keeping f_V there instead, 9 of 2,000 ticks of appendix B under
 * random lengths were refused, tests/unit/test_tick_hostile.c).  From a
 * reset at rest (dmm_reset_inputs) the tissue carries no force whatever
 * the activation given there: the first step is a step from 0, ratio 0
 * (the benchmark's classes from rest: 75 -> 87 of 120 runs meet the
 * deviation rule).  Only a rising activation is predicted: a falling one
 * predicts the fibres giving at up to v_max, which no class gained from,
 * and the 32-panel muscle's random class then refused a tick where the
 * muscle had gone slack. */
static float dmm_newton_fv_ratio(const dmm_instance *s, float act)
{
    float a_t = s->relaxed ? 0.0f : s->activation;
    float ratio = a_t / (act > 0.0f ? act : 1.0f); /* always divided: same cost */
    return act > a_t ? ratio : 1.0f;
}

/* Exactly cfg.iterations updates, each as the schedule says (the device's
 * fixed schedule: the same work every step), then the residual at the
 * last iterate: here for Wilson, in the outputs of the committed state
 * for the others (DMM_NEWTON_PENDING; dmm_step.c).  Where an iterate after
 * the first does not evaluate (a panel or bar collapsed, a force not
 * finite), the count stops there and goes on with the last iterate that
 * evaluated, which the final residual then judges like any other
 * (real-time iteration, SPEC.md s. 7: that is
 * the iterate the step has; refusing it held the state, and with fast
 * inputs the next tick was refused the same way until the latch: 1,375
 * and 1,449 of 2,000 ticks of two Hill muscles at NBB under a length at
 * random every tick, tools/bench/hostile.sh).  Such a tick does less work,
 * never more.  At the start iterate there is nothing to go back to: the
 * step is refused; so is a Jacobian that does not factor (a mechanism is
 * refused as singular, docs/model.md) or a direction that is not finite
 * (measured: refusing those too changes none of the hostile runs). */
static dmm_outcome dmm_newton_count(dmm_instance *s, float act, dmm_asm_norms *n)
{
    uint32_t k, updates = 0u;
    float alpha = 1.0f, moved;
    dmm_outcome o;
    s->fv_ratio = dmm_newton_fv_ratio(s, act);
    /* a relaxed muscle (activation below DMM_RELAXED_ACT at both ends of
       the step): its tension-only passive fibres below their slack
       length take DMM_PASSIVE_SLACK_SLOPE in the Jacobian (only there:
       the fixed point is the same), as dmm_reset_equilibrium's solve
       does.  With no activation such a fibre has no force, no slope and
       no damping, and the belly's rows keep only their masses: Hill
       muscles stretched relaxed at 20 ms (a gait of +-5 % at 1 Hz,
       excitation 0) were refused as singular from the first tick and
       latched, or committed 3.7 F0 where the converged run gives 0.05 F0
       (a helper's hunt, /work/exp/h1: over 276 muscle-period pairs the
       relaxed gait's latched runs 7 -> 1, a relaxing muscle's refused
       ticks 435 -> 14; the classes with activation unchanged) */
    if (act < DMM_RELAXED_ACT && s->activation < DMM_RELAXED_ACT) {
        s->laws = (uint8_t)(s->laws | (uint8_t)DMM_LAWS_SLACK);
    } else {
        s->laws = (uint8_t)(s->laws & (uint8_t)~(uint8_t)DMM_LAWS_SLACK);
    }
    for (k = 0; k < s->cfg.iterations; k++) {
        uint32_t next = k + 1u < s->cfg.iterations
                            ? DMM_SCHEDULE_KIND(s->cfg.schedule, k + 1u)
                            : DMM_ITER_NEWTON;
        uint32_t kind = DMM_SCHEDULE_KIND(s->cfg.schedule, k);
        s->fv_mode = (uint8_t)dmm_newton_fv_mode(s, kind, k);
        o = dmm_asm_eval(s, act, kind == DMM_ITER_NEWTON, n);
        if (o != DMM_ASM_OK) {
            if (k == 0u) {
                return o; /* at the start iterate: nothing to go back to */
            }
            dmm_newton_move(s, -alpha); /* back to the iterate that evaluated */
            break;
        }
        if (k == 0u) {
            s->info.start_residual = n->residual; /* at the start iterate */
        }
        o = dmm_newton_iterate(s, kind, next, &updates, &alpha,
                               k == 0u ? &s->first_move : &moved);
        if (o == DMM_SINGULAR && dmm_newton_classify(s, n) != DMM_NOT_CONVERGED) {
            /* within (10x) tolerance already, where the Jacobian does
               not factor: as the host's polish (dmm_newton_converge), the
               iterate is the solution, judged (and flagged) as any other.
               A relaxed muscle at rest, every element slack, has only its
               masses on some rows, below the pivot test at a long period
               (a 10 N, 8-panel muscle at 20 ms, excitation 0 at its rest
               length: every tick was refused and the tick API latched at
               the tenth; relaxing from full activation, latched 0.5 s
               after the excitation went to 0, at 2 tolerances) */
            s->info.failed_unknown = -1;
            break;
        }
        if (o != DMM_ASM_OK) {
            return o; /* singular, or a direction not finite */
        }
        s->info.iterations = (uint16_t)(k + 1u);
    }
    s->fv_mode = (uint8_t)DMM_FVP_OFF; /* the committed state: the law's */
    if (dmm_integ_commits_solve(s)) {
        dmm_asm_trial_velocity(s); /* us, vs of the last iterate */
        return DMM_NEWTON_PENDING;
    }
    o = dmm_asm_eval(s, act, 0, n);
    if (o != DMM_ASM_OK) {
        return o;
    }
    return dmm_newton_judge(s, n);
}

/* The size of an iterate's error: the residual in units of the model's
 * force scale, or the relative volume error, whichever is worse. */
static float dmm_newton_merit(const dmm_instance *s, const dmm_asm_norms *n)
{
    return dmm_maxf(n->residual / s->model->force_scale, n->constraint);
}

/* How an update is accepted: a polishing update always; a loose one when
 * its merit is at most twice the last (lets a Newton path whose residual
 * rises before it falls go on); a monotone one only when it decreases the
 * merit (Armijo, 1e-4), which breaks Newton's cycling across a kink. */
typedef enum { DMM_ACCEPT_ANY, DMM_ACCEPT_LOOSE, DMM_ACCEPT_MONOTONE } dmm_newton_rule;

static int dmm_newton_acceptable(dmm_newton_rule rule, float merit, float merit0, float alpha)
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
static dmm_outcome dmm_newton_try(dmm_instance *s, float act, float alpha,
                                      float merit0, dmm_newton_rule rule,
                                      dmm_asm_norms *n)
{
    dmm_outcome o = DMM_COLLAPSED;
    int tries;
    dmm_newton_move(s, alpha);
    for (tries = 0; tries < 30; tries++) {
        o = dmm_asm_eval(s, act, 1, n);
        if (o == DMM_ASM_OK &&
            (tries == 29 || dmm_newton_acceptable(rule, dmm_newton_merit(s, n), merit0, alpha))) {
            return o;
        }
        alpha *= 0.5f;
        dmm_newton_move(s, -alpha);
    }
    return o;
}

/* Within tolerance, within 10x tolerance, or neither, in tolerance units. */
static float dmm_newton_scaled(const dmm_instance *s, const dmm_asm_norms *n)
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
    dmm_outcome o;
    s->fv_mode = (uint8_t)DMM_FVP_OFF; /* exact Newton on the law itself */
    o = dmm_asm_eval(s, act, 1, n);
    for (k = 0; o == DMM_ASM_OK; k++) {
        float scaled = dmm_newton_scaled(s, n);
        float merit = dmm_newton_merit(s, n);
        dmm_newton_rule rule;
        if (scaled <= 1.0f) {
            if (polished) {
                return DMM_CONVERGED;
            }
            polished = 1;
        } else if (k == cap || (scaled <= 10.0f && scaled > 0.5f * last)) {
            return dmm_newton_classify(s, n);
        }
        last = scaled;
        since_best = merit < best ? 0u : since_best + 1u;
        best = merit < best ? merit : best;
        /* six updates without a new best merit: Newton is cycling */
        rule = polished ? DMM_ACCEPT_ANY
                        : (since_best >= 6u ? DMM_ACCEPT_MONOTONE : DMM_ACCEPT_LOOSE);
        o = dmm_newton_solve(s);
        if (o == DMM_SINGULAR && polished) {
            /* within tolerance already: the polish is a refinement, and a
               state with no stiffness along some direction (a slack toe-law
               tendon at rest, where every force is 0) has a singular
               Jacobian and is still the solution */
            s->info.failed_unknown = -1;
            return DMM_CONVERGED;
        }
        if (o == DMM_ASM_OK) {
            float moved;
            o = dmm_newton_try(s, act, dmm_newton_fraction(s, &moved), merit, rule, n);
        }
        s->info.iterations = (uint16_t)(k + 1u);
    }
    return o;
}

dmm_outcome dmm_newton(dmm_instance *s, float act, dmm_asm_norms *n)
{
    return s->cfg.iterations != 0u ? dmm_newton_count(s, act, n)
                                   : dmm_newton_converge(s, act, n);
}
