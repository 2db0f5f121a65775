/* Stability from the vehicle's geometry: the HUG's lift, pitch and yaw
 * stiffness and damping come from its lifting surfaces (Helmbold lift
 * slopes, lifting-line induced drag and downwash) and the hull's Munk and
 * cross-flow terms; nothing assumes a moment slope.  The 35 deg glide is
 * stable (its modes printed), in the linear analysis and in the 6-DOF
 * model; without the tail fins it diverges; the turn at 10 deg of rudder
 * of the 6-DOF model is compared with the linear steady-turn analysis. */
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

static void print_modes(const char *what, const plant_modes_t *b) {
  printf("# %s:", what);
  for (int i = 0; i < 4; i++) {
    if (b->im[i] > 0.0 && i + 1 < 4) {
      double wn = hypot(b->re[i], b->im[i]);
      printf("  pair %.4f%+.4fi /s: period %.2f s, damping ratio %.3f", b->re[i], b->im[i],
             2.0 * 3.14159265358979323846 / b->im[i], -b->re[i] / wn);
      i++;
    } else {
      printf("  real %.4f /s (time constant %.2f s)", b->re[i], -1.0 / b->re[i]);
    }
  }
  printf("\n");
}

/* The steady 35 deg glide, diving (side -1) or climbing (+1), on model m. */
static void glide35(const plant_model_t *m, int side, plant_glide_t *g) {
  double bal = side < 0 ? m->p.ballast_min : m->p.ballast_max;
  assert_int_equal(plant_glide_at_ballast(m, side * 35.0 * DEG, bal, g), PLANT_OK);
}

/* s at the steady glide g, at depth 100 m, pitched by dtheta from it. */
static void at_glide(const plant_model_t *m, const plant_glide_t *g, double dtheta,
                     plant_state_t *s) {
  plant_state_init(m, s, 100.0, 0.0, g->pitch + dtheta, 0.0, g->ballast, g->shifter);
  s->nu[0] = g->speed * cos(g->alpha);
  s->nu[2] = g->speed * sin(g->alpha);
}

/* Largest |pitch - steady pitch| over [t0, t1] of a run from s (dt 10 ms). */
static double pitch_excursion(const plant_model_t *m, plant_state_t *s, const plant_glide_t *g,
                              double t0, double t1) {
  plant_cmd_t c = {g->ballast, g->shifter, 0.0, 0.0};
  double worst = 0.0;
  while (s->t < t1 - 1e-9) {
    assert_int_equal(plant_step(m, s, &c, 0.01), PLANT_OK);
    if (s->t < t0) continue;
    plant_outputs_t o;
    plant_outputs(m, s, &o);
    worst = fmax(worst, fabs(o.pitch - g->pitch));
  }
  return worst;
}

/* m: the model of the HUG's parameters edited into p, in its trim water. */
static void model_of(plant_model_t *m, const plant_params_t *p) {
  plant_env_t env;
  plant_env_default(&env, p->trim_density);
  assert_int_equal(plant_init(m, p, &env, 0), PLANT_OK);
}

static int all_stable(const plant_modes_t *b) {
  for (int i = 0; i < 4; i++)
    if (!(b->re[i] < 0.0)) return 0;
  return 1;
}

/* det of a 4x4 matrix by cofactors along the first row */
static double det3(double a, double b, double c, double d, double e, double f, double g, double h,
                   double i) {
  return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
}
static double det4(double A[4][4]) {
  double d = 0.0;
  for (int j = 0; j < 4; j++) {
    double m[9];
    int k = 0;
    for (int r = 1; r < 4; r++)
      for (int c = 0; c < 4; c++)
        if (c != j) m[k++] = A[r][c];
    d +=
        (j % 2 ? -1.0 : 1.0) * A[0][j] * det3(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]);
  }
  return d;
}

/* The eigenvalues are those of the system matrix: their sum is its trace,
 * their product its determinant. */
