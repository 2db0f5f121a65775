/*
 * psu_desc.c - a bench power supply's description file (its Modbus
 * interface), the register codec and the names.  See hug/bench_psu_desc.h
 * and fixtures/instruments/README.md; the client is bench/io/src/psu.c.
 *
 * Loading: libcyaml reads the file against the schema below (unknown keys,
 * missing fields, wrong types; its error log names the field and gives a
 * line and column); then every function's register is checked and the
 * registers of each table are checked for overlaps.  Positions of keys
 * and values for the messages come from a libyaml scan of the same bytes
 * (hug/bench_yaml.h, shared with the vehicle and scenario loaders).  The
 * format has no lists, so a position is found by its dotted path alone.
 */
#include "hug/bench_psu_desc.h"

#include <cyaml/cyaml.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hug/bench_yaml.h"

#define PATH_LEN 96 /* longest dotted path in a message */

/* ======================================================================
 * Names
 * ====================================================================== */
static const char *const k_func_names[MBIO_PSU_NFUNC] = {"output",           "voltage_setpoint",
                                                         "current_limit",    "measured_voltage",
                                                         "measured_current", "measured_power"};
static const char *const k_func_units[MBIO_PSU_NFUNC] = {"", "V", "A", "V", "A", "W"};
/* The register kinds in bench_psu_desc_kind_t order: their names and the schema's enum. */
static const cyaml_strval_t k_kinds[] = {[MBIO_PSU_HOLDING] = {"holding", MBIO_PSU_HOLDING},
                                         [MBIO_PSU_INPUT] = {"input", MBIO_PSU_INPUT},
                                         [MBIO_PSU_COIL] = {"coil", MBIO_PSU_COIL}};

const char *bench_psu_desc_func_name(bench_psu_desc_func_t f) {
  return (unsigned)f < MBIO_PSU_NFUNC ? k_func_names[f] : "?";
}

const char *bench_psu_desc_func_unit(bench_psu_desc_func_t f) {
  return (unsigned)f < MBIO_PSU_NFUNC ? k_func_units[f] : "?";
}

const char *bench_psu_desc_kind_name(bench_psu_desc_kind_t k) {
  return (unsigned)k <= MBIO_PSU_COIL ? k_kinds[k].str : "?";
}

const char *bench_psu_desc_op_name(int op) {
  switch (op) {
  case MBIO_PSU_OP_OUTPUT:
    return "output";
  case MBIO_PSU_OP_VOLTAGE:
    return "voltage";
  case MBIO_PSU_OP_CURRENT_LIMIT:
    return "current_limit";
  case MBIO_PSU_OP_READ:
    return "read";
  default:
    return "?";
  }
}

const char *bench_psu_desc_strerror(int code) {
  switch (code) {
  case MBIO_PSU_OK:
    return "success";
  case MBIO_PSU_EINVAL:
    return "invalid argument";
  case MBIO_PSU_EIO:
    return "cannot read the supply's description file";
  case MBIO_PSU_EPARSE:
    return "the supply's description file is not valid YAML";
  case MBIO_PSU_ESCHEMA:
    return "the supply's description file does not follow the format";
  case MBIO_PSU_ENOMEM:
    return "out of memory";
  case MBIO_PSU_ECONNECT:
    return "cannot connect to the supply";
  case MBIO_PSU_ETIMEDOUT:
    return "no response from the supply within the timeout";
  case MBIO_PSU_EEXCEPTION:
    return "the supply answered with a Modbus exception";
  case MBIO_PSU_EPROTO:
    return "the supply's response does not fit the request";
  case MBIO_PSU_ELINK:
    return "the connection to the supply broke";
  case MBIO_PSU_ERANGE:
    return "value beyond the supply's rating or register range";
  case MBIO_PSU_ENOTSUP:
    return "the supply has no register for that function";
  default:
    return "unknown supply error";
  }
}

/* ======================================================================
 * Register encoding
 * ====================================================================== */
unsigned bench_psu_desc_reg_words(const bench_psu_desc_reg_t *r) {
  return r != NULL && r->kind != MBIO_PSU_COIL &&
                 (r->type == MBIO_PSU_U32 || r->type == MBIO_PSU_S32 || r->type == MBIO_PSU_F32)
             ? 2u
             : 1u;
}

