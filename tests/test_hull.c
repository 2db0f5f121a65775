/* Hull geometry, mass properties and hydrostatics of the HUG. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>

#include "test_support.h"

static plant_params_t P;
static plant_model_t M;

static int setup(void **state) {
  (void)state;
  load_model(HUG_FILE, &P, &M, 0);
  return 0;
}

static void test_hull_dimensions(void **state) {
  (void)state;
  /* Table 1: length 1.97 m, diameter 0.22 m */
  assert_abs(M.hull.length, 1.97, 1e-9, "length");
  double rmax = 0.0;
  for (int i = 0; i <= 1000; i++) {
    double r = plant_hull_radius(&P.hull, M.hull.length * i / 1000.0);
    if (r > rmax) rmax = r;
  }
  assert_abs(2.0 * rmax, 0.22, 1e-9, "diameter");
  assert_abs(M.hull.frontal_area, 3.14159265358979 * 0.11 * 0.11, 1e-9, "frontal area");
  /* closed at the nose, truncated at the thruster, zero outside */
  assert_abs(plant_hull_radius(&P.hull, 0.0), 0.0, 1e-12, "nose radius");
  assert_abs(plant_hull_radius(&P.hull, -0.1), 0.0, 0.0, "before the nose");
  assert_abs(plant_hull_radius(&P.hull, 2.5), 0.0, 0.0, "behind the tail");
  /* the envelope displaces Table 1's buoyancy: 50.6 kgf in 1000 kg/m^3 */
  assert_rel(M.hull.volume, 0.0506, 0.002, "envelope volume");
  assert_true(M.hull.x_cb > 0.3 * M.hull.length && M.hull.x_cb < 0.6 * M.hull.length);
  assert_true(M.hull.wetted_area > 0.8 && M.hull.wetted_area < 3.14159 * 0.22 * 1.97);
}

static void test_hull_continuity(void **state) {
  (void)state;
  /* the profile is continuous at the nose/body and body/tail joins */
  double ln = P.hull.a - P.hull.a_offset, lf = ln + P.hull.b, e = 1e-7;
  assert_abs(plant_hull_radius(&P.hull, ln - e), plant_hull_radius(&P.hull, ln + e), 1e-5,
             "nose join");
  assert_abs(plant_hull_radius(&P.hull, lf - e), plant_hull_radius(&P.hull, lf + e), 1e-6,
             "tail join");
  /* Myring's tail (eq. 2 corrected) closes at xi = l_f + c with slope -tan(theta) */
  plant_myring_t h = P.hull;
  h.c_offset = 0.0;
  double lt = h.a - h.a_offset + h.b + h.c;
  assert_abs(plant_hull_radius(&h, lt), 0.0, 1e-9, "tail closes");
  double slope = (plant_hull_radius(&h, lt) - plant_hull_radius(&h, lt - 1e-6)) / 1e-6;
  assert_abs(slope, -tan(h.theta), 1e-4, "tail end slope");
}

static void test_hull_volume_of_ellipsoid(void **state) {
  (void)state;
  /* n = 2 nose + nose-like tail: a cylinder with hemispherical-ish ends has an
   * analytic volume for the nose part: (2/3) pi r^2 a */
  plant_myring_t h = {.a = 0.5, .b = 1.0, .c = 0.5, .n = 2.0, .theta = 0.0, .d = 0.2};
  plant_hull_props_t hp;
  assert_int_equal(plant_hull_properties(&h, &hp), PLANT_OK);
  double r2 = 0.01, pi = 3.14159265358979323846;
  /* tail with theta = 0: r = d/2 (1 - 3 s^2/c^2 + 2 s^3/c^3); its volume is
   * pi int r^2 = pi r^2 c * 13/35 */
  double expect = pi * r2 * (2.0 / 3.0 * 0.5 + 1.0 + 13.0 / 35.0 * 0.5);
  assert_rel(hp.volume, expect, 1e-5, "analytic volume");
}

static void test_hull_invalid(void **state) {
  (void)state;
  plant_hull_props_t hp;
  plant_myring_t h = P.hull;
  h.d = -0.1;
  assert_int_equal(plant_hull_properties(&h, &hp), PLANT_EINVAL);
  h = P.hull;
  h.theta = 60 * DEG; /* the cubic tail would bulge beyond the cylinder */
  assert_int_equal(plant_hull_properties(&h, &hp), PLANT_EINVAL);
  h = P.hull;
  h.c_offset = h.c + 0.1;
  assert_int_equal(plant_hull_properties(&h, &hp), PLANT_EINVAL);
}

static void test_mass_table1(void **state) {
  (void)state;
  plant_mass_props_t mp;
  plant_mass_properties(&M, 0.0, 0.0, &mp);
  /* Table 1: weight 50.5 kgf, buoyancy 50.6 kgf (in 1000 kg/m^3 water) */
  assert_abs(mp.weight / PLANT_G, 50.5, 1e-9, "weight");
  assert_abs(mp.volume * 1000.0, 50.6, 0.01, "buoyancy at 1000 kg/m^3, kgf");
  /* trimmed: CG below CB, level */
  assert_true(mp.r_G[2] > 0.0);
  assert_abs(mp.r_G[0], mp.r_B[0], 1e-9, "level trim");
  /* neutral at the trim density */
  assert_abs(mp.buoyancy / PLANT_G, 50.5, 0.005, "neutral at the trim density");
}

