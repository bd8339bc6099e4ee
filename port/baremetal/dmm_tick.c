/*
 * dmm_tick.c - the bare-metal tick API over the core's dmm_step_inputs:
 * the fault contract of dmm_tick.h.
 */
#include "dmm_tick.h"

dmm_tick_config dmm_tick_config_default(float dt, uint16_t iterations)
{
    dmm_tick_config c;
    c.core = dmm_settings_default(dt);
    c.core.iterations = iterations;
    c.fault_after = 0u;
    return c;
}

/* Points the output view at the instance's published values. */
static void dmm_tick_publish(dmm_tick *t)
{
    const dmm_instance *s = &t->core;
    dmm_tick_outputs *o = &t->out;
    o->muscle_force = s->out.muscle_force;
    o->muscle_length = s->out.muscle_length;
    o->bar_force = s->out.bar_force;
    o->bar_length = s->out.bar_length;
    o->bar_rate = s->out.bar_rate;
    o->panel_alpha = s->out.panel_alpha;
    o->panel_volume = s->out.panel_volume;
    o->lambda = s->lambda;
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
    t->cfg = *cfg;
    if (t->cfg.fault_after == 0u) {
        t->cfg.fault_after = (uint16_t)DMM_TICK_FAULT_AFTER;
    }
    st = dmm_init(&t->core, model, &cfg->core, mem);
    dmm_tick_clear(t);
    if (st == DMM_OK) {
        dmm_tick_publish(t);
    }
    return st;
}

dmm_status dmm_tick_reset(dmm_tick *t, float a0)
{
    dmm_status st;
    if (t == 0 || t->core.model == 0) {
        return DMM_ERR_ARGUMENT;
    }
    t->core.cfg = t->cfg.core;
    st = dmm_reset(&t->core, a0);
    if (st == DMM_OK) {
        dmm_tick_clear(t);
        dmm_tick_publish(t);
    }
    return st;
}

/* The safe outputs of a latched fault, in the core's spare output bank and
 * multiplier array (no step runs while latched): the muscle at rest in its
 * reference geometry, no pressure. */
static void dmm_tick_latch(dmm_tick *t)
{
    dmm_instance *s = &t->core;
    dmm_outputs *safe = &s->next;
    uint32_t k;
    dmm_outputs_rest(s->model, safe);
    for (k = 0; k < s->model->n_panels; k++) {
        s->lams[k] = 0.0f;
    }
    t->out.muscle_force = safe->muscle_force;
    t->out.muscle_length = safe->muscle_length;
    t->out.bar_force = safe->bar_force;
    t->out.bar_length = safe->bar_length;
    t->out.bar_rate = safe->bar_rate;
    t->out.panel_alpha = safe->panel_alpha;
    t->out.panel_volume = safe->panel_volume;
    t->out.lambda = s->lams;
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

dmm_status dmm_tick_step_inputs(dmm_tick *t, const dmm_inputs *in)
{
    dmm_tick_outputs *o;
    dmm_status st;
    if (t == 0) {
        return DMM_ERR_ARGUMENT;
    }
    o = &t->out;
    o->ticks++;
    if (t->latched) {
        o->faults = DMM_FAULT_LATCHED;
        return DMM_ERR_LATCHED;
    }
    if (!dmm_tick_config_intact(t)) {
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
        return dmm_tick_fail(t, dmm_tick_outcome_fault(o->outcome), st);
    }
    o->committed++;
    o->consecutive = 0u;
    o->faults = dmm_tick_outcome_fault(o->outcome);
    o->inaccurate += o->faults != 0u;
    o->fault_history |= o->faults;
    dmm_tick_publish(t);
    return DMM_OK;
}

dmm_status dmm_tick_step(dmm_tick *t, float activation)
{
    dmm_inputs in = {activation, 0, 0};
    return dmm_tick_step_inputs(t, &in);
}

const dmm_tick_outputs *dmm_tick_output(const dmm_tick *t)
{
    return &t->out;
}
