/*
 * dmm_lu.c - LU with partial pivoting, right-looking, in place, on a
 * matrix stored by rows with a constant stride: dense (stride n) or band
 * (row i starting kl - i entries in).  One loop serves both; the reach
 * table (dmm_lu.h) stops each elimination step where the rows and
 * columns it would touch are known to hold only zeros.
 */
#include "dmm_lu.h"

#include <float.h>
#include <string.h>

#include "dmm_math.h"

/* max |a_i| as a bit pattern: with the sign bit cleared, the order of
 * IEEE floats is the order of their bits as integers, and any NaN sorts
 * above Inf (0x7F800000). */
static uint32_t dmm_lu_max_bits(const float *a, uint32_t len)
{
    uint32_t big = 0u, i;
    for (i = 0; i < len; i++) {
        uint32_t b;
        memcpy(&b, &a[i], sizeof b);
        b &= 0x7FFFFFFFu;
        big = b > big ? b : big;
    }
    return big;
}

static float dmm_lu_bits_float(uint32_t big)
{
    float out;
    if (big > 0x7F800000u) {
        big = 0x7FC00000u; /* some entry was NaN: say so with a quiet NaN */
    }
    memcpy(&out, &big, sizeof out);
    return out;
}

float dmm_lu_scale(const float *a, uint32_t len)
{
    return dmm_lu_bits_float(dmm_lu_max_bits(a, len));
}

static uint32_t dmm_lu_min(uint32_t a, uint32_t b)
{
    return a < b ? a : b;
}

/* The last row and the last column step k touches. */
static void dmm_lu_limits(const dmm_lu_shape *s, uint32_t k, uint32_t *row,
                          uint32_t *col)
{
    if (s->reach != 0) {
        *row = s->reach[DMM_LU_REACH_STRIDE * k];
        *col = s->reach[DMM_LU_REACH_STRIDE * k + 1u];
    } else {
        *row = dmm_lu_min(s->n - 1u, k + s->kl);
        *col = dmm_lu_min(s->n - 1u, k + s->ku);
    }
}

/* The whole storage at once (clearing only the rows' spans costs more in
 * bookkeeping than it saves), eight floats a pass: eight stores and three
 * instructions of loop on the M4F, 400 fewer a tick than newlib's memset
 * for the two clears of an 8-panel tick.  Kept a loop (not turned back
 * into a memset call) by GCC's no-tree-loop-distribute-patterns. */
void dmm_lu_zero(float *a, const dmm_lu_shape *s)
{
    dmm_lu_clear(a, s->len);
}

#if defined(__GNUC__) && !defined(__clang__)
__attribute__((optimize("no-tree-loop-distribute-patterns")))
#endif
void dmm_lu_clear(float *a, uint32_t n)
{
    uint32_t k;
    for (k = 0; k + 8u <= n; k += 8u) {
        a[k] = 0.0f;
        a[k + 1u] = 0.0f;
        a[k + 2u] = 0.0f;
        a[k + 3u] = 0.0f;
        a[k + 4u] = 0.0f;
        a[k + 5u] = 0.0f;
        a[k + 6u] = 0.0f;
        a[k + 7u] = 0.0f;
    }
    for (; k < n; k++) {
        a[k] = 0.0f;
    }
}

/* max |a_ij| over what the factorisation reads.  Dense storage is all
 * read: one flat scan.  A band holds more zeros than entries outside the
 * rows' spans, so it is scanned a span at a time. */
static float dmm_lu_matrix_scale(const float *a, const dmm_lu_shape *s)
{
    uint32_t i, big = 0u;
    if (s->offset == 0u) {
        return dmm_lu_bits_float(dmm_lu_max_bits(a, s->len));
    }
    for (i = 0; i < s->n; i++) {
        uint32_t first, last, row, b;
        if (s->reach != 0) {
            first = s->reach[DMM_LU_REACH_STRIDE * i + 2u];
        } else {
            first = i > s->kl ? i - s->kl : 0u;
        }
        dmm_lu_limits(s, i, &row, &last);
        b = dmm_lu_max_bits(a + i * s->stride + s->offset + first, last - first + 1u);
        big = b > big ? b : big;
    }
    return dmm_lu_bits_float(big);
}

