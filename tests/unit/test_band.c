/*
 * test_band.c - the band LU with partial pivoting against known solutions
 * and against the dense LU, and a many-panel muscle stepped with a band
 * Jacobian against the same muscle with a dense one; the reach table
 * against the LU without it, and the Jacobian's sparsity pattern against
 * the entries assembly actually writes.
 */
#include <math.h>
#include <string.h>

#include "dmm_assemble.h"
#include "dmm_lu.h"
#include "dmm_step.h"
#include "dmm_test.h"

/* The band LU over its whole bandwidth (no reach table). */
static uint32_t band_factor(float *a, uint32_t n, uint32_t kl, uint32_t ku,
                            uint16_t *piv)
{
    dmm_lu_shape sh = dmm_lu_band(n, kl, ku, NULL);
    return dmm_lu_factor(a, &sh, piv);
}

static void band_solve(const float *lu, uint32_t n, uint32_t kl, uint32_t ku,
                       const uint16_t *piv, float *b)
{
    dmm_lu_shape sh = dmm_lu_band(n, kl, ku, NULL);
    dmm_lu_solve(lu, &sh, piv, b);
}

#define BAND_NMAX 60

static float band_a[BAND_NMAX * (3 * 8 + 1)];
static double band_full[BAND_NMAX][BAND_NMAX];

/* A random band matrix (kl = ku = b) in band storage and in full. */
static void band_random(uint32_t n, uint32_t b, uint32_t *seed, int zero_diag)
{
    uint32_t i, j;
    memset(band_a, 0, sizeof band_a);
    memset(band_full, 0, sizeof band_full);
    for (i = 0; i < n; i++) {
        for (j = i >= b ? i - b : 0; j <= i + b && j < n; j++) {
            double x = dmm_test_uniform(seed, -1.0, 1.0);
            if (i == j) {
                x = zero_diag ? 0.0 : x + 4.0 * (x < 0 ? -1.0 : 1.0);
            }
            band_full[i][j] = x;
            band_a[DMM_LU_BAND_INDEX(i, j, b, b)] = (float)x;
        }
    }
}

/* x_true in [1, 2], b = A x_true in double; the float solve within
 * n * 64 eps of the solution (the matrices are diagonally dominant or
 * well-pivoted; growth stays small). */
static void band_check_solve(uint32_t n, uint32_t b, double tol)
{
    static uint16_t piv[BAND_NMAX];
    double x[BAND_NMAX];
    float rhs[BAND_NMAX];
    uint32_t i, j, seed = 12345u + n;
    for (i = 0; i < n; i++) {
        x[i] = dmm_test_uniform(&seed, 1.0, 2.0);
    }
    for (i = 0; i < n; i++) {
        double s = 0.0;
        for (j = 0; j < n; j++) {
            s += band_full[i][j] * x[j];
        }
        rhs[i] = (float)s;
    }
    assert_int_equal(band_factor(band_a, n, b, b, piv), 0);
    band_solve(band_a, n, b, b, piv, rhs);
    for (i = 0; i < n; i++) {
        assert_close(rhs[i], x[i], tol, 0.0);
    }
}

static void test_band_diagonally_dominant(void **state)
{
    uint32_t n, b, seed = 7u;
    (void)state;
    for (n = 1; n <= BAND_NMAX; n += 7) {
        for (b = 0; b <= 8 && b < n; b += 2) {
            band_random(n, b, &seed, 0);
            band_check_solve(n, b, 1e-5);
        }
    }
}

/* Zeros on the diagonal: nothing works without row exchanges, and the
 * exchanged rows' fill-in must land in the kl extra upper diagonals. */
static void test_band_needs_pivoting(void **state)
{
    uint32_t seed = 99u;
    (void)state;
    band_random(40, 3, &seed, 1);
    band_check_solve(40, 3, 1e-3);
}

/* A band without lower diagonals (kl = 0) has offset 0 like dense
 * storage, but not its stride: small as it is, it must not take the
 * dense LU's unrolled path (which once tested the offset alone and read
 * it as an n x n matrix).  Upper bidiagonal, 4 x 4: x from b exactly. */
static void test_band_no_lower_diagonal(void **state)
{
    /* row i: (i, i) = 2, (i, i + 1) = 1; width 2 kl + ku + 1 = 2 */
    float a[4 * 2];
    float b[4] = {3.0f, 3.0f, 3.0f, 2.0f}; /* A [1 1 1 1]' */
    uint16_t piv[4];
    uint32_t i;
    (void)state;
    memset(a, 0, sizeof a);
    for (i = 0; i < 4u; i++) {
        a[DMM_LU_BAND_INDEX(i, i, 0u, 1u)] = 2.0f;
        if (i + 1u < 4u) a[DMM_LU_BAND_INDEX(i, i + 1u, 0u, 1u)] = 1.0f;
    }
    assert_int_equal(band_factor(a, 4, 0, 1, piv), 0);
    band_solve(a, 4, 0, 1, piv, b);
    for (i = 0; i < 4u; i++) {
        assert_true(b[i] == 1.0f);
    }
}

