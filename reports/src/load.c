/* Reading a run directory (format: reports/README.md). */
#include <errno.h>
#include <fcntl.h>
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "hug/rpt.h"
#include "hug/rpt_files.h"

const char *rpt_strerror(int code) {
  switch (code) {
  case RPT_OK:
    return "success";
  case RPT_ENOENT:
    return "run directory not found";
  case RPT_EFORMAT:
    return "malformed file";
  case RPT_ENOMEM:
    return "out of memory";
  case RPT_EIO:
    return "write error";
  case RPT_EINVAL:
    return "invalid argument";
  default:
    return "unknown error";
  }
}

const char *rpt_verdict_name(rpt_verdict_t v) {
  switch (v) {
  case RPT_PASS:
    return "pass";
  case RPT_FAIL:
    return "fail";
  case RPT_ERROR:
    return "error";
  case RPT_NOT_EVALUATED:
    return "not_evaluated";
  default:
    return "error";
  }
}

/* ---- small helpers; allocation failure sets ctx->oom ---- */

typedef struct {
  rpt_run_t *run;
  int oom;
} ctx_t;

static char *dup_str(ctx_t *c, const char *s) {
  if (!s) s = "";
  size_t n = strlen(s);
  char *d = malloc(n + 1);
  if (!d) {
    c->oom = 1;
    return NULL;
  }
  memcpy(d, s, n + 1);
  return d;
}

static void *grow(ctx_t *c, void *p, size_t *cap, size_t need, size_t elem) {
  if (need <= *cap) return p;
  size_t nc = *cap ? *cap * 2 : 16;
  while (nc < need)
    nc *= 2;
  void *q = realloc(p, nc * elem);
  if (!q) {
    c->oom = 1;
    return NULL;
  }
  *cap = nc;
  return q;
}

static void note(ctx_t *c, const char *fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  rpt_run_t *r = c->run;
  char **n = realloc(r->notes, (r->n_notes + 1) * sizeof *n);
  if (!n) {
    c->oom = 1;
    return;
  }
  r->notes = n;
  char *s = dup_str(c, buf);
  if (s) r->notes[r->n_notes++] = s;
}

static char *path_join(ctx_t *c, const char *dir, const char *name) {
  size_t a = strlen(dir), b = strlen(name);
  char *p = malloc(a + b + 2);
  if (!p) {
    c->oom = 1;
    return NULL;
  }
  memcpy(p, dir, a);
  p[a] = '/';
  memcpy(p + a + 1, name, b + 1);
  return p;
}

/* The largest record files read: a long real-time run's telemetry, and
 * run.json / verdicts.json. */
#define RPT_CSV_MAX (2LL << 30)
#define RPT_JSON_MAX (64LL << 20)

/* Opens dir/name for reading, without ever blocking: O_NONBLOCK (a FIFO
 * with no writer returns at once), then a regular file of at most max bytes
 * is required (a FIFO, a link to /dev/zero, a directory are refused with a
 * note).  NULL when it does not exist (*exists = 0) or is refused
 * (*exists = 1, noted). */
static FILE *open_in(ctx_t *c, const char *dir, const char *name, long long max, int *exists) {
  char *p = path_join(c, dir, name), why[600];
  struct stat st;
  FILE *f;
  *exists = 0;
  if (!p) return NULL;
  if (lstat(p, &st) != 0 && errno == ENOENT) {
    free(p);
    return NULL;
  }
  *exists = 1;
  if ((f = rpt_in_open(p, max, why, sizeof why)) == NULL) note(c, "%s", why);
  free(p);
  return f;
}

/* ---- CSV ---- */

/* Splits line (modified in place) at commas; trims spaces and CR. Returns the
 * number of fields (at most max). */
static size_t split_csv(char *line, char **fields, size_t max) {
  size_t n = 0;
  char *p = line;
  for (;;) {
    char *end = strchr(p, ',');
    if (end) *end = '\0';
    while (*p == ' ' || *p == '\t')
      p++;
    size_t len = strlen(p);
    while (len &&
           (p[len - 1] == ' ' || p[len - 1] == '\t' || p[len - 1] == '\r' || p[len - 1] == '\n'))
      p[--len] = '\0';
    if (n < max) fields[n] = p;
    n++;
    if (!end) break;
    p = end + 1;
  }
  return n;
}

