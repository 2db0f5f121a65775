/* The bench as a Modbus TCP server, on loopback: a real-time run of the
 * reference controller in process (no CAN interface) with --modbus-listen
 * 127.0.0.1:0, driven by libmodbus clients and Debian's mbpoll; and as a
 * Modbus RTU server (--modbus-rtu) on a pseudo-terminal. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <modbus/modbus.h>

#include "hug/bench_mbio.h" /* bench_mbio_describe_write: the text of an operator event */
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>
#include "../test_exec.h"
#include "modbus_test.h"

static pid_t g_pid;
static int g_port;
static const char *g_clock = "realtime";
static char g_dir[256];
static const char *g_extra[8]; /* more options of the run (NULL-terminated) */

static void nap(double s) {
  struct timespec ts = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
  nanosleep(&ts, NULL);
}

static double mono(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* How long a test waits for the bench to show something (its server up,
 * the loop running, a write taking effect) before it fails saying what did
 * not happen: far beyond what any of them takes, even on a loaded machine. */
#define WAIT_S 30.0

/* Starts `hugbench run` for `secs` and reads the port it listens on (its
 * line "Modbus TCP server on 127.0.0.1:PORT", printed once the server
 * listens); with `rtu` (--modbus-rtu's argument) it serves RTU too, and its
 * line "Modbus RTU server on" is waited for as well. */
void start_bench_rtu(double secs, const char *rtu) {
  snprintf(g_dir, sizeof g_dir, "/tmp/hug-mb-XXXXXX");
  assert_non_null(mkdtemp(g_dir));
  int p[2];
  assert_int_equal(pipe(p), 0);
  fflush(stdout);
  g_pid = fork();
  if (g_pid == 0) {
    dup2(p[1], 1);
    close(p[0]);
    char dur[32], out[300];
    snprintf(dur, sizeof dur, "%g", secs);
    snprintf(out, sizeof out, "%s/run", g_dir);
    /* what is tested is Modbus, not the host's timing: a loaded machine may
     * make the loop fall behind (the run would be "not real time", exit 8) */
    const char *argv[40] = {HUGBENCH,
                            "run",
                            "--clock",
                            g_clock,
                            "--priority",
                            "0",
                            "--duration",
                            dur,
                            "--max-overruns",
                            "100%",
                            "--max-latency",
                            "3600",
                            "--no-dds",
                            "--reference",
                            "--mission glide --depth 30",
                            "--modbus-listen",
                            "127.0.0.1:0",
                            "--out",
                            out};
    int n = 19;
    for (int i = 0; g_extra[i]; i++)
      argv[n++] = g_extra[i];
    if (rtu) {
      argv[n++] = "--modbus-rtu";
      argv[n++] = rtu;
    }
    argv[n] = NULL;
    hug_execv(HUGBENCH, argv);
    _exit(127);
  }
  close(p[1]);
  static char got[4096];
  size_t len = 0;
  const char *tcp_line = "Modbus TCP server on 127.0.0.1:";
  const char *k = NULL;
  int rtu_up = 0;
  double end = mono() + WAIT_S;
  got[0] = '\0';
  for (;;) {
    k = strstr(got, tcp_line);
    rtu_up = strstr(got, "Modbus RTU server on ") != NULL;
    if (k && strchr(k, '\n') && (!rtu || rtu_up)) break;
    int left = (int)((end - mono()) * 1e3);
    struct pollfd pf = {.fd = p[0], .events = POLLIN, .revents = 0};
    ssize_t r = 0;
    if (left > 0 && len + 1 < sizeof got && poll(&pf, 1, left) > 0)
      r = read(p[0], got + len, sizeof got - 1 - len);
    if (r <= 0) {
      close(p[0]);
      kill(g_pid, SIGKILL);
      waitpid(g_pid, NULL, 0);
      g_pid = 0;
      fail_msg(
          "hugbench run did not report its Modbus %s server within %.0f s (%s); it printed: %s",
          k ? "RTU" : "TCP", WAIT_S, r == 0 && left > 0 ? "it ended" : "no line", got);
    }
    len += (size_t)r;
    got[len] = '\0';
  }
  g_port = atoi(k + strlen(tcp_line));
  /* the rest of the output is not read: let it go to a file-less end */
  if (fork() == 0) { /* drain the pipe so that the bench never blocks on it */
    char buf[4096];
    while (read(p[0], buf, sizeof buf) > 0) {
    }
    _exit(0);
  }
  close(p[0]);
  assert_true(g_port > 0);
}

static void start_bench(double secs) {
  start_bench_rtu(secs, NULL);
}

/* The same with one more option and its value. */
static void start_bench_opt(double secs, const char *opt, const char *value) {
  g_extra[0] = opt;
  g_extra[1] = value;
  start_bench_rtu(secs, NULL);
  g_extra[0] = g_extra[1] = NULL;
}

int wait_bench(void) {
  int st;
  assert_int_equal(waitpid(g_pid, &st, 0), g_pid);
  g_pid = 0;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* After a test: a bench that a failed test left running is ended, and its
 * run directory removed. */
static int end_bench(void **state) {
  (void)state;
  if (g_pid > 0) {
    kill(g_pid, SIGKILL);
    waitpid(g_pid, NULL, 0);
    g_pid = 0;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_dir);
    if (system(cmd) != 0) return -1;
  }
  g_extra[0] = g_extra[1] = NULL;
  return 0;
}

modbus_t *client(void) {
  modbus_t *c = modbus_new_tcp("127.0.0.1", g_port);
  assert_non_null(c);
  modbus_set_response_timeout(c, 2, 0);
  assert_int_equal(modbus_connect(c), 0);
  return c;
}

/* The simulated time the bench serves (input registers 1-2, ms). */
static double sim_time(modbus_t *c) {
  uint16_t r[2];
  assert_int_equal(modbus_read_input_registers(c, 1, 2, r), 2);
  return ((uint32_t)r[0] << 16 | r[1]) * 0.001;
}

/* Polls (every 10 ms) until the simulated time passes t: the loop runs.
 * Returns the time read then. */
double wait_sim_time(modbus_t *c, double t, const char *what) {
  double end = mono() + WAIT_S, now;
  while ((now = sim_time(c)) <= t) {
    if (mono() > end)
      fail_msg("%s: simulated time %.3f s, not past %.3f s after %.0f s", what, now, t, WAIT_S);
    nap(0.01);
  }
  return now;
}

/* Polls (every 10 ms) until discrete input `addr` reads `value`. */
void wait_input_bit(modbus_t *c, int addr, int value, const char *what) {
  double end = mono() + WAIT_S;
  uint8_t b = (uint8_t)!value;
  for (;;) {
    assert_int_equal(modbus_read_input_bits(c, addr, 1, &b), 1);
    if (b == value) return;
    if (mono() > end)
      fail_msg("%s: discrete input %d still %d after %.0f s", what, addr, b, WAIT_S);
    nap(0.01);
  }
}

char *slurp(const char *name) {
  char path[400];
  snprintf(path, sizeof path, "%s/run/%s", g_dir, name);
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  static char buf[1 << 22];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = '\0';
  fclose(f);
  return buf;
}

void cleanup(void) {
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_dir);
  assert_int_equal(system(cmd), 0);
}

