/*
 * main.c - the Cortex-M4F firmware: the appendix-B muscle through the tick
 * API for the whole of its generated schedule, one CSV row per tick on the
 * semihosting stdout.
 *
 * It does what `dmm run examples/appendix-b --set iterations=N` does on the
 * host (port/host/dmm_cli_run.c) with the generated tables instead of the
 * files: the same schedule (dmm_run.h), the same rows (dmm_csv.h), so the
 * two outputs can be compared byte for byte (tests/cross/test_firmware.sh).
 * Exit status: 0, or a DMM_CM4_EXIT_* code after a message on stderr.
 */
#include <stdio.h>

#include "appendix_b_model.h"
#include "dmm_cm4.h"
#include "dmm_csv.h"
#include "dmm_run.h"
#include "dmm_tick.h"

/* The whole state of the muscle: static, sized by the generated macros. */
static float fw_state[APPENDIX_B_STATE_LEN];
static float fw_work[APPENDIX_B_WORK_LEN];
static uint16_t fw_index[APPENDIX_B_INDEX_LEN];
static const dmm_storage fw_mem = DMM_STORAGE(fw_state, fw_work, fw_index);
static dmm_tick fw_tick;

/* Fully buffered stdout: one semihosting write per 4 KiB, not per value. */
static char fw_stdout_buf[4096];

static void fw_put(void *ctx, const char *text, size_t len)
{
    (void)fwrite(text, 1, len, (FILE *)ctx);
}

static int fw_setup(const dmm_schedule *sc)
{
    dmm_status st = dmm_tick_init(&fw_tick, &appendix_b_model, &appendix_b_config,
                                  &fw_mem);
    /* The host CLI resets to a(0) after init; dmm_tick_init leaves the
     * muscle at rest with activation 0, so this only matters for a
     * schedule that starts active. */
    if (st == DMM_OK) {
        st = dmm_tick_reset(&fw_tick, dmm_run_activation(sc, 0u));
    }
    if (st != DMM_OK) {
        fprintf(stderr, "dmm firmware: appendix_b: set-up failed (status %d)\n",
                (int)st);
        return 0;
    }
    if (dmm_run_steps(sc) != APPENDIX_B_STEPS) {
        fprintf(stderr, "dmm firmware: schedule has %u steps, header says %u\n",
                (unsigned)dmm_run_steps(sc), (unsigned)APPENDIX_B_STEPS);
        return 0;
    }
    return 1;
}

static void fw_report_failure(dmm_status st, uint32_t k, const dmm_schedule *sc)
{
    const dmm_tick_outputs *o = dmm_tick_output(&fw_tick);
    fprintf(stderr,
            "dmm firmware: appendix_b: tick %u of %u (t = %g s) failed: status %d, "
            "outcome %u, max |R| = %g N, max |V/V0 - 1| = %g\n",
            (unsigned)k, (unsigned)APPENDIX_B_STEPS, (double)dmm_run_time(sc, k),
            (int)st, (unsigned)o->outcome, (double)o->residual,
            (double)o->constraint);
}

int main(void)
{
    const dmm_schedule *sc = &appendix_b_schedule;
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
    dmm_csv_header(&w, &appendix_b_model);
    dmm_csv_row(&w, &fw_tick.core, dmm_run_time(sc, 0u));
    for (k = 1u; k <= APPENDIX_B_STEPS; k++) {
        dmm_status st = dmm_tick_step(&fw_tick, dmm_run_activation(sc, k));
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
