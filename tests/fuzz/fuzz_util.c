/*
 * fuzz_util.c - scratch files and the model check of the fuzz harnesses.
 */
#include "fuzz_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dmm_in.h"

static char fuzz_dir[256];
static char fuzz_buf[320];
static dmm_input fuzz_in;
static float fuzz_state[DMM_MAX_STATE_LEN];
static float fuzz_work[DMM_MAX_WORK_LEN];
static uint16_t fuzz_index[DMM_MAX_INDEX_LEN];
static const dmm_storage fuzz_mem = DMM_STORAGE(fuzz_state, fuzz_work, fuzz_index);

/* The scratch directory goes at exit, with every file a harness can
 * leave in it (the model's, the activation file, a result, a figure). */
static void fuzz_cleanup(void)
{
    static const char *const names[] = {"N2.DAT",     "CONNECT.DAT", "SUPPORT.DAT",
                                        "FORCE.DAT",  "PANEL.DAT",   "PARAMS.DAT",
                                        "act.txt",    "r.csv",       "fig.svg"};
    size_t k;
    for (k = 0; k < sizeof names / sizeof names[0]; k++) {
        remove(fuzz_path(names[k]));
    }
    rmdir(fuzz_dir);
}

const char *fuzz_path(const char *name)
{
    if (fuzz_dir[0] == '\0') {
        snprintf(fuzz_dir, sizeof fuzz_dir, "/tmp/dmm-fuzz-XXXXXX");
        if (mkdtemp(fuzz_dir) == NULL) {
            abort();
        }
        atexit(fuzz_cleanup);
    }
    snprintf(fuzz_buf, sizeof fuzz_buf, "%s%s%s", fuzz_dir, name[0] ? "/" : "", name);
    return fuzz_buf;
}

void fuzz_write(const char *name, const uint8_t *p, size_t n)
{
    const char *path = fuzz_path(name);
    FILE *f;
    remove(path);
    if (n == 0 || p == NULL) {
        return;
    }
    f = fopen(path, "wb");
    if (f == NULL) {
        abort();
    }
    fwrite(p, 1, n, f);
    fclose(f);
}

void fuzz_write_appendix_b(void)
{
    static const char *const files[5][2] = {
        {"N2.DAT", "1 0 0\n2 10.686 3.288\n3 19.728 -3.288\n4 30.414 0\n"},
        {"CONNECT.DAT", "1 2 14.2 1 14.2\n1 3 .1 2 14.2\n2 4 .1 2 14.2\n3 4 14.2 1 14.2\n"},
        {"SUPPORT.DAT", "1 1 0\n1 2 0\n4 1 0\n4 2 0\n"},
        {"FORCE.DAT", "1 1 0\n"},
        {"PANEL.DAT", "1 1 2 3 4\n"}};
    int k;
    for (k = 0; k < 5; k++) {
        fuzz_write(files[k][0], (const uint8_t *)files[k][1], strlen(files[k][1]));
    }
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
    dmm_settings c = fuzz_in.p.cfg;
    uint32_t k, q;
    c.iterations = 2;
    if (dmm_init(&s, &fuzz_in.model, &c, &fuzz_mem) != DMM_OK) {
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

void fuzz_read_and_step(void)
{
    char dir[256];
    dmm_err e;
    snprintf(dir, sizeof dir, "%s", fuzz_path(""));
    dmm_in_forget();
    if (dmm_read_model(dir, NULL, 0, &fuzz_in, &e) == 0) {
        fuzz_run();
    } else if (strlen(e.msg) == 0) {
        abort(); /* every refusal says why */
    }
}
