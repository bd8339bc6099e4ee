/*
 * dmm_tick.c - the bare-metal tick API over the core's dmm_step.
 */
#include "dmm_tick.h"

dmm_tick_config dmm_tick_config_default(float dt, uint16_t iterations)
{
    dmm_tick_config c;
    c.dt = dt;
    c.integrator = (uint8_t)DMM_WILSON;
    c.theta = 1.4f;
    c.beta = 0.25f;
    c.gamma = 0.5f;
    c.velocity_dependence = 1u;
    c.iterations = iterations;
    return c;
}

/* Points the output view at the instance's published values. */
static void dmm_tick_publish(dmm_tick *t)
{
    const dmm_instance *s = &t->core;
    dmm_tick_output_t *o = &t->out;
    o->muscle_force = s->out.muscle_force;
    o->muscle_length = s->out.muscle_length;
    o->bar_force = s->out.bar_force;
    o->bar_length = s->out.bar_length;
    o->bar_rate = s->out.bar_rate;
    o->panel_alpha = s->out.panel_alpha;
    o->panel_volume = s->out.panel_volume;
    o->lambda = s->lambda;
    o->residual = s->info.residual;
    o->constraint = s->info.constraint;
    o->outcome = s->info.outcome;
}

dmm_status dmm_tick_init(dmm_tick *t, const dmm_model *model,
                         const dmm_tick_config *cfg, float *mem,
                         uint32_t mem_len, uint16_t *piv, uint32_t piv_len)
{
    dmm_config c;
    dmm_status st;
    if (t == 0 || cfg == 0 || cfg->iterations == 0u) {
        return DMM_ERR_ARGUMENT;
    }
    c = dmm_config_default(cfg->dt);
    c.integrator = cfg->integrator;
    c.theta = cfg->theta;
    c.beta = cfg->beta;
    c.gamma = cfg->gamma;
    c.velocity_dependence = cfg->velocity_dependence;
    c.iterations = cfg->iterations;
    st = dmm_init(&t->core, model, &c, mem, mem_len, piv, piv_len);
    t->out.ticks = 0u;
    if (st == DMM_OK) {
        dmm_tick_publish(t);
    }
    return st;
}

dmm_status dmm_tick_step(dmm_tick *t, float activation)
{
    dmm_status st;
    if (t == 0) {
        return DMM_ERR_ARGUMENT;
    }
    st = dmm_step(&t->core, activation);
    if (st != DMM_ERR_ARGUMENT) {
        t->out.ticks++;
        dmm_tick_publish(t);
    }
    return st;
}

const dmm_tick_output_t *dmm_tick_output(const dmm_tick *t)
{
    return &t->out;
}
