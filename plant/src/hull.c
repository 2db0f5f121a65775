/* Myring hull profile (paper eq. 1-2) and its integrals. */
#include <math.h>

#include "plant_internal.h"

static double hull_length(const plant_myring_t *h) {
  return h->a + h->b + h->c - h->a_offset - h->c_offset;
}

/* eq. 2, s metres behind the start of the tail.  The paper prints (xi - l)
 * and d/c^2 in the cubic term, which would not close the tail; Myring's
 * form is used: both powers are of (xi - l_f), the cubic coefficient is
 * d/c^3 - tan(theta)/c^2, so r(c) = 0 with slope -tan(theta). */
static double tail_radius(const plant_myring_t *h, double s) {
  double c = h->c, d = h->d, tt = tan(h->theta);
  return 0.5 * d - (1.5 * d / (c * c) - tt / c) * s * s +
         (d / (c * c * c) - tt / (c * c)) * s * s * s;
}

double plant_hull_radius(const plant_myring_t *h, double xi) {
  double l_nose = h->a - h->a_offset;
  double l_f = l_nose + h->b;
  double l = hull_length(h);
  if (!(xi >= 0.0) || xi > l) return 0.0;
  if (xi < l_nose) {
    /* eq. 1: r = d/2 [1 - ((xi + a_off - a)/a)^2]^(1/n) */
    double t = (xi + h->a_offset - h->a) / h->a;
    double s = 1.0 - t * t;
    return s > 0.0 ? 0.5 * h->d * pow(s, 1.0 / h->n) : 0.0;
  }
  if (xi <= l_f) return 0.5 * h->d;
  double r = tail_radius(h, xi - l_f);
  return r > 0.0 ? r : 0.0;
}

int plant_hull_properties(const plant_myring_t *h, plant_hull_props_t *out) {
  if (!(h->a > 0.0) || !(h->c > 0.0) || !(h->d > 0.0) || !(h->n > 0.0) || h->b < 0.0 ||
      h->a_offset < 0.0 || h->a_offset >= h->a || h->c_offset < 0.0 || h->c_offset >= h->c ||
      !(h->theta >= 0.0) || h->theta >= 0.5 * PLANT_PI)
    return PLANT_EINVAL;
  double l = hull_length(h);
  /* The tail must stay within the cylinder and above the axis. */
  for (int i = 0; i <= 200; i++) {
    double r = tail_radius(h, (h->c - h->c_offset) * (double)i / 200.0);
    if (r < -1e-9 || r > 0.5 * h->d + 1e-9) return PLANT_EINVAL;
  }
  /* Simpson's rule over the length; the nose has a square-root singularity
   * in its slope at xi = 0, handled by the fine grid. */
  const int n = 4000;
  double dx = l / n, vol = 0, mom = 0, wet = 0, plan = 0;
  for (int i = 0; i <= n; i++) {
    double xi = i * dx;
    double w = (i == 0 || i == n) ? 1.0 : ((i % 2) ? 4.0 : 2.0);
    double r = plant_hull_radius(h, xi);
    double xa = xi - 0.5 * dx < 0 ? 0 : xi - 0.5 * dx, xb = xi + 0.5 * dx > l ? l : xi + 0.5 * dx;
    double drdx = (plant_hull_radius(h, xb) - plant_hull_radius(h, xa)) / (xb - xa);
    vol += w * PLANT_PI * r * r;
    mom += w * PLANT_PI * r * r * xi;
    wet += w * 2.0 * PLANT_PI * r * sqrt(1.0 + drdx * drdx);
    plan += w * 2.0 * r;
  }
  out->length = l;
  out->volume = vol * dx / 3.0;
  out->x_cb = (mom * dx / 3.0) / out->volume;
  out->wetted_area = wet * dx / 3.0;
  out->planform_area = plan * dx / 3.0;
  out->frontal_area = 0.25 * PLANT_PI * h->d * h->d;
  return PLANT_OK;
}
