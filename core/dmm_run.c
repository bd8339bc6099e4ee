/*
 * dmm_run.c - time grid and activation history.
 */
#include "dmm_run.h"

#include <string.h>

#include "dmm_math.h"

uint32_t dmm_run_steps(const dmm_schedule *s)
{
    float q = (s->duration - s->start_time) / s->dt;
    if (!(q > 0.5f)) {
        return 0u;
    }
    if (q > 4.0e9f) {
        return 4000000000u;
    }
    return (uint32_t)(q + 0.5f);
}

float dmm_run_time(const dmm_schedule *s, uint32_t k)
{
    return s->start_time + (float)k * s->dt;
}

/* The spacing of floats at |x| (x finite): 2^(e - 23) for x in [2^e, 2^(e+1)). */
static float dmm_run_ulp(float x)
{
    uint32_t b, e;
    float u;
    memcpy(&b, &x, sizeof b);
    e = (b >> 23) & 0xFFu;
    b = e > 23u ? (e - 23u) << 23 : 0x00800000u; /* tiny x: the smallest normal */
    memcpy(&u, &b, sizeof u);
    return u;
}

int dmm_run_grid_valid(const dmm_schedule *s, uint32_t steps)
{
    /* t_k = start + k dt (k exact as a float) rounds the product by at
       most half an ulp of the largest k dt and, unless start_time is 0,
       the sum by half an ulp of the largest |t|: two consecutive times
       differ when dt exceeds twice what one can lose */
    float prod = dmm_run_ulp((float)steps * s->dt);
    float sum = s->start_time == 0.0f
                    ? 0.0f
                    : dmm_maxf(dmm_run_ulp(s->start_time),
                                   dmm_run_ulp(dmm_run_time(s, steps)));
    return steps >= 1u && steps <= 16777216u && s->dt > prod + sum;
}

/* Linear interpolation in x over times t[0 .. len-1] (strictly
 * increasing), held outside. */
static float dmm_run_interp(const float *t, const float *x, uint32_t len, float at)
{
    uint32_t lo = 0, hi = len - 1u;
    float w;
    if (at <= t[0]) {
        return x[0];
    }
    if (at >= t[hi]) {
        return x[hi];
    }
    while (hi - lo > 1u) { /* t[lo] < at < t[hi] */
        uint32_t mid = lo + (hi - lo) / 2u;
        if (t[mid] <= at) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    w = (at - t[lo]) / (t[hi] - t[lo]);
    if (!dmm_isfinite(t[hi] - t[lo])) {
        /* samples more than FLT_MAX apart: the span overflowed, and w was
           0; halved, both differences are finite (the same w otherwise) */
        w = (0.5f * at - 0.5f * t[lo]) / (0.5f * t[hi] - 0.5f * t[lo]);
    }
    return x[lo] + w * (x[hi] - x[lo]);
}

float dmm_run_series_at(const dmm_series *s, uint32_t c, float t)
{
    return dmm_run_interp(s->t, s->v + (size_t)c * s->len, s->len, t);
}

float *dmm_run_series(const dmm_schedule *sc, const dmm_series *s, uint32_t k,
                      float *out)
{
    float t = dmm_run_time(sc, k);
    uint32_t c;
    if (s->len == 0u || s->t == 0 || s->v == 0) {
        return 0;
    }
    for (c = 0; c < s->cols; c++) {
        out[c] = dmm_run_series_at(s, c, t);
    }
    return out;
}

float dmm_run_activation(const dmm_schedule *s, uint32_t k)
{
    float elapsed, f;
    if (s->table_a != 0 && s->table_len > 0u) {
        return dmm_run_interp(s->table_t, s->table_a, s->table_len, dmm_run_time(s, k));
    }
    if (k == 0u) {
        return 0.0f;
    }
    if (!(s->ramp_time > 0.0f)) {
        return s->activation;
    }
    elapsed = (float)k * s->dt;
    f = elapsed / s->ramp_time;
    return f < 1.0f ? s->activation * f : s->activation;
}
