/* One self-contained HTML file: inline CSS, inline SVG plots, no scripts.
 * The output is well-formed XML too (checked with xmllint in the tests).
 *
 * A run's section reads from the top down as a test engineer asks: the
 * verdict and the checks that failed (band, actual value, first violation),
 * how long it ran, the record's files, every check, the decoded timeline,
 * the plots of what was checked, the sensors under a fault against the
 * truth, the trajectory, the other signals, and the environment and the
 * scenario file. */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hug/can_io.h"
#include "signals.h"
#include "svg.h"
#include "xml.h"

#define TXT_MAX 1024      /* bytes of one table cell from a file */
#define MAX_TIMELINE 1000 /* rows of the events table */

/* Below this speed through the water (m/s) the path angle is not drawn: the
 * direction of a vehicle nearly at rest means nothing, and it swings
 * through +-90 deg (at the surface, at the turn). */
#define PATH_ANGLE_MIN_SPEED 0.05

/* ---- the plots ---- */

typedef struct {
  int sig; /* the column, SIG_*; SIG_NONE: no line */
  const char *label;
  int dashed; /* the command: dashed red; else solid blue */
} line_def_t;

typedef struct {
  const char *title; /* in the unit of the first line's column */
  line_def_t s[2];
  int invert;
  const char *note;
} plot_def_t;

#define NO_LINE                                                                                    \
  { SIG_NONE, NULL, 0 }
static const plot_def_t PLOTS[] = {
    {"Depth", {{SIG_depth_m, "depth", 0}, NO_LINE}, 1, NULL},
    {"Pitch", {{SIG_pitch_deg, "pitch", 0}, NO_LINE}, 0, NULL},
    {"Roll", {{SIG_roll_deg, "roll", 0}, NO_LINE}, 0, NULL},
    {"Heading", {{SIG_yaw_deg, "heading (yaw)", 0}, NO_LINE}, 0, NULL},
    {"Path angle",
     {{SIG_path_angle_deg, "path angle", 0}, NO_LINE},
     0,
     "Not drawn where the speed through the water is below 0.05 m/s: the path angle of a "
     "vehicle nearly at rest means nothing."},
    {"Speed", {{SIG_speed_m_s, "speed", 0}, NO_LINE}, 0, NULL},
    {"Ballast", {{SIG_cmd_ballast_cc, "command", 1}, {SIG_ballast_cc, "feedback", 0}}, 0, NULL},
    {"Shifter", {{SIG_cmd_shifter_mm, "command", 1}, {SIG_shifter_mm, "feedback", 0}}, 0, NULL},
    {"Rudder", {{SIG_cmd_rudder_deg, "command", 1}, {SIG_rudder_deg, "feedback", 0}}, 0, NULL},
    {"Thruster", {{SIG_cmd_rpm, "command", 1}, {SIG_rpm, "feedback", 0}}, 0, NULL},
    /* runs with a bench power supply only (the columns are NaN otherwise) */
    {"Board supply", {{SIG_psu_v, "voltage", 0}, NO_LINE}, 0, NULL},
    {"Board supply current", {{SIG_psu_a, "current", 0}, NO_LINE}, 0, NULL},
};
#define N_PLOTS (sizeof PLOTS / sizeof PLOTS[0])

/* A sensor as sent against the truth it measures (in the truth's unit),
 * drawn when a fault whose name contains `fault` was active in the run. */
static const struct {
  const char *fault, *title;
  int sensor, truth; /* SIG_* */
} SENSORS[] = {
    {"depth", "Depth sensor against truth", SIG_depth_sensor_m, SIG_depth_m},
    {"dvl", "DVL forward velocity against truth", SIG_dvl_vx_m_s, SIG_u_m_s},
    {"dvl", "DVL altitude against truth", SIG_dvl_altitude_m, SIG_altitude_m},
    {"imu_gyro", "IMU roll rate against truth", SIG_imu_p_deg_s, SIG_p_deg_s},
    {"imu_gyro", "IMU pitch rate against truth", SIG_imu_q_deg_s, SIG_q_deg_s},
    {"imu_gyro", "IMU yaw rate against truth", SIG_imu_r_deg_s, SIG_r_deg_s},
    {"imu", "IMU pitch against truth", SIG_imu_pitch_deg, SIG_pitch_deg},
    {"imu", "IMU heading against truth", SIG_imu_heading_deg, SIG_yaw_deg},
};
#define N_SENSORS (sizeof SENSORS / sizeof SENSORS[0])

/* The name of column SIG_x, and the unit of column sig (SIG_*). */
#define COL(x) rpt_signal_name(SIG_##x)
#define UNIT(sig) rpt_signal_unit(rpt_signal_name(sig))

#define BLUE "#1f5fa8"
#define RED "#c0392b"
#define ORANGE "#d35400"

static void add_series(rpt_plot_t *p, const rpt_run_t *r, const char *col, const char *label,
                       const char *color, int dashed) {
  rpt_series_t *s = &p->s[p->ns];
  *s = (rpt_series_t){
      rpt_column(r, col), rpt_column(r, COL(t_s)), -1, 0.0, NULL, label, color, dashed};
  p->cols[p->ns++] = col;
}

static rpt_plot_t time_plot(const char *title, const char *unit, int invert, const char *note) {
  rpt_plot_t p;
  memset(&p, 0, sizeof p);
  p.title = title, p.unit = unit, p.xlabel = "t (s)", p.note = note;
  p.invert = invert, p.time_axis = 1;
  return p;
}

