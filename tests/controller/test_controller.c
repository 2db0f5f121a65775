/*
 * The reference controller's logic (bench/refctl/include/hug/refctl.h), driven
 * with synthetic frames encoded as the bench encodes them (canio_tx_encode),
 * its commands decoded by a bench-side receiver (canio_rx_check accepting the
 * CONTROLLER).  No CAN interface.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "hug/can_io.h"
#include "hug/refctl.h"
#include "controller_test.h"

/* ---- a fake bench ------------------------------------------------------------------ */
void bench_init(bench_t *b, const refctl_config_t *cfg) {
  memset(b, 0, sizeof *b);
  assert_int_equal(refctl_init(&b->r, cfg), REFCTL_OK);
  canio_tx_init(&b->tx);
  canio_rx_init(&b->rx, CANIO_NODE_CONTROLLER);
  b->depth = 0.3;
  b->heading = 90.0;
  b->depth_valid = 1;
  b->send_depth = 1;
  b->altitude = -1.0;
  b->run_state = 1;
}

void make(bench_t *b, int msg, const double *v, canio_frame_t *f) {
  assert_int_equal(canio_tx_encode(&b->tx, msg, v, f), CANIO_OK);
}

static int feed(bench_t *b, int msg, const double *v) {
  canio_frame_t f;
  make(b, msg, v, &f);
  return refctl_on_frame(&b->r, &f, b->t);
}

static void send_depth(bench_t *b) {
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_DEPTH_VALID] = b->depth_valid;
  v[CANIO_SIG_DEPTH_PRESSURE] = 101.325 + 10.05 * b->depth;
  v[CANIO_SIG_DEPTH_DEPTH] = b->depth;
  v[CANIO_SIG_DEPTH_TEMPERATURE] = 12.0;
  canio_frame_t f;
  make(b, CANIO_MSG_DEPTH, v, &f);
  if (b->corrupt_depth) f.data[0] ^= 0x5A; /* CRC byte */
  refctl_on_frame(&b->r, &f, b->t);
}

static void send_attitude(bench_t *b) {
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_IMU_ATTITUDE_ROLL] = b->roll;
  v[CANIO_SIG_IMU_ATTITUDE_PITCH] = b->pitch;
  v[CANIO_SIG_IMU_ATTITUDE_HEADING] = fmod(b->heading + 360.0, 360.0);
  feed(b, CANIO_MSG_IMU_ATTITUDE, v);
  double w[CANIO_MAX_SIGNALS] = {0};
  w[CANIO_SIG_IMU_RATES_Q] = b->q;
  w[CANIO_SIG_IMU_RATES_R] = b->yaw_rate;
  feed(b, CANIO_MSG_IMU_RATES, w);
}

static void send_be(bench_t *b) {
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_BE_STATUS_MOVING] = fabs(b->rate) > 0.0;
  v[CANIO_SIG_BE_STATUS_VOLUME] = b->volume;
  v[CANIO_SIG_BE_STATUS_RATE] = b->rate;
  feed(b, CANIO_MSG_BE_STATUS, v);
}

void send_hb(bench_t *b) {
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_BENCH_HEARTBEAT_RUN_STATE] = b->run_state;
  v[CANIO_SIG_BENCH_HEARTBEAT_SIM_TIME] = b->t;
  assert_int_equal(feed(b, CANIO_MSG_BENCH_HEARTBEAT, v), CANIO_MSG_BENCH_HEARTBEAT);
}

static void send_others(bench_t *b) {
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_LEAK_ALARM] = b->leak;
  v[CANIO_SIG_LEAK_DETECTORS] = b->leak ? 2 : 0;
  feed(b, CANIO_MSG_LEAK, v);
  double a[CANIO_MAX_SIGNALS] = {0};
  a[CANIO_SIG_DVL_ALTITUDE_VALID] = b->altitude >= 0.0;
  a[CANIO_SIG_DVL_ALTITUDE_ALTITUDE] = b->altitude >= 0.0 ? b->altitude : 0.0;
  feed(b, CANIO_MSG_DVL_ALTITUDE, a);
  double g[CANIO_MAX_SIGNALS] = {0};
  g[CANIO_SIG_GPS_LAT_FIX] = b->gps_fix;
  g[CANIO_SIG_GPS_LAT_LATITUDE] = 35.0;
  feed(b, CANIO_MSG_GPS_LAT, g);
}

/* A MISSION_CMD as the bench sends it (values in the table's units);
 * returns what refctl_on_frame returns. */
int send_mission(bench_t *b, int command, unsigned fields, double heading, double depth,
                 double angle) {
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_MISSION_CMD_COMMAND] = command;
  v[CANIO_SIG_MISSION_CMD_FIELDS] = fields;
  v[CANIO_SIG_MISSION_CMD_HEADING] = heading;
  v[CANIO_SIG_MISSION_CMD_TARGET_DEPTH] = depth;
  v[CANIO_SIG_MISSION_CMD_PATH_ANGLE] = angle;
  return feed(b, CANIO_MSG_MISSION_CMD, v);
}

