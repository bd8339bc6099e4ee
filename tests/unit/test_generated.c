/*
 * test_generated.c - the generated tables (port/baremetal/models, made by
 * dmmgen) against the same model read from its files: the same numbers in
 * every table, and bit-identical results step by step.  For appendix B
 * (activation only) and for trap2_drive (tests/models/trap2-drive-bdf2-
 * toe, its insertion driven by a motion file, bdf2): the tick API given
 * the generated schedule's samples writes the CLI's CSV byte for byte and
 * reads, in its output view, the numbers of the model read from its files.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "appendix_b_model.h"
#include "dmm_cli.h"
#include "dmm_csv.h"
#include "dmm_reader.h"
#include "dmm_test.h"
#include "trap2_drive_model.h"

#define GEN_DRIVE_DIR "tests/models/trap2-drive-bdf2-toe"

static dmm_input gen_in;
static dmm_test_storage gen_store_a, gen_store_b;
static dmm_tick gen_tick;

static void gen_read_dir(const char *dir, const char *set)
{
    dmm_err e;
    const char *sets[1] = {set};
    int rc = dmm_read_model(dir, sets, set != NULL ? 1 : 0, &gen_in, &e);
    if (rc != 0) {
        print_error("%s\n", e.msg);
    }
    assert_int_equal(rc, 0);
}

static void gen_read(void)
{
    gen_read_dir("examples/appendix-b", NULL);
}

/* Every table of the generated model g is that of the model f read from
 * its files, to the bit. */
static void gen_assert_tables(const dmm_model *f, const dmm_model *g)
{
    uint32_t k;
    assert_int_equal(f->n_nodes, g->n_nodes);
    assert_int_equal(f->n_bars, g->n_bars);
    assert_int_equal(f->n_panels, g->n_panels);
    assert_int_equal(f->n_unknowns, g->n_unknowns);
    assert_int_equal(f->jac_len, g->jac_len);
    assert_ptr_equal(f->lu_small, g->lu_small);
    assert_true(f->muscle_len0 == g->muscle_len0 && f->lambda0 == g->lambda0 &&
                f->force_scale == g->force_scale);
    assert_memory_equal(f->x0, g->x0, 2u * f->n_nodes * sizeof(float));
    assert_memory_equal(f->unk, g->unk, 2u * f->n_nodes * sizeof(int16_t));
    assert_memory_equal(f->mass, g->mass, f->n_nodes * sizeof(float));
    assert_int_equal(f->n_loads, g->n_loads);
    assert_int_equal(f->n_driven, g->n_driven);
    assert_int_equal(f->tendon, g->tendon);
    assert_int_equal(f->act_dynamics, g->act_dynamics);
    assert_true(f->tau_act == g->tau_act && f->tau_deact == g->tau_deact);
    for (k = 0; k < f->n_loads; k++) {
        assert_true(f->load[k].dof == g->load[k].dof &&
                    f->load[k].magnitude == g->load[k].magnitude);
    }
    for (k = 0; k < f->n_driven; k++) {
        assert_int_equal(f->driven[k], g->driven[k]);
    }
    for (k = 0; k < f->n_bars; k++) {
        const dmm_bar *a = &f->bar[k], *b = &g->bar[k];
        assert_true(a->node[0] == b->node[0] && a->node[1] == b->node[1] &&
                    a->type == b->type && a->d0[0] == b->d0[0] && a->d0[1] == b->d0[1] &&
                    a->len0 == b->len0 && a->stiff == b->stiff &&
                    a->inv_lopt == b->inv_lopt && a->inv_vmax == b->inv_vmax &&
                    a->law == b->law && a->toe == b->toe);
        assert_memory_equal(a->unk, b->unk, sizeof a->unk);
    }
    for (k = 0; k < f->n_panels; k++) {
        const dmm_panel *a = &f->panel[k], *b = &g->panel[k];
        assert_true(a->vol0 == b->vol0 && a->orient == b->orient && a->lam == b->lam);
        assert_memory_equal(a->node, b->node, sizeof a->node);
        assert_memory_equal(a->unk, b->unk, sizeof a->unk);
    }
    assert_int_equal(dmm_model_check(g), DMM_OK);
    assert_true(dmm_tick_model_hash(f) == dmm_tick_model_hash(g));
}

