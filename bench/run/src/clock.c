/* What both clocks share: the operator's pause, the device faults the clock
 * carries out between steps, the progress, the mission's end. */
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <sys/wait.h>
#include <time.h>

#include "run_priv.h"

/* The run ends early, as an error of its own (rc, a SES_E* code): the
 * message goes to the log at once and into the record (run.json's end_reason and
 * end_message, the verdict's reason, the summary).  The first reason
 * stands. */
void bench_session_end(bench_session_t *S, int rc, const char *reason, const char *fmt, ...) {
  if (S->ended) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(S->end_msg, sizeof S->end_msg, fmt, ap);
  va_end(ap);
  S->ended = 1;
  S->end_reason = reason;
  S->rc = rc;
  char e[2048];
  bench_session_log(S, "hugbench: %s\n", bench_session_escape(e, sizeof e, S->end_msg));
}

/* After a drain of the bus: a frame of the bench's own messages means a
 * second sender on the bus (another bench, a canplayer replay).  Lockstep:
 * the run ends (its frames would pace, answer or confuse the run); real
 * time: counted and reported.  Returns 1 when the run ends. */
int bench_session_bus_check(bench_session_t *S) {
  const bench_rt_t *rt = &S->rt;
  if (!rt->counters.foreign_frames || !S->o->lockstep) return 0;
  int k = canio_find(rt->foreign_id);
  bench_session_end(
      S, SES_ECONTROLLER, "second_sender",
      "a second sender on %s: %s 0x%03X was received at SIM_TIME %.3f s; another bench "
      "or a replay is on this bus",
      S->o->bus == SES_BUS_MEMORY ? "the in-process bus" : S->o->ifname,
      k >= 0 ? canio_messages[k].name : "?", (unsigned)rt->foreign_id, rt->foreign_t);
  return 1;
}

/* Lockstep: a cycle with no answer to wait for -- no controller, or one the
 * run itself keeps silent (controller_silent, crashed or unpowered, the
 * link down).  (The operator's pause is the other: bench_session_hold, which waits
 * for nothing.) */
int bench_session_excused(const bench_session_t *S) {
  return S->o->ctrl == SES_CTRL_NONE || S->ctl_silenced || !S->link_is_up || S->ctl_down;
}

/* The operator's pause (PAUSE coil), in either clock: simulated time, the
 * plant, the timeline and the checks stand still; every control period of
 * wall time a BENCH_HEARTBEAT with RUN_STATE 2 and the same SIM_TIME goes
 * out, and the controller's answers are taken (in lockstep those that echo
 * it), so the board knows the bench is holding and neither side times out;
 * nothing is waited for.  The operator's writes are taken meanwhile (resume, stop, a
 * fault switch for the moment the run goes on).  Returns when resumed or
 * stopped, or when the pause outlasted o->max_pause (the run then ends as
 * an error, "pause_limit"). */
void bench_session_hold(bench_session_t *S) {
  bench_rt_t *rt = &S->rt;
  const bench_session_opts_t *o = S->o;
  uint64_t t0 = mono_ns(), next = t0, next_status = t0;
  uint64_t period = (uint64_t)llround(rt->cfg.control_period * 1e9);
  bench_rt_event(rt, BENCH_EV_PAUSE, 0, 0);
  S->pauses++;
  bench_session_push_status(S, 2);
  uint64_t limit = o->max_pause > 0 ? (uint64_t)llround(o->max_pause * 1e9) : 0;
  while (S->paused && !S->op_stop && !ses_stopping(S) && !S->ended) {
    uint64_t now = mono_ns();
    if (limit && now - t0 >= limit) { /* nobody resumes: the run must not hang on */
      uint64_t ms = (now - t0) / 1000000u;
      bench_rt_event(rt, BENCH_EV_PAUSE_LIMIT, (int32_t)(ms > INT32_MAX ? INT32_MAX : ms), 0);
      bench_session_end(
          S, SES_EFAIL, "pause_limit",
          "paused for longer than --max-pause (%g s) over Modbus: the run ends as an error",
          o->max_pause);
      break;
    }
    if (now >= next) {
      next += period;
      bench_rt_hold(rt);
      if (o->bus == SES_BUS_MEMORY && o->ctrl == SES_CTRL_INPROC)
        bench_session_inproc_cycle(S, S->ctl_silenced || S->ctl_down || S->ctl_hung);
      bench_rt_poll_bus(rt);
      if (bench_session_bus_check(S)) break;
      bench_session_clock_devices(S);
    }
    if (now >= next_status) {
      next_status += 500000000u;
      bench_session_push_status(S, 2);
    }
    bench_mbio_cmd_t c;
    while (S->mb && bench_ring_pop(&S->mb_cmds, &c))
      bench_session_mb_apply(S, &c);
    if (o->bus == SES_BUS_SOCKETCAN) {
      struct pollfd p = {.fd = canio_sock_fd(&S->sock), .events = POLLIN};
      if (poll(&p, 1, 5) > 0) bench_rt_poll_bus(rt);
      if (bench_session_bus_check(S)) break;
    } else {
      struct timespec ts = {0, 2000000};
      nanosleep(&ts, NULL);
    }
  }
  uint64_t dt = mono_ns() - t0;
  S->paused_ns += dt;
  bench_rt_event(rt, BENCH_EV_RESUME,
                 (int32_t)(dt / 1000000u > INT32_MAX ? INT32_MAX : dt / 1000000u), 0);
  bench_session_push_status(S, 1);
}

