/* The HUG CAN protocol: table consistency, bit-exact pack/unpack, CRC,
 * counters, receive checks by kind, DBC in step with the table, bus load. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hug/can_io.h"

/* Bitwise CRC-8 SAE J1850, independent of the library's table. */
static uint8_t crc_ref(const uint8_t *d, size_t n) {
  uint8_t c = 0xFF;
  for (size_t i = 0; i < n; i++) {
    c ^= d[i];
    for (int b = 0; b < 8; b++)
      c = (uint8_t)((c & 0x80) ? (c << 1) ^ 0x1D : c << 1);
  }
  return (uint8_t)(c ^ 0xFF);
}

static void test_crc(void **state) {
  (void)state;
  /* the catalogued check value of CRC-8/SAE-J1850 */
  assert_int_equal(canio_crc8_j1850((const uint8_t *)"123456789", 9), 0x4B);
  uint8_t buf[10];
  for (int k = 0; k < 1000; k++) {
    for (int i = 0; i < 10; i++)
      buf[i] = (uint8_t)(rand() & 0xFF);
    assert_int_equal(canio_crc8_j1850(buf, 10), crc_ref(buf, 10));
  }
  /* the E2E CRC covers id low, id high, data[1..] */
  uint8_t d[8] = {0, 1, 2, 3, 4, 5, 6, 7}, in[9] = {0x10, 0x02, 1, 2, 3, 4, 5, 6, 7};
  assert_int_equal(canio_e2e_crc(0x210, d, 8), crc_ref(in, 9));
}

/* Every signal fits its message, no two overlap, ranges are representable,
 * ids are sorted, unique and 11-bit, names are unique. */
static void test_table_consistent(void **state) {
  (void)state;
  assert_true(CANIO_MSG_COUNT >= 20);
  for (int i = 0; i < CANIO_MSG_COUNT; i++) {
    const canio_message_t *m = &canio_messages[i];
    assert_true(m->id < 0x800);
    if (i) assert_true(m->id > canio_messages[i - 1].id);
    assert_true(m->len >= 2 && m->len <= 8);
    assert_true(m->cycle_ms > 0);
    assert_true(m->n_signals <= CANIO_MAX_SIGNALS);
    assert_int_equal(canio_find(m->id), i);
    assert_string_equal(m->signals[0].name, "CRC");
    assert_int_equal(m->signals[0].role, CANIO_ROLE_CRC);
    assert_string_equal(m->signals[1].name, "COUNTER");
    uint8_t used[64] = {0};
    for (int k = 0; k < m->n_signals; k++) {
      const canio_signal_t *s = &m->signals[k];
      for (int j = 0; j < k; j++)
        assert_string_not_equal(s->name, m->signals[j].name);
      /* walk the bits of the signal */
      int pos = s->start;
      for (int b = 0; b < s->length; b++) {
        int p = s->byte_order == CANIO_INTEL ? s->start + b : pos;
        if (p >= 8 * m->len) fail_msg("%s.%s runs past the payload", m->name, s->name);
        if (used[p]) fail_msg("%s.%s overlaps another signal at bit %d", m->name, s->name, p);
        used[p] = 1;
        pos = (pos & 7) == 0 ? pos + 15 : pos - 1;
      }
      double rmin = s->is_signed ? -ldexp(1.0, s->length - 1) : 0.0;
      double rmax = s->is_signed ? ldexp(1.0, s->length - 1) - 1 : ldexp(1.0, s->length) - 1;
      double pmin = rmin * s->factor + s->offset, pmax = rmax * s->factor + s->offset;
      if (s->min < pmin - 1e-9 || s->max > pmax + 1e-9)
        fail_msg("%s.%s range [%g, %g] not representable ([%g, %g])", m->name, s->name, s->min,
                 s->max, pmin, pmax);
    }
  }
  assert_int_equal(canio_find(0x7FF), -1);
}

/* The resolution requirements. */
static void test_resolution(void **state) {
  (void)state;
  const canio_signal_t *d = &canio_messages[CANIO_MSG_DEPTH].signals[CANIO_SIG_DEPTH_DEPTH];
  assert_true(d->factor <= 0.01 && d->max >= 300.0);
  const canio_signal_t *r =
      &canio_messages[CANIO_MSG_IMU_ATTITUDE].signals[CANIO_SIG_IMU_ATTITUDE_ROLL];
  assert_true(r->factor <= 0.01);
  const canio_signal_t *v =
      &canio_messages[CANIO_MSG_DVL_VELOCITY].signals[CANIO_SIG_DVL_VELOCITY_VX];
  assert_true(v->factor <= 0.001 && strcmp(v->unit, "m/s") == 0);
}

