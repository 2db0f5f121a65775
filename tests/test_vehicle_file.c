/*
 * test_vehicle_file.c - vehicle file loader (bench_vehicle_*) and the unit
 * table (bench_unit_*).
 *
 * Bad inputs come two ways: small files under tests/data/vehicles/, and
 * one-line edits of tests/data/vehicles/complete.yaml written to a temporary
 * directory (the table in test_edits).  Each must fail with the right code,
 * a message "FILE:LINE:COL: ..." on the exact line, naming the field, and
 * leave *out and *info untouched.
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

#include "hug/bench_units.h"
#include "hug/bench_vehicle.h"

#ifndef HUG_SOURCE_DIR
#error "HUG_SOURCE_DIR must name the source root"
#endif
#define FIXTURES HUG_SOURCE_DIR "/fixtures/vehicles/"
#define DATA HUG_SOURCE_DIR "/tests/data/vehicles/"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static void close_to(double got, double want, double rtol) {
  double tol = rtol * fabs(want) + 1e-15;
  if (!(fabs(got - want) <= tol)) fail_msg("got %.17g, want %.17g (rtol %g)", got, want, rtol);
}

/* Loads a file that must fail; checks code, position, field, no change. */
static void expect_failure(const char *path, int code, unsigned line, const char *field) {
  plant_params_t p, p0;
  bench_vehicle_info_t info, info0;
  char err[1024], want[1200];
  int rc;
  memset(&p, 0xA5, sizeof p);
  memset(&info, 0x5A, sizeof info);
  memcpy(&p0, &p, sizeof p);
  memcpy(&info0, &info, sizeof info);
  rc = bench_vehicle_load(path, &p, &info, err, sizeof err);
  print_message("    %s\n", err);
  assert_int_equal(rc, code);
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

static unsigned char *slurp(const char *path, size_t *n) {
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
  close_to(p.hull.a, 0.3, 1e-12);               /* cm */
  close_to(p.hull.d, 0.22, 1e-12);              /* mm */
  close_to(p.hull.theta, 25.0 * DEG, 1e-12);    /* deg */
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
  assert_int_equal(bench_unit_accepted(BENCH_DIM_LENGTH, buf, sizeof buf), strlen("m, cm, mm"));
  assert_string_equal(buf, "m, cm, mm");
  assert_int_equal(bench_unit_accepted(BENCH_DIM_LENGTH, buf, 6), strlen("m, cm, mm"));
  assert_string_equal(buf, "m, cm");
  assert_int_equal(bench_unit_accepted(BENCH_DIM_LENGTH, NULL, 0), strlen("m, cm, mm"));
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

/* ---- bad input files --------------------------------------------------- */

static void test_bad_files(void **state) {
  static const struct {
    const char *file;
    int code;
    unsigned line;
    const char *field;
  } cases[] = {
      {"missing-field.yaml", BENCH_VEHICLE_ESCHEMA, 7, "hull.d"},
      {"negative-mass.yaml", BENCH_VEHICLE_ERANGE, 23, "masses.moving.mass"},
      {"unknown-key.yaml", BENCH_VEHICLE_ESCHEMA, 13, "hull.diameter"},
      {"wrong-type.yaml", BENCH_VEHICLE_ESCHEMA, 9, "hull.b"},
      {"bad-unit.yaml", BENCH_VEHICLE_EUNIT, 13, "hull.theta"},
      {"syntax-error.yaml", BENCH_VEHICLE_EPARSE, 9, "hull.a.source"},
      {"missing-source.yaml", BENCH_VEHICLE_ESCHEMA, 8, "hull.a"},
      {"bare-number.yaml", BENCH_VEHICLE_ESCHEMA, 8, "hull.a"},
      {"duplicate-key.yaml", BENCH_VEHICLE_ESCHEMA, 10, "hull.b"},
      {"empty.yaml", BENCH_VEHICLE_ESCHEMA, 1, NULL},
  };
  (void)state;
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char path[1024];
    snprintf(path, sizeof path, DATA "%s", cases[i].file);
    print_message("  %s\n", cases[i].file);
    expect_failure(path, cases[i].code, cases[i].line, cases[i].field);
  }
}

static void test_messages_say_what(void **state) {
  char err[1024];
  plant_params_t p;
  (void)state;
  /* unknown key: lists what is allowed */
  bench_vehicle_load(DATA "unknown-key.yaml", &p, NULL, err, sizeof err);
  assert_non_null(strstr(err, "unknown key 'diameter'"));
  assert_non_null(strstr(err, "theta, d, a_offset"));
  /* bad unit: lists what is accepted */
  bench_vehicle_load(DATA "bad-unit.yaml", &p, NULL, err, sizeof err);
  assert_non_null(strstr(err, "'degrees'"));
  assert_non_null(strstr(err, "rad, deg"));
  /* wrong type: quotes the text */
  bench_vehicle_load(DATA "wrong-type.yaml", &p, NULL, err, sizeof err);
  assert_non_null(strstr(err, "'one metre'"));
  /* missing: says from where, and the column of the enclosing key */
  bench_vehicle_load(DATA "missing-field.yaml", &p, NULL, err, sizeof err);
  assert_non_null(strstr(err, "missing-field.yaml:7:1: field 'hull.d': required field is missing"));
  /* negative: value and unit */
  bench_vehicle_load(DATA "negative-mass.yaml", &p, NULL, err, sizeof err);
  assert_non_null(strstr(err, "-7 kg"));
}

static void test_missing_file(void **state) {
  char err[1024];
  plant_params_t p;
  (void)state;
  expect_failure(DATA "no-such-vehicle.yaml", BENCH_VEHICLE_EIO, 0, NULL);
  bench_vehicle_load(DATA "no-such-vehicle.yaml", &p, NULL, err, sizeof err);
  assert_non_null(strstr(err, "no-such-vehicle.yaml: cannot open: "));
  /* a directory is not a file */
  expect_failure(DATA, BENCH_VEHICLE_EIO, 0, NULL);
}

/* ---- one-line edits of complete.yaml ----------------------------------- */

typedef struct {
  unsigned line;   /* 1-based line of complete.yaml */
  const char *old; /* text on that line */
  const char *rep; /* replacement (may add lines) */
} edit_t;

typedef struct {
  const char *name;
  edit_t edit[2];
  int code;
  unsigned line; /* expected line in the edited file */
  const char *field;
} edit_case_t;

static char *edited_copy(const char *orig, const edit_t *e, size_t ne) {
  size_t cap = strlen(orig) + 1024, n = 0;
  char *out = malloc(cap);
  const char *p = orig;
  unsigned line = 1;
  assert_non_null(out);
  while (*p != '\0') {
    const char *eol = strchr(p, '\n');
    size_t len = eol != NULL ? (size_t)(eol - p) + 1 : strlen(p);
    char text[512];
    assert_true(len < sizeof text);
    memcpy(text, p, len);
    text[len] = '\0';
    for (size_t i = 0; i < ne; i++) {
      if (e[i].old == NULL || e[i].line != line) continue;
      {
        char *at = strstr(text, e[i].old);
        char tmp[1024];
        if (at == NULL) fail_msg("complete.yaml line %u has no '%s'", line, e[i].old);
        snprintf(tmp, sizeof tmp, "%.*s%s%s", (int)(at - text), text, e[i].rep,
                 at + strlen(e[i].old));
        assert_true(strlen(tmp) < sizeof text);
        memcpy(text, tmp, strlen(tmp) + 1);
      }
    }
    assert_true(n + strlen(text) < cap);
    memcpy(out + n, text, strlen(text));
    n += strlen(text);
    p += len;
    line++;
  }
  out[n] = '\0';
  return out;
}

static void test_edits(void **state) {
  static const edit_case_t cases[] = {
      {"travel-reversed",
       {{27, "value: -30", "value: 40"}},
       BENCH_VEHICLE_ERANGE,
       27,
       "masses.moving.travel_min"},
      {"density-range",
       {{7, "value: 1.025", "value: 1.2"}},
       BENCH_VEHICLE_ERANGE,
       7,
       "trim_density"},
      {"a-offset-too-long",
       {{16, "value: 0,", "value: 0.4,"}},
       BENCH_VEHICLE_ERANGE,
       16,
       "hull.a_offset"},
      {"theta-90", {{14, "value: 25", "value: 90"}}, BENCH_VEHICLE_ERANGE, 14, "hull.theta"},
      {"zero-diameter", {{15, "value: 220", "value: 0"}}, BENCH_VEHICLE_ERANGE, 15, "hull.d"},
      {"not-finite", {{11, "value: 1.0", "value: inf"}}, BENCH_VEHICLE_ERANGE, 11, "hull.b"},
      {"inertia-triangle",
       {{22, "8000, 8000]", "8000, 9000]"}},
       BENCH_VEHICLE_ERANGE,
       22,
       "masses.fixed.inertia"},
      {"negative-damping",
       {{43, "1, 2, 3]", "1, -2, 3]"}},
       BENCH_VEHICLE_ERANGE,
       43,
       "hull_hydrodynamics.quadratic_damping"},
      {"rudder-max-95", {{57, "value: 30", "value: 95"}}, BENCH_VEHICLE_ERANGE, 57, "rudder.max"},
      {"negative-time-constant",
       {{62, "value: 200", "value: -200"}},
       BENCH_VEHICLE_ERANGE,
       62,
       "thruster.tau"},
      {"wing-without-span",
       {{46, "value: 1.2", "value: 0"}},
       BENCH_VEHICLE_ERANGE,
       46,
       "wing.span"},
      {"water-tank-runs-dry",
       {{31, "bladder", "water"},
        {35, "source: test}", "source: test}\n  water_mass0: {value: 0.2, unit: kg, source: t}"}},
       BENCH_VEHICLE_ERANGE,
       36,
       "buoyancy_engine.water_mass0"},
      {"rate-unit-is-angle",
       {{58, "unit: deg/s", "unit: deg"}},
       BENCH_VEHICLE_EUNIT,
       58,
       "rudder.rate"},
      {"length-in-inches", {{12, "unit: m,", "unit: in,"}}, BENCH_VEHICLE_EUNIT, 12, "hull.c"},
      {"vector-unit-not-si",
       {{43, "unit: SI", "unit: kg"}},
       BENCH_VEHICLE_EUNIT,
       43,
       "hull_hydrodynamics.quadratic_damping"},
      {"polar-without-area",
       {{45, "value: 1200", "value: 0"},
        {50, "value: 0.01, unit: \"1\"", "value: 2.15, unit: N s^2/m^2"}},
       BENCH_VEHICLE_EUNIT,
       50,
       "wing.cd0"},
      {"moment-without-span",
       {{46, "value: 1.2", "value: 0"},
        {52, "value: -0.01, unit: 1/deg", "value: -1, unit: N s^2/m/rad"}},
       BENCH_VEHICLE_EUNIT,
       52,
       "wing.cm1"},
      {"bladder-with-water-mass",
       {{35, "source: test}", "source: test}\n  water_mass0: {value: 1, unit: kg, source: t}"}},
       BENCH_VEHICLE_ESCHEMA,
       36,
       "buoyancy_engine.water_mass0"},
      {"explicit-without-values",
       {{37, "strip", "explicit"}},
       BENCH_VEHICLE_ESCHEMA,
       36,
       "added_mass"},
      {"strip-with-values",
       {{37, "strip", "strip\n  values: {value: [1, 2, 3, 4, 5, 6], unit: SI, source: t}"}},
       BENCH_VEHICLE_ESCHEMA,
       38,
       "added_mass.values"},
      {"kind-unknown",
       {{31, "bladder", "piston"}},
       BENCH_VEHICLE_ESCHEMA,
       31,
       "buoyancy_engine.kind"},
      {"format-2", {{4, "format: 1", "format: 2"}}, BENCH_VEHICLE_ESCHEMA, 4, "format"},
      {"name-with-blank",
       {{5, "name: complete", "name: my vehicle"}},
       BENCH_VEHICLE_ESCHEMA,
       5,
       "name"},
      {"vector-too-long",
       {{25, "[0, 0, 0.02]", "[0, 0, 0.02, 1]"}},
       BENCH_VEHICLE_ESCHEMA,
       25,
       "masses.moving.position"},
      {"vector-too-short",
       {{25, "[0, 0, 0.02]", "[0, 0.02]"}},
       BENCH_VEHICLE_ESCHEMA,
       25,
       "masses.moving.position"},
      {"vector-entry-text",
       {{25, "[0, 0, 0.02]", "[0, zero, 0.02]"}},
       BENCH_VEHICLE_ESCHEMA,
       25,
       "masses.moving.position"},
      {"scalar-for-vector",
       {{25, "[0, 0, 0.02]", "0.02"}},
       BENCH_VEHICLE_ESCHEMA,
       25,
       "masses.moving.position"},
      {"blank-source",
       {{12, "source: test", "source: \" \""}},
       BENCH_VEHICLE_ESCHEMA,
       12,
       "hull.c"},
      {"empty-unit", {{12, "unit: m", "unit: \"\""}}, BENCH_VEHICLE_ESCHEMA, 12, "hull.c"},
      {"unknown-unit-key",
       {{12, "source: test", "source: test, note: x"}},
       BENCH_VEHICLE_ESCHEMA,
       12,
       "hull.c.note"},
      {"unknown-section",
       {{38, "hull_hydrodynamics:", "hull_hydrodynamic:"}},
       BENCH_VEHICLE_ESCHEMA,
       38,
       "hull_hydrodynamic"},
      {"missing-section",
       {{36, "added_mass:", "# added_mass:"}, {37, "  method", "#"}},
       BENCH_VEHICLE_ESCHEMA,
       4,
       "added_mass"},
      {"missing-in-optional-section",
       {{63, "max: {value: 1500, unit: rpm, source: test}", "# no max"}},
       BENCH_VEHICLE_ESCHEMA,
       59,
       "thruster.max"},
      {"alias",
       {{11, "b: {", "b: &b {"}, {12, "c: {value: 0.5, unit: m, source: test}", "c: *b"}},
       BENCH_VEHICLE_ESCHEMA,
       12,
       "hull.c"},
      {"second-document",
       {{64, "source: test}", "source: test}\n---\nformat: 1"}},
       BENCH_VEHICLE_ESCHEMA,
       65,
       NULL},
      {"tab-indent", {{11, "  b:", "\tb:"}}, BENCH_VEHICLE_EPARSE, 11, NULL},
  };
  const char *tmp = getenv("TMPDIR");
  char dir[512];
  size_t n;
  char *orig;
  (void)state;
  snprintf(dir, sizeof dir, "%s/hug-vehicle-XXXXXX", tmp != NULL && tmp[0] != '\0' ? tmp : "/tmp");
  assert_non_null(mkdtemp(dir));
  orig = (char *)slurp(DATA "complete.yaml", &n);
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char path[1024];
    char *text = edited_copy(orig, cases[i].edit, 2);
    FILE *f;
    snprintf(path, sizeof path, "%s/%s.yaml", dir, cases[i].name);
    f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, strlen(text), f), strlen(text));
    assert_int_equal(fclose(f), 0);
    free(text);
    print_message("  %s\n", cases[i].name);
    expect_failure(path, cases[i].code, cases[i].line, cases[i].field);
    assert_int_equal(unlink(path), 0);
  }
  free(orig);
  assert_int_equal(rmdir(dir), 0);
}

/* ---- API edges --------------------------------------------------------- */

static void test_api_edges(void **state) {
  plant_params_t p;
  char err[16];
  (void)state;
  assert_int_equal(bench_vehicle_load(NULL, &p, NULL, NULL, 0), BENCH_VEHICLE_EINVAL);
  assert_int_equal(bench_vehicle_load(DATA "complete.yaml", NULL, NULL, NULL, 0),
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
      cmocka_unit_test(test_units_conversions),
      cmocka_unit_test(test_units_normalisation),
      cmocka_unit_test(test_units_rejected),
      cmocka_unit_test(test_units_polar),
      cmocka_unit_test(test_units_table),
      cmocka_unit_test(test_readme_lists_the_table),
      cmocka_unit_test(test_bad_files),
      cmocka_unit_test(test_messages_say_what),
      cmocka_unit_test(test_missing_file),
      cmocka_unit_test(test_edits),
      cmocka_unit_test(test_api_edges),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
