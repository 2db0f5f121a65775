/* hugbench report: run directories -> JUnit XML and one HTML report. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "hug/rpt.h"

static void report_help(void) {
  printf("usage: hugbench report [--out DIR] [--junit FILE] [--html FILE] RUN_DIR...\n"
         "\n"
         "Reads run directories (telemetry.csv, events.csv, run.json, verdicts.json; a run\n"
         "that was killed renders as aborted) and writes JUnit XML for CI and one\n"
         "self-contained HTML file (SVG plots, no external assets).\n"
         "\n"
         "  --out DIR      where junit.xml and report.html go (created if missing)\n"
         "  --junit FILE   JUnit XML (default: OUT/junit.xml, or RUN_DIR/junit.xml of the\n"
         "                 first run)\n"
         "  --html FILE    HTML (default: OUT/report.html, or RUN_DIR/report.html of the\n"
         "                 first run)\n"
         "\n"
         "Without --out, a report file without its option goes into the first RUN_DIR only\n"
         "if that is a run directory (it has run.json); otherwise the command is refused\n"
         "(exit 2) and nothing is written.\n"
         "  --help         this text\n"
         "\n"
         "Exit status: 0 the reports are written; 2 bad command line, or no run directory\n"
         "             for a report file to go into; 3 a run directory's record is missing or\n"
         "             malformed (the file and the position named; nothing is written);\n"
         "             4 a report file cannot be written.\n");
}

int cli_write_reports(const char *who, const rpt_run_t *runs, size_t n, const char *dir,
                      const char *junit, const char *html, char *jp, char *hp, size_t pn) {
  int rc = BENCH_EXIT_OK;
  if ((junit ? snprintf(jp, pn, "%s", junit) >= (int)pn
             : rpt_path_join(jp, pn, dir, "junit.xml") != 0) ||
      (html ? snprintf(hp, pn, "%s", html) >= (int)pn
            : rpt_path_join(hp, pn, dir, "report.html") != 0)) {
    fprintf(stderr, "%s: the JUnit or HTML report's path is too long\n", who);
    return BENCH_EXIT_OUTPUT;
  }
  junit = jp;
  html = hp;
  cli_out_t o;
  FILE *f = cli_out_open(who, &o, junit, 0);
  if (!f || cli_out_close(who, &o, rpt_write_junit(f, runs, n) == 0) != 0) rc = BENCH_EXIT_OUTPUT;
  f = cli_out_open(who, &o, html, 0);
  if (!f || cli_out_close(who, &o, rpt_write_html_at(f, runs, n, html) == 0) != 0)
    rc = BENCH_EXIT_OUTPUT;
  return rc;
}

int cmd_report(int argc, char **argv) {
  static const struct option opts[] = {{"junit", required_argument, 0, 'j'},
                                       {"html", required_argument, 0, 'H'},
                                       {"out", required_argument, 0, 'o'},
                                       {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
  const char *junit = NULL, *html = NULL, *out = NULL;
  int c;
  optind = 1;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
    case 'j':
      junit = optarg;
      break;
    case 'H':
      html = optarg;
      break;
    case 'o':
      out = optarg;
      break;
    case 'h':
      report_help();
      return BENCH_EXIT_OK;
    default:
      return BENCH_EXIT_USAGE;
    }
  }
  int n = argc - optind;
  if (n < 1) {
    fprintf(stderr, "hugbench report: no run directory (see --help)\n");
    return BENCH_EXIT_USAGE;
  }
  rpt_run_t *runs = calloc((size_t)n, sizeof *runs);
  if (!runs) return BENCH_EXIT_FAIL;
  char err[512];
  for (int i = 0; i < n; i++)
    if (rpt_load_run(argv[optind + i], &runs[i], err, sizeof err) != 0) {
      fprintf(stderr, "hugbench report: %s\n", err);
      for (int k = 0; k < i; k++)
        rpt_free_run(&runs[k]);
      free(runs);
      return BENCH_EXIT_INPUT;
    }
  /* a default report file goes into --out, or into the first run directory
   * if it is one: never into any folder named on the command line */
  const char *dir = out ? out : argv[optind];
  int rc = BENCH_EXIT_OK;
  struct stat st;
  char probe[RPT_FILE_PATH_MAX];
  if (rpt_path_join(probe, sizeof probe, dir, "run.json") != 0) {
    fprintf(stderr, "hugbench report: %s: the path is too long\n", dir);
    rc = BENCH_EXIT_USAGE;
  } else if (junit && html) {
  } else if (out) {
    if (mkdir(out, 0777) != 0 && (stat(out, &st) != 0 || !S_ISDIR(st.st_mode))) {
      fprintf(stderr, "hugbench report: --out %s: cannot create the folder\n", out);
      rc = BENCH_EXIT_OUTPUT;
    }
  } else if (stat(probe, &st) != 0 || !S_ISREG(st.st_mode)) {
    fprintf(stderr,
            "hugbench report: %s is not a run directory (no run.json): the report "
            "would go there; give --out DIR (or --junit and --html)\n",
            dir);
    rc = BENCH_EXIT_USAGE;
  }
  if (rc != BENCH_EXIT_OK) {
    for (int i = 0; i < n; i++)
      rpt_free_run(&runs[i]);
    free(runs);
    return rc;
  }
  char jpath[RPT_FILE_PATH_MAX], hpath[RPT_FILE_PATH_MAX];
  rc = cli_write_reports("hugbench report", runs, (size_t)n, dir, junit, html, jpath, hpath,
                         sizeof jpath);
  if (rc == BENCH_EXIT_OK) printf("hugbench report: %d run(s) -> %s, %s\n", n, jpath, hpath);
  for (int i = 0; i < n; i++)
    rpt_free_run(&runs[i]);
  free(runs);
  return rc;
}
