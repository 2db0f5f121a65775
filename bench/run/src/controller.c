/* The controller of a run: a process (hugctl or the board's own program on
 * an interface) started, silenced, killed and restarted by the clock, or
 * the reference controller in process, stepped on the in-process bus. */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "run_priv.h"

#define CTL_READY_S 30 /* at most this long for a controller's ready line */
#define CTL_READY_FD 3 /* the ready descriptor, in the controller */

enum { READY_LINE, READY_LATE, READY_CLOSED };

/* Waits for the ready line (can_io/INTEGRATION.md, "The ready line"):
 * whatever the controller writes to its ready descriptor up to the first
 * newline, within CTL_READY_S of wall time.  The text is not interpreted;
 * its first cap - 1 bytes are kept in got (for a warning).  Returns
 * READY_LINE, READY_LATE (no newline in time) or READY_CLOSED (the
 * descriptor closed, or failed, before a newline: the controller ended, or
 * does not take --ready-fd). */
static int ctl_wait_ready(int fd, char *got, size_t cap) {
  size_t len = 0;
  struct timespec t0, now;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  got[0] = '\0';
  for (;;) {
    clock_gettime(CLOCK_MONOTONIC, &now);
    long left = CTL_READY_S * 1000L -
                ((now.tv_sec - t0.tv_sec) * 1000L + (now.tv_nsec - t0.tv_nsec) / 1000000L);
    if (left <= 0) return READY_LATE;
    struct pollfd p = {.fd = fd, .events = POLLIN};
    int rc = poll(&p, 1, (int)left);
    if (rc < 0 && errno == EINTR) continue;
    if (rc < 0) return READY_CLOSED;
    if (rc == 0) return READY_LATE;
    char buf[256];
    ssize_t n = read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return READY_CLOSED;
    char *nl = memchr(buf, '\n', (size_t)n);
    size_t take = nl ? (size_t)(nl - buf) : (size_t)n;
    if (take > cap - 1 - len) take = cap - 1 - len;
    memcpy(got + len, buf, take);
    len += take;
    got[len] = '\0';
    if (nl) return READY_LINE;
  }
}

/* In the child, before exec: only 0, 1, 2 and (ready >= 0) the ready
 * descriptor, as CTL_READY_FD, stay open.  Whatever else the bench holds
 * (the record's files, the CAN socket, the lock file, the Modbus and DDS
 * sockets, descriptors the bench inherited, some a library opened without
 * O_CLOEXEC, even while this fork happened) is closed.  Async-signal-safe. */
static int child_descriptors(int ready) {
  int first = 3;
  if (ready >= 0) {
    if (ready != CTL_READY_FD && dup2(ready, CTL_READY_FD) != CTL_READY_FD) return -1;
    if (fcntl(CTL_READY_FD, F_SETFD, 0) != 0) return -1; /* kept across exec */
    first = CTL_READY_FD + 1;
  }
  if (close_range((unsigned)first, ~0U, 0) == 0) return 0;
  struct rlimit rl; /* a kernel before 5.9 */
  rlim_t max =
      getrlimit(RLIMIT_NOFILE, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY && rl.rlim_cur < 65536
          ? rl.rlim_cur
          : 65536;
  for (rlim_t fd = (rlim_t)first; fd < max; fd++)
    close((int)fd);
  return 0;
}

int bench_session_die_with_parent(pid_t parent) {
  if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0) return -1;
  /* the parent may have died between fork() and prctl(): then no signal comes */
  return getppid() == parent ? 0 : -1;
}

/* The thread that starts the run's controller (bench_session_start_controller,
 * S->ctl_thread): a controller it forks dies with the bench
 * (PR_SET_PDEATHSIG).  Only this thread forks one: the signal comes when
 * the forking thread ends, and the real-time thread ends before the
 * controller is stopped (bench_session_stop), so its restarts are forked here too
 * (bench_session_controller_restart). */

/* Starts o->controller_cmd on the run's interface and clock:
 * /bin/sh -c 'exec CMD "$@"' with --if IF --clock MODE [--ready-fd 3] as
 * the arguments (can_io/INTEGRATION.md, "How the bench starts a
 * controller").  A controller that takes --ready-fd (o->ctl_ready) is
 * waited for until it says it listens (its ready line), in either clock:
 * the run's loop starts only then (a restart: lockstep waits with it, real
 * time goes on).  Without it, in lockstep, it gets 0.3 s. */
