/* hugbench monitor: its view of a run and the layouts (monitor_view.h). */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hug/bench_fault.h"
#include "hug/can_io.h"
#include "hug/canio_ctl.h"
#include "monitor_view.h"

#define DEG (180.0 / 3.14159265358979323846)

/* A heading in [0, 360) deg as %.1f prints it (never "360.0" or "-0.0"). */
static double heading_deg(double yaw) {
  double h = fmod(yaw * DEG, 360.0);
  if (h < 0) h += 360.0;
  return h >= 359.95 ? 0.0 : h;
}

/* An angle in deg at one decimal, with no "-0.0". */
static double deg1(double rad) {
  const double d = rad * DEG;
  return fabs(d) < 0.05 ? 0.0 : d;
}

static void copy(char *dst, size_t n, const char *src) {
  snprintf(dst, n, "%s", src ? src : "");
}

/* The length of the valid UTF-8 sequence at p (2 to 4), or 0. */
static size_t utf8_seq(const unsigned char *p) {
  size_t len = p[0] >= 0xC2 && p[0] <= 0xDF   ? 2
               : p[0] >= 0xE0 && p[0] <= 0xEF ? 3
               : p[0] >= 0xF0 && p[0] <= 0xF4 ? 4
                                              : 0;
  for (size_t i = 1; i < len; i++)
    if ((p[i] & 0xC0) != 0x80) return 0;
  return len;
}

void mv_clean(char *dst, size_t n, const char *src) {
  const unsigned char *p = (const unsigned char *)(src ? src : "");
  size_t k = 0;
  if (!n) return;
  while (*p && k + 1 < n) {
    size_t len = *p < 0x80 ? 1 : utf8_seq(p);
    /* C0 controls, DEL, C1 controls (U+0080..U+009F) and bytes that are
     * not UTF-8: '?' */
    if (*p < 0x20 || *p == 0x7F || !len || (p[0] == 0xC2 && p[1] < 0xA0)) {
      dst[k++] = '?';
      p++;
      while ((*p & 0xC0) == 0x80)
        p++; /* the rest of a bad sequence */
      continue;
    }
    if (k + len >= n) break;
    memcpy(dst + k, p, len);
    k += len;
    p += len;
  }
  dst[k] = 0;
}

/* Cuts s to at most n bytes without leaving a UTF-8 sequence in halves. */
static void utf8_cut(char *s, size_t n) {
  if (strlen(s) <= n) return;
  while (n > 0 && ((unsigned char)s[n] & 0xC0) == 0x80)
    n--;
  s[n] = 0;
}

/* ---- the view --------------------------------------------------------------- */
void mv_take_state(mv_view_t *w, const hugbench_VehicleState *s) {
  w->st = *s;
  w->st.run_id = NULL;
  w->have_state = 1;
}

void mv_take_sensors(mv_view_t *w, const hugbench_Sensors *s) {
  w->se = *s;
  w->se.run_id = NULL;
  w->have_sens = 1;
}

void mv_take_actuators(mv_view_t *w, const hugbench_Actuators *s) {
  w->ac = *s;
  w->ac.run_id = NULL;
  w->have_act = 1;
}

void mv_take_status(mv_view_t *w, const hugbench_BenchStatus *s) {
  w->bs = *s;
  mv_clean(w->run, sizeof w->run, s->run_id);
  mv_clean(w->scenario, sizeof w->scenario, s->scenario_id);
  mv_clean(w->title, sizeof w->title, s->scenario_title);
  mv_clean(w->clock, sizeof w->clock, s->clock);
  mv_clean(w->ifname, sizeof w->ifname, s->can_interface);
  mv_clean(w->faults, sizeof w->faults, s->faults);
  w->bs.run_id = w->bs.scenario_id = w->bs.scenario_title = NULL;
  w->bs.clock = w->bs.can_interface = w->bs.faults = NULL;
  w->have_status = 1;
}

int mv_take_verdict(mv_view_t *w, const hugbench_Verdict *v, int *changed) {
  char id[sizeof w->v[0].id];
  mv_clean(id, sizeof id, v->check_id);
  int k = 0;
  while (k < w->nv && strcmp(w->v[k].id, id) != 0)
    k++;
  *changed = 0;
  if (k == w->nv) {
    if (w->nv == DDSPUB_MAX_VERDICTS) return -1;
    w->nv++;
    *changed = 1;
  }
  mv_verdict_t *r = &w->v[k];
  mv_verdict_t n = {.result = v->result,
                    .lo = v->expected_lo,
                    .hi = v->expected_hi,
                    .actual = v->actual,
                    .t = v->t};
  copy(n.id, sizeof n.id, id);
  mv_clean(n.unit, sizeof n.unit, v->unit);
  if (!*changed && memcmp(&n, r, sizeof n) != 0) *changed = 1;
  *r = n;
  return k;
}

