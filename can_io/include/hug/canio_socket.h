/*
 * hug/canio_socket.h - SocketCAN (CAN_RAW) transport for classic CAN frames.
 *
 * One canio_sock_t is one CAN_RAW socket bound to one interface by name.  It
 * is caller-owned and fixed-size; nothing here allocates memory.  Every call
 * except canio_sock_send_wait() is non-blocking, so the real-time loop can
 * use open ... recv/send/poll_health ... close directly.
 *
 * What the socket does (set up by canio_sock_open()):
 *   - receive filters for a list of standard (11-bit) ids, or all frames;
 *   - error frames enabled (CAN_RAW_ERR_FILTER, all classes by default); they
 *     are decoded into the bus state and counters below;
 *   - kernel receive timestamps (SO_TIMESTAMPNS, CLOCK_REALTIME) in
 *     canio_frame_t.t_ns;
 *   - the kernel's receive-queue drop count (SO_RXQ_OVFL) as a counter;
 *   - classic CAN only: by default CAN_RAW_FD_FRAMES stays off, so the
 *     kernel itself discards CAN FD frames before they reach this socket;
 *     count_fd counts them here, return_fd hands them over flagged
 *     CANIO_FLAG_FD for the protocol layer to reject (the bench and hugctl
 *     use it, so that a node that talks CAN FD by mistake is seen);
 *   - own frames optionally looped back to this socket (CAN_RAW_RECV_OWN_MSGS),
 *     for tracing; they come back flagged CANIO_FLAG_TX.
 *
 * Health: the transport tracks one state (canio_sock_state_t).  An interface
 * that goes down (ENETDOWN on send/recv, IFF_UP cleared) or disappears (its
 * ifindex is gone) puts it in CANIO_SOCK_ST_DOWN and counts a netdown event;
 * canio_sock_poll_health() brings it back when the interface is up again,
 * re-opening the socket (same fd number, via dup2) if the interface was
 * deleted and re-created.  Runtime anomalies are counters, never fatal.
 *
 * Threads: a canio_sock_t is used by one thread at a time (no locking).
 * canio_sock_stats() copies the counters out for reporting.
 */
#ifndef HUG_CANIO_SOCKET_H
#define HUG_CANIO_SOCKET_H

#include <stddef.h>
#include <stdint.h>

#include "hug/canio_frame.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Result codes: 0 or a positive count on success, negative on error. */
enum {
  CANIO_SOCK_OK = 0,
  CANIO_SOCK_EINVAL = -1,    /* bad argument (NULL, name too long, id > 0x7FF, len > 8, FD frame) */
  CANIO_SOCK_ENODEV = -2,    /* no such interface, or not a CAN interface */
  CANIO_SOCK_ESOCKET = -3,   /* socket()/setsockopt()/bind() failed (no CAN support?) */
  CANIO_SOCK_EAGAIN = -4,    /* transmit queue full: frame dropped and counted */
  CANIO_SOCK_ENETDOWN = -5,  /* interface down or gone: counted, state DOWN */
  CANIO_SOCK_ETIMEDOUT = -6, /* canio_sock_send_wait(): queue stayed full */
  CANIO_SOCK_EIO = -7,       /* other socket error (errno in canio_sock_errno()) */
  CANIO_SOCK_ECLOSED = -8,   /* not open (never opened, closed, or re-open pending) */
};

/* Limits of the fixed-size state. */
#define CANIO_SOCK_MAX_IDS 64  /* receive filter entries kept for re-open */
#define CANIO_SOCK_IFNAMSIZ 16 /* = IFNAMSIZ, including the NUL */
#define CANIO_SOCK_ERRLEN 160  /* canio_sock_errmsg() buffer */
#define CANIO_SOCK_BATCH 64    /* frames per system call of send_many / recv_many */

typedef enum {
  CANIO_SOCK_ST_CLOSED = 0,  /* not open */
  CANIO_SOCK_ST_UP,          /* interface up, controller error-active (or no error frame yet) */
  CANIO_SOCK_ST_ERR_WARNING, /* controller reported error-warning (TEC or REC >= 96) */
  CANIO_SOCK_ST_ERR_PASSIVE, /* controller reported error-passive (TEC or REC >= 128) */
  CANIO_SOCK_ST_BUS_OFF,     /* controller reported bus-off */
  CANIO_SOCK_ST_DOWN,        /* interface down or gone; poll_health() recovers */
} canio_sock_state_t;

