/*
 * hug/bench_psu.h - a programmable bench power supply over Modbus, part of
 * the bench's Modbus module (prefix mbio_psu_): a client that drives the
 * supply through its description (hug/bench_psu_desc.h, loaded by
 * bench/config; fixtures/instruments/README.md), over libmodbus, TCP or RTU.
 *
 * Contract
 *  - Non-real-time code.  Every call that talks to the supply blocks: one
 *    Modbus request waits up to the response timeout (the description's
 *    `response_timeout`, default 0.5 s), and bench_psu_desc_open() also waits for
 *    the connection.  Never call these from the real-time loop; call them
 *    from a thread of the non-real-time side, or from a program's main line.
 *  - One bench_psu_t is used by one thread at a time (nothing inside locks).
 *    Several bench_psu_t may talk to the same supply (one TCP connection
 *    each); RTU allows one open per serial device.
 *  - Errors are negative MBIO_PSU_E* codes (bench_psu_desc_strerror()); the
 *    detail of the last failure (which function, register, what the supply
 *    or libmodbus said) is one line in bench_psu_last_error().  A failed
 *    request changes no output argument.  Failures are also counted
 *    (bench_psu_t.count), and the counts are never reset by an error.
 *  - A connection that breaks (the supply restarted, a cable or a USB
 *    serial adapter pulled) makes the call that saw it fail with
 *    MBIO_PSU_ELINK; the next call connects (or opens the device) again,
 *    counted in count.reconnects.  A timeout or a garbled response only
 *    flushes what may still arrive; the connection stays.
 *  - Allocation: bench_psu_desc_open() allocates the libmodbus context, which
 *    bench_psu_close() frees.  Nothing else here allocates.
 */
#ifndef HUG_BENCH_PSU_H
#define HUG_BENCH_PSU_H

#include <modbus.h>
#include <stddef.h>
#include <stdint.h>

#include "hug/bench_psu_desc.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  unsigned long requests;    /* Modbus requests sent */
  unsigned long failures;    /* requests that failed, for any reason (the three below included) */
  unsigned long timeouts;    /* ... with no response within the timeout */
  unsigned long exceptions;  /* ... answered with a Modbus exception */
  unsigned long link_errors; /* ... on a broken TCP connection */
  unsigned long reconnects;  /* TCP connections opened again after a broken one */
} bench_psu_counters_t;

/* An open supply.  Caller-owned; the fields are readable (count above all)
 * but are changed only by these functions. */
typedef struct {
  modbus_t *ctx; /* NULL when closed */
  int connected;
  bench_psu_desc_t desc; /* a copy of the description it was opened with */
  bench_psu_counters_t count;
  char error[MBIO_PSU_ERROR_MAX]; /* the last failure, one line ("" before any) */
} bench_psu_t;

/* Connects to the supply `desc` describes (TCP: modbus_new_tcp_pi;
 * RTU: modbus_new_rtu, the device opened and configured), sets the slave id
 * and the response timeout, and reads the output state once to prove the
 * supply answers.  *psu is overwritten.  Blocks up to about two response
 * timeouts.  Returns MBIO_PSU_OK; MBIO_PSU_EINVAL (NULL, or an impossible
 * desc), ENOMEM, ECONNECT, or the probe's error (ETIMEDOUT: nothing answers
 * as that slave; EEXCEPTION, EPROTO, ELINK); on error *psu is closed (no
 * bench_psu_close() needed) and `err` holds one line naming the supply and
 * where it was looked for. */
int bench_psu_desc_open(bench_psu_t *psu, const bench_psu_desc_t *desc, char *err, size_t errlen);

/* Output on (on != 0) or off.  One request.  Returns MBIO_PSU_OK or an
 * error code (EINVAL, ECONNECT, ETIMEDOUT, EEXCEPTION, EPROTO, ELINK). */
int bench_psu_set_output(bench_psu_t *psu, int on);

/* Voltage setpoint, V, and current limit, A.  The value is checked against
 * the rating (when the description gives one: MBIO_PSU_ERANGE, nothing
 * sent), must be >= 0, and must fit the register once scaled (ERANGE).
 * One request; the errors of bench_psu_set_output() besides. */
int bench_psu_set_voltage(bench_psu_t *psu, double volts);
int bench_psu_set_current_limit(bench_psu_t *psu, double amps);

/* Measured output voltage (V) and current (A), scaled.  One request when
 * their registers are adjacent in one table (the same instant), two
 * otherwise.  Either pointer may be NULL.  Returns MBIO_PSU_OK or an error
 * code; on error neither output is written. */
int bench_psu_read(bench_psu_t *psu, double *volts, double *amps);

/* Measured output power, W: MBIO_PSU_ENOTSUP when the description has no
 * measured_power. */
int bench_psu_read_power(bench_psu_t *psu, double *watts);

/* The output state as the supply reports it (*on = 0 or 1). */
int bench_psu_get_output(bench_psu_t *psu, int *on);

/* Closes the connection and frees the context.  Safe on a closed or
 * zeroed psu and twice; the counters and the last error stay readable. */
void bench_psu_close(bench_psu_t *psu);

/* The detail of the last failure ("" if none); lives as long as *psu. */
const char *bench_psu_last_error(const bench_psu_t *psu);

#ifdef __cplusplus
}
#endif
#endif
