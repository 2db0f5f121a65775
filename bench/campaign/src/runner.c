/*
 * runner.c - a campaign's runs on this machine: each one a `hugbench test`
 * child process, `jobs` at a time (hug/bench_campaign.h).
 */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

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

/* An empty DIR/runs/ID: what an earlier attempt left is removed. */
static int fresh_dir(const char *dir, const char *id, char *out, size_t n) {
  char runs[CAMP_PATH_MAX + 8];
  snprintf(runs, sizeof runs, "%s/runs", dir);
  snprintf(out, n, "%s/runs/%s", dir, id);
  if (mkdir(runs, 0777) != 0 && errno != EEXIST) return -1;
  if (nftw(out, rm_one, 16, FTW_DEPTH | FTW_PHYS) != 0 && errno != ENOENT) return -1;
  return mkdir(out, 0777);
}

static pid_t start(const camp_t *c, const camp_run_t *r, const char *rdir, const char *runner) {
  char seed[32], log[2 * CAMP_PATH_MAX + 200];
  const char *argv[2 * CAMP_MAX_PARAMS + 16];
  static char kv[CAMP_MAX_PARAMS][SCN_SET_KEY_MAX + SCN_SET_VALUE_MAX + 2];
  int a = 0;
  snprintf(seed, sizeof seed, "%lld", r->seed);
  snprintf(log, sizeof log, "%s/test.log", rdir);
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
  int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  int nul = open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (fd < 0 || nul < 0 || dup2(nul, 0) < 0 || dup2(fd, 1) < 0 || dup2(fd, 2) < 0) _exit(127);
  execvp(runner, (char *const *)argv);
  fprintf(stderr, "hugbench campaign: cannot run %s: %s\n", runner, strerror(errno));
  _exit(127);
}

static void write_status(const char *rdir, int st, double wall) {
  char p[2 * CAMP_PATH_MAX + 200];
  snprintf(p, sizeof p, "%s/status", rdir);
  FILE *f = fopen(p, "w");
  if (f == NULL) return;
  if (WIFSIGNALED(st)) fprintf(f, "signal %d\n", WTERMSIG(st));
  else fprintf(f, "exit %d\n", WEXITSTATUS(st));
  fprintf(f, "wall %.3f\n", wall);
  fclose(f);
}

int camp_run_local(const camp_t *c, const char *dir, const unsigned *todo, unsigned n, int jobs,
                   const char *runner, int quiet, char *err, size_t errlen) {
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
      char rdir[CAMP_PATH_MAX + 80];
      int k = 0;
      while (slot[k].pid != 0) k++;
      if (fresh_dir(dir, r->id, rdir, sizeof rdir) != 0) {
        snprintf(err, errlen, "%s: cannot create: %s", rdir, strerror(errno));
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
      char rdir[CAMP_PATH_MAX + 80];
      double now = mono_s(), wall = now - slot[k].t0;
      snprintf(rdir, sizeof rdir, "%s/runs/%s", dir, r->id);
      write_status(rdir, st, wall);
      slot[k].pid = 0;
      running--;
      done++;
      if (!quiet) {
        double eta = (now - t_start) / done * (n - done);
        char how[48];
        if (WIFSIGNALED(st)) snprintf(how, sizeof how, "killed by signal %d", WTERMSIG(st));
        else snprintf(how, sizeof how, "exit %d", WEXITSTATUS(st));
        fprintf(stderr, "[%u/%u] %-28s %s in %.1f s; ETA %.0f s\n", done, n, r->id, how, wall,
                eta);
      }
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
