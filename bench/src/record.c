#include <jansson.h>
#include <stdio.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>

#include "record.h"

#ifndef HUG_GIT_REVISION
#define HUG_GIT_REVISION "unknown"
#endif

static int dump_atomic(json_t *j, const char *dir, const char *name) {
  char path[1024], tmp[1100];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  int rc = json_dump_file(j, tmp, JSON_INDENT(2) | JSON_SORT_KEYS);
  json_decref(j);
  if (rc != 0) return -1;
  return rename(tmp, path) == 0 ? 0 : -1;
}

int record_run_json(const record_info_t *ri, const bench_rt_t *rt, const bench_latency_t *lat,
                    int complete) {
  struct utsname u;
  const char *kernel = uname(&u) == 0 ? u.release : "unknown";
  char start[32];
  time_t now = time(NULL);
  struct tm tm;
  gmtime_r(&now, &tm);
  strftime(start, sizeof start, "%Y-%m-%dT%H:%M:%SZ", &tm);
  char hash[32];
  snprintf(hash, sizeof hash, "fnv1a64:%016llx", ri->vehicle->hash);
  json_t *j = json_pack("{s:s, s:s, s:s, s:s, s:[], s:I, s:s, s:s, s:{s:s, s:s, s:s}, s:s, s:s, "
                        "s:b, s:f, s:f}",
                        "hugbench_version", "0.1.0", "git_revision", HUG_GIT_REVISION,
                        "scenario_id", ri->scenario_id, "scenario_title", ri->scenario_title,
                        "requirements", "seed", (json_int_t)ri->seed, "clock", ri->clock,
                        "interface", ri->ifname, "vehicle", "name", ri->vehicle->name, "path",
                        ri->vehicle->path, "hash", hash, "kernel", kernel, "start_utc", start,
                        "complete", complete, "step_s", ri->step, "duration_s", ri->duration);
  if (!j) return -1;
  if (rt) {
    json_object_set_new(j, "simulated_s", json_real(rt->state.t));
    json_t *faults = json_array();
    for (int i = 0; i < rt->n_faults; i++) {
      const bench_fault_t *f = &rt->faults[i];
      json_array_append_new(faults, json_pack("{s:s, s:f, s:f}", "name", bench_fault_name(f->kind),
                                              "start_s", f->start, "end_s",
                                              f->end < ri->duration ? f->end : ri->duration));
    }
    json_object_set_new(j, "faults", faults);
    const canio_rx_stats_t *s = &rt->rx.stats;
    json_object_set_new(j, "can",
                        json_pack("{s:I, s:I, s:i, s:i, s:i, s:i, s:i}", "tx",
                                  (json_int_t)rt->counters.frames_tx, "rx",
                                  (json_int_t)rt->counters.frames_rx, "ok", (int)s->ok, "bad_crc",
                                  (int)s->bad_crc, "counter_stuck", (int)s->counter_stuck,
                                  "counter_jump", (int)s->counter_jump, "unknown_id",
                                  (int)s->unknown_id));
  }
  if (lat && lat->count)
    json_object_set_new(j, "loop",
                        json_pack("{s:f, s:f, s:f, s:I}", "p50_us",
                                  (double)bench_latency_quantile(lat, 0.5) / 1e3, "p99_us",
                                  (double)bench_latency_quantile(lat, 0.99) / 1e3, "max_us",
                                  (double)lat->max_ns / 1e3, "overruns", (json_int_t)lat->overruns));
  return dump_atomic(j, ri->dir, "run.json");
}

int record_verdicts_none(const record_info_t *ri, int ok) {
  json_t *j = json_pack("{s:s, s:b, s:s, s:[]}", "scenario", ri->scenario_id, "expected_to_fail",
                        0, "verdict", ok ? "pass" : "error", "checks");
  if (!j) return -1;
  return dump_atomic(j, ri->dir, "verdicts.json");
}
