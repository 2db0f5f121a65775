/* One self-contained HTML file: inline CSS, inline SVG plots, no scripts.
 * The output is well-formed XML too (checked with xmllint in the tests). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "svg.h"
#include "xml.h"

#define TXT_MAX 1024      /* bytes of one table cell from a file */
#define MAX_TIMELINE 1000 /* rows of the events table */

/* ---- SVG plots ---- */

typedef struct {
  const char *col, *label, *color;
  int dashed;
} series_t;

typedef struct {
  const char *title, *unit;
  series_t s[2];
  size_t ns;
  int invert; /* depth: down is down */
} plot_def_t;

static const plot_def_t PLOTS[] = {
    {"Depth", "m", {{"depth_m", "depth", "#1f5fa8", 0}}, 1, 1},
    {"Pitch", "deg", {{"pitch_deg", "pitch", "#1f5fa8", 0}}, 1, 0},
    {"Path angle", "deg", {{"path_angle_deg", "path angle", "#1f5fa8", 0}}, 1, 0},
    {"Speed", "m/s", {{"speed_m_s", "speed", "#1f5fa8", 0}}, 1, 0},
    {"Ballast",
     "cc",
     {{"cmd_ballast_cc", "command", "#c0392b", 1}, {"ballast_cc", "feedback", "#1f5fa8", 0}},
     2,
     0},
    {"Shifter",
     "mm",
     {{"cmd_shifter_mm", "command", "#c0392b", 1}, {"shifter_mm", "feedback", "#1f5fa8", 0}},
     2,
     0},
    {"Thruster",
     "rpm",
     {{"cmd_rpm", "command", "#c0392b", 1}, {"rpm", "feedback", "#1f5fa8", 0}},
     2,
     0},
    /* runs with a bench power supply only (the columns are NaN otherwise) */
    {"Board supply", "V", {{"psu_v", "voltage", "#1f5fa8", 0}}, 1, 0},
    {"Board supply current", "A", {{"psu_a", "current", "#1f5fa8", 0}}, 1, 0},
};
#define N_PLOTS (sizeof PLOTS / sizeof PLOTS[0])

#define W RPT_SVG_W
#define H RPT_SVG_H
#define ML RPT_SVG_ML
#define MR RPT_SVG_MR
#define MT RPT_SVG_MT
#define MB RPT_SVG_MB
typedef rpt_frame_t frame_t;
#define px rpt_svg_px
#define py rpt_svg_py
#define clampd rpt_clampd

double rpt_tval(const rpt_run_t *r, int it, size_t row) {
  return it >= 0 ? r->data[row * r->n_cols + (size_t)it] : (double)row;
}

static int check_on_plot(const rpt_check_t *k, const plot_def_t *p) {
  for (size_t i = 0; i < p->ns; i++)
    if (!strcmp(k->signal, p->s[i].col)) return 1;
  return 0;
}

/* One polyline, decimated to at most RPT_MAX_PLOT_POINTS points by keeping
 * each bucket's min and max in time order; NaN breaks the line. */
void rpt_svg_line(FILE *f, const rpt_run_t *r, int it, int ic, const char *color, int dashed,
                  const frame_t *fr) {
  size_t n = r->n_rows, nb = RPT_MAX_PLOT_POINTS / 2;
  size_t per = n <= RPT_MAX_PLOT_POINTS ? 1 : (n + nb - 1) / nb;
  fprintf(f, "<path fill=\"none\" stroke=\"%s\" stroke-width=\"1.4\"%s d=\"", color,
          dashed ? " stroke-dasharray=\"5 3\"" : "");
  int pen = 0;
  for (size_t b = 0; b < n; b += per) {
    size_t e = b + per < n ? b + per : n, imin = n, imax = n;
    for (size_t i = b; i < e; i++) {
      double v = r->data[i * r->n_cols + (size_t)ic];
      if (!isfinite(v) || !isfinite(rpt_tval(r, it, i))) {
        if (per == 1) pen = 0;
        continue;
      }
      if (imin == n || v < r->data[imin * r->n_cols + (size_t)ic]) imin = i;
      if (imax == n || v > r->data[imax * r->n_cols + (size_t)ic]) imax = i;
    }
    if (imin == n) {
      pen = 0;
      continue;
    }
    size_t pts[2] = {imin < imax ? imin : imax, imin < imax ? imax : imin};
    size_t np = imin == imax ? 1 : 2;
    for (size_t j = 0; j < np; j++) {
      double v = r->data[pts[j] * r->n_cols + (size_t)ic];
      fprintf(f, "%c%.1f %.1f ", pen ? 'L' : 'M', px(fr, rpt_tval(r, it, pts[j])), py(fr, v));
      pen = 1;
    }
  }
  fputs("\"/>\n", f);
}

