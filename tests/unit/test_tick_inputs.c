/*
 * test_tick_inputs.c - the tick API's inputs and outputs beyond the
 * activation (dmm_tick.h): the output view is the core's committed state
 * (activation, excitation, reactions, fibre means, tendon, committed
 * constraint, normalised per-bar arrays), bit for bit; a drive and a load
 * per tick; the muscle-tendon length of dmm_tick_step_mtu (a mirrored
 * muscle too) and the models it refuses; every bad drive, load, length
 * and non-finite excitation refused, held and counted towards the latch
 * (a finite one outside [0, 1] is clamped: tests/unit/test_faults.c); the latch's
 * safe values of the new outputs; dmm_tick_reset_inputs; a configuration
 * carrying a model hash refused with another model.
 *
 * The models are appendix B built with its insertion (node 4) driven in x,
 * optionally mirrored, loaded, or driven otherwise.
 */
#include <math.h>
#include <string.h>

#include "ankle_gas_model.h"
#include "ankle_sol_model.h"
#include "ankle_ta_model.h"
#include "appendix_b_model.h"
#include "dmm_test.h"
#include "dmm_tick.h"

static dmm_test_storage ti_store, ti_ref_store;
static dmm_tick ti;
static dmm_instance ti_ref;

/* Which appendix-B variant to build. */
enum {
    TI_DRIVE_X = 1,    /* insertion x driven (the MTU case) */
    TI_DRIVE_Y = 2,    /* insertion y driven instead */
    TI_DRIVE_XY = 3,   /* both */
    TI_MIRROR = 4,     /* x coordinates negated: muscle_len0 < 0 */
    TI_LOAD = 8,       /* a load on node 3 y (its FORCE.DAT line) */
    TI_ORIGIN_FREE = 16 /* origin free in x */
};

static void ti_build(int what, dmm_model_store *store, dmm_model *model)
{
    static float xy[8], force[8];
    static uint8_t fixed[8];
    static uint16_t driven[2], load_dof[1];
    dmm_desc d = dmm_desc_default();
    uint32_t k, n = 0;
    dmm_test_appendix_b_desc(&d);
    memcpy(xy, d.xy, sizeof xy);
    memcpy(fixed, d.fixed, sizeof fixed);
    memset(force, 0, sizeof force);
    for (k = 0; (what & TI_MIRROR) && k < 4; k++) {
        xy[2 * k] = -xy[2 * k];
    }
    if (what & TI_DRIVE_X) {
        driven[n++] = 6; /* node 4 x: still out of the unknowns */
    }
    if (what & TI_DRIVE_Y) {
        driven[n++] = 7;
    }
    if (what & TI_ORIGIN_FREE) {
        fixed[0] = 0;
    }
    d.xy = xy;
    d.fixed = fixed;
    d.driven = n != 0u ? driven : NULL;
    d.n_driven = n;
    if (what & TI_LOAD) {
        force[5] = 2.0f;
        load_dof[0] = 5;
        d.force = force;
        d.load_dof = load_dof;
        d.n_loads = 1;
    }
    assert_int_equal(dmm_build(&d, store, model, NULL), DMM_BUILD_OK);
}

/* bdf2 at 2 ms, 6 iterations: what a controller of a driven muscle runs. */
static dmm_tick_config ti_config(void)
{
    dmm_tick_config c = dmm_tick_config_default(0.002f, 6);
    c.core.integrator = (uint8_t)DMM_BDF2;
    return c;
}

/* The tick, and the core instance it must agree with, on one model. */
static void ti_init(const dmm_model *m)
{
    dmm_tick_config c = ti_config();
    dmm_storage mem = dmm_test_mem(&ti_store);
    assert_int_equal(dmm_tick_init(&ti, m, &c, &mem), DMM_OK);
    dmm_test_init(&ti_ref, m, &c.core, &ti_ref_store);
}

static void ti_same_bits(const float *a, const float *b, uint32_t n)
{
    assert_memory_equal(a, b, n * sizeof(float));
}