/* Packs v with the counter into *f and checks it against a hand-computed
 * identifier and 8-byte payload (byte 0, the CRC, computed here by crc_ref
 * over the identifier and bytes 1..7). */
static void assert_packs_to(int msg, const double *v, uint8_t counter, uint32_t id,
                            const uint8_t payload[8], canio_frame_t *f) {
  assert_int_equal(canio_pack(msg, v, counter, f), 0);
  assert_int_equal(f->id, id);
  assert_int_equal(f->len, 8);
  uint8_t in[9] = {(uint8_t)(id & 0xFF), (uint8_t)(id >> 8)}, expect[8];
  memcpy(in + 2, payload + 1, 7);
  memcpy(expect, payload, 8);
  expect[0] = crc_ref(in, 9);
  assert_memory_equal(f->data, expect, 8);
}

/* Hand-computed frame: IMU_ATTITUDE roll 1.23, pitch -4.56, heading 359.99. */
static void test_bit_exact_intel(void **state) {
  (void)state;
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_IMU_ATTITUDE_ROLL] = 1.23;
  v[CANIO_SIG_IMU_ATTITUDE_PITCH] = -4.56;
  v[CANIO_SIG_IMU_ATTITUDE_HEADING] = 359.99;
  canio_frame_t f;
  static const uint8_t payload[8] = {0, 0x05, 0x7B, 0x00, 0x38, 0xFE, 0x9F, 0x8C};
  assert_packs_to(CANIO_MSG_IMU_ATTITUDE, v, 5, 0x210, payload, &f);
}

/* Motorola (big endian): BATTERY.ENERGY 123.4 Wh = raw 0x04D2, MSB at bit 55. */
static void test_bit_exact_motorola(void **state) {
  (void)state;
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_BATTERY_VOLTAGE] = 24.5;
  v[CANIO_SIG_BATTERY_CURRENT] = -1.5;
  v[CANIO_SIG_BATTERY_ENERGY] = 123.4;
  canio_frame_t f;
  assert_int_equal(canio_pack(CANIO_MSG_BATTERY, v, 0, &f), 0);
  assert_int_equal(f.data[6], 0x04);
  assert_int_equal(f.data[7], 0xD2);
  assert_int_equal(f.data[2], 0x92); /* 2450 = 0x0992 */
  assert_int_equal(f.data[3], 0x09);
  assert_int_equal(f.data[4], 0x6A); /* -150 = 0xFF6A */
  assert_int_equal(f.data[5], 0xFF);
  double o[CANIO_MAX_SIGNALS];
  assert_int_equal(canio_unpack(&f, o), CANIO_MSG_BATTERY);
  assert_true(fabs(o[CANIO_SIG_BATTERY_ENERGY] - 123.4) < 1e-9);
  assert_true(fabs(o[CANIO_SIG_BATTERY_CURRENT] + 1.5) < 1e-9);
}

/* MISSION_CMD, hand-computed: SET (1), FIELDS 0x07, heading 123.45 deg (raw
 * 12345 = 0x3039 at bit 24), target depth 50.5 m (raw 505 = 0x01F9 at bit
 * 40), path angle 30.5 deg (raw 61 = 0x3D at bit 56), counter 2; then back,
 * through the controller's receive checks (it accepts the bench's messages;
 * the bench's own receiver does not take it). */
/* CTRL_HEARTBEAT: 8 bytes; SIM_TIME_ECHO at bits 32..63, the encoding of
 * BENCH_HEARTBEAT.SIM_TIME (a SIM_TIME packed by the one comes back
 * unchanged through the other), little endian. */
