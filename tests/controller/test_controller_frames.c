/* test_controller: the frames a step puts out, the lockstep start
 * handshake, the mission's duration and a depth that never comes. */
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

/* Five frames per step, in order, heartbeat last; all pass the bench's
 * checks; every counter advances by one per step. */
void test_output_frames(void **state) {
  (void)state;
  static bench_t b;
  refctl_config_t c = glide_cfg();
  bench_init(&b, &c);
  static const uint32_t ids[REFCTL_N_OUT] = {CANIO_ID_BE_CMD, CANIO_ID_MS_CMD, CANIO_ID_RUDDER_CMD,
                                             CANIO_ID_THRUSTER_CMD, CANIO_ID_CTRL_HEARTBEAT};
  int prev = -1;
  for (int k = 0; k < 40; k++) {
    cycle(&b);
    assert_int_equal(b.frames_ok, REFCTL_N_OUT);
    for (int i = 0; i < REFCTL_N_OUT; i++)
      assert_int_equal(b.ids[i], ids[i]);
    if (prev >= 0) assert_int_equal(b.hb_counter, (prev + 1) & 0x0F);
    prev = b.hb_counter;
    assert_true(fabs(b.echo - b.t) < 1e-6); /* the step answers the cycle's heartbeat */
  }
  const canio_rx_stats_t *st = &b.rx.stats;
  assert_int_equal(st->ok, 40 * REFCTL_N_OUT);
  assert_int_equal(st->bad_crc + st->counter_stuck + st->counter_jump + st->out_of_range, 0);
  assert_int_equal(refctl_counters(&b.r)->steps, 40);
  /* the signal path: safe frames, same order, counters continue */
  canio_frame_t out[REFCTL_N_OUT];
  assert_int_equal(refctl_safe_frames(&b.r, out), REFCTL_N_OUT);
  take_commands(&b, out);
  assert_int_equal(b.frames_ok, REFCTL_N_OUT);
  assert_int_equal(b.hb_counter, (prev + 1) & 0x0F);
  assert_int_equal(b.state, REFCTL_ST_SAFE); /* no fault bit */
  assert_int_equal(b.mode, REFCTL_MODE_SURFACE);
  assert_surfacing(&b);
}

/* The lockstep start handshake: a waiting heartbeat (RUN_STATE 0) is
 * answered with CTRL_HEARTBEAT alone, echoing its SIM_TIME, and no step
 * runs; the first running heartbeat then steps.  Before any heartbeat the
 * echo is 0 (real time). */
void test_hello_handshake(void **state) {
  (void)state;
  static bench_t b;
  refctl_config_t c = glide_cfg();
  bench_init(&b, &c);
  canio_frame_t out[REFCTL_N_OUT];
  assert_int_equal(refctl_hello(NULL, out), REFCTL_EINVAL);
  assert_int_equal(refctl_hello(&b.r, out), 1); /* before any heartbeat: echo 0 */
  take_frames(&b, out, 1);
  assert_int_equal(b.frames_ok, 1);
  assert_int_equal(b.ids[0], CANIO_ID_CTRL_HEARTBEAT);
  assert_true(b.echo == 0.0);
  assert_int_equal(b.state, REFCTL_ST_INIT);
  b.run_state = 0;
  for (int k = 0; k < 3; k++) { /* three waiting heartbeats at SIM_TIME 0 */
    send_hb(&b);
    assert_int_equal(refctl_hello(&b.r, out), 1);
    take_frames(&b, out, 1);
    assert_int_equal(b.frames_ok, 1);
    assert_true(b.echo == 0.0);
  }
  assert_int_equal(refctl_counters(&b.r)->steps, 0);
  assert_int_equal(refctl_counters(&b.r)->hellos, 4);
  assert_int_equal(b.rx.stats.counter_jump + b.rx.stats.counter_stuck, 0);
  b.run_state = 1;
  cycle(&b);
  assert_int_equal(refctl_counters(&b.r)->steps, 1);
  assert_true(fabs(b.echo - 0.1) < 1e-9);
  assert_int_equal(b.frames_ok, REFCTL_N_OUT);
  /* a step before any heartbeat (real time) answers SIM_TIME 0 */
  static bench_t rt;
  bench_init(&rt, &c);
  assert_int_equal(refctl_step(&rt.r, 0.1, out), REFCTL_N_OUT);
  take_commands(&rt, out);
  assert_true(rt.echo == 0.0);
}

