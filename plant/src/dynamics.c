/* Equations of motion (paper eq. 24 in Fossen's matrix form):
 *   M_RB nu_dot + C_RB(nu) nu + M_A nu_r_dot + C_A(nu_r) nu_r = tau(eta, nu_r)
 * with M_RB, r_G, r_B from the current actuator positions (eq. 25-27),
 * quaternion kinematics in NED, fixed-step RK4.  M_A is the whole added
 * mass, hull and lifting surfaces; C_A is the hull's (M_A_hull): a
 * surface's moment in the flow is its lift's at its aerodynamic centre
 * (plant_force_hydrodynamic), which already is the potential-flow moment
 * its added mass would give again.  C_A of any symmetric matrix is skew,
 * so with the damping off d/dt (1/2 nu^T M nu) = nu^T tau still: the
 * energy (plant_energy, with M_A) is conserved. */
#include <math.h>
#include <string.h>

#include "plant_internal.h"

typedef struct {
  double pos[3], quat[4], nu[6];
} xs_t;

/* What stays the same over the four evaluations of one step: the mass
 * properties and matrix at the step's actuator positions, the inverse of
 * the whole mass matrix (M_RB + M_A)^-1, the thrust (plant_force_thruster
 * at rpm, T = kt n|n|; an open-water curve's depends on the advance speed
 * and is made at each evaluation): in a plant_step_cache_t, the caller's
 * or the step's own. */
typedef struct {
  const plant_model_t *m;
  const plant_step_cache_t *k;
  double rudder, rpm;
} ctx_t;

static void current_body(const plant_model_t *m, double R[3][3], double depth, double vcb[3],
                         double dvcb_dz[3]) {
  if (m->env.n_current == 0) {
    for (int i = 0; i < 3; i++)
      vcb[i] = dvcb_dz[i] = 0.0;
    return;
  }
  double cn, ce, cn2, ce2;
  plant_env_current2(&m->env, depth, 0.01, &cn, &ce, &cn2, &ce2);
  double dn = (cn2 - cn) / 0.01, de = (ce2 - ce) / 0.01;
  for (int i = 0; i < 3; i++) {
    vcb[i] = R[0][i] * cn + R[1][i] * ce;
    dvcb_dz[i] = R[0][i] * dn + R[1][i] * de;
  }
}

/* Evaluates the state derivative; fills forces and the evaluation record
 * when asked (outputs). */
