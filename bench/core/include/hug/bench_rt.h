/*
 * hug/bench_rt.h - the bench's real-time core: one step of the HIL loop.
 *
 * Each step (period `step`, 1 ms by default):
 *   1. drain the bus (non-blocking): check identifiers, lengths, counters and
 *      CRCs (canio_rx_check), update the latest actuator commands and the
 *      controller-heartbeat watchdog;
 *   2. watchdog: when the controller's heartbeat has been silent for longer
 *      than its timeout (simulated time), record the event and apply the
 *      safe action (hold the last commands, or actuators to neutral);
 *   3. step the plant with the commands (converted to SI here, the one
 *      plant<->bus mapping);
 *   4. sample the sensors that are due, encode them, and send them when their
 *      latency has passed;
 *   5. hand a snapshot and the frames to the non-real-time writer through
 *      lock-free rings.
 * bench_rt_step() never allocates, never blocks, and does no file I/O; the
 * bus callbacks it is given must not block either.
 *
 * The clock lives outside, in bench/run (the run's loops): real time (absolute
 * periodic wake-ups) or lockstep (a control cycle at a time, paced by the
 * controller's answers, see bench_rt_cycle_*).
 *
 * Commands in real time are applied as they arrive.  In lockstep every
 * answer belongs to a cycle: the commands received (BE_CMD, MS_CMD,
 * RUDDER_CMD, THRUSTER_CMD) are held as pending until a CTRL_HEARTBEAT
 * closes the answer; when its SIM_TIME_ECHO is the SIM_TIME of the latest
 * BENCH_HEARTBEAT sent (and that heartbeat was not answered yet), the
 * pending commands and the heartbeat's MODE/STATE/FAULTS are applied and
 * the cycle is complete; otherwise it is a stale answer: counted, its
 * commands dropped, nothing applied.  Every frame goes through
 * canio_rx_check in the order received all the same.
 */
#ifndef HUG_BENCH_RT_H
#define HUG_BENCH_RT_H

#include <stdint.h>

#include "hug/bench_eval.h"
#include "hug/bench_fault.h"
#include "hug/bench_ring.h"
#include "hug/can_io.h"
#include "hug/plant.h"
#include "hug/plant_sensors.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The bus, as the loop sees it.  send: 0, or < 0 (not sent: counted).
 * recv: 1 frame, 0 none, < 0 error.  None of them may block. */
/* what bench_rt_step schedules by whole steps (bench_rt_t.due) */
enum {
  BENCH_DUE_IMU,
  BENCH_DUE_DEPTH,
  BENCH_DUE_DVL,
  BENCH_DUE_GPS,
  BENCH_DUE_CTL,
  BENCH_DUE_BATTERY,
  BENCH_DUE_LEAK,
  BENCH_DUE_TELEMETRY,
  BENCH_DUE_FEED,
  BENCH_DUE_COUNT
};

typedef struct {
  int (*send)(void *ctx, const canio_frame_t *f);
  int (*recv)(void *ctx, canio_frame_t *f);
  void *ctx;
  /* optional: sends n frames in order, returns how many were sent */
  int (*send_many)(void *ctx, const canio_frame_t *f, int n);
  /* optional: receives up to max frames into f[0..] in order, returns how
   * many (0 none), < 0 on error; used instead of recv when given */
  int (*recv_many)(void *ctx, canio_frame_t *f, int max);
} bench_bus_t;

typedef enum { BENCH_SAFE_HOLD = 0, BENCH_SAFE_NEUTRAL = 1 } bench_safe_action_t;

/* The bench's events, BENCH_EV_RUN_START (1) ... : their table,
 * hug/bench_events.def, says what a and b of each hold. */
typedef enum {
  BENCH_EV_NONE = 0, /* no event: the kinds start at 1 */
#define EVENT(id, name, needs, text) BENCH_EV_##id,
#include "hug/bench_events.def"
  BENCH_EV_COUNT
} bench_event_kind_t;

