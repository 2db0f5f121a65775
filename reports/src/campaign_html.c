/* The HTML report of a campaign, from its campaign.json (hug/rpt_campaign.h). */
#include <errno.h>
#include <fcntl.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hug/rpt_campaign.h"
#include "hug/rpt_files.h"
#include "svg.h"
#include "xml.h"

#define CAMP_MAX_BYTES (256LL << 20) /* campaign.json is read whole: at most this */
#define TXT 1024

static const char *const COLOR_PASS = "#2e7d32", *const COLOR_FAIL = "#c62828",
                         *const COLOR_ERROR = "#ef8f00";

/* The main metrics (campaign.json runs[].metrics), how to show them, and
 * which way is worse (+1 larger, -1 smaller, 0 farther from the median). */
static const struct {
  const char *key, *label, *unit;
  int worse;
} METRICS[] = {
    {"max_depth_m", "maximum depth", "m", +1},
    {"steady_path_angle_deg", "steady path angle", "deg", 0},
    {"steady_horizontal_m_s", "steady horizontal speed", "m/s", -1},
    {"energy_used_wh", "energy used", "Wh", +1},
    {"time_to_surface_s", "time to surface", "s", +1},
    {"controller_faults", "controller faults (bits)", "", +1},
};
enum { N_METRICS = sizeof METRICS / sizeof METRICS[0] };

/* "A: B" into err. */
static void set_err(char *err, size_t n, const char *a, const char *b) {
  if (err && n) snprintf(err, n, "%s: %s", a, b);
}

/* campaign.json, opened without blocking (a FIFO is refused, not waited
 * on), a regular file of bounded size. */
static json_t *load(const char *path, int *rc, char *err, size_t errlen) {
  FILE *f = rpt_in_open(path, CAMP_MAX_BYTES, err, errlen);
  if (!f) {
    *rc = errno == ENOENT ? RPT_ENOENT : RPT_EFORMAT;
    return NULL;
  }
  json_error_t je;
  json_t *j = json_loadf(f, 0, &je);
  fclose(f);
  if (!j) {
    if (err && errlen) snprintf(err, errlen, "%s:%d:%d: %s", path, je.line, je.column, je.text);
    *rc = RPT_EFORMAT;
    return NULL;
  }
  if (!json_is_object(json_object_get(j, "campaign")) ||
      !json_is_array(json_object_get(j, "runs"))) {
    set_err(err, errlen, path, "not a campaign.json (no \"campaign\" and \"runs\")");
    json_decref(j);
    *rc = RPT_EFORMAT;
    return NULL;
  }
  return j;
}

static const char *str(json_t *o, const char *key) {
  const char *s = json_string_value(json_object_get(o, key));
  return s ? s : "";
}

/* A run's metric, NAN when absent or null. */
static double metric(json_t *run, const char *key) {
  json_t *v = json_object_get(json_object_get(run, "metrics"), key);
  return json_is_number(v) ? json_number_value(v) : (double)NAN;
}

/* A run's value of parameter p in SI, NAN when it has none (text). */
static double param_si(json_t *run, size_t p) {
  json_t *v = json_object_get(json_array_get(json_object_get(run, "values"), p), "si");
  return json_is_number(v) ? json_number_value(v) : (double)NAN;
}

static const char *verdict_color(const char *v) {
  return !strcmp(v, "pass") ? COLOR_PASS : !strcmp(v, "fail") ? COLOR_FAIL : COLOR_ERROR;
}

static void put(FILE *f, const char *s) {
  rpt_xml_put(f, s, TXT, 0);
}

/* The run's parameters, "key=value; ...". */
static void put_params(FILE *f, json_t *run) {
  size_t i;
  json_t *v;
  json_array_foreach(json_object_get(run, "values"), i, v) {
    if (i) fputs("; ", f);
    put(f, str(v, "key"));
    fputc('=', f);
    put(f, str(v, "set"));
  }
}

/* The checks that did not pass, "id (verdict), ...". */
static void put_failed_checks(FILE *f, json_t *run) {
  size_t i, n = 0;
  json_t *c;
  json_array_foreach(json_object_get(run, "checks"), i, c) {
    const char *v = str(c, "verdict");
    if (!strcmp(v, "pass")) continue;
    fputs(n++ ? ", " : "", f);
    put(f, str(c, "id"));
    fputs(" (", f);
    put(f, v);
    fputc(')', f);
  }
}

