/* Small-perturbation analysis of a steady glide: the 6-DOF model
 * linearised by central differences of its own accelerations (plant_outputs)
 * about the equilibrium, split into the longitudinal (u, w, q, theta) and
 * lateral-directional (v, p, r, phi) blocks, which decouple in a glide in
 * the vertical plane.  Eigenvalues from the characteristic polynomial
 * (Faddeev-LeVerrier) and its roots (Durand-Kerner), polished by Newton's
 * method.  No allocation. */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "plant_internal.h"

/* the state of the glide, as plant_state_t (at depth 100 m, heading 0);
 * its actuators where the glide has them, even a shifter trim outside the
 * travel (plant_state_init clamps it): the equilibrium as solved */
static void glide_state(const plant_model_t *m, const plant_glide_t *g, plant_state_t *s) {
  plant_state_init(m, s, 100.0, 0.0, g->pitch, 0.0, g->ballast, g->shifter);
  s->ballast = g->ballast;
  s->shifter = g->shifter;
  s->nu[0] = g->speed * cos(g->alpha);
  s->nu[2] = g->speed * sin(g->alpha);
}

/* x = (u v w p q r phi theta) -> its rate, at rudder angle delta */
static void rates(const plant_model_t *m, const plant_state_t *s0, const double x[8], double delta,
                  double xd[8]) {
  plant_state_t s = *s0;
  for (int i = 0; i < 6; i++)
    s.nu[i] = x[i];
  plant_quat_from_euler(x[6], x[7], 0.0, s.quat);
  s.rudder = delta;
  plant_outputs_t o;
  plant_outputs(m, &s, &o);
  for (int i = 0; i < 6; i++)
    xd[i] = o.nu_dot[i];
  double sf = sin(x[6]), cf = cos(x[6]), tt = tan(x[7]);
  xd[6] = x[3] + (x[4] * sf + x[5] * cf) * tt;
  xd[7] = x[4] * cf - x[5] * sf;
}

/* Columns of the Jacobian for the states idx[0..3]; B = d rates / d delta. */
static void jacobian(const plant_model_t *m, const plant_state_t *s0, const int idx[4],
                     double A[4][4], double B[4]) {
  double x0[8] = {s0->nu[0], s0->nu[1], s0->nu[2], s0->nu[3], s0->nu[4], s0->nu[5], 0.0, 0.0};
  double roll, yaw;
  plant_euler_from_quat(s0->quat, &roll, &x0[7], &yaw);
  x0[6] = roll;
  for (int j = 0; j <= 4; j++) {
    double xp[8], xm[8], fp[8], fm[8], h = 1e-5;
    memcpy(xp, x0, sizeof xp);
    memcpy(xm, x0, sizeof xm);
    double dp = s0->rudder, dm = s0->rudder;
    if (j < 4) {
      xp[idx[j]] += h;
      xm[idx[j]] -= h;
    } else {
      dp += h;
      dm -= h;
    }
    rates(m, s0, xp, dp, fp);
    rates(m, s0, xm, dm, fm);
    for (int i = 0; i < 4; i++) {
      double d = (fp[idx[i]] - fm[idx[i]]) / (2.0 * h);
      if (j < 4)
        A[i][j] = d;
      else
        B[i] = d;
    }
  }
}

/* Eigenvalues of a 4x4 matrix: characteristic polynomial by
 * Faddeev-LeVerrier, roots by Durand-Kerner, polished by Newton. */
