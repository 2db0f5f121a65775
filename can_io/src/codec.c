/* Generic, bit-exact pack and unpack over the message table; CRC-8 SAE
 * J1850; alive counters; receive checks. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hug/can_io.h"

const char *canio_strerror(int err) {
  switch (err) {
  case CANIO_OK:
    return "ok";
  case CANIO_EINVAL:
    return "invalid argument";
  case CANIO_EUNKNOWN:
    return "unknown identifier";
  case CANIO_ELEN:
    return "wrong data length";
  case CANIO_ERTR:
    return "remote frame";
  case CANIO_EFD:
    return "CAN FD frame";
  case CANIO_EEXT:
    return "extended identifier";
  case CANIO_ECRC:
    return "CRC mismatch";
  case CANIO_ECOUNTER:
    return "alive counter stuck";
  case CANIO_ERANGE:
    return "signal out of range";
  case CANIO_EERRFRAME:
    return "error frame";
  default:
    return "unknown CAN error";
  }
}

int canio_reject_msg(uint32_t id, int reason) {
  return reason == CANIO_EERRFRAME ? -1 : canio_find(id);
}

const char *canio_reject_name(uint32_t id, int reason, char *buf, size_t n) {
  if (!buf || n == 0) return buf;
  int m = canio_reject_msg(id, reason);
  if (m >= 0)
    snprintf(buf, n, "%s: %s", canio_messages[m].name, canio_strerror(reason));
  else if (reason == CANIO_EERRFRAME)
    snprintf(buf, n, "error class 0x%03X: %s", (unsigned)id, canio_strerror(reason));
  else
    snprintf(buf, n, "0x%0*X: %s", id > 0x7FFu ? 8 : 3, (unsigned)id, canio_strerror(reason));
  return buf;
}

/* CRC-8 SAE J1850 (poly 0x1D) table, generated once by bitwise division. */
static const uint8_t crc_table[256] = {
    0x00, 0x1D, 0x3A, 0x27, 0x74, 0x69, 0x4E, 0x53, 0xE8, 0xF5, 0xD2, 0xCF, 0x9C, 0x81, 0xA6, 0xBB,
    0xCD, 0xD0, 0xF7, 0xEA, 0xB9, 0xA4, 0x83, 0x9E, 0x25, 0x38, 0x1F, 0x02, 0x51, 0x4C, 0x6B, 0x76,
    0x87, 0x9A, 0xBD, 0xA0, 0xF3, 0xEE, 0xC9, 0xD4, 0x6F, 0x72, 0x55, 0x48, 0x1B, 0x06, 0x21, 0x3C,
    0x4A, 0x57, 0x70, 0x6D, 0x3E, 0x23, 0x04, 0x19, 0xA2, 0xBF, 0x98, 0x85, 0xD6, 0xCB, 0xEC, 0xF1,
    0x13, 0x0E, 0x29, 0x34, 0x67, 0x7A, 0x5D, 0x40, 0xFB, 0xE6, 0xC1, 0xDC, 0x8F, 0x92, 0xB5, 0xA8,
    0xDE, 0xC3, 0xE4, 0xF9, 0xAA, 0xB7, 0x90, 0x8D, 0x36, 0x2B, 0x0C, 0x11, 0x42, 0x5F, 0x78, 0x65,
    0x94, 0x89, 0xAE, 0xB3, 0xE0, 0xFD, 0xDA, 0xC7, 0x7C, 0x61, 0x46, 0x5B, 0x08, 0x15, 0x32, 0x2F,
    0x59, 0x44, 0x63, 0x7E, 0x2D, 0x30, 0x17, 0x0A, 0xB1, 0xAC, 0x8B, 0x96, 0xC5, 0xD8, 0xFF, 0xE2,
    0x26, 0x3B, 0x1C, 0x01, 0x52, 0x4F, 0x68, 0x75, 0xCE, 0xD3, 0xF4, 0xE9, 0xBA, 0xA7, 0x80, 0x9D,
    0xEB, 0xF6, 0xD1, 0xCC, 0x9F, 0x82, 0xA5, 0xB8, 0x03, 0x1E, 0x39, 0x24, 0x77, 0x6A, 0x4D, 0x50,
    0xA1, 0xBC, 0x9B, 0x86, 0xD5, 0xC8, 0xEF, 0xF2, 0x49, 0x54, 0x73, 0x6E, 0x3D, 0x20, 0x07, 0x1A,
    0x6C, 0x71, 0x56, 0x4B, 0x18, 0x05, 0x22, 0x3F, 0x84, 0x99, 0xBE, 0xA3, 0xF0, 0xED, 0xCA, 0xD7,
    0x35, 0x28, 0x0F, 0x12, 0x41, 0x5C, 0x7B, 0x66, 0xDD, 0xC0, 0xE7, 0xFA, 0xA9, 0xB4, 0x93, 0x8E,
    0xF8, 0xE5, 0xC2, 0xDF, 0x8C, 0x91, 0xB6, 0xAB, 0x10, 0x0D, 0x2A, 0x37, 0x64, 0x79, 0x5E, 0x43,
    0xB2, 0xAF, 0x88, 0x95, 0xC6, 0xDB, 0xFC, 0xE1, 0x5A, 0x47, 0x60, 0x7D, 0x2E, 0x33, 0x14, 0x09,
    0x7F, 0x62, 0x45, 0x58, 0x0B, 0x16, 0x31, 0x2C, 0x97, 0x8A, 0xAD, 0xB0, 0xE3, 0xFE, 0xD9, 0xC4,
};

