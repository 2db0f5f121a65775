/* hugbench: hardware-in-the-loop bench for the hybrid underwater glider. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static void usage(FILE *f) {
  fprintf(
      f,
      "usage: hugbench COMMAND [OPTIONS]\n"
      "\n"
      "Commands:\n"
      "  glide   steady-glide analysis of a vehicle: table, sweeps, calibration\n"
      "  sim     open-loop 6-DOF simulation with scripted actuator commands (CSV out)\n"
      "  run     the HIL bench in closed loop with a controller over CAN\n"
      "  report  run directories -> JUnit XML and one self-contained HTML report\n"
      "  compare two run directories: metric deltas against tolerances, a verdict\n"
      "  test    run scenario files: checks, verdicts, run directories and the report\n"
      "  suite   run every scenario of a folder, -j N in parallel, with progress\n"
      "  campaign  sweeps and Monte Carlo campaigns of runs, locally or on Slurm\n"
      "  monitor the live state of a run, from DDS (terminal view or CSV)\n"
      "  modbus-map  the Modbus register map that --modbus serves\n"
      "  dbc     the CAN protocol as a DBC file; its bus load\n"
      "\n"
      "'hugbench COMMAND --help' describes each command.\n" CLI_EXIT_CODES_HELP
      "run, test and suite also: 5 the CAN interface is missing or unusable; 6 the\n"
      "             power supply cannot be reached; 7 the controller failed the run\n"
      "             (in lockstep it stopped answering, its process ended by itself, or a\n"
      "             second sender was on the bus); campaign --slurm: 9 Slurm is not reachable.\n");
}

int main(int argc, char **argv) {
  /* a file that reaches the size limit (RLIMIT_FSIZE) is a full disk to the
   * writer: the write fails (EFBIG), is counted and the run goes on, rather
   * than SIGXFSZ ending the bench and with it the record */
  signal(SIGXFSZ, SIG_IGN);
  if (argc < 2) {
    usage(stderr);
    return BENCH_EXIT_USAGE;
  }
  const char *cmd = argv[1];
  if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
    usage(stdout);
    return BENCH_EXIT_OK;
  }
  if (!strcmp(cmd, "--version")) {
    printf("hugbench 0.1.0\n");
    return BENCH_EXIT_OK;
  }
  /* getopt names the program as argv[0] in its messages: 'hugbench test:' */
  static char prog[48];
  snprintf(prog, sizeof prog, "hugbench %s", cmd);
  argv[1] = prog;
  if (!strcmp(cmd, "glide")) return cmd_glide(argc - 1, argv + 1);
  if (!strcmp(cmd, "sim")) return cmd_sim(argc - 1, argv + 1);
  if (!strcmp(cmd, "dbc")) return cmd_dbc(argc - 1, argv + 1);
  if (!strcmp(cmd, "run")) return cmd_run(argc - 1, argv + 1);
  if (!strcmp(cmd, "report")) return cmd_report(argc - 1, argv + 1);
  if (!strcmp(cmd, "compare")) return cmd_compare(argc - 1, argv + 1);
  if (!strcmp(cmd, "test")) return cmd_test(argc - 1, argv + 1);
  if (!strcmp(cmd, "suite")) return cmd_suite(argc - 1, argv + 1);
  if (!strcmp(cmd, "campaign")) return cmd_campaign(argc - 1, argv + 1);
  if (!strcmp(cmd, "monitor")) return cmd_monitor(argc - 1, argv + 1);
  if (!strcmp(cmd, "modbus-map")) return cmd_modbus_map(argc - 1, argv + 1);
  fprintf(stderr, "hugbench: unknown command '%s'\n", cmd);
  usage(stderr);
  return BENCH_EXIT_USAGE;
}
