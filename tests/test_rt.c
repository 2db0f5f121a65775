/* The real-time core: no allocation in the step, watchdog, sensor
 * schedule, determinism by seed, command mapping. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <linux/can/error.h>

#include "hug/bench_rt.h"
#include "hug/bench_vehicle.h"
#include "test_support.h"

/* ---- allocation counter --------------------------------------------------
 * Plain build: this binary's malloc family wraps glibc's.  Under ASan or
 * TSan (which own malloc): the sanitizers' allocation hooks count instead
 * (__sanitizer_malloc_hook / __sanitizer_free_hook), so
 * the no-allocation tests run in every configuration.  The probe test shows
 * the counter counts. */
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
/* volatile: the compiler must not move these across a call to malloc, which
 * it takes to be unable to touch a file's static variables */
static _Thread_local volatile int counting;
static _Thread_local volatile long allocations;
static void *volatile probe;
/* the sanitizers' allocation hooks (weak in libasan and libtsan) */
void __sanitizer_malloc_hook(const volatile void *p, size_t n);
void __sanitizer_free_hook(const volatile void *p);
void __sanitizer_malloc_hook(const volatile void *p, size_t n) {
  (void)p;
  (void)n;
  if (counting) allocations++;
}
void __sanitizer_free_hook(const volatile void *p) {
  if (counting && p) allocations++;
}
#else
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
  bench_rt_config_t c = {.step = 0.001,
                         .control_period = 0.1,
                         .hb_timeout = 1.0,
                         .safe_action = BENCH_SAFE_NEUTRAL,
                         .telemetry_period = 0.1,
                         .seed = seed,
                         .drain_in_step = 1};
  return c;
}

static void test_step_does_not_allocate(void **state) {
  (void)state;
  static fake_bus_t bus;
  memset(&bus, 0, sizeof bus);
  static bench_rt_t rt;
  bench_rt_config_t c = config(7);
  assert_int_equal(bench_rt_init(&rt, &c, &M, &SP,
                                 (bench_bus_t){fb_send, fb_recv, &bus, NULL, NULL}, 30.0, -450e-6,
                                 0.0),
                   0);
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
  /* with the live (DDS) feed: the loop only pushes to its rings */
  static bench_snapshot_t feed_store[256];
  bench_ring_t feed;
  bench_ring_init(&feed, feed_store, 256, sizeof feed_store[0]);
  rt.feed = &feed;
  rt.feed_period = 0.02;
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
  /* the figure the benchmark report quotes (bench/perf/benchmarks.sh) */
  printf("allocations in the real-time loop: %ld in 2000 steps (the counter saw the one "
         "malloc made before them to prove it counts)\n",
         (long)allocations);
  assert_int_equal(allocations, 0);
  assert_true(rt.counters.frames_tx > 0);
  assert_int_equal((int)bench_ring_count(&feed), 100); /* 2 s at 50 per second */
}

