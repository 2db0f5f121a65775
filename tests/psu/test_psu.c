/*
 * The bench supply over Modbus (hug/bench_psu.h) against the simulated
 * supply hugpsu (fixtures/instruments): description files (the shipped one,
 * and broken ones), encoding, the electrical model seen through the client
 * (constant voltage, constant current, output off, a brown-out), mbpoll
 * reading the same registers, malformed requests, several clients, a lost
 * connection, a supply that is not there, and Modbus RTU over
 * pseudo-terminals.  Everything stays on 127.0.0.1 and on ptys.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <netinet/in.h>
#include <arpa/inet.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "hug/bench_psu.h"
#include "../test_exec.h"
#include "psu_test.h"

#define V_TOL 0.006  /* V: half a count of 0.01 V, and float */
#define A_TOL 0.0006 /* A: half a count of 0.001 A */

char g_dir[200]; /* scratch directory of this run */

static pid_t g_live[8]; /* simulators started and not stopped yet (killed at the end) */

static void live(pid_t pid, int add) {
  for (size_t i = 0; i < sizeof g_live / sizeof g_live[0]; i++)
    if (add ? g_live[i] == 0 : g_live[i] == pid) {
      g_live[i] = add ? pid : 0;
      return;
    }
}

double mono(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

void sleep_s(double s) {
  struct timespec ts = {(time_t)s, (long)((s - floor(s)) * 1e9)};
  nanosleep(&ts, NULL);
}

/* Sleeps until mono() reads t (CLOCK_MONOTONIC): a pace or a hold of a
 * test's own, never a wait for something else to happen. */
static void sleep_until(double t) {
  struct timespec ts = {(time_t)t, (long)((t - floor(t)) * 1e9)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
  }
}

static void scratch(char *buf, size_t n, const char *name) {
  snprintf(buf, n, "%s/%s", g_dir, name);
}

/* ---- the simulated supply ------------------------------------------------------------ */
/* Reads one line from fd within timeout_s; 0 or -1. */
static int read_line(int fd, char *buf, size_t n, double timeout_s) {
  size_t k = 0;
  double end = mono() + timeout_s;
  while (k + 1 < n) {
    struct pollfd p = {fd, POLLIN, 0};
    int left = (int)((end - mono()) * 1000);
    char c;
    if (left <= 0 || poll(&p, 1, left) <= 0) return -1;
    if (read(fd, &c, 1) != 1) return -1;
    if (c == '\n') break;
    buf[k++] = c;
  }
  buf[k] = '\0';
  return 0;
}

/* Starts hugpsu with `desc` and the extra arguments (NULL-terminated), on
 * a free port of 127.0.0.1 unless the extras say otherwise, and waits for
 * its ready line. */
void sim_start(sim_t *s, const char *desc, const char *const *extra) {
  const char *argv[24];
  int n = 0, pfd[2];
  static unsigned runs;
  memset(s, 0, sizeof *s);
  snprintf(s->log, sizeof s->log, "%s/hugpsu-%u.log", g_dir, runs++);
  argv[n++] = HUG_PSU_PATH;
  argv[n++] = "--log";
  argv[n++] = s->log;
  for (int i = 0; extra != NULL && extra[i] != NULL && n < 20; i++)
    argv[n++] = extra[i];
  if (extra == NULL || (strcmp(extra[0], "--port") != 0 && strcmp(extra[0], "--rtu") != 0)) {
    argv[n++] = "--port";
    argv[n++] = "0";
  }
  argv[n++] = desc;
  argv[n] = NULL;
  assert_int_equal(pipe(pfd), 0);
  s->pid = fork();
  assert_true(s->pid >= 0);
  if (s->pid == 0) {
    dup2(pfd[1], STDOUT_FILENO);
    close(pfd[0]);
    close(pfd[1]);
    hug_execv(HUG_PSU_PATH, argv);
    _exit(127);
  }
  close(pfd[1]);
  live(s->pid, 1);
  /* its ready line ("... on 127.0.0.1:PORT (Modbus TCP ..." or "... (Modbus RTU ..."),
   * printed once it serves */
  if (read_line(pfd[0], s->line, sizeof s->line, 30.0) != 0) {
    kill(s->pid, SIGKILL);
    waitpid(s->pid, NULL, 0);
    live(s->pid, 0);
    close(pfd[0]);
    fail_msg("hugpsu %s did not become ready (no ready line within 30 s; read '%s')", desc,
             s->line);
  }
  close(pfd[0]);
  {
    const char *at = strstr(s->line, "127.0.0.1:");
    if (at != NULL) s->port = (unsigned)strtoul(at + 10, NULL, 10);
  }
}

/* SIGTERM, and hugpsu must exit 0 within 3 s. */
void sim_stop(sim_t *s) {
  int st = 0;
  double end = mono() + 3.0;
  pid_t r = 0;
  live(s->pid, 0);
  kill(s->pid, SIGTERM);
  while (mono() < end && (r = waitpid(s->pid, &st, WNOHANG)) == 0)
    sleep_s(0.01); /* polled: its exit, with a deadline */
  if (r != s->pid) {
    kill(s->pid, SIGKILL);
    waitpid(s->pid, NULL, 0);
    fail_msg("hugpsu did not stop on SIGTERM within 3 s");
  }
  assert_true(WIFEXITED(st));
  assert_int_equal(WEXITSTATUS(st), 0);
}

void load(const char *path, bench_psu_desc_t *d) {
  char err[512];
  int rc = bench_psu_desc_load(path, d, err, sizeof err);
  if (rc != MBIO_PSU_OK) fail_msg("%s", err);
}

/* Opens the fixture's supply at the simulator's port. */
static void open_sim(bench_psu_t *psu, const sim_t *s, const char *desc_path) {
  bench_psu_desc_t d;
  char err[MBIO_PSU_ERROR_MAX];
  int rc;
  load(desc_path, &d);
  d.port = s->port;
  rc = bench_psu_desc_open(psu, &d, err, sizeof err);
  if (rc != MBIO_PSU_OK) fail_msg("open: %s (%s)", err, bench_psu_desc_strerror(rc));
}

void ok(bench_psu_t *psu, int rc) {
  if (rc != MBIO_PSU_OK) fail_msg("%s: %s", bench_psu_desc_strerror(rc), bench_psu_last_error(psu));
}

/* The setpoints, then the output on. */
void switch_on(bench_psu_t *psu, double volts, double amps) {
  ok(psu, bench_psu_set_voltage(psu, volts));
  ok(psu, bench_psu_set_current_limit(psu, amps));
  ok(psu, bench_psu_set_output(psu, 1));
}

void expect_read(bench_psu_t *psu, double volts, double amps) {
  double v = -1, a = -1;
  ok(psu, bench_psu_read(psu, &v, &a));
  if (fabs(v - volts) > V_TOL || fabs(a - amps) > A_TOL)
    fail_msg("read %.4f V %.4f A, expected %.4f V %.4f A", v, a, volts, amps);
}

/* ---- the description file ------------------------------------------------------------ */
static void test_fixture_loads(void **state) {
  bench_psu_desc_t d;
  (void)state;
  load(PSU_FILE, &d);
  assert_string_equal(d.name, "psu-sim");
  assert_int_equal(d.transport, MBIO_PSU_TCP);
  assert_string_equal(d.host, "127.0.0.1");
  assert_int_equal(d.port, 5020);
  assert_int_equal(d.slave_id, 1);
  assert_true(fabs(d.response_timeout - 0.5) < 1e-12);
  assert_true(d.voltage_max == 60.0 && d.current_max == 5.0);
  assert_int_equal(d.reg[MBIO_PSU_OUTPUT].kind, MBIO_PSU_COIL);
  assert_int_equal(d.reg[MBIO_PSU_VOLTAGE_SET].kind, MBIO_PSU_HOLDING);
  assert_int_equal(d.reg[MBIO_PSU_VOLTAGE_SET].address, 0);
  assert_true(d.reg[MBIO_PSU_VOLTAGE_SET].scale == 0.01);
  assert_int_equal(d.reg[MBIO_PSU_CURRENT_LIMIT].address, 1);
  assert_int_equal(d.reg[MBIO_PSU_VOLTAGE].kind, MBIO_PSU_INPUT);
  assert_int_equal(d.reg[MBIO_PSU_CURRENT].address, 1);
  assert_true(d.reg[MBIO_PSU_POWER].present);
  assert_int_equal(d.reg[MBIO_PSU_POWER].type, MBIO_PSU_F32);
  assert_int_equal(d.reg[MBIO_PSU_POWER].low_word_first, 0);
  assert_int_equal(bench_psu_desc_reg_words(&d.reg[MBIO_PSU_POWER]), 2);
}

static void test_encode_decode(void **state) {
  bench_psu_desc_reg_t r = {1, MBIO_PSU_HOLDING, 0, MBIO_PSU_U16, 0, 0.01, 0.0};
  uint16_t w[2] = {0, 0};
  double v;
  (void)state;
  assert_int_equal(bench_psu_desc_encode(&r, 24.0, 0, w), MBIO_PSU_OK);
  assert_int_equal(w[0], 2400);
  assert_int_equal(bench_psu_desc_encode(&r, 655.36, 0, w), MBIO_PSU_ERANGE);
  assert_int_equal(w[0], 2400); /* unchanged */
  assert_int_equal(bench_psu_desc_encode(&r, 700, 1, w), MBIO_PSU_OK);
  assert_int_equal(w[0], 65535);
  assert_int_equal(bench_psu_desc_encode(&r, NAN, 1, w), MBIO_PSU_EINVAL);
  /* s16 with an offset: value = raw * 0.001 - 1 */
  r.type = MBIO_PSU_S16;
  r.scale = 0.001;
  r.offset = -1.0;
  assert_int_equal(bench_psu_desc_encode(&r, -2.0, 0, w), MBIO_PSU_OK);
  assert_int_equal(w[0], (uint16_t)-1000);
  assert_int_equal(bench_psu_desc_decode(&r, w, &v), MBIO_PSU_OK);
  assert_true(fabs(v + 2.0) < 1e-12);
  /* 32 bits, both word orders */
  r.type = MBIO_PSU_U32;
  r.scale = 0.001;
  r.offset = 0;
  r.low_word_first = 0;
  assert_int_equal(bench_psu_desc_encode(&r, 70000.0, 0, w), MBIO_PSU_OK); /* raw 70 000 000 */
  assert_int_equal(w[0], 70000000u >> 16);
  assert_int_equal(w[1], 70000000u & 0xFFFFu);
  r.low_word_first = 1;
  assert_int_equal(bench_psu_desc_encode(&r, 70000.0, 0, w), MBIO_PSU_OK);
  assert_int_equal(w[1], 70000000u >> 16);
  assert_int_equal(w[0], 70000000u & 0xFFFFu);
  assert_int_equal(bench_psu_desc_decode(&r, w, &v), MBIO_PSU_OK);
  assert_true(fabs(v - 70000.0) < 1e-9);
  r.type = MBIO_PSU_S32;
  assert_int_equal(bench_psu_desc_encode(&r, -5.5, 0, w), MBIO_PSU_OK);
  assert_int_equal(w[0], 0xEA84); /* -5500 = 0xFFFFEA84, low word first */
  assert_int_equal(w[1], 0xFFFF);
  assert_int_equal(bench_psu_desc_decode(&r, w, &v), MBIO_PSU_OK);
  assert_true(fabs(v + 5.5) < 1e-12);
  /* f32: 48.0 = 0x42400000 */
  r.type = MBIO_PSU_F32;
  r.scale = 1;
  r.low_word_first = 0;
  assert_int_equal(bench_psu_desc_encode(&r, 48.0, 0, w), MBIO_PSU_OK);
  assert_int_equal(w[0], 0x4240);
  assert_int_equal(w[1], 0x0000);
  w[0] = 0x7FC0; /* NaN */
  assert_int_equal(bench_psu_desc_decode(&r, w, &v), MBIO_PSU_EPROTO);
}

static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  char *buf = calloc(1, 65536);
  assert_non_null(f);
  assert_non_null(buf);
  (void)fread(buf, 1, 65535, f);
  fclose(f);
  return buf;
}

