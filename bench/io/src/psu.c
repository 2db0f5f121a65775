/*
 * psu.c - a client for a bench power supply over Modbus (libmodbus, TCP or
 * RTU), driven through its description (hug/bench_psu_desc.h, loaded by
 * bench/config).  See hug/bench_psu.h and fixtures/instruments/README.md.
 */
#include "hug/bench_psu.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#if defined(__GNUC__)
#define PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define PRINTF_LIKE(f, a)
#endif

#define PATH_LEN 96 /* longest dotted path in a message */

/* ======================================================================
 * Client
 * ====================================================================== */
static void set_error(bench_psu_t *psu, const char *fmt, ...) PRINTF_LIKE(2, 3);
static void set_error(bench_psu_t *psu, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  (void)vsnprintf(psu->error, sizeof psu->error, fmt, ap);
  va_end(ap);
}

/* "127.0.0.1:1502, slave 1" or "/dev/ttyUSB0 19200 8E1, slave 1". */
static void where(const bench_psu_desc_t *d, char *buf, size_t n) {
  if (d->transport == MBIO_PSU_TCP)
    snprintf(buf, n, "%s:%u, slave %d", d->host, d->port, d->slave_id);
  else
    snprintf(buf, n, "%s %u %u%c%u, slave %d", d->device, d->baud, d->data_bits, d->parity,
             d->stop_bits, d->slave_id);
}

/* "measured_voltage (input 0)", "measured_voltage, measured_current (input 0..1)". */
static void what(const bench_psu_t *psu, bench_psu_desc_func_t f, bench_psu_desc_func_t g,
                 char *buf, size_t n) {
  const bench_psu_desc_reg_t *a = &psu->desc.reg[f], *b = &psu->desc.reg[g];
  unsigned lo = a->address, hi = a->address + bench_psu_desc_reg_words(a) - 1u;
  if (g != f) {
    if (b->address < lo) lo = b->address;
    if (b->address + bench_psu_desc_reg_words(b) - 1u > hi)
      hi = b->address + bench_psu_desc_reg_words(b) - 1u;
    snprintf(buf, n, "%s, %s (%s %u..%u)", bench_psu_desc_func_name(f), bench_psu_desc_func_name(g),
             bench_psu_desc_kind_name(a->kind), lo, hi);
  } else if (hi > lo) {
    snprintf(buf, n, "%s (%s %u..%u)", bench_psu_desc_func_name(f),
             bench_psu_desc_kind_name(a->kind), lo, hi);
  } else {
    snprintf(buf, n, "%s (%s %u)", bench_psu_desc_func_name(f), bench_psu_desc_kind_name(a->kind),
             lo);
  }
}

/* Classifies a failed libmodbus call (errno e), counts it, and recovers
 * the link: a timeout or a garbled response flushes what may still come;
 * anything else closes the connection for the next call to reopen. */
static int request_failed(bench_psu_t *psu, int e, const char *req) {
  char at[MBIO_PSU_HOST_MAX + MBIO_PSU_DEVICE_MAX];
  where(&psu->desc, at, sizeof at);
  psu->count.failures++;
  if (e == ETIMEDOUT) {
    psu->count.timeouts++;
    (void)modbus_flush(psu->ctx);
    set_error(psu, "%s (%s): %s: no response within %.3g s", psu->desc.name, at, req,
              psu->desc.response_timeout);
    return MBIO_PSU_ETIMEDOUT;
  }
  if (e >= EMBXILFUN && e <= EMBXGTAR) {
    psu->count.exceptions++;
    set_error(psu, "%s (%s): %s: Modbus exception %d: %s", psu->desc.name, at, req,
              e - MODBUS_ENOBASE, modbus_strerror(e));
    return MBIO_PSU_EEXCEPTION;
  }
  if (e >= EMBBADCRC && e <= EMBBADSLAVE) {
    (void)modbus_flush(psu->ctx);
    set_error(psu, "%s (%s): %s: bad response: %s", psu->desc.name, at, req, modbus_strerror(e));
    return MBIO_PSU_EPROTO;
  }
  psu->count.link_errors++;
  modbus_close(psu->ctx);
  psu->connected = 0;
  set_error(psu, "%s (%s): %s: connection lost: %s (the next call reconnects)", psu->desc.name, at,
            req, modbus_strerror(e));
  return MBIO_PSU_ELINK;
}