static void test_sensor_rates(void **state) {
  (void)state;
  static fake_bus_t bus;
  memset(&bus, 0, sizeof bus);
  static bench_rt_t rt;
  bench_rt_config_t c = config(1);
  bench_rt_init(&rt, &c, &M, &SP, (bench_bus_t){fb_send, fb_recv, &bus, NULL, NULL}, 30.0, 0.0,
                0.0);
  for (int i = 0; i < 1000; i++)
    bench_rt_step(&rt); /* 1 s */
  int count[CANIO_MSG_COUNT] = {0};
  for (int i = 0; i < bus.n_sent; i++)
    count[canio_find(bus.sent[i].id)]++;
  /* frames still waiting for their latency count as sampled */
  for (int i = 0; i < rt.n_pending; i++)
    count[canio_find(rt.pending[i].f.id)]++;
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
  for (int i = 0; i < bus.n_sent; i++)
    assert_true(canio_rx_check(&rx, &bus.sent[i], v) >= 0);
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
  bench_rt_init(&rt, &c, &M, &SP, (bench_bus_t){fb_send, fb_recv, &bus, NULL, NULL}, 30.0, 0.0,
                0.0);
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

/* The bus's batched receive, when it has one: the same frames taken, in
 * order, in as few calls as the batch allows, and never a call after a
 * batch that came back short. */
static int fb_recv_calls, fb_recv_many_calls;
static int fb_recv_counted(void *ctx, canio_frame_t *f) {
  fb_recv_calls++;
  return fb_recv(ctx, f);
}
static int fb_recv_many(void *ctx, canio_frame_t *f, int max) {
  fake_bus_t *b = ctx;
  fb_recv_many_calls++;
  int n = 0;
  while (n < max && b->next_in < b->n_in)
    f[n++] = b->inbox[b->next_in++];
  return n;
}

static void test_poll_bus_batched(void **state) {
  (void)state;
  static fake_bus_t bus;
  static bench_rt_t rt, ref;
  bench_rt_config_t c = config(1);
  canio_tx_t tx;
  double v[CANIO_MAX_SIGNALS] = {0};
  /* the five commands of a cycle, then 59 more thruster commands: 64 frames */
  canio_tx_init(&tx);
  memset(&bus, 0, sizeof bus);
  v[CANIO_SIG_BE_CMD_TARGET_VOLUME] = -300;
  inject(&bus, &tx, CANIO_MSG_BE_CMD, v);
  inject(&bus, &tx, CANIO_MSG_MS_CMD, v);
  inject(&bus, &tx, CANIO_MSG_RUDDER_CMD, v);
  inject(&bus, &tx, CANIO_MSG_CTRL_HEARTBEAT, v);
  for (int i = 0; bus.n_in < 64; i++) {
    memset(v, 0, sizeof v);
    v[CANIO_SIG_THRUSTER_CMD_RPM] = 10 * i;
    inject(&bus, &tx, CANIO_MSG_THRUSTER_CMD, v);
  }
  static fake_bus_t copy;
  copy = bus;
  fb_recv_calls = fb_recv_many_calls = 0;
  bench_rt_init(&rt, &c, &M, &SP, (bench_bus_t){fb_send, fb_recv_counted, &bus, NULL, fb_recv_many},
                30.0, 0.0, 0.0);
  bench_rt_init(&ref, &c, &M, &SP, (bench_bus_t){fb_send, fb_recv, &copy, NULL, NULL}, 30.0, 0.0,
                0.0);
  /* 64 pending: one full batch, then one call that finds nothing */
  assert_int_equal(bench_rt_poll_bus(&rt), 64);
  assert_int_equal(fb_recv_many_calls, 2);
  assert_int_equal(fb_recv_calls, 0);
  assert_int_equal(bench_rt_poll_bus(&ref), 64);
  assert_true(bench_rt_cycle_complete(&rt));
  assert_int_equal(rt.counters.frames_rx, ref.counters.frames_rx);
  assert_memory_equal(&rt.cmd, &ref.cmd, sizeof rt.cmd);
  assert_memory_equal(&rt.rx.stats, &ref.rx.stats, sizeof rt.rx.stats);
  assert_true(fabs(rt.cmd.rpm - 10 * 59) < 1e-9); /* the last one, as it came */
  /* a few pending: one call */
  bus.n_in = bus.next_in = 0;
  memset(v, 0, sizeof v);
  inject(&bus, &tx, CANIO_MSG_CTRL_HEARTBEAT, v);
  inject(&bus, &tx, CANIO_MSG_THRUSTER_CMD, v);
  fb_recv_many_calls = 0;
  assert_int_equal(bench_rt_poll_bus(&rt), 2);
  assert_int_equal(fb_recv_many_calls, 1);
  assert_int_equal(bench_rt_poll_bus(&rt), 0);
  assert_int_equal(fb_recv_many_calls, 2);
  assert_int_equal(fb_recv_calls, 0);
}

/* The same seed gives the same record, bit for bit; another seed differs. */
static void run_one(uint64_t seed, bench_snapshot_t *out, int n) {
  static fake_bus_t bus;
  memset(&bus, 0, sizeof bus);
  static bench_rt_t rt;
  bench_rt_config_t c = config(seed);
  bench_rt_init(&rt, &c, &M, &SP, (bench_bus_t){fb_send, fb_recv, &bus, NULL, NULL}, 30.0, -450e-6,
                0.0);
  bench_ring_t snaps;
  static bench_snapshot_t store[256];
  bench_ring_init(&snaps, store, 256, sizeof store[0]);
  rt.snapshots = &snaps;
  for (int i = 0; i < n * 100; i++) {
    bus.n_sent = 0;
    bench_rt_step(&rt);
  }
  for (int i = 0; i < n; i++)
    assert_int_equal(bench_ring_pop(&snaps, &out[i]), 1);
}

static void test_deterministic_by_seed(void **state) {
  (void)state;
  static bench_snapshot_t a[100], b[100], c[100];
  run_one(42, a, 100);
  run_one(42, b, 100);
  run_one(43, c, 100);
  assert_memory_equal(a, b, sizeof a);
  int differ = 0;
  for (int i = 0; i < 100; i++)
    differ += a[i].imu_roll != c[i].imu_roll;
  assert_true(differ > 90);
  /* the truth does not depend on the noise (open loop) */
  assert_true(a[99].pos[2] == c[99].pos[2]);
}

static void test_latency_histogram(void **state) {
  (void)state;
  static bench_rt_latency_t h;
  bench_rt_latency_reset(&h);
  for (int i = 1; i <= 100; i++)
    bench_rt_latency_add(&h, (uint64_t)i * 1000);
  assert_int_equal(bench_rt_latency_quantile(&h, 0.5), 50000);
  assert_int_equal(bench_rt_latency_quantile(&h, 0.99), 99000);
  assert_int_equal(h.max_ns, 100000);
  bench_rt_latency_add(&h, 20000000); /* 20 ms: a coarse bin */
  assert_int_equal(h.overflow, 0);
  bench_rt_latency_add(&h, 2000000000); /* 2 s: beyond */
  assert_int_equal(h.overflow, 1);
  for (int i = 0; i < 1000; i++)
    bench_rt_latency_add(&h, 25500000);
  assert_int_equal(bench_rt_latency_quantile(&h, 0.5), 25000000);
}

/* Real time or not: the overrun limit as a count or a percentage, the
 * latency limit (the control period by default), the message. */
static void test_realtime_judge(void **state) {
  (void)state;
  char err[256], why[512];
  bench_rt_limits_t lim = BENCH_RT_LIMITS_DEFAULT;
  assert_int_equal(bench_rt_limits_parse_overruns("10", &lim, err, sizeof err), 0);
  assert_true(lim.overruns == 10.0 && !lim.percent);
  assert_int_equal(bench_rt_limits_parse_overruns("0.5%", &lim, err, sizeof err), 0);
  assert_true(lim.overruns == 0.5 && lim.percent);
  assert_int_equal(bench_rt_limits_parse_overruns("0", &lim, err, sizeof err), 0);
  assert_true(lim.overruns == 0.0 && !lim.percent);
  const char *bad[] = {"", "x", "2.5", "-1", "101%", "5%%", "5 %", "nan", "1e99"};
  for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
    bench_rt_limits_t keep = lim;
    assert_int_equal(bench_rt_limits_parse_overruns(bad[i], &lim, err, sizeof err), -1);
    assert_non_null(strstr(err, "neither a count of overruns"));
    assert_memory_equal(&keep, &lim, sizeof lim); /* unchanged on error */
  }
  char spec[32];
  lim = BENCH_RT_LIMITS_DEFAULT;
  bench_rt_limits_overruns_str(&lim, spec, sizeof spec);
  assert_string_equal(spec, "1%");
  assert_int_equal(bench_rt_limits_overruns_allowed(&lim, 6000), 60);
  assert_int_equal(bench_rt_limits_overruns_allowed(&lim, 99), 0);
  assert_true(bench_rt_limits_latency(&lim, 0.1) == 0.1);

  static bench_rt_latency_t h;
  bench_rt_latency_reset(&h);
  assert_int_equal(bench_rt_judge(&h, &lim, 0.1, why, sizeof why), 0); /* no wake-up */
  for (int i = 0; i < 6000; i++)
    bench_rt_latency_add(&h, 50000); /* 50 us */
  h.overruns = 60;
  assert_int_equal(bench_rt_judge(&h, &lim, 0.1, why, sizeof why), 0); /* at the limit */
  assert_string_equal(why, "");
  h.overruns = 61;
  assert_int_equal(bench_rt_judge(&h, &lim, 0.1, why, sizeof why), 1);
  assert_string_equal(why, "the loop fell behind: 61 overruns in 6000 wake-ups (1.02 %), more than "
                           "the limit 1% (--max-overruns)");
  h.overruns = 0;
  bench_rt_latency_add(&h, 100000000); /* exactly the control period: still on time */
  assert_int_equal(bench_rt_judge(&h, &lim, 0.1, why, sizeof why), 0);
  bench_rt_latency_add(&h, 1000000000); /* 1 s late */
  assert_int_equal(bench_rt_judge(&h, &lim, 0.1, why, sizeof why), 1);
  assert_string_equal(why, "the loop fell behind: a wake-up 1000.000 ms late, later than the limit "
                           "100.000 ms (--max-latency; the default is the control period)");
  h.overruns = 1000;
  assert_int_equal(bench_rt_judge(&h, &lim, 0.1, why, sizeof why), 1);
  assert_non_null(strstr(why, "1000 overruns in 6002 wake-ups (16.66 %)"));
  assert_non_null(strstr(why, "; a wake-up 1000.000 ms late"));
  /* a count; a latency limit of its own */
  assert_int_equal(bench_rt_limits_parse_overruns("1000", &lim, err, sizeof err), 0);
  lim.max_latency = 2.0;
  assert_int_equal(bench_rt_judge(&h, &lim, 0.1, why, sizeof why), 0);
  lim.max_latency = 0.5;
  assert_int_equal(bench_rt_judge(&h, &lim, 0.1, why, sizeof why), 1);
  assert_non_null(strstr(why, "later than the limit 500.000 ms (--max-latency)"));
  /* a short buffer: cut, terminated */
  char small[16];
  assert_int_equal(bench_rt_judge(&h, &lim, 0.1, small, sizeof small), 1);
  assert_int_equal(strlen(small), sizeof small - 1);
}

