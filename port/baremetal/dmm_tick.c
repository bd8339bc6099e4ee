/*
 * dmm_tick.c - the bare-metal tick API over the core's dmm_step_inputs:
 * the fault contract of dmm_tick.h.
 */
#include "dmm_tick.h"

#include <float.h>
#include <string.h>

dmm_tick_config dmm_tick_config_default(float dt, uint16_t iterations)
{
    dmm_tick_config c;
    c.core = dmm_settings_default(dt);
    c.core.iterations = iterations;
    c.fault_after = 0u;
    c.model_hash = 0u;
    return c;
}

/* ------------------------------------------------------------ the hash */
/* MurmurHash3's 32-bit word step: every bit of a word reaches every bit
 * of the hash; the same on every target whatever its byte order or struct
 * padding (the words are values, not memory), and small code. */
static uint32_t dmm_tick_mix(uint32_t h, uint32_t w)
{
    w *= 0xCC9E2D51u;
    w = (w << 15) | (w >> 17);
    w *= 0x1B873593u;
    h ^= w;
    h = (h << 13) | (h >> 19);
    return h * 5u + 0xE6546B64u;
}

static uint32_t dmm_tick_bits(float x)
{
    uint32_t w;
    memcpy(&w, &x, sizeof w);
    return w;
}

static uint32_t dmm_tick_pair(int32_t lo, int32_t hi)
{
    return (uint32_t)(uint16_t)lo | (uint32_t)(uint16_t)hi << 16;
}

/* Out of line and not cloned: the hash runs once, at init, and small code
 * matters more than speed there (-O3 would otherwise unroll it at every
 * call: 1.3 KiB instead of 0.9). */
#if defined(__clang__)
__attribute__((noinline))
#elif defined(__GNUC__)
__attribute__((noinline, noclone))
#endif
static uint32_t dmm_tick_words(uint32_t h, const uint32_t *w, uint32_t n)
{
    uint32_t k;
    for (k = 0; k < n; k++) {
        h = dmm_tick_mix(h, w[k]);
    }
    return h;
}

/* The nodes' coordinates, unknowns and masses, the driven DOFs, the
 * loads. */
static uint32_t dmm_tick_hash_nodes(uint32_t h, const dmm_model *m)
{
    uint32_t k;
    for (k = 0; k < 2u * m->n_nodes; k++) {
        uint32_t w[3];
        w[0] = dmm_tick_bits(m->x0[k]);
        w[1] = dmm_tick_pair(m->unk[k], 0);
        w[2] = dmm_tick_bits(m->mass[k >> 1]);
        h = dmm_tick_words(h, w, 3u);
    }
    for (k = 0; k < m->n_driven; k++) {
        h = dmm_tick_mix(h, m->driven[k]);
    }
    for (k = 0; k < m->n_loads; k++) {
        uint32_t w[2];
        w[0] = m->load[k].dof;
        w[1] = dmm_tick_bits(m->load[k].magnitude);
        h = dmm_tick_words(h, w, 2u);
    }
    return h;
}

/* Every field of every bar and panel. */
static uint32_t dmm_tick_hash_elements(uint32_t h, const dmm_model *m)
{
    uint32_t k;
    for (k = 0; k < m->n_bars; k++) {
        const dmm_bar *b = &m->bar[k];
        uint32_t w[11];
        w[0] = dmm_tick_pair(b->node[0], b->node[1]);
        w[1] = dmm_tick_pair(b->unk[0], b->unk[1]);
        w[2] = dmm_tick_pair(b->unk[2], b->unk[3]);
        w[3] = dmm_tick_pair(b->type, b->law);
        w[4] = dmm_tick_bits(b->d0[0]);
        w[5] = dmm_tick_bits(b->d0[1]);
        w[6] = dmm_tick_bits(b->len0);
        w[7] = dmm_tick_bits(b->stiff);
        w[8] = dmm_tick_bits(b->inv_lopt);
        w[9] = dmm_tick_bits(b->inv_vmax);
        w[10] = dmm_tick_bits(b->toe);
        h = dmm_tick_words(h, w, 11u);
    }
    for (k = 0; k < m->n_panels; k++) {
        const dmm_panel *p = &m->panel[k];
        uint32_t w[9];
        w[0] = dmm_tick_pair(p->node[0], p->node[1]);
        w[1] = dmm_tick_pair(p->node[2], p->node[3]);
        w[2] = dmm_tick_pair(p->unk[0], p->unk[1]);
        w[3] = dmm_tick_pair(p->unk[2], p->unk[3]);
        w[4] = dmm_tick_pair(p->unk[4], p->unk[5]);
        w[5] = dmm_tick_pair(p->unk[6], p->unk[7]);
        w[6] = dmm_tick_pair(p->lam, 0);
        w[7] = dmm_tick_bits(p->vol0);
        w[8] = dmm_tick_bits(p->orient);
        h = dmm_tick_words(h, w, 9u);
    }
    return h;
}

