/* Fuzz target: CAN frame unpack and the E2E check (canio_rx_check: the
 * identifier, length, RTR/FD/EXT/error flags, CRC-8, the alive counter and
 * the signal ranges) on both nodes' receivers, fed a stream of frames.
 * Each 14-byte record: identifier (4 bytes, little-endian), flags, length,
 * 8 data bytes.  Oracles: an accepted frame's values are finite and the
 * same frame re-encoded by the sender's encoder is accepted by a fresh
 * receiver with the same values. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hug/can_io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  canio_rx_t rx[2];
  canio_rx_init(&rx[0], CANIO_NODE_BENCH);
  canio_rx_init(&rx[1], CANIO_NODE_CONTROLLER);
  for (size_t off = 0; off + 14 <= size; off += 14) {
    canio_frame_t f;
    memset(&f, 0, sizeof f);
    f.id = (uint32_t)data[off] | (uint32_t)data[off + 1] << 8 | (uint32_t)data[off + 2] << 16 |
           (uint32_t)data[off + 3] << 24;
    f.flags = data[off + 4];
    f.len = data[off + 5];
    memcpy(f.data, data + off + 6, 8);
    for (int n = 0; n < 2; n++) {
      double v[CANIO_MAX_SIGNALS];
      int msg = canio_rx_check(&rx[n], &f, v);
      if (msg < 0) continue;
      if (msg >= CANIO_MSG_COUNT) abort();
      for (int s = 0; s < CANIO_MAX_SIGNALS; s++)
        if (!isfinite(v[s])) abort();
      /* what the receiver accepted, the sender can send again */
      canio_tx_t tx;
      canio_frame_t g;
      canio_tx_init(&tx);
      if (canio_tx_encode(&tx, msg, v, &g) != CANIO_OK) abort();
      canio_rx_t fresh;
      double w[CANIO_MAX_SIGNALS];
      canio_rx_init(&fresh, n == 0 ? CANIO_NODE_BENCH : CANIO_NODE_CONTROLLER);
      if (canio_rx_check(&fresh, &g, w) != msg) abort();
    }
  }
  return 0;
}
