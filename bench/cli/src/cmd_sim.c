/* hugbench sim: open-loop 6-DOF simulation with scripted actuator
 * commands. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "hug/bench_input.h"

/* the largest script read: MAX_SCRIPT lines of at most 512 bytes, and room for comments */
#define SCRIPT_MAX_BYTES (8LL << 20)

#define MAX_SCRIPT 4096

typedef struct {
  double t;
  plant_cmd_t cmd;
} script_row_t;

static void sim_help(void) {
  printf("usage: hugbench sim --script FILE [OPTIONS]\n"
         "\n"
         "Open-loop simulation: the actuator commands of the script are applied at their\n"
         "times (held until the next row), the 6-DOF model runs with RK4 at --dt, and the\n"
         "state is written as CSV at --rate.\n"
         "\n"
         "  --vehicle FILE   vehicle file (default " CLI_DEFAULT_VEHICLE ")\n"
         "  --script FILE    CSV: t_s,ballast_cc,shifter_mm,rudder_deg,rpm  ('#' comments)\n"
         "  --out FILE       CSV output ('-' = standard output, the default)\n"
         "  --duration S     simulated time, at most 604800 (7 days; default: 60 s after the\n"
         "                   last script row)\n"
         "  --dt S           integration step, 1e-6 to 0.1 (default 0.001)\n"
         "  --rate HZ        output rate (default 10)\n"
         "  --depth M        initial depth of the body origin, 0 to 11000 (default 0.5)\n"
         "  --density RHO    water density, kg/m^3 (default: the vehicle's trim density)\n"
         "  --seabed M       seabed depth (default: none)\n"
         "  --current N,E    uniform current, m/s north and east (default none); the vehicle\n"
         "                   starts at rest in the water, drifting with it\n"
         "  --over-ground    start at rest over the ground instead (the current then hits\n"
         "                   the vehicle at once)\n"
         "  --summary        print a summary on stderr: max depth, the steady dive and climb\n"
         "                   (median path angles below 10 m, faster than 0.2 m/s, over a\n"
         "                   minute at least), distance\n"
         "  --help           this text\n"
         "\n"
         "Output columns: t_s, north_m, east_m, depth_m, altitude_m, roll_deg, pitch_deg,\n"
         "yaw_deg, u_m_s, v_m_s, w_m_s, p_deg_s, q_deg_s, r_deg_s, speed_m_s, alpha_deg,\n"
         "path_angle_deg, horizontal_m_s, vertical_m_s, ballast_cc, shifter_mm,\n"
         "rudder_deg, rpm, energy_J.  u, v, w, p, q, r, speed and alpha are relative to the\n"
         "water; path_angle_deg, horizontal_m_s and vertical_m_s are over the ground (in a\n"
         "current they differ from the glide through the water); yaw_deg in [0, 360).\n"
         "\n" CLI_EXIT_CODES_HELP);
}

