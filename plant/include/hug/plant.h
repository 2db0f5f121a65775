/*
 * hug/plant.h - 6-DOF model of a (hybrid) underwater glider.
 *
 * Pure C11 + libm.  No I/O, no clock, no allocation: every object is a
 * caller-owned, fixed-size struct.  All quantities are SI (m, s, rad, kg, N,
 * m^3) unless a name says otherwise (rpm is the only exception: thruster
 * speed is kept in revolutions per minute, as on the bus and in the paper).
 *
 * Frames (Fossen 2011): earth-fixed NED (x north, y east, z down, depth
 * positive); body x forward, y starboard, z down.  The body origin is the
 * centre of buoyancy of the fixed displacement (the hull) at zero ballast.
 * Euler angles are roll phi, pitch theta (nose up positive), yaw psi.
 *
 * Sign conventions of the actuators:
 *   ballast  b   > 0: more buoyant (pumped out, the vehicle rises), m^3
 *   shifter  x_m > 0: moving mass forward (nose down), m
 *   rudder   d_r > 0: turns the bow to starboard (yaw rate r > 0), rad
 *   thruster n   > 0: thrust forward, rpm
 *
 * Every function is deterministic: the same inputs give the same outputs,
 * bit for bit, on the same build.
 */
#ifndef HUG_PLANT_H
#define HUG_PLANT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- errors ------------------------------------------------------------ */
enum {
  PLANT_OK = 0,
  PLANT_EINVAL = -1,   /* a parameter is out of its physical range */
  PLANT_ENOCONV = -2,  /* a solver did not converge */
  PLANT_ERANGE = -3,   /* the requested condition cannot be reached */
  PLANT_ENUMERIC = -4, /* the state became non-finite */
};
/* Returns a static string for a PLANT_* code; never NULL. */
const char *plant_strerror(int err);

#define PLANT_G 9.80665 /* standard gravity, m/s^2 (kgf definition) */
#define PLANT_MAX_CURRENT_POINTS 16
#define PLANT_MAX_WATER_POINTS 128 /* points of a temperature-salinity profile */
#define PLANT_WATER_TABLE 1001     /* the water column, tabulated 0..1000 m every metre */
#define PLANT_HULL_STRIPS 32
#define PLANT_SEGMENT_TABLE 1024
/* Span efficiency e of every lifting surface in its lifting-line induced
 * drag C_Di = C_L^2 / (pi e AR): a planar wing with a body (Raymer, Aircraft
 * Design, 12.6) */
#define PLANT_SPAN_EFFICIENCY 0.9

/* ---- parameters (what a vehicle file holds) ---------------------------- */

/* Myring hull profile (Myring 1976; paper eq. 1-2).  Nose over
 * [0, a - a_offset], cylinder of diameter d over b, tail over c - c_offset
 * ending with a cone of half-angle theta.  Overall length
 * l = a + b + c - a_offset - c_offset. */
typedef struct {
  double a, b, c;            /* nose, mid-body, tail lengths, m */
  double n;                  /* nose shape exponent (2 = ellipse) */
  double theta;              /* tail half-angle at the end, rad */
  double d;                  /* maximum diameter, m */
  double a_offset, c_offset; /* truncated nose / tail lengths, m */
} plant_myring_t;

/* Derived geometric properties of a Myring hull. */
typedef struct {
  double length;        /* m */
  double volume;        /* displaced volume of the envelope, m^3 */
  double wetted_area;   /* m^2 */
  double frontal_area;  /* pi d^2 / 4, m^2 */
  double planform_area; /* projected area, integral of 2 r dx, m^2 */
  double x_cb;          /* centre of buoyancy, m from the nose */
} plant_hull_props_t;

/* A rigid mass element: mass, position of its own centre of gravity in body
 * axes, and principal inertia about that centre (body-aligned). */
typedef struct {
  double mass;       /* kg */
  double r[3];       /* m */
  double inertia[3]; /* kg m^2, Ixx Iyy Izz */
} plant_mass_elem_t;

typedef enum {
  PLANT_BALLAST_BLADDER = 0, /* oil bladder: displaced volume changes (eq. 27) */
  PLANT_BALLAST_WATER = 1,   /* sea-water ballast: mass changes (Graver) */
} plant_ballast_kind_t;

