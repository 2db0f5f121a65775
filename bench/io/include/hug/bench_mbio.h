/* The bench as a Modbus TCP and RTU server (bench/io; the
 * register map is bench/io/include/hug/bench_mbio_map.def, documented in bench/MODBUS.md).
 *
 * Threads: one thread serves every TCP client (poll(); frames delimited by
 * the MBAP length field, see bench_mbio_tcp_frame), and one thread the RTU line
 * (bench_mbio_start_rtu), none of them real-time; both check and answer a request
 * the same way.  Reads are answered from the
 * latest state the live feed hands over (mbio_update_*, under a mutex of the
 * non-real-time side).  Writes are checked (address, value range: the
 * Modbus exception otherwise, counted) and queued to the real-time loop
 * through a lock-free ring (bench_mbio_cmd_t): they take effect at its next step.
 * A client that stalls, or sends half a frame, holds only its own slot: a
 * slot is freed after the idle timeout, and a new client takes the slot of
 * the quietest one when all are taken (bench_mbio_start). */
#ifndef HUG_BENCH_MBIO_H
#define HUG_BENCH_MBIO_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "hug/bench_ring.h"
#include "hug/bench_rt.h"

typedef enum {
#define COIL(a, n, d) MBIO_COIL_##n,
#include "hug/bench_mbio_map.def"
  MBIO_N_COILS
} bench_mbio_coil_t;

typedef enum {
#define HREG(a, n, t, s, u, lo, hi, d) MBIO_HREG_##n,
#include "hug/bench_mbio_map.def"
  MBIO_N_HREGS
} bench_mbio_hreg_t;

/* A write, for the real-time loop. */
typedef struct {
  int32_t is_hreg; /* 0 coil, 1 holding register */
  int32_t index;   /* bench_mbio_coil_t or bench_mbio_hreg_t */
  double value;    /* coil 0/1; register: in its unit (mbio_map.def) */
  uint16_t raw;
} bench_mbio_cmd_t;

/* What the register map shows (filled by the non-real-time side). */
typedef struct {
  bench_snapshot_t snap;
  int run_active, paused, check_failed, checks_failed;
  uint64_t overruns, can_tx, can_rx, can_rejected, can_tx_errors;
  uint64_t lat_p50_ns, lat_p99_ns, lat_max_ns;
  uint32_t faults;
  int coil[MBIO_N_COILS];    /* the state of the switches */
  double hreg[MBIO_N_HREGS]; /* holding values, in their units */
} bench_mbio_view_t;

typedef struct {
  uint64_t clients, clients_refused, requests, replies, writes;
  uint64_t ex_function, ex_address, ex_value, malformed;
  uint64_t timeouts;  /* TCP clients dropped after the idle timeout */
  uint64_t displaced; /* TCP clients dropped to make room for a new one */
} bench_mbio_stats_t;

/* At most this many TCP clients at once (bench_mbio_start's max_clients). */
#define MBIO_MAX_CLIENTS 256

typedef struct mbio bench_mbio_t;

/* Listens on host:port (127.0.0.1 by default in the callers; host NULL: no
 * TCP, for a server on RTU only).  At most max_clients (1..MBIO_MAX_CLIENTS;
 * out of range: MBIO_MAX_CLIENTS) TCP clients at once: a new one takes the
 * slot of the client quiet longest -- first of those that never sent a whole
 * frame -- (stats.displaced); a client that sends no whole frame for idle_s
 * seconds (0: no limit) is dropped (stats.timeouts).  `cmds` is the ring to
 * the loop (this side produces).  The initial view gives the holding
 * registers' start values.  Allocates the server (freed by bench_mbio_stop).
 * Returns 0 or -1 with the reason in err (nothing left open). */
int bench_mbio_start(bench_mbio_t **out, const char *host, int port, int max_clients, double idle_s,
                     bench_ring_t *cmds, const bench_mbio_view_t *initial, char *err,
                     size_t errlen);
/* Serves the same map over Modbus RTU on the serial device (baud, parity
 * 'N', 'E' or 'O', 8 data bits, 1 stop bit) as slave `slave` (1..247):
 * requests for other slaves are ignored, broadcast (slave 0) writes applied
 * and not answered.  Once per server.  Returns 0 or -1 with the reason in
 * err (the server goes on as it was). */
int bench_mbio_start_rtu(bench_mbio_t *m, const char *device, int baud, char parity, int slave,
                         char *err, size_t errlen);
/* The protocol address of a coil (is_hreg 0) or holding register by its
 * index; -1 for an index out of range.  Static table: real-time safe. */
int bench_mbio_address(int is_hreg, int index);

/* Checks one request (q[len], the ADU: an hl-byte header -- 7 MBAP bytes
 * on TCP, the slave byte on RTU -- then the PDU) against the map: 0, or the
 * Modbus exception code to answer, or -1 for a frame to drop unanswered:
 * too short to hold a function code, or function code 0 or 0x80..0xFF
 * (the codes of exception responses, never of a request).  For writes it fills cmds[64] (*n_cmds).
 * Reads nothing beyond q[len - 1].  No allocation, no state: the server's request path, exposed for
 * the tests and the fuzz target (tests/fuzz). */
int bench_mbio_check_request(const uint8_t *q, int len, int hl, bench_mbio_cmd_t *cmds,
                             int *n_cmds);

/* TCP: the first frame of the n bytes at b, by its MBAP header.  Returns 0
 * when it has not all come yet; its length (also in *frame_len) for a frame
 * to serve; MBIO_FRAME_BAD_PROTOCOL (a protocol identifier other than 0) or
 * MBIO_FRAME_BAD_PDU (function code 0 or 0x80..0xFF -- exception codes --,
 * or a PDU whose length does not fit its function code) for a frame to
 * drop, *frame_len bytes long; MBIO_FRAME_BAD_LENGTH when the length field
 * is outside 2..254, after which the stream cannot be framed again.  No
 * state, no allocation. */
enum { MBIO_FRAME_BAD_LENGTH = -1, MBIO_FRAME_BAD_PROTOCOL = -2, MBIO_FRAME_BAD_PDU = -3 };
int bench_mbio_tcp_frame(const uint8_t *b, int n, int *frame_len);

/* RTU: the length a request of q's function code must have (0: any other
 * function, or len < 2).  q[len] is what has arrived so far. */
int bench_mbio_rtu_request_length(const uint8_t *q, int len);

/* The latest state (non-real-time threads). */
void bench_mbio_update(bench_mbio_t *m, const bench_mbio_view_t *v);
void bench_mbio_stats(bench_mbio_t *m, bench_mbio_stats_t *out);
int bench_mbio_port(const bench_mbio_t *m); /* the port listened on (useful with port 0) */
void bench_mbio_stop(bench_mbio_t *m);

/* An operator's write as a person reads it, for the record (events.csv's
 * text of an `operator` event: addr is a coil's address, or 1000 + a holding
 * register's; raw the value written): "holding register FAULT_DEPTH_OFFSET =
 * 5.00 m", "coil FAULT_LEAK on".  Cut to fit buf (n bytes).  Returns 0, or
 * -1 for an address the map does not have (buf still says what it was).
 * Static tables, no allocation. */
int bench_mbio_describe_write(int addr, uint16_t raw, char *buf, size_t n);

/* The map, for `hugbench modbus-map`: writes it as CSV or Markdown. */
void bench_mbio_map_write(FILE *f, int markdown);
#endif