/* Decodes the step's output on the bench side. */
/* The bench side takes the n frames a step (or a hello) produced. */
void take_frames(bench_t *b, const canio_frame_t *out, int n) {
  b->frames_ok = 0;
  for (int i = 0; i < n; i++) {
    double v[CANIO_MAX_SIGNALS];
    b->ids[i] = out[i].id;
    int msg = canio_rx_check(&b->rx, &out[i], v);
    if (msg < 0) continue;
    b->frames_ok++;
    switch (msg) {
    case CANIO_MSG_BE_CMD:
      b->ballast_cc = v[CANIO_SIG_BE_CMD_TARGET_VOLUME];
      break;
    case CANIO_MSG_MS_CMD:
      b->shifter_mm = v[CANIO_SIG_MS_CMD_TARGET_POSITION];
      break;
    case CANIO_MSG_RUDDER_CMD:
      b->rudder_deg = v[CANIO_SIG_RUDDER_CMD_ANGLE];
      break;
    case CANIO_MSG_THRUSTER_CMD:
      b->rpm = v[CANIO_SIG_THRUSTER_CMD_RPM];
      break;
    case CANIO_MSG_CTRL_HEARTBEAT:
      b->mode = (int)v[CANIO_SIG_CTRL_HEARTBEAT_MODE];
      b->state = (int)v[CANIO_SIG_CTRL_HEARTBEAT_STATE];
      b->faults = (int)v[CANIO_SIG_CTRL_HEARTBEAT_FAULTS];
      b->hb_counter = (int)v[CANIO_SIG_CTRL_HEARTBEAT_COUNTER];
      b->echo = v[CANIO_SIG_CTRL_HEARTBEAT_SIM_TIME_ECHO];
      break;
    default:
      break;
    }
  }
}

void take_commands(bench_t *b, const canio_frame_t out[REFCTL_N_OUT]) {
  take_frames(b, out, REFCTL_N_OUT);
}

/* One lockstep control cycle of 100 ms: the sensor frames, the heartbeat at
 * the end of the cycle, then the step at that time. */
void cycle(bench_t *b) {
  b->t += 0.1;
  if (b->send_depth) send_depth(b);
  send_attitude(b);
  send_be(b);
  send_others(b);
  send_hb(b);
  canio_frame_t out[REFCTL_N_OUT];
  assert_int_equal(refctl_step(&b->r, b->t, out), REFCTL_N_OUT);
  take_commands(b, out);
}

void cycles(bench_t *b, int n) {
  for (int i = 0; i < n; i++)
    cycle(b);
}

refctl_config_t glide_cfg(void) {
  refctl_config_t c;
  refctl_config_default(&c, REFCTL_MODE_GLIDE);
  return c;
}

void assert_surfacing(const bench_t *b) {
  assert_true(fabs(b->ballast_cc - 450.0) < 0.05);
  assert_true(fabs(b->rpm) < 0.5);
  assert_true(b->shifter_mm < -99.0); /* full aft: nose up */
  assert_true(fabs(b->rudder_deg) < 0.01);
}

/* ---- tests ------------------------------------------------------------------------------ */
static void test_defaults_and_init(void **state) {
  (void)state;
  refctl_config_t c = glide_cfg();
  assert_true(fabs(c.target_depth - 200.0) < 1e-9);
  assert_true(fabs(c.max_depth - 210.0) < 1e-9);
  assert_true(fabs(c.pump_rate - 5e-6) < 1e-15);
  refctl_config_t t;
  refctl_config_default(&t, REFCTL_MODE_THRUSTER);
  assert_true(fabs(t.target_depth - 20.0) < 1e-9 && fabs(t.rpm - 500.0) < 1e-9);
  refctl_config_default(&t, REFCTL_MODE_HYBRID);
  assert_true(fabs(t.rpm - 2000.0) < 1e-9);
  refctl_t r;
  assert_int_equal(refctl_init(NULL, &c), REFCTL_EINVAL);
  refctl_config_t bad = c;
  bad.pump_rate = 0.0;
  assert_int_equal(refctl_init(&r, &bad), REFCTL_EINVAL);
  bad = c;
  bad.cycles = 0;
  assert_int_equal(refctl_init(&r, &bad), REFCTL_EINVAL);
  bad = c;
  bad.mission = REFCTL_MODE_ABORT;
  assert_int_equal(refctl_init(&r, &bad), REFCTL_EINVAL);
}

/* Nothing starts before the bench runs; then the descent: -450 cc and the
 * pitch setpoint -(angle - aoa). */
