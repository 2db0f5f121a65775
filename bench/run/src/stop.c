/* The end of a run, in this order: the link put back up, the loop core
 * finished, the controller stopped, then the supply (the board is left
 * unpowered), the checks decided, the live feed, the Modbus server, the
 * writer and the bus. */
#include <signal.h>
#include <string.h>

#include "run_priv.h"

void ses_stop(ses_t *S) {
  const ses_opts_t *o = S->o;
  bench_rt_t *rt = &S->rt;
  if (!S->link_is_up && o->bus == SES_BUS_SOCKETCAN)
    ses_link_set(canio_sock_fd(&S->sock), o->ifname, 1);
  int early = ses_stopping(S) || (S->ended && !S->not_rt); /* cut short, not merely judged */
  bench_rt_finish(rt, early ? 4 : 3);
  if (o->bus == SES_BUS_MEMORY && o->ctrl == SES_CTRL_INPROC) ses_inproc_cycle(S, 0);
  /* stopped by the run, or by someone else (a hung controller): it must see
   * the end */
  if (S->pid > 0 && (S->pid_stopped || S->ended)) kill(S->pid, SIGCONT);
  S->cstatus = 0;
  S->cstop = S->pid > 0 ? ses_controller_reap(S->pid, &S->cstatus) : -1;
  if (S->psu_on) ses_close_psu(S); /* after the controller has stopped */
  S->failed = 0;
  if (o->scn) {
    S->failed = scn_eval_finish(&S->eval, rt->state.t);
    int c;
    while ((c = scn_eval_take_decided(&S->eval)) >= 0)
      bench_rt_announce_check(rt, c);
  }
  if (S->live.started) { /* the loop has ended: this thread is the rings' producer now */
    live_status_t st;
    live_status_fill(&st, rt, o->lockstep ? NULL : &S->lat, early ? 4 : 3);
    live_stop(&S->live, &st);
  }
  if (S->mb) {
    mbio_stats(S->mb, &S->mb_stats);
    mbio_stop(S->mb);
  }
  memset(&S->ss, 0, sizeof S->ss);
  if (o->bus == SES_BUS_SOCKETCAN) {
    canio_sock_stats(&S->sock, &S->ss);
    ses_canctl_end(S); /* the controller's state and counters at the end */
  }
  bench_writer_stop(&S->w);
  if (o->bus == SES_BUS_SOCKETCAN) canio_sock_close(&S->sock);
}
