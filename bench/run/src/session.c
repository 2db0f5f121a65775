/* One bench run: bus, controller, clock, timeline, checks, record
 * (session.h). */
#define _GNU_SOURCE /* sched_setaffinity, CPU_SET */
#include <errno.h>
#include <math.h>
#include <net/if.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "hug/bench_writer.h"
#include "hug/canio_socket.h"
#include "hug/bench_record.h"
#include "refctl_args.h"
#include "hug/bench_live.h"
#include "hug/bench_mbio.h"
#include "hug/bench_psu_link.h"
#include "hug/bench_session.h"

/* set by a signal handler (main thread), read by the real-time thread: a
 * lock-free atomic (async-signal-safe, and no data race between threads) */
/* The vehicle of a run: its parameters, the water and the model. */
typedef struct {
  plant_params_t params;
  plant_env_t env;
  plant_model_t model;
  bench_vehicle_info_t info;
} ses_vehicle_t;

static _Atomic int g_stop;

void ses_request_stop(void) {
  g_stop = 1;
}

static uint64_t mono_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

void ses_opts_default(ses_opts_t *o) {
  memset(o, 0, sizeof *o);
  o->out = "run";
  o->ifname = "vcan0";
  o->vehicle = SES_DEFAULT_VEHICLE;
  o->bus = SES_BUS_SOCKETCAN;
  o->step = 0.001;
  o->duration = 600.0;
  o->depth = 0.3;
  o->ballast = 450e-6;
  o->hb_timeout = 1.0;
  o->grace = 2.0;
  o->tel_rate = 10.0;
  o->seed = 1;
  o->safe = BENCH_SAFE_NEUTRAL;
  o->priority = 80;
  o->cpu = -1;
  o->leak_at = -1.0;
  o->ctl_stop_at = -1.0;
  o->scenario_id = "run";
  o->scenario_title = "hugbench run";
  o->dds = 1;
  ddspub_opts_default(&o->dds_opts);
  o->dds_rate = 50.0;
  o->mb_host = "127.0.0.1";
  o->mb_port = 1502;
  o->mb_rtu_baud = 19200;
  o->mb_rtu_parity = 'E';
  o->mb_rtu_slave = 1;
}

int ses_dds_option(ses_opts_t *o, int code, const char *arg) {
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
  case 0x1002: o->dds_opts.config = arg; return 1;
  case 0x1003:
    x = strtod(arg, &end);
    if (*end || !(x > 0 && x <= 1000)) {
      fprintf(stderr, "hugbench: --dds-rate: '%s' is not in (0, 1000] Hz\n", arg);
      return -1;
    }
    o->dds_rate = x;
    return 1;
  case 0x1004: o->dds_opts.naming = DDSPUB_NAMES_ROS2; return 1;
  case 0x1005: o->dds = 0; return 1;
  case 0x1006: o->modbus = 1; return 1;
  case 0x1007: {
    const char *colon = strrchr(arg, ':');
    long port = colon ? strtol(colon + 1, &end, 10) : -1;
    static char host[64];
    if (!colon || *end || port < 0 || port > 65535 || colon == arg ||
        (size_t)(colon - arg) >= sizeof host) {
      fprintf(stderr, "hugbench: --modbus-listen: '%s' is not ADDRESS:PORT\n", arg);
      return -1;
    }
    memcpy(host, arg, (size_t)(colon - arg));
    host[colon - arg] = '\0';
    o->modbus = 1;
    o->mb_host = host;
    o->mb_port = (int)port;
    return 1;
  }
  case 0x1008: { /* DEVICE[:BAUD[:PARITY[:SLAVE]]] */
    static char dev[256];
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
    o->mb_rtu = dev;
    o->mb_rtu_baud = (int)baud;
    o->mb_rtu_parity = parity;
    o->mb_rtu_slave = (int)slave;
    return 1;
  }
  default: return 0;
  }
}

/* ======================================================================
 * The in-process bus (lockstep): two frame queues, bench <-> controller,
 * and the link state.  Frames pass through the same encoders, checks and
 * faults as on a CAN interface; only the kernel is left out.
 * ====================================================================== */
#define MEMQ 4096
typedef struct {
  canio_frame_t f[MEMQ];
  unsigned head, tail; /* head: next to pop; tail: next free */
} memq_t;

typedef struct {
  memq_t to_ctl, to_bench;
  int link_up;
  uint64_t overflow, dropped_down;
} membus_t;

static int memq_push(memq_t *q, const canio_frame_t *f) {
  if (q->tail - q->head == MEMQ) return -1;
  q->f[q->tail++ % MEMQ] = *f;
  return 0;
}

static int memq_pop(memq_t *q, canio_frame_t *f) {
  if (q->head == q->tail) return 0;
  *f = q->f[q->head++ % MEMQ];
  return 1;
}

static int mem_send(void *ctx, const canio_frame_t *f) {
  membus_t *b = ctx;
  if (!b->link_up) {
    b->dropped_down++;
    return -1;
  }
  if (memq_push(&b->to_ctl, f) != 0) {
    b->overflow++;
    return -1;
  }
  return 0;
}

static int mem_recv(void *ctx, canio_frame_t *f) {
  return memq_pop(&((membus_t *)ctx)->to_bench, f);
}

/* ---- the SocketCAN bus ---------------------------------------------------- */
static int sock_send(void *ctx, const canio_frame_t *f) {
  return canio_sock_send(ctx, f);
}

static int sock_send_many(void *ctx, const canio_frame_t *f, int n) {
  return canio_sock_send_many(ctx, f, n);
}

static int sock_recv(void *ctx, canio_frame_t *f) {
  return canio_sock_recv(ctx, f, 0);
}

/* Takes a network interface up or down (needs CAP_NET_ADMIN).  Returns 0
 * or -errno. */
static int link_set(int fd, const char *ifname, int up) {
  struct ifreq ifr;
  memset(&ifr, 0, sizeof ifr);
  snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", ifname);
  if (ioctl(fd, SIOCGIFFLAGS, &ifr) != 0) return -errno;
  if (up) ifr.ifr_flags = (short)(ifr.ifr_flags | IFF_UP);
  else ifr.ifr_flags = (short)(ifr.ifr_flags & ~IFF_UP);
  if (ioctl(fd, SIOCSIFFLAGS, &ifr) != 0) return -errno;
  return 0;
}

/* ======================================================================
 * The session's state
 * ====================================================================== */
#define TL_MAX_FAULTS 4 /* bench faults per timeline fault */

typedef struct {
  int n;
  int idx[TL_MAX_FAULTS]; /* rt fault indices (fault_on) */
  int on_event;           /* fault_off: the timeline event whose faults it ends, -1 */
  double duration;        /* fault_on: > 0 ends it after this long */
  double mission[CANIO_MAX_SIGNALS]; /* mission: MISSION_CMD values */
  int done;
  /* power supply: what a power cycle or a brown-out puts back, and when */
  double restore_at; /* s; 0: nothing to put back */
  int restore_op;    /* psu_op_t */
  double restore_value; /* NAN: the voltage setpoint in force then */
} tl_item_t;

typedef struct {
  const ses_opts_t *o;
  bench_rt_t rt;
  scn_eval_t eval;
  tl_item_t tl[SCN_MAX_EVENTS];
  canio_sock_t sock;
  membus_t mem;
  /* in-process controller */
  refctl_t ctl;
  canio_frame_t ctl_buf[512];
  int ctl_nbuf;
  uint64_t ctl_dropped, ctl_hb_rejected;
  int ctl_ended;
  /* controller process */
  pid_t pid;
  int pid_stopped, ctl_silenced;
  int link_is_up, link_errors;
  bench_latency_t lat;
  int rc;
  char warn[512];
  uint64_t next_progress;
  /* the live feed */
  live_t live;
  bench_ring_t feed, feed_verdicts, feed_status;
  double next_status;
  /* the Modbus server */
  mbio_t *mb;
  bench_ring_t mb_cmds;
  int mb_fault[MBIO_N_COILS][TL_MAX_FAULTS]; /* rt fault indices of each fault coil */
  int mb_nfault[MBIO_N_COILS];
  mbio_stats_t mb_stats;
  int op_stop; /* the operator stopped the run (STOP coil) */
  int paused;  /* the operator paused the run (PAUSE coil) */
  uint64_t paused_ns; /* wall time spent paused */
  unsigned pauses;
  double mb_current[2]; /* current speed (m/s) and direction (deg) as written */
  /* the bench power supply (instruments.power_supply) */
  psu_link_t psu;
  int psu_on;           /* the link is up */
  double psu_next_read; /* s */
  double psu_vset;      /* V: the setpoint the scenario set last (not a brown-out's) */
  int psu_pending;      /* readings queued and not answered yet */
  uint64_t psu_skipped, psu_dropped, psu_errors; /* readings skipped (one pending), requests
                                                    the ring had no room for, failures */
  int board_off;        /* the board under test is unpowered */
  int ctl_down;         /* the simulated controller is down (unpowered or crashed) */
  unsigned board_offs, ctl_boots; /* power losses; controller (re)starts after one */
  int ctl_started;      /* the controller process was started once */
} ses_t;

/* ======================================================================
 * The timeline
 * ====================================================================== */
