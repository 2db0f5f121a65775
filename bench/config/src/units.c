/*
 * units.c - the one table of units accepted at the edge, and the
 * conversions to SI.  See hug/bench_unit.h.
 */
#include "hug/bench_unit.h"

#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)     /* rad per degree */
#define PER_DEG (180.0 / PI) /* (1/rad) per (1/deg) */
#define G0 9.80665           /* standard gravity, m/s^2 (PLANT_G) */

/* Longest unit string we look at (after normalisation). */
#define UNIT_MAX 64

/* clang-format off */
static const bench_unit_t k_units[] = {
  /* length, m */
  {"m",   BENCH_DIM_LENGTH, 1.0,  BENCH_UNIT_REF_NONE},
  {"cm",  BENCH_DIM_LENGTH, 1e-2, BENCH_UNIT_REF_NONE},
  {"mm",  BENCH_DIM_LENGTH, 1e-3, BENCH_UNIT_REF_NONE},
  {"km",  BENCH_DIM_LENGTH, 1e3,  BENCH_UNIT_REF_NONE},
  /* angle, rad */
  {"rad", BENCH_DIM_ANGLE, 1.0, BENCH_UNIT_REF_NONE},
  {"deg", BENCH_DIM_ANGLE, DEG, BENCH_UNIT_REF_NONE},
  /* mass, kg.  A weight in kgf is numerically the mass in kg (1 kgf is
   * the weight of 1 kg under standard gravity), as in the paper's Table 1. */
  {"kg",  BENCH_DIM_MASS, 1.0,  BENCH_UNIT_REF_NONE},
  {"g",   BENCH_DIM_MASS, 1e-3, BENCH_UNIT_REF_NONE},
  {"kgf", BENCH_DIM_MASS, 1.0,  BENCH_UNIT_REF_NONE},
  /* volume, m^3 */
  {"m^3",  BENCH_DIM_VOLUME, 1.0,  BENCH_UNIT_REF_NONE},
  {"L",    BENCH_DIM_VOLUME, 1e-3, BENCH_UNIT_REF_NONE},
  {"l",    BENCH_DIM_VOLUME, 1e-3, BENCH_UNIT_REF_NONE},
  {"cc",   BENCH_DIM_VOLUME, 1e-6, BENCH_UNIT_REF_NONE},
  {"cm^3", BENCH_DIM_VOLUME, 1e-6, BENCH_UNIT_REF_NONE},
  {"mL",   BENCH_DIM_VOLUME, 1e-6, BENCH_UNIT_REF_NONE},
  /* density, kg/m^3 */
  {"kg/m^3", BENCH_DIM_DENSITY, 1.0,    BENCH_UNIT_REF_NONE},
  {"g/cm^3", BENCH_DIM_DENSITY, 1000.0, BENCH_UNIT_REF_NONE},
  {"kg/L",   BENCH_DIM_DENSITY, 1000.0, BENCH_UNIT_REF_NONE},
  /* area, m^2 */
  {"m^2",  BENCH_DIM_AREA, 1.0,  BENCH_UNIT_REF_NONE},
  {"cm^2", BENCH_DIM_AREA, 1e-4, BENCH_UNIT_REF_NONE},
  {"mm^2", BENCH_DIM_AREA, 1e-6, BENCH_UNIT_REF_NONE},
  /* moment of inertia, kg m^2 (CAD tools often give kg mm^2 or g mm^2) */
  {"kg m^2",  BENCH_DIM_INERTIA, 1.0,  BENCH_UNIT_REF_NONE},
  {"kg cm^2", BENCH_DIM_INERTIA, 1e-4, BENCH_UNIT_REF_NONE},
  {"kg mm^2", BENCH_DIM_INERTIA, 1e-6, BENCH_UNIT_REF_NONE},
  {"g mm^2",  BENCH_DIM_INERTIA, 1e-9, BENCH_UNIT_REF_NONE},
  /* speed, m/s */
  {"m/s",  BENCH_DIM_SPEED, 1.0,  BENCH_UNIT_REF_NONE},
  {"cm/s", BENCH_DIM_SPEED, 1e-2, BENCH_UNIT_REF_NONE},
  {"mm/s", BENCH_DIM_SPEED, 1e-3, BENCH_UNIT_REF_NONE},
  {"kn",   BENCH_DIM_SPEED, 1852.0 / 3600.0, BENCH_UNIT_REF_NONE},
  /* angular rate, rad/s */
  {"rad/s", BENCH_DIM_ANGULAR_RATE, 1.0, BENCH_UNIT_REF_NONE},
  {"deg/s", BENCH_DIM_ANGULAR_RATE, DEG, BENCH_UNIT_REF_NONE},
  /* volume rate, m^3/s */
  {"m^3/s",  BENCH_DIM_VOLUME_RATE, 1.0,         BENCH_UNIT_REF_NONE},
  {"L/s",    BENCH_DIM_VOLUME_RATE, 1e-3,        BENCH_UNIT_REF_NONE},
  {"cc/s",   BENCH_DIM_VOLUME_RATE, 1e-6,        BENCH_UNIT_REF_NONE},
  {"mL/s",   BENCH_DIM_VOLUME_RATE, 1e-6,        BENCH_UNIT_REF_NONE},
  {"L/min",  BENCH_DIM_VOLUME_RATE, 1e-3 / 60.0, BENCH_UNIT_REF_NONE},
  {"cc/min", BENCH_DIM_VOLUME_RATE, 1e-6 / 60.0, BENCH_UNIT_REF_NONE},
  /* time, s */
  {"s",   BENCH_DIM_TIME, 1.0,  BENCH_UNIT_REF_NONE},
  {"ms",  BENCH_DIM_TIME, 1e-3, BENCH_UNIT_REF_NONE},
  {"min", BENCH_DIM_TIME, 60.0, BENCH_UNIT_REF_NONE},
  {"h",   BENCH_DIM_TIME, 3600.0, BENCH_UNIT_REF_NONE},
  /* rotation speed, rpm (kept in rpm inside, see plant.h) */
  {"rpm",     BENCH_DIM_ROTATION_SPEED, 1.0,               BENCH_UNIT_REF_NONE},
  {"rev/min", BENCH_DIM_ROTATION_SPEED, 1.0,               BENCH_UNIT_REF_NONE},
  {"rev/s",   BENCH_DIM_ROTATION_SPEED, 60.0,              BENCH_UNIT_REF_NONE},
  {"rad/s",   BENCH_DIM_ROTATION_SPEED, 60.0 / (2.0 * PI), BENCH_UNIT_REF_NONE},
  /* thruster coefficients, T = kt n|n|, Q = kq n|n| with n in rpm */
  {"N/rpm^2",   BENCH_DIM_THRUST_COEF, 1.0, BENCH_UNIT_REF_NONE},
  {"N m/rpm^2", BENCH_DIM_TORQUE_COEF, 1.0, BENCH_UNIT_REF_NONE},
  /* stiffness, N/m */
  {"N/m",  BENCH_DIM_STIFFNESS, 1.0,    BENCH_UNIT_REF_NONE},
  {"N/mm", BENCH_DIM_STIFFNESS, 1000.0, BENCH_UNIT_REF_NONE},
  {"kN/m", BENCH_DIM_STIFFNESS, 1000.0, BENCH_UNIT_REF_NONE},
  /* plain numbers */
  {"1", BENCH_DIM_DIMENSIONLESS, 1.0, BENCH_UNIT_REF_NONE},
  {"1/rad",   BENCH_DIM_PER_ANGLE,  1.0,               BENCH_UNIT_REF_NONE},
  {"1/deg",   BENCH_DIM_PER_ANGLE,  PER_DEG,           BENCH_UNIT_REF_NONE},
  {"1/rad^2", BENCH_DIM_PER_ANGLE2, 1.0,               BENCH_UNIT_REF_NONE},
  {"1/deg^2", BENCH_DIM_PER_ANGLE2, PER_DEG * PER_DEG, BENCH_UNIT_REF_NONE},
  /* wing polar, force coefficients: C, or Graver's K in F = K V^2 */
  {"1",                BENCH_DIM_FORCE_COEF,            1.0,               BENCH_UNIT_REF_NONE},
  {"N s^2/m^2",        BENCH_DIM_FORCE_COEF,            1.0,               BENCH_UNIT_REF_FORCE},
  {"1/rad",            BENCH_DIM_FORCE_COEF_PER_ANGLE,  1.0,               BENCH_UNIT_REF_NONE},
  {"1/deg",            BENCH_DIM_FORCE_COEF_PER_ANGLE,  PER_DEG,           BENCH_UNIT_REF_NONE},
  {"N s^2/m^2/rad",    BENCH_DIM_FORCE_COEF_PER_ANGLE,  1.0,               BENCH_UNIT_REF_FORCE},
  {"N s^2/m^2/deg",    BENCH_DIM_FORCE_COEF_PER_ANGLE,  PER_DEG,           BENCH_UNIT_REF_FORCE},
  {"1/rad^2",          BENCH_DIM_FORCE_COEF_PER_ANGLE2, 1.0,               BENCH_UNIT_REF_NONE},
  {"1/deg^2",          BENCH_DIM_FORCE_COEF_PER_ANGLE2, PER_DEG * PER_DEG, BENCH_UNIT_REF_NONE},
  {"N s^2/m^2/rad^2",  BENCH_DIM_FORCE_COEF_PER_ANGLE2, 1.0,               BENCH_UNIT_REF_FORCE},
  {"N s^2/m^2/deg^2",  BENCH_DIM_FORCE_COEF_PER_ANGLE2, PER_DEG * PER_DEG, BENCH_UNIT_REF_FORCE},
  /* wing polar, moment coefficients: C, or Graver's K in M = K V^2 */
  {"1",                BENCH_DIM_MOMENT_COEF,           1.0,               BENCH_UNIT_REF_NONE},
  {"N s^2/m",          BENCH_DIM_MOMENT_COEF,           1.0,               BENCH_UNIT_REF_MOMENT},
  {"1/rad",            BENCH_DIM_MOMENT_COEF_PER_ANGLE, 1.0,               BENCH_UNIT_REF_NONE},
  {"1/deg",            BENCH_DIM_MOMENT_COEF_PER_ANGLE, PER_DEG,           BENCH_UNIT_REF_NONE},
  {"N s^2/m/rad",      BENCH_DIM_MOMENT_COEF_PER_ANGLE, 1.0,               BENCH_UNIT_REF_MOMENT},
  {"N s^2/m/deg",      BENCH_DIM_MOMENT_COEF_PER_ANGLE, PER_DEG,           BENCH_UNIT_REF_MOMENT},
  /* vectors whose entries have different units (added mass, damping) */
  {"SI", BENCH_DIM_SI_VECTOR, 1.0, BENCH_UNIT_REF_NONE},
  /* sampling period, s; a rate in Hz is turned into its period 1/f */
  {"s",  BENCH_DIM_PERIOD, 1.0,    BENCH_UNIT_REF_NONE},
  {"ms", BENCH_DIM_PERIOD, 1e-3,   BENCH_UNIT_REF_NONE},
  {"Hz", BENCH_DIM_PERIOD, 1.0,    BENCH_UNIT_REF_RECIPROCAL},
  /* gyro bias random walk (rate random walk), rad/s/sqrt(s); datasheets
   * also give deg/h/sqrt(h): sqrt(1 h) = 60 sqrt(s) */
  {"rad/s/sqrt(s)", BENCH_DIM_ANGULAR_RATE_WALK, 1.0,                    BENCH_UNIT_REF_NONE},
  {"deg/s/sqrt(s)", BENCH_DIM_ANGULAR_RATE_WALK, DEG,                    BENCH_UNIT_REF_NONE},
  {"deg/h/sqrt(h)", BENCH_DIM_ANGULAR_RATE_WALK, DEG / (3600.0 * 60.0), BENCH_UNIT_REF_NONE},
  /* acceleration, m/s^2 */
  {"m/s^2", BENCH_DIM_ACCELERATION, 1.0, BENCH_UNIT_REF_NONE},
  /* pressure, Pa; a head of water is rho g h with the file's trim density */
  {"Pa",         BENCH_DIM_PRESSURE, 1.0,   BENCH_UNIT_REF_NONE},
  {"kPa",        BENCH_DIM_PRESSURE, 1e3,   BENCH_UNIT_REF_NONE},
  {"MPa",        BENCH_DIM_PRESSURE, 1e6,   BENCH_UNIT_REF_NONE},
  {"mbar",       BENCH_DIM_PRESSURE, 100.0, BENCH_UNIT_REF_NONE},
  {"dbar",       BENCH_DIM_PRESSURE, 1e4,   BENCH_UNIT_REF_NONE},
  {"bar",        BENCH_DIM_PRESSURE, 1e5,   BENCH_UNIT_REF_NONE},
  {"m of water", BENCH_DIM_PRESSURE, 1.0,   BENCH_UNIT_REF_HEAD},
  /* temperature, degC (the plant's unit; no kelvin: the conversion is not a scale) */
  {"degC", BENCH_DIM_TEMPERATURE, 1.0, BENCH_UNIT_REF_NONE},
  /* energy, J */
  {"J",   BENCH_DIM_ENERGY, 1.0,   BENCH_UNIT_REF_NONE},
  {"kJ",  BENCH_DIM_ENERGY, 1e3,   BENCH_UNIT_REF_NONE},
  {"Wh",  BENCH_DIM_ENERGY, 3.6e3, BENCH_UNIT_REF_NONE},
  {"kWh", BENCH_DIM_ENERGY, 3.6e6, BENCH_UNIT_REF_NONE},
  /* voltage, V */
  {"V",  BENCH_DIM_VOLTAGE, 1.0,  BENCH_UNIT_REF_NONE},
  {"mV", BENCH_DIM_VOLTAGE, 1e-3, BENCH_UNIT_REF_NONE},
  /* resistance, ohm (U+03A9 and U+2126 normalise to "ohm") */
  {"ohm",  BENCH_DIM_RESISTANCE, 1.0,  BENCH_UNIT_REF_NONE},
  {"mohm", BENCH_DIM_RESISTANCE, 1e-3, BENCH_UNIT_REF_NONE},
  /* power, W */
  {"W",  BENCH_DIM_POWER, 1.0,  BENCH_UNIT_REF_NONE},
  {"mW", BENCH_DIM_POWER, 1e-3, BENCH_UNIT_REF_NONE},
  {"kW", BENCH_DIM_POWER, 1e3,  BENCH_UNIT_REF_NONE},
  /* propeller power P = k |n|^3, n in rpm */
  {"W/rpm^3", BENCH_DIM_THRUSTER_POWER_COEF, 1.0, BENCH_UNIT_REF_NONE},
  /* compressibility, 1/Pa (sea water: about 4.4e-10 1/Pa, 4.4e-6 1/dbar) */
  {"1/Pa",   BENCH_DIM_COMPRESSIBILITY, 1.0,  BENCH_UNIT_REF_NONE},
  {"1/MPa",  BENCH_DIM_COMPRESSIBILITY, 1e-6, BENCH_UNIT_REF_NONE},
  {"1/GPa",  BENCH_DIM_COMPRESSIBILITY, 1e-9, BENCH_UNIT_REF_NONE},
  {"1/dbar", BENCH_DIM_COMPRESSIBILITY, 1e-4, BENCH_UNIT_REF_NONE},
  {"1/bar",  BENCH_DIM_COMPRESSIBILITY, 1e-5, BENCH_UNIT_REF_NONE},
  /* volumetric thermal expansion, 1/K (a kelvin and a degree Celsius are the same step) */
  {"1/K",    BENCH_DIM_THERMAL_EXPANSION, 1.0,  BENCH_UNIT_REF_NONE},
  {"1/degC", BENCH_DIM_THERMAL_EXPANSION, 1.0,  BENCH_UNIT_REF_NONE},
  {"ppm/K",  BENCH_DIM_THERMAL_EXPANSION, 1e-6, BENCH_UNIT_REF_NONE},
  /* current, A (the bench power supply's limit) */
  {"A",  BENCH_DIM_CURRENT, 1.0,  BENCH_UNIT_REF_NONE},
  {"mA", BENCH_DIM_CURRENT, 1e-3, BENCH_UNIT_REF_NONE},
};

