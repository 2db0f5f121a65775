/* Parameters, environment and the quantities derived from them at
 * initialisation: displacement, added mass (strip theory), damping
 * integrals, lift slopes. */
#include <math.h>
#include <string.h>

#include "hug/plant_water.h"
#include "plant_internal.h"

const char *plant_strerror(int err) {
  switch (err) {
  case PLANT_OK:
    return "ok";
  case PLANT_EINVAL:
    return "parameter out of its physical range";
  case PLANT_ENOCONV:
    return "solver did not converge";
  case PLANT_ERANGE:
    return "condition cannot be reached";
  case PLANT_ENUMERIC:
    return "state became non-finite";
  default:
    return "unknown plant error";
  }
}

void plant_params_default(plant_params_t *p) {
  memset(p, 0, sizeof *p);
  p->trim_density = 1025.0;
  p->wing_stall = 20.0 * PLANT_PI / 180.0;
  p->tail_stall = 20.0 * PLANT_PI / 180.0;
  p->rudder_stall = 25.0 * PLANT_PI / 180.0;
  p->cd_crossflow = 0.6;
  p->thruster_tau = 0.5;
  p->contact_friction = 0.5;
}

void plant_env_default(plant_env_t *e, double density) {
  memset(e, 0, sizeof *e);
  e->density = density;
  e->gravity = PLANT_G;
  e->seabed = 0.0;
}

/* The current at a depth, searching the profile from point `from` on (1 for
 * all of it); returns where the search stopped, from which a deeper depth
 * may go on. */
static size_t current_eval(const plant_env_t *e, double depth, size_t from, double *north,
                           double *east) {
  size_t n = e->n_current;
  const plant_current_point_t *c = e->current;
  if (n == 1 || depth <= c[0].depth) {
    *north = c[0].north;
    *east = c[0].east;
    return 1;
  }
  for (size_t i = from; i < n; i++) {
    if (depth <= c[i].depth) {
      double t = (depth - c[i - 1].depth) / (c[i].depth - c[i - 1].depth);
      *north = c[i - 1].north + t * (c[i].north - c[i - 1].north);
      *east = c[i - 1].east + t * (c[i].east - c[i - 1].east);
      return i;
    }
  }
  *north = c[n - 1].north;
  *east = c[n - 1].east;
  return n;
}

void plant_env_current(const plant_env_t *e, double depth, double *north, double *east) {
  if (e->n_current == 0) {
    *north = 0.0;
    *east = 0.0;
    return;
  }
  (void)current_eval(e, depth, 1, north, east);
}

void plant_env_current2(const plant_env_t *e, double depth, double dz, double *north, double *east,
                        double *north2, double *east2) {
  if (e->n_current == 0) {
    *north = *east = *north2 = *east2 = 0.0;
    return;
  }
  size_t from = current_eval(e, depth, 1, north, east);
  (void)current_eval(e, depth + dz, from, north2, east2);
}

static int finite_nonneg(double x) {
  return isfinite(x) && x >= 0.0;
}

/* A water profile: depths increasing from the surface down, TEOS-10's
 * range (hug/plant_water.h), at most PLANT_MAX_WATER_POINTS. */
static int check_water(const plant_env_t *env) {
  if (env->n_water > PLANT_MAX_WATER_POINTS) return 0;
  for (size_t i = 0; i < env->n_water; i++) {
    const plant_water_point_t *w = &env->water[i];
    if (!(w->depth >= 0.0 && w->depth < 12000.0) || !plant_sw_in_range(w->sa, w->ct, 0.0)) return 0;
    if (i > 0 && !(w->depth > env->water[i - 1].depth)) return 0;
  }
  return 1;
}