/* An operator's write as events.csv's text says it: the register's name,
 * its value scaled, signed where the register is, and its unit. */
static void test_describe_write(void **state) {
  char buf[96];
  (void)state;
  assert_int_equal(bench_mbio_describe_write(1004, 500, buf, sizeof buf), 0);
  assert_string_equal(buf, "holding register FAULT_DEPTH_OFFSET = 5.00 m");
  assert_int_equal(bench_mbio_describe_write(1004, (uint16_t)-250, buf, sizeof buf), 0);
  assert_string_equal(buf, "holding register FAULT_DEPTH_OFFSET = -2.50 m");
  assert_int_equal(bench_mbio_describe_write(10, 1, buf, sizeof buf), 0);
  assert_string_equal(buf, "coil FAULT_LEAK on");
  assert_int_equal(bench_mbio_describe_write(1999, 7, buf, sizeof buf), -1);
  assert_non_null(strstr(buf, "not in the map"));
}

/* test_registers' telemetry: every row before t_on has leak 0, every row
 * from it on leak 1. */
static void check_leak_rows(double t_on) {
  const char *tel = slurp("telemetry.csv");
  int col = -1, ci = 0;
  for (const char *q = tel; *q && *q != '\n'; ci++) {
    size_t n = strcspn(q, ",\n");
    if (n == 4 && strncmp(q, "leak", 4) == 0) col = ci;
    q += n;
    if (*q == ',') q++;
  }
  assert_true(col > 0);
  int before = 0, after = 0;
  for (const char *row = strchr(tel, '\n'); row && row[1]; row = strchr(row + 1, '\n')) {
    double tr = atof(row + 1);
    const char *q = row + 1;
    for (int j = 0; j < col; j++)
      q = strchr(q, ',') + 1;
    int leak = atoi(q);
    if (tr < t_on - 1e-9) {
      assert_int_equal(leak, 0);
      before++;
    } else {
      assert_int_equal(leak, 1);
      after++;
    }
  }
  assert_true(before > 5 && after > 2);
}

/* Every kind of register, read and written; the writes take effect in the
 * loop (events.csv, telemetry); exceptions for what the map does not allow;
 * STOP ends the run with a complete record. */
