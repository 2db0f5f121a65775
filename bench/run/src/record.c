#include <fcntl.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>
#include <unistd.h>

#include "hug/bench_record.h"
#include "hug/bench_version.h"

/* j (taken) as DIR/NAME, through NAME.tmp (O_CLOEXEC, never through a
 * link) renamed over it.  0, or -1 (nothing half-written left behind). */
static int dump_atomic(json_t *j, const char *dir, const char *name) {
  char path[1024], tmp[1100];
  int np = snprintf(path, sizeof path, "%s/%s", dir, name);
  int nt = snprintf(tmp, sizeof tmp, "%s/%s.tmp", dir, name);
  if (np < 0 || (size_t)np >= sizeof path || nt < 0 || (size_t)nt >= sizeof tmp) {
    json_decref(j);
    return -1; /* a path cut short is never used */
  }
  int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  int rc = fd < 0 ? -1 : json_dumpfd(j, fd, JSON_INDENT(2) | JSON_SORT_KEYS);
  json_decref(j);
  if (fd >= 0 && close(fd) != 0) rc = -1;
  if (rc != 0) {
    if (fd >= 0) remove(tmp); /* a full disk: no half-written run.json.tmp left behind */
    return -1;
  }
  return rename(tmp, path) == 0 ? 0 : -1;
}

/* run.json's scenario part: its requirements into j's list, its file (path,
 * copy, hash) and what it expects. */
static void scenario_json(json_t *j, const bench_record_info_t *ri) {
  json_t *req = json_object_get(j, "requirements");
  for (unsigned i = 0; i < ri->scn->n_requirements; i++)
    json_array_append_new(req, json_string(ri->scn->requirements[i]));
  char sh[32];
  snprintf(sh, sizeof sh, "fnv1a64:%016llx", ri->scn_hash);
  json_object_set_new(j, "scenario",
                      json_pack("{s:s, s:s, s:s, s:s}", "path", ri->scn_path ? ri->scn_path : "",
                                "copy", "scenario.yaml", "hash", sh, "expect",
                                ri->scn->expect == SCN_EXPECT_FAIL ? "fail" : "pass"));
}

/* run.json's "faults": each fault that fired, with its span (cut at the run's end). */
static json_t *faults_json(const bench_record_info_t *ri, const bench_rt_t *rt) {
  json_t *faults = json_array();
  for (int i = 0; i < rt->n_faults; i++) {
    const bench_fault_t *f = &rt->faults[i];
    if (f->start > ri->duration) continue; /* a timeline fault that never fired */
    json_array_append_new(faults,
                          json_pack("{s:s, s:s, s:f, s:f}", "name",
                                    f->label[0] ? f->label : bench_fault_name(f->kind), "kind",
                                    bench_fault_name(f->kind), "start_s", f->start, "end_s",
                                    f->end < ri->duration ? f->end : ri->duration));
  }
  return faults;
}

/* run.json's "can": the frames sent and taken, the received ones rejected,
 * by why (every kind canio_rx_check counts: rx = ok + rejected, rejected =
 * the sum of the kinds), the send errors and the socket's counters, and the
 * frames a fault put on the bus: every counter of the summary's CAN lines. */
static json_t *can_json(const bench_record_info_t *ri, const bench_rt_t *rt) {
  const canio_rx_stats_t *s = &rt->rx.stats;
  const canio_sock_stats_t *ss = ri->can_sock;
  const struct {
    const char *name;
    uint64_t value;
    int kind; /* a kind of reject: summed into "rejected" */
  } c[] = {
      {"tx", rt->counters.frames_tx, 0},
      {"rx", rt->counters.frames_rx, 0},
      {"ok", s->ok, 0},
      {"counter_jump", s->counter_jump, 0},
      {"frames_lost", s->frames_lost, 0},
      {"unknown_id", s->unknown_id, 1},
      {"wrong_len", s->wrong_len, 1},
      {"rtr", s->rtr, 1},
      {"fd", s->fd, 1},
      {"ext", s->ext, 1},
      {"error_frames", s->error_frames, 1},
      {"bad_crc", s->bad_crc, 1},
      {"counter_stuck", s->counter_stuck, 1},
      {"out_of_range", s->out_of_range, 1},
      {"tx_errors", rt->counters.tx_errors, 0},
      {"tx_dropped", ss ? ss->tx_dropped : 0, 0},
      {"rx_overflow", ss ? ss->rx_overflow_drops : 0, 0},
      {"netdown", ss ? ss->netdown : 0, 0},
      {"reject_events_suppressed", rt->counters.reject_events_suppressed, 0},
      {"injected_flood_frames", rt->counters.flood_frames, 0},
      {"injected_error_frames", rt->counters.error_frames_sent, 0},
  };
  json_t *j = json_object();
  uint64_t rejected = 0;
  for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
    json_object_set_new(j, c[i].name, json_integer((json_int_t)c[i].value));
    if (c[i].kind) rejected += c[i].value;
  }
  json_object_set_new(j, "rejected", json_integer((json_int_t)rejected));
  return j;
}

