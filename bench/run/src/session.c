/* One bench run (hug/bench_session.h) as a sequence of stages on one run
 * object (ses_t, run_priv.h): set up, open, start the controller, run the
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

const char *ses_strerror(int status) {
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

void ses_log(const ses_t *S, const char *fmt, ...) {
  FILE *f = S->o->log;
  if (!f) return;
  va_list ap;
  va_start(ap, fmt);
  vfprintf(f, fmt, ap);
  va_end(ap);
}

int ses_fail(ses_t *S, int code, const char *fmt, ...) {
  if (S->err[0]) return code;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(S->err, sizeof S->err, fmt, ap);
  va_end(ap);
  return code;
}

/* The run object and the storage it allocated (free(NULL) is nothing). */
static void ses_free(ses_t *S) {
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
static int ses_result(ses_t *S) {
  if (S->rc) return S->rc;
  if (ses_stopping(S)) return SES_EINTR;
  if (S->rec_failed)
    return ses_fail(S, SES_ERECORD, "%s: the record could not be written in full", S->o->out);
  if (S->o->until_done && !ses_mission_done(&S->rt))
    return ses_fail(S, SES_ENOTDONE, "the controller did not report its mission done");
  return SES_OK;
}

/* The caller's copy of the error (err may be NULL). */
static void give_err(const char *msg, char *err, size_t errlen) {
  if (err && errlen) snprintf(err, errlen, "%s", msg);
}

static int session(const ses_opts_t *o, ses_result_t *res, int validate_only, char *err,
                   size_t errlen) {
  if (res) memset(res, 0, sizeof *res);
  give_err("", err, errlen);
  ses_t *S = calloc(1, sizeof *S); /* large: the core, the bus queues, the controller */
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

  int rc = ses_setup(S); /* vehicle and model, controller configuration, loop core, timeline */
  if (!validate_only && rc == SES_OK)
    rc = ses_open(S); /* rings, run directory, bus, supply, writer */
  if (validate_only || rc != SES_OK) {
    give_err(S->err, err, errlen);
    if (res) res->status = rc;
    ses_free(S);
    return rc;
  }
  ses_open_modbus(S);
  ses_open_feed(S);
  ses_record_start(S);     /* copies; run.json as incomplete */
  ses_start_controller(S); /* once the bus is open */

  bench_latency_reset(&S->lat);
  uint64_t loop_t0 = mono_ns();
  if (o->lockstep)
    ses_loop_lockstep(S);
  else
    ses_loop_realtime(S);
  S->ri.loop_wall_s = (double)(mono_ns() - loop_t0) * 1e-9;

  ses_stop(S);
  ses_record_end(S); /* run.json, verdicts.json */
  ses_summary(S);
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

int ses_run(const ses_opts_t *o, ses_result_t *res, char *err, size_t errlen) {
  return session(o, res, 0, err, errlen);
}

int ses_validate(const ses_opts_t *o, char *err, size_t errlen) {
  return session(o, NULL, 1, err, errlen);
}
