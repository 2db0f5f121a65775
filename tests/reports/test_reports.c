/* hug_reports: loading run directories, JUnit XML and HTML output. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "hug/rpt.h"

#define DATA HUG_SOURCE_DIR "/tests/reports/data"
#define XSD HUG_SOURCE_DIR "/tests/reports/junit.xsd"

static const char *const FIXTURES[] = {DATA "/pass", DATA "/fail", DATA "/xfail", DATA "/aborted"};
enum { NFIX = 4 };

static char tmpdir[64];

static int have_xmllint(void) {
  return system("command -v xmllint >/dev/null 2>&1") == 0;
}

/* Runs xmllint on path (with the JUnit schema if xsd); returns its exit status. */
static int xmllint(const char *path, int xsd) {
  char cmd[1024];
  snprintf(cmd, sizeof cmd, "xmllint --noout --nonet %s%s '%s' 2>'%s.lint'", xsd ? "--schema " : "",
           xsd ? "'" XSD "'" : "", path, path);
  int rc = system(cmd);
  if (rc != 0) {
    snprintf(cmd, sizeof cmd, "head -c 3000 '%s.lint'", path);
    if (system(cmd) != 0) print_message("cannot show the xmllint log\n");
  }
  return rc;
}

static char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  assert_true(n >= 0);
  rewind(f);
  char *buf = malloc((size_t)n + 1);
  assert_non_null(buf);
  assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
  buf[n] = '\0';
  fclose(f);
  if (len) *len = (size_t)n;
  return buf;
}

static size_t count(const char *hay, const char *needle) {
  size_t n = 0;
  for (const char *p = strstr(hay, needle); p; p = strstr(p + 1, needle))
    n++;
  return n;
}

static void load_fixtures(rpt_run_t runs[NFIX]) {
  char err[256];
  for (int i = 0; i < NFIX; i++) {
    int rc = rpt_load_run(FIXTURES[i], &runs[i], err, sizeof err);
    if (rc != 0) print_error("%s: %s\n", FIXTURES[i], err);
    assert_int_equal(rc, 0);
  }
}

static void free_runs(rpt_run_t *runs, size_t n) {
  for (size_t i = 0; i < n; i++)
    rpt_free_run(&runs[i]);
}

static void write_to(const char *path, int junit, const rpt_run_t *runs, size_t n) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  assert_int_equal(junit ? rpt_write_junit(f, runs, n) : rpt_write_html(f, runs, n), 0);
  assert_int_equal(fclose(f), 0);
}

/* ---- loading ---- */

static void test_load_pass(void **state) {
  (void)state;
  rpt_run_t r;
  char err[128];
  assert_int_equal(rpt_load_run(DATA "/pass/", &r, err, sizeof err), 0);
  assert_false(r.aborted);
  assert_string_equal(rpt_run_name(&r), "SCN-DIVE-35");
  assert_string_equal(r.scenario_title, "35 deg dive-and-climb cycle to 200 m");
  assert_int_equal(r.n_requirements, 2);
  assert_string_equal(r.requirements[1], "REQ-GLIDE-002");
  assert_string_equal(r.seed, "42");
  assert_string_equal(r.vehicle_name, "hug200");
  assert_true(r.has_loop);
  assert_true(fabs(r.loop_p99_us - 48.0) < 1e-9);
  assert_int_equal(r.verdict, RPT_PASS);
  assert_int_equal(rpt_run_outcome(&r), RPT_PASS);
  assert_int_equal(r.n_checks, 3);
  assert_true(r.checks[0].has_band && r.checks[0].has_t && !r.checks[0].has_window);
  assert_true(r.checks[1].has_window && !r.checks[1].has_t);
  assert_int_equal(r.n_rows, 401);
  assert_int_equal(r.rows_dropped, 0);
  int d = rpt_column(&r, "depth_m");
  assert_true(d >= 0);
  assert_true(rpt_column(&r, "no_such_column") < 0);
  assert_int_equal(r.n_events, 4);
  assert_string_equal(r.events[2].event, "surfaced");
  assert_int_equal(r.n_faults, 0);
  rpt_free_run(&r);
  rpt_free_run(&r); /* idempotent */
}

