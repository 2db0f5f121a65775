/* Scenario files: the example loads; each kind of bad input fails with its
 * code, the exact line and the field name, and leaves the output alone. */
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

#include "hug/bench_scenario.h"
#include "hug/bench_yaml.h"

#define EXAMPLE HUG_SOURCE_DIR "/tests/scenario/data/example.yaml"
#define DEGR (3.14159265358979323846 / 180.0)

static char g_dir[256];
static scn_scenario_t g_sc;

static int setup(void **state) {
  (void)state;
  snprintf(g_dir, sizeof g_dir, "/tmp/hug-scn-XXXXXX");
  return mkdtemp(g_dir) == NULL ? -1 : 0;
}

static int teardown(void **state) {
  char cmd[300];
  (void)state;
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_dir);
  return system(cmd) == 0 ? 0 : -1;
}

static void test_example(void **state) {
  char err[512];
  int rc;
  const scn_scenario_t *s = &g_sc;
  (void)state;
  memset(&g_sc, 0, sizeof g_sc);
  rc = bench_scenario_load(EXAMPLE, &g_sc, err, sizeof err);
  if (rc != SCN_OK) fprintf(stderr, "%s\n", err);
  assert_int_equal(rc, SCN_OK);
  assert_string_equal(s->id, "nominal-glide-35");
  assert_int_equal(s->n_requirements, 3);
  assert_string_equal(s->requirements[2], "HUG-REQ-042");
  assert_int_equal(s->expect, SCN_EXPECT_PASS);
  assert_non_null(strstr(s->vehicle, "tests/scenario/data/../../../fixtures/vehicles/hug200.yaml"));
  assert_true(fabs(s->density - 1025.0) < 1e-9);
  assert_true(s->has_seabed && fabs(s->seabed - 1000.0) < 1e-9);
  assert_int_equal(s->n_current, 2);
  assert_true(fabs(s->current[0].north - 0.2 * 1852.0 / 3600.0) < 1e-12);
  assert_true(fabs(s->current[1].depth - 100.0) < 1e-12);
  assert_true(fabs(s->initial_depth - 0.5) < 1e-12);
  assert_true(fabs(s->initial_ballast) < 1e-12);
  assert_false(s->has_shifter);
  assert_int_equal(s->clock, SCN_CLOCK_LOCKSTEP);
  assert_true(fabs(s->duration - 2400.0) < 1e-9);
  assert_true(s->has_seed && s->seed == 42);
  assert_int_equal(s->controller, SCN_CTRL_REFERENCE);
  assert_int_equal(s->mission, SCN_MISSION_GLIDE);
  assert_string_equal(s->args, "--depth 200 --angle 35 --cycles 1");
  assert_int_equal(s->n_events, 2);
  assert_false(s->events[0].has_at);
  assert_int_equal(s->events[0].when.signal, bench_scenario_signal_find("depth_m"));
  assert_int_equal(s->events[0].when.op, SCN_OP_GT);
  assert_true(s->events[0].when.value == 150.0);
  assert_int_equal(s->events[0].action, SCN_ACT_SET);
  assert_int_equal(s->events[0].n_params, 1);
  assert_string_equal(s->events[0].params[0].key, "current_scale");
  assert_true(s->events[0].params[0].value == 1.5);
  assert_true(s->events[1].has_at && s->events[1].at == 1500.0);
  assert_int_equal(s->events[1].action, SCN_ACT_FAULT_ON);
  assert_string_equal(bench_scenario_faults(NULL)[s->events[1].fault], "leak");
  assert_int_equal(s->n_checks, 5);
  assert_int_equal(s->checks[0].kind, SCN_CHECK_MAX);
  assert_true(s->checks[0].lo == 0.0 && s->checks[0].hi == 205.0);
  assert_true(s->checks[0].t0 == 0.0 && s->checks[0].t1 == 2400.0);
  assert_true(s->checks[1].t0 == 200.0 && s->checks[1].t1 == 500.0);
  assert_int_equal(s->checks[1].signal, bench_scenario_signal_find("path_angle_deg"));
  assert_true(fabs(s->checks[2].within - 900.0) < 1e-9);
  assert_int_equal(s->checks[3].kind, SCN_CHECK_TIME_BETWEEN);
  assert_false(s->checks[3].from.is_cond);
  assert_string_equal(s->checks[3].from.event, "leak");
  assert_true(s->checks[3].to.is_cond);
  assert_int_equal(s->checks[3].to.cond.signal, bench_scenario_signal_find("cmd_ballast_cc"));
  assert_true(s->checks[3].to.cond.value == 449.0);
  assert_true(s->checks[3].limit == 5.0);
  assert_true(s->checks[4].t1 == 2400.0);
  (void)DEGR;
}

/* Writes the example with one line replaced (or inserted) into the temp
 * dir; the vehicle path is made absolute. */
static const char *variant(const char *name, const char *find, const char *repl) {
  static char path[512];
  FILE *in = fopen(EXAMPLE, "r"), *out;
  char line[512];
  int done = 0;
  snprintf(path, sizeof path, "%s/%s.yaml", g_dir, name);
  out = fopen(path, "w");
  assert_non_null(in);
  assert_non_null(out);
  while (fgets(line, sizeof line, in) != NULL) {
    if (strncmp(line, "vehicle:", 8) == 0) {
      fprintf(out, "vehicle: %s/fixtures/vehicles/hug200.yaml\n", HUG_SOURCE_DIR);
      continue;
    }
    if (!done && find != NULL && strstr(line, find) != NULL) {
      fputs(repl, out);
      done = 1;
      continue;
    }
    fputs(line, out);
  }
  fclose(in);
  fclose(out);
  assert_true(find == NULL || done);
  return path;
}