static void test_registers(void **state) {
  (void)state;
  start_bench(60);
  modbus_t *c = client();
  uint16_t r[40];
  uint8_t b[20];
  /* the loop runs: a second simulated (the telemetry has rows before the leak below) */
  wait_sim_time(c, 1.0, "the loop");
  /* input registers: map version 2, simulated time, depth near the surface */
  assert_int_equal(modbus_read_input_registers(c, 0, 36, r), 36);
  assert_int_equal(modbus_read_input_registers(c, 0, 37, r), -1); /* one past the map */
  assert_int_equal(errno, EMBXILADD);
  assert_int_equal(r[0], MAP_VERSION);
  double t = ((uint32_t)r[1] << 16 | r[2]) * 0.001;
  assert_true(t > 0.5 && t < 10);
  double depth = (int32_t)((uint32_t)r[3] << 16 | r[4]) * 0.001;
  assert_true(depth > -1 && depth < 5);
  assert_true(r[14] > 2000 && r[14] < 4000); /* battery voltage, 0.01 V: 20..40 V */
  /* discrete inputs: no leak, run active, not paused */
  assert_int_equal(modbus_read_input_bits(c, 0, 5, b), 5);
  assert_int_equal(modbus_read_input_bits(c, 0, 6, b), -1); /* one past the map */
  assert_int_equal(errno, EMBXILADD);
  assert_int_equal(modbus_read_input_bits(c, 0, 5, b), 5);
  assert_int_equal(b[0], 0);
  assert_int_equal(b[3], 1);
  assert_int_equal(b[4], 0);
  /* holding: the run's water (the vehicle's trim density, 998.0 kg/m^3) */
  assert_int_equal(modbus_read_registers(c, 0, 6, r), 6);
  assert_int_equal(r[2], 9980);
  assert_int_equal(r[3], 2500);
  /* coils: RUN on, faults off */
  assert_int_equal(modbus_read_bits(c, 0, 17, b), 17);
  assert_int_equal(b[0], 1);
  assert_int_equal(b[10], 0);
  /* writes */
  assert_int_equal(modbus_write_register(c, 2, 10100), 1); /* density 1010.0 */
  assert_int_equal(modbus_write_register(c, 3, 300), 1);   /* rpm limit */
  assert_int_equal(modbus_write_bit(c, 10, 1), 1);         /* leak on */
  wait_input_bit(c, 0, 1, "the leak coil");                /* the leak alarm is up */
  /* and the run goes on with it for half a second (telemetry rows with the leak) */
  wait_sim_time(c, sim_time(c) + 0.5, "the loop after the leak");
  assert_int_equal(modbus_read_registers(c, 2, 1, r), 1);
  assert_int_equal(r[0], 10100);
  /* exceptions: an address the map does not have, a value out of range, a
   * function it does not serve; the bench answers and goes on */
  errno = 0;
  assert_int_equal(modbus_write_bit(c, 5, 1), -1);
  assert_int_equal(errno, EMBXILADD);
  assert_int_equal(modbus_write_register(c, 2, 5), -1); /* 0.5 kg/m^3 */
  assert_int_equal(errno, EMBXILVAL);
  assert_int_equal(modbus_read_input_registers(c, 60, 1, r), -1);
  assert_int_equal(errno, EMBXILADD);
  assert_int_equal(modbus_write_bit(c, 0, 1), -1); /* RUN is not written */
  assert_int_equal(errno, EMBXILADD);
  uint8_t raw[] = {0x01, 0x2B, 0x0E, 0x01, 0x00}; /* slave 1: read device identification */
  assert_true(modbus_send_raw_request(c, raw, sizeof raw) > 0);
  uint8_t rsp[MODBUS_TCP_MAX_ADU_LENGTH];
  int hl = modbus_get_header_length(c);
  assert_int_equal(modbus_receive_confirmation(c, rsp), hl + 2);
  assert_int_equal(rsp[hl], 0x2B | 0x80);                           /* an exception ... */
  assert_int_equal(rsp[hl + 1], MODBUS_EXCEPTION_ILLEGAL_FUNCTION); /* ... illegal function */
  /* still answering */
  assert_int_equal(modbus_read_input_registers(c, 0, 1, r), 1);
  /* STOP: the run ends, with a complete record */
  assert_int_equal(modbus_write_bit(c, 1, 1), 1);
  modbus_close(c);
  modbus_free(c);
  assert_int_equal(wait_bench(), 0);
  const char *ev = slurp("events.csv");
  assert_non_null(strstr(ev, ",operator,1002,10100,"));
  assert_non_null(strstr(ev, ",operator,1003,300,"));
  /* the text column decodes them: register name, scaled value, unit */
  assert_non_null(
      strstr(ev, ",operator (Modbus) wrote holding register WATER_DENSITY = 1010.0 kg/m^3\n"));
  assert_non_null(strstr(ev, ",operator (Modbus) wrote holding register RPM_LIMIT = 300 rpm\n"));
  const char *on = strstr(ev, ",fault_on,");
  assert_non_null(on);
  assert_non_null(strstr(ev, "operator:leak"));
  /* the leak is in telemetry from the next step on: the fault_on falls in
   * the step after the write (the same simulated time as the operator
   * event, at most one 1 ms step later), every row before it has leak 0 and
   * every row from it on leak 1 */
  const char *op = strstr(ev, ",operator,10,1,");
  assert_non_null(op);
  while (op > ev && op[-1] != '\n')
    op--;
  double t_op = atof(op);
  const char *fo = strstr(op, ",fault_on,");
  assert_non_null(fo);
  while (fo > ev && fo[-1] != '\n')
    fo--;
  double t_on = atof(fo);
  assert_true(t_on >= t_op - 1e-9 && t_on <= t_op + 0.0011);
  check_leak_rows(t_on);
  const char *runj = slurp("run.json");
  assert_non_null(strstr(runj, "\"complete\": true"));
  double t_end = -1;
  const char *sm = slurp("summary.txt");
  const char *k = strstr(sm, "simulated");
  assert_non_null(k);
  t_end = atof(k + strlen("simulated"));
  assert_true(t_end > 1.0 && t_end < 30.0); /* stopped long before its 60 s */
  cleanup();
}

