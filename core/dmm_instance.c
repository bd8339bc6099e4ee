/*
 * dmm_instance.c - an instance's settings, the sizes of its storage, how
 * that storage is carved, and init/reset.
 */
#include "dmm.h"

#include "dmm_assemble.h"
#include "dmm_inputs.h"
#include "dmm_integ.h"
#include "dmm_law.h"
#include "dmm_lu.h"
#include "dmm_math.h"
#include "dmm_outputs.h"
#include "dmm_step.h"

#define DMM_DEFAULT_STEP 0.1f /* times the mean bar length */
#define DMM_DEFAULT_TOL_R 1.0e-5f /* times the model's force scale */
#define DMM_DEFAULT_TOL_G 2.0e-6f

dmm_settings dmm_settings_default(float dt)
{
    dmm_settings c;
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
    c.max_step = 0.0f;
    c.schedule = 0u;
    return c;
}

/* A schedule the fixed count can run (dmm.h, DMM_ITER_*): no kind 3, exact
 * Newton first, and after each exact-Newton iteration either chords or at
 * most DMM_BROYDEN_MAX Broyden iterations, not both. */
static int dmm_schedule_valid(uint32_t sc)
{
    uint32_t k, chords = 0u, updates = 0u;
    if (DMM_SCHEDULE_KIND(sc, 0u) != DMM_ITER_NEWTON) {
        return 0;
    }
    for (k = 0; k < DMM_SCHEDULE_LEN; k++) {
        uint32_t kind = DMM_SCHEDULE_KIND(sc, k);
        if (kind == DMM_ITER_NEWTON) {
            chords = updates = 0u;
        } else if (kind == DMM_ITER_CHORD) {
            chords++;
        } else if (kind == DMM_ITER_BROYDEN) {
            updates++;
        } else {
            return 0;
        }
        if ((chords != 0u && updates != 0u) || updates > DMM_BROYDEN_MAX) {
            return 0;
        }
    }
    return 1;
}

/* lo <= x <= hi, false for NaN. */
static int dmm_within(float x, float lo, float hi)
{
    return x >= lo && x <= hi;
}

/* Every field within the documented bounds (DMM_DT_MIN ... in dmm.h). */
static int dmm_settings_valid(const dmm_settings *c)
{
    return dmm_within(c->dt, DMM_DT_MIN, DMM_DT_MAX) &&
           dmm_within(c->theta, 1.0f, DMM_THETA_MAX) && c->beta > 0.0f &&
           c->beta <= DMM_NEWMARK_MAX && dmm_within(c->gamma, 0.0f, DMM_NEWMARK_MAX) &&
           c->integrator <= (uint8_t)DMM_BDF2 && c->velocity_dependence <= 1u &&
           c->iterations <= DMM_ITERATIONS_MAX &&
           c->max_iterations <= DMM_MAX_ITERATIONS_MAX &&
           dmm_within(c->tol_residual, 0.0f, DMM_TOL_RESIDUAL_MAX) &&
           dmm_within(c->tol_constraint, 0.0f, DMM_TOL_CONSTRAINT_MAX) &&
           dmm_within(c->max_step, 0.0f, DMM_MAX_STEP_MAX) &&
           dmm_schedule_valid(c->schedule);
}

/* State: u, v, a, their candidates un, vn, an, the states before up, vp
 * (BDF2), the solve-point iterate dus, us, vs and loads fs (2 per node
 * each: the iterate is not needed between steps, but its fixed DOFs'
 * zeros are, and a shared scratch would not keep them), the free DOFs'
 * masses (a per-model constant, in the free DOFs' order), lambda and lams,
 * the driven displacements and loads at t, two output banks. */
uint32_t dmm_state_len(const dmm_model *m)
{
    if (m == 0) {
        return 0u;
    }
    return 26u * (uint32_t)m->n_nodes + 2u * (uint32_t)m->n_panels +
           (uint32_t)m->n_driven + (uint32_t)m->n_loads + 2u * dmm_outputs_len(m);
}

/* Scratch: the history terms hv, ha (2 per node each), rhs, dz, the
 * inverse pivots, the Broyden updates (the last direction and DMM_BROYDEN_MAX pairs), the
 * Jacobian, the constraints' share of the reactions, the fibres' f_V
 * linearisation points (3 per bar); everything in it is
 * written in a step before it is read. */
#define DMM_BRO_LEN (2u * DMM_BROYDEN_MAX + 1u) /* per unknown */
uint32_t dmm_work_len(const dmm_model *m)
{
    if (m == 0) {
        return 0u;
    }
    return 4u * (uint32_t)m->n_nodes + (3u + DMM_BRO_LEN) * (uint32_t)m->n_unknowns +
           m->jac_len + (uint32_t)m->n_driven + 3u * (uint32_t)m->n_bars;
}