pid_t bench_session_controller_spawn(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  static const char script[] = "c=$1; shift; eval \"exec $c \\\"\\$@\\\"\"";
  int p[2] = {-1, -1};
  int ready = o->ctl_ready && pipe2(p, O_CLOEXEC) == 0;
  const char *clock = o->lockstep ? "lockstep" : "realtime";
  char fdarg[16];
  snprintf(fdarg, sizeof fdarg, "%d", CTL_READY_FD);
  pid_t self = getpid();
  int die_with_us = pthread_equal(pthread_self(), S->ctl_thread);
  pid_t pid = fork();
  if (pid == 0) {
    if (die_with_us && bench_session_die_with_parent(self) != 0) _exit(127);
    if (child_descriptors(ready ? p[1] : -1) != 0) _exit(127);
    if (ready)
      execl("/bin/sh", "sh", "-c", script, "sh", o->controller_cmd, "--if", o->ifname, "--clock",
            clock, "--ready-fd", fdarg, (char *)NULL);
    else
      execl("/bin/sh", "sh", "-c", script, "sh", o->controller_cmd, "--if", o->ifname, "--clock",
            clock, (char *)NULL);
    _exit(127);
  }
  if (ready) {
    char got[256], e[4 * sizeof got + 8];
    close(p[1]);
    int r = pid > 0 ? ctl_wait_ready(p[0], got, sizeof got) : READY_LINE;
    if (r == READY_LATE)
      bench_session_log(
          S,
          "hugbench: warning: --controller-ready: the controller wrote no ready line "
          "(a line ending in a newline) to descriptor %d within %d s%s%s%s; the run goes "
          "on: the start handshake waits for its first answer\n",
          CTL_READY_FD, CTL_READY_S, got[0] ? " (it wrote '" : "",
          got[0] ? bench_session_escape(e, sizeof e, got) : "",
          got[0] ? "' without a newline)" : "");
    else if (r == READY_CLOSED)
      bench_session_log(
          S,
          "hugbench: warning: --controller-ready: the controller closed descriptor %d "
          "without a ready line%s%s%s (it ended, or does not take --ready-fd); the run "
          "goes on\n",
          CTL_READY_FD, got[0] ? " (it wrote '" : "",
          got[0] ? bench_session_escape(e, sizeof e, got) : "",
          got[0] ? "' without a newline)" : "");
    close(p[0]);
  } else if (pid > 0 && o->lockstep) {
    /* let the controller open its socket before the first heartbeat */
    struct timespec ts = {0, 300000000};
    nanosleep(&ts, NULL);
  }
  return pid;
}

/* Waits for the process to end (1 s), then SIGTERM (2 s), then SIGKILL.
 * Returns 0 exited, 1 stopped with SIGTERM, 2 killed, -1 no process. */
int bench_session_controller_reap(pid_t pid, int *status) {
  if (pid <= 0) return -1;
  for (int i = 0; i < 50; i++) {
    if (waitpid(pid, status, WNOHANG) == pid) return 0;
    struct timespec ts = {0, 20000000};
    nanosleep(&ts, NULL);
  }
  kill(pid, SIGTERM);
  for (int i = 0; i < 100; i++) {
    if (waitpid(pid, status, WNOHANG) == pid) return 1;
    struct timespec ts = {0, 20000000};
    nanosleep(&ts, NULL);
  }
  kill(pid, SIGKILL);
  waitpid(pid, status, 0);
  return 2;
}

/* The program's name: the first word of the command, without its folder. */
static void program_name(const char *cmd, char *out, size_t n) {
  while (*cmd == ' ')
    cmd++;
  size_t len = strcspn(cmd, " ");
  const char *base = cmd;
  for (size_t i = 0; i < len; i++)
    if (cmd[i] == '/') base = cmd + i + 1;
  len -= (size_t)(base - cmd);
  snprintf(out, n, "%.*s", (int)(len < n ? len : n - 1), base);
}

/* The controller process the run started (SES_CTRL_PROCESS), every cycle:
 * has it ended?  An end the run did not cause (not controller_crash, not
 * the run's own stop) ends the run at once, naming the exit status or the
 * signal.  Returns 1 when the run ends. */
int bench_session_controller_check(bench_session_t *S) {
  if (S->pid <= 0 || S->ended) return 0;
  int st = 0;
  if (waitpid(S->pid, &st, WNOHANG) != S->pid) return 0;
  S->pid = 0;
  S->pid_stopped = 0;
  S->cstatus = st;
  if (ses_stopping(S) || S->op_stop) return 0; /* the run is stopping: a signal to us both */
  char name[64], how[96];
  program_name(S->o->controller_cmd, name, sizeof name);
  if (WIFSIGNALED(st))
    snprintf(how, sizeof how, "was killed by signal %d (%s)", WTERMSIG(st),
             strsignal(WTERMSIG(st)));
  else
    snprintf(how, sizeof how, "exited with status %d", WIFEXITED(st) ? WEXITSTATUS(st) : -1);
  bench_session_end(
      S, SES_ECONTROLLER, "controller_exited",
      "the controller process %s %s at cycle %llu (SIM_TIME %.3f s); the run did not stop it", name,
      how, (unsigned long long)S->rt.counters.cycles, S->rt.state.t);
  return 1;
}

static int is_bench_heartbeat(const canio_frame_t *f) {
  return f->id == CANIO_ID_BENCH_HEARTBEAT &&
         !(f->flags & (CANIO_FLAG_EXT | CANIO_FLAG_RTR | CANIO_FLAG_ERR | CANIO_FLAG_FD));
}