/* Connects when the previous connection broke. */
static int ensure_connected(bench_psu_t *psu) {
  char at[MBIO_PSU_HOST_MAX + MBIO_PSU_DEVICE_MAX];
  if (psu == NULL) return MBIO_PSU_EINVAL;
  if (psu->ctx == NULL) {
    set_error(psu, "%s: not open", psu->desc.name[0] != '\0' ? psu->desc.name : "supply");
    return MBIO_PSU_EINVAL;
  }
  if (psu->connected) return MBIO_PSU_OK;
  if (modbus_connect(psu->ctx) == -1) {
    int e = errno;
    where(&psu->desc, at, sizeof at);
    set_error(psu, "%s: cannot %s %s: %s", psu->desc.name,
              psu->desc.transport == MBIO_PSU_TCP ? "connect to" : "open", at, modbus_strerror(e));
    return MBIO_PSU_ECONNECT;
  }
  psu->connected = 1;
  psu->count.reconnects++;
  return MBIO_PSU_OK;
}

/* Reads n registers (or coils) of one table at addr. */
static int read_table(bench_psu_t *psu, bench_psu_desc_kind_t kind, int addr, int n, uint16_t *w,
                      const char *req) {
  int rc = ensure_connected(psu), got;
  if (rc != MBIO_PSU_OK) return rc;
  psu->count.requests++;
  if (kind == MBIO_PSU_COIL) {
    uint8_t bit = 0;
    got = modbus_read_bits(psu->ctx, addr, 1, &bit);
    w[0] = bit;
  } else if (kind == MBIO_PSU_INPUT) {
    got = modbus_read_input_registers(psu->ctx, addr, n, w);
  } else {
    got = modbus_read_registers(psu->ctx, addr, n, w);
  }
  if (got == -1) return request_failed(psu, errno, req);
  if (got != n) {
    psu->count.failures++;
    set_error(psu, "%s: %s: %d values in the response, %d asked for", psu->desc.name, req, got, n);
    return MBIO_PSU_EPROTO;
  }
  return MBIO_PSU_OK;
}

static int write_table(bench_psu_t *psu, const bench_psu_desc_reg_t *r, const uint16_t *w,
                       const char *req) {
  int rc = ensure_connected(psu), got;
  unsigned n = bench_psu_desc_reg_words(r);
  if (rc != MBIO_PSU_OK) return rc;
  psu->count.requests++;
  if (r->kind == MBIO_PSU_COIL)
    got = modbus_write_bit(psu->ctx, r->address, w[0] != 0);
  else if (n == 1u)
    got = modbus_write_register(psu->ctx, r->address, w[0]);
  else
    got = modbus_write_registers(psu->ctx, r->address, (int)n, w);
  if (got == -1) return request_failed(psu, errno, req);
  return MBIO_PSU_OK;
}

static int read_func(bench_psu_t *psu, bench_psu_desc_func_t f, double *value) {
  const bench_psu_desc_reg_t *r;
  uint16_t w[2];
  char req[PATH_LEN];
  int rc;
  if (psu == NULL || value == NULL) return MBIO_PSU_EINVAL;
  r = &psu->desc.reg[f];
  if (!r->present) {
    set_error(psu, "%s: the description has no %s", psu->desc.name, bench_psu_desc_func_name(f));
    return MBIO_PSU_ENOTSUP;
  }
  what(psu, f, f, req, sizeof req);
  rc = read_table(psu, r->kind, r->address, (int)bench_psu_desc_reg_words(r), w, req);
  if (rc != MBIO_PSU_OK) return rc;
  if (r->kind == MBIO_PSU_COIL || f == MBIO_PSU_OUTPUT) {
    *value = w[0] != 0 ? 1.0 : 0.0;
    return MBIO_PSU_OK;
  }
  rc = bench_psu_desc_decode(r, w, value);
  if (rc != MBIO_PSU_OK) {
    psu->count.failures++;
    set_error(psu, "%s: %s: not a number (0x%04x 0x%04x)", psu->desc.name, req, w[0], w[1]);
  }
  return rc;
}