/* Returns 1 if a plot was written (it has at least one of its columns). */
static int write_plot(FILE *f, const rpt_run_t *r, const plot_def_t *p) {
  int it = rpt_column(r, "t_s"), ic[2] = {-1, -1};
  int any = 0;
  for (size_t i = 0; i < p->ns; i++) {
    ic[i] = rpt_column(r, p->s[i].col);
    if (ic[i] >= 0) any = 1;
  }
  if (!any || r->n_rows == 0) return 0;

  frame_t fr = {INFINITY, -INFINITY, INFINITY, -INFINITY, p->invert};
  for (size_t row = 0; row < r->n_rows; row++) {
    double t = rpt_tval(r, it, row);
    if (!isfinite(t)) continue;
    fr.x0 = fmin(fr.x0, t);
    fr.x1 = fmax(fr.x1, t);
    for (size_t i = 0; i < p->ns; i++) {
      if (ic[i] < 0) continue;
      double v = r->data[row * r->n_cols + (size_t)ic[i]];
      if (!isfinite(v)) continue;
      fr.y0 = fmin(fr.y0, v);
      fr.y1 = fmax(fr.y1, v);
    }
  }
  if (!isfinite(fr.x0) || !isfinite(fr.y0)) return 0; /* no value to plot */
  /* a check's band widens the range, but not beyond half the data's span more */
  double span = fr.y1 - fr.y0, lim = span > 0 ? span * 0.5 : 1.0;
  double dy0 = fr.y0, dy1 = fr.y1;
  for (size_t k = 0; k < r->n_checks; k++) {
    const rpt_check_t *ck = &r->checks[k];
    if (!ck->has_band || !check_on_plot(ck, p)) continue;
    for (int j = 0; j < 2; j++) {
      double b = ck->band[j];
      if (!isfinite(b)) continue;
      if (b < fr.y0) fr.y0 = fmax(b, dy0 - lim);
      if (b > fr.y1) fr.y1 = fmin(b, dy1 + lim);
    }
  }
  rpt_svg_pad(&fr);
  double top = MT, bot = H - MB, left = ML, right = W - MR;

  fprintf(f, "<svg class=\"plot\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" role=\"img\">\n",
          W, H, W, H);
  fprintf(f, "<title>%s (%s)</title>\n", p->title, p->unit);
  fprintf(f, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"#fff\" stroke=\"#999\"/>\n",
          left, top, right - left, bot - top);
  /* fault windows */
  for (size_t i = 0; i < r->n_faults; i++) {
    const rpt_fault_t *ft = &r->faults[i];
    double a = clampd(px(&fr, ft->start_s), left, right);
    double b = clampd(px(&fr, isnan(ft->end_s) ? fr.x1 : ft->end_s), left, right);
    if (b - a < 1.0) b = a + 1.0;
    fprintf(f,
            "<rect class=\"fault\" x=\"%.1f\" y=\"%g\" width=\"%.1f\" height=\"%g\" "
            "fill=\"#f5b7b1\" fill-opacity=\"0.45\"><title>fault ",
            a, top, b - a, bot - top);
    rpt_xml_put(f, ft->name, TXT_MAX, 0);
    fputs("</title></rect>\n", f);
    fprintf(f, "<text x=\"%.1f\" y=\"%g\" font-size=\"10\" fill=\"#a93226\">", a + 2, top + 10);
    rpt_xml_put(f, ft->name, 40, 0);
    fputs("</text>\n", f);
  }
  /* check bands and decision times */
  for (size_t k = 0; k < r->n_checks; k++) {
    const rpt_check_t *ck = &r->checks[k];
    if (!check_on_plot(ck, p)) continue;
    const char *col = ck->verdict == RPT_PASS   ? "#1e8449"
                      : ck->verdict == RPT_FAIL ? "#c0392b"
                                                : "#b9770e";
    if (ck->has_band) {
      double a = left, b = right;
      if (ck->has_window) {
        a = clampd(px(&fr, ck->window[0]), left, right);
        b = clampd(px(&fr, ck->window[1]), left, right);
      }
      double y_a = clampd(py(&fr, ck->band[0]), top, bot),
             y_b = clampd(py(&fr, ck->band[1]), top, bot);
      double ylo = fmin(y_a, y_b), yhi = fmax(y_a, y_b);
      fprintf(f,
              "<rect class=\"band\" x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" "
              "fill=\"%s\" fill-opacity=\"0.12\" stroke=\"%s\" stroke-dasharray=\"2 2\"><title>",
              a, ylo, fmax(b - a, 1.0), fmax(yhi - ylo, 1.0), col, col);
      rpt_xml_put(f, ck->id, TXT_MAX, 0);
      fprintf(f, ": band [%g, %g]</title></rect>\n", ck->band[0], ck->band[1]);
    } else if (ck->has_window) {
      double a = clampd(px(&fr, ck->window[0]), left, right),
             b = clampd(px(&fr, ck->window[1]), left, right);
      fprintf(
          f,
          "<rect class=\"window\" x=\"%.1f\" y=\"%g\" width=\"%.1f\" height=\"%g\" fill=\"none\" "
          "stroke=\"%s\" stroke-dasharray=\"2 2\"/>\n",
          a, top, fmax(b - a, 1.0), bot - top, col);
    }
    if (ck->has_t && isfinite(ck->t_s)) {
      double x = clampd(px(&fr, ck->t_s), left, right);
      fprintf(f,
              "<line x1=\"%.1f\" y1=\"%g\" x2=\"%.1f\" y2=\"%g\" stroke=\"%s\" "
              "stroke-width=\"1.5\"><title>",
              x, top, x, bot, col);
      rpt_xml_put(f, ck->id, TXT_MAX, 0);
      fprintf(f, ": %s at %.3f s</title></line>\n", rpt_verdict_name(ck->verdict), ck->t_s);
    }
  }
  rpt_svg_grid(f, &fr);
  /* data */
  for (size_t i = 0; i < p->ns; i++)
    if (ic[i] >= 0) rpt_svg_line(f, r, it, ic[i], p->s[i].color, p->s[i].dashed, &fr);
  /* labels and legend */
  fprintf(f, "<text x=\"%g\" y=\"16\" font-size=\"13\" font-weight=\"bold\">%s (%s)</text>\n", left,
          p->title, p->unit);
  fprintf(f, "<text x=\"%g\" y=\"%d\" font-size=\"10\" text-anchor=\"end\">t (s)</text>\n", right,
          H - 4);
  double lx = right - 10;
  for (size_t i = p->ns; i-- > 0;) {
    const series_t *s = &p->s[i];
    fprintf(
        f,
        "<text x=\"%.0f\" y=\"16\" font-size=\"11\" text-anchor=\"end\" fill=\"%s\">%s%s</text>\n",
        lx, s->color, s->label, ic[i] >= 0 ? "" : " (no data)");
    lx -= 110;
  }
  fputs("</svg>\n", f);
  return 1;
}