/* Writes the fixture with `from` replaced by `to` to the scratch dir. */
static void variant(const char *name, const char *from, const char *to, char *path, size_t n) {
  char *src = slurp(PSU_FILE), *at = strstr(src, from);
  FILE *f;
  if (at == NULL) fail_msg("'%s' is not in the fixture", from);
  scratch(path, n, name);
  f = fopen(path, "w");
  assert_non_null(f);
  fwrite(src, 1, (size_t)(at - src), f);
  fputs(to, f);
  fputs(at + strlen(from), f);
  fclose(f);
  free(src);
}

/* The fixture broken one way each: the file's name, the text replaced and
 * its replacement, the error expected and substrings of its message. */
static const struct {
  const char *name, *from, *to;
  int rc;
  const char *want[3]; /* substrings of the message */
} bad_descriptions[] = {
    {"unknown-key.yaml",
     "slave_id: 1\n",
     "slave_id: 1\nslave: 2\n",
     MBIO_PSU_ESCHEMA,
     {":8:1: field 'slave': ", "unknown key 'slave'", "slave_id"}},
    {"duplicate-key.yaml",
     "slave_id: 1\n",
     "slave_id: 1\nslave_id: 2\n",
     MBIO_PSU_ESCHEMA,
     {":8:1: field 'slave_id': ", "given twice", NULL}},
    {"unknown-reg-key.yaml",
     "{kind: coil, address: 0}",
     "{kind: coil, adress: 0}",
     MBIO_PSU_ESCHEMA,
     {":11:34: field 'functions.output.adress'", "unknown key 'adress'", "address"}},
    {"bad-type.yaml",
     "type: u16, scale: 0.01, unit: V}\n  current",
     "type: u15, scale: 0.01, unit: V}\n  current",
     MBIO_PSU_ESCHEMA,
     {":12:55: field 'functions.voltage_setpoint.type'", "'u15' is not accepted",
      "u16, s16, u32, s32 or f32"}},
    {"overlap.yaml",
     "current_limit:    {kind: holding, address: 1",
     "current_limit:    {kind: holding, address: 0",
     MBIO_PSU_ESCHEMA,
     {":13:46: field 'functions.current_limit.address'", "holding 0 overlaps 'voltage_setpoint'",
      NULL}},
    {"overlap-32bit.yaml",
     "measured_power:   {kind: input, address: 2",
     "measured_power:   {kind: input, address: 1",
     MBIO_PSU_ESCHEMA,
     {"field 'functions.measured_power.address'", "input 1..2 overlaps 'measured_current'", NULL}},
    {"missing-field.yaml",
     "{kind: coil, address: 0}",
     "{kind: coil}",
     MBIO_PSU_ESCHEMA,
     {":11:3: field 'functions.output.address'",
      "required field is missing from 'functions.output'", NULL}},
    {"missing-function.yaml",
     "  measured_current: {kind: input, address: 1, type: u16, scale: 0.001, unit: A}\n",
     "",
     MBIO_PSU_ESCHEMA,
     {"field 'functions.measured_current'", "required field is missing from 'functions'", NULL}},
    {"no-word-order.yaml",
     ", word_order: high_first",
     "",
     MBIO_PSU_ESCHEMA,
     {"field 'functions.measured_power'", "'word_order' is missing", NULL}},
    {"bad-number.yaml",
     "scale: 0.001, unit: A}\n  measured_voltage",
     "scale: lots, unit: A}\n  measured_voltage",
     MBIO_PSU_ESCHEMA,
     {"field 'functions.current_limit.scale'", "must be a number, got 'lots'", NULL}},
    {"bad-port.yaml",
     "port: 5020",
     "port: http",
     MBIO_PSU_ESCHEMA,
     {":6:32: field 'transport.tcp.port'", "whole number", "'http'"}},
    {"bad-unit.yaml",
     "unit: W}",
     "unit: mW}",
     MBIO_PSU_ESCHEMA,
     {"field 'functions.measured_power.unit'", "'mW' is not accepted", "in W"}},
    {"setpoint-input.yaml",
     "voltage_setpoint: {kind: holding",
     "voltage_setpoint: {kind: input",
     MBIO_PSU_ESCHEMA,
     {"functions.voltage_setpoint.kind", "holding register", NULL}},
    {"both-transports.yaml",
     "  tcp: {host: 127.0.0.1, port: 5020}\n",
     "  tcp: {host: 127.0.0.1, port: 5020}\n  rtu: {device: /dev/ttyS0, baud: 19200, parity: "
     "even, data_bits: 8, stop_bits: 1}\n",
     MBIO_PSU_ESCHEMA,
     {"field 'transport'", "exactly one of 'tcp' or 'rtu'", NULL}},
    {"bad-parity.yaml",
     "  tcp: {host: 127.0.0.1, port: 5020}\n",
     "  rtu: {device: /dev/ttyS0, baud: 19200, parity: evn, data_bits: 8, stop_bits: 1}\n",
     MBIO_PSU_ESCHEMA,
     {"field 'transport.rtu.parity'", "'evn' is not accepted", "none, even or odd"}},
    {"bad-baud.yaml",
     "  tcp: {host: 127.0.0.1, port: 5020}\n",
     "  rtu: {device: /dev/ttyS0, baud: 19000, parity: even, data_bits: 8, stop_bits: 1}\n",
     MBIO_PSU_ESCHEMA,
     {"field 'transport.rtu.baud'", "19000", NULL}},
    {"syntax.yaml",
     "name: psu-sim\n",
     "name: 'psu-sim\n",
     MBIO_PSU_EPARSE,
     {"YAML syntax error", NULL, NULL}},
    {"format-2.yaml",
     "format: 1",
     "format: 2",
     MBIO_PSU_ESCHEMA,
     {":3:9: field 'format'", "format 2", NULL}},
};

