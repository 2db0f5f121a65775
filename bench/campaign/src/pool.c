/*
 * pool.c - one job pool: child processes, `jobs` at a time, their exits
 * collected through pidfds, their progress through pipes, SIGINT and
 * SIGTERM forwarded (hug/bench_pool.h).
 */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "hug/bench_pool.h"

/* The one signal-to-atomic bridge: the first SIGINT or SIGTERM caught. */
static volatile sig_atomic_t g_caught;

static void on_signal(int sig) {
  if (!g_caught) g_caught = sig;
}

int bench_pool_caught(void) {
  return g_caught;
}

int bench_pool_catch(bench_pool_signals_t *saved) {
  struct sigaction sa;
  bench_pool_signals_t dummy;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sa.sa_flags = SA_RESTART;
  sigemptyset(&sa.sa_mask);
  if (!saved) saved = &dummy;
  g_caught = 0;
  if (sigaction(SIGINT, &sa, &saved->old_int) != 0) return -1;
  if (sigaction(SIGTERM, &sa, &saved->old_term) != 0) {
    int e = errno;
    sigaction(SIGINT, &saved->old_int, NULL);
    errno = e;
    return -1;
  }
  return 0;
}

void bench_pool_release(const bench_pool_signals_t *saved) {
  if (saved) {
    sigaction(SIGINT, &saved->old_int, NULL);
    sigaction(SIGTERM, &saved->old_term, NULL);
  }
  g_caught = 0;
}

const char *bench_pool_strerror(int code) {
  switch (code) {
  case BENCH_POOL_OK:
    return "ok";
  case BENCH_POOL_EINVAL:
    return "invalid argument";
  case BENCH_POOL_ESIGNAL:
    return "interrupted by a signal";
  case BENCH_POOL_ESTOPPED:
    return "stopped";
  default:
    return "unknown error";
  }
}

double bench_pool_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

double bench_pool_eta(const bench_pool_t *p, double now) {
  if (!p || p->ended == 0) return 0.0;
  return (now - p->t_start) / p->ended * (p->n - p->ended);
}

void bench_pool_progress(void *child, double at, double of) {
  const bench_pool_child_t *ch = child;
  char b[64];
  int n = snprintf(b, sizeof b, "%.1f %.1f\n", at, of);
  if (ch && ch->fd >= 0 && n > 0 && (size_t)n < sizeof b && write(ch->fd, b, (size_t)n) < 0) {
    /* the pool is gone: nothing to tell */
  }
}

int bench_pool_init(bench_pool_t *p, const bench_pool_cfg_t *cfg, bench_pool_job_t *job,
                    unsigned n) {
  if (!p || !cfg || !cfg->child || (n > 0 && !job) || cfg->jobs < 1 ||
      cfg->jobs > BENCH_POOL_MAX_JOBS)
    return BENCH_POOL_EINVAL;
  memset(p, 0, sizeof *p);
  p->cfg = *cfg;
  p->job = job;
  p->n = n;
  for (unsigned i = 0; i < n; i++) {
    memset(&job[i], 0, sizeof job[i]);
    job[i].state = BENCH_POOL_WAITING;
    job[i].slot = -1;
  }
  for (int k = 0; k < BENCH_POOL_MAX_JOBS; k++)
    p->slot[k].pidfd = p->slot[k].fd = -1;
  return BENCH_POOL_OK;
}

static void stop(bench_pool_t *p, int by_callback) {
  if (by_callback) p->by_callback = 1;
  p->stopped = 1;
}

/* The end of job i: its counts, then the caller's callback. */
static void finish(bench_pool_t *p, unsigned i, bench_pool_state_t st) {
  p->job[i].state = st;
  if (st == BENCH_POOL_ENDED) p->ended++;
  p->done++;
  if (p->cfg.ended && p->cfg.ended(p->cfg.ctx, p, i) != 0) stop(p, 1);
}

/* In the child of slot k: the pool's descriptors closed, dies with the
 * parent, the caller's handlers and mask, then the job. */
