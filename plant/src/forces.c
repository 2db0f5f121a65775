/* External forces: hydrostatics (eq. 11-14), hull drag and damping
 * (eq. 15-16), body lift (eq. 21-23), the lifting surfaces (wing, tail fins,
 * rudder), thruster (eq. 19),
 * seabed contact.  All in body axes about the body origin. */
#include <math.h>
#include <string.h>

#include "plant_internal.h"

double plant_helmbold(double ar, double sweep) {
  /* a = 2 pi AR / (2 + sqrt(AR^2 (1 + tan^2 L) + 4)) */
  double t = tan(sweep);
  return 2.0 * PLANT_PI * ar / (2.0 + sqrt(ar * ar * (1.0 + t * t) + 4.0));
}

static void add_force_at(double tau[6], const double r[3], const double f[3]) {
  double mo[3];
  la_cross(r, f, mo);
  for (int i = 0; i < 3; i++) {
    tau[i] += f[i];
    tau[3 + i] += mo[i];
  }
}

double plant_force_hydrostatic(const plant_model_t *m, const plant_eval_t *e, double tau[6]) {
  const plant_mass_props_t *mp = e->mp;
  /* gravity direction in body axes: R^T e_z */
  double gb[3] = {e->R[2][0], e->R[2][1], e->R[2][2]};
  double B = mp->buoyancy, rB[3] = {mp->r_B[0], mp->r_B[1], mp->r_B[2]};
  double frac = 1.0, awp = 0.0, awp2 = 0.0;
  /* the local water: its density scales the buoyancy made at env.density;
   * the hull's own change of volume displaces it at the hull's centre */
  double wr = 1.0, dV = 0.0;
  if (m->local_water) {
    plant_water_t w;
    plant_water_at(m, e->depth, &w);
    wr = w.rho / m->env.density;
    dV = -m->p.hull_compressibility * w.p;
    if (m->env.n_water > 0)
      dV += m->p.hull_thermal_expansion * (w.ct - m->p.hull_reference_temperature);
    dV *= m->V_fix * w.rho * m->env.gravity; /* now the force, N */
    B *= wr;
  }
  double top = e->depth - fabs(e->R[2][0]) * m->half_length - m->r_max;
  if (!(m->options & PLANT_OPT_NO_SURFACE) && top < 0.0) {
    /* Partial submergence: integrate circular sections of the hull below
     * the free surface (roll's effect on the section is neglected). */
    /* sums over the strips: volume, its first moment along x, volume x
     * centroid drop (along gravity, so the moment's y and z and the rest of
     * x follow from it once), waterplane width and its second moment */
    double vs = 0.0, vx = 0.0, vdz = 0.0;
    for (int i = 0; i < PLANT_HULL_STRIPS; i++) {
      double r = m->strip_r[i], x = m->strip_x[i];
      double h = e->depth + e->R[2][0] * x; /* depth of the section centre */
      if (h >= r) {                         /* under water: its volume, its centroid on the axis */
        vs += m->strip_vol[i];
        vx += m->strip_volx[i];
        continue;
      }
      if (h <= -r) continue;
      /* circular segment below the surface, tabulated in t = h / r */
      double u = (h * m->strip_inv_r[i] + 1.0) * (0.5 * PLANT_SEGMENT_TABLE);
      int j = (int)u;
      if (j >= PLANT_SEGMENT_TABLE) j = PLANT_SEGMENT_TABLE - 1;
      double fr = u - j;
      const plant_segment_t *a = &m->segment[j];
      double v = m->strip_r2dx[i] * (a->area + fr * a->d_area);
      double wl = m->strip_rdx[i] * (a->width + fr * a->d_width);
      vdz += m->strip_r3dx[i] * (a->moment + fr * a->d_moment);
      vs += v;
      vx += v * x;
      awp += wl; /* waterplane */
      awp2 += wl * m->strip_x2[i];
    }
    double ms[3] = {vx + gb[0] * vdz, gb[1] * vdz, gb[2] * vdz};
    frac = vs / m->hull.volume;
    if (frac > 1.0) frac = 1.0;
    double rho_g = m->env.density * m->env.gravity * wr;
    double Bfix = rho_g * m->V_fix * frac;
    double Bvar =
        (m->p.ballast_kind == PLANT_BALLAST_BLADDER) ? rho_g * e->mp->volume * frac - Bfix : 0.0;
    B = Bfix + Bvar;
    for (int i = 0; i < 3; i++) {
      double rfix = vs > 0.0 ? ms[i] / vs : 0.0;
      rB[i] = B > 0.0 ? (Bfix * rfix + Bvar * m->p.ballast_r[i]) / B : 0.0;
    }
  }
  double fG[3], fB[3];
  for (int i = 0; i < 3; i++) {
    fG[i] = mp->weight * gb[i];
    fB[i] = -B * gb[i];
  }
  memset(tau, 0, sizeof(double) * 6);
  add_force_at(tau, mp->r_G, fG);
  add_force_at(tau, rB, fB);
  if (dV != 0.0) /* the fixed volume's centre is the body origin (eq. 27) */
    for (int i = 0; i < 3; i++)
      tau[i] -= dV * frac * gb[i];
  if (frac < 1.0 && !(m->options & PLANT_OPT_NO_DAMPING)) {
    /* Wave radiation damping of heave and pitch while the hull pierces
     * the surface: a fraction of critical damping of the waterplane
     * stiffness (the strip model has no free-surface waves of its own). */
    double rho_g = m->env.density * m->env.gravity;
    double ch = 2.0 * PLANT_SURFACE_DAMPING * sqrt(rho_g * awp * (mp->mass + m->M_A[2][2]));
    double cq = 2.0 * PLANT_SURFACE_DAMPING * sqrt(rho_g * awp2 * (mp->I_O[1][1] + m->M_A[4][4]));
    tau[2] -= ch * e->nu_r[2];
    tau[4] -= cq * e->nu_r[4];
  }
  return frac;
}

