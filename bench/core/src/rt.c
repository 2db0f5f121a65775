/* The real-time core of the bench (see hug/bench_rt.h).  Nothing here
 * allocates, blocks or touches a file. */
#include <math.h>
#include <linux/can/error.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hug/bench_rt.h"
#include "rt_internal.h"

#define DEG (180.0 / 3.14159265358979323846) /* rad -> deg, at the CAN edge */

/* ---- helpers ---------------------------------------------------------------- */
static uint64_t wall_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

/* k % bench_rt_steps_of(period, step) == 0, for step counts k that only
 * grow by one, without a division or a rounding each step: the period in
 * steps and the next due step are kept, and made afresh when the period or
 * the step changes (or k went past the next one). */
static int due(struct bench_due *d, double period, double step, uint64_t k) {
  if (period != d->period || step != d->step || k > d->next) {
    d->period = period;
    d->step = step;
    d->n = (uint64_t)bench_rt_steps_of(period, step);
    d->next = (k + d->n - 1) / d->n * d->n; /* the first multiple of n from k on */
  }
  if (k != d->next) return 0;
  d->next += d->n;
  return 1;
}

static const struct {
  const char *name, *text;
} k_events[BENCH_EV_COUNT] = {
#define EVENT(id, name, needs, text) [BENCH_EV_##id] = {#name, text},
#include "hug/bench_events.def"
};

const char *bench_rt_event_name(int k) {
  return k > BENCH_EV_NONE && k < BENCH_EV_COUNT ? k_events[k].name : "unknown";
}

const char *bench_rt_event_text(int k) {
  return k > BENCH_EV_NONE && k < BENCH_EV_COUNT ? k_events[k].text : NULL;
}

void bench_rt_event(bench_rt_t *rt, bench_event_kind_t kind, int32_t a, int32_t b) {
  bench_event_t e = {rt->state.t, (int32_t)kind, a, b};
  if (rt->events && bench_ring_push(rt->events, &e) != 0) rt->counters.events_dropped++;
  if (rt->eval && kind != BENCH_EV_CHECK)
    bench_eval_event(rt->eval, rt->state.t, bench_rt_event_name(kind));
}

/* The simulated time of the current step, ns, rounded to the microsecond
 * (the trace's resolution; the sum of steps carries rounding below it). */
static uint64_t sim_ns(const bench_rt_t *rt) {
  return rt->state.t > 0.0 ? (uint64_t)llround(rt->state.t * 1e6) * 1000u : 0u;
}

static void trace_frame(bench_rt_t *rt, const canio_frame_t *f) {
  if (!rt->frames) return;
  if (rt->cfg.trace_sim_time) {
    canio_frame_t g = *f;
    g.t_ns = sim_ns(rt);
    if (bench_ring_push(rt->frames, &g) != 0) rt->counters.frames_dropped++;
    return;
  }
  if (bench_ring_push(rt->frames, f) != 0) rt->counters.frames_dropped++;
}

double bench_rt_watchdog_tripped_s(const bench_rt_t *rt) {
  return rt->wd_tripped_s + (rt->watchdog_tripped ? rt->state.t - rt->wd_trip_time : 0.0);
}

int bench_rt_add_fault(bench_rt_t *rt, const bench_fault_t *f) {
  if (rt->n_faults == BENCH_MAX_FAULTS || !bench_fault_name(f->kind) || !(f->end > f->start))
    return -1;
  rt->faults[rt->n_faults] = *f;
  rt->faults[rt->n_faults].active = 0;
  rt->faults[rt->n_faults].applied = 0;
  return rt->n_faults++;
}

static int fault_active(const bench_rt_t *rt, int kind) {
  for (int i = 0; i < rt->n_faults; i++)
    if (rt->faults[i].active && rt->faults[i].kind == kind) return 1;
  return 0;
}

int bench_rt_fault_active(const bench_rt_t *rt, int kind) {
  return fault_active(rt, kind);
}

/* The bench node sends nothing: silenced, or bus-off. */
static int node_silent(const bench_rt_t *rt) {
  return fault_active(rt, BENCH_FAULT_SILENCE) || fault_active(rt, BENCH_FAULT_BUS_OFF);
}

/* Signal faults on the values of a message about to be encoded. */
static void apply_signal_faults(bench_rt_t *rt, int msg, double *v) {
  for (int i = 0; i < rt->n_faults; i++) {
    bench_fault_t *f = &rt->faults[i];
    if (!f->active || f->msg != msg || f->sig < 0) continue;
    double *x = &v[f->sig];
    switch (f->kind) {
    case BENCH_FAULT_STUCK:
      if (!f->applied) f->held = *x;
      *x = f->held;
      break;
    case BENCH_FAULT_OFFSET:
      *x += f->value;
      break;
    case BENCH_FAULT_DRIFT:
      *x += f->value * (rt->state.t - f->start);
      break;
    case BENCH_FAULT_SCALE:
      *x *= f->value;
      break;
    case BENCH_FAULT_NOISE:
      *x += f->value * plant_rng_gauss(&rt->fault_rng);
      break;
    case BENCH_FAULT_NAN:
      *x = NAN;
      break;
    default:
      break;
    }
    f->applied = 1;
  }
}

/* The telemetry's "sensors as sent": the values of a frame that goes out,
 * after the signal faults; a frame that is not sent leaves the last values. */
