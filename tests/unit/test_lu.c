/*
 * test_lu.c - dense LU with partial pivoting (core/dmm_lu.h).
 *
 * Solutions are checked against known x (b = A x formed in double) with
 * the classical error bounds of Gaussian elimination, evaluated for the
 * very factors the core produced:
 *   backward: the computed x solves (A + dA) x = b with
 *             |dA| <= gamma_3n |L||U|,  gamma_m = m u / (1 - m u),
 *             u = FLT_EPSILON / 2   (Higham, Accuracy and Stability, 9.4)
 *   forward:  |x - x_true| / |x_true| <= cond(A) (backward error + u)
 * with cond(A) from an inverse computed here in double.  Factor 2 margin.
 * Singular cases have failing columns known from linear algebra: with
 * partial pivoting the pivot of column k vanishes exactly when column k is
 * a combination of columns 0..k-1.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "dmm_lu.h"
#include "dmm_test.h"

/* The dense and band LU over their whole bandwidth (no reach table).  A
 * dense matrix of at most six rows takes the code written out for its
 * size, as a model's table does by default (dmm_lu_small_for); the
 * _general pair takes the general loops whatever the size. */
static uint32_t lu_factor(float *a, uint32_t n, uint16_t *piv)
{
    dmm_lu_shape sh = dmm_lu_dense(n, NULL);
    sh.small = dmm_lu_small_for(n);
    return dmm_lu_factor(a, &sh, piv);
}

static void lu_solve(const float *lu, uint32_t n, const uint16_t *piv, float *b)
{
    dmm_lu_shape sh = dmm_lu_dense(n, NULL);
    sh.small = dmm_lu_small_for(n);
    dmm_lu_solve(lu, &sh, piv, b);
}

static uint32_t lu_factor_general(float *a, uint32_t n, uint16_t *piv)
{
    dmm_lu_shape sh = dmm_lu_dense(n, NULL);
    return dmm_lu_factor(a, &sh, piv);
}

static void lu_solve_general(const float *lu, uint32_t n, const uint16_t *piv, float *b)
{
    dmm_lu_shape sh = dmm_lu_dense(n, NULL);
    dmm_lu_solve(lu, &sh, piv, b);
}

static uint32_t band_factor(float *a, uint32_t n, uint32_t kl, uint32_t ku,
                            uint16_t *piv)
{
    dmm_lu_shape sh = dmm_lu_band(n, kl, ku, NULL);
    return dmm_lu_factor(a, &sh, piv);
}

#define UROUND (0.5 * (double)FLT_EPSILON)
#define NMAX 40

static double gamma_m(int m)
{
    return m * UROUND / (1.0 - m * UROUND);
}

/* ------------------------------------------------ double references */

static double norm_inf_mat(const double *a, int n)
{
    double big = 0.0;
    int i, j;
    for (i = 0; i < n; i++) {
        double s = 0.0;
        for (j = 0; j < n; j++) s += fabs(a[i * n + j]);
        big = s > big ? s : big;
    }
    return big;
}

/* Infinity-norm condition number by Gauss-Jordan in double. */
static double cond_inf(const double *a, int n)
{
    static double w[NMAX * NMAX], inv[NMAX * NMAX];
    int i, j, k;
    memcpy(w, a, sizeof(double) * (size_t)(n * n));
    for (i = 0; i < n * n; i++) inv[i] = (i % (n + 1)) == 0 ? 1.0 : 0.0;
    for (k = 0; k < n; k++) {
        int p = k;
        for (i = k + 1; i < n; i++) if (fabs(w[i * n + k]) > fabs(w[p * n + k])) p = i;
        for (j = 0; j < n; j++) {
            double t = w[k * n + j]; w[k * n + j] = w[p * n + j]; w[p * n + j] = t;
            t = inv[k * n + j]; inv[k * n + j] = inv[p * n + j]; inv[p * n + j] = t;
        }
        for (i = 0; i < n; i++) {
            double l = w[i * n + k] / w[k * n + k];
            if (i == k) continue;
            for (j = 0; j < n; j++) {
                w[i * n + j] -= l * w[k * n + j];
                inv[i * n + j] -= l * inv[k * n + j];
            }
        }
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) inv[i * n + j] /= w[i * n + i];
    }
    return norm_inf_mat(a, n) * norm_inf_mat(inv, n);
}

