/*
 * hug/bench_pool.h - one job pool: N jobs, each a child process, at most
 * `jobs` at a time, for `hugbench suite -j` and `hugbench campaign run -j`.
 *
 * The caller owns everything: the pool (bench_pool_t), its configuration
 * and the array of job records (one bench_pool_job_t per job, in the
 * caller's order; the results stay there, by index, whatever order the
 * jobs end in).  bench_pool_run() starts jobs 0, 1, ... in order while
 * fewer than `jobs` run, each in the lowest free slot (0 .. jobs - 1: a
 * job's interface, its port), collects every exit (waitpid) and reads what
 * each child reports of its progress (bench_pool_progress()).
 *
 * A job is a function run in a child of fork(): it may do its work there
 * (a scenario run) or exec a program (a `hugbench test`).  The child ends
 * with the pool's process (PR_SET_PDEATHSIG SIGTERM, so a `kill -9` of the
 * runner leaves no job running); its SIGINT and SIGTERM handlers are
 * cfg.child_signal (NULL: the default action) and its signal mask the one
 * bench_pool_run() was called with.
 *
 * Signals: bench_pool_catch() installs the pool's handler of SIGINT and
 * SIGTERM, which only records the first signal (the process's one
 * signal-to-atomic bridge, bench_pool_caught()).  Once a signal is caught,
 * or a callback asks the pool to stop, no job starts any more (the jobs
 * not started are BENCH_POOL_NOT_RUN), every running child gets
 * cfg.forward (0: the signal caught; SIGTERM when a callback stopped it)
 * once, and bench_pool_run() returns when the last running one has been
 * collected: what ended is kept, so a caller can run the rest again later
 * (campaign resume).
 *
 * Linux (pidfd_open, ppoll, prctl).  For a single-threaded process: it
 * blocks SIGINT and SIGTERM outside its waits (ppoll) while it runs and
 * restores the mask after.  Blocks until every started job has ended; no
 * allocation.
 */
#ifndef HUG_BENCH_POOL_H
#define HUG_BENCH_POOL_H

#include <signal.h>
#include <stddef.h>
#include <sys/types.h>

