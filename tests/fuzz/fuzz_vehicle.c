/* Fuzz target: the vehicle file loader (bench_vehicle_load_ex: libyaml
 * pass, libcyaml schema, units, ranges, then the model from it).
 * Oracles: no crash or sanitizer report; an error always has a message;
 * a file that loads gives a model plant_init() accepts. */
#include "fuzz_file.h"

#include "hug/bench_vehicle.h"
#include "hug/plant.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check(const char *path) {
  char err[512];
  static plant_params_t p;
  static plant_sensor_params_t sp;
  bench_vehicle_info_t info;
  err[0] = '\0';
  int rc = bench_vehicle_load_ex(path, &p, &sp, &info, err, sizeof err);
  if (rc != BENCH_VEHICLE_OK && err[0] == '\0') abort();
  if (rc == BENCH_VEHICLE_OK) {
    static plant_env_t env;
    static plant_model_t m;
    plant_env_default(&env, p.trim_density);
    if (plant_init(&m, &p, &env, 0) != PLANT_OK) abort();
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  return fuzz_with_file(data, size, check);
}
