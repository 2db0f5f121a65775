/*
 * scenario.c - scenario files -> scn_scenario_t.  See hug/bench_scenario.h
 * and fixtures/scenarios/README.md.
 *
 * The approach of vehicle.c, in a smaller form (passes 1 and 2 are
 * hug/bench_yaml.h's, shared with the vehicle and supply loaders):
 *  1. a libyaml event pass records the position of every key and value by
 *     its path ("checks[2].signal") and the text of every scalar; it
 *     reports YAML syntax errors, aliases and duplicate keys;
 *  2. libcyaml loads the file against the schema below; its error log is
 *     turned into a path, then into a position through pass 1;
 *  3. quantities are converted to SI, names looked up and every check
 *     tested for being evaluable; errors are positioned through pass 1.
 */
#include "hug/bench_scenario.h"
#include "hug/refctl_args.h"

#include <cyaml/cyaml.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hug/bench_psu_desc.h"
#include "hug/can_io.h"
#include "hug/bench_rt.h"
#include "hug/bench_vehicle.h"
#include "hug/bench_unit.h"
#include "hug/bench_water.h"
#include "hug/bench_yaml.h"
#include "schemas.h"
#include "scenario_internal.h"

#define MAX_FILE (1u << 20) /* the largest scenario file, bytes */

/* ======================================================================
 * Tables
 * ====================================================================== */

/* The columns of telemetry.csv, in order: their table, hug/rpt_signals.def. */
static const scn_signal_t k_signals[] = {
#define SIGNAL(name, unit, precision, source, expression) {#name, unit, SCN_SRC_##source},
#include "hug/rpt_signals.def"
};
#define N_SIGNALS (sizeof k_signals / sizeof k_signals[0])

/* Faults the timeline can switch on and off: their table,
 * hug/bench_scenario_faults.def. */
static const char *const k_faults[] = {
#define FAULT(name) #name,
#include "hug/bench_scenario_faults.def"
};
#define N_FAULTS (sizeof k_faults / sizeof k_faults[0])

/* The parameters of `set` (fault NULL) and of the faults (their table's)
 * with their ranges, checked at load (at the value's line and column).
 * lo_open/hi_open: the bound itself is outside. */
static const struct {
  const char *fault, *key;
  double lo, hi;
  int lo_open, hi_open;
  const char *unit;
} k_param_ranges[] = {
    {NULL, "current_scale", 0, 10, 0, 0, ""},
    {NULL, "current_north", -5, 5, 0, 0, " m/s"},
    {NULL, "current_east", -5, 5, 0, 0, " m/s"},
    {NULL, "density", 900, 1100, 0, 0, " kg/m^3"},
    {NULL, "seabed", 0, 11000, 1, 0, " m"},
    {NULL, "hb_timeout", 0, 3600, 1, 0, " s"},
    {"", "duration", 0, SCN_MAX_DURATION, 0, 0, " s"}, /* every fault's */
#define FAULT_PARAM(fault, key, lo, hi, lo_open, hi_open, unit, def)                               \
  {#fault, #key, lo, hi, lo_open, hi_open, unit},
#include "hug/bench_scenario_faults.def"
};
#define N_RANGES (sizeof k_param_ranges / sizeof k_param_ranges[0])

/* The parameters a fault (fault >= 0) or `set` (fault < 0) takes,
 * space-separated ("duration bias_deg_s axis"), into buf; returns buf. */
static const char *known_params(int fault, char *buf, size_t n) {
  size_t k = (size_t)snprintf(buf, n, "%s", fault >= 0 ? "duration" : "");
  for (size_t i = 0; i < N_RANGES && k < n; i++) {
    const char *rf = k_param_ranges[i].fault;
    if (fault < 0 ? rf == NULL : rf != NULL && rf[0] != '\0' && strcmp(rf, k_faults[fault]) == 0)
      k += (size_t)snprintf(buf + k, n - k, "%s%s", k > 0 ? " " : "", k_param_ranges[i].key);
  }
  return buf;
}

/* The actions, in scn_action_t order, and the parameters of the power
 * supply's (the first word of a list is required, except for power_off). */
static const char *const k_action_names[] = {"fault_on",    "fault_off",         "mission",
                                             "set",         "power_on",          "power_off",
                                             "set_voltage", "set_current_limit", "brownout"};
_Static_assert(sizeof k_action_names / sizeof k_action_names[0] == SCN_N_ACTIONS,
               "a name per action");
static const char *const k_psu_params[] = {"", "duration", "volts", "amps", "volts duration"};

const char *bench_scenario_action_name(int a) {
  return a >= 0 && a < SCN_N_ACTIONS ? k_action_names[a] : "?";
}

/* 1 when word is one of the space-separated words of list. */
static int word_in(const char *list, const char *word) {
  size_t n = strlen(word);
  for (const char *p = list; *p;) {
    const char *e = strchr(p, ' ');
    size_t l = e ? (size_t)(e - p) : strlen(p);
    if (l == n && strncmp(p, word, n) == 0) return 1;
    if (!e) break;
    p = e + 1;
  }
  return 0;
}

/* ======================================================================
 * Loader, positions, messages (hug/bench_yaml.h: passes 1 and 2)
 * ====================================================================== */
static const bench_yaml_cfg_t k_yaml = {
    .api = "bench_scenario_load",
    .kind = "scenario",
    .flags = BYAML_INDEX_PATHS | BYAML_READ_BARE_ERRNO,
    .file_max = MAX_FILE,
    .code = {SCN_EINVAL, SCN_EIO, SCN_EPARSE, SCN_ESCHEMA, SCN_ENOMEM},
    .not_mapping = "a scenario file is a YAML mapping (format: 1, id: ..., ...)",
    .no_data = "the file holds no scenario",
    .too_large = "larger than 1 MiB; not a scenario file",
};
_Static_assert(SCN_ID_MAX == BYAML_NAME_MAX, "suggestions compare identifiers");

static const bench_yaml_mark_t *find_mark(const loader_t *ld, const char *path) {
  return bench_yaml_find(&ld->y, path);
}

static int present(const loader_t *ld, const char *path) {
  return find_mark(ld, path) != NULL;
}

/* ======================================================================
 * Pass 2: libcyaml's error log -> a message
 * ====================================================================== */
static int cyaml_failure(bench_yaml_doc_t *d, cyaml_err_t e) {
  char w[256]; /* libcyaml's message, as this loader keeps it */
  bench_yaml_cyerr_t ce;
  unsigned line, col;
  int rc;
  bench_yaml_copy(w, sizeof w, bench_yaml_log_what(d));
  rc = bench_yaml_cyaml_error(d, e, w, &ce);
  if (rc != SCN_OK) return rc;
  if (ce.kind != BYAML_CY_OTHER)
    return bench_yaml_schema_fail(d, SCN_ESCHEMA, bench_scenario_schema(), &ce);
  if (bench_yaml_after(w, "Excessive entries") != NULL) {
    bench_yaml_key_pos(d, ce.path, &line, &col);
    return bench_yaml_fail(d, SCN_ERANGE, line, col, ce.path, "too many entries (%s)", w);
  }
  bench_yaml_value_pos(d, ce.path, &line, &col);
  if (bench_yaml_after(w, "Invalid ENUM value: ") != NULL)
    return bench_yaml_fail(d, SCN_ESCHEMA, line, col, ce.path,
                           "'%s' is not one of the accepted values",
                           w + strlen("Invalid ENUM value: "));
  return bench_yaml_fail(d, SCN_ESCHEMA, line, col, ce.path, "%s",
                         w[0] != '\0' ? w : cyaml_strerror(e));
}

/* ======================================================================
 * Pass 3: conversion and semantic checks
 * ====================================================================== */
int bench_scenario_is_ident(const char *s) {
  if (s == NULL || *s == '\0' || *s == '.' || *s == '-') return 0;
  for (; *s != '\0'; s++)
    if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') ||
          *s == '-' || *s == '_' || *s == '.'))
      return 0;
  return 1;
}
#define is_ident bench_scenario_is_ident

