/* Comparing two runs: the metrics of each run's record, their deltas
 * against tolerances, per-signal differences of telemetry.csv aligned on
 * simulated time, and a verdict (equal / within tolerance / differs).
 * Format of the files and the meaning of every metric: reports/README.md
 * ("Comparing runs").
 *
 * Run A is the reference (a baseline), run B the one compared with it:
 * deltas are B - A and relative tolerances are relative to A.
 *
 * Not real-time: every function here may allocate and block on files.
 * Values in rpt_cmp_t are in the units of the edges (deg, Wh, cc: the unit
 * each row names); the computation inside is in SI units.
 */
#ifndef HUG_RPT_COMPARE_H
#define HUG_RPT_COMPARE_H

#include <stddef.h>
#include <stdio.h>

#include "hug/rpt.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The scalar metrics of one run (SI inside: m, rad, m/s, J, s). */
enum {
  RPT_M_MAX_DEPTH = 0,    /* maximum of depth_m */
  RPT_M_DIVE_PATH_ANGLE,  /* mean path angle over the steady dive */
  RPT_M_DIVE_HSPEED,      /* mean horizontal speed over the steady dive */
  RPT_M_CLIMB_PATH_ANGLE, /* mean path angle over the steady climb */
  RPT_M_CLIMB_HSPEED,     /* mean horizontal speed over the steady climb */
  RPT_M_ENERGY,           /* battery energy used: first battery_wh minus last */
  RPT_M_TIME_TO_SURFACE,  /* t of the first "surfaced" event (none if it never surfaced) */
  RPT_M_MIN_ALTITUDE,     /* minimum of altitude_m */
  RPT_M_CTRL_FAULTS,      /* bitwise OR of ctrl_faults over the run */
  RPT_N_METRICS
};

typedef struct {
  int has[RPT_N_METRICS]; /* 0: the run gives no value (no steady dive, never surfaced, ...) */
  double v[RPT_N_METRICS];
  int from_file; /* 1: read from the directory's metrics.json (a stored baseline) */
} rpt_metrics_t;

/* The metric's name ("max_depth", ...), unit at the edge ("m", "deg", "Wh"),
 * and the factor from SI to that unit.  Static strings; NULL for a bad index. */
const char *rpt_metric_name(int metric);
const char *rpt_metric_unit(int metric);
double rpt_metric_scale(int metric);

/* Strict loading for a comparison: rpt_load_run() plus the rules that a
 * comparison needs: run.json, verdicts.json, telemetry.csv and events.csv
 * must exist and parse, and no telemetry row may be malformed or cut short.
 * Returns 0; RPT_ENOENT (no such directory, or a file missing) or
 * RPT_EFORMAT (a file malformed), with a message naming the file and the
 * position (line, column) in err; RPT_ENOMEM; RPT_EINVAL.  On error *run is
 * empty (safe for rpt_free_run).  Fills *m from the directory's metrics.json
 * when it has one (a stored baseline, whose telemetry is decimated), else
 * computes them (rpt_run_metrics).  Allocates; blocks on files. */
int rpt_cmp_load(const char *dir, rpt_run_t *run, rpt_metrics_t *m, char *err, size_t errlen);

/* Computes the metrics of a loaded run from its telemetry and events
 * (reports/README.md says how; the steady parts are those of the bench's
 * summary).  Never fails: a metric the record cannot give has has[i] = 0. */
void rpt_run_metrics(const rpt_run_t *run, rpt_metrics_t *m);

/* One tolerance: |delta| <= abs (abs, in the row's unit), or
 * |delta| <= rel * |A| (rel, a fraction).  name: a metric ("max_depth"), or
 * a signal's row ("depth.max_diff", "depth.rms_diff"). */
#define RPT_TOL_NAME_MAX 64
typedef struct {
  char name[RPT_TOL_NAME_MAX];
  int is_rel;
  double value;
} rpt_tol_t;

#define RPT_CMP_MAX_TOLS 64
#define RPT_CMP_MAX_SIGNALS 16
#define RPT_CMP_SIGNAL_MAX 64

typedef struct {
  /* signals of telemetry.csv to compare: a column name, or NAME for the
   * first column named NAME_<unit> (depth -> depth_m); n_signals == 0:
   * depth, pitch, speed, ballast */
  char signals[RPT_CMP_MAX_SIGNALS][RPT_CMP_SIGNAL_MAX];
  size_t n_signals;
  /* tolerances over the defaults (the last one given for a name wins) */
  rpt_tol_t tols[RPT_CMP_MAX_TOLS];
  size_t n_tols;
} rpt_cmp_opts_t;

/* Sets *o to no signal chosen (the defaults) and no tolerance. */
void rpt_cmp_opts_default(rpt_cmp_opts_t *o);

