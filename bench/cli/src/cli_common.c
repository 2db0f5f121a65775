/* What the hugbench subcommands share: option values and the vehicle. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"

int cli_check_range(const char *cmd, const char *opt, double x, double lo, double hi, int lo_open,
                    const char *unit) {
  if ((lo_open ? x > lo : x >= lo) && x <= hi) return 0;
  fprintf(stderr, "%s: %s %g %s is not in %c%g, %g] %s\n", cmd, opt, x, unit, lo_open ? '(' : '[',
          lo, hi, unit);
  return -1;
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

int cli_check_duration(const char *cmd, const char *step_opt, double duration, double step) {
  if (!(duration > 0.0 && duration <= CLI_MAX_DURATION)) {
    fprintf(stderr, "hugbench %s: --duration: %g s is not in (0, %g] s (7 days)\n", cmd, duration,
            CLI_MAX_DURATION);
    return BENCH_EXIT_USAGE;
  }
  if (!(step >= CLI_MIN_STEP)) {
    fprintf(stderr, "hugbench %s: %s: %g s is shorter than %g s\n", cmd, step_opt, step,
            CLI_MIN_STEP);
    return BENCH_EXIT_USAGE;
  }
  return 0;
}

int cli_load_vehicle(const char *path, double density, double seabed, cli_vehicle_t *v) {
  char err[768];
  int rc = bench_vehicle_load(path, &v->params, &v->info, err, sizeof err);
  if (rc != BENCH_VEHICLE_OK) {
    fprintf(stderr, "hugbench: %s\n", err);
    return BENCH_EXIT_INPUT;
  }
  plant_env_default(&v->env, density > 0.0 ? density : v->params.trim_density);
  v->env.seabed = seabed;
  rc = plant_init(&v->model, &v->params, &v->env, 0);
  if (rc != PLANT_OK) {
    fprintf(stderr, "hugbench: %s: %s\n", path, plant_strerror(rc));
    return BENCH_EXIT_INPUT;
  }
  return BENCH_EXIT_OK;
}
