/*
 * hug/bench_eval.h - evaluating a scenario while it runs: the timeline's
 * conditions and the checks (fixtures/scenarios/README.md, "checks").
 *
 * The evaluator sees what the run record sees: the telemetry samples (the
 * values of bench_eval_snapshot_values(), in the columns' units) and the bench
 * events by name, in time order.  It keeps fixed-size state only: no
 * allocation, no I/O, bounded time per call (O(checks + events)), so the
 * real-time loop calls it at every telemetry sample.  The scenario must
 * outlive the evaluator.
 *
 * A verdict is decided as early as it can be (an `always` band left, an
 * `eventually` band entered, a `time_between` answered or past its limit)
 * and the rest at bench_eval_finish().  A check with no sample in its window,
 * or a time_between whose from_event never happened, is not evaluated
 * (verdict.evaluated = 0) and counts as not passed.
 */
#ifndef HUG_BENCH_EVAL_H
#define HUG_BENCH_EVAL_H

#include <stdint.h>

#include "hug/scn_model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  const scn_scenario_t *s;
  scn_verdict_t v[SCN_MAX_CHECKS];
  /* per check */
  uint8_t seen[SCN_MAX_CHECKS];  /* a sample fell in the window */
  double best[SCN_MAX_CHECKS];   /* eventually: smallest distance to the band so far */
  double from_t[SCN_MAX_CHECKS]; /* time_between: when from happened, -1 */
  /* timeline: which `when` triggers have fired */
  uint8_t fired[SCN_MAX_EVENTS];
  double t_last;
  uint64_t samples, events;
  uint8_t announced[SCN_MAX_CHECKS]; /* bench_eval_take_decided has returned it */
} bench_eval_t;

/* Starts an evaluation of s.  No allocation. */
void bench_eval_init(bench_eval_t *e, const scn_scenario_t *s);

/* 1 when the condition holds for these values (a NaN never holds). */
int bench_eval_cond_holds(const scn_cond_t *c, const double *values);

/* One telemetry sample at time t (values indexed as bench_scenario_signals()).
 * Writes the indices of the timeline events whose `when` condition holds
 * for the first time into fired (at most max) and returns how many. */
int bench_eval_sample(bench_eval_t *e, double t, const double *values, int *fired, int max);

/* A bench event by its events.csv name ("leak", "watchdog_trip", ...). */
void bench_eval_event(bench_eval_t *e, double t, const char *name);

/* Ends the evaluation at time t_end: decides what is left.  Returns the
 * number of checks that did not pass. */
int bench_eval_finish(bench_eval_t *e, double t_end);

/* The next check decided since the last call (its index), or -1: lets the
 * loop announce verdicts as they fall (an event per check). */
int bench_eval_take_decided(bench_eval_t *e);

#ifdef __cplusplus
}
#endif
#endif
