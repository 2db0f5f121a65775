/*
 * vehicle.c - vehicle parameter files -> plant_params_t.  See
 * hug/bench_vehicle.h and fixtures/vehicles/README.md.
 *
 * Three passes over one in-memory copy of the file (passes 1 and 2 are
 * hug/bench_yaml.h's, shared with the scenario and supply loaders):
 *  1. a libyaml event pass records the position (line, column) of every key
 *     and value by its path ("wing.area.value", "masses.fixed.position.value[2]"),
 *     and reports YAML syntax errors, aliases and duplicate keys;
 *  2. libcyaml loads the file against the schema below (unknown keys, missing
 *     fields, wrong types); its error log (message + backtrace) is captured
 *     and turned into a path, then into a position through pass 1;
 *  3. units are converted to SI and ranges checked, field by field, from the
 *     table in convert(); errors are positioned through pass 1.
 */
#include "hug/bench_vehicle.h"

#include <cyaml/cyaml.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hug/bench_units.h"
#include "hug/bench_yaml.h"
#include "hug/plant_sensors.h"
#include "schemas.h"

#define KEYPATH_MAX 128 /* longest key path accepted */
#define DEG_PER_RAD (180.0 / 3.14159265358979323846)

/* ======================================================================
 * Raw form, as libcyaml loads it.  Every quantity is a raw_q_t whatever its
 * shape (number, [x, y, z] or six numbers); absent optional ones are NULL.
 * ====================================================================== */
typedef struct {
  double v[6];
  char *unit;
  char *source;
} raw_q_t;

typedef struct {
  raw_q_t *a, *b, *c, *n, *theta, *d, *a_offset, *c_offset;
  raw_q_t *displaced_volume, *compressibility, *thermal_expansion, *reference_temperature;
} raw_hull_t;

typedef struct {
  raw_q_t *mass, *position, *inertia;
  raw_q_t *travel_min, *travel_max, *rate; /* moving mass only */
} raw_mass_t;

typedef struct {
  raw_mass_t fixed, moving;
} raw_masses_t;

typedef struct {
  int kind;
  raw_q_t *min, *max, *rate, *position, *water_mass0, *stall_pressure;
} raw_ballast_t;

typedef struct {
  int method;
  raw_q_t *values;
} raw_added_t;

typedef struct {
  raw_q_t *cd_axial, *cd_crossflow, *body_lift, *body_lift_x;
  raw_q_t *quadratic_damping, *linear_damping;
} raw_hydro_t;

typedef struct {
  raw_q_t *area, *span, *sweep, *position;
  raw_q_t *cl1, *cl2, *cd0, *cd2, *cm0, *cm1, *stall;
} raw_wing_t;

typedef struct {
  raw_q_t *area, *span, *sweep, *position, *cl1, *cd0, *stall;
} raw_tail_t;

typedef struct {
  raw_q_t *area, *span, *sweep, *position, *cl1, *cd0, *max, *rate, *stall;
} raw_rudder_t;

typedef struct {
  raw_q_t *kt, *kq, *tau, *max, *position;
} raw_thruster_t;

typedef struct {
  raw_q_t *period, *attitude_noise, *gyro_noise, *gyro_bias_walk, *gyro_bias, *accel_noise;
  raw_q_t *latency;
} raw_imu_t;

typedef struct {
  raw_q_t *period, *noise, *quantum, *latitude;
  int conversion; /* 1 unesco, 0 density */
  raw_q_t *temperature_surface, *temperature_deep, *thermocline, *temperature_noise;
  raw_q_t *latency;
} raw_depth_t;

typedef struct {
  raw_q_t *period, *noise, *min_altitude, *max_altitude, *altitude_noise, *latency;
} raw_dvl_t;

typedef struct {
  raw_q_t *period, *noise, *antenna, *origin_latitude, *origin_longitude, *latency;
} raw_gps_t;

/* Sections are pointers: NULL = absent (the defaults stay). */
typedef struct {
  raw_imu_t *imu;
  raw_depth_t *depth;
  raw_dvl_t *dvl;
  raw_gps_t *gps;
} raw_sensors_t;

typedef struct {
  raw_q_t *energy, *voltage_full, *voltage_empty, *resistance, *hotel_power;
  raw_q_t *pump_efficiency, *pump_idle_power, *shifter_power, *rudder_power;
  raw_q_t *thruster_power_coefficient, *thruster_idle_power;
} raw_battery_t;

typedef struct {
  char *format, *name, *title;
  raw_q_t *trim_density, *contact_stiffness;
  raw_hull_t hull;
  raw_masses_t masses;
  raw_ballast_t buoyancy_engine;
  raw_added_t added_mass;
  raw_hydro_t hull_hydrodynamics;
  raw_wing_t wing;
  raw_tail_t tail;
  raw_rudder_t rudder;
  raw_thruster_t thruster;
  raw_sensors_t *sensors;
  raw_battery_t *battery;
} raw_vehicle_t;

/* ======================================================================
 * Schema
 * ====================================================================== */
#define REQ CYAML_FLAG_POINTER
#define OPT (CYAML_FLAG_POINTER | CYAML_FLAG_OPTIONAL)
#define TEXT_MAX 1023

static const cyaml_schema_value_t k_number = {CYAML_VALUE_FLOAT(CYAML_FLAG_DEFAULT, double)};

#define Q_TAIL                                                                                     \
  CYAML_FIELD_STRING_PTR("unit", CYAML_FLAG_POINTER, raw_q_t, unit, 1, 63),                        \
      CYAML_FIELD_STRING_PTR("source", CYAML_FLAG_POINTER, raw_q_t, source, 1, TEXT_MAX),          \
      CYAML_FIELD_END

static const cyaml_schema_field_t k_q1[] = {
    CYAML_FIELD_FLOAT("value", CYAML_FLAG_DEFAULT, raw_q_t, v[0]), Q_TAIL};
static const cyaml_schema_field_t k_q3[] = {
    CYAML_FIELD_SEQUENCE_FIXED("value", CYAML_FLAG_DEFAULT, raw_q_t, v, &k_number, 3), Q_TAIL};
static const cyaml_schema_field_t k_q6[] = {
    CYAML_FIELD_SEQUENCE_FIXED("value", CYAML_FLAG_DEFAULT, raw_q_t, v, &k_number, 6), Q_TAIL};

#define Q1(key, flags, st, m) CYAML_FIELD_MAPPING_PTR(key, flags, st, m, k_q1)
#define Q3(key, flags, st, m) CYAML_FIELD_MAPPING_PTR(key, flags, st, m, k_q3)
#define Q6(key, flags, st, m) CYAML_FIELD_MAPPING_PTR(key, flags, st, m, k_q6)

static const cyaml_schema_field_t k_hull[] = {
    Q1("a", REQ, raw_hull_t, a),
    Q1("b", REQ, raw_hull_t, b),
    Q1("c", REQ, raw_hull_t, c),
    Q1("n", REQ, raw_hull_t, n),
    Q1("theta", REQ, raw_hull_t, theta),
    Q1("d", REQ, raw_hull_t, d),
    Q1("a_offset", REQ, raw_hull_t, a_offset),
    Q1("c_offset", REQ, raw_hull_t, c_offset),
    Q1("displaced_volume", OPT, raw_hull_t, displaced_volume),
    Q1("compressibility", OPT, raw_hull_t, compressibility),
    Q1("thermal_expansion", OPT, raw_hull_t, thermal_expansion),
    Q1("reference_temperature", OPT, raw_hull_t, reference_temperature),
    CYAML_FIELD_END};

static const cyaml_schema_field_t k_fixed[] = {
    Q1("mass", REQ, raw_mass_t, mass), Q3("position", REQ, raw_mass_t, position),
    Q3("inertia", REQ, raw_mass_t, inertia), CYAML_FIELD_END};

static const cyaml_schema_field_t k_moving[] = {Q1("mass", REQ, raw_mass_t, mass),
                                                Q3("position", REQ, raw_mass_t, position),
                                                Q3("inertia", REQ, raw_mass_t, inertia),
                                                Q1("travel_min", REQ, raw_mass_t, travel_min),
                                                Q1("travel_max", REQ, raw_mass_t, travel_max),
                                                Q1("rate", REQ, raw_mass_t, rate),
                                                CYAML_FIELD_END};

static const cyaml_schema_field_t k_masses[] = {
    CYAML_FIELD_MAPPING("fixed", CYAML_FLAG_DEFAULT, raw_masses_t, fixed, k_fixed),
    CYAML_FIELD_MAPPING("moving", CYAML_FLAG_DEFAULT, raw_masses_t, moving, k_moving),
    CYAML_FIELD_END};

static const cyaml_strval_t k_kinds[] = {
    {"bladder", PLANT_BALLAST_BLADDER},
    {"water", PLANT_BALLAST_WATER},
};