#define BENCH_REJECT_EVENT_PERIOD 1.0 /* s of simulated time */

/* The events.csv name of an event kind ("run_start", ..., "env"), "unknown"
 * for another number; its fixed text, or NULL when the writer composes it
 * (and for another number).  Static strings. */
const char *bench_rt_event_name(int kind);
const char *bench_rt_event_text(int kind);

typedef struct {
  double t;     /* simulated time, s */
  int32_t kind; /* bench_event_kind_t */
  int32_t a, b; /* details */
} bench_event_t;

/* What the controller commanded, in CAN units (as received). */
typedef struct {
  double ballast_cc, rate_limit_cc_s, shifter_mm, rudder_deg, rpm;
  int mode, state, faults;
  double t_hb; /* simulated time of the last controller heartbeat */
  int have_hb;
  uint32_t seen; /* bit per command message received in this cycle (lockstep:
                    applied with the cycle's answer) */
} bench_commands_t;

/* Lockstep: the commands received since the last CTRL_HEARTBEAT, not yet
 * applied (CAN units). */
typedef struct {
  double ballast_cc, rate_limit_cc_s, shifter_mm, rudder_deg, rpm;
  uint32_t seen; /* bit per command message held */
} bench_pending_cmd_t;

/* One frame the bench received, for the message of a controller that
 * stopped answering. */
typedef struct {
  uint32_t id;
  uint8_t flags;
  uint64_t t_ns; /* the transport's receive time (CLOCK_REALTIME), 0 on the in-process bus */
  double t_sim;  /* simulated time when it was taken */
} bench_rx_note_t;
#define BENCH_RX_NOTES 5

/* One telemetry record (truth, sensors as sent, commands as received). */
typedef struct {
  double t;
  double pos[3], roll, pitch, yaw;
  double nu[6]; /* over ground */
  double speed, alpha, path_angle, horizontal, vertical, altitude, submerged;
  double ballast, shifter, rudder, rpm;    /* actuator positions, SI */
  double imu_roll, imu_pitch, imu_heading; /* sensors as sent (CAN units) */
  double imu_rate[3], imu_accel[3];
  double depth_sensor, pressure_kpa, temperature;
  int32_t dvl_valid, gps_fix, leak, watchdog;
  uint32_t faults; /* bit k: a fault of kind k (bench_fault_kind_t) is active */
  double dvl_vel[3], dvl_alt, gps_lat, gps_lon;
  double battery_v, battery_a, battery_wh;
  bench_commands_t cmd;
  /* the bench power supply as last read (NaN: no supply) */
  double psu_v, psu_a;
  int32_t psu_output, board_power;
  /* each sensor's latest sample as sent: its simulated time (s) and how
   * many it has sent, so that the live feed publishes a sample once
   * (IMU: IMU_ATTITUDE; depth: DEPTH; GPS: GPS_LAT) */
  double imu_t, depth_t, gps_t;
  uint32_t imu_n, depth_n, gps_n;
} bench_snapshot_t;

/* The telemetry signals (the columns of telemetry.csv, in the order of
 * their table, hug/rpt_signals.def): BENCH_SIG_<name> is a column's index
 * (BENCH_SIG_depth_m), BENCH_N_SIGNALS their number.
 * bench_eval_snapshot_values() writes BENCH_N_SIGNALS values, each in its
 * column's unit, into v; bench_rt_signal_precision() gives the decimal places
 * the writer prints (3 for an index out of range).  No allocation. */
enum {
#define SIGNAL(name, unit, precision, source, expression) BENCH_SIG_##name,
#include "hug/rpt_signals.def"
  BENCH_N_SIGNALS
};
void bench_eval_snapshot_values(const bench_snapshot_t *s, double *v);
int bench_rt_signal_precision(int i);
/* A heading (rad, in [0, 2 pi)) in degrees as telemetry writes it: in
 * [0, 360) at the yaw_deg column's precision (one that would print as
 * 360 is 0). */
