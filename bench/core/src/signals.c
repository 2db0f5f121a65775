/* The telemetry signals: one value per column of telemetry.csv, in the
 * column's unit.  The writer prints these values and the scenario checks
 * and conditions evaluate the same ones, so a verdict can always be
 * re-derived from the recorded telemetry. */
#include <math.h>
#include "hug/bench_rt.h"

#define DEG (180.0 / 3.14159265358979323846)

/* Decimal places of each column in telemetry.csv. */
static const unsigned char k_precision[BENCH_N_SIGNALS] = {
    3, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4, 4, 4, 5, 4, 4, 5, 5, 3, 5, 2, 3, 3, 1, /* truth */
    3, 3, 3, 3, 3, 3, 4, 4, 4, 3, 3, 3,                                     /* IMU, depth */
    0, 4, 4, 4, 3, 0, 7, 7,                                                 /* DVL, GPS */
    3, 3, 2, 0, 0, 0,                                                       /* battery, flags */
    2, 2, 3, 3, 1, 0, 0, 0,                                                 /* commands */
    0, 3, 3, 0};                                                            /* supply */

int bench_signal_precision(int i) {
  return i >= 0 && i < BENCH_N_SIGNALS ? k_precision[i] : 3;
}

void bench_snapshot_values(const bench_snapshot_t *s, double *v) {
  const bench_commands_t *c = &s->cmd;
  double x[BENCH_N_SIGNALS] = {
      s->t, s->pos[0], s->pos[1], s->pos[2], s->roll * DEG, s->pitch * DEG, s->yaw * DEG,
      s->nu[0], s->nu[1], s->nu[2], s->nu[3] * DEG, s->nu[4] * DEG, s->nu[5] * DEG, s->speed,
      s->alpha * DEG, s->path_angle * DEG, s->horizontal, s->vertical, s->altitude, s->submerged,
      s->ballast * 1e6, s->shifter * 1e3, s->rudder * DEG, s->rpm,
      /* sensors as sent, already in CAN units */
      s->imu_roll, s->imu_pitch, s->imu_heading, s->imu_rate[0], s->imu_rate[1], s->imu_rate[2],
      s->imu_accel[0], s->imu_accel[1], s->imu_accel[2], s->depth_sensor, s->pressure_kpa,
      s->temperature, s->dvl_valid, s->dvl_vel[0], s->dvl_vel[1], s->dvl_vel[2], s->dvl_alt,
      s->gps_fix, s->gps_lat, s->gps_lon, s->battery_v, s->battery_a, s->battery_wh, s->leak,
      s->watchdog, (double)s->faults,
      /* commands as received */
      c->ballast_cc, c->rate_limit_cc_s, c->shifter_mm, c->rudder_deg, c->rpm, c->mode, c->state,
      c->faults,
      /* the bench power supply */
      s->psu_output, s->psu_v, s->psu_a, s->board_power};
  x[6] = bench_heading_deg(s->yaw);
  for (int i = 0; i < BENCH_N_SIGNALS; i++) v[i] = x[i];
}

double bench_heading_deg(double yaw) {
  double d = yaw * DEG, half_digit = 0.5;
  for (int k = bench_signal_precision(6); k > 0; k--) half_digit *= 0.1;
  return d >= 360.0 - half_digit ? 0.0 : d; /* not 360.000, nor -0.000 */
}
