/*
 * dmm_lu.h - in-place LU factorisation with partial pivoting (P A = L U)
 * and the matching solve, for the dense Jacobian of a Newton iteration.
 *
 * Pivot test (the one place singularity is decided): a pivot p passes when
 *   |p| > DMM_LU_PIVOT_TOL * max|a_ij|,
 * the largest magnitude being taken before any elimination over every
 * entry the factorisation reads (with a reach table, those outside it are
 * known zeros, not part of the matrix).  The comparison is written so that a NaN pivot (or a NaN or
 * Inf anywhere in the matrix, which makes the scale NaN or Inf) fails it,
 * and so does a pivot that overflowed to Inf during the elimination.
 */
#ifndef DMM_LU_H
#define DMM_LU_H

#include <stdint.h>

#include "dmm.h"

/* Relative pivot threshold: about 8 float ulps of the matrix scale. */
#define DMM_LU_PIVOT_TOL 1.0e-6f

/* Dense matrices of at most six rows can be factored and solved by code
 * written out for their size (dmm_lu_small.c): the same factors, without
 * the bookkeeping of the general loops, which is most of the cost at a
 * few unknowns.  Each model chooses (dmm_model.lu_small, set by dmmgen
 * and dmm_build: --set lu_small=0 declines it), and an image links only
 * the sizes its models name.  -DDMM_LU_SMALL=0 overrides every table:
 * the code is compiled out and every model takes the general loops. */
#ifndef DMM_LU_SMALL
#define DMM_LU_SMALL 6u
#endif
#if DMM_LU_SMALL != 0 && DMM_LU_SMALL != 6
#error "DMM_LU_SMALL: 0 (none, whatever the tables say) or 6; per model: dmmgen --set lu_small=0"
#endif

/* Where the matrix is and how much of it to work on.  Entry (i, j) is at
 * a[i * stride + offset + j]: dense storage has stride n and offset 0;
 * band storage (below) stride 2 kl + ku and offset kl.  kl and ku bound
 * L's and U's bandwidths (n - 1 for dense; U's includes the fill of
 * pivoting).  reach, when not NULL, holds for each step k the last row
 * (reach[3k]) and last column (reach[3k + 1]) the step can find nonzero,
 * and the first column of row k it can touch (reach[3k + 2]):
 * see dmm_lu_reach.  Without it every step works to the bandwidths. */
#define DMM_LU_REACH_STRIDE 3u /* reach entries per unknown */
typedef struct {
    uint32_t n, stride, offset, len; /* len: floats of storage */
    uint32_t kl, ku;
    const dmm_lu_small *small; /* dense, its size's unrolled code; NULL:
                                  the general loops (dmm_lu_dense's) */
    const uint16_t *reach;
    float *inv_diag; /* [n] or NULL: where the general path's factorisation
                        keeps 1 / u_kk (it computes them for the
                        multipliers anyway), so that its solve multiplies
                        instead of dividing (a VDIV is 14 cycles on the
                        M4F); NULL: the solve divides by u_kk */
} dmm_lu_shape;

/* Band storage, row-major: row i holds columns i - kl .. i + kl + ku (the
 * kl extra upper diagonals take the fill-in of partial pivoting), so entry
 * (i, j) is at a[i * (2 kl + ku + 1) + (j - i + kl)].  The matrix is
 * n x n with lower bandwidth kl and upper bandwidth ku. */
#define DMM_LU_BAND_WIDTH(kl, ku) (2u * (kl) + (ku) + 1u)
#define DMM_LU_BAND_INDEX(i, j, kl, ku)                                       \
    ((i) * DMM_LU_BAND_WIDTH(kl, ku) + (j) + (kl) - (i))

/* The shape of an n x n dense matrix, and of a band matrix stored as
 * above with bandwidths kl, ku.  Inline: the assembly and the Newton
 * step ask for the shape several times an iteration. */
static inline dmm_lu_shape dmm_lu_dense(uint32_t n, const uint16_t *reach)
{
    dmm_lu_shape s;
    s.n = n;
    s.stride = n;
    s.offset = 0u;
    s.len = n * n;
    s.kl = n > 0u ? n - 1u : 0u;
    s.ku = s.kl;
    s.small = 0;
    s.reach = reach;
    s.inv_diag = 0;
    return s;
}

