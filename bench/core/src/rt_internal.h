/* Inside the real-time core (rt.c, rt_init.c): what both need. */
#ifndef HUG_BENCH_RT_INTERNAL_H
#define HUG_BENCH_RT_INTERNAL_H

#include <math.h>

/* The steps of length step in a period, rounded, at least 1. */
static inline long bench_rt_steps_of(double period, double step) {
  long n = lround(period / step);
  return n < 1 ? 1 : n;
}

#endif
