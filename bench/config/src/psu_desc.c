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
 * (locate()).  The format has no lists, so a position is found by its
 * dotted path alone.
 */
#include "hug/bench_psu_desc.h"

#include <cyaml/cyaml.h>
#include <errno.h>
#include <fcntl.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml.h>

#if defined(__GNUC__)
#define PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define PRINTF_LIKE(f, a)
#endif

#define PATH_LEN 96 /* longest dotted path in a message */
#define LOC_DEPTH 8 /* deepest nesting locate() follows */

/* ======================================================================
 * Names
 * ====================================================================== */
static const char *const k_func_names[MBIO_PSU_NFUNC] = {"output",           "voltage_setpoint",
                                                         "current_limit",    "measured_voltage",
                                                         "measured_current", "measured_power"};
static const char *const k_func_units[MBIO_PSU_NFUNC] = {"", "V", "A", "V", "A", "W"};
static const char *const k_kind_names[] = {"holding", "input", "coil"};

const char *mbio_psu_func_name(mbio_psu_func_t f) {
  return (unsigned)f < MBIO_PSU_NFUNC ? k_func_names[f] : "?";
}

const char *mbio_psu_func_unit(mbio_psu_func_t f) {
  return (unsigned)f < MBIO_PSU_NFUNC ? k_func_units[f] : "?";
}

const char *mbio_psu_kind_name(mbio_psu_kind_t k) {
  return (unsigned)k <= MBIO_PSU_COIL ? k_kind_names[k] : "?";
}

const char *mbio_psu_op_name(int op) {
  switch (op) {
  case MBIO_PSU_OP_OUTPUT: return "output";
  case MBIO_PSU_OP_VOLTAGE: return "voltage";
  case MBIO_PSU_OP_CURRENT_LIMIT: return "current_limit";
  case MBIO_PSU_OP_READ: return "read";
  default: return "?";
  }
}