static int parse_num(const char *s, double *v) {
  if (*s == '\0') {
    *v = NAN;
    return 1;
  }
  char *end;
  errno = 0;
  double d = strtod(s, &end);
  if (end == s || *end != '\0') return 0;
  *v = d;
  return 1;
}

/* Reads one line into *buf; returns its length (0 at EOF); *complete says
 * whether it ended with '\n'. */
static ssize_t read_line(char **buf, size_t *cap, FILE *f, int *complete) {
  ssize_t n = getline(buf, cap, f);
  if (n <= 0) return 0;
  *complete = (*buf)[n - 1] == '\n';
  return n;
}

static void load_telemetry(ctx_t *c, FILE *f) {
  rpt_run_t *r = c->run;
  char *line = NULL;
  size_t lcap = 0;
  int complete = 0;
  if (read_line(&line, &lcap, f, &complete) == 0) {
    note(c, "telemetry.csv: empty");
    free(line);
    return;
  }
  size_t nf = 1;
  for (const char *p = line; *p; p++)
    nf += *p == ',';
  char **fields = malloc(nf * sizeof *fields);
  r->cols = calloc(nf, sizeof *r->cols);
  if (!fields || !r->cols) {
    c->oom = 1;
    free(fields);
    free(line);
    return;
  }
  split_csv(line, fields, nf);
  for (size_t i = 0; i < nf; i++) {
    r->cols[i] = dup_str(c, fields[i]);
    if (c->oom) goto out;
  }
  r->n_cols = nf;
  size_t cap = 0, lineno = 1;
  while (read_line(&line, &lcap, f, &complete) > 0) {
    lineno++;
    size_t k = split_csv(line, fields, nf);
    if (k == 1 && fields[0][0] == '\0') continue; /* blank line */
    int ok = k == nf;
    double *row = NULL;
    if (ok) {
      r->data = grow(c, r->data, &cap, (r->n_rows + 1) * nf, sizeof *r->data);
      if (c->oom) goto out;
      row = r->data + r->n_rows * nf;
      for (size_t i = 0; i < nf && ok; i++)
        ok = parse_num(fields[i], &row[i]);
    }
    if (!complete) {
      /* the last line of a killed run: its last number may be cut short */
      note(c, "telemetry.csv: line %zu: truncated last line dropped", lineno);
      r->rows_dropped++;
      break;
    }
    if (!ok) {
      if (r->rows_dropped == 0)
        note(c,
             "telemetry.csv: line %zu: %zu fields where the header has %zu, or not a number; "
             "row dropped",
             lineno, k, nf);
      r->rows_dropped++;
      continue;
    }
    r->n_rows++;
  }
out:
  free(fields);
  free(line);
}

static void load_events(ctx_t *c, FILE *f) {
  rpt_run_t *r = c->run;
  char *line = NULL;
  size_t lcap = 0, cap = 0, lineno = 1;
  int complete = 0;
  enum { MAXF = 64 };
  char *fields[MAXF];
  /* column positions, by name; the documented order when the header lacks one */
  long it = 0, ie = 1, ia = 2, ib = 3, il = -1, ix = -1;
  if (read_line(&line, &lcap, f, &complete) == 0) {
    free(line);
    return;
  }
  size_t nh = split_csv(line, fields, MAXF);
  if (nh > MAXF) nh = MAXF;
  for (size_t i = 0; i < nh; i++) {
    long li = (long)i;
    if (!strcmp(fields[i], "t_s"))
      it = li;
    else if (!strcmp(fields[i], "event"))
      ie = li;
    else if (!strcmp(fields[i], "a"))
      ia = li;
    else if (!strcmp(fields[i], "b"))
      ib = li;
    else if (!strcmp(fields[i], "name") || !strcmp(fields[i], "label"))
      il = li;
    else if (!strcmp(fields[i], "text"))
      ix = li;
  }
  while (read_line(&line, &lcap, f, &complete) > 0) {
    lineno++;
    if (!complete) {
      note(c, "events.csv: line %zu: truncated last line dropped", lineno);
      break;
    }
    size_t k = split_csv(line, fields, MAXF);
    if (k > MAXF) k = MAXF;
    if (k == 1 && fields[0][0] == '\0') continue;
    double t;
    if ((size_t)it >= k || (size_t)ie >= k || !parse_num(fields[it], &t) || isnan(t)) {
      note(c, "events.csv: line %zu: unreadable, dropped", lineno);
      continue;
    }
    r->events = grow(c, r->events, &cap, r->n_events + 1, sizeof *r->events);
    if (c->oom) break;
    rpt_event_t *e = &r->events[r->n_events];
    memset(e, 0, sizeof *e);
    e->t_s = t;
    e->a = (size_t)ia < k ? strtol(fields[ia], NULL, 10) : 0;
    e->b = (size_t)ib < k ? strtol(fields[ib], NULL, 10) : 0;
    e->event = dup_str(c, fields[ie]);
    if (il >= 0 && (size_t)il < k && fields[il][0]) e->label = dup_str(c, fields[il]);
    if (ix >= 0 && (size_t)ix < k && fields[ix][0]) e->text = dup_str(c, fields[ix]);
    if (c->oom) {
      free(e->event);
      free(e->label);
      free(e->text);
      break;
    }
    r->n_events++;
  }
  free(line);
}

