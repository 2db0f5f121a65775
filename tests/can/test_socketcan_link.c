/* test_socketcan: the interface goes down and up under traffic, and is
 * deleted and created again. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <fcntl.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "hug/can_io.h"
#include "hug/canio_socket.h"
#include "socketcan_test.h"

/* test_link_down_up's sender (a child process): 1 frame per ms,
 * poll_health every 10 ms, until stop_r reads end of file; then its stats
 * and the states it saw on rep_w.  Says "d" on saw_w once it has seen the
 * link down. */
static void link_sender(int stop_r, int stop_w, int rep_r, int rep_w, int saw_r, int saw_w) {
  close(stop_w);
  close(rep_r);
  close(saw_r);
  fcntl(stop_r, F_SETFL, O_NONBLOCK);
  canio_sock_t s;
  if (canio_sock_open(&s, IF, NULL, 0, NULL) != CANIO_SOCK_OK) _exit(2);
  uint32_t seq = 0;
  int states_seen = 0;
  for (;;) {
    char ch;
    if (read(stop_r, &ch, 1) == 0) break; /* parent closed the pipe */
    canio_frame_t f = frame(0x0D0, 0, 4, 0);
    memcpy(f.data, &seq, 4);
    if (canio_sock_send(&s, &f) == CANIO_SOCK_OK) seq++;
    if (seq % 10 == 0 || canio_sock_state(&s) == CANIO_SOCK_ST_DOWN)
      if (canio_sock_poll_health(&s) == CANIO_SOCK_ST_DOWN && !(states_seen & 1)) {
        states_seen |= 1;
        if (write(saw_w, "d", 1) != 1) _exit(3);
      }
    sleep_ms(1); /* the sender's pace (a frame a millisecond), not a wait for anything */
  }
  canio_sock_stats_t st;
  canio_sock_stats(&s, &st);
  if (write(rep_w, &st, sizeof st) != (ssize_t)sizeof st) _exit(3);
  if (write(rep_w, &states_seen, sizeof states_seen) != (ssize_t)sizeof states_seen) _exit(3);
  canio_sock_close(&s);
  _exit(0);
}

/* Stops test_link_down_up's sender (its stop pipe closed), reads its
 * report and waits for its exit 0. */
static void link_sender_end(pid_t pid, int stop_w, int rep_r, int saw_r, canio_sock_stats_t *ss,
                            int *seen) {
  close(stop_w);
  assert_int_equal(read(rep_r, ss, sizeof *ss), (ssize_t)sizeof *ss);
  assert_int_equal(read(rep_r, seen, sizeof *seen), (ssize_t)sizeof *seen);
  int wst = 0;
  assert_int_equal(waitpid(pid, &wst, 0), pid);
  child_pid = -1;
  assert_true(WIFEXITED(wst) && WEXITSTATUS(wst) == 0);
  close(rep_r);
  close(saw_r);
}

