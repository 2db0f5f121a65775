/* hugbench test / hugbench suite: the scenario runner. */
#include <dirent.h>
#include <fnmatch.h>
#include <errno.h>
#include <limits.h>
#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "hug/bench_psu_desc.h"
#include "hug/bench_scenario.h"
#include "hug/bench_set.h"
#include "hug/bench_campaign.h"
#include "hug/bench_pool.h"
#include "hug/rpt.h"
#include "hug/bench_session.h"

#define MAX_SCN 256
#define MAX_IF 16
#define MAX_SETS 64
#define MAX_REPEAT 1000

typedef struct {
  char path[1024];
  char dir[PATH_MAX];
  scn_scenario_t s;
  double duration;
  int status;  /* its exit status, as an exit code; -1 not run */
  int verdict; /* 0 pass 1 fail 2 error, from verdicts.json */
  int as_expected;
  char *veh; /* the vehicle document as --set edited it (NULL: the file) */
  size_t veh_len;
  char vehicle[PATH_MAX + 16]; /* DIR/vehicle.yaml when veh */
  char command[4096];          /* the command that reproduces this run */
} job_t;

/* The command line of test and suite, once parsed. */
typedef struct {
  const char *out, *junit, *html, *filter;
  char iflist[512];
  char *ifs[MAX_IF];
  int nif, jobs, quiet, list, shard_k, shard_n;
} test_args_t;

/* One `test` or `suite`: its options, its scenarios, their jobs. */
typedef struct {
  /* --seed, --set, --repeat: applied to every scenario, in order. */
  struct {
    int have_seed;
    long long seed;
    int n;
    char key[MAX_SETS][SCN_SET_KEY_MAX], value[MAX_SETS][SCN_SET_VALUE_MAX];
    const char *arg[MAX_SETS]; /* as given: "KEY=VALUE" */
    int repeat;
  } set;
  ses_opts_t dds;                      /* the DDS and Modbus options of the command line */
  int rt_overruns_set, rt_latency_set; /* --max-overruns / --max-latency given: they
                                          override the scenarios' realtime limits */
  const char *baseline;                /* --baseline DIR: each run compared with DIR/<id>/ */
  test_args_t a;
  ses_opts_t o; /* a scenario's run options (checked before anything starts; a job's) */
  job_t jobs[MAX_SCN];
  bench_pool_job_t pool[MAX_SCN]; /* the jobs' records in the pool */
  char **ifs;                     /* while the jobs run: the interfaces, progress */
  int nif, tty, quiet;
  double next_show;
} test_cmd_t;

/* A job's SIGINT and SIGTERM: its run stops, says interrupted. */
static void child_signal(int sig) {
  cli_request_stop(sig);
}

static const char *sig_name(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal";
}

static void test_help(const char *cmd) {
  int suite = !strcmp(cmd, "suite");
  if (suite)
    printf("usage: hugbench suite [OPTIONS] DIR...\n"
           "\n"
           "Runs every scenario file (*.yaml, fixtures/scenarios/README.md) of the folders\n"
           "DIR..., sorted by id, -j N at a time, with a progress line per running job, and\n"
           "writes under --out a run directory per scenario and the report of them all:\n"
           "junit.xml (a testsuite per scenario) and report.html (with the requirement ->\n"
           "scenario -> check matrix).  --list, --filter and --shard choose what runs, so\n"
           "CI can split one suite over machines.  For one or a few named files, use\n"
           "hugbench test.\n");
  else
    printf("usage: hugbench test [OPTIONS] SCENARIO...\n"
           "\n"
           "Runs the scenario files SCENARIO... (fixtures/scenarios/README.md) in the order\n"
           "given and writes under --out a run directory per scenario (telemetry.csv,\n"
           "trace.log, events.csv, run.json, verdicts.json, scenario.yaml, vehicle.yaml,\n"
           "summary.txt) and the report of them all: junit.xml and report.html.  --repeat N\n"
           "runs each N times with successive seeds.  For every scenario of a folder, with\n"
           "--list/--filter/--shard, use hugbench suite.\n");
  printf("\n"
         "Every scenario is loaded and checked before the first one starts.  A lockstep\n"
         "scenario with the reference controller runs on an in-process bus unless --if is\n"
         "given (then the hugctl program runs on that CAN interface, e.g. vcan0); so does a\n"
         "realtime one (the controller then steps in process every 100 ms of wall time, as\n"
         "with hugbench run --reference); an external board needs --if.  A failing\n"
         "scenario's line on the console (NOT OK) is followed by its failed checks.\n"
         "\n"
         "  --out DIR        where the run directories go (default test-runs)\n"
         "  --if LIST        CAN interfaces, comma-separated: one per parallel job\n"
         "  -j, --jobs N     scenarios run in parallel (default 1; with --if at most one per\n"
         "                   interface)\n"
         "  --junit FILE     JUnit XML (default OUT/junit.xml)\n"
         "  --html FILE      HTML report (default OUT/report.html)\n"
         "  --quiet          no progress, only the verdicts\n"
         "  --psu FILE       the bench power supply's description (fixtures/instruments/\n"
         "                   README.md) instead of the one a scenario names: this station's\n"
         "                   supply (scenarios with instruments.power_supply)\n"
         "  --seed N         the scenario's seed instead of the file's\n"
         "  --set KEY=VALUE  a scenario or vehicle parameter, as if written in the file\n"
         "                   (repeatable): environment.density=1000, 'initial.depth=5 m',\n"
         "                   'timeline[leak].at=120 s', 'checks[max-depth].band[1]=210',\n"
         "                   'vehicle.hull_hydrodynamics.cd_axial=*1.2' (a multiplier);\n"
         "                   fixtures/scenarios/SETTING.md.  A bad key or value: exit 3\n");
  printf("  --repeat N       each scenario N times, seeds seed, seed+1, ... (OUT/ID-seedS)\n");
  if (suite)
    printf("  --list           print ID, tags, requirements, path of what would run; run nothing\n"
           "  --filter EXPR    GLOB on the id, tag:GLOB, req:GLOB, !TERM; comma-separated\n"
           "  --shard K/N      the K-th of N slices of the sorted list (from 1)\n");
  printf("  --baseline DIR   compare each run with the stored run DIR/<scenario id>/ and its\n"
         "                   tolerances (DIR/<id>/tolerances.txt, else hugbench compare's\n"
         "                   defaults): beyond tolerance the scenario fails (exit 1), the\n"
         "                   console and JUnit (testcase 'baseline') name the metrics; the\n"
         "                   comparison is kept as RUN_DIR/compare.json.  A missing\n"
         "                   baseline: exit 3, nothing started (see hugbench compare "
         "--help)\n" CLI_LOCKSTEP_TIMEOUT_HELP CLI_RT_LIMITS_HELP
         "                   (they override a scenario's realtime: limits)\n");
  printf(CLI_CAN_HELP);
  printf("DDS (every run publishes its live state; see hugbench monitor) and Modbus\n"
         "(bench/MODBUS.md; with -j N, job k serves on PORT + k):\n" CLI_DDS_HELP
         "  --help           this text\n"
         "\n"
         "Exit status: 0 every scenario's verdict is as expected (a scenario that expects to\n"
         "             fail must fail); 1 one is not; 2 bad command line; 3 a scenario file\n"
         "             is missing or malformed (nothing was started); 4 the output cannot be\n"
         "             written: a run's record is incomplete (its verdict is error, the reports\n"
         "             are written and say where the record stops), or another hugbench writes\n"
         "             into --out (OUT/.hugbench.lock is locked: nothing was started); 5 a CAN "
         "interface is missing; 6 the power supply cannot be\n"
         "             reached or set up; 7 a controller failed a run (in lockstep it stopped\n"
         "             answering, its process ended by itself, or a second sender was on the\n"
         "             bus): that run's verdict is error, with the reason; 8 a real-time\n"
         "             run was not real time (its loop fell behind): its verdict is error;\n"
         "             128 + N interrupted by signal N (130 SIGINT, 143 SIGTERM): the running\n"
         "             scenarios are stopped (aborted in the reports), the ones not started\n"
         "             are in the reports as not run (JUnit <skipped>, HTML NOT RUN).\n");
}

