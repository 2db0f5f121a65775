/* The lockstep clock: simulated time advances step by step, and at every
 * control cycle the bench waits for the controller's answer to the cycle's
 * BENCH_HEARTBEAT (its CTRL_HEARTBEAT echoing the SIM_TIME; the core holds
 * the commands until then and drops stale ones), so that a run repeats
 * exactly whatever the wall clock does.  There is no wall-clock fallback
 * that changes what is simulated: a controller that does not answer within
 * o->lockstep_timeout ends the run (SES_ECONTROLLER).  A new controller (the run's
 * start, a restart, a board powered again) and one the run kept silent
 * (after the silence) is first waited for with the start handshake:
 * BENCH_HEARTBEAT RUN_STATE 0 at the current SIM_TIME, every 100 ms of wall
 * time, until a CTRL_HEARTBEAT echoes that SIM_TIME (the answer to the
 * cycle's own heartbeat does too).  Nothing here allocates. */
#include <math.h>
#include <poll.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "run_priv.h"

#define HELLO_PERIOD_NS 100000000u /* the handshake's heartbeat, every 100 ms of wall time */
/* wake-ups without the answer before the wall clock is read */
#define SLOW_WAKES 8
#define WAIT_SLICE_MS 50 /* the child and the link are looked at this often */

/* "ID NAME AGE, ..." of the latest frames received (up to 5), for the
 * message of a controller that stopped answering. */
