/* The standard ROS 2 messages from the bench's values: NED / FRD -> ENU /
 * FLU (hug/ddspub.h).  Pure functions: no allocation, no DDS. */
#include <math.h>
#include <string.h>

#include "hug/ddspub.h"

#define HALF_PI 1.57079632679489661923

void ddspub_ros2_stamp(double t, builtin_interfaces_msg_dds__Time_ *st) {
  double s = floor(t);
  double ns = nearbyint((t - s) * 1e9);
  if (ns >= 1e9) {
    s += 1.0;
    ns -= 1e9;
  }
  st->sec = (int32_t)s;
  st->nanosec = (uint32_t)ns;
}

/* ZYX Euler angles -> unit quaternion (x, y, z, w). */
static void quat_zyx(double roll, double pitch, double yaw, geometry_msgs_msg_dds__Quaternion_ *q) {
  double cr = cos(roll / 2), sr = sin(roll / 2);
  double cp = cos(pitch / 2), sp = sin(pitch / 2);
  double cy = cos(yaw / 2), sy = sin(yaw / 2);
  q->w = cr * cp * cy + sr * sp * sy;
  q->x = sr * cp * cy - cr * sp * sy;
  q->y = cr * sp * cy + sr * cp * sy;
  q->z = cr * cp * sy - sr * sp * cy;
}

/* R_enu_flu = A R_ned_frd B with A the NED -> ENU axis swap = Rz(pi/2) Rx(pi)
 * and B = FLU -> FRD = Rx(pi); Rx(pi) commutes through Rz(yaw) Ry(pitch) as
 * Rz(-yaw) Ry(-pitch), so R_enu_flu = Rz(pi/2 - yaw) Ry(-pitch) Rx(roll). */
void ddspub_ros2_quat(double roll, double pitch, double yaw,
                      geometry_msgs_msg_dds__Quaternion_ *q) {
  quat_zyx(roll, -pitch, HALF_PI - yaw, q);
  if (q->w < 0) { /* one of the two: w >= 0 */
    q->w = -q->w;
    q->x = -q->x;
    q->y = -q->y;
    q->z = -q->z;
  }
}

/* A 3x3 covariance with var on the diagonal; var < 0: "no estimate". */
static void cov3(double *c, double var) {
  memset(c, 0, 9 * sizeof *c);
  if (var < 0)
    c[0] = -1.0;
  else
    c[0] = c[4] = c[8] = var;
}

static void flu(const double *frd, geometry_msgs_msg_dds__Vector3_ *v) {
  v->x = frd[0];
  v->y = -frd[1];
  v->z = -frd[2];
}

/* The frame names the samples point to (the IDL's strings are char *: the
 * samples are only written, never freed nor changed). */
static char k_world_frame[] = DDSPUB_ROS2_WORLD_FRAME;
static char k_body_frame[] = DDSPUB_ROS2_BODY_FRAME;

static void header(double t, char *frame, std_msgs_msg_dds__Header_ *h) {
  ddspub_ros2_stamp(t, &h->stamp);
  h->frame_id = frame; /* a constant: the sample is only written, never freed */
}

void ddspub_ros2_imu(const ddspub_imu_t *in, sensor_msgs_msg_dds__Imu_ *out) {
  header(in->t, k_body_frame, &out->header);
  ddspub_ros2_quat(in->roll, in->pitch, in->yaw, &out->orientation);
  cov3(out->orientation_covariance, in->att_var);
  flu(in->rate, &out->angular_velocity);
  cov3(out->angular_velocity_covariance, in->rate_var);
  flu(in->accel, &out->linear_acceleration);
  cov3(out->linear_acceleration_covariance, in->accel_var);
}

void ddspub_ros2_pressure(const ddspub_pressure_t *in, sensor_msgs_msg_dds__FluidPressure_ *out) {
  header(in->t, k_body_frame, &out->header);
  out->fluid_pressure = in->pressure;
  out->variance = in->variance > 0 ? in->variance : 0.0;
}

void ddspub_ros2_fix(const ddspub_fix_t *in, sensor_msgs_msg_dds__NavSatFix_ *out) {
  header(in->t, k_body_frame, &out->header);
  out->status.service = sensor_msgs_msg_NavSatStatus_Constants_SERVICE_GPS;
  out->altitude = NAN; /* the bench's GPS gives none */
  memset(out->position_covariance, 0, sizeof out->position_covariance);
  if (in->fix) {
    out->status.status = sensor_msgs_msg_NavSatStatus_Constants_STATUS_FIX;
    out->latitude = in->lat;
    out->longitude = in->lon;
    if (in->variance > 0) {
      out->position_covariance[0] = out->position_covariance[4] = in->variance;
      out->position_covariance[8] = NAN; /* up: no altitude */
      out->position_covariance_type =
          sensor_msgs_msg_NavSatFix_Constants_COVARIANCE_TYPE_DIAGONAL_KNOWN;
    } else {
      out->position_covariance_type = sensor_msgs_msg_NavSatFix_Constants_COVARIANCE_TYPE_UNKNOWN;
    }
  } else {
    out->status.status = sensor_msgs_msg_NavSatStatus_Constants_STATUS_NO_FIX;
    out->latitude = out->longitude = NAN;
    out->position_covariance_type = sensor_msgs_msg_NavSatFix_Constants_COVARIANCE_TYPE_UNKNOWN;
  }
}

void ddspub_ros2_odom(const ddspub_odom_t *in, nav_msgs_msg_dds__Odometry_ *out) {
  header(in->t, k_world_frame, &out->header);
  out->child_frame_id = k_body_frame;
  geometry_msgs_msg_dds__Pose_ *p = &out->pose.pose;
  p->position.x = in->pos[1];
  p->position.y = in->pos[0];
  p->position.z = -in->pos[2];
  ddspub_ros2_quat(in->roll, in->pitch, in->yaw, &p->orientation);
  /* the plant's truth: no uncertainty */
  memset(out->pose.covariance, 0, sizeof out->pose.covariance);
  flu(&in->nu[0], &out->twist.twist.linear);
  flu(&in->nu[3], &out->twist.twist.angular);
  memset(out->twist.covariance, 0, sizeof out->twist.covariance);
}
