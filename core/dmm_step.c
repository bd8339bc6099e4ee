/*
 * dmm_step.c - one time step (SPEC.md sections 6, 7): its inputs checked,
 * the integrator's preparation, the Newton iteration, the commit rule, the
 * candidate state and its outputs; and the mechanism probe.
 */
#include "dmm.h"

#include "dmm_assemble.h"
#include "dmm_inputs.h"
#include "dmm_integ.h"
#include "dmm_math.h"
#include "dmm_newton.h"
#include "dmm_outputs.h"
#include "dmm_step.h"

/* The inputs every step takes: an initialised instance, and inputs in
 * range (dmm_inputs_valid). */
static int dmm_step_inputs_valid(const dmm_instance *s, const dmm_inputs *in)
{
    return s != 0 && s->model != 0 && dmm_inputs_valid(s->model, in);
}

/* The one commit rule (SPEC.md s. 7): a fixed count of iterations commits
 * every iterate that evaluated (real-time iteration: the next step goes on
 * from it), flagged by its outcome; converging Newton only one within 10x
 * tolerance.  A singular, non-finite or collapsed iterate never. */
int dmm_step_commit_allowed(const dmm_instance *s, dmm_outcome o)
{
    if (o == DMM_CONVERGED || o == DMM_INACCURATE) {
        return 1;
    }
    return o == DMM_NOT_CONVERGED && s->cfg.iterations != 0u;
}

static void dmm_swap(float **a, float **b)
{
    float *t = *a;
    *a = *b;
    *b = t;
}

/* (up, u, un) -> (u, un, up): the state before, the state, a free
 * candidate buffer. */
static void dmm_rotate(float **before, float **now, float **next)
{
    float *t = *before;
    *before = *now;
    *now = *next;
    *next = t;
}

/* Publishes the candidate state and outputs; act is a(t + dt). */
static void dmm_step_commit(dmm_instance *s, const dmm_inputs *in, float act)
{
    const dmm_model *m = s->model;
    dmm_outputs t = s->out;
    uint32_t k;
    dmm_rotate(&s->up, &s->u, &s->un);
    dmm_rotate(&s->vp, &s->v, &s->vn);
    dmm_swap(&s->a, &s->an);
    dmm_swap(&s->lambda, &s->lams);
    s->out = s->next;
    s->next = t;
    s->activation = act;
    s->excitation = in->excitation;
    s->relaxed = 0u;
    s->info.drive_lag = 0.0f;
    for (k = 0; k < m->n_driven; k++) {
        s->drive[k] = s->u[m->driven[k]]; /* the input, or part of the way */
        if (in->drive != 0) {
            s->info.drive_lag = dmm_maxf(s->info.drive_lag, dmm_absf(in->drive[k] - s->drive[k]));
        }
    }
    for (k = 0; in->load != 0 && k < m->n_loads; k++) {
        s->load[k] = in->load[k];
    }
    s->info.steps++;
    /* from the count, not by adding dt each step: summed in float, t
       drifts (at 1 kHz by whole seconds over hours, and beyond 2^24 dt it
       stops moving at all); a product is within half an ulp of k dt */
    s->t = (float)s->info.steps * s->cfg.dt;
}

/* The part of the way to the inputs' drives that the next step on a fixed
 * count takes (dmm_instance.drive_frac): after a refusal half that of the
 * refused step (never below 2^-DMM_RETRY_HALVINGS), after a commit twice
 * that of the committed one, up to the whole way.  A driven DOF that
 * jumps is a kinematic step the structure next to it cannot follow in
 * one tick: appendix B driven from 0.8 to 1.2 of its muscle-tendon
 * length in one tick was refused by every retry, with its residual
 * growing as the retries' free moves were halved, until the latch
 * (tools/bench/hostile.sh, steps-20%).  Half of the jump on the retry, a
 * quarter on the one after, commits a state on the way, flagged by
 * info.drive_lag; the ticks after double the part back.  A converging
 * solve (iterations 0) always takes the whole way. */
static void dmm_step_drive_frac(dmm_instance *s, int committed)
{
    float f = s->drive_frac;
    float least = 1.0f / (float)(1ul << DMM_RETRY_HALVINGS);
    if (s->cfg.iterations == 0u) {
        s->drive_frac = 1.0f;
    } else {
        s->drive_frac = committed ? dmm_minf(1.0f, 2.0f * f) : dmm_maxf(0.5f * f, least);
    }
}

/* After Newton ended with outcome o and norms n: the candidate state and
 * its outputs, then the commit, or the failure with the state untouched. */
