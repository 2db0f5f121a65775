/* Comparing two runs: metrics, tolerances, signal differences, verdict
 * (hug/rpt_compare.h; reports/README.md "Comparing runs"). */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "hug/rpt_compare.h"
#include "hug/rpt_files.h"
#include "signals.h"

#define DEG (3.14159265358979323846 / 180.0)

typedef struct {
  const char *name, *unit;
  double scale; /* unit per SI unit */
  int is_rel;   /* default tolerance */
  double tol;   /* in unit, or a fraction */
} metric_def_t;

static const metric_def_t METRICS[RPT_N_METRICS] = {
    [RPT_M_MAX_DEPTH] = {"max_depth", "m", 1.0, 0, 0.5},
    [RPT_M_DIVE_PATH_ANGLE] = {"dive_path_angle", "deg", 1.0 / DEG, 0, 0.25},
    [RPT_M_DIVE_HSPEED] = {"dive_horizontal_speed", "m/s", 1.0, 1, 0.01},
    [RPT_M_CLIMB_PATH_ANGLE] = {"climb_path_angle", "deg", 1.0 / DEG, 0, 0.25},
    [RPT_M_CLIMB_HSPEED] = {"climb_horizontal_speed", "m/s", 1.0, 1, 0.01},
    [RPT_M_ENERGY] = {"energy_used", "Wh", 1.0 / 3600.0, 1, 0.02},
    [RPT_M_TIME_TO_SURFACE] = {"time_to_surface", "s", 1.0, 0, 2.0},
    [RPT_M_MIN_ALTITUDE] = {"min_altitude", "m", 1.0, 0, 0.5},
    [RPT_M_CTRL_FAULTS] = {"controller_faults", "", 1.0, 0, 0.0},
};

/* The default signals and their default tolerances (max_diff, rms_diff). */
typedef struct {
  const char *name, *unit;
  double max_tol, rms_tol;
} signal_def_t;

static const signal_def_t SIGNALS[] = {
    {"depth", "m", 0.5, 0.1},
    {"pitch", "deg", 5.0, 0.5},
    {"speed", "m/s", 0.1, 0.01},
    {"ballast", "cc", 10.0, 2.0},
};
#define N_DEFAULT_SIGNALS (sizeof SIGNALS / sizeof SIGNALS[0])

const char *rpt_metric_name(int i) {
  return i >= 0 && i < RPT_N_METRICS ? METRICS[i].name : NULL;
}
const char *rpt_metric_unit(int i) {
  return i >= 0 && i < RPT_N_METRICS ? METRICS[i].unit : NULL;
}
double rpt_metric_scale(int i) {
  return i >= 0 && i < RPT_N_METRICS ? METRICS[i].scale : (double)NAN;
}

const char *rpt_cmp_state_name(rpt_cmp_state_t s) {
  return s == RPT_CMP_EQUAL ? "equal" : s == RPT_CMP_WITHIN ? "within tolerance" : "differs";
}

static void say(char *err, size_t errlen, const char *fmt, ...) {
  if (!err || !errlen) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, errlen, fmt, ap);
  va_end(ap);
}

/* ---- strict loading ---- */

/* The loader's first note about file `name` ("name: ..."), or NULL. */
static const char *note_about(const rpt_run_t *r, const char *name) {
  size_t n = strlen(name);
  for (size_t i = 0; i < r->n_notes; i++)
    if (!strncmp(r->notes[i], name, n) && r->notes[i][n] == ':') return r->notes[i] + n + 1;
  for (size_t i = 0; i < r->n_notes; i++) /* "DIR/name: not a regular file" */
    if (strstr(r->notes[i], name)) return r->notes[i];
  return NULL;
}

/* The largest metrics.json and tolerance file read (a stored baseline
 * writes a few KiB of each). */
#define METRICS_JSON_MAX (1LL << 20)
#define TOL_FILE_MAX (1LL << 20)

static int file_exists(const char *dir, const char *name) {
  char p[RPT_FILE_PATH_MAX];
  struct stat st;
  return rpt_path_join(p, sizeof p, dir, name) == 0 && lstat(p, &st) == 0;
}