double bench_rt_heading_deg(double yaw);

/* A check's verdict as it fell, for the live feed (DDS). */
typedef struct {
  double t;       /* simulated time of the announcement */
  int32_t index;  /* the check */
  int32_t result; /* 0 fail, 1 pass, 2 not evaluated */
  scn_verdict_t v;
} bench_verdict_msg_t;

/* Wake-latency histogram, as cyclictest keeps it. */
#define BENCH_LAT_BINS 10000 /* 1 us bins up to 10 ms */
#define BENCH_LAT_COARSE 990 /* then 1 ms bins up to 1 s; beyond: overflow */
typedef struct {
  uint64_t bins[BENCH_LAT_BINS];
  uint64_t coarse[BENCH_LAT_COARSE];
  uint64_t overflow, count, overruns;
  uint64_t sum_ns, max_ns, min_ns;
} bench_rt_latency_t;

void bench_rt_latency_reset(bench_rt_latency_t *h);
void bench_rt_latency_add(bench_rt_latency_t *h, uint64_t ns);
/* Latency (ns, bin resolution) below which a fraction q of the wake-ups lie. */
uint64_t bench_rt_latency_quantile(const bench_rt_latency_t *h, double q);

/* How far a real-time run's loop may fall behind and still be real time
 * (hugbench run --max-overruns / --max-latency, a scenario's `realtime`).
 * An overrun is a step that ended more than one step period after the
 * wake-up it was due at; the wake latency is how late the loop woke. */
typedef struct {
  double overruns;    /* the most overruns: a count, or (percent) a percentage of the wake-ups */
  int percent;        /* 1: overruns is a percentage in [0, 100] */
  double max_latency; /* s: the latest wake-up; <= 0: the control period */
} bench_rt_limits_t;
/* 1 % of the wake-ups; no wake-up later than the control period. */
#define BENCH_RT_LIMITS_DEFAULT ((bench_rt_limits_t){1.0, 1, 0.0})

/* Parses an overrun limit: a count ("10") or a percentage of the wake-ups
 * ("0.5%").  Returns 0 and sets lim->overruns and lim->percent, or -1 with a
 * message in err (lim unchanged).  No allocation. */
int bench_rt_limits_parse_overruns(const char *s, bench_rt_limits_t *lim, char *err, size_t errlen);

/* Writes the overrun limit as it was given ("1%", "10") into buf. */
void bench_rt_limits_overruns_str(const bench_rt_limits_t *lim, char *buf, size_t n);

/* The overruns a run of h->count wake-ups may have under lim. */
uint64_t bench_rt_limits_overruns_allowed(const bench_rt_limits_t *lim, uint64_t wakeups);

/* The latency limit in s (lim->max_latency, or the control period). */
double bench_rt_limits_latency(const bench_rt_limits_t *lim, double control_period);

/* Judges a real-time run's loop: returns 1 when it fell behind -- more
 * overruns than the limit allows, or a wake-up later than the latency limit
 * -- with why in why ("the loop fell behind: ..."), 0 when it kept time (why
 * ""), also when there was no wake-up.  Pure: no allocation, no clock. */
int bench_rt_judge(const bench_rt_latency_t *h, const bench_rt_limits_t *lim, double control_period,
                   char *why, size_t n);

