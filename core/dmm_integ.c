/*
 * dmm_integ.c - the integrators of SPEC.md section 6: their coefficients,
 * the history terms of a step, the driven DOFs (section 6a), the Newton
 * start and the update of the state at t + dt.
 */
#include "dmm_integ.h"

#include "dmm_math.h"

/* v_s = c_v du + kv_v v + kv_a a and a_s likewise (SPEC.md s. 6). */
dmm_integ_coef dmm_integ_coefs(const dmm_settings *c)
{
    dmm_integ_coef k;
    float dt = c->dt;
    k.h = dt;
    k.w = 1.0f;
    k.c_v = k.kv_v = k.kv_a = 0.0f;
    k.c_a = k.ka_v = k.ka_a = 0.0f;
    if (c->integrator == (uint8_t)DMM_WILSON) {
        float h = c->theta * dt;
        k.h = h;
        k.w = c->theta;
        k.c_a = 6.0f / (h * h);
        k.ka_v = -6.0f / h;
        k.ka_a = -2.0f;
        k.c_v = 3.0f / h;
        k.kv_v = -2.0f;
        k.kv_a = -0.5f * h;
    } else if (c->integrator == (uint8_t)DMM_NEWMARK) {
        float b = c->beta;
        float g = c->gamma;
        k.c_a = 1.0f / (b * dt * dt);
        k.ka_v = -1.0f / (b * dt);
        k.ka_a = -(0.5f / b - 1.0f);
        k.c_v = g / (b * dt);
        k.kv_v = 1.0f - g / b;
        k.kv_a = dt * (1.0f - 0.5f * g / b);
    } else if (c->integrator == (uint8_t)DMM_VELOCITY) {
        k.c_v = 1.0f / dt;
    } else if (c->integrator == (uint8_t)DMM_BDF2) {
        /* v = (3u - 4u_t + u_p) / (2 dt), a = (3v - 4v_t + v_p) / (2 dt):
           the history terms come from the last two states (hv, ha are set
           by dmm_integ_history_bdf2) */
        k.c_v = 1.5f / dt;
        k.c_a = 2.25f / (dt * dt);
    }
    return k;
}

/* The coefficients of a BDF2 step: backward Euler (v = du / dt,
 * a = (v - v_t) / dt) on the first step after init or reset, when there
 * is no state before the committed one. */
static dmm_integ_coef dmm_integ_coefs_step(const dmm_instance *s)
{
    dmm_integ_coef k = s->ic;
    if (s->cfg.integrator == (uint8_t)DMM_BDF2) {
        float dt = s->cfg.dt;
        int first = s->info.steps == 0u;
        k.c_v = first ? 1.0f / dt : 1.5f / dt;
        k.c_a = first ? 1.0f / (dt * dt) : 2.25f / (dt * dt);
    }
    return k;
}

/* BDF2's history terms: hv = (u_p - u) / (2 dt) and
 * ha = (3 hv + v_p - 4 v) / (2 dt); on its backward-Euler first step
 * hv = 0 and ha = -v / dt. */
static void dmm_integ_history_bdf2(dmm_instance *s)
{
    const uint16_t *free_dof = s->free_dof;
    const float *u = s->u, *v = s->v, *up = s->up, *vp = s->vp;
    float *hv = s->hv, *ha = s->ha;
    const float dt = s->cfg.dt;
    const float inv2 = 0.5f / dt;
    uint32_t i, n = s->n_free;
    if (s->info.steps == 0u) {
        for (i = 0; i < n; i++) {
            uint32_t d = free_dof[i];
            hv[i] = 0.0f;
            ha[i] = -v[d] / dt;
        }
        return;
    }
    for (i = 0; i < n; i++) { /* the case of every step but the first */
        uint32_t d = free_dof[i];
        float h = (up[d] - u[d]) * inv2;
        hv[i] = h;
        ha[i] = (3.0f * h + vp[d] - 4.0f * v[d]) * inv2;
    }
}

/* The history terms of every free DOF (locals first: a store through one
 * float pointer could otherwise alias every other one). */
static void dmm_integ_history(dmm_instance *s)
{
    const uint16_t *free_dof = s->free_dof;
    const float *v = s->v, *a = s->a;
    float *hv = s->hv, *ha = s->ha;
    const dmm_integ_coef c = s->ic;
    uint32_t i, n = s->n_free;
    for (i = 0; i < n; i++) {
        uint32_t d = free_dof[i];
        hv[i] = c.kv_v * v[d] + c.kv_a * a[d];
        ha[i] = c.ka_v * v[d] + c.ka_a * a[d];
    }
}

float dmm_integ_drive(const dmm_instance *s, const float *drive_next, uint32_t k)
{
    float d0 = s->drive[k];
    return s->drive_frac >= 1.0f ? drive_next[k] : d0 + s->drive_frac * (drive_next[k] - d0);
}

/* A driven DOF moves linearly within the step (SPEC.md s. 6a): at the
 * solve point u = u_d(t) + h s, v = s, a = 0, s its slope over the step
 * to the drive the step applies (dmm_integ_drive). */
