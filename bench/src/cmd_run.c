/* hugbench run: the HIL bench in closed loop with a controller over CAN,
 * in real time or in lockstep. */
#define _GNU_SOURCE /* sched_setaffinity, CPU_SET */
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
#include "hug/bench_rt.h"
#include "hug/bench_writer.h"
#include "hug/canio_socket.h"
#include "record.h"

#define CLI_EXIT_CAN 5

typedef enum { CLOCK_MODE_REALTIME, CLOCK_MODE_LOCKSTEP } clock_mode_t;

typedef struct {
  const char *ifname, *vehicle, *out, *controller;
  clock_mode_t clock;
  double step, duration, depth, ballast_cc, hb_timeout, grace, tel_rate, density, seabed;
  uint64_t seed;
  double leak_at, ctl_stop_at;
  const char *fault_specs[BENCH_MAX_FAULTS];
  int n_faults;
  bench_safe_action_t safe;
  int priority, cpu, until_done, quiet;
} run_opts_t;

static volatile sig_atomic_t g_stop;

static void on_signal(int sig) {
  (void)sig;
  g_stop = 1;
}

static void run_help(void) {
  printf(
      "usage: hugbench run [OPTIONS]\n"
      "\n"
      "Runs the plant in closed loop with a controller over CAN: the board under test on a\n"
      "real interface, or the reference controller (--controller) on vcan.  Writes the run\n"
      "record to --out: telemetry.csv, trace.log (candump -L), events.csv, summary.txt.\n"
      "\n"
      "  --if NAME            CAN interface (default vcan0)\n"
      "  --vehicle FILE       vehicle file (default " CLI_DEFAULT_VEHICLE ")\n"
      "  --clock MODE         realtime (wall-clock periods; for a real board) or lockstep\n"
      "                       (a control cycle at a time, paced by the controller's commands;\n"
      "                       for CI).  Default realtime\n"
      "  --step S             plant step period (default 0.001)\n"
      "  --duration S         simulated time (default 600)\n"
      "  --until-done         end the run 5 s after the controller reports its mission done\n"
      "  --seed N             noise seed (default 1); printed and recorded\n"
      "  --out DIR            run directory (default run); created if missing\n"
      "  --depth M            initial depth (default 0.3: at the surface)\n"
      "  --ballast CC         initial buoyancy-engine volume (default 450: floating)\n"
      "  --density RHO        water density (default: the vehicle's trim density)\n"
      "  --seabed M           seabed depth (default: none)\n"
      "  --hb-timeout S       controller heartbeat timeout, simulated time (default 1.0)\n"
      "  --safe hold|neutral  watchdog action: hold the last commands, or actuators to\n"
      "                       neutral (default neutral)\n"
      "  --grace S            lockstep: wall time to wait for a cycle's commands (default 2)\n"
      "  --telemetry-rate HZ  telemetry records per simulated second (default 10)\n"
      "  --priority N         realtime: SCHED_FIFO priority (default 80; 0 = do not ask)\n"
      "  --cpu N              realtime: pin the loop to CPU N (default: not pinned)\n"
      "  --controller CMD     start this controller program with the run (its arguments in\n"
      "                       the same string; '--if IF --clock MODE' are appended), and stop\n"
      "                       it at the end\n"
      "  --leak-at S          raise the leak alarm at simulated time S\n"
      "  --fault SPEC         inject a fault, KIND[:MSG[.SIG]][:VALUE]@START-END (repeatable;\n"
      "                       e.g. offset:DEPTH.DEPTH:5@100-200, drop:IMU_ATTITUDE:20@0-end,\n"
      "                       be_jammed@300-400); kinds: stuck offset drift scale noise\n"
      "                       out_of_range nan dropout drop delay duplicate wrong_length\n"
      "                       bad_crc counter_freeze counter_jump be_jammed shifter_stuck\n"
      "                       rudder_stuck thruster_failed leak silence\n"
      "  --controller-stop-at S  stop (SIGSTOP) the --controller process at simulated time\n"
      "                       S: a silent node, for the heartbeat watchdog\n"
      "  --quiet              no summary on standard output\n"
      "  --help               this text\n"
      "\n"
      "Exit status: 0 the run completed; 1 it failed (plant, controller, or --until-done\n"
      "             not reached); 2 bad command line; 3 a vehicle file is missing or\n"
      "             malformed; 4 the run directory cannot be written; 5 the CAN interface\n"
      "             is missing or unusable.\n");
}