uint8_t canio_crc8_j1850(const uint8_t *data, size_t n) {
  uint8_t crc = 0xFF;
  for (size_t i = 0; i < n; i++)
    crc = crc_table[crc ^ data[i]];
  return (uint8_t)(crc ^ 0xFF);
}

uint8_t canio_e2e_crc(uint32_t id, const uint8_t *data, uint8_t len) {
  uint8_t crc = 0xFF;
  crc = crc_table[crc ^ (uint8_t)(id & 0xFF)];
  crc = crc_table[crc ^ (uint8_t)((id >> 8) & 0xFF)];
  for (uint8_t i = 1; i < len && i < 8; i++)
    crc = crc_table[crc ^ data[i]];
  return (uint8_t)(crc ^ 0xFF);
}

/* The payload as one 64-bit word: little endian for Intel signals (bit n
 * of the word is DBC bit n), big endian for Motorola ones (DBC bit n of
 * byte b is word bit (7 - b) * 8 + n % 8). */
static uint64_t word_le(const uint8_t d[8]) {
  uint64_t w = 0;
  for (int i = 7; i >= 0; i--)
    w = (w << 8) | d[i];
  return w;
}

static uint64_t word_be(const uint8_t d[8]) {
  uint64_t w = 0;
  for (int i = 0; i < 8; i++)
    w = (w << 8) | d[i];
  return w;
}

static int lsb_position(const canio_signal_t *s) {
  if (s->byte_order == CANIO_INTEL) return s->start;
  return (7 - s->start / 8) * 8 + s->start % 8 - (s->length - 1);
}

static uint64_t field_mask(const canio_signal_t *s) {
  return s->length >= 64 ? ~UINT64_C(0) : (UINT64_C(1) << s->length) - 1;
}

uint64_t canio_get_raw(const uint8_t data[8], const canio_signal_t *s) {
  uint64_t w = s->byte_order == CANIO_INTEL ? word_le(data) : word_be(data);
  return (w >> lsb_position(s)) & field_mask(s);
}

