/*
 * dmm_out.c - output files written whole or not at all (the rule is in
 * dmm_out.h), the temporaries a signal must not leave behind, and the
 * standard streams.
 */
#include "dmm_out.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dmm_cli.h"
#include "dmm_in.h"

#define DMM_OUT_SLOTS 16
#define DMM_OUT_MAX_SET 4

/* ------------------------------------------------ temporaries, signals */

/* What the signal handler removes.  A slot's path is written before its
 * kind says it is in use, with the signals blocked. */
static char dmm_out_path[DMM_OUT_SLOTS][DMM_OUT_PATH];
static volatile sig_atomic_t dmm_out_kind[DMM_OUT_SLOTS]; /* 0 free, 1 file, 2 dir */
static int dmm_out_installed;

/* The signals that end a program by default and can be caught.  Not the
 * timer signals (SIGALRM, SIGVTALRM, SIGPROF): profilers and libFuzzer's
 * -timeout use them, and nothing sends them to a tool from outside. */
static const int dmm_out_signals[] = {SIGHUP,  SIGINT,  SIGQUIT, SIGTERM, SIGPIPE,
                                      SIGUSR1, SIGUSR2, SIGXCPU, SIGXFSZ};
#define DMM_OUT_N_SIGNALS (sizeof dmm_out_signals / sizeof dmm_out_signals[0])

/* Removes every temporary, files before directories, then lets the signal
 * end the program as it would have (async-signal-safe calls only). */
static void dmm_out_on_signal(int sig)
{
    sig_atomic_t pass;
    int k;
    for (pass = 1; pass <= 2; pass++) {
        for (k = 0; k < DMM_OUT_SLOTS; k++) {
            if (dmm_out_kind[k] == pass && pass == 1) {
                (void)unlink(dmm_out_path[k]);
            } else if (dmm_out_kind[k] == pass) {
                (void)rmdir(dmm_out_path[k]);
            }
        }
    }
    (void)signal(sig, SIG_DFL);
    (void)raise(sig); /* delivered when the handler returns */
}

static void dmm_out_signal_set(sigset_t *set)
{
    size_t k;
    sigemptyset(set);
    for (k = 0; k < DMM_OUT_N_SIGNALS; k++) {
        sigaddset(set, dmm_out_signals[k]);
    }
}

/* The handler, for every signal of the list that is not ignored (nohup
 * and the like ignore SIGHUP on purpose: it stays ignored). */
static void dmm_out_install(void)
{
    struct sigaction sa, old;
    size_t k;
    if (dmm_out_installed) {
        return;
    }
    dmm_out_installed = 1;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = dmm_out_on_signal;
    dmm_out_signal_set(&sa.sa_mask);
    for (k = 0; k < DMM_OUT_N_SIGNALS; k++) {
        if (sigaction(dmm_out_signals[k], NULL, &old) == 0 && old.sa_handler != SIG_IGN) {
            (void)sigaction(dmm_out_signals[k], &sa, NULL);
        }
    }
}

void dmm_out_block(sigset_t *saved)
{
    sigset_t set;
    dmm_out_signal_set(&set);
    (void)sigprocmask(SIG_BLOCK, &set, saved);
}

void dmm_out_unblock(const sigset_t *saved)
{
    (void)sigprocmask(SIG_SETMASK, saved, NULL);
}

int dmm_out_track(const char *path, int dir)
{
    sigset_t saved;
    int k;
    dmm_out_install();
    dmm_out_block(&saved);
    for (k = 0; k < DMM_OUT_SLOTS && dmm_out_kind[k] != 0; k++) {
    }
    if (k < DMM_OUT_SLOTS) {
        snprintf(dmm_out_path[k], DMM_OUT_PATH, "%s", path);
        dmm_out_kind[k] = dir ? 2 : 1;
    }
    dmm_out_unblock(&saved);
    return k < DMM_OUT_SLOTS ? k : -1;
}

void dmm_out_untrack(int slot)
{
    if (slot >= 0 && slot < DMM_OUT_SLOTS) {
        dmm_out_kind[slot] = 0;
    }
}

/* ------------------------------------------------------ standard streams */

void dmm_out_std_init(void)
{
    int fd;
    for (fd = 0; fd <= 2; fd++) {
        if (fcntl(fd, F_GETFD) < 0 && errno == EBADF) {
            int got = open("/dev/null", O_RDONLY);
            if (got >= 0 && got != fd) {
                close(got);
            }
        }
    }
}

int dmm_out_std_done(const char *prog, int rc)
{
    int flushed = fflush(stdout) == 0;
    int err = errno;
    int bad = !flushed || ferror(stdout);
    if (fclose(stdout) != 0 && !bad) {
        bad = 1;
        flushed = 0;
        err = errno;
    }
    if (bad && rc == DMM_EXIT_OK) {
        fprintf(stderr, "%s: standard output: cannot write: %s\n", prog,
                flushed ? "a write failed" : strerror(err));
        return DMM_EXIT_INPUT;
    }
    return rc;
}