static const cyaml_schema_field_t k_ballast[] = {
    CYAML_FIELD_ENUM("kind", CYAML_FLAG_STRICT, raw_ballast_t, kind, k_kinds,
                     CYAML_ARRAY_LEN(k_kinds)),
    Q1("min", REQ, raw_ballast_t, min),
    Q1("max", REQ, raw_ballast_t, max),
    Q1("rate", REQ, raw_ballast_t, rate),
    Q3("position", REQ, raw_ballast_t, position),
    Q1("water_mass0", OPT, raw_ballast_t, water_mass0),
    Q1("stall_pressure", OPT, raw_ballast_t, stall_pressure),
    CYAML_FIELD_END};

static const cyaml_strval_t k_methods[] = {
    {"strip", PLANT_ADDED_MASS_STRIP},
    {"explicit", PLANT_ADDED_MASS_EXPLICIT},
};

static const cyaml_schema_field_t k_added[] = {
    CYAML_FIELD_ENUM("method", CYAML_FLAG_STRICT, raw_added_t, method, k_methods,
                     CYAML_ARRAY_LEN(k_methods)),
    Q6("values", OPT, raw_added_t, values), CYAML_FIELD_END};

static const cyaml_schema_field_t k_hydro[] = {
    Q1("cd_axial", REQ, raw_hydro_t, cd_axial),
    Q1("cd_crossflow", REQ, raw_hydro_t, cd_crossflow),
    Q1("body_lift", REQ, raw_hydro_t, body_lift),
    Q1("body_lift_x", REQ, raw_hydro_t, body_lift_x),
    Q6("quadratic_damping", OPT, raw_hydro_t, quadratic_damping),
    Q6("linear_damping", OPT, raw_hydro_t, linear_damping),
    CYAML_FIELD_END};

static const cyaml_schema_field_t k_wing[] = {
    Q1("area", REQ, raw_wing_t, area),   Q1("span", REQ, raw_wing_t, span),
    Q1("sweep", REQ, raw_wing_t, sweep), Q3("position", REQ, raw_wing_t, position),
    Q1("cl1", OPT, raw_wing_t, cl1),     Q1("cl2", OPT, raw_wing_t, cl2),
    Q1("cd0", REQ, raw_wing_t, cd0),     Q1("cd2", OPT, raw_wing_t, cd2),
    Q1("cm0", OPT, raw_wing_t, cm0),     Q1("cm1", OPT, raw_wing_t, cm1),
    Q1("stall", OPT, raw_wing_t, stall), CYAML_FIELD_END};

static const cyaml_schema_field_t k_tail[] = {
    Q1("area", REQ, raw_tail_t, area),   Q1("span", REQ, raw_tail_t, span),
    Q1("sweep", OPT, raw_tail_t, sweep), Q3("position", REQ, raw_tail_t, position),
    Q1("cl1", OPT, raw_tail_t, cl1),     Q1("cd0", OPT, raw_tail_t, cd0),
    Q1("stall", OPT, raw_tail_t, stall), CYAML_FIELD_END};

static const cyaml_schema_field_t k_rudder[] = {
    Q1("area", REQ, raw_rudder_t, area),         Q1("span", REQ, raw_rudder_t, span),
    Q1("sweep", OPT, raw_rudder_t, sweep),       Q1("cd0", OPT, raw_rudder_t, cd0),
    Q3("position", REQ, raw_rudder_t, position), Q1("cl1", OPT, raw_rudder_t, cl1),
    Q1("max", REQ, raw_rudder_t, max),           Q1("rate", REQ, raw_rudder_t, rate),
    Q1("stall", OPT, raw_rudder_t, stall),       CYAML_FIELD_END};

static const cyaml_schema_field_t k_thruster[] = {Q1("kt", REQ, raw_thruster_t, kt),
                                                  Q1("kq", REQ, raw_thruster_t, kq),
                                                  Q1("tau", REQ, raw_thruster_t, tau),
                                                  Q1("max", REQ, raw_thruster_t, max),
                                                  Q3("position", REQ, raw_thruster_t, position),
                                                  CYAML_FIELD_END};

/* Sensor and battery sections: optional as a whole; a section that is
 * given must give every field (so that a file states a whole sensor). */
static const cyaml_schema_field_t k_imu[] = {Q1("period", REQ, raw_imu_t, period),
                                             Q1("attitude_noise", REQ, raw_imu_t, attitude_noise),
                                             Q1("gyro_noise", REQ, raw_imu_t, gyro_noise),
                                             Q1("gyro_bias_walk", REQ, raw_imu_t, gyro_bias_walk),
                                             Q1("gyro_bias", REQ, raw_imu_t, gyro_bias),
                                             Q1("accel_noise", REQ, raw_imu_t, accel_noise),
                                             Q1("latency", REQ, raw_imu_t, latency),
                                             CYAML_FIELD_END};

static const cyaml_strval_t k_conversions[] = {
    {"unesco", 1},
    {"density", 0},
};

static const cyaml_schema_field_t k_depth[] = {
    Q1("period", REQ, raw_depth_t, period),
    Q1("noise", REQ, raw_depth_t, noise),
    Q1("quantum", REQ, raw_depth_t, quantum),
    Q1("latitude", REQ, raw_depth_t, latitude),
    CYAML_FIELD_ENUM("conversion", CYAML_FLAG_STRICT, raw_depth_t, conversion, k_conversions,
                     CYAML_ARRAY_LEN(k_conversions)),
    Q1("temperature_surface", REQ, raw_depth_t, temperature_surface),
    Q1("temperature_deep", REQ, raw_depth_t, temperature_deep),
    Q1("thermocline", REQ, raw_depth_t, thermocline),
    Q1("temperature_noise", REQ, raw_depth_t, temperature_noise),
    Q1("latency", REQ, raw_depth_t, latency),
    CYAML_FIELD_END};

static const cyaml_schema_field_t k_dvl[] = {Q1("period", REQ, raw_dvl_t, period),
                                             Q1("noise", REQ, raw_dvl_t, noise),
                                             Q1("min_altitude", REQ, raw_dvl_t, min_altitude),
                                             Q1("max_altitude", REQ, raw_dvl_t, max_altitude),
                                             Q1("altitude_noise", REQ, raw_dvl_t, altitude_noise),
                                             Q1("latency", REQ, raw_dvl_t, latency),
                                             CYAML_FIELD_END};

static const cyaml_schema_field_t k_gps[] = {
    Q1("period", REQ, raw_gps_t, period),
    Q1("noise", REQ, raw_gps_t, noise),
    Q3("antenna", REQ, raw_gps_t, antenna),
    Q1("origin_latitude", REQ, raw_gps_t, origin_latitude),
    Q1("origin_longitude", REQ, raw_gps_t, origin_longitude),
    Q1("latency", REQ, raw_gps_t, latency),
    CYAML_FIELD_END};

static const cyaml_schema_field_t k_sensors[] = {
    CYAML_FIELD_MAPPING_PTR("imu", OPT, raw_sensors_t, imu, k_imu),
    CYAML_FIELD_MAPPING_PTR("depth", OPT, raw_sensors_t, depth, k_depth),
    CYAML_FIELD_MAPPING_PTR("dvl", OPT, raw_sensors_t, dvl, k_dvl),
    CYAML_FIELD_MAPPING_PTR("gps", OPT, raw_sensors_t, gps, k_gps), CYAML_FIELD_END};

static const cyaml_schema_field_t k_battery[] = {
    Q1("energy", REQ, raw_battery_t, energy),
    Q1("voltage_full", REQ, raw_battery_t, voltage_full),
    Q1("voltage_empty", REQ, raw_battery_t, voltage_empty),
    Q1("resistance", REQ, raw_battery_t, resistance),
    Q1("hotel_power", REQ, raw_battery_t, hotel_power),
    Q1("pump_efficiency", REQ, raw_battery_t, pump_efficiency),
    Q1("pump_idle_power", REQ, raw_battery_t, pump_idle_power),
    Q1("shifter_power", REQ, raw_battery_t, shifter_power),
    Q1("rudder_power", REQ, raw_battery_t, rudder_power),
    Q1("thruster_power_coefficient", REQ, raw_battery_t, thruster_power_coefficient),
    Q1("thruster_idle_power", REQ, raw_battery_t, thruster_idle_power),
    CYAML_FIELD_END};