/* Options; all-zero is the default (canio_sock_opts_default()). */
typedef struct {
  int recv_own;      /* nonzero: receive own frames back, flagged CANIO_FLAG_TX */
  int no_loopback;   /* nonzero: other sockets on this host do not see our frames
                        (CAN_RAW_LOOPBACK 0; recv_own then has no effect) */
  int consume_err;   /* nonzero: error frames are decoded and counted but not
                        returned by canio_sock_recv(); zero: returned flagged
                        CANIO_FLAG_ERR (id = CAN_ERR_* class bits, len 8) */
  int count_fd;      /* nonzero: enable CAN_RAW_FD_FRAMES only so that CAN FD
                        frames reach this socket, where they are counted
                        (rx_fd_rejected) and discarded; never returned */
  int return_fd;     /* nonzero: enable CAN_RAW_FD_FRAMES and return CAN FD
                        frames, flagged CANIO_FLAG_FD (and CANIO_FLAG_BRS /
                        CANIO_FLAG_ESI), with their first 8 data bytes and
                        len = min(FD length, 8), so that the protocol layer
                        rejects and reports them (canio_rx_check: fd).  They
                        count in rx, not in rx_fd_rejected.  Takes precedence
                        over count_fd. */
  int rcvbuf;        /* SO_RCVBUF in bytes (the kernel doubles it); 0: default */
  int sndbuf;        /* SO_SNDBUF in bytes (the kernel doubles it); 0: default */
  uint32_t err_mask; /* CAN_ERR_* classes to receive; 0: all (CAN_ERR_MASK) */
} canio_sock_opts_t;

/* Counters since open (re-opens keep them).  All monotonic. */
typedef struct {
  uint64_t rx;                /* frames returned by canio_sock_recv() or _recv_many() (incl.
                                 own, error) */
  uint64_t rx_own;            /* of rx: own frames (CANIO_FLAG_TX) */
  uint64_t rx_overflow_drops; /* frames the kernel dropped: our receive queue was full */
  uint64_t rx_fd_rejected;    /* CAN FD frames received and discarded (count_fd) */
  uint64_t rx_no_timestamp;   /* frames without a kernel timestamp (t_ns = now_ns) */
  uint64_t rx_errors;         /* recvmsg() failures other than down/gone, short reads */
  uint64_t tx;                /* frames the kernel accepted */
  uint64_t tx_dropped;        /* frames not sent: queue full (ENOBUFS/EAGAIN, send_wait timeout) */
  uint64_t tx_errors;         /* frames not sent for another reason (interface down, ...) */
  uint64_t err_frames;        /* error frames received (consumed or returned) */
  uint64_t err_warning;       /* error frames reporting error-warning (CAN_ERR_CRTL) */
  uint64_t err_passive;       /* error frames reporting error-passive (CAN_ERR_CRTL) */
  uint64_t bus_off;           /* error frames reporting bus-off (CAN_ERR_BUSOFF) */
  uint64_t restarted;         /* error frames reporting restart (CAN_ERR_RESTARTED) */
  uint64_t err_active;        /* error frames reporting back to error-active */
  uint64_t err_bus;           /* bus / protocol errors (CAN_ERR_PROT, CAN_ERR_BUSERROR) */
  uint64_t err_no_ack;        /* no ACK on transmission (CAN_ERR_ACK): nobody listening */
  uint64_t err_ctrl_overflow; /* controller rx/tx buffer overflow (CAN_ERR_CRTL) */
  uint64_t netdown;           /* transitions into CANIO_SOCK_ST_DOWN */
  uint64_t recoveries;        /* transitions out of CANIO_SOCK_ST_DOWN */
  uint64_t reopens;           /* of recoveries: socket re-opened on a re-created interface */
  uint32_t tec, rec;          /* last transmit/receive error counters an error frame carried */
} canio_sock_stats_t;

