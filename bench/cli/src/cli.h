/* Shared pieces of the hugbench subcommands (private to bench/cli):
 * cli_common.c holds the option parsing and the vehicle loading they share;
 * run_options.h the options of a run and what the program makes of its
 * outcome. */
#ifndef HUG_BENCH_CLI_H
#define HUG_BENCH_CLI_H

#include <stdio.h>

#include "bench_exit.h"
#include "hug/bench_session.h"
#include "hug/bench_vehicle.h"
#include "hug/rpt.h"
#include "hug/rpt_files.h"
#include "hug/plant.h"
#include "run_options.h"

#define CLI_EXIT_CODES_HELP                                                                        \
  "Exit status: 0 success; 1 the computation failed; 2 bad command line;\n"                        \
  "             3 a vehicle file or script is missing or malformed;\n"                             \
  "             4 an output file cannot be written.\n"

#define CLI_DEFAULT_VEHICLE SES_DEFAULT_VEHICLE

typedef struct {
  plant_params_t params;
  plant_env_t env;
  plant_model_t model;
  bench_vehicle_info_t info;
} cli_vehicle_t;

/* Loads the vehicle file and builds the model in water of the given
 * density (<= 0: the vehicle's trim density).  Prints the error and returns
 * an exit code on failure. */
int cli_load_vehicle(const char *path, double density, double seabed, cli_vehicle_t *v);

/* Parses a finite double; returns 0 or -1 (and prints which option). */
int cli_parse_double(const char *opt, const char *s, double *out);
/* 0 when x is in [lo, hi] ((lo, hi] when lo_open), else -1 with
 * "CMD: OPT X UNIT is not in [lo, hi] UNIT" on stderr. */
int cli_check_range(const char *cmd, const char *opt, double x, double lo, double hi, int lo_open,
                    const char *unit);

/* The longest simulated time a run or a simulation may ask for (the
 * scenarios' limit, 7 days), and the shortest step: so the step count of
 * any accepted run is at most CLI_MAX_DURATION / CLI_MIN_STEP (6e11), far
 * inside a long. */
#define CLI_MAX_DURATION SCN_MAX_DURATION
#define CLI_MIN_STEP 1e-6

/* Checks a duration and a step against those limits; prints
 * "hugbench CMD: --duration ..." or "--step ..." and returns
 * BENCH_EXIT_USAGE, or returns 0. */
int cli_check_duration(const char *cmd, const char *step_opt, double duration, double step);

/* An output file of a subcommand (--out, --html, --junit, ...): written
 * through a temporary file renamed over it at the end (hug/rpt_files.h:
 * never through a link, never half a file); a device or a FIFO the user
 * named (/dev/null, /dev/stdout) is written as it is (a FIFO nobody reads
 * is an error at once); "-" is standard output when dash_ok.
 * cli_out_open() returns the stream or NULL (the error printed as "WHO:
 * ..."); cli_out_close() finishes it (ok = 0: the caller failed, the old
 * file stays) and returns 0 or BENCH_EXIT_OUTPUT, printed; cli_out_abort()
 * drops it silently. */
typedef struct {
  rpt_out_t o;
  int is_stdout;
  FILE *direct; /* a device or FIFO, written as it is */
} cli_out_t;
FILE *cli_out_open(const char *who, cli_out_t *out, const char *path, int dash_ok);
int cli_out_close(const char *who, cli_out_t *out, int ok);
void cli_out_abort(cli_out_t *out);

/* Deg <-> rad, the edge conversions of the CLI. */
#define CLI_DEG (3.14159265358979323846 / 180.0)

int cmd_glide(int argc, char **argv);
int cmd_sim(int argc, char **argv);
int cmd_dbc(int argc, char **argv);
int cmd_run(int argc, char **argv);
int cmd_report(int argc, char **argv);

/* Writes the JUnit XML and HTML reports of n runs (hug/rpt.h) to junit and
 * html, or when NULL to DIR/junit.xml and DIR/report.html; the paths used
 * go into jp and hp (pn bytes each; one that does not fit is an error,
 * never cut).  Prints "WHO: PATH: cannot write" for a file that fails.
 * Returns BENCH_EXIT_OK or BENCH_EXIT_OUTPUT. */
int cli_write_reports(const char *who, const rpt_run_t *runs, size_t n, const char *dir,
                      const char *junit, const char *html, char *jp, char *hp, size_t pn);
int cmd_test(int argc, char **argv);
int cmd_compare(int argc, char **argv);

/* Compares run_dir with its baseline baseline_root/id/ (with that folder's
 * tolerances.txt if it has one, else the defaults) and writes
 * run_dir/compare.json.  Returns BENCH_EXIT_OK (equal or within tolerance),
 * BENCH_EXIT_FAIL (differs), BENCH_EXIT_INPUT (no baseline, or a file of it
 * or of the run missing or malformed) or BENCH_EXIT_OUTPUT; msg says which
 * (the metrics out of tolerance, or the path missing). */
int cli_baseline_check(const char *run_dir, const char *baseline_root, const char *id, char *msg,
                       size_t msglen);
int cmd_suite(int argc, char **argv);
int cmd_campaign(int argc, char **argv);
int cmd_monitor(int argc, char **argv);
int cmd_modbus_map(int argc, char **argv);

#endif