typedef struct {
  const char *name;
  int n;
  struct {
    int kind;
    const char *msg, *sig;
  } f[TL_MAX_FAULTS];
} fault_map_t;

/* What each scenario fault is on the bench (fixtures/scenarios/README.md). */
static const fault_map_t k_map[] = {
    {"leak", 1, {{BENCH_FAULT_LEAK, NULL, NULL}}},
    {"depth_sensor_loss", 1, {{BENCH_FAULT_DROPOUT, "DEPTH", NULL}}},
    {"dvl_dropout", 2, {{BENCH_FAULT_DROPOUT, "DVL_VELOCITY", NULL}, {BENCH_FAULT_DROPOUT, "DVL_ALTITUDE", NULL}}},
    {"imu_gyro_bias", 1, {{BENCH_FAULT_OFFSET, "IMU_RATES", "R"}}},
    {"be_jammed", 1, {{BENCH_FAULT_BE_JAMMED, NULL, NULL}}},
    {"shifter_stuck", 1, {{BENCH_FAULT_SHIFTER_STUCK, NULL, NULL}}},
    {"thruster_failed", 1, {{BENCH_FAULT_THRUSTER_FAILED, NULL, NULL}}},
    {"rudder_stuck", 1, {{BENCH_FAULT_RUDDER_STUCK, NULL, NULL}}},
    {"controller_crash", 1, {{BENCH_FAULT_CTRL_CRASH, NULL, NULL}}},
    {"imu_frame_loss", 3, {{BENCH_FAULT_DROP, "IMU_ATTITUDE", NULL}, {BENCH_FAULT_DROP, "IMU_RATES", NULL}, {BENCH_FAULT_DROP, "IMU_ACCEL", NULL}}},
    {"crc_corruption", 2, {{BENCH_FAULT_FLOOD, "DEPTH", NULL}, {BENCH_FAULT_FLOOD, "IMU_ATTITUDE", NULL}}},
    {"bus_off", 1, {{BENCH_FAULT_BUS_OFF, NULL, NULL}}},
    {"controller_silent", 1, {{BENCH_FAULT_CTRL_SILENT, NULL, NULL}}},
    {"link_down", 1, {{BENCH_FAULT_LINK_DOWN, NULL, NULL}}},
    {"current_step", 1, {{BENCH_FAULT_CURRENT, NULL, NULL}}},
    {"density_change", 1, {{BENCH_FAULT_DENSITY, NULL, NULL}}},
    {"seabed_rise", 1, {{BENCH_FAULT_SEABED, NULL, NULL}}},
};

static int msg_find(const char *name) {
  for (int i = 0; i < CANIO_MSG_COUNT; i++)
    if (!strcmp(canio_messages[i].name, name)) return i;
  return -1;
}

static int sig_find(int msg, const char *name) {
  const canio_message_t *m = &canio_messages[msg];
  for (int i = 0; i < m->n_signals; i++)
    if (!strcmp(m->signals[i].name, name)) return i;
  return -1;
}

/* params[key], or def (the loader has checked the keys against the fault's,
 * k_fault_params in scenario.c; the ranges are checked here). */
static double param(const scn_event_t *ev, const char *key, double def) {
  for (unsigned i = 0; i < ev->n_params; i++)
    if (!strcmp(ev->params[i].key, key)) return ev->params[i].value;
  return def;
}

#define TL_ERR(...) (snprintf(err, errlen, __VA_ARGS__), -1)

/* Mission command text -> MISSION_CMD values. */
static int parse_mission(const char *path, unsigned i, const char *text, double *v, char *err,
                         size_t errlen) {
  char buf[SCN_TEXT_MAX];
  snprintf(buf, sizeof buf, "%s", text);
  memset(v, 0, sizeof(double) * CANIO_MAX_SIGNALS);
  unsigned fields = 0;
  int command = 1;
  for (char *t = strtok(buf, " \t"); t; t = strtok(NULL, " \t")) {
    if (!strcmp(t, "--surface")) {
      command = 2;
      continue;
    }
    if (!strcmp(t, "--resume")) {
      command = 3;
      continue;
    }
    char *val = strtok(NULL, " \t"), *end = NULL;
    double x = 0.0;
    if (val) x = strtod(val, &end);
    if (!val || *end || !isfinite(x))
      return TL_ERR("%s: timeline[%u].command: '%s' needs a number", path, i, t);
    if (!strcmp(t, "--heading") && x >= 0 && x < 360) {
      v[CANIO_SIG_MISSION_CMD_HEADING] = x;
      fields |= 1u;
    } else if (!strcmp(t, "--depth") && x > 0 && x <= 655) {
      v[CANIO_SIG_MISSION_CMD_TARGET_DEPTH] = x;
      fields |= 2u;
    } else if (!strcmp(t, "--angle") && x > 0 && x < 90) {
      v[CANIO_SIG_MISSION_CMD_PATH_ANGLE] = x;
      fields |= 4u;
    } else {
      return TL_ERR("%s: timeline[%u].command: '%s %s' is not one of --heading DEG [0, 360), "
                    "--depth M (0, 655], --angle DEG (0, 90), --surface, --resume",
                    path, i, t, val);
    }
  }
  if (command == 1 && fields == 0)
    return TL_ERR("%s: timeline[%u].command: '%s' commands nothing", path, i, text);
  v[CANIO_SIG_MISSION_CMD_COMMAND] = command;
  v[CANIO_SIG_MISSION_CMD_FIELDS] = fields;
  return 0;
}

/* Prepares the timeline: the bench faults of every fault_on (inactive until
 * it fires), mission frames, parameter ranges.  Nothing real-time here. */
static int tl_setup(ses_t *S, const char *path, char *err, size_t errlen) {
  const scn_scenario_t *s = S->o->scn;
  size_t nf;
  const char *const *fnames = scn_faults(&nf);
  for (unsigned i = 0; i < s->n_events; i++) {
    const scn_event_t *ev = &s->events[i];
    tl_item_t *it = &S->tl[i];
    it->on_event = -1;
    if (ev->action == SCN_ACT_FAULT_ON) {
      const char *fname = fnames[ev->fault];
      const fault_map_t *m = NULL;
      for (size_t k = 0; k < sizeof k_map / sizeof k_map[0]; k++)
        if (!strcmp(k_map[k].name, fname)) m = &k_map[k];
      if (!m) return TL_ERR("%s: timeline[%u].fault: '%s' has no bench mapping", path, i, fname);
      it->duration = param(ev, "duration", 0.0);
      if (it->duration < 0) return TL_ERR("%s: timeline[%u].params.duration: must be >= 0 s", path, i);
      for (int k = 0; k < m->n; k++) {
        bench_fault_t f;
        memset(&f, 0, sizeof f);
        f.kind = m->f[k].kind;
        f.msg = m->f[k].msg ? msg_find(m->f[k].msg) : -1;
        f.sig = m->f[k].sig ? sig_find(f.msg, m->f[k].sig) : -1;
        f.start = 1e30; /* set when the event fires */
        f.end = 2e30;
        snprintf(f.label, sizeof f.label, "%s", fname);
        switch (f.kind) {
        case BENCH_FAULT_OFFSET: { /* imu_gyro_bias */
          double axis = param(ev, "axis", 2.0);
          if (axis != 0 && axis != 1 && axis != 2)
            return TL_ERR("%s: timeline[%u].params.axis: 0 (p), 1 (q) or 2 (r)", path, i);
          f.sig = sig_find(f.msg, axis == 0 ? "P" : axis == 1 ? "Q" : "R");
          f.value = param(ev, "bias_deg_s", 0.5);
          if (!(fabs(f.value) <= 100))
            return TL_ERR("%s: timeline[%u].params.bias_deg_s: within +/-100 deg/s", path, i);
          break;
        }
        case BENCH_FAULT_DROP:
          f.value = param(ev, "percent", 20.0);
          if (!(f.value >= 0 && f.value <= 100))
            return TL_ERR("%s: timeline[%u].params.percent: 0..100", path, i);
          break;
        case BENCH_FAULT_FLOOD:
          f.value = param(ev, "rate", 1000.0) / m->n;
          if (!(f.value > 0 && f.value * m->n <= 10000))
            return TL_ERR("%s: timeline[%u].params.rate: (0, 10000] frames/s", path, i);
          break;
        case BENCH_FAULT_CURRENT:
          f.value = param(ev, "north", 0.0);
          f.value2 = param(ev, "east", 0.0);
          if (!(fabs(f.value) <= 5 && fabs(f.value2) <= 5))
            return TL_ERR("%s: timeline[%u].params: north/east within +/-5 m/s", path, i);
          break;
        case BENCH_FAULT_DENSITY:
          f.value = param(ev, "density", NAN);
          if (!(f.value >= 900 && f.value <= 1100))
            return TL_ERR("%s: timeline[%u].params.density: required, 900..1100 kg/m^3", path, i);
          break;
        case BENCH_FAULT_SEABED:
          f.value = param(ev, "depth", NAN);
          if (!(f.value > 0 && f.value <= 11000))
            return TL_ERR("%s: timeline[%u].params.depth: required, (0, 11000] m", path, i);
          break;
        default: break;
        }
        if (f.msg < -1 || (m->f[k].sig && f.sig < 0))
          return TL_ERR("%s: timeline[%u]: internal fault mapping error", path, i);
        int idx = bench_rt_add_fault(&S->rt, &f);
        if (idx < 0)
          return TL_ERR("%s: timeline[%u]: more than %d bench faults in one run", path, i,
                        BENCH_MAX_FAULTS);
        it->idx[it->n++] = idx;
      }
    } else if (ev->action == SCN_ACT_FAULT_OFF) {
      /* the latest fault_on of the same fault before it in the file */
      for (int k = (int)i - 1; k >= 0; k--)
        if (s->events[k].action == SCN_ACT_FAULT_ON && s->events[k].fault == ev->fault) {
          it->on_event = k;
          break;
        }
      if (it->on_event < 0)
        return TL_ERR("%s: timeline[%u]: fault_off '%s' with no fault_on of it before", path, i,
                      fnames[ev->fault]);
    } else if (ev->action == SCN_ACT_MISSION) {
      if (S->o->ctrl == SES_CTRL_NONE)
        return TL_ERR("%s: timeline[%u]: a mission command needs a controller", path, i);
      if (parse_mission(path, i, ev->command, it->mission, err, errlen) != 0) return -1;
    }
  }
  return 0;
}

