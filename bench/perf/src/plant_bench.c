/* plant_bench: cost of one RK4 step of the full 6-DOF model.
 *
 * Runs batches of steps of a steady 35 deg dive (the common case) and of a
 * vehicle at the free surface (the strip-integrated hydrostatics), takes
 * the median batch, and prints ns per step and the factor faster than real
 * time at the step period.  A baseline measured in the same run -- the cost
 * of the force evaluation alone -- puts the figure in proportion on a noisy
 * machine.  The same dive in the stratified lake (fixtures/ocean/
 * lake-summer.csv) with a compressible hull gives the cost of the water
 * column, as a ratio to the dive in water of one density.
 *
 * usage: plant_bench [VEHICLE_FILE [STEP_S]]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hug/bench_vehicle.h"
#include "hug/bench_water.h"
#include "hug/plant.h"
#include "measure.h"

#define BATCHES 31
#define STEPS 20000

/* cache NULL: plant_step; else plant_step_cached with it */
static double median_step_ns(const plant_model_t *m, plant_state_t *s, const plant_cmd_t *c,
                             double dt, plant_step_cache_t *cache) {
  double t[BATCHES];
  for (int b = 0; b < BATCHES; b++) {
    plant_state_t w = *s;
    double t0 = measure_now_ns();
    for (int i = 0; i < STEPS; i++)
      if (plant_step_cached(m, &w, c, dt, cache) != PLANT_OK) return NAN;
    t[b] = (measure_now_ns() - t0) / STEPS;
    *s = w;
  }
  return measure_median(t, BATCHES);
}

static double median_outputs_ns(const plant_model_t *m, const plant_state_t *s) {
  double t[BATCHES];
  volatile double sink = 0.0;
  plant_outputs_t o;
  for (int b = 0; b < BATCHES; b++) {
    double t0 = measure_now_ns();
    for (int i = 0; i < STEPS / 4; i++) {
      plant_outputs(m, s, &o);
      sink += o.speed;
    }
    t[b] = (measure_now_ns() - t0) / (STEPS / 4);
  }
  return measure_median(t, BATCHES);
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : HUG_FIXTURES_DIR "/vehicles/hug200.yaml";
  double dt = argc > 2 ? atof(argv[2]) : 0.001;
  plant_params_t p;
  bench_vehicle_info_t info;
  char err[512];
  if (bench_vehicle_load(path, &p, &info, err, sizeof err) != BENCH_VEHICLE_OK) {
    fprintf(stderr, "plant_bench: %s\n", err);
    return 3;
  }
  plant_env_t env;
  plant_env_default(&env, p.trim_density);
  static plant_model_t m;
  if (plant_init(&m, &p, &env, 0) != PLANT_OK) return 3;
  plant_glide_t g;
  double zeta = -35.0 * 3.14159265358979323846 / 180.0;
  if (plant_glide_at_ballast(&m, zeta, p.ballast_min, &g) != PLANT_OK) return 1;

  /* submerged: settle 100 s into the dive first */
  plant_state_t s;
  plant_state_init(&m, &s, 20.0, 0.0, g.pitch, 0.0, p.ballast_min, g.shifter);
  plant_cmd_t c = {p.ballast_min, g.shifter, 0.05, 0.0};
  for (int i = 0; i < 100000; i++)
    plant_step(&m, &s, &c, dt);
  plant_state_t s2 = s;
  double sub = median_step_ns(&m, &s, &c, dt, NULL);
  /* the same glide, the actuators holding, as the bench steps it: what the
   * step keeps from the one before (plant_step_cached) */
  plant_step_cache_t cache;
  plant_step_cache_reset(&cache);
  double sub_cached = median_step_ns(&m, &s2, &c, dt, &cache);
  double base = median_outputs_ns(&m, &s);

  /* at the surface: partially emerged hull, strip hydrostatics */
  plant_state_t f;
  plant_state_init(&m, &f, 0.05, 0.0, 0.0, 0.0, p.ballast_max, 0.0);
  plant_cmd_t cf = {p.ballast_max, 0.0, 0.0, 0.0};
  for (int i = 0; i < 20000; i++)
    plant_step(&m, &f, &cf, dt);
  double surf = median_step_ns(&m, &f, &cf, dt, NULL);

  /* the same dive in the stratified lake, the hull compressible */
  static plant_model_t mw;
  plant_params_t pw = p;
  pw.hull_compressibility = 3e-10;
  pw.hull_thermal_expansion = 6.9e-5;
  pw.hull_reference_temperature = 20.0;
  if (bench_water_load(HUG_FIXTURES_DIR "/ocean/lake-summer.csv", &env, err, sizeof err) != 0) {
    fprintf(stderr, "plant_bench: %s\n", err);
    return 3;
  }
  if (plant_init(&mw, &pw, &env, 0) != PLANT_OK) return 3;
  plant_state_t sw;
  plant_state_init(&mw, &sw, 20.0, 0.0, g.pitch, 0.0, p.ballast_min, g.shifter);
  for (int i = 0; i < 100000; i++)
    plant_step(&mw, &sw, &c, dt);
  double water = median_step_ns(&mw, &sw, &c, dt, NULL);
  double sub_again = median_step_ns(&m, &s, &c, dt, NULL); /* after, for the ratio */

  printf("plant_bench: vehicle %s, step %.4g s, %d batches of %d steps, median\n", info.name, dt,
         BATCHES, STEPS);
  printf("  submerged RK4 step      %8.1f ns  (%.0fx faster than real time)\n", sub,
         dt * 1e9 / sub);
  printf(
      "  the same, cached context %8.1f ns  (%.0fx; ratio cached / plain %.3f: the actuators\n"
      "                           holding, as in a glide; plant_step_cached, as the bench steps)\n",
      sub_cached, dt * 1e9 / sub_cached, sub_cached / sub);
  printf("  surface RK4 step        %8.1f ns  (%.0fx faster than real time)\n", surf,
         dt * 1e9 / surf);
  printf("  one force evaluation    %8.1f ns  (baseline: a step costs %.2f evaluations)\n", base,
         sub / base);
  printf("  submerged, water column %8.1f ns  (ratio to one density %.3f: TEOS-10 lake profile,\n"
         "                           compressible hull; target <= 1.15)\n",
         water, water / (0.5 * (sub + sub_again)));
  printf("  target: <= 2000 ns per step: %s\n",
         (sub <= 2000.0 && surf <= 2000.0) ? "met" : "NOT met");
  return 0;
}
