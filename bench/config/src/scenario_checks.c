/*
 * scenario_checks.c - a scenario's checks (checks: in the file): their
 * signals, bands, windows, the events and conditions a time_between check
 * names, and their requirements.  See hug/bench_scenario.h and
 * fixtures/scenarios/README.md.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario_internal.h"

#define is_ident bench_scenario_is_ident

/* The bench events a scenario may name, and what each needs: the rows of
 * hug/bench_events.def but those of the bench's own record (BENCH). */
typedef enum { NEEDS_ANY, NEEDS_CONTROLLER, NEEDS_SUPPLY } needs_t;
#define EV_ANY(name) {#name, NEEDS_ANY},
#define EV_CONTROLLER(name) {#name, NEEDS_CONTROLLER},
#define EV_SUPPLY(name) {#name, NEEDS_SUPPLY},
#define EV_BENCH(name)
static const struct {
  const char *name;
  needs_t needs;
} k_events[] = {
#define EVENT(id, name, needs, text) EV_##needs(name)
#include "hug/bench_events.def"
};
#undef EV_ANY
#undef EV_CONTROLLER
#undef EV_SUPPLY
#undef EV_BENCH
#define N_EVENTS (sizeof k_events / sizeof k_events[0])

/* A signal by name that the scenario's controller kind can produce. */
static int lookup_signal(loader_t *ld, const char *field, const char *name, scn_ctrl_kind_t ck,
                         int *out) {
  char hint[96];
  size_t n_sig;
  const scn_signal_t *sig = bench_scenario_signals(&n_sig);
  int i = bench_scenario_signal_find(name);
  if (i < 0) {
    bench_yaml_suggest(hint, sizeof hint, name, &sig[0].name, n_sig, sizeof sig[0]);
    return fail_at(ld, SCN_ESIGNAL, field, "unknown signal '%s'%s", name, hint);
  }
  if (sig[i].source == SCN_SRC_INSTRUMENT && !(ld->psu && ld->psu->present))
    return fail_at(ld, SCN_ECHECK, field,
                   "signal '%s' comes from the bench power supply and this scenario has none "
                   "(instruments.power_supply): it can never be evaluated",
                   name);
  if (ck == SCN_CTRL_NONE &&
      (sig[i].source == SCN_SRC_COMMAND || sig[i].source == SCN_SRC_CONTROLLER))
    return fail_at(ld, SCN_ECHECK, field,
                   "signal '%s' comes from a controller and this scenario has none "
                   "(controller.kind: none): it can never be evaluated",
                   name);
  *out = i;
  return SCN_OK;
}

/* "SIGNAL OP VALUE". */
int bench_scenario_cond(loader_t *ld, const char *field, const char *text, scn_ctrl_kind_t ck,
                        scn_cond_t *c) {
  char name[SCN_ID_MAX], op[4], rest[8];
  double v;
  int rc;
  if (sscanf(text, " %63[A-Za-z0-9_] %3[<>=] %lf %7s", name, op, &v, rest) != 3 || !isfinite(v))
    return fail_at(ld, SCN_ESCHEMA, field,
                   "'%s' is not a condition; write SIGNAL OP NUMBER, e.g. 'depth_m > 150' "
                   "(OP one of > >= < <=)",
                   text);
  if (strcmp(op, ">") == 0)
    c->op = SCN_OP_GT;
  else if (strcmp(op, ">=") == 0)
    c->op = SCN_OP_GE;
  else if (strcmp(op, "<") == 0)
    c->op = SCN_OP_LT;
  else if (strcmp(op, "<=") == 0)
    c->op = SCN_OP_LE;
  else
    return fail_at(ld, SCN_ESCHEMA, field, "operator '%s' is not one of > >= < <=", op);
  rc = lookup_signal(ld, field, name, ck, &c->signal);
  c->value = v;
  return rc;
}