/* PAUSE: simulated time stands still while the wall clock runs on; the
 * controller is told (RUN_STATE 2) and holds its own time, so a pause
 * longer than its sensor timeout (1 s) costs it nothing; resume goes on
 * where it was; both in events.csv and the summary. */
static void pause_resume(const char *clock) {
  g_clock = clock;
  start_bench(strcmp(clock, "lockstep") == 0 ? 3600 : 60);
  g_clock = "realtime";
  modbus_t *c = client();
  uint8_t b[8];
  wait_sim_time(c, 0.0, "the loop");
  assert_int_equal(modbus_write_bit(c, 2, 1), 1); /* PAUSE */
  wait_input_bit(c, 4, 1, "PAUSE");
  assert_int_equal(modbus_read_input_bits(c, 3, 2, b), 2);
  assert_int_equal(b[0], 1); /* run active */
  assert_int_equal(b[1], 1); /* paused */
  assert_int_equal(modbus_read_bits(c, 2, 1, b), 1);
  assert_int_equal(b[0], 1); /* the PAUSE coil reads back */
  double t0 = sim_time(c);
  /* the pause held for 1.6 s of wall time, longer than the controller's
   * sensor timeout (1 s): what is tested, not a wait for anything (a
   * slower machine only makes the pause longer) */
  nap(1.6);
  double t1 = sim_time(c);
  assert_true(t1 == t0); /* 1.6 s of wall time: not a millisecond simulated */
  assert_int_equal(modbus_write_bit(c, 2, 0), 1); /* resume */
  wait_sim_time(c, t1 + 0.3, "resume");
  assert_int_equal(modbus_read_input_bits(c, 4, 1, b), 1);
  assert_int_equal(b[0], 0);
  assert_int_equal(modbus_write_bit(c, 1, 1), 1); /* STOP */
  modbus_close(c);
  modbus_free(c);
  assert_int_equal(wait_bench(), 0);
  const char *ev = slurp("events.csv");
  const char *p = strstr(ev, ",paused,");
  assert_non_null(p);
  assert_non_null(strstr(p, ",resumed,"));
  assert_null(strstr(ev, ",watchdog_trip,"));
  const char *sm = slurp("summary.txt");
  assert_non_null(strstr(sm, "paused             1 time(s) by the operator"));
  /* the controller held: no fault (a sensor lost would be bit 1) */
  assert_non_null(strstr(sm, "faults 0x00"));
  cleanup();
}

static void test_pause_realtime(void **state) {
  (void)state;
  pause_resume("realtime");
}

static void test_pause_lockstep(void **state) {
  (void)state;
  pause_resume("lockstep");
}

/* A client that floods malformed frames (random bytes, MBAP headers that
 * lie about their length or protocol, PDUs cut short; no write function
 * code anywhere), reconnecting each time the server drops it, as fast as
 * it can until told to stop. */
static _Atomic int g_flooding;
static _Atomic unsigned long g_flood_bytes;
static _Atomic int g_flood_conns; /* connections it made */

static void *flood(void *arg) {
  (void)arg;
  uint32_t x = 12345u;
  struct sockaddr_in a = {.sin_family = AF_INET, .sin_port = htons((uint16_t)g_port)};
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  while (g_flooding) {
    int s = socket(AF_INET, SOCK_STREAM, 0);
    if (s < 0 || connect(s, (struct sockaddr *)&a, sizeof a) != 0) {
      if (s >= 0) close(s);
      nap(0.01); /* the flooder's pace between refused connects */
      continue;
    }
    g_flood_conns++;
    uint8_t buf[4096];
    for (int round = 0; round < 64 && g_flooding; round++) {
      size_t n = 0;
      while (n + 16 < sizeof buf) {
        x = x * 1664525u + 1013904223u;
        switch ((x >> 28) % 4) {
        case 0: /* random bytes */
          for (int k = 0; k < 12; k++)
            buf[n++] = (uint8_t)((x >> (k % 24)) ^ (uint32_t)k * 37u);
          break;
        case 1: /* an MBAP header whose length lies: 300 bytes announced */
          buf[n++] = 0;
          buf[n++] = 1;
          buf[n++] = 0;
          buf[n++] = 0;
          buf[n++] = 0x01;
          buf[n++] = 0x2C;
          buf[n++] = 1;
          buf[n++] = 3;
          break;
        case 2: /* a wrong protocol identifier */
          buf[n++] = 0;
          buf[n++] = 2;
          buf[n++] = 0x12;
          buf[n++] = 0x34;
          buf[n++] = 0;
          buf[n++] = 6;
          buf[n++] = 1;
          buf[n++] = 4;
          buf[n++] = 0;
          buf[n++] = 0;
          buf[n++] = 0;
          buf[n++] = 1;
          break;
        default: /* a read cut short */
          buf[n++] = 0;
          buf[n++] = 3;
          buf[n++] = 0;
          buf[n++] = 0;
          buf[n++] = 0;
          buf[n++] = 3;
          buf[n++] = 1;
          buf[n++] = 4;
          break;
        }
      }
      /* no byte is a write's function code, so that no run of rubbish can
       * parse as a write (Modbus has no way to tell an operator from noise:
       * a valid write is obeyed) */
      for (size_t k = 0; k < n; k++)
        if (buf[k] == 5 || buf[k] == 6 || buf[k] == 15 || buf[k] == 16) buf[k] = 0x41;
      ssize_t w = send(s, buf, n, MSG_NOSIGNAL);
      if (w <= 0) break; /* dropped by the server: connect again */
      g_flood_bytes += (unsigned long)w;
    }
    close(s);
  }
  return NULL;
}

