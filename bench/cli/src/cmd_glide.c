/* hugbench glide: steady-glide analysis (paper eq. 3-7, Table 2, Figures
 * 9-13), hull profile, polar calibration. */
#include <getopt.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "hug/bench_calibrate.h"

#define MAX_ANGLES 32

static void glide_help(void) {
  printf(
      "usage: hugbench glide [OPTIONS]\n"
      "\n"
      "Steady glides of a vehicle: for each path angle the angle of attack, pitch,\n"
      "speed along the path, horizontal and vertical speed, and the mass-shifter\n"
      "position that trims it, diving and climbing; the cycle distance of a dive to\n"
      "--depth and back.  Uses the same force model as 'hugbench sim'.\n"
      "\n"
      "  --vehicle FILE     vehicle file (default " CLI_DEFAULT_VEHICLE ")\n"
      "  --density RHO      water density, kg/m^3 (default: the vehicle's trim density)\n"
      "  --ballast CC       buoyancy-engine volume, cc, within the engine's range (default:\n"
      "                     its full range); the dive takes it in, the climb out\n"
      "  --angle DEG        path angle; repeat for several (default 35 and 30)\n"
      "  --depth M          depth of the dive for the cycle distance (default 200)\n"
      "  --sweep angle      table over path angles --from..--to by --step (Figures 9-11)\n"
      "  --sweep ballast    best horizontal speed against ballast, --from..--to cc (Fig. 12-13):\n"
      "                     cc pumped in (heavy: the best dive); a negative value, out (the\n"
      "                     best climb); 0 is neutral\n"
      "  --from X --to X --step X   sweep range (defaults 15..60 by 1 deg; 50..450 by 50 cc)\n"
      "  --format text|csv  output format (default text)\n"
      "  --profile FILE     write the hull profile (xi, x_body, radius; m) as CSV\n"
      "  --calibrate ZETA:ALPHA:VX   a steady dive observed (deg, deg, m/s); give it twice\n"
      "                     to fit cd_axial and the wing polar to them (prints YAML values)\n"
      "  --calibrate ZETA:VX a steady dive's horizontal speed, once: fits cd_axial alone,\n"
      "                     for a vehicle whose lift and moment come from its surfaces\n"
      "  --stiffness K      with --calibrate: total static pitch stiffness, N m/rad per\n"
      "                     (m/s)^2, sets wing.cm1 (default -5)\n"
      "  --thrust RPM:SPEED with --calibrate: fit thruster kt (or diameter) to a level-flight "
      "speed\n"
      "  --modes            for each glide, the modes of the 6-DOF model linearised about\n"
      "                     it (longitudinal u w q theta, lateral v p r phi), the pitch\n"
      "                     stiffness and static margin, and the steady turn of the\n"
      "                     linear model at 1 deg of rudder\n"
      "  --help             this text\n"
      "\n" CLI_EXIT_CODES_HELP);
}

static int write_profile(const plant_model_t *m, const char *path) {
  cli_out_t o;
  FILE *f = cli_out_open("hugbench glide", &o, path, 0);
  if (!f) return BENCH_EXIT_OUTPUT;
  fprintf(f, "xi_m,x_body_m,radius_m\n");
  int n = 400;
  for (int i = 0; i <= n; i++) {
    double xi = m->hull.length * i / n;
    fprintf(f, "%.6f,%.6f,%.6f\n", xi, m->hull.x_cb - xi, plant_hull_radius(&m->p.hull, xi));
  }
  return cli_out_close("hugbench glide", &o, 1) == 0 ? BENCH_EXIT_OK : BENCH_EXIT_OUTPUT;
}