static void test_load_fail_and_xfail(void **state) {
  (void)state;
  rpt_run_t r[NFIX];
  load_fixtures(r);
  const rpt_run_t *f = &r[1], *x = &r[2];
  assert_int_equal(rpt_run_outcome(f), RPT_FAIL);
  assert_int_equal(f->n_checks, 4);
  assert_int_equal(f->checks[1].verdict, RPT_FAIL);
  assert_int_equal(f->checks[3].verdict, RPT_NOT_EVALUATED);
  assert_int_equal(f->n_faults, 1);
  assert_string_equal(f->faults[0].name, "shifter_stuck");
  /* events.csv has an extra column "name" */
  assert_int_equal(f->n_events, 6);
  assert_string_equal(f->events[1].event, "fault_on");
  assert_int_equal(f->events[1].a, 3);
  assert_non_null(f->events[1].label);
  assert_string_equal(f->events[1].label, "shifter_stuck");
  assert_null(f->events[0].label);
  /* expected to fail, and failed: a pass */
  assert_true(x->expected_to_fail);
  assert_int_equal(x->verdict, RPT_FAIL);
  assert_int_equal(rpt_run_outcome(x), RPT_PASS);
  assert_true(isnan(x->faults[0].end_s));
  free_runs(r, NFIX);
}

static void test_load_aborted(void **state) {
  (void)state;
  rpt_run_t r;
  assert_int_equal(rpt_load_run(DATA "/aborted", &r, NULL, 0), 0);
  assert_true(r.aborted);
  assert_false(r.has_run_json);
  assert_false(r.has_verdicts);
  assert_int_equal(rpt_run_outcome(&r), RPT_ERROR);
  assert_string_equal(rpt_run_name(&r), "aborted"); /* the directory's name */
  assert_int_equal(r.n_rows, 151);                  /* the cut last line is dropped */
  assert_int_equal(r.rows_dropped, 1);
  assert_true(rpt_column(&r, "rpm") < 0);
  assert_true(rpt_column(&r, "depth_m") >= 0);
  /* the fault comes from the events, still on at the end */
  assert_int_equal(r.n_faults, 1);
  assert_string_equal(r.faults[0].name, "fault 7");
  assert_true(isnan(r.faults[0].end_s));
  int truncated = 0;
  for (size_t i = 0; i < r.n_notes; i++)
    truncated |= strstr(r.notes[i], "truncated") != NULL;
  assert_true(truncated);
  assert_string_equal(r.scenario_title, "");
  rpt_free_run(&r);
}

static void test_load_errors(void **state) {
  (void)state;
  rpt_run_t r;
  char err[128];
  assert_int_equal(rpt_load_run(DATA "/no-such-run", &r, err, sizeof err), RPT_ENOENT);
  assert_non_null(strstr(err, "no-such-run"));
  rpt_free_run(&r);
  assert_int_equal(rpt_load_run(NULL, &r, err, sizeof err), RPT_EINVAL);
  assert_int_equal(rpt_write_junit(NULL, &r, 1), RPT_EINVAL);
  assert_string_equal(rpt_strerror(RPT_ENOENT), "run directory not found");
}

/* ---- JUnit ---- */

static void test_junit_fixtures(void **state) {
  (void)state;
  rpt_run_t r[NFIX];
  load_fixtures(r);
  char path[128];
  snprintf(path, sizeof path, "%s/junit.xml", tmpdir);
  write_to(path, 1, r, NFIX);
  char *x = slurp(path, NULL);
  /* pass 3 tests; fail 4 (1 failure, 1 error: not evaluated); xfail 2 (0 failures);
   * aborted: the testcase "run" with an error */
  assert_non_null(
      strstr(x, "<testsuites name=\"hugbench\" tests=\"10\" failures=\"1\" errors=\"2\""));
  assert_non_null(
      strstr(x, "<testsuite name=\"SCN-DIVE-35\" tests=\"3\" failures=\"0\" errors=\"0\""));
  assert_non_null(
      strstr(x, "<testsuite name=\"SCN-SHIFTER-STUCK\" tests=\"4\" failures=\"1\" errors=\"1\""));
  assert_non_null(
      strstr(x, "<testsuite name=\"SCN-LEAK-NEGATIVE\" tests=\"2\" failures=\"0\" errors=\"0\""));
  assert_non_null(strstr(x, "<testsuite name=\"aborted\" tests=\"1\" failures=\"0\" errors=\"1\""));
  assert_int_equal(count(x, "<testsuite "), 4);
  assert_int_equal(count(x, "<testcase "), 10);
  assert_int_equal(count(x, "<failure "), 1);
  assert_int_equal(count(x, "<error "), 2);
  assert_non_null(strstr(x, "<testcase name=\"shifter_tracks\" classname=\"SCN-SHIFTER-STUCK\""));
  assert_non_null(strstr(
      x, "<failure message=\"expected |cmd - fb| &lt;= 3 mm, actual 25.0 mm at t = 201.000 s\""));
  assert_non_null(strstr(x, "<error message=\"run aborted: no run.json\""));
  assert_non_null(strstr(x, "expected to fail, and it failed: counted as a pass"));
  assert_non_null(strstr(x, "<property name=\"requirement\" value=\"REQ-FAULT-004\"/>"));
  free(x);
  if (!have_xmllint()) {
    print_message("xmllint not installed: schema validation skipped\n");
  } else {
    assert_int_equal(xmllint(path, 1), 0);
  }
  free_runs(r, NFIX);
}