/* mkdir -p. */
static int mkdir_p(const char *dir) {
  char p[PATH_MAX];
  size_t l = strlen(dir);
  if (l >= sizeof p) {
    errno = ENAMETOOLONG;
    return -1;
  }
  memcpy(p, dir, l + 1);
  for (char *c = p + 1; *c; c++)
    if (*c == '/') {
      *c = '\0';
      if (mkdir(p, 0777) != 0 && errno != EEXIST) return -1;
      *c = '/';
    }
  return mkdir(p, 0777) != 0 && errno != EEXIST ? -1 : 0;
}

static int by_name(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

/* The *.yaml files of a folder, sorted: all of them, or -1 (errno set:
 * the folder cannot be read; E2BIG: more than max). */
static int list_dir(const char *dir, char **out, int max) {
  DIR *d = opendir(dir);
  if (!d) return -1;
  int n = 0, more = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    size_t l = strlen(e->d_name);
    if (l <= 5 || strcmp(e->d_name + l - 5, ".yaml") != 0) continue;
    if (n == max) { /* every name is counted, none dropped by directory order */
      more = 1;
      continue;
    }
    char *p = malloc(strlen(dir) + l + 2);
    if (!p) break;
    sprintf(p, "%s/%s", dir, e->d_name);
    out[n++] = p;
  }
  closedir(d);
  if (more) {
    for (int i = 0; i < n; i++)
      free(out[i]);
    errno = E2BIG;
    return -1;
  }
  qsort(out, (size_t)n, sizeof *out, by_name);
  return n;
}
/* The `[done/n done] ID pct (t/duration s) ...` line of the running jobs. */
static void show_progress(const test_cmd_t *t, const bench_pool_t *p) {
  char buf[1024];
  int k = snprintf(buf, sizeof buf, "[%d/%d done]", (int)p->done, (int)p->n);
  for (unsigned i = 0; i < p->n && k < (int)sizeof buf - 80; i++)
    if (p->job[i].state == BENCH_POOL_RUNNING)
      k += snprintf(buf + k, sizeof buf - (size_t)k, " %s %3.0f%% (%.0f/%.0f s)", t->jobs[i].s.id,
                    100.0 * p->job[i].at / t->jobs[i].duration, p->job[i].at, t->jobs[i].duration);
  if (t->tty)
    printf("\r\033[K%s", buf);
  else
    printf("%s\n", buf);
  fflush(stdout);
}