static rpt_plot_t std_plot(const rpt_run_t *r, const plot_def_t *d) {
  rpt_plot_t p = time_plot(d->title, UNIT(d->s[0].sig), d->invert, d->note);
  for (size_t i = 0; i < 2 && d->s[i].sig != SIG_NONE; i++)
    add_series(&p, r, rpt_signal_name(d->s[i].sig), d->s[i].label, d->s[i].dashed ? RED : BLUE,
               d->s[i].dashed);
  if (d->s[0].sig == SIG_path_angle_deg) {
    p.s[0].im = rpt_column(r, COL(speed_m_s));
    p.s[0].mask_min = PATH_ANGLE_MIN_SPEED;
  }
  return p;
}

static int plot_has_checks(const rpt_run_t *r, const rpt_plot_t *p) {
  for (size_t k = 0; k < r->n_checks; k++)
    if (rpt_plot_has_check(&r->checks[k], p)) return 1;
  return 0;
}

/* Distance along the track over the ground, m: the sum of the horizontal
 * steps (north, east); NULL when the run has no position. */
static double *track_distance(const rpt_run_t *r) {
  int in = rpt_column(r, COL(north_m)), ie = rpt_column(r, COL(east_m));
  if (in < 0 || ie < 0 || r->n_rows == 0) return NULL;
  double *d = malloc(r->n_rows * sizeof *d), sum = 0, pn = NAN, pe = NAN;
  if (!d) return NULL;
  for (size_t i = 0; i < r->n_rows; i++) {
    double n = r->data[i * r->n_cols + (size_t)in], e = r->data[i * r->n_cols + (size_t)ie];
    if (isfinite(n) && isfinite(e)) {
      if (isfinite(pn)) sum += hypot(n - pn, e - pe);
      pn = n, pe = e;
      d[i] = sum;
    } else {
      d[i] = NAN;
    }
  }
  return d;
}

/* For a plot of the controller's mode or state: the values it took, by
 * name ("values: 1 descend, 3 ascend, 7 done"); NULL for other columns. */
static const char *code_names(const rpt_run_t *r, const char *col, char *buf, size_t n) {
  int sig = !strcmp(col, COL(ctrl_state))  ? CANIO_SIG_CTRL_HEARTBEAT_STATE
            : !strcmp(col, COL(ctrl_mode)) ? CANIO_SIG_CTRL_HEARTBEAT_MODE
                                           : -1;
  int ic = rpt_column(r, col);
  if (sig < 0 || ic < 0) return NULL;
  long seen[16];
  size_t ns = 0, k = (size_t)snprintf(buf, n, "Values:");
  for (size_t i = 0; i < r->n_rows && ns < 16; i++) {
    double v = r->data[i * r->n_cols + (size_t)ic];
    if (!isfinite(v)) continue;
    size_t j = 0;
    while (j < ns && seen[j] != (long)v)
      j++;
    if (j == ns) seen[ns++] = (long)v;
  }
  for (size_t j = 0; j < ns && k < n; j++) {
    char name[48];
    const char *nm = canio_value_name(CANIO_MSG_CTRL_HEARTBEAT, sig, seen[j], name, sizeof name);
    k += (size_t)snprintf(buf + k, n - k, "%s %ld %s", j ? "," : "", seen[j], nm ? nm : "?");
  }
  return ns ? buf : NULL;
}

static void write_plots(FILE *f, const rpt_run_t *r) {
  rpt_plot_t std[N_PLOTS];
  int done[N_PLOTS];
  int plotted = 0;
  for (size_t i = 0; i < N_PLOTS; i++)
    std[i] = std_plot(r, &PLOTS[i]), done[i] = 0;

  fputs("<h3>Checked signals</h3>\n", f);
  int checked = 0;
  for (size_t i = 0; i < N_PLOTS; i++)
    if (plot_has_checks(r, &std[i])) {
      done[i] = 1;
      checked += rpt_plot_write(f, r, &std[i]);
    }
  /* a checked signal that no standard plot shows gets one of its own */
  for (size_t k = 0; k < r->n_checks; k++) {
    const rpt_check_t *ck = &r->checks[k];
    int seen = !ck->signal[0] || rpt_column(r, ck->signal) < 0;
    for (size_t i = 0; i < N_PLOTS && !seen; i++)
      seen = rpt_plot_has_check(ck, &std[i]);
    for (size_t j = 0; j < k && !seen; j++)
      seen = !strcmp(r->checks[j].signal, ck->signal);
    if (seen) continue;
    char note[512];
    rpt_plot_t p = time_plot(ck->signal, rpt_signal_unit(ck->signal), 0,
                             code_names(r, ck->signal, note, sizeof note));
    add_series(&p, r, ck->signal, ck->signal, BLUE, 0);
    checked += rpt_plot_write(f, r, &p);
  }
  if (!checked)
    fputs("<p class=\"muted\">No check is on a telemetry signal of this record.</p>\n", f);
  plotted += checked;

  int sensors = 0;
  for (size_t i = 0; i < N_SENSORS; i++) {
    int under = 0;
    for (size_t k = 0; k < r->n_faults && !under; k++) {
      const char *name = r->faults[k].name, *hit = strstr(name, SENSORS[i].fault);
      /* "imu" means the IMU's attitude; its gyro faults have their own rows */
      under = hit && !(strcmp(SENSORS[i].fault, "imu") == 0 && strstr(name, "imu_gyro"));
    }
    if (!under) continue;
    if (!sensors++) fputs("<h3>Sensors under a fault, against the truth</h3>\n", f);
    rpt_plot_t p = time_plot(SENSORS[i].title, UNIT(SENSORS[i].truth), 0,
                             "The sensor as the bench sent it to the board, against the "
                             "plant's truth; shaded: the fault windows.");
    add_series(&p, r, rpt_signal_name(SENSORS[i].truth), "truth", BLUE, 0);
    add_series(&p, r, rpt_signal_name(SENSORS[i].sensor), "sensor as sent", ORANGE, 1);
    plotted += rpt_plot_write(f, r, &p);
  }

  double *dist = track_distance(r);
  rpt_plot_t tr;
  memset(&tr, 0, sizeof tr);
  tr.title = "Trajectory: depth against distance over the ground", tr.unit = "m";
  tr.xlabel = "distance along the track (m)", tr.invert = 1;
  add_series(&tr, r, COL(depth_m), "depth", BLUE, 0);
  tr.s[0].dx = dist;
  tr.s[0].ic = dist ? tr.s[0].ic : -1;
  rpt_plot_t ne;
  memset(&ne, 0, sizeof ne);
  ne.title = "Trajectory: north against east", ne.unit = "m", ne.xlabel = "east (m)";
  add_series(&ne, r, COL(north_m), "track", BLUE, 0);
  ne.s[0].ix = rpt_column(r, COL(east_m));
  if (ne.s[0].ix < 0) ne.s[0].ic = -1;
  if (tr.s[0].ic >= 0 || ne.s[0].ic >= 0) {
    fputs("<h3>Trajectory</h3>\n", f);
    plotted += rpt_plot_write(f, r, &tr);
    plotted += rpt_plot_write(f, r, &ne);
  }
  free(dist);

  fputs("<h3>Other signals</h3>\n", f);
  int other = 0;
  for (size_t i = 0; i < N_PLOTS; i++)
    if (!done[i]) other += rpt_plot_write(f, r, &std[i]);
  plotted += other;
  if (!plotted) fputs("<p class=\"muted\">No telemetry to plot.</p>\n", f);
  fputs("<p class=\"muted\">Shaded red: fault windows, named. Dashed boxes: check bands, each "
        "labelled with its check, band and verdict (red: failed); dotted lines: when a check "
        "decided; a red circle: a check's first sample out of its band.</p>\n",
        f);
}

