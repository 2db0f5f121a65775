/*
 * hugctl over a real CAN socket (vcan): the timing contract with the bench.
 * This program plays the bench: it starts hugctl, sends each cycle's sensor
 * frames and BENCH_HEARTBEAT, and checks what comes back and when.
 * Needs HUG_VCAN_IF (the vcan runner sets it); exits 77 without it.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "hug/can_io.h"
#include "hug/canio_socket.h"
#include "../test_exec.h"

static const char *IF;

static double mono(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void sleep_ms(long ms) {
  struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
  nanosleep(&ts, NULL);
}

/* ---- the controller process ----------------------------------------------------------- */
/* Starts hugctl and waits (at most 20 s) for its ready line (--ready-fd):
 * from then on it listens on the interface and handles SIGTERM. */
static pid_t start_ctl(const char *const *extra) {
  const char *argv[32];
  char fdarg[16];
  int n = 0, p[2];
  assert_int_equal(pipe(p), 0);
  snprintf(fdarg, sizeof fdarg, "%d", p[1]);
  argv[n++] = HUGCTL_PATH;
  argv[n++] = "--if";
  argv[n++] = IF;
  argv[n++] = "--ready-fd";
  argv[n++] = fdarg;
  for (int i = 0; extra && extra[i] && n < 30; i++)
    argv[n++] = extra[i];
  argv[n] = NULL;
  fflush(stdout);
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    close(p[0]);
    hug_execv(HUGCTL_PATH, argv);
    _exit(127);
  }
  close(p[1]);
  char line[128] = "";
  size_t len = 0;
  double end = mono() + 20.0;
  while (!strchr(line, '\n')) {
    int left = (int)((end - mono()) * 1e3);
    struct pollfd pf = {.fd = p[0], .events = POLLIN, .revents = 0};
    ssize_t r = 0;
    if (left > 0 && poll(&pf, 1, left) > 0) r = read(p[0], line + len, sizeof line - 1 - len);
    if (r <= 0) { /* the deadline, or hugctl closed the pipe without the line (it ended) */
      close(p[0]);
      kill(pid, SIGKILL);
      int st = 0;
      waitpid(pid, &st, 0);
      fail_msg("hugctl --if %s did not become ready within 20 s (%s; read '%s')", IF,
               r == 0 && left > 0 ? "it closed --ready-fd" : "no ready line", line);
    }
    len += (size_t)r;
    line[len] = '\0';
  }
  close(p[0]);
  char want[64];
  snprintf(want, sizeof want, "hugctl: ready on %s\n", IF);
  assert_string_equal(line, want);
  return pid;
}

