/* One bench run (bench/run): what `hugbench run` and the
 * scenario runner (`hugbench test` / `suite`) share.  A session loads the
 * vehicle, opens the bus, starts the controller, runs the clock with the
 * real-time core, executes the scenario's timeline and evaluates its
 * checks, and writes the run directory.
 *
 * A library: no command line, no exit codes, no process-wide state.  The
 * caller gives the options (bench_session_opts_t: its strings are arrays of its own or
 * the caller's, see below), the streams the run may write to (log, console;
 * NULL: none), a stop token, and an error buffer; bench_session_run() returns a
 * status (SES_OK or a negative SES_E* code) that the caller maps to its own
 * outcome (bench/cli: the exit code).  One process may make any number of
 * runs one after the other, each with its own options. */
#ifndef HUG_BENCH_SESSION_H
#define HUG_BENCH_SESSION_H

#include "hug/bench_eval.h"
#include "hug/bench_rt.h"
#include "hug/ddspub.h"
#include "hug/refctl.h"
#include <stdatomic.h>
#include <stdio.h>
#include <sys/types.h> /* pid_t */

/* The vehicle a run uses unless told otherwise (the shipped HUG). */
#define SES_DEFAULT_VEHICLE HUG_FIXTURES_DIR "/vehicles/hug200.yaml"

typedef enum {
  SES_BUS_SOCKETCAN = 0, /* a CAN interface (vcan or a real adapter) */
  SES_BUS_MEMORY /* lockstep only: an in-process bus to an in-process reference controller */
} bench_session_bus_t;

typedef enum { SES_TRACE_AUTO = 0, SES_TRACE_WALL, SES_TRACE_SIM } bench_session_trace_clock_t;

typedef enum {
  SES_CTRL_NONE = 0,
  SES_CTRL_PROCESS,
  SES_CTRL_INPROC,
  SES_CTRL_EXTERNAL
} bench_session_ctrl_t;

/* The outcome of a run (bench_session_run(), bench_session_validate()): SES_OK, or one of these
 * negative codes (bench_session_strerror() names each).  What went wrong is in the
 * caller's error buffer, or was given to the log as it happened. */
enum {
  SES_OK = 0,
  SES_EFAIL = -1,       /* the run failed: the plant's step, a Modbus PAUSE longer than
                           max_pause, the real-time thread could not start */
  SES_EOPTS = -2,       /* the options are invalid (a value out of range, too many faults) */
  SES_EINPUT = -3,      /* the vehicle file or the scenario's timeline is missing or malformed */
  SES_EOUTPUT = -4,     /* the run directory cannot be created, locked or written */
  SES_ERECORD = -5,     /* the run went to its end, but its record could not be written in
                           full (a full disk) */
  SES_ECAN = -6,        /* the CAN interface cannot be opened or used */
  SES_EINSTRUMENT = -7, /* the bench power supply cannot be reached or set up */
  SES_ECONTROLLER = -8, /* the controller failed the run: in lockstep it stopped answering, its
                           process ended by itself, or a second sender is on the bus */
  SES_ENOTRT = -9,      /* a real-time run was not real time (rt_limits); it went to its end */
  SES_ENOTDONE = -10,   /* until_done: the controller did not report its mission done */
  SES_ENOMEM = -11,     /* out of memory */
  SES_EINTR = -12       /* the stop token asked the run to stop: it was cut short
                           (bench_session_result_t.stop_signal says by what) */
};

/* The name of a status (a static string). */
const char *bench_session_strerror(int status);

/* The caller's number for an outcome (bench/cli: the program's exit code),
 * which the summary quotes ("error (exit 7)", "cut short (exit 130)"): status
 * is a SES_E* code, sig the signal of SES_EINTR (else 0). */
typedef int (*ses_code_fn)(int status, int sig);

/* The longest controller command a run keeps (bench_session_opts_t.controller_cmd). */
#define SES_CMD_MAX 4096

/* The options of one run.  Strings: the arrays are the options' own (a copy
 * of a bench_session_opts_t is a second, independent set); every pointer is the
 * caller's and must stay valid until bench_session_run() or bench_session_validate() returns. */
