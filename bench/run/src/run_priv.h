/* The run object and its stages (bench/run private).  A run (bench_session_t) is
 * allocated once by session() and passed to every stage; everything the
 * loops touch lives in it or in storage it allocated at set-up, so the
 * loops never allocate.  The stages, in order (session.c):
 *   bench_session_setup            vehicle and model, loop core, faults, timeline (setup.c)
 *   bench_session_open             rings, run directory, bus, supply, writer (open.c)
 *   bench_session_open_modbus      the Modbus server (devices.c)
 *   bench_session_open_feed        the live feed on DDS (open.c)
 *   bench_session_record_start     copies, run.json as incomplete (rundir.c)
 *   bench_session_start_controller (controller.c)
 *   bench_session_loop_lockstep / bench_session_loop_realtime (loop_lockstep.c, loop_realtime.c)
 *   bench_session_stop             controller, supply, checks, feed, Modbus, writer, bus (stop.c)
 *   bench_session_record_end       run.json, verdicts.json (rundir.c)
 *   bench_session_summary          summary.txt and the console (summary.c) */
#ifndef HUG_RUN_PRIV_H
#define HUG_RUN_PRIV_H

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <sys/types.h>
#include <time.h>

#include "hug/bench_live.h"
#include "hug/bench_mbio.h"
#include "hug/bench_psu_link.h"
#include "hug/bench_record.h"
#include "hug/bench_session.h"
#include "hug/bench_writer.h"
#include "hug/canio_ctl.h"
#include "hug/canio_socket.h"
#include <stdio.h>

/* The vehicle of a run: its parameters, the water and the model. */
typedef struct {
  plant_params_t params;
  plant_env_t env;
  plant_model_t model;
  bench_vehicle_info_t info;
} bench_session_vehicle_t;

/* The in-process bus (lockstep): two frame queues, bench <-> controller,
 * and the link state (bus.c). */
#define MEMQ 4096
typedef struct {
  canio_frame_t f[MEMQ];
  unsigned head, tail; /* head: next to pop; tail: next free */
} memq_t;

typedef struct {
  memq_t to_ctl, to_bench;
  int link_up;
  uint64_t overflow, dropped_down;
} membus_t;

static inline int ses_memq_push(memq_t *q, const canio_frame_t *f) {
  if (q->tail - q->head == MEMQ) return -1;
  q->f[q->tail++ % MEMQ] = *f;
  return 0;
}

static inline int ses_memq_pop(memq_t *q, canio_frame_t *f) {
  if (q->head == q->tail) return 0;
  *f = q->f[q->head++ % MEMQ];
  return 1;
}

#define TL_MAX_FAULTS 4 /* bench faults per timeline fault */

/* A timeline event as the run carries it out (timeline.c). */
typedef struct {
  int n;
  int idx[TL_MAX_FAULTS];            /* rt fault indices (fault_on) */
  int on_event;                      /* fault_off: the timeline event whose faults it ends, -1 */
  double duration;                   /* fault_on: > 0 ends it after this long */
  double mission[CANIO_MAX_SIGNALS]; /* mission: MISSION_CMD values */
  int done;
  /* power supply: what a power cycle or a brown-out puts back, and when */
  double restore_at;    /* s; 0: nothing to put back */
  int restore_op;       /* psu_op_t */
  double restore_value; /* NAN: the voltage setpoint in force then */
} tl_item_t;

/* Ring sizes (elements), allocated in bench_session_open / bench_session_open_feed /
 * bench_session_open_modbus, before the loop. */
#define SES_RING_SNAPS 4096
#define SES_RING_FRAMES (1u << 16)
#define SES_RING_EVENTS 4096
#define SES_FEED_SNAPS 4096
#define SES_FEED_VERDICTS 128
#define SES_FEED_STATUS 64
#define SES_MB_CMDS 256

