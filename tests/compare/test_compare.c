/* hug_reports' comparison (hug/rpt_compare.h): tolerances, alignment of
 * signals sampled at other rates, none against a value, strict loading. */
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

#include "hug/rpt_compare.h"

static char tmp[64];

static void put(const char *dir, const char *name, const char *text) {
  char p[256];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  FILE *f = fopen(p, "w");
  assert_non_null(f);
  fputs(text, f);
  assert_int_equal(fclose(f), 0);
}

/* A run directory with depth = 0.5 (t + lead) and speed = 0.3 m/s, one row
 * every dt seconds from dt to 100 s, and a "surfaced" event at t_surf (< 0:
 * none). */
static void make_run(const char *name, double dt, double t_surf, double lead, char *dir) {
  snprintf(dir, 128, "%s/%s", tmp, name);
  assert_int_equal(mkdir(dir, 0777), 0);
  put(dir, "run.json", "{\"scenario_id\": \"synthetic\", \"complete\": true}\n");
  put(dir, "verdicts.json",
      "{\"scenario\": \"synthetic\", \"verdict\": \"pass\", \"checks\": "
      "[{\"id\": \"c1\", \"verdict\": \"pass\"}]}\n");
  char ev[128];
  if (t_surf >= 0)
    snprintf(ev, sizeof ev, "t_s,event,a,b\n%.3f,surfaced,0,0\n", t_surf);
  else
    snprintf(ev, sizeof ev, "t_s,event,a,b\n");
  put(dir, "events.csv", ev);
  char p[256];
  snprintf(p, sizeof p, "%s/telemetry.csv", dir);
  FILE *f = fopen(p, "w");
  assert_non_null(f);
  fputs("t_s,depth_m,pitch_deg,speed_m_s,ballast_cc\n", f);
  long n = lround(100.0 / dt);
  for (long i = 1; i <= n; i++) {
    double t = (double)i * dt;
    fprintf(f, "%.3f,%.6f,0,0.3,-450\n", t, 0.5 * (t + lead));
  }
  assert_int_equal(fclose(f), 0);
}

/* Two synthetic runs (make_run), loaded strictly with their metrics, and
 * the default options. */
typedef struct {
  rpt_run_t a, b;
  rpt_metrics_t ma, mb;
  rpt_cmp_opts_t o;
  rpt_cmp_t c;
  char db[128];
} pair_t;

static void load_pair(pair_t *p, const char *na, double dta, double surfa, const char *nb,
                      double dtb, double surfb) {
  char da[128], err[512];
  memset(p, 0, sizeof *p);
  rpt_cmp_opts_default(&p->o);
  make_run(na, dta, surfa, 0.0, da);
  make_run(nb, dtb, surfb, 0.0, p->db);
  assert_int_equal(rpt_cmp_load(da, &p->a, &p->ma, err, sizeof err), 0);
  assert_int_equal(rpt_cmp_load(p->db, &p->b, &p->mb, err, sizeof err), 0);
}

static int setup(void **state) {
  (void)state;
  snprintf(tmp, sizeof tmp, "/tmp/test_compare.XXXXXX");
  return mkdtemp(tmp) ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
  return system(cmd) == 0 ? 0 : -1;
}

static const rpt_cmp_row_t *row(const rpt_cmp_t *c, const char *name) {
  for (size_t i = 0; i < c->n_rows; i++)
    if (!strcmp(c->rows[i].name, name)) return &c->rows[i];
  fail_msg("no row %s", name);
  static const rpt_cmp_row_t none; /* not reached: fail_msg ends the test */
  return &none;
}

static void test_tolerances(void **state) {
  (void)state;
  rpt_tol_t t;
  char err[256];
  assert_int_equal(rpt_tol_parse("max_depth=0.5", &t, err, sizeof err), 0);
  assert_string_equal(t.name, "max_depth");
  assert_false(t.is_rel);
  assert_true(t.value == 0.5);
  assert_int_equal(rpt_tol_parse("dive_horizontal_speed=2%", &t, err, sizeof err), 0);
  assert_true(t.is_rel);
  assert_true(fabs(t.value - 0.02) < 1e-15);
  assert_int_equal(rpt_tol_parse("max_depth=-1", &t, err, sizeof err), RPT_EFORMAT);
  assert_int_equal(rpt_tol_parse("=1", &t, err, sizeof err), RPT_EFORMAT);
  assert_int_equal(rpt_tol_parse("max_depth", &t, err, sizeof err), RPT_EFORMAT);
  assert_int_equal(rpt_tol_parse("max_depth=1x", &t, err, sizeof err), RPT_EFORMAT);
  /* a file: comments, blank lines; an error names the line and leaves o as it was */
  char p[128];
  snprintf(p, sizeof p, "%s/tol.txt", tmp);
  FILE *f = fopen(p, "w");
  assert_non_null(f);
  fputs("# tolerances\n\nmax_depth=1 # m\ntime_to_surface = 3\nbad line\n", f);
  fclose(f);
  rpt_cmp_opts_t o;
  rpt_cmp_opts_default(&o);
  assert_int_equal(rpt_tol_load(p, &o, err, sizeof err), RPT_EFORMAT);
  assert_non_null(strstr(err, "tol.txt:5:"));
  assert_int_equal(o.n_tols, 0);
  f = fopen(p, "w");
  fputs("# tolerances\n\nmax_depth=1 # m\ntime_to_surface = 3\n", f);
  fclose(f);
  assert_int_equal(rpt_tol_load(p, &o, err, sizeof err), 0);
  assert_int_equal(o.n_tols, 2);
  assert_string_equal(o.tols[1].name, "time_to_surface");
  snprintf(p, sizeof p, "%s/none.txt", tmp);
  assert_int_equal(rpt_tol_load(p, &o, err, sizeof err), RPT_ENOENT);
}

