/* bench/run's stages one at a time, as a library: the options' defaults
 * and what they own, a scenario's options (two at once), the checks of
 * bench_session_validate() with the error in the caller's buffer (and nothing on
 * the log), the lock of a run directory, the names of the outcomes. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../test_support.h"
#include "hug/bench_scenario.h"
#include "hug/bench_session.h"
#include "test_support_run.h"

#define SCN_DIR HUG_SOURCE_DIR "/fixtures/scenarios/"

/* The defaults: the strings the options own are theirs; no stream, no
 * stop token, no outcome code (a library prints nothing unless told). */
static void test_defaults(void **state) {
  (void)state;
  bench_session_opts_t o;
  memset(&o, 0x5a, sizeof o);
  bench_session_opts_default(&o);
  assert_string_equal(o.mb_host, "127.0.0.1");
  assert_string_equal(o.mb_rtu, "");
  assert_string_equal(o.controller_cmd, "");
  assert_int_equal(o.mb_port, 1502);
  assert_null(o.log);
  assert_null(o.console);
  assert_null(o.stop);
  assert_null(o.code);
  /* a copy is a second set: changing it leaves the first as it was */
  bench_session_opts_t p = o;
  snprintf(p.mb_host, sizeof p.mb_host, "%s", "10.1.2.3");
  snprintf(p.controller_cmd, sizeof p.controller_cmd, "%s", "board --fast");
  assert_string_equal(o.mb_host, "127.0.0.1");
  assert_string_equal(o.controller_cmd, "");
}

/* Two scenarios' options held at once: each keeps its own controller
 * command (it was one buffer for the process, the second overwrote the
 * first's). */
static void test_two_scenarios(void **state) {
  (void)state;
  static scn_scenario_t glide, thruster;
  static bench_session_opts_t a, b;
  char err[1024];
  const char *pg = SCN_DIR "nominal-glide-35.yaml", *pt = SCN_DIR "thruster-only.yaml";
  if (bench_scenario_load(pg, &glide, err, sizeof err) != 0) fail_msg("%s", err);
  if (bench_scenario_load(pt, &thruster, err, sizeof err) != 0) fail_msg("%s", err);
  assert_int_equal(
      bench_session_opts_from_scenario(&a, &glide, pg, "out-a", "vcan7", err, sizeof err), 0);
  assert_int_equal(
      bench_session_opts_from_scenario(&b, &thruster, pt, "out-b", "vcan8", err, sizeof err), 0);
  assert_int_equal(a.ctrl, SES_CTRL_PROCESS);
  assert_int_equal(b.ctrl, SES_CTRL_PROCESS);
  assert_non_null(strstr(a.controller_cmd, " --mission glide --depth 200 --angle 35"));
  assert_non_null(strstr(b.controller_cmd, " --mission thruster --depth 20 --rpm 500"));
  assert_string_equal(a.ifname, "vcan7");
  assert_string_equal(b.ifname, "vcan8");
  assert_string_equal(a.out, "out-a");
  /* on the in-process bus: the reference controller in process, no command */
  assert_int_equal(bench_session_opts_from_scenario(&a, &glide, pg, "out-a", NULL, err, sizeof err),
                   0);
  assert_int_equal(a.ctrl, SES_CTRL_INPROC);
  assert_int_equal(a.bus, SES_BUS_MEMORY);
  assert_string_equal(a.controller_cmd, "");
  assert_null(a.console); /* a scenario run is quiet */
}

/* bench_session_validate(): the error in the caller's buffer with its status, and
 * nothing on the log (the log is for what happens during a run). */