int bench_scenario_signal_find(const char *name) {
  for (size_t i = 0; i < N_SIGNALS; i++)
    if (strcmp(k_signals[i].name, name) == 0) return (int)i;
  return -1;
}

static int fault_find(const char *name) {
  for (size_t i = 0; i < N_FAULTS; i++)
    if (strcmp(k_faults[i], name) == 0) return (int)i;
  return -1;
}

/* A quantity of dimension dim at path -> SI (the units of hug/bench_unit.h). */
int bench_scenario_quantity(loader_t *ld, const char *path, const raw_q_t *q, bench_unit_dim_t dim,
                            double *si) {
  char f[PATH_MAX_ + 8], why[640];
  if (bench_unit_find(dim, q->unit) != NULL) {
    snprintf(f, sizeof f, "%s.value", path);
    if (!isfinite(q->value)) return fail_at(ld, SCN_ERANGE, f, "value is not a finite number");
    bench_unit_to_si(dim, q->unit, q->value, NULL, si);
    return SCN_OK;
  }
  snprintf(f, sizeof f, "%s.unit", path);
  return fail_at(ld, SCN_EUNIT, f, "%s", bench_unit_not_accepted(dim, q->unit, why, sizeof why));
}

/* The vehicle path, relative to the scenario's folder. */
static void resolve(const char *scenario, const char *rel, char *out, size_t n) {
  const char *slash = strrchr(scenario, '/');
  if (rel[0] == '/' || slash == NULL)
    snprintf(out, n, "%s", rel);
  else
    snprintf(out, n, "%.*s/%s", (int)(slash - scenario), scenario, rel);
}

/* ---- where a scenario's files may be -------------------------------------
 * A path in a scenario (the vehicle, the supply's description) is resolved
 * against the scenario's folder, then, symbolic links followed, must lie
 * inside one of: the scenario's project (the nearest folder above it that
 * holds a .git, else the scenario's own folder), the bench's fixtures, the
 * user's home, the working directory (none of them '/').  "../../../etc/x",
 * an absolute path elsewhere or a link out of those is refused, so a
 * scenario from somewhere else cannot make the bench read (and copy into
 * its run directory) a file outside them. */
static int under(const char *path, const char *root) {
  size_t n = strlen(root);
  return n > 1 && strncmp(path, root, n) == 0 && (path[n] == '/' || path[n] == '\0');
}

static void project_of(const char *scenario, char *out, size_t n) {
  char dir[PATH_MAX], git[PATH_MAX + 8], *slash;
  struct stat st;
  out[0] = '\0';
  if (!realpath(scenario, dir)) return;
  if ((slash = strrchr(dir, '/')) != NULL) *slash = '\0';
  bench_yaml_copy(out, n, dir); /* no .git above: the scenario's own folder */
  for (;;) {
    snprintf(git, sizeof git, "%s/.git", dir);
    if (stat(git, &st) == 0) {
      bench_yaml_copy(out, n, dir);
      return;
    }
    if ((slash = strrchr(dir, '/')) == NULL || slash == dir) return;
    *slash = '\0';
  }
}

static int path_allowed(loader_t *ld, const char *field, const char *resolved) {
  char real[PATH_MAX], roots[4][PATH_MAX];
  if (!realpath(resolved, real)) return SCN_OK; /* missing: the loader says so */
  project_of(ld->y.file, roots[0], sizeof roots[0]);
  const char *home = getenv("HOME");
  if (!realpath(HUG_BENCH_FIXTURES, roots[1])) roots[1][0] = '\0';
  if (!home || !realpath(home, roots[2])) roots[2][0] = '\0';
  if (!getcwd(roots[3], sizeof roots[3])) roots[3][0] = '\0';
  for (int i = 0; i < 4; i++)
    if (under(real, roots[i])) return SCN_OK;
  return fail_at(ld, SCN_ESCHEMA, field,
                 "'%s' is '%s', outside the scenario's project (%s), the bench's fixtures, the "
                 "home and the working directory: a scenario cannot name files there",
                 resolved, real, roots[0][0] ? roots[0] : "?");
}

