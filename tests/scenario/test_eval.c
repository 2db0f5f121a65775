/* The scenario evaluator (hug/bench_eval.h): every kind of check decides
 * with the value and the time that decided it, inside its window; deadlines
 * and limits; checks without data are not evaluated; timeline conditions
 * fire once; decided checks are announced once; no allocation while it
 * runs. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hug/bench_scenario.h"
#include "hug/bench_eval.h"
#include "hug/bench_rt.h"

/* ---- allocation counter: the linker sends this binary's (and
 * libhug_bench.a's) malloc, calloc and realloc here (-Wl,--wrap=...) ---- */
void *__real_malloc(size_t n);
void *__real_calloc(size_t a, size_t b);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t a, size_t b);
void *__wrap_realloc(void *p, size_t n);
/* volatile: glibc declares malloc a leaf, so the compiler would assume a
 * call to it neither reads nor writes this file's statics */
static volatile int counting;
static volatile long allocations;
static void *volatile probe;

void *__wrap_malloc(size_t n) {
  if (counting) allocations++;
  return __real_malloc(n);
}
void *__wrap_calloc(size_t a, size_t b) {
  if (counting) allocations++;
  return __real_calloc(a, b);
}
void *__wrap_realloc(void *p, size_t n) {
  if (counting) allocations++;
  return __real_realloc(p, n);
}

/* ---- a scenario built by hand, its evaluation, one telemetry row ---- */
static scn_scenario_t g_s;
static bench_eval_t g_e;
static double g_v[BENCH_N_SIGNALS];
static int DEPTH, PITCH;

enum { NOT_EVALUATED = 0, EVALUATED = 1 };
enum { FAILS = 0, PASSES = 1 };
enum { OPEN = 0, DECIDED = 1 };

static int reset(void **state) {
  (void)state;
  memset(&g_s, 0, sizeof g_s);
  memset(&g_e, 0, sizeof g_e);
  memset(g_v, 0, sizeof g_v);
  DEPTH = bench_scenario_signal_find("depth_m");
  PITCH = bench_scenario_signal_find("pitch_deg");
  return DEPTH < 0 || PITCH < 0 || DEPTH >= BENCH_N_SIGNALS || PITCH >= BENCH_N_SIGNALS ? -1 : 0;
}

static scn_check_t *add_check(scn_check_kind_t kind, double lo, double hi, double t0, double t1) {
  scn_check_t *c = &g_s.checks[g_s.n_checks];
  snprintf(c->id, sizeof c->id, "c%u", g_s.n_checks);
  g_s.n_checks++;
  c->kind = kind;
  c->signal = kind == SCN_CHECK_TIME_BETWEEN ? -1 : DEPTH;
  c->lo = lo;
  c->hi = hi;
  c->t0 = t0;
  c->t1 = t1;
  return c;
}

static scn_check_t *add_eventually(double lo, double hi, double t0, double t1, double within) {
  scn_check_t *c = add_check(SCN_CHECK_EVENTUALLY, lo, hi, t0, t1);
  c->within = within;
  return c;
}

static void ref_event(scn_ref_t *r, const char *name) {
  r->is_cond = 0;
  snprintf(r->event, sizeof r->event, "%s", name);
}

static void ref_cond(scn_ref_t *r, int signal, scn_op_t op, double value) {
  r->is_cond = 1;
  r->cond.signal = signal;
  r->cond.op = op;
  r->cond.value = value;
}

/* time_between over [0, 1000] from the event `from` to the event `to`
 * (NULL: set the reference by hand) within limit. */
static scn_check_t *add_between(const char *from, const char *to, double limit) {
  scn_check_t *c = add_check(SCN_CHECK_TIME_BETWEEN, 0.0, 0.0, 0.0, 1000.0);
  if (from) ref_event(&c->from, from);
  if (to) ref_event(&c->to, to);
  c->limit = limit;
  return c;
}

static void start(void) {
  bench_eval_init(&g_e, &g_s);
}

