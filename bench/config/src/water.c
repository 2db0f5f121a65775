/* Water profile files (hug/bench_water.h). */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hug/bench_input.h"
#include "hug/bench_yaml.h"
#include "hug/bench_water.h"
#include "hug/plant_water.h"

#define WATER_MAX_BYTES (1 << 20)

enum { COL_DEPTH, COL_CT, COL_SA, COL_SP, COL_OTHER };

static int column_kind(const char *name) {
  if (!strcmp(name, "depth_m")) return COL_DEPTH;
  if (!strcmp(name, "conservative_temperature_degC")) return COL_CT;
  if (!strcmp(name, "absolute_salinity_g_kg")) return COL_SA;
  if (!strcmp(name, "practical_salinity")) return COL_SP;
  return COL_OTHER;
}

/* Why a column the format does not take is refused. */
static const char *column_hint(const char *name) {
  if (strstr(name, "temperature"))
    return "the profile takes Conservative Temperature (conservative_temperature_degC): "
           "convert in-situ or potential temperature with TEOS-10's CT_from_t or CT_from_pt "
           "(python3-gsw: gsw.CT_from_t(SA, t, p))";
  if (!strcmp(name, "pressure_dbar"))
    return "the profile is by depth (depth_m): convert pressure with TEOS-10's z_from_p";
  return "the columns are depth_m, conservative_temperature_degC and absolute_salinity_g_kg "
         "or practical_salinity";
}

static void trim(char *s) {
  size_t n = strlen(s);
  while (n && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' ' || s[n - 1] == '\t'))
    s[--n] = '\0';
}

typedef struct {
  const char *path;
  char *err;
  size_t errlen;
  int line;
} wctx_t;

__attribute__((format(printf, 3, 4))) static int fail(const wctx_t *c, int col, const char *fmt,
                                                      ...) {
  char what[400];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(what, sizeof what, fmt, ap);
  va_end(ap);
  if (col > 0)
    snprintf(c->err, c->errlen, "%s:%d:%d: %s", c->path, c->line, col, what);
  else
    snprintf(c->err, c->errlen, "%s:%d: %s", c->path, c->line, what);
  return -1;
}

/* The header: which column is which.  kinds[i] for field i. */
static int header(wctx_t *c, char *line, int kinds[3]) {
  int n = 0, have[4] = {0};
  char *save = NULL, *start = line;
  for (char *f = strtok_r(line, ",", &save); f; f = strtok_r(NULL, ",", &save)) {
    int col = (int)(f - start) + 1;
    while (*f == ' ')
      f++;
    trim(f);
    if (n == 3) return fail(c, col, "a fourth column '%s': the header names three", f);
    int k = column_kind(f);
    if (k == COL_OTHER) return fail(c, col, "column '%s': %s", f, column_hint(f));
    int slot = k == COL_SP ? COL_SA : k;
    if (have[slot]) return fail(c, col, "column '%s' given twice (or both salinities)", f);
    have[slot] = 1;
    kinds[n++] = k;
  }
  if (!have[COL_DEPTH]) return fail(c, 0, "no depth_m column in the header");
  if (!have[COL_CT]) return fail(c, 0, "no conservative_temperature_degC column in the header");
  if (!have[COL_SA])
    return fail(c, 0, "no salinity column (absolute_salinity_g_kg or practical_salinity)");
  return 0;
}

static int row(wctx_t *c, char *line, const int kinds[3], plant_water_point_t *pt) {
  char *p = line;
  for (int i = 0; i < 3; i++) {
    int col = (int)(p - line) + 1;
    while (*p == ' ' || *p == '\t')
      p++;
    char *end;
    errno = 0;
    double v = strtod(p, &end);
    if (end == p || errno == ERANGE || !isfinite(v) ||
        !bench_yaml_decimal(p, (size_t)(end - p), BYAML_NUM_REAL)) {
      char tok[40];
      snprintf(tok, sizeof tok, "%.*s", (int)strcspn(p, ",\r\n"), p);
      return fail(c, col, "'%s' is not a number", tok);
    }
    while (*end == ' ' || *end == '\t')
      end++;
    if (i < 2 ? *end != ',' : (*end != '\0' && *end != '\r' && *end != '\n'))
      return fail(c, (int)(end - line) + 1, "%s",
                  i < 2 ? "expected ',' after the value" : "text after the third value");
    if (kinds[i] == COL_DEPTH)
      pt->depth = v;
    else if (kinds[i] == COL_CT)
      pt->ct = v;
    else if (kinds[i] == COL_SA)
      pt->sa = v;
    else
      pt->sa = plant_sw_sr_from_sp(v);
    p = end + 1;
  }
  return 0;
}