static void test_descend_command(void **state) {
  (void)state;
  static bench_t b;
  refctl_config_t c = glide_cfg();
  bench_init(&b, &c);
  b.run_state = 0; /* idle */
  cycles(&b, 5);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_INIT);
  assert_int_equal(b.state, REFCTL_ST_INIT);
  assert_int_equal(b.mode, REFCTL_MODE_GLIDE);
  assert_true(fabs(b.ballast_cc - 450.0) < 0.05); /* init: buoyant */
  b.run_state = 1;
  cycles(&b, 2);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  assert_int_equal(b.state, REFCTL_ST_DESCEND);
  assert_int_equal(b.mode, REFCTL_MODE_GLIDE);
  assert_int_equal(b.faults, 0);
  assert_true(fabs(b.ballast_cc + 450.0) < 0.05);
  assert_true(fabs(b.rpm) < 0.5);
  const refctl_view_t *v = refctl_view(&b.r);
  assert_true(v->pitch_sp < 0.0);
  assert_true(fabs(v->pitch_sp / DEGR + (35.0 - 0.70)) < 1e-9);
  /* level, above the dive setpoint: the shifter goes forward (nose down) */
  assert_true(b.shifter_mm > 0.0);
}

/* Heading below the setpoint -> positive rudder, and the reverse; angles
 * wrap; the rudder is limited to +/-30 deg; the yaw rate damps. */
static void test_heading_hold_sign(void **state) {
  (void)state;
  static bench_t b;
  refctl_config_t c = glide_cfg();
  bench_init(&b, &c);
  b.heading = 80.0;
  cycles(&b, 2);
  assert_true(b.rudder_deg > 0.0);
  assert_true(fabs(b.rudder_deg - 10.0) < 0.05); /* 1 deg/deg */
  b.heading = 100.0;
  cycle(&b);
  assert_true(b.rudder_deg < 0.0);
  b.heading = 269.0; /* 179 deg off: the short way is to port... */
  cycle(&b);
  assert_true(fabs(b.rudder_deg + 30.0) < 0.01);
  b.heading = 271.0; /* ...and to starboard past 180 */
  cycle(&b);
  assert_true(fabs(b.rudder_deg - 30.0) < 0.01);
  /* across north */
  c.heading = 10.0 * DEGR;
  bench_init(&b, &c);
  b.heading = 350.0;
  cycles(&b, 2);
  assert_true(fabs(b.rudder_deg - 20.0) < 0.05);
  b.heading = 10.0;
  b.yaw_rate = 2.0; /* turning to starboard at the setpoint: counter-rudder */
  cycle(&b);
  assert_true(b.rudder_deg < 0.0);
}

/* Pitch above the setpoint while diving -> shifter forward, growing with the
 * integral; at the travel the integral stops (anti-windup), so the command
 * comes off the stop as soon as the error goes. */
static void test_shifter_pi(void **state) {
  (void)state;
  static bench_t b;
  refctl_config_t c = glide_cfg();
  bench_init(&b, &c);
  b.pitch = -10.0; /* setpoint -34.30: nose too high */
  cycles(&b, 2);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  double first = b.shifter_mm;
  assert_true(first > 0.0);
  /* at the surface (0.3 m) the integral does not run */
  cycles(&b, 100);
  assert_true(fabs(b.shifter_mm - first) < 0.01);
  assert_true(refctl_view(&b.r)->ms_integral == 0.0);
  /* submerged it does: 10 s at 19.79 deg x 0.2 mm/(deg s) = 39.6 mm */
  b.depth = 3.5;
  cycles(&b, 100);
  assert_true(b.shifter_mm > first + 30.0);
  double e = -10.0 + 34.30;
  double p = 2.0 * e; /* mm: the proportional part */
  /* hold the error for 1000 s: saturates at the travel */
  cycles(&b, 10000);
  assert_true(fabs(b.shifter_mm - 100.0) < 0.01);
  const refctl_view_t *v = refctl_view(&b.r);
  assert_true(v->ms_integral * 1e3 <=
              100.0 - p + 0.2 * e * 0.1); /* stopped at the limit (+ one step) */
  assert_true(v->ms_integral * 1e3 >= 100.0 - p - 1.0);
  /* the error goes: the command is the integral alone, well inside the travel */
  b.pitch = -34.30;
  cycle(&b);
  assert_true(b.shifter_mm < 100.0 - p + 0.5 * e * 0.1);
  assert_true(b.shifter_mm > 0.0);
  /* nose too low -> shifter aft */
  b.pitch = -60.0;
  cycles(&b, 50);
  assert_true(b.shifter_mm < 0.0);
  /* saturated aft: the integral stops there too */
  cycles(&b, 20000);
  assert_true(fabs(b.shifter_mm + 100.0) < 0.01);
  double pn = 2.0 * (60.0 - 34.30);
  assert_true(refctl_view(&b.r)->ms_integral * 1e3 >= -(100.0 - pn) - 0.2 * (60.0 - 34.30) * 0.1);
  assert_true(refctl_view(&b.r)->ms_integral * 1e3 <= -(100.0 - pn) + 1.0);
  /* pitch rate damping: nose rising -> forward */
  b.pitch = -34.30;
  cycle(&b);
  double base = b.shifter_mm;
  b.q = 2.0;
  cycle(&b);
  assert_true(b.shifter_mm > base);
}

