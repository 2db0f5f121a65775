/*
 * hug/rpt_files.h - how the project reads an input file and writes a
 * record file, for the rooms that cannot use the bench's loaders (reports
 * sits below bench): the rules of every reader and writer.
 *
 * Reading (rpt_in_open): the open never blocks (O_NONBLOCK: a FIFO with no
 * writer returns at once), the file must be regular (not a FIFO, socket,
 * device or directory: a link to /dev/zero is refused) and at most max
 * bytes; the descriptor is O_CLOEXEC.
 *
 * Writing (rpt_out_open / rpt_out_commit): the bytes go to a temporary file
 * beside the target (".NAME.XXXXXX", created with O_EXCL | O_CLOEXEC), which
 * is renamed over the target once complete: a reader never sees half a
 * file, a failed write leaves the old file as it was, and a symbolic link
 * at the target is replaced, never followed (nothing outside the folder is
 * written).  A target that is neither absent, a regular file nor a link to
 * one (a FIFO, a device, a folder; a link to one of those) is refused.
 *
 * Errors: negative RPT_E* codes (hug/rpt.h) with one line in err naming
 * the path and the reason; no global state; these block on the file system
 * only.  A composed path that does not fit is an error (RPT_EINVAL), never
 * cut.
 */
#ifndef HUG_RPT_FILES_H
#define HUG_RPT_FILES_H

#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#define RPT_FILE_PATH_MAX 4096

/* Opens path for reading (rules above) as a stdio stream ("rb").  NULL on
 * error, with errno set (ENOENT and the open's errors; EINVAL: not a
 * regular file; EFBIG: larger than max, 0 = any size) and err (may be
 * NULL) "PATH: cannot open: ...", "PATH: not a regular file (a FIFO); not
 * read", "PATH: larger than N bytes; not read". */
FILE *rpt_in_open(const char *path, long long max, char *err, size_t errlen);

/* A record file being written. */
typedef struct {
  FILE *f;                      /* write here */
  char path[RPT_FILE_PATH_MAX]; /* the target */
  char tmp[RPT_FILE_PATH_MAX];  /* the temporary file beside it */
} rpt_out_t;

/* Starts writing path: o->f is a new temporary file beside it (mode 0644,
 * as the run's records).  0, or RPT_EINVAL (too long a path, a target that is not
 * a regular file) or RPT_EIO, with err set; then o->f is NULL. */
int rpt_out_open(rpt_out_t *o, const char *path, char *err, size_t errlen);
/* Flushes and closes o->f and renames the temporary file over the target.
 * 0, or RPT_EIO (a write, the close or the rename failed: the temporary
 * file is removed, the target is as it was) with err set. */
int rpt_out_commit(rpt_out_t *o, char *err, size_t errlen);
/* Closes o->f and removes the temporary file (the target is untouched). */
void rpt_out_abort(rpt_out_t *o);

/* out = dir/name when it fits in n bytes: 0, else -1 (out is then ""). */
int rpt_path_join(char *out, size_t n, const char *dir, const char *name);

#ifdef __cplusplus
}
#endif
#endif
