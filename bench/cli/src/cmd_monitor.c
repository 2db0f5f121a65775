/* hugbench monitor: the live state of a run, from DDS (monitor_view.h lays it out). */
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "hug/bench_rt.h"
#include "hug/bench_scenario.h"
#include "hug/ddspub.h"
#include "monitor_view.h"

#define DEG (180.0 / 3.14159265358979323846)
#define LIST_WAIT 2.0 /* s: --list's default time to hear the runs */

static volatile sig_atomic_t g_quit;

static void on_signal(int sig) {
  (void)sig;
  g_quit = 1;
}

static void monitor_help(void) {
  printf("usage: hugbench monitor [OPTIONS]\n"
         "       hugbench monitor --list [--timeout S] [DDS OPTIONS]\n"
         "\n"
         "Subscribes to the bench runs' DDS topics (dds/README.md) and shows one run's\n"
         "state live: the first run heard, or --run ID.  A monitor started late gets the\n"
         "run's latest status and every verdict so far.  It exits when the run ends, on\n"
         "Ctrl-C, or after --timeout.  Once subscribed (and Ctrl-C handled) it says so on\n"
         "standard error: \"hugbench monitor: listening (DDS domain N, native names)\".\n"
         "\n"
         "On a terminal: a screen redrawn 4 times a second, laid out for the terminal's\n"
         "width (80 columns, and wider when there is room; TIOCGWINSZ, else COLUMNS):\n"
         "bench (time, clock, cycles, start), vehicle, actuators, controller (mode, state,\n"
         "fault bits by name), sensors, the bench's active faults (their names and kinds),\n"
         "CAN counters, wake latency, checks and every verdict.\n"
         "Not on a terminal (or --plain): lines, no screen.  A line naming the run; then\n"
         "at most one line a second, and one at once when the run's state, the active\n"
         "faults or the controller's state or fault bits change, of key=value fields:\n"
         "  t (s)  run (running, ended, aborted)  depth (m)  pitch, heading (deg)\n"
         "  speed (m/s)  ballast (cc)  state, ctl_faults (the controller's; names)\n"
         "  faults (the bench's active faults)  pass, fail, pending (checks)\n"
         "(a value with a space is quoted); a line \"check ID RESULT actual ...\" for each\n"
         "verdict as it falls; at the end \"hugbench monitor: the run ended (completed)\".\n"
         "\n"
         "Several runs on one domain (hugbench suite -j N, two benches): the monitor says\n"
         "so on standard error (and on the screen), names the run it follows, and ignores\n"
         "the others; --list shows them all, --run ID picks one.\n"
         "\n"
         "  --list            list the runs heard on the domain within --timeout S\n"
         "                    (default 2 s): run id, scenario, start time (UTC), state\n"
         "                    (of the naming asked for: --ros2-names lists those runs)\n"
         "  --run ID          follow this run id (default: the first run heard)\n"
         "  --plain           the line form even on a terminal\n"
         "  --csv             the vehicle state as CSV on standard output (the columns\n"
         "                    and decimals of telemetry.csv)\n"
         "  --timeout S       give up after S seconds without a sample of the run\n"
         "                    (default: wait); with --list, how long to listen\n"
         "  --dds-domain N    DDS domain id (default: 0, or CYCLONEDDS_URI's)\n"
         "  --dds-config URI  Cyclone DDS configuration (XML or file://PATH; default\n"
         "                    CYCLONEDDS_URI; without either, loopback only, as the\n"
         "                    bench): for another machine, name its interface and\n"
         "                    address as a peer\n"
         "  --ros2-names      the ROS 2 topic and type names (hugbench --ros2-names)\n"
         "  --help            this text\n"
         "\n"
         "Exit status: 0 the run ended, Ctrl-C, or a timeout after its status was heard;\n"
         "             --list: runs were heard; 1 a timeout with no status heard (--list:\n"
         "             no run heard); 2 bad command line; 5 DDS cannot start.\n");
}

/* The CSV columns: telemetry.csv's (hug/rpt_signals.def: names and
 * decimals), each with its value from the DDS vehicle state. */
#define N_CSV 16
typedef struct {
  int col; /* BENCH_SIG_* */
  double v;
} csv_cell_t;