/* A scenario that never ran (an interrupted suite): skipped in JUnit, with
 * the reason, counted in the totals' tests; NOT RUN in the HTML. */
static void test_not_run(void **state) {
  (void)state;
  rpt_run_t r[2];
  char err[256];
  assert_int_equal(rpt_load_run(DATA "/pass", &r[0], err, sizeof err), 0);
  assert_int_equal(rpt_not_run("out/SCN-B", "SCN-B", "B & <b>", "the suite was interrupted", &r[1]),
                   0);
  assert_int_equal(rpt_run_outcome(&r[1]), RPT_ERROR); /* never a pass */
  char path[128];
  snprintf(path, sizeof path, "%s/not-run.xml", tmpdir);
  write_to(path, 1, r, 2);
  char *x = slurp(path, NULL);
  assert_non_null(
      strstr(x, "<testsuites name=\"hugbench\" tests=\"4\" failures=\"0\" errors=\"0\""));
  assert_non_null(
      strstr(x, "<testsuite name=\"SCN-B\" tests=\"1\" failures=\"0\" errors=\"0\" skipped=\"1\""));
  assert_non_null(strstr(x, "<testcase name=\"run\" classname=\"SCN-B\" time=\"0.000\">\n"
                            "      <skipped message=\"not run: the suite was interrupted\"/>"));
  assert_non_null(strstr(x, "<property name=\"scenario_title\" value=\"B &amp; &lt;b&gt;\"/>"));
  assert_non_null(strstr(x, "outcome: NOT RUN"));
  /* times in wall seconds (run.json loop_wall_s), the simulated time a
   * property; every testcase names the scenario's requirements */
  assert_non_null(strstr(x, "time=\"2.500\">\n    <properties>"));
  assert_non_null(strstr(x, "<property name=\"simulated_s\" value=\"400.000\"/>"));
  assert_non_null(strstr(x, "\nrequirements: REQ-GLIDE-001 REQ-GLIDE-002</system-out>"));
  free(x);
  if (have_xmllint()) assert_int_equal(xmllint(path, 1), 0);
  snprintf(path, sizeof path, "%s/not-run.html", tmpdir);
  write_to(path, 0, r, 2);
  char *h = slurp(path, NULL);
  assert_non_null(strstr(h, "2 runs: 1 pass, 0 fail, 0 error, 1 not run."));
  assert_non_null(strstr(h, "<td class=\"error\">NOT RUN</td>"));
  assert_non_null(strstr(h, "not run: the suite was interrupted"));
  free(h);
  if (have_xmllint()) assert_int_equal(xmllint(path, 0), 0);
  free_runs(r, 2);
}

/* ---- HTML ---- */

static void check_html_common(const char *h) {
  assert_null(strstr(h, "http://"));
  assert_null(strstr(h, "https://"));
  assert_null(strstr(h, "<script"));
  assert_null(strstr(h, "<link"));
  assert_null(strstr(h, "<img"));
  assert_null(strstr(h, "src="));
}