/* A bench event name or a condition. */
static int parse_ref(loader_t *ld, const char *field, const char *text, scn_ctrl_kind_t ck,
                     scn_ref_t *r) {
  char hint[96];
  memset(r, 0, sizeof *r);
  if (strpbrk(text, "<>=") != NULL) {
    r->is_cond = 1;
    return bench_scenario_cond(ld, field, text, ck, &r->cond);
  }
  for (size_t i = 0; i < N_EVENTS; i++)
    if (strcmp(k_events[i].name, text) == 0) {
      if (k_events[i].needs == NEEDS_CONTROLLER && ck == SCN_CTRL_NONE)
        return fail_at(ld, SCN_ECHECK, field,
                       "event '%s' needs a controller and this scenario has none: it can never "
                       "happen",
                       text);
      if (k_events[i].needs == NEEDS_SUPPLY && !(ld->psu && ld->psu->present))
        return fail_at(ld, SCN_ECHECK, field,
                       "event '%s' needs a power supply (instruments.power_supply) and this "
                       "scenario has none: it can never happen",
                       text);
      bench_yaml_copy(r->event, sizeof r->event, text);
      return SCN_OK;
    }
  bench_yaml_suggest(hint, sizeof hint, text, &k_events[0].name, N_EVENTS, sizeof k_events[0]);
  return fail_at(ld, SCN_ESIGNAL, field, "unknown event '%s'%s", text, hint);
}

/* A window bound: seconds, or "end". */
static int window_bound(loader_t *ld, const char *field, const char *text, double duration,
                        double *t) {
  char *end;
  if (strcmp(text, "end") == 0) {
    *t = duration;
    return SCN_OK;
  }
  *t = strtod(text, &end);
  if (end == text || *end != '\0' || !isfinite(*t) ||
      !bench_yaml_decimal(text, strlen(text), BYAML_NUM_REAL))
    return fail_at(ld, SCN_ESCHEMA, field, "'%s' is not a time in seconds or 'end'", text);
  return SCN_OK;
}

/* A check's `requirements`: identifiers, each one of the scenario's own
 * (the scenario's list is what it covers; a check names which of them). */
static int check_requirements(loader_t *ld, const raw_check_t *rc, unsigned i, scn_scenario_t *s) {
  char f[PATH_MAX_];
  scn_check_t *c = &s->checks[i];
  for (unsigned k = 0; k < rc->requirements_count; k++) {
    const char *id = rc->requirements[k];
    unsigned j = 0;
    snprintf(f, sizeof f, "checks[%u].requirements[%u]", i, k);
    if (!is_ident(id)) return fail_at(ld, SCN_ESCHEMA, f, "'%s' is not a requirement id", id);
    while (j < s->n_requirements && strcmp(s->requirements[j], id) != 0)
      j++;
    if (j == s->n_requirements)
      return fail_at(ld, SCN_ECHECK, f,
                     "requirement '%s' is not one of the scenario's requirements (add it to the "
                     "top-level 'requirements' list)",
                     id);
    for (j = 0; j < k; j++)
      if (strcmp(c->requirements[j], id) == 0)
        return fail_at(ld, SCN_ESCHEMA, f, "requirement '%s' is listed twice", id);
    bench_yaml_copy(c->requirements[k], SCN_ID_MAX, id);
  }
  c->n_requirements = rc->requirements_count;
  return SCN_OK;
}