/* Every field of the view is the core's committed output, to the bit. */
static void ti_assert_view(const dmm_instance *s)
{
    const dmm_tick_outputs *o = dmm_tick_output(&ti);
    const dmm_model *m = s->model;
    const dmm_outputs *r = &s->out;
    ti_same_bits(&o->muscle_force, &r->muscle_force, 1);
    ti_same_bits(&o->muscle_length, &r->muscle_length, 1);
    ti_same_bits(&o->activation, &s->activation, 1);
    ti_same_bits(&o->excitation, &s->excitation, 1);
    ti_same_bits(o->reaction, r->reaction, m->n_driven);
    ti_same_bits(&o->fibre_length, &r->fibre_length, 1);
    ti_same_bits(&o->fibre_velocity, &r->fibre_velocity, 1);
    ti_same_bits(&o->fibre_length_norm, &r->fibre_length_norm, 1);
    ti_same_bits(&o->fibre_velocity_norm, &r->fibre_velocity_norm, 1);
    ti_same_bits(&o->tendon_force, &r->tendon_force, 1);
    ti_same_bits(&o->tendon_length, &r->tendon_length, 1);
    ti_same_bits(&o->tendon_strain, &r->tendon_strain, 1);
    ti_same_bits(&o->committed_constraint, &r->constraint, 1);
    ti_same_bits(o->bar_force, r->bar_force, m->n_bars);
    ti_same_bits(o->bar_length, r->bar_length, m->n_bars);
    ti_same_bits(o->bar_rate, r->bar_rate, m->n_bars);
    ti_same_bits(o->bar_length_norm, r->bar_length_norm, m->n_bars);
    ti_same_bits(o->bar_rate_norm, r->bar_rate_norm, m->n_bars);
    ti_same_bits(o->panel_alpha, r->panel_alpha, m->n_panels);
    ti_same_bits(o->panel_volume, r->panel_volume, m->n_panels);
    ti_same_bits(o->lambda, s->lambda, m->n_panels);
}

/* The drive of step k of a stretch: held 5 steps, then 0.02 mm a step. */
static float ti_drive(uint32_t k)
{
    return k <= 5u ? 0.0f : 0.02f * (float)(k - 5u);
}

static float ti_act(uint32_t k)
{
    return k >= 20u ? 1.0f : 0.05f * (float)k;
}

/* What the controller reads is the core's committed state, step by step,
 * with a drive and a load in time; and what SPEC.md 6a says of it. */
static void test_view_is_the_committed_state(void **state)
{
    static dmm_model_store store;
    dmm_model m;
    uint32_t k;
    (void)state;
    ti_build(TI_DRIVE_X | TI_LOAD, &store, &m);
    ti_init(&m);
    ti_assert_view(&ti_ref);
    for (k = 1; k <= 40u; k++) {
        float u = ti_drive(k), f = 2.0f + 0.1f * (float)k;
        dmm_inputs in = {ti_act(k), &u, &f};
        assert_int_equal(dmm_tick_step_inputs(&ti, &in), DMM_OK);
        assert_int_equal(dmm_step_inputs(&ti_ref, &in), DMM_OK);
        ti_assert_view(&ti_ref);
    }
    {
        const dmm_tick_outputs *o = dmm_tick_output(&ti);
        /* driving the insertion in x, the driver's force is the muscle's */
        assert_close(o->reaction[0], o->muscle_force, 1e-3, 1e-4);
        assert_true(o->activation == 1.0f && o->excitation == 1.0f);
        /* the means over the two fibre bars (1 and 4) */
        assert_close(o->fibre_length, 0.5f * (o->bar_length[0] + o->bar_length[3]), 0.0, 1e-6);
        assert_close(o->fibre_velocity, 0.5f * (o->bar_rate[0] + o->bar_rate[3]), 1e-6, 1e-6);
        assert_true(o->fibre_velocity != 0.0f);
        assert_close(o->fibre_length_norm, o->fibre_length * m.bar[0].inv_lopt, 0.0, 1e-6);
        assert_true(o->bar_length_norm[1] == 0.0f && o->bar_rate_norm[1] == 0.0f);
        /* no tendon in appendix B: its outputs are 0 */
        assert_true(o->tendon_force == 0.0f && o->tendon_length == 0.0f &&
                    o->tendon_strain == 0.0f);
        /* bdf2 keeps the constraint at every committed state */
        assert_true(o->committed_constraint < 1e-5f);
        assert_int_equal(o->faults, 0u);
    }
}

/* dmm_tick_step_mtu is dmm_tick_step_inputs with the drive L - L0, to the
 * bit, and the muscle then has the length asked for. */
static void mtu_follow(int what)
{
    static dmm_model_store store;
    static dmm_test_storage st2;
    static dmm_tick t2;
    dmm_model m;
    dmm_tick_config c = ti_config();
    dmm_storage mem2 = dmm_test_mem(&st2);
    float len0;
    uint32_t k;
    ti_build(what, &store, &m);
    len0 = fabsf(m.muscle_len0);
    assert_true((what & TI_MIRROR) ? m.muscle_len0 < 0.0f : m.muscle_len0 > 0.0f);
    assert_int_equal(dmm_tick_mtu_model(&m), 1);
    ti_init(&m);
    assert_int_equal(dmm_tick_init(&t2, &m, &c, &mem2), DMM_OK);
    for (k = 1; k <= 30u; k++) {
        float L = len0 + ti_drive(k), u = 0.0f;
        float expect = (what & TI_MIRROR) ? -(L - len0) : L - len0;
        dmm_inputs in = {ti_act(k), &u, NULL};
        assert_int_equal(dmm_tick_mtu_drive(&ti, L, &u), DMM_OK);
        assert_true(u == expect);
        assert_int_equal(dmm_tick_step_mtu(&ti, ti_act(k), L), DMM_OK);
        assert_int_equal(dmm_tick_step_inputs(&t2, &in), DMM_OK);
        ti_same_bits(&dmm_tick_output(&ti)->muscle_force,
                     &dmm_tick_output(&t2)->muscle_force, 1);
        ti_same_bits(ti.core.u, t2.core.u, 2u * m.n_nodes);
        assert_close(dmm_tick_output(&ti)->muscle_length * len0, L, 1e-5, 1e-6);
    }
    /* stretched and active: the muscle pulls, and the driver holds it */
    assert_true(dmm_tick_output(&ti)->muscle_force > 10.0f);
    assert_close(dmm_tick_output(&ti)->reaction[0],
                 (what & TI_MIRROR) ? -dmm_tick_output(&ti)->muscle_force
                                    : dmm_tick_output(&ti)->muscle_force,
                 1e-3, 1e-4);
}

