/* JUnit XML (the Jenkins / GitLab flavour) and the run summary. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "xml.h"

double rpt_duration(const rpt_run_t *run) {
  int it = rpt_column(run, "t_s");
  if (it < 0 || run->n_rows < 1) return 0.0;
  double t0 = run->data[(size_t)it], t1 = run->data[(run->n_rows - 1) * run->n_cols + (size_t)it];
  double d = t1 - t0;
  return isfinite(d) && d > 0 ? d : 0.0;
}

static const char *outcome_text(const rpt_run_t *r) {
  switch (rpt_run_outcome(r)) {
  case RPT_PASS:
    return r->expected_to_fail ? "PASS (expected to fail, and it failed: counted as a pass)"
                               : "PASS";
  case RPT_FAIL:
    return r->expected_to_fail ? "FAIL (expected to fail, but it passed)" : "FAIL";
  default:
    return r->not_run ? "NOT RUN" : r->aborted ? "ERROR (run aborted)" : "ERROR";
  }
}

char *rpt_summary_text(const rpt_run_t *r) {
  char *buf = NULL;
  size_t len = 0;
  FILE *m = open_memstream(&buf, &len);
  if (!m) return NULL;
  size_t cnt[4] = {0, 0, 0, 0};
  for (size_t i = 0; i < r->n_checks; i++)
    cnt[r->checks[i].verdict]++;
  fprintf(m, "scenario: %s", rpt_run_name(r));
  if (r->scenario_title[0]) fprintf(m, " - %s", r->scenario_title);
  fprintf(m, "\noutcome: %s\n", outcome_text(r));
  fprintf(
      m, "scenario verdict: %s%s; checks: %zu (%zu pass, %zu fail, %zu error, %zu not evaluated)\n",
      r->has_verdicts ? rpt_verdict_name(r->verdict) : "none (no verdicts.json)",
      r->expected_to_fail ? " (expected to fail)" : "", r->n_checks, cnt[RPT_PASS], cnt[RPT_FAIL],
      cnt[RPT_ERROR], cnt[RPT_NOT_EVALUATED]);
  if (r->not_run) fprintf(m, "not run: %s\n", r->not_run);
  if (r->has_baseline)
    fprintf(m, "baseline %s: %s%s%s\n", r->baseline_dir, r->baseline_verdict,
            r->baseline_out[0] ? "; out of tolerance: " : "", r->baseline_out);
  if (r->end_reason && r->end_reason[0]) fprintf(m, "%s: %s\n", rpt_end_label(r), r->end_reason);
  if (r->n_requirements) {
    fputs("requirements:", m);
    for (size_t i = 0; i < r->n_requirements; i++)
      fprintf(m, " %s", r->requirements[i]);
    fputc('\n', m);
  }
  if (r->has_run_json) {
    fprintf(m, "hugbench %s, git %s\n", r->hugbench_version, r->git_revision);
    fprintf(m, "seed %s, clock %s, interface %s\n", r->seed, r->clock, r->interface);
    fprintf(m, "vehicle %s (%s, %s)\n", r->vehicle_name, r->vehicle_path, r->vehicle_hash);
    fprintf(m, "kernel %s, started %s, complete: %s\n", r->kernel, r->start_utc,
            r->complete ? "yes" : "no");
  } else if (!r->not_run) {
    fputs("run.json: missing - the run was aborted before it finished\n", m);
  }
  if (r->has_loop)
    fprintf(m, "loop latency: p50 %.1f us, p99 %.1f us, max %.1f us, overruns %lld\n",
            r->loop_p50_us, r->loop_p99_us, r->loop_max_us, r->loop_overruns);
  for (size_t i = 0; i < r->n_faults; i++) {
    const rpt_fault_t *ft = &r->faults[i];
    if (isnan(ft->end_s))
      fprintf(m, "fault %s: from %.3f s to the end\n", ft->name, ft->start_s);
    else
      fprintf(m, "fault %s: %.3f s to %.3f s\n", ft->name, ft->start_s, ft->end_s);
  }
  fprintf(m, "telemetry: %zu rows, %zu columns, %.1f s", r->n_rows, r->n_cols, rpt_duration(r));
  if (r->rows_dropped) fprintf(m, ", %zu rows dropped", r->rows_dropped);
  fprintf(m, "; events: %zu\n", r->n_events);
  for (size_t i = 0; i < r->n_notes; i++)
    fprintf(m, "note: %s\n", r->notes[i]);
  fprintf(m, "run directory: %s\n", r->dir);
  if (fclose(m) != 0) {
    free(buf);
    return NULL;
  }
  return buf;
}

/* Per-run counts, as the testsuite element states them. */
typedef struct {
  size_t tests, failures, errors, skipped;
  int run_case; /* 0 none, 1 pass, 2 failure, 3 error, 4 skipped (not run) */
  const char *run_msg;
} counts_t;