static int check_params(const plant_params_t *p, const plant_env_t *env) {
  if (!check_water(env)) return 0;
  if (env->n_water == 0 && !(env->density > 500.0 && env->density < 2000.0)) return 0;
  if (!(env->gravity > 0.0 && env->gravity < 100.0)) return 0;
  /* the hull: between rigid and four times as compressible as sea water */
  if (!(p->hull_compressibility >= 0.0 && p->hull_compressibility < 2e-9)) return 0;
  if (!(fabs(p->hull_thermal_expansion) < 1e-3)) return 0;
  if (!(fabs(p->hull_reference_temperature) < 100.0)) return 0;
  for (size_t i = 1; i < env->n_current; i++)
    if (!(env->current[i].depth > env->current[i - 1].depth)) return 0;
  if (env->n_current > PLANT_MAX_CURRENT_POINTS) return 0;
  if (!(p->fixed.mass > 0.0) || !finite_nonneg(p->moving.mass)) return 0;
  for (int i = 0; i < 3; i++)
    if (!finite_nonneg(p->fixed.inertia[i]) || !finite_nonneg(p->moving.inertia[i])) return 0;
  if (p->shifter_min > p->shifter_max || p->ballast_min > p->ballast_max) return 0;
  if (!finite_nonneg(p->shifter_rate) || !finite_nonneg(p->ballast_rate) ||
      !finite_nonneg(p->ballast_stall_pressure) || !finite_nonneg(p->rudder_rate) ||
      !finite_nonneg(p->rudder_max))
    return 0;
  if (!finite_nonneg(p->cd_axial) || !finite_nonneg(p->cd_crossflow) ||
      !finite_nonneg(p->c_body_lift))
    return 0;
  if (p->wing_area > 0.0 && !(p->wing_span > 0.0)) return 0;
  if (p->rudder_area > 0.0 && !(p->rudder_span > 0.0)) return 0;
  if (!finite_nonneg(p->tail_area) || !finite_nonneg(p->tail_cd0) || !finite_nonneg(p->rudder_cd0))
    return 0;
  if (p->tail_area > 0.0 && !(p->tail_span > 0.0)) return 0;
  if (!(p->tail_stall > 0.0 && p->tail_stall < 0.5 * PLANT_PI)) return 0;
  if (!(fabs(p->tail_sweep) < 0.5 * PLANT_PI) || !(fabs(p->rudder_sweep) < 0.5 * PLANT_PI))
    return 0;
  if (!(p->wing_stall > 0.0 && p->wing_stall < 0.5 * PLANT_PI)) return 0;
  if (!(p->rudder_stall > 0.0 && p->rudder_stall < 0.5 * PLANT_PI)) return 0;
  if (!(p->thruster_tau > 0.0) || !finite_nonneg(p->thruster_max) || !finite_nonneg(p->thruster_kt))
    return 0;
  if (!finite_nonneg(p->thruster_diameter) || !(p->thruster_wake >= 0.0 && p->thruster_wake < 1.0))
    return 0;
  for (int i = 0; i < 3; i++)
    if (!isfinite(p->thruster_kt_curve[i]) || !isfinite(p->thruster_kq_curve[i])) return 0;
  if (p->thruster_diameter > 0.0 && !(p->thruster_kt_curve[0] > 0.0)) return 0;
  if (!finite_nonneg(p->displaced_volume)) return 0;
  if (!finite_nonneg(p->contact_stiffness) || !finite_nonneg(p->contact_friction)) return 0;
  return 1;
}

/* A horizontal pair of flat plates (the wing, the tail fins) of total area
 * and span at x: its added mass in heave (rho pi c^2 / 4 per metre of span)
 * and pitch, and in roll about the axis.  Inertia only (M_A, not
 * M_A_hull): the plate's lift at its aerodynamic centre already is its
 * whole moment in the flow. */
static void plate_pair(double A[6][6], double rho, double area, double span, double x) {
  double c = area / span, s = span;
  double mw = rho * PLANT_PI * 0.25 * c * c * s;
  A[2][2] += mw;
  A[2][4] -= x * mw;
  A[4][2] -= x * mw;
  A[4][4] += x * x * mw;
  A[3][3] += rho * PLANT_PI * 0.25 * c * c * s * s * s / 12.0;
}