static void test_bad_descriptions(void **state) {
  const size_t n = sizeof bad_descriptions / sizeof bad_descriptions[0];
  (void)state;
  for (size_t i = 0; i < n; i++) {
    char path[400], err[512];
    bench_psu_desc_t d, before;
    int rc;
    variant(bad_descriptions[i].name, bad_descriptions[i].from, bad_descriptions[i].to, path,
            sizeof path);
    memset(&d, 0x5A, sizeof d);
    before = d;
    rc = bench_psu_desc_load(path, &d, err, sizeof err);
    if (rc != bad_descriptions[i].rc)
      fail_msg("%s: rc %d (%s), expected %d", bad_descriptions[i].name, rc, err,
               bad_descriptions[i].rc);
    if (strncmp(err, path, strlen(path)) != 0)
      fail_msg("%s: '%s' does not name the file", bad_descriptions[i].name, err);
    for (int j = 0; j < 3; j++)
      if (bad_descriptions[i].want[j] != NULL && strstr(err, bad_descriptions[i].want[j]) == NULL)
        fail_msg("%s: '%s' lacks '%s'", bad_descriptions[i].name, err, bad_descriptions[i].want[j]);
    assert_memory_equal(&d, &before, sizeof d); /* unchanged on error */
    print_message("  %s\n", err);
  }
  {
    char err[256];
    bench_psu_desc_t d;
    assert_int_equal(bench_psu_desc_load("/nonexistent/psu.yaml", &d, err, sizeof err),
                     MBIO_PSU_EIO);
    assert_non_null(strstr(err, "/nonexistent/psu.yaml: cannot open"));
  }
}