typedef enum {
  PLANT_ADDED_MASS_STRIP = 0,    /* strip theory over the hull + wing plates */
  PLANT_ADDED_MASS_EXPLICIT = 1, /* the six diagonal terms given */
} plant_added_mass_method_t;

typedef struct {
  /* environment the vehicle is trimmed for */
  double trim_density; /* kg/m^3 */

  /* hull */
  plant_myring_t hull;
  double displaced_volume; /* m^3 at zero ballast; 0 = envelope of the hull */
  /* The hull's own volume (the fixed displacement) as it changes with the
   * water around it: V = V0 (1 - hull_compressibility p + hull_thermal_expansion
   * (T - hull_reference_temperature)), p the sea pressure, T the water's
   * temperature (the hull taken in equilibrium with it; only with a water
   * profile in env).  0, 0: a rigid hull. */
  double hull_compressibility;       /* 1/Pa */
  double hull_thermal_expansion;     /* 1/K */
  double hull_reference_temperature; /* degC, where displaced_volume is given */

  /* masses */
  plant_mass_elem_t fixed;         /* hull, structure, fixed equipment */
  plant_mass_elem_t moving;        /* battery on the shifter, at x_m = 0 */
  double shifter_min, shifter_max; /* travel along body x, m */
  double shifter_rate;             /* m/s */

  /* buoyancy engine */
  plant_ballast_kind_t ballast_kind;
  double ballast_min, ballast_max; /* m^3 (e.g. -450 cc .. +450 cc) */
  double ballast_rate;             /* m^3/s at the surface */
  double ballast_stall_pressure;   /* Pa of sea pressure at which pumping out
                                      stops (rate falls linearly with it);
                                      0 = the rate does not depend on depth */
  double ballast_r[3];             /* bladder / tank centre, m */
  double ballast_water_mass0;      /* water ballast at b = 0, kg (WATER only) */

  /* added mass */
  plant_added_mass_method_t added_mass_method;
  double added_mass[6]; /* EXPLICIT: X_udot..N_rdot magnitudes, kg, kg m^2 */

  /* hull hydrodynamics */
  double cd_axial;     /* axial drag coefficient on the frontal area (eq. 15-16) */
  double cd_crossflow; /* cross-flow drag coefficient of the hull sections */
  double c_body_lift;  /* Hoerner body-lift coefficient c_yd (eq. 21-22) */
  double x_body_lift;  /* x of the body-lift centre, m (eq. 23, x_c) */
  /* explicit quadratic damping overrides; 0 = computed from the hull */
  double d_quad[6]; /* |X_uu| unused; Y_vv Z_ww K_pp M_qq N_rr, SI */
  double d_lin[6];  /* linear damping magnitudes, N s/m, N m s/rad */

  /* Lifting surfaces: the wing pair, the horizontal tail fins (a pair) and
   * the rudder (one vertical all-moving fin).  Each is evaluated per half
   * (the rudder whole) at its aerodynamic centre with the local flow
   * (u + w x r, so that rotation gives damping): lift slope from the
   * planform by Helmbold's equation for swept finite wings unless given
   * (cl1 = 0), induced drag by lifting-line theory, C_Di = C_L^2 / (pi e AR)
   * with span efficiency PLANT_SPAN_EFFICIENCY: the tail's and the
   * rudder's always (with their lift slope), the wing's when it has no
   * polar (cl1, cl2 and cd2 all 0; else its cd2).  The tail sees the wing's downwash, a
   * vertical velocity of 2 C_L,wing / (pi AR_wing) times its axial speed
   * (lifting line, far field: tan eps = 2 C_L / (pi AR)).  A fin
   * on the hull has the hull as a reflection plane: the rudder's effective
   * aspect ratio is 2 span^2 / area.
   *
   * wing pair: polar C_L = cl1 a + cl2 a|a|, C_D = cd0 + cd2 a^2,
   * C_M = cm0 + cm1 a (about r, on area x mean chord) */
  double wing_area;  /* total planform, m^2 (polar reference area) */
  double wing_span;  /* tip to tip, m */
  double wing_sweep; /* rad */
  double wing_r[3];  /* aerodynamic centre, m */
  double wing_cl1;   /* per rad; 0 = Helmbold lift slope from span, area, sweep */
  double wing_cl2;   /* per rad^2 */
  double wing_cd0, wing_cd2;
  double wing_cm0, wing_cm1;
  double wing_stall; /* rad; |alpha| is limited to this in the polar */

  /* horizontal tail fins: a fixed pair on the hull, total planform area and
   * span tip to tip, as the wing's (aspect ratio span^2 / area: each fin
   * has the hull as reflection plane); no pitch moment about their own
   * aerodynamic centre (symmetric sections) */
  double tail_area, tail_span; /* m^2, m; area 0 = none */
  double tail_sweep;           /* rad, of the quarter-chord line */
  double tail_r[3];            /* aerodynamic centre of the pair, m */
  double tail_cl1;             /* per rad; 0 = Helmbold */
  double tail_cd0;             /* profile drag */
  double tail_stall;           /* rad */

  /* rudder */
  double rudder_area, rudder_span; /* m^2, m */
  double rudder_sweep;             /* rad */
  double rudder_r[3];              /* m */
  double rudder_cl1;               /* per rad; 0 = Helmbold */
  double rudder_cd0;               /* profile drag */
  double rudder_max;               /* rad */
  double rudder_rate;              /* rad/s */
  double rudder_stall;             /* rad */

  /* thruster, first-order rpm lag.  With thruster_diameter > 0 an
   * open-water curve: J = u_r (1 - w) / (|n| D) (n in rev/s, u_r the axial
   * speed through the water), K_T = kt_curve[0] + kt_curve[1] J +
   * kt_curve[2] J^2 and K_Q likewise, J held in [0, J0] (J0 the curve's
   * zero thrust: no braking thrust beyond it), T = rho n|n| D^4 K_T, and
   * -rho n|n| D^5 K_Q on roll (a right-handed propeller, turning about +x
   * for n > 0).  With thruster_diameter 0: T = kt n|n|, -kq n|n| on roll. */
  double thruster_kt;          /* N / rpm^2 (thruster_diameter 0) */
  double thruster_kq;          /* N m / rpm^2 (reaction torque on the hull, roll) */
  double thruster_tau;         /* s */
  double thruster_max;         /* rpm */
  double thruster_r[3];        /* m */
  double thruster_diameter;    /* m; 0 = no open-water curve */
  double thruster_wake;        /* wake fraction w, in [0, 1) */
  double thruster_kt_curve[3]; /* K_T(J) = c0 + c1 J + c2 J^2 */
  double thruster_kq_curve[3]; /* K_Q(J) = c0 + c1 J + c2 J^2 */

  /* seabed contact (plant_force_contact): springs and dampers along the
   * keel line, Coulomb friction bounded by contact_friction times each
   * point's normal force */
  double contact_stiffness; /* N/m, of the whole keel line; 0 = default */
  double contact_friction;  /* mu, >= 0; default 0.5 (plant_params_default) */
} plant_params_t;