/* Malformed frames in a flood from one client: the bench answers a good
 * client throughout, the loop runs on, the rubbish is counted, and the run
 * ends complete. */
static void test_malformed_flood(void **state) {
  (void)state;
  start_bench(60);
  modbus_t *c = client();
  double t0 = wait_sim_time(c, 0.0, "the loop");
  g_flooding = 1;
  pthread_t th;
  assert_int_equal(pthread_create(&th, NULL, flood, NULL), 0);
  uint16_t r[36];
  int good = 0;
  double t1 = t0, end = mono() + WAIT_S;
  /* reads (20 a second) beside the flood for at least 3 s, until the loop
   * has run 2 s of simulated time and the flood has sent 100 kB and been
   * dropped (and come back) twice */
  while (good < 60 || t1 <= t0 + 2.0 || g_flood_bytes <= 100000 || g_flood_conns < 3) {
    if (mono() > end)
      fail_msg("after %.0f s beside the flood: %d good reads, %.3f s simulated, %lu bytes "
               "flooded, %d connections",
               WAIT_S, good, t1 - t0, (unsigned long)g_flood_bytes, (int)g_flood_conns);
    assert_int_equal(modbus_read_input_registers(c, 0, 36, r), 36);
    assert_int_equal(r[0], MAP_VERSION);
    good++;
    t1 = sim_time(c);
    nap(0.05); /* the good client's pace */
  }
  g_flooding = 0;
  pthread_join(th, NULL);
  assert_true(g_flood_bytes > 100000);            /* it did flood */
  assert_true(t1 > t0 + 2.0);                     /* and the loop ran on meanwhile */
  assert_int_equal(modbus_write_bit(c, 1, 1), 1); /* STOP */
  modbus_close(c);
  modbus_free(c);
  assert_int_equal(wait_bench(), 0);
  const char *sm = slurp("summary.txt");
  const char *k = strstr(sm, "  Modbus ");
  assert_non_null(k);
  printf("  %d good reads beside %lu bytes of rubbish;%.260s\n", good, g_flood_bytes, k + 8);
  unsigned long long clients = 0, req = 0, rep = 0, wr = 0, ef = 0, ea = 0, ev = 0;
  assert_int_equal(sscanf(k,
                          " Modbus %llu client(s) (%*u refused), %llu requests, %llu replies, "
                          "%llu writes; exceptions: function %llu, address %llu, value %llu",
                          &clients, &req, &rep, &wr, &ef, &ea, &ev),
                   7);
  assert_true(clients > 2); /* the flooder was dropped and came back */
  unsigned long long mal = 0;
  const char *km = strstr(k, "malformed ");
  assert_non_null(km);
  assert_int_equal(sscanf(km, "malformed %llu", &mal), 1);
  assert_true(mal > clients / 2); /* the rubbish was dropped and counted, not answered */
  assert_int_equal(wr, 1);        /* and none of it wrote: the one write is STOP */
  assert_non_null(strstr(slurp("run.json"), "\"complete\": true"));
  cleanup();
}

/* 16 clients at once, and one that connects and stalls mid-request: the
 * others are served, the loop runs on, malformed bytes change nothing. */