/* --------------------------------------------------------------- targets */

int dmm_out_is_stdout(const char *dest)
{
    return dest == NULL || strcmp(dest, "-") == 0;
}

mode_t dmm_out_new_mode(int dir)
{
    mode_t mask = umask(022);
    umask(mask);
    return (mode_t)((dir ? 0777u : 0666u) & ~(unsigned)mask);
}

int dmm_out_target(const char *prog, const char *dest, mode_t *mode)
{
    struct stat st;
    const char *in;
    if (dest[0] == '\0') {
        fprintf(stderr, "%s: -o '': an empty file name\n", prog);
        return -1;
    }
    if (lstat(dest, &st) != 0) {
        if (errno == ENOENT) {
            *mode = dmm_out_new_mode(0);
            return 0;
        }
        fprintf(stderr, "%s: %s: cannot write there: %s\n", prog, dest, strerror(errno));
        return -1;
    }
    if (!S_ISREG(st.st_mode)) {
        fprintf(stderr,
                "%s: %s: is %s; an output replaces only a regular file (or is - for "
                "standard output): not written\n",
                prog, dest, dmm_in_kind(st.st_mode));
        return -1;
    }
    in = dmm_in_find(st.st_dev, st.st_ino);
    if (in != NULL) {
        fprintf(stderr, "%s: %s: is an input of this run (%s): not overwritten\n", prog, dest,
                in);
        return -1;
    }
    *mode = (mode_t)(st.st_mode & 0777u);
    return 0;
}

/* The mkstemp template of a temporary beside dest: dest.tmp.XXXXXX, or,
 * when that name would pass the longest file name (255 bytes: a legal
 * dest of 245 or more was refused), .dmm.tmp.XXXXXX in dest's directory.
 * 0, or -1 when the path does not fit in cap. */
static int dmm_out_tmp_name(const char *dest, char *out, size_t cap)
{
    const char *slash = strrchr(dest, '/');
    const char *base = slash != NULL ? slash + 1 : dest;
    size_t dir = (size_t)(base - dest);
    if (strlen(base) + sizeof ".tmp.XXXXXX" - 1u <= 255u) {
        return (size_t)snprintf(out, cap, "%s.tmp.XXXXXX", dest) < cap ? 0 : -1;
    }
    return (size_t)snprintf(out, cap, "%.*s.dmm.tmp.XXXXXX", (int)dir, dest) < cap ? 0 : -1;
}

/* ---------------------------------------------------------------- output */

int dmm_out_open(dmm_out *o, const char *prog, const char *dest)
{
    mode_t mode = 0;
    sigset_t saved;
    int fd;
    memset(o, 0, sizeof *o);
    o->slot = -1;
    if (dmm_out_is_stdout(dest)) {
        o->f = tmpfile(); /* copied out on commit: a failed run prints nothing */
        if (o->f == NULL) {
            fprintf(stderr, "%s: a temporary file for standard output: %s\n", prog,
                    strerror(errno));
            return -1;
        }
        return 0;
    }
    if (dmm_out_target(prog, dest, &mode) != 0) {
        return -1;
    }
    snprintf(o->dest, sizeof o->dest, "%s", dest);
    if (dmm_out_tmp_name(dest, o->tmp, sizeof o->tmp) != 0) {
        fprintf(stderr, "%s: %s: the path is too long\n", prog, dest);
        o->tmp[0] = '\0';
        return -1;
    }
    dmm_out_block(&saved);
    fd = mkstemp(o->tmp);
    if (fd >= 0) {
        o->slot = dmm_out_track(o->tmp, 0);
    }
    dmm_out_unblock(&saved);
    if (fd < 0) {
        o->tmp[0] = '\0';
    }
    /* mkstemp gives 0600: the result gets the mode a new file would */
    if (fd < 0 || o->slot < 0 || fchmod(fd, mode) != 0 || (o->f = fdopen(fd, "w")) == NULL) {
        fprintf(stderr, "%s: %s: cannot create a temporary file beside it: %s\n", prog, dest,
                o->slot < 0 && fd >= 0 ? "too many temporary files" : strerror(errno));
        if (fd >= 0) {
            close(fd);
        }
        dmm_out_discard(o, 1);
        return -1;
    }
    return 0;
}

int dmm_out_close_file(FILE *f)
{
    int err = 0;
    if (fflush(f) != 0 || fsync(fileno(f)) != 0) {
        err = errno;
    } else if (ferror(f)) {
        err = EIO; /* an earlier write failed; its errno is gone */
    }
    if (fclose(f) != 0 && err == 0) {
        err = errno;
    }
    errno = err;
    return err == 0 ? 0 : -1;
}

