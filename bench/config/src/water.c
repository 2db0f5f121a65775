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
#include "hug/plant_sensors.h"
#include "hug/plant_water.h"

#define WATER_MAX_BYTES (1 << 20)
#define WATER_RAD_PER_DEG (3.14159265358979323846 / 180.0)

enum { COL_DEPTH, COL_CT, COL_T, COL_SA, COL_SP, COL_OTHER };

/* The columns, by kind: one depth, one temperature, one salinity. */
static const struct {
  const char *name;
  int kind, slot; /* slot: 0 depth, 1 temperature, 2 salinity */
} COLUMNS[] = {
    {"depth_m", COL_DEPTH, 0},
    {"conservative_temperature_degC", COL_CT, 1},
    {"in_situ_temperature_degC", COL_T, 1},
    {"absolute_salinity_g_kg", COL_SA, 2},
    {"practical_salinity", COL_SP, 2},
};
#define N_COLUMNS (sizeof COLUMNS / sizeof COLUMNS[0])

static int column_index(const char *name) {
  for (int i = 0; i < (int)N_COLUMNS; i++)
    if (!strcmp(name, COLUMNS[i].name)) return i;
  return -1;
}

/* Why a column the format does not take is refused. */
static const char *column_hint(const char *name) {
  if (strstr(name, "temperature"))
    return "the temperature is conservative_temperature_degC (TEOS-10 CT) or "
           "in_situ_temperature_degC (what a CTD measures); convert potential temperature with "
           "TEOS-10's CT_from_pt (python3-gsw: gsw.CT_from_pt(SA, pt))";
  if (strstr(name, "salinity"))
    return "the salinity is absolute_salinity_g_kg (TEOS-10 SA) or practical_salinity (PSS-78)";
  if (!strcmp(name, "pressure_dbar"))
    return "the profile is by depth (depth_m): convert pressure with TEOS-10's z_from_p";
  return "the columns are depth_m, conservative_temperature_degC or in_situ_temperature_degC, "
         "and absolute_salinity_g_kg or practical_salinity";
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
  int kinds[3];            /* the kind of field i of a row */
  int t_kind, s_kind;      /* COL_CT or COL_T; COL_SA or COL_SP */
  int have_position;       /* a '# position:' line */
  double lat, lon;         /* degrees north, east */
  double p_prev, rho_prev; /* the row before: sea pressure, Pa; density */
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

/* A decimal number at *p (leading blanks skipped); *p moves past it.
 * Returns 0, or -1 with the error written: `what` and the text up to one of
 * `stop`. */
static int number(wctx_t *c, const char *line, const char **p, const char *what, const char *stop,
                  double *v) {
  while (**p == ' ' || **p == '\t')
    (*p)++;
  char *end;
  errno = 0;
  *v = strtod(*p, &end);
  if (end == *p || errno == ERANGE || !isfinite(*v) ||
      !bench_yaml_decimal(*p, (size_t)(end - *p), BYAML_NUM_REAL)) {
    char tok[40];
    size_t k = strcspn(*p, stop);
    if (k == 0 && **p != '\0' && **p != '\r' && **p != '\n') k = 1; /* the comma itself */
    snprintf(tok, sizeof tok, "%.*s", (int)k, *p);
    return fail(c, (int)(*p - line) + 1, "%s'%s' is not a number", what, tok);
  }
  *p = end;
  return 0;
}

/* "# position: LAT LON": where the cast was taken, degrees north and east.
 * Returns 1 if the comment is not one, 0 when read, -1 on error. */
static int position(wctx_t *c, const char *line, int have_header) {
  const char *p = line;
  while (*p == ' ' || *p == '\t' || *p == '#')
    p++;
  if (strncmp(p, "position:", 9) != 0) return 1;
  if (have_header) return fail(c, 1, "the position line belongs before the header");
  if (c->have_position) return fail(c, 1, "a second position line");
  p += 9;
  if (number(c, line, &p, "position: latitude ", " \t\r\n", &c->lat) != 0 ||
      number(c, line, &p, "position: longitude ", " \t\r\n", &c->lon) != 0)
    return -1;
  while (*p == ' ' || *p == '\t')
    p++;
  if (*p != '\0' && *p != '\r' && *p != '\n')
    return fail(c, (int)(p - line) + 1,
                "text after the position (it is 'LAT LON', degrees north and east)");
  if (!(c->lat >= -90.0 && c->lat <= 90.0) || !(c->lon >= -180.0 && c->lon <= 360.0))
    return fail(c, 1, "position %g %g: latitude in [-90, 90], longitude in [-180, 360] degrees",
                c->lat, c->lon);
  c->have_position = 1;
  return 0;
}

/* The header: which column is which. */
static int header(wctx_t *c, char *line) {
  int n = 0, have[3] = {0};
  char *save = NULL, *start = line;
  for (char *f = strtok_r(line, ",", &save); f; f = strtok_r(NULL, ",", &save)) {
    int col = (int)(f - start) + 1;
    while (*f == ' ')
      f++;
    trim(f);
    if (n == 3) return fail(c, col, "a fourth column '%s': the header names three", f);
    int i = column_index(f);
    if (i < 0) return fail(c, col, "column '%s': %s", f, column_hint(f));
    int slot = COLUMNS[i].slot;
    if (have[slot]) return fail(c, col, "column '%s' given twice (or two of one quantity)", f);
    have[slot] = 1;
    c->kinds[n++] = COLUMNS[i].kind;
    if (slot == 1) c->t_kind = COLUMNS[i].kind;
    if (slot == 2) c->s_kind = COLUMNS[i].kind;
  }
  if (!have[0]) return fail(c, 0, "no depth_m column in the header");
  if (!have[1])
    return fail(c, 0,
                "no temperature column (conservative_temperature_degC or "
                "in_situ_temperature_degC)");
  if (!have[2])
    return fail(c, 0, "no salinity column (absolute_salinity_g_kg or practical_salinity)");
  if (c->t_kind == COL_T && c->s_kind == COL_SP && !c->have_position)
    return fail(c, 0,
                "in-situ temperature with practical salinity (a CTD cast) needs its "
                "position: a line '# position: LAT LON' (degrees north and east) before "
                "the header");
  return 0;
}

static int row(wctx_t *c, const char *line, plant_water_point_t *pt) {
  const char *p = line;
  for (int i = 0; i < 3; i++) {
    double v;
    if (number(c, line, &p, "", ",\r\n", &v) != 0) return -1;
    while (*p == ' ' || *p == '\t')
      p++;
    if (i < 2 ? *p != ',' : (*p != '\0' && *p != '\r' && *p != '\n'))
      return fail(c, (int)(p - line) + 1, "%s",
                  i < 2 ? "expected ',' after the value" : "text after the third value");
    if (c->kinds[i] == COL_DEPTH)
      pt->depth = v;
    else if (c->kinds[i] == COL_CT || c->kinds[i] == COL_T)
      pt->ct = v; /* in-situ until converted */
    else if (c->kinds[i] == COL_SA)
      pt->sa = v;
    else
      pt->sa = plant_sw_sr_from_sp(v);
    p++;
  }
  return 0;
}

/* An in-situ temperature (pt->ct) converted to Conservative Temperature at
 * the row's sea pressure: with a position, the pressure the cast's depth
 * was computed from (UNESCO 1983 at its latitude, as CTD software does);
 * else the column's own weight, rho g over depth from the row before with
 * standard gravity (as the plant's table integrates it). */
static void to_conservative(wctx_t *c, plant_water_point_t *pt, const plant_water_point_t *prev) {
  double t = pt->ct, p, rho;
  if (c->have_position) {
    p = plant_unesco_pressure(pt->depth, c->lat * WATER_RAD_PER_DEG);
    pt->ct = plant_sw_ct_from_t(pt->sa, t, p * 1e-4);
    rho = plant_sw_rho(pt->sa, pt->ct, p * 1e-4);
  } else {
    /* above the first row, the first row's water (as in the plant) */
    double dz = pt->depth - (prev ? prev->depth : 0.0);
    rho = plant_sw_rho(pt->sa, t, 0.0);
    for (int k = 0; k < 4; k++) { /* the density at the row's own pressure */
      p = c->p_prev + 0.5 * PLANT_G * ((prev ? c->rho_prev : rho) + rho) * dz;
      pt->ct = plant_sw_ct_from_t(pt->sa, t, p * 1e-4);
      rho = plant_sw_rho(pt->sa, pt->ct, p * 1e-4);
    }
  }
  c->p_prev = p;
  c->rho_prev = rho;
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
  if (!(pt->sa >= 0.0 && pt->sa <= 42.0)) {
    snprintf(a, sizeof a, "%g", pt->sa);
    return fail(c, 1, "salinity %s g/kg: outside TEOS-10's range for the density, [0, 42]", a);
  }
  const char *kind = c->t_kind == COL_T ? "in-situ" : "conservative";
  if (!(pt->ct >= -2.5 && pt->ct <= 40.0)) {
    snprintf(a, sizeof a, "%g", pt->ct);
    return fail(c, 1, "%s temperature %s degC: outside TEOS-10's range for the density, [-2.5, 40]",
                kind, a);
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
  int have_header = 0, rc = 0;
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
    if (*s == '#') {
      if (position(&c, line, have_header) < 0) rc = -1;
      continue;
    }
    if (*s == '\n' || *s == '\r' || *s == '\0') continue;
    if (!have_header) {
      rc = header(&c, line);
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
    const plant_water_point_t *prev = n ? &pts[n - 1] : NULL;
    rc = row(&c, line, &pt);
    if (rc == 0) rc = check_point(&c, &pt, prev);
    if (rc == 0 && c.t_kind == COL_T) {
      to_conservative(&c, &pt, prev);
      c.t_kind = COL_CT; /* the converted value is checked as CT */
      rc = check_point(&c, &pt, prev);
      c.t_kind = COL_T;
    }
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
