/*
 * input.c - opening an input file without blocking, regular files only.
 * See hug/bench_input.h.
 */
#include "hug/bench_input.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <unistd.h>

static const char *kind_of(mode_t m) {
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISDIR(m)) return "a directory";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a plain file";
}

int bench_input_open(const char *path, long long max, struct stat *st, char *err, size_t errlen) {
  struct stat s;
  int fd, e, fl;
  if (err != NULL && errlen > 0) err[0] = '\0';
  if (path == NULL) {
    errno = EINVAL;
    if (err != NULL && errlen > 0) snprintf(err, errlen, "cannot open: no path");
    return -1;
  }
  fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    e = errno;
    if (err != NULL && errlen > 0) snprintf(err, errlen, "cannot open: %s", strerror(e));
    errno = e;
    return -1;
  }
  if (fstat(fd, &s) != 0) {
    e = errno;
    close(fd);
    if (err != NULL && errlen > 0) snprintf(err, errlen, "cannot read: %s", strerror(e));
    errno = e;
    return -1;
  }
  if (!S_ISREG(s.st_mode) || (max > 0 && (long long)s.st_size > max)) {
    e = S_ISREG(s.st_mode) ? EFBIG : EINVAL;
    close(fd);
    if (err != NULL && errlen > 0) {
      if (e == EFBIG)
        snprintf(err, errlen, "larger than %lld bytes", max);
      else
        snprintf(err, errlen, "not a regular file (%s)", kind_of(s.st_mode));
    }
    errno = e;
    return -1;
  }
  fl = fcntl(fd, F_GETFL);
  if (fl >= 0) (void)fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
  if (st != NULL) *st = s;
  return fd;
}

FILE *bench_input_fopen(const char *path, long long max, struct stat *st, char *err,
                        size_t errlen) {
  int fd = bench_input_open(path, max, st, err, errlen), e;
  FILE *f;
  if (fd < 0) return NULL;
  f = fdopen(fd, "rb");
  if (f == NULL) {
    e = errno;
    close(fd);
    if (err != NULL && errlen > 0) snprintf(err, errlen, "cannot open: %s", strerror(e));
    errno = e;
  }
  return f;
}
