/*
 * dmm_run.h - the time grid and activation history of a run (SPEC.md
 * section 6), shared by the host CLI and the firmware so that both feed
 * the core the same activations at the same times.
 */
#ifndef DMM_RUN_H
#define DMM_RUN_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    float start_time; /* s */
    float duration;   /* end time (s) */
    float dt;         /* s */
    float activation; /* ramp target in [0, 1] */
    float ramp_time;  /* s; 0: a step to `activation` right after start */
    const float *table_t; /* activation file times (strictly increasing) */
    const float *table_a; /* activation file values; NULL: use the ramp */
    uint32_t table_len;
} dmm_schedule;

/* round((duration - start_time) / dt). */
uint32_t dmm_run_steps(const dmm_schedule *s);

/* t_k = start_time + k dt. */
float dmm_run_time(const dmm_schedule *s, uint32_t k);

/* Whether the float times t_0 .. t_steps are sure to be strictly
 * increasing: k exact as a float (steps <= 2^24) and dt more than the
 * rounding of start + k dt can take away anywhere on the grid (an ulp of
 * the largest k dt, and one of the largest |t| unless start_time is 0;
 * at 1 kHz from 0, runs up to 16384 s).  Beyond that, single precision
 * cannot tell consecutive steps apart. */
int dmm_run_grid_valid(const dmm_schedule *s, uint32_t steps);

/* a(t_k): the ramp activation * min(1, k dt / ramp_time), or the table
 * interpolated linearly and held before its first and after its last time. */
float dmm_run_activation(const dmm_schedule *s, uint32_t k);

#ifdef __cplusplus
}
#endif

#endif /* DMM_RUN_H */
