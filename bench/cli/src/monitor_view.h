/*
 * monitor_view.h - what hugbench monitor shows (private to bench/cli): the
 * view of the run it follows, the runs it has heard on the domain, and the
 * three ways of writing them: the terminal screen (laid out for the
 * terminal's width, 80 columns and wider), the plain line-per-update form
 * (standard output not a terminal) and the --list table.
 *
 * No DDS here, no I/O but the FILE * a function is given: cmd_monitor.c
 * takes the samples, tests/cli/test_monitor_view.c checks the layouts.
 * Nothing allocates; every buffer is the caller's.
 */
#ifndef HUG_MONITOR_VIEW_H
#define HUG_MONITOR_VIEW_H

#include <stddef.h>
#include <stdio.h>

#include "hug/ddspub.h"

#define MV_MIN_COLS 20   /* narrower terminals are drawn at this width */
#define MV_MAX_COLS 400  /* wider ones at this */
#define MV_MAX_LINES 160 /* lines of a screen at the most */
#define MV_MAX_RUNS 32   /* runs a monitor keeps track of (more: counted, not named) */
#define MV_LABEL 10      /* the section labels' column */

typedef struct {
  char id[64], unit[16];
  int result; /* 0 fail, 1 pass, 2 not evaluated */
  double lo, hi, actual, t;
} mv_verdict_t;

/* The run followed: the latest of each topic.  The strings of the samples
 * (run_id, ...) are not kept (they belong to the subscriber): the view
 * copies them into its own fields and sets the samples' pointers to NULL. */
typedef struct {
  int have_state, have_sens, have_act, have_status;
  hugbench_VehicleState st;
  hugbench_Sensors se;
  hugbench_Actuators ac;
  hugbench_BenchStatus bs;
  char run[96], scenario[64], title[160], clock[16], ifname[32], faults[256];
  mv_verdict_t v[DDSPUB_MAX_VERDICTS];
  int nv;
  /* the domain: runs heard (this one included), and whether --run chose */
  int n_runs, picked;
} mv_view_t;

/* Takes a sample of the followed run into the view (the caller has checked
 * its run_id).  mv_take_verdict returns the verdict's row, or -1 when the
 * table is full; *changed is set when the row is new or differs. */
void mv_take_state(mv_view_t *w, const hugbench_VehicleState *s);
void mv_take_sensors(mv_view_t *w, const hugbench_Sensors *s);
void mv_take_actuators(mv_view_t *w, const hugbench_Actuators *s);
void mv_take_status(mv_view_t *w, const hugbench_BenchStatus *s);
int mv_take_verdict(mv_view_t *w, const hugbench_Verdict *v, int *changed);

/* ---- the runs on the domain ------------------------------------------------ */
typedef struct {
  char id[96], scenario[64];
  int have_status, run_state; /* run_state: 1 running, 3 ended, 4 aborted */
  double start_time, t, duration;
} mv_run_t;

typedef struct {
  int n;        /* runs in r */
  int overflow; /* runs heard beyond MV_MAX_RUNS */
  mv_run_t r[MV_MAX_RUNS];
} mv_runs_t;

/* Notes a run id; returns 1 when it is new (0 when known, or empty). */
int mv_runs_note(mv_runs_t *rs, const char *id);
/* Notes a run's status (its id first, as mv_runs_note). */
int mv_runs_status(mv_runs_t *rs, const hugbench_BenchStatus *s);
/* The --list table: a header and a line per run (RUN ID, SCENARIO,
 * STARTED (UTC), STATE), by start time. */
void mv_runs_print(FILE *f, const mv_runs_t *rs);

/* Copies src (NULL: "") into dst (n bytes, cut at a character's end) as it
 * may be shown: C0 and C1 control characters, DEL and bytes that are not
 * UTF-8 become '?' (a run id or a title from DDS cannot move the cursor
 * or clear the screen). */
void mv_clean(char *dst, size_t n, const char *src);

/* "2026-12-24 01:38:11" (UTC) of a time in s since the epoch; "?" for 0. */
const char *mv_utc(double t, char *buf, size_t n);

/* ---- the names of coded values ---------------------------------------------- */
/* The controller's mode and state (CTRL_HEARTBEAT's value names), and its
 * fault bits ("none", or "leak, max depth"; a bit without a name "bit 6"). */
const char *mv_ctrl_mode(int mode, char *buf, size_t n);
const char *mv_ctrl_state(int state, char *buf, size_t n);
const char *mv_ctrl_faults(unsigned bits, const char *sep, char *buf, size_t n);
/* The kinds of the bench's active faults (BenchStatus.faults_active, a bit
 * per bench_fault_kind_t): "stuck, leak", or "none". */
const char *mv_fault_kinds(unsigned bits, const char *sep, char *buf, size_t n);

/* ---- the terminal screen ------------------------------------------------- */
typedef struct {
  int width; /* columns it was laid out for: no line is longer */
  int n;     /* lines */
  char line[MV_MAX_LINES][MV_MAX_COLS + 1];
} mv_screen_t;

/* Lays the view out for a terminal of `cols` columns (clamped to
 * [MV_MIN_COLS, MV_MAX_COLS]) and `rows` lines (0: no limit; else at most
 * rows - 1 lines, the checks that do not fit summed up in one line).
 * Sections of a label and items; the items fill the width and wrap under
 * the label, so a wider terminal takes fewer lines. */
void mv_layout(const mv_view_t *w, int cols, int rows, mv_screen_t *scr);

/* ---- the plain form (one line per update) ---------------------------------- */
/* The line that opens a run: "hugbench monitor: run ID: scenario S "TITLE",
 * lockstep clock, in-process, started ..., duration 1500 s". */
void mv_plain_header(const mv_view_t *w, char *buf, size_t n);
/* One update: "t=12.5 run=running depth=..." (the help text lists the keys). */
void mv_plain_status(const mv_view_t *w, char *buf, size_t n);
/* A verdict: "check ID pass actual 200.3 m, band [190, 210], at 640.0 s". */
void mv_plain_verdict(const mv_verdict_t *v, char *buf, size_t n);

#endif
