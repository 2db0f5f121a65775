/* test_psu's helpers, shared by its files (test_psu.c, where they are
 * defined, and test_psu_rtu.c). */
#ifndef HUG_TEST_PSU_H
#define HUG_TEST_PSU_H

#include <sys/types.h>

#include "hug/bench_psu.h"

#define PSU_FILE HUG_SOURCE_DIR "/fixtures/instruments/psu-sim.yaml"

extern char g_dir[200]; /* scratch directory of this run */

/* ---- the simulated supply ---- */
typedef struct {
  pid_t pid;
  unsigned port;  /* TCP */
  char line[512]; /* its ready line */
  char log[300];  /* its --log file */
} sim_t;

/* CLOCK_MONOTONIC, in seconds. */
double mono(void);
/* Sleeps s seconds. */
void sleep_s(double s);
/* Starts hugpsu with `desc` and the extra arguments (NULL-terminated), on
 * a free port of 127.0.0.1 unless the extras say otherwise, and waits for
 * its ready line. */
void sim_start(sim_t *s, const char *desc, const char *const *extra);
/* SIGTERM, and hugpsu must exit 0 within 3 s. */
void sim_stop(sim_t *s);
/* Loads a description file; fails the test on error. */
void load(const char *path, bench_psu_desc_t *d);
/* Fails the test unless rc is MBIO_PSU_OK. */
void ok(bench_psu_t *psu, int rc);
/* The setpoints, then the output on. */
void switch_on(bench_psu_t *psu, double volts, double amps);
/* Reads the supply: volts and amps within a count. */
void expect_read(bench_psu_t *psu, double volts, double amps);
/* Runs mbpoll with args; the values of its "[ref]: value" lines. */
int mbpoll(const char *args, double *v, int max);

/* test_psu_rtu.c */
void test_rtu_over_pty(void **state);
void test_rtu_no_supply(void **state);

#endif
