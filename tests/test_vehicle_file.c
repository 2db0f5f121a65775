/*
 * test_vehicle_file.c - vehicle file loader (bench_vehicle_*) and the unit
 * table (bench_unit_*): the files the loader reads and what they load to,
 * the units, the API's edges.  The files it refuses are tested in
 * test_vehicle_file_bad.c (the same executable; test_vehicle_file.h).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hug/bench_unit.h"
#include "hug/bench_vehicle.h"
#include "test_vehicle_file.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static void close_to(double got, double want, double rtol) {
  double tol = rtol * fabs(want) + 1e-15;
  if (!(fabs(got - want) <= tol)) fail_msg("got %.17g, want %.17g (rtol %g)", got, want, rtol);
}

void expect_failure(const char *path, int code, unsigned line, const char *field) {
  plant_params_t p, p0;
  plant_sensor_params_t sp, sp0;
  bench_vehicle_info_t info, info0;
  char err[1024], err_ex[1024], want[1200];
  int rc;
  memset(&p, 0xA5, sizeof p);
  memset(&sp, 0x3C, sizeof sp);
  memset(&info, 0x5A, sizeof info);
  memcpy(&p0, &p, sizeof p);
  memcpy(&sp0, &sp, sizeof sp);
  memcpy(&info0, &info, sizeof info);
  rc = bench_vehicle_load_ex(path, &p, &sp, &info, err_ex, sizeof err_ex);
  assert_int_equal(rc, code);
  assert_memory_equal(&p, &p0, sizeof p);
  assert_memory_equal(&sp, &sp0, sizeof sp);
  assert_memory_equal(&info, &info0, sizeof info);
  rc = bench_vehicle_load(path, &p, &info, err, sizeof err);
  print_message("    %s\n", err);
  assert_int_equal(rc, code);
  assert_string_equal(err, err_ex);
  assert_memory_equal(&p, &p0, sizeof p);
  assert_memory_equal(&info, &info0, sizeof info);
  assert_null(strchr(err, '\n'));
  if (line > 0)
    snprintf(want, sizeof want, "%s:%u:", path, line);
  else
    snprintf(want, sizeof want, "%s: ", path);
  if (strncmp(err, want, strlen(want)) != 0) fail_msg("message does not start with '%s'", want);
  if (field != NULL) {
    snprintf(want, sizeof want, "'%s'", field);
    if (strstr(err, want) == NULL) fail_msg("message does not name field %s", want);
  }
}

unsigned char *slurp(const char *path, size_t *n) {
  FILE *f = fopen(path, "rb");
  unsigned char *buf;
  long len;
  assert_non_null(f);
  assert_int_equal(fseek(f, 0, SEEK_END), 0);
  len = ftell(f);
  assert_true(len >= 0);
  rewind(f);
  buf = malloc((size_t)len + 1);
  assert_non_null(buf);
  assert_int_equal(fread(buf, 1, (size_t)len, f), (size_t)len);
  fclose(f);
  buf[len] = '\0';
  *n = (size_t)len;
  return buf;
}

/* ---- the Graver Slocum fixture ---------------------------------------- */

static void test_slocum_graver(void **state) {
  const char *path = FIXTURES "slocum-graver.yaml";
  plant_params_t p;
  bench_vehicle_info_t info;
  char err[512];
  double qS, c;
  size_t n;
  unsigned char *bytes;
  (void)state;

  assert_int_equal(bench_vehicle_load(path, &p, &info, err, sizeof err), BENCH_VEHICLE_OK);
  assert_string_equal(err, "");
  assert_string_equal(info.name, "slocum-graver");
  assert_non_null(strstr(info.title, "Graver"));
  assert_string_equal(info.path, path);
  bytes = slurp(path, &n);
  assert_true(info.hash == bench_vehicle_fnv1a64(bytes, n));
  free(bytes);

  close_to(p.trim_density, 1025.0, 1e-12);
  /* hull envelope: 213 mm -> m, 20 deg -> rad */
  close_to(p.hull.a, 0.3, 1e-12);
  close_to(p.hull.b, 0.9, 1e-12);
  close_to(p.hull.c, 0.3, 1e-12);
  close_to(p.hull.d, 0.213, 1e-12);
  close_to(p.hull.theta, 20.0 * DEG, 1e-12);
  close_to(p.displaced_volume, 50.0 / 1025.0, 1e-6);
  /* masses: 40 + 9 + 1 kg */
  close_to(p.fixed.mass, 40.0, 1e-12);
  close_to(p.moving.mass, 9.0, 1e-12);
  close_to(p.ballast_water_mass0, 1.0, 1e-12);
  close_to(p.fixed.mass + p.moving.mass + p.ballast_water_mass0, 50.0, 1e-12);
  close_to(p.moving.r[2], 0.05, 1e-12);
  close_to(p.fixed.inertia[1], 6.0, 1e-12);
  close_to(p.shifter_min, -0.1, 1e-12);
  close_to(p.shifter_max, 0.1, 1e-12);
  close_to(p.shifter_rate, 0.01, 1e-12);
  /* ballast: L -> m^3, cc/s -> m^3/s; +-0.5 kg of water at 1025 */
  assert_int_equal(p.ballast_kind, PLANT_BALLAST_WATER);
  close_to(p.ballast_min, -0.488e-3, 1e-12);
  close_to(p.ballast_max, 0.488e-3, 1e-12);
  close_to(p.ballast_max * 1025.0, 0.5, 1e-3);
  close_to(p.ballast_rate, 10e-6, 1e-12);
  /* added mass */
  assert_int_equal(p.added_mass_method, PLANT_ADDED_MASS_EXPLICIT);
  {
    const double want[6] = {5, 60, 70, 4, 12, 11};
    for (int i = 0; i < 6; i++)
      close_to(p.added_mass[i], want[i], 1e-12);
  }
  /* Graver's lumped polar carries all lift and drag */
  assert_true(p.cd_axial == 0.0 && p.cd_crossflow == 0.0 && p.c_body_lift == 0.0);
  close_to(p.d_lin[3], 50.0, 1e-12);
  close_to(p.d_lin[4], 50.0, 1e-12);
  close_to(p.d_lin[5], 50.0, 1e-12);
  assert_true(p.d_lin[0] == 0.0 && p.d_quad[4] == 0.0);
  /* dimensional polar -> coefficients on S = 0.1 m^2, c = S / span = 0.1 m */
  close_to(p.wing_area, 0.1, 1e-12);
  close_to(p.wing_span, 1.0, 1e-12);
  qS = 0.5 * 1025.0 * p.wing_area;
  c = p.wing_area / p.wing_span;
  close_to(p.wing_cl1, 132.5 / qS, 1e-12);
  close_to(p.wing_cl1, 2.5853658536585367, 1e-12);
  close_to(p.wing_cd0, 2.15 / qS, 1e-12);
  close_to(p.wing_cd2, 25.0 / qS, 1e-12);
  close_to(p.wing_cm1, -100.0 / (qS * c), 1e-12);
  close_to(p.wing_cm1, -19.512195121951219, 1e-12);
  assert_true(p.wing_cm0 == 0.0 && p.wing_cl2 == 0.0);
  close_to(p.wing_stall, 20.0 * DEG, 1e-12);
  /* no rudder, no thruster: zero = not fitted; defaults kept */
  assert_true(p.rudder_area == 0.0 && p.thruster_kt == 0.0 && p.thruster_max == 0.0);
  close_to(p.rudder_stall, 25.0 * DEG, 1e-12);
}

