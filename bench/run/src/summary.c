/* The summary of a run: summary.txt and, unless quiet, the console. */
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/wait.h>
#include <unistd.h>

#include "run_priv.h"

/* " (exit N)": the caller's number for the outcome status (signal sig), or
 * nothing when the caller gives none (o->code). */
static const char *outcome_code(const bench_session_t *S, int status, int sig, char *buf,
                                size_t n) {
  if (!S->o->code) return "";
  snprintf(buf, n, " (exit %d)", S->o->code(status, sig));
  return buf;
}

/* The run and the vehicle's motion: what was run, how far and deep it went,
 * the energy, the controller's last state. */
static void summary_motion(FILE *f, const bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  const bench_rt_t *rt = &S->rt;
  const bench_summary_t *m = &S->w.sum;
  char e1[4 * SCN_TEXT_MAX + 8], e2[2048], code[32];
  const char *vehicle_name = bench_session_escape(e1, sizeof e1, S->v.info.name);
  fprintf(f, "hugbench %s: %s, %s clock, step %.4g s, seed %llu, %s %s\n", o->scn ? "test" : "run",
          vehicle_name, o->lockstep ? "lockstep" : "realtime", o->step, o->seed,
          o->bus == SES_BUS_MEMORY ? "bus" : "interface",
          o->bus == SES_BUS_MEMORY ? "in-process (lockstep)" : o->ifname);
  if (o->scn)
    fprintf(f, "  scenario           %s: %s\n", o->scn->id,
            bench_session_escape(e2, sizeof e2, o->scn->title));
  if (o->command)
    fprintf(f, "  reproduce          %s\n", bench_session_escape(e2, sizeof e2, o->command));
  if (S->ended)
    fprintf(f, "  %-18s error%s: %s\n", S->not_rt ? "RUN NOT REAL TIME" : "RUN ENDED",
            outcome_code(S, S->rc, 0, code, sizeof code),
            bench_session_escape(e2, sizeof e2, S->end_msg));
  if (ses_stopping(S)) {
    int sig = ses_stop_signal(S);
    fprintf(f, "  %-18s by %s at %.1f s of %.1f s: the run was cut short%s\n", "INTERRUPTED",
            sig == SIGINT    ? "SIGINT"
            : sig == SIGTERM ? "SIGTERM"
                             : "a signal",
            rt->state.t, o->duration,
            outcome_code(S, S->rc ? S->rc : SES_EINTR, S->rc ? 0 : sig, code, sizeof code));
  }
  fprintf(f, "  simulated          %.1f s, %llu control cycles", rt->state.t,
          (unsigned long long)rt->counters.cycles);
  if (o->lockstep)
    fprintf(f, " (%llu answered without every command, %llu stale answers dropped)",
            (unsigned long long)rt->counters.cycles_late,
            (unsigned long long)rt->counters.stale_answers);
  fputc('\n', f);
  if (S->ri.loop_wall_s > 0.0)
    fprintf(f, "  wall time          %.2f s of the loop: %.0fx real time\n", S->ri.loop_wall_s,
            rt->state.t / S->ri.loop_wall_s);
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
  fprintf(f, "  controller         mode %d state %d faults 0x%02x%s\n", rt->cmd.mode, rt->cmd.state,
          rt->cmd.faults, rt->watchdog_tripped ? "; WATCHDOG TRIPPED" : "");
}

/* The links: Modbus, the operator's pauses, the watchdog, CAN, what was
 * injected. */