/* Drives the descent with a depth ramp at `speed` m/s from `from`, until the
 * turn or `until`.  Returns the depth at which the turn came (or -1). */
double ramp_until_turn(bench_t *b, double from, double speed, double until) {
  b->depth = from;
  while (b->depth < until) {
    b->depth += speed * 0.1;
    cycle(b);
    if (refctl_state(&b->r) == REFCTL_ST_TURN) return refctl_view(&b->r)->turn_depth;
  }
  return -1.0;
}

/* A depth ramp at 0.5 m/s with the engine at -450 cc and no rate reported:
 * time to neutral 90 s at the assumed 5 cc/s, so the turn comes well before
 * the target, by about the predicted overshoot (vz * 90 s * factor) plus
 * the aim margin. */
static void test_turn_early(void **state) {
  (void)state;
  static bench_t b;
  refctl_config_t c = glide_cfg();
  bench_init(&b, &c);
  b.volume = -450.0;
  cycles(&b, 2);
  double turn = ramp_until_turn(&b, 0.5, 0.5, 210.0);
  assert_true(turn > 0.0);
  const refctl_view_t *v = refctl_view(&b.r);
  double predicted = 0.5 * 90.0 * c.overshoot_factor;
  assert_true(fabs(v->t_neutral - 90.0) < 0.1);
  assert_true(fabs(v->vz - 0.5) < 0.02);
  assert_true(fabs(v->overshoot - predicted) < 1.0);
  assert_true(turn < 200.0 - 20.0); /* well before the target */
  assert_true(fabs((200.0 - turn) - (predicted + c.turn_aim)) < 1.5);
  assert_int_equal(v->turn_reason, REFCTL_TURN_DEPTH);
  assert_int_equal(b.state, REFCTL_ST_TURN);
  assert_true(fabs(b.ballast_cc - 450.0) < 0.05); /* pumping out */
  /* the dive pitch is held while the engine is still heavy */
  assert_true(v->pitch_sp < 0.0);
  /* through neutral: climb, +(angle - aoa) */
  b.volume = 20.0;
  b.rate = 5.0;
  b.depth += 0.05;
  cycle(&b);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_ASCEND);
  assert_true(fabs(v->pitch_sp / DEGR - (35.0 - 0.70)) < 1e-9);
  assert_true(fabs(b.ballast_cc - 450.0) < 0.05);
  assert_int_equal(refctl_counters(&b.r)->turns_depth, 1);
}

/* The pump turns out faster than assumed (10 cc/s measured vs 5 assumed):
 * the predicted deepest point falls short of the aim, so the engine holds
 * (commanded to its present volume) and resumes pumping out once the
 * prediction with the measured rate reaches the aim. */
static void test_turn_hold_when_pump_is_faster(void **state) {
  (void)state;
  static bench_t b;
  refctl_config_t c = glide_cfg();
  bench_init(&b, &c);
  b.volume = -450.0;
  cycles(&b, 2);
  double turn = ramp_until_turn(&b, 0.5, 0.5, 210.0);
  assert_true(turn > 0.0);
  /* the engine starts: 10 cc/s */
  b.rate = 10.0;
  b.volume = -449.0;
  b.depth += 0.05;
  cycle(&b);
  const refctl_view_t *v = refctl_view(&b.r);
  assert_true(fabs(v->pump_rate - 10e-6) < 1e-9);
  assert_int_equal(v->turn_hold, 1);
  assert_true(fabs(b.ballast_cc + 449.0) < 0.05); /* held where it is */
  b.rate = 0.0;
  /* keep descending: resume when depth + 0.5 * 44.9 * factor >= aim */
  double resume = -1.0;
  while (b.depth < 205.0) {
    b.depth += 0.05;
    cycle(&b);
    if (!refctl_view(&b.r)->turn_hold) {
      resume = b.depth;
      break;
    }
    assert_true(fabs(b.ballast_cc + 449.0) < 0.05);
  }
  double expect = 200.0 - c.turn_aim - 0.5 * 44.9 * c.overshoot_factor;
  assert_true(fabs(resume - expect) < 1.5);
  assert_true(fabs(b.ballast_cc - 450.0) < 0.05);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_TURN);
}

/* DVL altitude valid and below --altitude-min: turn, whatever the depth;
 * invalid or above: no turn. */
static void test_altitude_turn(void **state) {
  (void)state;
  static bench_t b;
  refctl_config_t c = glide_cfg();
  bench_init(&b, &c);
  b.volume = -450.0;
  b.depth = 30.0;
  cycles(&b, 2);
  b.altitude = 12.0;
  cycles(&b, 5);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  /* no bottom lock: VALID 0 with a small number */
  double a[CANIO_MAX_SIGNALS] = {0};
  for (int i = 0; i < 5; i++) {
    b.altitude = -1.0;
    cycle(&b);
    a[CANIO_SIG_DVL_ALTITUDE_VALID] = 0;
    a[CANIO_SIG_DVL_ALTITUDE_ALTITUDE] = 3.0;
    feed(&b, CANIO_MSG_DVL_ALTITUDE, a);
  }
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  b.altitude = 9.5;
  cycle(&b);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_TURN);
  assert_int_equal(refctl_view(&b.r)->turn_reason, REFCTL_TURN_ALTITUDE);
  assert_true(fabs(refctl_view(&b.r)->turn_depth - 30.0) < 1e-9);
  assert_true(fabs(b.ballast_cc - 450.0) < 0.05);
  assert_int_equal(refctl_counters(&b.r)->turns_altitude, 1);
}

