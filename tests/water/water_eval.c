/* water_eval: the plant's sea water for an outside oracle (water_oracle.py).
 *
 *   water_eval rho                     stdin "SA CT p_dbar" lines -> rho
 *   water_eval sr                      stdin "SP" lines -> SR
 *   water_eval t                       stdin "SA CT p_dbar" lines -> in-situ t
 *   water_eval ct                      stdin "SA t p_dbar" lines -> CT
 *   water_eval column VEHICLE PROFILE  depth p rho CT SA, every 10 m to 1000 m
 *   water_eval budget VEHICLE PROFILE DEPTH KAPPA ALPHA TREF
 *                                      net buoyancy (kg) at 1 m and at DEPTH,
 *                                      level and at rest, fully submerged, with
 *                                      the hull's compressibility (1/Pa), thermal
 *                                      expansion (1/K) and reference temperature
 *                                      (degC) set to KAPPA, ALPHA, TREF
 * PROFILE is a water profile file (fixtures/ocean/README.md). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hug/bench_vehicle.h"
#include "hug/bench_water.h"
#include "hug/plant.h"
#include "hug/plant_water.h"

static double g_hull[3]; /* compressibility, expansion, reference temperature */
static int g_set_hull;

static int model(const char *veh, const char *prof, plant_model_t *m) {
  static plant_params_t p;
  static plant_env_t env;
  char err[512];
  if (bench_vehicle_load(veh, &p, NULL, err, sizeof err) != 0) {
    fprintf(stderr, "water_eval: %s\n", err);
    return -1;
  }
  if (g_set_hull) {
    p.hull_compressibility = g_hull[0];
    p.hull_thermal_expansion = g_hull[1];
    p.hull_reference_temperature = g_hull[2];
  }
  plant_env_default(&env, p.trim_density);
  if (strcmp(prof, "-") != 0 && bench_water_load(prof, &env, err, sizeof err) != 0) {
    fprintf(stderr, "water_eval: %s\n", err);
    return -1;
  }
  int rc = plant_init(m, &p, &env, PLANT_OPT_NO_SURFACE);
  if (rc != PLANT_OK) {
    fprintf(stderr, "water_eval: plant_init: %s\n", plant_strerror(rc));
    return -1;
  }
  return 0;
}

static double net_buoyancy(const plant_model_t *m, double depth) {
  plant_state_t s;
  plant_state_init(m, &s, depth, 0.0, 0.0, 0.0, 0.0, 0.0);
  plant_outputs_t o;
  plant_outputs(m, &s, &o);
  return -o.forces.hydrostatic[2] / m->env.gravity; /* up positive, kg */
}

int main(int argc, char **argv) {
  static plant_model_t m;
  if (argc == 2 && !strcmp(argv[1], "rho")) {
    double sa, ct, p;
    while (scanf("%lf %lf %lf", &sa, &ct, &p) == 3)
      printf("%.10f\n", plant_sw_rho(sa, ct, p));
    return 0;
  }
  if (argc == 2 && (!strcmp(argv[1], "t") || !strcmp(argv[1], "ct"))) {
    int to_t = !strcmp(argv[1], "t");
    double sa, temp, p;
    while (scanf("%lf %lf %lf", &sa, &temp, &p) == 3)
      printf("%.12f\n", to_t ? plant_sw_t_from_ct(sa, temp, p) : plant_sw_ct_from_t(sa, temp, p));
    return 0;
  }
  if (argc == 2 && !strcmp(argv[1], "sr")) {
    double sp;
    while (scanf("%lf", &sp) == 1)
      printf("%.10f\n", plant_sw_sr_from_sp(sp));
    return 0;
  }
  if (argc == 4 && !strcmp(argv[1], "column")) {
    if (model(argv[2], argv[3], &m) != 0) return 1;
    for (int z = 0; z <= 1000; z += 10) {
      plant_water_t w;
      plant_water_at(&m, z, &w);
      printf("%d %.6f %.10f %.6f %.6f\n", z, w.p, w.rho, w.ct, w.sa);
    }
    return 0;
  }
  if (argc == 8 && !strcmp(argv[1], "budget")) {
    for (int i = 0; i < 3; i++)
      g_hull[i] = atof(argv[5 + i]);
    g_set_hull = 1;
    if (model(argv[2], argv[3], &m) != 0) return 1;
    double z = atof(argv[4]);
    printf("volume %.9f\nrho0 %.10f\nnet_surface %.9f\nnet_depth %.9f\n", m.V_fix, m.env.density,
           net_buoyancy(&m, 1.0), net_buoyancy(&m, z));
    return 0;
  }
  fprintf(stderr, "usage: water_eval rho|sr|t|ct | column VEHICLE PROFILE | budget VEHICLE PROFILE "
                  "DEPTH KAPPA ALPHA TREF\n");
  return 2;
}