/* ---- the runs -------------------------------------------------------------- */
static int run_index(mv_runs_t *rs, const char *id, int *is_new) {
  *is_new = 0;
  if (!id || !id[0]) return -1;
  for (int i = 0; i < rs->n; i++)
    if (!strcmp(rs->r[i].id, id)) return i;
  *is_new = 1;
  if (rs->n == MV_MAX_RUNS) {
    rs->overflow++;
    return -1;
  }
  mv_run_t *r = &rs->r[rs->n];
  memset(r, 0, sizeof *r);
  copy(r->id, sizeof r->id, id);
  return rs->n++;
}

int mv_runs_note(mv_runs_t *rs, const char *id) {
  int is_new;
  run_index(rs, id, &is_new);
  return is_new;
}

int mv_runs_status(mv_runs_t *rs, const hugbench_BenchStatus *s) {
  int is_new, i = run_index(rs, s->run_id, &is_new);
  if (i < 0) return is_new;
  mv_run_t *r = &rs->r[i];
  copy(r->scenario, sizeof r->scenario, s->scenario_id);
  r->have_status = 1;
  r->run_state = s->run_state;
  r->start_time = s->start_time;
  r->t = s->t;
  r->duration = s->duration;
  return is_new;
}

const char *mv_utc(double t, char *buf, size_t n) {
  if (!(t > 0) || t > 253402300799.0) { /* before 1970, or after year 9999 */
    copy(buf, n, "?");
    return buf;
  }
  time_t s = (time_t)t;
  struct tm tm;
  if (!gmtime_r(&s, &tm) || !strftime(buf, n, "%Y-%m-%d %H:%M:%S", &tm)) copy(buf, n, "?");
  return buf;
}

static const char *run_state_name(int s) {
  return s == 1 ? "running" : s == 2 ? "paused" : s == 3 ? "ended" : s == 4 ? "aborted" : "?";
}

static int by_start(const void *a, const void *b) {
  const mv_run_t *x = a, *y = b;
  if (x->start_time != y->start_time) return x->start_time < y->start_time ? -1 : 1;
  return strcmp(x->id, y->id);
}

void mv_runs_print(FILE *f, const mv_runs_t *rs) {
  mv_run_t r[MV_MAX_RUNS];
  memcpy(r, rs->r, (size_t)rs->n * sizeof r[0]);
  qsort(r, (size_t)rs->n, sizeof r[0], by_start);
  int wi = 6, ws = 8;               /* "RUN ID", "SCENARIO" */
  for (int i = 0; i < rs->n; i++) { /* as shown: no control characters */
    char t[sizeof r[i].id];
    mv_clean(t, sizeof t, r[i].id);
    memcpy(r[i].id, t, sizeof t);
    mv_clean(t, sizeof r[i].scenario, r[i].scenario);
    memcpy(r[i].scenario, t, sizeof r[i].scenario);
    int li = (int)strlen(r[i].id), ls = r[i].have_status ? (int)strlen(r[i].scenario) : 1;
    if (li > wi) wi = li;
    if (ls > ws) ws = ls;
  }
  fprintf(f, "%-*s  %-*s  %-19s  %s\n", wi, "RUN ID", ws, "SCENARIO", "STARTED (UTC)", "STATE");
  for (int i = 0; i < rs->n; i++) {
    char when[32], state[96];
    if (!r[i].have_status)
      copy(state, sizeof state, "? (no status heard)");
    else if (r[i].run_state == 1)
      snprintf(state, sizeof state, "running, t %.1f of %.0f s", r[i].t, r[i].duration);
    else
      snprintf(state, sizeof state, "%s", run_state_name(r[i].run_state));
    fprintf(f, "%-*s  %-*s  %-19s  %s\n", wi, r[i].id, ws, r[i].have_status ? r[i].scenario : "?",
            mv_utc(r[i].have_status ? r[i].start_time : 0, when, sizeof when), state);
  }
  if (rs->overflow) fprintf(f, "(and %d more runs)\n", rs->overflow);
}