/* The transport's state.  Caller-owned; treat every field as private and use
 * the functions below.  Copying an open canio_sock_t is not supported. */
typedef struct {
  int fd;
  int ifindex;
  char ifname[CANIO_SOCK_IFNAMSIZ];
  uint32_t ids[CANIO_SOCK_MAX_IDS];
  uint32_t n_ids;
  canio_sock_opts_t opts;
  uint32_t last_dropcnt; /* last SO_RXQ_OVFL value (the kernel's u32 counter) */
  uint8_t bus_state;     /* canio_sock_state_t without DOWN/CLOSED */
  uint8_t link_down;     /* interface down or gone */
  uint8_t reopen;        /* socket must be re-created (interface gone or re-created) */
  uint8_t is_open;
  int last_errno;
  int rx_pending; /* an error canio_sock_recv_many() met after frames: reported next */
  canio_sock_stats_t stats;
  char errmsg[CANIO_SOCK_ERRLEN];
} canio_sock_t;

/* Fills *o with the defaults (all zero).  Never fails. */
void canio_sock_opts_default(canio_sock_opts_t *o);

/* Opens a CAN_RAW socket bound to interface `ifname`, non-blocking.
 * ids/n_ids: standard ids to receive (data and remote frames; extended
 * frames are not received); n_ids 0 receives every frame (ids may be NULL).
 * Error frames arrive whatever the ids (they have their own filter, err_mask).
 * opts: NULL for the defaults; copied (the pointer is not kept), as are
 * ifname and ids.
 * Returns CANIO_SOCK_OK; CANIO_SOCK_EINVAL (NULL s or ifname, empty or too
 * long name, n_ids > CANIO_SOCK_MAX_IDS, an id > 0x7FF); CANIO_SOCK_ENODEV
 * (no interface of that name, or not a CAN interface); CANIO_SOCK_ESOCKET
 * (the kernel has no CAN_RAW, or a setsockopt/bind failed).  On error *s is
 * closed (canio_sock_fd() is -1, close() is a no-op) and canio_sock_errmsg(s)
 * names the interface and the cause.  An interface that exists but is down
 * opens fine in state CANIO_SOCK_ST_DOWN.
 * Allocates nothing; does not block (a few syscalls). */
int canio_sock_open(canio_sock_t *s, const char *ifname, const uint32_t *ids, size_t n_ids,
                    const canio_sock_opts_t *opts);

/* Closes the socket; *s reads as closed afterwards (stats stay readable).
 * Safe on a closed or failed-to-open canio_sock_t and on NULL. */
void canio_sock_close(canio_sock_t *s);

/* Receives at most one frame, without blocking.
 * Returns 1 (a frame in *f), 0 (nothing pending), or negative:
 * CANIO_SOCK_EINVAL (NULL), CANIO_SOCK_ECLOSED (not open / re-open pending:
 * call canio_sock_poll_health()), CANIO_SOCK_ENETDOWN (the interface went down
 * or away: state DOWN, counted; reported once per event, ahead of frames still
 * queued from before it, which later calls return), CANIO_SOCK_EIO (other
 * recvmsg error).  Receiving never ends DOWN (queued frames prove nothing):
 * canio_sock_poll_health() or a successful send does.
 * f->t_ns is the kernel receive time in ns since the epoch (CLOCK_REALTIME);
 * if the kernel attached none, f->t_ns = now_ns (pass 0 if you have none).
 * Error frames update the state and counters and are returned flagged
 * CANIO_FLAG_ERR unless opts.consume_err.  Own frames carry CANIO_FLAG_TX.
 * Consumed frames (error frames with consume_err, CAN FD frames) are skipped:
 * at most 64 per call, after which it returns 0 to bound the work per call.
 * Allocates nothing; never blocks. */
int canio_sock_recv(canio_sock_t *s, canio_frame_t *f, uint64_t now_ns);