int bench_session_mission_done(const bench_rt_t *rt) {
  return rt->cmd.have_hb && (rt->cmd.state & 0x7F) == 7;
}

/* In lockstep the controller's process and the interface's health are
 * looked at every this many control cycles (and whenever an answer is slow
 * to come, bench_session_loop_lockstep), not every cycle: over a virtual bus the two
 * system calls of a health check and the waitpid() were a third of the
 * loop's.  A controller that ended stops answering, so the run ends at the
 * same cycle either way. */
#define SES_CHECK_CYCLES 10

/* Device faults the clock carries out (outside the real-time core's step),
 * every control cycle: the controller process checked (an exit the run did
 * not cause ends it), silenced or hung, crashed and restarted; the link
 * down. */
void bench_session_clock_devices(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  bench_rt_t *rt = &S->rt;
  int check = !o->lockstep || rt->counters.cycles % SES_CHECK_CYCLES == 0;
  if (check && bench_session_controller_check(S)) return;
  int silent = bench_rt_fault_active(rt, BENCH_FAULT_CTRL_SILENT) ||
               (o->ctl_stop_at >= 0.0 && rt->state.t >= o->ctl_stop_at);
  int hung = bench_rt_fault_active(rt, BENCH_FAULT_CTRL_HANG);
  if (S->pid > 0 && (silent || hung) != S->pid_stopped) {
    kill(S->pid, silent || hung ? SIGSTOP : SIGCONT);
    S->pid_stopped = silent || hung;
  }
  S->ctl_silenced = silent;
  S->ctl_hung = hung;
  bench_session_ctl_power(S);
  /* a controller process that crashed, or on a board the supply no longer
   * powers: gone (SIGKILL), and started afresh when it is up again */
  if (o->ctrl == SES_CTRL_PROCESS && S->ctl_started) {
    pid_t got = S->spawn_pending ? atomic_exchange(&S->spawned, 0) : 0;
    if (got != 0) { /* the start bench_session_controller_restart asked for */
      S->pid = got;
      S->spawn_pending = 0;
    }
    if (S->spawn_pending) {
      /* the new controller is being started */
    } else if (S->ctl_down && S->pid > 0) {
      kill(S->pid, SIGKILL);
      waitpid(S->pid, NULL, 0);
      S->pid = 0;
      S->pid_stopped = 0;
    } else if (!S->ctl_down && S->pid == 0) {
      bench_rt_flush(
          rt); /* the cycle's frames went out before it: a new controller starts after them */
      bench_session_controller_restart(S); /* lockstep: listening before the next heartbeat */
      S->ctl_boots++;
      S->hello_pending = 1; /* lockstep: the handshake before its first cycle, no sleep */
    }
  }
  /* lockstep (hold_cycle): the frames that end the cycle, its heartbeat
   * last, go out now: after the controller was stopped or killed, so that
   * it cannot answer a heartbeat it is about to lose however the host
   * schedules it, and before the link changes */
  bench_rt_flush(rt);
  if (rt->link_want != S->link_is_up) {
    if (o->bus == SES_BUS_MEMORY) {
      S->mem.link_up = rt->link_want;
    } else if (bench_session_link_set(canio_sock_fd(&S->sock), o->ifname, rt->link_want) != 0) {
      S->link_errors++;
    }
    S->link_is_up = rt->link_want;
    check = 1; /* the interface's state at once */
    /* up again: the cycle's heartbeat went nowhere, so the controller is
     * met with the handshake (lockstep), as after a restart */
    if (S->link_is_up) S->hello_pending = 1;
  }
  if (check && o->bus == SES_BUS_SOCKETCAN) canio_sock_poll_health(&S->sock);
}

void bench_session_clock_progress(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  if (!o->progress) return;
  uint64_t now = mono_ns();
  if (now < S->next_progress) return;
  S->next_progress = now + 500000000u;
  o->progress(o->progress_ctx, S->rt.state.t, o->duration);
}