/* Added-mass matrix: strip theory over the hull for sway, heave, pitch and
 * yaw (per unit length rho pi r^2, Newman 1977; as Prestero 2001 for
 * REMUS), Lamb's k1 of the prolate spheroid of the same length and
 * diameter for surge (Blevins), flat plates for the wing (heave, roll) and
 * the rudder (sway, yaw).  M_A_hull is the hull's part alone, before the
 * plates are added: the Munk and Coriolis terms C_A are built from it.  In
 * potential flow the moment of a plate about its mid-chord is the same
 * with and without circulation (Blasius' theorem), rho pi c^2/4
 * U^2 alpha per metre of span: the lift at the quarter chord,
 * pi rho U^2 c alpha per metre at c/4 ahead of mid-chord, is that moment
 * already, so a plate's (m33 - m11) u w must not be added to it again. */
static void added_mass_strip(plant_model_t *m) {
  const plant_params_t *p = &m->p;
  double rho = m->env.density;
  double(*A)[6] = m->M_A;
  memset(A, 0, sizeof m->M_A);
  const int n = 2000;
  double l = m->hull.length, dx = l / n, i0 = 0, i1 = 0, i2 = 0;
  for (int i = 0; i < n; i++) {
    double xi = (i + 0.5) * dx;
    double r = plant_hull_radius(&p->hull, xi);
    double x = m->hull.x_cb - xi;
    double ma = rho * PLANT_PI * r * r * dx;
    i0 += ma;
    i1 += ma * x;
    i2 += ma * x * x;
  }
  double as = 0.5 * l, bs = 0.5 * p->hull.d;
  double e = sqrt(1.0 - (bs / as) * (bs / as));
  double a0 = 2.0 * (1.0 - e * e) / (e * e * e) * (0.5 * log((1.0 + e) / (1.0 - e)) - e);
  double k1 = a0 / (2.0 - a0);
  A[0][0] = k1 * rho * (4.0 / 3.0) * PLANT_PI * as * bs * bs;
  A[1][1] = A[2][2] = i0;
  A[4][4] = A[5][5] = i2;
  A[1][5] = A[5][1] = i1;
  A[2][4] = A[4][2] = -i1;
  memcpy(m->M_A_hull, A, sizeof m->M_A_hull);
  if (p->wing_area > 0.0) plate_pair(A, rho, p->wing_area, p->wing_span, p->wing_r[0]);
  if (p->tail_area > 0.0) plate_pair(A, rho, p->tail_area, p->tail_span, p->tail_r[0]);
  if (p->rudder_area > 0.0) {
    /* a vertical plate, its span centred at the position's height z: the
     * strip at height z' moves sideways at v + x r - z' p, so the plate's
     * added mass is mr J^T J with J = (0, 1, 0, -z, 0, x), and in roll
     * mr s^2 / 12 about its own mid-span besides */
    double c = p->rudder_area / p->rudder_span, s = p->rudder_span;
    double mr = rho * PLANT_PI * 0.25 * c * c * s, x = p->rudder_r[0], z = p->rudder_r[2];
    A[1][1] += mr;
    A[1][5] += x * mr;
    A[5][1] += x * mr;
    A[5][5] += x * x * mr;
    A[1][3] -= z * mr;
    A[3][1] -= z * mr;
    A[3][5] -= x * z * mr;
    A[5][3] -= x * z * mr;
    A[3][3] += mr * (z * z + s * s / 12.0);
  }
}

static void polar_init(plant_polar_t *po, double cl1, double cl2, double cd0, double cd2,
                       double cm0, double cm1, double stall) {
  po->cl1 = cl1;
  po->cl2 = cl2;
  po->cd0 = cd0;
  po->cd2 = cd2;
  po->cm0 = cm0;
  po->cm1 = cm1;
  po->stall = stall;
  po->cl_stall = cl1 * stall + cl2 * stall * stall;
  po->cd_stall = cd0 + cd2 * stall * stall;
  double ss = sin(stall);
  po->sin2_stall = sin(2.0 * stall);
  po->sin_stall_sq = ss * ss;
  po->cos_sq_stall = 1.0 - ss * ss;
  po->cos_stall = cos(stall);
}

/* Lifting-line induced drag of a surface of lift slope a and aspect ratio
 * ar, as the polar's cd2: C_Di = (a alpha)^2 / (pi e AR). */