static int set_func(bench_psu_t *psu, bench_psu_desc_func_t f, double value, double rating) {
  const bench_psu_desc_reg_t *r;
  uint16_t w[2];
  char req[PATH_LEN];
  if (psu == NULL) return MBIO_PSU_EINVAL;
  r = &psu->desc.reg[f];
  if (!isfinite(value)) {
    set_error(psu, "%s: %s: not a number", psu->desc.name, bench_psu_desc_func_name(f));
    return MBIO_PSU_EINVAL;
  }
  if (value < 0 || (rating > 0 && value > rating)) {
    set_error(psu, "%s: %s: %g %s is outside 0 .. %g %s%s", psu->desc.name,
              bench_psu_desc_func_name(f), value, bench_psu_desc_func_unit(f),
              rating > 0 ? rating : (double)INFINITY, bench_psu_desc_func_unit(f),
              rating > 0 ? " (the rating)" : "");
    return MBIO_PSU_ERANGE;
  }
  if (bench_psu_desc_encode(r, value, 0, w) != MBIO_PSU_OK) {
    set_error(psu, "%s: %s: %g %s does not fit the register (raw = (value - %g) / %g)",
              psu->desc.name, bench_psu_desc_func_name(f), value, bench_psu_desc_func_unit(f),
              r->offset, r->scale);
    return MBIO_PSU_ERANGE;
  }
  what(psu, f, f, req, sizeof req);
  return write_table(psu, r, w, req);
}

int bench_psu_set_voltage(bench_psu_t *psu, double volts) {
  return set_func(psu, MBIO_PSU_VOLTAGE_SET, volts, psu != NULL ? psu->desc.voltage_max : 0);
}

int bench_psu_set_current_limit(bench_psu_t *psu, double amps) {
  return set_func(psu, MBIO_PSU_CURRENT_LIMIT, amps, psu != NULL ? psu->desc.current_max : 0);
}

int bench_psu_set_output(bench_psu_t *psu, int on) {
  uint16_t w[1] = {on != 0 ? 1u : 0u};
  char req[PATH_LEN];
  if (psu == NULL) return MBIO_PSU_EINVAL;
  what(psu, MBIO_PSU_OUTPUT, MBIO_PSU_OUTPUT, req, sizeof req);
  return write_table(psu, &psu->desc.reg[MBIO_PSU_OUTPUT], w, req);
}

int bench_psu_get_output(bench_psu_t *psu, int *on) {
  double v;
  int rc;
  if (on == NULL) return MBIO_PSU_EINVAL;
  rc = read_func(psu, MBIO_PSU_OUTPUT, &v);
  if (rc == MBIO_PSU_OK) *on = v != 0;
  return rc;
}

int bench_psu_read_power(bench_psu_t *psu, double *watts) {
  return read_func(psu, MBIO_PSU_POWER, watts);
}

int bench_psu_read(bench_psu_t *psu, double *volts, double *amps) {
  const bench_psu_desc_reg_t *v, *a;
  unsigned lo, hi;
  uint16_t w[4];
  char req[PATH_LEN];
  double vv, aa;
  int rc;
  if (psu == NULL) return MBIO_PSU_EINVAL;
  v = &psu->desc.reg[MBIO_PSU_VOLTAGE];
  a = &psu->desc.reg[MBIO_PSU_CURRENT];
  lo = v->address < a->address ? v->address : a->address;
  hi = v->address + bench_psu_desc_reg_words(v);
  if (a->address + bench_psu_desc_reg_words(a) > hi) hi = a->address + bench_psu_desc_reg_words(a);
  /* one request when the two are adjacent in one table (a supply may
   * refuse a read across registers it does not define) */
  if (v->kind != a->kind || hi - lo != bench_psu_desc_reg_words(v) + bench_psu_desc_reg_words(a)) {
    rc = read_func(psu, MBIO_PSU_VOLTAGE, &vv);
    if (rc == MBIO_PSU_OK) rc = read_func(psu, MBIO_PSU_CURRENT, &aa);
  } else {
    /* both in one request: voltage and current of the same instant */
    what(psu, MBIO_PSU_VOLTAGE, MBIO_PSU_CURRENT, req, sizeof req);
    rc = read_table(psu, v->kind, (int)lo, (int)(hi - lo), w, req);
    if (rc == MBIO_PSU_OK) rc = bench_psu_desc_decode(v, w + (v->address - lo), &vv);
    if (rc == MBIO_PSU_OK) rc = bench_psu_desc_decode(a, w + (a->address - lo), &aa);
    if (rc == MBIO_PSU_EPROTO) {
      psu->count.failures++;
      set_error(psu, "%s: %s: a measurement is not a number", psu->desc.name, req);
    }
  }
  if (rc != MBIO_PSU_OK) return rc;
  if (volts != NULL) *volts = vv;
  if (amps != NULL) *amps = aa;
  return MBIO_PSU_OK;
}

