/*
 * fw_stack.c - measures on the Cortex-M4F (QEMU) the stack that
 * dmm_tick_step really uses, so that tests/cross/test_firmware.sh can check
 * the static figure of tools/stack-depth.sh against it: the stack below
 * the caller is painted with a pattern, the appendix-B schedule is run,
 * and the lowest overwritten word gives the depth.  Prints
 * "measured <bytes>" and exits 0, or 1 if a tick fails.
 * With the arguments "limit BYTES" (QEMU -append) it instead runs the
 * schedule on a stack of exactly BYTES with a guard pattern below it, and
 * exits 0 only if the guard is intact.
 */
#include <stdio.h>

#include "appendix_b_model.h"
#include "dmm_run.h"
#include "dmm_tick.h"

#define FW_PAINT_BYTES 16384u /* far more than a tick needs */
#define FW_PAINT_SKIP 256u    /* left for fw_paint's own frame */
#define FW_PATTERN 0xA5C3E187u

static float fw_state[APPENDIX_B_STATE_LEN];
static float fw_work[APPENDIX_B_WORK_LEN];
static uint16_t fw_index[APPENDIX_B_INDEX_LEN];
static const dmm_storage fw_mem = DMM_STORAGE(fw_state, fw_work, fw_index);
static dmm_tick fw_tick;

int main(int argc, char **argv);

static uintptr_t fw_sp(void)
{
    uintptr_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    return sp;
}

/* Paints [top - FW_PAINT_BYTES, top - FW_PAINT_SKIP). */
static void __attribute__((noinline)) fw_paint(uintptr_t top)
{
    volatile uint32_t *p = (volatile uint32_t *)(top - FW_PAINT_BYTES);
    volatile uint32_t *end = (volatile uint32_t *)(top - FW_PAINT_SKIP);
    while (p < end) {
        *p++ = FW_PATTERN;
    }
}

static uint32_t fw_used(uintptr_t top)
{
    const volatile uint32_t *p = (const volatile uint32_t *)(top - FW_PAINT_BYTES);
    while ((uintptr_t)p < top && *p == FW_PATTERN) {
        p++;
    }
    return (uint32_t)(top - (uintptr_t)p);
}

/* -------------------------------------------- the tick under a limit */

#define FW_LIMIT_MAX 8192u
#define FW_GUARD_BYTES 4096u /* more than half of any tick's stack */
/* The limited stack: FW_GUARD_BYTES of guard pattern below the limit. */
static uint32_t fw_region[(FW_GUARD_BYTES + FW_LIMIT_MAX) / 4u];
static uint32_t fw_limit_bad;

/* The whole schedule, called on the limited stack. */
static void __attribute__((noinline)) fw_ticks(void)
{
    const dmm_schedule *sc = &appendix_b_schedule;
    uint32_t k;
    for (k = 1u; k <= APPENDIX_B_STEPS; k++) {
        if (dmm_tick_step(&fw_tick, dmm_run_activation(sc, k)) != DMM_OK) {
            fw_limit_bad = 1u;
        }
    }
}

/* Calls fn (r0) with sp = top (r1, 8-byte aligned), then restores sp.
 * A naked function: the parameters are only seen by the assembly. */
static void __attribute__((noinline, naked)) fw_call_on(void (*fn)(void) __attribute__((unused)),
                                                        uintptr_t top __attribute__((unused)))
{
    __asm__ volatile("mov r2, sp\n"
                     "mov sp, r1\n"
                     "push {r2, lr}\n"
                     "blx r0\n"
                     "pop {r2, r3}\n"
                     "mov sp, r2\n"
                     "bx r3\n");
}

/* Runs the schedule with `limit` bytes of stack; 0 if the guard below
 * it is intact and every tick succeeded. */
static int fw_run_limited(uint32_t limit)
{
    uintptr_t base = (uintptr_t)fw_region;
    uintptr_t top = (base + FW_GUARD_BYTES + limit) & ~(uintptr_t)7u;
    uint32_t k, words = (uint32_t)((top - base) / 4u);
    for (k = 0; k < words; k++) {
        fw_region[k] = FW_PATTERN;
    }
    fw_call_on(fw_ticks, top);
    for (k = 0; k < FW_GUARD_BYTES / 4u; k++) {
        if (fw_region[k] != FW_PATTERN) {
            printf("limit %u: guard overwritten\n", (unsigned)limit);
            return 1;
        }
    }
    printf("limit %u: guard intact, %u ticks%s\n", (unsigned)limit,
           (unsigned)APPENDIX_B_STEPS, fw_limit_bad ? ", a tick failed" : "");
    return (int)fw_limit_bad;
}

static unsigned long fw_arg(const char *s)
{
    unsigned long v = 0;
    while (*s >= '0' && *s <= '9') {
        v = v * 10u + (unsigned long)(*s++ - '0');
    }
    return v;
}

int main(int argc, char **argv)
{
    const dmm_schedule *sc = &appendix_b_schedule;
    uint32_t k;
    uint32_t worst = 0u;
    uintptr_t top;
    if (dmm_tick_init(&fw_tick, &appendix_b_model, &appendix_b_config, &fw_mem) != DMM_OK) {
        return 1;
    }
    if (argc >= 3 && argv[1][0] == 'l') { /* "limit BYTES" */
        unsigned long limit = fw_arg(argv[2]);
        return limit > 0u && limit <= FW_LIMIT_MAX ? fw_run_limited((uint32_t)limit) : 2;
    }
    top = fw_sp();
    for (k = 1u; k <= APPENDIX_B_STEPS; k++) {
        uint32_t used;
        dmm_status st;
        fw_paint(top);
        st = dmm_tick_step(&fw_tick, dmm_run_activation(sc, k));
        used = fw_used(top);
        if (st != DMM_OK) {
            return 1;
        }
        worst = used > worst ? used : worst;
    }
    printf("measured %u\n", (unsigned)worst);
    return 0;
}