/* ---- HTML ---- */

const char rpt_html_css[] =
    "body{font-family:system-ui,sans-serif;margin:1.5em;color:#222;max-width:84em}"
    "h1{font-size:1.6em}h2{margin:.2em 0}h3{margin-top:1.4em}"
    "section.run{border-top:2px solid #888;margin-top:2em;padding-top:.6em}"
    "table{border-collapse:collapse;margin:.5em 0}"
    "td,th{border:1px solid #bbb;padding:.2em .5em;text-align:left;vertical-align:top;"
    "font-size:.9em;overflow-wrap:anywhere}"
    "th{background:#eee;white-space:nowrap}"
    "td.num,.num{white-space:nowrap;font-variant-numeric:tabular-nums}"
    "td.num{text-align:right}td.id,td.nowrap{white-space:nowrap}"
    "pre{background:#f6f6f6;padding:.6em;white-space:pre-wrap;font-size:.85em}"
    ".pass{background:#d5f5e3}.fail{background:#fadbd8}.error,.not_evaluated{background:#fdebd0}"
    ".nochecks{background:#e5e7e9}"
    ".badge{padding:.1em .5em;border-radius:.3em;font-size:.8em;white-space:nowrap}"
    "header.run-head{background:#fafafa;border:1px solid #ddd;padding:.6em .9em;margin:.4em 0}"
    "header.run-head p{margin:.35em 0}.verdict-line{font-size:1.1em;font-weight:bold}"
    "figure.plot{margin:.6em 0}figure.plot figcaption{font-size:.85em}"
    "svg.plot{display:block;border:1px solid #ddd;width:100%;max-width:1000px;height:auto}"
    "details{margin:.5em 0}summary{cursor:pointer;font-weight:bold}"
    ".fault-row{background:#fdedec}.muted{color:#777}";

static const char *vclass(rpt_verdict_t v) {
  return rpt_verdict_name(v);
}

static int no_checks(const rpt_run_t *r) {
  return !r->not_run && !r->aborted && r->has_verdicts && r->n_checks == 0 &&
         rpt_run_outcome(r) == RPT_PASS;
}

static const char *outcome_label(const rpt_run_t *r) {
  rpt_verdict_t o = rpt_run_outcome(r);
  if (no_checks(r)) return "NO CHECKS";
  if (o == RPT_PASS) return r->expected_to_fail ? "PASS (failed as expected)" : "PASS";
  if (o == RPT_FAIL) return r->expected_to_fail ? "FAIL (expected to fail, passed)" : "FAIL";
  return r->not_run ? "NOT RUN" : r->aborted ? "ERROR (aborted)" : "ERROR";
}

static const char *outcome_class(const rpt_run_t *r) {
  return no_checks(r) ? "nochecks" : vclass(rpt_run_outcome(r));
}

static void td(FILE *f, const char *s, size_t max) {
  fputs("<td>", f);
  rpt_xml_put(f, s, max, 0);
  fputs("</td>", f);
}

static void td_class(FILE *f, const char *cls, const char *s, size_t max) {
  fprintf(f, "<td class=\"%s\">", cls);
  rpt_xml_put(f, s, max, 0);
  fputs("</td>", f);
}

static void write_strv(FILE *f, char *const *v, size_t n) {
  for (size_t i = 0; i < n; i++) {
    if (i) fputs(", ", f);
    rpt_xml_put(f, v[i], 128, 0);
  }
}

