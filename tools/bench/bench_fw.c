/*
 * bench_fw.c - instruction counting on the Cortex-M4F (QEMU mps2-an386):
 * runs a generated model's whole schedule through the tick API, each tick
 * between calls of bench_tick_begin() and bench_tick_end(), which
 * tools/bench/count.awk finds in QEMU's instruction trace.  The model is
 * the one generated with the name "bench" into the include path.
 * Exit status: 0, or 1 if a tick failed (the count would be meaningless).
 */
#include <stdio.h>

#include "bench_model.h"
#include "dmm_run.h"
#include "dmm_tick.h"

static float bench_mem[BENCH_MEM_LEN];
static uint16_t bench_piv[BENCH_PIV_LEN];
static dmm_tick bench_tick;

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

int main(void)
{
    const dmm_schedule *sc = &bench_schedule;
    uint32_t k, failed = 0u;
    if (dmm_tick_init(&bench_tick, &bench_model, &bench_config, bench_mem, BENCH_MEM_LEN,
                      bench_piv, BENCH_PIV_LEN) != DMM_OK ||
        dmm_tick_reset(&bench_tick, dmm_run_activation(sc, 0u)) != DMM_OK) {
        return 1;
    }
    for (k = 1u; k <= BENCH_STEPS; k++) {
        float a = dmm_run_activation(sc, k);
        dmm_status st;
        bench_tick_begin();
        st = dmm_tick_step(&bench_tick, a);
        bench_tick_end();
        failed += st != DMM_OK;
    }
    printf("ticks %u failed %u force %.6g\n", (unsigned)BENCH_STEPS, (unsigned)failed,
           (double)dmm_tick_output(&bench_tick)->muscle_force);
    return failed != 0u;
}
