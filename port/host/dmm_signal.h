/*
 * dmm_signal.h - time-series input files on the host (SPEC.md sections 6,
 * 6a, 8): activation_file, excitation_file, motion_file, load_file.
 *
 * Two forms, told apart by the content (docs/file-formats.md, "Input files
 * in time"):
 *   - plain text: rows `t v1 v2 ...`, fields separated by blanks or one
 *     comma (an empty field, as in "0.1,,0.2", is refused), `#` comments,
 *     blank lines skipped;
 *   - OpenSim storage (.sto / .mot): header lines up to a line `endheader`,
 *     then a label line whose first label is `time`, then rows with one
 *     field per label.  The wanted columns are found by label when every
 *     one of spec->labels is present (other columns are ignored), else
 *     taken in order when there are exactly spec->cols data columns.
 * A file named *.sto or *.mot must be storage.  CRLF, a trailing 0x1A and
 * a UTF-8 byte order mark are accepted (dmm_text).  Every refusal is
 * "path:line: problem" (line 0 for the file as a whole).
 *
 * The caller owns the storage: before dmm_signal_read, out->t must hold
 * out->cap floats and out->v spec->cols * out->cap floats; a file with more
 * samples is refused.  Checks that need the model (a motion 0 at
 * start_time, how many DOFs are driven) are the caller's; dmm_signal_at
 * gives it the interpolated value for them.
 */
#ifndef DMM_SIGNAL_H
#define DMM_SIGNAL_H

#include <stdint.h>

#include "dmm_text.h"

/* The longest label or data line read (characters, after its comment is
 * cut off); a longer one is refused.  Header lines have no limit. */
#ifndef DMM_SIGNAL_MAX_LINE
#define DMM_SIGNAL_MAX_LINE 65536
#endif

/* Samples, column-major. */
typedef struct {
    const char *path;        /* the path read (not copied: the caller's string) */
    float *t;                /* [len] times, strictly increasing (s) */
    float *v;                /* [cols * len]: value column c at v + c * len */
    uint32_t len, cols, cap; /* cap: samples t and v hold (set by the caller) */
    uint32_t *line;          /* [cap] the file line of each sample, or NULL */
} dmm_signal;

/* What the file must hold. */
typedef struct {
    uint32_t cols;             /* value columns wanted, >= 1 */
    const char *const *labels; /* [cols] storage labels (matched ignoring
                                * case), or NULL: storage columns in order */
    const char *what;          /* "activation", "excitation", "motion", "load" */
    float lo, hi;              /* every value within [lo, hi]; +-FLT_MAX: none */
} dmm_signal_spec;

/* Reads path into out (out->t, out->v, out->cap set by the caller; sets
 * out->path, out->len >= 1, out->cols = spec->cols).  Returns 0, or -1
 * with *e set and out->len = 0. */
int dmm_signal_read(const char *path, const dmm_signal_spec *spec,
                    dmm_signal *out, dmm_err *e);

/* The file `name` given by PARAMS key `key` on src_path:src_line: relative
 * to the model directory dir unless absolute; its last component matched
 * ignoring case when the exact name does not exist.  Writes the path
 * (DMM_TEXT_PATH bytes) and returns 0, or -1 with *e
 * "src_path:src_line: key 'name' is missing (no dir/name)". */
int dmm_signal_locate(const char *dir, const char *name, const char *key,
                      const char *src_path, uint32_t src_line, char *path,
                      dmm_err *e);

/* Column col at time t: linear interpolation between samples, held before
 * the first and after the last (as the core's activation table).  For the
 * host's checks; 0 when there are no samples. */
float dmm_signal_at(const dmm_signal *s, uint32_t col, float t);

#endif /* DMM_SIGNAL_H */
