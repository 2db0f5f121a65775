/* Synthetic sensors and the battery; seeded random streams. */
#include <math.h>
#include <string.h>

#include "hug/plant_sensors.h"
#include "hug/plant_water.h"
#include "plant_internal.h"

/* ---- random streams ------------------------------------------------------ */
static uint64_t splitmix64(uint64_t *x) {
  uint64_t z = (*x += UINT64_C(0x9E3779B97F4A7C15));
  z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
  z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
  return z ^ (z >> 31);
}

void plant_rng_seed(plant_rng_t *r, uint64_t seed, uint64_t stream) {
  uint64_t x = seed ^ (stream * UINT64_C(0xD1B54A32D192ED03));
  for (int i = 0; i < 4; i++)
    r->s[i] = splitmix64(&x);
  r->has_spare = 0;
  r->spare = 0.0;
}

static uint64_t rotl(uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}

uint64_t plant_rng_next(plant_rng_t *r) {
  uint64_t *s = r->s, res = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return res;
}

double plant_rng_uniform(plant_rng_t *r) {
  return (double)(plant_rng_next(r) >> 11) * 0x1.0p-53;
}

double plant_rng_gauss(plant_rng_t *r) {
  if (r->has_spare) {
    r->has_spare = 0;
    return r->spare;
  }
  double u, v;
  do
    u = plant_rng_uniform(r);
  while (u <= 0.0);
  v = plant_rng_uniform(r);
  double rad = sqrt(-2.0 * log(u)), a = 2.0 * PLANT_PI * v;
  r->spare = rad * sin(a);
  r->has_spare = 1;
  return rad * cos(a);
}

/* ---- UNESCO 1983 --------------------------------------------------------- */
double plant_unesco_depth(double p, double lat) {
  double P = p * 1e-4; /* decibar */
  double x = sin(lat);
  x *= x;
  double g = 9.780318 * (1.0 + (5.2788e-3 + 2.36e-5 * x) * x) + 1.092e-6 * P;
  return ((((-1.82e-15 * P + 2.279e-10) * P - 2.2512e-5) * P + 9.72659) * P) / g;
}

double plant_unesco_pressure(double z, double lat) {
  double p = z * 1.0e4; /* ~1 dbar per metre */
  for (int i = 0; i < 30; i++) {
    double f = plant_unesco_depth(p, lat) - z, h = 1.0;
    double d = (plant_unesco_depth(p + h, lat) - plant_unesco_depth(p - h, lat)) / (2 * h);
    double step = f / d;
    p -= step;
    if (fabs(step) < 1e-6) break;
  }
  return p;
}

/* ---- parameters ------------------------------------------------------------ */
void plant_sensor_params_default(plant_sensor_params_t *sp) {
  memset(sp, 0, sizeof *sp);
  const double deg = PLANT_PI / 180.0;
  sp->imu_period = 0.01;
  sp->imu_att_noise = 0.1 * deg;
  sp->imu_gyro_noise = 0.02 * deg;
  sp->imu_gyro_bias_rw = 0.002 * deg;
  sp->imu_gyro_bias0 = 0.05 * deg;
  sp->imu_accel_noise = 0.01;
  sp->depth_period = 0.1;
  sp->depth_noise = 100.0;
  sp->depth_quantum = 10.0;
  sp->depth_latitude = 35.0 * deg;
  sp->depth_unesco = 1;
  sp->temp_surface = 18.0;
  sp->temp_deep = 4.0;
  sp->thermocline = 100.0;
  sp->temp_noise = 0.01;
  sp->dvl_period = 0.2;
  sp->dvl_noise = 0.005;
  sp->dvl_min_alt = 0.5;
  sp->dvl_max_alt = 80.0;
  sp->dvl_alt_noise = 0.02;
  sp->gps_period = 1.0;
  sp->gps_noise = 2.0;
  sp->gps_antenna[0] = -0.6;
  sp->gps_antenna[2] = -0.25;
  sp->origin_lat = 35.1 * deg;
  sp->origin_lon = 129.0 * deg;
  sp->battery_energy = 1800.0 * 3600.0;
  sp->battery_v_full = 29.4;
  sp->battery_v_empty = 21.0;
  sp->battery_resistance = 0.05;
  sp->hotel_power = 3.0;
  sp->pump_efficiency = 0.3;
  sp->pump_idle_power = 10.0;
  sp->shifter_power = 5.0;
  sp->rudder_power = 2.0;
  sp->thruster_k = 1.25e-8;
  sp->thruster_idle = 1.0;
}

