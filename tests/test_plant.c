/* 6-DOF behaviour of the HUG model: steady glide from rest, thruster-only
 * speed (Figure 19), invariants, surface and seabed, currents, bad input. */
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

/* The HUG in trim water with a current that turns with depth. */
static void model_in_current(plant_model_t *m) {
  plant_env_t env;
  plant_env_default(&env, P.trim_density);
  env.n_current = 2;
  env.current[0] = (plant_current_point_t){0.0, 0.1, 0.0};
  env.current[1] = (plant_current_point_t){100.0, 0.05, 0.02};
  assert_int_equal(plant_init(m, &P, &env, 0), PLANT_OK);
}

static void run(const plant_model_t *m, plant_state_t *s, const plant_cmd_t *c, double seconds) {
  long n = lround(seconds / 0.001);
  for (long i = 0; i < n; i++)
    assert_int_equal(plant_step(m, s, c, 0.001), PLANT_OK);
}

/* ballast volume at which weight equals buoyancy */
static double neutral_ballast(const plant_model_t *m) {
  plant_mass_props_t a;
  plant_mass_properties(m, 0.0, 0.0, &a);
  return (a.weight - a.buoyancy) / (m->env.density * m->env.gravity);
}

/* The HUG neutrally buoyant and level at 50 m, from rest, for seconds at rpm. */
static void fly_level(double rpm, double seconds, plant_state_t *s) {
  double b = neutral_ballast(&M);
  plant_state_init(&M, s, 50.0, 0.0, 0.0, 0.0, b, 0.0);
  plant_cmd_t c = {b, 0.0, 0.0, rpm};
  run(&M, s, &c, seconds);
}

static void test_settles_on_steady_glide(void **state) {
  (void)state;
  for (int k = 0; k < 2; k++) {
    double zeta = (k ? 30.0 : 35.0) * DEG;
    plant_glide_t g;
    assert_int_equal(plant_glide_at_ballast(&M, -zeta, -450e-6, &g), PLANT_OK);
    plant_state_t s;
    plant_state_init(&M, &s, 5.0, 0.0, 0.0, 0.0, -450e-6, g.shifter);
    plant_cmd_t c = {-450e-6, g.shifter, 0.0, 0.0};
    run(&M, &s, &c, 400.0);
    plant_outputs_t o;
    plant_outputs(&M, &s, &o);
    assert_rel(o.speed, g.speed, 0.01, "speed");
    assert_rel(o.horizontal_speed, g.horizontal, 0.01, "horizontal speed");
    assert_abs(o.path_angle / DEG, g.path_angle / DEG, 0.1, "path angle, deg");
    assert_abs(o.alpha / DEG, g.alpha / DEG, 0.1, "angle of attack, deg");
    assert_abs(o.pitch / DEG, g.pitch / DEG, 0.1, "pitch, deg");
    assert_abs(o.roll / DEG, 0.0, 1e-6, "roll");
  }
}

/* Figure 19: thruster only at 500 rpm (25 % of 2000), level at depth. */
static void test_thruster_500rpm(void **state) {
  (void)state;
  double b = neutral_ballast(&M);
  plant_state_t s;
  plant_state_init(&M, &s, 50.0, 0.0, 0.0, 0.0, b, 0.0);
  plant_cmd_t c = {b, 0.0, 0.0, 500.0};
  double t90 = -1.0;
  for (long i = 0; i < 400000; i++) {
    assert_int_equal(plant_step(&M, &s, &c, 0.001), PLANT_OK);
    if (t90 < 0 && s.nu[0] >= 0.9 * 0.46) t90 = s.t;
  }
  plant_outputs_t o;
  plant_outputs(&M, &s, &o);
  assert_rel(o.speed, 0.46, 0.005, "terminal speed at 500 rpm"); /* the fit */
  /* the rudder's drag, 0.2 m above the axis, trims the nose up a little */
  assert_abs(o.depth, 50.0, 1.0, "level flight");
  /* The paper reports 0.46 m/s "after 10 s".  With the drag that Table 2
   * implies (cd_axial ~ 0.09) and 53 kg of mass and surge added mass, the
   * quadratic-drag time constant m V / T is tens of seconds: 90 % takes
   * 35 s (the thrust, twice the final at rest, falls with the speed). */
  printf("# thruster 500 rpm: terminal %.4f m/s, 90 %% reached after %.1f s (paper: 10 s)\n",
         o.speed, t90);
  assert_true(t90 > 10.0);
}

