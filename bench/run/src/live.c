/* The live feed: rings -> DDS (live.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "hug/bench_scenario.h"
#include "hug/bench_live.h"

#define DEG (3.14159265358979323846 / 180.0)

void bench_live_status_fill(bench_live_status_t *st, const bench_rt_t *rt,
                            const bench_rt_latency_t *lat, int run_state) {
  memset(st, 0, sizeof *st);
  st->t = rt->state.t;
  st->run_state = run_state;
  _Static_assert(BENCH_MAX_FAULTS <= 32, "fault_on holds one bit per fault");
  for (int i = 0; i < rt->n_faults; i++) {
    if (rt->faults[i].active) st->faults |= 1u << rt->faults[i].kind;
    if (rt->faults[i].start <= st->t && st->t < rt->faults[i].end) st->fault_on |= 1u << i;
  }
  st->cycles = rt->counters.cycles;
  st->cycles_late = rt->counters.cycles_late;
  st->can_tx = rt->counters.frames_tx;
  st->can_rx = rt->counters.frames_rx;
  const canio_rx_stats_t *r = &rt->rx.stats;
  st->can_rejected = (uint64_t)r->unknown_id + r->wrong_len + r->rtr + r->fd + r->ext + r->bad_crc +
                     r->counter_stuck + r->counter_jump + r->out_of_range;
  st->can_tx_errors = rt->counters.tx_errors;
  st->dropped = rt->feed_dropped;
  if (lat && lat->count) {
    st->overruns = lat->overruns;
    st->lat_p50_ns = bench_rt_latency_quantile(lat, 0.5);
    st->lat_p99_ns = bench_rt_latency_quantile(lat, 0.99);
    st->lat_max_ns = lat->max_ns;
  }
  if (rt->eval) {
    st->checks = rt->eval->s->n_checks;
    for (unsigned i = 0; i < st->checks; i++) {
      const scn_verdict_t *v = &rt->eval->v[i];
      if (!v->decided)
        st->pending++;
      else if (v->evaluated && v->pass)
        st->passed++;
      else
        st->failed++;
    }
  }
}

static void count(bench_live_t *l, int rc) {
  if (rc != 0)
    l->errors++;
  else
    l->published++;
}

/* The standard ROS 2 messages of a snapshot (hug/ddspub.h: the conventions
 * converted there): the truth as Odometry, every snapshot; each sensor's
 * sample once, when the snapshot holds a new one, stamped with the time it
 * was sampled. */
static void publish_ros2(bench_live_t *l, const bench_snapshot_t *s) {
  ddspub_odom_t od = {.t = s->t,
                      .pos = {s->pos[0], s->pos[1], s->pos[2]},
                      .roll = s->roll,
                      .pitch = s->pitch,
                      .yaw = s->yaw};
  memcpy(od.nu, s->nu, sizeof od.nu);
  count(l, ddspub_write_odom(l->pub, &od));
  if (s->imu_n != l->ros2_imu_n) {
    l->ros2_imu_n = s->imu_n;
    ddspub_imu_t m = {.t = s->imu_t,
                      .roll = s->imu_roll * DEG,
                      .pitch = s->imu_pitch * DEG,
                      .yaw = s->imu_heading * DEG,
                      .att_var = l->var_att,
                      .rate_var = l->var_rate,
                      .accel_var = l->var_accel};
    for (int i = 0; i < 3; i++) {
      m.rate[i] = s->imu_rate[i] * DEG;
      m.accel[i] = s->imu_accel[i];
    }
    count(l, ddspub_write_imu(l->pub, &m));
  }
  if (s->depth_n != l->ros2_depth_n) {
    l->ros2_depth_n = s->depth_n;
    ddspub_pressure_t m = {
        .t = s->depth_t, .pressure = s->pressure_kpa * 1e3, .variance = l->var_pressure};
    count(l, ddspub_write_pressure(l->pub, &m));
  }
  if (s->gps_n != l->ros2_gps_n) {
    l->ros2_gps_n = s->gps_n;
    ddspub_fix_t m = {.t = s->gps_t,
                      .fix = s->gps_fix != 0,
                      .lat = s->gps_lat,
                      .lon = s->gps_lon,
                      .variance = l->var_position};
    count(l, ddspub_write_fix(l->pub, &m));
  }
}