static int line_of(const char *file, const char *needle) {
  FILE *f = fopen(file, "r");
  char line[512];
  int n = 0;
  assert_non_null(f);
  while (fgets(line, sizeof line, f) != NULL) {
    n++;
    if (strstr(line, needle) != NULL) {
      fclose(f);
      return n;
    }
  }
  fclose(f);
  fail_msg("'%s' not in %s", needle, file);
  return 0;
}

/* Loads file, expects code, "FILE:LINE:" and field 'field' in the message,
 * and an untouched output. */
static void expect_bad(const char *file, int code, int line, const char *field, const char *also) {
  scn_scenario_t s;
  char err[512], want[600];
  memset(&s, 0xA5, sizeof s);
  int rc = bench_scenario_load(file, &s, err, sizeof err);
  printf("  %s\n", err);
  assert_int_equal(rc, code);
  snprintf(want, sizeof want, "%s:%d:", file, line);
  if (strncmp(err, want, strlen(want)) != 0) fail_msg("want '%s...', got '%s'", want, err);
  if (field != NULL) {
    snprintf(want, sizeof want, "field '%s'", field);
    if (strstr(err, want) == NULL) fail_msg("want %s in '%s'", want, err);
  }
  if (also != NULL && strstr(err, also) == NULL) fail_msg("want '%s' in '%s'", also, err);
  for (size_t i = 0; i < sizeof s; i++)
    if (((unsigned char *)&s)[i] != 0xA5) fail_msg("output changed at byte %zu", i);
}

static void test_good_variant(void **state) {
  char err[512];
  (void)state;
  assert_int_equal(bench_scenario_load(variant("ok", NULL, NULL), &g_sc, err, sizeof err), SCN_OK);
}

static void test_malformed(void **state) {
  const char *f = variant("malformed", "  kind: reference", "  kind: [reference\n");
  (void)state;
  scn_scenario_t s;
  char err[512];
  memset(&s, 0xA5, sizeof s);
  assert_int_equal(bench_scenario_load(f, &s, err, sizeof err), SCN_EPARSE);
  printf("  %s\n", err);
  assert_non_null(strstr(err, f));
  assert_non_null(strstr(err, "YAML syntax error"));
}

static void test_unknown_key(void **state) {
  const char *f = variant("key", "    unit: m\n", "    unit: m\n    colour: red\n");
  (void)state;
  expect_bad(f, SCN_ESCHEMA, line_of(f, "colour"), "checks[0].colour", "unknown key");
  f = variant("key2", "clock: lockstep", "clokc: lockstep\n");
  expect_bad(f, SCN_ESCHEMA, line_of(f, "clokc"), "clokc", "unknown key");
}

static void test_unknown_signal(void **state) {
  const char *f = variant("signal", "signal: path_angle_deg", "    signal: depht_m\n");
  (void)state;
  expect_bad(f, SCN_ESIGNAL, line_of(f, "depht_m"), "checks[1].signal",
             "unknown signal 'depht_m' (did you mean 'depth_m'?)");
  f = variant("cond", "cmd_ballast_cc > 449", "    to_event: \"cmd_balast > 449\"\n");
  expect_bad(f, SCN_ESIGNAL, line_of(f, "cmd_balast"), "checks[3].to_event", NULL);
  f = variant("event", "from_event: leak", "    from_event: leek\n");
  expect_bad(f, SCN_ESIGNAL, line_of(f, "leek"), "checks[3].from_event", "did you mean 'leak'");
}

static void test_bad_unit(void **state) {
  const char *f = variant("unit", "duration:", "duration: {value: 40, unit: furlong}\n");
  (void)state;
  expect_bad(f, SCN_EUNIT, line_of(f, "furlong"), "duration.unit", "unit 'furlong'");
  f = variant("unit2", "unit: deg", "    unit: rad\n");
  expect_bad(f, SCN_EUNIT, line_of(f, "unit: rad"), "checks[1].unit", "'deg'");
}

/* The realtime block: its limits, only with clock realtime, a bad count. */
static void test_realtime_limits(void **state) {
  char err[512];
  (void)state;
  const char *f =
      variant("rt", "clock: lockstep",
              "clock: realtime\nrealtime: {max_overruns: 0.5%, max_latency: {value: 20, "
              "unit: ms}}\n");
  assert_int_equal(bench_scenario_load(f, &g_sc, err, sizeof err), SCN_OK);
  assert_int_equal(g_sc.clock, SCN_CLOCK_REALTIME);
  assert_true(g_sc.has_rt_overruns && g_sc.rt_overruns_percent);
  assert_true(g_sc.rt_overruns == 0.5);
  assert_true(fabs(g_sc.rt_max_latency - 0.020) < 1e-12);
  f = variant("rt2", "clock: lockstep", "clock: realtime\nrealtime: {max_overruns: 12}\n");
  assert_int_equal(bench_scenario_load(f, &g_sc, err, sizeof err), SCN_OK);
  assert_true(g_sc.has_rt_overruns && !g_sc.rt_overruns_percent && g_sc.rt_overruns == 12.0);
  assert_true(g_sc.rt_max_latency == 0.0);
  f = variant("rt3", "clock: lockstep", "clock: lockstep\nrealtime: {max_overruns: 12}\n");
  expect_bad(f, SCN_ESCHEMA, line_of(f, "realtime:"), "realtime", "clock: realtime only");
  f = variant("rt4", "clock: lockstep", "clock: realtime\nrealtime: {max_overruns: 2.5}\n");
  expect_bad(f, SCN_ERANGE, line_of(f, "realtime:"), "realtime.max_overruns",
             "neither a count of overruns");
  f = variant("rt5", "clock: lockstep",
              "clock: realtime\nrealtime: {max_latency: {value: -1, unit: s}}\n");
  expect_bad(f, SCN_ERANGE, line_of(f, "realtime:"), "realtime.max_latency.value",
             "not in (0, 1 h]");
}

