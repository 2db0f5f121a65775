/*
 * campaign.c - the campaign file: loading (the bench's YAML helper), the
 * checks against the scenarios' keys, and the expansion into runs.  See
 * hug/bench_campaign.h and fixtures/campaigns/README.md.
 */
#include "hug/bench_campaign.h"

#include <cyaml/cyaml.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <gsl/gsl_cdf.h>

#include "hug/bench_unit.h"
#include "hug/bench_yaml.h"
#include "hug/plant_sensors.h"

#define MAX_FILE (256u * 1024u)
/* a scenario's path: what the runs and bench_set_open() keep whole */
#define SCENARIO_PATH_MAX (SCN_PATH_MAX < CAMP_PATH_MAX ? SCN_PATH_MAX : CAMP_PATH_MAX)

/* ======================================================================
 * Schema
 * ====================================================================== */
typedef struct {
  char *key;
  char **values;
  unsigned values_count;
  int *dist;
  char *mean, *sd, *lo, *hi;
} raw_param_t;

typedef struct {
  char *format, *id;
  char *seed, *samples; /* decimal digits, read by read_decimal() (libcyaml's
                           integers take 0x10 and wrap -1) */
  char **scenarios;
  unsigned scenarios_count;
  char **tags;
  unsigned tags_count;
  raw_param_t *parameters;
  unsigned parameters_count;
} raw_t;

#define REQ CYAML_FLAG_POINTER
#define OPT (CYAML_FLAG_POINTER | CYAML_FLAG_OPTIONAL)
#define STR(key, flags, st, m, max) CYAML_FIELD_STRING_PTR(key, flags, st, m, 0, max)

static const cyaml_strval_t k_dists[] = {
    {"uniform", CAMP_UNIFORM}, {"normal", CAMP_NORMAL}, {"truncnormal", CAMP_TRUNCNORMAL}};
static const cyaml_schema_value_t k_value = {
    CYAML_VALUE_STRING(CYAML_FLAG_POINTER, char, 0, SCN_SET_VALUE_MAX - 1)};
static const cyaml_schema_value_t k_path = {
    CYAML_VALUE_STRING(CYAML_FLAG_POINTER, char, 1, CAMP_PATH_MAX - 1)};
static const cyaml_schema_value_t k_tag = {
    CYAML_VALUE_STRING(CYAML_FLAG_POINTER, char, 1, CAMP_ID_MAX - 1)};

static const cyaml_schema_field_t k_param[] = {
    STR("key", REQ, raw_param_t, key, SCN_SET_KEY_MAX - 1),
    CYAML_FIELD_SEQUENCE("values", OPT, raw_param_t, values, &k_value, 0, CAMP_MAX_VALUES),
    CYAML_FIELD_ENUM_PTR("dist", OPT | CYAML_FLAG_STRICT, raw_param_t, dist, k_dists,
                         CYAML_ARRAY_LEN(k_dists)),
    STR("mean", OPT, raw_param_t, mean, 47),
    STR("sd", OPT, raw_param_t, sd, 47),
    STR("lo", OPT, raw_param_t, lo, 47),
    STR("hi", OPT, raw_param_t, hi, 47),
    CYAML_FIELD_END};
static const cyaml_schema_value_t k_param_entry = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_DEFAULT, raw_param_t, k_param)};

static const cyaml_schema_field_t k_top[] = {
    STR("format", REQ, raw_t, format, 16),
    STR("id", REQ, raw_t, id, CAMP_ID_MAX - 1),
    STR("seed", REQ, raw_t, seed, 47),
    STR("samples", OPT, raw_t, samples, 47),
    CYAML_FIELD_SEQUENCE("scenarios", CYAML_FLAG_POINTER, raw_t, scenarios, &k_path, 0,
                         CAMP_MAX_SCENARIOS),
    CYAML_FIELD_SEQUENCE("tags", OPT, raw_t, tags, &k_tag, 0, 32),
    CYAML_FIELD_SEQUENCE("parameters", OPT, raw_t, parameters, &k_param_entry, 0, CAMP_MAX_PARAMS),
    CYAML_FIELD_END};
static const cyaml_schema_value_t k_schema = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_POINTER, raw_t, k_top)};

static const bench_yaml_cfg_t k_yaml = {
    .api = "bench_campaign_load",
    .kind = "campaign",
    .flags = BYAML_INDEX_PATHS | BYAML_READ_BARE_ERRNO | BYAML_READ_REGULAR,
    .file_max = MAX_FILE,
    .code = {CAMP_EINVAL, CAMP_EIO, CAMP_EPARSE, CAMP_ESCHEMA, CAMP_ENOMEM},
    .not_mapping = "a campaign file is a YAML mapping (format: 1, id: ..., seed: ..., ...)",
    .no_data = "the file holds no campaign",
    .too_large = "larger than 256 KiB; not a campaign file",
};

/* libcyaml's error log -> a message at its place: an unknown key and a
 * missing field as every loader words them (bench_yaml_schema_fail). */
static int cyaml_failure(bench_yaml_doc_t *d, cyaml_err_t e) {
  char w[256];
  bench_yaml_cyerr_t ce;
  unsigned line, col;
  int rc;
  bench_yaml_copy(w, sizeof w, bench_yaml_log_what(d));
  rc = bench_yaml_cyaml_error(d, e, w, &ce);
  if (rc != CAMP_OK) return rc;
  if (ce.kind != BYAML_CY_OTHER) return bench_yaml_schema_fail(d, CAMP_ESCHEMA, &k_schema, &ce);
  bench_yaml_value_pos(d, ce.path, &line, &col);
  if (bench_yaml_after(w, "Invalid ENUM value: ") != NULL)
    return bench_yaml_fail(d, CAMP_ESCHEMA, line, col, ce.path,
                           "'%s' is not a distribution (uniform, normal or truncnormal)",
                           w + strlen("Invalid ENUM value: "));
  return bench_yaml_fail(d, CAMP_ESCHEMA, line, col, ce.path, "%s",
                         w[0] != '\0' ? w : cyaml_strerror(e));
}

/* ======================================================================
 * Numbers and units
 * ====================================================================== */
/* The shortest %g that reads back as x. */
static void fmt_num(char *buf, size_t n, double x) {
  for (int p = 15; p <= 17; p++) {
    snprintf(buf, n, "%.*g", p, x);
    if (strtod(buf, NULL) == x) return;
  }
}

