/* The comparison of two runs as one self-contained HTML page: the verdict,
 * the metric and check tables, and per signal A and B overlaid. */
#include <math.h>
#include <string.h>

#include "hug/rpt_compare.h"
#include "svg.h"
#include "xml.h"

#define COLOR_A "#1f5fa8"
#define COLOR_B "#d35400"

static void range_of(const rpt_run_t *r, int ic, rpt_frame_t *fr) {
  int it = rpt_column(r, "t_s");
  for (size_t i = 0; i < r->n_rows; i++) {
    double t = rpt_tval(r, it, i), v = r->data[i * r->n_cols + (size_t)ic];
    if (!isfinite(t) || !isfinite(v)) continue;
    fr->x0 = fmin(fr->x0, t), fr->x1 = fmax(fr->x1, t);
    fr->y0 = fmin(fr->y0, v), fr->y1 = fmax(fr->y1, v);
  }
}

static void write_overlay(FILE *f, const rpt_cmp_signal_t *g, const rpt_run_t *a,
                          const rpt_run_t *b) {
  rpt_frame_t fr = {INFINITY, -INFINITY, INFINITY, -INFINITY, 0};
  const char *col = a->cols[g->col_a];
  fr.invert = !strcmp(col, "depth_m");
  range_of(a, g->col_a, &fr);
  range_of(b, g->col_b, &fr);
  if (!isfinite(fr.x0) || !isfinite(fr.y0)) {
    fputs("<p class=\"muted\">", f);
    rpt_xml_put(f, g->name, 256, 0);
    fputs(": no values to plot.</p>\n", f);
    return;
  }
  rpt_svg_pad(&fr);
  fprintf(f, "<svg class=\"plot\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" role=\"img\">\n",
          RPT_SVG_W, RPT_SVG_H, RPT_SVG_W, RPT_SVG_H);
  fputs("<title>", f);
  rpt_xml_put(f, col, 256, 0);
  fputs(": A and B</title>\n", f);
  fprintf(f, "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"#fff\" stroke=\"#999\"/>\n",
          RPT_SVG_ML, RPT_SVG_MT, RPT_SVG_W - RPT_SVG_ML - RPT_SVG_MR,
          RPT_SVG_H - RPT_SVG_MT - RPT_SVG_MB);
  rpt_svg_grid(f, &fr);
  rpt_svg_line(f, a, rpt_column(a, "t_s"), g->col_a, COLOR_A, 0, &fr);
  rpt_svg_line(f, b, rpt_column(b, "t_s"), g->col_b, COLOR_B, 1, &fr);
  fprintf(f, "<text x=\"%d\" y=\"16\" font-size=\"13\" font-weight=\"bold\">", RPT_SVG_ML);
  rpt_xml_put(f, col, 256, 0);
  fputs("</text>\n", f);
  fprintf(f, "<text x=\"%d\" y=\"%d\" font-size=\"10\" text-anchor=\"end\">t (s)</text>\n",
          RPT_SVG_W - RPT_SVG_MR, RPT_SVG_H - 4);
  fprintf(f, "<text x=\"%d\" y=\"16\" font-size=\"11\" text-anchor=\"end\" fill=\"%s\">A: ",
          RPT_SVG_W - RPT_SVG_MR - 170, COLOR_A);
  rpt_xml_put(f, rpt_run_name(a), 40, 0);
  fprintf(f,
          "</text>\n<text x=\"%d\" y=\"16\" font-size=\"11\" text-anchor=\"end\" "
          "fill=\"%s\">B (dashed): ",
          RPT_SVG_W - RPT_SVG_MR, COLOR_B);
  rpt_xml_put(f, rpt_run_name(b), 40, 0);
  fputs("</text>\n</svg>\n", f);
}

static void num_td(FILE *f, int has, double v) {
  if (has && isfinite(v))
    fprintf(f, "<td>%.6g</td>", v);
  else
    fputs("<td class=\"muted\">none</td>", f);
}

static const char *row_class(rpt_cmp_state_t s) {
  return s == RPT_CMP_EQUAL ? "pass" : s == RPT_CMP_WITHIN ? "within" : "fail";
}

