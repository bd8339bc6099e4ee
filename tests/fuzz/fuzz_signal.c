/*
 * fuzz_signal.c - libFuzzer harness for the time-series input files
 * (port/host/dmm_signal.c): plain text and OpenSim storage.
 *
 * The first byte of an input chooses the file name's extension (.txt,
 * .sto, .mot) and the table asked for (1 to 4 columns, with labels or
 * without, a range or none); the rest is the file.  An accepted file must
 * hold what dmm_signal.h promises: 1..cap samples, times strictly
 * increasing, every value finite and within the range, and dmm_signal_at
 * within each column's samples.  A refused one must say why, naming the
 * file.
 *
 *   clang -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
 *       -Iinclude -Icore -Iport/common -Iport/host -D_POSIX_C_SOURCE=200809L \
 *       tests/fuzz/fuzz_signal.c port/host/dmm_signal.c port/host/dmm_text.c \
 *       -lm -o build/fuzz/fuzz_signal
 *   build/fuzz/fuzz_signal -max_len=8192 -runs=N
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dmm_signal.h"

#define FUZZ_CAP 64u
#define FUZZ_COLS 4u

static char fuzz_dir[256];
static float fuzz_t[FUZZ_CAP];
static float fuzz_v[FUZZ_COLS * FUZZ_CAP];

static const char *const fuzz_labels[FUZZ_COLS] = {"u3x", "u3y", "load1", "excitation"};

static void fuzz_check(int ok)
{
    if (!ok) {
        abort();
    }
}

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    snprintf(fuzz_dir, sizeof fuzz_dir, "/tmp/dmm-fuzz-signal-XXXXXX");
    if (mkdtemp(fuzz_dir) == NULL) {
        abort();
    }
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const ext[4] = {"txt", "sto", "mot", "dat"};
    char path[DMM_TEXT_PATH];
    dmm_signal_spec spec;
    dmm_signal sig = {0};
    dmm_err e;
    uint32_t c, k;
    uint8_t mode;
    FILE *f;
    if (size == 0u) {
        return 0;
    }
    mode = data[0];
    snprintf(path, sizeof path, "%s/in.%s", fuzz_dir, ext[mode & 3u]);
    f = fopen(path, "wb");
    if (f == NULL) {
        abort();
    }
    fwrite(data + 1, 1, size - 1u, f);
    fclose(f);
    spec.cols = 1u + ((mode >> 2) & 3u);
    spec.labels = (mode & 16u) != 0u ? fuzz_labels : NULL;
    spec.what = "motion";
    spec.lo = (mode & 32u) != 0u ? 0.0f : -FLT_MAX;
    spec.hi = (mode & 32u) != 0u ? 1.0f : FLT_MAX;
    sig.t = fuzz_t;
    sig.v = fuzz_v;
    sig.cap = (mode & 64u) != 0u ? 3u : FUZZ_CAP;
    memset(&e, 0, sizeof e);
    if (dmm_signal_read(path, &spec, &sig, &e) != 0) {
        fuzz_check(sig.len == 0u && strncmp(e.msg, path, strlen(path)) == 0 &&
                   strlen(e.msg) > strlen(path) + 2u);
        return 0;
    }
    fuzz_check(sig.len >= 1u && sig.len <= sig.cap && sig.cols == spec.cols &&
               sig.path == path);
    for (k = 0; k < sig.len; k++) {
        fuzz_check(isfinite(sig.t[k]) && (k == 0u || sig.t[k] > sig.t[k - 1u]));
    }
    for (c = 0; c < sig.cols; c++) {
        const float *v = sig.v + (size_t)c * sig.len;
        float lo = v[0], hi = v[0];
        for (k = 0; k < sig.len; k++) {
            fuzz_check(isfinite(v[k]) && v[k] >= spec.lo && v[k] <= spec.hi);
            lo = v[k] < lo ? v[k] : lo;
            hi = v[k] > hi ? v[k] : hi;
        }
        for (k = 0; k < sig.len; k++) {
            fuzz_check(dmm_signal_at(&sig, c, sig.t[k]) == v[k]);
            /* between two samples, unless v1 - v0 can overflow (values
             * near FLT_MAX: the interpolation's own arithmetic, as the core's) */
            if (k + 1u < sig.len && fabsf(lo) < FLT_MAX / 4.0f &&
                fabsf(hi) < FLT_MAX / 4.0f) {
                float x = dmm_signal_at(&sig, c, 0.5f * sig.t[k] + 0.5f * sig.t[k + 1u]);
                float tol = 1e-6f * fmaxf(fabsf(lo), fabsf(hi)); /* rounding */
                fuzz_check(x >= lo - tol && x <= hi + tol);
            }
        }
    }
    return 0;
}