static void check_eigen(double A[4][4], const plant_modes_t *b) {
  double tr = A[0][0] + A[1][1] + A[2][2] + A[3][3], sum = 0.0, im = 0.0;
  double pr = 1.0, pi_ = 0.0; /* the complex product */
  for (int i = 0; i < 4; i++) {
    sum += b->re[i];
    im += b->im[i];
    double r = pr * b->re[i] - pi_ * b->im[i];
    pi_ = pr * b->im[i] + pi_ * b->re[i];
    pr = r;
  }
  assert_abs(sum, tr, 1e-9 * (1.0 + fabs(tr)), "sum of the eigenvalues = trace");
  assert_abs(im, 0.0, 1e-9, "conjugate pairs");
  double det = det4(A);
  assert_abs(pr, det, 1e-7 * (1.0 + fabs(det)), "product of the eigenvalues = det");
  assert_abs(pi_, 0.0, 1e-7 * (1.0 + fabs(det)), "real product");
}

static void test_glide_is_stable(void **state) {
  (void)state;
  for (int side = -1; side <= 1; side += 2) {
    plant_glide_t g;
    plant_glide_modes_t md;
    glide35(&M, side, &g);
    assert_int_equal(plant_glide_modes(&M, &g, &md), PLANT_OK);
    printf("# HUG %s at 35 deg (alpha %.3f deg, %.4f m/s)\n", side < 0 ? "dive" : "climb",
           g.alpha / DEG, g.speed);
    print_modes("longitudinal (u w q theta)", &md.lon);
    print_modes("lateral (v p r phi)", &md.lat);
    check_eigen(md.lon_a, &md.lon);
    check_eigen(md.lat_a, &md.lat);
    assert_true(all_stable(&md.lon));
    assert_true(all_stable(&md.lat));
    /* the 6-DOF model: 5 deg of pitch off the glide dies out, at the end as
     * the slowest longitudinal mode of the linear analysis says */
    plant_state_t s;
    at_glide(&M, &g, 5.0 * DEG, &s);
    double mid = pitch_excursion(&M, &s, &g, 100.0, 100.5);
    double late = pitch_excursion(&M, &s, &g, 150.0, 150.5);
    double tau = 50.0 / log(mid / late), tau_lin = -1.0 / md.lon.re[0];
    printf("# 5 deg pitch disturbance: %.5f deg at 100 s, %.6f deg at 150 s: decay time "
           "constant %.2f s (the slowest mode's %.2f s)\n",
           mid / DEG, late / DEG, tau, tau_lin);
    assert_true(late < 0.01 * DEG);
    assert_rel(tau, tau_lin, 0.1, "the 6-DOF decay against the slowest mode");
  }
}

/* The stability is the tail fins': without them the glide (trimmed again)
 * has an unstable mode, and the 6-DOF model departs from it. */
static void test_no_tail_fins_diverges(void **state) {
  (void)state;
  static plant_model_t m;
  plant_params_t p = P;
  p.tail_area = 0.0;
  model_of(&m, &p);
  plant_glide_t g;
  plant_glide_modes_t md;
  glide35(&m, -1, &g);
  assert_int_equal(plant_glide_modes(&m, &g, &md), PLANT_OK);
  print_modes("no tail fins, 35 deg dive, longitudinal", &md.lon);
  assert_true(md.lon.re[0] > 0.0);
  plant_state_t s;
  at_glide(&m, &g, 0.1 * DEG, &s);
  double grown = pitch_excursion(&m, &s, &g, 0.0, 120.0);
  printf("# no tail fins: 0.1 deg of pitch grows to %.1f deg within 120 s\n", grown / DEG);
  assert_true(grown > 5.0 * DEG);
}

/* The pitch stiffness is the surfaces' and the hull's sum: removing the
 * fins moves it by their lift slope times their arm, as lifting-surface
 * theory says (Helmbold slope, the wing's downwash), and by nothing more:
 * their lift at the aerodynamic centre is their whole moment (their added
 * mass adds no Munk moment: test_plate_moment_thin_airfoil). */
