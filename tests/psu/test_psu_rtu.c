/* test_psu: the bench supply over Modbus RTU, against hugpsu on
 * pseudo-terminals joined by a null-modem relay, and a serial line with
 * nothing on it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <unistd.h>

#include "hug/bench_psu.h"
#include "psu_test.h"

/* ---- Modbus RTU over pseudo-terminals ---------------------------------------------------- */
/* One pty: the master (kept by the test) and the slave's path.  The test
 * also keeps the slave open, in raw mode, so that the line stays up (no
 * EIO on the master) whoever else opens and closes it. */
typedef struct {
  int master, slave;
  char path[64];
} pty_t;

static void pty_open(pty_t *p) {
  struct termios t;
  const char *name;
  p->master = posix_openpt(O_RDWR | O_NOCTTY);
  assert_true(p->master >= 0);
  assert_int_equal(grantpt(p->master), 0);
  assert_int_equal(unlockpt(p->master), 0);
  name = ptsname(p->master);
  assert_non_null(name);
  snprintf(p->path, sizeof p->path, "%s", name);
  p->slave = open(p->path, O_RDWR | O_NOCTTY);
  assert_true(p->slave >= 0);
  assert_int_equal(tcgetattr(p->slave, &t), 0);
  t.c_iflag &= ~(tcflag_t)(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL | IXON);
  t.c_oflag &= ~(tcflag_t)OPOST;
  t.c_lflag &= ~(tcflag_t)(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
  assert_int_equal(tcsetattr(p->slave, TCSANOW, &t), 0);
}

static void pty_close(pty_t *p) {
  close(p->slave);
  close(p->master);
}

/* The fixture's supply, on a serial line: 8 data bits, 1 stop bit. */
static void rtu_desc(bench_psu_desc_t *d, const char *device, unsigned baud, char parity) {
  load(PSU_FILE, d);
  d->transport = MBIO_PSU_RTU;
  snprintf(d->device, sizeof d->device, "%s", device);
  d->baud = baud;
  d->parity = parity;
  d->data_bits = 8;
  d->stop_bits = 1;
}

/* The null-modem cable: copies bytes between two masters (what socat's
 * "pty,raw pty,raw" does) until stop[0] is readable. */
typedef struct {
  int a, b, stop;
} relay_t;

static void *relay(void *arg) {
  relay_t *r = arg;
  for (;;) {
    struct pollfd p[3] = {{r->a, POLLIN, 0}, {r->b, POLLIN, 0}, {r->stop, POLLIN, 0}};
    uint8_t buf[512];
    if (poll(p, 3, -1) < 0) continue;
    if (p[2].revents) break;
    for (int i = 0; i < 2; i++) {
      ssize_t k;
      if (!(p[i].revents & POLLIN)) continue;
      k = read(p[i].fd, buf, sizeof buf);
      if (k > 0 && write(i == 0 ? r->b : r->a, buf, (size_t)k) != k) break;
    }
  }
  return NULL;
}

void test_rtu_over_pty(void **state) {
  pty_t sup, cli;
  relay_t r;
  pthread_t th;
  int stop[2];
  sim_t s;
  bench_psu_desc_t d;
  bench_psu_t psu;
  char err[MBIO_PSU_ERROR_MAX];
  const char *extra[] = {"--rtu", NULL, "--load-ohms", "6", NULL};
  (void)state;
  pty_open(&sup);
  pty_open(&cli);
  assert_int_equal(pipe(stop), 0);
  r.a = sup.master;
  r.b = cli.master;
  r.stop = stop[0];
  assert_int_equal(pthread_create(&th, NULL, relay, &r), 0);
  extra[1] = sup.path;
  sim_start(&s, PSU_FILE, extra);
  assert_non_null(strstr(s.line, "Modbus RTU 19200 8E1, slave 1"));
  rtu_desc(&d, cli.path, 19200, 'E');
  if (bench_psu_desc_open(&psu, &d, err, sizeof err) != MBIO_PSU_OK) fail_msg("RTU open: %s", err);
  switch_on(&psu, 24.0, 2.0);
  expect_read(&psu, 12.0, 2.0); /* 6 ohm: constant current */
  /* noise on the line (a truncated frame, a bad CRC): ignored, the next
   * request is served.  Each is followed by 50 ms of silence: on a serial
   * line silence ends a frame (hugpsu: 3.5 characters, at least 5 ms), so
   * these pauses are what makes them two frames, not a wait for anything
   * (longer ones on a loaded machine change nothing) */
  assert_int_equal(write(sup.master, "\x01\x03\x00", 3), 3);
  sleep_s(0.05);
  assert_int_equal(write(sup.master, "\x01\x03\x00\x00\x00\x02\x00\x00", 8), 8);
  sleep_s(0.05);
  ok(&psu, bench_psu_set_output(&psu, 0));
  expect_read(&psu, 0.0, 0.0);
  /* another slave address on the line: nobody answers */
  {
    bench_psu_t none;
    double t0 = mono();
    bench_psu_close(&psu); /* one open per serial device */
    d.slave_id = 2;
    d.response_timeout = 0.2;
    assert_int_equal(bench_psu_desc_open(&none, &d, err, sizeof err), MBIO_PSU_ETIMEDOUT);
    assert_true(mono() - t0 < 1.0);
    assert_non_null(strstr(err, "no response within 0.2 s"));
    print_message("  %s\n", err);
  }
  if (access(HUG_MBPOLL, X_OK) == 0) {
    char args[256];
    double v[4];
    snprintf(args, sizeof args, "-m rtu -b 19200 -P even -a 1 -0 -t 4 -r 0 -c 2 -1 %s", cli.path);
    assert_int_equal(mbpoll(args, v, 4), 2);
    assert_true(v[0] == 2400 && v[1] == 2000);
  }
  sim_stop(&s);
  assert_int_equal(write(stop[1], "x", 1), 1);
  pthread_join(th, NULL);
  close(stop[0]);
  close(stop[1]);
  pty_close(&sup);
  pty_close(&cli);
}

void test_rtu_no_supply(void **state) {
  pty_t p;
  bench_psu_desc_t d;
  bench_psu_t psu;
  char err[MBIO_PSU_ERROR_MAX];
  double t0, dt;
  (void)state;
  pty_open(&p); /* a line with nothing on the other end */
  rtu_desc(&d, p.path, 9600, 'N');
  t0 = mono();
  assert_int_equal(bench_psu_desc_open(&psu, &d, err, sizeof err), MBIO_PSU_ETIMEDOUT);
  dt = mono() - t0;
  assert_non_null(strstr(err, p.path));
  assert_true(dt < d.response_timeout + 0.5);
  print_message("  %s (%.3f s)\n", err, dt);
  /* a device that does not exist */
  snprintf(d.device, sizeof d.device, "%s/no-such-tty", g_dir);
  assert_int_equal(bench_psu_desc_open(&psu, &d, err, sizeof err), MBIO_PSU_ECONNECT);
  assert_non_null(strstr(err, "no-such-tty"));
  pty_close(&p);
}