/* ---- HTML ---- */

const char rpt_html_css[] =
    "body{font-family:system-ui,sans-serif;margin:1.5em;color:#222;max-width:70em}"
    "h1{font-size:1.6em}h2{border-top:2px solid #888;padding-top:.6em;margin-top:2em}"
    "table{border-collapse:collapse;margin:.5em 0}"
    "td,th{border:1px solid #bbb;padding:.2em .5em;text-align:left;vertical-align:top;"
    "font-size:.9em;word-break:break-word}"
    "th{background:#eee}pre{background:#f6f6f6;padding:.6em;white-space:pre-wrap;font-size:.85em}"
    ".pass{background:#d5f5e3}.fail{background:#fadbd8}.error,.not_evaluated{background:#fdebd0}"
    ".badge{padding:.1em .5em;border-radius:.3em;font-size:.8em}"
    "svg.plot{display:block;margin:.6em 0;border:1px solid #ddd}"
    ".fault-row{background:#fdedec}.muted{color:#777}";

static const char *vclass(rpt_verdict_t v) {
  return rpt_verdict_name(v);
}

static const char *outcome_label(const rpt_run_t *r) {
  rpt_verdict_t o = rpt_run_outcome(r);
  if (o == RPT_PASS) return r->expected_to_fail ? "PASS (failed as expected)" : "PASS";
  if (o == RPT_FAIL) return r->expected_to_fail ? "FAIL (expected to fail, passed)" : "FAIL";
  return r->not_run ? "NOT RUN" : r->aborted ? "ERROR (aborted)" : "ERROR";
}

static void td(FILE *f, const char *s, size_t max) {
  fputs("<td>", f);
  rpt_xml_put(f, s, max, 0);
  fputs("</td>", f);
}

static void write_reqs(FILE *f, const rpt_run_t *r) {
  for (size_t i = 0; i < r->n_requirements; i++) {
    if (i) fputs(", ", f);
    rpt_xml_put(f, r->requirements[i], 128, 0);
  }
}

typedef struct {
  double t;
  int fault; /* 1 fault start, 2 fault end, 0 event */
  size_t i;
} tl_t;

