/* Helpers shared by the benchmark programs (private). */
#ifndef HUG_BENCH_MEASURE_H
#define HUG_BENCH_MEASURE_H

#include <stdlib.h>
#include <time.h>

/* CLOCK_MONOTONIC in ns. */
static inline double measure_now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static inline int measure_cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Median of n samples (sorts them). */
static inline double measure_median(double *t, size_t n) {
  qsort(t, n, sizeof t[0], measure_cmp_double);
  return t[n / 2];
}

#endif
