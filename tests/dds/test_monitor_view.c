/* hugbench monitor's layouts (bench/cli/src/monitor_view.h), without DDS:
 * the screen fits every width from 20 to 400 columns and the terminal's
 * height with the longest values a run can send; a wider terminal takes
 * fewer lines; fault bits, controller modes and states are shown by name;
 * the plain line is key=value on one line; the --list table; the warning
 * line of a shared domain; strings from DDS with escape sequences, control
 * characters and bytes that are not UTF-8 never reach the terminal. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "hug/bench_fault.h"
#include "monitor_view.h"

static mv_view_t g_w;
static mv_screen_t g_scr;

/* A view with every section, long strings and wide numbers. */
static void full_view(mv_view_t *w, int nv) {
  memset(w, 0, sizeof *w);
  w->have_state = w->have_sens = w->have_act = w->have_status = 1;
  snprintf(w->run, sizeof w->run, "%s",
           "a-scenario-id-of-forty-characters-long-x-20261224T013811Z-4194303");
  snprintf(w->scenario, sizeof w->scenario, "%s", "a-scenario-id-of-forty-characters-long-x");
  memset(w->title, 'T', sizeof w->title - 1);
  snprintf(w->clock, sizeof w->clock, "realtime");
  snprintf(w->ifname, sizeof w->ifname, "can0");
  snprintf(w->faults, sizeof w->faults, "%s",
           "depth_sensor_loss,imu_stuck,dvl_dropout,flood_the_bus_with_frames,leak,rudder_stuck");
  w->bs = (hugbench_BenchStatus){.run_state = 1,
                                 .t = 123456.7,
                                 .duration = 604800,
                                 .step = 0.001,
                                 .start_time = 1766540291.0,
                                 .cycles = 18446744073709551615u,
                                 .cycles_late = 18446744073709551615u,
                                 .latency_p50 = 12e-6,
                                 .latency_p99 = 0.5,
                                 .latency_max = 3600.0,
                                 .overruns = 18446744073709551615u,
                                 .can_tx = 18446744073709551615u,
                                 .can_rx = 18446744073709551615u,
                                 .can_rx_rejected = 18446744073709551615u,
                                 .can_tx_errors = 18446744073709551615u,
                                 .faults_active = 0xFFFFFFFFu,
                                 .checks = 64,
                                 .checks_passed = 60,
                                 .checks_failed = 3,
                                 .checks_pending = 1,
                                 .dds_dropped = 99999999,
                                 .can_controller = 2,
                                 .can_state = 2,
                                 .can_bitrate = 1000000,
                                 .can_tx_error_counter = 65535,
                                 .can_rx_error_counter = 65535,
                                 .can_bus_off = 4294967295u,
                                 .can_error_passive = 4294967295u,
                                 .can_restarts = 4294967295u};
  w->st = (hugbench_VehicleState){.t = 123456.7,
                                  .depth = -12345.678,
                                  .altitude = 99999.9,
                                  .pitch = -1.5,
                                  .roll = 3.1,
                                  .yaw = -0.0001,
                                  .speed = 1234.5,
                                  .alpha = 3.14,
                                  .path_angle = -1.57,
                                  .horizontal_speed = -999.9,
                                  .vertical_speed = 999.9};
  w->ac = (hugbench_Actuators){.ballast = -4.5e-4,
                               .ballast_cmd = 1.0,
                               .shifter = -0.1,
                               .shifter_cmd = 99.0,
                               .rudder = 0.5,
                               .rudder_cmd = -0.5,
                               .rpm = 123456,
                               .rpm_cmd = -123456,
                               .ctrl_mode = 5,
                               .ctrl_state = 130,
                               .ctrl_faults = 0xFF,
                               .battery_voltage = 29.6,
                               .battery_current = 1234.5,
                               .battery_energy = 1e12,
                               .leak = 1,
                               .watchdog = 1};
  w->se = (hugbench_Sensors){.depth = 200.5,
                             .imu_heading = 6.2,
                             .imu_pitch = -0.6,
                             .water_temperature = -2.5,
                             .dvl_valid = 1,
                             .dvl_altitude = 12.5};
  w->nv = nv;
  for (int i = 0; i < nv; i++) {
    mv_verdict_t *v = &w->v[i];
    snprintf(v->id, sizeof v->id, "check-%02d-with-a-rather-long-name-that-goes-on-and-on-x", i);
    snprintf(v->unit, sizeof v->unit, "m/s^2");
    v->result = i % 3;
    v->lo = -1.2345678e300;
    v->hi = 1e-300;
    v->actual = -1.2345678e-300;
    v->t = i == 5 ? -1 : 604800.0;
  }
}