/* Applies a `set` (real-time safe). */
static void tl_set(ses_t *S, const scn_event_t *ev) {
  bench_rt_t *rt = &S->rt;
  plant_env_t env = rt->base_env;
  for (unsigned p = 0; p < ev->n_params; p++) {
    const char *k = ev->params[p].key;
    double x = ev->params[p].value;
    if (!strcmp(k, "current_scale")) {
      for (size_t i = 0; i < env.n_current; i++) {
        env.current[i].north *= x;
        env.current[i].east *= x;
      }
    } else if (!strcmp(k, "current_north") || !strcmp(k, "current_east")) {
      if (env.n_current == 0) {
        env.n_current = 1;
        env.current[0].depth = 0.0;
        env.current[0].north = env.current[0].east = 0.0;
      }
      for (size_t i = 0; i < env.n_current; i++) {
        if (k[8] == 'n') env.current[i].north = x;
        else env.current[i].east = x;
      }
    } else if (!strcmp(k, "density")) {
      env.density = x;
    } else if (!strcmp(k, "seabed")) {
      env.seabed = x;
    } else if (!strcmp(k, "hb_timeout") && x > 0) {
      rt->cfg.hb_timeout = x;
    }
  }
  bench_rt_set_env(rt, &env);
}

/* A simulated controller is down while its board is unpowered or it has
 * crashed (controller_crash): in process it is not stepped, and boots
 * afresh (refctl_init: no allocation) when it is up again; hugctl on an
 * interface is killed, and started again (clock_devices).  Real-time safe
 * for the in-process controller. */
static void ctl_power(ses_t *S) {
  const ses_opts_t *o = S->o;
  int down = S->board_off || bench_rt_fault_active(&S->rt, BENCH_FAULT_CTRL_CRASH);
  if (down == S->ctl_down) return;
  S->ctl_down = down;
  if (!down && o->ctrl == SES_CTRL_INPROC) {
    refctl_init(&S->ctl, &o->ctl_cfg);
    refctl_bench_boot_time(&S->ctl, S->rt.state.t);
    S->ctl_ended = 0;
    S->ctl_nbuf = 0;
    S->ctl_boots++;
  }
}

/* ---- the bench power supply (real-time side: rings only) ---- */
static void psu_push(ses_t *S, int op, double value) {
  psu_req_t q = {op, value};
  if (bench_ring_push(&S->psu.req, &q) != 0) {
    S->psu_dropped++;
    return;
  }
  if (op == PSU_OP_READ) S->psu_pending++;
}

/* An action, then a reading at once so that its effect shows at the next
 * sample rather than a read period later. */
static void psu_act(ses_t *S, int op, double value) {
  psu_push(S, op, value);
  psu_push(S, PSU_OP_READ, 0.0);
}

/* The board under test is powered while the output is on and (with a
 * board_min_voltage) the voltage measured is not below it.  A simulated
 * board (the reference controller) loses its state when unpowered and
 * boots afresh when the power returns; a real board does so by itself. */
static void psu_board(ses_t *S) {
  bench_rt_t *rt = &S->rt;
  const ses_opts_t *o = S->o;
  double vmin = o->scn->psu.board_min;
  int powered = rt->psu_output && (vmin > 0.0 ? rt->psu_v >= vmin : 1);
  if (powered != S->board_off) return; /* no change */
  S->board_off = !powered;
  rt->board_power = powered;
  int32_t mv = isfinite(rt->psu_v) ? (int32_t)lround(rt->psu_v * 1000.0) : 0;
  bench_rt_event(rt, powered ? BENCH_EV_BOARD_ON : BENCH_EV_BOARD_OFF, mv, 0);
  if (!powered) S->board_offs++;
  ctl_power(S); /* the simulated board goes down (or boots) at once */
}

/* Results of the supply, and the readings and put-backs that fall due. */
static void psu_after_step(ses_t *S) {
  bench_rt_t *rt = &S->rt;
  const scn_scenario_t *s = S->o->scn;
  psu_res_t r;
  while (bench_ring_pop(&S->psu.res, &r)) {
    if (r.op == PSU_OP_READ && S->psu_pending > 0) S->psu_pending--;
    if (r.rc != MBIO_PSU_OK) {
      S->psu_errors++;
      bench_rt_event(rt, BENCH_EV_PSU_ERROR, r.op, r.rc);
    } else if (r.op == PSU_OP_READ) {
      rt->psu_v = r.v;
      rt->psu_a = r.a;
      rt->psu_output = r.out;
    } else {
      bench_rt_event(rt, BENCH_EV_PSU, r.op,
                     (int32_t)lround(r.op == PSU_OP_OUTPUT ? r.value : r.value * 1000.0));
    }
  }
  psu_board(S);
  double now = rt->state.t;
  for (unsigned i = 0; i < s->n_events; i++) {
    tl_item_t *it = &S->tl[i];
    if (it->restore_at > 0.0 && now >= it->restore_at - 1e-9) {
      it->restore_at = 0.0;
      psu_act(S, it->restore_op, isnan(it->restore_value) ? S->psu_vset : it->restore_value);
    }
  }
  if (now >= S->psu_next_read - 1e-9) {
    S->psu_next_read += s->psu.read_period;
    if (S->psu_pending == 0) psu_push(S, PSU_OP_READ, 0.0);
    else S->psu_skipped++;
  }
}

static void tl_fire_psu(ses_t *S, unsigned i) {
  const scn_event_t *ev = &S->o->scn->events[i];
  tl_item_t *it = &S->tl[i];
  double now = S->rt.state.t, d = param(ev, "duration", 0.0);
  switch (ev->action) {
  case SCN_ACT_POWER_ON: psu_act(S, PSU_OP_OUTPUT, 1.0); break;
  case SCN_ACT_POWER_OFF:
    psu_act(S, PSU_OP_OUTPUT, 0.0);
    if (d > 0.0) { /* a power cycle */
      it->restore_at = now + d;
      it->restore_op = PSU_OP_OUTPUT;
      it->restore_value = 1.0;
    }
    break;
  case SCN_ACT_SET_VOLTAGE:
    S->psu_vset = param(ev, "volts", S->psu_vset);
    psu_act(S, PSU_OP_VOLTAGE, S->psu_vset);
    break;
  case SCN_ACT_SET_CURRENT_LIMIT: psu_act(S, PSU_OP_CURRENT_LIMIT, param(ev, "amps", 0.0)); break;
  case SCN_ACT_BROWNOUT:
    psu_act(S, PSU_OP_VOLTAGE, param(ev, "volts", 0.0));
    it->restore_at = now + d;
    it->restore_op = PSU_OP_VOLTAGE;
    it->restore_value = NAN;
    break;
  default: break;
  }
}

static void tl_fire(ses_t *S, unsigned i) {
  const scn_event_t *ev = &S->o->scn->events[i];
  tl_item_t *it = &S->tl[i];
  bench_rt_t *rt = &S->rt;
  double now = rt->state.t;
  if (it->done) return;
  it->done = 1;
  bench_rt_event(rt, BENCH_EV_TIMELINE, (int32_t)i, (int32_t)ev->action);
  switch (ev->action) {
  case SCN_ACT_FAULT_ON:
    for (int k = 0; k < it->n; k++) {
      rt->faults[it->idx[k]].start = now;
      rt->faults[it->idx[k]].end = it->duration > 0 ? now + it->duration : 2e30;
    }
    break;
  case SCN_ACT_FAULT_OFF: {
    const tl_item_t *on = &S->tl[it->on_event];
    for (int k = 0; k < on->n; k++)
      if (rt->faults[on->idx[k]].end > now) rt->faults[on->idx[k]].end = now;
    break;
  }
  case SCN_ACT_MISSION:
    /* three times, 100 ms apart: one lost frame does not lose the command */
    for (int r = 0; r < 3; r++) bench_rt_send_msg(rt, CANIO_MSG_MISSION_CMD, it->mission, 0.1 * r);
    bench_rt_event(rt, BENCH_EV_MISSION, (int32_t)it->mission[CANIO_SIG_MISSION_CMD_COMMAND], 0);
    break;
  case SCN_ACT_SET: tl_set(S, ev); break;
  default:
    if (S->psu_on) tl_fire_psu(S, i);
    break;
  }
}

