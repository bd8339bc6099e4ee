/*
 * test_signal.c - the time-series input files (port/host/dmm_signal.c,
 * SPEC.md section 8 and docs/limb-decisions.md): plain text and OpenSim storage, the
 * values read, both ways of matching storage columns, every refusal with
 * its exact "path:line: problem", the file lookup, and the interpolation
 * the host's checks use.  Files are written to a scratch directory.
 */
#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dmm_signal.h"
#include "dmm_test.h"
#include "dmm_text.h" /* dmm_err */

#define CAP 8u
#define COLS 4u

static char dir[256];
static char path[DMM_TEXT_PATH];
static float ts[CAP];
static float vs[COLS * CAP];
static dmm_signal sig;
static dmm_err err;

static const char *const motion_labels[3] = {"u3x", "u3y", "u4x"};

static dmm_signal_spec spec(uint32_t cols, const char *const *labels,
                            const char *what, float lo, float hi)
{
    dmm_signal_spec s;
    s.cols = cols;
    s.labels = labels;
    s.what = what;
    s.lo = lo;
    s.hi = hi;
    return s;
}

static const dmm_signal_spec *activation(void)
{
    static const char *const label[1] = {"activation"};
    static dmm_signal_spec s;
    s = spec(1, label, "activation", 0.0f, 1.0f);
    return &s;
}

static const dmm_signal_spec *motion(void)
{
    static dmm_signal_spec s;
    s = spec(3, motion_labels, "motion", -FLT_MAX, FLT_MAX);
    return &s;
}

/* Writes `size` bytes of text to dir/name; path holds its path. */
static void write_bytes(const char *name, const char *text, size_t size)
{
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, size, f), size);
    assert_int_equal(fclose(f), 0);
}

static void write_file(const char *name, const char *text)
{
    write_bytes(name, text, strlen(text));
}

static int read_cap(const dmm_signal_spec *s, uint32_t cap)
{
    memset(ts, 0, sizeof ts);
    memset(vs, 0, sizeof vs);
    memset(&err, 0, sizeof err);
    sig.t = ts;
    sig.v = vs;
    sig.cap = cap;
    sig.len = 12345u;
    return dmm_signal_read(path, s, &sig, &err);
}

static void accept(const char *name, const char *text, const dmm_signal_spec *s)
{
    write_file(name, text);
    if (read_cap(s, CAP) != 0) {
        fail_msg("refused: %s", err.msg);
    }
    assert_ptr_equal(sig.path, path);
    assert_int_equal(sig.cols, s->cols);
}

/* The file is refused with exactly "<path><suffix>", and nothing read. */
static void refuse_cap(const char *name, const char *text, const dmm_signal_spec *s,
                       uint32_t cap, const char *suffix)
{
    char want[sizeof err.msg];
    write_file(name, text);
    assert_int_equal(read_cap(s, cap), -1);
    snprintf(want, sizeof want, "%s%s", path, suffix);
    assert_string_equal(err.msg, want);
    assert_int_equal(sig.len, 0);
}

static void refuse(const char *name, const char *text, const dmm_signal_spec *s,
                   const char *suffix)
{
    refuse_cap(name, text, s, CAP, suffix);
}

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/dmm-test-signal-XXXXXX");
    return mkdtemp(dir) == NULL ? -1 : 0;
}