static dmm_status dmm_step_end(dmm_instance *s, const dmm_inputs *in, float act,
                               dmm_outcome o, dmm_asm_norms *n)
{
    int committed;
    if (o == DMM_NEWTON_PENDING) {
        /* a fixed count that commits its solve point: the residual of
           its last iterate with the outputs of the candidate state */
        dmm_integ_finish(s, in->drive);
        o = dmm_outputs_eval_residual(s, act, n);
        if (o == DMM_CONVERGED) {
            o = dmm_newton_judge(s, n);
        }
    } else if (dmm_step_commit_allowed(s, o)) {
        dmm_outcome out;
        dmm_integ_finish(s, in->drive);
        out = dmm_outputs_eval(s, act);
        if (out != DMM_CONVERGED) {
            o = out;
        }
    }
    s->info.residual = n->residual;
    s->info.constraint = n->constraint;
    s->info.outcome = (uint8_t)o;
    committed = dmm_step_commit_allowed(s, o);
    dmm_step_drive_frac(s, committed);
    if (!committed) {
        s->info.failed_steps++;
        if (s->info.refused_run < 0xFFFFu) {
            s->info.refused_run++;
        }
        return DMM_ERR_STEP_FAILED;
    }
    s->info.refused_run = 0u;
    dmm_step_commit(s, in, act);
    return DMM_OK;
}

/* The step limit of a step on a fixed count: max_step, and after a
 * refused step half the move that step's first iteration made (at most
 * its own limit, so each refusal in a row at least halves it), but never
 * below max_step / 2^DMM_RETRY_HALVINGS.  A refused step leaves the state
 * as it was, so the next tick with about the same inputs would fail the
 * same way, and the tick API latches after a run of them; a shorter
 * correction on the retry often gets through (the 32-panel muscle's
 * muscle-tendon length shortened by a fifth in 20 ms, then held: refused
 * from tick 1,023 to the end without it, 2 ticks refused with it).
 * Halving max_step instead, as this did first, does not shorten a
 * correction that was within it: the ankle's soleus and gastrocnemius
 * shortened by a fifth in 20 ms at full excitation, every element slack,
 * refused first moves of 0.6 to 3.3 mm with max_step 10 mm, their retries
 * the same ones, and both latched (24 and 250 refused ticks,
 * tools/bench/hostile.sh); halving the move, neither latches.  The same
 * work every tick; converging steps have their line search instead. */
static float dmm_step_limit(const dmm_instance *s)
{
    if (s->cfg.iterations == 0u || s->info.refused_run == 0u) {
        return s->max_step;
    }
    return dmm_maxf(0.5f * s->first_move, s->max_step / (float)(1ul << DMM_RETRY_HALVINGS));
}

float dmm_step_start(dmm_instance *s, const dmm_inputs *in, float act_next)
{
    float act_s;
    s->info.iterations = 0u;
    s->info.failed_unknown = -1;
    s->info.start_residual = 0.0f;
    s->step_limit = dmm_step_limit(s);
    s->first_move = s->step_limit; /* until the first iteration moves */
    act_s = dmm_integ_prepare(s, act_next, in->drive);
    dmm_inputs_loads(s, in->load);
    return act_s;
}

dmm_status dmm_step_inputs(dmm_instance *s, const dmm_inputs *in)
{
    dmm_asm_norms n = {0.0f, 0.0f};
    dmm_outcome o;
    float act;
    if (!dmm_step_inputs_valid(s, in)) {
        return DMM_ERR_ARGUMENT;
    }
    act = dmm_inputs_activation(s, in->excitation);
    o = dmm_newton(s, dmm_step_start(s, in, act), &n);
    return dmm_step_end(s, in, act, o, &n);
}

dmm_status dmm_step(dmm_instance *s, float activation)
{
    dmm_inputs in = {activation, 0, 0};
    return dmm_step_inputs(s, &in);
}

/* The same with another Newton; a separate function (not dmm_step through
 * a pointer) so that the tick's call graph stays static for the stack
 * bound, and the firmware does not link it unless it is used. */
dmm_status dmm_step_with(dmm_instance *s, const dmm_inputs *in, dmm_newton_fn fn,
                         void *ctx)
{
    dmm_asm_norms n = {0.0f, 0.0f};
    dmm_outcome o;
    float act;
    if (fn == 0 || !dmm_step_inputs_valid(s, in)) {
        return DMM_ERR_ARGUMENT;
    }
    act = dmm_inputs_activation(s, in->excitation);
    o = fn(s, dmm_step_start(s, in, act), &n, ctx);
    return dmm_step_end(s, in, act, o, &n);
}

#define DMM_EQUILIBRIUM_PARTS 10u

/* Static, converging steps of a huge dt: no velocity, and activation
 * dynamics that land on the excitation (exp(-dt / tau) = 0). */
static dmm_settings dmm_equilibrium_settings(const dmm_settings *c)
{
    dmm_settings k = *c;
    k.integrator = (uint8_t)DMM_STATIC;
    k.iterations = 0u;
    k.dt = 1.0e6f;
    return k;
}

/* The target of load k of in (in->load NULL: the model's magnitude). */
static float dmm_equilibrium_load(const dmm_instance *s, const dmm_inputs *in, uint32_t k)
{
    return in->load != 0 ? in->load[k] : s->model->load[k].magnitude;
}

