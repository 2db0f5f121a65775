/* The HUG protocol over a real CAN socket (vcan): every message round
 * trip, interoperation with can-utils (cansend, candump) and canmatrix.
 * Needs HUG_VCAN_IF (the vcan runner sets it); exits 77 without it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "hug/can_io.h"
#include "hug/canio_socket.h"
#include "../test_exec.h"

static const char *IF;

static double mono_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* ---- candump, its output read through a pipe ----------------------------------------- */
/* No sleep waits for candump to bind its socket: a test sends a frame
 * candump is to print (again every 100 ms) until candump's output shows it,
 * so that every frame sent after that is captured. */
typedef struct {
  pid_t pid;
  int fd;     /* candump's standard output and error */
  int eof;    /* candump ended */
  size_t len; /* bytes in buf */
  char buf[1 << 16];
} dump_t;

/* Starts candump: argv is its command line (NULL-terminated). */
static void dump_start(dump_t *d, const char *const argv[]) {
  int p[2];
  d->eof = 0;
  d->len = 0;
  d->buf[0] = '\0';
  if (pipe(p) != 0) fail_msg("pipe: %s", strerror(errno));
  fflush(stdout);
  d->pid = fork();
  if (d->pid < 0) fail_msg("fork: %s", strerror(errno));
  if (d->pid == 0) {
    /* a failed check leaves the test without stopping candump: it goes with
     * the test's process */
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, 0);
    dup2(p[1], 1);
    dup2(p[1], 2);
    close(p[0]);
    close(p[1]);
    hug_execvp(argv[0], argv);
    dprintf(2, "exec %s: %s\n", argv[0], strerror(errno));
    _exit(127);
  }
  close(p[1]);
  d->fd = p[0];
}

/* Lines of candump's output from byte `from` on that contain needle. */
static int dump_count(const dump_t *d, size_t from, const char *needle) {
  int n = 0;
  for (const char *q = d->buf + from; (q = strstr(q, needle)) != NULL; q += strlen(needle))
    n++;
  return n;
}

/* Reads what candump printed, waiting for it until `end` (mono_s()); 0 when
 * nothing came by then or candump ended (EOF). */
static int dump_read(dump_t *d, double end) {
  int left = (int)((end - mono_s()) * 1e3);
  if (left <= 0) return 0;
  struct pollfd p = {.fd = d->fd, .events = POLLIN};
  if (poll(&p, 1, left) <= 0) return 0;
  if (d->len + 1 >= sizeof d->buf) fail_msg("candump printed more than %zu bytes", sizeof d->buf);
  ssize_t r = read(d->fd, d->buf + d->len, sizeof d->buf - d->len - 1);
  if (r <= 0) {
    d->eof = 1;
    return 0;
  }
  d->len += (size_t)r;
  d->buf[d->len] = '\0';
  return 1;
}

/* Stops candump (SIGTERM; it may have ended by itself) and reaps it. */
static void dump_stop(dump_t *d) {
  int st;
  kill(d->pid, SIGTERM);
  while (waitpid(d->pid, &st, 0) < 0 && errno == EINTR) {
  }
  close(d->fd);
}

/* Sends f every 100 ms until candump has printed `want` (at most timeout_ms):
 * candump has bound its socket once it shows a frame sent after its start. */
static int dump_sync(dump_t *d, canio_sock_t *tx, const canio_frame_t *f, const char *want,
                     int timeout_ms) {
  double end = mono_s() + timeout_ms * 1e-3;
  while (mono_s() < end && !d->eof) {
    assert_int_equal(canio_sock_send_wait(tx, f, 1000), CANIO_SOCK_OK);
    double next = mono_s() + 0.1;
    while (!strstr(d->buf, want) && dump_read(d, next)) {
    }
    if (strstr(d->buf, want)) return 1;
  }
  return 0;
}

/* Waits up to timeout_ms for one frame. */
static int recv_wait(canio_sock_t *s, canio_frame_t *f, int timeout_ms) {
  for (int waited = 0; waited <= timeout_ms; waited += 10) {
    int rc = canio_sock_recv(s, f, 0);
    if (rc != 0) return rc;
    struct pollfd p = {.fd = canio_sock_fd(s), .events = POLLIN};
    poll(&p, 1, 10);
  }
  return 0;
}

static void open_pair(canio_sock_t *tx, canio_sock_t *rx) {
  canio_sock_opts_t o;
  canio_sock_opts_default(&o);
  o.consume_err = 1;
  assert_int_equal(canio_sock_open(tx, IF, NULL, 0, &o), CANIO_SOCK_OK);
  assert_int_equal(canio_sock_open(rx, IF, NULL, 0, &o), CANIO_SOCK_OK);
}

static void fill_values(int msg, int k, double *v) {
  const canio_message_t *m = &canio_messages[msg];
  for (int i = 0; i < m->n_signals; i++) {
    const canio_signal_t *s = &m->signals[i];
    v[i] = s->min + (s->max - s->min) * (double)((k * 7 + i * 3) % 11) / 10.0;
  }
}

