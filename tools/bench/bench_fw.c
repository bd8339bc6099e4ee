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
 *
 * Prints the instance's RAM and the run's outcome; exit status 0, or 1 if
 * a tick failed (the count would be meaningless).
 */
#include <stdio.h>

#include "bench_model.h"
#include "dmm_run.h"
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
