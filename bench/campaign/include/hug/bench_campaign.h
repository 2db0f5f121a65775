/*
 * hug/bench_campaign.h - campaigns of scenario runs: parameter sweeps and
 * Monte Carlo dispersions over the keys of `hugbench test --set`
 * (fixtures/campaigns/README.md).
 *
 * bench_campaign_load() reads a campaign file (YAML, through the bench's YAML helper:
 * every error is "FILE:LINE:COL: field 'F': ..."), finds its scenarios,
 * checks every parameter against every scenario (the key exists,
 * bench_set_key(); no two keys name the same field; a dispersion's bounds lie
 * inside the key's range) and expands it into runs: scenario x grid point x
 * sample, each with a stable id, a seed and its `--set` values drawn with
 * the plant's deterministic RNG.  What is loaded (bench_set_load()), so that
 * a value the loaders refuse is an error before anything runs: every
 * distinct grid value alone in every scenario, and each scenario's first
 * and last run whole (its --seed and every --set, in the order `hugbench
 * test` applies them); every drawn value of every run is checked against
 * the key's range.  Time and memory are linear in runs + parameters
 * (fixtures/campaigns/README.md, "Checked before anything runs").
 *
 * Determinism: run i (0-based, in expansion order) has the seed
 * bench_campaign_run_seed(campaign seed, i) and draws parameter p from
 * plant_rng_seed(rng, that seed, p + 1): its values depend on the campaign
 * seed, its index and the file only, never on the order or the number of
 * jobs that run it.
 *
 * Loading only: everything allocates and blocks on file reads; a bench_campaign_t
 * belongs to one thread at a time.  Errors are negative CAMP_E* codes with a
 * one-line message in err (may be NULL); on error *out is empty (safe to
 * bench_campaign_free()).
 */
#ifndef HUG_BENCH_CAMPAIGN_H
#define HUG_BENCH_CAMPAIGN_H

#include <stddef.h>
#include <stdint.h>

#include "hug/bench_set.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
  CAMP_OK = 0,
  CAMP_EINVAL = -1,  /* a NULL argument */
  CAMP_EIO = -2,     /* the file (or a scenario) cannot be read */
  CAMP_EPARSE = -3,  /* not valid YAML */
  CAMP_ESCHEMA = -4, /* does not follow the format: unknown field or key, a bad distribution,
                        a bad id, seed or samples, a field set twice, too many scenario files */
  CAMP_ERANGE = -5,  /* a bound outside the key's range, a value the loaders refuse,
                        more than CAMP_MAX_RUNS runs */
  CAMP_EEMPTY = -6,  /* no scenario, or zero runs */
  CAMP_ENOMEM = -7
};
const char *bench_campaign_strerror(int code);

#define CAMP_MAX_PARAMS 32
#define CAMP_MAX_VALUES 64     /* values of one grid */
#define CAMP_MAX_SCENARIOS 256 /* scenario files, also of one folder */
#define CAMP_MAX_RUNS 100000
#define CAMP_MAX_SAMPLES CAMP_MAX_RUNS
#define CAMP_PATH_MAX 1024
#define CAMP_ID_MAX 64     /* an id, incl. NUL: [A-Za-z0-9_.-], not starting with '.' or '-' */
#define CAMP_CMD_MAX 65536 /* a reproduce command always fits (every byte quoted) */

typedef enum { CAMP_GRID = 0, CAMP_UNIFORM, CAMP_NORMAL, CAMP_TRUNCNORMAL } bench_campaign_kind_t;
/* "grid", "uniform", "normal", "truncnormal"; static. */
const char *bench_campaign_kind_name(bench_campaign_kind_t k);

typedef struct {
  char key[SCN_SET_KEY_MAX];
  bench_campaign_kind_t kind;
  int mult;          /* dispersions: the numbers are factors of the file's value ("*0.8") */
  unsigned n_values; /* grid */
  char (*values)[SCN_SET_VALUE_MAX]; /* grid: the values as written (the --set text) */
  /* dispersions, SI (or factors when mult): uniform lo, hi; normal mean, sd;
   * truncnormal mean, sd, lo, hi */
  double mean, sd, lo, hi;
  char text[4][48]; /* the bounds as written (mean, sd, lo, hi), for the record */
} bench_campaign_param_t;

typedef struct {
  char id[CAMP_ID_MAX + 16]; /* "<scenario id>-<index, zero padded>" */
  unsigned index;            /* in expansion order, from 0 */
  unsigned scenario;         /* into bench_campaign_t.scenarios */
  long long seed;
  unsigned n_sets;
  /* per parameter (bench_campaign_t.params order): the value as set ("KEY=VALUE" is
   * key=value) and in SI (NAN for a value that is not a number); both point
   * into storage the bench_campaign_t owns (a grid's value is its bench_campaign_param_t's) */
  const char **value;
  double *si;
} bench_campaign_run_t;

typedef struct {
  char path[CAMP_PATH_MAX]; /* as the runs name it: relative to the working directory */
  char id[CAMP_ID_MAX];
} bench_campaign_scenario_t;

