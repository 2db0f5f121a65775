/* hugbench test / suite: the scenarios loaded and checked, run as jobs of
 * the pool (bench_pool.h), their verdict lines and their reports. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "test_cmd.h"

/* A job's SIGINT and SIGTERM: its run stops, says interrupted. */
static void child_signal(int sig) {
  cli_request_stop(sig);
}

static const char *sig_name(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal";
}

/* mkdir -p. */
static int mkdir_p(const char *dir) {
  char p[PATH_MAX];
  size_t l = strlen(dir);
  if (l >= sizeof p) {
    errno = ENAMETOOLONG;
    return -1;
  }
  memcpy(p, dir, l + 1);
  for (char *c = p + 1; *c; c++)
    if (*c == '/') {
      *c = '\0';
      if (mkdir(p, 0777) != 0 && errno != EEXIST) return -1;
      *c = '/';
    }
  return mkdir(p, 0777) != 0 && errno != EEXIST ? -1 : 0;
}

/* The `[done/n done] ID pct (t/duration s) ...` line of the running jobs. */
static void show_progress(const test_cmd_t *t, const bench_pool_t *p) {
  char buf[1024];
  int k = snprintf(buf, sizeof buf, "[%d/%d done]", (int)p->done, (int)p->n);
  for (unsigned i = 0; i < p->n && k < (int)sizeof buf - 80; i++)
    if (p->job[i].state == BENCH_POOL_RUNNING)
      k += snprintf(buf + k, sizeof buf - (size_t)k, " %s %3.0f%% (%.0f/%.0f s)", t->jobs[i].s.id,
                    100.0 * p->job[i].at / t->jobs[i].duration, p->job[i].at, t->jobs[i].duration);
  if (t->tty)
    printf("\r\033[K%s", buf);
  else
    printf("%s\n", buf);
  fflush(stdout);
}

/* A job, in its child: the scenario run on its slot's interface and port. */
static int run_child(void *ctx, const bench_pool_child_t *ch, unsigned i) {
  test_cmd_t *t = ctx;
  job_t *j = &t->jobs[i];
  const char *ifname = t->nif ? t->ifs[ch->slot] : NULL;
  bench_pool_child_t me = *ch;
  signal(SIGPIPE, SIG_IGN);
  bench_session_opts_t *o = &t->o;
  char err[768];
  memset(o, 0, sizeof *o);
  if (bench_session_opts_from_scenario(o, &j->s, j->path, j->dir, ifname, err, sizeof err) != 0) {
    fprintf(stderr, "hugbench: %s\n", err);
    return BENCH_EXIT_INPUT;
  }
  o->dds = t->dds.dds;
  o->dds_opts = t->dds.dds_opts;
  o->dds_rate = t->dds.dds_rate;
  o->modbus = t->dds.modbus; /* and Modbus (one server per scenario: with -j N, N ports) */
  memcpy(o->mb_host, t->dds.mb_host, sizeof o->mb_host);
  /* each job slot its own port: PORT, PORT + 1, ... (port 0: any free one) */
  o->mb_port = t->dds.mb_port > 0 ? t->dds.mb_port + (ch->slot > 0 ? ch->slot : 0) : 0;
  memcpy(o->mb_rtu, t->dds.mb_rtu, sizeof o->mb_rtu);
  o->mb_rtu_baud = t->dds.mb_rtu_baud;
  o->mb_rtu_parity = t->dds.mb_rtu_parity;
  o->mb_rtu_slave = t->dds.mb_rtu_slave;
  o->mb_clients = t->dds.mb_clients;
  o->mb_idle = t->dds.mb_idle;
  o->max_pause = t->dds.max_pause;
  o->psu_desc = t->dds.psu_desc;
  o->trace_clock = t->dds.trace_clock;
  o->lockstep_timeout = t->dds.lockstep_timeout;
  if (t->rt_overruns_set) {
    o->rt_limits.overruns = t->dds.rt_limits.overruns;
    o->rt_limits.percent = t->dds.rt_limits.percent;
  }
  if (t->rt_latency_set) o->rt_limits.max_latency = t->dds.rt_limits.max_latency;
  if (j->veh) { /* the vehicle as --set edited it: the file the run reads and keeps */
    cli_out_t vo;
    FILE *vf = mkdir_p(j->dir) == 0 ? cli_out_open("hugbench", &vo, j->vehicle, 0) : NULL;
    if (vf == NULL ||
        cli_out_close("hugbench", &vo, fwrite(j->veh, 1, j->veh_len, vf) == j->veh_len) != 0) {
      if (vf == NULL) fprintf(stderr, "hugbench: %s: cannot create: %s\n", j->dir, strerror(errno));
      return BENCH_EXIT_OUTPUT;
    }
    o->vehicle = j->vehicle;
  }
  o->command = j->command;
  o->sets = t->set.arg;
  o->n_sets = t->set.n;
  o->bitrate = t->dds.bitrate; /* --bitrate: the interfaces of --if */
  o->restart_ms = t->dds.restart_ms;
  o->progress = bench_pool_progress;
  o->progress_ctx = &me;
  bench_session_result_t r;
  int rc = cli_run(o, &r);
  bench_pool_progress(&me, r.simulated, o->duration);
  return rc;
}