static void publish_snapshot(bench_live_t *l, const bench_snapshot_t *s) {
  if (!l->pub) return;
  char *id = l->run_id;
  hugbench_VehicleState vs = {.run_id = id,
                              .t = s->t,
                              .north = s->pos[0],
                              .east = s->pos[1],
                              .depth = s->pos[2],
                              .roll = s->roll,
                              .pitch = s->pitch,
                              .yaw = s->yaw,
                              .u = s->nu[0],
                              .v = s->nu[1],
                              .w = s->nu[2],
                              .p = s->nu[3],
                              .q = s->nu[4],
                              .r = s->nu[5],
                              .speed = s->speed,
                              .alpha = s->alpha,
                              .path_angle = s->path_angle,
                              .horizontal_speed = s->horizontal,
                              .vertical_speed = s->vertical,
                              .altitude = s->altitude,
                              .submerged = s->submerged};
  /* sensors as sent: CAN units -> SI */
  hugbench_Sensors se = {.run_id = id,
                         .t = s->t,
                         .imu_roll = s->imu_roll * DEG,
                         .imu_pitch = s->imu_pitch * DEG,
                         .imu_heading = s->imu_heading * DEG,
                         .imu_p = s->imu_rate[0] * DEG,
                         .imu_q = s->imu_rate[1] * DEG,
                         .imu_r = s->imu_rate[2] * DEG,
                         .imu_ax = s->imu_accel[0],
                         .imu_ay = s->imu_accel[1],
                         .imu_az = s->imu_accel[2],
                         .depth = s->depth_sensor,
                         .pressure = s->pressure_kpa * 1e3,
                         .water_temperature = s->temperature,
                         .dvl_valid = s->dvl_valid != 0,
                         .dvl_vx = s->dvl_vel[0],
                         .dvl_vy = s->dvl_vel[1],
                         .dvl_vz = s->dvl_vel[2],
                         .dvl_altitude = s->dvl_alt,
                         .gps_fix = s->gps_fix != 0,
                         .gps_latitude = s->gps_lat,
                         .gps_longitude = s->gps_lon};
  const bench_commands_t *c = &s->cmd;
  hugbench_Actuators ac = {.run_id = id,
                           .t = s->t,
                           .ballast_cmd = c->ballast_cc * 1e-6,
                           .ballast = s->ballast,
                           .ballast_rate_limit = c->rate_limit_cc_s * 1e-6,
                           .shifter_cmd = c->shifter_mm * 1e-3,
                           .shifter = s->shifter,
                           .rudder_cmd = c->rudder_deg * DEG,
                           .rudder = s->rudder,
                           .rpm_cmd = c->rpm,
                           .rpm = s->rpm,
                           .ctrl_mode = (uint8_t)c->mode,
                           .ctrl_state = (uint8_t)c->state,
                           .ctrl_faults = (uint8_t)c->faults,
                           .battery_voltage = s->battery_v,
                           .battery_current = s->battery_a,
                           .battery_energy = s->battery_wh * 3600.0,
                           .leak = s->leak != 0,
                           .watchdog = s->watchdog != 0};
  int e = (ddspub_write_state(l->pub, &vs) != 0) + (ddspub_write_sensors(l->pub, &se) != 0) +
          (ddspub_write_actuators(l->pub, &ac) != 0);
  l->errors += (uint64_t)e;
  l->published += 3u - (uint64_t)e;
  if (ddspub_ros2_std(l->pub)) publish_ros2(l, s);
}

