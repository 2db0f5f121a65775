/* hugbench run: the HIL bench in closed loop with a controller over CAN,
 * in real time or in lockstep. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "hug/bench_water.h"
#include "hug/refctl_args.h"
#include "hug/bench_session.h"

typedef enum { CLOCK_MODE_REALTIME, CLOCK_MODE_LOCKSTEP } clock_mode_t;

typedef struct {
  const char *ifname, *vehicle, *out, *controller, *reference;
  const char *water; /* --water: a water profile file */
  int over_ground;   /* --over-ground: start at rest over the ground */
  clock_mode_t clock;
  double step, duration, depth, ballast_cc, hb_timeout, grace, tel_rate, density, seabed;
  double lockstep_timeout;
  uint64_t seed;
  double leak_at, ctl_stop_at;
  const char *fault_specs[BENCH_MAX_FAULTS];
  int n_faults;
  bench_safe_action_t safe;
  int priority, cpu, until_done, quiet, no_trace, controller_ready;
} run_opts_t;

static void on_signal(int sig) {
  cli_request_stop(sig);
}

static void run_help(void) {
  printf("usage: hugbench run [OPTIONS]\n"
         "\n"
         "Runs the plant in closed loop with a controller over CAN: the board under test on a\n"
         "real interface, or the reference controller (--controller) on vcan.  Writes the run\n"
         "record to --out: telemetry.csv, trace.log (candump -L), events.csv, summary.txt.\n"
         "\n"
         "  --if NAME            CAN interface (default vcan0)\n");
  printf(CLI_CAN_HELP);
  printf("  --vehicle FILE       vehicle file (default " CLI_DEFAULT_VEHICLE ")\n"
         "  --clock MODE         realtime (wall-clock periods; for a real board) or lockstep\n"
         "                       (a control cycle at a time, paced by the controller's answers:\n"
         "                       a start handshake, then each cycle waits for the CTRL_HEARTBEAT\n"
         "                       that echoes its SIM_TIME; for CI).  Default realtime\n"
         "  --step S             plant step period, 1e-6 to 0.01 (default 0.001)\n"
         "  --duration S         simulated time, at most 604800 (7 days; default 600)\n"
         "  --until-done         end the run 5 s after the controller reports its mission done\n"
         "  --seed N             noise seed (default 1); printed and recorded\n"
         "  --out DIR            run directory (default run); created if missing\n"
         "  --depth M            initial depth (default 0.3: at the surface)\n"
         "  --ballast CC         initial buoyancy-engine volume (default 450: floating)\n"
         "  --density RHO        water density (default: the vehicle's trim density)\n"
         "  --water FILE         a water profile instead (fixtures/ocean/README.md): the\n"
         "                       density by TEOS-10 at each depth; not with --density\n"
         "  --over-ground        start at rest over the ground (default: at rest in the\n"
         "                       water, drifting with the current)\n"
         "  --seabed M           seabed depth (default: none)\n"
         "  --hb-timeout S       controller heartbeat timeout, simulated time (default 1.0)\n"
         "  --safe hold|neutral  watchdog action: hold the last commands, or actuators to\n"
         "                       neutral (default neutral)\n" CLI_LOCKSTEP_TIMEOUT_HELP
         "  --grace S            obsolete, accepted and ignored: lockstep waits for every answer\n"
         "                       (--lockstep-timeout bounds the wait)\n"
         "  --telemetry-rate HZ  telemetry records per simulated second (default 10)\n"
         "  --trace all|none     the CAN trace (trace.log, every frame) or none: for long\n"
         "                       runs (default all)\n"
         "  --priority N         realtime: SCHED_FIFO priority (default 80; 0 = do not ask)\n"
         "  --cpu N              realtime: pin the loop to CPU N (default: not pinned)\n");
  printf(CLI_RT_LIMITS_HELP);
  printf("  --reference ARGS     the reference controller in this process, on an in-process bus\n"
         "                       (no CAN interface; ARGS are hugctl's mission options, e.g.\n"
         "                       \"--mission glide --depth 200\"): for benchmarks and CI\n"
         "  --controller CMD     start this controller program with the run (its arguments in\n"
         "                       the same string; '--if IF --clock MODE' are appended), and stop\n"
         "                       it at the end\n"
         "  --controller-ready   the --controller program takes hugctl's '--ready-fd N' (it is\n"
         "                       appended; N is 3): the run starts once it has written a line\n"
         "                       there (up to 30 s), not after a fixed 0.3 s (lockstep)\n"
         "  --leak-at S          raise the leak alarm at simulated time S\n"
         "  --fault SPEC         inject a fault, KIND[:MSG[.SIG]][:VALUE]@START-END (repeatable;\n"
         "                       e.g. offset:DEPTH.DEPTH:5@100-200, drop:IMU_ATTITUDE:20@0-end,\n"
         "                       be_jammed@300-400); kinds: stuck offset drift scale noise\n"
         "                       out_of_range nan dropout drop delay duplicate wrong_length\n"
         "                       bad_crc counter_freeze counter_jump be_jammed shifter_stuck\n"
         "                       rudder_stuck thruster_failed leak silence controller_hang (the\n"
         "                       controller stops answering unannounced: lockstep ends, exit 7)\n"
         "  --controller-stop-at S  stop (SIGSTOP) the --controller process at simulated time\n"
         "                       S: a silent node, for the heartbeat watchdog\n");
  fputs(CLI_DDS_HELP, stdout);
  printf("  --quiet              no summary on standard output\n"
         "  --help               this text\n"
         "\n"
         "Exit status: 0 the run completed; 1 it failed (plant, --until-done not\n"
         "             reached, or a Modbus PAUSE past --max-pause); 2 bad command line;\n"
         "             3 a vehicle file is missing or malformed; 4 the run directory cannot\n"
         "             be written, or the record could not be written in full (a full disk:\n"
         "             the run went on), or another hugbench writes into --out\n"
         "             (DIR/.hugbench.lock is locked); 5 the CAN interface is missing or\n"
         "             unusable; 7 the controller failed the run: in lockstep it stopped\n"
         "             answering (--lockstep-timeout), the --controller process ended by\n"
         "             itself (status or signal named), or a second sender is on the bus (in\n"
         "             lockstep; real time counts its frames); 8 a real-time run was not real\n"
         "             time: its loop fell behind (--max-overruns, --max-latency).  The record\n"
         "             is complete and says why (run.json end_reason, verdicts.json reason);\n"
         "             128 + N the run was interrupted by signal N (130 SIGINT, 143 SIGTERM):\n"
         "             cut short, run.json \"complete\": false, the summary says INTERRUPTED.\n");
}