static void csv_cells(const hugbench_VehicleState *s, csv_cell_t c[N_CSV]) {
  const csv_cell_t x[N_CSV] = {
      {BENCH_SIG_t_s, s->t},
      {BENCH_SIG_north_m, s->north},
      {BENCH_SIG_east_m, s->east},
      {BENCH_SIG_depth_m, s->depth},
      {BENCH_SIG_roll_deg, s->roll * DEG},
      {BENCH_SIG_pitch_deg, s->pitch * DEG},
      {BENCH_SIG_yaw_deg, bench_rt_heading_deg(s->yaw)},
      {BENCH_SIG_u_m_s, s->u},
      {BENCH_SIG_v_m_s, s->v},
      {BENCH_SIG_w_m_s, s->w},
      {BENCH_SIG_speed_m_s, s->speed},
      {BENCH_SIG_alpha_deg, s->alpha * DEG},
      {BENCH_SIG_path_angle_deg, s->path_angle * DEG},
      {BENCH_SIG_horizontal_m_s, s->horizontal_speed},
      {BENCH_SIG_vertical_m_s, s->vertical_speed},
      {BENCH_SIG_altitude_m, s->altitude},
  };
  memcpy(c, x, sizeof x);
}

/* The header: the columns of the cells of any state. */
static void csv_header(void) {
  csv_cell_t c[N_CSV];
  hugbench_VehicleState zero;
  memset(&zero, 0, sizeof zero);
  csv_cells(&zero, c);
  const scn_signal_t *sig = bench_scenario_signals(NULL);
  for (size_t i = 0; i < N_CSV; i++)
    printf("%s%s", i ? "," : "", sig[c[i].col].name);
}

static void csv_row(const hugbench_VehicleState *s) {
  csv_cell_t c[N_CSV];
  csv_cells(s, c);
  for (size_t i = 0; i < N_CSV; i++)
    printf("%s%.*f", i ? "," : "", bench_rt_signal_precision(c[i].col), c[i].v);
  putchar('\n');
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int same(const char *id, const char *run) {
  return id && run[0] && !strcmp(id, run);
}

/* The terminal's size: TIOCGWINSZ, else COLUMNS and LINES, else 80 x 24. */
static void term_size(int *cols, int *rows) {
  struct winsize ws;
  *cols = 80;
  *rows = 24;
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) {
    *cols = ws.ws_col;
    *rows = ws.ws_row;
    return;
  }
  const char *c = getenv("COLUMNS"), *l = getenv("LINES");
  if (c && atoi(c) > 0) *cols = atoi(c);
  if (l && atoi(l) > 0) *rows = atoi(l);
}

/* The screen, drawn over the last one: home, each line cleared to its end,
 * the rest of the screen cleared (a new size: the whole screen first). */
static void draw_screen(const mv_view_t *w) {
  static mv_screen_t scr;
  static int last_cols = -1, last_rows = -1;
  int cols, rows;
  term_size(&cols, &rows);
  mv_layout(w, cols, rows, &scr);
  fputs(cols != last_cols || rows != last_rows ? "\033[H\033[2J" : "\033[H", stdout);
  last_cols = cols;
  last_rows = rows;
  for (int i = 0; i < scr.n; i++)
    printf("%s\033[K\n", scr.line[i]);
  fputs("\033[J", stdout);
  fflush(stdout);
}

typedef struct {
  int csv, tty, plain, list, picked;
  const char *domain_text;
  char run[96]; /* the run followed ("" until one is heard) */
  mv_view_t w;
  mv_runs_t runs;
  int warned;         /* runs that the warnings have named */
  int defer_warnings; /* the screen is on standard error's terminal: warn at the end */
  char warnings[4][320];
  int n_warnings;
  double last_heard, last_line;
  /* what the plain form last printed a line for */
  int header_done, line_state, line_ctl_state, line_ctl_faults;
  unsigned line_faults;
  int dirty; /* something new since the last line */
} mon_t;

static void warn(mon_t *m, const char *msg) {
  if (m->defer_warnings) {
    if (m->n_warnings < 4) snprintf(m->warnings[m->n_warnings++], sizeof m->warnings[0], "%s", msg);
  } else
    fprintf(stderr, "hugbench monitor: warning: %s\n", msg);
}

