/* One bench run (bench/run): what `hugbench run` and the
 * scenario runner (`hugbench test` / `suite`) share.  A session loads the
 * vehicle, opens the bus, starts the controller, runs the clock with the
 * real-time core, executes the scenario's timeline and evaluates its
 * checks, and writes the run directory. */
#ifndef HUG_BENCH_SESSION_H
#define HUG_BENCH_SESSION_H

#include "hug/bench_eval.h"
#include "hug/bench_exit.h"
#include "hug/bench_rt.h"
#include "hug/ddspub.h"
#include "refctl.h"
#include <sys/types.h> /* pid_t */


/* The vehicle a run uses unless told otherwise (the shipped HUG). */
#define SES_DEFAULT_VEHICLE HUG_FIXTURES_DIR "/vehicles/hug200.yaml"

typedef enum {
  SES_BUS_SOCKETCAN = 0, /* a CAN interface (vcan or a real adapter) */
  SES_BUS_MEMORY         /* lockstep only: an in-process bus to an in-process reference controller */
} ses_bus_t;

typedef enum { SES_TRACE_AUTO = 0, SES_TRACE_WALL, SES_TRACE_SIM } ses_trace_clock_t;

typedef enum { SES_CTRL_NONE = 0, SES_CTRL_PROCESS, SES_CTRL_INPROC, SES_CTRL_EXTERNAL } ses_ctrl_t;

typedef struct {
  const char *out;       /* run directory (created) */
  const char *ifname;    /* SES_BUS_SOCKETCAN */
  const char *vehicle;   /* vehicle file */
  ses_bus_t bus;
  int lockstep;
  double step, duration, depth, ballast, shifter; /* s, s, m, m^3, m */
  double density;        /* <= 0: the vehicle's trim density */
  double seabed;         /* <= 0: none */
  unsigned n_water;      /* a water profile (plant_env_t.water); 0: water of `density` */
  plant_water_point_t water[PLANT_MAX_WATER_POINTS];
  const char *water_path; /* where the profile came from (run.json), or NULL */
  int start_over_ground; /* 1: at rest over the ground; 0: at rest in the water */
  unsigned n_current;
  plant_current_point_t current[PLANT_MAX_CURRENT_POINTS];
  double hb_timeout, tel_rate;
  double lockstep_timeout; /* s of wall time: lockstep waits this long for a cycle's answer
                              (and the start handshake), then ends the run (exit 7) */
  bench_rt_limits_t rt_limits; /* real time: how far the loop may fall behind; beyond, the
                                  verdict is error "not real time" (exit 8) */
  uint32_t bitrate;        /* --bitrate: bit/s the interface must run at (set when it does
                              not; must be the protocol's, hug.dbc's); 0: only read */
  uint32_t restart_ms;     /* --restart-ms: the controller's restart after bus-off (default
                              100 with --bitrate) */
  int no_trace;          /* 1: no CAN trace (trace.log stays empty) */
  int trace_clock;       /* trace.log's timestamps: SES_TRACE_AUTO (simulated time in
                            lockstep, the wall clock in real time), _WALL or _SIM */
  unsigned long long seed;
  bench_safe_action_t safe;
  int priority, cpu, until_done, quiet;
  ses_ctrl_t ctrl;
  const char *controller_cmd; /* SES_CTRL_PROCESS: the program and its arguments */
  int ctl_ready;              /* SES_CTRL_PROCESS: it takes hugctl's --ready-fd N (either
                                 clock: its ready line is waited for before the loop) */
  refctl_config_t ctl_cfg;    /* SES_CTRL_INPROC */
  bench_fault_t faults[BENCH_MAX_FAULTS]; /* fixed faults (hugbench run --fault) */
  int n_faults;
  double leak_at, ctl_stop_at; /* < 0: none */
  const scn_scenario_t *scn;   /* NULL: no timeline, no checks */
  const char *scn_path;        /* the scenario file, copied into the run directory */
  const char *scenario_id, *scenario_title;
  const char *command;         /* the command line that reproduces the run (shell-quoted;
                                  summary and run.json "command"), or NULL */
  const char *const *sets;     /* the --set KEY=VALUE applied to the scenario (run.json "sets") */
  int n_sets;
  const char *psu_desc;        /* the supply's description file instead of the scenario's
                                  (a station's own supply: --psu FILE); NULL: the scenario's */
  /* the Modbus server (bench/MODBUS.md) */
  int modbus;               /* 1: serve */
  const char *mb_host;      /* default 127.0.0.1 */
  int mb_port;              /* default 1502 */
  const char *mb_rtu;       /* --modbus-rtu: the serial device (NULL: no RTU) */
  int mb_rtu_baud;          /* default 19200 */
  char mb_rtu_parity;       /* 'N', 'E' (default) or 'O' */
  int mb_rtu_slave;         /* default 1 */
  int mb_clients;           /* TCP clients at once (--modbus-clients; default 32) */
  double mb_idle;           /* s without a whole frame before a TCP client is dropped
                               (--modbus-idle; default 60; 0: never) */
  double max_pause;         /* s of wall time a Modbus PAUSE may hold the run before it ends
                               as an error (--max-pause; default 600; 0: no limit) */
  /* live state on DDS */
  int dds;                  /* 1: publish (default) */
  ddspub_opts_t dds_opts;   /* .naming: --ros2-names, with --native-names too: both */
  int dds_native;           /* 1: --native-names was given */
  double dds_rate;          /* state samples per simulated second (default 50) */
  /* progress (may be NULL): called from the clock about twice a second of wall time */
  void (*progress)(void *ctx, double t, double duration);
  void *progress_ctx;
} ses_opts_t;

