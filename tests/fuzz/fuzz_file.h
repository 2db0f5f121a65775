/* The fuzz targets of the file loaders: the input as a file the loader can
 * open by path (a memfd, /proc/self/fd/N: nothing on disk), with "@SRC@"
 * replaced by the source tree (HUG_SOURCE_DIR), so that the seeds can name
 * the shipped vehicle and supply files by absolute path. */
#ifndef HUG_FUZZ_FILE_H
#define HUG_FUZZ_FILE_H
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

/* Writes data to a new memfd; fills path; returns the fd or -1. */
static int fuzz_file(const uint8_t *data, size_t size, char *path, size_t n) {
  int fd = memfd_create("fuzz", 0);
  if (fd < 0) return -1;
  const char *tok = "@SRC@", *src = HUG_SOURCE_DIR;
  size_t tl = strlen(tok), i = 0, last = 0;
  while (i + tl <= size) {
    if (memcmp(data + i, tok, tl) == 0) {
      if (write(fd, data + last, i - last) < 0 || write(fd, src, strlen(src)) < 0) break;
      i += tl;
      last = i;
    } else {
      i++;
    }
  }
  if (write(fd, data + last, size - last) < 0) {
    close(fd);
    return -1;
  }
  snprintf(path, n, "/proc/self/fd/%d", fd);
  return fd;
}

/* Runs check(path) on the input as a file; the libFuzzer entry point of a
 * loader's target.  check aborts on a broken oracle. */
static int fuzz_with_file(const uint8_t *data, size_t size, void (*check)(const char *path)) {
  char path[64];
  int fd = fuzz_file(data, size, path, sizeof path);
  if (fd < 0) return 0;
  check(path);
  close(fd);
  return 0;
}
#endif
