/*
 * SocketCAN transport (hug/canio_socket.h) on a real vcan interface.
 *
 * Needs HUG_VCAN_IF (e.g. vcan0) and exits 77 (skipped) without it.  Some
 * parts need root (ip link / tc) and can-utils; they print why and skip that
 * part when those are missing.  Runs inside User-Mode Linux (one CPU): every
 * time bound is generous.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <fcntl.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <linux/sock_diag.h>

#ifndef SO_MEMINFO
#define SO_MEMINFO 55 /* <asm-generic/socket.h>, hidden by the feature macros */
#endif

#include "hug/can_io.h"
#include "hug/canio_socket.h"
#include "hug/canio_trace.h"
#include "socketcan_test.h"

const char *IF;       /* from HUG_VCAN_IF */
pid_t child_pid = -1; /* a sender process the teardown stops */

/* ---------------------------------------------------------------- helpers */

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
int
sh(const char *fmt, ...) {
  char cmd[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(cmd, sizeof cmd, fmt, ap);
  va_end(ap);
  int rc = system(cmd);
  return (rc != -1 && WIFEXITED(rc)) ? WEXITSTATUS(rc) : -1;
}

uint64_t real_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

uint64_t mono_ms(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (uint64_t)ts.tv_sec * 1000u + (uint64_t)ts.tv_nsec / 1000000u;
}

void sleep_ms(int ms) {
  struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
  while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
  }
}

canio_frame_t frame(uint32_t id, unsigned flags, uint8_t len, uint8_t fill) {
  canio_frame_t f;
  memset(&f, 0, sizeof f);
  f.id = id;
  f.flags = (uint8_t)flags;
  f.len = len;
  if (!(flags & CANIO_FLAG_RTR))
    for (uint8_t i = 0; i < len && i < 8; i++)
      f.data[i] = (uint8_t)(fill + i);
  return f;
}

/* Waits up to ms for a frame; returns canio_sock_recv()'s last result. */
int recv_wait(canio_sock_t *s, canio_frame_t *f, int ms) {
  uint64_t end = mono_ms() + (uint64_t)ms;
  for (;;) {
    int rc = canio_sock_recv(s, f, 0);
    if (rc != 0) return rc;
    uint64_t now = mono_ms();
    if (now >= end) return 0;
    struct pollfd p = {canio_sock_fd(s), POLLIN, 0};
    (void)poll(&p, 1, (int)(end - now));
  }
}

/* Receives everything pending (waiting `quiet_ms` for stragglers). */
int drain(canio_sock_t *s, int quiet_ms) {
  canio_frame_t f;
  int n = 0;
  while (recv_wait(s, &f, quiet_ms) == 1)
    n++;
  return n;
}

void open_ok(canio_sock_t *s, const char *ifname, const uint32_t *ids, size_t n,
             const canio_sock_opts_t *o) {
  int rc = canio_sock_open(s, ifname, ids, n, o);
  if (rc != CANIO_SOCK_OK)
    fail_msg("open %s: %s: %s", ifname, canio_sock_strerror(rc), canio_sock_errmsg(s));
}

void assert_same_frame(const canio_frame_t *got, const canio_frame_t *want) {
  assert_int_equal(got->id, want->id);
  assert_int_equal(got->len, want->len);
  assert_int_equal(got->flags & ~CANIO_FLAG_TX, want->flags & ~CANIO_FLAG_TX);
  assert_memory_equal(got->data, want->data, 8);
}

int have_root_tools(void) {
  return geteuid() == 0 && sh("command -v ip >/dev/null 2>&1") == 0;
}

static void link_up(const char *ifname) {
  (void)sh("ip link set %s up", ifname);
}

/* ---------------------------------------------------------------- tests */

static void test_open_close(void **state) {
  (void)state;
  canio_sock_t s;
  open_ok(&s, IF, NULL, 0, NULL);
  assert_true(canio_sock_fd(&s) >= 0);
  assert_int_equal(canio_sock_state(&s), CANIO_SOCK_ST_UP);
  assert_int_equal(canio_sock_poll_health(&s), CANIO_SOCK_ST_UP);
  canio_frame_t f;
  assert_int_equal(canio_sock_recv(&s, &f, 0), 0);
  canio_sock_close(&s);
  assert_int_equal(canio_sock_fd(&s), -1);
  assert_int_equal(canio_sock_state(&s), CANIO_SOCK_ST_CLOSED);
  canio_sock_close(&s); /* twice is fine */
  canio_sock_close(NULL);
  assert_int_equal(canio_sock_recv(&s, &f, 0), CANIO_SOCK_ECLOSED);
  f = frame(0x100, 0, 1, 0);
  assert_int_equal(canio_sock_send(&s, &f), CANIO_SOCK_ECLOSED);
  assert_int_equal(canio_sock_poll_health(&s), CANIO_SOCK_ECLOSED);
  assert_int_equal(canio_sock_recv(NULL, &f, 0), CANIO_SOCK_EINVAL);
  assert_string_equal(canio_sock_state_name(CANIO_SOCK_ST_BUS_OFF), "bus-off");
}