static void test_band_singular(void **state)
{
    static uint16_t piv[BAND_NMAX];
    uint32_t seed = 3u, j;
    (void)state;
    band_random(20, 2, &seed, 0);
    for (j = 8; j <= 12; j++) { /* row 10 = 0: singular at column 10 or before */
        band_a[DMM_LU_BAND_INDEX(10u, j, 2u, 2u)] = 0.0f;
    }
    assert_true(band_factor(band_a, 20, 2, 2, piv) != 0u);
    band_random(20, 2, &seed, 0);
    band_a[DMM_LU_BAND_INDEX(5u, 5u, 2u, 2u)] = NAN;
    assert_true(band_factor(band_a, 20, 2, 2, piv) != 0u);
}

/* ------------------------------------------------------------- a muscle */

#define BAND_PANELS 16
static float band_xy[2 * (2 * BAND_PANELS + 3)];
static uint8_t band_fixed[2 * (2 * BAND_PANELS + 3)];
static dmm_desc_bar band_bars[4 * BAND_PANELS + 4];
static dmm_desc_panel band_panels[BAND_PANELS];

/* Uni-pinnate: bottom sheath nodes 2k, top sheath nodes 2k+1, a tendon. */
static dmm_desc band_muscle(uint8_t jacobian)
{
    dmm_desc d = dmm_desc_default();
    uint32_t k, nb = 0, nn = 2u * BAND_PANELS + 3u;
    memset(band_fixed, 0, sizeof band_fixed);
    for (k = 0; k <= BAND_PANELS; k++) {
        band_xy[4 * k] = 2.5f * (float)k;
        band_xy[4 * k + 1] = 0.0f;
        band_xy[4 * k + 2] = 2.5f * (float)k + 10.0f;
        band_xy[4 * k + 3] = 5.0f + 0.05f * (float)k;
        band_bars[nb++] = (dmm_desc_bar){{(uint16_t)(2 * k), (uint16_t)(2 * k + 1)}, 1, 3.0f, 3.0f};
        band_fixed[4 * k] = band_fixed[4 * k + 1] = 1; /* origin aponeurosis on bone */
        if (k < BAND_PANELS) {
            band_bars[nb++] = (dmm_desc_bar){{(uint16_t)(2 * k), (uint16_t)(2 * k + 2)}, 2, 0.2f, 8.0f};
            band_bars[nb++] = (dmm_desc_bar){{(uint16_t)(2 * k + 1), (uint16_t)(2 * k + 3)}, 2, 0.2f, 8.0f};
            band_panels[k] = (dmm_desc_panel){{(uint16_t)(2 * k), (uint16_t)(2 * k + 1),
                                               (uint16_t)(2 * k + 2), (uint16_t)(2 * k + 3)}};
        }
    }
    band_xy[2 * (nn - 1)] = band_xy[4 * BAND_PANELS + 2] + 20.0f;
    band_xy[2 * (nn - 1) + 1] = band_xy[4 * BAND_PANELS + 3];
    band_bars[nb++] = (dmm_desc_bar){{(uint16_t)(nn - 2), (uint16_t)(nn - 1)}, 3, 1.0f, 4.0f};
    band_fixed[2 * (nn - 1)] = band_fixed[2 * (nn - 1) + 1] = 1;
    d.n_nodes = nn;
    d.n_bars = nb;
    d.n_panels = BAND_PANELS;
    d.xy = band_xy;
    d.fixed = band_fixed;
    d.force = NULL;
    d.bar = band_bars;
    d.panel = band_panels;
    d.mat = dmm_material_default();
    d.mat.insertion = (int32_t)(nn - 1);
    d.jacobian = jacobian;
    return d;
}

static dmm_model_store band_store[2];
static dmm_test_storage band_mem[2];

