/* Steady-glide analysis against the paper (eq. 3-7, Figure 11, Table 2)
 * and against Graver & Leonard's Slocum model. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>

#include "hug/bench_calibrate.h"
#include "test_support.h"

static plant_params_t P;
static plant_model_t M;

static int setup(void **state) {
  (void)state;
  load_model(HUG_FILE, &P, &M, 0);
  return 0;
}

static double f11(double z) {
  return cos(z) * sqrt(sin(z));
}

/* Figure 11: max of cos(zeta) sqrt(sin(zeta)) is 0.6204 at 35.26 deg. */
static void test_figure11_maximum(void **state) {
  (void)state;
  double a = 1 * DEG, b = 89 * DEG, g = (sqrt(5.0) - 1) / 2;
  double c = b - g * (b - a), d = a + g * (b - a);
  while (b - a > 1e-10) {
    if (f11(c) > f11(d)) b = d;
    else a = c;
    c = b - g * (b - a);
    d = a + g * (b - a);
  }
  double z = 0.5 * (a + b);
  assert_abs(f11(z), 0.6204, 1e-4, "max of cos sqrt sin");
  assert_abs(z / DEG, 35.26, 0.005, "argmax, deg");
  /* analytic: tan^2 zeta = 1/2 */
  assert_abs(z, atan(sqrt(0.5)), 1e-6, "atan(1/sqrt 2)");
}

/* Table 2 with +/-450 cc: (35 deg: 5.21 deg, 0.78 m/s), (30 deg: 6.9 deg,
 * 0.67 m/s), within 3 %.  The polar of hug200.yaml is calibrated to these
 * rows (see the file), so this checks that the analysis reproduces them;
 * the checks below use data the fit never saw. */
static void test_table2(void **state) {
  (void)state;
  const double rows[2][3] = {{35.0, 5.21, 0.78}, {30.0, 6.9, 0.67}};
  for (int i = 0; i < 2; i++) {
    plant_glide_t g;
    assert_int_equal(plant_glide_at_ballast(&M, -rows[i][0] * DEG, -450e-6, &g), PLANT_OK);
    assert_rel(g.alpha / DEG, rows[i][1], 0.03, "angle of attack");
    assert_rel(g.horizontal, rows[i][2], 0.03, "horizontal speed");
    assert_abs(g.path_angle / DEG, -rows[i][0], 1e-9, "path angle");
    assert_abs(g.pitch, g.path_angle + g.alpha, 1e-12, "pitch = path + alpha");
    assert_abs(g.net_buoyancy, 0.45, 0.005, "0.45 kgf of ballast");
    assert_true(g.shifter_in_range);
    /* eq. 4-6 with the model's own drag: D = m0 g sin(zeta) */
    assert_rel(g.drag, g.net_buoyancy * PLANT_G * sin(fabs(g.path_angle)), 1e-9, "drag balance");
    assert_rel(g.lift, g.net_buoyancy * PLANT_G * cos(fabs(g.path_angle)), 1e-9, "lift balance");
  }
}

/* Not fitted: the file's polar values are what the calibration gives, from
 * a start far from them (nobody tuned them by hand). */
static void test_calibration_reproduces_file(void **state) {
  (void)state;
  plant_params_t p = P;
  p.cd_axial = 0.2;
  p.wing_cl1 = 1.0;
  p.wing_cl2 = 2.0;
  p.wing_cd2 = 2.0;
  p.wing_cm1 = 0.0;
  plant_env_t env;
  plant_env_default(&env, p.trim_density);
  bench_glide_obs_t obs[2] = {{-35 * DEG, -450e-6, 5.21 * DEG, 0.78},
                              {-30 * DEG, -450e-6, 6.9 * DEG, 0.67}};
  bench_polar_fit_t fit;
  assert_int_equal(bench_fit_polar(&p, &env, obs, -5.0, &fit), PLANT_OK);
  assert_rel(fit.cd_axial, P.cd_axial, 1e-4, "cd_axial");
  assert_rel(fit.wing_cl1, P.wing_cl1, 1e-4, "cl1");
  assert_rel(fit.wing_cl2, P.wing_cl2, 1e-4, "cl2");
  assert_rel(fit.wing_cd2, P.wing_cd2, 1e-4, "cd2");
  assert_rel(fit.wing_cm1, P.wing_cm1, 1e-4, "cm1");
}