static void test_mass_moves(void **state) {
  (void)state;
  plant_mass_props_t a, b, c;
  plant_mass_properties(&M, 0.0, 0.0, &a);
  plant_mass_properties(&M, 0.0, 0.05, &b);
  /* eq. 25: r_G moves by m_m dx / m (total mass, not m_s) */
  assert_abs(b.r_G[0] - a.r_G[0], P.moving.mass * 0.05 / a.mass, 1e-12, "CG shift");
  /* eq. 26: parallel axes; I_yy grows by m_m ((x+dx)^2 - x^2) about the origin */
  double x0 = P.moving.r[0];
  assert_abs(b.I_O[1][1] - a.I_O[1][1], P.moving.mass * ((x0 + 0.05) * (x0 + 0.05) - x0 * x0), 1e-9,
             "I_yy");
  assert_abs(b.I_O[0][2], b.I_O[2][0], 0.0, "symmetric");
  /* eq. 27: the bladder changes volume and moves the centre of buoyancy */
  plant_mass_properties(&M, 450e-6, 0.0, &c);
  assert_abs(c.volume - a.volume, 450e-6, 1e-12, "bladder volume");
  double expect_xb = 450e-6 * P.ballast_r[0] / c.volume;
  assert_abs(c.r_B[0], expect_xb, 1e-12, "r_B (eq. 27)");
  assert_abs(c.mass, a.mass, 0.0, "bladder keeps the mass");
}

/* Restoring forces in the closed form of Fossen (2011, eq. 4.6), which is
 * eq. 13-14 of the paper with its typos corrected:
 *  K = (yW - y_bB) c(th) c(ph) - (zW - z_bB) c(th) s(ph)
 *  M = -(zW - z_bB) s(th) - (xW - x_bB) c(th) c(ph)     [paper: c(th) s(ph)]
 *  N = (xW - x_bB) c(th) s(ph) + (yW - y_bB) s(th)      [paper: signs] */
static void test_hydrostatics_closed_form(void **state) {
  (void)state;
  plant_params_t p = P;
  p.fixed.r[0] = 0.013;
  p.fixed.r[1] = -0.004;
  p.ballast_r[0] = 0.2;
  p.ballast_r[1] = 0.01;
  plant_env_t env;
  plant_env_default(&env, p.trim_density);
  plant_model_t m;
  assert_int_equal(plant_init(&m, &p, &env, PLANT_OPT_NO_DAMPING), PLANT_OK);
  for (int k = 0; k < 50; k++) {
    double ph = -1.2 + 0.05 * k, th = 0.8 - 0.03 * k, ps = 0.1 * k;
    plant_state_t s;
    plant_state_init(&m, &s, 50.0, ph, th, ps, -300e-6 + 12e-6 * k, 0.02);
    plant_outputs_t o;
    plant_outputs(&m, &s, &o);
    const plant_mass_props_t *mp = &o.mp;
    double W = mp->weight, B = mp->buoyancy;
    const double *g = mp->r_G, *b = mp->r_B;
    double ex[6] = {
        -(W - B) * sin(th),
        (W - B) * cos(th) * sin(ph),
        (W - B) * cos(th) * cos(ph),
        (g[1] * W - b[1] * B) * cos(th) * cos(ph) - (g[2] * W - b[2] * B) * cos(th) * sin(ph),
        -(g[2] * W - b[2] * B) * sin(th) - (g[0] * W - b[0] * B) * cos(th) * cos(ph),
        (g[0] * W - b[0] * B) * cos(th) * sin(ph) + (g[1] * W - b[1] * B) * sin(th),
    };
    for (int i = 0; i < 6; i++)
      assert_abs(o.forces.hydrostatic[i], ex[i], 1e-9, "restoring term");
  }
}

static void test_helmbold(void **state) {
  (void)state;
  /* large aspect ratio tends to the 2 pi of thin-aerofoil theory (Lambda = 0) */
  assert_rel(plant_helmbold(1e6, 0.0), 2 * 3.14159265358979, 1e-5, "2 pi limit");
  /* AR 6, no sweep: 2 pi 6 / (2 + sqrt(40)) */
  assert_rel(plant_helmbold(6.0, 0.0), 2 * 3.14159265358979 * 6 / (2 + sqrt(40.0)), 1e-12, "AR 6");
  assert_true(plant_helmbold(6.0, 25 * DEG) < plant_helmbold(6.0, 0.0));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_hull_dimensions),
      cmocka_unit_test(test_hull_continuity),
      cmocka_unit_test(test_hull_volume_of_ellipsoid),
      cmocka_unit_test(test_hull_invalid),
      cmocka_unit_test(test_mass_table1),
      cmocka_unit_test(test_mass_moves),
      cmocka_unit_test(test_hydrostatics_closed_form),
      cmocka_unit_test(test_helmbold),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