/* ---- the electrical model through the client ------------------------------------------- */
static void test_constant_voltage(void **state) {
  static const char *const extra[] = {"--load-ohms", "12", NULL};
  sim_t s;
  bench_psu_t psu;
  double p = 0;
  int on = -1;
  (void)state;
  sim_start(&s, PSU_FILE, extra);
  open_sim(&psu, &s, PSU_FILE);
  ok(&psu, bench_psu_set_voltage(&psu, 24.0));
  ok(&psu, bench_psu_set_current_limit(&psu, 2.0));
  expect_read(&psu, 0, 0); /* output still off */
  ok(&psu, bench_psu_set_output(&psu, 1));
  ok(&psu, bench_psu_get_output(&psu, &on));
  assert_int_equal(on, 1);
  expect_read(&psu, 24.0, 2.0); /* 24 V / 12 ohm = 2.0 A: just at the limit */
  ok(&psu, bench_psu_read_power(&psu, &p));
  assert_true(fabs(p - 48.0) < 0.01);
  ok(&psu, bench_psu_set_voltage(&psu, 12.0));
  expect_read(&psu, 12.0, 1.0);
  /* beyond the rating: refused before anything is sent */
  {
    unsigned long req = psu.count.requests;
    assert_int_equal(bench_psu_set_voltage(&psu, 61.0), MBIO_PSU_ERANGE);
    assert_non_null(strstr(bench_psu_last_error(&psu), "rating"));
    assert_int_equal(bench_psu_set_current_limit(&psu, -0.1), MBIO_PSU_ERANGE);
    assert_int_equal(bench_psu_set_voltage(&psu, NAN), MBIO_PSU_EINVAL);
    assert_int_equal(psu.count.requests, req);
  }
  assert_int_equal(psu.count.failures, 0);
  bench_psu_close(&psu);
  bench_psu_close(&psu); /* twice is fine */
  sim_stop(&s);
}

static void test_constant_current(void **state) {
  static const char *const extra[] = {"--load-ohms", "6", NULL};
  sim_t s;
  bench_psu_t psu;
  double p = 0;
  (void)state;
  sim_start(&s, PSU_FILE, extra);
  open_sim(&psu, &s, PSU_FILE);
  switch_on(&psu, 24.0, 2.0);
  /* 24 V / 6 ohm would be 4 A: limited to 2 A, the voltage folds back to 12 V */
  expect_read(&psu, 12.0, 2.0);
  ok(&psu, bench_psu_read_power(&psu, &p));
  assert_true(fabs(p - 24.0) < 0.01);
  ok(&psu, bench_psu_set_current_limit(&psu, 5.0)); /* back to constant voltage */
  expect_read(&psu, 24.0, 4.0);
  bench_psu_close(&psu);
  sim_stop(&s);
}