/* ---- value names ------------------------------------------------------------ */
static const char *ctrl_name(int sig, long v, char *buf, size_t n) {
  if (!canio_value_name(CANIO_MSG_CTRL_HEARTBEAT, sig, v, buf, n)) snprintf(buf, n, "%ld", v);
  return buf;
}

const char *mv_ctrl_mode(int mode, char *buf, size_t n) {
  return ctrl_name(CANIO_SIG_CTRL_HEARTBEAT_MODE, mode, buf, n);
}

const char *mv_ctrl_state(int state, char *buf, size_t n) {
  return ctrl_name(CANIO_SIG_CTRL_HEARTBEAT_STATE, state, buf, n);
}

/* Appends s to buf (sep before it unless buf is empty), cut to fit. */
static void join(char *buf, size_t n, const char *sep, const char *s) {
  size_t k = strlen(buf);
  if (k + 1 < n) snprintf(buf + k, n - k, "%s%s", k ? sep : "", s);
}

const char *mv_ctrl_faults(unsigned bits, const char *sep, char *buf, size_t n) {
  buf[0] = 0;
  for (int b = 0; b < 32; b++) {
    if (!(bits >> b & 1u)) continue;
    char nm[48];
    if (!canio_value_name(CANIO_MSG_CTRL_HEARTBEAT, CANIO_SIG_CTRL_HEARTBEAT_FAULTS, 1L << b, nm,
                          sizeof nm))
      snprintf(nm, sizeof nm, "bit %d", b);
    join(buf, n, sep, nm);
  }
  if (!buf[0]) copy(buf, n, "none");
  return buf;
}

const char *mv_fault_kinds(unsigned bits, const char *sep, char *buf, size_t n) {
  buf[0] = 0;
  for (int k = 0; k < 32; k++) {
    if (!(bits >> k & 1u)) continue;
    char nm[32];
    const char *name = bench_fault_name(k);
    if (!name) snprintf(nm, sizeof nm, "kind %d", k);
    join(buf, n, sep, name ? name : nm);
  }
  if (!buf[0]) copy(buf, n, "none");
  return buf;
}

/* ---- the screen: sections of items that fill the width ------------------------ */
typedef struct {
  mv_screen_t *scr;
  char *line; /* the line being filled, NULL when the screen is full */
  int col;    /* its length */
  int items;  /* items on it */
  int tight;  /* the next item follows a list's comma: one space before it, not two */
} flow_t;

static char *new_line(mv_screen_t *scr) {
  if (scr->n >= MV_MAX_LINES) return NULL;
  char *l = scr->line[scr->n++];
  l[0] = 0;
  return l;
}

/* A line of its own, cut to the width. */
__attribute__((format(printf, 2, 3))) static void text(mv_screen_t *scr, const char *fmt, ...) {
  char *l = new_line(scr);
  if (!l) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(l, MV_MAX_COLS + 1, fmt, ap);
  va_end(ap);
  utf8_cut(l, (size_t)scr->width);
}

static void sec(flow_t *f, mv_screen_t *scr, const char *label) {
  f->scr = scr;
  f->line = new_line(scr);
  f->items = f->tight = 0;
  f->col = MV_LABEL;
  if (f->line) snprintf(f->line, MV_MAX_COLS + 1, "%-*.*s", MV_LABEL, MV_LABEL - 1, label);
}

__attribute__((format(printf, 2, 3))) static void item(flow_t *f, const char *fmt, ...) {
  if (!f->line) return;
  char it[MV_MAX_COLS + 1];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(it, sizeof it, fmt, ap);
  va_end(ap);
  const int w = f->scr->width, room = w - MV_LABEL;
  utf8_cut(it, (size_t)room); /* an item wider than the room: cut */
  const int len = (int)strlen(it);
  const int gap = f->tight ? 1 : 2;
  f->tight = 0;
  if (f->items && f->col + gap + len > w) {
    if (!(f->line = new_line(f->scr))) return;
    snprintf(f->line, MV_MAX_COLS + 1, "%*s", MV_LABEL, "");
    f->col = MV_LABEL;
    f->items = 0;
  }
  snprintf(f->line + f->col, (size_t)(MV_MAX_COLS + 1 - f->col), "%*s%s", f->items ? gap : 0, "",
           it);
  f->col += (f->items ? gap : 0) + len;
  f->items++;
}