static void test_mtu_length_drives_the_insertion(void **state)
{
    (void)state;
    mtu_follow(TI_DRIVE_X);
}

static void test_mtu_length_of_a_mirrored_muscle(void **state)
{
    (void)state;
    mtu_follow(TI_DRIVE_X | TI_MIRROR);
}

/* A tick refused with DMM_ERR_ARGUMENT: the input fault, outputs held,
 * state intact. */
static void ti_assert_refused(dmm_status st, uint32_t failed_before)
{
    const dmm_tick_outputs *o = dmm_tick_output(&ti);
    assert_int_equal(st, DMM_ERR_ARGUMENT);
    assert_int_equal(o->faults, DMM_FAULT_INPUT | DMM_FAULT_HELD);
    assert_int_equal(o->failed, failed_before + 1u);
    ti_assert_view(&ti_ref); /* still the last good state */
    assert_memory_equal(ti.core.u, ti_ref.u, 2u * ti_ref.model->n_nodes * sizeof(float));
    assert_true(ti.core.t == ti_ref.t);
}

/* Both the tick and its reference a few good steps in. */
static void ti_warm(const dmm_model *m)
{
    uint32_t k;
    ti_init(m);
    for (k = 1; k <= 8u; k++) {
        float u = m->n_driven ? ti_drive(k) : 0.0f, v[2] = {u, 0.0f};
        dmm_inputs in = {ti_act(k), m->n_driven ? v : NULL, NULL};
        assert_int_equal(dmm_tick_step_inputs(&ti, &in), DMM_OK);
        assert_int_equal(dmm_step_inputs(&ti_ref, &in), DMM_OK);
    }
}

static void test_mtu_refuses_other_models(void **state)
{
    static dmm_model_store store;
    static const int other[4] = {0, TI_DRIVE_Y, TI_DRIVE_XY, TI_DRIVE_X | TI_ORIGIN_FREE};
    dmm_model m;
    int i;
    (void)state;
    for (i = 0; i < 4; i++) {
        float u = 7.0f;
        ti_build(other[i], &store, &m);
        assert_int_equal(dmm_tick_mtu_model(&m), 0);
        if (other[i] & TI_ORIGIN_FREE) { /* a mechanism: not stepped */
            dmm_tick_config c = ti_config();
            dmm_storage mem = dmm_test_mem(&ti_store);
            assert_int_equal(dmm_tick_init(&ti, &m, &c, &mem), DMM_OK);
            assert_int_equal(dmm_tick_step_mtu(&ti, 0.5f, 30.0f), DMM_ERR_ARGUMENT);
            assert_int_equal(dmm_tick_output(&ti)->faults, DMM_FAULT_INPUT | DMM_FAULT_HELD);
            assert_int_equal(ti.core.info.steps, 0u);
            continue;
        }
        ti_warm(&m);
        assert_int_equal(dmm_tick_mtu_drive(&ti, 30.0f, &u), DMM_ERR_ARGUMENT);
        assert_true(u == 7.0f); /* untouched */
        ti_assert_refused(dmm_tick_step_mtu(&ti, 0.5f, 30.0f), 0u);
    }
    assert_int_equal(dmm_tick_mtu_model(NULL), 0);
    assert_int_equal(dmm_tick_step_mtu(NULL, 0.5f, 30.0f), DMM_ERR_ARGUMENT);
}

