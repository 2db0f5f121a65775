/* The run's devices besides the bus: the bench power supply
 * (instruments.power_supply; the loop's side is rings only) and the Modbus
 * server (bench/MODBUS.md; the operator's writes come in through a ring).
 * Opened before the loop, closed after it; the rest is real-time safe. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run_priv.h"

/* ---- the bench power supply ---- */
static void psu_push(bench_session_t *S, int op, double value) {
  psu_req_t q = {op, value};
  if (bench_ring_push(&S->psu.req, &q) != 0) {
    S->psu_dropped++;
    return;
  }
  if (op == PSU_OP_READ) S->psu_pending++;
}

/* An action, then a reading at once so that its effect shows at the next
 * sample rather than a read period later. */
void bench_session_psu_act(bench_session_t *S, int op, double value) {
  psu_push(S, op, value);
  psu_push(S, PSU_OP_READ, 0.0);
}

/* The board under test is powered while the output is on and (with a
 * board_min_voltage) the voltage measured is not below it.  A simulated
 * board (the reference controller) loses its state when unpowered and
 * boots afresh when the power returns; a real board does so by itself. */
void bench_session_psu_board(bench_session_t *S) {
  bench_rt_t *rt = &S->rt;
  const bench_session_opts_t *o = S->o;
  double vmin = o->scn->psu.board_min;
  int powered = rt->psu_output && (vmin > 0.0 ? rt->psu_v >= vmin : 1);
  if (powered != S->board_off) return; /* no change */
  S->board_off = !powered;
  rt->board_power = powered;
  int32_t mv = isfinite(rt->psu_v) ? (int32_t)lround(rt->psu_v * 1000.0) : 0;
  bench_rt_event(rt, powered ? BENCH_EV_BOARD_ON : BENCH_EV_BOARD_OFF, mv, 0);
  if (!powered) S->board_offs++;
  bench_session_ctl_power(S); /* the simulated board goes down (or boots) at once */
}

/* Results of the supply, and the readings and put-backs that fall due. */
void bench_session_psu_after_step(bench_session_t *S) {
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
  bench_session_psu_board(S);
  double now = rt->state.t;
  for (unsigned i = 0; i < s->n_events; i++) {
    tl_item_t *it = &S->tl[i];
    if (it->restore_at > 0.0 && now >= it->restore_at - 1e-9) {
      it->restore_at = 0.0;
      bench_session_psu_act(S, it->restore_op,
                            isnan(it->restore_value) ? S->psu_vset : it->restore_value);
    }
  }
  if (now >= S->psu_next_read - 1e-9) {
    S->psu_next_read += s->psu.read_period;
    if (S->psu_pending == 0)
      psu_push(S, PSU_OP_READ, 0.0);
    else
      S->psu_skipped++;
  }
}

/* Opens the supply and brings it to the scenario's start, the board's power
 * as read; the link's thread (realtime clock).  Returns 0, or -1 with the
 * error in S->err (the supply closed). */
int bench_session_open_psu(bench_session_t *S, char *err, size_t errlen) {
  const bench_session_opts_t *o = S->o;
  bench_rt_t *rt = &S->rt;
  const scn_psu_t *pc = &o->scn->psu;
  psu_res_t first;
  if (bench_psu_link_open(&S->psu, o->psu_desc ? o->psu_desc : pc->description, pc, &first, err,
                          errlen) != 0) {
    bench_session_fail(S, SES_EINSTRUMENT, "%s", err);
    return -1;
  }
  S->psu_on = 1;
  S->psu_vset = pc->voltage;
  S->psu_next_read = pc->read_period;
  rt->psu_v = first.v;
  rt->psu_a = first.a;
  rt->psu_output = first.out;
  bench_session_psu_board(S);
  if (!o->lockstep && bench_psu_link_start(&S->psu) != 0) {
    bench_session_fail(S, SES_EINSTRUMENT, "power supply: cannot start its thread");
    bench_psu_link_close(&S->psu);
    S->psu_on = 0;
    return -1;
  }
  return 0;
}

/* After the loop (and after the controller has stopped): the board is left
 * unpowered; the last results are counted. */
void bench_session_close_psu(bench_session_t *S) {
  bench_rt_t *rt = &S->rt;
  int prc = bench_psu_link_close(&S->psu);
  psu_res_t r;
  while (bench_ring_pop(&S->psu.res, &r)) {
    if (r.rc != MBIO_PSU_OK) S->psu_errors++;
  }
  if (prc == MBIO_PSU_OK)
    bench_rt_event(rt, BENCH_EV_PSU, PSU_OP_OUTPUT, 0);
  else
    bench_rt_event(rt, BENCH_EV_PSU_ERROR, PSU_OP_OUTPUT, prc);
  S->psu_errors += prc != MBIO_PSU_OK;
}

/* ---- the Modbus server ---- */
/* The faults the operator's coils switch: made before the run, inactive. */
static int mb_add(bench_session_t *S, int coil, int kind, const char *msg, const char *sig,
                  double value, const char *label) {
  bench_fault_t f;
  memset(&f, 0, sizeof f);
  f.kind = kind;
  f.msg = msg ? bench_session_msg_find(msg) : -1;
  f.sig = sig ? bench_session_sig_find(f.msg, sig) : -1;
  f.value = value;
  f.start = 1e30;
  f.end = 2e30;
  snprintf(f.label, sizeof f.label, "%s", label);
  int idx = bench_rt_add_fault(&S->rt, &f);
  if (idx < 0) return -1;
  S->mb_fault[coil][S->mb_nfault[coil]++] = idx;
  return 0;
}

