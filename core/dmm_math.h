/*
 * dmm_math.h - the few elementary functions the core needs, written here so
 * that the host and the Cortex-M4F compute bit-identical results (glibc's
 * and newlib's expf differ in the last bit).  Only sqrtf comes from the C
 * library: IEEE 754 requires it to be correctly rounded everywhere.
 */
#ifndef DMM_MATH_H
#define DMM_MATH_H

#include <math.h>

/* For the few small helpers whose arguments must be constants at every
 * call for the code to be tight (the panel's node blocks, the LU's row
 * groups): GCC otherwise keeps them out of line once they grow past its
 * inlining limit. */
#if defined(__GNUC__)
#define DMM_ALWAYS_INLINE static inline __attribute__((always_inline))
#else
#define DMM_ALWAYS_INLINE static inline
#endif

/* And for a specialised path that must stay out of the general one's
 * function (where it would crowd the general loops' registers). */
#if defined(__GNUC__)
#define DMM_NOINLINE static __attribute__((noinline))
#else
#define DMM_NOINLINE static
#endif

/* Nonzero when x is neither NaN nor +-Inf (no libm call). */
static inline int dmm_isfinite(float x)
{
    return (x - x) == 0.0f;
}

/* |x|: GCC and Clang inline fabsf as one instruction (VABS.F32 on the
 * M4F, an and-mask on x86): no library call. */
static inline float dmm_absf(float x)
{
    return fabsf(x);
}

/* x > 0 and finite (false for NaN). */
static inline int dmm_positive(float x)
{
    return x > 0.0f && dmm_isfinite(x);
}

static inline float dmm_maxf(float a, float b)
{
    return a > b ? a : b;
}

static inline float dmm_minf(float a, float b)
{
    return a < b ? a : b;
}

/* e^x with ~1 ulp error; 0 below -87, FLT_MAX above 88. */
float dmm_expf(float x);

/* asin(x) in radians for x in [-1, 1] (clamped); at most 2.5 ulp
 * (Cephes' own bound, 2.5e-7 relative). */
float dmm_asinf(float x);

/* Degrees in one radian. */
#define DMM_DEG_PER_RAD 57.2957795f

#endif /* DMM_MATH_H */