/* || |L| |U| ||_inf of the packed factor (unit lower L, upper U). */
static double norm_abs_lu(const float *lu, int n)
{
    double big = 0.0;
    int i, j, k;
    for (i = 0; i < n; i++) {
        double s = 0.0;
        for (j = 0; j < n; j++) {
            double t = 0.0;
            for (k = 0; k <= (i < j ? i : j); k++) {
                double l = k == i ? 1.0 : fabs((double)lu[i * n + k]);
                t += l * fabs((double)lu[k * n + j]);
            }
            s += t;
        }
        big = s > big ? s : big;
    }
    return big;
}

/* ------------------------------------------------------ the checks */

typedef struct {
    int n;
    float a[NMAX * NMAX];
    double ad[NMAX * NMAX]; /* the same matrix, exactly */
    double x[NMAX];         /* known solution */
} lu_case;

static void set_matrix(lu_case *c, int n, const double *a)
{
    int k;
    c->n = n;
    for (k = 0; k < n * n; k++) {
        c->a[k] = (float)a[k];
        c->ad[k] = (double)c->a[k];
    }
}

/* Factors and solves case c; asserts the backward and forward bounds. */
static void check_solve(const lu_case *c)
{
    static float lu[NMAX * NMAX];
    uint16_t piv[NMAX];
    float b[NMAX];
    double bd[NMAX], xn = 0.0, xhn = 0.0, en = 0.0, rn = 0.0, lun, an, back;
    int n = c->n, i, j;
    for (i = 0; i < n; i++) {
        double s = 0.0;
        for (j = 0; j < n; j++) s += c->ad[i * n + j] * c->x[j];
        b[i] = (float)s;
        bd[i] = (double)b[i];
    }
    memcpy(lu, c->a, sizeof(float) * (size_t)(n * n));
    assert_int_equal(lu_factor(lu, (uint32_t)n, piv), 0);
    lu_solve(lu, (uint32_t)n, piv, b);
    for (i = 0; i < n; i++) {
        double r = bd[i];
        assert_true(isfinite(b[i]));
        for (j = 0; j < n; j++) r -= c->ad[i * n + j] * (double)b[j];
        rn = fabs(r) > rn ? fabs(r) : rn;
        xhn = fabs((double)b[i]) > xhn ? fabs((double)b[i]) : xhn;
        xn = fabs(c->x[i]) > xn ? fabs(c->x[i]) : xn;
        en = fabs((double)b[i] - c->x[i]) > en ? fabs((double)b[i] - c->x[i]) : en;
    }
    /* partial pivoting: every multiplier of L is at most 1 in magnitude */
    for (i = 0; i < n; i++) {
        for (j = 0; j < i; j++) assert_true(fabsf(lu[i * n + j]) <= 1.0f);
    }
    lun = norm_abs_lu(lu, n);
    an = norm_inf_mat(c->ad, n);
    back = gamma_m(3 * n) * lun / an; /* relative backward error bound */
    /* residual of the float solution, computed exactly enough in double */
    assert_close(rn, 0.0, 2.0 * gamma_m(3 * n) * lun * xhn, 0.0);
    assert_close(en, 0.0, 2.0 * cond_inf(c->ad, n) * (back + UROUND) * xn, 0.0);
}

static void random_vector(uint32_t *seed, double *x, int n)
{
    int k;
    for (k = 0; k < n; k++) x[k] = dmm_test_uniform(seed, -1.0, 1.0);
}

/* R + n P: U(-1,1) entries plus n on a random permutation, so that
 * partial pivoting must exchange rows, with cond_inf ~ 3. */
static void test_random_permuted(void **state)
{
    static lu_case c;
    static double a[NMAX * NMAX];
    uint32_t seed = 99u;
    int n, k, perm[NMAX];
    (void)state;
    for (n = 1; n <= NMAX; n++) {
        for (k = 0; k < n; k++) perm[k] = k;
        for (k = n - 1; k > 0; k--) {
            int j = (int)dmm_test_uniform(&seed, 0.0, (double)(k + 1));
            int t = perm[k]; perm[k] = perm[j]; perm[j] = t;
        }
        random_vector(&seed, a, n * n);
        for (k = 0; k < n; k++) a[k * n + perm[k]] += (double)n;
        set_matrix(&c, n, a);
        random_vector(&seed, c.x, n);
        check_solve(&c);
    }
}

/* Plain U(-1,1) matrices: condition numbers up to ~1e3 here, the bounds
 * follow with it. */
