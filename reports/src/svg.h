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

/* One line of a plot: column ic against column ix (or dx[row]), NaN where
 * the mask column im (>= 0) is below mask_min in magnitude. */
typedef struct {
  int ic;           /* the values' column; -1: absent (the legend says "no data") */
  int ix;           /* the x column (t_s); -1: the row number */
  int im;           /* mask column, -1: none */
  double mask_min;  /* |mask| below it: no value drawn */
  const double *dx; /* x per row instead of column ix (NULL: the column) */
  const char *label, *color;
  int dashed;
} rpt_series_t;

#define RPT_PLOT_MAX_SERIES 4
typedef struct {
  const char *title, *unit, *xlabel;
  const char *note; /* a caption under the plot, or NULL */
  int invert;       /* y grows downwards (depth) */
  int time_axis;    /* x is time: fault windows and checks are drawn */
  size_t ns;
  rpt_series_t s[RPT_PLOT_MAX_SERIES];
  const char
      *cols[RPT_PLOT_MAX_SERIES]; /* the series' columns by name (checks on them are drawn) */
} rpt_plot_t;

/* Writes one plot in a <figure class="plot" data-signals="COLUMNS">: its
 * series, the run's fault windows (named), and for each check on one of
 * its columns the band with a text label at the band (id, band, verdict),
 * a named marker when it decided and, if it has one, the first sample out
 * of the band (named, with its time).  Returns 1, or 0 (nothing written)
 * when no series has a value. */
int rpt_plot_write(FILE *f, const rpt_run_t *r, const rpt_plot_t *p);
/* 1 when check k is drawn on plot p (its signal is one of p's columns). */
int rpt_plot_has_check(const rpt_check_t *k, const rpt_plot_t *p);

/* Time of row `row` (column it; the row number when it < 0). */
double rpt_tval(const rpt_run_t *r, int it, size_t row);
/* One polyline of column ic against column it (plot.c), decimated to at most
 * RPT_MAX_PLOT_POINTS points by keeping each bucket's min and max in time
 * order; NaN breaks the line. */
void rpt_svg_line(FILE *f, const rpt_run_t *r, int it, int ic, const char *color, int dashed,
                  const rpt_frame_t *fr);
/* The reports' style sheet (html.c). */
extern const char rpt_html_css[];

#endif
