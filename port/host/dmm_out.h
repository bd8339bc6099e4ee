/*
 * dmm_out.h - the one rule for every file the host tools write (dmm run
 * -o, dmm plot -o, dmmgen -o DIR, dmm-mkmuscle -o DIR; docs/robustness.md):
 *
 * - A target is "-" (standard output) or a path that does not exist or
 *   names a regular file.  A symbolic link, a directory, a FIFO, a device
 *   or a socket is refused, and so is a file this run has read (dmm_in.h:
 *   compared by device and inode, so another path or a hard link to a
 *   model file is refused too).
 * - The output is written to a temporary file beside the target and
 *   renamed over it only when it is complete, flushed and synced: the
 *   result appears whole or not at all.  Several outputs (dmmgen's .h and
 *   .c) are renamed together: if one cannot be, the others are put back.
 * - Its mode is the mode a new file gets (0666 less the umask), or, when
 *   it replaces a file, that file's permission bits (owner and hard links
 *   are not kept: the result is a new file).
 * - Temporaries are removed when a signal ends the program (SIGHUP,
 *   SIGINT, SIGQUIT, SIGTERM, SIGPIPE, SIGALRM, SIGUSR1/2, SIGXCPU,
 *   SIGXFSZ, SIGVTALRM, SIGPROF), which then dies of that signal; a signal
 *   the caller ignores stays ignored.  Only SIGKILL (and a crash) can leave
 *   one, named TARGET.tmp.XXXXXX.
 * - Every write, flush, sync and close is checked; so is standard output
 *   at the end of the program (dmm_out_std_done).
 */
#ifndef DMM_OUT_H
#define DMM_OUT_H

#include <signal.h>
#include <stdio.h>
#include <sys/types.h>

#include "dmm_text.h"

#define DMM_OUT_PATH (DMM_TEXT_PATH + 64)

typedef struct {
    char dest[DMM_OUT_PATH]; /* the target; "" for standard output */
    char tmp[DMM_OUT_PATH]; /* the temporary beside dest, "" when none */
    FILE *f;                /* where the output is written */
    int slot;               /* in the list removed on a signal, or -1 */
} dmm_out;

/* Whether dest (NULL or "-") means standard output. */
int dmm_out_is_stdout(const char *dest);

/* Checks that dest may be written (the rule above).  On success *mode is
 * the mode the result gets.  Prints "PROG: DEST: why" and returns -1
 * otherwise. */
int dmm_out_target(const char *prog, const char *dest, mode_t *mode);

/* Starts an output to dest: checks the target, creates the temporary
 * (for standard output, an anonymous temporary copied out on commit).
 * Returns 0, or -1 after a message. */
int dmm_out_open(dmm_out *o, const char *prog, const char *dest);

/* Finishes the n outputs o[0..n-1] together: every stream flushed, synced
 * and closed without error, every target checked again, then renamed
 * into place (or copied to standard output).  Returns 0; or -1 after a
 * message, and then no target has changed and no temporary is left. */
int dmm_out_commit(dmm_out *o, int n, const char *prog);

/* Abandons n outputs: closes and removes their temporaries. */
void dmm_out_discard(dmm_out *o, int n);

/* The mode a new file (dir = 0) or directory (dir = 1) gets: 0666 or 0777
 * less the umask. */
mode_t dmm_out_new_mode(int dir);

/* Flushes, syncs and closes f; 0, or -1 with errno set. */
int dmm_out_close_file(FILE *f);

/* Adds path (a file, or with dir = 1 a directory, removed after every
 * file) to the list removed when a signal ends the program, installing
 * the handlers the first time.  Returns its slot, or -1 when the list is
 * full.  dmm_out_untrack takes it off (slot -1: nothing). */
int dmm_out_track(const char *path, int dir);
void dmm_out_untrack(int slot);

/* Blocks the signals above (a section that must not be interrupted half
 * way, such as replacing a directory), and restores the mask saved. */
void dmm_out_block(sigset_t *saved);
void dmm_out_unblock(const sigset_t *saved);

/* Standard input, output and error open (a closed one is opened read-only
 * on /dev/null, so that no file the program creates takes its number and
 * every write to a closed standard output fails): call first in main. */
void dmm_out_std_init(void);

/* Standard output flushed and closed: rc, or 2 after "PROG: standard
 * output: ..." when that fails and rc was 0.  Call last in main. */
int dmm_out_std_done(const char *prog, int rc);

/* s with every byte that is not printable ASCII, and a '/' or '*' that
 * would make a C comment delimiter with its neighbour, replaced by '_':
 * text that can go into a C comment or a header line. */
void dmm_out_sanitize(const char *s, char *buf, size_t cap);

#endif /* DMM_OUT_H */