static int read_metrics_json(const char *dir, rpt_metrics_t *m, char *err, size_t errlen) {
  char p[RPT_FILE_PATH_MAX];
  json_error_t je;
  if (rpt_path_join(p, sizeof p, dir, "metrics.json") != 0) {
    say(err, errlen, "%.200s...: the path is too long", dir);
    return RPT_EFORMAT;
  }
  FILE *f = rpt_in_open(p, METRICS_JSON_MAX, err, errlen);
  if (!f) return RPT_EFORMAT;
  json_t *root = json_loadf(f, 0, &je);
  fclose(f);
  if (!root) {
    say(err, errlen, "%s: line %d, column %d: %s", p, je.line, je.column, je.text);
    return RPT_EFORMAT;
  }
  json_t *o = json_object_get(root, "metrics");
  if (!json_is_object(o)) {
    say(err, errlen, "%s: no \"metrics\" object", p);
    json_decref(root);
    return RPT_EFORMAT;
  }
  memset(m, 0, sizeof *m);
  for (int i = 0; i < RPT_N_METRICS; i++) {
    json_t *v = json_object_get(o, METRICS[i].name);
    if (json_is_number(v)) {
      m->has[i] = 1;
      m->v[i] = json_number_value(v);
    } else if (v && !json_is_null(v)) {
      say(err, errlen, "%s: \"%s\" is not a number or null", p, METRICS[i].name);
      json_decref(root);
      return RPT_EFORMAT;
    }
  }
  m->from_file = 1;
  json_decref(root);
  return 0;
}

int rpt_cmp_load(const char *dir, rpt_run_t *run, rpt_metrics_t *m, char *err, size_t errlen) {
  if (!run || !m || !dir) return RPT_EINVAL;
  memset(m, 0, sizeof *m);
  int rc = rpt_load_run(dir, run, err, errlen);
  if (rc != 0) return rc;
  static const char *const FILES[] = {"run.json", "verdicts.json", "telemetry.csv", "events.csv"};
  const int loaded[] = {run->has_run_json, run->has_verdicts,
                        run->has_telemetry && run->n_cols > 0 && run->rows_dropped == 0,
                        run->has_events};
  for (size_t i = 0; i < sizeof FILES / sizeof FILES[0]; i++) {
    if (loaded[i]) continue;
    const char *why = note_about(run, FILES[i]);
    int missing = !file_exists(dir, FILES[i]);
    const char *what = missing ? " missing" : why ? why : " malformed";
    const char *cut = strstr(what, "; row dropped"); /* an error here, not a note */
    say(err, errlen, "%s/%s:%.*s", run->dir, FILES[i],
        (int)(cut ? (size_t)(cut - what) : strlen(what)), what);
    rpt_free_run(run);
    return missing ? RPT_ENOENT : RPT_EFORMAT;
  }
  if (rpt_column(run, "t_s") < 0) {
    say(err, errlen, "%s/telemetry.csv: line 1: no t_s column", run->dir);
    rpt_free_run(run);
    return RPT_EFORMAT;
  }
  if (file_exists(dir, "metrics.json")) {
    rc = read_metrics_json(dir, m, err, errlen);
    if (rc != 0) rpt_free_run(run);
    return rc;
  }
  rpt_run_metrics(run, m);
  return 0;
}

/* ---- metrics ---- */

static double cell(const rpt_run_t *r, size_t row, int col) {
  return col >= 0 ? r->data[row * r->n_cols + (size_t)col] : (double)NAN;
}

/* The column SIG_x of r, or -1. */
#define COL(x) rpt_column(r, rpt_signal_name(SIG_##x))