/* A whole small file as one string. */
static void load_text(ctx_t *c, FILE *f, char **out) {
  char *buf = malloc(RPT_MAX_YAML + 1);
  if (!buf) {
    c->oom = 1;
    return;
  }
  size_t n = fread(buf, 1, RPT_MAX_YAML, f);
  buf[n] = '\0';
  *out = buf;
}

/* ---- JSON ---- */

static char *jstr(ctx_t *c, json_t *o, const char *key) {
  json_t *v = json_object_get(o, key);
  if (json_is_string(v)) return dup_str(c, json_string_value(v));
  if (json_is_integer(v)) {
    char buf[32];
    snprintf(buf, sizeof buf, "%" JSON_INTEGER_FORMAT, json_integer_value(v));
    return dup_str(c, buf);
  }
  if (json_is_real(v)) {
    char buf[40];
    snprintf(buf, sizeof buf, "%.17g", json_real_value(v));
    return dup_str(c, buf);
  }
  return dup_str(c, "");
}

static int jnum(json_t *o, const char *key, double *out) {
  json_t *v = json_object_get(o, key);
  if (!json_is_number(v)) return 0;
  *out = json_number_value(v);
  return 1;
}

static int jpair(json_t *o, const char *key, double out[2]) {
  json_t *v = json_object_get(o, key);
  if (!json_is_array(v) || json_array_size(v) != 2) return 0;
  json_t *a = json_array_get(v, 0), *b = json_array_get(v, 1);
  if (!json_is_number(a) || !json_is_number(b)) return 0;
  out[0] = json_number_value(a);
  out[1] = json_number_value(b);
  return 1;
}

static rpt_verdict_t parse_verdict(const char *s, int *known) {
  *known = 1;
  if (s && !strcmp(s, "pass")) return RPT_PASS;
  if (s && !strcmp(s, "fail")) return RPT_FAIL;
  if (s && !strcmp(s, "error")) return RPT_ERROR;
  if (s && !strcmp(s, "not_evaluated")) return RPT_NOT_EVALUATED;
  *known = 0;
  return RPT_ERROR;
}

/* An array of strings (its other members skipped) into *out, *n. */
static void jstrv(ctx_t *c, json_t *o, const char *key, char ***out, size_t *n) {
  json_t *a = json_object_get(o, key);
  size_t i;
  json_t *v;
  if (!json_is_array(a) || json_array_size(a) == 0) return;
  *out = calloc(json_array_size(a), sizeof **out);
  if (!*out) {
    c->oom = 1;
    return;
  }
  json_array_foreach(a, i, v) {
    if (!json_is_string(v)) continue;
    char *s = dup_str(c, json_string_value(v));
    if (!s) return;
    (*out)[(*n)++] = s;
  }
}

static json_t *load_json(ctx_t *c, const char *dir, const char *name, int *exists) {
  json_error_t je;
  json_t *root = NULL;
  FILE *f = open_in(c, dir, name, RPT_JSON_MAX, exists);
  if (f) {
    root = json_loadf(f, 0, &je);
    fclose(f);
    if (!root)
      note(c, "%s: line %d, column %d: %s", name, je.line, je.column, je.text);
    else if (!json_is_object(root)) {
      note(c, "%s: not a JSON object", name);
      json_decref(root);
      root = NULL;
    }
  }
  return root;
}

