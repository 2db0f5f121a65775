/* The options of a run (hug/bench_session.h): the defaults of `hugbench
 * run`, and a scenario's options.  (The command line's options are
 * bench/cli's.) */
#include <stdio.h>
#include <string.h>

#include "hug/bench_session.h"
#include "hug/refctl_args.h"

void bench_session_opts_default(bench_session_opts_t *o) {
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
  snprintf(o->mb_host, sizeof o->mb_host, "%s", "127.0.0.1");
  o->mb_port = 1502;
  o->mb_rtu_baud = 19200;
  o->mb_rtu_parity = 'E';
  o->mb_rtu_slave = 1;
  o->mb_clients = 32;
  o->mb_idle = 60.0;
  o->max_pause = 600.0;
}

int bench_session_trace_sim(const bench_session_opts_t *o) {
  return o->trace_clock == SES_TRACE_SIM || (o->trace_clock == SES_TRACE_AUTO && o->lockstep);
}

int bench_session_opts_from_scenario(bench_session_opts_t *o, const scn_scenario_t *s,
                                     const char *path, const char *out, const char *ifname,
                                     char *err, size_t errlen) {
  bench_session_opts_default(o);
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
  static const char *const missions[] = {"glide", "thruster", "hybrid"};
  switch (s->controller) {
  case SCN_CTRL_NONE:
    o->ctrl = SES_CTRL_NONE;
    break;
  case SCN_CTRL_EXTERNAL:
    o->ctrl = SES_CTRL_EXTERNAL;
    o->bus = SES_BUS_SOCKETCAN;
    o->ifname = ifname ? ifname : s->interface;
    break;
  case SCN_CTRL_REFERENCE: {
    refctl_mode_t m = s->mission == SCN_MISSION_THRUSTER ? REFCTL_MODE_THRUSTER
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
      int n = snprintf(o->controller_cmd, sizeof o->controller_cmd, "%s --mission %s %s",
                       HUG_HUGCTL_PATH, missions[s->mission], s->args);
      if (n < 0 || (size_t)n >= sizeof o->controller_cmd) { /* never a cut command */
        snprintf(err, errlen,
                 "%s: field 'controller.args': the controller's command is longer "
                 "than %d bytes",
                 path, SES_CMD_MAX - 1);
        return -1;
      }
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