/* ---- options ---------------------------------------------------------------- */
static const struct option k_run_options[] = {{"if", required_argument, 0, 'i'},
                                              {"vehicle", required_argument, 0, 'v'},
                                              {"clock", required_argument, 0, 'c'},
                                              {"step", required_argument, 0, 's'},
                                              {"duration", required_argument, 0, 'D'},
                                              {"seed", required_argument, 0, 'S'},
                                              {"out", required_argument, 0, 'o'},
                                              {"depth", required_argument, 0, 'd'},
                                              {"ballast", required_argument, 0, 'b'},
                                              {"density", required_argument, 0, 'r'},
                                              {"seabed", required_argument, 0, 'B'},
                                              {"hb-timeout", required_argument, 0, 'H'},
                                              {"safe", required_argument, 0, 'a'},
                                              {"grace", required_argument, 0, 'g'},
                                              {"telemetry-rate", required_argument, 0, 't'},
                                              {"priority", required_argument, 0, 'P'},
                                              {"cpu", required_argument, 0, 'C'},
                                              {"controller", required_argument, 0, 'x'},
                                              {"reference", required_argument, 0, 'X'},
                                              {"until-done", no_argument, 0, 'u'},
                                              {"quiet", no_argument, 0, 'q'},
                                              {"leak-at", required_argument, 0, 'L'},
                                              {"fault", required_argument, 0, 'F'},
                                              {"controller-stop-at", required_argument, 0, 'K'},
                                              {"trace", required_argument, 0, 'T'},
                                              {"lockstep-timeout", required_argument, 0, 'W'},
                                              {"controller-ready", no_argument, 0, 'R'},
                                              {"water", required_argument, 0, 0x1400},
                                              {"over-ground", no_argument, 0, 0x1401},
                                              {"help", no_argument, 0, 'h'},
                                              CLI_DDS_LONGOPTS,
                                              CLI_RT_LIMITS_LONGOPTS,
                                              CLI_CAN_LONGOPTS,
                                              {0, 0, 0, 0}};

