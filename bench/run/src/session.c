/* One bench run (hug/bench_session.h) as a sequence of stages on one run
 * object (ses_t, run_priv.h): set up, open, start the controller, run the
 * clock, stop, record, summarise.  The object is allocated here once and
 * freed here on every path; the stages live in the files run_priv.h
 * names. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "run_priv.h"

/* set by a signal handler (main thread), read by the real-time thread: a
 * lock-free atomic (async-signal-safe, and no data race between threads) */
static _Atomic int g_stop, g_stop_sig;

void ses_request_stop(int sig) {
  if (!g_stop) g_stop_sig = sig;
  g_stop = 1;
}

int ses_stopping(void) {
  return g_stop;
}

int ses_stop_signal(void) {
  return g_stop_sig;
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

/* What the run returns: *res, and the exit code. */
static int ses_result(const ses_t *S, ses_result_t *res) {
  if (res) {
    res->rc = S->rc;
    res->failed = S->failed;
    res->verdict = S->verdict;
    res->simulated = S->rt.state.t;
  }
  if (S->rc) return S->rc;
  if (ses_stopping()) return BENCH_EXIT_SIGNAL + ses_stop_signal();
  if (S->rec_failed) {
    fprintf(stderr, "hugbench: %s: the record could not be written in full (exit %d)\n", S->o->out,
            BENCH_EXIT_OUTPUT);
    return BENCH_EXIT_OUTPUT;
  }
  if (S->o->until_done && !ses_mission_done(&S->rt)) {
    fprintf(stderr, "hugbench run: the controller did not report its mission done\n");
    return BENCH_EXIT_FAIL;
  }
  return BENCH_EXIT_OK;
}

static int session(const ses_opts_t *o, ses_result_t *res, int validate_only) {
  if (res) memset(res, 0, sizeof *res);
  ses_t *S = calloc(1, sizeof *S); /* large: the core, the bus queues, the controller */
  if (!S) {
    fprintf(stderr, "hugbench: out of memory\n");
    return BENCH_EXIT_FAIL;
  }
  S->o = o;
  S->lock_fd = -1;
  S->spawn_fd = -1;
  S->link_is_up = 1;
  S->mem.link_up = 1;

  int rc = ses_setup(S); /* vehicle and model, controller configuration, loop core, timeline */
  if (validate_only || rc != BENCH_EXIT_OK) {
    ses_free(S);
    return rc;
  }
  rc = ses_open(S); /* rings, run directory, bus, supply, writer */
  if (rc != BENCH_EXIT_OK) {
    ses_free(S);
    return rc;
  }
  ses_open_modbus(S);
  ses_open_feed(S);
  ses_record_start(S);     /* copies; run.json as incomplete */
  ses_start_controller(S); /* once the bus is open */

  bench_latency_reset(&S->lat);
  uint64_t loop_t0 = mono_ns();
  if (o->lockstep) ses_loop_lockstep(S);
  else ses_loop_realtime(S);
  S->ri.loop_wall_s = (double)(mono_ns() - loop_t0) * 1e-9;

  ses_stop(S);
  ses_record_end(S); /* run.json, verdicts.json */
  ses_summary(S);
  rc = ses_result(S, res);
  ses_free(S);
  return rc;
}

int ses_run(const ses_opts_t *o, ses_result_t *res) {
  return session(o, res, 0);
}

int ses_validate(const ses_opts_t *o) {
  return session(o, NULL, 1);
}
