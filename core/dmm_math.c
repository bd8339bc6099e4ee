/*
 * dmm_math.c - expf and asinf after Cephes (S. L. Moshier), in float.
 */
#include "dmm_math.h"

#include <stdint.h>

typedef union {
    float f;
    uint32_t u;
} dmm_bits;

/* 2^k for an integer k in [-126, 127]. */
static float dmm_pow2i(int32_t k)
{
    dmm_bits b;
    b.u = (uint32_t)(k + 127) << 23;
    return b.f;
}

float dmm_expf(float x)
{
    const float log2e = 1.44269504088896341f;
    const float ln2_hi = 0.693359375f;     /* exact in 10 bits */
    const float ln2_lo = -2.12194440e-4f;  /* ln 2 - ln2_hi */
    float r, z, p, kf;
    int32_t k;

    if (!(x == x)) {
        return x; /* NaN */
    }
    if (x > 88.0f) {
        return 3.40282347e+38f;
    }
    if (x < -87.0f) {
        return 0.0f;
    }
    /* x = k ln 2 + r, |r| <= ln2 / 2 (round to nearest) */
    z = x * log2e;
    k = (int32_t)(z < 0.0f ? z - 0.5f : z + 0.5f);
    kf = (float)k;
    r = x - kf * ln2_hi;
    r = r - kf * ln2_lo;
    z = r * r;
    p = 1.9875691500e-4f;
    p = p * r + 1.3981999507e-3f;
    p = p * r + 8.3334519073e-3f;
    p = p * r + 4.1665795894e-2f;
    p = p * r + 1.6666665459e-1f;
    p = p * r + 5.0000001201e-1f;
    p = p * z + r + 1.0f;
    return p * dmm_pow2i(k);
}

float dmm_asinf(float x)
{
    const float pio2 = 1.5707963267948966f;
    float a = dmm_absf(x);
    float z, w, p;
    int big;

    if (!(a == a)) {
        return x; /* NaN */
    }
    if (a > 1.0f) {
        a = 1.0f;
    }
    big = a > 0.5f;
    if (big) {
        z = 0.5f * (1.0f - a);
        w = sqrtf(z);
    } else {
        w = a;
        z = a * a;
    }
    if (w < 1.0e-4f) {
        p = w;
    } else {
        p = 4.2163199048e-2f;
        p = p * z + 2.4181311049e-2f;
        p = p * z + 4.5470025998e-2f;
        p = p * z + 7.4953002686e-2f;
        p = p * z + 1.6666752422e-1f;
        p = p * z * w + w;
    }
    if (big) {
        p = pio2 - (p + p);
    }
    return x < 0.0f ? -p : p;
}
