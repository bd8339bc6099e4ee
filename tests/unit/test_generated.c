/*
 * test_generated.c - the generated appendix-B tables (port/baremetal/
 * models, made by dmmgen) against the same model read from its files:
 * the same numbers in every table, and bit-identical results step by step.
 */
#include <string.h>

#include "appendix_b_model.h"
#include "dmm_reader.h"
#include "dmm_test.h"

static dmm_input gen_in;
static dmm_test_storage gen_store_a, gen_store_b;

static void gen_read(void)
{
    dmm_err e;
    int rc = dmm_read_model("examples/appendix-b", NULL, 0, &gen_in, &e);
    if (rc != 0) {
        print_error("%s\n", e.msg);
    }
    assert_int_equal(rc, 0);
}

static void test_tables_equal_the_files(void **state)
{
    const dmm_model *f = &gen_in.model;
    const dmm_model *g = &appendix_b_model;
    uint32_t k;
    (void)state;
    gen_read();
    assert_int_equal(f->n_nodes, g->n_nodes);
    assert_int_equal(f->n_bars, g->n_bars);
    assert_int_equal(f->n_panels, g->n_panels);
    assert_int_equal(f->n_unknowns, g->n_unknowns);
    assert_int_equal(f->jac_len, g->jac_len);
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
    /* the hash the generator wrote is the one the tick computes, on the
       model built from the files as on the tables */
    assert_true(dmm_tick_model_hash(f) == APPENDIX_B_MODEL_HASH);
    assert_true(dmm_tick_model_hash(g) == APPENDIX_B_MODEL_HASH);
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tables_equal_the_files),
        cmocka_unit_test(test_schedule_and_config_equal_the_files),
        cmocka_unit_test(test_same_results_bit_for_bit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
