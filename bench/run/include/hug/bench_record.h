/* The run's own files beside the writer's: run.json (environment, written at
 * the start with "complete": false and again at the end) and
 * verdicts.json (bench/run). */
#ifndef HUG_BENCH_RECORD_H
#define HUG_BENCH_RECORD_H

#include "hug/bench_rt.h"
#include "hug/bench_scenario.h"
#include "hug/bench_vehicle.h"
#include "hug/canio_ctl.h"
#include "hug/canio_socket.h"

typedef struct {
  const char *dir, *clock, *ifname, *scenario_id, *scenario_title;
  const char *trace_clock; /* "sim" or "wall": trace.log's timestamps */
  unsigned long long seed;
  const bench_vehicle_info_t *vehicle;
  double step, duration;
  const scn_scenario_t *scn; /* optional: requirements, expect, the file and its hash */
  const char *scn_path;
  const char *command;     /* NULL, or the command that reproduces the run */
  const char *const *sets; /* the --set KEY=VALUE applied */
  int n_sets;
  unsigned long long scn_hash;
  const char *water_path;             /* NULL, or the water profile (copied as water.csv) */
  double surface_density;             /* kg/m^3: the water's at the surface */
  const char *record_error;           /* NULL, or what made the record incomplete (one line) */
  long long start_utc;                /* s since the epoch when the run started (0: now) */
  const char *end_reason;             /* NULL, or why the run ended early as an error of its own
                                         ("controller_stopped_answering", "controller_exited",
                                         "second_sender", "not_real_time"): run.json end_reason */
  const char *end_message;            /* ... and the message (run.json end_message, verdicts.json
                                         reason) */
  const bench_rt_limits_t *rt_limits; /* real time: the loop's limits (run.json loop.limits,
                                         loop.real_time); NULL in lockstep */
  double control_period;              /* s: the default latency limit */
  const canio_ctl_info_t *can_start;  /* the CAN controller at the start (run.json
                                         can_controller); NULL: the in-process bus */
  const canio_ctl_info_t *can_end;    /* ... and at the end (kind NONE: not read) */
  int can_set;                        /* --bitrate set it */
  const canio_sock_stats_t *can_sock; /* the socket's counters at the end (run.json can:
                                         tx_dropped, rx_overflow, netdown); NULL: none, 0 */
  double loop_wall_s;                 /* wall time of the simulation loop (start handshake included,
                                         set-up and reports not): run.json loop_wall_s and
                                         speed_factor; 0: not known */
} bench_record_info_t;

/* Writes DIR/run.json (atomically: a temporary file renamed).  With rt and
 * lat NULL: the start of the run ("complete": false).  Returns 0 or -1. */
int bench_record_run_json(const bench_record_info_t *ri, const bench_rt_t *rt,
                          const bench_rt_latency_t *lat, int complete);
/* Writes DIR/verdicts.json of a scenario: its verdict (0 pass, 1 fail,
 * 2 error) and every check's (reports/README.md).  Returns 0 or -1. */
int bench_record_verdicts(const bench_record_info_t *ri, const scn_scenario_t *s,
                          const scn_verdict_t *v, int verdict);
/* Writes DIR/verdicts.json for a run without checks. */
int bench_record_verdicts_none(const bench_record_info_t *ri, int ok);

#endif