/* "NUMBER [UNIT]" -> the number and the unit ("" when none).  0 or -1. */
static int split_num(const char *s, double *x, char *unit, size_t un) {
  char *end;
  while (*s == ' ')
    s++;
  errno = 0;
  *x = strtod(s, &end);
  if (end == s || errno == ERANGE || !isfinite(*x)) return -1;
  while (*end == ' ')
    end++;
  bench_yaml_copy(unit, un, end);
  size_t l = strlen(unit);
  while (l > 0 && unit[l - 1] == ' ')
    unit[--l] = '\0';
  return 0;
}

/* x in unit -> SI for a key whose SI unit is si (the dimension whose SI
 * unit it is and that takes unit).  0 or -1. */
static int to_si(const char *si, const char *unit, double x, double *out) {
  if (si == NULL || unit[0] == '\0') {
    *out = x;
    return 0;
  }
  for (int d = 0; d < BENCH_DIM_COUNT; d++)
    if (strcmp(bench_unit_si((bench_unit_dim_t)d), si) == 0 &&
        bench_unit_find((bench_unit_dim_t)d, unit) != NULL &&
        bench_unit_to_si((bench_unit_dim_t)d, unit, x, NULL, out) == BENCH_UNIT_OK)
      return 0;
  return -1;
}

/* A value's text as --set reads it -> SI for the key (info), base its value
 * in the file (SI; NAN when unknown).  0, or -1 when it is not a number. */
static int value_si(const scn_key_info_t *info, double base, const char *text, double *out) {
  char unit[48];
  double x;
  if (text[0] == '*') {
    if (split_num(text + 1, &x, unit, sizeof unit) != 0 || unit[0] || !isfinite(base)) return -1;
    *out = base * x;
    return 0;
  }
  if (split_num(text, &x, unit, sizeof unit) != 0) return -1;
  if (info->kind == SCN_KEY_QUANTITY && unit[0] == '\0')
    bench_yaml_copy(unit, sizeof unit, info->unit);
  if (info->kind != SCN_KEY_QUANTITY && unit[0]) return -1;
  return to_si(info->kind == SCN_KEY_QUANTITY ? info->si_unit : NULL, unit, x, out);
}

/* The key's value in the file, SI (NAN when absent or not a number). */
static double base_si(const scn_key_info_t *info) {
  double x = NAN;
  scn_key_info_t i2 = *info;
  if (!info->present || value_si(&i2, NAN, info->value, &x) != 0) return NAN;
  return x;
}

/* ======================================================================
 * Scenarios
 * ====================================================================== */
typedef struct {
  bench_yaml_doc_t y;
  bench_campaign_t *c;
  bench_set_t **sets;   /* one per scenario, as in the files */
  double *base;         /* [scenario][param]: the key's value in the file, SI */
  scn_key_info_t *info; /* [scenario][param] */
  scn_scenario_t *scn;  /* what a check loads into */
} loader_t;

#define fail_at(ld, code, field, ...)                                                              \
  bench_yaml_fail_at(&(ld)->y, code, field, BYAML_VALUE, __VA_ARGS__)

/* What byte i of text is, for a message that must not print it. */
static void byte_name(const char *text, size_t i, char *buf, size_t n) {
  unsigned char b = (unsigned char)text[i];
  if (b == '\n')
    snprintf(buf, n, "a newline");
  else if (b < 0x20 || b == 0x7f)
    snprintf(buf, n, "a control character (0x%02X)", b);
  else if (b >= 0x80)
    snprintf(buf, n, "a byte 0x%02X", b);
  else
    snprintf(buf, n, "'%c'", b);
}

/* A key or grid value (text at field, what it is): not empty, no control
 * characters (they would reach a terminal, a shell, a batch script). */
static int check_text(loader_t *ld, const char *field, const char *what, const char *text) {
  if (text[0] == '\0')
    return fail_at(ld, CAMP_ESCHEMA, field, "an empty %s (--set takes KEY=VALUE, both given)",
                   what);
  size_t n = strlen(text);
  for (size_t i = 0; i < n;) {
    size_t u = bench_yaml_utf8_len(text + i, n - i);
    const unsigned char c = (unsigned char)text[i];
    if (u == 0)
      return fail_at(ld, CAMP_ESCHEMA, field, "the %s is not UTF-8 (byte %zu, 0x%02X)", what, i + 1,
                     c);
    if (c < 0x20 || c == 0x7f || (u == 2 && c == 0xc2 && (unsigned char)text[i + 1] <= 0x9f)) {
      char b[48];
      byte_name(text, i, b, sizeof b);
      return fail_at(ld, CAMP_ESCHEMA, field, "the %s has %s at byte %zu: no control characters",
                     what, b, i + 1);
    }
    i += u;
  }
  return CAMP_OK;
}