static int tl_cmp(const void *a, const void *b) {
  const tl_t *x = a, *y = b;
  if (x->t < y->t) return -1;
  if (x->t > y->t) return 1;
  return x->i < y->i ? -1 : x->i > y->i;
}

static void write_timeline(FILE *f, const rpt_run_t *r) {
  size_t n = r->n_events + 2 * r->n_faults;
  fputs("<h3>Timeline</h3>\n", f);
  if (n == 0) {
    fputs("<p class=\"muted\">No events.</p>\n", f);
    return;
  }
  tl_t *tl = malloc(n * sizeof *tl);
  if (!tl) {
    fputs("<p>(out of memory)</p>\n", f);
    return;
  }
  size_t k = 0;
  for (size_t i = 0; i < r->n_events; i++)
    tl[k++] = (tl_t){r->events[i].t_s, 0, i};
  for (size_t i = 0; i < r->n_faults; i++) {
    tl[k++] = (tl_t){r->faults[i].start_s, 1, i};
    if (!isnan(r->faults[i].end_s)) tl[k++] = (tl_t){r->faults[i].end_s, 2, i};
  }
  qsort(tl, k, sizeof *tl, tl_cmp);
  fputs("<table><tr><th>t (s)</th><th>event</th><th>details</th></tr>\n", f);
  for (size_t j = 0; j < k && j < MAX_TIMELINE; j++) {
    if (tl[j].fault) {
      const rpt_fault_t *ft = &r->faults[tl[j].i];
      fprintf(f, "<tr class=\"fault-row\"><td>%.3f</td><td>fault %s</td><td>", tl[j].t,
              tl[j].fault == 1 ? "start" : "end");
      rpt_xml_put(f, ft->name, TXT_MAX, 0);
      if (tl[j].fault == 1 && isnan(ft->end_s))
        fputs(" (active to the end)", f);
      else if (tl[j].fault == 1)
        fprintf(f, " (until %.3f s)", ft->end_s);
      fputs("</td></tr>\n", f);
    } else {
      const rpt_event_t *e = &r->events[tl[j].i];
      fprintf(f, "<tr><td>%.3f</td>", e->t_s);
      td(f, e->event, 128);
      if (!strcmp(e->event, "check") && e->label) { /* a verdict as it fell */
        fputs("<td>", f);
        rpt_xml_put(f, e->label, TXT_MAX, 0);
        fprintf(f, ": %s</td></tr>\n", e->b == 1 ? "pass" : e->b == 0 ? "FAIL" : "not evaluated");
        continue;
      }
      fprintf(f, "<td>a=%ld b=%ld", e->a, e->b);
      if (e->label) {
        fputs(" ", f);
        rpt_xml_put(f, e->label, TXT_MAX, 0);
      }
      fputs("</td></tr>\n", f);
    }
  }
  fputs("</table>\n", f);
  if (k > MAX_TIMELINE)
    fprintf(f, "<p class=\"muted\">%zu more rows not shown.</p>\n", k - MAX_TIMELINE);
  free(tl);
}

static void write_checks(FILE *f, const rpt_run_t *r) {
  fputs("<h3>Checks</h3>\n", f);
  if (r->n_checks == 0) {
    fputs("<p class=\"muted\">No checks (no verdicts.json, or it lists none).</p>\n", f);
    return;
  }
  fputs("<table><tr><th>id</th><th>description</th><th>kind</th><th>signal</th><th>expected</th>"
        "<th>actual</th><th>t (s)</th><th>first out of the band (s)</th><th>band</th>"
        "<th>window (s)</th><th>verdict</th></tr>\n",
        f);
  for (size_t i = 0; i < r->n_checks; i++) {
    const rpt_check_t *k = &r->checks[i];
    fputs("<tr>", f);
    td(f, k->id, 256);
    td(f, k->description, TXT_MAX);
    td(f, k->kind, 64);
    td(f, k->signal, 128);
    td(f, k->expected, TXT_MAX);
    td(f, k->actual, TXT_MAX);
    if (k->has_t)
      fprintf(f, "<td>%.3f</td>", k->t_s);
    else
      fputs("<td></td>", f);
    if (k->has_first)
      fprintf(f, "<td>%.3f (%g)</td>", k->first_t_s, k->first_value);
    else
      fputs("<td></td>", f);
    if (k->has_band)
      fprintf(f, "<td>[%g, %g]</td>", k->band[0], k->band[1]);
    else
      fputs("<td></td>", f);
    if (k->has_window)
      fprintf(f, "<td>[%g, %g]</td>", k->window[0], k->window[1]);
    else
      fputs("<td></td>", f);
    fprintf(f, "<td class=\"%s\">%s%s</td></tr>\n", vclass(k->verdict),
            rpt_verdict_name(k->verdict),
            k->verdict == RPT_FAIL && r->expected_to_fail ? " (expected)" : "");
  }
  fputs("</table>\n", f);
}

