/*
 * hug/bench_vehicle.h - vehicle parameter files (YAML) -> plant_params_t.
 *
 * The format is described field by field in fixtures/vehicles/README.md.
 * In short: every physical parameter is {value, unit, source}; values are
 * converted to SI through hug/bench_units.h (the one place that knows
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
  char path[512];          /* the path given to bench_vehicle_load (truncated to fit) */
  unsigned long long hash; /* FNV-1a 64 of the file bytes */
} bench_vehicle_info_t;

/* Loads the vehicle file at `path` into *out: *out starts from
 * plant_params_default() and every field the file gives is overwritten
 * with its SI value; fields the file may omit keep their default.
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

/* Returns a static string for a BENCH_VEHICLE_* code; never NULL. */
const char *bench_vehicle_strerror(int err);

/* FNV-1a 64 of n bytes (the hash in bench_vehicle_info_t).  No allocation. */
unsigned long long bench_vehicle_fnv1a64(const void *data, size_t n);

#ifdef __cplusplus
}
#endif
#endif
