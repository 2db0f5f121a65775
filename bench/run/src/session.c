/* One bench run (hug/bench_session.h) as a sequence of stages on one run
 * object (bench_session_t, run_priv.h): set up, open, start the controller, run the
 * clock, stop, record, summarise.  The object is allocated here once and
 * freed here on every path; the stages live in the files run_priv.h
 * names.  Nothing here is process-wide: the stop token, the streams and
 * the error buffer are the caller's, per run. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "run_priv.h"

const char *bench_session_strerror(int status) {
  switch (status) {
  case SES_OK:
    return "ok";
  case SES_EFAIL:
    return "the run failed";
  case SES_EOPTS:
    return "invalid options";
  case SES_EINPUT:
    return "an input file is missing or malformed";
  case SES_EOUTPUT:
    return "the run directory cannot be written";
  case SES_ERECORD:
    return "the record could not be written in full";
  case SES_ECAN:
    return "the CAN interface cannot be opened or used";
  case SES_EINSTRUMENT:
    return "the power supply cannot be reached or set up";
  case SES_ECONTROLLER:
    return "the controller failed the run";
  case SES_ENOTRT:
    return "not real time";
  case SES_ENOTDONE:
    return "the controller did not report its mission done";
  case SES_ENOMEM:
    return "out of memory";
  case SES_EINTR:
    return "interrupted";
  default:
    return "unknown status";
  }
}

void bench_session_log(const bench_session_t *S, const char *fmt, ...) {
  FILE *f = S->o->log;
  if (!f) return;
  va_list ap;
  va_start(ap, fmt);
  vfprintf(f, fmt, ap);
  va_end(ap);
}

int bench_session_fail(bench_session_t *S, int code, const char *fmt, ...) {
  if (S->err[0]) return code;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(S->err, sizeof S->err, fmt, ap);
  va_end(ap);
  return code;
}

/* The run object and the storage it allocated (free(NULL) is nothing). */
static void ses_free(bench_session_t *S) {
  if (S->lock_fd >= 0) close(S->lock_fd);
  free(S->snaps_buf);
  free(S->frames_buf);
  free(S->events_buf);
  free(S->mb_cmds_buf);
  free(S->feed_buf);
  free(S->feed_verdicts_buf);
  free(S->feed_status_buf);
  free(S);
}

/* What the run returns: *res, and the status. */
static int ses_result(bench_session_t *S) {
  if (S->rc) return S->rc;
  if (ses_stopping(S)) return SES_EINTR;
  if (S->rec_failed)
    return bench_session_fail(S, SES_ERECORD, "%s: the record could not be written in full",
                              S->o->out);
  if (S->o->until_done && !bench_session_mission_done(&S->rt))
    return bench_session_fail(S, SES_ENOTDONE, "the controller did not report its mission done");
  return SES_OK;
}

/* The caller's copy of the error (err may be NULL). */
static void give_err(const char *msg, char *err, size_t errlen) {
  if (err && errlen) snprintf(err, errlen, "%s", msg);
}

static int session(const bench_session_opts_t *o, bench_session_result_t *res, int validate_only,
                   char *err, size_t errlen) {
  if (res) memset(res, 0, sizeof *res);
  give_err("", err, errlen);
  bench_session_t *S = calloc(1, sizeof *S); /* large: the core, the bus queues, the controller */
  if (!S) {
    give_err("out of memory", err, errlen);
    if (res) res->status = SES_ENOMEM;
    return SES_ENOMEM;
  }
  S->o = o;
  S->stop = o->stop ? o->stop : &S->stop_none;
  S->lock_fd = -1;
  S->spawn_fd = -1;
  S->link_is_up = 1;
  S->mem.link_up = 1;

  int rc =
      bench_session_setup(S); /* vehicle and model, controller configuration, loop core, timeline */
  if (!validate_only && rc == SES_OK)
    rc = bench_session_open(S); /* rings, run directory, bus, supply, writer */
  if (validate_only || rc != SES_OK) {
    give_err(S->err, err, errlen);
    if (res) res->status = rc;
    ses_free(S);
    return rc;
  }
  bench_session_open_modbus(S);
  bench_session_open_feed(S);
  bench_session_record_start(S);     /* copies; run.json as incomplete */
  bench_session_start_controller(S); /* once the bus is open */

  bench_rt_latency_reset(&S->lat);
  uint64_t loop_t0 = mono_ns();
  if (o->lockstep)
    bench_session_loop_lockstep(S);
  else
    bench_session_loop_realtime(S);
  S->ri.loop_wall_s = (double)(mono_ns() - loop_t0) * 1e-9;

  bench_session_stop(S);
  bench_session_record_end(S); /* run.json, verdicts.json */
  bench_session_summary(S);
  rc = ses_result(S);
  if (res) {
    res->status = rc;
    res->stop_signal = rc == SES_EINTR ? ses_stop_signal(S) : 0;
    res->failed = S->failed;
    res->verdict = S->verdict;
    res->simulated = S->rt.state.t;
  }
  give_err(S->err, err, errlen);
  ses_free(S);
  return rc;
}

int bench_session_run(const bench_session_opts_t *o, bench_session_result_t *res, char *err,
                      size_t errlen) {
  return session(o, res, 0, err, errlen);
}

int bench_session_validate(const bench_session_opts_t *o, char *err, size_t errlen) {
  return session(o, NULL, 1, err, errlen);
}