/* ---- a complete vehicle, many units ------------------------------------ */

static void test_complete_units(void **state) {
  plant_params_t p;
  char err[512];
  (void)state;
  assert_int_equal(bench_vehicle_load(DATA "complete.yaml", &p, NULL, err, sizeof err),
                   BENCH_VEHICLE_OK);
  close_to(p.trim_density, 1025.0, 1e-12);      /* g/cm^3 */
  close_to(p.contact_stiffness, 5000.0, 1e-12); /* kN/m */
  close_to(p.contact_friction, 0.4, 1e-12);
  close_to(p.hull.a, 0.3, 1e-12);            /* cm */
  close_to(p.hull.d, 0.22, 1e-12);           /* mm */
  close_to(p.hull.theta, 25.0 * DEG, 1e-12); /* deg */
  close_to(p.hull.c_offset, 0.05, 1e-12);
  assert_true(p.displaced_volume == 0.0);    /* absent: from the envelope */
  close_to(p.fixed.r[2], 0.01, 1e-12);       /* mm vector */
  close_to(p.fixed.inertia[0], 0.03, 1e-12); /* kg cm^2 */
  close_to(p.fixed.inertia[2], 0.8, 1e-12);
  close_to(p.moving.inertia[1], 0.05, 1e-12); /* "kg*m^2" */
  close_to(p.shifter_min, -0.03, 1e-12);
  close_to(p.shifter_rate, 0.002, 1e-12); /* mm/s */
  assert_int_equal(p.ballast_kind, PLANT_BALLAST_BLADDER);
  close_to(p.ballast_min, -450e-6, 1e-12); /* cc */
  close_to(p.ballast_rate, 6e-6, 1e-12);   /* cc/s */
  assert_int_equal(p.added_mass_method, PLANT_ADDED_MASS_STRIP);
  close_to(p.cd_axial, 0.28, 1e-12);
  close_to(p.d_quad[5], 3.0, 1e-12);
  close_to(p.wing_area, 0.12, 1e-12); /* cm^2 */
  close_to(p.wing_sweep, 25.0 * DEG, 1e-12);
  assert_true(p.wing_cl1 == 0.0);                    /* absent: Helmbold */
  close_to(p.wing_cl2, 0.0002 / (DEG * DEG), 1e-12); /* 1/deg^2 */
  close_to(p.wing_cm1, -0.01 / DEG, 1e-12);          /* 1/deg */
  close_to(p.wing_stall, 20.0 * DEG, 1e-12);         /* default kept */
  close_to(p.rudder_max, 30.0 * DEG, 1e-12);
  close_to(p.rudder_rate, 20.0 * DEG, 1e-12); /* deg/s */
  close_to(p.rudder_stall, 25.0 * DEG, 1e-12);
  close_to(p.thruster_kt, 2e-6, 1e-12);
  close_to(p.thruster_tau, 0.2, 1e-12); /* ms */
  close_to(p.thruster_max, 1500.0, 1e-12);
  close_to(p.thruster_r[0], -0.9, 1e-12);
  assert_true(p.thruster_diameter == 0.0); /* no curve: T = kt n|n| */
}

static void test_hug200_if_present(void **state) {
  const char *path = FIXTURES "hug200.yaml";
  plant_params_t p;
  bench_vehicle_info_t info;
  char err[1024];
  int rc;
  (void)state;
  if (access(path, R_OK) != 0) {
    skip();
    return;
  }
  rc = bench_vehicle_load(path, &p, &info, err, sizeof err);
  if (rc != BENCH_VEHICLE_OK) fail_msg("%s", err);
  assert_string_equal(info.name, "hug200");
  /* the surfaces from their planforms: no polar given */
  assert_true(p.wing_cl1 == 0.0 && p.wing_cl2 == 0.0 && p.wing_cd2 == 0.0 && p.wing_cm1 == 0.0);
  assert_true(p.tail_area == 0.06 && p.tail_span == 0.46 && p.tail_cl1 == 0.0);
  assert_true(p.tail_r[0] == -0.85 && p.tail_cd0 == 0.01 && fabs(p.tail_stall - 15 * DEG) < 1e-15);
  assert_true(p.rudder_cd0 == 0.01 && p.rudder_sweep == 0.0);
  /* the thruster's open-water curve (B3-50, P/D 1.0), its diameter fitted */
  assert_true(p.thruster_diameter == 0.080653 && p.thruster_wake == 0.1);
  assert_true(p.thruster_kt_curve[0] == 0.4096 && p.thruster_kt_curve[2] == -0.08664);
  assert_true(p.thruster_kq_curve[0] == 0.059816 && p.thruster_kq_curve[1] == -0.034656);
}

/* Field by field (padding bytes are not values): fails naming the first
 * field that differs. */
