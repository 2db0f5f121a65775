/* bench_set_*: keys, values, errors, multipliers, fault times, ranges. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hug/bench_set.h"
#include "hug/bench_vehicle.h"

#define SHORT HUG_SOURCE_DIR "/tests/set/short.yaml"

static char g_err[1024];

static bench_set_t *open_short(void) {
  bench_set_t *s = NULL;
  assert_int_equal(bench_set_open(SHORT, &s, g_err, sizeof g_err), SCN_OK);
  assert_non_null(s);
  return s;
}

static scn_scenario_t *load(bench_set_t *s) {
  static scn_scenario_t sc;
  int rc = bench_set_load(s, &sc, g_err, sizeof g_err);
  if (rc != SCN_OK) fail_msg("%s", g_err);
  return &sc;
}

static void test_split(void **st) {
  (void)st;
  char k[SCN_SET_KEY_MAX], v[SCN_SET_VALUE_MAX];
  assert_int_equal(bench_set_split("a.b[1]=3 m", k, sizeof k, v, sizeof v, g_err, sizeof g_err), 0);
  assert_string_equal(k, "a.b[1]");
  assert_string_equal(v, "3 m");
  assert_int_equal(bench_set_split("x=y=z", k, sizeof k, v, sizeof v, NULL, 0), 0);
  assert_string_equal(v, "y=z");
  assert_int_equal(bench_set_split("novalue", k, sizeof k, v, sizeof v, NULL, 0), -1);
  assert_int_equal(bench_set_split("=3", k, sizeof k, v, sizeof v, NULL, 0), -1);
  assert_int_equal(bench_set_split("k=", k, sizeof k, v, sizeof v, NULL, 0), -1);
}

static void test_values_and_keys(void **st) {
  (void)st;
  bench_set_t *s = open_short();
  assert_int_equal(bench_set_apply(s, "environment.density", "1000", g_err, sizeof g_err), SCN_OK);
  assert_int_equal(
      bench_set_apply(s, "environment.current[0].north", "0.5 kn", g_err, sizeof g_err), SCN_OK);
  assert_int_equal(bench_set_apply(s, "checks[max-depth].band[1]", "210", g_err, sizeof g_err),
                   SCN_OK);
  assert_int_equal(bench_set_apply(s, "checks[1].band", "[10, 20]", g_err, sizeof g_err), SCN_OK);
  assert_int_equal(
      bench_set_apply(s, "controller.args", "--depth 100 --angle 30", g_err, sizeof g_err), SCN_OK);
  assert_int_equal(bench_set_apply(s, "environment.seabed", "500m", g_err, sizeof g_err), SCN_OK);
  assert_int_equal(bench_set_apply(s, "initial.shifter", "5 mm", g_err, sizeof g_err), SCN_OK);
  assert_int_equal(bench_set_apply(s, "seed", "99", g_err, sizeof g_err), SCN_OK);
  scn_scenario_t *sc = load(s);
  assert_true(sc->density == 1000.0);
  assert_true(fabs(sc->current[0].north - 0.5 * 1852.0 / 3600.0) < 1e-12);
  assert_true(sc->checks[0].hi == 210.0);
  assert_true(sc->checks[1].lo == 10.0 && sc->checks[1].hi == 20.0);
  assert_string_equal(sc->args, "--depth 100 --angle 30");
  assert_true(sc->seabed == 500.0);
  assert_true(sc->has_shifter && fabs(sc->initial_shifter - 0.005) < 1e-15);
  assert_true(sc->has_seed && sc->seed == 99);
  bench_set_close(s);
}

static void test_unknown_key(void **st) {
  (void)st;
  bench_set_t *s = open_short();
  assert_int_equal(bench_set_apply(s, "environment.densty", "1000", g_err, sizeof g_err),
                   SCN_ESCHEMA);
  assert_non_null(strstr(g_err, "did you mean 'density'"));
  assert_int_equal(bench_set_apply(s, "vehicle.wing.aera", "1", g_err, sizeof g_err), SCN_ESCHEMA);
  assert_non_null(strstr(g_err, "did you mean 'area'"));
  assert_int_equal(bench_set_apply(s, "checks[max-dept].band[1]", "1", g_err, sizeof g_err),
                   SCN_ESCHEMA);
  assert_non_null(strstr(g_err, "did you mean 'max-depth'"));
  assert_int_equal(bench_set_apply(s, "timeline[3].at", "1 s", g_err, sizeof g_err), SCN_ERANGE);
  assert_int_equal(bench_set_apply(s, "environment..density", "1", g_err, sizeof g_err),
                   SCN_ESCHEMA);
  assert_int_equal(bench_set_apply(s, "environment.density[", "1", g_err, sizeof g_err),
                   SCN_ESCHEMA);
  assert_int_equal(bench_set_apply(s, "vehicle", "x.yaml", g_err, sizeof g_err), SCN_ESCHEMA);
  /* nothing changed: the file's values load */
  assert_true(load(s)->density == 998.0);
  bench_set_close(s);
}