/* The raw range of an integer type. */
static void int_range(bench_psu_desc_type_t t, double *lo, double *hi) {
  switch (t) {
  case MBIO_PSU_S16:
    *lo = -32768.0;
    *hi = 32767.0;
    break;
  case MBIO_PSU_U32:
    *lo = 0.0;
    *hi = 4294967295.0;
    break;
  case MBIO_PSU_S32:
    *lo = -2147483648.0;
    *hi = 2147483647.0;
    break;
  default:
    *lo = 0.0;
    *hi = 65535.0;
    break;
  }
}

int bench_psu_desc_decode(const bench_psu_desc_reg_t *r, const uint16_t *w, double *value) {
  uint32_t u;
  double raw;
  if (r == NULL || w == NULL || value == NULL || r->kind == MBIO_PSU_COIL) return MBIO_PSU_EINVAL;
  u = bench_psu_desc_reg_words(r) == 2u
          ? (r->low_word_first ? ((uint32_t)w[1] << 16) | w[0] : ((uint32_t)w[0] << 16) | w[1])
          : w[0];
  switch (r->type) {
  case MBIO_PSU_S16:
    raw = u >= 0x8000u ? (double)u - 65536.0 : (double)u;
    break;
  case MBIO_PSU_S32:
    raw = u >= 0x80000000u ? (double)u - 4294967296.0 : (double)u;
    break;
  case MBIO_PSU_F32: {
    float f;
    memcpy(&f, &u, sizeof f);
    if (!isfinite(f)) return MBIO_PSU_EPROTO;
    raw = (double)f;
    break;
  }
  default:
    raw = (double)u;
    break;
  }
  *value = raw * r->scale + r->offset;
  return MBIO_PSU_OK;
}

int bench_psu_desc_encode(const bench_psu_desc_reg_t *r, double value, int saturate, uint16_t *w) {
  double raw, lo, hi;
  uint32_t u;
  if (r == NULL || w == NULL || r->kind == MBIO_PSU_COIL || !isfinite(value) || r->scale == 0.0)
    return MBIO_PSU_EINVAL;
  raw = (value - r->offset) / r->scale;
  if (r->type == MBIO_PSU_F32) {
    float f;
    if (!(fabs(raw) <= (double)FLT_MAX)) {
      if (!saturate) return MBIO_PSU_ERANGE;
      raw = raw > 0 ? (double)FLT_MAX : -(double)FLT_MAX;
    }
    f = (float)raw;
    memcpy(&u, &f, sizeof u);
  } else {
    raw = round(raw);
    int_range(r->type, &lo, &hi);
    if (raw < lo || raw > hi) {
      if (!saturate) return MBIO_PSU_ERANGE;
      raw = raw < lo ? lo : hi;
    }
    /* two's complement of a negative raw value, in 16 or 32 bits */
    if (raw < 0) raw += r->type == MBIO_PSU_S16 ? 65536.0 : 4294967296.0;
    u = (uint32_t)raw;
  }
  if (bench_psu_desc_reg_words(r) == 2u) {
    uint16_t hw = (uint16_t)(u >> 16), lw = (uint16_t)(u & 0xFFFFu);
    w[0] = r->low_word_first ? lw : hw;
    w[1] = r->low_word_first ? hw : lw;
  } else {
    w[0] = (uint16_t)u;
  }
  return MBIO_PSU_OK;
}

/* ======================================================================
 * Schema
 * ====================================================================== */
typedef struct {
  char *host;
  unsigned port;
} raw_tcp_t;

typedef struct {
  char *device;
  unsigned baud;
  int parity;
  unsigned data_bits, stop_bits;
} raw_rtu_t;

typedef struct {
  raw_tcp_t *tcp;
  raw_rtu_t *rtu;
} raw_transport_t;

typedef struct {
  double *voltage, *current;
} raw_rating_t;

typedef struct {
  int kind;
  unsigned address;
  int *type, *word_order;
  double *scale, *offset;
  char *unit;
} raw_reg_t;

typedef struct {
  raw_reg_t *f[MBIO_PSU_NFUNC];
} raw_funcs_t;

typedef struct {
  unsigned format;
  char *name;
  raw_transport_t *transport;
  unsigned slave_id;
  double *response_timeout;
  raw_rating_t *rating;
  raw_funcs_t *functions;
} raw_top_t;