static void summary_links(FILE *f, const bench_session_t *S) {
  const bench_rt_t *rt = &S->rt;
  const canio_rx_stats_t *rs = &rt->rx.stats;
  const canio_sock_stats_t *ss = &S->ss;
  if (S->mb) {
    const bench_mbio_stats_t *ms = &S->mb_stats;
    fprintf(f,
            "  Modbus             %llu client(s) (%llu refused), %llu requests, %llu replies, "
            "%llu writes; exceptions: function %llu, address %llu, value %llu; malformed %llu, "
            "idle timeouts %llu, displaced %llu\n",
            (unsigned long long)ms->clients, (unsigned long long)ms->clients_refused,
            (unsigned long long)ms->requests, (unsigned long long)ms->replies,
            (unsigned long long)ms->writes, (unsigned long long)ms->ex_function,
            (unsigned long long)ms->ex_address, (unsigned long long)ms->ex_value,
            (unsigned long long)ms->malformed, (unsigned long long)ms->timeouts,
            (unsigned long long)ms->displaced);
  }
  if (S->pauses)
    fprintf(f, "  paused             %u time(s) by the operator, %.3f s of wall time\n", S->pauses,
            (double)S->paused_ns / 1e9);
  if (rt->wd_trips > 0)
    fprintf(f,
            "  watchdog           tripped %u time(s), first at %.3f s, %.3f s tripped in all; last "
            "at %.3f s%s (last heartbeat %.3f s)\n",
            rt->wd_trips, rt->wd_first_trip, bench_rt_watchdog_tripped_s(rt), rt->wd_trip_time,
            rt->watchdog_tripped ? ", still tripped at the end" : "", rt->cmd.t_hb);
  fprintf(f,
          "  CAN                tx %llu, rx %llu ok %u (counter jumps %u, %u frame(s) lost before "
          "them); rejected: unknown %u, length %u, rtr %u, fd %u, ext %u, error frames %u, crc %u, "
          "counter stuck %u, range %u; tx errors %llu, tx dropped %llu, rx overflow %llu, netdown "
          "%llu\n",
          (unsigned long long)rt->counters.frames_tx, (unsigned long long)rt->counters.frames_rx,
          rs->ok, rs->counter_jump, rs->frames_lost, rs->unknown_id, rs->wrong_len, rs->rtr, rs->fd,
          rs->ext, rs->error_frames, rs->bad_crc, rs->counter_stuck, rs->out_of_range,
          (unsigned long long)rt->counters.tx_errors, (unsigned long long)ss->tx_dropped,
          (unsigned long long)ss->rx_overflow_drops, (unsigned long long)ss->netdown);
  bench_session_canctl_summary(f, S);
  if (rt->counters.foreign_frames) {
    int k = canio_find(rt->foreign_id);
    fprintf(f,
            "  second sender      %llu frame(s) with the bench's own identifiers received (the "
            "first: %s 0x%03X at %.3f s): another bench or a replay on the bus\n",
            (unsigned long long)rt->counters.foreign_frames, k >= 0 ? canio_messages[k].name : "?",
            (unsigned)rt->foreign_id, rt->foreign_t);
  }
  if (rt->counters.flood_frames || rt->counters.error_frames_sent || rt->counters.env_changes ||
      S->link_errors)
    fprintf(f,
            "  injected           flood frames %llu, error frames %llu, environment changes %llu "
            "(%llu refused), link changes failed %d\n",
            (unsigned long long)rt->counters.flood_frames,
            (unsigned long long)rt->counters.error_frames_sent,
            (unsigned long long)rt->counters.env_changes,
            (unsigned long long)rt->counters.env_errors, S->link_errors);
}

/* The power supply, the controller, the wake latency (real time). */
static void summary_power(FILE *f, const bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  const bench_rt_latency_t *lat = &S->lat;
  char e[1024];
  if (S->psu.psu.desc.name[0]) {
    const bench_psu_counters_t *pc = &S->psu.psu.count;
    fprintf(f,
            "  power supply       %s: %llu requests (%lu failed: %lu timeouts, %lu exceptions, "
            "%lu link errors; %lu reconnects); readings skipped %llu, requests dropped %llu; "
            "board power lost %u time(s), controller booted again %u time(s)\n",
            bench_session_escape(e, sizeof e, S->psu.psu.desc.name),
            (unsigned long long)S->psu.served, pc->failures, pc->timeouts, pc->exceptions,
            pc->link_errors, pc->reconnects, (unsigned long long)S->psu_skipped,
            (unsigned long long)S->psu_dropped, S->board_offs, S->ctl_boots);
    if (S->psu_errors)
      fprintf(f, "  power supply       last error: %s\n",
              bench_session_escape(e, sizeof e, bench_psu_last_error(&S->psu.psu)));
  }
  if (S->ctl_boots && !S->psu.psu.desc.name[0])
    fprintf(f, "  controller         started afresh %u time(s) after a crash\n", S->ctl_boots);
  if (o->ctrl == SES_CTRL_INPROC) {
    const canio_rx_stats_t *cs = refctl_rx_stats(&S->ctl);
    fprintf(f,
            "  reference ctl      in-process: state %s, faults 0x%02x, rx ok %u, bad crc %u, "
            "counter jumps %u, error frames %u; frames dropped while silenced %llu\n",
            refctl_state_name(refctl_state(&S->ctl)), refctl_faults(&S->ctl), cs->ok, cs->bad_crc,
            cs->counter_jump, cs->error_frames, (unsigned long long)S->ctl_dropped);
  }
  if (!o->lockstep && lat->count) {
    char spec[32];
    bench_rt_limits_overruns_str(&o->rt_limits, spec, sizeof spec);
    fprintf(f,
            "  wake latency       min %.1f us, p50 %.1f us, p99 %.1f us, max %.1f us, avg %.1f "
            "us over %llu wake-ups; overruns %llu\n",
            (double)lat->min_ns / 1e3, (double)bench_rt_latency_quantile(lat, 0.5) / 1e3,
            (double)bench_rt_latency_quantile(lat, 0.99) / 1e3, (double)lat->max_ns / 1e3,
            (double)lat->sum_ns / (double)lat->count / 1e3, (unsigned long long)lat->count,
            (unsigned long long)lat->overruns);
    fprintf(
        f,
        "  real time          %s: at most %llu overruns (%s) and no wake-up later than %.3f ms\n",
        S->not_rt ? "NO, the loop fell behind" : "yes",
        (unsigned long long)bench_rt_limits_overruns_allowed(&o->rt_limits, lat->count), spec,
        bench_rt_limits_latency(&o->rt_limits, S->rt.cfg.control_period) * 1e3);
  }
}