/* Faults: signal, frame, actuator, device; fault_on/off events. */
static void test_faults(void **state) {
  (void)state;
  static fake_bus_t bus;
  memset(&bus, 0, sizeof bus);
  static bench_rt_t rt;
  bench_rt_config_t c = config(3);
  bench_rt_init(&rt, &c, &M, &SP, (bench_bus_t){fb_send, fb_recv, &bus, NULL, NULL}, 30.0, 0.0,
                0.0);
  static bench_event_t ev_store[64];
  bench_ring_t events;
  bench_ring_init(&events, ev_store, 64, sizeof ev_store[0]);
  rt.events = &events;
  const char *specs[] = {"offset:DEPTH.DEPTH:5@0.5-end",
                         "dropout:IMU_RATES@0-end",
                         "bad_crc:DVL_ALTITUDE@0-end",
                         "duplicate:LEAK@0-end",
                         "be_jammed@0-end",
                         "stuck:IMU_ATTITUDE.HEADING@0.2-0.6"};
  char err[256];
  for (int i = 0; i < 6; i++) {
    bench_fault_t f;
    if (bench_fault_parse(specs[i], 1.0, &f, err, sizeof err) != 0) fail_msg("%s", err);
    assert_true(bench_rt_add_fault(&rt, &f) >= 0);
  }
  /* the controller commands -300 cc: the jammed engine does not move */
  canio_tx_t tx;
  canio_tx_init(&tx);
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_BE_CMD_TARGET_VOLUME] = -300;
  inject(&bus, &tx, CANIO_MSG_BE_CMD, v);
  for (int i = 0; i < 1000; i++)
    bench_rt_step(&rt);
  assert_true(fabs(rt.state.ballast) < 1e-12);
  int count[CANIO_MSG_COUNT] = {0};
  canio_rx_t rx;
  canio_rx_init(&rx, CANIO_NODE_BENCH);
  double o[CANIO_MAX_SIGNALS], depth_sent = NAN;
  int headings = 0;
  double heading_stuck = NAN;
  for (int i = 0; i < bus.n_sent; i++) {
    int msg = canio_find(bus.sent[i].id);
    count[msg]++;
    int r = canio_rx_check(&rx, &bus.sent[i], o);
    if (r == CANIO_MSG_DEPTH) depth_sent = o[CANIO_SIG_DEPTH_DEPTH];
    if (r == CANIO_MSG_DVL_ALTITUDE) fail_msg("a DVL_ALTITUDE frame passed its CRC");
    if (r == CANIO_MSG_IMU_ATTITUDE) {
      double t = (double)(i) / bus.n_sent; /* position in the second */
      (void)t;
      if (isnan(heading_stuck)) heading_stuck = o[CANIO_SIG_IMU_ATTITUDE_HEADING];
      headings++;
    }
  }
  assert_int_equal(count[CANIO_MSG_IMU_RATES], 0);
  assert_true(count[CANIO_MSG_DVL_ALTITUDE] >= 4);
  assert_int_equal(rx.stats.bad_crc, (uint32_t)count[CANIO_MSG_DVL_ALTITUDE]);
  assert_int_equal(count[CANIO_MSG_LEAK], 4); /* 2 per second, twice each */
  assert_true(rx.stats.counter_stuck >= 2);   /* the duplicates */
  assert_true(fabs(depth_sent - (rt.out.depth + 5.0)) < 0.1);
  /* BE_STATUS reports the jam */
  for (int i = bus.n_sent - 1; i >= 0; i--)
    if (bus.sent[i].id == CANIO_ID_BE_STATUS) {
      canio_unpack(&bus.sent[i], o);
      assert_int_equal((int)o[CANIO_SIG_BE_STATUS_FAULT], 1);
      break;
    }
  /* events: six fault_on, one fault_off (the stuck heading ended at 0.6 s) */
  bench_event_t e;
  int on = 0, off = 0;
  while (bench_ring_pop(&events, &e)) {
    on += e.kind == BENCH_EV_FAULT_ON;
    off += e.kind == BENCH_EV_FAULT_OFF;
  }
  assert_int_equal(on, 6);
  assert_int_equal(off, 1);
  /* silence: nothing at all goes out */
  bench_fault_t s = {.kind = BENCH_FAULT_SILENCE, .start = 1.0, .end = 2.0};
  assert_true(bench_rt_add_fault(&rt, &s) >= 0);
  bus.n_sent = 0;
  for (int i = 0; i < 500; i++)
    bench_rt_step(&rt);
  assert_int_equal(bus.n_sent, 0);
}