static void test_open_errors(void **state) {
  (void)state;
  canio_sock_t s;
  int rc = canio_sock_open(&s, "nosuchcan0", NULL, 0, NULL);
  assert_int_equal(rc, CANIO_SOCK_ENODEV);
  printf("missing interface: %s: %s\n", canio_sock_strerror(rc), canio_sock_errmsg(&s));
  assert_non_null(strstr(canio_sock_errmsg(&s), "'nosuchcan0'"));
  assert_non_null(strstr(canio_sock_errmsg(&s), "no such interface"));
  /* the reason in words (the C library's message), never a bare errno */
  assert_non_null(strstr(canio_sock_errmsg(&s), "(No such device)"));
  assert_null(strstr(canio_sock_errmsg(&s), "errno"));
  assert_int_equal(canio_sock_fd(&s), -1);
  assert_int_equal(canio_sock_state(&s), CANIO_SOCK_ST_CLOSED);
  canio_sock_close(&s);

  rc = canio_sock_open(&s, "lo", NULL, 0, NULL);
  assert_int_equal(rc, CANIO_SOCK_ENODEV);
  printf("not CAN: %s\n", canio_sock_errmsg(&s));
  assert_non_null(strstr(canio_sock_errmsg(&s), "'lo': not a CAN interface"));

  assert_int_equal(canio_sock_open(&s, "averyveryverylongname", NULL, 0, NULL), CANIO_SOCK_EINVAL);
  assert_non_null(strstr(canio_sock_errmsg(&s), "longer than 15"));
  assert_int_equal(canio_sock_open(&s, "", NULL, 0, NULL), CANIO_SOCK_EINVAL);
  assert_int_equal(canio_sock_open(&s, NULL, NULL, 0, NULL), CANIO_SOCK_EINVAL);
  assert_int_equal(canio_sock_open(NULL, IF, NULL, 0, NULL), CANIO_SOCK_EINVAL);
  uint32_t bad = 0x800;
  assert_int_equal(canio_sock_open(&s, IF, &bad, 1, NULL), CANIO_SOCK_EINVAL);
  assert_non_null(strstr(canio_sock_errmsg(&s), "0x800"));
  assert_int_equal(canio_sock_open(&s, IF, NULL, 1, NULL), CANIO_SOCK_EINVAL);
  uint32_t many[CANIO_SOCK_MAX_IDS + 1] = {0};
  assert_int_equal(canio_sock_open(&s, IF, many, CANIO_SOCK_MAX_IDS + 1, NULL), CANIO_SOCK_EINVAL);
  open_ok(&s, IF, many, CANIO_SOCK_MAX_IDS, NULL);
  canio_sock_close(&s);

  /* frames the transport refuses to send */
  open_ok(&s, IF, NULL, 0, NULL);
  canio_frame_t f = frame(0x800, 0, 1, 0);
  assert_int_equal(canio_sock_send(&s, &f), CANIO_SOCK_EINVAL);
  f = frame(0x100, 0, 9, 0);
  assert_int_equal(canio_sock_send(&s, &f), CANIO_SOCK_EINVAL);
  f = frame(0x100, CANIO_FLAG_FD, 8, 0);
  assert_int_equal(canio_sock_send(&s, &f), CANIO_SOCK_EINVAL);
  f = frame(0x20000000, CANIO_FLAG_EXT, 1, 0);
  assert_int_equal(canio_sock_send(&s, &f), CANIO_SOCK_EINVAL);
  canio_sock_stats_t st;
  canio_sock_stats(&s, &st);
  assert_true(st.tx == 0 && st.tx_errors == 0 && st.tx_dropped == 0);
  canio_sock_close(&s);
}