static void write_reqs(FILE *f, const rpt_run_t *r) {
  write_strv(f, r->requirements, r->n_requirements);
}

/* A number cell that never wraps ("" when absent). */
static void td_num(FILE *f, int has, int decimals, double v) {
  fputs("<td class=\"num\">", f);
  if (has) fprintf(f, "%.*f", decimals, v);
  fputs("</td>", f);
}

static void td_pair(FILE *f, int has, const double p[2]) {
  fputs("<td class=\"num\">", f);
  if (has) fprintf(f, "[%g, %g]", p[0], p[1]);
  fputs("</td>", f);
}

/* ---- the timeline ---- */

typedef enum { TL_EVENT, TL_FAULT, TL_CTRL_FAULTS } tl_kind_t;

typedef struct {
  double t;
  tl_kind_t kind;
  size_t i;   /* event or fault index; telemetry row */
  long value; /* TL_CTRL_FAULTS: the bits */
} tl_t;

static int tl_cmp(const void *a, const void *b) {
  const tl_t *x = a, *y = b;
  if (x->t < y->t) return -1;
  if (x->t > y->t) return 1;
  if (x->kind != y->kind) return x->kind < y->kind ? -1 : 1;
  return x->i < y->i ? -1 : x->i > y->i;
}

/* An event the fault rows already say (one row per fault, with its start
 * and end): fault_on, fault_off, and the timeline's fault actions. */
static int fault_event(const rpt_run_t *r, const rpt_event_t *e) {
  if (!r->n_faults) return 0;
  if (!strcmp(e->event, "fault_on") || !strcmp(e->event, "fault_off")) return 1;
  return !strcmp(e->event, "timeline") && (e->b == 0 || e->b == 1); /* scn_action_t */
}

/* The parameters the timeline gave a fault ("north=0 east=0.2"): what its
 * timeline event's text has after the fault's name; NULL if none. */
static const char *fault_params(const rpt_run_t *r, const rpt_fault_t *ft) {
  for (size_t i = 0; i < r->n_events; i++) {
    const rpt_event_t *e = &r->events[i];
    if (strcmp(e->event, "timeline") || !e->text || !e->label || strcmp(e->label, ft->name) ||
        fabs(e->t_s - ft->start_s) > 1e-3)
      continue;
    const char *p = strstr(e->text, ft->name);
    if (p && p[strlen(ft->name)] == ' ' && p[strlen(ft->name) + 1]) return p + strlen(ft->name) + 1;
  }
  return NULL;
}

/* The controller's fault bits by name ("leak + max depth"). */
static void put_ctrl_faults(FILE *f, long v) {
  char buf[64];
  if (v == 0) {
    fputs("the controller reports no fault", f);
    return;
  }
  fputs("the controller reports: ", f);
  int n = 0;
  for (int b = 0; b < 31; b++) {
    if (!(v & (1L << b))) continue;
    const char *name = canio_value_name(CANIO_MSG_CTRL_HEARTBEAT, CANIO_SIG_CTRL_HEARTBEAT_FAULTS,
                                        1L << b, buf, sizeof buf);
    if (n++) fputs(" + ", f);
    if (name)
      rpt_xml_put(f, name, 64, 0);
    else
      fprintf(f, "bit %d", b);
  }
}

static void write_timeline(FILE *f, const rpt_run_t *r) {
  int ic = rpt_column(r, COL(ctrl_faults)), it = rpt_column(r, COL(t_s));
  size_t n = r->n_events + r->n_faults + 1;
  fputs("<h3>Timeline</h3>\n", f);
  long last = 0;
  if (ic >= 0)
    for (size_t i = 0; i < r->n_rows; i++) {
      double v = r->data[i * r->n_cols + (size_t)ic];
      if (isfinite(v) && (long)v != last) n++, last = (long)v;
    }
  tl_t *tl = malloc(n * sizeof *tl);
  if (!tl) {
    fputs("<p>(out of memory)</p>\n", f);
    return;
  }
  size_t k = 0;
  for (size_t i = 0; i < r->n_events; i++)
    if (!fault_event(r, &r->events[i])) tl[k++] = (tl_t){r->events[i].t_s, TL_EVENT, i, 0};
  for (size_t i = 0; i < r->n_faults; i++)
    tl[k++] = (tl_t){r->faults[i].start_s, TL_FAULT, i, 0};
  last = 0;
  if (ic >= 0)
    for (size_t i = 0; i < r->n_rows && k < n; i++) {
      double v = r->data[i * r->n_cols + (size_t)ic];
      if (isfinite(v) && (long)v != last) {
        last = (long)v;
        tl[k++] = (tl_t){rpt_tval(r, it, i), TL_CTRL_FAULTS, i, last};
      }
    }
  if (k == 0) {
    fputs("<p class=\"muted\">No events.</p>\n", f);
    free(tl);
    return;
  }
  qsort(tl, k, sizeof *tl, tl_cmp);
  fputs("<table class=\"timeline\"><tr><th>t (s)</th><th>event</th><th>what happened</th></tr>\n",
        f);
  for (size_t j = 0; j < k && j < MAX_TIMELINE; j++) {
    if (tl[j].kind == TL_FAULT) {
      const rpt_fault_t *ft = &r->faults[tl[j].i];
      fprintf(f, "<tr class=\"fault-row\"><td class=\"num\">%.3f</td><td>fault</td><td>", tl[j].t);
      rpt_xml_put(f, ft->name, TXT_MAX, 0);
      const char *params = fault_params(r, ft);
      if (params) {
        fputs(" (", f);
        rpt_xml_put(f, params, TXT_MAX, 0);
        fputs(")", f);
      }
      if (isnan(ft->end_s))
        fprintf(f, ": from <span class=\"num\">%.3f s</span> to the end of the run</td></tr>\n",
                ft->start_s);
      else
        fprintf(f,
                ": from <span class=\"num\">%.3f s</span> to <span class=\"num\">%.3f s</span> "
                "(<span class=\"num\">%.1f s</span>)</td></tr>\n",
                ft->start_s, ft->end_s, ft->end_s - ft->start_s);
      continue;
    }
    if (tl[j].kind == TL_CTRL_FAULTS) {
      fprintf(f, "<tr><td class=\"num\">%.3f</td><td>controller_faults</td><td>", tl[j].t);
      put_ctrl_faults(f, tl[j].value);
      fputs("</td></tr>\n", f);
      continue;
    }
    const rpt_event_t *e = &r->events[tl[j].i];
    fprintf(f, "<tr><td class=\"num\">%.3f</td>", e->t_s);
    td(f, e->event, 128);
    fputs("<td>", f);
    if (e->text) {
      rpt_xml_put(f, e->text, TXT_MAX, 0);
    } else if (!strcmp(e->event, "check") && e->label) { /* a verdict as it fell */
      rpt_xml_put(f, e->label, TXT_MAX, 0);
      fprintf(f, ": %s", e->b == 1 ? "pass" : e->b == 0 ? "FAIL" : "not evaluated");
    } else { /* a record from before events.csv had its text column */
      if (e->label) {
        rpt_xml_put(f, e->label, TXT_MAX, 0);
        fputs(" ", f);
      }
      fprintf(f, "<span class=\"muted\">(values %ld, %ld: a record without decoded text)</span>",
              e->a, e->b);
    }
    fputs("</td></tr>\n", f);
  }
  fputs("</table>\n", f);
  if (k > MAX_TIMELINE)
    fprintf(f, "<p class=\"muted\">%zu more rows not shown.</p>\n", k - MAX_TIMELINE);
  free(tl);
}

