/*
 * dmm_inputs.c - the inputs of a step (SPEC.md section 6a).
 */
#include "dmm_inputs.h"

#include "dmm_math.h"

static int dmm_inputs_bounded(const float *x, uint32_t n, float big)
{
    uint32_t k;
    for (k = 0; x != 0 && k < n; k++) {
        if (!(dmm_absf(x[k]) <= big)) { /* false for NaN */
            return 0;
        }
    }
    return 1;
}

int dmm_inputs_valid(const dmm_model *m, const dmm_inputs *in)
{
    return in != 0 && in->excitation >= 0.0f && in->excitation <= 1.0f &&
           dmm_inputs_bounded(in->drive, m->n_driven, DMM_INPUTS_MAX_DRIVE) &&
           dmm_inputs_bounded(in->load, m->n_loads, DMM_INPUTS_MAX_LOAD);
}

float dmm_inputs_activation(const dmm_instance *s, float e_next)
{
    const dmm_model *m = s->model;
    float a = s->activation, f, tau;
    if (m->act_dynamics != (uint8_t)DMM_ACT_FIRST_ORDER) {
        return e_next;
    }
    f = 0.5f + 1.5f * a;
    tau = e_next > a ? m->tau_act * f : m->tau_deact / f;
    return e_next + (a - e_next) * dmm_expf(-s->cfg.dt / tau);
}

void dmm_inputs_loads(dmm_instance *s, const float *load_next)
{
    const dmm_model *m = s->model;
    const float w = s->ic.w;
    uint32_t k;
    for (k = 0; k < m->n_loads; k++) {
        s->fs[m->load[k].dof] = 0.0f;
    }
    for (k = 0; k < m->n_loads; k++) {
        float x0 = s->load[k];
        float x1 = load_next != 0 ? load_next[k] : x0;
        s->fs[m->load[k].dof] += x0 + w * (x1 - x0);
    }
}