static void deriv(const ctx_t *c, const xs_t *x, xs_t *dx, plant_forces_t *forces,
                  plant_eval_t *ev_out, double *frac_out) {
  const plant_model_t *m = c->m;
  plant_eval_t e;
  la_quat_to_R_any(x->quat, e.R); /* the stages' quaternions are not normalised */
  e.depth = x->pos[2];
  e.mp = &c->k->mp;
  e.rudder = c->rudder;
  e.rpm = c->rpm;
  double vcb[3], dvcb[3];
  current_body(m, e.R, e.depth, vcb, dvcb);
  for (int i = 0; i < 6; i++) {
    e.nu[i] = x->nu[i];
    e.nu_r[i] = x->nu[i] - (i < 3 ? vcb[i] : 0.0);
  }
  for (int i = 0; i < 3; i++)
    e.vel_ned[i] = e.R[i][0] * x->nu[0] + e.R[i][1] * x->nu[1] + e.R[i][2] * x->nu[2];

  plant_forces_t f;
  double frac = plant_force_hydrostatic(m, &e, f.hydrostatic);
  plant_force_hydrodynamic(m, e.nu_r, c->rudder, f.hydrodynamic);
  if (m->p.thruster_diameter > 0.0)
    plant_force_thruster(m, c->rpm, e.nu_r[0], f.thruster); /* depends on the advance speed */
  else
    memcpy(f.thruster, c->k->thrust, sizeof f.thruster);
  if (frac < 1.0) {
    /* at the surface the water's forces act on the part of the hull that is
     * in it: drag, lift, damping and thrust scale with the submerged
     * fraction, and are gone out of the water */
    for (int i = 0; i < 6; i++) {
      f.hydrodynamic[i] *= frac;
      f.thruster[i] *= frac;
    }
  }
  plant_force_contact(m, &e, f.contact);
  for (int i = 0; i < 6; i++)
    f.total[i] = f.hydrostatic[i] + f.hydrodynamic[i] + f.thruster[i] + f.contact[i];

  double crb[6], ca[6];
  plant_coriolis_rb(c->k->M_RB, e.nu, crb);
  plant_coriolis_added(m, e.nu_r, ca);
  double rhs[6];
  for (int i = 0; i < 6; i++)
    rhs[i] = f.total[i] - crb[i] - ca[i];
  if (m->env.n_current > 0) {
    /* nu_c_dot for a current fixed in NED: -w x v_cb + R^T dv_c/dz * z_dot */
    double ncd[6] = {0, 0, 0, 0, 0, 0}, wxv[3], mac[6];
    la_cross(&x->nu[3], vcb, wxv);
    for (int i = 0; i < 3; i++)
      ncd[i] = -wxv[i] + dvcb[i] * e.vel_ned[2];
    plant_mul_added(m, ncd, mac);
    for (int i = 0; i < 6; i++)
      rhs[i] += mac[i];
  }
  for (int i = 0; i < 6; i++) {
    double s = 0.0;
    for (int j = 0; j < 6; j++)
      s += c->k->Minv[i][j] * rhs[j];
    dx->nu[i] = s;
  }
  for (int i = 0; i < 3; i++)
    dx->pos[i] = e.vel_ned[i];
  const double *q = x->quat, *w = &x->nu[3];
  dx->quat[0] = 0.5 * (-q[1] * w[0] - q[2] * w[1] - q[3] * w[2]);
  dx->quat[1] = 0.5 * (q[0] * w[0] + q[2] * w[2] - q[3] * w[1]);
  dx->quat[2] = 0.5 * (q[0] * w[1] + q[3] * w[0] - q[1] * w[2]);
  dx->quat[3] = 0.5 * (q[0] * w[2] + q[1] * w[1] - q[2] * w[0]);
  if (forces) *forces = f;
  if (ev_out) *ev_out = e;
  if (frac_out) *frac_out = frac;
}

/* Makes k's matrices for the actuator positions of s. */
static int cache_fill(plant_step_cache_t *k, const plant_model_t *m, const plant_state_t *s) {
  plant_mass_properties(m, s->ballast, s->shifter, &k->mp);
  plant_mrb(&k->mp, k->M_RB);
  plant_force_thruster(m, s->rpm, 0.0, k->thrust);
  double M[6][6];
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++)
      M[i][j] = k->M_RB[i][j] + m->M_A[i][j];
  /* M_RB's top-left block is m I: with M_A in its pattern, M's is diagonal,
   * and the inverse through that block's Schur complement does */
  if (m->M_A_sparse) return la_inv6_spd_diag11((const double(*)[6])M, k->Minv);
  if (la_chol6(M) != 0) return -1;
  la_chol6_inverse((const double(*)[6])M, k->Minv);
  return 0;
}

void plant_step_cache_reset(plant_step_cache_t *c) {
  if (c) memset(c, 0, sizeof *c);
}

/* The step's context for s: from the cache when it was made for the same
 * inputs, else made (into the cache, or into own when there is none). */
static int ctx_init(ctx_t *c, const plant_model_t *m, const plant_state_t *s,
                    plant_step_cache_t *cache, plant_step_cache_t *own) {
  c->m = m;
  c->rudder = s->rudder;
  c->rpm = s->rpm;
  double key[5] = {s->ballast, s->shifter, s->rpm, m->env.density, m->env.gravity};
  if (cache && cache->valid && cache->m == m && memcmp(cache->key, key, sizeof key) == 0) {
    c->k = cache;
    return 0;
  }
  plant_step_cache_t *k = cache ? cache : own;
  k->valid = 0;
  if (cache_fill(k, m, s) != 0) return -1;
  k->m = m;
  memcpy(k->key, key, sizeof key);
  k->valid = 1;
  c->k = k;
  return 0;
}

static double clampd(double x, double lo, double hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}

/* Moves x toward target at rate (0 = at once), within [lo, hi]. */
static double slew(double x, double target, double rate, double dt, double lo, double hi) {
  target = clampd(target, lo, hi);
  if (!(rate > 0.0)) return target;
  double step = rate * dt, d = target - x;
  if (d > step) d = step;
  if (d < -step) d = -step;
  return clampd(x + d, lo, hi);
}