/* What the loop left, into j: the end time, the simulated and wall time, the
 * watchdog, the faults, the CAN counts and the control cycles. */
static void loop_end_json(json_t *j, const bench_record_info_t *ri, const bench_rt_t *rt,
                          const char *end) {
  json_object_set_new(j, "end_utc", json_string(end));
  json_object_set_new(j, "simulated_s", json_real(rt->state.t));
  if (ri->loop_wall_s > 0.0) { /* the wall clock's: never compared between runs */
    json_object_set_new(j, "loop_wall_s", json_real(ri->loop_wall_s));
    json_object_set_new(j, "speed_factor", json_real(rt->state.t / ri->loop_wall_s));
  }
  json_object_set_new(
      j, "watchdog",
      json_pack("{s:i, s:o, s:o, s:f, s:b}", "trips", (int)rt->wd_trips, "first_trip_s",
                rt->wd_trips ? json_real(rt->wd_first_trip) : json_null(), "last_trip_s",
                rt->wd_trips ? json_real(rt->wd_trip_time) : json_null(), "tripped_s",
                bench_rt_watchdog_tripped_s(rt), "tripped_at_end", rt->watchdog_tripped));
  json_object_set_new(j, "faults", faults_json(ri, rt));
  json_object_set_new(j, "can", can_json(ri, rt));
  json_object_set_new(j, "cycles",
                      json_pack("{s:I, s:I, s:I, s:I}", "total", (json_int_t)rt->counters.cycles,
                                "incomplete_answers", (json_int_t)rt->counters.cycles_late,
                                "stale_answers", (json_int_t)rt->counters.stale_answers,
                                "foreign_frames", (json_int_t)rt->counters.foreign_frames));
}

/* run.json's "can_controller": the interface's kind and, for a real
 * controller, its bitrate, states and error counters (at the start and end). */
static json_t *can_controller_json(const bench_record_info_t *ri) {
  const canio_ctl_info_t *a = ri->can_start, *e = ri->can_end;
  static const char *const kinds[] = {"not_read", "virtual", "controller", "unknown"};
  json_t *c =
      json_pack("{s:s, s:s, s:s}", "interface", ri->ifname, "kind",
                kinds[a->kind <= CANIO_CTL_UNKNOWN ? a->kind : 0], "link_kind", a->link_kind);
  if (c && a->kind == CANIO_CTL_VIRTUAL)
    json_object_set_new(c, "note",
                        json_string("virtual: bitrate, state and error counters do not apply"));
  if (c && a->kind == CANIO_CTL_CONTROLLER) {
    if (!e || e->kind != CANIO_CTL_CONTROLLER) e = a;
    if (a->have_bitrate) {
      json_object_set_new(c, "bitrate", json_integer(a->bitrate));
      json_object_set_new(c, "restart_ms", json_integer(a->restart_ms));
    }
    json_object_set_new(c, "bitrate_set", json_boolean(ri->can_set));
    json_object_set_new(c, "state_start",
                        a->have_state ? json_string(canio_ctl_state_name(a->state)) : json_null());
    json_object_set_new(c, "state_end",
                        e->have_state ? json_string(canio_ctl_state_name(e->state)) : json_null());
    if (e->have_berr) {
      json_object_set_new(c, "tx_error_counter", json_integer(e->tx_errors));
      json_object_set_new(c, "rx_error_counter", json_integer(e->rx_errors));
    }
    if (e->have_stats)
      json_object_set_new(
          c, "device_stats",
          json_pack("{s:I, s:I, s:I, s:I, s:I, s:I}", "bus_errors", (json_int_t)e->bus_errors,
                    "error_warning", (json_int_t)e->error_warning, "error_passive",
                    (json_int_t)e->error_passive, "bus_off", (json_int_t)e->bus_off, "restarts",
                    (json_int_t)e->restarts, "arbitration_lost", (json_int_t)e->arbitration_lost));
  }
  return c;
}