static void test_send_recv_timestamps(void **state) {
  (void)state;
  canio_sock_t a, b, own;
  canio_sock_opts_t o;
  canio_sock_opts_default(&o);
  o.recv_own = 1;
  open_ok(&a, IF, NULL, 0, NULL);
  open_ok(&b, IF, NULL, 0, NULL);
  open_ok(&own, IF, NULL, 0, &o);

  const canio_frame_t sent[] = {
      frame(0x123, 0, 8, 0x10),
      frame(0x000, 0, 0, 0),
      frame(0x1ABCDEF0, CANIO_FLAG_EXT, 3, 0x80),
      frame(0x7FF, CANIO_FLAG_RTR, 4, 0),
      frame(0x1FFFFFFF, CANIO_FLAG_EXT | CANIO_FLAG_RTR, 0, 0),
  };
  const size_t n = sizeof sent / sizeof sent[0];
  uint64_t lat_max = 0;
  for (size_t i = 0; i < n; i++) {
    uint64_t t0 = real_ns();
    assert_int_equal(canio_sock_send(&a, &sent[i]), CANIO_SOCK_OK);
    canio_frame_t got;
    assert_int_equal(recv_wait(&b, &got, 2000), 1);
    uint64_t t1 = real_ns();
    assert_same_frame(&got, &sent[i]);
    assert_int_equal(got.flags & CANIO_FLAG_TX, 0);
    /* kernel receive timestamp: between our send and our receive */
    if (!(got.t_ns >= t0 && got.t_ns <= t1))
      fail_msg("frame %zu: t_ns %llu not within [%llu, %llu]", i, (unsigned long long)got.t_ns,
               (unsigned long long)t0, (unsigned long long)t1);
    if (got.t_ns - t0 > lat_max) lat_max = got.t_ns - t0;
    /* the recv_own socket sees it too, not as its own */
    assert_int_equal(recv_wait(&own, &got, 2000), 1);
    assert_same_frame(&got, &sent[i]);
    assert_int_equal(got.flags & CANIO_FLAG_TX, 0);
  }
  printf("send -> kernel rx timestamp: at most %.3f ms\n", (double)lat_max * 1e-6);

  /* own frames come back flagged CANIO_FLAG_TX, to the sender only */
  canio_frame_t f = frame(0x321, 0, 2, 0x55), got;
  assert_int_equal(canio_sock_send(&own, &f), CANIO_SOCK_OK);
  assert_int_equal(recv_wait(&own, &got, 2000), 1);
  assert_same_frame(&got, &f);
  assert_int_equal(got.flags & CANIO_FLAG_TX, CANIO_FLAG_TX);
  assert_true(got.t_ns > 0);
  assert_int_equal(recv_wait(&b, &got, 2000), 1);
  assert_int_equal(got.flags & CANIO_FLAG_TX, 0);
  assert_int_equal(recv_wait(&a, &got, 2000), 1); /* a received all of own's frame */
  assert_int_equal(got.id, 0x321);

  canio_sock_stats_t sa, sb, so;
  canio_sock_stats(&a, &sa);
  canio_sock_stats(&b, &sb);
  canio_sock_stats(&own, &so);
  assert_int_equal(sa.tx, n);
  assert_int_equal(sb.rx, n + 1);
  assert_int_equal(so.rx, n + 1);
  assert_int_equal(so.rx_own, 1);
  assert_int_equal(sb.rx_no_timestamp, 0);
  assert_int_equal(sb.rx_overflow_drops, 0);

  /* no_loopback: nobody on this host sees the frame */
  canio_sock_t quiet;
  canio_sock_opts_default(&o);
  o.no_loopback = 1;
  open_ok(&quiet, IF, NULL, 0, &o);
  assert_int_equal(canio_sock_send(&quiet, &f), CANIO_SOCK_OK);
  assert_int_equal(recv_wait(&b, &got, 200), 0);
  canio_sock_close(&quiet);
  canio_sock_close(&a);
  canio_sock_close(&b);
  canio_sock_close(&own);
}

static void test_filters(void **state) {
  (void)state;
  canio_sock_t a, b;
  const uint32_t ids[] = {0x100, 0x200, 0x7FF};
  open_ok(&a, IF, NULL, 0, NULL);
  open_ok(&b, IF, ids, 3, NULL);
  const canio_frame_t sent[] = {
      frame(0x100, 0, 1, 1),
      frame(0x101, 0, 1, 2),
      frame(0x150, 0, 1, 3),
      frame(0x100, CANIO_FLAG_EXT, 1, 4), /* extended 0x100: not the standard 0x100 */
      frame(0x200, CANIO_FLAG_RTR, 2, 0),
      frame(0x300, 0, 1, 6),
      frame(0x7FF, 0, 8, 7),
  };
  for (size_t i = 0; i < sizeof sent / sizeof sent[0]; i++)
    assert_int_equal(canio_sock_send(&a, &sent[i]), CANIO_SOCK_OK);
  canio_frame_t got;
  assert_int_equal(recv_wait(&b, &got, 2000), 1);
  assert_same_frame(&got, &sent[0]);
  assert_int_equal(recv_wait(&b, &got, 2000), 1);
  assert_same_frame(&got, &sent[4]);
  assert_int_equal(recv_wait(&b, &got, 2000), 1);
  assert_same_frame(&got, &sent[6]);
  assert_int_equal(recv_wait(&b, &got, 300), 0);
  canio_sock_close(&a);
  canio_sock_close(&b);
}