static int by_str(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

static int add_scenario(loader_t *ld, const char *path, const raw_t *r, const char *field) {
  bench_campaign_t *c = ld->c;
  char err[1024];
  scn_scenario_t *s;
  for (unsigned i = 0; i < c->n_scenarios; i++)
    if (strcmp(c->scenarios[i].path, path) == 0) return CAMP_OK;
  if (c->n_scenarios == CAMP_MAX_SCENARIOS)
    return fail_at(ld, CAMP_ESCHEMA, field, "more than %d scenarios", CAMP_MAX_SCENARIOS);
  if ((s = malloc(sizeof *s)) == NULL) return fail_at(ld, CAMP_ENOMEM, field, "out of memory");
  if (bench_scenario_load(path, s, err, sizeof err) != SCN_OK) {
    free(s);
    return fail_at(ld, CAMP_EIO, field, "%s", err);
  }
  int keep = r->tags_count == 0;
  for (unsigned t = 0; t < r->tags_count && !keep; t++)
    for (unsigned k = 0; k < s->n_tags; k++)
      if (strcmp(r->tags[t], s->tags[k]) == 0) keep = 1;
  if (keep) {
    bench_campaign_scenario_t *e = &c->scenarios[c->n_scenarios++];
    bench_yaml_copy(e->path, sizeof e->path, path);
    bench_yaml_copy(e->id, sizeof e->id, s->id);
  }
  free(s);
  return CAMP_OK;
}

/* The *.yaml of folder path (not its subfolders), every one of them read
 * and then sorted (strcmp: not the folder's order, not the locale's):
 * *names (n of them, the caller frees each and the array).  More than
 * CAMP_MAX_SCENARIOS is an error (none is dropped silently). */
static int list_folder(loader_t *ld, const char *path, const char *field, char ***names,
                       size_t *n) {
  DIR *d = opendir(path);
  if (d == NULL) return fail_at(ld, CAMP_EIO, field, "%s: %s", path, strerror(errno));
  size_t cap = 0;
  int rc = CAMP_OK;
  struct dirent *de;
  errno = 0;
  while (rc == CAMP_OK && (de = readdir(d)) != NULL) {
    size_t dl = strlen(de->d_name);
    if (dl <= 5 || strcmp(de->d_name + dl - 5, ".yaml") != 0) continue;
    if (*n == cap) {
      char **m = realloc(*names, (cap = cap ? 2 * cap : 64) * sizeof *m);
      if (m == NULL)
        rc = fail_at(ld, CAMP_ENOMEM, field, "out of memory");
      else
        *names = m;
    }
    if (rc == CAMP_OK && ((*names)[*n] = strdup(de->d_name)) == NULL)
      rc = fail_at(ld, CAMP_ENOMEM, field, "out of memory");
    else if (rc == CAMP_OK)
      (*n)++;
    errno = 0;
  }
  if (rc == CAMP_OK && errno != 0)
    rc = fail_at(ld, CAMP_EIO, field, "%s: %s", path, strerror(errno));
  closedir(d);
  if (rc == CAMP_OK && *n > CAMP_MAX_SCENARIOS)
    rc = fail_at(ld, CAMP_ESCHEMA, field, "%s holds %zu scenario files (*.yaml): at most %d", path,
                 *n, CAMP_MAX_SCENARIOS);
  if (rc == CAMP_OK && *n > 0) qsort(*names, *n, sizeof **names, by_str);
  return rc;
}

/* Every scenario entry: a file, or a folder (its *.yaml, sorted). */
static int find_scenarios(loader_t *ld, const raw_t *r) {
  bench_campaign_t *c = ld->c;
  char dir[CAMP_PATH_MAX], field[64], path[2 * CAMP_PATH_MAX + 2];
  const char *slash = strrchr(c->file, '/');
  snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - c->file) : 0, c->file);
  c->scenarios = calloc(CAMP_MAX_SCENARIOS, sizeof *c->scenarios);
  if (c->scenarios == NULL) return fail_at(ld, CAMP_ENOMEM, "scenarios", "out of memory");
  for (unsigned i = 0; i < r->scenarios_count; i++) {
    const char *e = r->scenarios[i];
    struct stat st;
    snprintf(field, sizeof field, "scenarios[%u]", i);
    int rc0 = check_text(ld, field, "path", e);
    if (rc0 != CAMP_OK) return rc0;
    int pl = e[0] == '/' || dir[0] == '\0' ? snprintf(path, sizeof path, "%s", e)
                                           : snprintf(path, sizeof path, "%s/%s", dir, e);
    if (pl < 0 || (size_t)pl >= SCENARIO_PATH_MAX)
      return fail_at(ld, CAMP_ESCHEMA, field, "the path is longer than %d bytes",
                     SCENARIO_PATH_MAX - 1);
    size_t l = strlen(path);
    while (l > 1 && path[l - 1] == '/')
      path[--l] = '\0';
    if (stat(path, &st) != 0)
      return fail_at(ld, CAMP_EIO, field, "%s: %s (a path relative to the campaign file)", path,
                     strerror(errno));
    if (!S_ISDIR(st.st_mode)) {
      int rc = add_scenario(ld, path, r, field);
      if (rc != CAMP_OK) return rc;
      continue;
    }
    char **names = NULL;
    size_t n = 0;
    int rc = list_folder(ld, path, field, &names, &n);
    for (size_t k = 0; k < n; k++) {
      char p2[CAMP_PATH_MAX];
      int l2 = snprintf(p2, sizeof p2, "%s/%s", path, names[k]);
      if (rc == CAMP_OK && (l2 < 0 || (size_t)l2 >= SCENARIO_PATH_MAX))
        rc = fail_at(ld, CAMP_ESCHEMA, field, "%s/%s: the path is longer than %d bytes", path,
                     names[k], SCENARIO_PATH_MAX - 1);
      if (rc == CAMP_OK) rc = add_scenario(ld, p2, r, field);
      free(names[k]);
    }
    free(names);
    if (rc != CAMP_OK) return rc;
  }
  if (c->n_scenarios == 0)
    return fail_at(ld, CAMP_EEMPTY, "scenarios", "no scenario%s: an empty campaign",
                   r->tags_count ? " has one of the campaign's tags" : "");
  /* sorted by id (then path); ids unique */
  for (unsigned i = 1; i < c->n_scenarios; i++)
    for (unsigned j = i; j > 0; j--) {
      bench_campaign_scenario_t *a = &c->scenarios[j - 1], *b = &c->scenarios[j];
      int k = strcmp(a->id, b->id);
      if (k == 0)
        return fail_at(ld, CAMP_ESCHEMA, "scenarios", "%s and %s have the same id '%s'", a->path,
                       b->path, a->id);
      if (k < 0) break;
      bench_campaign_scenario_t t = *a;
      *a = *b;
      *b = t;
    }
  return CAMP_OK;
}

/* ======================================================================
 * Parameters
 * ====================================================================== */
/* Checks a dispersion's bound (text at field) of parameter p against the
 * scenarios: a number; x its value in SI (or the factor). */
