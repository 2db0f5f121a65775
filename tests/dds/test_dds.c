/* The DDS publisher and subscriber over loopback (CYCLONEDDS_URI pins
 * Cyclone to lo): a sample goes through with its values, in both namings;
 * a late reader gets the latest status and every verdict; a configuration
 * Cyclone refuses is an error that names it; the standard ROS 2 messages
 * in ROS conventions; one publisher in both namings.  Each test uses a domain of
 * its own, so that other tests' runs cannot cross. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "hug/ddspub.h"

static ddspub_take_t g_take;

static ddspub_opts_t opts(int domain, ddspub_naming_t naming) {
  ddspub_opts_t o;
  ddspub_opts_default(&o);
  o.domain = domain;
  o.naming = naming;
  return o;
}

/* Writes a state sample every 50 ms until the subscriber has one (at most
 * 10 s: discovery on loopback takes a fraction of a second). */
static int state_through(ddspub_t *p, ddspub_sub_t *s, hugbench_VehicleState *in,
                         hugbench_VehicleState *out) {
  for (int i = 0; i < 200; i++) {
    in->t = 0.05 * i;
    assert_int_equal(ddspub_write_state(p, in), DDSPUB_OK);
    int n = ddspub_sub_poll(s, 0.05, &g_take);
    assert_true(n >= 0);
    if (g_take.have_state) {
      *out = g_take.state;
      return 1;
    }
  }
  return 0;
}

static void roundtrip(ddspub_naming_t naming, int domain) {
  char err[256];
  ddspub_opts_t o = opts(domain, naming);
  ddspub_t *p;
  ddspub_sub_t *s;
  assert_int_equal(ddspub_open(&p, &o, err, sizeof err), DDSPUB_OK);
  assert_int_equal(ddspub_sub_open(&s, &o, err, sizeof err), DDSPUB_OK);
  char id[] = "run-42";
  hugbench_VehicleState in = {.run_id = id,
                              .north = 12.5,
                              .east = -3.25,
                              .depth = 187.125,
                              .roll = 0.01,
                              .pitch = -0.52,
                              .yaw = 1.5707963,
                              .u = 0.78,
                              .speed = 0.95,
                              .alpha = 0.0909,
                              .path_angle = -0.6109,
                              .horizontal_speed = 0.78,
                              .vertical_speed = 0.546,
                              .altitude = 812.875,
                              .submerged = 1.0};
  hugbench_VehicleState out = {0};
  assert_true(state_through(p, s, &in, &out));
  assert_string_equal(out.run_id, "run-42");
  assert_true(out.north == 12.5 && out.east == -3.25 && out.depth == 187.125);
  assert_true(out.pitch == -0.52 && out.yaw == 1.5707963 && out.path_angle == -0.6109);
  assert_true(out.altitude == 812.875 && out.submerged == 1.0 && out.vertical_speed == 0.546);
  assert_true(fabs(fmod(out.t, 0.05)) < 1e-9 || fabs(fmod(out.t, 0.05) - 0.05) < 1e-9);
  /* the publisher sees its reader */
  assert_true(ddspub_state_readers(p) >= 1);
  /* a verdict, reliable */
  char cid[] = "max-depth", unit[] = "m";
  hugbench_Verdict v = {.run_id = id,
                        .check_id = cid,
                        .index = 3,
                        .result = 1,
                        .expected_lo = 0,
                        .expected_hi = 205,
                        .actual = 201.0,
                        .t = 428.2,
                        .unit = unit};
  assert_int_equal(ddspub_write_verdict(p, &v), DDSPUB_OK);
  int got = 0;
  for (int i = 0; i < 100 && !got; i++) {
    assert_true(ddspub_sub_poll(s, 0.05, &g_take) >= 0);
    for (int k = 0; k < g_take.n_verdicts; k++)
      if (!strcmp(g_take.verdicts[k].check_id, "max-depth")) {
        assert_int_equal(g_take.verdicts[k].index, 3);
        assert_int_equal(g_take.verdicts[k].result, 1);
        assert_true(g_take.verdicts[k].actual == 201.0 && g_take.verdicts[k].t == 428.2);
        assert_string_equal(g_take.verdicts[k].unit, "m");
        got = 1;
      }
  }
  assert_true(got);
  ddspub_sub_close(s);
  ddspub_close(p);
}

static void test_roundtrip_native(void **state) {
  (void)state;
  roundtrip(DDSPUB_NAMES_NATIVE, 71);
}

