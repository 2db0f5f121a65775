/* truncnormal draws of a campaign (bench_campaign_load): a true truncated normal.
 * The mean and variance of many draws against the analytic moments of the
 * normal restricted to lo .. hi (GSL's pdf and cdf), for a window around the
 * mean and one in the upper tail; and the window of issue 23 item 13, far in
 * the tail and 1e-7 wide (mean 1000, sd 1, 1002.9 .. 1002.9000001): every
 * draw inside it and spread over it, none at a bound. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hug/bench_campaign.h"

#define SHORT HUG_SOURCE_DIR "/tests/set/short.yaml"

/* Loads a campaign of `samples` draws of environment.density (kg/m^3, SI)
 * from truncnormal(mean, sd, lo, hi); the draws into x (malloc'd). */
static double *draws(unsigned samples, const char *mean, const char *sd, const char *lo,
                     const char *hi) {
  char path[] = "/tmp/test_truncnormal_XXXXXX", err[2048];
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  FILE *f = fdopen(fd, "w");
  assert_non_null(f);
  fprintf(f,
          "format: 1\nid: tn\nseed: 9\nsamples: %u\nscenarios: [%s]\nparameters:\n"
          "  - {key: environment.density, dist: truncnormal, mean: %s, sd: %s, lo: %s, hi: %s}\n",
          samples, SHORT, mean, sd, lo, hi);
  fclose(f);
  static bench_campaign_t c;
  int rc = bench_campaign_load(path, &c, err, sizeof err);
  unlink(path);
  if (rc != CAMP_OK) fail_msg("%s", err);
  assert_int_equal(c.n_runs, samples);
  double *x = malloc(samples * sizeof *x);
  assert_non_null(x);
  for (unsigned i = 0; i < samples; i++)
    x[i] = c.runs[i].si[0];
  bench_campaign_free(&c);
  return x;
}

static void moments(const double *x, unsigned n, double *m, double *v) {
  double s = 0, s2 = 0;
  for (unsigned i = 0; i < n; i++)
    s += x[i];
  *m = s / n;
  for (unsigned i = 0; i < n; i++)
    s2 += (x[i] - *m) * (x[i] - *m);
  *v = s2 / (n - 1);
}

/* The analytic mean and variance of N(mu, sd) restricted to lo .. hi. */
static void analytic(double mu, double sd, double lo, double hi, double *m, double *v) {
  double a = (lo - mu) / sd, b = (hi - mu) / sd;
  double z = gsl_cdf_ugaussian_P(b) - gsl_cdf_ugaussian_P(a);
  double pa = gsl_ran_ugaussian_pdf(a), pb = gsl_ran_ugaussian_pdf(b);
  double d = (pa - pb) / z;
  *m = mu + sd * d;
  *v = sd * sd * (1 + (a * pa - b * pb) / z - d * d);
}

/* n draws: inside lo .. hi, mean and variance within 5 standard errors. */
static void check_moments(unsigned n, double mu, double sd, double lo, double hi, const char *t_mu,
                          const char *t_sd, const char *t_lo, const char *t_hi) {
  double *x = draws(n, t_mu, t_sd, t_lo, t_hi), m, v, am, av;
  for (unsigned i = 0; i < n; i++)
    assert_true(x[i] >= lo && x[i] <= hi);
  moments(x, n, &m, &v);
  analytic(mu, sd, lo, hi, &am, &av);
  double se_m = sqrt(av / n), se_v = av * sqrt(2.0 / (n - 1));
  print_message("truncnormal(%g, %g, %g .. %g), %u draws: mean %.4f (analytic %.4f, se %.4f), "
                "variance %.4f (analytic %.4f, se %.4f)\n",
                mu, sd, lo, hi, n, m, am, se_m, v, av, se_v);
  assert_true(fabs(m - am) < 5 * se_m);
  assert_true(fabs(v - av) < 5 * se_v);
  free(x);
}

static void test_central(void **st) {
  (void)st;
  check_moments(20000, 1000, 30, 970, 1060, "1000", "30", "970", "1060");
}

static void test_upper_tail(void **st) {
  (void)st; /* 2.67 .. 3.33 sd above the mean: 0.33 % of the normal's mass */
  check_moments(20000, 1000, 30, 1080, 1100, "1000", "30", "1080", "1100");
}

static void test_lower_tail(void **st) {
  (void)st;
  check_moments(20000, 1000, 30, 910, 925, "1000 kg/m^3", "30 kg/m^3", "910 kg/m^3", "925 kg/m^3");
}

static int by_value(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static void test_far_narrow_window(void **st) {
  (void)st;
  const unsigned n = 2000;
  const double lo = 1002.9, hi = 1002.9000001, w = hi - lo;
  double *x = draws(n, "1000", "1", "1002.9", "1002.9000001"), m, v;
  unsigned at_bound = 0, distinct = 1;
  for (unsigned i = 0; i < n; i++) {
    assert_true(x[i] >= lo && x[i] <= hi);
    at_bound += x[i] == lo || x[i] == hi;
  }
  qsort(x, n, sizeof x[0], by_value);
  for (unsigned i = 1; i < n; i++)
    distinct += x[i] != x[i - 1];
  moments(x, n, &m, &v);
  /* over 1e-7 sd the density is flat to 3e-7: uniform moments */
  print_message("%u draws in %.7f .. %.7f: %u distinct, %u at a bound, mean lo + %.3f w, sd %.3f w "
                "(uniform: 0.5, 0.289)\n",
                n, lo, hi, distinct, at_bound, (m - lo) / w, sqrt(v) / w);
  assert_true(at_bound <= 2);
  assert_true(distinct > n * 9 / 10);
  assert_true(fabs((m - lo) / w - 0.5) < 5 * sqrt(1.0 / 12 / n));
  assert_true(fabs(sqrt(v) / w - sqrt(1.0 / 12)) < 0.03);
  free(x);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_central),
      cmocka_unit_test(test_upper_tail),
      cmocka_unit_test(test_lower_tail),
      cmocka_unit_test(test_far_narrow_window),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
