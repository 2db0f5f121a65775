/* The command line of a run (run_options.h): the options run, test and
 * suite share, parsed into a bench_session_opts_t (its own strings: two option sets
 * in one process are independent); the stop token; a run's outcome as the
 * program's exit code and its messages on stderr. */
#include <math.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hug/canio_ctl.h"
#include "run_options.h"

/* --modbus-listen ADDRESS:PORT.  1, or -1 (printed). */
static int modbus_listen_option(bench_session_opts_t *o, const char *arg) {
  char *end = NULL;
  const char *colon = strrchr(arg, ':');
  long port = colon ? strtol(colon + 1, &end, 10) : -1;
  if (!colon || *end || port < 0 || port > 65535 || colon == arg ||
      (size_t)(colon - arg) >= sizeof o->mb_host) {
    fprintf(stderr, "hugbench: --modbus-listen: '%s' is not ADDRESS:PORT\n", arg);
    return -1;
  }
  memcpy(o->mb_host, arg, (size_t)(colon - arg));
  o->mb_host[colon - arg] = '\0';
  o->modbus = 1;
  o->mb_port = (int)port;
  return 1;
}

/* --modbus-rtu DEVICE[:BAUD[:PARITY[:SLAVE]]].  1, or -1 (printed). */
static int modbus_rtu_option(bench_session_opts_t *o, const char *arg) {
  char *end = NULL;
  char dev[sizeof o->mb_rtu];
  char *f[4] = {NULL, NULL, NULL, NULL};
  long baud = 19200, slave = 1;
  char parity = 'E';
  int n = 0, ok = strlen(arg) < sizeof dev;
  if (ok) {
    snprintf(dev, sizeof dev, "%s", arg);
    char *p = dev;
    for (; n < 4 && p; n++) {
      f[n] = p;
      p = strchr(p, ':');
      if (p) *p++ = '\0';
    }
    ok = f[0][0] != '\0' && !p; /* p: a fifth field */
  }
  if (ok && f[1]) {
    baud = strtol(f[1], &end, 10);
    ok = *f[1] && !*end && baud >= 300 && baud <= 4000000;
  }
  if (ok && f[2]) {
    parity = f[2][0];
    ok = (parity == 'N' || parity == 'E' || parity == 'O') && f[2][1] == '\0';
  }
  if (ok && f[3]) {
    slave = strtol(f[3], &end, 10);
    ok = *f[3] && !*end && slave >= 1 && slave <= 247;
  }
  if (!ok) {
    fprintf(stderr,
            "hugbench: --modbus-rtu: '%s' is not DEVICE[:BAUD[:PARITY[:SLAVE]]] (parity N, E "
            "or O; slave 1..247)\n",
            arg);
    return -1;
  }
  memcpy(o->mb_rtu, dev, sizeof o->mb_rtu); /* the device: the first field */
  o->mb_rtu_baud = (int)baud;
  o->mb_rtu_parity = parity;
  o->mb_rtu_slave = (int)slave;
  return 1;
}

int cli_dds_option(bench_session_opts_t *o, int code, const char *arg) {
  char *end = NULL;
  double x = 0.0;
  switch (code) {
  case 0x1001:
    x = strtod(arg, &end);
    if (*end || x < 0 || x > 230 || x != floor(x)) {
      fprintf(stderr, "hugbench: --dds-domain: '%s' is not a domain id 0..230\n", arg);
      return -1;
    }
    o->dds_opts.domain = (int)x;
    return 1;
  case 0x1002:
    o->dds_opts.config = arg;
    return 1;
  case 0x1003:
    x = strtod(arg, &end);
    if (*end || !(x > 0 && x <= 1000)) {
      fprintf(stderr, "hugbench: --dds-rate: '%s' is not in (0, 1000] Hz\n", arg);
      return -1;
    }
    o->dds_rate = x;
    return 1;
  /* --ros2-names with --native-names, in either order: both namings */
  case 0x1004:
    o->dds_opts.naming = o->dds_native ? DDSPUB_NAMES_BOTH : DDSPUB_NAMES_ROS2;
    return 1;
  case 0x100D:
    o->dds_native = 1;
    if (o->dds_opts.naming == DDSPUB_NAMES_ROS2) o->dds_opts.naming = DDSPUB_NAMES_BOTH;
    return 1;
  case 0x1005:
    o->dds = 0;
    return 1;
  case 0x1006:
    o->modbus = 1;
    return 1;
  case 0x1007:
    return modbus_listen_option(o, arg);
  case 0x1009:
    if (!strcmp(arg, "wall"))
      o->trace_clock = SES_TRACE_WALL;
    else if (!strcmp(arg, "sim"))
      o->trace_clock = SES_TRACE_SIM;
    else {
      fprintf(stderr, "hugbench: --trace-clock: '%s' is not wall or sim\n", arg);
      return -1;
    }
    return 1;
  case 0x1008: /* DEVICE[:BAUD[:PARITY[:SLAVE]]] */
    return modbus_rtu_option(o, arg);
  case 0x100A:
    x = strtod(arg, &end);
    if (end == arg || *end || !(x >= 1 && x <= 256) || x != floor(x)) {
      fprintf(stderr, "hugbench: --modbus-clients: '%s' is not a whole number 1..256\n", arg);
      return -1;
    }
    o->mb_clients = (int)x;
    return 1;
  case 0x100B:
  case 0x100C:
    x = strtod(arg, &end);
    if (end == arg || *end || !(x >= 0 && x <= 1e6)) {
      fprintf(stderr, "hugbench: %s: '%s' is not a number of seconds 0..1e6\n",
              code == 0x100B ? "--modbus-idle" : "--max-pause", arg);
      return -1;
    }
    if (code == 0x100B)
      o->mb_idle = x;
    else
      o->max_pause = x;
    return 1;
  default:
    return 0;
  }
}

