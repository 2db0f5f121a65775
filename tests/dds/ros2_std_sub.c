/* A ROS 2-type subscriber, built from the standard ROS 2 message IDL
 * (dds/idl/ros2_std.idl, idlc) and Cyclone DDS alone: nothing of the bench.
 * It reads what a ROS 2 node with rmw_cyclonedds_cpp would read of a bench
 * run with --ros2-names: rt/hugbench/imu, depth, gps and odom, with ROS 2's
 * sensor-data QoS (best-effort, volatile, keep last 5).
 *
 *   ros2_std_sub DOMAIN
 *
 * Once its readers exist it says "ros2_std_sub: listening (domain N)" on
 * standard error; then it prints each sample on standard output, a line
 * each, until SIGINT or SIGTERM (exit 0), fields separated by spaces:
 *   imu   WALL SEC NANOSEC FRAME qx qy qz qw wx wy wz ax ay az OC0 OC4 AC0 AC4 LC0 LC4
 *   odom  WALL SEC NANOSEC FRAME CHILD px py pz qx qy qz qw vx vy vz wx wy wz
 *   depth WALL SEC NANOSEC FRAME PRESSURE VARIANCE
 *   gps   WALL SEC NANOSEC FRAME STATUS SERVICE LAT LON ALT COVTYPE PC0 PC4
 * WALL is the receive time (CLOCK_MONOTONIC, s); OC0 ... are covariance
 * elements 0 and 4.  With the first sample of a topic, a line for each
 * writer it matched, with the QoS that writer offers as discovery tells it:
 *   writer TOPIC TYPE RELIABILITY DURABILITY HISTORY DEPTH
 * (best_effort or reliable; volatile, transient_local, ...; keep_last or
 * keep_all, "-" when discovery does not carry it).  tests/dds/dds_run.py (case ros2std) checks
 * them. Exit status: 0, or 1 when DDS cannot start. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <dds/dds.h>

#include "ros2_std.h"

static volatile sig_atomic_t g_stop;

static void on_signal(int sig) {
  (void)sig;
  g_stop = 1;
}

enum { IMU, ODOM, DEPTH, GPS, N };
static const char *const k_topic[N] = {"rt/hugbench/imu", "rt/hugbench/odom", "rt/hugbench/depth",
                                       "rt/hugbench/gps"};
static const dds_topic_descriptor_t *const k_desc[N] = {
    &sensor_msgs_msg_dds__Imu__desc, &nav_msgs_msg_dds__Odometry__desc,
    &sensor_msgs_msg_dds__FluidPressure__desc, &sensor_msgs_msg_dds__NavSatFix__desc};

static double wall(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void head(const char *what, double w, const std_msgs_msg_dds__Header_ *h) {
  printf("%s %.6f %d %u %s", what, w, (int)h->stamp.sec, (unsigned)h->stamp.nanosec,
         h->frame_id && h->frame_id[0] ? h->frame_id : "-");
}

static void vec(const geometry_msgs_msg_dds__Vector3_ *v) {
  printf(" %.17g %.17g %.17g", v->x, v->y, v->z);
}

static void quat(const geometry_msgs_msg_dds__Quaternion_ *q) {
  printf(" %.17g %.17g %.17g %.17g", q->x, q->y, q->z, q->w);
}

/* The writers a reader has matched and what they offer. */
static void print_writers(dds_entity_t rd) {
  dds_instance_handle_t ih[8];
  dds_return_t n = dds_get_matched_publications(rd, ih, 8);
  for (int i = 0; i < n && i < 8; i++) {
    dds_builtintopic_endpoint_t *e = dds_get_matched_publication_data(rd, ih[i]);
    if (!e) continue;
    dds_reliability_kind_t rel;
    dds_duration_t blk;
    dds_durability_kind_t dur;
    dds_history_kind_t hk;
    int32_t depth;
    static const char *const durs[] = {"volatile", "transient_local", "transient", "persistent"};
    printf("writer %s %s %s %s", e->topic_name, e->type_name,
           !dds_qget_reliability(e->qos, &rel, &blk) ? "-"
           : rel == DDS_RELIABILITY_RELIABLE         ? "reliable"
                                                     : "best_effort",
           dds_qget_durability(e->qos, &dur) && (unsigned)dur < 4 ? durs[dur] : "-");
    if (dds_qget_history(e->qos, &hk, &depth))
      printf(" %s %d\n", hk == DDS_HISTORY_KEEP_ALL ? "keep_all" : "keep_last", (int)depth);
    else
      printf(" - -\n");
    dds_builtintopic_free_endpoint(e);
  }
}

