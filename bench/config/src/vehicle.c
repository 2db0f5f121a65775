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
 *  3. units are converted to SI and ranges checked, field by field, in the
 *     order of the table; errors are positioned through pass 1.
 * The table is vehicle_fields.def: one row per quantity gives its member of
 * the raw struct, its schema entry and its spec (path, dimension, range,
 * where it goes in plant_params_t or plant_sensor_params_t).
 */
#include "hug/bench_vehicle.h"

#include <cyaml/cyaml.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hug/bench_unit.h"
#include "hug/bench_yaml.h"
#include "hug/plant_sensors.h"
#include "schemas.h"

#define KEYPATH_MAX 128 /* longest key path accepted */
#define DEG_PER_RAD (180.0 / 3.14159265358979323846)

/* ======================================================================
 * Raw form, as libcyaml loads it.  Every quantity is a raw_q_t whatever its
 * shape (number, [x, y, z] or six numbers); absent optional ones are NULL.
 * The sections' structs come from vehicle_fields.def; the mappings that
 * only nest sections (masses, sensors) and the top level, which also holds
 * the text fields and the sections by value or pointer, are written out.
 * ====================================================================== */
typedef struct {
  double v[6];
  char *unit;
  char *source;
} raw_q_t;

#define VEHICLE_SECTION(sec, path, raw) typedef struct {
#define VEHICLE_Q(sec, key, shape, req, dst, dim, check, labels) raw_q_t *key;
#define VEHICLE_ENUM(sec, key, values, dst) int key;
#define VEHICLE_END(sec)                                                                           \
  }                                                                                                \
  raw_##sec##_t;
#include "vehicle_fields.def"

typedef struct {
  raw_fixed_t fixed;
  raw_moving_t moving;
} raw_masses_t;

/* Sections are pointers: NULL = absent (the defaults stay). */
typedef struct {
  raw_imu_t *imu;
  raw_depth_t *depth;
  raw_dvl_t *dvl;
  raw_gps_t *gps;
} raw_sensors_t;