static void test_band_muscle_matches_dense(void **state)
{
    dmm_model m[2];
    dmm_instance s[2];
    dmm_settings c = dmm_settings_default(0.002f);
    dmm_desc d = dmm_desc_default();
    uint32_t k, i, q;
    (void)state;
    for (i = 0; i < 2; i++) {
        d = band_muscle((uint8_t)(i + 1u));
        assert_int_equal(dmm_build(&d, &band_store[i], &m[i], NULL), DMM_BUILD_OK);
    }
    assert_int_equal(m[0].jac_kind, DMM_JAC_DENSE);
    assert_int_equal(m[1].jac_kind, DMM_JAC_BAND);
    /* the ordering keeps the band narrow: a few nodes' DOFs plus a multiplier */
    assert_true(m[1].band <= 8u);
    assert_true(2u * m[1].jac_len <= m[0].jac_len);
    for (i = 0; i < 2; i++) {
        dmm_test_init(&s[i], &m[i], &c, &band_mem[i]);
    }
    for (k = 1; k <= 60; k++) {
        float a = k < 40 ? (float)k / 40.0f : 1.0f;
        for (i = 0; i < 2; i++) {
            if (dmm_step(&s[i], a) != DMM_OK) {
                print_error("step %u (%s): outcome %d, residual %g N\n", (unsigned)k,
                            i ? "band" : "dense", s[i].info.outcome, (double)s[i].info.residual);
                fail();
            }
        }
        /* two LUs of the same system differ by rounding only */
        for (q = 0; q < 2u * m[0].n_nodes; q++) {
            assert_close(s[1].u[q], s[0].u[q], 2e-6, 2e-5);
        }
        assert_close(s[1].out.muscle_force, s[0].out.muscle_force, 1e-5, 2e-5);
    }
    assert_true(s[0].out.muscle_force > 1.0f); /* the muscle did pull */
}


/* ------------------------------------------------------------ the reach */

#define REACH_N 48

/* A sparse matrix as a finite-element one is: a sum of small dense blocks
 * over random index sets (at most 5 indices, spread at most b), with
 * random values, or zeros on the diagonal; prof gets each row's first and
 * last column. */
static void reach_random(float *dense, uint16_t *prof, uint32_t n, uint32_t b,
                         uint32_t *seed, int zero_diag)
{
    uint32_t e, i, j, k;
    memset(dense, 0, sizeof(float) * n * n);
    for (i = 0; i < n; i++) {
        prof[3 * i] = prof[3 * i + 1] = (uint16_t)i;
        dense[i * n + i] = zero_diag ? 0.0f : (float)dmm_test_uniform(seed, 4.0, 5.0);
    }
    for (e = 0; e < n; e++) {
        uint32_t idx[5], lo = e, m = 1u + (uint32_t)dmm_test_uniform(seed, 1.0, 4.999);
        idx[0] = lo;
        for (k = 1; k < m; k++) {
            idx[k] = lo + (uint32_t)dmm_test_uniform(seed, 0.0, (double)b + 0.999);
            idx[k] = idx[k] < n ? idx[k] : n - 1u;
        }
        for (i = 0; i < m; i++) {
            for (j = 0; j < m; j++) {
                uint32_t r = idx[i], c = idx[j];
                if (r != c || !zero_diag) {
                    dense[r * n + c] += (float)dmm_test_uniform(seed, -1.0, 1.0);
                }
                prof[3 * r] = prof[3 * r] < c ? prof[3 * r] : (uint16_t)c;
                prof[3 * r + 1] = prof[3 * r + 1] > c ? prof[3 * r + 1] : (uint16_t)c;
            }
        }
    }
}

/* Skipping the steps' known zeros changes nothing: the same pivots, the
 * same factors and the same solution (== between floats: the skipped
 * operations are subtractions of exact zeros), dense and band, with and
 * without zeros on the diagonal.  And it does skip: the reach is
 * narrower than the bandwidth somewhere. */
static void test_reach_skips_only_zeros(void **state)
{
    static float dense[REACH_N * REACH_N], lu[2][REACH_N * REACH_N];
    static float band[2][REACH_N * (3 * 8 + 1)];
    static uint16_t prof[3 * REACH_N], piv[2][REACH_N];
    uint32_t seed = 2024u, n = REACH_N, b = 6u, pass, i, j, narrower = 0;
    (void)state;
    for (pass = 0; pass < 8; pass++) {
        float x[2][REACH_N], y[2][REACH_N];
        int zd = (int)(pass & 1u);
        reach_random(dense, prof, n, b, &seed, zd);
        for (i = 0; i < n; i++) {
            assert_true(prof[3 * i] + b >= i && prof[3 * i + 1] <= i + b);
        }
        dmm_lu_reach(prof, n, b);
        for (i = 0; i < n; i++) {
            narrower += prof[3 * i] < (i + b < n ? i + b : n - 1u);
            x[0][i] = x[1][i] = y[0][i] = y[1][i] = (float)i - 7.5f;
        }
        for (i = 0; i < 2; i++) { /* dense: without and with the reach */
            dmm_lu_shape sh = dmm_lu_dense(n, i ? prof : NULL);
            memcpy(lu[i], dense, sizeof dense);
            assert_int_equal(dmm_lu_factor(lu[i], &sh, piv[i]), 0);
            dmm_lu_solve(lu[i], &sh, piv[i], x[i]);
        }
        for (i = 0; i < 2; i++) { /* band, kl = ku = b */
            dmm_lu_shape sh = dmm_lu_band(n, b, b, i ? prof : NULL);
            memset(band[i], 0, sizeof band[i]);
            for (j = 0; j < n * n; j++) {
                uint32_t r = j / n, c = j % n;
                if (c + b >= r && c <= r + b) {
                    band[i][DMM_LU_BAND_INDEX(r, c, b, b)] = dense[j];
                }
            }
            assert_int_equal(dmm_lu_factor(band[i], &sh, piv[i]), 0);
            dmm_lu_solve(band[i], &sh, piv[i], y[i]);
        }
        for (i = 0; i < n; i++) {
            assert_true(x[0][i] == x[1][i] && isfinite(x[0][i]));
            assert_true(y[0][i] == y[1][i] && isfinite(y[0][i]));
            assert_close(y[0][i], x[0][i], 1e-4, 1e-3); /* band = dense */
        }
        for (j = 0; j < n * n; j++) {
            assert_true(lu[0][j] == lu[1][j]);
        }
    }
    assert_true(narrower > 0u);
}

