/* The command line of a run (bench/cli private): the options that `run`,
 * `test` and `suite` share (getopt codes 0x1001-0x1201, their help texts and
 * parsers, into a bench_session_opts_t), and what the program makes of a run: the
 * stop token its signal handlers set, the exit code of a run's outcome, and
 * the run's messages on stderr.  run_options.c. */
#ifndef HUG_CLI_RUN_OPTIONS_H
#define HUG_CLI_RUN_OPTIONS_H

#include <getopt.h>

#include "bench_exit.h"
#include "hug/bench_session.h"

#define CLI_LOCKSTEP_TIMEOUT_HELP                                                                  \
  "  --lockstep-timeout S  lockstep: wall time to wait for the controller's answer to a\n"         \
  "                       cycle (and for the start handshake); then the run ends as an\n"          \
  "                       error, exit 7 (default 60; below 1e6).  A bound, not a pace:\n"          \
  "                       the bench goes on as soon as the answer is there\n"

/* (a printf format: its percent signs are doubled) */
#define CLI_RT_LIMITS_HELP                                                                         \
  "  --max-overruns N|P%%\n"                                                                       \
  "                       realtime: the most overruns (steps that ended more than a\n"             \
  "                       step period late) a run may have: a count, or a percentage\n"            \
  "                       of the wake-ups (default 1%%); more, and the run's verdict is\n"         \
  "                       error \"not real time\", exit 8\n"                                       \
  "  --max-latency S      realtime: the latest a wake-up may be (default: the control\n"           \
  "                       period, 0.1 s); later, the same\n"

/* Parses --max-overruns (getopt code 0x1100) or --max-latency (0x1101) into
 * o->rt_limits.  Returns 1 when it took it, 0 when the code is neither, -1
 * on a bad value (printed on stderr, naming the option). */
int cli_rt_limits_option(bench_session_opts_t *o, int code, const char *arg);
#define CLI_RT_LIMITS_LONGOPTS                                                                     \
  {"max-overruns", required_argument, 0, 0x1100}, {                                                \
    "max-latency", required_argument, 0, 0x1101                                                    \
  }

/* (a printf format) */
#define CLI_CAN_HELP                                                                               \
  "  --bitrate RATE       a real CAN interface's bitrate (bit/s: 500000, 500k, 1M): set it\n"      \
  "                       (with --restart-ms) when the interface runs otherwise, check it\n"       \
  "                       when it does; a bitrate other than the protocol's (hug.dbc: 500k)\n"     \
  "                       is refused.  On vcan these do not apply (the summary says so)\n"         \
  "  --restart-ms MS      with --bitrate: the controller's automatic restart after bus-off\n"      \
  "                       (default 100; 0: none)\n"

/* Parses --bitrate (getopt code 0x1200) or --restart-ms (0x1201) into o.
 * Returns 1 when it took it, 0 when the code is neither, -1 on a bad value
 * (printed on stderr, naming the option: a disagreeing bitrate is refused here). */
int cli_can_option(bench_session_opts_t *o, int code, const char *arg);
#define CLI_CAN_LONGOPTS                                                                           \
  {"bitrate", required_argument, 0, 0x1200}, {                                                     \
    "restart-ms", required_argument, 0, 0x1201                                                     \
  }

#define CLI_DDS_LONGOPTS                                                                           \
  {"dds-domain", required_argument, 0, 0x1001}, {"dds-config", required_argument, 0, 0x1002},      \
      {"dds-rate", required_argument, 0, 0x1003}, {"ros2-names", no_argument, 0, 0x1004},          \
      {"native-names", no_argument, 0, 0x100D}, {"no-dds", no_argument, 0, 0x1005},                \
      {"modbus", no_argument, 0, 0x1006}, {"modbus-listen", required_argument, 0, 0x1007},         \
      {"modbus-rtu", required_argument, 0, 0x1008},                                                \
      {"modbus-clients", required_argument, 0, 0x100A},                                            \
      {"modbus-idle", required_argument, 0, 0x100B}, {"max-pause", required_argument, 0, 0x100C},  \
  {                                                                                                \
    "trace-clock", required_argument, 0, 0x1009                                                    \
  }