/* Receives up to max frames into f[0..], in the order they arrived, without
 * blocking, with as few system calls as possible (recvmmsg, at most
 * CANIO_SOCK_BATCH messages a call; one call when fewer are pending).
 * Every frame gets the checks, flags, timestamp and counters of
 * canio_sock_recv(); consumed frames are skipped as there, at most 64 per
 * call.  Returns the number of frames (0: nothing pending, or max 0), or
 * negative when it took none: the codes of canio_sock_recv()
 * (CANIO_SOCK_EINVAL also for max < 0, or f NULL with max > 0).  An error
 * met after frames were taken (the interface went down meanwhile) is not
 * lost: the frames are returned, and the next receive call reports it.
 * Allocates nothing; never blocks.  Uses about 18 KiB of stack. */
int canio_sock_recv_many(canio_sock_t *s, canio_frame_t *f, int max, uint64_t now_ns);

/* Sends one classic frame (data or remote; CANIO_FLAG_EXT for 29-bit ids;
 * CANIO_FLAG_ERR sends id | CAN_ERR_FLAG: a synthetic error frame, as
 * can-utils' canerrsim does; meant for tests on vcan, where receivers with an
 * error filter get it), without blocking.  f->t_ns and CANIO_FLAG_TX are ignored.
 * Returns CANIO_SOCK_OK; CANIO_SOCK_EINVAL (NULL, len > 8, CANIO_FLAG_FD, id
 * out of range); CANIO_SOCK_EAGAIN (queue full: the frame is dropped and
 * counted in tx_dropped); CANIO_SOCK_ENETDOWN (interface down/gone: counted in
 * tx_errors, state DOWN); CANIO_SOCK_ECLOSED; CANIO_SOCK_EIO.
 * Allocates nothing; never blocks. */
int canio_sock_send(canio_sock_t *s, const canio_frame_t *f);

/* Sends n frames in order with as few system calls as possible
 * (sendmmsg, CANIO_SOCK_BATCH at a time).  Never blocks: frames that do not
 * fit are counted as dropped (tx_dropped) like canio_sock_send().  Returns
 * the number of frames sent (>= 0), or a negative code when none could be
 * sent.  No allocation. */
int canio_sock_send_many(canio_sock_t *s, const canio_frame_t *f, int n);

/* As canio_sock_send(), but while the queue is full waits (poll) for room,
 * at most timeout_ms in total.  Not for the real-time path.
 * Returns as canio_sock_send(), and CANIO_SOCK_ETIMEDOUT when the queue
 * stayed full (the frame then counts in tx_dropped).  Blocks <= timeout_ms. */
int canio_sock_send_wait(canio_sock_t *s, const canio_frame_t *f, int timeout_ms);

/* Checks the interface (two ioctls) and recovers: DOWN -> up when the
 * interface is up again; re-creates the socket when the interface was deleted
 * and re-created (or the socket lost its binding), keeping the fd number.
 * Call it periodically from the loop (e.g. every 100 ms).
 * Returns the state after the check (a canio_sock_state_t, >= 0), or
 * CANIO_SOCK_EINVAL / CANIO_SOCK_ECLOSED (never opened or closed).
 * A failed re-open is not an error: the state stays DOWN and the next call
 * tries again.  Allocates nothing; never blocks (socket(), ioctl(), bind()). */
int canio_sock_poll_health(canio_sock_t *s);

/* Current state (CANIO_SOCK_ST_CLOSED for NULL).  No syscall. */
canio_sock_state_t canio_sock_state(const canio_sock_t *s);

/* Copies the counters into *out.  Never fails on non-NULL arguments. */
void canio_sock_stats(const canio_sock_t *s, canio_sock_stats_t *out);

/* File descriptor for poll() (POLLIN: frames pending; POLLOUT: room to send),
 * or -1 when not open.  Stable across re-opens.  Do not read/close it. */
int canio_sock_fd(const canio_sock_t *s);

/* Last error message (names the interface); "" if none.  Valid until the next
 * call on s.  The errno of the last failed syscall: canio_sock_errno(). */
const char *canio_sock_errmsg(const canio_sock_t *s);
int canio_sock_errno(const canio_sock_t *s);

/* Static description of a CANIO_SOCK_* code (or state name for
 * canio_sock_state_name()).  Never NULL. */
const char *canio_sock_strerror(int rc);
const char *canio_sock_state_name(canio_sock_state_t st);

#ifdef __cplusplus
}
#endif
#endif
