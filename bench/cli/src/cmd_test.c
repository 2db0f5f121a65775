/* hugbench test / hugbench suite: the scenario runner; its command line and
 * the choice of scenarios (test_jobs.c runs them). */
#include <dirent.h>
#include <fnmatch.h>
#include <errno.h>
#include <limits.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_cmd.h"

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
    if (bench_scenario_load(paths[i], &j->s, err, sizeof err) != SCN_OK) {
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

/* --seed, --set, --repeat of test/suite: -1 to go on, else the exit
 * status. */
static int set_option(test_cmd_t *t, int c, const char *cmd) {
  switch (c) {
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
    return -1;
  }
  case 0x1301: {
    char why[128];
    if (t->set.n == MAX_SETS) {
      fprintf(stderr, "hugbench %s: at most %d --set\n", cmd, MAX_SETS);
      return BENCH_EXIT_USAGE;
    }
    if (bench_set_split(optarg, t->set.key[t->set.n], sizeof t->set.key[0], t->set.value[t->set.n],
                        sizeof t->set.value[0], why, sizeof why) != 0) {
      char q[3 * SCN_SET_VALUE_MAX];
      fprintf(stderr, "hugbench %s: --set %s: %s (--set KEY=VALUE)\n", cmd,
              bench_session_escape(q, sizeof q, optarg), why);
      return BENCH_EXIT_INPUT;
    }
    t->set.arg[t->set.n++] = optarg;
    return -1;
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
    return -1;
  }
  }
  return -1;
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
  case 0x1300:
  case 0x1301:
  case 0x1302:
    return set_option(t, c, cmd);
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
  bench_session_opts_default(&t->dds);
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
    rc = cli_test_run_scenarios(t, paths, n, a->out, a->ifs, a->nif, a->jobs, a->junit, a->html,
                                a->quiet);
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