static void test_roundtrip_ros2(void **state) {
  (void)state;
  roundtrip(DDSPUB_NAMES_ROS2, 72);
}

static void test_names(void **state) {
  (void)state;
  assert_string_equal(ddspub_topic_name(DDSPUB_NAMES_NATIVE, DDSPUB_T_STATE), "hugbench/state");
  assert_string_equal(ddspub_topic_name(DDSPUB_NAMES_ROS2, DDSPUB_T_VERDICTS),
                      "rt/hugbench/verdicts");
  assert_string_equal(ddspub_type_name(DDSPUB_NAMES_NATIVE, DDSPUB_T_STATE),
                      "hugbench::VehicleState");
  assert_string_equal(ddspub_type_name(DDSPUB_NAMES_ROS2, DDSPUB_T_STATUS),
                      "hugbench_msgs::msg::dds_::BenchStatus_");
  assert_null(ddspub_topic_name(DDSPUB_NAMES_ROS2, DDSPUB_N_TOPICS));
}

/* A native reader does not see ROS 2-named topics (different names and
 * types), and the other way round. */
static void test_namings_do_not_mix(void **state) {
  (void)state;
  char err[256];
  ddspub_opts_t on = opts(73, DDSPUB_NAMES_NATIVE), or2 = opts(73, DDSPUB_NAMES_ROS2);
  ddspub_t *p;
  ddspub_sub_t *s;
  assert_int_equal(ddspub_open(&p, &or2, err, sizeof err), DDSPUB_OK);
  assert_int_equal(ddspub_sub_open(&s, &on, err, sizeof err), DDSPUB_OK);
  char id[] = "x";
  hugbench_VehicleState in = {.run_id = id};
  int seen = 0;
  for (int i = 0; i < 20; i++) {
    ddspub_write_state(p, &in);
    assert_true(ddspub_sub_poll(s, 0.05, &g_take) >= 0);
    seen |= g_take.have_state;
  }
  assert_false(seen);
  ddspub_sub_close(s);
  ddspub_close(p);
}

/* Transient-local: a reader that joins after the fact gets the latest
 * status and every verdict so far. */
static void test_late_reader(void **state) {
  (void)state;
  char err[256];
  ddspub_opts_t o = opts(74, DDSPUB_NAMES_NATIVE);
  ddspub_t *p;
  assert_int_equal(ddspub_open(&p, &o, err, sizeof err), DDSPUB_OK);
  char id[] = "late-1", scn[] = "leak", title[] = "Leak", clk[] = "lockstep", ifn[] = "vcan0",
       none[] = "", unit[] = "s";
  char ids[5][8] = {"c0", "c1", "c2", "c3", "c4"};
  for (int k = 0; k < 5; k++) {
    hugbench_Verdict v = {.run_id = id,
                          .check_id = ids[k],
                          .index = (uint32_t)k,
                          .result = (uint8_t)(k % 2),
                          .actual = k,
                          .t = 10.0 * k,
                          .unit = unit};
    assert_int_equal(ddspub_write_verdict(p, &v), DDSPUB_OK);
  }
  for (int k = 1; k <= 3; k++) {
    hugbench_BenchStatus b = {.run_id = id,
                              .scenario_id = scn,
                              .scenario_title = title,
                              .clock = clk,
                              .can_interface = ifn,
                              .faults = none,
                              .run_state = 1,
                              .t = 100.0 * k,
                              .checks = 5,
                              /* the CAN controller: error-passive after a bus-off */
                              .can_controller = 2,
                              .can_state = 2,
                              .can_bitrate = 500000,
                              .can_tx_error_counter = (uint16_t)(128 + k),
                              .can_rx_error_counter = 5,
                              .can_bus_off = 1,
                              .can_error_passive = 2,
                              .can_restarts = 1};
    assert_int_equal(ddspub_write_status(p, &b), DDSPUB_OK);
  }
  /* the reader is created after every write has returned: it joins late,
   * whatever the machine's speed (no pause needed to make it so) */
  ddspub_sub_t *s;
  assert_int_equal(ddspub_sub_open(&s, &o, err, sizeof err), DDSPUB_OK);
  int verdicts[5] = {0}, have_status = 0;
  double status_t = -1;
  for (int i = 0; i < 600; i++) { /* at least 30 s: discovery, then the history */
    assert_true(ddspub_sub_poll(s, 0.05, &g_take) >= 0);
    for (int k = 0; k < g_take.n_verdicts; k++) {
      const hugbench_Verdict *v = &g_take.verdicts[k];
      assert_true(v->index < 5);
      assert_string_equal(v->check_id, ids[v->index]);
      assert_true(v->t == 10.0 * v->index);
      verdicts[v->index]++;
    }
    if (g_take.have_status) {
      have_status = 1;
      status_t = g_take.status.t;
      assert_string_equal(g_take.status.scenario_id, "leak");
      const hugbench_BenchStatus *b = &g_take.status;
      assert_true(b->can_controller == 2 && b->can_state == 2 && b->can_bitrate == 500000);
      assert_true(b->can_rx_error_counter == 5 && b->can_bus_off == 1 && b->can_restarts == 1);
      assert_true(b->can_error_passive == 2 && b->can_tx_error_counter > 128);
    }
    if (have_status && verdicts[0] && verdicts[1] && verdicts[2] && verdicts[3] && verdicts[4])
      break;
  }
  assert_true(have_status);
  assert_true(status_t == 300.0); /* the latest only (keep last 1) */
  for (int k = 0; k < 5; k++) {
    if (verdicts[k] != 1) fprintf(stderr, "verdict %d seen %d times\n", k, verdicts[k]);
    assert_int_equal(verdicts[k], 1);
  }
  ddspub_sub_close(s);
  ddspub_close(p);
}

