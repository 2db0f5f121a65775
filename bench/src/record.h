/* The run's own files beside the writer's: run.json (environment, written at
 * the start with "complete": false and again at the end) and
 * verdicts.json (private to bench/src). */
#ifndef HUG_BENCH_RECORD_H
#define HUG_BENCH_RECORD_H

#include "hug/bench_rt.h"
#include "hug/bench_vehicle.h"

typedef struct {
  const char *dir, *clock, *ifname, *scenario_id, *scenario_title;
  unsigned long long seed;
  const bench_vehicle_info_t *vehicle;
  double step, duration;
} record_info_t;

/* Writes DIR/run.json (atomically: a temporary file renamed).  With rt and
 * lat NULL: the start of the run ("complete": false).  Returns 0 or -1. */
int record_run_json(const record_info_t *ri, const bench_rt_t *rt, const bench_latency_t *lat,
                    int complete);
/* Writes DIR/verdicts.json for a run without checks. */
int record_verdicts_none(const record_info_t *ri, int ok);

#endif
