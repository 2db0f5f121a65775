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

static const double TEST_PI = 3.14159265358979323846;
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
    if (f11(c) > f11(d))
      b = d;
    else
      a = c;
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
 * 0.67 m/s).  The HUG's lift and pitch moment come from its lifting
 * surfaces; only cd_axial is fitted, to the 35 deg row's speed.  What the
 * rest of the table gives, and why the model does not follow it (README,
 * "What the model does"):
 * - the angle of attack is what the surfaces need to carry the weight,
 *   checked here against lifting-surface theory by hand (Helmbold slopes,
 *   the wing's downwash at the tail, Hoerner's body lift), not Table 2's
 *   5.21 deg, which no stable vehicle of this geometry can have;
 * - the 30 deg row's speed is what the paper's own eq. 7 gives with one
 *   drag coefficient (the ratio cos z sqrt(sin z) of Figure 11), not
 *   0.67 m/s, which needs the drag to grow by a third between the rows. */
static void test_table2(void **state) {
  (void)state;
  const double rows[2][3] = {{35.0, 5.21, 0.78}, {30.0, 6.9, 0.67}};
  plant_glide_t g[2];
  for (int i = 0; i < 2; i++) {
    assert_int_equal(plant_glide_at_ballast(&M, -rows[i][0] * DEG, -450e-6, &g[i]), PLANT_OK);
    assert_abs(g[i].path_angle / DEG, -rows[i][0], 1e-9, "path angle");
    assert_abs(g[i].pitch, g[i].path_angle + g[i].alpha, 1e-12, "pitch = path + alpha");
    assert_abs(g[i].net_buoyancy, 0.45, 0.005, "0.45 kgf of ballast");
    assert_true(g[i].shifter_in_range);
    /* eq. 4-6 with the model's own drag: D = m0 g sin(zeta) */
    assert_rel(g[i].drag, g[i].net_buoyancy * PLANT_G * sin(fabs(g[i].path_angle)), 1e-9,
               "drag balance");
    assert_rel(g[i].lift, g[i].net_buoyancy * PLANT_G * cos(fabs(g[i].path_angle)), 1e-9,
               "lift balance");
    /* the angle of attack by hand: L = q alpha (a_w S_w + a_t S_t (1 - de/da)
     * + d^2 c_yd), a = 2 pi AR / (2 + sqrt(AR^2 (1 + tan^2 sweep) + 4)) */
    double ar_w = P.wing_span * P.wing_span / P.wing_area;
    double ar_t = P.tail_span * P.tail_span / P.tail_area;
    double a_w = 2 * TEST_PI * ar_w / (2 + sqrt(ar_w * ar_w * (1 + pow(tan(P.wing_sweep), 2)) + 4));
    double a_t = 2 * TEST_PI * ar_t / (2 + sqrt(ar_t * ar_t * (1 + pow(tan(P.tail_sweep), 2)) + 4));
    double deda = 2 * a_w / (TEST_PI * ar_w);
    double slope =
        a_w * P.wing_area + a_t * P.tail_area * (1 - deda) + P.hull.d * P.hull.d * P.c_body_lift;
    double q = 0.5 * P.trim_density * g[i].speed * g[i].speed;
    double alpha_hand = g[i].lift / (q * slope);
    printf("# %.0f deg glide: alpha %.3f deg (by hand %.3f; Table 2 %.2f), Vx %.4f m/s (Table 2 "
           "%.2f)\n",
           rows[i][0], g[i].alpha / DEG, alpha_hand / DEG, rows[i][1], g[i].horizontal, rows[i][2]);
    assert_rel(g[i].alpha, alpha_hand, 0.02, "angle of attack against lifting-surface theory");
  }
  assert_rel(g[0].horizontal, 0.78, 1e-5,
             "35 deg: Table 2's horizontal speed"); /* cd_axial to 6 digits */
  double eq7 = 0.78 * f11(30 * DEG) / f11(35 * DEG);
  assert_rel(g[1].horizontal, eq7, 0.01, "30 deg: eq. 7 with one drag coefficient");
}