static void test_ctrl_heartbeat_layout(void **state) {
  (void)state;
  const canio_message_t *m = &canio_messages[CANIO_MSG_CTRL_HEARTBEAT];
  assert_int_equal(m->id, 0x100);
  assert_int_equal(m->len, 8);
  assert_int_equal(m->sender, CANIO_NODE_CONTROLLER);
  const canio_signal_t *e = &m->signals[CANIO_SIG_CTRL_HEARTBEAT_SIM_TIME_ECHO];
  const canio_signal_t *t =
      &canio_messages[CANIO_MSG_BENCH_HEARTBEAT].signals[CANIO_SIG_BENCH_HEARTBEAT_SIM_TIME];
  assert_string_equal(e->name, "SIM_TIME_ECHO");
  assert_int_equal(e->start, 32);
  assert_int_equal(e->length, 32);
  assert_int_equal(e->byte_order, CANIO_INTEL);
  assert_int_equal(e->is_signed, 0);
  assert_true(e->factor == t->factor && e->offset == t->offset && e->min == t->min &&
              e->max == t->max && e->length == t->length);
  assert_string_equal(e->unit, "s");
  double v[CANIO_MAX_SIGNALS] = {0}, o[CANIO_MAX_SIGNALS];
  v[CANIO_SIG_CTRL_HEARTBEAT_MODE] = 1;
  v[CANIO_SIG_CTRL_HEARTBEAT_STATE] = 2;
  v[CANIO_SIG_CTRL_HEARTBEAT_FAULTS] = 0x10;
  v[CANIO_SIG_CTRL_HEARTBEAT_SIM_TIME_ECHO] = 1500.1; /* 1500100 ms = 0x0016E3C4 */
  canio_frame_t f;
  static const uint8_t payload[8] = {0, 0x13, 0x02, 0x10, 0xC4, 0xE3, 0x16, 0x00};
  assert_packs_to(CANIO_MSG_CTRL_HEARTBEAT, v, 3, 0x100, payload, &f);
  canio_rx_t bench;
  canio_rx_init(&bench, CANIO_NODE_CONTROLLER);
  assert_int_equal(canio_rx_check(&bench, &f, o), CANIO_MSG_CTRL_HEARTBEAT);
  assert_true(fabs(o[CANIO_SIG_CTRL_HEARTBEAT_SIM_TIME_ECHO] - 1500.1) < 1e-9);
  /* the bench's SIM_TIME, packed as BENCH_HEARTBEAT encodes it, is the same code */
  double h[CANIO_MAX_SIGNALS] = {0};
  h[CANIO_SIG_BENCH_HEARTBEAT_SIM_TIME] = 1500.1;
  canio_frame_t g;
  assert_int_equal(canio_pack(CANIO_MSG_BENCH_HEARTBEAT, h, 0, &g), 0);
  assert_int_equal(canio_get_raw(g.data, t), canio_get_raw(f.data, e));
}

static void test_mission_cmd_layout(void **state) {
  (void)state;
  const canio_message_t *m = &canio_messages[CANIO_MSG_MISSION_CMD];
  assert_int_equal(m->id, 0x280);
  assert_int_equal(CANIO_ID_MISSION_CMD, 0x280);
  assert_int_equal(m->len, 8);
  assert_int_equal(m->sender, CANIO_NODE_BENCH);
  assert_int_equal(m->n_signals, 7);
  assert_int_equal(CANIO_SIG_MISSION_CMD_CRC, 0);
  assert_int_equal(CANIO_SIG_MISSION_CMD_COUNTER, 1);
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_MISSION_CMD_COMMAND] = 1;
  v[CANIO_SIG_MISSION_CMD_FIELDS] = 0x07;
  v[CANIO_SIG_MISSION_CMD_HEADING] = 123.45;
  v[CANIO_SIG_MISSION_CMD_TARGET_DEPTH] = 50.5;
  v[CANIO_SIG_MISSION_CMD_PATH_ANGLE] = 30.5;
  canio_frame_t f;
  static const uint8_t payload[8] = {0, 0x12, 0x07, 0x39, 0x30, 0xF9, 0x01, 0x3D};
  assert_packs_to(CANIO_MSG_MISSION_CMD, v, 2, 0x280, payload, &f);
  canio_rx_t ctrl, bench;
  canio_rx_init(&ctrl, CANIO_NODE_BENCH);
  canio_rx_init(&bench, CANIO_NODE_CONTROLLER);
  double o[CANIO_MAX_SIGNALS];
  assert_int_equal(canio_rx_check(&bench, &f, o), CANIO_EUNKNOWN);
  assert_int_equal(canio_rx_check(&ctrl, &f, o), CANIO_MSG_MISSION_CMD);
  assert_int_equal((int)o[CANIO_SIG_MISSION_CMD_COUNTER], 2);
  assert_int_equal((int)o[CANIO_SIG_MISSION_CMD_COMMAND], 1);
  assert_int_equal((int)o[CANIO_SIG_MISSION_CMD_FIELDS], 0x07);
  assert_true(fabs(o[CANIO_SIG_MISSION_CMD_HEADING] - 123.45) < 1e-9);
  assert_true(fabs(o[CANIO_SIG_MISSION_CMD_TARGET_DEPTH] - 50.5) < 1e-9);
  assert_true(fabs(o[CANIO_SIG_MISSION_CMD_PATH_ANGLE] - 30.5) < 1e-9);
  /* the ends of the ranges; beyond: clamped at packing, rejected at receiving */
  v[CANIO_SIG_MISSION_CMD_COMMAND] = 3;
  v[CANIO_SIG_MISSION_CMD_FIELDS] = 255;
  v[CANIO_SIG_MISSION_CMD_HEADING] = 359.99;
  v[CANIO_SIG_MISSION_CMD_TARGET_DEPTH] = 6553.5;
  v[CANIO_SIG_MISSION_CMD_PATH_ANGLE] = 89.5;
  assert_int_equal(canio_pack(CANIO_MSG_MISSION_CMD, v, 3, &f), 0);
  assert_int_equal(canio_rx_check(&ctrl, &f, o), CANIO_MSG_MISSION_CMD);
  for (int k = 2; k < m->n_signals; k++)
    assert_true(fabs(o[k] - v[k]) < 1e-9);
  v[CANIO_SIG_MISSION_CMD_HEADING] = 360.0;
  v[CANIO_SIG_MISSION_CMD_PATH_ANGLE] = 95.0;
  assert_int_equal(canio_pack(CANIO_MSG_MISSION_CMD, v, 4, &f), 2);
  canio_set_raw(f.data, &m->signals[CANIO_SIG_MISSION_CMD_HEADING], 36000);
  f.data[0] = canio_e2e_crc(f.id, f.data, f.len);
  assert_int_equal(canio_rx_check(&ctrl, &f, o), CANIO_ERANGE);
}

