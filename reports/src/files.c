/* Reading an input file and writing a record file (hug/rpt_files.h). */
#include "hug/rpt_files.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hug/rpt.h"

static void say(char *err, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void say(char *err, size_t n, const char *fmt, ...) {
  if (!err || n == 0) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, n, fmt, ap);
  va_end(ap);
}

static const char *kind_of(mode_t m) {
  return S_ISFIFO(m)   ? "a FIFO"
         : S_ISDIR(m)  ? "a directory"
         : S_ISSOCK(m) ? "a socket"
                       : "a device";
}

FILE *rpt_in_open(const char *path, long long max, char *err, size_t errlen) {
  struct stat st;
  FILE *f = NULL;
  if (!path) {
    errno = EINVAL;
    return NULL;
  }
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    say(err, errlen, "%s: cannot open: %s", path, strerror(errno));
    return NULL;
  }
  int e = 0;
  if (fstat(fd, &st) != 0) {
    e = errno;
    say(err, errlen, "%s: %s", path, strerror(e));
  } else if (!S_ISREG(st.st_mode)) {
    e = EINVAL;
    say(err, errlen, "%s: not a regular file (%s); not read", path, kind_of(st.st_mode));
  } else if (max > 0 && (long long)st.st_size > max) {
    e = EFBIG;
    say(err, errlen, "%s: larger than %lld bytes; not read", path, max);
  } else if (fcntl(fd, F_SETFL, 0) != 0 || (f = fdopen(fd, "rb")) == NULL) {
    e = errno;
    say(err, errlen, "%s: %s", path, strerror(e));
  }
  if (f == NULL) {
    close(fd);
    errno = e;
  }
  return f;
}

int rpt_path_join(char *out, size_t n, const char *dir, const char *name) {
  int w = snprintf(out, n, "%s/%s", dir, name);
  if (w < 0 || (size_t)w >= n) {
    if (n) out[0] = '\0';
    return -1;
  }
  return 0;
}

int rpt_out_open(rpt_out_t *o, const char *path, char *err, size_t errlen) {
  struct stat st;
  if (!o || !path) return RPT_EINVAL;
  o->f = NULL;
  o->tmp[0] = '\0';
  size_t l = strlen(path);
  if (l == 0 || l >= sizeof o->path) {
    say(err, errlen, "%.200s...: the path is too long", path);
    return RPT_EINVAL;
  }
  memcpy(o->path, path, l + 1);
  if (lstat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
    struct stat t;
    int link = S_ISLNK(st.st_mode);
    if (!link || (stat(path, &t) == 0 && !S_ISREG(t.st_mode))) {
      say(err, errlen, "%s: %s%s, not a file: not written", path, link ? "a link to " : "",
          kind_of(link ? t.st_mode : st.st_mode));
      return RPT_EINVAL;
    }
  }
  const char *slash = strrchr(path, '/');
  const char *base = slash ? slash + 1 : path;
  int dl = slash ? (int)(slash - path) + 1 : 0;
  int w = snprintf(o->tmp, sizeof o->tmp, "%.*s.%s.XXXXXX", dl, path, base);
  if (w < 0 || (size_t)w >= sizeof o->tmp || base[0] == '\0') {
    say(err, errlen, "%s: the path is too long (or names a folder)", path);
    o->tmp[0] = '\0';
    return RPT_EINVAL;
  }
  int fd = mkostemp(o->tmp, O_CLOEXEC);
  if (fd < 0) {
    say(err, errlen, "%s: cannot write: %s", path, strerror(errno));
    o->tmp[0] = '\0';
    return RPT_EIO;
  }
  if (fchmod(fd, 0644) != 0 || (o->f = fdopen(fd, "wb")) == NULL) {
    say(err, errlen, "%s: cannot write: %s", path, strerror(errno));
    close(fd);
    unlink(o->tmp);
    o->tmp[0] = '\0';
    return RPT_EIO;
  }
  return 0;
}

int rpt_out_commit(rpt_out_t *o, char *err, size_t errlen) {
  if (!o || !o->f) return RPT_EINVAL;
  int bad = fflush(o->f) != 0 || ferror(o->f);
  int e = bad ? errno : 0;
  if (fclose(o->f) != 0 && !bad) bad = 1, e = errno;
  o->f = NULL;
  if (!bad && rename(o->tmp, o->path) != 0) bad = 1, e = errno;
  if (bad) {
    say(err, errlen, "%s: cannot write: %s", o->path, e ? strerror(e) : "write error");
    unlink(o->tmp);
    o->tmp[0] = '\0';
    return RPT_EIO;
  }
  o->tmp[0] = '\0';
  return 0;
}

void rpt_out_abort(rpt_out_t *o) {
  if (!o) return;
  if (o->f) fclose(o->f);
  o->f = NULL;
  if (o->tmp[0]) unlink(o->tmp);
  o->tmp[0] = '\0';
}