void plant_sensors_init(plant_sensors_t *st, const plant_sensor_params_t *sp, uint64_t seed) {
  memset(st, 0, sizeof *st);
  plant_rng_seed(&st->rng_att, seed, 1);
  plant_rng_seed(&st->rng_gyro, seed, 2);
  plant_rng_seed(&st->rng_bias, seed, 3);
  plant_rng_seed(&st->rng_acc, seed, 4);
  plant_rng_seed(&st->rng_depth, seed, 5);
  plant_rng_seed(&st->rng_temp, seed, 6);
  plant_rng_seed(&st->rng_dvl, seed, 7);
  plant_rng_seed(&st->rng_gps, seed, 8);
  for (int i = 0; i < 3; i++)
    st->gyro_bias[i] = sp->imu_gyro_bias0 * plant_rng_gauss(&st->rng_bias);
  st->energy = sp->battery_energy;
}

static double wrap2pi(double a) {
  a = fmod(a, 2.0 * PLANT_PI);
  return a < 0.0 ? a + 2.0 * PLANT_PI : a;
}

void plant_sample_imu(plant_sensors_t *st, const plant_sensor_params_t *sp, const plant_model_t *m,
                      const plant_outputs_t *o, double dt, plant_imu_sample_t *out) {
  (void)m;
  double sq = sqrt(dt > 0.0 ? dt : 0.0);
  out->roll = o->roll + sp->imu_att_noise * plant_rng_gauss(&st->rng_att);
  out->pitch = o->pitch + sp->imu_att_noise * plant_rng_gauss(&st->rng_att);
  out->heading = wrap2pi(o->yaw + sp->imu_att_noise * plant_rng_gauss(&st->rng_att));
  double R[3][3], q[4];
  plant_quat_from_euler(o->roll, o->pitch, o->yaw, q);
  la_quat_to_R(q, R);
  /* ground velocity in body axes, for the transport term w x v */
  double v[3];
  for (int i = 0; i < 3; i++)
    v[i] = R[0][i] * o->vel_ned[0] + R[1][i] * o->vel_ned[1] + R[2][i] * o->vel_ned[2];
  const double *w = &o->nu_r[3]; /* rates are the same over ground and water */
  double wxv[3];
  la_cross(w, v, wxv);
  for (int i = 0; i < 3; i++) {
    st->gyro_bias[i] += sp->imu_gyro_bias_rw * sq * plant_rng_gauss(&st->rng_bias);
    out->rate[i] = w[i] + st->gyro_bias[i] + sp->imu_gyro_noise * plant_rng_gauss(&st->rng_gyro);
    double g_b = R[2][i] * m->env.gravity; /* gravity in body axes */
    out->accel[i] =
        o->nu_dot[i] + wxv[i] - g_b + sp->imu_accel_noise * plant_rng_gauss(&st->rng_acc);
  }
}

void plant_sample_depth(plant_sensors_t *st, const plant_sensor_params_t *sp,
                        const plant_model_t *m, const plant_outputs_t *o,
                        plant_depth_sample_t *out) {
  double z = o->depth > 0.0 ? o->depth : 0.0;
  plant_water_t w;
  plant_water_at(m, z, &w);
  double p = w.p + sp->depth_noise * plant_rng_gauss(&st->rng_depth);
  if (sp->depth_quantum > 0.0) p = nearbyint(p / sp->depth_quantum) * sp->depth_quantum;
  if (p < 0.0) p = 0.0;
  out->pressure = p + PLANT_ATMOSPHERE;
  out->depth = sp->depth_unesco ? plant_unesco_depth(p, sp->depth_latitude)
                                : p / (m->p.trim_density * PLANT_G);
  /* the water's in-situ temperature, what a thermometer reads: the
   * column's, from its Conservative Temperature and Absolute Salinity at the
   * sea pressure (TEOS-10; CT is up to 1.1 K warmer in fresh water at
   * 22 degC, 0.05 K off in the upper ocean), else the sensor's own profile */
  double tw = m->env.n_water > 0
                  ? plant_sw_t_from_ct(w.sa, w.ct, w.p * 1e-4)
                  : sp->temp_deep + (sp->temp_surface - sp->temp_deep) * exp(-z / sp->thermocline);
  out->temperature = tw + sp->temp_noise * plant_rng_gauss(&st->rng_temp);
}

