/* hugbench modbus-map: the bench's Modbus register map (bench/MODBUS.md). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "hug/bench_mbio.h"

int cmd_modbus_map(int argc, char **argv) {
  int md = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--markdown"))
      md = 1;
    else if (!strcmp(argv[i], "--csv"))
      md = 0;
    else if (!strcmp(argv[i], "--help")) {
      printf("usage: hugbench modbus-map [--csv|--markdown]\n"
             "\n"
             "Prints the register map that `hugbench run|test --modbus` serves (version 2, input "
             "register MAP_VERSION):\n"
             "as CSV (default; the machine-readable bench/modbus-map.csv) or as the Markdown\n"
             "table of bench/MODBUS.md.\n");
      return BENCH_EXIT_OK;
    } else {
      fprintf(stderr, "hugbench modbus-map: unknown option '%s'\n", argv[i]);
      return BENCH_EXIT_USAGE;
    }
  }
  bench_mbio_map_write(stdout, md);
  return BENCH_EXIT_OK;
}
