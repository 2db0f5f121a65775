/* The run record writer (non-real-time thread). */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "hug/bench_scenario.h"
#include "hug/bench_psu_desc.h"
#include "hug/bench_writer.h"
#include "hug/bench_mbio.h"
#include "hug/canio_trace.h"

#define DEG (180.0 / 3.14159265358979323846)

static void note_error(bench_writer_t *w, int rc, const char *file) {
  if (rc >= 0) return;
  if (w->sum.write_errors++ == 0) {
    snprintf(w->error_file, sizeof w->error_file, "%s", file);
    snprintf(w->error_text, sizeof w->error_text, "%s", errno ? strerror(errno) : "write failed");
    w->error_t = w->last_t;
  }
}

/* The header of telemetry.csv: the signals' names (hug/rpt_signals.def),
 * each followed by a comma; the last comma is written as the line's end. */
static const char TELEMETRY_NAMES[] =
#define SIGNAL(name, unit, precision, source, expression) #name ","
#include "hug/rpt_signals.def"
    ;

static void write_snapshot(bench_writer_t *w, const bench_snapshot_t *s) {
  double v[BENCH_N_SIGNALS];
  bench_eval_snapshot_values(s, v);
  char line[2048];
  size_t n = 0;
  for (int i = 0; i < BENCH_N_SIGNALS && n < sizeof line; i++)
    n += (size_t)snprintf(line + n, sizeof line - n, "%s%.*f", i ? "," : "",
                          bench_rt_signal_precision(i), v[i]);
  w->last_t = s->t;
  errno = 0;
  int rc = n < sizeof line - 1 ? fprintf(w->telemetry, "%s\n", line) : -1;
  note_error(w, rc, "telemetry.csv");
  /* summary */
  bench_summary_t *m = &w->sum;
  m->snapshots++;
  if (s->pos[2] > m->max_depth) m->max_depth = s->pos[2];
  if (!m->have_energy) {
    m->energy_first_wh = s->battery_wh;
    m->have_energy = 1;
  }
  m->energy_last_wh = s->battery_wh;
  if (s->horizontal > m->hspeed_max) m->hspeed_max = s->horizontal;
  /* steady glide: deeper than 10 m, engine at a limit, pitch rate small */
  int steady = s->pos[2] > 10.0 && fabs(s->ballast) > 440e-6 && fabs(s->nu[4]) < 0.2 / DEG &&
               fabs(s->cmd.ballast_cc * 1e-6 - s->ballast) < 1e-6 && s->speed > 0.05;
  double g = s->path_angle * DEG;
  if (steady && s->vertical > 0.0 && s->ballast < 0.0) {
    if (m->dive_n == 0 || g < m->dive_path_min) m->dive_path_min = g;
    if (m->dive_n == 0 || g > m->dive_path_max) m->dive_path_max = g;
    m->dive_path_sum += g;
    m->dive_hspeed_sum += s->horizontal;
    m->dive_n++;
  } else if (steady && s->vertical < 0.0 && s->ballast > 0.0) {
    if (m->climb_n == 0 || g < m->climb_path_min) m->climb_path_min = g;
    if (m->climb_n == 0 || g > m->climb_path_max) m->climb_path_max = g;
    m->climb_path_sum += g;
    m->climb_hspeed_sum += s->horizontal;
    m->climb_n++;
  }
  if (s->pos[2] > 2.0 && !m->left_surface) {
    m->left_surface = 1;
    m->left_surface_n = s->pos[0];
    m->left_surface_e = s->pos[1];
  } else if (s->pos[2] < 0.5 && m->left_surface && s->vertical <= 0.0) {
    m->left_surface = 0;
    m->cycles++;
    m->cycle_distance = hypot(s->pos[0] - m->left_surface_n, s->pos[1] - m->left_surface_e);
  }
}