static const cyaml_schema_field_t k_top[] = {
    CYAML_FIELD_STRING_PTR("format", CYAML_FLAG_POINTER, raw_vehicle_t, format, 1, 16),
    CYAML_FIELD_STRING_PTR("name", CYAML_FLAG_POINTER, raw_vehicle_t, name, 1, 63),
    CYAML_FIELD_STRING_PTR("title", CYAML_FLAG_POINTER, raw_vehicle_t, title, 1, 159),
    Q1("trim_density", REQ, raw_vehicle_t, trim_density),
    Q1("contact_stiffness", OPT, raw_vehicle_t, contact_stiffness),
    CYAML_FIELD_MAPPING("hull", CYAML_FLAG_DEFAULT, raw_vehicle_t, hull, k_hull),
    CYAML_FIELD_MAPPING("masses", CYAML_FLAG_DEFAULT, raw_vehicle_t, masses, k_masses),
    CYAML_FIELD_MAPPING("buoyancy_engine", CYAML_FLAG_DEFAULT, raw_vehicle_t, buoyancy_engine,
                        k_ballast),
    CYAML_FIELD_MAPPING("added_mass", CYAML_FLAG_DEFAULT, raw_vehicle_t, added_mass, k_added),
    CYAML_FIELD_MAPPING("hull_hydrodynamics", CYAML_FLAG_DEFAULT, raw_vehicle_t, hull_hydrodynamics,
                        k_hydro),
    CYAML_FIELD_MAPPING("wing", CYAML_FLAG_OPTIONAL, raw_vehicle_t, wing, k_wing),
    CYAML_FIELD_MAPPING("tail", CYAML_FLAG_OPTIONAL, raw_vehicle_t, tail, k_tail),
    CYAML_FIELD_MAPPING("rudder", CYAML_FLAG_OPTIONAL, raw_vehicle_t, rudder, k_rudder),
    CYAML_FIELD_MAPPING("thruster", CYAML_FLAG_OPTIONAL, raw_vehicle_t, thruster, k_thruster),
    CYAML_FIELD_MAPPING_PTR("sensors", OPT, raw_vehicle_t, sensors, k_sensors),
    CYAML_FIELD_MAPPING_PTR("battery", OPT, raw_vehicle_t, battery, k_battery),
    CYAML_FIELD_END};

static const cyaml_schema_value_t k_schema = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_POINTER, raw_vehicle_t, k_top)};

/* ======================================================================
 * The file kind (hug/bench_yaml.h: pass 1, positions, messages)
 * ====================================================================== */
_Static_assert(BENCH_VEHICLE_MAX_FILE == 1048576u, "the message says 1048576 bytes");

static const byaml_cfg_t k_yaml = {
    .api = "bench_vehicle_load",
    .kind = "vehicle",
    .flags = BYAML_EXPLAIN | BYAML_ROOT_SCALAR_OK | BYAML_ROOT_POS,
    .file_max = BENCH_VEHICLE_MAX_FILE,
    .code = {BENCH_VEHICLE_EINVAL, BENCH_VEHICLE_EIO, BENCH_VEHICLE_EPARSE, BENCH_VEHICLE_ESCHEMA,
             BENCH_VEHICLE_ENOMEM},
    .not_mapping =
        "the file is empty; a vehicle file is a YAML mapping (format: 1, name: ..., ...)",
    .no_data = "the file holds no vehicle",
    .too_large = "larger than 1048576 bytes; this is not a vehicle file",
    .read_oom = "out of memory reading the file",
};

/* ======================================================================
 * Schema walking (for messages: what is allowed where)
 * ====================================================================== */

/* Schema of the value at a key path ("" = root), or NULL. */
static const cyaml_schema_value_t *schema_at(const char *path) {
  return byaml_schema_at(&k_schema, path);
}

static int is_quantity(const cyaml_schema_value_t *v) {
  return v != NULL && v->type == CYAML_MAPPING &&
         (v->mapping.fields == k_q1 || v->mapping.fields == k_q3 || v->mapping.fields == k_q6);
}

/* Splits a path into the field named in messages and the part inside a
 * quantity: "hull.a.value[1]" -> "hull.a" + "value[1]"; "hull" -> "hull" + "". */
static void split_field(const char *path, char *field, size_t n, char *sub, size_t m) {
  char parent[KEYPATH_MAX];
  const char *dot = strrchr(path, '.');
  byaml_copy(field, n, path);
  sub[0] = '\0';
  if (dot == NULL) return;
  snprintf(parent, sizeof parent, "%.*s", (int)(dot - path), path);
  if (is_quantity(schema_at(parent))) {
    byaml_copy(field, n, parent);
    byaml_copy(sub, m, dot + 1);
  }
}

/* What a schema value expects, for "expected X, got Y". */
static void describe_expected(const cyaml_schema_value_t *v, char *buf, size_t n) {
  if (v == NULL) {
    snprintf(buf, n, "something else");
  } else if (is_quantity(v)) {
    if (v->mapping.fields == k_q1)
      snprintf(buf, n, "a quantity {value: <number>, unit: <unit>, source: <where it comes from>}");
    else
      snprintf(buf, n,
               "a quantity {value: [%s numbers], unit: <unit>, source: <where it comes from>}",
               v->mapping.fields == k_q3 ? "3" : "6");
  } else {
    switch (v->type) {
    case CYAML_FLOAT:
      snprintf(buf, n, "a number");
      break;
    case CYAML_INT:
    case CYAML_UINT:
      snprintf(buf, n, "an integer");
      break;
    case CYAML_STRING:
      snprintf(buf, n, "text");
      break;
    case CYAML_MAPPING:
      snprintf(buf, n, "a mapping (key: value lines)");
      break;
    case CYAML_SEQUENCE_FIXED:
      snprintf(buf, n, "a list of %u numbers", (unsigned)v->sequence.min);
      break;
    case CYAML_ENUM: {
      size_t used = (size_t)snprintf(buf, n, "one of: ");
      if (used < n) byaml_list_enum(v, NULL, buf + used, n - used);
      break;
    }
    default:
      snprintf(buf, n, "another kind of value");
      break;
    }
  }
}

static const char *describe_event(const char *ev) {
  if (strcmp(ev, "SCALAR") == 0) return "a single value";
  if (strcmp(ev, "MAPPING_START") == 0) return "a mapping";
  if (strcmp(ev, "SEQUENCE_START") == 0) return "a list";
  if (strcmp(ev, "ALIAS") == 0) return "an alias";
  return "something else";
}

/* ======================================================================
 * Pass 2: libcyaml's error log -> a message
 * ====================================================================== */
static int starts_with(const char *s, const char *prefix) {
  return byaml_after(s, prefix) != NULL;
}

/* Counts the entries recorded as "path[i]" (the items of a list). */
static unsigned count_entries(const byaml_doc_t *ld, const char *path) {
  size_t k = strlen(path);
  unsigned n = 0;
  for (size_t i = 0; i < ld->n; i++) {
    const char *m = ld->marks[i].path;
    const char *rest;
    if (strncmp(m, path, k) != 0 || m[k] != '[') continue;
    rest = m + k + 1 + strspn(m + k + 1, "0123456789");
    if (rest[0] == ']' && rest[1] == '\0') n++;
  }
  return n;
}

/* The path of the value libcyaml refused: that of the innermost frame
 * when it is a list entry (found by its position), else path. */
static void refused_value(const byaml_doc_t *ld, const char *w, const char *path, char *full,
                          size_t n) {
  const byaml_log_t *lg = &ld->log;
  byaml_copy(full, n, path);
  if (lg->n == 0 || lg->fr[0].kind != 's' || starts_with(w, "Insufficient entries") ||
      starts_with(w, "Excessive entries"))
    return;
  for (size_t i = 0; i < ld->n; i++)
    if (ld->marks[i].vl == lg->fr[0].line && ld->marks[i].vc == lg->fr[0].col &&
        strncmp(ld->marks[i].path, path, strlen(path)) == 0 &&
        ld->marks[i].path[strlen(path)] == '[') {
      byaml_copy(full, n, ld->marks[i].path);
      return;
    }
}

/* A value libcyaml refused: a bad number, enum or string, a wrong kind of
 * node, a list of the wrong length, ... */
static int value_failure(byaml_doc_t *ld, cyaml_err_t e, int code, const char *w,
                         const char *path) {
  char full[KEYPATH_MAX + 80], field[KEYPATH_MAX], sub[KEYPATH_MAX], buf[512];
  char what[KEYPATH_MAX + 16];
  unsigned line = 1, col = 1;
  refused_value(ld, w, path, full, sizeof full);
  byaml_value_pos(ld, full, &line, &col);
  split_field(full, field, sizeof field, sub, sizeof sub);
  if (sub[0] != '\0')
    snprintf(what, sizeof what, "'%s'", sub);
  else
    snprintf(what, sizeof what, "the value");
  {
    char *br = strchr(what, '[');
    if (br != NULL) { /* 'value[1]' -> 'value' entry 2 */
      unsigned i = (unsigned)strtoul(br + 1, NULL, 10);
      snprintf(br, sizeof what - (size_t)(br - what), "' entry %u", i + 1);
    }
  }
  if (starts_with(w, "Invalid FLOAT value: "))
    return byaml_fail(ld, code, line, col, field, "%s must be a number, got '%s'", what,
                      w + strlen("Invalid FLOAT value: "));
  if (starts_with(w, "FLOAT ")) /* overflow / underflow of a double */
    return byaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, field,
                      "%s %s is beyond the range of a "
                      "double",
                      what, strchr(w, ':') != NULL ? strchr(w, ':') + 2 : "");
  if (starts_with(w, "Invalid INT value: ") || starts_with(w, "Invalid UINT value: "))
    return byaml_fail(ld, code, line, col, field, "%s must be an integer, got %s", what,
                      strchr(w, ':') + 2);
  if (starts_with(w, "Invalid ENUM value: ")) {
    describe_expected(schema_at(full), buf, sizeof buf);
    return byaml_fail(ld, code, line, col, field, "'%s' is not accepted; use %s",
                      w + strlen("Invalid ENUM value: "), buf);
  }
  if (starts_with(w, "Expecting ")) {
    char exp[32] = "", got[32] = "";
    (void)sscanf(w, "Expecting %31s got event: %31s", exp, got);
    describe_expected(schema_at(full), buf, sizeof buf);
    return byaml_fail(ld, code, line, col, field, "%s must be %s, got %s", what, buf,
                      describe_event(got));
  }
  if (starts_with(w, "Insufficient entries") || starts_with(w, "Excessive entries")) {
    const cyaml_schema_value_t *v = schema_at(path);
    unsigned want = v != NULL ? (unsigned)v->sequence.min : 0;
    return byaml_fail(ld, code, line, col, field, "%s needs %u numbers, got %u", what, want,
                      count_entries(ld, path));
  }
  if (starts_with(w, "STRING length < "))
    return byaml_fail(ld, code, line, col, field, "%s must not be empty", what);
  if (starts_with(w, "STRING length > "))
    return byaml_fail(ld, code, line, col, field, "%s is longer than %s characters", what,
                      w + strlen("STRING length > "));
  if (starts_with(w, "Mapping field already seen: "))
    return byaml_fail(ld, code, line, col, field, "key given twice");
  return byaml_fail(ld, code, line, col, field, "%s (%s)", w[0] != '\0' ? w : "rejected",
                    cyaml_strerror(e));
}

