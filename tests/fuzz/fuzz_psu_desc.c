/* Fuzz target: the bench power supply's description loader
 * (bench_psu_desc_load).  Oracles: no crash or sanitizer report; an error has a
 * message and leaves the output untouched; a description that loads has
 * its required functions, and every value encodes and decodes. */
#include "fuzz_file.h"

#include <math.h>

#include "hug/bench_psu.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check(const char *path) {
  char err[MBIO_PSU_ERROR_MAX + 64];
  bench_psu_desc_t d;
  memset(&d, 0x5A, sizeof d);
  err[0] = '\0';
  int rc = bench_psu_desc_load(path, &d, err, sizeof err);
  if (rc != MBIO_PSU_OK) {
    if (err[0] == '\0') abort();
    for (size_t i = 0; i < sizeof d; i++)
      if (((unsigned char *)&d)[i] != 0x5A) abort();
  } else {
    for (int f = 0; f < MBIO_PSU_NFUNC; f++) {
      const bench_psu_desc_reg_t *r = &d.reg[f];
      if (!r->present) {
        if (f != MBIO_PSU_POWER) abort();
        continue;
      }
      if (r->kind == MBIO_PSU_COIL) continue;
      uint16_t w[2];
      double back;
      if (bench_psu_desc_encode(r, 1.0, 1, w) != MBIO_PSU_OK) abort();
      if (bench_psu_desc_decode(r, w, &back) != MBIO_PSU_OK || !isfinite(back)) abort();
    }
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  return fuzz_with_file(data, size, check);
}