static void load_run_json(ctx_t *c, json_t *o) {
  rpt_run_t *r = c->run;
  r->hugbench_version = jstr(c, o, "hugbench_version");
  r->git_revision = jstr(c, o, "git_revision");
  free(r->scenario_id);
  r->scenario_id = jstr(c, o, "scenario_id");
  r->scenario_title = jstr(c, o, "scenario_title");
  r->seed = jstr(c, o, "seed");
  r->clock = jstr(c, o, "clock");
  r->interface = jstr(c, o, "interface");
  r->kernel = jstr(c, o, "kernel");
  r->start_utc = jstr(c, o, "start_utc");
  json_t *veh = json_object_get(o, "vehicle");
  r->vehicle_name = jstr(c, veh, "name");
  r->vehicle_path = jstr(c, veh, "path");
  r->vehicle_hash = jstr(c, veh, "hash");
  json_t *cpl = json_object_get(o, "complete");
  r->complete = json_is_true(cpl);
  if (!json_is_boolean(cpl)) note(c, "run.json: no \"complete\": taken as false");
  json_t *rec = json_object_get(o, "record_error");
  free(r->record_error);
  r->record_error = jstr(c, o, "record_error");
  if (json_is_string(rec)) note(c, "record incomplete: %s", json_string_value(rec));
  const char *code = json_string_value(json_object_get(o, "end_reason"));
  r->not_real_time = code && !strcmp(code, "not_real_time");
  json_t *end = json_object_get(o, "end_message");
  if (json_is_string(end)) {
    free(r->end_reason);
    r->end_reason = jstr(c, o, "end_message");
    note(c, "%s: %s", rpt_end_label(r), json_string_value(end));
  }

  jstrv(c, o, "requirements", &r->requirements, &r->n_requirements);
  jstrv(c, o, "sets", &r->sets, &r->n_sets);
  r->command = jstr(c, o, "command");
  r->trace_clock = jstr(c, o, "trace_clock");
  r->end_utc = jstr(c, o, "end_utc");
  if (!jnum(o, "speed_factor", &r->speed_factor) || !(r->speed_factor > 0.0)) r->speed_factor = 0.0;
  if (!jnum(o, "loop_wall_s", &r->wall_s) || !(r->wall_s > 0.0)) r->wall_s = 0.0;
  json_t *loop = json_object_get(o, "loop");
  if (json_is_object(loop)) {
    double ov = 0;
    r->has_loop = jnum(loop, "p50_us", &r->loop_p50_us) & jnum(loop, "p99_us", &r->loop_p99_us) &
                  jnum(loop, "max_us", &r->loop_max_us);
    if (jnum(loop, "overruns", &ov)) r->loop_overruns = (long long)ov;
  }
  json_t *faults = json_object_get(o, "faults");
  if (json_is_array(faults) && json_array_size(faults) > 0) {
    r->faults = calloc(json_array_size(faults), sizeof *r->faults);
    if (!r->faults) {
      c->oom = 1;
      return;
    }
    size_t i;
    json_t *v;
    json_array_foreach(faults, i, v) {
      rpt_fault_t *ft = &r->faults[r->n_faults];
      if (!json_is_object(v) || !jnum(v, "start_s", &ft->start_s)) continue;
      if (!jnum(v, "end_s", &ft->end_s)) ft->end_s = NAN;
      ft->name = jstr(c, v, "name");
      if (!ft->name) return;
      r->n_faults++;
    }
  }
}

const char *rpt_end_label(const rpt_run_t *r) {
  return r->not_real_time ? "run error" : "run ended early";
}