static void last_frames(const bench_rt_t *rt, char *out, size_t n) {
  bench_rx_note_t notes[BENCH_RX_NOTES];
  int k = bench_rt_rx_notes(rt, notes);
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  uint64_t now = (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
  size_t len = 0;
  out[0] = '\0';
  if (k == 0) snprintf(out, n, "none");
  for (int i = k - 1; i >= 0 && len < n; i--) { /* the latest first */
    const bench_rx_note_t *f = &notes[i];
    int m = f->flags & (CANIO_FLAG_EXT | CANIO_FLAG_ERR) ? -1 : canio_find(f->id);
    const char *name = f->flags & CANIO_FLAG_ERR ? "error frame"
                       : m >= 0                  ? canio_messages[m].name
                                                 : "unknown";
    char age[64];
    if (f->t_ns > 0 && now >= f->t_ns)
      snprintf(age, sizeof age, "%.1f s ago", (double)(now - f->t_ns) * 1e-9);
    else
      snprintf(age, sizeof age, "at SIM_TIME %.3f s", f->t_sim);
    len += (size_t)snprintf(out + len, n - len, "%s0x%03X %s %s", i == k - 1 ? "" : ", ",
                            (unsigned)f->id, name, age);
  }
}

/* In lockstep the record must not depend on how fast the writer thread
 * runs: a loaded machine may leave it unscheduled while the loop runs at
 * hundreds of times real time, and a full ring drops records (counted, but
 * lost).  So at each cycle boundary a ring more than half full is waited on
 * until the writer has drained it to a quarter: one cycle pushes far fewer
 * records than half a ring (the frame ring holds 65536; a cycle of the CRC
 * flood, the busiest shipped scenario, about 160).  Real time never waits
 * (its loop must not block on the writer). */
static void wait_for_writer(bench_session_t *S) {
  bench_ring_t *rings[3] = {&S->snaps, S->rt.frames, &S->events};
  for (int i = 0; i < 3; i++) {
    const bench_ring_t *r = rings[i];
    if (r == NULL || bench_ring_count(r) <= bench_ring_capacity(r) / 2) continue;
    S->writer_waits++;
    atomic_store(&S->w.loop_waiting, 1);
    while (bench_ring_count(r) > bench_ring_capacity(r) / 4 && !ses_stopping(S)) {
      struct timespec ts = {0, 1000000L};
      nanosleep(&ts, NULL);
    }
    atomic_store(&S->w.loop_waiting, 0);
  }
}

static void stopped_answering(bench_session_t *S, int hello, double waited) {
  const bench_rt_t *rt = &S->rt;
  char frames[512], what[160];
  last_frames(rt, frames, sizeof frames);
  if (S->o->bus == SES_BUS_MEMORY)
    snprintf(what, sizeof what, "the in-process controller gave no answer");
  else if (hello)
    snprintf(what, sizeof what, "waited %.1f s, BENCH_HEARTBEAT RUN_STATE 0 every 100 ms", waited);
  else
    snprintf(what, sizeof what, "waited %.1f s", waited);
  bench_session_end(
      S, SES_ECONTROLLER, "controller_stopped_answering",
      "controller stopped answering at cycle %llu (SIM_TIME %.3f s%s): %s; last frames "
      "received: %s",
      (unsigned long long)rt->counters.cycles, rt->state.t,
      hello ? rt->counters.cycles ? ", the handshake after a silence or a restart"
                                  : ", the start handshake"
            : "",
      what, frames);
}

/* Waits for the answer of the latest BENCH_HEARTBEAT (hello: the start
 * handshake, repeating the waiting heartbeat).  Returns 0 when it came, -1
 * when the run ends (the controller did not answer, its process ended, a
 * second sender, or the run was stopped). */
static int await_answer(bench_session_t *S, int hello) {
  const bench_session_opts_t *o = S->o;
  bench_rt_t *rt = &S->rt;
  /* The wall clock is read in the handshake, and otherwise only once the
   * answer is slow to come (a wait slice ran out, or many wake-ups went by
   * without it): where there is no vDSO (User-Mode Linux) a reading is a
   * system call, and the usual answer comes within one wake-up. */
  uint64_t timeout = (uint64_t)llround(o->lockstep_timeout * 1e9);
  uint64_t t0 = hello ? mono_ns() : 0, next_hello = t0, deadline = t0 + timeout;
  int hellos = 0, wakes = 0;
  for (;;) {
    if (o->bus == SES_BUS_MEMORY && o->ctrl == SES_CTRL_INPROC)
      bench_session_inproc_cycle(S, S->ctl_hung);
    bench_rt_poll_bus(rt);
    if (bench_session_bus_check(S)) return -1;
    if (bench_rt_cycle_complete(rt)) {
      if (hello) S->hello_pending = 0;
      return 0;
    }
    if (ses_stopping(S) || S->op_stop) return -1;
    if (!t0 && (wakes >= SLOW_WAKES || o->bus == SES_BUS_MEMORY)) {
      t0 = mono_ns();
      deadline = t0 + timeout;
    }
    uint64_t now = t0 ? mono_ns() : 0;
    if (hello && now >= next_hello) {   /* (again) a waiting heartbeat */
      bench_rt_hello(rt, hellos++ > 0); /* the copies: the same frame */
      next_hello = now + HELLO_PERIOD_NS;
      continue;
    }
    if (o->bus == SES_BUS_MEMORY) { /* in process the answer comes at once, or never */
      stopped_answering(S, hello, 0.0);
      return -1;
    }
    if (t0 && now >= deadline) {
      stopped_answering(S, hello, (double)(now - t0) * 1e-9);
      return -1;
    }
    int ms = WAIT_SLICE_MS;
    if (t0) {
      uint64_t until = deadline;
      if (hello && next_hello < until) until = next_hello;
      uint64_t left = (until - now + 999999u) / 1000000u;
      if (left < (uint64_t)ms) ms = (int)left;
    }
    struct pollfd p = {.fd = canio_sock_fd(&S->sock), .events = POLLIN};
    if (poll(&p, 1, ms) <= 0) {
      /* nothing for a while: a controller process that died is seen here */
      if (!t0) { /* the slice just waited counts */
        t0 = mono_ns() - (uint64_t)ms * 1000000u;
        deadline = t0 + timeout;
      }
      canio_sock_poll_health(&S->sock);
      if (bench_session_controller_check(S)) return -1;
    } else {
      wakes++;
    }
  }
}

void bench_session_loop_lockstep(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  bench_rt_t *rt = &S->rt;
  long nsteps = lround(o->duration / o->step);
  double done_at = -1.0;
  /* the start handshake, before simulated time starts */
  if (S->hello_pending && !bench_session_excused(S) && await_answer(S, 1) != 0) return;
  for (long i = 0; i < nsteps && !ses_stopping(S) && !S->op_stop && !S->ended; i++) {
    if (bench_rt_step(rt) != 0) {
      S->rc = SES_EFAIL;
      return;
    }
    bench_session_tl_after_step(S);
    if (S->psu_on) bench_psu_link_service(&S->psu); /* the supply, before the next step */
    if (S->paused) bench_session_hold(S);
    if (S->ended) return;
    if (!bench_rt_cycle_boundary(rt)) continue;
    bench_session_clock_devices(S); /* the controller checked, silenced, restarted; the link */
    /* the cycle's frames (bench_session_clock_devices sent them, unless it
     * ended the run) */
    bench_rt_flush(rt);
    if (S->ended) return;
    atomic_fetch_add(&S->w.cycles, 1);
    wait_for_writer(S);
    /* every cycle: it looks at the wall clock and redraws twice a second */
    bench_session_clock_progress(S);
    if (bench_session_excused(S)) {
      /* no answer to wait for: the run keeps the controller silent; an
       * answer that comes after all is stale.  Afterwards the controller is
       * met with the handshake: it may have missed the heartbeat of the
       * cycle that ends the silence (its receive queue full while it was
       * stopped, the link just up, a new process) */
      bench_rt_cycle_close(rt);
      S->hello_pending = 1;
      if (o->bus == SES_BUS_MEMORY && o->ctrl == SES_CTRL_INPROC)
        bench_session_inproc_cycle(S, S->ctl_silenced || S->ctl_down || S->ctl_hung);
      bench_rt_poll_bus(rt);
      if (bench_session_bus_check(S)) return;
    } else if (await_answer(S, S->hello_pending) != 0) {
      return;
    }
    if (o->until_done && done_at < 0 && bench_session_mission_done(rt)) done_at = rt->state.t;
    if (done_at >= 0 && rt->state.t > done_at + 5.0) break;
  }
}