static void run_row(FILE *f, json_t *run, const char *extra) {
  const char *v = str(run, "verdict");
  fputs("<tr><td>", f);
  put(f, str(run, "id"));
  fprintf(f, "</td><td style=\"color:%s;font-weight:bold\">", verdict_color(v));
  put(f, v);
  fputs("</td><td>", f);
  if (extra) put(f, extra);
  const char *why = json_string_value(json_object_get(run, "reason"));
  if (why)
    put(f, why);
  else
    put_failed_checks(f, run);
  fputs("</td><td>", f);
  put_params(f, run);
  fputs("</td><td><code>", f);
  put(f, str(run, "command"));
  fputs("</code></td></tr>\n", f);
}

static void header(FILE *f, json_t *camp, json_t *totals) {
  long long runs = json_integer_value(json_object_get(totals, "runs"));
  long long pass = json_integer_value(json_object_get(totals, "pass"));
  long long fail = json_integer_value(json_object_get(totals, "fail"));
  long long error = json_integer_value(json_object_get(totals, "error"));
  int ok = runs > 0 && pass == runs;
  fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>campaign ",
        f);
  put(f, str(camp, "id"));
  fprintf(f, "</title>\n<style>\n%s</style>\n</head>\n<body>\n<h1>Campaign ", rpt_html_css);
  put(f, str(camp, "id"));
  fprintf(f, " <span style=\"color:%s\">%s</span></h1>\n", ok ? COLOR_PASS : COLOR_FAIL,
          ok     ? "PASS"
          : runs ? "FAIL"
                 : "NO RUNS");
  fprintf(f, "<p>%lld runs: %lld passed, %lld failed, %lld broke or missing. File <code>", runs,
          pass, fail, error);
  put(f, str(camp, "file"));
  fprintf(f, "</code>, seed %lld, %lld sample(s) per grid point.</p>\n",
          json_integer_value(json_object_get(camp, "seed")),
          json_integer_value(json_object_get(camp, "samples")));
}

static void failing_runs(FILE *f, json_t *runs) {
  size_t i, n = 0;
  json_t *r;
  fputs("<h2>Failing runs</h2>\n", f);
  json_array_foreach(runs, i, r) {
    if (!strcmp(str(r, "verdict"), "pass")) continue;
    if (!n++)
      fputs("<table><tr><th>run</th><th>verdict</th><th>why</th><th>parameters</th>"
            "<th>reproduce</th></tr>\n",
            f);
    run_row(f, r, NULL);
  }
  fputs(n ? "</table>\n" : "<p class=\"muted\">None: every run passed.</p>\n", f);
}

/* One table of pass rates: an object NAME -> {runs, pass, fail, error, pass_rate}, the
 * lowest rate first. */
static void rates(FILE *f, json_t *obj, const char *what) {
  const char *keys[4096];
  size_t n = 0;
  const char *k;
  json_t *v;
  json_object_foreach(obj, k, v) if (n < sizeof keys / sizeof keys[0]) keys[n++] = k;
  for (size_t i = 1; i < n; i++) /* insertion sort by rate, then name: stable output */
    for (size_t j = i; j > 0; j--) {
      double a = json_number_value(json_object_get(json_object_get(obj, keys[j - 1]), "pass_rate"));
      double b = json_number_value(json_object_get(json_object_get(obj, keys[j]), "pass_rate"));
      if (a < b || (a == b && strcmp(keys[j - 1], keys[j]) <= 0)) break;
      const char *t = keys[j];
      keys[j] = keys[j - 1];
      keys[j - 1] = t;
    }
  fprintf(f,
          "<h3>Pass rate per %s</h3>\n<table><tr><th>%s</th><th>runs</th><th>pass</th>"
          "<th>fail</th><th>error</th><th>pass rate</th></tr>\n",
          what, what);
  for (size_t i = 0; i < n; i++) {
    json_t *o = json_object_get(obj, keys[i]);
    double rate = json_number_value(json_object_get(o, "pass_rate"));
    fputs("<tr><td>", f);
    put(f, keys[i]);
    fprintf(f,
            "</td><td>%lld</td><td>%lld</td><td>%lld</td><td>%lld</td>"
            "<td style=\"color:%s;font-weight:bold\">%.1f %%</td></tr>\n",
            json_integer_value(json_object_get(o, "runs")),
            json_integer_value(json_object_get(o, "pass")),
            json_integer_value(json_object_get(o, "fail")),
            json_integer_value(json_object_get(o, "error")), rate >= 1.0 ? COLOR_PASS : COLOR_FAIL,
            100.0 * rate);
  }
  fputs("</table>\n", f);
}