/* The faults the operator's coils switch: made before the run, inactive. */
static int mb_add(ses_t *S, int coil, int kind, const char *msg, const char *sig, double value,
                  const char *label) {
  bench_fault_t f;
  memset(&f, 0, sizeof f);
  f.kind = kind;
  f.msg = msg ? msg_find(msg) : -1;
  f.sig = sig ? sig_find(f.msg, sig) : -1;
  f.value = value;
  f.start = 1e30;
  f.end = 2e30;
  snprintf(f.label, sizeof f.label, "%s", label);
  int idx = bench_rt_add_fault(&S->rt, &f);
  if (idx < 0) return -1;
  S->mb_fault[coil][S->mb_nfault[coil]++] = idx;
  return 0;
}

static int mb_setup_faults(ses_t *S) {
  int rc = 0;
  rc |= mb_add(S, MBIO_COIL_FAULT_LEAK, BENCH_FAULT_LEAK, NULL, NULL, 0, "operator:leak");
  rc |= mb_add(S, MBIO_COIL_FAULT_DEPTH_SENSOR_LOSS, BENCH_FAULT_DROPOUT, "DEPTH", NULL, 0,
               "operator:depth_sensor_loss");
  rc |= mb_add(S, MBIO_COIL_FAULT_DVL_DROPOUT, BENCH_FAULT_DROPOUT, "DVL_VELOCITY", NULL, 0,
               "operator:dvl_dropout");
  rc |= mb_add(S, MBIO_COIL_FAULT_DVL_DROPOUT, BENCH_FAULT_DROPOUT, "DVL_ALTITUDE", NULL, 0,
               "operator:dvl_dropout");
  rc |= mb_add(S, MBIO_COIL_FAULT_THRUSTER_FAILED, BENCH_FAULT_THRUSTER_FAILED, NULL, NULL, 0,
               "operator:thruster_failed");
  rc |= mb_add(S, MBIO_COIL_FAULT_BE_JAMMED, BENCH_FAULT_BE_JAMMED, NULL, NULL, 0,
               "operator:be_jammed");
  const char *imu[] = {"IMU_ATTITUDE", "IMU_RATES", "IMU_ACCEL"};
  for (int k = 0; k < 3; k++)
    rc |= mb_add(S, MBIO_COIL_FAULT_IMU_FRAME_LOSS, BENCH_FAULT_DROP, imu[k], NULL, 20,
                 "operator:imu_frame_loss");
  rc |= mb_add(S, MBIO_COIL_FAULT_DEPTH_OFFSET, BENCH_FAULT_OFFSET, "DEPTH", "DEPTH", 1.0,
               "operator:depth_offset");
  return rc;
}

/* An operator's write, at the step after it arrived (real-time safe). */
static void mb_apply(ses_t *S, const mbio_cmd_t *c) {
  bench_rt_t *rt = &S->rt;
  double now = rt->state.t;
  int addr = mbio_address(c->is_hreg, c->index);
  bench_rt_event(rt, BENCH_EV_OPERATOR, c->is_hreg ? 1000 + addr : addr, c->raw);
  if (!c->is_hreg) {
    if (c->index == MBIO_COIL_STOP) {
      if (c->value > 0.5) S->op_stop = 1;
      return;
    }
    if (c->index == MBIO_COIL_PAUSE) {
      S->paused = c->value > 0.5; /* the clock holds (ses_hold) */
      return;
    }
    for (int k = 0; k < S->mb_nfault[c->index]; k++) {
      bench_fault_t *f = &rt->faults[S->mb_fault[c->index][k]];
      if (c->value > 0.5 && !(f->start <= now && now < f->end)) {
        f->start = now;
        f->end = 2e30;
      } else if (c->value < 0.5 && f->start <= now && now < f->end) {
        f->end = now;
      }
    }
    return;
  }
  plant_env_t env = rt->base_env;
  switch (c->index) {
  case MBIO_HREG_CURRENT_SPEED:
  case MBIO_HREG_CURRENT_DIRECTION: {
    S->mb_current[c->index == MBIO_HREG_CURRENT_SPEED ? 0 : 1] = c->value;
    double dir = S->mb_current[1] * M_PI / 180.0;
    env.n_current = 1;
    env.current[0].depth = 0.0;
    env.current[0].north = S->mb_current[0] * cos(dir);
    env.current[0].east = S->mb_current[0] * sin(dir);
    bench_rt_set_env(rt, &env);
    break;
  }
  case MBIO_HREG_WATER_DENSITY:
    env.density = c->value;
    bench_rt_set_env(rt, &env);
    break;
  case MBIO_HREG_RPM_LIMIT: rt->rpm_limit = c->value; break;
  case MBIO_HREG_FAULT_DEPTH_OFFSET:
    for (int k = 0; k < S->mb_nfault[MBIO_COIL_FAULT_DEPTH_OFFSET]; k++)
      rt->faults[S->mb_fault[MBIO_COIL_FAULT_DEPTH_OFFSET][k]].value = c->value;
    break;
  case MBIO_HREG_FAULT_DROP_PERCENT:
    for (int k = 0; k < S->mb_nfault[MBIO_COIL_FAULT_IMU_FRAME_LOSS]; k++)
      rt->faults[S->mb_fault[MBIO_COIL_FAULT_IMU_FRAME_LOSS][k]].value = c->value;
    break;
  default: break;
  }
}

static void push_status(ses_t *S, int run_state) {
  if (!S->live.started) return;
  live_status_t st;
  live_status_fill(&st, &S->rt, S->o->lockstep ? NULL : &S->lat, run_state);
  if (bench_ring_push(&S->feed_status, &st) != 0) S->rt.feed_dropped++;
}

/* After every step (real-time safe): the live status every 0.5 s of
 * simulated time; the timeline's time and condition triggers. */
static void tl_after_step(ses_t *S) {
  const scn_scenario_t *s = S->o->scn;
  bench_rt_t *rt = &S->rt;
  if (S->mb) {
    mbio_cmd_t c;
    while (bench_ring_pop(&S->mb_cmds, &c)) mb_apply(S, &c);
  }
  if (S->live.started && rt->state.t >= S->next_status - 1e-9) {
    S->next_status += 0.5;
    push_status(S, 1);
  }
  if (!s) return;
  if (S->psu_on) psu_after_step(S);
  for (unsigned i = 0; i < s->n_events; i++)
    if (s->events[i].has_at && !S->tl[i].done && rt->state.t >= s->events[i].at - 1e-9)
      tl_fire(S, i);
  for (int k = 0; k < rt->n_fired; k++) tl_fire(S, (unsigned)rt->fired[k]);
  rt->n_fired = 0;
}

/* ======================================================================
 * Controllers
 * ====================================================================== */
