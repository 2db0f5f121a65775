/* The run report's SVG plots (svg.h): time series of telemetry columns with
 * fault windows, check bands labelled at the band and check markers named in
 * the picture (text elements, not tooltips: they survive print and
 * screenshots), and x-y plots (the trajectory). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "svg.h"
#include "xml.h"

#define W RPT_SVG_W
#define H RPT_SVG_H
#define ML RPT_SVG_ML
#define MR RPT_SVG_MR
#define MT RPT_SVG_MT
#define MB RPT_SVG_MB
#define px rpt_svg_px
#define py rpt_svg_py
#define clampd rpt_clampd

double rpt_tval(const rpt_run_t *r, int it, size_t row) {
  return it >= 0 ? r->data[row * r->n_cols + (size_t)it] : (double)row;
}

/* The value of series s at row i: NaN where masked (a mask column below
 * its minimum, or not a number). */
static double yval(const rpt_run_t *r, const rpt_series_t *s, size_t i) {
  double v = r->data[i * r->n_cols + (size_t)s->ic];
  if (s->im >= 0) {
    double m = r->data[i * r->n_cols + (size_t)s->im];
    if (!(fabs(m) >= s->mask_min)) return NAN;
  }
  return v;
}

static double xval(const rpt_run_t *r, const rpt_series_t *s, size_t i) {
  return s->dx ? s->dx[i] : rpt_tval(r, s->ix, i);
}

/* One polyline, decimated to at most RPT_MAX_PLOT_POINTS points by keeping
 * each bucket's min and max in row order; NaN breaks the line. */
static void series_line(FILE *f, const rpt_run_t *r, const rpt_series_t *s, const rpt_frame_t *fr) {
  size_t n = r->n_rows, nb = RPT_MAX_PLOT_POINTS / 2;
  size_t per = n <= RPT_MAX_PLOT_POINTS ? 1 : (n + nb - 1) / nb;
  fprintf(f, "<path fill=\"none\" stroke=\"%s\" stroke-width=\"1.4\"%s d=\"", s->color,
          s->dashed ? " stroke-dasharray=\"5 3\"" : "");
  int pen = 0;
  for (size_t b = 0; b < n; b += per) {
    size_t e = b + per < n ? b + per : n, imin = n, imax = n;
    double vmin = 0, vmax = 0;
    for (size_t i = b; i < e; i++) {
      double v = yval(r, s, i);
      if (!isfinite(v) || !isfinite(xval(r, s, i))) continue;
      if (imin == n || v < vmin) imin = i, vmin = v;
      if (imax == n || v > vmax) imax = i, vmax = v;
    }
    if (imin == n) { /* nothing in the bucket: a gap */
      pen = 0;
      continue;
    }
    size_t pts[2] = {imin < imax ? imin : imax, imin < imax ? imax : imin};
    size_t np = imin == imax ? 1 : 2;
    for (size_t j = 0; j < np; j++) {
      fprintf(f, "%c%.1f %.1f ", pen ? 'L' : 'M', px(fr, xval(r, s, pts[j])),
              py(fr, yval(r, s, pts[j])));
      pen = 1;
    }
  }
  fputs("\"/>\n", f);
}

void rpt_svg_line(FILE *f, const rpt_run_t *r, int it, int ic, const char *color, int dashed,
                  const rpt_frame_t *fr) {
  rpt_series_t s = {ic, it, -1, 0.0, NULL, "", color, dashed};
  series_line(f, r, &s, fr);
}

/* A colour per band, so that overlapping bands can be told apart; a failed
 * check's is red whatever its place. */
static const char *band_color(const rpt_check_t *k, size_t nth) {
  static const char *const pal[] = {"#1e8449", "#6c3483", "#1f618d",
                                    "#b9770e", "#117864", "#7e5109"};
  if (k->verdict == RPT_FAIL) return "#c0392b";
  if (k->verdict != RPT_PASS) return "#b9770e";
  return pal[nth % (sizeof pal / sizeof pal[0])];
}

