/*
 * fuzz_util.h - what the libFuzzer harnesses share: a scratch directory,
 * writing an input's files into it, and reading and stepping the model
 * there as the CLI does.
 */
#ifndef FUZZ_UTIL_H
#define FUZZ_UTIL_H

#include <stddef.h>
#include <stdint.h>

#include "dmm_reader.h"

/* The scratch directory (made on the first call): path of `name` in it. */
const char *fuzz_path(const char *name);

/* Writes n bytes as file `name` of the scratch directory; n == 0 (or
 * p == NULL) removes it. */
void fuzz_write(const char *name, const uint8_t *p, size_t n);

/* Writes the appendix-B model (thesis appendix B, without PARAMS.DAT)
 * into the scratch directory. */
void fuzz_write_appendix_b(void);

/* Reads the scratch directory with dmm_read_model (forgetting the inputs
 * of the previous input first); a model that is accepted is checked for
 * mechanisms and stepped a few times with two fixed iterations: every
 * output must stay finite, a failed step must leave the state as it was,
 * a refusal must say why.  Aborts otherwise. */
void fuzz_read_and_step(void);

#endif /* FUZZ_UTIL_H */