/* word as one shell word (the quoting a campaign's reproduce commands share). */
#define shell_word bench_campaign_shell_word

/* A loader's message without its FILE:LINE:COL (that of the edited document). */
static const char *without_pos(const char *msg) {
  const char *f = strstr(msg, "field '"), *g;
  while (f && (g = strstr(f + 1, "field '")) != NULL)
    f = g; /* the innermost (the vehicle's) */
  return f ? f : msg;
}

/* Two --set (or --seed and --set seed) of one field: only the last would
 * be applied, and the record would list both.  SCN_OK, or SCN_ESCHEMA with
 * both spellings printed. */
static int check_same_fields(const test_cmd_t *t, const bench_set_t *st, const char *path) {
  scn_key_info_t *in = calloc((size_t)t->set.n + 1, sizeof *in);
  char err[1024], a[3 * SCN_SET_VALUE_MAX], b[3 * sizeof err];
  int rc = in != NULL ? SCN_OK : SCN_ENOMEM, n = 0;
  if (rc == SCN_OK && (t->set.have_seed || t->set.repeat > 1))
    rc = bench_set_key(st, "seed", &in[n++], err, sizeof err);
  for (int k = 0; rc == SCN_OK && k < t->set.n; k++, n++) {
    rc = bench_set_key(st, t->set.key[k], &in[n], err, sizeof err);
    if (rc != SCN_OK) {
      fprintf(stderr, "hugbench: --set %s: %s: %s\n",
              bench_session_escape(a, sizeof a, t->set.arg[k]), path,
              bench_session_escape(b, sizeof b, err));
      break;
    }
    for (int q = 0; q < n; q++) {
      if (!bench_set_same_field(in[q].canon, in[n].canon)) continue;
      int seed = q == 0 && (t->set.have_seed || t->set.repeat > 1);
      fprintf(stderr, "hugbench: --set %s and %s%s set the same field ('%s'): give one\n",
              bench_session_escape(a, sizeof a, t->set.arg[k]), seed ? "--seed" : "--set ",
              seed ? ""
                   : bench_session_escape(b, sizeof b,
                                          t->set.arg[q - (t->set.have_seed || t->set.repeat > 1)]),
              in[n].canon);
      rc = SCN_ESCHEMA;
      break;
    }
  }
  free(in);
  return rc;
}

/* Loads one scenario with --seed and --set applied (the r-th repeat: seed
 * + r).  0, or -1 with the error printed. */
