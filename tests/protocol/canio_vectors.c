/* Prints frames packed by hugbench with the physical values they carry,
 * one per line: "ID LEN HEX NAME=VALUE ...", for a decoder written by
 * someone else (canmatrix, tests/protocol/dbc_decode.py) to check.
 * With --timing: one line per message, "ID CYCLE_MS REPEATS" (REPEATS 0:
 * cyclic; n: on event, n frames CYCLE_MS apart).  With --values: one line per
 * named value, "ID SIGNAL VALUE NAME" (the name may hold spaces). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hug/can_io.h"

int main(int argc, char **argv) {
  if (argc > 1 && !strcmp(argv[1], "--timing")) {
    for (int i = 0; i < CANIO_MSG_COUNT; i++)
      printf("%03X %u %u\n", canio_messages[i].id, canio_messages[i].cycle_ms,
             canio_messages[i].repeats);
    return 0;
  }
  if (argc > 1 && !strcmp(argv[1], "--values")) {
    for (int i = 0; i < canio_n_values; i++) {
      const canio_values_t *t = &canio_values[i];
      const char *p = t->names, *name;
      long v;
      size_t len;
      while (canio_value_entry(&p, &v, &name, &len))
        printf("%03X %s %ld %.*s\n", canio_messages[t->msg].id,
               canio_messages[t->msg].signals[t->sig].name, v, (int)len, name);
    }
    return 0;
  }
  srand(42);
  canio_tx_t tx;
  canio_tx_init(&tx);
  for (int it = 0; it < 40 * CANIO_MSG_COUNT; it++) {
    int msg = it % CANIO_MSG_COUNT;
    const canio_message_t *m = &canio_messages[msg];
    double v[CANIO_MAX_SIGNALS], o[CANIO_MAX_SIGNALS];
    for (int k = 0; k < m->n_signals; k++) {
      const canio_signal_t *s = &m->signals[k];
      double u =
          it < 2 * CANIO_MSG_COUNT ? (it < CANIO_MSG_COUNT ? 0.0 : 1.0) : (double)rand() / RAND_MAX;
      v[k] = s->min + u * (s->max - s->min);
    }
    canio_frame_t f;
    if (canio_tx_encode(&tx, msg, v, &f) != 0 || canio_unpack(&f, o) != msg) return 1;
    printf("%03X %u ", f.id, f.len);
    for (int b = 0; b < f.len; b++)
      printf("%02X", f.data[b]);
    for (int k = 0; k < m->n_signals; k++)
      printf(" %s=%.12g", m->signals[k].name, o[k]);
    printf("\n");
  }
  return 0;
}