static counts_t count_run(const rpt_run_t *r) {
  counts_t c = {0, 0, 0, 0, 0, NULL};
  size_t failed = 0;
  if (r->not_run) {
    c.tests = c.skipped = 1;
    c.run_case = 4;
    c.run_msg = r->not_run;
    return c;
  }
  for (size_t i = 0; i < r->n_checks; i++) {
    rpt_verdict_t v = r->checks[i].verdict;
    c.tests++;
    if (v == RPT_FAIL) {
      failed++;
      if (!r->expected_to_fail) c.failures++;
    } else if (v == RPT_ERROR || v == RPT_NOT_EVALUATED) {
      c.errors++;
    }
  }
  if (r->aborted) {
    c.run_case = 3;
    c.run_msg = !r->has_run_json   ? "run aborted: no run.json"
                : !r->has_verdicts ? "run aborted: no verdicts.json"
                : r->record_error && r->record_error[0]
                    ? "record incomplete (the run went on; see the notes)"
                    : "run aborted: run.json says the run did not complete";
  } else if (r->verdict == RPT_ERROR) {
    c.run_case = 3;
    c.run_msg = r->end_reason && r->end_reason[0] ? r->end_reason : "scenario verdict: error";
  } else if (r->expected_to_fail && r->verdict == RPT_PASS) {
    c.run_case = 2;
    c.run_msg = "scenario expected to fail, but it passed";
  } else if (!r->expected_to_fail && r->verdict == RPT_FAIL && failed == 0) {
    c.run_case = 2;
    c.run_msg = "scenario verdict: fail";
  } else if (r->n_checks == 0) {
    c.run_case = 1;
  }
  if (c.run_case) {
    c.tests++;
    if (c.run_case == 2) c.failures++;
    if (c.run_case == 3) c.errors++;
  }
  if (r->has_baseline) {
    c.tests++;
    c.failures += r->baseline_differs != 0;
  }
  return c;
}

#define MSG_MAX 1024 /* bytes of one string in a message attribute */

/* The testcase "baseline": the run against its stored baseline (compare.json). */
static void write_baseline(FILE *f, const rpt_run_t *r, const char *name) {
  fputs("    <testcase name=\"baseline\" classname=\"", f);
  rpt_xml_put(f, name, MSG_MAX, 1);
  fputs("\" time=\"0.000\">\n", f);
  if (r->baseline_differs) {
    fputs("      <failure message=\"differs from the baseline: ", f);
    rpt_xml_put(f, r->baseline_out[0] ? r->baseline_out : "(no detail)", MSG_MAX, 1);
    fputs("\" type=\"baseline\">baseline: ", f);
  } else {
    fputs("      <system-out>baseline: ", f);
  }
  rpt_xml_put(f, r->baseline_dir, MSG_MAX, 0);
  fputs("\ncomparison: ", f);
  rpt_xml_put(f, r->baseline_verdict, MSG_MAX, 0);
  if (r->baseline_out[0]) {
    fputs("\nout of tolerance: ", f);
    rpt_xml_put(f, r->baseline_out, RPT_MAX_TEXT, 0);
  }
  fputs(r->baseline_differs ? "</failure>\n    </testcase>\n" : "</system-out>\n    </testcase>\n",
        f);
}

/* "\nrequirements: A B" for a testcase's text: a CI server that lists
 * testcases alone shows which requirements each one covers. */
static void put_requirements(FILE *f, const rpt_run_t *r, int lead) {
  if (!r->n_requirements) return;
  fputs(lead ? "\nrequirements:" : "requirements:", f);
  for (size_t i = 0; i < r->n_requirements; i++) {
    fputc(' ', f);
    rpt_xml_put(f, r->requirements[i], MSG_MAX, 0);
  }
}

/* A testcase's <properties>: the requirement ids it covers (the check's
 * own, else the scenario's), the expected failure, a run without checks.
 * Nothing when there is none. */