static void test_output_off(void **state) {
  sim_t s;
  bench_psu_t psu;
  int on = -1;
  (void)state;
  sim_start(&s, PSU_FILE, NULL);
  open_sim(&psu, &s, PSU_FILE);
  switch_on(&psu, 24.0, 2.0);
  expect_read(&psu, 24.0, 2.0);
  ok(&psu, bench_psu_set_output(&psu, 0));
  expect_read(&psu, 0.0, 0.0);
  ok(&psu, bench_psu_get_output(&psu, &on));
  assert_int_equal(on, 0);
  bench_psu_close(&psu);
  sim_stop(&s);
}

/* t= of the log lines that write the voltage setpoint to `raw`. */
static int log_times(const char *log, const char *what, double *t, int max) {
  FILE *f = fopen(log, "r");
  char line[512];
  int n = 0;
  assert_non_null(f);
  while (n < max && fgets(line, sizeof line, f) != NULL) {
    const char *at = strstr(line, " t=");
    if (strstr(line, what) != NULL && at != NULL) t[n++] = strtod(at + 3, NULL);
  }
  fclose(f);
  return n;
}

static void test_brownout(void **state) {
  sim_t s;
  bench_psu_t psu;
  double t0, t[4];
  int reads = 0;
  (void)state;
  sim_start(&s, PSU_FILE, NULL); /* 12 ohm */
  open_sim(&psu, &s, PSU_FILE);
  ok(&psu, bench_psu_set_current_limit(&psu, 3.0));
  ok(&psu, bench_psu_set_voltage(&psu, 24.0));
  ok(&psu, bench_psu_set_output(&psu, 1));
  expect_read(&psu, 24.0, 2.0);
  /* the brown-out: 18 V for 0.5 s, then back to 24 V; read every 50 ms
   * meanwhile.  The 0.5 s is the brown-out's length (what is tested), and
   * the reads are paced by the clock, not by how long each one takes */
  ok(&psu, bench_psu_set_voltage(&psu, 18.0));
  t0 = mono();
  for (int k = 0; k < 9 && mono() - t0 < 0.45; k++) {
    expect_read(&psu, 18.0, 1.5);
    reads++;
    sleep_until(t0 + 0.05 * (k + 1));
  }
  sleep_until(t0 + 0.5);
  ok(&psu, bench_psu_set_voltage(&psu, 24.0));
  expect_read(&psu, 24.0, 2.0);
  assert_true(reads >= 5);
  bench_psu_close(&psu);
  sim_stop(&s);
  /* the log has both writes, 0.5 s apart */
  assert_int_equal(log_times(s.log, "holding 0 = 1800 (voltage_setpoint)", t, 4), 1);
  assert_int_equal(log_times(s.log, "holding 0 = 2400 (voltage_setpoint)", t + 1, 3), 2);
  if (!(t[2] - t[0] >= 0.5 && t[2] - t[0] < 1.0))
    fail_msg("the brown-out lasted %.3f s in the log, not 0.5 s", t[2] - t[0]);
}

/* ---- mbpoll --------------------------------------------------------------------------- */
/* Runs mbpoll with args; the values of its "[ref]: value" lines. */
int mbpoll(const char *args, double *v, int max) {
  char cmd[512], line[256];
  FILE *p;
  int n = 0;
  snprintf(cmd, sizeof cmd, "%s %s 2>&1", HUG_MBPOLL, args);
  p = popen(cmd, "r");
  assert_non_null(p);
  char out[4096] = "";
  while (fgets(line, sizeof line, p) != NULL) {
    int ref;
    double x;
    if (n < max && sscanf(line, "[%d]: %lf", &ref, &x) == 2) v[n++] = x;
    if (strlen(out) + strlen(line) < sizeof out) strcat(out, line);
  }
  if (pclose(p) != 0) fail_msg("'%s' failed:\n%s", cmd, out);
  return n;
}

static void test_mbpoll_reads_the_scaling(void **state) {
  sim_t s;
  bench_psu_t psu;
  char args[256];
  double v[4];
  (void)state;
  if (access(HUG_MBPOLL, X_OK) != 0) skip();
  sim_start(&s, PSU_FILE, NULL); /* 12 ohm */
  open_sim(&psu, &s, PSU_FILE);
  switch_on(&psu, 24.0, 2.5);
  /* input registers 0 and 1 (mbpoll -0: protocol addresses): 0.01 V and 0.001 A per count */
  snprintf(args, sizeof args, "-m tcp -a 1 -0 -t 3 -r 0 -c 2 -1 -p %u 127.0.0.1", s.port);
  assert_int_equal(mbpoll(args, v, 4), 2);
  assert_true(v[0] == 2400 && v[1] == 2000); /* 24.00 V, 2.000 A */
  /* the power, f32 with the high word first (mbpoll -B) */
  snprintf(args, sizeof args, "-m tcp -a 1 -0 -t 3:float -B -r 2 -c 1 -1 -p %u 127.0.0.1", s.port);
  assert_int_equal(mbpoll(args, v, 4), 1);
  assert_true(fabs(v[0] - 48.0) < 1e-3);
  /* the setpoints as written, and the output coil */
  snprintf(args, sizeof args, "-m tcp -a 1 -0 -t 4 -r 0 -c 2 -1 -p %u 127.0.0.1", s.port);
  assert_int_equal(mbpoll(args, v, 4), 2);
  assert_true(v[0] == 2400 && v[1] == 2500);
  snprintf(args, sizeof args, "-m tcp -a 1 -0 -t 0 -r 0 -c 1 -1 -p %u 127.0.0.1", s.port);
  assert_int_equal(mbpoll(args, v, 4), 1);
  assert_true(v[0] == 1);
  /* and a write from mbpoll is what the client reads: 15.00 V */
  snprintf(args, sizeof args, "-m tcp -a 1 -0 -t 4 -r 0 -1 -p %u 127.0.0.1 1500", s.port);
  (void)mbpoll(args, v, 4);
  expect_read(&psu, 15.0, 1.25);
  bench_psu_close(&psu);
  sim_stop(&s);
}