void plant_sample_dvl(plant_sensors_t *st, const plant_sensor_params_t *sp, const plant_model_t *m,
                      const plant_outputs_t *o, plant_dvl_sample_t *out) {
  double alt = m->env.seabed > 0.0 ? m->env.seabed - o->depth : -1.0;
  /* draw the noise every time so that the stream does not depend on lock */
  double n[4];
  for (int i = 0; i < 4; i++)
    n[i] = plant_rng_gauss(&st->rng_dvl);
  out->valid = alt >= sp->dvl_min_alt && alt <= sp->dvl_max_alt && o->submerged >= 1.0;
  double R[3][3], q[4];
  plant_quat_from_euler(o->roll, o->pitch, o->yaw, q);
  la_quat_to_R(q, R);
  for (int i = 0; i < 3; i++) {
    double v = R[0][i] * o->vel_ned[0] + R[1][i] * o->vel_ned[1] + R[2][i] * o->vel_ned[2];
    out->vel[i] = out->valid ? v + sp->dvl_noise * n[i] : 0.0;
  }
  out->altitude = out->valid ? alt + sp->dvl_alt_noise * n[3] : 0.0;
}

void plant_sample_gps(plant_sensors_t *st, const plant_sensor_params_t *sp, const plant_model_t *m,
                      const plant_state_t *s, const plant_outputs_t *o, plant_gps_sample_t *out) {
  (void)m;
  (void)o;
  double R[3][3];
  la_quat_to_R(s->quat, R);
  double a[3];
  for (int i = 0; i < 3; i++)
    a[i] = s->pos[i] + R[i][0] * sp->gps_antenna[0] + R[i][1] * sp->gps_antenna[1] +
           R[i][2] * sp->gps_antenna[2];
  double nn = plant_rng_gauss(&st->rng_gps), ne = plant_rng_gauss(&st->rng_gps);
  if (a[2] >= 0.0) { /* antenna under water: no fix */
    memset(out, 0, sizeof *out);
    return;
  }
  const double Re = 6371000.0;
  double north = a[0] + sp->gps_noise * nn, east = a[1] + sp->gps_noise * ne;
  out->fix = 2;
  out->lat = sp->origin_lat + north / Re;
  out->lon = sp->origin_lon + east / (Re * cos(sp->origin_lat));
  out->satellites = 9;
  out->hdop = 0.9;
}

void plant_battery_step(plant_sensors_t *st, const plant_sensor_params_t *sp,
                        const plant_model_t *m, const plant_state_t *s, double dt,
                        plant_battery_sample_t *out) {
  double P = sp->hotel_power;
  if (st->have_prev && dt > 0.0) {
    double dv = s->ballast - st->prev_ballast;
    if (dv != 0.0) {
      double z = s->pos[2] > 0.0 ? s->pos[2] : 0.0;
      plant_water_t w; /* against the sea pressure */
      plant_water_at(m, z, &w);
      double pg = w.p;
      P += sp->pump_idle_power;
      if (dv > 0.0 && sp->pump_efficiency > 0.0) P += pg * dv / dt / sp->pump_efficiency;
    }
    if (s->shifter != st->prev_shifter) P += sp->shifter_power;
    if (s->rudder != st->prev_rudder) P += sp->rudder_power;
  }
  double n = fabs(s->rpm);
  if (n > 1.0) P += sp->thruster_idle + sp->thruster_k * n * n * n;
  st->prev_ballast = s->ballast;
  st->prev_shifter = s->shifter;
  st->prev_rudder = s->rudder;
  st->have_prev = 1;
  st->energy -= P * dt;
  if (st->energy < 0.0) st->energy = 0.0;
  double frac = sp->battery_energy > 0.0 ? st->energy / sp->battery_energy : 0.0;
  double voc = sp->battery_v_empty + (sp->battery_v_full - sp->battery_v_empty) * frac;
  double disc = voc * voc - 4.0 * P * sp->battery_resistance;
  double v = disc > 0.0 ? 0.5 * (voc + sqrt(disc)) : 0.5 * voc;
  out->voltage = v;
  out->current = v > 0.0 ? P / v : 0.0;
  out->energy = st->energy;
  out->power = P;
}
