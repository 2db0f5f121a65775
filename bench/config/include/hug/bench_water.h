/*
 * hug/bench_water.h - a water profile file: the temperature and salinity of
 * the water column, as a CTD cast gives them, for the plant's stratified,
 * compressible ocean (plant_env_t.water, hug/plant_water.h).
 *
 * The format (fixtures/ocean/README.md): CSV, '#' comment lines, then a
 * header naming three columns, then one row per depth, depths increasing:
 *   - depth: `depth_m` (m below the surface);
 *   - temperature: `conservative_temperature_degC` (TEOS-10 CT);
 *   - salinity: `absolute_salinity_g_kg` (TEOS-10 SA) or
 *     `practical_salinity` (PSS-78, taken as Reference-Composition
 *     Salinity, plant_sw_sr_from_sp).
 * An in-situ or potential temperature column is refused with what to do
 * (convert it with TEOS-10's CT_from_t or CT_from_pt first).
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
