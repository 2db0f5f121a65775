/* bench_rt_init: the core's state at the start of a run (see
 * hug/bench_rt.h); once per run, apart from the step. */
#include <math.h>
#include <string.h>

#include "hug/bench_rt.h"
#include "rt_internal.h"

/* ---- init -------------------------------------------------------------------- */
int bench_rt_init(bench_rt_t *rt, const bench_rt_config_t *cfg, const plant_model_t *model,
                  const plant_sensor_params_t *sp, bench_bus_t bus, double depth, double ballast,
                  double shifter) {
  if (!(cfg->step > 0.0) || !(cfg->control_period >= cfg->step) || !(cfg->hb_timeout > 0.0) ||
      !(cfg->telemetry_period > 0.0))
    return PLANT_EINVAL;
  memset(rt, 0, sizeof *rt);
  rt->cfg = *cfg;
  rt->ctl_steps = (uint64_t)bench_rt_steps_of(cfg->control_period, cfg->step);
  rt->sp = sp;
  rt->bus = bus;
  rt->live = *model;
  rt->model = &rt->live;
  rt->base_env = model->env;
  model = rt->model;
  rt->link_want = 1;
  rt->rpm_limit = 1e9;
  rt->psu_v = rt->psu_a = NAN;
  rt->board_power = 1;
  canio_tx_init(&rt->flood_tx);
  plant_state_init(model, &rt->state, depth, 0.0, 0.0, 0.0, ballast, shifter);
  if (!cfg->start_over_ground) plant_state_with_water(model, &rt->state);
  plant_sensors_init(&rt->sensors, sp, cfg->seed);
  plant_rng_seed(&rt->fault_rng, cfg->seed, 100);
  canio_rx_init(&rt->rx, CANIO_NODE_CONTROLLER);
  canio_tx_init(&rt->tx);
  rt->cmd.ballast_cc = rt->state.ballast * 1e6;
  rt->cmd.shifter_mm = rt->state.shifter * 1e3;
  rt->plant_cmd.ballast = rt->state.ballast;
  rt->plant_cmd.shifter = rt->state.shifter;
  rt->run_state = 1;
  rt->wd_trip_time = -1.0;
  rt->wd_first_trip = -1.0;
  /* "surfaced" is the first GPS fix after a dive (deeper than
   * BENCH_DIVE_DEPTH): a vehicle that starts afloat, or bobs at the
   * surface, has not surfaced */
  rt->dived = rt->state.pos[2] > BENCH_DIVE_DEPTH;
  rt->leak_at = -1.0;
  rt->max_depth = depth;
  rt->energy_start = sp->battery_energy;
  plant_outputs(model, &rt->state, &rt->out);
  return 0;
}