static int drain(bench_writer_t *w) {
  int n = 0;
  bench_snapshot_t s;
  while (w->snapshots && bench_ring_pop(w->snapshots, &s)) {
    write_snapshot(w, &s);
    n++;
  }
  canio_frame_t f;
  while (w->frames && bench_ring_pop(w->frames, &f)) {
    errno = 0;
    note_error(w, canio_trace_write(w->trace, &f, w->ifname, 0), "trace.log");
    w->sum.frames++;
    n++;
  }
  bench_event_t e;
  while (w->events && bench_ring_pop(w->events, &e)) {
    errno = 0;
    char text[BENCH_EVENT_TEXT_MAX];
    const char *label = bench_writer_event_label(w, &e); /* before the text: both use w->label */
    char name[sizeof w->label];
    snprintf(name, sizeof name, "%s", label);
    bench_writer_event_text(w, &e, text, sizeof text);
    note_error(w,
               fprintf(w->events_csv, "%.3f,%s,%d,%d,%s,%s\n", e.t, bench_rt_event_name(e.kind),
                       e.a, e.b, name, text),
               "events.csv");
    w->sum.events++;
    n++;
  }
  return n;
}

const char *bench_writer_event_label(bench_writer_t *w, const bench_event_t *e) {
  const char *name = NULL;
  switch (e->kind) {
  case BENCH_EV_FAULT_ON:
  case BENCH_EV_FAULT_OFF:
    if (w->faults && e->a >= 0 && e->a < BENCH_MAX_FAULTS && w->faults[e->a].label[0])
      name = w->faults[e->a].label;
    else
      name = bench_fault_name(e->b);
    break;
  case BENCH_EV_CHECK:
    if (w->scn && e->a >= 0 && (unsigned)e->a < w->scn->n_checks) name = w->scn->checks[e->a].id;
    break;
  case BENCH_EV_TIMELINE:
    if (w->scn && e->a >= 0 && (unsigned)e->a < w->scn->n_events) {
      const scn_event_t *ev = &w->scn->events[e->a];
      size_t nf;
      const char *const *fn = bench_scenario_faults(&nf);
      name = (ev->action == SCN_ACT_FAULT_ON || ev->action == SCN_ACT_FAULT_OFF) &&
                     ev->fault >= 0 && (size_t)ev->fault < nf
                 ? fn[ev->fault]
                 : bench_scenario_action_name(ev->action);
    }
    break;
  case BENCH_EV_PSU:
  case BENCH_EV_PSU_ERROR:
    name = bench_psu_desc_op_name(e->a);
    break;
  case BENCH_EV_CYCLE_LATE: { /* "missing MS_CMD RUDDER_CMD" */
    size_t len = (size_t)snprintf(w->label, sizeof w->label, "missing");
    for (int m = 0; m < CANIO_MSG_COUNT && m < 31 && len < sizeof w->label; m++)
      if ((uint32_t)e->b & (1u << m))
        len +=
            (size_t)snprintf(w->label + len, sizeof w->label - len, " %s", canio_messages[m].name);
    name = w->label;
    break;
  }
  case BENCH_EV_RX_REJECT: /* "BE_CMD: CRC mismatch", "0x7FF: unknown identifier" */
    name = canio_reject_name((uint32_t)e->a, e->b, w->label, sizeof w->label);
    break;
  default:
    break;
  }
  return name ? name : "";
}

/* A value's name from the message table, else the number. */
static const char *vname(int msg, int sig, long v, char *buf, size_t n) {
  if (!canio_value_name(msg, sig, v, buf, n)) snprintf(buf, n, "%ld", v);
  return buf;
}