/* Swaps columns k .. last of rows k and p, four a pass (a taken branch is
 * 2 to 4 cycles on the M4F, a third of a swap's cost one at a time). */
static inline void dmm_lu_swap(float *rk, float *rp, uint32_t k, uint32_t last)
{
    uint32_t j = k;
    for (; j + 3u <= last; j += 4u) {
        float t0 = rk[j], t1 = rk[j + 1u], t2 = rk[j + 2u], t3 = rk[j + 3u];
        rk[j] = rp[j];
        rk[j + 1u] = rp[j + 1u];
        rk[j + 2u] = rp[j + 2u];
        rk[j + 3u] = rp[j + 3u];
        rp[j] = t0;
        rp[j + 1u] = t1;
        rp[j + 2u] = t2;
        rp[j + 3u] = t3;
    }
    for (; j <= last; j++) {
        float t = rk[j];
        rk[j] = rp[j];
        rp[j] = t;
    }
}

/* The rows below the pivot, DMM_LU_GROUP at a time: each row's multiplier
 * l = a_ik / a_kk goes where a_ik was, then a_ij -= l a_kj for the m
 * columns j right of the pivot.  One pass over the pivot row serves the
 * whole group, its multipliers and row pointers held in registers: the
 * group's size is a constant in each expansion, so the loops over it
 * unroll.  The same operations on every entry, in the same order, as one
 * row at a time. */
#define DMM_LU_GROUP 8u
DMM_ALWAYS_INLINE void dmm_lu_group(float *first, uint32_t stride, const float *pivot_row,
                                    uint32_t m, float inv, const uint32_t count)
{
    float *r[DMM_LU_GROUP];
    float l[DMM_LU_GROUP] = {0.0f}; /* those past count are never read */
    uint32_t i, j;
    for (i = 0; i < count; i++) {
        r[i] = first + i * stride;
        l[i] = r[i][0] * inv;
        r[i][0] = l[i];
    }
    /* a group of fewer than eight rows: two columns a pass, half the
       loop's taken branches (2 to 4 cycles each on the M4F, a large share
       of a short column's cost; measured: 8 panels -1,200 cycles a tick
       for 1,500 instructions more, and for the full groups the same
       unrolling saved nothing).  Each entry gets the same one update in
       the same order */
    for (j = 1; count < DMM_LU_GROUP && j + 1u <= m; j += 2u) {
        float x = pivot_row[j - 1u], y = pivot_row[j];
        for (i = 0; i < count; i++) {
            r[i][j] = fmaf(-l[i], x, r[i][j]); /* one VFMS: a load, it, a store */
            r[i][j + 1u] = fmaf(-l[i], y, r[i][j + 1u]);
        }
    }
    for (; j <= m; j++) {
        float x = pivot_row[j - 1u];
        for (i = 0; i < count; i++) {
            r[i][j] = fmaf(-l[i], x, r[i][j]);
        }
    }
}

/* Eliminates below the pivot: rows of the group size while more remain,
 * then the rest.  first: (k + 1, k); pivot_row: (k, k + 1). */
DMM_ALWAYS_INLINE void dmm_lu_eliminate(float *first, uint32_t stride,
                                        const float *pivot_row, uint32_t m, float inv,
                                        uint32_t count)
{
    for (; count > DMM_LU_GROUP; count -= DMM_LU_GROUP) {
        dmm_lu_group(first, stride, pivot_row, m, inv, DMM_LU_GROUP);
        first += DMM_LU_GROUP * stride;
    }
    switch (count) {
    case 8: dmm_lu_group(first, stride, pivot_row, m, inv, 8u); break;
    case 7: dmm_lu_group(first, stride, pivot_row, m, inv, 7u); break;
    case 6: dmm_lu_group(first, stride, pivot_row, m, inv, 6u); break;
    case 5: dmm_lu_group(first, stride, pivot_row, m, inv, 5u); break;
    case 4: dmm_lu_group(first, stride, pivot_row, m, inv, 4u); break;
    case 3: dmm_lu_group(first, stride, pivot_row, m, inv, 3u); break;
    case 2: dmm_lu_group(first, stride, pivot_row, m, inv, 2u); break;
    case 1: dmm_lu_group(first, stride, pivot_row, m, inv, 1u); break;
    default: break;
    }
}