#define REQ CYAML_FLAG_DEFAULT
#define OPT CYAML_FLAG_OPTIONAL
#define ENUM(key, flags, st, m, tab)                                                               \
  CYAML_FIELD_ENUM(key, (flags) | CYAML_FLAG_STRICT, st, m, tab, CYAML_ARRAY_LEN(tab))
#define ENUM_PTR(key, flags, st, m, tab)                                                           \
  CYAML_FIELD_ENUM_PTR(key, (flags) | CYAML_FLAG_STRICT, st, m, tab, CYAML_ARRAY_LEN(tab))

static const cyaml_strval_t k_parities[] = {{"none", 'N'}, {"even", 'E'}, {"odd", 'O'}};
static const cyaml_strval_t k_types[] = {{"u16", MBIO_PSU_U16},
                                         {"s16", MBIO_PSU_S16},
                                         {"u32", MBIO_PSU_U32},
                                         {"s32", MBIO_PSU_S32},
                                         {"f32", MBIO_PSU_F32}};
static const cyaml_strval_t k_orders[] = {{"high_first", 0}, {"low_first", 1}};

static const cyaml_schema_field_t k_tcp[] = {
    CYAML_FIELD_STRING_PTR("host", REQ, raw_tcp_t, host, 1, MBIO_PSU_HOST_MAX - 1),
    CYAML_FIELD_UINT("port", REQ, raw_tcp_t, port), CYAML_FIELD_END};
static const cyaml_schema_field_t k_rtu[] = {
    CYAML_FIELD_STRING_PTR("device", REQ, raw_rtu_t, device, 1, MBIO_PSU_DEVICE_MAX - 1),
    CYAML_FIELD_UINT("baud", REQ, raw_rtu_t, baud),
    ENUM("parity", REQ, raw_rtu_t, parity, k_parities),
    CYAML_FIELD_UINT("data_bits", REQ, raw_rtu_t, data_bits),
    CYAML_FIELD_UINT("stop_bits", REQ, raw_rtu_t, stop_bits),
    CYAML_FIELD_END};
static const cyaml_schema_field_t k_transport[] = {
    CYAML_FIELD_MAPPING_PTR("tcp", OPT, raw_transport_t, tcp, k_tcp),
    CYAML_FIELD_MAPPING_PTR("rtu", OPT, raw_transport_t, rtu, k_rtu), CYAML_FIELD_END};
static const cyaml_schema_field_t k_rating[] = {
    CYAML_FIELD_FLOAT_PTR("voltage", OPT, raw_rating_t, voltage),
    CYAML_FIELD_FLOAT_PTR("current", OPT, raw_rating_t, current), CYAML_FIELD_END};
static const cyaml_schema_field_t k_reg[] = {
    ENUM("kind", REQ, raw_reg_t, kind, k_kinds),
    CYAML_FIELD_UINT("address", REQ, raw_reg_t, address),
    ENUM_PTR("type", OPT, raw_reg_t, type, k_types),
    ENUM_PTR("word_order", OPT, raw_reg_t, word_order, k_orders),
    CYAML_FIELD_FLOAT_PTR("scale", OPT, raw_reg_t, scale),
    CYAML_FIELD_FLOAT_PTR("offset", OPT, raw_reg_t, offset),
    CYAML_FIELD_STRING_PTR("unit", OPT, raw_reg_t, unit, 1, 8),
    CYAML_FIELD_END};
#define FUNC(key, flags, i) CYAML_FIELD_MAPPING_PTR(key, flags, raw_funcs_t, f[i], k_reg)
static const cyaml_schema_field_t k_funcs[] = {FUNC("output", REQ, MBIO_PSU_OUTPUT),
                                               FUNC("voltage_setpoint", REQ, MBIO_PSU_VOLTAGE_SET),
                                               FUNC("current_limit", REQ, MBIO_PSU_CURRENT_LIMIT),
                                               FUNC("measured_voltage", REQ, MBIO_PSU_VOLTAGE),
                                               FUNC("measured_current", REQ, MBIO_PSU_CURRENT),
                                               FUNC("measured_power", OPT, MBIO_PSU_POWER),
                                               CYAML_FIELD_END};