static void same_sensor_params(const plant_sensor_params_t *a, const plant_sensor_params_t *b) {
#define F(m)                                                                                       \
  if (!(a->m == b->m)) fail_msg("field %s: %.17g, want %.17g", #m, (double)a->m, (double)b->m)
  F(imu_period);
  F(imu_att_noise);
  F(imu_gyro_noise);
  F(imu_gyro_bias_rw);
  F(imu_gyro_bias0);
  F(imu_accel_noise);
  F(imu_latency);
  F(depth_period);
  F(depth_noise);
  F(depth_quantum);
  F(depth_latitude);
  F(depth_unesco);
  F(temp_surface);
  F(temp_deep);
  F(thermocline);
  F(temp_noise);
  F(depth_latency);
  F(dvl_period);
  F(dvl_noise);
  F(dvl_min_alt);
  F(dvl_max_alt);
  F(dvl_alt_noise);
  F(dvl_latency);
  F(gps_period);
  F(gps_noise);
  F(gps_antenna[0]);
  F(gps_antenna[1]);
  F(gps_antenna[2]);
  F(origin_lat);
  F(origin_lon);
  F(gps_latency);
  F(battery_energy);
  F(battery_v_full);
  F(battery_v_empty);
  F(battery_resistance);
  F(hotel_power);
  F(pump_efficiency);
  F(pump_idle_power);
  F(shifter_power);
  F(rudder_power);
  F(thruster_k);
  F(thruster_idle);
#undef F
}

/* The HUG's sensors, battery and pump, in SI. */
static void test_hug200_sensors(void **state) {
  const char *path = FIXTURES "hug200.yaml";
  plant_params_t p, p_old;
  plant_sensor_params_t sp, def;
  bench_vehicle_info_t info, info_old;
  char err[1024];
  const double rho = 998.0237, g0 = 9.80665;
  int rc;
  (void)state;
  memset(&sp, 0x3C, sizeof sp);
  memset(&p, 0, sizeof p);
  memset(&p_old, 0, sizeof p_old);
  rc = bench_vehicle_load_ex(path, &p, &sp, &info, err, sizeof err);
  if (rc != BENCH_VEHICLE_OK) fail_msg("%s", err);
  assert_string_equal(err, "");
  /* the old entry point gives the same plant parameters and info */
  assert_int_equal(bench_vehicle_load(path, &p_old, &info_old, err, sizeof err), BENCH_VEHICLE_OK);
  assert_memory_equal(&p, &p_old, sizeof p);
  assert_string_equal(info.name, info_old.name);
  assert_string_equal(info.title, info_old.title);
  assert_string_equal(info.path, info_old.path);
  assert_true(info.hash == info_old.hash);

  /* buoyancy engine: 10 cc/s at the surface, stalling at 6 MPa */
  close_to(p.ballast_rate, 10e-6, 1e-12);
  close_to(p.ballast_stall_pressure, 6e6, 1e-12); /* MPa */
  {
    /* about 2/3 of the surface rate at 200 m of sea water */
    double k = 1.0 - 1025.0 * g0 * 200.0 / p.ballast_stall_pressure;
    assert_true(k > 0.64 && k < 0.69);
  }
  /* IMU: Hz -> period, deg -> rad, ms -> s */
  close_to(sp.imu_period, 0.01, 1e-12);
  close_to(sp.imu_att_noise, 0.1 * DEG, 1e-12);
  close_to(sp.imu_gyro_noise, 0.02 * DEG, 1e-12);
  close_to(sp.imu_gyro_bias_rw, 0.002 * DEG, 1e-12);
  close_to(sp.imu_gyro_bias0, 0.05 * DEG, 1e-12);
  close_to(sp.imu_accel_noise, 0.02, 1e-12);
  close_to(sp.imu_latency, 0.005, 1e-12);
  /* depth: m of water -> Pa with trim_density and g0, mbar -> Pa */
  close_to(sp.depth_period, 0.1, 1e-12);
  close_to(sp.depth_noise, 0.02 * rho * g0, 1e-12);
  close_to(sp.depth_noise, 195.7454, 1e-6);
  close_to(sp.depth_quantum, 100.0, 1e-12);
  close_to(sp.depth_latitude, 35.1 * DEG, 1e-12);
  assert_int_equal(sp.depth_unesco, 0); /* fresh water: by density */
  close_to(sp.temp_surface, 18.0, 1e-12);
  close_to(sp.temp_deep, 4.0, 1e-12);
  close_to(sp.thermocline, 100.0, 1e-12);
  close_to(sp.temp_noise, 0.01, 1e-12);
  close_to(sp.depth_latency, 0.01, 1e-12);
  /* DVL: 5 Hz, 0.5..80 m, 5 mm/s */
  close_to(sp.dvl_period, 0.2, 1e-12);
  close_to(sp.dvl_noise, 0.005, 1e-12);
  close_to(sp.dvl_min_alt, 0.5, 1e-12);
  close_to(sp.dvl_max_alt, 80.0, 1e-12);
  close_to(sp.dvl_alt_noise, 0.02, 1e-12);
  close_to(sp.dvl_latency, 0.05, 1e-12);
  /* GPS: 1 Hz */
  close_to(sp.gps_period, 1.0, 1e-12);
  close_to(sp.gps_noise, 2.0, 1e-12);
  close_to(sp.gps_antenna[0], -0.6, 1e-12);
  assert_true(sp.gps_antenna[1] == 0.0);
  close_to(sp.gps_antenna[2], -0.25, 1e-12);
  close_to(sp.origin_lat, 35.1 * DEG, 1e-12);
  close_to(sp.origin_lon, 129.0 * DEG, 1e-12);
  close_to(sp.gps_latency, 0.1, 1e-12);
  /* battery: kWh -> J, mohm -> ohm; 7S Li-ion */
  close_to(sp.battery_energy, 1.8 * 3.6e6, 1e-12);
  close_to(sp.battery_v_full, 29.4, 1e-12);
  close_to(sp.battery_v_empty, 21.0, 1e-12);
  close_to(sp.battery_resistance, 0.05, 1e-12);
  close_to(sp.hotel_power, 8.0, 1e-12);
  close_to(sp.pump_efficiency, 0.3, 1e-12);
  close_to(sp.pump_idle_power, 10.0, 1e-12);
  close_to(sp.shifter_power, 5.0, 1e-12);
  close_to(sp.rudder_power, 2.0, 1e-12);
  close_to(sp.thruster_k, 4.3e-9, 1e-12);
  close_to(sp.thruster_idle, 1.0, 1e-12);
  /* read from the file, not the defaults: some of them differ */
  plant_sensor_params_default(&def);
  assert_true(sp.depth_noise != def.depth_noise && sp.depth_quantum != def.depth_quantum);
  assert_true(sp.imu_latency != def.imu_latency && sp.hotel_power != def.hotel_power);
  assert_true(sp.thruster_k != def.thruster_k);
}

/* Sections the file does not give keep plant_sensor_params_default(), every
 * field of them. */
static void test_sensor_defaults(void **state) {
  plant_params_t p;
  plant_sensor_params_t sp, def;
  char err[1024];
  (void)state;
  plant_sensor_params_default(&def);
  /* no sensors, no battery: every byte is the default's */
  memset(&sp, 0x3C, sizeof sp);
  assert_int_equal(bench_vehicle_load_ex(DATA "complete.yaml", &p, &sp, NULL, err, sizeof err),
                   BENCH_VEHICLE_OK);
  same_sensor_params(&sp, &def);
  assert_true(p.ballast_stall_pressure == 0.0); /* absent: not depth-dependent */
  memset(&sp, 0x3C, sizeof sp);
  assert_int_equal(
      bench_vehicle_load_ex(FIXTURES "slocum-graver.yaml", &p, &sp, NULL, err, sizeof err),
      BENCH_VEHICLE_OK);
  same_sensor_params(&sp, &def);
  /* sp and info may be NULL */
  assert_int_equal(bench_vehicle_load_ex(DATA "sensors.yaml", &p, NULL, NULL, err, sizeof err),
                   BENCH_VEHICLE_OK);
  assert_string_equal(err, "");
}

void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(text, 1, strlen(text), f), strlen(text));
  assert_int_equal(fclose(f), 0);
}

