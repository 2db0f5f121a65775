/* The real-time core: no allocation in the step, watchdog, sensor
 * schedule, determinism by seed, command mapping. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdlib.h>
#include <string.h>

#include "hug/bench_rt.h"
#include "hug/bench_vehicle.h"
#include "test_support.h"

/* ---- allocation counter: this binary's malloc family wraps glibc's ----- */
#if !defined(__SANITIZE_ADDRESS__)
#define HUG_COUNT_ALLOCS 1
extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void __libc_free(void *);
static _Thread_local int counting;
static _Thread_local long allocations;
static void *volatile probe;
void *malloc(size_t n);
void *calloc(size_t a, size_t b);
void *realloc(void *p, size_t n);
void free(void *p);
void *malloc(size_t n) {
  if (counting) allocations++;
  return __libc_malloc(n);
}
void *calloc(size_t a, size_t b) {
  if (counting) allocations++;
  return __libc_calloc(a, b);
}
void *realloc(void *p, size_t n) {
  if (counting) allocations++;
  return __libc_realloc(p, n);
}
void free(void *p) {
  if (counting && p) allocations++;
  __libc_free(p);
}
#endif

static plant_params_t P;
static plant_sensor_params_t SP;
static plant_model_t M;

static int setup(void **state) {
  (void)state;
  char err[512];
  int rc = bench_vehicle_load_ex(HUG_FILE, &P, &SP, NULL, err, sizeof err);
  if (rc) fprintf(stderr, "%s\n", err);
  assert_int_equal(rc, 0);
  plant_env_t env;
  plant_env_default(&env, P.trim_density);
  env.seabed = 60.0;
  assert_int_equal(plant_init(&M, &P, &env, 0), PLANT_OK);
  return 0;
}

/* A bus that records what is sent and can inject frames. */
typedef struct {
  canio_frame_t sent[4096];
  int n_sent;
  canio_frame_t inbox[64];
  int n_in, next_in;
} fake_bus_t;

static int fb_send(void *ctx, const canio_frame_t *f) {
  fake_bus_t *b = ctx;
  if (b->n_sent < 4096) b->sent[b->n_sent++] = *f;
  return 0;
}

static int fb_recv(void *ctx, canio_frame_t *f) {
  fake_bus_t *b = ctx;
  if (b->next_in >= b->n_in) return 0;
  *f = b->inbox[b->next_in++];
  return 1;
}

static bench_rt_config_t config(uint64_t seed) {
  bench_rt_config_t c = {.step = 0.001, .control_period = 0.1, .hb_timeout = 1.0,
                         .safe_action = BENCH_SAFE_NEUTRAL, .telemetry_period = 0.1, .seed = seed,
                         .drain_in_step = 1};
  return c;
}

static void test_step_does_not_allocate(void **state) {
  (void)state;
#ifdef HUG_COUNT_ALLOCS
  static fake_bus_t bus;
  memset(&bus, 0, sizeof bus);
  static bench_rt_t rt;
  bench_rt_config_t c = config(7);
  assert_int_equal(bench_rt_init(&rt, &c, &M, &SP, (bench_bus_t){fb_send, fb_recv, &bus, NULL}, 30.0,
                                 -450e-6, 0.0), 0);
  static bench_snapshot_t snap_store[64];
  static canio_frame_t frame_store[8192];
  static bench_event_t ev_store[64];
  bench_ring_t snaps, frames, events;
  bench_ring_init(&snaps, snap_store, 64, sizeof snap_store[0]);
  bench_ring_init(&frames, frame_store, 8192, sizeof frame_store[0]);
  bench_ring_init(&events, ev_store, 64, sizeof ev_store[0]);
  rt.snapshots = &snaps;
  rt.frames = &frames;
  rt.events = &events;
  /* the allocation counter must see an allocation when there is one */
  counting = 1;
  allocations = 0;
  probe = malloc(16);
  counting = 0;
  free(probe);
  assert_int_equal(allocations, 1);
  counting = 1;
  allocations = 0;
  for (int i = 0; i < 2000; i++) {
    bus.n_sent = 0;
    assert_int_equal(bench_rt_step(&rt), 0);
  }
  counting = 0;
  assert_int_equal(allocations, 0);
  assert_true(rt.counters.frames_tx > 0);
#else
  skip();
#endif
}

