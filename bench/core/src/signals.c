/* The telemetry signals: one value per column of telemetry.csv, in the
 * column's unit, as the table hug/rpt_signals.def gives them.  The writer
 * prints these values and the scenario checks and conditions evaluate the
 * same ones, so a verdict can always be re-derived from the recorded
 * telemetry. */
#include <math.h>
#include "hug/bench_rt.h"

#define DEG (180.0 / 3.14159265358979323846)

/* Decimal places of each column in telemetry.csv. */
static const unsigned char k_precision[BENCH_N_SIGNALS] = {
#define SIGNAL(name, unit, precision, source, expression) precision,
#include "hug/rpt_signals.def"
};

int bench_rt_signal_precision(int i) {
  return i >= 0 && i < BENCH_N_SIGNALS ? k_precision[i] : 3;
}

void bench_eval_snapshot_values(const bench_snapshot_t *s, double *v) {
#define SIGNAL(name, unit, precision, source, expression) v[BENCH_SIG_##name] = (expression);
#include "hug/rpt_signals.def"
}

double bench_rt_heading_deg(double yaw) {
  double d = yaw * DEG, half_digit = 0.5;
  for (int k = bench_rt_signal_precision(BENCH_SIG_yaw_deg); k > 0; k--)
    half_digit *= 0.1;
  return d >= 360.0 - half_digit ? 0.0 : d; /* not 360.000, nor -0.000 */
}