static void test_random_dense(void **state)
{
    static lu_case c;
    static double a[NMAX * NMAX];
    uint32_t seed = 7u;
    int n;
    (void)state;
    for (n = 1; n <= NMAX; n += 3) {
        random_vector(&seed, a, n * n);
        set_matrix(&c, n, a);
        random_vector(&seed, c.x, n);
        check_solve(&c);
    }
}

/* The textbook elimination, one row at a time, in float: a_ik *= 1/a_kk,
 * then a_ij -= a_ik a_kj (one fused multiply-add, as the core), row by row.  The core eliminates up to eight
 * rows in one pass over the pivot row, and up to six rows with code
 * unrolled for the size (dmm_lu_small.c); both must do the same operations on every
 * entry in the same order, so their factors equal these exactly. */
static void plain_factor(float *a, int n, uint16_t *piv)
{
    int k, i, j;
    for (k = 0; k < n; k++) {
        int p = k;
        float inv;
        for (i = k + 1; i < n; i++) {
            if (fabsf(a[i * n + k]) > fabsf(a[p * n + k])) p = i;
        }
        piv[k] = (uint16_t)p;
        for (j = k; j < n; j++) {
            float t = a[k * n + j];
            a[k * n + j] = a[p * n + j];
            a[p * n + j] = t;
        }
        inv = 1.0f / a[k * n + k];
        for (i = k + 1; i < n; i++) {
            float l = a[i * n + k] * inv;
            a[i * n + k] = l;
            for (j = k + 1; j < n; j++) a[i * n + j] = fmaf(-l, a[k * n + j], a[i * n + j]);
        }
    }
}

/* The textbook solve with plain_factor's factors: the exchanges and L
 * forward, then U backward, each sum in column order. */
static void plain_solve(const float *lu, int n, const uint16_t *piv, float *b)
{
    int k, j;
    for (k = 0; k < n; k++) {
        float t = b[piv[k]];
        b[piv[k]] = b[k];
        b[k] = t;
        for (j = k + 1; j < n; j++) b[j] = fmaf(-lu[j * n + k], b[k], b[j]);
    }
    for (k = n - 1; k >= 0; k--) {
        float sum = b[k];
        for (j = k + 1; j < n; j++) sum = fmaf(-lu[k * n + j], b[j], sum);
        b[k] = sum / lu[k * n + k];
    }
}

/* Every row count below a pivot from 0 to NMAX - 1, so every group size
 * and the groups of eight before the rest, and every unrolled size:
 * == on every factor and pivot. */
static void test_grouped_elimination_is_exact(void **state)
{
    static float a[NMAX * NMAX], ref[NMAX * NMAX];
    static double d[NMAX * NMAX];
    float b[NMAX], rb[NMAX];
    uint16_t piv[NMAX], rpiv[NMAX];
    uint32_t seed = 31u;
    int n, k;
    (void)state;
    for (n = 1; n <= NMAX; n++) {
        random_vector(&seed, d, n * n);
        for (k = 0; k < n * n; k++) a[k] = ref[k] = (float)d[k];
        assert_int_equal(lu_factor(a, (uint32_t)n, piv), 0);
        plain_factor(ref, n, rpiv);
        for (k = 0; k < n; k++) assert_int_equal(piv[k], rpiv[k]);
        for (k = 0; k < n * n; k++) {
            assert_true(isfinite(a[k]));
            assert_true(a[k] == ref[k]);
        }
        random_vector(&seed, d, n);
        for (k = 0; k < n; k++) b[k] = rb[k] = (float)d[k];
        lu_solve(a, (uint32_t)n, piv, b);
        plain_solve(ref, n, rpiv, rb);
        for (k = 0; k < n; k++) {
            assert_true(isfinite(b[k]));
            assert_true(b[k] == rb[k]);
        }
    }
}

/* The sizes written out (1 to 6) against the general loops on the same
 * matrices: the same pivots, factors and solution, bit for bit (the
 * general solve divides by the pivots when it is given no inverses, as
 * the written-out one does; the tick's multiplies by the inverses, which
 * differs in the last bit: tests/cli/test_lu_small.sh).  And the entry
 * points' identities: one per size, NULL outside 1 .. 6. */