/* Exit status of pid within timeout_ms, or -1 (then killed). */
static int wait_exit(pid_t pid, int timeout_ms) {
  int st = 0;
  double end = mono() + timeout_ms * 1e-3;
  for (;;) { /* polled: a condition with a deadline */
    pid_t r = waitpid(pid, &st, WNOHANG);
    if (r == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    if (mono() > end) break;
    sleep_ms(10);
  }
  kill(pid, SIGKILL);
  waitpid(pid, &st, 0);
  return -1;
}

/* ---- the bench -------------------------------------------------------------------------- */
typedef struct {
  canio_sock_t s;
  canio_tx_t tx;
  canio_rx_t rx; /* accepts the controller */
  double t;
  double depth, pitch;
  int leak;
  /* decoded from the controller */
  double ballast_cc, rpm, shifter_mm;
  int state, mode, faults;
  double echo; /* CTRL_HEARTBEAT.SIM_TIME_ECHO of the latest heartbeat */
  int stale;   /* heartbeats that echoed an earlier SIM_TIME (expect_set) */
} bench_t;

static void bench_open(bench_t *b) {
  memset(b, 0, sizeof *b);
  canio_sock_opts_t o;
  canio_sock_opts_default(&o);
  o.consume_err = 1;
  assert_int_equal(canio_sock_open(&b->s, IF, NULL, 0, &o), CANIO_SOCK_OK);
  canio_tx_init(&b->tx);
  canio_rx_init(&b->rx, CANIO_NODE_CONTROLLER);
  b->depth = 0.3;
}

static void bench_send(bench_t *b, int msg, const double *v) {
  canio_frame_t f;
  assert_int_equal(canio_tx_encode(&b->tx, msg, v, &f), CANIO_OK);
  assert_int_equal(canio_sock_send_wait(&b->s, &f, 1000), CANIO_SOCK_OK);
}

/* The cycle's sensor frames, then the heartbeat closing it. */
static void send_cycle(bench_t *b, int run_state) {
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_DEPTH_VALID] = 1;
  v[CANIO_SIG_DEPTH_PRESSURE] = 101.325 + 10.05 * b->depth;
  v[CANIO_SIG_DEPTH_DEPTH] = b->depth;
  bench_send(b, CANIO_MSG_DEPTH, v);
  double a[CANIO_MAX_SIGNALS] = {0};
  a[CANIO_SIG_IMU_ATTITUDE_PITCH] = b->pitch;
  a[CANIO_SIG_IMU_ATTITUDE_HEADING] = 90.0;
  bench_send(b, CANIO_MSG_IMU_ATTITUDE, a);
  double r[CANIO_MAX_SIGNALS] = {0};
  bench_send(b, CANIO_MSG_IMU_RATES, r);
  double be[CANIO_MAX_SIGNALS] = {0};
  be[CANIO_SIG_BE_STATUS_VOLUME] = -450.0;
  bench_send(b, CANIO_MSG_BE_STATUS, be);
  double l[CANIO_MAX_SIGNALS] = {0};
  l[CANIO_SIG_LEAK_ALARM] = b->leak;
  bench_send(b, CANIO_MSG_LEAK, l);
  double h[CANIO_MAX_SIGNALS] = {0};
  h[CANIO_SIG_BENCH_HEARTBEAT_RUN_STATE] = run_state;
  h[CANIO_SIG_BENCH_HEARTBEAT_SIM_TIME] = b->t;
  bench_send(b, CANIO_MSG_BENCH_HEARTBEAT, h);
}

static void take(bench_t *b, int msg, const double *v) {
  switch (msg) {
  case CANIO_MSG_BE_CMD:
    b->ballast_cc = v[CANIO_SIG_BE_CMD_TARGET_VOLUME];
    break;
  case CANIO_MSG_MS_CMD:
    b->shifter_mm = v[CANIO_SIG_MS_CMD_TARGET_POSITION];
    break;
  case CANIO_MSG_THRUSTER_CMD:
    b->rpm = v[CANIO_SIG_THRUSTER_CMD_RPM];
    break;
  case CANIO_MSG_CTRL_HEARTBEAT:
    b->mode = (int)v[CANIO_SIG_CTRL_HEARTBEAT_MODE];
    b->state = (int)v[CANIO_SIG_CTRL_HEARTBEAT_STATE];
    b->faults = (int)v[CANIO_SIG_CTRL_HEARTBEAT_FAULTS];
    b->echo = v[CANIO_SIG_CTRL_HEARTBEAT_SIM_TIME_ECHO];
    break;
  default:
    break;
  }
}

/* Receives up to n frames within timeout_ms; their message indices (or a
 * negative rx_check code) in msgs.  Returns how many arrived. */
static int collect(bench_t *b, int *msgs, int n, int timeout_ms) {
  int got = 0;
  double end = mono() + timeout_ms * 1e-3;
  while (got < n) {
    canio_frame_t f;
    int rc = canio_sock_recv(&b->s, &f, 0);
    if (rc == 1) {
      double v[CANIO_MAX_SIGNALS];
      int msg = canio_rx_check(&b->rx, &f, v);
      if (msg >= 0) take(b, msg, v);
      msgs[got++] = msg;
      continue;
    }
    double left = end - mono();
    if (left <= 0) break;
    struct pollfd p = {.fd = canio_sock_fd(&b->s), .events = POLLIN, .revents = 0};
    poll(&p, 1, (int)(left * 1e3) + 1);
  }
  return got;
}