static void test_tables_equal_the_files(void **state)
{
    (void)state;
    gen_read();
    gen_assert_tables(&gen_in.model, &appendix_b_model);
    /* the hash the generator wrote is the one the tick computes, on the
       model built from the files as on the tables */
    assert_true(dmm_tick_model_hash(&gen_in.model) == APPENDIX_B_MODEL_HASH);
}

static void test_schedule_and_config_equal_the_files(void **state)
{
    const dmm_params *p;
    (void)state;
    gen_read();
    p = &gen_in.p;
    assert_true(p->sched.dt == appendix_b_schedule.dt &&
                p->sched.duration == appendix_b_schedule.duration &&
                p->sched.start_time == appendix_b_schedule.start_time &&
                p->sched.ramp_time == appendix_b_schedule.ramp_time &&
                p->sched.activation == appendix_b_schedule.activation);
    assert_int_equal(p->steps, APPENDIX_B_STEPS);
    assert_true(p->cfg.dt == appendix_b_config.core.dt &&
                p->cfg.theta == appendix_b_config.core.theta);
    assert_int_equal(p->cfg.integrator, appendix_b_config.core.integrator);
}

/* Both models stepped with the generated fixed iteration count: every
 * output of every step must be the same bits. */
static void test_same_results_bit_for_bit(void **state)
{
    dmm_instance a, b;
    dmm_settings c;
    uint32_t k, i;
    (void)state;
    gen_read();
    c = gen_in.p.cfg;
    c.iterations = APPENDIX_B_ITERATIONS;
    dmm_test_init(&a, &gen_in.model, &c, &gen_store_a);
    dmm_test_init(&b, &appendix_b_model, &c, &gen_store_b);
    for (k = 1; k <= APPENDIX_B_STEPS; k++) {
        float act = dmm_run_activation(&appendix_b_schedule, k);
        assert_int_equal(dmm_step(&a, act), DMM_OK);
        assert_int_equal(dmm_step(&b, act), DMM_OK);
        assert_memory_equal(a.u, b.u, 2u * APPENDIX_B_N_NODES * sizeof(float));
        assert_memory_equal(a.v, b.v, 2u * APPENDIX_B_N_NODES * sizeof(float));
        assert_memory_equal(a.lambda, b.lambda, APPENDIX_B_N_PANELS * sizeof(float));
        assert_memory_equal(a.out.bar_force, b.out.bar_force, APPENDIX_B_N_BARS * sizeof(float));
        for (i = 0; i < APPENDIX_B_N_PANELS; i++) {
            assert_true(a.out.panel_alpha[i] == b.out.panel_alpha[i]);
            assert_true(a.out.panel_volume[i] == b.out.panel_volume[i]);
        }
        assert_true(a.out.muscle_force == b.out.muscle_force);
        assert_true(a.info.residual == b.info.residual);
    }
}

/* ------------------------------------------------ the driven model */

static void gen_read_drive(void)
{
    gen_read_dir(GEN_DRIVE_DIR, "iterations=6");
    assert_int_equal(gen_in.p.cfg.iterations, TRAP2_DRIVE_ITERATIONS);
}

static void gen_assert_series(const dmm_series *a, const dmm_series *b)
{
    assert_int_equal(a->len, b->len);
    assert_int_equal(a->cols, b->cols);
    if (a->len != 0u) {
        assert_memory_equal(a->t, b->t, a->len * sizeof(float));
        assert_memory_equal(a->v, b->v, a->cols * a->len * sizeof(float));
    }
}

