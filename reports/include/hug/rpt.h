/* hug_reports: run directory -> JUnit XML and one self-contained HTML file.
 *
 * A run directory is what one bench run wrote (format: reports/README.md):
 * telemetry.csv, events.csv, run.json and verdicts.json.  Any of them may be
 * missing or cut short (a run killed mid-write); the loader keeps what it can
 * read and records what it could not in the run's notes.
 *
 * Not real-time: every function here may allocate and block on files.
 * Not thread-safe across calls on the same rpt_run_t; distinct runs are
 * independent.  Strings are UTF-8 as read from the files (never escaped);
 * the writers escape everything they print.
 */
#ifndef HUG_RPT_H
#define HUG_RPT_H

#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Error codes (negative).  rpt_strerror() names them. */
enum {
  RPT_OK = 0,
  RPT_ENOENT = -1,  /* the run directory does not exist or is not readable */
  RPT_EFORMAT = -2, /* a file exists but cannot be used at all */
  RPT_ENOMEM = -3,  /* out of memory */
  RPT_EIO = -4,     /* writing the output failed */
  RPT_EINVAL = -5   /* a NULL argument */
};
/* Returns a static string; never NULL. */
const char *rpt_strerror(int code);

typedef enum {
  RPT_PASS = 0,
  RPT_FAIL,
  RPT_ERROR,
  RPT_NOT_EVALUATED /* only for checks */
} rpt_verdict_t;
/* "pass", "fail", "error", "not_evaluated"; static string. */
const char *rpt_verdict_name(rpt_verdict_t v);

typedef struct {
  char *id, *description, *kind, *signal, *expected, *actual; /* never NULL ("" if absent) */
  rpt_verdict_t verdict;
  int has_t;
  double t_s;
  int has_first; /* verdicts.json first_violation: the first sample out of the band */
  double first_t_s, first_value;
  int has_band;
  double band[2]; /* lo, hi */
  int has_window;
  double window[2];    /* t0, t1 */
  char **requirements; /* verdicts.json "requirements": the ids this check verifies */
  size_t n_requirements;
} rpt_check_t;

typedef struct {
  char *name; /* never NULL */
  double start_s;
  double end_s; /* NAN: still active at the end of the run */
} rpt_fault_t;

typedef struct {
  double t_s;
  char *event; /* never NULL */
  long a, b;   /* integer arguments (0 if absent or not a number) */
  char *label; /* a column "name" or "label" if events.csv has one, else NULL */
  char *text;  /* the column "text": the event decoded by the bench ("controller mode
                  glide; state descend"); NULL in a record without it */
} rpt_event_t;

typedef struct {
  /* where it came from */
  char *dir;
  int has_run_json, has_verdicts, has_telemetry, has_events;
  int aborted; /* no run.json, no verdicts.json, or run.json says complete: false */

  /* run.json (strings "" when absent) */
  char *hugbench_version, *git_revision, *scenario_id, *scenario_title;
  char **requirements;
  size_t n_requirements;
  char *seed; /* as written (number or string), "" if absent */
  char *clock, *interface, *vehicle_name, *vehicle_path, *vehicle_hash, *kernel, *start_utc;
  int complete;
  char *record_error; /* run.json's record_error: why the record is incomplete ("" if none) */
  char *end_reason;   /* why the run ended early, or went to its end but is an error of its
                         own (verdicts.json's reason, else run.json's end_message; "" if
                         neither) */
  int not_real_time;  /* run.json's end_reason is "not_real_time": the run went to its end,
                         its loop fell behind (end_reason says how); the reports say "run
                         error", not "run ended early" */
  int has_loop;
  double loop_p50_us, loop_p99_us, loop_max_us;
  long long loop_overruns;
  char *command, *trace_clock, *end_utc; /* run.json ("" when absent) */
  char **sets;                           /* run.json "sets": the --set options the run was given */
  size_t n_sets;
  double speed_factor; /* run.json: simulated over wall time (0: not known) */
  char *scenario_yaml; /* the run directory's scenario.yaml (at most RPT_MAX_YAML bytes);
                          NULL when there is none */
  int has_trace;       /* the run directory has trace.log */
  double wall_s;       /* run.json loop_wall_s: the wall time of its loop (0: not known);
                          the JUnit times */
  rpt_fault_t *faults; /* from run.json, else paired fault_on/fault_off events */
  size_t n_faults;

  /* verdicts.json */
  int expected_to_fail;
  rpt_verdict_t verdict; /* the scenario's own verdict; RPT_ERROR if absent */
  rpt_check_t *checks;
  size_t n_checks;

  /* telemetry.csv: n_rows x n_cols values, row-major; NAN where a field was empty */
  char **cols;
  size_t n_cols, n_rows;
  double *data;
  size_t rows_dropped; /* malformed or truncated rows that were skipped */

  /* events.csv */
  rpt_event_t *events;
  size_t n_events;

  /* what the loader could not read, one line each (for the report) */
  char **notes;
  size_t n_notes;

  /* a scenario that never ran (rpt_not_run()): why, e.g. "the suite was
   * interrupted by SIGINT before it started"; NULL for a run that was loaded */
  char *not_run;

  /* compare.json (hugbench test --baseline DIR): the run compared with its
   * baseline (hug/rpt_compare.h).  A run that differs from it fails
   * (rpt_run_outcome); JUnit adds a testcase "baseline". */
  int has_baseline;
  int baseline_differs;
  char *baseline_dir;     /* the baseline's directory ("" if none) */
  char *baseline_verdict; /* "equal", "within", "differs" ("" if none) */
  char *baseline_out;     /* what is out of tolerance, "NAME: A -> B UNIT (delta D, tolerance
                             T)" joined by "; " ("" if nothing) */
} rpt_run_t;

