/* The job pool (hug/bench_pool.h): at most `jobs` children at a time and
 * every one of them used, every exit collected by index whatever order the
 * jobs end in, shell commands as jobs, progress reports, a signal that
 * stops the pool (forwarded, the rest not run), a callback that stops it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "hug/bench_pool.h"

/* What the callbacks of one test see. */
typedef struct {
  int started[2]; /* children write their index here once running */
  int release[2]; /* a byte here lets one waiting child end */
  int go0[2];     /* order: job 0 ends once this has a byte */
  unsigned n_started, n_ended, max_alive;
  unsigned order[64], n_order;
  unsigned calls[64];
  const char *const *cmd;
  int stop_at; /* prepare refuses this job (-1: none) */
  int sig;     /* the signal job 0 sends its pool */
} ctx_t;

static void make_pipes(ctx_t *c) {
  memset(c, 0, sizeof *c);
  c->stop_at = -1;
  assert_int_equal(pipe2(c->started, O_CLOEXEC | O_NONBLOCK), 0);
  assert_int_equal(pipe2(c->release, O_CLOEXEC), 0);
  assert_int_equal(pipe2(c->go0, O_CLOEXEC), 0);
}

static void close_pipes(ctx_t *c) {
  int *fds[] = {c->started, c->release, c->go0};
  for (unsigned k = 0; k < 3; k++)
    close(fds[k][0]), close(fds[k][1]);
}

static int ended(void *ctx, bench_pool_t *p, unsigned i) {
  ctx_t *c = ctx;
  (void)p;
  c->calls[i]++;
  c->order[c->n_order++] = i;
  c->n_ended++;
  return 0;
}

/* ---- limits: at most `jobs` alive, and `jobs` reached ------------------- */
static int child_waits(void *ctx, const bench_pool_child_t *ch, unsigned i) {
  ctx_t *c = ctx;
  unsigned char b = (unsigned char)i;
  bench_pool_child_t me = *ch;
  if (write(c->started[1], &b, 1) != 1) return 90;
  bench_pool_progress(&me, 1.0, 1.0); /* wakes the pool: a tick sees it running */
  if (read(c->release[0], &b, 1) != 1) return 91;
  return (int)(i % 7);
}

/* A child counts as alive from its first byte until its exit is collected;
 * one is let go when every slot the remaining jobs can fill is taken. */
static void tick_release(void *ctx, bench_pool_t *p, double now) {
  ctx_t *c = ctx;
  unsigned char b[64];
  ssize_t k;
  (void)now;
  while ((k = read(c->started[0], b, sizeof b)) > 0)
    c->n_started += (unsigned)k;
  unsigned alive = c->n_started - c->n_ended;
  assert_true(alive <= (unsigned)p->cfg.jobs); /* never more than jobs at a time */
  if (alive > c->max_alive) c->max_alive = alive;
  unsigned left = p->n - c->n_ended;
  unsigned want = left < (unsigned)p->cfg.jobs ? left : (unsigned)p->cfg.jobs;
  if (want > 0 && alive == want) assert_int_equal(write(c->release[1], "x", 1), 1);
}

static void test_limit(void **state) {
  (void)state;
  for (int jobs = 1; jobs <= 4; jobs += 3) {
    ctx_t c;
    make_pipes(&c);
    bench_pool_job_t job[12];
    bench_pool_t p;
    bench_pool_cfg_t cfg = {.jobs = jobs,
                            .tick_ms = -1,
                            .child = child_waits,
                            .ended = ended,
                            .tick = tick_release,
                            .ctx = &c};
    assert_int_equal(bench_pool_init(&p, &cfg, job, 12), BENCH_POOL_OK);
    assert_int_equal(bench_pool_run(&p), BENCH_POOL_OK);
    assert_int_equal(c.max_alive, jobs); /* never more, and that many at once */
    assert_int_equal(p.ended, 12);
    assert_int_equal(p.done, 12);
    assert_int_equal(p.running, 0);
    for (unsigned i = 0; i < 12; i++) {
      assert_int_equal(job[i].state, BENCH_POOL_ENDED);
      assert_true(WIFEXITED(job[i].status));
      assert_int_equal(WEXITSTATUS(job[i].status), i % 7);
      assert_in_range(job[i].slot, 0, jobs - 1);
      assert_true(job[i].wall >= 0.0);
    }
    close_pipes(&c);
  }
}

