/*
 * results.c - what a campaign's runs left: their state, the metrics read
 * from each run's record, campaign.json and junit.xml
 * (hug/bench_campaign.h, fixtures/campaigns/README.md).
 */
#include <errno.h>
#include <jansson.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hug/bench_camp_plan.h"
#include "hug/bench_campaign.h"
#include "hug/bench_input.h"
#include "hug/rpt.h"
#include "hug/rpt_campaign.h"

/* DIR/runs/ID/status: 0 and *sig / *code, or -1 when there is none (or it
 * is not a status: a FIFO, a large file). */
static int read_status(const char *dir, const char *id, int *sig, int *code) {
  char p[PATH_MAX], w[16];
  if (bench_campaign_path(p, sizeof p, "%s/runs/%s/status", dir, id) != 0) return -1;
  FILE *f = bench_input_fopen(p, 4096, NULL, NULL, 0);
  int v = 0, ok;
  if (f == NULL) return -1;
  ok = fscanf(f, "%15s %d", w, &v) == 2;
  fclose(f);
  if (!ok) return -1;
  *sig = strcmp(w, "signal") == 0 ? v : 0;
  *code = *sig ? 128 + v : v;
  return 0;
}

static int run_dir(const bench_campaign_t *c, const char *dir, const bench_campaign_run_t *r,
                   char *out, size_t n) {
  return bench_campaign_path(out, n, "%s/runs/%s/%s", dir, r->id, c->scenarios[r->scenario].id);
}

/* The outcome of one run: verdict (0 pass, 1 fail, 2 error, 3 missing) and why. */
typedef struct {
  int verdict;
  char reason[600];
  int has_record;
  rpt_run_t rec;
} outcome_t;

static void outcome(const bench_campaign_t *c, const char *dir, const bench_campaign_run_t *r,
                    outcome_t *o) {
  char rd[PATH_MAX], err[512];
  int sig = 0, code = 0;
  memset(o, 0, sizeof *o);
  int have_status = read_status(dir, r->id, &sig, &code) == 0;
  o->has_record = run_dir(c, dir, r, rd, sizeof rd) == 0 &&
                  rpt_load_run(rd, &o->rec, err, sizeof err) == 0 && o->rec.has_run_json;
  if (!have_status && !o->has_record) {
    o->verdict = 3;
    snprintf(o->reason, sizeof o->reason,
             "missing: the run has not run (or its runner was stopped)");
    return;
  }
  if (sig) {
    o->verdict = 2;
    snprintf(o->reason, sizeof o->reason, "hugbench test died by SIG%s (signal %d)",
             sigabbrev_np(sig) ? sigabbrev_np(sig) : "?", sig);
    return;
  }
  if (!have_status) {
    o->verdict = 3;
    snprintf(o->reason, sizeof o->reason, "missing: the run did not end (no status)");
    return;
  }
  if (!o->has_record || o->rec.aborted || !o->rec.complete) {
    o->verdict = 2;
    snprintf(o->reason, sizeof o->reason, "no complete record (hugbench test exit %d)%s%s", code,
             o->has_record && o->rec.end_reason[0] ? ": " : "",
             o->has_record ? o->rec.end_reason : "");
    return;
  }
  rpt_verdict_t v = rpt_run_outcome(&o->rec); /* with a baseline: fail when the run differs */
  o->verdict = v == RPT_PASS ? 0 : v == RPT_FAIL ? 1 : 2;
  if (o->verdict == 2)
    snprintf(o->reason, sizeof o->reason, "%s",
             o->rec.end_reason[0] ? o->rec.end_reason : "run error");
}

bench_campaign_run_state_t bench_campaign_run_state(const bench_campaign_t *c, const char *dir,
                                                    unsigned run) {
  outcome_t o;
  outcome(c, dir, &c->runs[run], &o);
  rpt_free_run(&o.rec);
  return o.verdict == 3 ? CAMP_RUN_MISSING : o.verdict == 2 ? CAMP_RUN_BROKEN : CAMP_RUN_DONE;
}

/* ======================================================================
 * Metrics from telemetry.csv and events.csv
 * ====================================================================== */
static json_t *num_or_null(double x) {
  return isfinite(x) ? json_real(x) : json_null();
}

static double col(const rpt_run_t *r, int c, size_t row) {
  return r->data[row * r->n_cols + (size_t)c];
}

