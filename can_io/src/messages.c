/* The message table, expanded from hug/canio_messages.def. */
#include "hug/can_io.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define INTEL CANIO_INTEL
#define MOTOROLA CANIO_MOTOROLA
#define U 0
#define S 1

/* One signal array per message: each MSG closes the array before it and
 * opens its own (the first one closes a placeholder). */
#define MSG(name, id, len, timing, sender, comment)                                                \
  }                                                                                                \
  ;                                                                                                \
  static const canio_signal_t sigs_##name[] = {
#define SIG(msg, name, start, length, order, sgn, factor, offset, min, max, unit, comment)         \
  {#name, start, length, order, sgn, CANIO_ROLE_DATA, factor, offset, min, max, unit, comment},
#define E2E(msg)                                                                                   \
  {"CRC",       0,  8,                                                                             \
   CANIO_INTEL, 0,  CANIO_ROLE_CRC,                                                                \
   1,           0,  0,                                                                             \
   255,         "", "CRC-8 SAE J1850 over id (low, high byte) and data bytes 1..len-1"},           \
      {"COUNTER", 8, 4, CANIO_INTEL, 0,  CANIO_ROLE_COUNTER,                                       \
       1,         0, 0, 15,          "", "alive counter, +1 mod 16 per frame"},
const canio_signal_t canio_table_placeholder_[1] = {{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}
#include "hug/canio_messages.def"
};
#undef MSG
#undef SIG
#undef E2E

#define COUNT_OF(a) (sizeof(a) / sizeof((a)[0]))
/* The timing argument gives cycle_ms and repeats. */
#define CYCLIC(period_ms) period_ms, 0
#define ON_EVENT(repeats, interval_ms) interval_ms, repeats
#define MSG(name, id, len, timing, sender, comment)                                                \
  {#name,      id, len, timing, CANIO_NODE_##sender, comment, (uint8_t)COUNT_OF(sigs_##name),      \
   sigs_##name},
#define SIG(...)
#define E2E(msg)
const canio_message_t canio_messages[CANIO_MSG_COUNT] = {
#include "hug/canio_messages.def"
};
#undef MSG
#undef SIG
#undef E2E
#undef CYCLIC
#undef ON_EVENT

#define MSG(name, id, len, timing, sender, comment)
#define SIG(...)
#define E2E(msg)
#define VALS(msg, signal, names) {CANIO_MSG_##msg, CANIO_SIG_##msg##_##signal, names},
const canio_values_t canio_values[] = {
#include "hug/canio_messages.def"
};
#undef MSG
#undef SIG
#undef E2E
#undef VALS
const int canio_n_values = (int)COUNT_OF(canio_values);

const char *canio_value_names(int msg, int sig) {
  for (int i = 0; i < canio_n_values; i++)
    if (canio_values[i].msg == msg && canio_values[i].sig == sig) return canio_values[i].names;
  return NULL;
}

int canio_value_entry(const char **p, long *v, const char **name, size_t *len) {
  if (!p || !*p || !**p) return 0;
  char *end;
  *v = strtol(*p, &end, 10);
  *name = end + (*end == ' ');
  *len = strcspn(*name, "|");
  *p = *name + *len + ((*name)[*len] == '|');
  return 1;
}

const char *canio_value_name(int msg, int sig, long v, char *buf, size_t n) {
  const char *p = canio_value_names(msg, sig), *name;
  long k;
  size_t len;
  if (!buf || n == 0) return NULL;
  while (canio_value_entry(&p, &k, &name, &len))
    if (k == v) {
      snprintf(buf, n, "%.*s", (int)len, name);
      return buf;
    }
  return NULL;
}

int canio_find(uint32_t id) {
  int lo = 0, hi = CANIO_MSG_COUNT - 1;
  while (lo <= hi) {
    int mid = (lo + hi) / 2;
    if (canio_messages[mid].id == id) return mid;
    if (canio_messages[mid].id < id)
      lo = mid + 1;
    else
      hi = mid - 1;
  }
  return -1;
}

const char *canio_node_name(canio_node_t n) {
  return n == CANIO_NODE_CONTROLLER ? "CONTROLLER" : "BENCH";
}