/* The open-water curve against its source: the Wageningen B3-50 at
 * P/D = 1.0 (Oosterveld & van Oossanen 1975's polynomials, evaluated by
 * hand at J = 0, 0.5 and 0.6), which the file's quadratics fit within
 * 0.004 in K_T and 0.0002 in K_Q; T = rho n^2 D^4 K_T and the roll torque
 * -rho n^2 D^5 K_Q, J = u (1 - w) / (n D). */
static void test_thruster_open_water(void **state) {
  (void)state;
  const double J[3] = {0.0, 0.5, 0.6};
  const double kt_b3[3] = {0.4057, 0.2451, 0.2057}, kq_b3[3] = {0.05964, 0.03863, 0.03340};
  double n = 500.0 / 60.0, D = P.thruster_diameter, rho = M.env.density;
  assert_true(D > 0.05 && D < 0.11); /* a propeller that fits the 0.22 m hull's stern */
  for (int i = 0; i < 3; i++) {
    plant_state_t s;
    plant_state_init(&M, &s, 50.0, 0.0, 0.0, 0.0, neutral_ballast(&M), 0.0);
    s.rpm = 500.0;
    s.nu[0] = J[i] * n * D / (1.0 - P.thruster_wake);
    plant_outputs_t o;
    plant_outputs(&M, &s, &o);
    double T = rho * n * n * pow(D, 4) * kt_b3[i], Q = rho * n * n * pow(D, 5) * kq_b3[i];
    assert_abs(o.forces.thruster[0], T, 0.004 * rho * n * n * pow(D, 4), "thrust against B3-50");
    assert_abs(-o.forces.thruster[3], Q, 0.0002 * rho * n * n * pow(D, 5), "torque against B3-50");
  }
  /* thrust falls with the advance ratio: half of the bollard pull at
   * Figure 19's 0.46 m/s, none at the 35 deg glide's 0.95 m/s, where
   * J = 0.95 x 0.9 / (n D) = 1.28 is past the curve's zero thrust (1.08) */
  plant_state_t s;
  plant_state_init(&M, &s, 50.0, 0.0, 0.0, 0.0, neutral_ballast(&M), 0.0);
  s.rpm = 500.0;
  plant_outputs_t o0, o1, o2;
  plant_outputs(&M, &s, &o0);
  s.nu[0] = 0.46;
  plant_outputs(&M, &s, &o1);
  s.nu[0] = 0.95;
  plant_outputs(&M, &s, &o2);
  assert_abs(o1.forces.thruster[0] / o0.forces.thruster[0], 0.50, 0.05, "T(0.46 m/s) / T(0)");
  assert_abs(o2.forces.thruster[0], 0.0, 1e-3, "thrust at 0.95 m/s");
}

/* The propeller's reaction torque rolls the vehicle to port (a
 * right-handed propeller) until the hydrostatic roll stiffness
 * W z_G - B z_B (2.9 N m/rad) holds it: sin(phi) = -Q / (W z_G - B z_B). */
static void test_thruster_torque_rolls(void **state) {
  (void)state;
  plant_state_t s;
  fly_level(2000.0, 200.0, &s);
  plant_outputs_t o;
  plant_outputs(&M, &s, &o);
  double k = o.mp.weight * o.mp.r_G[2] - o.mp.buoyancy * o.mp.r_B[2];
  assert_abs(k, 2.9, 0.1, "roll stiffness, N m/rad");
  double Q = -o.forces.thruster[3];
  assert_true(Q > 0.05); /* rho n^2 D^5 K_Q(0.62) = 0.123 N m at 1.84 m/s */
  double phi = asin(-Q / k);
  printf("# thruster 2000 rpm: %.3f m/s, torque %.4f N m, roll %.3f deg (Q / k: %.3f deg)\n",
         o.speed, Q, o.roll / DEG, phi / DEG);
  assert_rel(o.roll, phi, 0.05, "steady roll against Q / roll stiffness");
}

