/* test_modbus: the bench as a Modbus RTU server (--modbus-rtu) on a
 * pseudo-terminal, beside its TCP server. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <errno.h>
#include <fcntl.h>
#include <modbus/modbus.h>
#include <poll.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <unistd.h>

#include "modbus_test.h"

/* ---- Modbus RTU over pseudo-terminals ---------------------------------------------------- */
/* Two ptys joined by a copying thread (a null-modem cable: libmodbus opens a
 * device by its path, the bench one slave, the client the other).  The test
 * keeps both slaves open too, in raw mode, so the line stays up. */
typedef struct {
  int master[2], slave[2], stop[2];
  char path[2][64];
  pthread_t th;
} cable_t;

static void *cable_copy(void *arg) {
  cable_t *c = arg;
  for (;;) {
    struct pollfd p[3] = {
        {c->master[0], POLLIN, 0}, {c->master[1], POLLIN, 0}, {c->stop[0], POLLIN, 0}};
    uint8_t buf[512];
    if (poll(p, 3, -1) < 0) continue;
    if (p[2].revents) return NULL;
    for (int i = 0; i < 2; i++) {
      ssize_t k = p[i].revents & POLLIN ? read(c->master[i], buf, sizeof buf) : 0;
      if (k > 0 && write(c->master[1 - i], buf, (size_t)k) != k) return NULL;
    }
  }
}

static void cable_open(cable_t *c) {
  for (int i = 0; i < 2; i++) {
    struct termios t;
    c->master[i] = posix_openpt(O_RDWR | O_NOCTTY);
    assert_true(c->master[i] >= 0);
    assert_true(grantpt(c->master[i]) == 0 && unlockpt(c->master[i]) == 0);
    assert_non_null(ptsname(c->master[i]));
    snprintf(c->path[i], sizeof c->path[i], "%s", ptsname(c->master[i]));
    c->slave[i] = open(c->path[i], O_RDWR | O_NOCTTY);
    assert_true(c->slave[i] >= 0);
    assert_int_equal(tcgetattr(c->slave[i], &t), 0);
    cfmakeraw(&t);
    assert_int_equal(tcsetattr(c->slave[i], TCSANOW, &t), 0);
  }
  assert_int_equal(pipe(c->stop), 0);
  assert_int_equal(pthread_create(&c->th, NULL, cable_copy, c), 0);
}

static void cable_close(cable_t *c) {
  assert_int_equal(write(c->stop[1], "x", 1), 1);
  pthread_join(c->th, NULL);
  for (int i = 0; i < 2; i++) {
    close(c->stop[i]);
    close(c->slave[i]);
    close(c->master[i]);
  }
}

/* The map over RTU (19200 8E1, slave 1) beside TCP: reads, a write seen on
 * both, an exception; a request for slave 2 gets no answer and slave 1 is
 * served right after it; a broadcast write is applied and not answered. */
void test_rtu(void **state) {
  (void)state;
  cable_t cab;
  char spec[96];
  cable_open(&cab);
  snprintf(spec, sizeof spec, "%s:19200:E:1", cab.path[0]);
  start_bench_rtu(30, spec);
  modbus_t *c = modbus_new_rtu(cab.path[1], 19200, 'E', 8, 1);
  assert_non_null(c);
  assert_int_equal(modbus_set_slave(c, 1), 0);
  assert_int_equal(modbus_connect(c), 0);
  modbus_set_response_timeout(c, 1, 0);
  uint16_t r[40];
  uint8_t b[20];
  wait_sim_time(c, 0.5, "the loop over RTU");
  /* input registers: map version, simulated time */
  assert_int_equal(modbus_read_input_registers(c, 0, 36, r), 36);
  assert_int_equal(r[0], MAP_VERSION);
  double t = ((uint32_t)r[1] << 16 | r[2]) * 0.001;
  assert_true(t > 0.5 && t < 10);
  /* the leak coil: the alarm goes up, over RTU and over TCP */
  assert_int_equal(modbus_write_bit(c, 10, 1), 1);
  wait_input_bit(c, 0, 1, "the leak coil over RTU");
  modbus_t *tcp = client();
  assert_int_equal(modbus_read_input_bits(tcp, 0, 1, b), 1);
  assert_int_equal(b[0], 1);
  /* an address the map does not have: exception 2 */
  errno = 0;
  assert_int_equal(modbus_read_input_registers(c, 60, 1, r), -1);
  assert_int_equal(errno, EMBXILADD);
  /* slave 2: no answer; slave 1 right after it: served */
  modbus_set_response_timeout(c, 0, 300000);
  assert_int_equal(modbus_set_slave(c, 2), 0);
  errno = 0;
  assert_int_equal(modbus_read_input_registers(c, 0, 1, r), -1);
  assert_int_equal(errno, ETIMEDOUT);
  assert_int_equal(modbus_set_slave(c, 1), 0);
  assert_int_equal(modbus_read_input_registers(c, 0, 1, r), 1);
  assert_int_equal(r[0], MAP_VERSION);
  /* a broadcast: coil 15 (IMU frame loss) on, applied, not answered */
  uint8_t bc[] = {0x00, MODBUS_FC_WRITE_SINGLE_COIL, 0x00, 15, 0xFF, 0x00};
  assert_true(modbus_send_raw_request(c, bc, sizeof bc) > 0);
  uint8_t rsp[MODBUS_RTU_MAX_ADU_LENGTH];
  errno = 0;
  assert_int_equal(modbus_receive_confirmation(c, rsp), -1);
  assert_int_equal(errno, ETIMEDOUT);
  assert_int_equal(modbus_read_bits(tcp, 15, 1, b), 1);
  assert_int_equal(b[0], 1);
  /* Debian's mbpoll on the pty: the map version */
  modbus_close(c); /* one client on the device at a time */
  modbus_free(c);
  if (have_mbpoll()) {
    char args[128], out[4096] = "";
    snprintf(args, sizeof args, "-m rtu -b 19200 -P even -a 1 -t 3 -r 1 -c 1 -1 %s", cab.path[1]);
    assert_int_equal(mbpoll(args, out, sizeof out), 0);
    char want[32];
    snprintf(want, sizeof want, "[1]: \t%d\n", MAP_VERSION);
    assert_non_null(strstr(out, want));
  }
  /* STOP over TCP; the RTU writes are in the record */
  assert_int_equal(modbus_write_bit(tcp, 1, 1), 1);
  modbus_close(tcp);
  modbus_free(tcp);
  assert_int_equal(wait_bench(), 0);
  cable_close(&cab);
  const char *ev = slurp("events.csv");
  assert_non_null(strstr(ev, "operator:leak"));
  assert_non_null(strstr(ev, ",operator,15,1,"));
  cleanup();
}