static void snap_sent(bench_rt_t *rt, int msg, const double *v) {
  bench_snapshot_t *n = &rt->snap;
  switch (msg) {
  case CANIO_MSG_IMU_ATTITUDE:
    n->imu_roll = v[CANIO_SIG_IMU_ATTITUDE_ROLL];
    n->imu_pitch = v[CANIO_SIG_IMU_ATTITUDE_PITCH];
    n->imu_heading = v[CANIO_SIG_IMU_ATTITUDE_HEADING];
    n->imu_t = rt->state.t;
    n->imu_n++;
    break;
  case CANIO_MSG_IMU_RATES:
    n->imu_rate[0] = v[CANIO_SIG_IMU_RATES_P];
    n->imu_rate[1] = v[CANIO_SIG_IMU_RATES_Q];
    n->imu_rate[2] = v[CANIO_SIG_IMU_RATES_R];
    break;
  case CANIO_MSG_IMU_ACCEL:
    n->imu_accel[0] = v[CANIO_SIG_IMU_ACCEL_AX];
    n->imu_accel[1] = v[CANIO_SIG_IMU_ACCEL_AY];
    n->imu_accel[2] = v[CANIO_SIG_IMU_ACCEL_AZ];
    break;
  case CANIO_MSG_DEPTH:
    n->pressure_kpa = v[CANIO_SIG_DEPTH_PRESSURE];
    n->depth_sensor = v[CANIO_SIG_DEPTH_DEPTH];
    n->temperature = v[CANIO_SIG_DEPTH_TEMPERATURE];
    n->depth_t = rt->state.t;
    n->depth_n++;
    break;
  case CANIO_MSG_DVL_VELOCITY:
    n->dvl_valid = (int32_t)v[CANIO_SIG_DVL_VELOCITY_VALID];
    n->dvl_vel[0] = v[CANIO_SIG_DVL_VELOCITY_VX];
    n->dvl_vel[1] = v[CANIO_SIG_DVL_VELOCITY_VY];
    n->dvl_vel[2] = v[CANIO_SIG_DVL_VELOCITY_VZ];
    break;
  case CANIO_MSG_DVL_ALTITUDE:
    n->dvl_alt = v[CANIO_SIG_DVL_ALTITUDE_ALTITUDE];
    break;
  case CANIO_MSG_GPS_LAT:
    n->gps_fix = (int32_t)v[CANIO_SIG_GPS_LAT_FIX];
    n->gps_lat = v[CANIO_SIG_GPS_LAT_LATITUDE];
    n->gps_t = rt->state.t;
    n->gps_n++;
    break;
  case CANIO_MSG_GPS_LON:
    n->gps_lon = v[CANIO_SIG_GPS_LON_LONGITUDE];
    break;
  default:
    break;
  }
}

static void queue_frame(bench_rt_t *rt, const canio_frame_t *fr, double due) {
  if (rt->n_pending == BENCH_TX_QUEUE) {
    rt->counters.tx_queue_full++;
    return;
  }
  rt->pending[rt->n_pending].f = *fr;
  rt->pending[rt->n_pending].due = due;
  rt->n_pending++;
}

/* Encodes a message and queues it to go on the bus `latency` from now,
 * through the faults that are active. */
static void queue_msg(bench_rt_t *rt, int msg, const double *values, double latency) {
  if (node_silent(rt)) return;
  double v[CANIO_MAX_SIGNALS];
  memcpy(v, values, sizeof v);
  apply_signal_faults(rt, msg, v);
  if (msg == CANIO_MSG_IMU_ATTITUDE) /* an angle, whatever a fault did to it: [0, 360) */
    v[CANIO_SIG_IMU_ATTITUDE_HEADING] =
        canio_wrap_deg(v[CANIO_SIG_IMU_ATTITUDE_HEADING],
                       canio_messages[msg].signals[CANIO_SIG_IMU_ATTITUDE_HEADING].factor);
  canio_frame_t fr;
  canio_tx_encode(&rt->tx, msg, v, &fr);
  double due = rt->state.t + latency;
  int copies = 1;
  for (int i = 0; i < rt->n_faults; i++) {
    bench_fault_t *f = &rt->faults[i];
    if (!f->active || f->msg != msg) continue;
    const canio_message_t *m = &canio_messages[msg];
    switch (f->kind) {
    case BENCH_FAULT_OUT_OF_RANGE:
      canio_set_raw(fr.data, &m->signals[f->sig],
                    m->signals[f->sig].is_signed
                        ? (UINT64_C(1) << (m->signals[f->sig].length - 1)) - 1
                        : (UINT64_C(1) << m->signals[f->sig].length) - 1);
      fr.data[0] = canio_e2e_crc(fr.id, fr.data, fr.len);
      break;
    case BENCH_FAULT_DROPOUT:
      copies = 0;
      break;
    case BENCH_FAULT_DROP:
      if (plant_rng_uniform(&rt->fault_rng) * 100.0 < f->value) copies = 0;
      break;
    case BENCH_FAULT_DELAY:
      due += f->value;
      break;
    case BENCH_FAULT_DUPLICATE:
      copies = 2;
      break;
    case BENCH_FAULT_WRONG_LENGTH:
      if (fr.len > 0) fr.len--;
      break;
    case BENCH_FAULT_BAD_CRC:
      fr.data[0] ^= 0x5A;
      break;
    case BENCH_FAULT_COUNTER_FREEZE:
      if (!f->applied) f->held = fr.data[1] & 0x0F;
      fr.data[1] = (uint8_t)((fr.data[1] & 0xF0) | ((uint8_t)f->held & 0x0F));
      fr.data[0] = canio_e2e_crc(fr.id, fr.data, fr.len);
      f->applied = 1;
      break;
    case BENCH_FAULT_COUNTER_JUMP:
      if (!f->applied)
        rt->tx.counter[msg] = (uint8_t)((rt->tx.counter[msg] + (int)f->value) & 0x0F);
      f->applied = 1;
      break;
    default:
      break;
    }
  }
  if (copies != 1 || fr.len != canio_messages[msg].len) rt->frames_faulted++;
  if (copies > 0) snap_sent(rt, msg, v);
  for (int c = 0; c < copies; c++)
    queue_frame(rt, &fr, due);
}

static void send_now(bench_rt_t *rt, canio_frame_t *f);

/* The environment in use: the base one with the active environment faults
 * over it, in the order they were added. */
