/* hugbench monitor: the live state of a run, from DDS. */
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "hug/canio_ctl.h"
#include "cli.h"
#include "hug/bench_rt.h"
#include "hug/ddspub.h"

#define DEG (180.0 / 3.14159265358979323846)

static volatile sig_atomic_t g_quit;

static void on_signal(int sig) {
  (void)sig;
  g_quit = 1;
}

static void monitor_help(void) {
  printf("usage: hugbench monitor [OPTIONS]\n"
         "\n"
         "Subscribes to a bench run's DDS topics (dds/README.md) and shows its state live:\n"
         "depth, attitude, speeds, ballast, shifter, thruster, battery, faults, check\n"
         "verdicts and loop statistics, redrawn 4 times a second; or streams the vehicle\n"
         "state as CSV (--csv; the columns and decimals of telemetry.csv).  A monitor\n"
         "started late gets the run's latest status and every verdict so far.  It exits\n"
         "when the run ends, or on Ctrl-C.  Once subscribed (and Ctrl-C handled) it says so\n"
         "on standard error: \"hugbench monitor: listening (DDS domain N, native names)\".\n"
         "\n"
         "  --dds-domain N     DDS domain id (default: 0, or CYCLONEDDS_URI's)\n"
         "  --dds-config URI   Cyclone DDS configuration (XML or file://PATH; default\n"
         "                     CYCLONEDDS_URI; without either, loopback only, as the bench):\n"
         "                     for another machine, name its interface and address as a peer\n"
         "  --ros2-names       the ROS 2 topic and type names (hugbench --ros2-names)\n"
         "  --run ID           follow this run id (default: the first run seen)\n"
         "  --csv              the vehicle state as CSV on standard output\n"
         "  --timeout S        give up after S seconds without any sample (default: wait)\n"
         "  --help             this text\n"
         "\n"
         "Exit status: 0 the run ended (or Ctrl-C); 1 --timeout passed with nothing heard;\n"
         "             2 bad command line; 5 DDS cannot start.\n");
}

/* The CSV columns: telemetry.csv's names, units and decimals. */
static const struct {
  const char *name;
  int col; /* telemetry column (signals.c) */
} k_csv[] = {{"t_s", 0},        {"north_m", 1},        {"east_m", 2},         {"depth_m", 3},
             {"roll_deg", 4},   {"pitch_deg", 5},      {"yaw_deg", 6},        {"u_m_s", 7},
             {"v_m_s", 8},      {"w_m_s", 9},          {"speed_m_s", 13},     {"alpha_deg", 14},
             {"path_angle_deg", 15}, {"horizontal_m_s", 16}, {"vertical_m_s", 17},
             {"altitude_m", 18}};
#define N_CSV (sizeof k_csv / sizeof k_csv[0])

static void csv_row(const hugbench_VehicleState *s) {
  double v[N_CSV] = {s->t,          s->north,       s->east,  s->depth, s->roll * DEG,
                     s->pitch * DEG, s->yaw * DEG,  s->u,     s->v,     s->w,
                     s->speed,      s->alpha * DEG, s->path_angle * DEG,  s->horizontal_speed,
                     s->vertical_speed, s->altitude};
  for (size_t i = 0; i < N_CSV; i++)
    printf("%s%.*f", i ? "," : "", bench_signal_precision(k_csv[i].col), v[i]);
  putchar('\n');
}

typedef struct {
  int have_state, have_sens, have_act, have_status;
  hugbench_VehicleState st;
  hugbench_Sensors se;
  hugbench_Actuators ac;
  hugbench_BenchStatus bs;
  char status_run[96], scenario[64], title[160], clock[16], ifname[32], faults[256];
  struct {
    char id[64];
    int result;
    double lo, hi, actual, t;
    char unit[16];
  } v[DDSPUB_MAX_VERDICTS];
  int nv;
} view_t;