/* A configuration Cyclone refuses: an error naming it, nothing left open;
 * out-of-range options are refused before DDS is touched. */
static void test_bad_configuration(void **state) {
  (void)state;
  char err[256] = "";
  ddspub_opts_t o = opts(75, DDSPUB_NAMES_NATIVE);
  o.config = "<CycloneDDS><Domain><General><NoSuchSetting>1</NoSuchSetting></General></Domain>"
             "</CycloneDDS>";
  ddspub_t *p = NULL;
  assert_int_equal(ddspub_open(&p, &o, err, sizeof err), DDSPUB_EDDS);
  assert_null(p);
  assert_non_null(strstr(err, "configuration not accepted"));
  o.config = NULL;
  o.domain = 231;
  assert_int_equal(ddspub_open(&p, &o, err, sizeof err), DDSPUB_EINVAL);
  assert_non_null(strstr(err, "231"));
  o.domain = 75;
  /* after the failures, the same domain opens fine */
  assert_int_equal(ddspub_open(&p, &o, err, sizeof err), DDSPUB_OK);
  ddspub_close(p);
  assert_int_equal(ddspub_open(NULL, &o, err, sizeof err), DDSPUB_EINVAL);
}

/* ---- the standard ROS 2 messages ---------------------------------------- */
static void test_ros2_std_names(void **state) {
  (void)state;
  assert_string_equal(ddspub_ros2_topic_name(DDSPUB_R_IMU), "rt/hugbench/imu");
  assert_string_equal(ddspub_ros2_topic_name(DDSPUB_R_DEPTH), "rt/hugbench/depth");
  assert_string_equal(ddspub_ros2_topic_name(DDSPUB_R_GPS), "rt/hugbench/gps");
  assert_string_equal(ddspub_ros2_topic_name(DDSPUB_R_ODOM), "rt/hugbench/odom");
  assert_string_equal(ddspub_ros2_type_name(DDSPUB_R_IMU), "sensor_msgs::msg::dds_::Imu_");
  assert_string_equal(ddspub_ros2_type_name(DDSPUB_R_DEPTH),
                      "sensor_msgs::msg::dds_::FluidPressure_");
  assert_string_equal(ddspub_ros2_type_name(DDSPUB_R_GPS), "sensor_msgs::msg::dds_::NavSatFix_");
  assert_string_equal(ddspub_ros2_type_name(DDSPUB_R_ODOM), "nav_msgs::msg::dds_::Odometry_");
  assert_null(ddspub_ros2_topic_name(DDSPUB_N_ROS2));
  assert_null(ddspub_topic_name(DDSPUB_NAMES_BOTH, DDSPUB_T_STATE));
}

