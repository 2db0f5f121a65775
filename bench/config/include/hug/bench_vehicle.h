/*
 * hug/bench_vehicle.h - vehicle parameter files (YAML) -> plant_params_t
 * and plant_sensor_params_t.
 *
 * The format is described field by field in fixtures/vehicles/README.md.
 * In short: every physical parameter is {value, unit, source}; values are
 * converted to SI through hug/bench_unit.h (the one place that knows
 * degrees, cc, mm, ...), then range-checked.
 *
 * Loading is for start-up, not for the real-time path: it reads a file,
 * allocates (libyaml, libcyaml) and frees everything before it returns.
 * It keeps no state and is safe to call from several threads at once.
 */
#ifndef HUG_BENCH_VEHICLE_H
#define HUG_BENCH_VEHICLE_H

#include <stddef.h>

#include "hug/plant.h"
#include "hug/plant_sensors.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
  BENCH_VEHICLE_OK = 0,
  BENCH_VEHICLE_EINVAL = -1,  /* NULL path or out */
  BENCH_VEHICLE_EIO = -2,     /* the file cannot be opened or read (or is > 1 MiB) */
  BENCH_VEHICLE_EPARSE = -3,  /* not well-formed YAML */
  BENCH_VEHICLE_ESCHEMA = -4, /* unknown key, missing field, wrong type, bad format */
  BENCH_VEHICLE_EUNIT = -5,   /* a unit not accepted for that field */
  BENCH_VEHICLE_ERANGE = -6,  /* physically impossible value */
  BENCH_VEHICLE_ENOMEM = -7,  /* out of memory */
};

/* The largest vehicle file accepted, bytes. */
#define BENCH_VEHICLE_MAX_FILE (1024u * 1024u)

/* What was loaded, for logs and reports. */
typedef struct {
  char name[64];           /* `name:` of the file (identifier) */
  char title[160];         /* `title:` of the file */
  char path[512];          /* the path given to bench_vehicle_load[_ex] (truncated to fit) */
  unsigned long long hash; /* FNV-1a 64 of the file bytes */
} bench_vehicle_info_t;

/* Loads the vehicle file at `path` into *out: *out starts from
 * plant_params_default() and every field the file gives is overwritten
 * with its SI value; fields the file may omit keep their default.  The
 * sensor and battery sections are checked but not returned: use
 * bench_vehicle_load_ex() for them (this function is that one with
 * sp = NULL).
 *
 * Returns BENCH_VEHICLE_OK, or a negative BENCH_VEHICLE_* code.  On error,
 * *out and *info are unchanged and `err` (when not NULL and errlen > 0)
 * holds one line, without a newline, truncated to errlen - 1 characters:
 *     FILE:LINE:COL: field 'hull.a': <what is wrong>
 * LINE:COL (1-based) is that of the offending key (unknown key) or value
 * (wrong type, unit, range); for a missing field, that of the key of the
 * enclosing mapping (for a top-level field, the first key of the file).
 * I/O errors read "FILE: cannot open: <strerror>", without a position.
 * On success err is set to "" and *info (when not NULL) is filled.
 *
 * `info` may be NULL.  Allocates only while loading and frees everything
 * before returning; no pointer into the file outlives the call.  Blocks on
 * file I/O. */
int bench_vehicle_load(const char *path, plant_params_t *out, bench_vehicle_info_t *info, char *err,
                       size_t errlen);

/* As bench_vehicle_load(), and also the sensor and battery models: loads
 * the vehicle file at `path` into *out and, when `sp` is not NULL, into
 * *sp.  *out starts from plant_params_default() and *sp from
 * plant_sensor_params_default(); every field the file gives overwrites the
 * default with its SI value.  The sections sensors.imu, sensors.depth,
 * sensors.dvl, sensors.gps and battery are optional as a whole: an absent
 * one keeps all its defaults, a present one must give all its fields.
 * Rates given in Hz become periods (1 / f); pressures given as a head of
 * water become rho g0 h with the file's trim_density and standard gravity.
 *
 * The file is checked in full whether `sp` is NULL or not: a bad sensor
 * or battery field fails bench_vehicle_load() too.  (bench_vehicle_load is
 * this function with sp = NULL.)
 *
 * Returns BENCH_VEHICLE_OK, or a negative BENCH_VEHICLE_* code, with the
 * errors and the err message of bench_vehicle_load() (EINVAL for a NULL
 * path or out; sp and info may be NULL).  On error *out, *sp and *info are
 * unchanged.  On success err is set to "", and *sp and *info (when not
 * NULL) are filled.  Allocates only while loading and frees everything
 * before returning; no pointer into the file outlives the call.  Blocks on
 * file I/O.  Keeps no state; thread-safe. */
int bench_vehicle_load_ex(const char *path, plant_params_t *out, plant_sensor_params_t *sp,
                          bench_vehicle_info_t *info, char *err, size_t errlen);

/* As bench_vehicle_load_ex(), from the len bytes at text (the document as
 * it would be in the file; not NUL-terminated needed) instead of reading
 * `path`, which still names the file in messages and in *info (its hash is
 * that of text).  text NULL: reads path.  The same errors, checks and
 * allocation; nothing is kept. */
int bench_vehicle_load_text(const char *path, const char *text, size_t len, plant_params_t *out,
                            plant_sensor_params_t *sp, bench_vehicle_info_t *info, char *err,
                            size_t errlen);

/* A physical field of the file (a quantity), as the loader converts and
 * checks it: its dimension (hug/bench_unit.h), its number of values
 * (1, 3 or 6) and the SI range every value must lie in (lo/hi may be
 * -HUGE_VAL/HUGE_VAL; an open bound is outside).  Cross checks between
 * fields (travel_min <= travel_max, ...) are not part of it. */
typedef struct {
  int dim; /* bench_unit_dim_t */
  unsigned n;
  double lo, hi;
  int lo_open, hi_open;
} bench_vehicle_field_t;

/* Fills *out (may be NULL) for field, a quantity's path in the file
 * ("wing.area", "sensors.imu.gyro_noise").  BENCH_VEHICLE_OK, or
 * BENCH_VEHICLE_ESCHEMA when field is not a quantity of the format.  No
 * allocation, no state. */
int bench_vehicle_field(const char *field, bench_vehicle_field_t *out);

/* Returns a static string for a BENCH_VEHICLE_* code; never NULL. */
const char *bench_vehicle_strerror(int err);

/* FNV-1a 64 of n bytes (the hash in bench_vehicle_info_t).  No allocation. */
unsigned long long bench_vehicle_fnv1a64(const void *data, size_t n);

#ifdef __cplusplus
}
#endif
#endif
