/* The live feed (bench/run): a non-real-time thread that takes
 * what the real-time loop hands over (snapshots, verdicts, status records,
 * all through lock-free rings) and publishes it on DDS (hug/ddspub.h).
 * When DDS cannot start, the run goes on without it. */
#ifndef HUG_BENCH_LIVE_H
#define HUG_BENCH_LIVE_H

#include <pthread.h>
#include <stdatomic.h>

#include "hug/bench_rt.h"
#include "hug/ddspub.h"
#include "hug/bench_mbio.h"
#include "hug/canio_ctl.h"

/* A status record, made by the clock (real-time thread) every 0.5 s of
 * simulated time and at the end. */
typedef struct {
  double t;
  int32_t run_state; /* 1 running, 2 paused, 3 ended, 4 aborted */
  uint32_t faults;   /* bit per active fault kind */
  uint32_t fault_on; /* bit per fault index (< BENCH_MAX_FAULTS) in [start, end) */
  uint64_t cycles, cycles_late, can_tx, can_rx, can_rejected, can_tx_errors, overruns, dropped;
  uint64_t lat_p50_ns, lat_p99_ns, lat_max_ns; /* real time only */
  uint32_t checks, passed, failed, pending;
} bench_live_status_t;

typedef struct {
  ddspub_t *pub;    /* NULL: no DDS (the thread may still feed Modbus) */
  bench_mbio_t *mb; /* NULL: no Modbus server */
  pthread_t thread;
  atomic_int stop;
  int started;
  bench_ring_t *snaps, *verdicts, *status;
  /* identity, for every sample */
  char run_id[96], scenario_id[64], scenario_title[160], clock[16], ifname[32];
  double duration, step;
  double start_time; /* wall clock, s since the epoch (UTC): the time in run_id */
  const scn_scenario_t *scn;
  const bench_fault_t *faults; /* only kind and label are read: the clock writes the
                                * times (fault_on in the status says which are on) */
  int n_faults;
  uint64_t published, errors;
  bench_snapshot_t last_snap; /* the latest, for Modbus */
  bench_live_status_t last_status;
  bench_mbio_view_t mb_view; /* the live thread's: the view it gives the Modbus server */
  /* the CAN controller (hug/canio_ctl.h): ctl.kind CANIO_CTL_NONE on the
   * in-process bus; a controller is read again by the thread about once a
   * second of wall time (netlink: never in the real-time loop) */
  canio_ctl_info_t ctl;
  char ctl_ifname[32];
  uint64_t ctl_next_ns;
  /* the standard ROS 2 messages (hug/ddspub.h): the sensor sample counts
   * last published (a sample goes out once), the sensors' variances per
   * axis (rad^2, (rad/s)^2, (m/s^2)^2, Pa^2, m^2) */
  uint32_t ros2_imu_n, ros2_depth_n, ros2_gps_n;
  double var_att, var_rate, var_accel, var_pressure, var_position;
} bench_live_t;

/* Opens DDS (o not NULL) and starts the thread (which also feeds l->mb when
 * set).  Returns 0, or -1 with the reason in err: DDS did not start (the
 * thread then runs for Modbus only if l->mb is set; l->pub is NULL). */
int bench_live_start(bench_live_t *l, const ddspub_opts_t *o, char *err, size_t errlen);
/* Stops the thread, publishes what is left and then `last` (the final
 * status; may be NULL), waits (at most 1 s) for the readers to acknowledge
 * the status and verdicts, closes DDS. */
void bench_live_stop(bench_live_t *l, const bench_live_status_t *last);

/* Fills a status record from the loop (real-time safe). */
void bench_live_status_fill(bench_live_status_t *st, const bench_rt_t *rt,
                            const bench_rt_latency_t *lat, int run_state);

#endif