/* A warning for each run heard beyond the one followed. */
static void warn_runs(mon_t *m) {
  int total = m->runs.n + m->runs.overflow;
  m->w.n_runs = total;
  if (!m->run[0] || total < 2) return;
  char run[96], id[96];
  mv_clean(run, sizeof run, m->run);
  while (m->warned < m->runs.n) {
    const char *raw = m->runs.r[m->warned++].id;
    if (same(raw, m->run)) continue;
    mv_clean(id, sizeof id, raw);
    char msg[320];
    if (m->picked)
      snprintf(msg, sizeof msg, "%d runs publish on %s: following %s (--run); ignored: %s", total,
               m->domain_text, run, id);
    else
      snprintf(msg, sizeof msg,
               "%d runs publish on %s: following %s (the first heard), not %s; --run ID follows "
               "another (--list lists them)",
               total, m->domain_text, run, id);
    warn(m, msg);
  }
}

/* Takes one poll: notes every run heard, picks the run to follow (the
 * first heard unless --run), takes its samples into the view.  Returns 1
 * when the run's status says it ended. */
static int take_poll(mon_t *m, const ddspub_take_t *tk, double now) {
  for (int i = 0; i < tk->n_statuses; i++)
    mv_runs_status(&m->runs, &tk->statuses[i]);
  for (int i = 0; i < tk->n_states; i++)
    mv_runs_note(&m->runs, tk->states[i].run_id);
  if (tk->have_sensors) mv_runs_note(&m->runs, tk->sensors.run_id);
  if (tk->have_actuators) mv_runs_note(&m->runs, tk->actuators.run_id);
  for (int i = 0; i < tk->n_verdicts; i++)
    mv_runs_note(&m->runs, tk->verdicts[i].run_id);
  if (m->list) return 0;
  if (!m->run[0]) {
    const char *id = tk->n_statuses       ? tk->statuses[0].run_id
                     : tk->n_states       ? tk->states[0].run_id
                     : tk->have_actuators ? tk->actuators.run_id
                     : tk->have_sensors   ? tk->sensors.run_id
                     : tk->n_verdicts     ? tk->verdicts[0].run_id
                                          : NULL;
    if (id) snprintf(m->run, sizeof m->run, "%s", id);
  }
  int ended = 0, heard = 0;
  mv_view_t *w = &m->w;
  for (int i = 0; i < tk->n_states; i++)
    if (same(tk->states[i].run_id, m->run)) {
      if (m->csv) csv_row(&tk->states[i]);
      mv_take_state(w, &tk->states[i]);
      heard = 1;
    }
  if (tk->have_sensors && same(tk->sensors.run_id, m->run)) {
    mv_take_sensors(w, &tk->sensors);
    heard = 1;
  }
  if (tk->have_actuators && same(tk->actuators.run_id, m->run)) {
    mv_take_actuators(w, &tk->actuators);
    heard = 1;
  }
  char line[512];
  for (int i = 0; i < tk->n_statuses; i++) {
    const hugbench_BenchStatus *s = &tk->statuses[i];
    if (!same(s->run_id, m->run)) continue;
    mv_take_status(w, s);
    heard = 1;
    if (s->run_state == 3 || s->run_state == 4) ended = 1;
  }
  /* the plain form opens with the run's line once its status is there (the
   * verdicts and state that came before it follow it) */
  if (m->plain && !m->header_done && w->have_status) {
    mv_plain_header(w, line, sizeof line);
    puts(line);
    m->header_done = 1;
    for (int k = 0; k < w->nv; k++) {
      mv_plain_verdict(&w->v[k], line, sizeof line);
      puts(line);
    }
  }
  for (int i = 0; i < tk->n_verdicts; i++) {
    const hugbench_Verdict *v = &tk->verdicts[i];
    if (!same(v->run_id, m->run)) continue;
    int changed, k = mv_take_verdict(w, v, &changed);
    heard = 1;
    if (m->plain && m->header_done && k >= 0 && changed) {
      mv_plain_verdict(&w->v[k], line, sizeof line);
      puts(line);
    }
  }
  if (heard) {
    m->last_heard = now;
    m->dirty = 1;
  }
  warn_runs(m);
  return ended;
}

/* The plain form: a line a second, or at once when the run's state, the
 * active faults or the controller's state or fault bits change. */
