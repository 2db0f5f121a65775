/*
 * hug/bench_psu_desc.h - the description of a programmable bench power
 * supply's Modbus interface (fixtures/instruments/README.md): its loader,
 * the register codec and the names, shared by the bench's supply client
 * (hug/bench_psu.h, bench/io) and the simulated supply (fixtures/instruments).
 *
 * Contract
 *  - bench_psu_desc_load() allocates while it parses and frees all before it
 *    returns; it keeps no state and is thread-safe.  Nothing else here
 *    allocates, blocks or keeps state.
 *  - Errors are negative MBIO_PSU_E* codes (bench_psu_desc_strerror()), shared
 *    with the client.
 */
#ifndef HUG_BENCH_PSU_DESC_H
#define HUG_BENCH_PSU_DESC_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

enum {
  MBIO_PSU_OK = 0,
  MBIO_PSU_EINVAL = -1,     /* NULL argument, a value that is not a number, a closed psu */
  MBIO_PSU_EIO = -2,        /* the description file cannot be read */
  MBIO_PSU_EPARSE = -3,     /* the description file is not valid YAML */
  MBIO_PSU_ESCHEMA = -4,    /* unknown key, missing field, bad type, bad value, overlap */
  MBIO_PSU_ENOMEM = -5,     /* out of memory */
  MBIO_PSU_ECONNECT = -6,   /* cannot connect (TCP) or open the serial device (RTU) */
  MBIO_PSU_ETIMEDOUT = -7,  /* no response within the response timeout */
  MBIO_PSU_EEXCEPTION = -8, /* the supply answered with a Modbus exception */
  MBIO_PSU_EPROTO = -9,     /* a response that does not fit (CRC, length, slave, NaN) */
  MBIO_PSU_ELINK = -10,     /* the connection broke; the next call reconnects */
  MBIO_PSU_ERANGE = -11,    /* a value beyond the rating or the register's range */
  MBIO_PSU_ENOTSUP = -12    /* the description has no register for that function */
};

#define MBIO_PSU_NAME_MAX 64
#define MBIO_PSU_HOST_MAX 128
#define MBIO_PSU_DEVICE_MAX 256
#define MBIO_PSU_ERROR_MAX 320
#define MBIO_PSU_TIMEOUT_DEFAULT 0.5    /* s */
#define MBIO_PSU_MAX_FILE (64u * 1024u) /* the largest description file, bytes */

typedef enum { MBIO_PSU_TCP = 0, MBIO_PSU_RTU } bench_psu_desc_transport_t;

/* Register tables (Modbus data models). */
typedef enum { MBIO_PSU_HOLDING = 0, MBIO_PSU_INPUT, MBIO_PSU_COIL } bench_psu_desc_kind_t;

/* Register data types.  32-bit types take two consecutive registers. */
typedef enum {
  MBIO_PSU_U16 = 0,
  MBIO_PSU_S16,
  MBIO_PSU_U32,
  MBIO_PSU_S32,
  MBIO_PSU_F32 /* IEEE 754 single */
} bench_psu_desc_type_t;

/* The functions of a supply, in the order of the file's `functions:`. */
typedef enum {
  MBIO_PSU_OUTPUT = 0,    /* output on/off: a coil, or a u16 holding register (0/1) */
  MBIO_PSU_VOLTAGE_SET,   /* voltage setpoint, V (holding) */
  MBIO_PSU_CURRENT_LIMIT, /* current limit, A (holding) */
  MBIO_PSU_VOLTAGE,       /* measured output voltage, V (input or holding) */
  MBIO_PSU_CURRENT,       /* measured output current, A (input or holding) */
  MBIO_PSU_POWER,         /* measured output power, W (optional) */
  MBIO_PSU_NFUNC
} bench_psu_desc_func_t;

/* Where one function lives.  value (SI: V, A, W) = raw * scale + offset;
 * raw is the register's integer (or float) value. */
typedef struct {
  int present; /* 0: the description has no register for it (only POWER) */
  bench_psu_desc_kind_t kind;
  uint16_t address;           /* 0-based protocol (PDU) address */
  bench_psu_desc_type_t type; /* MBIO_PSU_U16 for a coil (unused) */
  int low_word_first;         /* 32-bit types: 1 = the low word at `address` (CDAB) */
  double scale, offset;
} bench_psu_desc_reg_t;