/* Random values within range through pack and unpack, every message. */
static void test_round_trip_all(void **state) {
  (void)state;
  srand(1234);
  for (int it = 0; it < 2000; it++) {
    int msg = it % CANIO_MSG_COUNT;
    const canio_message_t *m = &canio_messages[msg];
    double v[CANIO_MAX_SIGNALS], o[CANIO_MAX_SIGNALS];
    for (int k = 0; k < m->n_signals; k++) {
      const canio_signal_t *s = &m->signals[k];
      double u = (double)rand() / RAND_MAX;
      v[k] = it < CANIO_MSG_COUNT * 2 ? (it < CANIO_MSG_COUNT ? s->min : s->max)
                                      : s->min + u * (s->max - s->min);
    }
    canio_frame_t f;
    assert_int_equal(canio_pack(msg, v, (uint8_t)(it & 15), &f), 0);
    for (int b = m->len; b < 8; b++)
      assert_int_equal(f.data[b], 0);
    assert_int_equal(canio_unpack(&f, o), msg);
    for (int k = 2; k < m->n_signals; k++) {
      const canio_signal_t *s = &m->signals[k];
      if (fabs(o[k] - v[k]) > 0.5 * s->factor + 1e-9)
        fail_msg("%s.%s: packed %.9g, unpacked %.9g", m->name, s->name, v[k], o[k]);
    }
    assert_int_equal((int)o[1], it & 15);
    assert_int_equal((int)o[0], canio_e2e_crc(f.id, f.data, f.len));
  }
}

static void test_pack_clamps(void **state) {
  (void)state;
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_DEPTH_DEPTH] = 900.0; /* beyond 655 m */
  v[CANIO_SIG_DEPTH_TEMPERATURE] = NAN;
  canio_frame_t f;
  assert_int_equal(canio_pack(CANIO_MSG_DEPTH, v, 0, &f), 2);
  double o[CANIO_MAX_SIGNALS];
  canio_unpack(&f, o);
  assert_true(fabs(o[CANIO_SIG_DEPTH_DEPTH] - 655.0) < 1e-9);
  assert_true(fabs(o[CANIO_SIG_DEPTH_TEMPERATURE] + 5.0) < 1e-9);
  assert_int_equal(canio_pack(CANIO_MSG_COUNT, v, 0, &f), CANIO_EINVAL);
  assert_int_equal(canio_pack(0, v, 16, &f), CANIO_EINVAL);
}

