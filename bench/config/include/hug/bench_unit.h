/*
 * hug/bench_unit.h - unit conversion at the edge of the bench.
 *
 * Inside hugbench every quantity is SI (m, s, rad, kg, N, m^3, Pa, J, V, W;
 * rpm for the thruster and degC for temperature, as in plant.h and
 * plant_sensors.h).  Degrees, cc, mm, litres, deg/s, cc/s, kgf and
 * the like exist only in files, on the command line and on the bus; this
 * module is the one place where they are converted.  The table of accepted
 * units lives in units.c and nowhere else.
 *
 * A unit is always looked up for a dimension (what the number means): "deg"
 * is accepted for an angle but not for a length, and "1/rad" for a lift
 * slope but not for a drag coefficient.  Unit strings are compared after
 * normalisation: surrounding blanks are dropped, runs of blanks, '*' and the
 * middle dot U+00B7 become one space, U+00B2 / U+00B3 become ^2 / ^3,
 * U+00B0 becomes "deg" and the omegas U+03A9 / U+2126 become "ohm"; so
 * "kg*m^2", "kg  m^2" and "kg m²" are the same, and so are "°C" and "degC".
 * Case matters ("mm" is not "Mm"); the litre is accepted as "L" and "l".
 *
 * Dimensional polar coefficients (Graver 2005 style, force = K V^2) are
 * converted with a reference: C = K / (0.5 rho S) for forces and
 * C = K / (0.5 rho S c) for moments, c = S / span the mean chord.  A head
 * of water ("m of water") is a pressure p = rho g0 h with the reference
 * density and standard gravity g0 = 9.80665 m/s^2.  A sampling period may
 * be given as a rate: "Hz" converts to the period 1 / f (and back).
 *
 * Nothing here allocates, blocks or keeps state; every function is
 * thread-safe.  Returned strings are static and live forever.
 */
#ifndef HUG_BENCH_UNITS_H
#define HUG_BENCH_UNITS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

enum {
  BENCH_UNIT_OK = 0,
  BENCH_UNIT_EUNKNOWN = -1, /* unit not accepted for that dimension */
  BENCH_UNIT_EREF = -2,     /* dimensional coefficient without a usable reference */
  BENCH_UNIT_EINVAL = -3,   /* NULL argument or dimension out of range */
};

/* What a number means.  The SI unit of each is given by bench_unit_si(). */
typedef enum {
  BENCH_DIM_LENGTH = 0,            /* m */
  BENCH_DIM_ANGLE,                 /* rad */
  BENCH_DIM_MASS,                  /* kg */
  BENCH_DIM_VOLUME,                /* m^3 */
  BENCH_DIM_DENSITY,               /* kg/m^3 */
  BENCH_DIM_AREA,                  /* m^2 */
  BENCH_DIM_INERTIA,               /* kg m^2 */
  BENCH_DIM_SPEED,                 /* m/s */
  BENCH_DIM_ANGULAR_RATE,          /* rad/s */
  BENCH_DIM_VOLUME_RATE,           /* m^3/s */
  BENCH_DIM_TIME,                  /* s */
  BENCH_DIM_ROTATION_SPEED,        /* rpm (the plant's unit for the thruster) */
  BENCH_DIM_THRUST_COEF,           /* N/rpm^2 */
  BENCH_DIM_TORQUE_COEF,           /* N m/rpm^2 */
  BENCH_DIM_STIFFNESS,             /* N/m */
  BENCH_DIM_DIMENSIONLESS,         /* 1 */
  BENCH_DIM_PER_ANGLE,             /* 1/rad (e.g. a rudder lift slope) */
  BENCH_DIM_PER_ANGLE2,            /* 1/rad^2 */
  BENCH_DIM_FORCE_COEF,            /* 1, or N s^2/m^2 with a reference */
  BENCH_DIM_FORCE_COEF_PER_ANGLE,  /* 1/rad, or N s^2/m^2/rad */
  BENCH_DIM_FORCE_COEF_PER_ANGLE2, /* 1/rad^2, or N s^2/m^2/rad^2 */
  BENCH_DIM_MOMENT_COEF,           /* 1, or N s^2/m */
  BENCH_DIM_MOMENT_COEF_PER_ANGLE, /* 1/rad, or N s^2/m/rad */
  BENCH_DIM_SI_VECTOR,             /* mixed vector, each entry in its own SI unit: "SI" */
  BENCH_DIM_PERIOD,                /* s (a sampling period; also given as a rate, Hz) */
  BENCH_DIM_ANGULAR_RATE_WALK,     /* rad/s/sqrt(s) (gyro bias random walk) */
  BENCH_DIM_ACCELERATION,          /* m/s^2 */
  BENCH_DIM_PRESSURE,              /* Pa (also a head of water, with a reference density) */
  BENCH_DIM_TEMPERATURE,           /* degC (the plant's unit; no kelvin) */
  BENCH_DIM_ENERGY,                /* J */
  BENCH_DIM_VOLTAGE,               /* V */
  BENCH_DIM_RESISTANCE,            /* ohm */
  BENCH_DIM_POWER,                 /* W */
  BENCH_DIM_THRUSTER_POWER_COEF,   /* W/rpm^3 (P = k |n|^3) */
  BENCH_DIM_COMPRESSIBILITY,       /* 1/Pa (a fractional change of volume per pressure) */
  BENCH_DIM_THERMAL_EXPANSION,     /* 1/K (a fractional change of volume per kelvin) */
  BENCH_DIM_CURRENT,               /* A */
  BENCH_DIM_COUNT
} bench_unit_dim_t;