/* test_flood's first part, on plain vcan, a sending and b never read. */
static void flood_bare(canio_sock_t *a, canio_sock_t *b, canio_frame_t *f) {
  /* 1. plain vcan: its transmit path has no queue (noqueue qdisc, frames are
   *    looped back synchronously), so this measures send cost and shows that
   *    nothing blocks; receivers that do not read drop (counted on b). */
  const int N = 20000;
  uint64_t t0 = mono_ms(), worst = 0;
  int first_full = -1, ok = 0;
  for (int i = 0; i < N; i++) {
    f->data[0] = (uint8_t)i;
    uint64_t c0 = mono_ms();
    int rc = canio_sock_send(a, f);
    uint64_t c1 = mono_ms();
    if (c1 - c0 > worst) worst = c1 - c0;
    if (rc == CANIO_SOCK_OK)
      ok++;
    else if (rc == CANIO_SOCK_EAGAIN) {
      if (first_full < 0) first_full = i;
    } else
      fail_msg("send %d: %s", i, canio_sock_strerror(rc));
  }
  uint64_t dt = mono_ms() - t0;
  canio_sock_stats_t sa;
  canio_sock_stats(a, &sa);
  printf("flood on bare vcan: %d frames in %llu ms (%.1f us/frame, worst call %llu ms); "
         "%d sent, %llu dropped, first full at %d\n",
         N, (unsigned long long)dt, (double)dt * 1000.0 / N, (unsigned long long)worst, ok,
         (unsigned long long)sa.tx_dropped, first_full);
  assert_int_equal(sa.tx + sa.tx_dropped, (uint64_t)N);
  assert_int_equal(sa.tx_errors, 0);
  assert_true(dt < 60000);
  assert_true(worst < 1000); /* never blocks */
  int got = drain(b, 50);
  canio_sock_stats_t sb;
  canio_frame_t g;
  (void)canio_sock_send(a, f); /* one more: it carries b's final drop count */
  if (recv_wait(b, &g, 1000) == 1) got++;
  canio_sock_stats(b, &sb);
  printf("  the silent receiver queued %d and dropped %llu (SO_RXQ_OVFL)\n", got,
         (unsigned long long)sb.rx_overflow_drops);
  assert_int_equal((uint64_t)got + sb.rx_overflow_drops, sa.tx + 1);
}

/* test_flood's second part, behind a plug qdisc (root and tc). */
static void flood_plug(const canio_frame_t *f) {
  /* 2. a plug qdisc holds frames: the queue fills for real */
  if (!have_root_tools() || sh("command -v tc >/dev/null 2>&1") != 0) {
    printf("  no root/tc: queue-full part skipped\n");
    return;
  }
  /* limit in bytes of queued frames (16 bytes each): 100 frames */
  if (sh("tc qdisc add dev %s root plug limit 1600 2>/dev/null", IF) != 0 &&
      (sh("insmod /usr/lib/uml/modules/$(uname -r)/kernel/net/sched/sch_plug.ko 2>/dev/null"),
       sh("tc qdisc add dev %s root plug limit 1600", IF) != 0)) {
    printf("  no plug qdisc (sch_plug): queue-full part skipped\n");
    return;
  }
  canio_sock_t c;
  open_ok(&c, IF, NULL, 0, NULL);
  canio_sock_stats_t s0, s1;
  canio_sock_stats(&c, &s0);
  int first_full = -1;
  uint64_t worst = 0;
  int attempts = 0;
  uint64_t t0 = mono_ms();
  for (int i = 0; i < 1000; i++) {
    attempts++;
    uint64_t c0 = mono_ms();
    int rc = canio_sock_send(&c, f);
    uint64_t c1 = mono_ms();
    if (c1 - c0 > worst) worst = c1 - c0;
    if (rc == CANIO_SOCK_EAGAIN && first_full < 0) first_full = i;
    if (first_full >= 0 && i >= first_full + 50) break;
  }
  canio_sock_stats(&c, &s1);
  printf("plug qdisc, limit 1600 bytes: queue full after %d frames (%s); %llu sent, %llu dropped "
         "of %d attempts in %llu ms, worst call %llu ms\n",
         first_full, strerror(canio_sock_errno(&c)), (unsigned long long)(s1.tx - s0.tx),
         (unsigned long long)(s1.tx_dropped - s0.tx_dropped), attempts,
         (unsigned long long)(mono_ms() - t0), (unsigned long long)worst);
  assert_int_equal(first_full, 100);
  assert_int_equal(canio_sock_errno(&c), ENOBUFS);
  assert_int_equal(s1.tx - s0.tx, 100);
  assert_int_equal(s1.tx_dropped - s0.tx_dropped, 51);
  assert_true(worst < 1000);
  assert_int_equal(canio_sock_state(&c), CANIO_SOCK_ST_UP); /* full is not down */

  /* send_wait: bounded wait, then counted as dropped */
  uint64_t w0 = mono_ms();
  assert_int_equal(canio_sock_send_wait(&c, f, 300), CANIO_SOCK_ETIMEDOUT);
  uint64_t waited = mono_ms() - w0;
  printf("  send_wait(300 ms) on the full queue returned after %llu ms\n",
         (unsigned long long)waited);
  assert_true(waited >= 250 && waited < 5000);
  canio_sock_stats(&c, &s1);
  assert_int_equal(s1.tx_dropped - s0.tx_dropped, 52);

  /* a small socket send buffer fills before the qdisc: EAGAIN instead */
  assert_int_equal(sh("tc qdisc change dev %s root plug limit 1000000", IF), 0);
  canio_sock_t d;
  canio_sock_opts_t o;
  canio_sock_opts_default(&o);
  o.sndbuf = 1; /* the kernel minimum */
  open_ok(&d, IF, NULL, 0, &o);
  int d_full = -1;
  for (int i = 0; i < 1000 && d_full < 0; i++)
    if (canio_sock_send(&d, f) == CANIO_SOCK_EAGAIN) d_full = i;
  printf("  sndbuf at the kernel minimum: full after %d frames (%s)\n", d_full,
         strerror(canio_sock_errno(&d)));
  assert_true(d_full > 0);
  assert_int_equal(canio_sock_errno(&d), EAGAIN);

  /* release: the queue drains and sending works again, send_wait included */
  assert_int_equal(sh("tc qdisc change dev %s root plug release_indefinite", IF), 0);
  assert_int_equal(canio_sock_send_wait(&c, f, 2000), CANIO_SOCK_OK);
  assert_int_equal(canio_sock_send_wait(&d, f, 2000), CANIO_SOCK_OK);
  assert_int_equal(canio_sock_send(&c, f), CANIO_SOCK_OK);
  canio_sock_close(&d);
  canio_sock_close(&c);
  (void)sh("tc qdisc del dev %s root", IF);
}

