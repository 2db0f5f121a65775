/* Private helpers of libhug_plant. */
#ifndef HUG_PLANT_INTERNAL_H
#define HUG_PLANT_INTERNAL_H

#include "hug/plant.h"

#define PLANT_PI 3.14159265358979323846
/* fraction of critical damping of heave and pitch at the free surface */
#define PLANT_SURFACE_DAMPING 0.3

/* seabed contact: the keel line's stiffness when the vehicle file gives
 * none, N/m, and the sliding speed below which friction is viscous, m/s
 * (small beside a glide's 0.5-1 m/s, so a slide is Coulomb's to its last
 * centimetres per second; the viscous slope mu N / v_eps it gives stays
 * well inside RK4's stability at the default 1 ms step) */
#define PLANT_CONTACT_STIFFNESS 2.0e4
#define PLANT_CONTACT_V_EPS 0.01

/* ---- small dense linear algebra (linalg.c) ---- */
static inline void la_cross(const double a[3], const double b[3], double out[3]) {
  double x = a[1] * b[2] - a[2] * b[1];
  double y = a[2] * b[0] - a[0] * b[2];
  double z = a[0] * b[1] - a[1] * b[0];
  out[0] = x;
  out[1] = y;
  out[2] = z;
}
static inline double la_dot3(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
/* Body-to-NED rotation matrix of a unit quaternion (w, x, y, z). */
void la_quat_to_R(const double q[4], double R[3][3]);
/* The same for a quaternion of any norm (not zero): the rotation of q / |q|,
 * without the square root of normalising it first. */
void la_quat_to_R_any(const double q[4], double R[3][3]);
/* Cholesky factor of a symmetric positive-definite 6x6 matrix, in place
 * (lower triangle).  Returns 0 or -1 when A is not positive-definite. */
int la_chol6(double (*A)[6]);
/* The inverse of L L^T from the factor of la_chol6 (symmetric). */
void la_chol6_inverse(const double L[6][6], double Ainv[6][6]);
/* The inverse of a symmetric 6x6 matrix whose top-left 3x3 block is
 * diagonal (only A's diagonal there, its upper-right block and its
 * bottom-right block are read), through the Schur complement of that block.
 * Returns 0, or -1 when A is not positive-definite. */
int la_inv6_spd_diag11(const double A[6][6], double Ainv[6][6]);

/* ---- mass (mass.c) ---- */
/* The fixed element's part of the mass properties (m->fix_*), at init. */
void plant_mass_fixed(plant_model_t *m);
/* Rigid-body mass matrix about the body origin (Fossen 2011, eq. 3.44). */
void plant_mrb(const plant_mass_props_t *mp, double M[6][6]);
/* Fossen's Coriolis-centripetal product C(M, nu) nu for a symmetric 6x6
 * M (Kirchhoff form; nu^T C nu = 0). */
void plant_coriolis(const double M[6][6], const double nu[6], double out[6]);
/* The same for M_RB as plant_mrb builds it, and for the model's M_A_hull
 * (C_A: the hull's added mass, plant_model_t), with the same results (the
 * zero entries left out); plant_mul_added: M_A x (the inertia). */
void plant_coriolis_rb(const double M[6][6], const double nu[6], double out[6]);
void plant_coriolis_added(const plant_model_t *m, const double nu[6], double out[6]);
void plant_mul_added(const plant_model_t *m, const double x[6], double out[6]);

/* ---- environment (model.c) ---- */
/* plant_env_current at depth and at depth + dz (dz >= 0) in one pass. */
void plant_env_current2(const plant_env_t *e, double depth, double dz, double *north, double *east,
                        double *north2, double *east2);

/* ---- forces (forces.c) ---- */
typedef struct {
  double R[3][3]; /* body to NED */
  double depth;   /* of the origin */
  const plant_mass_props_t *mp;
  double rudder, rpm; /* actuator positions */
  double nu[6];       /* over ground */
  double nu_r[6];     /* relative to the water */
  double vel_ned[3];
} plant_eval_t;

/* Hydrostatics with partial submergence at the free surface; returns the
 * submerged fraction of the displacement. */
double plant_force_hydrostatic(const plant_model_t *m, const plant_eval_t *e, double tau[6]);
/* Drag, lift, damping, wing and rudder forces from nu_r. */
void plant_force_hydrodynamic(const plant_model_t *m, const double nu_r[6], double rudder,
                              double tau[6]);
/* Thrust and the propeller's reaction torque (plant_params_t's thruster
 * model) at rpm, u_r the axial speed through the water (used by the
 * open-water curve only). */
void plant_force_thruster(const plant_model_t *m, double rpm, double u_r, double tau[6]);
void plant_force_contact(const plant_model_t *m, const plant_eval_t *e, double tau[6]);

#endif