/* A job, in its child: the scenario run on its slot's interface and port. */
static int run_child(void *ctx, const bench_pool_child_t *ch, unsigned i) {
  test_cmd_t *t = ctx;
  job_t *j = &t->jobs[i];
  const char *ifname = t->nif ? t->ifs[ch->slot] : NULL;
  bench_pool_child_t me = *ch;
  signal(SIGPIPE, SIG_IGN);
  ses_opts_t *o = &t->o;
  char err[768];
  memset(o, 0, sizeof *o);
  if (ses_opts_from_scenario(o, &j->s, j->path, j->dir, ifname, err, sizeof err) != 0) {
    fprintf(stderr, "hugbench: %s\n", err);
    return BENCH_EXIT_INPUT;
  }
  o->dds = t->dds.dds;
  o->dds_opts = t->dds.dds_opts;
  o->dds_rate = t->dds.dds_rate;
  o->modbus = t->dds.modbus; /* and Modbus (one server per scenario: with -j N, N ports) */
  memcpy(o->mb_host, t->dds.mb_host, sizeof o->mb_host);
  /* each job slot its own port: PORT, PORT + 1, ... (port 0: any free one) */
  o->mb_port = t->dds.mb_port > 0 ? t->dds.mb_port + (ch->slot > 0 ? ch->slot : 0) : 0;
  memcpy(o->mb_rtu, t->dds.mb_rtu, sizeof o->mb_rtu);
  o->mb_rtu_baud = t->dds.mb_rtu_baud;
  o->mb_rtu_parity = t->dds.mb_rtu_parity;
  o->mb_rtu_slave = t->dds.mb_rtu_slave;
  o->mb_clients = t->dds.mb_clients;
  o->mb_idle = t->dds.mb_idle;
  o->max_pause = t->dds.max_pause;
  o->psu_desc = t->dds.psu_desc;
  o->trace_clock = t->dds.trace_clock;
  o->lockstep_timeout = t->dds.lockstep_timeout;
  if (t->rt_overruns_set) {
    o->rt_limits.overruns = t->dds.rt_limits.overruns;
    o->rt_limits.percent = t->dds.rt_limits.percent;
  }
  if (t->rt_latency_set) o->rt_limits.max_latency = t->dds.rt_limits.max_latency;
  if (j->veh) { /* the vehicle as --set edited it: the file the run reads and keeps */
    cli_out_t vo;
    FILE *vf = mkdir_p(j->dir) == 0 ? cli_out_open("hugbench", &vo, j->vehicle, 0) : NULL;
    if (vf == NULL ||
        cli_out_close("hugbench", &vo, fwrite(j->veh, 1, j->veh_len, vf) == j->veh_len) != 0) {
      if (vf == NULL) fprintf(stderr, "hugbench: %s: cannot create: %s\n", j->dir, strerror(errno));
      return BENCH_EXIT_OUTPUT;
    }
    o->vehicle = j->vehicle;
  }
  o->command = j->command;
  o->sets = t->set.arg;
  o->n_sets = t->set.n;
  o->bitrate = t->dds.bitrate; /* --bitrate: the interfaces of --if */
  o->restart_ms = t->dds.restart_ms;
  o->progress = bench_pool_progress;
  o->progress_ctx = &me;
  ses_result_t r;
  int rc = cli_run(o, &r);
  bench_pool_progress(&me, r.simulated, o->duration);
  return rc;
}

/* word as one shell word (the quoting a campaign's reproduce commands share). */
#define shell_word camp_shell_word

/* A loader's message without its FILE:LINE:COL (that of the edited document). */
static const char *without_pos(const char *msg) {
  const char *f = strstr(msg, "field '"), *g;
  while (f && (g = strstr(f + 1, "field '")) != NULL)
    f = g; /* the innermost (the vehicle's) */
  return f ? f : msg;
}

/* Two --set (or --seed and --set seed) of one field: only the last would
 * be applied, and the record would list both.  SCN_OK, or SCN_ESCHEMA with
 * both spellings printed. */
static int check_same_fields(const test_cmd_t *t, const scn_set_t *st, const char *path) {
  scn_key_info_t *in = calloc((size_t)t->set.n + 1, sizeof *in);
  char err[1024], a[3 * SCN_SET_VALUE_MAX], b[3 * sizeof err];
  int rc = in != NULL ? SCN_OK : SCN_ENOMEM, n = 0;
  if (rc == SCN_OK && (t->set.have_seed || t->set.repeat > 1))
    rc = scn_set_key(st, "seed", &in[n++], err, sizeof err);
  for (int k = 0; rc == SCN_OK && k < t->set.n; k++, n++) {
    rc = scn_set_key(st, t->set.key[k], &in[n], err, sizeof err);
    if (rc != SCN_OK) {
      fprintf(stderr, "hugbench: --set %s: %s: %s\n", ses_escape(a, sizeof a, t->set.arg[k]), path,
              ses_escape(b, sizeof b, err));
      break;
    }
    for (int q = 0; q < n; q++) {
      if (!scn_set_same_field(in[q].canon, in[n].canon)) continue;
      int seed = q == 0 && (t->set.have_seed || t->set.repeat > 1);
      fprintf(
          stderr, "hugbench: --set %s and %s%s set the same field ('%s'): give one\n",
          ses_escape(a, sizeof a, t->set.arg[k]), seed ? "--seed" : "--set ",
          seed ? ""
               : ses_escape(b, sizeof b, t->set.arg[q - (t->set.have_seed || t->set.repeat > 1)]),
          in[n].canon);
      rc = SCN_ESCHEMA;
      break;
    }
  }
  free(in);
  return rc;
}

/* Loads one scenario with --seed and --set applied (the r-th repeat: seed
 * + r).  0, or -1 with the error printed. */
static int load_job(const test_cmd_t *t, job_t *j, int r) {
  char err[1024], v[32];
  scn_set_t *st = NULL;
  int rc = scn_set_open(j->path, &st, err, sizeof err);
  if (rc != SCN_OK) {
    fprintf(stderr, "hugbench: %s\n", err);
    return -1;
  }
  rc = scn_set_load(st, &j->s, err, sizeof err);
  long long seed = t->set.have_seed ? t->set.seed : j->s.has_seed ? j->s.seed : 1;
  if (rc == SCN_OK && (t->set.have_seed || t->set.repeat > 1)) {
    snprintf(v, sizeof v, "%lld", seed + r);
    rc = scn_set_apply(st, "seed", v, err, sizeof err);
    if (rc == SCN_OK) rc = scn_set_load(st, &j->s, err, sizeof err);
    if (rc != SCN_OK) fprintf(stderr, "hugbench: --seed %lld: %s: %s\n", seed + r, j->path, err);
  }
  if (rc == SCN_OK) rc = check_same_fields(t, st, j->path);
  for (int k = 0; rc == SCN_OK && k < t->set.n; k++) {
    rc = scn_set_apply(st, t->set.key[k], t->set.value[k], err, sizeof err);
    if (rc == SCN_OK) rc = scn_set_load(st, &j->s, err, sizeof err);
    if (rc != SCN_OK) {
      char a[3 * SCN_SET_VALUE_MAX], e[3 * sizeof err];
      fprintf(stderr, "hugbench: --set %s: %s: %s\n", ses_escape(a, sizeof a, t->set.arg[k]),
              j->path, ses_escape(e, sizeof e, without_pos(err)));
      rc = SCN_ESCHEMA;
    }
  }
  if (rc == SCN_OK) {
    size_t len;
    const char *vt = scn_set_vehicle_text(st, &len);
    if (vt && (j->veh = malloc(len)) != NULL) {
      memcpy(j->veh, vt, len);
      j->veh_len = len;
    }
    if (!j->s.has_seed) j->s.seed = 1;
    snprintf(v, sizeof v, "%lld", j->s.has_seed ? j->s.seed : 1);
    j->command[0] = '\0';
    int cut = shell_word(j->command, sizeof j->command, "hugbench") |
              shell_word(j->command, sizeof j->command, "test") |
              shell_word(j->command, sizeof j->command, j->path) |
              shell_word(j->command, sizeof j->command, "--seed") |
              shell_word(j->command, sizeof j->command, v);
    for (int k = 0; k < t->set.n; k++)
      cut |= shell_word(j->command, sizeof j->command, "--set") |
             shell_word(j->command, sizeof j->command, t->set.arg[k]);
    if (cut) { /* the record's reproduce line is never a cut command */
      fprintf(stderr,
              "hugbench: %s: the command that reproduces the run is longer than %zu bytes\n",
              j->path, sizeof j->command - 1);
      rc = SCN_ESCHEMA;
    }
  }
  scn_set_close(st);
  return rc == SCN_OK ? 0 : -1;
}