static void test_band(void **state) {
  const char *f = variant("band", "band: [0, 205]", "    band: [205, 0]\n");
  (void)state;
  expect_bad(f, SCN_ERANGE, line_of(f, "[205, 0]"), "checks[0].band", "lo is above hi");
}

/* A check's requirement ids: read; each must be one of the scenario's, an
 * identifier, not listed twice; the error at its FILE:LINE. */
static void test_check_requirements(void **state) {
  char err[512];
  (void)state;
  const char *f = variant("creq", "band: [0, 205]",
                          "    band: [0, 205]\n    requirements: [HUG-REQ-010, HUG-REQ-042]\n");
  assert_int_equal(bench_scenario_load(f, &g_sc, err, sizeof err), SCN_OK);
  assert_int_equal(g_sc.checks[0].n_requirements, 2);
  assert_string_equal(g_sc.checks[0].requirements[1], "HUG-REQ-042");
  assert_int_equal(g_sc.checks[1].n_requirements, 0);
  f = variant("creq-unknown", "band: [0, 205]",
              "    band: [0, 205]\n    requirements: [HUG-REQ-010, HUG-REQ-999]\n");
  expect_bad(f, SCN_ECHECK, line_of(f, "HUG-REQ-999"), "checks[0].requirements[1]",
             "not one of the scenario's requirements");
  f = variant("creq-ident", "band: [0, 205]", "    band: [0, 205]\n    requirements: [\"a b\"]\n");
  expect_bad(f, SCN_ESCHEMA, line_of(f, "\"a b\""), "checks[0].requirements[0]",
             "not a requirement id");
  f = variant("creq-twice", "band: [0, 205]",
              "    band: [0, 205]\n    requirements: [HUG-REQ-010, HUG-REQ-010]\n");
  expect_bad(f, SCN_ESCHEMA, line_of(f, "HUG-REQ-010, HUG-REQ-010"), "checks[0].requirements[1]",
             "listed twice");
}

static void test_window(void **state) {
  const char *f = variant("window", "window: [200, 500]", "    window: [200, 5000]\n");
  (void)state;
  expect_bad(f, SCN_ECHECK, line_of(f, "[200, 5000]"), "checks[1].window", "never");
}

static void test_eventually_within(void **state) {
  const char *f = variant("within", "within:", "");
  (void)state;
  expect_bad(f, SCN_ECHECK, line_of(f, "id: reaches-depth"), "checks[2]", "within");
}

static void test_unknown_fault(void **state) {
  const char *f = variant("fault", "fault: leak}",
                          "  - {at: {value: 1500, unit: s}, action: fault_on, fault: lek}\n");
  (void)state;
  expect_bad(f, SCN_ESIGNAL, line_of(f, "fault: lek"), "timeline[1].fault", "unknown fault 'lek'");
}

static void test_missing_vehicle(void **state) {
  char path[512];
  FILE *in = fopen(EXAMPLE, "r"), *out;
  char line[512];
  (void)state;
  snprintf(path, sizeof path, "%s/novehicle.yaml", g_dir);
  out = fopen(path, "w");
  assert_non_null(in);
  assert_non_null(out);
  while (fgets(line, sizeof line, in) != NULL)
    fputs(strncmp(line, "vehicle:", 8) == 0 ? "vehicle: nowhere.yaml\n" : line, out);
  fclose(in);
  fclose(out);
  expect_bad(path, SCN_EIO, line_of(path, "nowhere.yaml"), "vehicle", "nowhere.yaml");
}

static void test_more(void **state) {
  const char *f;
  (void)state;
  f = variant("density", "density:", "  density: {value: 1.025, unit: kg/m^3}\n");
  expect_bad(f, SCN_ERANGE, line_of(f, "1.025"), "environment.density.value", NULL);
  f = variant("seabed", "seabed:", "  seabed: {value: 0.2, unit: m}\n");
  expect_bad(f, SCN_ERANGE, line_of(f, "0.2, unit: m}"), "environment.seabed.value", NULL);
  f = variant("at", "fault: leak}",
              "  - {at: {value: 2, unit: h}, action: fault_on, fault: leak}\n");
  expect_bad(f, SCN_ERANGE, line_of(f, "unit: h}"), "timeline[1].at.value", NULL);
  f = variant("nocontroller", "kind: reference", "  kind: none\n");
  /* mission/args present with kind none */
  expect_bad(f, SCN_ESCHEMA, line_of(f, "mission: glide"), "controller.mission", NULL);
  f = variant("noctl", "mission: glide", "");
  {
    /* no controller: a command signal can never be produced */
    FILE *o;
    char g[600];
    snprintf(g, sizeof g, "%s/noctl2.yaml", g_dir);
    o = fopen(g, "w");
    assert_non_null(o);
    fprintf(o,
            "format: 1\nid: open-loop\ntitle: t\nexpect: pass\n"
            "vehicle: %s/fixtures/vehicles/hug200.yaml\n"
            "environment: {density: {value: 1025, unit: kg/m^3}}\n"
            "initial: {depth: {value: 0, unit: m}, ballast: {value: 100, unit: cc}}\n"
            "clock: lockstep\nduration: {value: 60, unit: s}\ncontroller: {kind: none}\n"
            "checks:\n  - {id: c, kind: at_end, signal: cmd_rpm, band: [0, 1]}\n",
            HUG_SOURCE_DIR);
    fclose(o);
    expect_bad(g, SCN_ECHECK, 12, "checks[0].signal", "can never be evaluated");
  }
  (void)f;
  f = variant("tb", "limit:", "");
  expect_bad(f, SCN_ECHECK, line_of(f, "id: leak-to-surfacing"), "checks[3]", "limit");
  f = variant("missing", "title:", "");
  expect_bad(f, SCN_ESCHEMA, 1, "title", "missing");
  f = variant("enum", "expect: pass", "expect: maybe\n");
  expect_bad(f, SCN_ESCHEMA, line_of(f, "maybe"), "expect", "maybe");
}