static void plain_update(mon_t *m, double now, int ended) {
  const mv_view_t *w = &m->w;
  if (!m->dirty || !m->header_done) return;
  int st = w->have_status ? w->bs.run_state : -1;
  unsigned f = w->have_status ? w->bs.faults_active : 0;
  int cs = w->have_act ? w->ac.ctrl_state : -1, cf = w->have_act ? w->ac.ctrl_faults : -1;
  if (!ended && now - m->last_line < 1.0 && st == m->line_state && f == m->line_faults &&
      cs == m->line_ctl_state && cf == m->line_ctl_faults)
    return;
  char line[768];
  mv_plain_status(w, line, sizeof line);
  puts(line);
  m->last_line = now;
  m->line_state = st;
  m->line_faults = f;
  m->line_ctl_state = cs;
  m->line_ctl_faults = cf;
  m->dirty = 0;
}

/* The monitor's command line. */
typedef struct {
  ddspub_opts_t o;
  const char *follow; /* --run */
  int plain;
  double timeout; /* s; < 0: none */
} mon_args_t;

/* Parses the command line into a (and m's --csv, --list); -1 to go on, else
 * the exit status. */
static int monitor_args(int argc, char **argv, mon_args_t *a, mon_t *m) {
  static const struct option opts[] = {{"dds-domain", required_argument, 0, 'd'},
                                       {"dds-config", required_argument, 0, 'c'},
                                       {"ros2-names", no_argument, 0, 'r'},
                                       {"run", required_argument, 0, 'R'},
                                       {"csv", no_argument, 0, 'C'},
                                       {"timeout", required_argument, 0, 't'},
                                       {"list", no_argument, 0, 'l'},
                                       {"plain", no_argument, 0, 'p'},
                                       {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
  ddspub_opts_default(&a->o);
  a->follow = NULL;
  a->plain = 0;
  a->timeout = -1.0;
  int c;
  double x;
  optind = 1;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
    case 'd':
      if (cli_parse_double("--dds-domain", optarg, &x) || x < 0 || x > 230 || x != floor(x)) {
        fprintf(stderr, "hugbench monitor: --dds-domain: 0..230\n");
        return BENCH_EXIT_USAGE;
      }
      a->o.domain = (int)x;
      break;
    case 'c':
      a->o.config = optarg;
      break;
    case 'r':
      a->o.naming = DDSPUB_NAMES_ROS2;
      break;
    case 'R':
      if (!optarg[0] || strlen(optarg) >= sizeof m->run) {
        fprintf(stderr, "hugbench monitor: --run: a run id (1 to %zu characters)\n",
                sizeof m->run - 1);
        return BENCH_EXIT_USAGE;
      }
      a->follow = optarg;
      break;
    case 'C':
      m->csv = 1;
      break;
    case 'l':
      m->list = 1;
      break;
    case 'p':
      a->plain = 1;
      break;
    case 't':
      if (cli_parse_double("--timeout", optarg, &a->timeout) || !(a->timeout > 0)) {
        fprintf(stderr, "hugbench monitor: --timeout: a positive number of seconds\n");
        return BENCH_EXIT_USAGE;
      }
      break;
    case 'h':
      monitor_help();
      return BENCH_EXIT_OK;
    default:
      return BENCH_EXIT_USAGE;
    }
  }
  if (optind < argc) {
    fprintf(stderr, "hugbench monitor: unexpected argument '%s'\n", argv[optind]);
    return BENCH_EXIT_USAGE;
  }
  if (m->list && (a->follow || m->csv || a->plain)) {
    fprintf(stderr, "hugbench monitor: --list goes with no --run, --csv or --plain\n");
    return BENCH_EXIT_USAGE;
  }
  if (m->csv && a->plain) {
    fprintf(stderr, "hugbench monitor: --csv or --plain, not both\n");
    return BENCH_EXIT_USAGE;
  }
  return -1;
}

/* Takes samples and shows them until the run ends, Ctrl-C, the timeout or
 * (--list) the listening time; returns the exit status, *ended set. */