int rpt_plot_has_check(const rpt_check_t *k, const rpt_plot_t *p) {
  if (!p->time_axis || !k->signal[0]) return 0;
  for (size_t i = 0; i < p->ns; i++)
    if (p->cols[i] && !strcmp(k->signal, p->cols[i])) return 1;
  return 0;
}
#define check_on rpt_plot_has_check

/* Where a label goes: y moved down a line while it would overlap one
 * already placed (within 160 px to the side). */
typedef struct {
  double x[64], y[64];
  size_t n;
} placed_t;

static double place(placed_t *pl, double x, double y, double bot) {
  for (int again = 1; again;) {
    again = 0;
    for (size_t i = 0; i < pl->n; i++)
      if (fabs(pl->x[i] - x) < 160 && fabs(pl->y[i] - y) < 10.5 && y + 11 < bot) {
        y += 11;
        again = 1;
      }
  }
  if (pl->n < 64) pl->x[pl->n] = x, pl->y[pl->n++] = y;
  return y;
}

/* The data range of the plot's series; 0 when there is nothing to draw. */
static int data_range(const rpt_run_t *r, const rpt_plot_t *p, rpt_frame_t *fr) {
  for (size_t row = 0; row < r->n_rows; row++)
    for (size_t i = 0; i < p->ns; i++) {
      const rpt_series_t *s = &p->s[i];
      if (s->ic < 0) continue;
      double x = xval(r, s, row), v = yval(r, s, row);
      if (!isfinite(x)) continue;
      fr->x0 = fmin(fr->x0, x);
      fr->x1 = fmax(fr->x1, x);
      if (!isfinite(v)) continue;
      fr->y0 = fmin(fr->y0, v);
      fr->y1 = fmax(fr->y1, v);
    }
  return isfinite(fr->x0) && isfinite(fr->y0);
}