/* Numbers with trailing text are refused at their value, not read as the
 * number they start with (15min was 15 s, seed 1.5 was 1). */
static void test_number_junk(void **state) {
  static const struct {
    const char *name, *find, *repl, *at, *field, *what;
  } cases[] = {
      {"min", "duration:", "duration: {value: 15min, unit: s}\n", "15min", "duration.value",
       "not a number"},
      {"abc", "duration:", "duration: {value: 20abc, unit: s}\n", "20abc", "duration.value",
       "not a number"},
      {"underscore", "duration:", "duration: {value: 2_0, unit: s}\n", "2_0", "duration.value",
       "not a number"},
      {"exp", "duration:", "duration: {value: 1e1x, unit: s}\n", "1e1x", "duration.value",
       "not a number"},
      {"band", "band: [0, 205]", "    band: [0, 10abc]\n", "10abc", "checks[0].band[1]",
       "not a number"},
      {"density", "density:", "  density: {value: 0.30abc, unit: kg/m^3}\n", "0.30abc",
       "environment.density.value", "not a number"},
      {"seed", "seed:", "seed: 1.5\n", "1.5", "seed", "not an integer"},
      {"seedjunk", "seed:", "seed: 42x\n", "42x", "seed", "not an integer"},
  };
  (void)state;
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    const char *f = variant(cases[i].name, cases[i].find, cases[i].repl);
    char want[600];
    FILE *in = fopen(f, "r");
    char line[512];
    int n = 0, col = 0;
    assert_non_null(in);
    while (col == 0 && fgets(line, sizeof line, in) != NULL) {
      const char *at = strstr(line, cases[i].at);
      n++;
      if (at != NULL) col = (int)(at - line) + 1;
    }
    fclose(in);
    snprintf(want, sizeof want, "%d:%d: field '%s': %s", n, col, cases[i].field, cases[i].what);
    expect_bad(f, SCN_ESCHEMA, n, cases[i].field, want);
  }
}

/* set's parameters, and the faults', are range-checked at load, at the
 * value (current_north 1e308 ended the run at 1 s; hb_timeout 0 or -5,
 * density 1e308 were dropped; a seabed at -5 or 0 was taken). */
static void test_param_ranges(void **state) {
  static const struct {
    const char *name, *event, *at, *field;
  } cases[] = {
      {"north", "action: set, params: {current_north: 1e308}", "1e308", "current_north"},
      {"hb0", "action: set, params: {hb_timeout: 0}", "0}", "hb_timeout"},
      {"hbneg", "action: set, params: {hb_timeout: -5}", "-5", "hb_timeout"},
      {"dens", "action: set, params: {density: 1e308}", "1e308", "density"},
      {"seabedneg", "action: set, params: {seabed: -5}", "-5", "seabed"},
      {"seabed0", "action: set, params: {seabed: 0}", "0}", "seabed"},
      {"scale", "action: set, params: {current_scale: -1}", "-1", "current_scale"},
      {"rate", "action: fault_on, fault: crc_corruption, params: {rate: 0}", "0}", "rate"},
      {"bias", "action: fault_on, fault: imu_gyro_bias, params: {bias_deg_s: 500}", "500",
       "bias_deg_s"},
      {"dur", "action: fault_on, fault: leak, params: {duration: -1}", "-1", "duration"},
      {"axis", "action: fault_on, fault: imu_gyro_bias, params: {axis: 1.5}", "1.5", "axis"},
  };
  (void)state;
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char repl[300], want[300];
    const char *f;
    int line, col;
    snprintf(repl, sizeof repl, "  - {at: {value: 1500, unit: s}, %s}\n", cases[i].event);
    f = variant(cases[i].name, "fault: leak}", repl);
    line = line_of(f, cases[i].event);
    col = (int)(strstr(repl, cases[i].event) - repl) +
          (int)(strstr(cases[i].event, cases[i].at) - cases[i].event) + 1;
    snprintf(want, sizeof want, ":%d:%d: field 'timeline[1].params.%s': %s ", line, col,
             cases[i].field, cases[i].field);
    expect_bad(f, SCN_ERANGE, line, NULL, want);
  }
}

/* An id names a folder of the record (OUT/ID) and is a word on command
 * lines: ".", "..", a hidden name and an option-like name are refused. */
