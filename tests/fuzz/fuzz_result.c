/*
 * fuzz_result.c - libFuzzer harness for the reader of result CSVs
 * (port/host/dmm_result.c) and the commands built on it: every input is a
 * result file given to `dmm table`, `dmm plot series` (a named column and
 * a node's displacement) and `dmm plot config` (with the appendix-B
 * model), as the CLI calls them.  Refusals are expected; crashes,
 * sanitizer reports, leaks and hangs are findings.
 *
 *   build/fuzz/fuzz_result tests/fuzz/corpus-result -max_total_time=S
 */
#include <stdio.h>
#include <string.h>

#include "dmm_cli.h"
#include "dmm_in.h"
#include "fuzz_util.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char fuzz_csv[320], fuzz_svg[320], fuzz_model[320];

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    fuzz_write_appendix_b();
    snprintf(fuzz_model, sizeof fuzz_model, "%s", fuzz_path(""));
    snprintf(fuzz_csv, sizeof fuzz_csv, "%s", fuzz_path("r.csv"));
    snprintf(fuzz_svg, sizeof fuzz_svg, "%s", fuzz_path("fig.svg"));
    if (freopen("/dev/null", "w", stdout) == NULL) { /* the tables */
        return 1;
    }
    return 0;
}

/* One command on the input, as `dmm CMD ARGS...` would run it. */
static void fuzz_command(int (*cmd)(int, char **), char **argv, int argc)
{
    dmm_in_forget();
    (void)cmd(argc, argv);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char s_series[] = "series", s_config[] = "config", s_node[] = "--node",
                s_3[] = "3", s_column[] = "--column", s_force[] = "muscle_force",
                s_o[] = "-o", s_rows[] = "--rows", s_5[] = "5";
    char *table[] = {fuzz_csv, s_rows, s_5};
    char *node[] = {s_series, fuzz_csv, s_node, s_3, s_o, fuzz_svg};
    char *column[] = {s_series, fuzz_csv, s_column, s_force, s_o, fuzz_svg};
    char *config[] = {s_config, fuzz_model, fuzz_csv, s_o, fuzz_svg};
    fuzz_write("r.csv", data, size);
    fuzz_command(dmm_cli_table, table, 3);
    fuzz_command(dmm_cli_plot, node, 6);
    fuzz_command(dmm_cli_plot, column, 6);
    fuzz_command(dmm_cli_plot, config, 5);
    return 0;
}