static void test_fins_stiffness_by_hand(void **state) {
  (void)state;
  static plant_model_t m;
  plant_params_t p = P;
  p.tail_area = 0.0;
  model_of(&m, &p);
  double h = 1e-5, L0, D0, M0, L1, D1, M1, l0, d0, m0, l1, d1, m1;
  plant_glide_coefficients(&M, -h, &L0, &D0, &M0);
  plant_glide_coefficients(&M, h, &L1, &D1, &M1);
  plant_glide_coefficients(&m, -h, &l0, &d0, &m0);
  plant_glide_coefficients(&m, h, &l1, &d1, &m1);
  double with = (M1 - M0) / (2 * h), without = (m1 - m0) / (2 * h);
  double ar_w = P.wing_span * P.wing_span / P.wing_area,
         ar_t = P.tail_span * P.tail_span / P.tail_area;
  double a_w = plant_helmbold(ar_w, P.wing_sweep), a_t = plant_helmbold(ar_t, P.tail_sweep);
  double deda = 2.0 * a_w / (3.14159265358979323846 * ar_w);
  /* fin lift per (m/s)^2 and radian, at x_t: moment x_t L (z down, lift up) */
  double fins = 0.5 * P.trim_density * P.tail_area * a_t * (1.0 - deda) * P.tail_r[0];
  printf("# pitch stiffness at alpha 0: %.3f N m/rad per (m/s)^2 with the fins, %.3f without; "
         "the fins by hand %.3f\n",
         with, without, fins);
  assert_rel(with - without, fins, 0.01, "the fins' share of the pitch stiffness");
  assert_true(with < 0.0 && without > 0.0);
}

/* The yaw stiffness is the rudder's against the hull's Munk moment:
 * removing the rudder moves it by the fin's side force times its arm
 * (Helmbold slope of its effective aspect ratio 2 span^2 / area, and its
 * profile drag's side component), and by nothing more (no Munk moment of
 * its own). */
static void test_rudder_yaw_stiffness_by_hand(void **state) {
  (void)state;
  static plant_model_t m;
  plant_params_t p = P;
  p.rudder_area = 0.0;
  model_of(&m, &p);
  double h = 1e-5, y0, n0, y1, n1, a0, b0, a1, b1;
  plant_sideslip_coefficients(&M, -h, &y0, &n0);
  plant_sideslip_coefficients(&M, h, &y1, &n1);
  plant_sideslip_coefficients(&m, -h, &a0, &b0);
  plant_sideslip_coefficients(&m, h, &a1, &b1);
  double with = (n1 - n0) / (2 * h), without = (b1 - b0) / (2 * h);
  double ar = 2.0 * P.rudder_span * P.rudder_span / P.rudder_area;
  double a_r = plant_helmbold(ar, P.rudder_sweep);
  double fin = -0.5 * P.trim_density * P.rudder_area * (a_r + P.rudder_cd0) * P.rudder_r[0];
  printf("# yaw stiffness at beta 0: %.3f N m/rad per (m/s)^2 with the rudder, %.3f without; "
         "the rudder by hand %.3f (margin over the hull's Munk moment %.0f %%)\n",
         with, without, fin, 100.0 * with / -without);
  assert_rel(with - without, fin, 0.01, "the rudder's share of the yaw stiffness");
  assert_true(with > 0.0 && without < 0.0); /* stable with the rudder only */
}

/* The flow's force on the body moving at nu (level, deep, no current) as
 * the 6-DOF model has it: M nu_dot less the forces that are not the
 * flow's, i.e. the hydrodynamic forces less C_RB(nu) nu (0 when the rates
 * are) and the Munk and Coriolis terms C_A(nu) nu. */
static void flow_6dof(const plant_model_t *m, const double nu[6], double f[6]) {
  plant_state_t s;
  plant_state_init(m, &s, 100.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  for (int i = 0; i < 6; i++)
    s.nu[i] = nu[i];
  plant_outputs_t o;
  plant_outputs(m, &s, &o);
  const double mass = o.mp.mass, *r = o.mp.r_G;
  double S[3][3] = {{0, -r[2], r[1]}, {r[2], 0, -r[0]}, {-r[1], r[0], 0}}, Mt[6][6];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      Mt[i][j] = (i == j ? mass : 0.0) + m->M_A[i][j];
      Mt[i][3 + j] = -mass * S[i][j] + m->M_A[i][3 + j];
      Mt[3 + i][j] = mass * S[i][j] + m->M_A[3 + i][j];
      Mt[3 + i][3 + j] = o.mp.I_O[i][j] + m->M_A[3 + i][3 + j];
    }
  for (int i = 0; i < 6; i++) {
    double mnd = 0.0;
    for (int j = 0; j < 6; j++)
      mnd += Mt[i][j] * o.nu_dot[j];
    f[i] = mnd - (o.forces.total[i] - o.forces.hydrodynamic[i]);
  }
}