static void test_bad_lengths_are_refused_and_held(void **state)
{
    static dmm_model_store store;
    /* the last is finite and > 0, but beyond three times the reference
       length (DMM_TICK_MTU_MAX_STRETCH: 1e30, beyond the core's bound for
       a drive, was refused there; the reference plus 1e6 mm was
       committed) */
    float bad[7] = {NAN, INFINITY, -INFINITY, 0.0f, -0.0f, -30.0f, 0.0f};
    dmm_model m;
    uint32_t i;
    float u;
    (void)state;
    ti_build(TI_DRIVE_X, &store, &m);
    bad[6] = 3.01f * fabsf(m.muscle_len0);
    ti_warm(&m);
    assert_int_equal(dmm_tick_mtu_drive(&ti, 2.99f * fabsf(m.muscle_len0), &u), DMM_OK);
    assert_int_equal(dmm_tick_mtu_drive(&ti, fabsf(m.muscle_len0) + 1.0e6f, &u),
                     DMM_ERR_ARGUMENT);
    for (i = 0; i < 7u; i++) {
        assert_int_equal(dmm_tick_mtu_drive(&ti, bad[i], &u), DMM_ERR_ARGUMENT);
        ti_assert_refused(dmm_tick_step_mtu(&ti, 0.5f, bad[i]), i);
    }
    /* a bad excitation with a good length is refused the same way */
    ti_assert_refused(dmm_tick_step_mtu(&ti, NAN, fabsf(m.muscle_len0)), 7u);
    ti_assert_refused(dmm_tick_step_mtu(&ti, INFINITY, fabsf(m.muscle_len0)), 8u);
    /* one good tick clears it */
    assert_int_equal(dmm_tick_step_mtu(&ti, 0.5f, fabsf(m.muscle_len0) + 0.05f), DMM_OK);
    assert_int_equal(dmm_tick_output(&ti)->faults, 0u);
    assert_int_equal(dmm_tick_output(&ti)->consecutive, 0u);
    assert_true(dmm_tick_output(&ti)->fault_history & DMM_FAULT_INPUT);
}

/* Drives and loads that are not finite or beyond the core's bounds (1e6
 * mm, 1e9 N), excitations not finite, no inputs at all: refused before
 * any arithmetic, held, and they latch like any failure. */
static void test_bad_drives_and_loads_are_refused_and_latch(void **state)
{
    static dmm_model_store store;
    const float bad_drive[4] = {NAN, INFINITY, -2.0e6f, 2.0e6f};
    const float bad_load[4] = {-NAN, -INFINITY, 2.0e9f, -2.0e9f};
    dmm_model m;
    const dmm_tick_outputs *o;
    uint32_t i, n = 0;
    (void)state;
    ti_build(TI_DRIVE_X | TI_LOAD, &store, &m);
    ti_warm(&m);
    for (i = 0; i < 4u; i++) {
        float good = 0.1f, f = 2.0f;
        dmm_inputs d = {0.5f, &bad_drive[i], &f};
        dmm_inputs l = {0.5f, &good, &bad_load[i]};
        ti_assert_refused(dmm_tick_step_inputs(&ti, &d), n++);
        ti_assert_refused(dmm_tick_step_inputs(&ti, &l), n++);
        if (n == 2u) { /* a good tick between keeps the latch away */
            dmm_inputs ok = {ti_act(9), &good, &f};
            assert_int_equal(dmm_tick_step_inputs(&ti, &ok), DMM_OK);
            assert_int_equal(dmm_step_inputs(&ti_ref, &ok), DMM_OK);
        }
    }
    ti_assert_refused(dmm_tick_step_inputs(&ti, NULL), n++);
    o = dmm_tick_output(&ti);
    assert_int_equal(o->consecutive, 7u);
    {
        float u = 0.1f;
        dmm_inputs e = {-INFINITY, &u, NULL};
        ti_assert_refused(dmm_tick_step_inputs(&ti, &e), n++);
        ti_assert_refused(dmm_tick_step_inputs(&ti, &e), n++);
        /* the tenth in a row latches: the safe values of the new outputs */
        assert_int_equal(dmm_tick_step_inputs(&ti, &e), DMM_ERR_ARGUMENT);
    }
    assert_true(o->faults & DMM_FAULT_LATCHED);
    assert_true(o->activation == 0.0f && o->excitation == 0.0f);
    assert_true(o->reaction[0] == 0.0f && o->committed_constraint == 0.0f);
    assert_true(o->fibre_velocity == 0.0f && o->fibre_velocity_norm == 0.0f);
    assert_close(o->fibre_length, 0.5f * (m.bar[0].len0 + m.bar[3].len0), 0.0, 1e-6);
    for (i = 0; i < m.n_bars; i++) {
        assert_true(o->bar_length_norm[i] == m.bar[i].len0 * m.bar[i].inv_lopt);
        assert_true(o->bar_rate_norm[i] == 0.0f);
    }
    /* latched, a good MTU tick does nothing */
    assert_int_equal(dmm_tick_step_mtu(&ti, 0.5f, fabsf(m.muscle_len0)), DMM_ERR_LATCHED);
    assert_int_equal(o->faults, DMM_FAULT_LATCHED);
}

/* dmm_tick_reset_inputs: the inputs at t = 0 into the state; bad ones
 * change nothing, not even a latch; good ones clear it. */