static const cyaml_schema_field_t k_top[] = {
    CYAML_FIELD_UINT("format", REQ, raw_top_t, format),
    CYAML_FIELD_STRING_PTR("name", REQ, raw_top_t, name, 1, MBIO_PSU_NAME_MAX - 1),
    CYAML_FIELD_MAPPING_PTR("transport", REQ, raw_top_t, transport, k_transport),
    CYAML_FIELD_UINT("slave_id", REQ, raw_top_t, slave_id),
    CYAML_FIELD_FLOAT_PTR("response_timeout", OPT, raw_top_t, response_timeout),
    CYAML_FIELD_MAPPING_PTR("rating", OPT, raw_top_t, rating, k_rating),
    CYAML_FIELD_MAPPING_PTR("functions", REQ, raw_top_t, functions, k_funcs),
    CYAML_FIELD_END};
static const cyaml_schema_value_t k_schema = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_POINTER, raw_top_t, k_top)};

/* ======================================================================
 * The file kind, libcyaml's failures
 * ====================================================================== */
_Static_assert(MBIO_PSU_MAX_FILE == 64u * 1024u, "the message says 64 KiB");

/* Positions come from pass 1 in its BYAML_POSITIONS_ONLY form: by the
 * dotted path alone (the format has no lists), at most 8 levels of keys of
 * up to 39 bytes; a key given twice is found at its second place. */
static const bench_yaml_cfg_t k_yaml = {
    .api = "bench_psu_desc_load",
    .flags = BYAML_POSITIONS_ONLY | BYAML_READ_REGULAR,
    .file_max = MBIO_PSU_MAX_FILE,
    .path_max = BYAML_PATH_MAX,
    .depth_max = 8,
    .key_max = 39,
    .msg_max = 256,
    .code = {MBIO_PSU_EINVAL, MBIO_PSU_EIO, MBIO_PSU_EPARSE, MBIO_PSU_ESCHEMA, MBIO_PSU_ENOMEM},
    .no_data = "empty: a supply description is a mapping (format: 1, name: ..., ...)",
    .too_large = "larger than 64 KiB: not a supply description",
};

/* A value's error: a bad number or enum, a wrong kind of node, ... */
static int value_failure(const bench_yaml_doc_t *ld, cyaml_err_t e, const bench_yaml_cyerr_t *ce) {
  const char *w = ce->what, *path = ce->path;
  const cyaml_schema_value_t *f = path[0] != '\0' ? bench_yaml_schema_at(&k_schema, path) : NULL;
  char list[256];
  if (bench_yaml_after(w, "Invalid ENUM value: ") != NULL && f != NULL) {
    bench_yaml_list_enum(f, " or ", list, sizeof list);
    return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, path, BYAML_VALUE,
                              "'%s' is not accepted; use %s", w + strlen("Invalid ENUM value: "),
                              list);
  }
  if (bench_yaml_after(w, "Invalid ") != NULL && strstr(w, " value: ") != NULL && f != NULL) {
    /* "Invalid FLOAT value: x", "Invalid uint64_t value: 'x' (Invalid value)" */
    const char *v = strstr(w, " value: ") + 8;
    if (*v == '\'' || *v == '"') v++;
    return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, path, BYAML_VALUE, "must be %s, got '%.*s'",
                              f->type == CYAML_UINT ? "a whole number >= 0" : "a number",
                              (int)strcspn(v, "'\""), v);
  }
  if (bench_yaml_after(w, "Expecting ") != NULL && path[0] == '\0')
    return bench_yaml_fail(ld, MBIO_PSU_ESCHEMA, 1, 1, NULL, "%s",
                           "a supply description is a mapping (format: 1, name: ..., ...)");
  if (bench_yaml_after(w, "Expecting ") != NULL)
    return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, path, BYAML_VALUE, "must be %s",
                              f != NULL && f->type == CYAML_MAPPING ? "a mapping (key: value)"
                                                                    : "a single value");
  if (bench_yaml_after(w, "STRING length") != NULL)
    return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, path, BYAML_VALUE, "%s",
                              bench_yaml_after(w, "STRING length < ") != NULL ? "must not be empty"
                                                                              : "is too long");
  if (bench_yaml_after(w, "Mapping field already seen: ") != NULL)
    return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, path, BYAML_KEY, "key given twice");
  return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, path, BYAML_VALUE, "%s (%s)",
                            w[0] != '\0' ? w : "rejected", cyaml_strerror(e));
}