/* m: the HUG's hull without its lifting surfaces, its parameters in p. */
static void hull_alone(plant_model_t *m, plant_params_t *p) {
  *p = P;
  p->wing_area = p->tail_area = p->rudder_area = 0.0;
  model_of(m, p);
}

/* One lifting surface's share of the flow's force: the model with it less
 * the hull alone, at unit speed along (cos a, sin a, 0) in the plane
 * (yaw: 1, sideslip a; else the vertical plane, angle of attack a),
 * through the 6-DOF model (six) or the glide analysis (plant_glide_* ). */
static void surface_share(const plant_model_t *with, const plant_model_t *hull, int yaw, int six,
                          double a, double f[6]) {
  double dir[6] = {cos(a), yaw ? sin(a) : 0.0, yaw ? 0.0 : sin(a), 0.0, 0.0, 0.0}, f1[6], f0[6];
  if (six) {
    flow_6dof(with, dir, f1);
    flow_6dof(hull, dir, f0);
  } else {
    const plant_model_t *ms[2] = {with, hull};
    double *fs[2] = {f1, f0};
    for (int k = 0; k < 2; k++) {
      double L, D, Mo;
      memset(fs[k], 0, 6 * sizeof(double));
      if (yaw) {
        plant_sideslip_coefficients(ms[k], a, &fs[k][1], &fs[k][5]);
        continue;
      }
      plant_glide_coefficients(ms[k], a, &L, &D, &Mo);
      fs[k][0] = L * sin(a) - D * cos(a);
      fs[k][2] = -L * cos(a) - D * sin(a);
      fs[k][4] = Mo;
    }
  }
  for (int i = 0; i < 6; i++)
    f[i] = f1[i] - f0[i];
}

/* A lone flat plate against thin-airfoil theory: in potential flow its
 * moment about the mid-chord is that of its normal force at the quarter
 * chord, the lift slope the model's own (1/2 rho S a per (m/s)^2, plus the
 * profile drag's normal part); Blasius' theorem gives the same moment
 * with and without circulation, so the plate's added mass must add no
 * Munk moment (m33 - m11) u w of its own to it.  Each of the HUG's
 * surfaces alone on the hull, at small angles of attack and sideslip, in
 * the 6-DOF model and in the glide analysis. */