/* Loads and checks every scenario (and --psu) before anything starts.
 * Returns 0, or 1 when one is bad (each printed). */
static int load_all(test_cmd_t *t, char **paths, int n, const char *out, char **ifs, int nif,
                    int jobs) {
  char err[1024];
  int bad = 0;
  for (int i = 0; i < n; i++) {
    job_t *j = &t->jobs[i];
    memset(j, 0, sizeof *j);
    snprintf(j->path, sizeof j->path, "%s", paths[i]);
    if (load_job(t, j, i % t->set.repeat) != 0) {
      bad = 1;
      continue;
    }
    for (int k = 0; k < i && t->set.repeat == 1; k++)
      if (!strcmp(t->jobs[k].s.id, j->s.id)) {
        fprintf(stderr, "hugbench: %s: id '%s' is also the id of %s\n", paths[i], j->s.id,
                t->jobs[k].path);
        bad = 1;
      }
    int w = t->set.repeat > 1
                ? snprintf(j->dir, sizeof j->dir, "%s/%s-seed%lld", out, j->s.id, j->s.seed)
                : snprintf(j->dir, sizeof j->dir, "%s/%s", out, j->s.id);
    if (w < 0 || (size_t)w >= sizeof j->dir ||
        rpt_path_join(j->vehicle, sizeof j->vehicle, j->dir, "vehicle.yaml") != 0) {
      fprintf(stderr, "hugbench: %s: the run directory's path (under %s) is too long\n", paths[i],
              out);
      bad = 1;
      continue;
    }
    j->duration = j->s.duration;
    if (ses_opts_from_scenario(&t->o, &j->s, j->path, j->dir, nif ? ifs[0] : NULL, err,
                               sizeof err) != 0) {
      fprintf(stderr, "hugbench: %s\n", err);
      bad = 1;
      continue;
    }
    if (cli_validate(&t->o) != 0) bad = 1;
    if (j->s.psu.present && jobs > 1)
      for (int k = 0; k < i; k++)
        if (t->jobs[k].s.psu.present) {
          fprintf(stderr,
                  "hugbench: %s and %s both drive the bench power supply: with -j %d they would "
                  "share it; run them with -j 1\n",
                  t->jobs[k].path, paths[i], jobs);
          bad = 1;
          break;
        }
  }
  if (t->dds.psu_desc) {
    mbio_psu_desc_t d;
    if (mbio_psu_load(t->dds.psu_desc, &d, err, sizeof err) != MBIO_PSU_OK) {
      fprintf(stderr, "hugbench: --psu: %s\n", err);
      bad = 1;
    }
  }
  return bad;
}

/* The checks of a run that failed or could not be decided, a line each
 * under its verdict line: name, what was expected, what was seen, when it
 * first left the band.  Text from files is escaped. */
static void failed_checks(const rpt_run_t *r, char *out, size_t cap) {
  size_t k = 0;
  out[0] = '\0';
  for (size_t i = 0; i < r->n_checks && k + 1 < cap; i++) {
    const rpt_check_t *c = &r->checks[i];
    if (c->verdict == RPT_PASS) continue;
    char id[200], ex[200], ac[200], when[96] = "";
    if (c->has_first)
      snprintf(when, sizeof when, ", first out of the band at t = %.3f s (%g)", c->first_t_s,
               c->first_value);
    else if (c->has_t)
      snprintf(when, sizeof when, " at t = %.3f s", c->t_s);
    int w = snprintf(out + k, cap - k, "         %s %s: expected %s, actual %s%s\n",
                     c->verdict == RPT_FAIL ? "failed" : "not decided",
                     ses_escape(id, sizeof id, c->id), ses_escape(ex, sizeof ex, c->expected),
                     c->actual[0] ? ses_escape(ac, sizeof ac, c->actual) : "(none)", when);
    if (w < 0 || (size_t)w >= cap - k) {
      snprintf(out + k, cap - k, "         ...\n");
      break;
    }
    k += (size_t)w;
  }
}
/* A job ended (or could not start): its verdict line, and its failed checks. */
static int job_ended(void *ctx, bench_pool_t *p, unsigned i) {
  test_cmd_t *t = ctx;
  job_t *j = &t->jobs[i];
  const bench_pool_job_t *pj = &p->job[i];
  char err[1024];
  if (pj->state == BENCH_POOL_FAILED) {
    fprintf(stderr, "hugbench: cannot start %s: %s\n", j->s.id, strerror(pj->error));
    j->status = BENCH_EXIT_FAIL;
    return 0;
  }
  j->status = WIFEXITED(pj->status) ? WEXITSTATUS(pj->status) : 128 + WTERMSIG(pj->status);
  char bmsg[1400] = "";
  int brc = t->baseline && j->status == 0
                ? cli_baseline_check(j->dir, t->baseline, j->s.id, bmsg, sizeof bmsg)
                : 0;
  if (brc == BENCH_EXIT_OUTPUT) j->status = brc;
  rpt_run_t r;
  j->verdict = 2;
  char reason[600] = "", failed[2048] = "";
  int no_checks = 0;
  if (rpt_load_run(j->dir, &r, err, sizeof err) == 0) {
    j->as_expected = rpt_run_outcome(&r) == RPT_PASS;
    j->verdict = r.verdict == RPT_PASS ? 0 : r.verdict == RPT_FAIL ? 1 : 2;
    char e[560];
    if (r.end_reason && r.end_reason[0])
      snprintf(reason, sizeof reason, ": %s", ses_escape(e, sizeof e, r.end_reason));
    no_checks = r.n_checks == 0;
    failed_checks(&r, failed, sizeof failed);
    rpt_free_run(&r);
  }
  if (j->status != 0 || brc != 0) j->as_expected = 0;
  if (t->tty) printf("\r\033[K");
  printf("%-8s %-28s verdict %-5s (expected %s)%s, %.0f s simulated in %.1f s%s%s%s\n",
         j->as_expected ? "OK" : "NOT OK", j->s.id,
         j->verdict == 0   ? "pass"
         : j->verdict == 1 ? "fail"
                           : "error",
         j->s.expect == SCN_EXPECT_FAIL ? "fail" : "pass", no_checks ? ", NO CHECKS" : "", pj->at,
         pj->wall, j->status ? " (the run itself failed" : "", j->status ? reason : "",
         j->status ? ")" : "");
  if (!j->as_expected) fputs(failed, stdout);
  if (bmsg[0]) printf("         baseline: %s\n", bmsg);
  fflush(stdout);
  return 0;
}