/* Bus and environment faults: a flood of bad-CRC frames from a rogue sender,
 * bus-off with its error frames, environment changes (density re-derives
 * the model), the lockstep heartbeat that carries the clock, the sensors
 * as sent in the snapshot, the faults column; none of it allocates. */
static void test_bus_and_environment_faults(void **state) {
  (void)state;
  static fake_bus_t bus;
  memset(&bus, 0, sizeof bus);
  static bench_rt_t rt;
  bench_rt_config_t c = config(5);
  c.lockstep = 1;
  assert_int_equal(bench_rt_init(&rt, &c, &M, &SP,
                                 (bench_bus_t){fb_send, fb_recv, &bus, NULL, NULL}, 30.0, 0.0, 0.0),
                   0);
  const char *specs[] = {"flood:DEPTH:1000@0.1-0.3", "bus_off@0.5-0.7",
                         "density:1010@0.2-end",     "seabed:45@0.2-0.8",
                         "current:0.3,-0.1@0.2-end", "offset:IMU_RATES.R:2@0-end"};
  char err[256];
  for (int i = 0; i < 6; i++) {
    bench_fault_t f;
    if (bench_fault_parse(specs[i], 1.0, &f, err, sizeof err) != 0) fail_msg("%s", err);
    assert_true(bench_rt_add_fault(&rt, &f) >= 0);
  }
  double rho0 = rt.model->env.density, xuu0 = rt.model->X_uu;
  counting = 1;
  allocations = 0;
  canio_rx_t rx;
  canio_rx_init(&rx, CANIO_NODE_BENCH);
  double o[CANIO_MAX_SIGNALS];
  int flood = 0, err_off = 0, err_restart = 0, sent_while_off = 0, hb_while_off = 0;
  for (int i = 0; i < 1000; i++) {
    bus.n_sent = 0;
    assert_int_equal(bench_rt_step(&rt), 0);
    double t = rt.state.t;
    for (int k = 0; k < bus.n_sent; k++) {
      const canio_frame_t *f = &bus.sent[k];
      if (f->flags & CANIO_FLAG_ERR) {
        err_off += f->id == CAN_ERR_BUSOFF;
        err_restart += f->id == CAN_ERR_RESTARTED;
        continue;
      }
      int r = canio_rx_check(&rx, f, o);
      if (f->id == CANIO_ID_DEPTH && r < 0) flood++;
      if (t > 0.5 + 1e-6 && t < 0.7 - 1e-6) {
        if (f->id == CANIO_ID_BENCH_HEARTBEAT)
          hb_while_off++;
        else
          sent_while_off++;
      }
    }
    if (i == 400) { /* t = 0.401 s: density, seabed, current changed */
      assert_true(fabs(rt.model->env.density - 1010.0) < 1e-12);
      assert_true(rt.model->X_uu < xuu0 * (1010.0 / rho0) + 1e-9 &&
                  rt.model->X_uu > xuu0 * (1010.0 / rho0) - 1e-9); /* drag scales with rho */
      assert_true(fabs(rt.model->env.seabed - 45.0) < 1e-12);
      assert_int_equal((int)rt.model->env.n_current, 1);
      assert_true(fabs(rt.model->env.current[0].north - 0.3) < 1e-12);
      assert_true(rt.snap.faults & (1u << BENCH_FAULT_DENSITY));
      assert_true(rt.snap.faults & (1u << BENCH_FAULT_OFFSET));
      assert_false(rt.snap.faults & (1u << BENCH_FAULT_FLOOD));
    }
  }
  counting = 0;
  assert_int_equal(allocations, 0);
  /* 1000 frames/s for 0.2 s, every one rejected by the receiver */
  assert_true(flood >= 195 && flood <= 205);
  assert_int_equal((int)rt.counters.flood_frames, flood);
  assert_int_equal(err_off, 1);
  assert_int_equal(err_restart, 1);
  assert_int_equal(sent_while_off, 0); /* bus-off: nothing but ... */
  assert_true(hb_while_off >= 1);      /* ... the lockstep clock */
  /* the seabed went back at 0.8 s; the density stays */
  assert_true(rt.model->env.seabed == M.env.seabed);
  assert_true(fabs(rt.model->env.density - 1010.0) < 1e-12);
  /* the snapshot holds the yaw rate as sent: with the +2 deg/s offset */
  assert_true(fabs(rt.snap.imu_rate[2] - (rt.state.nu[5] * 57.29577951308232 + 2.0)) < 0.2);
  assert_int_equal((int)rt.counters.env_errors, 0);
  assert_int_equal((int)rt.counters.env_changes, 2); /* three faults on in one step, one off */
}

