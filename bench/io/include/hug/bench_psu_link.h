/* The bench power supply in a run (bench/io): the scenario's
 * instruments.power_supply driven through the Modbus client of
 * hug/bench_psu.h.
 *
 * The real-time loop never talks to the supply.  It queues requests
 * (psu_req_t) on a lock-free ring and takes the results (psu_res_t) from
 * another; whoever serves the link does the blocking Modbus calls:
 *  - realtime clock: a thread of its own (bench_psu_link_start());
 *  - lockstep clock: the clock itself, between two steps
 *    (bench_psu_link_service()), so that a request queued at one step is
 *    carried out before the next and the run stays deterministic: the
 *    simulated time waits for the supply, as it waits for the controller.
 * Everything is allocated by the caller (the struct holds its rings). */
#ifndef HUG_BENCH_PSU_LINK_H
#define HUG_BENCH_PSU_LINK_H

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>

#include "hug/bench_psu.h"
#include "hug/bench_ring.h"
#include "hug/scn_model.h"

/* The operations (bench_psu_desc_op_t of hug/bench_psu.h, as events.csv numbers
 * them). */
#define PSU_OP_OUTPUT MBIO_PSU_OP_OUTPUT
#define PSU_OP_VOLTAGE MBIO_PSU_OP_VOLTAGE
#define PSU_OP_CURRENT_LIMIT MBIO_PSU_OP_CURRENT_LIMIT
#define PSU_OP_READ MBIO_PSU_OP_READ

typedef struct {
  int32_t op;
  double value;
} psu_req_t;

typedef struct {
  int32_t op, rc; /* rc: MBIO_PSU_OK or an MBIO_PSU_E* code */
  double value;   /* the request's value */
  double v, a;    /* PSU_OP_READ: measured V and A */
  int32_t out;    /* PSU_OP_READ: the output state */
} psu_res_t;

#define PSU_LINK_RING 64

typedef struct {
  bench_psu_t psu;
  bench_ring_t req, res;
  psu_req_t req_buf[PSU_LINK_RING];
  psu_res_t res_buf[PSU_LINK_RING];
  pthread_t thread;
  int threaded;
  atomic_int stop;
  uint64_t served, lost_results; /* requests carried out; results the ring had no room for */
} bench_psu_link_t;

/* Loads the description (desc_path), connects, and brings the supply to
 * the scenario's start: current limit, voltage, output on; then reads it
 * once into *first.  Blocking; before the loop.  Returns 0, or -1 with one
 * line in err naming the supply, what failed and where (the supply is then
 * closed). */
int bench_psu_link_open(bench_psu_link_t *l, const char *desc_path, const scn_psu_t *cfg,
                        psu_res_t *first, char *err, size_t errlen);

/* Starts the thread that serves the link (realtime clock).  Returns 0 or -1. */
int bench_psu_link_start(bench_psu_link_t *l);

/* Carries out every queued request now (lockstep clock; the caller's
 * thread blocks on the supply).  Returns how many. */
int bench_psu_link_service(bench_psu_link_t *l);

/* Stops the thread (if any) after what is queued, switches the output off
 * (the board is left unpowered, as a bench leaves it), closes.  Returns
 * the result of switching off (MBIO_PSU_OK or an error code). */
int bench_psu_link_close(bench_psu_link_t *l);

#endif
