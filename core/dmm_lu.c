/*
 * dmm_lu.c - LU with partial pivoting, right-looking, in place, on a
 * matrix stored by rows with a constant stride: dense (stride n) or band
 * (row i starting kl - i entries in).  One loop serves both; the reach
 * table (dmm_lu.h) stops each elimination step where the rows and
 * columns it would touch are known to hold only zeros.
 */
#include "dmm_lu.h"

#include "dmm_lu_kernel.h"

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

uint32_t dmm_lu_factor(float *a, const dmm_lu_shape *s, uint16_t *piv)
{
    if (DMM_LU_SMALL > 0u && s->small != 0) {
        return s->small->factor(a, piv);
    }
    return dmm_lu_factor_at(a, s, piv, dmm_lu_matrix_scale(a, s), 0);
}

/* Whether unknown i is a multiplier (an equation i a constraint). */
static int dmm_lu_is_multiplier(const dmm_lu_units *u, uint32_t i)
{
    uint32_t q;
    for (q = 0; q < u->n_panels; q++) {
        if (u->panel[q].lam == (int16_t)i) {
            return 1;
        }
    }
    return 0;
}

/* The second look of dmm_lu_factor_at (dmm_lu.h): the pivot big, of the
 * row at position p at step k, against the scale of its block.  The row's
 * equation is found by undoing the exchanges of steps k - 1 .. 0. */
DMM_NOINLINE int dmm_lu_units_pass(const dmm_lu_units *u, const uint16_t *piv, uint32_t k,
                             uint32_t p, float big)
{
    uint32_t r = p, j = k;
    int row_c, col_m;
    float sc;
    while (j-- > 0u) {
        if (r == j) {
            r = piv[j];
        } else if (r == piv[j]) {
            r = j;
        }
    }
    row_c = dmm_lu_is_multiplier(u, r);
    col_m = dmm_lu_is_multiplier(u, k);
    if (row_c != col_m) {
        sc = u->g_scale;
    } else if (row_c) {
        sc = u->g_scale * (u->g_scale / u->k_scale);
    } else {
        sc = u->k_scale;
    }
    /* fails for a NaN or Inf scale or pivot, and where the stiffness is
       nothing beside the gradients (k_scale 0): beyond 1e12 between the
       two blocks' units there is no second look */
    return !DMM_LU_PIVOT_FAILS(big, DMM_LU_PIVOT_TOL * sc) && dmm_isfinite(sc) &&
           u->k_scale > DMM_LU_PIVOT_TOL * DMM_LU_PIVOT_TOL * u->g_scale;
}

uint32_t dmm_lu_factor_at(float *a, const dmm_lu_shape *s, uint16_t *piv, float scale,
                          const dmm_lu_units *units)
{
    float thr;
    uint32_t k;

    if (DMM_LU_SMALL > 0u && s->small != 0) { /* dmm_lu_small.c's code */
        return s->small->factor(a, piv);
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
        if (DMM_LU_PIVOT_FAILS(big, thr) &&
            (units == 0 || !dmm_lu_units_pass(units, piv, k, p, big))) {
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
    if (DMM_LU_SMALL > 0u && s->small != 0) {
        s->small->solve(lu, piv, b);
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