/* The answer to the cycle's heartbeat: the four commands in order, then
 * CTRL_HEARTBEAT echoing b->t.  Heartbeats alone that echo an earlier
 * SIM_TIME (the answers to surplus waiting heartbeats of the handshake) may
 * come first: counted in b->stale. */
static void expect_set(bench_t *b, int timeout_ms) {
  static const int order[5] = {CANIO_MSG_BE_CMD, CANIO_MSG_MS_CMD, CANIO_MSG_RUDDER_CMD,
                               CANIO_MSG_THRUSTER_CMD, CANIO_MSG_CTRL_HEARTBEAT};
  int msgs[5], n = 0;
  while (n < 5) {
    assert_int_equal(collect(b, &msgs[n], 1, timeout_ms), 1);
    if (n == 0 && msgs[0] == CANIO_MSG_CTRL_HEARTBEAT && fabs(b->echo - b->t) > 1e-6) {
      assert_true(b->echo < b->t); /* an earlier heartbeat's */
      b->stale++;
      continue;
    }
    n++;
  }
  for (int i = 0; i < 5; i++)
    assert_int_equal(msgs[i], order[i]);
  assert_true(fabs(b->echo - b->t) < 1e-6);
}

/* The lockstep start handshake: BENCH_HEARTBEAT RUN_STATE 0 at b->t every
 * 100 ms until the controller answers with CTRL_HEARTBEAT alone echoing
 * it (it may not have its socket yet when the first ones go out).  Returns
 * the number of waiting heartbeats sent. */
static int handshake(bench_t *b) {
  int sent = 0;
  for (;;) {
    assert_true(sent < 100); /* 10 s */
    double h[CANIO_MAX_SIGNALS] = {0};
    h[CANIO_SIG_BENCH_HEARTBEAT_RUN_STATE] = 0;
    h[CANIO_SIG_BENCH_HEARTBEAT_SIM_TIME] = b->t;
    bench_send(b, CANIO_MSG_BENCH_HEARTBEAT, h);
    sent++;
    int msg;
    if (collect(b, &msg, 1, 100) == 1) {
      assert_int_equal(msg, CANIO_MSG_CTRL_HEARTBEAT); /* the heartbeat alone */
      assert_true(fabs(b->echo - b->t) < 1e-6);
      return sent;
    }
  }
}

/* Starts hugctl and meets it with the handshake. */
static pid_t start_and_sync(bench_t *b, const char *const *extra) {
  pid_t pid = start_ctl(extra);
  handshake(b);
  return pid;
}

/* Lockstep: one set of five frames per heartbeat, in order, heartbeat last,
 * and nothing else; the step sees the frames sent before its heartbeat;
 * RUN_STATE 3: nothing more, exit 0. */