static void publish_verdict(bench_live_t *l, const bench_verdict_msg_t *m) {
  if (!l->pub) return;
  char none[] = "", unit[16] = "";
  const scn_check_t *c = l->scn && m->index >= 0 && (unsigned)m->index < l->scn->n_checks
                             ? &l->scn->checks[m->index]
                             : NULL;
  if (c) {
    size_t ns;
    const scn_signal_t *sig = bench_scenario_signals(&ns);
    snprintf(unit, sizeof unit, "%s",
             c->kind == SCN_CHECK_TIME_BETWEEN ? "s" : sig[c->signal].unit);
  }
  char cid[SCN_ID_MAX];
  snprintf(cid, sizeof cid, "%s", c ? c->id : "");
  hugbench_Verdict v = {.run_id = l->run_id,
                        .check_id = c ? cid : none,
                        .index = (uint32_t)m->index,
                        .result = (uint8_t)m->result,
                        .expected_lo = m->v.expected_lo,
                        .expected_hi = m->v.expected_hi,
                        .actual = m->v.actual,
                        .t = m->v.evaluated ? m->v.when : -1.0,
                        .unit = unit};
  if (ddspub_write_verdict(l->pub, &v) != 0)
    l->errors++;
  else
    l->published++;
}

static void publish_status(bench_live_t *l, const bench_live_status_t *st) {
  if (!l->pub) return;
  char names[256] = "";
  size_t k = 0;
  for (int i = 0; i < l->n_faults && k < sizeof names - 40; i++) {
    const bench_fault_t *f = &l->faults[i];
    if (!(st->fault_on & 1u << i)) continue;
    const char *nm = f->label[0] ? f->label : bench_fault_name(f->kind);
    if (strstr(names, nm)) continue; /* one name per scenario fault */
    k += (size_t)snprintf(names + k, sizeof names - k, "%s%s", k ? "," : "", nm);
  }
  hugbench_BenchStatus b = {.run_id = l->run_id,
                            .scenario_id = l->scenario_id,
                            .scenario_title = l->scenario_title,
                            .clock = l->clock,
                            .can_interface = l->ifname,
                            .run_state = (uint8_t)st->run_state,
                            .t = st->t,
                            .duration = l->duration,
                            .step = l->step,
                            .cycles = st->cycles,
                            .cycles_late = st->cycles_late,
                            .latency_p50 = (double)st->lat_p50_ns * 1e-9,
                            .latency_p99 = (double)st->lat_p99_ns * 1e-9,
                            .latency_max = (double)st->lat_max_ns * 1e-9,
                            .overruns = st->overruns,
                            .can_tx = st->can_tx,
                            .can_rx = st->can_rx,
                            .can_rx_rejected = st->can_rejected,
                            .can_tx_errors = st->can_tx_errors,
                            .faults_active = st->faults,
                            .faults = names,
                            .checks = st->checks,
                            .checks_passed = st->passed,
                            .checks_failed = st->failed,
                            .checks_pending = st->pending,
                            .dds_dropped = st->dropped,
                            .start_time = l->start_time};
  const canio_ctl_info_t *c = &l->ctl;
  b.can_controller = (uint8_t)c->kind;
  b.can_state = c->kind == CANIO_CTL_CONTROLLER && c->have_state && c->state >= 0 && c->state < 255
                    ? (uint8_t)c->state
                    : 255;
  if (c->kind == CANIO_CTL_CONTROLLER) {
    b.can_bitrate = c->have_bitrate ? c->bitrate : 0;
    b.can_tx_error_counter = c->tx_errors;
    b.can_rx_error_counter = c->rx_errors;
    b.can_bus_errors = c->bus_errors;
    b.can_error_passive = c->error_passive;
    b.can_bus_off = c->bus_off;
    b.can_restarts = c->restarts;
  }
  if (ddspub_write_status(l->pub, &b) != 0)
    l->errors++;
  else
    l->published++;
}

