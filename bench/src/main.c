/* hugbench: hardware-in-the-loop bench for the hybrid underwater glider. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: hugbench COMMAND [OPTIONS]\n"
          "\n"
          "Commands:\n"
          "  glide   steady-glide analysis of a vehicle: table, sweeps, calibration\n"
          "  sim     open-loop 6-DOF simulation with scripted actuator commands (CSV out)\n"
          "  run     the HIL bench in closed loop with a controller over CAN\n"
          "  report  run directories -> JUnit XML and one self-contained HTML report\n"
          "  test    run scenario files: checks, verdicts, run directories and the report\n"
          "  suite   run every scenario of a folder, -j N in parallel, with progress\n"
          "  monitor the live state of a run, from DDS (terminal view or CSV)\n"
          "  modbus-map  the Modbus register map that --modbus serves\n"
          "  dbc     the CAN protocol as a DBC file; its bus load\n"
          "\n"
          "'hugbench COMMAND --help' describes each command.\n" CLI_EXIT_CODES_HELP);
}

int cli_parse_double(const char *opt, const char *s, double *out) {
  char *end = NULL;
  errno = 0;
  double v = strtod(s, &end);
  if (errno != 0 || end == s || *end != '\0' || !isfinite(v)) {
    fprintf(stderr, "hugbench: %s: not a number: '%s'\n", opt, s);
    return -1;
  }
  *out = v;
  return 0;
}

int cli_load_vehicle(const char *path, double density, double seabed, cli_vehicle_t *v) {
  char err[768];
  int rc = bench_vehicle_load(path, &v->params, &v->info, err, sizeof err);
  if (rc != BENCH_VEHICLE_OK) {
    fprintf(stderr, "hugbench: %s\n", err);
    return CLI_EXIT_INPUT;
  }
  plant_env_default(&v->env, density > 0.0 ? density : v->params.trim_density);
  v->env.seabed = seabed;
  rc = plant_init(&v->model, &v->params, &v->env, 0);
  if (rc != PLANT_OK) {
    fprintf(stderr, "hugbench: %s: %s\n", path, plant_strerror(rc));
    return CLI_EXIT_INPUT;
  }
  return CLI_EXIT_OK;
}

int main(int argc, char **argv) {
  /* a file that reaches the size limit (RLIMIT_FSIZE) is a full disk to the
   * writer: the write fails (EFBIG), is counted and the run goes on, rather
   * than SIGXFSZ ending the bench and with it the record */
  signal(SIGXFSZ, SIG_IGN);
  if (argc < 2) {
    usage(stderr);
    return CLI_EXIT_USAGE;
  }
  const char *cmd = argv[1];
  if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
    usage(stdout);
    return CLI_EXIT_OK;
  }
  if (!strcmp(cmd, "--version")) {
    printf("hugbench 0.1.0\n");
    return CLI_EXIT_OK;
  }
  if (!strcmp(cmd, "glide")) return cmd_glide(argc - 1, argv + 1);
  if (!strcmp(cmd, "sim")) return cmd_sim(argc - 1, argv + 1);
  if (!strcmp(cmd, "dbc")) return cmd_dbc(argc - 1, argv + 1);
  if (!strcmp(cmd, "run")) return cmd_run(argc - 1, argv + 1);
  if (!strcmp(cmd, "report")) return cmd_report(argc - 1, argv + 1);
  if (!strcmp(cmd, "test")) return cmd_test(argc - 1, argv + 1);
  if (!strcmp(cmd, "suite")) return cmd_suite(argc - 1, argv + 1);
  if (!strcmp(cmd, "monitor")) return cmd_monitor(argc - 1, argv + 1);
  if (!strcmp(cmd, "modbus-map")) return cmd_modbus_map(argc - 1, argv + 1);
  fprintf(stderr, "hugbench: unknown command '%s'\n", cmd);
  usage(stderr);
  return CLI_EXIT_USAGE;
}