static int apply_env(bench_rt_t *rt) {
  plant_env_t env = rt->base_env;
  for (int i = 0; i < rt->n_faults; i++) {
    const bench_fault_t *f = &rt->faults[i];
    if (!f->active) continue;
    if (f->kind == BENCH_FAULT_CURRENT) {
      env.n_current = 1;
      env.current[0].depth = 0.0;
      env.current[0].north = f->value;
      env.current[0].east = f->value2;
    } else if (f->kind == BENCH_FAULT_DENSITY) {
      env.density = f->value;
    } else if (f->kind == BENCH_FAULT_SEABED) {
      env.seabed = f->value;
    }
  }
  if (env.n_water > 0 && env.density != rt->live.env.density) {
    /* over a water profile the density is the profile's at each depth:
     * a density asked for (a fault, a Modbus write) is not applied */
    env.density = rt->live.env.density;
    rt->counters.env_errors++;
  }
  int dens = env.density != rt->live.env.density;
  if (dens) {
    plant_params_t p = rt->live.p; /* plant_init reads it while it writes live */
    plant_model_t next;
    if (plant_init(&next, &p, &env, rt->live.options) != PLANT_OK) {
      rt->counters.env_errors++;
      return PLANT_EINVAL;
    }
    rt->live = next;
    plant_step_cache_reset(&rt->step_cache); /* a model made afresh at the same address */
  } else {
    rt->live.env = env;
  }
  rt->counters.env_changes++;
  bench_rt_event(rt, BENCH_EV_ENV, dens, 0);
  return 0;
}

int bench_rt_set_env(bench_rt_t *rt, const plant_env_t *base) {
  plant_env_t old = rt->base_env;
  rt->base_env = *base;
  if (apply_env(rt) != 0) {
    rt->base_env = old;
    return PLANT_EINVAL;
  }
  return 0;
}

/* An error frame from the bench node's controller (SocketCAN's form). */
static void send_error_frame(bench_rt_t *rt, uint32_t cls) {
  canio_frame_t e;
  memset(&e, 0, sizeof e);
  e.id = cls;
  e.flags = CANIO_FLAG_ERR;
  e.len = 8;
  send_now(rt, &e);
  rt->counters.error_frames_sent++;
}

/* Starts and ends faults at their times. */
static void update_faults(bench_rt_t *rt) {
  int env = 0;
  for (int i = 0; i < rt->n_faults; i++) {
    bench_fault_t *f = &rt->faults[i];
    int on = rt->state.t >= f->start - 1e-9 && rt->state.t < f->end - 1e-9;
    if (on == f->active) continue;
    f->active = on;
    f->applied = 0;
    f->held = 0.0;
    bench_rt_event(rt, on ? BENCH_EV_FAULT_ON : BENCH_EV_FAULT_OFF, i, f->kind);
    if (bench_fault_is_env(f->kind)) env = 1;
    if (f->kind == BENCH_FAULT_BUS_OFF)
      send_error_frame(rt, on ? CAN_ERR_BUSOFF : CAN_ERR_RESTARTED);
    if (f->kind == BENCH_FAULT_LINK_DOWN) rt->link_want = !on;
  }
  if (env) apply_env(rt);
}

/* Flood faults: frames of a message with a corrupt CRC and a false value
 * (zero), from a rogue sender: they go out even while the bench node is
 * silent, and do not advance the bench's own alive counters. */
static void send_flood(bench_rt_t *rt, double dt) {
  for (int i = 0; i < rt->n_faults; i++) {
    bench_fault_t *f = &rt->faults[i];
    if (!f->active || f->kind != BENCH_FAULT_FLOOD) continue;
    f->held += f->value * dt;
    double zero[CANIO_MAX_SIGNALS] = {0};
    while (f->held >= 1.0) {
      f->held -= 1.0;
      canio_frame_t fr;
      if (canio_tx_encode(&rt->flood_tx, f->msg, zero, &fr) != 0) break;
      fr.data[0] ^= 0xA5;
      send_now(rt, &fr);
      rt->counters.flood_frames++;
      rt->frames_faulted++;
    }
  }
}

/* Hands the outbox to the bus, in order, stamped with one reading of the
 * wall clock (a system call where there is no vDSO, as in User-Mode Linux),
 * or with the simulated time when the trace is in simulated time. */
static void flush_outbox(bench_rt_t *rt) {
  int n = rt->n_outbox, sent = 0;
  if (n == 0) return;
  uint64_t now = rt->cfg.trace_sim_time ? sim_ns(rt) : wall_ns();
  for (int i = 0; i < n; i++) {
    rt->outbox[i].t_ns = now;
    trace_frame(rt, &rt->outbox[i]);
  }
  if (rt->bus.send_many) {
    int r = rt->bus.send_many(rt->bus.ctx, rt->outbox, n);
    sent = r > 0 ? r : 0;
  } else if (rt->bus.send) {
    for (int i = 0; i < n; i++)
      sent += rt->bus.send(rt->bus.ctx, &rt->outbox[i]) >= 0;
  } else {
    sent = n;
  }
  rt->counters.frames_tx += (uint64_t)sent;
  rt->counters.tx_errors += (uint64_t)(n - sent);
  rt->n_outbox = 0;
}

static void send_now(bench_rt_t *rt, canio_frame_t *f) {
  f->flags |= CANIO_FLAG_TX;
  if (rt->n_outbox == BENCH_OUTBOX) flush_outbox(rt);
  rt->outbox[rt->n_outbox++] = *f;
}

static void send_due(bench_rt_t *rt) {
  if (node_silent(rt)) { /* a silent node sends nothing */
    rt->frames_faulted += (uint64_t)rt->n_pending;
    rt->n_pending = 0;
    return;
  }
  int k = 0;
  for (int i = 0; i < rt->n_pending; i++) {
    if (rt->pending[i].due <= rt->state.t + 1e-9)
      send_now(rt, &rt->pending[i].f);
    else
      rt->pending[k++] = rt->pending[i];
  }
  rt->n_pending = k;
}

/* ---- commands in ------------------------------------------------------------ */
/* A rejected frame's event (a = its identifier, or an error frame's class;
 * b = the reason): at most one per message per BENCH_REJECT_EVENT_PERIOD of
 * simulated time, the message named by the rule of canio_reject_msg (the
 * identifier's, whatever the frame's kind), and one for all the frames that
 * name none (identifiers of no message, error frames). */