static void load_verdicts(ctx_t *c, json_t *o) {
  rpt_run_t *r = c->run;
  if (!r->scenario_id || !r->scenario_id[0]) {
    free(r->scenario_id);
    r->scenario_id = jstr(c, o, "scenario");
  }
  r->expected_to_fail = json_is_true(json_object_get(o, "expected_to_fail"));
  json_t *v = json_object_get(o, "verdict");
  int known;
  r->verdict = parse_verdict(json_string_value(v), &known);
  if (!known || r->verdict == RPT_NOT_EVALUATED) {
    note(c, "verdicts.json: no scenario verdict: taken as error");
    r->verdict = RPT_ERROR;
  }
  json_t *why = json_object_get(o, "reason");
  if (json_is_string(why) && (!r->end_reason || !r->end_reason[0])) {
    free(r->end_reason);
    r->end_reason = jstr(c, o, "reason");
    note(c, "%s: %s", rpt_end_label(r), json_string_value(why));
  }
  json_t *checks = json_object_get(o, "checks");
  if (!json_is_array(checks) || json_array_size(checks) == 0) return;
  r->checks = calloc(json_array_size(checks), sizeof *r->checks);
  if (!r->checks) {
    c->oom = 1;
    return;
  }
  size_t i;
  json_t *ck;
  json_array_foreach(checks, i, ck) {
    if (!json_is_object(ck)) {
      note(c, "verdicts.json: check %zu is not an object", i);
      continue;
    }
    rpt_check_t *k = &r->checks[r->n_checks];
    k->id = jstr(c, ck, "id");
    k->description = jstr(c, ck, "description");
    k->kind = jstr(c, ck, "kind");
    k->signal = jstr(c, ck, "signal");
    k->expected = jstr(c, ck, "expected");
    k->actual = jstr(c, ck, "actual");
    r->n_checks++; /* owned from here on, freed by rpt_free_run */
    if (c->oom) return;
    if (!k->id[0]) {
      char buf[32];
      snprintf(buf, sizeof buf, "check_%zu", i + 1);
      free(k->id);
      k->id = dup_str(c, buf);
      if (!k->id) return;
    }
    k->verdict = parse_verdict(json_string_value(json_object_get(ck, "verdict")), &known);
    if (!known) k->verdict = RPT_NOT_EVALUATED;
    k->has_t = jnum(ck, "t_s", &k->t_s);
    json_t *fv = json_object_get(ck, "first_violation");
    k->has_first = json_is_object(fv) && jnum(fv, "t_s", &k->first_t_s);
    if (k->has_first && !jnum(fv, "value", &k->first_value)) k->first_value = NAN;
    k->has_band = jpair(ck, "band", k->band);
    k->has_window = jpair(ck, "window", k->window);
    jstrv(c, ck, "requirements", &k->requirements, &k->n_requirements);
    if (c->oom) return;
  }
}

/* compare.json: the comparison with a baseline (hugbench test --baseline). */
static void load_compare(ctx_t *c, json_t *o) {
  rpt_run_t *r = c->run;
  const char *v = json_string_value(json_object_get(o, "verdict"));
  r->has_baseline = 1;
  r->baseline_dir = jstr(c, o, "a");
  r->baseline_verdict = jstr(c, o, "verdict");
  r->baseline_differs = !v || !strcmp(v, "differs");
  char *buf = NULL;
  size_t len = 0, n = 0, i;
  FILE *m = open_memstream(&buf, &len);
  if (!m) {
    c->oom = 1;
    return;
  }
  json_t *row;
  json_array_foreach(json_object_get(o, "metrics"), i, row) {
    const char *st = json_string_value(json_object_get(row, "state"));
    if (!st || strcmp(st, "differs")) continue;
    double a = NAN, b = NAN, d = NAN, al = NAN;
    jnum(row, "a", &a), jnum(row, "b", &b), jnum(row, "delta", &d), jnum(row, "allowed", &al);
    const char *tol = json_string_value(json_object_get(row, "tolerance"));
    fprintf(m, "%s%s: %.6g -> %.6g %s (delta %.6g, tolerance %s)", n++ ? "; " : "",
            json_string_value(json_object_get(row, "name")), a, b,
            json_string_value(json_object_get(row, "unit")), d, tol ? tol : "none");
  }
  json_array_foreach(json_object_get(o, "checks"), i, row) {
    const char *st = json_string_value(json_object_get(row, "state"));
    if (!st || strcmp(st, "differs")) continue;
    const char *a = json_string_value(json_object_get(row, "a")),
               *b = json_string_value(json_object_get(row, "b"));
    fprintf(m, "%scheck %s: %s -> %s", n++ ? "; " : "",
            json_string_value(json_object_get(row, "id")), a ? a : "absent", b ? b : "absent");
  }
  if (fclose(m) != 0) {
    free(buf);
    c->oom = 1;
    return;
  }
  free(r->baseline_out);
  r->baseline_out = buf;
}