/* One section given, the others default (edits of sensors.yaml). */
static void test_sensor_partial(void **state) {
  plant_params_t p;
  plant_sensor_params_t sp, def;
  char err[1024], dir[512], path[1024];
  const char *tmp = getenv("TMPDIR");
  size_t n;
  char *orig, *cut;
  (void)state;
  plant_sensor_params_default(&def);
  snprintf(dir, sizeof dir, "%s/hug-vehicle-XXXXXX", tmp != NULL && tmp[0] != '\0' ? tmp : "/tmp");
  assert_non_null(mkdtemp(dir));
  snprintf(path, sizeof path, "%s/dvl-only.yaml", dir);
  orig = (char *)slurp(DATA "sensors.yaml", &n);
  /* keep the vehicle, sensors: and its dvl: section only */
  {
    char *imu = strstr(orig, "  imu:\n"), *dvl = strstr(orig, "  dvl:\n");
    char *gps = strstr(orig, "  gps:\n");
    char *text = malloc(n + 1);
    assert_non_null(imu);
    assert_non_null(dvl);
    assert_non_null(gps);
    assert_non_null(text);
    snprintf(text, n + 1, "%.*s%.*s", (int)(imu - orig), orig, (int)(gps - dvl), dvl);
    write_file(path, text);
    free(text);
  }
  memset(&sp, 0x3C, sizeof sp);
  if (bench_vehicle_load_ex(path, &p, &sp, NULL, err, sizeof err) != BENCH_VEHICLE_OK)
    fail_msg("%s", err);
  close_to(sp.dvl_period, 0.5, 1e-12);
  close_to(sp.dvl_min_alt, 1.0, 1e-12);
  close_to(sp.dvl_max_alt, 30.0, 1e-12);
  {
    plant_sensor_params_t want = def;
    want.dvl_period = sp.dvl_period;
    want.dvl_noise = sp.dvl_noise;
    want.dvl_min_alt = sp.dvl_min_alt;
    want.dvl_max_alt = sp.dvl_max_alt;
    want.dvl_alt_noise = sp.dvl_alt_noise;
    want.dvl_latency = sp.dvl_latency;
    same_sensor_params(&sp, &want);
  }
  /* the battery alone (no sensors: at all) */
  cut = strstr(orig, "sensors:\n");
  assert_non_null(cut);
  {
    char *bat = strstr(orig, "battery:\n");
    char *text = malloc(n + 1);
    assert_non_null(bat);
    assert_non_null(text);
    snprintf(text, n + 1, "%.*s%s", (int)(cut - orig), orig, bat);
    write_file(path, text);
    free(text);
  }
  memset(&sp, 0x3C, sizeof sp);
  if (bench_vehicle_load_ex(path, &p, &sp, NULL, err, sizeof err) != BENCH_VEHICLE_OK)
    fail_msg("%s", err);
  close_to(sp.battery_energy, 3.6e6, 1e-12);
  close_to(sp.imu_period, def.imu_period, 0);
  close_to(sp.gps_period, def.gps_period, 0);
  {
    plant_sensor_params_t want = sp;
    want.battery_energy = def.battery_energy;
    want.battery_v_full = def.battery_v_full;
    want.battery_v_empty = def.battery_v_empty;
    want.battery_resistance = def.battery_resistance;
    want.hotel_power = def.hotel_power;
    want.pump_efficiency = def.pump_efficiency;
    want.pump_idle_power = def.pump_idle_power;
    want.shifter_power = def.shifter_power;
    want.rudder_power = def.rudder_power;
    want.thruster_k = def.thruster_k;
    want.thruster_idle = def.thruster_idle;
    same_sensor_params(&want, &def);
  }
  /* an empty sensors mapping is allowed: all defaults */
  {
    char *text = malloc(n + 32);
    assert_non_null(text);
    snprintf(text, n + 32, "%.*ssensors: {}\n", (int)(cut - orig), orig);
    write_file(path, text);
    free(text);
  }
  memset(&sp, 0x3C, sizeof sp);
  if (bench_vehicle_load_ex(path, &p, &sp, NULL, err, sizeof err) != BENCH_VEHICLE_OK)
    fail_msg("%s", err);
  same_sensor_params(&sp, &def);
  free(orig);
  assert_int_equal(unlink(path), 0);
  assert_int_equal(rmdir(dir), 0);
}