/* Partial pivoting's choice in column k, entry (i, j) at
 * a[i * stride + offset + j]: the first row of rows k .. last with the
 * largest magnitude there, which goes to *big. */
DMM_ALWAYS_INLINE uint32_t dmm_lu_pivot(const float *a, uint32_t stride, uint32_t offset,
                                        uint32_t k, uint32_t last, float *big)
{
    uint32_t i, p = k;
    float b = dmm_absf(a[k * stride + offset + k]);
    for (i = k + 1u; i <= last; i++) {
        float x = dmm_absf(a[i * stride + offset + k]);
        if (x > b) {
            b = x;
            p = i;
        }
    }
    *big = b;
    return p;
}

/* The pivot test: big = |pivot| must exceed thr and be finite (fails for
 * a tiny pivot, a NaN, or one that overflowed during the elimination).
 * A macro: as an inline function GCC laid out the band loop around it
 * less well (0.9 % more instructions in the 8-panel LU). */
#define DMM_LU_PIVOT_FAILS(big, thr) (!((big) > (thr)) || !((big) <= FLT_MAX))

/* A dense matrix of n rows, n a constant at each expansion, every entry
 * worked on (no reach table): the loops unroll completely, and the
 * bookkeeping that dominates at a few unknowns (limits, group set-up,
 * loop counters) goes.  The textbook elimination in the textbook order:
 * the factors are those of the general path below, which skips only
 * products with known zeros. */
DMM_ALWAYS_INLINE uint32_t dmm_lu_factor_fixed(float *a, uint16_t *piv, const uint32_t n)
{
    float thr = DMM_LU_PIVOT_TOL * dmm_lu_bits_float(dmm_lu_max_bits(a, n * n));
    uint32_t k;
    if (!dmm_isfinite(thr)) {
        return 1;
    }
#pragma GCC unroll 8
    for (k = 0; k < n; k++) {
        float *rk = a + k * n;
        float big;
        uint32_t p = dmm_lu_pivot(a, n, 0u, k, n - 1u, &big);
        if (DMM_LU_PIVOT_FAILS(big, thr)) {
            return k + 1u;
        }
        piv[k] = (uint16_t)p;
        dmm_lu_swap(rk, a + p * n, k, n - 1u);
        dmm_lu_group(rk + n + k, n, rk + k + 1u, n - 1u - k, 1.0f / rk[k], n - 1u - k);
    }
    return 0;
}

DMM_NOINLINE uint32_t dmm_lu_factor_small(float *a, uint32_t n, uint16_t *piv)
{
    switch (n) {
    case 1: return dmm_lu_factor_fixed(a, piv, 1u);
    case 2: return dmm_lu_factor_fixed(a, piv, 2u);
    case 3: return dmm_lu_factor_fixed(a, piv, 3u);
    case 4: return dmm_lu_factor_fixed(a, piv, 4u);
    case 5: return dmm_lu_factor_fixed(a, piv, 5u);
    case 6: return dmm_lu_factor_fixed(a, piv, 6u);
    default: return 0;
    }
}

uint32_t dmm_lu_factor(float *a, const dmm_lu_shape *s, uint16_t *piv)
{
    if (DMM_LU_SMALL > 0u && s->small) {
        return dmm_lu_factor_small(a, s->n, piv);
    }
    return dmm_lu_factor_at(a, s, piv, dmm_lu_matrix_scale(a, s));
}