/* The Modbus view from the latest snapshot and status. */
static void feed_modbus(bench_live_t *l, const bench_snapshot_t *s, const bench_live_status_t *st) {
  bench_mbio_view_t *v = &l->mb_view;
  v->snap = *s;
  v->run_active = st->run_state == 1 || st->run_state == 2;
  v->paused = st->run_state == 2;
  v->check_failed = st->failed > 0;
  v->checks_failed = (int)st->failed;
  v->overruns = st->overruns;
  v->can_tx = st->can_tx;
  v->can_rx = st->can_rx;
  v->can_rejected = st->can_rejected;
  v->can_tx_errors = st->can_tx_errors;
  v->lat_p50_ns = st->lat_p50_ns;
  v->lat_p99_ns = st->lat_p99_ns;
  v->lat_max_ns = st->lat_max_ns;
  v->faults = s->faults;
  bench_mbio_update(l->mb, v);
}

/* Publishes what the rings hold; returns how many records. */
static int drain(bench_live_t *l) {
  int n = 0, fresh = 0;
  bench_snapshot_t s;
  bench_verdict_msg_t v;
  bench_live_status_t st;
  /* a bounded batch of snapshots, so that verdicts and status are never
   * starved by a fast (lockstep) producer */
  for (int k = 0; k < 64 && l->snaps && bench_ring_pop(l->snaps, &s); k++) {
    publish_snapshot(l, &s);
    l->last_snap = s;
    fresh = 1;
    n++;
  }
  while (l->verdicts && bench_ring_pop(l->verdicts, &v)) {
    publish_verdict(l, &v);
    n++;
  }
  while (l->status && bench_ring_pop(l->status, &st)) {
    publish_status(l, &st);
    l->last_status = st;
    fresh = 1;
    n++;
  }
  if (fresh && l->mb) feed_modbus(l, &l->last_snap, &l->last_status);
  return n;
}

/* A CAN controller read again, about once a second (this thread only). */
static void read_controller(bench_live_t *l, int now) {
  if (l->ctl.kind != CANIO_CTL_CONTROLLER) return;
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  uint64_t t = (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
  if (!now && t < l->ctl_next_ns) return;
  l->ctl_next_ns = t + 1000000000u;
  canio_ctl_info_t c;
  char err[256];
  if (canio_ctl_read(l->ctl_ifname, &c, err, sizeof err) == 0 && c.kind == CANIO_CTL_CONTROLLER)
    l->ctl = c;
}

static void *live_main(void *arg) {
  bench_live_t *l = arg;
  for (;;) {
    int stop = atomic_load(&l->stop);
    read_controller(l, 0);
    int n = drain(l);
    if (stop && n == 0) break;
    if (n == 0) {
      struct timespec ts = {0, 2000000};
      nanosleep(&ts, NULL);
    }
  }
  return NULL;
}

int bench_live_start(bench_live_t *l, const ddspub_opts_t *o, char *err, size_t errlen) {
  l->started = 0;
  l->pub = NULL;
  int rc = 0;
  if (o && ddspub_open(&l->pub, o, err, errlen) != DDSPUB_OK) {
    l->pub = NULL;
    rc = -1;
  }
  if (!l->pub && !l->mb) return -1;
  atomic_init(&l->stop, 0);
  if (pthread_create(&l->thread, NULL, live_main, l) != 0) {
    snprintf(err, errlen, "cannot start the live-feed thread");
    ddspub_close(l->pub);
    l->pub = NULL;
    return -1;
  }
  l->started = 1;
  return rc;
}

void bench_live_stop(bench_live_t *l, const bench_live_status_t *last) {
  if (!l->started) return;
  atomic_store(&l->stop, 1);
  pthread_join(l->thread, NULL);
  while (drain(l) > 0) {
  }
  if (last) {
    read_controller(l, 1); /* the thread has ended: this one reads */
    publish_status(l, last);
    if (l->mb) feed_modbus(l, &l->last_snap, last);
  }
  ddspub_close(l->pub);
  l->started = 0;
}