static int cyaml_failure(bench_yaml_doc_t *ld, cyaml_err_t e) {
  char what[256];
  bench_yaml_cyerr_t ce;
  const bench_yaml_syntax_t *syn;
  const char *w;
  int rc;
  /* libcyaml's message as this loader keeps it: 255 bytes of one line */
  bench_yaml_copy(what, sizeof what, ld->log.line);
  what[strcspn(what, "\r\n")] = '\0';
  w = bench_yaml_after(what, "Load: ");
  rc = bench_yaml_cyaml_error(ld, e, w != NULL ? w : what, &ce);
  if (rc != MBIO_PSU_OK) return rc;
  if (e == CYAML_ERR_LIBYAML_PARSER) { /* libcyaml does not say where: pass 1 met it */
    syn = bench_yaml_syntax(ld);
    if (syn == NULL) return bench_yaml_fail(ld, MBIO_PSU_EPARSE, 0, 0, NULL, "YAML syntax error");
    return bench_yaml_fail(ld, MBIO_PSU_EPARSE, syn->line, syn->col, NULL, "YAML syntax error: %s",
                           syn->problem != NULL ? syn->problem : "not valid YAML");
  }
  if (ce.kind != BYAML_CY_OTHER)
    return bench_yaml_schema_fail(ld, MBIO_PSU_ESCHEMA, &k_schema, &ce);
  return value_failure(ld, e, &ce);
}

/* ======================================================================
 * Raw form -> description
 * ====================================================================== */
static int is_baud(unsigned b) {
  static const unsigned k[] = {1200,  2400,   4800,   9600,   19200, 38400,
                               57600, 115200, 230400, 460800, 921600};
  for (size_t i = 0; i < sizeof k / sizeof k[0]; i++)
    if (k[i] == b) return 1;
  return 0;
}

static int convert_transport(const bench_yaml_doc_t *ld, const raw_top_t *t, bench_psu_desc_t *d) {
  const raw_transport_t *tr = t->transport;
  if ((tr->tcp == NULL) == (tr->rtu == NULL))
    return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, "transport", BYAML_KEY,
                              "give exactly one of 'tcp' or 'rtu'%s",
                              tr->tcp != NULL ? ", not both" : "");
  if (tr->tcp != NULL) {
    d->transport = MBIO_PSU_TCP;
    snprintf(d->host, sizeof d->host, "%s", tr->tcp->host);
    if (tr->tcp->port < 1 || tr->tcp->port > 65535)
      return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, "transport.tcp.port", BYAML_VALUE,
                                "%u is not a TCP port (1 to 65535)", tr->tcp->port);
    d->port = tr->tcp->port;
    if (t->slave_id > 255)
      return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, "slave_id", BYAML_VALUE,
                                "%u is not a Modbus TCP unit identifier (0 to 255)", t->slave_id);
  } else {
    const raw_rtu_t *r = tr->rtu;
    d->transport = MBIO_PSU_RTU;
    snprintf(d->device, sizeof d->device, "%s", r->device);
    if (!is_baud(r->baud))
      return bench_yaml_fail_at(
          ld, MBIO_PSU_ESCHEMA, "transport.rtu.baud", BYAML_VALUE,
          "%u is not a serial rate this bench drives (1200, 2400, 4800, 9600, 19200, "
          "38400, 57600, 115200, 230400, 460800, 921600)",
          r->baud);
    if (r->data_bits != 7 && r->data_bits != 8)
      return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, "transport.rtu.data_bits", BYAML_VALUE,
                                "must be 7 or 8, got %u", r->data_bits);
    if (r->stop_bits != 1 && r->stop_bits != 2)
      return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, "transport.rtu.stop_bits", BYAML_VALUE,
                                "must be 1 or 2, got %u", r->stop_bits);
    d->baud = r->baud;
    d->parity = (char)r->parity;
    d->data_bits = r->data_bits;
    d->stop_bits = r->stop_bits;
    if (t->slave_id < 1 || t->slave_id > 247)
      return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, "slave_id", BYAML_VALUE,
                                "%u is not a Modbus RTU slave address (1 to 247)", t->slave_id);
  }
  d->slave_id = (int)t->slave_id;
  return MBIO_PSU_OK;
}