/* Bands and markers of the checks on this plot, each named in text. */
static void draw_checks(FILE *f, const rpt_run_t *r, const rpt_plot_t *p, const rpt_frame_t *fr) {
  double top = MT, bot = H - MB, left = ML, right = W - MR;
  size_t nth = 0;
  placed_t bands = {{0}, {0}, 0}, marks = {{0}, {0}, 0};
  for (size_t k = 0; k < r->n_checks; k++) {
    const rpt_check_t *ck = &r->checks[k];
    if (!check_on(ck, p)) continue;
    const char *col = band_color(ck, nth);
    double a = left, b = right;
    if (ck->has_window) {
      a = clampd(px(fr, ck->window[0]), left, right);
      b = clampd(px(fr, ck->window[1]), left, right);
    }
    if (ck->has_band) {
      double y_a = clampd(py(fr, ck->band[0]), top, bot),
             y_b = clampd(py(fr, ck->band[1]), top, bot);
      double ylo = fmin(y_a, y_b), yhi = fmax(y_a, y_b);
      fprintf(f,
              "<rect class=\"band\" data-check=\"%zu\" x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" "
              "height=\"%.1f\" fill=\"%s\" fill-opacity=\"0.10\" stroke=\"%s\" "
              "stroke-dasharray=\"4 2\"/>\n",
              k, a, ylo, fmax(b - a, 1.0), fmax(yhi - ylo, 1.0), col, col);
      /* the label at the band: just above its upper edge on the screen,
       * inside the plot, at the window's start */
      double tx = fmin(a + 3, right - 170);
      double ty = place(&bands, tx, ylo - 3 < top + 9 ? ylo + 10 : ylo - 3, bot);
      if (ty > bot - 2) ty = bot - 2;
      fprintf(f,
              "<text class=\"band-label\" data-check=\"%zu\" x=\"%.1f\" y=\"%.1f\" "
              "font-size=\"10\" fill=\"%s\" stroke=\"#fff\" stroke-width=\"3\" "
              "paint-order=\"stroke\">",
              k, tx, ty, col);
      rpt_xml_put(f, ck->id, 64, 0);
      fprintf(f, " [%g, %g] %s</text>\n", ck->band[0], ck->band[1],
              ck->verdict == RPT_PASS   ? "pass"
              : ck->verdict == RPT_FAIL ? "FAIL"
                                        : "not evaluated");
    } else if (ck->has_window) {
      fprintf(f,
              "<rect class=\"window\" x=\"%.1f\" y=\"%g\" width=\"%.1f\" height=\"%g\" "
              "fill=\"none\" stroke=\"%s\" stroke-dasharray=\"2 2\"/>\n",
              a, top, fmax(b - a, 1.0), bot - top, col);
    }
    if (ck->has_t && isfinite(ck->t_s)) {
      double x = clampd(px(fr, ck->t_s), left, right);
      int flip = x > right - 140; /* the name to the line's left near the right edge */
      double my = bot - 4;
      for (size_t i = 0; i < marks.n; i++) /* stack up from the bottom */
        if (fabs(marks.x[i] - x) < 140 && fabs(marks.y[i] - my) < 9.5) my -= 10, i = (size_t)-1;
      if (marks.n < 64) marks.x[marks.n] = x, marks.y[marks.n++] = my;
      fprintf(f,
              "<line class=\"marker\" x1=\"%.1f\" y1=\"%g\" x2=\"%.1f\" y2=\"%g\" stroke=\"%s\" "
              "stroke-width=\"1.2\" stroke-dasharray=\"1 2\"/>\n",
              x, top, x, bot, col);
      fprintf(f,
              "<text class=\"marker-label\" data-check=\"%zu\" x=\"%.1f\" y=\"%.1f\" "
              "font-size=\"9\" fill=\"%s\" text-anchor=\"%s\" stroke=\"#fff\" stroke-width=\"3\" "
              "paint-order=\"stroke\">",
              k, flip ? x - 3 : x + 3, my, col, flip ? "end" : "start");
      rpt_xml_put(f, ck->id, 64, 0);
      fprintf(f, " @ %.1f s</text>\n", ck->t_s);
    }
    if (ck->has_first && isfinite(ck->first_t_s)) {
      double x = clampd(px(fr, ck->first_t_s), left, right);
      double y = isfinite(ck->first_value) ? clampd(py(fr, ck->first_value), top, bot) : top + 4;
      int flip = x > right - 160;
      fprintf(f,
              "<circle class=\"first-out\" cx=\"%.1f\" cy=\"%.1f\" r=\"4\" fill=\"none\" "
              "stroke=\"#c0392b\" stroke-width=\"2\"/>\n"
              "<text class=\"marker-label\" data-check=\"%zu\" x=\"%.1f\" y=\"%.1f\" "
              "font-size=\"10\" font-weight=\"bold\" fill=\"#c0392b\" text-anchor=\"%s\" "
              "stroke=\"#fff\" stroke-width=\"3\" paint-order=\"stroke\">",
              x, y, k, flip ? x - 7 : x + 7, y + 14 > bot ? y - 7 : y + 14, flip ? "end" : "start");
      rpt_xml_put(f, ck->id, 64, 0);
      fprintf(f, " first out at %.1f s</text>\n", ck->first_t_s);
    }
    nth++;
  }
}

