/* Mass properties as they change with the shifter and the buoyancy engine
 * (paper eq. 25-27), the rigid-body mass matrix and the Coriolis products. */
#include <string.h>

#include "plant_internal.h"

static void add_elem(double mass, const double r[3], const double inertia[3], double *m,
                     double mr[3], double I[3][3]) {
  *m += mass;
  double rr = la_dot3(r, r);
  for (int i = 0; i < 3; i++) {
    mr[i] += mass * r[i];
    I[i][i] += inertia[i];
    /* parallel axes: I - m S(r) S(r) = I + m (|r|^2 E - r r^T)  (eq. 26) */
    for (int j = 0; j < 3; j++)
      I[i][j] += mass * ((i == j ? rr : 0.0) - r[i] * r[j]);
  }
}

void plant_mass_fixed(plant_model_t *m) {
  const plant_params_t *p = &m->p;
  m->fix_mass = 0.0;
  memset(m->fix_mr, 0, sizeof m->fix_mr);
  memset(m->fix_I, 0, sizeof m->fix_I);
  add_elem(p->fixed.mass, p->fixed.r, p->fixed.inertia, &m->fix_mass, m->fix_mr, m->fix_I);
}

void plant_mass_properties(const plant_model_t *m, double ballast, double shifter,
                           plant_mass_props_t *out) {
  const plant_params_t *p = &m->p;
  static const double zero3[3] = {0.0, 0.0, 0.0};
  /* the fixed element first, as plant_init summed it (the same sums) */
  double mass = m->fix_mass, mr[3] = {m->fix_mr[0], m->fix_mr[1], m->fix_mr[2]};
  memset(out, 0, sizeof *out);
  memcpy(out->I_O, m->fix_I, sizeof out->I_O);
  double rm[3] = {p->moving.r[0] + shifter, p->moving.r[1], p->moving.r[2]};
  add_elem(p->moving.mass, rm, p->moving.inertia, &mass, mr, out->I_O);
  double vol = m->V_fix;
  double vr[3] = {0.0, 0.0, 0.0};
  if (p->ballast_kind == PLANT_BALLAST_WATER) {
    /* b > 0 pumps water out: the vehicle gets lighter. */
    double mb = p->ballast_water_mass0 - m->env.density * ballast;
    if (mb < 0.0) mb = 0.0;
    add_elem(mb, p->ballast_r, zero3, &mass, mr, out->I_O);
  } else {
    /* eq. 27: r_B = (V_var r_var + V_fix r_fix) / V_t with r_fix = 0. */
    vol += ballast;
    for (int i = 0; i < 3; i++)
      vr[i] = ballast * p->ballast_r[i];
  }
  out->mass = mass;
  out->volume = vol;
  for (int i = 0; i < 3; i++) {
    /* eq. 25 with the total mass as divisor (the paper prints m_s). */
    out->r_G[i] = mr[i] / mass;
    out->r_B[i] = vr[i] / vol;
  }
  out->weight = mass * m->env.gravity;
  out->buoyancy = m->env.density * m->env.gravity * vol;
}

void plant_mrb(const plant_mass_props_t *mp, double M[6][6]) {
  double m = mp->mass;
  const double *r = mp->r_G;
  memset(M, 0, sizeof(double) * 36);
  for (int i = 0; i < 3; i++) {
    M[i][i] = m;
    for (int j = 0; j < 3; j++)
      M[3 + i][3 + j] = mp->I_O[i][j];
  }
  /* M12 = -m S(r_G), M21 = m S(r_G) */
  double S[3][3] = {{0, -r[2], r[1]}, {r[2], 0, -r[0]}, {-r[1], r[0], 0}};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      M[i][3 + j] = -m * S[i][j];
      M[3 + i][j] = m * S[i][j];
    }
}