static pid_t start_controller(const ses_opts_t *o) {
  char cmd[2048];
  snprintf(cmd, sizeof cmd, "exec %s --if %s --clock %s", o->controller_cmd, o->ifname,
           o->lockstep ? "lockstep" : "realtime");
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

static int is_bench_heartbeat(const canio_frame_t *f) {
  return f->id == CANIO_ID_BENCH_HEARTBEAT &&
         !(f->flags & (CANIO_FLAG_EXT | CANIO_FLAG_RTR | CANIO_FLAG_ERR | CANIO_FLAG_FD));
}

/* The in-process reference controller takes what the bench sent in this
 * cycle, exactly as hugctl does in lockstep (fixtures/controller/README.md):
 * frames before a BENCH_HEARTBEAT belong to its cycle; a heartbeat that
 * passes its checks runs one control step at its SIM_TIME. */
static void inproc_cycle(ses_t *S, int silenced) {
  canio_frame_t f;
  while (memq_pop(&S->mem.to_ctl, &f)) {
    if (silenced || S->ctl_ended) { /* a stopped board takes nothing */
      S->ctl_dropped++;
      continue;
    }
    double t_sim = refctl_bench_sim_time(&S->ctl);
    if (!is_bench_heartbeat(&f)) {
      if (S->ctl_nbuf < (int)(sizeof S->ctl_buf / sizeof S->ctl_buf[0])) S->ctl_buf[S->ctl_nbuf++] = f;
      else refctl_on_frame(&S->ctl, &f, t_sim);
      continue;
    }
    if (refctl_on_frame(&S->ctl, &f, t_sim) != CANIO_MSG_BENCH_HEARTBEAT) {
      S->ctl_hb_rejected++;
      continue;
    }
    t_sim = refctl_bench_sim_time(&S->ctl);
    for (int i = 0; i < S->ctl_nbuf; i++) refctl_on_frame(&S->ctl, &S->ctl_buf[i], t_sim);
    S->ctl_nbuf = 0;
    int run = refctl_bench_run_state(&S->ctl);
    if (run == 3 || run == 4) {
      S->ctl_ended = 1;
      continue;
    }
    canio_frame_t out[REFCTL_N_OUT];
    if (refctl_step(&S->ctl, t_sim, out) == REFCTL_N_OUT && S->mem.link_up)
      for (int i = 0; i < REFCTL_N_OUT; i++)
        if (memq_push(&S->mem.to_bench, &out[i]) != 0) S->mem.overflow++;
  }
}

/* ======================================================================
 * Clocks
 * ====================================================================== */
static void clock_devices(ses_t *S);

/* The operator's pause (PAUSE coil), in either clock: simulated time, the
 * plant, the timeline and the checks stand still; every control period of
 * wall time a BENCH_HEARTBEAT with RUN_STATE 2 and the same SIM_TIME goes
 * out, and the controller's answers are taken (commands as received, its
 * heartbeat), so the board knows the bench is holding and neither side
 * times out.  The operator's writes are taken meanwhile (resume, stop, a
 * fault switch for the moment the run goes on).  Returns when resumed or
 * stopped. */
static void ses_hold(ses_t *S) {
  bench_rt_t *rt = &S->rt;
  const ses_opts_t *o = S->o;
  uint64_t t0 = mono_ns(), next = t0, next_status = t0;
  uint64_t period = (uint64_t)llround(rt->cfg.control_period * 1e9);
  bench_rt_event(rt, BENCH_EV_PAUSE, 0, 0);
  S->pauses++;
  push_status(S, 2);
  while (S->paused && !S->op_stop && !g_stop) {
    uint64_t now = mono_ns();
    if (now >= next) {
      next += period;
      bench_rt_hold(rt);
      if (o->bus == SES_BUS_MEMORY && o->ctrl == SES_CTRL_INPROC) inproc_cycle(S, S->ctl_silenced || S->ctl_down);
      bench_rt_poll_bus(rt);
      clock_devices(S);
    }
    if (now >= next_status) {
      next_status += 500000000u;
      push_status(S, 2);
    }
    mbio_cmd_t c;
    while (S->mb && bench_ring_pop(&S->mb_cmds, &c)) mb_apply(S, &c);
    if (o->bus == SES_BUS_SOCKETCAN) {
      struct pollfd p = {.fd = canio_sock_fd(&S->sock), .events = POLLIN};
      if (poll(&p, 1, 5) > 0) bench_rt_poll_bus(rt);
    } else {
      struct timespec ts = {0, 2000000};
      nanosleep(&ts, NULL);
    }
  }
  uint64_t dt = mono_ns() - t0;
  S->paused_ns += dt;
  bench_rt_event(rt, BENCH_EV_RESUME, (int32_t)(dt / 1000000u > INT32_MAX ? INT32_MAX : dt / 1000000u), 0);
  push_status(S, 1);
}

static int mission_done(const bench_rt_t *rt) {
  return rt->cmd.have_hb && (rt->cmd.state & 0x7F) == 7;
}

/* Device faults the clock carries out (outside the real-time core's step):
 * the controller silenced, the link down. */
static void clock_devices(ses_t *S) {
  const ses_opts_t *o = S->o;
  bench_rt_t *rt = &S->rt;
  int silent = bench_rt_fault_active(rt, BENCH_FAULT_CTRL_SILENT) ||
               (o->ctl_stop_at >= 0.0 && rt->state.t >= o->ctl_stop_at);
  if (S->pid > 0 && silent != S->pid_stopped) {
    kill(S->pid, silent ? SIGSTOP : SIGCONT);
    S->pid_stopped = silent;
  }
  S->ctl_silenced = silent;
  ctl_power(S);
  /* a controller process that crashed, or on a board the supply no longer
   * powers: gone (SIGKILL), and started afresh when it is up again */
  if (o->ctrl == SES_CTRL_PROCESS && o->controller_cmd && S->ctl_started) {
    if (S->ctl_down && S->pid > 0) {
      kill(S->pid, SIGKILL);
      waitpid(S->pid, NULL, 0);
      S->pid = 0;
      S->pid_stopped = 0;
    } else if (!S->ctl_down && S->pid == 0) {
      S->pid = start_controller(o);
      S->ctl_boots++;
      if (o->lockstep) { /* let it open its socket before the next heartbeat */
        struct timespec ts = {0, 300000000};
        nanosleep(&ts, NULL);
      }
    }
  }
  if (rt->link_want != S->link_is_up) {
    if (o->bus == SES_BUS_MEMORY) {
      S->mem.link_up = rt->link_want;
    } else if (link_set(canio_sock_fd(&S->sock), o->ifname, rt->link_want) != 0) {
      S->link_errors++;
    }
    S->link_is_up = rt->link_want;
  }
  if (o->bus == SES_BUS_SOCKETCAN) canio_sock_poll_health(&S->sock);
}

static void clock_progress(ses_t *S) {
  const ses_opts_t *o = S->o;
  if (!o->progress) return;
  uint64_t now = mono_ns();
  if (now < S->next_progress) return;
  S->next_progress = now + 500000000u;
  o->progress(o->progress_ctx, S->rt.state.t, o->duration);
}

static void *realtime_loop(void *arg) {
  ses_t *S = arg;
  const ses_opts_t *o = S->o;
  bench_rt_t *rt = &S->rt;
  S->warn[0] = '\0';
  if (o->priority > 0) {
    struct sched_param sp = {.sched_priority = o->priority};
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0)
      snprintf(S->warn, sizeof S->warn,
               "SCHED_FIFO %d not permitted (run as root or with CAP_SYS_NICE); ", o->priority);
  }
  if (o->cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET((size_t)o->cpu, &set);
    if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) != 0)
      snprintf(S->warn + strlen(S->warn), sizeof S->warn - strlen(S->warn),
               "cannot pin to CPU %d; ", o->cpu);
  }
  uint64_t period = (uint64_t)llround(o->step * 1e9);
  long nsteps = lround(o->duration / o->step);
  struct timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  double done_at = -1.0;
  for (long i = 0; i < nsteps && !g_stop && !S->op_stop; i++) {
    next.tv_nsec += (long)period;
    while (next.tv_nsec >= 1000000000L) {
      next.tv_nsec -= 1000000000L;
      next.tv_sec++;
    }
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL) == EINTR && !g_stop) {
    }
    uint64_t target = (uint64_t)next.tv_sec * 1000000000u + (uint64_t)next.tv_nsec;
    uint64_t now = mono_ns();
    bench_latency_add(&S->lat, now > target ? now - target : 0);
    if (bench_rt_step(rt) != 0) {
      S->rc = BENCH_EXIT_FAIL;
      return NULL;
    }
    tl_after_step(S);
    if (S->paused) {
      ses_hold(S);
      clock_gettime(CLOCK_MONOTONIC, &next); /* the period schedule starts again */
    }
    /* the in-process controller answers at once, in this thread: a board
     * whose commands arrive within one step */
    if (o->bus == SES_BUS_MEMORY && o->ctrl == SES_CTRL_INPROC && bench_rt_cycle_boundary(rt))
      inproc_cycle(S, S->ctl_silenced || S->ctl_down);
    if (i % 100 == 0) {
      clock_devices(S);
      clock_progress(S);
    }
    if (mono_ns() > target + period) S->lat.overruns++;
    if (o->until_done && done_at < 0 && mission_done(rt)) done_at = rt->state.t;
    if (done_at >= 0 && rt->state.t > done_at + 5.0) break;
  }
  return NULL;
}

static void lockstep_loop(ses_t *S) {
  const ses_opts_t *o = S->o;
  bench_rt_t *rt = &S->rt;
  long nsteps = lround(o->duration / o->step);
  double done_at = -1.0;
  for (long i = 0; i < nsteps && !g_stop && !S->op_stop; i++) {
    if (bench_rt_step(rt) != 0) {
      S->rc = BENCH_EXIT_FAIL;
      return;
    }
    tl_after_step(S);
    if (S->psu_on) psu_link_service(&S->psu); /* the supply, before the next step */
    if (S->paused) ses_hold(S);
    if (!bench_rt_cycle_boundary(rt)) continue;
    clock_devices(S);
    clock_progress(S); /* every cycle: it looks at the wall clock and redraws twice a second */
    /* no command set to wait for: no controller, or one that is silenced or cut off */
    int excused = o->ctrl == SES_CTRL_NONE || S->ctl_silenced || !S->link_is_up || S->ctl_down;
    if (o->bus == SES_BUS_MEMORY) {
      if (o->ctrl == SES_CTRL_INPROC) inproc_cycle(S, S->ctl_silenced || S->ctl_down);
      bench_rt_poll_bus(rt);
      if (!bench_rt_cycle_complete(rt) && !excused) bench_rt_cycle_late(rt);
    } else if (excused) {
      bench_rt_poll_bus(rt);
    } else {
      uint64_t deadline = mono_ns() + (uint64_t)llround(o->grace * 1e9);
      while (!bench_rt_cycle_complete(rt) && !g_stop) {
        uint64_t now = mono_ns();
        if (now >= deadline) {
          bench_rt_cycle_late(rt);
          break;
        }
        struct pollfd p = {.fd = canio_sock_fd(&S->sock), .events = POLLIN};
        int ms = (int)((deadline - now) / 1000000u) + 1;
        if (poll(&p, 1, ms > 50 ? 50 : ms) > 0) bench_rt_poll_bus(rt);
        else canio_sock_poll_health(&S->sock);
      }
    }
    if (o->until_done && done_at < 0 && mission_done(rt)) done_at = rt->state.t;
    if (done_at >= 0 && rt->state.t > done_at + 5.0) break;
  }
}

/* ======================================================================
 * Summary
 * ====================================================================== */