/* Every sensor and battery field, in other units than the HUG file's. */
static void test_sensor_units(void **state) {
  plant_params_t p;
  plant_sensor_params_t sp;
  char err[1024];
  (void)state;
  if (bench_vehicle_load_ex(DATA "sensors.yaml", &p, &sp, NULL, err, sizeof err) !=
      BENCH_VEHICLE_OK)
    fail_msg("%s", err);
  close_to(p.ballast_stall_pressure, 5e6, 1e-12);                   /* bar */
  close_to(sp.imu_period, 0.02, 1e-12);                             /* ms */
  close_to(sp.imu_att_noise, 0.002, 1e-12);                         /* rad */
  close_to(sp.imu_gyro_noise, 0.001, 1e-12);                        /* rad/s */
  close_to(sp.imu_gyro_bias_rw, 10.0 * DEG / 3600.0 / 60.0, 1e-12); /* deg/h/sqrt(h) */
  close_to(sp.imu_gyro_bias0, 0.1 * DEG, 1e-12);
  close_to(sp.imu_accel_noise, 0.05, 1e-12);
  close_to(sp.imu_latency, 0.004, 1e-12);
  close_to(sp.depth_period, 0.25, 1e-12);  /* 4 Hz */
  close_to(sp.depth_noise, 500.0, 1e-12);  /* kPa */
  close_to(sp.depth_quantum, 10.0, 1e-12); /* dbar */
  close_to(sp.depth_latitude, -0.5, 1e-12);
  assert_int_equal(sp.depth_unesco, 0);   /* conversion: density */
  close_to(sp.temp_surface, 25.0, 1e-12); /* °C */
  close_to(sp.temp_deep, 2.5, 1e-12);
  close_to(sp.thermocline, 50.0, 1e-12);
  close_to(sp.temp_noise, 0.05, 1e-12);
  close_to(sp.depth_latency, 0.02, 1e-12);
  close_to(sp.dvl_period, 0.5, 1e-12);
  close_to(sp.dvl_noise, 0.01, 1e-12); /* cm/s */
  close_to(sp.dvl_min_alt, 1.0, 1e-12);
  close_to(sp.dvl_max_alt, 30.0, 1e-12);
  close_to(sp.dvl_alt_noise, 0.05, 1e-12); /* mm */
  assert_true(sp.dvl_latency == 0.0);
  close_to(sp.gps_period, 5.0, 1e-12); /* 0.2 Hz */
  close_to(sp.gps_noise, 5.0, 1e-12);  /* cm */
  close_to(sp.gps_antenna[0], -0.5, 1e-12);
  close_to(sp.gps_antenna[2], -0.3, 1e-12);
  close_to(sp.origin_lat, -33.9 * DEG, 1e-12);
  close_to(sp.origin_lon, 151.2 * DEG, 1e-12);
  close_to(sp.gps_latency, 0.25, 1e-12);
  close_to(sp.battery_energy, 3.6e6, 1e-12); /* J */
  close_to(sp.battery_v_full, 16.8, 1e-12);  /* mV */
  close_to(sp.battery_v_empty, 12.0, 1e-12);
  close_to(sp.battery_resistance, 0.1, 1e-12); /* Ω */
  close_to(sp.hotel_power, 2.5, 1e-12);        /* mW */
  close_to(sp.pump_efficiency, 0.5, 1e-12);
  close_to(sp.pump_idle_power, 12.0, 1e-12); /* kW */
  close_to(sp.shifter_power, 4.0, 1e-12);
  close_to(sp.rudder_power, 1.5, 1e-12);
  close_to(sp.thruster_k, 2e-8, 1e-12);
  close_to(sp.thruster_idle, 0.5, 1e-12);
}

/* ---- unit table ------------------------------------------------------- */

static double to_si(bench_unit_dim_t dim, const char *unit, double v) {
  double si = 0.0;
  int rc = bench_unit_to_si(dim, unit, v, NULL, &si);
  if (rc != BENCH_UNIT_OK)
    fail_msg("'%s' for %s: %s", unit, bench_unit_dim_name(dim), bench_unit_strerror(rc));
  return si;
}