/* Faults from fault_on/fault_off events, when run.json gives none. */
static void faults_from_events(ctx_t *c) {
  rpt_run_t *r = c->run;
  size_t cap = 0;
  for (size_t i = 0; i < r->n_events; i++) {
    const rpt_event_t *e = &r->events[i];
    if (strcmp(e->event, "fault_on") != 0) continue;
    r->faults = grow(c, r->faults, &cap, r->n_faults + 1, sizeof *r->faults);
    if (c->oom) return;
    rpt_fault_t *ft = &r->faults[r->n_faults];
    ft->start_s = e->t_s;
    ft->end_s = NAN;
    for (size_t j = i + 1; j < r->n_events; j++)
      if (!strcmp(r->events[j].event, "fault_off") && r->events[j].a == e->a) {
        ft->end_s = r->events[j].t_s;
        break;
      }
    char buf[64];
    if (e->label)
      ft->name = dup_str(c, e->label);
    else {
      snprintf(buf, sizeof buf, "fault %ld", e->a);
      ft->name = dup_str(c, buf);
    }
    if (!ft->name) return;
    r->n_faults++;
  }
}

static void fill_empty(ctx_t *c, char **s) {
  if (!*s) *s = dup_str(c, "");
}

int rpt_load_run(const char *dir, rpt_run_t *out, char *err, size_t errlen) {
  if (err && errlen) err[0] = '\0';
  if (!out) return RPT_EINVAL;
  memset(out, 0, sizeof *out);
  if (!dir) return RPT_EINVAL;
  struct stat st;
  if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
    if (err && errlen) snprintf(err, errlen, "%s: not a run directory", dir);
    return RPT_ENOENT;
  }
  ctx_t c = {out, 0};
  out->dir = dup_str(&c, dir);
  if (out->dir) {
    size_t n = strlen(out->dir);
    while (n > 1 && out->dir[n - 1] == '/')
      out->dir[--n] = '\0';
  }
  out->verdict = RPT_ERROR;

  int exists;
  FILE *f = open_in(&c, dir, "telemetry.csv", RPT_CSV_MAX, &exists);
  out->has_telemetry = exists;
  if (f) {
    load_telemetry(&c, f);
    fclose(f);
  } else
    note(&c, "telemetry.csv: missing");
  f = open_in(&c, dir, "events.csv", RPT_CSV_MAX, &exists);
  out->has_events = exists;
  if (f) {
    load_events(&c, f);
    fclose(f);
  }

  f = open_in(&c, dir, "scenario.yaml", RPT_MAX_YAML, &exists);
  if (f) {
    load_text(&c, f, &out->scenario_yaml);
    fclose(f);
  }
  f = open_in(&c, dir, "trace.log", RPT_CSV_MAX, &exists);
  out->has_trace = f != NULL;
  if (f) fclose(f);

  json_t *rj = load_json(&c, dir, "run.json", &exists);
  if (!exists) note(&c, "run.json: missing (run aborted?)");
  if (rj) {
    out->has_run_json = 1;
    load_run_json(&c, rj);
    json_decref(rj);
  }
  json_t *vj = load_json(&c, dir, "verdicts.json", &exists);
  if (!exists) note(&c, "verdicts.json: missing (run aborted?)");
  if (vj) {
    out->has_verdicts = 1;
    load_verdicts(&c, vj);
    json_decref(vj);
  }
  if (out->n_faults == 0 && !c.oom) faults_from_events(&c);
  json_t *cj = load_json(&c, dir, "compare.json", &exists);
  if (cj) {
    load_compare(&c, cj);
    json_decref(cj);
  }

  char **strs[] = {&out->hugbench_version, &out->git_revision, &out->scenario_id,
                   &out->scenario_title,   &out->seed,         &out->clock,
                   &out->interface,        &out->vehicle_name, &out->vehicle_path,
                   &out->vehicle_hash,     &out->kernel,       &out->start_utc,
                   &out->record_error,     &out->end_reason,   &out->baseline_dir,
                   &out->baseline_verdict, &out->baseline_out, &out->command,
                   &out->trace_clock,      &out->end_utc};
  for (size_t i = 0; i < sizeof strs / sizeof strs[0]; i++)
    fill_empty(&c, strs[i]);
  out->aborted = !out->has_run_json || !out->has_verdicts || !out->complete;
  if (out->has_run_json && !out->complete) note(&c, "run.json: the run did not complete");

  if (c.oom) {
    rpt_free_run(out);
    if (err && errlen) snprintf(err, errlen, "%s: out of memory", dir);
    return RPT_ENOMEM;
  }
  return 0;
}