static void test_out_of_range(void **st) {
  (void)st;
  bench_set_t *s = open_short();
  scn_scenario_t sc;
  assert_int_equal(bench_set_apply(s, "environment.density", "1200", g_err, sizeof g_err), SCN_OK);
  assert_int_equal(bench_set_load(s, &sc, g_err, sizeof g_err), SCN_ERANGE);
  assert_non_null(strstr(g_err, "900 .. 1100"));
  bench_set_close(s);
  s = open_short();
  assert_int_equal(bench_set_apply(s, "vehicle.sensors.imu.period", "0 s", g_err, sizeof g_err),
                   SCN_OK);
  assert_int_equal(bench_set_load(s, &sc, g_err, sizeof g_err), SCN_EVEHICLE);
  assert_non_null(strstr(g_err, "(0, 60] s"));
  bench_set_close(s);
  s = open_short();
  assert_int_equal(bench_set_apply(s, "timeline[0].params.bias_deg_s", "500", g_err, sizeof g_err),
                   SCN_OK);
  assert_int_equal(bench_set_load(s, &sc, g_err, sizeof g_err), SCN_ERANGE);
  assert_non_null(strstr(g_err, "[-100, 100]"));
  bench_set_close(s);
}

static void test_malformed(void **st) {
  (void)st;
  bench_set_t *s = open_short();
  assert_int_equal(bench_set_apply(s, "environment.density", "abc", g_err, sizeof g_err),
                   SCN_ESCHEMA);
  assert_non_null(strstr(g_err, "not a number"));
  assert_int_equal(bench_set_apply(s, "checks[0].band[1]", "2x", g_err, sizeof g_err), SCN_ESCHEMA);
  assert_int_equal(bench_set_apply(s, "seed", "1.5", g_err, sizeof g_err), SCN_ESCHEMA);
  assert_int_equal(bench_set_apply(s, "environment.density", "*x", g_err, sizeof g_err),
                   SCN_ESCHEMA);
  assert_int_equal(bench_set_apply(s, "initial.shifter", "5", g_err, sizeof g_err), SCN_ESCHEMA);
  assert_non_null(strstr(g_err, "with its unit"));
  assert_int_equal(bench_set_apply(s, "checks[0].band", "0, 3", g_err, sizeof g_err), SCN_ESCHEMA);
  bench_set_close(s);
}

static void test_multipliers(void **st) {
  (void)st;
  bench_set_t *s = open_short();
  plant_params_t p0, p1;
  assert_int_equal(bench_vehicle_load(HUG_SOURCE_DIR "/fixtures/vehicles/hug200.yaml", &p0, NULL,
                                      g_err, sizeof g_err),
                   0);
  assert_int_equal(
      bench_set_apply(s, "vehicle.hull_hydrodynamics.cd_axial", "*1.2", g_err, sizeof g_err),
      SCN_OK);
  assert_int_equal(
      bench_set_apply(s, "vehicle.masses.fixed.position[2]", "*2", g_err, sizeof g_err), SCN_OK);
  assert_int_equal(bench_set_apply(s, "environment.density", "*1.001", g_err, sizeof g_err),
                   SCN_OK);
  size_t len;
  const char *vt = bench_set_vehicle_text(s, &len);
  assert_non_null(vt);
  assert_int_equal(bench_vehicle_load_text("v.yaml", vt, len, &p1, NULL, NULL, g_err, sizeof g_err),
                   0);
  assert_true(p1.cd_axial == p0.cd_axial * 1.2); /* the same double */
  assert_true(p1.fixed.r[2] == p0.fixed.r[2] * 2.0);
  assert_true(p1.fixed.r[0] == p0.fixed.r[0]);
  assert_true(load(s)->density == 998.0 * 1.001);
  bench_set_close(s);
}

