/* hugbench campaign: sweeps and Monte Carlo campaigns of scenario runs, on
 * this machine or as a Slurm job array (fixtures/campaigns/README.md). */
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "hug/bench_camp_plan.h"
#include "hug/bench_campaign.h"

#define WHO "hugbench campaign"

static void campaign_help(void) {
  printf("usage: hugbench campaign run FILE --out DIR [-j N] [--slurm [SLURM OPTIONS]]\n"
         "       hugbench campaign resume DIR [-j N] [--slurm [SLURM OPTIONS]]\n"
         "       hugbench campaign collect DIR\n"
         "       hugbench campaign shard DIR K/N [-j N]\n"
         "       hugbench campaign list FILE\n"
         "\n"
         "A campaign file (fixtures/campaigns/README.md) names scenarios and a parameter\n"
         "space over the keys of --set: grids (every combination) and dispersions\n"
         "(uniform, normal, truncnormal; `samples` draws per grid point and scenario).\n"
         "Each run is a `hugbench test` of its own, with a seed and values derived from\n"
         "the campaign's seed and its index, so that its reproduce command repeats it\n"
         "bit for bit.  The file is checked before anything runs (exit 3).\n"
         "\n"
         "  run       expands FILE into DIR/campaign.plan and runs every run into\n"
         "            DIR/runs/ID/, then collects\n"
         "  resume    runs again the runs of DIR that are missing or broke (no complete\n"
         "            record, killed, verdict error), then collects\n"
         "  collect   merges what DIR holds into DIR/campaign.json and DIR/junit.xml (a run\n"
         "            without a complete record is missing or an error)\n"
         "  shard     runs the K-th of N slices (from 1; N at most 100000) of DIR's runs\n"
         "            to do (what a Slurm array task runs)\n"
         "  list      prints ID, seed and reproduce command of every run; runs nothing\n"
         "\n"
         "  --out DIR          run: the campaign's folder\n"
         "  -j, --jobs N       runs at a time on this machine (default 1; shard: the\n"
         "                     task's SLURM_CPUS_PER_TASK when not given)\n"
         "  --quiet            no progress on stderr\n"
         "  --runner PROG      the program each run is (default this hugbench; a wrapper\n"
         "                     that ends in `exec hugbench \"$@\"`)\n"
         "  --baseline DIR     run and resume: every run is compared with the stored run of\n"
         "                     its scenario, DIR/<scenario id>/ (hugbench test --baseline); a\n"
         "                     run that differs fails, its check 'baseline' names the metrics;\n"
         "                     a scenario without one in DIR: exit 3, nothing run\n"
         "  --slurm            submit the runs as a job array (DIR/campaign.sbatch, one task\n"
         "                     per shard) with sbatch --parsable, wait for it, collect\n"
         "  --shards K         array tasks (default: the runs to do, at most 16)\n"
         "  --partition P, --time T, --cpus-per-task N   passed to sbatch: P a partition\n"
         "                     name (letters, digits, _ . -; a list with commas), T a Slurm\n"
         "                     time (MINUTES, M:S, H:M:S, D-H, D-H:M, D-H:M:S, UNLIMITED), N in\n"
         "                     1..4096; anything else: exit 2\n"
         "  --no-wait          return once the array is submitted (then: collect)\n"
         "  --help             this text\n"
         "\n"
         "Exit status: 0 every run passed; 1 a run failed, broke or is missing; 2 bad\n"
         "             command line; 3 the campaign file is missing or malformed, or an\n"
         "             input (the campaign, a scenario, a vehicle, a water profile, the\n"
         "             baseline, this hugbench) changed since DIR was planned (nothing\n"
         "             was run); 4 DIR cannot be written, another campaign runs in it\n"
         "             (DIR/.hugbench.lock), a folder not a campaign's is in a run's\n"
         "             place, or (--slurm) DIR or the working directory holds a control\n"
         "             character or a backslash, which no #SBATCH line can carry;\n"
         "             9 --slurm: Slurm is not reachable (sbatch missing, or it cannot\n"
         "             reach the controller): nothing was submitted; 128 + N\n"
         "             interrupted by signal N.\n");
}