/* A second layout: holding registers only, 32-bit types of both word
 * orders, an offset, an output register, no power. */
static const char k_layout32[] =
    "format: 1\n"
    "name: psu-32bit\n"
    "transport:\n"
    "  tcp: {host: 127.0.0.1, port: 502}\n"
    "slave_id: 17\n"
    "response_timeout: 0.25\n"
    "functions:\n"
    "  output:           {kind: holding, address: 110, type: u16}\n"
    "  voltage_setpoint: {kind: holding, address: 100, type: f32, word_order: low_first, unit: V}\n"
    "  current_limit:    {kind: holding, address: 102, type: u32, word_order: high_first,\n"
    "                     scale: 0.0001, unit: A}\n"
    "  measured_voltage: {kind: holding, address: 200, type: s32, word_order: low_first,\n"
    "                     scale: 0.001, unit: V}\n"
    "  measured_current: {kind: holding, address: 202, type: s16, scale: 0.001, offset: -10,\n"
    "                     unit: A}\n";

static void write_text(const char *name, const char *text, char *path, size_t n) {
  FILE *f;
  scratch(path, n, name);
  f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

static void test_32bit_layout(void **state) {
  sim_t s;
  bench_psu_t psu;
  char path[400], args[256];
  double v[4], w;
  (void)state;
  write_text("psu-32bit.yaml", k_layout32, path, sizeof path);
  sim_start(&s, path, NULL);
  open_sim(&psu, &s, path);
  assert_int_equal(psu.desc.slave_id, 17);
  switch_on(&psu, 24.0, 1.5);
  expect_read(&psu, 18.0, 1.5); /* 12 ohm: constant current, 1.5 A * 12 ohm */
  assert_int_equal(bench_psu_read_power(&psu, &w), MBIO_PSU_ENOTSUP);
  if (access(HUG_MBPOLL, X_OK) == 0) {
    /* s32, low word first (mbpoll's default order): 18 V = 18000 counts */
    snprintf(args, sizeof args, "-m tcp -a 17 -0 -t 4:int -r 200 -c 1 -1 -p %u 127.0.0.1", s.port);
    assert_int_equal(mbpoll(args, v, 4), 1);
    assert_true(v[0] == 18000);
    /* s16 with offset -10 A: 1.5 A = 11500 counts */
    snprintf(args, sizeof args, "-m tcp -a 17 -0 -t 4 -r 202 -c 1 -1 -p %u 127.0.0.1", s.port);
    assert_int_equal(mbpoll(args, v, 4), 1);
    assert_true(v[0] == 11500);
  }
  /* a write to a measurement is refused by the supply */
  {
    bench_psu_desc_t d = psu.desc;
    bench_psu_t bad;
    char err[MBIO_PSU_ERROR_MAX];
    d.reg[MBIO_PSU_VOLTAGE_SET] = d.reg[MBIO_PSU_VOLTAGE]; /* a wrong description */
    ok(&bad, bench_psu_desc_open(&bad, &d, err, sizeof err));
    assert_int_equal(bench_psu_set_voltage(&bad, 1.0), MBIO_PSU_EEXCEPTION);
    assert_non_null(strstr(bench_psu_last_error(&bad), "Illegal data address"));
    assert_int_equal(bad.count.exceptions, 1);
    bench_psu_close(&bad);
  }
  bench_psu_close(&psu);
  sim_stop(&s);
}

/* ---- malformed requests, several clients, a lost connection ------------------------------- */
static int tcp_connect(unsigned port) {
  struct sockaddr_in a;
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  assert_true(fd >= 0);
  memset(&a, 0, sizeof a);
  a.sin_family = AF_INET;
  a.sin_port = htons((uint16_t)port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  assert_int_equal(connect(fd, (struct sockaddr *)&a, sizeof a), 0);
  return fd;
}

/* Sends one Modbus TCP request (unit 1, PDU given) and returns the
 * response PDU's length (or -1 when none within 1 s). */
static int raw_request(int fd, const uint8_t *pdu, size_t n, uint8_t *rsp, size_t max) {
  uint8_t adu[300], hdr[7];
  static uint16_t tid = 1;
  size_t got = 0, len;
  adu[0] = (uint8_t)(tid >> 8);
  adu[1] = (uint8_t)tid;
  tid++;
  adu[2] = adu[3] = 0;
  adu[4] = (uint8_t)((n + 1) >> 8);
  adu[5] = (uint8_t)(n + 1);
  adu[6] = 1;
  memcpy(adu + 7, pdu, n);
  assert_int_equal(write(fd, adu, n + 7), (ssize_t)(n + 7));
  while (got < 7) {
    struct pollfd p = {fd, POLLIN, 0};
    ssize_t k;
    if (poll(&p, 1, 1000) <= 0) return -1;
    k = read(fd, hdr + got, 7 - got);
    if (k <= 0) return -1;
    got += (size_t)k;
  }
  len = (size_t)(hdr[4] << 8 | hdr[5]) - 1;
  assert_true(len <= max);
  for (got = 0; got < len;) {
    ssize_t k = read(fd, rsp + got, len - got);
    if (k <= 0) return -1;
    got += (size_t)k;
  }
  return (int)len;
}

static void expect_exception(int fd, const uint8_t *pdu, size_t n, uint8_t code, const char *what) {
  uint8_t rsp[300];
  int len = raw_request(fd, pdu, n, rsp, sizeof rsp);
  if (len != 2 || rsp[0] != (pdu[0] | 0x80) || rsp[1] != code)
    fail_msg("%s: response length %d, %02x %02x; expected exception %u", what, len,
             len > 0 ? rsp[0] : 0, len > 1 ? rsp[1] : 0, code);
}

static void test_malformed_requests(void **state) {
  static const uint8_t unknown_fc[] = {0x55, 0, 0, 0, 1};
  static const uint8_t too_many[] = {0x03, 0, 0, 0, 200};
  static const uint8_t no_such_input[] = {0x04, 0, 50, 0, 1};
  static const uint8_t not_a_setpoint[] = {0x06, 0, 5, 0, 1};
  static const uint8_t bad_coil[] = {0x05, 0, 0, 0x12, 0x34};
  static const uint8_t beyond_rating[] = {0x06, 0, 0, 0x23, 0x28}; /* 9000: 90 V > 60 V */
  static const uint8_t bad_count[] = {0x10, 0, 0, 0, 2, 3, 0, 1, 0};
  static const uint8_t mask_write[] = {0x16, 0, 0, 0xFF, 0xFF, 0, 0};
  static const uint8_t good_read[] = {0x04, 0, 0, 0, 2};
  sim_t s;
  bench_psu_t psu;
  uint8_t rsp[300];
  int fd;
  (void)state;
  sim_start(&s, PSU_FILE, NULL);
  fd = tcp_connect(s.port);
  expect_exception(fd, unknown_fc, sizeof unknown_fc, 1, "unknown function");
  expect_exception(fd, too_many, sizeof too_many, 3, "200 registers");
  expect_exception(fd, no_such_input, sizeof no_such_input, 2, "input 50");
  expect_exception(fd, not_a_setpoint, sizeof not_a_setpoint, 2, "write to holding 5");
  expect_exception(fd, bad_coil, sizeof bad_coil, 3, "coil value 0x1234");
  expect_exception(fd, beyond_rating, sizeof beyond_rating, 3, "90 V");
  expect_exception(fd, bad_count, sizeof bad_count, 3, "byte count 3 for 2 registers");
  expect_exception(fd, mask_write, sizeof mask_write, 1, "mask write");
  assert_int_equal(raw_request(fd, good_read, sizeof good_read, rsp, sizeof rsp), 6);
  /* half a request, then the connection closes: the supply goes on */
  assert_int_equal(write(fd, "\x00\x01\x00", 3), 3);
  close(fd);
  /* garbage on another connection */
  fd = tcp_connect(s.port);
  assert_int_equal(write(fd, "GET / HTTP/1.0\r\n\r\n", 18), 18);
  /* hugpsu answers what parses as requests (exceptions), then drops the
   * connection on the bytes that cannot be framed: its end of the stream */
  {
    double end = mono() + 30.0;
    ssize_t k = 1;
    while (k > 0) {
      struct pollfd p = {fd, POLLIN, 0};
      int left = (int)((end - mono()) * 1000);
      if (left <= 0 || poll(&p, 1, left) <= 0)
        fail_msg("hugpsu did not drop a connection that sent it garbage within 30 s");
      k = read(fd, rsp, sizeof rsp);
    }
  }
  close(fd);
  /* the supply still serves, and refuses what it must through the client too */
  open_sim(&psu, &s, PSU_FILE);
  psu.desc.voltage_max = 0; /* the client forgets the rating: the supply does not */
  assert_int_equal(bench_psu_set_voltage(&psu, 90.0), MBIO_PSU_EEXCEPTION);
  assert_non_null(strstr(bench_psu_last_error(&psu), "Illegal data value"));
  assert_int_equal(psu.count.exceptions, 1);
  assert_int_equal(psu.count.failures, 1);
  ok(&psu, bench_psu_set_voltage(&psu, 5.0));
  bench_psu_close(&psu);
  /* a unit identifier with no supply behind it */
  {
    bench_psu_desc_t d;
    char err[MBIO_PSU_ERROR_MAX];
    load(PSU_FILE, &d);
    d.port = s.port;
    d.slave_id = 9;
    assert_int_equal(bench_psu_desc_open(&psu, &d, err, sizeof err), MBIO_PSU_EEXCEPTION);
    assert_non_null(strstr(err, "slave 9"));
    print_message("  %s\n", err);
  }
  sim_stop(&s);
  {
    double t[8];
    assert_true(log_times(s.log, "refused", t, 8) >= 5);
  }
}

typedef struct {
  unsigned port;
  int failures;
} worker_t;

static void *reader(void *arg) {
  worker_t *w = arg;
  bench_psu_desc_t d;
  bench_psu_t psu;
  char err[MBIO_PSU_ERROR_MAX];
  if (bench_psu_desc_load(PSU_FILE, &d, err, sizeof err) != MBIO_PSU_OK) {
    w->failures = -1;
    return NULL;
  }
  d.port = w->port;
  if (bench_psu_desc_open(&psu, &d, err, sizeof err) != MBIO_PSU_OK) {
    w->failures = -1;
    return NULL;
  }
  for (int i = 0; i < 100; i++) {
    double v = 0, a = 0;
    if (bench_psu_read(&psu, &v, &a) != MBIO_PSU_OK || fabs(v - 24.0) > V_TOL) w->failures++;
  }
  bench_psu_close(&psu);
  return NULL;
}

static void test_several_clients(void **state) {
  sim_t s;
  bench_psu_t ctl, other;
  pthread_t th[4];
  worker_t w[4];
  int idle;
  (void)state;
  sim_start(&s, PSU_FILE, NULL);
  idle = tcp_connect(s.port); /* a client that says nothing holds nobody up */
  open_sim(&ctl, &s, PSU_FILE);
  open_sim(&other, &s, PSU_FILE);
  switch_on(&ctl, 24.0, 3.0);
  expect_read(&other, 24.0, 2.0); /* what one client set, the other sees */
  for (int i = 0; i < 4; i++) {
    w[i].port = s.port;
    w[i].failures = 0;
    assert_int_equal(pthread_create(&th[i], NULL, reader, &w[i]), 0);
  }
  for (int i = 0; i < 4; i++) {
    pthread_join(th[i], NULL);
    assert_int_equal(w[i].failures, 0);
  }
  bench_psu_close(&other);
  bench_psu_close(&ctl);
  close(idle);
  sim_stop(&s);
}

static void test_reconnect(void **state) {
  sim_t a, b;
  bench_psu_t psu;
  char port[16];
  const char *extra[] = {"--port", port, NULL};
  int rc;
  (void)state;
  sim_start(&a, PSU_FILE, NULL);
  open_sim(&psu, &a, PSU_FILE);
  ok(&psu, bench_psu_set_voltage(&psu, 10.0));
  sim_stop(&a); /* the supply restarts on the same port */
  snprintf(port, sizeof port, "%u", a.port);
  sim_start(&b, PSU_FILE, extra);
  rc = bench_psu_set_voltage(&psu, 10.0);
  assert_int_equal(rc, MBIO_PSU_ELINK);
  assert_non_null(strstr(bench_psu_last_error(&psu), "connection lost"));
  ok(&psu, bench_psu_set_voltage(&psu, 10.0)); /* the next call reconnects */
  assert_int_equal(psu.count.reconnects, 1);
  assert_int_equal(psu.count.link_errors, 1);
  bench_psu_close(&psu);
  sim_stop(&b);
}

/* ---- a supply that is not there ------------------------------------------------------- */
static unsigned free_port(int *listener, int do_listen) {
  struct sockaddr_in a;
  socklen_t l = sizeof a;
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  memset(&a, 0, sizeof a);
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  assert_int_equal(bind(fd, (struct sockaddr *)&a, sizeof a), 0);
  if (do_listen) assert_int_equal(listen(fd, 4), 0);
  assert_int_equal(getsockname(fd, (struct sockaddr *)&a, &l), 0);
  *listener = fd;
  return ntohs(a.sin_port);
}

static void test_no_supply(void **state) {
  bench_psu_desc_t d;
  bench_psu_t psu;
  char err[MBIO_PSU_ERROR_MAX], want[64];
  int fd;
  double t0, dt;
  (void)state;
  load(PSU_FILE, &d);
  /* nothing listens on the port: refused at once */
  d.port = free_port(&fd, 0);
  close(fd);
  t0 = mono();
  assert_int_equal(bench_psu_desc_open(&psu, &d, err, sizeof err), MBIO_PSU_ECONNECT);
  dt = mono() - t0;
  snprintf(want, sizeof want, "127.0.0.1:%u", d.port);
  assert_non_null(strstr(err, want));
  assert_non_null(strstr(err, "refused"));
  assert_true(dt < d.response_timeout);
  print_message("  %s (%.3f s)\n", err, dt);
  /* something accepts connections and never answers: the probe times out */
  d.port = free_port(&fd, 1);
  d.response_timeout = 0.3;
  t0 = mono();
  assert_int_equal(bench_psu_desc_open(&psu, &d, err, sizeof err), MBIO_PSU_ETIMEDOUT);
  dt = mono() - t0;
  close(fd);
  assert_non_null(strstr(err, "no response within 0.3 s"));
  assert_int_equal(psu.count.timeouts, 1);
  assert_int_equal(psu.count.failures, 1);
  assert_null(psu.ctx);
  if (!(dt >= 0.25 && dt < 0.3 + 0.5)) fail_msg("timed out after %.3f s, not 0.3 s", dt);
  print_message("  %s (%.3f s)\n", err, dt);
  /* and the calls on a closed supply */
  assert_int_equal(bench_psu_set_output(&psu, 1), MBIO_PSU_EINVAL);
}

static int setup(void **state) {
  const char *tmp = getenv("TMPDIR");
  (void)state;
  snprintf(g_dir, sizeof g_dir, "%s/hug-psu-XXXXXX", tmp != NULL && tmp[0] != '\0' ? tmp : "/tmp");
  return mkdtemp(g_dir) != NULL ? 0 : -1;
}

static int teardown(void **state) {
  char cmd[300];
  (void)state;
  for (size_t i = 0; i < sizeof g_live / sizeof g_live[0]; i++)
    if (g_live[i] > 0) { /* left by a failed test */
      kill(g_live[i], SIGKILL);
      waitpid(g_live[i], NULL, 0);
    }
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_dir);
  return system(cmd) == 0 ? 0 : -1;
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fixture_loads),    cmocka_unit_test(test_encode_decode),
      cmocka_unit_test(test_bad_descriptions), cmocka_unit_test(test_constant_voltage),
      cmocka_unit_test(test_constant_current), cmocka_unit_test(test_output_off),
      cmocka_unit_test(test_brownout),         cmocka_unit_test(test_mbpoll_reads_the_scaling),
      cmocka_unit_test(test_32bit_layout),     cmocka_unit_test(test_malformed_requests),
      cmocka_unit_test(test_several_clients),  cmocka_unit_test(test_reconnect),
      cmocka_unit_test(test_no_supply),        cmocka_unit_test(test_rtu_over_pty),
      cmocka_unit_test(test_rtu_no_supply),
  };
  signal(SIGPIPE, SIG_IGN);
  return cmocka_run_group_tests(tests, setup, teardown);
}