static int mb_setup_faults(bench_session_t *S) {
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
void bench_session_mb_apply(bench_session_t *S, const bench_mbio_cmd_t *c) {
  bench_rt_t *rt = &S->rt;
  double now = rt->state.t;
  int addr = bench_mbio_address(c->is_hreg, c->index);
  bench_rt_event(rt, BENCH_EV_OPERATOR, c->is_hreg ? 1000 + addr : addr, c->raw);
  if (!c->is_hreg) {
    if (c->index == MBIO_COIL_STOP) {
      if (c->value > 0.5) S->op_stop = 1;
      return;
    }
    if (c->index == MBIO_COIL_PAUSE) {
      S->paused = c->value > 0.5; /* the clock holds (bench_session_hold) */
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
  case MBIO_HREG_RPM_LIMIT:
    rt->rpm_limit = c->value;
    break;
  case MBIO_HREG_FAULT_DEPTH_OFFSET:
    for (int k = 0; k < S->mb_nfault[MBIO_COIL_FAULT_DEPTH_OFFSET]; k++)
      rt->faults[S->mb_fault[MBIO_COIL_FAULT_DEPTH_OFFSET][k]].value = c->value;
    break;
  case MBIO_HREG_FAULT_DROP_PERCENT:
    for (int k = 0; k < S->mb_nfault[MBIO_COIL_FAULT_IMU_FRAME_LOSS]; k++)
      rt->faults[S->mb_fault[MBIO_COIL_FAULT_IMU_FRAME_LOSS][k]].value = c->value;
    break;
  default:
    break;
  }
}

/* The holding registers' start values: the run's water. */
static void mb_initial_view(const bench_session_t *S, bench_mbio_view_t *init) {
  const bench_rt_t *rt = &S->rt;
  memset(init, 0, sizeof *init);
  double cn = 0.0, ce = 0.0;
  if (rt->base_env.n_current > 0) {
    cn = rt->base_env.current[0].north;
    ce = rt->base_env.current[0].east;
  }
  init->hreg[MBIO_HREG_CURRENT_SPEED] = hypot(cn, ce);
  init->hreg[MBIO_HREG_CURRENT_DIRECTION] = fmod(atan2(ce, cn) * 180.0 / M_PI + 360.0, 360.0);
  init->hreg[MBIO_HREG_WATER_DENSITY] = rt->base_env.density;
  init->hreg[MBIO_HREG_RPM_LIMIT] = 2500;
  init->hreg[MBIO_HREG_FAULT_DEPTH_OFFSET] = 1.0;
  init->hreg[MBIO_HREG_FAULT_DROP_PERCENT] = 20;
  init->run_active = 1;
}

/* The Modbus server (outside the real-time thread; writes come in through
 * a ring, see bench_session_mb_apply), on TCP and/or RTU.  A server that cannot start
 * is a warning: the run goes on without it. */
void bench_session_open_modbus(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  char err[768] = "";
  if (!o->modbus && !o->mb_rtu[0]) return;
  S->mb_cmds_buf = calloc(SES_MB_CMDS, sizeof(bench_mbio_cmd_t));
  bench_mbio_view_t init;
  mb_initial_view(S, &init);
  if (S->mb_cmds_buf)
    bench_ring_init(&S->mb_cmds, S->mb_cmds_buf, SES_MB_CMDS, sizeof(bench_mbio_cmd_t));
  if (!S->mb_cmds_buf || mb_setup_faults(S) != 0 ||
      bench_mbio_start(&S->mb, o->modbus ? o->mb_host : NULL, o->mb_port, o->mb_clients, o->mb_idle,
                       &S->mb_cmds, &init, err, sizeof err) != 0) {
    bench_session_log(S, "hugbench: warning: %s: the run goes on without Modbus\n",
                      S->mb_cmds_buf ? err : "out of memory");
    S->mb = NULL;
  } else if (o->console && o->modbus) {
    fprintf(o->console, "hugbench: Modbus TCP server on %s:%d (map: bench/MODBUS.md)\n", o->mb_host,
            bench_mbio_port(S->mb));
    fflush(o->console);
  }
  if (S->mb && o->mb_rtu[0]) {
    if (bench_mbio_start_rtu(S->mb, o->mb_rtu, o->mb_rtu_baud, o->mb_rtu_parity, o->mb_rtu_slave,
                             err, sizeof err) != 0) {
      bench_session_log(S, "hugbench: warning: %s: the run goes on without Modbus RTU\n", err);
    } else if (o->console) {
      fprintf(o->console,
              "hugbench: Modbus RTU server on %s (%d 8%c1, slave %d; map: bench/MODBUS.md)\n",
              o->mb_rtu, o->mb_rtu_baud, o->mb_rtu_parity, o->mb_rtu_slave);
      fflush(o->console);
    }
  }
}