static double induced_cd2(double a, double ar) {
  return a * a / (PLANT_PI * PLANT_SPAN_EFFICIENCY * ar);
}

/* Where each half of a pair of span b meets the flow (pair_forces): at
 * the root mean square of |y| over the span, b / (2 sqrt 3), not at the
 * half's centroid b/4.  A half's forces from a rate there, times their
 * arm there, go with y^2: strip theory's integral c y^2 dy = S b^2 / 12
 * for the roll damping (and the yaw-roll products), where b/4 gives
 * 3/4 of it; forces of a uniform flow do not depend on the station. */
static double pair_station(double b) {
  return b / (2.0 * sqrt(3.0));
}

/* What the step needs that depends on the parameters and the density only
 * (plant_model_t, "constants of the step"). */
static void step_constants(plant_model_t *m) {
  const plant_params_t *p = &m->p;
  double rho = m->env.density;
  m->M_A_sparse = 1;
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      int kept = i == j || (i == 1 && j == 5) || (i == 5 && j == 1) || (i == 2 && j == 4) ||
                 (i == 4 && j == 2);
      /* the rudder's sway-roll and roll-yaw couplings, in M_A only */
      int rudder =
          (i == 1 && j == 3) || (i == 3 && j == 1) || (i == 3 && j == 5) || (i == 5 && j == 3);
      if (!kept && !rudder && m->M_A[i][j] != 0.0) m->M_A_sparse = 0;
      if (!kept && m->M_A_hull[i][j] != 0.0) m->M_A_sparse = 0;
    }
  plant_mass_fixed(m);
  for (int i = 0; i < PLANT_HULL_STRIPS; i++) {
    double r = m->strip_r[i];
    m->strip_vol[i] = PLANT_PI * r * r * m->strip_dx;
    m->strip_volx[i] = m->strip_vol[i] * m->strip_x[i];
    m->strip_r2dx[i] = r * r * m->strip_dx;
    m->strip_r3dx[i] = m->strip_r2dx[i] * r;
    m->strip_rdx[i] = r * m->strip_dx;
    m->strip_x2[i] = m->strip_x[i] * m->strip_x[i];
  }
  m->half_length = 0.5 * m->hull.length;
  double wing_cd2 = p->wing_cd2;
  m->downwash = 0.0;
  if (p->wing_area > 0.0) {
    double ar = p->wing_span * p->wing_span / p->wing_area;
    m->wing_chord = p->wing_area / p->wing_span;
    m->wing_yc = pair_station(p->wing_span);
    m->wing_q = 0.5 * rho * 0.5 * p->wing_area;
    /* a wing from its planform alone (no polar given): lifting-line drag */
    if (p->wing_cl1 == 0.0 && p->wing_cl2 == 0.0 && p->wing_cd2 == 0.0)
      wing_cd2 = induced_cd2(m->wing_cl1, ar);
    m->downwash = 2.0 / (PLANT_PI * ar);
  }
  polar_init(&m->wing_polar, m->wing_cl1, p->wing_cl2, p->wing_cd0, wing_cd2, p->wing_cm0,
             p->wing_cm1, p->wing_stall);
  double tail_cd2 = 0.0;
  if (p->tail_area > 0.0) {
    m->tail_yc = pair_station(p->tail_span);
    m->tail_q = 0.5 * rho * 0.5 * p->tail_area;
    tail_cd2 = induced_cd2(m->tail_cl1, p->tail_span * p->tail_span / p->tail_area);
  }
  polar_init(&m->tail_polar, m->tail_cl1, 0.0, p->tail_cd0, tail_cd2, 0.0, 0.0, p->tail_stall);
  double rudder_cd2 = 0.0;
  if (p->rudder_area > 0.0) {
    /* induced drag with the hull as reflection plane (effective AR doubled) */
    rudder_cd2 = induced_cd2(m->rudder_cl1, 2.0 * p->rudder_span * p->rudder_span / p->rudder_area);
    m->rudder_q = 0.5 * rho * p->rudder_area;
  }
  polar_init(&m->rudder_polar, m->rudder_cl1, 0.0, p->rudder_cd0, rudder_cd2, 0.0, 0.0,
             p->rudder_stall);
}

