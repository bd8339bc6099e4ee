/*
 * bench_fw.c - instruction counting on the Cortex-M4F (QEMU mps2-an386):
 * runs a generated model's schedule through the tick API, each tick
 * between calls of bench_tick_begin() and bench_tick_end(), which
 * tools/bench/count.awk finds in QEMU's instruction trace.  The model is
 * the one generated with the name "bench" into the include path.
 *
 * -DBENCH_BASELINE=K: the thesis's Newton instead (dmm_baseline.h), K
 * iterations a step, called through dmm_step_with on the tick's core
 * instance (the tick API's own checks are a few hundred instructions).
 * -DBENCH_TICKS=N: only the first N ticks (the baseline's are long).
 * -DBENCH_CLASS=C: the input class C of bench_classes.h instead of the
 * model's own schedule (its variant's tables; -DBENCH_HELD=1 starts it
 * in the equilibrium of its first inputs, dmm_reset_equilibrium;
 * -DBENCH_F_ISO=F the isometric force of the release).  Prints the class's
 * refused ticks.
 *
 * Prints the instance's RAM and the run's outcome; exit status 0, or 1 if
 * a tick failed (the count would be meaningless).
 */
#include <stdio.h>

#include "bench_model.h"
#include "dmm_run.h"
#ifdef BENCH_CLASS
#include "bench_classes.h"
#endif
#include "dmm_tick.h"
#ifdef BENCH_BASELINE
#include "dmm_baseline.h"
#endif

#ifndef BENCH_TICKS
#define BENCH_TICKS BENCH_STEPS
#endif

static float bench_state[BENCH_STATE_LEN];
static float bench_work[BENCH_WORK_LEN];
static uint16_t bench_index[BENCH_INDEX_LEN];
static const dmm_storage bench_mem = DMM_STORAGE(bench_state, bench_work, bench_index);
static dmm_tick bench_tick;

#ifdef BENCH_BASELINE
#define BENCH_BASE_N DMM_BASELINE_N(BENCH_N_NODES, BENCH_N_PANELS)
static float bench_base_mem[DMM_BASELINE_MEM_LEN(BENCH_N_NODES, BENCH_N_PANELS)];
static uint16_t bench_base_piv[BENCH_BASE_N];
static uint16_t bench_base_row[BENCH_N_UNKNOWNS];
static dmm_baseline bench_base;
#endif

void bench_tick_begin(void);
void bench_tick_end(void);
int main(void);

/* Markers: empty, never inlined, so their names appear in the trace. */
void __attribute__((noinline)) bench_tick_begin(void)
{
    __asm__ volatile("" ::: "memory");
}

void __attribute__((noinline)) bench_tick_end(void)
{
    __asm__ volatile("" ::: "memory");
}

#ifdef BENCH_CLASS
#ifndef BENCH_HELD
#define BENCH_HELD 0
#endif
#ifndef BENCH_F_ISO
#define BENCH_F_ISO 0.0f
#endif
/* The class's inputs at tick k (bench_classes.h; the drive and load
 * only where the variant has them). */
static dmm_inputs bench_class_at(uint32_t k, float *drive, float *load)
{
    dmm_inputs in;
    float x;
    bench_class_input(BENCH_CLASS, k, bench_config.core.dt, bench_model.muscle_len0,
                      BENCH_F_ISO, &x, drive, load);
    in.excitation = x;
    in.drive = bench_model.n_driven == 1u ? drive : 0;
    in.load = bench_model.n_loads == 1u ? load : 0;
    return in;
}

int main(void)
{
    uint32_t k, failed = 0u, ticks;
    float drive = 0.0f, load = 0.0f;
    dmm_inputs in;
    dmm_status st;
    ticks = (uint32_t)(bench_class_seconds(BENCH_CLASS) / bench_config.core.dt + 0.5f);
    in = bench_class_at(0u, &drive, &load);
    if (dmm_tick_init(&bench_tick, &bench_model, &bench_config, &bench_mem) != DMM_OK ||
        dmm_tick_reset(&bench_tick, 0.0f) != DMM_OK) {
        return 1;
    }
    st = BENCH_HELD ? dmm_reset_equilibrium(&bench_tick.core, &in)
                    : dmm_reset_inputs(&bench_tick.core, &in);
    if (st != DMM_OK) {
        printf("class %s: the start failed\n", bench_class_name(BENCH_CLASS));
        return 1;
    }
    for (k = 1u; k <= ticks; k++) {
        in = bench_class_at(k, &drive, &load);
        bench_tick_begin();
        st = dmm_tick_step_inputs(&bench_tick, &in);
        bench_tick_end();
        failed += st != DMM_OK;
    }
    printf("class %s %s ticks %u refused %u force %.6g\n", bench_class_name(BENCH_CLASS),
           BENCH_HELD ? "held" : "rest", (unsigned)ticks, (unsigned)failed,
           (double)bench_tick.core.out.muscle_force);
    return 0;
}
#else
static dmm_status bench_step(float a)
{
#ifdef BENCH_BASELINE
    dmm_inputs in = {a, 0, 0};
    return dmm_step_with(&bench_tick.core, &in, dmm_baseline_newton, &bench_base);
#else
    return dmm_tick_step(&bench_tick, a);
#endif
}

int main(void)
{
    const dmm_schedule *sc = &bench_schedule;
    uint32_t k, failed = 0u;
    unsigned ram = (unsigned)(sizeof bench_state + sizeof bench_work + sizeof bench_index +
                              sizeof bench_tick);
    if (dmm_tick_init(&bench_tick, &bench_model, &bench_config, &bench_mem) != DMM_OK ||
        dmm_tick_reset(&bench_tick, dmm_run_activation(sc, 0u)) != DMM_OK) {
        return 1;
    }
#ifdef BENCH_BASELINE
    if (dmm_baseline_init(&bench_base, &bench_tick.core, BENCH_BASELINE, bench_base_mem,
                          (uint32_t)(sizeof bench_base_mem / sizeof bench_base_mem[0]),
                          bench_base_piv, bench_base_row) != 0) {
        return 1;
    }
    ram += (unsigned)(sizeof bench_base_mem + sizeof bench_base_piv + sizeof bench_base_row);
#endif
    for (k = 1u; k <= BENCH_TICKS && k <= BENCH_STEPS; k++) {
        float a = dmm_run_activation(sc, k);
        dmm_status st;
        bench_tick_begin();
        st = bench_step(a);
        bench_tick_end();
        failed += st != DMM_OK;
    }
    printf("ram %u\n", ram);
    printf("ticks %u failed %u force %.6g\n", (unsigned)(k - 1u), (unsigned)failed,
           (double)bench_tick.core.out.muscle_force);
    return failed != 0u;
}
#endif /* BENCH_CLASS */