static int has_line(const mv_screen_t *s, const char *needle) {
  for (int i = 0; i < s->n; i++)
    if (strstr(s->line[i], needle)) return 1;
  return 0;
}

static void test_fits_every_width(void **state) {
  (void)state;
  full_view(&g_w, DDSPUB_MAX_VERDICTS);
  g_w.n_runs = 3;
  for (int cols = 1; cols <= 420; cols++) {
    mv_layout(&g_w, cols, 0, &g_scr);
    const int w = cols < MV_MIN_COLS ? MV_MIN_COLS : cols > MV_MAX_COLS ? MV_MAX_COLS : cols;
    assert_int_equal(g_scr.width, w);
    assert_true(g_scr.n > 10);
    for (int i = 0; i < g_scr.n; i++) {
      if ((int)strlen(g_scr.line[i]) > w)
        fprintf(stderr, "%d columns, line %d: %s\n", cols, i, g_scr.line[i]);
      assert_true((int)strlen(g_scr.line[i]) <= w);
      assert_null(strchr(g_scr.line[i], '\033'));
    }
    /* no limit on the height: every check has its row (narrower than 40
     * columns, the sections alone may fill MV_MAX_LINES) */
    if (w >= 40) assert_true(has_line(&g_scr, "check-63-"));
  }
}

static void test_fits_the_height(void **state) {
  (void)state;
  full_view(&g_w, DDSPUB_MAX_VERDICTS);
  for (int rows = 2; rows <= 100; rows++) {
    mv_layout(&g_w, 80, rows, &g_scr);
    assert_true(g_scr.n <= rows - 1 || (rows == 2 && g_scr.n == 1));
  }
  mv_layout(&g_w, 80, 40, &g_scr);
  assert_int_equal(g_scr.n, 39);
  assert_true(has_line(&g_scr, "more checks"));
  mv_layout(&g_w, 80, 200, &g_scr);
  assert_false(has_line(&g_scr, "more checks"));
}

static void test_wider_takes_fewer_lines(void **state) {
  (void)state;
  full_view(&g_w, 4);
  mv_layout(&g_w, 80, 0, &g_scr);
  int n80 = g_scr.n, longest = 0;
  mv_layout(&g_w, 132, 0, &g_scr);
  for (int i = 0; i < g_scr.n; i++)
    if ((int)strlen(g_scr.line[i]) > longest) longest = (int)strlen(g_scr.line[i]);
  assert_true(g_scr.n < n80);
  assert_true(longest > 80); /* it uses the room */
  mv_layout(&g_w, 200, 0, &g_scr);
  assert_true(g_scr.n <= n80 - 8);
}

