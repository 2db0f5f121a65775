/* can_rtt_bench: round trip over a CAN interface (vcan), the bench's own
 * receive-decode-encode-transmit path against a minimal raw-socket echo,
 * measured in the same run, as a ratio.
 *
 * A "controller" thread sends RUDDER_CMD and waits for RUDDER_STATUS; a
 * responder thread answers, either
 *   echo:  read(2) the frame and write(2) it back under the status id, or
 *   bench: canio_sock_recv, canio_rx_check (CRC, counter, ranges), decode,
 *          canio_tx_encode of RUDDER_STATUS, canio_sock_send.
 * Both responders wait in poll(2).  The two are run in alternating blocks
 * so that drift of the machine affects both alike.
 *
 * Then the floor of a lockstep cycle over the same interface: the frames
 * of one 0.1 s control cycle at the message table's rates (the bench's
 * cyclic messages, then the controller's five commands), each side with one
 * sendmmsg and recvmmsg, between raw sockets with no plant and no
 * controller: what the bus alone costs a lockstep cycle, and so the speed
 * no lockstep run over this interface can pass.
 *
 * usage: can_rtt_bench IFNAME [ROUND_TRIPS_PER_BLOCK [BLOCKS]]
 */
#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "hug/can_io.h"
#include "measure.h"
#include "hug/canio_socket.h"

static const char *IF;
static atomic_int stop_flag;
static int mode; /* 0 echo, 1 bench */

static double now_us(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec * 1e6 + (double)ts.tv_nsec / 1e3;
}

static int raw_open(canid_t filter_id) {
  int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) return -1;
  struct ifreq ifr;
  memset(&ifr, 0, sizeof ifr);
  snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", IF);
  if (ioctl(s, SIOCGIFINDEX, &ifr) < 0) return -1;
  struct can_filter f = {filter_id, CAN_SFF_MASK};
  setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, &f, sizeof f);
  struct sockaddr_can a;
  memset(&a, 0, sizeof a);
  a.can_family = AF_CAN;
  a.can_ifindex = ifr.ifr_ifindex;
  if (bind(s, (struct sockaddr *)&a, sizeof a) < 0) return -1;
  return s;
}

static void *echo_thread(void *arg) {
  (void)arg;
  int s = raw_open(CANIO_ID_RUDDER_CMD);
  struct pollfd p = {.fd = s, .events = POLLIN};
  while (!atomic_load(&stop_flag)) {
    if (poll(&p, 1, 50) <= 0) continue;
    struct can_frame f;
    if (read(s, &f, sizeof f) != (ssize_t)sizeof f) continue;
    f.can_id = CANIO_ID_RUDDER_STATUS;
    if (write(s, &f, sizeof f) < 0) continue;
  }
  close(s);
  return NULL;
}

static void *bench_thread(void *arg) {
  (void)arg;
  canio_sock_t s;
  canio_sock_opts_t o;
  canio_sock_opts_default(&o);
  uint32_t ids[1] = {CANIO_ID_RUDDER_CMD};
  if (canio_sock_open(&s, IF, ids, 1, &o) != CANIO_SOCK_OK) return NULL;
  canio_rx_t rx;
  canio_tx_t tx;
  canio_rx_init(&rx, CANIO_NODE_CONTROLLER);
  canio_tx_init(&tx);
  struct pollfd p = {.fd = canio_sock_fd(&s), .events = POLLIN};
  while (!atomic_load(&stop_flag)) {
    if (poll(&p, 1, 50) <= 0) continue;
    canio_frame_t f, g;
    double v[CANIO_MAX_SIGNALS], out[CANIO_MAX_SIGNALS] = {0};
    while (canio_sock_recv(&s, &f, 0) == 1) {
      if (canio_rx_check(&rx, &f, v) != CANIO_MSG_RUDDER_CMD) continue;
      out[CANIO_SIG_RUDDER_STATUS_ANGLE] = v[CANIO_SIG_RUDDER_CMD_ANGLE];
      canio_tx_encode(&tx, CANIO_MSG_RUDDER_STATUS, out, &g);
      canio_sock_send(&s, &g);
    }
  }
  canio_sock_close(&s);
  return NULL;
}

/* n round trips with the responder of `which`; fills t (us); returns the
 * number completed. */