static void axpy(xs_t *out, const xs_t *x, double h, const xs_t *d) {
  for (int i = 0; i < 3; i++)
    out->pos[i] = x->pos[i] + h * d->pos[i];
  for (int i = 0; i < 4; i++)
    out->quat[i] = x->quat[i] + h * d->quat[i];
  for (int i = 0; i < 6; i++)
    out->nu[i] = x->nu[i] + h * d->nu[i];
}

int plant_step(const plant_model_t *m, plant_state_t *s, const plant_cmd_t *cmd, double dt) {
  return plant_step_cached(m, s, cmd, dt, NULL);
}

int plant_step_cached(const plant_model_t *m, plant_state_t *s, const plant_cmd_t *cmd, double dt,
                      plant_step_cache_t *cache) {
  if (!(dt > 0.0) || !isfinite(dt)) return PLANT_EINVAL;
  const plant_params_t *p = &m->p;
  plant_state_t n = *s;
  /* Pumping out (b increasing) works against the sea pressure: slower at
   * depth.  Letting oil back in is not slowed. */
  double brate = p->ballast_rate, btarget = cmd->ballast;
  if (p->ballast_stall_pressure > 0.0 && cmd->ballast > s->ballast && s->pos[2] > 0.0) {
    plant_water_t w;
    plant_water_at(m, s->pos[2], &w); /* the sea pressure, uniform water or a column */
    double k = 1.0 - w.p / p->ballast_stall_pressure;
    if (k > 0.0)
      brate *= k;
    else
      btarget = s->ballast; /* at and beyond the stall pressure the pump stalls */
  }
  n.ballast = slew(s->ballast, btarget, brate, dt, p->ballast_min, p->ballast_max);
  n.shifter = slew(s->shifter, cmd->shifter, p->shifter_rate, dt, p->shifter_min, p->shifter_max);
  n.rudder = slew(s->rudder, cmd->rudder, p->rudder_rate, dt, -p->rudder_max, p->rudder_max);
  double rpm_t = clampd(cmd->rpm, -p->thruster_max, p->thruster_max);
  n.rpm = rpm_t + (s->rpm - rpm_t) * exp(-dt / p->thruster_tau);

  ctx_t c;
  plant_step_cache_t own;
  if (ctx_init(&c, m, &n, cache, &own) != 0) return PLANT_ENUMERIC;
  xs_t x, k1, k2, k3, k4, t;
  memcpy(x.pos, s->pos, sizeof x.pos);
  memcpy(x.quat, s->quat, sizeof x.quat);
  memcpy(x.nu, s->nu, sizeof x.nu);
  deriv(&c, &x, &k1, NULL, NULL, NULL);
  axpy(&t, &x, 0.5 * dt, &k1);
  deriv(&c, &t, &k2, NULL, NULL, NULL);
  axpy(&t, &x, 0.5 * dt, &k2);
  deriv(&c, &t, &k3, NULL, NULL, NULL);
  axpy(&t, &x, dt, &k3);
  deriv(&c, &t, &k4, NULL, NULL, NULL);
  double h6 = dt / 6.0;
  for (int i = 0; i < 3; i++)
    n.pos[i] = x.pos[i] + h6 * (k1.pos[i] + 2 * k2.pos[i] + 2 * k3.pos[i] + k4.pos[i]);
  double qq = 0.0;
  for (int i = 0; i < 4; i++) {
    n.quat[i] = x.quat[i] + h6 * (k1.quat[i] + 2 * k2.quat[i] + 2 * k3.quat[i] + k4.quat[i]);
    qq += n.quat[i] * n.quat[i];
  }
  qq = 1.0 / sqrt(qq);
  for (int i = 0; i < 4; i++)
    n.quat[i] *= qq;
  for (int i = 0; i < 6; i++)
    n.nu[i] = x.nu[i] + h6 * (k1.nu[i] + 2 * k2.nu[i] + 2 * k3.nu[i] + k4.nu[i]);
  for (int i = 0; i < 3; i++)
    if (!isfinite(n.pos[i])) return PLANT_ENUMERIC;
  for (int i = 0; i < 6; i++)
    if (!isfinite(n.nu[i])) return PLANT_ENUMERIC;
  if (!isfinite(qq)) return PLANT_ENUMERIC;
  n.t = s->t + dt;
  *s = n;
  return PLANT_OK;
}

