/*
 * dmm_lu.c - dense LU with partial pivoting, right-looking, row-major.
 */
#include "dmm_lu.h"

#include "dmm_math.h"

float dmm_lu_scale(const float *a, uint32_t len)
{
    float big = 0.0f;
    uint32_t i;
    for (i = 0; i < len; i++) {
        float x = dmm_absf(a[i]);
        if (!(x <= big)) {
            big = x; /* also takes NaN, which then stays */
            if (!(x == x)) {
                return x;
            }
        }
    }
    return big;
}

static void dmm_lu_swap_rows(float *a, uint32_t n, uint32_t r, uint32_t s)
{
    float *x = a + r * n;
    float *y = a + s * n;
    uint32_t j;
    for (j = 0; j < n; j++) {
        float t = x[j];
        x[j] = y[j];
        y[j] = t;
    }
}

uint32_t dmm_lu_factor(float *a, uint32_t n, uint16_t *piv)
{
    float thr = DMM_LU_PIVOT_TOL * dmm_lu_scale(a, n * n);
    uint32_t k, i, j;

    if (!dmm_isfinite(thr)) {
        return 1;
    }
    for (k = 0; k < n; k++) {
        uint32_t p = k;
        float big = dmm_absf(a[k * n + k]);
        float inv;
        for (i = k + 1; i < n; i++) {
            float x = dmm_absf(a[i * n + k]);
            if (x > big) {
                big = x;
                p = i;
            }
        }
        if (!(big > thr) || !(big <= 3.40282347e+38f)) {
            return k + 1; /* tiny, NaN, or overflowed during elimination */
        }
        piv[k] = (uint16_t)p;
        if (p != k) {
            dmm_lu_swap_rows(a, n, k, p);
        }
        inv = 1.0f / a[k * n + k];
        for (i = k + 1; i < n; i++) {
            float *ri = a + i * n;
            const float *rk = a + k * n;
            float l = ri[k] * inv;
            ri[k] = l;
            for (j = k + 1; j < n; j++) {
                ri[j] -= l * rk[j];
            }
        }
    }
    return 0;
}

void dmm_lu_solve(const float *lu, uint32_t n, const uint16_t *piv, float *b)
{
    uint32_t k, j;
    for (k = 0; k < n; k++) {
        uint32_t p = piv[k];
        if (p != k) {
            float t = b[k];
            b[k] = b[p];
            b[p] = t;
        }
    }
    for (k = 1; k < n; k++) {
        const float *r = lu + k * n;
        float s = b[k];
        for (j = 0; j < k; j++) {
            s -= r[j] * b[j];
        }
        b[k] = s;
    }
    for (k = n; k-- > 0;) {
        const float *r = lu + k * n;
        float s = b[k];
        for (j = k + 1; j < n; j++) {
            s -= r[j] * b[j];
        }
        b[k] = s / r[k];
    }
}

/* ------------------------------------------------------------------ band */

static uint32_t dmm_lu_min(uint32_t a, uint32_t b)
{
    return a < b ? a : b;
}

/* Swaps the active parts (columns k .. last) of rows k and p. */
static void dmm_lu_band_swap(float *a, uint32_t w, uint32_t kl, uint32_t k,
                             uint32_t p, uint32_t last)
{
    float *rk = a + k * w + kl - k; /* rk[j] is (k, j) */
    float *rp = a + p * w + kl - p;
    uint32_t j;
    for (j = k; j <= last; j++) {
        float t = rk[j];
        rk[j] = rp[j];
        rp[j] = t;
    }
}

uint32_t dmm_lu_band_factor(float *a, uint32_t n, uint32_t kl, uint32_t ku,
                            uint16_t *piv)
{
    uint32_t w = DMM_LU_BAND_WIDTH(kl, ku);
    float thr = DMM_LU_PIVOT_TOL * dmm_lu_scale(a, n * w);
    uint32_t k, i, j;

    if (!dmm_isfinite(thr)) {
        return 1;
    }
    for (k = 0; k < n; k++) {
        uint32_t rows = dmm_lu_min(n - 1u, k + kl);
        uint32_t last = dmm_lu_min(n - 1u, k + kl + ku);
        float *rk;
        uint32_t p = k;
        float big = dmm_absf(a[k * w + kl]);
        float inv;
        for (i = k + 1u; i <= rows; i++) {
            float x = dmm_absf(a[i * w + kl + k - i]);
            if (x > big) {
                big = x;
                p = i;
            }
        }
        if (!(big > thr) || !(big <= 3.40282347e+38f)) {
            return k + 1u; /* tiny, NaN, or overflowed during elimination */
        }
        piv[k] = (uint16_t)p;
        if (p != k) {
            dmm_lu_band_swap(a, w, kl, k, p, last);
        }
        rk = a + k * w + kl - k;
        inv = 1.0f / rk[k];
        for (i = k + 1u; i <= rows; i++) {
            float *ri = a + i * w + kl - i; /* ri[j] is (i, j) */
            float l = ri[k] * inv;
            ri[k] = l;
            for (j = k + 1u; j <= last; j++) {
                ri[j] -= l * rk[j];
            }
        }
    }
    return 0;
}

void dmm_lu_band_solve(const float *lu, uint32_t n, uint32_t kl, uint32_t ku,
                       const uint16_t *piv, float *b)
{
    uint32_t w = DMM_LU_BAND_WIDTH(kl, ku);
    uint32_t k, i, j;
    /* forward: the row exchange and the multipliers of each step in turn */
    for (k = 0; k < n; k++) {
        uint32_t p = piv[k];
        uint32_t rows = dmm_lu_min(n - 1u, k + kl);
        if (p != k) {
            float t = b[k];
            b[k] = b[p];
            b[p] = t;
        }
        for (i = k + 1u; i <= rows; i++) {
            b[i] -= lu[i * w + kl + k - i] * b[k];
        }
    }
    for (k = n; k-- > 0;) {
        const float *rk = lu + k * w + kl - k;
        uint32_t last = dmm_lu_min(n - 1u, k + kl + ku);
        float s = b[k];
        for (j = k + 1u; j <= last; j++) {
            s -= rk[j] * b[j];
        }
        b[k] = s / rk[k];
    }
}
