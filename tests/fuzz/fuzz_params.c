/*
 * fuzz_params.c - libFuzzer harness for PARAMS.DAT alone: every input is
 * the PARAMS.DAT of the appendix-B model (whose other files are as the
 * thesis prints them), read, checked and stepped (fuzz_util.h).  The
 * reader harness mutates all files at once; this one spends its time on
 * keys, values, ranges and their interplay with the model.
 *
 *   build/fuzz/fuzz_params tests/fuzz/corpus-params -max_total_time=S
 */
#include "fuzz_util.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    fuzz_write_appendix_b();
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_write("PARAMS.DAT", data, size);
    fuzz_read_and_step();
    return 0;
}
