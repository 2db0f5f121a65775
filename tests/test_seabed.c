/* The seabed: the HUG's 35 deg dive onto a flat bed slides to rest against
 * Coulomb friction (never more than mu N along the bed), and lies on its
 * keel line at rest. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "test_support.h"

#define BED 50.0
#define DT 0.001

static plant_params_t P;

/* The HUG on its 35 deg dive (ballast -450 cm^3, the glide's shifter),
 * started at rest 5 m deep over a bed at BED. */
typedef struct {
  plant_model_t m;
  plant_state_t s;
  plant_cmd_t c;
  plant_glide_t g;
} flight_t;

static void dive(flight_t *f) {
  plant_model_t *m = &f->m;
  plant_state_t *s = &f->s;
  plant_glide_t *g = &f->g;
  plant_env_t env;
  plant_env_default(&env, P.trim_density);
  env.seabed = BED;
  assert_int_equal(plant_init(m, &P, &env, 0), PLANT_OK);
  assert_int_equal(plant_glide_at_ballast(m, -35.0 * DEG, -450e-6, g), PLANT_OK);
  plant_state_init(m, s, 5.0, 0.0, 0.0, 0.0, -450e-6, g->shifter);
  f->c = (plant_cmd_t){-450e-6, g->shifter, 0.0, 0.0};
}

/* The vertical (down) of NED in body axes: the last row of body to NED. */
static void down_in_body(const plant_outputs_t *o, double d[3]) {
  d[0] = -sin(o->pitch);
  d[1] = cos(o->pitch) * sin(o->roll);
  d[2] = cos(o->pitch) * cos(o->roll);
}

/* The contact force's horizontal magnitude and its (upward) normal. */
static void contact_ned(const plant_outputs_t *o, double *h, double *n) {
  const double *fb = o->forces.contact;
  double d[3];
  down_in_body(o, d);
  double fz = d[0] * fb[0] + d[1] * fb[1] + d[2] * fb[2];
  double f2 = fb[0] * fb[0] + fb[1] * fb[1] + fb[2] * fb[2] - fz * fz;
  *h = f2 > 0.0 ? sqrt(f2) : 0.0;
  *n = -fz;
}

/* The deepest point of the hull below the bed (> 0 below it), m: the
 * lowest point of each of 2000 sections along the length. */
static double deepest(const plant_model_t *m, const plant_state_t *s, const plant_outputs_t *o) {
  double d[3], worst = -1e9;
  down_in_body(o, d);
  double n = sqrt(d[1] * d[1] + d[2] * d[2]);
  for (int i = 0; i <= 2000; i++) {
    double xi = m->hull.length * i / 2000.0;
    double z = s->pos[2] + d[0] * (m->hull.x_cb - xi) + plant_hull_radius(&m->p.hull, xi) * n;
    if (z - BED > worst) worst = z - BED;
  }
  return worst;
}

/* The hull's axial drag and inertia along the bed: (m + m11) du/dt =
 * -(mu N + kd u^2), kd = -X_uu. */
typedef struct {
  double m_eff, kd;
} slide_t;

/* The hand calculation of a slide from speed v against a constant friction
 * force F = mu N_avg and the axial drag kd u^2 (integrating
 * m_eff u du / dx = -(F + kd u^2) from v to 0):
 *   d = m_eff / (2 kd) ln(1 + kd v^2 / F).
 * Assumptions: the hull slides along its axis (u is the speed along the
 * bed, no yaw), the friction's normal force is its mean over the slide
 * (mostly the net weight W - B, less what the pitching hull's lift and
 * rotation take), the wing's and tail's forces along the bed and the
 * slow pitching up are neglected. */
static double slide_distance(const slide_t *sl, double v, double friction) {
  return sl->m_eff / (2.0 * sl->kd) * log(1.0 + sl->kd * v * v / friction);
}

/* The dive: 0.95 m/s at 35 deg onto a 50 m bed.  The nose strikes,
 * the hull bounces once, and slides on its nose while the tail comes
 * down; from the last touchdown (the contact then unbroken) to rest the
 * distance is the hand calculation's within 20 %.  A bed that holds the
 * hull like glue (a damper along the bed unbounded by mu N: the hull
 * stopped from 0.953 to 0.03 m/s within 0.5 s, 892 N along the bed
 * against 4.4 N of net weight) fails both the bound, at every step, and
 * the distance by far. */