/* Fills p with neutral defaults (zeros, trim_density 1025, wing and tail
 * stall 20 deg, rudder stall 25 deg, cd_crossflow 0.6, thruster_tau 0.5 s,
 * contact_friction 0.5).  A vehicle file
 * overrides it. */
void plant_params_default(plant_params_t *p);

/* ---- environment ------------------------------------------------------- */
typedef struct {
  double depth;       /* m */
  double north, east; /* current velocity, m/s */
} plant_current_point_t;

/* A point of a water profile: TEOS-10's variables (hug/plant_water.h). */
typedef struct {
  double depth; /* m */
  double ct;    /* Conservative Temperature, degC */
  double sa;    /* Absolute Salinity, g/kg */
} plant_water_point_t;

typedef struct {
  double density;   /* kg/m^3: the water's, uniform; with a profile, plant_init
                       sets it to the profile's density at the surface (the
                       hydrodynamic terms use it) */
  double gravity;   /* m/s^2 */
  double seabed;    /* seabed depth, m; <= 0 means none */
  size_t n_current; /* 0 = still water; else a profile, linear in depth */
  plant_current_point_t current[PLANT_MAX_CURRENT_POINTS];
  /* 0: water of one density; else a stratified, compressible column: CT and
   * SA linear in depth between the points (depths increasing), constant
   * beyond the first and the last; density by TEOS-10 at the local
   * pressure, pressure by integrating rho g over depth.  Buoyancy, the
   * depth sensor's pressure, the pump's back pressure and the hull's volume
   * use the local water. */
  size_t n_water;
  plant_water_point_t water[PLANT_MAX_WATER_POINTS];
} plant_env_t;