/* The record and the checks. */
static void summary_record(FILE *f, const bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  const bench_rt_t *rt = &S->rt;
  const bench_writer_t *w = &S->w;
  const bench_summary_t *m = &w->sum;
  fprintf(f,
          "  record             %s/telemetry.csv (%ld rows), %s/trace.log (%ld frames), "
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
  if (S->writer_waits)
    fprintf(f, "  writer waits       %llu cycle(s) waited for the writer to drain (lockstep)\n",
            (unsigned long long)S->writer_waits);
  if (o->scn) {
    size_t ns;
    const scn_signal_t *sig = bench_scenario_signals(&ns);
    for (unsigned i = 0; i < o->scn->n_checks; i++) {
      const scn_check_t *c = &o->scn->checks[i];
      const scn_verdict_t *v = &S->eval.v[i];
      fprintf(f, "  check %-24s %-13s %s %s [%g, %g], actual %.4g at %.1f s", c->id,
              !v->evaluated ? "NOT EVALUATED"
              : v->pass     ? "pass"
                            : "FAIL",
              c->kind == SCN_CHECK_TIME_BETWEEN ? "time" : sig[c->signal].name,
              c->kind == SCN_CHECK_TIME_BETWEEN ? "s" : sig[c->signal].unit, v->expected_lo,
              v->expected_hi, v->actual, v->when);
      if (v->has_first_out && !v->pass)
        fprintf(f, "; first out of the band at %.1f s (%.6g)", v->first_out_t, v->first_out_value);
      fputc('\n', f);
    }
  }
}

static void print_summary(FILE *f, const bench_session_t *S) {
  summary_motion(f, S);
  summary_links(f, S);
  summary_power(f, S);
  summary_record(f, S);
}

/* summary.txt in the run directory; the console (o->console, if any), with
 * how the controller process ended. */
void bench_session_summary(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  char path[1024], tmp[1100];
  int np = snprintf(path, sizeof path, "%s/summary.txt", o->out);
  int nt = snprintf(tmp, sizeof tmp, "%s/summary.txt.tmp", o->out);
  if (np < 0 || (size_t)np >= sizeof path || nt < 0 || (size_t)nt >= sizeof tmp) {
    bench_session_log(S, "hugbench: %s: the path of summary.txt is too long\n", o->out);
    S->rec_failed = 1;
  } else { /* through a temporary file renamed over it, never through a link */
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0666);
    FILE *sf = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!sf && fd >= 0) close(fd);
    if (sf) print_summary(sf, S);
    int bad = !sf || ferror(sf);
    if (sf && fclose(sf) != 0) bad = 1;
    if (!bad && rename(tmp, path) != 0) bad = 1;
    if (bad) {
      if (fd >= 0) (void)unlink(tmp);
      bench_session_log(S, "hugbench: %s cannot be written\n", path);
      S->rec_failed = 1;
    }
  }
  if (o->console) print_summary(o->console, S);
  if (S->pid > 0 && o->console)
    fprintf(o->console, "  controller process %s (%s %d)\n",
            S->cstop == 0 ? "exited" : (S->cstop == 1 ? "stopped with SIGTERM" : "killed"),
            WIFSIGNALED(S->cstatus) ? "signal" : "status",
            WIFSIGNALED(S->cstatus) ? WTERMSIG(S->cstatus)
            : WIFEXITED(S->cstatus) ? WEXITSTATUS(S->cstatus)
                                    : -1);
}