/* The options' defaults. */
static void run_defaults(run_opts_t *o) {
  *o = (run_opts_t){.ifname = "vcan0",
                    .vehicle = CLI_DEFAULT_VEHICLE,
                    .out = "run",
                    .clock = CLOCK_MODE_REALTIME,
                    .step = 0.001,
                    .duration = 600.0,
                    .depth = 0.3,
                    .ballast_cc = 450.0,
                    .hb_timeout = 1.0,
                    .grace = 2.0,
                    .lockstep_timeout = 60.0,
                    .tel_rate = 10.0,
                    .seed = 1,
                    .safe = BENCH_SAFE_NEUTRAL,
                    .priority = 80,
                    .cpu = -1,
                    .leak_at = -1.0,
                    .ctl_stop_at = -1.0};
}

/* One option c (its argument in optarg) into o, or into so (the DDS, real-time
 * limits and CAN options): 0 to go on, -1 after --help, else the exit status. */
/* The options of the controller and of its supervision (c, its argument in
 * optarg): 1 when c is one of them (*bad set when its value is refused,
 * printed), else 0. */
static int controller_option(int c, run_opts_t *o, int *bad) {
  switch (c) {
  case 'H':
    *bad = cli_parse_double("--hb-timeout", optarg, &o->hb_timeout);
    break;
  case 'a':
    if (!strcmp(optarg, "hold"))
      o->safe = BENCH_SAFE_HOLD;
    else if (!strcmp(optarg, "neutral"))
      o->safe = BENCH_SAFE_NEUTRAL;
    else
      *bad = (fprintf(stderr, "hugbench run: --safe: hold or neutral\n"), 1);
    break;
  case 'g':
    *bad = cli_parse_double("--grace", optarg, &o->grace);
    break; /* ignored */
  case 'W':
    *bad = cli_parse_double("--lockstep-timeout", optarg, &o->lockstep_timeout);
    break;
  case 'x':
    o->controller = optarg;
    break;
  case 'R':
    o->controller_ready = 1;
    break;
  case 'X':
    o->reference = optarg;
    break;
  case 'u':
    o->until_done = 1;
    break;
  case 'L':
    *bad = cli_parse_double("--leak-at", optarg, &o->leak_at);
    break;
  case 'F':
    if (o->n_faults == BENCH_MAX_FAULTS) {
      fprintf(stderr, "hugbench run: at most %d --fault\n", BENCH_MAX_FAULTS);
      *bad = 1;
      break;
    }
    o->fault_specs[o->n_faults++] = optarg;
    break;
  case 'K':
    *bad = cli_parse_double("--controller-stop-at", optarg, &o->ctl_stop_at);
    break;
  default:
    return 0;
  }
  return 1;
}