static const struct {
  const char *name;
  const char *si;
} k_dims[BENCH_DIM_COUNT] = {
  [BENCH_DIM_LENGTH] = {"length", "m"},
  [BENCH_DIM_ANGLE] = {"angle", "rad"},
  [BENCH_DIM_MASS] = {"mass", "kg"},
  [BENCH_DIM_VOLUME] = {"volume", "m^3"},
  [BENCH_DIM_DENSITY] = {"density", "kg/m^3"},
  [BENCH_DIM_AREA] = {"area", "m^2"},
  [BENCH_DIM_INERTIA] = {"moment of inertia", "kg m^2"},
  [BENCH_DIM_SPEED] = {"speed", "m/s"},
  [BENCH_DIM_ANGULAR_RATE] = {"angular rate", "rad/s"},
  [BENCH_DIM_VOLUME_RATE] = {"volume rate", "m^3/s"},
  [BENCH_DIM_TIME] = {"time", "s"},
  [BENCH_DIM_ROTATION_SPEED] = {"rotation speed", "rpm"},
  [BENCH_DIM_THRUST_COEF] = {"thrust coefficient", "N/rpm^2"},
  [BENCH_DIM_TORQUE_COEF] = {"torque coefficient", "N m/rpm^2"},
  [BENCH_DIM_STIFFNESS] = {"stiffness", "N/m"},
  [BENCH_DIM_DIMENSIONLESS] = {"dimensionless number", "1"},
  [BENCH_DIM_PER_ANGLE] = {"coefficient per angle", "1/rad"},
  [BENCH_DIM_PER_ANGLE2] = {"coefficient per angle squared", "1/rad^2"},
  [BENCH_DIM_FORCE_COEF] = {"force coefficient", "1"},
  [BENCH_DIM_FORCE_COEF_PER_ANGLE] = {"force coefficient per angle", "1/rad"},
  [BENCH_DIM_FORCE_COEF_PER_ANGLE2] = {"force coefficient per angle squared", "1/rad^2"},
  [BENCH_DIM_MOMENT_COEF] = {"moment coefficient", "1"},
  [BENCH_DIM_MOMENT_COEF_PER_ANGLE] = {"moment coefficient per angle", "1/rad"},
  [BENCH_DIM_SI_VECTOR] = {"vector of SI quantities", "SI"},
  [BENCH_DIM_PERIOD] = {"period", "s"},
  [BENCH_DIM_ANGULAR_RATE_WALK] = {"angular rate random walk", "rad/s/sqrt(s)"},
  [BENCH_DIM_ACCELERATION] = {"acceleration", "m/s^2"},
  [BENCH_DIM_PRESSURE] = {"pressure", "Pa"},
  [BENCH_DIM_TEMPERATURE] = {"temperature", "degC"},
  [BENCH_DIM_ENERGY] = {"energy", "J"},
  [BENCH_DIM_VOLTAGE] = {"voltage", "V"},
  [BENCH_DIM_RESISTANCE] = {"electrical resistance", "ohm"},
  [BENCH_DIM_POWER] = {"power", "W"},
  [BENCH_DIM_THRUSTER_POWER_COEF] = {"thruster power coefficient", "W/rpm^3"},
  [BENCH_DIM_COMPRESSIBILITY] = {"compressibility", "1/Pa"},
  [BENCH_DIM_THERMAL_EXPANSION] = {"thermal expansion", "1/K"},
  [BENCH_DIM_CURRENT] = {"current", "A"},
};
/* clang-format on */

