/* test_socketcan: canio_sock_recv_many() against canio_sock_recv(). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/sock_diag.h>

#ifndef SO_MEMINFO
#define SO_MEMINFO 55 /* <asm-generic/socket.h>, hidden by the feature macros */
#endif

#include "hug/can_io.h"
#include "hug/canio_socket.h"
#include "socketcan_test.h"

/* Bytes in s's kernel receive queue (SO_MEMINFO), or -1. */
static long queued_bytes(canio_sock_t *s) {
  uint32_t mi[SK_MEMINFO_VARS];
  socklen_t len = sizeof mi;
  if (getsockopt(canio_sock_fd(s), SOL_SOCKET, SO_MEMINFO, mi, &len) != 0) return -1;
  return (long)mi[SK_MEMINFO_RMEM_ALLOC];
}

/* The size one queued frame takes (every classic frame the same: each
 * receiver queues a clone of one skb); set by the first wait_queued(). */
static long g_frame_bytes;

/* Waits until s's kernel queue holds n frames (at most 10 s): the frames of
 * a burst are all there when recv_many() is called, however loaded the
 * machine.  The first call, with n = 1 on an empty queue, measures a frame. */
static void wait_queued(canio_sock_t *s, int n) {
  struct timespec t0, now;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  for (;;) { /* polled: a condition with a deadline */
    long q = queued_bytes(s);
    assert_true(q >= 0);
    if (g_frame_bytes == 0 && q > 0) g_frame_bytes = q;
    if (g_frame_bytes > 0 && q >= n * g_frame_bytes) return;
    clock_gettime(CLOCK_MONOTONIC, &now);
    assert_true((double)(now.tv_sec - t0.tv_sec) + 1e-9 * (double)(now.tv_nsec - t0.tv_nsec) <
                10.0);
    sleep_ms(1);
  }
}

/* test_recv_many's first part: the n frames sent (the last by own), taken
 * by m with canio_sock_recv_many() and by b with canio_sock_recv(). */
static void recv_many_mix(canio_sock_t *a, canio_sock_t *b, canio_sock_t *m, canio_sock_t *own,
                          canio_sock_t *ce, const canio_frame_t *sent, int n, canio_frame_t *fm,
                          canio_frame_t *fb) {
  uint64_t t0 = real_ns();
  for (int i = 0; i < n; i++)
    assert_int_equal(canio_sock_send(i == n - 1 ? own : a, &sent[i]), CANIO_SOCK_OK);
  wait_queued(m, n);
  uint64_t t1 = real_ns();
  assert_int_equal(canio_sock_recv_many(m, fm, 64, 0), n);
  for (int i = 0; i < n; i++)
    assert_int_equal(recv_wait(b, &fb[i], 2000), 1);
  for (int i = 0; i < n; i++) {
    assert_same_frame(&fm[i], &sent[i]);
    /* the same frame, kernel timestamp included (one skb, one stamp) */
    assert_memory_equal(&fm[i], &fb[i], sizeof fm[i]);
    assert_true(fm[i].t_ns >= t0 && fm[i].t_ns <= t1);
  }
  assert_int_equal(fm[4].flags, CANIO_FLAG_ERR);
  assert_int_equal(canio_sock_recv_many(m, fm, 64, 0), 0);
  canio_sock_stats_t sm, sb;
  canio_sock_stats(m, &sm);
  canio_sock_stats(b, &sb);
  assert_int_equal(sm.rx, (uint64_t)n + 1); /* and the measuring frame */
  assert_int_equal(sm.rx, sb.rx);
  assert_int_equal(sm.err_frames, 1);
  assert_int_equal(sm.err_warning, 1);
  assert_int_equal(sm.tec, 96);
  assert_int_equal(sm.rx_no_timestamp, 0);
  assert_int_equal(sm.rx_own, 0);
  assert_int_equal(canio_sock_state(m), CANIO_SOCK_ST_ERR_WARNING);
  assert_int_equal(canio_sock_state(m), canio_sock_state(b));
  /* own frames come back flagged, to their sender */
  assert_int_equal(canio_sock_recv_many(own, fm, 64, 0), n);
  for (int i = 0; i < n; i++)
    assert_int_equal((fm[i].flags & CANIO_FLAG_TX) != 0, i == n - 1);
  canio_sock_stats_t so;
  canio_sock_stats(own, &so);
  assert_int_equal(so.rx_own, 1);
  /* consume_err: the error frame is decoded and skipped */
  assert_int_equal(canio_sock_recv_many(ce, fm, 64, 0), n - 1);
  assert_same_frame(&fm[4], &sent[5]);
  canio_sock_stats_t sc;
  canio_sock_stats(ce, &sc);
  assert_int_equal(sc.err_frames, 1);
  assert_int_equal(sc.rx, (uint64_t)n); /* n - 1, and the measuring frame */
  (void)drain(b, 10);
  (void)drain(own, 10);
  (void)drain(ce, 10);
}