static void test_plate_moment_thin_airfoil(void **state) {
  (void)state;
  static plant_model_t hull, with;
  plant_params_t p0;
  hull_alone(&hull, &p0);
  const char *names[3] = {"wing", "tail fins", "rudder"};
  for (int k = 0; k < 3; k++) {
    plant_params_t p = p0;
    double area, span, x, a, cd0;
    if (k == 0) {
      p.wing_area = area = P.wing_area;
      span = P.wing_span;
      x = P.wing_r[0];
    } else if (k == 1) {
      p.tail_area = area = P.tail_area;
      span = P.tail_span;
      x = P.tail_r[0];
    } else {
      p.rudder_area = area = P.rudder_area;
      span = P.rudder_span;
      x = P.rudder_r[0];
    }
    model_of(&with, &p);
    a = k == 0 ? with.wing_cl1 : (k == 1 ? with.tail_cl1 : with.rudder_cl1);
    cd0 = k == 0 ? P.wing_cd0 : (k == 1 ? P.tail_cd0 : P.rudder_cd0);
    double c = area / span, x_mid = x - 0.25 * c, h = 1e-4;
    /* the normal force (z down in pitch, y in yaw) per radian and (m/s)^2 */
    double fn = -0.5 * P.trim_density * area * (a + cd0);
    for (int six = 0; six <= 1; six++) {
      double fp[6], fm[6];
      surface_share(&with, &hull, k == 2, six, h, fp);
      surface_share(&with, &hull, k == 2, six, -h, fm);
      int n = k < 2 ? 2 : 1, mo = k < 2 ? 4 : 5;
      double dF = (fp[n] - fm[n]) / (2 * h), dM = (fp[mo] - fm[mo]) / (2 * h);
      /* about the mid-chord: pitch M_mid = M_O + x_mid Z, yaw N_mid = N_O - x_mid Y */
      double dM_mid = k < 2 ? dM + x_mid * dF : dM - x_mid * dF;
      double want = (k < 2 ? -1.0 : 1.0) * 0.25 * c * dF;
      double munk = P.trim_density * 3.14159265358979323846 * 0.25 * c * c * span;
      printf("# %s alone (%s): normal force %.3f N/rad per (m/s)^2 (thin airfoil %.3f), moment "
             "about the mid-chord %.4f N m/rad (normal force at c/4: %.4f; its plate's Munk "
             "moment would add %.4f)\n",
             names[k], six ? "6-DOF" : "glide analysis", dF, fn, dM_mid, want,
             (k < 2 ? 1.0 : -1.0) * munk);
      assert_rel(dF, fn, 1e-3, "the plate's normal force slope");
      assert_abs(dM_mid, want, 1e-3 * fabs(want), "the plate's moment about its mid-chord");
    }
  }
}

/* Roll damping of the wing and of the tail fins by strip theory: a roll
 * rate p meets each strip at y with w = p y, so at unit forward speed the
 * rolling moment is -1/2 rho (a + cd0) c p integral y^2 dy over the span,
 * -1/2 rho (a + cd0) S b^2 / 12 per rad/s (a the model's lift slope; C_RB
 * and the hull's terms are the same with and without the pair). */
static void test_roll_damping_strip_theory(void **state) {
  (void)state;
  static plant_model_t hull, with;
  plant_params_t p0;
  hull_alone(&hull, &p0);
  for (int k = 0; k < 2; k++) {
    plant_params_t p = p0;
    double area = k ? P.tail_area : P.wing_area, b = k ? P.tail_span : P.wing_span;
    if (k)
      p.tail_area = area;
    else
      p.wing_area = area;
    model_of(&with, &p);
    double a = k ? with.tail_cl1 : with.wing_cl1, cd0 = k ? P.tail_cd0 : P.wing_cd0, h = 1e-4;
    double np[6] = {1.0, 0.0, 0.0, h, 0.0, 0.0}, nm[6] = {1.0, 0.0, 0.0, -h, 0.0, 0.0};
    double f1[6], f0[6], g1[6], g0[6];
    flow_6dof(&with, np, f1);
    flow_6dof(&hull, np, f0);
    flow_6dof(&with, nm, g1);
    flow_6dof(&hull, nm, g0);
    double Kp = ((f1[3] - f0[3]) - (g1[3] - g0[3])) / (2 * h);
    double want = -0.5 * P.trim_density * (a + cd0) * area * b * b / 12.0;
    printf("# %s roll damping: %.4f N m s/rad at 1 m/s (strip theory %.4f)\n",
           k ? "tail fins" : "wing", Kp, want);
    assert_rel(Kp, want, 1e-3, "roll damping of the pair");
  }
}

/* The rudder's added mass: a flat plate, rho pi c^2 / 4 per metre of its
 * span, whose strip at height z (its span centred on the position's z)
 * moves sideways at v + x r - z p: the integral of that velocity's square
 * gives the sway mass, the roll inertia m (z^2 + s^2 / 12) about the body
 * axis and the sway-roll, roll-yaw and sway-yaw couplings. */