/* Parameters of timeline[i] from pass 1: keys under "timeline[i].params.". */
static int read_params(loader_t *ld, unsigned i, scn_event_t *e) {
  char prefix[64];
  size_t k;
  snprintf(prefix, sizeof prefix, "timeline[%u].params", i);
  k = strlen(prefix);
  if (present(ld, prefix) && find_mark(ld, prefix)->vl > 0) {
    const bench_yaml_mark_t *pm = find_mark(ld, prefix);
    if (pm->is_scalar)
      return fail_at(ld, SCN_ESCHEMA, prefix, "params must be a mapping (key: number)");
  }
  for (size_t m = 0; m < ld->y.n; m++) {
    const bench_yaml_mark_t *mk = &ld->y.marks[m];
    const char *key;
    char *end;
    double v;
    if (strncmp(mk->path, prefix, k) != 0 || mk->path[k] != '.') continue;
    key = mk->path + k + 1;
    if (strchr(key, '.') != NULL || strchr(key, '[') != NULL) continue;
    if (!mk->is_scalar)
      return fail_at(ld, SCN_ESCHEMA, mk->path, "a parameter's value must be a number");
    v = strtod(mk->text, &end);
    if (end == mk->text || *end != '\0' || !isfinite(v) ||
        !bench_yaml_decimal(mk->text, strlen(mk->text), BYAML_NUM_REAL))
      return fail_at(ld, SCN_ESCHEMA, mk->path, "'%s' is not a finite number", mk->text);
    if (!is_ident(key) || strlen(key) >= SCN_ID_MAX)
      return fail_at(ld, SCN_ESCHEMA, mk->path, "'%s' is not a parameter name", key);
    if (e->n_params == SCN_MAX_PARAMS)
      return fail_at(ld, SCN_ERANGE, mk->path, "at most %d parameters per event", SCN_MAX_PARAMS);
    bench_yaml_copy(e->params[e->n_params].key, SCN_ID_MAX, key);
    e->params[e->n_params++].value = v;
  }
  return SCN_OK;
}

/* A parameter's value, or NAN when not given. */
static double param_of(const scn_event_t *e, const char *key) {
  for (unsigned p = 0; p < e->n_params; p++)
    if (strcmp(e->params[p].key, key) == 0) return e->params[p].value;
  return NAN;
}

/* The ranges of a power-supply action's parameters (the rating, the run). */
static int check_psu_event(loader_t *ld, unsigned i, const scn_event_t *e,
                           const scn_scenario_t *s) {
  char f[80];
  const char *need = k_psu_params[e->action - SCN_ACT_POWER_ON];
  double vmax = ld->psu_vmax > 0 ? ld->psu_vmax : 1000.0;
  double imax = ld->psu_imax > 0 ? ld->psu_imax : 1000.0;
  double volts = param_of(e, "volts"), amps = param_of(e, "amps"), dur = param_of(e, "duration");
  if (e->action != SCN_ACT_POWER_OFF && need[0] != '\0') {
    char first[16];
    size_t n = strcspn(need, " ");
    snprintf(first, sizeof first, "%.*s", (int)n, need);
    if (isnan(param_of(e, first)) || (e->action == SCN_ACT_BROWNOUT && isnan(dur)))
      return fail_at(ld, SCN_ESCHEMA, (snprintf(f, sizeof f, "timeline[%u].action", i), f),
                     "%s needs 'params: {%s}'", k_action_names[e->action], need);
  }
  if (!isnan(volts) && !(volts >= 0.0 && volts <= vmax))
    return fail_at(ld, SCN_ERANGE, (snprintf(f, sizeof f, "timeline[%u].params.volts", i), f),
                   "%g V is outside the supply's range [0, %g] V", volts, vmax);
  if (!isnan(amps) && !(amps > 0.0 && amps <= imax))
    return fail_at(ld, SCN_ERANGE, (snprintf(f, sizeof f, "timeline[%u].params.amps", i), f),
                   "%g A is outside the supply's range (0, %g] A", amps, imax);
  if (!isnan(dur) && !(dur > 0.0 && dur <= s->duration))
    return fail_at(ld, SCN_ERANGE, (snprintf(f, sizeof f, "timeline[%u].params.duration", i), f),
                   "duration %g s is not in (0, %g] s (the run)", dur, s->duration);
  return SCN_OK;
}