static void print(int k, const void *p, double w) {
  switch (k) {
  case IMU: {
    const sensor_msgs_msg_dds__Imu_ *m = p;
    head("imu", w, &m->header);
    quat(&m->orientation);
    vec(&m->angular_velocity);
    vec(&m->linear_acceleration);
    printf(" %.17g %.17g %.17g %.17g %.17g %.17g\n", m->orientation_covariance[0],
           m->orientation_covariance[4], m->angular_velocity_covariance[0],
           m->angular_velocity_covariance[4], m->linear_acceleration_covariance[0],
           m->linear_acceleration_covariance[4]);
    break;
  }
  case ODOM: {
    const nav_msgs_msg_dds__Odometry_ *m = p;
    head("odom", w, &m->header);
    printf(" %s", m->child_frame_id && m->child_frame_id[0] ? m->child_frame_id : "-");
    const geometry_msgs_msg_dds__Point_ *x = &m->pose.pose.position;
    printf(" %.17g %.17g %.17g", x->x, x->y, x->z);
    quat(&m->pose.pose.orientation);
    vec(&m->twist.twist.linear);
    vec(&m->twist.twist.angular);
    printf("\n");
    break;
  }
  case DEPTH: {
    const sensor_msgs_msg_dds__FluidPressure_ *m = p;
    head("depth", w, &m->header);
    printf(" %.17g %.17g\n", m->fluid_pressure, m->variance);
    break;
  }
  case GPS: {
    const sensor_msgs_msg_dds__NavSatFix_ *m = p;
    head("gps", w, &m->header);
    printf(" %d %u %.17g %.17g %.17g %u %.17g %.17g\n", (int)m->status.status,
           (unsigned)m->status.service, m->latitude, m->longitude, m->altitude,
           (unsigned)m->position_covariance_type, m->position_covariance[0],
           m->position_covariance[4]);
    break;
  }
  default:
    break;
  }
}

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: ros2_std_sub DOMAIN\n");
    return 2;
  }
  dds_domainid_t domain = (dds_domainid_t)strtoul(argv[1], NULL, 10);
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);

  dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "ros2_std_sub: participant: %s\n", dds_strretcode(pp));
    return 1;
  }
  /* rmw_qos_profile_sensor_data */
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 5);
  dds_entity_t ws = dds_create_waitset(pp);
  dds_entity_t rd[N];
  for (int k = 0; k < N; k++) {
    dds_entity_t tp = dds_create_topic(pp, k_desc[k], k_topic[k], NULL, NULL);
    rd[k] = tp < 0 ? tp : dds_create_reader(pp, tp, q, NULL);
    if (rd[k] < 0) {
      fprintf(stderr, "ros2_std_sub: %s: %s\n", k_topic[k], dds_strretcode(rd[k]));
      dds_delete(pp);
      return 1;
    }
    dds_set_status_mask(rd[k], DDS_DATA_AVAILABLE_STATUS);
    dds_waitset_attach(ws, rd[k], (dds_attach_t)k);
  }
  dds_delete_qos(q);
  fprintf(stderr, "ros2_std_sub: listening (domain %u)\n", (unsigned)domain);
  fflush(stderr);

  long counts[N] = {0};
  while (!g_stop) {
    dds_attach_t trig[N];
    if (dds_waitset_wait(ws, trig, N, DDS_MSECS(100)) < 0) break;
    double w = wall();
    for (int k = 0; k < N; k++) {
      void *ptrs[16] = {NULL};
      dds_sample_info_t info[16];
      int n;
      while ((n = dds_take(rd[k], ptrs, info, 16, 16)) > 0) {
        for (int i = 0; i < n; i++)
          if (info[i].valid_data) {
            if (counts[k] == 0) print_writers(rd[k]);
            print(k, ptrs[i], w);
            counts[k]++;
          }
        dds_return_loan(rd[k], ptrs, n);
        memset(ptrs, 0, sizeof ptrs); /* the next take loans again */
      }
    }
    fflush(stdout);
  }
  fprintf(stderr, "ros2_std_sub: imu %ld, odom %ld, depth %ld, gps %ld samples\n", counts[IMU],
          counts[ODOM], counts[DEPTH], counts[GPS]);
  dds_delete(pp);
  return 0;
}