#define SES_LOCKSTEP_TIMEOUT_HELP                                                            \
  "  --lockstep-timeout S  lockstep: wall time to wait for the controller's answer to a\n"   \
  "                       cycle (and for the start handshake); then the run ends as an\n"  \
  "                       error, exit 7 (default 60; below 1e6).  A bound, not a pace:\n"   \
  "                       the bench goes on as soon as the answer is there\n"

/* (a printf format: its percent signs are doubled) */
#define SES_RT_LIMITS_HELP                                                                   \
  "  --max-overruns N|P%%\n"                                                             \
  "                       realtime: the most overruns (steps that ended more than a\n"    \
  "                       step period late) a run may have: a count, or a percentage\n"  \
  "                       of the wake-ups (default 1%%); more, and the run's verdict is\n" \
  "                       error \"not real time\", exit 8\n"                              \
  "  --max-latency S      realtime: the latest a wake-up may be (default: the control\n"   \
  "                       period, 0.1 s); later, the same\n"

/* Parses --max-overruns (getopt code 0x1100) or --max-latency (0x1101) into
 * o->rt_limits.  Returns 1 when it took it, 0 when the code is neither, -1
 * on a bad value (printed, naming the option). */
int ses_rt_limits_option(ses_opts_t *o, int code, const char *arg);
#define SES_RT_LIMITS_LONGOPTS                                                              \
  {"max-overruns", required_argument, 0, 0x1100}, {"max-latency", required_argument, 0, 0x1101}

/* (a printf format) */
#define SES_CAN_HELP                                                                        \
  "  --bitrate RATE       a real CAN interface's bitrate (bit/s: 500000, 500k, 1M): set it\n" \
  "                       (with --restart-ms) when the interface runs otherwise, check it\n" \
  "                       when it does; a bitrate other than the protocol's (hug.dbc: 500k)\n" \
  "                       is refused.  On vcan these do not apply (the summary says so)\n"   \
  "  --restart-ms MS      with --bitrate: the controller's automatic restart after bus-off\n" \
  "                       (default 100; 0: none)\n"

/* Parses --bitrate (getopt code 0x1200) or --restart-ms (0x1201) into o.
 * Returns 1 when it took it, 0 when the code is neither, -1 on a bad value
 * (printed, naming the option: a disagreeing bitrate is refused here). */
int ses_can_option(ses_opts_t *o, int code, const char *arg);
#define SES_CAN_LONGOPTS                                                                    \
  {"bitrate", required_argument, 0, 0x1200}, {"restart-ms", required_argument, 0, 0x1201}

typedef struct {
  int rc;           /* CLI exit code of the run itself (0: it ran to its end) */
  int failed;       /* checks that did not pass (or were not evaluated) */
  int verdict;      /* 0 pass, 1 fail, 2 error: the scenario's verdict */
  double simulated; /* s */
} ses_result_t;

/* 1 when trace.log carries simulated time (o->trace_clock, or its default:
 * simulated time in lockstep). */
int ses_trace_sim(const ses_opts_t *o);

/* Defaults of `hugbench run`. */
void ses_opts_default(ses_opts_t *o);

/* Parses a DDS option of `run`, `test` and `suite` (--dds-domain N,
 * --dds-config URI, --dds-rate HZ, --ros2-names, --native-names, --no-dds, the Modbus
 * options, --max-pause and --trace-clock) by its getopt
 * code (see SES_DDS_LONGOPTS).  Returns 1 when it took it, 0 when the code is
 * not a DDS option, -1 on a bad value (printed). */
int ses_dds_option(ses_opts_t *o, int code, const char *arg);
#define SES_DDS_LONGOPTS                                                                    \
  {"dds-domain", required_argument, 0, 0x1001}, {"dds-config", required_argument, 0, 0x1002}, \
      {"dds-rate", required_argument, 0, 0x1003}, {"ros2-names", no_argument, 0, 0x1004},     \
      {"native-names", no_argument, 0, 0x100D},                                           \
      {"no-dds", no_argument, 0, 0x1005}, {"modbus", no_argument, 0, 0x1006},                 \
      {"modbus-listen", required_argument, 0, 0x1007},                                       \
      {"modbus-rtu", required_argument, 0, 0x1008},                                         \
      {"modbus-clients", required_argument, 0, 0x100A},                                     \
      {"modbus-idle", required_argument, 0, 0x100B},                                        \
      {"max-pause", required_argument, 0, 0x100C},                                          \
      {"trace-clock", required_argument, 0, 0x1009}
