/*
 * fuzz_reader.c - libFuzzer harness for the model reader, PARAMS.DAT and
 * the activation file, and for the core on whatever model gets through.
 *
 * An input is up to seven file contents separated by the byte 0xFF:
 * N2.DAT, CONNECT.DAT, SUPPORT.DAT, FORCE.DAT, PANEL.DAT, PARAMS.DAT,
 * act.txt (an empty chunk: the file is absent).  They are written to a
 * scratch directory and read with dmm_read_model, exactly as the CLI does,
 * then checked and stepped (fuzz_util.h).
 *
 *   build/fuzz/fuzz_reader tests/fuzz/corpus -runs=N
 */
#include "fuzz_util.h"

static const char *const fuzz_names[7] = {"N2.DAT",    "CONNECT.DAT", "SUPPORT.DAT",
                                          "FORCE.DAT", "PANEL.DAT",   "PARAMS.DAT",
                                          "act.txt"};

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    size_t start = 0, i;
    int k = 0;
    for (i = 0; i <= size && k < 7; i++) {
        if (i == size || data[i] == 0xFF) {
            fuzz_write(fuzz_names[k++], data + start, i - start);
            start = i + 1;
        }
    }
    for (; k < 7; k++) {
        fuzz_write(fuzz_names[k], NULL, 0);
    }
    fuzz_read_and_step();
    return 0;
}
