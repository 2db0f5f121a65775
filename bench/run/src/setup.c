/* The run's set-up: the vehicle and its model, the controller's
 * configuration, the loop core, the fixed faults and the timeline.
 * Nothing is opened or started here: bench_session_validate() ends after it. */
#include <stdio.h>
#include <string.h>

#include "run_priv.h"

/* The vehicle file, the water and the model. */
static int setup_vehicle(bench_session_t *S, char *err, size_t errlen) {
  const bench_session_opts_t *o = S->o;
  bench_session_vehicle_t *v = &S->v;
  int rc = bench_vehicle_load_ex(o->vehicle, &v->params, &S->sp, &v->info, err, errlen);
  if (rc != BENCH_VEHICLE_OK) return bench_session_fail(S, SES_EINPUT, "%s", err);
  /* the shifter's travel must lie within what MS_STATUS.POSITION and
   * MS_CMD.TARGET_POSITION can carry (hug.dbc): a board that has only the
   * DBC takes its range for the travel */
  const canio_signal_t *pos =
      &canio_messages[CANIO_MSG_MS_STATUS].signals[CANIO_SIG_MS_STATUS_POSITION];
  if (v->params.shifter_min * 1e3 < pos->min - 1e-9 ||
      v->params.shifter_max * 1e3 > pos->max + 1e-9) {
    return bench_session_fail(
        S, SES_EINPUT,
        "%s: the mass shifter's travel [%g, %g] mm is beyond the CAN protocol's "
        "[%g, %g] mm (MS_STATUS.POSITION, MS_CMD.TARGET_POSITION in can_io/hug.dbc)",
        o->vehicle, v->params.shifter_min * 1e3, v->params.shifter_max * 1e3, pos->min, pos->max);
  }
  if (!(o->ballast >= v->params.ballast_min - 1e-12 &&
        o->ballast <= v->params.ballast_max + 1e-12)) {
    return bench_session_fail(
        S, SES_EOPTS, "--ballast %g cc is outside %s's buoyancy engine range [%g, %g] cc",
        o->ballast * 1e6, o->vehicle, v->params.ballast_min * 1e6, v->params.ballast_max * 1e6);
  }
  plant_env_default(&v->env, o->density > 0.0 ? o->density : v->params.trim_density);
  v->env.seabed = o->seabed;
  v->env.n_water = o->n_water;
  memcpy(v->env.water, o->water, o->n_water * sizeof o->water[0]);
  v->env.n_current = o->n_current;
  memcpy(v->env.current, o->current, sizeof o->current);
  if ((rc = plant_init(&v->model, &v->params, &v->env, 0)) != PLANT_OK)
    return bench_session_fail(S, SES_EINPUT, "%s: %s", o->vehicle, plant_strerror(rc));
  return SES_OK;
}

/* The loop core on the run's bus, the fixed faults, the timeline. */
static int setup_core(bench_session_t *S, char *err, size_t errlen) {
  const bench_session_opts_t *o = S->o;
  bench_rt_t *rt = &S->rt;
  bench_rt_config_t cfg = {.step = o->step,
                           .control_period = 0.1,
                           .hb_timeout = o->ctrl == SES_CTRL_NONE ? 1e9 : o->hb_timeout,
                           .safe_action = o->safe,
                           .telemetry_period = 1.0 / o->tel_rate,
                           .seed = o->seed,
                           .lockstep = o->lockstep,
                           .drain_in_step = !o->lockstep,
                           .batch_cycle = o->lockstep,
                           .hold_cycle = o->lockstep,
                           .trace_sim_time = bench_session_trace_sim(o),
                           .start_over_ground = o->start_over_ground};
  if (bench_rt_init(rt, &cfg, &S->v.model, &S->sp, bench_session_bus(S), o->depth, o->ballast,
                    o->shifter) != 0)
    return bench_session_fail(S, SES_EOPTS, "bad loop configuration");
  for (int i = 0; i < o->n_faults; i++)
    if (bench_rt_add_fault(rt, &o->faults[i]) < 0)
      return bench_session_fail(S, SES_EOPTS, "too many faults (at most %d)", BENCH_MAX_FAULTS);
  if (o->scn && bench_session_tl_setup(S, o->scn_path ? o->scn_path : o->scn->id, err, errlen) != 0)
    return bench_session_fail(S, SES_EINPUT, "%s", err);
  return SES_OK;
}

int bench_session_setup(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  char err[768];
  if (o->out != NULL && strlen(o->out) > SES_OUT_MAX)
    return bench_session_fail(
        S, SES_EOPTS, "the run directory's path is too long (%zu bytes; at most %d): %.80s...",
        strlen(o->out), SES_OUT_MAX, o->out);
  int rc = setup_vehicle(S, err, sizeof err);
  if (rc != SES_OK) return rc;
  if (o->ctrl == SES_CTRL_INPROC && refctl_init(&S->ctl, &o->ctl_cfg) != REFCTL_OK)
    return bench_session_fail(S, SES_EOPTS, "the reference controller's configuration is invalid");
  return setup_core(S, err, sizeof err);
}
