/*
 * hug/bench_faults.h - faults the real-time loop injects: on a sensor
 * signal, on a message's frames, on an actuator, on a device.  Each has a
 * start and an end in simulated time; the loop records fault_on/fault_off
 * events.  Applied inside bench_rt_step: no allocation, no I/O.
 */
#ifndef HUG_BENCH_FAULTS_H
#define HUG_BENCH_FAULTS_H

#include <stddef.h>

typedef enum {
  /* signal faults (msg, sig): the value as sent */
  BENCH_FAULT_STUCK = 1,     /* holds the value it had when the fault began */
  BENCH_FAULT_OFFSET,        /* + value */
  BENCH_FAULT_DRIFT,         /* + value per second since the start */
  BENCH_FAULT_SCALE,         /* x value */
  BENCH_FAULT_NOISE,         /* + value x N(0, 1) */
  BENCH_FAULT_OUT_OF_RANGE,  /* the raw field at its largest code (beyond the range) */
  BENCH_FAULT_NAN,           /* a NaN from the sensor: sent as the range's minimum */
  /* frame faults (msg) */
  BENCH_FAULT_DROPOUT,       /* the message is not sent at all */
  BENCH_FAULT_DROP,          /* value % of its frames are lost */
  BENCH_FAULT_DELAY,         /* frames go out value seconds late */
  BENCH_FAULT_DUPLICATE,     /* every frame twice */
  BENCH_FAULT_WRONG_LENGTH,  /* one byte short */
  BENCH_FAULT_BAD_CRC,       /* CRC corrupted */
  BENCH_FAULT_COUNTER_FREEZE,/* the alive counter stops */
  BENCH_FAULT_COUNTER_JUMP,  /* the alive counter skips value frames, once */
  /* actuators */
  BENCH_FAULT_BE_JAMMED,     /* the buoyancy engine stays where it is */
  BENCH_FAULT_SHIFTER_STUCK,
  BENCH_FAULT_RUDDER_STUCK,
  BENCH_FAULT_THRUSTER_FAILED,
  /* devices */
  BENCH_FAULT_LEAK,          /* leak alarm */
  BENCH_FAULT_SILENCE,       /* the bench sends nothing (a silent node) */
  BENCH_FAULT_KIND_COUNT
} bench_fault_kind_t;

typedef struct {
  int kind;           /* bench_fault_kind_t */
  int msg, sig;       /* CANIO_MSG_*, CANIO_SIG_* (signal and frame faults) */
  double value;
  double start, end;  /* simulated time, s: active in [start, end) */
  /* state, kept by the loop */
  int active;
  double held;
  int applied;
} bench_fault_t;

#define BENCH_MAX_FAULTS 16

/* Name of a kind ("stuck", "offset", ..., "silence"), or NULL. */
const char *bench_fault_name(int kind);
/* Kind of a name, or -1. */
int bench_fault_kind(const char *name);
/* Parses "KIND[:MSG[.SIG]][:VALUE]@START-END" (e.g. "offset:DEPTH.DEPTH:5@100-200",
 * "drop:IMU_ATTITUDE:20@0-600", "be_jammed@300-400"; END may be "end").
 * Returns 0, or -1 with a message in err. */
int bench_fault_parse(const char *spec, double duration, bench_fault_t *out, char *err,
                      size_t errlen);

#endif