static void print_header(int csv) {
  if (csv)
    printf("path_angle_deg,ballast_cc,net_buoyancy_kgf,alpha_deg,pitch_deg,speed_m_s,"
           "horizontal_m_s,vertical_m_s,horizontal_kn,shifter_mm,shifter_in_range,"
           "cos_sqrt_sin\n");
  else
    printf("%8s %8s %8s %7s %8s %7s %7s %7s %6s %9s\n", "zeta", "ballast", "net", "alpha", "pitch",
           "V", "Vx", "Vz", "Vx", "shifter");
  if (!csv)
    printf("%8s %8s %8s %7s %8s %7s %7s %7s %6s %9s\n", "deg", "cc", "kgf", "deg", "deg", "m/s",
           "m/s", "m/s", "kn", "mm");
}

static void print_row(const plant_glide_t *g, int csv) {
  double zd = g->path_angle / CLI_DEG;
  double f = cos(fabs(g->path_angle)) * sqrt(sin(fabs(g->path_angle)));
  if (csv)
    printf("%.4f,%.3f,%.5f,%.5f,%.5f,%.6f,%.6f,%.6f,%.5f,%.3f,%d,%.6f\n", zd, g->ballast * 1e6,
           g->net_buoyancy, g->alpha / CLI_DEG, g->pitch / CLI_DEG, g->speed, g->horizontal,
           g->vertical, g->horizontal / 0.514444, g->shifter * 1e3, g->shifter_in_range, f);
  else
    printf("%8.2f %8.1f %8.4f %7.3f %8.3f %7.4f %7.4f %7.4f %6.3f %8.1f%s\n", zd, g->ballast * 1e6,
           g->net_buoyancy, g->alpha / CLI_DEG, g->pitch / CLI_DEG, g->speed, g->horizontal,
           g->vertical, g->horizontal / 0.514444, g->shifter * 1e3,
           g->shifter_in_range ? " " : "!");
}

static int parse_triplet(const char *s, double *a, double *b, double *c) {
  char extra;
  if (c) return sscanf(s, "%lf:%lf:%lf%c", a, b, c, &extra) == 3 ? 0 : -1;
  return sscanf(s, "%lf:%lf%c", a, b, &extra) == 2 ? 0 : -1;
}

/* --thrust with --calibrate: kt for the level-flight speed (after the
 * drag is fitted), printed as YAML. */
static int calibrate_thrust(cli_vehicle_t *v, const double *thrust) {
  if (!thrust) return BENCH_EXIT_OK;
  int rc = bench_calibrate_thruster(&v->params, &v->env, thrust[0], thrust[1]);
  if (rc != PLANT_OK) {
    fprintf(stderr, "hugbench glide: thruster fit failed: %s\n", plant_strerror(rc));
    return BENCH_EXIT_FAIL;
  }
  if (v->params.thruster_diameter > 0.0)
    printf("thruster.diameter: %.6f   # m\n", v->params.thruster_diameter);
  else
    printf("thruster.kt: %.6e   # N/rpm^2\n", v->params.thruster_kt);
  return BENCH_EXIT_OK;
}

/* --calibrate ZETA:VX once: cd_axial alone (lift and moment are the
 * vehicle's own). */
static int run_calibrate_drag(cli_vehicle_t *v, const double obs[3], const double *thrust) {
  bench_glide_obs_t o = {-fabs(obs[0]) * CLI_DEG, v->params.ballast_min, NAN, obs[2]};
  double res = 0.0;
  int rc = bench_calibrate_drag(&v->params, &v->env, &o, &res);
  if (rc != PLANT_OK) {
    fprintf(stderr, "hugbench glide: calibration failed: %s\n", plant_strerror(rc));
    return BENCH_EXIT_FAIL;
  }
  printf("# the drag alone fitted to a %.2f deg dive at %.4f m/s; relative residual %.1e\n",
         fabs(obs[0]), obs[2], res);
  printf("hull_hydrodynamics.cd_axial: %.6f\n", v->params.cd_axial);
  return calibrate_thrust(v, thrust);
}