static void test_small_path_equals_general(void **state)
{
    float a[36], g[36], b[6], gb[6];
    double d[36];
    uint16_t piv[6], gpiv[6];
    uint32_t seed = 77u, n, k, rep;
    (void)state;
    assert_null(dmm_lu_small_for(0u));
    assert_null(dmm_lu_small_for(7u));
    for (n = 1u; n <= 6u; n++) {
        const dmm_lu_small *l = dmm_lu_small_for(n);
        assert_non_null(l);
        assert_int_equal(l->tag, DMM_LU_SMALL_TAG);
        assert_int_equal(l->n, n);
        for (rep = 0u; rep < 20u; rep++) {
            random_vector(&seed, d, (int)(n * n));
            for (k = 0; k < n * n; k++) a[k] = g[k] = (float)d[k];
            assert_int_equal(lu_factor(a, n, piv), lu_factor_general(g, n, gpiv));
            assert_memory_equal(piv, gpiv, n * sizeof piv[0]);
            assert_memory_equal(a, g, n * n * sizeof a[0]);
            random_vector(&seed, d, (int)n);
            for (k = 0; k < n; k++) b[k] = gb[k] = (float)d[k];
            lu_solve(a, n, piv, b);
            lu_solve_general(g, n, gpiv, gb);
            assert_memory_equal(b, gb, n * sizeof b[0]);
        }
    }
}

/* [[K, G], [G', 0]]: K = M M' + I (6x6, SPD), G 6x2 of full rank; the
 * zero block is the shape of the constrained Jacobian. */
static void test_saddle_point(void **state)
{
    static lu_case c;
    double m[36], a[64];
    uint32_t seed = 5u;
    int i, j, k;
    (void)state;
    random_vector(&seed, m, 36);
    memset(a, 0, sizeof a);
    for (i = 0; i < 6; i++) {
        for (j = 0; j < 6; j++) {
            double s = i == j ? 1.0 : 0.0;
            for (k = 0; k < 6; k++) s += m[i * 6 + k] * m[j * 6 + k];
            a[i * 8 + j] = s;
        }
        for (j = 6; j < 8; j++) {
            a[i * 8 + j] = a[j * 8 + i] = dmm_test_uniform(&seed, -3.0, 3.0);
        }
    }
    set_matrix(&c, 8, a);
    random_vector(&seed, c.x, 8);
    check_solve(&c);
}

/* Zeros on the diagonal: nothing works without row exchanges. */
static void test_needs_row_exchange(void **state)
{
    static lu_case c;
    static const double swap2[4] = {0.0, 1.0, 1.0, 0.0};
    static const double zero3[9] = {0.0, 2.0, 1.0, 1.0, 1.0, 1.0, 4.0, 0.0, 3.0};
    float lu[4] = {0.0f, 1.0f, 1.0f, 0.0f};
    float b[2] = {3.0f, -7.0f};
    uint16_t piv[2];
    (void)state;
    assert_int_equal(lu_factor(lu, 2, piv), 0);
    assert_int_equal(piv[0], 1);
    lu_solve(lu, 2, piv, b);
    assert_true(b[0] == -7.0f && b[1] == 3.0f); /* exact: a permutation */
    set_matrix(&c, 2, swap2);
    c.x[0] = 0.25;
    c.x[1] = -8.5;
    check_solve(&c);
    set_matrix(&c, 3, zero3);
    c.x[0] = 1.0;
    c.x[1] = -2.0;
    c.x[2] = 3.0;
    check_solve(&c);
}

/* The failing column of a (n <= 4), from both the unrolled small path
 * and the general loop: the second factors a padded with an identity
 * block, [[a, 0], [0, I]], of more than six rows, which fails at
 * the same column (the identity's pivots, 1, pass whenever a's scale is
 * at least 1, as in every case here).  The two must agree. */
#define PAD 7
static uint32_t factor_of(const float *a, uint32_t n)
{
    float lu[16], big[(4 + PAD) * (4 + PAD)];
    uint16_t piv[4 + PAD];
    uint32_t m = n + PAD, i, j, small, general;
    memcpy(lu, a, sizeof(float) * n * n);
    small = lu_factor(lu, n, piv);
    for (i = 0; i < m; i++) {
        for (j = 0; j < m; j++) {
            big[i * m + j] = i < n && j < n ? a[i * n + j] : (i == j ? 1.0f : 0.0f);
        }
    }
    general = lu_factor(big, m, piv);
    assert_int_equal(small, general);
    memcpy(lu, a, sizeof(float) * n * n);
    assert_int_equal(lu_factor_general(lu, n, piv), small);
    return small;
}