static json_t *metrics(const rpt_run_t *r) {
  json_t *m = json_object();
  int cd = rpt_column(r, "depth_m"), cz = rpt_column(r, "path_angle_deg"),
      ch = rpt_column(r, "horizontal_m_s"), ce = rpt_column(r, "battery_wh"),
      cf = rpt_column(r, "ctrl_faults"), ct = rpt_column(r, "t_s");
  double dmax = NAN, e0 = NAN, e1 = NAN;
  size_t imax = 0;
  long faults = 0;
  int have_faults = 0;
  for (size_t i = 0; i < r->n_rows; i++) {
    if (cd >= 0 && isfinite(col(r, cd, i)) && !(col(r, cd, i) <= dmax))
      dmax = col(r, cd, i), imax = i;
    if (ce >= 0 && isfinite(col(r, ce, i))) {
      if (!isfinite(e0)) e0 = col(r, ce, i);
      e1 = col(r, ce, i);
    }
    if (cf >= 0 && isfinite(col(r, cf, i))) {
      faults |= (long)col(r, cf, i);
      have_faults = 1;
    }
  }
  /* the steady dive: rows before the deepest point whose depth is between
   * 25 % and 75 % of the maximum depth */
  double sz = 0, sh = 0;
  size_t ns = 0;
  for (size_t i = 0; cd >= 0 && isfinite(dmax) && i <= imax; i++) {
    double d = col(r, cd, i);
    if (!(d >= 0.25 * dmax && d <= 0.75 * dmax)) continue;
    if (cz >= 0) sz += col(r, cz, i);
    if (ch >= 0) sh += col(r, ch, i);
    ns++;
  }
  double t_surf = NAN;
  for (size_t i = 0; i < r->n_events; i++)
    if (strcmp(r->events[i].event, "surfaced") == 0) {
      t_surf = r->events[i].t_s;
      break;
    }
  (void)ct;
  json_object_set_new(m, "max_depth_m", num_or_null(dmax));
  json_object_set_new(m, "steady_path_angle_deg",
                      num_or_null(ns && cz >= 0 ? sz / (double)ns : (double)NAN));
  json_object_set_new(m, "steady_horizontal_m_s",
                      num_or_null(ns && ch >= 0 ? sh / (double)ns : (double)NAN));
  json_object_set_new(m, "steady_rows", json_integer((json_int_t)ns));
  json_object_set_new(m, "energy_used_wh", num_or_null(e0 - e1));
  json_object_set_new(m, "time_to_surface_s", num_or_null(t_surf));
  json_object_set_new(m, "controller_faults", have_faults ? json_integer(faults) : json_null());
  return m;
}

/* ======================================================================
 * campaign.json, junit.xml
 * ====================================================================== */
static const char *const k_verdicts[] = {"pass", "fail", "error", "missing"};

/* The campaign whose runs by_id compares (qsort_r's context is not const). */
typedef struct {
  const bench_campaign_t *c;
} by_id_ctx_t;

static int by_id(const void *a, const void *b, void *ctx) {
  const bench_campaign_t *c = ((const by_id_ctx_t *)ctx)->c;
  return strcmp(c->runs[*(const unsigned *)a].id, c->runs[*(const unsigned *)b].id);
}

static void xml_text(FILE *f, const char *s) {
  for (; *s; s++) {
    unsigned char ch = (unsigned char)*s;
    if (ch == '&')
      fputs("&amp;", f);
    else if (ch == '<')
      fputs("&lt;", f);
    else if (ch == '>')
      fputs("&gt;", f);
    else if (ch == '"')
      fputs("&quot;", f);
    else if (ch < 0x20 && ch != '\n' && ch != '\t')
      fputc(' ', f);
    else
      fputc(ch, f);
  }
}

static json_t *rate(json_t *o, const char *name) {
  json_t *e = json_object_get(o, name);
  if (e == NULL) {
    e = json_pack("{s:i,s:i,s:i,s:i,s:i}", "runs", 0, "pass", 0, "fail", 0, "error", 0, "missing",
                  0);
    json_object_set_new(o, name, e);
  }
  return e;
}

static void count(json_t *e, const char *what) {
  json_object_set_new(e, what, json_integer(json_integer_value(json_object_get(e, what)) + 1));
  json_object_set_new(e, "runs", json_integer(json_integer_value(json_object_get(e, "runs")) + 1));
}

