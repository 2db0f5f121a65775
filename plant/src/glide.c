/* Steady-glide analysis (paper eq. 3-7, Graver & Leonard): along the path
 * D = (W - B) sin|zeta| and L = (W - B) cos|zeta|, so tan|zeta| = D/L fixes
 * the angle of attack and |F(alpha)| V^2 = |W - B| the speed; the pitch
 * moment fixes the shifter.  Forces come from the same functions as the
 * 6-DOF model. */
#include <math.h>

#include "plant_internal.h"

/* The hydrodynamic force and moment, Munk and Coriolis terms included, on
 * the body moving at unit speed along dir (rates and rudder zero): C_A of
 * the hull's added mass, as the 6-DOF model's (plant_coriolis_added; the
 * surfaces' moment is their lift's). */
static void unit_flow(const plant_model_t *m, const double dir[3], double f[6]) {
  double nu[6] = {dir[0], dir[1], dir[2], 0.0, 0.0, 0.0};
  double tau[6], ca[6];
  plant_force_hydrodynamic(m, nu, 0.0, tau);
  plant_coriolis(m->M_A_hull, nu, ca);
  for (int i = 0; i < 6; i++)
    f[i] = tau[i] - ca[i];
}

void plant_glide_coefficients(const plant_model_t *m, double alpha, double *lift, double *drag,
                              double *moment) {
  double f[6], dir[3] = {cos(alpha), 0.0, sin(alpha)};
  unit_flow(m, dir, f);
  *lift = f[0] * sin(alpha) - f[2] * cos(alpha);
  *drag = -(f[0] * cos(alpha) + f[2] * sin(alpha));
  *moment = f[4];
}

void plant_sideslip_coefficients(const plant_model_t *m, double beta, double *side, double *yaw) {
  double f[6], dir[3] = {cos(beta), sin(beta), 0.0};
  unit_flow(m, dir, f);
  *side = f[1];
  *yaw = f[5];
}

double plant_glide_drag_over_lift(const plant_model_t *m, double s, double a) {
  double L, D, M;
  plant_glide_coefficients(m, s * a, &L, &D, &M);
  L *= s;
  if (!(L > 0.0)) return (double)INFINITY;
  return D / L;
}

/* D/L - tan|zeta| on the side s (+1 dive, -1 climb) at |alpha| = a. */
static double ratio_residual(const plant_model_t *m, double s, double a, double target) {
  return plant_glide_drag_over_lift(m, s, a) - target;
}

static int solve_alpha(const plant_model_t *m, double zeta, double *alpha) {
  double s = zeta < 0.0 ? 1.0 : -1.0, target = tan(fabs(zeta));
  const int n = 600;
  double amax = m->p.wing_area > 0.0 ? m->p.wing_stall : 20.0 * PLANT_PI / 180.0;
  double a0 = 1e-6, r0 = ratio_residual(m, s, a0, target);
  for (int i = 1; i <= n; i++) {
    double a1 = amax * i / n, r1 = ratio_residual(m, s, a1, target);
    if (r0 > 0.0 && r1 <= 0.0) {
      /* bisection on the first crossing: the low-alpha (efficient) branch */
      for (int k = 0; k < 200 && a1 - a0 > 1e-15; k++) {
        double am = 0.5 * (a0 + a1), rm = ratio_residual(m, s, am, target);
        if (rm > 0.0)
          a0 = am;
        else
          a1 = am;
      }
      *alpha = s * 0.5 * (a0 + a1);
      return PLANT_OK;
    }
    a0 = a1;
    r0 = r1;
  }
  return PLANT_ERANGE;
}

static double pitch_moment_hs(const plant_mass_props_t *mp, double theta) {
  return -(mp->r_G[2] * mp->weight - mp->r_B[2] * mp->buoyancy) * sin(theta) -
         (mp->r_G[0] * mp->weight - mp->r_B[0] * mp->buoyancy) * cos(theta);
}

int plant_glide_at_ballast(const plant_model_t *m, double zeta, double ballast,
                           plant_glide_t *out) {
  if (!(fabs(zeta) > 0.0 && fabs(zeta) < 0.5 * PLANT_PI)) return PLANT_EINVAL;
  plant_mass_props_t mp;
  plant_mass_properties(m, ballast, 0.0, &mp);
  double net = mp.weight - mp.buoyancy; /* N, > 0 heavy */
  /* neutral (to rounding: a vehicle trimmed for the water at zero ballast
   * comes out 1e-16 of its weight off) glides neither way */
  if (fabs(net) <= 1e-9 * mp.weight || (net > 0.0) != (zeta < 0.0)) return PLANT_EINVAL;
  double alpha;
  int rc = solve_alpha(m, zeta, &alpha);
  if (rc != PLANT_OK) return rc;
  double L, D, Mh;
  plant_glide_coefficients(m, alpha, &L, &D, &Mh);
  double V2 = fabs(net) / sqrt(L * L + D * D);
  double V = sqrt(V2);
  double theta = zeta + alpha;
  /* moment balance, linear in the shifter position */
  plant_mass_props_t m1;
  plant_mass_properties(m, ballast, 0.01, &m1);
  double f0 = Mh * V2 + pitch_moment_hs(&mp, theta);
  double f1 = Mh * V2 + pitch_moment_hs(&m1, theta);
  if (f1 == f0) return PLANT_ERANGE;
  double xm = -f0 * 0.01 / (f1 - f0);
  out->path_angle = zeta;
  out->alpha = alpha;
  out->pitch = theta;
  out->speed = V;
  out->horizontal = V * cos(zeta);
  out->vertical = -V * sin(zeta);
  out->net_buoyancy = net / m->env.gravity;
  out->ballast = ballast;
  out->shifter = xm;
  out->lift = fabs(L) * V2;
  out->drag = D * V2;
  out->shifter_in_range = xm >= m->p.shifter_min && xm <= m->p.shifter_max;
  return PLANT_OK;
}

int plant_glide_at_speed(const plant_model_t *m, double zeta, double speed, plant_glide_t *out) {
  if (!(fabs(zeta) > 0.0 && fabs(zeta) < 0.5 * PLANT_PI) || !(speed > 0.0)) return PLANT_EINVAL;
  double alpha;
  int rc = solve_alpha(m, zeta, &alpha);
  if (rc != PLANT_OK) return rc;
  double L, D, Mh;
  plant_glide_coefficients(m, alpha, &L, &D, &Mh);
  double net = (zeta < 0.0 ? 1.0 : -1.0) * speed * speed * sqrt(L * L + D * D); /* N */
  /* the net weight is affine in the ballast volume for both engine kinds */
  plant_mass_props_t a, b;
  plant_mass_properties(m, 0.0, 0.0, &a);
  plant_mass_properties(m, 1e-4, 0.0, &b);
  double n0 = a.weight - a.buoyancy, n1 = b.weight - b.buoyancy;
  double ballast = (net - n0) * 1e-4 / (n1 - n0);
  return plant_glide_at_ballast(m, zeta, ballast, out);
}

double plant_glide_cycle_distance(const plant_glide_t *dive, const plant_glide_t *climb,
                                  double depth) {
  return depth / tan(fabs(dive->path_angle)) + depth / tan(fabs(climb->path_angle));
}