/* CT and SA of the profile at a depth: linear between points, constant
 * beyond the ends. */
static void water_profile(const plant_env_t *e, double z, double *ct, double *sa) {
  const plant_water_point_t *w = e->water;
  size_t n = e->n_water, i = 1;
  if (z <= w[0].depth || n == 1) {
    *ct = w[0].ct;
    *sa = w[0].sa;
    return;
  }
  while (i < n && z > w[i].depth)
    i++;
  if (i == n) {
    *ct = w[n - 1].ct;
    *sa = w[n - 1].sa;
    return;
  }
  double t = (z - w[i - 1].depth) / (w[i].depth - w[i - 1].depth);
  *ct = w[i - 1].ct + t * (w[i].ct - w[i - 1].ct);
  *sa = w[i - 1].sa + t * (w[i].sa - w[i - 1].sa);
}

/* The column's table: pressure by the trapezoidal integral of rho g over
 * each metre, the density there at that pressure (two passes of the
 * fixed point, to well below 1e-6 kg/m^3). */
static void water_table(plant_model_t *m) {
  const plant_env_t *e = &m->env;
  double g = e->gravity, p = 0.0, rho_prev = 0.0;
  for (int i = 0; i < PLANT_WATER_TABLE; i++) {
    double ct, sa;
    water_profile(e, (double)i, &ct, &sa);
    double rho = plant_sw_rho(sa, ct, 0.0);
    if (i > 0) {
      for (int k = 0; k < 3; k++) {
        double pi = p + 0.5 * g * (rho_prev + rho);
        rho = plant_sw_rho(sa, ct, pi * 1e-4);
      }
      p += 0.5 * g * (rho_prev + rho);
    }
    m->water_rho[i] = rho;
    m->water_p[i] = p;
    m->water_ct[i] = ct;
    m->water_sa[i] = sa;
    rho_prev = rho;
  }
}

void plant_water_at(const plant_model_t *m, double depth, plant_water_t *w) {
  if (m->env.n_water == 0) {
    w->rho = m->env.density;
    w->p = depth > 0.0 ? m->env.density * m->env.gravity * depth : 0.0;
    w->ct = w->sa = NAN;
    return;
  }
  if (!(depth > 0.0)) {
    w->rho = m->water_rho[0];
    w->p = 0.0;
    w->ct = m->water_ct[0];
    w->sa = m->water_sa[0];
    return;
  }
  const int last = PLANT_WATER_TABLE - 1;
  int i = depth < (double)last ? (int)depth : last - 1;
  double f = depth - (double)i; /* beyond the table: > 1, the last metre's gradient */
  w->rho = m->water_rho[i] + f * (m->water_rho[i + 1] - m->water_rho[i]);
  w->p = m->water_p[i] + f * (m->water_p[i + 1] - m->water_p[i]);
  if (f > 1.0) f = 1.0;
  w->ct = m->water_ct[i] + f * (m->water_ct[i + 1] - m->water_ct[i]);
  w->sa = m->water_sa[i] + f * (m->water_sa[i + 1] - m->water_sa[i]);
}

