/*
 * dmm_cm4.h - the start-up of the Cortex-M4F firmware (startup.c).
 */
#ifndef DMM_CM4_H
#define DMM_CM4_H

#include <stdint.h>

/* Exit statuses the firmware reports through semihosting (QEMU's status). */
#define DMM_CM4_EXIT_OK 0u
#define DMM_CM4_EXIT_SETUP 2u       /* dmm_tick_init / reset refused */
#define DMM_CM4_EXIT_STEP 3u        /* a tick failed */
#define DMM_CM4_EXIT_OUTPUT 4u      /* stdout could not be written */
#define DMM_CM4_EXIT_NMI 10u
#define DMM_CM4_EXIT_HARD_FAULT 11u
#define DMM_CM4_EXIT_MEM_MANAGE 12u
#define DMM_CM4_EXIT_BUS_FAULT 13u
#define DMM_CM4_EXIT_USAGE_FAULT 14u
#define DMM_CM4_EXIT_UNEXPECTED 15u

/* Prints "dmm firmware: <what>" on the host's stderr (semihosting) and stops the
 * program with exit status code, without using the C library (safe from a
 * fault handler). */
void dmm_cm4_fatal(const char *what, uint32_t code) __attribute__((noreturn));

#endif /* DMM_CM4_H */