/* ---- every exit collected, once, by index -------------------------------- */
static int child_status(void *ctx, const bench_pool_child_t *ch, unsigned i) {
  (void)ctx, (void)ch;
  return (int)((i * 3) % 256);
}

static void test_every_exit(void **state) {
  (void)state;
  ctx_t c;
  make_pipes(&c);
  bench_pool_job_t job[40];
  bench_pool_t p;
  bench_pool_cfg_t cfg = {
      .jobs = 5, .tick_ms = -1, .child = child_status, .ended = ended, .ctx = &c};
  assert_int_equal(bench_pool_init(&p, &cfg, job, 40), BENCH_POOL_OK);
  assert_int_equal(bench_pool_run(&p), BENCH_POOL_OK);
  assert_int_equal(c.n_ended, 40);
  for (unsigned i = 0; i < 40; i++) {
    assert_int_equal(c.calls[i], 1);
    assert_int_equal(job[i].state, BENCH_POOL_ENDED);
    assert_int_equal(WEXITSTATUS(job[i].status), (i * 3) % 256);
  }
  /* no child left behind, not even a zombie */
  errno = 0;
  assert_int_equal(waitpid(-1, NULL, WNOHANG), -1);
  assert_int_equal(errno, ECHILD);
  close_pipes(&c);
}

/* ---- order: results by index, callbacks in the order the jobs end -------- */
static int child_order(void *ctx, const bench_pool_child_t *ch, unsigned i) {
  ctx_t *c = ctx;
  (void)ch;
  if (i == 0) { /* ends only after job 1 has been collected (30 s at most) */
    struct pollfd pf = {c->go0[0], POLLIN, 0};
    if (poll(&pf, 1, 30000) != 1) return 99;
  }
  return 10 + (int)i;
}

static int ended_order(void *ctx, bench_pool_t *p, unsigned i) {
  ctx_t *c = ctx;
  ended(ctx, p, i);
  if (i == 1) assert_int_equal(write(c->go0[1], "x", 1), 1);
  return 0;
}

static void test_order(void **state) {
  (void)state;
  ctx_t c;
  make_pipes(&c);
  bench_pool_job_t job[3];
  bench_pool_t p;
  bench_pool_cfg_t cfg = {
      .jobs = 2, .tick_ms = -1, .child = child_order, .ended = ended_order, .ctx = &c};
  assert_int_equal(bench_pool_init(&p, &cfg, job, 3), BENCH_POOL_OK);
  assert_int_equal(bench_pool_run(&p), BENCH_POOL_OK);
  assert_int_equal(c.n_order, 3);
  assert_int_equal(c.order[0], 1); /* job 1 ended first, job 2 took its slot */
  assert_int_equal(job[2].slot, job[1].slot);
  for (unsigned i = 0; i < 3; i++)
    assert_int_equal(WEXITSTATUS(job[i].status), 10 + i);
  close_pipes(&c);
}

/* ---- shell commands as jobs ---------------------------------------------- */
static int child_shell(void *ctx, const bench_pool_child_t *ch, unsigned i) {
  const ctx_t *c = ctx;
  (void)ch;
  execl("/bin/sh", "sh", "-c", c->cmd[i], (char *)NULL);
  return 127;
}