/* Hybrid mode at 500 rpm in the 35 deg dive: the glide's 0.95 m/s through
 * the water is past the propeller's zero thrust at 500 rpm (its pitch
 * speed P n is 0.67 m/s), so the thruster adds nothing and the vehicle
 * flies the glide (T = kt n|n| gave 0.867 m/s horizontal). */
static void test_hybrid_500rpm(void **state) {
  (void)state;
  plant_glide_t g;
  assert_int_equal(plant_glide_at_ballast(&M, -35.0 * DEG, -450e-6, &g), PLANT_OK);
  plant_state_t s;
  plant_state_init(&M, &s, 5.0, 0.0, 0.0, 0.0, -450e-6, g.shifter);
  plant_cmd_t c = {-450e-6, g.shifter, 0.0, 500.0};
  run(&M, &s, &c, 250.0);
  plant_outputs_t o;
  plant_outputs(&M, &s, &o);
  printf("# hybrid 35 deg, 500 rpm: %.4f m/s horizontal (glide %.4f)\n", o.horizontal_speed,
         g.horizontal);
  assert_rel(o.horizontal_speed, g.horizontal, 0.01, "horizontal speed");
}

static void test_rest_stays_at_rest(void **state) {
  (void)state;
  plant_state_t s;
  fly_level(0.0, 100.0, &s);
  double drift =
      sqrt(s.pos[0] * s.pos[0] + s.pos[1] * s.pos[1] + (s.pos[2] - 50.0) * (s.pos[2] - 50.0));
  if (!(drift < 1e-3)) fail_msg("drift %.3g m in 100 s", drift);
}

static void test_energy_conserved(void **state) {
  (void)state;
  plant_model_t m;
  plant_env_t env;
  plant_env_default(&env, P.trim_density);
  assert_int_equal(plant_init(&m, &P, &env, PLANT_OPT_NO_DAMPING | PLANT_OPT_NO_SURFACE), PLANT_OK);
  plant_state_t s;
  plant_state_init(&m, &s, 50.0, 0.2, -0.3, 1.0, -200e-6, 0.02);
  double nu0[6] = {1.0, 0.1, 0.2, 0.1, 0.05, 0.1};
  memcpy(s.nu, nu0, sizeof nu0);
  plant_cmd_t c = {-200e-6, 0.02, 0.0, 0.0};
  double e0 = plant_energy(&m, &s);
  plant_state_t k0 = s;
  memset(k0.nu, 0, sizeof k0.nu);
  double ke0 = e0 - plant_energy(&m, &k0);
  run(&m, &s, &c, 10.0);
  double e1 = plant_energy(&m, &s);
  double rel = fabs(e1 - e0) / fabs(e0);
  if (!(rel < 1e-6)) fail_msg("energy drift %.3g relative (E0 %.6g J, KE0 %.6g J)", rel, e0, ke0);
  /* and the motion was not trivial */
  assert_true(fabs(s.pos[2] - 50.0) > 0.1);
}

static void test_rudder_turns_starboard(void **state) {
  (void)state;
  double b = neutral_ballast(&M);
  plant_state_t s;
  plant_state_init(&M, &s, 30.0, 0.0, 0.0, 0.0, b, 0.0);
  plant_cmd_t c = {b, 0.0, 0.0, 1000.0};
  run(&M, &s, &c, 60.0);
  plant_outputs_t o0, o1;
  plant_outputs(&M, &s, &o0);
  c.rudder = 10.0 * DEG;
  run(&M, &s, &c, 20.0);
  plant_outputs(&M, &s, &o1);
  assert_true(s.nu[5] > 0.0); /* yaw rate to starboard */
  double dpsi = o1.yaw - o0.yaw;
  if (dpsi < -3.14159) dpsi += 2 * 3.14159265358979;
  assert_true(dpsi > 10.0 * DEG);
  /* and to port for a negative step */
  c.rudder = -10.0 * DEG;
  run(&M, &s, &c, 30.0);
  assert_true(s.nu[5] < 0.0);
}