static int cyaml_failure(byaml_doc_t *ld, cyaml_err_t e) {
  byaml_cyerr_t ce;
  int code = e == CYAML_ERR_LIBYAML_PARSER ? BENCH_VEHICLE_EPARSE : BENCH_VEHICLE_ESCHEMA;
  int rc = byaml_cyaml_error(ld, e, NULL, &ce);
  if (rc != BENCH_VEHICLE_OK) return rc;
  if (ce.kind == BYAML_CY_MISSING && is_quantity(schema_at(ce.encl)))
    return byaml_fail(ld, code, ce.line, ce.col, ce.encl,
                      "'%s' is missing: every quantity is {value, unit, source}%s", ce.key,
                      strcmp(ce.key, "source") == 0 ? "; 'source' says where the number comes from"
                                                    : "");
  if (ce.kind != BYAML_CY_OTHER) return byaml_schema_fail(ld, code, &k_schema, &ce);
  return value_failure(ld, e, code, ce.what, ce.path);
}

/* ======================================================================
 * Pass 3: units and ranges
 * ====================================================================== */
typedef enum {
  CK_ANY,        /* finite */
  CK_NONNEG,     /* >= 0 */
  CK_POS,        /* > 0 */
  CK_DENSITY,    /* 900 .. 1100 kg/m^3 */
  CK_HALF_ANGLE, /* [0, 90) deg */
  CK_SWEEP,      /* (-90, 90) deg */
  CK_STALL,      /* (0, 90) deg: the flat plate beyond it divides by cos(stall) */
  CK_DEFLECTION, /* [0, 90] deg */
  CK_LATITUDE,   /* [-90, 90] deg */
  CK_ORIGIN_LAT, /* (-90, 90) deg: longitude is undefined at a pole */
  CK_LONGITUDE,  /* [-180, 180] deg */
  CK_NOISE,      /* >= 0, a 1-sigma noise level */
  CK_PERIOD,     /* (0, 60] s */
  CK_LATENCY,    /* [0, 60] s */
  CK_FRACTION,   /* (0, 1] */
  CK_WATER_TEMP, /* [-5, 40] degC */
  CK_COMPRESS,   /* [0, 2e-9) 1/Pa: rigid to four times as compressible as sea water */
  CK_EXPANSION,  /* (-1e-3, 1e-3) 1/K */
} check_t;

/* Checks whose limits are angles (messages show degrees). */
static int is_angle_check(check_t ck) {
  return ck == CK_HALF_ANGLE || ck == CK_SWEEP || ck == CK_STALL || ck == CK_DEFLECTION ||
         ck == CK_LATITUDE || ck == CK_ORIGIN_LAT || ck == CK_LONGITUDE;
}

typedef struct {
  const char *path;
  const raw_q_t *q; /* NULL: optional and absent */
  double *dst;
  unsigned n;
  bench_unit_dim_t dim;
  check_t ck;
  const char *const *labels; /* names of vector entries, or NULL */
} qspec_t;

static const char *const k_xyz[] = {"x", "y", "z"};
static const char *const k_ixyz[] = {"Ixx", "Iyy", "Izz"};
static const char *const k_added_lab[] = {"X_udot", "Y_vdot", "Z_wdot",
                                          "K_pdot", "M_qdot", "N_rdot"};
static const char *const k_quad_lab[] = {"X_uu", "Y_vv", "Z_ww", "K_pp", "M_qq", "N_rr"};
static const char *const k_lin_lab[] = {"X_u", "Y_v", "Z_w", "K_p", "M_q", "N_r"};

#define SPECS_MAX 128

/* The quantity m of an optional section sec (NULL when sec is absent). */
#define IN(sec, m) ((sec) != NULL ? (sec)->m : NULL)

/* One spec more (the table holds SPECS_MAX). */
#define Q(P, RAW, DST, N, DIM, CK, LAB)                                                            \
  if (n < SPECS_MAX) s[n++] = (qspec_t) {                                                          \
      P, RAW, DST, N, BENCH_DIM_##DIM, CK, LAB                                                     \
    }

/* The specs from s[n] on, in the order they are converted; each returns
 * the new count. */
static size_t specs_body(qspec_t *s, size_t n, const raw_vehicle_t *r, plant_params_t *p) {
  Q("trim_density", r->trim_density, &p->trim_density, 1, DENSITY, CK_DENSITY, NULL);
  Q("contact_stiffness", r->contact_stiffness, &p->contact_stiffness, 1, STIFFNESS, CK_NONNEG,
    NULL);
  Q("hull.a", r->hull.a, &p->hull.a, 1, LENGTH, CK_NONNEG, NULL);
  Q("hull.b", r->hull.b, &p->hull.b, 1, LENGTH, CK_NONNEG, NULL);
  Q("hull.c", r->hull.c, &p->hull.c, 1, LENGTH, CK_NONNEG, NULL);
  Q("hull.n", r->hull.n, &p->hull.n, 1, DIMENSIONLESS, CK_POS, NULL);
  Q("hull.theta", r->hull.theta, &p->hull.theta, 1, ANGLE, CK_HALF_ANGLE, NULL);
  Q("hull.d", r->hull.d, &p->hull.d, 1, LENGTH, CK_POS, NULL);
  Q("hull.a_offset", r->hull.a_offset, &p->hull.a_offset, 1, LENGTH, CK_NONNEG, NULL);
  Q("hull.c_offset", r->hull.c_offset, &p->hull.c_offset, 1, LENGTH, CK_NONNEG, NULL);
  Q("hull.displaced_volume", r->hull.displaced_volume, &p->displaced_volume, 1, VOLUME, CK_NONNEG,
    NULL);
  Q("hull.compressibility", r->hull.compressibility, &p->hull_compressibility, 1, COMPRESSIBILITY,
    CK_COMPRESS, NULL);
  Q("hull.thermal_expansion", r->hull.thermal_expansion, &p->hull_thermal_expansion, 1,
    THERMAL_EXPANSION, CK_EXPANSION, NULL);
  Q("hull.reference_temperature", r->hull.reference_temperature, &p->hull_reference_temperature, 1,
    TEMPERATURE, CK_WATER_TEMP, NULL);
  Q("masses.fixed.mass", r->masses.fixed.mass, &p->fixed.mass, 1, MASS, CK_POS, NULL);
  Q("masses.fixed.position", r->masses.fixed.position, p->fixed.r, 3, LENGTH, CK_ANY, k_xyz);
  Q("masses.fixed.inertia", r->masses.fixed.inertia, p->fixed.inertia, 3, INERTIA, CK_NONNEG,
    k_ixyz);
  Q("masses.moving.mass", r->masses.moving.mass, &p->moving.mass, 1, MASS, CK_NONNEG, NULL);
  Q("masses.moving.position", r->masses.moving.position, p->moving.r, 3, LENGTH, CK_ANY, k_xyz);
  Q("masses.moving.inertia", r->masses.moving.inertia, p->moving.inertia, 3, INERTIA, CK_NONNEG,
    k_ixyz);
  Q("masses.moving.travel_min", r->masses.moving.travel_min, &p->shifter_min, 1, LENGTH, CK_ANY,
    NULL);
  Q("masses.moving.travel_max", r->masses.moving.travel_max, &p->shifter_max, 1, LENGTH, CK_ANY,
    NULL);
  Q("masses.moving.rate", r->masses.moving.rate, &p->shifter_rate, 1, SPEED, CK_NONNEG, NULL);
  Q("buoyancy_engine.min", r->buoyancy_engine.min, &p->ballast_min, 1, VOLUME, CK_ANY, NULL);
  Q("buoyancy_engine.max", r->buoyancy_engine.max, &p->ballast_max, 1, VOLUME, CK_ANY, NULL);
  Q("buoyancy_engine.rate", r->buoyancy_engine.rate, &p->ballast_rate, 1, VOLUME_RATE, CK_NONNEG,
    NULL);
  Q("buoyancy_engine.position", r->buoyancy_engine.position, p->ballast_r, 3, LENGTH, CK_ANY,
    k_xyz);
  Q("buoyancy_engine.water_mass0", r->buoyancy_engine.water_mass0, &p->ballast_water_mass0, 1, MASS,
    CK_NONNEG, NULL);
  Q("buoyancy_engine.stall_pressure", r->buoyancy_engine.stall_pressure, &p->ballast_stall_pressure,
    1, PRESSURE, CK_NONNEG, NULL);
  Q("added_mass.values", r->added_mass.values, p->added_mass, 6, SI_VECTOR, CK_NONNEG, k_added_lab);
  Q("hull_hydrodynamics.cd_axial", r->hull_hydrodynamics.cd_axial, &p->cd_axial, 1, DIMENSIONLESS,
    CK_NONNEG, NULL);
  Q("hull_hydrodynamics.cd_crossflow", r->hull_hydrodynamics.cd_crossflow, &p->cd_crossflow, 1,
    DIMENSIONLESS, CK_NONNEG, NULL);
  Q("hull_hydrodynamics.body_lift", r->hull_hydrodynamics.body_lift, &p->c_body_lift, 1,
    DIMENSIONLESS, CK_NONNEG, NULL);
  Q("hull_hydrodynamics.body_lift_x", r->hull_hydrodynamics.body_lift_x, &p->x_body_lift, 1, LENGTH,
    CK_ANY, NULL);
  Q("hull_hydrodynamics.quadratic_damping", r->hull_hydrodynamics.quadratic_damping, p->d_quad, 6,
    SI_VECTOR, CK_NONNEG, k_quad_lab);
  Q("hull_hydrodynamics.linear_damping", r->hull_hydrodynamics.linear_damping, p->d_lin, 6,
    SI_VECTOR, CK_NONNEG, k_lin_lab);
  return n;
}