#define N_UNITS (sizeof k_units / sizeof k_units[0])

static int dim_ok(bench_unit_dim_t dim) {
  return (int)dim >= 0 && dim < BENCH_DIM_COUNT;
}

/* Appends s to out[*n] (bounded); returns 0, or -1 when it does not fit. */
static int put(char *out, size_t *n, const char *s) {
  size_t k = strlen(s);
  if (*n + k >= UNIT_MAX) return -1;
  memcpy(out + *n, s, k);
  *n += k;
  return 0;
}

/* Normalises a unit spelling (see the header).  Returns 0, or -1 when the
 * result would not fit in UNIT_MAX. */
static int normalise(const char *in, char out[UNIT_MAX]) {
  size_t n = 0;
  int pending_space = 0;
  const unsigned char *p = (const unsigned char *)in;
  while (*p != '\0') {
    const char *rep = NULL;
    size_t adv = 1;
    int space = 0;
    if (*p == ' ' || *p == '\t' || *p == '*') {
      space = 1;
    } else if (p[0] == 0xC2 && p[1] == 0xB7) { /* middle dot */
      space = 1;
      adv = 2;
    } else if (p[0] == 0xC2 && p[1] == 0xB2) {
      rep = "^2";
      adv = 2;
    } else if (p[0] == 0xC2 && p[1] == 0xB3) {
      rep = "^3";
      adv = 2;
    } else if (p[0] == 0xC2 && p[1] == 0xB0) {
      rep = "deg";
      adv = 2;
    } else if (p[0] == 0xCE && p[1] == 0xA9) { /* Greek capital omega */
      rep = "ohm";
      adv = 2;
    } else if (p[0] == 0xE2 && p[1] == 0x84 && p[2] == 0xA6) { /* ohm sign */
      rep = "ohm";
      adv = 3;
    }
    if (space) {
      pending_space = n > 0;
    } else {
      char one[2] = {(char)*p, '\0'};
      if (pending_space && put(out, &n, " ") != 0) return -1;
      pending_space = 0;
      if (put(out, &n, rep != NULL ? rep : one) != 0) return -1;
    }
    p += adv;
  }
  out[n] = '\0';
  return 0;
}