/* The number of waiting heartbeats a controller happens to see never
 * changes what it computes: two controllers, the same cycles, one of them
 * also handed waiting heartbeats (at the start, and again mid-dive as after
 * a restart of the bench's wait), command the same, step for step. */
void test_waiting_heartbeats_change_nothing(void **state) {
  (void)state;
  static bench_t a, w;
  refctl_config_t c = glide_cfg();
  bench_init(&a, &c);
  bench_init(&w, &c);
  canio_frame_t out[REFCTL_N_OUT];
  for (int k = 0; k < 600; k++) {
    int waits = k == 0 ? 5 : k == 300 ? 2 : 0;
    for (int i = 0; i < waits; i++) { /* the waiting heartbeats, at the current SIM_TIME */
      w.run_state = 0;
      send_hb(&w);
      assert_int_equal(refctl_hello(&w.r, out), 1);
      w.run_state = 1;
    }
    /* the same plant for both (a depth ramp, a pitch wobble) */
    a.depth = w.depth = 0.3 + 0.25 * k;
    a.pitch = w.pitch = -25.0 + 3.0 * sin(0.05 * k);
    a.q = w.q = 0.15 * cos(0.05 * k);
    a.volume = w.volume = k < 40 ? 450.0 - 22.5 * k : -450.0;
    cycle(&a);
    cycle(&w);
    const refctl_view_t *va = refctl_view(&a.r), *vw = refctl_view(&w.r);
    assert_true(va->cmd_ballast == vw->cmd_ballast && va->cmd_shifter == vw->cmd_shifter);
    assert_true(va->cmd_rudder == vw->cmd_rudder && va->cmd_rpm == vw->cmd_rpm);
    assert_true(va->ms_integral == vw->ms_integral && va->vz == vw->vz);
    assert_int_equal(va->state, vw->state);
    assert_true(a.ballast_cc == w.ballast_cc && a.shifter_mm == w.shifter_mm && a.echo == w.echo);
    assert_int_equal(a.state, w.state);
  }
  assert_int_equal(refctl_state(&a.r), REFCTL_ST_TURN); /* it got somewhere */
  assert_int_equal(refctl_counters(&a.r)->steps, refctl_counters(&w.r)->steps);
  assert_int_equal(refctl_counters(&w.r)->hellos, 7);
}

/* --duration: the glide gives up (surfacing, safe without faults); the
 * thruster mission completes. */
void test_duration(void **state) {
  (void)state;
  static bench_t b;
  refctl_config_t c = glide_cfg();
  c.duration = 5.0;
  bench_init(&b, &c);
  cycles(&b, 45);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_DESCEND);
  cycles(&b, 10);
  assert_int_equal(refctl_result(&b.r), REFCTL_GAVE_UP);
  assert_int_equal(b.state, REFCTL_ST_SAFE);
  assert_int_equal(b.mode, REFCTL_MODE_SURFACE);
  assert_int_equal(b.faults, 0);
  assert_surfacing(&b);
  refctl_config_default(&c, REFCTL_MODE_THRUSTER);
  c.duration = 5.0;
  bench_init(&b, &c);
  cycles(&b, 60);
  assert_int_equal(refctl_result(&b.r), REFCTL_COMPLETE);
  assert_int_equal(b.state, REFCTL_ST_DONE);
  assert_true(fabs(b.rpm) < 0.5);
}

/* A depth that never comes after the bench started: abort after 1 s. */
void test_no_depth_at_start(void **state) {
  (void)state;
  static bench_t b;
  refctl_config_t c = glide_cfg();
  bench_init(&b, &c);
  b.send_depth = 0;
  cycles(&b, 10);
  assert_int_equal(refctl_state(&b.r), REFCTL_ST_INIT);
  cycles(&b, 2);
  assert_aborted(&b, REFCTL_FAULT_DEPTH_LOST);
}
