/*
 * dmm_test.h - shared helpers of the CMocka suites.
 *
 * CMocka 1.1.5's assert_float_equal passes NaN and Inf and has only an
 * absolute tolerance; assert_close below first requires both numbers to be
 * finite, then |actual - expected| <= abs_tol + rel_tol * |expected|.
 */
#ifndef DMM_TEST_H
#define DMM_TEST_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "dmm.h"
#include "dmm_build.h"

/* 1 when both are finite and within tolerance, else 0. */
int dmm_test_close(double actual, double expected, double abs_tol,
                   double rel_tol);

void dmm_test_assert_close(double actual, double expected, double abs_tol,
                           double rel_tol, const char *expr, const char *file,
                           int line);

#define assert_close(actual, expected, abs_tol, rel_tol)                     \
    dmm_test_assert_close((double)(actual), (double)(expected), (abs_tol),   \
                          (rel_tol), #actual, __FILE__, __LINE__)

/* The single panel of thesis appendix B (nodes 1 and 4 fixed) with the
 * default material: its description (static tables; the caller may change
 * the material and the storage before building), and the model built from
 * it into *store / *model. */
void dmm_test_appendix_b_desc(dmm_desc *d);
void dmm_test_appendix_b(dmm_model_store *store, dmm_model *model);

/* Storage big enough for any model within dmm_config.h. */
typedef struct {
    float mem[DMM_MEM_LEN(DMM_MAX_NODES, DMM_MAX_BARS, DMM_MAX_PANELS,
                          DMM_MAX_UNKNOWNS, DMM_MAX_UNKNOWNS * DMM_MAX_UNKNOWNS)];
    uint16_t piv[DMM_PIV_LEN(DMM_MAX_UNKNOWNS)];
} dmm_test_storage;

/* What a suite that builds and runs one model at a time keeps. */
typedef struct {
    dmm_model_store store;
    dmm_model model;
    dmm_instance inst;
    dmm_test_storage mem;
} dmm_test_fixture;

/* dmm_init with storage s (asserts DMM_OK). */
void dmm_test_init(dmm_instance *inst, const dmm_model *model,
                   const dmm_config *cfg, dmm_test_storage *s);

/* Deterministic uniform numbers in [lo, hi) (xorshift). */
double dmm_test_uniform(uint32_t *state, double lo, double hi);

/* The fibre laws of SPEC.md section 3 in double, written from the text
 * and not from the core, as the suites' reference: active force-length
 * f_L (fl a dmm_force_length), passive f_P and force-velocity f_V. */
double dmm_test_ref_fl(int fl, double l);
double dmm_test_ref_fp(double l);
double dmm_test_ref_fv(double r);

#endif /* DMM_TEST_H */
