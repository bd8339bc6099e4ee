/*
 * fuzz_activation.c - libFuzzer harness for the activation file: every
 * input is act.txt, named by the PARAMS.DAT of the appendix-B model (a
 * short run from t = 0), read, checked and stepped through the schedule
 * it gives (fuzz_util.h).
 *
 *   build/fuzz/fuzz_activation tests/fuzz/corpus-activation -max_total_time=S
 */
#include <string.h>

#include "fuzz_util.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    static const char params[] = "activation_file = act.txt\ndt = 0.025\nduration = 0.125\n";
    (void)argc;
    (void)argv;
    fuzz_write_appendix_b();
    fuzz_write("PARAMS.DAT", (const uint8_t *)params, strlen(params));
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_write("act.txt", data, size);
    fuzz_read_and_step();
    return 0;
}
