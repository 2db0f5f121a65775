/*
 * hug/can_io.h - the HUG CAN protocol: message table, generic pack and
 * unpack, end-to-end protection (alive counter + CRC-8), DBC export and bus
 * load.
 *
 * The table (hug/canio_messages.def) is the single source of truth.  Pack
 * and unpack are bit-exact and generic over it, for standard 11-bit
 * identifiers on classic CAN.  Signal values are physical values in the
 * units of the table (deg, cc, mm, m/s, ...): the CAN edge.  The caller
 * converts to and from SI.
 *
 * Nothing here allocates, blocks or does I/O except canio_dbc_write (a
 * FILE*).  All state is in caller-owned structs.
 */
#ifndef HUG_CAN_IO_H
#define HUG_CAN_IO_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "hug/canio_frame.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the table, as C enums ------------------------------------------------ */
/* CANIO_MSG_<NAME>: index of each message in the table. */
#define MSG(name, id, len, timing, sender, comment) CANIO_MSG_##name,
#define SIG(...)
#define E2E(msg)
enum canio_msg_index {
#include "hug/canio_messages.def"
  CANIO_MSG_COUNT
};
#undef MSG
#undef SIG
#undef E2E

/* CANIO_SIG_<MSG>_<NAME>: index of each signal within its message (CRC is
 * 0 and COUNTER 1 in every message). */
#define MSG(name, id, len, timing, sender, comment) CANIO_SIGS_BEGIN_##name = -1,
#define SIG(msg, name, ...) CANIO_SIG_##msg##_##name,
#define E2E(msg) CANIO_SIG_##msg##_CRC, CANIO_SIG_##msg##_COUNTER,
enum canio_sig_index {
#include "hug/canio_messages.def"
  CANIO_SIGS_END_
};
#undef MSG
#undef SIG
#undef E2E

/* CANIO_ID_<NAME>: CAN identifiers. */
#define MSG(name, id, len, timing, sender, comment) CANIO_ID_##name = id,
#define SIG(...)
#define E2E(msg)
enum canio_msg_id {
#include "hug/canio_messages.def"
  CANIO_ID_END_
};
#undef MSG
#undef SIG
#undef E2E

#define CANIO_MAX_SIGNALS 8 /* per message */
#define CANIO_BITRATE 500000

typedef enum { CANIO_NODE_BENCH = 0, CANIO_NODE_CONTROLLER = 1 } canio_node_t;
typedef enum { CANIO_INTEL = 0, CANIO_MOTOROLA = 1 } canio_byte_order_t;
typedef enum { CANIO_ROLE_DATA = 0, CANIO_ROLE_CRC = 1, CANIO_ROLE_COUNTER = 2 } canio_role_t;

typedef struct {
  const char *name;
  uint8_t start;      /* DBC start bit: LSB (Intel) or MSB (Motorola) */
  uint8_t length;     /* bits, 1..32 */
  uint8_t byte_order; /* canio_byte_order_t */
  uint8_t is_signed;
  uint8_t role; /* canio_role_t */
  double factor, offset;
  double min, max; /* physical range */
  const char *unit;
  const char *comment;
} canio_signal_t;

typedef struct {
  const char *name;
  uint16_t id;
  uint8_t len;
  uint16_t cycle_ms; /* > 0: the period of a cyclic message; of an event message
                        (repeats > 0), the interval between its repetitions */
  uint8_t repeats;   /* 0: cyclic; n > 0: sent on an event, n frames cycle_ms apart */
  uint8_t sender;    /* canio_node_t */
  const char *comment;
  uint8_t n_signals;
  const canio_signal_t *signals;
} canio_message_t;

/* The table: CANIO_MSG_COUNT messages in id order.  Static storage. */
extern const canio_message_t canio_messages[CANIO_MSG_COUNT];
/* Index of the message with this identifier, or -1.  O(log n). */
int canio_find(uint32_t id);

/* The names of a signal's values (VALS in the table): "0 idle|1 glide|...".
 * canio_values[] lists every signal that has them, in table order. */