/* run.json's "loop": the real-time loop's wake latency and overruns, and with
 * limits, the limits and whether the run was real time. */
static json_t *latency_json(const bench_record_info_t *ri, const bench_rt_latency_t *lat) {
  json_t *loop = json_pack("{s:f, s:f, s:f, s:I, s:I}", "p50_us",
                           (double)bench_rt_latency_quantile(lat, 0.5) / 1e3, "p99_us",
                           (double)bench_rt_latency_quantile(lat, 0.99) / 1e3, "max_us",
                           (double)lat->max_ns / 1e3, "overruns", (json_int_t)lat->overruns,
                           "wakeups", (json_int_t)lat->count);
  if (loop && ri->rt_limits) {
    char spec[32], why[8];
    bench_rt_limits_overruns_str(ri->rt_limits, spec, sizeof spec);
    json_object_set_new(
        loop, "limits",
        json_pack("{s:s, s:I, s:f}", "max_overruns", spec, "overruns_allowed",
                  (json_int_t)bench_rt_limits_overruns_allowed(ri->rt_limits, lat->count),
                  "max_latency_us",
                  bench_rt_limits_latency(ri->rt_limits, ri->control_period) * 1e6));
    json_object_set_new(
        loop, "real_time",
        json_boolean(!bench_rt_judge(lat, ri->rt_limits, ri->control_period, why, sizeof why)));
  }
  return loop;
}

int bench_record_run_json(const bench_record_info_t *ri, const bench_rt_t *rt,
                          const bench_rt_latency_t *lat, int complete) {
  struct utsname u;
  const char *kernel = uname(&u) == 0 ? u.release : "unknown";
  char start[32], end[32];
  time_t now = time(NULL), t0 = ri->start_utc > 0 ? (time_t)ri->start_utc : now;
  struct tm tm;
  gmtime_r(&t0, &tm);
  strftime(start, sizeof start, "%Y-%m-%dT%H:%M:%SZ", &tm);
  gmtime_r(&now, &tm);
  strftime(end, sizeof end, "%Y-%m-%dT%H:%M:%SZ", &tm);
  char hash[32];
  snprintf(hash, sizeof hash, "fnv1a64:%016llx", ri->vehicle->hash);
  json_t *j = json_pack(
      "{s:s, s:s, s:s, s:s, s:[], s:I, s:s, s:s, s:{s:s, s:s, s:s}, s:s, s:s, "
      "s:b, s:f, s:f}",
      "hugbench_version", bench_version_number(), "git_revision", bench_version_revision(),
      "scenario_id", ri->scenario_id, "scenario_title", ri->scenario_title, "requirements", "seed",
      (json_int_t)ri->seed, "clock", ri->clock, "interface", ri->ifname, "vehicle", "name",
      ri->vehicle->name, "path", ri->vehicle->path, "hash", hash, "kernel", kernel, "start_utc",
      start, "complete", complete, "step_s", ri->step, "duration_s", ri->duration);
  if (!j) return -1;
  if (ri->scn) scenario_json(j, ri);
  json_object_set_new(j, "vehicle_copy", json_string("vehicle.yaml"));
  json_t *water = json_pack("{s:s, s:f}", "kind", ri->water_path ? "profile" : "uniform",
                            "surface_density", ri->surface_density);
  if (water && ri->water_path) {
    json_object_set_new(water, "path", json_string(ri->water_path));
    json_object_set_new(water, "copy", json_string("water.csv"));
  }
  if (water) json_object_set_new(j, "water", water);
  json_t *sets = json_array();
  for (int i = 0; i < ri->n_sets; i++)
    json_array_append_new(sets, json_string(ri->sets[i]));
  json_object_set_new(j, "sets", sets);
  if (ri->command) json_object_set_new(j, "command", json_string(ri->command));
  if (ri->trace_clock) json_object_set_new(j, "trace_clock", json_string(ri->trace_clock));
  if (ri->record_error) json_object_set_new(j, "record_error", json_string(ri->record_error));
  if (ri->end_reason) {
    json_object_set_new(j, "end_reason", json_string(ri->end_reason));
    json_object_set_new(j, "end_message", json_string(ri->end_message ? ri->end_message : ""));
  }
  if (rt) loop_end_json(j, ri, rt, end);
  if (rt && ri->can_start) json_object_set_new(j, "can_controller", can_controller_json(ri));
  if (lat && lat->count) json_object_set_new(j, "loop", latency_json(ri, lat));
  return dump_atomic(j, ri->dir, "run.json");
}