static int load_job(const test_cmd_t *t, job_t *j, int r) {
  char err[1024], v[32];
  bench_set_t *st = NULL;
  int rc = bench_set_open(j->path, &st, err, sizeof err);
  if (rc != SCN_OK) {
    fprintf(stderr, "hugbench: %s\n", err);
    return -1;
  }
  rc = bench_set_load(st, &j->s, err, sizeof err);
  long long seed = t->set.have_seed ? t->set.seed : j->s.has_seed ? j->s.seed : 1;
  if (rc == SCN_OK && (t->set.have_seed || t->set.repeat > 1)) {
    snprintf(v, sizeof v, "%lld", seed + r);
    rc = bench_set_apply(st, "seed", v, err, sizeof err);
    if (rc == SCN_OK) rc = bench_set_load(st, &j->s, err, sizeof err);
    if (rc != SCN_OK) fprintf(stderr, "hugbench: --seed %lld: %s: %s\n", seed + r, j->path, err);
  }
  if (rc == SCN_OK) rc = check_same_fields(t, st, j->path);
  for (int k = 0; rc == SCN_OK && k < t->set.n; k++) {
    rc = bench_set_apply(st, t->set.key[k], t->set.value[k], err, sizeof err);
    if (rc == SCN_OK) rc = bench_set_load(st, &j->s, err, sizeof err);
    if (rc != SCN_OK) {
      char a[3 * SCN_SET_VALUE_MAX], e[3 * sizeof err];
      fprintf(stderr, "hugbench: --set %s: %s: %s\n",
              bench_session_escape(a, sizeof a, t->set.arg[k]), j->path,
              bench_session_escape(e, sizeof e, without_pos(err)));
      rc = SCN_ESCHEMA;
    }
  }
  if (rc == SCN_OK) {
    size_t len;
    const char *vt = bench_set_vehicle_text(st, &len);
    if (vt && (j->veh = malloc(len)) != NULL) {
      memcpy(j->veh, vt, len);
      j->veh_len = len;
    }
    if (!j->s.has_seed) j->s.seed = 1;
    snprintf(v, sizeof v, "%lld", j->s.has_seed ? j->s.seed : 1);
    j->command[0] = '\0';
    int cut = shell_word(j->command, sizeof j->command, "hugbench") |
              shell_word(j->command, sizeof j->command, "test") |
              shell_word(j->command, sizeof j->command, j->path) |
              shell_word(j->command, sizeof j->command, "--seed") |
              shell_word(j->command, sizeof j->command, v);
    for (int k = 0; k < t->set.n; k++)
      cut |= shell_word(j->command, sizeof j->command, "--set") |
             shell_word(j->command, sizeof j->command, t->set.arg[k]);
    if (cut) { /* the record's reproduce line is never a cut command */
      fprintf(stderr,
              "hugbench: %s: the command that reproduces the run is longer than %zu bytes\n",
              j->path, sizeof j->command - 1);
      rc = SCN_ESCHEMA;
    }
  }
  bench_set_close(st);
  return rc == SCN_OK ? 0 : -1;
}

/* Loads and checks every scenario (and --psu) before anything starts.
 * Returns 0, or 1 when one is bad (each printed). */
static int load_all(test_cmd_t *t, char **paths, int n, const char *out, char **ifs, int nif,
                    int jobs) {
  char err[1024];
  int bad = 0;
  for (int i = 0; i < n; i++) {
    job_t *j = &t->jobs[i];
    memset(j, 0, sizeof *j);
    snprintf(j->path, sizeof j->path, "%s", paths[i]);
    if (load_job(t, j, i % t->set.repeat) != 0) {
      bad = 1;
      continue;
    }
    for (int k = 0; k < i && t->set.repeat == 1; k++)
      if (!strcmp(t->jobs[k].s.id, j->s.id)) {
        fprintf(stderr, "hugbench: %s: id '%s' is also the id of %s\n", paths[i], j->s.id,
                t->jobs[k].path);
        bad = 1;
      }
    int w = t->set.repeat > 1
                ? snprintf(j->dir, sizeof j->dir, "%s/%s-seed%lld", out, j->s.id, j->s.seed)
                : snprintf(j->dir, sizeof j->dir, "%s/%s", out, j->s.id);
    if (w < 0 || (size_t)w >= sizeof j->dir ||
        rpt_path_join(j->vehicle, sizeof j->vehicle, j->dir, "vehicle.yaml") != 0) {
      fprintf(stderr, "hugbench: %s: the run directory's path (under %s) is too long\n", paths[i],
              out);
      bad = 1;
      continue;
    }
    j->duration = j->s.duration;
    if (bench_session_opts_from_scenario(&t->o, &j->s, j->path, j->dir, nif ? ifs[0] : NULL, err,
                                         sizeof err) != 0) {
      fprintf(stderr, "hugbench: %s\n", err);
      bad = 1;
      continue;
    }
    if (cli_validate(&t->o) != 0) bad = 1;
    if (j->s.psu.present && jobs > 1)
      for (int k = 0; k < i; k++)
        if (t->jobs[k].s.psu.present) {
          fprintf(stderr,
                  "hugbench: %s and %s both drive the bench power supply: with -j %d they would "
                  "share it; run them with -j 1\n",
                  t->jobs[k].path, paths[i], jobs);
          bad = 1;
          break;
        }
  }
  if (t->dds.psu_desc) {
    bench_psu_desc_t d;
    if (bench_psu_desc_load(t->dds.psu_desc, &d, err, sizeof err) != MBIO_PSU_OK) {
      fprintf(stderr, "hugbench: --psu: %s\n", err);
      bad = 1;
    }
  }
  return bad;
}