static void add_rates(json_t *o) {
  const char *k;
  json_t *e;
  json_object_foreach(o, k, e) {
    double n = (double)json_integer_value(json_object_get(e, "runs"));
    double p = (double)json_integer_value(json_object_get(e, "pass"));
    json_object_set_new(e, "pass_rate", n > 0 ? json_real(p / n) : json_null());
  }
}

/* One parameter of the plan for campaign.json: key, kind, and its values
 * (a grid) or its distribution's settings (a dispersion). */
static json_t *param_json(const bench_campaign_param_t *cp) {
  json_t *e = json_pack("{s:s,s:s}", "key", cp->key, "kind", bench_campaign_kind_name(cp->kind));
  if (cp->kind == CAMP_GRID) {
    json_t *v = json_array();
    for (unsigned k = 0; k < cp->n_values; k++)
      json_array_append_new(v, json_string(cp->values[k]));
    json_object_set_new(e, "values", v);
  } else {
    static const char *const names[] = {"mean", "sd", "lo", "hi"};
    for (int k = 0; k < 4; k++)
      if (cp->text[k][0]) json_object_set_new(e, names[k], json_string(cp->text[k]));
    json_object_set_new(e, "factor", json_boolean(cp->mult));
  }
  return e;
}

/* campaign.json's "campaign": the plan (file, id, seed, scenarios, parameters, baseline). */
static json_t *plan_json(const bench_campaign_t *c) {
  json_t *camp = json_object(), *params = json_array();
  json_object_set_new(camp, "file", json_string(c->file));
  json_object_set_new(camp, "id", json_string(c->id));
  json_object_set_new(camp, "seed", json_integer((json_int_t)c->seed));
  json_object_set_new(camp, "samples", json_integer(c->samples));
  json_object_set_new(camp, "runs", json_integer(c->n_runs));
  json_t *scns = json_array();
  for (unsigned s = 0; s < c->n_scenarios; s++)
    json_array_append_new(
        scns, json_pack("{s:s,s:s}", "id", c->scenarios[s].id, "path", c->scenarios[s].path));
  json_object_set_new(camp, "scenarios", scns);
  for (unsigned p = 0; p < c->n_params; p++)
    json_array_append_new(params, param_json(&c->params[p]));
  json_object_set_new(camp, "parameters", params);
  json_object_set_new(camp, "baseline", c->baseline[0] ? json_string(c->baseline) : json_null());
  return camp;
}

/* The checks of a run's record (and its baseline comparison, as a check
 * 'baseline') as a list; each counted under SCENARIO/CHECK in by_check. */
static json_t *checks_json(const bench_campaign_scenario_t *sc, const rpt_run_t *rec,
                           json_t *by_check) {
  json_t *checks = json_array();
  for (size_t i = 0; i < rec->n_checks; i++) {
    const rpt_check_t *ck = &rec->checks[i];
    json_array_append_new(
        checks, json_pack("{s:s,s:s}", "id", ck->id, "verdict", rpt_verdict_name(ck->verdict)));
    char name[2 * CAMP_ID_MAX + 8];
    snprintf(name, sizeof name, "%s/%s", sc->id, ck->id);
    json_t *cr = rate(by_check, name);
    count(cr, ck->verdict == RPT_PASS ? "pass" : ck->verdict == RPT_FAIL ? "fail" : "error");
  }
  if (rec->has_baseline) { /* the comparison with the stored run, as a check */
    json_array_append_new(checks, json_pack("{s:s,s:s}", "id", "baseline", "verdict",
                                            rec->baseline_differs ? "fail" : "pass"));
    char name[CAMP_ID_MAX + 16];
    snprintf(name, sizeof name, "%s/baseline", sc->id);
    count(rate(by_check, name), rec->baseline_differs ? "fail" : "pass");
  }
  return checks;
}

/* campaign.json's entry for run r with outcome o: what it was, its verdict,
 * metrics and checks (the checks counted in by_check). */