/* One sample with depth_m = depth; returns how many timeline events fired. */
static int sample(double t, double depth) {
  int fired[SCN_MAX_EVENTS];
  g_v[DEPTH] = depth;
  return bench_eval_sample(&g_e, t, g_v, fired, SCN_MAX_EVENTS);
}

/* n samples of depth_m, xs[k] at t0 + k * dt. */
static void series(double t0, double dt, const double *xs, size_t n) {
  for (size_t k = 0; k < n; k++)
    sample(t0 + (double)k * dt, xs[k]);
}

static int same(double a, double b) {
  return (isnan(a) && isnan(b)) || fabs(a - b) <= 1e-9;
}

static void verdict_is(unsigned i, int evaluated, int pass, int decided, double actual,
                       double when) {
  const scn_verdict_t *v = &g_e.v[i];
  if (v->evaluated != evaluated || v->pass != pass || v->decided != decided ||
      !same(v->actual, actual) || !same(v->when, when))
    fail_msg("check %u: evaluated %d pass %d decided %d actual %.12g when %.12g; "
             "expected %d %d %d %.12g %.12g",
             i, v->evaluated, v->pass, v->decided, v->actual, v->when, evaluated, pass, decided,
             actual, when);
}

/* Ends the evaluation: failed checks not passed, and what was decided
 * before stays as it was. */
static void finish_is(double t_end, int failed) {
  scn_verdict_t before[SCN_MAX_CHECKS];
  memcpy(before, g_e.v, sizeof before);
  assert_int_equal(bench_eval_finish(&g_e, t_end), failed);
  for (unsigned i = 0; i < g_s.n_checks; i++)
    if (before[i].decided)
      verdict_is(i, before[i].evaluated, before[i].pass, DECIDED, before[i].actual, before[i].when);
}

static void band_is(unsigned i, double lo, double hi) {
  assert_true(same(g_e.v[i].expected_lo, lo));
  assert_true(same(g_e.v[i].expected_hi, hi));
}

/* ---- always ---- */

static void test_always_pass_closest_to_a_bound(void **state) {
  (void)state;
  add_check(SCN_CHECK_ALWAYS, 0.0, 10.0, 0.0, 100.0);
  start();
  band_is(0, 0.0, 10.0);
  verdict_is(0, NOT_EVALUATED, FAILS, OPEN, NAN, -1.0);
  /* margins to the band: 5, 2, 0.5, 3, 1, 4 */
  series(0.0, 10.0, (const double[]){5.0, 2.0, 9.5, 7.0, 1.0, 6.0}, 6);
  verdict_is(0, EVALUATED, PASSES, OPEN, 9.5, 20.0);
  assert_int_equal(bench_eval_finish(&g_e, 100.0), 0);
  verdict_is(0, EVALUATED, PASSES, DECIDED, 9.5, 20.0);
  band_is(0, 0.0, 10.0);
}

static void test_always_fails_at_first_sample_outside(void **state) {
  (void)state;
  add_check(SCN_CHECK_ALWAYS, 0.0, 10.0, 0.0, 100.0);
  start();
  series(0.0, 10.0, (const double[]){5.0, 9.0}, 2);
  sample(20.0, 11.0);
  verdict_is(0, EVALUATED, FAILS, DECIDED, 11.0, 20.0);
  /* further out, then back in the band: the verdict stays */
  series(30.0, 10.0, (const double[]){12.0, -3.0, 5.0, 5.0}, 4);
  verdict_is(0, EVALUATED, FAILS, DECIDED, 11.0, 20.0);
  finish_is(100.0, 1);
}

static void test_always_ignores_samples_outside_window(void **state) {
  (void)state;
  add_check(SCN_CHECK_ALWAYS, 0.0, 10.0, 20.0, 40.0);
  start();
  sample(0.0, -5.0); /* before the window, out of the band */
  sample(10.0, 15.0);
  verdict_is(0, NOT_EVALUATED, FAILS, OPEN, NAN, -1.0);
  series(20.0, 10.0, (const double[]){1.0, 5.0, 9.5}, 3); /* t0 .. t1 */
  verdict_is(0, EVALUATED, PASSES, OPEN, 9.5, 40.0);
  sample(50.0, 50.0); /* after the window: decides the pass, not a failure */
  verdict_is(0, EVALUATED, PASSES, DECIDED, 9.5, 40.0);
  sample(60.0, -50.0);
  verdict_is(0, EVALUATED, PASSES, DECIDED, 9.5, 40.0);
  finish_is(60.0, 0);
}