static int read_bound(loader_t *ld, unsigned p, const char *name, const char *text, double *x,
                      int is_spread) {
  bench_campaign_param_t *cp = &ld->c->params[p];
  char field[96], unit[48];
  snprintf(field, sizeof field, "parameters[%u].%s", p, name);
  if (text == NULL)
    return fail_at(ld, CAMP_ESCHEMA, field, "required by dist %s",
                   bench_campaign_kind_name(cp->kind));
  int mult = text[0] == '*';
  if (mult != cp->mult)
    return fail_at(ld, CAMP_ESCHEMA, field,
                   "'%s': give every number of a distribution as a factor (\"*0.8\") or none",
                   text);
  double v;
  if (mult) {
    if (split_num(text + 1, &v, unit, sizeof unit) != 0 || unit[0])
      return fail_at(ld, CAMP_ESCHEMA, field, "'%s' is not a factor (*NUMBER)", text);
    *x = v;
  } else {
    /* in SI for the first scenario's key (the unit is the key's: the same in every scenario) */
    const scn_key_info_t *info = &ld->info[p];
    if (value_si(info, NAN, text, &v) != 0)
      return fail_at(ld, CAMP_ESCHEMA, field, "'%s' is not a number (NUMBER, NUMBER UNIT%s%s)",
                     text, info->kind == SCN_KEY_QUANTITY ? " in " : "",
                     info->kind == SCN_KEY_QUANTITY ? info->si_unit : "");
    if (is_spread) { /* a spread: its difference from zero (a unit with an offset) */
      double x0, z;
      char zt[64];
      if (split_num(text, &x0, unit, sizeof unit) == 0) {
        snprintf(zt, sizeof zt, "0%s%s", unit[0] ? " " : "", unit);
        if (value_si(info, NAN, zt, &z) == 0) v -= z;
      }
    }
    *x = v;
  }
  bench_yaml_copy(cp->text[name[0] == 'm'   ? 0
                           : name[0] == 's' ? 1
                           : name[0] == 'l' ? 2
                                            : 3],
                  sizeof cp->text[0], text);
  return CAMP_OK;
}

/* a .. b (SI) inside the key's range in scenario s. */
static int inside(const scn_key_info_t *in, double a, double b) {
  if (!in->has_range) return 1;
  if (a > b) {
    double t = a;
    a = b;
    b = t;
  }
  int lo_ok = in->lo_open ? a > in->lo : a >= in->lo;
  int hi_ok = in->hi_open ? b < in->hi : b <= in->hi;
  return lo_ok && hi_ok;
}

/* " (above 900 .. 1100 kg/m^3)": the key's range, into buf. */
static void range_text(const scn_key_info_t *in, char *buf, size_t n) {
  const char *unit = in->kind == SCN_KEY_QUANTITY && strcmp(in->si_unit, "1") ? in->si_unit : "";
  char r1[32], r2[32];
  fmt_num(r1, sizeof r1, in->lo);
  fmt_num(r2, sizeof r2, in->hi);
  snprintf(buf, n, "%s%s .. %s%s%s%s", in->lo_open ? "above " : "", r1, in->hi_open ? "below " : "",
           r2, unit[0] ? " " : "", unit);
}

/* Scenario s loaded with parameter p set to text alone (at field): the
 * loaders' checks of one grid value. */
static int check_alone(loader_t *ld, unsigned s, unsigned p, const char *text, const char *field) {
  bench_campaign_t *c = ld->c;
  char err[1024];
  const char *path = c->scenarios[s].path, *key = c->params[p].key;
  bench_set_t *st = NULL;
  int rc = bench_set_open(path, &st, err, sizeof err), applied = 0;
  if (rc == SCN_OK) rc = bench_set_apply(st, key, text, err, sizeof err);
  if (rc == SCN_OK) applied = 1, rc = bench_set_load(st, ld->scn, err, sizeof err);
  bench_set_close(st);
  if (rc == SCN_OK) return CAMP_OK;
  if (rc == SCN_ENOMEM) return fail_at(ld, CAMP_ENOMEM, field, "out of memory");
  return fail_at(ld, CAMP_ERANGE, field, "%s%s--set %s=%s: %s", applied ? "" : path,
                 applied ? "" : ": ", key, text, err);
}

/* Each distinct value of each grid alone, in every scenario. */
static int check_grids(loader_t *ld) {
  bench_campaign_t *c = ld->c;
  char field[96];
  for (unsigned p = 0; p < c->n_params; p++) {
    const bench_campaign_param_t *cp = &c->params[p];
    for (unsigned s = 0; s < c->n_scenarios && cp->kind == CAMP_GRID; s++)
      for (unsigned v = 0; v < cp->n_values; v++) {
        unsigned w = 0;
        while (w < v && strcmp(cp->values[w], cp->values[v]) != 0)
          w++;
        if (w < v) continue;
        snprintf(field, sizeof field, "parameters[%u].values[%u]", p, v);
        int rc = check_alone(ld, s, p, cp->values[v], field);
        if (rc != CAMP_OK) return rc;
      }
  }
  return CAMP_OK;
}

/* Parameter p's key: a text, given once, not the seed, and known to every
 * scenario (its info and its value in each file kept). */
static int check_key(loader_t *ld, const raw_param_t *rp, unsigned p) {
  bench_campaign_t *c = ld->c;
  bench_campaign_param_t *cp = &c->params[p];
  char field[96], err[1024];
  snprintf(field, sizeof field, "parameters[%u].key", p);
  bench_yaml_copy(cp->key, sizeof cp->key, rp->key);
  int rc = check_text(ld, field, "key", cp->key);
  if (rc != CAMP_OK) return rc;
  for (unsigned q = 0; q < p; q++)
    if (strcmp(c->params[q].key, cp->key) == 0)
      return fail_at(ld, CAMP_ESCHEMA, field, "'%s' is also parameters[%u]", cp->key, q);
  if (strcmp(cp->key, "seed") == 0)
    return fail_at(ld, CAMP_ESCHEMA, field, "the runs' seeds come from the campaign's seed");
  for (unsigned s = 0; s < c->n_scenarios; s++) {
    scn_key_info_t *in = &ld->info[s * CAMP_MAX_PARAMS + p];
    if (bench_set_key(ld->sets[s], cp->key, in, err, sizeof err) != SCN_OK)
      return fail_at(ld, CAMP_ESCHEMA, field, "%s: %s", c->scenarios[s].path, err);
    ld->base[s * CAMP_MAX_PARAMS + p] = base_si(in);
    for (unsigned q = 0; q < p; q++) /* two spellings of one field */
      if (bench_set_same_field(ld->info[s * CAMP_MAX_PARAMS + q].canon, in->canon))
        return fail_at(ld, CAMP_ESCHEMA, field,
                       "'%s' and parameters[%u] '%s' set the same field ('%s' and '%s' in %s): "
                       "give it once",
                       cp->key, q, c->params[q].key, in->canon,
                       ld->info[s * CAMP_MAX_PARAMS + q].canon, c->scenarios[s].path);
  }
  return CAMP_OK;
}