typedef struct {
  int msg, sig;      /* CANIO_MSG_*, CANIO_SIG_* */
  const char *names; /* entries "VALUE NAME", '|' between them */
} canio_values_t;
extern const canio_values_t canio_values[];
extern const int canio_n_values;

/* Walks a value-name table: *p at an entry (start with the table) gives
 * its value, its name (not NUL-terminated) and the name's length, and moves
 * *p to the next entry.  Returns 1, or 0 at the end. */
int canio_value_entry(const char **p, long *v, const char **name, size_t *len);

/* The value-name table of a signal, or NULL when it has none. */
const char *canio_value_names(int msg, int sig);

/* The name of value v of the signal, copied into buf (n bytes, cut to
 * fit); NULL when the signal has no table or the table has no name for v
 * (a bit field's combination of several bits, for one). */
const char *canio_value_name(int msg, int sig, long v, char *buf, size_t n);
const char *canio_node_name(canio_node_t n);

/* ---- errors ---------------------------------------------------------------- */
enum {
  CANIO_OK = 0,
  CANIO_EINVAL = -1,     /* bad argument */
  CANIO_EUNKNOWN = -2,   /* identifier not in the table */
  CANIO_ELEN = -3,       /* wrong data length for the identifier */
  CANIO_ERTR = -4,       /* remote frame */
  CANIO_EFD = -5,        /* CAN FD frame */
  CANIO_EEXT = -6,       /* extended (29-bit) identifier */
  CANIO_ECRC = -7,       /* CRC mismatch */
  CANIO_ECOUNTER = -8,   /* alive counter repeated (stuck) */
  CANIO_ERANGE = -9,     /* a signal decodes outside its range */
  CANIO_EERRFRAME = -10, /* an error frame */
};
const char *canio_strerror(int err);

/* The naming rule of a rejected frame (can_io/INTEGRATION.md, "What a
 * receiver checks"), the same for every kind.  id is the frame's identifier
 * as received (11 or 29 bits; for an error frame its error class, the
 * CAN_ERR_* bits of linux/can/error.h), reason the CANIO_E* code it was
 * rejected for.  canio_reject_msg returns the message (CANIO_MSG_*) whose
 * identifier id is, whatever the frame's kind (data, remote, CAN FD,
 * extended), or -1: an identifier of no message, or an error frame (which
 * has none).  canio_reject_name writes "WHO: REASON" into buf (n bytes,
 * cut to fit, NUL-terminated) and returns buf: WHO is that message's name,
 * else the identifier in hex ("0x7FF", "0x12345678"), or "error class
 * 0x004" for an error frame; REASON is canio_strerror(reason).  Neither
 * allocates nor blocks. */
int canio_reject_msg(uint32_t id, int reason);
const char *canio_reject_name(uint32_t id, int reason, char *buf, size_t n);

/* ---- CRC-8 SAE J1850 (poly 0x1D, init 0xFF, xorout 0xFF) ------------------ */
uint8_t canio_crc8_j1850(const uint8_t *data, size_t n);
/* The E2E CRC of a frame: over id low byte, id high byte, data[1..len-1]. */
uint8_t canio_e2e_crc(uint32_t id, const uint8_t *data, uint8_t len);

/* ---- raw bit access (bit-exact, both byte orders) ------------------------- */
/* Reads/writes an unsigned raw field of a signal in an 8-byte payload. */
uint64_t canio_get_raw(const uint8_t data[8], const canio_signal_t *s);
void canio_set_raw(uint8_t data[8], const canio_signal_t *s, uint64_t raw);

/* ---- pack / unpack ----------------------------------------------------------- */
/* Packs physical values (one per signal of the message, in table order; the
 * CRC and COUNTER entries are ignored) into f, with the given alive counter
 * (0..15) and the CRC.  Values outside a signal's range are clamped to it,
 * NaN to its minimum.  Returns the number of clamped signals (>= 0), or
 * CANIO_EINVAL. */