/* The anonymous temporary of a standard-output result, copied out. */
static int dmm_out_copy_stdout(FILE *f, const char *prog)
{
    char buf[65536];
    size_t got;
    int bad = fflush(f) != 0 || ferror(f);
    rewind(f);
    while (!bad && (got = fread(buf, 1, sizeof buf, f)) > 0) {
        bad = fwrite(buf, 1, got, stdout) != got;
    }
    bad = bad || ferror(f) || fflush(stdout) != 0;
    if (bad) {
        fprintf(stderr, "%s: standard output: cannot write: %s\n", prog, strerror(errno));
    }
    fclose(f);
    return bad ? -1 : 0;
}

/* Moves an existing dest aside to bak (a fresh name beside it), so that a
 * set of outputs can be put back; bak "" when there is no dest. */
static int dmm_out_backup(const char *dest, char *bak)
{
    struct stat st;
    int fd;
    bak[0] = '\0';
    if (lstat(dest, &st) != 0) {
        return errno == ENOENT ? 0 : -1;
    }
    if (dmm_out_tmp_name(dest, bak, DMM_OUT_PATH) != 0) {
        bak[0] = '\0';
        return -1;
    }
    fd = mkstemp(bak);
    if (fd < 0) {
        bak[0] = '\0';
        return -1;
    }
    close(fd);
    if (rename(dest, bak) != 0) {
        unlink(bak);
        bak[0] = '\0';
        return -1;
    }
    return 0;
}

/* Undoes the first n renames of a set: the old file back, or none. */
static void dmm_out_put_back(const dmm_out *o, char bak[][DMM_OUT_PATH], int n)
{
    int k;
    for (k = n - 1; k >= 0; k--) {
        if (bak[k][0] != '\0') {
            rename(bak[k], o[k].dest);
        } else if (o[k].dest[0] != '\0') {
            unlink(o[k].dest);
        }
    }
}

/* Renames every temporary into place, with no signal in between; with
 * several, the files replaced are kept aside until all are in place. */
static int dmm_out_rename_all(dmm_out *o, int n, const char *prog)
{
    char bak[DMM_OUT_MAX_SET][DMM_OUT_PATH];
    sigset_t saved;
    int k, err = 0;
    dmm_out_block(&saved);
    for (k = 0; k < n && err == 0; k++) {
        bak[k][0] = '\0';
        if (o[k].dest[0] == '\0') {
            continue;
        }
        if ((n > 1 && dmm_out_backup(o[k].dest, bak[k]) != 0) || rename(o[k].tmp, o[k].dest) != 0) {
            err = errno;
            fprintf(stderr, "%s: %s: cannot rename into place: %s\n", prog, o[k].dest,
                    strerror(err));
            if (bak[k][0] != '\0') {
                rename(bak[k], o[k].dest);
            }
            dmm_out_put_back(o, bak, k);
        }
    }
    for (k = 0; k < n && err == 0; k++) {
        if (bak[k][0] != '\0') {
            unlink(bak[k]);
        }
        dmm_out_untrack(o[k].slot);
        o[k].slot = -1;
        o[k].tmp[0] = '\0';
    }
    dmm_out_unblock(&saved);
    return err == 0 ? 0 : -1;
}

int dmm_out_commit(dmm_out *o, int n, const char *prog)
{
    mode_t mode;
    int k, bad = n > DMM_OUT_MAX_SET;
    for (k = 0; k < n && !bad; k++) {
        FILE *f = o[k].f;
        o[k].f = NULL;
        if (o[k].dest[0] == '\0') {
            bad = dmm_out_copy_stdout(f, prog) != 0;
        } else if (dmm_out_close_file(f) != 0) {
            fprintf(stderr, "%s: %s: cannot write: %s\n", prog, o[k].dest, strerror(errno));
            bad = 1;
        }
    }
    for (k = 0; k < n && !bad; k++) { /* a target may have changed meanwhile */
        bad = o[k].dest[0] != '\0' && dmm_out_target(prog, o[k].dest, &mode) != 0;
    }
    if (!bad) {
        bad = dmm_out_rename_all(o, n, prog) != 0;
    }
    dmm_out_discard(o, n);
    return bad ? -1 : 0;
}

void dmm_out_discard(dmm_out *o, int n)
{
    int k;
    for (k = 0; k < n; k++) {
        if (o[k].f != NULL) {
            fclose(o[k].f);
            o[k].f = NULL;
        }
        if (o[k].tmp[0] != '\0') {
            unlink(o[k].tmp);
            o[k].tmp[0] = '\0';
        }
        dmm_out_untrack(o[k].slot);
        o[k].slot = -1;
    }
}

/* ------------------------------------------------------------------ text */

void dmm_out_sanitize(const char *s, char *buf, size_t cap)
{
    size_t n = 0;
    if (cap == 0) {
        return;
    }
    for (; *s != '\0' && n + 1 < cap; s++) {
        unsigned char c = (unsigned char)*s;
        int delim = n > 0 && ((c == '/' && buf[n - 1] == '*') || (c == '*' && buf[n - 1] == '/'));
        char out = '_';
        if (c >= 0x20 && c < 0x7F && !delim) {
            out = (char)c;
        }
        buf[n++] = out;
    }
    buf[n] = '\0';
}