/* Not fitted: Figure 9's trend -- the angle of attack falls as the path
 * steepens -- and dive/climb symmetry. */
static void test_trend_and_symmetry(void **state) {
  (void)state;
  double prev = INFINITY;
  for (double z = 30.0; z <= 60.0; z += 2.0) {
    plant_glide_t d, u;
    assert_int_equal(plant_glide_at_ballast(&M, -z * DEG, -450e-6, &d), PLANT_OK);
    assert_int_equal(plant_glide_at_ballast(&M, z * DEG, 450e-6, &u), PLANT_OK);
    assert_true(d.alpha < prev);
    prev = d.alpha;
    assert_rel(u.speed, d.speed, 1e-5, "climb speed mirrors dive");
    assert_abs(u.alpha, -d.alpha, 1e-9, "climb alpha mirrors dive");
    assert_abs(u.pitch, -d.pitch, 1e-9, "climb pitch mirrors dive");
  }
  /* the polar has a minimum glide angle: a shallow glide is impossible */
  plant_glide_t g;
  assert_int_equal(plant_glide_at_ballast(&M, -10 * DEG, -450e-6, &g), PLANT_ERANGE);
  /* wrong sign: a heavy vehicle cannot climb */
  assert_int_equal(plant_glide_at_ballast(&M, 35 * DEG, -450e-6, &g), PLANT_EINVAL);
}

/* Graver & Leonard: L = K_L a V^2, D = (K_D0 + K_D a^2) V^2.  tan|xi| = D/L
 * gives K_D a^2 - K_L tan|xi| a + K_D0 = 0 (smaller root), and
 * m0 g = sqrt(L^2 + D^2). */
static void test_slocum_graver(void **state) {
  (void)state;
  plant_params_t p;
  plant_model_t m;
  load_model(SLOCUM_FILE, &p, &m, 0);
  const double KL = 132.5, KD0 = 2.15, KD = 25.0, xi = 25 * DEG, V = 0.30;
  double t = tan(xi);
  double a = (KL * t - sqrt(KL * KL * t * t - 4 * KD * KD0)) / (2 * KD);
  double L = KL * a * V * V, D = (KD0 + KD * a * a) * V * V;
  double m0 = sqrt(L * L + D * D) / PLANT_G;
  plant_glide_t g;
  assert_int_equal(plant_glide_at_speed(&m, -xi, V, &g), PLANT_OK);
  assert_rel(g.alpha, a, 1e-6, "Slocum angle of attack");
  assert_rel(g.net_buoyancy, m0, 1e-6, "Slocum net buoyancy");
  assert_rel(g.speed, V, 1e-9, "Slocum speed");
  /* Leonard & Graver 2001 quote about 2 deg and 0.047 kg for this glide */
  assert_abs(g.alpha / DEG, 2.0, 0.1, "about 2 deg");
  assert_abs(g.net_buoyancy, 0.047, 0.001, "about 47 g");
  /* and the climb mirrors it */
  plant_glide_t u;
  assert_int_equal(plant_glide_at_speed(&m, xi, V, &u), PLANT_OK);
  assert_rel(u.net_buoyancy, -m0, 1e-6, "climb net buoyancy");
}

static void test_cycle_distance(void **state) {
  (void)state;
  plant_glide_t d, u;
  assert_int_equal(plant_glide_at_ballast(&M, -35 * DEG, -450e-6, &d), PLANT_OK);
  assert_int_equal(plant_glide_at_ballast(&M, 35 * DEG, 450e-6, &u), PLANT_OK);
  assert_abs(plant_glide_cycle_distance(&d, &u, 200.0), 400.0 / tan(35 * DEG), 1e-9, "cycle");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_figure11_maximum), cmocka_unit_test(test_table2),
      cmocka_unit_test(test_calibration_reproduces_file), cmocka_unit_test(test_trend_and_symmetry),
      cmocka_unit_test(test_slocum_graver),    cmocka_unit_test(test_cycle_distance),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