static int run_calibrate(cli_vehicle_t *v, const double obs[][3], int nobs, double stiffness,
                         const double *thrust) {
  if (nobs == 1 && isnan(obs[0][1])) return run_calibrate_drag(v, obs[0], thrust);
  if (nobs != 2 || isnan(obs[0][1]) || isnan(obs[1][1])) {
    fprintf(stderr, "hugbench glide: --calibrate needs two observations ZETA:ALPHA:VX (the polar "
                    "and the drag), or one ZETA:VX (the drag alone)\n");
    return BENCH_EXIT_USAGE;
  }
  bench_glide_obs_t o[2];
  double bal = v->params.ballast_min;
  for (int i = 0; i < 2; i++) {
    o[i].path_angle = -fabs(obs[i][0]) * CLI_DEG;
    o[i].alpha = obs[i][1] * CLI_DEG;
    o[i].horizontal = obs[i][2];
    o[i].ballast = bal;
  }
  bench_polar_fit_t fit;
  int rc = bench_calibrate_polar(&v->params, &v->env, o, stiffness, &fit);
  if (rc != PLANT_OK) {
    fprintf(stderr, "hugbench glide: calibration failed: %s\n", plant_strerror(rc));
    return BENCH_EXIT_FAIL;
  }
  printf("# fitted in %d Newton iterations; relative residuals %.1e %.1e %.1e %.1e\n",
         fit.iterations, fit.residual[0], fit.residual[1], fit.residual[2], fit.residual[3]);
  printf("hull_hydrodynamics.cd_axial: %.6f\n", fit.cd_axial);
  printf("wing.cl1: %.6f   # 1/rad\n", fit.wing_cl1);
  printf("wing.cl2: %.6f   # 1/rad^2\n", fit.wing_cl2);
  printf("wing.cd2: %.6f   # 1/rad^2\n", fit.wing_cd2);
  printf("wing.cm1: %.6f   # 1/rad (pitch stiffness %.2f N m/rad per (m/s)^2)\n", fit.wing_cm1,
         stiffness);
  return calibrate_thrust(v, thrust);
}

/* Why no steady glide at path angle zeta (rad, < 0 diving) with the engine
 * at ballast (m^3): the net weight's sign, else the solver's reason. */
static void glide_why(const plant_model_t *m, double zeta, double ballast, int rc, char *buf,
                      size_t n) {
  plant_mass_props_t mp;
  plant_mass_properties(m, ballast, 0.0, &mp);
  double net = (mp.weight - mp.buoyancy) / m->env.gravity; /* kgf, > 0 heavy */
  const char *what = zeta < 0.0 ? "dive" : "climb";
  fflush(stdout); /* the rows so far, before the reason */
  if (fabs(net) <= 1e-9 * mp.weight / m->env.gravity)
    snprintf(buf, n,
             "with the engine at %+.0f cc the vehicle is neutral in %.1f kg/m^3 water: "
             "it glides neither way (give a ballast other than 0, or none for the engine's full "
             "range)",
             ballast * 1e6, m->env.density);
  else if ((net > 0.0) != (zeta < 0.0)) {
    char amount[32];
    if (fabs(net) < 0.01)
      snprintf(amount, sizeof amount, "%.2g g", fabs(net) * 1e3);
    else
      snprintf(amount, sizeof amount, "%.3f kgf", fabs(net));
    snprintf(buf, n,
             "with the engine at %+.0f cc the vehicle is %s %s in %.1f kg/m^3 water "
             "(it is trimmed for %.1f kg/m^3): it cannot %s",
             ballast * 1e6, amount, net > 0.0 ? "heavy" : "light", m->env.density,
             m->p.trim_density, what);
  } else
    snprintf(buf, n, "%s (no angle of attack of the polar gives a %s at %.2f deg)",
             plant_strerror(rc), what, fabs(zeta) / CLI_DEG);
}

/* --sweep ballast: the best horizontal speed (over path angle) against
 * ballast (the paper's Fig. 12-13). */
