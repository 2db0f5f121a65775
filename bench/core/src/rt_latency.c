/* The latency histogram of the real-time loop's wake-ups and the judgement
 * of its limits (--max-overruns, --max-latency; see hug/bench_rt.h): kept
 * apart from the step, which never calls them. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hug/bench_rt.h"

/* ---- latency histogram ---------------------------------------------------- */
void bench_rt_latency_reset(bench_rt_latency_t *h) {
  memset(h, 0, sizeof *h);
  h->min_ns = UINT64_MAX;
}

void bench_rt_latency_add(bench_rt_latency_t *h, uint64_t ns) {
  uint64_t us = ns / 1000;
  if (us < BENCH_LAT_BINS)
    h->bins[us]++;
  else if ((us - BENCH_LAT_BINS) / 1000 < BENCH_LAT_COARSE)
    h->coarse[(us - BENCH_LAT_BINS) / 1000]++;
  else
    h->overflow++;
  h->count++;
  h->sum_ns += ns;
  if (ns > h->max_ns) h->max_ns = ns;
  if (ns < h->min_ns) h->min_ns = ns;
}

uint64_t bench_rt_latency_quantile(const bench_rt_latency_t *h, double q) {
  if (h->count == 0) return 0;
  uint64_t want = (uint64_t)ceil(q * (double)h->count), acc = 0;
  if (want == 0) want = 1;
  for (int i = 0; i < BENCH_LAT_BINS; i++) {
    acc += h->bins[i];
    if (acc >= want) return (uint64_t)i * 1000;
  }
  for (int i = 0; i < BENCH_LAT_COARSE; i++) {
    acc += h->coarse[i];
    if (acc >= want) return ((uint64_t)BENCH_LAT_BINS + (uint64_t)i * 1000) * 1000;
  }
  return h->max_ns;
}

/* ---- real time or not -------------------------------------------------------- */
int bench_rt_limits_parse_overruns(const char *s, bench_rt_limits_t *lim, char *err,
                                   size_t errlen) {
  char *end = NULL;
  double x = s && *s ? strtod(s, &end) : (double)NAN;
  int pct = end && *end == '%' && end[1] == '\0';
  int ok = end && end != s && (pct || *end == '\0') && isfinite(x) && x >= 0.0 &&
           (pct ? x <= 100.0 : x == floor(x) && x <= 1e15);
  if (!ok) {
    snprintf(err, errlen,
             "'%s' is neither a count of overruns (a whole number, e.g. 10) nor a percentage "
             "of the wake-ups in [0, 100] (e.g. 0.5%%)",
             s ? s : "");
    return -1;
  }
  lim->overruns = x;
  lim->percent = pct;
  return 0;
}

void bench_rt_limits_overruns_str(const bench_rt_limits_t *lim, char *buf, size_t n) {
  snprintf(buf, n, lim->percent ? "%g%%" : "%.0f", lim->overruns);
}

uint64_t bench_rt_limits_overruns_allowed(const bench_rt_limits_t *lim, uint64_t wakeups) {
  double x = lim->percent ? floor(lim->overruns * 1e-2 * (double)wakeups) : lim->overruns;
  return x <= 0.0 ? 0u : (uint64_t)x;
}

double bench_rt_limits_latency(const bench_rt_limits_t *lim, double control_period) {
  return lim->max_latency > 0.0 ? lim->max_latency : control_period;
}

int bench_rt_judge(const bench_rt_latency_t *h, const bench_rt_limits_t *lim, double control_period,
                   char *why, size_t n) {
  if (n) why[0] = '\0';
  if (h->count == 0) return 0;
  uint64_t allowed = bench_rt_limits_overruns_allowed(lim, h->count);
  double lat_limit = bench_rt_limits_latency(lim, control_period);
  int over = h->overruns > allowed;
  int late = (double)h->max_ns * 1e-9 > lat_limit;
  if (!over && !late) return 0;
  char spec[32];
  bench_rt_limits_overruns_str(lim, spec, sizeof spec);
  size_t len = (size_t)snprintf(why, n, "the loop fell behind:");
  if (over && len < n)
    len += (size_t)snprintf(why + len, n - len,
                            " %llu overruns in %llu wake-ups (%.2f %%), more than the limit %s "
                            "(--max-overruns)",
                            (unsigned long long)h->overruns, (unsigned long long)h->count,
                            100.0 * (double)h->overruns / (double)h->count, spec);
  if (late && len < n)
    snprintf(why + len, n - len,
             "%s a wake-up %.3f ms late, later than the limit %.3f ms (--max-latency%s)",
             over ? ";" : "", (double)h->max_ns * 1e-6, lat_limit * 1e3,
             lim->max_latency > 0.0 ? "" : "; the default is the control period");
  return 1;
}