#define SES_DDS_HELP                                                                        \
  "  --dds-domain N       DDS domain id (default: 0, or CYCLONEDDS_URI's)\n"                \
  "  --dds-config URI     Cyclone DDS configuration (XML or file://PATH; default\n"         \
  "                       CYCLONEDDS_URI; without either, loopback only: every socket\n"    \
  "                       on 127.0.0.1 or bound to lo).  To publish on a network, name\n"  \
  "                       its interface and peers here (dds/README.md)\n"                  \
  "  --dds-rate HZ        vehicle state samples per simulated second (default 50)\n"        \
  "  --ros2-names         ROS 2 topic and type names (rt/hugbench/..., hugbench_msgs), and\n" \
  "                       the standard ROS 2 messages: rt/hugbench/imu, depth, gps, odom\n" \
  "  --native-names       with --ros2-names: the native names as well (both namings)\n"     \
  "  --no-dds             publish nothing on DDS\n"                                         \
  "  --modbus             serve the Modbus register map (bench/MODBUS.md) on 127.0.0.1:1502\n" \
  "  --modbus-listen ADDR:PORT  the same on another address or port (0: any free port)\n" \
  "  --modbus-rtu DEV[:BAUD[:PARITY[:SLAVE]]]  the same over Modbus RTU on a serial\n"      \
  "                       device (default 19200, E (N/E/O), 8 data bits, 1 stop, slave 1)\n" \
  "  --modbus-clients N   Modbus TCP clients at once, 1..256 (default 32): a new client\n"  \
  "                       takes the slot of the one quiet longest\n"                        \
  "  --modbus-idle S      drop a Modbus TCP client silent for S seconds (default 60;\n"     \
  "                       0: never)\n"                                                      \
  "  --max-pause S        a Modbus PAUSE longer than S seconds of wall time ends the run\n" \
  "                       as an error (default 600; 0: no limit)\n"                         \
  "  --trace-clock wall|sim  trace.log's timestamps: the wall clock, or simulated time\n"   \
  "                       (canplayer then replays at the simulated pace); default sim\n"   \
  "                       in lockstep, wall in real time\n"

/* Builds the options of a scenario run: from the scenario, into the run
 * directory out, on the interface ifname (NULL: the in-process bus, which
 * a lockstep scenario with the reference controller needs none for).
 * Returns 0, or -1 with a message in err naming the scenario file and the
 * field (nothing started). */
int ses_opts_from_scenario(ses_opts_t *o, const scn_scenario_t *s, const char *path,
                           const char *out, const char *ifname, char *err, size_t errlen);

/* Runs the session; prints the summary unless o->quiet.  Returns the CLI
 * exit code and fills *res (may be NULL). */
int ses_run(const ses_opts_t *o, ses_result_t *res);

/* Checks everything ses_run() checks before it starts (the vehicle, the
 * controller's configuration, the timeline) and starts nothing.  Returns 0
 * or the exit code ses_run() would return (the error printed). */
int ses_validate(const ses_opts_t *o);

/* s as it may go into a text summary or onto a terminal: a control character
 * (C0, DEL, and C1 written as UTF-8) becomes \xHH or \u00HH, a byte that
 * is not part of well-formed UTF-8 \xHH, and a backslash \\, so that no file (a scenario title, a controller command)
 * can move the cursor, clear the screen or start a line of its own.  Writes
 * at most n - 1 bytes and a NUL into buf (n >= 9), cut at a whole escape;
 * returns buf.  No allocation. */
const char *ses_escape(char *buf, size_t n, const char *s);

/* The lock of an output folder (a run directory, or the --out of a suite):
 * DIR/.hugbench.lock, held with flock() for as long as the returned
 * descriptor is open (close-on-exec; a forked child shares it), with this
 * process's id in it.  Returns the descriptor (>= 0); -1 when the file
 * cannot be opened, -2 when another process holds the lock (a second writer:
 * refused).  Prints why on stderr ("hugbench: DIR is in use by another
 * hugbench (pid N) ..."); the caller exits BENCH_EXIT_OUTPUT.  Does not block. */
int ses_lock_dir(const char *dir);
#define SES_LOCK_FILE ".hugbench.lock"
/* The longest run directory (ses_opts_t.out) a run takes, in bytes: its
 * record's paths (DIR/.telemetry.csv.XXXXXX and the rest) then fit the
 * run's path buffers.  A longer one is refused before anything starts. */
#define SES_OUT_MAX 960

/* In a child just forked from `parent`: the kernel sends it SIGTERM when the
 * parent dies (PR_SET_PDEATHSIG; strictly, when the parent's thread that
 * forked it ends: fork from the main thread), so that a `kill -9` of the
 * bench leaves no scenario run or controller behind.  Returns 0, or -1 when the parent has
 * died already (before the request took effect: the child should _exit) or
 * the request failed.  Linux; no allocation. */
int ses_die_with_parent(pid_t parent);

/* Asks a running session to stop (signal handler safe): sig is the signal
 * that asked (SIGINT, SIGTERM).  The run is cut short, says "interrupted" in
 * its summary, and ses_run() returns BENCH_EXIT_SIGNAL + sig unless it
 * failed in its own right first. */
void ses_request_stop(int sig);

#endif