static void test_dive_climb_mirror(void **state) {
  (void)state;
  plant_glide_t gd, gu;
  assert_int_equal(plant_glide_at_ballast(&M, -35 * DEG, -450e-6, &gd), PLANT_OK);
  assert_int_equal(plant_glide_at_ballast(&M, 35 * DEG, 450e-6, &gu), PLANT_OK);
  plant_state_t d, u;
  plant_state_init(&M, &d, 100.0, 0.0, 0.0, 0.0, -450e-6, gd.shifter);
  plant_state_init(&M, &u, 300.0, 0.0, 0.0, 0.0, 450e-6, gu.shifter);
  plant_cmd_t cd = {-450e-6, gd.shifter, 0, 0}, cu = {450e-6, gu.shifter, 0, 0};
  /* 300 s: the slowest longitudinal mode's time constant is ~20 s, and
   * differs between dive and climb by the rudder's drag above the axis */
  run(&M, &d, &cd, 300.0);
  run(&M, &u, &cu, 300.0);
  plant_outputs_t od, ou;
  plant_outputs(&M, &d, &od);
  plant_outputs(&M, &u, &ou);
  assert_rel(ou.speed, od.speed, 1e-3, "speed");
  assert_abs(ou.path_angle, -od.path_angle, 1e-3 * DEG, "path angle");
  assert_abs(ou.pitch, -od.pitch, 1e-3 * DEG, "pitch");
  /* transients are close but not exact mirrors: the CG below the CB couples
   * surge and pitch (the m z_G terms of M_RB) the same way up and down */
  assert_rel(300.0 - u.pos[2], d.pos[2] - 100.0, 0.01, "depth change");
}

static void test_buoyant_floats_heavy_sinks(void **state) {
  (void)state;
  plant_state_t s;
  plant_state_init(&M, &s, 20.0, 0.0, 0.0, 0.0, 450e-6, 0.0);
  plant_cmd_t c = {450e-6, 0.0, 0.0, 0.0};
  double shallowest = 20.0;
  for (long i = 0; i < 600000; i++) {
    assert_int_equal(plant_step(&M, &s, &c, 0.001), PLANT_OK);
    if (s.pos[2] < shallowest) shallowest = s.pos[2];
  }
  plant_outputs_t o;
  plant_outputs(&M, &s, &o);
  /* floats at the surface: slightly emerged, at rest, never out of the water */
  assert_true(o.submerged < 1.0 && o.submerged > 0.95);
  assert_abs(o.vertical_speed, 0.0, 1e-3, "at rest on the surface");
  assert_true(s.pos[2] < 0.11 && s.pos[2] > -0.11);
  assert_true(shallowest > -0.11); /* never jumps out */
  plant_mass_props_t mp = o.mp;
  assert_rel(o.submerged * mp.buoyancy, mp.weight, 1e-3, "floats at W = B_submerged");

  plant_state_init(&M, &s, 20.0, 0.0, 0.0, 0.0, -450e-6, 0.0);
  c.ballast = -450e-6;
  run(&M, &s, &c, 30.0);
  assert_true(s.pos[2] > 22.0);
  assert_true(s.nu[2] > 0.05 || s.nu[0] > 0.05);
}

static void test_seabed(void **state) {
  (void)state;
  plant_model_t m;
  plant_env_t env;
  plant_env_default(&env, P.trim_density);
  env.seabed = 30.0;
  assert_int_equal(plant_init(&m, &P, &env, 0), PLANT_OK);
  plant_state_t s;
  plant_state_init(&m, &s, 20.0, 0.0, 0.0, 0.0, -450e-6, 0.0);
  plant_cmd_t c = {-450e-6, 0.0, 0.0, 0.0};
  /* untrimmed, the wings glide it down at a shallow angle: 600 s to reach
   * the seabed 10 m below and come to rest on it */
  run(&m, &s, &c, 600.0);
  plant_outputs_t o;
  plant_outputs(&m, &s, &o);
  assert_abs(o.altitude, 30.0 - s.pos[2], 1e-12, "altitude");
  if (!(o.altitude > m.r_max - 0.01 && o.altitude < m.r_max + 0.01))
    fail_msg("resting altitude %.4f m, the hull's radius %.4f m (pitch %.2f deg)", o.altitude,
             m.r_max, o.pitch / DEG);
  assert_abs(o.vertical_speed, 0.0, 1e-3, "resting on the seabed");
}