static void reject_event(bench_rt_t *rt, const canio_frame_t *f, int reason) {
  int m = canio_reject_msg(f->id, reason);
  int slot = m >= 0 && m < CANIO_MSG_COUNT ? m : CANIO_MSG_COUNT;
  if (rt->state.t < rt->reject_event_next[slot]) {
    rt->counters.reject_events_suppressed++;
    return;
  }
  rt->reject_event_next[slot] = rt->state.t + BENCH_REJECT_EVENT_PERIOD;
  bench_rt_event(rt, BENCH_EV_RX_REJECT, (int32_t)f->id, reason);
}

static const uint32_t CYCLE_SET = (1u << CANIO_MSG_BE_CMD) | (1u << CANIO_MSG_MS_CMD) |
                                  (1u << CANIO_MSG_RUDDER_CMD) | (1u << CANIO_MSG_THRUSTER_CMD) |
                                  (1u << CANIO_MSG_CTRL_HEARTBEAT);

/* A SIM_TIME (or its echo) as the 1 ms code it travels as. */
static uint32_t sim_code(double t) {
  double c = floor(t / 0.001 + 0.5);
  return c <= 0.0 ? 0u : c >= 4294967295.0 ? 4294967295u : (uint32_t)c;
}

/* The controller's heartbeat: mode, state and faults, and the watchdog's
 * time of it. */
static void apply_heartbeat(bench_rt_t *rt, const double *v) {
  bench_commands_t *c = &rt->cmd;
  int mode = (int)v[CANIO_SIG_CTRL_HEARTBEAT_MODE], st = (int)v[CANIO_SIG_CTRL_HEARTBEAT_STATE];
  if (!c->have_hb)
    bench_rt_event(rt, BENCH_EV_CTRL_FIRST, mode, st);
  else if (mode != c->mode || st != c->state)
    bench_rt_event(rt, BENCH_EV_CTRL_MODE, mode, st);
  c->mode = mode;
  c->state = st;
  c->faults = (int)v[CANIO_SIG_CTRL_HEARTBEAT_FAULTS];
  c->t_hb = rt->state.t;
  c->have_hb = 1;
}

/* Lockstep: a CTRL_HEARTBEAT closes the answer the commands before it
 * belong to.  It is the cycle's when it echoes the SIM_TIME of the latest
 * BENCH_HEARTBEAT and that one was not answered yet: the pending commands
 * and the heartbeat are applied.  Else it is stale: counted, its commands
 * dropped. */
static void take_answer(bench_rt_t *rt, const double *v) {
  bench_pending_cmd_t *p = &rt->pend;
  bench_commands_t *c = &rt->cmd;
  if (!rt->answer_open || sim_code(v[CANIO_SIG_CTRL_HEARTBEAT_SIM_TIME_ECHO]) != rt->echo_want) {
    rt->counters.stale_answers++;
    p->seen = 0;
    return;
  }
  if (p->seen & (1u << CANIO_MSG_BE_CMD)) {
    c->ballast_cc = p->ballast_cc;
    c->rate_limit_cc_s = p->rate_limit_cc_s;
  }
  if (p->seen & (1u << CANIO_MSG_MS_CMD)) c->shifter_mm = p->shifter_mm;
  if (p->seen & (1u << CANIO_MSG_RUDDER_CMD)) c->rudder_deg = p->rudder_deg;
  if (p->seen & (1u << CANIO_MSG_THRUSTER_CMD)) c->rpm = p->rpm;
  apply_heartbeat(rt, v);
  c->seen = p->seen | 1u << CANIO_MSG_CTRL_HEARTBEAT;
  p->seen = 0;
  rt->answer_open = 0;
  rt->answered = 1;
  if (rt->want_full && (c->seen & CYCLE_SET) != CYCLE_SET) {
    rt->counters.cycles_late++;
    bench_rt_event(rt, BENCH_EV_CYCLE_LATE, (int32_t)c->seen, (int32_t)(CYCLE_SET & ~c->seen));
  }
}

/* A frame of the bench node's own messages: the bench never receives its
 * own frames, so another sender is on the bus (a second bench, a replay). */
static void note_foreign(bench_rt_t *rt, const canio_frame_t *f) {
  if (f->flags & (CANIO_FLAG_EXT | CANIO_FLAG_ERR | CANIO_FLAG_RTR | CANIO_FLAG_FD)) return;
  int k = canio_find(f->id);
  if (k < 0 || canio_messages[k].sender != CANIO_NODE_BENCH) return;
  if (rt->counters.foreign_frames++ == 0) {
    rt->foreign_id = f->id;
    rt->foreign_t = rt->state.t;
  }
}