/* The water at a depth. */
typedef struct {
  double rho; /* kg/m^3 */
  double p;   /* sea pressure, Pa (0 at and above the surface) */
  double ct;  /* Conservative Temperature, degC (NAN without a profile) */
  double sa;  /* Absolute Salinity, g/kg (NAN without a profile) */
} plant_water_t;

/* Still water of the given density, standard gravity, no seabed. */
void plant_env_default(plant_env_t *e, double density);
/* Current at a depth, earth frame (north, east), m/s. */
void plant_env_current(const plant_env_t *e, double depth, double *north, double *east);

/* ---- model (parameters + everything derived from them) ----------------- */

/* Model switches, for analysis and invariants tests. */
enum {
  PLANT_OPT_NO_DAMPING = 1u << 0, /* no drag, lift, damping, rudder/wing forces */
  PLANT_OPT_NO_SURFACE = 1u << 1, /* never leaves the water (no free surface) */
};

typedef struct {
  double area;   /* submerged area */
  double moment; /* submerged area x depth of its centroid below the centre */
  double width;  /* waterplane width */
  /* the next sample's values less these (0 for the last sample): the step
   * of the linear interpolation, so that it costs one multiply-add */
  double d_area, d_moment, d_width;
} plant_segment_t;

/* The polar of a lifting surface (C_L = cl1 a + cl2 a|a|, C_D = cd0 + cd2 a^2,
 * C_M = cm0 + cm1 a up to the stall angle, a flat plate beyond it), with the
 * values at the stall angle that the flat-plate branch needs. */
typedef struct {
  double cl1, cl2, cd0, cd2, cm0, cm1, stall;
  double cl_stall, cd_stall; /* the polar's C_L and C_D at the stall angle */
  double sin2_stall;         /* sin(2 stall) */
  double sin_stall_sq;       /* sin^2(stall) */
  double cos_sq_stall;       /* 1 - sin^2(stall) */
  double cos_stall;          /* cos(stall) */
} plant_polar_t;