static void test_reset_with_inputs(void **state)
{
    static dmm_model_store store;
    dmm_model m;
    float u0 = 0.0f, f0 = 3.0f, bad = NAN;
    dmm_inputs in = {0.4f, &u0, &f0};
    dmm_inputs wrong = {0.4f, &bad, &f0};
    uint32_t k;
    (void)state;
    ti_build(TI_DRIVE_X | TI_LOAD, &store, &m);
    ti_warm(&m);
    for (k = 0; k < DMM_TICK_FAULT_AFTER; k++) {
        (void)dmm_tick_step_inputs(&ti, NULL);
    }
    assert_true(dmm_tick_output(&ti)->faults & DMM_FAULT_LATCHED);
    assert_int_equal(dmm_tick_reset_inputs(&ti, &wrong), DMM_ERR_ARGUMENT);
    assert_int_equal(dmm_tick_reset_inputs(&ti, NULL), DMM_ERR_ARGUMENT);
    assert_int_equal(dmm_tick_step_inputs(&ti, &in), DMM_ERR_LATCHED);
    assert_int_equal(dmm_tick_reset_inputs(NULL, &in), DMM_ERR_ARGUMENT);
    /* good inputs: at rest with a(0) = e(0) = 0.4 and the load at 3 N */
    assert_int_equal(dmm_tick_reset_inputs(&ti, &in), DMM_OK);
    assert_int_equal(dmm_reset_inputs(&ti_ref, &in), DMM_OK);
    assert_int_equal(dmm_tick_output(&ti)->fault_history, 0u);
    assert_int_equal(dmm_tick_output(&ti)->ticks, 0u);
    assert_true(dmm_tick_output(&ti)->activation == 0.4f);
    ti_assert_view(&ti_ref);
    for (k = 1; k <= 10u; k++) {
        float u = ti_drive(k + 10u);
        dmm_inputs x = {0.4f, &u, NULL}; /* the load held at 3 N */
        assert_int_equal(dmm_tick_step_inputs(&ti, &x), DMM_OK);
        assert_int_equal(dmm_step_inputs(&ti_ref, &x), DMM_OK);
        ti_assert_view(&ti_ref);
    }
    assert_true(ti.core.load[0] == 3.0f);
    /* dmm_tick_reset is the same with the activation alone */
    assert_int_equal(dmm_tick_reset(&ti, 0.2f), DMM_OK);
    assert_true(dmm_tick_output(&ti)->activation == 0.2f && ti.core.drive[0] == 0.0f);
    assert_true(ti.core.load[0] == 2.0f); /* the model's magnitude */
}

/* A configuration that names its model (model_hash, as a generated one
 * does) is refused with any other; 0 takes any model. */
static void test_config_with_a_model_hash(void **state)
{
    static dmm_model_store s1, s2, s3;
    dmm_model a, b, c;
    dmm_tick_config cfg = ti_config();
    dmm_storage mem = dmm_test_mem(&ti_store);
    (void)state;
    ti_build(TI_DRIVE_X, &s1, &a);
    ti_build(TI_DRIVE_X | TI_MIRROR, &s2, &b);
    ti_build(TI_DRIVE_X, &s3, &c); /* a copy of a in other storage */
    assert_true(dmm_tick_model_hash(&a) != 0u);
    assert_true(dmm_tick_model_hash(&a) == dmm_tick_model_hash(&c));
    assert_true(dmm_tick_model_hash(&a) != dmm_tick_model_hash(&b));
    assert_int_equal(dmm_tick_model_hash(NULL), 0u);
    cfg.model_hash = dmm_tick_model_hash(&a);
    assert_int_equal(dmm_tick_init(&ti, &b, &cfg, &mem), DMM_ERR_ARGUMENT);
    assert_int_equal(dmm_tick_init(&ti, &a, &cfg, &mem), DMM_OK);
    assert_int_equal(dmm_tick_init(&ti, &c, &cfg, &mem), DMM_OK);
    /* one value changed in the tables is another model */
    s3.bar[2].stiff *= 1.0000001f;
    assert_int_equal(dmm_tick_init(&ti, &c, &cfg, &mem), DMM_ERR_ARGUMENT);
    cfg.model_hash = 0u;
    assert_int_equal(dmm_tick_init(&ti, &b, &cfg, &mem), DMM_OK);
}

/* The generated tables: their config names them, their inputs struct has
 * their sizes and its rest value their loads. */