static void test_current_carries(void **state) {
  (void)state;
  plant_model_t m;
  plant_env_t env;
  plant_env_default(&env, P.trim_density);
  env.n_current = 1;
  env.current[0] = (plant_current_point_t){0.0, 0.0, 0.3};
  assert_int_equal(plant_init(&m, &P, &env, 0), PLANT_OK);
  double b = neutral_ballast(&m);
  plant_state_t s;
  plant_state_init(&m, &s, 50.0, 0.0, 0.0, 0.0, b, 0.0);
  plant_cmd_t c = {b, 0.0, 0.0, 0.0};
  plant_outputs_t o, o1;
  run(&m, &s, &c, 150.0);
  plant_outputs(&m, &s, &o1);
  run(&m, &s, &c, 150.0);
  plant_outputs(&m, &s, &o);
  /* forces act on the water-relative velocity: the vehicle is carried east
   * and weathervanes into the current (the fin); its relative speed then
   * decays slowly under the small quadratic surge drag */
  assert_true(o.vel_ned[1] > 0.25 && o.vel_ned[1] < 0.3);
  assert_true(o.speed < 0.1 && o.speed < o1.speed);
  assert_abs(o.depth, 50.0, 0.5, "stays at depth");
}

static void test_deterministic(void **state) {
  (void)state;
  plant_state_t a, b;
  plant_state_init(&M, &a, 10.0, 0.0, 0.0, 0.0, -450e-6, 0.01);
  b = a;
  plant_cmd_t c = {-450e-6, 0.01, 5 * DEG, 700.0};
  run(&M, &a, &c, 20.0);
  run(&M, &b, &c, 20.0);
  assert_memory_equal(&a, &b, sizeof a);
}

/* The step's two ways through the mass matrix agree: the one every vehicle
 * takes (added mass in the pattern both methods give it: products over that
 * pattern, the inverse through the Schur complement of the diagonal block)
 * and the general one (dense products, the inverse from a Cholesky factor),
 * submerged in a current with rudder and thrust, and at the surface. */
static void test_step_paths_agree(void **state) {
  (void)state;
  static plant_model_t m, g;
  model_in_current(&m);
  assert_int_equal(m.M_A_sparse, 1);
  g = m;
  g.M_A_sparse = 0; /* the general path, with the same matrices */
  for (int k = 0; k < 2; k++) {
    plant_state_t a, b;
    plant_state_init(&m, &a, k ? 0.05 : 20.0, 0.0, k ? 0.0 : -30 * DEG, 0.3, k ? 450e-6 : -450e-6,
                     0.005);
    b = a;
    plant_cmd_t c = {k ? 450e-6 : -300e-6, 0.0, 8 * DEG, k ? 0.0 : 800.0};
    run(&m, &a, &c, 30.0);
    run(&g, &b, &c, 30.0);
    for (int i = 0; i < 3; i++)
      assert_abs(a.pos[i], b.pos[i], 1e-9, "position");
    for (int i = 0; i < 4; i++)
      assert_abs(a.quat[i], b.quat[i], 1e-12, "attitude");
    for (int i = 0; i < 6; i++)
      assert_abs(a.nu[i], b.nu[i], 1e-12, "velocity");
    plant_outputs_t oa, ob;
    plant_outputs(&m, &a, &oa);
    plant_outputs(&g, &a, &ob);
    for (int i = 0; i < 6; i++)
      assert_abs(oa.nu_dot[i], ob.nu_dot[i], 1e-12, "acceleration");
  }
}

/* plant_step_cached gives plant_step's states bit for bit: through actuator
 * moves (the cache made afresh), holds (the cache used), a density change
 * of the same model (seen by its key), a model re-derived at the same
 * address (after plant_step_cache_reset) and at the surface; and the
 * cache is used (most steps of a hold do not make it again). */
