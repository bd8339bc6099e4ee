/*
 * dmm_cycles.h - the Cortex-M cycle counter (DWT CYCCNT) for timing a
 * tick on a real part (Cortex-M3, M4, M7, M33; not M0/M0+, which have no
 * DWT cycle counter).  Header only; the registers are the Armv7-M /
 * Armv8-M architecture's, so it needs no vendor header:
 *
 *   DEMCR  0xE000EDFC  bit 24 TRCENA: enables the DWT
 *   DWT_CTRL   0xE0001000  bit 0 CYCCNTENA: starts the counter
 *   DWT_CYCCNT 0xE0001004  the count, wrapping at 2^32
 *   DWT_LAR    0xE0001FB0  Cortex-M7 only: 0xC5ACCE55 unlocks the DWT
 *
 * Recipe (docs/library.md): dmm_cycles_start() once, then
 *   uint32_t c0 = dmm_cycles_now(); dmm_tick_step(...);
 *   uint32_t n = dmm_cycles_now() - c0;   (unsigned: right across a wrap)
 * and keep the largest n over a run of the real inputs.
 */
#ifndef DMM_CYCLES_H
#define DMM_CYCLES_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DMM_CYCLES_DEMCR (*(volatile uint32_t *)0xE000EDFCu)
#define DMM_CYCLES_CTRL (*(volatile uint32_t *)0xE0001000u)
#define DMM_CYCLES_COUNT (*(volatile uint32_t *)0xE0001004u)
#define DMM_CYCLES_LAR (*(volatile uint32_t *)0xE0001FB0u)

/* Enables the trace block and starts the cycle counter from 0.  Returns 1
 * when the counter runs (it reads back nonzero after the start), 0 when
 * this part has none or a debugger holds it. */
static inline int dmm_cycles_start(void)
{
    uint32_t a, b;
    DMM_CYCLES_DEMCR |= 1u << 24;  /* TRCENA */
    DMM_CYCLES_LAR = 0xC5ACCE55u;  /* unlock (Cortex-M7; ignored elsewhere) */
    DMM_CYCLES_COUNT = 0u;
    DMM_CYCLES_CTRL |= 1u;         /* CYCCNTENA */
    a = DMM_CYCLES_COUNT;
    b = DMM_CYCLES_COUNT;
    return b != a || b != 0u;
}

/* The cycle count now. */
static inline uint32_t dmm_cycles_now(void)
{
    return DMM_CYCLES_COUNT;
}

#ifdef __cplusplus
}
#endif

#endif /* DMM_CYCLES_H */