typedef struct {
  const bench_session_opts_t *o;
  const _Atomic int *stop; /* the run's stop token: o->stop, or stop_none */
  _Atomic int stop_none;   /* 0 for ever: the token of a run given none */
  char err[SES_ERR_MAX];   /* the error that ends the run (bench_session_fail), for the caller */
  /* the vehicle and the sensors (the loop core points at them) */
  bench_session_vehicle_t v;
  plant_sensor_params_t sp;
  bench_rt_t rt;
  bench_eval_t eval;
  tl_item_t tl[SCN_MAX_EVENTS];
  canio_sock_t sock;
  membus_t mem;
  /* the record: the rings the loop fills, the writer that drains them */
  bench_ring_t snaps, frames, events;
  void *snaps_buf, *frames_buf, *events_buf;
  bench_writer_t w;
  bench_record_info_t ri;
  char rec_err[256];
  int lock_fd;           /* the run directory's lock (bench_session_lock_dir), -1: none */
  int rec_failed;        /* a record file could not be written (in full): SES_ERECORD */
  char scn_buf[1 << 20]; /* the scenario file as copied, for its hash */
  /* in-process controller */
  refctl_t ctl;
  canio_frame_t ctl_buf[512];
  int ctl_nbuf;
  uint64_t ctl_dropped, ctl_hb_rejected;
  int ctl_ended;
  /* controller process */
  pid_t pid;
  pthread_t
      ctl_thread; /* the thread that started the controller (bench_session_start_controller) */
  int pid_stopped, ctl_silenced;
  int ctl_hung; /* controller_hang: stopped, and the bench is not told */
  /* the real-time clock: a restart is forked by the thread that started
   * the controller (bench_session_loop_realtime), so that it dies with the bench too */
  int spawn_fd;          /* write end: one byte asks for a start; -1: fork here */
  int spawn_pending;     /* asked, not yet picked up */
  _Atomic pid_t spawned; /* 0: none yet; the new controller's pid (or -1) */
  int hello_pending;     /* lockstep: the controller is new (the run's start, a restart, a
                            board powered again): the next wait is the start handshake */
  int cstatus, cstop;    /* how it ended (bench_session_stop) */
  int link_is_up, link_errors;
  bench_rt_latency_t lat;
  int rc; /* SES_OK, or the SES_E* code the run ends with */
  char warn[512];
  uint64_t next_progress;
  /* the live feed */
  bench_live_t live;
  bench_ring_t feed, feed_verdicts, feed_status;
  void *feed_buf, *feed_verdicts_buf, *feed_status_buf;
  double next_status;
  /* the Modbus server */
  bench_mbio_t *mb;
  bench_ring_t mb_cmds;
  void *mb_cmds_buf;
  int mb_fault[MBIO_N_COILS][TL_MAX_FAULTS]; /* rt fault indices of each fault coil */
  int mb_nfault[MBIO_N_COILS];
  bench_mbio_stats_t mb_stats;
  int op_stop;           /* the operator stopped the run (STOP coil) */
  int paused;            /* the operator paused the run (PAUSE coil) */
  uint64_t paused_ns;    /* wall time spent paused */
  uint64_t writer_waits; /* lockstep: cycles that waited for the writer to drain a ring */
  unsigned pauses;
  double mb_current[2]; /* current speed (m/s) and direction (deg) as written */
  /* the bench power supply (instruments.power_supply) */
  bench_psu_link_t psu;
  int psu_on;           /* the link is up */
  double psu_next_read; /* s */
  double psu_vset;      /* V: the setpoint the scenario set last (not a brown-out's) */
  int psu_pending;      /* readings queued and not answered yet */
  uint64_t psu_skipped, psu_dropped, psu_errors; /* readings skipped (one pending), requests
                                                    the ring had no room for, failures */
  int board_off;                                 /* the board under test is unpowered */
  int ctl_down;                   /* the simulated controller is down (unpowered or crashed) */
  unsigned board_offs, ctl_boots; /* power losses; controller (re)starts after one */
  int ctl_started;                /* the controller process was started once */
  /* the end of the run */
  int ended;              /* the run ends early: S->rc and end_msg say why */
  const char *end_reason; /* "controller_stopped_answering", "controller_exited",
                             "second_sender", "not_real_time"; NULL: none */
  char end_msg[1024];
  int not_rt; /* ended is set, the reason "not_real_time": the run went to its end all the
                 same (its controller and feed are told it ended, not that it was cut short) */
  canio_sock_stats_t ss;
  /* the CAN controller behind the interface (canctl.c): at the start (after
   * --bitrate set it) and at the end */
  canio_ctl_info_t can_start, can_end;
  int can_set; /* --bitrate had to set the bitrate or restart-ms */
  int failed;  /* checks that did not pass */
  int verdict; /* 0 pass, 1 fail, 2 error */
} bench_session_t;