static void test_fault_times(void **st) {
  (void)st;
  bench_set_t *s = open_short();
  assert_int_equal(bench_set_apply(s, "timeline[imu_gyro_bias].at", "25 s", g_err, sizeof g_err),
                   SCN_OK);
  assert_true(load(s)->events[0].at == 25.0);
  assert_int_equal(bench_set_apply(s, "timeline[0].at", "*2", g_err, sizeof g_err), SCN_OK);
  assert_true(load(s)->events[0].at == 50.0);
  assert_int_equal(bench_set_apply(s, "timeline[0].params.duration", "5", g_err, sizeof g_err),
                   SCN_OK);
  assert_int_equal(bench_set_apply(s, "timeline[0].params.bias_deg_s", "*3", g_err, sizeof g_err),
                   SCN_OK);
  scn_scenario_t *sc = load(s);
  assert_int_equal(sc->events[0].n_params, 2);
  assert_true(sc->events[0].params[0].value == 1.5 || sc->events[0].params[1].value == 1.5);
  /* past the end of the run: the loader's range */
  scn_scenario_t tmp;
  assert_int_equal(bench_set_apply(s, "timeline[0].at", "2 min", g_err, sizeof g_err), SCN_OK);
  assert_int_equal(bench_set_load(s, &tmp, g_err, sizeof g_err), SCN_ERANGE);
  bench_set_close(s);
}

static void test_key_info(void **st) {
  (void)st;
  bench_set_t *s = open_short();
  scn_key_info_t k;
  assert_int_equal(bench_set_key(s, "environment.density", &k, g_err, sizeof g_err), SCN_OK);
  assert_int_equal(k.kind, SCN_KEY_QUANTITY);
  assert_true(k.has_range && k.lo == 900.0 && k.hi == 1100.0);
  assert_string_equal(k.value, "998");
  assert_string_equal(k.unit, "kg/m^3");
  assert_int_equal(bench_set_key(s, "timeline[0].at", &k, g_err, sizeof g_err), SCN_OK);
  assert_true(k.has_range && k.hi == 60.0);
  assert_int_equal(bench_set_key(s, "initial.ballast", &k, g_err, sizeof g_err), SCN_OK);
  assert_true(k.has_range && fabs(k.hi - 450e-6) < 1e-12);
  assert_int_equal(bench_set_key(s, "vehicle.sensors.imu.gyro_noise", &k, g_err, sizeof g_err),
                   SCN_OK);
  assert_true(k.in_vehicle && k.has_range && k.lo == 0.0 && isinf(k.hi));
  assert_string_equal(k.si_unit, "rad/s");
  assert_int_equal(bench_set_key(s, "timeline[0].params.bias_deg_s", &k, g_err, sizeof g_err),
                   SCN_OK);
  assert_int_equal(k.kind, SCN_KEY_NUMBER);
  assert_true(k.has_range && k.lo == -100.0 && k.hi == 100.0);
  assert_int_equal(bench_set_key(s, "seed", &k, g_err, sizeof g_err), SCN_OK);
  assert_int_equal(k.kind, SCN_KEY_INTEGER);
  assert_int_equal(bench_set_key(s, "clock", &k, g_err, sizeof g_err), SCN_OK);
  assert_int_equal(k.kind, SCN_KEY_ENUM);
  /* a numeric pair in SI, as a campaign applies it */
  assert_int_equal(bench_set_apply_num(s, "initial.ballast", 100e-6, g_err, sizeof g_err), SCN_OK);
  assert_true(load(s)->initial_ballast == 100e-6);
  bench_set_close(s);
}

/* One spelling per field: list entries by index, a quantity's ".value"
 * dropped; fields inside fields overlap. */