static void test_singular_reports_column(void **state)
{
    /* rows 2 and 3 equal; columns 0..2 independent: column 3 fails */
    static const float rows[16] = {2, 1, 0, 3, 1, 3, 1, 0, 1, 3, 1, 0, 0, 1, 2, 1};
    /* column 1 zero */
    static const float zcol[9] = {1, 0, 2, 3, 0, 1, 2, 0, 5};
    /* column 2 = column 0 + column 1 (inexact 1/1.75 in the elimination) */
    static const float dep[9] = {1, 2, 3, 4, 1, 5, 2, 2, 4};
    static const float zero[4] = {0, 0, 0, 0};
    (void)state;
    assert_int_equal(factor_of(rows, 4), 4);
    assert_int_equal(factor_of(zcol, 3), 2);
    assert_int_equal(factor_of(dep, 3), 3);
    assert_int_equal(factor_of(zero, 2), 1);
    assert_int_equal(factor_of(zero, 1), 1);
}

/* The documented threshold: a pivot passes above 1e-6 max|a|. */
static void test_pivot_threshold(void **state)
{
    float ok[4] = {1.0f, 0.0f, 0.0f, 1e-5f};
    float bad[4] = {1.0f, 0.0f, 0.0f, 1e-7f};
    (void)state;
    assert_int_equal(factor_of(ok, 2), 0);
    assert_int_equal(factor_of(bad, 2), 2);
}

/* The pivot test's second look in the units of a muscle's Jacobian
 * (dmm_lu.h, dmm_lu_units): unknowns u0, u1 (mm) and a multiplier (the
 * panel's lam = 2), stiffnesses of 1e-3 and 2e-3 N/mm against gradients
 * of 3,000 and 1,000 mm^2.  The pivot of u1 is 2e-3, under 1e-6 of the
 * largest entry (3e-3): one scale for the whole matrix calls it singular,
 * its own block's (the stiffness, 2e-3) does not, and the solution is the
 * one double precision gives.  A matrix that is singular (u1 in no
 * equation; u0 - u1 free of stiffness and volume) still fails. */
static float lu_units_factor(float *a, float k_scale, float g_scale, int with_units)
{
    static dmm_panel panel;
    dmm_lu_shape sh = dmm_lu_dense(3u, NULL);
    dmm_lu_units u;
    uint16_t piv[3];
    panel.lam = 2;
    u.panel = &panel;
    u.n_panels = 1u;
    u.k_scale = k_scale;
    u.g_scale = g_scale;
    return (float)dmm_lu_factor_at(a, &sh, piv, g_scale, with_units ? &u : NULL);
}

static void test_pivot_units(void **state)
{
    static const float a0[9] = {1e-3f, 0.0f, 3000.0f, 0.0f, 2e-3f, 1000.0f, 3000.0f, 1000.0f, 0.0f};
    static const float zero_col[9] = {1e-3f, 0.0f, 3000.0f, 0.0f, 0.0f, 0.0f, 3000.0f, 0.0f, 0.0f};
    static const float free_mode[9] = {1e-3f, 1e-3f, 3000.0f, 1e-3f, 1e-3f, 3000.0f,
                                       3000.0f, 3000.0f, 0.0f};
    const double b[3] = {1.0, -2.0, 0.5};
    double det, x[3], ad[9];
    float a[9], bf[3];
    dmm_lu_shape sh = dmm_lu_dense(3u, NULL);
    static dmm_panel panel;
    dmm_lu_units u;
    uint16_t piv[3];
    int i;
    (void)state;
    memcpy(a, a0, sizeof a);
    assert_int_equal((int)lu_units_factor(a, 2e-3f, 3000.0f, 0), 2); /* one scale: column 1 */
    memcpy(a, a0, sizeof a);
    panel.lam = 2;
    u.panel = &panel;
    u.n_panels = 1u;
    u.k_scale = 2e-3f;
    u.g_scale = 3000.0f;
    assert_int_equal((int)dmm_lu_factor_at(a, &sh, piv, 3000.0f, &u), 0);
    for (i = 0; i < 3; i++) {
        bf[i] = (float)b[i];
    }
    dmm_lu_solve(a, &sh, piv, bf);
    /* Cramer's rule in double */
    for (i = 0; i < 9; i++) {
        ad[i] = (double)a0[i];
    }
#define DET3(m) ((m)[0] * ((m)[4] * (m)[8] - (m)[5] * (m)[7]) - \
                 (m)[1] * ((m)[3] * (m)[8] - (m)[5] * (m)[6]) + \
                 (m)[2] * ((m)[3] * (m)[7] - (m)[4] * (m)[6]))
    det = DET3(ad);
    for (i = 0; i < 3; i++) {
        double c[9];
        int r;
        memcpy(c, ad, sizeof c);
        for (r = 0; r < 3; r++) {
            c[r * 3 + i] = b[r];
        }
        x[i] = DET3(c) / det;
        assert_close((double)bf[i], x[i], 1e-6, 1e-4);
    }