/* Hybrid: under thrust the path follows the pitch, so the turn flips the
 * pitch setpoint at once, predicted with the path-reversal time; the
 * thruster stays on. */
static void test_hybrid_turn(void **state) {
  (void)state;
  static bench_t b;
  refctl_config_t c;
  refctl_config_default(&c, REFCTL_MODE_HYBRID);
  bench_init(&b, &c);
  b.volume = -450.0;
  cycles(&b, 2);
  assert_true(fabs(b.rpm - 2000.0) < 0.5);
  double turn = ramp_until_turn(&b, 0.5, 1.1, 210.0);
  double expect = 200.0 - c.turn_aim - 1.1 * c.flip_time * c.overshoot_factor;
  assert_true(fabs(turn - expect) < 1.0);
  const refctl_view_t *v = refctl_view(&b.r);
  assert_true(v->pitch_sp > 0.0); /* climb pitch at once */
  assert_true(fabs(b.ballast_cc - 450.0) < 0.05);
  assert_true(fabs(b.rpm - 2000.0) < 0.5);
  /* rising: ascend, though the engine is still heavy */
  for (int i = 0; i < 60; i++) {
    b.depth -= 0.1;
    cycle(&b);
  }
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_ASCEND);
}

/* Runs one dive-climb cycle with the fake bench (coarse kinematics). */
static void one_cycle(bench_t *b, int use_gps) {
  b->volume = -450.0;
  b->rate = 0.0;
  double turn = ramp_until_turn(b, b->depth, 0.5, 205.0);
  assert_true(turn > 0.0);
  b->volume = 10.0; /* through neutral */
  cycle(b);
  assert_int_equal(refctl_state(&b->r), REFCTL_ST_ASCEND);
  assert_int_equal(b->state, REFCTL_ST_ASCEND);
  b->volume = 450.0;
  while (b->depth > (use_gps ? 1.5 : 0.5) && refctl_state(&b->r) == REFCTL_ST_ASCEND) {
    b->depth -= 0.1;
    cycle(b);
  }
  if (use_gps) {
    assert_int_equal(refctl_state(&b->r), REFCTL_ST_ASCEND);
    b->gps_fix = 2; /* antenna out at 1.5 m: the fix counts as the surface */
    cycle(b);
    b->gps_fix = 0;
  }
}

/* Surfacing counts the cycles; after --cycles the controller stays at the
 * surface in "done" (+450 cc, thruster 0) and says so in CTRL_HEARTBEAT. */
static void test_surfacing_cycles_done(void **state) {
  (void)state;
  static bench_t b;
  refctl_config_t c = glide_cfg();
  c.cycles = 2;
  bench_init(&b, &c);
  cycles(&b, 2);
  one_cycle(&b, 0);
  assert_int_equal(refctl_cycles_done(&b.r), 1);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_AT_SURFACE);
  assert_int_equal(b.state, REFCTL_ST_AT_SURFACE);
  cycle(&b);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  assert_true(fabs(b.ballast_cc + 450.0) < 0.05);
  one_cycle(&b, 1);
  assert_int_equal(refctl_cycles_done(&b.r), 2);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DONE);
  assert_int_equal(refctl_result(&b.r), REFCTL_COMPLETE);
  assert_int_equal(b.state, REFCTL_ST_DONE);
  assert_int_equal(b.mode, REFCTL_MODE_SURFACE);
  assert_int_equal(b.faults, 0);
  cycles(&b, 50);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DONE);
  assert_true(fabs(b.ballast_cc - 450.0) < 0.05);
  assert_true(fabs(b.rpm) < 0.5);
}

/* Thruster mission: level flight, ballast neutral, thruster at --rpm; too
 * shallow -> nose down, too deep -> nose up, within +/-15 deg. */