static void run_child(bench_pool_t *p, int k, pid_t parent, int wfd) {
  for (int s = 0; s < BENCH_POOL_MAX_JOBS; s++) {
    if (p->slot[s].pid == 0 || s == k) continue;
    if (p->slot[s].fd >= 0) close(p->slot[s].fd);
    if (p->slot[s].pidfd >= 0) close(p->slot[s].pidfd);
  }
  if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent) _exit(128 + SIGTERM);
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = p->cfg.child_signal ? p->cfg.child_signal : SIG_DFL;
  sa.sa_flags = SA_RESTART;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  sigprocmask(SIG_SETMASK, &p->mask, NULL);
  bench_pool_child_t ch = {p->slot[k].job, k, wfd};
  _exit(p->cfg.child(p->cfg.ctx, &ch, p->slot[k].job));
}

/* Forks job i into slot k.  0, or -1 (errno). */
static int fork_job(bench_pool_t *p, unsigned i, int k) {
  int fd[2];
  if (pipe2(fd, O_CLOEXEC) != 0) return -1;
  fflush(stdout);
  fflush(stderr);
  pid_t parent = getpid();
  p->slot[k].job = i;
  pid_t pid = fork();
  if (pid < 0) {
    int e = errno;
    close(fd[0]);
    close(fd[1]);
    errno = e;
    return -1;
  }
  if (pid == 0) {
    close(fd[0]);
    run_child(p, k, parent, fd[1]);
  }
  close(fd[1]);
  fcntl(fd[0], F_SETFL, O_NONBLOCK);
  bench_pool_slot_t *s = &p->slot[k];
  s->pid = pid;
  s->fd = fd[0];
  /* a pidfd polls readable once the child has ended (-1: polled by waitpid) */
  s->pidfd = (int)syscall(SYS_pidfd_open, pid, 0);
  s->nline = 0;
  return 0;
}

/* Starts jobs while a slot is free; once stopped, the rest are not run. */
static void start_ready(bench_pool_t *p) {
  while (!p->stopped && p->running < (unsigned)p->cfg.jobs && p->next < p->n) {
    unsigned i = p->next++;
    int k = 0;
    while (p->slot[k].pid != 0)
      k++;
    p->job[i].slot = k;
    if (p->cfg.prepare && p->cfg.prepare(p->cfg.ctx, p, i) != 0) {
      p->job[i].state = BENCH_POOL_NOT_RUN;
      p->done++;
      stop(p, 1);
      break;
    }
    p->job[i].t_start = bench_pool_now();
    if (fork_job(p, i, k) != 0) {
      p->job[i].error = errno;
      p->job[i].t_end = p->job[i].t_start;
      finish(p, i, BENCH_POOL_FAILED);
      continue;
    }
    p->job[i].state = BENCH_POOL_RUNNING;
    p->running++;
  }
  if (p->stopped)
    for (; p->next < p->n; p->next++) {
      p->job[p->next].state = BENCH_POOL_NOT_RUN;
      p->done++;
    }
}

/* Reads what slot k's pipe holds: "AT OF" lines into its job's record. */
static void read_progress(bench_pool_t *p, int k) {
  bench_pool_slot_t *s = &p->slot[k];
  bench_pool_job_t *j = &p->job[s->job];
  char b[256];
  for (;;) {
    ssize_t n = read(s->fd, b, sizeof b);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0 || errno != EAGAIN) {
        close(s->fd);
        s->fd = -1;
      }
      return;
    }
    for (ssize_t c = 0; c < n; c++) {
      if (b[c] == '\n') {
        double at, of;
        s->line[s->nline] = '\0';
        if (sscanf(s->line, "%lf %lf", &at, &of) == 2) j->at = at, j->of = of;
        s->nline = 0;
      } else if (s->nline < sizeof s->line - 1) {
        s->line[s->nline++] = b[c];
      }
    }
  }
}

/* Collects slot k's child when it has ended (blocking only when ready says
 * its pidfd is readable).  1 when collected. */
