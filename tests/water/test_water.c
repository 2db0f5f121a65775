/* The ocean's edges and its water column: profile files (bench_water_load),
 * the column in the plant, the surface, the seabed, the pump's stall, a
 * vehicle let go in a current. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "hug/bench_water.h"
#include "hug/plant_sensors.h"
#include "hug/plant_water.h"
#include "../test_support.h"

#define OCEAN HUG_SOURCE_DIR "/fixtures/ocean/"

static plant_params_t P;
static char g_dir[64];

static int setup(void **state) {
  (void)state;
  char err[512];
  if (bench_vehicle_load(HUG_FILE, &P, NULL, err, sizeof err) != 0) {
    fprintf(stderr, "%s\n", err);
    return -1;
  }
  snprintf(g_dir, sizeof g_dir, "/tmp/hug-water-XXXXXX");
  return mkdtemp(g_dir) ? 0 : -1;
}

/* Writes text into a file of the test folder; returns its path (static). */
static const char *file_with(const char *name, const char *text) {
  static char path[160];
  snprintf(path, sizeof path, "%s/%s", g_dir, name);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
  return path;
}

/* Loading text must fail with an error that contains want (after the path). */
static void refused(const char *name, const char *text, const char *want) {
  const char *path = file_with(name, text);
  plant_env_t env;
  plant_env_default(&env, 1025.0);
  env.n_water = 7; /* unchanged on error */
  char err[512];
  assert_int_equal(bench_water_load(path, &env, err, sizeof err), -1);
  if (strncmp(err, path, strlen(path)) != 0 || !strstr(err, want))
    fail_msg("%s: error '%s', expected '%s' after the path", name, err, want);
  assert_int_equal(env.n_water, 7);
}

static void test_load_shipped(void **state) {
  (void)state;
  plant_env_t env;
  plant_env_default(&env, 1025.0);
  char err[512];
  assert_int_equal(bench_water_load(OCEAN "thermocline-summer.csv", &env, err, sizeof err), 0);
  assert_int_equal(env.n_water, 12);
  assert_abs(env.water[0].ct, 19.5, 1e-12, "CT at the surface");
  assert_abs(env.water[11].depth, 300.0, 1e-12, "last depth");
  assert_int_equal(bench_water_load(OCEAN "isothermal-winter.csv", &env, err, sizeof err), 0);
  assert_int_equal(env.n_water, 5);
  /* practical salinity is taken as reference salinity */
  assert_abs(env.water[0].sa, plant_sw_sr_from_sp(38.45), 1e-12, "SR from SP");
}