void plant_state_with_water(const plant_model_t *m, plant_state_t *s) {
  double cn, ce, R[3][3];
  plant_env_current(&m->env, s->pos[2], &cn, &ce);
  la_quat_to_R(s->quat, R);
  for (int i = 0; i < 3; i++) {
    s->nu[i] = R[0][i] * cn + R[1][i] * ce; /* R^T v_c */
    s->nu[3 + i] = 0.0;
  }
}

void plant_state_init(const plant_model_t *m, plant_state_t *s, double depth, double roll,
                      double pitch, double yaw, double ballast, double shifter) {
  memset(s, 0, sizeof *s);
  s->pos[2] = depth;
  plant_quat_from_euler(roll, pitch, yaw, s->quat);
  s->ballast = clampd(ballast, m->p.ballast_min, m->p.ballast_max);
  s->shifter = clampd(shifter, m->p.shifter_min, m->p.shifter_max);
}

void plant_outputs(const plant_model_t *m, const plant_state_t *s, plant_outputs_t *o) {
  memset(o, 0, sizeof *o);
  ctx_t c;
  xs_t x, d;
  memcpy(x.pos, s->pos, sizeof x.pos);
  memcpy(x.quat, s->quat, sizeof x.quat);
  memcpy(x.nu, s->nu, sizeof x.nu);
  plant_eval_t e;
  double frac = 1.0;
  plant_step_cache_t own;
  memset(&own.mp, 0, sizeof own.mp);
  c.k = &own;
  if (ctx_init(&c, m, s, NULL, &own) == 0) {
    deriv(&c, &x, &d, &o->forces, &e, &frac);
    memcpy(o->nu_dot, d.nu, sizeof o->nu_dot);
  } else {
    la_quat_to_R(s->quat, e.R);
    memcpy(e.nu_r, s->nu, sizeof e.nu_r);
    for (int i = 0; i < 3; i++)
      e.vel_ned[i] = e.R[i][0] * s->nu[0] + e.R[i][1] * s->nu[1] + e.R[i][2] * s->nu[2];
  }
  o->mp = c.k->mp;
  o->submerged = frac;
  plant_euler_from_quat(s->quat, &o->roll, &o->pitch, &o->yaw);
  o->depth = s->pos[2];
  o->altitude = m->env.seabed > 0.0 ? m->env.seabed - s->pos[2] : -1.0;
  memcpy(o->vel_ned, e.vel_ned, sizeof o->vel_ned);
  memcpy(o->nu_r, e.nu_r, sizeof o->nu_r);
  const double *v = e.nu_r;
  o->speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  o->alpha = atan2(v[2], v[0]);
  o->beta = o->speed > 1e-9 ? asin(v[1] / o->speed) : 0.0;
  o->horizontal_speed = hypot(e.vel_ned[0], e.vel_ned[1]);
  o->vertical_speed = e.vel_ned[2];
  o->path_angle = atan2(-e.vel_ned[2], o->horizontal_speed);
}

double plant_energy(const plant_model_t *m, const plant_state_t *s) {
  plant_mass_props_t mp;
  double M[6][6], R[3][3];
  plant_mass_properties(m, s->ballast, s->shifter, &mp);
  plant_mrb(&mp, M);
  la_quat_to_R(s->quat, R);
  double vcb[3], dv[3], nur[6];
  current_body(m, R, s->pos[2], vcb, dv);
  for (int i = 0; i < 6; i++)
    nur[i] = s->nu[i] - (i < 3 ? vcb[i] : 0.0);
  double ke = 0.0;
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++)
      ke += 0.5 * (s->nu[i] * M[i][j] * s->nu[j] + nur[i] * m->M_A[i][j] * nur[j]);
  double zg = s->pos[2] + R[2][0] * mp.r_G[0] + R[2][1] * mp.r_G[1] + R[2][2] * mp.r_G[2];
  double zb = s->pos[2] + R[2][0] * mp.r_B[0] + R[2][1] * mp.r_B[1] + R[2][2] * mp.r_B[2];
  return ke - mp.weight * zg + mp.buoyancy * zb;
}