static int reap(bench_pool_t *p, int k, int ready) {
  bench_pool_slot_t *s = &p->slot[k];
  int st;
  pid_t r;
  do
    r = waitpid(s->pid, &st, ready ? 0 : WNOHANG);
  while (r < 0 && errno == EINTR);
  if (r != s->pid) return 0;
  unsigned i = s->job;
  bench_pool_job_t *j = &p->job[i];
  if (s->fd >= 0) read_progress(p, k); /* what it wrote before it ended */
  if (s->fd >= 0) close(s->fd);
  if (s->pidfd >= 0) close(s->pidfd);
  s->fd = s->pidfd = -1;
  s->pid = 0;
  j->status = st;
  j->t_end = bench_pool_now();
  j->wall = j->t_end - j->t_start;
  p->running--;
  finish(p, i, BENCH_POOL_ENDED);
  return 1;
}

/* Waits (ppoll, the caller's mask) for a pipe, an exit or a signal, then
 * reads the pipes and collects the exits, in job order. */
static void wait_events(bench_pool_t *p) {
  struct pollfd pf[2 * BENCH_POOL_MAX_JOBS];
  int who[2 * BENCH_POOL_MAX_JOBS], np = 0, unpolled = 0;
  for (int k = 0; k < p->cfg.jobs; k++) {
    bench_pool_slot_t *s = &p->slot[k];
    if (s->pid == 0) continue;
    if (s->fd >= 0) pf[np] = (struct pollfd){s->fd, POLLIN, 0}, who[np++] = k;
    if (s->pidfd >= 0)
      pf[np] = (struct pollfd){s->pidfd, POLLIN, 0}, who[np++] = -1 - k;
    else
      unpolled = 1;
  }
  int ms = p->cfg.tick_ms;
  if (unpolled && (ms < 0 || ms > 50)) ms = 50; /* no pidfd: looked at every 50 ms */
  struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
  int r = ppoll(pf, (nfds_t)np, ms < 0 ? NULL : &ts, &p->mask);
  unsigned char ready[BENCH_POOL_MAX_JOBS] = {0};
  for (int q = 0; r > 0 && q < np; q++) {
    if (!pf[q].revents) continue;
    if (who[q] >= 0)
      read_progress(p, who[q]);
    else
      ready[-1 - who[q]] = 1;
  }
  /* the exits in the order of the jobs (slots are reused in any order) */
  int order[BENCH_POOL_MAX_JOBS], no = 0;
  for (int k = 0; k < p->cfg.jobs; k++) {
    if (p->slot[k].pid == 0 || !(ready[k] || p->slot[k].pidfd < 0)) continue;
    int q = no++;
    for (; q > 0 && p->slot[order[q - 1]].job > p->slot[k].job; q--)
      order[q] = order[q - 1];
    order[q] = k;
  }
  for (int q = 0; q < no; q++)
    reap(p, order[q], ready[order[q]]);
}

int bench_pool_run(bench_pool_t *p) {
  if (!p || !p->cfg.child) return BENCH_POOL_EINVAL;
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  sigprocmask(SIG_BLOCK, &block, &p->mask);
  p->t_start = bench_pool_now();
  for (;;) {
    if (g_caught && !p->signal && !p->by_callback) p->signal = g_caught;
    if (g_caught) stop(p, 0);
    start_ready(p); /* a prepare or ended callback may stop the pool here */
    if (p->stopped && !p->forwarded) {
      int sig = p->cfg.forward ? p->cfg.forward : p->signal ? p->signal : SIGTERM;
      p->forwarded = 1;
      for (int k = 0; k < p->cfg.jobs; k++)
        if (p->slot[k].pid != 0) kill(p->slot[k].pid, sig);
    }
    if (p->running == 0 && (p->stopped || p->next == p->n)) break;
    if (p->running > 0) wait_events(p);
    if (p->cfg.tick) p->cfg.tick(p->cfg.ctx, p, bench_pool_now());
  }
  sigprocmask(SIG_SETMASK, &p->mask, NULL); /* a signal pending meanwhile is taken here */
  if (g_caught && !p->signal && !p->by_callback) p->signal = g_caught;
  return p->by_callback ? BENCH_POOL_ESTOPPED : p->signal ? BENCH_POOL_ESIGNAL : BENCH_POOL_OK;
}