static void test_units_conversions(void **state) {
  (void)state;
  close_to(to_si(BENCH_DIM_ANGLE, "deg", 180.0), PI, 1e-15);
  close_to(to_si(BENCH_DIM_ANGLE, "rad", 0.5), 0.5, 0);
  close_to(to_si(BENCH_DIM_LENGTH, "mm", 213.0), 0.213, 1e-15);
  close_to(to_si(BENCH_DIM_LENGTH, "cm", 21.3), 0.213, 1e-15);
  close_to(to_si(BENCH_DIM_VOLUME, "cc", 450.0), 450e-6, 1e-15);
  close_to(to_si(BENCH_DIM_VOLUME, "cm^3", 450.0), 450e-6, 1e-15);
  close_to(to_si(BENCH_DIM_VOLUME, "L", 0.488), 0.488e-3, 1e-15);
  close_to(to_si(BENCH_DIM_VOLUME, "l", 1.0), 1e-3, 1e-15);
  close_to(to_si(BENCH_DIM_MASS, "kgf", 52.0), 52.0, 0);
  close_to(to_si(BENCH_DIM_MASS, "g", 500.0), 0.5, 1e-15);
  close_to(to_si(BENCH_DIM_DENSITY, "g/cm^3", 1.025), 1025.0, 1e-15);
  close_to(to_si(BENCH_DIM_AREA, "cm^2", 380.0), 0.038, 1e-15);
  close_to(to_si(BENCH_DIM_INERTIA, "kg mm^2", 1e6), 1.0, 1e-15);
  close_to(to_si(BENCH_DIM_SPEED, "mm/s", 10.0), 0.01, 1e-15);
  close_to(to_si(BENCH_DIM_ANGULAR_RATE, "deg/s", 90.0), PI / 2.0, 1e-15);
  close_to(to_si(BENCH_DIM_VOLUME_RATE, "cc/s", 5.0), 5e-6, 1e-15);
  close_to(to_si(BENCH_DIM_VOLUME_RATE, "L/min", 6.0), 1e-4, 1e-15);
  close_to(to_si(BENCH_DIM_TIME, "ms", 250.0), 0.25, 1e-15);
  close_to(to_si(BENCH_DIM_ROTATION_SPEED, "rpm", 1500.0), 1500.0, 0);
  close_to(to_si(BENCH_DIM_ROTATION_SPEED, "rev/s", 25.0), 1500.0, 1e-15);
  close_to(to_si(BENCH_DIM_ROTATION_SPEED, "rad/s", 2.0 * PI), 60.0, 1e-15);
  close_to(to_si(BENCH_DIM_THRUST_COEF, "N/rpm^2", 3e-6), 3e-6, 0);
  close_to(to_si(BENCH_DIM_TORQUE_COEF, "N m/rpm^2", 3e-8), 3e-8, 0);
  close_to(to_si(BENCH_DIM_PER_ANGLE, "1/deg", 0.1), 0.1 * 180.0 / PI, 1e-15);
  close_to(to_si(BENCH_DIM_PER_ANGLE2, "1/deg^2", 1.0), (180.0 / PI) * (180.0 / PI), 1e-15);
  close_to(to_si(BENCH_DIM_DIMENSIONLESS, "1", 0.28), 0.28, 0);
  close_to(to_si(BENCH_DIM_SI_VECTOR, "SI", 12.0), 12.0, 0);
  /* sensors and battery */
  close_to(to_si(BENCH_DIM_PERIOD, "Hz", 100.0), 0.01, 1e-15);
  close_to(to_si(BENCH_DIM_PERIOD, "Hz", 0.5), 2.0, 1e-15);
  close_to(to_si(BENCH_DIM_PERIOD, "ms", 200.0), 0.2, 1e-15);
  close_to(to_si(BENCH_DIM_ANGULAR_RATE_WALK, "deg/s/sqrt(s)", 1.0), DEG, 1e-15);
  close_to(to_si(BENCH_DIM_ANGULAR_RATE_WALK, "deg/h/sqrt(h)", 216000.0), DEG, 1e-15);
  close_to(to_si(BENCH_DIM_PRESSURE, "mbar", 1.0), 100.0, 1e-15);
  close_to(to_si(BENCH_DIM_PRESSURE, "dbar", 1.0), 1e4, 1e-15);
  close_to(to_si(BENCH_DIM_PRESSURE, "bar", 1.0), 1e5, 1e-15);
  close_to(to_si(BENCH_DIM_PRESSURE, "MPa", 6.0), 6e6, 1e-15);
  close_to(to_si(BENCH_DIM_ENERGY, "Wh", 1.0), 3600.0, 1e-15);
  close_to(to_si(BENCH_DIM_ENERGY, "kWh", 1.8), 6.48e6, 1e-15);
  close_to(to_si(BENCH_DIM_VOLTAGE, "mV", 29400.0), 29.4, 1e-15);
  close_to(to_si(BENCH_DIM_RESISTANCE, "mohm", 50.0), 0.05, 1e-15);
  close_to(to_si(BENCH_DIM_RESISTANCE, "m\xCE\xA9", 50.0), 0.05, 1e-15); /* mΩ */
  close_to(to_si(BENCH_DIM_RESISTANCE, "\xE2\x84\xA6", 2.0), 2.0, 0);    /* ohm sign */
  close_to(to_si(BENCH_DIM_TEMPERATURE, "\xC2\xB0\x43", 20.0), 20.0, 0); /* °C */
  close_to(to_si(BENCH_DIM_POWER, "kW", 0.01), 10.0, 1e-15);
  close_to(to_si(BENCH_DIM_ACCELERATION, "m/s^2", 0.1), 0.1, 0);
  close_to(to_si(BENCH_DIM_THRUSTER_POWER_COEF, "W/rpm^3", 1e-8), 1e-8, 0);
  {
    /* a head of water needs the density */
    const bench_unit_polar_ref_t ref = {1025.0, 0.0, 0.0};
    double si = 0.0, back = 0.0;
    assert_int_equal(bench_unit_to_si(BENCH_DIM_PRESSURE, "m of water", 2.0, &ref, &si),
                     BENCH_UNIT_OK);
    close_to(si, 2.0 * 1025.0 * 9.80665, 1e-15);
    assert_int_equal(bench_unit_from_si(BENCH_DIM_PRESSURE, "m  of water", si, &ref, &back),
                     BENCH_UNIT_OK);
    close_to(back, 2.0, 1e-15);
    assert_int_equal(bench_unit_to_si(BENCH_DIM_PRESSURE, "m of water", 2.0, NULL, &si),
                     BENCH_UNIT_EREF);
    assert_int_equal(bench_unit_find(BENCH_DIM_PRESSURE, "m of water")->ref, BENCH_UNIT_REF_HEAD);
    assert_int_equal(bench_unit_find(BENCH_DIM_PERIOD, "Hz")->ref, BENCH_UNIT_REF_RECIPROCAL);
    /* Hz back from a period */
    assert_int_equal(bench_unit_from_si(BENCH_DIM_PERIOD, "Hz", 0.2, NULL, &back), BENCH_UNIT_OK);
    close_to(back, 5.0, 1e-15);
  }
}

static void test_units_normalisation(void **state) {
  (void)state;
  close_to(to_si(BENCH_DIM_INERTIA, "kg m^2", 2.0), 2.0, 0);
  close_to(to_si(BENCH_DIM_INERTIA, "kg*m^2", 2.0), 2.0, 0);
  close_to(to_si(BENCH_DIM_INERTIA, "  kg   m^2 ", 2.0), 2.0, 0);
  close_to(to_si(BENCH_DIM_INERTIA, "kg\xC2\xB7m\xC2\xB2", 2.0), 2.0, 0); /* kg·m² */
  close_to(to_si(BENCH_DIM_VOLUME, "m\xC2\xB3", 2.0), 2.0, 0);            /* m³ */
  close_to(to_si(BENCH_DIM_ANGLE, "\xC2\xB0", 90.0), PI / 2.0, 1e-15);    /* ° */
  close_to(to_si(BENCH_DIM_ANGULAR_RATE, "\xC2\xB0/s", 90.0), PI / 2.0, 1e-15);
  /* case matters */
  assert_null(bench_unit_find(BENCH_DIM_LENGTH, "MM"));
  assert_null(bench_unit_find(BENCH_DIM_LENGTH, "M"));
}