static void print_summary(FILE *f, const ses_t *S, const bench_writer_t *w,
                          const canio_sock_stats_t *ss, const char *vehicle_name) {
  const ses_opts_t *o = S->o;
  const bench_rt_t *rt = &S->rt;
  const bench_latency_t *lat = &S->lat;
  const bench_summary_t *m = &w->sum;
  const canio_rx_stats_t *rs = &rt->rx.stats;
  fprintf(f, "hugbench %s: %s, %s clock, step %.4g s, seed %llu, %s %s\n",
          o->scn ? "test" : "run", vehicle_name, o->lockstep ? "lockstep" : "realtime", o->step,
          o->seed, o->bus == SES_BUS_MEMORY ? "bus" : "interface",
          o->bus == SES_BUS_MEMORY ? "in-process (lockstep)" : o->ifname);
  if (o->scn) fprintf(f, "  scenario           %s: %s\n", o->scn->id, o->scn->title);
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
  if (S->mb) {
    const mbio_stats_t *ms = &S->mb_stats;
    fprintf(f, "  Modbus             %llu client(s) (%llu refused), %llu requests, %llu replies, "
               "%llu writes; exceptions: function %llu, address %llu, value %llu; malformed %llu, "
               "timeouts %llu\n",
            (unsigned long long)ms->clients, (unsigned long long)ms->clients_refused,
            (unsigned long long)ms->requests, (unsigned long long)ms->replies,
            (unsigned long long)ms->writes, (unsigned long long)ms->ex_function,
            (unsigned long long)ms->ex_address, (unsigned long long)ms->ex_value,
            (unsigned long long)ms->malformed, (unsigned long long)ms->timeouts);
  }
  if (S->pauses)
    fprintf(f, "  paused             %u time(s) by the operator, %.3f s of wall time\n", S->pauses,
            (double)S->paused_ns / 1e9);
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
  if (rt->counters.flood_frames || rt->counters.error_frames_sent || rt->counters.env_changes ||
      S->link_errors)
    fprintf(f, "  injected           flood frames %llu, error frames %llu, environment changes %llu "
               "(%llu refused), link changes failed %d\n",
            (unsigned long long)rt->counters.flood_frames,
            (unsigned long long)rt->counters.error_frames_sent,
            (unsigned long long)rt->counters.env_changes,
            (unsigned long long)rt->counters.env_errors, S->link_errors);
  if (S->psu.psu.desc.name[0]) {
    const mbio_psu_counters_t *pc = &S->psu.psu.count;
    fprintf(f, "  power supply       %s: %llu requests (%lu failed: %lu timeouts, %lu exceptions, "
               "%lu link errors; %lu reconnects); readings skipped %llu, requests dropped %llu; "
               "board power lost %u time(s), controller booted again %u time(s)\n",
            S->psu.psu.desc.name, (unsigned long long)S->psu.served, pc->failures, pc->timeouts,
            pc->exceptions, pc->link_errors, pc->reconnects,
            (unsigned long long)S->psu_skipped, (unsigned long long)S->psu_dropped, S->board_offs,
            S->ctl_boots);
    if (S->psu_errors) fprintf(f, "  power supply       last error: %s\n", mbio_psu_last_error(&S->psu.psu));
  }
  if (S->ctl_boots && !S->psu.psu.desc.name[0])
    fprintf(f, "  controller         started afresh %u time(s) after a crash\n", S->ctl_boots);
  if (o->ctrl == SES_CTRL_INPROC) {
    const canio_rx_stats_t *cs = refctl_rx_stats(&S->ctl);
    fprintf(f, "  reference ctl      in-process: state %s, faults 0x%02x, rx ok %u, bad crc %u, "
               "counter jumps %u, error frames %u; frames dropped while silenced %llu\n",
            refctl_state_name(refctl_state(&S->ctl)), refctl_faults(&S->ctl), cs->ok, cs->bad_crc,
            cs->counter_jump, cs->error_frames, (unsigned long long)S->ctl_dropped);
  }
  if (!o->lockstep && lat->count)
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
  if (m->write_errors)
    fprintf(f, "  record incomplete  %s: writing failed at %.3f s (%s); %ld write(s) failed\n",
            w->error_file, w->error_t, w->error_text, m->write_errors);
  if (rt->counters.snapshots_dropped || rt->counters.frames_dropped)
    fprintf(f, "  writer overrun     %llu snapshots, %llu frames not recorded\n",
            (unsigned long long)rt->counters.snapshots_dropped,
            (unsigned long long)rt->counters.frames_dropped);
  if (o->scn) {
    size_t ns;
    const scn_signal_t *sig = scn_signals(&ns);
    for (unsigned i = 0; i < o->scn->n_checks; i++) {
      const scn_check_t *c = &o->scn->checks[i];
      const scn_verdict_t *v = &S->eval.v[i];
      fprintf(f, "  check %-24s %-13s %s %s [%g, %g], actual %.4g at %.1f s\n", c->id,
              !v->evaluated ? "NOT EVALUATED" : v->pass ? "pass" : "FAIL",
              c->kind == SCN_CHECK_TIME_BETWEEN ? "time" : sig[c->signal].name,
              c->kind == SCN_CHECK_TIME_BETWEEN ? "s" : sig[c->signal].unit, v->expected_lo,
              v->expected_hi, v->actual, v->when);
    }
  }
}

/* ======================================================================
 * The run
 * ====================================================================== */
static int copy_file(const char *from, const char *dir, const char *name) {
  char path[1200];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *in = fopen(from, "rb");
  if (!in) return -1;
  FILE *out = fopen(path, "wb");
  if (!out) {
    fclose(in);
    return -1;
  }
  char buf[8192];
  size_t n;
  int rc = 0;
  while ((n = fread(buf, 1, sizeof buf, in)) > 0)
    if (fwrite(buf, 1, n, out) != n) rc = -1;
  fclose(in);
  if (fclose(out) != 0) rc = -1;
  return rc;
}