#undef DET3
    memcpy(a, zero_col, sizeof a);
    assert_int_equal((int)lu_units_factor(a, 1e-3f, 3000.0f, 1), 2);
    memcpy(a, free_mode, sizeof a);
    assert_true(lu_units_factor(a, 1e-3f, 3000.0f, 1) != 0.0f);
    /* no second look when the stiffness is nothing beside the gradients */
    memcpy(a, a0, sizeof a);
    assert_int_equal((int)lu_units_factor(a, 1e-10f, 3000.0f, 1), 2);
}

static void test_nonfinite_entries(void **state)
{
    static const float vals[3] = {NAN, INFINITY, -INFINITY};
    float a[9] = {4, 1, 0, 1, 4, 1, 0, 1, 4};
    int v, pos;
    (void)state;
    assert_int_equal(factor_of(a, 3), 0);
    for (v = 0; v < 3; v++) {
        for (pos = 0; pos < 9; pos += 4) { /* first, middle, last entry */
            float b[9];
            memcpy(b, a, sizeof b);
            b[pos] = vals[v];
            assert_true(factor_of(b, 3) != 0u);
        }
    }
}

/* Finite entries whose elimination overflows: U11 = -3e38 - 1.5 * 3e38
 * is -Inf in float.  The pivot test must catch it (it once let Inf through
 * and the solve returned a wrong finite answer). */
static void test_overflow_during_elimination(void **state)
{
    float a[4] = {2e38f, 3e38f, 3e38f, -3e38f};
    float band[2 * 4] = {0};
    uint16_t piv[2];
    (void)state;
    assert_true(lu_factor(a, 2, piv) != 0u);
    /* the same matrix in band storage, kl = ku = 1 (width 4) */
    band[DMM_LU_BAND_INDEX(0u, 0u, 1u, 1u)] = 2e38f;
    band[DMM_LU_BAND_INDEX(0u, 1u, 1u, 1u)] = 3e38f;
    band[DMM_LU_BAND_INDEX(1u, 0u, 1u, 1u)] = 3e38f;
    band[DMM_LU_BAND_INDEX(1u, 1u, 1u, 1u)] = -3e38f;
    assert_true(band_factor(band, 2, 1, 1, piv) != 0u);
}

static void test_scale(void **state)
{
    static const float mixed[4] = {1.0f, -5.0f, 3.0f, -0.0f};
    static const float nan_mid[3] = {1.0f, NAN, 7.0f};
    static const float nan_last[3] = {9.0f, 7.0f, NAN};
    static const float inf_mid[3] = {1.0f, -INFINITY, 2.0f};
    static const float inf_nan[2] = {INFINITY, NAN};
    (void)state;
    assert_true(dmm_lu_scale(mixed, 4) == 5.0f);
    assert_true(dmm_lu_scale(mixed, 1) == 1.0f);
    assert_true(dmm_lu_scale(mixed + 3, 1) == 0.0f);
    assert_true(dmm_lu_scale(mixed, 0) == 0.0f);
    assert_true(isnan(dmm_lu_scale(nan_mid, 3)));
    assert_true(isnan(dmm_lu_scale(nan_last, 3)));
    assert_true(dmm_lu_scale(inf_mid, 3) == INFINITY);
    assert_true(isnan(dmm_lu_scale(inf_nan, 2)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_permuted),
        cmocka_unit_test(test_random_dense),
        cmocka_unit_test(test_grouped_elimination_is_exact),
        cmocka_unit_test(test_small_path_equals_general),
        cmocka_unit_test(test_saddle_point),
        cmocka_unit_test(test_needs_row_exchange),
        cmocka_unit_test(test_singular_reports_column),
        cmocka_unit_test(test_pivot_threshold),
        cmocka_unit_test(test_pivot_units),
        cmocka_unit_test(test_nonfinite_entries),
        cmocka_unit_test(test_overflow_during_elimination),
        cmocka_unit_test(test_scale),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
