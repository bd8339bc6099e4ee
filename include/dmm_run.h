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

/* Samples of inputs in time: len times, cols values at each, column c at
 * v + c * len; linear between samples, held before the first and after
 * the last. */
typedef struct {
    const float *t;   /* [len] strictly increasing (s) */
    const float *v;   /* [cols * len] */
    uint32_t len;
    uint32_t cols;
} dmm_series;

typedef struct {
    float start_time; /* s */
    float duration;   /* end time (s) */
    float dt;         /* s */
    float activation; /* ramp target in [0, 1] */
    float ramp_time;  /* s; 0: a step to `activation` right after start */
    const float *table_t; /* activation (or excitation) file times */
    const float *table_a; /* its values; NULL: use the ramp */
    uint32_t table_len;
    dmm_series motion;    /* driven displacements (mm), one column per
                             driven DOF; len 0: none */
    dmm_series loads;     /* load magnitudes (N), one column per load;
                             len 0: the model's constant loads */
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
 * interpolated linearly and held before its first and after its last time.
 * With activation dynamics this is the excitation e(t_k). */
float dmm_run_activation(const dmm_schedule *s, uint32_t k);

/* Column c of series s at time t. */
float dmm_run_series_at(const dmm_series *s, uint32_t c, float t);

/* Every column of s at t_k into out[0 .. s->cols - 1]; returns out, or
 * NULL (the input held) when the series is empty. */
float *dmm_run_series(const dmm_schedule *sc, const dmm_series *s, uint32_t k,
                      float *out);

#ifdef __cplusplus
}
#endif

#endif /* DMM_RUN_H */