/* ---- bus adapter --------------------------------------------------------- */
static int bus_send(void *ctx, const canio_frame_t *f) {
  return canio_sock_send(ctx, f);
}

static int bus_send_many(void *ctx, const canio_frame_t *f, int n) {
  return canio_sock_send_many(ctx, f, n);
}

static int bus_recv(void *ctx, canio_frame_t *f) {
  return canio_sock_recv(ctx, f, 0);
}

/* ---- the controller as a child process ------------------------------------- */
static pid_t start_controller(const run_opts_t *o) {
  char cmd[2048];
  snprintf(cmd, sizeof cmd, "exec %s --if %s --clock %s", o->controller, o->ifname,
           o->clock == CLOCK_MODE_LOCKSTEP ? "lockstep" : "realtime");
  pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
    _exit(127);
  }
  return pid;
}

static int stop_controller(pid_t pid, int *status) {
  if (pid <= 0) return -1;
  for (int i = 0; i < 50; i++) {
    if (waitpid(pid, status, WNOHANG) == pid) return 0;
    struct timespec ts = {0, 20000000};
    nanosleep(&ts, NULL);
  }
  kill(pid, SIGTERM);
  for (int i = 0; i < 100; i++) {
    if (waitpid(pid, status, WNOHANG) == pid) return 1;
    struct timespec ts = {0, 20000000};
    nanosleep(&ts, NULL);
  }
  kill(pid, SIGKILL);
  waitpid(pid, status, 0);
  return 2;
}

/* ---- clocks ---------------------------------------------------------------- */
static uint64_t mono_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

typedef struct {
  bench_rt_t *rt;
  canio_sock_t *sock;
  const run_opts_t *o;
  bench_latency_t *lat;
  pid_t ctl;
  int ctl_stopped;
  int rc;
  char warn[512];
} loop_ctx_t;

/* Silences the controller at the configured simulated time. */
static void maybe_stop_controller(loop_ctx_t *c) {
  if (c->ctl > 0 && !c->ctl_stopped && c->o->ctl_stop_at >= 0.0 &&
      c->rt->state.t >= c->o->ctl_stop_at) {
    kill(c->ctl, SIGSTOP);
    c->ctl_stopped = 1;
  }
}

static int mission_done(const bench_rt_t *rt) {
  return rt->cmd.have_hb && (rt->cmd.state & 0x7F) == 7;
}

static void *realtime_loop(void *arg) {
  loop_ctx_t *c = arg;
  const run_opts_t *o = c->o;
  bench_rt_t *rt = c->rt;
  c->warn[0] = '\0';
  if (o->priority > 0) {
    struct sched_param sp = {.sched_priority = o->priority};
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0)
          snprintf(c->warn, sizeof c->warn,
               "SCHED_FIFO %d not permitted (run as root or with CAP_SYS_NICE); ", o->priority);
  }
  if (o->cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET((size_t)o->cpu, &set);
    if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) != 0)
      snprintf(c->warn + strlen(c->warn), sizeof c->warn - strlen(c->warn),
               "cannot pin to CPU %d; ", o->cpu);
  }
  uint64_t period = (uint64_t)llround(o->step * 1e9);
  long nsteps = lround(o->duration / o->step);
  struct timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  double done_at = -1.0;
  for (long i = 0; i < nsteps && !g_stop; i++) {
    next.tv_nsec += (long)period;
    while (next.tv_nsec >= 1000000000L) {
      next.tv_nsec -= 1000000000L;
      next.tv_sec++;
    }
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL) == EINTR && !g_stop) {
    }
    uint64_t target = (uint64_t)next.tv_sec * 1000000000u + (uint64_t)next.tv_nsec;
    uint64_t now = mono_ns();
    bench_latency_add(c->lat, now > target ? now - target : 0);
    if (bench_rt_step(rt) != 0) {
      c->rc = CLI_EXIT_FAIL;
      return NULL;
    }
    if (i % 100 == 0) {
      canio_sock_poll_health(c->sock);
      maybe_stop_controller(c);
    }
    if (mono_ns() > target + period) c->lat->overruns++;
    if (o->until_done && done_at < 0 && mission_done(rt)) done_at = rt->state.t;
    if (done_at >= 0 && rt->state.t > done_at + 5.0) break;
  }
  return NULL;
}