static void test_validate_errors(void **state) {
  (void)state;
  static bench_session_opts_t o;
  char err[SES_ERR_MAX], logbuf[4096] = "";
  FILE *log = fmemopen(logbuf, sizeof logbuf, "w");
  assert_non_null(log);
  bench_session_opts_default(&o);
  o.log = log;
  o.vehicle = HUG_FILE;
  o.dds = 0;
  assert_int_equal(bench_session_validate(&o, err, sizeof err), SES_OK);
  assert_string_equal(err, "");

  o.vehicle = HUG_SOURCE_DIR "/fixtures/vehicles/no-such-vehicle.yaml";
  assert_int_equal(bench_session_validate(&o, err, sizeof err), SES_EINPUT);
  assert_non_null(strstr(err, "no-such-vehicle.yaml"));

  o.vehicle = HUG_FILE;
  o.ballast = 1.0; /* 1 m^3: far outside the buoyancy engine */
  assert_int_equal(bench_session_validate(&o, err, sizeof err), SES_EOPTS);
  assert_non_null(strstr(err, "--ballast 1e+06 cc is outside"));
  o.ballast = 450e-6;

  static char longdir[SES_OUT_MAX + 2];
  memset(longdir, 'd', sizeof longdir - 1);
  o.out = longdir;
  assert_int_equal(bench_session_validate(&o, err, sizeof err), SES_EOPTS);
  assert_non_null(strstr(err, "the run directory's path is too long"));
  /* a buffer too small for the message: cut, terminated; none at all: fine */
  char tiny[8];
  assert_int_equal(bench_session_validate(&o, tiny, sizeof tiny), SES_EOPTS);
  assert_int_equal(strlen(tiny), sizeof tiny - 1);
  assert_int_equal(bench_session_validate(&o, NULL, 0), SES_EOPTS);

  fclose(log);
  assert_string_equal(logbuf, "");
}

/* The lock of a run directory: a second holder is refused, in the same
 * process too, with the reason in the caller's buffer; free again once
 * the first descriptor is closed. */
static void test_lock_dir(void **state) {
  (void)state;
  char dir[512], err[SES_ERR_MAX];
  assert_int_equal(run_tmpdir(dir, sizeof dir), 0);
  int a = bench_session_lock_dir(dir, err, sizeof err);
  assert_true(a >= 0);
  int b = bench_session_lock_dir(dir, err, sizeof err);
  assert_int_equal(b, -2);
  assert_non_null(strstr(err, "is in use by another hugbench (pid "));
  assert_non_null(strstr(err, SES_LOCK_FILE " is locked"));
  assert_int_equal(bench_session_lock_dir(dir, NULL, 0), -2);
  close(a);
  b = bench_session_lock_dir(dir, err, sizeof err);
  assert_true(b >= 0);
  close(b);
  char missing[600];
  snprintf(missing, sizeof missing, "%s/no/such/folder", dir);
  assert_int_equal(bench_session_lock_dir(missing, err, sizeof err), -1);
  assert_non_null(strstr(err, "cannot create: "));
}

/* Every outcome has a name of its own. */
static void test_strerror(void **state) {
  (void)state;
  const int codes[] = {SES_OK,       SES_EFAIL,  SES_EOPTS,       SES_EINPUT,      SES_EOUTPUT,
                       SES_ERECORD,  SES_ECAN,   SES_EINSTRUMENT, SES_ECONTROLLER, SES_ENOTRT,
                       SES_ENOTDONE, SES_ENOMEM, SES_EINTR};
  const size_t n = sizeof codes / sizeof codes[0];
  for (size_t i = 0; i < n; i++) {
    assert_string_not_equal(bench_session_strerror(codes[i]), "unknown status");
    for (size_t j = 0; j < i; j++) {
      assert_int_not_equal(codes[i], codes[j]);
      assert_string_not_equal(bench_session_strerror(codes[i]), bench_session_strerror(codes[j]));
    }
  }
  assert_string_equal(bench_session_strerror(-99), "unknown status");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_defaults),        cmocka_unit_test(test_two_scenarios),
      cmocka_unit_test(test_validate_errors), cmocka_unit_test(test_lock_dir),
      cmocka_unit_test(test_strerror),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
