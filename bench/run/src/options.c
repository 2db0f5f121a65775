/* The options of a run (hug/bench_session.h): the defaults of `hugbench
 * run`, the DDS and Modbus options the subcommands share, and a
 * scenario's options. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hug/bench_session.h"
#include "hug/canio_ctl.h"
#include "refctl_args.h"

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
  o->lockstep_timeout = 60.0;
  o->rt_limits = BENCH_RT_LIMITS_DEFAULT;
  o->restart_ms = 100;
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
  o->mb_clients = 32;
  o->mb_idle = 60.0;
  o->max_pause = 600.0;
}

int ses_trace_sim(const ses_opts_t *o) {
  return o->trace_clock == SES_TRACE_SIM || (o->trace_clock == SES_TRACE_AUTO && o->lockstep);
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
  /* --ros2-names with --native-names, in either order: both namings */
  case 0x1004: o->dds_opts.naming = o->dds_native ? DDSPUB_NAMES_BOTH : DDSPUB_NAMES_ROS2; return 1;
  case 0x100D:
    o->dds_native = 1;
    if (o->dds_opts.naming == DDSPUB_NAMES_ROS2) o->dds_opts.naming = DDSPUB_NAMES_BOTH;
    return 1;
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
  case 0x1009:
    if (!strcmp(arg, "wall")) o->trace_clock = SES_TRACE_WALL;
    else if (!strcmp(arg, "sim")) o->trace_clock = SES_TRACE_SIM;
    else {
      fprintf(stderr, "hugbench: --trace-clock: '%s' is not wall or sim\n", arg);
      return -1;
    }
    return 1;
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
    if (code == 0x100B) o->mb_idle = x;
    else o->max_pause = x;
    return 1;
  default: return 0;
  }
}

int ses_rt_limits_option(ses_opts_t *o, int code, const char *arg) {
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

int ses_can_option(ses_opts_t *o, int code, const char *arg) {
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
  o->n_water = s->n_water;
  memcpy(o->water, s->water_points, s->n_water * sizeof s->water_points[0]);
  o->water_path = s->n_water ? s->water : NULL;
  o->start_over_ground = s->start_over_ground;
  o->n_current = s->n_current;
  for (unsigned i = 0; i < s->n_current && i < PLANT_MAX_CURRENT_POINTS; i++) {
    o->current[i].depth = s->current[i].depth;
    o->current[i].north = s->current[i].north;
    o->current[i].east = s->current[i].east;
  }
  if (s->has_seed) o->seed = (unsigned long long)s->seed;
  if (s->has_rt_overruns) {
    o->rt_limits.overruns = s->rt_overruns;
    o->rt_limits.percent = s->rt_overruns_percent;
  }
  if (s->rt_max_latency > 0.0) o->rt_limits.max_latency = s->rt_max_latency;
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
      o->ctl_ready = 1; /* hugctl says when it listens (--ready-fd) */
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