static int block(int which, int n, double *t) {
  mode = which;
  atomic_store(&stop_flag, 0);
  pthread_t th;
  pthread_create(&th, NULL, which ? bench_thread : echo_thread, NULL);
  struct timespec settle = {0, 100000000};
  nanosleep(&settle, NULL);
  int s = raw_open(CANIO_ID_RUDDER_STATUS);
  canio_tx_t tx;
  canio_tx_init(&tx);
  int done = 0;
  for (int i = 0; i < n; i++) {
    double v[CANIO_MAX_SIGNALS] = {0};
    v[CANIO_SIG_RUDDER_CMD_ANGLE] = (i % 40) - 20;
    canio_frame_t f;
    canio_tx_encode(&tx, CANIO_MSG_RUDDER_CMD, v, &f);
    struct can_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.can_id = f.id;
    cf.can_dlc = f.len;
    memcpy(cf.data, f.data, 8);
    double t0 = now_us();
    if (write(s, &cf, sizeof cf) != (ssize_t)sizeof cf) continue;
    struct pollfd p = {.fd = s, .events = POLLIN};
    if (poll(&p, 1, 1000) <= 0) continue;
    struct can_frame r;
    if (read(s, &r, sizeof r) != (ssize_t)sizeof r) continue;
    t[done++] = now_us() - t0;
  }
  close(s);
  atomic_store(&stop_flag, 1);
  pthread_join(th, NULL);
  return done;
}

/* ---- the floor of a lockstep cycle ------------------------------------ */
#define CYCLE_MS 100
#define MAX_CYCLE_FRAMES 256
static int n_bench_frames, n_ctl_frames;

/* Frames one node sends in one control cycle at the table's rates: its
 * cyclic messages (event messages aside). */
static int frames_per_cycle(canio_node_t who) {
  int n = 0;
  for (int i = 0; i < CANIO_MSG_COUNT; i++) {
    const canio_message_t *m = &canio_messages[i];
    if (m->sender == who && m->repeats == 0 && m->cycle_ms > 0)
      n += (CYCLE_MS + m->cycle_ms - 1) / m->cycle_ms;
  }
  return n;
}

static int send_all(int s, struct can_frame *f, int n) {
  struct mmsghdr mh[MAX_CYCLE_FRAMES];
  struct iovec iov[MAX_CYCLE_FRAMES];
  memset(mh, 0, sizeof(struct mmsghdr) * (size_t)n);
  for (int i = 0; i < n; i++) {
    iov[i].iov_base = &f[i];
    iov[i].iov_len = sizeof f[i];
    mh[i].msg_hdr.msg_iov = &iov[i];
    mh[i].msg_hdr.msg_iovlen = 1;
  }
  int sent = 0;
  while (sent < n) {
    int r = sendmmsg(s, mh + sent, (unsigned)(n - sent), 0);
    if (r <= 0) return -1;
    sent += r;
  }
  return 0;
}

/* Waits (poll, then recvmmsg, again until done) for n frames; 0 when they
 * came within 1 s. */
static int recv_all(int s, int n) {
  struct can_frame f[MAX_CYCLE_FRAMES];
  struct mmsghdr mh[MAX_CYCLE_FRAMES];
  struct iovec iov[MAX_CYCLE_FRAMES];
  int got = 0;
  while (got < n) {
    struct pollfd p = {.fd = s, .events = POLLIN};
    if (poll(&p, 1, 1000) <= 0) return -1;
    int k = n - got;
    memset(mh, 0, sizeof(struct mmsghdr) * (size_t)k);
    for (int i = 0; i < k; i++) {
      iov[i].iov_base = &f[i];
      iov[i].iov_len = sizeof f[i];
      mh[i].msg_hdr.msg_iov = &iov[i];
      mh[i].msg_hdr.msg_iovlen = 1;
    }
    int r = recvmmsg(s, mh, (unsigned)k, MSG_DONTWAIT, NULL);
    if (r > 0) got += r;
  }
  return 0;
}

static void fill(struct can_frame *f, int n, canid_t id) {
  memset(f, 0, sizeof(struct can_frame) * (size_t)n);
  for (int i = 0; i < n; i++) {
    f[i].can_id = id;
    f[i].can_dlc = 8;
  }
}

static void *cycle_ctl_thread(void *arg) {
  int s = *(int *)arg;
  struct can_frame out[MAX_CYCLE_FRAMES];
  fill(out, n_ctl_frames, CANIO_ID_RUDDER_CMD);
  while (!atomic_load(&stop_flag)) {
    if (recv_all(s, n_bench_frames) != 0) continue;
    if (send_all(s, out, n_ctl_frames) != 0) break;
  }
  return NULL;
}