/* instruments.power_supply: its description loads, the settings fit it. */
static int convert_psu(loader_t *ld, const raw_psu_t *r, scn_scenario_t *s) {
  scn_psu_t *p = &s->psu;
  bench_psu_desc_t d;
  char why[MBIO_PSU_ERROR_MAX + 64];
  resolve(ld->y.file, r->description, p->description, sizeof p->description);
  TRY(path_allowed(ld, "instruments.power_supply.description", p->description));
  int rc = bench_psu_desc_load(p->description, &d, why, sizeof why);
  if (rc != MBIO_PSU_OK)
    return fail_at(ld, rc == MBIO_PSU_EIO ? SCN_EIO : SCN_ESCHEMA,
                   "instruments.power_supply.description",
                   "the supply's description (resolved from the scenario's folder) does not "
                   "load: %s",
                   why);
  ld->psu_vmax = d.voltage_max;
  ld->psu_imax = d.current_max;
  TRY(bench_scenario_quantity(ld, "instruments.power_supply.voltage", r->voltage, BENCH_DIM_VOLTAGE,
                              &p->voltage));
  if (!(p->voltage > 0.0) || (d.voltage_max > 0 && p->voltage > d.voltage_max))
    return fail_at(ld, SCN_ERANGE, "instruments.power_supply.voltage.value",
                   "%g V is not in (0, %g] V (the supply's rating)", p->voltage,
                   d.voltage_max > 0 ? d.voltage_max : (double)INFINITY);
  TRY(bench_scenario_quantity(ld, "instruments.power_supply.current_limit", r->current_limit,
                              BENCH_DIM_CURRENT, &p->current_limit));
  if (!(p->current_limit > 0.0) || (d.current_max > 0 && p->current_limit > d.current_max))
    return fail_at(ld, SCN_ERANGE, "instruments.power_supply.current_limit.value",
                   "%g A is not in (0, %g] A (the supply's rating)", p->current_limit,
                   d.current_max > 0 ? d.current_max : (double)INFINITY);
  p->board_min = 0.0;
  if (r->board_min_voltage) {
    TRY(bench_scenario_quantity(ld, "instruments.power_supply.board_min_voltage",
                                r->board_min_voltage, BENCH_DIM_VOLTAGE, &p->board_min));
    if (!(p->board_min > 0.0 && p->board_min < p->voltage))
      return fail_at(ld, SCN_ERANGE, "instruments.power_supply.board_min_voltage.value",
                     "%g V is not in (0, %g) V (below the supply voltage)", p->board_min,
                     p->voltage);
  }
  p->read_period = 0.1;
  if (r->read_period) {
    TRY(bench_scenario_quantity(ld, "instruments.power_supply.read_period", r->read_period,
                                BENCH_DIM_TIME, &p->read_period));
    if (!(p->read_period >= 0.01 && p->read_period <= 10.0))
      return fail_at(ld, SCN_ERANGE, "instruments.power_supply.read_period.value",
                     "%g s is not in [0.01, 10] s", p->read_period);
  }
  p->present = 1;
  return SCN_OK;
}

/* Mission command text -> MISSION_CMD values (hug/bench_scenario.h). */
int bench_scenario_mission_parse(const char *text, double *v, char *err, size_t errlen) {
  char buf[SCN_TEXT_MAX], *save = NULL;
  unsigned fields = 0;
  int command = 1;
  snprintf(buf, sizeof buf, "%s", text);
  memset(v, 0, sizeof(double) * CANIO_MAX_SIGNALS);
  for (char *t = strtok_r(buf, " \t", &save); t; t = strtok_r(NULL, " \t", &save)) {
    char *val, *end = NULL;
    double x = 0.0;
    if (!strcmp(t, "--surface")) {
      command = 2;
      continue;
    }
    if (!strcmp(t, "--resume")) {
      command = 3;
      continue;
    }
    val = strtok_r(NULL, " \t", &save);
    if (val) x = strtod(val, &end);
    if (!val || *end || !isfinite(x) || !bench_yaml_decimal(val, strlen(val), BYAML_NUM_REAL))
      return snprintf(err, errlen, "'%s' needs a number", t), -1;
    if (!strcmp(t, "--heading") && x >= 0 && x < 360) {
      /* 359.996 travels as 0.00, not clamped to 359.99 */
      v[CANIO_SIG_MISSION_CMD_HEADING] = canio_wrap_deg(
          x, canio_messages[CANIO_MSG_MISSION_CMD].signals[CANIO_SIG_MISSION_CMD_HEADING].factor);
      fields |= 1u;
    } else if (!strcmp(t, "--depth") && x > 0 && x <= 655) {
      v[CANIO_SIG_MISSION_CMD_TARGET_DEPTH] = x;
      fields |= 2u;
    } else if (!strcmp(t, "--angle") && x > 0 && x < 90) {
      v[CANIO_SIG_MISSION_CMD_PATH_ANGLE] = x;
      fields |= 4u;
    } else {
      return snprintf(err, errlen,
                      "'%s %s' is not one of --heading DEG [0, 360), --depth M (0, 655], "
                      "--angle DEG (0, 90), --surface, --resume",
                      t, val),
             -1;
    }
  }
  if (command == 1 && fields == 0) return snprintf(err, errlen, "'%s' commands nothing", text), -1;
  v[CANIO_SIG_MISSION_CMD_COMMAND] = command;
  v[CANIO_SIG_MISSION_CMD_FIELDS] = fields;
  return 0;
}

/* The parameters of a set or fault_on event against k_param_ranges. */
static int check_ranges(loader_t *ld, unsigned i, const scn_event_t *e) {
  const char *fault = e->action == SCN_ACT_FAULT_ON ? k_faults[e->fault] : NULL;
  for (unsigned p = 0; p < e->n_params; p++) {
    const char *key = e->params[p].key;
    double x = e->params[p].value;
    for (size_t k = 0; k < N_RANGES; k++) {
      const char *rf = k_param_ranges[k].fault;
      char pf[80];
      int in;
      if (strcmp(k_param_ranges[k].key, key) != 0) continue;
      if (fault == NULL ? rf != NULL : rf == NULL || (rf[0] != '\0' && strcmp(rf, fault) != 0))
        continue;
      in = (k_param_ranges[k].lo_open ? x > k_param_ranges[k].lo : x >= k_param_ranges[k].lo) &&
           (k_param_ranges[k].hi_open ? x < k_param_ranges[k].hi : x <= k_param_ranges[k].hi);
      snprintf(pf, sizeof pf, "timeline[%u].params.%s", i, key);
      if (in && strcmp(key, "axis") == 0 && x != floor(x))
        return fail_at(ld, SCN_ERANGE, pf, "axis %g is not 0 (p), 1 (q) or 2 (r)", x);
      if (in) break;
      return fail_at(ld, SCN_ERANGE, pf, "%s %g is not in %c%g, %g%c%s", key, x,
                     k_param_ranges[k].lo_open ? '(' : '[', k_param_ranges[k].lo,
                     k_param_ranges[k].hi, k_param_ranges[k].hi_open ? ')' : ']',
                     k_param_ranges[k].unit);
    }
  }
  return SCN_OK;
}

