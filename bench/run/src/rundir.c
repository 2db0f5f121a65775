/* The run directory besides what the writer streams: the scenario and
 * vehicle files copied, run.json written as incomplete before the run and
 * again at its end, with verdicts.json (record.c writes them). */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "hug/bench_input.h"
#include "hug/bench_yaml.h"
#include "run_priv.h"

const char *bench_session_escape(char *buf, size_t n, const char *s) {
  size_t k = 0, left = s ? strlen(s) : 0;
  for (const unsigned char *p = (const unsigned char *)s; p && *p && k + 8 < n;) {
    size_t u = bench_yaml_utf8_len((const char *)p, left);
    if (*p < 0x20 || *p == 0x7f || u == 0) {
      k += (size_t)snprintf(buf + k, n - k, "\\x%02x", *p);
      u = 1;
    } else if (u == 2 && *p == 0xc2 && p[1] <= 0x9f) { /* a C1 control */
      k += (size_t)snprintf(buf + k, n - k, "\\u%04x", p[1]);
    } else if (*p == '\\') {
      k += (size_t)snprintf(buf + k, n - k, "\\\\");
    } else {
      memcpy(buf + k, p, u);
      k += u;
    }
    p += u;
    left -= u;
  }
  if (n > 0) buf[k < n ? k : n - 1] = '\0';
  return buf;
}

/* The message of bench_session_lock_dir() (err may be NULL). */
static void lock_err(char *err, size_t errlen, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void lock_err(char *err, size_t errlen, const char *fmt, ...) {
  if (!err || !errlen) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, errlen, fmt, ap);
  va_end(ap);
}

int bench_session_lock_dir(const char *dir, char *err, size_t errlen) {
  char path[4200];
  int w = snprintf(path, sizeof path, "%s/" SES_LOCK_FILE, dir);
  if (w < 0 || (size_t)w >= sizeof path) {
    lock_err(err, errlen, "%s: the path is too long to lock", dir);
    return -1;
  }
  int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (fd < 0) {
    lock_err(err, errlen, "%s: cannot create: %s", path, strerror(errno));
    return -1;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    int e = errno;
    char who[32] = "";
    ssize_t n = pread(fd, who, sizeof who - 1, 0);
    who[n > 0 ? n : 0] = '\0';
    who[strcspn(who, "\n")] = '\0';
    close(fd);
    if (e == EWOULDBLOCK)
      lock_err(err, errlen,
               "%s is in use by another hugbench (pid %s; %s is locked): refusing to write "
               "into it; give another --out",
               dir, who[0] ? who : "?", path);
    else
      lock_err(err, errlen, "%s: cannot lock: %s", path, strerror(e));
    return e == EWOULDBLOCK ? -2 : -1;
  }
  char pid[32];
  int k = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
  if (ftruncate(fd, 0) != 0 || pwrite(fd, pid, (size_t)k, 0) != k) { /* the pid is a courtesy */
  }
  return fd;
}

/* the largest input file copied into a run directory (a vehicle or a
 * scenario: their loaders accept far less) */
#define RUNDIR_COPY_MAX (64LL << 20)

/* Copies the input file from to dir/name.  The input may already be that
 * file (a vehicle given as OUT/vehicle.yaml, a link to it): then it stays as
 * it is.  Otherwise the copy is written to a temporary file beside it and
 * renamed over dir/name, so that no open for writing ever truncates an
 * input (a hard link to it included).  The input is opened as every input
 * is (hug/bench_input.h: no FIFO, no device). */
static int copy_file(const char *from, const char *dir, const char *name) {
  char path[4200], tmp[4300], why[128];
  struct stat src, dst;
  int pw = snprintf(path, sizeof path, "%s/%s", dir, name), out, in;
  if (pw < 0 || (size_t)pw >= sizeof path ||
      snprintf(tmp, sizeof tmp, "%s/.%s.XXXXXX", dir, name) >= (int)sizeof tmp)
    return -1;
  if ((in = bench_input_open(from, RUNDIR_COPY_MAX, &src, why, sizeof why)) < 0) return -1;
  if (stat(path, &dst) == 0 && dst.st_dev == src.st_dev && dst.st_ino == src.st_ino) {
    close(in);
    return 0;
  }
  out = mkostemp(tmp, O_CLOEXEC);
  if (out < 0) {
    close(in);
    return -1;
  }
  char buf[8192];
  ssize_t n;
  int rc = 0;
  while ((n = read(in, buf, sizeof buf)) != 0) {
    if (n < 0) {
      if (errno == EINTR) continue;
      rc = -1;
      break;
    }
    for (ssize_t w = 0; w < n && rc == 0;) {
      ssize_t k = write(out, buf + w, (size_t)(n - w));
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0)
        rc = -1;
      else
        w += k;
    }
    if (rc != 0) break;
  }
  close(in);
  if (fchmod(out, 0644) != 0) rc = -1;
  if (close(out) != 0) rc = -1;
  if (rc == 0 && rename(tmp, path) != 0) rc = -1;
  if (rc != 0) (void)unlink(tmp);
  return rc;
}