static void test_units_rejected(void **state) {
  double si = 42.0;
  (void)state;
  /* unknown, and known but for another dimension */
  assert_int_equal(bench_unit_to_si(BENCH_DIM_ANGLE, "degrees", 1.0, NULL, &si),
                   BENCH_UNIT_EUNKNOWN);
  assert_int_equal(bench_unit_to_si(BENCH_DIM_LENGTH, "deg", 1.0, NULL, &si), BENCH_UNIT_EUNKNOWN);
  assert_int_equal(bench_unit_to_si(BENCH_DIM_ANGULAR_RATE, "deg", 1.0, NULL, &si),
                   BENCH_UNIT_EUNKNOWN);
  assert_int_equal(bench_unit_to_si(BENCH_DIM_FORCE_COEF, "1/rad", 1.0, NULL, &si),
                   BENCH_UNIT_EUNKNOWN);
  assert_int_equal(bench_unit_to_si(BENCH_DIM_PER_ANGLE, "N s^2/m^2/rad", 1.0, NULL, &si),
                   BENCH_UNIT_EUNKNOWN);
  assert_int_equal(bench_unit_to_si(BENCH_DIM_SI_VECTOR, "kg", 1.0, NULL, &si),
                   BENCH_UNIT_EUNKNOWN);
  assert_int_equal(bench_unit_to_si(BENCH_DIM_LENGTH, "", 1.0, NULL, &si), BENCH_UNIT_EUNKNOWN);
  assert_int_equal(bench_unit_to_si(BENCH_DIM_LENGTH, NULL, 1.0, NULL, &si), BENCH_UNIT_EINVAL);
  assert_int_equal(bench_unit_to_si(BENCH_DIM_COUNT, "m", 1.0, NULL, &si), BENCH_UNIT_EINVAL);
  assert_int_equal(bench_unit_to_si(BENCH_DIM_LENGTH, "m", 1.0, NULL, NULL), BENCH_UNIT_EINVAL);
  /* a rate is not a time, a frequency is a period only */
  assert_int_equal(bench_unit_to_si(BENCH_DIM_TIME, "Hz", 1.0, NULL, &si), BENCH_UNIT_EUNKNOWN);
  assert_int_equal(bench_unit_to_si(BENCH_DIM_PERIOD, "hz", 1.0, NULL, &si), BENCH_UNIT_EUNKNOWN);
  assert_int_equal(bench_unit_to_si(BENCH_DIM_LENGTH, "m of water", 1.0, NULL, &si),
                   BENCH_UNIT_EUNKNOWN);
  assert_int_equal(bench_unit_to_si(BENCH_DIM_TEMPERATURE, "K", 1.0, NULL, &si),
                   BENCH_UNIT_EUNKNOWN);
  close_to(si, 42.0, 0); /* unchanged on error */
}

static void test_units_polar(void **state) {
  const bench_unit_polar_ref_t ref = {1025.0, 0.1, 0.1};
  const bench_unit_polar_ref_t no_chord = {1025.0, 0.1, 0.0};
  double si = 0.0, back = 0.0, qS = 0.5 * 1025.0 * 0.1;
  (void)state;
  assert_int_equal(
      bench_unit_to_si(BENCH_DIM_FORCE_COEF_PER_ANGLE, "N s^2/m^2/rad", 132.5, &ref, &si),
      BENCH_UNIT_OK);
  close_to(si, 132.5 / qS, 1e-15);
  assert_int_equal(
      bench_unit_to_si(BENCH_DIM_FORCE_COEF_PER_ANGLE, "N s^2/m^2/deg", 1.0, &ref, &si),
      BENCH_UNIT_OK);
  close_to(si, (180.0 / PI) / qS, 1e-15);
  assert_int_equal(bench_unit_to_si(BENCH_DIM_FORCE_COEF, "N s^2/m^2", 2.15, &ref, &si),
                   BENCH_UNIT_OK);
  close_to(si, 2.15 / qS, 1e-15);
  assert_int_equal(
      bench_unit_to_si(BENCH_DIM_FORCE_COEF_PER_ANGLE2, "N s^2/m^2/rad^2", 25.0, &ref, &si),
      BENCH_UNIT_OK);
  close_to(si, 25.0 / qS, 1e-15);
  assert_int_equal(
      bench_unit_to_si(BENCH_DIM_MOMENT_COEF_PER_ANGLE, "N s^2/m/rad", -100.0, &ref, &si),
      BENCH_UNIT_OK);
  close_to(si, -100.0 / (qS * 0.1), 1e-15);
  assert_int_equal(bench_unit_to_si(BENCH_DIM_MOMENT_COEF, "N s^2/m", 1.0, &ref, &si),
                   BENCH_UNIT_OK);
  close_to(si, 1.0 / (qS * 0.1), 1e-15);
  /* plain coefficients need no reference */
  assert_int_equal(bench_unit_to_si(BENCH_DIM_FORCE_COEF_PER_ANGLE, "1/rad", 2.5, NULL, &si),
                   BENCH_UNIT_OK);
  close_to(si, 2.5, 0);
  /* dimensional ones do */
  assert_int_equal(bench_unit_to_si(BENCH_DIM_FORCE_COEF, "N s^2/m^2", 1.0, NULL, &si),
                   BENCH_UNIT_EREF);
  assert_int_equal(bench_unit_to_si(BENCH_DIM_MOMENT_COEF, "N s^2/m", 1.0, &no_chord, &si),
                   BENCH_UNIT_EREF);
  assert_int_equal(bench_unit_to_si(BENCH_DIM_FORCE_COEF, "N s^2/m^2", 1.0, &no_chord, &si),
                   BENCH_UNIT_OK);
  /* inverse */
  assert_int_equal(
      bench_unit_from_si(BENCH_DIM_MOMENT_COEF_PER_ANGLE, "N s^2/m/rad", -19.5, &ref, &back),
      BENCH_UNIT_OK);
  close_to(back, -19.5 * qS * 0.1, 1e-15);
}

/* Table consistency: every dimension accepts its SI spelling at scale 1,
 * every row round-trips, no spelling appears twice for one dimension. */