/* The checks added, all over [0, 100] with 5 in their band, see 5, NaN at
 * 10 s, 5 again: each fails at the NaN, for good. */
static void nan_at_10_fails_all(void) {
  start();
  sample(0.0, 5.0);
  sample(10.0, NAN);
  for (unsigned i = 0; i < g_s.n_checks; i++)
    verdict_is(i, EVALUATED, FAILS, DECIDED, NAN, 10.0);
  sample(20.0, 5.0);
  finish_is(100.0, (int)g_s.n_checks);
}

static void test_always_fails_on_nan(void **state) {
  (void)state;
  add_check(SCN_CHECK_ALWAYS, 0.0, 10.0, 0.0, 100.0);
  nan_at_10_fails_all();
}

/* ---- eventually ---- */

static void test_eventually_passes_at_first_sample_in_band(void **state) {
  (void)state;
  add_eventually(190.0, 210.0, 100.0, 1000.0, 50.0);
  start();
  sample(90.0, 200.0); /* in the band, but before the window */
  verdict_is(0, NOT_EVALUATED, FAILS, OPEN, NAN, -1.0);
  series(100.0, 20.0, (const double[]){150.0, 180.0}, 2);
  verdict_is(0, EVALUATED, FAILS, OPEN, 180.0, 120.0);
  sample(140.0, 195.0);
  verdict_is(0, EVALUATED, PASSES, DECIDED, 195.0, 140.0);
  series(160.0, 20.0, (const double[]){0.0, 205.0}, 2);
  verdict_is(0, EVALUATED, PASSES, DECIDED, 195.0, 140.0);
  finish_is(1000.0, 0);
  band_is(0, 190.0, 210.0);
}

static void test_eventually_fails_past_deadline(void **state) {
  (void)state;
  add_eventually(190.0, 210.0, 0.0, 1000.0, 30.0);
  start();
  /* distances to the band: 50 (from above), 5, 4 (from above), 10 */
  series(0.0, 10.0, (const double[]){260.0, 185.0, 214.0, 180.0}, 4);
  verdict_is(0, EVALUATED, FAILS, OPEN, 214.0, 20.0);
  sample(40.0, 200.0); /* in the band, too late */
  verdict_is(0, EVALUATED, FAILS, DECIDED, 214.0, 20.0);
  finish_is(1000.0, 1);
}

static void test_eventually_never_entered_fails_at_finish(void **state) {
  (void)state;
  add_eventually(190.0, 210.0, 0.0, 1000.0, 500.0);
  start();
  series(0.0, 10.0, (const double[]){100.0, 150.0, NAN, 120.0}, 4);
  verdict_is(0, EVALUATED, FAILS, OPEN, 150.0, 10.0);
  assert_int_equal(bench_eval_finish(&g_e, 30.0), 1);
  verdict_is(0, EVALUATED, FAILS, DECIDED, 150.0, 10.0);
}

static void test_eventually_sample_at_deadline_counts(void **state) {
  (void)state;
  add_eventually(190.0, 210.0, 0.0, 1000.0, 30.0);
  start();
  series(0.0, 10.0, (const double[]){100.0, 150.0, 170.0, 200.0}, 4);
  verdict_is(0, EVALUATED, PASSES, DECIDED, 200.0, 30.0);
  assert_int_equal(bench_eval_finish(&g_e, 1000.0), 0);

  /* the deadline reached by summing 0.1 s steps (not exactly 30.0) */
  memset(&g_s, 0, sizeof g_s);
  add_eventually(190.0, 210.0, 0.0, 1000.0, 30.0);
  start();
  double t = 0.0;
  for (int k = 0; k < 300; k++, t += 0.1)
    sample(t, 100.0);
  assert_false(g_e.v[0].decided);
  sample(t, 200.0);
  verdict_is(0, EVALUATED, PASSES, DECIDED, 200.0, t);
}