/* Sends as fast as possible with nobody reading; then with a plug qdisc that
 * holds every frame, so the queue really fills. */
static void test_flood(void **state) {
  (void)state;
  canio_sock_t a, b;
  open_ok(&a, IF, NULL, 0, NULL);
  open_ok(&b, IF, NULL, 0, NULL); /* never read until the end */
  canio_frame_t f = frame(0x0F0, 0, 8, 0);

  flood_bare(&a, &b, &f);
  flood_plug(&f);
  canio_sock_close(&a);
  canio_sock_close(&b);
}

/* SO_RXQ_OVFL: a small receive buffer overflows; the drop count adds up. */
static void test_rx_overflow(void **state) {
  (void)state;
  canio_sock_t a, b;
  canio_sock_opts_t o;
  canio_sock_opts_default(&o);
  o.rcvbuf = 1; /* kernel minimum */
  open_ok(&a, IF, NULL, 0, NULL);
  open_ok(&b, IF, NULL, 0, &o);
  int rcvbuf = 0;
  socklen_t l = sizeof rcvbuf;
  getsockopt(canio_sock_fd(&b), SOL_SOCKET, SO_RCVBUF, &rcvbuf, &l);
  const int N = 2000;
  canio_frame_t f = frame(0x0E0, 0, 8, 0);
  for (int i = 0; i < N; i++)
    assert_int_equal(canio_sock_send(&a, &f), CANIO_SOCK_OK);
  int got = drain(&b, 50);
  canio_sock_stats_t s;
  canio_sock_stats(&b, &s);
  uint64_t before_marker = s.rx_overflow_drops;
  /* the count travels with received frames: one more frame brings the total */
  assert_int_equal(canio_sock_send(&a, &f), CANIO_SOCK_OK);
  canio_frame_t g;
  assert_int_equal(recv_wait(&b, &g, 2000), 1);
  canio_sock_stats(&b, &s);
  printf(
      "SO_RCVBUF %d bytes: %d of %d frames queued, %llu dropped (%llu known before the marker)\n",
      rcvbuf, got, N, (unsigned long long)s.rx_overflow_drops, (unsigned long long)before_marker);
  assert_true(s.rx_overflow_drops > 0);
  assert_int_equal((uint64_t)got + s.rx_overflow_drops, (uint64_t)N);
  assert_int_equal(s.rx, (uint64_t)got + 1);

  /* the kernel counter is a u32: the delta survives its wrap.  Pretend the
   * last value seen was 2^32 - 3: the next frame's count (the same total D)
   * means D + 3 new drops. */
  uint64_t total = s.rx_overflow_drops;
  b.last_dropcnt = UINT32_MAX - 2u;
  assert_int_equal(canio_sock_send(&a, &f), CANIO_SOCK_OK);
  assert_int_equal(recv_wait(&b, &g, 2000), 1);
  canio_sock_stats(&b, &s);
  assert_int_equal(s.rx_overflow_drops, total + total + 3);
  canio_sock_close(&a);
  canio_sock_close(&b);
}