static void test_many_clients_and_a_stalled_one(void **state) {
  (void)state;
  start_bench(20);
  /* a client that sends half a request and then nothing */
  int s = socket(AF_INET, SOCK_STREAM, 0);
  struct sockaddr_in a = {.sin_family = AF_INET, .sin_port = htons((uint16_t)g_port)};
  inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  assert_int_equal(connect(s, (struct sockaddr *)&a, sizeof a), 0);
  uint8_t half[] = {0x00, 0x01, 0x00, 0x00, 0x00, 0x06, 0x01};
  assert_int_equal(write(s, half, sizeof half), (ssize_t)sizeof half);
  /* and one that sends garbage */
  int g = socket(AF_INET, SOCK_STREAM, 0);
  assert_int_equal(connect(g, (struct sockaddr *)&a, sizeof a), 0);
  uint8_t junk[64];
  for (int i = 0; i < 64; i++)
    junk[i] = (uint8_t)(i * 37 + 11);
  assert_int_equal(write(g, junk, sizeof junk), (ssize_t)sizeof junk);
  modbus_t *c[16];
  for (int i = 0; i < 16; i++)
    c[i] = client();
  uint16_t r[4];
  double t_prev = -1;
  for (int round = 0; round < 20; round++)
    for (int i = 0; i < 16; i++) {
      assert_int_equal(modbus_read_input_registers(c[i], 0, 3, r), 3);
      double t = ((uint32_t)r[1] << 16 | r[2]) * 0.001;
      assert_true(t >= t_prev - 0.2); /* the loop runs on */
      if (t > t_prev) t_prev = t;
    }
  /* the loop runs on with the stalled and the garbage clients connected:
   * its simulated time passes 2 s (read from the bench, no sleep); then STOP
   * ends the run, with a complete record, before its 20 s */
  double end = mono() + WAIT_S;
  while (t_prev < 2.0) {
    if (mono() > end) fail_msg("the loop's time stands at %.3f s", t_prev);
    assert_int_equal(modbus_read_input_registers(c[0], 0, 3, r), 3);
    double t = ((uint32_t)r[1] << 16 | r[2]) * 0.001;
    if (t > t_prev) t_prev = t;
  }
  assert_int_equal(modbus_write_bit(c[0], 1, 1), 1);
  for (int i = 0; i < 16; i++) {
    modbus_close(c[i]);
    modbus_free(c[i]);
  }
  assert_int_equal(wait_bench(), 0);
  close(s);
  close(g);
  const char *sm = slurp("summary.txt");
  const char *sim = strstr(sm, "simulated ");
  assert_non_null(sim);
  double simulated = strtod(sim + strlen("simulated "), NULL);
  if (!(simulated >= 2.0 && simulated < 20.0)) fail_msg("simulated %g s: %s", simulated, sm);
  cleanup();
}

/* A raw TCP connection to the bench (no libmodbus: frames as they are). */
static int raw_connect(void) {
  int s = socket(AF_INET, SOCK_STREAM, 0);
  assert_true(s >= 0);
  struct sockaddr_in a = {.sin_family = AF_INET, .sin_port = htons((uint16_t)g_port)};
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  assert_int_equal(connect(s, (struct sockaddr *)&a, sizeof a), 0);
  return s;
}

/* Reads from s until the bench closes it (at most `max` bytes kept);
 * fails when it has not closed within WAIT_S.  Returns the bytes read. */
static size_t read_to_close(int s, uint8_t *ans, size_t max, const char *what) {
  size_t n = 0;
  double end = mono() + WAIT_S;
  for (;;) {
    int left = (int)((end - mono()) * 1e3);
    struct pollfd pf = {.fd = s, .events = POLLIN, .revents = 0};
    if (left <= 0 || poll(&pf, 1, left) <= 0)
      fail_msg("%s: the bench did not close the connection within %.0f s", what, WAIT_S);
    uint8_t buf[512];
    ssize_t r = recv(s, buf, sizeof buf, 0);
    if (r <= 0) return n;
    for (ssize_t i = 0; i < r && n < max; i++)
      ans[n++] = buf[i];
  }
}

/* Sends `req` on a new connection, says it has no more (shutdown), and
 * reads what comes back until the bench closes the connection. */
static size_t exchange(const uint8_t *req, size_t len, uint8_t *ans, size_t max, const char *what) {
  int s = raw_connect();
  assert_int_equal(send(s, req, len, MSG_NOSIGNAL), (ssize_t)len);
  assert_int_equal(shutdown(s, SHUT_WR), 0);
  size_t n = read_to_close(s, ans, max, what);
  close(s);
  return n;
}

static unsigned long long summary_count(const char *sm, const char *label) {
  const char *k = strstr(sm, label);
  if (!k) fail_msg("no '%s' in the summary: %s", label, sm);
  return strtoull(k + strlen(label), NULL, 10);
}

/* Modbus TCP framing (Modbus messaging on TCP/IP implementation guide
 * 1.0b, 3.1.3; application protocol 1.1b3, 4.1 and 6): a frame whose MBAP
 * length is out of 2..254 or does not fit its function code, or whose
 * protocol identifier is not 0, or whose function code is an exception's
 * (0x80..0xFF), is dropped unanswered and counted; the unit identifier is
 * not a filter on TCP: any is answered, and echoed. */