static void eig4(double A[4][4], double complex lam[4]) {
  double M[4][4] = {{0}}, c[5];
  c[4] = 1.0;
  for (int k = 1; k <= 4; k++) {
    double N[4][4];
    for (int i = 0; i < 4; i++)
      for (int j = 0; j < 4; j++) {
        double v = 0.0;
        for (int l = 0; l < 4; l++)
          v += A[i][l] * M[l][j];
        N[i][j] = v + (i == j ? c[5 - k] : 0.0);
      }
    double tr = 0.0;
    for (int i = 0; i < 4; i++)
      for (int l = 0; l < 4; l++)
        tr += A[i][l] * N[l][i];
    c[4 - k] = -tr / k;
    memcpy(M, N, sizeof M);
  }
  double scale = 0.0; /* a bound on the roots' size */
  for (int i = 0; i < 4; i++)
    scale = fmax(scale, fabs(c[i]));
  scale = 1.0 + scale;
  for (int i = 0; i < 4; i++)
    lam[i] = scale * cpow(0.4 + 0.9 * (double complex)I, (double complex)i);
  for (int it = 0; it < 500; it++) {
    double moved = 0.0;
    for (int i = 0; i < 4; i++) {
      double complex z = lam[i], p = c[4], den = 1.0;
      for (int k = 3; k >= 0; k--)
        p = p * z + c[k];
      for (int j = 0; j < 4; j++)
        if (j != i) den *= z - lam[j];
      double complex dz = p / den;
      lam[i] = z - dz;
      moved = fmax(moved, cabs(dz) / (1.0 + cabs(z)));
    }
    if (moved < 1e-15) break;
  }
  for (int i = 0; i < 4; i++) /* Newton on p itself */
    for (int it = 0; it < 3; it++) {
      double complex z = lam[i], p = c[4], dp = 0.0;
      for (int k = 3; k >= 0; k--) {
        dp = dp * z + p;
        p = p * z + c[k];
      }
      if (cabs(dp) > 0.0) lam[i] = z - p / dp;
    }
}

/* The modes by decreasing real part (the least stable first), a complex
 * pair adjacent with its + imaginary part first. */
static void fill_modes(const double complex lam[4], plant_modes_t *out) {
  double complex l[4];
  memcpy(l, lam, sizeof l);
  for (int i = 0; i < 4; i++)
    for (int j = i + 1; j < 4; j++) {
      int swap = creal(l[j]) > creal(l[i]) + 1e-9 ||
                 (fabs(creal(l[j]) - creal(l[i])) <= 1e-9 && cimag(l[j]) > cimag(l[i]));
      if (swap) {
        double complex t = l[i];
        l[i] = l[j];
        l[j] = t;
      }
    }
  for (int i = 0; i < 4; i++) {
    double re = creal(l[i]), im = cimag(l[i]);
    if (fabs(im) < 1e-9 * (1.0 + fabs(re))) im = 0.0;
    out->re[i] = re;
    out->im[i] = im;
  }
}

int plant_glide_modes(const plant_model_t *m, const plant_glide_t *g, plant_glide_modes_t *out) {
  if (!m || !g || !out || !(g->speed > 0.0)) return PLANT_EINVAL;
  memset(out, 0, sizeof *out);
  plant_state_t s;
  glide_state(m, g, &s);
  static const int lon[4] = {0, 2, 4, 7}, lat[4] = {1, 3, 5, 6};
  double A[4][4], B[4];
  double complex lam[4];
  jacobian(m, &s, lon, A, B);
  memcpy(out->lon_a, A, sizeof A);
  eig4(A, lam);
  fill_modes(lam, &out->lon);
  jacobian(m, &s, lat, A, B);
  memcpy(out->lat_a, A, sizeof A);
  memcpy(out->lat_b, B, sizeof B);
  eig4(A, lam);
  fill_modes(lam, &out->lat);
  for (int i = 0; i < 4; i++)
    if (!isfinite(out->lon.re[i]) || !isfinite(out->lat.re[i])) return PLANT_ENUMERIC;
  /* the steady turn per radian of rudder: A x + B delta = 0, by
   * Gauss-Jordan elimination with partial pivoting */
  double M[4][5];
  for (int i = 0; i < 4; i++) {
    for (int j = 0; j < 4; j++)
      M[i][j] = A[i][j];
    M[i][4] = -B[i];
  }
  for (int c = 0; c < 4; c++) {
    int piv = c;
    for (int i = c + 1; i < 4; i++)
      if (fabs(M[i][c]) > fabs(M[piv][c])) piv = i;
    if (fabs(M[piv][c]) < 1e-300) return PLANT_ERANGE;
    for (int j = 0; j < 5; j++) {
      double t = M[c][j];
      M[c][j] = M[piv][j];
      M[piv][j] = t;
    }
    for (int i = 0; i < 4; i++) {
      if (i == c) continue;
      double f = M[i][c] / M[c][c];
      for (int j = c; j < 5; j++)
        M[i][j] -= f * M[c][j];
    }
  }
  for (int i = 0; i < 4; i++)
    out->turn_per_rudder[i] = M[i][4] / M[i][i];
  /* heading rate: (q sin phi + r cos phi) / cos theta, linear: r / cos theta */
  out->yaw_rate_per_rudder = out->turn_per_rudder[2] / cos(g->pitch);
  return PLANT_OK;
}
