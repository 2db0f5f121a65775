/* What the tests of bench/run share: a scratch folder, a file's text. */
#ifndef HUG_TEST_SUPPORT_RUN_H
#define HUG_TEST_SUPPORT_RUN_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hug/bench_input.h"

/* A new empty folder under TMPDIR (its path in dir, n bytes); 0 or -1. */
static inline int run_tmpdir(char *dir, size_t n) {
  const char *t = getenv("TMPDIR");
  int w = snprintf(dir, n, "%s/hug-run-XXXXXX", t && *t ? t : "/tmp");
  if (w < 0 || (size_t)w >= n) return -1;
  return mkdtemp(dir) ? 0 : -1;
}

/* The whole file at dir/name, NUL-terminated (malloc'ed; NULL when it cannot
 * be read). */
static inline char *run_slurp(const char *dir, const char *name, size_t *len) {
  char path[1024];
  int w = snprintf(path, sizeof path, "%s/%s", dir, name);
  if (w < 0 || (size_t)w >= sizeof path) return NULL;
  FILE *f = bench_input_fopen(path, 0, NULL, NULL, 0); /* no FIFO, size capped */
  if (!f) return NULL;
  size_t cap = 1 << 16, k = 0, got;
  char *buf = malloc(cap + 1);
  while (buf && (got = fread(buf + k, 1, cap - k, f)) > 0) {
    k += got;
    if (k == cap) {
      char *b = realloc(buf, 2 * cap + 1);
      if (!b) {
        free(buf);
        buf = NULL;
        break;
      }
      buf = b;
      cap *= 2;
    }
  }
  fclose(f);
  if (buf) buf[k] = '\0';
  if (len) *len = k;
  return buf;
}

#endif
