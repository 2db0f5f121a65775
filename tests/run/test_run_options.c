/* What bench/cli makes of a run (bench/cli/src/run_options.h): the options
 * run, test and suite share, parsed into option sets that own their
 * strings (two sets at once keep their own Modbus addresses and devices);
 * the exit code of each outcome (the numbers bench_exit.h documents); the
 * program's stop token (the first signal stands). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <signal.h>
#include <stdatomic.h>
#include <string.h>

#include "run_options.h"

static void test_two_option_sets(void **state) {
  (void)state;
  static bench_session_opts_t a, b;
  bench_session_opts_default(&a);
  bench_session_opts_default(&b);
  assert_int_equal(cli_dds_option(&a, 0x1007, "10.0.0.1:502"), 1);
  assert_int_equal(cli_dds_option(&b, 0x1007, "127.0.0.2:1503"), 1);
  assert_int_equal(cli_dds_option(&a, 0x1008, "/dev/ttyS1:9600:N:3"), 1);
  assert_int_equal(cli_dds_option(&b, 0x1008, "/dev/ttyUSB0"), 1);
  assert_string_equal(a.mb_host, "10.0.0.1");
  assert_int_equal(a.mb_port, 502);
  assert_string_equal(b.mb_host, "127.0.0.2");
  assert_int_equal(b.mb_port, 1503);
  assert_string_equal(a.mb_rtu, "/dev/ttyS1");
  assert_int_equal(a.mb_rtu_baud, 9600);
  assert_int_equal(a.mb_rtu_parity, 'N');
  assert_int_equal(a.mb_rtu_slave, 3);
  assert_string_equal(b.mb_rtu, "/dev/ttyUSB0");
  assert_int_equal(b.mb_rtu_baud, 19200);
  /* a bad value leaves the set as it was */
  assert_int_equal(cli_dds_option(&a, 0x1007, "nowhere"), -1);
  assert_int_equal(cli_dds_option(&a, 0x1008, "/dev/ttyS2:9600:X"), -1);
  assert_string_equal(a.mb_host, "10.0.0.1");
  assert_string_equal(a.mb_rtu, "/dev/ttyS1");
  /* an address longer than the set keeps is refused, not cut */
  char host[sizeof a.mb_host + 8];
  memset(host, 'h', sizeof host);
  memcpy(host + sizeof host - 6, ":1502", 6);
  assert_int_equal(cli_dds_option(&a, 0x1007, host), -1);
  assert_string_equal(a.mb_host, "10.0.0.1");
  /* the codes of the other tables are not the DDS parser's */
  assert_int_equal(cli_dds_option(&a, 0x1100, "5"), 0);
  assert_int_equal(cli_rt_limits_option(&a, 0x1101, "0.25"), 1);
  assert_true(a.rt_limits.max_latency == 0.25);
  assert_int_equal(cli_can_option(&a, 0x1201, "250"), 1);
  assert_int_equal(a.restart_ms, 250);
}

/* Each outcome's exit code: the numbers of bench_exit.h, which the README
 * and the help texts document and the tests of the program check. */
static void test_exit_codes(void **state) {
  (void)state;
  assert_int_equal(cli_exit_code(SES_OK, 0), 0);
  assert_int_equal(cli_exit_code(SES_EFAIL, 0), 1);
  assert_int_equal(cli_exit_code(SES_ENOTDONE, 0), 1);
  assert_int_equal(cli_exit_code(SES_ENOMEM, 0), 1);
  assert_int_equal(cli_exit_code(SES_EOPTS, 0), 2);
  assert_int_equal(cli_exit_code(SES_EINPUT, 0), 3);
  assert_int_equal(cli_exit_code(SES_EOUTPUT, 0), 4);
  assert_int_equal(cli_exit_code(SES_ERECORD, 0), 4);
  assert_int_equal(cli_exit_code(SES_ECAN, 0), 5);
  assert_int_equal(cli_exit_code(SES_EINSTRUMENT, 0), 6);
  assert_int_equal(cli_exit_code(SES_ECONTROLLER, 0), 7);
  assert_int_equal(cli_exit_code(SES_ENOTRT, 0), 8);
  assert_int_equal(cli_exit_code(SES_EINTR, SIGINT), 130);
  assert_int_equal(cli_exit_code(SES_EINTR, SIGTERM), 143);
}

/* The stop token: zero until a signal asks; the first signal stands. */
static void test_stop_token(void **state) {
  (void)state;
  const _Atomic int *t = cli_stop_token();
  assert_non_null(t);
  assert_int_equal(atomic_load(t), 0);
  cli_request_stop(SIGTERM);
  assert_int_equal(atomic_load(t), SIGTERM);
  cli_request_stop(SIGINT);
  assert_int_equal(atomic_load(t), SIGTERM);
  assert_ptr_equal(cli_stop_token(), t);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_two_option_sets),
                                     cmocka_unit_test(test_exit_codes),
                                     cmocka_unit_test(test_stop_token)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