/* ---- checks ---- */

static const char *check_verdict_label(const rpt_run_t *r, const rpt_check_t *k) {
  if (k->verdict == RPT_FAIL) return r->expected_to_fail ? "fail (expected)" : "FAIL";
  return k->verdict == RPT_PASS ? "pass" : rpt_verdict_name(k->verdict);
}

/* A failed check of a run expected to fail counts as a pass: green. */
static const char *check_verdict_class(const rpt_run_t *r, const rpt_check_t *k) {
  return k->verdict == RPT_FAIL && r->expected_to_fail ? "pass" : vclass(k->verdict);
}

static void write_checks(FILE *f, const rpt_run_t *r) {
  fputs("<h3>Checks</h3>\n", f);
  if (r->n_checks == 0) {
    fputs("<p class=\"muted\">No checks (no verdicts.json, or it lists none).</p>\n", f);
    return;
  }
  fputs("<table class=\"checks\"><tr><th>id</th><th>description</th><th>requirements</th>"
        "<th>signal</th><th>expected</th><th>actual</th><th>t (s)</th>"
        "<th>first out of the band (s)</th><th>window (s)</th><th>verdict</th></tr>\n",
        f);
  for (size_t i = 0; i < r->n_checks; i++) {
    const rpt_check_t *k = &r->checks[i];
    fputs("<tr>", f);
    td_class(f, "id", k->id, 256);
    td(f, k->description, TXT_MAX);
    fputs("<td class=\"nowrap\">", f);
    write_strv(f, k->requirements, k->n_requirements);
    fputs("</td>", f);
    td_class(f, "nowrap", k->signal, 128);
    td_class(f, "nowrap", k->expected, TXT_MAX);
    td_class(f, "num", k->actual, TXT_MAX);
    td_num(f, k->has_t, 3, k->t_s);
    fputs("<td class=\"num\">", f);
    if (k->has_first) fprintf(f, "%.3f (%g)", k->first_t_s, k->first_value);
    fputs("</td>", f);
    td_pair(f, k->has_window, k->window);
    fprintf(f, "<td class=\"%s nowrap\">%s</td></tr>\n", check_verdict_class(r, k),
            check_verdict_label(r, k));
  }
  fputs("</table>\n", f);
}

/* ---- the head of a run: verdict and failures first ---- */