uint32_t dmm_tick_model_hash(const dmm_model *m)
{
    uint32_t w[13];
    if (m == 0) {
        return 0u;
    }
    w[0] = dmm_tick_pair(m->n_nodes, m->n_bars);
    w[1] = dmm_tick_pair(m->n_panels, m->n_unknowns);
    w[2] = dmm_tick_pair(m->origin, m->insertion);
    w[3] = (uint32_t)m->force_length | (uint32_t)m->act_dynamics << 8 |
           (uint32_t)m->jac_kind << 16 | (uint32_t)(m->lu_small != 0) << 24;
    w[4] = dmm_tick_pair(m->band, m->tendon);
    w[5] = dmm_tick_pair(m->n_driven, m->n_loads);
    w[6] = m->jac_len;
    w[7] = dmm_tick_bits(m->muscle_len0);
    w[8] = dmm_tick_bits(m->lambda0);
    w[9] = dmm_tick_bits(m->force_scale);
    w[10] = dmm_tick_bits(m->tau_act);
    w[11] = dmm_tick_bits(m->tau_deact);
    w[12] = DMM_MODEL_FORMAT;
    {
        uint32_t h = dmm_tick_words(0x9E3779B9u, w, 13u);
        h = dmm_tick_hash_nodes(h, m);
        h = dmm_tick_hash_elements(h, m);
        return h != 0u ? h : 1u;
    }
}

/* ---------------------------------------------------------- the view */
/* Points the output view at a bank of outputs: the instance's published
 * one, or the safe values of a latch. */
static void dmm_tick_view(dmm_tick *t, const dmm_outputs *src, const float *lambda,
                          float activation, float excitation)
{
    dmm_tick_outputs *o = &t->out;
    o->muscle_force = src->muscle_force;
    o->muscle_length = src->muscle_length;
    o->activation = activation;
    o->excitation = excitation;
    o->reaction = src->reaction;
    o->fibre_length = src->fibre_length;
    o->fibre_velocity = src->fibre_velocity;
    o->fibre_length_norm = src->fibre_length_norm;
    o->fibre_velocity_norm = src->fibre_velocity_norm;
    o->tendon_force = src->tendon_force;
    o->tendon_length = src->tendon_length;
    o->tendon_strain = src->tendon_strain;
    o->committed_constraint = src->constraint;
    o->bar_force = src->bar_force;
    o->bar_length = src->bar_length;
    o->bar_rate = src->bar_rate;
    o->bar_length_norm = src->bar_length_norm;
    o->bar_rate_norm = src->bar_rate_norm;
    o->panel_alpha = src->panel_alpha;
    o->panel_volume = src->panel_volume;
    o->lambda = lambda;
}

/* The view of the instance's committed state. */
static void dmm_tick_publish(dmm_tick *t)
{
    const dmm_instance *s = &t->core;
    dmm_tick_view(t, &s->out, s->lambda, s->activation, s->excitation);
}

/* Has the instance's configuration been changed since init (by a stray
 * write, say)?  Compared field by field, NaN-safe. */
