/* Inside hugbench test / suite (cmd_test.c: the command line and the
 * choice of scenarios; test_jobs.c: loading them, running them as jobs of
 * the pool, the verdict lines and the reports). */
#ifndef HUG_BENCH_CLI_TEST_CMD_H
#define HUG_BENCH_CLI_TEST_CMD_H

#include <limits.h>

#include "cli.h"
#include "hug/bench_campaign.h"
#include "hug/bench_pool.h"
#include "hug/bench_psu_desc.h"
#include "hug/bench_scenario.h"
#include "hug/bench_session.h"
#include "hug/bench_set.h"
#include "hug/rpt.h"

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
  bench_session_opts_t dds;            /* the DDS and Modbus options of the command line */
  int rt_overruns_set, rt_latency_set; /* --max-overruns / --max-latency given: they
                                          override the scenarios' realtime limits */
  const char *baseline;                /* --baseline DIR: each run compared with DIR/<id>/ */
  test_args_t a;
  bench_session_opts_t o; /* a scenario's run options (checked before anything starts; a job's) */
  job_t jobs[MAX_SCN];
  bench_pool_job_t pool[MAX_SCN]; /* the jobs' records in the pool */
  char **ifs;                     /* while the jobs run: the interfaces, progress */
  int nif, tty, quiet;
  double next_show;
} test_cmd_t;

/* Loads and checks every scenario of paths[0..n) (then nothing has
 * started when one is bad), runs them `jobs` at a time on the interfaces
 * ifs[0..nif) (none: the in-process bus) with their run directories under
 * out, and writes the JUnit and HTML reports; the exit status of them all. */
int cli_test_run_scenarios(test_cmd_t *t, char **paths, int n, const char *out, char **ifs, int nif,
                           int jobs, const char *junit, const char *html, int quiet);

#endif