/* Lockstep answers: the commands are held until the CTRL_HEARTBEAT that
 * echoes the SIM_TIME of the latest BENCH_HEARTBEAT; a heartbeat with
 * another echo (or a second one for the same heartbeat) is stale: counted,
 * its commands dropped; every frame goes through the receive checks in
 * order all the same.  Real time applies on receipt. */
static void answer(fake_bus_t *b, canio_tx_t *tx, double echo, double ballast, double rpm,
                   int full) {
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_BE_CMD_TARGET_VOLUME] = ballast;
  inject(b, tx, CANIO_MSG_BE_CMD, v);
  if (full) {
    memset(v, 0, sizeof v);
    v[CANIO_SIG_MS_CMD_TARGET_POSITION] = 5.0;
    inject(b, tx, CANIO_MSG_MS_CMD, v);
    memset(v, 0, sizeof v);
    v[CANIO_SIG_RUDDER_CMD_ANGLE] = 2.0;
    inject(b, tx, CANIO_MSG_RUDDER_CMD, v);
  }
  memset(v, 0, sizeof v);
  v[CANIO_SIG_THRUSTER_CMD_RPM] = rpm;
  inject(b, tx, CANIO_MSG_THRUSTER_CMD, v);
  memset(v, 0, sizeof v);
  v[CANIO_SIG_CTRL_HEARTBEAT_MODE] = 1;
  v[CANIO_SIG_CTRL_HEARTBEAT_STATE] = 1;
  v[CANIO_SIG_CTRL_HEARTBEAT_SIM_TIME_ECHO] = echo;
  inject(b, tx, CANIO_MSG_CTRL_HEARTBEAT, v);
}

/* The latest BENCH_HEARTBEAT sent: RUN_STATE and SIM_TIME. */
static void last_heartbeat(const fake_bus_t *b, int *run_state, double *sim_time) {
  for (int i = b->n_sent - 1; i >= 0; i--)
    if (b->sent[i].id == CANIO_ID_BENCH_HEARTBEAT) {
      double v[CANIO_MAX_SIGNALS];
      canio_unpack(&b->sent[i], v);
      *run_state = (int)v[CANIO_SIG_BENCH_HEARTBEAT_RUN_STATE];
      *sim_time = v[CANIO_SIG_BENCH_HEARTBEAT_SIM_TIME];
      return;
    }
  fail_msg("no BENCH_HEARTBEAT sent");
}

static void run_cycle(bench_rt_t *rt) {
  do
    assert_int_equal(bench_rt_step(rt), 0);
  while (!bench_rt_cycle_boundary(rt));
}

/* test_lockstep_answers' start handshake. */
static void lockstep_handshake(bench_rt_t *rt, fake_bus_t *bus, canio_tx_t *tx) {
  int rs;
  double st;

  /* the start handshake: RUN_STATE 0 at SIM_TIME 0, answered by the
   * heartbeat alone (no command needed, none missing) */
  bench_rt_hello(rt, 0);
  last_heartbeat(bus, &rs, &st);
  assert_int_equal(rs, 0);
  assert_true(st == 0.0);
  assert_false(bench_rt_cycle_complete(rt));
  /* its copies (the wall clock's 100 ms) are the same frame, alive counter
   * and CRC too: how many went out changes no later frame */
  int h0 = bus->n_sent - 1;
  bench_rt_hello(rt, 1);
  bench_rt_hello(rt, 1);
  assert_int_equal(bus->n_sent, h0 + 3);
  for (int i = 1; i <= 2; i++) {
    assert_int_equal(bus->sent[h0 + i].id, bus->sent[h0].id);
    assert_int_equal(bus->sent[h0 + i].len, bus->sent[h0].len);
    assert_memory_equal(bus->sent[h0 + i].data, bus->sent[h0].data, bus->sent[h0].len);
  }
  assert_false(bench_rt_cycle_complete(rt));
  double h[CANIO_MAX_SIGNALS] = {0};
  inject(bus, tx, CANIO_MSG_CTRL_HEARTBEAT, h);
  bench_rt_poll_bus(rt);
  assert_true(bench_rt_cycle_complete(rt));
  assert_true(rt->cmd.have_hb);
  assert_int_equal((int)rt->counters.cycles_late, 0);
}

