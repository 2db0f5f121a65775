/* Runs made one after the other in one process (bench/run as a library):
 * short lockstep runs with the reference controller in process, each with
 * its own options, record and stop token.  Two runs of the same options
 * both complete, each into its own run directory, with the same telemetry
 * (the same seed) and the first record left as it was; a run whose token
 * asks it to stop is cut short (its record says so, its summary quotes the
 * caller's code for the outcome) and the next run, with a token of its
 * own, is not. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../test_support.h"
#include "hug/bench_session.h"
#include "hug/refctl_args.h"
#include "test_support_run.h"

#define RUN_SECONDS 20.0

/* The options of a short glide: lockstep, the in-process bus and
 * controller, no DDS; into dir. */
static void glide_opts(bench_session_opts_t *o, const char *dir) {
  char why[256];
  bench_session_opts_default(o);
  o->out = dir;
  o->vehicle = HUG_FILE;
  o->lockstep = 1;
  o->bus = SES_BUS_MEMORY;
  o->ctrl = SES_CTRL_INPROC;
  o->duration = RUN_SECONDS;
  o->dds = 0;
  if (refctl_args_parse("--mission glide --depth 20", REFCTL_MODE_GLIDE, 0, &o->ctl_cfg, why,
                        sizeof why) != 0)
    fail_msg("%s", why);
}

static char *must_read(const char *dir, const char *name, size_t *len) {
  char *s = run_slurp(dir, name, len);
  if (!s) fail_msg("%s/%s cannot be read", dir, name);
  return s;
}

static int rows(const char *csv) {
  int n = 0;
  for (const char *p = csv; *p; p++)
    n += *p == '\n';
  return n;
}

static void test_two_runs(void **state) {
  (void)state;
  char root[512], a[600], b[600], err[2048];
  assert_int_equal(run_tmpdir(root, sizeof root), 0);
  snprintf(a, sizeof a, "%s/a", root);
  snprintf(b, sizeof b, "%s/b", root);
  static bench_session_opts_t oa, ob;
  bench_session_result_t ra, rb;
  glide_opts(&oa, a);
  glide_opts(&ob, b);
  assert_int_equal(bench_session_run(&oa, &ra, err, sizeof err), SES_OK);
  assert_string_equal(err, "");
  assert_int_equal(ra.status, SES_OK);
  size_t la, lb;
  char *ta = must_read(a, "telemetry.csv", &la), *ja = must_read(a, "run.json", NULL);
  assert_int_equal(bench_session_run(&ob, &rb, err, sizeof err), SES_OK);
  assert_string_equal(err, "");
  assert_int_equal(rb.status, SES_OK);
  assert_int_equal(rb.stop_signal, 0);
  assert_true(ra.simulated >= RUN_SECONDS - 0.01 && rb.simulated >= RUN_SECONDS - 0.01);
  /* both complete, each in its own directory */
  char *tb = must_read(b, "telemetry.csv", &lb), *jb = must_read(b, "run.json", NULL);
  assert_non_null(strstr(ja, "\"complete\": true"));
  assert_non_null(strstr(jb, "\"complete\": true"));
  /* at 10 rows a second, and the header */
  assert_true(rows(ta) >= (int)(RUN_SECONDS * 10));
  /* the same options and seed: the same telemetry, row for row */
  assert_int_equal(la, lb);
  assert_memory_equal(ta, tb, la);
  /* the first record is as the first run left it */
  size_t la2;
  char *ta2 = must_read(a, "telemetry.csv", &la2);
  assert_int_equal(la, la2);
  assert_memory_equal(ta, ta2, la);
  free(ta);
  free(tb);
  free(ta2);
  free(ja);
  free(jb);
}

static int test_code(int status, int sig) {
  return status == SES_EINTR ? 200 + sig : 100 - status;
}

/* A run whose stop token is set is cut short; the next run, with its own
 * token, goes to its end (the token is the run's, not the process's). */
