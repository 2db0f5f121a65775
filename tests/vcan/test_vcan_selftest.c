/* Self-test of the virtual CAN environment (tests/vcan/run-vcan.sh): on the
 * interface $HUG_VCAN_IF, raw CAN sockets exchange classic and FD frames,
 * the round-trip latency is measured, can-utils (cansend, candump) work, and
 * Debian's /usr/bin/python3 runs python-can and canmatrix.  Exits 77 (skipped)
 * when HUG_VCAN_IF is unset.  Uses only that interface: nothing else. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <errno.h>
#include <fcntl.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>
#include "../test_exec.h"

static const char *ifname;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Appends a line to $HUG_VCAN_NOTES (run-vcan.sh prints it) and to stdout. */
static void note(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static void note(const char *fmt, ...) {
  char line[256];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(line, sizeof line, fmt, ap);
  va_end(ap);
  printf("%s\n", line);
  const char *path = getenv("HUG_VCAN_NOTES");
  if (path && *path) {
    FILE *f = fopen(path, "a");
    if (f) {
      fprintf(f, "%s\n", line);
      fclose(f);
    }
  }
}

/* A raw CAN socket bound to ifname; filters as given (none: all frames). */
static int can_open(const struct can_filter *filters, size_t nfilters, int fd_frames) {
  int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) fail_msg("socket(PF_CAN, SOCK_RAW, CAN_RAW): %s", strerror(errno));
  if (nfilters > 0 && setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
                                 (socklen_t)(nfilters * sizeof filters[0])) != 0)
    fail_msg("CAN_RAW_FILTER: %s", strerror(errno));
  if (fd_frames && setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &fd_frames, sizeof fd_frames))
    fail_msg("CAN_RAW_FD_FRAMES: %s", strerror(errno));
  unsigned idx = if_nametoindex(ifname);
  if (idx == 0) fail_msg("interface %s: %s", ifname, strerror(errno));
  struct sockaddr_can addr;
  memset(&addr, 0, sizeof addr);
  addr.can_family = AF_CAN;
  addr.can_ifindex = (int)idx;
  if (bind(s, (struct sockaddr *)&addr, sizeof addr) != 0)
    fail_msg("bind to %s: %s", ifname, strerror(errno));
  return s;
}

/* Waits up to timeout_ms for a frame; returns the bytes read (0: timeout). */
static size_t can_recv(int s, void *frame, size_t size, int timeout_ms) {
  struct pollfd p = {.fd = s, .events = POLLIN};
  int n = poll(&p, 1, timeout_ms);
  if (n < 0) fail_msg("poll: %s", strerror(errno));
  if (n == 0) return 0;
  ssize_t r = read(s, frame, size);
  if (r < 0) fail_msg("read: %s", strerror(errno));
  return (size_t)r;
}

static void can_send(int s, const void *frame, size_t size) {
  ssize_t w = write(s, frame, size);
  if (w < 0) fail_msg("write: %s", strerror(errno));
  assert_int_equal((size_t)w, size);
}

static void test_classic_frames(void **state) {
  (void)state;
  struct can_filter f[] = {{0x120, CAN_SFF_MASK | CAN_EFF_FLAG},
                           {0x1ABCDE12 | CAN_EFF_FLAG, CAN_EFF_MASK | CAN_EFF_FLAG}};
  int tx = can_open(NULL, 0, 0);
  int rx = can_open(f, 2, 0);

  struct can_frame out, in;
  memset(&out, 0, sizeof out);
  out.can_id = 0x120;
  out.len = 8;
  memcpy(out.data, "\xDE\xAD\xBE\xEF\x00\x11\x22\x33", 8);
  can_send(tx, &out, sizeof out);
  memset(&in, 0, sizeof in);
  assert_int_equal(can_recv(rx, &in, sizeof in, 2000), sizeof in);
  assert_int_equal(in.can_id, 0x120);
  assert_int_equal(in.len, 8);
  assert_memory_equal(in.data, out.data, 8);

  memset(&out, 0, sizeof out);
  out.can_id = 0x1ABCDE12 | CAN_EFF_FLAG;
  out.len = 3;
  memcpy(out.data, "\x01\x02\x03", 3);
  can_send(tx, &out, sizeof out);
  memset(&in, 0, sizeof in);
  assert_int_equal(can_recv(rx, &in, sizeof in, 2000), sizeof in);
  assert_int_equal(in.can_id, 0x1ABCDE12 | CAN_EFF_FLAG);
  assert_int_equal(in.len, 3);
  assert_memory_equal(in.data, "\x01\x02\x03", 3);
  close(tx);
  close(rx);
}