static void test_generated_config_and_inputs(void **state)
{
    static dmm_model_store store;
    dmm_model m;
    dmm_storage mem = dmm_test_mem(&ti_store);
    appendix_b_inputs in = APPENDIX_B_INPUTS_REST;
    dmm_inputs x = appendix_b_inputs_to_dmm(&in);
    uint32_t k;
    (void)state;
    assert_true(dmm_tick_model_hash(&appendix_b_model) == APPENDIX_B_MODEL_HASH);
    assert_true(appendix_b_config.model_hash == APPENDIX_B_MODEL_HASH);
    ti_build(TI_DRIVE_X, &store, &m);
    assert_int_equal(dmm_tick_init(&ti, &m, &appendix_b_config, &mem), DMM_ERR_ARGUMENT);
    assert_int_equal(dmm_tick_init(&ti, &appendix_b_model, &appendix_b_config, &mem), DMM_OK);
    assert_int_equal(APPENDIX_B_MTU_DRIVEN, dmm_tick_mtu_model(&appendix_b_model));
    assert_true(APPENDIX_B_MUSCLE_LEN0 == appendix_b_model.muscle_len0);
    assert_int_equal(sizeof in.load, APPENDIX_B_N_LOADS * sizeof(float));
    assert_true(x.drive == NULL && x.load == in.load && x.excitation == 0.0f);
    for (k = 0; k < APPENDIX_B_N_LOADS; k++) {
        assert_true(in.load[k] == appendix_b_model.load[k].magnitude);
        assert_int_equal(appendix_b_model.load[k].dof, k); /* every DOF, in order */
    }
    assert_int_equal(APPENDIX_B_LOAD_U3Y, 5u);
    /* the struct's inputs step the tick as the raw ones do */
    in.excitation = 0.3f;
    x = appendix_b_inputs_to_dmm(&in);
    assert_int_equal(dmm_tick_step_inputs(&ti, &x), DMM_OK);
    assert_true(dmm_tick_output(&ti)->activation == 0.3f);
}

/* dmm_tick_reset_equilibrium: appendix B at a = 0.6 starts in its
 * equilibrium, so the next ticks at 0.6 hold its force (within 1e-4),
 * where dmm_tick_reset(t, 0.6) starts at rest and the ticks pull the
 * muscle there (the force moves by more than a tenth); the view is the
 * core's, the counters cleared and a latch lifted; an invalid input
 * changes nothing. */
static dmm_model_store ti_model_store;
static dmm_model ti_model;

static void test_reset_equilibrium(void **state)
{
    dmm_inputs in = {0.6f, NULL, NULL};
    dmm_inputs bad = {1.5f, NULL, NULL};
    float f0, f_rest0;
    int k;
    (void)state;
    ti_build(0, &ti_model_store, &ti_model);
    ti_init(&ti_model);
    assert_int_equal(dmm_tick_step(&ti, 0.3f), DMM_OK);
    ti.latched = 1u;
    assert_int_equal(dmm_tick_reset_equilibrium(&ti, &in), DMM_OK);
    assert_int_equal(ti.latched, 0);
    assert_int_equal(ti.out.ticks, 0);
    assert_true(ti.core.t == 0.0f && ti.core.activation == 0.6f);
    ti_assert_view(&ti.core);
    f0 = ti.out.muscle_force;
    assert_true(f0 > 10.0f);
    for (k = 0; k < 50; k++) {
        assert_int_equal(dmm_tick_step(&ti, 0.6f), DMM_OK);
        assert_true(fabsf(ti.out.muscle_force - f0) <= 1e-4f * f0);
    }
    assert_int_equal(dmm_tick_reset_equilibrium(&ti, &bad), DMM_ERR_ARGUMENT);
    assert_true(ti.out.ticks == 50u);
    assert_int_equal(dmm_tick_reset(&ti, 0.6f), DMM_OK);
    f_rest0 = ti.out.muscle_force;
    for (k = 0; k < 50; k++) {
        assert_int_equal(dmm_tick_step(&ti, 0.6f), DMM_OK);
    }
    assert_true(fabsf(ti.out.muscle_force - f_rest0) > 0.1f * f_rest0);
}

/* dmm_tick_reset_mtu: the driven muscle stretched by 1 % and active at
 * 0.5 starts there in equilibrium (its drive the length's, its force held
 * by the next ticks at the same inputs); a model without the MTU drive
 * and a bad length are refused. */
static void test_reset_mtu(void **state)
{
    float len, f0, u;
    int k;
    (void)state;
    ti_build(TI_DRIVE_X, &ti_model_store, &ti_model);
    ti_init(&ti_model);
    len = 1.01f * fabsf(ti_model.muscle_len0);
    assert_int_equal(dmm_tick_reset_mtu(&ti, 0.5f, len), DMM_OK);
    assert_int_equal(dmm_tick_mtu_drive(&ti, len, &u), DMM_OK);
    assert_true(ti.core.drive[0] == u && ti.core.u[6] == u);
    f0 = ti.out.muscle_force;
    assert_true(f0 > 1.0f);
    for (k = 0; k < 50; k++) {
        assert_int_equal(dmm_tick_step_mtu(&ti, 0.5f, len), DMM_OK);
        assert_true(fabsf(ti.out.muscle_force - f0) <= 1e-4f * f0);
    }
    assert_int_equal(dmm_tick_reset_mtu(&ti, 0.5f, -1.0f), DMM_ERR_ARGUMENT);
    ti_build(0, &ti_model_store, &ti_model);
    ti_init(&ti_model);
    assert_int_equal(dmm_tick_reset_mtu(&ti, 0.5f, 10.0f), DMM_ERR_ARGUMENT);
}