/* A reach that is too short is caught by the same comparison: the test
 * above would fail if dmm_lu_reach dropped a row (here by hand). */
static void test_reach_too_short_differs(void **state)
{
    static float dense[REACH_N * REACH_N], lu[2][REACH_N * REACH_N];
    static uint16_t prof[3 * REACH_N], piv[2][REACH_N];
    uint32_t seed = 77u, n = REACH_N, i, differ = 0;
    (void)state;
    reach_random(dense, prof, n, 6u, &seed, 0);
    dmm_lu_reach(prof, n, 6u);
    for (i = 0; i < n; i++) {
        if (prof[3 * i] > i) {
            prof[3 * i]--; /* one row fewer at every step that has rows */
        }
    }
    for (i = 0; i < 2; i++) {
        dmm_lu_shape sh = dmm_lu_dense(n, i ? prof : NULL);
        memcpy(lu[i], dense, sizeof dense);
        assert_int_equal(dmm_lu_factor(lu[i], &sh, piv[i]), 0);
    }
    for (i = 0; i < n * n; i++) {
        differ += lu[0][i] != lu[1][i];
    }
    assert_true(differ > 0u);
}

/* Every entry assembly writes lies inside the pattern dmm_asm_profile
 * gives, and the pattern is not wider than the model's bandwidth: a
 * muscle mid-contraction (stressed, moving, multipliers nonzero, so every
 * term of the Jacobian is present), dense storage. */
static void test_profile_covers_assembly(void **state)
{
    static dmm_model_store st;
    static dmm_test_storage mem;
    static uint16_t prof[3 * DMM_MAX_UNKNOWNS];
    dmm_model m;
    dmm_instance s;
    dmm_settings c = dmm_settings_default(0.002f);
    dmm_desc d = band_muscle(1);
    dmm_asm_norms nrm;
    uint32_t k, r, col, n, inside = 0;
    (void)state;
    assert_int_equal(dmm_build(&d, &st, &m, NULL), DMM_BUILD_OK);
    dmm_test_init(&s, &m, &c, &mem);
    for (k = 1; k <= 20; k++) {
        assert_int_equal(dmm_step(&s, (float)k / 40.0f), DMM_OK);
    }
    (void)dmm_test_step_start(&s, 0.5f);
    assert_int_equal(dmm_asm_eval(&s, 0.5f, 1, &nrm), DMM_CONVERGED);
    dmm_asm_profile(&m, prof);
    n = m.n_unknowns;
    for (r = 0; r < n; r++) {
        assert_true(prof[3 * r] <= r && prof[3 * r + 1] >= r);
        assert_true(prof[3 * r] + m.band >= r && prof[3 * r + 1] <= r + m.band);
        for (col = 0; col < n; col++) {
            float v = s.jac[r * n + col];
            if (v != 0.0f) {
                if (col < prof[3 * r] || col > prof[3 * r + 1]) {
                    print_error("J(%u, %u) = %g outside columns %u..%u\n", (unsigned)r,
                                (unsigned)col, (double)v, prof[3 * r], prof[3 * r + 1]);
                    fail();
                }
                inside++;
            }
        }
    }
    assert_true(inside > 4u * n); /* the matrix was really assembled */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_band_diagonally_dominant),
        cmocka_unit_test(test_band_needs_pivoting),
        cmocka_unit_test(test_band_no_lower_diagonal),
        cmocka_unit_test(test_band_singular),
        cmocka_unit_test(test_band_muscle_matches_dense),
        cmocka_unit_test(test_reach_skips_only_zeros),
        cmocka_unit_test(test_reach_too_short_differs),
        cmocka_unit_test(test_profile_covers_assembly),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