static void test_mbap_conformance(void **state) {
  (void)state;
  start_bench(600);
  uint8_t ans[1024];
  static const struct {
    const char *what;
    uint8_t req[12];
  } bad[] = {
      {"MBAP length 0", {0, 1, 0, 0, 0x00, 0x00, 1, 4, 0, 0, 0, 1}},
      {"MBAP length 3", {0, 1, 0, 0, 0x00, 0x03, 1, 4, 0, 0, 0, 1}},
      {"MBAP length 20", {0, 1, 0, 0, 0x00, 0x14, 1, 4, 0, 0, 0, 1}},
      {"MBAP length 300", {0, 1, 0, 0, 0x01, 0x2C, 1, 4, 0, 0, 0, 1}},
      {"MBAP length 65535", {0, 1, 0, 0, 0xFF, 0xFF, 1, 4, 0, 0, 0, 1}},
      {"protocol id 1", {0, 1, 0, 1, 0x00, 0x06, 1, 4, 0, 0, 0, 1}},
      {"protocol id 0x1234", {0, 1, 0x12, 0x34, 0x00, 0x06, 1, 4, 0, 0, 0, 1}},
      {"function code 0x81", {0, 1, 0, 0, 0x00, 0x06, 1, 0x81, 0, 1, 0, 1}},
      {"function code 0x84", {0, 1, 0, 0, 0x00, 0x06, 1, 0x84, 0, 0, 0, 1}},
      {"function code 0", {0, 1, 0, 0, 0x00, 0x06, 1, 0, 0, 0, 0, 1}},
  };
  int n_bad = (int)(sizeof bad / sizeof bad[0]);
  for (int i = 0; i < n_bad; i++) {
    size_t n = exchange(bad[i].req, sizeof bad[i].req, ans, sizeof ans, bad[i].what);
    if (n != 0)
      fail_msg("%s: answered (%zu bytes, function code 0x%02x)", bad[i].what, n,
               n > 7 ? ans[7] : 0);
  }
  /* a good frame, one with a bad protocol id (its length right: skipped),
   * a good one: two answers, the first's and the third's */
  uint8_t three[] = {0, 1, 0, 0, 0, 6, 1, 4, 0, 0, 0, 1, /* input register 0 */
                     0, 2, 0, 7, 0, 6, 1, 4, 0, 0, 0, 1, /* protocol 7 */
                     0, 3, 0, 0, 0, 6, 1, 4, 0, 0, 0, 1};
  size_t n = exchange(three, sizeof three, ans, sizeof ans, "good, bad protocol, good");
  assert_int_equal(n, 2 * 11);
  assert_int_equal(ans[1], 1);
  assert_int_equal(ans[12], 3);
  assert_int_equal(ans[7], 4);
  assert_int_equal(ans[9] << 8 | ans[10], MAP_VERSION);
  /* the unit id: any is answered, and echoed */
  static const uint8_t units[] = {0, 1, 17, 247, 255};
  for (size_t u = 0; u < sizeof units; u++) {
    uint8_t q[] = {0, 9, 0, 0, 0, 6, units[u], 4, 0, 0, 0, 1};
    assert_int_equal(exchange(q, sizeof q, ans, sizeof ans, "unit id"), 11);
    assert_int_equal(ans[6], units[u]);
    assert_int_equal(ans[7], 4);
  }
  modbus_t *c = client();
  assert_int_equal(modbus_write_bit(c, 1, 1), 1); /* STOP */
  modbus_close(c);
  modbus_free(c);
  assert_int_equal(wait_bench(), 0);
  const char *sm = slurp("summary.txt");
  /* every bad frame counted (a frame cut short by the close counts too) */
  unsigned long long mal = summary_count(sm, "malformed ");
  if (mal < (unsigned long long)n_bad + 1)
    fail_msg("%llu malformed counted for %d bad frames and a bad protocol id", mal, n_bad);
  cleanup();
}

static long rss_kb(pid_t pid) {
  char path[64], line[256];
  snprintf(path, sizeof path, "/proc/%d/status", (int)pid);
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  long kb = -1;
  while (fgets(line, sizeof line, f))
    if (sscanf(line, "VmRSS: %ld kB", &kb) == 1) break;
  fclose(f);
  assert_true(kb > 0);
  return kb;
}

/* 64 idle clients (connected, silent) against a real-time run (mlockall):
 * a 65th can still read and STOP the run -- it takes the slot of the
 * quietest -- and the bench's resident memory stays within 20 MB of what it
 * was without them (no thread, no stack per client). */
static void test_idle_clients(void **state) {
  (void)state;
  start_bench(600);
  modbus_t *c = client();
  wait_sim_time(c, 0.0, "the loop");
  modbus_close(c);
  modbus_free(c);
  long rss0 = rss_kb(g_pid);
  int idle[64];
  for (int i = 0; i < 64; i++)
    idle[i] = raw_connect();
  c = client();
  uint16_t r[1];
  assert_int_equal(modbus_read_input_registers(c, 0, 1, r), 1); /* the 65th is served */
  assert_int_equal(r[0], MAP_VERSION);
  long rss1 = rss_kb(g_pid);
  printf("  resident memory %ld kB without clients, %ld kB with 64 idle ones\n", rss0, rss1);
  assert_true(rss1 - rss0 < 20 * 1024);
  assert_int_equal(modbus_write_bit(c, 1, 1), 1); /* STOP */
  modbus_close(c);
  modbus_free(c);
  assert_int_equal(wait_bench(), 0);
  for (int i = 0; i < 64; i++)
    close(idle[i]);
  const char *sm = slurp("summary.txt");
  assert_true(summary_count(sm, "displaced ") >= 33); /* 32 slots: 65 came, 33 made room */
  cleanup();
}

/* --modbus-idle: a client that sends nothing, or half a frame, is dropped
 * after the idle time (here short) and counted. */