static int dmm_tick_config_intact(const dmm_tick *t)
{
    const dmm_settings *k = &t->core.cfg;
    const dmm_settings *c = &t->cfg.core;
    return k->dt == c->dt && k->theta == c->theta && k->beta == c->beta &&
           k->gamma == c->gamma && k->integrator == c->integrator &&
           k->velocity_dependence == c->velocity_dependence &&
           k->iterations == c->iterations && k->iterations != 0u &&
           k->max_iterations == c->max_iterations &&
           k->tol_residual == c->tol_residual &&
           k->tol_constraint == c->tol_constraint && k->max_step == c->max_step &&
           k->schedule == c->schedule &&
           t->core.model != 0;
}

static void dmm_tick_clear(dmm_tick *t)
{
    dmm_tick_outputs *o = &t->out;
    o->residual = 0.0f;
    o->constraint = 0.0f;
    o->drive_lag = 0.0f;
    o->outcome = (uint8_t)DMM_CONVERGED;
    o->faults = 0u;
    o->fault_history = 0u;
    o->ticks = o->committed = o->failed = o->inaccurate = o->consecutive = 0u;
    t->latched = 0u;
}

dmm_status dmm_tick_init(dmm_tick *t, const dmm_model *model,
                         const dmm_tick_config *cfg, const dmm_storage *mem)
{
    dmm_status st;
    if (t == 0 || cfg == 0 || cfg->core.iterations == 0u) {
        return DMM_ERR_ARGUMENT;
    }
    /* a generated configuration is for its own model only: checked once
       the tables are known to be sound enough to read */
    if (cfg->model_hash != 0u && model != 0 && dmm_model_check(model) == DMM_OK &&
        dmm_tick_model_hash(model) != cfg->model_hash) {
        return DMM_ERR_ARGUMENT;
    }
    /* dmm_init changes nothing when it refuses: nor does this, so that a
       refused re-init leaves a running instance as it was (its
       configuration was overwritten and its counters cleared, and every
       tick after refused as a changed configuration until the latch) */
    st = dmm_init(&t->core, model, &cfg->core, mem);
    if (st != DMM_OK) {
        return st;
    }
    t->cfg = *cfg;
    if (t->cfg.fault_after == 0u) {
        t->cfg.fault_after = (uint16_t)DMM_TICK_FAULT_AFTER;
    }
    dmm_tick_clear(t);
    dmm_tick_publish(t);
    return st;
}

dmm_status dmm_tick_reset_inputs(dmm_tick *t, const dmm_inputs *in)
{
    dmm_status st;
    if (t == 0 || t->core.model == 0) {
        return DMM_ERR_ARGUMENT;
    }
    t->core.cfg = t->cfg.core;
    st = dmm_reset_inputs(&t->core, in);
    if (st == DMM_ERR_MODEL) {
        /* valid inputs whose geometry does not evaluate (a drive that
           puts the insertion on the other end of its tendon: a bar of
           length 0): the core's state is at rest with them already, its
           outputs written into the bank a latch shows.  At rest with the
           activation alone instead, which evaluates (the model's
           reference, checked at init), as dmm_tick_reset_equilibrium
           leaves a muscle with no equilibrium; before, the call returned
           DMM_ERR_MODEL with the state reset, the outputs and counters
           not, and a latch's safe arrays overwritten (a bar's force
           36 N while latched) */
        dmm_inputs rest = {0.0f, 0, 0};
        rest.excitation = in->excitation;
        rest.load = in->load;
        st = dmm_reset_inputs(&t->core, &rest) == DMM_OK ? DMM_ERR_STEP_FAILED : DMM_ERR_MODEL;
    }
    if (st == DMM_OK || st == DMM_ERR_STEP_FAILED) {
        dmm_tick_clear(t);
        dmm_tick_publish(t);
    }
    return st;
}

dmm_status dmm_tick_reset(dmm_tick *t, float a0)
{
    dmm_inputs in = {a0, 0, 0};
    return dmm_tick_reset_inputs(t, &in);
}

dmm_status dmm_tick_reset_equilibrium(dmm_tick *t, const dmm_inputs *in)
{
    dmm_status st;
    if (t == 0 || t->core.model == 0 || in == 0) {
        return DMM_ERR_ARGUMENT;
    }
    t->core.cfg = t->cfg.core;
    st = dmm_reset_equilibrium(&t->core, in);
    if (st != DMM_ERR_ARGUMENT) { /* reset either way: at rest if it failed */
        dmm_tick_clear(t);
        dmm_tick_publish(t);
    }
    return st;
}