/* What open needs of a description that may have been edited. */
static const char *desc_problem(const bench_psu_desc_t *d) {
  if (!(d->response_timeout > 0 && d->response_timeout <= 60.0))
    return "response_timeout is not in (0, 60] s";
  if (d->transport == MBIO_PSU_TCP && (d->host[0] == '\0' || d->port < 1 || d->port > 65535))
    return "no TCP host or port";
  if (d->transport == MBIO_PSU_RTU && d->device[0] == '\0') return "no serial device";
  if (d->transport != MBIO_PSU_TCP && d->transport != MBIO_PSU_RTU) return "no transport";
  for (int i = 0; i < MBIO_PSU_POWER; i++)
    if (!d->reg[i].present) return "a required function has no register";
  return NULL;
}

int bench_psu_desc_open(bench_psu_t *psu, const bench_psu_desc_t *desc, char *err, size_t errlen) {
  char at[MBIO_PSU_HOST_MAX + MBIO_PSU_DEVICE_MAX];
  const char *problem;
  double sec;
  int on = 0, rc;

  if (err != NULL && errlen > 0) err[0] = '\0';
  if (psu == NULL || desc == NULL) {
    if (err != NULL && errlen > 0) snprintf(err, errlen, "bench_psu_desc_open: NULL argument");
    return MBIO_PSU_EINVAL;
  }
  memset(psu, 0, sizeof *psu);
  psu->desc = *desc;
  psu->desc.name[sizeof psu->desc.name - 1] = '\0';
  psu->desc.host[sizeof psu->desc.host - 1] = '\0';
  psu->desc.device[sizeof psu->desc.device - 1] = '\0';
  where(&psu->desc, at, sizeof at);
  problem = desc_problem(&psu->desc);
  if (problem != NULL) {
    set_error(psu, "%s: cannot open: %s", psu->desc.name, problem);
    rc = MBIO_PSU_EINVAL;
    goto out;
  }
  if (psu->desc.transport == MBIO_PSU_TCP) {
    char port[8];
    snprintf(port, sizeof port, "%u", psu->desc.port);
    psu->ctx = modbus_new_tcp_pi(psu->desc.host, port);
  } else {
    psu->ctx = modbus_new_rtu(psu->desc.device, (int)psu->desc.baud, psu->desc.parity,
                              (int)psu->desc.data_bits, (int)psu->desc.stop_bits);
  }
  if (psu->ctx == NULL) {
    int e = errno;
    set_error(psu, "%s (%s): %s", psu->desc.name, at, modbus_strerror(e));
    rc = e == ENOMEM ? MBIO_PSU_ENOMEM : MBIO_PSU_EINVAL;
    goto out;
  }
  sec = floor(psu->desc.response_timeout);
  if (modbus_set_slave(psu->ctx, psu->desc.slave_id) == -1 ||
      modbus_set_response_timeout(psu->ctx, (uint32_t)sec,
                                  (uint32_t)lround((psu->desc.response_timeout - sec) * 1e6)) ==
          -1) {
    set_error(psu, "%s (%s): %s", psu->desc.name, at, modbus_strerror(errno));
    rc = MBIO_PSU_EINVAL;
    goto out;
  }
  if (modbus_connect(psu->ctx) == -1) {
    set_error(psu, "%s: cannot %s %s: %s", psu->desc.name,
              psu->desc.transport == MBIO_PSU_TCP ? "connect to" : "open", at,
              modbus_strerror(errno));
    rc = MBIO_PSU_ECONNECT;
    goto out;
  }
  psu->connected = 1;
  rc = bench_psu_get_output(psu, &on); /* the probe: does the supply answer? */
  if (rc != MBIO_PSU_OK) {
    char detail[MBIO_PSU_ERROR_MAX];
    snprintf(detail, sizeof detail, "%s", psu->error);
    set_error(psu, "no supply answers: %s", detail);
  }
out:
  if (rc != MBIO_PSU_OK) {
    if (err != NULL && errlen > 0) snprintf(err, errlen, "%s", psu->error);
    bench_psu_close(psu);
  }
  return rc;
}

void bench_psu_close(bench_psu_t *psu) {
  if (psu == NULL || psu->ctx == NULL) return;
  if (psu->connected) modbus_close(psu->ctx);
  modbus_free(psu->ctx);
  psu->ctx = NULL;
  psu->connected = 0;
}

const char *bench_psu_last_error(const bench_psu_t *psu) {
  return psu != NULL ? psu->error : "";
}