static int convert_reg(const bench_yaml_doc_t *ld, bench_psu_desc_func_t fn, const raw_reg_t *r,
                       bench_psu_desc_reg_t *out) {
  char p[PATH_LEN];
  const char *name = k_func_names[fn];
  int is_output = fn == MBIO_PSU_OUTPUT,
      is_set = fn == MBIO_PSU_VOLTAGE_SET || fn == MBIO_PSU_CURRENT_LIMIT;
#define AT(sub) (snprintf(p, sizeof p, "functions.%s%s", name, sub), p)
  memset(out, 0, sizeof *out);
  out->present = 1;
  out->kind = (bench_psu_desc_kind_t)r->kind;
  out->scale = r->scale != NULL ? *r->scale : 1.0;
  out->offset = r->offset != NULL ? *r->offset : 0.0;
  if (is_output && out->kind == MBIO_PSU_INPUT)
    return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, AT(".kind"), BYAML_VALUE,
                              "the output is switched: a coil, or a holding register");
  if (is_set && out->kind != MBIO_PSU_HOLDING)
    return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, AT(".kind"), BYAML_VALUE,
                              "a setpoint is a holding register, not %s",
                              out->kind == MBIO_PSU_COIL ? "a coil" : "an input register");
  if (!is_output && !is_set && out->kind == MBIO_PSU_COIL)
    return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, AT(".kind"), BYAML_VALUE,
                              "a measurement is an input or holding register, not a coil");
  if (r->address > 65535)
    return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, AT(".address"), BYAML_VALUE,
                              "%u is beyond the last Modbus address (65535)", r->address);
  out->address = (uint16_t)r->address;
  if (out->kind == MBIO_PSU_COIL) {
    const char *extra = r->type != NULL         ? "type"
                        : r->word_order != NULL ? "word_order"
                        : r->scale != NULL      ? "scale"
                        : r->offset != NULL     ? "offset"
                        : r->unit != NULL       ? "unit"
                                                : NULL;
    if (extra != NULL)
      return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, AT(""), BYAML_KEY,
                                "a coil is one bit: '%s' does not apply", extra);
    return MBIO_PSU_OK;
  }
  if (r->type == NULL)
    return bench_yaml_fail_at(
        ld, MBIO_PSU_ESCHEMA, AT(""), BYAML_KEY,
        "'type' is missing (required for a register: u16, s16, u32, s32 or f32)");
  out->type = (bench_psu_desc_type_t)*r->type;
  if (is_output) {
    if (out->type != MBIO_PSU_U16)
      return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, AT(".type"), BYAML_VALUE,
                                "an output register is u16 (0 off, 1 on)");
    if (r->scale != NULL || r->offset != NULL || r->unit != NULL || r->word_order != NULL)
      return bench_yaml_fail_at(
          ld, MBIO_PSU_ESCHEMA, AT(""), BYAML_KEY,
          "an output register is 0 or 1: no scale, offset, unit or word_order");
    return MBIO_PSU_OK;
  }
  if (bench_psu_desc_reg_words(out) == 2u) {
    if (r->word_order == NULL)
      return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, AT(""), BYAML_KEY,
                                "'word_order' is missing (required for 32-bit types: high_first or "
                                "low_first)");
    out->low_word_first = *r->word_order;
  } else if (r->word_order != NULL) {
    return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, AT(".word_order"), BYAML_KEY,
                              "a 16-bit register has no word order");
  }
  if (!isfinite(out->scale) || out->scale == 0.0)
    return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, AT(".scale"), BYAML_VALUE,
                              "must be a finite number other than 0");
  if (!isfinite(out->offset))
    return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, AT(".offset"), BYAML_VALUE,
                              "must be a finite number");
  if (r->unit == NULL)
    return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, AT(""), BYAML_KEY,
                              "'unit' is missing (the unit of raw * scale + offset: %s)",
                              k_func_units[fn]);
  if (strcmp(r->unit, k_func_units[fn]) != 0)
    return bench_yaml_fail_at(
        ld, MBIO_PSU_ESCHEMA, AT(".unit"), BYAML_VALUE,
        "'%s' is not accepted: raw * scale + offset is in %s (scale the raw counts "
        "to %s)",
        r->unit, k_func_units[fn], k_func_units[fn]);
  return MBIO_PSU_OK;
#undef AT
}