/* Every message of the table through a real socket and back through the
 * receive checks, twice (counters advance), from both nodes. */
static void test_round_trip_every_message(void **state) {
  (void)state;
  canio_sock_t a, b;
  open_pair(&a, &b);
  canio_tx_t tx;
  canio_tx_init(&tx);
  canio_rx_t rx_bench, rx_ctrl;
  canio_rx_init(&rx_bench, CANIO_NODE_CONTROLLER); /* the bench hears the controller */
  canio_rx_init(&rx_ctrl, CANIO_NODE_BENCH);       /* and the controller the bench */
  for (int k = 0; k < 2; k++) {
    for (int msg = 0; msg < CANIO_MSG_COUNT; msg++) {
      double v[CANIO_MAX_SIGNALS], o[CANIO_MAX_SIGNALS];
      fill_values(msg, k, v);
      canio_frame_t f, g;
      assert_int_equal(canio_tx_encode(&tx, msg, v, &f), 0);
      assert_int_equal(canio_sock_send_wait(&a, &f, 1000), CANIO_SOCK_OK);
      assert_int_equal(recv_wait(&b, &g, 2000), 1);
      assert_int_equal(g.id, f.id);
      assert_int_equal(g.len, f.len);
      assert_memory_equal(g.data, f.data, f.len);
      assert_true(g.t_ns > 0);
      canio_rx_t *rx = canio_messages[msg].sender == CANIO_NODE_BENCH ? &rx_ctrl : &rx_bench;
      assert_int_equal(canio_rx_check(rx, &g, o), msg);
      for (int i = 2; i < canio_messages[msg].n_signals; i++)
        assert_true(fabs(o[i] - v[i]) <= 0.5 * canio_messages[msg].signals[i].factor + 1e-9);
    }
  }
  assert_int_equal(rx_bench.stats.ok + rx_ctrl.stats.ok, 2 * CANIO_MSG_COUNT);
  assert_int_equal(rx_bench.stats.counter_jump + rx_ctrl.stats.counter_jump, 0);
  canio_sock_close(&a);
  canio_sock_close(&b);
}

static void hex(const canio_frame_t *f, char *out) {
  for (int i = 0; i < f->len; i++)
    sprintf(out + 2 * i, "%02X", f->data[i]);
  out[2 * f->len] = '\0';
}

/* A frame sent with can-utils' cansend is decoded correctly. */
static void test_cansend_decodes(void **state) {
  (void)state;
  if (system("command -v cansend >/dev/null 2>&1") != 0) skip();
  canio_sock_t a, b;
  open_pair(&a, &b);
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_DEPTH_VALID] = 1;
  v[CANIO_SIG_DEPTH_PRESSURE] = 2113.25;
  v[CANIO_SIG_DEPTH_DEPTH] = 199.87;
  v[CANIO_SIG_DEPTH_TEMPERATURE] = 4.12;
  canio_frame_t f, g;
  assert_int_equal(canio_pack(CANIO_MSG_DEPTH, v, 9, &f), 0);
  char h[17], cmd[128];
  hex(&f, h);
  snprintf(cmd, sizeof cmd, "cansend %s %03X#%s", IF, f.id, h);
  assert_int_equal(system(cmd), 0);
  assert_int_equal(recv_wait(&b, &g, 2000), 1);
  canio_rx_t rx;
  canio_rx_init(&rx, CANIO_NODE_BENCH);
  double o[CANIO_MAX_SIGNALS];
  assert_int_equal(canio_rx_check(&rx, &g, o), CANIO_MSG_DEPTH);
  assert_true(fabs(o[CANIO_SIG_DEPTH_DEPTH] - 199.87) < 0.005);
  assert_true(fabs(o[CANIO_SIG_DEPTH_PRESSURE] - 2113.25) < 0.005);
  assert_true(fabs(o[CANIO_SIG_DEPTH_TEMPERATURE] - 4.12) < 0.01);
  canio_sock_close(&a);
  canio_sock_close(&b);
}

/* A frame sent by hugbench shows in candump with the expected bytes. */
static void test_candump_sees_bytes(void **state) {
  (void)state;
  if (system("command -v candump >/dev/null 2>&1") != 0) skip();
  static dump_t d;
  char filter[64];
  snprintf(filter, sizeof filter, "%s,%03X:7FF", IF, CANIO_ID_IMU_ATTITUDE);
  const char *argv[] = {"candump", "-L", filter, NULL};
  dump_start(&d, argv);
  canio_sock_t a, b;
  open_pair(&a, &b);
  double v[CANIO_MAX_SIGNALS] = {0, 0, 1.23, -4.56, 359.99};
  canio_frame_t f;
  assert_int_equal(canio_pack(CANIO_MSG_IMU_ATTITUDE, v, 5, &f), 0);
  char want[64], h[17];
  hex(&f, h);
  snprintf(want, sizeof want, " %s 210#%s\n", IF, h);
  /* sent until candump shows it (it binds its socket some time after it starts) */
  int seen = dump_sync(&d, &a, &f, want, 20000);
  dump_stop(&d);
  if (!seen) fail_msg("candump %s printed no '%s' line within 20 s: '%s'", filter, want + 1, d.buf);
  assert_true(d.buf[0] == '('); /* candump -L: "(1700000000.123456) vcan0 210#..." */
  canio_sock_close(&a);
  canio_sock_close(&b);
}