const bench_unit_t *bench_unit_find(bench_unit_dim_t dim, const char *unit) {
  char norm[UNIT_MAX];
  if (unit == NULL || !dim_ok(dim) || normalise(unit, norm) != 0) return NULL;
  for (size_t i = 0; i < N_UNITS; i++)
    if (k_units[i].dim == dim && strcmp(k_units[i].name, norm) == 0) return &k_units[i];
  return NULL;
}

/* The divisor a row needs: 1, 0.5 rho S or 0.5 rho S c; 0 when the
 * reference is missing or not positive.  Polar rows only. */
static double ref_divisor(const bench_unit_t *u, const bench_unit_polar_ref_t *ref) {
  double q;
  if (ref == NULL || !(ref->density > 0.0) || !(ref->area > 0.0)) return 0.0;
  q = 0.5 * ref->density * ref->area;
  if (u->ref == BENCH_UNIT_REF_MOMENT) {
    if (!(ref->chord > 0.0)) return 0.0;
    q *= ref->chord;
  }
  return q;
}

/* value in unit u -> SI (to_si != 0) or SI -> value in u (to_si == 0). */
static int convert(const bench_unit_t *u, const bench_unit_polar_ref_t *ref, double x, int to_si,
                   double *out) {
  double k;
  switch (u->ref) {
  case BENCH_UNIT_REF_NONE:
    *out = to_si ? x * u->scale : x / u->scale;
    return BENCH_UNIT_OK;
  case BENCH_UNIT_REF_RECIPROCAL: /* the same both ways: period = 1 / (f scale) */
    *out = 1.0 / (x * u->scale);
    return BENCH_UNIT_OK;
  case BENCH_UNIT_REF_HEAD:
    if (ref == NULL || !(ref->density > 0.0)) return BENCH_UNIT_EREF;
    k = ref->density * G0;
    *out = to_si ? x * u->scale * k : x / (u->scale * k);
    return BENCH_UNIT_OK;
  case BENCH_UNIT_REF_FORCE:
  case BENCH_UNIT_REF_MOMENT:
    k = ref_divisor(u, ref);
    if (k == 0.0) return BENCH_UNIT_EREF;
    *out = to_si ? x * u->scale / k : x * k / u->scale;
    return BENCH_UNIT_OK;
  }
  return BENCH_UNIT_EINVAL;
}