int cli_rt_limits_option(bench_session_opts_t *o, int code, const char *arg) {
  char err[256], *end = NULL;
  if (code == 0x1100) {
    if (bench_rt_limits_parse_overruns(arg, &o->rt_limits, err, sizeof err) != 0) {
      fprintf(stderr, "hugbench: --max-overruns: %s\n", err);
      return -1;
    }
    return 1;
  }
  if (code != 0x1101) return 0;
  double x = strtod(arg, &end);
  if (end == arg || *end || !(x > 0.0 && x <= 3600.0)) {
    fprintf(stderr, "hugbench: --max-latency: '%s' is not a number of seconds in (0, 3600]\n", arg);
    return -1;
  }
  o->rt_limits.max_latency = x;
  return 1;
}

int cli_can_option(bench_session_opts_t *o, int code, const char *arg) {
  char err[320], *end = NULL;
  if (code == 0x1200) {
    uint32_t bps = 0;
    if (canio_bitrate_parse(arg, &bps, err, sizeof err) != 0 ||
        canio_bitrate_check(bps, err, sizeof err) != 0) {
      fprintf(stderr, "hugbench: --bitrate %s: %s\n", arg, err);
      return -1;
    }
    o->bitrate = bps;
    return 1;
  }
  if (code != 0x1201) return 0;
  long ms = strtol(arg, &end, 10);
  if (end == arg || *end || ms < 0 || ms > 60000) {
    fprintf(stderr, "hugbench: --restart-ms: '%s' is not a number of milliseconds in 0..60000\n",
            arg);
    return -1;
  }
  o->restart_ms = (uint32_t)ms;
  return 1;
}

int cli_exit_code(int status, int sig) {
  switch (status) {
  case SES_OK:
    return BENCH_EXIT_OK;
  case SES_EOPTS:
    return BENCH_EXIT_USAGE;
  case SES_EINPUT:
    return BENCH_EXIT_INPUT;
  case SES_EOUTPUT:
  case SES_ERECORD:
    return BENCH_EXIT_OUTPUT;
  case SES_ECAN:
    return BENCH_EXIT_CAN;
  case SES_EINSTRUMENT:
    return BENCH_EXIT_INSTRUMENT;
  case SES_ECONTROLLER:
    return BENCH_EXIT_CONTROLLER;
  case SES_ENOTRT:
    return BENCH_EXIT_REALTIME;
  case SES_EINTR:
    return BENCH_EXIT_SIGNAL + sig;
  case SES_EFAIL:
  case SES_ENOTDONE:
  case SES_ENOMEM:
  default:
    return BENCH_EXIT_FAIL;
  }
}

/* set by a signal handler (main thread), read by the run's threads: a
 * lock-free atomic (async-signal-safe, and no data race between threads) */
static _Atomic int g_stop;

void cli_request_stop(int sig) {
  int none = 0;
  atomic_compare_exchange_strong(&g_stop, &none, sig); /* the first signal stands */
}

const _Atomic int *cli_stop_token(void) {
  return &g_stop;
}

/* The error of a run that ended with status, as the program words it. */
static void print_error(int status, const char *err) {
  if (!err[0]) return;
  if (status == SES_ERECORD)
    fprintf(stderr, "hugbench: %s (exit %d)\n", err, cli_exit_code(status, 0));
  else if (status == SES_ENOTDONE)
    fprintf(stderr, "hugbench run: %s\n", err);
  else
    fprintf(stderr, "hugbench: %s\n", err);
}

static void program_streams(bench_session_opts_t *o) {
  o->log = stderr;
  o->stop = cli_stop_token();
  o->code = cli_exit_code;
}

int cli_run(bench_session_opts_t *o, bench_session_result_t *res) {
  char err[SES_ERR_MAX];
  bench_session_result_t r;
  program_streams(o);
  int status = bench_session_run(o, &r, err, sizeof err);
  print_error(status, err);
  if (res) *res = r;
  return cli_exit_code(status, r.stop_signal);
}

int cli_validate(bench_session_opts_t *o) {
  char err[SES_ERR_MAX];
  program_streams(o);
  int status = bench_session_validate(o, err, sizeof err);
  print_error(status, err);
  return cli_exit_code(status, 0);
}

int cli_lock_dir(const char *dir) {
  char err[SES_ERR_MAX];
  int fd = bench_session_lock_dir(dir, err, sizeof err);
  if (fd < 0) fprintf(stderr, "hugbench: %s\n", err);
  return fd;
}