/* The flat plate past the stall angle (|alpha| = a > stall, sg its sign),
 * continuous with the polar at the stall angle. */
static void polar_stalled(const plant_polar_t *po, double a, double sg, double *cl, double *cd,
                          double *cm) {
  double s = sin(a), c = cos(a); /* one sincos; sin 2a = 2 sin a cos a */
  *cl = sg * po->cl_stall * (2.0 * s * c) / po->sin2_stall;
  double f = (s * s - po->sin_stall_sq) / po->cos_sq_stall;
  if (f < 0.0) f = 0.0;
  *cd = po->cd_stall + (1.2 - po->cd_stall) * f;
  *cm = (po->cm0 + sg * po->cm1 * po->stall) * c / po->cos_stall;
}

/* Lift, drag and moment coefficients of a lifting surface at angle alpha
 * (any value in (-pi, pi]): the polar up to the stall angle, a flat plate
 * beyond it, continuous at the stall angle. */
static inline void polar(const plant_polar_t *po, double alpha, double *cl, double *cd,
                         double *cm) {
  double a = fabs(alpha);
  if (a <= po->stall) {
    *cl = po->cl1 * alpha + po->cl2 * alpha * a;
    *cd = po->cd0 + po->cd2 * alpha * alpha;
    *cm = po->cm0 + po->cm1 * alpha;
    return;
  }
  polar_stalled(po, a, alpha < 0.0 ? -1.0 : 1.0, cl, cd, cm);
}

/* atan2(y, x): atan(y / x) where the flow comes from ahead (the usual
 * case, and the cheaper call). */
static inline double flow_angle(double y, double x) {
  return x > 0.0 ? atan(y / x) : atan2(y, x);
}

/* A horizontal pair of lifting surfaces (the wing, the tail fins), each
 * half at its spanwise centre (+-yc) with its local flow, less the
 * downwash: a vertical velocity of dw times the local axial speed (the
 * wing's induced velocity at the tail, tan eps = dw).  Adds to tau; returns
 * the pair's mean lift coefficient. */
static double pair_forces(const plant_polar_t *po, const double r[3], double yc, double q,
                          double chord, double dw, const double nu_r[6], double tau[6]) {
  double cl_sum = 0.0;
  for (int side = -1; side <= 1; side += 2) {
    double rp[3] = {r[0], r[1] + side * yc, r[2]};
    double wr[3];
    la_cross(&nu_r[3], rp, wr);
    double ul = nu_r[0] + wr[0], wl = nu_r[2] + wr[2] - dw * ul;
    double V2 = ul * ul + wl * wl;
    if (V2 < 1e-12) continue;
    double qV = q * sqrt(V2), alpha = flow_angle(wl, ul), cl, cd, cm;
    polar(po, alpha, &cl, &cd, &cm);
    cl_sum += cl;
    /* lift q V^2 cl normal to the local flow (ul, wl) / V, drag along it */
    double f[3] = {qV * (cl * wl - cd * ul), 0.0, -qV * (cl * ul + cd * wl)};
    add_force_at(tau, rp, f);
    tau[4] += q * V2 * chord * cm;
  }
  return 0.5 * cl_sum;
}