static void test_names(void **state) {
  (void)state;
  char b[256];
  assert_string_equal(mv_ctrl_faults(0, ", ", b, sizeof b), "none");
  assert_string_equal(mv_ctrl_faults(0x03, ", ", b, sizeof b), "leak, depth sensor lost");
  assert_string_equal(mv_ctrl_faults(0x48, ",", b, sizeof b), "bench heartbeat lost,bit 6");
  assert_string_equal(mv_ctrl_mode(1, b, sizeof b), "glide");
  assert_string_equal(mv_ctrl_mode(9, b, sizeof b), "9");
  assert_string_equal(mv_ctrl_state(130, b, sizeof b), "turn at depth (fault)");
  assert_string_equal(mv_fault_kinds(0, ", ", b, sizeof b), "none");
  assert_string_equal(
      mv_fault_kinds(1u << BENCH_FAULT_STUCK | 1u << BENCH_FAULT_LEAK, ", ", b, sizeof b),
      "stuck, leak");
  assert_string_equal(mv_fault_kinds(1u, ", ", b, sizeof b), "kind 0");
  assert_string_equal(mv_utc(0, b, sizeof b), "?");
  assert_string_equal(mv_utc(1766540291.0, b, sizeof b), "2025-12-24 01:38:11");
  /* on the screen */
  full_view(&g_w, 0);
  g_w.ac.ctrl_faults = 0x05;
  g_w.ac.ctrl_state = 1;
  g_w.bs.faults_active = 1u << BENCH_FAULT_OFFSET | 1u << BENCH_FAULT_DROPOUT;
  snprintf(g_w.faults, sizeof g_w.faults, "depth_offset,dvl_loss");
  mv_layout(&g_w, 132, 0, &g_scr);
  assert_true(has_line(&g_scr, "faults leak, max depth"));
  assert_true(has_line(&g_scr, "state descend"));
  assert_true(has_line(&g_scr, "mode abort"));
  assert_true(has_line(&g_scr, "active depth_offset, dvl_loss"));
  assert_true(has_line(&g_scr, "kinds offset, dropout"));
  assert_true(has_line(&g_scr, "started 2025-12-24 01:38:11 UTC"));
}

static void test_plain(void **state) {
  (void)state;
  char b[1024];
  full_view(&g_w, 1);
  g_w.ac.ctrl_state = 2;
  g_w.ac.ctrl_faults = 0x11;
  mv_plain_status(&g_w, b, sizeof b);
  assert_null(strchr(b, '\n'));
  assert_null(strchr(b, '\033'));
  assert_true(strncmp(b, "t=123456.7 run=running depth=-12345.68 ", 39) == 0);
  assert_non_null(strstr(b, " heading=0.0 "));
  assert_non_null(strstr(b, " state=\"turn at depth\" "));
  assert_non_null(strstr(b, " ctl_faults=\"leak,bad frames\" "));
  assert_non_null(strstr(b, " pass=60 fail=3 pending=1"));
  mv_plain_verdict(&g_w.v[0], b, sizeof b);
  assert_string_equal(b, "check check-00-with-a-rather-long-name-that-goes-on-and-on-x FAIL actual "
                         "-1.235e-300 m/s^2, band [-1.23457e+300, 1e-300], at 604800.0 s");
  mv_plain_header(&g_w, b, sizeof b);
  assert_non_null(strstr(b, "started 2025-12-24 01:38:11 UTC, duration 604800 s"));
}