static void lockstep_loop(loop_ctx_t *c) {
  const run_opts_t *o = c->o;
  bench_rt_t *rt = c->rt;
  long nsteps = lround(o->duration / o->step);
  double done_at = -1.0;
  for (long i = 0; i < nsteps && !g_stop; i++) {
    if (bench_rt_step(rt) != 0) {
      c->rc = CLI_EXIT_FAIL;
      return;
    }
    if (!bench_rt_cycle_boundary(rt)) continue;
    canio_sock_poll_health(c->sock);
    maybe_stop_controller(c);
    /* wait for the controller's commands for the next cycle */
    uint64_t deadline = mono_ns() + (uint64_t)llround(o->grace * 1e9);
    while (!bench_rt_cycle_complete(rt) && !g_stop) {
      uint64_t now = mono_ns();
      if (now >= deadline) {
        bench_rt_cycle_late(rt);
        break;
      }
      struct pollfd p = {.fd = canio_sock_fd(c->sock), .events = POLLIN};
      int ms = (int)((deadline - now) / 1000000u) + 1;
      if (poll(&p, 1, ms > 50 ? 50 : ms) > 0) bench_rt_poll_bus(rt);
      else canio_sock_poll_health(c->sock);
    }
    if (o->until_done && done_at < 0 && mission_done(rt)) done_at = rt->state.t;
    if (done_at >= 0 && rt->state.t > done_at + 5.0) break;
  }
}