/* Frames packed by hugbench, captured from the bus by candump, decode with
 * canmatrix reading hug.dbc to the same physical values.  candump captures
 * the whole bus: a probe frame (PROBE_ID, in no message of the table; left
 * out of the log) is sent until candump shows it, then the real frames, and
 * candump's output is read until it has shown every one of them. */
#define PROBE_ID 0x7FF
static void test_canmatrix_from_the_bus(void **state) {
  (void)state;
  if (system("command -v candump >/dev/null 2>&1 && /usr/bin/python3 -c 'import canmatrix' "
             ">/dev/null 2>&1") != 0)
    skip();
  for (int m = 0; m < CANIO_MSG_COUNT; m++)
    assert_true(canio_messages[m].id != PROBE_ID);
  char log[] = "/tmp/hug_bus_XXXXXX", exp[] = "/tmp/hug_exp_XXXXXX";
  int fd = mkstemp(log), fe = mkstemp(exp);
  assert_true(fd >= 0 && fe >= 0);
  FILE *e = fdopen(fe, "w"), *l = fdopen(fd, "w");
  assert_non_null(e);
  assert_non_null(l);
  static dump_t d;
  const char *argv[] = {"candump", "-L", IF, NULL};
  dump_start(&d, argv);
  canio_sock_t a, b;
  open_pair(&a, &b);
  canio_frame_t probe = {.id = PROBE_ID, .len = 1, .data = {0xA5}};
  char want_probe[32];
  snprintf(want_probe, sizeof want_probe, " %s %03X#A5\n", IF, PROBE_ID);
  if (!dump_sync(&d, &a, &probe, want_probe, 20000)) {
    dump_stop(&d);
    fail_msg("candump -L %s did not show the probe frame within 20 s: '%.300s'", IF, d.buf);
  }
  /* the real frames come after the probe(s): count from the end of the
   * last whole line read */
  size_t start = (size_t)(strrchr(d.buf, '\n') + 1 - d.buf);
  canio_tx_t tx;
  canio_tx_init(&tx);
  const int n_frames = CANIO_MSG_COUNT * 3;
  for (int k = 0; k < 3; k++)
    for (int msg = 0; msg < CANIO_MSG_COUNT; msg++) {
      double v[CANIO_MAX_SIGNALS], o[CANIO_MAX_SIGNALS];
      fill_values(msg, k + 5, v);
      canio_frame_t f;
      canio_tx_encode(&tx, msg, v, &f);
      canio_unpack(&f, o);
      assert_int_equal(canio_sock_send_wait(&a, &f, 1000), CANIO_SOCK_OK);
      fprintf(e, "%03X", f.id);
      for (int i = 0; i < canio_messages[msg].n_signals; i++)
        fprintf(e, " %s=%.12g", canio_messages[msg].signals[i].name, o[i]);
      fprintf(e, "\n");
    }
  fclose(e);
  /* every frame is a line "(time) IF ID#DATA"; probes sent before the
   * first one showed may still come before the real frames: wait until
   * candump has shown all of these */
  char any[32];
  snprintf(any, sizeof any, " %s ", IF);
  double end = mono_s() + 20.0;
  int real;
  while ((real = dump_count(&d, start, any) - dump_count(&d, start, want_probe)) < n_frames &&
         dump_read(&d, end)) {
  }
  dump_stop(&d);
  for (char *q = d.buf + start; *q;) { /* the log: the real frames only */
    char *nl = strchr(q, '\n');
    size_t n = nl ? (size_t)(nl - q + 1) : strlen(q);
    if (!strstr(q, want_probe) || strstr(q, want_probe) >= q + n) fwrite(q, 1, n, l);
    q += n;
  }
  fclose(l);
  if (real < n_frames) {
    unlink(log);
    unlink(exp);
    fail_msg("candump -L %s showed %d of the %d frames sent within 20 s", IF, real, n_frames);
  }
  char cmd[512];
  snprintf(cmd, sizeof cmd,
           "/usr/bin/python3 %s/tests/protocol/dbc_decode.py --candump %s/can_io/hug.dbc %s %s",
           HUG_SOURCE_DIR, HUG_SOURCE_DIR, log, exp);
  int rc = system(cmd);
  unlink(log);
  unlink(exp);
  assert_int_equal(rc, 0);
  canio_sock_close(&a);
  canio_sock_close(&b);
}

int main(void) {
  IF = getenv("HUG_VCAN_IF");
  if (!IF || !*IF) {
    printf("HUG_VCAN_IF is not set: skipped (the 'vcan' test runs this on a vcan interface)\n");
    return 77;
  }
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_round_trip_every_message),
      cmocka_unit_test(test_cansend_decodes),
      cmocka_unit_test(test_candump_sees_bytes),
      cmocka_unit_test(test_canmatrix_from_the_bus),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
