/* test_controller: mission commands (MISSION_CMD). */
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

/* ---- mission commands (MISSION_CMD) ----------------------------------------------------- */
/* SET with HEADING: the heading setpoint changes at once (the next step's
 * rudder); the repetitions change nothing more. */
void test_mission_heading(void **state) {
  (void)state;
  static bench_t b;
  start_diving(&b, REFCTL_MODE_GLIDE, 30.0);
  assert_true(fabs(b.rudder_deg) < 0.01); /* on 90 deg */
  for (int i = 0; i < 3; i++)
    assert_int_equal(send_mission(&b, REFCTL_CMD_SET, REFCTL_FIELD_HEADING, 100.0, 0, 0),
                     CANIO_MSG_MISSION_CMD);
  cycle(&b);
  const refctl_view_t *v = refctl_view(&b.r);
  assert_true(fabs(v->heading_sp / DEGR - 100.0) < 1e-9);
  assert_true(fabs(b.rudder_deg - 10.0) < 0.05); /* 10 deg below the setpoint */
  assert_int_equal(refctl_counters(&b.r)->mission_cmds, 3);
  assert_int_equal(refctl_counters(&b.r)->mission_cmds_rejected, 0);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  assert_int_equal(b.faults, 0);
}

/* Fields not flagged in FIELDS are ignored, whatever they carry; COMMAND 0
 * (none) and a SET with no field change nothing either. */
void test_mission_fields_not_flagged(void **state) {
  (void)state;
  static bench_t b;
  start_diving(&b, REFCTL_MODE_GLIDE, 30.0);
  const refctl_config_t *c = &b.r.cfg;
  double pitch_sp = refctl_view(&b.r)->pitch_sp;
  assert_int_equal(send_mission(&b, REFCTL_CMD_SET, REFCTL_FIELD_HEADING, 120.0, 50.0, 20.0),
                   CANIO_MSG_MISSION_CMD);
  assert_int_equal(send_mission(&b, REFCTL_CMD_NONE, 0x07, 200.0, 60.0, 25.0),
                   CANIO_MSG_MISSION_CMD);
  assert_int_equal(send_mission(&b, REFCTL_CMD_SET, 0, 200.0, 60.0, 25.0), CANIO_MSG_MISSION_CMD);
  cycle(&b);
  assert_true(fabs(c->heading / DEGR - 120.0) < 1e-9);
  assert_true(fabs(c->target_depth - 200.0) < 1e-9);
  assert_true(fabs(c->max_depth - 210.0) < 1e-9);
  assert_true(fabs(c->path_angle / DEGR - 35.0) < 1e-9);
  assert_true(fabs(refctl_view(&b.r)->pitch_sp - pitch_sp) < 1e-12);
  /* the other way round: the depth flagged, not the heading */
  assert_int_equal(send_mission(&b, REFCTL_CMD_SET, REFCTL_FIELD_TARGET_DEPTH, 0.0, 150.0, 0.0),
                   CANIO_MSG_MISSION_CMD);
  cycle(&b);
  assert_true(fabs(c->heading / DEGR - 120.0) < 1e-9);
  assert_true(fabs(c->target_depth - 150.0) < 1e-9);
  assert_true(fabs(c->path_angle / DEGR - 35.0) < 1e-9);
  assert_int_equal(refctl_counters(&b.r)->mission_cmds, 4);
}

/* Refused as a whole and counted: values the mission cannot take, a
 * reserved FIELDS bit (3: RPM, not in the message), an unknown COMMAND.
 * Frames that fail the receive checks (bad CRC, a value outside its signal's
 * range) are rejected before, counted by kind and by message. */
