/* The run's open, before the loop: the record's rings (their storage
 * allocated here, once), the run directory, the bus, the supply and the
 * writer; then the live feed (bench_session_open_feed, after the Modbus server it
 * also feeds). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "run_priv.h"

/* The rings the loop fills and the writer drains. */
static int open_rings(bench_session_t *S) {
  S->snaps_buf = calloc(SES_RING_SNAPS, sizeof(bench_snapshot_t));
  S->frames_buf = calloc(SES_RING_FRAMES, sizeof(canio_frame_t));
  S->events_buf = calloc(SES_RING_EVENTS, sizeof(bench_event_t));
  if (!S->snaps_buf || !S->frames_buf || !S->events_buf)
    return bench_session_fail(S, SES_ENOMEM, "out of memory");
  bench_ring_init(&S->snaps, S->snaps_buf, SES_RING_SNAPS, sizeof(bench_snapshot_t));
  bench_ring_init(&S->frames, S->frames_buf, SES_RING_FRAMES, sizeof(canio_frame_t));
  bench_ring_init(&S->events, S->events_buf, SES_RING_EVENTS, sizeof(bench_event_t));
  return SES_OK;
}

/* The CAN interface (SES_BUS_SOCKETCAN). */
static int open_bus(bench_session_t *S) {
  int rc = bench_session_canctl_open(S); /* --bitrate set or checked; the state at the start */
  if (rc != SES_OK) return rc;
  canio_sock_opts_t so;
  canio_sock_opts_default(&so);
  so.consume_err = 0; /* error frames reach the checks and are counted there too */
  so.return_fd = 1;   /* CAN FD frames are rejected, counted and reported (fd) */
  if (canio_sock_open(&S->sock, S->o->ifname, NULL, 0, &so) != CANIO_SOCK_OK)
    return bench_session_fail(S, SES_ECAN, "%s", canio_sock_errmsg(&S->sock));
  return SES_OK;
}

/* The loop core's record (rings, checks) and the writer that drains it.
 * On failure the bus and the supply are closed again. */
static int open_writer(bench_session_t *S, char *err, size_t errlen) {
  const bench_session_opts_t *o = S->o;
  bench_rt_t *rt = &S->rt;
  rt->snapshots = &S->snaps;
  rt->frames = o->no_trace ? NULL : &S->frames; /* --trace none: nothing to trace.log */
  rt->events = &S->events;
  rt->leak_at = o->leak_at;
  if (o->scn) {
    bench_eval_init(&S->eval, o->scn);
    rt->eval = &S->eval;
  }
  memset(&S->w, 0, sizeof S->w);
  S->w.faults = rt->faults;
  S->w.scn = o->scn;
  S->w.hold_cycles = o->writer_hold_cycles;
  const char *trace_if = o->bus == SES_BUS_MEMORY ? "mem0" : o->ifname;
  if (bench_writer_start(&S->w, o->out, trace_if, &S->snaps, &S->frames, &S->events, err, errlen) !=
      0) {
    bench_session_fail(S, SES_EOUTPUT, "%s", err);
    if (o->bus == SES_BUS_SOCKETCAN) canio_sock_close(&S->sock);
    if (S->psu_on) { /* its thread must not outlive the run */
      bench_psu_link_close(&S->psu);
      S->psu_on = 0;
    }
    return SES_EOUTPUT;
  }
  return SES_OK;
}

int bench_session_open(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  char err[SES_ERR_MAX];
  int rc = open_rings(S);
  if (rc == SES_OK && mkdir(o->out, 0777) != 0 && errno != EEXIST)
    rc = bench_session_fail(S, SES_EOUTPUT, "%s: cannot create: %s", o->out, strerror(errno));
  if (rc == SES_OK && (S->lock_fd = bench_session_lock_dir(o->out, err, sizeof err)) < 0)
    rc = bench_session_fail(S, SES_EOUTPUT, "%s", err);
  if (rc == SES_OK && o->bus == SES_BUS_SOCKETCAN) rc = open_bus(S);
  if (rc == SES_OK && o->scn && o->scn->psu.present &&
      bench_session_open_psu(S, err, sizeof err) != 0) {
    rc = SES_EINSTRUMENT;
    if (o->bus == SES_BUS_SOCKETCAN) canio_sock_close(&S->sock);
  }
  if (rc != SES_OK) return rc;
  return open_writer(S, err, sizeof err);
}