static size_t specs_surfaces(qspec_t *s, size_t n, const raw_vehicle_t *r, plant_params_t *p) {
  /* wing area and span before the polar: dimensional units need them */
  Q("wing.area", r->wing.area, &p->wing_area, 1, AREA, CK_NONNEG, NULL);
  Q("wing.span", r->wing.span, &p->wing_span, 1, LENGTH, CK_NONNEG, NULL);
  Q("wing.sweep", r->wing.sweep, &p->wing_sweep, 1, ANGLE, CK_SWEEP, NULL);
  Q("wing.position", r->wing.position, p->wing_r, 3, LENGTH, CK_ANY, k_xyz);
  Q("wing.cl1", r->wing.cl1, &p->wing_cl1, 1, FORCE_COEF_PER_ANGLE, CK_NONNEG, NULL);
  Q("wing.cl2", r->wing.cl2, &p->wing_cl2, 1, FORCE_COEF_PER_ANGLE2, CK_ANY, NULL);
  Q("wing.cd0", r->wing.cd0, &p->wing_cd0, 1, FORCE_COEF, CK_NONNEG, NULL);
  Q("wing.cd2", r->wing.cd2, &p->wing_cd2, 1, FORCE_COEF_PER_ANGLE2, CK_NONNEG, NULL);
  Q("wing.cm0", r->wing.cm0, &p->wing_cm0, 1, MOMENT_COEF, CK_ANY, NULL);
  Q("wing.cm1", r->wing.cm1, &p->wing_cm1, 1, MOMENT_COEF_PER_ANGLE, CK_ANY, NULL);
  Q("wing.stall", r->wing.stall, &p->wing_stall, 1, ANGLE, CK_STALL, NULL);
  Q("tail.area", r->tail.area, &p->tail_area, 1, AREA, CK_NONNEG, NULL);
  Q("tail.span", r->tail.span, &p->tail_span, 1, LENGTH, CK_NONNEG, NULL);
  Q("tail.sweep", r->tail.sweep, &p->tail_sweep, 1, ANGLE, CK_SWEEP, NULL);
  Q("tail.position", r->tail.position, p->tail_r, 3, LENGTH, CK_ANY, k_xyz);
  Q("tail.cl1", r->tail.cl1, &p->tail_cl1, 1, PER_ANGLE, CK_NONNEG, NULL);
  Q("tail.cd0", r->tail.cd0, &p->tail_cd0, 1, DIMENSIONLESS, CK_NONNEG, NULL);
  Q("tail.stall", r->tail.stall, &p->tail_stall, 1, ANGLE, CK_STALL, NULL);
  Q("rudder.area", r->rudder.area, &p->rudder_area, 1, AREA, CK_NONNEG, NULL);
  Q("rudder.span", r->rudder.span, &p->rudder_span, 1, LENGTH, CK_NONNEG, NULL);
  Q("rudder.sweep", r->rudder.sweep, &p->rudder_sweep, 1, ANGLE, CK_SWEEP, NULL);
  Q("rudder.cd0", r->rudder.cd0, &p->rudder_cd0, 1, DIMENSIONLESS, CK_NONNEG, NULL);
  Q("rudder.position", r->rudder.position, p->rudder_r, 3, LENGTH, CK_ANY, k_xyz);
  Q("rudder.cl1", r->rudder.cl1, &p->rudder_cl1, 1, PER_ANGLE, CK_NONNEG, NULL);
  Q("rudder.max", r->rudder.max, &p->rudder_max, 1, ANGLE, CK_DEFLECTION, NULL);
  Q("rudder.rate", r->rudder.rate, &p->rudder_rate, 1, ANGULAR_RATE, CK_NONNEG, NULL);
  Q("rudder.stall", r->rudder.stall, &p->rudder_stall, 1, ANGLE, CK_STALL, NULL);
  Q("thruster.kt", r->thruster.kt, &p->thruster_kt, 1, THRUST_COEF, CK_NONNEG, NULL);
  Q("thruster.kq", r->thruster.kq, &p->thruster_kq, 1, TORQUE_COEF, CK_ANY, NULL);
  Q("thruster.tau", r->thruster.tau, &p->thruster_tau, 1, TIME, CK_NONNEG, NULL);
  Q("thruster.max", r->thruster.max, &p->thruster_max, 1, ROTATION_SPEED, CK_NONNEG, NULL);
  Q("thruster.position", r->thruster.position, p->thruster_r, 3, LENGTH, CK_ANY, k_xyz);
  return n;
}

static size_t specs_sensors(qspec_t *s, size_t n, const raw_sensors_t *sen,
                            plant_sensor_params_t *sp) {
  const raw_imu_t *imu = IN(sen, imu);
  const raw_depth_t *dep = IN(sen, depth);
  const raw_dvl_t *dvl = IN(sen, dvl);
  const raw_gps_t *gps = IN(sen, gps);
  /* sensors and battery: after trim_density, which heads of water need */
  Q("sensors.imu.period", IN(imu, period), &sp->imu_period, 1, PERIOD, CK_PERIOD, NULL);
  Q("sensors.imu.attitude_noise", IN(imu, attitude_noise), &sp->imu_att_noise, 1, ANGLE, CK_NOISE,
    NULL);
  Q("sensors.imu.gyro_noise", IN(imu, gyro_noise), &sp->imu_gyro_noise, 1, ANGULAR_RATE, CK_NOISE,
    NULL);
  Q("sensors.imu.gyro_bias_walk", IN(imu, gyro_bias_walk), &sp->imu_gyro_bias_rw, 1,
    ANGULAR_RATE_WALK, CK_NOISE, NULL);
  Q("sensors.imu.gyro_bias", IN(imu, gyro_bias), &sp->imu_gyro_bias0, 1, ANGULAR_RATE, CK_NOISE,
    NULL);
  Q("sensors.imu.accel_noise", IN(imu, accel_noise), &sp->imu_accel_noise, 1, ACCELERATION,
    CK_NOISE, NULL);
  Q("sensors.imu.latency", IN(imu, latency), &sp->imu_latency, 1, TIME, CK_LATENCY, NULL);
  Q("sensors.depth.period", IN(dep, period), &sp->depth_period, 1, PERIOD, CK_PERIOD, NULL);
  Q("sensors.depth.noise", IN(dep, noise), &sp->depth_noise, 1, PRESSURE, CK_NOISE, NULL);
  Q("sensors.depth.quantum", IN(dep, quantum), &sp->depth_quantum, 1, PRESSURE, CK_NONNEG, NULL);
  Q("sensors.depth.latitude", IN(dep, latitude), &sp->depth_latitude, 1, ANGLE, CK_LATITUDE, NULL);
  Q("sensors.depth.temperature_surface", IN(dep, temperature_surface), &sp->temp_surface, 1,
    TEMPERATURE, CK_WATER_TEMP, NULL);
  Q("sensors.depth.temperature_deep", IN(dep, temperature_deep), &sp->temp_deep, 1, TEMPERATURE,
    CK_WATER_TEMP, NULL);
  Q("sensors.depth.thermocline", IN(dep, thermocline), &sp->thermocline, 1, LENGTH, CK_POS, NULL);
  Q("sensors.depth.temperature_noise", IN(dep, temperature_noise), &sp->temp_noise, 1, TEMPERATURE,
    CK_NOISE, NULL);
  Q("sensors.depth.latency", IN(dep, latency), &sp->depth_latency, 1, TIME, CK_LATENCY, NULL);
  Q("sensors.dvl.period", IN(dvl, period), &sp->dvl_period, 1, PERIOD, CK_PERIOD, NULL);
  Q("sensors.dvl.noise", IN(dvl, noise), &sp->dvl_noise, 1, SPEED, CK_NOISE, NULL);
  Q("sensors.dvl.min_altitude", IN(dvl, min_altitude), &sp->dvl_min_alt, 1, LENGTH, CK_NONNEG,
    NULL);
  Q("sensors.dvl.max_altitude", IN(dvl, max_altitude), &sp->dvl_max_alt, 1, LENGTH, CK_POS, NULL);
  Q("sensors.dvl.altitude_noise", IN(dvl, altitude_noise), &sp->dvl_alt_noise, 1, LENGTH, CK_NOISE,
    NULL);
  Q("sensors.dvl.latency", IN(dvl, latency), &sp->dvl_latency, 1, TIME, CK_LATENCY, NULL);
  Q("sensors.gps.period", IN(gps, period), &sp->gps_period, 1, PERIOD, CK_PERIOD, NULL);
  Q("sensors.gps.noise", IN(gps, noise), &sp->gps_noise, 1, LENGTH, CK_NOISE, NULL);
  Q("sensors.gps.antenna", IN(gps, antenna), sp->gps_antenna, 3, LENGTH, CK_ANY, k_xyz);
  Q("sensors.gps.origin_latitude", IN(gps, origin_latitude), &sp->origin_lat, 1, ANGLE,
    CK_ORIGIN_LAT, NULL);
  Q("sensors.gps.origin_longitude", IN(gps, origin_longitude), &sp->origin_lon, 1, ANGLE,
    CK_LONGITUDE, NULL);
  Q("sensors.gps.latency", IN(gps, latency), &sp->gps_latency, 1, TIME, CK_LATENCY, NULL);
  return n;
}