/* A supply's Modbus interface, as read from its description file.  Plain
 * data: a caller may change it (a test its port, a bench its device) before
 * bench_psu_desc_open(). */
typedef struct {
  char name[MBIO_PSU_NAME_MAX];
  bench_psu_desc_transport_t transport;
  char host[MBIO_PSU_HOST_MAX];     /* TCP: host name or address */
  unsigned port;                    /* TCP: 1..65535 */
  char device[MBIO_PSU_DEVICE_MAX]; /* RTU: serial device */
  unsigned baud;                    /* RTU */
  char parity;                      /* RTU: 'N', 'E' or 'O' */
  unsigned data_bits, stop_bits;    /* RTU: 7 or 8; 1 or 2 */
  int slave_id;                     /* unit identifier: 1..247 (RTU), 0..255 (TCP) */
  double response_timeout;          /* s, > 0 */
  double voltage_max, current_max;  /* the rating, V and A; 0 when not given */
  bench_psu_desc_reg_t reg[MBIO_PSU_NFUNC];
} bench_psu_desc_t;

/* Reads the description file at `path` into *desc.  Returns MBIO_PSU_OK,
 * or MBIO_PSU_EINVAL, EIO, EPARSE, ESCHEMA, ENOMEM; on error *desc is
 * unchanged and `err` (when not NULL and errlen > 0) holds one line,
 *     FILE:LINE:COL: field 'functions.current_limit.address': <what is wrong>
 * (FILE alone when the file cannot be read).  Allocates while parsing,
 * frees all before it returns; keeps no state; thread-safe. */
int bench_psu_desc_load(const char *path, bench_psu_desc_t *desc, char *err, size_t errlen);

/* A static string for an MBIO_PSU_* code; never NULL. */
const char *bench_psu_desc_strerror(int code);

/* The operations a bench run carries out on its supply (hug/bench_psu_link.h,
 * bench/io; the `a` of psu and psu_error events in events.csv). */
typedef enum {
  MBIO_PSU_OP_OUTPUT = 0,    /* value 0/1 */
  MBIO_PSU_OP_VOLTAGE,       /* value V */
  MBIO_PSU_OP_CURRENT_LIMIT, /* value A */
  MBIO_PSU_OP_READ           /* voltage, current and the output state */
} bench_psu_desc_op_t;

/* "output", "voltage", "current_limit", "read"; "?" otherwise.  Static. */
const char *bench_psu_desc_op_name(int op);

/* ---- Helpers shared with the simulated supply (fixtures/instruments) ---- */

/* The file's name of a function ("voltage_setpoint") and its SI unit ("V";
 * "" for the output); "?" when out of range.  Static strings. */
const char *bench_psu_desc_func_name(bench_psu_desc_func_t f);
const char *bench_psu_desc_func_unit(bench_psu_desc_func_t f);

/* "holding", "input" or "coil"; "?" when out of range. */
const char *bench_psu_desc_kind_name(bench_psu_desc_kind_t k);

/* Registers (or coils) a function takes: 1 or 2. */
unsigned bench_psu_desc_reg_words(const bench_psu_desc_reg_t *r);

/* raw words -> value (SI).  w holds bench_psu_desc_reg_words(r) words as read
 * from the supply.  Returns MBIO_PSU_OK, MBIO_PSU_EPROTO for a float that
 * is not finite, MBIO_PSU_EINVAL for NULL or a coil. */
int bench_psu_desc_decode(const bench_psu_desc_reg_t *r, const uint16_t *w, double *value);

/* value (SI) -> raw words, rounded to the nearest count.  When the scaled
 * value does not fit the type: MBIO_PSU_ERANGE (w unchanged) or, with
 * saturate != 0, the nearest value that fits.  A value that is not a
 * number, NULL or a coil: MBIO_PSU_EINVAL. */
int bench_psu_desc_encode(const bench_psu_desc_reg_t *r, double value, int saturate, uint16_t *w);

#ifdef __cplusplus
}
#endif
#endif