static int teardown(void **state)
{
    char cmd[300];
    (void)state;
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

/* --------------------------------------------------------------- plain */

static void test_plain_one_column(void **state)
{
    (void)state;
    accept("a.txt",
           "# t a\n"
           "0 0\n"
           "\n"
           "0.5, 0.25   # a comment\n"
           "\t1\t1\n",
           activation());
    assert_int_equal(sig.len, 3);
    assert_true(ts[0] == 0.0f && ts[1] == 0.5f && ts[2] == 1.0f);
    assert_true(vs[0] == 0.0f && vs[1] == 0.25f && vs[2] == 1.0f);
}

/* Columns are filled cap apart and closed up to len apart at the end. */
static void test_plain_columns_are_column_major(void **state)
{
    uint32_t c, k;
    (void)state;
    accept("m.txt",
           "0 0 0 0\n"
           "0.1,1,2,3\n"
           "0.2 -1e-3 2.5e1 .5\n",
           motion());
    assert_int_equal(sig.len, 3);
    {
        static const float want[3][3] = {{0.0f, 1.0f, -1e-3f},
                                         {0.0f, 2.0f, 25.0f},
                                         {0.0f, 3.0f, 0.5f}};
        for (c = 0; c < 3; c++) {
            for (k = 0; k < 3; k++) {
                assert_true(sig.v[c * sig.len + k] == want[c][k]);
            }
        }
    }
    /* a full store needs no moving */
    accept("full.txt", "0 1 2 3\n1 4 5 6\n2 7 8 9\n3 1 1 1\n4 2 2 2\n5 3 3 3\n"
                       "6 4 4 4\n7 5 5 5\n", motion());
    assert_int_equal(sig.len, CAP);
    assert_true(sig.v[0] == 1.0f && sig.v[CAP] == 2.0f && sig.v[2u * CAP + 7u] == 5.0f);
}

/* CRLF, a DOS end-of-file byte with junk after it, a UTF-8 byte order
 * mark, tabs, a comma with blanks around it. */
static void test_plain_crlf_eof_bom(void **state)
{
    static const char text[] = "\xEF\xBB\xBF# excitation\r\n0\t0.1\r\n\r\n1 , 0.2\r\n"
                               "\x1A" "\r\n";
    static const char cut[] = "0 0.1\n\x1A" "2 0.3\n"; /* 0x1A not at the end */
    const char *const label[1] = {"excitation"};
    dmm_signal_spec s = spec(1, label, "excitation", 0.0f, 1.0f);
    (void)state;
    write_bytes("e.txt", text, sizeof text - 1u);
    assert_int_equal(read_cap(&s, CAP), 0);
    assert_int_equal(sig.len, 2);
    assert_true(ts[1] == 1.0f && vs[0] == 0.1f && vs[1] == 0.2f);
    /* issue 14: a 0x1A followed by more than blanks would drop the rest */
    write_bytes("e.txt", cut, sizeof cut - 1u);
    assert_int_equal(read_cap(&s, CAP), -1);
}

static void test_plain_refusals(void **state)
{
    const char *const exc[1] = {"excitation"};
    dmm_signal_spec e = spec(1, exc, "excitation", 0.0f, 1.0f);
    dmm_signal_spec loads = spec(3, NULL, "load", -FLT_MAX, FLT_MAX);
    dmm_signal_spec one = spec(1, NULL, "load", -FLT_MAX, 100.0f);
    dmm_signal_spec pos = spec(1, NULL, "load", 0.0f, FLT_MAX);
    (void)state;
    /* column counts, with the labels or the count of values expected */
    refuse("a.txt", "0 0\n0.1 0.5 0.7\n", activation(),
           ":2: expected 2 fields (time activation), found 3");
    refuse("m.txt", "# motion\n0 0 0\n", motion(),
           ":2: expected 4 fields (time u3x u3y u4x), found 3");
    refuse("l.txt", "0 1\n", &loads, ":1: expected 4 fields (time and 3 load values), found 2");
    refuse("l.txt", "0 1 2\n", &one, ":1: expected 2 fields (time load), found 3");
    /* numbers: the whole field, finite; named by their column */
    refuse("m.txt", "0 0 0 0\n0.1 0 abc 0\n", motion(),
           ":2: motion u3y 'abc' is not a number");
    refuse("m.txt", "0 0 0 1.2.3\n", motion(), ":1: motion u4x '1.2.3' is not a number");
    refuse("l.txt", "0 1 2 inf\n", &loads, ":1: load 3 'inf' is not a finite number");
    refuse("l.txt", "0 1 nan 3\n", &loads, ":1: load 2 'nan' is not a finite number");
    refuse("l.txt", "0 1e999 2 3\n", &loads, ":1: load 1 '1e999' is not a finite number");
    refuse("a.txt", "x 0\n", activation(), ":1: time 'x' is not a number");
    refuse("a.txt", "0 0\n1e40 0\n", activation(), ":2: time '1e40' is not a finite number");
    /* ranges */
    refuse("e.txt", "0 0\n0.1 1.5\n", &e, ":2: excitation 1.5 is outside [0, 1]");
    refuse("e.txt", "0 -0.001\n", &e, ":1: excitation -0.001 is outside [0, 1]");
    refuse("l.txt", "0 100.5\n", &one, ":1: load 100.5 is above 100");
    refuse("l.txt", "0 -1\n", &pos, ":1: load -1 is below 0");
    /* times strictly increasing */
    refuse("a.txt", "0 0\n0.05 0.5\n0.05 0.6\n", activation(),
           ":3: time 0.05 does not increase (previous sample at 0.05); times must be "
           "strictly increasing");
    refuse("a.txt", "0 0\n-1 0.5\n", activation(),
           ":2: time -1 does not increase (previous sample at 0); times must be "
           "strictly increasing");
    /* no samples */
    refuse("a.txt", "# nothing\n\n", activation(), ": no samples (lines 'time activation')");
    refuse("a.txt", "", activation(), ": no samples (lines 'time activation')");
    refuse("l.txt", "  \r\n", &loads, ": no samples (lines 'time and 3 load values')");
    /* a line of separators only */
    refuse("a.txt", ",,\n", activation(), ":1: expected 2 fields (time activation), found 0");
    /* an empty field, which closed up would move the values after it into
     * the wrong columns */
#define HOLE ": empty field: two commas with nothing between them, or a comma at the " \
             "start or end of the row (fields are separated by blanks or one comma)"
    refuse("m.txt", "0, 0, 0, 0\n0.1,, 0.2, 0, 0\n", motion(), ":2" HOLE);
    refuse("m.txt", "0, 0, 0, 0,\n", motion(), ":1" HOLE);
    refuse("m.txt", " , 0, 0, 0, 0\n", motion(), ":1" HOLE);
    refuse("m.txt", "0 ,\t, 0 0 0\n", motion(), ":1" HOLE);
#undef HOLE
    accept("m.txt", "0 , 0,0 ,\t0\n", motion());
}

static void test_capacity(void **state)
{
    (void)state;
    refuse_cap("a.txt", "0 0\n1 0.5\n2 1\n", activation(), 2u, ":3: more than 2 samples");
    write_file("a.txt", "0 0\n1 0.5\n");
    assert_int_equal(read_cap(activation(), 2u), 0);
    assert_int_equal(sig.len, 2);
    refuse_cap("a.txt", "0 0\n", activation(), 0u, ":1: more than 0 samples");
}

/* A label or data line of DMM_SIGNAL_MAX_LINE characters is read; one more
 * is refused (a long comment is not part of the line). */
static void test_line_length(void **state)
{
    size_t n = DMM_SIGNAL_MAX_LINE;
    char *text = malloc(n + 64u);
    char want[128];
    (void)state;
    assert_non_null(text);
    memset(text, ' ', n - 3u);
    memcpy(text + n - 3u, "0 1\n", 5u);
    accept("long.txt", text, activation());
    assert_int_equal(sig.len, 1);
    memset(text, ' ', n - 2u);
    memcpy(text + n - 2u, "0 1\n", 5u);
    snprintf(want, sizeof want, ":1: line is longer than %d characters", DMM_SIGNAL_MAX_LINE);
    refuse("long.txt", text, activation(), want);
    memcpy(text, "0 1 #", 5u);
    memcpy(text + n - 2u, "xx x\n", 6u);
    accept("long.txt", text, activation());
    free(text);
}

/* ------------------------------------------------------------- storage */

static const char sto_head[] = "motion\nversion=1\nnRows=3\nnColumns=5\ninDegrees=no\n"
                               "# a comment in the header\nendheader\n";

/* Labels matched ignoring case and order; other columns ignored (even
 * if they are not numbers). */
static void test_storage_by_label(void **state)
{
    char text[512];
    (void)state;
    snprintf(text, sizeof text,
             "%s"
             "Time\tU4X\tangle\tu3x\tu3y\r\n"
             "0\t0\tnan\t0\t0\r\n"
             "0.1\t4\tx\t3\t-3\r\n"
             "\n"
             "0.2\t8\t1\t6\t-6\r\n",
             sto_head);
    accept("m.sto", text, motion());
    assert_int_equal(sig.len, 3);
    assert_true(ts[2] == 0.2f);
    assert_true(sig.v[0 * 3 + 2] == 6.0f);  /* u3x */
    assert_true(sig.v[1 * 3 + 2] == -6.0f); /* u3y */
    assert_true(sig.v[2 * 3 + 1] == 4.0f);  /* u4x */
}

/* Without every label present, the columns are taken in order when there
 * are as many as wanted; named by the file's labels in messages. */
static void test_storage_in_order(void **state)
{
    dmm_signal_spec nolab = spec(3, NULL, "motion", -FLT_MAX, FLT_MAX);
    char text[512];
    (void)state;
    snprintf(text, sizeof text, "%stime a b u3x\n0 1 2 3\n1 4 5 6\n", sto_head);
    accept("m.mot", text, motion());
    assert_int_equal(sig.len, 2);
    assert_true(sig.v[0] == 1.0f && sig.v[2] == 2.0f && sig.v[5] == 6.0f);
    accept("m.mot", text, &nolab);
    assert_true(sig.v[1] == 4.0f && sig.v[3] == 5.0f);
    snprintf(text, sizeof text, "%stime a b u3x\n0 1 2 3\n1 4 5 z\n", sto_head);
    refuse("m.mot", text, motion(), ":10: motion u3x 'z' is not a number");
    snprintf(text, sizeof text, "%stime a b c\n0 1 2 3\n1 4 x 6\n", sto_head);
    refuse("m.mot", text, &nolab, ":10: motion b 'x' is not a number");
    /* one column: the activation's own name */
    accept("a.sto", "endheader\ntime\tforce\n0 0.5\n", activation());
    assert_true(sig.v[0] == 0.5f);
    refuse("a.sto", "endheader\ntime,force\n0, 1.5\n", activation(),
           ":3: activation 1.5 is outside [0, 1]");
}

/* A file that is not named .sto but has an `endheader` line is storage;
 * a .sto / .mot without one is refused. */
static void test_storage_recognised(void **state)
{
    (void)state;
    accept("m.txt", "header\n  EndHeader  # done\ntime u3x u3y u4x\n0 1 2 3\n", motion());
    assert_true(sig.len == 1u && sig.v[2] == 3.0f);
    refuse("m.sto", "0 0 0 0\n", motion(),
           ": no 'endheader' line: an OpenSim storage file (.sto, .mot) has header "
           "lines ending with one, then the column labels");
    refuse("m.MOT", "name\n# endheader\n0 0 0 0\n", motion(),
           ": no 'endheader' line: an OpenSim storage file (.sto, .mot) has header "
           "lines ending with one, then the column labels");
}

static void test_storage_refusals(void **state)
{
    dmm_signal_spec nolab = spec(3, NULL, "motion", -FLT_MAX, FLT_MAX);
    char text[512];
    (void)state;
    refuse("m.sto", "name\nendheader\n# labels?\n\n", motion(),
           ":2: 'endheader' is not followed by a line of column labels (time, then "
           "one per column)");
    refuse("m.sto", "endheader\nt u3x u3y u4x\n0 0 0 0\n", motion(),
           ":2: the first column label is 't', not 'time' (the line after 'endheader' "
           "labels the columns, time first)");
    refuse("m.sto", "endheader\n,\n0 0 0 0\n", motion(),
           ":2: the first column label is '', not 'time' (the line after 'endheader' "
           "labels the columns, time first)");
    /* a label missing and a count that does not match: the first missing one */
    refuse("m.sto", "endheader\ntime u3x u3y\n0 0 0\n", motion(),
           ":2: no column labelled 'u4x', and 2 data columns for 3 motion inputs "
           "(columns are matched by label, or taken in order when there are as many "
           "as inputs)");
    refuse("m.sto", "endheader\ntime u4x a b c\n0 0 0 0 0\n", motion(),
           ":2: no column labelled 'u3x', and 4 data columns for 3 motion inputs "
           "(columns are matched by label, or taken in order when there are as many "
           "as inputs)");
    refuse("m.sto", "endheader\ntime a b\n0 0 0\n", &nolab,
           ":2: expected 3 data columns after time (motion), found 2");
    /* duplicate labels (ignoring case), whichever columns are wanted */
    refuse("m.sto", "endheader\ntime u3x u3y U3X u4x\n0 0 0 0 0\n", motion(),
           ":2: columns 2 and 4 have the same label 'U3X'");
    refuse("m.sto", "endheader\ntime a b a\n0 0 0 0\n", &nolab,
           ":2: columns 2 and 4 have the same label 'a'");
    refuse("m.sto", "endheader\ntime x time y\n0 0 0 0\n", &nolab,
           ":2: columns 1 and 3 have the same label 'time'");
    /* rows have one field per label */
    refuse("m.sto", "endheader\ntime u3x u3y u4x extra\n0 0 0 0 0\n1 0 0 0\n", motion(),
           ":4: expected 5 fields, one per label on line 2, found 4");
    /* the row checks of plain text */
    refuse("m.sto", "endheader\ntime u3x u3y u4x\n0 0 0 0\n0 1 1 1\n", motion(),
           ":4: time 0 does not increase (previous sample at 0); times must be "
           "strictly increasing");
    refuse("m.sto", "endheader\ntime u3x u3y u4x\n0 0 0 1e39\n", motion(),
           ":3: motion u4x '1e39' is not a finite number");
    snprintf(text, sizeof text, "%stime u3x u3y u4x\n", sto_head);
    refuse("m.sto", text, motion(), ": no samples (rows after the labels on line 8)");
    refuse_cap("m.sto", "endheader\ntime u3x u3y u4x\n0 0 0 0\n1 0 0 0\n", motion(), 1u,
               ":4: more than 1 samples");
}

static void test_unreadable(void **state)
{
    char want[DMM_TEXT_PATH + 64];
    (void)state;
    snprintf(path, sizeof path, "%s/none.txt", dir);
    assert_int_equal(read_cap(activation(), CAP), -1);
    snprintf(want, sizeof want, "%s: cannot open: No such file or directory", path);
    assert_string_equal(err.msg, want);
    assert_int_equal(sig.len, 0);
    write_bytes("nul.txt", "0 0\0\n", 5u);
    assert_int_equal(read_cap(activation(), CAP), -1);
    assert_non_null(strstr(err.msg, "contains a NUL byte"));
}

/* -------------------------------------------------------------- locate */

static void test_locate(void **state)
{
    char found[DMM_TEXT_PATH], want[DMM_TEXT_PATH + 128], sub[300];
    dmm_err e;
    (void)state;
    write_file("Motion.TXT", "0 0\n");
    assert_int_equal(dmm_signal_locate(dir, "Motion.TXT", "motion_file", "P", 3, found, &e), 0);
    assert_string_equal(found, path);
    assert_int_equal(dmm_signal_locate(dir, "motion.txt", "motion_file", "P", 3, found, &e), 0);
    assert_string_equal(found, path); /* the name as on disk */
    assert_int_equal(dmm_signal_locate("/nowhere", path, "motion_file", "P", 3, found, &e), 0);
    assert_string_equal(found, path); /* absolute */
    snprintf(sub, sizeof sub, "%s/data", dir);
    assert_int_equal(mkdir(sub, 0700), 0);
    write_file("data/load.sto", "endheader\n");
    assert_int_equal(dmm_signal_locate(dir, "data/LOAD.STO", "load_file", "P", 3, found, &e), 0);
    assert_string_equal(found, path);
    /* missing: the PARAMS.DAT line that named it */
    assert_int_equal(
        dmm_signal_locate(dir, "absent.txt", "motion_file", "M/PARAMS.DAT", 4, found, &e), -1);
    snprintf(want, sizeof want,
             "M/PARAMS.DAT:4: motion_file 'absent.txt' is missing (no %s/absent.txt)", dir);
    assert_string_equal(e.msg, want);
    assert_int_equal(
        dmm_signal_locate(dir, "nodir/m.txt", "load_file", "M/PARAMS.DAT", 5, found, &e), -1);
    snprintf(want, sizeof want,
             "M/PARAMS.DAT:5: load_file 'nodir/m.txt' is missing (no %s/nodir/m.txt)", dir);
    assert_string_equal(e.msg, want);
    /* two names that differ only in case: which ones */
    write_file("data/Two.txt", "0 0\n");
    write_file("data/TWO.txt", "0 0\n");
    assert_int_equal(
        dmm_signal_locate(dir, "data/two.txt", "load_file", "P", 5, found, &e), -1);
    assert_non_null(strstr(e.msg, "exist; keep one"));
}

/* ------------------------------------------------------------------ at */

/* The core's activation-table arithmetic: held outside, exact at the
 * samples, w = (t - t0)/(t1 - t0), v0 + w (v1 - v0) between. */
static void test_at(void **state)
{
    float t, w;
    uint32_t k;
    (void)state;
    accept("m.txt", "0.1 1 10 -1\n0.2 2 20 -2\n0.4 4 0 -4\n0.5 5 50 -5\n", motion());
    assert_true(dmm_signal_at(&sig, 0, -1.0f) == 1.0f);
    assert_true(dmm_signal_at(&sig, 1, 0.1f) == 10.0f);
    assert_true(dmm_signal_at(&sig, 2, 0.5f) == -5.0f);
    assert_true(dmm_signal_at(&sig, 2, 9.0f) == -5.0f);
    for (k = 0; k < 4; k++) {
        assert_true(dmm_signal_at(&sig, 1, sig.t[k]) == sig.v[sig.len + k]);
    }
    t = 0.3f;
    w = (t - 0.2f) / (0.4f - 0.2f);
    assert_true(dmm_signal_at(&sig, 1, t) == 20.0f + w * (0.0f - 20.0f));
    assert_close(dmm_signal_at(&sig, 1, 0.45f), 25.0, 1e-5, 0.0);
    assert_close(dmm_signal_at(&sig, 0, 0.15f), 1.5, 1e-6, 0.0);
    assert_true(dmm_signal_at(&sig, 3, 0.3f) == 0.0f); /* no such column */
    sig.len = 0;
    assert_true(dmm_signal_at(&sig, 0, 0.3f) == 0.0f);
}

/* Every interval of a full table found by the binary search. */
static void test_at_search(void **state)
{
    uint32_t k;
    (void)state;
    accept("a.txt", "0 0\n0.1 0.1\n0.3 0.3\n0.35 0.35\n0.5 0.5\n0.6 0.6\n0.9 0.9\n1 1\n",
           activation());
    assert_int_equal(sig.len, CAP);
    for (k = 0; k + 1u < CAP; k++) {
        float t = 0.5f * (sig.t[k] + sig.t[k + 1u]);
        assert_close(dmm_signal_at(&sig, 0, t), (double)t, 1e-6, 0.0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_plain_one_column),
        cmocka_unit_test(test_plain_columns_are_column_major),
        cmocka_unit_test(test_plain_crlf_eof_bom),
        cmocka_unit_test(test_plain_refusals),
        cmocka_unit_test(test_capacity),
        cmocka_unit_test(test_line_length),
        cmocka_unit_test(test_storage_by_label),
        cmocka_unit_test(test_storage_in_order),
        cmocka_unit_test(test_storage_recognised),
        cmocka_unit_test(test_storage_refusals),
        cmocka_unit_test(test_unreadable),
        cmocka_unit_test(test_locate),
        cmocka_unit_test(test_at),
        cmocka_unit_test(test_at_search),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