static canio_frame_t good_frame(canio_tx_t *tx, int msg) {
  double v[CANIO_MAX_SIGNALS] = {0};
  canio_frame_t f;
  assert_int_equal(canio_tx_encode(tx, msg, v, &f), 0);
  return f;
}

/* Every kind of bad frame is counted by kind and rejected. */
static void test_rx_checks(void **state) {
  (void)state;
  canio_rx_t rx;
  canio_tx_t tx;
  canio_rx_init(&rx, CANIO_NODE_CONTROLLER);
  canio_tx_init(&tx);
  double v[CANIO_MAX_SIGNALS];
  canio_frame_t f = good_frame(&tx, CANIO_MSG_RUDDER_CMD);
  assert_int_equal(canio_rx_check(&rx, &f, v), CANIO_MSG_RUDDER_CMD);
  canio_frame_t g = f;
  g.len = 3;
  assert_int_equal(canio_rx_check(&rx, &g, v), CANIO_ELEN);
  g = f;
  g.id = 0x7AB;
  assert_int_equal(canio_rx_check(&rx, &g, v), CANIO_EUNKNOWN);
  g = f;
  g.flags = CANIO_FLAG_RTR;
  assert_int_equal(canio_rx_check(&rx, &g, v), CANIO_ERTR);
  g = f;
  g.flags = CANIO_FLAG_FD;
  assert_int_equal(canio_rx_check(&rx, &g, v), CANIO_EFD);
  g = f;
  g.flags = CANIO_FLAG_EXT;
  assert_int_equal(canio_rx_check(&rx, &g, v), CANIO_EEXT);
  g = f;
  g.flags = CANIO_FLAG_ERR;
  assert_int_equal(canio_rx_check(&rx, &g, v), CANIO_EERRFRAME);
  /* a bench message is not accepted from the bench's own receiver */
  canio_frame_t b = good_frame(&tx, CANIO_MSG_IMU_RATES);
  assert_int_equal(canio_rx_check(&rx, &b, v), CANIO_EUNKNOWN);
  /* corrupt one bit: CRC */
  g = good_frame(&tx, CANIO_MSG_RUDDER_CMD);
  g.data[3] ^= 0x10;
  assert_int_equal(canio_rx_check(&rx, &g, v), CANIO_ECRC);
  /* stuck counter: the same frame twice */
  f = good_frame(&tx, CANIO_MSG_RUDDER_CMD);
  assert_int_equal(canio_rx_check(&rx, &f, v), CANIO_MSG_RUDDER_CMD);
  assert_int_equal(canio_rx_check(&rx, &f, v), CANIO_ECOUNTER);
  /* a jump of 4: three frames lost, frame accepted */
  for (int i = 0; i < 3; i++)
    good_frame(&tx, CANIO_MSG_RUDDER_CMD);
  f = good_frame(&tx, CANIO_MSG_RUDDER_CMD);
  assert_int_equal(canio_rx_check(&rx, &f, v), CANIO_MSG_RUDDER_CMD);
  /* out of range: raw angle 60 deg with a valid CRC */
  f = good_frame(&tx, CANIO_MSG_RUDDER_CMD);
  canio_set_raw(f.data, &canio_messages[CANIO_MSG_RUDDER_CMD].signals[CANIO_SIG_RUDDER_CMD_ANGLE],
                6000);
  f.data[0] = canio_e2e_crc(f.id, f.data, f.len);
  assert_int_equal(canio_rx_check(&rx, &f, v), CANIO_ERANGE);
  const canio_rx_stats_t *s = &rx.stats;
  assert_int_equal(s->ok, 3);
  assert_int_equal(s->wrong_len, 1);
  assert_int_equal(s->unknown_id, 2);
  assert_int_equal(s->rtr, 1);
  assert_int_equal(s->fd, 1);
  assert_int_equal(s->ext, 1);
  assert_int_equal(s->error_frames, 1);
  assert_int_equal(s->bad_crc, 1);
  assert_int_equal(s->counter_stuck, 1);
  assert_int_equal(s->counter_jump, 2); /* the bad-CRC frame's counter was skipped too */
  assert_int_equal(s->out_of_range, 1);
  assert_string_equal(canio_strerror(CANIO_ECRC), "CRC mismatch");
}

/* What a rejected frame does to the receiver's counter state: nothing,
 * whatever the reason (CRC, length, range).  The next accepted frame
 * counts it among the lost, and the sender may send the same counter again
 * without a stuck-counter reject.  A first frame takes any counter. */
