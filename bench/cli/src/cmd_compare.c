/* hugbench compare: two run directories -> metric deltas, signal
 * differences, a verdict; and the baseline check of hugbench test/suite. */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "hug/rpt_files.h"
#include "hug/rpt_compare.h"

static void compare_help(void) {
  printf("usage: hugbench compare [OPTIONS] RUN_A RUN_B\n"
         "       hugbench compare --store DIR [--signal NAME]... [--store-period S] RUN\n"
         "\n"
         "Compares run B with run A (the reference: deltas are B - A, relative tolerances\n"
         "are relative to A).  Each is a run directory (run.json, verdicts.json,\n"
         "telemetry.csv, events.csv) or a stored baseline (reports/README.md).  Metrics:\n"
         "  max_depth (m)                 maximum of depth_m\n"
         "  dive_path_angle (deg)         mean path angle over the steady dive: rows deeper\n"
         "  climb_path_angle (deg)        than 10 m, the engine at a 450 cc limit where it was\n"
         "                                commanded, |pitch rate| < 0.2 deg/s (the summary's)\n"
         "  dive_horizontal_speed (m/s)   mean horizontal speed over the same rows\n"
         "  climb_horizontal_speed (m/s)\n"
         "  energy_used (Wh)              first battery_wh minus last\n"
         "  time_to_surface (s)           the first 'surfaced' event, or none\n"
         "  min_altitude (m)              minimum of altitude_m\n"
         "  controller_faults             bitwise OR of ctrl_faults (compared exactly)\n"
         "  check ID                      each check's verdict (compared exactly)\n"
         "  SIGNAL.max_diff, .rms_diff    per signal, the largest absolute and the RMS\n"
         "                                difference at the sample times of the sparser run\n"
         "                                over the time both cover, the other interpolated\n"
         "\n"
         "Default tolerances: max_depth 0.5 m; path angles 0.25 deg; horizontal speeds 1%%;\n"
         "energy_used 2%%; time_to_surface 2 s; min_altitude 0.5 m; controller_faults 0;\n"
         "depth 0.5 m / 0.1 m (max_diff / rms_diff), pitch 5 / 0.5 deg, speed 0.1 / 0.01 m/s,\n"
         "ballast 10 / 2 cc.  Another signal has none: it is reported, not judged, unless\n"
         "a --tol names it.  A value in one run only (never surfaced, no steady climb)\n"
         "differs.\n"
         "\n"
         "  --signal NAME    a telemetry.csv column, or NAME for NAME_<unit> (depth ->\n"
         "                   depth_m); repeatable; default depth, pitch, speed, ballast\n"
         "  --tol NAME=ABS   a tolerance in the row's unit, or NAME=REL%% relative to A (for\n"
         "                   a signal's row: to A's largest absolute value); repeatable\n"
         "  --tol-file FILE  tolerances, one NAME=ABS or NAME=REL%% a line, # comments (read\n"
         "                   before the --tol options, which override it)\n"
         "  --html FILE      a self-contained HTML page: metric table, A and B overlaid\n"
         "  --json FILE      the comparison as JSON (the compare.json of test --baseline)\n"
         "  --quiet          only the verdict line\n"
         "  --store DIR      store RUN as a baseline in DIR: run.json, verdicts.json,\n"
         "                   events.csv, metrics.json (from the full telemetry) and the\n"
         "                   signals' telemetry every --store-period S seconds (default 1)\n"
         "  --help           this text\n"
         "\n"
         "Exit status: 0 equal or within tolerance; 1 differs (the metrics out of tolerance\n"
         "             are named); 2 bad command line; 3 a run directory or a file of it is\n"
         "             missing or malformed, or a tolerance file is (the message names the\n"
         "             file and the position); 4 an output file cannot be written.\n");
}

static int write_out(const char *path, int html, const rpt_cmp_t *c, const rpt_run_t *a,
                     const rpt_run_t *b) {
  cli_out_t o;
  FILE *f = cli_out_open("hugbench compare", &o, path, 0);
  if (!f) return BENCH_EXIT_OUTPUT;
  int rc = html ? rpt_write_compare_html(f, c, a, b) : rpt_write_compare_json(f, c, a, b);
  return cli_out_close("hugbench compare", &o, rc == 0);
}

static void print_table(const rpt_cmp_t *c) {
  printf("%-26s %-4s %14s %14s %14s %12s  %s\n", "metric", "unit", "A", "B", "B - A", "tolerance",
         "state");
  for (size_t i = 0; i < c->n_rows; i++) {
    const rpt_cmp_row_t *w = &c->rows[i];
    char a[32] = "none", b[32] = "none", d[32] = "", t[40] = "-";
    if (w->has_a) snprintf(a, sizeof a, "%.6g", w->a);
    if (w->has_b) snprintf(b, sizeof b, "%.6g", w->b);
    if (w->has_a && w->has_b) snprintf(d, sizeof d, "%.6g", w->delta);
    if (w->has_tol && w->tol.is_rel)
      snprintf(t, sizeof t, "%g%%", w->tol.value * 100.0);
    else if (w->has_tol)
      snprintf(t, sizeof t, "%g", w->tol.value);
    printf("%-26s %-4s %14s %14s %14s %12s  %s\n", w->name, w->unit, a, b, d, t,
           w->state == RPT_CMP_DIFFERS ? "DIFFERS" : rpt_cmp_state_name(w->state));
  }
  for (size_t i = 0; i < c->n_checks; i++) {
    const rpt_cmp_check_t *x = &c->checks[i];
    char name[300];
    snprintf(name, sizeof name, "check %s", x->id);
    printf("%-26s %-4s %14s %14s %14s %12s  %s\n", name, "",
           x->has_a ? rpt_verdict_name(x->a) : "absent",
           x->has_b ? rpt_verdict_name(x->b) : "absent", "", "exact",
           x->state == RPT_CMP_DIFFERS ? "DIFFERS" : "equal");
  }
}