void rpt_run_metrics(const rpt_run_t *r, rpt_metrics_t *m) {
  memset(m, 0, sizeof *m);
  int c_depth = COL(depth_m), c_ball = COL(ballast_cc), c_cmd = COL(cmd_ballast_cc),
      c_q = COL(q_deg_s), c_speed = COL(speed_m_s), c_vert = COL(vertical_m_s),
      c_path = COL(path_angle_deg), c_h = COL(horizontal_m_s), c_alt = COL(altitude_m),
      c_wh = COL(battery_wh), c_flt = COL(ctrl_faults);
  double dive_path = 0, dive_h = 0, climb_path = 0, climb_h = 0, wh0 = NAN, wh1 = NAN;
  size_t dive_n = 0, climb_n = 0;
  unsigned long faults = 0;
  for (size_t i = 0; i < r->n_rows; i++) {
    double d = cell(r, i, c_depth), b = cell(r, i, c_ball), cmd = cell(r, i, c_cmd),
           q = cell(r, i, c_q), v = cell(r, i, c_speed), vz = cell(r, i, c_vert),
           g = cell(r, i, c_path) * DEG, h = cell(r, i, c_h), alt = cell(r, i, c_alt),
           wh = cell(r, i, c_wh), fl = cell(r, i, c_flt);
    if (isfinite(d) && (!m->has[RPT_M_MAX_DEPTH] || d > m->v[RPT_M_MAX_DEPTH])) {
      m->has[RPT_M_MAX_DEPTH] = 1;
      m->v[RPT_M_MAX_DEPTH] = d;
    }
    if (isfinite(alt) && (!m->has[RPT_M_MIN_ALTITUDE] || alt < m->v[RPT_M_MIN_ALTITUDE])) {
      m->has[RPT_M_MIN_ALTITUDE] = 1;
      m->v[RPT_M_MIN_ALTITUDE] = alt;
    }
    if (isfinite(wh)) {
      if (isnan(wh0)) wh0 = wh;
      wh1 = wh;
    }
    if (isfinite(fl) && fl > 0) {
      faults |= (unsigned long)fl;
      m->has[RPT_M_CTRL_FAULTS] = 1;
    }
    if (c_flt >= 0 && isfinite(fl)) m->has[RPT_M_CTRL_FAULTS] = 1;
    /* the steady glide of the bench's summary: deeper than 10 m, the engine
     * at a limit (450 cc) and where it was commanded, pitch rate small */
    int steady = d > 10.0 && fabs(b) > 440.0 && fabs(q) < 0.2 && fabs(cmd - b) < 1.0 && v > 0.05 &&
                 isfinite(g) && isfinite(h);
    if (steady && vz > 0.0 && b < 0.0) {
      dive_path += g;
      dive_h += h;
      dive_n++;
    } else if (steady && vz < 0.0 && b > 0.0) {
      climb_path += g;
      climb_h += h;
      climb_n++;
    }
  }
  m->v[RPT_M_CTRL_FAULTS] = (double)faults;
  if (dive_n) {
    m->has[RPT_M_DIVE_PATH_ANGLE] = m->has[RPT_M_DIVE_HSPEED] = 1;
    m->v[RPT_M_DIVE_PATH_ANGLE] = dive_path / (double)dive_n;
    m->v[RPT_M_DIVE_HSPEED] = dive_h / (double)dive_n;
  }
  if (climb_n) {
    m->has[RPT_M_CLIMB_PATH_ANGLE] = m->has[RPT_M_CLIMB_HSPEED] = 1;
    m->v[RPT_M_CLIMB_PATH_ANGLE] = climb_path / (double)climb_n;
    m->v[RPT_M_CLIMB_HSPEED] = climb_h / (double)climb_n;
  }
  if (isfinite(wh0)) {
    m->has[RPT_M_ENERGY] = 1;
    m->v[RPT_M_ENERGY] = (wh0 - wh1) * 3600.0;
  }
  for (size_t i = 0; i < r->n_events; i++)
    if (!strcmp(r->events[i].event, "surfaced")) {
      m->has[RPT_M_TIME_TO_SURFACE] = 1;
      m->v[RPT_M_TIME_TO_SURFACE] = r->events[i].t_s;
      break;
    }
}

/* ---- tolerances ---- */

void rpt_cmp_opts_default(rpt_cmp_opts_t *o) {
  if (o) memset(o, 0, sizeof *o);
}

int rpt_tol_parse(const char *spec, rpt_tol_t *t, char *err, size_t errlen) {
  const char *eq = spec ? strchr(spec, '=') : NULL;
  if (!eq || eq == spec || (size_t)(eq - spec) >= RPT_TOL_NAME_MAX) {
    say(err, errlen, "'%s': not NAME=ABS or NAME=REL%%", spec ? spec : "");
    return RPT_EFORMAT;
  }
  char *end;
  errno = 0;
  double v = strtod(eq + 1, &end);
  int rel = *end == '%';
  if (rel) end++;
  while (*end == ' ' || *end == '\t' || *end == '\r' || *end == '\n')
    end++;
  if (end == eq + 1 || *end || errno == ERANGE || !isfinite(v) || v < 0) {
    say(err, errlen, "'%s': the tolerance is not a number >= 0 (ABS, or REL%%)", spec);
    return RPT_EFORMAT;
  }
  memset(t, 0, sizeof *t);
  memcpy(t->name, spec, (size_t)(eq - spec));
  size_t n = strlen(t->name);
  while (n && (t->name[n - 1] == ' ' || t->name[n - 1] == '\t'))
    t->name[--n] = '\0';
  t->is_rel = rel;
  t->value = rel ? v / 100.0 : v;
  return 0;
}

int rpt_tol_load(const char *path, rpt_cmp_opts_t *o, char *err, size_t errlen) {
  if (!path || !o) return RPT_EINVAL;
  FILE *f = rpt_in_open(path, TOL_FILE_MAX, err, errlen);
  if (!f) return errno == ENOENT ? RPT_ENOENT : RPT_EFORMAT;
  rpt_cmp_opts_t tmp = *o;
  char line[512], why[256];
  int lineno = 0, rc = 0;
  while (rc == 0 && fgets(line, sizeof line, f)) {
    lineno++;
    char *hash = strchr(line, '#'), *p = line;
    if (hash) *hash = '\0';
    while (*p == ' ' || *p == '\t')
      p++;
    size_t n = strlen(p);
    while (n && strchr(" \t\r\n", p[n - 1]))
      p[--n] = '\0';
    if (!*p) continue;
    if (tmp.n_tols == RPT_CMP_MAX_TOLS) {
      say(err, errlen, "%s:%d: more than %d tolerances", path, lineno, RPT_CMP_MAX_TOLS);
      rc = RPT_EFORMAT;
    } else if (rpt_tol_parse(p, &tmp.tols[tmp.n_tols], why, sizeof why) != 0) {
      say(err, errlen, "%s:%d: %s", path, lineno, why);
      rc = RPT_EFORMAT;
    } else {
      tmp.n_tols++;
    }
  }
  fclose(f);
  if (rc == 0) *o = tmp;
  return rc;
}

