/* The campaign report (rpt_write_campaign_html) from a campaign.json of the
 * shape `hugbench campaign` writes (fixtures/campaigns/README.md): its
 * sections, the failing runs with their commands, a histogram per metric, a
 * scatter per metric and dispersed parameter (none for a grid), the worst
 * runs; well-formed; and the errors for a missing, malformed, non-campaign
 * file and a FIFO (refused, not waited on). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hug/rpt.h"
#include "hug/rpt_campaign.h"

static char dir[] = "/tmp/hug-camprep.XXXXXX";

static void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  assert_int_equal(fclose(f), 0);
}

static char *slurp(const char *path) {
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  static char buf[1 << 20];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[n] = '\0';
  return buf;
}

static int count(const char *s, const char *what) {
  int n = 0;
  for (const char *p = s; (p = strstr(p, what)) != NULL; p += strlen(what))
    n++;
  return n;
}

/* 12 runs over a grid of densities and a uniform axial drag: the steady
 * speed falls with drag; run 3 fails a check, run 7 broke. */
static void make_campaign(const char *path) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(
      "{\"campaign\": {\"file\": \"demo.yaml\", \"id\": \"demo\", \"seed\": 7, \"samples\": 6,"
      " \"runs\": 12, \"scenarios\": [{\"id\": \"dive\", \"path\": \"dive.yaml\"}],"
      " \"parameters\": [{\"key\": \"environment.density\", \"kind\": \"grid\", \"values\": [998, "
      "1025]},"
      " {\"key\": \"vehicle.hull_hydrodynamics.cd_axial\", \"kind\": \"uniform\", \"lo\": \"*0.8\","
      " \"hi\": \"*1.2\", \"factor\": true}]},\n \"runs\": [\n",
      f);
  for (int i = 0; i < 12; i++) {
    double cd = 0.08 + 0.004 * i, speed = 0.9 - 2.0 * (cd - 0.08);
    const char *verdict = i == 3 ? "fail" : i == 7 ? "error" : "pass";
    fprintf(
        f,
        "%s{\"id\": \"dive-%04d\", \"index\": %d, \"scenario\": \"dive\", \"seed\": %d,"
        " \"values\": [{\"key\": \"environment.density\", \"set\": \"%d\", \"si\": %d},"
        " {\"key\": \"vehicle.hull_hydrodynamics.cd_axial\", \"set\": \"*%.3f\", \"si\": %.4f}],"
        " \"command\": \"hugbench test dive.yaml --seed %d --set 'x=%d'\","
        " \"dir\": \"runs/dive-%04d/dive\", \"verdict\": \"%s\", \"reason\": %s,",
        i ? ",\n" : "", i, i, 100 + i, i < 6 ? 998 : 1025, i < 6 ? 998 : 1025, 0.8 + 0.03 * i, cd,
        100 + i, i, i, verdict, i == 7 ? "\"hugbench test died by SIGSEGV (signal 11)\"" : "null");
    if (i == 7)
      fputs(" \"metrics\": null, \"checks\": []}", f);
    else
      fprintf(f,
              " \"metrics\": {\"max_depth_m\": %.2f, \"steady_path_angle_deg\": %.2f,"
              " \"steady_horizontal_m_s\": %.4f, \"steady_rows\": 40, \"energy_used_wh\": %.3f,"
              " \"time_to_surface_s\": %s, \"controller_faults\": 0},"
              " \"checks\": [{\"id\": \"max-depth\", \"verdict\": \"%s\"},"
              " {\"id\": \"mission-done\", \"verdict\": \"pass\"}]}",
              200.0 + i, -35.0 + 0.1 * i, speed, 5.0 + 0.1 * i, i == 5 ? "null" : "1400.5",
              i == 3 ? "fail" : "pass");
  }
  fputs("],\n \"pass_rates\": {\"scenarios\": {\"dive\": {\"runs\": 12, \"pass\": 10, \"fail\": 1,"
        " \"error\": 1, \"missing\": 0, \"pass_rate\": 0.8333}},"
        " \"checks\": {\"dive/max-depth\": {\"runs\": 11, \"pass\": 10, \"fail\": 1, \"error\": 0,"
        " \"pass_rate\": 0.909}, \"dive/mission-done\": {\"runs\": 11, \"pass\": 11, \"fail\": 0,"
        " \"error\": 0, \"pass_rate\": 1.0}}},\n"
        " \"totals\": {\"runs\": 12, \"pass\": 10, \"fail\": 1, \"error\": 1}}\n",
        f);
  assert_int_equal(fclose(f), 0);
}

