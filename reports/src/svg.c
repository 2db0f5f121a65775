/* The frame of one SVG time plot (svg.h). */
#include <math.h>

#include "svg.h"

enum {
  W = RPT_SVG_W,
  H = RPT_SVG_H,
  ML = RPT_SVG_ML,
  MR = RPT_SVG_MR,
  MT = RPT_SVG_MT,
  MB = RPT_SVG_MB
};

double rpt_svg_px(const rpt_frame_t *fr, double x) {
  return ML + (x - fr->x0) / (fr->x1 - fr->x0) * (W - ML - MR);
}

double rpt_svg_py(const rpt_frame_t *fr, double y) {
  double u = (y - fr->y0) / (fr->y1 - fr->y0);
  if (fr->invert) u = 1.0 - u;
  return H - MB - u * (H - MT - MB);
}

double rpt_clampd(double v, double lo, double hi) {
  return v < lo ? lo : v > hi ? hi : v;
}

static double nice_step(double span) {
  double raw = span / 5.0, mag = pow(10.0, floor(log10(raw))), f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

void rpt_svg_pad(rpt_frame_t *fr) {
  if (fr->x1 <= fr->x0) fr->x1 = fr->x0 + 1.0;
  if (fr->y1 - fr->y0 < 1e-9) {
    double d = fabs(fr->y0) > 1e-9 ? fabs(fr->y0) * 0.1 : 1.0;
    fr->y0 -= d, fr->y1 += d;
  } else {
    double pad = (fr->y1 - fr->y0) * 0.05;
    fr->y0 -= pad, fr->y1 += pad;
  }
}

/* The grid lines and tick labels of one axis (y_axis: the values, else time). */
static void axis(FILE *f, const rpt_frame_t *fr, int y_axis) {
  double left = ML, right = W - MR, top = MT, bot = H - MB;
  double lo = y_axis ? fr->y0 : fr->x0, hi = y_axis ? fr->y1 : fr->x1, st = nice_step(hi - lo);
  for (double v = ceil(lo / st) * st; v <= hi + st * 1e-9; v += st) {
    double p = y_axis ? rpt_svg_py(fr, v) : rpt_svg_px(fr, v);
    if (fabs(v) < st * 1e-9) v = 0.0;
    if (y_axis)
      fprintf(f,
              "<line x1=\"%g\" y1=\"%.1f\" x2=\"%g\" y2=\"%.1f\" stroke=\"#ddd\"/>"
              "<text x=\"%g\" y=\"%.1f\" font-size=\"10\" text-anchor=\"end\">%g</text>\n",
              left, p, right, p, left - 4, p + 3, v);
    else
      fprintf(f,
              "<line x1=\"%.1f\" y1=\"%g\" x2=\"%.1f\" y2=\"%g\" stroke=\"#eee\"/>"
              "<text x=\"%.1f\" y=\"%g\" font-size=\"10\" text-anchor=\"middle\">%g</text>\n",
              p, top, p, bot, p, bot + 13, v);
  }
}

void rpt_svg_grid(FILE *f, const rpt_frame_t *fr) {
  axis(f, fr, 1);
  axis(f, fr, 0);
}