/* Loads both runs and compares them.  Returns 0, or an exit status with the
 * message printed (prefix who). */
static int load_and_compare(const char *who, const char *da, const char *db,
                            const rpt_cmp_opts_t *o, rpt_run_t *a, rpt_run_t *b, rpt_cmp_t *c) {
  char err[1200];
  rpt_metrics_t ma, mb;
  memset(b, 0, sizeof *b);
  if (rpt_cmp_load(da, a, &ma, err, sizeof err) != 0 ||
      rpt_cmp_load(db, b, &mb, err, sizeof err) != 0) {
    fprintf(stderr, "%s: %s\n", who, err);
    rpt_free_run(a);
    return BENCH_EXIT_INPUT;
  }
  int rc = rpt_compare(a, &ma, b, &mb, o, c, err, sizeof err);
  if (rc != 0) {
    fprintf(stderr, "%s: %s\n", who, err);
    rpt_free_run(a);
    rpt_free_run(b);
    return rc == RPT_ENOMEM ? BENCH_EXIT_FAIL : BENCH_EXIT_INPUT;
  }
  return 0;
}

int cli_baseline_check(const char *run_dir, const char *baseline_root, const char *id, char *msg,
                       size_t msglen) {
  char bdir[RPT_FILE_PATH_MAX], tols[RPT_FILE_PATH_MAX], err[RPT_FILE_PATH_MAX + 200],
      out[RPT_FILE_PATH_MAX];
  rpt_cmp_opts_t o;
  struct stat st;
  rpt_cmp_opts_default(&o);
  if (rpt_path_join(bdir, sizeof bdir, baseline_root, id) != 0 ||
      rpt_path_join(tols, sizeof tols, bdir, "tolerances.txt") != 0 ||
      rpt_path_join(out, sizeof out, run_dir, "compare.json") != 0) {
    snprintf(msg, msglen, "the baseline's or the run's path is too long");
    return BENCH_EXIT_INPUT;
  }
  if (stat(bdir, &st) != 0 || !S_ISDIR(st.st_mode)) {
    snprintf(msg, msglen, "no baseline: %s: %s", bdir,
             stat(bdir, &st) ? strerror(errno) : "not a folder");
    return BENCH_EXIT_INPUT;
  }
  if (lstat(tols, &st) == 0 && rpt_tol_load(tols, &o, err, sizeof err) != 0) {
    snprintf(msg, msglen, "%s", err);
    return BENCH_EXIT_INPUT;
  }
  rpt_run_t a, b;
  rpt_cmp_t c;
  int rc = load_and_compare("hugbench: --baseline", bdir, run_dir, &o, &a, &b, &c);
  if (rc != 0) {
    snprintf(msg, msglen, "the comparison with %s failed (above)", bdir);
    return rc;
  }
  rpt_out_t f;
  rc = BENCH_EXIT_OK;
  if (rpt_out_open(&f, out, err, sizeof err) != 0) {
    snprintf(msg, msglen, "%s", err);
    rc = BENCH_EXIT_OUTPUT;
  } else if (rpt_write_compare_json(f.f, &c, &a, &b) != 0 ||
             rpt_out_commit(&f, err, sizeof err) != 0) {
    rpt_out_abort(&f);
    snprintf(msg, msglen, "%s: cannot write", out);
    rc = BENCH_EXIT_OUTPUT;
  } else if (c.verdict == RPT_CMP_DIFFERS) {
    snprintf(msg, msglen, "differs from the baseline %s: out of tolerance: %s", bdir, c.out_names);
    rc = BENCH_EXIT_FAIL;
  } else {
    snprintf(msg, msglen, "%s the baseline %s",
             c.verdict == RPT_CMP_EQUAL ? "equal to" : "within tolerance of", bdir);
  }
  rpt_cmp_free(&c);
  rpt_free_run(&a);
  rpt_free_run(&b);
  return rc;
}