/* ---- at_end, max, min ---- */

/* Check 0 passes and check 1 fails, on the same value at the same time. */
static void pass_and_fail_are(int decided, double actual, double when) {
  verdict_is(0, EVALUATED, PASSES, decided, actual, when);
  verdict_is(1, EVALUATED, FAILS, decided, actual, when);
}

static void test_at_end_uses_last_sample_in_window(void **state) {
  (void)state;
  add_check(SCN_CHECK_AT_END, 0.0, 10.0, 0.0, 50.0);
  add_check(SCN_CHECK_AT_END, 0.0, 6.0, 0.0, 50.0);
  start();
  series(0.0, 25.0, (const double[]){20.0, 5.0, 7.0}, 3); /* the last at t1 = 50 */
  pass_and_fail_are(OPEN, 7.0, 50.0);
  sample(60.0, 99.0); /* after t1: ignored, and the verdicts are final */
  pass_and_fail_are(DECIDED, 7.0, 50.0);
  sample(100.0, 3.0);
  pass_and_fail_are(DECIDED, 7.0, 50.0);
  finish_is(100.0, 1);
}

static void test_max(void **state) {
  (void)state;
  add_check(SCN_CHECK_MAX, 0.0, 205.0, 10.0, 50.0);
  add_check(SCN_CHECK_MAX, 0.0, 200.0, 10.0, 50.0);
  start();
  /* 300 before the window and after it */
  series(0.0, 10.0, (const double[]){300.0, 10.0, 150.0, 204.0, 180.0, 20.0, 300.0}, 7);
  pass_and_fail_are(DECIDED, 204.0, 30.0);
  finish_is(60.0, 1);
}

static void test_max_min_fail_on_nan(void **state) {
  (void)state;
  add_check(SCN_CHECK_MAX, 0.0, 205.0, 0.0, 100.0);
  add_check(SCN_CHECK_MIN, 0.0, 205.0, 0.0, 100.0);
  nan_at_10_fails_all();
}

static void test_min(void **state) {
  (void)state;
  add_check(SCN_CHECK_MIN, 5.0, 100.0, 10.0, 1000.0);
  add_check(SCN_CHECK_MIN, 15.0, 100.0, 10.0, 1000.0);
  start();
  /* 1 before the window */
  series(0.0, 10.0, (const double[]){1.0, 50.0, 12.0, 30.0, 80.0}, 5);
  pass_and_fail_are(OPEN, 12.0, 20.0);
  assert_int_equal(bench_eval_finish(&g_e, 40.0), 1);
  pass_and_fail_are(DECIDED, 12.0, 20.0);
  band_is(1, 15.0, 100.0);
}

/* ---- time_between ---- */

static void test_between_event_to_event(void **state) {
  (void)state;
  add_between("leak", "surfaced", 100.0);
  start();
  band_is(0, 0.0, 100.0);
  bench_eval_event(&g_e, 5.0, "surfaced"); /* before `from`: does not count */
  bench_eval_event(&g_e, 8.0, "watchdog_trip");
  bench_eval_event(&g_e, 10.0, "leak");
  series(20.0, 20.0, (const double[]){50.0, 40.0, 30.0}, 3);
  verdict_is(0, NOT_EVALUATED, FAILS, OPEN, NAN, -1.0);
  bench_eval_event(&g_e, 70.0, "surfaced");
  verdict_is(0, EVALUATED, PASSES, DECIDED, 60.0, 70.0);
  bench_eval_event(&g_e, 200.0, "surfaced");
  verdict_is(0, EVALUATED, PASSES, DECIDED, 60.0, 70.0);
  finish_is(300.0, 0);
  band_is(0, 0.0, 100.0);
}