/* After each wait: the progress line, every 250 ms on a terminal, else
 * every 10 s. */
static void job_tick(void *ctx, bench_pool_t *p, double now) {
  test_cmd_t *t = ctx;
  if (t->quiet || p->running == 0 || now < t->next_show) return;
  t->next_show = now + (t->tty ? 0.25 : 10.0);
  show_progress(t, p);
}

/* Runs every job to its end, `jobs` at a time, with progress.  Once the
 * runner is interrupted, the signal goes on to the running scenarios (a
 * SIGTERM to the runner alone, as a CI timeout sends, must end them too);
 * the ones not started are not run (status -1). */
static void run_jobs(test_cmd_t *t, int n, int jobs) {
  bench_pool_cfg_t cfg = {.jobs = jobs,
                          .tick_ms = 200,
                          .child_signal = child_signal,
                          .child = run_child,
                          .ended = job_ended,
                          .tick = job_tick,
                          .ctx = t};
  bench_pool_t pool;
  t->next_show = 0;
  if (bench_pool_init(&pool, &cfg, t->pool, (unsigned)n) == BENCH_POOL_OK) bench_pool_run(&pool);
  for (int i = 0; i < n; i++)
    if (t->pool[i].state == BENCH_POOL_NOT_RUN || t->pool[i].state == BENCH_POOL_WAITING)
      t->jobs[i].status = -1;
  if (t->tty) printf("\r\033[K");
}

/* The JUnit and HTML report of every run that left a record, and the exit
 * status of them all. */
static int report_all(const test_cmd_t *t, int n, const char *out, const char *junit,
                      const char *html, double t_start) {
  int sig = bench_pool_caught();
  char err[1024];
  rpt_run_t *runs = calloc(n > 0 ? (size_t)n : 1u, sizeof *runs);
  int nr = 0, ok = 0, rc = BENCH_EXIT_OK;
  for (int i = 0; runs && i < n; i++) {
    const job_t *j = &t->jobs[i];
    ok += j->as_expected;
    char why[1200];
    if (j->status >= 0 && rpt_load_run(j->dir, &runs[nr], err, sizeof err) == 0) {
      nr++;
      continue;
    }
    /* never started, or left no record: in the reports as not run, with why */
    if (j->status < 0)
      snprintf(why, sizeof why, "the suite was interrupted by %s before it started", sig_name(sig));
    else
      snprintf(why, sizeof why, "its run (exit %d) left no record: %s", j->status, err);
    if (j->status < 0) printf("%-8s %-28s (%s)\n", "NOT RUN", j->s.id, why);
    if (rpt_not_run(j->dir, j->s.id, j->s.title, why, &runs[nr]) == 0) nr++;
  }
  char jp[PATH_MAX], hp[PATH_MAX];
  rc = cli_write_reports("hugbench", runs, (size_t)nr, out, junit, html, jp, hp, sizeof jp);
  for (int i = 0; i < nr; i++)
    rpt_free_run(&runs[i]);
  free(runs);
  printf("hugbench: %d of %d scenario(s) as expected in %.1f s%s\n", ok, n,
         bench_pool_now() - t_start, sig ? " (interrupted)" : "");
  printf("  JUnit   %s\n  HTML    %s\n", jp, hp);
  if (rc) return rc;
  if (sig) return BENCH_EXIT_SIGNAL + sig;
  for (int i = 0; i < n; i++)
    if (t->jobs[i].status == BENCH_EXIT_OUTPUT) return BENCH_EXIT_OUTPUT; /* a record incomplete */
  for (int i = 0; i < n; i++)
    if (t->jobs[i].status == BENCH_EXIT_CAN) return BENCH_EXIT_CAN;
  for (int i = 0; i < n; i++)
    if (t->jobs[i].status == BENCH_EXIT_INSTRUMENT) return BENCH_EXIT_INSTRUMENT;
  for (int i = 0; i < n; i++)
    if (t->jobs[i].status == BENCH_EXIT_CONTROLLER) return BENCH_EXIT_CONTROLLER;
  for (int i = 0; i < n; i++)
    if (t->jobs[i].status == BENCH_EXIT_REALTIME) return BENCH_EXIT_REALTIME;
  return ok == n ? BENCH_EXIT_OK : BENCH_EXIT_FAIL;
}