static int sweep_ballast(const plant_model_t *m, int csv, double from, double to, double step) {
  double f0 = isnan(from) ? 50 : from, f1 = isnan(to) ? 450 : to, st = isnan(step) ? 50 : step;
  if (!(st > 0.0)) {
    fprintf(stderr, "hugbench glide: --step must be positive\n");
    return BENCH_EXIT_USAGE;
  }
  if (csv)
    printf("ballast_cc,ballast_kgf,best_path_angle_deg,alpha_deg,horizontal_m_s,horizontal_kn\n");
  else
    printf("%9s %9s %10s %8s %9s %7s\n", "ballast", "weight", "best zeta", "alpha", "Vx max", "Vx");
  if (!csv) printf("%9s %9s %10s %8s %9s %7s\n", "cc", "kgf", "deg", "deg", "m/s", "kn");
  int any = 0;
  for (double b = f0; b <= f1 + 1e-9; b += st) {
    /* b cc pumped in: heavy, a dive; a negative b, light: a climb */
    double sg = b >= 0.0 ? -1.0 : 1.0;
    plant_glide_t best = {0};
    for (double z = 1.0; z < 89.0; z += 0.25) {
      plant_glide_t g;
      if (plant_glide_at_ballast(m, sg * z * CLI_DEG, -b * 1e-6, &g) == PLANT_OK &&
          g.horizontal > best.horizontal)
        best = g;
    }
    if (best.speed == 0.0) {
      char why[400];
      glide_why(m, sg * 35.0 * CLI_DEG, -b * 1e-6, PLANT_ENOCONV, why, sizeof why);
      fprintf(stderr, "hugbench glide: no glide at %+.1f cc: %s\n", b, why);
      continue;
    }
    any = 1;
    if (csv)
      printf("%.1f,%.5f,%.2f,%.4f,%.5f,%.4f\n", b, best.net_buoyancy, best.path_angle / CLI_DEG,
             best.alpha / CLI_DEG, best.horizontal, best.horizontal / 0.514444);
    else
      printf("%9.1f %9.4f %10.2f %8.3f %9.4f %7.3f\n", b, best.net_buoyancy,
             best.path_angle / CLI_DEG, best.alpha / CLI_DEG, best.horizontal,
             best.horizontal / 0.514444);
  }
  return any ? BENCH_EXIT_OK : BENCH_EXIT_FAIL;
}

/* --sweep angle: the steady glide at each path angle of the range. */
static int sweep_angle(const plant_model_t *m, double bal, int csv, double from, double to,
                       double step) {
  double f0 = isnan(from) ? 15 : from, f1 = isnan(to) ? 60 : to, st = isnan(step) ? 1 : step;
  if (!(st > 0.0)) {
    fprintf(stderr, "hugbench glide: --step must be positive\n");
    return BENCH_EXIT_USAGE;
  }
  print_header(csv);
  int any = 0;
  for (double z = f0; z <= f1 + 1e-9; z += st) {
    plant_glide_t g;
    if (plant_glide_at_ballast(m, -z * CLI_DEG, -bal, &g) != PLANT_OK) continue;
    print_row(&g, csv);
    any = 1;
  }
  if (!any) {
    fprintf(stderr, "hugbench glide: no steady glide in that range\n");
    return BENCH_EXIT_FAIL;
  }
  return BENCH_EXIT_OK;
}

/* The table of dive and climb at each --angle, with the cycle distance. */
/* One block's modes, as text: a pair as period and damping ratio, a real
 * mode as its time constant (or "diverges"). */