static void test_between_event_to_condition(void **state) {
  (void)state;
  scn_check_t *c = add_between("leak", NULL, 100.0);
  ref_cond(&c->to, DEPTH, SCN_OP_LT, 1.0);
  start();
  sample(0.0, 0.5); /* the condition holds before `from`: does not count */
  bench_eval_event(&g_e, 5.0, "leak");
  series(10.0, 10.0, (const double[]){50.0, 20.0}, 2);
  verdict_is(0, NOT_EVALUATED, FAILS, OPEN, NAN, -1.0);
  sample(30.0, 0.8);
  verdict_is(0, EVALUATED, PASSES, DECIDED, 25.0, 30.0);
  finish_is(100.0, 0);
}

static void test_between_condition_to_event(void **state) {
  (void)state;
  scn_check_t *c = add_between(NULL, "watchdog_trip", 100.0);
  ref_cond(&c->from, DEPTH, SCN_OP_GT, 150.0);
  start();
  sample(0.0, 100.0);
  bench_eval_event(&g_e, 5.0, "watchdog_trip"); /* before `from`: does not count */
  sample(10.0, 160.0);                          /* from */
  sample(20.0, 170.0);
  verdict_is(0, NOT_EVALUATED, FAILS, OPEN, NAN, -1.0);
  bench_eval_event(&g_e, 35.0, "watchdog_trip");
  verdict_is(0, EVALUATED, PASSES, DECIDED, 25.0, 35.0);
  finish_is(100.0, 0);
}

static void test_between_to_before_from_does_not_count(void **state) {
  (void)state;
  add_between("leak", "surfaced", 100.0);
  start();
  bench_eval_event(&g_e, 5.0, "surfaced");
  bench_eval_event(&g_e, 10.0, "leak");
  assert_false(g_e.v[0].decided);
  /* not answered by the end (the limit not reached): fails with the time waited */
  assert_int_equal(bench_eval_finish(&g_e, 50.0), 1);
  verdict_is(0, EVALUATED, FAILS, DECIDED, 40.0, 50.0);
}

static void test_between_unanswered_fails_when_limit_passes(void **state) {
  (void)state;
  add_between("leak", "surfaced", 30.0);
  start();
  sample(0.0, 10.0);
  bench_eval_event(&g_e, 10.0, "leak");
  series(20.0, 10.0, (const double[]){10.0, 10.0, 10.0}, 3); /* 40 = from + limit */
  verdict_is(0, NOT_EVALUATED, FAILS, OPEN, NAN, -1.0);
  sample(50.0, 10.0);
  verdict_is(0, EVALUATED, FAILS, DECIDED, 40.0, 50.0);
  bench_eval_event(&g_e, 55.0, "surfaced"); /* too late: no change */
  verdict_is(0, EVALUATED, FAILS, DECIDED, 40.0, 50.0);
  finish_is(100.0, 1);
}

static void test_between_answered_at_limit_passes(void **state) {
  (void)state;
  add_between("leak", "surfaced", 30.0);
  start();
  bench_eval_event(&g_e, 10.0, "leak");
  sample(40.0, 10.0);
  bench_eval_event(&g_e, 40.0, "surfaced");
  verdict_is(0, EVALUATED, PASSES, DECIDED, 30.0, 40.0);
  assert_int_equal(bench_eval_finish(&g_e, 100.0), 0);
}

static void test_between_from_never_not_evaluated(void **state) {
  (void)state;
  add_check(SCN_CHECK_ALWAYS, 0.0, 10.0, 0.0, 100.0);
  add_between("leak", "surfaced", 30.0);
  start();
  series(0.0, 10.0, (const double[]){5.0, 5.0, 5.0}, 3);
  bench_eval_event(&g_e, 25.0, "surfaced");
  verdict_is(1, NOT_EVALUATED, FAILS, OPEN, NAN, -1.0);
  /* the not evaluated check counts as not passed */
  assert_int_equal(bench_eval_finish(&g_e, 100.0), 1);
  verdict_is(0, EVALUATED, PASSES, DECIDED, 5.0, 0.0);
  verdict_is(1, NOT_EVALUATED, FAILS, DECIDED, NAN, -1.0);
}