void test_mission_rejected(void **state) {
  (void)state;
  static bench_t b;
  start_diving(&b, REFCTL_MODE_GLIDE, 30.0);
  const refctl_config_t *c = &b.r.cfg;
  const refctl_counters_t *cn = refctl_counters(&b.r);
  const unsigned all = REFCTL_FIELD_HEADING | REFCTL_FIELD_TARGET_DEPTH | REFCTL_FIELD_PATH_ANGLE;
  /* one bad field refuses the good ones with it */
  assert_int_equal(send_mission(&b, REFCTL_CMD_SET, all, 180.0, 700.0, 30.0), REFCTL_ECOMMAND);
  assert_int_equal(send_mission(&b, REFCTL_CMD_SET, all, 180.0, 0.0, 30.0), REFCTL_ECOMMAND);
  assert_int_equal(send_mission(&b, REFCTL_CMD_SET, all, 180.0, 100.0, 0.5), REFCTL_ECOMMAND);
  assert_int_equal(send_mission(&b, REFCTL_CMD_SET, REFCTL_FIELD_HEADING | 0x08u, 180.0, 0, 0),
                   REFCTL_ECOMMAND);
  assert_int_equal(send_mission(&b, 7, 0, 0, 0, 0), REFCTL_ECOMMAND);
  assert_int_equal(cn->mission_cmds_rejected, 5);
  assert_int_equal(cn->mission_cmds, 0);
  cycle(&b);
  assert_int_equal(b.faults, 0); /* a refused command is no bad frame */
  /* bad CRC */
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_MISSION_CMD_COMMAND] = REFCTL_CMD_SET;
  v[CANIO_SIG_MISSION_CMD_FIELDS] = REFCTL_FIELD_HEADING;
  v[CANIO_SIG_MISSION_CMD_HEADING] = 180.0;
  canio_frame_t f;
  make(&b, CANIO_MSG_MISSION_CMD, v, &f);
  f.data[0] ^= 0x21;
  uint32_t crc0 = refctl_rx_stats(&b.r)->bad_crc, range0 = refctl_rx_stats(&b.r)->out_of_range;
  assert_int_equal(refctl_on_frame(&b.r, &f, b.t), REFCTL_EREJECT);
  /* heading raw 36000 = 360.00 deg: outside the signal's range, CRC right */
  make(&b, CANIO_MSG_MISSION_CMD, v, &f);
  canio_set_raw(f.data,
                &canio_messages[CANIO_MSG_MISSION_CMD].signals[CANIO_SIG_MISSION_CMD_HEADING],
                36000u);
  f.data[0] = canio_e2e_crc(f.id, f.data, f.len);
  assert_int_equal(refctl_on_frame(&b.r, &f, b.t), REFCTL_EREJECT);
  assert_int_equal(refctl_rx_stats(&b.r)->bad_crc - crc0, 1);
  assert_int_equal(refctl_rx_stats(&b.r)->out_of_range - range0, 1);
  assert_int_equal(cn->rejected[CANIO_MSG_MISSION_CMD], 2);
  assert_int_equal(cn->mission_cmds_rejected, 5);
  cycle(&b);
  assert_true((unsigned)b.faults & REFCTL_FAULT_BAD_FRAMES); /* live, as any bad frame */
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  assert_true(fabs(c->heading / DEGR - 90.0) < 1e-9);
  assert_true(fabs(c->target_depth - 200.0) < 1e-9);
  assert_true(fabs(c->path_angle / DEGR - 35.0) < 1e-9);
  /* an explicit max depth: no command moves it, a target at or beyond it is refused */
  refctl_config_t e = glide_cfg();
  e.max_depth = 150.0;
  e.max_depth_auto = 0;
  bench_init(&b, &e);
  cycles(&b, 2);
  assert_int_equal(send_mission(&b, REFCTL_CMD_SET, REFCTL_FIELD_TARGET_DEPTH, 0, 150.0, 0),
                   REFCTL_ECOMMAND);
  assert_int_equal(send_mission(&b, REFCTL_CMD_SET, REFCTL_FIELD_TARGET_DEPTH, 0, 145.0, 0),
                   CANIO_MSG_MISSION_CMD);
  assert_true(fabs(b.r.cfg.target_depth - 145.0) < 1e-9);
  assert_true(fabs(b.r.cfg.max_depth - 150.0) < 1e-9);
}

/* SURFACE: state surfacing, MODE surface, no fault; buoyant, thruster off;
 * the dive pitch held while still heavy, then the climb; at the surface
 * done (mission complete).  RESUME: a new descent. */
