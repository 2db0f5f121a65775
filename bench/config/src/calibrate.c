#include <math.h>

#include "hug/bench_calibrate.h"

static void set_x(plant_params_t *p, const double x[4]) {
  p->cd_axial = x[0];
  p->wing_cl1 = x[1];
  p->wing_cl2 = x[2];
  p->wing_cd2 = x[3];
}

/* Relative residuals of the four observations. */
static int residuals(const plant_params_t *p0, const plant_env_t *env, const double x[4],
                     const bench_glide_obs_t obs[2], double r[4]) {
  plant_params_t p = *p0;
  set_x(&p, x);
  plant_model_t m;
  int rc = plant_init(&m, &p, env, 0);
  if (rc != PLANT_OK) return rc;
  for (int i = 0; i < 2; i++) {
    plant_glide_t g;
    rc = plant_glide_at_ballast(&m, obs[i].path_angle, obs[i].ballast, &g);
    if (rc != PLANT_OK) return rc;
    r[2 * i] = g.alpha / obs[i].alpha - 1.0;
    r[2 * i + 1] = g.horizontal / obs[i].horizontal - 1.0;
  }
  return PLANT_OK;
}

/* Gaussian elimination with partial pivoting, 4x4. */
static int solve4(double A[4][4], double b[4]) {
  for (int c = 0; c < 4; c++) {
    int piv = c;
    for (int i = c + 1; i < 4; i++)
      if (fabs(A[i][c]) > fabs(A[piv][c])) piv = i;
    if (fabs(A[piv][c]) < 1e-300) return -1;
    for (int j = 0; j < 4; j++) {
      double t = A[c][j];
      A[c][j] = A[piv][j];
      A[piv][j] = t;
    }
    double t = b[c];
    b[c] = b[piv];
    b[piv] = t;
    for (int i = c + 1; i < 4; i++) {
      double f = A[i][c] / A[c][c];
      for (int j = c; j < 4; j++)
        A[i][j] -= f * A[c][j];
      b[i] -= f * b[c];
    }
  }
  for (int i = 3; i >= 0; i--) {
    for (int j = i + 1; j < 4; j++)
      b[i] -= A[i][j] * b[j];
    b[i] /= A[i][i];
  }
  return 0;
}

static double norm4(const double r[4]) {
  return sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
}

int bench_calibrate_polar(plant_params_t *p, const plant_env_t *env, const bench_glide_obs_t obs[2],
                          double pitch_stiffness, bench_polar_fit_t *out) {
  double x[4] = {p->cd_axial, p->wing_cl1, p->wing_cl2, p->wing_cd2}, r[4];
  int rc = residuals(p, env, x, obs, r);
  if (rc != PLANT_OK) return rc;
  int it = 0;
  for (; it < 60 && norm4(r) > 1e-10; it++) {
    double J[4][4], step[4];
    for (int j = 0; j < 4; j++) {
      double xp[4] = {x[0], x[1], x[2], x[3]}, rp[4];
      double h = 1e-6 * (fabs(x[j]) > 1e-3 ? fabs(x[j]) : 1e-3);
      xp[j] += h;
      rc = residuals(p, env, xp, obs, rp);
      if (rc != PLANT_OK) return rc;
      for (int i = 0; i < 4; i++)
        J[i][j] = (rp[i] - r[i]) / h;
    }
    for (int i = 0; i < 4; i++)
      step[i] = -r[i];
    if (solve4(J, step) != 0) return PLANT_ENOCONV;
    /* backtracking: halve the step until the residual falls */
    double lam = 1.0, rn[4], xn[4];
    for (;;) {
      for (int i = 0; i < 4; i++)
        xn[i] = x[i] + lam * step[i];
      rc = residuals(p, env, xn, obs, rn);
      if (rc == PLANT_OK && norm4(rn) < norm4(r)) break;
      lam *= 0.5;
      if (lam < 1e-6) return PLANT_ENOCONV;
    }
    for (int i = 0; i < 4; i++) {
      x[i] = xn[i];
      r[i] = rn[i];
    }
  }
  if (norm4(r) > 1e-8) return PLANT_ENOCONV;
  plant_params_t q = *p;
  set_x(&q, x);
  /* pitch stiffness: dM/dalpha at 0 is linear in cm1 */
  plant_model_t m;
  rc = plant_init(&m, &q, env, 0);
  if (rc != PLANT_OK) return rc;
  double L, D, M0, M1, da = 1e-4;
  plant_glide_coefficients(&m, -da, &L, &D, &M0);
  plant_glide_coefficients(&m, da, &L, &D, &M1);
  double k = (M1 - M0) / (2 * da);
  double chord = q.wing_area / q.wing_span;
  if (!(q.wing_area > 0.0)) return PLANT_EINVAL;
  q.wing_cm1 += (pitch_stiffness - k) / (0.5 * env->density * q.wing_area * chord);
  *p = q;
  out->cd_axial = q.cd_axial;
  out->wing_cl1 = q.wing_cl1;
  out->wing_cl2 = q.wing_cl2;
  out->wing_cd2 = q.wing_cd2;
  out->wing_cm1 = q.wing_cm1;
  for (int i = 0; i < 4; i++)
    out->residual[i] = r[i];
  out->iterations = it;
  return PLANT_OK;
}