void bench_writer_event_text(bench_writer_t *w, const bench_event_t *e, char *buf, size_t n) {
  char x[64], y[64];
  const char *label = bench_writer_event_label(w, e);
  if (!buf || n == 0) return;
  switch (e->kind) {
  case BENCH_EV_RUN_END:
    snprintf(
        buf, n, "run ended (bench run state: %s)",
        vname(CANIO_MSG_BENCH_HEARTBEAT, CANIO_SIG_BENCH_HEARTBEAT_RUN_STATE, e->a, x, sizeof x));
    break;
  case BENCH_EV_WATCHDOG_TRIP:
    snprintf(buf, n, "controller heartbeat lost: watchdog tripped (safe action: %s)",
             e->a == BENCH_SAFE_NEUTRAL ? "neutral" : "hold");
    break;
  case BENCH_EV_CTRL_FIRST:
  case BENCH_EV_CTRL_MODE:
    snprintf(buf, n, "%scontroller mode %s; state %s",
             e->kind == BENCH_EV_CTRL_FIRST ? "first heartbeat: " : "",
             vname(CANIO_MSG_CTRL_HEARTBEAT, CANIO_SIG_CTRL_HEARTBEAT_MODE, e->a, x, sizeof x),
             vname(CANIO_MSG_CTRL_HEARTBEAT, CANIO_SIG_CTRL_HEARTBEAT_STATE, e->b, y, sizeof y));
    break;
  case BENCH_EV_CYCLE_LATE:
    snprintf(buf, n, "a cycle's answer came %s", label);
    break;
  case BENCH_EV_BUS_ERROR:
    snprintf(buf, n, "bus send error (code %d)", e->a);
    break;
  case BENCH_EV_FAULT_ON:
    snprintf(buf, n, "fault %s on", label);
    break;
  case BENCH_EV_FAULT_OFF:
    snprintf(buf, n, "fault %s off", label);
    break;
  case BENCH_EV_CHECK:
    snprintf(buf, n, "check %s: %s", label,
             e->b == 1   ? "pass"
             : e->b == 0 ? "FAIL"
                         : "not evaluated");
    break;
  case BENCH_EV_TIMELINE: { /* "timeline event 0: set current_scale=1.5" */
    size_t k = (size_t)snprintf(buf, n, "timeline event %d: %s%s%s", e->a,
                                bench_scenario_action_name(e->b),
                                strcmp(label, bench_scenario_action_name(e->b)) ? " " : "",
                                strcmp(label, bench_scenario_action_name(e->b)) ? label : "");
    const scn_event_t *ev =
        w->scn && e->a >= 0 && (unsigned)e->a < w->scn->n_events ? &w->scn->events[e->a] : NULL;
    for (unsigned p = 0; ev && p < ev->n_params && k < n; p++)
      k += (size_t)snprintf(buf + k, n - k, " %s=%g", ev->params[p].key, ev->params[p].value);
    break;
  }
  case BENCH_EV_MISSION:
    snprintf(buf, n, "mission command sent: %s",
             vname(CANIO_MSG_MISSION_CMD, CANIO_SIG_MISSION_CMD_COMMAND, e->a, x, sizeof x));
    break;
  case BENCH_EV_ENV:
    snprintf(buf, n, "environment changed%s", e->a ? " (the water density too)" : "");
    break;
  case BENCH_EV_OPERATOR: {
    char d[96];
    bench_mbio_describe_write(e->a, (uint16_t)e->b, d, sizeof d);
    snprintf(buf, n, "operator (Modbus) wrote %s", d);
    break;
  }
  case BENCH_EV_RESUME:
    snprintf(buf, n, "run resumed after %d ms (wall clock)", e->a);
    break;
  case BENCH_EV_PSU:
    if (e->a == MBIO_PSU_OP_OUTPUT)
      snprintf(buf, n, "power supply output %s", e->b ? "on" : "off");
    else
      snprintf(buf, n, "power supply %s set to %.3f %s",
               e->a == MBIO_PSU_OP_VOLTAGE ? "voltage" : "current limit", e->b / 1000.0,
               e->a == MBIO_PSU_OP_VOLTAGE ? "V" : "A");
    break;
  case BENCH_EV_PSU_ERROR:
    snprintf(buf, n, "power supply %s failed: %s", label, bench_psu_desc_strerror(e->b));
    break;
  case BENCH_EV_BOARD_OFF:
    snprintf(buf, n, "board under test unpowered (%.3f V)", e->a / 1000.0);
    break;
  case BENCH_EV_BOARD_ON:
    snprintf(buf, n, "board under test powered again (%.3f V): it boots", e->a / 1000.0);
    break;
  case BENCH_EV_RX_REJECT:
    snprintf(buf, n, "frame rejected: %s", label);
    break;
  case BENCH_EV_PAUSE_LIMIT:
    snprintf(buf, n, "paused %d ms, beyond --max-pause: the run ends as an error", e->a);
    break;
  default: /* the table's text (hug/bench_events.def), else the name */
    snprintf(buf, n, "%s",
             bench_rt_event_text(e->kind) ? bench_rt_event_text(e->kind)
                                          : bench_rt_event_name(e->kind));
    break;
  }
  /* the record's CSV splits at commas and ends rows at newlines */
  for (char *p = buf; *p; p++)
    if (*p == ',' || *p == '\n' || *p == '\r') *p = ';';
}

/* fflush (or fclose, close != 0) of the three record files, each failure
 * noted with its file's name. */