/* test_recv_many's fifth part. */
static void recv_many_down(canio_sock_t *a, canio_sock_t *m, const canio_frame_t *sent,
                           canio_frame_t *fm) {
  /* 5. the interface goes down with frames queued: ENETDOWN first, once,
   *    then the frames from before it, as canio_sock_recv() does */
  if (have_root_tools()) {
    for (int i = 0; i < 5; i++)
      assert_int_equal(canio_sock_send(a, &sent[0]), CANIO_SOCK_OK);
    wait_queued(m, 5);
    assert_int_equal(sh("ip link set %s down", IF), 0);
    assert_int_equal(canio_sock_recv_many(m, fm, 64, 0), CANIO_SOCK_ENETDOWN);
    assert_int_equal(canio_sock_state(m), CANIO_SOCK_ST_DOWN);
    assert_int_equal(canio_sock_recv_many(m, fm, 64, 0), 5);
    assert_int_equal(canio_sock_recv_many(m, fm, 64, 0), 0);
    assert_int_equal(sh("ip link set %s up", IF), 0);
    assert_int_equal(canio_sock_poll_health(m), CANIO_SOCK_ST_UP);
    canio_sock_stats_t sm;
    canio_sock_stats(m, &sm);
    assert_int_equal(sm.netdown, 1);
    assert_int_equal(sm.recoveries, 1);
  } else {
    printf("not root or no ip(8): the down part of recv_many skipped\n");
  }
}

/* canio_sock_recv_many(): the frames, flags, timestamps and counters of
 * canio_sock_recv(), several a call, bounded by max, in order. */
