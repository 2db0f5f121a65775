/* What the hugbench subcommands share: option values and the vehicle. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <stdlib.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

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

FILE *cli_out_open(const char *who, cli_out_t *out, const char *path, int dash_ok) {
  char err[RPT_FILE_PATH_MAX + 128];
  struct stat st;
  out->is_stdout = dash_ok && strcmp(path, "-") == 0;
  out->direct = NULL;
  out->o.f = NULL;
  if (out->is_stdout) return stdout;
  if (stat(path, &st) == 0 && (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode))) {
    /* a device or a pipe the user named (/dev/null, /dev/stdout): written
     * as it is; a FIFO nobody reads is an error at once, not a hang */
    int fd = open(path, O_WRONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0 || fcntl(fd, F_SETFL, 0) != 0 || (out->direct = fdopen(fd, "w")) == NULL) {
      int e = errno;
      if (fd >= 0) close(fd);
      fprintf(stderr, "%s: %s: cannot write: %s\n", who, path,
              e == ENXIO ? "a FIFO that nobody reads" : strerror(e));
      return NULL;
    }
    return out->direct;
  }
  if (rpt_out_open(&out->o, path, err, sizeof err) != 0) {
    fprintf(stderr, "%s: %s\n", who, err);
    return NULL;
  }
  return out->o.f;
}

int cli_out_close(const char *who, cli_out_t *out, int ok) {
  char err[RPT_FILE_PATH_MAX + 128];
  if (out->is_stdout || out->direct) {
    FILE *f = out->direct ? out->direct : stdout;
    if (fflush(f) != 0 || ferror(f)) ok = 0;
    if (out->direct && fclose(out->direct) != 0) ok = 0;
    out->direct = NULL;
    if (!ok)
      fprintf(stderr, "%s: %s: write error\n", who, out->is_stdout ? "standard output" : "output");
    return ok ? 0 : BENCH_EXIT_OUTPUT;
  }
  if (out->o.f == NULL) return BENCH_EXIT_OUTPUT;
  if (!ok) {
    fprintf(stderr, "%s: %s: cannot write\n", who, out->o.path);
    rpt_out_abort(&out->o);
    return BENCH_EXIT_OUTPUT;
  }
  if (rpt_out_commit(&out->o, err, sizeof err) != 0) {
    fprintf(stderr, "%s: %s\n", who, err);
    return BENCH_EXIT_OUTPUT;
  }
  return 0;
}

void cli_out_abort(cli_out_t *out) {
  if (out->direct) fclose(out->direct);
  out->direct = NULL;
  if (!out->is_stdout) rpt_out_abort(&out->o);
}