/* Error frames synthesised on vcan, as can-utils' canerrsim does. */
static void test_error_frames(void **state) {
  (void)state;
  canio_sock_t a, b, c, d, plain;
  canio_sock_opts_t o;
  open_ok(&a, IF, NULL, 0, NULL);
  open_ok(&b, IF, NULL, 0, NULL); /* returns error frames */
  canio_sock_opts_default(&o);
  o.consume_err = 1;
  open_ok(&c, IF, NULL, 0, &o); /* consumes them */
  canio_sock_opts_default(&o);
  o.err_mask = CAN_ERR_BUSOFF;
  open_ok(&d, IF, NULL, 0, &o); /* bus-off only */
  const uint32_t ids[] = {0x123};
  open_ok(&plain, IF, ids, 1, NULL); /* id filter does not hide error frames */

  struct {
    uint32_t cls;
    uint8_t d1, d6, d7;
    canio_sock_state_t want;
  } seq[] = {
      {CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING, 96, 0, CANIO_SOCK_ST_ERR_WARNING},
      {CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE, 100, 128, CANIO_SOCK_ST_ERR_PASSIVE},
      {CAN_ERR_CRTL | CAN_ERR_PROT, CAN_ERR_CRTL_TX_PASSIVE, 130, 128, CANIO_SOCK_ST_ERR_PASSIVE},
      {CAN_ERR_BUSOFF, 0, 0, 0, CANIO_SOCK_ST_BUS_OFF},
      {CAN_ERR_ACK, 0, 0, 0, CANIO_SOCK_ST_BUS_OFF},
      {CAN_ERR_RESTARTED, 0, 0, 0, CANIO_SOCK_ST_UP},
      {CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING, 0, 97, CANIO_SOCK_ST_ERR_WARNING},
      {CAN_ERR_CRTL, 0x40 /* CAN_ERR_CRTL_ACTIVE */, 0, 0, CANIO_SOCK_ST_UP},
  };
  for (size_t i = 0; i < sizeof seq / sizeof seq[0]; i++) {
    canio_frame_t e = frame(seq[i].cls, CANIO_FLAG_ERR, 8, 0);
    memset(e.data, 0, 8);
    e.data[1] = seq[i].d1;
    e.data[6] = seq[i].d6;
    e.data[7] = seq[i].d7;
    assert_int_equal(canio_sock_send(&a, &e), CANIO_SOCK_OK);
    canio_frame_t got;
    assert_int_equal(recv_wait(&b, &got, 2000), 1);
    assert_int_equal(got.flags, CANIO_FLAG_ERR);
    assert_int_equal(got.id, seq[i].cls);
    assert_int_equal(got.len, 8);
    assert_memory_equal(got.data, e.data, 8);
    assert_int_equal(canio_sock_state(&b), seq[i].want);
    assert_int_equal(recv_wait(&c, &got, 100), 0);       /* consumed ... */
    assert_int_equal(canio_sock_state(&c), seq[i].want); /* ... but decoded */
    assert_int_equal(recv_wait(&plain, &got, 2000), 1);
    assert_int_equal(canio_sock_state(&plain), seq[i].want);
  }
  canio_sock_stats_t s, sc, sd;
  canio_sock_stats(&b, &s);
  canio_sock_stats(&c, &sc);
  canio_sock_stats(&d, &sd);
  assert_int_equal(s.err_frames, 8);
  assert_int_equal(s.err_warning, 2);
  assert_int_equal(s.err_passive, 2);
  assert_int_equal(s.bus_off, 1);
  assert_int_equal(s.restarted, 1);
  assert_int_equal(s.err_active, 1);
  assert_int_equal(s.err_bus, 1);
  assert_int_equal(s.err_no_ack, 1);
  assert_int_equal(s.rx, 8);
  assert_int_equal(s.tec, 0);
  assert_int_equal(s.rec, 97);
  assert_int_equal(sc.err_frames, 8);
  assert_int_equal(sc.rx, 0);
  assert_int_equal(sc.bus_off, 1);
  canio_frame_t got;
  assert_int_equal(recv_wait(&d, &got, 2000), 1); /* only the bus-off frame */
  assert_int_equal(got.id, CAN_ERR_BUSOFF);
  assert_int_equal(recv_wait(&d, &got, 200), 0);
  canio_sock_stats(&d, &sd);
  assert_int_equal(sd.err_frames, 1);
  assert_int_equal(canio_sock_state(&d), CANIO_SOCK_ST_BUS_OFF);
  /* a consuming socket still returns data frames after error frames */
  canio_frame_t df = frame(0x123, 0, 1, 9);
  canio_frame_t e = frame(CAN_ERR_BUSOFF, CANIO_FLAG_ERR, 8, 0);
  memset(e.data, 0, 8);
  assert_int_equal(canio_sock_send(&a, &e), CANIO_SOCK_OK);
  assert_int_equal(canio_sock_send(&a, &df), CANIO_SOCK_OK);
  assert_int_equal(recv_wait(&c, &got, 2000), 1);
  assert_same_frame(&got, &df);
  assert_int_equal(canio_sock_state(&c), CANIO_SOCK_ST_BUS_OFF);
  canio_sock_close(&a);
  canio_sock_close(&b);
  canio_sock_close(&c);
  canio_sock_close(&d);
  canio_sock_close(&plain);
}