/* The checks of a run that failed or could not be decided, a line each
 * under its verdict line: name, what was expected, what was seen, when it
 * first left the band.  Text from files is escaped. */
static void failed_checks(const rpt_run_t *r, char *out, size_t cap) {
  size_t k = 0;
  out[0] = '\0';
  for (size_t i = 0; i < r->n_checks && k + 1 < cap; i++) {
    const rpt_check_t *c = &r->checks[i];
    if (c->verdict == RPT_PASS) continue;
    char id[200], ex[200], ac[200], when[96] = "";
    if (c->has_first)
      snprintf(when, sizeof when, ", first out of the band at t = %.3f s (%g)", c->first_t_s,
               c->first_value);
    else if (c->has_t)
      snprintf(when, sizeof when, " at t = %.3f s", c->t_s);
    int w =
        snprintf(out + k, cap - k, "         %s %s: expected %s, actual %s%s\n",
                 c->verdict == RPT_FAIL ? "failed" : "not decided",
                 bench_session_escape(id, sizeof id, c->id),
                 bench_session_escape(ex, sizeof ex, c->expected),
                 c->actual[0] ? bench_session_escape(ac, sizeof ac, c->actual) : "(none)", when);
    if (w < 0 || (size_t)w >= cap - k) {
      snprintf(out + k, cap - k, "         ...\n");
      break;
    }
    k += (size_t)w;
  }
}
/* A job ended (or could not start): its verdict line, and its failed checks. */
static int job_ended(void *ctx, bench_pool_t *p, unsigned i) {
  test_cmd_t *t = ctx;
  job_t *j = &t->jobs[i];
  const bench_pool_job_t *pj = &p->job[i];
  char err[1024];
  if (pj->state == BENCH_POOL_FAILED) {
    fprintf(stderr, "hugbench: cannot start %s: %s\n", j->s.id, strerror(pj->error));
    j->status = BENCH_EXIT_FAIL;
    return 0;
  }
  j->status = WIFEXITED(pj->status) ? WEXITSTATUS(pj->status) : 128 + WTERMSIG(pj->status);
  char bmsg[1400] = "";
  int brc = t->baseline && j->status == 0
                ? cli_baseline_check(j->dir, t->baseline, j->s.id, bmsg, sizeof bmsg)
                : 0;
  if (brc == BENCH_EXIT_OUTPUT) j->status = brc;
  rpt_run_t r;
  j->verdict = 2;
  char reason[600] = "", failed[2048] = "";
  int no_checks = 0;
  if (rpt_load_run(j->dir, &r, err, sizeof err) == 0) {
    j->as_expected = rpt_run_outcome(&r) == RPT_PASS;
    j->verdict = r.verdict == RPT_PASS ? 0 : r.verdict == RPT_FAIL ? 1 : 2;
    char e[560];
    if (r.end_reason && r.end_reason[0])
      snprintf(reason, sizeof reason, ": %s", bench_session_escape(e, sizeof e, r.end_reason));
    no_checks = r.n_checks == 0;
    failed_checks(&r, failed, sizeof failed);
    rpt_free_run(&r);
  }
  if (j->status != 0 || brc != 0) j->as_expected = 0;
  if (t->tty) printf("\r\033[K");
  printf("%-8s %-28s verdict %-5s (expected %s)%s, %.0f s simulated in %.1f s%s%s%s\n",
         j->as_expected ? "OK" : "NOT OK", j->s.id,
         j->verdict == 0   ? "pass"
         : j->verdict == 1 ? "fail"
                           : "error",
         j->s.expect == SCN_EXPECT_FAIL ? "fail" : "pass", no_checks ? ", NO CHECKS" : "", pj->at,
         pj->wall, j->status ? " (the run itself failed" : "", j->status ? reason : "",
         j->status ? ")" : "");
  if (!j->as_expected) fputs(failed, stdout);
  if (bmsg[0]) printf("         baseline: %s\n", bmsg);
  fflush(stdout);
  return 0;
}