static void test_runs(void **state) {
  (void)state;
  static mv_runs_t rs;
  memset(&rs, 0, sizeof rs);
  char a[] = "b-20261224T020000Z-2", sa[] = "b", none[] = "", b[] = "a-20261224T010000Z-1",
       sb[] = "a";
  assert_int_equal(mv_runs_note(&rs, a), 1);
  assert_int_equal(mv_runs_note(&rs, a), 0);
  assert_int_equal(mv_runs_note(&rs, ""), 0);
  hugbench_BenchStatus s = {.run_id = a,
                            .scenario_id = sa,
                            .scenario_title = none,
                            .clock = none,
                            .can_interface = none,
                            .faults = none,
                            .run_state = 1,
                            .t = 5,
                            .duration = 60,
                            .start_time = 1766541600.0};
  assert_int_equal(mv_runs_status(&rs, &s), 0);
  s.run_id = b;
  s.scenario_id = sb;
  s.run_state = 3;
  s.start_time = 1766538000.0;
  assert_int_equal(mv_runs_status(&rs, &s), 1);
  char c[] = "c-no-status";
  mv_runs_note(&rs, c);
  char out[1024] = "";
  FILE *f = fmemopen(out, sizeof out, "w");
  mv_runs_print(f, &rs);
  fclose(f);
  /* by start time; the runs without a status (start 0) first */
  const char *pc = strstr(out, "c-no-status"), *pa = strstr(out, "a-2026"),
             *pb = strstr(out, "b-2026");
  assert_true(strncmp(out, "RUN ID", 6) == 0);
  assert_true(pc && pa && pb && pc < pa && pa < pb);
  assert_non_null(strstr(out, "a-20261224T010000Z-1  a         2025-12-24 01:00:00  ended\n"));
  assert_non_null(strstr(out, "2025-12-24 02:00:00  running, t 5.0 of 60 s\n"));
  assert_non_null(
      strstr(out, "c-no-status           ?         ?                    ? (no status heard)\n"));
  for (int i = 0; i < MV_MAX_RUNS + 3; i++) {
    char id[32];
    snprintf(id, sizeof id, "r%d", i);
    mv_runs_note(&rs, id);
  }
  assert_int_equal(rs.n, MV_MAX_RUNS);
  assert_int_equal(rs.overflow, 6);
}

static void test_shared_domain(void **state) {
  (void)state;
  full_view(&g_w, 0);
  mv_layout(&g_w, 80, 0, &g_scr);
  assert_false(has_line(&g_scr, "publish on this domain"));
  g_w.n_runs = 2;
  mv_layout(&g_w, 80, 0, &g_scr);
  assert_true(has_line(&g_scr, "2 publish on this domain"));
  assert_true(has_line(&g_scr, "following the first heard"));
  assert_true(has_line(&g_scr, "--run ID picks one"));
  g_w.picked = 1;
  mv_layout(&g_w, 80, 0, &g_scr);
  assert_true(has_line(&g_scr, "the others are ignored (--run)"));
}

/* 1 when s is valid UTF-8 with no control character. */
static int shows_clean(const char *s) {
  const unsigned char *p = (const unsigned char *)s;
  while (*p) {
    if (*p < 0x20 || *p == 0x7F) return 0;
    size_t len = *p < 0x80             ? 1
                 : (*p & 0xE0) == 0xC0 ? 2
                 : (*p & 0xF0) == 0xE0 ? 3
                 : (*p & 0xF8) == 0xF0 ? 4
                                       : 0;
    if (!len) return 0;
    for (size_t i = 1; i < len; i++)
      if ((p[i] & 0xC0) != 0x80) return 0;
    if (p[0] == 0xC2 && p[1] < 0xA0) return 0; /* C1 */
    p += len;
  }
  return 1;
}

/* Strings from DDS are anybody's: escape sequences, C1 controls, bytes
 * that are not UTF-8 are shown as '?', never sent to the terminal; UTF-8
 * text stays, and a line is never cut inside a character. */