const char *mbio_psu_strerror(int code) {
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
unsigned mbio_psu_reg_words(const mbio_psu_reg_t *r) {
  return r != NULL && r->kind != MBIO_PSU_COIL &&
                 (r->type == MBIO_PSU_U32 || r->type == MBIO_PSU_S32 || r->type == MBIO_PSU_F32)
             ? 2u
             : 1u;
}

/* The raw range of an integer type. */
static void int_range(mbio_psu_type_t t, double *lo, double *hi) {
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

int mbio_psu_decode(const mbio_psu_reg_t *r, const uint16_t *w, double *value) {
  uint32_t u;
  double raw;
  if (r == NULL || w == NULL || value == NULL || r->kind == MBIO_PSU_COIL) return MBIO_PSU_EINVAL;
  u = mbio_psu_reg_words(r) == 2u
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

int mbio_psu_encode(const mbio_psu_reg_t *r, double value, int saturate, uint16_t *w) {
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
  if (mbio_psu_reg_words(r) == 2u) {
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
static const cyaml_strval_t k_kinds[] = {
    {"holding", MBIO_PSU_HOLDING}, {"input", MBIO_PSU_INPUT}, {"coil", MBIO_PSU_COIL}};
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
 * Messages and positions
 * ====================================================================== */
/* The file being loaded, and where its error message goes. */
typedef struct {
  const char *file;
  const unsigned char *buf; /* its bytes */
  size_t len;
  char *err;
  size_t errlen;
} loader_t;

/* err = "FILE:LINE:COL: field 'F': MSG" on one line (no position when
 * line is 0, no field when field is NULL).  Returns code. */
static int put_error(const loader_t *ld, int code, unsigned line, unsigned col, const char *field,
                     const char *msg) {
  char pos[32] = "";
  if (ld->err == NULL || ld->errlen == 0) return code;
  if (line > 0) snprintf(pos, sizeof pos, ":%u:%u", line, col);
  snprintf(ld->err, ld->errlen, "%s%s: %s%s%s%s", ld->file, pos, field != NULL ? "field '" : "",
           field != NULL ? field : "", field != NULL ? "': " : "", msg);
  for (char *p = strpbrk(ld->err, "\n\r\t"); p != NULL; p = strpbrk(p, "\n\r\t"))
    *p = ' ';
  return code;
}

/* An error about the whole file (it cannot be read, is empty, ...). */
static int fail(const loader_t *ld, int code, const char *fmt, ...) PRINTF_LIKE(3, 4);
static int fail(const loader_t *ld, int code, const char *fmt, ...) {
  char msg[256];
  va_list ap;
  va_start(ap, fmt);
  (void)vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return put_error(ld, code, 0, 0, NULL, msg);
}

typedef struct {
  int is_map, want_key;
  char key[40];
} lframe_t;

/* Whether the keys of st[0..depth) spell a prefix of path that ends at a
 * component boundary; its length then, else 0. */
static size_t prefix_of(const lframe_t *st, size_t depth, const char *path) {
  size_t at = 0;
  for (size_t i = 0; i < depth; i++) {
    size_t k = strlen(st[i].key);
    if (!st[i].is_map) return 0;
    if (i > 0) {
      if (path[at] != '.') return 0;
      at++;
    }
    if (strncmp(path + at, st[i].key, k) != 0) return 0;
    at += k;
  }
  return path[at] == '\0' || path[at] == '.' ? at : 0;
}

/* Position (1-based) of the key at the dotted path, or of its value when
 * `value` is set; of the nearest enclosing key that exists when it does
 * not; 1:1 when nothing matches. */
static void locate(const loader_t *ld, const char *path, int value, unsigned *line, unsigned *col) {
  yaml_parser_t p;
  yaml_event_t ev;
  lframe_t st[LOC_DEPTH];
  size_t depth = 0, best = 0, want = strlen(path);
  int done = 0, take = 0;
  *line = 1;
  *col = 1;
  if (!yaml_parser_initialize(&p)) return;
  yaml_parser_set_input_string(&p, ld->buf, ld->len);
  while (!done && yaml_parser_parse(&p, &ev)) {
    lframe_t *top = depth > 0 ? &st[depth - 1] : NULL;
    int is_key = top != NULL && top->is_map && top->want_key;
    if (ev.type == YAML_STREAM_END_EVENT) {
      done = 1;
    } else if (is_key && ev.type == YAML_SCALAR_EVENT) {
      size_t m;
      snprintf(top->key, sizeof top->key, "%s", (const char *)ev.data.scalar.value);
      top->want_key = 0;
      m = prefix_of(st, depth, path);
      if (m > 0 && m >= best) { /* the last of equals: a key given twice is its second */
        best = m;
        *line = (unsigned)ev.start_mark.line + 1u;
        *col = (unsigned)ev.start_mark.column + 1u;
        take = value && m == want;
      }
    } else if (ev.type == YAML_SCALAR_EVENT || ev.type == YAML_ALIAS_EVENT ||
               ev.type == YAML_MAPPING_START_EVENT || ev.type == YAML_SEQUENCE_START_EVENT) {
      if (take) {
        *line = (unsigned)ev.start_mark.line + 1u;
        *col = (unsigned)ev.start_mark.column + 1u;
        take = 0;
      }
      if (ev.type == YAML_MAPPING_START_EVENT || ev.type == YAML_SEQUENCE_START_EVENT) {
        if (depth == LOC_DEPTH) {
          done = 1;
        } else {
          st[depth].is_map = ev.type == YAML_MAPPING_START_EVENT;
          st[depth].want_key = 1;
          st[depth].key[0] = '\0';
          depth++;
        }
      } else if (top != NULL && top->is_map) {
        top->want_key = 1;
      }
    } else if (ev.type == YAML_MAPPING_END_EVENT || ev.type == YAML_SEQUENCE_END_EVENT) {
      if (depth > 0) depth--;
      if (depth > 0 && st[depth - 1].is_map) st[depth - 1].want_key = 1;
    }
    yaml_event_delete(&ev);
  }
  yaml_parser_delete(&p);
}

/* An error at the key (value = 0) or the value (value = 1) of a field. */
static int fail_at(const loader_t *ld, int code, const char *path, int value, const char *fmt, ...)
    PRINTF_LIKE(5, 6);
static int fail_at(const loader_t *ld, int code, const char *path, int value, const char *fmt,
                   ...) {
  char msg[256];
  unsigned line, col;
  va_list ap;
  va_start(ap, fmt);
  (void)vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  locate(ld, path, value, &line, &col);
  return put_error(ld, code, line, col, path[0] != '\0' ? path : NULL, msg);
}

/* ======================================================================
 * libcyaml's error log -> one message
 * ====================================================================== */
typedef struct {
  char what[256]; /* the first error line, without "Load: " */
  size_t n;
  char fields[LOC_DEPTH][40]; /* the backtrace's mapping fields, innermost first;
                                 "" for a mapping before its first field */
} cylog_t;

static void cy_log(cyaml_log_t level, void *ctx, const char *fmt, va_list args) {
  cylog_t *lg = ctx;
  char text[256], name[40];
  size_t k;
  if (level < CYAML_LOG_ERROR) return;
  (void)vsnprintf(text, sizeof text, fmt, args); /* libcyaml's own format */
  k = strcspn(text, "\r\n");
  text[k] = '\0';
  if (sscanf(text, "  in mapping field '%39[^']'", name) == 1 ||
      sscanf(text, "  in mapping field: %39s", name) == 1) {
    if (lg->n < LOC_DEPTH) snprintf(lg->fields[lg->n++], sizeof lg->fields[0], "%s", name);
  } else if (strncmp(text, "  in mapping", 12) == 0) {
    if (lg->n < LOC_DEPTH) lg->fields[lg->n++][0] = '\0'; /* a mapping before its first field */
  } else if (lg->what[0] == '\0' && strncmp(text, "  in ", 5) != 0 &&
             strcmp(text, "Load: Backtrace:") != 0) {
    snprintf(lg->what, sizeof lg->what, "%s", strncmp(text, "Load: ", 6) == 0 ? text + 6 : text);
  }
}

/* The dotted path of backtrace fields [skip, n), outermost first. */
static void log_path(const cylog_t *lg, size_t skip, char *out, size_t n) {
  size_t used = 0;
  out[0] = '\0';
  for (size_t i = lg->n; i-- > skip && used < n;) {
    int k;
    if (lg->fields[i][0] == '\0') continue;
    k = snprintf(out + used, n - used, "%s%s", used > 0 ? "." : "", lg->fields[i]);
    if (k > 0) used += (size_t)k;
  }
}

/* The schema fields of the mapping at a dotted path (NULL if none). */
static const cyaml_schema_field_t *fields_at(const char *path) {
  const cyaml_schema_field_t *f = k_top;
  const char *p = path;
  while (*p != '\0' && f != NULL) {
    size_t k = strcspn(p, ".");
    const cyaml_schema_field_t *hit = NULL;
    for (const cyaml_schema_field_t *g = f; g->key != NULL; g++)
      if (strlen(g->key) == k && strncmp(g->key, p, k) == 0) hit = g;
    if (hit == NULL) return NULL;
    f = hit->value.type == CYAML_MAPPING ? hit->value.mapping.fields : NULL;
    p += k;
    if (*p == '.') p++;
  }
  return f;
}

/* "a, b or c": the keys of a mapping (list_keys), the names of an enum (list_enum). */
static void list_keys(const cyaml_schema_field_t *f, char *buf, size_t n) {
  size_t used = 0, count = 0, i = 0;
  buf[0] = '\0';
  if (f == NULL) return;
  while (f[count].key != NULL)
    count++;
  for (; i < count && used < n; i++) {
    int k = snprintf(buf + used, n - used, "%s%s",
                     i == 0           ? ""
                     : i + 1 == count ? " or "
                                      : ", ",
                     f[i].key);
    if (k > 0) used += (size_t)k;
  }
}

static void list_enum(const cyaml_schema_value_t *v, char *buf, size_t n) {
  size_t used = 0;
  buf[0] = '\0';
  for (uint32_t i = 0; i < v->enumeration.count && used < n; i++) {
    int k = snprintf(buf + used, n - used, "%s%s",
                     i == 0                          ? ""
                     : i + 1 == v->enumeration.count ? " or "
                                                     : ", ",
                     v->enumeration.strings[i].str);
    if (k > 0) used += (size_t)k;
  }
}

/* The schema field at a dotted path (NULL if none). */
static const cyaml_schema_field_t *field_at(const char *path) {
  char parent[PATH_LEN];
  const char *dot = strrchr(path, '.');
  const cyaml_schema_field_t *f;
  size_t k = dot != NULL ? (size_t)(dot - path) : 0;
  if (k >= sizeof parent) return NULL;
  memcpy(parent, path, k);
  parent[k] = '\0';
  f = fields_at(parent);
  for (; f != NULL && f->key != NULL; f++)
    if (strcmp(f->key, dot != NULL ? dot + 1 : path) == 0) return f;
  return NULL;
}

static int starts(const char *s, const char *prefix) {
  return strncmp(s, prefix, strlen(prefix)) == 0;
}

static int cyaml_failure(const loader_t *ld, cyaml_err_t e, const cylog_t *lg) {
  char path[PATH_LEN], full[2 * PATH_LEN], list[256];
  const char *w = lg->what;
  const cyaml_schema_field_t *f;
  if (e == CYAML_ERR_OOM) return fail(ld, MBIO_PSU_ENOMEM, "out of memory");
  if (e == CYAML_ERR_LIBYAML_PARSER) {
    /* libcyaml does not say where: ask libyaml */
    yaml_parser_t p;
    yaml_event_t ev;
    int rc = fail(ld, MBIO_PSU_EPARSE, "YAML syntax error");
    if (!yaml_parser_initialize(&p)) return rc;
    yaml_parser_set_input_string(&p, ld->buf, ld->len);
    for (int more = 1; more;) {
      if (!yaml_parser_parse(&p, &ev)) {
        char msg[200];
        snprintf(msg, sizeof msg, "YAML syntax error: %s",
                 p.problem != NULL ? p.problem : "not valid YAML");
        rc = put_error(ld, MBIO_PSU_EPARSE, (unsigned)p.problem_mark.line + 1u,
                       (unsigned)p.problem_mark.column + 1u, NULL, msg);
        break;
      }
      more = ev.type != YAML_STREAM_END_EVENT;
      yaml_event_delete(&ev);
    }
    yaml_parser_delete(&p);
    return rc;
  }
  log_path(lg, 0, path, sizeof path);
  if (starts(w, "Unexpected key: ")) {
    const char *key = w + strlen("Unexpected key: ");
    snprintf(full, sizeof full, "%s%s%s", path, path[0] != '\0' ? "." : "", key);
    list_keys(fields_at(path), list, sizeof list);
    return fail_at(ld, MBIO_PSU_ESCHEMA, full, 0, "unknown key '%s'; %s%s%s takes %s", key,
                   path[0] != '\0' ? "'" : "the top level", path, path[0] != '\0' ? "'" : "", list);
  }
  if (starts(w, "Missing required mapping field: ")) {
    const char *key = w + strlen("Missing required mapping field: ");
    /* the innermost frame is the incomplete mapping: named by the last
     * field seen in it, or unnamed when it has none */
    if (lg->n > 0 && lg->fields[0][0] != '\0') log_path(lg, 1, path, sizeof path);
    snprintf(full, sizeof full, "%s%s%s", path, path[0] != '\0' ? "." : "", key);
    return fail_at(ld, MBIO_PSU_ESCHEMA, path, 0, "'%s' is missing (required field %s)", key, full);
  }
  f = field_at(path);
  if (starts(w, "Invalid ENUM value: ") && f != NULL) {
    list_enum(&f->value, list, sizeof list);
    return fail_at(ld, MBIO_PSU_ESCHEMA, path, 1, "'%s' is not accepted; use %s",
                   w + strlen("Invalid ENUM value: "), list);
  }
  if (starts(w, "Invalid ") && strstr(w, " value: ") != NULL && f != NULL) {
    /* "Invalid FLOAT value: x", "Invalid uint64_t value: 'x' (Invalid value)" */
    const char *v = strstr(w, " value: ") + 8;
    if (*v == '\'' || *v == '"') v++;
    return fail_at(ld, MBIO_PSU_ESCHEMA, path, 1, "must be %s, got '%.*s'",
                   f->value.type == CYAML_UINT ? "a whole number >= 0" : "a number",
                   (int)strcspn(v, "'\""), v);
  }
  if (starts(w, "Expecting ") && path[0] == '\0')
    return put_error(ld, MBIO_PSU_ESCHEMA, 1, 1, NULL,
                     "a supply description is a mapping (format: 1, name: ..., ...)");
  if (starts(w, "Expecting ")) {
    const char *want =
        f != NULL && f->value.type == CYAML_MAPPING ? "a mapping (key: value)" : "a single value";
    return fail_at(ld, MBIO_PSU_ESCHEMA, path, 1, "must be %s", want);
  }
  if (starts(w, "STRING length"))
    return fail_at(ld, MBIO_PSU_ESCHEMA, path, 1, "%s",
                   starts(w, "STRING length < ") ? "must not be empty" : "is too long");
  if (starts(w, "Mapping field already seen: "))
    return fail_at(ld, MBIO_PSU_ESCHEMA, path, 0, "key given twice");
  return fail_at(ld, MBIO_PSU_ESCHEMA, path, 1, "%s (%s)", w[0] != '\0' ? w : "rejected",
                 cyaml_strerror(e));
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

static int convert_transport(const loader_t *ld, const raw_top_t *t, mbio_psu_desc_t *d) {
  const raw_transport_t *tr = t->transport;
  if ((tr->tcp == NULL) == (tr->rtu == NULL))
    return fail_at(ld, MBIO_PSU_ESCHEMA, "transport", 0, "give exactly one of 'tcp' or 'rtu'%s",
                   tr->tcp != NULL ? ", not both" : "");
  if (tr->tcp != NULL) {
    d->transport = MBIO_PSU_TCP;
    snprintf(d->host, sizeof d->host, "%s", tr->tcp->host);
    if (tr->tcp->port < 1 || tr->tcp->port > 65535)
      return fail_at(ld, MBIO_PSU_ESCHEMA, "transport.tcp.port", 1,
                     "%u is not a TCP port (1 to 65535)", tr->tcp->port);
    d->port = tr->tcp->port;
    if (t->slave_id > 255)
      return fail_at(ld, MBIO_PSU_ESCHEMA, "slave_id", 1,
                     "%u is not a Modbus TCP unit identifier (0 to 255)", t->slave_id);
  } else {
    const raw_rtu_t *r = tr->rtu;
    d->transport = MBIO_PSU_RTU;
    snprintf(d->device, sizeof d->device, "%s", r->device);
    if (!is_baud(r->baud))
      return fail_at(ld, MBIO_PSU_ESCHEMA, "transport.rtu.baud", 1,
                     "%u is not a serial rate this bench drives (1200, 2400, 4800, 9600, 19200, "
                     "38400, 57600, 115200, 230400, 460800, 921600)",
                     r->baud);
    if (r->data_bits != 7 && r->data_bits != 8)
      return fail_at(ld, MBIO_PSU_ESCHEMA, "transport.rtu.data_bits", 1, "must be 7 or 8, got %u",
                     r->data_bits);
    if (r->stop_bits != 1 && r->stop_bits != 2)
      return fail_at(ld, MBIO_PSU_ESCHEMA, "transport.rtu.stop_bits", 1, "must be 1 or 2, got %u",
                     r->stop_bits);
    d->baud = r->baud;
    d->parity = (char)r->parity;
    d->data_bits = r->data_bits;
    d->stop_bits = r->stop_bits;
    if (t->slave_id < 1 || t->slave_id > 247)
      return fail_at(ld, MBIO_PSU_ESCHEMA, "slave_id", 1,
                     "%u is not a Modbus RTU slave address (1 to 247)", t->slave_id);
  }
  d->slave_id = (int)t->slave_id;
  return MBIO_PSU_OK;
}

static int convert_reg(const loader_t *ld, mbio_psu_func_t fn, const raw_reg_t *r,
                       mbio_psu_reg_t *out) {
  char p[PATH_LEN];
  const char *name = k_func_names[fn];
  int is_output = fn == MBIO_PSU_OUTPUT,
      is_set = fn == MBIO_PSU_VOLTAGE_SET || fn == MBIO_PSU_CURRENT_LIMIT;
#define AT(sub) (snprintf(p, sizeof p, "functions.%s%s", name, sub), p)
  memset(out, 0, sizeof *out);
  out->present = 1;
  out->kind = (mbio_psu_kind_t)r->kind;
  out->scale = r->scale != NULL ? *r->scale : 1.0;
  out->offset = r->offset != NULL ? *r->offset : 0.0;
  if (is_output && out->kind == MBIO_PSU_INPUT)
    return fail_at(ld, MBIO_PSU_ESCHEMA, AT(".kind"), 1,
                   "the output is switched: a coil, or a holding register");
  if (is_set && out->kind != MBIO_PSU_HOLDING)
    return fail_at(ld, MBIO_PSU_ESCHEMA, AT(".kind"), 1, "a setpoint is a holding register, not %s",
                   out->kind == MBIO_PSU_COIL ? "a coil" : "an input register");
  if (!is_output && !is_set && out->kind == MBIO_PSU_COIL)
    return fail_at(ld, MBIO_PSU_ESCHEMA, AT(".kind"), 1,
                   "a measurement is an input or holding register, not a coil");
  if (r->address > 65535)
    return fail_at(ld, MBIO_PSU_ESCHEMA, AT(".address"), 1,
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
      return fail_at(ld, MBIO_PSU_ESCHEMA, AT(""), 0, "a coil is one bit: '%s' does not apply",
                     extra);
    return MBIO_PSU_OK;
  }
  if (r->type == NULL)
    return fail_at(ld, MBIO_PSU_ESCHEMA, AT(""), 0,
                   "'type' is missing (required for a register: u16, s16, u32, s32 or f32)");
  out->type = (mbio_psu_type_t)*r->type;
  if (is_output) {
    if (out->type != MBIO_PSU_U16)
      return fail_at(ld, MBIO_PSU_ESCHEMA, AT(".type"), 1,
                     "an output register is u16 (0 off, 1 on)");
    if (r->scale != NULL || r->offset != NULL || r->unit != NULL || r->word_order != NULL)
      return fail_at(ld, MBIO_PSU_ESCHEMA, AT(""), 0,
                     "an output register is 0 or 1: no scale, offset, unit or word_order");
    return MBIO_PSU_OK;
  }
  if (mbio_psu_reg_words(out) == 2u) {
    if (r->word_order == NULL)
      return fail_at(ld, MBIO_PSU_ESCHEMA, AT(""), 0,
                     "'word_order' is missing (required for 32-bit types: high_first or "
                     "low_first)");
    out->low_word_first = *r->word_order;
  } else if (r->word_order != NULL) {
    return fail_at(ld, MBIO_PSU_ESCHEMA, AT(".word_order"), 0,
                   "a 16-bit register has no word order");
  }
  if (!isfinite(out->scale) || out->scale == 0.0)
    return fail_at(ld, MBIO_PSU_ESCHEMA, AT(".scale"), 1, "must be a finite number other than 0");
  if (!isfinite(out->offset))
    return fail_at(ld, MBIO_PSU_ESCHEMA, AT(".offset"), 1, "must be a finite number");
  if (r->unit == NULL)
    return fail_at(ld, MBIO_PSU_ESCHEMA, AT(""), 0,
                   "'unit' is missing (the unit of raw * scale + offset: %s)", k_func_units[fn]);
  if (strcmp(r->unit, k_func_units[fn]) != 0)
    return fail_at(ld, MBIO_PSU_ESCHEMA, AT(".unit"), 1,
                   "'%s' is not accepted: raw * scale + offset is in %s (scale the raw counts "
                   "to %s)",
                   r->unit, k_func_units[fn], k_func_units[fn]);
  return MBIO_PSU_OK;
#undef AT
}

/* "holding 3" or "holding 3..4". */
static void span(const mbio_psu_reg_t *r, char *buf, size_t n) {
  if (mbio_psu_reg_words(r) == 2u)
    snprintf(buf, n, "%s %u..%u", mbio_psu_kind_name(r->kind), r->address, r->address + 1u);
  else
    snprintf(buf, n, "%s %u", mbio_psu_kind_name(r->kind), r->address);
}

/* Two functions in one table whose registers share an address. */
static int check_overlaps(const loader_t *ld, const mbio_psu_desc_t *d) {
  for (int i = 0; i < MBIO_PSU_NFUNC; i++) {
    const mbio_psu_reg_t *a = &d->reg[i];
    unsigned a0 = a->address, a1 = a0 + mbio_psu_reg_words(a) - 1u;
    char p[PATH_LEN], sa[32], sb[32];
    if (!a->present) continue;
    snprintf(p, sizeof p, "functions.%s.address", k_func_names[i]);
    if (a1 > 65535u)
      return fail_at(ld, MBIO_PSU_ESCHEMA, p, 1,
                     "a 32-bit register at %u runs past the last Modbus address (65535)", a0);
    for (int j = 0; j < i; j++) {
      const mbio_psu_reg_t *b = &d->reg[j];
      unsigned b0 = b->address, b1 = b0 + mbio_psu_reg_words(b) - 1u;
      if (!b->present || b->kind != a->kind || a0 > b1 || b0 > a1) continue;
      span(a, sa, sizeof sa);
      span(b, sb, sizeof sb);
      return fail_at(ld, MBIO_PSU_ESCHEMA, p, 1,
                     "%s overlaps '%s' (%s): each function needs registers of its own", sa,
                     k_func_names[j], sb);
    }
  }
  return MBIO_PSU_OK;
}

static int convert(const loader_t *ld, const raw_top_t *t, mbio_psu_desc_t *d) {
  int rc;
  memset(d, 0, sizeof *d);
  if (t->format != 1)
    return fail_at(ld, MBIO_PSU_ESCHEMA, "format", 1, "format %u is not known; this is format 1",
                   t->format);
  snprintf(d->name, sizeof d->name, "%s", t->name);
  rc = convert_transport(ld, t, d);
  if (rc != MBIO_PSU_OK) return rc;
  d->response_timeout = MBIO_PSU_TIMEOUT_DEFAULT;
  if (t->response_timeout != NULL) {
    d->response_timeout = *t->response_timeout;
    if (!(d->response_timeout >= 0.001 && d->response_timeout <= 60.0))
      return fail_at(ld, MBIO_PSU_ESCHEMA, "response_timeout", 1,
                     "%g s is not a response timeout (0.001 to 60 s)", d->response_timeout);
  }
  if (t->rating != NULL) {
    const double *v[2] = {t->rating->voltage, t->rating->current};
    double *out[2] = {&d->voltage_max, &d->current_max};
    static const char *const path[2] = {"rating.voltage", "rating.current"};
    for (int i = 0; i < 2; i++) {
      if (v[i] == NULL) continue;
      if (!(isfinite(*v[i]) && *v[i] > 0))
        return fail_at(ld, MBIO_PSU_ESCHEMA, path[i], 1, "a rating is a number > 0, got %g", *v[i]);
      *out[i] = *v[i];
    }
  }
  for (int i = 0; i < MBIO_PSU_NFUNC; i++) {
    if (t->functions->f[i] == NULL) continue;
    rc = convert_reg(ld, (mbio_psu_func_t)i, t->functions->f[i], &d->reg[i]);
    if (rc != MBIO_PSU_OK) return rc;
  }
  return check_overlaps(ld, d);
}

/* The whole file, NUL-terminated, in *buf (free()d by the caller). */
static int read_whole(const loader_t *ld, unsigned char **buf, size_t *len) {
  struct stat st;
  ssize_t got = 0;
  int fd = open(ld->file, O_RDONLY), e;
  if (fd < 0) return fail(ld, MBIO_PSU_EIO, "cannot open: %s", strerror(errno));
  if (fstat(fd, &st) != 0) {
    e = errno;
    close(fd);
    return fail(ld, MBIO_PSU_EIO, "cannot read: %s", strerror(e));
  }
  if (!S_ISREG(st.st_mode) || st.st_size > (off_t)MBIO_PSU_MAX_FILE) {
    close(fd);
    return fail(ld, MBIO_PSU_EIO, "%s",
                S_ISREG(st.st_mode) ? "larger than 64 KiB: not a supply description"
                                    : "not a regular file");
  }
  *len = (size_t)st.st_size;
  *buf = malloc(*len + 1u);
  if (*buf != NULL) got = read(fd, *buf, *len);
  e = errno;
  close(fd);
  if (*buf == NULL) return fail(ld, MBIO_PSU_ENOMEM, "out of memory");
  if (got != (ssize_t)*len) {
    free(*buf);
    return fail(ld, MBIO_PSU_EIO, "cannot read: %s", got < 0 ? strerror(e) : "short read");
  }
  (*buf)[*len] = '\0';
  return MBIO_PSU_OK;
}

int mbio_psu_load(const char *path, mbio_psu_desc_t *desc, char *err, size_t errlen) {
  loader_t ld = {path != NULL ? path : "(null)", NULL, 0, err, errlen};
  cylog_t lg = {.n = 0};
  const cyaml_config_t cfg = {.log_fn = cy_log,
                              .log_ctx = &lg,
                              .mem_fn = cyaml_mem,
                              .log_level = CYAML_LOG_ERROR,
                              .flags = CYAML_CFG_NO_ALIAS};
  raw_top_t *raw = NULL;
  mbio_psu_desc_t d;
  unsigned char *buf = NULL;
  cyaml_err_t e;
  int rc;

  if (err != NULL && errlen > 0) err[0] = '\0';
  if (path == NULL || desc == NULL)
    return fail(&ld, MBIO_PSU_EINVAL, "mbio_psu_load: NULL %s", path == NULL ? "path" : "desc");
  rc = read_whole(&ld, &buf, &ld.len);
  if (rc != MBIO_PSU_OK) return rc;
  ld.buf = buf;
  e = cyaml_load_data(buf, ld.len, &cfg, &k_schema, (cyaml_data_t **)&raw, NULL);
  if (e != CYAML_OK)
    rc = cyaml_failure(&ld, e, &lg);
  else if (raw == NULL)
    rc = put_error(&ld, MBIO_PSU_ESCHEMA, 1, 1, NULL,
                   "empty: a supply description is a mapping (format: 1, name: ..., ...)");
  else
    rc = convert(&ld, raw, &d);
  if (rc == MBIO_PSU_OK) *desc = d;
  if (raw != NULL) (void)cyaml_free(&cfg, &k_schema, raw, 0);
  free(buf);
  return rc;
}