static void test_rx_reject_counter_state(void **state) {
  (void)state;
  const canio_signal_t *ang =
      &canio_messages[CANIO_MSG_RUDDER_CMD].signals[CANIO_SIG_RUDDER_CMD_ANGLE];
  for (int kind = 0; kind < 3; kind++) {
    canio_rx_t rx;
    canio_tx_t tx;
    canio_rx_init(&rx, CANIO_NODE_CONTROLLER);
    canio_tx_init(&tx);
    tx.counter[CANIO_MSG_RUDDER_CMD] = 9; /* any start */
    double v[CANIO_MAX_SIGNALS];
    canio_frame_t f = good_frame(&tx, CANIO_MSG_RUDDER_CMD); /* counter 9 */
    assert_int_equal(canio_rx_check(&rx, &f, v), CANIO_MSG_RUDDER_CMD);
    canio_frame_t bad = good_frame(&tx, CANIO_MSG_RUDDER_CMD), again = bad; /* counter 10 */
    int want;
    if (kind == 0) {
      bad.data[2] ^= 0x01;
      want = CANIO_ECRC;
    } else if (kind == 1) {
      bad.len = 3;
      want = CANIO_ELEN;
    } else { /* 60 deg, the CRC right; and a jump of 3 on top: not counted */
      bad.data[1] = (uint8_t)((bad.data[1] & 0xF0) | 12);
      canio_set_raw(bad.data, ang, 6000);
      bad.data[0] = canio_e2e_crc(bad.id, bad.data, bad.len);
      want = CANIO_ERANGE;
    }
    assert_int_equal(canio_rx_check(&rx, &bad, v), want);
    assert_int_equal(rx.last_counter[CANIO_MSG_RUDDER_CMD], 9);
    assert_int_equal(rx.stats.counter_jump, 0);
    /* the same counter again, now good: accepted, no jump, nothing stuck */
    assert_int_equal(canio_rx_check(&rx, &again, v), CANIO_MSG_RUDDER_CMD);
    assert_int_equal(rx.stats.counter_jump + rx.stats.counter_stuck, 0);
    /* a rejected frame, then the sender's next one: one frame lost */
    bad = good_frame(&tx, CANIO_MSG_RUDDER_CMD); /* 11 */
    if (kind == 0)
      bad.data[0] ^= 0xFF;
    else if (kind == 1)
      bad.len = 5;
    else {
      canio_set_raw(bad.data, ang, (uint64_t)-6000 & 0xFFFF);
      bad.data[0] = canio_e2e_crc(bad.id, bad.data, bad.len);
    }
    assert_int_equal(canio_rx_check(&rx, &bad, v), want);
    f = good_frame(&tx, CANIO_MSG_RUDDER_CMD); /* 12 */
    assert_int_equal(canio_rx_check(&rx, &f, v), CANIO_MSG_RUDDER_CMD);
    assert_int_equal(rx.stats.counter_jump, 1);
    assert_int_equal(rx.stats.frames_lost, 1);
    /* the counter wraps 15 -> 0 */
    tx.counter[CANIO_MSG_RUDDER_CMD] = 15;
    f = good_frame(&tx, CANIO_MSG_RUDDER_CMD);
    assert_int_equal(canio_rx_check(&rx, &f, v), CANIO_MSG_RUDDER_CMD); /* 12 -> 15: a jump */
    f = good_frame(&tx, CANIO_MSG_RUDDER_CMD);
    assert_int_equal(f.data[1] & 0x0F, 0);
    assert_int_equal(canio_rx_check(&rx, &f, v), CANIO_MSG_RUDDER_CMD);
    assert_int_equal(rx.stats.counter_jump, 2);
    assert_int_equal(rx.stats.ok, 5);
  }
}