/* test_lockstep_answers' record: the frames received and the events. */
static void lockstep_record(bench_rt_t *rt, const fake_bus_t *bus, bench_ring_t *events) {
  /* every frame passed the receive checks in order: no counter jumps */
  assert_int_equal((int)rt->rx.stats.ok, bus->n_in);
  assert_int_equal((int)rt->rx.stats.counter_jump, 0);
  assert_int_equal((int)rt->counters.foreign_frames, 0);
  /* the latest frames received, oldest first */
  bench_rx_note_t notes[BENCH_RX_NOTES];
  assert_int_equal(bench_rt_rx_notes(rt, notes), BENCH_RX_NOTES);
  assert_int_equal(notes[BENCH_RX_NOTES - 1].id, CANIO_ID_CTRL_HEARTBEAT); /* the handshake's */
  assert_int_equal(notes[BENCH_RX_NOTES - 2].id, CANIO_ID_CTRL_HEARTBEAT);
  assert_int_equal(notes[BENCH_RX_NOTES - 3].id, CANIO_ID_THRUSTER_CMD);
  assert_true(fabs(notes[BENCH_RX_NOTES - 1].t_sim - 0.3) < 1e-9);

  /* events: the first heartbeat (the handshake's) and one incomplete cycle */
  bench_event_t e;
  int first = 0, late = 0, start = -1, k = 0;
  while (bench_ring_pop(events, &e)) {
    if (e.kind == BENCH_EV_RUN_START && start < 0) start = k;
    if (e.kind == BENCH_EV_CTRL_FIRST) {
      first++;
      assert_true(start == 0); /* the run starts with its handshake */
    }
    if (e.kind == BENCH_EV_CYCLE_LATE) {
      late++;
      assert_int_equal(e.a, (1 << CANIO_MSG_BE_CMD) | (1 << CANIO_MSG_THRUSTER_CMD) |
                                (1 << CANIO_MSG_CTRL_HEARTBEAT));
      assert_int_equal(e.b, (1 << CANIO_MSG_MS_CMD) | (1 << CANIO_MSG_RUDDER_CMD)); /* missing */
    }
    k++;
  }
  assert_int_equal(first, 1);
  assert_int_equal(late, 1);
}

static void test_lockstep_answers(void **state) {
  (void)state;
  static fake_bus_t bus;
  memset(&bus, 0, sizeof bus);
  static bench_rt_t rt;
  bench_rt_config_t c = config(9);
  c.lockstep = 1;
  c.drain_in_step = 0;
  c.batch_cycle = 1;
  assert_int_equal(bench_rt_init(&rt, &c, &M, &SP,
                                 (bench_bus_t){fb_send, fb_recv, &bus, NULL, NULL}, 30.0, 0.0, 0.0),
                   0);
  static bench_event_t ev_store[256];
  bench_ring_t events;
  bench_ring_init(&events, ev_store, 256, sizeof ev_store[0]);
  rt.events = &events;
  canio_tx_t tx;
  canio_tx_init(&tx);
  int rs;
  double st;

  lockstep_handshake(&rt, &bus, &tx);
  double h[CANIO_MAX_SIGNALS] = {0};

  /* cycle 1 (0.1 s): the answer to SIM_TIME 0 again is stale; nothing applied */
  run_cycle(&rt);
  last_heartbeat(&bus, &rs, &st);
  assert_int_equal(rs, 1);
  assert_true(fabs(st - 0.1) < 1e-9);
  assert_false(bench_rt_cycle_complete(&rt));
  double ballast0 = rt.cmd.ballast_cc;
  answer(&bus, &tx, 0.0, -300, 800, 1);
  bench_rt_poll_bus(&rt);
  assert_false(bench_rt_cycle_complete(&rt));
  assert_int_equal((int)rt.counters.stale_answers, 1);
  assert_true(rt.cmd.ballast_cc == ballast0 && rt.cmd.rpm == 0.0);
  /* held, not applied, until the answer's heartbeat; then applied */
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_BE_CMD_TARGET_VOLUME] = -200;
  inject(&bus, &tx, CANIO_MSG_BE_CMD, v);
  bench_rt_poll_bus(&rt);
  assert_true(rt.cmd.ballast_cc == ballast0);
  answer(&bus, &tx, 0.1, -250, 600, 1);
  bench_rt_poll_bus(&rt);
  assert_true(bench_rt_cycle_complete(&rt));
  assert_true(fabs(rt.cmd.ballast_cc + 250) < 1e-9 && fabs(rt.cmd.rpm - 600) < 1e-9);
  assert_true(fabs(rt.cmd.shifter_mm - 5.0) < 1e-9 && fabs(rt.cmd.rudder_deg - 2.0) < 1e-9);
  assert_int_equal(rt.cmd.state, 1);
  assert_int_equal((int)rt.counters.cycles_late, 0);
  /* a second answer to the same heartbeat is stale too */
  answer(&bus, &tx, 0.1, 100, 100, 1);
  bench_rt_poll_bus(&rt);
  assert_int_equal((int)rt.counters.stale_answers, 2);
  assert_true(fabs(rt.cmd.ballast_cc + 250) < 1e-9 && fabs(rt.cmd.rpm - 600) < 1e-9);
  /* the commands take effect from the next step on */
  run_cycle(&rt);
  assert_true(fabs(rt.plant_cmd.rpm - 600) < 1e-9);

  /* cycle 2: an answer without MS_CMD and RUDDER_CMD completes the cycle;
   * counted (cycle_late) and the missing commands keep their values */
  answer(&bus, &tx, 0.2, -100, 300, 0);
  bench_rt_poll_bus(&rt);
  assert_true(bench_rt_cycle_complete(&rt));
  assert_int_equal((int)rt.counters.cycles_late, 1);
  assert_true(fabs(rt.cmd.ballast_cc + 100) < 1e-9 && fabs(rt.cmd.shifter_mm - 5.0) < 1e-9);

  /* cycle 3, closed unanswered (the run keeps the controller silent):
   * even the right echo is stale */
  run_cycle(&rt);
  bench_rt_cycle_close(&rt);
  canio_tx_t fresh = tx; /* a controller started afresh counts from here again */
  answer(&bus, &tx, 0.3, 450, 0, 1);
  bench_rt_poll_bus(&rt);
  assert_false(bench_rt_cycle_complete(&rt));
  assert_int_equal((int)rt.counters.stale_answers, 3);
  assert_true(fabs(rt.cmd.ballast_cc + 100) < 1e-9);
  /* ... and a handshake at the same SIM_TIME (a controller started afresh)
   * is answered by its heartbeat alone, without counting it incomplete */
  bench_rt_hello(&rt, 0);
  last_heartbeat(&bus, &rs, &st);
  assert_int_equal(rs, 0);
  assert_true(fabs(st - 0.3) < 1e-9);
  h[CANIO_SIG_CTRL_HEARTBEAT_SIM_TIME_ECHO] = 0.3;
  /* ... whose heartbeat counter may repeat the last one taken (the
   * handshake forgets the counters: the first frame takes any) */
  inject(&bus, &fresh, CANIO_MSG_CTRL_HEARTBEAT, h);
  bench_rt_poll_bus(&rt);
  assert_true(bench_rt_cycle_complete(&rt));
  assert_int_equal((int)rt.rx.stats.counter_stuck, 0);
  assert_int_equal((int)rt.counters.cycles_late, 1);

  lockstep_record(&rt, &bus, &events);
}