/* How the reports introduce r->end_reason: "run error" (not real time: the
 * run went to its end) or "run ended early".  A static string. */
const char *rpt_end_label(const rpt_run_t *r);

/* Loads the run directory `dir` into *out (which need not be initialised).
 * Returns 0 on success, including an aborted run (a missing run.json or
 * verdicts.json, a truncated telemetry line: see out->aborted and out->notes).
 * Returns RPT_ENOENT if dir cannot be opened, RPT_ENOMEM on allocation
 * failure, RPT_EINVAL for NULL arguments; on error *out is left empty (safe to
 * pass to rpt_free_run) and a message goes to err (if err != NULL, errlen > 0).
 * Allocates; *out owns everything until rpt_free_run().  Blocks on file I/O. */
int rpt_load_run(const char *dir, rpt_run_t *out, char *err, size_t errlen);

/* A scenario that never ran (a suite interrupted before it started it), for
 * the reports: *out gets the id, title, directory and reason, no record.  It
 * is reported as not run (JUnit: one testcase "run" with <skipped message=
 * "not run: REASON">; HTML: "NOT RUN"); its outcome (rpt_run_outcome) is
 * RPT_ERROR, never a pass.  Returns 0, RPT_EINVAL for NULL out or reason,
 * RPT_ENOMEM (then *out is empty).  Allocates; free with rpt_free_run(). */
int rpt_not_run(const char *dir, const char *id, const char *title, const char *reason,
                rpt_run_t *out);

/* Frees everything *run owns and zeroes it.  NULL-safe; idempotent. */
void rpt_free_run(rpt_run_t *run);

/* Index of the telemetry column `name`, or -1 if the run has no such column. */
int rpt_column(const rpt_run_t *run, const char *name);

/* The run's outcome as CI sees it: RPT_ERROR for an aborted run or an
 * "error" verdict; for a run expected to fail, "fail" counts as RPT_PASS and
 * "pass" as RPT_FAIL; otherwise the scenario's verdict.  A run that passes
 * but differs from its baseline beyond tolerance (compare.json) is RPT_FAIL. */
rpt_verdict_t rpt_run_outcome(const rpt_run_t *run);

/* The scenario id to show: scenario_id from run.json, else verdicts.json's
 * "scenario", else the directory's last component.  Never NULL; points into run. */
const char *rpt_run_name(const rpt_run_t *run);

/* Writes JUnit XML (the Jenkins/GitLab flavour: tests/reports/junit.xsd) for
 * the n runs to f: one <testsuite> per run, one <testcase> per check, each
 * with <properties> of the requirement ids it verifies (the check's, else
 * the scenario's), `expected_failure` on a failure the scenario expects and
 * `no_checks` on the `run` testcase of a run without checks; times in wall
 * seconds (run.json loop_wall_s), the simulated time a suite property.
 * Returns 0, RPT_EIO if a write failed, RPT_EINVAL for f == NULL or
 * runs == NULL with n > 0.  Allocates nothing beyond stdio; blocks on f. */
int rpt_write_junit(FILE *f, const rpt_run_t *runs, size_t n);

/* Writes one self-contained HTML file (inline CSS and SVG, no scripts, no
 * external references; well-formed XML as well) for the n runs to f.
 * Returns as rpt_write_junit(). Allocates temporary buffers; blocks on f.
 * The links to each run's record files are its directory as loaded. */
int rpt_write_html(FILE *f, const rpt_run_t *runs, size_t n);

/* As rpt_write_html(), for a file that will be at html_path (NULL: as
 * rpt_write_html): the links to each run's telemetry.csv, trace.log and
 * events.csv are relative to html_path's folder, so the report and its run
 * directories can be moved together. */
int rpt_write_html_at(FILE *f, const rpt_run_t *runs, size_t n, const char *html_path);

/* Maximum points drawn per plotted line (longer telemetry is decimated by
 * keeping each bucket's minimum and maximum, so spikes survive). */
#define RPT_MAX_PLOT_POINTS 2000

/* The largest scenario.yaml the loader keeps for the report (a larger one is
 * noted and left out). */
#define RPT_MAX_YAML (256 * 1024)

/* Longest text printed from any one file string, in bytes; longer text is cut
 * at a UTF-8 boundary and marked "... [truncated, N bytes]". */
#define RPT_MAX_TEXT 4096

#ifdef __cplusplus
}
#endif

#endif