/* Headings go out wrapped into [0, 360) at their resolution. */
static void test_wrap_deg(void **state) {
  (void)state;
  assert_true(canio_wrap_deg(-1e-7, 0.01) == 0.0);
  assert_true(canio_wrap_deg(359.996, 0.01) == 0.0);
  assert_true(canio_wrap_deg(360.0, 0.01) == 0.0);
  assert_true(fabs(canio_wrap_deg(359.994, 0.01) - 359.99) < 1e-9);
  assert_true(fabs(canio_wrap_deg(-90.0, 0.01) - 270.0) < 1e-9);
  assert_true(fabs(canio_wrap_deg(720.5, 0.01) - 0.5) < 1e-9);
  assert_true(isnan(canio_wrap_deg(NAN, 0.01)));
  /* every value of a turn packs within the DBC's [0, 359.99] */
  canio_tx_t tx;
  canio_rx_t rx;
  canio_tx_init(&tx);
  canio_rx_init(&rx, CANIO_NODE_BENCH);
  const canio_signal_t *h =
      &canio_messages[CANIO_MSG_IMU_ATTITUDE].signals[CANIO_SIG_IMU_ATTITUDE_HEADING];
  for (double a = -0.01; a <= 360.01; a += 0.0007) {
    double v[CANIO_MAX_SIGNALS] = {0}, w[CANIO_MAX_SIGNALS];
    v[CANIO_SIG_IMU_ATTITUDE_HEADING] = canio_wrap_deg(a, h->factor);
    canio_frame_t f;
    assert_int_equal(canio_tx_encode(&tx, CANIO_MSG_IMU_ATTITUDE, v, &f), CANIO_OK);
    assert_true(canio_get_raw(f.data, h) < 36000u);
    assert_int_equal(canio_rx_check(&rx, &f, w), CANIO_MSG_IMU_ATTITUDE);
  }
  assert_int_equal(tx.clamped, 0);
}

/* The committed can_io/hug.dbc is what the table generates. */
static void test_dbc_in_step(void **state) {
  (void)state;
  FILE *g = tmpfile();
  assert_non_null(g);
  assert_int_equal(canio_dbc_write(g), 0);
  long n = ftell(g);
  rewind(g);
  char *gen = malloc((size_t)n + 1), *com = malloc((size_t)n + 2);
  assert_int_equal(fread(gen, 1, (size_t)n, g), (size_t)n);
  fclose(g);
  FILE *c = fopen(HUG_SOURCE_DIR "/can_io/hug.dbc", "rb");
  assert_non_null(c);
  size_t m = fread(com, 1, (size_t)n + 1, c);
  fclose(c);
  if (m != (size_t)n || memcmp(gen, com, (size_t)n) != 0)
    fail_msg(
        "can_io/hug.dbc differs from the message table: run 'hugbench dbc --out can_io/hug.dbc'");
  free(gen);
  free(com);
}

static void test_bus_load(void **state) {
  (void)state;
  /* 8 data bytes: 111 bits + 24 worst-case stuff bits */
  assert_int_equal(canio_frame_bits_worst(8), 135);
  assert_int_equal(canio_frame_bits_worst(0), 47 + 8);
  double total = canio_bus_load_total();
  printf("# bus load at the default rates: %.2f %% of 500 kbit/s\n", 100 * total);
  assert_true(total < 0.30);
  assert_true(fabs(canio_bus_load_message(CANIO_MSG_IMU_ATTITUDE) - 135.0 * 100 / 500000) < 1e-12);
  /* the event message at its repetition rate: 10 frames/s */
  assert_true(fabs(canio_bus_load_message(CANIO_MSG_MISSION_CMD) - 135.0 * 10 / 500000) < 1e-12);
  double sum = 0.0;
  for (int i = 0; i < CANIO_MSG_COUNT; i++)
    sum += canio_bus_load_message(i);
  assert_true(fabs(total - sum) < 1e-12);
  assert_true(fabs(total * CANIO_BITRATE - 55625.0) < 1e-6); /* can_io/README.md */
}

/* Reads the generated DBC into buf (NUL-terminated); returns its length. */
static size_t dbc_text(char *buf, size_t n) {
  FILE *g = tmpfile();
  assert_non_null(g);
  assert_int_equal(canio_dbc_write(g), 0);
  rewind(g);
  size_t m = fread(buf, 1, n - 1, g);
  assert_true(feof(g) || m < n - 1);
  fclose(g);
  buf[m] = '\0';
  return m;
}

/* The timing in the table: MISSION_CMD is the one event message (3 frames
 * 100 ms apart); in the DBC it has no cycle time, send type NoMsgSendType
 * and its repetitions; every cyclic message has its cycle time. */
/* Value names (VALS): a mode, a state with its fault bit, a fault bit; no
 * name for a combination of bits, a value beyond the table, a signal
 * without one; the name cut to the buffer. */