/* The relative error of obs's horizontal speed with cd_axial = cd. */
static int drag_residual(const plant_params_t *p0, const plant_env_t *env,
                         const bench_glide_obs_t *obs, double cd, double *r) {
  plant_params_t p = *p0;
  p.cd_axial = cd;
  plant_model_t m;
  int rc = plant_init(&m, &p, env, 0);
  if (rc != PLANT_OK) return rc;
  plant_glide_t g;
  rc = plant_glide_at_ballast(&m, obs->path_angle, obs->ballast, &g);
  if (rc != PLANT_OK) return rc;
  *r = g.horizontal / obs->horizontal - 1.0;
  return PLANT_OK;
}

int bench_calibrate_drag(plant_params_t *p, const plant_env_t *env, const bench_glide_obs_t *obs,
                         double *residual) {
  if (!(obs->horizontal > 0.0)) return PLANT_EINVAL;
  double x0 = p->cd_axial > 0.0 ? p->cd_axial : 0.05, x1 = 1.05 * x0, r0, r1;
  int rc = drag_residual(p, env, obs, x0, &r0);
  if (rc == PLANT_OK) rc = drag_residual(p, env, obs, x1, &r1);
  for (int it = 0; rc == PLANT_OK && it < 60 && fabs(r1) > 1e-12; it++) {
    if (r1 == r0) return PLANT_ENOCONV;
    double x2 = x1 - r1 * (x1 - x0) / (r1 - r0);
    if (!(x2 > 0.0)) x2 = 0.5 * x1; /* drag stays positive */
    x0 = x1;
    r0 = r1;
    x1 = x2;
    rc = drag_residual(p, env, obs, x1, &r1);
  }
  if (rc != PLANT_OK) return rc;
  if (!(fabs(r1) <= 1e-10)) return PLANT_ENOCONV;
  p->cd_axial = x1;
  if (residual) *residual = r1;
  return PLANT_OK;
}

int bench_calibrate_thruster(plant_params_t *p, const plant_env_t *env, double rpm, double speed) {
  plant_model_t m;
  int rc = plant_init(&m, p, env, 0);
  if (rc != PLANT_OK) return rc;
  if (!(rpm > 0.0) || !(speed > 0.0)) return PLANT_EINVAL;
  double L, D, M;
  plant_glide_coefficients(&m, 0.0, &L, &D, &M);
  if (!(p->thruster_diameter > 0.0)) {
    p->thruster_kt = D * speed * speed / (rpm * rpm);
    return PLANT_OK;
  }
  /* the open-water curve: rho n^2 d^4 K_T(J) = D speed^2 with J = va / (n d),
   * va = (1 - w) speed, i.e. K_T(J) / J^4 = D speed^2 n^2 / (rho va^4),
   * whose left side falls from +inf to 0 over (0, J0): bisection for J,
   * then the diameter d */
  const double *a = p->thruster_kt_curve;
  double n = rpm / 60.0, va = (1.0 - p->thruster_wake) * speed;
  double target = D * speed * speed * n * n / (m.env.density * va * va * va * va);
  double lo = 0.0, hi = 4.0; /* no open-water curve reaches J = 4 */
  for (int it = 0; it < 200; it++) {
    double J = 0.5 * (lo + hi), kt = a[0] + J * (a[1] + J * a[2]);
    if (kt > target * J * J * J * J)
      lo = J;
    else
      hi = J;
  }
  double J = 0.5 * (lo + hi);
  if (!(J > 1e-6 && J < 4.0 - 1e-6)) return PLANT_ENOCONV;
  p->thruster_diameter = va / (n * J);
  return PLANT_OK;
}
