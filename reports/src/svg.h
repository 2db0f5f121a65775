/* Private: the frame of one SVG time plot (axes, scaling, grid), shared by
 * the run report and the comparison page. */
#ifndef RPT_SVG_PRIV_H
#define RPT_SVG_PRIV_H

#include <stdio.h>

#include "hug/rpt.h"

enum {
  RPT_SVG_W = 760,
  RPT_SVG_H = 230,
  RPT_SVG_ML = 64,
  RPT_SVG_MR = 12,
  RPT_SVG_MT = 26,
  RPT_SVG_MB = 34
};

typedef struct {
  double x0, x1, y0, y1;
  int invert; /* depth: down is down */
} rpt_frame_t;

/* Pixel position of time x and value y in the plot area. */
double rpt_svg_px(const rpt_frame_t *fr, double x);
double rpt_svg_py(const rpt_frame_t *fr, double y);
double rpt_clampd(double v, double lo, double hi);
/* Widens a degenerate range and pads the y range by 5 %. */
void rpt_svg_pad(rpt_frame_t *fr);
/* Grid lines and tick labels of both axes. */
void rpt_svg_grid(FILE *f, const rpt_frame_t *fr);

/* Time of row `row` (column it; the row number when it < 0). */
double rpt_tval(const rpt_run_t *r, int it, size_t row);
/* One polyline of column ic against column it (html.c), decimated to at most
 * RPT_MAX_PLOT_POINTS points by keeping each bucket's min and max in time
 * order; NaN breaks the line. */
void rpt_svg_line(FILE *f, const rpt_run_t *r, int it, int ic, const char *color, int dashed,
                  const rpt_frame_t *fr);
/* The reports' style sheet (html.c). */
extern const char rpt_html_css[];

#endif