static void print_block(const char *name, const plant_modes_t *b) {
  printf("%10s %s:", "", name);
  for (int i = 0; i < 4; i++) {
    double re = b->re[i], im = b->im[i];
    if (im > 0.0 && i + 1 < 4) {
      double wn = sqrt(re * re + im * im);
      printf("%s %.3f%+.3fi (period %.1f s, damping %.3f)", i ? ";" : "", re, im,
             2.0 * 180.0 * CLI_DEG / im, -re / wn);
      i++;
    } else if (fabs(re) < 1e-6) {
      printf("%s 0 (neutral)", i ? ";" : "");
    } else {
      printf("%s %.3f (%s %.1f s)", i ? ";" : "", re,
             re < 0.0 ? "time constant" : "DIVERGES, doubling",
             re < 0.0 ? -1.0 / re : log(2.0) / re);
    }
  }
  printf("\n");
}

/* --modes: the small-perturbation modes of a glide, its static margin and
 * the steady turn of the linear model at 1 deg of rudder. */
static void print_modes(const plant_model_t *m, const plant_glide_t *g) {
  plant_glide_modes_t md;
  int rc = plant_glide_modes(m, g, &md);
  printf("%8s %s at %.2f deg:\n", "", g->path_angle < 0.0 ? "dive" : "climb",
         fabs(g->path_angle) / CLI_DEG);
  if (rc != PLANT_OK) {
    printf("%10s no linear analysis: %s\n", "", plant_strerror(rc));
    return;
  }
  print_block("longitudinal modes, 1/s", &md.lon);
  print_block("lateral modes, 1/s", &md.lat);
  double L0, D0, M0, L1, D1, M1, h = 1e-5;
  plant_glide_coefficients(m, g->alpha - h, &L0, &D0, &M0);
  plant_glide_coefficients(m, g->alpha + h, &L1, &D1, &M1);
  plant_mass_props_t mp;
  plant_mass_properties(m, g->ballast, g->shifter, &mp);
  double s = g->alpha < 0.0 ? -1.0 : 1.0; /* lift grows with |alpha| */
  double dl = s * (L1 - L0) / (2 * h), dm = s * (M1 - M0) / (2 * h), xnp = dm / dl;
  printf("%10s pitch stiffness %.2f N m/rad per (m/s)^2; neutral point %.1f mm %s the origin, "
         "centre of gravity %.1f mm %s: static margin %.1f mm (%.2f %% of the length)\n",
         "", s * dm, fabs(xnp) * 1e3, xnp < 0.0 ? "behind" : "ahead of", fabs(mp.r_G[0]) * 1e3,
         mp.r_G[0] < 0.0 ? "behind" : "ahead", (mp.r_G[0] - xnp) * 1e3,
         100.0 * (mp.r_G[0] - xnp) / m->hull.length);
  double y0, n0, y1, n1;
  plant_sideslip_coefficients(m, -h, &y0, &n0);
  plant_sideslip_coefficients(m, h, &y1, &n1);
  double yb = (y1 - y0) / (2 * h), nb = (n1 - n0) / (2 * h), xdp = yb != 0.0 ? nb / yb : 0.0;
  printf("%10s yaw stiffness %.2f N m/rad per (m/s)^2 (> 0: the bow turns into the flow); "
         "directional neutral point %.1f mm %s the origin: margin %.1f mm\n",
         "", nb, fabs(xdp) * 1e3, xdp < 0.0 ? "behind" : "ahead of", (mp.r_G[0] - xdp) * 1e3);
  /* the linear turn holds for small rudder angles: 1 deg (hugbench sim
   * gives the 6-DOF model's turn at any angle) */
  double yaw = md.yaw_rate_per_rudder * CLI_DEG;
  if (m->p.rudder_area > 0.0 && fabs(yaw) > 1e-12)
    printf("%10s steady turn at 1 deg of rudder (linear): heading rate %.3f deg/s, turn radius "
           "%.1f m, roll %.2f deg, sideslip %.2f deg\n",
           "", yaw / CLI_DEG, g->horizontal / fabs(yaw), md.turn_per_rudder[3],
           atan2(md.turn_per_rudder[0] * CLI_DEG, g->speed) / CLI_DEG);
}