static void write_run(FILE *f, const rpt_run_t *r, size_t idx) {
  rpt_verdict_t o = rpt_run_outcome(r);
  fprintf(f, "<section id=\"run-%zu\">\n<h2>", idx + 1);
  rpt_xml_put(f, rpt_run_name(r), 256, 0);
  if (r->scenario_title[0]) {
    fputs(" \xE2\x80\x94 ", f);
    rpt_xml_put(f, r->scenario_title, 256, 0);
  }
  fprintf(f, " <span class=\"badge %s\">%s</span></h2>\n", vclass(o), outcome_label(r));
  fputs("<p><b>Requirements:</b> ", f);
  if (r->n_requirements)
    write_reqs(f, r);
  else
    fputs("<span class=\"muted\">none listed</span>", f);
  fputs("</p>\n<p><b>Loop latency:</b> ", f);
  if (r->has_loop)
    fprintf(f, "p50 %.1f &#181;s, p99 %.1f &#181;s, max %.1f &#181;s, overruns %lld",
            r->loop_p50_us, r->loop_p99_us, r->loop_max_us, r->loop_overruns);
  else
    fputs("<span class=\"muted\">not recorded</span>", f);
  fputs("</p>\n", f);
  char *sum = rpt_summary_text(r);
  fputs("<pre>", f);
  if (sum) rpt_xml_put(f, sum, 16 * RPT_MAX_TEXT, 0);
  free(sum);
  fputs("</pre>\n", f);
  write_timeline(f, r);
  write_checks(f, r);
  fputs("<h3>Plots</h3>\n", f);
  int plotted = 0;
  for (size_t i = 0; i < N_PLOTS; i++)
    plotted += write_plot(f, r, &PLOTS[i]);
  if (!plotted) fputs("<p class=\"muted\">No telemetry to plot.</p>\n", f);
  if (r->n_faults)
    fputs("<p class=\"muted\">Shaded red: fault windows. Dashed boxes: check bands "
          "(green pass, red fail, amber error); vertical lines: when a check decided.</p>\n",
          f);
  fputs("</section>\n", f);
}

int rpt_write_html(FILE *f, const rpt_run_t *runs, size_t n) {
  if (!f || (!runs && n)) return RPT_EINVAL;
  size_t cnt[3] = {0, 0, 0}, not_run = 0;
  for (size_t i = 0; i < n; i++) {
    if (runs[i].not_run) not_run++;
    else cnt[rpt_run_outcome(&runs[i])]++;
  }
  fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n"
        "<title>hugbench report</title>\n<style>",
        f);
  fputs(rpt_html_css, f);
  fputs("</style>\n</head>\n<body>\n<h1>hugbench report</h1>\n", f);
  fprintf(f, "<p>%zu run%s: %zu pass, %zu fail, %zu error", n, n == 1 ? "" : "s",
          cnt[RPT_PASS], cnt[RPT_FAIL], cnt[RPT_ERROR]);
  if (not_run) fprintf(f, ", %zu not run", not_run);
  fputs(".</p>\n", f);
  fputs("<table><tr><th>scenario</th><th>title</th><th>requirements</th><th>checks</th>"
        "<th>not passed</th><th>verdict</th></tr>\n",
        f);
  for (size_t i = 0; i < n; i++) {
    const rpt_run_t *r = &runs[i];
    size_t failed = 0;
    for (size_t k = 0; k < r->n_checks; k++)
      failed += r->checks[k].verdict != RPT_PASS;
    fprintf(f, "<tr><td><a href=\"#run-%zu\">", i + 1);
    rpt_xml_put(f, rpt_run_name(r), 256, 0);
    fputs("</a></td>", f);
    td(f, r->scenario_title, 256);
    fputs("<td>", f);
    write_reqs(f, r);
    fprintf(f, "</td><td>%zu</td><td>%zu</td><td class=\"%s\">%s</td></tr>\n", r->n_checks, failed,
            vclass(rpt_run_outcome(r)), outcome_label(r));
  }
  fputs("</table>\n", f);
  for (size_t i = 0; i < n; i++)
    write_run(f, &runs[i], i);
  fputs("</body>\n</html>\n", f);
  if (fflush(f) != 0 || ferror(f)) return RPT_EIO;
  return 0;
}