/* The IMU heading of a vehicle heading north, its noise straddling 0:
 * every frame carries a heading in [0, 360) (never 360.00) and passes a
 * receiver that checks the DBC's range [0, 359.99]. */
static void test_heading_wraps(void **state) {
  (void)state;
  static fake_bus_t bus;
  memset(&bus, 0, sizeof bus);
  static bench_rt_t rt;
  plant_sensor_params_t sp = SP;
  sp.imu_att_noise = 0.01 / (180.0 / 3.14159265358979323846); /* 0.01 deg */
  bench_rt_config_t c = config(5);
  assert_int_equal(bench_rt_init(&rt, &c, &M, &sp,
                                 (bench_bus_t){fb_send, fb_recv, &bus, NULL, NULL}, 30.0, 0.0, 0.0),
                   0);
  for (int i = 0; i < 1000; i++)
    bench_rt_step(&rt);
  canio_rx_t rx;
  canio_rx_init(&rx, CANIO_NODE_BENCH);
  const canio_signal_t *h =
      &canio_messages[CANIO_MSG_IMU_ATTITUDE].signals[CANIO_SIG_IMU_ATTITUDE_HEADING];
  int n = 0, zero = 0, below = 0;
  double v[CANIO_MAX_SIGNALS];
  for (int i = 0; i < bus.n_sent; i++) {
    if (bus.sent[i].id != CANIO_ID_IMU_ATTITUDE) continue;
    uint64_t raw = canio_get_raw(bus.sent[i].data, h);
    assert_true(raw < 36000u);
    zero += raw == 0;
    below += raw >= 35990u;
    assert_int_equal(canio_rx_check(&rx, &bus.sent[i], v), CANIO_MSG_IMU_ATTITUDE);
    n++;
  }
  assert_true(n >= 99); /* 100 sampled in 1 s, the last may wait for its latency */
  assert_int_equal((int)rx.stats.out_of_range, 0);
  /* both sides of north were sent, and 0.00 for what would round to 360.00 */
  assert_true(zero > 10 && below > 10);
  assert_int_equal((int)rt.tx.clamped, 0);
}

/* A frame with an identifier of the bench's own messages is a second
 * sender (another bench, a replay): counted, in either clock, and rejected
 * as any unknown identifier. */
static void test_foreign_frames(void **state) {
  (void)state;
  static fake_bus_t bus;
  memset(&bus, 0, sizeof bus);
  static bench_rt_t rt;
  bench_rt_config_t c = config(2); /* real time */
  bench_rt_init(&rt, &c, &M, &SP, (bench_bus_t){fb_send, fb_recv, &bus, NULL, NULL}, 30.0, 0.0,
                0.0);
  canio_tx_t other; /* another bench's encoder */
  canio_tx_init(&other);
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_BENCH_HEARTBEAT_RUN_STATE] = 1;
  v[CANIO_SIG_BENCH_HEARTBEAT_SIM_TIME] = 12.3;
  inject(&bus, &other, CANIO_MSG_BENCH_HEARTBEAT, v);
  inject(&bus, &other, CANIO_MSG_DEPTH, v);
  /* real time: commands applied as they come, whatever the echo */
  canio_tx_t tx;
  canio_tx_init(&tx);
  answer(&bus, &tx, 99.0, -123, 456, 1);
  bench_rt_step(&rt);
  assert_int_equal((int)rt.counters.foreign_frames, 2);
  assert_int_equal(rt.foreign_id, CANIO_ID_BENCH_HEARTBEAT);
  assert_int_equal((int)rt.rx.stats.unknown_id, 2);
  assert_true(fabs(rt.cmd.ballast_cc + 123) < 1e-9 && fabs(rt.cmd.rpm - 456) < 1e-9);
  assert_int_equal((int)rt.counters.stale_answers, 0);
}