static void test_sensor_rates(void **state) {
  (void)state;
  static fake_bus_t bus;
  memset(&bus, 0, sizeof bus);
  static bench_rt_t rt;
  bench_rt_config_t c = config(1);
  bench_rt_init(&rt, &c, &M, &SP, (bench_bus_t){fb_send, fb_recv, &bus, NULL}, 30.0, 0.0, 0.0);
  for (int i = 0; i < 1000; i++) bench_rt_step(&rt); /* 1 s */
  int count[CANIO_MSG_COUNT] = {0};
  for (int i = 0; i < bus.n_sent; i++) count[canio_find(bus.sent[i].id)]++;
  /* frames still waiting for their latency count as sampled */
  for (int i = 0; i < rt.n_pending; i++) count[canio_find(rt.pending[i].f.id)]++;
  assert_int_equal(count[CANIO_MSG_IMU_ATTITUDE], 100);
  assert_int_equal(count[CANIO_MSG_IMU_RATES], 100);
  assert_int_equal(count[CANIO_MSG_DEPTH], 10);
  assert_int_equal(count[CANIO_MSG_DVL_VELOCITY], 5);
  assert_int_equal(count[CANIO_MSG_GPS_LAT], 1);
  assert_int_equal(count[CANIO_MSG_BENCH_HEARTBEAT], 10);
  assert_int_equal(count[CANIO_MSG_BE_STATUS], 10);
  assert_int_equal(count[CANIO_MSG_BATTERY], 1);
  /* every frame passes the controller's checks */
  canio_rx_t rx;
  canio_rx_init(&rx, CANIO_NODE_BENCH);
  double v[CANIO_MAX_SIGNALS];
  for (int i = 0; i < bus.n_sent; i++) assert_true(canio_rx_check(&rx, &bus.sent[i], v) >= 0);
  assert_int_equal(rx.stats.counter_jump, 0);
  /* the heartbeat closes the cycle: it is the last frame of each 100 ms */
  assert_int_equal(bus.sent[bus.n_sent - 1].id, CANIO_ID_BENCH_HEARTBEAT);
  /* DVL is valid: 30 m depth over a 60 m seabed */
  int dvl = -1;
  for (int i = bus.n_sent - 1; i >= 0 && dvl < 0; i--)
    if (bus.sent[i].id == CANIO_ID_DVL_ALTITUDE) dvl = i;
  canio_unpack(&bus.sent[dvl], v);
  assert_int_equal((int)v[CANIO_SIG_DVL_ALTITUDE_VALID], 1);
  assert_true(fabs(v[CANIO_SIG_DVL_ALTITUDE_ALTITUDE] - 30.0) < 0.2);
}

static void inject(fake_bus_t *b, canio_tx_t *tx, int msg, const double *v) {
  canio_tx_encode(tx, msg, v, &b->inbox[b->n_in++]);
}