int bench_unit_to_si(bench_unit_dim_t dim, const char *unit, double value,
                     const bench_unit_polar_ref_t *ref, double *si) {
  const bench_unit_t *u;
  if (unit == NULL || si == NULL || !dim_ok(dim)) return BENCH_UNIT_EINVAL;
  u = bench_unit_find(dim, unit);
  if (u == NULL) return BENCH_UNIT_EUNKNOWN;
  return convert(u, ref, value, 1, si);
}

int bench_unit_from_si(bench_unit_dim_t dim, const char *unit, double si,
                       const bench_unit_polar_ref_t *ref, double *value) {
  const bench_unit_t *u;
  if (unit == NULL || value == NULL || !dim_ok(dim)) return BENCH_UNIT_EINVAL;
  u = bench_unit_find(dim, unit);
  if (u == NULL) return BENCH_UNIT_EUNKNOWN;
  return convert(u, ref, si, 0, value);
}

const char *bench_unit_dim_name(bench_unit_dim_t dim) {
  return dim_ok(dim) ? k_dims[dim].name : "?";
}

const char *bench_unit_si(bench_unit_dim_t dim) {
  return dim_ok(dim) ? k_dims[dim].si : "?";
}

size_t bench_unit_accepted(bench_unit_dim_t dim, char *buf, size_t len) {
  size_t need = 0;
  int full = buf == NULL || len == 0;
  if (!full) buf[0] = '\0';
  if (!dim_ok(dim)) return 0;
  for (size_t i = 0; i < N_UNITS; i++) {
    char item[UNIT_MAX + 2];
    int k;
    if (k_units[i].dim != dim) continue;
    k = snprintf(item, sizeof item, "%s%s", need > 0 ? ", " : "", k_units[i].name);
    if (k < 0) continue;
    /* whole names only: once one does not fit, stop writing */
    if (!full && need + (size_t)k < len)
      memcpy(buf + need, item, (size_t)k + 1);
    else
      full = 1;
    need += (size_t)k;
  }
  return need;
}

const char *bench_unit_not_accepted(bench_unit_dim_t dim, const char *unit, char *buf, size_t n) {
  char list[512];
  const char *noun = bench_unit_dim_name(dim);
  bench_unit_accepted(dim, list, sizeof list);
  if (buf != NULL && n > 0)
    snprintf(buf, n, "unit '%s' is not accepted for %s %s; use %s%s", unit != NULL ? unit : "",
             strchr("aeiou", noun[0]) != NULL && noun[0] != '\0' ? "an" : "a", noun,
             strchr(list, ',') != NULL ? "one of: " : "", list);
  return buf;
}

size_t bench_unit_count(void) {
  return N_UNITS;
}

const bench_unit_t *bench_unit_at(size_t i) {
  return i < N_UNITS ? &k_units[i] : NULL;
}

const char *bench_unit_strerror(int err) {
  switch (err) {
  case BENCH_UNIT_OK:
    return "success";
  case BENCH_UNIT_EUNKNOWN:
    return "unit not accepted for this quantity";
  case BENCH_UNIT_EREF:
    return "unit needs a reference (density, wing area, chord) that is missing or not positive";
  case BENCH_UNIT_EINVAL:
    return "invalid argument";
  default:
    return "unknown unit error";
  }
}