static void put_case_properties(FILE *f, const rpt_run_t *r, const rpt_check_t *k, int no_checks) {
  char *const *req = k && k->n_requirements ? k->requirements : r->requirements;
  size_t nreq = k && k->n_requirements ? k->n_requirements : r->n_requirements;
  int xfail = r->expected_to_fail && (!k || k->verdict == RPT_FAIL);
  if (!nreq && !xfail && !no_checks) return;
  fputs("      <properties>\n", f);
  for (size_t i = 0; i < nreq; i++) {
    fputs("        <property name=\"requirement\" value=\"", f);
    rpt_xml_put(f, req[i], MSG_MAX, 1);
    fputs("\"/>\n", f);
  }
  if (xfail) fputs("        <property name=\"expected_failure\" value=\"true\"/>\n", f);
  if (no_checks) fputs("        <property name=\"no_checks\" value=\"true\"/>\n", f);
  fputs("      </properties>\n", f);
}

/* The testcase of check k of run r (suite name). */
static void write_check(FILE *f, const rpt_run_t *r, const rpt_check_t *k, const char *name) {
  fputs("    <testcase name=\"", f);
  rpt_xml_put(f, k->id, MSG_MAX, 1);
  fputs("\" classname=\"", f);
  rpt_xml_put(f, name, MSG_MAX, 1);
  fputs("\" time=\"0.000\">\n", f);
  put_case_properties(f, r, k, 0);
  const char *tag = NULL;
  if (k->verdict == RPT_FAIL && !r->expected_to_fail)
    tag = "failure";
  else if (k->verdict == RPT_ERROR || k->verdict == RPT_NOT_EVALUATED)
    tag = "error";
  if (tag) {
    fprintf(f, "      <%s message=\"", tag);
    if (k->verdict == RPT_NOT_EVALUATED) fputs("not evaluated: ", f);
    fputs("expected ", f);
    rpt_xml_put(f, k->expected, MSG_MAX, 1);
    fputs(", actual ", f);
    rpt_xml_put(f, k->actual[0] ? k->actual : "(none)", MSG_MAX, 1);
    if (k->has_t) fprintf(f, " at t = %.3f s", k->t_s);
    if (k->has_first)
      fprintf(f, "; first out of the band at t = %.3f s (%g)", k->first_t_s, k->first_value);
    fprintf(f, "\" type=\"%s\">", rpt_verdict_name(k->verdict));
  } else {
    fputs("      <system-out>", f);
  }
  /* the details, as text (no blank first line when there is no description) */
  if (k->description[0]) {
    rpt_xml_put(f, k->description, RPT_MAX_TEXT, 0);
    fputc('\n', f);
  }
  fputs("kind: ", f);
  rpt_xml_put(f, k->kind, MSG_MAX, 0);
  fputs("; signal: ", f);
  rpt_xml_put(f, k->signal, MSG_MAX, 0);
  fputs("\nexpected: ", f);
  rpt_xml_put(f, k->expected, RPT_MAX_TEXT, 0);
  fputs("\nactual: ", f);
  rpt_xml_put(f, k->actual, RPT_MAX_TEXT, 0);
  fprintf(f, "\nverdict: %s", rpt_verdict_name(k->verdict));
  if (k->verdict == RPT_FAIL && r->expected_to_fail)
    fputs(" (the scenario is expected to fail: counted as a pass)", f);
  if (k->has_t) fprintf(f, "\nt_s: %.3f", k->t_s);
  if (k->has_band) fprintf(f, "\nband: [%g, %g]", k->band[0], k->band[1]);
  if (k->has_window) fprintf(f, "\nwindow: [%g, %g] s", k->window[0], k->window[1]);
  if (k->n_requirements) {
    fputs("\nthis check verifies:", f);
    for (size_t q = 0; q < k->n_requirements; q++) {
      fputc(' ', f);
      rpt_xml_put(f, k->requirements[q], MSG_MAX, 0);
    }
  }
  put_requirements(f, r, 1);
  fprintf(f, "</%s>\n    </testcase>\n", tag ? tag : "system-out");
}