static void test_fault_parse(void **state) {
  (void)state;
  bench_fault_t f;
  char err[256];
  assert_int_equal(bench_fault_parse("drop:IMU_ATTITUDE:20@10-20", 100, &f, err, sizeof err), 0);
  assert_int_equal(f.kind, BENCH_FAULT_DROP);
  assert_int_equal(f.msg, CANIO_MSG_IMU_ATTITUDE);
  assert_true(f.value == 20 && f.start == 10 && f.end == 20);
  assert_int_equal(bench_fault_parse("thruster_failed@5-end", 100, &f, err, sizeof err), 0);
  assert_true(f.end > 100);
  const char *bad[] = {"fly@1-2",
                       "offset:DEPTH.DEPHT:1@1-2",
                       "offset:BE_CMD.TARGET_VOLUME:1@1-2",
                       "drop:IMU_ATTITUDE:200@1-2",
                       "drop:IMU_ATTITUDE@1-2",
                       "leak@5-2",
                       "leak",
                       "offset:DEPTH.DEPTH:x@1-2",
                       "leak:3@1-2"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    err[0] = '\0';
    if (bench_fault_parse(bad[i], 100, &f, err, sizeof err) == 0) fail_msg("accepted '%s'", bad[i]);
    assert_non_null(strstr(err, "fault '"));
  }
}

/* A rejected frame gets a frame_rejected event with its identifier and
 * reason, at most one per message per simulated second; the counters keep
 * every one. */
static void test_reject_events(void **state) {
  (void)state;
  static fake_bus_t bus;
  memset(&bus, 0, sizeof bus);
  static bench_rt_t rt;
  static bench_event_t ev_store[256];
  static bench_ring_t events;
  bench_ring_init(&events, ev_store, 256, sizeof(bench_event_t));
  bench_rt_config_t c = config(1);
  bench_rt_init(&rt, &c, &M, &SP, (bench_bus_t){fb_send, fb_recv, &bus, NULL, NULL}, 30.0, 0.0,
                0.0);
  rt.events = &events;
  canio_tx_t tx;
  canio_tx_init(&tx);
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_THRUSTER_CMD_RPM] = 500;
  /* three corrupt THRUSTER_CMDs in the first 0.5 s, one more at 1.2 s, and a
   * short MS_CMD at 0.5 s */
  int at[] = {10, 200, 500, 1200};
  for (int k = 0, i = 0; i < 1300; i++) {
    if (k < 4 && i == at[k]) {
      canio_frame_t bad;
      canio_tx_encode(&tx, CANIO_MSG_THRUSTER_CMD, v, &bad);
      bad.data[3] ^= 1;
      bus.inbox[bus.n_in++] = bad;
      k++;
    }
    if (i == 500) {
      canio_frame_t shrt;
      canio_tx_encode(&tx, CANIO_MSG_MS_CMD, v, &shrt);
      shrt.len = 2;
      bus.inbox[bus.n_in++] = shrt;
    }
    bench_rt_step(&rt);
  }
  assert_int_equal(rt.rx.stats.bad_crc, 4);
  assert_int_equal(rt.rx.stats.wrong_len, 1);
  bench_event_t e;
  int n = 0, crc = 0, len = 0;
  double t_crc[4];
  while (bench_ring_pop(&events, &e)) {
    if (e.kind != BENCH_EV_RX_REJECT) continue;
    n++;
    assert_string_equal(bench_rt_event_name(e.kind), "frame_rejected");
    if (e.a == (int32_t)CANIO_ID_THRUSTER_CMD) {
      assert_int_equal(e.b, CANIO_ECRC);
      t_crc[crc++] = e.t;
    } else {
      assert_int_equal(e.a, (int32_t)CANIO_ID_MS_CMD);
      assert_int_equal(e.b, CANIO_ELEN);
      len++;
    }
  }
  assert_int_equal(n, 3);
  assert_int_equal(crc, 2);
  assert_int_equal(len, 1);
  assert_true(t_crc[0] < 0.1 && t_crc[1] > 1.1);
  assert_int_equal(rt.counters.reject_events_suppressed, 2);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_faults),
      cmocka_unit_test(test_fault_parse),
      cmocka_unit_test(test_bus_and_environment_faults),
      cmocka_unit_test(test_step_does_not_allocate),
      cmocka_unit_test(test_sensor_rates),
      cmocka_unit_test(test_commands_and_watchdog),
      cmocka_unit_test(test_deterministic_by_seed),
      cmocka_unit_test(test_latency_histogram),
      cmocka_unit_test(test_reject_events),
      cmocka_unit_test(test_realtime_judge),
      cmocka_unit_test(test_lockstep_answers),
      cmocka_unit_test(test_foreign_frames),
      cmocka_unit_test(test_poll_bus_batched),
      cmocka_unit_test(test_heading_wraps),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