static void test_report(void **state) {
  (void)state;
  char in[128], out[128];
  snprintf(in, sizeof in, "%s/campaign.json", dir);
  snprintf(out, sizeof out, "%s/report.html", dir);
  make_campaign(in);
  FILE *f = fopen(out, "w");
  char err[256];
  assert_int_equal(rpt_write_campaign_html(f, in, err, sizeof err), 0);
  assert_int_equal(fclose(f), 0);
  const char *h = slurp(out);
  assert_non_null(strstr(h, "<h1>Campaign demo <span style=\"color:#c62828\">FAIL</span></h1>"));
  assert_non_null(strstr(h, "12 runs: 10 passed, 1 failed, 1 broke or missing."));
  /* the failing runs come first, with why, parameters and command */
  const char *fail = strstr(h, "<h2>Failing runs</h2>"), *rates = strstr(h, "<h2>Pass rates</h2>");
  assert_non_null(fail);
  assert_non_null(rates);
  assert_true(fail < rates);
  const char *r3 = strstr(h, "<td>dive-0003</td>"), *r7 = strstr(h, "<td>dive-0007</td>");
  assert_true(r3 && r3 < rates && r7 && r7 < rates);
  assert_non_null(strstr(r3, "max-depth (fail)"));
  assert_non_null(
      strstr(r3, "environment.density=998; vehicle.hull_hydrodynamics.cd_axial=*0.890"));
  assert_non_null(
      strstr(r3, "<code>hugbench test dive.yaml --seed 103 --set &#39;x=3&#39;</code>"));
  assert_non_null(strstr(r7, "hugbench test died by SIGSEGV (signal 11)"));
  const char *r4 = strstr(fail, "<td>dive-0004</td>");
  assert_true(r4 == NULL || r4 > rates); /* a run that passed is not among the failing */
  /* pass rates, the lowest first */
  const char *c1 = strstr(h, "<td>dive/max-depth</td>"),
             *c2 = strstr(h, "<td>dive/mission-done</td>");
  assert_true(c1 && c2 && c1 < c2);
  assert_non_null(strstr(h, "83.3 %"));
  /* a histogram per metric, counting the runs that have it */
  assert_non_null(strstr(h, "<title>maximum depth (m): 11 of 12 runs</title>"));
  assert_non_null(strstr(h, "<title>time to surface (s): 10 of 12 runs</title>"));
  assert_non_null(strstr(h, "<title>controller faults (bits): 11 of 12 runs</title>"));
  assert_int_equal(count(h, " of 12 runs</title>"), 6);
  /* a scatter per metric and dispersed parameter; none for the grid */
  assert_int_equal(count(h, " against vehicle.hull_hydrodynamics.cd_axial</title>"), 6);
  assert_int_equal(count(h, " against environment.density</title>"), 0);
  assert_int_equal(count(h, "<circle "), 6 * 11 - 1); /* 11 runs with metrics, one never surfaced */
  /* the worst runs: the slowest is the last (most drag) */
  const char *worst = strstr(h, "<h2>Worst runs</h2>");
  assert_non_null(worst);
  const char *slow = strstr(worst, "steady horizontal speed 0.812 m/s");
  assert_non_null(slow);
  assert_non_null(strstr(slow - 300, "dive-0011"));
  if (system("command -v xmllint >/dev/null 2>&1") == 0) {
    char cmd[300];
    snprintf(cmd, sizeof cmd, "xmllint --noout --nonet '%s'", out);
    assert_int_equal(system(cmd), 0);
  }
}

static void test_errors(void **state) {
  (void)state;
  char p[128], err[256];
  FILE *f = tmpfile();
  assert_non_null(f);
  snprintf(p, sizeof p, "%s/none.json", dir);
  assert_int_equal(rpt_write_campaign_html(f, p, err, sizeof err), RPT_ENOENT);
  assert_non_null(strstr(err, "none.json: cannot open: No such file"));
  snprintf(p, sizeof p, "%s/bad.json", dir);
  write_file(p, "{\"campaign\": {},\n \"runs\": [1, }\n");
  assert_int_equal(rpt_write_campaign_html(f, p, err, sizeof err), RPT_EFORMAT);
  assert_non_null(strstr(err, "bad.json:2:"));
  snprintf(p, sizeof p, "%s/run.json", dir);
  write_file(p, "{\"scenario_id\": \"x\"}");
  assert_int_equal(rpt_write_campaign_html(f, p, err, sizeof err), RPT_EFORMAT);
  assert_non_null(strstr(err, "not a campaign.json"));
  snprintf(p, sizeof p, "%s/fifo.json", dir);
  assert_int_equal(mkfifo(p, 0600), 0);
  assert_int_equal(rpt_write_campaign_html(f, p, err, sizeof err), RPT_EFORMAT);
  assert_non_null(strstr(err, "fifo.json: not a regular file"));
  assert_int_equal(rpt_write_campaign_html(NULL, p, err, sizeof err), RPT_EINVAL);
  fclose(f);
}

int main(void) {
  if (!mkdtemp(dir)) return 1;
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_report), cmocka_unit_test(test_errors)};
  int rc = cmocka_run_group_tests(tests, NULL, NULL);
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0) rc = rc ? rc : 1;
  return rc;
}
