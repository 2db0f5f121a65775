/*
 * hug/bench_water.h - a water profile file: the temperature and salinity of
 * the water column, as a CTD cast gives them, for the plant's stratified,
 * compressible ocean (plant_env_t.water, hug/plant_water.h).
 *
 * The format (fixtures/ocean/README.md): CSV, '#' comment lines, then a
 * header naming three columns, then one row per depth, depths increasing.
 * The column names say the kinds:
 *   - depth: `depth_m` (m below the surface);
 *   - temperature: `conservative_temperature_degC` (TEOS-10 CT) or
 *     `in_situ_temperature_degC` (ITS-90, what a CTD measures);
 *   - salinity: `absolute_salinity_g_kg` (TEOS-10 SA) or
 *     `practical_salinity` (PSS-78, taken as Reference-Composition
 *     Salinity, plant_sw_sr_from_sp: the Absolute Salinity Anomaly is taken
 *     as 0).
 * A comment line `# position: LAT LON` (degrees north and east) before
 * the header gives where a cast was taken; in-situ temperature with
 * practical salinity (a CTD cast) needs it.  An in-situ temperature is
 * converted to CT when loaded (plant_sw_ct_from_t) at the row's sea
 * pressure: with a position, the UNESCO 1983 pressure of the depth at that
 * latitude (the inverse of the formula CTD software makes depth with,
 * plant_unesco_pressure); without, the weight of the column above by the
 * trapezoidal rule over the rows at standard gravity (as the plant's
 * table).  Other column names are refused with what to do.
 *
 * Contract: loads into env->water / env->n_water and sets env->density to
 * the profile's density at the surface (what plant_init sets it to; the
 * rest of env is left as it was); on error returns -1, leaves env unchanged and writes one line
 * "FILE:LINE:COL: what" (or "FILE: cannot open: why") into err.  No
 * allocation beyond the stdio stream, which is closed before returning;
 * blocks on file I/O only (bench_input.h: regular files of at most 1 MiB).
 */
#ifndef HUG_BENCH_WATER_H
#define HUG_BENCH_WATER_H

#include <stddef.h>

#include "hug/plant.h"

int bench_water_load(const char *path, plant_env_t *env, char *err, size_t errlen);

#endif