static size_t specs_battery(qspec_t *s, size_t n, const raw_battery_t *bat,
                            plant_sensor_params_t *sp) {
  Q("battery.energy", IN(bat, energy), &sp->battery_energy, 1, ENERGY, CK_POS, NULL);
  Q("battery.voltage_full", IN(bat, voltage_full), &sp->battery_v_full, 1, VOLTAGE, CK_POS, NULL);
  Q("battery.voltage_empty", IN(bat, voltage_empty), &sp->battery_v_empty, 1, VOLTAGE, CK_POS,
    NULL);
  Q("battery.resistance", IN(bat, resistance), &sp->battery_resistance, 1, RESISTANCE, CK_NONNEG,
    NULL);
  Q("battery.hotel_power", IN(bat, hotel_power), &sp->hotel_power, 1, POWER, CK_NONNEG, NULL);
  Q("battery.pump_efficiency", IN(bat, pump_efficiency), &sp->pump_efficiency, 1, DIMENSIONLESS,
    CK_FRACTION, NULL);
  Q("battery.pump_idle_power", IN(bat, pump_idle_power), &sp->pump_idle_power, 1, POWER, CK_NONNEG,
    NULL);
  Q("battery.shifter_power", IN(bat, shifter_power), &sp->shifter_power, 1, POWER, CK_NONNEG, NULL);
  Q("battery.rudder_power", IN(bat, rudder_power), &sp->rudder_power, 1, POWER, CK_NONNEG, NULL);
  Q("battery.thruster_power_coefficient", IN(bat, thruster_power_coefficient), &sp->thruster_k, 1,
    THRUSTER_POWER_COEF, CK_NONNEG, NULL);
  Q("battery.thruster_idle_power", IN(bat, thruster_idle_power), &sp->thruster_idle, 1, POWER,
    CK_NONNEG, NULL);
  return n;
}
#undef Q

static size_t build_specs(qspec_t *s, const raw_vehicle_t *r, plant_params_t *p,
                          plant_sensor_params_t *sp) {
  size_t n = specs_body(s, 0, r, p);
  n = specs_surfaces(s, n, r, p);
  n = specs_sensors(s, n, r->sensors, sp);
  return specs_battery(s, n, r->battery, sp);
}

static const char *article(const char *noun) {
  return strchr("aeiou", noun[0]) != NULL && noun[0] != '\0' ? "an" : "a";
}

static int is_blank(const char *s) {
  for (; *s != '\0'; s++)
    if (*s != ' ' && *s != '\t' && *s != '\n' && *s != '\r') return 0;
  return 1;
}

/* "0.3 m", or "-3 cc (-3e-06 m^3)" when the unit is not the SI one; a pure
 * number ("1") without its unit. */
static void show(char *buf, size_t n, double v, const char *unit, double si, bench_unit_dim_t dim) {
  if (strcmp(unit, "1") == 0 && v == si)
    snprintf(buf, n, "%g", v);
  else if (strcmp(unit, bench_unit_si(dim)) == 0 || v == si)
    snprintf(buf, n, "%g %s", v, unit);
  else
    snprintf(buf, n, "%g %s (%g %s)", v, unit, si, bench_unit_si(dim));
}

/* Range check of one SI value; returns NULL or what is wrong. */
static const char *check_value(check_t ck, double si) {
  double deg = si * DEG_PER_RAD;
  switch (ck) {
  case CK_ANY:
    return NULL;
  case CK_NONNEG:
    return si < 0.0 ? "is negative" : NULL;
  case CK_POS:
    return si > 0.0 ? NULL : "must be greater than 0";
  case CK_DENSITY:
    return si >= 900.0 && si <= 1100.0 ? NULL
                                       : "is outside 900..1100 kg/m^3 (sea water is 1020..1030)";
  case CK_HALF_ANGLE:
    return deg >= 0.0 && deg < 90.0 ? NULL : "must be in [0, 90) deg";
  case CK_SWEEP:
    return deg > -90.0 && deg < 90.0 ? NULL : "must be in (-90, 90) deg";
  case CK_STALL:
    return deg > 0.0 && deg < 90.0 ? NULL : "must be in (0, 90) deg";
  case CK_DEFLECTION:
    return deg >= 0.0 && deg <= 90.0 ? NULL : "must be in [0, 90] deg";
  case CK_LATITUDE:
    return deg >= -90.0 && deg <= 90.0 ? NULL : "must be in [-90, 90] deg";
  case CK_ORIGIN_LAT:
    return deg > -90.0 && deg < 90.0 ? NULL
                                     : "must be in (-90, 90) deg (at a pole east has no direction)";
  case CK_LONGITUDE:
    return deg >= -180.0 && deg <= 180.0 ? NULL : "must be in [-180, 180] deg";
  case CK_NOISE:
    return si < 0.0 ? "is negative" : NULL;
  case CK_PERIOD:
    return si > 0.0 && si <= 60.0 ? NULL : "must be in (0, 60] s";
  case CK_LATENCY:
    return si >= 0.0 && si <= 60.0 ? NULL : "must be in [0, 60] s";
  case CK_FRACTION:
    return si > 0.0 && si <= 1.0 ? NULL : "must be in (0, 1]";
  case CK_WATER_TEMP:
    return si >= -5.0 && si <= 40.0 ? NULL : "is outside -5..40 degC (liquid water at sea)";
  case CK_COMPRESS:
    return si >= 0.0 && si < 2e-9 ? NULL
                                  : "is outside 0..2e-9 1/Pa (sea water's is 4.4e-10 1/Pa; a hull "
                                    "is rigid at 0)";
  case CK_EXPANSION:
    return si > -1e-3 && si < 1e-3 ? NULL : "is outside -1e-3..1e-3 1/K (aluminium's is 7e-5 1/K)";
  }
  return NULL;
}