/* CAN FD frames from a separate FD-enabled socket. */
static void test_fd_frames(void **state) {
  (void)state;
  int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  assert_true(fd >= 0);
  int one = 1;
  assert_int_equal(setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof one), 0);
  unsigned ifindex = if_nametoindex(IF);
  assert_true(ifindex > 0);
  struct sockaddr_can addr;
  memset(&addr, 0, sizeof addr);
  addr.can_family = AF_CAN;
  addr.can_ifindex = (int)ifindex;
  assert_int_equal(bind(fd, (struct sockaddr *)&addr, sizeof addr), 0);

  canio_sock_t plain, counting, returning;
  canio_sock_opts_t o;
  open_ok(&plain, IF, NULL, 0, NULL);
  canio_sock_opts_default(&o);
  o.count_fd = 1;
  open_ok(&counting, IF, NULL, 0, &o);
  canio_sock_opts_default(&o);
  o.return_fd = 1;
  open_ok(&returning, IF, NULL, 0, &o);

  struct canfd_frame cfd;
  memset(&cfd, 0, sizeof cfd);
  cfd.can_id = 0x123;
  cfd.len = 64;
  cfd.flags = CANFD_BRS;
  for (int i = 0; i < 64; i++)
    cfd.data[i] = (uint8_t)(0xA0 + i);
  if (write(fd, &cfd, CANFD_MTU) != (ssize_t)CANFD_MTU) {
    /* the vcan runner's interfaces carry CAN FD (MTU 72): there it is a failure */
    const char *runner = getenv("HUG_VCAN_RUNNER");
    printf("FD frame not sent on %s (%s; MTU 16?)\n", IF, strerror(errno));
    assert_true(runner == NULL || strcmp(runner, "uml") != 0);
    printf("FD part skipped\n");
    close(fd);
    canio_sock_close(&plain);
    canio_sock_close(&counting);
    canio_sock_close(&returning);
    return;
  }
  canio_frame_t f = frame(0x124, 0, 2, 1), got;
  assert_int_equal(canio_sock_send(&plain, &f), CANIO_SOCK_OK);
  assert_int_equal(recv_wait(&counting, &got, 2000), 1); /* the FD frame is skipped */
  assert_int_equal(got.id, 0x124);
  canio_sock_stats_t s;
  canio_sock_stats(&counting, &s);
  assert_int_equal(s.rx_fd_rejected, 1);
  assert_int_equal(s.rx, 1);
  /* return_fd: the FD frame comes first, flagged, its first 8 bytes */
  assert_int_equal(recv_wait(&returning, &got, 2000), 1);
  assert_int_equal(got.id, 0x123);
  assert_int_equal(got.flags & (CANIO_FLAG_FD | CANIO_FLAG_BRS), CANIO_FLAG_FD | CANIO_FLAG_BRS);
  assert_int_equal(got.len, 8);
  assert_int_equal(got.data[0], 0xA0);
  assert_int_equal(got.data[7], 0xA7);
  double v[16];
  assert_int_equal(canio_unpack(&got, v), CANIO_EFD); /* the protocol layer refuses it */
  assert_int_equal(recv_wait(&returning, &got, 2000), 1);
  assert_int_equal(got.id, 0x124);
  assert_int_equal(got.flags & CANIO_FLAG_FD, 0);
  canio_sock_stats(&returning, &s);
  assert_int_equal(s.rx_fd_rejected, 0);
  assert_int_equal(s.rx, 2);
  canio_sock_close(&returning);
  /* without count_fd the kernel never hands the FD frame over */
  f.id = 0x125;
  assert_int_equal(canio_sock_send(&counting, &f), CANIO_SOCK_OK);
  assert_int_equal(recv_wait(&plain, &got, 2000), 1);
  assert_int_equal(got.id, 0x125);
  canio_sock_stats(&plain, &s);
  assert_int_equal(s.rx_fd_rejected, 0);
  assert_int_equal(s.rx, 1);
  printf("FD frame: dropped by the kernel for a classic socket, counted with count_fd\n");
  close(fd);
  canio_sock_close(&plain);
  canio_sock_close(&counting);
}

typedef struct {
  canio_frame_t f[32];
  size_t n;
} frames_t;

static int keep(void *user, const canio_frame_t *f, const char *ifname, unsigned long line) {
  (void)ifname;
  (void)line;
  frames_t *v = user;
  if (v->n < 32) v->f[v->n++] = *f;
  return 0;
}

/* A trace written by hugbench from received frames is replayed by canplayer
 * and converted by log2asc. */