/* ---- no data ---- */

static void test_no_sample_in_window_not_evaluated(void **state) {
  (void)state;
  add_check(SCN_CHECK_ALWAYS, 0.0, 10.0, 100.0, 200.0);
  add_eventually(0.0, 10.0, 100.0, 200.0, 50.0);
  add_check(SCN_CHECK_AT_END, 0.0, 10.0, 100.0, 200.0);
  add_check(SCN_CHECK_MAX, 0.0, 10.0, 100.0, 200.0);
  add_check(SCN_CHECK_MIN, 0.0, 10.0, 100.0, 200.0);
  start();
  /* samples before the window and after it, none in it (a gap in telemetry) */
  series(0.0, 10.0, (const double[]){5.0, 5.0, 5.0, 5.0, 5.0, 5.0}, 6);
  series(250.0, 10.0, (const double[]){5.0, 5.0, 5.0, 5.0, 5.0, 5.0}, 6);
  for (unsigned i = 0; i < 5; i++)
    verdict_is(i, NOT_EVALUATED, FAILS, OPEN, NAN, -1.0);
  assert_int_equal(bench_eval_finish(&g_e, 300.0), 5);
  for (unsigned i = 0; i < 5; i++)
    verdict_is(i, NOT_EVALUATED, FAILS, DECIDED, NAN, -1.0);
}

/* ---- the timeline's conditions ---- */

static void add_timeline(int has_at, double at, int signal, scn_op_t op, double value) {
  scn_event_t *ev = &g_s.events[g_s.n_events++];
  ev->has_at = has_at;
  ev->at = at;
  ev->when.signal = signal;
  ev->when.op = op;
  ev->when.value = value;
  ev->action = SCN_ACT_FAULT_ON;
  ev->fault = 0;
}

/* One sample of depth and pitch; the indices that fired, into fired[]. */
static int sample2(double t, double depth, double pitch, int *fired, int max) {
  g_v[DEPTH] = depth;
  g_v[PITCH] = pitch;
  for (int k = 0; k < SCN_MAX_EVENTS; k++)
    fired[k] = -1;
  return bench_eval_sample(&g_e, t, g_v, fired, max);
}

static void test_timeline_when_fires_once(void **state) {
  int f[SCN_MAX_EVENTS];
  (void)state;
  add_timeline(1, 10.0, DEPTH, SCN_OP_GT, 0.0);  /* 0: at 10 s (its `when` holds: ignored) */
  add_timeline(0, 0.0, DEPTH, SCN_OP_GT, 100.0); /* 1 */
  add_timeline(0, 0.0, PITCH, SCN_OP_LE, -20.0); /* 2 */
  add_timeline(0, 0.0, DEPTH, SCN_OP_GE, 50.0);  /* 3 */
  add_timeline(1, 0.0, PITCH, SCN_OP_LT, 0.0);   /* 4: at 0 s */
  start();
  assert_int_equal(sample2(0.0, 10.0, 0.0, f, SCN_MAX_EVENTS), 0);
  assert_int_equal(sample2(10.0, 49.9, -19.9, f, SCN_MAX_EVENTS), 0);
  assert_int_equal(sample2(20.0, 50.0, 0.0, f, SCN_MAX_EVENTS), 1);
  assert_int_equal(f[0], 3);
  assert_int_equal(f[1], -1);
  assert_int_equal(sample2(30.0, 120.0, -25.0, f, SCN_MAX_EVENTS), 2);
  assert_int_equal(f[0], 1);
  assert_int_equal(f[1], 2);
  assert_int_equal(f[2], -1);
  /* holding still, leaving and holding again: never reported again */
  assert_int_equal(sample2(40.0, 120.0, -25.0, f, SCN_MAX_EVENTS), 0);
  assert_int_equal(sample2(50.0, 10.0, 0.0, f, SCN_MAX_EVENTS), 0);
  assert_int_equal(sample2(60.0, 120.0, -25.0, f, SCN_MAX_EVENTS), 0);
  assert_int_equal(f[0], -1);
  assert_int_equal(bench_eval_finish(&g_e, 60.0), 0);
}