static void test_html_fixtures(void **state) {
  (void)state;
  rpt_run_t r[NFIX];
  load_fixtures(r);
  char path[128];
  snprintf(path, sizeof path, "%s/report.html", tmpdir);
  write_to(path, 0, r, NFIX);
  char *h = slurp(path, NULL);
  check_html_common(h);
  /* 7 plots per run (the fixtures have no roll, heading, rudder or
   * position columns); the aborted one has no thruster columns; the failed
   * one has a plot of its own for its check on the watchdog */
  assert_int_equal(count(h, "<svg"), 7 + 8 + 7 + 6);
  assert_int_equal(count(h, "</svg>"), 28);
  assert_int_equal(count(h, "data-signals=\"watchdog\""), 1);
  /* every band is labelled in text at the band */
  assert_int_equal(count(h, "<rect class=\"band\""), count(h, "<text class=\"band-label\""));
  assert_int_equal(count(h, "<section "), 4);
  assert_non_null(strstr(h, "REQ-GLIDE-001"));
  assert_non_null(strstr(h, "PASS (failed as expected)"));
  assert_non_null(strstr(h, "ERROR (aborted)"));
  assert_non_null(strstr(h, "p99 48.0 &#181;s"));
  assert_int_equal(count(h, "class=\"fault\""),
                   8 + 7 + 6); /* fail, xfail, aborted shade their faults */
  assert_true(count(h, "class=\"band\"") >= 4);
  assert_non_null(strstr(h, "|cmd - fb| &lt;= 3 mm"));
  free(h);
  if (have_xmllint())
    assert_int_equal(xmllint(path, 0), 0);
  else
    print_message("xmllint not installed: well-formedness check skipped\n");
  /* a copy for looking at (HUG_REPORT_HTML=path) */
  const char *keep = getenv("HUG_REPORT_HTML");
  if (keep && keep[0]) write_to(keep, 0, r, NFIX);
  free_runs(r, NFIX);
}

/* ---- hostile input ---- */

static void put_file(const char *dir, const char *name, const char *text) {
  char p[256];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  FILE *f = fopen(p, "w");
  assert_non_null(f);
  fputs(text, f);
  assert_int_equal(fclose(f), 0);
}

#define EVIL "<script>alert(1)</script> & \\\"q\\\" 'a' ]]> \\u0001\\u001b\\u007f"