static void take_frame(bench_rt_t *rt, canio_frame_t *f) {
  double v[CANIO_MAX_SIGNALS];
  rt->counters.frames_rx++;
  trace_frame(rt, f);
  bench_rx_note_t *nt = &rt->rx_notes[rt->n_rx_notes++ % BENCH_RX_NOTES];
  nt->id = f->id;
  nt->flags = f->flags;
  nt->t_ns = f->t_ns;
  nt->t_sim = rt->state.t;
  int msg = canio_rx_check(&rt->rx, f, v);
  if (msg < 0) { /* counted by kind in rt->rx.stats; an event, rate-limited */
    note_foreign(rt, f);
    reject_event(rt, f, msg);
    return;
  }
  if (rt->cfg.lockstep) { /* held until the answer's heartbeat */
    bench_pending_cmd_t *p = &rt->pend;
    switch (msg) {
    case CANIO_MSG_BE_CMD:
      p->ballast_cc = v[CANIO_SIG_BE_CMD_TARGET_VOLUME];
      p->rate_limit_cc_s = v[CANIO_SIG_BE_CMD_RATE_LIMIT];
      break;
    case CANIO_MSG_MS_CMD:
      p->shifter_mm = v[CANIO_SIG_MS_CMD_TARGET_POSITION];
      break;
    case CANIO_MSG_RUDDER_CMD:
      p->rudder_deg = v[CANIO_SIG_RUDDER_CMD_ANGLE];
      break;
    case CANIO_MSG_THRUSTER_CMD:
      p->rpm = v[CANIO_SIG_THRUSTER_CMD_RPM];
      break;
    case CANIO_MSG_CTRL_HEARTBEAT:
      take_answer(rt, v);
      return;
    default:
      return;
    }
    p->seen |= 1u << msg;
    return;
  }
  bench_commands_t *c = &rt->cmd; /* real time: applied as received */
  switch (msg) {
  case CANIO_MSG_BE_CMD:
    c->ballast_cc = v[CANIO_SIG_BE_CMD_TARGET_VOLUME];
    c->rate_limit_cc_s = v[CANIO_SIG_BE_CMD_RATE_LIMIT];
    break;
  case CANIO_MSG_MS_CMD:
    c->shifter_mm = v[CANIO_SIG_MS_CMD_TARGET_POSITION];
    break;
  case CANIO_MSG_RUDDER_CMD:
    c->rudder_deg = v[CANIO_SIG_RUDDER_CMD_ANGLE];
    break;
  case CANIO_MSG_THRUSTER_CMD:
    c->rpm = v[CANIO_SIG_THRUSTER_CMD_RPM];
    break;
  case CANIO_MSG_CTRL_HEARTBEAT:
    apply_heartbeat(rt, v);
    break;
  default:
    return;
  }
  c->seen |= 1u << msg;
}

int bench_rt_poll_bus(bench_rt_t *rt) {
  const int limit = 512;
  int n = 0;
  if (rt->bus.recv_many) {
    while (n < limit) {
      int want = limit - n < BENCH_RX_BATCH ? limit - n : BENCH_RX_BATCH;
      int r = rt->bus.recv_many(rt->bus.ctx, rt->inbox, want);
      if (r <= 0) break;
      for (int i = 0; i < r; i++)
        take_frame(rt, &rt->inbox[i]);
      n += r;
      if (r < want) break; /* the queue is empty */
    }
    return n;
  }
  canio_frame_t f;
  while (n < limit && rt->bus.recv && rt->bus.recv(rt->bus.ctx, &f) == 1) {
    take_frame(rt, &f);
    n++;
  }
  return n;
}

int bench_rt_cycle_boundary(const bench_rt_t *rt) {
  return rt->counters.steps % rt->ctl_steps == 0;
}

int bench_rt_cycle_complete(const bench_rt_t *rt) {
  if (rt->cfg.lockstep) return rt->answered;
  return (rt->cmd.seen & CYCLE_SET) == CYCLE_SET;
}

void bench_rt_cycle_close(bench_rt_t *rt) {
  rt->answer_open = 0;
}

int bench_rt_rx_notes(const bench_rt_t *rt, bench_rx_note_t *out) {
  unsigned n = rt->n_rx_notes < BENCH_RX_NOTES ? rt->n_rx_notes : BENCH_RX_NOTES;
  for (unsigned i = 0; i < n; i++)
    out[i] = rt->rx_notes[(rt->n_rx_notes - n + i) % BENCH_RX_NOTES];
  return (int)n;
}

/* ---- sensors out --------------------------------------------------------------- */
static void send_imu(bench_rt_t *rt) {
  plant_imu_sample_t s;
  double dt = rt->state.t - rt->last_imu;
  rt->last_imu = rt->state.t;
  plant_sample_imu(&rt->sensors, rt->sp, rt->model, &rt->out, dt, &s);
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_IMU_ATTITUDE_ROLL] = s.roll * DEG;
  v[CANIO_SIG_IMU_ATTITUDE_PITCH] = s.pitch * DEG;
  v[CANIO_SIG_IMU_ATTITUDE_HEADING] = s.heading * DEG;
  queue_msg(rt, CANIO_MSG_IMU_ATTITUDE, v, rt->sp->imu_latency);
  v[CANIO_SIG_IMU_RATES_P] = s.rate[0] * DEG;
  v[CANIO_SIG_IMU_RATES_Q] = s.rate[1] * DEG;
  v[CANIO_SIG_IMU_RATES_R] = s.rate[2] * DEG;
  queue_msg(rt, CANIO_MSG_IMU_RATES, v, rt->sp->imu_latency);
  v[CANIO_SIG_IMU_ACCEL_AX] = s.accel[0];
  v[CANIO_SIG_IMU_ACCEL_AY] = s.accel[1];
  v[CANIO_SIG_IMU_ACCEL_AZ] = s.accel[2];
  queue_msg(rt, CANIO_MSG_IMU_ACCEL, v, rt->sp->imu_latency);
}

static void send_depth(bench_rt_t *rt) {
  plant_depth_sample_t s;
  plant_sample_depth(&rt->sensors, rt->sp, rt->model, &rt->out, &s);
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_DEPTH_VALID] = 1;
  v[CANIO_SIG_DEPTH_PRESSURE] = s.pressure * 1e-3;
  v[CANIO_SIG_DEPTH_DEPTH] = s.depth;
  v[CANIO_SIG_DEPTH_TEMPERATURE] = s.temperature;
  queue_msg(rt, CANIO_MSG_DEPTH, v, rt->sp->depth_latency);
}

static void send_dvl(bench_rt_t *rt) {
  plant_dvl_sample_t s;
  plant_sample_dvl(&rt->sensors, rt->sp, rt->model, &rt->out, &s);
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_DVL_VELOCITY_VALID] = s.valid;
  v[CANIO_SIG_DVL_VELOCITY_VX] = s.vel[0];
  v[CANIO_SIG_DVL_VELOCITY_VY] = s.vel[1];
  v[CANIO_SIG_DVL_VELOCITY_VZ] = s.vel[2];
  queue_msg(rt, CANIO_MSG_DVL_VELOCITY, v, rt->sp->dvl_latency);
  double a[CANIO_MAX_SIGNALS] = {0};
  a[CANIO_SIG_DVL_ALTITUDE_VALID] = s.valid;
  a[CANIO_SIG_DVL_ALTITUDE_ALTITUDE] = s.altitude;
  queue_msg(rt, CANIO_MSG_DVL_ALTITUDE, a, rt->sp->dvl_latency);
}