dmm_status dmm_tick_reset_mtu(dmm_tick *t, float excitation, float mtu_length_mm)
{
    float u;
    dmm_inputs in;
    dmm_status st = dmm_tick_mtu_drive(t, mtu_length_mm, &u);
    if (st != DMM_OK) {
        return st;
    }
    in.excitation = excitation;
    in.drive = &u;
    in.load = 0;
    return dmm_tick_reset_equilibrium(t, &in);
}

/* The safe outputs of a latched fault, in the core's spare output bank and
 * multiplier array (no step runs while latched): the muscle at rest in its
 * reference geometry, no activation, no pressure. */
static void dmm_tick_latch(dmm_tick *t)
{
    dmm_instance *s = &t->core;
    dmm_outputs *safe = &s->next;
    uint32_t k;
    dmm_outputs_rest(s->model, safe);
    for (k = 0; k < s->model->n_panels; k++) {
        s->lams[k] = 0.0f;
    }
    dmm_tick_view(t, safe, s->lams, 0.0f, 0.0f);
    t->latched = 1u;
}

static uint16_t dmm_tick_outcome_fault(uint8_t outcome)
{
    static const uint16_t bits[7] = {0u, DMM_FAULT_INACCURATE, DMM_FAULT_NOT_CONVERGED,
                                     DMM_FAULT_SINGULAR, DMM_FAULT_NONFINITE,
                                     DMM_FAULT_COLLAPSED, DMM_FAULT_DIVERGED};
    return outcome < 7u ? bits[outcome] : DMM_FAULT_NONFINITE;
}

/* Books a failed tick; latches after fault_after in a row. */
static dmm_status dmm_tick_fail(dmm_tick *t, uint16_t faults, dmm_status st)
{
    dmm_tick_outputs *o = &t->out;
    o->failed++;
    o->consecutive++;
    faults |= DMM_FAULT_HELD;
    if (o->consecutive >= t->cfg.fault_after) {
        dmm_tick_latch(t);
        faults |= DMM_FAULT_LATCHED;
    }
    o->faults = faults;
    o->fault_history |= faults;
    return st;
}

/* A finite excitation outside [0, 1] at the nearer end (a controller's
 * sum of reflex gains is not kept within [0, 1] to the last ulp, and a
 * refused tick there would count towards the latch); NaN and Inf as they
 * are, for the core to refuse.  *clamped DMM_FAULT_CLAMPED when it moved,
 * else 0.  (Each step call clamps the inputs it builds, so that none
 * holds two copies of them: the stack bound is dmm_tick_step's.) */
static float dmm_tick_clamp(float x, uint16_t *clamped)
{
    int over = x > 1.0f && x <= FLT_MAX, under = x < 0.0f && x >= -FLT_MAX;
    *clamped = over || under ? DMM_FAULT_CLAMPED : 0u;
    return over ? 1.0f : (under ? 0.0f : x);
}

/* One tick with the inputs in, their excitation clamped already
 * (DMM_FAULT_CLAMPED in clamped); in NULL: inputs its caller found
 * invalid (as the core refuses them). */