typedef struct {
  const char *out;     /* run directory (created) */
  const char *ifname;  /* SES_BUS_SOCKETCAN */
  const char *vehicle; /* vehicle file */
  bench_session_bus_t bus;
  int lockstep;
  double step, duration, depth, ballast, shifter; /* s, s, m, m^3, m */
  double density;                                 /* <= 0: the vehicle's trim density */
  double seabed;                                  /* <= 0: none */
  unsigned n_water; /* a water profile (plant_env_t.water); 0: water of `density` */
  plant_water_point_t water[PLANT_MAX_WATER_POINTS];
  const char *water_path; /* where the profile came from (run.json), or NULL */
  int start_over_ground;  /* 1: at rest over the ground; 0: at rest in the water */
  unsigned n_current;
  plant_current_point_t current[PLANT_MAX_CURRENT_POINTS];
  double hb_timeout, tel_rate;
  double lockstep_timeout;     /* s of wall time: lockstep waits this long for a cycle's answer
                                  (and the start handshake), then ends the run (SES_ECONTROLLER) */
  bench_rt_limits_t rt_limits; /* real time: how far the loop may fall behind; beyond, the
                                  verdict is error "not real time" (SES_ENOTRT) */
  uint32_t bitrate;            /* --bitrate: bit/s the interface must run at (set when it does
                                  not; must be the protocol's, hug.dbc's); 0: only read */
  uint32_t restart_ms;         /* --restart-ms: the controller's restart after bus-off (default
                                  100 with --bitrate) */
  int no_trace;                /* 1: no CAN trace (trace.log stays empty) */
  long writer_hold_cycles;     /* tests: the writer drains nothing for this many lockstep cycles
                                  (or until a lockstep loop waits for it); 0: never held */
  int trace_clock;             /* trace.log's timestamps: SES_TRACE_AUTO (simulated time in
                                  lockstep, the wall clock in real time), _WALL or _SIM */
  unsigned long long seed;
  bench_safe_action_t safe;
  int priority, cpu, until_done;
  bench_session_ctrl_t ctrl;
  char controller_cmd[SES_CMD_MAX]; /* SES_CTRL_PROCESS: the program and its arguments
                                       (started with the run) */
  int ctl_ready;                    /* SES_CTRL_PROCESS: it takes hugctl's --ready-fd N (either
                                       clock: its ready line is waited for before the loop) */
  refctl_config_t ctl_cfg;          /* SES_CTRL_INPROC */
  bench_fault_t faults[BENCH_MAX_FAULTS]; /* fixed faults (hugbench run --fault) */
  int n_faults;
  double leak_at, ctl_stop_at; /* < 0: none */
  const scn_scenario_t *scn;   /* NULL: no timeline, no checks */
  const char *scn_path;        /* the scenario file, copied into the run directory */
  const char *scenario_id, *scenario_title;
  const char *command;     /* the command line that reproduces the run (shell-quoted;
                              summary and run.json "command"), or NULL */
  const char *const *sets; /* the --set KEY=VALUE applied to the scenario (run.json "sets") */
  int n_sets;
  const char *psu_desc; /* the supply's description file instead of the scenario's
                           (a station's own supply: --psu FILE); NULL: the scenario's */
  /* the Modbus server (bench/MODBUS.md) */
  int modbus;         /* 1: serve */
  char mb_host[64];   /* default 127.0.0.1 */
  int mb_port;        /* default 1502 */
  char mb_rtu[256];   /* --modbus-rtu: the serial device ("": no RTU) */
  int mb_rtu_baud;    /* default 19200 */
  char mb_rtu_parity; /* 'N', 'E' (default) or 'O' */
  int mb_rtu_slave;   /* default 1 */
  int mb_clients;     /* TCP clients at once (--modbus-clients; default 32) */
  double mb_idle;     /* s without a whole frame before a TCP client is dropped
                         (--modbus-idle; default 60; 0: never) */
  double max_pause;   /* s of wall time a Modbus PAUSE may hold the run before it ends
                         as an error (--max-pause; default 600; 0: no limit) */
  /* live state on DDS */
  int dds;                /* 1: publish (default) */
  ddspub_opts_t dds_opts; /* .naming: --ros2-names, with --native-names too: both */
  int dds_native;         /* 1: --native-names was given */
  double dds_rate;        /* state samples per simulated second (default 50) */
  /* progress (may be NULL): called from the clock about twice a second of wall time */
  void (*progress)(void *ctx, double t, double duration);
  void *progress_ctx;
  /* the caller's streams and stop token */
  FILE *log;               /* the run's warnings and notices as they happen, one line each
                              ("hugbench: warning: ..."), and an early end's message (NULL:
                              none; bench/cli: stderr) */
  FILE *console;           /* the summary and the servers' listening lines (NULL: none;
                              bench/cli: stdout unless --quiet) */
  const _Atomic int *stop; /* the stop token (NULL: none): once nonzero, the run is cut short,
                              says "interrupted" and ends with SES_EINTR; its value is the
                              signal that asked (SIGINT, SIGTERM) or another positive number.
                              Read from the run's threads; set it from anywhere (a signal
                              handler: a lock-free atomic) */
  ses_code_fn code;        /* the numbers the summary quotes (NULL: it quotes none) */
} bench_session_opts_t;

