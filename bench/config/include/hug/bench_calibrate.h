/*
 * hug/bench_calibrate.h - fit a vehicle's glide polar to observed steady
 * glides, and its thruster to an observed speed.
 *
 * The fit is done through the plant's own steady-glide analysis, so the
 * fitted file reproduces the observations with the very model that
 * simulates it.  No I/O; no allocation.
 */
#ifndef HUG_BENCH_CALIBRATE_H
#define HUG_BENCH_CALIBRATE_H

#include "hug/plant.h"

typedef struct {
  double path_angle; /* rad, < 0 (a dive) */
  double ballast;    /* m^3 */
  double alpha;      /* observed angle of attack, rad */
  double horizontal; /* observed horizontal speed, m/s */
} bench_glide_obs_t;

typedef struct {
  double cd_axial, wing_cl1, wing_cl2, wing_cd2; /* fitted */
  double wing_cm1;                               /* from the stiffness target */
  double residual[4];                            /* relative, per observation */
  int iterations;
} bench_polar_fit_t;

/* Fits cd_axial, wing_cl1, wing_cl2 and wing_cd2 of *p so that the steady
 * glides of obs[0..1] have the observed angle of attack and horizontal
 * speed (Newton's method, finite-difference Jacobian, from the values in
 * *p), then sets wing_cm1 so that the total static pitch stiffness
 * dM/dalpha at alpha = 0 (Munk moment included) is pitch_stiffness
 * (N m/rad per (m/s)^2, < 0 stable).  On success writes the fit into *p and
 * *out and returns 0; returns a PLANT_* error otherwise (*p unchanged). */
int bench_calibrate_polar(plant_params_t *p, const plant_env_t *env, const bench_glide_obs_t obs[2],
                          double pitch_stiffness, bench_polar_fit_t *out);

/* Fits cd_axial alone so that the steady glide of obs has the observed
 * horizontal speed (obs->alpha unused): for a vehicle whose lift and
 * pitch moment come from its geometry (lifting surfaces with no polar
 * given), where only the drag is left to the data.  Secant method from
 * the value in *p.  On success writes cd_axial into *p, the relative
 * residual into *residual (may be NULL) and returns 0; returns a PLANT_*
 * error otherwise (*p unchanged). */
int bench_calibrate_drag(plant_params_t *p, const plant_env_t *env, const bench_glide_obs_t *obs,
                         double *residual);

/* Fits the thruster so that level flight at rpm reaches speed (thrust equal
 * to the model's drag at zero angle of attack): thruster_kt, or with an
 * open-water curve (thruster_diameter > 0) the diameter, the curve's
 * K_T(J), the wake fraction and the speed then giving J.  Returns 0 or
 * PLANT_*. */
int bench_calibrate_thruster(plant_params_t *p, const plant_env_t *env, double rpm, double speed);

#endif