static inline dmm_lu_shape dmm_lu_band(uint32_t n, uint32_t kl, uint32_t ku,
                                       const uint16_t *reach)
{
    dmm_lu_shape s;
    s.n = n;
    s.stride = DMM_LU_BAND_WIDTH(kl, ku) - 1u;
    s.offset = kl;
    s.len = n * DMM_LU_BAND_WIDTH(kl, ku);
    s.kl = kl;
    s.ku = kl + ku; /* U's bandwidth once partial pivoting has filled it */
    s.small = 0;
    s.reach = reach;
    s.inv_diag = 0;
    return s;
}

/* Zeroes the storage (all s->len floats): the Jacobian before assembly. */
void dmm_lu_zero(float *a, const dmm_lu_shape *s);

/* a[0..n-1] = 0, eight a pass (dmm_lu_zero's loop; the residual's clear). */
void dmm_lu_clear(float *a, uint32_t n);

/* Factors the matrix in place: L (unit diagonal) below, U on and above
 * the diagonal; piv[k] is the row exchanged with row k at step k.
 * Returns 0, or k + 1 when the pivot of column k fails the test (then a
 * holds a partial factorisation). */
uint32_t dmm_lu_factor(float *a, const dmm_lu_shape *s, uint16_t *piv);

/* The units of a muscle's Jacobian, for the pivot test's second look: its
 * rows are forces (N) or volume constraints (mm^3), its columns
 * displacements (mm) or multipliers (N/mm^2), and the multipliers are the
 * unknowns panel[k].lam.  k_scale is the largest |a_ii| of a displacement
 * (N/mm), g_scale the largest constraint gradient entry (mm^2). */
typedef struct {
    const dmm_panel *panel;
    uint32_t n_panels;
    float k_scale, g_scale;
} dmm_lu_units;

/* The same with the pivot test's scale given (the largest magnitude the
 * caller knows the matrix to have; a NaN or Inf fails at column 0) instead
 * of scanned: a Newton step's Jacobian, whose assembly knows it
 * (dmm_assemble.h).  The unrolled small path scans all the same.
 *
 * units (NULL: none) gives a pivot that fails the test a second look in
 * its own units: a row keeps its equation's units through the
 * elimination (a row less a multiple of another, the multiple in the
 * ratio of their units) and a column its unknown's, so the pivot (p, k)
 * is compared with DMM_LU_PIVOT_TOL times the scale of its block: k_scale
 * (a force and a displacement), g_scale (a force and a multiplier, a
 * constraint and a displacement), g_scale^2 / k_scale (a constraint and a
 * multiplier: the Schur complement's).  One scale for the whole matrix
 * mixes N/mm with mm^2: a weak muscle with long fibres (20 N, 250 mm, a
 * 400 mm tendon) has gradients of 3,000 mm^2 and a soft direction of
 * 0.002 N/mm at a twentieth of its activation, which that test called
 * singular.  The second look costs nothing where the first passes, so a
 * factorisation that passed costs and gives what it did. */
uint32_t dmm_lu_factor_at(float *a, const dmm_lu_shape *s, uint16_t *piv, float scale,
                          const dmm_lu_units *units);

/* Solves A x = b in place (b becomes x) from dmm_lu_factor's output. */
void dmm_lu_solve(const float *lu, const dmm_lu_shape *s, const uint16_t *piv,
                  float *b);

/* Turns prof[3i], prof[3i + 1] = the first and last column where row i of
 * the matrix can be nonzero (before any elimination) into the reach of
 * each step, in place (prof[3i + 2] is only written).  kl: the matrix's lower bandwidth (row i's first
 * column is at least i - kl).  The reach depends on the sparsity pattern
 * alone, never on the values, so it costs the same every factorisation,
 * and it skips only products with exact zeros: the factors are the same
 * as without it. */
void dmm_lu_reach(uint16_t *prof, uint32_t n, uint32_t kl);

/* Largest |a_i| of a[0..len-1]; NaN if any entry is NaN, Inf if any is Inf. */
float dmm_lu_scale(const float *a, uint32_t len);

#endif /* DMM_LU_H */