static int store(const char *dir, const char *run_dir, const rpt_cmp_opts_t *o, double period) {
  rpt_run_t r;
  rpt_metrics_t m;
  char err[1200];
  if (rpt_cmp_load(run_dir, &r, &m, err, sizeof err) != 0) {
    fprintf(stderr, "hugbench compare: %s\n", err);
    return BENCH_EXIT_INPUT;
  }
  int rc = rpt_store_baseline(&r, &m, o, period, dir, err, sizeof err);
  rpt_free_run(&r);
  if (rc != 0) {
    fprintf(stderr, "hugbench compare: --store: %s\n", err);
    return rc == RPT_EFORMAT ? BENCH_EXIT_INPUT : BENCH_EXIT_OUTPUT;
  }
  printf("hugbench compare: %s stored as a baseline in %s\n", run_dir, dir);
  return BENCH_EXIT_OK;
}

int cmd_compare(int argc, char **argv) {
  static const struct option opts[] = {
      {"signal", required_argument, 0, 's'},   {"tol", required_argument, 0, 't'},
      {"tol-file", required_argument, 0, 'T'}, {"html", required_argument, 0, 'H'},
      {"json", required_argument, 0, 'J'},     {"quiet", no_argument, 0, 'q'},
      {"store", required_argument, 0, 'S'},    {"store-period", required_argument, 0, 'P'},
      {"help", no_argument, 0, 'h'},           {0, 0, 0, 0}};
  static rpt_cmp_opts_t o;
  rpt_tol_t tols[RPT_CMP_MAX_TOLS];
  size_t ntols = 0;
  const char *html = NULL, *json = NULL, *tol_file = NULL, *store_dir = NULL;
  double period = 1.0;
  int quiet = 0, c;
  char err[1200];
  rpt_cmp_opts_default(&o);
  optind = 1;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
    case 's':
      if (o.n_signals == RPT_CMP_MAX_SIGNALS || strlen(optarg) >= RPT_CMP_SIGNAL_MAX ||
          !optarg[0]) {
        fprintf(stderr, "hugbench compare: --signal %s: at most %d signals of at most %d bytes\n",
                optarg, RPT_CMP_MAX_SIGNALS, RPT_CMP_SIGNAL_MAX - 1);
        return BENCH_EXIT_USAGE;
      }
      snprintf(o.signals[o.n_signals++], RPT_CMP_SIGNAL_MAX, "%s", optarg);
      break;
    case 't':
      if (ntols == RPT_CMP_MAX_TOLS || rpt_tol_parse(optarg, &tols[ntols], err, sizeof err) != 0) {
        fprintf(stderr, "hugbench compare: --tol %s\n",
                ntols == RPT_CMP_MAX_TOLS ? ": too many" : err);
        return BENCH_EXIT_USAGE;
      }
      ntols++;
      break;
    case 'T':
      tol_file = optarg;
      break;
    case 'H':
      html = optarg;
      break;
    case 'J':
      json = optarg;
      break;
    case 'q':
      quiet = 1;
      break;
    case 'S':
      store_dir = optarg;
      break;
    case 'P':
      if (cli_parse_double("--store-period", optarg, &period) != 0 || period < 0)
        return BENCH_EXIT_USAGE;
      break;
    case 'h':
      compare_help();
      return BENCH_EXIT_OK;
    default:
      return BENCH_EXIT_USAGE;
    }
  }
  if (store_dir) {
    if (argc - optind != 1) {
      fprintf(stderr, "hugbench compare: --store DIR takes one run directory (see --help)\n");
      return BENCH_EXIT_USAGE;
    }
    return store(store_dir, argv[optind], &o, period);
  }
  if (argc - optind != 2) {
    fprintf(stderr, "hugbench compare: two run directories, RUN_A RUN_B (see --help)\n");
    return BENCH_EXIT_USAGE;
  }
  if (tol_file && rpt_tol_load(tol_file, &o, err, sizeof err) != 0) {
    fprintf(stderr, "hugbench compare: --tol-file %s\n", err);
    return BENCH_EXIT_INPUT;
  }
  for (size_t i = 0; i < ntols; i++) {
    if (o.n_tols == RPT_CMP_MAX_TOLS) {
      fprintf(stderr, "hugbench compare: more than %d tolerances\n", RPT_CMP_MAX_TOLS);
      return BENCH_EXIT_USAGE;
    }
    o.tols[o.n_tols++] = tols[i];
  }
  rpt_run_t a, b;
  rpt_cmp_t cmp;
  int rc = load_and_compare("hugbench compare", argv[optind], argv[optind + 1], &o, &a, &b, &cmp);
  if (rc != 0) return rc;
  if (!quiet) print_table(&cmp);
  printf("hugbench compare: %s%s%s\n", rpt_cmp_state_name(cmp.verdict),
         cmp.n_out ? "; out of tolerance: " : "", cmp.out_names);
  rc = cmp.verdict == RPT_CMP_DIFFERS ? BENCH_EXIT_FAIL : BENCH_EXIT_OK;
  int wrc = BENCH_EXIT_OK;
  if (html && write_out(html, 1, &cmp, &a, &b) != 0) wrc = BENCH_EXIT_OUTPUT;
  if (json && write_out(json, 0, &cmp, &a, &b) != 0) wrc = BENCH_EXIT_OUTPUT;
  rpt_cmp_free(&cmp);
  rpt_free_run(&a);
  rpt_free_run(&b);
  return wrc ? wrc : rc;
}