static void test_thruster_depth_hold(void **state) {
  (void)state;
  static bench_t b;
  refctl_config_t c;
  refctl_config_default(&c, REFCTL_MODE_THRUSTER);
  c.max_depth = 50.0;
  bench_init(&b, &c);
  b.depth = 2.0;
  cycles(&b, 3);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_LEVEL);
  assert_int_equal(b.state, REFCTL_ST_LEVEL);
  assert_int_equal(b.mode, REFCTL_MODE_THRUSTER);
  assert_true(fabs(b.ballast_cc) < 0.05);
  assert_true(fabs(b.rpm - 500.0) < 0.5);
  const refctl_view_t *v = refctl_view(&b.r);
  assert_true(fabs(v->pitch_sp / DEGR + 15.0) < 1e-6); /* 18 m shallow: limited */
  b.depth = 19.0;
  cycles(&b, 30);
  assert_true(v->pitch_sp < 0.0 && v->pitch_sp / DEGR > -15.0);
  b.depth = 21.0;
  cycles(&b, 30);
  assert_true(v->pitch_sp > 0.0 && v->pitch_sp / DEGR < 15.0);
  b.depth = 35.0;
  cycles(&b, 30);
  assert_true(fabs(v->pitch_sp / DEGR - 15.0) < 1e-6);
  /* sinking at the level depth: nose up (the vertical-speed term) */
  b.depth = 18.0;
  cycles(&b, 100);
  assert_true(v->pitch_sp < 0.0);
  for (int i = 0; i < 50; i++) { /* 0.2 m/s down, still shallow */
    b.depth += 0.02;
    cycle(&b);
  }
  assert_true(b.depth < 19.1);
  assert_true(v->pitch_sp > 0.0);
  /* the pitch loop follows: nose below the (positive) setpoint -> aft */
  b.pitch = -5.0;
  cycles(&b, 5);
  assert_true(b.shifter_mm < 0.0);
}

void start_diving(bench_t *b, refctl_mode_t mission, double depth) {
  refctl_config_t c;
  refctl_config_default(&c, mission);
  bench_init(b, &c);
  b->volume = -450.0;
  b->depth = depth;
  cycles(b, 12);
  assert_int_equal(refctl_state(&b->r),
                   mission == REFCTL_MODE_THRUSTER ? REFCTL_ST_LEVEL : REFCTL_ST_DESCEND);
}

void assert_aborted(const bench_t *b, unsigned fault) {
  assert_int_equal(refctl_state(&b->r), REFCTL_ST_SAFE);
  assert_int_equal(refctl_result(&b->r), REFCTL_ABORTED);
  assert_int_equal(b->mode, REFCTL_MODE_ABORT);
  assert_int_equal(b->state, REFCTL_ST_SAFE | REFCTL_STATE_FAULT_BIT);
  assert_true((unsigned)b->faults & fault);
  assert_surfacing(b);
}

static void test_safety_leak(void **state) {
  (void)state;
  static bench_t b;
  start_diving(&b, REFCTL_MODE_HYBRID, 50.0);
  assert_true(fabs(b.rpm - 2000.0) < 0.5);
  b.leak = 1;
  cycle(&b);
  assert_aborted(&b, REFCTL_FAULT_LEAK);
  /* latched: the leak going away does not resume the mission */
  b.leak = 0;
  cycles(&b, 20);
  assert_aborted(&b, REFCTL_FAULT_LEAK);
}

/* No DEPTH frame for 1.0 s: still flying at 1.0 s, safe past it. */
static void test_safety_depth_silence(void **state) {
  (void)state;
  static bench_t b;
  start_diving(&b, REFCTL_MODE_GLIDE, 50.0);
  b.send_depth = 0;
  cycles(&b, 9); /* 0.9 s since the last depth */
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  cycles(&b, 2); /* 1.1 s */
  assert_aborted(&b, REFCTL_FAULT_DEPTH_LOST);
  assert_false((unsigned)b.faults & REFCTL_FAULT_BAD_FRAMES); /* silence, not bad frames */
  assert_int_equal(refctl_counters(&b.r)->lost[CANIO_MSG_DEPTH], 1);
}

/* A bench pause (RUN_STATE 2) of 5 s of the caller's time (a real-time
 * board's clock runs on) with no sensor frame: the controller's own time
 * stands still, so no timeout runs; its commands go on unchanged; after the
 * resume it goes on where it was, and a real silence still trips it. */
static void test_pause_holds_own_time(void **state) {
  (void)state;
  static bench_t b;
  start_diving(&b, REFCTL_MODE_GLIDE, 50.0);
  double ballast = b.ballast_cc;
  b.run_state = 2;
  for (int i = 0; i < 50; i++) { /* heartbeats only, 5 s */
    b.t += 0.1;
    send_hb(&b);
    canio_frame_t out[REFCTL_N_OUT];
    assert_int_equal(refctl_step(&b.r, b.t, out), REFCTL_N_OUT);
    take_commands(&b, out);
    assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
    assert_true(fabs(b.ballast_cc - ballast) < 1e-9);
  }
  assert_int_equal(refctl_counters(&b.r)->pauses, 1);
  assert_int_equal(refctl_counters(&b.r)->lost[CANIO_MSG_DEPTH], 0);
  b.run_state = 1;
  cycles(&b, 20);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  assert_int_equal(b.faults, 0);
  /* the sensor timeout still holds after the pause */
  b.send_depth = 0;
  cycles(&b, 11);
  assert_aborted(&b, REFCTL_FAULT_DEPTH_LOST);
}

/* DEPTH frames that arrive but fail the CRC for a second: counted, ignored,
 * and the sensor is lost: abort (depth lost + bad frames). */