static void test_stop_token(void **state) {
  (void)state;
  char root[512], a[600], b[600], c[600], err[2048];
  assert_int_equal(run_tmpdir(root, sizeof root), 0);
  snprintf(a, sizeof a, "%s/stopped", root);
  snprintf(b, sizeof b, "%s/after", root);
  snprintf(c, sizeof c, "%s/uncoded", root);
  static bench_session_opts_t o;
  static _Atomic int stop_a = SIGTERM, stop_b = 0;
  bench_session_result_t r;
  glide_opts(&o, a);
  o.stop = &stop_a;
  o.code = test_code;
  assert_int_equal(bench_session_run(&o, &r, err, sizeof err), SES_EINTR);
  assert_int_equal(r.status, SES_EINTR);
  assert_int_equal(r.stop_signal, SIGTERM);
  assert_true(r.simulated < RUN_SECONDS);
  char *j = must_read(a, "run.json", NULL), *s = must_read(a, "summary.txt", NULL);
  assert_non_null(strstr(j, "\"complete\": false"));
  assert_non_null(strstr(j, "\"end_reason\": \"interrupted\""));
  assert_non_null(strstr(s, "INTERRUPTED        by SIGTERM at "));
  assert_non_null(strstr(s, ": the run was cut short (exit 215)\n")); /* the caller's code */
  free(j);
  free(s);

  glide_opts(&o, b);
  o.stop = &stop_b;
  assert_int_equal(bench_session_run(&o, &r, err, sizeof err), SES_OK);
  assert_int_equal(r.stop_signal, 0);
  j = must_read(b, "run.json", NULL);
  assert_non_null(strstr(j, "\"complete\": true"));
  free(j);

  /* no code from the caller: the summary quotes none */
  glide_opts(&o, c);
  o.stop = &stop_a;
  assert_int_equal(bench_session_run(&o, &r, err, sizeof err), SES_EINTR);
  s = must_read(c, "summary.txt", NULL);
  assert_non_null(strstr(s, ": the run was cut short\n"));
  assert_null(strstr(s, "(exit"));
  free(s);
}

/* A lockstep record does not depend on how fast the writer thread runs: a
 * long glide (800 s: 8000 telemetry rows, twice the snapshot ring, and
 * about 100000 frames, more than the frame ring holds) flown once as usual
 * and once with the writer held back for all of it (a machine that leaves
 * it unscheduled) gives the same telemetry, trace and events, and nothing
 * dropped: the loop waits for the writer at a ring half full. */
static void test_writer_held(void **state) {
  (void)state;
  char root[512], a[600], b[600], err[2048];
  assert_int_equal(run_tmpdir(root, sizeof root), 0);
  snprintf(a, sizeof a, "%s/free", root);
  snprintf(b, sizeof b, "%s/held", root);
  static bench_session_opts_t oa, ob;
  bench_session_result_t ra, rb;
  glide_opts(&oa, a);
  glide_opts(&ob, b);
  oa.duration = ob.duration = 800.0;
  ob.writer_hold_cycles = 8000; /* every cycle of the run */
  assert_int_equal(bench_session_run(&oa, &ra, err, sizeof err), SES_OK);
  assert_int_equal(bench_session_run(&ob, &rb, err, sizeof err), SES_OK);
  assert_int_equal(rb.status, SES_OK);
  const char *files[] = {"telemetry.csv", "trace.log", "events.csv"};
  for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
    size_t la = 0, lb = 0;
    char *fa = must_read(a, files[i], &la), *fb = must_read(b, files[i], &lb);
    if (la != lb || memcmp(fa, fb, la) != 0)
      fail_msg("%s: %zu bytes with the writer free, %zu with it held", files[i], la, lb);
    if (i == 0) assert_int_equal(rows(fa), 8001);
    free(fa);
    free(fb);
  }
  char *sb = must_read(b, "summary.txt", NULL);
  if (strstr(sb, "writer overrun") != NULL) fail_msg("held writer: records dropped:\n%s", sb);
  assert_non_null(strstr(sb, "writer waits"));
  free(sb);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_two_runs),
                                     cmocka_unit_test(test_stop_token),
                                     cmocka_unit_test(test_writer_held)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
