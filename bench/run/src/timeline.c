/* The scenario's timeline in a run: each event's bench faults, mission
 * frames and parameters prepared at set-up (nothing real-time there), and
 * fired after the step it falls due at (real-time safe). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run_priv.h"

/* What each scenario fault is on the bench: the bench faults it sets
 * (hug/bench_scenario_faults.def, fixtures/scenarios/README.md). */
static const struct {
  const char *fault;
  int kind;
  const char *msg, *sig;
} k_sets[] = {
#define FAULT_SETS(fault, kind, msg, sig) {#fault, BENCH_FAULT_##kind, msg, sig},
#include "hug/bench_scenario_faults.def"
};
#define N_SETS (sizeof k_sets / sizeof k_sets[0])

/* ... and the values of the parameters an event does not give. */
static const struct {
  const char *fault, *key;
  double def;
} k_defaults[] = {
#define FAULT_PARAM(fault, key, lo, hi, lo_open, hi_open, unit, def) {#fault, #key, def},
#include "hug/bench_scenario_faults.def"
};

int bench_session_msg_find(const char *name) {
  for (int i = 0; i < CANIO_MSG_COUNT; i++)
    if (!strcmp(canio_messages[i].name, name)) return i;
  return -1;
}

int bench_session_sig_find(int msg, const char *name) {
  const canio_message_t *m = &canio_messages[msg];
  for (int i = 0; i < m->n_signals; i++)
    if (!strcmp(m->signals[i].name, name)) return i;
  return -1;
}

/* params[key], or def (the loader has checked the keys and their ranges
 * against the action's or fault's, hug/bench_scenario_faults.def; the
 * bench's own limits are checked here). */
static double param(const scn_event_t *ev, const char *key, double def) {
  for (unsigned i = 0; i < ev->n_params; i++)
    if (!strcmp(ev->params[i].key, key)) return ev->params[i].value;
  return def;
}

/* A fault's parameter, or its default in the table (NAN: none; duration: 0). */
static double fault_param(const scn_event_t *ev, const char *fault, const char *key) {
  double def = strcmp(key, "duration") ? (double)NAN : 0.0;
  for (size_t i = 0; i < sizeof k_defaults / sizeof k_defaults[0]; i++)
    if (!strcmp(k_defaults[i].fault, fault) && !strcmp(k_defaults[i].key, key))
      def = k_defaults[i].def;
  return param(ev, key, def);
}

#define TL_ERR(...) (snprintf(err, errlen, __VA_ARGS__), -1)

/* Prepares the timeline: the bench faults of every fault_on (inactive until
 * it fires), mission frames, parameter ranges.  Nothing real-time here. */
