/* What both clocks share: the operator's pause, the device faults the clock
 * carries out between steps, the progress, the mission's end. */
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <sys/wait.h>
#include <time.h>

#include "run_priv.h"

/* The operator's pause (PAUSE coil), in either clock: simulated time, the
 * plant, the timeline and the checks stand still; every control period of
 * wall time a BENCH_HEARTBEAT with RUN_STATE 2 and the same SIM_TIME goes
 * out, and the controller's answers are taken (commands as received, its
 * heartbeat), so the board knows the bench is holding and neither side
 * times out.  The operator's writes are taken meanwhile (resume, stop, a
 * fault switch for the moment the run goes on).  Returns when resumed or
 * stopped. */
void ses_hold(ses_t *S) {
  bench_rt_t *rt = &S->rt;
  const ses_opts_t *o = S->o;
  uint64_t t0 = mono_ns(), next = t0, next_status = t0;
  uint64_t period = (uint64_t)llround(rt->cfg.control_period * 1e9);
  bench_rt_event(rt, BENCH_EV_PAUSE, 0, 0);
  S->pauses++;
  ses_push_status(S, 2);
  while (S->paused && !S->op_stop && !ses_stopping()) {
    uint64_t now = mono_ns();
    if (now >= next) {
      next += period;
      bench_rt_hold(rt);
      if (o->bus == SES_BUS_MEMORY && o->ctrl == SES_CTRL_INPROC) ses_inproc_cycle(S, S->ctl_silenced || S->ctl_down);
      bench_rt_poll_bus(rt);
      ses_clock_devices(S);
    }
    if (now >= next_status) {
      next_status += 500000000u;
      ses_push_status(S, 2);
    }
    mbio_cmd_t c;
    while (S->mb && bench_ring_pop(&S->mb_cmds, &c)) ses_mb_apply(S, &c);
    if (o->bus == SES_BUS_SOCKETCAN) {
      struct pollfd p = {.fd = canio_sock_fd(&S->sock), .events = POLLIN};
      if (poll(&p, 1, 5) > 0) bench_rt_poll_bus(rt);
    } else {
      struct timespec ts = {0, 2000000};
      nanosleep(&ts, NULL);
    }
  }
  uint64_t dt = mono_ns() - t0;
  S->paused_ns += dt;
  bench_rt_event(rt, BENCH_EV_RESUME, (int32_t)(dt / 1000000u > INT32_MAX ? INT32_MAX : dt / 1000000u), 0);
  ses_push_status(S, 1);
}

int ses_mission_done(const bench_rt_t *rt) {
  return rt->cmd.have_hb && (rt->cmd.state & 0x7F) == 7;
}

/* Device faults the clock carries out (outside the real-time core's step):
 * the controller silenced, the link down. */
void ses_clock_devices(ses_t *S) {
  const ses_opts_t *o = S->o;
  bench_rt_t *rt = &S->rt;
  int silent = bench_rt_fault_active(rt, BENCH_FAULT_CTRL_SILENT) ||
               (o->ctl_stop_at >= 0.0 && rt->state.t >= o->ctl_stop_at);
  if (S->pid > 0 && silent != S->pid_stopped) {
    kill(S->pid, silent ? SIGSTOP : SIGCONT);
    S->pid_stopped = silent;
  }
  S->ctl_silenced = silent;
  ses_ctl_power(S);
  /* a controller process that crashed, or on a board the supply no longer
   * powers: gone (SIGKILL), and started afresh when it is up again */
  if (o->ctrl == SES_CTRL_PROCESS && o->controller_cmd && S->ctl_started) {
    if (S->ctl_down && S->pid > 0) {
      kill(S->pid, SIGKILL);
      waitpid(S->pid, NULL, 0);
      S->pid = 0;
      S->pid_stopped = 0;
    } else if (!S->ctl_down && S->pid == 0) {
      S->pid = ses_controller_spawn(o); /* lockstep: listening before the next heartbeat */
      S->ctl_boots++;
    }
  }
  if (rt->link_want != S->link_is_up) {
    if (o->bus == SES_BUS_MEMORY) {
      S->mem.link_up = rt->link_want;
    } else if (ses_link_set(canio_sock_fd(&S->sock), o->ifname, rt->link_want) != 0) {
      S->link_errors++;
    }
    S->link_is_up = rt->link_want;
  }
  if (o->bus == SES_BUS_SOCKETCAN) canio_sock_poll_health(&S->sock);
}

void ses_clock_progress(ses_t *S) {
  const ses_opts_t *o = S->o;
  if (!o->progress) return;
  uint64_t now = mono_ns();
  if (now < S->next_progress) return;
  S->next_progress = now + 500000000u;
  o->progress(o->progress_ctx, S->rt.state.t, o->duration);
}