/* n lockstep cycles' exchanges; fills t (us); returns the number done. */
static int cycle_block(int n, double *t) {
  int sc = raw_open(CANIO_ID_RUDDER_STATUS), sb = raw_open(CANIO_ID_RUDDER_CMD);
  if (sc < 0 || sb < 0) return 0;
  atomic_store(&stop_flag, 0);
  pthread_t th;
  pthread_create(&th, NULL, cycle_ctl_thread, &sc);
  struct can_frame out[MAX_CYCLE_FRAMES];
  fill(out, n_bench_frames, CANIO_ID_RUDDER_STATUS);
  int done = 0;
  for (int i = 0; i < n; i++) {
    double t0 = now_us();
    if (send_all(sb, out, n_bench_frames) != 0) break;
    if (recv_all(sb, n_ctl_frames) != 0) break;
    t[done++] = now_us() - t0;
  }
  atomic_store(&stop_flag, 1);
  pthread_join(th, NULL);
  close(sc);
  close(sb);
  return done;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: can_rtt_bench IFNAME [ROUND_TRIPS_PER_BLOCK [BLOCKS]]\n");
    return 2;
  }
  IF = argv[1];
  int n = argc > 2 ? atoi(argv[2]) : 500, blocks = argc > 3 ? atoi(argv[3]) : 6;
  if (n < 10 || blocks < 1) return 2;
  double *te = malloc(sizeof(double) * (size_t)(n * blocks)),
         *tb = malloc(sizeof(double) * (size_t)(n * blocks));
  double *t = malloc(sizeof(double) * (size_t)n);
  int ne = 0, nb = 0;
  for (int b = 0; b < blocks; b++) {
    int k = block(0, n, t);
    memcpy(te + ne, t, sizeof(double) * (size_t)k);
    ne += k;
    k = block(1, n, t);
    memcpy(tb + nb, t, sizeof(double) * (size_t)k);
    nb += k;
  }
  if (ne < n || nb < n) {
    fprintf(stderr, "can_rtt_bench: only %d echo and %d bench round trips completed on %s\n", ne,
            nb, IF);
    return 1;
  }
  qsort(te, (size_t)ne, sizeof(double), measure_cmp_double);
  qsort(tb, (size_t)nb, sizeof(double), measure_cmp_double);
  double me = te[ne / 2], mb = tb[nb / 2];
  printf("can_rtt_bench: %s, %d blocks x %d round trips each, alternating\n", IF, blocks, n);
  printf("  raw echo      median %8.1f us  p99 %8.1f us  (n = %d)\n", me, te[ne * 99 / 100], ne);
  printf("  bench path    median %8.1f us  p99 %8.1f us  (n = %d)\n", mb, tb[nb * 99 / 100], nb);
  printf("  ratio bench / echo (median) %.3f  (target <= 1.2)\n", mb / me);
  n_bench_frames = frames_per_cycle(CANIO_NODE_BENCH);
  n_ctl_frames = frames_per_cycle(CANIO_NODE_CONTROLLER);
  if (n_bench_frames < 1 || n_ctl_frames < 1 || n_bench_frames > MAX_CYCLE_FRAMES ||
      n_ctl_frames > MAX_CYCLE_FRAMES) {
    fprintf(stderr, "can_rtt_bench: %d and %d frames a cycle: out of range\n", n_bench_frames,
            n_ctl_frames);
    return 1;
  }
  int nc = cycle_block(n, t);
  if (nc < n / 2) {
    fprintf(stderr, "can_rtt_bench: only %d of %d lockstep cycle exchanges on %s\n", nc, n, IF);
    return 1;
  }
  qsort(t, (size_t)nc, sizeof(double), measure_cmp_double);
  double mc = t[nc / 2];
  printf(
      "  lockstep cycle floor: %d bench + %d controller frames a %d ms cycle (the table's rates),\n"
      "    one sendmmsg/recvmmsg a side, raw sockets: median %8.1f us  p99 %8.1f us  (n = %d)\n"
      "    = at most %.0fx real time for any lockstep run over %s (the bus alone)\n",
      n_bench_frames, n_ctl_frames, CYCLE_MS, mc, t[nc * 99 / 100], nc, CYCLE_MS * 1000.0 / mc, IF);
  free(te);
  free(tb);
  free(t);
  return 0;
}