static void write_suite(FILE *f, const rpt_run_t *r) {
  counts_t c = count_run(r);
  const char *name = rpt_run_name(r);
  fputs("  <testsuite name=\"", f);
  rpt_xml_put(f, name, MSG_MAX, 1);
  /* times are wall seconds, as a CI server takes them (the run's simulated
   * time is a property) */
  fprintf(f, "\" tests=\"%zu\" failures=\"%zu\" errors=\"%zu\" skipped=\"%zu\" time=\"%.3f\">\n",
          c.tests, c.failures, c.errors, c.skipped, r->wall_s);
  if (r->not_run) {
    fputs("    <properties>\n      <property name=\"scenario_title\" value=\"", f);
    rpt_xml_put(f, r->scenario_title, MSG_MAX, 1);
    fputs("\"/>\n    </properties>\n", f);
  }
  if (r->has_run_json) {
    const char *props[][2] = {{"scenario_title", r->scenario_title},
                              {"git_revision", r->git_revision},
                              {"hugbench_version", r->hugbench_version},
                              {"seed", r->seed},
                              {"clock", r->clock},
                              {"interface", r->interface},
                              {"vehicle", r->vehicle_name}};
    fputs("    <properties>\n", f);
    for (size_t i = 0; i < sizeof props / sizeof props[0]; i++) {
      fprintf(f, "      <property name=\"%s\" value=\"", props[i][0]);
      rpt_xml_put(f, props[i][1], MSG_MAX, 1);
      fputs("\"/>\n", f);
    }
    fprintf(f, "      <property name=\"simulated_s\" value=\"%.3f\"/>\n", rpt_duration(r));
    for (size_t i = 0; i < r->n_requirements; i++) {
      fputs("      <property name=\"requirement\" value=\"", f);
      rpt_xml_put(f, r->requirements[i], MSG_MAX, 1);
      fputs("\"/>\n", f);
    }
    fputs("    </properties>\n", f);
  }
  if (c.run_case) {
    fputs("    <testcase name=\"run\" classname=\"", f);
    rpt_xml_put(f, name, MSG_MAX, 1);
    fprintf(f, "\" time=\"%.3f\">\n", r->wall_s);
    put_case_properties(f, r, NULL, c.run_case == 1);
    if (c.run_case == 1) { /* a run without checks: it passes, but verified nothing */
      fputs("      <system-out>NO CHECKS: the scenario has no checks; nothing was verified", f);
      put_requirements(f, r, 1);
      fputs("</system-out>\n    </testcase>\n", f);
    } else if (c.run_case == 4) {
      fputs("      <skipped message=\"not run: ", f);
      rpt_xml_put(f, c.run_msg, MSG_MAX, 1);
      fputs("\"/>\n    </testcase>\n", f);
    } else {
      const char *tag = c.run_case == 2 ? "failure" : "error";
      fprintf(f, "      <%s message=\"", tag);
      rpt_xml_put(f, c.run_msg, MSG_MAX, 1);
      fprintf(f, "\" type=\"%s\">", c.run_case == 2 ? "fail" : "aborted");
      for (size_t i = 0; i < r->n_notes; i++) {
        rpt_xml_put(f, r->notes[i], RPT_MAX_TEXT, 0);
        fputc('\n', f);
      }
      put_requirements(f, r, 0);
      fprintf(f, "</%s>\n    </testcase>\n", tag);
    }
  }
  if (r->has_baseline) write_baseline(f, r, name);
  for (size_t i = 0; i < r->n_checks; i++)
    write_check(f, r, &r->checks[i], name);
  char *sum = rpt_summary_text(r);
  fputs("    <system-out>", f);
  if (sum)
    rpt_xml_put(f, sum, 16 * RPT_MAX_TEXT, 0);
  else
    fputs("(out of memory)", f);
  free(sum);
  fputs("</system-out>\n  </testsuite>\n", f);
}

int rpt_write_junit(FILE *f, const rpt_run_t *runs, size_t n) {
  if (!f || (!runs && n)) return RPT_EINVAL;
  size_t tests = 0, failures = 0, errors = 0;
  double time = 0;
  for (size_t i = 0; i < n; i++) {
    counts_t c = count_run(&runs[i]);
    tests += c.tests;
    failures += c.failures;
    errors += c.errors;
    time += runs[i].wall_s;
  }
  fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", f);
  fprintf(f,
          "<testsuites name=\"hugbench\" tests=\"%zu\" failures=\"%zu\" errors=\"%zu\" "
          "time=\"%.3f\">\n",
          tests, failures, errors, time);
  for (size_t i = 0; i < n; i++)
    write_suite(f, &runs[i]);
  fputs("</testsuites>\n", f);
  if (fflush(f) != 0 || ferror(f)) return RPT_EIO;
  return 0;
}