/* Not fitted: cd_axial of the file is what the drag fit gives from Table
 * 2's 35 deg row, from a start far from it (nobody tuned it by hand). */
static void test_calibration_reproduces_file(void **state) {
  (void)state;
  plant_params_t p = P;
  p.cd_axial = 0.2;
  plant_env_t env;
  plant_env_default(&env, p.trim_density);
  bench_glide_obs_t obs = {-35 * DEG, -450e-6, NAN, 0.78};
  double res = 1.0;
  assert_int_equal(bench_calibrate_drag(&p, &env, &obs, &res), PLANT_OK);
  assert_rel(p.cd_axial, P.cd_axial, 1e-5, "cd_axial");
  assert_true(fabs(res) < 1e-10);
}

/* The polar fit recovers a polar it did not see: the glides of a known
 * polar (the HUG hull with a lumped wing polar, no tail) are its input. */
static void test_polar_fit_recovers(void **state) {
  (void)state;
  plant_params_t truth = P;
  truth.tail_area = 0.0;
  truth.cd_axial = 0.087;
  truth.wing_cl1 = 0.31;
  truth.wing_cl2 = 4.08;
  truth.wing_cd0 = 0.0;
  truth.wing_cd2 = 2.49;
  truth.wing_cm1 = -11.8;
  plant_env_t env;
  plant_env_default(&env, truth.trim_density);
  plant_model_t m;
  assert_int_equal(plant_init(&m, &truth, &env, 0), PLANT_OK);
  bench_glide_obs_t obs[2];
  for (int i = 0; i < 2; i++) {
    plant_glide_t g;
    double z = (i ? -30 : -35) * DEG;
    assert_int_equal(plant_glide_at_ballast(&m, z, -450e-6, &g), PLANT_OK);
    obs[i] = (bench_glide_obs_t){z, -450e-6, g.alpha, g.horizontal};
  }
  plant_params_t p = truth;
  p.cd_axial = 0.2;
  p.wing_cl1 = 1.0;
  p.wing_cl2 = 2.0;
  p.wing_cd2 = 2.0;
  p.wing_cm1 = 0.0;
  bench_polar_fit_t fit;
  assert_int_equal(bench_calibrate_polar(&p, &env, obs, -5.0, &fit), PLANT_OK);
  assert_rel(fit.cd_axial, truth.cd_axial, 1e-4, "cd_axial");
  assert_rel(fit.wing_cl1, truth.wing_cl1, 1e-4, "cl1");
  assert_rel(fit.wing_cl2, truth.wing_cl2, 1e-4, "cl2");
  assert_rel(fit.wing_cd2, truth.wing_cd2, 1e-4, "cd2");
  /* the stiffness target: dM/dalpha at 0 is -5 with the fitted cm1 */
  plant_model_t mf;
  assert_int_equal(plant_init(&mf, &p, &env, 0), PLANT_OK);
  double L, D, M0, M1;
  plant_glide_coefficients(&mf, -1e-4, &L, &D, &M0);
  plant_glide_coefficients(&mf, 1e-4, &L, &D, &M1);
  assert_rel((M1 - M0) / 2e-4, -5.0, 1e-4, "pitch stiffness");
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
  /* the lift-to-drag ratio has a maximum (about 10, a 5.7 deg glide): a
   * shallower glide is impossible */
  plant_glide_t g;
  assert_int_equal(plant_glide_at_ballast(&M, -5 * DEG, -450e-6, &g), PLANT_ERANGE);
  assert_int_equal(plant_glide_at_ballast(&M, -6 * DEG, -450e-6, &g), PLANT_OK);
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
      cmocka_unit_test(test_figure11_maximum),
      cmocka_unit_test(test_table2),
      cmocka_unit_test(test_calibration_reproduces_file),
      cmocka_unit_test(test_polar_fit_recovers),
      cmocka_unit_test(test_trend_and_symmetry),
      cmocka_unit_test(test_slocum_graver),
      cmocka_unit_test(test_cycle_distance),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