/* A list "a,b,c" as items "PREFIX a," "b," "c" that wrap as the others do. */
static void item_list(flow_t *f, const char *prefix, const char *list) {
  const char *p = list;
  int first = 1;
  while (*p) {
    size_t len = strcspn(p, ",");
    const int last = p[len] == 0;
    f->tight = !first;
    item(f, "%s%s%.*s%s", first ? prefix : "", first ? " " : "", (int)len, p, last ? "" : ",");
    p += len + !last;
    first = 0;
  }
  if (first) item(f, "%s none", prefix);
}

static const char *result_name(int r) {
  return r == 1 ? "pass" : r == 0 ? "FAIL" : "not eval";
}

/* A verdict's columns after its name: "pass  actual 200.3 m  in [190, 210]  at 640.0 s". */
static void verdict_rest(const mv_verdict_t *v, char *buf, size_t n) {
  char at[32];
  if (v->t < 0)
    copy(at, sizeof at, "never");
  else
    snprintf(at, sizeof at, "at %.1f s", v->t);
  snprintf(buf, n, "%-8s %10.4g %-5s in [%g, %g]  %s", result_name(v->result), v->actual, v->unit,
           v->lo, v->hi, at);
}

/* The run's time: its latest state's or status's, whichever is later (a
 * state sample may be lost, the final status is not). */
static double now_t(const mv_view_t *w) {
  if (!w->have_status) return w->st.t;
  return w->have_state && w->st.t > w->bs.t ? w->st.t : w->bs.t;
}

static void bench_section(const mv_view_t *w, mv_screen_t *scr) {
  flow_t f;
  const hugbench_BenchStatus *b = &w->bs;
  char when[32];
  sec(&f, scr, "bench");
  item(&f, "t %7.1f / %.0f s", now_t(w), b->duration);
  item(&f, "%s",
       b->run_state == 1   ? "running"
       : b->run_state == 3 ? "ENDED"
       : b->run_state == 4 ? "ABORTED"
                           : run_state_name(b->run_state));
  item(&f, "%s clock", w->clock);
  item(&f, "%s%s", strcmp(w->ifname, "in-process") ? "CAN " : "", w->ifname);
  item(&f, "step %.4g s", b->step);
  item(&f, "started %s UTC", mv_utc(b->start_time, when, sizeof when));
  item(&f, "cycles %llu (%llu incomplete)", (unsigned long long)b->cycles,
       (unsigned long long)b->cycles_late);
  if (b->dds_dropped) item(&f, "DDS dropped %llu", (unsigned long long)b->dds_dropped);
}

static void vehicle_sections(const mv_view_t *w, mv_screen_t *scr) {
  flow_t f;
  char a[64], s[64], ff[256];
  if (w->have_state) {
    const hugbench_VehicleState *v = &w->st;
    sec(&f, scr, "vehicle");
    item(&f, "depth %7.2f m", v->depth);
    if (v->altitude >= 0)
      item(&f, "altitude %6.2f m", v->altitude);
    else
      item(&f, "altitude -");
    item(&f, "speed %5.3f m/s", v->speed);
    item(&f, "pitch %6.1f deg", deg1(v->pitch));
    item(&f, "roll %6.1f deg", deg1(v->roll));
    item(&f, "heading %5.1f deg", heading_deg(v->yaw));
    item(&f, "path %6.1f deg", deg1(v->path_angle));
    item(&f, "alpha %5.2f deg", v->alpha * DEG);
    item(&f, "horizontal %5.3f m/s", v->horizontal_speed);
    item(&f, "vertical %+6.3f m/s", v->vertical_speed);
  }
  if (w->have_act) {
    const hugbench_Actuators *c = &w->ac;
    sec(&f, scr, "actuators");
    item(&f, "ballast %+6.1f cc (cmd %+6.1f)", c->ballast * 1e6, c->ballast_cmd * 1e6);
    item(&f, "shifter %+6.1f mm (cmd %+6.1f)", c->shifter * 1e3, c->shifter_cmd * 1e3);
    item(&f, "rudder %+5.1f deg (cmd %+5.1f)", c->rudder * DEG, c->rudder_cmd * DEG);
    item(&f, "thruster %5.0f rpm (cmd %5.0f)", c->rpm, c->rpm_cmd);
    item(&f, "battery %.2f V %.2f A %.1f Wh", c->battery_voltage, c->battery_current,
         c->battery_energy / 3600.0);
    if (c->leak) item(&f, "LEAK");
    if (c->watchdog) item(&f, "WATCHDOG");
    sec(&f, scr, "control");
    item(&f, "mode %s", mv_ctrl_mode(c->ctrl_mode, a, sizeof a));
    item(&f, "state %s", mv_ctrl_state(c->ctrl_state, s, sizeof s));
    item_list(&f, "faults", mv_ctrl_faults(c->ctrl_faults, ",", ff, sizeof ff));
  }
  if (w->have_sens) {
    const hugbench_Sensors *e = &w->se;
    sec(&f, scr, "sensors");
    item(&f, "depth %7.2f m", e->depth);
    item(&f, "heading %5.1f deg", heading_deg(e->imu_heading));
    item(&f, "pitch %6.1f deg", deg1(e->imu_pitch));
    item(&f, "water %.1f degC", e->water_temperature);
    if (e->dvl_valid)
      item(&f, "DVL lock, altitude %.1f m", e->dvl_altitude);
    else
      item(&f, "DVL no lock");
    item(&f, "GPS %s", e->gps_fix ? "fix" : "no fix");
  }
}