static void send_gps(bench_rt_t *rt) {
  plant_gps_sample_t s;
  plant_sample_gps(&rt->sensors, rt->sp, rt->model, &rt->state, &rt->out, &s);
  if (s.fix && rt->dived) {
    bench_rt_event(rt, BENCH_EV_SURFACED, 0, 0);
    rt->dived = 0;
  }
  rt->surfaced = s.fix != 0;
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_GPS_LAT_FIX] = s.fix;
  v[CANIO_SIG_GPS_LAT_LATITUDE] = s.lat * DEG;
  v[CANIO_SIG_GPS_LAT_SATELLITES] = s.satellites;
  queue_msg(rt, CANIO_MSG_GPS_LAT, v, rt->sp->gps_latency);
  double w[CANIO_MAX_SIGNALS] = {0};
  w[CANIO_SIG_GPS_LON_LONGITUDE] = s.lon * DEG;
  w[CANIO_SIG_GPS_LON_HDOP] = s.hdop;
  queue_msg(rt, CANIO_MSG_GPS_LON, w, rt->sp->gps_latency);
}

static void send_status(bench_rt_t *rt, const plant_state_t *prev, double dt) {
  const plant_state_t *s = &rt->state;
  double v[CANIO_MAX_SIGNALS] = {0};
  double rate = (s->ballast - prev->ballast) / dt;
  v[CANIO_SIG_BE_STATUS_MOVING] = fabs(rate) > 1e-9;
  v[CANIO_SIG_BE_STATUS_FAULT] = fault_active(rt, BENCH_FAULT_BE_JAMMED);
  v[CANIO_SIG_BE_STATUS_VOLUME] = s->ballast * 1e6;
  v[CANIO_SIG_BE_STATUS_RATE] = rate * 1e6;
  queue_msg(rt, CANIO_MSG_BE_STATUS, v, 0.0);
  double m[CANIO_MAX_SIGNALS] = {0};
  m[CANIO_SIG_MS_STATUS_MOVING] = s->shifter != prev->shifter;
  m[CANIO_SIG_MS_STATUS_FAULT] = fault_active(rt, BENCH_FAULT_SHIFTER_STUCK);
  m[CANIO_SIG_MS_STATUS_POSITION] = s->shifter * 1e3;
  queue_msg(rt, CANIO_MSG_MS_STATUS, m, 0.0);
  double r[CANIO_MAX_SIGNALS] = {0};
  r[CANIO_SIG_RUDDER_STATUS_ANGLE] = s->rudder * DEG;
  r[CANIO_SIG_RUDDER_STATUS_FAULT] = fault_active(rt, BENCH_FAULT_RUDDER_STUCK);
  queue_msg(rt, CANIO_MSG_RUDDER_STATUS, r, 0.0);
  double t[CANIO_MAX_SIGNALS] = {0};
  double n = fabs(s->rpm),
         pw = n > 1.0 ? rt->sp->thruster_idle + rt->sp->thruster_k * n * n * n : 0;
  t[CANIO_SIG_THRUSTER_STATUS_RPM] = s->rpm;
  t[CANIO_SIG_THRUSTER_STATUS_FAULT] = fault_active(rt, BENCH_FAULT_THRUSTER_FAILED);
  t[CANIO_SIG_THRUSTER_STATUS_CURRENT] = rt->snap.battery_v > 1.0 ? pw / rt->snap.battery_v : 0.0;
  queue_msg(rt, CANIO_MSG_THRUSTER_STATUS, t, 0.0);
}

static void send_battery(bench_rt_t *rt) {
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_BATTERY_VOLTAGE] = rt->snap.battery_v;
  v[CANIO_SIG_BATTERY_CURRENT] = rt->snap.battery_a;
  v[CANIO_SIG_BATTERY_ENERGY] = rt->snap.battery_wh;
  queue_msg(rt, CANIO_MSG_BATTERY, v, 0.0);
}

static void send_leak(bench_rt_t *rt) {
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_LEAK_ALARM] = rt->leak != 0;
  v[CANIO_SIG_LEAK_DETECTORS] = rt->leak ? 2 : 0; /* mid-body */
  queue_msg(rt, CANIO_MSG_LEAK, v, 0.0);
}

/* BENCH_HEARTBEAT at the current SIM_TIME; its answer is opened (lockstep:
 * what answers an earlier one is stale from now on). */
static void send_heartbeat(bench_rt_t *rt) {
  rt->echo_want = sim_code(rt->state.t);
  rt->answer_open = 1;
  rt->answered = 0;
  rt->want_full = rt->run_state == 1;
  if (node_silent(rt) && !rt->cfg.lockstep) return; /* lockstep: it is the clock */
  double v[CANIO_MAX_SIGNALS] = {0};
  v[CANIO_SIG_BENCH_HEARTBEAT_RUN_STATE] = rt->run_state;
  v[CANIO_SIG_BENCH_HEARTBEAT_SIM_TIME] = rt->state.t;
  canio_frame_t f;
  canio_tx_encode(&rt->tx, CANIO_MSG_BENCH_HEARTBEAT, v, &f);
  if (rt->run_state == 0) rt->hello = f;
  send_now(rt, &f);
}

void bench_rt_announce_check(bench_rt_t *rt, int c) {
  const scn_verdict_t *vd = &rt->eval->v[c];
  int result = !vd->evaluated ? 2 : vd->pass;
  bench_rt_event(rt, BENCH_EV_CHECK, c, result);
  if (rt->feed_verdicts) {
    bench_verdict_msg_t m = {rt->state.t, c, result, *vd};
    if (bench_ring_push(rt->feed_verdicts, &m) != 0) rt->feed_dropped++;
  }
}

