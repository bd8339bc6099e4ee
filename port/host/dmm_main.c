/*
 * dmm_main.c - `dmm`, the host command line: run a model, check it, print
 * a table of a result file.
 */
#include <stdio.h>
#include <string.h>

#include "dmm_cli.h"
#include "dmm_out.h"

static void dmm_usage(FILE *f)
{
    fputs("usage:\n"
          "  dmm run MODEL_DIR [-o FILE|-] [--format csv|sto] [--set key=value]...\n"
          "          [--units dmm|si [--name NAME]]\n"
          "      simulate the model; CSV (or OpenSim .sto) to FILE, default stdout;\n"
          "      --format sto --units si: the muscle's outputs in m, N, s, radians,\n"
          "      labelled NAME|fiber_length ... (NAME: the model directory's name)\n"
          "  dmm check MODEL_DIR [--set key=value]...\n"
          "      validate the model and describe it\n"
          "  dmm table RESULT.csv [--node K] [--panel P] [--rows N]\n"
          "      print a short readable table of a result file\n"
          "  dmm plot series RESULT.csv[=LABEL]... (--node K [--dir x|y] | --column NAME)\n"
          "           -o FILE.svg [--title T] [--xlabel T] [--ylabel T] [--xmin V] [--xmax V]\n"
          "           [--ymin V] [--ymax V] [--max-points N]\n"
          "  dmm plot config MODEL_DIR RESULT.csv -o FILE.svg [--time T] [--magnify K]\n"
          "      SVG figures: a column against time; the initial and final truss\n"
          "Model files: NODES.DAT (or N2.DAT), CONNECT.DAT, SUPPORT.DAT, and optional\n"
          "FORCE.DAT, PANEL.DAT, PARAMS.DAT (see docs/file-formats.md).\n",
          f);
}

static int dmm_command(int argc, char **argv)
{
    if (argc < 2) {
        dmm_usage(stderr);
        return DMM_EXIT_INPUT;
    }
    if (strcmp(argv[1], "run") == 0) {
        return dmm_cli_run(argc - 2, argv + 2);
    }
    if (strcmp(argv[1], "check") == 0) {
        return dmm_cli_check(argc - 2, argv + 2);
    }
    if (strcmp(argv[1], "table") == 0) {
        return dmm_cli_table(argc - 2, argv + 2);
    }
    if (strcmp(argv[1], "plot") == 0) {
        return dmm_cli_plot(argc - 2, argv + 2);
    }
    if (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0 ||
        strcmp(argv[1], "help") == 0) {
        dmm_usage(stdout);
        return DMM_EXIT_OK;
    }
    fprintf(stderr, "dmm: unknown command '%s'\n", argv[1]);
    dmm_usage(stderr);
    return DMM_EXIT_INPUT;
}

/* What a command printed on standard output counts: a full disk or a
 * closed stdout is an error, not a success (dmm_out.h). */
int main(int argc, char **argv)
{
    dmm_out_std_init();
    return dmm_out_std_done("dmm", dmm_command(argc, argv));
}