/* ---- options ---------------------------------------------------------------- */
static int parse(int argc, char **argv, run_opts_t *o) {
  static const struct option opts[] = {
      {"if", required_argument, 0, 'i'},        {"vehicle", required_argument, 0, 'v'},
      {"clock", required_argument, 0, 'c'},     {"step", required_argument, 0, 's'},
      {"duration", required_argument, 0, 'D'},  {"seed", required_argument, 0, 'S'},
      {"out", required_argument, 0, 'o'},       {"depth", required_argument, 0, 'd'},
      {"ballast", required_argument, 0, 'b'},   {"density", required_argument, 0, 'r'},
      {"seabed", required_argument, 0, 'B'},    {"hb-timeout", required_argument, 0, 'H'},
      {"safe", required_argument, 0, 'a'},      {"grace", required_argument, 0, 'g'},
      {"telemetry-rate", required_argument, 0, 't'}, {"priority", required_argument, 0, 'P'},
      {"cpu", required_argument, 0, 'C'},       {"controller", required_argument, 0, 'x'},
      {"until-done", no_argument, 0, 'u'},      {"quiet", no_argument, 0, 'q'},
      {"leak-at", required_argument, 0, 'L'},   {"fault", required_argument, 0, 'F'},   {"controller-stop-at", required_argument, 0, 'K'},
      {"help", no_argument, 0, 'h'},            {0, 0, 0, 0}};
  *o = (run_opts_t){.ifname = "vcan0", .vehicle = CLI_DEFAULT_VEHICLE, .out = "run",
                    .clock = CLOCK_MODE_REALTIME, .step = 0.001, .duration = 600.0,
                    .depth = 0.3, .ballast_cc = 450.0, .hb_timeout = 1.0, .grace = 2.0,
                    .tel_rate = 10.0, .seed = 1, .safe = BENCH_SAFE_NEUTRAL, .priority = 80,
                    .cpu = -1, .leak_at = -1.0, .ctl_stop_at = -1.0};
  int c;
  double x;
  optind = 1;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    int bad = 0;
    switch (c) {
    case 'i': o->ifname = optarg; break;
    case 'v': o->vehicle = optarg; break;
    case 'c':
      if (!strcmp(optarg, "realtime")) o->clock = CLOCK_MODE_REALTIME;
      else if (!strcmp(optarg, "lockstep")) o->clock = CLOCK_MODE_LOCKSTEP;
      else bad = (fprintf(stderr, "hugbench run: --clock: realtime or lockstep\n"), 1);
      break;
    case 's': bad = cli_parse_double("--step", optarg, &o->step); break;
    case 'D': bad = cli_parse_double("--duration", optarg, &o->duration); break;
    case 'S': {
      char *end;
      errno = 0;
      unsigned long long v = strtoull(optarg, &end, 0);
      if (errno || *end || end == optarg) bad = (fprintf(stderr, "hugbench run: --seed: '%s'\n", optarg), 1);
      o->seed = v;
      break;
    }
    case 'o': o->out = optarg; break;
    case 'd': bad = cli_parse_double("--depth", optarg, &o->depth); break;
    case 'b': bad = cli_parse_double("--ballast", optarg, &o->ballast_cc); break;
    case 'r': bad = cli_parse_double("--density", optarg, &o->density); break;
    case 'B': bad = cli_parse_double("--seabed", optarg, &o->seabed); break;
    case 'H': bad = cli_parse_double("--hb-timeout", optarg, &o->hb_timeout); break;
    case 'a':
      if (!strcmp(optarg, "hold")) o->safe = BENCH_SAFE_HOLD;
      else if (!strcmp(optarg, "neutral")) o->safe = BENCH_SAFE_NEUTRAL;
      else bad = (fprintf(stderr, "hugbench run: --safe: hold or neutral\n"), 1);
      break;
    case 'g': bad = cli_parse_double("--grace", optarg, &o->grace); break;
    case 't': bad = cli_parse_double("--telemetry-rate", optarg, &o->tel_rate); break;
    case 'P':
      bad = cli_parse_double("--priority", optarg, &x);
      o->priority = (int)x;
      break;
    case 'C':
      bad = cli_parse_double("--cpu", optarg, &x);
      o->cpu = (int)x;
      break;
    case 'x': o->controller = optarg; break;
    case 'u': o->until_done = 1; break;
    case 'L': bad = cli_parse_double("--leak-at", optarg, &o->leak_at); break;
    case 'F':
      if (o->n_faults == BENCH_MAX_FAULTS) {
        fprintf(stderr, "hugbench run: at most %d --fault\n", BENCH_MAX_FAULTS);
        return CLI_EXIT_USAGE;
      }
      o->fault_specs[o->n_faults++] = optarg;
      break;
    case 'K': bad = cli_parse_double("--controller-stop-at", optarg, &o->ctl_stop_at); break;
    case 'q': o->quiet = 1; break;
    case 'h': run_help(); return -1;
    default: return CLI_EXIT_USAGE;
    }
    if (bad) return CLI_EXIT_USAGE;
  }
  if (optind < argc) {
    fprintf(stderr, "hugbench run: unexpected argument '%s'\n", argv[optind]);
    return CLI_EXIT_USAGE;
  }
  if (!(o->step > 0.0 && o->step <= 0.01) || !(o->duration > 0.0) || !(o->hb_timeout > 0.0) ||
      !(o->grace > 0.0) || !(o->tel_rate > 0.0 && o->tel_rate <= 1.0 / o->step)) {
    fprintf(stderr, "hugbench run: --step in (0, 0.01], --duration, --hb-timeout, --grace "
                    "positive, --telemetry-rate in (0, 1/step]\n");
    return CLI_EXIT_USAGE;
  }
  return 0;
}