static void test_step_cache_exact(void **state) {
  (void)state;
  static plant_model_t m;
  model_in_current(&m);
  plant_state_t a, b;
  plant_state_init(&m, &a, 0.3, 0.0, 0.0, 0.2, 0.0, 0.0);
  b = a;
  plant_step_cache_t cache;
  plant_step_cache_reset(&cache);
  /* moves: the ballast and the shifter on their way (a new context every
   * step); holds: every actuator where it is (the cache's); thrust
   * spinning up (its lag never quite settles: new contexts) */
  enum { MOVE, HOLD, THRUST };
  const int kind[7] = {MOVE, HOLD, THRUST, HOLD, HOLD, HOLD, MOVE};
  int fills[7] = {0};
  for (int phase = 0; phase < 7; phase++) {
    if (phase == 4) m.env.density += 3.0; /* water denser: the key sees it */
    if (phase == 5) {                     /* the model re-derived in place */
      plant_env_t e2 = m.env;
      e2.density -= 5.0;
      assert_int_equal(plant_init(&m, &P, &e2, 0), PLANT_OK);
      plant_step_cache_reset(&cache);
    }
    plant_cmd_t c = {a.ballast, a.shifter, a.rudder, a.rpm};
    if (kind[phase] == MOVE)
      c = (plant_cmd_t){phase ? 200e-6 : -300e-6, phase ? -0.002 : 0.004, 5 * DEG, a.rpm};
    if (kind[phase] == THRUST) c.rpm = 900.0;
    for (int i = 0; i < 20000; i++) {
      plant_step_cache_t before = cache;
      assert_int_equal(plant_step(&m, &a, &c, 0.001), PLANT_OK);
      assert_int_equal(plant_step_cached(&m, &b, &c, 0.001, &cache), PLANT_OK);
      assert_memory_equal(&a, &b, sizeof a);
      fills[phase] += !before.valid || memcmp(before.key, cache.key, sizeof cache.key) != 0;
    }
    printf("step cache: phase %d (%s): %d of 20000 steps made their context afresh\n", phase,
           kind[phase] == MOVE   ? "moving"
           : kind[phase] == HOLD ? "holding"
                                 : "thrust",
           fills[phase]);
    if (kind[phase] == HOLD && phase != 3) assert_true(fills[phase] <= 1);
    if (kind[phase] == MOVE) assert_true(fills[phase] > 1000);
  }
  assert_true(a.pos[2] > 1.0); /* it dived */
}

static void test_bad_input(void **state) {
  (void)state;
  plant_state_t s, before;
  plant_state_init(&M, &s, 10.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  plant_cmd_t c = {0.0, 0.0, 0.0, 0.0};
  before = s;
  assert_int_equal(plant_step(&M, &s, &c, 0.0), PLANT_EINVAL);
  assert_int_equal(plant_step(&M, &s, &c, -1e-3), PLANT_EINVAL);
  assert_int_equal(plant_step(&M, &s, &c, NAN), PLANT_EINVAL);
  c.rpm = NAN;
  assert_int_equal(plant_step(&M, &s, &c, 1e-3), PLANT_ENUMERIC);
  assert_memory_equal(&s, &before, sizeof s);
  /* commands beyond the actuators' range are clamped */
  plant_cmd_t big = {1.0, 1.0, 1.0, 1e6};
  for (int i = 0; i < 1000; i++)
    plant_step(&M, &s, &big, 1.0e-2);
  assert_true(s.ballast <= P.ballast_max && s.shifter <= P.shifter_max);
  assert_true(s.rudder <= P.rudder_max && s.rpm <= P.thruster_max + 1e-9);
  /* a non-physical parameter set is refused */
  plant_params_t p = P;
  p.fixed.mass = -1.0;
  plant_env_t env;
  plant_env_default(&env, 1025.0);
  plant_model_t m;
  assert_int_equal(plant_init(&m, &p, &env, 0), PLANT_EINVAL);
  assert_string_equal(plant_strerror(PLANT_EINVAL), "parameter out of its physical range");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_settles_on_steady_glide),
      cmocka_unit_test(test_thruster_500rpm),
      cmocka_unit_test(test_thruster_open_water),
      cmocka_unit_test(test_thruster_torque_rolls),
      cmocka_unit_test(test_hybrid_500rpm),
      cmocka_unit_test(test_rest_stays_at_rest),
      cmocka_unit_test(test_energy_conserved),
      cmocka_unit_test(test_rudder_turns_starboard),
      cmocka_unit_test(test_dive_climb_mirror),
      cmocka_unit_test(test_buoyant_floats_heavy_sinks),
      cmocka_unit_test(test_seabed),
      cmocka_unit_test(test_current_carries),
      cmocka_unit_test(test_deterministic),
      cmocka_unit_test(test_step_paths_agree),
      cmocka_unit_test(test_step_cache_exact),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
