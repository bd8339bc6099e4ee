/*
 * dmm_cli_check.c - `dmm check`: validate a model and say what it is.
 */
#include <stdio.h>

#include "dmm_cli.h"

static dmm_input dmm_check_in;

static double dmm_check_pct(unsigned used, unsigned cap)
{
    return 100.0 * used / cap;
}

static void dmm_check_counts(const dmm_input *in)
{
    const dmm_model *m = &in->model;
    unsigned type[4] = {0, 0, 0, 0}, free_dofs = 0, k;
    for (k = 0; k < m->n_bars; k++) {
        type[m->bar[k].type]++;
    }
    for (k = 0; k < 2u * m->n_nodes; k++) {
        free_dofs += m->unk[k] >= 0;
    }
    printf("model       %s\n", in->dir);
    printf("files       %s, %s, %s%s%s%s%s%s%s\n", in->nodes_path, in->connect_path,
           in->support_path, in->force_path[0] ? ", " : "", in->force_path,
           in->panel_path[0] ? ", " : "", in->panel_path, in->params_path[0] ? ", " : "",
           in->params_path);
    printf("nodes       %u\n", (unsigned)m->n_nodes);
    printf("bars        %u: %u fibre, %u tendon sheath, %u tendon\n",
           (unsigned)m->n_bars, type[1], type[2], type[3]);
    printf("panels      %u\n", (unsigned)m->n_panels);
    printf("free DOFs   %u of %u\n", free_dofs, 2u * m->n_nodes);
    printf("unknowns    %u (%u displacements + %u multipliers), Jacobian %s %ux%u, "
           "half-bandwidth %u\n",
           (unsigned)m->n_unknowns, free_dofs, (unsigned)m->n_panels,
           m->jac_kind == (uint8_t)DMM_JAC_BAND ? "band" : "dense",
           (unsigned)m->n_unknowns, (unsigned)m->n_unknowns, (unsigned)m->band);
}

/* The loads of FORCE.DAT: how many act and their sum, and any on a fixed
 * DOF, which its support carries (the residual has rows for free DOFs
 * only), so that a load put on a support by mistake does not pass
 * unnoticed. */
static void dmm_check_loads(const dmm_model *m)
{
    unsigned k, applied = 0u, held = 0u;
    double sum[2] = {0.0, 0.0};
    for (k = 0; k < m->n_loads; k++) {
        const dmm_load *l = &m->load[k];
        if (l->magnitude != 0.0f) {
            if (m->unk[l->dof] >= 0) {
                applied++;
                sum[l->dof & 1u] += (double)l->magnitude;
            } else {
                held++;
            }
        }
    }
    printf("loads       %u on free DOFs (sum x %g N, y %g N)", applied, sum[0], sum[1]);
    if (held > 0u) {
        printf("; %u on fixed DOFs, carried by their supports, not applied:", held);
        for (k = 0; k < m->n_loads; k++) {
            const dmm_load *l = &m->load[k];
            if (l->magnitude != 0.0f && m->unk[l->dof] < 0) {
                printf(" node %u %c %g N", l->dof / 2u + 1u, (l->dof & 1u) ? 'y' : 'x',
                       (double)l->magnitude);
            }
        }
    }
    printf("\n");
}

static void dmm_check_geometry(const dmm_input *in, const dmm_instance *s)
{
    const dmm_model *m = &in->model;
    unsigned k;
    printf("node masses (t):");
    for (k = 0; k < m->n_nodes; k++) {
        printf(" %u:%.4g", k + 1u, (double)m->mass[k]);
    }
    printf("\npanel volumes V0 (mm^3):");
    for (k = 0; k < m->n_panels; k++) {
        printf(" %u:%.6g", k + 1u, (double)m->panel[k].vol0);
    }
    printf("\npennation angles (deg):");
    for (k = 0; k < m->n_panels; k++) {
        printf(" %u:%.4f", k + 1u, (double)s->out.panel_alpha[k]);
    }
    printf("\nmuscle      origin node %u, insertion node %u, L_m0 = %g mm, "
           "lambda0 = %g (optimum muscle length %g mm)\n",
           (unsigned)m->origin + 1u, (unsigned)m->insertion + 1u,
           (double)m->muscle_len0, (double)m->lambda0,
           (double)(m->muscle_len0 < 0.0f ? -m->muscle_len0 : m->muscle_len0) /
               (double)m->lambda0);
}