typedef struct {
  char *format, *name, *title;
#define VEHICLE_TOP(key, shape, req, dst, dim, check, labels) raw_q_t *key;
#include "vehicle_fields.def"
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

static const cyaml_strval_t k_kinds[] = {
    {"bladder", PLANT_BALLAST_BLADDER},
    {"water", PLANT_BALLAST_WATER},
};

static const cyaml_strval_t k_methods[] = {
    {"strip", PLANT_ADDED_MASS_STRIP},
    {"explicit", PLANT_ADDED_MASS_EXPLICIT},
};

static const cyaml_strval_t k_conversions[] = {
    {"unesco", 1},
    {"density", 0},
};

#define VEHICLE_SECTION(sec, path, raw) static const cyaml_schema_field_t k_##sec[] = {
#define VEHICLE_Q(sec, key, shape, req, dst, dim, check, labels)                                   \
  shape(#key, req, raw_##sec##_t, key),
#define VEHICLE_ENUM(sec, key, values, dst)                                                        \
  CYAML_FIELD_ENUM(#key, CYAML_FLAG_STRICT, raw_##sec##_t, key, values, CYAML_ARRAY_LEN(values)),
#define VEHICLE_END(sec)                                                                           \
  CYAML_FIELD_END                                                                                  \
  }                                                                                                \
  ;
#include "vehicle_fields.def"

static const cyaml_schema_field_t k_masses[] = {
    CYAML_FIELD_MAPPING("fixed", CYAML_FLAG_DEFAULT, raw_masses_t, fixed, k_fixed),
    CYAML_FIELD_MAPPING("moving", CYAML_FLAG_DEFAULT, raw_masses_t, moving, k_moving),
    CYAML_FIELD_END};

static const cyaml_schema_field_t k_sensors[] = {
    CYAML_FIELD_MAPPING_PTR("imu", OPT, raw_sensors_t, imu, k_imu),
    CYAML_FIELD_MAPPING_PTR("depth", OPT, raw_sensors_t, depth, k_depth),
    CYAML_FIELD_MAPPING_PTR("dvl", OPT, raw_sensors_t, dvl, k_dvl),
    CYAML_FIELD_MAPPING_PTR("gps", OPT, raw_sensors_t, gps, k_gps), CYAML_FIELD_END};

static const cyaml_schema_field_t k_top[] = {
    CYAML_FIELD_STRING_PTR("format", CYAML_FLAG_POINTER, raw_vehicle_t, format, 1, 16),
    CYAML_FIELD_STRING_PTR("name", CYAML_FLAG_POINTER, raw_vehicle_t, name, 1, 63),
    CYAML_FIELD_STRING_PTR("title", CYAML_FLAG_POINTER, raw_vehicle_t, title, 1, 159),
#define VEHICLE_TOP(key, shape, req, dst, dim, check, labels) shape(#key, req, raw_vehicle_t, key),
#include "vehicle_fields.def"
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

static const bench_yaml_cfg_t k_yaml = {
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
  return bench_yaml_schema_at(&k_schema, path);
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
  bench_yaml_copy(field, n, path);
  sub[0] = '\0';
  if (dot == NULL) return;
  snprintf(parent, sizeof parent, "%.*s", (int)(dot - path), path);
  if (is_quantity(schema_at(parent))) {
    bench_yaml_copy(field, n, parent);
    bench_yaml_copy(sub, m, dot + 1);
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
      if (used < n) bench_yaml_list_enum(v, NULL, buf + used, n - used);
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
  return bench_yaml_after(s, prefix) != NULL;
}

/* Counts the entries recorded as "path[i]" (the items of a list). */
static unsigned count_entries(const bench_yaml_doc_t *ld, const char *path) {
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
static void refused_value(const bench_yaml_doc_t *ld, const char *w, const char *path, char *full,
                          size_t n) {
  const bench_yaml_log_t *lg = &ld->log;
  bench_yaml_copy(full, n, path);
  if (lg->n == 0 || lg->fr[0].kind != 's' || starts_with(w, "Insufficient entries") ||
      starts_with(w, "Excessive entries"))
    return;
  for (size_t i = 0; i < ld->n; i++)
    if (ld->marks[i].vl == lg->fr[0].line && ld->marks[i].vc == lg->fr[0].col &&
        strncmp(ld->marks[i].path, path, strlen(path)) == 0 &&
        ld->marks[i].path[strlen(path)] == '[') {
      bench_yaml_copy(full, n, ld->marks[i].path);
      return;
    }
}

/* A value libcyaml refused: a bad number, enum or string, a wrong kind of
 * node, a list of the wrong length, ... */
static int value_failure(bench_yaml_doc_t *ld, cyaml_err_t e, int code, const char *w,
                         const char *path) {
  char full[KEYPATH_MAX + 80], field[KEYPATH_MAX], sub[KEYPATH_MAX], buf[512];
  char what[KEYPATH_MAX + 16];
  unsigned line = 1, col = 1;
  refused_value(ld, w, path, full, sizeof full);
  bench_yaml_value_pos(ld, full, &line, &col);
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
    return bench_yaml_fail(ld, code, line, col, field, "%s must be a number, got '%s'", what,
                           w + strlen("Invalid FLOAT value: "));
  if (starts_with(w, "FLOAT ")) /* overflow / underflow of a double */
    return bench_yaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, field,
                           "%s %s is beyond the range of a "
                           "double",
                           what, strchr(w, ':') != NULL ? strchr(w, ':') + 2 : "");
  if (starts_with(w, "Invalid INT value: ") || starts_with(w, "Invalid UINT value: "))
    return bench_yaml_fail(ld, code, line, col, field, "%s must be an integer, got %s", what,
                           strchr(w, ':') + 2);
  if (starts_with(w, "Invalid ENUM value: ")) {
    describe_expected(schema_at(full), buf, sizeof buf);
    return bench_yaml_fail(ld, code, line, col, field, "'%s' is not accepted; use %s",
                           w + strlen("Invalid ENUM value: "), buf);
  }
  if (starts_with(w, "Expecting ")) {
    char exp[32] = "", got[32] = "";
    (void)sscanf(w, "Expecting %31s got event: %31s", exp, got);
    describe_expected(schema_at(full), buf, sizeof buf);
    return bench_yaml_fail(ld, code, line, col, field, "%s must be %s, got %s", what, buf,
                           describe_event(got));
  }
  if (starts_with(w, "Insufficient entries") || starts_with(w, "Excessive entries")) {
    const cyaml_schema_value_t *v = schema_at(path);
    unsigned want = v != NULL ? (unsigned)v->sequence.min : 0;
    return bench_yaml_fail(ld, code, line, col, field, "%s needs %u numbers, got %u", what, want,
                           count_entries(ld, path));
  }
  if (starts_with(w, "STRING length < "))
    return bench_yaml_fail(ld, code, line, col, field, "%s must not be empty", what);
  if (starts_with(w, "STRING length > "))
    return bench_yaml_fail(ld, code, line, col, field, "%s is longer than %s characters", what,
                           w + strlen("STRING length > "));
  if (starts_with(w, "Mapping field already seen: "))
    return bench_yaml_fail(ld, code, line, col, field, "key given twice");
  return bench_yaml_fail(ld, code, line, col, field, "%s (%s)", w[0] != '\0' ? w : "rejected",
                         cyaml_strerror(e));
}

static int cyaml_failure(bench_yaml_doc_t *ld, cyaml_err_t e) {
  bench_yaml_cyerr_t ce;
  int code = e == CYAML_ERR_LIBYAML_PARSER ? BENCH_VEHICLE_EPARSE : BENCH_VEHICLE_ESCHEMA;
  int rc = bench_yaml_cyaml_error(ld, e, NULL, &ce);
  if (rc != BENCH_VEHICLE_OK) return rc;
  if (ce.kind == BYAML_CY_MISSING && is_quantity(schema_at(ce.encl)))
    return bench_yaml_fail(
        ld, code, ce.line, ce.col, ce.encl,
        "'%s' is missing: every quantity is {value, unit, source}%s", ce.key,
        strcmp(ce.key, "source") == 0 ? "; 'source' says where the number comes from" : "");
  if (ce.kind != BYAML_CY_OTHER) return bench_yaml_schema_fail(ld, code, &k_schema, &ce);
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
  const char *at;   /* the section's path ("" at the top level) */
  const char *key;  /* the quantity's key in it */
  const raw_q_t *q; /* NULL: optional and absent */
  double *dst;
  unsigned n;
  bench_unit_dim_t dim;
  check_t ck;
  const char *const *labels; /* names of vector entries, or NULL */
} qspec_t;

static const char *const k_xyz[] = {"x", "y", "z"};
static const char *const k_poly[] = {"J^0", "J^1", "J^2"};
static const char *const k_ixyz[] = {"Ixx", "Iyy", "Izz"};
static const char *const k_added_lab[] = {"X_udot", "Y_vdot", "Z_wdot",
                                          "K_pdot", "M_qdot", "N_rdot"};
static const char *const k_quad_lab[] = {"X_uu", "Y_vv", "Z_ww", "K_pp", "M_qq", "N_rr"};
static const char *const k_lin_lab[] = {"X_u", "Y_v", "Z_w", "K_p", "M_q", "N_r"};

/* The number of quantities, the table's rows. */
enum {
  SPECS_N = 0
#define VEHICLE_TOP(key, shape, req, dst, dim, check, labels) +1
#define VEHICLE_Q(sec, key, shape, req, dst, dim, check, labels) +1
#include "vehicle_fields.def"
};

/* The quantity m of an optional section sec (NULL when sec is absent). */
#define IN(sec, m) ((sec) != NULL ? (sec)->m : NULL)

/* A shape's number of values, and its destination as a double *. */
#define SHAPE_N_Q1 1
#define SHAPE_N_Q3 3
#define SHAPE_N_Q6 6
#define SHAPE_DST_Q1(d) &(d)
#define SHAPE_DST_Q3(d) (d)
#define SHAPE_DST_Q6(d) (d)

/* The specs, one per row of the table and in its order (the order they
 * are converted in), from r into p and sp; returns their number.  Every
 * path fits in KEYPATH_MAX (checked here, at compile time). */
static size_t build_specs(qspec_t *s, const raw_vehicle_t *r, plant_params_t *p,
                          plant_sensor_params_t *sp) {
  size_t n = 0;
#define SPEC(AT, KEY, RAW, SHAPE, DST, DIM, CHECK, LABELS)                                         \
  _Static_assert(sizeof(AT) + sizeof(#KEY) <= KEYPATH_MAX, "key path too long");                   \
  s[n++] = (qspec_t){.at = AT,                                                                     \
                     .key = #KEY,                                                                  \
                     .q = RAW,                                                                     \
                     .dst = SHAPE_DST_##SHAPE(DST),                                                \
                     .n = SHAPE_N_##SHAPE,                                                         \
                     .dim = BENCH_DIM_##DIM,                                                       \
                     .ck = CK_##CHECK,                                                             \
                     .labels = LABELS};
#define VEHICLE_TOP(key, shape, req, dst, dim, check, labels)                                      \
  SPEC("", key, r->key, shape, dst, dim, check, labels)
#define VEHICLE_SECTION(sec, path, raw)                                                            \
  {                                                                                                \
    static const char at_[] = path;                                                                \
    const raw_##sec##_t *sec_ = raw;
#define VEHICLE_Q(sec, key, shape, req, dst, dim, check, labels)                                   \
  SPEC(at_, key, IN(sec_, key), shape, dst, dim, check, labels)
#define VEHICLE_END(sec) }
#include "vehicle_fields.def"
#undef SPEC
  return n;
}

/* The choices (enums) of the sections the file gives, into p and sp. */
static void set_choices(const raw_vehicle_t *r, plant_params_t *p, plant_sensor_params_t *sp) {
#define VEHICLE_SECTION(sec, path, raw)                                                            \
  {                                                                                                \
    const raw_##sec##_t *sec_ = raw;
#define VEHICLE_ENUM(sec, key, values, dst)                                                        \
  if (sec_ != NULL) dst = sec_->key;
#define VEHICLE_END(sec)                                                                           \
  (void)sec_;                                                                                      \
  }
#include "vehicle_fields.def"
}

/* A spec's path in the file: "hull.a", "trim_density". */
static void spec_path(const qspec_t *s, char *buf, size_t n) {
  snprintf(buf, n, "%s%s%s", s->at, s->at[0] != '\0' ? "." : "", s->key);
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

static int convert_one(bench_yaml_doc_t *ld, const qspec_t *s, const plant_params_t *p,
                       double *si) {
  /* key: the path (< KEYPATH_MAX) and ".value[N]" for any unsigned N: never truncated */
  char path[KEYPATH_MAX], key[KEYPATH_MAX + 32], buf[512], shown[128];
  unsigned line, col;
  const raw_q_t *q = s->q;
  bench_unit_polar_ref_t ref;

  spec_path(s, path, sizeof path);
  ref.density = p->trim_density;
  ref.area = p->wing_area;
  ref.chord = p->wing_span > 0.0 ? p->wing_area / p->wing_span : 0.0;

  snprintf(key, sizeof key, "%s.source", path);
  if (is_blank(q->source)) {
    bench_yaml_value_pos(ld, key, &line, &col);
    return bench_yaml_fail(ld, BENCH_VEHICLE_ESCHEMA, line, col, path,
                           "'source' is blank; say where the number comes from");
  }
  snprintf(key, sizeof key, "%s.unit", path);
  if (bench_unit_find(s->dim, q->unit) == NULL) {
    bench_yaml_value_pos(ld, key, &line, &col);
    return bench_yaml_fail(ld, BENCH_VEHICLE_EUNIT, line, col, path, "%s",
                           bench_unit_not_accepted(s->dim, q->unit, buf, sizeof buf));
  }
  for (unsigned i = 0; i < s->n; i++) {
    const char *bad;
    int rc;
    if (s->n > 1)
      snprintf(key, sizeof key, "%s.value[%u]", path, i);
    else
      snprintf(key, sizeof key, "%s.value", path);
    if (!isfinite(q->v[i])) {
      bench_yaml_value_pos(ld, key, &line, &col);
      return bench_yaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, path,
                             "value is not a finite number");
    }
    if (q->v[i] == 0.0 && bench_unit_find(s->dim, q->unit)->ref == BENCH_UNIT_REF_RECIPROCAL) {
      bench_yaml_value_pos(ld, key, &line, &col);
      return bench_yaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, path,
                             "value 0 %s has no period; a rate must be greater than 0", q->unit);
    }
    rc = bench_unit_to_si(s->dim, q->unit, q->v[i], &ref, &si[i]);
    if (rc == BENCH_UNIT_EREF && bench_unit_find(s->dim, q->unit)->ref == BENCH_UNIT_REF_HEAD) {
      snprintf(key, sizeof key, "%s.unit", path);
      bench_yaml_value_pos(ld, key, &line, &col);
      return bench_yaml_fail(ld, BENCH_VEHICLE_EUNIT, line, col, path,
                             "unit '%s' is a head of water (p = rho g h); converting it needs "
                             "trim_density > 0",
                             q->unit);
    }
    if (rc == BENCH_UNIT_EREF) {
      snprintf(key, sizeof key, "%s.unit", path);
      bench_yaml_value_pos(ld, key, &line, &col);
      return bench_yaml_fail(
          ld, BENCH_VEHICLE_EUNIT, line, col, path,
          "unit '%s' is a dimensional coefficient (K in F = K V^2 or M = K V^2); "
          "converting it, C = K / (0.5 rho S%s), needs wing.area > 0%s",
          q->unit, bench_unit_find(s->dim, q->unit)->ref == BENCH_UNIT_REF_MOMENT ? " c" : "",
          bench_unit_find(s->dim, q->unit)->ref == BENCH_UNIT_REF_MOMENT
              ? " and wing.span > 0 (mean chord c = area / span)"
              : "");
    }
    if (rc != BENCH_UNIT_OK) {
      bench_yaml_value_pos(ld, key, &line, &col);
      return bench_yaml_fail(ld, BENCH_VEHICLE_EUNIT, line, col, path, "unit '%s': %s", q->unit,
                             bench_unit_strerror(rc));
    }
    if (!isfinite(si[i])) {
      bench_yaml_value_pos(ld, key, &line, &col);
      return bench_yaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, path,
                             "value overflows when converted to SI");
    }
    bad = check_value(s->ck, si[i]);
    if (bad != NULL) {
      bench_yaml_value_pos(ld, key, &line, &col);
      if (is_angle_check(s->ck) &&
          bench_unit_find(BENCH_DIM_ANGLE, q->unit) != bench_unit_find(BENCH_DIM_ANGLE, "deg"))
        snprintf(shown, sizeof shown, "%g %s (%g deg)", q->v[i], q->unit, si[i] * DEG_PER_RAD);
      else if (is_angle_check(s->ck))
        snprintf(shown, sizeof shown, "%g %s", q->v[i], q->unit);
      else
        show(shown, sizeof shown, q->v[i], q->unit, si[i], s->dim);
      if (s->n > 1)
        return bench_yaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, path, "entry %u (%s) = %s %s%s",
                               i + 1, s->labels != NULL ? s->labels[i] : "?", shown, bad,
                               s->ck == CK_NONNEG ? "; these entries cannot be negative" : "");
      if (s->ck == CK_NONNEG)
        return bench_yaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, path,
                               "value %s is negative; %s %s cannot be negative", shown,
                               article(bench_unit_dim_name(s->dim)), bench_unit_dim_name(s->dim));
      if (s->ck == CK_NOISE)
        return bench_yaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, path,
                               "value %s is negative; a noise level (1 sigma) cannot be negative",
                               shown);
      return bench_yaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, path, "value %s %s", shown, bad);
    }
  }
  return BENCH_VEHICLE_OK;
}

/* Positions of a field's value for the cross checks. */
static int range_at(bench_yaml_doc_t *ld, const char *field, const char *fmt, ...)
    BYAML_PRINTF(3, 4);

static int range_at(bench_yaml_doc_t *ld, const char *field, const char *fmt, ...) {
  char key[KEYPATH_MAX + 16], msg[512];
  unsigned line, col;
  va_list ap;
  snprintf(key, sizeof key, "%s.value", field);
  bench_yaml_value_pos(ld, key, &line, &col);
  va_start(ap, fmt);
  (void)vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return bench_yaml_fail(ld, BENCH_VEHICLE_ERANGE, line, col, field, "%s", msg);
}

static int schema_at_key(bench_yaml_doc_t *ld, const char *field, const char *msg) {
  unsigned line, col;
  bench_yaml_key_pos(ld, field, &line, &col);
  return bench_yaml_fail(ld, BENCH_VEHICLE_ESCHEMA, line, col, field, "%s", msg);
}

static int triangle_ok(const double I[3]) {
  double tol = 1e-9 * (I[0] + I[1] + I[2]);
  return I[0] <= I[1] + I[2] + tol && I[1] <= I[0] + I[2] + tol && I[2] <= I[0] + I[1] + tol;
}

static int cross_checks(bench_yaml_doc_t *ld, const raw_vehicle_t *r, const plant_params_t *p) {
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
static int sensor_checks(bench_yaml_doc_t *ld, const raw_vehicle_t *r,
                         const plant_sensor_params_t *sp) {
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

static int convert(bench_yaml_doc_t *ld, const raw_vehicle_t *r, plant_params_t *p,
                   plant_sensor_params_t *sp) {
  qspec_t specs[SPECS_N];
  size_t n;
  unsigned line, col;
  int rc;

  if (strcmp(r->format, "1") != 0) {
    bench_yaml_value_pos(ld, "format", &line, &col);
    return bench_yaml_fail(ld, BENCH_VEHICLE_ESCHEMA, line, col, "format",
                           "format '%s' is not known; this loader reads format 1", r->format);
  }
  for (const char *c = r->name; *c != '\0'; c++) {
    if ((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
        *c == '-' || *c == '_' || *c == '.')
      continue;
    bench_yaml_value_pos(ld, "name", &line, &col);
    return bench_yaml_fail(
        ld, BENCH_VEHICLE_ESCHEMA, line, col, "name",
        "'%s' is not an identifier (letters, digits, '-', '_', '.'); put prose in title", r->name);
  }
  set_choices(r, p, sp);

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
  bench_yaml_doc_t ld;
  void *data = NULL;
  plant_params_t tmp;
  plant_sensor_params_t stmp;
  int rc = bench_yaml_init(&ld, &k_yaml, path, out == NULL ? "out" : NULL, err, errlen);

  if (rc == BENCH_VEHICLE_OK && text != NULL) bench_yaml_use_text(&ld, text, len);
  if (rc == BENCH_VEHICLE_OK) rc = bench_yaml_load(&ld, &k_schema, &data, cyaml_failure);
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
      bench_yaml_copy(info->name, sizeof info->name, r->name);
      bench_yaml_copy(info->title, sizeof info->title, r->title);
      bench_yaml_copy(info->path, sizeof info->path, path);
      info->hash = bench_vehicle_fnv1a64(ld.buf, ld.len);
    }
  }
  bench_yaml_done(&ld, &k_schema, data);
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
  /* a file of no sections: only the table's paths, dimensions and checks are read */
  raw_vehicle_t rv;
  plant_params_t p;
  plant_sensor_params_t sp;
  qspec_t specs[SPECS_N];
  char path[KEYPATH_MAX];
  memset(&rv, 0, sizeof rv);
  size_t n = build_specs(specs, &rv, &p, &sp);
  for (size_t i = 0; i < n; i++) {
    spec_path(&specs[i], path, sizeof path);
    if (strcmp(path, field) != 0) continue;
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