typedef struct {
  double step;           /* s */
  double control_period; /* s: the controller's cycle (lockstep pacing, heartbeat) */
  double hb_timeout;     /* s of simulated time */
  bench_safe_action_t safe_action;
  double telemetry_period; /* s between snapshots */
  uint64_t seed;
  int batch_cycle;       /* 1: frames go out together at the end of the control
                            cycle (lockstep: fewer system calls, the same
                            frames in the same order); 0: at the end of
                            each step */
  int hold_cycle;        /* 1 (with batch_cycle): the frames that end a control
                            cycle wait for bench_rt_flush(), so that the clock
                            can stop or kill the controller before that
                            cycle's heartbeat reaches it */
  int lockstep;          /* 1: the lockstep clock: BENCH_HEARTBEAT carries the clock and
                            still goes out while the bench node is silenced or bus-off
                            (else the controller could not step at all) */
  int drain_in_step;     /* 1: drain the bus every step (real time); 0: the
                            clock drains it (lockstep: the controller only
                            answers the cycle's heartbeat, so frames arrive
                            while the clock waits, and a receive call per
                            step would only cost time) */
  int trace_sim_time;    /* 1: frames handed to the trace are stamped with the
                            simulated time (the time of the step that sent or
                            took them), so trace.log replays at the simulated
                            pace; 0: with the wall clock (send time, or the
                            kernel's receive time) */
  int start_over_ground; /* 0: the vehicle starts at rest in the water, drifting
                            with the current at its depth (plant_state_with_water);
                            1: at rest over the ground (in a current, the water
                            then hits it at once) */
} bench_rt_config_t;

#define BENCH_TX_QUEUE 64
#define BENCH_DIVE_DEPTH 1.0 /* m: deeper than this is a dive; the next GPS fix is "surfaced" */
#define BENCH_OUTBOX 512
#define BENCH_RX_BATCH 64 /* frames asked of the bus's recv_many at a time */

typedef struct {
  canio_frame_t f;
  double due; /* simulated time at which it goes on the bus */
} bench_pending_t;

typedef struct {
  uint64_t steps, frames_tx, frames_rx, tx_errors, cycles;
  uint64_t cycles_late;   /* lockstep: answers without the full command set (BENCH_EV_CYCLE_LATE) */
  uint64_t stale_answers; /* lockstep: CTRL_HEARTBEATs whose echo was not the latest
                             BENCH_HEARTBEAT's SIM_TIME, or that answered it twice */
  uint64_t foreign_frames; /* frames with an identifier of the bench node: a second sender */
  uint64_t tx_queue_full;
  uint64_t snapshots_dropped, frames_dropped, events_dropped;
  uint64_t flood_frames, error_frames_sent, env_changes, env_errors;
  uint64_t reject_events_suppressed; /* rejected frames not given an event (rate limit) */
} bench_rt_counters_t;