int bench_session_tl_setup(bench_session_t *S, const char *path, char *err, size_t errlen) {
  const scn_scenario_t *s = S->o->scn;
  size_t nf;
  const char *const *fnames = bench_scenario_faults(&nf);
  for (unsigned i = 0; i < s->n_events; i++) {
    const scn_event_t *ev = &s->events[i];
    tl_item_t *it = &S->tl[i];
    it->on_event = -1;
    if (ev->action == SCN_ACT_FAULT_ON) {
      const char *fname = fnames[ev->fault];
      int n_sets = 0; /* the bench faults it sets */
      for (size_t k = 0; k < N_SETS; k++)
        n_sets += !strcmp(k_sets[k].fault, fname);
      if (n_sets == 0 || n_sets > TL_MAX_FAULTS)
        return TL_ERR("%s: timeline[%u].fault: '%s' has no bench mapping", path, i, fname);
      it->duration = fault_param(ev, fname, "duration");
      if (it->duration < 0)
        return TL_ERR("%s: timeline[%u].params.duration: must be >= 0 s", path, i);
      for (size_t k = 0; k < N_SETS; k++) {
        if (strcmp(k_sets[k].fault, fname)) continue;
        bench_fault_t f;
        memset(&f, 0, sizeof f);
        f.kind = k_sets[k].kind;
        f.msg = k_sets[k].msg ? bench_session_msg_find(k_sets[k].msg) : -1;
        f.sig = k_sets[k].sig ? bench_session_sig_find(f.msg, k_sets[k].sig) : -1;
        f.start = 1e30; /* set when the event fires */
        f.end = 2e30;
        snprintf(f.label, sizeof f.label, "%s", fname);
        switch (f.kind) {
        case BENCH_FAULT_OFFSET: { /* imu_gyro_bias */
          double axis = fault_param(ev, fname, "axis");
          if (axis != 0 && axis != 1 && axis != 2)
            return TL_ERR("%s: timeline[%u].params.axis: 0 (p), 1 (q) or 2 (r)", path, i);
          f.sig = bench_session_sig_find(f.msg, axis == 0 ? "P" : axis == 1 ? "Q" : "R");
          f.value = fault_param(ev, fname, "bias_deg_s");
          if (!(fabs(f.value) <= 100))
            return TL_ERR("%s: timeline[%u].params.bias_deg_s: within +/-100 deg/s", path, i);
          break;
        }
        case BENCH_FAULT_DROP:
          f.value = fault_param(ev, fname, "percent");
          if (!(f.value >= 0 && f.value <= 100))
            return TL_ERR("%s: timeline[%u].params.percent: 0..100", path, i);
          break;
        case BENCH_FAULT_FLOOD:
          f.value = fault_param(ev, fname, "rate") / n_sets;
          if (!(f.value > 0 && f.value * n_sets <= 10000))
            return TL_ERR("%s: timeline[%u].params.rate: (0, 10000] frames/s", path, i);
          break;
        case BENCH_FAULT_CURRENT:
          f.value = fault_param(ev, fname, "north");
          f.value2 = fault_param(ev, fname, "east");
          if (!(fabs(f.value) <= 5 && fabs(f.value2) <= 5))
            return TL_ERR("%s: timeline[%u].params: north/east within +/-5 m/s", path, i);
          break;
        case BENCH_FAULT_DENSITY:
          f.value = fault_param(ev, fname, "density");
          if (!(f.value >= 900 && f.value <= 1100))
            return TL_ERR("%s: timeline[%u].params.density: required, 900..1100 kg/m^3", path, i);
          break;
        case BENCH_FAULT_SEABED:
          f.value = fault_param(ev, fname, "depth");
          if (!(f.value > 0 && f.value <= 11000))
            return TL_ERR("%s: timeline[%u].params.depth: required, (0, 11000] m", path, i);
          break;
        default:
          break;
        }
        if (f.msg < -1 || (k_sets[k].sig && f.sig < 0))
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
      char why[200];
      if (bench_scenario_mission_parse(ev->command, it->mission, why, sizeof why) != 0)
        return TL_ERR("%s: timeline[%u].command: %s", path, i, why);
    }
  }
  return 0;
}

/* Applies a `set` (real-time safe). */
static void tl_set(bench_session_t *S, const scn_event_t *ev) {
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
        if (k[8] == 'n')
          env.current[i].north = x;
        else
          env.current[i].east = x;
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

static void tl_fire_psu(bench_session_t *S, unsigned i) {
  const scn_event_t *ev = &S->o->scn->events[i];
  tl_item_t *it = &S->tl[i];
  double now = S->rt.state.t, d = param(ev, "duration", 0.0);
  switch (ev->action) {
  case SCN_ACT_POWER_ON:
    bench_session_psu_act(S, PSU_OP_OUTPUT, 1.0);
    break;
  case SCN_ACT_POWER_OFF:
    bench_session_psu_act(S, PSU_OP_OUTPUT, 0.0);
    if (d > 0.0) { /* a power cycle */
      it->restore_at = now + d;
      it->restore_op = PSU_OP_OUTPUT;
      it->restore_value = 1.0;
    }
    break;
  case SCN_ACT_SET_VOLTAGE:
    S->psu_vset = param(ev, "volts", S->psu_vset);
    bench_session_psu_act(S, PSU_OP_VOLTAGE, S->psu_vset);
    break;
  case SCN_ACT_SET_CURRENT_LIMIT:
    bench_session_psu_act(S, PSU_OP_CURRENT_LIMIT, param(ev, "amps", 0.0));
    break;
  case SCN_ACT_BROWNOUT:
    bench_session_psu_act(S, PSU_OP_VOLTAGE, param(ev, "volts", 0.0));
    it->restore_at = now + d;
    it->restore_op = PSU_OP_VOLTAGE;
    it->restore_value = NAN;
    break;
  default:
    break;
  }
}

static void tl_fire(bench_session_t *S, unsigned i) {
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
    for (int r = 0; r < 3; r++)
      bench_rt_send_msg(rt, CANIO_MSG_MISSION_CMD, it->mission, 0.1 * r);
    bench_rt_event(rt, BENCH_EV_MISSION, (int32_t)it->mission[CANIO_SIG_MISSION_CMD_COMMAND], 0);
    break;
  case SCN_ACT_SET:
    tl_set(S, ev);
    break;
  default:
    if (S->psu_on) tl_fire_psu(S, i);
    break;
  }
}

void bench_session_push_status(bench_session_t *S, int run_state) {
  if (!S->live.started) return;
  bench_live_status_t st;
  bench_live_status_fill(&st, &S->rt, S->o->lockstep ? NULL : &S->lat, run_state);
  if (bench_ring_push(&S->feed_status, &st) != 0) S->rt.feed_dropped++;
}

/* After every step (real-time safe): the live status every 0.5 s of
 * simulated time; the timeline's time and condition triggers. */
void bench_session_tl_after_step(bench_session_t *S) {
  const scn_scenario_t *s = S->o->scn;
  bench_rt_t *rt = &S->rt;
  if (S->mb) {
    bench_mbio_cmd_t c;
    while (bench_ring_pop(&S->mb_cmds, &c))
      bench_session_mb_apply(S, &c);
  }
  if (S->live.started && rt->state.t >= S->next_status - 1e-9) {
    S->next_status += 0.5;
    bench_session_push_status(S, 1);
  }
  if (!s) return;
  if (S->psu_on) bench_session_psu_after_step(S);
  for (unsigned i = 0; i < s->n_events; i++)
    if (s->events[i].has_at && !S->tl[i].done && rt->state.t >= s->events[i].at - 1e-9)
      tl_fire(S, i);
  for (int k = 0; k < rt->n_fired; k++)
    tl_fire(S, (unsigned)rt->fired[k]);
  rt->n_fired = 0;
}
