// I/O fault injection for the tests, loaded with LD_PRELOAD: the Nth write (write, pwrite,
// pwrite64, writev) or sync (fsync, fdatasync) to a file whose path contains a given text fails
// with a given errno, and so does every later one of that kind (a disk stays full). Configured by
//   GOUGE_FAULT="<write|sync>:<N>:<ENOSPC|EIO>:<path text>"
// e.g. "write:3:ENOSPC:cp_" fails the third and later writes to any checkpoint. Without the
// variable (or with a malformed one) nothing is changed. No root needed: this is how CI tests a
// failing disk under HDF5 and SQLite, which write through these calls.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

static int configured = 0, is_write = 0, fail_errno = 0;
static long after = 0, seen = 0;
static char text[256];

__attribute__((constructor)) static void configure(void) {
    if (configured) return;
    configured = 1;
    const char* spec = getenv("GOUGE_FAULT");
    char kind[16], err[16];
    if (!spec || sscanf(spec, "%15[^:]:%ld:%15[^:]:%255s", kind, &after, err, text) != 4) return;
    is_write = strcmp(kind, "write") == 0 ? 1 : strcmp(kind, "sync") == 0 ? 2 : 0;
    fail_errno = strcmp(err, "ENOSPC") == 0 ? ENOSPC : strcmp(err, "EIO") == 0 ? EIO : 0;
    if (!is_write || !fail_errno || after < 1) is_write = 0;
}

// Whether this call (a write: kind 1, a sync: kind 2) on fd fails.
static int fails(int kind, int fd) {
    if (is_write != kind) return 0;
    char link[64], path[4096];
    snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
    const ssize_t n = readlink(link, path, sizeof path - 1);
    if (n <= 0) return 0;
    path[n] = '\0';
    if (!strstr(path, text)) return 0;
    if (__atomic_add_fetch(&seen, 1, __ATOMIC_SEQ_CST) < after) return 0;
    errno = fail_errno;
    return 1;
}

#define NEXT(name) ((__typeof__(&name))dlsym(RTLD_NEXT, #name))

ssize_t write(int fd, const void* buf, size_t count) {
    if (fails(1, fd)) return -1;
    return NEXT(write)(fd, buf, count);
}

ssize_t pwrite(int fd, const void* buf, size_t count, off_t offset) {
    if (fails(1, fd)) return -1;
    return NEXT(pwrite)(fd, buf, count, offset);
}

ssize_t pwrite64(int fd, const void* buf, size_t count, off_t offset) {
    if (fails(1, fd)) return -1;
    return NEXT(pwrite64)(fd, buf, count, offset);
}

ssize_t writev(int fd, const struct iovec* iov, int iovcnt) {
    if (fails(1, fd)) return -1;
    return NEXT(writev)(fd, iov, iovcnt);
}

int fsync(int fd) {
    if (fails(2, fd)) return -1;
    return NEXT(fsync)(fd);
}

int fdatasync(int fd) {
    if (fails(2, fd)) return -1;
    return NEXT(fdatasync)(fd);
}