typedef struct {
  bench_rt_config_t cfg;
  const plant_model_t *model; /* = &live */
  plant_model_t live;         /* the model in use: the environment may change in the run */
  plant_env_t base_env;       /* the environment without environment faults */
  const plant_sensor_params_t *sp;
  plant_state_t state;
  plant_sensors_t sensors;
  plant_outputs_t out;
  bench_commands_t cmd;
  plant_cmd_t plant_cmd;
  canio_rx_t rx;
  canio_tx_t tx;
  bench_bus_t bus;
  int watchdog_tripped;
  int leak;       /* leak alarm state (set by a fault) */
  double leak_at; /* simulated time at which a leak starts; < 0 never */
  double reject_event_next[CANIO_MSG_COUNT + 1]; /* rate limit of BENCH_EV_RX_REJECT, per
                                                    message (the last: unknown ids) */
  int surfaced; /* the GPS has a fix (the antenna is out of the water) */
  int dived;    /* deeper than BENCH_DIVE_DEPTH since the last "surfaced" */
  /* sensor schedule: which steps are due (bench_rt_step), each a period
   * in whole steps and its next step, recomputed when the period changes */
  struct bench_due {
    double period, step;
    uint64_t n, next;
  } due[BENCH_DUE_COUNT];
  uint64_t ctl_steps;            /* steps a control cycle (cfg.control_period / cfg.step) */
  plant_step_cache_t step_cache; /* what plant_step_cached keeps between steps */
  double next_imu, next_depth, next_dvl, next_gps, next_battery, next_hb, next_status;
  double next_leak, next_snapshot, last_imu, last_battery;
  bench_snapshot_t snap; /* latest values as sent */
  bench_pending_t pending[BENCH_TX_QUEUE];
  int n_pending;
  canio_frame_t outbox[BENCH_OUTBOX]; /* frames due, not yet handed to the bus */
  int n_outbox;
  canio_frame_t inbox[BENCH_RX_BATCH]; /* frames taken from the bus's recv_many */
  int run_state;                       /* BENCH_HEARTBEAT.RUN_STATE */
  int started;                         /* run_start recorded (the first step, or the handshake) */
  /* lockstep: the answer of the latest BENCH_HEARTBEAT */
  uint32_t echo_want;  /* its SIM_TIME, ms (the raw SIM_TIME_ECHO that answers it) */
  int answer_open;     /* its answer may still be taken */
  canio_frame_t hello; /* the handshake's waiting heartbeat, resent as it is */
  int answered;        /* ... and was */
  int want_full;       /* a running cycle's heartbeat: its answer should carry the
                          four commands (a waiting or paused one needs none) */
  bench_pending_cmd_t pend;
  /* the latest frames received (ring), and the first foreign one */
  bench_rx_note_t rx_notes[BENCH_RX_NOTES];
  unsigned n_rx_notes; /* frames noted in all */
  uint32_t foreign_id;
  double foreign_t;
  /* outputs to the writer (may be NULL) */
  bench_ring_t *snapshots, *frames, *events;
  bench_rt_counters_t counters;
  double wd_trip_time;  /* simulated time the watchdog last tripped, or -1 */
  double wd_first_trip; /* simulated time it first tripped, or -1 */
  unsigned wd_trips;    /* times it tripped */
  double wd_tripped_s;  /* simulated time spent tripped, trips that cleared
                           (bench_rt_watchdog_tripped_s() adds a trip still on) */
  /* faults */
  bench_fault_t faults[BENCH_MAX_FAULTS];
  int n_faults;
  plant_rng_t fault_rng;
  uint64_t frames_faulted; /* frames dropped, corrupted or duplicated by faults */
  canio_tx_t flood_tx;     /* the flood's own encoder (a rogue sender's counters) */
  int link_want;           /* 1 up, 0 down (LINK_DOWN fault): the clock applies it */
  double rpm_limit;        /* |thruster rpm| commanded is clamped to it (operator) */
  /* the bench power supply, written by the clock's side (NaN V and A and
   * output 0 without one; board_power 1 unless the supply cut it) */
  double psu_v, psu_a;
  int psu_output, board_power;
  /* scenario evaluation (optional): checks and timeline conditions */
  bench_eval_t *eval;
  /* the live feed (optional, non-real-time readers): snapshots every
   * feed_period of simulated time and every verdict as it falls */
  bench_ring_t *feed, *feed_verdicts;
  double feed_period; /* s: a snapshot every round(feed_period / step) steps */
  uint64_t feed_dropped;
  int fired[SCN_MAX_EVENTS]; /* timeline events whose condition held, for the clock */
  int n_fired;
  /* summary */
  double max_depth, energy_start;
} bench_rt_t;

/* Sets up the loop: the vehicle at `depth` at rest with the given ballast
 * and shifter, sensors seeded from cfg->seed.  The model is copied (the
 * environment may change during the run); `sp` must outlive rt.  Returns 0
 * or PLANT_EINVAL. */
int bench_rt_init(bench_rt_t *rt, const bench_rt_config_t *cfg, const plant_model_t *model,
                  const plant_sensor_params_t *sp, bench_bus_t bus, double depth, double ballast,
                  double shifter);

/* One step of the loop (see above).  Returns 0, or PLANT_ENUMERIC when the
 * plant failed (the state is then unchanged and the run should stop). */
int bench_rt_step(bench_rt_t *rt);

