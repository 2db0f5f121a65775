/* The lockstep clock: simulated time advances step by step, and at every
 * control cycle waits (up to o->grace of wall time) for the controller's
 * command set, so that a run repeats exactly.  Nothing here allocates. */
#include <math.h>
#include <poll.h>
#include <stdint.h>

#include "run_priv.h"

void ses_loop_lockstep(ses_t *S) {
  const ses_opts_t *o = S->o;
  bench_rt_t *rt = &S->rt;
  long nsteps = lround(o->duration / o->step);
  double done_at = -1.0;
  for (long i = 0; i < nsteps && !ses_stopping() && !S->op_stop; i++) {
    if (bench_rt_step(rt) != 0) {
      S->rc = BENCH_EXIT_FAIL;
      return;
    }
    ses_tl_after_step(S);
    if (S->psu_on) psu_link_service(&S->psu); /* the supply, before the next step */
    if (S->paused) ses_hold(S);
    if (!bench_rt_cycle_boundary(rt)) continue;
    ses_clock_devices(S);
    ses_clock_progress(S); /* every cycle: it looks at the wall clock and redraws twice a second */
    /* no command set to wait for: no controller, or one that is silenced or cut off */
    int excused = o->ctrl == SES_CTRL_NONE || S->ctl_silenced || !S->link_is_up || S->ctl_down;
    if (o->bus == SES_BUS_MEMORY) {
      if (o->ctrl == SES_CTRL_INPROC) ses_inproc_cycle(S, S->ctl_silenced || S->ctl_down);
      bench_rt_poll_bus(rt);
      if (!bench_rt_cycle_complete(rt) && !excused) bench_rt_cycle_late(rt);
    } else if (excused) {
      bench_rt_poll_bus(rt);
    } else {
      uint64_t deadline = mono_ns() + (uint64_t)llround(o->grace * 1e9);
      while (!bench_rt_cycle_complete(rt) && !ses_stopping()) {
        uint64_t now = mono_ns();
        if (now >= deadline) {
          bench_rt_cycle_late(rt);
          break;
        }
        struct pollfd p = {.fd = canio_sock_fd(&S->sock), .events = POLLIN};
        int ms = (int)((deadline - now) / 1000000u) + 1;
        if (poll(&p, 1, ms > 50 ? 50 : ms) > 0) bench_rt_poll_bus(rt);
        else canio_sock_poll_health(&S->sock);
      }
    }
    if (o->until_done && done_at < 0 && ses_mission_done(rt)) done_at = rt->state.t;
    if (done_at >= 0 && rt->state.t > done_at + 5.0) break;
  }
}
