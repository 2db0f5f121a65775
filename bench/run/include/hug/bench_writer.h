/*
 * hug/bench_writer.h - the non-real-time side of a run: drains the rings the
 * real-time loop fills and writes the run record as it goes:
 *   telemetry.csv  truth, sensors as sent, commands as received (fixed rate)
 *   trace.log      every CAN frame received and sent, candump -L format
 *   events.csv     bench events (watchdog, controller mode changes, ...)
 * Files are flushed every 0.2 s, so that a run that dies leaves a readable
 * partial record.  A write error marks the record incomplete and the run
 * goes on.  The writer also keeps the summary figures of the run.
 */
#ifndef HUG_BENCH_WRITER_H
#define HUG_BENCH_WRITER_H

#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>

#include "hug/bench_ring.h"
#include "hug/bench_rt.h"

typedef struct {
  double max_depth;
  double dive_path_sum, dive_hspeed_sum, climb_path_sum, climb_hspeed_sum;
  long dive_n, climb_n;
  double dive_path_min, dive_path_max, climb_path_min, climb_path_max;
  double left_surface_n, left_surface_e, cycle_distance;
  int left_surface, cycles;
  double energy_first_wh, energy_last_wh;
  double speed_sum, hspeed_max;
  long speed_n;
  int have_energy;
  long snapshots, frames, events, write_errors;
} bench_summary_t;

typedef struct {
  bench_ring_t *snapshots, *frames, *events;
  FILE *telemetry, *trace, *events_csv;
  char ifname[32];
  pthread_t thread;
  atomic_int stop;
  int started;
  /* held back (tests: a machine that leaves the writer unscheduled): while
   * hold_cycles > 0 the writer drains nothing until the loop has counted
   * that many control cycles in `cycles` or says in `loop_waiting` that it
   * waits for the writer (set before the run; the loop writes the atomics) */
  long hold_cycles;
  atomic_long cycles;
  atomic_int loop_waiting;
  bench_summary_t sum;
  double last_t; /* simulated time of the latest record written */
  /* the first write that failed (the disk full, a file size limit, an I/O
   * error): which file, at what simulated time, why; the writer goes on
   * (the loop never waits for it) and counts the failures in sum.write_errors */
  char error_file[32];
  double error_t;
  char error_text[96];
  /* optional, for the events' name column; set before the run, read-only while it runs */
  const bench_fault_t *faults; /* fault_on/fault_off: the fault's label */
  const scn_scenario_t *scn;   /* check: the check's id; timeline: the event's fault/action */
  char label[96];              /* the writer thread's scratch for a composed name */
} bench_writer_t;

/* The events.csv name column of an event ("" when it has none); a
 * frame_rejected event's is "MESSAGE: reason" (composed in w->label). */
const char *bench_writer_event_label(bench_writer_t *w, const bench_event_t *e);

/* The events.csv text column of an event: what it means, decoded, for a
 * person ("controller mode glide; state descend", "operator (Modbus) wrote
 * holding register FAULT_DEPTH_OFFSET = 5.00 m", "fault leak on"); never
 * empty, without commas or newlines (replaced by ';').  Writes into buf
 * (n bytes, cut to fit); may use w->label.  The writer thread's. */
#define BENCH_EVENT_TEXT_MAX 192
void bench_writer_event_text(bench_writer_t *w, const bench_event_t *e, char *buf, size_t n);

/* Opens DIR/telemetry.csv, DIR/trace.log, DIR/events.csv (DIR must exist)
 * and starts the writer thread.  w->faults and w->scn are kept (set them, or
 * zero *w, before the call); everything else is reset.  Returns 0 or -1 (errno set; message in
 * err). */
int bench_writer_start(bench_writer_t *w, const char *dir, const char *ifname,
                       bench_ring_t *snapshots, bench_ring_t *frames, bench_ring_t *events,
                       char *err, size_t errlen);
/* Drains what is left, closes the files, joins the thread. */
void bench_writer_stop(bench_writer_t *w);

#endif