/* Static steps to the equilibrium of in: the activation in
 * DMM_EQUILIBRIUM_PARTS parts, and, with all_parts, the loads and drives
 * in the same parts (their fractions written to the instance's own
 * inputs, which a step given none holds, the last part's the targets
 * themselves); without it they are applied from the first part.  The
 * last part is in itself, exactly. */
static dmm_status dmm_equilibrium_solve(dmm_instance *s, const dmm_inputs *in, int all_parts)
{
    const dmm_model *m = s->model;
    uint32_t j, k;
    dmm_status st = DMM_OK;
    for (j = 1; j <= DMM_EQUILIBRIUM_PARTS && st == DMM_OK; j++) {
        float frac = (float)j / (float)DMM_EQUILIBRIUM_PARTS;
        dmm_inputs part = *in;
        part.excitation = in->excitation * frac;
        if (j == DMM_EQUILIBRIUM_PARTS) {
            frac = 1.0f;
            part = *in; /* exactly */
        }
        if (all_parts) {
            for (k = 0; k < m->n_loads; k++) {
                s->load[k] = dmm_equilibrium_load(s, in, k) * frac;
            }
            for (k = 0; k < m->n_driven; k++) {
                s->drive[k] = in->drive != 0 ? in->drive[k] * frac : 0.0f;
            }
            part.load = j == DMM_EQUILIBRIUM_PARTS ? in->load : 0;
            part.drive = j == DMM_EQUILIBRIUM_PARTS ? in->drive : 0;
        }
        st = dmm_step_inputs(s, &part);
    }
    return st;
}

/* From rest, the static steps of dmm_equilibrium_solve: first with the
 * loads and drives applied at once (the activation's path alone), and
 * where that finds no equilibrium, from rest again with them in the
 * activation's parts.  Why both: a load near what the full activation can
 * hold has no equilibrium at a tenth of it (appendix B released under 0.9
 * of its isometric force: no start with the first path), while the first
 * path is the one the earlier results and the generated proofs were made
 * with. */
static dmm_status dmm_equilibrium_from_rest(dmm_instance *s, const dmm_inputs *in,
                                            const dmm_inputs *rest)
{
    dmm_status st = dmm_equilibrium_solve(s, in, 0);
    if (st == DMM_OK || (s->model->n_loads == 0u && s->model->n_driven == 0u)) {
        return st;
    }
    st = dmm_reset_inputs(s, rest);
    return st == DMM_OK ? dmm_equilibrium_solve(s, in, 1) : st;
}

dmm_status dmm_reset_equilibrium(dmm_instance *s, const dmm_inputs *in)
{
    dmm_inputs rest;
    dmm_settings keep;
    dmm_status st;
    uint32_t k;
    if (s == 0 || s->model == 0 || !dmm_inputs_valid(s->model, in)) {
        return DMM_ERR_ARGUMENT;
    }
    rest = *in;
    rest.excitation = 0.0f;
    rest.drive = 0; /* at rest in the reference geometry */
    st = dmm_reset_inputs(s, &rest);
    if (st != DMM_OK) {
        return st;
    }
    keep = s->cfg;
    s->cfg = dmm_equilibrium_settings(&keep);
    dmm_instance_constants(s);
    /* the slopes beyond the laws' kinks and where slack in the static
       solve's Jacobian: a relaxed muscle stretched has fibres with no
       force and no slope (dmm_law.h, DMM_PASSIVE_SLACK_SLOPE) */
    s->laws |= (uint8_t)(DMM_LAWS_KINKS | DMM_LAWS_SLACK);
    st = dmm_equilibrium_from_rest(s, in, &rest);
    s->cfg = keep;
    dmm_instance_constants(s);
    if (st != DMM_OK) {
        (void)dmm_reset_inputs(s, &rest);
        return DMM_ERR_STEP_FAILED;
    }
    for (k = 0; k < 2u * s->model->n_nodes; k++) {
        s->up[k] = s->u[k]; /* at rest: v = a = 0 from the static steps */
        s->vp[k] = 0.0f;
    }
    s->t = 0.0f;
    s->info.steps = 0u; /* so that bdf2 starts with backward Euler */
    s->info.failed_steps = 0u;
    return DMM_OK;
}

dmm_status dmm_probe_mechanism(dmm_instance *s)
{
    dmm_outcome o;
    uint32_t k;
    if (s == 0 || s->model == 0) {
        return DMM_ERR_ARGUMENT;
    }
    for (k = 0; k < 2u * s->model->n_nodes; k++) {
        s->us[k] = s->u[k]; /* the committed geometry itself */
    }
    s->info.failed_unknown = -1;
    o = dmm_asm_rigidity(s);
    if (o == DMM_ASM_OK) {
        dmm_lu_shape sh = dmm_asm_shape(s);
        o = dmm_newton_factor(s, &sh);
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