int bench_scenario_check(loader_t *ld, const raw_t *r, unsigned i, scn_scenario_t *s) {
  const raw_check_t *rc = &r->checks[i];
  scn_check_t *c = &s->checks[i];
  char f[PATH_MAX_];
  int banded;
  const scn_signal_t *sig = bench_scenario_signals(NULL);
#define F(name) (snprintf(f, sizeof f, "checks[%u].%s", i, name), f)
  if (!is_ident(rc->id))
    return fail_at(ld, SCN_ESCHEMA, F("id"), "'%s' is not an identifier (" SCN_IDENT_RULE ")",
                   rc->id);
  for (unsigned j = 0; j < i; j++)
    if (strcmp(s->checks[j].id, rc->id) == 0)
      return fail_at(ld, SCN_ESCHEMA, F("id"), "check id '%s' is already used by checks[%u]",
                     rc->id, j);
  bench_yaml_copy(c->id, sizeof c->id, rc->id);
  if (rc->description != NULL)
    bench_yaml_copy(c->description, sizeof c->description, rc->description);
  c->kind = (scn_check_kind_t)rc->kind;
  c->signal = -1;
  c->t0 = 0.0;
  c->t1 = s->duration;
  banded = c->kind != SCN_CHECK_TIME_BETWEEN;
  snprintf(f, sizeof f, "checks[%u]", i);
  if (banded) {
    if (rc->signal == NULL)
      return fail_at(ld, SCN_ECHECK, f, "'%s' checks need a 'signal'",
                     bench_scenario_check_kind(rc->kind));
    if (rc->band == NULL)
      return fail_at(ld, SCN_ECHECK, f, "'%s' checks need a 'band: [lo, hi]'",
                     bench_scenario_check_kind(rc->kind));
    TRY(lookup_signal(ld, F("signal"), rc->signal, s->controller, &c->signal));
    c->lo = rc->band[0];
    c->hi = rc->band[1];
    if (!isfinite(c->lo) || !isfinite(c->hi))
      return fail_at(ld, SCN_ERANGE, F("band"), "band entries must be finite numbers");
    if (c->lo > c->hi)
      return fail_at(ld, SCN_ERANGE, F("band"), "band [%g, %g]: lo is above hi", c->lo, c->hi);
    if (rc->unit != NULL && strcmp(rc->unit, sig[c->signal].unit) != 0)
      return fail_at(ld, SCN_EUNIT, F("unit"),
                     "unit '%s' does not match signal '%s', whose values are in %s%s%s", rc->unit,
                     rc->signal, sig[c->signal].unit[0] != '\0' ? "'" : "",
                     sig[c->signal].unit[0] != '\0' ? sig[c->signal].unit
                                                    : "no unit (a flag or a code)",
                     sig[c->signal].unit[0] != '\0' ? "'" : "");
    if (rc->from_event != NULL || rc->to_event != NULL || rc->limit != NULL)
      return fail_at(ld, SCN_ECHECK,
                     rc->from_event != NULL ? F("from_event")
                     : rc->to_event != NULL ? F("to_event")
                                            : F("limit"),
                     "from_event, to_event and limit belong to time_between checks");
  } else {
    if (rc->from_event == NULL || rc->to_event == NULL || rc->limit == NULL)
      return fail_at(ld, SCN_ECHECK, f,
                     "a time_between check needs from_event, to_event and "
                     "limit");
    if (rc->signal != NULL || rc->band != NULL || rc->unit != NULL)
      return fail_at(ld, SCN_ECHECK,
                     rc->signal != NULL ? F("signal")
                     : rc->band != NULL ? F("band")
                                        : F("unit"),
                     "a time_between check has no signal, band or unit (it measures time)");
    TRY(parse_ref(ld, F("from_event"), rc->from_event, s->controller, &c->from));
    TRY(parse_ref(ld, F("to_event"), rc->to_event, s->controller, &c->to));
    TRY(bench_scenario_quantity(ld, F("limit"), rc->limit, BENCH_DIM_TIME, &c->limit));
    if (!(c->limit > 0.0) || c->limit > s->duration)
      return fail_at(ld, SCN_ECHECK, F("limit.value"),
                     "limit %g s must be > 0 and <= the duration %g s", c->limit, s->duration);
  }
  if (rc->window != NULL) {
    char g[PATH_MAX_ + 8];
    snprintf(g, sizeof g, "checks[%u].window[0]", i);
    TRY(window_bound(ld, g, rc->window[0], s->duration, &c->t0));
    snprintf(g, sizeof g, "checks[%u].window[1]", i);
    TRY(window_bound(ld, g, rc->window[1], s->duration, &c->t1));
    if (c->t0 < 0.0) return fail_at(ld, SCN_ERANGE, F("window"), "window starts before 0 s");
    if (!(c->t0 < c->t1))
      return fail_at(ld, SCN_ERANGE, F("window"), "window [%g, %g] s is empty", c->t0, c->t1);
    if (c->t0 >= s->duration || c->t1 > s->duration)
      return fail_at(ld, SCN_ECHECK, F("window"),
                     "window [%g, %g] s ends after the run (duration %g s): the check can never "
                     "be evaluated",
                     c->t0, c->t1, s->duration);
  }
  if (c->kind == SCN_CHECK_EVENTUALLY) {
    if (rc->within == NULL)
      return fail_at(ld, SCN_ECHECK, (snprintf(f, sizeof f, "checks[%u]", i), f),
                     "an eventually check needs 'within' (a deadline from the window start)");
    TRY(bench_scenario_quantity(ld, F("within"), rc->within, BENCH_DIM_TIME, &c->within));
    if (!(c->within > 0.0) || c->t0 + c->within > s->duration)
      return fail_at(ld, SCN_ECHECK, F("within.value"),
                     "within %g s must be > 0 and end by the duration %g s", c->within,
                     s->duration);
  } else if (rc->within != NULL) {
    return fail_at(ld, SCN_ECHECK, F("within"), "'within' belongs to eventually checks");
  }
  TRY(check_requirements(ld, rc, i, s));
#undef F
  return SCN_OK;
}