int rpt_plot_write(FILE *f, const rpt_run_t *r, const rpt_plot_t *p) {
  if (r->n_rows == 0 || r->n_cols == 0) return 0;
  int any = 0;
  for (size_t i = 0; i < p->ns; i++)
    any |= p->s[i].ic >= 0;
  if (!any) return 0;
  rpt_frame_t fr = {INFINITY, -INFINITY, INFINITY, -INFINITY, p->invert};
  if (!data_range(r, p, &fr)) return 0;
  /* a check's band widens the range, but not beyond half the data's span more */
  double span = fr.y1 - fr.y0, lim = span > 0 ? span * 0.5 : 1.0;
  double dy0 = fr.y0, dy1 = fr.y1;
  for (size_t k = 0; k < r->n_checks; k++) {
    const rpt_check_t *ck = &r->checks[k];
    if (!ck->has_band || !check_on(ck, p)) continue;
    for (int j = 0; j < 2; j++) {
      double b = ck->band[j];
      if (!isfinite(b)) continue;
      if (b < fr.y0) fr.y0 = fmax(b, dy0 - lim);
      if (b > fr.y1) fr.y1 = fmin(b, dy1 + lim);
    }
  }
  rpt_svg_pad(&fr);
  double top = MT, bot = H - MB, left = ML, right = W - MR;

  fputs("<figure class=\"plot\" data-signals=\"", f);
  for (size_t i = 0, n = 0; i < p->ns; i++)
    if (p->cols[i] && p->s[i].ic >= 0) {
      fputs(n++ ? " " : "", f);
      rpt_xml_put(f, p->cols[i], 64, 1);
    }
  fprintf(f,
          "\">\n<svg class=\"plot\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
          "role=\"img\">\n",
          W, H, W, H);
  fputs("<title>", f);
  rpt_xml_put(f, p->title, 128, 0);
  fputs("</title>\n", f);
  fprintf(f, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"#fff\" stroke=\"#999\"/>\n",
          left, top, right - left, bot - top);
  if (p->time_axis) /* fault windows, named */
    for (size_t i = 0; i < r->n_faults; i++) {
      const rpt_fault_t *ft = &r->faults[i];
      double a = clampd(px(&fr, ft->start_s), left, right);
      double b = clampd(px(&fr, isnan(ft->end_s) ? fr.x1 : ft->end_s), left, right);
      if (b - a < 1.0) b = a + 1.0;
      fprintf(f,
              "<rect class=\"fault\" x=\"%.1f\" y=\"%g\" width=\"%.1f\" height=\"%g\" "
              "fill=\"#f5b7b1\" fill-opacity=\"0.35\"/>\n",
              a, top, b - a, bot - top);
      fprintf(f,
              "<text class=\"fault-label\" x=\"%.1f\" y=\"%g\" font-size=\"10\" fill=\"#a93226\" "
              "text-anchor=\"end\" transform=\"rotate(-90 %.1f %g)\">fault ",
              a + 10, top + 4, a + 10, top + 4);
      rpt_xml_put(f, ft->name, 40, 0);
      fputs("</text>\n", f);
    }
  rpt_svg_grid(f, &fr);
  for (size_t i = 0; i < p->ns; i++)
    if (p->s[i].ic >= 0) series_line(f, r, &p->s[i], &fr);
  if (p->time_axis) draw_checks(f, r, p, &fr);
  /* title, axis names and legend */
  fputs("<text x=\"64\" y=\"16\" font-size=\"13\" font-weight=\"bold\">", f);
  rpt_xml_put(f, p->title, 128, 0);
  if (p->unit[0]) {
    fputs(" (", f);
    rpt_xml_put(f, p->unit, 32, 0);
    fputs(")", f);
  }
  fputs("</text>\n", f);
  fprintf(f, "<text x=\"%g\" y=\"%d\" font-size=\"10\" text-anchor=\"end\">", right, H - 4);
  rpt_xml_put(f, p->xlabel, 64, 0);
  fputs("</text>\n", f);
  double lx = right - 4;
  for (size_t i = p->ns; i-- > 0;) {
    const rpt_series_t *s = &p->s[i];
    fprintf(f, "<text x=\"%.0f\" y=\"16\" font-size=\"11\" text-anchor=\"end\" fill=\"%s\">%s", lx,
            s->color, s->dashed ? "- - " : "\xE2\x80\x94 ");
    rpt_xml_put(f, s->label, 64, 0);
    fprintf(f, "%s</text>\n", s->ic >= 0 ? "" : " (no data)");
    lx -= 8.0 + 6.5 * (double)(strlen(s->label) + (s->ic >= 0 ? 0 : 10) + 2);
  }
  fputs("</svg>\n", f);
  if (p->note && p->note[0]) {
    fputs("<figcaption class=\"muted\">", f);
    rpt_xml_put(f, p->note, 512, 0);
    fputs("</figcaption>\n", f);
  }
  fputs("</figure>\n", f);
  return 1;
}