static int convert_event(loader_t *ld, const raw_t *r, unsigned i, scn_scenario_t *s) {
  const raw_ev_t *re = &r->timeline[i];
  scn_event_t *e = &s->events[i];
  char f[PATH_MAX_], hint[96];
#define F(name) (snprintf(f, sizeof f, "timeline[%u].%s", i, name), f)
  e->action = (scn_action_t)re->action;
  e->fault = -1;
  if ((re->at == NULL) == (re->when == NULL))
    return fail_at(ld, SCN_ESCHEMA, (snprintf(f, sizeof f, "timeline[%u]", i), f),
                   "an event has exactly one of 'at' (a time) or 'when' (a condition)");
  if (re->at != NULL) {
    e->has_at = 1;
    TRY(bench_scenario_quantity(ld, F("at"), re->at, BENCH_DIM_TIME, &e->at));
    if (e->at < 0.0 || e->at > s->duration)
      return fail_at(ld, SCN_ERANGE, F("at.value"), "at %g s is outside the run [0, %g] s", e->at,
                     s->duration);
  } else {
    TRY(bench_scenario_cond(ld, F("when"), re->when, s->controller, &e->when));
  }
  if (e->action == SCN_ACT_FAULT_ON || e->action == SCN_ACT_FAULT_OFF) {
    if (re->fault == NULL)
      return fail_at(ld, SCN_ESCHEMA, F("action"), "a fault action needs 'fault'");
    e->fault = fault_find(re->fault);
    if (e->fault < 0) {
      bench_yaml_suggest(hint, sizeof hint, re->fault, k_faults, N_FAULTS, sizeof k_faults[0]);
      return fail_at(ld, SCN_ESIGNAL, F("fault"), "unknown fault '%s'%s", re->fault, hint);
    }
  } else if (re->fault != NULL) {
    return fail_at(ld, SCN_ESCHEMA, F("fault"), "'fault' belongs to fault_on / fault_off");
  }
  if (e->action == SCN_ACT_MISSION) {
    if (re->command == NULL || re->command[0] == '\0')
      return fail_at(ld, SCN_ESCHEMA, F("action"), "a mission action needs 'command'");
    if (s->controller != SCN_CTRL_REFERENCE)
      return fail_at(ld, SCN_ECHECK, F("action"),
                     "mission commands go to the reference controller only");
    bench_yaml_copy(e->command, sizeof e->command, re->command);
    {
      double v[CANIO_MAX_SIGNALS];
      char why[200];
      if (bench_scenario_mission_parse(e->command, v, why, sizeof why) != 0)
        return fail_at(ld, SCN_ESCHEMA, F("command"), "%s", why);
    }
  } else if (re->command != NULL) {
    return fail_at(ld, SCN_ESCHEMA, F("command"), "'command' belongs to mission actions");
  }
  TRY(read_params(ld, i, e));
  if (e->action == SCN_ACT_SET && e->n_params == 0)
    return fail_at(ld, SCN_ESCHEMA, F("action"), "a set action needs 'params: {key: number}'");
  int is_psu = e->action >= SCN_ACT_POWER_ON;
  if (is_psu && !(ld->psu && ld->psu->present))
    return fail_at(ld, SCN_ECHECK, F("action"),
                   "'%s' drives the bench power supply and this scenario has none "
                   "(instruments.power_supply)",
                   k_action_names[e->action]);
  char fparams[256];
  const char *known = e->action == SCN_ACT_SET ? known_params(-1, fparams, sizeof fparams)
                      : e->action == SCN_ACT_FAULT_ON
                          ? known_params(e->fault, fparams, sizeof fparams)
                      : is_psu ? k_psu_params[e->action - SCN_ACT_POWER_ON]
                               : "";
  for (unsigned p = 0; p < e->n_params; p++)
    if (!word_in(known, e->params[p].key)) {
      char pf[80];
      /* a long key is cut to fit: the path only names the field in the message */
      if (snprintf(pf, sizeof pf, "timeline[%u].params.%s", i, e->params[p].key) >= (int)sizeof pf)
        pf[sizeof pf - 1] = '\0';
      if (known[0] == '\0')
        return fail_at(ld, SCN_ESIGNAL, pf, "'%s': a %s event takes no parameters",
                       e->params[p].key, k_action_names[e->action]);
      return fail_at(
          ld, SCN_ESIGNAL, pf, "'%s' is not a parameter of %s (known: %s)", e->params[p].key,
          e->action == SCN_ACT_FAULT_ON ? k_faults[e->fault] : k_action_names[e->action], known);
    }
  if (e->action == SCN_ACT_SET || e->action == SCN_ACT_FAULT_ON) TRY(check_ranges(ld, i, e));
  if (is_psu) TRY(check_psu_event(ld, i, e, s));
  if (e->action == SCN_ACT_FAULT_OFF) {
    int on = 0;
    for (unsigned k = 0; k < i; k++)
      on |= s->events[k].action == SCN_ACT_FAULT_ON && s->events[k].fault == e->fault;
    if (!on)
      return fail_at(ld, SCN_ECHECK, F("fault"), "fault_off '%s' with no fault_on of it before it",
                     k_faults[e->fault]);
  }
#undef F
  return SCN_OK;
}

