/*
 * fuzz_reader.c - libFuzzer harness for the model reader, PARAMS.DAT and
 * the activation file, and for the core on whatever model gets through.
 *
 * An input is up to seven file contents separated by the byte 0xFF:
 * N2.DAT, CONNECT.DAT, SUPPORT.DAT, FORCE.DAT, PANEL.DAT, PARAMS.DAT,
 * act.txt (an empty chunk: the file is absent).  They are written to a
 * scratch directory and read with dmm_read_model, exactly as the CLI does.
 * A model that is accepted is then checked for mechanisms and stepped a
 * few times with two fixed iterations: every output must stay finite.
 *
 *   build/fuzz/fuzz_reader tests/fuzz/corpus -runs=N
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dmm_in.h"
#include "dmm_reader.h"

static const char *const fuzz_names[7] = {"N2.DAT",    "CONNECT.DAT", "SUPPORT.DAT",
                                          "FORCE.DAT", "PANEL.DAT",   "PARAMS.DAT",
                                          "act.txt"};
static char fuzz_dir[256];
static dmm_input fuzz_in;
static float fuzz_mem[DMM_MEM_LEN(DMM_MAX_NODES, DMM_MAX_BARS, DMM_MAX_PANELS,
                                  DMM_MAX_UNKNOWNS, DMM_MAX_UNKNOWNS * DMM_MAX_UNKNOWNS)];
static uint16_t fuzz_piv[DMM_PIV_LEN(DMM_MAX_UNKNOWNS)];

static void fuzz_write(int k, const uint8_t *p, size_t n)
{
    char path[320];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", fuzz_dir, fuzz_names[k]);
    remove(path);
    if (n == 0) {
        return;
    }
    f = fopen(path, "wb");
    if (f == NULL) {
        abort();
    }
    fwrite(p, 1, n, f);
    fclose(f);
}

static void fuzz_finite(float x)
{
    if (!isfinite(x)) {
        fprintf(stderr, "fuzz: non-finite output %g\n", (double)x);
        abort();
    }
}

/* A few steps of whatever model was accepted: outputs must be finite, a
 * failed step must leave the state as it was. */
static void fuzz_run(void)
{
    dmm_instance s;
    dmm_config c = fuzz_in.p.cfg;
    uint32_t k, q;
    c.iterations = 2;
    if (dmm_init(&s, &fuzz_in.model, &c, fuzz_mem, sizeof fuzz_mem / sizeof fuzz_mem[0],
                 fuzz_piv, DMM_PIV_LEN(DMM_MAX_UNKNOWNS)) != DMM_OK) {
        return;
    }
    if (dmm_probe_mechanism(&s) != DMM_OK) {
        return;
    }
    for (k = 1; k <= 5 && k <= fuzz_in.p.steps; k++) {
        static float before[DMM_MAX_DOFS];
        uint32_t nd = 2u * fuzz_in.model.n_nodes;
        dmm_status st;
        memcpy(before, s.u, nd * sizeof(float));
        st = dmm_step(&s, dmm_run_activation(&fuzz_in.p.sched, k));
        if (st != DMM_OK && memcmp(before, s.u, nd * sizeof(float)) != 0) {
            abort(); /* a failed step changed the committed state */
        }
        fuzz_finite(s.out.muscle_force);
        fuzz_finite(s.out.muscle_length);
        for (q = 0; q < 2u * fuzz_in.model.n_nodes; q++) {
            fuzz_finite(s.u[q]);
        }
        for (q = 0; q < fuzz_in.model.n_panels; q++) {
            fuzz_finite(s.lambda[q]);
            fuzz_finite(s.out.panel_volume[q]);
        }
    }
}

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    snprintf(fuzz_dir, sizeof fuzz_dir, "/tmp/dmm-fuzz-XXXXXX");
    if (mkdtemp(fuzz_dir) == NULL) {
        abort();
    }
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    size_t start = 0, i;
    int k = 0;
    dmm_err e;
    for (i = 0; i <= size && k < 7; i++) {
        if (i == size || data[i] == 0xFF) {
            fuzz_write(k++, data + start, i - start);
            start = i + 1;
        }
    }
    for (; k < 7; k++) {
        fuzz_write(k, NULL, 0);
    }
    dmm_in_forget(); /* one run per input: the inputs of the last are not ours */
    if (dmm_read_model(fuzz_dir, NULL, 0, &fuzz_in, &e) == 0) {
        fuzz_run();
    } else if (strlen(e.msg) == 0) {
        abort(); /* every refusal says why */
    }
    return 0;
}