static void status_sections(const mv_view_t *w, mv_screen_t *scr) {
  flow_t f;
  const hugbench_BenchStatus *b = &w->bs;
  char k[256];
  sec(&f, scr, "faults");
  if (!w->faults[0] && !b->faults_active)
    item(&f, "none");
  else {
    item_list(&f, "active", w->faults[0] ? w->faults : "-");
    item_list(&f, "kinds", mv_fault_kinds(b->faults_active, ",", k, sizeof k));
  }
  sec(&f, scr, "CAN");
  item(&f, "tx %llu", (unsigned long long)b->can_tx);
  item(&f, "rx %llu", (unsigned long long)b->can_rx);
  item(&f, "rejected %llu", (unsigned long long)b->can_rx_rejected);
  item(&f, "tx errors %llu", (unsigned long long)b->can_tx_errors);
  if (b->can_controller == 1)
    item(&f, "virtual controller");
  else if (b->can_controller == 2) {
    item(&f, "%u bit/s", (unsigned)b->can_bitrate);
    item(&f, "%s", canio_ctl_state_name(b->can_state == 255 ? -1 : b->can_state));
    item(&f, "TEC %u REC %u", (unsigned)b->can_tx_error_counter, (unsigned)b->can_rx_error_counter);
    item(&f, "bus-off %u", (unsigned)b->can_bus_off);
    item(&f, "error-passive %u", (unsigned)b->can_error_passive);
    item(&f, "restarts %u", (unsigned)b->can_restarts);
  }
  if (b->latency_max > 0) {
    sec(&f, scr, "latency");
    item(&f, "p50 %.1f us", b->latency_p50 * 1e6);
    item(&f, "p99 %.1f us", b->latency_p99 * 1e6);
    item(&f, "max %.1f us", b->latency_max * 1e6);
    item(&f, "overruns %llu", (unsigned long long)b->overruns);
  }
  sec(&f, scr, "checks");
  item(&f, "%u checks", b->checks);
  item(&f, "%u pass", b->checks_passed);
  item(&f, "%u fail", b->checks_failed);
  item(&f, "%u pending", b->checks_pending);
}

static void verdict_rows(const mv_view_t *w, mv_screen_t *scr, int shown) {
  char rest[MV_MAX_COLS + 1];
  int namew = 0, restw = 0;
  for (int i = 0; i < w->nv; i++) {
    verdict_rest(&w->v[i], rest, sizeof rest);
    int ln = (int)strlen(w->v[i].id), lr = (int)strlen(rest);
    if (ln > namew) namew = ln;
    if (lr > restw) restw = lr;
  }
  /* the names get what the other columns leave (at least 12) */
  if (namew > scr->width - 4 - restw) namew = scr->width - 4 - restw;
  if (namew < 12) namew = 12;
  for (int i = 0; i < shown && i < w->nv; i++) {
    char name[sizeof w->v[i].id];
    copy(name, sizeof name, w->v[i].id);
    utf8_cut(name, (size_t)namew);
    verdict_rest(&w->v[i], rest, sizeof rest);
    text(scr, "  %-*s  %s", namew, name, rest);
  }
  if (shown < w->nv) {
    int fails = 0;
    for (int i = shown; i < w->nv; i++)
      fails += w->v[i].result != 1;
    text(scr, "  ... %d more checks (%d not passed): a taller terminal shows them", w->nv - shown,
         fails);
  }
}

