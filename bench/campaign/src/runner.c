/*
 * runner.c - a campaign's runs on this machine: each one a `hugbench test`
 * child process, `jobs` at a time (hug/bench_campaign.h).
 */
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "hug/bench_camp_plan.h"
#include "hug/bench_campaign.h"

static volatile sig_atomic_t g_stop;
static void on_stop(int sig) { g_stop = sig; }

static double mono_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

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
  if (camp_path(runs, sizeof runs, "%s/runs", dir) != 0 ||
      camp_path(out, n, "%s/runs/%s", dir, id) != 0 ||
      camp_path(mark, sizeof mark, "%s/%s", out, CAMP_RUN_MARKER) != 0) {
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
      snprintf(err, errlen, "%s: in the way, and not a run folder of a campaign (no %s in it): "
               "left as it is; move it away to run the run again", out, CAMP_RUN_MARKER);
      return -1;
    }
    if (nftw(out, rm_one, 16, FTW_DEPTH | FTW_PHYS | FTW_MOUNT) != 0) {
      snprintf(err, errlen, "%s: cannot remove the earlier attempt: %s", out, strerror(errno));
      return -1;
    }
  }
  if (mkdir(out, 0777) != 0 || camp_write_file(out, CAMP_RUN_MARKER, id, strlen(id)) != 0) {
    snprintf(err, errlen, "%s: cannot create: %s", out, strerror(errno));
    return -1;
  }
  return 0;
}

static pid_t start(const camp_t *c, const camp_run_t *r, const char *rdir, const char *runner) {
  char seed[32], log[PATH_MAX];
  const char *argv[2 * CAMP_MAX_PARAMS + 16];
  static char kv[CAMP_MAX_PARAMS][SCN_SET_KEY_MAX + SCN_SET_VALUE_MAX + 2];
  int a = 0;
  snprintf(seed, sizeof seed, "%lld", r->seed);
  if (camp_path(log, sizeof log, "%s/test.log", rdir) != 0) return -1;
  argv[a++] = runner;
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
  argv[a++] = rdir;
  argv[a++] = "--quiet";
  argv[a++] = "--no-dds";
  if (c->baseline[0]) {
    argv[a++] = "--baseline";
    argv[a++] = c->baseline;
  }
  argv[a] = NULL;
  fflush(stdout);
  fflush(stderr);
  pid_t parent = getpid();
  pid_t pid = fork();
  if (pid != 0) return pid;
  /* the child: ends with its runner (SIGTERM), its output into test.log */
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(128 + SIGTERM);
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  int fd = open(log, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  int nul = open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (fd < 0 || nul < 0 || dup2(nul, 0) < 0 || dup2(fd, 1) < 0 || dup2(fd, 2) < 0) _exit(127);
  execvp(runner, (char *const *)argv);
  fprintf(stderr, "hugbench campaign: cannot run %s: %s\n", runner, strerror(errno));
  _exit(127);
}

static int write_status(const char *rdir, int st, double wall) {
  char text[64];
  int k = WIFSIGNALED(st) ? snprintf(text, sizeof text, "signal %d\nwall %.3f\n", WTERMSIG(st), wall)
                          : snprintf(text, sizeof text, "exit %d\nwall %.3f\n", WEXITSTATUS(st), wall);
  return camp_write_file(rdir, "status", text, (size_t)k);
}

int camp_run_local(const camp_t *c, const char *dir, const unsigned *todo, unsigned n, int jobs,
                   const char *runner, camp_progress_fn progress, void *ctx, char *err,
                   size_t errlen) {
  typedef struct {
    pid_t pid;
    unsigned run;
    double t0;
  } slot_t;
  slot_t slot[64];
  unsigned next = 0, done = 0;
  int running = 0;
  double t_start = mono_s();
  if (jobs < 1) jobs = 1;
  if (jobs > 64) jobs = 64;
  for (int k = 0; k < jobs; k++) slot[k].pid = 0;
  struct sigaction sa, old_int, old_term;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_stop;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  g_stop = 0;
  int rc = 0, forwarded = 0;
  while (done < n && !(g_stop && running == 0)) {
    while (!g_stop && running < jobs && next < n) {
      const camp_run_t *r = &c->runs[todo[next]];
      char rdir[PATH_MAX];
      int k = 0;
      while (slot[k].pid != 0) k++;
      if (fresh_dir(dir, r->id, rdir, sizeof rdir, err, errlen) != 0) {
        rc = CAMP_EIO;
        g_stop = SIGTERM;
        break;
      }
      pid_t pid = start(c, r, rdir, runner);
      if (pid < 0) {
        snprintf(err, errlen, "cannot start a run: %s", strerror(errno));
        rc = CAMP_EIO;
        g_stop = SIGTERM;
        break;
      }
      slot[k] = (slot_t){pid, todo[next], mono_s()};
      next++;
      running++;
    }
    if (g_stop && !forwarded) {
      forwarded = 1;
      for (int k = 0; k < jobs; k++)
        if (slot[k].pid > 0) kill(slot[k].pid, SIGTERM);
    }
    if (running == 0) break;
    int st;
    pid_t pid = waitpid(-1, &st, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int k = 0; k < jobs; k++) {
      if (slot[k].pid != pid) continue;
      const camp_run_t *r = &c->runs[slot[k].run];
      char rdir[PATH_MAX];
      double now = mono_s(), wall = now - slot[k].t0;
      slot[k].pid = 0;
      running--;
      done++;
      /* the path was composed (and checked) when the run started */
      if ((camp_path(rdir, sizeof rdir, "%s/runs/%s", dir, r->id) != 0 ||
           write_status(rdir, st, wall) != 0) && rc == 0) {
        snprintf(err, errlen, "%s/status: cannot write: %s", rdir, strerror(errno));
        rc = CAMP_EIO;
        g_stop = SIGTERM;
      }
      if (progress) progress(ctx, r, done, n, st, wall, (now - t_start) / done * (n - done));
    }
  }
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);
  if (rc != 0) return rc;
  if (g_stop) {
    snprintf(err, errlen, "interrupted by signal %d", (int)g_stop);
    return -(128 + (int)g_stop);
  }
  return (int)done;
}