static int run_option(int c, run_opts_t *o, bench_session_opts_t *so) {
  int bad = 0;
  double x;
  if (controller_option(c, o, &bad)) return bad ? BENCH_EXIT_USAGE : 0;
  switch (c) {
  case 'i':
    o->ifname = optarg;
    break;
  case 'v':
    o->vehicle = optarg;
    break;
  case 'c':
    if (!strcmp(optarg, "realtime"))
      o->clock = CLOCK_MODE_REALTIME;
    else if (!strcmp(optarg, "lockstep"))
      o->clock = CLOCK_MODE_LOCKSTEP;
    else
      bad = (fprintf(stderr, "hugbench run: --clock: realtime or lockstep\n"), 1);
    break;
  case 's':
    bad = cli_parse_double("--step", optarg, &o->step);
    break;
  case 'D':
    bad = cli_parse_double("--duration", optarg, &o->duration);
    break;
  case 'S': {
    char *end;
    errno = 0;
    unsigned long long v = strtoull(optarg, &end, 0);
    if (errno || *end || end == optarg)
      bad = (fprintf(stderr, "hugbench run: --seed: '%s'\n", optarg), 1);
    o->seed = v;
    break;
  }
  case 'o':
    o->out = optarg;
    break;
  case 'd':
    bad = cli_parse_double("--depth", optarg, &o->depth);
    break;
  case 'b':
    bad = cli_parse_double("--ballast", optarg, &o->ballast_cc);
    break;
  case 0x1400:
    o->water = optarg;
    break;
  case 0x1401:
    o->over_ground = 1;
    break;
  case 'r':
    bad = cli_parse_double("--density", optarg, &o->density) ||
          cli_check_range("hugbench run", "--density", o->density, 900.0, 1100.0, 0, "kg/m^3");
    break;
  case 'B':
    bad = cli_parse_double("--seabed", optarg, &o->seabed) ||
          cli_check_range("hugbench run", "--seabed", o->seabed, 0.0, 11000.0, 1, "m");
    break;
  case 't':
    bad = cli_parse_double("--telemetry-rate", optarg, &o->tel_rate);
    break;
  case 'T':
    if (!strcmp(optarg, "all"))
      o->no_trace = 0;
    else if (!strcmp(optarg, "none"))
      o->no_trace = 1;
    else
      bad = (fprintf(stderr, "hugbench run: --trace: all or none\n"), 1);
    break;
  case 'P':
    bad = cli_parse_double("--priority", optarg, &x);
    o->priority = (int)x;
    break;
  case 'C':
    bad = cli_parse_double("--cpu", optarg, &x);
    o->cpu = (int)x;
    break;
  case 'q':
    o->quiet = 1;
    break;
  case 'h':
    run_help();
    return -1;
  default: {
    int d = cli_dds_option(so, c, optarg);
    if (d == 0) d = cli_rt_limits_option(so, c, optarg);
    if (d == 0) d = cli_can_option(so, c, optarg);
    if (d == 0 || d < 0) return BENCH_EXIT_USAGE;
    break;
  }
  }
  return bad ? BENCH_EXIT_USAGE : 0;
}

/* The checks of the options together, once all are read: 0, or the exit status. */
static int check_options(int argc, char **argv, const run_opts_t *o) {
  if (optind < argc) {
    fprintf(stderr, "hugbench run: unexpected argument '%s'\n", argv[optind]);
    return BENCH_EXIT_USAGE;
  }
  if (o->reference && o->controller) {
    fprintf(stderr, "hugbench run: --reference or --controller, not both\n");
    return BENCH_EXIT_USAGE;
  }
  if (o->controller && strlen(o->controller) >= SES_CMD_MAX) { /* never a cut command */
    fprintf(stderr, "hugbench run: --controller: the command is longer than %d bytes\n",
            SES_CMD_MAX - 1);
    return BENCH_EXIT_USAGE;
  }
  if (o->water && o->density > 0.0) {
    fprintf(stderr, "hugbench run: --density or --water, not both\n");
    return BENCH_EXIT_USAGE;
  }
  /* the ranges of the starting state (--ballast: the vehicle's, at set-up) */
  if (cli_check_range("hugbench run", "--depth", o->depth, 0.0, 11000.0, 0, "m"))
    return BENCH_EXIT_USAGE;
  if (o->seabed > 0.0 && !(o->seabed > o->depth)) {
    fprintf(stderr, "hugbench run: --seabed %g m is not below --depth %g m\n", o->seabed, o->depth);
    return BENCH_EXIT_USAGE;
  }
  if (!(o->step > 0.0 && o->step <= 0.01) || !(o->duration > 0.0) || !(o->hb_timeout > 0.0) ||
      !(o->grace > 0.0) || !(o->lockstep_timeout > 0.0) ||
      !(o->tel_rate > 0.0 && o->tel_rate <= 1.0 / o->step)) {
    fprintf(stderr, "hugbench run: --step in (0, 0.01], --duration, --hb-timeout, --grace, "
                    "--lockstep-timeout positive, --telemetry-rate in (0, 1/step]\n");
    return BENCH_EXIT_USAGE;
  }
  if (!(o->lockstep_timeout < 1e6)) { /* as test's: a deadline in nanoseconds must not overflow */
    fprintf(stderr, "hugbench run: --lockstep-timeout: %g s is not below 1e6 s\n",
            o->lockstep_timeout);
    return BENCH_EXIT_USAGE;
  }
  return cli_check_duration("run", "--step", o->duration, o->step);
}