/* The tolerance of row `name`: the last one given, else the default. */
static int find_tol(const rpt_cmp_opts_t *o, const char *name, int has_default, rpt_tol_t def,
                    rpt_tol_t *t) {
  for (size_t i = o->n_tols; i-- > 0;)
    if (!strcmp(o->tols[i].name, name)) {
      *t = o->tols[i];
      return 1;
    }
  if (has_default) *t = def;
  return has_default;
}

/* ---- signals ---- */

/* Column of signal `name`: the column itself, else the first NAME_<unit>. */
static int signal_column(const rpt_run_t *r, const char *name) {
  int c = rpt_column(r, name);
  size_t n = strlen(name);
  for (size_t i = 0; c < 0 && i < r->n_cols; i++)
    if (!strncmp(r->cols[i], name, n) && r->cols[i][n] == '_') c = (int)i;
  return c;
}

/* Value of column c of run r at time t by linear interpolation (rows in time
 * order; *hint walks forward).  NAN outside the run or next to a gap. */
static double value_at(const rpt_run_t *r, int it, int c, double t, size_t *hint) {
  size_t j = *hint;
  while (j + 1 < r->n_rows && cell(r, j + 1, it) <= t)
    j++;
  *hint = j;
  double tj = cell(r, j, it), vj = cell(r, j, c);
  if (tj == t) return vj;
  if (j + 1 >= r->n_rows || tj > t) return NAN;
  double tk = cell(r, j + 1, it), vk = cell(r, j + 1, c);
  return vj + (vk - vj) * (t - tj) / (tk - tj);
}

typedef struct {
  double max_abs, rms, max_a; /* max |A| for relative tolerances */
  size_t points;
  double t0, t1;
} sigdiff_t;

/* Differences of one signal: at the sample times of the run with fewer rows
 * (A when equal) inside the time span both runs cover, the other run
 * interpolated linearly.  Samples where either value is NaN are skipped. */
static sigdiff_t signal_diff(const rpt_run_t *a, int ca, const rpt_run_t *b, int cb) {
  sigdiff_t d = {0, 0, 0, 0, NAN, NAN};
  int ia = rpt_column(a, "t_s"), ib = rpt_column(b, "t_s");
  if (a->n_rows == 0 || b->n_rows == 0) return d;
  double lo = fmax(cell(a, 0, ia), cell(b, 0, ib));
  double hi = fmin(cell(a, a->n_rows - 1, ia), cell(b, b->n_rows - 1, ib));
  int a_grid = a->n_rows <= b->n_rows;
  const rpt_run_t *g = a_grid ? a : b, *o = a_grid ? b : a;
  int ig = a_grid ? ia : ib, io = a_grid ? ib : ia, cg = a_grid ? ca : cb, co = a_grid ? cb : ca;
  size_t hint = 0;
  double sum2 = 0;
  for (size_t i = 0; i < g->n_rows; i++) {
    double t = cell(g, i, ig);
    if (!(t >= lo && t <= hi)) continue;
    double vg = cell(g, i, cg), vo = value_at(o, io, co, t, &hint);
    if (!isfinite(vg) || !isfinite(vo)) continue;
    double va = a_grid ? vg : vo, diff = a_grid ? vo - vg : vg - vo;
    if (d.points == 0) d.t0 = t;
    d.t1 = t;
    d.points++;
    sum2 += diff * diff;
    if (fabs(diff) > d.max_abs) d.max_abs = fabs(diff);
    if (fabs(va) > d.max_a) d.max_a = fabs(va);
  }
  if (d.points) d.rms = sqrt(sum2 / (double)d.points);
  return d;
}

/* ---- the comparison ---- */