/* format, id, title, requirements, expect, clock, seed. */
static int convert_head(loader_t *ld, const raw_t *r, scn_scenario_t *s) {
  char f[PATH_MAX_];
  if (strcmp(r->format, "1") != 0)
    return fail_at(ld, SCN_ESCHEMA, "format", "format '%s' is not known; this loader reads 1",
                   r->format);
  if (!is_ident(r->id))
    return fail_at(ld, SCN_ESCHEMA, "id", "'%s' is not an identifier (" SCN_IDENT_RULE ")", r->id);
  bench_yaml_copy(s->id, sizeof s->id, r->id);
  bench_yaml_copy(s->title, sizeof s->title, r->title);
  for (unsigned i = 0; i < r->requirements_count; i++) {
    snprintf(f, sizeof f, "requirements[%u]", i);
    if (!is_ident(r->requirements[i]))
      return fail_at(ld, SCN_ESCHEMA, f, "'%s' is not a requirement id", r->requirements[i]);
    bench_yaml_copy(s->requirements[i], SCN_ID_MAX, r->requirements[i]);
  }
  s->n_requirements = r->requirements_count;
  for (unsigned i = 0; i < r->tags_count; i++) {
    snprintf(f, sizeof f, "tags[%u]", i);
    if (!is_ident(r->tags[i]))
      return fail_at(ld, SCN_ESCHEMA, f, "'%s' is not a tag (" SCN_IDENT_RULE ")", r->tags[i]);
    bench_yaml_copy(s->tags[i], SCN_ID_MAX, r->tags[i]);
  }
  s->n_tags = r->tags_count;
  s->expect = (scn_expect_t)r->expect;
  s->clock = (scn_clock_t)r->clock;
  s->has_seed = present(ld, "seed");
  s->seed = r->seed;
  if (r->realtime) {
    if (s->clock != SCN_CLOCK_REALTIME)
      return fail_at(ld, SCN_ESCHEMA, "realtime",
                     "the realtime limits apply to clock: realtime only (this scenario's clock "
                     "is lockstep)");
    if (r->realtime->max_overruns) {
      bench_rt_limits_t lim = BENCH_RT_LIMITS_DEFAULT;
      char why[256];
      if (bench_rt_limits_parse_overruns(r->realtime->max_overruns, &lim, why, sizeof why) != 0)
        return fail_at(ld, SCN_ERANGE, "realtime.max_overruns", "%s", why);
      s->has_rt_overruns = 1;
      s->rt_overruns = lim.overruns;
      s->rt_overruns_percent = lim.percent;
    }
    if (r->realtime->max_latency) {
      TRY(bench_scenario_quantity(ld, "realtime.max_latency", r->realtime->max_latency,
                                  BENCH_DIM_TIME, &s->rt_max_latency));
      if (!(s->rt_max_latency > 0.0 && s->rt_max_latency <= 3600.0))
        return fail_at(ld, SCN_ERANGE, "realtime.max_latency.value",
                       "max_latency %g s is not in (0, 1 h]", s->rt_max_latency);
    }
  }
  return SCN_OK;
}

/* environment.density or environment.water (a profile file, resolved from
 * the scenario's folder: fixtures/ocean/README.md), one of the two; and
 * initial.start. */
static int convert_water(loader_t *ld, const raw_t *r, scn_scenario_t *s) {
  const raw_env_t *e = &r->environment;
  if (e->density && e->water)
    return fail_at(ld, SCN_ESCHEMA, "environment.water",
                   "give the water's density or its profile (water), not both");
  if (!e->density && !e->water)
    return fail_at(ld, SCN_ESCHEMA, "environment",
                   "the water is missing: give its density (density: {value: 1025, unit: "
                   "kg/m^3}) or its profile (water: FILE, fixtures/ocean/README.md)");
  if (e->density) {
    TRY(bench_scenario_quantity(ld, "environment.density", e->density, BENCH_DIM_DENSITY,
                                &s->density));
    if (s->density < 900.0 || s->density > 1100.0)
      return fail_at(ld, SCN_ERANGE, "environment.density.value",
                     "density %g kg/m^3 is not water (900 .. 1100)", s->density);
  } else {
    resolve(ld->y.file, e->water, s->water, sizeof s->water);
    TRY(path_allowed(ld, "environment.water", s->water));
    plant_env_t env;
    char why[600];
    plant_env_default(&env, 1000.0);
    if (bench_water_load(s->water, &env, why, sizeof why) != 0)
      return fail_at(ld, SCN_EIO, "environment.water",
                     "the water profile (resolved from the scenario's folder) does not load: %s",
                     why);
    s->n_water = (unsigned)env.n_water;
    memcpy(s->water_points, env.water, env.n_water * sizeof env.water[0]);
    s->density = env.density; /* the profile's at the surface */
  }
  s->start_over_ground = 0;
  if (r->initial.start) {
    if (!strcmp(r->initial.start, "over_ground"))
      s->start_over_ground = 1;
    else if (strcmp(r->initial.start, "with_water") != 0)
      return fail_at(ld, SCN_ESCHEMA, "initial.start",
                     "'%s' is not a start: with_water (at rest in the water, drifting with the "
                     "current; the default) or over_ground (at rest over the ground)",
                     r->initial.start);
  }
  return SCN_OK;
}