static void test_value_names(void **state) {
  (void)state;
  char b[32];
  assert_string_equal(
      canio_value_name(CANIO_MSG_CTRL_HEARTBEAT, CANIO_SIG_CTRL_HEARTBEAT_MODE, 1, b, sizeof b),
      "glide");
  assert_string_equal(
      canio_value_name(CANIO_MSG_CTRL_HEARTBEAT, CANIO_SIG_CTRL_HEARTBEAT_STATE, 135, b, sizeof b),
      "done (fault)");
  assert_string_equal(
      canio_value_name(CANIO_MSG_CTRL_HEARTBEAT, CANIO_SIG_CTRL_HEARTBEAT_FAULTS, 8, b, sizeof b),
      "bench heartbeat lost");
  assert_null(
      canio_value_name(CANIO_MSG_CTRL_HEARTBEAT, CANIO_SIG_CTRL_HEARTBEAT_FAULTS, 3, b, sizeof b));
  assert_null(canio_value_name(CANIO_MSG_BENCH_HEARTBEAT, CANIO_SIG_BENCH_HEARTBEAT_RUN_STATE, 9, b,
                               sizeof b));
  assert_null(canio_value_name(CANIO_MSG_BENCH_HEARTBEAT, CANIO_SIG_BENCH_HEARTBEAT_SIM_TIME, 0, b,
                               sizeof b));
  assert_string_equal(
      canio_value_name(CANIO_MSG_BENCH_HEARTBEAT, CANIO_SIG_BENCH_HEARTBEAT_RUN_STATE, 0, b, 5),
      "wait");
  /* every table's values fit its signal's range */
  for (int i = 0; i < canio_n_values; i++) {
    const canio_signal_t *sg = &canio_messages[canio_values[i].msg].signals[canio_values[i].sig];
    const char *p = canio_values[i].names, *name;
    long v;
    size_t len;
    int n = 0;
    while (canio_value_entry(&p, &v, &name, &len)) {
      assert_true(v >= sg->min && v <= sg->max && len > 0);
      n++;
    }
    assert_true(n >= 2);
  }
}

static void test_event_message_timing(void **state) {
  (void)state;
  for (int i = 0; i < CANIO_MSG_COUNT; i++)
    assert_int_equal(canio_messages[i].repeats, i == CANIO_MSG_MISSION_CMD ? 3 : 0);
  assert_int_equal(canio_messages[CANIO_MSG_MISSION_CMD].cycle_ms, 100);
  static char dbc[1 << 16];
  dbc_text(dbc, sizeof dbc);
  assert_non_null(strstr(dbc, "\"GenMsgSendType\" ENUM  \"Cyclic\",\"NotUsed\",\"IfActive\","
                              "\"NoMsgSendType\";"));
  assert_null(strstr(dbc, "BA_ \"GenMsgCycleTime\" BO_ 640 "));
  assert_non_null(strstr(dbc, "BA_ \"GenMsgSendType\" BO_ 640 3;"));
  assert_non_null(strstr(dbc, "BA_ \"GenMsgNrOfRepetition\" BO_ 640 3;"));
  assert_non_null(strstr(dbc, "BA_ \"GenMsgCycleTimeFast\" BO_ 640 100;"));
  for (int i = 0; i < CANIO_MSG_COUNT; i++) {
    const canio_message_t *m = &canio_messages[i];
    if (m->repeats) continue;
    char line[80];
    snprintf(line, sizeof line, "BA_ \"GenMsgCycleTime\" BO_ %u %u;\n", m->id, m->cycle_ms);
    if (!strstr(dbc, line)) fail_msg("%s: no '%s' in the DBC", m->name, line);
    snprintf(line, sizeof line, "BA_ \"GenMsgSendType\" BO_ %u 0;\n", m->id);
    if (!strstr(dbc, line)) fail_msg("%s: no '%s' in the DBC", m->name, line);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_crc),
      cmocka_unit_test(test_table_consistent),
      cmocka_unit_test(test_resolution),
      cmocka_unit_test(test_bit_exact_intel),
      cmocka_unit_test(test_bit_exact_motorola),
      cmocka_unit_test(test_round_trip_all),
      cmocka_unit_test(test_pack_clamps),
      cmocka_unit_test(test_rx_checks),
      cmocka_unit_test(test_rx_reject_counter_state),
      cmocka_unit_test(test_wrap_deg),
      cmocka_unit_test(test_dbc_in_step),
      cmocka_unit_test(test_bus_load),
      cmocka_unit_test(test_ctrl_heartbeat_layout),
      cmocka_unit_test(test_mission_cmd_layout),
      cmocka_unit_test(test_event_message_timing),
      cmocka_unit_test(test_value_names),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