static int convert_one(byaml_doc_t *ld, const qspec_t *s, const plant_params_t *p, double *si) {
  char key[KEYPATH_MAX + 16], buf[512], shown[128];
  unsigned line, col;
  const raw_q_t *q = s->q;
  bench_unit_polar_ref_t ref;

  ref.density = p->trim_density;
  ref.area = p->wing_area;
  ref.chord = p->wing_span > 0.0 ? p->wing_area / p->wing_span : 0.0;

  snprintf(key, sizeof key, "%s.source", s->path);
  if (is_blank(q->source)) {
    byaml_value_pos(ld, key, &line, &col);
    return byaml_fail(ld, BENCH_VEHICLE_ESCHEMA, line, col, s->path,
                      "'source' is blank; say where the number comes from");
  }
  snprintf(key, sizeof key, "%s.unit", s->path);
  if (bench_unit_find(s->dim, q->unit) == NULL) {
    byaml_value_pos(ld, key, &line, &col);
    return byaml_fail(ld, BENCH_VEHICLE_EUNIT, line, col, s->path, "%s",
                      bench_unit_not_accepted(s->dim, q->unit, buf, sizeof buf));
  }
  for (unsigned i = 0; i < s->n; i++) {
    const char *bad;
    int rc;
    if (s->n > 1)
      snprintf(key, sizeof key, "%s.value[%u]", s->path, i);
    else
      snprintf(key, sizeof key, "%s.value", s->path);
    if (!isfinite(q->v[i])) {
      byaml_value_pos(ld, key, &line, &col);
      return byaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, s->path,
                        "value is not a finite number");
    }
    if (q->v[i] == 0.0 && bench_unit_find(s->dim, q->unit)->ref == BENCH_UNIT_REF_RECIPROCAL) {
      byaml_value_pos(ld, key, &line, &col);
      return byaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, s->path,
                        "value 0 %s has no period; a rate must be greater than 0", q->unit);
    }
    rc = bench_unit_to_si(s->dim, q->unit, q->v[i], &ref, &si[i]);
    if (rc == BENCH_UNIT_EREF && bench_unit_find(s->dim, q->unit)->ref == BENCH_UNIT_REF_HEAD) {
      snprintf(key, sizeof key, "%s.unit", s->path);
      byaml_value_pos(ld, key, &line, &col);
      return byaml_fail(ld, BENCH_VEHICLE_EUNIT, line, col, s->path,
                        "unit '%s' is a head of water (p = rho g h); converting it needs "
                        "trim_density > 0",
                        q->unit);
    }
    if (rc == BENCH_UNIT_EREF) {
      snprintf(key, sizeof key, "%s.unit", s->path);
      byaml_value_pos(ld, key, &line, &col);
      return byaml_fail(ld, BENCH_VEHICLE_EUNIT, line, col, s->path,
                        "unit '%s' is a dimensional coefficient (K in F = K V^2 or M = K V^2); "
                        "converting it, C = K / (0.5 rho S%s), needs wing.area > 0%s",
                        q->unit,
                        bench_unit_find(s->dim, q->unit)->ref == BENCH_UNIT_REF_MOMENT ? " c" : "",
                        bench_unit_find(s->dim, q->unit)->ref == BENCH_UNIT_REF_MOMENT
                            ? " and wing.span > 0 (mean chord c = area / span)"
                            : "");
    }
    if (rc != BENCH_UNIT_OK) {
      byaml_value_pos(ld, key, &line, &col);
      return byaml_fail(ld, BENCH_VEHICLE_EUNIT, line, col, s->path, "unit '%s': %s", q->unit,
                        bench_unit_strerror(rc));
    }
    if (!isfinite(si[i])) {
      byaml_value_pos(ld, key, &line, &col);
      return byaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, s->path,
                        "value overflows when converted to SI");
    }
    bad = check_value(s->ck, si[i]);
    if (bad != NULL) {
      byaml_value_pos(ld, key, &line, &col);
      if (is_angle_check(s->ck) &&
          bench_unit_find(BENCH_DIM_ANGLE, q->unit) != bench_unit_find(BENCH_DIM_ANGLE, "deg"))
        snprintf(shown, sizeof shown, "%g %s (%g deg)", q->v[i], q->unit, si[i] * DEG_PER_RAD);
      else if (is_angle_check(s->ck))
        snprintf(shown, sizeof shown, "%g %s", q->v[i], q->unit);
      else
        show(shown, sizeof shown, q->v[i], q->unit, si[i], s->dim);
      if (s->n > 1)
        return byaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, s->path, "entry %u (%s) = %s %s%s",
                          i + 1, s->labels != NULL ? s->labels[i] : "?", shown, bad,
                          s->ck == CK_NONNEG ? "; these entries cannot be negative" : "");
      if (s->ck == CK_NONNEG)
        return byaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, s->path,
                          "value %s is negative; %s %s cannot be negative", shown,
                          article(bench_unit_dim_name(s->dim)), bench_unit_dim_name(s->dim));
      if (s->ck == CK_NOISE)
        return byaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, s->path,
                          "value %s is negative; a noise level (1 sigma) cannot be negative",
                          shown);
      return byaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, s->path, "value %s %s", shown, bad);
    }
  }
  return BENCH_VEHICLE_OK;
}

/* Positions of a field's value for the cross checks. */
static int range_at(byaml_doc_t *ld, const char *field, const char *fmt, ...) BYAML_PRINTF(3, 4);

static int range_at(byaml_doc_t *ld, const char *field, const char *fmt, ...) {
  char key[KEYPATH_MAX + 16], msg[512];
  unsigned line, col;
  va_list ap;
  snprintf(key, sizeof key, "%s.value", field);
  byaml_value_pos(ld, key, &line, &col);
  va_start(ap, fmt);
  (void)vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return byaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, field, "%s", msg);
}

static int schema_at_key(byaml_doc_t *ld, const char *field, const char *msg) {
  unsigned line, col;
  byaml_key_pos(ld, field, &line, &col);
  return byaml_fail(ld, BENCH_VEHICLE_ESCHEMA, line, col, field, "%s", msg);
}

static int triangle_ok(const double I[3]) {
  double tol = 1e-9 * (I[0] + I[1] + I[2]);
  return I[0] <= I[1] + I[2] + tol && I[1] <= I[0] + I[2] + tol && I[2] <= I[0] + I[1] + tol;
}

static int cross_checks(byaml_doc_t *ld, const raw_vehicle_t *r, const plant_params_t *p) {
  const plant_myring_t *h = &p->hull;
  if (h->a_offset > h->a)
    return range_at(ld, "hull.a_offset", "a_offset %g m is longer than the nose a = %g m",
                    h->a_offset, h->a);
  if (h->c_offset > h->c)
    return range_at(ld, "hull.c_offset", "c_offset %g m is longer than the tail c = %g m",
                    h->c_offset, h->c);
  if (!(h->a + h->b + h->c - h->a_offset - h->c_offset > 0.0))
    return range_at(ld, "hull.b", "the hull has no length (a + b + c - a_offset - c_offset = 0)");
  plant_hull_props_t hp;
  if (plant_hull_properties(h, &hp) != PLANT_OK) /* found by tests/fuzz/fuzz_vehicle */
    return range_at(ld, "hull.theta",
                    "Myring's tail with c = %g m, d = %g m and theta = %g deg leaves the hull's "
                    "diameter or crosses its axis (its radius must stay within 0 .. d/2 over "
                    "the tail): a smaller theta or a longer tail makes a hull",
                    h->c, h->d, h->theta * 57.29577951308232);
  if (!triangle_ok(p->fixed.inertia))
    return range_at(ld, "masses.fixed.inertia",
                    "no rigid body has these principal inertias: each must be <= the sum of the "
                    "other two");
  if (!triangle_ok(p->moving.inertia))
    return range_at(ld, "masses.moving.inertia",
                    "no rigid body has these principal inertias: each must be <= the sum of the "
                    "other two");
  if (p->shifter_min > p->shifter_max)
    return range_at(ld, "masses.moving.travel_min", "travel_min %g m is above travel_max %g m",
                    p->shifter_min, p->shifter_max);
  if (p->ballast_min > p->ballast_max)
    return range_at(ld, "buoyancy_engine.min", "min %g m^3 is above max %g m^3", p->ballast_min,
                    p->ballast_max);
  if (p->ballast_kind == PLANT_BALLAST_BLADDER && r->buoyancy_engine.water_mass0 != NULL)
    return schema_at_key(ld, "buoyancy_engine.water_mass0",
                         "water_mass0 applies to kind: water only (this engine is a bladder)");
  if (p->ballast_kind == PLANT_BALLAST_WATER) {
    double left = p->ballast_water_mass0 - p->trim_density * p->ballast_max;
    if (left < -1e-9)
      return range_at(ld,
                      r->buoyancy_engine.water_mass0 != NULL ? "buoyancy_engine.water_mass0"
                                                             : "buoyancy_engine.max",
                      "at ballast max (%g m^3) the tank would hold %g kg of water; water_mass0 "
                      "must be at least trim_density * max = %g kg",
                      p->ballast_max, left, p->trim_density * p->ballast_max);
  }
  if (p->added_mass_method == PLANT_ADDED_MASS_EXPLICIT && r->added_mass.values == NULL)
    return schema_at_key(ld, "added_mass",
                         "method: explicit needs 'values' (X_udot, Y_vdot, Z_wdot, K_pdot, "
                         "M_qdot, N_rdot; unit SI)");
  if (p->added_mass_method == PLANT_ADDED_MASS_STRIP && r->added_mass.values != NULL)
    return schema_at_key(ld, "added_mass.values",
                         "values are used only with method: explicit (method is strip)");
  if (p->wing_area > 0.0 && !(p->wing_span > 0.0))
    return range_at(ld, "wing.span", "a wing with area %g m^2 needs a span > 0", p->wing_area);
  if (p->tail_area > 0.0 && !(p->tail_span > 0.0))
    return range_at(ld, "tail.span", "tail fins with area %g m^2 need a span > 0", p->tail_area);
  if (p->rudder_area > 0.0 && !(p->rudder_span > 0.0))
    return range_at(ld, "rudder.span", "a rudder with area %g m^2 needs a span > 0",
                    p->rudder_area);
  return BENCH_VEHICLE_OK;
}