static void test_id_not_a_path(void **state) {
  static const char *const bad[] = {"..", ".", ".hidden", "-rf", "a/b", ""};
  char line[64], name[32];
  (void)state;
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    snprintf(line, sizeof line, "id: \"%s\"\n", bad[i]);
    snprintf(name, sizeof name, "id%zu", i);
    const char *f = variant(name, "id: ", line);
    expect_bad(f, SCN_ESCHEMA, line_of(f, "id: \""), "id", "is not an identifier");
  }
  assert_true(bench_scenario_is_ident("nominal-glide-35"));
  assert_true(bench_scenario_is_ident("_x.1"));
  assert_false(bench_scenario_is_ident(".."));
  assert_false(bench_scenario_is_ident("-x"));
}

/* Numbers in a file are decimal: libcyaml took "0x10" as 16. */
static void test_decimal_numbers(void **state) {
  (void)state;
  const char *f = variant("hexseed", "seed: ", "seed: 0x10\n");
  expect_bad(f, SCN_ESCHEMA, line_of(f, "seed: 0x10"), "seed", "not an integer: '0x10'");
  f = variant("hexdensity", "density:", "  density: {value: 0x3e8, unit: kg/m^3}\n");
  expect_bad(f, SCN_ESCHEMA, line_of(f, "0x3e8"), NULL, "not a number: '0x3e8'");
  assert_true(bench_yaml_decimal("-1.5e3", 6, BYAML_NUM_REAL));
  assert_true(bench_yaml_decimal(".5", 2, BYAML_NUM_REAL));
  assert_true(bench_yaml_decimal("7.", 2, BYAML_NUM_REAL));
  assert_false(bench_yaml_decimal("1e", 2, BYAML_NUM_REAL));
  assert_false(bench_yaml_decimal("nan", 3, BYAML_NUM_REAL));
  assert_false(bench_yaml_decimal("-1", 2, BYAML_NUM_COUNT));
  assert_true(bench_yaml_decimal("-1", 2, BYAML_NUM_INTEGER));
  assert_false(bench_yaml_decimal("1.0", 3, BYAML_NUM_INTEGER));
  assert_false(bench_yaml_decimal("", 0, BYAML_NUM_COUNT));
}

/* Bytes that are not UTF-8 are reported where they are (they were at 1:1). */
static void test_bad_utf8_position(void **state) {
  char path[512];
  FILE *o;
  (void)state;
  snprintf(path, sizeof path, "%s/utf8.yaml", g_dir);
  o = fopen(path, "w");
  assert_non_null(o);
  fprintf(o, "format: 1\nid: x\ntitle: \"a \xff b\"\n");
  fclose(o);
  expect_bad(path, SCN_EPARSE, 3, NULL, ":3:11: YAML syntax error: invalid leading UTF-8 octet");
}

/* A mission command the runner cannot send is refused at load, at the
 * command's line and column (the runner said only "timeline[1].command"). */
static void test_mission_position(void **state) {
  static const char *const bad[] = {"--heading 400", "--depth abc", "--speed 3", " "};
  (void)state;
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    char repl[200], want[100], name[16];
    const char *f;
    int line;
    snprintf(repl, sizeof repl,
             "  - {at: {value: 1500, unit: s}, action: mission, command: \"%s\"}\n", bad[i]);
    snprintf(name, sizeof name, "mission%zu", i);
    f = variant(name, "fault: leak}", repl);
    line = line_of(f, "action: mission");
    snprintf(want, sizeof want, ":%d:%d: field 'timeline[1].command'", line,
             (int)(strstr(repl, "\"") - repl) + 1);
    expect_bad(f, SCN_ESCHEMA, line, NULL, want);
  }
}

/* The caps of the loaders, each with its own message: the count of keys,
 * of list entries, and the file's size (a file of many keys took
 * quadratic time to refuse). */
/* environment.water: a profile instead of a density, initial.start. */
static void test_water_profile(void **state) {
  (void)state;
  char repl[700], err[512];
  snprintf(repl, sizeof repl, "  water: %s/fixtures/ocean/lake-summer.csv\n", HUG_SOURCE_DIR);
  const char *f = variant("water", "  density: {value: 1025", repl);
  static scn_scenario_t s;
  assert_int_equal(bench_scenario_load(f, &s, err, sizeof err), SCN_OK);
  assert_int_equal(s.n_water, 10);
  /* the lake's at the surface: 997.93 kg/m^3 for its in-situ 22 degC (it
   * was 998.17 while the file's temperatures were read as Conservative) */
  assert_true(s.density > 997.8 && s.density < 998.1);
  assert_non_null(strstr(s.water, "lake-summer.csv"));
  assert_int_equal(s.start_over_ground, 0);
  /* both, neither */
  snprintf(repl, sizeof repl,
           "  density: {value: 1025, unit: kg/m^3}\n  water: %s/fixtures/ocean/lake-summer.csv\n",
           HUG_SOURCE_DIR);
  f = variant("water-both", "  density: {value: 1025", repl);
  expect_bad(f, SCN_ESCHEMA, line_of(f, "water:"), "environment.water", "not both");
  f = variant("water-none", "  density: {value: 1025", "");
  /* (a mapping's own position is that of its first key) */
  expect_bad(f, SCN_ESCHEMA, line_of(f, "environment:") + 1, "environment", "the water is missing");
  /* a profile that does not load: its own FILE:LINE:COL in the message */
  f = variant("water-missing", "  density: {value: 1025", "  water: no-such-profile.csv\n");
  expect_bad(f, SCN_EIO, line_of(f, "water:"), "environment.water", "cannot open");
  char bad[600];
  snprintf(bad, sizeof bad, "%s/bad-profile.csv", g_dir);
  FILE *o = fopen(bad, "w");
  assert_non_null(o);
  fputs("depth_m,temperature_degC,absolute_salinity_g_kg\n0,10,35\n", o);
  fclose(o);
  snprintf(repl, sizeof repl, "  water: %s\n", bad);
  f = variant("water-bad", "  density: {value: 1025", repl);
  expect_bad(f, SCN_EIO, line_of(f, "water:"), "environment.water", "bad-profile.csv:1:9: column");
  /* initial.start */
  f = variant("start", "  depth: {value: 0.5, unit: m}",
              "  depth: {value: 0.5, unit: m}\n  start: over_ground\n");
  assert_int_equal(bench_scenario_load(f, &s, err, sizeof err), SCN_OK);
  assert_int_equal(s.start_over_ground, 1);
  f = variant("start-bad", "  depth: {value: 0.5, unit: m}",
              "  depth: {value: 0.5, unit: m}\n  start: floating\n");
  expect_bad(f, SCN_ESCHEMA, line_of(f, "floating"), "initial.start", "'floating' is not a start");
}

