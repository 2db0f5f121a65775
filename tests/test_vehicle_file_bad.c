/*
 * test_vehicle_file_bad.c - the vehicle files the loader refuses (part of
 * the test_vehicle_file executable; test_vehicle_file.h).
 *
 * Bad inputs come two ways: small files under tests/data/vehicles/, and
 * one-line edits of tests/data/vehicles/complete.yaml and sensors.yaml
 * written to a temporary directory (the tables k_edits and
 * k_sensor_edits).  Each must fail with the right code, a message
 * "FILE:LINE:COL: ..." on the exact line, naming the field, and leave
 * *out, *sp and *info untouched, through both entry points.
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

#include "hug/bench_vehicle.h"
#include "test_vehicle_file.h"

/* ---- bad input files --------------------------------------------------- */

void test_bad_files(void **state) {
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

void test_messages_say_what(void **state) {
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

void test_missing_file(void **state) {
  char err[1024];
  plant_params_t p;
  (void)state;
  expect_failure(DATA "no-such-vehicle.yaml", BENCH_VEHICLE_EIO, 0, NULL);
  bench_vehicle_load(DATA "no-such-vehicle.yaml", &p, NULL, err, sizeof err);
  assert_non_null(strstr(err, "no-such-vehicle.yaml: cannot open: "));
  /* a directory is not a file */
  expect_failure(DATA, BENCH_VEHICLE_EIO, 0, NULL);
}

/* A file of more keys than the cap is refused at the one too many, at
 * once (the duplicate check was quadratic: 145,000 keys took 50 s). */
void test_key_cap(void **state) {
  const char *tmp = getenv("TMPDIR");
  char path[512];
  size_t cap = 20001 * 12 + 1, n = 0;
  char *text = malloc(cap);
  (void)state;
  assert_non_null(text);
  for (int i = 0; i < 20001; i++)
    n += (size_t)snprintf(text + n, cap - n, "k%d: 1\n", i);
  snprintf(path, sizeof path, "%s/hug-vehicle-keys-%ld.yaml",
           tmp != NULL && tmp[0] != '\0' ? tmp : "/tmp", (long)getpid());
  write_file(path, text);
  free(text);
  expect_failure(path, BENCH_VEHICLE_ESCHEMA, 20001, NULL);
  {
    plant_params_t p;
    char err[512];
    bench_vehicle_load(path, &p, NULL, err, sizeof err);
    assert_non_null(strstr(err, ":20001:1: more than 20000 keys: not a vehicle file"));
  }
  assert_int_equal(unlink(path), 0);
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
        if (at == NULL) fail_msg("the base file's line %u has no '%s'", line, e[i].old);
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

/* Writes each edited copy of base to a temporary directory and expects
 * its failure. */
static void run_edits(const char *base, const edit_case_t *cases, size_t ncases) {
  const char *tmp = getenv("TMPDIR");
  char dir[512];
  size_t n;
  char *orig;
  snprintf(dir, sizeof dir, "%s/hug-vehicle-XXXXXX", tmp != NULL && tmp[0] != '\0' ? tmp : "/tmp");
  assert_non_null(mkdtemp(dir));
  orig = (char *)slurp(base, &n);
  for (size_t i = 0; i < ncases; i++) {
    char path[1024];
    char *text = edited_copy(orig, cases[i].edit, 2);
    snprintf(path, sizeof path, "%s/%s.yaml", dir, cases[i].name);
    write_file(path, text);
    free(text);
    print_message("  %s\n", cases[i].name);
    expect_failure(path, cases[i].code, cases[i].line, cases[i].field);
    assert_int_equal(unlink(path), 0);
  }
  free(orig);
  assert_int_equal(rmdir(dir), 0);
}

/* One-line edits of complete.yaml: the body, the surfaces, the file's
 * structure. */
static const edit_case_t k_edits[] = {
    {"travel-reversed",
     {{27, "value: -30", "value: 40"}},
     BENCH_VEHICLE_ERANGE,
     27,
     "masses.moving.travel_min"},
    {"density-range", {{7, "value: 1.025", "value: 1.2"}}, BENCH_VEHICLE_ERANGE, 7, "trim_density"},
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
    {"wing-without-span", {{46, "value: 1.2", "value: 0"}}, BENCH_VEHICLE_ERANGE, 46, "wing.span"},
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
    /* a number with trailing text is not the number it starts with */
    {"number-junk",
     {{7, "value: 1.025", "value: 0.30abc"}},
     BENCH_VEHICLE_ESCHEMA,
     7,
     "trim_density.value"},
    {"number-underscore",
     {{10, "value: 30", "value: 2_0"}},
     BENCH_VEHICLE_ESCHEMA,
     10,
     "hull.a.value"},
    {"number-exponent-junk",
     {{10, "value: 30", "value: 1e1x"}},
     BENCH_VEHICLE_ESCHEMA,
     10,
     "hull.a.value"},
    {"vector-entry-junk",
     {{25, "[0, 0, 0.02]", "[0, 0, 0.02m]"}},
     BENCH_VEHICLE_ESCHEMA,
     25,
     "masses.moving.position.value[2]"},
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
    {"blank-source", {{12, "source: test", "source: \" \""}}, BENCH_VEHICLE_ESCHEMA, 12, "hull.c"},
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

void test_edits(void **state) {
  (void)state;
  run_edits(DATA "complete.yaml", k_edits, sizeof k_edits / sizeof k_edits[0]);
}

/* Bad sensor, battery and pump fields: edits of sensors.yaml. */
static const edit_case_t k_sensor_edits[] = {
    {"period-in-metres",
     {{45, "unit: ms", "unit: m"}},
     BENCH_VEHICLE_EUNIT,
     45,
     "sensors.imu.period"},
    {"hz-lowercase",
     {{53, "unit: Hz", "unit: hz"}},
     BENCH_VEHICLE_EUNIT,
     53,
     "sensors.depth.period"},
    {"gyro-noise-as-angle",
     {{47, "unit: rad/s", "unit: rad"}},
     BENCH_VEHICLE_EUNIT,
     47,
     "sensors.imu.gyro_noise"},
    {"bias-walk-as-rate",
     {{48, "unit: deg/h/sqrt(h)", "unit: deg/s"}},
     BENCH_VEHICLE_EUNIT,
     48,
     "sensors.imu.gyro_bias_walk"},
    {"depth-noise-in-seconds",
     {{54, "unit: kPa", "unit: s"}},
     BENCH_VEHICLE_EUNIT,
     54,
     "sensors.depth.noise"},
    {"temperature-in-kelvin",
     {{59, "unit: degC", "unit: K"}},
     BENCH_VEHICLE_EUNIT,
     59,
     "sensors.depth.temperature_deep"},
    {"energy-in-ah", {{78, "unit: J", "unit: Ah"}}, BENCH_VEHICLE_EUNIT, 78, "battery.energy"},
    {"stall-pressure-as-length",
     {{34, "unit: bar", "unit: m"}},
     BENCH_VEHICLE_EUNIT,
     34,
     "buoyancy_engine.stall_pressure"},
    {"negative-dvl-noise",
     {{65, "value: 1,", "value: -1,"}},
     BENCH_VEHICLE_ERANGE,
     65,
     "sensors.dvl.noise"},
    {"negative-attitude-noise",
     {{46, "value: 0.002", "value: -0.002"}},
     BENCH_VEHICLE_ERANGE,
     46,
     "sensors.imu.attitude_noise"},
    {"negative-gps-noise",
     {{72, "value: 500", "value: -500"}},
     BENCH_VEHICLE_ERANGE,
     72,
     "sensors.gps.noise"},
    {"negative-quantum",
     {{55, "value: 0.001", "value: -0.001"}},
     BENCH_VEHICLE_ERANGE,
     55,
     "sensors.depth.quantum"},
    {"dvl-min-above-max",
     {{66, "value: 1,", "value: 40,"}},
     BENCH_VEHICLE_ERANGE,
     66,
     "sensors.dvl.min_altitude"},
    {"dvl-min-equals-max",
     {{66, "value: 1,", "value: 30,"}},
     BENCH_VEHICLE_ERANGE,
     66,
     "sensors.dvl.min_altitude"},
    {"dvl-max-zero",
     {{66, "value: 1,", "value: 0,"}, {67, "value: 30", "value: 0"}},
     BENCH_VEHICLE_ERANGE,
     67,
     "sensors.dvl.max_altitude"},
    {"unknown-imu-key",
     {{47, "gyro_noise:", "gyro_nosie:"}},
     BENCH_VEHICLE_ESCHEMA,
     47,
     "sensors.imu.gyro_nosie"},
    {"unknown-sensor",
     {{63, "  dvl:", "  sonar:\n    range: {value: 1, unit: m, source: t}\n  dvl:"}},
     BENCH_VEHICLE_ESCHEMA,
     63,
     "sensors.sonar"},
    {"unknown-battery-key",
     {{82, "hotel_power:", "hotel:"}},
     BENCH_VEHICLE_ESCHEMA,
     82,
     "battery.hotel"},
    {"missing-gps-latency",
     {{76, "latency:", "# latency:"}},
     BENCH_VEHICLE_ESCHEMA,
     70,
     "sensors.gps.latency"},
    {"missing-battery-energy",
     {{78, "energy:", "# energy:"}},
     BENCH_VEHICLE_ESCHEMA,
     77,
     "battery.energy"},
    {"conversion-unknown",
     {{57, "density", "linear"}},
     BENCH_VEHICLE_ESCHEMA,
     57,
     "sensors.depth.conversion"},
    {"sensors-not-a-mapping",
     {{43, "sensors:", "sensors: 3\nold_sensors:"}},
     BENCH_VEHICLE_ESCHEMA,
     43,
     "sensors"},
    {"zero-hz", {{71, "value: 0.2", "value: 0"}}, BENCH_VEHICLE_ERANGE, 71, "sensors.gps.period"},
    {"negative-hz",
     {{53, "value: 4", "value: -4"}},
     BENCH_VEHICLE_ERANGE,
     53,
     "sensors.depth.period"},
    {"period-too-long",
     {{71, "value: 0.2", "value: 0.01"}},
     BENCH_VEHICLE_ERANGE,
     71,
     "sensors.gps.period"},
    {"period-zero-seconds",
     {{64, "value: 0.5", "value: 0"}},
     BENCH_VEHICLE_ERANGE,
     64,
     "sensors.dvl.period"},
    {"negative-latency",
     {{62, "value: 20", "value: -20"}},
     BENCH_VEHICLE_ERANGE,
     62,
     "sensors.depth.latency"},
    {"latitude-beyond-pole",
     {{56, "value: -0.5", "value: -1.6"}},
     BENCH_VEHICLE_ERANGE,
     56,
     "sensors.depth.latitude"},
    {"origin-at-pole",
     {{74, "value: -33.9", "value: -90"}},
     BENCH_VEHICLE_ERANGE,
     74,
     "sensors.gps.origin_latitude"},
    {"longitude-200",
     {{75, "value: 151.2", "value: 200"}},
     BENCH_VEHICLE_ERANGE,
     75,
     "sensors.gps.origin_longitude"},
    {"boiling-surface",
     {{58, "value: 25", "value: 60"}},
     BENCH_VEHICLE_ERANGE,
     58,
     "sensors.depth.temperature_surface"},
    {"zero-thermocline",
     {{60, "value: 50", "value: 0"}},
     BENCH_VEHICLE_ERANGE,
     60,
     "sensors.depth.thermocline"},
    {"zero-energy", {{78, "value: 3.6e6", "value: 0"}}, BENCH_VEHICLE_ERANGE, 78, "battery.energy"},
    {"empty-above-full",
     {{80, "value: 12", "value: 17"}},
     BENCH_VEHICLE_ERANGE,
     80,
     "battery.voltage_empty"},
    {"zero-voltage",
     {{80, "value: 12", "value: 0"}},
     BENCH_VEHICLE_ERANGE,
     80,
     "battery.voltage_empty"},
    {"efficiency-above-one",
     {{83, "value: 0.5", "value: 1.2"}},
     BENCH_VEHICLE_ERANGE,
     83,
     "battery.pump_efficiency"},
    {"efficiency-zero",
     {{83, "value: 0.5", "value: 0"}},
     BENCH_VEHICLE_ERANGE,
     83,
     "battery.pump_efficiency"},
    {"negative-power",
     {{86, "value: 1.5", "value: -1.5"}},
     BENCH_VEHICLE_ERANGE,
     86,
     "battery.rudder_power"},
    {"negative-resistance",
     {{81, "value: 0.1", "value: -0.1"}},
     BENCH_VEHICLE_ERANGE,
     81,
     "battery.resistance"},
    {"negative-stall-pressure",
     {{34, "value: 50", "value: -50"}},
     BENCH_VEHICLE_ERANGE,
     34,
     "buoyancy_engine.stall_pressure"},
    {"antenna-too-short",
     {{73, "[-500, 0, -300]", "[-500, -300]"}},
     BENCH_VEHICLE_ESCHEMA,
     73,
     "sensors.gps.antenna"},
    {"blank-sensor-source",
     {{50, "source: test", "source: \"\""}},
     BENCH_VEHICLE_ESCHEMA,
     50,
     "sensors.imu.accel_noise"},
};

void test_sensor_edits(void **state) {
  (void)state;
  run_edits(DATA "sensors.yaml", k_sensor_edits, sizeof k_sensor_edits / sizeof k_sensor_edits[0]);
}

void test_sensor_messages(void **state) {
  char err[1024];
  plant_params_t p;
  plant_sensor_params_t sp;
  char dir[512], path[1024];
  const char *tmp = getenv("TMPDIR");
  size_t n;
  char *orig;
  static const struct {
    edit_t edit;
    const char *want[2];
  } cases[] = {
      /* a wrong unit lists what is accepted */
      {{45, "unit: ms", "unit: m"}, {"unit 'm' is not accepted for a period", "s, ms, Hz"}},
      /* Hz -> period shown with the limits */
      {{71, "value: 0.2", "value: 0.01"}, {"0.01 Hz (100 s)", "(0, 60] s"}},
      {{71, "value: 0.2", "value: 0"}, {"0 Hz", "rate must be greater than 0"}},
      /* noise */
      {{65, "value: 1,", "value: -1,"}, {"-1 cm/s (-0.01 m/s)", "noise level"}},
      /* min/max */
      {{66, "value: 1,", "value: 40,"}, {"min_altitude 40 m is not below max_altitude 30 m", NULL}},
      {{80, "value: 12", "value: 17"},
       {"voltage_empty 17 V is not below voltage_full 16.8 V", NULL}},
      /* unknown key lists the allowed ones */
      {{47, "gyro_noise:", "gyro_nosie:"},
       {"unknown key 'gyro_nosie' in 'sensors.imu'", "gyro_bias_walk, gyro_bias"}},
      {{57, "density", "linear"}, {"'linear' is not accepted; use one of: unesco, density", NULL}},
      {{74, "value: -33.9", "value: -90"}, {"-90 deg must be in (-90, 90) deg", NULL}},
  };
  (void)state;
  snprintf(dir, sizeof dir, "%s/hug-vehicle-XXXXXX", tmp != NULL && tmp[0] != '\0' ? tmp : "/tmp");
  assert_non_null(mkdtemp(dir));
  snprintf(path, sizeof path, "%s/msg.yaml", dir);
  orig = (char *)slurp(DATA "sensors.yaml", &n);
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char *text = edited_copy(orig, &cases[i].edit, 1);
    write_file(path, text);
    free(text);
    assert_int_not_equal(bench_vehicle_load_ex(path, &p, &sp, NULL, err, sizeof err),
                         BENCH_VEHICLE_OK);
    print_message("    %s\n", err);
    for (int k = 0; k < 2; k++)
      if (cases[i].want[k] != NULL && strstr(err, cases[i].want[k]) == NULL)
        fail_msg("message lacks '%s'", cases[i].want[k]);
  }
  free(orig);
  assert_int_equal(unlink(path), 0);
  assert_int_equal(rmdir(dir), 0);
}

/* A stall angle of 90 deg: the flat plate beyond the stall divides by its
 * cosine, so the loader refuses it (it accepted it, and plant_init() then
 * refused the model: fuzz_vehicle found it); just under 90 loads, and the
 * model is made. */
void test_stall_range(void **state) {
  (void)state;
  char dir[256], path[300], err[512];
  const char *tmp = getenv("TMPDIR");
  size_t n;
  plant_params_t p;
  plant_sensor_params_t sp;
  snprintf(dir, sizeof dir, "%s/hug-vehicle-XXXXXX", tmp != NULL && tmp[0] != '\0' ? tmp : "/tmp");
  assert_non_null(mkdtemp(dir));
  snprintf(path, sizeof path, "%s/stall.yaml", dir);
  char *orig = (char *)slurp(FIXTURES "hug200.yaml", &n);
  const struct {
    const char *value;
    int ok;
  } cases[] = {{"value: 90", 0}, {"value: 89.9", 1}, {"value: 0", 0}};
  /* the wing's and the tail fins' stall lines of hug200.yaml */
  struct {
    const char *section, *field;
    unsigned line;
  } lines[] = {{"\nwing:", "wing.stall", 0}, {"\ntail:", "tail.stall", 0}};
  for (size_t l = 0; l < 2; l++) {
    const char *sec = strstr(orig, lines[l].section), *st = sec ? strstr(sec, "  stall: ") : NULL;
    assert_non_null(st);
    lines[l].line = 1;
    for (const char *c = orig; c < st; c++)
      lines[l].line += *c == '\n';
  }
  for (size_t k = 0; k < 2 * sizeof cases / sizeof cases[0]; k++) {
    size_t i = k % (sizeof cases / sizeof cases[0]), l = k / (sizeof cases / sizeof cases[0]);
    edit_t e = {lines[l].line, "value: 15", cases[i].value};
    char *text = edited_copy(orig, &e, 1);
    write_file(path, text);
    free(text);
    int rc = bench_vehicle_load_ex(path, &p, &sp, NULL, err, sizeof err);
    if (cases[i].ok) {
      assert_int_equal(rc, BENCH_VEHICLE_OK);
      plant_env_t env;
      static plant_model_t m;
      plant_env_default(&env, p.trim_density);
      assert_int_equal(plant_init(&m, &p, &env, 0), PLANT_OK);
    } else {
      assert_int_not_equal(rc, BENCH_VEHICLE_OK);
      print_message("    %s\n", err);
      assert_non_null(strstr(err, "must be in (0, 90) deg"));
      assert_non_null(strstr(err, lines[l].field));
    }
  }
  free(orig);
  assert_int_equal(unlink(path), 0);
  assert_int_equal(rmdir(dir), 0);
}

/* Tail fins with an area and no span are refused, naming the field. */
void test_tail_needs_span(void **state) {
  (void)state;
  const char *path = FIXTURES "hug200.yaml";
  plant_params_t p;
  bench_vehicle_info_t info;
  char err[1024];
  int rc;
  size_t n;
  char *orig = (char *)slurp(path, &n), dir[256], fpath[300];
  const char *tmp = getenv("TMPDIR");
  snprintf(dir, sizeof dir, "%s/hug-vehicle-XXXXXX", tmp != NULL && tmp[0] != '\0' ? tmp : "/tmp");
  assert_non_null(mkdtemp(dir));
  snprintf(fpath, sizeof fpath, "%s/no-span.yaml", dir);
  const char *at = strstr(orig, "\ntail:");
  assert_non_null(at);
  unsigned line = 1;
  at = strstr(at, "  span: ");
  for (const char *c = orig; c < at; c++)
    line += *c == '\n';
  edit_t e = {line, "value: 0.46", "value: 0"};
  char *text = edited_copy(orig, &e, 1);
  write_file(fpath, text);
  free(text);
  free(orig);
  rc = bench_vehicle_load(fpath, &p, &info, err, sizeof err);
  print_message("    %s\n", err);
  assert_int_not_equal(rc, BENCH_VEHICLE_OK);
  assert_non_null(strstr(err, "tail.span"));
  assert_non_null(strstr(err, "need a span > 0"));
  assert_int_equal(unlink(fpath), 0);
  assert_int_equal(rmdir(dir), 0);
}