/* Parameter p as a grid (values, no dist). */
static int check_grid(loader_t *ld, const raw_param_t *rp, unsigned p) {
  bench_campaign_param_t *cp = &ld->c->params[p];
  char field[96];
  int rc;
  snprintf(field, sizeof field, "parameters[%u]", p);
  char vf[96];
  snprintf(vf, sizeof vf, "parameters[%u].values", p);
  if (rp->values == NULL && bench_yaml_find(&ld->y, vf) != NULL)
    return fail_at(ld, CAMP_EEMPTY, vf, "an empty grid: the campaign has zero runs");
  if (rp->values == NULL)
    return fail_at(ld, CAMP_ESCHEMA, field, "give 'values' (a grid) or 'dist' (a dispersion)");
  if (rp->mean || rp->sd || rp->lo || rp->hi)
    return fail_at(ld, CAMP_ESCHEMA, field, "mean, sd, lo and hi belong to a 'dist'");
  snprintf(field, sizeof field, "parameters[%u].values", p);
  if (rp->values_count == 0)
    return fail_at(ld, CAMP_EEMPTY, field, "an empty grid: the campaign has zero runs");
  cp->kind = CAMP_GRID;
  cp->n_values = rp->values_count;
  cp->values = calloc(rp->values_count, sizeof *cp->values);
  if (cp->values == NULL) return fail_at(ld, CAMP_ENOMEM, field, "out of memory");
  for (unsigned v = 0; v < rp->values_count; v++) {
    bench_yaml_copy(cp->values[v], sizeof cp->values[0], rp->values[v]);
    snprintf(field, sizeof field, "parameters[%u].values[%u]", p, v);
    if ((rc = check_text(ld, field, "value", cp->values[v])) != CAMP_OK) return rc;
  }
  return CAMP_OK;
}

/* The values a draw of parameter p can take, against every scenario's
 * range. */
static int check_draws(loader_t *ld, unsigned p) {
  bench_campaign_t *c = ld->c;
  const bench_campaign_param_t *cp = &c->params[p];
  char field[96];
  snprintf(field, sizeof field, "parameters[%u].%s", p, cp->kind == CAMP_NORMAL ? "mean" : "hi");
  if (cp->kind != CAMP_NORMAL && !(cp->lo < cp->hi))
    return fail_at(ld, CAMP_ESCHEMA, field, "hi must be above lo");
  if (cp->kind == CAMP_TRUNCNORMAL &&
      !(cp->mean > cp->lo - 3 * cp->sd && cp->mean < cp->hi + 3 * cp->sd))
    return fail_at(ld, CAMP_ESCHEMA, field, "the mean lies more than 3 sd outside lo .. hi");
  /* the values a draw can take, against every scenario's range */
  for (unsigned s = 0; s < c->n_scenarios; s++) {
    const scn_key_info_t *in = &ld->info[s * CAMP_MAX_PARAMS + p];
    double base = ld->base[s * CAMP_MAX_PARAMS + p], a, b;
    if (cp->kind == CAMP_NORMAL)
      a = cp->mean - 4 * cp->sd, b = cp->mean + 4 * cp->sd;
    else
      a = cp->lo, b = cp->hi;
    if (cp->mult) {
      if (!isfinite(base)) {
        snprintf(field, sizeof field, "parameters[%u].%s", p,
                 cp->kind == CAMP_UNIFORM ? "lo" : "mean");
        return fail_at(ld, CAMP_ESCHEMA, field, "a factor of a value %s does not have",
                       c->scenarios[s].path);
      }
      a *= base, b *= base;
    }
    if (!inside(in, a, b)) {
      const char *unit =
          in->kind == SCN_KEY_QUANTITY && strcmp(in->si_unit, "1") ? in->si_unit : "";
      if (cp->kind != CAMP_NORMAL) /* the bound that is outside */
        snprintf(field, sizeof field, "parameters[%u].%s", p,
                 inside(in, a, a) == (cp->mult && base < 0) ? "lo" : "hi");
      char t1[32], t2[32], range[96];
      fmt_num(t1, sizeof t1, a < b ? a : b);
      fmt_num(t2, sizeof t2, a < b ? b : a);
      range_text(in, range, sizeof range);
      return fail_at(ld, CAMP_ERANGE, field,
                     "%s %s .. %s%s%s%s lie outside the range of '%s' (%s)%s",
                     cp->kind == CAMP_NORMAL ? "mean +- 4 sd," : "the bounds,", t1, t2,
                     unit[0] ? " " : "", unit, cp->mult ? " (SI)" : "", cp->key, range,
                     cp->kind == CAMP_NORMAL ? "; bound it with dist truncnormal" : "");
    }
  }
  return CAMP_OK;
}