static void end_files(bench_writer_t *w, int close) {
  FILE *fs[3] = {w->telemetry, w->trace, w->events_csv};
  const char *names[3] = {"telemetry.csv", "trace.log", "events.csv"};
  for (int i = 0; i < 3; i++) {
    errno = 0;
    note_error(w, (close ? fclose(fs[i]) : fflush(fs[i])) == 0 ? 0 : -1, names[i]);
  }
}

static void flush_all(bench_writer_t *w) {
  end_files(w, 0);
}

static void *writer_main(void *arg) {
  bench_writer_t *w = arg;
  long idle_ms = 0; /* ms slept since the last flush */
  while (w->hold_cycles > 0 && atomic_load(&w->cycles) < w->hold_cycles &&
         !atomic_load(&w->loop_waiting) && !atomic_load(&w->stop)) {
    struct timespec ts = {0, 1000000L};
    nanosleep(&ts, NULL);
  }
  for (;;) {
    int stop = atomic_load(&w->stop);
    int n = drain(w);
    if (stop && n == 0) break;
    /* the pace follows the flow: what one pass found sets the next sleep,
     * so a slow run (real time, a bus under User-Mode Linux) wakes the
     * writer seldom and a fast one (lockstep in process, ~100 frames a
     * millisecond) often enough that no ring comes near full (the frame
     * ring holds 65536; 10 ms of the fastest run is a few thousand) */
    long ms = n > 4096 ? 0 : n > 256 ? 2 : 10;
    if (ms > 0) {
      struct timespec ts = {0, ms * 1000000L};
      nanosleep(&ts, NULL);
    }
    if ((idle_ms += ms) >= 200) { /* on disk every 200 ms or so of sleep */
      flush_all(w);
      idle_ms = 0;
    }
  }
  flush_all(w);
  return NULL;
}

int bench_writer_start(bench_writer_t *w, const char *dir, const char *ifname,
                       bench_ring_t *snapshots, bench_ring_t *frames, bench_ring_t *events,
                       char *err, size_t errlen) {
  const bench_fault_t *faults = w->faults; /* set by the caller before the start */
  const scn_scenario_t *scn = w->scn;
  long hold = w->hold_cycles;
  memset(w, 0, sizeof *w);
  w->faults = faults;
  w->scn = scn;
  w->hold_cycles = hold;
  w->snapshots = snapshots;
  w->frames = frames;
  w->events = events;
  snprintf(w->ifname, sizeof w->ifname, "%s", ifname ? ifname : "can0");
  char path[1024];
  const char *names[3] = {"telemetry.csv", "trace.log", "events.csv"};
  FILE **fs[3] = {&w->telemetry, &w->trace, &w->events_csv};
  for (int i = 0; i < 3; i++) {
    int np = snprintf(path, sizeof path, "%s/%s", dir, names[i]);
    /* O_CLOEXEC: no child inherits the record; O_NOFOLLOW: never written
     * through a link */
    int fd = np < 0 || (size_t)np >= sizeof path
                 ? -1
                 : open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0666);
    if (np >= 0 && (size_t)np >= sizeof path) errno = ENAMETOOLONG;
    *fs[i] = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!*fs[i]) {
      int e = errno;
      if (fd >= 0) close(fd);
      snprintf(err, errlen, "%s/%s: cannot write: %s", dir, names[i],
               e == ELOOP ? "it is a symbolic link (a record is never written through one)"
                          : strerror(e));
      for (int j = 0; j < i; j++)
        fclose(*fs[j]);
      return -1;
    }
  }
  fprintf(w->telemetry, "%.*s\n", (int)sizeof TELEMETRY_NAMES - 2, TELEMETRY_NAMES);
  fputs("t_s,event,a,b,name,text\n", w->events_csv);
  atomic_init(&w->stop, 0);
  atomic_init(&w->cycles, 0);
  atomic_init(&w->loop_waiting, 0);
  if (pthread_create(&w->thread, NULL, writer_main, w) != 0) {
    snprintf(err, errlen, "cannot start the writer thread");
    for (int j = 0; j < 3; j++)
      fclose(*fs[j]);
    return -1;
  }
  w->started = 1;
  return 0;
}

void bench_writer_stop(bench_writer_t *w) {
  if (!w->started) return;
  atomic_store(&w->stop, 1);
  pthread_join(w->thread, NULL);
  end_files(w, 1);
  w->started = 0;
}