static void write_head(FILE *f, const rpt_run_t *r, size_t idx) {
  size_t bad = 0;
  for (size_t i = 0; i < r->n_checks; i++)
    bad += r->checks[i].verdict != RPT_PASS;
  fprintf(f, "<section class=\"run\" id=\"run-%zu\">\n<header class=\"run-head\">\n<h2>", idx + 1);
  rpt_xml_put(f, rpt_run_name(r), 256, 0);
  if (r->scenario_title[0]) {
    fputs(" \xE2\x80\x94 ", f);
    rpt_xml_put(f, r->scenario_title, 256, 0);
  }
  fprintf(f, " <span class=\"badge %s\">%s</span></h2>\n", outcome_class(r), outcome_label(r));
  fputs("<p class=\"verdict-line\">", f);
  if (r->not_run) {
    fputs("NOT RUN: ", f);
    rpt_xml_put(f, r->not_run, TXT_MAX, 0);
  } else if (no_checks(r)) {
    fputs("NO CHECKS: this run has no checks, so nothing was verified (it is not a pass).", f);
  } else {
    if (bad)
      fprintf(f, "%s: %zu of %zu check%s did not pass", outcome_label(r), bad, r->n_checks,
              r->n_checks == 1 ? "" : "s");
    else
      fprintf(f, "%s: %s %zu check%s passed", outcome_label(r), r->n_checks == 1 ? "the" : "all",
              r->n_checks, r->n_checks == 1 ? "" : "s");
    if (r->expected_to_fail) fputs(" (the scenario is expected to fail)", f);
    fputs(".", f);
  }
  fputs("</p>\n", f);
  if (r->end_reason && r->end_reason[0]) {
    fprintf(f, "<p class=\"fail\"><b>%s:</b> ", rpt_end_label(r));
    rpt_xml_put(f, r->end_reason, TXT_MAX, 0);
    fputs("</p>\n", f);
  }
  if (r->aborted && !r->not_run)
    fputs("<p class=\"error\"><b>The record is incomplete</b> (see the notes in the run "
          "summary).</p>\n",
          f);
  if (bad) {
    fputs("<table class=\"failed\"><tr><th>check not passed</th><th>band</th><th>actual</th>"
          "<th>first violation (s)</th><th>decided at (s)</th><th>what it checks</th></tr>\n",
          f);
    for (size_t i = 0; i < r->n_checks; i++) {
      const rpt_check_t *k = &r->checks[i];
      if (k->verdict == RPT_PASS) continue;
      fprintf(f, "<tr class=\"%s\">", check_verdict_class(r, k));
      td_class(f, "id", k->id, 256);
      fputs("<td class=\"num\">", f);
      if (k->has_band)
        fprintf(f, "[%g, %g]", k->band[0], k->band[1]);
      else
        rpt_xml_put(f, k->expected, TXT_MAX, 0);
      fputs("</td>", f);
      td_class(f, "num", k->actual[0] ? k->actual : "(none)", TXT_MAX);
      fputs("<td class=\"num first-violation\">", f);
      if (k->has_first)
        fprintf(f, "%.3f (value %g)", k->first_t_s, k->first_value);
      else
        fputs("\xE2\x80\x94", f);
      fputs("</td>", f);
      td_num(f, k->has_t, 3, k->t_s);
      td(f, k->description[0] ? k->description : k->expected, TXT_MAX);
      fputs("</tr>\n", f);
    }
    fputs("</table>\n", f);
  }
  fputs("<p><b>Duration:</b> ", f);
  double sim = rpt_duration(r);
  fprintf(f, "<span class=\"num\">%.1f s</span> simulated", sim);
  if (r->wall_s > 0) {
    fprintf(f, " in <span class=\"num\">%.2f s</span> of wall-clock time", r->wall_s);
    if (r->speed_factor > 0)
      fprintf(f, " (<span class=\"num\">%.*fx</span> real time)", r->speed_factor < 10.0 ? 1 : 0,
              r->speed_factor);
  } else {
    fputs(" <span class=\"muted\">(wall-clock time not recorded)</span>", f);
  }
  fputs("</p>\n<p><b>Requirements:</b> ", f);
  if (r->n_requirements)
    write_reqs(f, r);
  else
    fputs("<span class=\"muted\">none listed</span>", f);
  fputs("</p>\n</header>\n", f);
}

/* ---- links, environment, the scenario ---- */

/* A path as a URL path: unreserved bytes as they are, the rest %XX. */
static void put_href(FILE *f, const char *s) {
  for (const unsigned char *p = (const unsigned char *)s; *p; p++)
    if ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') ||
        strchr("/._-~", *p))
      fputc(*p, f);
    else
      fprintf(f, "%%%02X", *p);
}

/* The number of leading components of a and b (absolute, canonical) that
 * are the same; *a_rest: how many components of a follow them. */
static size_t common_components(const char *a, const char *b, size_t *a_rest, const char **b_tail) {
  size_t same = 0;
  const char *p = a, *q = b;
  for (;;) {
    while (*p == '/')
      p++;
    while (*q == '/')
      q++;
    size_t lp = strcspn(p, "/"), lq = strcspn(q, "/");
    if (!lp || lp != lq || strncmp(p, q, lp)) break;
    p += lp, q += lq, same++;
  }
  *a_rest = 0;
  for (; *p; p++)
    if (*p != '/' && (p[1] == '/' || !p[1])) (*a_rest)++;
  *b_tail = q;
  return same;
}

/* dir relative to the folder of html_path (both made absolute); dir as it
 * is when either cannot be resolved.  Returns a malloc'd string or NULL. */
static char *rel_dir(const char *html_path, const char *dir) {
  char folder[PATH_MAX], base[PATH_MAX], target[PATH_MAX];
  const char *slash = html_path ? strrchr(html_path, '/') : NULL;
  if (!html_path || strlen(html_path) >= sizeof folder) return strdup(dir);
  if (!slash)
    strcpy(folder, ".");
  else {
    size_t k = slash == html_path ? 1 : (size_t)(slash - html_path);
    memcpy(folder, html_path, k);
    folder[k] = '\0';
  }
  if (!realpath(folder, base) || !realpath(dir, target)) return strdup(dir);
  size_t ups;
  const char *tail;
  common_components(base, target, &ups, &tail);
  while (*tail == '/')
    tail++;
  char *out = malloc(ups * 3 + strlen(tail) + 2);
  if (!out) return NULL;
  out[0] = '\0';
  for (size_t k = 0; k < ups; k++)
    strcat(out, "../");
  strcat(out, tail);
  size_t m = strlen(out);
  while (m > 0 && out[m - 1] == '/')
    out[--m] = '\0';
  if (!out[0]) strcpy(out, ".");
  return out;
}