static void test_drive_tables_equal_the_files(void **state)
{
    const dmm_schedule *f, *g = &trap2_drive_schedule;
    const dmm_settings *c = &trap2_drive_config.core;
    (void)state;
    gen_read_drive();
    gen_assert_tables(&gen_in.model, &trap2_drive_model);
    assert_true(dmm_tick_model_hash(&gen_in.model) == TRAP2_DRIVE_MODEL_HASH);
    assert_true(trap2_drive_config.model_hash == TRAP2_DRIVE_MODEL_HASH);
    assert_int_equal(TRAP2_DRIVE_N_DRIVEN, 1u);
    assert_int_equal(trap2_drive_model.driven[TRAP2_DRIVE_DRIVE_U7X], 2u * 6u + 0u);
    assert_int_equal(TRAP2_DRIVE_MTU_DRIVEN, 1);
    assert_true(TRAP2_DRIVE_MUSCLE_LEN0 == trap2_drive_model.muscle_len0);
    f = &gen_in.p.sched;
    assert_true(f->start_time == g->start_time && f->duration == g->duration &&
                f->dt == g->dt && f->activation == g->activation &&
                f->ramp_time == g->ramp_time && g->table_len == 0u);
    gen_assert_series(&f->motion, &g->motion);
    gen_assert_series(&f->loads, &g->loads);
    assert_int_equal(gen_in.p.steps, TRAP2_DRIVE_STEPS);
    assert_true(gen_in.p.cfg.dt == c->dt && gen_in.p.cfg.integrator == c->integrator &&
                c->integrator == (uint8_t)DMM_BDF2 && gen_in.p.cfg.theta == c->theta &&
                gen_in.p.cfg.velocity_dependence == c->velocity_dependence);
}

/* A CSV in memory, through the rows' sink. */
typedef struct {
    char *text;
    size_t len, cap;
} gen_buf;

static void gen_put(void *ctx, const char *text, size_t len)
{
    gen_buf *b = ctx;
    if (b->len + len > b->cap) {
        b->cap = 2u * (b->len + len);
        b->text = realloc(b->text, b->cap);
        assert_non_null(b->text);
    }
    memcpy(b->text + b->len, text, len);
    b->len += len;
}

/* `dmm run DIR --set iterations=N -o FILE`, read back into b. */
static void gen_cli_csv(const char *dir, const char *set, gen_buf *b)
{
    char path[] = "/tmp/dmm_test_generated_XXXXXX";
    char d[256], s[64], o[8], p[64], *argv[5];
    char chunk[4096];
    size_t n;
    FILE *f;
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    snprintf(d, sizeof d, "%s", dir);
    snprintf(s, sizeof s, "%s", set);
    snprintf(o, sizeof o, "-o");
    snprintf(p, sizeof p, "%s", path);
    argv[0] = d;
    argv[1] = "--set";
    argv[2] = s;
    argv[3] = o;
    argv[4] = p;
    assert_int_equal(dmm_cli_run(5, argv), DMM_EXIT_OK);
    f = fopen(path, "rb");
    assert_non_null(f);
    while ((n = fread(chunk, 1, sizeof chunk, f)) > 0) {
        gen_put(b, chunk, n);
    }
    fclose(f);
    remove(path);
}

/* The view of the tick is what the instance of the files' model holds. */
static void gen_assert_view(const dmm_tick *t, const dmm_instance *s)
{
    const dmm_tick_outputs *o = dmm_tick_output(t);
    const dmm_model *m = s->model;
    const dmm_outputs *r = &s->out;
    const float a[13] = {o->muscle_force, o->muscle_length, o->activation, o->excitation,
                         o->fibre_length, o->fibre_velocity, o->fibre_length_norm,
                         o->fibre_velocity_norm, o->tendon_force, o->tendon_length,
                         o->tendon_strain, o->committed_constraint, o->reaction[0]};
    const float b[13] = {r->muscle_force, r->muscle_length, s->activation, s->excitation,
                         r->fibre_length, r->fibre_velocity, r->fibre_length_norm,
                         r->fibre_velocity_norm, r->tendon_force, r->tendon_length,
                         r->tendon_strain, r->constraint, r->reaction[0]};
    assert_memory_equal(a, b, sizeof a);
    assert_memory_equal(o->bar_length_norm, r->bar_length_norm, m->n_bars * sizeof(float));
    assert_memory_equal(o->bar_rate_norm, r->bar_rate_norm, m->n_bars * sizeof(float));
    assert_memory_equal(o->bar_force, r->bar_force, m->n_bars * sizeof(float));
    assert_memory_equal(o->lambda, s->lambda, m->n_panels * sizeof(float));
}

