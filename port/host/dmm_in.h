/*
 * dmm_in.h - the one rule for every file the host tools read: only a
 * regular file is read.  A FIFO, a device, a directory or a socket is
 * refused with what it is, before a byte is read (a FIFO cannot make a
 * tool wait for ever, a device is never opened).  Every file read is
 * remembered by its device and inode, so that no output of the same run
 * can replace it (dmm_out.h), whatever path or link names it.
 */
#ifndef DMM_IN_H
#define DMM_IN_H

#include <stddef.h>
#include <stdio.h>
#include <sys/types.h>

/* Inputs one run may read (model files, activation file, result CSVs). */
#define DMM_IN_MAX 64

/* Opens path for reading if it is a regular file, and remembers it.
 * Returns the stream, or NULL with why[cap] set ("is a FIFO, not a regular
 * file", "cannot open: <strerror>"). */
FILE *dmm_in_open(const char *path, char *why, size_t cap);

/* The path an input of this run was read under, if a file with this
 * device and inode was read; else NULL. */
const char *dmm_in_find(dev_t dev, ino_t ino);

/* "a FIFO", "a directory", "a character device", ... for a st_mode. */
const char *dmm_in_kind(mode_t mode);

/* Forgets the inputs remembered (a fuzzing harness reads many models in
 * one process). */
void dmm_in_forget(void);

#endif /* DMM_IN_H */
