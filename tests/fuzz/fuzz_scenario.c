/* Fuzz target: the scenario loader (bench_scenario_load: libyaml pass, libcyaml
 * schema, quantities, names, conditions, checks, the vehicle and power
 * supply files it names).  Oracles: no crash or sanitizer report; an
 * error has a message and leaves the output untouched. */
#include "fuzz_file.h"

#include "hug/bench_scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check(const char *path) {
  char err[768];
  static scn_scenario_t s;
  memset(&s, 0x5A, sizeof s);
  err[0] = '\0';
  int rc = bench_scenario_load(path, &s, err, sizeof err);
  if (rc != SCN_OK) {
    if (err[0] == '\0') abort();
    for (size_t i = 0; i < sizeof s; i++)
      if (((unsigned char *)&s)[i] != 0x5A) abort();
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  return fuzz_with_file(data, size, check);
}