/* The tick on the generated tables, given the generated schedule's
 * samples as the firmware gives them (port/baremetal/cm4/main.c), against
 * the CLI on the files: its CSV byte for byte, and step by step the
 * instance of the files' model that the CLI steps. */
static void test_drive_tick_gives_the_cli_csv(void **state)
{
    static float st[TRAP2_DRIVE_STATE_LEN], wk[TRAP2_DRIVE_WORK_LEN];
    static uint16_t ix[TRAP2_DRIVE_INDEX_LEN];
    const dmm_schedule *sc = &trap2_drive_schedule;
    dmm_storage mem = DMM_STORAGE(st, wk, ix);
    trap2_drive_inputs in = TRAP2_DRIVE_INPUTS_REST;
    gen_buf cli = {NULL, 0, 0}, tick = {NULL, 0, 0};
    dmm_instance ref;
    dmm_inputs x;
    dmm_csv w;
    uint32_t k;
    (void)state;
    gen_cli_csv(GEN_DRIVE_DIR, "iterations=6", &cli);
    gen_read_drive();
    dmm_test_init(&ref, &gen_in.model, &gen_in.p.cfg, &gen_store_a);
    assert_int_equal(dmm_tick_init(&gen_tick, &trap2_drive_model, &trap2_drive_config, &mem),
                     DMM_OK);
    x.excitation = dmm_run_activation(sc, 0u);
    x.drive = dmm_run_series(sc, &sc->motion, 0u, in.drive);
    x.load = dmm_run_series(sc, &sc->loads, 0u, in.load);
    assert_non_null(x.drive);
    assert_null(x.load);
    assert_int_equal(dmm_tick_reset_inputs(&gen_tick, &x), DMM_OK);
    assert_int_equal(dmm_reset_inputs(&ref, &x), DMM_OK);
    w.put = gen_put;
    w.ctx = &tick;
    w.sep = ',';
    w.time = "t";
    dmm_csv_header(&w, &trap2_drive_model);
    dmm_csv_row(&w, &gen_tick.core, dmm_run_time(sc, 0u));
    gen_assert_view(&gen_tick, &ref);
    for (k = 1u; k <= TRAP2_DRIVE_STEPS; k++) {
        x.excitation = dmm_run_activation(sc, k);
        x.drive = dmm_run_series(sc, &sc->motion, k, in.drive);
        x.load = dmm_run_series(sc, &sc->loads, k, in.load);
        assert_int_equal(dmm_tick_step_inputs(&gen_tick, &x), DMM_OK);
        assert_int_equal(dmm_step_inputs(&ref, &x), DMM_OK);
        gen_assert_view(&gen_tick, &ref);
        dmm_csv_row(&w, &gen_tick.core, dmm_run_time(sc, k));
    }
    /* the drive happened, and the driver's force is the muscle's */
    assert_true(in.drive[TRAP2_DRIVE_DRIVE_U7X] > 0.5f);
    assert_close(dmm_tick_output(&gen_tick)->reaction[0],
                 dmm_tick_output(&gen_tick)->muscle_force, 1e-3, 1e-5);
    assert_int_equal(dmm_tick_output(&gen_tick)->fault_history, 0u);
    assert_int_equal(tick.len, cli.len);
    assert_memory_equal(tick.text, cli.text, cli.len);
    free(cli.text);
    free(tick.text);
}

