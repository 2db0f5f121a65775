/* The CAN controller behind the run's interface (hug/canio_ctl.h), outside
 * the real-time loop: read (and, with --bitrate, set or checked) when the
 * bus opens, read again when the run ends; the live feed reads it between
 * (live.c, its own thread).  On a virtual interface (vcan) bitrate, state
 * and error counters do not apply, and the record says so. */
#include <stdio.h>
#include <string.h>

#include "run_priv.h"

int bench_session_canctl_open(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  char err[512];
  memset(&S->can_start, 0, sizeof S->can_start);
  memset(&S->can_end, 0, sizeof S->can_end);
  S->can_set = 0;
  if (canio_ctl_read(o->ifname, &S->can_start, err, sizeof err) != 0) {
    memset(&S->can_start, 0, sizeof S->can_start);
    if (!o->bitrate) return SES_OK; /* opening the socket names what is wrong */
    return bench_session_fail(S, SES_ECAN, "--bitrate: %s", err);
  }
  switch (S->can_start.kind) {
  case CANIO_CTL_CONTROLLER:
    if (o->bitrate) {
      if (canio_ctl_configure(o->ifname, o->bitrate, o->restart_ms, &S->can_set, err, sizeof err) !=
          0)
        return bench_session_fail(S, SES_ECAN, "--bitrate: %s", err);
      if (S->can_set) {
        bench_session_log(S,
                          "hugbench: %s: bitrate %u bit/s, restart-ms %u set (it was %u bit/s, "
                          "restart-ms %u)\n",
                          o->ifname, (unsigned)o->bitrate, (unsigned)o->restart_ms,
                          (unsigned)S->can_start.bitrate, (unsigned)S->can_start.restart_ms);
        canio_ctl_read(o->ifname, &S->can_start, err, sizeof err);
      }
    } else if (S->can_start.have_bitrate &&
               canio_bitrate_check(S->can_start.bitrate, err, sizeof err) != 0) {
      bench_session_log(S, "hugbench: warning: %s runs at %s (--bitrate 500k sets it)\n", o->ifname,
                        err);
    }
    break;
  case CANIO_CTL_UNKNOWN:
    if (o->bitrate)
      return bench_session_fail(
          S, SES_ECAN,
          "--bitrate: %s (link kind '%s') is not a CAN controller of the kernel's "
          "can-dev: the bench can neither set nor read its bitrate; set it by hand "
          "and run without --bitrate",
          o->ifname, S->can_start.link_kind);
    break;
  case CANIO_CTL_VIRTUAL:
  case CANIO_CTL_NONE:
    break;
  }
  return SES_OK;
}

void bench_session_canctl_end(bench_session_t *S) {
  char err[512];
  if (S->can_start.kind != CANIO_CTL_CONTROLLER) return;
  if (canio_ctl_read(S->o->ifname, &S->can_end, err, sizeof err) != 0)
    memset(&S->can_end, 0, sizeof S->can_end);
}

/* The summary's line(s). */
void bench_session_canctl_summary(FILE *f, const bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  const canio_ctl_info_t *a = &S->can_start, *b = &S->can_end;
  if (o->bus != SES_BUS_SOCKETCAN) return;
  switch (a->kind) {
  case CANIO_CTL_NONE:
    fprintf(f, "  CAN controller     %s: not read\n", o->ifname);
    return;
  case CANIO_CTL_VIRTUAL:
    fprintf(f,
            "  CAN controller     %s is virtual (%s): bitrate, state and error counters do not "
            "apply%s\n",
            o->ifname, a->link_kind, o->bitrate ? " (--bitrate checked against hug.dbc only)" : "");
    return;
  case CANIO_CTL_UNKNOWN:
    fprintf(f,
            "  CAN controller     %s (link kind '%s') is not a can-dev controller: bitrate, "
            "state and error counters unknown\n",
            o->ifname, a->link_kind);
    return;
  case CANIO_CTL_CONTROLLER:
    break;
  }
  const canio_ctl_info_t *e = b->kind == CANIO_CTL_CONTROLLER ? b : a;
  fprintf(f, "  CAN controller     %s: ", o->ifname);
  if (a->have_bitrate)
    fprintf(f, "%u bit/s, restart-ms %u (%s)", (unsigned)a->bitrate, (unsigned)a->restart_ms,
            S->can_set   ? "set by --bitrate"
            : o->bitrate ? "checked"
                         : "as found");
  else
    fprintf(f, "bitrate unknown");
  fprintf(f, "; state %s at the start, %s at the end",
          a->have_state ? canio_ctl_state_name(a->state) : "unknown",
          e->have_state ? canio_ctl_state_name(e->state) : "unknown");
  if (e->have_berr)
    fprintf(f, "; error counters tx %u rx %u", (unsigned)e->tx_errors, (unsigned)e->rx_errors);
  if (e->have_stats)
    fprintf(f,
            "; during the run: bus errors %lld, error-warning %lld, error-passive %lld, bus-off "
            "%lld, restarts %lld, arbitration lost %lld",
            (long long)e->bus_errors - (a->have_stats ? (long long)a->bus_errors : 0),
            (long long)e->error_warning - (a->have_stats ? (long long)a->error_warning : 0),
            (long long)e->error_passive - (a->have_stats ? (long long)a->error_passive : 0),
            (long long)e->bus_off - (a->have_stats ? (long long)a->bus_off : 0),
            (long long)e->restarts - (a->have_stats ? (long long)a->restarts : 0),
            (long long)e->arbitration_lost - (a->have_stats ? (long long)a->arbitration_lost : 0));
  fputc('\n', f);
}