static void test_safety_depth_bad_crc(void **state) {
  (void)state;
  static bench_t b;
  start_diving(&b, REFCTL_MODE_GLIDE, 50.0);
  uint32_t crc0 = refctl_rx_stats(&b.r)->bad_crc;
  b.corrupt_depth = 1;
  b.depth = 150.0; /* what the corrupt frames would say */
  cycles(&b, 9);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  assert_true(fabs(refctl_sensors(&b.r)->depth - 50.0) < 1e-9); /* ignored */
  assert_true((unsigned)b.faults & REFCTL_FAULT_BAD_FRAMES);    /* reported live */
  cycles(&b, 2);
  assert_aborted(&b, REFCTL_FAULT_DEPTH_LOST);
  assert_true((unsigned)b.faults & REFCTL_FAULT_BAD_FRAMES);
  assert_int_equal(refctl_rx_stats(&b.r)->bad_crc - crc0, 11);
  assert_int_equal(refctl_counters(&b.r)->rejected[CANIO_MSG_DEPTH], 11);
  assert_int_equal(refctl_counters(&b.r)->lost_on_rejects, 1);
}

/* DEPTH frames with VALID = 0 are no depth either. */
static void test_safety_depth_invalid(void **state) {
  (void)state;
  static bench_t b;
  start_diving(&b, REFCTL_MODE_GLIDE, 50.0);
  b.depth_valid = 0;
  cycles(&b, 9);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  cycles(&b, 2);
  assert_aborted(&b, REFCTL_FAULT_DEPTH_LOST);
  assert_int_equal(refctl_counters(&b.r)->depth_invalid, 11);
}

static void test_safety_max_depth(void **state) {
  (void)state;
  static bench_t b;
  start_diving(&b, REFCTL_MODE_THRUSTER, 25.0); /* max depth 30 m */
  assert_true(fabs(b.rpm - 500.0) < 0.5);
  b.depth = 29.9;
  cycle(&b);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_LEVEL);
  b.depth = 30.1;
  cycle(&b);
  assert_aborted(&b, REFCTL_FAULT_MAX_DEPTH);
}

/* Real time: no BENCH_HEARTBEAT for bench_timeout -> abort; lockstep (0):
 * not watched here. */
static void test_safety_bench_lost(void **state) {
  (void)state;
  static bench_t b;
  refctl_config_t c = glide_cfg();
  c.bench_timeout = 1.0;
  bench_init(&b, &c);
  cycles(&b, 5);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  canio_frame_t out[REFCTL_N_OUT];
  for (int i = 0; i < 9; i++) { /* sensors, no heartbeat: 0.9 s */
    b.t += 0.1;
    send_depth(&b);
    send_attitude(&b);
    assert_int_equal(refctl_step(&b.r, b.t, out), REFCTL_N_OUT);
  }
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  for (int i = 0; i < 2; i++) { /* 1.1 s */
    b.t += 0.1;
    send_depth(&b);
    assert_int_equal(refctl_step(&b.r, b.t, out), REFCTL_N_OUT);
  }
  take_commands(&b, out);
  assert_aborted(&b, REFCTL_FAULT_BENCH_LOST);
}