static int run_scenarios(test_cmd_t *t, char **paths, int n, const char *out, char **ifs, int nif,
                         int jobs, const char *junit, const char *html, int quiet) {
  if (n > MAX_SCN) {
    fprintf(stderr, "hugbench: at most %d scenarios\n", MAX_SCN);
    return BENCH_EXIT_USAGE;
  }
  /* everything is loaded and checked before anything starts */
  if (load_all(t, paths, n, out, ifs, nif, jobs)) {
    fprintf(stderr, "hugbench: nothing was started\n");
    return BENCH_EXIT_INPUT;
  }
  for (int i = 0; t->baseline && i < n; i++) { /* every baseline there before anything starts */
    char bp[PATH_MAX];
    struct stat st;
    int w = snprintf(bp, sizeof bp, "%s/%s/run.json", t->baseline, t->jobs[i].s.id);
    if (w < 0 || (size_t)w >= sizeof bp) {
      fprintf(stderr,
              "hugbench: --baseline %s: the path is too long\nhugbench: nothing was started\n",
              t->baseline);
      return BENCH_EXIT_INPUT;
    }
    if (stat(bp, &st) != 0) {
      fprintf(stderr,
              "hugbench: --baseline: %s: no baseline for %s (%s)\nhugbench: nothing was "
              "started\n",
              bp, t->jobs[i].s.id, strerror(errno));
      return BENCH_EXIT_INPUT;
    }
  }
  if (mkdir_p(out) != 0) {
    fprintf(stderr, "hugbench: %s: cannot create: %s\n", out, strerror(errno));
    return BENCH_EXIT_OUTPUT;
  }
  if (nif && jobs > nif) {
    fprintf(stderr, "hugbench: -j %d needs %d interfaces (--if gives %d)\n", jobs, jobs, nif);
    return BENCH_EXIT_USAGE;
  }
  /* one writer at a time in OUT: a second suite is refused, not mixed in */
  int lock = cli_lock_dir(out);
  if (lock < 0) return BENCH_EXIT_OUTPUT;
  bench_pool_catch(NULL); /* SIGINT and SIGTERM, from here to the exit */
  t->ifs = ifs;
  t->nif = nif;
  t->quiet = quiet;
  t->tty = isatty(1) && !quiet;
  double t_start = bench_pool_now();
  if (!quiet)
    printf("hugbench: %d scenario(s), %d at a time, on %s; run directories in %s/\n", n, jobs,
           nif ? "CAN interfaces" : "the in-process lockstep bus", out);
  run_jobs(t, n, jobs);
  int rc = report_all(t, n, out, junit, html, t_start);
  close(lock);
  return rc;
}

/* --shard K/N: 1 <= K <= N.  0, or -1 (printed). */
static int parse_shard(const char *arg, int *k, int *n) {
  char *e1, *e2;
  long a = strtol(arg, &e1, 10), b = e1 != arg && *e1 == '/' ? strtol(e1 + 1, &e2, 10) : 0;
  if (e1 == arg || *e1 != '/' || e2 == e1 + 1 || *e2 || b < 1 || b > MAX_SCN || a < 1 || a > b) {
    fprintf(stderr,
            "hugbench suite: --shard '%s': not K/N with N in 1..%d and K in 1..N (the K-th of N "
            "slices, from 1: 1/3, 2/3, 3/3)\n",
            arg, MAX_SCN);
    return -1;
  }
  *k = (int)a;
  *n = (int)b;
  return 0;
}

/* 1 when scenario s matches one term of a --filter (tag:GLOB, req:GLOB,
 * id:GLOB or GLOB on the id). */
static int term_matches(const scn_scenario_t *s, const char *term) {
  const char *g;
  if ((g = strncmp(term, "tag:", 4) == 0 ? term + 4 : NULL) != NULL) {
    for (unsigned i = 0; i < s->n_tags; i++)
      if (fnmatch(g, s->tags[i], 0) == 0) return 1;
    return 0;
  }
  if ((g = strncmp(term, "req:", 4) == 0 ? term + 4 : NULL) != NULL) {
    for (unsigned i = 0; i < s->n_requirements; i++)
      if (fnmatch(g, s->requirements[i], 0) == 0) return 1;
    return 0;
  }
  return fnmatch(strncmp(term, "id:", 3) == 0 ? term + 3 : term, s->id, 0) == 0;
}

/* Kept by expr: it matches one of its terms (when it has any that are not
 * !TERM) and none of its !TERMs. */
static int filter_keeps(const scn_scenario_t *s, const char *expr) {
  char buf[1024];
  int any = 0, hit = 0;
  snprintf(buf, sizeof buf, "%s", expr);
  for (char *t = strtok(buf, ","); t; t = strtok(NULL, ",")) {
    if (t[0] == '!') {
      if (term_matches(s, t + 1)) return 0;
      continue;
    }
    any = 1;
    hit |= term_matches(s, t);
  }
  return !any || hit;
}

static int by_id(const void *a, const void *b) {
  const job_t *x = *(const job_t *const *)a, *y = *(const job_t *const *)b;
  int c = strcmp(x->s.id, y->s.id);
  return c ? c : strcmp(x->path, y->path);
}

/* --filter, then the sort by id, then --shard K/N (the K-th of N contiguous
 * slices: entries [(K-1) n / N, K n / N)); --list prints what is left.
 * Reads every file (the loader's checks: a bad one stops everything).
 * Returns the new count of paths, or minus an exit status. */