static void dmm_integ_driven(dmm_instance *s, const float *drive_next)
{
    const dmm_model *m = s->model;
    uint32_t k;
    for (k = 0; k < m->n_driven; k++) {
        uint32_t d = m->driven[k];
        float next = dmm_integ_drive(s, drive_next, k);
        float slope = (next - s->drive[k]) / s->cfg.dt;
        /* at t + dt (every integrator but Wilson) exactly the input, so
           that the solve point is the committed state to the bit */
        s->us[d] = dmm_integ_commits_solve(s) ? next : s->drive[k] + s->ic.h * slope;
        s->dus[d] = s->us[d] - s->u[d];
        s->vs[d] = slope;
    }
}

/* Where Newton starts: the multipliers of the last step, and the
 * displacement extrapolated from the committed state at its velocity,
 * du = h v (at most max_step), so that the solve point's velocity starts
 * near v (v - h a / 2 for Wilson, v for Newmark) and not at the reversed
 * -2 v that du = 0 gives the Wilson formula: at 1 kHz the force-velocity
 * law then sends Newton far off.  (Extrapolating with the acceleration as
 * well overshoots at coarse steps, where Wilson's accelerations ring.)
 * Static steps start from the last state, and so does the retry of a
 * refused step: the velocity of a committed state that did not converge
 * can point where the extrapolation collapses a panel before the first
 * iteration, and as a refused step leaves the state as it was, every
 * retry then started there and was refused the same way (a Hill muscle
 * at NBB under a length at random every tick: refused from tick 26 to
 * the end, tools/bench/hostile.sh).  The committed state itself is one
 * that evaluated. */
static void dmm_integ_predict(dmm_instance *s)
{
    const uint16_t *free_dof = s->free_dof;
    const float *v = s->v, *u = s->u, *lambda = s->lambda;
    float *dus = s->dus, *us = s->us, *lams = s->lams;
    int still = s->cfg.integrator == (uint8_t)DMM_STATIC || s->info.refused_run != 0u;
    float hv = still ? 0.0f : s->ic.h;
    float big = 0.0f;
    uint32_t k, n = s->n_free;
    for (k = 0; k < n; k++) {
        big = dmm_maxf(big, dmm_absf(hv * v[free_dof[k]]));
    }
    if (big > s->max_step) {
        hv *= s->max_step / big; /* the step limit applies to it too */
    }
    for (k = 0; k < n; k++) {
        uint32_t d = free_dof[k];
        float du = hv * v[d];
        dus[d] = du;
        us[d] = u[d] + du;
    }
    for (k = 0; k < s->model->n_panels; k++) {
        lams[k] = lambda[k];
    }
}

float dmm_integ_prepare(dmm_instance *s, float act_next, const float *drive_next)
{
    if (s->cfg.integrator == (uint8_t)DMM_BDF2) {
        s->ic = dmm_integ_coefs_step(s);
        dmm_integ_history_bdf2(s);
    } else {
        dmm_integ_history(s);
    }
    dmm_integ_driven(s, drive_next != 0 ? drive_next : s->drive);
    dmm_integ_predict(s);
    if (s->cfg.integrator == (uint8_t)DMM_WILSON) {
        return s->activation + s->ic.w * (act_next - s->activation);
    }
    return act_next;
}

/* The free DOFs' state at t + dt from the solve point (SPEC.md s. 6). */
static void dmm_integ_finish_free(dmm_instance *s)
{
    const dmm_settings *c = &s->cfg;
    float dt = c->dt;
    uint32_t i;
    for (i = 0; i < s->n_free; i++) {
        uint32_t d = s->free_dof[i];
        float du = s->dus[d];
        float acc = dmm_integ_accel(&s->ic, du, s->ha[i]);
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
        } else if (c->integrator == (uint8_t)DMM_VELOCITY) {
            s->an[d] = 0.0f;
            s->un[d] = s->us[d];
            s->vn[d] = du / dt;
        } else {
            /* BDF2's velocity is the solve point's own (dmm_integ_coefs),
               static's 0 too: the solve point is committed as it is, to
               the bit */
            s->an[d] = c->integrator == (uint8_t)DMM_BDF2 ? acc : 0.0f;
            s->un[d] = s->us[d];
            s->vn[d] = s->vs[d];
        }
    }
}

int dmm_integ_commits_solve(const dmm_instance *s)
{
    return s->cfg.integrator == (uint8_t)DMM_BDF2 ||
           s->cfg.integrator == (uint8_t)DMM_STATIC;
}

void dmm_integ_finish(dmm_instance *s, const float *drive_next)
{
    const dmm_model *m = s->model;
    const float *next = drive_next != 0 ? drive_next : s->drive;
    uint32_t k;
    dmm_integ_finish_free(s);
    for (k = 0; k < m->n_driven; k++) {
        uint32_t d = m->driven[k];
        s->un[d] = dmm_integ_drive(s, next, k);
        s->vn[d] = s->vs[d];
        s->an[d] = 0.0f;
    }
}
