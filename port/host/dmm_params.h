/*
 * dmm_params.h - PARAMS.DAT, the command line's --set key=value overrides
 * and the activation file: parsed, range-checked, turned into the
 * material, the solver configuration and the activation schedule.
 */
#ifndef DMM_PARAMS_H
#define DMM_PARAMS_H

#include "dmm_reader.h"

/* Reads in->params_path (if any), applies sets, validates everything,
 * reads the activation file.  Needs in->n_nodes.  0 or -1 with *e. */
int dmm_params_read(dmm_input *in, const char *const *sets, int n_sets,
                    dmm_err *e);

/* Message for a builder error about the material or the muscle's ends. */
int dmm_params_build_error(const dmm_input *in, const dmm_build_report *r,
                           dmm_err *e);

#endif /* DMM_PARAMS_H */