void test_recv_many(void **state) {
  (void)state;
  canio_sock_t a, b, m, own, ce;
  canio_sock_opts_t o;
  open_ok(&a, IF, NULL, 0, NULL);
  open_ok(&b, IF, NULL, 0, NULL); /* the reference: canio_sock_recv() */
  canio_sock_opts_default(&o);
  o.rcvbuf = 1 << 20; /* room for a few hundred frames */
  open_ok(&m, IF, NULL, 0, &o);
  canio_sock_opts_default(&o);
  o.recv_own = 1;
  open_ok(&own, IF, NULL, 0, &o);
  canio_sock_opts_default(&o);
  o.consume_err = 1;
  open_ok(&ce, IF, NULL, 0, &o);

  static canio_frame_t fm[256], fb[256];
  assert_int_equal(canio_sock_recv_many(NULL, fm, 1, 0), CANIO_SOCK_EINVAL);
  assert_int_equal(canio_sock_recv_many(&m, NULL, 1, 0), CANIO_SOCK_EINVAL);
  assert_int_equal(canio_sock_recv_many(&m, fm, -1, 0), CANIO_SOCK_EINVAL);
  assert_int_equal(canio_sock_recv_many(&m, NULL, 0, 0), 0);
  assert_int_equal(canio_sock_recv_many(&m, fm, 8, 0), 0); /* nothing pending */

  /* the size of one queued frame (wait_queued), then an empty queue again */
  assert_int_equal(canio_sock_send(&a, &(canio_frame_t){.id = 0x100, .len = 8}), CANIO_SOCK_OK);
  wait_queued(&m, 1);
  assert_int_equal(canio_sock_recv_many(&m, fm, 8, 0), 1);
  assert_int_equal(queued_bytes(&m), 0);
  (void)drain(&b, 10);
  (void)drain(&own, 10);
  (void)drain(&ce, 10);

  /* 1. a mix, one of them from `own`: the same frames as canio_sock_recv() */
  canio_frame_t err = frame(CAN_ERR_CRTL, CANIO_FLAG_ERR, 8, 0);
  memset(err.data, 0, 8);
  err.data[1] = CAN_ERR_CRTL_TX_WARNING;
  err.data[6] = 96;
  const canio_frame_t sent[] = {
      frame(0x123, 0, 8, 0x10),
      frame(0x000, 0, 0, 0),
      frame(0x1ABCDEF0, CANIO_FLAG_EXT, 3, 0x80),
      frame(0x7FF, CANIO_FLAG_RTR, 4, 0),
      err,
      frame(0x1FFFFFFF, CANIO_FLAG_EXT | CANIO_FLAG_RTR, 0, 0),
      frame(0x321, 0, 2, 0x55), /* sent by own */
  };
  const int n = (int)(sizeof sent / sizeof sent[0]);
  recv_many_mix(&a, &b, &m, &own, &ce, sent, n, fm, fb);

  /* 2. max bounds a call; what is left waits for the next, in order */
  for (int i = 0; i < 10; i++)
    assert_int_equal(
        canio_sock_send(&a, &(canio_frame_t){.id = 0x200, .len = 1, .data = {(uint8_t)i}}),
        CANIO_SOCK_OK);
  wait_queued(&m, 10);
  int seen = 0;
  const int want[] = {4, 4, 2, 0};
  for (int k = 0; k < 4; k++) {
    int r = canio_sock_recv_many(&m, fm, 4, 0);
    assert_int_equal(r, want[k]);
    for (int i = 0; i < r; i++)
      assert_int_equal(fm[i].data[0], seen++);
  }

  /* 3. more than one batch (CANIO_SOCK_BATCH) pending: one call takes them all */
  const int N = 150;
  for (int i = 0; i < N; i++)
    assert_int_equal(
        canio_sock_send(&a, &(canio_frame_t){.id = 0x201, .len = 1, .data = {(uint8_t)i}}),
        CANIO_SOCK_OK);
  wait_queued(&m, N);
  assert_int_equal(canio_sock_recv_many(&m, fm, 256, 0), N);
  for (int i = 0; i < N; i++)
    assert_int_equal(fm[i].data[0], (uint8_t)i);
  canio_sock_stats_t sm;
  canio_sock_stats(&m, &sm);
  assert_int_equal(sm.rx, (uint64_t)(1 + n + 10 + N));
  assert_int_equal(sm.rx_overflow_drops, 0);

  /* 4. an error met after frames were taken is reported by the next call
   *    (white box: the state that call leaves) */
  m.rx_pending = CANIO_SOCK_EIO;
  assert_int_equal(canio_sock_send(&a, &sent[0]), CANIO_SOCK_OK);
  wait_queued(&m, 1);
  assert_int_equal(canio_sock_recv_many(&m, fm, 8, 0), CANIO_SOCK_EIO);
  assert_int_equal(canio_sock_recv_many(&m, fm, 8, 0), 1);

  recv_many_down(&a, &m, sent, fm);
  canio_sock_close(&m);
  assert_int_equal(canio_sock_recv_many(&m, fm, 8, 0), CANIO_SOCK_ECLOSED);
  printf("recv_many: the frames of recv, %d in one call across batches of %d\n", N,
         CANIO_SOCK_BATCH);
  canio_sock_close(&a);
  canio_sock_close(&b);
  canio_sock_close(&own);
  canio_sock_close(&ce);
}
