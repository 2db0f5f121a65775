/*
 * hug/plant_sensors.h - synthetic sensors of the HUG: IMU, pressure/depth,
 * DVL, GPS, battery, leak; and the seeded random streams they draw from.
 *
 * Pure C11 + libm like the plant: no I/O, no clock, no allocation; every
 * object is caller-owned.  Each noise source has its own stream, seeded from
 * the run's seed and the stream's number, so that the same seed gives the
 * same samples bit for bit, and adding a source does not change the others.
 * Outputs are SI (m, s, rad, Pa, K-less degC for temperature, V, A, J).
 */
#ifndef HUG_PLANT_SENSORS_H
#define HUG_PLANT_SENSORS_H

#include <stdint.h>

#include "hug/plant.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- random streams (xoshiro256**, seeded with splitmix64) ------------- */
typedef struct {
  uint64_t s[4];
  double spare; /* the second normal deviate of Box-Muller */
  int has_spare;
} plant_rng_t;

/* Seeds stream `stream` of run seed `seed`. */
void plant_rng_seed(plant_rng_t *r, uint64_t seed, uint64_t stream);
uint64_t plant_rng_next(plant_rng_t *r);
/* Uniform in [0, 1). */
double plant_rng_uniform(plant_rng_t *r);
/* Standard normal. */
double plant_rng_gauss(plant_rng_t *r);

/* ---- seawater pressure and depth (UNESCO 1983, Fofonoff & Millard) ---- */
/* Depth (m) from sea pressure p (Pa above atmospheric) at latitude lat. */
double plant_unesco_depth(double p, double lat);
/* Sea pressure (Pa) at depth z (m): the inverse of plant_unesco_depth. */
double plant_unesco_pressure(double z, double lat);

#define PLANT_ATMOSPHERE 101325.0 /* Pa */

/* ---- parameters ----------------------------------------------------------- */
typedef struct {
  /* IMU */
  double imu_period;       /* s */
  double imu_att_noise;    /* rad, 1 sigma */
  double imu_gyro_noise;   /* rad/s, 1 sigma per sample */
  double imu_gyro_bias_rw; /* rad/s/sqrt(s), bias random walk */
  double imu_gyro_bias0;   /* rad/s, initial bias 1 sigma */
  double imu_accel_noise;  /* m/s^2 */
  double imu_latency;      /* s from sample to frame on the bus */
  /* pressure / depth */
  double depth_period;                         /* s */
  double depth_noise;                          /* Pa, 1 sigma */
  double depth_quantum;                        /* Pa, resolution of the transducer */
  double depth_latitude;                       /* rad, for UNESCO */
  int depth_unesco;                            /* 1: depth by UNESCO 1983; 0: p / (rho g) */
  double temp_surface, temp_deep, thermocline; /* degC, degC, m (e-folding) */
  double temp_noise;                           /* degC */
  /* (temp_*, thermocline: the in-situ temperature read without a water
   * column; with one, the column's, plant_sample_depth) */
  double depth_latency; /* s */
  /* DVL */
  double dvl_period;               /* s */
  double dvl_noise;                /* m/s, per axis */
  double dvl_min_alt, dvl_max_alt; /* m: bottom lock within this range */
  double dvl_alt_noise;            /* m */
  double dvl_latency;              /* s */
  /* GPS */
  double gps_period;             /* s */
  double gps_noise;              /* m, horizontal 1 sigma */
  double gps_antenna[3];         /* antenna in body axes, m (above the hull: z < 0) */
  double origin_lat, origin_lon; /* rad, of the NED origin */
  double gps_latency;            /* s */
  /* leak detectors: none is wet unless a fault (a scenario) says so */
  /* battery */
  double battery_energy;                  /* J when full */
  double battery_v_full, battery_v_empty; /* V open circuit */
  double battery_resistance;              /* ohm */
  double hotel_power;                     /* W: electronics and sensors */
  double pump_efficiency;                 /* 0..1: hydraulic power p dV/dt over electric power */
  double pump_idle_power;                 /* W while pumping, besides the hydraulic work */
  double shifter_power;                   /* W while moving */
  double rudder_power;                    /* W while moving */
  double thruster_k;                      /* W per (rpm^3): propeller power */
  double thruster_idle;                   /* W while the motor turns */
} plant_sensor_params_t;

/* Defaults close to the figures: IMU 100 Hz, depth 10 Hz, DVL 5 Hz
 * (0.5-80 m, 5 mm/s), GPS 1 Hz. */
void plant_sensor_params_default(plant_sensor_params_t *sp);

/* ---- samples -------------------------------------------------------------- */
typedef struct {
  double roll, pitch, heading; /* rad, heading in [0, 2 pi) */
  double rate[3];              /* rad/s, body */
  double accel[3];             /* specific force, body, m/s^2 (at rest: -g on z) */
} plant_imu_sample_t;

typedef struct {
  double pressure;    /* Pa, absolute */
  double depth;       /* m, as the sensor computes it */
  double temperature; /* degC, in-situ (ITS-90): with a water column,
                         plant_sw_t_from_ct of its CT and SA at the sea
                         pressure, plus the noise */
} plant_depth_sample_t;

typedef struct {
  int valid;       /* bottom lock */
  double vel[3];   /* over ground, body axes, m/s */
  double altitude; /* m */
} plant_dvl_sample_t;

typedef struct {
  int fix;         /* 0 none, 2 3D */
  double lat, lon; /* rad */
  int satellites;
  double hdop;
} plant_gps_sample_t;

typedef struct {
  double voltage; /* V at the terminals */
  double current; /* A, discharge positive */
  double energy;  /* J remaining */
  double power;   /* W drawn now */
} plant_battery_sample_t;

/* State of all sensor models of one vehicle (caller-owned). */
typedef struct {
  plant_rng_t rng_att, rng_gyro, rng_bias, rng_acc, rng_depth, rng_temp, rng_dvl, rng_gps;
  double gyro_bias[3];
  double energy; /* J remaining */
  double prev_ballast, prev_shifter, prev_rudder;
  int have_prev;
} plant_sensors_t;

/* Seeds every stream from `seed`; full battery. */
void plant_sensors_init(plant_sensors_t *st, const plant_sensor_params_t *sp, uint64_t seed);

/* Samples (each advances its own streams only). `o` is plant_outputs() of
 * the state.  dt is the time since the previous sample of that sensor (for
 * the bias random walk). */
void plant_sample_imu(plant_sensors_t *st, const plant_sensor_params_t *sp, const plant_model_t *m,
                      const plant_outputs_t *o, double dt, plant_imu_sample_t *out);
void plant_sample_depth(plant_sensors_t *st, const plant_sensor_params_t *sp,
                        const plant_model_t *m, const plant_outputs_t *o,
                        plant_depth_sample_t *out);
void plant_sample_dvl(plant_sensors_t *st, const plant_sensor_params_t *sp, const plant_model_t *m,
                      const plant_outputs_t *o, plant_dvl_sample_t *out);
void plant_sample_gps(plant_sensors_t *st, const plant_sensor_params_t *sp, const plant_model_t *m,
                      const plant_state_t *s, const plant_outputs_t *o, plant_gps_sample_t *out);
/* Integrates the battery over dt with the actuators' motion since the last
 * call and returns the battery's state. */
void plant_battery_step(plant_sensors_t *st, const plant_sensor_params_t *sp,
                        const plant_model_t *m, const plant_state_t *s, double dt,
                        plant_battery_sample_t *out);

#ifdef __cplusplus
}
#endif
#endif