/* Rejected frames are counted by kind and by message, and change nothing. */
static void test_bad_frames_counted_and_ignored(void **state) {
  (void)state;
  static bench_t b;
  start_diving(&b, REFCTL_MODE_GLIDE, 50.0);
  const canio_rx_stats_t *st = refctl_rx_stats(&b.r);
  const refctl_counters_t *cn = refctl_counters(&b.r);
  canio_rx_stats_t s0 = *st;
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_DEPTH_VALID] = 1;
  v[CANIO_SIG_DEPTH_DEPTH] = 120.0;
  canio_frame_t f;
  make(&b, CANIO_MSG_DEPTH, v, &f);
  /* bad CRC */
  canio_frame_t g = f;
  g.data[0] ^= 1;
  assert_int_equal(refctl_on_frame(&b.r, &g, b.t), REFCTL_EREJECT);
  /* the good one, then the same again: a stuck counter */
  assert_int_equal(refctl_on_frame(&b.r, &f, b.t), CANIO_MSG_DEPTH);
  assert_true(fabs(refctl_sensors(&b.r)->depth - 120.0) < 1e-9);
  v[CANIO_SIG_DEPTH_DEPTH] = 130.0;
  canio_frame_t h;
  make(&b, CANIO_MSG_DEPTH, v, &h);
  h.data[1] = f.data[1]; /* the previous counter, CRC recomputed */
  h.data[0] = canio_e2e_crc(h.id, h.data, h.len);
  assert_int_equal(refctl_on_frame(&b.r, &h, b.t), REFCTL_EREJECT);
  assert_true(fabs(refctl_sensors(&b.r)->depth - 120.0) < 1e-9);
  /* wrong length */
  g = f;
  g.len = 7;
  assert_int_equal(refctl_on_frame(&b.r, &g, b.t), REFCTL_EREJECT);
  /* unknown identifier, and a controller's own message (not from the bench) */
  g = f;
  g.id = 0x3FF;
  assert_int_equal(refctl_on_frame(&b.r, &g, b.t), REFCTL_EREJECT);
  double be[CANIO_MAX_SIGNALS] = {0};
  be[CANIO_SIG_BE_CMD_TARGET_VOLUME] = 300.0;
  make(&b, CANIO_MSG_BE_CMD, be, &g);
  assert_int_equal(refctl_on_frame(&b.r, &g, b.t), REFCTL_EREJECT);
  /* remote, extended */
  g = f;
  g.flags = CANIO_FLAG_RTR;
  assert_int_equal(refctl_on_frame(&b.r, &g, b.t), REFCTL_EREJECT);
  g = f;
  g.flags = CANIO_FLAG_EXT;
  assert_int_equal(refctl_on_frame(&b.r, &g, b.t), REFCTL_EREJECT);
  /* out of range: pitch 100 deg (raw 10000), CRC right */
  double a[CANIO_MAX_SIGNALS] = {0};
  make(&b, CANIO_MSG_IMU_ATTITUDE, a, &g);
  const canio_signal_t *ps =
      &canio_messages[CANIO_MSG_IMU_ATTITUDE].signals[CANIO_SIG_IMU_ATTITUDE_PITCH];
  canio_set_raw(g.data, ps, 10000u);
  g.data[0] = canio_e2e_crc(g.id, g.data, g.len);
  double pitch0 = refctl_sensors(&b.r)->pitch;
  assert_int_equal(refctl_on_frame(&b.r, &g, b.t), REFCTL_EREJECT);
  assert_true(refctl_sensors(&b.r)->pitch == pitch0);
  /* a counter jump is accepted, the lost frames counted */
  make(&b, CANIO_MSG_DEPTH, v, &g);
  make(&b, CANIO_MSG_DEPTH, v, &g);
  assert_int_equal(refctl_on_frame(&b.r, &g, b.t), CANIO_MSG_DEPTH);

  assert_int_equal(st->bad_crc - s0.bad_crc, 1);
  assert_int_equal(st->counter_stuck - s0.counter_stuck, 1);
  assert_int_equal(st->wrong_len - s0.wrong_len, 1);
  assert_int_equal(st->unknown_id - s0.unknown_id, 2);
  assert_int_equal(st->rtr - s0.rtr, 1);
  assert_int_equal(st->ext - s0.ext, 1);
  assert_int_equal(st->out_of_range - s0.out_of_range, 1);
  assert_int_equal(st->counter_jump - s0.counter_jump, 1);
  /* the last accepted DEPTH had counter n; the stuck one took n+2 from the
   * sender, the skipped one n+3: n+4 arrives, two frames lost */
  assert_int_equal(st->frames_lost - s0.frames_lost, 2);
  assert_int_equal(cn->rejected[CANIO_MSG_DEPTH], 4); /* crc, stuck, length, remote */
  assert_int_equal(cn->rejected[CANIO_MSG_IMU_ATTITUDE], 1);
  assert_int_equal(cn->rejected_other, 3); /* unknown id, BE_CMD (not the bench's), extended */
  /* the mission goes on */
  cycles(&b, 3);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  assert_int_equal(refctl_on_frame(&b.r, NULL, b.t), REFCTL_EINVAL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_defaults_and_init),
      cmocka_unit_test(test_descend_command),
      cmocka_unit_test(test_heading_hold_sign),
      cmocka_unit_test(test_shifter_pi),
      cmocka_unit_test(test_turn_early),
      cmocka_unit_test(test_turn_hold_when_pump_is_faster),
      cmocka_unit_test(test_altitude_turn),
      cmocka_unit_test(test_hybrid_turn),
      cmocka_unit_test(test_surfacing_cycles_done),
      cmocka_unit_test(test_thruster_depth_hold),
      cmocka_unit_test(test_safety_leak),
      cmocka_unit_test(test_safety_depth_silence),
      cmocka_unit_test(test_pause_holds_own_time),
      cmocka_unit_test(test_safety_depth_bad_crc),
      cmocka_unit_test(test_safety_depth_invalid),
      cmocka_unit_test(test_safety_max_depth),
      cmocka_unit_test(test_safety_bench_lost),
      cmocka_unit_test(test_bad_frames_counted_and_ignored),
      cmocka_unit_test(test_output_frames),
      cmocka_unit_test(test_hello_handshake),
      cmocka_unit_test(test_waiting_heartbeats_change_nothing),
      cmocka_unit_test(test_duration),
      cmocka_unit_test(test_no_depth_at_start),
      cmocka_unit_test(test_mission_heading),
      cmocka_unit_test(test_mission_fields_not_flagged),
      cmocka_unit_test(test_mission_rejected),
      cmocka_unit_test(test_mission_surface_resume),
      cmocka_unit_test(test_mission_after_abort),
      cmocka_unit_test(test_mission_glide_new_target),
      cmocka_unit_test(test_mission_shallower_target_while_deep),
      cmocka_unit_test(test_mission_thruster_level_depth),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