static void judge(rpt_cmp_row_t *w, int has_tol, rpt_tol_t tol, double ref) {
  w->has_tol = has_tol;
  w->tol = tol;
  w->judged = has_tol || !(w->has_a && w->has_b);
  if (w->has_a && w->has_b) w->delta = w->b - w->a;
  if (!w->has_a && !w->has_b) {
    w->state = RPT_CMP_EQUAL;
    w->judged = 0;
    return;
  }
  if (w->has_a != w->has_b) {
    w->state = RPT_CMP_DIFFERS;
    return;
  }
  w->allowed = tol.is_rel ? tol.value * fabs(ref) : tol.value;
  if (w->delta == 0.0)
    w->state = RPT_CMP_EQUAL;
  else if (!has_tol || fabs(w->delta) <= w->allowed)
    w->state = RPT_CMP_WITHIN;
  else
    w->state = RPT_CMP_DIFFERS;
}

static int add_check(rpt_cmp_t *c, const rpt_check_t *k, int side) {
  for (size_t i = 0; i < c->n_checks; i++)
    if (!strcmp(c->checks[i].id, k->id)) {
      if (side)
        c->checks[i].has_b = 1, c->checks[i].b = k->verdict;
      else
        c->checks[i].has_a = 1, c->checks[i].a = k->verdict;
      return 0;
    }
  rpt_cmp_check_t *x = &c->checks[c->n_checks];
  memset(x, 0, sizeof *x);
  if ((x->id = strdup(k->id)) == NULL) return RPT_ENOMEM;
  if (side)
    x->has_b = 1, x->b = k->verdict;
  else
    x->has_a = 1, x->a = k->verdict;
  c->n_checks++;
  return 0;
}

int rpt_compare(const rpt_run_t *a, const rpt_metrics_t *ma, const rpt_run_t *b,
                const rpt_metrics_t *mb, const rpt_cmp_opts_t *o, rpt_cmp_t *c, char *err,
                size_t errlen) {
  if (!c) return RPT_EINVAL;
  memset(c, 0, sizeof *c);
  if (!a || !b || !ma || !mb || !o) return RPT_EINVAL;
  size_t ns = o->n_signals ? o->n_signals : N_DEFAULT_SIGNALS;
  c->rows = calloc(RPT_N_METRICS + 2 * ns, sizeof *c->rows);
  c->checks = calloc(a->n_checks + b->n_checks + 1, sizeof *c->checks);
  if (!c->rows || !c->checks) goto oom;
  for (int i = 0; i < RPT_N_METRICS; i++) {
    rpt_cmp_row_t *w = &c->rows[c->n_rows++];
    const metric_def_t *d = &METRICS[i];
    snprintf(w->name, sizeof w->name, "%s", d->name);
    w->unit = d->unit;
    w->has_a = ma->has[i], w->has_b = mb->has[i];
    w->a = ma->v[i] * d->scale, w->b = mb->v[i] * d->scale;
    rpt_tol_t def = {"", d->is_rel, d->tol}, t;
    int has = find_tol(o, d->name, 1, def, &t);
    judge(w, has, t, w->a);
  }
  for (size_t s = 0; s < ns; s++) {
    const char *name = o->n_signals ? o->signals[s] : SIGNALS[s].name;
    const signal_def_t *def = NULL;
    for (size_t k = 0; k < N_DEFAULT_SIGNALS; k++)
      if (!strcmp(name, SIGNALS[k].name)) def = &SIGNALS[k];
    rpt_cmp_signal_t *g = &c->signals[c->n_signals];
    snprintf(g->name, sizeof g->name, "%s", name);
    g->col_a = signal_column(a, name);
    g->col_b = signal_column(b, name);
    if (g->col_a < 0 || g->col_b < 0) {
      say(err, errlen, "%s/telemetry.csv: no column for signal '%s'",
          g->col_a < 0 ? a->dir : b->dir, name);
      rpt_cmp_free(c);
      return RPT_EFORMAT;
    }
    c->n_signals++;
    sigdiff_t d = signal_diff(a, g->col_a, b, g->col_b);
    g->points = d.points;
    g->t0 = d.t0, g->t1 = d.t1;
    const char *unit = def ? def->unit : "";
    const char *cu = a->cols[g->col_a];
    if (!def) { /* the unit from the column's name: the part after the signal's */
      size_t n = strlen(name);
      unit = cu[n] == '_' ? cu + n + 1 : "";
    }
    for (int k = 0; k < 2; k++) {
      rpt_cmp_row_t *w = &c->rows[c->n_rows++];
      snprintf(w->name, sizeof w->name, "%s.%s", name, k ? "rms_diff" : "max_diff");
      w->unit = unit;
      w->has_a = w->has_b = d.points > 0;
      w->a = 0.0;
      w->b = k ? d.rms : d.max_abs;
      rpt_tol_t dt = {"", 0, def ? (k ? def->rms_tol : def->max_tol) : 0.0}, t;
      int has = find_tol(o, w->name, def != NULL, dt, &t);
      judge(w, has, t, d.max_a);
      if (d.points == 0) { /* no common time: nothing compared */
        w->has_a = w->has_b = 0;
        w->state = RPT_CMP_DIFFERS;
        w->judged = 1;
      }
    }
  }
  for (size_t i = 0; i < a->n_checks; i++)
    if (add_check(c, &a->checks[i], 0) != 0) goto oom;
  for (size_t i = 0; i < b->n_checks; i++)
    if (add_check(c, &b->checks[i], 1) != 0) goto oom;
  for (size_t i = 0; i < c->n_checks; i++) {
    rpt_cmp_check_t *x = &c->checks[i];
    x->state = x->has_a == x->has_b && x->a == x->b ? RPT_CMP_EQUAL : RPT_CMP_DIFFERS;
  }
  /* the verdict, and the names of what differs */
  size_t len = 1;
  for (size_t i = 0; i < c->n_rows; i++)
    len += strlen(c->rows[i].name) + 2;
  for (size_t i = 0; i < c->n_checks; i++)
    len += strlen(c->checks[i].id) + 8;
  if ((c->out_names = calloc(len, 1)) == NULL) goto oom;
  c->verdict = RPT_CMP_EQUAL;
  for (size_t i = 0; i < c->n_rows; i++) {
    const rpt_cmp_row_t *w = &c->rows[i];
    if (!w->judged && w->state != RPT_CMP_DIFFERS) {
      if (w->state == RPT_CMP_WITHIN && c->verdict == RPT_CMP_EQUAL) c->verdict = RPT_CMP_WITHIN;
      continue;
    }
    if (w->state == RPT_CMP_WITHIN && c->verdict == RPT_CMP_EQUAL) c->verdict = RPT_CMP_WITHIN;
    if (w->state != RPT_CMP_DIFFERS) continue;
    c->verdict = RPT_CMP_DIFFERS;
    if (c->n_out++) strcat(c->out_names, ", ");
    strcat(c->out_names, w->name);
  }
  for (size_t i = 0; i < c->n_checks; i++) {
    if (c->checks[i].state != RPT_CMP_DIFFERS) continue;
    c->verdict = RPT_CMP_DIFFERS;
    if (c->n_out++) strcat(c->out_names, ", ");
    strcat(c->out_names, "check ");
    strcat(c->out_names, c->checks[i].id);
  }
  return 0;
oom:
  rpt_cmp_free(c);
  say(err, errlen, "out of memory");
  return RPT_ENOMEM;
}

