/*
 * fw_stack.c - measures on the Cortex-M4F (QEMU) the stack that
 * dmm_tick_step really uses, so that tests/cross/test_firmware.sh can check
 * the static figure of tools/stack-depth.sh against it: the stack below
 * the caller is painted with a pattern, the appendix-B schedule is run,
 * and the lowest overwritten word gives the depth.  Prints
 * "measured <bytes>" and exits 0, or 1 if a tick fails.
 */
#include <stdio.h>

#include "appendix_b_model.h"
#include "dmm_run.h"
#include "dmm_tick.h"

#define FW_PAINT_BYTES 16384u /* far more than a tick needs */
#define FW_PAINT_SKIP 256u    /* left for fw_paint's own frame */
#define FW_PATTERN 0xA5C3E187u

static float fw_mem[APPENDIX_B_MEM_LEN];
static uint16_t fw_piv[APPENDIX_B_PIV_LEN];
static dmm_tick fw_tick;

int main(void);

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

int main(void)
{
    const dmm_schedule *sc = &appendix_b_schedule;
    uint32_t k;
    uint32_t worst = 0u;
    uintptr_t top;
    if (dmm_tick_init(&fw_tick, &appendix_b_model, &appendix_b_config, fw_mem,
                      APPENDIX_B_MEM_LEN, fw_piv, APPENDIX_B_PIV_LEN) != DMM_OK) {
        return 1;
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