/* Reads the script; returns the number of rows or -1 (error printed). */
static int read_script(const char *path, script_row_t *rows, int max) {
  char why[128];
  FILE *f = bench_input_fopen(path, SCRIPT_MAX_BYTES, NULL, why, sizeof why);
  if (!f) {
    fprintf(stderr, "hugbench sim: %s: %s\n", path, why);
    return -1;
  }
  char line[512];
  int n = 0, lineno = 0, header = 0;
  while (fgets(line, sizeof line, f)) {
    lineno++;
    size_t len = strlen(line);
    if (len == sizeof line - 1 && line[len - 1] != '\n') {
      fprintf(stderr, "hugbench sim: %s:%d: line too long\n", path, lineno);
      fclose(f);
      return -1;
    }
    char *p = line;
    while (*p == ' ' || *p == '\t')
      p++;
    if (*p == '#' || *p == '\n' || *p == '\r' || *p == '\0') continue;
    if (!header) {
      header = 1;
      if (strncmp(p, "t_s,ballast_cc,shifter_mm,rudder_deg,rpm", 40) != 0) {
        fprintf(stderr,
                "hugbench sim: %s:%d: expected the header "
                "'t_s,ballast_cc,shifter_mm,rudder_deg,rpm'\n",
                path, lineno);
        fclose(f);
        return -1;
      }
      continue;
    }
    double v[5];
    char *s = p, *end;
    for (int i = 0; i < 5; i++) {
      v[i] = strtod(s, &end);
      if (end == s || !isfinite(v[i]) || (i < 4 && *end != ',') ||
          (i == 4 && *end != '\n' && *end != '\r' && *end != '\0')) {
        fprintf(stderr, "hugbench sim: %s:%d: column %d: expected 5 numbers\n", path, lineno,
                i + 1);
        fclose(f);
        return -1;
      }
      s = end + 1;
    }
    if (n == max) {
      fprintf(stderr, "hugbench sim: %s:%d: more than %d rows\n", path, lineno, max);
      fclose(f);
      return -1;
    }
    if (v[0] < 0.0 || (n > 0 && v[0] < rows[n - 1].t)) {
      fprintf(stderr, "hugbench sim: %s:%d: times must be >= 0 and not decreasing\n", path, lineno);
      fclose(f);
      return -1;
    }
    rows[n].t = v[0];
    rows[n].cmd.ballast = v[1] * 1e-6;
    rows[n].cmd.shifter = v[2] * 1e-3;
    rows[n].cmd.rudder = v[3] * CLI_DEG;
    rows[n].cmd.rpm = v[4];
    n++;
  }
  int bad = ferror(f);
  fclose(f);
  if (bad) {
    fprintf(stderr, "hugbench sim: %s: read error\n", path);
    return -1;
  }
  if (n == 0) {
    fprintf(stderr, "hugbench sim: %s: no commands\n", path);
    return -1;
  }
  return n;
}

static void write_row(FILE *f, const plant_model_t *m, const plant_state_t *s) {
  plant_outputs_t o;
  plant_outputs(m, s, &o);
  const double *n = o.nu_r;
  fprintf(f,
          "%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.5f,%.4f,%.4f,"
          "%.5f,%.5f,%.2f,%.3f,%.3f,%.1f,%.4f\n",
          s->t, s->pos[0], s->pos[1], o.depth, o.altitude, o.roll / CLI_DEG, o.pitch / CLI_DEG,
          o.yaw / CLI_DEG >= 359.99995 ? o.yaw / CLI_DEG - 360.0 : o.yaw / CLI_DEG, n[0], n[1],
          n[2], n[3] / CLI_DEG, n[4] / CLI_DEG, n[5] / CLI_DEG, o.speed, o.alpha / CLI_DEG,
          o.path_angle / CLI_DEG, o.horizontal_speed, o.vertical_speed, s->ballast * 1e6,
          s->shifter * 1e3, s->rudder / CLI_DEG, s->rpm, plant_energy(m, s));
}

/* What --summary tells of the run: the path angles of the samples (once a
 * simulated second) deeper than 10 m and faster than 0.2 m/s, diving and
 * climbing, whose medians are the steady dive and climb (the transient
 * from rest and the turns are a small part of them). */