/* The identity every live sample carries. */
static void feed_identity(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  bench_live_t *l = &S->live;
  memset(l, 0, sizeof *l);
  time_t now = time(NULL);
  struct tm tm;
  gmtime_r(&now, &tm);
  char ts[32];
  strftime(ts, sizeof ts, "%Y%m%dT%H%M%SZ", &tm);
  snprintf(l->run_id, sizeof l->run_id, "%.40s-%s-%ld", o->scenario_id, ts, (long)getpid());
  snprintf(l->scenario_id, sizeof l->scenario_id, "%s", o->scenario_id);
  snprintf(l->scenario_title, sizeof l->scenario_title, "%s", o->scenario_title);
  snprintf(l->clock, sizeof l->clock, "%s", o->lockstep ? "lockstep" : "realtime");
  snprintf(l->ifname, sizeof l->ifname, "%s", o->bus == SES_BUS_MEMORY ? "in-process" : o->ifname);
  l->start_time = (double)now;
  l->duration = o->duration;
  l->step = o->step;
  l->scn = o->scn;
  l->faults = S->rt.faults;
  l->n_faults = S->rt.n_faults;
  l->ctl = S->can_start; /* read when the bus opened (kind NONE on the in-process bus) */
  snprintf(l->ctl_ifname, sizeof l->ctl_ifname, "%s", o->ifname ? o->ifname : "");
  /* the sensors' variances, for the covariances of the ROS 2 messages:
   * white noise as the sensor parameters give it (the gyro's bias is not
   * in it); the transducer's quantum as a uniform error */
  const plant_sensor_params_t *sp = S->rt.sp;
  if (sp) {
    l->var_att = sp->imu_att_noise * sp->imu_att_noise;
    l->var_rate = sp->imu_gyro_noise * sp->imu_gyro_noise;
    l->var_accel = sp->imu_accel_noise * sp->imu_accel_noise;
    l->var_pressure =
        sp->depth_noise * sp->depth_noise + sp->depth_quantum * sp->depth_quantum / 12.0;
    l->var_position = sp->gps_noise * sp->gps_noise;
  }
}

/* The live feed (DDS, and the Modbus server's view): its rings allocated
 * here, before the loop.  A feed that cannot start is a warning. */
void bench_session_open_feed(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  bench_rt_t *rt = &S->rt;
  bench_live_t *l = &S->live;
  char err[768] = "";
  if (!o->dds && !S->mb) return;
  S->feed_buf = calloc(SES_FEED_SNAPS, sizeof(bench_snapshot_t));
  S->feed_verdicts_buf = calloc(SES_FEED_VERDICTS, sizeof(bench_verdict_msg_t));
  S->feed_status_buf = calloc(SES_FEED_STATUS, sizeof(bench_live_status_t));
  feed_identity(S);
  if (!S->feed_buf || !S->feed_verdicts_buf || !S->feed_status_buf) return;
  bench_ring_init(&S->feed, S->feed_buf, SES_FEED_SNAPS, sizeof(bench_snapshot_t));
  bench_ring_init(&S->feed_verdicts, S->feed_verdicts_buf, SES_FEED_VERDICTS,
                  sizeof(bench_verdict_msg_t));
  bench_ring_init(&S->feed_status, S->feed_status_buf, SES_FEED_STATUS,
                  sizeof(bench_live_status_t));
  l->snaps = &S->feed;
  l->verdicts = &S->feed_verdicts;
  l->status = &S->feed_status;
  l->mb = S->mb;
  if (bench_live_start(l, o->dds ? &o->dds_opts : NULL, err, sizeof err) != 0 && o->dds)
    bench_session_log(S, "hugbench: warning: %s: the run goes on without DDS\n", err);
  if (l->started) {
    rt->feed = &S->feed;
    rt->feed_verdicts = &S->feed_verdicts;
    rt->feed_period = 1.0 / o->dds_rate;
  }
}