static void test_same_field(void **st) {
  (void)st;
  bench_set_t *s = open_short();
  scn_key_info_t a, b;
  assert_int_equal(bench_set_key(s, "checks[max-depth].band[1]", &a, g_err, sizeof g_err), SCN_OK);
  assert_int_equal(bench_set_key(s, "checks[0].band[1]", &b, g_err, sizeof g_err), SCN_OK);
  assert_string_equal(a.canon, "checks[0].band[1]");
  assert_true(bench_set_same_field(a.canon, b.canon));
  assert_int_equal(bench_set_key(s, "environment.density.value", &a, g_err, sizeof g_err), SCN_OK);
  assert_int_equal(bench_set_key(s, "environment.density", &b, g_err, sizeof g_err), SCN_OK);
  assert_string_equal(a.canon, "environment.density");
  assert_true(bench_set_same_field(a.canon, b.canon));
  assert_int_equal(
      bench_set_key(s, "vehicle.masses.fixed.position.value[2]", &a, g_err, sizeof g_err), SCN_OK);
  assert_int_equal(bench_set_key(s, "vehicle.masses.fixed.position[2]", &b, g_err, sizeof g_err),
                   SCN_OK);
  assert_string_equal(a.canon, b.canon);
  assert_string_equal(b.canon, "vehicle.masses.fixed.position[2]");
  assert_true(bench_set_same_field("checks[0].band", "checks[0].band[1]"));
  assert_true(bench_set_same_field("environment.density.unit", "environment.density"));
  assert_false(bench_set_same_field("checks[0].band[1]", "checks[0].band[0]"));
  assert_false(bench_set_same_field("checks[1]", "checks[10]"));
  assert_false(bench_set_same_field("environment.density", "environment.densityx"));
  assert_false(bench_set_same_field("environment.density", "vehicle.environment.density"));
  bench_set_close(s);
}

/* Text that is not UTF-8 is refused, naming the byte (libyaml's emitter
 * spun forever on it); blanks around a value are not part of it. */
static void test_value_text(void **st) {
  (void)st;
  bench_set_t *s = open_short();
  static const char *const bad[] = {"caf\xe9", "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80",
                                    "ok\xe2\x82"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    assert_int_equal(bench_set_apply(s, "title", bad[i], g_err, sizeof g_err), SCN_ESCHEMA);
    assert_non_null(strstr(g_err, "not UTF-8"));
  }
  assert_int_equal(
      bench_set_apply(s, "title", "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x8c\x8a", g_err, sizeof g_err),
      SCN_OK);
  assert_string_equal(load(s)->title, "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x8c\x8a");
  assert_int_equal(bench_set_apply(s, "environment.density", "  1000  ", g_err, sizeof g_err),
                   SCN_OK);
  assert_true(load(s)->density == 1000.0);
  assert_int_equal(bench_set_apply(s, "environment.density", "  ", g_err, sizeof g_err),
                   SCN_ESCHEMA);
  /* numbers are decimal */
  assert_int_equal(bench_set_apply(s, "environment.density", "0x3e8", g_err, sizeof g_err),
                   SCN_ESCHEMA);
  assert_int_equal(bench_set_apply(s, "checks[0].band[1]", "inf", g_err, sizeof g_err),
                   SCN_ESCHEMA);
  assert_int_equal(bench_set_apply(s, "seed", "0x10", g_err, sizeof g_err), SCN_ESCHEMA);
  /* digits past what the field holds are refused, never cut */
  char big[120];
  memset(big, '1', 100);
  big[100] = '\0';
  assert_int_equal(bench_set_apply(s, "checks[0].band[1]", big, g_err, sizeof g_err), SCN_ESCHEMA);
  assert_non_null(strstr(g_err, "too many digits"));
  bench_set_close(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_split),       cmocka_unit_test(test_values_and_keys),
      cmocka_unit_test(test_unknown_key), cmocka_unit_test(test_out_of_range),
      cmocka_unit_test(test_malformed),   cmocka_unit_test(test_multipliers),
      cmocka_unit_test(test_fault_times), cmocka_unit_test(test_key_info),
      cmocka_unit_test(test_same_field),  cmocka_unit_test(test_value_text),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