static void test_units_table(void **state) {
  const bench_unit_polar_ref_t ref = {1025.0, 0.2, 0.15};
  char buf[256];
  (void)state;
  for (int d = 0; d < BENCH_DIM_COUNT; d++) {
    const bench_unit_t *u =
        bench_unit_find((bench_unit_dim_t)d, bench_unit_si((bench_unit_dim_t)d));
    assert_string_not_equal(bench_unit_dim_name((bench_unit_dim_t)d), "?");
    assert_non_null(u);
    assert_true(u->scale == 1.0 && u->ref == BENCH_UNIT_REF_NONE);
    assert_true(bench_unit_accepted((bench_unit_dim_t)d, buf, sizeof buf) < sizeof buf);
    assert_non_null(strstr(buf, bench_unit_si((bench_unit_dim_t)d)));
  }
  assert_true(bench_unit_count() > 40);
  assert_null(bench_unit_at(bench_unit_count()));
  for (size_t i = 0; i < bench_unit_count(); i++) {
    const bench_unit_t *u = bench_unit_at(i);
    double si = 0.0, back = 0.0;
    assert_non_null(u);
    assert_true(u->scale > 0.0);
    assert_ptr_equal(bench_unit_find(u->dim, u->name), u); /* first and only row */
    assert_int_equal(bench_unit_to_si(u->dim, u->name, 3.5, &ref, &si), BENCH_UNIT_OK);
    assert_int_equal(bench_unit_from_si(u->dim, u->name, si, &ref, &back), BENCH_UNIT_OK);
    close_to(back, 3.5, 1e-14);
  }
  /* the list, and its truncation to whole names */
  assert_int_equal(bench_unit_accepted(BENCH_DIM_LENGTH, buf, sizeof buf), strlen("m, cm, mm, km"));
  assert_string_equal(buf, "m, cm, mm, km");
  assert_int_equal(bench_unit_accepted(BENCH_DIM_LENGTH, buf, 6), strlen("m, cm, mm, km"));
  assert_string_equal(buf, "m, cm");
  assert_int_equal(bench_unit_accepted(BENCH_DIM_LENGTH, NULL, 0), strlen("m, cm, mm, km"));
}

/* fixtures/vehicles/README.md lists the accepted units: keep it in step
 * with the table in units.c. */
static void test_readme_lists_the_table(void **state) {
  size_t n;
  char *readme = (char *)slurp(FIXTURES "README.md", &n);
  (void)state;
  for (int d = 0; d < BENCH_DIM_COUNT; d++) {
    char list[512], row[700];
    bench_unit_accepted((bench_unit_dim_t)d, list, sizeof list);
    snprintf(row, sizeof row, "| %s | %s | %s |\n", bench_unit_dim_name((bench_unit_dim_t)d),
             bench_unit_si((bench_unit_dim_t)d), list);
    if (strstr(readme, row) == NULL) {
      free(readme);
      fail_msg("README.md lacks the row: %s", row);
    }
  }
  free(readme);
}

/* ---- API edges --------------------------------------------------------- */

static void test_api_edges(void **state) {
  plant_params_t p;
  char err[16];
  (void)state;
  assert_int_equal(bench_vehicle_load(NULL, &p, NULL, NULL, 0), BENCH_VEHICLE_EINVAL);
  assert_int_equal(bench_vehicle_load(DATA "complete.yaml", NULL, NULL, NULL, 0),
                   BENCH_VEHICLE_EINVAL);
  assert_int_equal(bench_vehicle_load_ex(NULL, &p, NULL, NULL, NULL, 0), BENCH_VEHICLE_EINVAL);
  assert_int_equal(bench_vehicle_load_ex(DATA "sensors.yaml", NULL, NULL, NULL, NULL, 0),
                   BENCH_VEHICLE_EINVAL);
  /* no err buffer */
  assert_int_equal(bench_vehicle_load(DATA "negative-mass.yaml", &p, NULL, NULL, 0),
                   BENCH_VEHICLE_ERANGE);
  /* a short err buffer truncates */
  memset(err, 'x', sizeof err);
  assert_int_equal(bench_vehicle_load(DATA "negative-mass.yaml", &p, NULL, err, sizeof err),
                   BENCH_VEHICLE_ERANGE);
  assert_int_equal(strlen(err), sizeof err - 1);
  /* strerror */
  for (int c = BENCH_VEHICLE_ENOMEM; c <= BENCH_VEHICLE_OK; c++)
    assert_non_null(bench_vehicle_strerror(c));
  assert_string_not_equal(bench_vehicle_strerror(BENCH_VEHICLE_EUNIT),
                          bench_vehicle_strerror(BENCH_VEHICLE_ERANGE));
  assert_non_null(bench_vehicle_strerror(12345));
  /* FNV-1a 64 reference values */
  assert_true(bench_vehicle_fnv1a64("", 0) == 0xcbf29ce484222325ULL);
  assert_true(bench_vehicle_fnv1a64("a", 1) == 0xaf63dc4c8601ec8cULL);
  assert_true(bench_vehicle_fnv1a64("foobar", 6) == 0x85944171f73967e8ULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_slocum_graver),
      cmocka_unit_test(test_complete_units),
      cmocka_unit_test(test_hug200_if_present),
      cmocka_unit_test(test_tail_needs_span),
      cmocka_unit_test(test_hug200_sensors),
      cmocka_unit_test(test_sensor_defaults),
      cmocka_unit_test(test_sensor_partial),
      cmocka_unit_test(test_sensor_units),
      cmocka_unit_test(test_units_conversions),
      cmocka_unit_test(test_units_normalisation),
      cmocka_unit_test(test_units_rejected),
      cmocka_unit_test(test_units_polar),
      cmocka_unit_test(test_units_table),
      cmocka_unit_test(test_readme_lists_the_table),
      cmocka_unit_test(test_bad_files),
      cmocka_unit_test(test_messages_say_what),
      cmocka_unit_test(test_missing_file),
      cmocka_unit_test(test_key_cap),
      cmocka_unit_test(test_edits),
      cmocka_unit_test(test_sensor_edits),
      cmocka_unit_test(test_sensor_messages),
      cmocka_unit_test(test_api_edges),
      cmocka_unit_test(test_stall_range),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