static const char *state_name(int s) {
  static const char *const n[] = {"init", "descend", "turn", "ascend", "at surface",
                                  "level", "safe",    "done", "surfacing"};
  s &= 0x7F;
  return s >= 0 && s < 9 ? n[s] : "?";
}

static void draw(const view_t *w, int tty) {
  if (tty) printf("\033[H\033[2J");
  printf("hugbench monitor  run %s  %s (%s)\n", w->status_run[0] ? w->status_run : "?",
         w->scenario, w->title);
  if (w->have_status)
    printf("  bench   t %.1f / %.0f s, %s clock, %s, step %.4g s, %s; cycles %llu (%llu answered incomplete)\n",
           w->bs.t, w->bs.duration, w->clock, w->ifname, w->bs.step,
           w->bs.run_state == 1 ? "running" : w->bs.run_state == 3 ? "ENDED" : "ABORTED",
           (unsigned long long)w->bs.cycles, (unsigned long long)w->bs.cycles_late);
  if (w->have_state)
    printf("  vehicle t %8.1f s  depth %7.2f m  altitude %7.2f m  pitch %6.1f  roll %6.1f  "
           "heading %6.1f deg\n"
           "          speed %.3f m/s  horizontal %.3f m/s  vertical %+.3f m/s  path %6.1f deg  "
           "alpha %5.2f deg\n",
           w->st.t, w->st.depth, w->st.altitude, w->st.pitch * DEG, w->st.roll * DEG,
           fmod(w->st.yaw * DEG + 360.0, 360.0), w->st.speed, w->st.horizontal_speed,
           w->st.vertical_speed, w->st.path_angle * DEG, w->st.alpha * DEG);
  if (w->have_act)
    printf("  actuators ballast %+6.1f cc (cmd %+6.1f)  shifter %+6.1f mm (cmd %+6.1f)  rudder "
           "%+5.1f deg  thruster %5.0f rpm (cmd %5.0f)\n"
           "          battery %.2f V %.2f A %.1f Wh  controller state %s, faults 0x%02x%s%s\n",
           w->ac.ballast * 1e6, w->ac.ballast_cmd * 1e6, w->ac.shifter * 1e3,
           w->ac.shifter_cmd * 1e3, w->ac.rudder * DEG, w->ac.rpm, w->ac.rpm_cmd,
           w->ac.battery_voltage, w->ac.battery_current, w->ac.battery_energy / 3600.0,
           state_name(w->ac.ctrl_state), w->ac.ctrl_faults, w->ac.leak ? "  LEAK" : "",
           w->ac.watchdog ? "  WATCHDOG" : "");
  if (w->have_sens)
    printf("  sensors depth %.2f m  heading %.1f deg  DVL %s  GPS %s\n", w->se.depth,
           w->se.imu_heading * DEG, w->se.dvl_valid ? "lock" : "no lock",
           w->se.gps_fix ? "fix" : "no fix");
  if (w->have_status) {
    printf("  faults  %s\n", w->faults[0] ? w->faults : "none");
    printf("  CAN     tx %llu rx %llu rejected %llu tx errors %llu",
           (unsigned long long)w->bs.can_tx, (unsigned long long)w->bs.can_rx,
           (unsigned long long)w->bs.can_rx_rejected, (unsigned long long)w->bs.can_tx_errors);
    if (w->bs.latency_max > 0)
      printf("; wake latency p50 %.1f p99 %.1f max %.1f us, overruns %llu",
             w->bs.latency_p50 * 1e6, w->bs.latency_p99 * 1e6, w->bs.latency_max * 1e6,
             (unsigned long long)w->bs.overruns);
    if (w->bs.can_controller == 1) printf("\n  CAN ctl virtual: bitrate, state and error counters do not apply");
    else if (w->bs.can_controller == 2)
      printf("\n  CAN ctl %u bit/s, %s, error counters tx %u rx %u; bus-off %u, error-passive %u, "
             "restarts %u",
             (unsigned)w->bs.can_bitrate, canio_ctl_state_name(w->bs.can_state == 255 ? -1 : w->bs.can_state),
             (unsigned)w->bs.can_tx_error_counter, (unsigned)w->bs.can_rx_error_counter,
             (unsigned)w->bs.can_bus_off, (unsigned)w->bs.can_error_passive,
             (unsigned)w->bs.can_restarts);
    printf("\n  checks  %u: %u pass, %u fail, %u pending\n", w->bs.checks, w->bs.checks_passed,
           w->bs.checks_failed, w->bs.checks_pending);
  }
  for (int i = 0; i < w->nv; i++)
    printf("    %-26s %-13s [%g, %g] %s, actual %.4g at %.1f s\n", w->v[i].id,
           w->v[i].result == 1 ? "pass" : w->v[i].result == 0 ? "FAIL" : "not evaluated",
           w->v[i].lo, w->v[i].hi, w->v[i].unit, w->v[i].actual, w->v[i].t);
  fflush(stdout);
}