static inline uint64_t mono_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

/* ---- session.c ---- */
/* The run's stop token was set (its value: the signal that asked, or 0). */
static inline int ses_stop_signal(const bench_session_t *S) {
  return atomic_load_explicit(S->stop, memory_order_relaxed);
}
static inline int ses_stopping(const bench_session_t *S) {
  return ses_stop_signal(S) != 0;
}
/* A line to the caller's log (o->log; nothing when NULL), formatted. */
void bench_session_log(const bench_session_t *S, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* The error that ends the run, formatted into S->err (the first one
 * stands); returns code. */
int bench_session_fail(bench_session_t *S, int code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* ---- the stages ---- */
int bench_session_setup(bench_session_t *S);
int bench_session_open(bench_session_t *S);
void bench_session_open_modbus(bench_session_t *S);
void bench_session_open_feed(bench_session_t *S);
void bench_session_record_start(bench_session_t *S);
void bench_session_start_controller(bench_session_t *S);
void bench_session_loop_lockstep(bench_session_t *S);
void bench_session_loop_realtime(bench_session_t *S);
void bench_session_judge_realtime(bench_session_t *S); /* loop_realtime.c: after the loop */
void bench_session_stop(bench_session_t *S);
void bench_session_record_end(bench_session_t *S);
void bench_session_summary(bench_session_t *S);

/* ---- canctl.c: the CAN controller, outside the loop ---- */
int bench_session_canctl_open(
    bench_session_t *S); /* before the socket: SES_OK or SES_ECAN (bench_session_fail) */
void bench_session_canctl_end(bench_session_t *S);
void bench_session_canctl_summary(FILE *f, const bench_session_t *S);

/* ---- bus.c ---- */
bench_bus_t bench_session_bus(bench_session_t *S);
int bench_session_link_set(int fd, const char *ifname, int up);

/* ---- controller.c ---- */
pid_t bench_session_controller_spawn(bench_session_t *S);
void bench_session_controller_restart(bench_session_t *S);
void bench_session_controller_serve(bench_session_t *S, int fd);
int bench_session_controller_reap(pid_t pid, int *status);
int bench_session_controller_check(bench_session_t *S);
void bench_session_inproc_cycle(bench_session_t *S, int silenced);
void bench_session_ctl_power(bench_session_t *S);

/* ---- timeline.c ---- */
int bench_session_tl_setup(bench_session_t *S, const char *path, char *err, size_t errlen);
void bench_session_tl_after_step(bench_session_t *S);
void bench_session_push_status(bench_session_t *S, int run_state);
int bench_session_msg_find(const char *name);
int bench_session_sig_find(int msg, const char *name);

/* ---- devices.c: the supply and the Modbus server ---- */
void bench_session_psu_board(bench_session_t *S);
void bench_session_psu_after_step(bench_session_t *S);
void bench_session_psu_act(bench_session_t *S, int op, double value);
void bench_session_mb_apply(bench_session_t *S, const bench_mbio_cmd_t *c);
int bench_session_open_psu(bench_session_t *S, char *err, size_t errlen);
void bench_session_close_psu(bench_session_t *S);

/* ---- clock.c: what both clocks share ---- */
void bench_session_end(bench_session_t *S, int rc, const char *reason, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
int bench_session_bus_check(bench_session_t *S);
int bench_session_excused(const bench_session_t *S);
void bench_session_hold(bench_session_t *S);
void bench_session_clock_devices(bench_session_t *S);
void bench_session_clock_progress(bench_session_t *S);
int bench_session_mission_done(const bench_rt_t *rt);

#endif