/* A relaxed Hill-built muscle (the ankle's three, as generated for the
 * firmware) started at a muscle-tendon length a little beyond its
 * reference: the equilibrium there, its fibres and tendon taking the
 * stretch passively.  Every one of these was refused (DMM_ERR_STEP_FAILED)
 * for any stretch: at the reference every tension-only passive fibre is
 * exactly where its law is clipped, with no activation, no force and no
 * slope, and the static solve's first Jacobian was singular; the solve
 * now takes that point's slope (core/dmm_law.h, DMM_PASSIVE_SLACK_SLOPE),
 * in the Jacobian only.  The start is an equilibrium: the force grows
 * with the stretch and the next ticks at the same inputs hold it. */
static void test_reset_mtu_relaxed(void **state)
{
    static const dmm_model *const models[] = {&ankle_sol_model, &ankle_gas_model,
                                              &ankle_ta_model};
    static const dmm_tick_config *const configs[] = {&ankle_sol_config, &ankle_gas_config,
                                                     &ankle_ta_config};
    static const float stretch[] = {0.001f, 0.01f, 0.05f};
    size_t i, j;
    (void)state;
    for (i = 0; i < 3u; i++) {
        dmm_storage mem = dmm_test_mem(&ti_store);
        float l0 = fabsf(models[i]->muscle_len0), before = 0.0f;
        assert_int_equal(dmm_tick_init(&ti, models[i], configs[i], &mem), DMM_OK);
        for (j = 0; j < sizeof stretch / sizeof stretch[0]; j++) {
            float len = l0 * (1.0f + stretch[j]), f0;
            int k;
            assert_int_equal(dmm_tick_reset_mtu(&ti, 0.0f, len), DMM_OK);
            f0 = ti.out.muscle_force;
            assert_true(f0 > before);
            before = f0;
            for (k = 0; k < 50; k++) {
                assert_int_equal(dmm_tick_step_mtu(&ti, 0.0f, len), DMM_OK);
                assert_close(ti.out.muscle_force, (double)f0, 1e-3 * (double)f0, 1e-3);
            }
        }
    }
}

/* An instance never initialised (a zeroed static one, a timer enabled
 * before dmm_tick_init) or whose init failed has no model: every step is
 * an invalid call (DMM_ERR_ARGUMENT, DMM_FAULT_INPUT), however many, with
 * no latch to fall into (dmm_tick_latch read the model's rest geometry:
 * it dereferenced NULL on the first refused tick of a zeroed instance,
 * fault_after 0, and on the tenth after a failed init). */
static void test_step_before_init_is_refused(void **state)
{
    static dmm_tick fresh; /* zeroed */
    static dmm_model_store store;
    dmm_model m;
    dmm_tick_config c = ti_config();
    dmm_storage mem = dmm_test_mem(&ti_store);
    uint32_t k;
    (void)state;
    ti_build(TI_DRIVE_X, &store, &m);
    for (k = 0; k < 2u * DMM_TICK_FAULT_AFTER; k++) {
        assert_int_equal(dmm_tick_step(&fresh, 0.5f), DMM_ERR_ARGUMENT);
        assert_int_equal(dmm_tick_step_mtu(&fresh, 0.5f, 1.0f), DMM_ERR_ARGUMENT);
        assert_true(fresh.out.faults & DMM_FAULT_INPUT);
        assert_true(fresh.out.muscle_force == 0.0f);
    }
    assert_int_equal(fresh.latched, 0);
    assert_int_equal(dmm_tick_reset(&fresh, 0.0f), DMM_ERR_ARGUMENT);
    /* an init refused for its storage or its model hash: the same */
    mem.state_len = 1u;
    assert_int_equal(dmm_tick_init(&fresh, &m, &c, &mem), DMM_ERR_MEMORY);
    for (k = 0; k < 2u * DMM_TICK_FAULT_AFTER; k++) {
        assert_int_equal(dmm_tick_step(&fresh, 0.5f), DMM_ERR_ARGUMENT);
    }
    memset(&fresh, 0, sizeof fresh);
    mem = dmm_test_mem(&ti_store);
    c.model_hash = dmm_tick_model_hash(&m) ^ 1u;
    assert_int_equal(dmm_tick_init(&fresh, &m, &c, &mem), DMM_ERR_ARGUMENT);
    assert_int_equal(dmm_tick_step(&fresh, 0.5f), DMM_ERR_ARGUMENT);
    /* and once initialised it runs */
    c.model_hash = 0u;
    assert_int_equal(dmm_tick_init(&fresh, &m, &c, &mem), DMM_OK);
    assert_int_equal(dmm_tick_step(&fresh, 0.5f), DMM_OK);
    /* a refused re-init leaves it running as it was */
    {
        dmm_tick_config bad = c;
        bad.core.dt = -1.0f;
        assert_int_equal(dmm_tick_init(&fresh, &m, &bad, &mem), DMM_ERR_ARGUMENT);
        mem.state_len = 1u;
        assert_int_equal(dmm_tick_init(&fresh, &m, &c, &mem), DMM_ERR_MEMORY);
        assert_int_equal(fresh.out.ticks, 1u);
        for (k = 0; k < 2u * DMM_TICK_FAULT_AFTER; k++) {
            assert_int_equal(dmm_tick_step(&fresh, 0.5f), DMM_OK);
        }
        assert_true(fresh.cfg.core.dt == c.core.dt);
    }
}

