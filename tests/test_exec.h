/* exec with an argument vector of constant strings, for the tests that start
 * programs.  exec's prototype takes char *const argv[] for historical
 * reasons (C had no const then); it never writes the strings, so a vector
 * of string constants is passed as it is, through a union rather than a
 * cast that drops the qualifier. */
#ifndef HUG_TEST_EXEC_H
#define HUG_TEST_EXEC_H

#include <unistd.h>

static inline int hug_execv(const char *path, const char *const argv[]) {
  union {
    const char *const *c;
    char *const *m;
  } u = {.c = argv};
  return execv(path, u.m);
}

static inline int hug_execvp(const char *file, const char *const argv[]) {
  union {
    const char *const *c;
    char *const *m;
  } u = {.c = argv};
  return execvp(file, u.m);
}

#endif
