/*
 * runner.c - a campaign's runs on this machine: each one a `hugbench test`
 * child process, `jobs` at a time, in the job pool (hug/bench_campaign.h,
 * hug/bench_pool.h).
 */
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "hug/bench_camp_plan.h"
#include "hug/bench_campaign.h"
#include "hug/bench_pool.h"

static int rm_one(const char *p, const struct stat *st, int flag, struct FTW *f) {
  (void)st, (void)flag, (void)f;
  return remove(p);
}

/* An empty DIR/runs/ID with the runner's marker in it: a folder an earlier
 * attempt of the run left (it holds the marker) is removed first; anything
 * else in its place (a link, a file, a folder without the marker) is left
 * alone and is an error. */
static int fresh_dir(const char *dir, const char *id, char *out, size_t n, char *err,
                     size_t errlen) {
  char runs[PATH_MAX], mark[PATH_MAX];
  struct stat st;
  if (bench_campaign_path(runs, sizeof runs, "%s/runs", dir) != 0 ||
      bench_campaign_path(out, n, "%s/runs/%s", dir, id) != 0 ||
      bench_campaign_path(mark, sizeof mark, "%s/%s", out, CAMP_RUN_MARKER) != 0) {
    snprintf(err, errlen, "%s/runs/%s: the path is too long", dir, id);
    return -1;
  }
  if (mkdir(runs, 0777) != 0 && errno != EEXIST) {
    snprintf(err, errlen, "%s: cannot create: %s", runs, strerror(errno));
    return -1;
  }
  if (lstat(runs, &st) != 0 || !S_ISDIR(st.st_mode)) {
    snprintf(err, errlen, "%s: not a folder (a link?): refusing to write through it", runs);
    return -1;
  }
  if (lstat(out, &st) == 0) {
    struct stat ms;
    if (!S_ISDIR(st.st_mode) || lstat(mark, &ms) != 0 || !S_ISREG(ms.st_mode)) {
      snprintf(err, errlen,
               "%s: in the way, and not a run folder of a campaign (no %s in it): "
               "left as it is; move it away to run the run again",
               out, CAMP_RUN_MARKER);
      return -1;
    }
    if (nftw(out, rm_one, 16, FTW_DEPTH | FTW_PHYS | FTW_MOUNT) != 0) {
      snprintf(err, errlen, "%s: cannot remove the earlier attempt: %s", out, strerror(errno));
      return -1;
    }
  }
  if (mkdir(out, 0777) != 0 ||
      bench_campaign_write_file(out, CAMP_RUN_MARKER, id, strlen(id)) != 0) {
    snprintf(err, errlen, "%s: cannot create: %s", out, strerror(errno));
    return -1;
  }
  return 0;
}

/* bench_campaign_run_local()'s jobs: the runs todo[0 .. n-1]. */
typedef struct {
  const bench_campaign_t *c;
  const char *dir, *runner;
  const unsigned *todo;
  camp_progress_fn progress;
  void *ctx;
  char *err;
  size_t errlen;
  int rc;
  char rdir[PATH_MAX], log[PATH_MAX]; /* of the run about to start */
} local_t;

/* In the parent, before run i forks: its fresh folder and its log's path. */
static int prepare(void *ctx, bench_pool_t *p, unsigned i) {
  local_t *l = ctx;
  (void)p;
  const bench_campaign_run_t *r = &l->c->runs[l->todo[i]];
  if (fresh_dir(l->dir, r->id, l->rdir, sizeof l->rdir, l->err, l->errlen) != 0) {
    l->rc = CAMP_EIO;
    return -1;
  }
  if (bench_campaign_path(l->log, sizeof l->log, "%s/test.log", l->rdir) != 0) {
    snprintf(l->err, l->errlen, "cannot start a run: %s", strerror(errno));
    l->rc = CAMP_EIO;
    return -1;
  }
  return 0;
}

/* In the child: `RUNNER test FILE --seed N --set ... --out DIR/runs/ID
 * --quiet --no-dds [--baseline B]`, its output into test.log. */