static int select_scenarios(test_cmd_t *t, char **paths, int n, const char *filter, int k,
                            int nshard, int list) {
  char err[1024];
  const job_t *ord[MAX_SCN];
  int idx[MAX_SCN], m = 0, bad = 0;
  for (int i = 0; i < n; i++) {
    job_t *j = &t->jobs[i];
    snprintf(j->path, sizeof j->path, "%s", paths[i]);
    if (scn_load(paths[i], &j->s, err, sizeof err) != SCN_OK) {
      fprintf(stderr, "hugbench: %s\n", err);
      bad = 1;
    } else if (!filter || filter_keeps(&j->s, filter)) {
      ord[m++] = j;
    }
  }
  if (bad) {
    fprintf(stderr, "hugbench: nothing was started\n");
    for (int i = 0; i < n; i++)
      free(paths[i]); /* list_dir's, none kept */
    return -BENCH_EXIT_INPUT;
  }
  qsort(ord, (size_t)m, sizeof ord[0], by_id);
  for (int i = 0; i < m; i++)
    idx[i] = (int)(ord[i] - t->jobs);
  int lo = 0, hi = m;
  if (nshard > 0) {
    lo = (int)((long)(k - 1) * m / nshard);
    hi = (int)((long)k * m / nshard);
  }
  char *sel[MAX_SCN];
  int out = 0;
  for (int i = lo; i < hi; i++)
    sel[out++] = paths[idx[i]];
  if (list) {
    for (int i = lo; i < hi; i++) {
      const scn_scenario_t *s = &t->jobs[idx[i]].s;
      printf("%s\t", s->id);
      for (unsigned q = 0; q < s->n_tags; q++)
        printf("%s%s", q ? "," : "", s->tags[q]);
      printf("%s\t", s->n_tags ? "" : "-");
      for (unsigned q = 0; q < s->n_requirements; q++)
        printf("%s%s", q ? "," : "", s->requirements[q]);
      printf("%s\t%s\n", s->n_requirements ? "" : "-", t->jobs[idx[i]].path);
    }
  }
  /* the paths (list_dir's) that the filter or the shard dropped */
  unsigned char kept[MAX_SCN] = {0};
  for (int i = lo; i < hi; i++)
    kept[idx[i]] = 1;
  for (int i = 0; i < n; i++)
    if (!kept[i]) free(paths[i]);
  for (int i = 0; i < out; i++)
    paths[i] = sel[i];
  if (out == 0 && !list) {
    fprintf(
        stderr,
        "hugbench suite: no scenario left by --filter/--shard\nhugbench: nothing was started\n");
    return -BENCH_EXIT_INPUT;
  }
  return out;
}

/* One option of test/suite: -1 to go on, else the exit status. */
static int test_option(test_cmd_t *t, int c, const char *cmd, int suite, test_args_t *a) {
  switch (c) {
  case 'o':
    a->out = optarg;
    break;
  case 'i':
    snprintf(a->iflist, sizeof a->iflist, "%s", optarg);
    for (char *w = strtok(a->iflist, ","); w && a->nif < MAX_IF; w = strtok(NULL, ","))
      a->ifs[a->nif++] = w;
    if (a->nif == 0) {
      fprintf(stderr, "hugbench %s: --if: no interface\n", cmd);
      return BENCH_EXIT_USAGE;
    }
    break;
  case 'j': {
    char *end;
    long v = strtol(optarg, &end, 10);
    if (*end || v < 1 || v > 64) {
      fprintf(stderr, "hugbench %s: -j: '%s' is not a number of jobs in 1..64\n", cmd, optarg);
      return BENCH_EXIT_USAGE;
    }
    a->jobs = (int)v;
    break;
  }
  case 'J':
    a->junit = optarg;
    break;
  case 'H':
    a->html = optarg;
    break;
  case 'q':
    a->quiet = 1;
    break;
  case 'P':
    t->dds.psu_desc = optarg;
    break;
  case 'W': {
    char *end;
    double x = strtod(optarg, &end);
    if (*end || end == optarg || !(x > 0.0 && x < 1e6)) {
      fprintf(stderr,
              "hugbench %s: --lockstep-timeout: '%s' is not a positive number of "
              "seconds\n",
              cmd, optarg);
      return BENCH_EXIT_USAGE;
    }
    t->dds.lockstep_timeout = x;
    break;
  }
  case 'h':
    test_help(cmd);
    return BENCH_EXIT_OK;
  case 0x1306:
    t->baseline = optarg;
    break;
  case 0x1300: {
    char *end;
    errno = 0;
    long long v = strtoll(optarg, &end, 10);
    if (end == optarg || *end || errno == ERANGE) {
      fprintf(stderr, "hugbench %s: --seed: '%s' is not an integer\n", cmd, optarg);
      return BENCH_EXIT_USAGE;
    }
    t->set.have_seed = 1;
    t->set.seed = v;
    break;
  }
  case 0x1301: {
    char why[128];
    if (t->set.n == MAX_SETS) {
      fprintf(stderr, "hugbench %s: at most %d --set\n", cmd, MAX_SETS);
      return BENCH_EXIT_USAGE;
    }
    if (scn_set_split(optarg, t->set.key[t->set.n], sizeof t->set.key[0], t->set.value[t->set.n],
                      sizeof t->set.value[0], why, sizeof why) != 0) {
      char q[3 * SCN_SET_VALUE_MAX];
      fprintf(stderr, "hugbench %s: --set %s: %s (--set KEY=VALUE)\n", cmd,
              ses_escape(q, sizeof q, optarg), why);
      return BENCH_EXIT_INPUT;
    }
    t->set.arg[t->set.n++] = optarg;
    break;
  }
  case 0x1302: {
    char *end;
    long v = strtol(optarg, &end, 10);
    if (end == optarg || *end || v < 1 || v > MAX_REPEAT) {
      fprintf(stderr, "hugbench %s: --repeat: '%s' is not a count in 1..%d\n", cmd, optarg,
              MAX_REPEAT);
      return BENCH_EXIT_USAGE;
    }
    t->set.repeat = (int)v;
    break;
  }
  case 0x1303:
  case 0x1304:
  case 0x1305:
    if (!suite) {
      fprintf(stderr, "hugbench test: --list, --filter and --shard belong to hugbench suite "
                      "(see hugbench suite --help)\n");
      return BENCH_EXIT_USAGE;
    }
    if (c == 0x1303)
      a->list = 1;
    else if (c == 0x1304)
      a->filter = optarg;
    else if (parse_shard(optarg, &a->shard_k, &a->shard_n) != 0)
      return BENCH_EXIT_USAGE;
    break;
  case 0x1100:
  case 0x1101:
    if (cli_rt_limits_option(&t->dds, c, optarg) != 1) return BENCH_EXIT_USAGE;
    if (c == 0x1100)
      t->rt_overruns_set = 1;
    else
      t->rt_latency_set = 1;
    break;
  case 0x1200:
  case 0x1201:
    if (cli_can_option(&t->dds, c, optarg) != 1) return BENCH_EXIT_USAGE;
    break;
  default:
    if (cli_dds_option(&t->dds, c, optarg) != 1) return BENCH_EXIT_USAGE;
    break;
  }
  return -1;
}