/* Takes what one poll brought for the run followed (the one asked for,
 * else the first seen) into the view; CSV rows as they come.  Returns 1
 * when the run's status says it ended. */
static int take(view_t *w, const ddspub_take_t *tk, char *run, size_t runlen, int csv) {
  int ended = 0;
  if (!run[0]) {
    if (tk->have_status) snprintf(run, runlen, "%s", tk->status.run_id);
    else if (tk->have_state) snprintf(run, runlen, "%s", tk->state.run_id);
  }
  for (int i = 0; i < tk->n_states; i++)
    if (!strcmp(tk->states[i].run_id, run)) {
      if (csv) csv_row(&tk->states[i]);
      w->st = tk->states[i];
      w->have_state = 1;
    }
  if (tk->have_sensors && !strcmp(tk->sensors.run_id, run)) {
    w->se = tk->sensors;
    w->have_sens = 1;
  }
  if (tk->have_actuators && !strcmp(tk->actuators.run_id, run)) {
    w->ac = tk->actuators;
    w->have_act = 1;
  }
  if (tk->have_status && !strcmp(tk->status.run_id, run)) {
    w->bs = tk->status;
    w->have_status = 1;
    snprintf(w->status_run, sizeof w->status_run, "%s", tk->status.run_id);
    snprintf(w->scenario, sizeof w->scenario, "%s", tk->status.scenario_id);
    snprintf(w->title, sizeof w->title, "%s", tk->status.scenario_title);
    snprintf(w->clock, sizeof w->clock, "%s", tk->status.clock);
    snprintf(w->ifname, sizeof w->ifname, "%s", tk->status.can_interface);
    snprintf(w->faults, sizeof w->faults, "%s", tk->status.faults);
    if (tk->status.run_state == 3 || tk->status.run_state == 4) ended = 1;
  }
  for (int i = 0; i < tk->n_verdicts; i++) {
    const hugbench_Verdict *v = &tk->verdicts[i];
    if (strcmp(v->run_id, run) != 0) continue;
    int k = 0;
    while (k < w->nv && strcmp(w->v[k].id, v->check_id) != 0) k++;
    if (k == w->nv && w->nv < DDSPUB_MAX_VERDICTS) w->nv++;
    if (k >= w->nv) continue;
    snprintf(w->v[k].id, sizeof w->v[k].id, "%s", v->check_id);
    snprintf(w->v[k].unit, sizeof w->v[k].unit, "%s", v->unit);
    w->v[k].result = v->result;
    w->v[k].lo = v->expected_lo;
    w->v[k].hi = v->expected_hi;
    w->v[k].actual = v->actual;
    w->v[k].t = v->t;
  }
  return ended;
}