/* plant_glide_drag_over_lift as GSL's function of alpha. */
typedef struct {
  const plant_model_t *m;
  double s;
} ratio_ctx_t;
static double drag_over_lift(double a, void *p) {
  const ratio_ctx_t *c = p;
  return plant_glide_drag_over_lift(c->m, c->s, a);
}

/* The shallowest steady glide on side s: the least D/L over the angle of
 * attack (the best lift-to-drag ratio), tan|zeta| = D/L.  A scan of 600
 * angles up to the stall (or 20 deg) brackets the minimum; GSL's Brent
 * minimiser then converges on it to 1e-10 rad.  0, or -1 when D/L has no
 * minimum inside the range (it falls to the stall). */
static int shallowest(const plant_model_t *m, double s, double *zeta, double *alpha, double *ld) {
  ratio_ctx_t c = {m, s};
  const int n = 600;
  double amax = m->p.wing_area > 0.0 ? m->p.wing_stall : 20.0 * CLI_DEG;
  int k = 1;
  double best = drag_over_lift(amax / n, &c);
  for (int i = 2; i < n; i++) {
    double r = drag_over_lift(amax * i / n, &c);
    if (r < best) best = r, k = i;
  }
  if (k == 1 || k == n - 1 || !isfinite(best)) return -1;
  gsl_set_error_handler_off();
  gsl_function f = {drag_over_lift, &c};
  gsl_min_fminimizer *b = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
  if (b == NULL) return -1;
  double lo = amax * (k - 1) / n, hi = amax * (k + 1) / n, x = amax * k / n;
  int rc = gsl_min_fminimizer_set(b, &f, x, lo, hi);
  for (int it = 0; rc == GSL_SUCCESS && it < 200; it++) {
    if ((rc = gsl_min_fminimizer_iterate(b)) != GSL_SUCCESS) break;
    lo = gsl_min_fminimizer_x_lower(b), hi = gsl_min_fminimizer_x_upper(b);
    if (gsl_min_test_interval(lo, hi, 1e-10, 0.0) == GSL_SUCCESS) break;
  }
  x = gsl_min_fminimizer_x_minimum(b);
  gsl_min_fminimizer_free(b);
  if (rc != GSL_SUCCESS) return -1;
  double r = drag_over_lift(x, &c);
  *alpha = s * x;
  *zeta = -s * atan(r);
  *ld = 1.0 / r;
  return 0;
}

static void print_shallowest(const plant_model_t *m) {
  for (int side = 0; side < 2; side++) {
    double s = side ? -1.0 : 1.0, z, a, ld;
    if (shallowest(m, s, &z, &a, &ld) == 0)
      printf("%8s shallowest %s: %.4f deg at an angle of attack of %.2f deg (best L/D %.2f)\n", "",
             side ? "climb" : "dive", fabs(z) / CLI_DEG, fabs(a) / CLI_DEG, ld);
    else
      printf("%8s shallowest %s: none below the stall (D/L falls up to it)\n", "",
             side ? "climb" : "dive");
  }
}

static int glide_table(const plant_model_t *m, double *angles, int nang, double bal, double depth,
                       int csv, int modes) {
  if (nang == 0) {
    angles[0] = 35.0;
    angles[1] = 30.0;
    nang = 2;
  }
  print_header(csv);
  int failed = 0;
  for (int i = 0; i < nang; i++) {
    plant_glide_t d, u;
    double zd = -fabs(angles[i]) * CLI_DEG, zu = fabs(angles[i]) * CLI_DEG;
    int rd = plant_glide_at_ballast(m, zd, -bal, &d);
    int ru = plant_glide_at_ballast(m, zu, bal, &u);
    char why[400];
    if (rd == PLANT_OK)
      print_row(&d, csv);
    else {
      glide_why(m, zd, -bal, rd, why, sizeof why);
      fprintf(stderr, "hugbench glide: no steady dive at %.2f deg: %s\n", fabs(angles[i]), why);
    }
    if (ru == PLANT_OK)
      print_row(&u, csv);
    else {
      glide_why(m, zu, bal, ru, why, sizeof why);
      fprintf(stderr, "hugbench glide: no steady climb at %.2f deg: %s\n", fabs(angles[i]), why);
    }
    if (rd != PLANT_OK || ru != PLANT_OK) {
      failed = 1;
      continue;
    }
    if (!csv)
      printf("%8s cycle distance, surface to %.0f m and back: %.1f m\n", "", depth,
             plant_glide_cycle_distance(&d, &u, depth));
    if (modes && !csv) {
      print_modes(m, &d);
      print_modes(m, &u);
    }
  }
  if (!csv) {
    print_shallowest(m);
    printf("('!' after the shifter: trim outside the shifter's travel)\n");
  }
  return failed ? BENCH_EXIT_FAIL : BENCH_EXIT_OK;
}