void canio_set_raw(uint8_t data[8], const canio_signal_t *s, uint64_t raw) {
  int sh = lsb_position(s);
  uint64_t m = field_mask(s) << sh;
  if (s->byte_order == CANIO_INTEL) {
    uint64_t w = (word_le(data) & ~m) | ((raw << sh) & m);
    for (int i = 0; i < 8; i++)
      data[i] = (uint8_t)(w >> (8 * i));
  } else {
    uint64_t w = (word_be(data) & ~m) | ((raw << sh) & m);
    for (int i = 0; i < 8; i++)
      data[i] = (uint8_t)(w >> (8 * (7 - i)));
  }
}

static double raw_to_phys(const canio_signal_t *s, uint64_t raw) {
  int64_t v;
  if (s->is_signed && s->length < 64 && (raw >> (s->length - 1)) & 1u)
    v = (int64_t)(raw | ~((UINT64_C(1) << s->length) - 1));
  else
    v = (int64_t)raw;
  return (double)v * s->factor + s->offset;
}

/* Physical value to raw, clamped to the range; sets *clamped. */
static uint64_t phys_to_raw(const canio_signal_t *s, double v, int *clamped) {
  if (isnan(v)) {
    v = s->min;
    *clamped = 1;
  } else if (v < s->min) {
    v = s->min;
    *clamped = 1;
  } else if (v > s->max) {
    v = s->max;
    *clamped = 1;
  }
  int64_t r = llround((v - s->offset) / s->factor);
  uint64_t mask = s->length >= 64 ? ~UINT64_C(0) : (UINT64_C(1) << s->length) - 1;
  return (uint64_t)r & mask;
}

int canio_pack(int msg, const double *values, uint8_t counter, canio_frame_t *f) {
  if (msg < 0 || msg >= CANIO_MSG_COUNT || !values || !f || counter > 15) return CANIO_EINVAL;
  const canio_message_t *m = &canio_messages[msg];
  memset(f, 0, sizeof *f);
  f->id = m->id;
  f->len = m->len;
  /* signals never overlap: build both byte orders' words, then merge */
  uint64_t le = 0, be = 0;
  int n_clamped = 0;
  for (int i = 0; i < m->n_signals; i++) {
    const canio_signal_t *s = &m->signals[i];
    uint64_t raw;
    if (s->role == CANIO_ROLE_CRC) continue;
    if (s->role == CANIO_ROLE_COUNTER) {
      raw = counter;
    } else {
      int c = 0;
      raw = phys_to_raw(s, values[i], &c);
      n_clamped += c;
    }
    uint64_t w = (raw & field_mask(s)) << lsb_position(s);
    if (s->byte_order == CANIO_INTEL)
      le |= w;
    else
      be |= w;
  }
  for (int i = 0; i < 8; i++)
    f->data[i] = (uint8_t)((le >> (8 * i)) | (be >> (8 * (7 - i))));
  f->data[0] = canio_e2e_crc(f->id, f->data, f->len);
  return n_clamped;
}

static int frame_kind_check(const canio_frame_t *f) {
  if (f->flags & CANIO_FLAG_ERR) return CANIO_EERRFRAME;
  if (f->flags & CANIO_FLAG_FD) return CANIO_EFD;
  if (f->flags & CANIO_FLAG_EXT) return CANIO_EEXT;
  if (f->flags & CANIO_FLAG_RTR) return CANIO_ERTR;
  int msg = canio_find(f->id);
  if (msg < 0) return CANIO_EUNKNOWN;
  if (f->len != canio_messages[msg].len) return CANIO_ELEN;
  return msg;
}

static void decode(const canio_message_t *m, const uint8_t data[8], double *values) {
  uint64_t le = word_le(data), be = word_be(data);
  for (int i = 0; i < m->n_signals; i++) {
    const canio_signal_t *s = &m->signals[i];
    uint64_t w = s->byte_order == CANIO_INTEL ? le : be;
    values[i] = raw_to_phys(s, (w >> lsb_position(s)) & field_mask(s));
  }
}