static void write_tables(FILE *f, const rpt_cmp_t *c) {
  fputs("<h2>Metrics</h2>\n<table><tr><th>metric</th><th>unit</th><th>A</th><th>B</th>"
        "<th>B &#8722; A</th><th>tolerance</th><th>state</th></tr>\n",
        f);
  for (size_t i = 0; i < c->n_rows; i++) {
    const rpt_cmp_row_t *w = &c->rows[i];
    fputs("<tr><td>", f);
    rpt_xml_put(f, w->name, 256, 0);
    fputs("</td><td>", f);
    rpt_xml_put(f, w->unit, 64, 0);
    fputs("</td>", f);
    num_td(f, w->has_a, w->a);
    num_td(f, w->has_b, w->b);
    num_td(f, w->has_a && w->has_b, w->delta);
    if (!w->has_tol)
      fputs("<td class=\"muted\">not judged</td>", f);
    else if (w->tol.is_rel)
      fprintf(f, "<td>%g %% (%.6g)</td>", w->tol.value * 100.0, w->allowed);
    else
      fprintf(f, "<td>%g</td>", w->tol.value);
    fprintf(f, "<td class=\"%s\">%s</td></tr>\n", row_class(w->state),
            w->judged || w->state != RPT_CMP_DIFFERS ? rpt_cmp_state_name(w->state) : "differs");
  }
  fputs("</table>\n<h2>Checks</h2>\n", f);
  if (c->n_checks == 0) {
    fputs("<p class=\"muted\">No checks in either run.</p>\n", f);
    return;
  }
  fputs("<table><tr><th>check</th><th>A</th><th>B</th><th>state</th></tr>\n", f);
  for (size_t i = 0; i < c->n_checks; i++) {
    const rpt_cmp_check_t *x = &c->checks[i];
    fputs("<tr><td>", f);
    rpt_xml_put(f, x->id, 256, 0);
    fprintf(f, "</td><td>%s</td><td>%s</td><td class=\"%s\">%s</td></tr>\n",
            x->has_a ? rpt_verdict_name(x->a) : "(absent)",
            x->has_b ? rpt_verdict_name(x->b) : "(absent)", row_class(x->state),
            rpt_cmp_state_name(x->state));
  }
  fputs("</table>\n", f);
}

int rpt_write_compare_html(FILE *f, const rpt_cmp_t *c, const rpt_run_t *a, const rpt_run_t *b) {
  if (!f || !c || !a || !b) return RPT_EINVAL;
  fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n"
        "<title>hugbench comparison</title>\n<style>",
        f);
  fputs(rpt_html_css, f);
  fputs(".within{background:#fcf3cf}</style>\n</head>\n<body>\n<h1>hugbench comparison</h1>\n", f);
  const rpt_run_t *runs[2] = {a, b};
  fputs("<table><tr><th></th><th>scenario</th><th>run directory</th><th>seed</th>"
        "<th>git</th></tr>\n",
        f);
  for (int i = 0; i < 2; i++) {
    fprintf(f, "<tr><td style=\"color:%s\"><b>%c</b></td><td>", i ? COLOR_B : COLOR_A,
            i ? 'B' : 'A');
    rpt_xml_put(f, rpt_run_name(runs[i]), 256, 0);
    fputs("</td><td>", f);
    rpt_xml_put(f, runs[i]->dir, 1024, 0);
    fputs("</td><td>", f);
    rpt_xml_put(f, runs[i]->seed, 64, 0);
    fputs("</td><td>", f);
    rpt_xml_put(f, runs[i]->git_revision, 64, 0);
    fputs("</td></tr>\n", f);
  }
  fprintf(f, "</table>\n<p><b>Verdict:</b> <span class=\"badge %s\">%s</span>",
          row_class(c->verdict), rpt_cmp_state_name(c->verdict));
  if (c->n_out) {
    fputs(" &#8212; out of tolerance: ", f);
    rpt_xml_put(f, c->out_names, RPT_MAX_TEXT, 0);
  }
  fputs("</p>\n", f);
  write_tables(f, c);
  fputs("<h2>Signals</h2>\n<p class=\"muted\">A solid, B dashed; the differences are taken at "
        "the sample times of the sparser run over the time both cover, the other run "
        "interpolated linearly.</p>\n",
        f);
  for (size_t i = 0; i < c->n_signals; i++)
    write_overlay(f, &c->signals[i], a, b);
  fputs("</body>\n</html>\n", f);
  if (fflush(f) != 0 || ferror(f)) return RPT_EIO;
  return 0;
}