typedef struct {
  plant_params_t p;
  plant_env_t env;
  unsigned options;
  plant_hull_props_t hull;
  double V_fix;     /* fixed displaced volume, m^3 */
  double M_A[6][6]; /* added-mass matrix, positive-definite: the inertia (M nu_dot) */
  /* the hull's part of M_A (strip theory), without the lifting surfaces'
   * flat plates: the Munk and Coriolis terms C_A(nu_r) nu_r are built
   * from it, since a surface's lift at its aerodynamic centre already is
   * its whole potential-flow moment (Blasius); M_A itself with the
   * explicit method.  Symmetric, so C_A stays skew (nu^T C_A nu = 0) */
  double M_A_hull[6][6];
  /* quadratic damping magnitudes: Y_vv Z_ww K_pp M_qq N_rr (indices 1..5),
   * plus the coupled cross-flow terms */
  double d_quad[6];
  double Y_rr, Z_qq, M_ww, N_vv; /* from the hull cross-flow strip integral */
  double X_uu;                   /* axial drag, N s^2/m^2 (negative) */
  double body_lift;              /* 1/2 rho d^2 c_yd, N s^2/m^2 */
  double wing_cl1;               /* resolved lift slope */
  double tail_cl1;
  double rudder_cl1;
  /* hull strips, for partial submergence at the free surface */
  double strip_x[PLANT_HULL_STRIPS];     /* body x of the strip centre, m */
  double strip_r[PLANT_HULL_STRIPS];     /* radius, m */
  double strip_dx;                       /* m */
  double r_max;                          /* m */
  double strip_inv_r[PLANT_HULL_STRIPS]; /* 1/radius (0 for a zero radius) */
  /* a circle of radius 1 whose centre is t below the surface, t in [-1, 1]
   * (PLANT_SEGMENT_TABLE + 1 samples) */
  plant_segment_t segment[PLANT_SEGMENT_TABLE + 1];

  /* Constants of the step, derived by plant_init from the fields above so
   * that plant_step does not recompute them at every force evaluation.
   * Read-only: a caller that changes a parameter, the density or gravity
   * calls plant_init again (the current profile and the seabed of env may
   * be changed in place). */
  int M_A_sparse;                       /* 1: M_A_hull has no entries off the diagonal but (1,5),
                                           (5,1), (2,4), (4,2), and M_A none but those and the
                                           rudder's (1,3), (3,1), (3,5), (5,3), as both methods
                                           give: the step skips the rest */
  double fix_mass, fix_mr[3];           /* the fixed mass element: m, m r (eq. 25) */
  double fix_I[3][3];                   /* its inertia about the origin (eq. 26) */
  double strip_vol[PLANT_HULL_STRIPS];  /* pi r^2 dx: a submerged strip's volume, m^3 */
  double strip_volx[PLANT_HULL_STRIPS]; /* ... times its x, m^4 */
  double strip_r2dx[PLANT_HULL_STRIPS]; /* r^2 dx */
  double strip_r3dx[PLANT_HULL_STRIPS]; /* r^3 dx */
  double strip_rdx[PLANT_HULL_STRIPS];  /* r dx */
  double strip_x2[PLANT_HULL_STRIPS];   /* x^2, m^2 */
  double half_length;                   /* m */
  plant_polar_t wing_polar, tail_polar, rudder_polar; /* the lift slopes resolved */
  double wing_chord, wing_yc; /* mean chord; where a half wing meets the flow, b/(2 sqrt 3), m */
  double wing_q;              /* 1/2 rho (area / 2): a half wing's q S per (m/s)^2 */
  double tail_yc, tail_q;     /* the same for a tail fin */
  double downwash;            /* tan eps at the tail per wing C_L: 2 / (pi AR_wing) */
  double rudder_q;            /* 1/2 rho area */
  /* the water column (env.n_water > 0), every metre from the surface: density,
   * sea pressure, CT, SA; below the table the last metre's gradient goes on */
  int local_water; /* 1: buoyancy needs the water at depth */
  double water_rho[PLANT_WATER_TABLE], water_p[PLANT_WATER_TABLE];
  double water_ct[PLANT_WATER_TABLE], water_sa[PLANT_WATER_TABLE];
} plant_model_t;

/* Derives the model from parameters and environment.  Returns PLANT_OK or
 * PLANT_EINVAL (m is then unspecified).  No allocation. */
int plant_init(plant_model_t *m, const plant_params_t *p, const plant_env_t *env, unsigned options);

/* The water at a depth (m): from the column's table with a profile, else
 * env.density and p = rho g depth.  No allocation. */
void plant_water_at(const plant_model_t *m, double depth, plant_water_t *w);

/* Lift slope of a swept finite wing (Helmbold), per rad:
 * a = 2 pi AR / (2 + sqrt(AR^2 (1 + tan^2 sweep) + 4)). */
double plant_helmbold(double aspect_ratio, double sweep);

/* ---- hull -------------------------------------------------------------- */
/* Radius at xi metres from the nose; 0 outside [0, length]. */
double plant_hull_radius(const plant_myring_t *h, double xi);
/* Integrates the profile.  Returns PLANT_EINVAL for a non-physical hull. */
int plant_hull_properties(const plant_myring_t *h, plant_hull_props_t *out);

/* ---- mass properties (eq. 25-27) ---------------------------------------- */
typedef struct {
  double mass;      /* total rigid mass incl. water ballast, kg */
  double r_G[3];    /* centre of gravity, m */
  double I_O[3][3]; /* inertia tensor about the body origin, kg m^2 */
  double volume;    /* displaced volume, m^3 */
  double r_B[3];    /* centre of buoyancy, m */
  double weight;    /* N */
  double buoyancy;  /* N (fully submerged) */
} plant_mass_props_t;

void plant_mass_properties(const plant_model_t *m, double ballast, double shifter,
                           plant_mass_props_t *out);

/* ---- state, commands, stepping ----------------------------------------- */
typedef struct {
  double t;       /* s */
  double pos[3];  /* NED position of the body origin, m */
  double quat[4]; /* body-to-NED attitude, unit quaternion (w, x, y, z) */
  double nu[6];   /* u v w p q r, body frame, over ground */
  double ballast; /* m^3 */
  double shifter; /* m */
  double rudder;  /* rad */
  double rpm;     /* rpm */
} plant_state_t;