static void test_rudder_added_mass(void **state) {
  (void)state;
  static plant_model_t none;
  plant_params_t p = P;
  p.rudder_area = 0.0;
  model_of(&none, &p);
  double c = P.rudder_area / P.rudder_span, s = P.rudder_span, x = P.rudder_r[0], z = P.rudder_r[2];
  double mr = P.trim_density * 3.14159265358979323846 * 0.25 * c * c * s;
  double J[6] = {0.0, 1.0, 0.0, -z, 0.0, x}, own[6][6] = {{0}};
  own[3][3] = mr * s * s / 12.0; /* about the plate's own mid-span */
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      double want = mr * J[i] * J[j] + own[i][j], got = M.M_A[i][j] - none.M_A[i][j];
      if (i == 3 && j == 3)
        printf("# rudder's added roll inertia %.4f kg m^2 (by hand %.4f); sway-roll %.4f kg m "
               "(%.4f), roll-yaw %.4f kg m^2 (%.4f)\n",
               got, want, M.M_A[1][3] - none.M_A[1][3], mr * J[1] * J[3],
               M.M_A[3][5] - none.M_A[3][5], mr * J[3] * J[5]);
      assert_abs(got, want, 1e-9 * (1.0 + fabs(want)), "the rudder's added mass");
    }
}

/* The 6-DOF model's steady turn in the 35 deg dive at rudder delta: its
 * heading rate (rad/s) and radius over the ground (m), over 120..180 s. */
static void turn_6dof(const plant_glide_t *g, double delta, double *rate, double *radius) {
  plant_state_t s;
  at_glide(&M, g, 0.0, &s);
  plant_cmd_t c = {g->ballast, g->shifter, delta, 0.0};
  const double pi = 3.14159265358979323846, t0 = 120.0, t1 = 180.0;
  double turned = 0.0, prev = 0.0, vh = 0.0, n = 0.0;
  while (s.t < t1 - 1e-9) {
    assert_int_equal(plant_step(&M, &s, &c, 0.01), PLANT_OK);
    plant_outputs_t o;
    plant_outputs(&M, &s, &o);
    if (s.t >= t0) {
      double d = o.yaw - prev; /* unwrapped */
      if (d > pi) d -= 2 * pi;
      if (d < -pi) d += 2 * pi;
      turned += d;
      vh += o.horizontal_speed;
      n += 1.0;
    }
    prev = o.yaw;
  }
  *rate = turned / (t1 - t0);
  *radius = (vh / n) / fabs(*rate);
}

/* The turn in the 35 deg dive: the 6-DOF model against the linear
 * steady-turn analysis (plant_glide_modes), which it must meet for a small
 * rudder angle; at 10 deg the printed figures are the note's. */
static void test_turn_radius(void **state) {
  (void)state;
  plant_glide_t g;
  plant_glide_modes_t md;
  glide35(&M, -1, &g);
  assert_int_equal(plant_glide_modes(&M, &g, &md), PLANT_OK);
  const double deltas[2] = {1.0 * DEG, 10.0 * DEG};
  for (int i = 0; i < 2; i++) {
    double rate_lin = md.yaw_rate_per_rudder * deltas[i], r_lin = g.horizontal / fabs(rate_lin);
    double rate, r;
    turn_6dof(&g, deltas[i], &rate, &r);
    printf("# %.0f deg of rudder, 35 deg dive: 6-DOF heading rate %.3f deg/s, radius %.2f m "
           "(%.2f body lengths); linear steady turn %.3f deg/s, %.2f m\n",
           deltas[i] / DEG, rate / DEG, r, r / M.hull.length, rate_lin / DEG, r_lin);
    assert_true(rate > 0.0 && rate_lin > 0.0); /* starboard rudder, starboard turn */
    if (i == 0)
      assert_rel(rate, rate_lin, 0.05, "small-rudder turn rate against the analysis");
    else
      assert_rel(r, r_lin, 0.35, "10 deg turn radius against the linear analysis");
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_glide_is_stable),
      cmocka_unit_test(test_no_tail_fins_diverges),
      cmocka_unit_test(test_fins_stiffness_by_hand),
      cmocka_unit_test(test_rudder_yaw_stiffness_by_hand),
      cmocka_unit_test(test_turn_radius),
      cmocka_unit_test(test_plate_moment_thin_airfoil),
      cmocka_unit_test(test_roll_damping_strip_theory),
      cmocka_unit_test(test_rudder_added_mass),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