static void test_fd_frame(void **state) {
  (void)state;
  struct can_filter f = {0x7F0, CAN_SFF_MASK | CAN_EFF_FLAG};
  int tx = can_open(NULL, 0, 1);
  int rx = can_open(&f, 1, 1);
  struct canfd_frame out, in;
  memset(&out, 0, sizeof out);
  out.can_id = 0x7F0;
  out.len = 64;
  out.flags = CANFD_BRS;
  for (unsigned i = 0; i < 64; i++)
    out.data[i] = (uint8_t)(i * 7u + 1u);
  if (write(tx, &out, sizeof out) < 0) {
    if (errno == EINVAL) { /* an interface with the classic MTU (16) */
      note("%s does not take CAN FD frames (MTU 16): FD test skipped", ifname);
      close(tx);
      close(rx);
      skip();
    }
    fail_msg("write CAN FD frame: %s", strerror(errno));
  }
  memset(&in, 0, sizeof in);
  assert_int_equal(can_recv(rx, &in, sizeof in, 2000), CANFD_MTU);
  assert_int_equal(in.can_id, 0x7F0);
  assert_int_equal(in.len, 64);
  assert_memory_equal(in.data, out.data, 64);
  close(tx);
  close(rx);
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Ping (0x100) from one socket, pong (0x101) from another, N times. */
static void test_round_trip(void **state) {
  (void)state;
  enum { N = 1000 };
  static double rtt[N];
  struct can_filter fping = {0x100, CAN_SFF_MASK | CAN_EFF_FLAG};
  struct can_filter fpong = {0x101, CAN_SFF_MASK | CAN_EFF_FLAG};
  int a = can_open(&fpong, 1, 0);
  int b = can_open(&fping, 1, 0);
  for (unsigned i = 0; i < N; i++) {
    struct can_frame ping, got;
    memset(&ping, 0, sizeof ping);
    ping.can_id = 0x100;
    ping.len = 4;
    memcpy(ping.data, &i, 4);
    double t0 = now_s();
    can_send(a, &ping, sizeof ping);
    assert_int_equal(can_recv(b, &got, sizeof got, 1000), sizeof got);
    got.can_id = 0x101;
    can_send(b, &got, sizeof got);
    assert_int_equal(can_recv(a, &got, sizeof got, 1000), sizeof got);
    rtt[i] = now_s() - t0;
    assert_int_equal(got.can_id, 0x101);
    assert_memory_equal(got.data, &i, 4);
  }
  qsort(rtt, N, sizeof rtt[0], cmp_double);
  note("round trip on %s (%s, %d ping-pongs): median %.0f us, p99 %.0f us, max %.0f us", ifname,
       getenv("HUG_VCAN_RUNNER") ? getenv("HUG_VCAN_RUNNER") : "?", N, rtt[N / 2] * 1e6,
       rtt[N * 99 / 100] * 1e6, rtt[N - 1] * 1e6);
  close(a);
  close(b);
}

/* Starts argv with stdin from /dev/null and stdout+stderr into a pipe. */
static pid_t spawn(const char *const argv[], int *out_fd) {
  int p[2];
  if (pipe(p) != 0) fail_msg("pipe: %s", strerror(errno));
  pid_t pid = fork();
  if (pid < 0) fail_msg("fork: %s", strerror(errno));
  if (pid == 0) {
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
  *out_fd = p[0];
  return pid;
}

/* Reads into buf (kept NUL-terminated) until it holds needle, EOF or
 * timeout_ms; returns whether needle was seen. */
static int read_until(int fd, char *buf, size_t cap, size_t *len, const char *needle,
                      int timeout_ms) {
  double end = now_s() + timeout_ms * 1e-3;
  while (!strstr(buf, needle)) {
    int left = (int)((end - now_s()) * 1e3);
    if (left <= 0) return 0;
    struct pollfd p = {.fd = fd, .events = POLLIN};
    if (poll(&p, 1, left) <= 0) return 0;
    if (*len + 1 >= cap) return 0;
    ssize_t r = read(fd, buf + *len, cap - *len - 1);
    if (r <= 0) return 0;
    *len += (size_t)r;
    buf[*len] = '\0';
  }
  return 1;
}

/* Waits up to timeout_ms for pid to end (killing it after); returns its exit
 * status, or -1 when it had to be killed or was killed by a signal. */
static int reap(pid_t pid, int timeout_ms) {
  double end = now_s() + timeout_ms * 1e-3;
  int st = 0;
  for (;;) {
    pid_t r = waitpid(pid, &st, WNOHANG);
    if (r == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    if (r < 0) return -1;
    if (now_s() > end) {
      kill(pid, SIGKILL);
      waitpid(pid, &st, 0);
      return -1;
    }
    struct timespec ts = {0, 10 * 1000 * 1000}; /* polled: its end, with a deadline */
    nanosleep(&ts, NULL);
  }
}

static int run(const char *const argv[], char *buf, size_t cap, int timeout_ms) {
  int fd;
  size_t len = 0;
  buf[0] = '\0';
  pid_t pid = spawn(argv, &fd);
  read_until(fd, buf, cap, &len, "\x01never", timeout_ms);
  close(fd);
  return reap(pid, 1000);
}

/* candump sees a frame from cansend; a raw socket sees it too. */
static void test_can_utils(void **state) {
  (void)state;
  struct can_filter f = {0x123, CAN_SFF_MASK | CAN_EFF_FLAG};
  int rx = can_open(&f, 1, 0);
  char filter[64], frame[] = "123#DEADBEEF";
  snprintf(filter, sizeof filter, "%s,123:7FF", ifname);
  const char *dump_argv[] = {"candump", "-L", "-n", "1", filter, NULL};
  int dump_fd;
  pid_t dump = spawn(dump_argv, &dump_fd);
  char dumped[1024] = "", sent[1024];
  size_t len = 0;
  char want[64];
  snprintf(want, sizeof want, " %s 123#DEADBEEF\n", ifname);
  /* candump may not have bound its socket yet: send until it reports. */
  int seen = 0;
  for (int tries = 0; tries < 50 && !seen; tries++) {
    const char *send_argv[] = {"cansend", ifname, frame, NULL};
    int rc = run(send_argv, sent, sizeof sent, 10000);
    if (rc != 0) fail_msg("cansend %s %s: exit status %d: %s", ifname, frame, rc, sent);
    seen = read_until(dump_fd, dumped, sizeof dumped, &len, want, 200);
  }
  close(dump_fd);
  int rc = reap(dump, 5000);
  if (!seen) fail_msg("candump -L -n 1 %s printed no '%s' line: '%s'", filter, want + 1, dumped);
  assert_int_equal(rc, 0);
  /* candump -L: "(1700000000.123456) vcan0 123#DEADBEEF" */
  assert_true(dumped[0] == '(');

  struct can_frame in;
  memset(&in, 0, sizeof in);
  assert_int_equal(can_recv(rx, &in, sizeof in, 2000), sizeof in);
  assert_int_equal(in.can_id, 0x123);
  assert_int_equal(in.len, 4);
  assert_memory_equal(in.data, "\xDE\xAD\xBE\xEF", 4);
  close(rx);
}

/* Debian's python3 (not the one on PATH) with python-can and canmatrix:
 * python-can sends 0x131 and receives 0x130, which canmatrix decodes. */
static const char py_script[] =
    "import sys, can, canmatrix, canmatrix.formats\n"
    "dbc = '''VERSION \"\"\n\nNS_ :\n\nBS_:\n\nBU_: BENCH\n\n"
    "BO_ 304 PING: 4 BENCH\n"
    " SG_ word : 7|32@0+ (1,0) [0|4294967295] \"\" BENCH\n'''\n"
    "db = canmatrix.formats.loads_flat(dbc, import_type='dbc')\n"
    "ping = db.frame_by_id(canmatrix.ArbitrationId(0x130))\n"
    "bus = can.Bus(interface='socketcan', channel=sys.argv[1],\n"
    "              can_filters=[{'can_id': 0x130, 'can_mask': 0x7FF, 'extended': False}])\n"
    "print('ready', flush=True)\n"
    "bus.send(can.Message(arbitration_id=0x131, data=bytes([1, 2, 3]), is_extended_id=False))\n"
    "msg = bus.recv(timeout=20)\n"
    "bus.shutdown()\n"
    "if msg is None: sys.exit('no frame 0x130')\n"
    "print('word=%#x' % ping.decode(bytes(msg.data))['word'].raw_value, flush=True)\n";

static void test_python_can_canmatrix(void **state) {
  (void)state;
  if (access("/usr/bin/python3", X_OK) != 0) fail_msg("/usr/bin/python3: %s", strerror(errno));
  struct can_filter f = {0x131, CAN_SFF_MASK | CAN_EFF_FLAG};
  int rx = can_open(&f, 1, 0);
  int tx = can_open(NULL, 0, 0);
  const char *argv[] = {"/usr/bin/python3", "-c", py_script, ifname, NULL};
  int fd;
  pid_t pid = spawn(argv, &fd);
  char out[8192] = "";
  size_t len = 0;
  double t0 = now_s();
  if (!read_until(fd, out, sizeof out, &len, "ready\n", 60000)) {
    close(fd);
    reap(pid, 1000);
    fail_msg("python-can did not start: %s", out);
  }
  double t_ready = now_s() - t0;

  struct can_frame in, ping;
  memset(&in, 0, sizeof in);
  if (can_recv(rx, &in, sizeof in, 20000) != sizeof in) fail_msg("no frame from python-can");
  assert_int_equal(in.can_id, 0x131);
  assert_int_equal(in.len, 3);
  assert_memory_equal(in.data, "\x01\x02\x03", 3);

  memset(&ping, 0, sizeof ping);
  ping.can_id = 0x130;
  ping.len = 4;
  memcpy(ping.data, "\xDE\xAD\xBE\xEF", 4);
  can_send(tx, &ping, sizeof ping);
  int ok = read_until(fd, out, sizeof out, &len, "word=0xdeadbeef\n", 20000);
  close(fd);
  int rc = reap(pid, 10000);
  if (!ok || rc != 0) fail_msg("python-can/canmatrix: exit status %d, output: %s", rc, out);
  note("/usr/bin/python3 with python-can and canmatrix on %s: up in %.1f s", ifname, t_ready);
  close(rx);
  close(tx);
}

int main(void) {
  ifname = getenv("HUG_VCAN_IF");
  if (!ifname || !*ifname) {
    printf("HUG_VCAN_IF unset: skipped (the ctest test 'vcan' runs this on a vcan interface)\n");
    return 77;
  }
  signal(SIGPIPE, SIG_IGN);
  printf("vcan self-test on %s (%s)\n", ifname,
         getenv("HUG_VCAN_RUNNER") ? getenv("HUG_VCAN_RUNNER") : "HUG_VCAN_IF set by hand");
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_classic_frames),       cmocka_unit_test(test_fd_frame),
      cmocka_unit_test(test_round_trip),           cmocka_unit_test(test_can_utils),
      cmocka_unit_test(test_python_can_canmatrix),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