#define SIM_SAMPLES 16384
typedef struct {
  double max_depth, dist; /* m */
  double dive[SIM_SAMPLES], climb[SIM_SAMPLES];
  int n_dive, n_climb;
} sim_summary_t;

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* The median of x[0..n) (sorted in place); NAN when n is 0. */
static double median(double *x, int n) {
  if (n == 0) return NAN;
  qsort(x, (size_t)n, sizeof x[0], cmp_double);
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

/* Steps s through the script to the duration, a row of f every 1/rate s;
 * BENCH_EXIT_OK, or BENCH_EXIT_FAIL when a step fails (said on stderr). */
static int sim_steps(FILE *f, const plant_model_t *m, plant_state_t *sp, const script_row_t *rows,
                     int nrows, double duration, double dt, double rate, int summary,
                     sim_summary_t *sum) {
  plant_state_t s = *sp;
  long nsteps = lround(duration / dt);
  long every = lround(1.0 / (rate * dt));
  if (every < 1) every = 1;
  int k = 0;
  sum->max_depth = s.pos[2];
  sum->dist = 0.0;
  sum->n_dive = sum->n_climb = 0;
  for (long i = 0; i <= nsteps; i++) {
    while (k + 1 < nrows && rows[k + 1].t <= s.t + 1e-9)
      k++;
    if (i % every == 0) write_row(f, m, &s);
    if (i == nsteps) break;
    double n0 = s.pos[0], e = s.pos[1];
    int rc = plant_step(m, &s, &rows[k].cmd, dt);
    if (rc != PLANT_OK) {
      fprintf(stderr, "hugbench sim: step at t = %.3f s failed: %s\n", s.t, plant_strerror(rc));
      return BENCH_EXIT_FAIL;
    }
    sum->dist += hypot(s.pos[0] - n0, s.pos[1] - e);
    if (s.pos[2] > sum->max_depth) sum->max_depth = s.pos[2];
    if (summary && i % 1000 == 0) {
      plant_outputs_t o;
      plant_outputs(m, &s, &o);
      if (o.speed > 0.2 && o.depth > 10.0) {
        if (o.vertical_speed > 0.0 && sum->n_dive < SIM_SAMPLES)
          sum->dive[sum->n_dive++] = o.path_angle;
        else if (o.vertical_speed < 0.0 && sum->n_climb < SIM_SAMPLES)
          sum->climb[sum->n_climb++] = o.path_angle;
      }
    }
  }
  *sp = s;
  return BENCH_EXIT_OK;
}

/* --summary: what the run did, on stderr. */
static void print_summary(sim_summary_t *sum, double duration, const plant_state_t *s,
                          const char *out) {
  double dive = median(sum->dive, sum->n_dive), climb = median(sum->climb, sum->n_climb);
  char d[48] = "none", u[48] = "none";
  /* a minute of samples at least, or it is a transient, not a steady glide */
  if (sum->n_dive >= 60)
    snprintf(d, sizeof d, "%.1f deg", dive / CLI_DEG);
  else if (sum->n_dive)
    snprintf(d, sizeof d, "not reached (%d s of it)", sum->n_dive);
  if (sum->n_climb >= 60)
    snprintf(u, sizeof u, "%.1f deg", climb / CLI_DEG);
  else if (sum->n_climb)
    snprintf(u, sizeof u, "not reached (%d s of it)", sum->n_climb);
  fprintf(stderr,
          "hugbench sim: %.0f s simulated; max depth %.1f m; steady dive %s, steady climb %s "
          "(medians of the path angle over the ground below 10 m); horizontal distance "
          "%.1f m; final depth %.2f m; telemetry %s\n",
          duration, sum->max_depth, d, u, sum->dist, s->pos[2], out);
}

/* The values of the command line, in range.  0, or -1 (printed). */
static int check_args(const char *script, double depth, double seabed, double dt, double rate,
                      double duration) {
  if (!script) {
    fprintf(stderr, "hugbench sim: --script is required (see --help)\n");
    return -1;
  }
  /* the body origin starts in the water: above the surface the model has no
   * air to fly in */
  if (cli_check_range("hugbench sim", "--depth", depth, 0.0, 11000.0, 0, "m") ||
      (seabed != 0.0 &&
       (cli_check_range("hugbench sim", "--seabed", seabed, 0.0, 11000.0, 1, "m") ||
        !(seabed > depth)))) {
    if (seabed != 0.0 && !(seabed > depth))
      fprintf(stderr, "hugbench sim: --seabed %g m is not below --depth %g m\n", seabed, depth);
    return -1;
  }
  if (!(dt > 0.0 && dt <= 0.1) || !(rate > 0.0) || (!isnan(duration) && !(duration > 0.0))) {
    fprintf(stderr, "hugbench sim: --dt must be in (0, 0.1], --rate and --duration positive\n");
    return -1;
  }
  return 0;
}

int cmd_sim(int argc, char **argv) {
  static const struct option opts[] = {
      {"vehicle", required_argument, 0, 'v'}, {"script", required_argument, 0, 's'},
      {"out", required_argument, 0, 'o'},     {"duration", required_argument, 0, 'D'},
      {"dt", required_argument, 0, 't'},      {"rate", required_argument, 0, 'r'},
      {"depth", required_argument, 0, 'd'},   {"density", required_argument, 0, 'R'},
      {"seabed", required_argument, 0, 'b'},  {"current", required_argument, 0, 'c'},
      {"summary", no_argument, 0, 'S'},       {"help", no_argument, 0, 'h'},
      {"over-ground", no_argument, 0, 'G'},   {0, 0, 0, 0}};
  const char *vehicle = CLI_DEFAULT_VEHICLE, *script = NULL, *out = "-";
  double duration = NAN, dt = 0.001, rate = 10.0, depth = 0.5, density = 0.0, seabed = 0.0;
  double cur[2] = {0.0, 0.0};
  int summary = 0, c, over_ground = 0;
  optind = 1;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    int bad = 0;
    switch (c) {
    case 'v':
      vehicle = optarg;
      break;
    case 's':
      script = optarg;
      break;
    case 'o':
      out = optarg;
      break;
    case 'D':
      bad = cli_parse_double("--duration", optarg, &duration);
      break;
    case 't':
      bad = cli_parse_double("--dt", optarg, &dt);
      break;
    case 'r':
      bad = cli_parse_double("--rate", optarg, &rate);
      break;
    case 'd':
      bad = cli_parse_double("--depth", optarg, &depth);
      break;
    case 'R':
      bad = cli_parse_double("--density", optarg, &density);
      break;
    case 'b':
      bad = cli_parse_double("--seabed", optarg, &seabed);
      break;
    case 'c': {
      char extra;
      if (sscanf(optarg, "%lf,%lf%c", &cur[0], &cur[1], &extra) != 2) {
        fprintf(stderr, "hugbench sim: --current N,E: '%s'\n", optarg);
        return BENCH_EXIT_USAGE;
      }
      break;
    }
    case 'S':
      summary = 1;
      break;
    case 'G':
      over_ground = 1;
      break;
    case 'h':
      sim_help();
      return BENCH_EXIT_OK;
    default:
      return BENCH_EXIT_USAGE;
    }
    if (bad) return BENCH_EXIT_USAGE;
  }
  if (optind < argc) {
    fprintf(stderr, "hugbench sim: unexpected argument '%s'\n", argv[optind]);
    return BENCH_EXIT_USAGE;
  }
  if (check_args(script, depth, seabed, dt, rate, duration) != 0) return BENCH_EXIT_USAGE;
  static script_row_t rows[MAX_SCRIPT];
  int nrows = read_script(script, rows, MAX_SCRIPT);
  if (nrows < 0) return BENCH_EXIT_INPUT;
  static cli_vehicle_t v;
  int rc = cli_load_vehicle(vehicle, density, seabed, &v);
  if (rc) return rc;
  if (cur[0] != 0.0 || cur[1] != 0.0) {
    v.env.n_current = 1;
    v.env.current[0] = (plant_current_point_t){0.0, cur[0], cur[1]};
    if (plant_init(&v.model, &v.params, &v.env, 0) != PLANT_OK) return BENCH_EXIT_INPUT;
  }
  if (isnan(duration)) duration = rows[nrows - 1].t + 60.0;
  rc = cli_check_duration("sim", "--dt", duration, dt);
  if (rc) return rc;

  cli_out_t o;
  FILE *f = cli_out_open("hugbench sim", &o, out, 1);
  if (!f) return BENCH_EXIT_OUTPUT;
  fprintf(f, "# hugbench sim: vehicle %s (%s, hash %016llx), script %s, dt %g s\n", v.info.name,
          v.info.path, v.info.hash, script, dt);
  fprintf(f, "t_s,north_m,east_m,depth_m,altitude_m,roll_deg,pitch_deg,yaw_deg,u_m_s,v_m_s,"
             "w_m_s,p_deg_s,q_deg_s,r_deg_s,speed_m_s,alpha_deg,path_angle_deg,horizontal_m_s,"
             "vertical_m_s,ballast_cc,shifter_mm,rudder_deg,rpm,energy_J\n");
  plant_state_t s;
  plant_state_init(&v.model, &s, depth, 0.0, 0.0, 0.0, rows[0].cmd.ballast, rows[0].cmd.shifter);
  if (!over_ground) plant_state_with_water(&v.model, &s);
  static sim_summary_t sum;
  rc = sim_steps(f, &v.model, &s, rows, nrows, duration, dt, rate, summary, &sum);
  if (rc != BENCH_EXIT_OK) { /* (the simulation's own error, printed: the file is not kept) */
    cli_out_abort(&o);
    return rc;
  }
  if (cli_out_close("hugbench sim", &o, 1) != 0) return BENCH_EXIT_OUTPUT;
  if (summary) print_summary(&sum, duration, &s, out);
  return BENCH_EXIT_OK;
}