static void test_commands_and_watchdog(void **state) {
  (void)state;
  static fake_bus_t bus;
  memset(&bus, 0, sizeof bus);
  static bench_rt_t rt;
  bench_rt_config_t c = config(1);
  bench_rt_init(&rt, &c, &M, &SP, (bench_bus_t){fb_send, fb_recv, &bus, NULL}, 30.0, 0.0, 0.0);
  canio_tx_t tx;
  canio_tx_init(&tx);
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_BE_CMD_TARGET_VOLUME] = -300;
  inject(&bus, &tx, CANIO_MSG_BE_CMD, v);
  memset(v, 0, sizeof v);
  v[CANIO_SIG_MS_CMD_TARGET_POSITION] = 12.5;
  inject(&bus, &tx, CANIO_MSG_MS_CMD, v);
  memset(v, 0, sizeof v);
  v[CANIO_SIG_RUDDER_CMD_ANGLE] = 10;
  inject(&bus, &tx, CANIO_MSG_RUDDER_CMD, v);
  memset(v, 0, sizeof v);
  v[CANIO_SIG_THRUSTER_CMD_RPM] = 800;
  inject(&bus, &tx, CANIO_MSG_THRUSTER_CMD, v);
  memset(v, 0, sizeof v);
  v[CANIO_SIG_CTRL_HEARTBEAT_MODE] = 1;
  inject(&bus, &tx, CANIO_MSG_CTRL_HEARTBEAT, v);
  bench_rt_step(&rt);
  assert_true(bench_rt_cycle_complete(&rt));
  assert_true(fabs(rt.plant_cmd.ballast + 300e-6) < 1e-12);
  assert_true(fabs(rt.plant_cmd.shifter - 0.0125) < 1e-9);
  assert_true(fabs(rt.plant_cmd.rudder - 10 * DEG) < 1e-9);
  assert_true(fabs(rt.plant_cmd.rpm - 800) < 1e-9);
  /* no more heartbeats: the watchdog trips after 1 s and goes neutral */
  int tripped_at = -1;
  for (int i = 0; i < 2000 && tripped_at < 0; i++) {
    bench_rt_step(&rt);
    if (rt.watchdog_tripped) tripped_at = i;
  }
  assert_true(tripped_at > 990 && tripped_at < 1010);
  assert_true(fabs(rt.wd_trip_time - 1.001) < 0.01);
  bench_rt_step(&rt);
  assert_true(rt.plant_cmd.ballast == 0.0 && rt.plant_cmd.rpm == 0.0);
  /* a corrupt frame is counted and ignored */
  canio_frame_t bad;
  memset(v, 0, sizeof v);
  v[CANIO_SIG_THRUSTER_CMD_RPM] = 2000;
  canio_tx_encode(&tx, CANIO_MSG_THRUSTER_CMD, v, &bad);
  bad.data[3] ^= 1;
  bus.inbox[bus.n_in++] = bad;
  bench_rt_step(&rt);
  assert_int_equal(rt.rx.stats.bad_crc, 1);
  assert_true(fabs(rt.cmd.rpm - 800) < 1e-9);
}

/* The same seed gives the same record, bit for bit; another seed differs. */
static void run_one(uint64_t seed, bench_snapshot_t *out, int n) {
  static fake_bus_t bus;
  memset(&bus, 0, sizeof bus);
  static bench_rt_t rt;
  bench_rt_config_t c = config(seed);
  bench_rt_init(&rt, &c, &M, &SP, (bench_bus_t){fb_send, fb_recv, &bus, NULL}, 30.0, -450e-6, 0.0);
  bench_ring_t snaps;
  static bench_snapshot_t store[256];
  bench_ring_init(&snaps, store, 256, sizeof store[0]);
  rt.snapshots = &snaps;
  for (int i = 0; i < n * 100; i++) {
    bus.n_sent = 0;
    bench_rt_step(&rt);
  }
  for (int i = 0; i < n; i++) assert_int_equal(bench_ring_pop(&snaps, &out[i]), 1);
}

static void test_deterministic_by_seed(void **state) {
  (void)state;
  static bench_snapshot_t a[100], b[100], c[100];
  run_one(42, a, 100);
  run_one(42, b, 100);
  run_one(43, c, 100);
  assert_memory_equal(a, b, sizeof a);
  int differ = 0;
  for (int i = 0; i < 100; i++) differ += a[i].imu_roll != c[i].imu_roll;
  assert_true(differ > 90);
  /* the truth does not depend on the noise (open loop) */
  assert_true(a[99].pos[2] == c[99].pos[2]);
}

static void test_latency_histogram(void **state) {
  (void)state;
  static bench_latency_t h;
  bench_latency_reset(&h);
  for (int i = 1; i <= 100; i++) bench_latency_add(&h, (uint64_t)i * 1000);
  assert_int_equal(bench_latency_quantile(&h, 0.5), 50000);
  assert_int_equal(bench_latency_quantile(&h, 0.99), 99000);
  assert_int_equal(h.max_ns, 100000);
  bench_latency_add(&h, 20000000); /* 20 ms: a coarse bin */
  assert_int_equal(h.overflow, 0);
  bench_latency_add(&h, 2000000000); /* 2 s: beyond */
  assert_int_equal(h.overflow, 1);
  for (int i = 0; i < 1000; i++) bench_latency_add(&h, 25500000);
  assert_int_equal(bench_latency_quantile(&h, 0.5), 25000000);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_step_does_not_allocate), cmocka_unit_test(test_sensor_rates),
      cmocka_unit_test(test_commands_and_watchdog),  cmocka_unit_test(test_deterministic_by_seed),
      cmocka_unit_test(test_latency_histogram),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
