/* hugbench campaign: sweeps and Monte Carlo campaigns of scenario runs, on
 * this machine or as a Slurm job array (fixtures/campaigns/README.md). */
#define _GNU_SOURCE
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
         "  shard     runs the K-th of N slices (from 1) of DIR's runs to do (what a\n"
         "            Slurm array task runs)\n"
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
         "  --partition P, --time T, --cpus-per-task N   passed to sbatch\n"
         "  --no-wait          return once the array is submitted (then: collect)\n"
         "  --help             this text\n"
         "\n"
         "Exit status: 0 every run passed; 1 a run failed, broke or is missing; 2 bad\n"
         "             command line; 3 the campaign file is missing or malformed, or\n"
         "             changed since DIR was planned (nothing was run); 4 DIR cannot be\n"
         "             written, or another campaign runs in it (DIR/.hugbench.lock);\n"
         "             9 --slurm: Slurm is not reachable (sbatch missing, or it cannot\n"
         "             reach the controller): nothing was submitted; 128 + N\n"
         "             interrupted by signal N.\n");
}

typedef struct {
  const char *out, *runner, *partition, *time, *cpus, *baseline;
  int jobs, jobs_set, quiet, slurm, shards, no_wait;
} copts_t;

/* ======================================================================
 * The plan: DIR/campaign.plan (file, hash, cwd, runner), DIR/todo
 * ====================================================================== */
static uint64_t file_hash(const char *path, int *ok) {
  uint64_t h = 0xcbf29ce484222325ull;
  FILE *f = fopen(path, "rb");
  int ch;
  *ok = f != NULL;
  if (!f) return 0;
  while ((ch = fgetc(f)) != EOF) h = (h ^ (uint64_t)(unsigned char)ch) * 0x100000001b3ull;
  fclose(f);
  return h;
}

static int write_plan(const char *dir, const char *file, const char *runner,
                      const char *baseline) {
  char p[PATH_MAX + 32], cwd[PATH_MAX];
  int ok;
  uint64_t h = file_hash(file, &ok);
  if (getcwd(cwd, sizeof cwd) == NULL) return -1;
  snprintf(p, sizeof p, "%s/campaign.plan", dir);
  FILE *f = fopen(p, "w");
  if (f == NULL) return -1;
  fprintf(f, "file %s\nhash fnv1a64:%016llx\ncwd %s\nrunner %s\n", file, (unsigned long long)h, cwd,
          runner);
  if (baseline && baseline[0]) fprintf(f, "baseline %s\n", baseline);
  return fclose(f);
}

/* --baseline DIR: every scenario of the campaign has its stored run in it
 * (DIR/<scenario id>/run.json), checked before anything runs; kept absolute. */
static int set_baseline(camp_t *c, const char *dir) {
  char abs[PATH_MAX], p[PATH_MAX + CAMP_ID_MAX + 16];
  if (realpath(dir, abs) == NULL) {
    fprintf(stderr, WHO ": --baseline %s: %s\n", dir, strerror(errno));
    return -1;
  }
  for (unsigned s = 0; s < c->n_scenarios; s++) {
    snprintf(p, sizeof p, "%s/%s/run.json", abs, c->scenarios[s].id);
    if (access(p, R_OK) != 0) {
      fprintf(stderr, WHO ": --baseline %s: no stored run of scenario %s (%s: %s); nothing was run\n",
              dir, c->scenarios[s].id, p, strerror(errno));
      return -1;
    }
  }
  if (strlen(abs) >= sizeof c->baseline) {
    fprintf(stderr, WHO ": --baseline %s: the path is too long\n", dir);
    return -1;
  }
  memcpy(c->baseline, abs, strlen(abs) + 1);
  return 0;
}