static void test_dive_slides_to_rest(void **state) {
  (void)state;
  static flight_t f;
  dive(&f);
  slide_t sl = {0.0, -f.m.X_uu};
  plant_outputs_t o;
  double t0 = -1.0, x0 = 0.0, y0 = 0.0, v0 = 0.0, peak_h = 0.0, peak_mun = 0.0;
  double ts = -1.0, xs = 0.0, ys = 0.0, vs = 0.0, impulse = 0.0, t_stop = -1.0;
  for (long i = 0; i < 200000 && t_stop < 0.0; i++) {
    assert_int_equal(plant_step(&f.m, &f.s, &f.c, DT), PLANT_OK);
    plant_outputs(&f.m, &f.s, &o);
    double h, n;
    contact_ned(&o, &h, &n);
    if (t0 < 0.0 && n > 0.0) {
      t0 = f.s.t;
      x0 = f.s.pos[0];
      y0 = f.s.pos[1];
      v0 = o.horizontal_speed;
      sl.m_eff = o.mp.mass + f.m.M_A[0][0];
    }
    if (t0 < 0.0) continue;
    /* on a flat bed the sum of the points' forces along it is at most mu
     * times the sum of their normal forces */
    if (h > P.contact_friction * n * (1.0 + 1e-9) + 1e-12)
      fail_msg("t %.3f s after touchdown: %.4g N along the bed over mu N = %.4g N", f.s.t - t0, h,
               P.contact_friction * n);
    if (h > peak_h) {
      peak_h = h;
      peak_mun = P.contact_friction * n;
    }
    if (!(n > 0.0)) { /* off the bed: the slide starts again at the next touchdown */
      ts = -1.0;
      continue;
    }
    if (ts < 0.0) {
      ts = f.s.t;
      xs = f.s.pos[0];
      ys = f.s.pos[1];
      vs = o.horizontal_speed;
      impulse = 0.0;
    }
    impulse += n * DT;
    if (o.horizontal_speed < 1e-3) t_stop = f.s.t;
  }
  assert_true(t0 > 0.0);
  if (!(t_stop > 0.0)) fail_msg("still sliding at %.2f m/s", o.horizontal_speed);
  double n_avg = impulse / (t_stop - ts + DT);
  double d = hypot(f.s.pos[0] - xs, f.s.pos[1] - ys);
  double hand = slide_distance(&sl, vs, P.contact_friction * n_avg);
  print_message("touchdown at %.4f m/s along the bed; peak force along the bed %.2f N "
                "(mu N %.2f N); last touchdown %.2f s later at %.4f m/s, %.3f m further on; "
                "slid %.3f m in %.2f s (mean N %.3f N), hand calculation %.3f m; "
                "%.3f m from the first touchdown in all\n",
                v0, peak_h, peak_mun, ts - t0, vs, hypot(xs - x0, ys - y0), d, t_stop - ts, n_avg,
                hand, hypot(f.s.pos[0] - x0, f.s.pos[1] - y0));
  assert_rel(d, hand, 0.2, "slide from the last touchdown, m");
}

/* 100 s after the slide: the hull lies on its keel line, the cylinder's
 * lowest generatrix along the flat bed (pitch 0, whatever the shifter's
 * moment, which the springs along the keel take with a tilt of a few
 * tenths of a degree), nothing of it more than 3 mm into the bed (the net
 * weight 4.4 N over the 2e4 N/m of the whole keel line is 0.2 mm; the tilt
 * adds the rest at the cylinder's ends).  Contact at the axis tips and the
 * mid-section alone rested at -7.9 deg, its forward cylinder 7.5 cm in. */
static void test_rests_on_keel(void **state) {
  (void)state;
  static flight_t f;
  dive(&f);
  for (long i = 0; i < 200000; i++)
    assert_int_equal(plant_step(&f.m, &f.s, &f.c, DT), PLANT_OK);
  plant_outputs_t o;
  plant_outputs(&f.m, &f.s, &o);
  double worst = deepest(&f.m, &f.s, &o);
  print_message("at rest: pitch %.3f deg, deepest point %.2f mm into the bed, speed %.2g m/s\n",
                o.pitch / DEG, worst * 1e3, o.speed);
  assert_abs(o.speed, 0.0, 1e-4, "speed at rest, m/s");
  assert_abs(o.pitch / DEG, 0.0, 0.5, "pitch at rest, deg");
  assert_abs(worst * 1e3, 0.0, 3.0, "deepest point into the bed, mm");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_dive_slides_to_rest),
      cmocka_unit_test(test_rests_on_keel),
  };
  char err[512];
  if (bench_vehicle_load(HUG_FILE, &P, NULL, err, sizeof err) != BENCH_VEHICLE_OK) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  return cmocka_run_group_tests(tests, NULL, NULL);
}