uint32_t dmm_lu_factor_at(float *a, const dmm_lu_shape *s, uint16_t *piv, float scale)
{
    float thr;
    uint32_t k;

    if (DMM_LU_SMALL > 0u && s->small) { /* constant false without it: */
        return dmm_lu_factor_small(a, s->n, piv); /* the code is dropped */
    }
    thr = DMM_LU_PIVOT_TOL * scale;
    if (!dmm_isfinite(thr)) {
        return 1;
    }
    for (k = 0; k < s->n; k++) {
        uint32_t rows, last, p;
        float *rk = a + k * s->stride + s->offset; /* rk[j] is (k, j) */
        float big, inv;
        dmm_lu_limits(s, k, &rows, &last);
        p = dmm_lu_pivot(a, s->stride, s->offset, k, rows, &big);
        if (DMM_LU_PIVOT_FAILS(big, thr)) {
            return k + 1u;
        }
        piv[k] = (uint16_t)p;
        /* even when p == k: the same work whichever row wins, so that a
           factorisation costs the same every time (p == k swaps nothing) */
        dmm_lu_swap(rk, a + p * s->stride + s->offset, k, last);
        inv = 1.0f / rk[k];
        if (s->inv_diag != 0) {
            s->inv_diag[k] = inv;
        }
        dmm_lu_eliminate(rk + s->stride + k, s->stride, rk + k + 1u, last - k,
                         inv, rows - k);
    }
    return 0;
}

/* The solve for dmm_lu_factor_fixed's factors. */
DMM_ALWAYS_INLINE void dmm_lu_solve_fixed(const float *lu, const uint16_t *piv, float *b,
                                          const uint32_t n)
{
    uint32_t k, i, j;
#pragma GCC unroll 8
    for (k = 0; k < n; k++) {
        uint32_t p = piv[k];
        float bk = b[p];
        b[p] = b[k];
        b[k] = bk;
        for (i = k + 1u; i < n; i++) {
            b[i] = fmaf(-lu[i * n + k], bk, b[i]);
        }
    }
#pragma GCC unroll 8
    for (k = n; k-- > 0;) {
        const float *rk = lu + k * n;
        float sum = b[k];
        for (j = k + 1u; j < n; j++) {
            sum = fmaf(-rk[j], b[j], sum);
        }
        b[k] = sum / rk[k];
    }
}

DMM_NOINLINE void dmm_lu_solve_small(const float *lu, uint32_t n, const uint16_t *piv, float *b)
{
    switch (n) {
    case 1: dmm_lu_solve_fixed(lu, piv, b, 1u); break;
    case 2: dmm_lu_solve_fixed(lu, piv, b, 2u); break;
    case 3: dmm_lu_solve_fixed(lu, piv, b, 3u); break;
    case 4: dmm_lu_solve_fixed(lu, piv, b, 4u); break;
    case 5: dmm_lu_solve_fixed(lu, piv, b, 5u); break;
    case 6: dmm_lu_solve_fixed(lu, piv, b, 6u); break;
    default: break;
    }
}

/* b[i] -= col[i stride] bk for i < count, four at a time. */
DMM_ALWAYS_INLINE void dmm_lu_axpy_col(float *b, const float *col, uint32_t stride,
                                       float bk, uint32_t count)
{
    for (; count >= 4u; count -= 4u) {
        b[0] = fmaf(-col[0], bk, b[0]);
        b[1] = fmaf(-col[stride], bk, b[1]);
        b[2] = fmaf(-col[2u * stride], bk, b[2]);
        b[3] = fmaf(-col[3u * stride], bk, b[3]);
        b += 4;
        col += 4u * stride;
    }
    for (; count > 0u; count--) {
        b[0] = fmaf(-col[0], bk, b[0]);
        b++;
        col += stride;
    }
}

/* sum - r[0..count-1] . x[0..count-1] in the order of the plain loop,
 * four products a pass with immediate offsets. */
DMM_ALWAYS_INLINE float dmm_lu_dot_sub(float sum, const float *r, const float *x,
                                       uint32_t count)
{
    for (; count >= 4u; count -= 4u) {
        sum = fmaf(-r[0], x[0], sum);
        sum = fmaf(-r[1], x[1], sum);
        sum = fmaf(-r[2], x[2], sum);
        sum = fmaf(-r[3], x[3], sum);
        r += 4;
        x += 4;
    }
    for (; count > 0u; count--) {
        sum = fmaf(-r[0], x[0], sum);
        r++;
        x++;
    }
    return sum;
}

/* The general solve with the reach table (every Newton step's): the same
 * operations as dmm_lu_solve's loops, the reach read straight from the
 * table and the inverse pivots multiplied, with no test of either in the
 * loops. */