typedef struct {
  double ballast; /* m^3 target */
  double shifter; /* m target */
  double rudder;  /* rad target */
  double rpm;     /* rpm target */
} plant_cmd_t;

/* Sets s to rest at the given depth and attitude with the given actuator
 * positions (clamped to their ranges). */
void plant_state_init(const plant_model_t *m, plant_state_t *s, double depth, double roll,
                      double pitch, double yaw, double ballast, double shifter);

/* Sets s's velocity to the water's at its depth: at rest relative to the
 * water, so over the ground it drifts with the current (a vehicle let go in
 * a current).  Angular rates are set to 0.  Without a current, the same as
 * at rest. */
void plant_state_with_water(const plant_model_t *m, plant_state_t *s);

/* Advances s by dt seconds (fixed-step RK4; actuators move at their rates
 * toward cmd over the step).  Returns PLANT_OK, PLANT_EINVAL for dt <= 0, or
 * PLANT_ENUMERIC when the result is not finite (s is then unchanged).
 * No allocation, no I/O. */
int plant_step(const plant_model_t *m, plant_state_t *s, const plant_cmd_t *cmd, double dt);

/* What plant_step_cached() keeps from one step to the next: the mass
 * properties, the mass matrix and its inverse and the thrust, for the
 * actuator positions, model and environment they were made for.  Most
 * steps of a glide move no actuator, so most steps need none of them made
 * afresh.  Caller-owned; its fields are the plant's own.  Zero it (or
 * plant_step_cache_reset()) before the first step, and again after
 * plant_init() re-derives a model at the same address with other
 * parameters (a change of m->env.density or m->env.gravity alone is seen). */
typedef struct {
  int valid;
  const plant_model_t *m;
  double key[5]; /* ballast, shifter, rpm, density, gravity, compared bit for bit */
  plant_mass_props_t mp;
  double M_RB[6][6];
  double Minv[6][6];
  double thrust[6];
} plant_step_cache_t;

void plant_step_cache_reset(plant_step_cache_t *c);

/* plant_step() with the cache: the same result, bit for bit (what is kept
 * is what the step would make again from the same inputs).  cache may be
 * NULL (then it is plant_step()). */
int plant_step_cached(const plant_model_t *m, plant_state_t *s, const plant_cmd_t *cmd, double dt,
                      plant_step_cache_t *cache);

/* Generalised forces, body frame, about the origin. */
typedef struct {
  double hydrostatic[6];
  double hydrodynamic[6]; /* drag, lift, damping, wing, rudder */
  double thruster[6];
  double contact[6];
  double total[6]; /* sum of the above (excludes inertial terms) */
} plant_forces_t;

/* Outputs derived from a state (for sensors, telemetry, analysis). */
typedef struct {
  double roll, pitch, yaw; /* rad, yaw in [0, 2 pi) */
  double depth;            /* m, of the body origin */
  double altitude;         /* m above the seabed; < 0 when no seabed */
  double vel_ned[3];       /* over ground, m/s */
  double nu_r[6];          /* relative to the water */
  double speed;            /* |v_r|, m/s */
  double alpha, beta;      /* angle of attack, sideslip, rad */
  double path_angle;       /* flight path angle (over ground), rad, < 0 diving */
  double horizontal_speed; /* over ground, m/s */
  double vertical_speed;   /* down positive, m/s */
  double submerged;        /* submerged fraction of the hull volume, 0..1 */
  double nu_dot[6];        /* body acceleration over ground */
  plant_mass_props_t mp;
  plant_forces_t forces;
} plant_outputs_t;

void plant_outputs(const plant_model_t *m, const plant_state_t *s, plant_outputs_t *out);

/* Kinetic (rigid body + added mass) plus potential energy, J; potential is 0
 * with the origin at depth 0. */
double plant_energy(const plant_model_t *m, const plant_state_t *s);

/* Quaternion <-> Euler (ZYX). */
void plant_quat_from_euler(double roll, double pitch, double yaw, double q[4]);
void plant_euler_from_quat(const double q[4], double *roll, double *pitch, double *yaw);