static void test_load_errors(void **state) {
  (void)state;
  const char *H = "depth_m,conservative_temperature_degC,absolute_salinity_g_kg\n";
  char t[1024];
  refused("insitu.csv", "depth_m,temperature_degC,practical_salinity\n0,10,35\n",
          ":1:9: column 'temperature_degC': the temperature is conservative_temperature_degC");
  refused("potential.csv", "depth_m,potential_temperature_degC,practical_salinity\n0,10,35\n",
          ":1:9: column 'potential_temperature_degC': the temperature is "
          "conservative_temperature_degC (TEOS-10 CT) or in_situ_temperature_degC");
  refused("salt.csv", "depth_m,in_situ_temperature_degC,salinity_psu\n0,10,35\n",
          ":1:34: column 'salinity_psu': the salinity is absolute_salinity_g_kg");
  refused("two-temps.csv", "depth_m,in_situ_temperature_degC,conservative_temperature_degC\n",
          ":1:34: column 'conservative_temperature_degC' given twice (or two of one quantity)");
  refused("pressure.csv", "pressure_dbar,conservative_temperature_degC,practical_salinity\n",
          ":1:1: column 'pressure_dbar': the profile is by depth");
  refused("nosal.csv", "depth_m,conservative_temperature_degC\n0,10\n", ":1: no salinity column");
  refused("twice.csv", "depth_m,depth_m,conservative_temperature_degC\n",
          ":1:9: column 'depth_m' given twice");
  snprintf(t, sizeof t, "# a comment\n%s0,10,35\n10,abc,35\n", H);
  refused("nan.csv", t, ":4:4: 'abc' is not a number");
  snprintf(t, sizeof t, "%s0,10,35\n10,9,35,1\n", H);
  refused("four.csv", t, ":3:8: text after the third value");
  snprintf(t, sizeof t, "%s0,10,35\n10,9 35\n", H);
  refused("comma.csv", t, ":3:6: expected ',' after the value");
  snprintf(t, sizeof t, "%s0,10,35\n10,9,35\n10,8,35\n", H);
  refused("order.csv", t, ":4:1: depth 10 m does not increase (the row before: 10 m)");
  snprintf(t, sizeof t, "%s0,10,35\n-5,9,35\n", H);
  refused("negative.csv", t, ":3:1: depth -5 m: not in [0, 12000) m");
  snprintf(t, sizeof t, "%s0,45,35\n", H);
  refused("hot.csv", t, ":2:1: conservative temperature 45 degC: outside TEOS-10's range");
  snprintf(t, sizeof t, "%s0,10,50\n", H);
  refused("salty.csv", t, ":2:1: salinity 50 g/kg: outside TEOS-10's range");
  /* numbers are decimal: no hex, no inf or nan */
  snprintf(t, sizeof t, "%s0,10,35\n0x10,9,35\n", H);
  refused("hex.csv", t, ":3:1: '0x10' is not a number");
  snprintf(t, sizeof t, "%s0,10,35\n10,inf,35\n", H);
  refused("inf.csv", t, ":3:4: 'inf' is not a number");
  snprintf(t, sizeof t, "%s0,1e1,0x2p3\n", H);
  refused("hexfloat.csv", t, ":2:7: '0x2p3' is not a number");
  /* a UTF-8 byte order mark before the header is not part of it; UTF-16 is named */
  snprintf(t, sizeof t, "\xef\xbb\xbf%s0,10,35\n10,9.5,35.5\n", H);
  {
    plant_env_t env;
    char err[512];
    assert_int_equal(bench_water_load(file_with("bom.csv", t), &env, err, sizeof err), 0);
    assert_int_equal(env.n_water, 2);
  }
  refused("utf16.csv",
          "\xff\xfe"
          "d,e\n",
          ":1:1: UTF-16 text (a byte order mark)");
  refused("empty.csv", "# nothing\n", ": empty: no header");
  refused("header-only.csv", H, ": no rows after the header");
  /* one row too many */
  static char big[8192];
  size_t k = (size_t)snprintf(big, sizeof big, "%s", H);
  for (int i = 0; i <= PLANT_MAX_WATER_POINTS; i++)
    k += (size_t)snprintf(big + k, sizeof big - k, "%d,10,35\n", i);
  refused("many.csv", big, ":130: more than 128 rows");
  /* not a regular file, and a file that is not there */
  plant_env_t env;
  char err[512];
  assert_int_equal(bench_water_load(g_dir, &env, err, sizeof err), -1);
  assert_non_null(strstr(err, "not a regular file"));
  assert_int_equal(bench_water_load("/nonexistent/w.csv", &env, err, sizeof err), -1);
  assert_non_null(strstr(err, "/nonexistent/w.csv: cannot open"));
}

/* A CTD cast (in-situ temperature, practical salinity, a position), a
 * column of in-situ temperature and Absolute Salinity, the old columns. */