/* The example over the lake's profile, with the line holding find replaced
 * by repl; its path (static). */
static const char *water_variant(const char *name, const char *find, const char *repl) {
  static char path[600];
  char line[512];
  snprintf(path, sizeof path, "%s/%s.yaml", g_dir, name);
  FILE *in = fopen(EXAMPLE, "r"), *out = fopen(path, "w");
  assert_non_null(in);
  assert_non_null(out);
  while (fgets(line, sizeof line, in)) {
    if (!strncmp(line, "vehicle:", 8))
      fprintf(out, "vehicle: %s/fixtures/vehicles/hug200.yaml\n", HUG_SOURCE_DIR);
    else if (strstr(line, "  density: {value: 1025"))
      fprintf(out, "  water: %s/fixtures/ocean/lake-summer.csv\n", HUG_SOURCE_DIR);
    else if (strstr(line, find))
      fputs(repl, out);
    else
      fputs(line, out);
  }
  fclose(in);
  fclose(out);
  return path;
}

/* A density set or a density_change fault over a water profile is refused. */
static void test_water_no_density_change(void **state) {
  (void)state;
  const char *f =
      water_variant("water-density", "params: {current_scale: 1.5}",
                    "  - {when: \"depth_m > 150\", action: set, params: {density: 1010}}\n");
  expect_bad(f, SCN_ECHECK, line_of(f, "density: 1010"), "timeline[0].params.density",
             "over a water profile");
  f = water_variant("water-fault", "action: fault_on, fault: leak",
                    "  - {at: {value: 100, unit: s}, action: fault_on, fault: density_change, "
                    "params: {density: 1010}}\n");
  expect_bad(f, SCN_ECHECK, line_of(f, "density_change"), "timeline[1].fault",
             "density_change over a water profile");
}

static void test_caps(void **state) {
  char path[512], err[512];
  scn_scenario_t s;
  FILE *o;
  (void)state;
  snprintf(path, sizeof path, "%s/keys.yaml", g_dir);
  o = fopen(path, "w");
  assert_non_null(o);
  for (int i = 0; i < 20001; i++)
    fprintf(o, "k%d: 1\n", i);
  fclose(o);
  expect_bad(path, SCN_ESCHEMA, 20001, NULL, "more than 20000 keys: not a scenario file");
  snprintf(path, sizeof path, "%s/list.yaml", g_dir);
  o = fopen(path, "w");
  assert_non_null(o);
  fprintf(o, "format: 1\nrequirements:\n");
  for (int i = 0; i < 20001; i++)
    fprintf(o, "  - r\n");
  fclose(o);
  expect_bad(path, SCN_ESCHEMA, 20003, "requirements", "more than 20000 list entries");
  snprintf(path, sizeof path, "%s/big.yaml", g_dir);
  o = fopen(path, "w");
  assert_non_null(o);
  fprintf(o, "format: 1\n");
  for (int i = 0; i < 70000; i++)
    fprintf(o, "# a comment line\n");
  fclose(o);
  assert_int_equal(bench_scenario_load(path, &s, err, sizeof err), SCN_EIO);
  printf("  %s\n", err);
  assert_non_null(strstr(err, "larger than 1 MiB"));
}

/* A scenario with a bench power supply: the instruments block, a timeline
 * and the checks given (absolute paths). */
static const char *psu_file(const char *name, const char *instr, const char *timeline,
                            const char *checks) {
  static char path[512];
  snprintf(path, sizeof path, "%s/%s.yaml", g_dir, name);
  FILE *o = fopen(path, "w");
  assert_non_null(o);
  fprintf(o,
          "format: 1\nid: psu\ntitle: t\nexpect: pass\n"
          "vehicle: %s/fixtures/vehicles/hug200.yaml\n"
          "environment: {density: {value: 998, unit: kg/m^3}}\n"
          "initial: {depth: {value: 0.5, unit: m}, ballast: {value: 0, unit: cc}}\n"
          "clock: lockstep\nduration: {value: 60, unit: s}\n"
          "controller: {kind: reference, mission: glide}\n"
          "%s%s"
          "checks:\n%s",
          HUG_SOURCE_DIR, instr, timeline,
          checks ? checks : "  - {id: c, kind: at_end, signal: psu_v, band: [0, 60]}\n");
  fclose(o);
  return path;
}