static void test_trace_with_can_utils(void **state) {
  (void)state;
  canio_sock_t a, rec, other;
  canio_sock_opts_t o;
  canio_sock_opts_default(&o);
  o.recv_own = 1;
  open_ok(&a, IF, NULL, 0, &o); /* records its own frames (T) and others' (R) */
  open_ok(&other, IF, NULL, 0, NULL);
  const canio_frame_t sent[] = {
      frame(0x123, 0, 4, 0xDE),
      frame(0x12345678, CANIO_FLAG_EXT, 8, 0x01),
      frame(0x321, CANIO_FLAG_RTR, 0, 0),
      frame(0x322, CANIO_FLAG_RTR, 4, 0),
      frame(0x7FF, 0, 0, 0),
      frame(CAN_ERR_CRTL, CANIO_FLAG_ERR, 8, 0),
  };
  const size_t n = sizeof sent / sizeof sent[0];
  char path[64];
  snprintf(path, sizeof path, "/tmp/hugcantrace%d.log", (int)getpid());
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  for (size_t i = 0; i < n; i++) {
    canio_sock_t *tx = (i % 2) ? &other : &a;
    assert_int_equal(canio_sock_send(tx, &sent[i]), CANIO_SOCK_OK);
    canio_frame_t got;
    assert_int_equal(recv_wait(&a, &got, 2000), 1);
    assert_same_frame(&got, &sent[i]);
    assert_int_equal((got.flags & CANIO_FLAG_TX) != 0, i % 2 == 0);
    assert_int_equal(canio_trace_write(fp, &got, IF, CANIO_TRACE_DIRECTION), CANIO_TRACE_OK);
  }
  assert_int_equal(fclose(fp), 0);
  canio_sock_close(&other);
  (void)sh("cat %s", path);

  /* our reader gets them back */
  frames_t back = {.n = 0};
  char err[256];
  assert_int_equal(canio_trace_read_file(path, keep, &back, NULL, err, sizeof err), CANIO_TRACE_OK);
  assert_int_equal(back.n, n);
  for (size_t i = 0; i < n; i++)
    assert_same_frame(&back.f[i], &sent[i]);

  if (sh("command -v canplayer >/dev/null 2>&1 && command -v log2asc >/dev/null 2>&1") != 0) {
    printf("can-utils not installed: canplayer/log2asc part skipped\n");
    goto out;
  }
  char asc[80];
  snprintf(asc, sizeof asc, "%s.asc", path);
  assert_int_equal(sh("log2asc -I %s -O %s %s", path, asc, IF), 0);
  (void)sh("cat %s", asc);
  assert_int_equal(sh("test $(grep -c ' Tx ' %s) -eq 3 && test $(grep -c ' Rx ' %s) -eq 2 && "
                      "grep -q ErrorFrame %s",
                      asc, asc, asc),
                   0);

  open_ok(&rec, IF, NULL, 0, NULL);
  assert_int_equal(sh("canplayer -I %s %s=%s", path, IF, IF), 0);
  for (size_t i = 0; i < n; i++) {
    canio_frame_t got;
    if (recv_wait(&rec, &got, 3000) != 1) fail_msg("canplayer: frame %zu missing", i);
    assert_same_frame(&got, &sent[i]);
  }
  canio_frame_t extra;
  assert_int_equal(recv_wait(&rec, &extra, 200), 0);
  printf("canplayer replayed %zu frames (incl. RTR and an error frame); log2asc converted them\n",
         n);
  canio_sock_close(&rec);
  unlink(asc);
out:
  unlink(path);
  canio_sock_close(&a);
}

static int teardown(void **state) {
  (void)state;
  if (child_pid > 0) {
    kill(child_pid, SIGKILL);
    (void)waitpid(child_pid, NULL, 0);
    child_pid = -1;
  }
  if (geteuid() == 0) {
    link_up(IF);
    (void)sh("tc qdisc del dev %s root 2>/dev/null", IF);
  }
  return 0;
}

int main(void) {
  IF = getenv("HUG_VCAN_IF");
  if (!IF || !*IF) {
    printf("HUG_VCAN_IF is not set: skipped (needs a vcan interface)\n");
    return 77;
  }
  signal(SIGPIPE, SIG_IGN);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_teardown(test_open_close, teardown),
      cmocka_unit_test_teardown(test_open_errors, teardown),
      cmocka_unit_test_teardown(test_send_recv_timestamps, teardown),
      cmocka_unit_test_teardown(test_recv_many, teardown),
      cmocka_unit_test_teardown(test_filters, teardown),
      cmocka_unit_test_teardown(test_error_frames, teardown),
      cmocka_unit_test_teardown(test_rx_overflow, teardown),
      cmocka_unit_test_teardown(test_fd_frames, teardown),
      cmocka_unit_test_teardown(test_flood, teardown),
      cmocka_unit_test_teardown(test_link_down_up, teardown),
      cmocka_unit_test_teardown(test_interface_recreated, teardown),
      cmocka_unit_test_teardown(test_trace_with_can_utils, teardown),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