static void rudder_forces(const plant_model_t *m, const double nu_r[6], double delta,
                          double tau[6]) {
  const plant_params_t *p = &m->p;
  if (!(p->rudder_area > 0.0)) return;
  double wr[3];
  la_cross(&nu_r[3], p->rudder_r, wr);
  double ul = nu_r[0] + wr[0], vl = nu_r[1] + wr[1];
  double V2 = ul * ul + vl * vl;
  if (V2 < 1e-12) return;
  double beta = flow_angle(vl, ul);
  double a = beta + delta;
  if (a > PLANT_PI) a -= 2.0 * PLANT_PI;
  if (a < -PLANT_PI) a += 2.0 * PLANT_PI;
  double cl, cd, cm;
  polar(&m->rudder_polar, a, &cl, &cd, &cm);
  double qV = m->rudder_q * sqrt(V2);
  /* positive attack angle pushes the fin to port (-y): lift q V^2 cl
   * normal to the local flow (ul, vl) / V, drag along it */
  double f[3] = {qV * (cl * vl - cd * ul), -qV * (cl * ul + cd * vl), 0.0};
  add_force_at(tau, p->rudder_r, f);
}

void plant_force_hydrodynamic(const plant_model_t *m, const double nu_r[6], double rudder,
                              double tau[6]) {
  memset(tau, 0, sizeof(double) * 6);
  if (m->options & PLANT_OPT_NO_DAMPING) return;
  const plant_params_t *p = &m->p;
  double u = nu_r[0], v = nu_r[1], w = nu_r[2], pp = nu_r[3], q = nu_r[4], r = nu_r[5];
  const double *dq = m->d_quad;
  /* axial drag (eq. 15-16) */
  tau[0] += m->X_uu * u * fabs(u);
  /* hull cross-flow drag, strip integrals (quadratic damping) */
  tau[1] += -dq[1] * v * fabs(v) + m->Y_rr * r * fabs(r);
  tau[2] += -dq[2] * w * fabs(w) + m->Z_qq * q * fabs(q);
  tau[3] += -dq[3] * pp * fabs(pp);
  tau[4] += -dq[4] * q * fabs(q) + m->M_ww * w * fabs(w);
  tau[5] += -dq[5] * r * fabs(r) + m->N_vv * v * fabs(v);
  for (int i = 0; i < 6; i++)
    tau[i] -= p->d_lin[i] * nu_r[i];
  /* body lift (eq. 21-23): Y_uvl = Z_uwl = -1/2 rho d^2 c_yd, acting at x_c */
  double Yb = -m->body_lift * u * v, Zb = -m->body_lift * u * w;
  tau[1] += Yb;
  tau[2] += Zb;
  tau[4] += -p->x_body_lift * Zb;
  tau[5] += p->x_body_lift * Yb;
  double cl_wing = 0.0;
  if (p->wing_area > 0.0)
    cl_wing = pair_forces(&m->wing_polar, p->wing_r, m->wing_yc, m->wing_q, m->wing_chord, 0.0,
                          nu_r, tau);
  if (p->tail_area > 0.0)
    pair_forces(&m->tail_polar, p->tail_r, m->tail_yc, m->tail_q, 0.0, m->downwash * cl_wing, nu_r,
                tau);
  rudder_forces(m, nu_r, rudder, tau);
}

/* The open-water curve's zero-thrust advance ratio: the least positive
 * root of c0 + c1 J + c2 J^2; +inf when it has none. */
static double curve_zero_thrust(const double c[3]) {
  if (!(c[0] > 0.0)) return 0.0;
  if (c[2] == 0.0) return c[1] < 0.0 ? -c[0] / c[1] : HUGE_VAL;
  double disc = c[1] * c[1] - 4.0 * c[2] * c[0];
  if (disc < 0.0) return HUGE_VAL;
  /* c0 > 0: the product of the roots is c0 / c2; the positive one nearest 0 */
  double sq = sqrt(disc);
  double r1 = (-c[1] - sq) / (2.0 * c[2]), r2 = (-c[1] + sq) / (2.0 * c[2]);
  double lo = fmin(r1, r2), hi = fmax(r1, r2);
  return lo > 0.0 ? lo : (hi > 0.0 ? hi : HUGE_VAL);
}

