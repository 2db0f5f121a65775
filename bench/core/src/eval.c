/* Scenario evaluation: timeline conditions and checks (hug/bench_eval.h). */
#include <math.h>
#include <string.h>

#include "hug/bench_eval.h"

#define EPS 1e-9

void bench_eval_init(bench_eval_t *e, const scn_scenario_t *s) {
  memset(e, 0, sizeof *e);
  e->s = s;
  e->t_last = -1.0;
  for (unsigned i = 0; i < s->n_checks; i++) {
    const scn_check_t *c = &s->checks[i];
    scn_verdict_t *v = &e->v[i];
    v->when = -1.0;
    v->actual = NAN;
    if (c->kind == SCN_CHECK_TIME_BETWEEN) {
      v->expected_lo = 0.0;
      v->expected_hi = c->limit;
    } else {
      v->expected_lo = c->lo;
      v->expected_hi = c->hi;
    }
    e->best[i] = INFINITY;
    e->from_t[i] = -1.0;
  }
}

int bench_eval_cond_holds(const scn_cond_t *c, const double *values) {
  double x = values[c->signal];
  if (isnan(x)) return 0;
  switch (c->op) {
  case SCN_OP_GT:
    return x > c->value;
  case SCN_OP_GE:
    return x >= c->value;
  case SCN_OP_LT:
    return x < c->value;
  case SCN_OP_LE:
    return x <= c->value;
  }
  return 0;
}

static void decide(scn_verdict_t *v, int pass, double actual, double when) {
  v->evaluated = 1;
  v->pass = pass;
  v->decided = 1;
  v->actual = actual;
  v->when = when;
}

static int in_band(const scn_check_t *c, double x) {
  return x >= c->lo && x <= c->hi; /* false for NaN */
}

static int in_window(const scn_check_t *c, double t) {
  return t >= c->t0 - EPS && t <= c->t1 + EPS;
}

/* time_between: `to` answered at time t. */
static void answer(bench_eval_t *e, unsigned i, double t) {
  const scn_check_t *c = &e->s->checks[i];
  double dt = t - e->from_t[i];
  decide(&e->v[i], dt <= c->limit + EPS, dt, t);
}

static void sample_check(bench_eval_t *e, unsigned i, double t, const double *values) {
  const scn_check_t *c = &e->s->checks[i];
  scn_verdict_t *v = &e->v[i];
  if (v->decided) return;
  if (c->kind == SCN_CHECK_TIME_BETWEEN) {
    if (!in_window(c, t)) return;
    if (e->from_t[i] < 0.0 && c->from.is_cond && bench_eval_cond_holds(&c->from.cond, values))
      e->from_t[i] = t; /* the first moment it holds */
    if (e->from_t[i] >= 0.0) {
      if (c->to.is_cond && bench_eval_cond_holds(&c->to.cond, values))
        answer(e, i, t);
      else if (t > e->from_t[i] + c->limit + EPS)
        decide(v, 0, t - e->from_t[i], t); /* not answered within the limit */
    }
    return;
  }
  if (!in_window(c, t)) {
    /* past the window: what is known is final */
    if (t > c->t1 + EPS && e->seen[i]) {
      if (c->kind == SCN_CHECK_ALWAYS)
        decide(v, 1, v->actual, v->when);
      else if (c->kind == SCN_CHECK_AT_END || c->kind == SCN_CHECK_MAX || c->kind == SCN_CHECK_MIN)
        decide(v, in_band(c, v->actual), v->actual, v->when);
    }
    return;
  }
  double x = values[c->signal];
  int first = !e->seen[i];
  e->seen[i] = 1;
  v->evaluated = 1;
  if (!v->has_first_out && c->kind != SCN_CHECK_EVENTUALLY && c->kind != SCN_CHECK_AT_END &&
      !in_band(c, x)) {
    v->has_first_out = 1;
    v->first_out_t = t;
    v->first_out_value = x;
  }
  switch (c->kind) {
  case SCN_CHECK_ALWAYS: {
    if (!in_band(c, x)) {
      decide(v, 0, x, t);
      return;
    }
    double margin = fmin(x - c->lo, c->hi - x); /* the closest approach to a bound */
    if (margin < e->best[i]) {
      e->best[i] = margin;
      v->actual = x;
      v->when = t;
    }
    v->pass = 1;
    break;
  }
  case SCN_CHECK_EVENTUALLY: {
    double deadline = fmin(c->t0 + c->within, c->t1);
    if (t > deadline + EPS) {
      decide(v, 0, v->actual, v->when);
      return;
    }
    if (in_band(c, x)) {
      decide(v, 1, x, t);
      return;
    }
    if (!isnan(x)) {
      double d = x < c->lo ? c->lo - x : x - c->hi;
      if (d < e->best[i]) {
        e->best[i] = d;
        v->actual = x;
        v->when = t;
      }
    }
    break;
  }
  case SCN_CHECK_AT_END:
    v->actual = x;
    v->when = t;
    v->pass = in_band(c, x);
    break;
  case SCN_CHECK_MAX:
  case SCN_CHECK_MIN:
    if (isnan(x)) { /* an invalid value is a failed extremum */
      decide(v, 0, x, t);
      return;
    }
    if (first || (c->kind == SCN_CHECK_MAX ? x > v->actual : x < v->actual)) {
      v->actual = x;
      v->when = t;
    }
    v->pass = in_band(c, v->actual);
    break;
  case SCN_CHECK_TIME_BETWEEN:
    break;
  }
}