static void test_timeline_nan_never_fires(void **state) {
  int f[SCN_MAX_EVENTS];
  (void)state;
  add_timeline(0, 0.0, DEPTH, SCN_OP_LT, 100.0);
  start();
  assert_int_equal(sample2(0.0, NAN, 0.0, f, SCN_MAX_EVENTS), 0);
  assert_int_equal(sample2(10.0, 5.0, 0.0, f, SCN_MAX_EVENTS), 1);
  assert_int_equal(f[0], 0);
}

static void test_cond_holds_operators(void **state) {
  static const struct {
    scn_op_t op;
    int below, equal, above;
  } k[] = {
      {SCN_OP_GT, 0, 0, 1},
      {SCN_OP_GE, 0, 1, 1},
      {SCN_OP_LT, 1, 0, 0},
      {SCN_OP_LE, 1, 1, 0},
  };
  (void)state;
  for (size_t i = 0; i < sizeof k / sizeof k[0]; i++) {
    scn_cond_t c = {.signal = PITCH, .op = k[i].op, .value = -5.0};
    g_v[PITCH] = -5.5;
    assert_int_equal(bench_eval_cond_holds(&c, g_v), k[i].below);
    g_v[PITCH] = -5.0;
    assert_int_equal(bench_eval_cond_holds(&c, g_v), k[i].equal);
    g_v[PITCH] = -4.5;
    assert_int_equal(bench_eval_cond_holds(&c, g_v), k[i].above);
    g_v[PITCH] = NAN;
    assert_int_equal(bench_eval_cond_holds(&c, g_v), 0);
    g_v[PITCH] = -INFINITY;
    assert_int_equal(bench_eval_cond_holds(&c, g_v), k[i].below);
  }
}

/* ---- announcing verdicts ---- */

static void test_take_decided_once_each(void **state) {
  (void)state;
  add_check(SCN_CHECK_ALWAYS, 0.0, 10.0, 0.0, 100.0);
  add_eventually(20.0, 30.0, 0.0, 100.0, 50.0);
  add_check(SCN_CHECK_MAX, 0.0, 100.0, 0.0, 100.0);
  start();
  assert_int_equal(bench_eval_take_decided(&g_e), -1);
  sample(0.0, 5.0);
  assert_int_equal(bench_eval_take_decided(&g_e), -1);
  sample(10.0, 15.0); /* 0 fails */
  assert_int_equal(bench_eval_take_decided(&g_e), 0);
  assert_int_equal(bench_eval_take_decided(&g_e), -1);
  sample(20.0, 25.0); /* 1 passes */
  assert_int_equal(bench_eval_take_decided(&g_e), 1);
  assert_int_equal(bench_eval_take_decided(&g_e), -1);
  sample(30.0, 5.0);
  assert_int_equal(bench_eval_take_decided(&g_e), -1);
  assert_int_equal(bench_eval_finish(&g_e, 100.0), 1); /* 2 at the end */
  assert_int_equal(bench_eval_take_decided(&g_e), 2);
  assert_int_equal(bench_eval_take_decided(&g_e), -1);
  assert_int_equal(bench_eval_take_decided(&g_e), -1);
  verdict_is(2, EVALUATED, PASSES, DECIDED, 25.0, 20.0);
}

/* ---- no allocation ---- */

/* How many checks bench_eval_take_decided gives now (bounded: one that
 * repeats itself stops at SCN_MAX_CHECKS + 1). */
static int take_all(void) {
  int n = 0;
  while (n <= SCN_MAX_CHECKS && bench_eval_take_decided(&g_e) >= 0)
    n++;
  return n;
}