/* The duration, the water (density, seabed, currents), the initial depth. */
static int convert_environment(loader_t *ld, const raw_t *r, scn_scenario_t *s) {
  char f[PATH_MAX_];
  TRY(bench_scenario_quantity(ld, "duration", r->duration, BENCH_DIM_TIME, &s->duration));
  if (!(s->duration > 0.0) || s->duration > SCN_MAX_DURATION)
    return fail_at(ld, SCN_ERANGE, "duration.value", "duration %g s is not in (0, 7 days]",
                   s->duration);

  TRY(convert_water(ld, r, s));
  TRY(bench_scenario_quantity(ld, "initial.depth", r->initial.depth, BENCH_DIM_LENGTH,
                              &s->initial_depth));
  if (s->initial_depth < 0.0 || s->initial_depth > 11000.0)
    return fail_at(ld, SCN_ERANGE, "initial.depth.value", "depth %g m is not in [0, 11000]",
                   s->initial_depth);
  if (r->environment.seabed != NULL) {
    s->has_seabed = 1;
    TRY(bench_scenario_quantity(ld, "environment.seabed", r->environment.seabed, BENCH_DIM_LENGTH,
                                &s->seabed));
    if (!(s->seabed > s->initial_depth))
      return fail_at(ld, SCN_ERANGE, "environment.seabed.value",
                     "seabed %g m is not below the initial depth %g m", s->seabed,
                     s->initial_depth);
  }
  for (unsigned i = 0; i < r->environment.current_count; i++) {
    const raw_cur_t *c = &r->environment.current[i];
    scn_current_t *o = &s->current[i];
    snprintf(f, sizeof f, "environment.current[%u].depth", i);
    TRY(bench_scenario_quantity(ld, f, &c->depth, BENCH_DIM_LENGTH, &o->depth));
    if (o->depth < 0.0 || (i > 0 && !(o->depth > s->current[i - 1].depth)))
      return fail_at(ld, SCN_ERANGE, strcat(f, ".value"),
                     "current depths must be >= 0 and increasing (%g m)", o->depth);
    snprintf(f, sizeof f, "environment.current[%u].north", i);
    TRY(bench_scenario_quantity(ld, f, &c->north, BENCH_DIM_SPEED, &o->north));
    snprintf(f, sizeof f, "environment.current[%u].east", i);
    TRY(bench_scenario_quantity(ld, f, &c->east, BENCH_DIM_SPEED, &o->east));
    if (hypot(o->north, o->east) > 5.0)
      return fail_at(ld, SCN_ERANGE, (snprintf(f, sizeof f, "environment.current[%u]", i), f),
                     "current %g m/s is faster than 5 m/s", hypot(o->north, o->east));
  }
  s->n_current = r->environment.current_count;
  return SCN_OK;
}

/* The vehicle: exists and loads; the initial state fits it. */
static int convert_vehicle(loader_t *ld, const raw_t *r, scn_scenario_t *s) {
  plant_params_t vp;
  char verr[512];
  int vrc;
  resolve(ld->y.file, r->vehicle, s->vehicle, sizeof s->vehicle);
  TRY(path_allowed(ld, "vehicle", s->vehicle));
  vrc = bench_vehicle_load_text(s->vehicle, ld->vehicle_text, ld->vehicle_len, &vp, NULL, NULL,
                                verr, sizeof verr);
  if (vrc == BENCH_VEHICLE_EIO)
    return fail_at(ld, SCN_EIO, "vehicle",
                   "vehicle file '%s' (resolved from the scenario's "
                   "folder): %s",
                   s->vehicle, verr);
  if (vrc != BENCH_VEHICLE_OK)
    return fail_at(ld, SCN_EVEHICLE, "vehicle", "vehicle file does not load: %s", verr);
  TRY(bench_scenario_quantity(ld, "initial.ballast", r->initial.ballast, BENCH_DIM_VOLUME,
                              &s->initial_ballast));
  if (s->initial_ballast < vp.ballast_min - 1e-12 || s->initial_ballast > vp.ballast_max + 1e-12)
    return fail_at(ld, SCN_ERANGE, "initial.ballast.value",
                   "ballast %g cc is outside the vehicle's range [%g, %g] cc",
                   s->initial_ballast * 1e6, vp.ballast_min * 1e6, vp.ballast_max * 1e6);
  if (r->initial.shifter != NULL) {
    s->has_shifter = 1;
    TRY(bench_scenario_quantity(ld, "initial.shifter", r->initial.shifter, BENCH_DIM_LENGTH,
                                &s->initial_shifter));
    if (s->initial_shifter < vp.shifter_min - 1e-12 || s->initial_shifter > vp.shifter_max + 1e-12)
      return fail_at(ld, SCN_ERANGE, "initial.shifter.value",
                     "shifter %g mm is outside the vehicle's travel [%g, %g] mm",
                     s->initial_shifter * 1e3, vp.shifter_min * 1e3, vp.shifter_max * 1e3);
  }
  return SCN_OK;
}

/* The controller: its kind, mission, arguments and interface agree. */
static int convert_controller(loader_t *ld, const raw_t *r, scn_scenario_t *s) {
  s->controller = (scn_ctrl_kind_t)r->controller.kind;
  s->mission = (scn_mission_t)r->controller.mission;
  if (s->controller == SCN_CTRL_REFERENCE && !present(ld, "controller.mission"))
    return fail_at(ld, SCN_ESCHEMA, "controller", "the reference controller needs 'mission'");
  if (s->controller != SCN_CTRL_REFERENCE &&
      (present(ld, "controller.mission") || r->controller.args != NULL))
    return fail_at(ld, SCN_ESCHEMA,
                   present(ld, "controller.mission") ? "controller.mission" : "controller.args",
                   "mission and args belong to the reference controller");
  if (s->controller == SCN_CTRL_EXTERNAL && r->controller.interface == NULL)
    return fail_at(ld, SCN_ESCHEMA, "controller",
                   "an external controller needs 'interface' (e.g. can0)");
  if (s->controller == SCN_CTRL_NONE && r->controller.interface != NULL)
    return fail_at(ld, SCN_ESCHEMA, "controller.interface", "no controller, no interface");
  if (r->controller.args != NULL) bench_yaml_copy(s->args, sizeof s->args, r->controller.args);
  if (s->controller == SCN_CTRL_REFERENCE) {
    refctl_config_t cfg;
    char why[256];
    refctl_mode_t m = s->mission == SCN_MISSION_THRUSTER ? REFCTL_MODE_THRUSTER
                      : s->mission == SCN_MISSION_HYBRID ? REFCTL_MODE_HYBRID
                                                         : REFCTL_MODE_GLIDE;
    if (refctl_args_parse(s->args, m, s->clock == SCN_CLOCK_REALTIME, &cfg, why, sizeof why) != 0)
      return fail_at(ld, SCN_ESCHEMA, "controller.args", "%s", why);
  }
  if (r->controller.interface != NULL) {
    if (!is_ident(r->controller.interface))
      return fail_at(ld, SCN_ESCHEMA, "controller.interface", "'%s' is not an interface name",
                     r->controller.interface);
    bench_yaml_copy(s->interface, sizeof s->interface, r->controller.interface);
  }
  return SCN_OK;
}

