/*
 * dmm_cli.h - the commands of the host program `dmm`.
 *
 * Exit status: 0 success; 1 the simulation failed (a step did not
 * succeed); 2 invalid input or usage (a message on stderr names the file,
 * the line and the problem).  No command leaves a partial output file.
 */
#ifndef DMM_CLI_H
#define DMM_CLI_H

#include "dmm_reader.h"

#define DMM_EXIT_OK 0
#define DMM_EXIT_FAILED 1
#define DMM_EXIT_INPUT 2

int dmm_cli_run(int argc, char **argv);
int dmm_cli_check(int argc, char **argv);
int dmm_cli_table(int argc, char **argv);
int dmm_cli_plot(int argc, char **argv);

/* Reads the model of argv-style arguments shared by run and check:
 * MODEL_DIR and any --set key=value (others are left for the caller:
 * `rest` receives them, *n_rest their count).  Prints the error and
 * returns nonzero on failure. */
int dmm_cli_load(int argc, char **argv, const char *cmd, dmm_input *in,
                 char **rest, int *n_rest);

/* Instance storage for any model within dmm_capacity.h, and an instance
 * put at rest with activation a(start_time).  Prints errors. */
int dmm_cli_instance(const dmm_input *in, dmm_instance *inst);

/* Checks that the first step's Jacobian is regular (the structure is not
 * a mechanism).  Prints the error naming the unrestrained DOF. */
int dmm_cli_probe(const dmm_input *in, dmm_instance *inst);

/* "node 3 y (u3y)" or "the volume constraint of panel 2". */
void dmm_cli_unknown_name(const dmm_model *m, int unknown, char *buf,
                          size_t cap);

const char *dmm_cli_outcome_name(int outcome);

#endif /* DMM_CLI_H */