static void test_hostile(void **state) {
  (void)state;
  char dir[128];
  snprintf(dir, sizeof dir, "%s/hostile", tmpdir);
  assert_int_equal(mkdir(dir, 0755), 0);
  /* a 100 kB description */
  size_t big = 100 * 1024;
  char *desc = malloc(big + 1);
  assert_non_null(desc);
  for (size_t i = 0; i < big; i++)
    desc[i] = "<&>\"'x"[i % 6];
  desc[big] = '\0';
  size_t vcap = big * 2 + 4096;
  char *v = malloc(vcap);
  assert_non_null(v);
  /* the JSON text: quotes are escaped for JSON */
  char *jdesc = malloc(big * 2 + 1), *q = jdesc;
  assert_non_null(jdesc);
  for (size_t i = 0; i < big; i++) {
    if (desc[i] == '"') *q++ = '\\';
    *q++ = desc[i];
  }
  *q = '\0';
  snprintf(
      v, vcap,
      "{\"scenario\": \"" EVIL
      "\", \"expected_to_fail\": false, \"verdict\": \"fail\", \"checks\": ["
      "{\"id\": \"" EVIL "\", \"description\": \"%s\", \"kind\": \"max\", \"signal\": \"depth_m\","
      " \"expected\": \"" EVIL "\", \"actual\": \"" EVIL "\", \"verdict\": \"fail\", \"t_s\": 3.0,"
      " \"band\": [0, 1e300], \"window\": null},"
      "{\"id\": \"weird\", \"verdict\": \"maybe\"}, 17]}",
      jdesc);
  put_file(dir, "verdicts.json", v);
  put_file(dir, "run.json",
           "{\"scenario_id\": \"" EVIL "\", \"scenario_title\": \"" EVIL
           "\", \"requirements\": [\"" EVIL
           "\", 5], \"complete\": true, \"seed\": \"x\", \"vehicle\": 3, \"loop\": \"no\","
           " \"faults\": [{\"name\": \"" EVIL
           "\", \"start_s\": 1.5, \"end_s\": 2.5}, {\"name\": 1}]}\n");
  put_file(dir, "events.csv",
           "t_s,event,a,b,name,future\n1.0,<b>&amp;,1,2,\xff\xfe bad utf8 \x01 "
           "<i>,x\nnot-a-number,x,1,1\n");
  /* 5000 rows, so the plots are decimated; a spike must survive */
  char tp[256];
  snprintf(tp, sizeof tp, "%s/telemetry.csv", dir);
  FILE *f = fopen(tp, "w");
  assert_non_null(f);
  fputs("t_s,depth_m,cmd_ballast_cc,<evil>&col\n", f);
  for (int i = 0; i < 5000; i++)
    fprintf(f, "%.2f,%s,%d,1\n", i * 0.01, i == 2500 ? "500" : i == 10 ? "" : "1.0", i % 7);
  fputs("50.00,1.0,x,1\n", f); /* not a number: dropped */
  assert_int_equal(fclose(f), 0);
  free(jdesc);
  free(desc);
  free(v);

  rpt_run_t r;
  char err[128];
  assert_int_equal(rpt_load_run(dir, &r, err, sizeof err), 0);
  assert_int_equal(r.n_rows, 5000);
  assert_int_equal(r.rows_dropped, 1);
  assert_true(isnan(r.data[10 * r.n_cols + 1]));
  assert_int_equal(r.n_checks, 2);
  assert_int_equal(r.checks[1].verdict, RPT_NOT_EVALUATED);
  assert_int_equal(strlen(r.checks[0].description), big);
  assert_int_equal(r.n_events, 1);
  assert_int_equal(r.n_requirements, 1);
  assert_int_equal(r.n_faults, 1);
  assert_false(r.has_loop);

  char jp[160], hp[160];
  snprintf(jp, sizeof jp, "%s/hostile.xml", tmpdir);
  snprintf(hp, sizeof hp, "%s/hostile.html", tmpdir);
  write_to(jp, 1, &r, 1);
  write_to(hp, 0, &r, 1);
  size_t jl, hl;
  char *j = slurp(jp, &jl), *h = slurp(hp, &hl);
  for (int k = 0; k < 2; k++) {
    const char *s = k ? h : j;
    assert_null(strstr(s, "<script"));
    assert_null(strstr(s, "<b>&amp;"));
    assert_null(strstr(s, "<evil>"));
    assert_null(strstr(s, "<i>"));
    assert_non_null(
        strstr(s, "&lt;script&gt;alert(1)&lt;/script&gt; &amp; &quot;q&quot; &#39;a&#39; ]]&gt;"));
    assert_non_null(strstr(s, "[truncated, 102400 bytes]"));
    /* no control characters except tab and newline */
    for (const char *p = s; *p; p++)
      assert_true((unsigned char)*p >= 0x20 || *p == '\n' || *p == '\t');
  }
  assert_true(jl < 64 * 1024);
  assert_true(hl < 256 * 1024);
  check_html_common(h);
  assert_int_equal(count(h, "<svg"), 2); /* depth, ballast (command only) */
  assert_non_null(strstr(h, "feedback (no data)"));
  /* every line has at most RPT_MAX_PLOT_POINTS points; the spike is kept */
  for (const char *p = strstr(h, "<path "); p; p = strstr(p + 1, "<path ")) {
    const char *d = strstr(p, " d=\""), *e = d ? strchr(d + 4, '"') : NULL;
    assert_non_null(e);
    size_t pts = 0;
    for (const char *c = d + 4; c < e; c++)
      pts += *c == 'M' || *c == 'L';
    assert_true(pts > 100);
    assert_true(pts <= RPT_MAX_PLOT_POINTS);
  }
  free(j);
  free(h);
  if (have_xmllint()) {
    assert_int_equal(xmllint(jp, 1), 0);
    assert_int_equal(xmllint(hp, 0), 0);
  }
  rpt_free_run(&r);
}

static int setup(void **state) {
  (void)state;
  snprintf(tmpdir, sizeof tmpdir, "/tmp/hug-rpt-XXXXXX");
  return mkdtemp(tmpdir) ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
  return system(cmd) == 0 ? 0 : -1;
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_load_pass),      cmocka_unit_test(test_load_fail_and_xfail),
      cmocka_unit_test(test_load_aborted),   cmocka_unit_test(test_load_errors),
      cmocka_unit_test(test_junit_fixtures), cmocka_unit_test(test_html_fixtures),
      cmocka_unit_test(test_hostile),        cmocka_unit_test(test_not_run),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