/* Drains the bus only (lockstep waiting), at most 512 frames: with the
 * bus's recv_many, BENCH_RX_BATCH frames a call, and no call after one that
 * returned fewer than it was asked for (the queue is empty).  Returns the
 * number of frames. */
int bench_rt_poll_bus(bench_rt_t *rt);

/* Lockstep pacing: after the last step of a control cycle the loop sends
 * BENCH_HEARTBEAT with RUN_STATE 1 (done by bench_rt_step at the cycle
 * boundary) and opens its answer; the clock then waits, draining with
 * bench_rt_poll_bus(), until bench_rt_cycle_complete(): the CTRL_HEARTBEAT
 * whose SIM_TIME_ECHO is that SIM_TIME has come (see the top of this file).
 * bench_rt_cycle_close() closes the answer unanswered (the clock knows the
 * controller silent): whatever answers it later is stale. */
int bench_rt_cycle_boundary(const bench_rt_t *rt);
int bench_rt_cycle_complete(const bench_rt_t *rt);
void bench_rt_cycle_close(bench_rt_t *rt);

/* Lockstep start handshake: one BENCH_HEARTBEAT with RUN_STATE 0
 * ("waiting") at the current SIM_TIME, and its answer opened; a controller
 * answers it with CTRL_HEARTBEAT alone (the echo), without a control step.
 * The clock repeats it until bench_rt_cycle_complete(): repeat nonzero
 * resends the same frame, byte for byte (its alive counter too: a receiver
 * that took it rejects the copies as a repeated counter), so that how many
 * copies the wall clock asked for changes no later frame.  No allocation. */
void bench_rt_hello(bench_rt_t *rt, int repeat);

/* Sends the frames held back (hold_cycle: the end of a control cycle); a
 * no-op when there are none.  No allocation. */
void bench_rt_flush(bench_rt_t *rt);

/* The latest frames received, oldest first, into out (at most
 * BENCH_RX_NOTES); returns how many. */
int bench_rt_rx_notes(const bench_rt_t *rt, bench_rx_note_t *out);

/* Simulated time the watchdog has spent tripped so far, s (a trip still
 * on counts up to now). */
double bench_rt_watchdog_tripped_s(const bench_rt_t *rt);

/* Adds a fault (before or during the run).  Returns its index, or -1 when
 * BENCH_MAX_FAULTS are already set or the fault is malformed. */
int bench_rt_add_fault(bench_rt_t *rt, const bench_fault_t *f);

/* 1 while a fault of this kind is active. */
int bench_rt_fault_active(const bench_rt_t *rt, int kind);

/* Encodes a message of the bench node and queues it `latency` seconds from
 * now, through the active faults (e.g. MISSION_CMD).  No allocation. */
void bench_rt_send_msg(bench_rt_t *rt, int msg, const double *values, double latency);

/* Sets the environment without faults (a timeline `set`); the active
 * environment faults are applied over it.  A change of density re-derives
 * the model (plant_init: no allocation, some tens of microseconds).
 * Returns 0 or PLANT_EINVAL (the environment is then unchanged, counted). */
int bench_rt_set_env(bench_rt_t *rt, const plant_env_t *base);

/* Records a check's verdict: a `check` event and, with a feed, a
 * bench_verdict_msg_t. */
void bench_rt_announce_check(bench_rt_t *rt, int check);

/* Records an event (into the events ring, and to the evaluator). */
void bench_rt_event(bench_rt_t *rt, bench_event_kind_t kind, int32_t a, int32_t b);

/* Paused (the clock does not step): sends one BENCH_HEARTBEAT with run
 * state 2 at the current SIM_TIME, so the controller knows the bench is
 * there and holding.  No allocation. */
void bench_rt_hold(bench_rt_t *rt);

/* Sends one final BENCH_HEARTBEAT with run state `state` (3 stopping, 4
 * aborted). */
void bench_rt_finish(bench_rt_t *rt, int state);

#ifdef __cplusplus
}
#endif
#endif