void plant_force_thruster(const plant_model_t *m, double rpm, double u_r, double tau[6]) {
  memset(tau, 0, sizeof(double) * 6);
  const plant_params_t *p = &m->p;
  double thrust, torque;
  if (p->thruster_diameter > 0.0) {
    double n = rpm / 60.0, D = p->thruster_diameter, an = fabs(n);
    if (an == 0.0) return; /* (a NaN goes on, to be caught) */
    /* advance ratio of the propeller in the hull's wake, held on the
     * curve's measured side: J >= 0, and no braking thrust past J0 */
    double J = fmax(0.0, u_r * (1.0 - p->thruster_wake)) / (an * D);
    J = fmin(J, curve_zero_thrust(p->thruster_kt_curve));
    const double *a = p->thruster_kt_curve, *b = p->thruster_kq_curve;
    double kt = a[0] + J * (a[1] + J * a[2]), kq = b[0] + J * (b[1] + J * b[2]);
    double rn2D4 = m->env.density * n * an * D * D * D * D;
    thrust = rn2D4 * kt;
    torque = rn2D4 * D * kq;
  } else {
    double n2 = rpm * fabs(rpm);
    thrust = p->thruster_kt * n2;
    torque = p->thruster_kq * n2;
  }
  double f[3] = {thrust, 0.0, 0.0};
  add_force_at(tau, p->thruster_r, f);
  tau[3] -= torque; /* the propeller's reaction torque, on roll */
}

/* One contact point r (body axes), pen below a flat seabed, with its share
 * k and c of the keel line's spring and damper: their normal force N
 * pushes and never pulls, and Coulomb friction along the bed is bounded
 * by mu N; added to tau about the origin. */
static void contact_point(const plant_model_t *m, const plant_eval_t *e, const double r[3],
                          double pen, double k, double c, double tau[6]) {
  double wr[3], v[3];
  la_cross(&e->nu[3], r, wr); /* the point's velocity: v + w x r, in NED */
  for (int i = 0; i < 3; i++)
    v[i] = e->vel_ned[i] + e->R[i][0] * wr[0] + e->R[i][1] * wr[1] + e->R[i][2] * wr[2];
  double n = k * pen + c * v[2];
  if (!(n > 0.0)) return; /* the seabed pushes, never pulls */
  /* regularised Coulomb: mu N against the sliding direction above
   * PLANT_CONTACT_V_EPS, linear in the speed below it */
  double vt = sqrt(v[0] * v[0] + v[1] * v[1]);
  double ft = m->p.contact_friction * n / (vt > PLANT_CONTACT_V_EPS ? vt : PLANT_CONTACT_V_EPS);
  double fe[3] = {-ft * v[0], -ft * v[1], -n};
  double fb[3];
  for (int i = 0; i < 3; i++)
    fb[i] = e->R[0][i] * fe[0] + e->R[1][i] * fe[1] + e->R[2][i] * fe[2];
  add_force_at(tau, r, fb);
}

void plant_force_contact(const plant_model_t *m, const plant_eval_t *e, double tau[6]) {
  memset(tau, 0, sizeof(double) * 6);
  if (!(m->env.seabed > 0.0)) return;
  /* the hull touches the seabed along its keel line: the lowest point of
   * each strip's circular section (whatever the roll), each with the
   * strip's share dx / length of the stiffness and of the critical
   * damping of the whole mass on it, so that a hull lying on its cylinder
   * is held as one point of the full stiffness would hold it */
  double reach =
      m->hull.x_cb > m->hull.length - m->hull.x_cb ? m->hull.x_cb : m->hull.length - m->hull.x_cb;
  if (e->depth + reach + m->r_max <= m->env.seabed) return; /* far from it */
  double k = m->p.contact_stiffness > 0.0 ? m->p.contact_stiffness : PLANT_CONTACT_STIFFNESS;
  double c = 2.0 * sqrt(k * e->mp->mass);
  double share = m->strip_dx / m->hull.length;
  k *= share;
  c *= share;
  /* the section's lowest point is r along the vertical's projection on it */
  double gy = e->R[2][1], gz = e->R[2][2], n = sqrt(gy * gy + gz * gz);
  if (n > 1e-9) {
    gy /= n;
    gz /= n;
  } else { /* standing on its nose or tail: any point of the rim */
    gy = 0.0;
    gz = 1.0;
  }
  for (int i = 0; i < PLANT_HULL_STRIPS; i++) {
    double x = m->strip_x[i], ri = m->strip_r[i];
    double pen = e->depth + e->R[2][0] * x + ri * n - m->env.seabed;
    if (pen <= 0.0) continue; /* above the bed */
    double r[3] = {x, ri * gy, ri * gz};
    contact_point(m, e, r, pen, k, c, tau);
  }
}