static void test_load_kinds(void **state) {
  (void)state;
  plant_env_t env;
  plant_env_default(&env, 1025.0);
  char err[512];
  const char *cast = file_with("cast.csv", "# a cast off Marseille\n"
                                           "#   position: 43.0 5.0\n"
                                           "depth_m,in_situ_temperature_degC,practical_salinity\n"
                                           "0,20.0,38.0\n100,14.0,38.3\n500,13.2,38.5\n");
  assert_int_equal(bench_water_load(cast, &env, err, sizeof err), 0);
  assert_int_equal(env.n_water, 3);
  /* gsw.CT_from_t(gsw.SR_from_SP(SP), t, p), p the UNESCO 1983 pressure of
   * the depth at 43 N (100.8244 and 504.6136 dbar; gsw.p_from_z gives the
   * same within 3e-4 dbar) */
  const double sr[3] = {38.17918628571429, 38.48060091428571, 38.681544};
  const double ct[3] = {19.898039982221984, 13.89501116890733, 13.035783318144352};
  for (int i = 0; i < 3; i++) {
    assert_abs(env.water[i].sa, sr[i], 1e-12, "SR from SP");
    assert_abs(env.water[i].ct, ct[i], 1e-9, "CT from the cast's in-situ temperature");
  }
  /* in-situ temperature with Absolute Salinity, no position: at the
   * pressure of the column's own weight; the plant gives the file's
   * temperature back at its depths */
  const char *lake =
      file_with("lake.csv", "depth_m,absolute_salinity_g_kg,in_situ_temperature_degC\n"
                            "0,0.2,22.0\n20,0.2,13.5\n300,0.21,5.5\n");
  assert_int_equal(bench_water_load(lake, &env, err, sizeof err), 0);
  /* gsw.CT_from_t(0.2, 22, 0) */
  assert_abs(env.water[0].ct, 23.133807837679726, 1e-9, "CT at the surface");
  static plant_model_t m;
  assert_int_equal(plant_init(&m, &P, &env, PLANT_OPT_NO_SURFACE), PLANT_OK);
  const double z[3] = {0.0, 20.0, 300.0}, t[3] = {22.0, 13.5, 5.5};
  for (int i = 0; i < 3; i++) {
    plant_water_t w;
    plant_water_at(&m, z[i], &w);
    assert_abs(plant_sw_t_from_ct(w.sa, w.ct, w.p * 1e-4), t[i], 1e-6, "in-situ at its depth");
  }
  /* the old columns: Conservative Temperature and Absolute Salinity, as given */
  const char *old =
      file_with("old.csv", "depth_m,conservative_temperature_degC,absolute_salinity_g_kg\n"
                           "0,22.0,0.2\n300,5.5,0.21\n");
  assert_int_equal(bench_water_load(old, &env, err, sizeof err), 0);
  assert_abs(env.water[0].ct, 22.0, 0.0, "CT as given");
  assert_abs(env.water[1].sa, 0.21, 0.0, "SA as given");
  /* a cast without its position; a position that is not one */
  const char *H = "depth_m,in_situ_temperature_degC,practical_salinity\n0,20,38\n";
  char text[512];
  refused("noposition.csv", H,
          ":1: in-situ temperature with practical salinity (a CTD cast) needs its position: a line "
          "'# position: LAT LON'");
  static const struct {
    const char *name, *position, *want;
  } bad[] = {
      {"north.csv", "# position: north 5\n", ":1:13: position: latitude 'north' is not a number"},
      {"half.csv", "# position: 43\n", ":1:15: position: longitude '' is not a number"},
      {"unit.csv", "# position: 43 5 m\n", ":1:18: text after the position"},
      {"pole.csv", "# position: 95 5\n", ":1:1: position 95 5: latitude in [-90, 90]"},
      {"again.csv", "# position: 43 5\n# position: 43 5\n", ":2:1: a second position line"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    snprintf(text, sizeof text, "%s%s", bad[i].position, H);
    refused(bad[i].name, text, bad[i].want);
  }
  refused("late.csv",
          "depth_m,conservative_temperature_degC,practical_salinity\n0,20,38\n# position: 43 5\n",
          ":3:1: the position line belongs before the header");
  /* in-situ temperatures are checked as given and as converted */
  refused("hot-insitu.csv", "depth_m,in_situ_temperature_degC,absolute_salinity_g_kg\n0,41,35\n",
          ":2:1: in-situ temperature 41 degC: outside TEOS-10's range");
  refused("hot-ct.csv", "depth_m,in_situ_temperature_degC,absolute_salinity_g_kg\n0,39.5,0\n",
          ":2:1: conservative temperature 41.");
}

static void column_env(plant_env_t *env, const char *file) {
  char err[512];
  plant_env_default(env, 1025.0);
  assert_int_equal(bench_water_load(file, env, err, sizeof err), 0);
}

static void test_plant_refuses_bad_columns(void **state) {
  (void)state;
  static plant_model_t m;
  plant_env_t env;
  plant_env_default(&env, 1025.0);
  env.n_water = 2;
  env.water[0] = (plant_water_point_t){0.0, 10.0, 35.0};
  env.water[1] = (plant_water_point_t){0.0, 9.0, 35.0}; /* not deeper */
  assert_int_equal(plant_init(&m, &P, &env, 0), PLANT_EINVAL);
  env.water[1] = (plant_water_point_t){10.0, 9.0, 60.0}; /* salinity */
  assert_int_equal(plant_init(&m, &P, &env, 0), PLANT_EINVAL);
  env.water[1] = (plant_water_point_t){10.0, 9.0, 35.0};
  env.n_water = PLANT_MAX_WATER_POINTS + 1;
  assert_int_equal(plant_init(&m, &P, &env, 0), PLANT_EINVAL);
  env.n_water = 2;
  env.density = 0.0; /* a column does not need a density: its own is used */
  assert_int_equal(plant_init(&m, &P, &env, 0), PLANT_OK);
  assert_abs(m.env.density, plant_sw_rho(35.0, 10.0, 0.0), 1e-9, "surface density");
  /* a hull more compressible than four times sea water is refused */
  plant_params_t p = P;
  p.hull_compressibility = 5e-9;
  assert_int_equal(plant_init(&m, &p, &env, 0), PLANT_EINVAL);
}

/* Net buoyancy, kg up, of a level vehicle at rest at depth. */
static double net_up(const plant_model_t *m, double depth) {
  plant_state_t s;
  plant_state_init(m, &s, depth, 0.0, 0.0, 0.0, 0.0, 0.0);
  plant_outputs_t o;
  plant_outputs(m, &s, &o);
  return -o.forces.hydrostatic[2] / m->env.gravity;
}

static void test_column_in_the_plant(void **state) {
  (void)state;
  static plant_model_t u, c;
  plant_env_t env;
  plant_env_default(&env, 1025.0);
  assert_int_equal(plant_init(&u, &P, &env, PLANT_OPT_NO_SURFACE), PLANT_OK);
  column_env(&env, OCEAN "thermocline-summer.csv");
  assert_int_equal(plant_init(&c, &P, &env, PLANT_OPT_NO_SURFACE), PLANT_OK);
  /* uniform water: one buoyancy at every depth; the column: more with depth */
  assert_abs(net_up(&u, 10.0), net_up(&u, 200.0), 1e-12, "uniform water");
  plant_water_t w10, w200;
  plant_water_at(&c, 10.0, &w10);
  plant_water_at(&c, 200.0, &w200);
  double V = c.V_fix;
  assert_abs(net_up(&c, 200.0) - net_up(&c, 10.0), (w200.rho - w10.rho) * V, 1e-9,
             "buoyancy follows the local density");
  /* the depth sensor reads the column's pressure and temperature */
  plant_sensor_params_t sp;
  char err[512];
  plant_params_t p2;
  assert_int_equal(bench_vehicle_load_ex(HUG_FILE, &p2, &sp, NULL, err, sizeof err), 0);
  sp.depth_noise = sp.depth_quantum = sp.temp_noise = 0.0;
  plant_sensors_t st;
  plant_sensors_init(&st, &sp, 1);
  plant_state_t s;
  plant_state_init(&c, &s, 200.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  plant_outputs_t o;
  plant_outputs(&c, &s, &o);
  plant_depth_sample_t d;
  plant_sample_depth(&st, &sp, &c, &o, &d);
  assert_abs(d.pressure - PLANT_ATMOSPHERE, w200.p, 1e-6, "sensor pressure");
  /* in-situ: gsw.t_from_CT(35.78, 11.5, 201.4535838975), 0.049 K above CT */
  assert_abs(d.temperature, 11.549145669131338, 1e-9, "sensor temperature");
  assert_abs(d.temperature, plant_sw_t_from_ct(w200.sa, w200.ct, w200.p * 1e-4), 1e-12,
             "sensor temperature: t from CT");
  /* in the lake, whose file gives in-situ temperatures, the sensor reads
   * them at the file's depths (CT is 1.13 K warmer at the surface) */
  static plant_model_t lake;
  column_env(&env, OCEAN "lake-summer.csv");
  assert_int_equal(plant_init(&lake, &P, &env, PLANT_OPT_NO_SURFACE), PLANT_OK);
  const double z[4] = {0.0, 20.0, 50.0, 200.0}, t[4] = {22.0, 13.5, 6.6, 5.6};
  for (int i = 0; i < 4; i++) {
    plant_state_init(&lake, &s, z[i], 0.0, 0.0, 0.0, 0.0, 0.0);
    plant_outputs(&lake, &s, &o);
    plant_sample_depth(&st, &sp, &lake, &o, &d);
    assert_abs(d.temperature, t[i], 1e-6, "the lake's in-situ temperature");
  }
  /* beyond the table the last metre's gradient goes on */
  plant_water_t w999, w1000, w1100;
  plant_water_at(&c, 999.0, &w999);
  plant_water_at(&c, 1000.0, &w1000);
  plant_water_at(&c, 1100.0, &w1100);
  assert_abs(w1100.p, w1000.p + 100.0 * (w1000.p - w999.p), 1e-6, "pressure below the table");
  assert_abs(w1100.ct, w1000.ct, 1e-12, "temperature below the table");
}

static void test_hull_compression(void **state) {
  (void)state;
  static plant_model_t r, e;
  plant_env_t env;
  plant_env_default(&env, 1025.0);
  assert_int_equal(plant_init(&r, &P, &env, PLANT_OPT_NO_SURFACE), PLANT_OK);
  plant_params_t p = P;
  p.hull_compressibility = 3e-10;
  assert_int_equal(plant_init(&e, &p, &env, PLANT_OPT_NO_SURFACE), PLANT_OK);
  double pa = 1025.0 * env.gravity * 200.0;
  double lost = 1025.0 * r.V_fix * 3e-10 * pa; /* kg */
  assert_abs(net_up(&r, 200.0) - net_up(&e, 200.0), lost, 1e-9, "compression at 200 m");
  assert_true(lost > 0.025 && lost < 0.035); /* about 30 g */
}

static void test_out_of_the_water(void **state) {
  (void)state;
  static plant_model_t m;
  plant_env_t env;
  plant_env_default(&env, 1025.0);
  assert_int_equal(plant_init(&m, &P, &env, 0), PLANT_OK);
  plant_state_t s;
  plant_state_init(&m, &s, -3.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  s.nu[0] = 1.0;
  s.nu[2] = 0.3;
  s.rpm = 1500.0;
  plant_outputs_t o;
  plant_outputs(&m, &s, &o);
  assert_abs(o.submerged, 0.0, 0.0, "submerged");
  for (int i = 0; i < 6; i++) {
    assert_abs(o.forces.hydrodynamic[i], 0.0, 0.0, "no water force in the air");
    assert_abs(o.forces.thruster[i], 0.0, 0.0, "no thrust in the air");
  }
  /* half in the water: the water's forces scale with the submerged part */
  static plant_model_t deep;
  assert_int_equal(plant_init(&deep, &P, &env, PLANT_OPT_NO_SURFACE), PLANT_OK);
  plant_state_init(&m, &s, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  s.nu[0] = 1.0;
  s.nu[2] = 0.3;
  s.rpm = 1500.0;
  plant_outputs_t half, full;
  plant_outputs(&m, &s, &half);
  plant_outputs(&deep, &s, &full);
  assert_true(half.submerged > 0.3 && half.submerged < 0.7);
  for (int i = 0; i < 6; i++) {
    assert_abs(half.forces.hydrodynamic[i], half.submerged * full.forces.hydrodynamic[i], 1e-9,
               "drag at the surface");
    assert_abs(half.forces.thruster[i], half.submerged * full.forces.thruster[i], 1e-9,
               "thrust at the surface");
  }
}

static void test_seabed_at_the_nose(void **state) {
  (void)state;
  static plant_model_t m;
  plant_env_t env;
  plant_env_default(&env, P.trim_density);
  env.seabed = 30.0;
  assert_int_equal(plant_init(&m, &P, &env, 0), PLANT_OK);
  /* nose down 30 deg, the origin above the seabed by 0.6 of the nose's
   * drop: the nose tip is in it, the body's bottom is not (the contact at
   * the origin alone felt nothing) */
  double z0 = 30.0 - 0.6 * m.hull.x_cb * sin(30.0 * DEG);
  assert_true(z0 + m.r_max * cos(30.0 * DEG) < 30.0);
  plant_state_t s;
  plant_state_init(&m, &s, z0, 0.0, -30.0 * DEG, 0.0, 0.0, 0.0);
  plant_outputs_t o;
  plant_outputs(&m, &s, &o);
  assert_true(o.forces.contact[2] < 0.0); /* pushed up (body z is down, almost) */
  assert_true(o.forces.contact[4] > 0.0); /* the moment raises the nose */
  /* a heavy vehicle sinks onto the seabed and comes to rest with its nose,
   * its tail and its bottom out of it by no more than a few centimetres */
  plant_state_init(&m, &s, 28.0, 0.0, 0.0, 0.0, P.ballast_min, 0.0);
  plant_cmd_t cmd = {.ballast = P.ballast_min};
  for (int i = 0; i < 12000; i++)
    assert_int_equal(plant_step(&m, &s, &cmd, 0.01), PLANT_OK);
  plant_outputs(&m, &s, &o);
  double nose = o.depth - m.hull.x_cb * sin(o.pitch);
  double tail = o.depth + (m.hull.length - m.hull.x_cb) * sin(o.pitch);
  double bottom = o.depth + m.r_max * cos(o.pitch) * cos(o.roll);
  assert_true(nose < 30.05 && tail < 30.05 && bottom < 30.05);
  assert_true(fabs(o.vel_ned[2]) < 1e-3);
}

static void test_pump_stalls(void **state) {
  (void)state;
  static plant_model_t m;
  plant_env_t env;
  plant_env_default(&env, 1025.0);
  assert_int_equal(plant_init(&m, &P, &env, PLANT_OPT_NO_SURFACE), PLANT_OK);
  assert_true(P.ballast_stall_pressure > 0.0);
  double stall_depth = P.ballast_stall_pressure / (1025.0 * env.gravity);
  plant_state_t s;
  plant_cmd_t cmd = {.ballast = P.ballast_max};
  /* beyond the stall pressure pumping out does nothing */
  plant_state_init(&m, &s, stall_depth + 20.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  for (int i = 0; i < 100; i++)
    assert_int_equal(plant_step(&m, &s, &cmd, 0.1), PLANT_OK);
  assert_abs(s.ballast, 0.0, 0.0, "no outflow beyond the stall");
  /* half way to it: half the surface rate */
  plant_state_init(&m, &s, 0.5 * stall_depth, 0.0, 0.0, 0.0, 0.0, 0.0);
  assert_int_equal(plant_step(&m, &s, &cmd, 0.1), PLANT_OK);
  assert_abs(s.ballast, 0.5 * P.ballast_rate * 0.1, 0.02 * P.ballast_rate * 0.1, "half rate");
  /* letting oil back in is not slowed */
  plant_state_init(&m, &s, stall_depth + 20.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  cmd.ballast = P.ballast_min;
  assert_int_equal(plant_step(&m, &s, &cmd, 0.1), PLANT_OK);
  assert_abs(s.ballast, -P.ballast_rate * 0.1, 1e-12, "inflow at depth");
}

static void test_let_go_in_a_current(void **state) {
  (void)state;
  static plant_model_t m;
  plant_env_t env;
  plant_env_default(&env, 1025.0);
  env.n_current = 1;
  env.current[0] = (plant_current_point_t){0.0, 0.0, 1.0}; /* 1 m/s to the east */
  assert_int_equal(plant_init(&m, &P, &env, 0), PLANT_OK);
  plant_state_t s;
  plant_state_init(&m, &s, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  plant_state_with_water(&m, &s);
  plant_outputs_t o;
  plant_outputs(&m, &s, &o);
  assert_abs(o.vel_ned[1], 1.0, 1e-12, "drifts east with the water");
  assert_abs(o.speed, 0.0, 1e-12, "at rest in the water");
  /* let go with the water it does not roll; held over the ground, the
   * current hits it broadside at once */
  plant_cmd_t cmd = {0};
  plant_state_t held;
  plant_state_init(&m, &held, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  double roll_with = 0.0, roll_held = 0.0;
  for (int i = 0; i < 500; i++) {
    assert_int_equal(plant_step(&m, &s, &cmd, 0.01), PLANT_OK);
    assert_int_equal(plant_step(&m, &held, &cmd, 0.01), PLANT_OK);
    plant_outputs(&m, &s, &o);
    if (fabs(o.roll) > roll_with) roll_with = fabs(o.roll);
    plant_outputs(&m, &held, &o);
    if (fabs(o.roll) > roll_held) roll_held = fabs(o.roll);
  }
  assert_true(roll_with < 0.5 * DEG);
  assert_true(roll_held > 5.0 * DEG);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_load_shipped),        cmocka_unit_test(test_load_errors),
      cmocka_unit_test(test_load_kinds),          cmocka_unit_test(test_plant_refuses_bad_columns),
      cmocka_unit_test(test_column_in_the_plant), cmocka_unit_test(test_hull_compression),
      cmocka_unit_test(test_out_of_the_water),    cmocka_unit_test(test_seabed_at_the_nose),
      cmocka_unit_test(test_pump_stalls),         cmocka_unit_test(test_let_go_in_a_current),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