int rpt_not_run(const char *dir, const char *id, const char *title, const char *reason,
                rpt_run_t *out) {
  if (!out) return RPT_EINVAL;
  memset(out, 0, sizeof *out);
  if (!reason) return RPT_EINVAL;
  ctx_t c = {out, 0};
  out->dir = dup_str(&c, dir);
  out->scenario_id = dup_str(&c, id);
  out->scenario_title = dup_str(&c, title);
  out->not_run = dup_str(&c, reason);
  char **strs[] = {
      &out->hugbench_version, &out->git_revision, &out->seed,         &out->clock,
      &out->interface,        &out->vehicle_name, &out->vehicle_path, &out->vehicle_hash,
      &out->kernel,           &out->start_utc,    &out->record_error, &out->end_reason,
      &out->command,          &out->trace_clock,  &out->end_utc};
  for (size_t i = 0; i < sizeof strs / sizeof strs[0]; i++)
    fill_empty(&c, strs[i]);
  out->verdict = RPT_ERROR;
  if (c.oom) {
    rpt_free_run(out);
    return RPT_ENOMEM;
  }
  return 0;
}

static void free_strv(char **v, size_t n) {
  for (size_t i = 0; i < n; i++)
    free(v[i]);
  free(v);
}

void rpt_free_run(rpt_run_t *r) {
  if (!r) return;
  char *strs[] = {r->dir,          r->hugbench_version, r->git_revision,
                  r->scenario_id,  r->scenario_title,   r->seed,
                  r->clock,        r->interface,        r->vehicle_name,
                  r->vehicle_path, r->vehicle_hash,     r->kernel,
                  r->start_utc,    r->record_error,     r->end_reason,
                  r->not_run,      r->baseline_dir,     r->baseline_verdict,
                  r->baseline_out, r->command,          r->trace_clock,
                  r->end_utc,      r->scenario_yaml};
  for (size_t i = 0; i < sizeof strs / sizeof strs[0]; i++)
    free(strs[i]);
  free_strv(r->requirements, r->n_requirements);
  free_strv(r->sets, r->n_sets);
  for (size_t i = 0; i < r->n_faults; i++)
    free(r->faults[i].name);
  free(r->faults);
  for (size_t i = 0; i < r->n_checks; i++) {
    rpt_check_t *k = &r->checks[i];
    free(k->id);
    free(k->description);
    free(k->kind);
    free(k->signal);
    free(k->expected);
    free(k->actual);
    free_strv(k->requirements, k->n_requirements);
  }
  free(r->checks);
  free_strv(r->cols, r->n_cols);
  free(r->data);
  for (size_t i = 0; i < r->n_events; i++) {
    free(r->events[i].event);
    free(r->events[i].label);
    free(r->events[i].text);
  }
  free(r->events);
  free_strv(r->notes, r->n_notes);
  memset(r, 0, sizeof *r);
}

int rpt_column(const rpt_run_t *run, const char *name) {
  if (!run || !name) return -1;
  for (size_t i = 0; i < run->n_cols; i++)
    if (run->cols[i] && !strcmp(run->cols[i], name)) return (int)i;
  return -1;
}

rpt_verdict_t rpt_run_outcome(const rpt_run_t *run) {
  if (run->aborted || run->verdict == RPT_ERROR || run->verdict == RPT_NOT_EVALUATED)
    return RPT_ERROR;
  rpt_verdict_t v =
      run->expected_to_fail ? run->verdict == RPT_FAIL ? RPT_PASS : RPT_FAIL : run->verdict;
  return v == RPT_PASS && run->has_baseline && run->baseline_differs ? RPT_FAIL : v;
}

const char *rpt_run_name(const rpt_run_t *run) {
  if (run->scenario_id && run->scenario_id[0]) return run->scenario_id;
  if (run->dir && run->dir[0]) {
    const char *d = run->dir;
    const char *s = d + strlen(d);
    while (s > d && s[-1] != '/')
      s--;
    return s[0] ? s : d;
  }
  return "run";
}
