/*
 * dmm_outputs.c - the outputs at a state (SPEC.md section 8), and those of
 * the muscle at rest.
 */
#include "dmm_outputs.h"

#include "dmm_assemble.h"
#include "dmm_bar.h"
#include "dmm_math.h"
#include "dmm_panel.h"

void dmm_outputs_carve(dmm_outputs *o, float **cur, const dmm_model *m)
{
    o->muscle_force = 0.0f;
    o->muscle_length = 1.0f;
    o->bar_force = dmm_take(cur, m->n_bars);
    o->bar_length = dmm_take(cur, m->n_bars);
    o->bar_rate = dmm_take(cur, m->n_bars);
    o->panel_alpha = dmm_take(cur, m->n_panels);
    o->panel_volume = dmm_take(cur, m->n_panels);
}


uint32_t dmm_outputs_len(const dmm_model *m)
{
    return 3u * (uint32_t)m->n_bars + 2u * (uint32_t)m->n_panels;
}

/* The pinnation angle (degrees) of a panel's mean sine. */
static float dmm_outputs_angle(float sine)
{
    return DMM_DEG_PER_RAD * dmm_asinf(sine);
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
        dmm_panel_gather(p->node, m->x0, s->un, x);
        bad = dmm_panel_eval_into(x, &g, 0.0f, 0);
        if (bad != 0) {
            return dmm_asm_fault(bad);
        }
        o->panel_volume[k] = g.vol / p->vol0;
        o->panel_alpha[k] = dmm_outputs_angle(g.sine);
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
dmm_outcome dmm_outputs_eval(dmm_instance *s, float act)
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

void dmm_outputs_rest(const dmm_model *m, dmm_outputs *o)
{
    uint32_t k;
    for (k = 0; k < m->n_bars; k++) {
        o->bar_force[k] = 0.0f;
        o->bar_length[k] = m->bar[k].len0;
        o->bar_rate[k] = 0.0f;
    }
    for (k = 0; k < m->n_panels; k++) {
        dmm_panel_geom g;
        float x[8];
        dmm_panel_gather(m->panel[k].node, m->x0, 0, x);
        (void)dmm_panel_eval_into(x, &g, 0.0f, 0); /* the reference: validated */
        o->panel_alpha[k] = dmm_outputs_angle(g.sine);
        o->panel_volume[k] = 1.0f;
    }
    o->muscle_force = 0.0f;
    o->muscle_length = 1.0f;
}
