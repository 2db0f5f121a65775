/*
 * hug/bench_camp_plan.h - a campaign's folder DIR besides its runs
 * (fixtures/campaigns/README.md, "Running"): the plan DIR/campaign.plan
 * (the campaign file, the working directory, the runs' program, the
 * baseline, the hugbench that planned it and the hash of every input), the
 * runs to do DIR/todo, the Slurm batch script DIR/campaign.sbatch and the
 * slices of a shard.
 *
 * Contract: every file written here goes through a temporary file in its
 * folder and a rename (never an open for writing of the name itself, so a
 * link in its place is replaced, not followed); every file read goes
 * through bench_input_open() (a regular file, size capped); every path
 * composed is checked for truncation (a path too long is an error, never
 * used).  Loading and writing only: these allocate and block on file I/O;
 * nothing keeps state.  Errors are negative CAMP_PLAN_E* codes with a
 * one-line message in err (may be NULL) that names the file.
 */
#ifndef HUG_BENCH_CAMP_PLAN_H
#define HUG_BENCH_CAMP_PLAN_H

#include <stddef.h>

#include "hug/bench_campaign.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
  CAMP_PLAN_OK = 0,
  CAMP_PLAN_EIO = -1,      /* DIR or a file in it cannot be written, or a path is too long */
  CAMP_PLAN_EINPUT = -2,   /* no plan (not a campaign's folder), a malformed one or todo,
                              or the campaign does not load */
  CAMP_PLAN_ECHANGED = -3, /* an input changed since DIR was planned (err says which) */
  CAMP_PLAN_EUSAGE = -4,   /* a Slurm option's value is not one Slurm takes */
  CAMP_PLAN_EPATH = -5     /* a path that cannot go into a batch script (a control
                              character or a backslash in it) */
};

/* The largest plan and todo file read (bytes). */
#define CAMP_PLAN_FILE_MAX (16LL << 20)
/* The largest input file hashed (a baseline's telemetry.csv included). */
#define CAMP_PLAN_INPUT_MAX (4LL << 30)
/* The marker the runner writes into each DIR/runs/ID it creates: only a
 * folder holding it is ever removed (to run that run again). */
#define CAMP_RUN_MARKER ".hugbench-run"

/* "hugbench VERSION (GIT REVISION)": the program the plan records. Static. */
const char *bench_campaign_version(void);

/* snprintf into buf that fails instead of cutting: 0, or -1 with errno
 * ENAMETOOLONG (buf then holds "", never a cut path). */
int bench_campaign_path(char *buf, size_t n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Writes the len bytes at data as dir/name: a temporary file beside it
 * (O_EXCL, mode 0644), then a rename over the name.  0, or -1 with errno
 * (the temporary file removed). */
int bench_campaign_write_file(const char *dir, const char *name, const void *data, size_t len);

/* Writes dir/campaign.plan for campaign c (c->file as given, relative to
 * the working directory, which is recorded; c->baseline), its runs run by
 * runner: with the hash of every input (the campaign file, each scenario
 * file, the vehicle, water profile and supply description each scenario
 * uses, water profiles a grid sets, every file of the baseline's stored
 * runs) and bench_campaign_version().  CAMP_PLAN_OK, _EIO or _EINPUT (an input that
 * cannot be read). */
int bench_campaign_plan_write(const char *dir, const bench_campaign_t *c, const char *runner,
                              char *err, size_t errlen);

/* Reads dir/campaign.plan (dir absolute), goes to its working directory,
 * checks that this is the hugbench that planned it and that no input
 * changed (every one that did is named in err), and loads the campaign
 * into *c (with its baseline).  runner (rlen bytes) gets the plan's
 * runner ("" when it has none).  CAMP_PLAN_OK, _EINPUT or _ECHANGED (*c
 * then empty, safe to bench_campaign_free()). */
int bench_campaign_plan_open(const char *dir, bench_campaign_t *c, char *runner, size_t rlen,
                             char *err, size_t errlen);

/* dir/todo: the n run indices todo[], one a line. */
int bench_campaign_todo_write(const char *dir, const unsigned *todo, unsigned n, char *err,
                              size_t errlen);
/* Reads dir/todo into *todo (malloc'd, c->n_runs entries at most; the
 * caller frees it), *n the count.  CAMP_PLAN_OK, or _EINPUT (missing, not
 * a list of run indices of c). */
int bench_campaign_todo_read(const char *dir, const bench_campaign_t *c, unsigned **todo,
                             unsigned *n, char *err, size_t errlen);

/* "K/N" (decimal digits only) with 1 <= K <= N <= CAMP_MAX_RUNS into *k,
 * *n: 0, or -1. */
int bench_campaign_shard_parse(const char *s, unsigned *k, unsigned *n);
/* The runs [*lo, *hi) of shard k of n over count runs: the k-th of n
 * contiguous slices (from 1). */
void bench_campaign_shard_range(unsigned k, unsigned n, unsigned count, unsigned *lo, unsigned *hi);

/* The values a campaign passes to sbatch (NULL: not given). */
typedef struct {
  const char *partition; /* a partition name, or a comma-separated list: [A-Za-z0-9_.-] */
  const char *time;      /* MINUTES, M:S, H:M:S, D-H, D-H:M, D-H:M:S, UNLIMITED, INFINITE */
  const char *cpus;      /* --cpus-per-task: 1 .. 4096 */
} bench_campaign_slurm_opts_t;

/* Checks the values of o: CAMP_PLAN_OK, or CAMP_PLAN_EUSAGE with
 * "--partition 'P': ..." in err. */
int bench_campaign_slurm_check(const bench_campaign_slurm_opts_t *o, char *err, size_t errlen);

/* Writes dir/campaign.sbatch: a job array of k tasks, each running
 * `SELF campaign shard DIR K/k --quiet` for the n runs of dir/todo, from
 * the working directory cwd, its output in dir/slurm/JOB_TASK.out.  Every
 * value in an #SBATCH line is quoted as sbatch reads it (double quotes, "
 * and \ escaped), a % in the output path doubled; the campaign id in the
 * job name keeps only [A-Za-z0-9_.-] (others become _), in the comment it
 * is escaped; the command line is shell-quoted.  CAMP_PLAN_OK, _EUSAGE
 * (o), _EPATH (dir or cwd holds a control character, a newline included,
 * or a backslash, which no #SBATCH line can carry: nothing written) or
 * _EIO. */
/* 1 when path can go into an #SBATCH line (no control character, no
 * backslash), else 0; CAMP_SBATCH_PATH_MSG says why not. */
int bench_campaign_sbatch_path_ok(const char *path);
#define CAMP_SBATCH_PATH_MSG                                                                       \
  "a path with a control character (a newline, a tab) or a backslash cannot go into an "           \
  "#SBATCH line; nothing was submitted: run the campaign from and into folders without them"

int bench_campaign_sbatch_write(const char *dir, const char *cwd, const bench_campaign_t *c,
                                const char *self, unsigned n, unsigned k,
                                const bench_campaign_slurm_opts_t *o, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
