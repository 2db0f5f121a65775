/* Shared helpers of the cmocka tests. */
#ifndef HUG_TEST_SUPPORT_H
#define HUG_TEST_SUPPORT_H

#include <math.h>
#include <stdio.h>

#include "hug/bench_vehicle.h"
#include "hug/plant.h"

#define DEG (3.14159265358979323846 / 180.0)
#define HUG_FILE HUG_SOURCE_DIR "/fixtures/vehicles/hug200.yaml"
#define SLOCUM_FILE HUG_SOURCE_DIR "/fixtures/vehicles/slocum-graver.yaml"

/* Loads a vehicle file and builds its model in water of its trim density;
 * fails the test on error. */
static inline void load_model(const char *path, plant_params_t *p, plant_model_t *m,
                              unsigned options) {
  char err[512];
  int rc = bench_vehicle_load(path, p, NULL, err, sizeof err);
  if (rc != BENCH_VEHICLE_OK) fprintf(stderr, "%s\n", err);
  assert_int_equal(rc, BENCH_VEHICLE_OK);
  plant_env_t env;
  plant_env_default(&env, p->trim_density);
  assert_int_equal(plant_init(m, p, &env, options), PLANT_OK);
}

static inline void assert_rel(double actual, double expected, double tol, const char *what) {
  double rel = fabs(actual / expected - 1.0);
  if (!(rel <= tol))
    fail_msg("%s: %.6g, expected %.6g within %.3g%% (off by %.3g%%)", what, actual, expected,
             tol * 100, rel * 100);
}

static inline void assert_abs(double actual, double expected, double tol, const char *what) {
  if (!(fabs(actual - expected) <= tol))
    fail_msg("%s: %.8g, expected %.8g +/- %.3g", what, actual, expected, tol);
}

#endif