static int session(const ses_opts_t *o, ses_result_t *res, int validate_only) {
  static ses_t S; /* large (the core, the bus queues, the controller): static storage */
  static bench_ring_t snaps, frames, events;
  void *s1 = NULL, *s2 = NULL, *s3 = NULL;
  memset(&S, 0, sizeof S);
  S.o = o;
  S.link_is_up = 1;
  S.mem.link_up = 1;
  if (res) memset(res, 0, sizeof *res);
  char err[768];

  static ses_vehicle_t v;
  static plant_sensor_params_t sp;
  int rc = bench_vehicle_load_ex(o->vehicle, &v.params, &sp, &v.info, err, sizeof err);
  if (rc != BENCH_VEHICLE_OK) {
    fprintf(stderr, "hugbench: %s\n", err);
    return BENCH_EXIT_INPUT;
  }
  plant_env_default(&v.env, o->density > 0.0 ? o->density : v.params.trim_density);
  v.env.seabed = o->seabed;
  v.env.n_current = o->n_current;
  memcpy(v.env.current, o->current, sizeof o->current);
  if ((rc = plant_init(&v.model, &v.params, &v.env, 0)) != PLANT_OK) {
    fprintf(stderr, "hugbench: %s: %s\n", o->vehicle, plant_strerror(rc));
    return BENCH_EXIT_INPUT;
  }
  if (o->ctrl == SES_CTRL_INPROC && refctl_init(&S.ctl, &o->ctl_cfg) != REFCTL_OK) {
    fprintf(stderr, "hugbench: the reference controller's configuration is invalid\n");
    return BENCH_EXIT_USAGE;
  }

  bench_rt_t *rt = &S.rt;
  bench_rt_config_t cfg = {.step = o->step, .control_period = 0.1,
                           .hb_timeout = o->ctrl == SES_CTRL_NONE ? 1e9 : o->hb_timeout,
                           .safe_action = o->safe, .telemetry_period = 1.0 / o->tel_rate,
                           .seed = o->seed, .lockstep = o->lockstep,
                           .drain_in_step = !o->lockstep, .batch_cycle = o->lockstep};
  bench_bus_t bus = o->bus == SES_BUS_MEMORY
                        ? (bench_bus_t){mem_send, mem_recv, &S.mem, NULL}
                        : (bench_bus_t){sock_send, sock_recv, &S.sock, sock_send_many};
  rc = BENCH_EXIT_OK;
  if (bench_rt_init(rt, &cfg, &v.model, &sp, bus, o->depth, o->ballast, o->shifter) != 0) {
    fprintf(stderr, "hugbench: bad loop configuration\n");
    rc = BENCH_EXIT_USAGE;
  }
  for (int i = 0; rc == BENCH_EXIT_OK && i < o->n_faults; i++)
    if (bench_rt_add_fault(rt, &o->faults[i]) < 0) {
      fprintf(stderr, "hugbench: too many faults (at most %d)\n", BENCH_MAX_FAULTS);
      rc = BENCH_EXIT_USAGE;
    }
  if (rc == BENCH_EXIT_OK && o->scn && tl_setup(&S, o->scn_path ? o->scn_path : o->scn->id, err, sizeof err) != 0) {
    fprintf(stderr, "hugbench: %s\n", err);
    rc = BENCH_EXIT_INPUT;
  }
  if (validate_only || rc != BENCH_EXIT_OK) return rc;
  /* the rings: storage allocated once, here, before the loop */
  size_t nsnap = 4096, nframe = 1u << 16, nev = 4096;
  s1 = calloc(nsnap, sizeof(bench_snapshot_t));
  s2 = calloc(nframe, sizeof(canio_frame_t));
  s3 = calloc(nev, sizeof(bench_event_t));
  if (!s1 || !s2 || !s3) {
    fprintf(stderr, "hugbench: out of memory\n");
    rc = BENCH_EXIT_FAIL;
  } else {
    bench_ring_init(&snaps, s1, nsnap, sizeof(bench_snapshot_t));
    bench_ring_init(&frames, s2, nframe, sizeof(canio_frame_t));
    bench_ring_init(&events, s3, nev, sizeof(bench_event_t));
  }
  if (rc == BENCH_EXIT_OK && mkdir(o->out, 0777) != 0 && errno != EEXIST) {
    fprintf(stderr, "hugbench: %s: cannot create: %s\n", o->out, strerror(errno));
    rc = BENCH_EXIT_OUTPUT;
  }
  if (rc == BENCH_EXIT_OK && o->bus == SES_BUS_SOCKETCAN) {
    canio_sock_opts_t so;
    canio_sock_opts_default(&so);
    so.consume_err = 0; /* error frames reach the checks and are counted there too */
    if (canio_sock_open(&S.sock, o->ifname, NULL, 0, &so) != CANIO_SOCK_OK) {
      fprintf(stderr, "hugbench: %s\n", canio_sock_errmsg(&S.sock));
      rc = BENCH_EXIT_CAN;
    }
  }
  if (rc == BENCH_EXIT_OK && o->scn && o->scn->psu.present) {
    const scn_psu_t *pc = &o->scn->psu;
    psu_res_t first;
    if (psu_link_open(&S.psu, o->psu_desc ? o->psu_desc : pc->description, pc, &first, err,
                      sizeof err) != 0) {
      fprintf(stderr, "hugbench: %s\n", err);
      rc = BENCH_EXIT_INSTRUMENT;
      if (o->bus == SES_BUS_SOCKETCAN) canio_sock_close(&S.sock);
    } else {
      S.psu_on = 1;
      S.psu_vset = pc->voltage;
      S.psu_next_read = pc->read_period;
      rt->psu_v = first.v;
      rt->psu_a = first.a;
      rt->psu_output = first.out;
      psu_board(&S);
      if (!o->lockstep && psu_link_start(&S.psu) != 0) {
        fprintf(stderr, "hugbench: power supply: cannot start its thread\n");
        psu_link_close(&S.psu);
        S.psu_on = 0;
        rc = BENCH_EXIT_INSTRUMENT;
        if (o->bus == SES_BUS_SOCKETCAN) canio_sock_close(&S.sock);
      }
    }
  }
  if (rc != BENCH_EXIT_OK) {
    free(s1);
    free(s2);
    free(s3);
    return rc;
  }
  rt->snapshots = &snaps;
  rt->frames = o->no_trace ? NULL : &frames; /* --trace none: nothing to trace.log */
  rt->events = &events;
  rt->leak_at = o->leak_at;
  if (o->scn) {
    scn_eval_init(&S.eval, o->scn);
    rt->eval = &S.eval;
  }

  static bench_writer_t w;
  memset(&w, 0, sizeof w);
  w.faults = rt->faults;
  w.scn = o->scn;
  const char *trace_if = o->bus == SES_BUS_MEMORY ? "mem0" : o->ifname;
  if (bench_writer_start(&w, o->out, trace_if, &snaps, &frames, &events, err, sizeof err) != 0) {
    fprintf(stderr, "hugbench: %s\n", err);
    if (o->bus == SES_BUS_SOCKETCAN) canio_sock_close(&S.sock);
    free(s1);
    free(s2);
    free(s3);
    return BENCH_EXIT_OUTPUT;
  }

  /* the Modbus server (outside the real-time thread; writes come in
   * through a ring, see mbio_apply) */
  void *f1 = NULL, *f2 = NULL, *f3 = NULL, *f4 = NULL;
  if (o->modbus || o->mb_rtu) {
    f4 = calloc(256, sizeof(mbio_cmd_t));
    static mbio_view_t init;
    memset(&init, 0, sizeof init);
    double cn = 0.0, ce = 0.0;
    if (rt->base_env.n_current > 0) {
      cn = rt->base_env.current[0].north;
      ce = rt->base_env.current[0].east;
    }
    init.hreg[MBIO_HREG_CURRENT_SPEED] = hypot(cn, ce);
    init.hreg[MBIO_HREG_CURRENT_DIRECTION] = fmod(atan2(ce, cn) * 180.0 / M_PI + 360.0, 360.0);
    init.hreg[MBIO_HREG_WATER_DENSITY] = rt->base_env.density;
    init.hreg[MBIO_HREG_RPM_LIMIT] = 2500;
    init.hreg[MBIO_HREG_FAULT_DEPTH_OFFSET] = 1.0;
    init.hreg[MBIO_HREG_FAULT_DROP_PERCENT] = 20;
    init.run_active = 1;
    if (f4) bench_ring_init(&S.mb_cmds, f4, 256, sizeof(mbio_cmd_t));
    if (!f4 || mb_setup_faults(&S) != 0 ||
        mbio_start(&S.mb, o->modbus ? o->mb_host : NULL, o->mb_port, 32, &S.mb_cmds, &init, err,
                   sizeof err) != 0) {
      fprintf(stderr, "hugbench: warning: %s: the run goes on without Modbus\n",
                f4 ? err : "out of memory");
      S.mb = NULL;
    } else if (!o->quiet && o->modbus) {
      printf("hugbench: Modbus TCP server on %s:%d (map: bench/MODBUS.md)\n", o->mb_host,
             mbio_port(S.mb));
      fflush(stdout);
    }
    if (S.mb && o->mb_rtu) {
      if (mbio_start_rtu(S.mb, o->mb_rtu, o->mb_rtu_baud, o->mb_rtu_parity, o->mb_rtu_slave, err,
                         sizeof err) != 0) {
        fprintf(stderr, "hugbench: warning: %s: the run goes on without Modbus RTU\n", err);
      } else if (!o->quiet) {
        printf("hugbench: Modbus RTU server on %s (%d 8%c1, slave %d; map: bench/MODBUS.md)\n",
               o->mb_rtu, o->mb_rtu_baud, o->mb_rtu_parity, o->mb_rtu_slave);
        fflush(stdout);
      }
    }
  }
  /* the live feed: rings allocated here, before the loop */
  if (o->dds || S.mb) {
    f1 = calloc(4096, sizeof(bench_snapshot_t));
    f2 = calloc(128, sizeof(bench_verdict_msg_t));
    f3 = calloc(64, sizeof(live_status_t));
    live_t *l = &S.live;
    memset(l, 0, sizeof *l);
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    char ts[32];
    strftime(ts, sizeof ts, "%Y%m%dT%H%M%SZ", &tm);
    snprintf(l->run_id, sizeof l->run_id, "%.40s-%s-%ld", o->scenario_id, ts, (long)getpid());
    snprintf(l->scenario_id, sizeof l->scenario_id, "%s", o->scenario_id);
    snprintf(l->scenario_title, sizeof l->scenario_title, "%s", o->scenario_title);
    snprintf(l->clock, sizeof l->clock, "%s", o->lockstep ? "lockstep" : "realtime");
    snprintf(l->ifname, sizeof l->ifname, "%s", o->bus == SES_BUS_MEMORY ? "in-process" : o->ifname);
    l->duration = o->duration;
    l->step = o->step;
    l->scn = o->scn;
    l->faults = rt->faults;
    l->n_faults = rt->n_faults;
    if (f1 && f2 && f3) {
      bench_ring_init(&S.feed, f1, 4096, sizeof(bench_snapshot_t));
      bench_ring_init(&S.feed_verdicts, f2, 128, sizeof(bench_verdict_msg_t));
      bench_ring_init(&S.feed_status, f3, 64, sizeof(live_status_t));
      l->snaps = &S.feed;
      l->verdicts = &S.feed_verdicts;
      l->status = &S.feed_status;
      l->mb = S.mb;
      if (live_start(l, o->dds ? &o->dds_opts : NULL, err, sizeof err) != 0 && o->dds)
        fprintf(stderr, "hugbench: warning: %s: the run goes on without DDS\n", err);
      if (l->started) {
        rt->feed = &S.feed;
        rt->feed_verdicts = &S.feed_verdicts;
        rt->feed_period = 1.0 / o->dds_rate;
      }
    }
  }

  unsigned long long scn_hash = 0;
  if (o->scn_path) {
    if (copy_file(o->scn_path, o->out, "scenario.yaml") != 0)
      fprintf(stderr, "hugbench: warning: %s/scenario.yaml cannot be written\n", o->out);
    char p[1200];
    snprintf(p, sizeof p, "%s/scenario.yaml", o->out);
    FILE *sf = fopen(p, "rb");
    if (sf) {
      static char buf[1 << 20];
      size_t n = fread(buf, 1, sizeof buf, sf);
      fclose(sf);
      scn_hash = bench_vehicle_fnv1a64(buf, n);
    }
  }
  if (copy_file(o->vehicle, o->out, "vehicle.yaml") != 0)
    fprintf(stderr, "hugbench: warning: %s/vehicle.yaml cannot be written\n", o->out);
  record_info_t ri = {.dir = o->out, .clock = o->lockstep ? "lockstep" : "realtime",
                      .ifname = o->bus == SES_BUS_MEMORY ? "in-process" : o->ifname,
                      .scenario_id = o->scenario_id, .scenario_title = o->scenario_title,
                      .seed = o->seed, .vehicle = &v.info, .step = o->step,
                      .duration = o->duration, .scn = o->scn, .scn_path = o->scn_path,
                      .scn_hash = scn_hash};
  if (record_run_json(&ri, NULL, NULL, 0) != 0)
    fprintf(stderr, "hugbench: warning: %s/run.json cannot be written\n", o->out);
  S.pid = o->ctrl == SES_CTRL_PROCESS && o->controller_cmd ? start_controller(o) : 0;
  S.ctl_started = S.pid > 0;
  if (S.pid > 0 && o->lockstep) {
    /* let the controller open its socket before the first heartbeat */
    struct timespec ts = {0, 300000000};
    nanosleep(&ts, NULL);
  }

  bench_latency_reset(&S.lat);
  if (!o->lockstep) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
      fprintf(stderr, "hugbench: warning: mlockall failed (%s): pages may fault in the loop\n",
              strerror(errno));
    pthread_t th;
    pthread_create(&th, NULL, realtime_loop, &S);
    pthread_join(th, NULL);
    if (S.warn[0]) fprintf(stderr, "hugbench: warning: %s\n", S.warn);
  } else {
    lockstep_loop(&S);
  }
  if (!S.link_is_up && o->bus == SES_BUS_SOCKETCAN) link_set(canio_sock_fd(&S.sock), o->ifname, 1);
  bench_rt_finish(rt, g_stop ? 4 : 3);
  if (o->bus == SES_BUS_MEMORY && o->ctrl == SES_CTRL_INPROC) inproc_cycle(&S, 0);
  if (S.pid_stopped) kill(S.pid, SIGCONT);
  int cstatus = 0, cstop = S.pid > 0 ? stop_controller(S.pid, &cstatus) : -1;
  if (S.psu_on) { /* the board is left unpowered (after the controller has stopped) */
    int prc = psu_link_close(&S.psu);
    psu_res_t r;
    while (bench_ring_pop(&S.psu.res, &r)) {
      if (r.rc != MBIO_PSU_OK) S.psu_errors++;
    }
    if (prc == MBIO_PSU_OK) bench_rt_event(rt, BENCH_EV_PSU, PSU_OP_OUTPUT, 0);
    else bench_rt_event(rt, BENCH_EV_PSU_ERROR, PSU_OP_OUTPUT, prc);
    S.psu_errors += prc != MBIO_PSU_OK;
  }
  int failed = 0;
  if (o->scn) {
    failed = scn_eval_finish(&S.eval, rt->state.t);
    int c;
    while ((c = scn_eval_take_decided(&S.eval)) >= 0) bench_rt_announce_check(rt, c);
  }
  if (S.live.started) { /* the loop has ended: this thread is the rings' producer now */
    live_status_t st;
    live_status_fill(&st, rt, o->lockstep ? NULL : &S.lat, g_stop ? 4 : 3);
    live_stop(&S.live, &st);
  }
  if (S.mb) {
    mbio_stats(S.mb, &S.mb_stats);
    mbio_stop(S.mb);
  }
  free(f4);
  free(f1);
  free(f2);
  free(f3);
  canio_sock_stats_t ss;
  memset(&ss, 0, sizeof ss);
  if (o->bus == SES_BUS_SOCKETCAN) canio_sock_stats(&S.sock, &ss);
  bench_writer_stop(&w);
  if (o->bus == SES_BUS_SOCKETCAN) canio_sock_close(&S.sock);

  int run_ok = S.rc == 0 && w.sum.write_errors == 0 && !g_stop;
  static char rec_err[256];
  if (w.sum.write_errors) { /* the run went on; the record stops where the writes failed */
    snprintf(rec_err, sizeof rec_err,
             "%s: writing failed at %.3f s of simulated time (%s); %ld write(s) failed in all",
             w.error_file, w.error_t, w.error_text, w.sum.write_errors);
    ri.record_error = rec_err;
    fprintf(stderr, "hugbench: %s/%s\n", o->out, rec_err);
  }
  int not_eval = 0;
  for (unsigned i = 0; o->scn && i < o->scn->n_checks; i++) not_eval += !S.eval.v[i].evaluated;
  int verdict = !run_ok || not_eval ? 2 : failed ? 1 : 0;
  if (record_run_json(&ri, rt, &S.lat, !g_stop && w.sum.write_errors == 0) != 0 ||
      (o->scn ? record_verdicts(&ri, o->scn, S.eval.v, verdict)
              : record_verdicts_none(&ri, run_ok)) != 0)
    fprintf(stderr, "hugbench: warning: %s/run.json or verdicts.json cannot be written\n", o->out);
  char path[1024];
  snprintf(path, sizeof path, "%s/summary.txt", o->out);
  FILE *sf = fopen(path, "w");
  if (sf) {
    print_summary(sf, &S, &w, &ss, v.info.name);
    fclose(sf);
  }
  if (!o->quiet) print_summary(stdout, &S, &w, &ss, v.info.name);
  if (S.pid > 0 && !o->quiet)
    printf("  controller process %s (status %d)\n",
           cstop == 0 ? "exited" : (cstop == 1 ? "stopped with SIGTERM" : "killed"),
           WIFEXITED(cstatus) ? WEXITSTATUS(cstatus) : -1);
  free(s1);
  free(s2);
  free(s3);
  if (res) {
    res->rc = S.rc;
    res->failed = failed;
    res->verdict = verdict;
    res->simulated = rt->state.t;
  }
  if (S.rc) return S.rc;
  if (o->until_done && !mission_done(rt)) {
    fprintf(stderr, "hugbench run: the controller did not report its mission done\n");
    return BENCH_EXIT_FAIL;
  }
  return BENCH_EXIT_OK;
}