#ifdef __cplusplus
extern "C" {
#endif

#define BENCH_POOL_MAX_JOBS 64 /* jobs at a time */

enum {
  BENCH_POOL_OK = 0,       /* every job was started (or failed to start) and collected */
  BENCH_POOL_EINVAL = -1,  /* a NULL argument, jobs outside 1 .. BENCH_POOL_MAX_JOBS, no child */
  BENCH_POOL_ESIGNAL = -2, /* stopped by SIGINT or SIGTERM (bench_pool_t.signal) */
  BENCH_POOL_ESTOPPED = -3 /* stopped by a callback (it says why); before a signal */
};
/* A short text for a BENCH_POOL_* code; static. */
const char *bench_pool_strerror(int code);

typedef enum {
  BENCH_POOL_WAITING = 0, /* not started yet */
  BENCH_POOL_RUNNING,
  BENCH_POOL_ENDED,  /* its exit collected: status */
  BENCH_POOL_FAILED, /* it could not be started (pipe, fork): error */
  BENCH_POOL_NOT_RUN /* the pool stopped before it started */
} bench_pool_state_t;

/* One job's record; bench_pool_init() clears it. */
typedef struct {
  bench_pool_state_t state;
  int status;            /* ENDED: the wait status (WIFEXITED, WEXITSTATUS, ...) */
  int error;             /* FAILED: the errno of the start */
  int slot;              /* the slot it ran in (0 .. jobs - 1), -1 before */
  double at, of;         /* its last progress report (0.1 resolution), 0 0 before any */
  double t_start, t_end; /* bench_pool_now() when it started, when its exit was collected */
  double wall;           /* t_end - t_start (s) */
} bench_pool_job_t;

/* What a child is given: its job and slot, and where it reports progress. */
typedef struct {
  unsigned job;
  int slot;
  int fd; /* the write end of its progress pipe (O_CLOEXEC) */
} bench_pool_child_t;

typedef struct bench_pool bench_pool_t;

typedef struct {
  int jobs;    /* at a time, 1 .. BENCH_POOL_MAX_JOBS */
  int forward; /* the signal the running children get on a stop; 0: the one caught */
  int tick_ms; /* tick is called after every wait, which lasts at most this (-1: until a job
                  ends, reports progress or a signal comes) */
  void (*child_signal)(int sig); /* the children's SIGINT and SIGTERM handler; NULL: default */
  /* In the parent, just before job i is forked (its slot chosen): nonzero
   * stops the pool (job i is then NOT_RUN).  May be NULL. */
  int (*prepare)(void *ctx, bench_pool_t *p, unsigned i);
  /* In the child: the job; what it returns is the child's exit status
   * (_exit).  It may exec instead of returning.  Required. */
  int (*child)(void *ctx, const bench_pool_child_t *ch, unsigned i);
  /* In the parent, once job i is ENDED or FAILED (p->job[i] says how; the
   * counts include it): nonzero stops the pool.  May be NULL. */
  int (*ended)(void *ctx, bench_pool_t *p, unsigned i);
  /* In the parent, after each wait and the exits it collected.  May be NULL. */
  void (*tick)(void *ctx, bench_pool_t *p, double now);
  void *ctx;
} bench_pool_cfg_t;

/* A running job's slot: private to the pool. */
typedef struct {
  unsigned job;
  pid_t pid; /* 0: the slot is free */
  int pidfd, fd;
  char line[64];
  size_t nline;
} bench_pool_slot_t;

struct bench_pool {
  bench_pool_cfg_t cfg;
  bench_pool_job_t *job; /* the caller's n records */
  unsigned n;
  /* read-only for the caller */
  unsigned running, ended, done; /* done: ENDED, FAILED or NOT_RUN */
  unsigned next;                 /* the next job to start */
  int signal;                    /* the signal that stopped the pool, or 0 */
  int stopped;                   /* 1 once it stops (a signal or a callback) */
  int by_callback;               /* a callback stopped it */
  double t_start;                /* bench_pool_now() when bench_pool_run() began */
  /* private */
  int forwarded;
  sigset_t mask; /* the caller's signal mask */
  bench_pool_slot_t slot[BENCH_POOL_MAX_JOBS];
};

/* Sets up p for the n jobs of records job[0 .. n-1] (cleared: WAITING, slot
 * -1) with a copy of cfg.  BENCH_POOL_OK, or BENCH_POOL_EINVAL (p
 * unchanged).  n may be 0. */
int bench_pool_init(bench_pool_t *p, const bench_pool_cfg_t *cfg, bench_pool_job_t *job,
                    unsigned n);

/* Runs the jobs of p to their end (or until a stop; see above).
 * BENCH_POOL_OK, BENCH_POOL_ESIGNAL, BENCH_POOL_ESTOPPED, or
 * BENCH_POOL_EINVAL (nothing started).  A job whose pipe or fork fails is
 * FAILED (ended is called) and the others go on.  Call it once per
 * bench_pool_init(). */
int bench_pool_run(bench_pool_t *p);

/* The estimated time left (s) at time now: the mean time per collected exit
 * so far times the jobs not collected, (now - t_start) / ended * (n - ended);
 * 0 before the first exit. */
double bench_pool_eta(const bench_pool_t *p, double now);

/* CLOCK_MONOTONIC in seconds. */
double bench_pool_now(void);

/* In a child: reports progress `at` of `of` (a time, a count) to the pool,
 * as a line "AT OF" with one decimal each (the parent's record keeps that
 * resolution).  child is a const bench_pool_child_t *; the signature is a
 * progress callback's (bench_session_opts_t.progress).  Async-signal-unsafe
 * (snprintf); a write to a pool that is gone is ignored. */
void bench_pool_progress(void *child, double at, double of);

/* The SIGINT and SIGTERM actions bench_pool_catch() replaced. */
typedef struct {
  struct sigaction old_int, old_term;
} bench_pool_signals_t;

/* Installs the pool's handler of SIGINT and SIGTERM (SA_RESTART) and clears
 * the caught signal; the actions it replaced into *saved (may be NULL when
 * they are never restored).  0, or -1 (errno) when sigaction fails. */
int bench_pool_catch(bench_pool_signals_t *saved);
/* Restores the actions bench_pool_catch() saved (saved may be NULL) and
 * forgets the signal caught: a later pool is not stopped by it. */
void bench_pool_release(const bench_pool_signals_t *saved);
/* The first SIGINT or SIGTERM caught since bench_pool_catch(), or 0.
 * Async-signal-safe. */
int bench_pool_caught(void);

#ifdef __cplusplus
}
#endif

#endif
