/* test_controller's fake bench, shared by its files (test_controller.c,
 * where it is defined, test_controller_frames.c and
 * test_controller_mission.c). */
#ifndef HUG_TEST_CONTROLLER_H
#define HUG_TEST_CONTROLLER_H

#include <stdint.h>

#include "hug/can_io.h"
#include "hug/refctl.h"

#define DEGR (3.14159265358979323846 / 180.0)

typedef struct {
  refctl_t r;
  canio_tx_t tx; /* the bench's sensor frames */
  canio_rx_t rx; /* the bench's receiver of the controller's commands */
  double t;      /* s */
  /* the plant as the fake bench reports it */
  double depth, pitch, heading, roll, q, yaw_rate; /* m, deg, deg/s */
  double volume, rate;                             /* cc, cc/s */
  int depth_valid, send_depth, corrupt_depth, leak;
  double altitude; /* m; < 0: no bottom lock */
  int gps_fix;
  int run_state;
  /* the latest commands, decoded */
  double ballast_cc, shifter_mm, rudder_deg, rpm;
  int mode, state, faults, hb_counter;
  double echo;   /* CTRL_HEARTBEAT.SIM_TIME_ECHO */
  int frames_ok; /* frames of the latest step that passed the bench's checks */
  uint32_t ids[REFCTL_N_OUT];
} bench_t;

void bench_init(bench_t *b, const refctl_config_t *cfg);
/* Encodes message msg with values v as the bench does. */
void make(bench_t *b, int msg, const double *v, canio_frame_t *f);
/* A BENCH_HEARTBEAT at the bench's time and run state. */
void send_hb(bench_t *b);
/* A MISSION_CMD as the bench sends it (values in the table's units);
 * returns what refctl_on_frame returns. */
int send_mission(bench_t *b, int command, unsigned fields, double heading, double depth,
                 double angle);
/* The bench side takes the n frames a step (or a hello) produced. */
void take_frames(bench_t *b, const canio_frame_t *out, int n);
void take_commands(bench_t *b, const canio_frame_t out[REFCTL_N_OUT]);
/* One lockstep control cycle of 100 ms: the sensor frames, the heartbeat at
 * the end of the cycle, then the step at that time. */
void cycle(bench_t *b);
void cycles(bench_t *b, int n);
refctl_config_t glide_cfg(void);
void assert_surfacing(const bench_t *b);
/* Drives the descent with a depth ramp at `speed` m/s from `from`, until the
 * turn or `until`.  Returns the depth at which the turn came (or -1). */
double ramp_until_turn(bench_t *b, double from, double speed, double until);
/* A mission started and diving (level for the thruster) at `depth`. */
void start_diving(bench_t *b, refctl_mode_t mission, double depth);
void assert_aborted(const bench_t *b, unsigned fault);

/* test_controller_frames.c */
void test_output_frames(void **state);
void test_hello_handshake(void **state);
void test_waiting_heartbeats_change_nothing(void **state);
void test_duration(void **state);
void test_no_depth_at_start(void **state);

/* test_controller_mission.c */
void test_mission_heading(void **state);
void test_mission_fields_not_flagged(void **state);
void test_mission_rejected(void **state);
void test_mission_surface_resume(void **state);
void test_mission_after_abort(void **state);
void test_mission_glide_new_target(void **state);
void test_mission_shallower_target_while_deep(void **state);
void test_mission_thruster_level_depth(void **state);

#endif