/* The same motion sampled at 10 Hz and at 1 Hz: compared at the 1 Hz times,
 * the 10 Hz run interpolated, whichever side is the sparse one. */
static void test_alignment(void **state) {
  (void)state;
  char err[512];
  static pair_t P;
  load_pair(&P, "fast", 0.1, 50.0, "slow", 1.0, 50.0);
  for (int side = 0; side < 2; side++) {
    assert_int_equal(side ? rpt_compare(&P.b, &P.mb, &P.a, &P.ma, &P.o, &P.c, err, sizeof err)
                          : rpt_compare(&P.a, &P.ma, &P.b, &P.mb, &P.o, &P.c, err, sizeof err),
                     0);
    assert_int_equal(P.c.signals[0].points, 100); /* the sparse run's times, 1 .. 100 s */
    assert_true(P.c.signals[0].t0 == 1.0 && P.c.signals[0].t1 == 100.0);
    assert_true(row(&P.c, "depth.max_diff")->b < 1e-9);
    assert_int_equal(row(&P.c, "time_to_surface")->state, RPT_CMP_EQUAL);
    assert_int_not_equal(P.c.verdict, RPT_CMP_DIFFERS);
    rpt_cmp_free(&P.c);
  }
  /* B 0.05 s ahead: 0.5 m/s * 0.05 s = 0.025 m at every common time */
  rpt_free_run(&P.b);
  char dc[128];
  make_run("shifted", 1.0, 50.0, 0.05, dc);
  assert_int_equal(rpt_cmp_load(dc, &P.b, &P.mb, err, sizeof err), 0);
  assert_int_equal(rpt_compare(&P.a, &P.ma, &P.b, &P.mb, &P.o, &P.c, err, sizeof err), 0);
  const rpt_cmp_row_t *w = row(&P.c, "depth.max_diff");
  assert_true(fabs(w->b - 0.025) < 1e-9);
  assert_int_equal(w->state, RPT_CMP_WITHIN); /* default 0.5 m */
  rpt_cmp_free(&P.c);
  P.o.tols[P.o.n_tols++] = (rpt_tol_t){"depth.max_diff", 0, 0.01};
  assert_int_equal(rpt_compare(&P.a, &P.ma, &P.b, &P.mb, &P.o, &P.c, err, sizeof err), 0);
  assert_int_equal(row(&P.c, "depth.max_diff")->state, RPT_CMP_DIFFERS);
  assert_int_equal(P.c.verdict, RPT_CMP_DIFFERS);
  assert_non_null(strstr(P.c.out_names, "depth.max_diff"));
  rpt_cmp_free(&P.c);
  rpt_free_run(&P.a);
  rpt_free_run(&P.b);
}

/* A value in one run only differs; none in both is equal. */
static void test_none(void **state) {
  (void)state;
  char err[512];
  static pair_t P;
  load_pair(&P, "surfaced", 1.0, 40.0, "never", 1.0, -1.0);
  assert_true(P.ma.has[RPT_M_TIME_TO_SURFACE] && !P.mb.has[RPT_M_TIME_TO_SURFACE]);
  assert_int_equal(rpt_compare(&P.a, &P.ma, &P.b, &P.mb, &P.o, &P.c, err, sizeof err), 0);
  assert_int_equal(row(&P.c, "time_to_surface")->state, RPT_CMP_DIFFERS);
  assert_int_equal(row(&P.c, "climb_horizontal_speed")->state, RPT_CMP_EQUAL); /* none, none */
  assert_string_equal(P.c.out_names, "time_to_surface");
  rpt_cmp_free(&P.c);
  rpt_free_run(&P.a);
  rpt_free_run(&P.b);
  /* strict: no events.csv is an error naming it */
  char p[256];
  snprintf(p, sizeof p, "%s/events.csv", P.db);
  assert_int_equal(unlink(p), 0);
  assert_int_equal(rpt_cmp_load(P.db, &P.b, &P.mb, err, sizeof err), RPT_ENOENT);
  assert_non_null(strstr(err, "never/events.csv: missing"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_tolerances),
      cmocka_unit_test(test_alignment),
      cmocka_unit_test(test_none),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
