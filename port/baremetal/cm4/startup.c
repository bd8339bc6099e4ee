/*
 * startup.c - vector table, reset and fault handlers of the Cortex-M4F
 * firmware (QEMU -M mps2-an386, newlib with semihosting: rdimon.specs).
 *
 * The reset handler enables the FPU before any C code runs (the core is
 * compiled for -mfloat-abi=hard, and newlib's start-up may already touch
 * the FPU: without CPACR set the first VFP instruction escalates to a
 * lockup), then enters newlib's _start, which zeroes .bss, sets up the
 * semihosting stdio handles, calls main and passes its return value to
 * exit() - and so, through semihosting SYS_EXIT, to QEMU's exit status.
 *
 * A fault reports its name, the faulting pc and the fault status registers
 * on the host's stderr (semihosting) and exits with a distinct non-zero
 * status (DMM_CM4_EXIT_*), so a test sees a crash as a failure instead of
 * a hang.
 */
#include <stdint.h>

#include "dmm_cm4.h"

/* From the linker script and newlib. */
extern uint32_t __stack_top;
extern void _start(void) __attribute__((noreturn));

void dmm_cm4_reset(void) __attribute__((noreturn));

/* Semihosting operations (Arm "Semihosting for AArch32 and AArch64"). */
#define DMM_SH_SYS_OPEN 0x01u
#define DMM_SH_SYS_WRITE0 0x04u
#define DMM_SH_SYS_WRITE 0x05u
#define DMM_SH_SYS_EXIT 0x18u
#define DMM_SH_SYS_EXIT_EXTENDED 0x20u
#define DMM_SH_ADP_STOPPED_APPLICATION_EXIT 0x20026u
#define DMM_SH_ADP_STOPPED_RUNTIME_ERROR 0x20023u

/* System control block: coprocessor access control (CP10 and CP11 full
 * access enable the FPU), configurable and hard fault status. */
#define DMM_CM4_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define DMM_CM4_CFSR (*(volatile uint32_t *)0xE000ED28u)
#define DMM_CM4_HFSR (*(volatile uint32_t *)0xE000ED2Cu)