/* The same run through dmm_tick_step_mtu: the muscle-tendon length of
 * every step, L = L0 + u, gives the same drive and so the same bits. */
static void test_drive_through_the_mtu_length(void **state)
{
    static float st[TRAP2_DRIVE_STATE_LEN], wk[TRAP2_DRIVE_WORK_LEN];
    static uint16_t ix[TRAP2_DRIVE_INDEX_LEN];
    static dmm_test_storage ref_store;
    const dmm_schedule *sc = &trap2_drive_schedule;
    dmm_storage mem = DMM_STORAGE(st, wk, ix);
    dmm_instance ref;
    uint32_t k;
    (void)state;
    assert_int_equal(dmm_tick_init(&gen_tick, &trap2_drive_model, &trap2_drive_config, &mem),
                     DMM_OK);
    dmm_test_init(&ref, &trap2_drive_model, &trap2_drive_config.core, &ref_store);
    for (k = 1u; k <= TRAP2_DRIVE_STEPS; k++) {
        float u = dmm_run_series_at(&sc->motion, 0u, dmm_run_time(sc, k));
        float L = TRAP2_DRIVE_MUSCLE_LEN0 + u, back;
        dmm_inputs x = {dmm_run_activation(sc, k), &back, NULL};
        assert_int_equal(dmm_tick_mtu_drive(&gen_tick, L, &back), DMM_OK);
        assert_close(back, u, 4e-6, 0.0); /* L's rounding only */
        assert_int_equal(dmm_tick_step_mtu(&gen_tick, x.excitation, L), DMM_OK);
        assert_int_equal(dmm_step_inputs(&ref, &x), DMM_OK);
        gen_assert_view(&gen_tick, &ref);
        assert_close(dmm_tick_output(&gen_tick)->muscle_length * TRAP2_DRIVE_MUSCLE_LEN0, L,
                     1e-5, 0.0);
    }
}

/* The 1 kHz loop of docs/porting.md: a joint at 1 Hz, +-0.1 rad through a
 * 5 mm moment arm, and excitation bursts (0.05 -> 1 for 0.4 s of every
 * second), 4 iterations a tick, 3 s; dmm_tick_step_mtu every tick.
 * Returns the fault history; *flagged the ticks flagged inaccurate. */
static uint32_t gen_porting_loop(const dmm_model *m, uint32_t *flagged)
{
    static float st[DMM_MAX_STATE_LEN], wk[DMM_MAX_WORK_LEN];
    static uint16_t ix[DMM_MAX_INDEX_LEN];
    dmm_storage mem = DMM_STORAGE(st, wk, ix);
    dmm_tick_config c = trap2_drive_config;
    const dmm_tick_outputs *o = dmm_tick_output(&gen_tick);
    float len0 = m->muscle_len0, fmax = 0.0f;
    uint32_t k;
    c.core.dt = 0.001f;
    c.core.iterations = 4u;
    c.model_hash = dmm_tick_model_hash(m);
    assert_int_equal(dmm_tick_init(&gen_tick, m, &c, &mem), DMM_OK);
    for (k = 1u; k <= 3000u; k++) {
        float t = 0.001f * (float)k, phase = t - (float)(uint32_t)t;
        float theta = 0.1f * sinf(6.2831853f * t);
        float e = phase > 0.2f && phase < 0.6f ? 1.0f : 0.05f;
        float L = len0 - 5.0f * theta;
        assert_int_equal(dmm_tick_step_mtu(&gen_tick, e, L), DMM_OK);
        assert_close(o->muscle_length * len0, L, 1e-5, 0.0);
        assert_close(o->reaction[0], o->muscle_force, 1e-3, 1e-4);
        /* the tendon pulls or is slack: at the ticks where the activation
           drops from 1 to 0.05 it recoils and goes slack (0 N; the run with
           12 iterations a tick, within 1e-3 N of convergence, has it so) */
        assert_true(o->tendon_force >= 0.0f && o->fibre_length > 0.0f);
        fmax = o->tendon_force > fmax ? o->tendon_force : fmax;
    }
    assert_true(fmax > 60.0f); /* the bursts pull */
    assert_int_equal(o->failed, 0u);
    *flagged = o->inaccurate;
    return o->fault_history;
}