void plant_coriolis(const double M[6][6], const double nu[6], double out[6]) {
  /* a = M11 v + M12 w, b = M21 v + M22 w;  C nu = [w x a; v x a + w x b] */
  double a[3], b[3];
  for (int i = 0; i < 3; i++) {
    a[i] = 0.0;
    b[i] = 0.0;
    for (int j = 0; j < 6; j++) {
      a[i] += M[i][j] * nu[j];
      b[i] += M[3 + i][j] * nu[j];
    }
  }
  double t1[3], t2[3], t3[3];
  la_cross(&nu[3], a, t1);
  la_cross(&nu[0], a, t2);
  la_cross(&nu[3], b, t3);
  for (int i = 0; i < 3; i++) {
    out[i] = t1[i];
    out[3 + i] = t2[i] + t3[i];
  }
}

/* The products of the matrix with a vector below add the same terms in the
 * same order as the dense loop of plant_coriolis; the terms they leave out
 * are those of entries that are zero, so the results are the same. */
void plant_coriolis_rb(const double M[6][6], const double nu[6], double out[6]) {
  /* plant_mrb: m I, -m S(r_G); m S(r_G), I_O (the diagonals of S are 0) */
  double u = nu[0], v = nu[1], w = nu[2], p = nu[3], q = nu[4], r = nu[5];
  double a[3] = {M[0][0] * u + M[0][4] * q + M[0][5] * r, M[1][1] * v + M[1][3] * p + M[1][5] * r,
                 M[2][2] * w + M[2][3] * p + M[2][4] * q};
  double b[3] = {M[3][1] * v + M[3][2] * w + M[3][3] * p + M[3][4] * q + M[3][5] * r,
                 M[4][0] * u + M[4][2] * w + M[4][3] * p + M[4][4] * q + M[4][5] * r,
                 M[5][0] * u + M[5][1] * v + M[5][3] * p + M[5][4] * q + M[5][5] * r};
  double t1[3], t2[3], t3[3];
  la_cross(&nu[3], a, t1);
  la_cross(&nu[0], a, t2);
  la_cross(&nu[3], b, t3);
  for (int i = 0; i < 3; i++) {
    out[i] = t1[i];
    out[3 + i] = t2[i] + t3[i];
  }
}

/* A x for M_A or M_A_hull: over the pattern of M_A_sparse when it holds
 * (rudder: with the rudder's sway-roll and roll-yaw entries, which the
 * hull's matrix does not have), else dense. */
static inline void mul_pattern(const double A[6][6], int sparse, int rudder, const double x[6],
                               double out[6]) {
  if (!sparse) {
    for (int i = 0; i < 6; i++) {
      out[i] = 0.0;
      for (int j = 0; j < 6; j++)
        out[i] += A[i][j] * x[j];
    }
    return;
  }
  out[0] = A[0][0] * x[0];
  out[2] = A[2][2] * x[2] + A[2][4] * x[4];
  out[4] = A[4][2] * x[2] + A[4][4] * x[4];
  if (rudder) {
    out[1] = A[1][1] * x[1] + A[1][3] * x[3] + A[1][5] * x[5];
    out[3] = A[3][1] * x[1] + A[3][3] * x[3] + A[3][5] * x[5];
    out[5] = A[5][1] * x[1] + A[5][3] * x[3] + A[5][5] * x[5];
    return;
  }
  out[1] = A[1][1] * x[1] + A[1][5] * x[5];
  out[3] = A[3][3] * x[3];
  out[5] = A[5][1] * x[1] + A[5][5] * x[5];
}

void plant_mul_added(const plant_model_t *m, const double x[6], double out[6]) {
  mul_pattern((const double(*)[6])m->M_A, m->M_A_sparse, 1, x, out);
}

/* C_A(nu) nu of the hull's added mass M_A_hull (plant_model_t): the
 * lifting surfaces' flat plates are in the inertia M_A only, their moment
 * in the flow is their lift's (plant_force_hydrodynamic). */
void plant_coriolis_added(const plant_model_t *m, const double nu[6], double out[6]) {
  double ab[6];
  mul_pattern((const double(*)[6])m->M_A_hull, m->M_A_sparse, 0, nu, ab);
  double t1[3], t2[3], t3[3];
  la_cross(&nu[3], ab, t1);
  la_cross(&nu[0], ab, t2);
  la_cross(&nu[3], &ab[3], t3);
  for (int i = 0; i < 3; i++) {
    out[i] = t1[i];
    out[3 + i] = t2[i] + t3[i];
  }
}