/* After each wait: the progress line, every 250 ms on a terminal, else
 * every 10 s. */
static void job_tick(void *ctx, bench_pool_t *p, double now) {
  test_cmd_t *t = ctx;
  if (t->quiet || p->running == 0 || now < t->next_show) return;
  t->next_show = now + (t->tty ? 0.25 : 10.0);
  show_progress(t, p);
}

/* Runs every job to its end, `jobs` at a time, with progress.  Once the
 * runner is interrupted, the signal goes on to the running scenarios (a
 * SIGTERM to the runner alone, as a CI timeout sends, must end them too);
 * the ones not started are not run (status -1). */
static void run_jobs(test_cmd_t *t, int n, int jobs) {
  bench_pool_cfg_t cfg = {.jobs = jobs,
                          .tick_ms = 200,
                          .child_signal = child_signal,
                          .child = run_child,
                          .ended = job_ended,
                          .tick = job_tick,
                          .ctx = t};
  bench_pool_t pool;
  t->next_show = 0;
  if (bench_pool_init(&pool, &cfg, t->pool, (unsigned)n) == BENCH_POOL_OK) bench_pool_run(&pool);
  for (int i = 0; i < n; i++)
    if (t->pool[i].state == BENCH_POOL_NOT_RUN || t->pool[i].state == BENCH_POOL_WAITING)
      t->jobs[i].status = -1;
  if (t->tty) printf("\r\033[K");
}

/* The JUnit and HTML report of every run that left a record, and the exit
 * status of them all. */