int bench_record_verdicts_none(const bench_record_info_t *ri, int ok) {
  json_t *j = json_pack("{s:s, s:b, s:s, s:[]}", "scenario", ri->scenario_id, "expected_to_fail", 0,
                        "verdict", ok ? "pass" : "error", "checks");
  if (!j) return -1;
  if (ri->end_message) json_object_set_new(j, "reason", json_string(ri->end_message));
  return dump_atomic(j, ri->dir, "verdicts.json");
}

static const char *const k_kinds[] = {"always", "eventually", "at_end",
                                      "max",    "min",        "time_between"};

int bench_record_verdicts(const bench_record_info_t *ri, const scn_scenario_t *s,
                          const scn_verdict_t *v, int verdict) {
  static const char *const names[] = {"pass", "fail", "error"};
  json_t *checks = json_array();
  size_t ns;
  const scn_signal_t *sig = bench_scenario_signals(&ns);
  for (unsigned i = 0; i < s->n_checks; i++) {
    const scn_check_t *c = &s->checks[i];
    const scn_verdict_t *x = &v[i];
    int tb = c->kind == SCN_CHECK_TIME_BETWEEN;
    const char *unit = tb ? "s" : sig[c->signal].unit;
    char expected[160], actual[96];
    if (tb)
      snprintf(expected, sizeof expected, "%s -> %s within %g s",
               c->from.is_cond ? "condition" : c->from.event,
               c->to.is_cond ? "condition" : c->to.event, c->limit);
    else
      snprintf(expected, sizeof expected, "%s in [%g, %g] %s", k_kinds[c->kind], c->lo, c->hi,
               unit);
    if (!x->evaluated)
      snprintf(actual, sizeof actual, "%s",
               tb ? "from_event never happened" : "no sample in the window");
    else
      snprintf(actual, sizeof actual, "%.4g %s", x->actual, unit);
    json_t *o =
        json_pack("{s:s, s:s, s:s, s:s, s:s, s:s, s:s, s:[f, f]}", "id", c->id, "description",
                  c->description, "kind", k_kinds[c->kind], "signal", tb ? "" : sig[c->signal].name,
                  "expected", expected, "actual", actual, "verdict",
                  !x->evaluated ? "not_evaluated"
                  : x->pass     ? "pass"
                                : "fail",
                  "band", x->expected_lo, x->expected_hi);
    if (!o) continue;
    json_object_set_new(o, "t_s", x->when >= 0 && x->evaluated ? json_real(x->when) : json_null());
    json_object_set_new(o, "window", tb ? json_null() : json_pack("[f, f]", c->t0, c->t1));
    json_object_set_new(o, "value",
                        x->evaluated && isfinite(x->actual) ? json_real(x->actual) : json_null());
    json_object_set_new(
        o, "first_violation",
        x->has_first_out
            ? json_pack("{s:f, s:o}", "t_s", x->first_out_t, "value",
                        isfinite(x->first_out_value) ? json_real(x->first_out_value) : json_null())
            : json_null());
    json_t *req = json_array();
    for (unsigned k = 0; k < c->n_requirements; k++)
      json_array_append_new(req, json_string(c->requirements[k]));
    json_object_set_new(o, "requirements", req);
    json_array_append_new(checks, o);
  }
  json_t *j = json_pack("{s:s, s:s, s:b, s:s, s:o}", "scenario", s->id, "title", s->title,
                        "expected_to_fail", s->expect == SCN_EXPECT_FAIL, "verdict",
                        names[verdict < 0 || verdict > 2 ? 2 : verdict], "checks", checks);
  if (!j) return -1;
  if (ri->end_message) json_object_set_new(j, "reason", json_string(ri->end_message));
  return dump_atomic(j, ri->dir, "verdicts.json");
}