#define CLI_DDS_HELP                                                                               \
  "  --dds-domain N       DDS domain id (default: 0, or CYCLONEDDS_URI's)\n"                       \
  "  --dds-config URI     Cyclone DDS configuration (XML or file://PATH; default\n"                \
  "                       CYCLONEDDS_URI; without either, loopback only: every socket\n"           \
  "                       on 127.0.0.1 or bound to lo).  To publish on a network, name\n"          \
  "                       its interface and peers here (dds/README.md)\n"                          \
  "  --dds-rate HZ        vehicle state samples per simulated second (default 50)\n"               \
  "  --ros2-names         ROS 2 topic and type names (rt/hugbench/..., hugbench_msgs), and\n"      \
  "                       the standard ROS 2 messages: rt/hugbench/imu, depth, gps, odom\n"        \
  "  --native-names       with --ros2-names: the native names as well (both namings)\n"            \
  "  --no-dds             publish nothing on DDS\n"                                                \
  "  --modbus             serve the Modbus register map (bench/MODBUS.md) on 127.0.0.1:1502\n"     \
  "  --modbus-listen ADDR:PORT  the same on another address or port (0: any free port)\n"          \
  "  --modbus-rtu DEV[:BAUD[:PARITY[:SLAVE]]]  the same over Modbus RTU on a serial\n"             \
  "                       device (default 19200, E (N/E/O), 8 data bits, 1 stop, slave 1)\n"       \
  "  --modbus-clients N   Modbus TCP clients at once, 1..256 (default 32): a new client\n"         \
  "                       takes the slot of the one quiet longest\n"                               \
  "  --modbus-idle S      drop a Modbus TCP client silent for S seconds (default 60;\n"            \
  "                       0: never)\n"                                                             \
  "  --max-pause S        a Modbus PAUSE longer than S seconds of wall time ends the run\n"        \
  "                       as an error (default 600; 0: no limit)\n"                                \
  "  --trace-clock wall|sim  trace.log's timestamps: the wall clock, or simulated time\n"          \
  "                       (canplayer then replays at the simulated pace); default sim\n"           \
  "                       in lockstep, wall in real time\n"

/* Parses a DDS option of `run`, `test` and `suite` (--dds-domain N,
 * --dds-config URI, --dds-rate HZ, --ros2-names, --native-names, --no-dds, the Modbus
 * options, --max-pause and --trace-clock) by its getopt code (see
 * CLI_DDS_LONGOPTS) into o (the strings copied: o->dds_opts.config points at
 * arg, which must outlive o).  Returns 1 when it took it, 0 when the code is
 * not a DDS option, -1 on a bad value (printed on stderr). */
int cli_dds_option(bench_session_opts_t *o, int code, const char *arg);

/* The exit code of a run's outcome: status SES_OK or a SES_E* code
 * (hug/bench_session.h), sig the stop token's signal for SES_EINTR
 * (BENCH_EXIT_SIGNAL + sig).  A ses_code_fn (bench_session_opts_t.code). */
int cli_exit_code(int status, int sig);

/* The program's stop request, one atomic for the process: cli_request_stop()
 * (async-signal-safe: the signal handlers of run, test and suite call it)
 * sets it to sig unless a signal set it already; cli_stop_token() is what a
 * run reads (bench_session_opts_t.stop). */
void cli_request_stop(int sig);
const _Atomic int *cli_stop_token(void);

/* Runs o as the program does (bench_session_run()): its messages on stderr (o->log),
 * the program's stop token (o->stop) and exit codes in its summary (o->code)
 * are set in o; the summary goes to o->console as the caller set it.  An
 * error that ended the run is printed on stderr ("hugbench: ...").  Returns
 * the exit code and fills *res (may be NULL). */
int cli_run(bench_session_opts_t *o, bench_session_result_t *res);

/* bench_session_validate() as cli_run() runs: the error printed; returns the exit code. */
int cli_validate(bench_session_opts_t *o);

/* bench_session_lock_dir() with the error printed on stderr ("hugbench: DIR is in use
 * by another hugbench ..."): the descriptor, or < 0 (the caller exits
 * BENCH_EXIT_OUTPUT). */
int cli_lock_dir(const char *dir);

#endif