static void svg_open(FILE *f, const char *title, const char *xlabel, const char *ylabel,
                     const rpt_frame_t *fr) {
  fprintf(
      f,
      "<svg class=\"plot\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" role=\"img\">\n<title>",
      RPT_SVG_W, RPT_SVG_H, RPT_SVG_W, RPT_SVG_H);
  put(f, title);
  fprintf(f,
          "</title>\n<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"#fff\" "
          "stroke=\"#999\"/>\n",
          RPT_SVG_ML, RPT_SVG_MT, RPT_SVG_W - RPT_SVG_ML - RPT_SVG_MR,
          RPT_SVG_H - RPT_SVG_MT - RPT_SVG_MB);
  rpt_svg_grid(f, fr);
  fprintf(f, "<text x=\"%d\" y=\"16\" font-size=\"13\" font-weight=\"bold\">", RPT_SVG_ML);
  put(f, title);
  fprintf(f, "</text>\n<text x=\"%d\" y=\"%d\" font-size=\"10\" text-anchor=\"end\">",
          RPT_SVG_W - RPT_SVG_MR, RPT_SVG_H - 4);
  put(f, xlabel);
  fprintf(f, "</text>\n<text x=\"4\" y=\"%d\" font-size=\"10\">", RPT_SVG_MT - 4);
  put(f, ylabel);
  fputs("</text>\n", f);
}

static void unit_label(char *buf, size_t n, const char *label, const char *unit) {
  snprintf(buf, n, unit[0] ? "%s (%s)" : "%s%s", label, unit);
}

/* The histogram of metric m over the runs that have it. */
static void histogram(FILE *f, json_t *runs, int m) {
  size_t nr = json_array_size(runs), n = 0, i;
  double lo = INFINITY, hi = -INFINITY;
  json_t *r;
  json_array_foreach(runs, i, r) {
    double x = metric(r, METRICS[m].key);
    if (!isfinite(x)) continue;
    lo = fmin(lo, x), hi = fmax(hi, x), n++;
  }
  char lab[160];
  unit_label(lab, sizeof lab, METRICS[m].label, METRICS[m].unit);
  if (!n) {
    fputs("<p class=\"muted\">", f);
    put(f, lab);
    fputs(": no run has it.</p>\n", f);
    return;
  }
  int bins = (int)ceil(sqrt((double)n));
  bins = bins < 5 ? 5 : bins > 30 ? 30 : bins;
  if (!(hi > lo)) bins = 1;
  int count[30] = {0}, top = 0;
  double w = bins > 1 ? (hi - lo) / bins : 1.0;
  json_array_foreach(runs, i, r) {
    double x = metric(r, METRICS[m].key);
    if (!isfinite(x)) continue;
    int b = bins > 1 ? (int)((x - lo) / w) : 0;
    if (b >= bins) b = bins - 1;
    if (++count[b] > top) top = count[b];
  }
  rpt_frame_t fr = {lo, bins > 1 ? hi : lo + 1.0, 0.0, (double)top, 0};
  if (bins == 1) fr.x0 = lo - 0.5, fr.x1 = lo + 0.5;
  double y1 = fr.y1;
  rpt_svg_pad(&fr);
  fr.y0 = 0.0;
  fr.y1 = y1 * 1.1;
  char title[256];
  snprintf(title, sizeof title, "%s: %zu of %zu runs", lab, n, nr);
  svg_open(f, title, lab, "runs", &fr);
  for (int b = 0; b < bins; b++) {
    double x0 = bins > 1 ? lo + b * w : fr.x0 + 0.25, x1 = bins > 1 ? x0 + w : fr.x1 - 0.25;
    double px0 = rpt_svg_px(&fr, x0), px1 = rpt_svg_px(&fr, x1), py = rpt_svg_py(&fr, count[b]);
    double py0 = rpt_svg_py(&fr, 0.0);
    fprintf(f,
            "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"#5b8fc9\" "
            "stroke=\"#fff\"><title>%g .. %g: %d run(s)</title></rect>\n",
            px0, py, px1 - px0 > 1 ? px1 - px0 : 1, py0 - py, x0, x1, count[b]);
  }
  fputs("</svg>\n", f);
}