typedef struct {
  const char *out, *runner, *partition, *time, *cpus, *baseline;
  int jobs, jobs_set, quiet, slurm, shards, no_wait;
} copts_t;

/* bench_session_escape() of s into one of a few rotating buffers: what a campaign
 * prints of its files' text (ids, values, paths) reaches the terminal
 * escaped, as `test` prints it. */
static const char *esc(const char *s) {
  static char buf[4][4 * PATH_MAX + 16];
  static unsigned k;
  k = (k + 1) % 4;
  return bench_session_escape(buf[k], sizeof buf[k], s);
}

/* A CAMP_PLAN_E* code as the exit status. */
static int plan_exit(int rc) {
  switch (rc) {
  case CAMP_PLAN_OK:
    return BENCH_EXIT_OK;
  case CAMP_PLAN_EINPUT:
  case CAMP_PLAN_ECHANGED:
    return BENCH_EXIT_INPUT;
  case CAMP_PLAN_EUSAGE:
    return BENCH_EXIT_USAGE;
  default:
    return BENCH_EXIT_OUTPUT;
  }
}

/* --baseline DIR: every scenario of the campaign has its stored run in it
 * (DIR/<scenario id>/run.json), checked before anything runs; kept absolute. */
static int set_baseline(bench_campaign_t *c, const char *dir) {
  char abs[PATH_MAX], p[PATH_MAX];
  if (realpath(dir, abs) == NULL) {
    fprintf(stderr, WHO ": --baseline %s: %s\n", esc(dir), strerror(errno));
    return -1;
  }
  for (unsigned s = 0; s < c->n_scenarios; s++) {
    if (bench_campaign_path(p, sizeof p, "%s/%s/run.json", abs, c->scenarios[s].id) != 0 ||
        access(p, R_OK) != 0) {
      fprintf(stderr,
              WHO ": --baseline %s: no stored run of scenario %s (%s: %s); nothing was run\n",
              esc(dir), esc(c->scenarios[s].id), esc(p), strerror(errno));
      return -1;
    }
  }
  if (bench_campaign_path(c->baseline, sizeof c->baseline, "%s", abs) != 0) {
    fprintf(stderr, WHO ": --baseline %s: the path is too long\n", esc(dir));
    return -1;
  }
  return 0;
}

/* ======================================================================
 * Slurm
 * ====================================================================== */
static int self_path(char *buf, size_t n) {
  ssize_t l = readlink("/proc/self/exe", buf, n - 1);
  if (l <= 0 || (size_t)l >= n - 1) return -1; /* none, or cut */
  buf[l] = '\0';
  return 0;
}

static int on_path(const char *prog) {
  const char *path = getenv("PATH");
  char buf[PATH_MAX];
  if (!path) return 0;
  for (const char *p = path; *p;) {
    size_t l = strcspn(p, ":");
    if (l && bench_campaign_path(buf, sizeof buf, "%.*s/%s", (int)l, p, prog) == 0 &&
        access(buf, X_OK) == 0)
      return 1;
    p += l + (p[l] == ':');
  }
  return 0;
}

/* Runs cmd (a shell command), its output (stdout and stderr) into out.
 * The exit status, or -1. */