int canio_unpack(const canio_frame_t *f, double *values) {
  if (!f || !values) return CANIO_EINVAL;
  int msg = frame_kind_check(f);
  if (msg < 0) return msg;
  decode(&canio_messages[msg], f->data, values);
  return msg;
}

void canio_rx_init(canio_rx_t *rx, canio_node_t from) {
  memset(rx, 0, sizeof *rx);
  rx->accept_from = 1u << from;
}

void canio_rx_restart(canio_rx_t *rx) {
  memset(rx->seen, 0, sizeof rx->seen);
}

int canio_rx_check(canio_rx_t *rx, const canio_frame_t *f, double *values) {
  canio_rx_stats_t *st = &rx->stats;
  int msg = frame_kind_check(f);
  if (msg >= 0 && !(rx->accept_from & (1u << canio_messages[msg].sender))) msg = CANIO_EUNKNOWN;
  switch (msg) {
  case CANIO_EERRFRAME:
    st->error_frames++;
    return msg;
  case CANIO_EFD:
    st->fd++;
    return msg;
  case CANIO_EEXT:
    st->ext++;
    return msg;
  case CANIO_ERTR:
    st->rtr++;
    return msg;
  case CANIO_EUNKNOWN:
    st->unknown_id++;
    return msg;
  case CANIO_ELEN:
    st->wrong_len++;
    return msg;
  default:
    break;
  }
  const canio_message_t *m = &canio_messages[msg];
  if (canio_e2e_crc(f->id, f->data, f->len) != f->data[0]) {
    st->bad_crc++;
    return CANIO_ECRC;
  }
  /* the counter, then the ranges; only a frame that passes every check
   * moves the receiver's counter state (seen, last counter): a rejected
   * frame, whatever its reason, leaves it as it was, so the next accepted
   * frame counts it among the frames lost */
  uint8_t c = (uint8_t)(f->data[1] & 0x0F);
  uint8_t delta = rx->seen[msg] ? (uint8_t)((c - rx->last_counter[msg]) & 0x0F) : 1u;
  if (delta == 0) {
    st->counter_stuck++;
    return CANIO_ECOUNTER;
  }
  double w[CANIO_MAX_SIGNALS];
  decode(m, f->data, w);
  for (int i = 0; i < m->n_signals; i++) {
    const canio_signal_t *s = &m->signals[i];
    double tol = 0.5 * fabs(s->factor);
    if (w[i] < s->min - tol || w[i] > s->max + tol) {
      st->out_of_range++;
      return CANIO_ERANGE;
    }
  }
  if (delta != 1) {
    st->counter_jump++;
    st->frames_lost += (uint32_t)(delta - 1);
  }
  rx->seen[msg] = 1;
  rx->last_counter[msg] = c;
  memcpy(values, w, sizeof(double) * m->n_signals);
  st->ok++;
  rx->received[msg]++;
  return msg;
}

double canio_wrap_deg(double deg, double step) {
  if (!isfinite(deg) || !(step > 0.0)) return deg;
  double w = fmod(deg, 360.0);
  if (w < 0.0) w += 360.0;
  double n = floor(w / step + 0.5);        /* the code it travels as */
  double full = floor(360.0 / step + 0.5); /* 360 deg: the same as 0 */
  if (n >= full) n -= full;
  return n * step;
}

void canio_tx_init(canio_tx_t *tx) {
  memset(tx, 0, sizeof *tx);
}

int canio_tx_encode(canio_tx_t *tx, int msg, const double *values, canio_frame_t *f) {
  if (msg < 0 || msg >= CANIO_MSG_COUNT) return CANIO_EINVAL;
  int rc = canio_pack(msg, values, tx->counter[msg], f);
  if (rc < 0) return rc;
  tx->clamped += (uint32_t)rc;
  tx->counter[msg] = (uint8_t)((tx->counter[msg] + 1) & 0x0F);
  return CANIO_OK;
}