typedef struct {
  char file[CAMP_PATH_MAX];
  char id[CAMP_ID_MAX];
  uint64_t seed;    /* 0 .. 18446744073709551615, decimal digits in the file */
  unsigned samples; /* 1 .. CAMP_MAX_SAMPLES, decimal digits in the file */
  unsigned n_scenarios, n_params, n_runs;
  bench_campaign_scenario_t *scenarios;
  bench_campaign_param_t params[CAMP_MAX_PARAMS];
  bench_campaign_run_t *runs;
  struct camp_store *store;     /* the runs' values (private; bench_campaign_free()) */
  char baseline[CAMP_PATH_MAX]; /* "" or the stored runs every run is compared with
                                   (hugbench test --baseline; set by the caller,
                                   kept in DIR/campaign.plan) */
} bench_campaign_t;

/* Loads, checks and expands the campaign file at path into *out (bench_campaign_free()
 * frees it).  The errors above; the message "FILE:LINE:COL: field 'F': ...". */
int bench_campaign_load(const char *path, bench_campaign_t *out, char *err, size_t errlen);
void bench_campaign_free(bench_campaign_t *c);

/* The reproduce command of run i of c into buf (n bytes): `hugbench test
 * FILE --seed N --set KEY=VALUE ...`, each word quoted for a POSIX shell
 * (bench_campaign_shell_word()).  Made on demand (the runs do not keep it).  CAMP_OK;
 * CAMP_EINVAL for a NULL argument or no run i; CAMP_ERANGE when it does not
 * fit in n (buf is then ""; CAMP_CMD_MAX always fits).  No allocation. */
int bench_campaign_run_command(const bench_campaign_t *c, unsigned i, char *buf, size_t n);

/* The seed of run index i of a campaign with seed `seed`: splitmix64's
 * output for the state seed + (i + 1) * 0x9E3779B97F4A7C15, shifted right
 * by 33 bits (a positive 31-bit integer, as any scenario file takes). */
long long bench_campaign_run_seed(uint64_t seed, unsigned i);

/* Appends word to buf (n bytes) as one POSIX shell word, after a space when
 * buf is not empty: as it is when it is safe, else in single quotes (the
 * quoting of `hugbench test`'s reproduce line).  0, or -1 when the quoted
 * word does not fit (buf is then unchanged: never half a word). */
int bench_campaign_shell_word(char *buf, size_t n, const char *word);

/* ======================================================================
 * Running and collecting (src/runner.c, src/results.c).  A campaign's
 * output folder DIR holds runs/<id>/ per run: the `hugbench test --out`
 * folder of that run (its run directory runs/<id>/<scenario id>/, test.log
 * with what the test printed) and `status`, written when the test ended:
 * "exit N" or "signal N", then "wall SECONDS".
 * ====================================================================== */

/* What a run left in DIR. */
typedef enum {
  CAMP_RUN_MISSING = 0, /* no status: never ran, or its runner was killed */
  CAMP_RUN_BROKEN,      /* ended by a signal, no complete record, or verdict error */
  CAMP_RUN_DONE         /* a complete record with verdict pass or fail */
} bench_campaign_run_state_t;
bench_campaign_run_state_t bench_campaign_run_state(const bench_campaign_t *c, const char *dir,
                                                    unsigned run);

/* Called by bench_campaign_run_local() as each run ends: the run, how many ended of
 * n, its wait status, its wall time and the estimated time left (s). */
typedef void (*camp_progress_fn)(void *ctx, const bench_campaign_run_t *r, unsigned done,
                                 unsigned n, int status, double wall, double eta);

/* Runs the runs todo[0 .. n-1] of c into dir, `jobs` at a time, each as a
 * child process `RUNNER test FILE --seed N --set ... --out DIR/runs/ID
 * --quiet --no-dds` (runner: a hugbench, or a program that takes its
 * arguments), its output in DIR/runs/ID/test.log; writes each one's status
 * file when it ends (a temporary file renamed) and calls progress (may be
 * NULL) with ctx.  DIR/runs/ID is made with the marker CAMP_RUN_MARKER in
 * it (hug/bench_camp_plan.h); what an earlier attempt left there is removed
 * only when it holds that marker (anything else in its place is an error,
 * left alone).  A child that dies by a signal is recorded as such; the
 * others go on.  On SIGINT or SIGTERM the running children get SIGTERM and
 * no more start.  Returns the number of runs that ended, a negative CAMP_E*
 * (the message in err: a path too long, a folder in the way), or -(128 + N)
 * when interrupted by signal N (after the running children ended).  Blocks
 * until they are done.  The runs are jobs of the job pool
 * (hug/bench_pool.h), whose SIGINT and SIGTERM handlers it installs
 * meanwhile (restored after); N is the first signal caught. */
int bench_campaign_run_local(const bench_campaign_t *c, const char *dir, const unsigned *todo,
                             unsigned n, int jobs, const char *runner, camp_progress_fn progress,
                             void *ctx, char *err, size_t errlen);

/* Merges what dir holds for every run of c into dir/campaign.json and
 * dir/junit.xml (fixtures/campaigns/README.md has their fields), and writes
 * dir/report.html from campaign.json (rpt_write_campaign_html): sorted by
 * run id, no wall-clock field, so the same runs give the same bytes whoever
 * ran them.  *n_done, *n_pass (may be NULL): runs with a complete record,
 * runs that passed.  CAMP_OK, or CAMP_EIO (err says which file). */
int bench_campaign_collect(const bench_campaign_t *c, const char *dir, unsigned *n_done,
                           unsigned *n_pass, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