/* Metric m against dispersed parameter p: a point per run, its verdict's colour. */
static void scatter(FILE *f, json_t *runs, int m, size_t p, const char *key) {
  rpt_frame_t fr = {INFINITY, -INFINITY, INFINITY, -INFINITY, 0};
  size_t i, n = 0;
  json_t *r;
  json_array_foreach(runs, i, r) {
    double x = param_si(r, p), y = metric(r, METRICS[m].key);
    if (!isfinite(x) || !isfinite(y)) continue;
    fr.x0 = fmin(fr.x0, x), fr.x1 = fmax(fr.x1, x), fr.y0 = fmin(fr.y0, y), fr.y1 = fmax(fr.y1, y);
    n++;
  }
  if (!n) return;
  if (!(fr.x1 > fr.x0)) fr.x0 -= 0.5, fr.x1 += 0.5;
  rpt_svg_pad(&fr);
  char lab[160], title[400], xl[200];
  unit_label(lab, sizeof lab, METRICS[m].label, METRICS[m].unit);
  snprintf(title, sizeof title, "%s against %s", lab, key);
  snprintf(xl, sizeof xl, "%s (SI)", key);
  svg_open(f, title, xl, lab, &fr);
  json_array_foreach(runs, i, r) {
    double x = param_si(r, p), y = metric(r, METRICS[m].key);
    if (!isfinite(x) || !isfinite(y)) continue;
    fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\"><title>", rpt_svg_px(&fr, x),
            rpt_svg_py(&fr, y), verdict_color(str(r, "verdict")));
    put(f, str(r, "id"));
    fprintf(f, ": %g, %g</title></circle>\n", x, y);
  }
  fprintf(f,
          "<text x=\"%d\" y=\"16\" font-size=\"10\" text-anchor=\"end\"><tspan fill=\"%s\">"
          "&#9679; pass</tspan> <tspan fill=\"%s\">&#9679; fail</tspan> <tspan fill=\"%s\">"
          "&#9679; error</tspan></text>\n</svg>\n",
          RPT_SVG_W - RPT_SVG_MR, COLOR_PASS, COLOR_FAIL, COLOR_ERROR);
}

static int by_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The worst run by each metric. */
static int worst_runs(FILE *f, json_t *runs) {
  size_t nr = json_array_size(runs), i;
  double *vals = malloc(sizeof(double) * (nr ? nr : 1));
  if (!vals) return RPT_ENOMEM;
  fputs("<h2>Worst runs</h2>\n<table><tr><th>run</th><th>verdict</th><th>by</th>"
        "<th>parameters</th><th>reproduce</th></tr>\n",
        f);
  for (int m = 0; m < N_METRICS; m++) {
    size_t n = 0;
    json_t *r;
    json_array_foreach(runs, i, r) {
      double x = metric(r, METRICS[m].key);
      if (isfinite(x)) vals[n++] = x;
    }
    if (!n) continue;
    qsort(vals, n, sizeof vals[0], by_double);
    double med = vals[n / 2], best = -INFINITY;
    json_t *worst = NULL;
    json_array_foreach(runs, i, r) {
      double x = metric(r, METRICS[m].key);
      if (!isfinite(x)) continue;
      double score = METRICS[m].worse ? METRICS[m].worse * x : fabs(x - med);
      if (score > best) best = score, worst = r;
    }
    char by[200];
    snprintf(by, sizeof by, "%s %g %s (median %g): ", METRICS[m].label,
             metric(worst, METRICS[m].key), METRICS[m].unit, med);
    run_row(f, worst, by);
  }
  fputs("</table>\n", f);
  free(vals);
  return 0;
}

int rpt_write_campaign_html(FILE *f, const char *path, char *err, size_t errlen) {
  if (err && errlen) err[0] = '\0';
  if (!f || !path) return RPT_EINVAL;
  int rc = 0;
  json_t *j = load(path, &rc, err, errlen);
  if (!j) return rc;
  json_t *camp = json_object_get(j, "campaign"), *runs = json_object_get(j, "runs");
  header(f, camp, json_object_get(j, "totals"));
  failing_runs(f, runs);
  fputs("<h2>Pass rates</h2>\n", f);
  json_t *pr = json_object_get(j, "pass_rates");
  rates(f, json_object_get(pr, "scenarios"), "scenario");
  rates(f, json_object_get(pr, "checks"), "check");
  fputs("<h2>Distributions</h2>\n", f);
  for (int m = 0; m < N_METRICS; m++)
    histogram(f, runs, m);
  fputs("<h2>Metrics against the dispersed parameters</h2>\n", f);
  size_t p, shown = 0;
  json_t *par;
  json_array_foreach(json_object_get(camp, "parameters"), p, par) {
    if (!strcmp(str(par, "kind"), "grid")) continue;
    for (int m = 0; m < N_METRICS; m++)
      scatter(f, runs, m, p, str(par, "key"));
    shown++;
  }
  if (!shown) fputs("<p class=\"muted\">No dispersed parameter.</p>\n", f);
  rc = worst_runs(f, runs);
  fputs("</body>\n</html>\n", f);
  json_decref(j);
  if (rc) return rc;
  if (fflush(f) != 0 || ferror(f)) {
    set_err(err, errlen, path, "writing its report failed");
    return RPT_EIO;
  }
  return 0;
}