/* The in-process reference controller takes what the bench sent in this
 * cycle, exactly as hugctl does in lockstep (fixtures/controller/README.md):
 * frames before a BENCH_HEARTBEAT belong to its cycle; a heartbeat that
 * passes its checks runs one control step at its SIM_TIME, except a
 * waiting one (RUN_STATE 0), which is answered with CTRL_HEARTBEAT alone. */
void bench_session_inproc_cycle(bench_session_t *S, int silenced) {
  canio_frame_t f;
  while (ses_memq_pop(&S->mem.to_ctl, &f)) {
    if (silenced || S->ctl_ended) { /* a stopped board takes nothing */
      S->ctl_dropped++;
      continue;
    }
    double t_sim = refctl_bench_sim_time(&S->ctl);
    if (!is_bench_heartbeat(&f)) {
      if (S->ctl_nbuf < (int)(sizeof S->ctl_buf / sizeof S->ctl_buf[0]))
        S->ctl_buf[S->ctl_nbuf++] = f;
      else
        refctl_on_frame(&S->ctl, &f, t_sim);
      continue;
    }
    if (refctl_on_frame(&S->ctl, &f, t_sim) != CANIO_MSG_BENCH_HEARTBEAT) {
      S->ctl_hb_rejected++;
      continue;
    }
    int run = refctl_bench_run_state(&S->ctl);
    if (run == 0) { /* waiting: the heartbeat alone, no step; the buffer stays */
      canio_frame_t hello;
      if (refctl_hello(&S->ctl, &hello) == 1 && S->mem.link_up &&
          ses_memq_push(&S->mem.to_bench, &hello) != 0)
        S->mem.overflow++;
      continue;
    }
    t_sim = refctl_bench_sim_time(&S->ctl);
    for (int i = 0; i < S->ctl_nbuf; i++)
      refctl_on_frame(&S->ctl, &S->ctl_buf[i], t_sim);
    S->ctl_nbuf = 0;
    if (run == 3 || run == 4) {
      S->ctl_ended = 1;
      continue;
    }
    canio_frame_t out[REFCTL_N_OUT];
    if (refctl_step(&S->ctl, t_sim, out) == REFCTL_N_OUT && S->mem.link_up)
      for (int i = 0; i < REFCTL_N_OUT; i++)
        if (ses_memq_push(&S->mem.to_bench, &out[i]) != 0) S->mem.overflow++;
  }
}

/* A simulated controller is down while its board is unpowered or it has
 * crashed (controller_crash): in process it is not stepped, and boots
 * afresh (refctl_init: no allocation) when it is up again; hugctl on an
 * interface is killed, and started again (bench_session_clock_devices).  Real-time safe
 * for the in-process controller. */
void bench_session_ctl_power(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  int down = S->board_off || bench_rt_fault_active(&S->rt, BENCH_FAULT_CTRL_CRASH);
  if (down == S->ctl_down) return;
  S->ctl_down = down;
  if (!down) S->hello_pending = 1; /* lockstep: a new controller, the handshake first */
  if (!down && o->ctrl == SES_CTRL_INPROC) {
    refctl_init(&S->ctl, &o->ctl_cfg);
    refctl_bench_boot_time(&S->ctl, S->rt.state.t);
    S->ctl_ended = 0;
    S->ctl_nbuf = 0;
    S->ctl_boots++;
  }
}

/* A controller started afresh.  In the thread that started the first one
 * it is forked at once (lockstep: the loop runs there).  The real-time
 * thread asks that thread instead (bench_session_loop_realtime serves S->spawn_fd):
 * a controller dies with the thread that forked it (PR_SET_PDEATHSIG), the
 * real-time thread ends before the controller is stopped, and a fork does
 * not belong on the real-time path.  The pid arrives in S->spawned. */
void bench_session_controller_restart(bench_session_t *S) {
  if (S->spawn_fd < 0 || pthread_equal(pthread_self(), S->ctl_thread)) {
    S->pid = bench_session_controller_spawn(S);
    return;
  }
  char c = 's';
  if (write(S->spawn_fd, &c, 1) == 1)
    S->spawn_pending = 1;
  else
    S->pid = -1; /* cannot ask: no controller, as when a fork fails */
}

/* Serves the real-time thread's requests (bench_session_controller_restart) until
 * it writes 'q'; from the thread that started the controller. */
void bench_session_controller_serve(bench_session_t *S, int fd) {
  for (;;) {
    char c;
    ssize_t n = read(fd, &c, 1);
    if (n < 0 && errno == EINTR) continue;
    if (n != 1 || c == 'q') return;
    pid_t pid = bench_session_controller_spawn(S);
    atomic_store(&S->spawned, pid != 0 ? pid : -1);
  }
}

/* The controller process, once the bus is open (SES_CTRL_PROCESS).  No
 * sleep: in lockstep the start handshake waits for it (bench_session_loop_lockstep). */
void bench_session_start_controller(bench_session_t *S) {
  const bench_session_opts_t *o = S->o;
  S->ctl_thread = pthread_self();
  S->pid = o->ctrl == SES_CTRL_PROCESS ? bench_session_controller_spawn(S) : 0;
  S->ctl_started = S->pid > 0;
  S->hello_pending = o->ctrl != SES_CTRL_NONE;
}