/* The interface goes down and up while another process keeps sending. */
void test_link_down_up(void **state) {
  (void)state;
  if (!have_root_tools()) {
    printf("not root or no ip(8): down/up test skipped\n");
    return;
  }
  int stop[2], rep[2], saw[2];
  assert_int_equal(pipe(stop), 0);
  assert_int_equal(pipe(rep), 0);
  assert_int_equal(pipe(saw), 0); /* the sender: one byte once it has seen the link down */
  fflush(stdout);
  pid_t pid = fork();
  child_pid = pid;
  assert_true(pid >= 0);
  if (pid == 0) link_sender(stop[0], stop[1], rep[0], rep[1], saw[0], saw[1]);
  close(stop[0]);
  close(rep[1]);
  close(saw[1]);

  canio_sock_t b;
  open_ok(&b, IF, NULL, 0, NULL);
  canio_frame_t got;
  uint32_t last_seq = 0;
  int before = 0;
  /* the sender's traffic flows (some of it, at least, before the down) */
  uint64_t end = mono_ms() + 10000;
  while (before <= 10 && mono_ms() < end)
    if (recv_wait(&b, &got, 50) == 1 && got.id == 0x0D0) {
      before++;
      memcpy(&last_seq, got.data, 4);
    }
  if (before <= 10) fail_msg("only %d frames from the sender within 10 s", before);

  uint64_t t_down = mono_ms();
  assert_int_equal(sh("ip link set %s down", IF), 0);
  uint64_t t_down_done = real_ns();
  /* the receiver notices: ENETDOWN from recv, or poll_health */
  int rc, saw_enetdown = 0;
  canio_sock_state_t st = CANIO_SOCK_ST_UP;
  end = mono_ms() + 10000;
  while (mono_ms() < end) {
    while ((rc = canio_sock_recv(&b, &got, 0)) == 1) {
    }
    if (rc == CANIO_SOCK_ENETDOWN) saw_enetdown = 1;
    st = (canio_sock_state_t)canio_sock_poll_health(&b);
    if (st == CANIO_SOCK_ST_DOWN) break;
    sleep_ms(5);
  }
  assert_int_equal(st, CANIO_SOCK_ST_DOWN);
  uint64_t detect = mono_ms() - t_down;
  canio_frame_t f = frame(0x0D1, 0, 1, 0);
  assert_int_equal(canio_sock_send(&b, &f), CANIO_SOCK_ENETDOWN);
  /* the sender has tried to send while down and seen the link down (it
   * says so on its pipe): anything it sent got no further than the stack */
  {
    struct pollfd p = {saw[0], POLLIN, 0};
    char ch;
    if (poll(&p, 1, 10000) != 1 || read(saw[0], &ch, 1) != 1)
      fail_msg("the sender did not see %s down within 10 s", IF);
  }
  /* frames queued before the down are still there (ENETDOWN is reported
   * ahead of them); nothing that arrives now entered the stack after it */
  int queued_at_down = 0;
  while ((rc = recv_wait(&b, &got, 100)) == 1) {
    queued_at_down++;
    if (got.t_ns > t_down_done)
      fail_msg("frame 0x%X received while down, stamped %.3f ms after the down", (unsigned)got.id,
               (double)(got.t_ns - t_down_done) * 1e-6);
  }
  assert_int_equal(rc, 0);
  assert_int_equal(canio_sock_state(&b), CANIO_SOCK_ST_DOWN); /* old frames prove nothing */
  assert_int_equal(canio_sock_poll_health(&b), CANIO_SOCK_ST_DOWN);

  uint64_t t_up = mono_ms();
  assert_int_equal(sh("ip link set %s up", IF), 0);
  end = mono_ms() + 10000;
  while (mono_ms() < end && canio_sock_poll_health(&b) != CANIO_SOCK_ST_UP)
    sleep_ms(5);
  assert_int_equal(canio_sock_state(&b), CANIO_SOCK_ST_UP);
  /* the sender recovered by itself: its frames arrive again, later numbers */
  int after = 0;
  uint32_t seq_after = 0;
  end = mono_ms() + 10000;
  while (mono_ms() < end && after < 20)
    if (recv_wait(&b, &got, 100) == 1 && got.id == 0x0D0) {
      after++;
      memcpy(&seq_after, got.data, 4);
    }
  uint64_t back = mono_ms() - t_up;
  assert_true(after >= 20);
  assert_true(seq_after > last_seq);
  /* ENETDOWN left from the down must not count as a second event later */
  assert_int_equal(recv_wait(&b, &got, 50) >= 0, 1);
  assert_int_equal(canio_sock_state(&b), CANIO_SOCK_ST_UP);

  canio_sock_stats_t ss;
  int seen = 0;
  link_sender_end(pid, stop[1], rep[0], saw[0], &ss, &seen);
  canio_sock_stats_t sb;
  canio_sock_stats(&b, &sb);
  printf("down/up: receiver saw DOWN after %llu ms (ENETDOWN from recv: %s), traffic back %llu ms "
         "after up; %d frames before, %d queued at the down, %d after (seq %u -> %u)\n",
         (unsigned long long)detect, saw_enetdown ? "yes" : "no", (unsigned long long)back, before,
         queued_at_down, after, (unsigned)last_seq, (unsigned)seq_after);
  printf("  sender: tx %llu, tx_errors %llu (sends while down), netdown %llu, recoveries %llu; "
         "receiver: netdown %llu, recoveries %llu\n",
         (unsigned long long)ss.tx, (unsigned long long)ss.tx_errors,
         (unsigned long long)ss.netdown, (unsigned long long)ss.recoveries,
         (unsigned long long)sb.netdown, (unsigned long long)sb.recoveries);
  assert_int_equal(ss.netdown, 1);
  assert_int_equal(ss.recoveries, 1);
  assert_true(ss.tx_errors > 0);
  assert_int_equal(ss.reopens, 0);
  assert_true(seen & 1);
  assert_int_equal(sb.netdown, 1);
  assert_int_equal(sb.recoveries, 1);
  canio_sock_close(&b);
}