static int child(void *ctx, const bench_pool_child_t *ch, unsigned i) {
  const local_t *l = ctx;
  const bench_campaign_t *c = l->c;
  const bench_campaign_run_t *r = &c->runs[l->todo[i]];
  char seed[32];
  const char *argv[2 * CAMP_MAX_PARAMS + 16];
  static char kv[CAMP_MAX_PARAMS][SCN_SET_KEY_MAX + SCN_SET_VALUE_MAX + 2];
  int a = 0;
  (void)ch;
  snprintf(seed, sizeof seed, "%lld", r->seed);
  argv[a++] = l->runner;
  argv[a++] = "test";
  argv[a++] = c->scenarios[r->scenario].path;
  argv[a++] = "--seed";
  argv[a++] = seed;
  for (unsigned p = 0; p < c->n_params; p++) {
    snprintf(kv[p], sizeof kv[p], "%s=%s", c->params[p].key, r->value[p]);
    argv[a++] = "--set";
    argv[a++] = kv[p];
  }
  argv[a++] = "--out";
  argv[a++] = l->rdir;
  argv[a++] = "--quiet";
  argv[a++] = "--no-dds";
  if (c->baseline[0]) {
    argv[a++] = "--baseline";
    argv[a++] = c->baseline;
  }
  argv[a] = NULL;
  int fd = open(l->log, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  int nul = open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (fd < 0 || nul < 0 || dup2(nul, 0) < 0 || dup2(fd, 1) < 0 || dup2(fd, 2) < 0) return 127;
  /* execvp takes char *const argv[] (C had no const then) and never writes
   * the strings: the vector of constant strings is passed through a union,
   * not a cast that drops the qualifier */
  union {
    const char *const *c;
    char *const *m;
  } av = {.c = argv};
  execvp(l->runner, av.m);
  fprintf(stderr, "hugbench campaign: cannot run %s: %s\n", l->runner, strerror(errno));
  return 127;
}

static int write_status(const char *rdir, int st, double wall) {
  char text[64];
  int k = WIFSIGNALED(st)
              ? snprintf(text, sizeof text, "signal %d\nwall %.3f\n", WTERMSIG(st), wall)
              : snprintf(text, sizeof text, "exit %d\nwall %.3f\n", WEXITSTATUS(st), wall);
  return bench_campaign_write_file(rdir, "status", text, (size_t)k);
}

/* In the parent, once run i ended: its status file, the progress line. */
static int ended(void *ctx, bench_pool_t *p, unsigned i) {
  local_t *l = ctx;
  const bench_pool_job_t *j = &p->job[i];
  const bench_campaign_run_t *r = &l->c->runs[l->todo[i]];
  char rdir[PATH_MAX];
  int stop = 0;
  if (j->state == BENCH_POOL_FAILED) {
    snprintf(l->err, l->errlen, "cannot start a run: %s", strerror(j->error));
    l->rc = CAMP_EIO;
    return -1;
  }
  /* the path was composed (and checked) when the run started */
  if ((bench_campaign_path(rdir, sizeof rdir, "%s/runs/%s", l->dir, r->id) != 0 ||
       write_status(rdir, j->status, j->wall) != 0) &&
      l->rc == 0) {
    snprintf(l->err, l->errlen, "%s/status: cannot write: %s", rdir, strerror(errno));
    l->rc = CAMP_EIO;
    stop = 1;
  }
  if (l->progress)
    l->progress(l->ctx, r, p->ended, p->n, j->status, j->wall, bench_pool_eta(p, j->t_end));
  return stop;
}

int bench_campaign_run_local(const bench_campaign_t *c, const char *dir, const unsigned *todo,
                             unsigned n, int jobs, const char *runner, camp_progress_fn progress,
                             void *ctx, char *err, size_t errlen) {
  local_t l = {.c = c,
               .dir = dir,
               .runner = runner,
               .todo = todo,
               .progress = progress,
               .ctx = ctx,
               .err = err,
               .errlen = errlen};
  bench_pool_job_t *job = calloc(n ? n : 1, sizeof *job);
  if (!job) {
    snprintf(err, errlen, "cannot start the runs: %s", strerror(errno));
    return CAMP_ENOMEM;
  }
  if (jobs < 1) jobs = 1;
  if (jobs > BENCH_POOL_MAX_JOBS) jobs = BENCH_POOL_MAX_JOBS;
  bench_pool_cfg_t cfg = {.jobs = jobs,
                          .forward = SIGTERM,
                          .tick_ms = -1,
                          .prepare = prepare,
                          .child = child,
                          .ended = ended,
                          .ctx = &l};
  bench_pool_t pool;
  bench_pool_signals_t saved;
  bench_pool_init(&pool, &cfg, job, n);
  bench_pool_catch(&saved);
  int rc = bench_pool_run(&pool);
  bench_pool_release(&saved);
  unsigned done = pool.ended;
  free(job);
  if (l.rc != 0) return l.rc;
  if (rc == BENCH_POOL_ESIGNAL) {
    snprintf(err, errlen, "interrupted by signal %d", pool.signal);
    return -(128 + pool.signal);
  }
  return (int)done;
}