static void test_shell(void **state) {
  (void)state;
  static const char *const cmd[] = {"exit 0", "exit 3", "kill -TERM $$", "true | exit 7",
                                    "exec /nonexistent/program"};
  ctx_t c;
  make_pipes(&c);
  c.cmd = cmd;
  bench_pool_job_t job[5];
  bench_pool_t p;
  bench_pool_cfg_t cfg = {
      .jobs = 2, .tick_ms = -1, .child = child_shell, .ended = ended, .ctx = &c};
  assert_int_equal(bench_pool_init(&p, &cfg, job, 5), BENCH_POOL_OK);
  assert_int_equal(bench_pool_run(&p), BENCH_POOL_OK);
  assert_true(WIFEXITED(job[0].status) && WEXITSTATUS(job[0].status) == 0);
  assert_true(WIFEXITED(job[1].status) && WEXITSTATUS(job[1].status) == 3);
  assert_true(WIFSIGNALED(job[2].status) && WTERMSIG(job[2].status) == SIGTERM);
  assert_true(WIFEXITED(job[3].status) && WEXITSTATUS(job[3].status) == 7);
  assert_true(WIFEXITED(job[4].status) && WEXITSTATUS(job[4].status) == 127);
  close_pipes(&c);
}

/* ---- progress ------------------------------------------------------------ */
static int child_progress(void *ctx, const bench_pool_child_t *ch, unsigned i) {
  bench_pool_child_t me = *ch;
  (void)ctx;
  if (i == 0) {
    bench_pool_progress(&me, 1.0, 100.0);
    bench_pool_progress(&me, 12.34, 100.0); /* the last one counts */
  }
  return 0;
}

static void test_progress(void **state) {
  (void)state;
  bench_pool_job_t job[2];
  bench_pool_t p;
  bench_pool_cfg_t cfg = {.jobs = 2, .tick_ms = -1, .child = child_progress};
  assert_int_equal(bench_pool_init(&p, &cfg, job, 2), BENCH_POOL_OK);
  assert_int_equal(bench_pool_run(&p), BENCH_POOL_OK);
  assert_true(job[0].at == 12.3 && job[0].of == 100.0);
  assert_true(job[1].at == 0.0 && job[1].of == 0.0);
}

/* ---- a signal stops it --------------------------------------------------- */
static void child_handler(int sig) {
  _exit(100 + sig);
}

/* Job 0 interrupts the pool (as a Ctrl-C or a CI timeout would), then every
 * running job waits for what the pool forwards. */
static int child_interrupts(void *ctx, const bench_pool_child_t *ch, unsigned i) {
  const ctx_t *c = ctx;
  (void)ch;
  if (i == 0) kill(getppid(), c->sig);
  for (;;)
    pause();
  return 0;
}

static void test_signal(void **state) {
  (void)state;
  bench_pool_signals_t saved;
  /* SIGINT caught, forwarded as itself to the job's own handler */
  ctx_t c;
  make_pipes(&c);
  c.sig = SIGINT;
  bench_pool_job_t job[6];
  bench_pool_t p;
  bench_pool_cfg_t cfg = {.jobs = 2,
                          .tick_ms = -1,
                          .child_signal = child_handler,
                          .child = child_interrupts,
                          .ended = ended,
                          .ctx = &c};
  assert_int_equal(bench_pool_catch(&saved), 0);
  assert_int_equal(bench_pool_init(&p, &cfg, job, 6), BENCH_POOL_OK);
  assert_int_equal(bench_pool_run(&p), BENCH_POOL_ESIGNAL);
  assert_int_equal(p.signal, SIGINT);
  assert_int_equal(bench_pool_caught(), SIGINT);
  for (unsigned i = 0; i < 2; i++) {
    assert_int_equal(job[i].state, BENCH_POOL_ENDED);
    assert_true(WIFEXITED(job[i].status) && WEXITSTATUS(job[i].status) == 100 + SIGINT);
  }
  for (unsigned i = 2; i < 6; i++)
    assert_int_equal(job[i].state, BENCH_POOL_NOT_RUN);
  assert_int_equal(c.n_ended, 2);
  assert_int_equal(p.done, 6);
  bench_pool_release(&saved);
  close_pipes(&c);
  /* SIGTERM caught, forwarded as SIGTERM to children with the default action */
  make_pipes(&c);
  c.sig = SIGTERM;
  bench_pool_cfg_t cfg2 = {.jobs = 3,
                           .forward = SIGTERM,
                           .tick_ms = -1,
                           .child = child_interrupts,
                           .ended = ended,
                           .ctx = &c};
  assert_int_equal(bench_pool_catch(&saved), 0);
  assert_int_equal(bench_pool_caught(), 0);
  assert_int_equal(bench_pool_init(&p, &cfg2, job, 6), BENCH_POOL_OK);
  assert_int_equal(bench_pool_run(&p), BENCH_POOL_ESIGNAL);
  assert_int_equal(p.signal, SIGTERM);
  for (unsigned i = 0; i < 3; i++)
    assert_true(WIFSIGNALED(job[i].status) && WTERMSIG(job[i].status) == SIGTERM);
  for (unsigned i = 3; i < 6; i++)
    assert_int_equal(job[i].state, BENCH_POOL_NOT_RUN);
  bench_pool_release(&saved);
  assert_int_equal(bench_pool_caught(), 0); /* a later pool is not stopped by it */
  close_pipes(&c);
}