static int check_point(wctx_t *c, const plant_water_point_t *pt, const plant_water_point_t *prev) {
  char a[64], b[64];
  if (!(pt->depth >= 0.0 && pt->depth < 12000.0)) {
    snprintf(a, sizeof a, "%g", pt->depth);
    return fail(c, 1, "depth %s m: not in [0, 12000) m", a);
  }
  if (prev && !(pt->depth > prev->depth)) {
    snprintf(a, sizeof a, "%g", pt->depth);
    snprintf(b, sizeof b, "%g", prev->depth);
    return fail(c, 1, "depth %s m does not increase (the row before: %s m)", a, b);
  }
  if (!(pt->ct >= -2.5 && pt->ct <= 40.0)) {
    snprintf(a, sizeof a, "%g", pt->ct);
    return fail(
        c, 1,
        "conservative temperature %s degC: outside TEOS-10's range for the density, [-2.5, 40]", a);
  }
  if (!(pt->sa >= 0.0 && pt->sa <= 42.0)) {
    snprintf(a, sizeof a, "%g", pt->sa);
    return fail(c, 1, "salinity %s g/kg: outside TEOS-10's range for the density, [0, 42]", a);
  }
  return 0;
}

int bench_water_load(const char *path, plant_env_t *env, char *err, size_t errlen) {
  char dummy[8];
  if (!err || errlen == 0) {
    err = dummy;
    errlen = sizeof dummy;
  }
  err[0] = '\0';
  if (!path || !env) {
    snprintf(err, errlen, "bench_water_load: NULL argument");
    return -1;
  }
  char why[200];
  FILE *f = bench_input_fopen(path, WATER_MAX_BYTES, NULL, why, sizeof why);
  if (!f) {
    snprintf(err, errlen, "%s: %s", path, why);
    return -1;
  }
  plant_water_point_t pts[PLANT_MAX_WATER_POINTS];
  wctx_t c = {.path = path, .err = err, .errlen = errlen};
  int kinds[3] = {0}, have_header = 0, rc = 0;
  size_t n = 0;
  char line[512];
  while (rc == 0 && fgets(line, sizeof line, f)) {
    c.line++;
    if (!strchr(line, '\n') && !feof(f)) {
      rc = fail(&c, 0, "line longer than 510 characters");
      break;
    }
    char *s = line;
    if (c.line == 1 && strncmp(s, "\xef\xbb\xbf", 3) == 0) /* a UTF-8 byte order mark */
      memmove(line, line + 3, strlen(line + 3) + 1);
    if (c.line == 1 && ((unsigned char)s[0] == 0xff || (unsigned char)s[0] == 0xfe)) {
      rc = fail(&c, 1, "UTF-16 text (a byte order mark): save the file as UTF-8 or ASCII");
      break;
    }
    while (*s == ' ' || *s == '\t')
      s++;
    if (*s == '#' || *s == '\n' || *s == '\r' || *s == '\0') continue;
    if (!have_header) {
      rc = header(&c, line, kinds);
      have_header = 1;
      continue;
    }
    if (n == PLANT_MAX_WATER_POINTS) {
      char a[16];
      snprintf(a, sizeof a, "%d", PLANT_MAX_WATER_POINTS);
      rc = fail(&c, 0, "more than %s rows: thin the cast (the plant interpolates linearly)", a);
      break;
    }
    plant_water_point_t pt;
    rc = row(&c, line, kinds, &pt);
    if (rc == 0) rc = check_point(&c, &pt, n ? &pts[n - 1] : NULL);
    if (rc == 0) pts[n++] = pt;
  }
  int rerr = ferror(f);
  fclose(f);
  if (rc != 0) return -1;
  if (rerr) {
    snprintf(err, errlen, "%s: read error", path);
    return -1;
  }
  if (!have_header || n == 0) {
    snprintf(err, errlen, "%s: %s", path,
             have_header ? "no rows after the header" : "empty: no header");
    return -1;
  }
  memcpy(env->water, pts, n * sizeof pts[0]);
  env->n_water = n;
  env->density = plant_sw_rho(pts[0].sa, pts[0].ct, 0.0); /* as plant_init will set it */
  return 0;
}