static void write_links(FILE *f, const rpt_run_t *r, const char *html_path) {
  static const char *const files[] = {"telemetry.csv", "trace.log",     "events.csv",
                                      "run.json",      "verdicts.json", "scenario.yaml"};
  int have[] = {r->has_telemetry, r->has_trace,    r->has_events,
                r->has_run_json,  r->has_verdicts, r->scenario_yaml != NULL};
  if (!r->dir || !r->dir[0]) return;
  char *rel = rel_dir(html_path, r->dir);
  if (!rel) return;
  fputs("<p class=\"links\"><b>Record:</b> ", f);
  int n = 0;
  for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
    if (!have[i]) continue;
    if (n++) fputs(" \xC2\xB7 ", f);
    fputs("<a href=\"", f);
    put_href(f, rel);
    fprintf(f, "/%s\">%s</a>", files[i], files[i]);
  }
  if (!n) fputs("<span class=\"muted\">no record files</span>", f);
  fputs(" <span class=\"muted\">(in ", f);
  rpt_xml_put(f, r->dir, TXT_MAX, 0);
  fputs(")</span></p>\n", f);
  free(rel);
}

static void env_row(FILE *f, const char *name, const char *value) {
  if (!value || !value[0]) return;
  fprintf(f, "<tr><th>%s</th>", name);
  td(f, value, TXT_MAX);
  fputs("</tr>\n", f);
}

static void write_environment(FILE *f, const rpt_run_t *r) {
  fputs("<h3>Environment</h3>\n", f);
  if (!r->has_run_json) {
    fputs("<p class=\"muted\">Not recorded (no run.json).</p>\n", f);
    return;
  }
  char buf[256];
  fputs("<table class=\"env\">\n", f);
  snprintf(buf, sizeof buf, "%s (git %s)", r->hugbench_version, r->git_revision);
  env_row(f, "hugbench", buf);
  env_row(f, "kernel", r->kernel);
  env_row(f, "clock", r->clock);
  env_row(f, "CAN interface", r->interface);
  env_row(f, "trace timestamps", r->trace_clock);
  env_row(f, "seed", r->seed);
  fputs("<tr><th>vehicle</th><td>", f);
  rpt_xml_put(f, r->vehicle_name, 256, 0);
  fputs(" (", f);
  rpt_xml_put(f, r->vehicle_path, TXT_MAX, 0);
  fputs(", <span class=\"num\">", f);
  rpt_xml_put(f, r->vehicle_hash, 128, 0);
  fputs("</span>)</td></tr>\n", f);
  env_row(f, "started (UTC)", r->start_utc);
  env_row(f, "ended (UTC)", r->end_utc);
  env_row(f, "command", r->command);
  if (r->n_sets) {
    fputs("<tr><th>--set</th><td>", f);
    write_strv(f, r->sets, r->n_sets);
    fputs("</td></tr>\n", f);
  }
  fputs("<tr><th>loop latency</th><td class=\"nowrap\">", f);
  if (r->has_loop)
    fprintf(f, "p50 %.1f &#181;s, p99 %.1f &#181;s, max %.1f &#181;s, overruns %lld",
            r->loop_p50_us, r->loop_p99_us, r->loop_max_us, r->loop_overruns);
  else
    fputs("<span class=\"muted\">not recorded (lockstep runs do not sleep)</span>", f);
  fputs("</td></tr>\n</table>\n", f);
}

static void write_run(FILE *f, const rpt_run_t *r, size_t idx, const char *html_path) {
  write_head(f, r, idx);
  write_links(f, r, html_path);
  write_checks(f, r);
  write_timeline(f, r);
  write_plots(f, r);
  write_environment(f, r);
  if (r->scenario_yaml) {
    fputs("<details class=\"scenario\"><summary>The scenario file (scenario.yaml)</summary>\n<pre>",
          f);
    rpt_xml_put(f, r->scenario_yaml, RPT_MAX_YAML, 0);
    fputs("</pre>\n</details>\n", f);
  }
  char *sum = rpt_summary_text(r);
  fputs("<details class=\"summary\"><summary>Run summary (text)</summary>\n<pre>", f);
  if (sum) rpt_xml_put(f, sum, 16 * RPT_MAX_TEXT, 0);
  free(sum);
  fputs("</pre>\n</details>\n</section>\n", f);
}

/* ---- the suite: requirement -> scenario -> check -> verdict ---- */

static int has_req(char *const *v, size_t n, const char *id) {
  for (size_t i = 0; i < n; i++)
    if (!strcmp(v[i], id)) return 1;
  return 0;
}

/* One row of the matrix: the requirement's cell on its first row (spanning
 * its rows), the scenario, the check (NULL: the whole scenario), the verdict. */
static void matrix_row(FILE *f, const char *id, size_t row, size_t span, const rpt_run_t *r,
                       size_t idx, const rpt_check_t *ck) {
  fputs("<tr>", f);
  if (row == 0) {
    fprintf(f, "<td class=\"id\" rowspan=\"%zu\">", span);
    rpt_xml_put(f, id, 128, 0);
    fputs("</td>", f);
  }
  fprintf(f, "<td class=\"id\"><a href=\"#run-%zu\">", idx + 1);
  rpt_xml_put(f, rpt_run_name(r), 256, 0);
  fputs("</a></td>", f);
  if (ck) {
    td_class(f, "id", ck->id, 256);
    fprintf(f, "<td class=\"%s nowrap\">%s</td></tr>\n", check_verdict_class(r, ck),
            check_verdict_label(r, ck));
  } else {
    fprintf(f,
            "<td class=\"muted\">(the whole scenario: no check names it)</td>"
            "<td class=\"%s nowrap\">%s</td></tr>\n",
            outcome_class(r), outcome_label(r));
  }
}

