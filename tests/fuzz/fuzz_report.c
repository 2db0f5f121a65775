/* Fuzz target: the JUnit XML and HTML writers (rpt_write_junit,
 * rpt_write_html) fed hostile strings -- '<', '&', quotes, control
 * characters, invalid UTF-8, very long text -- in every text field of a run
 * (names, titles, requirements, check texts and their requirement ids,
 * faults, events with their decoded text, labels, notes, telemetry column
 * names -- a checked one gets a plot of its own --, the command, the --set
 * options, the trace clock, the end time, the scenario file shown in the
 * report, the run's directory in the record links) and odd numbers (NaN,
 * infinities, huge); with checks and without (NO CHECKS).
 * Oracle: both outputs are well-formed XML (libxml2, no network, no
 * entities), so no input string can break out of its element or
 * attribute. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/parser.h>

#include "hug/rpt.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define NS 32

static void quiet(void *ctx, const char *msg, ...) {
  (void)ctx;
  (void)msg;
}

static void must_parse(const char *what, const char *buf, size_t n) {
  xmlDocPtr doc =
      xmlReadMemory(buf, (int)n, what, NULL,
                    XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING | XML_PARSE_HUGE);
  if (!doc) {
    fprintf(stderr, "%s is not well-formed XML:\n%.*s\n", what, (int)(n > 4000 ? 4000 : n), buf);
    abort();
  }
  xmlFreeDoc(doc);
}

/* The two checks, their text fields from s, their numbers odd (x). */
static void fill_checks(rpt_check_t checks[2], char **creqs, char *const s[NS], double x,
                        const uint8_t *data, size_t size) {
  memset(checks, 0, 2 * sizeof checks[0]);
  for (int i = 0; i < 2; i++) {
    checks[i].id = s[i];
    checks[i].description = s[2 + i];
    checks[i].kind = s[4];
    checks[i].signal = s[5];
    checks[i].expected = s[6];
    checks[i].actual = s[7];
    checks[i].verdict = (rpt_verdict_t)((size ? data[size - 1] : 0) % 4);
    checks[i].has_t = 1;
    checks[i].t_s = i ? x : 10.0;
    checks[i].has_band = 1;
    checks[i].band[0] = x;
    checks[i].band[1] = 5.0;
    checks[i].has_window = i;
    checks[i].window[0] = 0.0;
    checks[i].window[1] = x;
    checks[i].requirements = creqs;
    checks[i].n_requirements = (size_t)(2 - i);
    checks[i].has_first = 1;
    checks[i].first_t_s = i ? 1.0 : x;
    checks[i].first_value = x;
  }
}

/* Both writers' outputs of run must be well-formed XML. */
static void check_outputs(const rpt_run_t *run, size_t size) {
  char *buf = NULL;
  size_t n = 0;
  FILE *f = open_memstream(&buf, &n);
  if (f) {
    (void)rpt_write_junit(f, run, 1);
    fclose(f);
    must_parse("junit.xml", buf, n);
    free(buf);
  }
  buf = NULL;
  n = 0;
  f = open_memstream(&buf, &n);
  if (f) {
    (void)rpt_write_html_at(f, run, 1, size % 2 ? "report.html" : NULL);
    fclose(f);
    must_parse("report.html", buf, n);
    free(buf);
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static int init;
  if (!init) {
    xmlInitParser();
    xmlSetGenericErrorFunc(NULL, quiet);
    init = 1;
  }
  if (size > 1 << 16) return 0;
  /* up to NS strings, split at '\n' (the last one takes the rest) */
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  char *s[NS];
  int k = 0;
  for (char *p = text; k < NS; k++) {
    s[k] = p;
    char *nl = p ? strchr(p, '\n') : NULL;
    if (nl) {
      *nl = '\0';
      p = nl + 1;
    } else {
      p = NULL;
    }
    if (!s[k]) s[k] = "";
  }
  double odd[] = {NAN, INFINITY, -INFINITY, 1e308, -0.0, 42.5};
  double x = size ? odd[data[0] % 6] : 0.0;

  char *creqs[2] = {s[24], s[25]};
  rpt_check_t checks[2];
  fill_checks(checks, creqs, s, x, data, size);
  checks[1].signal = s[15]; /* a column no standard plot shows: a plot of its own */
  rpt_fault_t faults[1] = {{s[8], 2.0, NAN}};
  rpt_event_t events[3] = {{1.0, s[9], 1, 2, s[10], s[26]},
                           {x, s[11], -1, 0, NULL, NULL},
                           {2.0, "fault_on", 0, 0, s[8], s[27]}};
  char *reqs[2] = {s[12], s[13]};
  char *notes[1] = {s[14]};
  char *sets[2] = {s[28], s[29]};
  char *cols[6] = {"t_s", "depth_m", s[15], "ctrl_faults", "north_m", "east_m"};
  double tel[24] = {0, 1, 2, 0, 0, 0, 1, 2, x, 3, 1, x, 2, 3, 4, 1, 2, 2, 3, x, 5, 0, x, 3};
  rpt_run_t run;
  memset(&run, 0, sizeof run);
  run.dir = s[16];
  run.has_run_json = run.has_verdicts = run.has_telemetry = run.has_events = 1;
  run.aborted = size % 2;
  run.hugbench_version = s[17];
  run.git_revision = s[18];
  run.scenario_id = s[19];
  run.scenario_title = s[20];
  run.requirements = reqs;
  run.n_requirements = 2;
  run.seed = s[21];
  run.clock = s[22];
  run.interface = s[23];
  run.vehicle_name = s[0];
  run.vehicle_path = s[1];
  run.vehicle_hash = s[2];
  run.kernel = s[3];
  run.start_utc = s[4];
  run.complete = !run.aborted;
  run.record_error = s[5];
  run.has_loop = 1;
  run.loop_p50_us = x;
  run.loop_p99_us = 3.0;
  run.loop_max_us = 4.0;
  run.faults = faults;
  run.n_faults = 1;
  run.verdict = (rpt_verdict_t)(size % 4);
  run.checks = checks;
  run.n_checks = 2;
  run.cols = cols;
  run.n_cols = 6;
  run.n_rows = 4;
  run.data = tel;
  run.events = events;
  run.n_events = 3;
  /* the run's newer text fields, each a hostile string */
  struct {
    char **field;
    int k;
  } more[] = {{&run.command, 30},
              {&run.trace_clock, 31},
              {&run.end_utc, 3},
              {&run.end_reason, 6},
              {&run.scenario_yaml, 7}};
  for (size_t i = 0; i < sizeof more / sizeof more[0]; i++)
    *more[i].field = s[more[i].k];
  run.sets = sets;
  run.n_sets = 2;
  run.has_trace = 1;
  run.wall_s = x;
  run.speed_factor = 3.0;
  run.expected_to_fail = (int)(size % 5 == 0);
  if (size % 3 == 0) run.n_checks = 0; /* NO CHECKS */
  run.notes = notes;
  run.n_notes = 1;

  check_outputs(&run, size);
  free(text);
  return 0;
}