/* The command line of glide. */
typedef struct {
  const char *vehicle, *sweep, *profile;
  double density, ballast_cc, depth, from, to, step;
  double angles[MAX_ANGLES], obs[2][3], stiffness, thrust[2];
  int nang, nobs, csv, have_thrust, modes;
} glide_args_t;

/* One option of glide: -1 to go on, else the exit status. */
static int glide_option(glide_args_t *g, int c) {
  int bad = 0;
  switch (c) {
  case 'v':
    g->vehicle = optarg;
    break;
  case 'r':
    bad = cli_parse_double("--density", optarg, &g->density) ||
          cli_check_range("hugbench glide", "--density", g->density, 900.0, 1100.0, 0, "kg/m^3");
    break;
  case 'b':
    bad = cli_parse_double("--ballast", optarg, &g->ballast_cc);
    break;
  case 'a':
    if (g->nang == MAX_ANGLES) {
      fprintf(stderr, "hugbench glide: at most %d --angle\n", MAX_ANGLES);
      return BENCH_EXIT_USAGE;
    }
    bad = cli_parse_double("--angle", optarg, &g->angles[g->nang++]);
    break;
  case 'd':
    bad = cli_parse_double("--depth", optarg, &g->depth);
    break;
  case 's':
    g->sweep = optarg;
    break;
  case 'F':
    bad = cli_parse_double("--from", optarg, &g->from);
    break;
  case 'T':
    bad = cli_parse_double("--to", optarg, &g->to);
    break;
  case 'S':
    bad = cli_parse_double("--step", optarg, &g->step);
    break;
  case 'f':
    if (!strcmp(optarg, "csv"))
      g->csv = 1;
    else if (!strcmp(optarg, "text"))
      g->csv = 0;
    else
      bad = (fprintf(stderr, "hugbench glide: --format: text or csv\n"), 1);
    break;
  case 'p':
    g->profile = optarg;
    break;
  case 'c':
    if (g->nobs < 2 && !parse_triplet(optarg, &g->obs[g->nobs][0], &g->obs[g->nobs][2], NULL)) {
      g->obs[g->nobs][1] = NAN; /* ZETA:VX, the drag alone */
    } else if (g->nobs == 2 || parse_triplet(optarg, &g->obs[g->nobs][0], &g->obs[g->nobs][1],
                                             &g->obs[g->nobs][2])) {
      fprintf(stderr, "hugbench glide: --calibrate ZETA:ALPHA:VX twice, or ZETA:VX once: '%s'\n",
              optarg);
      return BENCH_EXIT_USAGE;
    }
    g->nobs++;
    break;
  case 'k':
    bad = cli_parse_double("--stiffness", optarg, &g->stiffness);
    break;
  case 't':
    if (parse_triplet(optarg, &g->thrust[0], &g->thrust[1], NULL)) {
      fprintf(stderr, "hugbench glide: --thrust RPM:SPEED: '%s'\n", optarg);
      return BENCH_EXIT_USAGE;
    }
    g->have_thrust = 1;
    break;
  case 'm':
    g->modes = 1;
    break;
  case 'h':
    glide_help();
    return BENCH_EXIT_OK;
  default:
    return BENCH_EXIT_USAGE;
  }
  return bad ? BENCH_EXIT_USAGE : -1;
}