/* ---- steady glide (eq. 3-7) -------------------------------------------- */
typedef struct {
  double path_angle;    /* rad, < 0 dive */
  double alpha;         /* rad */
  double pitch;         /* rad */
  double speed;         /* along the path, m/s */
  double horizontal;    /* m/s */
  double vertical;      /* down positive, m/s */
  double net_buoyancy;  /* (W - B)/g, kg; > 0 heavy (dive) */
  double ballast;       /* m^3 that gives that net buoyancy */
  double shifter;       /* m that trims the pitch moment */
  double lift, drag;    /* N */
  int shifter_in_range; /* 1 when the trim is inside the travel */
} plant_glide_t;

/* Equilibrium glide at path angle zeta for a given ballast volume (the net
 * buoyancy follows from the mass properties).  Uses the same force functions
 * as plant_step.  Returns PLANT_OK, PLANT_EINVAL (zeta of the wrong sign for
 * the ballast, or |zeta| not in (0, 90 deg)), PLANT_ERANGE (no angle of
 * attack gives that path angle) or PLANT_ENOCONV. */
int plant_glide_at_ballast(const plant_model_t *m, double zeta, double ballast, plant_glide_t *out);
/* Equilibrium glide at path angle zeta and speed V: solves alpha and the net
 * buoyancy (and the ballast) needed. */
int plant_glide_at_speed(const plant_model_t *m, double zeta, double speed, plant_glide_t *out);
/* Unit-speed lift, drag (N per (m/s)^2) and pitch moment (N m per (m/s)^2,
 * about the origin, the hull's Munk moment included) at angle of attack alpha in the
 * vertical plane, rates zero: the model's own force functions, so that the
 * analysis and the simulation agree. */
void plant_glide_coefficients(const plant_model_t *m, double alpha, double *lift, double *drag,
                              double *moment);
/* D/L on the side s (+1 dive, -1 climb) at |alpha| = a: the tan of the
 * path angle a steady glide at that angle of attack flies; +inf where the
 * lift does not hold that side. */
double plant_glide_drag_over_lift(const plant_model_t *m, double s, double a);
/* Unit-speed side force (N per (m/s)^2, +y) and yaw moment (N m per
 * (m/s)^2, about the origin, the hull's Munk moment included) at sideslip beta
 * (velocity (cos beta, sin beta, 0) relative to the water), rates and
 * rudder zero: the directional counterpart of plant_glide_coefficients.
 * dyaw/dbeta > 0 is directionally stable (the bow turns into the flow). */
void plant_sideslip_coefficients(const plant_model_t *m, double beta, double *side, double *yaw);
/* Horizontal distance of one dive from the surface to depth and back, m. */
double plant_glide_cycle_distance(const plant_glide_t *dive, const plant_glide_t *climb,
                                  double depth);

/* ---- small perturbations about a steady glide --------------------------- */
/* Eigenvalues s = re + i im (1/s) of one block; a complex pair is adjacent
 * (+im first), sorted by decreasing real part: re[0] < 0 means stable. */
typedef struct {
  double re[4], im[4];
} plant_modes_t;

typedef struct {
  plant_modes_t lon;  /* longitudinal: u, w, q, theta */
  plant_modes_t lat;  /* lateral-directional: v, p, r, phi (heading is neutral) */
  double lon_a[4][4]; /* the longitudinal system matrix, d(rates)/d(states) */
  double lat_a[4][4]; /* the lateral one */
  double lat_b[4];    /* the lateral rates per radian of rudder */
  /* the steady turn of the linear model per radian of rudder: v (m/s),
   * p, r (rad/s), phi (rad); and the heading rate r / cos(theta) */
  double turn_per_rudder[4];
  double yaw_rate_per_rudder; /* rad/s per rad */
} plant_glide_modes_t;

/* Linearises the 6-DOF model about the steady glide g (from
 * plant_glide_at_ballast on m; depth 100 m, no current) by central
 * differences of its accelerations, and gives the modes of the
 * longitudinal and lateral blocks and the steady turn per radian of rudder.
 * Returns PLANT_OK, PLANT_EINVAL (NULL, or no speed), PLANT_ENUMERIC or
 * PLANT_ERANGE (the lateral block is singular: no steady turn).  No
 * allocation. */
int plant_glide_modes(const plant_model_t *m, const plant_glide_t *g, plant_glide_modes_t *out);

#ifdef __cplusplus
}
#endif
#endif