int plant_init(plant_model_t *m, const plant_params_t *p, const plant_env_t *env,
               unsigned options) {
  if (!check_params(p, env)) return PLANT_EINVAL;
  memset(m, 0, sizeof *m);
  m->p = *p;
  m->env = *env;
  m->options = options;
  if (env->n_water > 0) {
    water_table(m);
    m->env.density = m->water_rho[0];
  }
  m->local_water = env->n_water > 0 || p->hull_compressibility > 0.0;
  if (plant_hull_properties(&p->hull, &m->hull) != PLANT_OK) return PLANT_EINVAL;
  m->V_fix = p->displaced_volume > 0.0 ? p->displaced_volume : m->hull.volume;
  double rho = m->env.density;

  if (p->added_mass_method == PLANT_ADDED_MASS_EXPLICIT) {
    for (int i = 0; i < 6; i++) {
      if (!finite_nonneg(p->added_mass[i])) return PLANT_EINVAL;
      m->M_A[i][i] = p->added_mass[i];
    }
    /* measured (or a lumped model's) added mass: the file's polar goes
     * with its Munk and Coriolis terms, nothing of it is split off */
    memcpy(m->M_A_hull, m->M_A, sizeof m->M_A_hull);
  } else {
    added_mass_strip(m);
  }

  /* hull strips (free surface) and cross-flow integrals (Prestero 2001) */
  double l = m->hull.length;
  m->strip_dx = l / PLANT_HULL_STRIPS;
  for (int i = 0; i < PLANT_HULL_STRIPS; i++) {
    double xi = (i + 0.5) * m->strip_dx;
    double r = plant_hull_radius(&p->hull, xi);
    m->strip_x[i] = m->hull.x_cb - xi;
    m->strip_r[i] = r;
    m->strip_inv_r[i] = r > 0.0 ? 1.0 / r : 0.0;
    if (r > m->r_max) m->r_max = r;
  }
  double s0 = 0, s1 = 0, s1a = 0, s3a = 0;
  const int nf = 2000;
  for (int i = 0; i < nf; i++) {
    double xi = (i + 0.5) * l / nf;
    double x = m->hull.x_cb - xi, a = 2.0 * plant_hull_radius(&p->hull, xi) * l / nf;
    s0 += a;
    s1 += a * x;
    s1a += a * x * fabs(x);
    s3a += a * fabs(x) * x * x;
  }
  for (int i = 0; i <= PLANT_SEGMENT_TABLE; i++) {
    double t = -1.0 + 2.0 * i / PLANT_SEGMENT_TABLE, k = 1.0 - t * t;
    if (k < 0.0) k = 0.0;
    m->segment[i].area = PLANT_PI - (acos(t) - t * sqrt(k));
    m->segment[i].moment = (2.0 / 3.0) * k * sqrt(k);
    m->segment[i].width = 2.0 * sqrt(k);
  }
  for (int i = 0; i < PLANT_SEGMENT_TABLE; i++) {
    plant_segment_t *a = &m->segment[i];
    const plant_segment_t *b = &m->segment[i + 1];
    a->d_area = b->area - a->area;
    a->d_moment = b->moment - a->moment;
    a->d_width = b->width - a->width;
  }
  double k = 0.5 * rho * p->cd_crossflow;
  double yv = k * s0, nr = k * s3a;
  m->Y_rr = -k * s1a;
  m->N_vv = -k * s1;
  m->Z_qq = k * s1a;
  m->M_ww = k * s1;
  double kp = 0.0;
  if (p->wing_area > 0.0) {
    /* flat-plate cross-flow of the wings in roll: int c |y|^3 dy */
    double c = p->wing_area / p->wing_span, hs = 0.5 * p->wing_span;
    kp = 0.5 * rho * 1.2 * c * hs * hs * hs * hs * 0.5;
  }
  double dq_default[6] = {0.0, yv, yv, kp, nr, nr};
  for (int i = 0; i < 6; i++)
    m->d_quad[i] = p->d_quad[i] > 0.0 ? p->d_quad[i] : dq_default[i];
  m->X_uu = -0.5 * rho * p->cd_axial * m->hull.frontal_area;
  m->body_lift = 0.5 * rho * p->hull.d * p->hull.d * p->c_body_lift;
  if (p->wing_area > 0.0)
    m->wing_cl1 = p->wing_cl1 != 0.0
                      ? p->wing_cl1
                      : plant_helmbold(p->wing_span * p->wing_span / p->wing_area, p->wing_sweep);
  if (p->tail_area > 0.0)
    m->tail_cl1 = p->tail_cl1 != 0.0
                      ? p->tail_cl1
                      : plant_helmbold(p->tail_span * p->tail_span / p->tail_area, p->tail_sweep);
  if (p->rudder_area > 0.0)
    m->rudder_cl1 = p->rudder_cl1 != 0.0
                        ? p->rudder_cl1
                        : plant_helmbold(2.0 * p->rudder_span * p->rudder_span / p->rudder_area,
                                         p->rudder_sweep);
  step_constants(m);
  return PLANT_OK;
}