/* Cross checks of the sensor and battery sections that the file gives. */
static int sensor_checks(byaml_doc_t *ld, const raw_vehicle_t *r, const plant_sensor_params_t *sp) {
  if (IN(r->sensors, dvl) != NULL && !(sp->dvl_min_alt < sp->dvl_max_alt))
    return range_at(ld, "sensors.dvl.min_altitude",
                    "min_altitude %g m is not below max_altitude %g m: the DVL would never "
                    "lock on the bottom",
                    sp->dvl_min_alt, sp->dvl_max_alt);
  if (r->battery != NULL && !(sp->battery_v_empty < sp->battery_v_full))
    return range_at(ld, "battery.voltage_empty",
                    "voltage_empty %g V is not below voltage_full %g V", sp->battery_v_empty,
                    sp->battery_v_full);
  return BENCH_VEHICLE_OK;
}

static int convert(byaml_doc_t *ld, const raw_vehicle_t *r, plant_params_t *p,
                   plant_sensor_params_t *sp) {
  qspec_t specs[SPECS_MAX];
  size_t n;
  unsigned line, col;
  int rc;

  if (strcmp(r->format, "1") != 0) {
    byaml_value_pos(ld, "format", &line, &col);
    return byaml_fail(ld, BENCH_VEHICLE_ESCHEMA, line, col, "format",
                      "format '%s' is not known; this loader reads format 1", r->format);
  }
  for (const char *c = r->name; *c != '\0'; c++) {
    if ((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
        *c == '-' || *c == '_' || *c == '.')
      continue;
    byaml_value_pos(ld, "name", &line, &col);
    return byaml_fail(
        ld, BENCH_VEHICLE_ESCHEMA, line, col, "name",
        "'%s' is not an identifier (letters, digits, '-', '_', '.'); put prose in title", r->name);
  }
  p->ballast_kind = (plant_ballast_kind_t)r->buoyancy_engine.kind;
  p->added_mass_method = (plant_added_mass_method_t)r->added_mass.method;
  if (IN(r->sensors, depth) != NULL) sp->depth_unesco = r->sensors->depth->conversion;

  n = build_specs(specs, r, p, sp);
  for (size_t i = 0; i < n; i++) {
    double si[6];
    if (specs[i].q == NULL) continue;
    rc = convert_one(ld, &specs[i], p, si);
    if (rc != BENCH_VEHICLE_OK) return rc;
    for (unsigned k = 0; k < specs[i].n; k++)
      specs[i].dst[k] = si[k];
  }
  rc = cross_checks(ld, r, p);
  if (rc != BENCH_VEHICLE_OK) return rc;
  return sensor_checks(ld, r, sp);
}

/* ======================================================================
 * Public
 * ====================================================================== */
unsigned long long bench_vehicle_fnv1a64(const void *data, size_t n) {
  const unsigned char *p = data;
  unsigned long long h = 0xcbf29ce484222325ULL;
  for (size_t i = 0; i < n; i++) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

int bench_vehicle_load(const char *path, plant_params_t *out, bench_vehicle_info_t *info, char *err,
                       size_t errlen) {
  return bench_vehicle_load_ex(path, out, NULL, info, err, errlen);
}

int bench_vehicle_load_ex(const char *path, plant_params_t *out, plant_sensor_params_t *sp,
                          bench_vehicle_info_t *info, char *err, size_t errlen) {
  return bench_vehicle_load_text(path, NULL, 0, out, sp, info, err, errlen);
}

int bench_vehicle_load_text(const char *path, const char *text, size_t len, plant_params_t *out,
                            plant_sensor_params_t *sp, bench_vehicle_info_t *info, char *err,
                            size_t errlen) {
  byaml_doc_t ld;
  void *data = NULL;
  plant_params_t tmp;
  plant_sensor_params_t stmp;
  int rc = byaml_init(&ld, &k_yaml, path, out == NULL ? "out" : NULL, err, errlen);

  if (rc == BENCH_VEHICLE_OK && text != NULL) byaml_use_text(&ld, text, len);
  if (rc == BENCH_VEHICLE_OK) rc = byaml_load(&ld, &k_schema, &data, cyaml_failure);
  if (rc == BENCH_VEHICLE_OK) {
    plant_params_default(&tmp);
    plant_sensor_params_default(&stmp);
    rc = convert(&ld, data, &tmp, &stmp);
  }
  if (rc == BENCH_VEHICLE_OK) {
    const raw_vehicle_t *r = data;
    *out = tmp;
    if (sp != NULL) *sp = stmp;
    if (info != NULL) {
      byaml_copy(info->name, sizeof info->name, r->name);
      byaml_copy(info->title, sizeof info->title, r->title);
      byaml_copy(info->path, sizeof info->path, path);
      info->hash = bench_vehicle_fnv1a64(ld.buf, ld.len);
    }
  }
  byaml_done(&ld, &k_schema, data);
  return rc;
}

const cyaml_schema_value_t *bench_vehicle_schema(void) {
  return &k_schema;
}

/* The SI range a check admits: [lo, hi], an open bound flagged. */
static void check_range(check_t ck, double *lo, double *hi, int *lo_open, int *hi_open) {
  const double r = 1.0 / DEG_PER_RAD;
  double l = -HUGE_VAL, h = HUGE_VAL;
  int lopen = 0, hopen = 0;
  switch (ck) {
  case CK_ANY:
    break;
  case CK_NONNEG:
  case CK_NOISE:
    l = 0.0;
    break;
  case CK_POS:
    l = 0.0;
    lopen = 1;
    break;
  case CK_DENSITY:
    l = 900.0;
    h = 1100.0;
    break;
  case CK_HALF_ANGLE:
    l = 0.0;
    h = 90.0 * r;
    hopen = 1;
    break;
  case CK_SWEEP:
    l = -90.0 * r;
    h = 90.0 * r;
    lopen = hopen = 1;
    break;
  case CK_STALL:
    l = 0.0;
    h = 90.0 * r;
    lopen = hopen = 1;
    break;
  case CK_DEFLECTION:
    l = 0.0;
    h = 90.0 * r;
    break;
  case CK_LATITUDE:
    l = -90.0 * r;
    h = 90.0 * r;
    break;
  case CK_ORIGIN_LAT:
    l = -90.0 * r;
    h = 90.0 * r;
    lopen = hopen = 1;
    break;
  case CK_LONGITUDE:
    l = -180.0 * r;
    h = 180.0 * r;
    break;
  case CK_PERIOD:
    l = 0.0;
    h = 60.0;
    lopen = 1;
    break;
  case CK_LATENCY:
    l = 0.0;
    h = 60.0;
    break;
  case CK_FRACTION:
    l = 0.0;
    h = 1.0;
    lopen = 1;
    break;
  case CK_WATER_TEMP:
    l = -5.0;
    h = 40.0;
    break;
  case CK_COMPRESS:
    l = 0.0;
    h = 2e-9;
    hopen = 1;
    break;
  case CK_EXPANSION:
    l = -1e-3;
    h = 1e-3;
    lopen = hopen = 1;
    break;
  }
  *lo = l;
  *hi = h;
  *lo_open = lopen;
  *hi_open = hopen;
}

int bench_vehicle_field(const char *field, bench_vehicle_field_t *out) {
  /* zero sections: only the table's paths, dimensions and checks are read */
  raw_imu_t imu = {0};
  raw_depth_t dep = {0};
  raw_dvl_t dvl = {0};
  raw_gps_t gps = {0};
  raw_battery_t bat = {0};
  raw_sensors_t sv = {&imu, &dep, &dvl, &gps};
  raw_vehicle_t rv;
  plant_params_t p;
  plant_sensor_params_t sp;
  qspec_t specs[SPECS_MAX];
  memset(&rv, 0, sizeof rv);
  rv.sensors = &sv;
  rv.battery = &bat;
  size_t n = build_specs(specs, &rv, &p, &sp);
  for (size_t i = 0; i < n; i++) {
    if (strcmp(specs[i].path, field) != 0) continue;
    if (out != NULL) {
      out->dim = specs[i].dim;
      out->n = specs[i].n;
      check_range(specs[i].ck, &out->lo, &out->hi, &out->lo_open, &out->hi_open);
    }
    return BENCH_VEHICLE_OK;
  }
  return BENCH_VEHICLE_ESCHEMA;
}

const char *bench_vehicle_strerror(int err) {
  static const char *const k_what[] = {
      [-BENCH_VEHICLE_OK] = "success",
      [-BENCH_VEHICLE_EINVAL] = "invalid argument",
      [-BENCH_VEHICLE_EIO] = "cannot read the vehicle file",
      [-BENCH_VEHICLE_EPARSE] = "vehicle file is not valid YAML",
      [-BENCH_VEHICLE_ESCHEMA] = "vehicle file does not follow the format",
      [-BENCH_VEHICLE_EUNIT] = "unit not accepted for a vehicle file field",
      [-BENCH_VEHICLE_ERANGE] = "physically impossible value in the vehicle file",
      [-BENCH_VEHICLE_ENOMEM] = "out of memory loading the vehicle file",
  };
  const int n = (int)(sizeof k_what / sizeof k_what[0]);
  if (err > 0 || err <= -n || k_what[-err] == NULL) return "unknown vehicle file error";
  return k_what[-err];
}