static void test_lockstep_contract(void **state) {
  (void)state;
  static bench_t b;
  bench_open(&b);
  const char *log = "hugctl_vcan_lockstep.csv";
  const char *const args[] = {"--clock", "lockstep", "--log", log, NULL};
  pid_t pid = start_ctl(args);
  /* nothing before the first heartbeat: hugctl listens (it said so), and
   * sends nothing in 300 ms of waiting for one */
  int msgs[8];
  assert_int_equal(collect(&b, msgs, 1, 300), 0);
  /* the start handshake at SIM_TIME 0: the heartbeat alone, no step */
  int waits = handshake(&b);
  /* 50 cycles, each with its own depth; after 25, waiting heartbeats again
   * (the bench meets a restarted controller so): each answered by the
   * heartbeat alone, and no step (the log's rows below) */
  for (int k = 0; k < 50; k++) {
    b.t += 0.1;
    b.depth = 10.0 + 0.01 * k;
    send_cycle(&b, 1);
    expect_set(&b, 2000);
    if (k == 25) {
      for (int i = 0; i < 3; i++) {
        double h[CANIO_MAX_SIGNALS] = {0};
        h[CANIO_SIG_BENCH_HEARTBEAT_SIM_TIME] = b.t;
        bench_send(&b, CANIO_MSG_BENCH_HEARTBEAT, h);
        assert_int_equal(collect(&b, msgs, 1, 2000), 1);
        assert_int_equal(msgs[0], CANIO_MSG_CTRL_HEARTBEAT);
        assert_true(fabs(b.echo - b.t) < 1e-6);
      }
    }
  }
  assert_true(b.stale <= waits - 1);              /* only the surplus waiting heartbeats' answers */
  assert_true(fabs(b.ballast_cc + 450.0) < 0.05); /* descending */
  assert_int_equal(b.state, 1);
  assert_int_equal(b.mode, 1);
  double t_last = b.t, depth_last = b.depth;
  /* stopping: nothing more, exit 0 */
  b.t += 0.1;
  send_cycle(&b, 3);
  assert_int_equal(collect(&b, msgs, 1, 500), 0);
  assert_int_equal(wait_exit(pid, 3000), 0);
  /* the log: the row of the last step saw that cycle's depth */
  FILE *f = fopen(log, "r");
  assert_non_null(f);
  char line[1024];
  int rows = 0, found = 0;
  assert_non_null(fgets(line, sizeof line, f)); /* header */
  assert_true(strncmp(line, "t,mission_time,state", 20) == 0);
  while (fgets(line, sizeof line, f)) {
    rows++;
    double t = -1, mt, depth = -1;
    char st[32], mode[32];
    unsigned faults, cyc;
    if (sscanf(line, "%lf,%lf,%31[^,],%31[^,],%u,%u,%lf", &t, &mt, st, mode, &faults, &cyc,
               &depth) == 7 &&
        fabs(t - t_last) < 1e-3) {
      found = 1;
      assert_true(fabs(depth - depth_last) < 0.006);
    }
  }
  fclose(f);
  assert_true(found);
  assert_int_equal(rows, 50); /* one step per running heartbeat, none for the waiting ones */
  canio_sock_close(&b.s);
}

/* A leak: surfacing commands with the fault, then the bench aborts the run:
 * exit 1 (the mission was aborted by a safety rule). */
static void test_lockstep_leak_abort(void **state) {
  (void)state;
  static bench_t b;
  bench_open(&b);
  const char *const args[] = {"--mission", "hybrid", NULL};
  pid_t pid = start_and_sync(&b, args);
  for (int k = 0; k < 5; k++) {
    b.t += 0.1;
    send_cycle(&b, 1);
    expect_set(&b, 2000);
  }
  assert_true(fabs(b.rpm - 2000.0) < 0.5);
  b.leak = 1;
  b.t += 0.1;
  send_cycle(&b, 1);
  expect_set(&b, 2000);
  assert_true(fabs(b.ballast_cc - 450.0) < 0.05);
  assert_true(fabs(b.rpm) < 0.5);
  assert_true(b.shifter_mm < -99.0);
  assert_int_equal(b.state, 6 | 0x80);
  assert_int_equal(b.mode, 5);
  assert_true(b.faults & 1);
  b.t += 0.1;
  send_cycle(&b, 4);
  assert_int_equal(wait_exit(pid, 3000), 1);
  canio_sock_close(&b.s);
}

/* SIGTERM: one set of neutral-safe commands, then exit. */
/* Lockstep: a mission that reaches its --duration is over, the run is not:
 * every later cycle is still answered (the surfacing commands of giving
 * up), and hugctl exits with its own code (4) when the bench stops. */