static void test_hostile_strings(void **state) {
  (void)state;
  char b[64];
  mv_clean(b, sizeof b,
           "a\033[2Jb\x9b"
           "1;1H\xc2\x9b"
           "c\xff\xfe\x80"
           "35\xc2\xb0 \xe2\x82\xac\x7f\t\n");
  assert_string_equal(b, "a?[2Jb?1;1H?c??35\xc2\xb0 \xe2\x82\xac???");
  mv_clean(b, 4, "ab\xc2\xb0");
  assert_string_equal(b, "ab");
  mv_clean(b, sizeof b, NULL);
  assert_string_equal(b, "");
  char id[] = "run\033]0;pwned\007-1", scn[] = "s\033[31m",
       title[] =
           "Gl\xc3\xa9"
           "de \xc3\xa0 35\xc2\xb0 \xe2\x80\x94 \xe6\xb7\xb1\xe5\xba\xa6\xe6\xb7\xb1\xe5\xba\xa6"
           "\xe6\xb7\xb1\xe5\xba\xa6\xe6\xb7\xb1\xe5\xba\xa6\xe6\xb7\xb1\xe5\xba\xa6\xe6\xb7\xb1"
           "\xe5\xba\xa6"
           "\xe6\xb7\xb1\xe5\xba\xa6\xe6\xb7\xb1\xe5\xba\xa6\xe6\xb7\xb1\xe5\xba\xa6\xe6\xb7\xb1"
           "\xe5\xba\xa6"
           "\xe6\xb7\xb1\xe5\xba\xa6\xe6\xb7\xb1\xe5\xba\xa6\xe6\xb7\xb1\xe5\xba\xa6\xe6\xb7\xb1"
           "\xe5\xba\xa6",
       clk[] = "lock\rstep", ifn[] = "can0\b", flt[] = "leak,\033[Hx,\xc3\xa9t\xc3\xa9",
       cid[] = "\xe6\xb7\xb1\xe5\xba\xa6-max-"
               "\xe6\xb7\xb1\xe5\xba\xa6\xe6\xb7\xb1\xe5\xba\xa6\xe6\xb7\xb1\xe5\xba\xa6"
               "\xe6\xb7\xb1\xe5\xba\xa6\xe6\xb7\xb1\xe5\xba\xa6\xe6\xb7\xb1\xe5\xba\xa6\033[2J",
       unit[] = "\xc2\xb5m\033";
  full_view(&g_w, 0);
  hugbench_BenchStatus st = {.run_id = id,
                             .scenario_id = scn,
                             .scenario_title = title,
                             .clock = clk,
                             .can_interface = ifn,
                             .faults = flt,
                             .run_state = 1,
                             .t = 1,
                             .duration = 10};
  mv_take_status(&g_w, &st);
  hugbench_Verdict v = {.run_id = id, .check_id = cid, .result = 1, .t = 1, .unit = unit};
  int changed;
  assert_int_equal(mv_take_verdict(&g_w, &v, &changed), 0);
  for (int cols = 20; cols <= 200; cols++) {
    mv_layout(&g_w, cols, 0, &g_scr);
    for (int i = 0; i < g_scr.n; i++) {
      if (!shows_clean(g_scr.line[i])) fprintf(stderr, "%d columns: %s\n", cols, g_scr.line[i]);
      assert_true(shows_clean(g_scr.line[i]));
      assert_true((int)strlen(g_scr.line[i]) <= cols); /* bytes: no fewer than columns */
    }
  }
  assert_true(has_line(&g_scr, "run run?]0;pwned?-1  s?[31m: Gl\xc3\xa9"
                               "de"));
  char line[1024];
  mv_plain_header(&g_w, line, sizeof line);
  assert_true(shows_clean(line));
  mv_plain_status(&g_w, line, sizeof line);
  assert_true(shows_clean(line));
  mv_plain_verdict(&g_w.v[0], line, sizeof line);
  assert_true(shows_clean(line));
  static mv_runs_t rs;
  memset(&rs, 0, sizeof rs);
  mv_runs_status(&rs, &st);
  char out[1024] = "";
  FILE *f = fmemopen(out, sizeof out, "w");
  mv_runs_print(f, &rs);
  fclose(f);
  for (char *l = strtok(out, "\n"); l; l = strtok(NULL, "\n"))
    assert_true(shows_clean(l));
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_fits_every_width),
                                     cmocka_unit_test(test_fits_the_height),
                                     cmocka_unit_test(test_wider_takes_fewer_lines),
                                     cmocka_unit_test(test_names),
                                     cmocka_unit_test(test_plain),
                                     cmocka_unit_test(test_runs),
                                     cmocka_unit_test(test_shared_domain),
                                     cmocka_unit_test(test_hostile_strings)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