static int check_param(loader_t *ld, const raw_param_t *rp, unsigned p) {
  bench_campaign_t *c = ld->c;
  bench_campaign_param_t *cp = &c->params[p];
  char field[96];
  int rc = check_key(ld, rp, p);
  if (rc != CAMP_OK) return rc;
  if (rp->dist == NULL) return check_grid(ld, rp, p);
  cp->kind = (bench_campaign_kind_t)*rp->dist;
  snprintf(field, sizeof field, "parameters[%u]", p);
  if (rp->values != NULL)
    return fail_at(ld, CAMP_ESCHEMA, field,
                   "'values' (a grid) and 'dist' (a dispersion): give one");
  const scn_key_info_t *in0 = &ld->info[p];
  if (in0->kind != SCN_KEY_QUANTITY && in0->kind != SCN_KEY_NUMBER) {
    snprintf(field, sizeof field, "parameters[%u].dist", p);
    return fail_at(ld, CAMP_ESCHEMA, field, "'%s' is not a number: it can only be a grid", cp->key);
  }
  const char *first = cp->kind == CAMP_UNIFORM ? rp->lo : rp->mean;
  cp->mult = first != NULL && first[0] == '*';
  if (cp->kind == CAMP_UNIFORM) {
    snprintf(field, sizeof field, "parameters[%u]", p);
    if (rp->mean || rp->sd) return fail_at(ld, CAMP_ESCHEMA, field, "uniform takes lo and hi only");
    rc = read_bound(ld, p, "lo", rp->lo, &cp->lo, 0);
    if (rc == CAMP_OK) rc = read_bound(ld, p, "hi", rp->hi, &cp->hi, 0);
  } else {
    rc = read_bound(ld, p, "mean", rp->mean, &cp->mean, 0);
    if (rc == CAMP_OK) rc = read_bound(ld, p, "sd", rp->sd, &cp->sd, 1);
    if (rc == CAMP_OK && cp->kind == CAMP_NORMAL && (rp->lo || rp->hi))
      return fail_at(ld, CAMP_ESCHEMA, field,
                     "normal takes mean and sd (bounds: dist truncnormal)");
    if (rc == CAMP_OK && cp->kind == CAMP_TRUNCNORMAL)
      rc = read_bound(ld, p, "lo", rp->lo, &cp->lo, 0);
    if (rc == CAMP_OK && cp->kind == CAMP_TRUNCNORMAL)
      rc = read_bound(ld, p, "hi", rp->hi, &cp->hi, 0);
    snprintf(field, sizeof field, "parameters[%u].sd", p);
    if (rc == CAMP_OK && !(cp->sd > 0.0))
      return fail_at(ld, CAMP_ESCHEMA, field, "sd must be above zero");
  }
  if (rc != CAMP_OK) return rc;
  return check_draws(ld, p);
}

/* ======================================================================
 * Expansion
 * ====================================================================== */
/* The truncated normal by its inverse CDF: u uniform over Phi(a) ..
 * Phi(b) (a, b the bounds in sd from the mean), z = Phi^-1(u); in the
 * upper tail through Q = 1 - Phi, whose small values keep their digits
 * (the loader keeps the mean within 3 sd of lo .. hi: neither underflows). */
static double draw_truncnormal(const bench_campaign_param_t *p, plant_rng_t *r) {
  double a = (p->lo - p->mean) / p->sd, b = (p->hi - p->mean) / p->sd, u = plant_rng_uniform(r), z;
  if (a > 0.0) {
    double qa = gsl_cdf_ugaussian_Q(a), qb = gsl_cdf_ugaussian_Q(b);
    z = gsl_cdf_ugaussian_Qinv(qa - (qa - qb) * u);
  } else {
    double pa = gsl_cdf_ugaussian_P(a), pb = gsl_cdf_ugaussian_P(b);
    z = gsl_cdf_ugaussian_Pinv(pa + (pb - pa) * u);
  }
  double x = p->mean + p->sd * (z > a ? (z < b ? z : b) : a); /* (rounding; Pinv(0) = -inf) */
  return x < p->lo ? p->lo : x > p->hi ? p->hi : x;
}

static double draw(const bench_campaign_param_t *p, plant_rng_t *r) {
  switch (p->kind) {
  case CAMP_UNIFORM:
    return p->lo + (p->hi - p->lo) * plant_rng_uniform(r);
  case CAMP_NORMAL:
    return p->mean + p->sd * plant_rng_gauss(r);
  default:
    return draw_truncnormal(p, r);
  }
}

/* The --set text of drawn value x of p for scenario info in. */
static void drawn_text(const bench_campaign_param_t *p, const scn_key_info_t *in, double x,
                       char *out, size_t n) {
  char num[40];
  fmt_num(num, sizeof num, x);
  if (p->mult)
    snprintf(out, n, "*%s", num);
  else if (in->kind == SCN_KEY_QUANTITY)
    snprintf(out, n, "%s %s", num, in->si_unit);
  else
    snprintf(out, n, "%s", num);
}

/* Run r loaded as `hugbench test` loads it (nothing is run): --seed, then
 * each --set in order, the loaders' checks after each. */
static int check_run(loader_t *ld, const bench_campaign_run_t *r) {
  bench_campaign_t *c = ld->c;
  char err[1024], v[32];
  bench_set_t *st = NULL;
  int rc = bench_set_open(c->scenarios[r->scenario].path, &st, err, sizeof err);
  unsigned bad = 0;
  snprintf(v, sizeof v, "%lld", r->seed);
  if (rc == SCN_OK) rc = bench_set_apply(st, "seed", v, err, sizeof err);
  if (rc == SCN_OK) rc = bench_set_load(st, ld->scn, err, sizeof err);
  for (unsigned p = 0; rc == SCN_OK && p < c->n_params; p++) {
    bad = p;
    rc = bench_set_apply(st, c->params[p].key, r->value[p], err, sizeof err);
    if (rc == SCN_OK) rc = bench_set_load(st, ld->scn, err, sizeof err);
  }
  bench_set_close(st);
  if (rc == SCN_OK) return CAMP_OK;
  if (rc == SCN_ENOMEM) return fail_at(ld, CAMP_ENOMEM, "parameters", "out of memory");
  char field[64];
  if (c->n_params == 0) return fail_at(ld, CAMP_ERANGE, "scenarios", "run %s: %s", r->id, err);
  snprintf(field, sizeof field, "parameters[%u]", bad);
  return fail_at(ld, CAMP_ERANGE, field, "run %s: --set %s=%s: %s", r->id, c->params[bad].key,
                 r->value[bad], err);
}

/* The runs' values: pointer and SI arrays of n_runs x n_params, and the
 * drawn values' text in chunks that never move. */
typedef struct camp_chunk {
  struct camp_chunk *next;
  size_t used, size;
  char text[];
} bench_campaign_chunk_t;

struct camp_store {
  const char **value;
  double *si;
  bench_campaign_chunk_t *texts;
};

static const char *store_text(struct camp_store *st, const char *t) {
  size_t l = strlen(t) + 1;
  bench_campaign_chunk_t *k = st->texts;
  if (k == NULL || k->size - k->used < l) {
    size_t size = l > 65536 ? l : 65536;
    if ((k = malloc(sizeof *k + size)) == NULL) return NULL;
    k->next = st->texts;
    k->used = 0;
    k->size = size;
    st->texts = k;
  }
  char *p = k->text + k->used;
  memcpy(p, t, l);
  k->used += l;
  return p;
}

/* The number of runs, in checked arithmetic: CAMP_OK, or more than
 * CAMP_MAX_RUNS (counted no further). */