int cmd_monitor(int argc, char **argv) {
  static const struct option opts[] = {
      {"dds-domain", required_argument, 0, 'd'}, {"dds-config", required_argument, 0, 'c'},
      {"ros2-names", no_argument, 0, 'r'},       {"run", required_argument, 0, 'R'},
      {"csv", no_argument, 0, 'C'},              {"timeout", required_argument, 0, 't'},
      {"help", no_argument, 0, 'h'},             {0, 0, 0, 0}};
  ddspub_opts_t o;
  ddspub_opts_default(&o);
  const char *follow = NULL;
  int csv = 0, c;
  double timeout = -1.0, x;
  optind = 1;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
    case 'd':
      if (cli_parse_double("--dds-domain", optarg, &x) || x < 0 || x > 230 || x != floor(x)) {
        fprintf(stderr, "hugbench monitor: --dds-domain: 0..230\n");
        return BENCH_EXIT_USAGE;
      }
      o.domain = (int)x;
      break;
    case 'c': o.config = optarg; break;
    case 'r': o.naming = DDSPUB_NAMES_ROS2; break;
    case 'R': follow = optarg; break;
    case 'C': csv = 1; break;
    case 't':
      if (cli_parse_double("--timeout", optarg, &timeout) || !(timeout > 0)) {
        fprintf(stderr, "hugbench monitor: --timeout: a positive number of seconds\n");
        return BENCH_EXIT_USAGE;
      }
      break;
    case 'h': monitor_help(); return BENCH_EXIT_OK;
    default: return BENCH_EXIT_USAGE;
    }
  }
  if (optind < argc) {
    fprintf(stderr, "hugbench monitor: unexpected argument '%s'\n", argv[optind]);
    return BENCH_EXIT_USAGE;
  }
  char err[512];
  ddspub_sub_t *sub;
  if (ddspub_sub_open(&sub, &o, err, sizeof err) != DDSPUB_OK) {
    fprintf(stderr, "hugbench monitor: %s\n", err);
    return 5;
  }
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  /* ready: whoever started the monitor may start the run (or press Ctrl-C) */
  if (o.domain >= 0)
    fprintf(stderr, "hugbench monitor: listening (DDS domain %d, %s names)\n", o.domain,
            o.naming == DDSPUB_NAMES_ROS2 ? "ROS 2" : "native");
  else
    fprintf(stderr, "hugbench monitor: listening (the default DDS domain, %s names)\n",
            o.naming == DDSPUB_NAMES_ROS2 ? "ROS 2" : "native");
  static ddspub_take_t tk;
  static view_t w;
  char run[96] = "";
  if (follow) snprintf(run, sizeof run, "%s", follow);
  int tty = isatty(1), ended = 0, rc = BENCH_EXIT_OK;
  double quiet = 0.0, since_draw = 0.0;
  if (csv) {
    for (size_t i = 0; i < N_CSV; i++) printf("%s%s", i ? "," : "", k_csv[i].name);
    putchar('\n');
    fflush(stdout);
  }
  while (!g_quit && !ended) {
    int n = ddspub_sub_poll(sub, 0.25, &tk);
    if (n < 0) {
      fprintf(stderr, "hugbench monitor: DDS read failed\n");
      rc = 5;
      break;
    }
    quiet = n > 0 ? 0.0 : quiet + 0.25;
    if (timeout > 0 && quiet >= timeout) {
      fprintf(stderr, "hugbench monitor: nothing heard for %g s\n", timeout);
      rc = w.have_status ? BENCH_EXIT_OK : BENCH_EXIT_FAIL;
      break;
    }
    if (take(&w, &tk, run, sizeof run, csv)) ended = 1;
    if (csv) {
      fflush(stdout);
      continue;
    }
    /* redrawn 4 times a second on a terminal, once a second otherwise */
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    double now = (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
    if (ended || now - since_draw >= (tty ? 0.25 : 1.0)) {
      if (w.have_state || w.have_status) draw(&w, tty);
      since_draw = now;
    }
  }
  if (!csv && ended) printf("hugbench monitor: the run ended (%s)\n",
                            w.bs.run_state == 3 ? "completed" : "aborted");
  ddspub_sub_close(sub);
  return rc;
}
