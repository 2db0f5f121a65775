/*
 * hug/canio_frame.h - one classic CAN frame as the HUG CAN layer sees it.
 *
 * The protocol (hug/can_io.h), the SocketCAN transport (hug/canio_socket.h)
 * and the candump-format trace (hug/canio_trace.h) all exchange this
 * caller-owned, fixed-size struct.  No allocation anywhere.
 */
#ifndef HUG_CANIO_FRAME_H
#define HUG_CANIO_FRAME_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* frame flags */
enum {
  CANIO_FLAG_EXT = 1u << 0, /* 29-bit identifier */
  CANIO_FLAG_RTR = 1u << 1, /* remote transmission request */
  CANIO_FLAG_ERR = 1u << 2, /* error frame (id holds CAN_ERR_* class bits) */
  CANIO_FLAG_FD = 1u << 3,  /* CAN FD frame (len may be up to 64; data holds 8) */
  CANIO_FLAG_TX = 1u << 4,  /* sent by us (trace direction) */
  CANIO_FLAG_BRS = 1u << 5, /* CAN FD bit-rate switch (CANFD_BRS) */
  CANIO_FLAG_ESI = 1u << 6, /* CAN FD error state indicator (CANFD_ESI) */
};

typedef struct {
  uint32_t id;     /* 11-bit (or 29-bit with CANIO_FLAG_EXT) identifier */
  uint8_t len;     /* data length, 0..8 (0..64 for FD) */
  uint8_t flags;   /* CANIO_FLAG_* */
  uint8_t data[8]; /* payload; bytes beyond len are zero */
  uint64_t t_ns;   /* timestamp, ns: kernel receive time (SO_TIMESTAMP) or send time */
} canio_frame_t;

#ifdef __cplusplus
}
#endif
#endif