void mv_layout(const mv_view_t *w, int cols, int rows, mv_screen_t *scr) {
  scr->width = cols < MV_MIN_COLS ? MV_MIN_COLS : cols > MV_MAX_COLS ? MV_MAX_COLS : cols;
  scr->n = 0;
  const int wide = scr->width >= 120;
  if (wide)
    text(scr, "hugbench monitor  run %s  %s: %s", w->run[0] ? w->run : "?", w->scenario, w->title);
  else {
    text(scr, "hugbench monitor  run %s", w->run[0] ? w->run : "?");
    text(scr, "%s: %s", w->scenario[0] ? w->scenario : "?", w->title);
  }
  if (w->n_runs > 1) {
    flow_t f;
    sec(&f, scr, "! runs");
    item(&f, "%d publish on this domain", w->n_runs);
    if (w->picked)
      item(&f, "the others are ignored (--run)");
    else {
      item(&f, "following the first heard");
      item(&f, "--run ID picks one, --list lists them");
    }
  }
  if (w->have_status) bench_section(w, scr);
  vehicle_sections(w, scr);
  if (w->have_status) status_sections(w, scr);
  int shown = w->nv;
  if (rows > 0) {
    const int room = rows - 1 - scr->n; /* one line left for the cursor */
    if (room < w->nv) shown = room > 1 ? room - 1 : 0;
    if (room < 1) shown = -1;
  }
  if (shown >= 0) verdict_rows(w, scr, shown);
  if (rows > 0 && scr->n > rows - 1) scr->n = rows - 1 > 0 ? rows - 1 : 1;
}

/* ---- the plain form -------------------------------------------------------- */
/* Appends " key=value" (the value quoted when it has a space, '=' or '"'). */
__attribute__((format(printf, 4, 5))) static void kv(char *buf, size_t n, const char *key,
                                                     const char *fmt, ...) {
  char v[256];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(v, sizeof v, fmt, ap);
  va_end(ap);
  size_t k = strlen(buf);
  if (k + 1 >= n) return;
  const int q = strpbrk(v, " =\"") != NULL;
  snprintf(buf + k, n - k, "%s%s=%s%s%s", k ? " " : "", key, q ? "\"" : "", v, q ? "\"" : "");
}

void mv_plain_header(const mv_view_t *w, char *buf, size_t n) {
  char when[32];
  snprintf(buf, n,
           "hugbench monitor: run %s: scenario %s \"%s\", %s clock, %s, started %s UTC, "
           "duration %.0f s",
           w->run, w->scenario, w->title, w->clock, w->ifname,
           mv_utc(w->bs.start_time, when, sizeof when), w->bs.duration);
}

void mv_plain_status(const mv_view_t *w, char *buf, size_t n) {
  char a[256];
  buf[0] = 0;
  kv(buf, n, "t", "%.1f", now_t(w));
  if (w->have_status) kv(buf, n, "run", "%s", run_state_name(w->bs.run_state));
  if (w->have_state) {
    kv(buf, n, "depth", "%.2f", w->st.depth);
    kv(buf, n, "pitch", "%.1f", deg1(w->st.pitch));
    kv(buf, n, "heading", "%.1f", heading_deg(w->st.yaw));
    kv(buf, n, "speed", "%.3f", w->st.speed);
  }
  if (w->have_act) {
    kv(buf, n, "ballast", "%.1f", w->ac.ballast * 1e6);
    kv(buf, n, "state", "%s", mv_ctrl_state(w->ac.ctrl_state, a, sizeof a));
    kv(buf, n, "ctl_faults", "%s", mv_ctrl_faults(w->ac.ctrl_faults, ",", a, sizeof a));
  }
  if (w->have_status) {
    kv(buf, n, "faults", "%s", w->faults[0] ? w->faults : "none");
    kv(buf, n, "pass", "%u", w->bs.checks_passed);
    kv(buf, n, "fail", "%u", w->bs.checks_failed);
    kv(buf, n, "pending", "%u", w->bs.checks_pending);
  }
}

void mv_plain_verdict(const mv_verdict_t *v, char *buf, size_t n) {
  char at[32];
  if (v->t < 0)
    copy(at, sizeof at, "never decided");
  else
    snprintf(at, sizeof at, "at %.1f s", v->t);
  snprintf(buf, n, "check %s %s actual %.4g%s%s, band [%g, %g], %s", v->id, result_name(v->result),
           v->actual, v->unit[0] ? " " : "", v->unit, v->lo, v->hi, at);
}
