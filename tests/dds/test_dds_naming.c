/* The naming options of run, test and suite (cli_dds_option, through
 * getopt_long with CLI_DDS_LONGOPTS as the commands parse them):
 * --ros2-names alone the ROS 2 naming; with --native-names, in either
 * order, both; --native-names alone the native naming, as without. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <getopt.h>

#include "run_options.h"

static ddspub_naming_t parse(int argc, char **argv) {
  static const struct option longopts[] = {CLI_DDS_LONGOPTS, {0, 0, 0, 0}};
  bench_session_opts_t o;
  bench_session_opts_default(&o);
  optind = 0; /* getopt again from the start (glibc) */
  int c;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1)
    assert_int_equal(cli_dds_option(&o, c, optarg), 1);
  return o.dds_opts.naming;
}

static void test_namings(void **state) {
  (void)state;
  char p[] = "test", r[] = "--ros2-names", n[] = "--native-names", d[] = "--dds-domain", dv[] = "7";
  char *none[] = {p, NULL};
  char *ros2[] = {p, r, NULL};
  char *native[] = {p, n, NULL};
  char *both[] = {p, r, d, dv, n, NULL};
  char *both2[] = {p, n, r, NULL};
  assert_int_equal(parse(1, none), DDSPUB_NAMES_NATIVE);
  assert_int_equal(parse(2, ros2), DDSPUB_NAMES_ROS2);
  assert_int_equal(parse(2, native), DDSPUB_NAMES_NATIVE);
  assert_int_equal(parse(5, both), DDSPUB_NAMES_BOTH);
  assert_int_equal(parse(3, both2), DDSPUB_NAMES_BOTH);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_namings)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