/* Over a water profile the density is the profile's, at every depth: a
 * timeline that sets one density, or a density_change fault, is refused. */
static int water_events(loader_t *ld, const scn_scenario_t *s) {
  if (s->n_water == 0) return SCN_OK;
  size_t nf;
  const char *const *faults = bench_scenario_faults(&nf);
  char f[96];
  for (unsigned i = 0; i < s->n_events; i++) {
    const scn_event_t *e = &s->events[i];
    if (e->action == SCN_ACT_FAULT_ON && e->fault >= 0 && (size_t)e->fault < nf &&
        !strcmp(faults[e->fault], "density_change"))
      return fail_at(ld, SCN_ECHECK, (snprintf(f, sizeof f, "timeline[%u].fault", i), f),
                     "density_change over a water profile (environment.water): the density "
                     "is the profile's at each depth");
    for (unsigned k = 0; e->action == SCN_ACT_SET && k < e->n_params; k++)
      if (!strcmp(e->params[k].key, "density"))
        return fail_at(ld, SCN_ECHECK, (snprintf(f, sizeof f, "timeline[%u].params.density", i), f),
                       "a density over a water profile (environment.water): the density is "
                       "the profile's at each depth");
  }
  return SCN_OK;
}

static int convert(loader_t *ld, const raw_t *r, scn_scenario_t *s) {
  TRY(convert_head(ld, r, s));
  TRY(convert_environment(ld, r, s));
  TRY(convert_vehicle(ld, r, s));
  TRY(convert_controller(ld, r, s));
  ld->psu = &s->psu;
  if (r->instruments && r->instruments->power_supply)
    TRY(convert_psu(ld, r->instruments->power_supply, s));
  for (unsigned i = 0; i < r->timeline_count; i++)
    TRY(convert_event(ld, r, i, s));
  s->n_events = r->timeline_count;
  TRY(water_events(ld, s));
  for (unsigned i = 0; i < r->checks_count; i++)
    TRY(bench_scenario_check(ld, r, i, s));
  s->n_checks = r->checks_count;
  return SCN_OK;
}

/* ======================================================================
 * Public
 * ====================================================================== */
int bench_scenario_load(const char *path, scn_scenario_t *out, char *err, size_t errlen) {
  return bench_scenario_load_text(path, NULL, 0, NULL, 0, out, err, errlen);
}

int bench_scenario_param_range(const char *fault, const char *key, double *lo, double *hi,
                               int *lo_open, int *hi_open, const char **unit) {
  for (size_t i = 0; i < N_RANGES; i++) {
    const char *f = k_param_ranges[i].fault;
    int match = fault == NULL ? f == NULL : f != NULL && (!f[0] || !strcmp(f, fault));
    if (!match || strcmp(k_param_ranges[i].key, key) != 0) continue;
    *lo = k_param_ranges[i].lo;
    *hi = k_param_ranges[i].hi;
    *lo_open = k_param_ranges[i].lo_open;
    *hi_open = k_param_ranges[i].hi_open;
    *unit = k_param_ranges[i].unit;
    return 1;
  }
  return 0;
}

int bench_scenario_load_text(const char *path, const char *text, size_t len,
                             const char *vehicle_text, size_t vehicle_len, scn_scenario_t *out,
                             char *err, size_t errlen) {
  loader_t ld;
  void *data = NULL;
  scn_scenario_t *tmp = NULL;
  int rc;

  memset(&ld, 0, sizeof ld);
  ld.vehicle_text = vehicle_text;
  ld.vehicle_len = vehicle_len;
  rc = bench_yaml_init(&ld.y, &k_yaml, path, out == NULL ? "out" : NULL, err, errlen);
  if (rc == SCN_OK && text != NULL) bench_yaml_use_text(&ld.y, text, len);
  if (rc == SCN_OK) rc = bench_yaml_load(&ld.y, bench_scenario_schema(), &data, cyaml_failure);
  if (rc == SCN_OK) {
    tmp = calloc(1, sizeof *tmp);
    if (tmp == NULL) rc = bench_yaml_fail(&ld.y, SCN_ENOMEM, 0, 0, NULL, "out of memory");
  }
  if (rc == SCN_OK) rc = convert(&ld, data, tmp);
  if (rc == SCN_OK) *out = *tmp;
  free(tmp);
  bench_yaml_done(&ld.y, bench_scenario_schema(), data);
  return rc;
}

const char *bench_scenario_strerror(int code) {
  switch (code) {
  case SCN_OK:
    return "success";
  case SCN_EINVAL:
    return "invalid argument";
  case SCN_EIO:
    return "cannot read the scenario or its vehicle file";
  case SCN_EPARSE:
    return "scenario file is not valid YAML";
  case SCN_ESCHEMA:
    return "scenario file does not follow the format";
  case SCN_ERANGE:
    return "value out of range in the scenario file";
  case SCN_EUNIT:
    return "unit not accepted in the scenario file";
  case SCN_ESIGNAL:
    return "unknown signal, event or fault in the scenario file";
  case SCN_ECHECK:
    return "a check in the scenario can never be evaluated";
  case SCN_ENOMEM:
    return "out of memory loading the scenario";
  case SCN_EVEHICLE:
    return "the scenario's vehicle file does not load";
  default:
    return "unknown scenario error";
  }
}

const scn_signal_t *bench_scenario_signals(size_t *count) {
  if (count != NULL) *count = N_SIGNALS;
  return k_signals;
}

const char *const *bench_scenario_faults(size_t *count) {
  if (count != NULL) *count = N_FAULTS;
  return k_faults;
}