/* v rotated by the unit quaternion q (x, y, z, w). */
static void rotate(const geometry_msgs_msg_dds__Quaternion_ *q, const double v[3], double out[3]) {
  double x = q->x, y = q->y, z = q->z, w = q->w;
  double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                    {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                    {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  for (int i = 0; i < 3; i++)
    out[i] = R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2];
}

static void assert_vec(const double a[3], double x, double y, double z) {
  assert_true(fabs(a[0] - x) < 1e-12 && fabs(a[1] - y) < 1e-12 && fabs(a[2] - z) < 1e-12);
}

/* NED / FRD -> ENU / FLU: where the body axes point in ENU. */
static void test_ros2_attitude(void **state) {
  (void)state;
  const double d = 3.14159265358979323846 / 180.0, fwd[3] = {1, 0, 0}, left[3] = {0, 1, 0};
  geometry_msgs_msg_dds__Quaternion_ q;
  double v[3];
  ddspub_ros2_quat(0, 0, 0, &q); /* heading north, level: yaw 90 deg in ENU */
  assert_true(fabs(q.x) < 1e-15 && fabs(q.y) < 1e-15 && fabs(q.z - sqrt(0.5)) < 1e-15 &&
              fabs(q.w - sqrt(0.5)) < 1e-15);
  rotate(&q, fwd, v);
  assert_vec(v, 0, 1, 0);
  ddspub_ros2_quat(0, 0, 90 * d, &q); /* heading east */
  rotate(&q, fwd, v);
  assert_vec(v, 1, 0, 0);
  ddspub_ros2_quat(0, 10 * d, 0, &q); /* nose up 10 deg (NED pitch positive) */
  rotate(&q, fwd, v);
  assert_vec(v, 0, cos(10 * d), sin(10 * d));
  ddspub_ros2_quat(20 * d, 0, 0, &q); /* starboard down: the left (port) side rises */
  rotate(&q, left, v);
  assert_vec(v, -cos(20 * d), 0, sin(20 * d));
  ddspub_ros2_quat(0.3, -0.6, 4.0, &q); /* any: a unit quaternion, w >= 0 */
  assert_true(fabs(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1) < 1e-15 && q.w >= 0);
  /* stamps: sec and nanosec, rounded to the nanosecond */
  builtin_interfaces_msg_dds__Time_ t;
  ddspub_ros2_stamp(12.5, &t);
  assert_true(t.sec == 12 && t.nanosec == 500000000u);
  ddspub_ros2_stamp(0.02, &t);
  assert_true(t.sec == 0 && t.nanosec == 20000000u);
  ddspub_ros2_stamp(1.9999999999, &t);
  assert_true(t.sec == 2 && t.nanosec == 0);
}

static void test_ros2_messages(void **state) {
  (void)state;
  ddspub_imu_t in = {.t = 3.25,
                     .rate = {0.1, 0.2, 0.3},
                     .accel = {0.5, 0.25, -9.81},
                     .att_var = 4e-6,
                     .rate_var = 1e-7,
                     .accel_var = 1e-4};
  sensor_msgs_msg_dds__Imu_ m;
  ddspub_ros2_imu(&in, &m);
  assert_string_equal(m.header.frame_id, "base_link");
  assert_true(m.header.stamp.sec == 3 && m.header.stamp.nanosec == 250000000u);
  assert_true(m.angular_velocity.x == 0.1 && m.angular_velocity.y == -0.2 &&
              m.angular_velocity.z == -0.3);
  assert_true(m.linear_acceleration.x == 0.5 && m.linear_acceleration.y == -0.25 &&
              m.linear_acceleration.z == 9.81); /* +g up at rest (FLU) */
  assert_true(m.orientation_covariance[0] == 4e-6 && m.orientation_covariance[4] == 4e-6 &&
              m.orientation_covariance[8] == 4e-6 && m.orientation_covariance[1] == 0);
  assert_true(m.angular_velocity_covariance[8] == 1e-7 &&
              m.linear_acceleration_covariance[4] == 1e-4);
  in.att_var = -1; /* no estimate: element 0 is -1 */
  ddspub_ros2_imu(&in, &m);
  assert_true(m.orientation_covariance[0] == -1 && m.orientation_covariance[4] == 0);

  ddspub_odom_t od = {.t = 7, .pos = {10, 20, 5}, .nu = {1, 2, 3, 4, 5, 6}};
  nav_msgs_msg_dds__Odometry_ o;
  ddspub_ros2_odom(&od, &o);
  assert_string_equal(o.header.frame_id, "odom");
  assert_string_equal(o.child_frame_id, "base_link");
  const geometry_msgs_msg_dds__Point_ *x = &o.pose.pose.position;
  assert_true(x->x == 20 && x->y == 10 && x->z == -5); /* east, north, up */
  const geometry_msgs_msg_dds__Twist_ *tw = &o.twist.twist;
  assert_true(tw->linear.x == 1 && tw->linear.y == -2 && tw->linear.z == -3);
  assert_true(tw->angular.x == 4 && tw->angular.y == -5 && tw->angular.z == -6);
  assert_true(o.pose.covariance[0] == 0 && o.twist.covariance[35] == 0);

  ddspub_pressure_t pr = {.t = 0.1, .pressure = 150000, .variance = 1e4};
  sensor_msgs_msg_dds__FluidPressure_ fp;
  ddspub_ros2_pressure(&pr, &fp);
  assert_true(fp.fluid_pressure == 150000 && fp.variance == 1e4);

  ddspub_fix_t fx = {.t = 1, .fix = 1, .lat = 35.1, .lon = 129.0, .variance = 4};
  sensor_msgs_msg_dds__NavSatFix_ f;
  ddspub_ros2_fix(&fx, &f);
  assert_int_equal(f.status.status, sensor_msgs_msg_NavSatStatus_Constants_STATUS_FIX);
  assert_int_equal(f.status.service, sensor_msgs_msg_NavSatStatus_Constants_SERVICE_GPS);
  assert_true(f.latitude == 35.1 && f.longitude == 129.0 && isnan(f.altitude));
  assert_int_equal(f.position_covariance_type,
                   sensor_msgs_msg_NavSatFix_Constants_COVARIANCE_TYPE_DIAGONAL_KNOWN);
  assert_true(f.position_covariance[0] == 4 && f.position_covariance[4] == 4);
  fx.fix = 0;
  ddspub_ros2_fix(&fx, &f);
  assert_int_equal(f.status.status, sensor_msgs_msg_NavSatStatus_Constants_STATUS_NO_FIX);
  assert_true(isnan(f.latitude) && isnan(f.longitude));
  assert_int_equal(f.position_covariance_type,
                   sensor_msgs_msg_NavSatFix_Constants_COVARIANCE_TYPE_UNKNOWN);
}

/* One publisher in both namings: a native and a ROS 2 subscriber hear it;
 * it has the standard messages, which a native-only publisher has not; a
 * subscriber takes one naming. */
static void test_both_namings(void **state) {
  (void)state;
  char err[256];
  ddspub_opts_t ob = opts(76, DDSPUB_NAMES_BOTH), on = opts(76, DDSPUB_NAMES_NATIVE),
                or2 = opts(76, DDSPUB_NAMES_ROS2);
  ddspub_t *p;
  ddspub_sub_t *sn, *sr, *sb = NULL;
  assert_int_equal(ddspub_sub_open(&sb, &ob, err, sizeof err), DDSPUB_EINVAL);
  assert_null(sb);
  assert_int_equal(ddspub_open(&p, &ob, err, sizeof err), DDSPUB_OK);
  assert_true(ddspub_ros2_std(p));
  assert_int_equal(ddspub_sub_open(&sn, &on, err, sizeof err), DDSPUB_OK);
  assert_int_equal(ddspub_sub_open(&sr, &or2, err, sizeof err), DDSPUB_OK);
  char id[] = "both";
  hugbench_VehicleState in = {.run_id = id, .depth = 42.5}, out = {0};
  assert_true(state_through(p, sn, &in, &out));
  assert_true(out.depth == 42.5);
  out.depth = 0;
  assert_true(state_through(p, sr, &in, &out));
  assert_true(out.depth == 42.5);
  assert_true(ddspub_state_readers(p) >= 2);
  ddspub_sub_close(sn);
  ddspub_sub_close(sr);
  ddspub_close(p);
  assert_int_equal(ddspub_open(&p, &on, err, sizeof err), DDSPUB_OK);
  assert_false(ddspub_ros2_std(p));
  ddspub_imu_t imu = {0};
  assert_int_equal(ddspub_write_imu(p, &imu), DDSPUB_OK); /* nothing written */
  assert_int_equal(ddspub_write_errors(p), 0);
  ddspub_close(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_names),          cmocka_unit_test(test_roundtrip_native),
      cmocka_unit_test(test_roundtrip_ros2), cmocka_unit_test(test_namings_do_not_mix),
      cmocka_unit_test(test_late_reader),    cmocka_unit_test(test_bad_configuration),
      cmocka_unit_test(test_ros2_std_names), cmocka_unit_test(test_ros2_attitude),
      cmocka_unit_test(test_ros2_messages),  cmocka_unit_test(test_both_namings),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