void test_mission_surface_resume(void **state) {
  (void)state;
  static bench_t b;
  start_diving(&b, REFCTL_MODE_HYBRID, 50.0);
  assert_true(fabs(b.rpm - 2000.0) < 0.5);
  for (int i = 0; i < 3; i++)
    assert_int_equal(send_mission(&b, REFCTL_CMD_SURFACE, 0, 0, 0, 0), CANIO_MSG_MISSION_CMD);
  cycle(&b);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_SURFACING);
  assert_int_equal(b.state, REFCTL_ST_SURFACING); /* no fault bit */
  assert_int_equal(b.mode, REFCTL_MODE_SURFACE);
  assert_int_equal(b.faults, 0);
  assert_int_equal(refctl_faults(&b.r), 0);
  assert_int_equal(refctl_result(&b.r), REFCTL_RUNNING);
  assert_true(fabs(b.ballast_cc - 450.0) < 0.05);
  assert_true(fabs(b.rpm) < 0.5);
  const refctl_view_t *v = refctl_view(&b.r);
  assert_true(fabs(v->pitch_sp / DEGR + (35.0 - 0.70)) < 1e-9); /* heavy: the dive pitch */
  /* through neutral: climb */
  b.volume = 5.0;
  cycle(&b);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_SURFACING);
  assert_true(fabs(v->pitch_sp / DEGR - (35.0 - 0.70)) < 1e-9);
  while (b.depth > 0.5 && refctl_state(&b.r) == REFCTL_ST_SURFACING) {
    b.depth -= 0.5;
    cycle(&b);
    assert_int_equal(b.faults, 0);
  }
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DONE);
  assert_int_equal(b.state, REFCTL_ST_DONE);
  assert_int_equal(b.mode, REFCTL_MODE_SURFACE);
  assert_int_equal(refctl_result(&b.r), REFCTL_COMPLETE);
  /* the interrupted cycle is not counted */
  assert_int_equal(refctl_cycles_done(&b.r), 0);
  /* a late repetition: nothing */
  send_mission(&b, REFCTL_CMD_SURFACE, 0, 0, 0, 0);
  cycles(&b, 10);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DONE);
  assert_true(fabs(b.ballast_cc - 450.0) < 0.05 && fabs(b.rpm) < 0.5);
  for (int i = 0; i < 3; i++)
    assert_int_equal(send_mission(&b, REFCTL_CMD_RESUME, 0, 0, 0, 0), CANIO_MSG_MISSION_CMD);
  cycle(&b);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  assert_int_equal(b.mode, REFCTL_MODE_HYBRID);
  assert_int_equal(refctl_result(&b.r), REFCTL_RUNNING);
  assert_true(fabs(b.ballast_cc + 450.0) < 0.05);
  assert_true(fabs(b.rpm - 2000.0) < 0.5);
  /* RESUME without a SURFACE before it: nothing to resume */
  send_mission(&b, REFCTL_CMD_RESUME, 0, 0, 0, 0);
  cycle(&b);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  assert_int_equal(refctl_counters(&b.r)->mission_cmds, 8);
}

/* A safety abort stays an abort: SURFACE and RESUME do not leave it. */
void test_mission_after_abort(void **state) {
  (void)state;
  static bench_t b;
  start_diving(&b, REFCTL_MODE_GLIDE, 50.0);
  b.leak = 1;
  cycle(&b);
  assert_aborted(&b, REFCTL_FAULT_LEAK);
  send_mission(&b, REFCTL_CMD_SURFACE, 0, 0, 0, 0);
  cycle(&b);
  send_mission(&b, REFCTL_CMD_RESUME, 0, 0, 0, 0);
  cycle(&b);
  assert_aborted(&b, REFCTL_FAULT_LEAK);
}

/* A glide that receives a new target depth turns at it: the turn comes at
 * the new target less the predicted overshoot and the aim; the defaulted max
 * depth follows (target + 10 m). */
void test_mission_glide_new_target(void **state) {
  (void)state;
  static bench_t b;
  start_diving(&b, REFCTL_MODE_GLIDE, 0.5);
  assert_true(ramp_until_turn(&b, 0.5, 0.5, 20.0) < 0.0);
  assert_int_equal(send_mission(&b, REFCTL_CMD_SET, REFCTL_FIELD_TARGET_DEPTH, 0, 100.0, 0),
                   CANIO_MSG_MISSION_CMD);
  double turn = ramp_until_turn(&b, b.depth, 0.5, 210.0);
  double predicted = 0.5 * 90.0 * b.r.cfg.overshoot_factor;
  assert_true(fabs((100.0 - turn) - (predicted + b.r.cfg.turn_aim)) < 1.5);
  assert_true(fabs(refctl_view(&b.r)->depth_sp - 100.0) < 1e-9);
  assert_true(fabs(b.r.cfg.max_depth - 110.0) < 1e-9);
  /* deeper again, in the turn: the limit follows at once; the turn keeps
   * the target it started with (no hold of the engine for the new one) */
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_TURN);
  assert_int_equal(send_mission(&b, REFCTL_CMD_SET, REFCTL_FIELD_TARGET_DEPTH, 0, 300.0, 0),
                   CANIO_MSG_MISSION_CMD);
  assert_true(fabs(b.r.cfg.max_depth - 310.0) < 1e-9);
  b.depth += 0.05;
  cycle(&b);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_TURN);
  assert_int_equal(refctl_view(&b.r)->turn_hold, 0);
  assert_true(fabs(b.ballast_cc - 450.0) < 0.05);
  assert_int_equal(b.faults, 0);
}

