/*
 * hug/bench_input.h - opening a file the bench reads as input (a vehicle,
 * a scenario, a supply description, a script, a file to copy into a run
 * directory) so that nothing can hang or flood it: the open never blocks
 * (O_NONBLOCK, so a FIFO with no writer or a device returns at once), the
 * file must be a regular one (fstat: not a FIFO, socket, device or
 * directory) and no larger than the caller's cap.
 *
 * Contract:
 *  - no allocation but the FILE of bench_input_fopen(); no global state;
 *    blocks only as reading a regular file does.
 *  - on error: -1 / NULL with errno set (ENOENT, EACCES, ...; EINVAL for a
 *    file that is not regular, EFBIG for one over max) and, when err is not
 *    NULL and errlen > 0, one line "cannot open: ...", "not a regular file
 *    (a FIFO)", "larger than N bytes" without the path (the caller prefixes
 *    it, as its messages do).
 */
#ifndef HUG_BENCH_INPUT_H
#define HUG_BENCH_INPUT_H

#include <stdio.h>
#include <sys/stat.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Opens path for reading: a descriptor (O_RDONLY | O_CLOEXEC, blocking
 * again once open) of a regular file of at most max bytes (0: any size);
 * *st (when not NULL) is its fstat. */
int bench_input_open(const char *path, long long max, struct stat *st, char *err, size_t errlen);
/* The same as a stdio stream ("rb"). */
FILE *bench_input_fopen(const char *path, long long max, struct stat *st, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