static uint32_t dmm_cm4_semihost(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

/* Writes text on the host's stderr: semihosting opens ":tt" in mode 8
 * ("a") as stderr.  Falls back to the debug console (SYS_WRITE0). */
static void dmm_cm4_say(const char *text)
{
    uint32_t open_args[3];
    uint32_t write_args[3];
    uint32_t len = 0u;
    uint32_t handle;
    while (text[len] != '\0') {
        len++;
    }
    open_args[0] = (uint32_t)(uintptr_t)":tt";
    open_args[1] = 8u;
    open_args[2] = 3u;
    handle = dmm_cm4_semihost(DMM_SH_SYS_OPEN, open_args);
    if (handle == 0xFFFFFFFFu) {
        (void)dmm_cm4_semihost(DMM_SH_SYS_WRITE0, text);
        return;
    }
    write_args[0] = handle;
    write_args[1] = (uint32_t)(uintptr_t)text;
    write_args[2] = len;
    (void)dmm_cm4_semihost(DMM_SH_SYS_WRITE, write_args);
}

void dmm_cm4_fatal(const char *what, uint32_t code)
{
    uint32_t block[2];
    block[0] = DMM_SH_ADP_STOPPED_APPLICATION_EXIT;
    block[1] = code;
    dmm_cm4_say("dmm firmware: ");
    dmm_cm4_say(what);
    dmm_cm4_say("\n");
    /* SYS_EXIT_EXTENDED carries the status; a host without it still
     * stops on SYS_EXIT with a run-time error (status 1). */
    (void)dmm_cm4_semihost(DMM_SH_SYS_EXIT_EXTENDED, block);
    (void)dmm_cm4_semihost(DMM_SH_SYS_EXIT,
                           (const void *)(uintptr_t)DMM_SH_ADP_STOPPED_RUNTIME_ERROR);
    for (;;) {
    }
}

/* Appends "0x" and 8 hex digits of v at buf[*n]. */
static void dmm_cm4_hex(char *buf, uint32_t *n, uint32_t v)
{
    int shift;
    buf[(*n)++] = '0';
    buf[(*n)++] = 'x';
    for (shift = 28; shift >= 0; shift -= 4) {
        buf[(*n)++] = "0123456789abcdef"[(v >> shift) & 0xFu];
    }
}

static void dmm_cm4_append(char *buf, uint32_t *n, const char *text)
{
    while (*text != '\0') {
        buf[(*n)++] = *text++;
    }
}

/* Every exception but reset: names the exception (IPSR), the faulting pc
 * (from the stacked frame) and the fault status registers, then stops.
 * frame: the exception frame r0-r3, r12, lr, pc, xPSR (ARMv7-M B1.5.6). */
static void __attribute__((used, noreturn)) dmm_cm4_fault(const uint32_t *frame)
{
    static const char *const names[16] = {
        "exception 0", "reset", "NMI", "HardFault", "MemManage fault", "BusFault",
        "UsageFault", "exception 7", "exception 8", "exception 9", "exception 10",
        "SVCall", "DebugMonitor", "exception 13", "PendSV", "SysTick"};
    static const uint32_t codes[16] = {
        DMM_CM4_EXIT_UNEXPECTED, DMM_CM4_EXIT_UNEXPECTED, DMM_CM4_EXIT_NMI,
        DMM_CM4_EXIT_HARD_FAULT, DMM_CM4_EXIT_MEM_MANAGE, DMM_CM4_EXIT_BUS_FAULT,
        DMM_CM4_EXIT_USAGE_FAULT, DMM_CM4_EXIT_UNEXPECTED, DMM_CM4_EXIT_UNEXPECTED,
        DMM_CM4_EXIT_UNEXPECTED, DMM_CM4_EXIT_UNEXPECTED, DMM_CM4_EXIT_UNEXPECTED,
        DMM_CM4_EXIT_UNEXPECTED, DMM_CM4_EXIT_UNEXPECTED, DMM_CM4_EXIT_UNEXPECTED,
        DMM_CM4_EXIT_UNEXPECTED};
    char msg[96];
    uint32_t n = 0u;
    uint32_t ipsr;
    __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
    ipsr &= 0x1FFu;
    dmm_cm4_append(msg, &n, ipsr < 16u ? names[ipsr] : "interrupt");
    dmm_cm4_append(msg, &n, " at pc ");
    dmm_cm4_hex(msg, &n, frame[6]);
    dmm_cm4_append(msg, &n, ", CFSR ");
    dmm_cm4_hex(msg, &n, DMM_CM4_CFSR);
    dmm_cm4_append(msg, &n, ", HFSR ");
    dmm_cm4_hex(msg, &n, DMM_CM4_HFSR);
    msg[n] = '\0';
    dmm_cm4_fatal(msg, ipsr < 16u ? codes[ipsr] : DMM_CM4_EXIT_UNEXPECTED);
}

/* The stacked frame is on the stack the exception interrupted: bit 2 of
 * EXC_RETURN (lr) says which, MSP or PSP.  Naked: no prologue may move sp
 * before it is read. */
static void __attribute__((naked)) dmm_cm4_fault_entry(void)
{
    __asm__ volatile("tst lr, #4\n\t"
                     "ite eq\n\t"
                     "mrseq r0, msp\n\t"
                     "mrsne r0, psp\n\t"
                     "b dmm_cm4_fault\n\t");
}

void dmm_cm4_reset(void)
{
    DMM_CM4_CPACR |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    _start();
}

/* The 16 system vectors of ARMv7-M (B1.5.3): initial main stack pointer,
 * then the handlers; bit 0 of each handler address is the Thumb bit, which
 * the compiler sets.  Reserved entries are 0. */
__attribute__((section(".vectors"), used))
const uintptr_t dmm_cm4_vectors[16] = {
    (uintptr_t)&__stack_top,
    (uintptr_t)dmm_cm4_reset,
    (uintptr_t)dmm_cm4_fault_entry, /* NMI */
    (uintptr_t)dmm_cm4_fault_entry, /* HardFault */
    (uintptr_t)dmm_cm4_fault_entry, /* MemManage */
    (uintptr_t)dmm_cm4_fault_entry, /* BusFault */
    (uintptr_t)dmm_cm4_fault_entry, /* UsageFault */
    0u,
    0u,
    0u,
    0u,
    (uintptr_t)dmm_cm4_fault_entry, /* SVCall: not used here */
    (uintptr_t)dmm_cm4_fault_entry, /* DebugMonitor: not used here */
    0u,
    (uintptr_t)dmm_cm4_fault_entry, /* PendSV: not used here */
    (uintptr_t)dmm_cm4_fault_entry, /* SysTick: not used here */
};
