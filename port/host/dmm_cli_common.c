/*
 * dmm_cli_common.c - what the commands share: loading a model with its
 * --set overrides, instance storage, the mechanism check.
 */
#include <stdio.h>
#include <string.h>

#include "dmm_cli.h"
#include "dmm_diag.h"

#define DMM_CLI_MAX_SETS 64

int dmm_cli_load(int argc, char **argv, const char *cmd, dmm_input *in,
                 char **rest, int *n_rest)
{
    const char *sets[DMM_CLI_MAX_SETS];
    const char *dir = NULL;
    int n_sets = 0, i;
    dmm_err e;
    *n_rest = 0;
    for (i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--set") == 0 || strncmp(argv[i], "--set=", 6) == 0) {
            const char *kv = argv[i][5] == '=' ? argv[i] + 6 : (i + 1 < argc ? argv[++i] : NULL);
            if (kv == NULL) {
                fprintf(stderr, "dmm %s: --set needs key=value\n", cmd);
                return DMM_EXIT_INPUT;
            }
            if (n_sets == DMM_CLI_MAX_SETS) {
                fprintf(stderr, "dmm %s: more than %d --set options\n", cmd,
                        DMM_CLI_MAX_SETS);
                return DMM_EXIT_INPUT;
            }
            sets[n_sets++] = kv;
        } else if ((strcmp(argv[i], "-o") == 0 || strcmp(argv[i], "--format") == 0 ||
                    strcmp(argv[i], "--units") == 0 || strcmp(argv[i], "--name") == 0) &&
                   i + 1 < argc) {
            /* an option of run's and its value, before or after MODEL_DIR:
               `dmm run -o out.csv MODEL` took out.csv for the model */
            rest[(*n_rest)++] = argv[i];
            rest[(*n_rest)++] = argv[++i];
        } else if (argv[i][0] != '-' && dir == NULL) {
            dir = argv[i];
        } else {
            rest[(*n_rest)++] = argv[i];
        }
    }
    if (dir == NULL) {
        fprintf(stderr, "dmm %s: no MODEL_DIR given (see dmm --help)\n", cmd);
        return DMM_EXIT_INPUT;
    }
    if (dmm_read_model(dir, sets, n_sets, in, &e) != 0) {
        fprintf(stderr, "dmm %s: %s\n", cmd, e.msg);
        return DMM_EXIT_INPUT;
    }
    return DMM_EXIT_OK;
}

static float dmm_cli_state[DMM_MAX_STATE_LEN];
static float dmm_cli_work[DMM_MAX_WORK_LEN];
static uint16_t dmm_cli_index[DMM_MAX_INDEX_LEN];

int dmm_cli_instance(const dmm_input *in, dmm_instance *inst)
{
    dmm_storage mem = DMM_STORAGE(dmm_cli_state, dmm_cli_work, dmm_cli_index);
    dmm_status st = dmm_init(inst, &in->model, &in->p.cfg, &mem);
    if (st == DMM_OK) {
        static float drive[DMM_MAX_DOFS], load[DMM_MAX_DOFS];
        const dmm_schedule *sc = &in->p.sched;
        dmm_inputs x;
        x.excitation = dmm_run_activation(sc, 0);
        x.drive = dmm_run_series(sc, &sc->motion, 0, drive);
        x.load = dmm_run_series(sc, &sc->loads, 0, load);
        st = dmm_reset_inputs(inst, &x);
    }
    if (st != DMM_OK) {
        dmm_err e;
        if (st == DMM_ERR_MODEL) { /* the reader checked the model: its first evaluation */
            dmm_diag_initial(in, "its outputs at rest are not finite", &e);
        } else {
            dmm_err_set(&e, in->params_path[0] != '\0' ? in->params_path : in->dir, 0,
                        "the core refuses the solver configuration or the model's size "
                        "(dmm_init status %d)",
                        (int)st);
        }
        fprintf(stderr, "dmm: %s\n", e.msg);
        return DMM_EXIT_INPUT;
    }
    return DMM_EXIT_OK;
}

void dmm_cli_unknown_name(const dmm_model *m, int unknown, char *buf, size_t cap)
{
    int node = 0, dir = 0;
    int kind = dmm_unknown_describe(m, unknown, &node, &dir);
    if (kind == 0) {
        snprintf(buf, cap, "node %d %c (u%d%c)", node + 1, dir ? 'y' : 'x', node + 1,
                 dir ? 'y' : 'x');
    } else if (kind == 1) {
        snprintf(buf, cap, "the volume constraint of panel %d", node + 1);
    } else {
        snprintf(buf, cap, "unknown %d", unknown);
    }
}

const char *dmm_cli_outcome_name(int outcome)
{
    static const char *const names[] = {"converged", "inaccurate", "not converged",
                                        "singular Jacobian", "non-finite value",
                                        "collapsed bar or panel", "diverged"};
    return outcome >= 0 && outcome <= 6 ? names[outcome] : "unknown outcome";
}

int dmm_cli_probe(const dmm_input *in, dmm_instance *inst)
{
    if (dmm_probe_mechanism(inst) == DMM_OK) {
        return DMM_EXIT_OK;
    }
    if (inst->info.outcome == (uint8_t)DMM_SINGULAR) {
        /* single precision cannot tell a long, nearly parallel muscle's
           small pivot from a mechanism's rounding: double decides
           (dmm_diag.h, dmm_diag_mechanism) */
        int failed = -1;
        if (dmm_diag_mechanism(&in->model, &failed) == 0) {
            return DMM_EXIT_OK;
        }
        if (failed >= 0) {
            inst->info.failed_unknown = (int16_t)failed;
        }
    }
    if (inst->info.outcome == (uint8_t)DMM_SINGULAR) {
        char what[128];
        dmm_cli_unknown_name(&in->model, inst->info.failed_unknown, what, sizeof what);
        if (strncmp(what, "node", 4) == 0) {
            fprintf(stderr,
                    "dmm: %s: the structure is a mechanism: %s is unrestrained "
                    "(the first Jacobian, bars and volume constraints without "
                    "inertia, is singular; add a support or a bar)\n",
                    in->support_path, what);
        } else {
            fprintf(stderr,
                    "dmm: %s: %s cannot act: the first Jacobian is singular at "
                    "its multiplier (are all its nodes fixed?)\n",
                    in->panel_path, what);
        }
    } else {
        dmm_err e;
        dmm_diag_initial(in, dmm_cli_outcome_name(inst->info.outcome), &e);
        fprintf(stderr, "dmm: %s\n", e.msg);
    }
    return DMM_EXIT_INPUT;
}