static json_t *run_json(const bench_campaign_t *c, const bench_campaign_run_t *r,
                        const outcome_t *o, json_t *by_check) {
  const bench_campaign_scenario_t *sc = &c->scenarios[r->scenario];
  json_t *e = json_object();
  json_object_set_new(e, "id", json_string(r->id));
  json_object_set_new(e, "index", json_integer(r->index));
  json_object_set_new(e, "scenario", json_string(sc->id));
  json_object_set_new(e, "scenario_path", json_string(sc->path));
  json_object_set_new(e, "seed", json_integer(r->seed));
  json_t *vals = json_array();
  for (unsigned p = 0; p < c->n_params; p++)
    json_array_append_new(vals, json_pack("{s:s,s:s,s:o}", "key", c->params[p].key, "set",
                                          r->value[p], "si", num_or_null(r->si[p])));
  json_object_set_new(e, "values", vals);
  char cmd[CAMP_CMD_MAX];
  bench_campaign_run_command(c, r->index, cmd, sizeof cmd); /* (always fits) */
  json_object_set_new(e, "command", json_string(cmd));
  char rd[CAMP_PATH_MAX + 160];
  snprintf(rd, sizeof rd, "runs/%s/%s", r->id, sc->id);
  json_object_set_new(e, "dir", json_string(rd));
  json_object_set_new(e, "verdict", json_string(k_verdicts[o->verdict]));
  json_object_set_new(e, "reason", o->reason[0] ? json_string(o->reason) : json_null());
  json_t *checks;
  if (o->verdict <= 2 && o->has_record) {
    json_object_set_new(e, "metrics", metrics(&o->rec));
    checks = checks_json(sc, &o->rec, by_check);
  } else {
    json_object_set_new(e, "metrics", json_null());
    checks = json_array();
  }
  json_object_set_new(e, "checks", checks);
  return e;
}

/* junit.xml's testcase for run r with outcome o, into f: its failed checks,
 * or its error, and its command. */
static void junit_case(FILE *f, const bench_campaign_t *c, const bench_campaign_scenario_t *sc,
                       const bench_campaign_run_t *r, const outcome_t *o) {
  fprintf(f, "    <testcase classname=\"campaign.");
  xml_text(f, sc->id);
  fprintf(f, "\" name=\"");
  xml_text(f, r->id);
  fprintf(f, "\" time=\"0\">\n");
  if (o->verdict == 1) {
    fprintf(f, "      <failure message=\"checks failed\" type=\"fail\">");
    for (size_t i = 0; i < o->rec.n_checks; i++)
      if (o->rec.checks[i].verdict == RPT_FAIL) {
        xml_text(f, o->rec.checks[i].id);
        fputc('\n', f);
      }
    if (o->rec.has_baseline && o->rec.baseline_differs) {
      fputs("baseline: ", f);
      xml_text(f, o->rec.baseline_out);
      fputc('\n', f);
    }
    fprintf(f, "</failure>\n");
  } else if (o->verdict >= 2) {
    fprintf(f, "      <error message=\"");
    xml_text(f, o->reason);
    fprintf(f, "\" type=\"%s\"/>\n", k_verdicts[o->verdict]);
  }
  fprintf(f, "      <system-out>");
  char cmd[CAMP_CMD_MAX];
  bench_campaign_run_command(c, r->index, cmd, sizeof cmd); /* (always fits) */
  xml_text(f, cmd);
  fprintf(f, "</system-out>\n    </testcase>\n");
}

/* The runs' verdicts, counted. */
typedef struct {
  unsigned done, pass, fail, err;
} tally_t;

/* Reads every run (in id order) into campaign.json's runs, the pass rates
 * by scenario and by check, the tally, and junit.xml's testcases into bf. */
static void collect_runs(const bench_campaign_t *c, const char *dir, const unsigned *ord,
                         json_t *runs, json_t *by_scn, json_t *by_check, FILE *bf, tally_t *t) {
  for (unsigned k = 0; k < c->n_runs; k++) {
    const bench_campaign_run_t *r = &c->runs[ord[k]];
    const bench_campaign_scenario_t *sc = &c->scenarios[r->scenario];
    outcome_t o;
    outcome(c, dir, r, &o);
    json_array_append_new(runs, run_json(c, r, &o, by_check));
    count(rate(by_scn, sc->id), k_verdicts[o.verdict]);
    t->done += o.verdict <= 1;
    t->pass += o.verdict == 0;
    t->fail += o.verdict == 1;
    t->err += o.verdict >= 2;
    junit_case(bf, c, sc, r, &o); /* junit: one testcase per run */
    rpt_free_run(&o.rec);
  }
}