static int monitor_loop(mon_t *m, ddspub_sub_t *sub, const mon_args_t *a, double t0, int *ended) {
  static ddspub_take_t tk;
  double since_draw = 0.0;
  const double list_wait = a->timeout > 0 ? a->timeout : LIST_WAIT;
  while (!g_quit && !*ended) {
    double now = now_s(), wait = 0.25;
    if (m->list && t0 + list_wait - now < wait) wait = t0 + list_wait - now;
    if (m->list && wait <= 0) break;
    int n = ddspub_sub_poll(sub, wait, &tk);
    if (n < 0) {
      fprintf(stderr, "hugbench monitor: DDS read failed\n");
      return 5;
    }
    now = now_s();
    if (take_poll(m, &tk, now)) *ended = 1;
    if (m->list) continue;
    if (a->timeout > 0 && now - m->last_heard >= a->timeout) {
      if (m->picked)
        fprintf(stderr, "hugbench monitor: nothing heard of run %s for %g s\n", a->follow,
                a->timeout);
      else
        fprintf(stderr, "hugbench monitor: nothing heard for %g s\n", a->timeout);
      return m->w.have_status ? BENCH_EXIT_OK : BENCH_EXIT_FAIL;
    }
    if (m->csv)
      fflush(stdout);
    else if (m->plain) {
      plain_update(m, now, *ended);
      fflush(stdout);
    } else if (*ended || now - since_draw >= 0.25) { /* the screen, 4 times a second */
      if (m->w.have_state || m->w.have_status) draw_screen(&m->w);
      since_draw = now;
    }
  }
  return BENCH_EXIT_OK;
}

/* What the monitor prints once it stops: the last plain line, the --list
 * table, the end of the run, the deferred warnings. */
static int monitor_finish(mon_t *m, const mon_args_t *a, int ended, int rc) {
  if (m->plain && m->dirty && m->header_done) { /* Ctrl-C, a timeout: what came last */
    char line[768];
    mv_plain_status(&m->w, line, sizeof line);
    puts(line);
  }
  if (m->list) {
    if (m->runs.n)
      mv_runs_print(stdout, &m->runs);
    else {
      fprintf(stderr, "hugbench monitor: no run heard on %s within %g s\n", m->domain_text,
              a->timeout > 0 ? a->timeout : LIST_WAIT);
      rc = BENCH_EXIT_FAIL;
    }
  } else if (!m->csv && ended) {
    const hugbench_BenchStatus *b = &m->w.bs;
    printf("hugbench monitor: the run ended (%s): checks %u: %u pass, %u fail, %u pending\n",
           b->run_state == 3 ? "completed" : "aborted", b->checks, b->checks_passed,
           b->checks_failed, b->checks_pending);
  }
  fflush(stdout);
  for (int i = 0; i < m->n_warnings; i++)
    fprintf(stderr, "hugbench monitor: warning: %s\n", m->warnings[i]);
  return rc;
}

int cmd_monitor(int argc, char **argv) {
  static mon_t m;
  memset(&m, 0, sizeof m);
  static mon_args_t a;
  int rc = monitor_args(argc, argv, &a, &m);
  if (rc >= 0) return rc;
  char err[512];
  ddspub_sub_t *sub;
  if (ddspub_sub_open(&sub, &a.o, err, sizeof err) != DDSPUB_OK) {
    fprintf(stderr, "hugbench monitor: %s\n", err);
    return 5;
  }
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  static char domain_text[48];
  if (a.o.domain >= 0)
    snprintf(domain_text, sizeof domain_text, "DDS domain %d", a.o.domain);
  else
    snprintf(domain_text, sizeof domain_text, "the default DDS domain");
  m.domain_text = domain_text;
  const char *names = a.o.naming == DDSPUB_NAMES_ROS2 ? "ROS 2" : "native";
  /* ready: whoever started the monitor may start the run (or press Ctrl-C) */
  fprintf(stderr, "hugbench monitor: listening (%s, %s names)\n", domain_text, names);
  if (a.follow) {
    snprintf(m.run, sizeof m.run, "%s", a.follow);
    m.picked = m.w.picked = 1;
  }
  m.tty = !m.csv && !m.list && !a.plain && isatty(STDOUT_FILENO);
  m.plain = !m.csv && !m.list && !m.tty;
  m.defer_warnings = m.tty && isatty(STDERR_FILENO);
  m.line_state = m.line_ctl_state = m.line_ctl_faults = -2;
  const double t0 = now_s();
  m.last_heard = t0;
  if (m.csv) {
    csv_header();
    putchar('\n');
    fflush(stdout);
  }
  if (m.tty) { /* until the first sample: the screen is the next draw's */
    printf("\033[H\033[2Jhugbench monitor: waiting for a run on %s (%s names)\n", domain_text,
           names);
    fflush(stdout);
  }
  int ended = 0;
  rc = monitor_loop(&m, sub, &a, t0, &ended);
  rc = monitor_finish(&m, &a, ended, rc);
  ddspub_sub_close(sub);
  return rc;
}