/* "holding 3" or "holding 3..4". */
static void span(const bench_psu_desc_reg_t *r, char *buf, size_t n) {
  if (bench_psu_desc_reg_words(r) == 2u)
    snprintf(buf, n, "%s %u..%u", bench_psu_desc_kind_name(r->kind), r->address, r->address + 1u);
  else
    snprintf(buf, n, "%s %u", bench_psu_desc_kind_name(r->kind), r->address);
}

/* Two functions in one table whose registers share an address. */
static int check_overlaps(const bench_yaml_doc_t *ld, const bench_psu_desc_t *d) {
  for (int i = 0; i < MBIO_PSU_NFUNC; i++) {
    const bench_psu_desc_reg_t *a = &d->reg[i];
    unsigned a0 = a->address, a1 = a0 + bench_psu_desc_reg_words(a) - 1u;
    char p[PATH_LEN], sa[32], sb[32];
    if (!a->present) continue;
    snprintf(p, sizeof p, "functions.%s.address", k_func_names[i]);
    if (a1 > 65535u)
      return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, p, BYAML_VALUE,
                                "a 32-bit register at %u runs past the last Modbus address (65535)",
                                a0);
    for (int j = 0; j < i; j++) {
      const bench_psu_desc_reg_t *b = &d->reg[j];
      unsigned b0 = b->address, b1 = b0 + bench_psu_desc_reg_words(b) - 1u;
      if (!b->present || b->kind != a->kind || a0 > b1 || b0 > a1) continue;
      span(a, sa, sizeof sa);
      span(b, sb, sizeof sb);
      return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, p, BYAML_VALUE,
                                "%s overlaps '%s' (%s): each function needs registers of its own",
                                sa, k_func_names[j], sb);
    }
  }
  return MBIO_PSU_OK;
}

static int convert(const bench_yaml_doc_t *ld, const raw_top_t *t, bench_psu_desc_t *d) {
  int rc;
  memset(d, 0, sizeof *d);
  if (t->format != 1)
    return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, "format", BYAML_VALUE,
                              "format %u is not known; this is format 1", t->format);
  snprintf(d->name, sizeof d->name, "%s", t->name);
  rc = convert_transport(ld, t, d);
  if (rc != MBIO_PSU_OK) return rc;
  d->response_timeout = MBIO_PSU_TIMEOUT_DEFAULT;
  if (t->response_timeout != NULL) {
    d->response_timeout = *t->response_timeout;
    if (!(d->response_timeout >= 0.001 && d->response_timeout <= 60.0))
      return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, "response_timeout", BYAML_VALUE,
                                "%g s is not a response timeout (0.001 to 60 s)",
                                d->response_timeout);
  }
  if (t->rating != NULL) {
    const double *v[2] = {t->rating->voltage, t->rating->current};
    double *out[2] = {&d->voltage_max, &d->current_max};
    static const char *const path[2] = {"rating.voltage", "rating.current"};
    for (int i = 0; i < 2; i++) {
      if (v[i] == NULL) continue;
      if (!(isfinite(*v[i]) && *v[i] > 0))
        return bench_yaml_fail_at(ld, MBIO_PSU_ESCHEMA, path[i], BYAML_VALUE,
                                  "a rating is a number > 0, got %g", *v[i]);
      *out[i] = *v[i];
    }
  }
  for (int i = 0; i < MBIO_PSU_NFUNC; i++) {
    if (t->functions->f[i] == NULL) continue;
    rc = convert_reg(ld, (bench_psu_desc_func_t)i, t->functions->f[i], &d->reg[i]);
    if (rc != MBIO_PSU_OK) return rc;
  }
  return check_overlaps(ld, d);
}

int bench_psu_desc_load(const char *path, bench_psu_desc_t *desc, char *err, size_t errlen) {
  bench_yaml_doc_t ld;
  void *raw = NULL;
  bench_psu_desc_t d;
  int rc = bench_yaml_init(&ld, &k_yaml, path, desc == NULL ? "desc" : NULL, err, errlen);

  if (rc == MBIO_PSU_OK) rc = bench_yaml_load(&ld, &k_schema, &raw, cyaml_failure);
  if (rc == MBIO_PSU_OK) rc = convert(&ld, raw, &d);
  if (rc == MBIO_PSU_OK) *desc = d;
  bench_yaml_done(&ld, &k_schema, raw);
  return rc;
}