typedef struct {
  int status;       /* what bench_session_run() returned */
  int stop_signal;  /* SES_EINTR: the stop token's value; else 0 */
  int failed;       /* checks that did not pass (or were not evaluated) */
  int verdict;      /* 0 pass, 1 fail, 2 error: the scenario's verdict */
  double simulated; /* s */
} bench_session_result_t;

/* 1 when trace.log carries simulated time (o->trace_clock, or its default:
 * simulated time in lockstep). */
int bench_session_trace_sim(const bench_session_opts_t *o);

/* Defaults of `hugbench run`: no log, no console, no stop token, no code. */
void bench_session_opts_default(bench_session_opts_t *o);

/* Builds the options of a scenario run: from the scenario, into the run
 * directory out, on the interface ifname (NULL: the in-process bus, which
 * a lockstep scenario with the reference controller needs none for).
 * Returns 0, or -1 with a message in err naming the scenario file and the
 * field (nothing started).  o points into s (its vehicle, id, title,
 * timeline) and at path, out and ifname: they must outlive the run. */
int bench_session_opts_from_scenario(bench_session_opts_t *o, const scn_scenario_t *s,
                                     const char *path, const char *out, const char *ifname,
                                     char *err, size_t errlen);

/* An error buffer of this many bytes holds every message of bench_session_run(),
 * bench_session_validate() and bench_session_lock_dir() whole. */
#define SES_ERR_MAX 8800

/* Runs the session: the run directory o->out, its summary.txt, and the
 * summary on o->console.  Returns SES_OK or a SES_E* code and fills *res
 * (may be NULL).  An error that ends the run before it starts, or the
 * record's, is written into err (errlen bytes, cut; "" when there is
 * none, or when it went to o->log as it happened: an early end's message);
 * err may be NULL.  Allocates the run object (freed before it returns);
 * blocks for the run's length. */
int bench_session_run(const bench_session_opts_t *o, bench_session_result_t *res, char *err,
                      size_t errlen);

/* Checks everything bench_session_run() checks before it starts (the vehicle, the
 * controller's configuration, the timeline) and starts nothing.  Returns
 * SES_OK or the code bench_session_run() would return, with the error in err. */
int bench_session_validate(const bench_session_opts_t *o, char *err, size_t errlen);

/* s as it may go into a text summary or onto a terminal: a control character
 * (C0, DEL, and C1 written as UTF-8) becomes \xHH or \u00HH, a byte that
 * is not part of well-formed UTF-8 \xHH, and a backslash \\, so that no file (a scenario title, a
 * controller command) can move the cursor, clear the screen or start a line of its own.  Writes at
 * most n - 1 bytes and a NUL into buf (n >= 9), cut at a whole escape; returns buf.  No allocation.
 */
const char *bench_session_escape(char *buf, size_t n, const char *s);

/* The lock of an output folder (a run directory, or the --out of a suite):
 * DIR/.hugbench.lock, held with flock() for as long as the returned
 * descriptor is open (close-on-exec; a forked child shares it), with this
 * process's id in it.  Returns the descriptor (>= 0); -1 when the file
 * cannot be opened, -2 when another process holds the lock (a second writer:
 * refused, also within one process: flock() locks per open file).  Writes
 * why into err ("DIR is in use by another hugbench (pid N) ..."; may be
 * NULL).  Does not block. */
int bench_session_lock_dir(const char *dir, char *err, size_t errlen);
#define SES_LOCK_FILE ".hugbench.lock"
/* The longest run directory (bench_session_opts_t.out) a run takes, in bytes: its
 * record's paths (DIR/.telemetry.csv.XXXXXX and the rest) then fit the
 * run's path buffers.  A longer one is refused before anything starts. */
#define SES_OUT_MAX 960

/* In a child just forked from `parent`: the kernel sends it SIGTERM when the
 * parent dies (PR_SET_PDEATHSIG; strictly, when the parent's thread that
 * forked it ends: fork from the main thread), so that a `kill -9` of the
 * bench leaves no scenario run or controller behind.  Returns 0, or -1 when the parent has
 * died already (before the request took effect: the child should _exit) or
 * the request failed.  Linux; no allocation. */
int bench_session_die_with_parent(pid_t parent);

#endif