/* What docs/porting.md says of that loop: with first-order activation
 * dynamics every tick converges with 4 iterations; without them (the
 * shipped trap2_drive: the excitation is the activation, stepping by 0.95
 * in a tick) some ticks are flagged, and committed all the same (9 of
 * 3,000: the three after each drop of the activation). */
static void test_porting_loop_at_1khz(void **state)
{
    uint32_t flagged = 0u, hist;
    (void)state;
    gen_read_dir(GEN_DRIVE_DIR, "activation_dynamics=first_order");
    assert_int_equal(gen_in.model.act_dynamics, DMM_ACT_FIRST_ORDER);
    hist = gen_porting_loop(&gen_in.model, &flagged);
    assert_int_equal(hist, 0u);
    assert_int_equal(flagged, 0u);
    hist = gen_porting_loop(&trap2_drive_model, &flagged);
    assert_true(hist != 0u && (hist & ~(uint32_t)(DMM_FAULT_INACCURATE |
                                                  DMM_FAULT_NOT_CONVERGED)) == 0u);
    assert_true(flagged >= 1u && flagged <= 100u);
}

/* dmm_model.lu_small: the builder's choice is the generator's (appendix B:
 * the size-5 LU; lu_small=0: none), dmm_model_check takes only the one of
 * the model's size for a dense Jacobian, and the hash tells the two
 * choices apart (their results differ in the last bits:
 * tests/cli/test_lu_small.sh). */
static void test_lu_small_choice(void **state)
{
    static const dmm_lu_small fake = {0x12345678u, 5u, NULL, NULL};
    dmm_model m = appendix_b_model;
    uint32_t with;
    (void)state;
    gen_read();
    assert_ptr_equal(gen_in.model.lu_small, &dmm_lu_small_5);
    assert_ptr_equal(appendix_b_model.lu_small, dmm_lu_small_for(5u));
    with = dmm_tick_model_hash(&m);
    assert_int_equal(dmm_model_check(&m), DMM_OK);
    m.lu_small = &dmm_lu_small_4;
    assert_int_equal(dmm_model_check(&m), DMM_ERR_MODEL);
    m.lu_small = &dmm_lu_small_6;
    assert_int_equal(dmm_model_check(&m), DMM_ERR_MODEL);
    m.lu_small = &fake;
    assert_int_equal(dmm_model_check(&m), DMM_ERR_MODEL);
    m.lu_small = NULL;
    assert_int_equal(dmm_model_check(&m), DMM_OK);
    assert_true(dmm_tick_model_hash(&m) != with);
    gen_read_dir("examples/appendix-b", "lu_small=0");
    assert_null(gen_in.model.lu_small);
    assert_true(dmm_tick_model_hash(&gen_in.model) == dmm_tick_model_hash(&m));
    assert_null(trap2_drive_model.lu_small);
    m = trap2_drive_model;
    m.lu_small = dmm_lu_small_for(trap2_drive_model.n_unknowns);
    assert_null(m.lu_small);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tables_equal_the_files),
        cmocka_unit_test(test_schedule_and_config_equal_the_files),
        cmocka_unit_test(test_same_results_bit_for_bit),
        cmocka_unit_test(test_drive_tables_equal_the_files),
        cmocka_unit_test(test_drive_tick_gives_the_cli_csv),
        cmocka_unit_test(test_drive_through_the_mtu_length),
        cmocka_unit_test(test_porting_loop_at_1khz),
        cmocka_unit_test(test_lu_small_choice),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