/* dmm_tick_reset_inputs with a valid drive whose geometry does not
 * evaluate: the soleus's insertion driven onto the other end of its
 * tendon (dmm_tick_mtu_drive of the length l0 less the tendon's, 0.62 of
 * l0), a bar of length 0.  The muscle is left at rest, the latch cleared,
 * the outputs those of the state (DMM_ERR_STEP_FAILED); before, the call
 * returned DMM_ERR_MODEL with the core's state reset but not the outputs
 * or counters, and a latch's safe arrays overwritten with the collapsed
 * geometry's (a bar's force 36 N while latched, a helper's hunt). */
static void test_reset_inputs_collapsed_geometry(void **state)
{
    const dmm_model *m = &ankle_sol_model;
    const dmm_bar *b = &m->bar[m->tendon];
    uint32_t j = b->node[0] == m->insertion ? b->node[1] : b->node[0], k;
    dmm_storage mem = dmm_test_mem(&ti_store);
    float l0 = fabsf(m->muscle_len0), u, len;
    dmm_inputs in;
    (void)state;
    /* the tendon lies along x from its junction to the insertion */
    assert_true(m->x0[2u * j + 1u] == m->x0[2u * m->insertion + 1u]);
    len = l0 + (m->x0[2u * j] - m->x0[2u * m->insertion]);
    assert_int_equal(dmm_tick_init(&ti, m, &ankle_sol_config, &mem), DMM_OK);
    assert_int_equal(dmm_tick_mtu_drive(&ti, len, &u), DMM_OK);
    assert_true(u == m->x0[2u * j] - m->x0[2u * m->insertion]);
    for (k = 0; k < 50u; k++) {
        assert_int_equal(dmm_tick_step_mtu(&ti, 1.0f, 1.02f * l0), DMM_OK);
    }
    for (k = 0; k < DMM_TICK_FAULT_AFTER; k++) {
        (void)dmm_tick_step_mtu(&ti, 1.0f, NAN);
    }
    assert_int_equal(ti.latched, 1);
    in.excitation = 0.5f;
    in.drive = &u;
    in.load = NULL;
    assert_int_equal(dmm_tick_reset_inputs(&ti, &in), DMM_ERR_STEP_FAILED);
    assert_int_equal(ti.latched, 0);
    assert_int_equal(ti.out.ticks, 0u);
    assert_true(ti.core.drive[0] == 0.0f && ti.core.u[m->driven[0]] == 0.0f);
    assert_true(ti.out.activation == 0.5f && ti.out.tendon_force == 0.0f);
    {
        /* the outputs are those of dmm_tick_reset(t, 0.5), bit for bit */
        float f[64];
        assert_true(m->n_bars <= 64u);
        memcpy(f, ti.out.bar_force, m->n_bars * sizeof(float));
        assert_int_equal(dmm_tick_reset(&ti, 0.5f), DMM_OK);
        ti_same_bits(f, ti.out.bar_force, m->n_bars);
    }
    assert_int_equal(dmm_tick_reset_inputs(&ti, &in), DMM_ERR_STEP_FAILED);
    assert_int_equal(dmm_tick_step_mtu(&ti, 0.5f, l0), DMM_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_view_is_the_committed_state),
        cmocka_unit_test(test_mtu_length_drives_the_insertion),
        cmocka_unit_test(test_mtu_length_of_a_mirrored_muscle),
        cmocka_unit_test(test_mtu_refuses_other_models),
        cmocka_unit_test(test_bad_lengths_are_refused_and_held),
        cmocka_unit_test(test_bad_drives_and_loads_are_refused_and_latch),
        cmocka_unit_test(test_reset_with_inputs),
        cmocka_unit_test(test_config_with_a_model_hash),
        cmocka_unit_test(test_generated_config_and_inputs),
        cmocka_unit_test(test_reset_equilibrium),
        cmocka_unit_test(test_reset_mtu),
        cmocka_unit_test(test_reset_mtu_relaxed),
        cmocka_unit_test(test_step_before_init_is_refused),
        cmocka_unit_test(test_reset_inputs_collapsed_geometry),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