static int write_todo(const char *dir, const unsigned *todo, unsigned n) {
  char p[PATH_MAX + 32];
  snprintf(p, sizeof p, "%s/todo", dir);
  FILE *f = fopen(p, "w");
  if (f == NULL) return -1;
  for (unsigned i = 0; i < n; i++) fprintf(f, "%u\n", todo[i]);
  return fclose(f);
}

/* Reads DIR's plan, goes to its working directory (dir made absolute
 * first) and loads its campaign.  An exit status, or 0. */
static int open_plan(char *dir, size_t dirlen, camp_t *c, char *runner, size_t rlen) {
  char abs[PATH_MAX], p[PATH_MAX + 32], line[PATH_MAX + 32], file[PATH_MAX] = "", cwd[PATH_MAX] = "",
       hash[64] = "", err[2048], base[PATH_MAX] = "";
  if (realpath(dir, abs) == NULL) {
    fprintf(stderr, WHO ": %s: %s\n", dir, strerror(errno));
    return BENCH_EXIT_INPUT;
  }
  snprintf(dir, dirlen, "%s", abs);
  snprintf(p, sizeof p, "%s/campaign.plan", dir);
  FILE *f = fopen(p, "r");
  if (f == NULL) {
    fprintf(stderr, WHO ": %s: %s (not a campaign's folder: see campaign run)\n", p, strerror(errno));
    return BENCH_EXIT_INPUT;
  }
  while (fgets(line, sizeof line, f)) {
    line[strcspn(line, "\n")] = '\0';
    if (!strncmp(line, "file ", 5)) snprintf(file, sizeof file, "%.4000s", line + 5);
    else if (!strncmp(line, "hash ", 5)) snprintf(hash, sizeof hash, "%.60s", line + 5);
    else if (!strncmp(line, "cwd ", 4)) snprintf(cwd, sizeof cwd, "%.4000s", line + 4);
    else if (!strncmp(line, "runner ", 7)) snprintf(runner, rlen, "%.4000s", line + 7);
    else if (!strncmp(line, "baseline ", 9)) snprintf(base, sizeof base, "%.4000s", line + 9);
  }
  fclose(f);
  if (!file[0] || !cwd[0] || chdir(cwd) != 0) {
    fprintf(stderr, WHO ": %s: no campaign file or working directory '%s' in it\n", p, cwd);
    return BENCH_EXIT_INPUT;
  }
  int ok;
  char now[64];
  snprintf(now, sizeof now, "fnv1a64:%016llx", (unsigned long long)file_hash(file, &ok));
  if (!ok || strcmp(now, hash) != 0) {
    fprintf(stderr, WHO ": %s/%s: the campaign file changed since %s was planned (%s, now %s)\n",
            cwd, file, dir, hash, ok ? now : "unreadable");
    return BENCH_EXIT_INPUT;
  }
  if (camp_load(file, c, err, sizeof err) != CAMP_OK) {
    fprintf(stderr, "hugbench: %s\n", err);
    return BENCH_EXIT_INPUT;
  }
  if (strlen(base) >= sizeof c->baseline) {
    fprintf(stderr, WHO ": %s: the baseline's path is too long\n", p);
    return BENCH_EXIT_INPUT;
  }
  memcpy(c->baseline, base, strlen(base) + 1);
  return 0;
}

static unsigned *read_todo(const char *dir, const camp_t *c, unsigned *n) {
  char p[PATH_MAX + 32];
  snprintf(p, sizeof p, "%s/todo", dir);
  unsigned *t = malloc((c->n_runs ? c->n_runs : 1) * sizeof *t), v;
  FILE *f = fopen(p, "r");
  *n = 0;
  if (!t || !f) {
    if (f) fclose(f);
    free(t);
    return NULL;
  }
  while (*n < c->n_runs && fscanf(f, "%u", &v) == 1)
    if (v < c->n_runs) t[(*n)++] = v;
  fclose(f);
  return t;
}

/* ======================================================================
 * Slurm
 * ====================================================================== */