static void test_idle_timeout(void **state) {
  (void)state;
  start_bench_opt(600, "--modbus-idle", "0.5");
  int s = raw_connect(), h = raw_connect();
  uint8_t half[] = {0x00, 0x01, 0x00, 0x00, 0x00, 0x06, 0x01};
  assert_int_equal(send(h, half, sizeof half, MSG_NOSIGNAL), (ssize_t)sizeof half);
  uint8_t ans[64];
  assert_int_equal(read_to_close(s, ans, sizeof ans, "a silent client"), 0);
  assert_int_equal(read_to_close(h, ans, sizeof ans, "a client with half a frame"), 0);
  close(s);
  close(h);
  modbus_t *c = client();
  assert_int_equal(modbus_write_bit(c, 1, 1), 1); /* STOP */
  modbus_close(c);
  modbus_free(c);
  assert_int_equal(wait_bench(), 0);
  assert_true(summary_count(slurp("summary.txt"), "idle timeouts ") >= 2);
  cleanup();
}

/* Waits (WAIT_S, polling) for the bench to end by itself; its exit status. */
static int wait_bench_ends(const char *what) {
  double end = mono() + WAIT_S;
  int st;
  for (;;) {
    pid_t r = waitpid(g_pid, &st, WNOHANG);
    if (r == g_pid) {
      g_pid = 0;
      return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    }
    if (mono() > end) fail_msg("%s: the run had not ended %.0f s later", what, WAIT_S);
    nap(0.05); /* the pace of the look at the process */
  }
}

/* --max-pause: a PAUSE that nobody lifts (its client gone) ends the run as
 * an error after the limit (here short), recorded in run.json and
 * events.csv. */
static void test_pause_limit(void **state) {
  (void)state;
  start_bench_opt(600, "--max-pause", "1");
  modbus_t *c = client();
  wait_sim_time(c, 0.0, "the loop");
  assert_int_equal(modbus_write_bit(c, 2, 1), 1); /* PAUSE */
  wait_input_bit(c, 4, 1, "PAUSE");
  modbus_close(c);
  modbus_free(c);
  assert_int_equal(wait_bench_ends("a pause past --max-pause"), 1);
  assert_non_null(strstr(slurp("run.json"), "\"end_reason\": \"pause_limit\""));
  const char *ev = slurp("events.csv");
  const char *p = strstr(ev, ",paused,");
  assert_non_null(p);
  assert_non_null(strstr(p, ",pause_limit,"));
  assert_non_null(strstr(slurp("summary.txt"), "--max-pause"));
  cleanup();
}

int have_mbpoll(void) {
  return system("command -v mbpoll >/dev/null 2>&1") == 0;
}

/* Runs `mbpoll ARGS` into out (its standard output and error); its status. */
int mbpoll(const char *args, char *out, size_t size) {
  char cmd[256];
  snprintf(cmd, sizeof cmd, "mbpoll %s 2>&1", args);
  FILE *f = popen(cmd, "r");
  assert_non_null(f);
  size_t n = fread(out, 1, size - 1, f);
  out[n] = '\0';
  return pclose(f);
}

/* Debian's mbpoll reads the documented input registers. */
static void test_mbpoll(void **state) {
  (void)state;
  if (!have_mbpoll()) skip();
  start_bench(20);
  modbus_t *c = client();
  wait_sim_time(c, 0.5, "the loop"); /* half a second simulated */
  modbus_close(c);
  modbus_free(c);
  char args[128], out[4096] = "";
  snprintf(args, sizeof args, "-m tcp -p %d -t 3 -r 1 -c 3 -1 127.0.0.1", g_port);
  assert_int_equal(mbpoll(args, out, sizeof out), 0);
  /* reference 1 = address 0: the map version */
  char want[32];
  snprintf(want, sizeof want, "[1]: \t%d\n", MAP_VERSION);
  assert_non_null(strstr(out, want));
  const char *k = strstr(out, "[3]: \t");
  assert_non_null(k);
  double t = atof(k + 5) * 0.001; /* the low word of the simulated time (ms) */
  assert_true(t > 0.5 && t < 20);
  snprintf(args, sizeof args, "-m tcp -p %d -t 4 -r 3 -1 127.0.0.1 5", g_port);
  assert_true(mbpoll(args, out, sizeof out) != 0);
  assert_non_null(strstr(out, "Illegal data value"));
  kill(g_pid, SIGTERM);
  wait_bench();
  cleanup();
}

int main(void) {
  signal(SIGPIPE, SIG_IGN);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_describe_write),
      cmocka_unit_test(test_registers),
      cmocka_unit_test(test_pause_realtime),
      cmocka_unit_test(test_pause_lockstep),
      cmocka_unit_test(test_many_clients_and_a_stalled_one),
      cmocka_unit_test(test_malformed_flood),
      cmocka_unit_test_teardown(test_mbap_conformance, end_bench),
      cmocka_unit_test_teardown(test_idle_clients, end_bench),
      cmocka_unit_test_teardown(test_idle_timeout, end_bench),
      cmocka_unit_test_teardown(test_pause_limit, end_bench),
      cmocka_unit_test(test_mbpoll),
      cmocka_unit_test(test_rtu),
  };
  /* TEST_FILTER=test_idle* runs only the tests it matches (cmocka's filter) */
  if (getenv("TEST_FILTER")) cmocka_set_test_filter(getenv("TEST_FILTER"));
  return cmocka_run_group_tests(tests, NULL, NULL);
}