int ses_run(const ses_opts_t *o, ses_result_t *res) {
  return session(o, res, 0);
}

int ses_validate(const ses_opts_t *o) {
  return session(o, NULL, 1);
}

/* ======================================================================
 * A scenario's options
 * ====================================================================== */
int ses_opts_from_scenario(ses_opts_t *o, const scn_scenario_t *s, const char *path,
                           const char *out, const char *ifname, char *err, size_t errlen) {
  ses_opts_default(o);
  o->out = out;
  o->vehicle = s->vehicle;
  o->lockstep = s->clock == SCN_CLOCK_LOCKSTEP;
  o->duration = s->duration;
  o->depth = s->initial_depth;
  o->ballast = s->initial_ballast;
  o->shifter = s->has_shifter ? s->initial_shifter : 0.0;
  o->density = s->density;
  o->seabed = s->has_seabed ? s->seabed : 0.0;
  o->n_current = s->n_current;
  for (unsigned i = 0; i < s->n_current && i < PLANT_MAX_CURRENT_POINTS; i++) {
    o->current[i].depth = s->current[i].depth;
    o->current[i].north = s->current[i].north;
    o->current[i].east = s->current[i].east;
  }
  if (s->has_seed) o->seed = (unsigned long long)s->seed;
  o->scn = s;
  o->scn_path = path;
  o->scenario_id = s->id;
  o->scenario_title = s->title;
  o->quiet = 1;
  static const char *const missions[] = {"glide", "thruster", "hybrid"};
  static char cmd[1024]; /* one scenario per process at a time */
  switch (s->controller) {
  case SCN_CTRL_NONE: o->ctrl = SES_CTRL_NONE; break;
  case SCN_CTRL_EXTERNAL:
    o->ctrl = SES_CTRL_EXTERNAL;
    o->bus = SES_BUS_SOCKETCAN;
    o->ifname = ifname ? ifname : s->interface;
    break;
  case SCN_CTRL_REFERENCE: {
    refctl_mode_t m = s->mission == SCN_MISSION_THRUSTER  ? REFCTL_MODE_THRUSTER
                      : s->mission == SCN_MISSION_HYBRID ? REFCTL_MODE_HYBRID
                                                          : REFCTL_MODE_GLIDE;
    refctl_config_t cfg;
    if (refctl_args_parse(s->args, m, !o->lockstep, &cfg, err, errlen) != 0) {
      char tmp[256];
      snprintf(tmp, sizeof tmp, "%s", err);
      snprintf(err, errlen, "%s: field 'controller.args': %s", path, tmp);
      return -1;
    }
    if (ifname) { /* hugctl on the interface */
      o->ctrl = SES_CTRL_PROCESS;
      o->bus = SES_BUS_SOCKETCAN;
      o->ifname = ifname;
      snprintf(cmd, sizeof cmd, "%s --mission %s %s", HUG_HUGCTL_PATH, missions[s->mission],
               s->args);
      o->controller_cmd = cmd;
    } else {
      o->ctrl = SES_CTRL_INPROC;
      o->bus = SES_BUS_MEMORY;
      o->ctl_cfg = cfg;
    }
    break;
  }
  }
  if (s->controller != SCN_CTRL_REFERENCE && s->controller != SCN_CTRL_EXTERNAL) {
    o->bus = ifname ? SES_BUS_SOCKETCAN : SES_BUS_MEMORY;
    if (ifname) o->ifname = ifname;
  }
  return 0;
}