void rpt_cmp_free(rpt_cmp_t *c) {
  if (!c) return;
  for (size_t i = 0; i < c->n_checks; i++)
    free(c->checks[i].id);
  free(c->checks);
  free(c->rows);
  free(c->out_names);
  memset(c, 0, sizeof *c);
}

/* ---- JSON ---- */

static json_t *num_or_null(int has, double v) {
  return has && isfinite(v) ? json_real(v) : json_null();
}

/* v as the shortest of %.15g and %.17g that reads back the same. */
static const char *shortest(char *buf, size_t n, double v) {
  snprintf(buf, n, "%.15g", v);
  if (strtod(buf, NULL) != v) snprintf(buf, n, "%.17g", v);
  return buf;
}

static json_t *tol_json(const rpt_cmp_row_t *w) {
  if (!w->has_tol) return json_null();
  char buf[64], num[40];
  snprintf(buf, sizeof buf, "%s%s",
           shortest(num, sizeof num, w->tol.value * (w->tol.is_rel ? 100.0 : 1.0)),
           w->tol.is_rel ? "%" : "");
  return json_string(buf);
}

static const char *state_key(rpt_cmp_state_t s) {
  return s == RPT_CMP_EQUAL ? "equal" : s == RPT_CMP_WITHIN ? "within" : "differs";
}