/* How a row converts, beyond its scale. */
typedef enum {
  BENCH_UNIT_REF_NONE = 0,       /* SI = value * scale */
  BENCH_UNIT_REF_FORCE = 1,      /* SI = value * scale / (0.5 rho S) */
  BENCH_UNIT_REF_MOMENT = 2,     /* SI = value * scale / (0.5 rho S c) */
  BENCH_UNIT_REF_HEAD = 3,       /* SI = value * scale * rho * g0 (a head of water) */
  BENCH_UNIT_REF_RECIPROCAL = 4, /* SI = 1 / (value * scale) (a rate given for a period);
                                    needs no reference; a value of 0 gives +-inf */
} bench_unit_ref_t;

/* One row of the unit table. */
typedef struct {
  const char *name;     /* canonical spelling, e.g. "cc/s" */
  bench_unit_dim_t dim; /* the dimension it is accepted for */
  double scale;         /* SI per unit (before the reference, if any) */
  bench_unit_ref_t ref;
} bench_unit_t;

/* Reference for dimensional polar coefficients and heads of water. */
typedef struct {
  double density; /* kg/m^3 (polar units and heads of water) */
  double area;    /* reference (wing) area S, m^2 */
  double chord;   /* mean chord c = S / span, m (moments only) */
} bench_unit_polar_ref_t;

/* The row for `unit` in dimension `dim`, or NULL when that unit is not
 * accepted there (or an argument is NULL / out of range).  The pointer is
 * to static storage. */
const bench_unit_t *bench_unit_find(bench_unit_dim_t dim, const char *unit);

/* Converts `value` expressed in `unit` to SI for `dim`.  `ref` is needed
 * only by dimensional polar units and heads of water (it may be NULL
 * otherwise).  Returns BENCH_UNIT_OK with *si set; BENCH_UNIT_EUNKNOWN,
 * BENCH_UNIT_EREF (ref NULL, or density, area or, for moments, chord not
 * > 0; a head needs only the density) or BENCH_UNIT_EINVAL, with *si
 * unchanged.  A reciprocal unit turns 0 into an infinity: the caller
 * range-checks the result. */
int bench_unit_to_si(bench_unit_dim_t dim, const char *unit, double value,
                     const bench_unit_polar_ref_t *ref, double *si);

/* The inverse: `si` expressed in `unit`.  Same returns as bench_unit_to_si. */
int bench_unit_from_si(bench_unit_dim_t dim, const char *unit, double si,
                       const bench_unit_polar_ref_t *ref, double *value);

/* Human name of a dimension ("length", "angular rate", ...); "?" if out of
 * range.  Static string. */
const char *bench_unit_dim_name(bench_unit_dim_t dim);

/* The SI spelling for a dimension ("m", "rad/s", "1/rad", ...). */
const char *bench_unit_si(bench_unit_dim_t dim);

/* Writes the accepted spellings for `dim`, comma-separated ("m, cm, mm"),
 * into buf (always NUL-terminated when len > 0, truncated if needed).
 * Returns the length the full list needs, excluding the NUL (as snprintf). */
size_t bench_unit_accepted(bench_unit_dim_t dim, char *buf, size_t len);

/* The one wording of a unit not accepted, for every loader: writes
 * "unit 'U' is not accepted for a length; use one of: m, cm, mm, km" ("use
 * m" when the dimension has one unit) into buf (truncated to n, always
 * NUL-terminated when n > 0) and returns buf.  No allocation. */
const char *bench_unit_not_accepted(bench_unit_dim_t dim, const char *unit, char *buf, size_t n);

/* The whole table, for documentation and tests: number of rows, and row i
 * (NULL when i is out of range). */
size_t bench_unit_count(void);
const bench_unit_t *bench_unit_at(size_t i);

/* Returns a static string for a BENCH_UNIT_* code; never NULL. */
const char *bench_unit_strerror(int err);

#ifdef __cplusplus
}
#endif
#endif