static void dmm_lu_solve_reach(const float *lu, const dmm_lu_shape *s, const uint16_t *piv,
                               float *b)
{
    const uint32_t n = s->n, stride = s->stride;
    const uint16_t *reach = s->reach;
    const float *inv = s->inv_diag;
    const float *diag = lu + s->offset; /* diag[k (stride + 1)] is (k, k) */
    uint32_t k;
    for (k = 0; k < n; k++) {
        uint32_t p = piv[k], rows = reach[DMM_LU_REACH_STRIDE * k];
        float bk = b[p]; /* the exchange, unconditional as in the factorisation */
        b[p] = b[k];
        b[k] = bk;
        dmm_lu_axpy_col(b + k + 1u, diag + k * (stride + 1u) + stride, stride, bk, rows - k);
    }
    for (k = n; k-- > 0;) {
        const float *rk = diag + k * (stride + 1u); /* rk[0] is (k, k) */
        uint32_t last = reach[DMM_LU_REACH_STRIDE * k + 1u];
        b[k] = dmm_lu_dot_sub(b[k], rk + 1, b + k + 1u, last - k) * inv[k];
    }
}

void dmm_lu_solve(const float *lu, const dmm_lu_shape *s, const uint16_t *piv, float *b)
{
    const uint32_t n = s->n, stride = s->stride;
    uint32_t k, rows, last;
    if (DMM_LU_SMALL > 0u && s->small) {
        dmm_lu_solve_small(lu, n, piv, b);
        return;
    }
    if (s->reach != 0 && s->inv_diag != 0) {
        dmm_lu_solve_reach(lu, s, piv, b);
        return;
    }
    /* forward: each step's row exchange and multipliers in turn */
    for (k = 0; k < n; k++) {
        uint32_t p = piv[k];
        float bk;
        dmm_lu_limits(s, k, &rows, &last);
        bk = b[p]; /* the exchange, unconditional as in the factorisation */
        b[p] = b[k];
        b[k] = bk;
        dmm_lu_axpy_col(b + k + 1u, lu + (k + 1u) * stride + s->offset + k, stride, bk,
                        rows - k);
    }
    for (k = n; k-- > 0;) {
        const float *rk = lu + k * stride + s->offset;
        dmm_lu_limits(s, k, &rows, &last);
        b[k] = s->inv_diag != 0
                   ? dmm_lu_dot_sub(b[k], rk + k + 1u, b + k + 1u, last - k) * s->inv_diag[k]
                   : dmm_lu_dot_sub(b[k], rk + k + 1u, b + k + 1u, last - k) / rk[k];
    }
}

/* From prof[3i] = first and prof[3i + 1] = last column of row i to the
 * reach of each step.  Step k touches the rows whose first column is at
 * most k: partial pivoting only exchanges such rows among themselves, and
 * eliminating gives every one of them a nonzero at column k.  Rows below
 * kl never qualify, so the scan for step k stops at k + kl.  Step k's
 * rows reach no further right than the furthest of them; their extents
 * only ever grow to that.  Both reaches are running maxima, and row k's
 * own entries are read before step k overwrites them.  Then each row's
 * first touched column: the first step whose rows include it. */
void dmm_lu_reach(uint16_t *prof, uint32_t n, uint32_t kl)
{
    const uint32_t w = DMM_LU_REACH_STRIDE;
    uint32_t k, i, row = 0u, col = 0u, seen = 0u; /* rows 0 .. seen-1 counted */
    for (k = 0; k < n; k++) {
        uint32_t top = dmm_lu_min(n - 1u, k + kl);
        row = row > k ? row : k;
        for (i = row + 1u; i <= top; i++) {
            if (prof[w * i] <= k) {
                row = i;
            }
        }
        for (; seen <= row; seen++) {
            uint32_t c = prof[w * seen + 1u];
            col = c > col ? c : col;
        }
        col = col > k ? col : k;
        prof[w * k] = (uint16_t)row;
        prof[w * k + 1u] = (uint16_t)col;
    }
    for (i = 0, k = 0; i < n; i++) {
        while (prof[w * k] < i) {
            k++;
        }
        prof[w * i + 2u] = (uint16_t)k;
    }
}