static void test_lockstep_duration(void **state) {
  (void)state;
  static bench_t b;
  bench_open(&b);
  const char *const args[] = {"--mission", "glide", "--depth", "30", "--duration", "1", NULL};
  pid_t pid = start_and_sync(&b, args);
  for (int k = 0; k < 30; k++) { /* 3 s: two past the duration */
    b.t += 0.1;
    send_cycle(&b, 1);
    expect_set(&b, 2000); /* answered, every one */
  }
  assert_int_equal(b.state & 0x7f, 6); /* gave up: surfacing */
  assert_true(fabs(b.ballast_cc - 450.0) < 0.05);
  assert_true(waitpid(pid, NULL, WNOHANG) == 0); /* still running */
  b.t += 0.1;
  send_cycle(&b, 3);
  assert_int_equal(wait_exit(pid, 3000), 4);
  canio_sock_close(&b.s);
}

static void test_sigterm_safe_commands(void **state) {
  (void)state;
  static bench_t b;
  bench_open(&b);
  const char *const args[] = {"--mission", "thruster", NULL};
  pid_t pid = start_and_sync(&b, args);
  for (int k = 0; k < 3; k++) {
    b.t += 0.1;
    send_cycle(&b, 1);
    expect_set(&b, 2000);
  }
  assert_true(fabs(b.rpm - 500.0) < 0.5);
  kill(pid, SIGTERM);
  expect_set(&b, 2000);
  assert_true(fabs(b.ballast_cc - 450.0) < 0.05);
  assert_true(fabs(b.rpm) < 0.5);
  assert_int_equal(b.state, 6);
  assert_int_equal(wait_exit(pid, 3000), 0);
  int msgs[1];
  assert_int_equal(collect(&b, msgs, 1, 100), 0);
  canio_sock_close(&b.s);
}

/* Real time: a set every 100 ms of its own clock; the bench heartbeat stops
 * -> bench lost after --bench-timeout: surfacing commands, exit 1. */
static void test_realtime_bench_lost(void **state) {
  (void)state;
  static bench_t b;
  bench_open(&b);
  const char *const args[] = {"--clock", "realtime", "--bench-timeout", "0.5", NULL};
  pid_t pid = start_ctl(args);
  int msgs[5];
  while (collect(&b, msgs, 1, 20) == 1) { /* what it sent before this bench's first heartbeat */
  }
  /* 1 s with the bench alive: about ten sets */
  double t0 = mono();
  int frames = 0;
  while (mono() - t0 < 1.0) {
    b.t += 0.1;
    send_cycle(&b, 1);
    frames += collect(&b, msgs, 5, 100);
  }
  assert_true(frames >= 5 * 6 && frames <= 5 * 14);
  assert_int_equal(b.state, 1); /* started: descending */
  /* the bench falls silent: within ~0.5 s + a period, surfacing, exit 1 */
  int safe = 0;
  t0 = mono();
  while (mono() - t0 < 5.0 && !safe) {
    /* frames may straddle the windows: any frames, then look at the last
     * heartbeat seen */
    if (collect(&b, msgs, 5, 200) > 0 && (b.faults & 8)) safe = 1;
  }
  assert_true(safe);
  assert_true(fabs(b.ballast_cc - 450.0) < 0.05);
  assert_int_equal(b.state, 6 | 0x80);
  assert_int_equal(wait_exit(pid, 3000), 1);
  canio_sock_close(&b.s);
}

int main(void) {
  IF = getenv("HUG_VCAN_IF");
  if (!IF || !*IF) {
    printf("HUG_VCAN_IF not set: skipped (the vcan runner sets it)\n");
    return 77;
  }
  signal(SIGPIPE, SIG_IGN);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_lockstep_contract),   cmocka_unit_test(test_lockstep_leak_abort),
      cmocka_unit_test(test_lockstep_duration),   cmocka_unit_test(test_sigterm_safe_commands),
      cmocka_unit_test(test_realtime_bench_lost),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