void bench_rt_send_msg(bench_rt_t *rt, int msg, const double *values, double latency) {
  queue_msg(rt, msg, values, latency);
}

void bench_rt_hold(bench_rt_t *rt) {
  int was = rt->run_state;
  rt->run_state = 2;
  send_heartbeat(rt);
  flush_outbox(rt);
  rt->run_state = was;
}

void bench_rt_hello(bench_rt_t *rt, int repeat) {
  if (!rt->started) { /* the run starts with its handshake */
    rt->started = 1;
    bench_rt_event(rt, BENCH_EV_RUN_START, 0, 0);
  }
  if (repeat && rt->hello.id == CANIO_ID_BENCH_HEARTBEAT) {
    canio_frame_t f = rt->hello; /* the same frame again */
    send_now(rt, &f);
    flush_outbox(rt);
    return;
  }
  /* a handshake meets a controller that may be new (the start, a restart,
   * a board powered again): its counters may start anywhere, even at the
   * value the last frame of the one before had */
  canio_rx_restart(&rt->rx);
  int was = rt->run_state;
  rt->run_state = 0;
  send_heartbeat(rt);
  flush_outbox(rt);
  rt->run_state = was;
}

void bench_rt_flush(bench_rt_t *rt) {
  if (rt->n_outbox > 0) flush_outbox(rt);
}

void bench_rt_finish(bench_rt_t *rt, int state) {
  rt->run_state = state;
  send_heartbeat(rt);
  flush_outbox(rt);
  bench_rt_event(rt, BENCH_EV_RUN_END, state, 0);
}

/* ---- the step ------------------------------------------------------------------- */
static double slew(double x, double target, double rate, double dt) {
  double d = target - x, s = rate * dt;
  return x + (d > s ? s : (d < -s ? -s : d));
}

static void fill_snapshot(bench_rt_t *rt) {
  bench_snapshot_t *n = &rt->snap;
  const plant_outputs_t *o = &rt->out;
  const plant_state_t *s = &rt->state;
  n->t = s->t;
  n->psu_v = rt->psu_v;
  n->psu_a = rt->psu_a;
  n->psu_output = rt->psu_output;
  n->board_power = rt->board_power;
  memcpy(n->pos, s->pos, sizeof n->pos);
  n->roll = o->roll;
  n->pitch = o->pitch;
  n->yaw = o->yaw;
  memcpy(n->nu, s->nu, sizeof n->nu);
  n->speed = o->speed;
  n->alpha = o->alpha;
  n->path_angle = o->path_angle;
  n->horizontal = o->horizontal_speed;
  n->vertical = o->vertical_speed;
  n->altitude = o->altitude;
  n->submerged = o->submerged;
  n->ballast = s->ballast;
  n->shifter = s->shifter;
  n->rudder = s->rudder;
  n->rpm = s->rpm;
  n->leak = rt->leak;
  n->watchdog = rt->watchdog_tripped;
  n->faults = 0;
  for (int i = 0; i < rt->n_faults; i++)
    if (rt->faults[i].active) n->faults |= 1u << rt->faults[i].kind;
  n->cmd = rt->cmd;
}

/* 2. The watchdog on the controller's heartbeat (simulated time): trips when
 * the heartbeat is older than hb_timeout, clears when a fresh one came. */
static inline void check_watchdog(bench_rt_t *rt) {
  const bench_rt_config_t *cfg = &rt->cfg;
  double last = rt->cmd.have_hb ? rt->cmd.t_hb : 0.0;
  if (!rt->watchdog_tripped && rt->state.t - last > cfg->hb_timeout) {
    rt->watchdog_tripped = 1;
    rt->wd_trip_time = rt->state.t;
    if (rt->wd_trips++ == 0) rt->wd_first_trip = rt->state.t;
    bench_rt_event(rt, BENCH_EV_WATCHDOG_TRIP, (int32_t)cfg->safe_action, 0);
  } else if (rt->watchdog_tripped && rt->cmd.have_hb &&
             rt->state.t - rt->cmd.t_hb <= cfg->hb_timeout) {
    rt->watchdog_tripped = 0;
    rt->wd_tripped_s += rt->state.t - rt->wd_trip_time;
    bench_rt_event(rt, BENCH_EV_WATCHDOG_CLEAR, 0, 0);
  }
}

/* 3. The plant's commands in SI: the controller's (or the safe action's), then
 * the actuator faults (the actuator does not follow); a leak fault raises the leak. */
static inline void plant_commands(bench_rt_t *rt, double dt) {
  const bench_rt_config_t *cfg = &rt->cfg;
  plant_cmd_t *pc = &rt->plant_cmd;
  if (rt->watchdog_tripped && cfg->safe_action == BENCH_SAFE_NEUTRAL) {
    pc->ballast = 0.0;
    pc->shifter = 0.0;
    pc->rudder = 0.0;
    pc->rpm = 0.0;
  } else if (!rt->watchdog_tripped) {
    double target = rt->cmd.ballast_cc * 1e-6;
    pc->ballast = rt->cmd.rate_limit_cc_s > 0.0
                      ? slew(pc->ballast, target, rt->cmd.rate_limit_cc_s * 1e-6, dt)
                      : target;
    pc->shifter = rt->cmd.shifter_mm * 1e-3;
    pc->rudder = rt->cmd.rudder_deg / DEG;
    pc->rpm = fmax(-rt->rpm_limit, fmin(rt->rpm_limit, rt->cmd.rpm));
  } /* hold: the plant keeps the last commands */
  /* actuator faults: the actuator does not follow */
  if (fault_active(rt, BENCH_FAULT_BE_JAMMED)) pc->ballast = rt->state.ballast;
  if (fault_active(rt, BENCH_FAULT_SHIFTER_STUCK)) pc->shifter = rt->state.shifter;
  if (fault_active(rt, BENCH_FAULT_RUDDER_STUCK)) pc->rudder = rt->state.rudder;
  if (fault_active(rt, BENCH_FAULT_THRUSTER_FAILED)) pc->rpm = 0.0;
  int leak_fault = fault_active(rt, BENCH_FAULT_LEAK);
  if (leak_fault && !rt->leak) {
    rt->leak = 1;
    bench_rt_event(rt, BENCH_EV_LEAK, 1, 0);
  }
}