static dmm_status dmm_tick_run(dmm_tick *t, const dmm_inputs *in, uint16_t clamped)
{
    dmm_tick_outputs *o;
    dmm_status st;
    if (t == 0) {
        return DMM_ERR_ARGUMENT;
    }
    o = &t->out;
    o->ticks++;
    if (t->core.model == 0) {
        /* never initialised (a zeroed instance), or its init failed: no
           model to step, nor safe values to latch to (dmm_tick_latch
           needs the model's rest geometry; it was a NULL dereference) */
        o->failed++;
        o->consecutive++;
        o->faults = DMM_FAULT_INPUT | DMM_FAULT_HELD;
        o->fault_history |= o->faults;
        return DMM_ERR_ARGUMENT;
    }
    if (t->latched) {
        o->faults = DMM_FAULT_LATCHED;
        return DMM_ERR_LATCHED;
    }
    if (in == 0 || !dmm_tick_config_intact(t)) {
        return dmm_tick_fail(t, DMM_FAULT_INPUT, DMM_ERR_ARGUMENT);
    }
    st = dmm_step_inputs(&t->core, in);
    if (st == DMM_ERR_ARGUMENT) { /* the core checks the inputs first */
        return dmm_tick_fail(t, DMM_FAULT_INPUT, st);
    }
    o->residual = t->core.info.residual;
    o->constraint = t->core.info.constraint;
    o->outcome = t->core.info.outcome;
    if (st != DMM_OK) {
        return dmm_tick_fail(t, (uint16_t)(dmm_tick_outcome_fault(o->outcome) | clamped), st);
    }
    o->committed++;
    o->consecutive = 0u;
    o->drive_lag = t->core.info.drive_lag;
    o->faults = (uint16_t)(dmm_tick_outcome_fault(o->outcome) |
                           (o->drive_lag > 0.0f ? DMM_FAULT_LAGGING : 0u));
    o->inaccurate += o->faults != 0u;
    o->faults = (uint16_t)(o->faults | clamped);
    o->fault_history |= o->faults;
    dmm_tick_publish(t);
    return DMM_OK;
}

dmm_status dmm_tick_step_inputs(dmm_tick *t, const dmm_inputs *in)
{
    dmm_inputs use;
    uint16_t clamped = 0u;
    if (in == 0) {
        return dmm_tick_run(t, 0, 0u);
    }
    use = *in;
    use.excitation = dmm_tick_clamp(in->excitation, &clamped);
    return dmm_tick_run(t, &use, clamped);
}

dmm_status dmm_tick_step(dmm_tick *t, float activation)
{
    uint16_t clamped;
    dmm_inputs in = {0.0f, 0, 0};
    in.excitation = dmm_tick_clamp(activation, &clamped);
    return dmm_tick_run(t, &in, clamped);
}

/* ---------------------------------------- the muscle-tendon length */
/* The model's one driven DOF is the insertion's x, and the origin's x is
 * fixed: the insertion-origin distance along x is the length. */
int dmm_tick_mtu_model(const dmm_model *m)
{
    return m != 0 && m->n_driven == 1u && m->driven != 0 &&
           m->driven[0] == 2u * (uint32_t)m->insertion &&
           m->unk[2u * (uint32_t)m->origin] == DMM_FIXED && m->muscle_len0 != 0.0f;
}

dmm_status dmm_tick_mtu_drive(const dmm_tick *t, float mtu_length_mm, float *drive)
{
    float len0;
    if (t == 0 || drive == 0 || !dmm_tick_mtu_model(t->core.model)) {
        return DMM_ERR_ARGUMENT;
    }
    len0 = t->core.model->muscle_len0;
    /* a length beyond DMM_TICK_MTU_MAX_STRETCH times the reference is no
       measurement (l0 + 1e6 mm was committed at 7e8 N); NaN fails too */
    if (!(mtu_length_mm > 0.0f &&
          mtu_length_mm <= DMM_TICK_MTU_MAX_STRETCH * (len0 > 0.0f ? len0 : -len0))) {
        return DMM_ERR_ARGUMENT;
    }
    /* x_ins - x_org = len0 + u: for len0 > 0 the length is len0 + u, for
       a mirrored muscle -(len0 + u); L - |len0| and its negation, exact */
    *drive = len0 > 0.0f ? mtu_length_mm - len0 : -(mtu_length_mm + len0);
    return DMM_OK;
}

dmm_status dmm_tick_step_mtu(dmm_tick *t, float excitation, float mtu_length_mm)
{
    float u = 0.0f;
    dmm_inputs in;
    uint16_t clamped;
    int usable = dmm_tick_mtu_drive(t, mtu_length_mm, &u) == DMM_OK;
    in.excitation = dmm_tick_clamp(excitation, &clamped);
    in.drive = &u;
    in.load = 0;
    return dmm_tick_run(t, usable ? &in : 0, clamped);
}

const dmm_tick_outputs *dmm_tick_output(const dmm_tick *t)
{
    return &t->out;
}
