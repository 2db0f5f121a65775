/* The real-time clock: a thread of its own (SCHED_FIFO, pinned if asked)
 * steps the loop core every o->step of wall time.  Nothing here allocates
 * (tests/test_rt.c); the memory is locked first. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include "run_priv.h"

/* The loop has ended: the thread serving its restarts stops serving. */
static void realtime_done(bench_session_t *S) {
  char q = 'q';
  if (S->spawn_fd >= 0 && write(S->spawn_fd, &q, 1) != 1)
    bench_session_log(S, "hugbench: warning: cannot end the controller's spawner\n");
}

static void *realtime_loop(void *arg) {
  bench_session_t *S = arg;
  const bench_session_opts_t *o = S->o;
  bench_rt_t *rt = &S->rt;
  S->warn[0] = '\0';
  if (o->priority > 0) {
    struct sched_param sp = {.sched_priority = o->priority};
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0)
      snprintf(S->warn, sizeof S->warn,
               "SCHED_FIFO %d not permitted (run as root or with CAP_SYS_NICE); ", o->priority);
  }
  if (o->cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET((size_t)o->cpu, &set);
    if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) != 0)
      snprintf(S->warn + strlen(S->warn), sizeof S->warn - strlen(S->warn),
               "cannot pin to CPU %d; ", o->cpu);
  }
  uint64_t period = (uint64_t)llround(o->step * 1e9);
  long nsteps = lround(o->duration / o->step);
  struct timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  double done_at = -1.0;
  for (long i = 0; i < nsteps && !ses_stopping(S) && !S->op_stop && !S->ended; i++) {
    next.tv_nsec += (long)period;
    while (next.tv_nsec >= 1000000000L) {
      next.tv_nsec -= 1000000000L;
      next.tv_sec++;
    }
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL) == EINTR &&
           !ses_stopping(S)) {
    }
    uint64_t target = (uint64_t)next.tv_sec * 1000000000u + (uint64_t)next.tv_nsec;
    uint64_t now = mono_ns();
    bench_rt_latency_add(&S->lat, now > target ? now - target : 0);
    if (bench_rt_step(rt) != 0) {
      S->rc = SES_EFAIL;
      break;
    }
    bench_session_tl_after_step(S);
    if (S->paused) {
      bench_session_hold(S);
      clock_gettime(CLOCK_MONOTONIC, &next); /* the period schedule starts again */
    }
    /* the in-process controller answers at once, in this thread: a board
     * whose commands arrive within one step */
    if (o->bus == SES_BUS_MEMORY && o->ctrl == SES_CTRL_INPROC && bench_rt_cycle_boundary(rt))
      bench_session_inproc_cycle(S, S->ctl_silenced || S->ctl_down || S->ctl_hung);
    if (i % 100 == 0) {
      bench_session_clock_devices(S);
      bench_session_clock_progress(S);
    }
    if (mono_ns() > target + period) S->lat.overruns++;
    if (o->until_done && done_at < 0 && bench_session_mission_done(rt)) done_at = rt->state.t;
    if (done_at >= 0 && rt->state.t > done_at + 5.0) break;
  }
  realtime_done(S);
  return NULL;
}

void bench_session_loop_realtime(bench_session_t *S) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    bench_session_log(S, "hugbench: warning: mlockall failed (%s): pages may fault in the loop\n",
                      strerror(errno));
  /* a controller the real-time thread restarts is forked here, by the
   * thread that started the first one (bench_session_controller_restart) */
  int sp[2] = {-1, -1};
  int serve = S->o->ctrl == SES_CTRL_PROCESS && S->ctl_started && pipe2(sp, O_CLOEXEC) == 0;
  if (serve) S->spawn_fd = sp[1];
  pthread_t th;
  if (pthread_create(&th, NULL, realtime_loop, S) != 0) {
    bench_session_log(S, "hugbench: cannot start the real-time thread\n");
    S->rc = SES_EFAIL;
  } else {
    if (serve) bench_session_controller_serve(S, sp[0]);
    pthread_join(th, NULL);
  }
  if (serve) {
    S->spawn_fd = -1;
    close(sp[0]);
    close(sp[1]);
    /* a start asked for as the loop ended: its controller is stopped with the run */
    pid_t late = atomic_exchange(&S->spawned, 0);
    if (S->spawn_pending && late != 0) S->pid = late;
    S->spawn_pending = 0;
  }
  if (S->warn[0]) bench_session_log(S, "hugbench: warning: %s\n", S->warn);
  bench_session_judge_realtime(S);
}

/* After the loop: a run whose loop fell behind is not real time -- its
 * verdict is error, SES_ENOTRT -- unless it already ended as an error of its
 * own (that reason stands) or was stopped. */
void bench_session_judge_realtime(bench_session_t *S) {
  char why[512];
  if (S->ended || S->rc || ses_stopping(S) || S->op_stop) return;
  if (!bench_rt_judge(&S->lat, &S->o->rt_limits, S->rt.cfg.control_period, why, sizeof why)) return;
  bench_session_end(S, SES_ENOTRT, "not_real_time", "not real time: %s", why);
  S->not_rt = 1;
}