int bench_eval_sample(bench_eval_t *e, double t, const double *values, int *fired, int max) {
  const scn_scenario_t *s = e->s;
  int n = 0;
  e->samples++;
  e->t_last = t;
  for (unsigned i = 0; i < s->n_events; i++) {
    const scn_event_t *ev = &s->events[i];
    if (ev->has_at || e->fired[i] || !bench_eval_cond_holds(&ev->when, values)) continue;
    e->fired[i] = 1;
    if (fired && n < max) fired[n++] = (int)i;
  }
  for (unsigned i = 0; i < s->n_checks; i++)
    sample_check(e, i, t, values);
  return n;
}

void bench_eval_event(bench_eval_t *e, double t, const char *name) {
  const scn_scenario_t *s = e->s;
  e->events++;
  for (unsigned i = 0; i < s->n_checks; i++) {
    const scn_check_t *c = &s->checks[i];
    if (c->kind != SCN_CHECK_TIME_BETWEEN || e->v[i].decided || !in_window(c, t)) continue;
    if (e->from_t[i] < 0.0) {
      if (!c->from.is_cond && strcmp(c->from.event, name) == 0)
        e->from_t[i] = t;
      else
        continue; /* `to` counts only after `from` */
    }
    if (!c->to.is_cond && strcmp(c->to.event, name) == 0 && t >= e->from_t[i] - EPS)
      answer(e, i, t);
  }
}

int bench_eval_finish(bench_eval_t *e, double t_end) {
  const scn_scenario_t *s = e->s;
  int failed = 0;
  for (unsigned i = 0; i < s->n_checks; i++) {
    const scn_check_t *c = &s->checks[i];
    scn_verdict_t *v = &e->v[i];
    if (!v->decided) {
      if (c->kind == SCN_CHECK_TIME_BETWEEN) {
        if (e->from_t[i] < 0.0) {
          v->evaluated = 0; /* from never happened: nothing to measure */
          v->decided = 1;
        } else {
          /* not answered: the time waited so far */
          decide(v, 0, t_end - e->from_t[i], t_end);
        }
      } else if (!e->seen[i]) {
        v->evaluated = 0;
        v->decided = 1;
      } else if (c->kind == SCN_CHECK_EVENTUALLY) {
        decide(v, 0, v->actual, v->when); /* never entered the band */
      } else if (c->kind == SCN_CHECK_ALWAYS) {
        decide(v, 1, v->actual, v->when);
      } else {
        decide(v, in_band(c, v->actual), v->actual, v->when);
      }
    }
    if (!(v->evaluated && v->pass)) failed++;
  }
  return failed;
}

int bench_eval_take_decided(bench_eval_t *e) {
  for (unsigned i = 0; i < e->s->n_checks; i++)
    if (e->v[i].decided && !e->announced[i]) {
      e->announced[i] = 1;
      return (int)i;
    }
  return -1;
}