/* The scenario files named (test) or found in the folders (suite), then
 * the suite's selection; their count, or minus an exit status. */
static int collect_paths(test_cmd_t *t, int argc, char **argv, int suite, const test_args_t *a,
                         char **paths) {
  int n = 0;
  for (int i = optind; i < argc; i++) {
    if (!suite) {
      if (n == MAX_SCN) {
        fprintf(stderr, "hugbench test: more than %d scenarios\nhugbench: nothing was started\n",
                MAX_SCN);
        return -BENCH_EXIT_INPUT;
      }
      paths[n++] = argv[i];
      continue;
    }
    int k = list_dir(argv[i], paths + n, MAX_SCN - n);
    if (k <= 0) { /* nothing kept: what the folders before gave is freed */
      int e = errno;
      for (int j = 0; j < n; j++)
        free(paths[j]);
      errno = e;
    }
    if (k < 0 && errno == E2BIG) {
      fprintf(stderr,
              "hugbench suite: %s: more than %d scenarios in all\nhugbench: nothing was started\n",
              argv[i], MAX_SCN);
      return -BENCH_EXIT_INPUT;
    }
    if (k < 0) {
      fprintf(stderr,
              "hugbench suite: %s: cannot read the folder: %s\nhugbench: nothing was started\n",
              argv[i], strerror(errno));
      return -BENCH_EXIT_INPUT;
    }
    if (k == 0) {
      fprintf(stderr,
              "hugbench suite: %s: no *.yaml scenario in it\nhugbench: nothing was started\n",
              argv[i]);
      return -BENCH_EXIT_INPUT;
    }
    n += k;
  }
  if (suite) n = select_scenarios(t, paths, n, a->filter, a->shard_k, a->shard_n, a->list);
  return n;
}

/* --repeat: each scenario repeat times in a row (seeds seed, seed + 1, ...);
 * the new count, or minus an exit status. */
static int expand_repeats(const test_cmd_t *t, char **paths, int n, const char *cmd) {
  if (t->set.repeat <= 1) return n;
  if ((long)n * t->set.repeat > MAX_SCN) {
    fprintf(stderr, "hugbench %s: at most %d runs (%d scenario(s) x --repeat %d)\n", cmd, MAX_SCN,
            n, t->set.repeat);
    return -BENCH_EXIT_USAGE;
  }
  for (int i = n - 1; i >= 0; i--)
    for (int r = t->set.repeat - 1; r >= 0; r--)
      paths[i * t->set.repeat + r] = paths[i];
  return n * t->set.repeat;
}

static int test_with(test_cmd_t *t, int argc, char **argv, int suite) {
  const char *cmd = suite ? "suite" : "test";
  static const struct option opts[] = {{"out", required_argument, 0, 'o'},
                                       {"if", required_argument, 0, 'i'},
                                       {"jobs", required_argument, 0, 'j'},
                                       {"junit", required_argument, 0, 'J'},
                                       {"html", required_argument, 0, 'H'},
                                       {"quiet", no_argument, 0, 'q'},
                                       {"help", no_argument, 0, 'h'},
                                       {"psu", required_argument, 0, 'P'},
                                       {"lockstep-timeout", required_argument, 0, 'W'},
                                       {"seed", required_argument, 0, 0x1300},
                                       {"set", required_argument, 0, 0x1301},
                                       {"repeat", required_argument, 0, 0x1302},
                                       {"list", no_argument, 0, 0x1303},
                                       {"filter", required_argument, 0, 0x1304},
                                       {"shard", required_argument, 0, 0x1305},
                                       {"baseline", required_argument, 0, 0x1306},
                                       CLI_DDS_LONGOPTS,
                                       CLI_RT_LIMITS_LONGOPTS,
                                       CLI_CAN_LONGOPTS,
                                       {0, 0, 0, 0}};
  test_args_t *a = &t->a;
  ses_opts_default(&t->dds);
  a->out = "test-runs";
  a->jobs = 1;
  t->set.repeat = 1;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "hj:", opts, NULL)) != -1) {
    int rc = test_option(t, c, cmd, suite, a);
    if (rc >= 0) return rc;
  }
  if (optind >= argc) {
    fprintf(stderr, "hugbench %s: no %s (see --help)\n", cmd, suite ? "folder" : "scenario file");
    return BENCH_EXIT_USAGE;
  }
  char *paths[MAX_SCN], *owned[MAX_SCN];
  int n = collect_paths(t, argc, argv, suite, a, paths);
  if (n < 0) return -n;
  /* a suite's paths are its own (the folders' names, allocated); a test's
   * are the command line's */
  int n_owned = suite ? n : 0, rc;
  for (int i = 0; i < n_owned; i++)
    owned[i] = paths[i];
  if (a->list)
    rc = BENCH_EXIT_OK;
  else if ((n = expand_repeats(t, paths, n, cmd)) < 0)
    rc = -n;
  else
    rc = run_scenarios(t, paths, n, a->out, a->ifs, a->nif, a->jobs, a->junit, a->html, a->quiet);
  for (int i = 0; i < n_owned; i++)
    free(owned[i]);
  return rc;
}

static int test_main(int argc, char **argv, int suite) {
  test_cmd_t *t = calloc(1, sizeof *t);
  if (!t) {
    fprintf(stderr, "hugbench: out of memory\n");
    return BENCH_EXIT_OUTPUT;
  }
  int rc = test_with(t, argc, argv, suite);
  for (int i = 0; i < MAX_SCN; i++)
    free(t->jobs[i].veh);
  free(t);
  return rc;
}

int cmd_test(int argc, char **argv) {
  return test_main(argc, argv, 0);
}

int cmd_suite(int argc, char **argv) {
  return test_main(argc, argv, 1);
}