static int capture(const char *cmd, char *out, size_t n) {
  char full[CAMP_CMD_MAX];
  if (bench_campaign_path(full, sizeof full, "%s 2>&1", cmd) != 0) return -1;
  FILE *p = popen(full, "re");
  size_t k = 0;
  if (!p) return -1;
  while (k + 1 < n) {
    size_t r = fread(out + k, 1, n - 1 - k, p);
    if (r == 0) break;
    k += r;
  }
  out[k] = '\0';
  while (fgetc(p) != EOF) {
  }
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int count_ended(const bench_campaign_t *c, const char *dir, const unsigned *todo,
                       unsigned n) {
  int k = 0;
  char p[PATH_MAX];
  for (unsigned i = 0; i < n; i++)
    k += bench_campaign_path(p, sizeof p, "%s/runs/%s/status", dir, c->runs[todo[i]].id) == 0 &&
         access(p, F_OK) == 0;
  return k;
}

/* Submits the runs of DIR/todo as an array and (unless --no-wait) waits for
 * it.  An exit status: 0 once it is done. */
static int slurm_submit(const bench_campaign_t *c, const char *dir, const unsigned *todo,
                        unsigned n, const copts_t *o) {
  char script[PATH_MAX], cmd[CAMP_CMD_MAX], out[4096], cwd[PATH_MAX], logs[PATH_MAX],
      self[PATH_MAX], err[2 * PATH_MAX];
  if (!on_path("sbatch")) {
    fprintf(stderr, WHO ": Slurm is not reachable: sbatch is not installed (not on PATH); "
                        "nothing was submitted\n");
    return BENCH_EXIT_SCHEDULER;
  }
  unsigned k = o->shards > 0 ? (unsigned)o->shards : (n < 16 ? n : 16);
  if (k > n) k = n;
  if (getcwd(cwd, sizeof cwd) == NULL || self_path(self, sizeof self) != 0 ||
      bench_campaign_path(script, sizeof script, "%s/campaign.sbatch", dir) != 0 ||
      bench_campaign_path(logs, sizeof logs, "%s/slurm", dir) != 0) {
    fprintf(stderr, WHO ": %s: the working directory, this program or DIR's path: %s\n", esc(dir),
            strerror(errno));
    return BENCH_EXIT_OUTPUT;
  }
  bench_campaign_slurm_opts_t so = {o->partition, o->time, o->cpus};
  int rc = bench_campaign_sbatch_write(dir, cwd, c, self, n, k, &so, err, sizeof err);
  if (rc != CAMP_PLAN_OK) {
    fprintf(stderr, WHO ": %s\n", esc(err));
    return plan_exit(rc);
  }
  if (mkdir(logs, 0777) != 0 && errno != EEXIST) {
    fprintf(stderr, WHO ": %s: cannot create: %s\n", esc(logs), strerror(errno));
    return BENCH_EXIT_OUTPUT;
  }
  cmd[0] = '\0';
  bench_campaign_shell_word(cmd, sizeof cmd, "sbatch");
  bench_campaign_shell_word(cmd, sizeof cmd, "--parsable");
  bench_campaign_shell_word(cmd, sizeof cmd, script);
  if (strlen(cmd) + 2 >= sizeof cmd) {
    fprintf(stderr, WHO ": %s: the path is too long for a command line\n", esc(script));
    return BENCH_EXIT_OUTPUT;
  }
  rc = capture(cmd, out, sizeof out);
  out[strcspn(out, "\n")] = rc == 0 ? '\0' : out[strcspn(out, "\n")];
  char *end;
  long job = strtol(out, &end, 10);
  if (rc != 0 || job <= 0 || (*end && *end != ';')) {
    for (char *p = out; *p; p++)
      if (*p == '\n' && p[1]) *p = ' ';
    out[strcspn(out, "\n")] = '\0';
    fprintf(stderr,
            WHO ": Slurm is not reachable: sbatch failed (exit %d): %s; nothing was "
                "submitted\n",
            rc, esc(out));
    return BENCH_EXIT_SCHEDULER;
  }
  fprintf(stderr, WHO ": submitted job %ld: %u run(s) in %u array task(s) (%s)\n", job, n, k,
          esc(script));
  if (o->no_wait) return 0;
  /* wait until no task of the array is in the queue */
  int lost = 0, last = -1;
  struct timespec pause = {1, 0};
  for (;;) {
    snprintf(cmd, sizeof cmd, "squeue -h -j %ld -o %%i", job);
    rc = capture(cmd, out, sizeof out);
    if (rc == 0 && out[0] == '\0') break;
    if (rc != 0) {
      snprintf(cmd, sizeof cmd, "scontrol show job %ld", job);
      int r2 = capture(cmd, out, sizeof out);
      if (strstr(out, "Invalid job id")) break;
      if (r2 == 0 && !strstr(out, "JobState=PENDING") && !strstr(out, "JobState=RUNNING")) break;
      if (++lost > 120) {
        fprintf(stderr, WHO ": lost the Slurm controller while waiting for job %ld\n", job);
        return BENCH_EXIT_SCHEDULER;
      }
    } else {
      lost = 0;
    }
    int ended = count_ended(c, dir, todo, n);
    if (!o->quiet && ended != last)
      fprintf(stderr, WHO ": job %ld: %d of %u run(s) ended\n", job, ended, n);
    last = ended;
    nanosleep(&pause, NULL);
  }
  if (!o->quiet) fprintf(stderr, WHO ": job %ld done\n", job);
  return 0;
}

/* ======================================================================
 * Subcommands
 * ====================================================================== */
static int collect(const bench_campaign_t *c, const char *dir, int quiet) {
  char err[2 * PATH_MAX];
  unsigned done, pass;
  if (bench_campaign_collect(c, dir, &done, &pass, err, sizeof err) != CAMP_OK) {
    fprintf(stderr, WHO ": %s\n", esc(err));
    return BENCH_EXIT_OUTPUT;
  }
  if (!quiet)
    printf("hugbench campaign %s: %u run(s): %u passed, %u failed, %u missing or error\n"
           "  %s/campaign.json\n  %s/junit.xml\n",
           esc(c->id), c->n_runs, pass, done - pass, c->n_runs - done, esc(dir), esc(dir));
  return pass == c->n_runs ? BENCH_EXIT_OK : BENCH_EXIT_FAIL;
}

/* A line on stderr per finished run: "[12/40] ID exit 0 in 0.1 s; ETA 3 s". */
static void progress_line(void *ctx, const bench_campaign_run_t *r, unsigned done, unsigned n,
                          int st, double wall, double eta) {
  char how[48];
  (void)ctx;
  if (WIFSIGNALED(st))
    snprintf(how, sizeof how, "killed by signal %d", WTERMSIG(st));
  else
    snprintf(how, sizeof how, "exit %d", WEXITSTATUS(st));
  fprintf(stderr, "[%u/%u] %-28s %s in %.1f s; ETA %.0f s\n", done, n, esc(r->id), how, wall, eta);
}

/* bench_campaign_run_local() of todo[0 .. n-1]: an exit status. */
static int run_local(const bench_campaign_t *c, const char *dir, const char *runner,
                     const unsigned *todo, unsigned n, const copts_t *o, const char *who) {
  char err[2 * PATH_MAX];
  int rc = bench_campaign_run_local(c, dir, todo, n, o->jobs, runner,
                                    o->quiet ? NULL : progress_line, NULL, err, sizeof err);
  if (rc >= 0) return BENCH_EXIT_OK;
  fprintf(stderr, "%s: %s\n", who, esc(err));
  return rc <= -128 ? -rc : BENCH_EXIT_OUTPUT;
}

static int execute(const bench_campaign_t *c, const char *dir, const char *runner,
                   const unsigned *todo, unsigned n, const copts_t *o) {
  char err[2 * PATH_MAX];
  int rc = bench_campaign_todo_write(dir, todo, n, err, sizeof err);
  if (rc != CAMP_PLAN_OK) {
    fprintf(stderr, WHO ": %s\n", esc(err));
    return plan_exit(rc);
  }
  if (n > 0 && o->slurm) {
    rc = slurm_submit(c, dir, todo, n, o);
    if (rc != 0 || o->no_wait) return rc;
  } else if (n > 0) {
    if (!o->quiet)
      fprintf(stderr, WHO " %s: %u run(s), %d at a time, into %s/runs/\n", esc(c->id), n, o->jobs,
              esc(dir));
    rc = run_local(c, dir, runner, todo, n, o, WHO);
    if (rc != 0) {
      collect(c, dir, 1);
      return rc;
    }
  }
  return collect(c, dir, o->quiet);
}

static int parse_opts(int argc, char **argv, copts_t *o) {
  static const struct option opts[] = {{"out", required_argument, 0, 'o'},
                                       {"jobs", required_argument, 0, 'j'},
                                       {"quiet", no_argument, 0, 'q'},
                                       {"runner", required_argument, 0, 'r'},
                                       {"slurm", no_argument, 0, 's'},
                                       {"shards", required_argument, 0, 'k'},
                                       {"partition", required_argument, 0, 'p'},
                                       {"time", required_argument, 0, 't'},
                                       {"cpus-per-task", required_argument, 0, 'c'},
                                       {"no-wait", no_argument, 0, 'n'},
                                       {"baseline", required_argument, 0, 'b'},
                                       {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
  int ch;
  optind = 1;
  while ((ch = getopt_long(argc, argv, "hj:", opts, NULL)) != -1) {
    char *end;
    long v;
    switch (ch) {
    case 'o':
      o->out = optarg;
      break;
    case 'j':
    case 'k':
      v = strtol(optarg, &end, 10);
      if (*end || v < 1 || v > (ch == 'j' ? 64 : 10000)) {
        fprintf(stderr, WHO ": %s: '%s' is not a count in 1..%d\n", ch == 'j' ? "-j" : "--shards",
                esc(optarg), ch == 'j' ? 64 : 10000);
        return BENCH_EXIT_USAGE;
      }
      if (ch == 'j')
        o->jobs = (int)v, o->jobs_set = 1;
      else
        o->shards = (int)v;
      break;
    case 'q':
      o->quiet = 1;
      break;
    case 'r':
      o->runner = optarg;
      break;
    case 's':
      o->slurm = 1;
      break;
    case 'p':
      o->partition = optarg;
      break;
    case 't':
      o->time = optarg;
      break;
    case 'c':
      o->cpus = optarg;
      break;
    case 'n':
      o->no_wait = 1;
      break;
    case 'b':
      o->baseline = optarg;
      break;
    case 'h':
      campaign_help();
      return -1;
    default:
      return BENCH_EXIT_USAGE;
    }
  }
  char err[1024];
  bench_campaign_slurm_opts_t so = {o->partition, o->time, o->cpus};
  if (bench_campaign_slurm_check(&so, err, sizeof err) != CAMP_PLAN_OK) {
    fprintf(stderr, WHO ": %s\n", esc(err));
    return BENCH_EXIT_USAGE;
  }
  return 0;
}

/* campaign list FILE, campaign run FILE --out DIR. */
static int cmd_run_list(const char *sub, const char *file, copts_t *o) {
  char err[2 * PATH_MAX], runner[PATH_MAX], dir[PATH_MAX];
  bench_campaign_t c;
  if (bench_campaign_load(file, &c, err, sizeof err) != CAMP_OK) {
    fprintf(stderr, "hugbench: %s\nhugbench: nothing was run\n", esc(err));
    return BENCH_EXIT_INPUT;
  }
  if (!strcmp(sub, "list")) {
    static char cmd[CAMP_CMD_MAX], ecmd[4 * CAMP_CMD_MAX];
    int bad = 0;
    for (unsigned i = 0; i < c.n_runs && !bad; i++) {
      bad = bench_campaign_run_command(&c, i, cmd, sizeof cmd) != CAMP_OK;
      if (!bad)
        printf("%s\t%lld\t%s\n", esc(c.runs[i].id), c.runs[i].seed,
               bench_session_escape(ecmd, sizeof ecmd, cmd));
      else
        fprintf(stderr, WHO ": run %s: its command does not fit\n", esc(c.runs[i].id));
    }
    bench_campaign_free(&c);
    return bad ? BENCH_EXIT_INPUT : BENCH_EXIT_OK;
  }
  int rc = 0;
  if (o->runner)
    rc = bench_campaign_path(runner, sizeof runner, "%s", o->runner);
  else if (self_path(runner, sizeof runner) != 0)
    snprintf(runner, sizeof runner, "%s", "hugbench");
  if (rc != 0 || (o->baseline && set_baseline(&c, o->baseline) != 0)) {
    if (rc != 0) fprintf(stderr, WHO ": --runner: the path is too long\n");
    bench_campaign_free(&c);
    return rc != 0 ? BENCH_EXIT_USAGE : BENCH_EXIT_INPUT;
  }
  char cwd[PATH_MAX] = "";
  if (o->slurm && (getcwd(cwd, sizeof cwd) == NULL || !bench_campaign_sbatch_path_ok(cwd) ||
                   !bench_campaign_sbatch_path_ok(o->out))) { /* before DIR is made */
    fprintf(stderr, WHO ": %s %s: " CAMP_SBATCH_PATH_MSG "\n",
            bench_campaign_sbatch_path_ok(o->out) ? "the working directory" : "DIR",
            esc(bench_campaign_sbatch_path_ok(o->out) ? cwd : o->out));
    bench_campaign_free(&c);
    return BENCH_EXIT_OUTPUT;
  }
  if ((mkdir(o->out, 0777) != 0 && errno != EEXIST) || realpath(o->out, dir) == NULL) {
    fprintf(stderr, WHO ": %s: cannot write: %s\n", esc(o->out), strerror(errno));
    bench_campaign_free(&c);
    return BENCH_EXIT_OUTPUT;
  }
  int lock = cli_lock_dir(dir); /* one campaign at a time in DIR: before anything is written */
  rc = lock < 0 ? CAMP_PLAN_EIO : bench_campaign_plan_write(dir, &c, runner, err, sizeof err);
  if (lock >= 0 && rc != CAMP_PLAN_OK) fprintf(stderr, WHO ": %s\n", esc(err));
  unsigned *todo = rc == CAMP_PLAN_OK ? malloc((c.n_runs ? c.n_runs : 1) * sizeof *todo) : NULL;
  for (unsigned i = 0; todo && i < c.n_runs; i++)
    todo[i] = i;
  rc = todo ? execute(&c, dir, runner, todo, c.n_runs, o) : rc ? plan_exit(rc) : BENCH_EXIT_OUTPUT;
  free(todo);
  if (lock >= 0) close(lock);
  bench_campaign_free(&c);
  return rc;
}

/* campaign shard DIR K/N: the K-th slice of DIR/todo, on this machine. */
static int cmd_shard(const bench_campaign_t *c, const char *dir, const char *runner, unsigned k,
                     unsigned n, copts_t *o) {
  char err[2 * PATH_MAX];
  unsigned cnt, lo, hi, *todo;
  int rc = bench_campaign_todo_read(dir, c, &todo, &cnt, err, sizeof err);
  if (rc != CAMP_PLAN_OK) {
    fprintf(stderr, WHO " shard: %s\n", esc(err));
    return plan_exit(rc);
  }
  bench_campaign_shard_range(k, n, cnt, &lo, &hi);
  const char *cpt = getenv("SLURM_CPUS_PER_TASK");
  if (!o->jobs_set && cpt && atoi(cpt) > 0) o->jobs = atoi(cpt) > 64 ? 64 : atoi(cpt);
  rc = run_local(c, dir, runner, todo + lo, hi - lo, o, WHO " shard");
  free(todo);
  return rc;
}

int cmd_campaign(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, WHO ": no subcommand (run, resume, collect, shard, list; see --help)\n");
    return BENCH_EXIT_USAGE;
  }
  const char *sub = argv[1];
  if (!strcmp(sub, "--help") || !strcmp(sub, "-h") || !strcmp(sub, "help")) {
    campaign_help();
    return BENCH_EXIT_OK;
  }
  copts_t o = {.jobs = 1};
  int rc = parse_opts(argc - 1, argv + 1, &o);
  if (rc) return rc < 0 ? BENCH_EXIT_OK : rc;
  int npos = argc - 1 - optind;
  char **pos = argv + 1 + optind;
  char err[4 * PATH_MAX], runner[PATH_MAX], dir[PATH_MAX];
  bench_campaign_t c;
  if (!strcmp(sub, "run") || !strcmp(sub, "list")) {
    if (npos != 1 || (!strcmp(sub, "run") && !o.out)) {
      fprintf(stderr, WHO " %s: give one campaign FILE%s (see --help)\n", sub,
              strcmp(sub, "run") ? "" : " and --out DIR");
      return BENCH_EXIT_USAGE;
    }
    return cmd_run_list(sub, pos[0], &o);
  }
  if (strcmp(sub, "resume") && strcmp(sub, "collect") && strcmp(sub, "shard")) {
    fprintf(stderr, WHO ": unknown subcommand '%s' (run, resume, collect, shard, list)\n",
            esc(sub));
    return BENCH_EXIT_USAGE;
  }
  if (npos != (strcmp(sub, "shard") ? 1 : 2)) {
    fprintf(stderr, WHO " %s: give DIR%s (see --help)\n", sub, strcmp(sub, "shard") ? "" : " K/N");
    return BENCH_EXIT_USAGE;
  }
  unsigned shard_k = 0, shard_n = 0;
  if (!strcmp(sub, "shard") && bench_campaign_shard_parse(pos[1], &shard_k, &shard_n) != 0) {
    fprintf(stderr, WHO " shard: '%s' is not K/N with 1 <= K <= N <= %d (decimal digits)\n",
            esc(pos[1]), CAMP_MAX_RUNS);
    return BENCH_EXIT_USAGE;
  }
  if (realpath(pos[0], dir) == NULL) {
    fprintf(stderr, WHO ": %s: %s\n", esc(pos[0]), strerror(errno));
    return BENCH_EXIT_INPUT;
  }
  /* resume writes into DIR: its lock first, before the plan is read or rewritten */
  int lock = strcmp(sub, "resume") ? -1 : cli_lock_dir(dir);
  if (!strcmp(sub, "resume") && lock < 0) return BENCH_EXIT_OUTPUT;
  rc = bench_campaign_plan_open(dir, &c, runner, sizeof runner, err, sizeof err);
  if (rc != CAMP_PLAN_OK) {
    fprintf(stderr, WHO ": %s\n", esc(err));
    if (lock >= 0) close(lock);
    return plan_exit(rc);
  }
  if (o.baseline && set_baseline(&c, o.baseline) != 0) rc = BENCH_EXIT_INPUT;
  if (!rc && o.runner && bench_campaign_path(runner, sizeof runner, "%s", o.runner) != 0) {
    fprintf(stderr, WHO ": --runner: the path is too long\n");
    rc = BENCH_EXIT_USAGE;
  }
  if (!rc && (o.runner || o.baseline) && !strcmp(sub, "resume")) {
    /* resume --runner/--baseline: for the runs to come, shards too */
    int pr = bench_campaign_plan_write(dir, &c, runner, err, sizeof err);
    if (pr != CAMP_PLAN_OK) fprintf(stderr, WHO ": %s\n", esc(err));
    rc = plan_exit(pr);
  }
  if (!rc && !runner[0] && self_path(runner, sizeof runner) != 0)
    snprintf(runner, sizeof runner, "hugbench");
  if (rc) {
  } else if (!strcmp(sub, "collect")) {
    rc = collect(&c, dir, o.quiet);
  } else if (!strcmp(sub, "shard")) {
    rc = cmd_shard(&c, dir, runner, shard_k, shard_n, &o);
  } else { /* resume */
    unsigned *todo = malloc((c.n_runs ? c.n_runs : 1) * sizeof *todo), n = 0;
    for (unsigned i = 0; todo && i < c.n_runs; i++)
      if (bench_campaign_run_state(&c, dir, i) != CAMP_RUN_DONE) todo[n++] = i;
    if (!o.quiet) fprintf(stderr, WHO " resume: %u of %u run(s) to run again\n", n, c.n_runs);
    rc = todo ? execute(&c, dir, runner, todo, n, &o) : BENCH_EXIT_OUTPUT;
    free(todo);
  }
  if (lock >= 0) close(lock);
  bench_campaign_free(&c);
  return rc;
}