/* Rows of requirement id (written when f != NULL; counted either way): each
 * check naming it, or the whole scenario when it lists the requirement and
 * no check names it. */
static size_t matrix_rows(const rpt_run_t *runs, size_t n, const char *id, FILE *f, size_t span) {
  size_t rows = 0;
  for (size_t i = 0; i < n; i++) {
    const rpt_run_t *r = &runs[i];
    size_t named = 0;
    for (size_t k = 0; k < r->n_checks; k++) {
      const rpt_check_t *ck = &r->checks[k];
      if (!has_req(ck->requirements, ck->n_requirements, id)) continue;
      named++;
      if (f) matrix_row(f, id, rows, span, r, i, ck);
      rows++;
    }
    if (!named && has_req(r->requirements, r->n_requirements, id)) {
      if (f) matrix_row(f, id, rows, span, r, i, NULL);
      rows++;
    }
  }
  return rows;
}

static void write_matrix(FILE *f, const rpt_run_t *runs, size_t n) {
  /* requirement ids in order of first appearance */
  size_t cap = 0, nid = 0;
  const char **ids = NULL;
  for (size_t i = 0; i < n; i++) {
    const rpt_run_t *r = &runs[i];
    for (size_t pass = 0; pass <= r->n_checks; pass++) {
      char *const *v = pass == 0 ? r->requirements : r->checks[pass - 1].requirements;
      size_t m = pass == 0 ? r->n_requirements : r->checks[pass - 1].n_requirements;
      for (size_t j = 0; j < m; j++) {
        size_t q = 0;
        while (q < nid && strcmp(ids[q], v[j]))
          q++;
        if (q < nid) continue;
        if (nid == cap) {
          size_t nc = cap ? cap * 2 : 16;
          const char **g = realloc(ids, nc * sizeof *g);
          if (!g) {
            free(ids);
            return;
          }
          ids = g, cap = nc;
        }
        ids[nid++] = v[j];
      }
    }
  }
  if (!nid) return;
  fputs("<h2>Requirements</h2>\n<table class=\"matrix\"><tr><th>requirement</th><th>scenario</th>"
        "<th>check</th><th>verdict</th></tr>\n",
        f);
  for (size_t q = 0; q < nid; q++)
    matrix_rows(runs, n, ids[q], f, matrix_rows(runs, n, ids[q], NULL, 0));
  fputs("</table>\n", f);
  free(ids);
}

int rpt_write_html_at(FILE *f, const rpt_run_t *runs, size_t n, const char *html_path) {
  if (!f || (!runs && n)) return RPT_EINVAL;
  size_t cnt[3] = {0, 0, 0}, not_run = 0, empty = 0;
  for (size_t i = 0; i < n; i++) {
    if (runs[i].not_run)
      not_run++;
    else if (no_checks(&runs[i]))
      empty++;
    else
      cnt[rpt_run_outcome(&runs[i])]++;
  }
  fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n"
        "<title>hugbench report</title>\n<style>",
        f);
  fputs(rpt_html_css, f);
  fputs("</style>\n</head>\n<body>\n<h1>hugbench report</h1>\n", f);
  fprintf(f, "<p>%zu run%s: %zu pass, %zu fail, %zu error", n, n == 1 ? "" : "s", cnt[RPT_PASS],
          cnt[RPT_FAIL], cnt[RPT_ERROR]);
  if (empty) fprintf(f, ", %zu with no checks", empty);
  if (not_run) fprintf(f, ", %zu not run", not_run);
  fputs(".</p>\n", f);
  fputs("<table class=\"runs\"><tr><th>scenario</th><th>title</th><th>requirements</th>"
        "<th>checks</th><th>not passed</th><th>simulated (s)</th><th>wall clock (s)</th>"
        "<th>verdict</th></tr>\n",
        f);
  for (size_t i = 0; i < n; i++) {
    const rpt_run_t *r = &runs[i];
    size_t failed = 0;
    for (size_t k = 0; k < r->n_checks; k++)
      failed += r->checks[k].verdict != RPT_PASS;
    fprintf(f, "<tr><td class=\"id\"><a href=\"#run-%zu\">", i + 1);
    rpt_xml_put(f, rpt_run_name(r), 256, 0);
    fputs("</a></td>", f);
    td(f, r->scenario_title, 256);
    fputs("<td>", f);
    write_reqs(f, r);
    fprintf(f, "</td><td class=\"num\">%zu</td><td class=\"num\">%zu</td>", r->n_checks, failed);
    td_num(f, 1, 1, rpt_duration(r));
    td_num(f, r->wall_s > 0, 2, r->wall_s);
    fprintf(f, "<td class=\"%s\">%s</td></tr>\n", outcome_class(r), outcome_label(r));
  }
  fputs("</table>\n", f);
  write_matrix(f, runs, n);
  for (size_t i = 0; i < n; i++)
    write_run(f, &runs[i], i, html_path);
  fputs("</body>\n</html>\n", f);
  if (fflush(f) != 0 || ferror(f)) return RPT_EIO;
  return 0;
}

int rpt_write_html(FILE *f, const rpt_run_t *runs, size_t n) {
  return rpt_write_html_at(f, runs, n, NULL);
}