static void print_summary(FILE *f, const run_opts_t *o, const bench_rt_t *rt,
                          const bench_writer_t *w, const bench_latency_t *lat,
                          const canio_sock_stats_t *ss, const char *vehicle_name) {
  const bench_summary_t *m = &w->sum;
  const canio_rx_stats_t *rs = &rt->rx.stats;
  fprintf(f, "hugbench run: %s, %s clock, step %.4g s, seed %llu, interface %s\n", vehicle_name,
          o->clock == CLOCK_MODE_LOCKSTEP ? "lockstep" : "realtime", o->step,
          (unsigned long long)o->seed, o->ifname);
  fprintf(f, "  simulated          %.1f s, %llu control cycles (%llu late)\n", rt->state.t,
          (unsigned long long)rt->counters.cycles, (unsigned long long)rt->counters.cycles_late);
  fprintf(f, "  maximum depth      %.2f m\n", rt->max_depth);
  if (m->dive_n)
    fprintf(f, "  steady dive        path angle %.2f deg (%.2f..%.2f), horizontal %.3f m/s\n",
            m->dive_path_sum / (double)m->dive_n, m->dive_path_min, m->dive_path_max,
            m->dive_hspeed_sum / (double)m->dive_n);
  if (m->climb_n)
    fprintf(f, "  steady climb       path angle %.2f deg (%.2f..%.2f), horizontal %.3f m/s\n",
            m->climb_path_sum / (double)m->climb_n, m->climb_path_min, m->climb_path_max,
            m->climb_hspeed_sum / (double)m->climb_n);
  fprintf(f, "  max horizontal     %.3f m/s (%.2f kn)\n", m->hspeed_max, m->hspeed_max / 0.514444);
  fprintf(f, "  cycles             %d surfacing(s); last cycle distance %.1f m\n", m->cycles,
          m->cycle_distance);
  fprintf(f, "  energy used        %.2f Wh\n", m->energy_first_wh - m->energy_last_wh);
  fprintf(f, "  controller         mode %d state %d faults 0x%02x%s\n", rt->cmd.mode,
          rt->cmd.state, rt->cmd.faults, rt->watchdog_tripped ? "; WATCHDOG TRIPPED" : "");
  if (rt->wd_trip_time >= 0)
    fprintf(f, "  watchdog           tripped at %.3f s (last heartbeat %.3f s)\n", rt->wd_trip_time,
            rt->cmd.t_hb);
  fprintf(f,
          "  CAN                tx %llu, rx %llu ok %u; rejected: unknown %u, length %u, rtr %u, "
          "fd %u, ext %u, error frames %u, crc %u, counter stuck %u, jump %u (lost %u), range "
          "%u; tx errors %llu, tx dropped %llu, rx overflow %llu, netdown %llu\n",
          (unsigned long long)rt->counters.frames_tx, (unsigned long long)rt->counters.frames_rx,
          rs->ok, rs->unknown_id, rs->wrong_len, rs->rtr, rs->fd, rs->ext, rs->error_frames,
          rs->bad_crc, rs->counter_stuck, rs->counter_jump, rs->frames_lost, rs->out_of_range,
          (unsigned long long)rt->counters.tx_errors, (unsigned long long)ss->tx_dropped,
          (unsigned long long)ss->rx_overflow_drops, (unsigned long long)ss->netdown);
  if (o->clock == CLOCK_MODE_REALTIME && lat->count)
    fprintf(f,
            "  wake latency       min %.1f us, p50 %.1f us, p99 %.1f us, max %.1f us, avg %.1f "
            "us over %llu wake-ups; overruns %llu\n",
            (double)lat->min_ns / 1e3, (double)bench_latency_quantile(lat, 0.5) / 1e3,
            (double)bench_latency_quantile(lat, 0.99) / 1e3, (double)lat->max_ns / 1e3,
            (double)lat->sum_ns / (double)lat->count / 1e3, (unsigned long long)lat->count,
            (unsigned long long)lat->overruns);
  fprintf(f, "  record             %s/telemetry.csv (%ld rows), %s/trace.log (%ld frames), "
             "%s/events.csv%s\n",
          o->out, m->snapshots, o->out, m->frames, o->out,
          m->write_errors ? " -- INCOMPLETE: write errors" : "");
  if (rt->counters.snapshots_dropped || rt->counters.frames_dropped)
    fprintf(f, "  writer overrun     %llu snapshots, %llu frames not recorded\n",
            (unsigned long long)rt->counters.snapshots_dropped,
            (unsigned long long)rt->counters.frames_dropped);
}

