/*
 * dmm_in.c - opening inputs: regular files only, remembered by identity.
 */
#include "dmm_in.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dmm_text.h"

typedef struct {
    dev_t dev;
    ino_t ino;
    char path[DMM_TEXT_PATH];
} dmm_in_file;

static dmm_in_file dmm_in_seen[DMM_IN_MAX];
static int dmm_in_count;

const char *dmm_in_kind(mode_t mode)
{
    static const struct {
        mode_t type;
        const char *name;
    } kinds[] = {{S_IFREG, "a regular file"},   {S_IFDIR, "a directory"},
                 {S_IFIFO, "a FIFO"},           {S_IFCHR, "a character device"},
                 {S_IFBLK, "a block device"},   {S_IFLNK, "a symbolic link"},
                 {S_IFSOCK, "a socket"}};
    size_t k;
    for (k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
        if ((mode & S_IFMT) == kinds[k].type) {
            return kinds[k].name;
        }
    }
    return "not a file";
}

const char *dmm_in_find(dev_t dev, ino_t ino)
{
    int k;
    for (k = 0; k < dmm_in_count; k++) {
        if (dmm_in_seen[k].dev == dev && dmm_in_seen[k].ino == ino) {
            return dmm_in_seen[k].path;
        }
    }
    return NULL;
}

void dmm_in_forget(void)
{
    dmm_in_count = 0;
}

/* Remembers st; 0, or -1 when DMM_IN_MAX inputs are already remembered. */
static int dmm_in_remember(const struct stat *st, const char *path)
{
    if (dmm_in_find(st->st_dev, st->st_ino) != NULL) {
        return 0;
    }
    if (dmm_in_count == DMM_IN_MAX) {
        return -1;
    }
    dmm_in_seen[dmm_in_count].dev = st->st_dev;
    dmm_in_seen[dmm_in_count].ino = st->st_ino;
    snprintf(dmm_in_seen[dmm_in_count].path, DMM_TEXT_PATH, "%s", path);
    dmm_in_count++;
    return 0;
}

static int dmm_in_not_regular(const struct stat *st, char *why, size_t cap)
{
    if (S_ISREG(st->st_mode)) {
        return 0;
    }
    snprintf(why, cap, "is %s, not a regular file (only files are read)",
             dmm_in_kind(st->st_mode));
    return 1;
}

/* The open descriptor: a regular file still (what is read is what was
 * checked), blocking again, remembered.  0, or -1 with why set ("" when
 * errno says why). */
static int dmm_in_adopt(int fd, const char *path, char *why, size_t cap)
{
    struct stat st;
    int flags;
    why[0] = '\0';
    if (fstat(fd, &st) != 0 || (flags = fcntl(fd, F_GETFL)) < 0 ||
        fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) {
        return -1;
    }
    if (dmm_in_not_regular(&st, why, cap)) {
        return -1;
    }
    if (dmm_in_remember(&st, path) != 0) {
        snprintf(why, cap, "cannot open: more than %d input files in one run", DMM_IN_MAX);
        return -1;
    }
    return 0;
}

/* stat() first, so that a device or a FIFO is not even opened; O_NONBLOCK,
 * so that a FIFO put in its place meanwhile does not block the open. */
FILE *dmm_in_open(const char *path, char *why, size_t cap)
{
    struct stat st;
    FILE *f = NULL;
    int fd;
    if (stat(path, &st) != 0) {
        snprintf(why, cap, "cannot open: %s", strerror(errno));
        return NULL;
    }
    if (dmm_in_not_regular(&st, why, cap)) {
        return NULL;
    }
    fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY);
    if (fd < 0) {
        snprintf(why, cap, "cannot open: %s", strerror(errno));
        return NULL;
    }
    if (dmm_in_adopt(fd, path, why, cap) != 0 || (f = fdopen(fd, "rb")) == NULL) {
        if (why[0] == '\0') {
            snprintf(why, cap, "cannot open: %s", strerror(errno));
        }
        close(fd);
    }
    return f;
}
