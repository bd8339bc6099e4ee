/*
 * fw_fault.c - a Cortex-M4F program that faults on purpose, so that
 * tests/cross/test_firmware.sh can check that the start-up's fault handlers
 * stop QEMU with a message and a non-zero status instead of hanging.
 */
#include "dmm_cm4.h"

int main(void);

int main(void)
{
    /* A permanently undefined instruction: a UsageFault, escalated to
     * HardFault because the UsageFault handler is not enabled (SHCSR). */
    __asm__ volatile("udf #0");
    return 0;
}