static json_t *compare_json(const rpt_cmp_t *c, const rpt_run_t *a, const rpt_run_t *b) {
  json_t *root = json_object(), *rows = json_array(), *checks = json_array(), *sigs = json_array(),
         *out = json_array();
  if (!root || !rows || !checks || !sigs || !out) {
    json_decref(root), json_decref(rows), json_decref(checks), json_decref(sigs), json_decref(out);
    return NULL;
  }
  json_object_set_new(root, "a", json_string(a->dir));
  json_object_set_new(root, "b", json_string(b->dir));
  json_object_set_new(root, "scenario_a", json_string(rpt_run_name(a)));
  json_object_set_new(root, "scenario_b", json_string(rpt_run_name(b)));
  json_object_set_new(root, "verdict", json_string(state_key(c->verdict)));
  for (size_t i = 0; i < c->n_rows; i++) {
    const rpt_cmp_row_t *w = &c->rows[i];
    json_t *o = json_object();
    json_object_set_new(o, "name", json_string(w->name));
    json_object_set_new(o, "unit", json_string(w->unit));
    json_object_set_new(o, "a", num_or_null(w->has_a, w->a));
    json_object_set_new(o, "b", num_or_null(w->has_b, w->b));
    json_object_set_new(o, "delta", num_or_null(w->has_a && w->has_b, w->delta));
    json_object_set_new(o, "tolerance", tol_json(w));
    json_object_set_new(o, "allowed", num_or_null(w->has_tol && w->has_a && w->has_b, w->allowed));
    json_object_set_new(o, "judged", json_boolean(w->judged));
    json_object_set_new(o, "state", json_string(state_key(w->state)));
    json_array_append_new(rows, o);
    if (w->state == RPT_CMP_DIFFERS) json_array_append_new(out, json_string(w->name));
  }
  for (size_t i = 0; i < c->n_checks; i++) {
    const rpt_cmp_check_t *x = &c->checks[i];
    json_t *o = json_object();
    json_object_set_new(o, "id", json_string(x->id));
    json_object_set_new(o, "a", x->has_a ? json_string(rpt_verdict_name(x->a)) : json_null());
    json_object_set_new(o, "b", x->has_b ? json_string(rpt_verdict_name(x->b)) : json_null());
    json_object_set_new(o, "state", json_string(state_key(x->state)));
    json_array_append_new(checks, o);
    if (x->state == RPT_CMP_DIFFERS) {
      char buf[512];
      snprintf(buf, sizeof buf, "check %s", x->id);
      json_array_append_new(out, json_string(buf));
    }
  }
  for (size_t i = 0; i < c->n_signals; i++) {
    const rpt_cmp_signal_t *g = &c->signals[i];
    json_t *o = json_object();
    json_object_set_new(o, "name", json_string(g->name));
    json_object_set_new(o, "column_a", json_string(a->cols[g->col_a]));
    json_object_set_new(o, "column_b", json_string(b->cols[g->col_b]));
    json_object_set_new(o, "points", json_integer((json_int_t)g->points));
    json_object_set_new(o, "t0_s", num_or_null(g->points > 0, g->t0));
    json_object_set_new(o, "t1_s", num_or_null(g->points > 0, g->t1));
    json_array_append_new(sigs, o);
  }
  json_object_set_new(root, "out_of_tolerance", out);
  json_object_set_new(root, "metrics", rows);
  json_object_set_new(root, "checks", checks);
  json_object_set_new(root, "signals", sigs);
  return root;
}

int rpt_write_compare_json(FILE *f, const rpt_cmp_t *c, const rpt_run_t *a, const rpt_run_t *b) {
  if (!f || !c || !a || !b) return RPT_EINVAL;
  json_t *root = compare_json(c, a, b);
  if (!root) return RPT_ENOMEM;
  int rc = json_dumpf(root, f, JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(17));
  json_decref(root);
  if (rc != 0 || fputc('\n', f) == EOF || fflush(f) != 0 || ferror(f)) return RPT_EIO;
  return 0;
}

/* ---- storing a baseline ---- */

static int copy_file(const char *from_dir, const char *to_dir, const char *name, char *err,
                     size_t errlen) {
  char src[RPT_FILE_PATH_MAX], dst[RPT_FILE_PATH_MAX], buf[65536];
  rpt_out_t o;
  if (rpt_path_join(src, sizeof src, from_dir, name) != 0 ||
      rpt_path_join(dst, sizeof dst, to_dir, name) != 0) {
    say(err, errlen, "%s: the path is too long", name);
    return RPT_EIO;
  }
  FILE *in = rpt_in_open(src, 0, err, errlen);
  if (!in) return RPT_EIO;
  int rc = rpt_out_open(&o, dst, err, errlen) == 0 ? 0 : RPT_EIO;
  size_t n;
  while (rc == 0 && (n = fread(buf, 1, sizeof buf, in)) > 0)
    if (fwrite(buf, 1, n, o.f) != n) rc = RPT_EIO;
  if (ferror(in)) rc = RPT_EIO;
  fclose(in);
  if (rc == 0) return rpt_out_commit(&o, err, errlen) == 0 ? 0 : RPT_EIO;
  if (o.f) say(err, errlen, "%s: cannot copy to %s", src, dst);
  rpt_out_abort(&o);
  return rc;
}

/* mkdir -p dir.  0, or -1 with err set. */
static int make_dirs(const char *dir, char *err, size_t errlen) {
  char p[RPT_FILE_PATH_MAX];
  size_t l = strlen(dir);
  if (l == 0 || l >= sizeof p) {
    say(err, errlen, "%.200s: the path is empty or too long", dir);
    return -1;
  }
  memcpy(p, dir, l + 1);
  for (char *s = p + 1; *s; s++)
    if (*s == '/') {
      *s = '\0';
      mkdir(p, 0777);
      *s = '/';
    }
  if (mkdir(p, 0777) != 0 && errno != EEXIST) {
    say(err, errlen, "%s: cannot create: %s", dir, strerror(errno));
    return -1;
  }
  return 0;
}