static void test_power_supply(void **state) {
  (void)state;
  char instr[1024], err[512];
  const char *ok_tl =
      "timeline:\n"
      "  - {at: {value: 10, unit: s}, action: brownout, params: {volts: 12, duration: 2}}\n"
      "  - {at: {value: 20, unit: s}, action: power_off, params: {duration: 3}}\n"
      "  - {at: {value: 30, unit: s}, action: power_on}\n"
      "  - {at: {value: 40, unit: s}, action: set_voltage, params: {volts: 28}}\n"
      "  - {at: {value: 50, unit: s}, action: set_current_limit, params: {amps: 1}}\n";
#define INSTR(extra)                                                                               \
  (snprintf(instr, sizeof instr,                                                                   \
            "instruments:\n  power_supply:\n"                                                      \
            "    description: %s/fixtures/instruments/psu-sim.yaml\n%s",                           \
            HUG_SOURCE_DIR, extra),                                                                \
   instr)
  const char *base =
      "    voltage: {value: 24, unit: V}\n    current_limit: {value: 3000, unit: mA}\n";
  char b2[512];
  snprintf(b2, sizeof b2,
           "%s    board_min_voltage: {value: 18, unit: V}\n"
           "    read_period: {value: 250, unit: ms}\n",
           base);
  const char *f = psu_file("psu-ok", INSTR(b2), ok_tl,
                           "  - {id: c, kind: at_end, signal: psu_v, band: [0, 60]}\n"
                           "  - {id: t, kind: time_between, from_event: board_power_off, "
                           "to_event: board_power_on, limit: {value: 5, unit: s}}\n");
  assert_int_equal(bench_scenario_load(f, &g_sc, err, sizeof err), SCN_OK);
  assert_true(g_sc.psu.present);
  assert_true(strstr(g_sc.psu.description, "fixtures/instruments/psu-sim.yaml") != NULL);
  assert_true(fabs(g_sc.psu.voltage - 24.0) < 1e-12);
  assert_true(fabs(g_sc.psu.current_limit - 3.0) < 1e-12);
  assert_true(fabs(g_sc.psu.board_min - 18.0) < 1e-12);
  assert_true(fabs(g_sc.psu.read_period - 0.25) < 1e-12);
  assert_int_equal(g_sc.n_events, 5);
  assert_int_equal(g_sc.events[0].action, SCN_ACT_BROWNOUT);
  assert_int_equal(g_sc.events[4].action, SCN_ACT_SET_CURRENT_LIMIT);
  assert_string_equal(bench_scenario_action_name(SCN_ACT_BROWNOUT), "brownout");
  /* defaults: no board minimum, a reading every 0.1 s */
  f = psu_file("psu-def", INSTR(base), "", NULL);
  assert_int_equal(bench_scenario_load(f, &g_sc, err, sizeof err), SCN_OK);
  assert_true(g_sc.psu.board_min == 0.0 && fabs(g_sc.psu.read_period - 0.1) < 1e-12);

  /* the rating of the description: 60 V, 5 A */
  f = psu_file("psu-70v",
               INSTR("    voltage: {value: 70, unit: V}\n    current_limit: {value: 1, unit: A}\n"),
               "", NULL);
  expect_bad(f, SCN_ERANGE, line_of(f, "value: 70"), "instruments.power_supply.voltage.value",
             "rating");
  f = psu_file("psu-6a",
               INSTR("    voltage: {value: 24, unit: V}\n    current_limit: {value: 6, unit: A}\n"),
               "", NULL);
  expect_bad(f, SCN_ERANGE, line_of(f, "value: 6,"), "instruments.power_supply.current_limit.value",
             NULL);
  f = psu_file(
      "psu-kv",
      INSTR("    voltage: {value: 24, unit: kV}\n    current_limit: {value: 1, unit: A}\n"), "",
      NULL);
  expect_bad(f, SCN_EUNIT, line_of(f, "kV"), "instruments.power_supply.voltage.unit", "V, mV");
  snprintf(b2, sizeof b2, "%s    board_min_voltage: {value: 30, unit: V}\n", base);
  f = psu_file("psu-min", INSTR(b2), "", NULL);
  expect_bad(f, SCN_ERANGE, line_of(f, "value: 30, unit: V"),
             "instruments.power_supply.board_min_voltage.value", NULL);
  /* a description that is not there, or does not load */
  snprintf(instr, sizeof instr, "instruments:\n  power_supply:\n    description: nowhere.yaml\n%s",
           base);
  f = psu_file("psu-nofile", instr, "", NULL);
  expect_bad(f, SCN_EIO, line_of(f, "nowhere"), "instruments.power_supply.description",
             "nowhere.yaml");
  {
    char np[600];
    snprintf(np, sizeof np, "%s/notpsu.yaml", g_dir);
    FILE *o = fopen(np, "w");
    assert_non_null(o);
    fputs("format: 1\nid: a-scenario\ntitle: not a supply\n", o);
    fclose(o);
  }
  snprintf(instr, sizeof instr, "instruments:\n  power_supply:\n    description: notpsu.yaml\n%s",
           base);
  f = psu_file("psu-notpsu", instr, "", NULL);
  expect_bad(f, SCN_ESCHEMA, line_of(f, "description:"), "instruments.power_supply.description",
             "does not load");
  /* timeline: required and known parameters, ranges */
  f = psu_file("psu-bo", INSTR(base),
               "timeline:\n  - {at: {value: 10, unit: s}, action: brownout, params: {volts: 12}}\n",
               NULL);
  expect_bad(f, SCN_ESCHEMA, line_of(f, "brownout"), "timeline[0].action", "volts duration");
  f = psu_file("psu-bo80", INSTR(base),
               "timeline:\n  - {at: {value: 10, unit: s}, action: brownout, params: {volts: 80, "
               "duration: 1}}\n",
               NULL);
  expect_bad(f, SCN_ERANGE, line_of(f, "brownout"), "timeline[0].params.volts", "[0, 60]");
  f = psu_file(
      "psu-voltz", INSTR(base),
      "timeline:\n  - {at: {value: 10, unit: s}, action: set_voltage, params: {voltz: 12}}\n",
      NULL);
  expect_bad(f, SCN_ESIGNAL, line_of(f, "voltz"), "timeline[0].params.voltz", "known: volts");
  f = psu_file(
      "psu-on", INSTR(base),
      "timeline:\n  - {at: {value: 10, unit: s}, action: power_on, params: {duration: 1}}\n", NULL);
  expect_bad(f, SCN_ESIGNAL, line_of(f, "power_on"), "timeline[0].params.duration",
             "takes no parameters");
  f = psu_file(
      "psu-long", INSTR(base),
      "timeline:\n  - {at: {value: 10, unit: s}, action: power_off, params: {duration: 100}}\n",
      NULL);
  expect_bad(f, SCN_ERANGE, line_of(f, "power_off"), "timeline[0].params.duration", NULL);
  /* no supply: its actions, signals and events can never happen */
  f = psu_file("psu-none", "", "timeline:\n  - {at: {value: 10, unit: s}, action: power_off}\n",
               "  - {id: c, kind: at_end, signal: depth_m, band: [0, 60]}\n");
  expect_bad(f, SCN_ECHECK, line_of(f, "power_off"), "timeline[0].action", "power supply");
  f = psu_file("psu-nosig", "", "", NULL);
  expect_bad(f, SCN_ECHECK, line_of(f, "psu_v"), "checks[0].signal", "power supply");
  f = psu_file("psu-noev", "", "",
               "  - {id: t, kind: time_between, from_event: board_power_off, to_event: "
               "board_power_on, limit: {value: 5, unit: s}}\n");
  expect_bad(f, SCN_ECHECK, line_of(f, "board_power_off"), "checks[0].from_event", "power supply");
#undef INSTR
}