static int self_path(char *buf, size_t n) {
  ssize_t l = readlink("/proc/self/exe", buf, n - 1);
  if (l <= 0) return -1;
  buf[l] = '\0';
  return 0;
}

static int on_path(const char *prog) {
  const char *path = getenv("PATH");
  char buf[PATH_MAX];
  if (!path) return 0;
  for (const char *p = path; *p;) {
    size_t l = strcspn(p, ":");
    snprintf(buf, sizeof buf, "%.*s/%s", (int)l, p, prog);
    if (l && access(buf, X_OK) == 0) return 1;
    p += l + (p[l] == ':');
  }
  return 0;
}

/* Runs cmd (a shell command), its output (stdout and stderr) into out.
 * The exit status, or -1. */
static int capture(const char *cmd, char *out, size_t n) {
  char full[CAMP_CMD_MAX];
  snprintf(full, sizeof full, "%s 2>&1", cmd);
  FILE *p = popen(full, "r");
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

static int count_ended(const camp_t *c, const char *dir, const unsigned *todo, unsigned n) {
  int k = 0;
  char p[PATH_MAX + 128];
  for (unsigned i = 0; i < n; i++) {
    snprintf(p, sizeof p, "%s/runs/%s/status", dir, c->runs[todo[i]].id);
    k += access(p, F_OK) == 0;
  }
  return k;
}

/* Submits the runs of DIR/todo as an array and (unless --no-wait) waits for
 * it.  An exit status: 0 once it is done. */
static int slurm_submit(const camp_t *c, const char *dir, const unsigned *todo, unsigned n,
                        const copts_t *o) {
  char script[PATH_MAX + 32], cmd[CAMP_CMD_MAX], out[4096], cwd[PATH_MAX];
  if (!on_path("sbatch")) {
    fprintf(stderr, WHO ": Slurm is not reachable: sbatch is not installed (not on PATH); "
                    "nothing was submitted\n");
    return BENCH_EXIT_SCHEDULER;
  }
  int k = o->shards > 0 ? o->shards : (int)(n < 16 ? n : 16);
  if (k > (int)n) k = (int)n;
  if (getcwd(cwd, sizeof cwd) == NULL) return BENCH_EXIT_OUTPUT;
  snprintf(script, sizeof script, "%s/campaign.sbatch", dir);
  char logs[PATH_MAX + 16];
  snprintf(logs, sizeof logs, "%s/slurm", dir);
  if (mkdir(logs, 0777) != 0 && errno != EEXIST) return BENCH_EXIT_OUTPUT;
  FILE *f = fopen(script, "w");
  if (!f) {
    fprintf(stderr, WHO ": %s: cannot write: %s\n", script, strerror(errno));
    return BENCH_EXIT_OUTPUT;
  }
  char q[3][PATH_MAX + 8] = {"", "", ""}, self[PATH_MAX];
  /* the shard is this hugbench; the runs' program is the plan's runner */
  if (self_path(self, sizeof self) != 0) snprintf(self, sizeof self, "hugbench");
  camp_shell_word(q[0], sizeof q[0], self);
  camp_shell_word(q[1], sizeof q[1], dir);
  fprintf(f, "#!/bin/sh\n# hugbench campaign %s: %u run(s) in %d array task(s)\n", c->id, n, k);
  fprintf(f, "#SBATCH --job-name=hug-%s\n#SBATCH --array=0-%d\n", c->id, k - 1);
  fprintf(f, "#SBATCH --output=%s/slurm/%%A_%%a.out\n#SBATCH --chdir=%s\n", dir, cwd);
  if (o->partition) fprintf(f, "#SBATCH --partition=%s\n", o->partition);
  if (o->time) fprintf(f, "#SBATCH --time=%s\n", o->time);
  if (o->cpus) fprintf(f, "#SBATCH --cpus-per-task=%s\n", o->cpus);
  fprintf(f, "exec %s campaign shard %s \"$((SLURM_ARRAY_TASK_ID + 1))/%d\" --quiet\n", q[0], q[1], k);
  if (fclose(f) != 0) return BENCH_EXIT_OUTPUT;
  cmd[0] = '\0';
  camp_shell_word(cmd, sizeof cmd, "sbatch");
  camp_shell_word(cmd, sizeof cmd, "--parsable");
  camp_shell_word(cmd, sizeof cmd, script);
  int rc = capture(cmd, out, sizeof out);
  out[strcspn(out, "\n")] = rc == 0 ? '\0' : out[strcspn(out, "\n")];
  char *end;
  long job = strtol(out, &end, 10);
  if (rc != 0 || job <= 0 || (*end && *end != ';')) {
    for (char *p = out; *p; p++)
      if (*p == '\n' && p[1]) *p = ' ';
    out[strcspn(out, "\n")] = '\0';
    fprintf(stderr, WHO ": Slurm is not reachable: sbatch failed (exit %d): %s; nothing was "
                    "submitted\n", rc, out);
    return BENCH_EXIT_SCHEDULER;
  }
  fprintf(stderr, WHO ": submitted job %ld: %u run(s) in %d array task(s) (%s)\n", job, n, k, script);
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
static int collect(const camp_t *c, const char *dir, int quiet) {
  char err[1024];
  unsigned done, pass;
  if (camp_collect(c, dir, &done, &pass, err, sizeof err) != CAMP_OK) {
    fprintf(stderr, WHO ": %s\n", err);
    return BENCH_EXIT_OUTPUT;
  }
  if (!quiet)
    printf("hugbench campaign %s: %u run(s): %u passed, %u failed, %u missing or error\n"
           "  %s/campaign.json\n  %s/junit.xml\n",
           c->id, c->n_runs, pass, done - pass, c->n_runs - done, dir, dir);
  return pass == c->n_runs ? BENCH_EXIT_OK : BENCH_EXIT_FAIL;
}

static int execute(const camp_t *c, const char *dir, const char *runner, const unsigned *todo,
                   unsigned n, const copts_t *o) {
  char err[1024];
  if (write_todo(dir, todo, n) != 0) {
    fprintf(stderr, WHO ": %s/todo: cannot write: %s\n", dir, strerror(errno));
    return BENCH_EXIT_OUTPUT;
  }
  if (n > 0 && o->slurm) {
    int rc = slurm_submit(c, dir, todo, n, o);
    if (rc != 0 || o->no_wait) return rc;
  } else if (n > 0) {
    if (!o->quiet)
      fprintf(stderr, WHO " %s: %u run(s), %d at a time, into %s/runs/\n", c->id, n, o->jobs, dir);
    int rc = camp_run_local(c, dir, todo, n, o->jobs, runner, o->quiet, err, sizeof err);
    if (rc < 0) {
      fprintf(stderr, WHO ": %s\n", err);
      collect(c, dir, 1);
      return rc <= -128 ? -rc : BENCH_EXIT_OUTPUT;
    }
  }
  return collect(c, dir, o->quiet);
}

static int parse_opts(int argc, char **argv, copts_t *o) {
  static const struct option opts[] = {
      {"out", required_argument, 0, 'o'},       {"jobs", required_argument, 0, 'j'},
      {"quiet", no_argument, 0, 'q'},           {"runner", required_argument, 0, 'r'},
      {"slurm", no_argument, 0, 's'},           {"shards", required_argument, 0, 'k'},
      {"partition", required_argument, 0, 'p'}, {"time", required_argument, 0, 't'},
      {"cpus-per-task", required_argument, 0, 'c'}, {"no-wait", no_argument, 0, 'n'},
      {"baseline", required_argument, 0, 'b'},
      {"help", no_argument, 0, 'h'},            {0, 0, 0, 0}};
  int ch;
  optind = 1;
  while ((ch = getopt_long(argc, argv, "hj:", opts, NULL)) != -1) {
    char *end;
    long v;
    switch (ch) {
    case 'o': o->out = optarg; break;
    case 'j':
    case 'k':
      v = strtol(optarg, &end, 10);
      if (*end || v < 1 || v > (ch == 'j' ? 64 : 10000)) {
        fprintf(stderr, WHO ": %s: '%s' is not a count in 1..%d\n", ch == 'j' ? "-j" : "--shards",
                optarg, ch == 'j' ? 64 : 10000);
        return BENCH_EXIT_USAGE;
      }
      if (ch == 'j') o->jobs = (int)v, o->jobs_set = 1;
      else o->shards = (int)v;
      break;
    case 'q': o->quiet = 1; break;
    case 'r': o->runner = optarg; break;
    case 's': o->slurm = 1; break;
    case 'p': o->partition = optarg; break;
    case 't': o->time = optarg; break;
    case 'c': o->cpus = optarg; break;
    case 'n': o->no_wait = 1; break;
    case 'b': o->baseline = optarg; break;
    case 'h': campaign_help(); return -1;
    default: return BENCH_EXIT_USAGE;
    }
  }
  return 0;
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
  char err[2048], runner[PATH_MAX], dir[PATH_MAX];
  camp_t c;
  if (!strcmp(sub, "run") || !strcmp(sub, "list")) {
    if (npos != 1 || (!strcmp(sub, "run") && !o.out)) {
      fprintf(stderr, WHO " %s: give one campaign FILE%s (see --help)\n", sub,
              strcmp(sub, "run") ? "" : " and --out DIR");
      return BENCH_EXIT_USAGE;
    }
    if (camp_load(pos[0], &c, err, sizeof err) != CAMP_OK) {
      fprintf(stderr, "hugbench: %s\nhugbench: nothing was run\n", err);
      return BENCH_EXIT_INPUT;
    }
    if (!strcmp(sub, "list")) {
      static char cmd[CAMP_CMD_MAX];
      for (unsigned i = 0; i < c.n_runs; i++)
        if (camp_run_command(&c, i, cmd, sizeof cmd) == CAMP_OK)
          printf("%s\t%lld\t%s\n", c.runs[i].id, c.runs[i].seed, cmd);
      camp_free(&c);
      return BENCH_EXIT_OK;
    }
    if (o.runner) snprintf(runner, sizeof runner, "%s", o.runner);
    else if (self_path(runner, sizeof runner) != 0) snprintf(runner, sizeof runner, "%s", "hugbench");
    if (o.baseline && set_baseline(&c, o.baseline) != 0) {
      camp_free(&c);
      return BENCH_EXIT_INPUT;
    }
    if ((mkdir(o.out, 0777) != 0 && errno != EEXIST) || realpath(o.out, dir) == NULL ||
        write_plan(dir, pos[0], runner, c.baseline) != 0) {
      fprintf(stderr, WHO ": %s: cannot write: %s\n", o.out, strerror(errno));
      camp_free(&c);
      return BENCH_EXIT_OUTPUT;
    }
    int lock = ses_lock_dir(dir); /* one campaign at a time in DIR */
    unsigned *todo = lock >= 0 ? malloc(c.n_runs * sizeof *todo) : NULL;
    for (unsigned i = 0; todo && i < c.n_runs; i++) todo[i] = i;
    rc = todo ? execute(&c, dir, runner, todo, c.n_runs, &o) : BENCH_EXIT_OUTPUT;
    free(todo);
    if (lock >= 0) close(lock);
    camp_free(&c);
    return rc;
  }
  if (strcmp(sub, "resume") && strcmp(sub, "collect") && strcmp(sub, "shard")) {
    fprintf(stderr, WHO ": unknown subcommand '%s' (run, resume, collect, shard, list)\n", sub);
    return BENCH_EXIT_USAGE;
  }
  if (npos != (strcmp(sub, "shard") ? 1 : 2)) {
    fprintf(stderr, WHO " %s: give DIR%s (see --help)\n", sub, strcmp(sub, "shard") ? "" : " K/N");
    return BENCH_EXIT_USAGE;
  }
  int shard_k = 0, shard_n = 0;
  if (!strcmp(sub, "shard")) {
    char *e1, *e2 = NULL;
    long a = strtol(pos[1], &e1, 10), b = *e1 == '/' ? strtol(e1 + 1, &e2, 10) : 0;
    if (e1 == pos[1] || *e1 != '/' || !e2 || *e2 || b < 1 || a < 1 || a > b) {
      fprintf(stderr, WHO " shard: '%s' is not K/N with 1 <= K <= N\n", pos[1]);
      return BENCH_EXIT_USAGE;
    }
    shard_k = (int)a, shard_n = (int)b;
  }
  snprintf(dir, sizeof dir, "%s", pos[0]);
  runner[0] = '\0';
  if ((rc = open_plan(dir, sizeof dir, &c, runner, sizeof runner)) != 0) return rc;
  if (o.baseline && set_baseline(&c, o.baseline) != 0) {
    camp_free(&c);
    return BENCH_EXIT_INPUT;
  }
  if (o.runner || o.baseline) { /* resume --runner/--baseline: for the runs to come, shards too */
    if (o.runner) snprintf(runner, sizeof runner, "%s", o.runner);
    if (!strcmp(sub, "resume") && write_plan(dir, c.file, runner, c.baseline) != 0) {
      fprintf(stderr, WHO ": %s/campaign.plan: cannot write: %s\n", dir, strerror(errno));
      camp_free(&c);
      return BENCH_EXIT_OUTPUT;
    }
  }
  if (!runner[0] && self_path(runner, sizeof runner) != 0) snprintf(runner, sizeof runner, "hugbench");
  if (!strcmp(sub, "collect")) {
    rc = collect(&c, dir, o.quiet);
  } else if (!strcmp(sub, "shard")) {
    unsigned n;
    unsigned *todo = read_todo(dir, &c, &n);
    if (!todo) {
      fprintf(stderr, WHO " shard: %s/todo: cannot read\n", dir);
      camp_free(&c);
      return BENCH_EXIT_INPUT;
    }
    unsigned lo = (unsigned)((unsigned long long)(shard_k - 1) * n / (unsigned)shard_n),
             hi = (unsigned)((unsigned long long)shard_k * n / (unsigned)shard_n);
    const char *cpt = getenv("SLURM_CPUS_PER_TASK");
    if (!o.jobs_set && cpt && atoi(cpt) > 0) o.jobs = atoi(cpt) > 64 ? 64 : atoi(cpt);
    rc = camp_run_local(&c, dir, todo + lo, hi - lo, o.jobs, runner, o.quiet, err, sizeof err);
    if (rc < 0) fprintf(stderr, WHO " shard: %s\n", err);
    rc = rc < 0 ? (rc <= -128 ? -rc : BENCH_EXIT_OUTPUT) : BENCH_EXIT_OK;
    free(todo);
  } else { /* resume */
    int lock = ses_lock_dir(dir);
    unsigned *todo = lock >= 0 ? malloc((c.n_runs ? c.n_runs : 1) * sizeof *todo) : NULL, n = 0;
    for (unsigned i = 0; todo && i < c.n_runs; i++)
      if (camp_run_state(&c, dir, i) != CAMP_RUN_DONE) todo[n++] = i;
    if (!o.quiet) fprintf(stderr, WHO " resume: %u of %u run(s) to run again\n", n, c.n_runs);
    rc = todo ? execute(&c, dir, runner, todo, n, &o) : BENCH_EXIT_OUTPUT;
    free(todo);
    if (lock >= 0) close(lock);
  }
  camp_free(&c);
  return rc;
}