int cmd_run(int argc, char **argv) {
  run_opts_t o;
  int rc = parse(argc, argv, &o);
  if (rc) return rc < 0 ? CLI_EXIT_OK : rc;

  char err[768];
  /* faults are checked before anything starts */
  static bench_fault_t faults[BENCH_MAX_FAULTS];
  for (int i = 0; i < o.n_faults; i++)
    if (bench_fault_parse(o.fault_specs[i], o.duration, &faults[i], err, sizeof err) != 0) {
      fprintf(stderr, "hugbench run: --fault: %s\n", err);
      return CLI_EXIT_USAGE;
    }
  static cli_vehicle_t v;
  static plant_sensor_params_t sp;
  rc = bench_vehicle_load_ex(o.vehicle, &v.params, &sp, &v.info, err, sizeof err);
  if (rc != BENCH_VEHICLE_OK) {
    fprintf(stderr, "hugbench: %s\n", err);
    return CLI_EXIT_INPUT;
  }
  plant_env_default(&v.env, o.density > 0.0 ? o.density : v.params.trim_density);
  v.env.seabed = o.seabed;
  if ((rc = plant_init(&v.model, &v.params, &v.env, 0)) != PLANT_OK) {
    fprintf(stderr, "hugbench run: %s: %s\n", o.vehicle, plant_strerror(rc));
    return CLI_EXIT_INPUT;
  }
  if (mkdir(o.out, 0777) != 0 && errno != EEXIST) {
    fprintf(stderr, "hugbench run: %s: cannot create: %s\n", o.out, strerror(errno));
    return CLI_EXIT_OUTPUT;
  }

  static canio_sock_t sock;
  canio_sock_opts_t so;
  canio_sock_opts_default(&so);
  so.consume_err = 0; /* error frames reach the checks and are counted there too */
  if ((rc = canio_sock_open(&sock, o.ifname, NULL, 0, &so)) != CANIO_SOCK_OK) {
    fprintf(stderr, "hugbench run: %s\n", canio_sock_errmsg(&sock));
    return CLI_EXIT_CAN;
  }

  /* the rings: storage allocated once, here, before the loop */
  static bench_ring_t snaps, frames, events;
  size_t nsnap = 4096, nframe = 1u << 16, nev = 1024;
  void *s1 = calloc(nsnap, sizeof(bench_snapshot_t)), *s2 = calloc(nframe, sizeof(canio_frame_t)),
       *s3 = calloc(nev, sizeof(bench_event_t));
  if (!s1 || !s2 || !s3) {
    fprintf(stderr, "hugbench run: out of memory\n");
    return CLI_EXIT_FAIL;
  }
  bench_ring_init(&snaps, s1, nsnap, sizeof(bench_snapshot_t));
  bench_ring_init(&frames, s2, nframe, sizeof(canio_frame_t));
  bench_ring_init(&events, s3, nev, sizeof(bench_event_t));

  static bench_rt_t rt;
  bench_rt_config_t cfg = {.step = o.step, .control_period = 0.1, .hb_timeout = o.hb_timeout,
                           .safe_action = o.safe, .telemetry_period = 1.0 / o.tel_rate,
                           .seed = o.seed, .drain_in_step = o.clock == CLOCK_MODE_REALTIME,
                           .batch_cycle = o.clock == CLOCK_MODE_LOCKSTEP};
  bench_bus_t bus = {bus_send, bus_recv, &sock, bus_send_many};
  if (bench_rt_init(&rt, &cfg, &v.model, &sp, bus, o.depth, o.ballast_cc * 1e-6, 0.0) != 0) {
    fprintf(stderr, "hugbench run: bad loop configuration\n");
    return CLI_EXIT_USAGE;
  }
  rt.snapshots = &snaps;
  rt.frames = &frames;
  rt.events = &events;
  rt.leak_at = o.leak_at;
  for (int i = 0; i < o.n_faults; i++) bench_rt_add_fault(&rt, &faults[i]);

  static bench_writer_t w;
  if (bench_writer_start(&w, o.out, o.ifname, &snaps, &frames, &events, err, sizeof err) != 0) {
    fprintf(stderr, "hugbench run: %s\n", err);
    return CLI_EXIT_OUTPUT;
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  signal(SIGPIPE, SIG_IGN);

  record_info_t ri = {.dir = o.out, .clock = o.clock == CLOCK_MODE_LOCKSTEP ? "lockstep" : "realtime",
                      .ifname = o.ifname, .scenario_id = "run", .scenario_title = "hugbench run",
                      .seed = (unsigned long long)o.seed, .vehicle = &v.info, .step = o.step,
                      .duration = o.duration};
  if (record_run_json(&ri, NULL, NULL, 0) != 0)
    fprintf(stderr, "hugbench run: warning: %s/run.json cannot be written\n", o.out);
  pid_t ctl = o.controller ? start_controller(&o) : 0;
  if (o.controller && o.clock == CLOCK_MODE_LOCKSTEP) {
    /* let the controller open its socket before the first heartbeat */
    struct timespec ts = {0, 300000000};
    nanosleep(&ts, NULL);
  }

  static bench_latency_t lat;
  bench_latency_reset(&lat);
  loop_ctx_t lc = {.rt = &rt, .sock = &sock, .o = &o, .lat = &lat, .ctl = ctl, .rc = 0};
  if (o.clock == CLOCK_MODE_REALTIME) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
      fprintf(stderr, "hugbench run: warning: mlockall failed (%s): pages may fault in the loop\n",
              strerror(errno));
    pthread_t th;
    pthread_create(&th, NULL, realtime_loop, &lc);
    pthread_join(th, NULL);
    if (lc.warn[0]) fprintf(stderr, "hugbench run: warning: %s\n", lc.warn);
  } else {
    lockstep_loop(&lc);
  }
  bench_rt_finish(&rt, g_stop ? 4 : 3);
  if (lc.ctl_stopped) kill(ctl, SIGCONT);
  int cstatus = 0, cstop = ctl > 0 ? stop_controller(ctl, &cstatus) : -1;
  canio_sock_stats_t ss;
  canio_sock_stats(&sock, &ss);
  bench_writer_stop(&w);
  canio_sock_close(&sock);

  int ok = lc.rc == 0 && w.sum.write_errors == 0;
  if (record_run_json(&ri, &rt, &lat, !g_stop && w.sum.write_errors == 0) != 0 ||
      record_verdicts_none(&ri, ok) != 0)
    fprintf(stderr, "hugbench run: warning: %s/run.json or verdicts.json cannot be written\n",
            o.out);
  char path[1024];
  snprintf(path, sizeof path, "%s/summary.txt", o.out);
  FILE *sf = fopen(path, "w");
  if (sf) {
    print_summary(sf, &o, &rt, &w, &lat, &ss, v.info.name);
    fclose(sf);
  }
  if (!o.quiet) print_summary(stdout, &o, &rt, &w, &lat, &ss, v.info.name);
  if (ctl > 0 && !o.quiet)
    printf("  controller process %s (status %d)\n",
           cstop == 0 ? "exited" : (cstop == 1 ? "stopped with SIGTERM" : "killed"),
           WIFEXITED(cstatus) ? WEXITSTATUS(cstatus) : -1);
  free(s1);
  free(s2);
  free(s3);
  if (lc.rc) return lc.rc;
  if (o.until_done && !mission_done(&rt)) {
    fprintf(stderr, "hugbench run: the controller did not report its mission done\n");
    return CLI_EXIT_FAIL;
  }
  return CLI_EXIT_OK;
}
