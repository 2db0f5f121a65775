/* The end of a run, in this order: the link put back up, the loop core
 * finished, the controller stopped, then the supply (the board is left
 * unpowered), the checks decided, the live feed, the Modbus server, the
 * writer and the bus. */
#include <signal.h>
#include <string.h>

#include "run_priv.h"

void bench_session_stop(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  bench_rt_t *rt = &S->rt;
  if (!S->link_is_up && o->bus == SES_BUS_SOCKETCAN)
    bench_session_link_set(canio_sock_fd(&S->sock), o->ifname, 1);
  int early = ses_stopping(S) || (S->ended && !S->not_rt); /* cut short, not merely judged */
  bench_rt_finish(rt, early ? 4 : 3);
  if (o->bus == SES_BUS_MEMORY && o->ctrl == SES_CTRL_INPROC) bench_session_inproc_cycle(S, 0);
  /* stopped by the run, or by someone else (a hung controller): it must see
   * the end */
  if (S->pid > 0 && (S->pid_stopped || S->ended)) kill(S->pid, SIGCONT);
  S->cstatus = 0;
  S->cstop = S->pid > 0 ? bench_session_controller_reap(S->pid, &S->cstatus) : -1;
  if (S->psu_on) bench_session_close_psu(S); /* after the controller has stopped */
  S->failed = 0;
  if (o->scn) {
    S->failed = bench_eval_finish(&S->eval, rt->state.t);
    int c;
    while ((c = bench_eval_take_decided(&S->eval)) >= 0)
      bench_rt_announce_check(rt, c);
  }
  if (S->live.started) { /* the loop has ended: this thread is the rings' producer now */
    bench_live_status_t st;
    bench_live_status_fill(&st, rt, o->lockstep ? NULL : &S->lat, early ? 4 : 3);
    bench_live_stop(&S->live, &st);
  }
  if (S->mb) {
    bench_mbio_stats(S->mb, &S->mb_stats);
    bench_mbio_stop(S->mb);
  }
  memset(&S->ss, 0, sizeof S->ss);
  if (o->bus == SES_BUS_SOCKETCAN) {
    canio_sock_stats(&S->sock, &S->ss);
    bench_session_canctl_end(S); /* the controller's state and counters at the end */
  }
  bench_writer_stop(&S->w);
  if (o->bus == SES_BUS_SOCKETCAN) canio_sock_close(&S->sock);
}
