/*
 * main.c - the Cortex-M4F firmware: a generated model through the tick
 * API for the whole of its generated schedule, one CSV row per tick on the
 * semihosting stdout.
 *
 * It does what `dmm run MODEL --set iterations=N` does on the host
 * (port/host/dmm_cli_run.c, dmm_cli_common.c) with the generated tables
 * instead of the files: the same schedule (dmm_run.h: the activation or
 * excitation, the motion of the driven DOFs and the loads at every step,
 * and at t = 0 through dmm_tick_reset_inputs), the same rows (dmm_csv.h),
 * so the two outputs can be compared byte for byte
 * (tests/cross/test_firmware.sh, test_firmware_inputs.sh).
 *
 * The model is appendix B unless FW_MODEL (its dmmgen NAME), FW_MODEL_UP
 * (NAME in capitals) and FW_MODEL_HEADER ("NAME_model.h") say otherwise
 * (port/baremetal/firmware.mk builds one image per model).  Plain C and
 * stdio only: the host compiles it too (tests/cli/test_gen_inputs.sh).
 * Exit status: 0, or a DMM_CM4_EXIT_* code after a message on stderr.
 */
#include <stdio.h>

#ifndef FW_MODEL
#define FW_MODEL appendix_b
#define FW_MODEL_UP APPENDIX_B
#define FW_MODEL_HEADER "appendix_b_model.h"
#endif
#include FW_MODEL_HEADER

#include "dmm_cm4.h"
#include "dmm_csv.h"
#include "dmm_run.h"
#include "dmm_tick.h"

/* NAME_x and NAME_UP_X of the model */
#define FW_PASTE(a, b) a##b
#define FW_CAT(a, b) FW_PASTE(a, b)
#define FW_SYM(x) FW_CAT(FW_MODEL, x)
#define FW_MACRO(x) FW_CAT(FW_MODEL_UP, x)
#define FW_TEXT(x) #x
#define FW_STRING(x) FW_TEXT(x)
#define FW_NAME FW_STRING(FW_MODEL)
#define FW_STEPS FW_MACRO(_STEPS)

/* The whole state of the muscle: static, sized by the generated macros. */
static float fw_state[FW_MACRO(_STATE_LEN)];
static float fw_work[FW_MACRO(_WORK_LEN)];
static uint16_t fw_index[FW_MACRO(_INDEX_LEN)];
static const dmm_storage fw_mem = DMM_STORAGE(fw_state, fw_work, fw_index);
static dmm_tick fw_tick;
/* Where the schedule's samples of a step go: the model's inputs struct,
 * whose arrays have the model's sizes. */
static FW_SYM(_inputs) fw_in = FW_MACRO(_INPUTS_REST);

/* Fully buffered stdout: one semihosting write per 4 KiB, not per value. */
static char fw_stdout_buf[4096];

static void fw_put(void *ctx, const char *text, size_t len)
{
    (void)fwrite(text, 1, len, (FILE *)ctx);
}

/* The inputs of step k as the CLI takes them (dmm_cli_run.c): the
 * activation (or excitation) of the schedule, and the motion and loads
 * of their series, held (NULL) when the schedule has none. */
static dmm_inputs fw_inputs(const dmm_schedule *sc, uint32_t k)
{
    dmm_inputs x;
    x.excitation = dmm_run_activation(sc, k);
    x.drive = dmm_run_series(sc, &sc->motion, k, fw_in.drive);
    x.load = dmm_run_series(sc, &sc->loads, k, fw_in.load);
    return x;
}

/* Each series has one column per input of the struct it is read into. */
static int fw_series_fit(const dmm_series *s, uint32_t cols)
{
    return s->len == 0u || (s->cols == cols && s->cols >= 1u);
}

static int fw_setup(const dmm_schedule *sc)
{
    dmm_status st;
    dmm_inputs x0;
    if (!fw_series_fit(&sc->motion, FW_MACRO(_N_DRIVEN)) ||
        !fw_series_fit(&sc->loads, FW_MACRO(_N_LOADS))) {
        fprintf(stderr, "dmm firmware: " FW_NAME ": the schedule's series do not fit "
                        "the model's inputs\n");
        return 0;
    }
    st = dmm_tick_init(&fw_tick, &FW_SYM(_model), &FW_SYM(_config), &fw_mem);
    /* The host CLI resets to the inputs at t = 0 after init (a(0) = e(0),
     * the loads and drives of row 0); dmm_tick_init leaves the muscle at
     * rest with activation 0, so this matters for a schedule that starts
     * active or loaded. */
    if (st == DMM_OK) {
        x0 = fw_inputs(sc, 0u);
        st = dmm_tick_reset_inputs(&fw_tick, &x0);
    }
    if (st != DMM_OK) {
        fprintf(stderr, "dmm firmware: " FW_NAME ": set-up failed (status %d)\n", (int)st);
        return 0;
    }
    if (dmm_run_steps(sc) != FW_STEPS) {
        fprintf(stderr, "dmm firmware: schedule has %u steps, header says %u\n",
                (unsigned)dmm_run_steps(sc), (unsigned)FW_STEPS);
        return 0;
    }
    return 1;
}

static void fw_report_failure(dmm_status st, uint32_t k, const dmm_schedule *sc)
{
    const dmm_tick_outputs *o = dmm_tick_output(&fw_tick);
    fprintf(stderr,
            "dmm firmware: " FW_NAME ": tick %u of %u (t = %g s) failed: status %d, "
            "outcome %u, max |R| = %g N, max |V/V0 - 1| = %g\n",
            (unsigned)k, (unsigned)FW_STEPS, (double)dmm_run_time(sc, k), (int)st,
            (unsigned)o->outcome, (double)o->residual, (double)o->constraint);
}

int main(void)
{
    const dmm_schedule *sc = &FW_SYM(_schedule);
    dmm_csv w;
    uint32_t k;
    (void)setvbuf(stdout, fw_stdout_buf, _IOFBF, sizeof fw_stdout_buf);
    if (!fw_setup(sc)) {
        return (int)DMM_CM4_EXIT_SETUP;
    }
    w.put = fw_put;
    w.ctx = stdout;
    w.sep = ',';
    w.time = "t";
    dmm_csv_header(&w, &FW_SYM(_model));
    dmm_csv_row(&w, &fw_tick.core, dmm_run_time(sc, 0u));
    for (k = 1u; k <= FW_STEPS; k++) {
        dmm_inputs x = fw_inputs(sc, k);
        dmm_status st = dmm_tick_step_inputs(&fw_tick, &x);
        if (st != DMM_OK) {
            (void)fflush(stdout);
            fw_report_failure(st, k, sc);
            return (int)DMM_CM4_EXIT_STEP;
        }
        dmm_csv_row(&w, &fw_tick.core, dmm_run_time(sc, k));
    }
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "dmm firmware: cannot write stdout\n");
        return (int)DMM_CM4_EXIT_OUTPUT;
    }
    return (int)DMM_CM4_EXIT_OK;
}