/* A path in a scenario cannot leave the scenario's project, the bench's
 * fixtures, the home and the working directory: "..", an absolute path
 * elsewhere and a symbolic link out are refused before anything is read. */
static void test_paths_stay_inside(void **state) {
  (void)state;
  char link[600], f[600];
  snprintf(link, sizeof link, "%s/out.yaml", g_dir);
  unlink(link);
  assert_int_equal(symlink("/etc/passwd", link), 0);
  const char *bad[] = {"../../../../../../../../etc/passwd", "/etc/hostname", "out.yaml"};
  for (int i = 0; i < 3; i++) {
    char line[300];
    snprintf(line, sizeof line, "vehicle: %s\n", bad[i]);
    snprintf(f, sizeof f, "%s", variant("escape", NULL, NULL));
    /* variant() rewrites the vehicle line; put the escaping one back */
    FILE *in = fopen(f, "r");
    assert_non_null(in);
    static char text[1 << 16];
    size_t n = fread(text, 1, sizeof text - 1, in);
    fclose(in);
    text[n] = '\0';
    char *v = strstr(text, "vehicle: ");
    assert_non_null(v);
    char *end = strchr(v, '\n');
    FILE *out = fopen(f, "w");
    assert_non_null(out);
    fprintf(out, "%.*s%s%s", (int)(v - text), text, line, end + 1);
    fclose(out);
    expect_bad(f, SCN_ESCHEMA, line_of(f, "vehicle:"), "vehicle", "outside the scenario's project");
  }
  /* inside: the shipped vehicle by an absolute path (the bench's fixtures) */
  assert_int_equal(bench_scenario_load(variant("inside", NULL, NULL), &g_sc, f, sizeof f), SCN_OK);
  unlink(link);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_example),
      cmocka_unit_test(test_number_junk),
      cmocka_unit_test(test_caps),
      cmocka_unit_test(test_water_profile),
      cmocka_unit_test(test_water_no_density_change),
      cmocka_unit_test(test_mission_position),
      cmocka_unit_test(test_bad_utf8_position),
      cmocka_unit_test(test_param_ranges),
      cmocka_unit_test(test_good_variant),
      cmocka_unit_test(test_malformed),
      cmocka_unit_test(test_unknown_key),
      cmocka_unit_test(test_unknown_signal),
      cmocka_unit_test(test_bad_unit),
      cmocka_unit_test(test_band),
      cmocka_unit_test(test_check_requirements),
      cmocka_unit_test(test_realtime_limits),
      cmocka_unit_test(test_window),
      cmocka_unit_test(test_eventually_within),
      cmocka_unit_test(test_unknown_fault),
      cmocka_unit_test(test_missing_vehicle),
      cmocka_unit_test(test_more),
      cmocka_unit_test(test_power_supply),
      cmocka_unit_test(test_paths_stay_inside),
      cmocka_unit_test(test_id_not_a_path),
      cmocka_unit_test(test_decimal_numbers),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