static int count_runs(loader_t *ld, const raw_t *raw, unsigned long long *points,
                      unsigned long long *n) {
  bench_campaign_t *c = ld->c;
  *points = 1;
  for (unsigned p = 0; p < c->n_params; p++) {
    if (c->params[p].kind != CAMP_GRID) continue;
    *points *= c->params[p].n_values; /* <= CAMP_MAX_RUNS * CAMP_MAX_VALUES */
    if (*points > CAMP_MAX_RUNS)
      return fail_at(ld, CAMP_ERANGE, "parameters",
                     "the grids up to parameters[%u] have %llu points: at most %d runs", p, *points,
                     CAMP_MAX_RUNS);
  }
  *n = *points * c->n_scenarios;             /* <= CAMP_MAX_RUNS * CAMP_MAX_SCENARIOS */
  if (*n <= CAMP_MAX_RUNS) *n *= c->samples; /* samples <= CAMP_MAX_SAMPLES */
  if (*n > CAMP_MAX_RUNS)
    return fail_at(ld, CAMP_ERANGE, raw->samples ? "samples" : "parameters",
                   "%u scenarios x %llu grid points x %u samples: more than %d runs",
                   c->n_scenarios, *points, c->samples, CAMP_MAX_RUNS);
  return CAMP_OK;
}

static int expand(loader_t *ld, const raw_t *raw) {
  bench_campaign_t *c = ld->c;
  unsigned long long points = 1, n = 0;
  int rc = count_runs(ld, raw, &points, &n);
  if (rc == CAMP_OK) rc = check_grids(ld);
  if (rc != CAMP_OK) return rc;
  size_t np = c->n_params ? c->n_params : 1;
  c->runs = calloc(n, sizeof *c->runs);
  c->store = calloc(1, sizeof *c->store);
  if (c->store) c->store->value = calloc(n * np, sizeof *c->store->value);
  if (c->store) c->store->si = calloc(n * np, sizeof *c->store->si);
  if (!c->runs || !c->store || !c->store->value || !c->store->si)
    return fail_at(ld, CAMP_ENOMEM, "scenarios", "out of memory");
  c->n_runs = (unsigned)n;
  int width = 4;
  for (unsigned long long m = n; m >= 10000; m /= 10)
    width++;
  unsigned i = 0;
  for (unsigned s = 0; s < c->n_scenarios; s++) {
    unsigned first = i;
    for (unsigned long long g = 0; g < points; g++)
      for (unsigned k = 0; k < c->samples; k++, i++) {
        bench_campaign_run_t *r = &c->runs[i];
        r->index = i;
        r->scenario = s;
        r->seed = bench_campaign_run_seed(c->seed, i);
        snprintf(r->id, sizeof r->id, "%s-%0*u", c->scenarios[s].id, width, i);
        r->n_sets = c->n_params;
        r->value = c->store->value + (size_t)i * np;
        r->si = c->store->si + (size_t)i * np;
        unsigned long long rest = g;
        /* grid points row-major: the last grid varies fastest */
        for (unsigned p = c->n_params; p-- > 0;) {
          const bench_campaign_param_t *cp = &c->params[p];
          const scn_key_info_t *in = &ld->info[s * CAMP_MAX_PARAMS + p];
          double base = ld->base[s * CAMP_MAX_PARAMS + p], x;
          if (cp->kind == CAMP_GRID) {
            r->value[p] = cp->values[rest % cp->n_values];
            rest /= cp->n_values;
            r->si[p] = value_si(in, base, r->value[p], &x) == 0 ? x : (double)NAN;
            continue;
          }
          plant_rng_t rng;
          char text[64];
          plant_rng_seed(&rng, (uint64_t)r->seed, p + 1u);
          x = draw(cp, &rng);
          drawn_text(cp, in, x, text, sizeof text);
          if ((r->value[p] = store_text(c->store, text)) == NULL)
            return fail_at(ld, CAMP_ENOMEM, "parameters", "out of memory");
          r->si[p] = cp->mult ? base * x : x;
          if (!inside(in, r->si[p], r->si[p])) { /* a normal's tail past the key's range */
            char f[64], t[32], range[96];
            snprintf(f, sizeof f, "parameters[%u]", p);
            fmt_num(t, sizeof t, r->si[p]);
            range_text(in, range, sizeof range);
            return fail_at(ld, CAMP_ERANGE, f,
                           "run %s draws %s = %s%s%s, outside its range (%s) in %s; bound it with "
                           "dist truncnormal",
                           r->id, cp->key, t, in->kind == SCN_KEY_QUANTITY ? " " : "",
                           in->kind == SCN_KEY_QUANTITY ? in->si_unit : "", range,
                           c->scenarios[s].path);
          }
        }
      }
    /* the scenario's first and last run whole (the combinations of values) */
    if ((rc = check_run(ld, &c->runs[first])) != CAMP_OK) return rc;
    if (i - 1 != first && (rc = check_run(ld, &c->runs[i - 1])) != CAMP_OK) return rc;
  }
  return CAMP_OK;
}

int bench_campaign_run_command(const bench_campaign_t *c, unsigned i, char *buf, size_t n) {
  if (c == NULL || buf == NULL || n == 0 || i >= c->n_runs) return CAMP_EINVAL;
  const bench_campaign_run_t *r = &c->runs[i];
  char v[32];
  int bad = 0;
  snprintf(v, sizeof v, "%lld", r->seed);
  buf[0] = '\0';
  bad |= bench_campaign_shell_word(buf, n, "hugbench");
  bad |= bench_campaign_shell_word(buf, n, "test");
  bad |= bench_campaign_shell_word(buf, n, c->scenarios[r->scenario].path);
  bad |= bench_campaign_shell_word(buf, n, "--seed");
  bad |= bench_campaign_shell_word(buf, n, v);
  for (unsigned p = 0; p < c->n_params && !bad; p++) {
    char kv[SCN_SET_KEY_MAX + SCN_SET_VALUE_MAX + 2];
    snprintf(kv, sizeof kv, "%s=%s", c->params[p].key, r->value[p]);
    bad |= bench_campaign_shell_word(buf, n, "--set");
    bad |= bench_campaign_shell_word(buf, n, kv);
  }
  if (!bad) return CAMP_OK;
  buf[0] = '\0';
  return CAMP_ERANGE;
}

