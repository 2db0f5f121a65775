/* hugbench dbc: the CAN protocol as a DBC file, its bus load, and a check
 * of a committed DBC against the table. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "hug/bench_input.h"
#include "hug/can_io.h"

static void dbc_help(void) {
  printf("usage: hugbench dbc [--out FILE | --check FILE | --load]\n"
         "\n"
         "Writes the HUG CAN protocol (the message table in\n"
         "can_io/include/hug/canio_messages.def) as a DBC file, readable by cantools,\n"
         "canmatrix, SavvyCAN and CANalyzer.\n"
         "\n"
         "  --out FILE    write to FILE (default: standard output)\n"
         "  --check FILE  compare FILE with what the table generates; exit 1 if it differs\n"
         "  --load        print the bus load of every message at its default rate\n"
         "                (worst-case bit stuffing, 500 kbit/s)\n"
         "  --help        this text\n"
         "\n"
         "Exit status: 0 written, or --check: FILE is what the table generates; 1 --check:\n"
         "             FILE differs (the first line that does is named); 2 bad command line;\n"
         "             3 --check: FILE is missing, not a regular file or too large;\n"
         "             4 the output cannot be written.\n");
}

static int print_load(void) {
  printf("%-16s %5s %3s %7s %5s %9s %7s\n", "message", "id", "len", "period", "bits", "bit/s",
         "load");
  printf("%-16s %5s %3s %7s %5s %9s %7s\n", "", "", "B", "ms", "worst", "", "%");
  for (int i = 0; i < CANIO_MSG_COUNT; i++) {
    const canio_message_t *m = &canio_messages[i];
    unsigned bits = canio_frame_bits_worst(m->len);
    printf("%-16s 0x%03X %3u %7u %5u %9.0f %7.3f\n", m->name, m->id, m->len, m->cycle_ms, bits,
           bits * 1000.0 / m->cycle_ms, 100.0 * canio_bus_load_message(i));
  }
  printf("%-16s %5s %3s %7s %5s %9.0f %7.3f\n", "total", "", "", "", "",
         canio_bus_load_total() * CANIO_BITRATE, 100.0 * canio_bus_load_total());
  return BENCH_EXIT_OK;
}

static int check(const char *path) {
  char why[128];
  FILE *f = bench_input_fopen(path, 16LL << 20, NULL, why, sizeof why);
  if (!f) {
    fprintf(stderr, "hugbench dbc: %s: %s\n", path, why);
    return BENCH_EXIT_INPUT;
  }
  FILE *g = tmpfile();
  if (!g || canio_dbc_write(g) != 0) {
    fprintf(stderr, "hugbench dbc: cannot generate the DBC\n");
    fclose(f);
    if (g) fclose(g);
    return BENCH_EXIT_OUTPUT;
  }
  rewind(g);
  int line = 1, a, b;
  do {
    a = fgetc(f);
    b = fgetc(g);
    if (a != b) {
      fprintf(stderr,
              "hugbench dbc: %s:%d: differs from the message table; regenerate it with "
              "'hugbench dbc --out %s'\n",
              path, line, path);
      fclose(f);
      fclose(g);
      return BENCH_EXIT_FAIL;
    }
    if (a == '\n') line++;
  } while (a != EOF);
  fclose(f);
  fclose(g);
  printf("hugbench dbc: %s matches the message table (%d messages)\n", path, CANIO_MSG_COUNT);
  return BENCH_EXIT_OK;
}

int cmd_dbc(int argc, char **argv) {
  static const struct option opts[] = {{"out", required_argument, 0, 'o'},
                                       {"check", required_argument, 0, 'c'},
                                       {"load", no_argument, 0, 'l'},
                                       {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
  const char *out = NULL, *chk = NULL;
  int load = 0, c;
  optind = 1;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
    case 'o':
      out = optarg;
      break;
    case 'c':
      chk = optarg;
      break;
    case 'l':
      load = 1;
      break;
    case 'h':
      dbc_help();
      return BENCH_EXIT_OK;
    default:
      return BENCH_EXIT_USAGE;
    }
  }
  if (optind < argc) {
    fprintf(stderr, "hugbench dbc: unexpected argument '%s'\n", argv[optind]);
    return BENCH_EXIT_USAGE;
  }
  if (load) return print_load();
  if (chk) return check(chk);
  cli_out_t o;
  FILE *f = cli_out_open("hugbench dbc", &o, out ? out : "-", 1);
  if (!f) return BENCH_EXIT_OUTPUT;
  return cli_out_close("hugbench dbc", &o, canio_dbc_write(f) == 0) == 0 ? BENCH_EXIT_OK
                                                                         : BENCH_EXIT_OUTPUT;
}