/* junit.xml into jx: one testsuite, the campaign, around the testcases in body. */
static void write_junit(FILE *jx, const bench_campaign_t *c, const char *body, size_t body_len,
                        const tally_t *t) {
  fprintf(jx, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n");
  fprintf(jx, "  <testsuite name=\"campaign ");
  xml_text(jx, c->id);
  fprintf(jx, "\" tests=\"%u\" failures=\"%u\" errors=\"%u\" skipped=\"0\" time=\"0\">\n",
          c->n_runs, t->fail, t->err);
  if (body) fwrite(body, 1, body_len, jx);
  fprintf(jx, "  </testsuite>\n</testsuites>\n");
}

/* DIR/report.html from the campaign.json at cp: 0, or -1 with err set. */
static int write_report(const char *dir, const char *cp, char *err, size_t errlen) {
  char why[PATH_MAX + 160], *text = NULL;
  size_t len = 0;
  FILE *h = open_memstream(&text, &len);
  int rc = h ? rpt_write_campaign_html(h, cp, why, sizeof why) : RPT_EIO;
  if (h && fclose(h) != 0 && rc == 0) rc = RPT_EIO;
  if (rc == 0 && bench_campaign_write_file(dir, "report.html", text, len) != 0) rc = RPT_EIO;
  free(text);
  if (rc != 0) {
    snprintf(err, errlen, "%s/report.html: cannot write%s%s", dir, rc == RPT_EIO ? "" : ": ",
             rc == RPT_EIO ? "" : why);
    return -1;
  }
  return 0;
}

int bench_campaign_collect(const bench_campaign_t *c, const char *dir, unsigned *n_done,
                           unsigned *n_pass, char *err, size_t errlen) {
  char cp[PATH_MAX];
  if (bench_campaign_path(cp, sizeof cp, "%s/campaign.json", dir) != 0) {
    snprintf(err, errlen, "%s/campaign.json: the path is too long", dir);
    return CAMP_EIO;
  }
  unsigned *ord = malloc((c->n_runs ? c->n_runs : 1) * sizeof *ord);
  char *body = NULL, *junit = NULL;
  size_t body_len = 0, junit_len = 0;
  FILE *bf = open_memstream(&body, &body_len), *jx = open_memstream(&junit, &junit_len);
  if (ord == NULL || bf == NULL || jx == NULL) {
    if (bf) fclose(bf);
    if (jx) fclose(jx);
    free(body), free(junit), free(ord);
    return CAMP_ENOMEM;
  }
  for (unsigned i = 0; i < c->n_runs; i++)
    ord[i] = i;
  by_id_ctx_t order = {c};
  qsort_r(ord, c->n_runs, sizeof *ord, by_id, &order);
  json_t *top = json_object(), *runs = json_array();
  json_t *by_scn = json_object(), *by_check = json_object();
  json_object_set_new(top, "campaign", plan_json(c));
  tally_t t = {0, 0, 0, 0};
  collect_runs(c, dir, ord, runs, by_scn, by_check, bf, &t);
  fclose(bf);
  free(ord);
  add_rates(by_scn);
  add_rates(by_check);
  json_object_set_new(top, "runs", runs);
  json_object_set_new(top, "pass_rates",
                      json_pack("{s:o,s:o}", "scenarios", by_scn, "checks", by_check));
  json_object_set_new(top, "totals",
                      json_pack("{s:i,s:i,s:i,s:i}", "runs", c->n_runs, "pass", t.pass, "fail",
                                t.fail, "error", t.err));
  write_junit(jx, c, body, body_len, &t);
  free(body);
  char *js = json_dumps(top, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
  json_decref(top);
  int bad = fclose(jx) != 0 || js == NULL;
  const char *what = bad ? "campaign.json" : NULL;
  if (!bad && bench_campaign_write_file(dir, "junit.xml", junit, junit_len) != 0)
    bad = 1, what = "junit.xml";
  if (!bad && bench_campaign_write_file(dir, "campaign.json", js, strlen(js)) != 0)
    bad = 1, what = "campaign.json";
  if (bad) snprintf(err, errlen, "%s/%s: cannot write: %s", dir, what, strerror(errno));
  free(junit);
  free(js);
  /* the report, from the campaign.json just written */
  if (!bad && write_report(dir, cp, err, errlen) != 0) bad = 1;
  if (n_done) *n_done = t.done;
  if (n_pass) *n_pass = t.pass;
  return bad ? CAMP_EIO : CAMP_OK;
}