int cmd_glide(int argc, char **argv) {
  static const struct option opts[] = {{"vehicle", required_argument, 0, 'v'},
                                       {"density", required_argument, 0, 'r'},
                                       {"ballast", required_argument, 0, 'b'},
                                       {"angle", required_argument, 0, 'a'},
                                       {"depth", required_argument, 0, 'd'},
                                       {"sweep", required_argument, 0, 's'},
                                       {"from", required_argument, 0, 'F'},
                                       {"to", required_argument, 0, 'T'},
                                       {"step", required_argument, 0, 'S'},
                                       {"format", required_argument, 0, 'f'},
                                       {"profile", required_argument, 0, 'p'},
                                       {"calibrate", required_argument, 0, 'c'},
                                       {"stiffness", required_argument, 0, 'k'},
                                       {"thrust", required_argument, 0, 't'},
                                       {"modes", no_argument, 0, 'm'},
                                       {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
  glide_args_t a = {.vehicle = CLI_DEFAULT_VEHICLE,
                    .ballast_cc = NAN,
                    .depth = 200.0,
                    .from = NAN,
                    .to = NAN,
                    .step = NAN,
                    .stiffness = -5.0};
  glide_args_t *g = &a;
  int c;
  optind = 1;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    int rc = glide_option(g, c);
    if (rc >= 0) return rc;
  }
  if (optind < argc) {
    fprintf(stderr, "hugbench glide: unexpected argument '%s'\n", argv[optind]);
    return BENCH_EXIT_USAGE;
  }
  if (g->sweep && strcmp(g->sweep, "angle") && strcmp(g->sweep, "ballast")) {
    fprintf(stderr, "hugbench glide: --sweep: angle or ballast\n");
    return BENCH_EXIT_USAGE;
  }
  if (!(g->depth > 0.0)) {
    fprintf(stderr, "hugbench glide: --depth must be positive\n");
    return BENCH_EXIT_USAGE;
  }
  static cli_vehicle_t v;
  int rc = cli_load_vehicle(g->vehicle, g->density, 0.0, &v);
  if (rc) return rc;
  const plant_model_t *m = &v.model;
  if (g->profile && (rc = write_profile(m, g->profile))) return rc;
  if (g->nobs)
    return run_calibrate(&v, (const double(*)[3])g->obs, g->nobs, g->stiffness,
                         g->have_thrust ? g->thrust : NULL);

  double bmax = fabs(v.params.ballast_min) < fabs(v.params.ballast_max)
                    ? fabs(v.params.ballast_min)
                    : fabs(v.params.ballast_max);
  if (!isnan(g->ballast_cc) && !(fabs(g->ballast_cc) * 1e-6 <= bmax + 1e-12)) {
    fprintf(stderr, "hugbench glide: --ballast %g cc is beyond %s's buoyancy engine, +/-%.0f cc\n",
            g->ballast_cc, v.info.name, bmax * 1e6);
    return BENCH_EXIT_USAGE;
  }
  double bal = isnan(g->ballast_cc) ? bmax : fabs(g->ballast_cc) * 1e-6;
  if (!g->csv)
    printf("hugbench glide: %s (%s), water %.1f kg/m^3, ballast +/-%.0f cc\n", v.info.name,
           v.info.title, v.env.density, bal * 1e6);

  if (g->sweep && !strcmp(g->sweep, "ballast"))
    return sweep_ballast(m, g->csv, g->from, g->to, g->step);
  if (g->sweep) return sweep_angle(m, bal, g->csv, g->from, g->to, g->step);
  return glide_table(m, g->angles, g->nang, bal, g->depth, g->csv, g->modes);
}