int rpt_store_baseline(const rpt_run_t *run, const rpt_metrics_t *m, const rpt_cmp_opts_t *o,
                       double period, const char *dir, char *err, size_t errlen) {
  if (!run || !m || !dir) return RPT_EINVAL;
  char p[RPT_FILE_PATH_MAX];
  struct stat sd, sr;
  if (make_dirs(dir, err, errlen) != 0) return RPT_EIO;
  if (stat(dir, &sd) == 0 && stat(run->dir, &sr) == 0 && sd.st_dev == sr.st_dev &&
      sd.st_ino == sr.st_ino) {
    say(err, errlen, "%s is the run directory %s itself: a baseline is stored in another folder",
        dir, run->dir);
    return RPT_EFORMAT;
  }
  static const char *const COPIES[] = {"run.json", "verdicts.json", "events.csv"};
  for (size_t i = 0; i < sizeof COPIES / sizeof COPIES[0]; i++)
    if (copy_file(run->dir, dir, COPIES[i], err, errlen) != 0) return RPT_EIO;
  /* metrics.json: in SI units, as rpt_metrics_t has them (no conversion on the
   * way back, so a run compared with its own baseline is equal to the bit) */
  json_t *root = json_object(), *mo = json_object();
  if (!root || !mo) {
    json_decref(root), json_decref(mo);
    return RPT_ENOMEM;
  }
  for (int i = 0; i < RPT_N_METRICS; i++)
    json_object_set_new(mo, METRICS[i].name, num_or_null(m->has[i], m->v[i]));
  json_object_set_new(root, "metrics", mo);
  json_object_set_new(root, "units",
                      json_string("SI: m, rad, m/s, J, s; controller_faults a "
                                  "bit mask"));
  json_object_set_new(root, "telemetry_rows", json_integer((json_int_t)run->n_rows));
  rpt_out_t out;
  int rc = rpt_path_join(p, sizeof p, dir, "metrics.json") == 0 ? rpt_out_open(&out, p, err, errlen)
                                                                : RPT_EINVAL;
  if (rc == 0 && (json_dumpf(root, out.f,
                             JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(17)) != 0 ||
                  fputc('\n', out.f) == EOF)) {
    rpt_out_abort(&out);
    rc = RPT_EIO;
  } else if (rc == 0) {
    rc = rpt_out_commit(&out, err, errlen);
  }
  json_decref(root);
  if (rc != 0) {
    say(err, errlen, "%s/metrics.json: cannot write", dir);
    return RPT_EIO;
  }
  /* telemetry.csv: t_s and the signals, every period s */
  size_t ns = o && o->n_signals ? o->n_signals : N_DEFAULT_SIGNALS;
  int cols[RPT_CMP_MAX_SIGNALS + 1];
  cols[0] = rpt_column(run, "t_s");
  for (size_t s = 0; s < ns; s++) {
    const char *name = o && o->n_signals ? o->signals[s] : SIGNALS[s].name;
    if ((cols[s + 1] = signal_column(run, name)) < 0 || cols[0] < 0) {
      say(err, errlen, "%s/telemetry.csv: no column for signal '%s'", run->dir, name);
      return RPT_EFORMAT;
    }
  }
  if (rpt_path_join(p, sizeof p, dir, "telemetry.csv") != 0 ||
      rpt_out_open(&out, p, err, errlen) != 0) {
    say(err, errlen, "%s/telemetry.csv: cannot write", dir);
    return RPT_EIO;
  }
  FILE *f = out.f;
  for (size_t s = 0; s <= ns; s++)
    fprintf(f, "%s%s", s ? "," : "", run->cols[cols[s]]);
  fputc('\n', f);
  double next = -INFINITY;
  for (size_t i = 0; i < run->n_rows; i++) {
    double t = cell(run, i, cols[0]);
    if (period > 0 && t < next - 1e-9 && i + 1 < run->n_rows) continue;
    if (period > 0) next = (floor(t / period + 1e-9) + 1.0) * period;
    for (size_t s = 0; s <= ns; s++) {
      double v = cell(run, i, cols[s]);
      char num[40];
      fprintf(f, "%s%s", s ? "," : "", isfinite(v) ? shortest(num, sizeof num, v) : "");
    }
    fputc('\n', f);
  }
  return rpt_out_commit(&out, err, errlen) == 0 ? 0 : RPT_EIO;
}