static void dmm_check_run(const dmm_input *in, const dmm_instance *s)
{
    const dmm_params *p = &in->p;
    printf("run         %s", dmm_integrator_name(p->cfg.integrator));
    if (p->cfg.integrator == (uint8_t)DMM_WILSON) {
        printf(" theta %g", (double)p->cfg.theta);
    } else if (p->cfg.integrator == (uint8_t)DMM_NEWMARK) {
        printf(" beta %g gamma %g", (double)p->cfg.beta, (double)p->cfg.gamma);
    }
    printf(", velocity dependence %s, force-length %s\n",
           s->use_fv ? "on" : "off",
           in->model.force_length == (uint8_t)DMM_FL_PIECEWISE ? "piecewise" : "parabola");
    printf("time        %g to %g s, dt %g s, %u steps; ", (double)p->sched.start_time,
           (double)p->sched.duration, (double)p->sched.dt, (unsigned)p->steps);
    if (p->sched.table_len > 0u) {
        printf("activation from %s (%u samples)\n", p->activation_file,
               (unsigned)p->sched.table_len);
    } else {
        printf("activation ramp to %g over %g s\n", (double)p->sched.activation,
               (double)p->sched.ramp_time);
    }
    if (p->cfg.iterations != 0u) {
        printf("newton      %u iterations per step (fixed)\n", (unsigned)p->cfg.iterations);
    } else {
        printf("newton      to convergence: max |R| <= %.3g N, max |V/V0-1| <= %.3g, "
               "at most 100 iterations\n",
               (double)s->tol_r, (double)s->tol_g);
    }
}

static void dmm_check_capacity(const dmm_model *m)
{
    printf("capacity    nodes %u/%d (%.1f%%), bars %u/%d (%.1f%%), panels %u/%d "
           "(%.1f%%), unknowns %u/%d (%.1f%%)\n",
           (unsigned)m->n_nodes, DMM_MAX_NODES,
           dmm_check_pct(m->n_nodes, DMM_MAX_NODES), (unsigned)m->n_bars,
           DMM_MAX_BARS, dmm_check_pct(m->n_bars, DMM_MAX_BARS),
           (unsigned)m->n_panels, DMM_MAX_PANELS,
           dmm_check_pct(m->n_panels, DMM_MAX_PANELS), (unsigned)m->n_unknowns,
           DMM_MAX_UNKNOWNS, dmm_check_pct(m->n_unknowns, DMM_MAX_UNKNOWNS));
    printf("memory      %u floats of state, %u of scratch, %u index entries\n",
           (unsigned)dmm_state_len(m), (unsigned)dmm_work_len(m),
           (unsigned)dmm_index_len(m));
}

int dmm_cli_check(int argc, char **argv)
{
    dmm_input *in = &dmm_check_in;
    char *rest[64];
    int n_rest = 0, rc;
    dmm_instance s;
    if (argc > 64) {
        fprintf(stderr, "dmm check: too many arguments\n");
        return DMM_EXIT_INPUT;
    }
    rc = dmm_cli_load(argc, argv, "check", in, rest, &n_rest);
    if (rc == DMM_EXIT_OK && n_rest > 0) {
        fprintf(stderr, "dmm check: unknown option '%s'\n", rest[0]);
        rc = DMM_EXIT_INPUT;
    }
    if (rc == DMM_EXIT_OK) {
        rc = dmm_cli_instance(in, &s);
    }
    if (rc == DMM_EXIT_OK) {
        rc = dmm_cli_probe(in, &s);
    }
    if (rc != DMM_EXIT_OK) {
        return rc;
    }
    dmm_check_counts(in);
    dmm_check_loads(&in->model);
    dmm_check_geometry(in, &s);
    dmm_check_run(in, &s);
    dmm_check_capacity(&in->model);
    printf("first step  Jacobian regular: not a mechanism\nok\n");
    return DMM_EXIT_OK;
}