/* The scenario file as copied into the run directory, and its hash (0: it
 * cannot be read back). */
static unsigned long long copy_scenario(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  unsigned long long scn_hash = 0;
  if (copy_file(o->scn_path, o->out, "scenario.yaml") != 0)
    bench_session_log(S, "hugbench: warning: %s/scenario.yaml cannot be written\n", o->out);
  char p[4200];
  int w = snprintf(p, sizeof p, "%s/scenario.yaml", o->out);
  FILE *sf = w > 0 && (size_t)w < sizeof p ? bench_input_fopen(p, 0, NULL, NULL, 0) : NULL;
  if (sf) {
    size_t n = fread(S->scn_buf, 1, sizeof S->scn_buf, sf);
    fclose(sf);
    scn_hash = bench_vehicle_fnv1a64(S->scn_buf, n);
  }
  return scn_hash;
}

/* Before the controller starts: the copies, and run.json as incomplete (a
 * run that dies leaves it so). */
void bench_session_record_start(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  unsigned long long scn_hash = o->scn_path ? copy_scenario(S) : 0;
  if (copy_file(o->vehicle, o->out, "vehicle.yaml") != 0)
    bench_session_log(S, "hugbench: warning: %s/vehicle.yaml cannot be written\n", o->out);
  if (o->water_path && copy_file(o->water_path, o->out, "water.csv") != 0)
    bench_session_log(S, "hugbench: warning: %s/water.csv cannot be written\n", o->out);
  S->ri = (bench_record_info_t){.water_path = o->water_path,
                                .surface_density = S->v.model.env.density,
                                .dir = o->out,
                                .clock = o->lockstep ? "lockstep" : "realtime",
                                .trace_clock = bench_session_trace_sim(o) ? "sim" : "wall",
                                .ifname = o->bus == SES_BUS_MEMORY ? "in-process" : o->ifname,
                                .scenario_id = o->scenario_id,
                                .scenario_title = o->scenario_title,
                                .seed = o->seed,
                                .vehicle = &S->v.info,
                                .step = o->step,
                                .duration = o->duration,
                                .scn = o->scn,
                                .scn_path = o->scn_path,
                                .command = o->command,
                                .sets = o->sets,
                                .n_sets = o->n_sets,
                                .scn_hash = scn_hash,
                                .start_utc = (long long)time(NULL),
                                .rt_limits = o->lockstep ? NULL : &o->rt_limits,
                                .control_period = S->rt.cfg.control_period};
  if (bench_record_run_json(&S->ri, NULL, NULL, 0) != 0)
    bench_session_log(S, "hugbench: warning: %s/run.json cannot be written\n", o->out);
}

/* After the run (the writer stopped): the verdict, run.json complete (or
 * not: stopped, or write errors) and verdicts.json. */
void bench_session_record_end(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  const bench_writer_t *w = &S->w;
  int run_ok = S->rc == 0 && w->sum.write_errors == 0 && !ses_stopping(S);
  if (w->sum.write_errors) { /* the run went on; the record stops where the writes failed */
    snprintf(S->rec_err, sizeof S->rec_err,
             "%s: writing failed at %.3f s of simulated time (%s); %ld write(s) failed in all",
             w->error_file, w->error_t, w->error_text, w->sum.write_errors);
    S->ri.record_error = S->rec_err;
    bench_session_log(S, "hugbench: %s/%s\n", o->out, S->rec_err);
    S->rec_failed = 1;
  }
  if (o->bus == SES_BUS_SOCKETCAN) {
    S->ri.can_start = &S->can_start;
    S->ri.can_end = &S->can_end;
    S->ri.can_set = S->can_set;
    S->ri.can_sock = &S->ss;
  }
  if (!S->end_reason && ses_stopping(S)) { /* interrupted: the record says by what, and when */
    int sig = ses_stop_signal(S);
    S->end_reason = "interrupted";
    snprintf(S->end_msg, sizeof S->end_msg, "interrupted by %s at %.1f s of %.1f s",
             sig == SIGINT    ? "SIGINT"
             : sig == SIGTERM ? "SIGTERM"
                              : "a signal",
             S->rt.state.t, o->duration);
  }
  if (S->end_reason) { /* the run ended early: the record is whole and says why */
    S->ri.end_reason = S->end_reason;
    S->ri.end_message = S->end_msg;
  }
  int not_eval = 0;
  for (unsigned i = 0; o->scn && i < o->scn->n_checks; i++)
    not_eval += !S->eval.v[i].evaluated;
  S->verdict = !run_ok || not_eval ? 2 : S->failed ? 1 : 0;
  if (bench_record_run_json(&S->ri, &S->rt, &S->lat,
                            !ses_stopping(S) && w->sum.write_errors == 0) != 0 ||
      (o->scn ? bench_record_verdicts(&S->ri, o->scn, S->eval.v, S->verdict)
              : bench_record_verdicts_none(&S->ri, run_ok)) != 0) {
    bench_session_log(S, "hugbench: %s/run.json or verdicts.json cannot be written\n", o->out);
    S->rec_failed = 1;
  }
}
