/*
 * dmm_lu.h - in-place LU factorisation with partial pivoting (P A = L U)
 * and the matching solve, for the dense Jacobian of a Newton iteration.
 *
 * Pivot test (the one place singularity is decided): a pivot p passes when
 *   |p| > DMM_LU_PIVOT_TOL * max|a_ij|,
 * the largest magnitude being taken over the whole matrix before any
 * elimination.  The comparison is written so that a NaN pivot (or a NaN or
 * Inf anywhere in the matrix, which makes the scale NaN or Inf) fails it,
 * and so does a pivot that overflowed to Inf during the elimination.
 */
#ifndef DMM_LU_H
#define DMM_LU_H

#include <stdint.h>

/* Relative pivot threshold: about 8 float ulps of the matrix scale. */
#define DMM_LU_PIVOT_TOL 1.0e-6f

/* Factors the n x n row-major matrix a in place: L (unit diagonal) below,
 * U on and above the diagonal; piv[k] is the row exchanged with row k at
 * step k.  Returns 0, or k + 1 when the pivot of column k fails the test
 * (then a holds a partial factorisation). */
uint32_t dmm_lu_factor(float *a, uint32_t n, uint16_t *piv);

/* Solves A x = b in place (b becomes x) from dmm_lu_factor's output. */
void dmm_lu_solve(const float *lu, uint32_t n, const uint16_t *piv, float *b);

/* Band storage, row-major: row i holds columns i - kl .. i + kl + ku (the
 * kl extra upper diagonals take the fill-in of partial pivoting), so entry
 * (i, j) is at a[i * (2 kl + ku + 1) + (j - i + kl)].  The matrix is
 * n x n with lower bandwidth kl and upper bandwidth ku. */
#define DMM_LU_BAND_WIDTH(kl, ku) (2u * (kl) + (ku) + 1u)
#define DMM_LU_BAND_INDEX(i, j, kl, ku)                                       \
    ((i) * DMM_LU_BAND_WIDTH(kl, ku) + (j) + (kl) - (i))

/* Factors a band matrix in place with partial pivoting (the same pivot
 * test as dmm_lu_factor).  Returns 0, or k + 1 when column k fails. */
uint32_t dmm_lu_band_factor(float *a, uint32_t n, uint32_t kl, uint32_t ku,
                            uint16_t *piv);

/* Solves A x = b in place from dmm_lu_band_factor's output. */
void dmm_lu_band_solve(const float *lu, uint32_t n, uint32_t kl, uint32_t ku,
                       const uint16_t *piv, float *b);

/* Largest |a_i| of a[0..len-1]; NaN if any entry is NaN, Inf if any is Inf. */
float dmm_lu_scale(const float *a, uint32_t len);

#endif /* DMM_LU_H */
