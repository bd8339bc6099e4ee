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
#include "dmm_panel.h"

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

/* Storage big enough for any model within dmm_capacity.h. */
typedef struct {
    float state[DMM_MAX_STATE_LEN];
    float work[DMM_MAX_WORK_LEN];
    uint16_t index[DMM_MAX_INDEX_LEN];
} dmm_test_storage;

/* The dmm_storage of s. */
dmm_storage dmm_test_mem(dmm_test_storage *s);

/* What a suite that builds and runs one model at a time keeps. */
typedef struct {
    dmm_model_store store;
    dmm_model model;
    dmm_instance inst;
    dmm_test_storage mem;
} dmm_test_fixture;

/* dmm_init with storage s (asserts DMM_OK). */
void dmm_test_init(dmm_instance *inst, const dmm_model *model,
                   const dmm_settings *cfg, dmm_test_storage *s);

/* The panel with its Hessian as a dense 8x8 matrix (hess, row-major), or
 * without it (hess NULL): dmm_panel_eval_into through a dense sink. */
int dmm_panel_eval(const float p[8], dmm_panel_geom *g, float *hess, float hscale);

/* An all-zero bar state, for suites that read one after a failed eval. */
#define DMM_BAR_STATE_ZERO {{0.0f, 0.0f}, 0.0f, 0.0f, 0.0f, {0.0f, 0.0f}, 0.0f, 0.0f, 0.0f}

/* Index of Jacobian entry (row r, column c) in inst->jac. */
uint32_t dmm_test_jac_index(const dmm_model *m, uint32_t r, uint32_t c);

/* dmm_step_start with the activation a only (the solve point's
 * activation). */
float dmm_test_step_start(dmm_instance *s, float a);

/* Deterministic uniform numbers in [lo, hi) (xorshift). */
double dmm_test_uniform(uint32_t *state, double lo, double hi);

/* The fibre laws of SPEC.md section 3 in double, written from the text
 * and not from the core, as the suites' reference: active force-length
 * f_L (fl a dmm_force_length), passive f_P and force-velocity f_V. */
double dmm_test_ref_fl(int fl, double l);
double dmm_test_ref_fp(double l);
double dmm_test_ref_fv(double r);

#endif /* DMM_TEST_H */
