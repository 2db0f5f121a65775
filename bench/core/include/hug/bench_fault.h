/*
 * hug/bench_fault.h - faults the real-time loop injects: on a sensor
 * signal, on a message's frames, on an actuator, on a device.  Each has a
 * start and an end in simulated time; the loop records fault_on/fault_off
 * events.  Applied inside bench_rt_step: no allocation, no I/O.
 */
#ifndef HUG_BENCH_FAULTS_H
#define HUG_BENCH_FAULTS_H

#include <stddef.h>

typedef enum {
  /* signal faults (msg, sig): the value as sent */
  BENCH_FAULT_STUCK = 1,    /* holds the value it had when the fault began */
  BENCH_FAULT_OFFSET,       /* + value */
  BENCH_FAULT_DRIFT,        /* + value per second since the start */
  BENCH_FAULT_SCALE,        /* x value */
  BENCH_FAULT_NOISE,        /* + value x N(0, 1) */
  BENCH_FAULT_OUT_OF_RANGE, /* the raw field at its largest code (beyond the range) */
  BENCH_FAULT_NAN,          /* a NaN from the sensor: sent as the range's minimum */
  /* frame faults (msg) */
  BENCH_FAULT_DROPOUT,        /* the message is not sent at all */
  BENCH_FAULT_DROP,           /* value % of its frames are lost */
  BENCH_FAULT_DELAY,          /* frames go out value seconds late */
  BENCH_FAULT_DUPLICATE,      /* every frame twice */
  BENCH_FAULT_WRONG_LENGTH,   /* one byte short */
  BENCH_FAULT_BAD_CRC,        /* CRC corrupted */
  BENCH_FAULT_COUNTER_FREEZE, /* the alive counter stops */
  BENCH_FAULT_COUNTER_JUMP,   /* the alive counter skips value frames, once */
  /* actuators */
  BENCH_FAULT_BE_JAMMED, /* the buoyancy engine stays where it is */
  BENCH_FAULT_SHIFTER_STUCK,
  BENCH_FAULT_RUDDER_STUCK,
  BENCH_FAULT_THRUSTER_FAILED,
  /* devices */
  BENCH_FAULT_LEAK,    /* leak alarm */
  BENCH_FAULT_SILENCE, /* the bench sends nothing (a silent node) */
  /* bus and device faults (added with the scenario runner) */
  BENCH_FAULT_FLOOD,       /* value frames/s of msg with a corrupt CRC and a false value */
  BENCH_FAULT_BUS_OFF,     /* the bench node goes bus-off: an error frame (CAN_ERR_BUSOFF)
                              at the start, nothing sent, CAN_ERR_RESTARTED at the end */
  BENCH_FAULT_CTRL_SILENT, /* the controller is silenced (the clock stops it) */
  BENCH_FAULT_LINK_DOWN,   /* the CAN interface is down (the clock takes it down and up) */
  /* environment faults: the water changes under the vehicle */
  BENCH_FAULT_CURRENT,    /* a uniform current: value north, value2 east, m/s */
  BENCH_FAULT_DENSITY,    /* water density value kg/m^3 */
  BENCH_FAULT_SEABED,     /* the seabed at value m */
  BENCH_FAULT_CTRL_CRASH, /* the controller crashes (hugctl: SIGKILL) and is started
                             afresh at the end (in process: not stepped, then a cold boot) */
  BENCH_FAULT_CTRL_HANG,  /* the controller hangs and the bench is not told (hugctl:
                             SIGSTOP; in process: not stepped): lockstep waits for its
                             answer and ends the run after --lockstep-timeout */
  BENCH_FAULT_KIND_COUNT
} bench_fault_kind_t;

typedef struct {
  int kind;     /* bench_fault_kind_t */
  int msg, sig; /* CANIO_MSG_*, CANIO_SIG_* (signal and frame faults) */
  double value, value2;
  double start, end; /* simulated time, s: active in [start, end) */
  char label[32];    /* the name shown in events.csv, run.json and the report ("" = the
                        kind's name), e.g. a scenario's "depth_sensor_loss" */
  /* state, kept by the loop */
  int active;
  double held;
  int applied;
} bench_fault_t;

#define BENCH_MAX_FAULTS 32

/* Name of a kind ("stuck", "offset", ..., "silence"), or NULL. */
const char *bench_fault_name(int kind);
/* Kind of a name, or -1. */
int bench_fault_kind(const char *name);
/* 1 for the kinds that change the environment (current, density, seabed). */
int bench_fault_is_env(int kind);

/* Parses "KIND[:MSG[.SIG]][:VALUE]@START-END" (e.g. "offset:DEPTH.DEPTH:5@100-200",
 * "drop:IMU_ATTITUDE:20@0-600", "be_jammed@300-400", "flood:DEPTH:1000@100-200",
 * "current:0.3,0.1@600-end" (north,east m/s), "density:1020@0-end"; END may be "end").
 * Returns 0, or -1 with a message in err. */
int bench_fault_parse(const char *spec, double duration, bench_fault_t *out, char *err,
                      size_t errlen);

#endif
