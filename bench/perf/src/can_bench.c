/* can_bench: cost of the generic, table-driven pack + unpack per frame,
 * against a hand-written pack + unpack of the same message measured in the
 * same run (the baseline), as a ratio.
 *
 * usage: can_bench
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hug/can_io.h"
#include "measure.h"

#define BATCHES 31
#define N 200000

static volatile double sink;

/* Hand-coded IMU_ATTITUDE: the same bytes, no table. */
static void hand_pack(const double *v, uint8_t ctr, canio_frame_t *f) {
  memset(f, 0, sizeof *f);
  f->id = 0x210;
  f->len = 8;
  int16_t r = (int16_t)lround(v[2] / 0.01), p = (int16_t)lround(v[3] / 0.01);
  uint16_t h = (uint16_t)lround(v[4] / 0.01);
  f->data[1] = ctr;
  f->data[2] = (uint8_t)((uint16_t)r & 0xFF);
  f->data[3] = (uint8_t)((uint16_t)r >> 8);
  f->data[4] = (uint8_t)((uint16_t)p & 0xFF);
  f->data[5] = (uint8_t)((uint16_t)p >> 8);
  f->data[6] = (uint8_t)(h & 0xFF);
  f->data[7] = (uint8_t)(h >> 8);
  f->data[0] = canio_e2e_crc(f->id, f->data, 8);
}

static void hand_unpack(const canio_frame_t *f, double *v) {
  v[0] = f->data[0];
  v[1] = f->data[1] & 0x0F;
  v[2] = (int16_t)(f->data[2] | f->data[3] << 8) * 0.01;
  v[3] = (int16_t)(f->data[4] | f->data[5] << 8) * 0.01;
  v[4] = (uint16_t)(f->data[6] | f->data[7] << 8) * 0.01;
}

typedef void (*round_fn)(int i, double *v, double *o);

static void generic_round(int i, double *v, double *o) {
  canio_frame_t f;
  v[2] = (i % 3000) * 0.01;
  canio_pack(CANIO_MSG_IMU_ATTITUDE, v, (uint8_t)(i & 15), &f);
  canio_unpack(&f, o);
}

static void hand_round(int i, double *v, double *o) {
  canio_frame_t f;
  v[2] = (i % 3000) * 0.01;
  hand_pack(v, (uint8_t)(i & 15), &f);
  hand_unpack(&f, o);
}

static double median_ns(round_fn fn) {
  double t[BATCHES];
  double v[CANIO_MAX_SIGNALS] = {0, 0, 1.0, -2.0, 123.0}, o[CANIO_MAX_SIGNALS];
  for (int b = 0; b < BATCHES; b++) {
    double t0 = measure_now_ns();
    for (int i = 0; i < N; i++) {
      fn(i, v, o);
      sink += o[2];
    }
    t[b] = (measure_now_ns() - t0) / N;
  }
  return measure_median(t, BATCHES);
}

int main(void) {
  /* the two must agree before their speed is compared */
  double v[CANIO_MAX_SIGNALS] = {0, 0, 1.23, -4.56, 359.99}, o[CANIO_MAX_SIGNALS];
  canio_frame_t a, b;
  canio_pack(CANIO_MSG_IMU_ATTITUDE, v, 7, &a);
  hand_pack(v, 7, &b);
  if (memcmp(&a, &b, sizeof a) != 0) {
    fprintf(stderr, "can_bench: hand-coded and generic frames differ\n");
    return 1;
  }
  hand_unpack(&a, o);
  double g = median_ns(generic_round), h = median_ns(hand_round);
  printf("can_bench: IMU_ATTITUDE (3 x 16-bit signals + CRC + counter), %d batches of %d, median\n",
         BATCHES, N);
  printf("  generic pack + unpack      %7.1f ns per frame\n", g);
  printf("  hand-coded pack + unpack   %7.1f ns per frame (baseline)\n", h);
  printf("  ratio generic / hand-coded %7.2f\n", g / h);
  return 0;
}