/* Parses "NAME=ABS" or "NAME=REL%" into *t (NAME: a metric, SIGNAL.max_diff
 * or SIGNAL.rms_diff; ABS >= 0 in the row's unit).  0, or RPT_EFORMAT with
 * the reason in err. */
int rpt_tol_parse(const char *spec, rpt_tol_t *t, char *err, size_t errlen);

/* Adds the tolerances of a file (one NAME=ABS or NAME=REL% a line, '#'
 * comments, blank lines) to o.  0; RPT_ENOENT (cannot open: err names the
 * path); RPT_EFORMAT (err says "PATH:LINE: why"; o unchanged). */
int rpt_tol_load(const char *path, rpt_cmp_opts_t *o, char *err, size_t errlen);

typedef enum {
  RPT_CMP_EQUAL = 0, /* every delta exactly 0, every check's verdict the same */
  RPT_CMP_WITHIN,    /* some deltas, each within its tolerance */
  RPT_CMP_DIFFERS    /* a delta beyond its tolerance, a value in one run only, a verdict changed */
} rpt_cmp_state_t;
/* "equal", "within tolerance", "differs"; static string. */
const char *rpt_cmp_state_name(rpt_cmp_state_t s);

typedef struct {
  char name[RPT_TOL_NAME_MAX + 16];
  const char *unit;
  int has_a, has_b;
  double a, b, delta; /* in unit; delta = b - a when both */
  int has_tol;        /* 0: reported, not judged (a signal without a tolerance) */
  rpt_tol_t tol;
  double allowed; /* the tolerance in unit (rel * |a| for a relative one) */
  int judged;     /* 1: counts in the verdict */
  rpt_cmp_state_t state;
} rpt_cmp_row_t;

typedef struct {
  char *id;
  int has_a, has_b;
  rpt_verdict_t a, b;
  rpt_cmp_state_t state; /* equal, or differs */
} rpt_cmp_check_t;

typedef struct {
  char name[RPT_CMP_SIGNAL_MAX];
  int col_a, col_b; /* the column in each run */
  size_t points;    /* samples compared (the sparser run's, in the common time span) */
  double t0, t1;    /* the common time span, s */
} rpt_cmp_signal_t;

typedef struct {
  rpt_cmp_row_t *rows; /* the metrics, then per signal max_diff and rms_diff */
  size_t n_rows;
  rpt_cmp_check_t *checks; /* the union of both runs' check ids, A's order first */
  size_t n_checks;
  rpt_cmp_signal_t signals[RPT_CMP_MAX_SIGNALS];
  size_t n_signals;
  rpt_cmp_state_t verdict;
  size_t n_out;    /* rows and checks that differ */
  char *out_names; /* their names, comma-separated ("" when none) */
} rpt_cmp_t;

/* Compares run b with run a (both loaded, e.g. by rpt_cmp_load) into *out.
 * Returns 0; RPT_EFORMAT when a chosen signal is not a column of a run's
 * telemetry (err: "DIR/telemetry.csv: no column for signal 'x'"); RPT_ENOMEM;
 * RPT_EINVAL.  On error *out is empty.  Allocates: free with rpt_cmp_free(). */
int rpt_compare(const rpt_run_t *a, const rpt_metrics_t *ma, const rpt_run_t *b,
                const rpt_metrics_t *mb, const rpt_cmp_opts_t *o, rpt_cmp_t *out, char *err,
                size_t errlen);

/* Frees what *c owns and zeroes it.  NULL-safe; idempotent. */
void rpt_cmp_free(rpt_cmp_t *c);

/* Writes the comparison as JSON (reports/README.md) to f.  0, RPT_EIO,
 * RPT_ENOMEM, RPT_EINVAL. */
int rpt_write_compare_json(FILE *f, const rpt_cmp_t *c, const rpt_run_t *a, const rpt_run_t *b);

/* Writes one self-contained HTML page (inline SVG, no scripts, well-formed
 * XML): the verdict, the metric and check table, and per signal a plot of A
 * and B overlaid (two colours, labelled).  0, RPT_EIO, RPT_EINVAL. */
int rpt_write_compare_html(FILE *f, const rpt_cmp_t *c, const rpt_run_t *a, const rpt_run_t *b);

/* Stores run (loaded, with its metrics m) as a baseline in dir (created if
 * missing): run.json, verdicts.json and events.csv copied, metrics.json, and
 * telemetry.csv with t_s and the chosen signals' columns (o; NULL: the
 * defaults) every `period` seconds of simulated time (<= 0: every row).
 * A tolerances.txt already in dir is kept.  0; RPT_EIO (err names the file);
 * RPT_EFORMAT (a signal is not a column); RPT_ENOMEM; RPT_EINVAL. */
int rpt_store_baseline(const rpt_run_t *run, const rpt_metrics_t *m, const rpt_cmp_opts_t *o,
                       double period, const char *dir, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