/* The interface is deleted and created again: the socket is re-opened. */
void test_interface_recreated(void **state) {
  (void)state;
  if (!have_root_tools()) {
    printf("not root or no ip(8): re-create test skipped\n");
    return;
  }
  char name[16];
  snprintf(name, sizeof name, "hugt%d", (int)(getpid() % 100000));
  if (sh("ip link add %s type vcan 2>/dev/null && ip link set %s up", name, name) != 0) {
    printf("cannot create a vcan interface: re-create test skipped\n");
    return;
  }
  canio_sock_t a, b;
  open_ok(&a, name, NULL, 0, NULL);
  open_ok(&b, name, NULL, 0, NULL);
  int fd_a = canio_sock_fd(&a);
  canio_frame_t f = frame(0x111, 0, 2, 3), got;
  assert_int_equal(canio_sock_send(&a, &f), CANIO_SOCK_OK);
  assert_int_equal(recv_wait(&b, &got, 2000), 1);

  assert_int_equal(sh("ip link del %s", name), 0);
  assert_int_equal(canio_sock_send(&a, &f), CANIO_SOCK_ENETDOWN);
  assert_int_equal(canio_sock_state(&a), CANIO_SOCK_ST_DOWN);
  assert_int_equal(canio_sock_recv(&b, &got, 0), CANIO_SOCK_ENETDOWN); /* ENODEV */
  assert_int_equal(canio_sock_recv(&b, &got, 0), CANIO_SOCK_ECLOSED);  /* re-open pending */
  assert_int_equal(canio_sock_poll_health(&a), CANIO_SOCK_ST_DOWN);
  assert_int_equal(canio_sock_send(&a, &f), CANIO_SOCK_ENETDOWN);

  /* back, but down: still DOWN */
  assert_int_equal(sh("ip link add %s type vcan", name), 0);
  assert_int_equal(canio_sock_poll_health(&a), CANIO_SOCK_ST_DOWN);
  assert_int_equal(sh("ip link set %s up", name), 0);
  assert_int_equal(canio_sock_poll_health(&a), CANIO_SOCK_ST_UP);
  assert_int_equal(canio_sock_poll_health(&b), CANIO_SOCK_ST_UP);
  assert_int_equal(canio_sock_fd(&a), fd_a); /* same fd number for poll sets */
  assert_int_equal(canio_sock_send(&a, &f), CANIO_SOCK_OK);
  assert_int_equal(recv_wait(&b, &got, 2000), 1);
  assert_same_frame(&got, &f);
  canio_sock_stats_t sa;
  canio_sock_stats(&a, &sa);
  assert_int_equal(sa.netdown, 1);
  assert_int_equal(sa.recoveries, 1);
  assert_int_equal(sa.reopens, 1);
  assert_int_equal(sa.tx, 2);
  assert_int_equal(sa.tx_errors, 2);
  printf("re-created %s: DOWN detected, re-opened on fd %d, traffic flows\n", name, fd_a);
  canio_sock_close(&a);
  canio_sock_close(&b);
  (void)sh("ip link del %s", name);

  /* opening an interface that is down works, in state DOWN */
  if (sh("ip link add %s type vcan", name) == 0) {
    open_ok(&a, name, NULL, 0, NULL);
    assert_int_equal(canio_sock_state(&a), CANIO_SOCK_ST_DOWN);
    assert_int_equal(sh("ip link set %s up", name), 0);
    assert_int_equal(canio_sock_poll_health(&a), CANIO_SOCK_ST_UP);
    assert_int_equal(canio_sock_send(&a, &f), CANIO_SOCK_OK);
    canio_sock_close(&a);
    (void)sh("ip link del %s", name);
  }
}