/* After a plant step: the step count, the deepest point, the dive, the leak
 * at its time (leak_at) and the battery (every step, for the actuators' energy). */
static inline void after_plant_step(bench_rt_t *rt, double dt) {
  rt->counters.steps++;
  if (rt->state.pos[2] > rt->max_depth) rt->max_depth = rt->state.pos[2];
  if (rt->state.pos[2] > BENCH_DIVE_DEPTH) rt->dived = 1;

  if (rt->leak_at >= 0.0 && !rt->leak && rt->state.t >= rt->leak_at - 1e-9) {
    rt->leak = 1;
    bench_rt_event(rt, BENCH_EV_LEAK, 1, 0);
  }

  /* battery: every step, for the energy of the actuators */
  plant_battery_sample_t bat;
  plant_battery_step(&rt->sensors, rt->sp, rt->model, &rt->state, dt, &bat);
  rt->snap.battery_v = bat.voltage;
  rt->snap.battery_a = bat.current;
  rt->snap.battery_wh = bat.energy / 3600.0;
}

/* What is due at a step: each sensor, the control cycle, telemetry, the live feed. */
typedef struct {
  int imu, dep, dvl, gps, ctl, bat1, leak, tel, feed;
} step_due_t;

/* What is due at step k (each of them counted forward by due()). */
static inline step_due_t due_at(bench_rt_t *rt, double dt, uint64_t k) {
  const plant_sensor_params_t *sp = rt->sp;
  struct bench_due *du = rt->due;
  step_due_t d;
  d.imu = due(&du[BENCH_DUE_IMU], sp->imu_period, dt, k);
  d.dep = due(&du[BENCH_DUE_DEPTH], sp->depth_period, dt, k);
  d.dvl = due(&du[BENCH_DUE_DVL], sp->dvl_period, dt, k);
  d.gps = due(&du[BENCH_DUE_GPS], sp->gps_period, dt, k);
  d.ctl = due(&du[BENCH_DUE_CTL], rt->cfg.control_period, dt, k);
  d.bat1 = due(&du[BENCH_DUE_BATTERY], 1.0, dt, k);
  d.leak = due(&du[BENCH_DUE_LEAK], 0.5, dt, k);
  d.tel = due(&du[BENCH_DUE_TELEMETRY], rt->cfg.telemetry_period, dt, k);
  d.feed = rt->feed && due(&du[BENCH_DUE_FEED], rt->feed_period, dt, k);
  return d;
}

/* 4. The sensor frames that are due, the timed and flooding frames, the
 * heartbeat that closes a control cycle; the outbox flushed when it may be. */
static inline void send_sensors(bench_rt_t *rt, const step_due_t *d, const plant_state_t *prev,
                                double dt) {
  const bench_rt_config_t *cfg = &rt->cfg;
  if (d->imu || d->dep || d->dvl || d->gps || d->tel || d->feed)
    plant_outputs(rt->model, &rt->state, &rt->out);
  if (d->imu) send_imu(rt);
  if (d->dep) send_depth(rt);
  if (d->dvl) send_dvl(rt);
  if (d->gps) send_gps(rt);
  if (d->ctl) send_status(rt, prev, dt);
  if (d->bat1) send_battery(rt);
  if (d->leak) send_leak(rt);
  send_due(rt);
  send_flood(rt, dt);
  if (d->ctl) {
    /* the heartbeat closes the control cycle: the controller's commands
     * that answer it belong to the next one */
    send_heartbeat(rt);
    rt->cmd.seen = 0;
    rt->counters.cycles++;
  }
  if (!cfg->batch_cycle || (d->ctl && !cfg->hold_cycle)) flush_outbox(rt);
}

/* 5. The snapshot to the writer's ring and the checks (telemetry steps), and
 * to the live feed's ring (feed steps). */
static inline void write_snapshot(bench_rt_t *rt, int tel, int feed) {
  if (tel) {
    fill_snapshot(rt);
    if (rt->snapshots && bench_ring_push(rt->snapshots, &rt->snap) != 0)
      rt->counters.snapshots_dropped++;
    if (rt->eval) {
      double v[BENCH_N_SIGNALS];
      bench_eval_snapshot_values(&rt->snap, v);
      rt->n_fired += bench_eval_sample(rt->eval, rt->snap.t, v, rt->fired + rt->n_fired,
                                       SCN_MAX_EVENTS - rt->n_fired);
      int c;
      while ((c = bench_eval_take_decided(rt->eval)) >= 0)
        bench_rt_announce_check(rt, c);
    }
  }
  if (feed) {
    if (!tel) fill_snapshot(rt);
    if (bench_ring_push(rt->feed, &rt->snap) != 0) rt->feed_dropped++;
  }
}

int bench_rt_step(bench_rt_t *rt) {
  double dt = rt->cfg.step;
  if (!rt->started) {
    rt->started = 1;
    bench_rt_event(rt, BENCH_EV_RUN_START, 0, 0);
  }

  /* 1. commands and heartbeat from the bus */
  if (rt->cfg.drain_in_step) bench_rt_poll_bus(rt);

  update_faults(rt);
  check_watchdog(rt);
  plant_commands(rt, dt);
  plant_state_t prev = rt->state;
  int rc = plant_step_cached(rt->model, &rt->state, &rt->plant_cmd, dt, &rt->step_cache);
  if (rc != PLANT_OK) return rc;
  after_plant_step(rt, dt);
  step_due_t d = due_at(rt, dt, rt->counters.steps);
  send_sensors(rt, &d, &prev, dt);
  write_snapshot(rt, d.tel, d.feed);
  return 0;
}