/* ---- a callback stops it ------------------------------------------------- */
static int child_pauses(void *ctx, const bench_pool_child_t *ch, unsigned i) {
  (void)ctx, (void)ch, (void)i;
  for (;;)
    pause();
  return 0;
}

static int prepare_refuses(void *ctx, bench_pool_t *p, unsigned i) {
  const ctx_t *c = ctx;
  (void)p;
  return (int)i == c->stop_at ? -1 : 0;
}

static void test_stopped(void **state) {
  (void)state;
  ctx_t c;
  make_pipes(&c);
  c.stop_at = 2;
  bench_pool_job_t job[5];
  bench_pool_t p;
  bench_pool_cfg_t cfg = {.jobs = 3,
                          .tick_ms = -1,
                          .prepare = prepare_refuses,
                          .child = child_pauses,
                          .ended = ended,
                          .ctx = &c};
  assert_int_equal(bench_pool_init(&p, &cfg, job, 5), BENCH_POOL_OK);
  assert_int_equal(bench_pool_run(&p), BENCH_POOL_ESTOPPED);
  assert_int_equal(p.signal, 0);
  for (unsigned i = 0; i < 2; i++) /* the running ones get SIGTERM */
    assert_true(WIFSIGNALED(job[i].status) && WTERMSIG(job[i].status) == SIGTERM);
  for (unsigned i = 2; i < 5; i++)
    assert_int_equal(job[i].state, BENCH_POOL_NOT_RUN);
  close_pipes(&c);
}

/* ---- arguments, ETA ------------------------------------------------------ */
static void test_args_eta(void **state) {
  (void)state;
  bench_pool_job_t job[1];
  bench_pool_t p;
  bench_pool_cfg_t cfg = {.jobs = 0, .child = child_status};
  assert_int_equal(bench_pool_init(&p, &cfg, job, 1), BENCH_POOL_EINVAL);
  cfg.jobs = BENCH_POOL_MAX_JOBS + 1;
  assert_int_equal(bench_pool_init(&p, &cfg, job, 1), BENCH_POOL_EINVAL);
  cfg.jobs = 1;
  cfg.child = NULL;
  assert_int_equal(bench_pool_init(&p, &cfg, job, 1), BENCH_POOL_EINVAL);
  cfg.child = child_status;
  assert_int_equal(bench_pool_init(&p, &cfg, job, 0), BENCH_POOL_OK);
  assert_int_equal(bench_pool_run(&p), BENCH_POOL_OK); /* nothing to do */
  p.n = 6;
  assert_true(bench_pool_eta(&p, 10.0) == 0.0);
  p.t_start = 1.0;
  p.ended = 2;
  assert_true(bench_pool_eta(&p, 5.0) == 8.0); /* 2 s each, 4 to go */
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_limit),    cmocka_unit_test(test_every_exit),
      cmocka_unit_test(test_order),    cmocka_unit_test(test_shell),
      cmocka_unit_test(test_progress), cmocka_unit_test(test_signal),
      cmocka_unit_test(test_stopped),  cmocka_unit_test(test_args_eta),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