/* hugbench run's command line into o and so: 0, -1 after --help, else the exit status. */
static int parse(int argc, char **argv, run_opts_t *o, bench_session_opts_t *so) {
  run_defaults(o);
  int c;
  optind = 1;
  while ((c = getopt_long(argc, argv, "h", k_run_options, NULL)) != -1) {
    int rc = run_option(c, o, so);
    if (rc) return rc;
  }
  return check_options(argc, argv, o);
}

int cmd_run(int argc, char **argv) {
  run_opts_t o;
  static bench_session_opts_t so;
  bench_session_opts_default(&so);
  int rc = parse(argc, argv, &o, &so);
  if (rc) return rc < 0 ? BENCH_EXIT_OK : rc;
  char err[768];
  /* faults are checked before anything starts */
  for (int i = 0; i < o.n_faults; i++)
    if (bench_fault_parse(o.fault_specs[i], o.duration, &so.faults[i], err, sizeof err) != 0) {
      fprintf(stderr, "hugbench run: --fault: %s\n", err);
      return BENCH_EXIT_USAGE;
    }
  so.n_faults = o.n_faults;
  so.out = o.out;
  so.ifname = o.ifname;
  so.vehicle = o.vehicle;
  so.bus = SES_BUS_SOCKETCAN;
  so.lockstep = o.clock == CLOCK_MODE_LOCKSTEP;
  so.step = o.step;
  so.duration = o.duration;
  so.depth = o.depth;
  so.ballast = o.ballast_cc * 1e-6;
  so.density = o.density;
  so.seabed = o.seabed;
  so.start_over_ground = o.over_ground;
  if (o.water) { /* the profile is read and checked before anything starts */
    static plant_env_t wenv;
    plant_env_default(&wenv, 1000.0);
    if (bench_water_load(o.water, &wenv, err, sizeof err) != 0) {
      fprintf(stderr, "hugbench run: --water: %s\nhugbench: nothing was started\n", err);
      return BENCH_EXIT_INPUT;
    }
    so.n_water = (unsigned)wenv.n_water;
    memcpy(so.water, wenv.water, wenv.n_water * sizeof wenv.water[0]);
    so.water_path = o.water;
    so.density = wenv.density; /* the profile's at the surface */
  }
  so.hb_timeout = o.hb_timeout;
  so.lockstep_timeout = o.lockstep_timeout;
  so.tel_rate = o.tel_rate;
  so.no_trace = o.no_trace;
  so.seed = (unsigned long long)o.seed;
  so.safe = o.safe;
  so.priority = o.priority;
  so.cpu = o.cpu;
  so.until_done = o.until_done;
  so.console = o.quiet ? NULL : stdout;
  so.ctrl = o.controller ? SES_CTRL_PROCESS : SES_CTRL_EXTERNAL;
  snprintf(so.controller_cmd, sizeof so.controller_cmd, "%s", o.controller ? o.controller : "");
  so.ctl_ready = o.controller_ready;
  if (o.reference) { /* the reference controller in this process, on the in-process bus */
    char why[256];
    if (refctl_args_parse(o.reference, REFCTL_MODE_GLIDE, !so.lockstep, &so.ctl_cfg, why,
                          sizeof why) != 0) {
      fprintf(stderr, "hugbench run: --reference: %s\n", why);
      return BENCH_EXIT_USAGE;
    }
    so.ctrl = SES_CTRL_INPROC;
    so.bus = SES_BUS_MEMORY;
  }
  so.leak_at = o.leak_at;
  so.ctl_stop_at = o.ctl_stop_at;
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  signal(SIGPIPE, SIG_IGN);
  return cli_run(&so, NULL);
}