/* ======================================================================
 * Public
 * ====================================================================== */
/* The campaign's id: it names DIR's files, the Slurm job and the runs'
 * records, and reaches shells and terminals. */
static int check_id(loader_t *ld, const char *id) {
  const char *rule = "an id is letters, digits, '_', '.' and '-', not starting with '.' or '-'";
  if (bench_scenario_is_ident(id)) return CAMP_OK; /* the scenarios' rule (hug/bench_scenario.h) */
  if (id[0] == '\0') return fail_at(ld, CAMP_ESCHEMA, "id", "an empty id: %s", rule);
  for (size_t i = 0; id[i]; i++)
    if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.-", id[i])) {
      char b[48];
      byte_name(id, i, b, sizeof b);
      return fail_at(ld, CAMP_ESCHEMA, "id", "the id has %s at byte %zu: %s", b, i + 1, rule);
    }
  return fail_at(ld, CAMP_ESCHEMA, "id", "'%s' is not an id: %s", id, rule);
}

/* text (field) as a decimal integer lo .. hi: digits only (no sign, no
 * 0x, no exponent), checked for overflow. */
static int read_decimal(loader_t *ld, const char *field, const char *text, uint64_t lo, uint64_t hi,
                        uint64_t *out) {
  uint64_t v = 0;
  size_t i = 0;
  int over = 0;
  for (; text[i] >= '0' && text[i] <= '9'; i++) {
    unsigned d = (unsigned)(text[i] - '0');
    if (v > (UINT64_MAX - d) / 10)
      over = 1;
    else
      v = v * 10 + d;
  }
  if (i == 0 || text[i] != '\0')
    return fail_at(ld, CAMP_ESCHEMA, field,
                   "'%s' is not a decimal integer (digits only: %llu .. %llu)", text,
                   (unsigned long long)lo, (unsigned long long)hi);
  if (over || v < lo || v > hi)
    return fail_at(ld, v < lo && !over ? CAMP_EEMPTY : CAMP_ERANGE, field,
                   "%s: out of %llu .. %llu", text, (unsigned long long)lo, (unsigned long long)hi);
  *out = v;
  return CAMP_OK;
}

static int convert(loader_t *ld, const raw_t *r) {
  bench_campaign_t *c = ld->c;
  uint64_t samples = 1;
  int rc;
  if (strcmp(r->format, "1") != 0)
    return fail_at(ld, CAMP_ESCHEMA, "format", "'%s': this hugbench reads format 1", r->format);
  if ((rc = check_id(ld, r->id)) != CAMP_OK) return rc;
  bench_yaml_copy(c->id, sizeof c->id, r->id);
  if ((rc = read_decimal(ld, "seed", r->seed, 0, UINT64_MAX, &c->seed)) != CAMP_OK) return rc;
  if (r->samples && strcmp(r->samples, "0") == 0)
    return fail_at(ld, CAMP_EEMPTY, "samples", "0 samples: the campaign has zero runs");
  if (r->samples &&
      (rc = read_decimal(ld, "samples", r->samples, 1, CAMP_MAX_SAMPLES, &samples)) != CAMP_OK)
    return rc;
  c->samples = (unsigned)samples;
  if (r->scenarios_count == 0)
    return fail_at(ld, CAMP_EEMPTY, "scenarios", "no scenario: an empty campaign");
  rc = find_scenarios(ld, r);
  if (rc != CAMP_OK) return rc;
  char err[1024];
  ld->sets = calloc(c->n_scenarios, sizeof *ld->sets);
  ld->base = calloc((size_t)c->n_scenarios * CAMP_MAX_PARAMS, sizeof *ld->base);
  ld->info = calloc((size_t)c->n_scenarios * CAMP_MAX_PARAMS, sizeof *ld->info);
  ld->scn = malloc(sizeof *ld->scn);
  if (!ld->sets || !ld->base || !ld->info || !ld->scn)
    return fail_at(ld, CAMP_ENOMEM, "scenarios", "out of memory");
  for (unsigned s = 0; s < c->n_scenarios; s++)
    if (bench_set_open(c->scenarios[s].path, &ld->sets[s], err, sizeof err) != SCN_OK)
      return fail_at(ld, CAMP_EIO, "scenarios", "%s", err);
  c->n_params = r->parameters_count;
  for (unsigned p = 0; p < c->n_params; p++)
    if ((rc = check_param(ld, &r->parameters[p], p)) != CAMP_OK) return rc;
  return expand(ld, r);
}

int bench_campaign_load(const char *path, bench_campaign_t *out, char *err, size_t errlen) {
  loader_t ld;
  void *data = NULL;
  int rc;
  memset(&ld, 0, sizeof ld);
  if (out != NULL) memset(out, 0, sizeof *out);
  rc = bench_yaml_init(&ld.y, &k_yaml, path, out == NULL ? "out" : NULL, err, errlen);
  if (rc == CAMP_OK) rc = bench_yaml_load(&ld.y, &k_schema, &data, cyaml_failure);
  if (rc == CAMP_OK) {
    ld.c = out;
    bench_yaml_copy(out->file, sizeof out->file, path);
    rc = convert(&ld, data);
  }
  if (ld.sets)
    for (unsigned s = 0; s < out->n_scenarios; s++)
      bench_set_close(ld.sets[s]);
  free(ld.sets);
  free(ld.base);
  free(ld.info);
  free(ld.scn);
  bench_yaml_done(&ld.y, &k_schema, data);
  if (rc != CAMP_OK && out != NULL) bench_campaign_free(out);
  return rc;
}

void bench_campaign_free(bench_campaign_t *c) {
  if (c == NULL) return;
  for (unsigned p = 0; p < CAMP_MAX_PARAMS; p++)
    free(c->params[p].values);
  if (c->store) {
    free(c->store->value);
    free(c->store->si);
    for (bench_campaign_chunk_t *k = c->store->texts, *next; k != NULL; k = next) {
      next = k->next;
      free(k);
    }
    free(c->store);
  }
  free(c->runs);
  free(c->scenarios);
  char file[CAMP_PATH_MAX];
  bench_yaml_copy(file, sizeof file, c->file);
  memset(c, 0, sizeof *c);
  bench_yaml_copy(c->file, sizeof c->file, file);
}