int canio_pack(int msg, const double *values, uint8_t counter, canio_frame_t *f);
/* Unpacks f (a message of the table) into physical values, without any
 * check beyond the identifier and length.  Returns the message index or a
 * negative CANIO_* error (EUNKNOWN, ELEN, ERTR, EFD, EEXT, EERRFRAME). */
int canio_unpack(const canio_frame_t *f, double *values);

/* ---- receive with checks ------------------------------------------------------ */
typedef struct {
  uint32_t ok;
  uint32_t unknown_id, wrong_len, rtr, fd, ext, error_frames;
  uint32_t bad_crc, counter_stuck, counter_jump, frames_lost, out_of_range;
} canio_rx_stats_t;

typedef struct {
  uint8_t last_counter[CANIO_MSG_COUNT];
  uint8_t seen[CANIO_MSG_COUNT];
  uint32_t received[CANIO_MSG_COUNT]; /* accepted frames per message */
  canio_rx_stats_t stats;
  uint32_t accept_from; /* bit per canio_node_t whose messages are accepted */
} canio_rx_t;

/* Accepts the messages sent by `from` (e.g. the bench accepts the
 * controller's). */
void canio_rx_init(canio_rx_t *rx, canio_node_t from);
/* The sender starts afresh (a new process, a board powered again): the
 * next frame of each message takes any alive counter, as the first one
 * did.  The statistics stay. */
void canio_rx_restart(canio_rx_t *rx);
/* Checks and decodes one received frame, in this order: frame kind,
 * identifier (and its sender), length, CRC, alive counter (a repeated
 * counter is rejected as stuck), ranges (a value outside its signal's
 * range, by more than half its resolution, rejects the frame).  A counter
 * that jumps is accepted and the frames lost are counted.  Only an
 * accepted frame moves the counter state of its message: a frame rejected
 * for any reason (CRC, length, stuck, range, ...) leaves it as it was, so
 * the next accepted frame counts the rejected one among the lost; the
 * first accepted frame of a message takes any counter.  Every rejection
 * is counted by kind in rx->stats.  Returns the message index (values
 * filled) or a negative CANIO_* code (values untouched).  No allocation;
 * O(signals). */
int canio_rx_check(canio_rx_t *rx, const canio_frame_t *f, double *values);

/* ---- transmit ------------------------------------------------------------------- */
typedef struct {
  uint8_t counter[CANIO_MSG_COUNT];
  uint32_t clamped; /* signal values clamped to their range */
} canio_tx_t;

void canio_tx_init(canio_tx_t *tx);
/* Packs with the message's next alive counter.  Returns 0 or CANIO_EINVAL. */
int canio_tx_encode(canio_tx_t *tx, int msg, const double *values, canio_frame_t *f);

/* An angle in degrees wrapped into [0, 360) as it travels at a resolution
 * of `step` degrees: the value whose code rounds to 360 (e.g. 359.996 at
 * 0.01) is 0, so a heading never goes out as 360.00.  Returns a multiple
 * of step in [0, 360 - step]; NaN, infinities and a step <= 0 are returned
 * as they are.  Pure. */
double canio_wrap_deg(double deg, double step);

/* ---- DBC, bus load ------------------------------------------------------------- */
/* Writes the table as a DBC file (Vector CANdb++ format).  Returns 0 or -1
 * on a write error. */
int canio_dbc_write(FILE *out);

/* Bits on the wire of a classic frame with an 11-bit identifier and n data
 * bytes, with worst-case bit stuffing (including the 3-bit interframe
 * space). */
unsigned canio_frame_bits_worst(unsigned n);
/* Bus load of one message and of the whole table at the default rates, as
 * a fraction of CANIO_BITRATE.  An event message counts at its repetition
 * rate (one frame every cycle_ms), as if one event followed another without
 * a pause: its worst case. */
double canio_bus_load_message(int msg);
double canio_bus_load_total(void);

#ifdef __cplusplus
}
#endif
#endif