static int report_all(const test_cmd_t *t, int n, const char *out, const char *junit,
                      const char *html, double t_start) {
  int sig = bench_pool_caught();
  char err[1024];
  rpt_run_t *runs = calloc(n > 0 ? (size_t)n : 1u, sizeof *runs);
  int nr = 0, ok = 0, rc = BENCH_EXIT_OK;
  for (int i = 0; runs && i < n; i++) {
    const job_t *j = &t->jobs[i];
    ok += j->as_expected;
    char why[1200];
    if (j->status >= 0 && rpt_load_run(j->dir, &runs[nr], err, sizeof err) == 0) {
      nr++;
      continue;
    }
    /* never started, or left no record: in the reports as not run, with why */
    if (j->status < 0)
      snprintf(why, sizeof why, "the suite was interrupted by %s before it started", sig_name(sig));
    else
      snprintf(why, sizeof why, "its run (exit %d) left no record: %s", j->status, err);
    if (j->status < 0) printf("%-8s %-28s (%s)\n", "NOT RUN", j->s.id, why);
    if (rpt_not_run(j->dir, j->s.id, j->s.title, why, &runs[nr]) == 0) nr++;
  }
  char jp[PATH_MAX], hp[PATH_MAX];
  rc = cli_write_reports("hugbench", runs, (size_t)nr, out, junit, html, jp, hp, sizeof jp);
  for (int i = 0; i < nr; i++)
    rpt_free_run(&runs[i]);
  free(runs);
  printf("hugbench: %d of %d scenario(s) as expected in %.1f s%s\n", ok, n,
         bench_pool_now() - t_start, sig ? " (interrupted)" : "");
  printf("  JUnit   %s\n  HTML    %s\n", jp, hp);
  if (rc) return rc;
  if (sig) return BENCH_EXIT_SIGNAL + sig;
  for (int i = 0; i < n; i++)
    if (t->jobs[i].status == BENCH_EXIT_OUTPUT) return BENCH_EXIT_OUTPUT; /* a record incomplete */
  for (int i = 0; i < n; i++)
    if (t->jobs[i].status == BENCH_EXIT_CAN) return BENCH_EXIT_CAN;
  for (int i = 0; i < n; i++)
    if (t->jobs[i].status == BENCH_EXIT_INSTRUMENT) return BENCH_EXIT_INSTRUMENT;
  for (int i = 0; i < n; i++)
    if (t->jobs[i].status == BENCH_EXIT_CONTROLLER) return BENCH_EXIT_CONTROLLER;
  for (int i = 0; i < n; i++)
    if (t->jobs[i].status == BENCH_EXIT_REALTIME) return BENCH_EXIT_REALTIME;
  return ok == n ? BENCH_EXIT_OK : BENCH_EXIT_FAIL;
}

int cli_test_run_scenarios(test_cmd_t *t, char **paths, int n, const char *out, char **ifs, int nif,
                           int jobs, const char *junit, const char *html, int quiet) {
  if (n > MAX_SCN) {
    fprintf(stderr, "hugbench: at most %d scenarios\n", MAX_SCN);
    return BENCH_EXIT_USAGE;
  }
  /* everything is loaded and checked before anything starts */
  if (load_all(t, paths, n, out, ifs, nif, jobs)) {
    fprintf(stderr, "hugbench: nothing was started\n");
    return BENCH_EXIT_INPUT;
  }
  for (int i = 0; t->baseline && i < n; i++) { /* every baseline there before anything starts */
    char bp[PATH_MAX];
    struct stat st;
    int w = snprintf(bp, sizeof bp, "%s/%s/run.json", t->baseline, t->jobs[i].s.id);
    if (w < 0 || (size_t)w >= sizeof bp) {
      fprintf(stderr,
              "hugbench: --baseline %s: the path is too long\nhugbench: nothing was started\n",
              t->baseline);
      return BENCH_EXIT_INPUT;
    }
    if (stat(bp, &st) != 0) {
      fprintf(stderr,
              "hugbench: --baseline: %s: no baseline for %s (%s)\nhugbench: nothing was "
              "started\n",
              bp, t->jobs[i].s.id, strerror(errno));
      return BENCH_EXIT_INPUT;
    }
  }
  if (mkdir_p(out) != 0) {
    fprintf(stderr, "hugbench: %s: cannot create: %s\n", out, strerror(errno));
    return BENCH_EXIT_OUTPUT;
  }
  if (nif && jobs > nif) {
    fprintf(stderr, "hugbench: -j %d needs %d interfaces (--if gives %d)\n", jobs, jobs, nif);
    return BENCH_EXIT_USAGE;
  }
  /* one writer at a time in OUT: a second suite is refused, not mixed in */
  int lock = cli_lock_dir(out);
  if (lock < 0) return BENCH_EXIT_OUTPUT;
  bench_pool_catch(NULL); /* SIGINT and SIGTERM, from here to the exit */
  t->ifs = ifs;
  t->nif = nif;
  t->quiet = quiet;
  t->tty = isatty(1) && !quiet;
  double t_start = bench_pool_now();
  if (!quiet)
    printf("hugbench: %d scenario(s), %d at a time, on %s; run directories in %s/\n", n, jobs,
           nif ? "CAN interfaces" : "the in-process lockstep bus", out);
  run_jobs(t, n, jobs);
  int rc = report_all(t, n, out, junit, html, t_start);
  close(lock);
  return rc;
}