/* Index: pivots, the free DOFs and their unknowns (at most n_unknowns
 * each), the LU's reach. */
uint32_t dmm_index_len(const dmm_model *m)
{
    return m == 0 ? 0u : 6u * (uint32_t)m->n_unknowns;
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

/* The constants of the settings and the model. */
void dmm_instance_constants(dmm_instance *s)
{
    const dmm_settings *c = &s->cfg;
    dmm_lu_shape sh = dmm_asm_model_shape(s->model, 0);
    s->ic = dmm_integ_coefs(c);
    s->laws = 0u;
    s->fv_mode = (uint8_t)DMM_FVP_OFF;
    s->fv_ratio = 1.0f;
    if (c->velocity_dependence != 0u && c->integrator != (uint8_t)DMM_STATIC) {
        s->laws |= (uint8_t)DMM_LAWS_FV;
    }
    if (c->iterations != 0u) {
        /* a fixed schedule: the kinks' slopes (dmm_law.h) and the
           force-velocity projection (dmm_bar.h) */
        s->laws |= (uint8_t)(DMM_LAWS_KINKS | DMM_LAWS_PROJECT);
        if (c->dt <= DMM_FV_PREDICT_MAX_DT) {
            s->laws |= (uint8_t)DMM_LAWS_PREDICT;
        }
    }
    s->tol_r = c->tol_residual > 0.0f ? c->tol_residual
                                      : DMM_DEFAULT_TOL_R * s->model->force_scale;
    s->tol_g = c->tol_constraint > 0.0f ? c->tol_constraint : DMM_DEFAULT_TOL_G;
    s->max_step = c->max_step > 0.0f ? c->max_step
                                     : DMM_DEFAULT_STEP * dmm_mean_bar_length(s->model);
    s->step_limit = s->max_step;
    s->first_move = s->max_step;
    s->drive_frac = 1.0f;
    s->jac_row = sh.stride; /* the LU's layout, for the assembly's rows */
    s->jac_off = sh.offset;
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

static void dmm_carve_state(dmm_instance *s, float *cur)
{
    const dmm_model *m = s->model;
    uint32_t nd = 2u * m->n_nodes;
    s->u = dmm_take(&cur, nd);
    s->v = dmm_take(&cur, nd);
    s->a = dmm_take(&cur, nd);
    s->un = dmm_take(&cur, nd);
    s->vn = dmm_take(&cur, nd);
    s->an = dmm_take(&cur, nd);
    s->up = dmm_take(&cur, nd);
    s->vp = dmm_take(&cur, nd);
    s->fs = dmm_take(&cur, nd);
    s->dus = dmm_take(&cur, nd);
    s->us = dmm_take(&cur, nd);
    s->vs = dmm_take(&cur, nd);
    s->fmass = dmm_take(&cur, nd);
    s->lambda = dmm_take(&cur, m->n_panels);
    s->lams = dmm_take(&cur, m->n_panels);
    s->drive = dmm_take(&cur, m->n_driven);
    s->load = dmm_take(&cur, m->n_loads);
    dmm_outputs_carve(&s->out, &cur, m);
    dmm_outputs_carve(&s->next, &cur, m);
}

static void dmm_carve_work(dmm_instance *s, float *cur)
{
    const dmm_model *m = s->model;
    uint32_t nd = 2u * m->n_nodes;
    s->hv = dmm_take(&cur, nd);
    s->ha = dmm_take(&cur, nd);
    s->rhs = dmm_take(&cur, m->n_unknowns);
    s->dz = dmm_take(&cur, m->n_unknowns);
    s->bro = dmm_take(&cur, DMM_BRO_LEN * m->n_unknowns);
    s->inv_diag = dmm_take(&cur, m->n_unknowns);
    s->jac = dmm_take(&cur, m->jac_len);
    s->rc = dmm_take(&cur, m->n_driven);
    s->fv_point = dmm_take(&cur, 3u * m->n_bars);
}

static void dmm_carve_index(dmm_instance *s, uint16_t *index)
{
    const dmm_model *m = s->model;
    uint32_t k;
    s->piv = index;
    dmm_carve_free(s, index + m->n_unknowns);
    s->free_unk = index + 2u * m->n_unknowns;
    for (k = 0; k < s->n_free; k++) {
        s->free_unk[k] = (uint16_t)m->unk[s->free_dof[k]];
        s->fmass[k] = m->mass[s->free_dof[k] >> 1];
    }
    s->reach = index + 3u * m->n_unknowns;
    dmm_asm_profile(m, s->reach);
    dmm_lu_reach(s->reach, m->n_unknowns,
                 m->jac_kind == (uint8_t)DMM_JAC_BAND ? m->band : m->n_unknowns - 1u);
}

static int dmm_storage_fits(const dmm_storage *mem, const dmm_model *m)
{
    return mem->state != 0 && mem->work != 0 && mem->index != 0 &&
           mem->state_len >= dmm_state_len(m) && mem->work_len >= dmm_work_len(m) &&
           mem->index_len >= dmm_index_len(m);
}

static void dmm_zero(float *x, uint32_t n)
{
    uint32_t k;
    for (k = 0; k < n; k++) {
        x[k] = 0.0f;
    }
}

/* Every DOF at rest; the iterate too, for the fixed DOFs, which no step
 * writes (their displacement and velocity stay 0). */
static void dmm_instance_rest(dmm_instance *s)
{
    const dmm_model *m = s->model;
    uint32_t nd = 2u * m->n_nodes, k;
    dmm_zero(s->u, nd);
    dmm_zero(s->v, nd);
    dmm_zero(s->a, nd);
    dmm_zero(s->un, nd);
    dmm_zero(s->vn, nd);
    dmm_zero(s->an, nd);
    dmm_zero(s->up, nd);
    dmm_zero(s->vp, nd);
    dmm_zero(s->fs, nd);
    dmm_zero(s->dus, nd);
    dmm_zero(s->us, nd);
    dmm_zero(s->vs, nd);
    dmm_zero(s->lambda, m->n_panels);
    dmm_zero(s->lams, m->n_panels);
    dmm_zero(s->drive, m->n_driven);
    s->drive_frac = 1.0f;
    for (k = 0; k < m->n_loads; k++) {
        s->load[k] = m->load[k].magnitude;
    }
}

static void dmm_info_clear(dmm_step_info *i)
{
    i->outcome = (uint8_t)DMM_CONVERGED;
    i->iterations = 0u;
    i->failed_unknown = -1;
    i->residual = 0.0f;
    i->start_residual = 0.0f;
    i->constraint = 0.0f;
    i->steps = 0u;
    i->failed_steps = 0u;
    i->refused_run = 0u;
    i->drive_lag = 0.0f;
}

dmm_status dmm_reset(dmm_instance *s, float activation)
{
    dmm_inputs in = {activation, 0, 0};
    return dmm_reset_inputs(s, &in);
}

/* The inputs at t = 0 into the state. */
static void dmm_instance_inputs(dmm_instance *s, const dmm_inputs *in)
{
    const dmm_model *m = s->model;
    uint32_t k;
    for (k = 0; in->drive != 0 && k < m->n_driven; k++) {
        s->drive[k] = in->drive[k];
        s->u[m->driven[k]] = s->un[m->driven[k]] = in->drive[k];
    }
    for (k = 0; in->load != 0 && k < m->n_loads; k++) {
        s->load[k] = in->load[k];
    }
}

dmm_status dmm_reset_inputs(dmm_instance *s, const dmm_inputs *in)
{
    dmm_outputs t;
    float activation;
    if (s == 0 || s->model == 0 || !dmm_inputs_valid(s->model, in)) {
        return DMM_ERR_ARGUMENT;
    }
    activation = in->excitation;
    dmm_instance_rest(s);
    dmm_instance_inputs(s, in);
    s->t = 0.0f;
    dmm_info_clear(&s->info);
    if (dmm_outputs_eval(s, activation) != DMM_CONVERGED) {
        return DMM_ERR_MODEL;
    }
    t = s->out;
    s->out = s->next;
    s->next = t;
    s->activation = activation;
    s->excitation = activation;
    s->relaxed = 1u;
    return DMM_OK;
}

dmm_status dmm_init(dmm_instance *s, const dmm_model *model,
                    const dmm_settings *cfg, const dmm_storage *mem)
{
    if (s == 0 || model == 0 || cfg == 0 || mem == 0) {
        return DMM_ERR_ARGUMENT;
    }
    if (!dmm_settings_valid(cfg)) {
        return DMM_ERR_ARGUMENT;
    }
    if (dmm_model_check(model) != DMM_OK) {
        return DMM_ERR_MODEL;
    }
    if (!dmm_storage_fits(mem, model)) {
        return DMM_ERR_MEMORY;
    }
    s->model = model;
    s->cfg = *cfg;
    dmm_instance_constants(s);
    dmm_carve_state(s, mem->state);
    dmm_carve_work(s, mem->work);
    dmm_carve_index(s, mem->index);
    return dmm_reset(s, 0.0f);
}
