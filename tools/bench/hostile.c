/*
 * hostile.c - a muscle driven by its muscle-tendon length through the
 * tick API (dmm_tick_step_mtu) under the eight classes of valid but harsh
 * inputs of hostile_classes.h (the ones tests/unit/test_tick_hostile.c
 * asserts on for three muscles), 2,000 ticks with bdf2 each (at 1 kHz
 * unless told), counting the ticks the device solver refuses.  A
 * measurement for docs/model.md and docs/robustness.md
 * (tools/bench/hostile.sh runs it over a set of muscles;
 * tests/checks/test_hostile_runs.sh asserts on that), not a test in
 * itself: the benchmark's classes (bench_classes.h) are
 * the contract; these are what a limb's sensors and reflexes may do
 * beyond them.
 *
 *   hostile MODEL_DIR SCHEDULE [wilson] [DT]   (SCHEDULE: N, C, B letters, e.g. NC)
 *
 * With "wilson" the runs use Wilson-theta (the thesis's integrator)
 * instead of bdf2 (the device's); DT is the control period in seconds
 * (default 0.001).  The classes are defined tick by tick (a tick is a
 * millisecond of hostile_classes.c's time whatever DT is: at 5 ms the
 * shortening by a fifth "in 20 ms" takes 20 ticks, 100 ms).
 *
 * Prints one line a class: "CLASS refused R first K latched 0|1
 * notconv N fmax F".  HOSTILE_TRACE=C (a class's number) prints that
 * class's ticks HOSTILE_FROM..HOSTILE_TO (default 1..60) to stderr: the
 * length / l0, excitation, fault bits, outcome, residual, force, tendon
 * strain, mean fibre length and velocity (normalised), drive lag and the
 * step's start residual.  The model needs one driven DOF (the insertion, as
 * dmm-mkmuscle writes a Hill-built muscle).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dmm_reader.h"
#include "hostile_classes.h"
#include "dmm_tick.h"

#define HS_TICKS 2000

static dmm_input hs_in;
static float hs_state[DMM_MAX_STATE_LEN], hs_work[DMM_MAX_WORK_LEN];
static uint16_t hs_index[DMM_MAX_INDEX_LEN];
static dmm_tick hs_tick;
static uint8_t hs_integrator = (uint8_t)DMM_BDF2;
static float hs_dt = 0.001f; /* s: the control period */

/* The schedule word of a string of N, C and B (dmm.h's DMM_ITER_*). */
static int hs_schedule(const char *w, uint32_t *sched)
{
    size_t k, n = strlen(w);
    *sched = 0u;
    if (n == 0u || n > DMM_SCHEDULE_LEN) {
        return -1;
    }
    for (k = 0; k < n; k++) {
        uint32_t kind = w[k] == 'N' ? DMM_ITER_NEWTON
                        : w[k] == 'C' ? DMM_ITER_CHORD
                        : w[k] == 'B' ? DMM_ITER_BROYDEN : 99u;
        if (kind == 99u) {
            return -1;
        }
        *sched |= kind << (2u * k);
    }
    return 0;
}

/* HOSTILE_TRACE: one line to stderr for tick k of class cls. */
static void hs_trace(int cls, int k, float len, float l0, float x)
{
    const char *c = getenv("HOSTILE_TRACE"), *from = getenv("HOSTILE_FROM");
    const char *to = getenv("HOSTILE_TO");
    const dmm_tick_outputs *o = &hs_tick.out;
    if (c == NULL || atoi(c) != cls || k < (from != NULL ? atoi(from) : 1) ||
        k > (to != NULL ? atoi(to) : 60)) {
        return;
    }
    fprintf(stderr,
            "%d len %.4f x %.3f faults %#x outcome %d res %.3g F %.5g ts %.4f lf %.4f "
            "vf %.3f lag %.3g start %.3g\n",
            k, (double)(len / l0), (double)x, o->faults, o->outcome, (double)o->residual,
            (double)o->muscle_force, (double)o->tendon_strain, (double)o->fibre_length_norm,
            (double)o->fibre_velocity_norm, (double)o->drive_lag,
            (double)hs_tick.core.info.start_residual);
}

static int hs_class(int cls, const char *w, uint32_t sched)
{
    dmm_storage mem = DMM_STORAGE(hs_state, hs_work, hs_index);
    dmm_tick_config c = dmm_tick_config_default(hs_dt, (uint16_t)strlen(w));
    float l0 = fabsf(hs_in.model.muscle_len0), fmax = 0.0f;
    int k, refused = 0, first = -1, notconv = 0;
    hostile_gen g;
    c.core = hs_in.p.cfg;
    c.core.dt = hs_dt;
    c.core.integrator = hs_integrator;
    c.core.iterations = (uint16_t)strlen(w);
    c.core.schedule = sched;
    hostile_start(&g, cls);
    if (dmm_tick_init(&hs_tick, &hs_in.model, &c, &mem) != DMM_OK) {
        fprintf(stderr, "hostile: %s: the tick API refuses the model\n", hs_in.dir);
        return -1;
    }
    for (k = 1; k <= HS_TICKS; k++) {
        float len, x;
        hostile_input(&g, k, l0, &len, &x);
        if (dmm_tick_step_mtu(&hs_tick, x, len) != DMM_OK) {
            refused++;
            first = first < 0 ? k : first;
        }
        hs_trace(cls, k, len, l0, x);
        notconv += hs_tick.out.outcome == DMM_NOT_CONVERGED;
        fmax = fabsf(hs_tick.out.muscle_force) > fmax ? fabsf(hs_tick.out.muscle_force) : fmax;
    }
    printf("%-13s refused %4d first %4d latched %d notconv %4d fmax %.6g\n",
           hostile_class_name(cls),
           refused, first, hs_tick.latched != 0, notconv, (double)fmax);
    return 0;
}

/* The optional arguments after MODEL_DIR SCHEDULE: "wilson" and a
 * control period in seconds (0 < dt <= 0.1); 0 or -1. */
static int hs_options(int argc, char **argv)
{
    int k;
    for (k = 3; k < argc; k++) {
        char *end;
        double dt = strtod(argv[k], &end);
        if (strcmp(argv[k], "wilson") == 0) {
            hs_integrator = (uint8_t)DMM_WILSON;
        } else if (end != argv[k] && *end == '\0' && dt > 0.0 && dt <= 0.1) {
            hs_dt = (float)dt;
        } else {
            return -1;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    dmm_err e;
    uint32_t sched;
    int cls;
    if (argc < 3 || argc > 5 || hs_schedule(argv[2], &sched) != 0 ||
        hs_options(argc, argv) != 0) {
        fprintf(stderr, "usage: hostile MODEL_DIR SCHEDULE [wilson] [DT] (SCHEDULE: N, C, B "
                        "letters, e.g. NC; DT: the control period, s, default 0.001)\n");
        return 2;
    }
    if (dmm_read_model(argv[1], NULL, 0, &hs_in, &e) != 0) {
        fprintf(stderr, "%s\n", e.msg);
        return 2;
    }
    if (!dmm_tick_mtu_model(&hs_in.model)) {
        fprintf(stderr, "hostile: %s: not driven by one muscle-tendon length\n", argv[1]);
        return 2;
    }
    for (cls = 0; cls < HOSTILE_CLASSES; cls++) {
        if (hs_class(cls, argv[2], sched) != 0) {
            return 1;
        }
    }
    return 0;
}