/* A shallower target while deep: the turn comes at once, and the tighter
 * defaulted max depth waits until the deepest point to come is above it (a
 * command must not trip the limit it moves); the path angle changes the
 * pitch setpoint at once. */
void test_mission_shallower_target_while_deep(void **state) {
  (void)state;
  static bench_t b;
  start_diving(&b, REFCTL_MODE_GLIDE, 40.0);
  assert_true(ramp_until_turn(&b, 40.0, 0.5, 120.0) < 0.0);
  assert_int_equal(send_mission(&b, REFCTL_CMD_SET, REFCTL_FIELD_PATH_ANGLE, 0, 0, 25.0),
                   CANIO_MSG_MISSION_CMD);
  cycle(&b);
  const refctl_view_t *v = refctl_view(&b.r);
  assert_true(fabs(v->pitch_sp / DEGR + (25.0 - 0.70)) < 1e-9);
  assert_int_equal(send_mission(&b, REFCTL_CMD_SET, REFCTL_FIELD_TARGET_DEPTH, 0, 50.0, 0),
                   CANIO_MSG_MISSION_CMD);
  b.depth += 0.05;
  cycle(&b);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_TURN);
  assert_true(fabs(v->turn_depth - b.depth) < 1e-9);
  assert_true(fabs(b.r.cfg.max_depth - 210.0) < 1e-9); /* not yet: 60 m would trip now */
  /* still sinking after the turn started, deeper than 60 m: no abort */
  for (int i = 0; i < 100; i++) {
    b.depth += 0.03;
    cycle(&b);
  }
  assert_int_equal(b.faults, 0);
  assert_true(fabs(b.r.cfg.max_depth - 210.0) < 1e-9);
  /* through neutral, rising: once shallower than 60 m, 60 m is the limit */
  b.volume = 10.0;
  while (b.depth > 59.0) {
    b.depth -= 0.1;
    cycle(&b);
  }
  cycle(&b);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_ASCEND);
  assert_true(fabs(b.r.cfg.max_depth - 60.0) < 1e-9);
  assert_true(fabs(v->pitch_sp / DEGR - (25.0 - 0.70)) < 1e-9); /* the new angle, climbing */
  assert_int_equal(b.faults, 0);
}

/* Thruster mission: a new target depth is the level depth of the current
 * leg: the depth hold follows at the next step. */
void test_mission_thruster_level_depth(void **state) {
  (void)state;
  static bench_t b;
  start_diving(&b, REFCTL_MODE_THRUSTER, 20.0);
  cycles(&b, 20);
  const refctl_view_t *v = refctl_view(&b.r);
  assert_true(fabs(v->pitch_sp) < 1.0 * DEGR);
  assert_int_equal(send_mission(&b, REFCTL_CMD_SET, REFCTL_FIELD_TARGET_DEPTH, 0, 40.0, 0),
                   CANIO_MSG_MISSION_CMD);
  cycle(&b);
  assert_true(fabs(v->pitch_sp / DEGR + 15.0) < 1e-6); /* 20 m shallow: nose down, limited */
  assert_true(fabs(b.r.cfg.max_depth - 50.0) < 1e-9);
  b.depth = 45.0; /* beyond the old limit (30 m), within the new */
  cycle(&b);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_LEVEL);
  /* SURFACE: thruster off */
  send_mission(&b, REFCTL_CMD_SURFACE, 0, 0, 0, 0);
  cycle(&b);
  assert_int_equal(b.state, REFCTL_ST_SURFACING);
  assert_true(fabs(b.rpm) < 0.5);
  assert_true(fabs(b.ballast_cc - 450.0) < 0.05);
}