static void test_no_allocation(void **state) {
  int f[SCN_MAX_EVENTS];
  (void)state;
  /* the counter sees each of the three */
  counting = 1;
  allocations = 0;
  probe = malloc(16);
  probe = realloc(probe, 32);
  free(probe);
  probe = calloc(2, 8);
  counting = 0;
  free(probe);
  assert_int_equal(allocations, 3);

  add_check(SCN_CHECK_ALWAYS, 0.0, 500.0, 0.0, 500.0);
  add_eventually(190.0, 210.0, 0.0, 500.0, 300.0);
  add_check(SCN_CHECK_AT_END, 0.0, 500.0, 0.0, 400.0);
  add_check(SCN_CHECK_MAX, 0.0, 205.0, 0.0, 500.0);
  add_check(SCN_CHECK_MIN, 0.0, 205.0, 0.0, 500.0);
  add_between("leak", "surfaced", 100.0);
  ref_cond(&add_between(NULL, "surfaced", 1000.0)->from, DEPTH, SCN_OP_GT, 100.0);
  add_check(SCN_CHECK_ALWAYS, 0.0, 500.0, 600.0, 700.0);
  add_timeline(0, 0.0, DEPTH, SCN_OP_GT, 150.0);
  add_timeline(1, 20.0, DEPTH, SCN_OP_GT, 0.0);
  int failed, n_fired = 0, n_taken = 0;
  counting = 1;
  allocations = 0;
  start();
  for (int k = 0; k <= 500; k++) {
    double t = (double)k;
    n_fired += sample2(t, t * (500.0 - t) / 250.0, 0.0, f, SCN_MAX_EVENTS);
    if (k == 50) bench_eval_event(&g_e, t, "leak");
    if (k == 450) bench_eval_event(&g_e, t, "surfaced");
    n_taken += take_all();
  }
  failed = bench_eval_finish(&g_e, 500.0);
  n_taken += take_all();
  counting = 0;
  assert_int_equal(allocations, 0);
  /* it did run: depth peaks at 250 m (max fails), leak -> surfaced took 400 s
   * (fails at 151 s), the check over [600, 700] is not evaluated */
  assert_int_equal(n_fired, 1);
  assert_int_equal(n_taken, 8);
  assert_int_equal(failed, 3);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup(test_always_pass_closest_to_a_bound, reset),
      cmocka_unit_test_setup(test_always_fails_at_first_sample_outside, reset),
      cmocka_unit_test_setup(test_always_ignores_samples_outside_window, reset),
      cmocka_unit_test_setup(test_always_fails_on_nan, reset),
      cmocka_unit_test_setup(test_eventually_passes_at_first_sample_in_band, reset),
      cmocka_unit_test_setup(test_eventually_fails_past_deadline, reset),
      cmocka_unit_test_setup(test_eventually_never_entered_fails_at_finish, reset),
      cmocka_unit_test_setup(test_eventually_sample_at_deadline_counts, reset),
      cmocka_unit_test_setup(test_at_end_uses_last_sample_in_window, reset),
      cmocka_unit_test_setup(test_max, reset),
      cmocka_unit_test_setup(test_min, reset),
      cmocka_unit_test_setup(test_max_min_fail_on_nan, reset),
      cmocka_unit_test_setup(test_between_event_to_event, reset),
      cmocka_unit_test_setup(test_between_event_to_condition, reset),
      cmocka_unit_test_setup(test_between_condition_to_event, reset),
      cmocka_unit_test_setup(test_between_to_before_from_does_not_count, reset),
      cmocka_unit_test_setup(test_between_unanswered_fails_when_limit_passes, reset),
      cmocka_unit_test_setup(test_between_answered_at_limit_passes, reset),
      cmocka_unit_test_setup(test_between_from_never_not_evaluated, reset),
      cmocka_unit_test_setup(test_no_sample_in_window_not_evaluated, reset),
      cmocka_unit_test_setup(test_timeline_when_fires_once, reset),
      cmocka_unit_test_setup(test_timeline_nan_never_fires, reset),
      cmocka_unit_test_setup(test_cond_holds_operators, reset),
      cmocka_unit_test_setup(test_take_decided_once_each, reset),
      cmocka_unit_test_setup(test_no_allocation, reset),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
